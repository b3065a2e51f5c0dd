//! datamule-format: the file formats of datamule, as plain serde types with no planner inside.
//!
//! - [`ScenarioFile`]: a scenario as written (RON or JSON), unknown fields rejected, defaults
//!   filled in ([`ScenarioFile::parse`], [`ScenarioFile::to_ron_string`]); its nodes share one
//!   circle type, [`CircleSpec`] ([`ScenarioFile::circles`]).
//! - [`ScenarioFile::field_problems`]: every check that needs no geometry (numbers, ids, counts,
//!   Assumption 1, circles inside the field, obstacles, solver ranges); the planner adds the
//!   geometric ones.
//! - [`PlanFile`]: the plan JSON schema (`datamule-plan`, version 1) that `datamule plan`
//!   writes and `datamule verify` reads.
//! - [`ScenarioProblem`] / [`ScenarioError`]: what can be wrong with a scenario, each naming the
//!   node, obstacle or section ([`Subject`]) or the line and column of the text.
//!
//! Only serde, serde_json, ron and thiserror: the planner (`datamule`) and the independent
//! verifier (`datamule-verify`) both read these types, and neither depends on the other.
//!
//! ```
//! use datamule_format::{Format, ScenarioFile};
//! let text = r#"(
//!     field: (width: 100.0, height: 100.0),
//!     agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
//!     end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
//!     sensors: [(id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw)],
//! )"#;
//! let model = ScenarioFile::parse(text, Format::Ron, "example.ron")?;
//! assert_eq!(model.sensors[0].data, 500_000.0); // the paper's 0.5 MB default
//! assert_eq!(model.robot.speed, 4.0);
//! let again = ScenarioFile::parse(&model.to_json_string(), Format::Json, "example.json")?;
//! assert_eq!(again, model);
//! # Ok::<(), datamule_format::ScenarioError>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

/// The optional geographic reference of a scenario imported from GeoJSON.
pub mod geo;
/// The nodes of a scenario file (one circle type for all three kinds).
pub mod node;
/// The plan JSON schema.
pub mod plan;
/// Problems and errors of scenario files.
pub mod problem;
/// The scenario file model.
pub mod scenario;
/// The status file of `datamule replan --status`: what the robots read by the replan time.
pub mod status;
/// The robots' timing tolerances (issue 29).
pub mod timing;
/// Field-level validation of scenario files (everything that needs no geometry).
mod validate;

pub use geo::{GeoReference, ProjectionKind};
pub use node::{CircleSpec, DEFAULT_NODE_DATA, EndSpec, RotationSpec, SensorSpec, StartSpec};
pub use plan::{
    AgentPlan, LostAgent, LostData, Metrics, PLAN_FORMAT, PLAN_VERSION, PlanFile, PlanFileError,
    REPLANNED_PLAN_VERSION, Replan, Restart, SegmentRecord, SegmentRole, TimeBuffer,
    TimingTolerances, VisitRecord,
};
pub use problem::{ScenarioError, ScenarioProblem, Subject, list_problems};
pub use scenario::{
    AfterUpload, AlternativeChoice, ClusterOverrides, DEFAULT_BASE_RATE, DEFAULT_D_SAFE,
    DEFAULT_MAX_TURN_RATE, DEFAULT_MIN_SEPARATION, DEFAULT_SEED, DEFAULT_SPEED, DEFAULT_ZONES,
    DynamicOverrides, FieldSpec, Format, NeverWorseIn, ObstacleSpec, Preset, PriorityModelChoice,
    RADIUS_TOLERANCE, RateSpec, RobotSpec, ScenarioFile, SolverChoice, SolverSpec,
};
pub use status::{NodeRead, STATUS_FORMAT, STATUS_VERSION, StatusFile, StatusFileError};
pub use timing::{DEFAULT_TIMING_RESIDUAL, MAX_SPEED_TOLERANCE, RobotTiming};

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
