//! Condition 3 of Definition 1 (contact time): each claimed visit is driven on the node's
//! circle, the data integrated over that one stay covers the node's data, the final stay on
//! the end circle uploads everything; and the loop counts of the stays.

use std::f64::consts::TAU;

use crate::angle::rotation_sign;
use crate::model::{
    AgentPlanModel, NodeModel, NodeRole, Orbit, ScenarioModel, Staircase, TimedSegment,
};
use crate::options::VerifyOptions;
use crate::path::Segment;
use crate::tolerance::{
    HEADING_TOLERANCE, MAX_STEPS_PER_SESSION, ON_CIRCLE_TOLERANCE, Scale, heading_slack, within,
};
use crate::violation::Violation;

/// What the verifier re-derived about one stay on a node's circle (a start stay, a sensor
/// visit or the upload), for the record and metric checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VisitOutcome {
    /// Index into the agent's claimed visits.
    pub claim: usize,
    /// Index of the node in the scenario model.
    pub node: usize,
    /// When the driven stay on the circle starts, seconds.
    pub arrival: f64,
    /// When it ends, seconds.
    pub leave: f64,
    /// The re-simulated robot-node distance at arrival, metres.
    pub distance: f64,
    /// Data integrated over the stay, bytes.
    pub downloaded: f64,
    /// When the integrated data reaches the node's data, seconds (`None` if it never does).
    pub completion: Option<f64>,
    /// The angle driven on the circle during the stay, radians: the sum of `|sweep|` over the
    /// stay's arcs (zero for a touch).
    pub swept: f64,
    /// How far `swept` may be off by rounding, radians: [`HEADING_TOLERANCE`] plus the
    /// [`heading_slack`] of every arc of the stay.
    pub swept_tolerance: f64,
    /// Whether the stay crosses a jump in time (a replanned plan's late robot, which resumes
    /// the download at its replan time from a node that moved on): it reads at two distances,
    /// so its transfer time is not the data over one rate.
    pub time_jump: bool,
}

impl VisitOutcome {
    /// The number of turns driven on the circle, `swept / 2π`.
    pub fn turns(&self) -> f64 {
        self.swept / TAU
    }

    /// Whether a reported loop count agrees with the stay (see [`loops_agree`]).
    pub fn loops_agree(&self, loops: u32) -> bool {
        loops_agree(loops, self.swept, self.swept_tolerance)
    }
}

/// Whether `loops` full loops agree with a stay on a circle that turned `swept` radians,
/// up to `tolerance` radians.
///
/// At a sensor node the stay is the partial turn from the arrival angle to the departure angle
/// in the node's rotation, in `[0, 2π)`, plus `loops` full loops; at the end node `loops` is
/// the number of full turns completed during the upload. Both say
/// `swept = 2π·loops + rest` with `rest` in `[0, 2π)`, i.e. `loops = ⌊swept / 2π⌋`. A count is
/// accepted when `rest = swept − 2π·loops` lies in `[−tolerance, 2π + tolerance]`: where the
/// stay is a whole number of turns (up to `tolerance`) both neighbouring counts pass, since
/// the partial turn is then either nothing or a full turn; a count off by one whole loop
/// anywhere else fails.
///
/// # Examples
/// ```
/// use datamule_verify::checks::loops_agree;
/// use std::f64::consts::TAU;
/// // One loop and a quarter turn.
/// assert!(loops_agree(1, 1.25 * TAU, 1e-6));
/// assert!(!loops_agree(0, 1.25 * TAU, 1e-6) && !loops_agree(2, 1.25 * TAU, 1e-6));
/// // Exactly two turns: two loops and no partial turn, or one loop and a full partial turn.
/// assert!(loops_agree(2, 2.0 * TAU, 1e-6) && loops_agree(1, 2.0 * TAU, 1e-6));
/// assert!(!loops_agree(3, 2.0 * TAU, 1e-6));
/// ```
pub fn loops_agree(loops: u32, swept: f64, tolerance: f64) -> bool {
    let rest = swept - TAU * f64::from(loops);
    rest >= -tolerance && rest <= TAU + tolerance
}

