//! Directed circles: a circle travelled in one rotation, and poses on it.

use std::f64::consts::{FRAC_PI_2, TAU};

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{Arc, GeometryError, normalize_angle};

/// The sense in which a circle is travelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rotation {
    /// Counter-clockwise, the paper's positive direction.
    CounterClockwise,
    /// Clockwise, the paper's negative direction.
    Clockwise,
}

impl Rotation {
    /// `+1.0` for counter-clockwise, `-1.0` for clockwise.
    pub fn sign(self) -> f64 {
        match self {
            Rotation::CounterClockwise => 1.0,
            Rotation::Clockwise => -1.0,
        }
    }

    /// The opposite rotation.
    pub fn reversed(self) -> Rotation {
        match self {
            Rotation::CounterClockwise => Rotation::Clockwise,
            Rotation::Clockwise => Rotation::CounterClockwise,
        }
    }

    /// The rotation of a signed sweep (zero counts as counter-clockwise).
    pub fn of_sweep(sweep: f64) -> Rotation {
        if sweep < 0.0 {
            Rotation::Clockwise
        } else {
            Rotation::CounterClockwise
        }
    }
}

/// A position with a heading (radians, direction of travel).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Where the robot is.
    pub position: DVec2,
    /// The direction of travel as an angle in radians.
    pub heading: f64,
}

impl Pose {
    /// The unit vector of the heading.
    pub fn direction(&self) -> DVec2 {
        DVec2::from_angle(self.heading)
    }
}

/// A circle with a direction of travel.
///
/// Angles on the circle are polar angles around the centre (radians, counter-clockwise from +x),
/// whatever the rotation; the heading at angle `a` is the tangent direction in the rotation.
///
/// # Examples
/// ```
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use glam::DVec2;
/// let circle = DirectedCircle::new(DVec2::ZERO, 2.0, Rotation::Clockwise)?;
/// let pose = circle.pose_at(0.0);
/// assert!((pose.position - DVec2::new(2.0, 0.0)).length() < 1e-12);
/// // Clockwise at the rightmost point means heading straight down.
/// assert!((pose.direction() - DVec2::new(0.0, -1.0)).length() < 1e-12);
/// # Ok::<(), datamule_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DirectedCircle {
    /// Centre of the circle.
    pub center: DVec2,
    /// Radius, strictly positive.
    pub radius: f64,
    /// Direction of travel.
    pub rotation: Rotation,
}

impl DirectedCircle {
    /// A validated directed circle.
    ///
    /// # Errors
    /// [`GeometryError::NotFinite`] for NaN or infinite input, [`GeometryError::NonPositiveRadius`]
    /// for a radius that is zero or negative.
    pub fn new(center: DVec2, radius: f64, rotation: Rotation) -> Result<Self, GeometryError> {
        check_finite("circle centre x", center.x)?;
        check_finite("circle centre y", center.y)?;
        check_finite("circle radius", radius)?;
        if radius <= 0.0 {
            return Err(GeometryError::NonPositiveRadius { radius });
        }
        Ok(DirectedCircle {
            center,
            radius,
            rotation,
        })
    }

    /// The point at polar angle `angle`.
    pub fn point_at(&self, angle: f64) -> DVec2 {
        self.center + self.radius * DVec2::from_angle(angle)
    }

    /// The heading of travel at polar angle `angle`.
    pub fn heading_at(&self, angle: f64) -> f64 {
        angle + self.rotation.sign() * FRAC_PI_2
    }

    /// The pose (point and heading) at polar angle `angle`.
    pub fn pose_at(&self, angle: f64) -> Pose {
        Pose {
            position: self.point_at(angle),
            heading: self.heading_at(angle),
        }
    }

    /// The polar angle of `point` seen from the centre, in `(-π, π]`.
    pub fn angle_of(&self, point: DVec2) -> f64 {
        let offset = point - self.center;
        offset.y.atan2(offset.x)
    }

    /// The angle travelled in this circle's rotation to go from `from_angle` to `to_angle`,
    /// in `[0, 2π)`.
    pub fn sweep_to(&self, from_angle: f64, to_angle: f64) -> f64 {
        normalize_angle(self.rotation.sign() * (to_angle - from_angle))
    }

    /// The arc that starts at `from_angle` and travels `sweep_magnitude` radians (≥ 0) in this
    /// circle's rotation.
    pub fn arc(&self, from_angle: f64, sweep_magnitude: f64) -> Arc {
        Arc {
            center: self.center,
            radius: self.radius,
            start_angle: from_angle,
            sweep: self.rotation.sign() * sweep_magnitude,
        }
    }

    /// Length of one full loop.
    pub fn circumference(&self) -> f64 {
        TAU * self.radius
    }

    /// The same circle travelled the other way.
    pub fn reversed(&self) -> DirectedCircle {
        DirectedCircle {
            rotation: self.rotation.reversed(),
            ..*self
        }
    }
}

pub(crate) fn check_finite(what: &'static str, value: f64) -> Result<(), GeometryError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GeometryError::NotFinite { what, value })
    }
}
