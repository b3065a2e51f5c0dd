//! Ant colony clustering of sensor nodes into k visiting sequences: Algorithm 2 of the paper
//! (section 3.1, Eqs. 6–14), a min-max local search beyond it, and a min-max mTSP benchmark mode.
//!
//! # Catalogue
//!
//! * [`cluster_nodes`] / [`cluster_nodes_with_rng`]: Algorithm 2, k sub-permutations
//!   `[Start_l, sensors…, End]` minimising J = max_s (L_s + D_s) (Eqs. 6–14).
//! * [`ClusterParams::paper`] / [`ClusterParams::improved`]: the paper's values (section 5) and a
//!   stronger, still deterministic preset.
//! * [`evaluate_routes`]: checks and costs a given assignment (Eqs. 10–11).
//! * [`priority_filter`]: P^F of Eq. (12).
//! * [`improve`] / [`improve_routes`]: min-max local search (2-opt, or-opt, relocate, swap,
//!   cross-exchange, 2-opt*) with the problem's cost or any per-route cost closure.
//! * [`iterated`]: the pieces of an iterated local search under any route cost
//!   ([`iterated::matrix_descent`], [`iterated::perturb`], [`iterated::sorted_costs`],
//!   [`iterated::lexicographic_less`]; beyond the paper).
//! * [`cluster_nodes_until`]: Algorithm 2 with a caller-supplied stop check (a time budget is the
//!   caller's clock; no crate here reads one).
//! * [`mtsp`]: the min-max mTSP on city coordinates, [`mtsp::solve_mtsp`] (the TSPLIB reader and
//!   the `mtsp` command are in `datamule-cli`).
//!
//! Node indexing is documented in [`problem`]: starts `0..k`, sensors `k..k+n`, ends after.
//!
//! # Examples
//!
//! ```
//! use datamule_aco_cluster::{cluster_nodes, ClusterParams, ClusterProblem, DistanceMatrix, SensorNode};
//! // One agent starting at the origin, three sensors on a line, the end node at x = 4.
//! let points = [[0.0, 0.0], [3.0, 0.0], [1.0, 0.0], [2.0, 0.0], [4.0, 0.0]];
//! let sensors = vec![SensorNode { data: 0.0, priority: 1 }; 3];
//! let problem = ClusterProblem::new(1, sensors, 1, DistanceMatrix::from_points(&points)?, 1.0, 1.0)?;
//! let clustering = cluster_nodes(&problem, &ClusterParams::paper().cycles(20))?;
//! assert_eq!(clustering.routes[0].nodes, vec![0, 2, 3, 1, 4]);
//! assert!((clustering.routes[0].length - 4.0).abs() < 1e-12);
//! # Ok::<(), datamule_aco_cluster::ClusterError>(())
//! ```

#![warn(missing_docs)]
#![forbid(unsafe_code)]

/// Algorithm 2: the ant teams, their feasible sets, choice rules and pheromone updates.
pub mod colony;
/// Cost parts L_s, D_s, J_s and J (Eqs. 10–12).
pub mod cost;
/// Typed errors.
pub mod error;
/// Iterated local search pieces: matrix descent, perturbation, lexicographic comparison.
pub mod iterated;
/// Min-max local search beyond the paper.
pub mod local_search;
/// The min-max mTSP benchmark mode on city coordinates.
pub mod mtsp;
/// Colony parameters and presets.
pub mod params;
/// The validated problem and node indexing.
pub mod problem;

pub use colony::{
    candidate_count, cluster_nodes, cluster_nodes_until, cluster_nodes_with_rng, team_count,
};
pub use cost::{Clustering, Route, evaluate_routes, priority_filter};
pub use error::{ClusterError, MtspError};
pub use local_search::{Screen, improve, improve_routes, improve_routes_screened, neighbour_lists};
pub use params::{BestDeposit, ChoiceRule, ClusterParams, LocalSearchMode, PriorityModel};
pub use problem::{ClusterProblem, DistanceMatrix, SensorNode};

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
