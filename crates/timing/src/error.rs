//! Typed errors of the timing crate.

use datamule_geometry::GeometryError;
use thiserror::Error;

/// Everything that can go wrong when describing a moving node or a visit to it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TimingError {
    /// The data collection circle is not valid (non-finite centre, non-positive radius): build
    /// it with `DirectedCircle::new`.
    #[error("invalid data collection circle")]
    InvalidCircle(#[from] GeometryError),
    /// The speed is not finite and positive: pass the robots' speed `v` in m/s (4 in the paper).
    #[error("speed must be finite and positive (m/s), got {speed}")]
    InvalidSpeed {
        /// The rejected speed.
        speed: f64,
    },
    /// The radius and speed give an angular speed or a loop period that is zero or infinite
    /// (e.g. a radius of 1e-300 m): use realistic magnitudes.
    #[error("radius {radius} m and speed {speed} m/s give a degenerate motion")]
    DegenerateMotion {
        /// The circle's radius.
        radius: f64,
        /// The speed.
        speed: f64,
    },
    /// An angle (radians) or an instant (seconds) is NaN or infinite: pass a finite number.
    #[error("{what} must be finite, got {value}")]
    NotFinite {
        /// Which input was bad.
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A duration (seconds) is NaN, infinite or negative: pass a finite duration `>= 0`.
    #[error("{what} must be finite and non-negative (s), got {value}")]
    InvalidDuration {
        /// Which input was bad.
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The transfer needs more full loops than a `u32` can count: the transfer time is absurd
    /// for the circle (check the units of the data amount and the rate).
    #[error("transfer needs {loops} loops, more than can be counted")]
    TooManyLoops {
        /// The number of loops needed.
        loops: f64,
    },
    /// An instant outside the robot's stay on the circle: ask for a time between arrival and
    /// departure.
    #[error("time {time} s is outside the visit [{arrival_time}, {departure_time}] s")]
    OutsideVisit {
        /// The requested instant.
        time: f64,
        /// When the robot joined the circle.
        arrival_time: f64,
        /// When the robot left the circle (or the path ended).
        departure_time: f64,
    },
    /// The minimum turning radius is not finite and positive: pass `Rmin = v / u_M` (Eq. 2).
    #[error("minimum turning radius must be finite and positive (m), got {r_min}")]
    InvalidMinTurningRadius {
        /// The rejected radius.
        r_min: f64,
    },
    /// The circle radius breaks Assumption 1 (`Rmin <= R <= 2 Rmin`): resize the circle.
    #[error("circle radius {radius} m is outside [{r_min}, 2 * {r_min}] m (assumption 1)")]
    RadiusOutsideAssumption1 {
        /// The circle's radius.
        radius: f64,
        /// The minimum turning radius.
        r_min: f64,
    },
}
