//! Viable sub-paths between moving nodes around obstacles (paper Sect. 3.2, Algorithms 3-5).
//!
//! One visiting sequence `(Start, n_1, ..., n_q, End)` of directed data collection circles
//! becomes a smooth, collision-free path for a Dubins car whose timing fits the moving nodes.
//!
//! # Catalogue
//!
//! - [`leg_alternatives`]: the collision-free alternatives `P_ij` between two circles: the
//!   direction-correct tangent, and every blocking hull passed on its positive or negative side,
//!   recursively (Algorithms 3 and 4, Definition 3); optionally the k shortest routes of a
//!   tangent visibility graph ([`AlternativeSource`], beyond the paper).
//! - [`plan_sub_path`] / [`plan_sub_path_with_rng`]: the time-dependent choice of one
//!   alternative per leg minimising `t_full` (Algorithm 5: q0 rule, Eqs. 15-17), or an exact
//!   branch and bound when the instance is small or the search completes within its budget
//!   ([`Solver`], [`Decision`]), and the timed [`SubPath`].
//! - [`time_sub_path`]: the timed sub-path of a given choice (one ant's walk of Algorithm 5).
//! - [`RouteTimer`]: a team's routes timed as Algorithms 3-5 time them, by the same stays as
//!   Algorithm 5's walk, with the best alternative per leg chosen by a Viterbi pass and the
//!   state of a shared prefix reused (beyond the paper); [`RouteTime`], [`TeamProblem`] (every
//!   node of the field in one indexing, each route's [`SubPathProblem`] cut from it).
//! - [`leg_cost_matrix`], [`expected_download`]: Algorithm 2's matrix from the real legs and
//!   the expected stays (beyond the paper).
//! - [`DynamicParams`] (presets [`DynamicParams::paper`] and [`DynamicParams::new`]),
//!   [`AlternativeParams`]: parameters, serde-derivable, with chained setters.
//! - [`SubPathProblem`], [`StartStop`], [`SensorStop`], [`EndStop`]: the input.
//! - [`SubPath`], [`TimedSegment`], [`VisitReport`], [`Alternative`], [`Pass`]: the output.
//! - [`SharedHulls`]: the hulls indexed once for many legs (a bounding-volume hierarchy, and
//!   the hull–hull tangents and wraps cached and shared by every leg and thread); every
//!   function above takes it or a plain slice ([`HullSet`]), with bit-identical results.
//! - [`DynamicError`]: typed errors, naming the nodes of a leg that cannot be driven.
//!
//! # Examples
//!
//! Fig. 1 of the paper in miniature: one obstacle blocks the only direction-correct tangent
//! from the start circle to node 1, so the leg has two alternatives, one per side.
//!
//! ```
//! use datamule_aco_dynamic::{plan_sub_path, DynamicParams, EndStop, SensorStop, StartStop, SubPathProblem};
//! use datamule_geometry::{safety_hull, DirectedCircle, Rotation};
//! use datamule_timing::NodeMotion;
//! use datamule_transmission::{RateModel, PAPER_NODE_DATA};
//! use glam::DVec2;
//! let (v, r_min) = (4.0, 4.0);
//! let circle = |x: f64, y: f64, rotation| DirectedCircle::new(DVec2::new(x, y), 5.0, rotation);
//! let problem = SubPathProblem::new(
//!     v,
//!     RateModel::paper(r_min)?,
//!     StartStop::new("start", circle(0.0, 0.0, Rotation::CounterClockwise)?, 0.0),
//!     vec![SensorStop {
//!         id: "n1".into(),
//!         motion: NodeMotion::new(circle(60.0, 0.0, Rotation::Clockwise)?, 2.0, v)?,
//!         data_bytes: PAPER_NODE_DATA,
//!     }],
//!     EndStop { id: "end".into(), motion: NodeMotion::new(circle(60.0, 40.0, Rotation::CounterClockwise)?, 0.0, v)? },
//! );
//! // A small obstacle in the middle of the first leg.
//! let hulls = vec![safety_hull(&[DVec2::new(30.0, 0.0), DVec2::new(32.0, 1.0)], 4.0, r_min)?];
//! let sub_path = plan_sub_path(&problem, &hulls, &DynamicParams::new())?;
//! assert_eq!(sub_path.alternatives_per_leg[0], 2);
//! assert!(sub_path.path().max_position_gap() < 1e-6);
//! assert!(sub_path.segments.iter().all(|timed| !hulls[0].enters(&timed.segment)));
//! assert!((sub_path.t_full - sub_path.length / v).abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod aco;
mod alternatives;
mod error;
mod exact;
mod fast_stay;
mod jog;
mod leg_cache;
mod link;
mod matrix;
mod params;
mod plan;
mod problem;
mod route;
mod shared;
mod team;
mod timer;
mod tree;
mod visibility;
mod waiting;
mod walk;

pub use aco::{MAX_LOCAL_SEARCH_PASSES, MIN_HEURISTIC_LENGTH};
pub use alternatives::{Alternative, BOUNDARY_TOLERANCE, Pass, leg_alternatives};
pub use error::{DynamicError, NoAlternativeReason};
pub use jog::Jog;
pub use leg_cache::LegCache;
pub use matrix::{PHASE_SAMPLES, expected_download, leg_cost_matrix};
pub use params::{AlternativeParams, AlternativeSource, DEFAULT_MAX_STAYS, DynamicParams, Solver};
pub use plan::{
    Decision, PathPart, RELATIVE_TOLERANCE, SubPath, TimedSegment, VisitReport, plan_sub_path,
    plan_sub_path_with_legs, plan_sub_path_with_rng, retime_sub_path, time_sub_path,
    time_sub_path_with_legs,
};
pub use problem::{BufferEstimate, EndStop, SensorStop, StartStop, StayTolerances, SubPathProblem};
pub use route::MIN_SEGMENT_LENGTH;
pub use shared::{HullSet, SLICE_TREE_MIN_HULLS, SharedHulls};
pub use team::{TeamProblem, TeamSensor};
pub use timer::{PRIORITY_CAP_PENALTY, RouteTime, RouteTimer};
pub use waiting::{MAX_WAIT_REPAIRS, MAX_WAITS_PER_CIRCLE};

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
