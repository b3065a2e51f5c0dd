//! The improved preset's search for teams: Algorithm 2 on the obstacle-aware matrix
//! ([`cost_matrix`]), then local search under the route timer (`datamule-aco-dynamic`'s
//! [`RouteTimer`]) from three starts, iterated (`super::iterated`); it hands on the best
//! distinct teams ([`improved_finalists`]).
//!
//! 1. [`cost_matrix`]: Algorithm 2's matrix from the real leg machinery: the shortest
//!    collision-free, direction-correct alternative between the two circles, plus, for a
//!    sensor node, the expected stay on its circle and its share of the expected upload.
//! 2. Algorithm 2 (the improved colony) on that matrix; above
//!    [`ImproveParams::colony_search_limit`] nodes one descent of its routes on the matrix
//!    instead of the colony's own local search.
//! 3. The route timer times every candidate sequence as Algorithms 3-5 time it (start pose,
//!    leg alternatives, the phase at each arrival, the zone's rate, loops, the upload),
//!    choosing one alternative per leg by a Viterbi pass; the routes are improved by
//!    `datamule_aco_cluster::improve_routes` for the min-max of `t_full + D/v`, then iterated
//!    (perturb, search again). A move is timed only when the matrix's estimate says it may win
//!    ([`ImproveParams::screen_loops`]); a last search from the best team runs without that
//!    screen.

use datamule_aco_cluster::iterated::{matrix_descent, matrix_route_cost};
use datamule_aco_cluster::{
    Clustering, DistanceMatrix, LocalSearchMode, Route, Screen, cluster_nodes, neighbour_lists,
};
use datamule_aco_dynamic::{AlternativeParams, RouteTimer, leg_cost_matrix};
use datamule_format::Preset;

use crate::error::PlanError;
use crate::plan::context::PlanContext;
use crate::plan::options::PlanOptions;
use crate::preset::{ImproveParams, cluster_params, improved_alternatives};
use crate::problem::{check_counts, cluster_problem_on};
use crate::scenario::Scenario;

/// What the improved preset must not be worse than: the paper preset's plan for the same
/// scenario, `k` and seed (the improved plan computes it first).
///
/// Its routes are one more start of the local search, and its top-priority time, if given,
/// caps the search's: a route whose last top-priority node is read after `priority_time` pays
/// [`datamule_aco_dynamic::PRIORITY_CAP_PENALTY`] per second late.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The reference's routes in the clustering's node indexing.
    pub routes: Vec<Vec<usize>>,
    /// When the reference has read every top-priority node, seconds; `None` when the plan
    /// need not be as early ([`datamule_format::NeverWorseIn::FullTime`]): no cap.
    pub priority_time: Option<f64>,
}

/// The obstacle-aware matrix of Algorithm 2 for the timer's team (node indexing as
/// [`crate::problem::cluster_problem`]), in metres (time × `v`): [`leg_cost_matrix`] with
/// [`ImproveParams::matrix_neighbours`] real legs per node and ten times the field's
/// half-perimeter for a leg that cannot be driven.
///
/// # Errors
/// [`PlanError::NoAgents`], [`PlanError::NotEnoughStarts`], [`PlanError::TooManyAgents`],
/// [`PlanError::Cluster`].
pub fn cost_matrix(
    scenario: &Scenario,
    k: usize,
    timer: &mut RouteTimer<'_>,
    params: &ImproveParams,
) -> Result<DistanceMatrix, PlanError> {
    check_counts(scenario, k)?;
    let unreachable = 10.0 * (scenario.field().width + scenario.field().height);
    let data = leg_cost_matrix(timer, params.matrix_neighbours, unreachable);
    DistanceMatrix::new(timer.problem().len(), data).map_err(PlanError::Cluster)
}

