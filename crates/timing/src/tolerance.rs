//! Stays that survive timing error (issue 29; not in the paper). A robot that joins a circle
//! `δ` seconds late meets a node that has moved `δ · v / R` radians further, and a robot whose
//! speed is off by a fraction `e` drifts against the node by `e · v / R` radians per second on
//! the circle. A stay survives both when its transfer is timed at the worst distance over every
//! phase within [`StayTolerance::half_width`] of the planned one.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::TimingError;
use crate::motion::{NodeMotion, chord};

/// The timing errors one stay must survive: the robot joins the circle up to `arrival` seconds
/// early or late and drives up to `speed` (a fraction) faster or slower than planned.
///
/// # Examples
/// ```
/// use datamule_timing::StayTolerance;
/// let tolerance = StayTolerance { arrival: 0.1, speed: 0.01 };
/// // One radian per second: after 10 s the phase may be 0.1 + 0.1 rad off either way.
/// assert!((tolerance.half_width(1.0, 10.0) - 0.2).abs() < 1e-12);
/// assert_eq!(StayTolerance::EXACT.half_width(1.0, 10.0), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StayTolerance {
    /// How early or late the robot may join the circle, seconds.
    pub arrival: f64,
    /// How much faster or slower than planned it may drive, a fraction (0.01 is 1 %).
    pub speed: f64,
}

impl StayTolerance {
    /// No error: the paper's exact timing.
    pub const EXACT: StayTolerance = StayTolerance {
        arrival: 0.0,
        speed: 0.0,
    };

    /// Whether this is [`StayTolerance::EXACT`].
    pub fn is_exact(&self) -> bool {
        self.arrival == 0.0 && self.speed == 0.0
    }

    /// How far (radians) the robot–node phase may be from the planned one `elapsed` seconds
    /// after the planned arrival on a circle the node turns at `angular_speed` rad/s:
    /// `ω (arrival + speed · elapsed)`.
    pub fn half_width(&self, angular_speed: f64, elapsed: f64) -> f64 {
        angular_speed * (self.arrival + self.speed * elapsed)
    }
}

impl NodeMotion {
    /// The largest robot–node distance (metres) over every phase within `half_width` radians of
    /// the phase of a robot joining at `arrival_angle` at `arrival_time`: the chord of
    /// `|Δ| + half_width`, or the diameter once that reaches `π`.
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] for a non-finite angle, time or width.
    ///
    /// # Examples
    /// ```
    /// use datamule_geometry::{DirectedCircle, Rotation};
    /// use datamule_timing::NodeMotion;
    /// use glam::DVec2;
    /// use std::f64::consts::PI;
    /// let circle = DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::CounterClockwise)?;
    /// let node = NodeMotion::new(circle, 0.0, 4.0)?;
    /// // On the node: exact timing gives 0 m, a quarter-turn window the chord of π/2.
    /// assert_eq!(node.worst_phase_distance(0.0, 0.0, 0.0)?, 0.0);
    /// let quarter = node.worst_phase_distance(0.0, 0.0, PI / 2.0)?;
    /// assert!((quarter - 4.0 * 2.0_f64.sqrt()).abs() < 1e-12);
    /// // Near the antipode any window reaches the diameter.
    /// assert_eq!(node.worst_phase_distance(3.0, 0.0, 0.2)?, 8.0);
    /// # Ok::<(), datamule_timing::TimingError>(())
    /// ```
    pub fn worst_phase_distance(
        &self,
        arrival_angle: f64,
        arrival_time: f64,
        half_width: f64,
    ) -> Result<f64, TimingError> {
        crate::motion::check_finite("phase window", half_width)?;
        let phase = self.phase(arrival_angle, arrival_time)?;
        let worst = phase.abs() + half_width.max(0.0);
        let radius = self.circle().radius;
        Ok(if worst >= PI {
            2.0 * radius
        } else {
            chord(radius, worst)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use datamule_geometry::{DirectedCircle, Rotation};
    use glam::DVec2;
    use proptest::prelude::*;

    proptest! {
        /// The worst distance is at least the distance at every phase of the window (sampled),
        /// and is reached by one of them: it is the window's maximum.
        #[test]
        fn the_worst_distance_is_the_maximum_over_the_window(
            radius in 4.0..8.0f64,
            angle in 0.0..std::f64::consts::TAU,
            time in 0.0..100.0f64,
            width in 0.0..4.0f64,
        ) {
            let circle = DirectedCircle::new(DVec2::ZERO, radius, Rotation::Clockwise).unwrap();
            let node = NodeMotion::new(circle, 0.3, 4.0).unwrap();
            let worst = node.worst_phase_distance(angle, time, width).unwrap();
            let phase = node.phase(angle, time).unwrap();
            let mut reached: f64 = 0.0;
            for step in 0..=200 {
                let shifted = phase - width + 2.0 * width * f64::from(step) / 200.0;
                let distance = chord(radius, shifted);
                prop_assert!(distance <= worst + 1e-9);
                reached = reached.max(distance);
            }
            // 200 samples of a window at most 8 rad wide: within 0.04 rad of the maximum.
            prop_assert!(worst - reached <= radius * 0.04 + 1e-9);
        }
    }
}