/// What condition 3 re-derived for one agent: the start stay, the sensor visits, the upload.
pub type ContactOutcomes = (
    Option<VisitOutcome>,
    Vec<VisitOutcome>,
    Option<VisitOutcome>,
);

/// Condition 3: the stay on the start circle reads the start node's data (the node moves on
/// that circle too), every claimed sensor visit is driven on the node's circle and downloads
/// all the node's data; the final stay on the end circle uploads everything collected.
/// Returns what was re-derived for the start stay, per driven visit, and for the upload.
pub fn check_contact(
    agent: usize,
    agent_plan: &AgentPlanModel,
    scenario: &ScenarioModel,
    options: &VerifyOptions,
    violations: &mut Vec<Violation>,
) -> ContactOutcomes {
    let segments = &agent_plan.segments;
    let scale = scenario.scale();
    let start = scenario
        .agent_starts
        .get(agent)
        .and_then(|&start| check_start_read(agent, segments, start, scenario, options, violations));
    let mut collected = start.map_or(0.0, |outcome| scenario.nodes[outcome.node].data);
    let mut outcomes = Vec::new();
    for (claim_index, claim) in agent_plan.visits.iter().enumerate() {
        let Some(node) = scenario.nodes.get(claim.node) else {
            continue;
        };
        if node.role != NodeRole::Sensor {
            continue;
        }
        collected += node.data;
        let mut runs = runs_near(segments, &node.orbit, claim.arrival, claim.leave, scale);
        if runs.is_empty() {
            runs = runs_on_orbit(segments, &node.orbit);
        }
        let Some(&(first, last)) = best_run(segments, &runs, claim.arrival, claim.leave, scale)
        else {
            // A node with no data may be touched without driving on its circle.
            let touched = position_at_time(segments, claim.arrival, scale)
                .is_some_and(|p| on_circle(p, &node.orbit));
            if node.data <= 0.0 && touched {
                outcomes.push(touch_outcome(
                    segments,
                    claim.node,
                    claim_index,
                    claim.arrival,
                    scenario,
                ));
                continue;
            }
            violations.push(Violation::VisitNotDriven {
                agent,
                node: node.id.clone(),
                arrival: claim.arrival,
            });
            continue;
        };
        let outcome = simulate_stay(
            segments,
            first,
            last,
            claim.node,
            claim_index,
            scenario,
            node.data,
            options,
        );
        for (field, reported, expected) in [
            ("arrival", claim.arrival, outcome.arrival),
            ("leave", claim.leave, outcome.leave),
        ] {
            if !within(reported, expected, scale.time(expected)) {
                violations.push(Violation::VisitMismatch {
                    agent,
                    node: node.id.clone(),
                    field,
                    reported,
                    expected,
                });
            }
        }
        check_transfer(agent, node, &outcome, scenario, options, violations);
        outcomes.push(outcome);
    }
    let upload = check_end(agent, agent_plan, scenario, options, collected, violations);
    (start, outcomes, upload)
}

/// The start stay: the run of segments on the start circle from `t = 0` (none when the robot
/// leaves at once), re-simulated against the start node's own motion, which must read the
/// node's data. `None` without segments.
fn check_start_read(
    agent: usize,
    segments: &[TimedSegment],
    start: usize,
    scenario: &ScenarioModel,
    options: &VerifyOptions,
    violations: &mut Vec<Violation>,
) -> Option<VisitOutcome> {
    let node = scenario.nodes.get(start)?;
    segments.first()?;
    let outcome = match runs_on_orbit(segments, &node.orbit).first() {
        Some(&(0, last)) => {
            simulate_stay(segments, 0, last, start, 0, scenario, node.data, options)
        }
        _ => touch_outcome(segments, start, 0, 0.0, scenario),
    };
    check_transfer(agent, node, &outcome, scenario, options, violations);
    Some(outcome)
}