/// The improved preset's clustering: Algorithm 2 on [`cost_matrix`], then local search under
/// [`RouteTimer`]'s time-dependent cost.
///
/// The returned routes use the clustering's node indexing; each route's `length` is the timed
/// estimate `t_full · v` (so `length / v` is an estimate of the planned time that includes
/// obstacles, rotations and phases), `priority_cost` the priority term `D` and `cost` the
/// route's `J = t_full + D / v` in seconds.
///
/// # Errors
/// [`PlanError::NoAgents`], [`PlanError::NotEnoughStarts`], [`PlanError::TooManyAgents`],
/// [`PlanError::Cluster`].
pub fn improved_clustering(
    scenario: &Scenario,
    k: usize,
    seed: u64,
    params: &ImproveParams,
    reference: Option<&Reference>,
) -> Result<ImprovedClustering, PlanError> {
    let mut finalists = improved_finalists(scenario, k, seed, params, reference, &|_| {})?;
    Ok(finalists.swap_remove(0))
}

/// [`improved_clustering`]'s finalists: the best distinct teams the search found, as many as
/// the larger of [`ImproveParams::finalists`] and [`ImproveParams::finalists_when_delayed`]
/// (at least one; one without a reference), best first by the search's key, so the first is
/// [`improved_clustering`]'s; `progress` is told the share of the stay budget spent, in
/// permille (0 to 1000, rising; called at most once per permille, from the searching threads).
///
/// # Errors
/// As [`improved_clustering`].
pub fn improved_finalists(
    scenario: &Scenario,
    k: usize,
    seed: u64,
    params: &ImproveParams,
    reference: Option<&Reference>,
    progress: &(dyn Fn(u32) + Sync),
) -> Result<Vec<ImprovedClustering>, PlanError> {
    let mut context = PlanContext::new(scenario, &PlanOptions::new(k).seed(seed))?;
    context.improve = *params;
    finalists(&context, reference, progress)
}

/// [`improved_finalists`] in a plan call's context (its scenario, `k`, seed, problems and
/// [`ImproveParams`]).
pub(crate) fn finalists(
    context: &PlanContext<'_>,
    reference: Option<&Reference>,
    progress: &(dyn Fn(u32) + Sync),
) -> Result<Vec<ImprovedClustering>, PlanError> {
    let PlanContext {
        scenario,
        k,
        seed,
        improve: params,
        team,
        euclidean,
        ..
    } = context;
    let (k, seed) = (*k, *seed);
    let alternatives = improved_alternatives(scenario, seed, k, params);
    let mut timer = RouteTimer::new(team, alternatives, params.timer_alternatives)
        .with_priority_weight(params.priority_weight)
        .with_priority_cap(reference.and_then(|r| r.priority_time));
    let matrix = cost_matrix(scenario, k, &mut timer, params)?;
    let problem = cluster_problem_on(scenario, k, matrix)?;
    let mut colony = cluster_params(scenario.solver(), Preset::Improved, seed);
    if scenario.sensors().len() > params.colony_search_limit {
        colony.local_search = LocalSearchMode::Off;
    }
    let clustering = cluster_nodes(&problem, &colony).map_err(PlanError::Cluster)?;
    let mut routes: Vec<Vec<usize>> = clustering.routes.into_iter().map(|r| r.nodes).collect();
    let neighbours = neighbour_lists(&problem, params.neighbours);
    if colony.local_search == LocalSearchMode::Off {
        // In place of the colony's own local search: one descent of the final routes on the
        // matrix, far cheaper per move than the timer (1000 nodes, k = 10: 16 % shorter plans).
        matrix_descent(&mut routes, &neighbours, problem.distances());
    }
    let budget = params.max_stays.max(
        params
            .stays_per_node
            .saturating_mul(scenario.sensors().len() as u64),
    );
    // The starts: Algorithm 2 on the obstacle-aware matrix, on the paper's Euclidean matrix,
    // and the reference's sequences.
    let euclidean_start =
        params.euclidean_start && scenario.sensors().len() <= params.colony_search_limit;
    let reference = reference.filter(|r| r.routes.len() == routes.len());
    let mut starts = vec![Start::Routes(routes)];
    if euclidean_start {
        starts.push(Start::Euclidean);
    }
    if let Some(reference) = reference {
        starts.push(Start::Routes(reference.routes.clone()));
    }
    let routes_of = |start: Start| match start {
        Start::Routes(routes) => Ok(routes),
        Start::Euclidean => {
            let other = cluster_nodes(euclidean, &colony).map_err(PlanError::Cluster)?;
            Ok(other.routes.into_iter().map(|r| r.nodes).collect())
        }
    };
    // The screen's estimate: the matrix length of the route over the speed, seconds.
    let speed = scenario.robot().speed;
    let estimate = |route: &[usize]| matrix_route_cost(problem.distances(), route) / speed;
    let margin = params.screen_loops * std::f64::consts::TAU / scenario.robot().max_turn_rate;
    let settings = super::iterated::Settings {
        budget,
        perturbations: params.perturbations,
        seed,
        screen: margin.is_finite().then_some(Screen {
            estimate: &estimate,
            margin,
        }),
        // Without a reference there is no never-worse rule to meet: the best team alone.
        finalists: if reference.is_some() {
            params.finalists.max(params.finalists_when_delayed)
        } else {
            1
        },
    };
    let teams = super::iterated::iterated_search(
        &mut timer,
        starts,
        routes_of,
        &neighbours,
        &settings,
        progress,
    )?;
    Ok(teams
        .into_iter()
        .map(|routes| finish(&mut timer, routes, speed))
        .collect())
}

