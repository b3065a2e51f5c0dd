//! A replanned plan against the plan it was replanned from: every executed prefix is the
//! original's (issue 25). The segments that ended by the prefix's end are equal bit for bit;
//! the one under way then is the original's, cut there.

use datamule_format::{PlanFile, SegmentRecord};

use crate::violation::Violation;

/// Relative tolerance of a cut segment's end against the original at the cut time.
const CUT_TOLERANCE: f64 = 1e-9;

/// The violations of `replanned`'s prefixes against `original` (empty: every prefix is the
/// original's); a plan that is not replanned gives one violation saying so.
pub fn check_replan_prefix(original: &PlanFile, replanned: &PlanFile) -> Vec<Violation> {
    let mut violations = Vec::new();
    let Some(replan) = &replanned.replan else {
        return vec![Violation::Replan {
            reason: "the plan is not a replanned one (no `replan` section)".into(),
        }];
    };
    let mut report = |reason: String| violations.push(Violation::Replan { reason });
    let mut check = |agent: usize, prefix: &[SegmentRecord], end: Option<f64>| {
        let Some(before) = original.agents.get(agent) else {
            report(format!("agent {}: not in the original plan", agent + 1));
            return;
        };
        let whole = before
            .segments
            .iter()
            .take_while(|s| end.is_none_or(|end| s.end_time() <= end))
            .count();
        for (index, segment) in prefix.iter().enumerate() {
            let same = match before.segments.get(index) {
                Some(original) if index < whole => original == segment,
                Some(original) => end.is_some_and(|end| is_cut(original, segment, end)),
                None => false,
            };
            if !same {
                report(format!(
                    "agent {} segment {}: not the original plan's (the executed prefix changed)",
                    agent + 1,
                    index + 1
                ));
                return;
            }
        }
        // The segment under way at the prefix's end, if any, is there too (cut).
        let under_way = end.is_some_and(|end| {
            before
                .segments
                .get(whole)
                .is_some_and(|s| s.start_time() < end)
        });
        let driven = whole + usize::from(under_way);
        if prefix.len() != driven {
            report(format!(
                "agent {}: the prefix has {} segments, the original drove {driven} by then",
                agent + 1,
                prefix.len()
            ));
        }
    };
    for (agent_plan, restart) in replanned.agents.iter().zip(&replan.restarts) {
        let prefix = &agent_plan.segments[..restart.segment.min(agent_plan.segments.len())];
        let kept = restart.segment >= agent_plan.segments.len();
        let end = (!kept).then_some(replan.resumed - restart.late);
        check(restart.agent, prefix, end);
    }
    for lost in &replan.lost {
        check(lost.agent, &lost.segments, Some(replan.at));
    }
    violations
}

/// Whether `cut` is `original` driven up to time `end` (inside it).
fn is_cut(original: &SegmentRecord, cut: &SegmentRecord, end: f64) -> bool {
    let (start, stop) = (original.start_time(), original.end_time());
    if !(start < end && end < stop) || cut.end_time() != end {
        return false;
    }
    let fraction = (end - start) / (stop - start);
    let near = |a: f64, b: f64, scale: f64| (a - b).abs() <= CUT_TOLERANCE * scale.max(1.0);
    match (*original, *cut) {
        (
            SegmentRecord::Line {
                role,
                from,
                to,
                start_time,
                ..
            },
            SegmentRecord::Line {
                role: cut_role,
                from: cut_from,
                to: cut_to,
                start_time: cut_start,
                ..
            },
        ) => {
            let scale = from[0]
                .abs()
                .max(from[1].abs())
                .max(to[0].abs())
                .max(to[1].abs());
            role == cut_role
                && from == cut_from
                && start_time == cut_start
                && (0..2).all(|i| near(from[i] + (to[i] - from[i]) * fraction, cut_to[i], scale))
        }
        (
            SegmentRecord::Arc {
                role,
                center,
                radius,
                start_angle,
                sweep,
                start_time,
                ..
            },
            SegmentRecord::Arc {
                role: cut_role,
                center: cut_center,
                radius: cut_radius,
                start_angle: cut_angle,
                sweep: cut_sweep,
                start_time: cut_start,
                ..
            },
        ) => {
            role == cut_role
                && center == cut_center
                && radius == cut_radius
                && start_angle == cut_angle
                && start_time == cut_start
                && near(sweep * fraction, cut_sweep, sweep.abs())
        }
        _ => false,
    }
}
