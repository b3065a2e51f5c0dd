//! World metres to SVG pixels: the [`Frame`](crate::svg::Frame), the canvas size, and path data for segments, arcs
//! and safety hulls.
//!
//! World coordinates are metres with `y` up; the SVG's `y` points down, so `y` is flipped. The flip
//! keeps what is seen: a counter-clockwise arc in the world is counter-clockwise on screen, which
//! is SVG sweep flag 0 (SVG's flag 1 is clockwise on screen).

use std::f64::consts::{PI, TAU};
use std::fmt::Write as _;

use datamule::geometry::{Arc, SafetyHull, Segment};
use glam::DVec2;

/// Width of the drawing area (the field), pixels.
pub const DRAWING_SIZE: f64 = 800.0;
/// Margin around the field, pixels.
pub const MARGIN: f64 = 30.0;
/// Width of the legend column right of the field, pixels.
pub const LEGEND_WIDTH: f64 = 280.0;
/// Arcs with `|sweep|` within this of a full turn (radians) count as full loops.
pub const FULL_TURN_TOLERANCE: f64 = 1e-9;

/// Maps world metres (y up) to SVG pixels (y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Pixels per metre.
    pub scale: f64,
    /// Field height, metres.
    pub height: f64,
    /// Margin, pixels.
    pub margin: f64,
}

impl Frame {
    /// The frame of a `width × height` metre field drawn [`DRAWING_SIZE`] pixels on its longer
    /// side.
    pub fn for_field(width: f64, height: f64) -> Frame {
        Frame {
            scale: DRAWING_SIZE / width.max(height),
            height,
            margin: MARGIN,
        }
    }

    /// The pixel position of world point `p`.
    pub fn point(&self, p: DVec2) -> DVec2 {
        DVec2::new(
            self.margin + p.x * self.scale,
            self.margin + (self.height - p.y) * self.scale,
        )
    }

    /// A length in pixels.
    pub fn length(&self, metres: f64) -> f64 {
        metres * self.scale
    }
}

/// The pixel size of the whole picture (field, margins and legend).
pub fn canvas_size(frame: &Frame, width: f64, height: f64) -> (f64, f64) {
    (
        frame.length(width) + 2.0 * frame.margin + LEGEND_WIDTH,
        frame.length(height) + 2.0 * frame.margin,
    )
}

/// The SVG path data (`d`) of a sequence of segments starting with a move to the first point.
pub fn segments_path_data(segments: &[Segment], frame: &Frame) -> String {
    let mut d = String::new();
    let mut last: Option<DVec2> = None;
    for segment in segments {
        let start = segment.start_pose().position;
        let needs_move = last.is_none_or(|p| p.distance(start) > 1e-6);
        if needs_move {
            let p = frame.point(start);
            let _ = write!(d, "M {:.2} {:.2} ", p.x, p.y);
        }
        match segment {
            Segment::Line(line) => {
                let p = frame.point(line.to);
                let _ = write!(d, "L {:.2} {:.2} ", p.x, p.y);
            }
            Segment::Arc(arc) => d.push_str(&arc_commands(arc, frame)),
        }
        last = Some(segment.end_pose().position);
    }
    d.trim_end().to_string()
}

/// The full turns of an arc (a sweep within [`FULL_TURN_TOLERANCE`] of a whole number of turns
/// counts as that many), and the remaining sweep magnitude, radians.
///
/// # Examples
/// ```
/// use datamule_cli::svg::full_turns;
/// use datamule::geometry::Arc;
/// let arc = Arc { center: glam::DVec2::ZERO, radius: 1.0, start_angle: 0.0, sweep: -7.0 };
/// let (turns, rest) = full_turns(&arc);
/// assert_eq!(turns, 1.0);
/// assert!((rest - (7.0 - std::f64::consts::TAU)).abs() < 1e-12);
/// ```
pub fn full_turns(arc: &Arc) -> (f64, f64) {
    let magnitude = arc.sweep.abs();
    let full_loops = (magnitude / TAU).floor();
    let remainder = magnitude - full_loops * TAU;
    if remainder > TAU - FULL_TURN_TOLERANCE {
        (full_loops + 1.0, 0.0)
    } else {
        (full_loops, remainder)
    }
}

