//! The timing tolerances of a scenario's robots (issue 29; docs/model.md, Time buffers).

use crate::scenario::RobotSpec;

/// [`RobotSpec::speed_tolerance`] must be below this fraction: a robot half again as fast or
/// slow as planned is not one a timetable can be kept for.
pub const MAX_SPEED_TOLERANCE: f64 = 0.5;
/// Default residual of a plan with timing tolerances, seconds: how far from its timetable a robot
/// that uses the plan's time buffers may still arrive at a circle (issue 29). Our choice: a tenth
/// of a second, the resolution of a robot's clock and GPS fix.
pub const DEFAULT_TIMING_RESIDUAL: f64 = 0.1;
/// The timing errors a scenario's plans must survive (issue 29), read from its `robot` section
/// by [`RobotSpec::timing`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotTiming {
    /// [`RobotSpec::start_delay_tolerance`], seconds.
    pub start_delay: f64,
    /// [`RobotSpec::speed_tolerance`], a fraction.
    pub speed: f64,
    /// The residual, seconds ([`RobotSpec::timing_residual`] or its default).
    pub residual: f64,
}

impl RobotSpec {
    /// The timing errors the plans must survive, `None` when the scenario sets none (plans
    /// exact for robots that are always on time, as in the paper).
    ///
    /// ```
    /// use datamule_format::{RobotSpec, DEFAULT_TIMING_RESIDUAL};
    /// assert_eq!(RobotSpec::default().timing(), None);
    /// let robot = RobotSpec { start_delay_tolerance: 1.0, ..RobotSpec::default() };
    /// let timing = robot.timing().unwrap();
    /// assert_eq!((timing.start_delay, timing.speed, timing.residual), (1.0, 0.0, DEFAULT_TIMING_RESIDUAL));
    /// ```
    pub fn timing(&self) -> Option<RobotTiming> {
        let residual = self.timing_residual.unwrap_or(DEFAULT_TIMING_RESIDUAL);
        let set = self.start_delay_tolerance > 0.0
            || self.speed_tolerance > 0.0
            || self.timing_residual.is_some_and(|r| r > 0.0);
        set.then_some(RobotTiming {
            start_delay: self.start_delay_tolerance,
            speed: self.speed_tolerance,
            residual,
        })
    }
}
