//! The S-jogs of a plan as the time-buffer checks read them (issue 29, docs/verify.md "Time
//! buffers"): three arcs of role `jog`, what they add, what they can give shortened to
//! nothing and take grown in place.

use std::f64::consts::{FRAC_PI_2, PI};

use datamule_format::SegmentRole;
use glam::DVec2;

use crate::checks::team::excursion;
use crate::distance::distance_segment_polygon;
use crate::model::{ScenarioModel, TimedSegment};
use crate::path::{Arc, Line, Segment};
use crate::tolerance::{HEADING_TOLERANCE, Scale, heading_slack, rounding_slack};
use crate::violation::Violation;

/// The largest first turn of a jog, radians (`0.9 π`, as the planner's geometry).
pub const MAX_JOG_TURN: f64 = 0.9 * PI;

/// Relative tolerance on the three turns of a jog (`θ`, `2θ`, `θ`).
const JOG_TURN_TOLERANCE: f64 = 1e-6;

/// One S-jog of a leg: three arcs of role `jog`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jog {
    /// Index of its first arc.
    pub first: usize,
    /// The arcs' radius, metres.
    pub radius: f64,
    /// The first turn `θ`, radians.
    pub turn: f64,
    /// The first arc's turn sense, `±1`.
    pub side: f64,
    /// The first arc's start point (on the base line).
    pub start: DVec2,
    /// The base line's heading, radians.
    pub heading: f64,
}

impl Jog {
    /// The extra length `4 r (θ − sin θ)`, metres.
    pub fn extra(&self) -> f64 {
        jog_extra(self.radius, self.turn)
    }

    /// The unit vector along the base line.
    pub fn along(&self) -> DVec2 {
        DVec2::from_angle(self.heading)
    }

    /// The midpoint of the footprint: `start + 2 r sin θ` along the base line.
    pub fn centre(&self) -> DVec2 {
        self.start + self.along() * (0.5 * jog_footprint(self.radius, self.turn))
    }
}

/// `4 r (θ − sin θ)`: what a jog of first turn `θ` adds to its line.
pub fn jog_extra(radius: f64, turn: f64) -> f64 {
    4.0 * radius * (turn - turn.sin())
}

/// `4 r sin θ`: the length of line a jog of first turn `θ` replaces.
pub fn jog_footprint(radius: f64, turn: f64) -> f64 {
    4.0 * radius * turn.sin()
}

/// The first turn `θ ≤` [`MAX_JOG_TURN`] with `4 r (θ − sin θ) = extra` (bisection), `None`
/// when `extra` needs more.
pub fn jog_turn(radius: f64, extra: f64) -> Option<f64> {
    if !(extra.is_finite() && radius > 0.0 && radius.is_finite()) {
        return None;
    }
    if extra <= 0.0 {
        return Some(0.0);
    }
    if extra > jog_extra(radius, MAX_JOG_TURN) {
        return None;
    }
    let (mut low, mut high) = (0.0, MAX_JOG_TURN);
    for _ in 0..100 {
        let middle = 0.5 * (low + high);
        if jog_extra(radius, middle) < extra {
            low = middle;
        } else {
            high = middle;
        }
    }
    Some(high)
}

/// The three arcs of the jog of first turn `turn` and sense `side` starting at `start` heading
/// `heading`.
pub fn jog_arcs(start: DVec2, heading: f64, radius: f64, turn: f64, side: f64) -> [Arc; 3] {
    let mut position = start;
    let mut direction = heading;
    let sweeps = [side * turn, -side * 2.0 * turn, side * turn];
    sweeps.map(|sweep| {
        let sense = if sweep < 0.0 { -1.0 } else { 1.0 };
        let arc = Arc {
            center: position + radius * DVec2::from_angle(direction + sense * FRAC_PI_2),
            radius,
            start_angle: direction - sense * FRAC_PI_2,
            sweep,
        };
        let end = Segment::Arc(arc).end_pose();
        position = end.position;
        direction = end.heading;
        arc
    })
}

/// The jogs among `segments[range]`; groups of role-`jog` arcs that are not an S-jog are
/// reported as [`Violation::JogMalformed`] and left out.
pub(crate) fn jogs_in(
    agent: usize,
    segments: &[TimedSegment],
    roles: &[SegmentRole],
    range: std::ops::Range<usize>,
    scale: Scale,
    violations: &mut Vec<Violation>,
) -> Vec<Jog> {
    let mut jogs = Vec::new();
    let mut index = range.start;
    while index < range.end {
        if roles.get(index) != Some(&SegmentRole::Jog) {
            index += 1;
            continue;
        }
        let group_end = (index..range.end)
            .take_while(|&i| roles.get(i) == Some(&SegmentRole::Jog))
            .last()
            .map_or(index + 1, |last| last + 1);
        let arcs: Vec<Option<Arc>> = (index..group_end.min(index + 3))
            .map(|i| match segments[i].segment {
                Segment::Arc(arc) => Some(arc),
                Segment::Line(_) => None,
            })
            .collect();
        match jog_shape(&arcs, scale) {
            Ok(jog) => {
                jogs.push(Jog {
                    first: index,
                    ..jog
                });
                index += 3;
            }
            Err(reason) => {
                violations.push(Violation::JogMalformed {
                    agent,
                    segment: index,
                    reason,
                });
                index = group_end;
            }
        }
    }
    jogs
}