/// A [`Violation::DownloadIncomplete`] unless the stay `outcome` read all of `node`'s data.
fn check_transfer(
    agent: usize,
    node: &NodeModel,
    outcome: &VisitOutcome,
    scenario: &ScenarioModel,
    options: &VerifyOptions,
    violations: &mut Vec<Violation>,
) {
    if !transfer_complete(outcome, node.data, scenario, options) {
        violations.push(Violation::DownloadIncomplete {
            agent,
            node: node.id.clone(),
            downloaded: outcome.downloaded,
            required: node.data,
        });
    }
}

/// Re-simulates the stay on segments `first..=last` against the node's motion.
#[allow(clippy::too_many_arguments)]
fn simulate_stay(
    segments: &[TimedSegment],
    first: usize,
    last: usize,
    node: usize,
    claim: usize,
    scenario: &ScenarioModel,
    required: f64,
    options: &VerifyOptions,
) -> VisitOutcome {
    let orbit = &scenario.nodes[node].orbit;
    let arrival = segments[first].start_time;
    let distance =
        (segments[first].segment.start_pose().position - orbit.position_at(arrival)).length();
    let (downloaded, completion) = integrate_transfer(
        &segments[first..=last],
        orbit,
        &scenario.rates,
        scenario.scale().time_step(options.time_step),
        required,
    );
    let (swept, swept_tolerance) = swept_angle(&segments[first..=last]);
    let time_jump = segments[first..=last].windows(2).any(|pair| {
        pair[1].start_time - pair[0].end_time > scenario.scale().time(pair[1].start_time)
    });
    VisitOutcome {
        claim,
        node,
        arrival,
        leave: segments[last].end_time,
        distance,
        downloaded,
        completion,
        swept,
        swept_tolerance,
        time_jump,
    }
}

/// The angle a stay turns on its circle (the sum of its arcs' `|sweep|`) and its rounding
/// tolerance ([`HEADING_TOLERANCE`] plus every arc's [`heading_slack`]), radians.
pub fn swept_angle(stay: &[TimedSegment]) -> (f64, f64) {
    stay.iter().fold(
        (0.0, HEADING_TOLERANCE),
        |(swept, tolerance), timed| match timed.segment {
            Segment::Arc(arc) => (
                swept + arc.sweep.abs(),
                tolerance + heading_slack(&timed.segment),
            ),
            Segment::Line(_) => (swept, tolerance),
        },
    )
}

/// The upload half of condition 3 and the end half of condition 4.
fn check_end(
    agent: usize,
    agent_plan: &AgentPlanModel,
    scenario: &ScenarioModel,
    options: &VerifyOptions,
    collected: f64,
    violations: &mut Vec<Violation>,
) -> Option<VisitOutcome> {
    let segments = &agent_plan.segments;
    let last_index = segments.len() - 1;
    let final_point = segments[last_index].segment.end_pose().position;
    // The end node: the one whose circle the last segment is driven on, else (a path that
    // ends as it reaches the circle, when there is nothing to upload) the one whose circle the
    // final point lies on. The claimed end node is preferred when several qualify.
    let ends: Vec<usize> = (0..scenario.nodes.len())
        .filter(|&i| scenario.nodes[i].role == NodeRole::End)
        .collect();
    let prefer_claimed = |candidates: Vec<usize>| {
        candidates
            .iter()
            .copied()
            .find(|&i| Some(i) == agent_plan.end_node)
            .or_else(|| candidates.first().copied())
    };
    let driven = prefer_claimed(
        ends.iter()
            .copied()
            .filter(|&i| on_orbit(&segments[last_index].segment, &scenario.nodes[i].orbit))
            .collect(),
    );
    let reached = || {
        prefer_claimed(
            ends.iter()
                .copied()
                .filter(|&i| on_circle(final_point, &scenario.nodes[i].orbit))
                .collect(),
        )
    };
    let Some(end_index) = driven.or_else(reached) else {
        violations.push(Violation::WrongEnd {
            agent,
            reason: format!(
                "the last segment ends at ({:.3}, {:.3}), not on an end node's circle",
                final_point.x, final_point.y
            ),
        });
        return None;
    };
    let end_node = &scenario.nodes[end_index];
    if let Some(claimed) = agent_plan.end_node
        && claimed != end_index
    {
        let claimed_id = scenario
            .nodes
            .get(claimed)
            .map_or_else(|| format!("#{claimed}"), |node| node.id.clone());
        violations.push(Violation::WrongEnd {
            agent,
            reason: format!(
                "the plan names end node {claimed_id} but the path ends on {}",
                end_node.id
            ),
        });
    }
    let outcome = if driven.is_some() {
        let first = (0..=last_index)
            .rev()
            .take_while(|&i| on_orbit(&segments[i].segment, &end_node.orbit))
            .last()
            .unwrap_or(last_index);
        simulate_stay(
            segments, first, last_index, end_index, 0, scenario, collected, options,
        )
    } else {
        touch_outcome(
            segments,
            end_index,
            0,
            segments[last_index].end_time,
            scenario,
        )
    };
    if !transfer_complete(&outcome, collected, scenario, options) {
        violations.push(Violation::UploadIncomplete {
            agent,
            node: end_node.id.clone(),
            uploaded: outcome.downloaded,
            required: collected,
        });
    }
    Some(outcome)
}

