//! The independent plan verifier: checks every condition of Definition 1 on a plan file against
//! its scenario and reports every violation with where it is.
//!
//! It re-derives everything from the scenario and the plan's segments: node positions at time
//! `t` from centre, radius, rotation, initial angle and speed (written out in [`model::Orbit`],
//! not taken from `datamule-timing`), the rate staircase (re-implemented in
//! [`model::Staircase`]), exact segment–polygon distances ([`distance`]), and the transfers by
//! stepping time along the driven segments. It uses the geometry crate only for primitives
//! (segments, poses) and for the model's definition of the safety hull
//! ([`datamule_geometry::safety_hulls`]); none of the planner's code.
//!
//! Entry points:
//! - [`verify_plan`] / [`verify_plan_with`]: a [`Scenario`] and a [`PlanFile`] in, a
//!   [`VerifyReport`] of typed [`Violation`]s out.
//! - [`verify_plan_json`]: the same from scenario text (RON or JSON) and plan JSON.
//! - [`verify_plan_self`]: a plan against the scenario copy it carries.
//! - [`verify_command`]: what `datamule verify SCENARIO PLAN.json` runs.
//! - [`checks::verify_model`]: the checks over the plain [`model`] (usable without files).
//!
//! The checks (paper, Definition 1):
//! 1. smooth: position and heading continuous at every joint, curvature ≤ 1/Rmin;
//! 2. collision-free: no segment enters a safety hull deeper than [`HULL_TOLERANCE`], and every
//!    segment keeps `d_safe` from every raw obstacle (its convex hull);
//! 3. contact time: every claimed visit is driven on the node's circle in its rotation, and the
//!    data integrated over that one stay covers the node's data; the final stay on the end
//!    circle uploads everything the agent collected;
//! 4. each sub-path starts at its start pose and ends on an end node's circle;
//! 5. each sensor node is visited exactly once;
//! 6. reported times agree with `length / v`, visit records (loops included) and metrics with
//!    the plan, and the plan's scenario copy with the scenario given ([`scenario_mismatch`]).
//!
//! ```
//! use datamule_verify::{VerifyReport, Violation};
//! let report = VerifyReport { violations: vec![Violation::NodeMissing { node: "N3".into() }] };
//! assert!(!report.is_viable());
//! assert_eq!(report.to_string(), "node N3: not visited by any agent");
//! assert_eq!(VerifyReport::default().to_string(), "viable");
//! ```

/// The checks over the plain model.
pub mod checks;
/// Exact distances between path pieces and polygons.
pub mod distance;
/// The verifier's own model of a scenario and a plan.
pub mod model;
/// Reading a [`Scenario`] and a [`PlanFile`] into the model, and the record/metric checks.
mod plan_checks;
/// The plan's scenario copy against the scenario given.
mod scenario_copy;
/// The typed violations.
pub mod violation;

use std::io::Write;
use std::path::Path;

pub use plan_checks::{
    scenario_model, verify_plan, verify_plan_json, verify_plan_self, verify_plan_with,
};
pub use scenario_copy::scenario_mismatch;
pub use violation::{VerifyReport, Violation};

use datamule::Scenario;
use datamule_format::{PlanFile, PlanFileError, ScenarioError};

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
pub fn rounding_slack(segment: &datamule_geometry::Segment) -> f64 {
    let size = match segment {
        datamule_geometry::Segment::Line(line) => line.from.length() + line.to.length(),
        datamule_geometry::Segment::Arc(arc) => {
            arc.center.length() + arc.radius * (1.0 + arc.start_angle.abs() + arc.sweep.abs())
        }
    };
    ROUNDING_RELATIVE_TOLERANCE * size
}

/// The rounding slack (radians) of a segment's headings: the size of an arc's angles times
/// [`ROUNDING_RELATIVE_TOLERANCE`] (zero for lines).
pub fn heading_slack(segment: &datamule_geometry::Segment) -> f64 {
    match segment {
        datamule_geometry::Segment::Line(_) => 0.0,
        datamule_geometry::Segment::Arc(arc) => {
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
fn within(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance
}

/// How the verifier integrates transfers.
///
/// # Examples
/// ```
/// use datamule::verify::VerifyOptions;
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

/// Why `datamule verify` could not run (a plan that runs but fails is not an error: see
/// [`verify_command`]'s return value).
#[derive(Debug, thiserror::Error)]
pub enum VerifyError {
    /// The scenario could not be read or is invalid: fix it first.
    #[error("scenario: {0}")]
    Scenario(#[from] ScenarioError),
    /// The plan file could not be read: check the path.
    #[error("cannot read plan {path}")]
    Io {
        /// The path given.
        path: String,
        /// The IO error.
        #[source]
        source: std::io::Error,
    },
    /// The plan file is not plan JSON: fix it.
    #[error("plan: {0}")]
    Plan(#[from] PlanFileError),
    /// Writing the report failed.
    #[error("cannot write the report")]
    Write(#[source] std::io::Error),
}

/// `datamule verify SCENARIO PLAN.json`: reads both files, verifies, and writes `viable` or one
/// violation per line to `out`.
///
/// # Returns
/// `Ok(true)` for a viable plan, `Ok(false)` when violations were printed (the CLI then exits
/// non-zero).
///
/// # Errors
/// [`VerifyError`] when a file cannot be read or parsed, or `out` cannot be written.
pub fn verify_command(
    scenario_path: &Path,
    plan_path: &Path,
    out: &mut impl Write,
) -> Result<bool, VerifyError> {
    let scenario = Scenario::from_path(scenario_path)?;
    let text = std::fs::read_to_string(plan_path).map_err(|source| VerifyError::Io {
        path: plan_path.display().to_string(),
        source,
    })?;
    let plan = PlanFile::from_json_str(&text, &plan_path.display().to_string())?;
    let report = verify_plan(&scenario, &plan);
    writeln!(out, "{report}").map_err(VerifyError::Write)?;
    if !report.is_viable() {
        writeln!(out, "{} violation(s)", report.violations.len()).map_err(VerifyError::Write)?;
    }
    Ok(report.is_viable())
}
