//! datamule: path planning for data-collecting Dubins-car teams that read priority, moving
//! sensor nodes in a field with obstacles: the library over the algorithm crates (no command
//! line, no terminal, no drawing; those are in `datamule-cli`).
//!
//! Entry points:
//! - [`Scenario`]: a validated scenario, read from RON or JSON ([`Scenario::from_ron_str`],
//!   [`Scenario::from_path`]); [`ScenarioFile`] is the serde input model, and validation
//!   reports every [`ScenarioProblem`] at once (paper §2, Assumption 1, Definition 2).
//! - [`plan()`] / [`plan_with_progress`]: Algorithm 1 (§3): Algorithm 2 clusters and orders the
//!   nodes, Algorithms 3-5 plan every sub-path; [`PlanOptions`] picks `k`, seed and [`Preset`].
//! - [`PlanFile`]: the plan JSON schema (`datamule-plan`, version 1), with the paper's three
//!   measurements (§4) and Algorithm 2's estimate (Fig. 2) in [`Metrics`].
//! - [`bounds`]: provable lower bounds on the collection time ([`bounds::lower_bound`],
//!   [`bounds::model_bound`]) and the exact optimum of small fields ([`bounds::exact_optimum`]).
//! - [`generate::generate`]: random valid scenarios in the paper's style (§5).
//!
//! The file formats are in `datamule-format` (re-exported as [`format`](mod@format)), the independent
//! verifier in `datamule-verify`, the command line and its outputs in `datamule-cli`.
//!
//! ```
//! let text = r#"(
//!     field: (width: 100.0, height: 100.0),
//!     agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
//!     end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
//!     sensors: [
//!         (id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw, priority: 1),
//!         (id: "N1", center: (50.0, 50.0), radius: 6.0, rotation: cw, priority: 2),
//!         (id: "N3", center: (20.0, 80.0), radius: 20.0, rotation: cw, data: -1.0),
//!     ],
//! )"#;
//! // All four problems are reported: the duplicate id, the concentric circles (no tangent), the
//! // radius outside [Rmin, 2 Rmin] = [4, 8] m and the negative data.
//! let Err(datamule::ScenarioError::Invalid(problems)) = datamule::Scenario::from_ron_str(text)
//! else { panic!("expected problems") };
//! assert_eq!(problems.len(), 4);
//!
//! // Fixed, the scenario plans, and the plan passes the independent verifier.
//! let text = text.replace("(id: \"N1\", center: (50.0, 50.0), radius: 6.0", "(id: \"N2\", center: (75.0, 60.0), radius: 6.0")
//!     .replace("radius: 20.0, rotation: cw, data: -1.0", "radius: 8.0, rotation: cw");
//! let scenario = datamule::Scenario::from_ron_str(&text)?;
//! let plan = datamule::plan(&scenario, &datamule::PlanOptions::new(1).seed(3))?;
//! assert_eq!(plan.agents[0].sequence.len(), 3);
//! assert_eq!(plan.metrics.full_time, plan.agents[0].t_full);
//! assert!(plan.metrics.priority_time <= plan.metrics.full_time);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod bounds;
pub mod error;
pub mod generate;
pub mod plan;
pub mod preset;
pub mod problem;
pub mod record;
pub mod replan;
pub mod scenario;

pub use plan::{PlanError, PlanOptions, Progress, plan, plan_with_progress};
// The algorithm crates, re-exported so users of the facade need only one dependency.
pub use datamule_aco_cluster as aco_cluster;
pub use datamule_aco_dynamic as aco_dynamic;
pub use datamule_geometry as geometry;
pub use datamule_timing as timing;
pub use datamule_transmission as transmission;
// The file formats, re-exported: plans and scenarios as written.
pub use datamule_format as format;
pub use datamule_format::{
    AgentPlan, Format, Metrics, PLAN_FORMAT, PLAN_VERSION, PlanFile, PlanFileError, Preset,
    ScenarioError, ScenarioFile, ScenarioProblem, SegmentRecord, SegmentRole, Subject, VisitRecord,
};
pub use scenario::{EndNode, Field, Obstacle, Robot, Scenario, SensorNode, StartNode};

/// The embedded paper scenario (`scenarios/paper.ron`, the generator's seed-2 field: 40 sensor
/// nodes, 15 obstacles, 5 start nodes).
pub const PAPER_SCENARIO: &str = include_str!("../../../scenarios/paper.ron");

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