/// Where one local search of [`improved_finalists`] starts.
enum Start {
    /// From these routes.
    Routes(Vec<Vec<usize>>),
    /// From Algorithm 2 (improved colony) on the paper's Euclidean matrix.
    Euclidean,
}

/// A searched team with every end node tried per route, timed: the routes with their timed
/// estimates and the timer's choices.
fn finish(
    timer: &mut RouteTimer<'_>,
    mut routes: Vec<Vec<usize>>,
    speed: f64,
) -> ImprovedClustering {
    let ends = timer.problem().ends();
    if ends.len() > 1 {
        for route in &mut routes {
            let last = route.len() - 1;
            let mut best = (timer.cost(route), route[last]);
            for end in ends.clone() {
                route[last] = end;
                let cost = timer.cost(route);
                if cost < best.0 {
                    best = (cost, end);
                }
            }
            route[last] = best.1;
        }
    }
    let mut choices = Vec::with_capacity(routes.len());
    let routes: Vec<Route> = routes
        .into_iter()
        .enumerate()
        .map(|(agent, nodes)| {
            let timed = timer.time(&nodes);
            let (t_full, priority) = timed
                .as_ref()
                .map_or((f64::INFINITY, 0.0), |t| (t.t_full, t.priority));
            choices.push(timed.map(|t| t.choice));
            Route {
                agent,
                nodes,
                length: t_full * speed,
                priority_cost: priority,
                cost: t_full + priority / speed,
            }
        })
        .collect();
    let cost = routes.iter().map(|r| r.cost).fold(0.0, f64::max);
    ImprovedClustering {
        clustering: Clustering { routes, cost },
        choices,
        alternatives: timer.alternatives(),
    }
}

/// What [`improved_clustering`] found: the routes, and for each the timer's choice of
/// alternatives (indices into the alternatives that `alternatives` enumerates).
#[derive(Debug, Clone, PartialEq)]
pub struct ImprovedClustering {
    /// The routes in the clustering's node indexing, with timed estimates.
    pub clustering: Clustering,
    /// Per route, the timer's alternative per leg (`None` if the route could not be timed).
    pub choices: Vec<Option<Vec<usize>>>,
    /// The alternative parameters the choices index.
    pub alternatives: AlternativeParams,
}

#[cfg(test)]
mod tests;