/// The S-jog the arcs form (its `first` left 0), or why they form none.
fn jog_shape(arcs: &[Option<Arc>], scale: Scale) -> Result<Jog, String> {
    let [Some(a), Some(b), Some(c)] = arcs else {
        return Err("a jog is three arcs of role jog".into());
    };
    let radius = a.radius;
    let length_tolerance = scale.position();
    if (b.radius - radius).abs() > length_tolerance || (c.radius - radius).abs() > length_tolerance
    {
        return Err(format!(
            "radii {}, {}, {} differ",
            a.radius, b.radius, c.radius
        ));
    }
    let turn = a.sweep.abs();
    let slack = HEADING_TOLERANCE
        + JOG_TURN_TOLERANCE * turn
        + heading_slack(&Segment::Arc(*a))
        + heading_slack(&Segment::Arc(*b))
        + heading_slack(&Segment::Arc(*c));
    let senses_alternate = a.sweep.signum() == c.sweep.signum()
        && b.sweep.signum() == -a.sweep.signum()
        && a.sweep != 0.0;
    if !senses_alternate
        || (b.sweep.abs() - 2.0 * turn).abs() > 2.0 * slack
        || (c.sweep.abs() - turn).abs() > slack
        || turn > PI + slack
    {
        return Err(format!(
            "turns {:.6}, {:.6}, {:.6} rad are not θ, −2θ, θ with 0 < θ ≤ π",
            a.sweep, b.sweep, c.sweep
        ));
    }
    let start = Segment::Arc(*a).start_pose();
    Ok(Jog {
        first: 0,
        radius,
        turn,
        side: a.turn_sign(),
        start: start.position,
        heading: start.heading,
    })
}

/// How far the straight pieces next to the jog run along its base line from its ends: before
/// its first arc (walking back) and after its last (walking on), metres. Zero-length pieces are
/// passed over; the walk stops at the first piece that is not a line on the base line heading
/// the same way.
fn line_room(segments: &[TimedSegment], jog: &Jog, scale: Scale) -> (f64, f64) {
    let along = jog.along();
    let on_base = |line: &Line, slack: f64| {
        let off = |p: DVec2| (p - jog.start).perp_dot(along).abs();
        let reach = (line.from - jog.start)
            .length()
            .max((line.to - jog.start).length());
        let tolerance = scale.position() + slack + HEADING_TOLERANCE * reach;
        off(line.from) <= tolerance
            && off(line.to) <= tolerance
            && (line.to - line.from).dot(along) >= 0.0
    };
    let walk = |indices: &mut dyn Iterator<Item = usize>| {
        let mut room = 0.0;
        for i in indices {
            let timed = &segments[i];
            match timed.segment {
                Segment::Line(line) if line.length() == 0.0 => {}
                Segment::Line(line) if on_base(&line, rounding_slack(&timed.segment)) => {
                    room += line.length();
                }
                _ => break,
            }
        }
        room
    };
    let before = walk(&mut (0..jog.first).rev());
    let after = walk(&mut (jog.first + 3..segments.len()));
    (before, after)
}

/// Why `pieces` cannot be driven: the first safety hull one enters (deeper than the hull
/// tolerance) or the field it leaves.
fn blocked(pieces: &[Segment], scenario: &ScenarioModel) -> Option<String> {
    let scale = scenario.scale();
    for piece in pieces {
        for hull in &scenario.hulls {
            let depth = hull.inflation - distance_segment_polygon(piece, &hull.core);
            if depth > scale.hull() {
                return Some(format!(
                    "enters the safety hull of obstacle {} by {depth:.3e} m",
                    hull.obstacle + 1
                ));
            }
        }
        if let Some(field) = scenario.field {
            let outside = excursion(piece, field);
            if outside > scale.distance() {
                return Some(format!("leaves the field by {outside:.6} m"));
            }
        }
    }
    None
}

