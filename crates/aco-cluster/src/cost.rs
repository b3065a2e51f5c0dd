//! The cost of a set of routes: L_s, D_s, J_s (Eq. 10), J = max_s J_s (Eq. 11) and the priority
//! filter P^F (Eq. 12).
//!
//! # Interpretation
//!
//! For a route `Start_s = σ_0, σ_1, …, σ_m = End` the *length-time* is the path length plus the
//! collection term `v·g_i/r1` of every sensor node on it: `L_s = Σ d(σ_t, σ_{t+1}) + Σ v·g_i/r1`.
//! `L_s(i)` is the length-time accumulated from the start up to the *arrival* at sensor node `i`
//! (the collection terms of the sensor nodes before `i`, not that of `i` itself).
//! With [`PriorityModel::Literal`] (the formula as printed) `D_s(i) = L_s(i)·P^F_i / L_s` and
//! `D_s = Σ_i D_s(i)`, a number without unit; with [`PriorityModel::Weighted`] (the default)
//! `D_s = Σ_i P^F_i·L_s(i)`, the priority-weighted sum of arrival length-times, in metres. In both
//! `J_s = L_s + D_s`. When the problem drops the priority term
//! (`ClusterProblem::with_priority_term(false)`), `D_s = 0` and `J_s = L_s`. When `L_s = 0` (all
//! nodes at one place, no data) or the route holds no sensor node, `D_s` is 0.

use serde::{Deserialize, Serialize};

use crate::error::ClusterError;
use crate::params::PriorityModel;
use crate::problem::ClusterProblem;

/// One agent's visiting sequence and its cost parts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Route {
    /// Agent index l (0-based); the route begins at node `agent` (Start_l).
    pub agent: usize,
    /// Node indices: Start_l, sensor nodes in visiting order, one end node.
    pub nodes: Vec<usize>,
    /// L_s: path length plus collection lengths `v·g_i/r1`.
    pub length: f64,
    /// D_s: the priority cost (0 when the problem drops the priority term); metres under
    /// [`PriorityModel::Weighted`], without unit under [`PriorityModel::Literal`].
    pub priority_cost: f64,
    /// J_s = L_s + D_s.
    pub cost: f64,
}

/// The result of the clustering: one route per agent and the team cost J.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clustering {
    /// Route `l` belongs to agent `l`.
    pub routes: Vec<Route>,
    /// J = max_s J_s (Eq. 11).
    pub cost: f64,
}

/// The priority filter P^F_i = (max_j P_j + 1 − P_i) / max_j P_j of Eq. (12), max over the given
/// priorities. Priority 1 maps to 1, the largest priority to `1 / max_j P_j`. Empty input gives an
/// empty vector.
///
/// # Examples
///
/// ```
/// let pf = datamule_aco_cluster::priority_filter(&[1, 2, 4]);
/// assert_eq!(pf, vec![1.0, 0.75, 0.25]);
/// ```
pub fn priority_filter(priorities: &[u32]) -> Vec<f64> {
    let max = priorities.iter().copied().max().unwrap_or(1).max(1) as f64;
    priorities
        .iter()
        .map(|p| (max + 1.0 - *p as f64) / max)
        .collect()
}

/// Checks `routes` (one per agent, `[Start_l, sensors…, End]`, every sensor exactly once) and
/// returns their cost parts as a [`Clustering`].
///
/// # Errors
///
/// [`ClusterError::RouteCount`], [`ClusterError::RouteShape`], [`ClusterError::RouteEnd`],
/// [`ClusterError::NotASensor`], [`ClusterError::SensorRepeated`], [`ClusterError::SensorMissing`].
///
/// # Examples
///
/// ```
/// use datamule_aco_cluster::{evaluate_routes, ClusterProblem, DistanceMatrix, SensorNode};
/// // Start 0 at x=0, sensor 1 at x=3, end 2 at x=7; v·g/r1 = 1·2/1 = 2.
/// let d = DistanceMatrix::from_points(&[[0.0, 0.0], [3.0, 0.0], [7.0, 0.0]])?;
/// let sensor = SensorNode { data: 2.0, priority: 1 };
/// let problem = ClusterProblem::new(1, vec![sensor], 1, d, 1.0, 1.0)?;
/// let clustering = evaluate_routes(&problem, &[vec![0, 1, 2]])?;
/// // L = 3 + 4 + 2 = 9; weighted (default) D = L(1)·P^F = 3 m.
/// assert!((clustering.cost - (9.0 + 3.0)).abs() < 1e-12);
/// // Literal Eq. (10): D = L(1)·P^F/L = 3·1/9.
/// let literal = problem.with_priority_model(datamule_aco_cluster::PriorityModel::Literal);
/// let clustering = evaluate_routes(&literal, &[vec![0, 1, 2]])?;
/// assert!((clustering.cost - (9.0 + 3.0 / 9.0)).abs() < 1e-12);
/// # Ok::<(), datamule_aco_cluster::ClusterError>(())
/// ```
pub fn evaluate_routes(
    problem: &ClusterProblem,
    routes: &[Vec<usize>],
) -> Result<Clustering, ClusterError> {
    check_routes(problem, routes)?;
    let filter = sensor_filter(problem);
    Ok(clustering_from_routes(problem, &filter, routes))
}