/// SVG `A` commands for an arc from its start point (the current point). An arc of one or more
/// full turns is drawn as one full circle (two half-circle commands, since one `A` cannot draw a
/// full circle), whatever the number of turns — more would only retrace it and make the output
/// grow with the download time — plus the remainder with the right large-arc flag. The figure
/// labels the number of turns ([`crate::svg::plan_svg`]).
pub fn arc_commands(arc: &Arc, frame: &Frame) -> String {
    let mut d = String::new();
    let radius = frame.length(arc.radius);
    // World counter-clockwise stays counter-clockwise on screen, which is SVG sweep flag 0.
    let sweep_flag = u8::from(arc.sweep < 0.0);
    let sign = arc.sweep.signum();
    let (full_loops, remainder) = full_turns(arc);
    let mut angle = arc.start_angle;
    let command = |angle_to: f64, large: u8, d: &mut String| {
        let p = frame.point(arc.center + arc.radius * DVec2::from_angle(angle_to));
        let _ = write!(
            d,
            "A {radius:.2} {radius:.2} 0 {large} {sweep_flag} {:.2} {:.2} ",
            p.x, p.y
        );
    };
    if full_loops >= 1.0 {
        command(angle + sign * PI, 0, &mut d);
        command(angle + sign * TAU, 0, &mut d);
        // The remainder starts where the last turn ends (the same point, up to rounding).
        angle += sign * TAU * full_loops;
    }
    if remainder > 0.0 {
        command(angle + sign * remainder, u8::from(remainder > PI), &mut d);
    }
    d
}

