//! A sensor node moving on its data collection circle (Assumption 1).

use std::f64::consts::TAU;

use datamule_geometry::{DirectedCircle, angle_difference, normalize_angle};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::TimingError;

/// A node that moves on its data collection circle at constant speed, in the circle's rotation
/// (Assumption 1).
///
/// At time `t` (seconds) the node is at polar angle
/// `initial_angle + sign(rotation) * (speed / radius) * t`. The robots move at the same speed,
/// so a robot on the circle keeps a constant phase difference, hence a constant distance, to
/// the node.
///
/// # Examples
///
/// ```
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use datamule_timing::NodeMotion;
/// use glam::DVec2;
/// use std::f64::consts::PI;
///
/// // R = 4 m, v = 4 m/s: one radian per second, one loop every 2π s.
/// let circle = DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::Clockwise)?;
/// let node = NodeMotion::new(circle, 0.0, 4.0)?;
/// assert_eq!(node.period(), 2.0 * PI);
/// assert!((node.angle_at(PI / 2.0)? - 1.5 * PI).abs() < 1e-12); // clockwise
/// assert!((node.position_at(PI / 2.0)? - DVec2::new(0.0, -4.0)).length() < 1e-12);
/// # Ok::<(), datamule_timing::TimingError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "NodeMotionSpec")]
pub struct NodeMotion {
    circle: DirectedCircle,
    initial_angle: f64,
    speed: f64,
}

impl NodeMotion {
    /// A node on `circle`, at polar angle `initial_angle` (radians) at time 0, moving at
    /// `speed` (m/s) in the circle's rotation.
    ///
    /// The radius is not checked against Assumption 1 here (the timing is valid for any
    /// radius); use [`NodeMotion::check_assumption_1`] for that.
    ///
    /// # Errors
    ///
    /// [`TimingError::InvalidCircle`] for a non-finite centre or a non-positive radius,
    /// [`TimingError::NotFinite`] for a non-finite angle, [`TimingError::InvalidSpeed`] for a
    /// speed that is not finite and positive, [`TimingError::DegenerateMotion`] when the angular
    /// speed or the period is not a finite positive number.
    pub fn new(
        circle: DirectedCircle,
        initial_angle: f64,
        speed: f64,
    ) -> Result<Self, TimingError> {
        // The fields of `DirectedCircle` are public, so re-validate.
        let circle = DirectedCircle::new(circle.center, circle.radius, circle.rotation)
            .map_err(TimingError::InvalidCircle)?;
        check_finite("initial angle", initial_angle)?;
        if !(speed.is_finite() && speed > 0.0) {
            return Err(TimingError::InvalidSpeed { speed });
        }
        let angular_speed = speed / circle.radius;
        let period = TAU * circle.radius / speed;
        if !(angular_speed.is_finite() && period.is_finite() && period > 0.0) {
            return Err(TimingError::DegenerateMotion {
                radius: circle.radius,
                speed,
            });
        }
        Ok(Self {
            circle,
            initial_angle,
            speed,
        })
    }

