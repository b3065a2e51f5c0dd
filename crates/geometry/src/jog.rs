//! Lengthening a straight piece by a chosen amount, for a car that cannot slow down: the S-jog.
//!
//! A constant-speed car is delayed by driving further. On a straight line it can swerve to one
//! side and back: turn by `θ` on a circle of radius `r`, turn back by `2θ`, turn by `θ` again.
//! The three arcs leave the line and rejoin it with the line's heading, `4 r sin θ` further on;
//! they are `4 r θ` long, so the jog adds `4 r (θ − sin θ)`, which grows continuously from 0
//! (where a whole waiting loop adds a full circle). The swerve reaches `2 r (1 − cos θ)` off
//! the line.
//!
//! ```
//! use datamule_geometry::{jog_extra, jogged_line, Line, Path, Rotation};
//! use glam::DVec2;
//! let line = Line { from: DVec2::ZERO, to: DVec2::new(30.0, 0.0) };
//! let pieces = jogged_line(&line, 1.5, 4.0, Rotation::CounterClockwise, 15.0).unwrap();
//! let path = Path::new(pieces);
//! assert!((path.length() - 31.5).abs() < 1e-9);
//! assert!(path.max_position_gap() < 1e-9 && path.max_heading_gap() < 1e-9);
//! assert!((path.segments.last().unwrap().end_pose().position - line.to).length() < 1e-9);
//! # let _ = jog_extra(4.0, 0.5);
//! ```

use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec2;

use crate::{Arc, Line, Rotation, Segment, heading_of};

/// The largest turn `θ` of a jog's first arc. Beyond `π` the arcs would close on themselves;
/// at `0.9 π` a jog adds up to `4 r (0.9 π − sin 0.9 π) ≈ 10.1 r` (more than a full loop of
/// radius `r`) and needs `4 r sin 0.9 π ≈ 1.24 r` of line.
pub const MAX_JOG_TURN: f64 = 0.9 * PI;

/// Line left beside a jog shorter than this (metres) is dropped: a piece a few ulps long has a
/// heading set by rounding. Dropping it moves the path's end by at most this much.
pub const JOG_SLIVER: f64 = 1e-9;

/// The length a jog of first turn `turn` (radians, `0 ≤ turn ≤ π`) on arcs of radius `radius`
/// adds to a line: `4 r (θ − sin θ)`.
pub fn jog_extra(radius: f64, turn: f64) -> f64 {
    4.0 * radius * (turn - turn.sin())
}

/// The length of line a jog of first turn `turn` replaces: `4 r sin θ`.
pub fn jog_footprint(radius: f64, turn: f64) -> f64 {
    4.0 * radius * turn.sin()
}

/// The first turn `θ` of the jog that adds `extra` metres on arcs of radius `radius`, or
/// `None` when `extra` is not positive and finite or needs more than [`MAX_JOG_TURN`].
pub fn jog_turn(radius: f64, extra: f64) -> Option<f64> {
    if !(extra > 0.0 && extra.is_finite() && radius > 0.0 && radius.is_finite()) {
        return None;
    }
    if extra > jog_extra(radius, MAX_JOG_TURN) {
        return None;
    }
    // `θ − sin θ` increases on [0, π]: bisection, then two Newton steps for the last bits.
    let (mut low, mut high) = (0.0, MAX_JOG_TURN);
    for _ in 0..60 {
        let middle = 0.5 * (low + high);
        if jog_extra(radius, middle) < extra {
            low = middle;
        } else {
            high = middle;
        }
    }
    let mut turn = 0.5 * (low + high);
    for _ in 0..2 {
        let slope = 4.0 * radius * (1.0 - turn.cos());
        if slope > 0.0 {
            turn = (turn - (jog_extra(radius, turn) - extra) / slope).clamp(low, high);
        }
    }
    Some(turn)
}

/// `line` made `extra` metres longer by a jog whose arcs have radius `radius`, the first
/// turning `first`, centred `at` metres from `line.from`: the line up to the jog, its three
/// arcs, the line on (pieces no longer than [`JOG_SLIVER`] dropped). Same start and end poses
/// as `line`.
///
/// `None` when no such jog exists ([`jog_turn`]) or it does not fit between the ends.
pub fn jogged_line(
    line: &Line,
    extra: f64,
    radius: f64,
    first: Rotation,
    at: f64,
) -> Option<Vec<Segment>> {
    jogged_line_turning(line, jog_turn(radius, extra)?, radius, first, at)
}

/// [`jogged_line`] for the jog of first turn `turn` ([`jog_turn`] of the extra), for callers
/// that try many placements of one jog.
pub fn jogged_line_turning(
    line: &Line,
    turn: f64,
    radius: f64,
    first: Rotation,
    at: f64,
) -> Option<Vec<Segment>> {
    let length = line.length();
    let half = 0.5 * jog_footprint(radius, turn);
    // A jog flush with an end may overrun it by rounding: up to a sliver is allowed.
    if !(at - half >= -JOG_SLIVER && at + half <= length + JOG_SLIVER) {
        return None;
    }
    let heading = heading_of(line.to - line.from);
    let along = DVec2::from_angle(heading);
    let enter = line.from + along * (at - half).max(0.0);
    let leave = line.from + along * (at + half).min(length);
    let sign = first.sign();
    let arcs = [sign * turn, -sign * 2.0 * turn, sign * turn];
    let mut pieces = Vec::with_capacity(5);
    pieces.push(Segment::Line(Line {
        from: line.from,
        to: enter,
    }));
    let (mut position, mut direction) = (enter, heading);
    for sweep in arcs {
        let arc = arc_from(position, direction, radius, sweep);
        let end = arc.end_pose();
        pieces.push(Segment::Arc(arc));
        position = end.position;
        direction = end.heading;
    }
    // The arcs end on the line's pose at `leave` up to rounding; the last line starts there.
    debug_assert!((position - leave).length() < 1e-6);
    pieces.push(Segment::Line(Line {
        from: leave,
        to: line.to,
    }));
    pieces.retain(|piece| piece.length() > JOG_SLIVER);
    Some(pieces)
}

