//! The independent plan verifier: checks every condition of Definition 1 on a plan file against
//! its scenario and reports every violation with where it is.
//!
//! It depends on the file types of `datamule-format` and on no planner crate, and re-derives
//! everything from the scenario as written and the plan's segments: node positions at time `t`
//! from centre, radius, rotation, initial angle and speed ([`model::Orbit`]), the rate
//! staircase of Eqs. (4)-(5) ([`model::Staircase`]), the path pieces ([`path::Segment`], read
//! from the plan's records), the safety hulls of Definition 2 ([`hull::safety_hulls`]), exact
//! segment–polygon distances ([`distance`]), and the transfers by stepping time along the
//! driven segments. The facts validation would establish (positive speed, radii and rates,
//! finite numbers, unique ids) it checks itself ([`Violation::ScenarioInvalid`]).
//!
//! Entry points:
//! - [`verify_plan`] / [`verify_plan_with`]: a [`ScenarioFile`](datamule_format::ScenarioFile)
//!   and a [`PlanFile`](datamule_format::PlanFile) in, a [`VerifyReport`] of typed
//!   [`Violation`]s out.
//! - [`verify_plan_json`]: the same from scenario text (RON or JSON) and plan JSON.
//! - [`verify_plan_self`]: a plan against the scenario copy it carries.
//! - [`verify_command`]: what `datamule verify SCENARIO PLAN.json` runs.
//! - [`scenario_model`]: the verifier's model of a scenario file.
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
//! Beyond Definition 1: the field boundary, the robots' separation, a claimed timing margin,
//! and, when the scenario sets timing tolerances (issue 29), the time buffers, the jogs that
//! realise them, the stays under the stay rule and the separation grown by each robot's
//! timing slack ([`checks::buffers`], [`checks::team::check_robust_separation`]).
//!
//! ```
//! use datamule_verify::{VerifyReport, Violation};
//! let report = VerifyReport { violations: vec![Violation::NodeMissing { node: "N3".into() }] };
//! assert!(!report.is_viable());
//! assert_eq!(report.to_string(), "node N3: not visited by any agent");
//! assert_eq!(VerifyReport::default().to_string(), "viable");
//! ```

/// The verifier's own angle helpers.
pub mod angle;
/// The checks over the plain model.
pub mod checks;
/// `datamule verify SCENARIO PLAN.json`.
mod command;
/// Exact distances between path pieces and polygons.
pub mod distance;
/// The safety hulls of Definition 2, built from the scenario's obstacles.
pub mod hull;
/// The verifier's own model of a scenario and a plan.
pub mod model;
/// How the verifier integrates transfers.
mod options;
/// The verifier's own path pieces, read from the plan's segment records.
pub mod path;
/// Reading a scenario file and a plan file into the model, and the record/metric checks.
mod plan_checks;
/// A replanned plan's prefixes against the original plan.
mod replan_prefix;
/// The facts of a scenario file the verifier relies on, checked.
mod scenario_check;
/// The plan's scenario copy against the scenario given.
mod scenario_copy;
/// The tolerances.
mod tolerance;
/// The typed violations.
pub mod violation;

pub use command::{VerifyError, verify_command, verify_plan_json};
pub use options::VerifyOptions;
pub use plan_checks::{scenario_model, verify_plan, verify_plan_self, verify_plan_with};
pub use replan_prefix::check_replan_prefix;
pub use scenario_copy::scenario_mismatch;
pub use tolerance::{
    CLEARANCE_TOLERANCE, CURVATURE_RELATIVE_TOLERANCE, DEFAULT_DATA_TOLERANCE, DEFAULT_TIME_STEP,
    DISTANCE_TOLERANCE, HEADING_TOLERANCE, HULL_TOLERANCE, MAX_STEPS_PER_SESSION,
    ON_CIRCLE_TOLERANCE, POSITION_TOLERANCE, ROUNDING_RELATIVE_TOLERANCE, Scale,
    TIME_ABSOLUTE_TOLERANCE, TIME_RELATIVE_TOLERANCE, heading_slack, rounding_slack,
};
pub use violation::{VerifyReport, Violation};

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