    /// Checks Assumption 1: `r_min <= radius <= 2 r_min`.
    ///
    /// # Errors
    ///
    /// [`TimingError::InvalidMinTurningRadius`] for a bad `r_min`,
    /// [`TimingError::RadiusOutsideAssumption1`] when the radius is out of bounds.
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_geometry::{DirectedCircle, Rotation};
    /// use datamule_timing::NodeMotion;
    /// use glam::DVec2;
    ///
    /// let circle = DirectedCircle::new(DVec2::ZERO, 8.0, Rotation::CounterClockwise)?;
    /// let node = NodeMotion::new(circle, 0.0, 4.0)?;
    /// assert!(node.check_assumption_1(4.0).is_ok());
    /// assert!(node.check_assumption_1(3.0).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn check_assumption_1(&self, r_min: f64) -> Result<(), TimingError> {
        if !(r_min.is_finite() && r_min > 0.0) {
            return Err(TimingError::InvalidMinTurningRadius { r_min });
        }
        let radius = self.circle.radius;
        if radius < r_min || radius > 2.0 * r_min {
            return Err(TimingError::RadiusOutsideAssumption1 { radius, r_min });
        }
        Ok(())
    }

    /// The data collection circle.
    pub fn circle(&self) -> &DirectedCircle {
        &self.circle
    }

    /// The node's polar angle at time 0, radians.
    pub fn initial_angle(&self) -> f64 {
        self.initial_angle
    }

    /// The speed of the node (and of the robots), m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The unsigned angular speed `speed / radius`, rad/s.
    pub fn angular_speed(&self) -> f64 {
        self.speed / self.circle.radius
    }

    /// The time of one loop, `2π radius / speed`, seconds.
    pub fn period(&self) -> f64 {
        TAU * self.circle.radius / self.speed
    }

    /// The node's polar angle at time `t` (seconds), in `[0, 2π)`. Any finite `t` works,
    /// including negative ones (the motion is periodic).
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] when `t` is NaN or infinite, or so large that the angle
    /// overflows.
    pub fn angle_at(&self, t: f64) -> Result<f64, TimingError> {
        check_finite("time", t)?;
        Ok(normalize_angle(self.unwrapped_angle_at(t)?))
    }

    /// The node's position at time `t` (seconds).
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] when `t` is NaN or infinite.
    pub fn position_at(&self, t: f64) -> Result<DVec2, TimingError> {
        check_finite("time", t)?;
        Ok(self.circle.point_at(self.unwrapped_angle_at(t)?))
    }

    /// The signed phase difference, robot minus node, in `(-π, π]`, of a robot at
    /// `robot_angle` at time `t`. It stays constant while the robot drives on the circle.
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] for a non-finite angle or time.
    pub fn phase(&self, robot_angle: f64, t: f64) -> Result<f64, TimingError> {
        check_finite("robot angle", robot_angle)?;
        check_finite("time", t)?;
        Ok(angle_difference(robot_angle, self.unwrapped_angle_at(t)?))
    }

    /// The robot-node distance (metres) of a robot that joins the circle at `arrival_angle` at
    /// `arrival_time`: the chord `2R |sin(Δ/2)|` of the phase difference `Δ`. It stays
    /// constant while the robot drives on the circle, so it fixes the transmission zone.
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] for a non-finite angle or time.
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_geometry::{DirectedCircle, Rotation};
    /// use datamule_timing::NodeMotion;
    /// use glam::DVec2;
    /// use std::f64::consts::PI;
    ///
    /// let circle = DirectedCircle::new(DVec2::ZERO, 8.0, Rotation::CounterClockwise)?;
    /// let node = NodeMotion::new(circle, 0.0, 4.0)?;
    /// // Joining exactly opposite the node: the distance is the diameter.
    /// assert_eq!(node.phase_distance(PI, 0.0)?, 16.0);
    /// // Joining where the node is: distance zero.
    /// let meet = node.angle_at(3.0)?;
    /// assert!(node.phase_distance(meet, 3.0)? < 1e-12);
    /// # Ok::<(), datamule_timing::TimingError>(())
    /// ```
    pub fn phase_distance(
        &self,
        arrival_angle: f64,
        arrival_time: f64,
    ) -> Result<f64, TimingError> {
        let phase = self.phase(arrival_angle, arrival_time)?;
        Ok(chord(self.circle.radius, phase))
    }

    /// The node's polar angle at a finite time `t`, not wrapped.
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] when the angle overflows (an absurdly large `t`).
    pub(crate) fn unwrapped_angle_at(&self, t: f64) -> Result<f64, TimingError> {
        let angle = self.initial_angle + self.circle.rotation.sign() * self.angular_speed() * t;
        check_finite("node angle", angle)?;
        Ok(angle)
    }
}

/// The chord `2R |sin(Δ/2)|` between two points of a circle of radius `radius` whose polar
/// angles differ by `phase`.
pub(crate) fn chord(radius: f64, phase: f64) -> f64 {
    2.0 * radius * (0.5 * phase).sin().abs()
}

pub(crate) fn check_finite(what: &'static str, value: f64) -> Result<(), TimingError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(TimingError::NotFinite { what, value })
    }
}

pub(crate) fn check_duration(what: &'static str, value: f64) -> Result<(), TimingError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(TimingError::InvalidDuration { what, value })
    }
}

/// The serialized form of a [`NodeMotion`], validated on deserialization.
#[derive(Deserialize)]
struct NodeMotionSpec {
    circle: DirectedCircle,
    initial_angle: f64,
    speed: f64,
}

impl TryFrom<NodeMotionSpec> for NodeMotion {
    type Error = TimingError;

    fn try_from(spec: NodeMotionSpec) -> Result<Self, Self::Error> {
        NodeMotion::new(spec.circle, spec.initial_angle, spec.speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use datamule_geometry::Rotation;
    use std::f64::consts::PI;

    #[test]
    fn chord_of_half_turn_is_diameter() {
        assert_eq!(chord(3.0, PI), 6.0);
        assert_eq!(chord(3.0, -PI), 6.0);
        assert_eq!(chord(3.0, 0.0), 0.0);
    }

    #[test]
    fn counter_clockwise_node_advances_positive() {
        let circle = DirectedCircle::new(DVec2::ZERO, 2.0, Rotation::CounterClockwise)
            .expect("valid circle");
        let node = NodeMotion::new(circle, 0.5, 1.0).expect("valid node");
        // ω = 0.5 rad/s, so after 2 s the node has advanced one radian.
        assert_eq!(node.unwrapped_angle_at(2.0), Ok(1.5));
        assert_eq!(node.unwrapped_angle_at(-2.0), Ok(-0.5));
    }
}