/// Whether the stay moved `required` bytes: up to the relative data tolerance, and up to what
/// the rate at arrival moves in one time tolerance (so an instant transfer at a huge rate,
/// shorter than the times' resolution, counts).
fn transfer_complete(
    outcome: &VisitOutcome,
    required: f64,
    scenario: &ScenarioModel,
    options: &VerifyOptions,
) -> bool {
    let instant =
        scenario.rates.rate_with_slack(outcome.distance) * scenario.scale().time(outcome.arrival);
    outcome.downloaded + instant >= required * (1.0 - options.data_tolerance)
}

/// Whether `p` lies on the orbit's circle (within [`on_circle_tolerance`]).
fn on_circle(p: glam::DVec2, orbit: &Orbit) -> bool {
    ((p - orbit.center).length() - orbit.radius).abs() <= on_circle_tolerance(orbit)
}

/// [`ON_CIRCLE_TOLERANCE`] times the orbit's radius, metres: relative to the scenario's scale,
/// since every node circle's radius is in `[Rmin, 2 Rmin]` (Assumption 1).
pub fn on_circle_tolerance(orbit: &Orbit) -> f64 {
    ON_CIRCLE_TOLERANCE * orbit.radius
}

/// The robot's position at time `t`: on the segment whose interval contains `t` (the last one
/// after the end), `None` before the first one starts.
fn position_at_time(segments: &[TimedSegment], t: f64, scale: Scale) -> Option<glam::DVec2> {
    let index = segments.partition_point(|s| s.end_time < t);
    segments
        .get(index)
        .or_else(|| segments.last())
        .filter(|s| s.start_time <= t + scale.time(t) || index > 0)
        .map(|s| s.position_at(t))
}

/// A zero-length stay: the robot touches the circle at time `t` and transfers nothing.
fn touch_outcome(
    segments: &[TimedSegment],
    node: usize,
    claim: usize,
    t: f64,
    scenario: &ScenarioModel,
) -> VisitOutcome {
    let orbit = &scenario.nodes[node].orbit;
    let distance = position_at_time(segments, t, scenario.scale())
        .map_or(f64::INFINITY, |p| (p - orbit.position_at(t)).length());
    VisitOutcome {
        claim,
        node,
        arrival: t,
        leave: t,
        distance,
        downloaded: 0.0,
        completion: Some(t),
        swept: 0.0,
        swept_tolerance: HEADING_TOLERANCE,
        time_jump: false,
    }
}

