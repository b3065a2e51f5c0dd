//! The verifier's tolerances, each a named constant, and the rounding slack of a segment.

use crate::path::Segment;

/// Joints whose positions differ by more than this (metres) are gaps.
pub const POSITION_TOLERANCE: f64 = 1e-6;
/// Joints whose headings differ by more than this (radians) are kinks.
pub const HEADING_TOLERANCE: f64 = 1e-6;
/// Relative slack on the curvature bound `1 / Rmin`.
pub const CURVATURE_RELATIVE_TOLERANCE: f64 = 1e-9;
/// How deep (metres) a segment may reach into a safety hull and still count as touching.
pub const HULL_TOLERANCE: f64 = 1e-6;
/// How much (metres) a segment may fall short of `d_safe` from a raw obstacle.
pub const CLEARANCE_TOLERANCE: f64 = 1e-6;
/// An arc counts as driven on a node's circle when its centre and radius match within this
/// (metres).
pub const ON_CIRCLE_TOLERANCE: f64 = 1e-6;
/// Slack (metres) subtracted from a re-simulated robot-node distance before the rate lookup, so
/// that a distance exactly on a zone bound (up to rounding) keeps the closer zone's rate.
pub const DISTANCE_TOLERANCE: f64 = 1e-6;
/// Absolute part of the time tolerance, seconds (see [`time_tolerance`]).
pub const TIME_ABSOLUTE_TOLERANCE: f64 = 1e-6;
/// Relative part of the time tolerance (see [`time_tolerance`]).
pub const TIME_RELATIVE_TOLERANCE: f64 = 1e-9;
/// The largest number of integration steps per stay; longer stays use longer steps, so a
/// hostile plan cannot make the verifier hang.
pub const MAX_STEPS_PER_SESSION: u64 = 1_000_000;
/// Default integration time step, seconds.
pub const DEFAULT_TIME_STEP: f64 = 0.01;
/// Default relative shortfall of a transfer that still counts as complete.
pub const DEFAULT_DATA_TOLERANCE: f64 = 1e-4;

/// Rounding slack per unit of magnitude: a quantity computed from numbers of size `m` is only
/// known to about `m · ROUNDING_RELATIVE_TOLERANCE` (a few ulps). Positions on an arc of a huge
/// sweep (a very long download) or of a node after a very long time get this much extra slack.
pub const ROUNDING_RELATIVE_TOLERANCE: f64 = 8.0 * f64::EPSILON;

/// The rounding slack (metres) of a segment's end points: its coordinates' size, and for an arc
/// its radius times the size of its angles, times [`ROUNDING_RELATIVE_TOLERANCE`].
pub fn rounding_slack(segment: &Segment) -> f64 {
    let size = match segment {
        Segment::Line(line) => line.from.length() + line.to.length(),
        Segment::Arc(arc) => {
            arc.center.length() + arc.radius * (1.0 + arc.start_angle.abs() + arc.sweep.abs())
        }
    };
    ROUNDING_RELATIVE_TOLERANCE * size
}

/// The rounding slack (radians) of a segment's headings: the size of an arc's angles times
/// [`ROUNDING_RELATIVE_TOLERANCE`] (zero for lines).
pub fn heading_slack(segment: &Segment) -> f64 {
    match segment {
        Segment::Line(_) => 0.0,
        Segment::Arc(arc) => {
            ROUNDING_RELATIVE_TOLERANCE * (1.0 + arc.start_angle.abs() + arc.sweep.abs())
        }
    }
}

/// The tolerance for comparing two times near `t`: [`TIME_ABSOLUTE_TOLERANCE`] plus
/// [`TIME_RELATIVE_TOLERANCE`] of `|t|`.
pub fn time_tolerance(t: f64) -> f64 {
    TIME_ABSOLUTE_TOLERANCE + TIME_RELATIVE_TOLERANCE * t.abs()
}

/// Whether `a` and `b` differ by at most `tolerance` (false when either is NaN).
pub(crate) fn within(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance
}
