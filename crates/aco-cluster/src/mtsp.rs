//! Benchmark mode: the single-depot min-max mTSP on city coordinates (TSPLIB `EUC_2D` instances;
//! the reader and the `mtsp` command are in `datamule-cli`, this crate does no IO).
//!
//! Every salesman starts and ends at the depot (node 1 of the file, index 0 here), every other city
//! is visited once by one salesman, and the objective is the longest closed tour with real
//! (unrounded) Euclidean distances. The instance is mapped onto a [`ClusterProblem`] with m start
//! copies of the depot, the cities 2..=n as sensor nodes (no data, equal priority), one end copy
//! of the depot, and the priority term dropped (J_s = L_s = the closed tour length).

use serde::{Deserialize, Serialize};

use crate::colony::cluster_nodes_until;
use crate::error::MtspError;
use crate::params::ClusterParams;
use crate::problem::{ClusterProblem, DistanceMatrix, SensorNode};

/// A min-max mTSP solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MtspSolution {
    /// One closed tour per salesman, 0-based city indices, each `[0, …, 0]`.
    pub tours: Vec<Vec<usize>>,
    /// Length of each tour (real Euclidean).
    pub lengths: Vec<f64>,
    /// The longest tour length (the objective).
    pub longest: f64,
}

/// Named parameter sets for the mTSP mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MtspPreset {
    /// [`ClusterParams::paper`] unchanged.
    Paper,
    /// [`ClusterParams::improved`] with symmetric pheromone (tour direction does not matter).
    Improved,
}

/// The parameters of `preset`.
pub fn mtsp_params(preset: MtspPreset) -> ClusterParams {
    match preset {
        MtspPreset::Paper => ClusterParams::paper(),
        MtspPreset::Improved => ClusterParams::improved().symmetric_pheromone(true),
    }
}

/// The [`ClusterProblem`] for the min-max mTSP on `coordinates` (depot = index 0) with `salesmen`
/// tours: nodes `0..m` are depot copies (starts), `m..m+n-1` the cities `1..n`, node `m+n-1` the
/// depot copy (end).
///
/// # Errors
///
/// [`MtspError::Salesmen`] unless `1 ≤ salesmen ≤ n − 1`; [`MtspError::Cluster`] for non-finite
/// coordinates.
pub fn mtsp_problem(
    coordinates: &[[f64; 2]],
    salesmen: usize,
) -> Result<ClusterProblem, MtspError> {
    let cities = coordinates.len().saturating_sub(1);
    if salesmen == 0 || salesmen > cities {
        return Err(MtspError::Salesmen { salesmen, cities });
    }
    let depot = coordinates[0];
    let mut points = vec![depot; salesmen];
    points.extend_from_slice(&coordinates[1..]);
    points.push(depot);
    let distances = DistanceMatrix::from_points(&points)?;
    let sensors = vec![
        SensorNode {
            data: 0.0,
            priority: 1
        };
        cities
    ];
    Ok(ClusterProblem::new(salesmen, sensors, 1, distances, 1.0, 1.0)?.with_priority_term(false))
}

/// Solves the min-max mTSP on `coordinates` (depot = index 0) with `salesmen` tours.
///
/// # Errors
///
/// As [`mtsp_problem`], and [`MtspError::Cluster`] for bad `params`.
pub fn solve_mtsp(
    coordinates: &[[f64; 2]],
    salesmen: usize,
    params: &ClusterParams,
) -> Result<MtspSolution, MtspError> {
    solve_mtsp_until(coordinates, salesmen, params, &|| false)
}

/// [`solve_mtsp`] that ends the colony early once `stop()` returns `true` (see
/// [`cluster_nodes_until`]); the command line builds `stop` from a clock for `--time-limit`.
///
/// # Errors
///
/// As [`solve_mtsp`].
pub fn solve_mtsp_until(
    coordinates: &[[f64; 2]],
    salesmen: usize,
    params: &ClusterParams,
    stop: &dyn Fn() -> bool,
) -> Result<MtspSolution, MtspError> {
    let problem = mtsp_problem(coordinates, salesmen)?;
    let clustering = cluster_nodes_until(&problem, params, stop)?;
    let to_city = |node: usize| {
        if problem.is_sensor(node) {
            node - salesmen + 1
        } else {
            0
        }
    };
    let tours: Vec<Vec<usize>> = clustering
        .routes
        .iter()
        .map(|r| r.nodes.iter().map(|&n| to_city(n)).collect())
        .collect();
    let lengths: Vec<f64> = tours.iter().map(|t| tour_length(coordinates, t)).collect();
    let longest = lengths.iter().copied().fold(0.0, f64::max);
    Ok(MtspSolution {
        tours,
        lengths,
        longest,
    })
}

/// Length of the path through `tour` (0-based city indices) with real Euclidean distances.
pub fn tour_length(coordinates: &[[f64; 2]], tour: &[usize]) -> f64 {
    tour.windows(2)
        .map(|p| {
            let (a, b) = (coordinates[p[0]], coordinates[p[1]]);
            (a[0] - b[0]).hypot(a[1] - b[1])
        })
        .sum()
}