/// Whether a segment is driven on the orbit's circle in its rotation: an arc with the circle's
/// centre and radius (within [`on_circle_tolerance`]) whose sweep has the rotation's sign.
/// Zero-length segments lying on the circle count too (they do not interrupt a stay).
pub fn on_orbit(segment: &Segment, orbit: &Orbit) -> bool {
    match segment {
        Segment::Arc(arc) => {
            (arc.center - orbit.center).length() <= on_circle_tolerance(orbit)
                && (arc.radius - orbit.radius).abs() <= on_circle_tolerance(orbit)
                && (arc.sweep == 0.0 || arc.sweep.signum() == rotation_sign(orbit.rotation))
        }
        Segment::Line(line) => {
            line.length() == 0.0
                && ((line.from - orbit.center).length() - orbit.radius).abs()
                    <= on_circle_tolerance(orbit)
        }
    }
}

/// The maximal runs `(first, last)` of consecutive segments driven on the orbit's circle.
pub fn runs_on_orbit(segments: &[TimedSegment], orbit: &Orbit) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut current: Option<usize> = None;
    for (index, timed) in segments.iter().enumerate() {
        let on = on_orbit(&timed.segment, orbit);
        match (on, current) {
            (true, None) => current = Some(index),
            (false, Some(first)) => {
                runs.push((first, index - 1));
                current = None;
            }
            _ => {}
        }
    }
    if let Some(first) = current {
        runs.push((first, segments.len() - 1));
    }
    // A run of only zero-length pieces is a touch, not a stay.
    runs.retain(|&(first, last)| {
        segments[first..=last]
            .iter()
            .any(|timed| timed.segment.length() > 0.0)
    });
    runs
}

/// The maximal runs on the orbit's circle that touch the time window `[arrival, leave]`,
/// found by bisection on the segment times (a fast path: when the plan's times are not
/// ordered this may miss runs, and the caller falls back to [`runs_on_orbit`]).
fn runs_near(
    segments: &[TimedSegment],
    orbit: &Orbit,
    arrival: f64,
    leave: f64,
    scale: Scale,
) -> Vec<(usize, usize)> {
    let slack = scale.time(leave.abs().max(arrival.abs()));
    let lo = segments.partition_point(|s| s.end_time < arrival - slack);
    let hi = segments.partition_point(|s| s.start_time <= leave + slack);
    let mut runs = Vec::new();
    let mut index = lo;
    while index < hi.min(segments.len()) {
        if !on_orbit(&segments[index].segment, orbit) {
            index += 1;
            continue;
        }
        let mut first = index;
        while first > 0 && on_orbit(&segments[first - 1].segment, orbit) {
            first -= 1;
        }
        let mut last = index;
        while last + 1 < segments.len() && on_orbit(&segments[last + 1].segment, orbit) {
            last += 1;
        }
        if segments[first..=last]
            .iter()
            .any(|s| s.segment.length() > 0.0)
        {
            runs.push((first, last));
        }
        index = last + 1;
    }
    runs
}

/// Integrates `rate(distance(robot, node))` over the segments' reported times with midpoint
/// steps of at most `time_step` (exactly splitting each segment's interval), using the node's
/// re-simulated position at each step. Distances get [`Staircase::slack`] at zone bounds.
///
/// # Returns
/// The data transferred (bytes) and the time at which it first reaches `required`
/// (interpolated within the step), `None` if it never does.
pub fn integrate_transfer(
    segments: &[TimedSegment],
    orbit: &Orbit,
    rates: &Staircase,
    time_step: f64,
    required: f64,
) -> (f64, Option<f64>) {
    let total_time: f64 = segments
        .iter()
        .map(|s| (s.end_time - s.start_time).max(0.0))
        .sum();
    // Bound the work for hostile plans: at most MAX_STEPS_PER_SESSION steps in all.
    let step = time_step.max(total_time / MAX_STEPS_PER_SESSION as f64);
    let mut transferred = 0.0;
    let mut completion = (required <= 0.0).then(|| segments.first().map_or(0.0, |s| s.start_time));
    for timed in segments {
        let duration = timed.end_time - timed.start_time;
        if duration.is_nan() || duration <= 0.0 {
            continue;
        }
        let steps = (duration / step).ceil().max(1.0);
        let h = duration / steps;
        // `steps` is at most MAX_STEPS_PER_SESSION + 1 per segment, so the cast is exact.
        for k in 0..steps as u64 {
            let t0 = timed.start_time + k as f64 * h;
            let t = t0 + 0.5 * h;
            let distance: f64 = (timed.position_at(t) - orbit.position_at(t)).length();
            let rate = rates.rate_with_slack(distance);
            if completion.is_none() && rate > 0.0 && transferred + rate * h >= required {
                completion = Some(t0 + (required - transferred) / rate);
            }
            transferred += rate * h;
        }
    }
    (transferred, completion)
}