/// P^F per node index: the Eq. (12) value for sensor nodes, 1 for start and end nodes (the weight
/// end nodes get in the choice rule).
pub(crate) fn sensor_filter(problem: &ClusterProblem) -> Vec<f64> {
    let priorities: Vec<u32> = problem.sensors().iter().map(|s| s.priority).collect();
    let filter = priority_filter(&priorities);
    let mut per_node = vec![1.0; problem.n_nodes()];
    for (offset, value) in filter.into_iter().enumerate() {
        per_node[problem.n_agents() + offset] = value;
    }
    per_node
}

/// Precomputed per-node tables for fast, branch-free route costing (used by the local search).
pub(crate) struct RouteCoster<'p> {
    size: usize,
    distances: &'p [f64],
    /// v·g_i/r1 for sensors, 0 otherwise.
    collection: Vec<f64>,
    /// P^F for sensors, 0 otherwise.
    weight: Vec<f64>,
    priority_term: bool,
    model: PriorityModel,
}

impl<'p> RouteCoster<'p> {
    pub(crate) fn new(problem: &'p ClusterProblem, filter: &[f64]) -> Self {
        let nodes = problem.n_nodes();
        let collection = (0..nodes).map(|n| problem.collection_length(n)).collect();
        let weight = (0..nodes)
            .map(|n| if problem.is_sensor(n) { filter[n] } else { 0.0 })
            .collect();
        Self {
            size: nodes,
            distances: problem.distances().as_slice(),
            collection,
            weight,
            priority_term: problem.priority_term(),
            model: problem.priority_model(),
        }
    }

    /// J_s of `route` (same value as `route_cost`).
    #[inline]
    pub(crate) fn cost(&self, route: &[usize]) -> f64 {
        let mut length = 0.0;
        if self.priority_term {
            let mut weighted = 0.0;
            for pair in route.windows(2) {
                length += self.distances[pair[0] * self.size + pair[1]];
                weighted += length * self.weight[pair[1]];
                length += self.collection[pair[1]];
            }
            length + priority_cost(self.model, length, weighted)
        } else {
            for pair in route.windows(2) {
                length += self.distances[pair[0] * self.size + pair[1]] + self.collection[pair[1]];
            }
            length
        }
    }
}

/// Cost parts `(L_s, D_s, J_s)` of one route, unchecked.
pub(crate) fn route_parts(problem: &ClusterProblem, filter: &[f64], route: &[usize]) -> (f64, f64) {
    let distances = problem.distances();
    let mut length = 0.0;
    let mut weighted = 0.0;
    for pair in route.windows(2) {
        length += distances.get(pair[0], pair[1]);
        let node = pair[1];
        if problem.is_sensor(node) {
            weighted += length * filter[node];
            length += problem.collection_length(node);
        }
    }
    let priority_cost = if problem.priority_term() {
        priority_cost(problem.priority_model(), length, weighted)
    } else {
        0.0
    };
    (length, priority_cost)
}

/// D_s from the route's length-time `L_s` and `Σ_i P^F_i·L_s(i)`.
#[inline]
fn priority_cost(model: PriorityModel, length: f64, weighted: f64) -> f64 {
    match model {
        PriorityModel::Literal if length > 0.0 => weighted / length,
        PriorityModel::Weighted => weighted,
        _ => 0.0,
    }
}

/// J_s of one route, unchecked.
pub(crate) fn route_cost(problem: &ClusterProblem, filter: &[f64], route: &[usize]) -> f64 {
    let (length, priority_cost) = route_parts(problem, filter, route);
    length + priority_cost
}

pub(crate) fn clustering_from_routes(
    problem: &ClusterProblem,
    filter: &[f64],
    routes: &[Vec<usize>],
) -> Clustering {
    let routes: Vec<Route> = routes
        .iter()
        .enumerate()
        .map(|(agent, nodes)| {
            let (length, priority_cost) = route_parts(problem, filter, nodes);
            Route {
                agent,
                nodes: nodes.clone(),
                length,
                priority_cost,
                cost: length + priority_cost,
            }
        })
        .collect();
    let cost = routes.iter().map(|r| r.cost).fold(0.0, f64::max);
    Clustering { routes, cost }
}

pub(crate) fn check_routes(
    problem: &ClusterProblem,
    routes: &[Vec<usize>],
) -> Result<(), ClusterError> {
    if routes.len() != problem.n_agents() {
        return Err(ClusterError::RouteCount {
            expected: problem.n_agents(),
            got: routes.len(),
        });
    }
    let mut seen = vec![false; problem.n_nodes()];
    for (agent, route) in routes.iter().enumerate() {
        if route.len() < 3 || route[0] != agent {
            return Err(ClusterError::RouteShape { agent });
        }
        let last = route[route.len() - 1];
        if !problem.is_end(last) {
            return Err(ClusterError::RouteEnd { agent, node: last });
        }
        for &node in &route[1..route.len() - 1] {
            if !problem.is_sensor(node) {
                return Err(ClusterError::NotASensor { agent, node });
            }
            if seen[node] {
                return Err(ClusterError::SensorRepeated { node });
            }
            seen[node] = true;
        }
    }
    if let Some(node) = problem.sensor_nodes().find(|&node| !seen[node]) {
        return Err(ClusterError::SensorMissing { node });
    }
    Ok(())
}