/// Why the jog cannot take `grow` metres more in place (same base line, centre and side), or
/// `None` when it can: the turn it needs, the line it needs on each side of its centre, the
/// hulls and the field.
pub fn grown_jog_problem(
    segments: &[TimedSegment],
    jog: &Jog,
    grow: f64,
    scenario: &ScenarioModel,
) -> Option<String> {
    let scale = scenario.scale();
    let extra = jog.extra() + grow;
    let Some(turn) = jog_turn(jog.radius, extra) else {
        return Some(format!(
            "grown by {grow:.6} m to {extra:.6} m it needs a first turn beyond 0.9π"
        ));
    };
    let half_now = 0.5 * jog_footprint(jog.radius, jog.turn);
    let half = 0.5 * jog_footprint(jog.radius, turn);
    let (before, after) = line_room(segments, jog, scale);
    let tolerance = scale.position();
    if half > half_now + before + tolerance || half > half_now + after + tolerance {
        return Some(format!(
            "grown by {grow:.6} m it needs {half:.6} m of line on each side of its centre, \
             the line gives {:.6} m before and {:.6} m after",
            half_now + before,
            half_now + after
        ));
    }
    let along = jog.along();
    let centre = jog.centre();
    let enter = centre - along * half;
    let mut pieces: Vec<Segment> = jog_arcs(enter, jog.heading, jog.radius, turn, jog.side)
        .into_iter()
        .map(Segment::Arc)
        .collect();
    // A grown jog with a shorter footprint (a first turn past π/2) leaves some base line.
    if half < half_now {
        pieces.push(Segment::Line(Line {
            from: jog.start,
            to: enter,
        }));
        pieces.push(Segment::Line(Line {
            from: centre + along * half,
            to: centre + along * half_now,
        }));
    }
    blocked(&pieces, scenario).map(|why| format!("grown by {grow:.6} m it {why}"))
}

/// Why the jog cannot be shortened to nothing: its footprint line enters a hull or leaves
/// the field.
pub(crate) fn shortened_jog_problem(jog: &Jog, scenario: &ScenarioModel) -> Option<String> {
    let line = Line {
        from: jog.start,
        to: jog.start + jog.along() * jog_footprint(jog.radius, jog.turn),
    };
    blocked(&[Segment::Line(line)], scenario).map(|why| format!("shortened, its footprint {why}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::angle_difference;

    #[test]
    fn jog_turn_inverts_the_extra() {
        for turn in [0.01, 0.5, 1.3, 2.0, MAX_JOG_TURN] {
            let extra = jog_extra(4.0, turn);
            let solved = jog_turn(4.0, extra).unwrap();
            assert!((solved - turn).abs() < 1e-9, "{turn}: {solved}");
        }
        assert_eq!(jog_turn(4.0, 0.0), Some(0.0));
        assert_eq!(jog_turn(4.0, jog_extra(4.0, MAX_JOG_TURN) * 1.001), None);
        assert_eq!(jog_turn(4.0, f64::NAN), None);
        assert_eq!(jog_turn(0.0, 1.0), None);
    }

    #[test]
    fn jog_arcs_rejoin_the_base_line() {
        for side in [1.0, -1.0] {
            let arcs = jog_arcs(DVec2::new(1.0, 2.0), 0.3, 4.0, 1.1, side);
            let mut length = 0.0;
            let mut pose = Segment::Arc(arcs[0]).start_pose();
            assert!((pose.position - DVec2::new(1.0, 2.0)).length() < 1e-12);
            assert!((pose.heading - 0.3).abs() < 1e-12);
            for arc in arcs {
                let piece = Segment::Arc(arc);
                assert!((piece.start_pose().position - pose.position).length() < 1e-12);
                pose = piece.end_pose();
                length += piece.length();
            }
            let footprint = jog_footprint(4.0, 1.1);
            let expected = DVec2::new(1.0, 2.0) + DVec2::from_angle(0.3) * footprint;
            assert!((pose.position - expected).length() < 1e-9);
            assert!((angle_difference(pose.heading, 0.3)).abs() < 1e-9);
            assert!((length - footprint - jog_extra(4.0, 1.1)).abs() < 1e-9);
            let shape = jog_shape(&arcs.map(Some), Scale::UNIT).unwrap();
            assert_eq!(shape.side, side);
            assert!((shape.turn - 1.1).abs() < 1e-12);
        }
    }

    #[test]
    fn malformed_jogs_are_named() {
        let arcs = jog_arcs(DVec2::ZERO, 0.0, 4.0, 1.0, 1.0);
        let mut bent = arcs;
        bent[1].sweep *= 0.9;
        assert!(jog_shape(&bent.map(Some), Scale::UNIT).is_err());
        let mut wide = arcs;
        wide[2].radius = 5.0;
        assert!(jog_shape(&wide.map(Some), Scale::UNIT).is_err());
        assert!(jog_shape(&[Some(arcs[0]), Some(arcs[1])], Scale::UNIT).is_err());
    }
}