/// The arc of radius `radius` and signed `sweep` that starts at `position` heading `heading`.
fn arc_from(position: DVec2, heading: f64, radius: f64, sweep: f64) -> Arc {
    let side = if sweep < 0.0 { -1.0 } else { 1.0 };
    let normal = DVec2::from_angle(heading + side * FRAC_PI_2);
    let center = position + normal * radius;
    let start_angle = heading_of(position - center);
    Arc {
        center,
        radius,
        start_angle,
        sweep,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Path;
    use proptest::prelude::*;

    proptest! {
        /// A jog keeps the line's end poses, adds exactly `extra`, is smooth with a continuous
        /// heading, turns on `radius` only and swerves no further than `2 r (1 − cos θ)`.
        #[test]
        fn a_jog_adds_its_extra_and_keeps_the_ends(
            x in -50.0..50.0f64, y in -50.0..50.0f64, heading in -PI..PI,
            length in 20.0..80.0f64, radius in 1.0..8.0f64, share in 0.01..1.0f64,
            at in 0.0..1.0f64, ccw in any::<bool>(),
        ) {
            let from = DVec2::new(x, y);
            let line = Line { from, to: from + DVec2::from_angle(heading) * length };
            let extra = share * jog_extra(radius, MAX_JOG_TURN);
            let turn = jog_turn(radius, extra).unwrap();
            prop_assert!((jog_extra(radius, turn) - extra).abs() <= 1e-9 * extra.max(1.0));
            let footprint = jog_footprint(radius, turn);
            let at = 0.5 * footprint + at * (length - footprint).max(0.0);
            let rotation = if ccw { Rotation::CounterClockwise } else { Rotation::Clockwise };
            let Some(pieces) = jogged_line(&line, extra, radius, rotation, at) else {
                prop_assert!(footprint > length);
                return Ok(());
            };
            let path = Path::new(pieces.clone());
            prop_assert!((path.length() - (length + extra)).abs() <= 1e-9 * (length + extra));
            prop_assert!(path.max_position_gap() <= 1e-9);
            prop_assert!(path.max_heading_gap() <= 1e-9);
            let first = pieces.first().unwrap().start_pose();
            let last = pieces.last().unwrap().end_pose();
            prop_assert!((first.position - line.from).length() <= 1e-9);
            prop_assert!((last.position - line.to).length() <= 1e-9);
            prop_assert!(crate::angle_difference(last.heading, heading).abs() <= 1e-9);
            let normal = DVec2::from_angle(heading + FRAC_PI_2);
            let reach = 2.0 * radius * (1.0 - turn.cos());
            for piece in &pieces {
                if let Segment::Arc(arc) = piece {
                    prop_assert_eq!(arc.radius, radius);
                }
                for step in 0..=20 {
                    let point = piece.pose_at(piece.length() * f64::from(step) / 20.0).position;
                    let off = (point - from).dot(normal) * rotation.sign();
                    prop_assert!(off >= -1e-9 && off <= reach + 1e-9, "off {} reach {}", off, reach);
                }
            }
        }
    }

    #[test]
    fn no_jog_for_nothing_too_much_or_no_room() {
        let line = Line {
            from: DVec2::ZERO,
            to: DVec2::new(10.0, 0.0),
        };
        assert!(jog_turn(4.0, 0.0).is_none());
        assert!(jog_turn(4.0, f64::NAN).is_none());
        assert!(jog_turn(4.0, jog_extra(4.0, MAX_JOG_TURN) * 1.01).is_none());
        // 1 m on radius 4 needs about 10.5 m of line.
        assert!(jogged_line(&line, 1.0, 4.0, Rotation::Clockwise, 5.0).is_none());
        assert!(jogged_line(&line, 0.1, 4.0, Rotation::Clockwise, 5.0).is_some());
    }

    /// A jog flush with either end of its line leaves no sliver of line behind: a line a few
    /// ulps long has a heading set by rounding, which would break the heading's continuity.
    #[test]
    fn a_jog_flush_with_an_end_leaves_no_sliver() {
        let mut flush_ends = 0;
        for step in 0..400 {
            let heading = f64::from(step) * 0.0157;
            let from = DVec2::new(-3.2 + f64::from(step) * 0.11, 7.9);
            let length = 20.0 + f64::from(step) * 0.137;
            let line = Line {
                from,
                to: from + DVec2::from_angle(heading) * length,
            };
            let length = line.length();
            let turn = jog_turn(4.0, 0.5 + f64::from(step % 37)).unwrap();
            let footprint = jog_footprint(4.0, turn);
            for at in [0.5 * footprint, 0.5 * footprint + (length - footprint)] {
                let pieces =
                    jogged_line_turning(&line, turn, 4.0, Rotation::Clockwise, at).expect("fits");
                flush_ends += 1;
                assert!(pieces.iter().all(|piece| piece.length() > JOG_SLIVER));
                let path = Path::new(pieces);
                assert!(path.max_heading_gap() < 1e-9, "step {step} at {at}");
                assert!(path.max_position_gap() < 1e-9);
            }
        }
        assert_eq!(flush_ends, 800);
    }
}
