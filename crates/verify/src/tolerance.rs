//! The verifier's tolerances, each a named constant, and the rounding slack of a segment.
//!
//! Lengths and times are compared relative to the scenario's [`Scale`]: a length tolerance is
//! its constant times the length scale `Rmin` (so the constant reads as metres for `Rmin` = 1
//! m), a time tolerance its constant times the time scale `Rmin / v = 1 / u_M` (seconds for
//! `u_M` = 1 rad/s, the paper's robot). A scenario drawn in micrometres or kilometres is then
//! checked exactly as strictly as the same scenario drawn in metres.

use crate::path::Segment;

/// Joints whose positions differ by more than this (times the length scale) are gaps.
pub const POSITION_TOLERANCE: f64 = 1e-6;
/// Joints whose headings differ by more than this (radians) are kinks.
pub const HEADING_TOLERANCE: f64 = 1e-6;
/// Relative slack on the curvature bound `1 / Rmin`.
pub const CURVATURE_RELATIVE_TOLERANCE: f64 = 1e-9;
/// How deep (times the length scale) a segment may reach into a safety hull and still count as
/// touching.
pub const HULL_TOLERANCE: f64 = 1e-6;
/// How much (times the length scale) a segment may fall short of `d_safe` from a raw obstacle.
pub const CLEARANCE_TOLERANCE: f64 = 1e-6;
/// An arc counts as driven on a node's circle when its centre and radius match within this
/// (times the length scale).
pub const ON_CIRCLE_TOLERANCE: f64 = 1e-6;
/// Slack (times the length scale) subtracted from a re-simulated robot-node distance before the
/// rate lookup, so that a distance exactly on a zone bound (up to rounding) keeps the closer
/// zone's rate.
pub const DISTANCE_TOLERANCE: f64 = 1e-6;
/// Absolute part of the time tolerance, times the time scale (see [`Scale::time`]).
pub const TIME_ABSOLUTE_TOLERANCE: f64 = 1e-6;
/// Relative part of the time tolerance (see [`Scale::time`]).
pub const TIME_RELATIVE_TOLERANCE: f64 = 1e-9;
/// The largest number of integration steps per stay; longer stays use longer steps, so a
/// hostile plan cannot make the verifier hang.
pub const MAX_STEPS_PER_SESSION: u64 = 1_000_000;
/// Default integration time step, times the time scale (0.01 s for `u_M` = 1 rad/s).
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

/// The scenario's length and time scales, which every absolute tolerance is relative to.
///
/// # Examples
/// ```
/// use datamule_verify::{POSITION_TOLERANCE, Scale};
/// let micro = Scale::new(1e-6, 4.0);
/// assert_eq!(micro.position(), POSITION_TOLERANCE * 1e-6);
/// assert_eq!(micro.time, 2.5e-7);
/// assert_eq!(Scale::new(4.0, 4.0).time(0.0), 1e-6);
/// assert_eq!(Scale::new(f64::NAN, 0.0), Scale::UNIT);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    /// The length scale `Rmin`, metres (1 when `Rmin` is not a positive number).
    pub length: f64,
    /// The time scale `Rmin / v = 1 / u_M`, seconds (1 when it is not a positive number).
    pub time: f64,
}

impl Scale {
    /// One metre and one second.
    pub const UNIT: Scale = Scale {
        length: 1.0,
        time: 1.0,
    };

    /// The scales of a scenario with minimum turning radius `r_min` and speed `speed`.
    pub fn new(r_min: f64, speed: f64) -> Scale {
        let positive = |value: f64| value.is_finite() && value > 0.0;
        if !positive(r_min) {
            return Scale::UNIT;
        }
        let time = r_min / speed;
        Scale {
            length: r_min,
            time: if positive(time) { time } else { 1.0 },
        }
    }

    /// [`POSITION_TOLERANCE`] in metres.
    pub fn position(&self) -> f64 {
        POSITION_TOLERANCE * self.length
    }

    /// [`HULL_TOLERANCE`] in metres.
    pub fn hull(&self) -> f64 {
        HULL_TOLERANCE * self.length
    }

    /// [`CLEARANCE_TOLERANCE`] in metres.
    pub fn clearance(&self) -> f64 {
        CLEARANCE_TOLERANCE * self.length
    }

    /// [`ON_CIRCLE_TOLERANCE`] in metres.
    pub fn on_circle(&self) -> f64 {
        ON_CIRCLE_TOLERANCE * self.length
    }

    /// [`DISTANCE_TOLERANCE`] in metres.
    pub fn distance(&self) -> f64 {
        DISTANCE_TOLERANCE * self.length
    }

    /// The tolerance for comparing two times near `t`, seconds: [`TIME_ABSOLUTE_TOLERANCE`]
    /// times the time scale plus [`TIME_RELATIVE_TOLERANCE`] of `|t|`.
    pub fn time(&self, t: f64) -> f64 {
        TIME_ABSOLUTE_TOLERANCE * self.time + TIME_RELATIVE_TOLERANCE * t.abs()
    }

    /// The integration step in seconds for an option `time_step` given in time scales.
    pub fn time_step(&self, time_step: f64) -> f64 {
        time_step * self.time
    }
}

/// Whether `a` and `b` differ by at most `tolerance` (false when either is NaN).
pub(crate) fn within(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance
}
