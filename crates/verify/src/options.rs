//! How the verifier integrates transfers: its step and data tolerance.

use crate::tolerance::{DEFAULT_DATA_TOLERANCE, DEFAULT_TIME_STEP};

/// How the verifier integrates transfers.
///
/// # Examples
/// ```
/// use datamule_verify::VerifyOptions;
/// let options = VerifyOptions::new().time_step(0.001).data_tolerance(1e-6);
/// assert_eq!(options.time_step, 0.001);
/// assert_eq!(VerifyOptions::new().time_step, 0.01);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerifyOptions {
    /// Longest integration step, seconds (default [`DEFAULT_TIME_STEP`], 0.01 s).
    pub time_step: f64,
    /// Relative shortfall of a download or upload that still counts as complete (default
    /// [`DEFAULT_DATA_TOLERANCE`], 1e-4, i.e. 0.01 % of the data).
    pub data_tolerance: f64,
}

impl VerifyOptions {
    /// The defaults: 0.01 s steps, 1e-4 relative data tolerance.
    pub fn new() -> Self {
        VerifyOptions {
            time_step: DEFAULT_TIME_STEP,
            data_tolerance: DEFAULT_DATA_TOLERANCE,
        }
    }

    /// Sets the longest integration step, seconds (non-positive or non-finite values keep the
    /// default).
    pub fn time_step(mut self, time_step: f64) -> Self {
        if time_step.is_finite() && time_step > 0.0 {
            self.time_step = time_step;
        }
        self
    }

    /// Sets the relative data tolerance (values outside `[0, 1)` keep the default).
    pub fn data_tolerance(mut self, data_tolerance: f64) -> Self {
        if (0.0..1.0).contains(&data_tolerance) {
            self.data_tolerance = data_tolerance;
        }
        self
    }
}

impl Default for VerifyOptions {
    fn default() -> Self {
        VerifyOptions::new()
    }
}