/// The SVG path data of a safety hull: straight edges offset by the corner radius, joined by
/// corner arcs.
pub fn hull_path(hull: &SafetyHull, frame: &Frame) -> String {
    let corners = &hull.corners;
    let radius = hull.corner_radius;
    let r = frame.length(radius);
    let mut d = String::new();
    if corners.len() == 1 {
        let left = frame.point(corners[0] - DVec2::new(radius, 0.0));
        let right = frame.point(corners[0] + DVec2::new(radius, 0.0));
        let _ = write!(
            d,
            "M {:.2} {:.2} A {r:.2} {r:.2} 0 0 1 {:.2} {:.2} A {r:.2} {r:.2} 0 0 1 {:.2} {:.2} Z",
            left.x, left.y, right.x, right.y, left.x, left.y
        );
        return d;
    }
    let n = corners.len();
    // Outward normal of the edge from corner i to corner i + 1 (corners are counter-clockwise).
    let normal = |i: usize| {
        let edge = corners[(i + 1) % n] - corners[i];
        DVec2::new(edge.y, -edge.x).normalize_or_zero()
    };
    for i in 0..n {
        let from = frame.point(corners[i] + radius * normal(i));
        let to = frame.point(corners[(i + 1) % n] + radius * normal(i));
        if i == 0 {
            let _ = write!(d, "M {:.2} {:.2} ", from.x, from.y);
        }
        let _ = write!(d, "L {:.2} {:.2} ", to.x, to.y);
        let next = frame.point(corners[(i + 1) % n] + radius * normal((i + 1) % n));
        // The corner arc turns counter-clockwise in the world (sweep flag 0 on screen).
        let _ = write!(d, "A {r:.2} {r:.2} 0 0 0 {:.2} {:.2} ", next.x, next.y);
    }
    d.push('Z');
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn frame() -> Frame {
        Frame {
            scale: 2.0,
            height: 100.0,
            margin: 10.0,
        }
    }

    #[test]
    fn frame_flips_y() {
        let f = frame();
        assert_eq!(f.point(DVec2::new(0.0, 0.0)), DVec2::new(10.0, 210.0));
        assert_eq!(f.point(DVec2::new(5.0, 100.0)), DVec2::new(20.0, 10.0));
    }

    #[test]
    fn counter_clockwise_quarter_has_sweep_flag_zero_and_small_arc() {
        let arc = Arc {
            center: DVec2::new(50.0, 50.0),
            radius: 10.0,
            start_angle: 0.0,
            sweep: FRAC_PI_2,
        };
        // From (60, 50) to (50, 60) in the world: screen (130, 110) to (110, 90).
        assert_eq!(
            arc_commands(&arc, &frame()),
            "A 20.00 20.00 0 0 0 110.00 90.00 "
        );
    }

    #[test]
    fn clockwise_three_quarters_uses_the_large_arc_and_sweep_one() {
        let arc = Arc {
            center: DVec2::new(50.0, 50.0),
            radius: 10.0,
            start_angle: 0.0,
            sweep: -1.5 * PI,
        };
        // Clockwise by 270° from (60, 50) ends at (50, 60).
        assert_eq!(
            arc_commands(&arc, &frame()),
            "A 20.00 20.00 0 1 1 110.00 90.00 "
        );
    }

    #[test]
    fn multi_loop_arc_is_one_circle_plus_remainder() {
        let arc = Arc {
            center: DVec2::new(50.0, 50.0),
            radius: 10.0,
            start_angle: 0.0,
            sweep: 2.0 * TAU + FRAC_PI_2,
        };
        let d = arc_commands(&arc, &frame());
        // One circle of two half circles, then the quarter.
        assert_eq!(d.matches('A').count(), 3);
        assert!(d.ends_with("A 20.00 20.00 0 0 0 110.00 90.00 "));
    }

    #[test]
    fn millions_of_loops_are_still_one_circle() {
        let arc = Arc {
            center: DVec2::new(50.0, 50.0),
            radius: 10.0,
            start_angle: 0.3,
            sweep: -3e6 * TAU - 1.0,
        };
        let d = arc_commands(&arc, &frame());
        assert_eq!(d.matches('A').count(), 3, "{d}");
        assert_eq!(full_turns(&arc).0, 3e6);
    }

    #[test]
    fn exactly_one_loop_is_two_halves() {
        let arc = Arc {
            center: DVec2::ZERO,
            radius: 1.0,
            start_angle: 0.0,
            sweep: -TAU,
        };
        let d = arc_commands(&arc, &frame());
        assert_eq!(d.matches('A').count(), 2);
        assert!(d.contains(" 0 0 1 "));
    }

    proptest::proptest! {
        #![proptest_config(datamule_testkit::proptest_config(256))]

        /// Whatever the sweep, the commands end at the arc's end point, with two `A` for the
        /// full turns (if any) plus one for the remainder, the flags of the remainder matching its size and
        /// direction.
        #[test]
        fn arc_commands_end_at_the_arc_end(
            cx in -50.0..250.0f64,
            cy in -50.0..250.0f64,
            radius in 1.0..20.0f64,
            start_angle in -7.0..7.0f64,
            sweep in -20.0..20.0f64,
        ) {
            proptest::prop_assume!(sweep.abs() > 1e-3);
            let arc = Arc { center: DVec2::new(cx, cy), radius, start_angle, sweep };
            let f = frame();
            let d = arc_commands(&arc, &f);
            let commands: Vec<Vec<f64>> = d
                .split('A')
                .filter(|c| !c.trim().is_empty())
                .map(|c| c.split_whitespace().map(|v| v.parse().expect("number")).collect())
                .collect();
            let loops = (sweep.abs() / TAU).floor();
            let remainder = sweep.abs() - loops * TAU;
            let expected = 2 * usize::from(loops >= 1.0) + usize::from(remainder > FULL_TURN_TOLERANCE);
            // A remainder within the tolerance of a full turn counts as a loop.
            proptest::prop_assume!((TAU - remainder).abs() > 1e-6 && remainder > 1e-6);
            proptest::prop_assert_eq!(commands.len(), expected);
            let last = commands.last().expect("at least one command");
            let end = f.point(arc.center + radius * DVec2::from_angle(start_angle + sweep));
            proptest::prop_assert!((last[5] - end.x).abs() < 0.006 && (last[6] - end.y).abs() < 0.006);
            proptest::prop_assert_eq!(last[3] == 1.0, remainder > PI);
            for command in &commands {
                proptest::prop_assert_eq!(command[4] == 1.0, sweep < 0.0);
                proptest::prop_assert!((command[0] - f.length(radius)).abs() < 0.006);
            }
        }
    }

    #[test]
    fn hull_outline_points_lie_on_the_hull_boundary() {
        let f = frame();
        let obstacles = [
            vec![
                DVec2::new(40.0, 40.0),
                DVec2::new(55.0, 42.0),
                DVec2::new(47.0, 58.0),
            ],
            vec![DVec2::new(20.0, 20.0), DVec2::new(30.0, 25.0)],
            vec![DVec2::new(70.0, 70.0)],
        ];
        for (obstacle, d_safe) in obstacles.iter().zip([1.0, 6.0, 2.0]) {
            let hull = datamule::geometry::safety_hull(obstacle, d_safe, 4.0).expect("hull");
            let d = hull_path(&hull, &f);
            // Every end point of an L or A command, mapped back to the world.
            let mut numbers = Vec::new();
            for command in d
                .split(['M', 'L', 'A', 'Z'])
                .filter(|c| !c.trim().is_empty())
            {
                let values: Vec<f64> = command
                    .split_whitespace()
                    .map(|v| v.parse().expect("number"))
                    .collect();
                numbers.push((values[values.len() - 2], values[values.len() - 1]));
            }
            assert!(numbers.len() >= 2);
            for (x, y) in numbers {
                let world = DVec2::new(
                    (x - f.margin) / f.scale,
                    f.height - (y - f.margin) / f.scale,
                );
                // Coordinates are written with 2 decimals in pixels (0.005 px = 0.0025 m here).
                assert!(
                    hull.signed_distance(world).abs() < 0.01,
                    "{world} off the boundary"
                );
            }
        }
    }
}