/// The run that overlaps the claimed interval the most (ties: the earliest), or the run that
/// starts closest to the claimed arrival when none overlaps within tolerance.
fn best_run<'a>(
    segments: &[TimedSegment],
    runs: &'a [(usize, usize)],
    arrival: f64,
    leave: f64,
    scale: Scale,
) -> Option<&'a (usize, usize)> {
    let overlap = |&(first, last): &(usize, usize)| {
        let start = segments[first].start_time.max(arrival);
        let end = segments[last].end_time.min(leave);
        end - start
    };
    let mut best: Option<(&(usize, usize), f64)> = None;
    for run in runs {
        let amount = overlap(run);
        if amount >= -scale.time(arrival) && best.is_none_or(|(_, b)| amount > b) {
            best = Some((run, amount));
        }
    }
    best.map(|(run, _)| run)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::{Arc, Line};
    use glam::DVec2;

    fn timed(segment: Segment) -> TimedSegment {
        TimedSegment {
            segment,
            start_time: 0.0,
            end_time: 0.0,
        }
    }

    #[test]
    fn loops_are_the_whole_turns_of_the_stay() {
        let tolerance = 1e-6;
        for loops in 0..5_u32 {
            let whole = TAU * f64::from(loops);
            for partial in [0.1, 1.0, std::f64::consts::PI, TAU - 0.1] {
                let swept = whole + partial;
                assert!(loops_agree(loops, swept, tolerance), "{loops} + {partial}");
                assert!(!loops_agree(loops + 1, swept, tolerance));
                if loops > 0 {
                    assert!(!loops_agree(loops - 1, swept, tolerance));
                }
            }
        }
        // At a whole number of turns the partial turn is nothing or a full turn: both pass,
        // up to the tolerance on either side, and nothing beyond it.
        for swept in [2.0 * TAU, 2.0 * TAU + 0.5e-6, 2.0 * TAU - 0.5e-6] {
            assert!(loops_agree(2, swept, tolerance) && loops_agree(1, swept, tolerance));
            assert!(!loops_agree(3, swept, tolerance) && !loops_agree(0, swept, tolerance));
        }
        assert!(!loops_agree(2, 2.0 * TAU - 2e-6, tolerance));
        assert!(!loops_agree(1, 2.0 * TAU + 2e-6, tolerance));
        assert!(loops_agree(0, 0.0, tolerance) && !loops_agree(1, 0.0, tolerance));
        // Nothing agrees with a non-finite stay.
        assert!(!loops_agree(0, f64::NAN, tolerance));
        assert!(!loops_agree(u32::MAX, f64::INFINITY, tolerance));
    }

    #[test]
    fn swept_angle_sums_the_arcs_of_the_stay() {
        let arc = |start_angle: f64, sweep: f64| {
            timed(Segment::Arc(Arc {
                center: DVec2::new(3.0, 4.0),
                radius: 5.0,
                start_angle,
                sweep,
            }))
        };
        let point = timed(Segment::Line(Line {
            from: DVec2::new(8.0, 4.0),
            to: DVec2::new(8.0, 4.0),
        }));
        let stay = [arc(0.0, -1.5), point, arc(-1.5, -TAU)];
        let (swept, tolerance) = swept_angle(&stay);
        assert_eq!(swept, 1.5 + TAU);
        let slack = heading_slack(&stay[0].segment) + heading_slack(&stay[2].segment);
        assert_eq!(tolerance, HEADING_TOLERANCE + slack);
        assert!(tolerance < 2.0 * HEADING_TOLERANCE);
        assert_eq!(swept_angle(&[]), (0.0, HEADING_TOLERANCE));
    }
}
