//! The `improved` preset (beyond the paper): obstacle-aware clustering, then local search under
//! the true time-dependent cost.
//!
//! The paper's Algorithm 2 clusters on distances between circle centres and ignores obstacles,
//! the circles' rotations and the nodes' phases, so its estimate is far below the planned time
//! (Fig. 2) and its sequences are not the best ones for the real cost. This module closes the
//! gap in three steps:
//!
//! 1. [`cost_matrix`]: Algorithm 2's matrix from the real leg machinery: the shortest
//!    collision-free, direction-correct alternative between the two circles
//!    ([`datamule_aco_dynamic::leg_alternatives`]), plus, for a sensor node, the expected stay on
//!    its circle (the download at the rate of a uniformly random phase,
//!    [`datamule_aco_dynamic::expected_download`],
//!    plus half a loop to reach the departure tangent) and its share of the expected upload.
//! 2. Algorithm 2 (the improved colony, [`crate::params::cluster_params`]) on that matrix;
//!    above [`ImproveParams::colony_search_limit`] nodes, where the colony runs without its own
//!    local search, one descent of its routes on the matrix instead
//!    ([`datamule_aco_cluster::iterated::matrix_descent`]).
//! 3. [`RouteTimer`] (`datamule-aco-dynamic`'s timing engine): every candidate sequence timed as Algorithms 3-5 time it (start pose, leg
//!    alternatives, the phase at each arrival, the zone's rate, loops, the upload), choosing one
//!    alternative per leg by a Viterbi pass over the earliest arrival per alternative; the
//!    routes are improved by `datamule_aco_cluster::improve_routes` (2-opt, or-opt, relocate,
//!    swap, cross-exchange, 2-opt*) for the min-max of `t_full + D/v`, the paper's priority
//!    term `D = Σ t_i P^F_i / t_full` kept, then iterated (perturb, search again:
//!    [`datamule_aco_cluster::iterated`]); every end
//!    node is tried per route.
//!
//! The local search starts from three clusterings and keeps the best: Algorithm 2 on
//! [`cost_matrix`], Algorithm 2 on the paper's Euclidean matrix, and the [`Reference`] (the
//! paper preset's own sequences for the same seed, which the pipeline computes first); the
//! reference's top-priority time caps the search's ([`datamule_aco_dynamic::PRIORITY_CAP_PENALTY`]).
//!
//! [`plan_route`] then plans each sequence with Algorithms 3-5 and keeps the better of the
//! colony's choice and the timer's choice, so the planned time never exceeds the estimate. The
//! pipeline returns the paper preset's plan instead if the improved plan is not at least as
//! good in both full time and top-priority time, so the preset never loses to the paper's.
//! This module only wires those pieces together. Everything is deterministic: seeded colonies, ordered maps, budgets counted in computed
//! stays, never in seconds.

use datamule_aco_cluster::iterated::{lexicographic_less, matrix_descent, perturb, sorted_costs};
use datamule_aco_cluster::{
    Clustering, DistanceMatrix, LocalSearchMode, Route, cluster_nodes, improve_routes,
    neighbour_lists,
};
use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, DynamicError, DynamicParams, RouteTimer, SubPath,
    TeamProblem, leg_cost_matrix, plan_sub_path, time_sub_path,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use crate::error::PlanError;
use crate::params::{cluster_params, dynamic_params};
use crate::problem::{
    check_counts, cluster_problem, cluster_problem_on, team_problem, top_priority_completion,
};
use crate::scenario::Scenario;
use datamule_format::Preset;

/// What the improved preset must not be worse than: the paper preset's plan for the same
/// scenario, `k` and seed (the pipeline computes it).
///
/// Its routes are one more start of the local search, and its top-priority time caps the
/// search's: a route whose last top-priority node is read after `priority_time` pays
/// [`datamule_aco_dynamic::PRIORITY_CAP_PENALTY`] per second late.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The reference's routes in the clustering's node indexing.
    pub routes: Vec<Vec<usize>>,
    /// When the reference has read every top-priority node, seconds.
    pub priority_time: f64,
}

/// Mixed into the seed of the perturbations so they do not replay the colony's draws.
const PERTURBATION_SEED: u64 = 0x1e50_a7c0_ffee_d00d;

/// Parameters of the improvement.
///
/// # Examples
/// ```
/// use datamule::improve::ImproveParams;
/// let params = ImproveParams::new().neighbours(8).max_stays(1_000_000);
/// assert_eq!((params.neighbours, params.max_stays), (8, 1_000_000));
/// assert_eq!(ImproveParams::new().timer_alternatives, 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImproveParams {
    /// Neighbour list length of the local search (default 12).
    pub neighbours: usize,
    /// How many of each leg's shortest alternatives the timer considers (default 2).
    pub timer_alternatives: usize,
    /// Obstacle-aware matrix entries per node: the `matrix_neighbours` nearest nodes by centre
    /// distance get the real leg length, the rest a centre distance scaled by the mean ratio
    /// (default 30; `usize::MAX` for every pair).
    pub matrix_neighbours: usize,
    /// Circle stays the timer may compute during the local search (default 40 million, about
    /// 5 s on one core on the paper field); afterwards every new candidate is rejected, so the
    /// search stops deterministically whatever the machine. A route evaluation recomputes only
    /// the legs after the prefix it shares with the start's previous route.
    pub max_stays: u64,
    /// The budget grows to `stays_per_node · n` stays on large fields (default 60 000: 60
    /// million on 1000 nodes, where one route evaluation covers a hundred circles).
    pub stays_per_node: u64,
    /// Above this many sensor nodes Algorithm 2 runs without its own local search (default
    /// 250): beyond, it grows too fast with `n` (on 200 nodes with k = 2 it already takes a
    /// minute, but it is what makes the plans good there: 1741 s instead of 2087 s).
    pub colony_search_limit: usize,
    /// The visibility graph's alternatives are used only while `n · h²` (sensor nodes times
    /// the square of the number of safety hulls) is at most this (default 20 000, the paper's
    /// field is 40 · 15² = 9 000): the graph costs `O(h²)` hull tangents per leg, so larger
    /// fields enumerate legs with the paper's tree of blocking obstacles only.
    pub visibility_budget: usize,
    /// Weight `w` of the route's top-priority completion time in the local search's route cost
    /// `t_full + D/v + w · t_top` (default 0: the [`Reference`]'s cap on `t_top` guards the
    /// top-priority time; 0.05 without it moved the full-time gain from 15.1 % to 14.5 % on the
    /// benchmark runs).
    pub priority_weight: f64,
    /// Also start the local search from Algorithm 2 (improved colony) on the Euclidean matrix
    /// and keep the better start (default `true`; only up to
    /// [`ImproveParams::colony_search_limit`] nodes).
    pub euclidean_start: bool,
    /// Rounds of the iterated local search: perturb the best routes, search again, keep the
    /// better (default 60; the stay budget usually ends the search first).
    pub perturbations: usize,
    /// The paper preset's plan is computed as the [`Reference`] only while its Algorithm 2
    /// work (cycles × teams × sensor nodes × candidates) is at most this (default 2·10^9,
    /// about 10 s: up to about 200 sensor nodes with the paper's parameters); beyond, the
    /// improved preset runs without the never-worse guarantee.
    pub reference_work_limit: f64,
}

impl ImproveParams {
    /// The defaults.
    pub fn new() -> Self {
        ImproveParams {
            neighbours: 12,
            timer_alternatives: 2,
            matrix_neighbours: 30,
            max_stays: 40_000_000,
            stays_per_node: 60_000,
            colony_search_limit: 250,
            visibility_budget: 20_000,
            priority_weight: 0.0,
            euclidean_start: true,
            perturbations: 60,
            reference_work_limit: 2e9,
        }
    }

    /// Sets the neighbour list length (at least 1).
    pub fn neighbours(mut self, neighbours: usize) -> Self {
        self.neighbours = neighbours.max(1);
        self
    }

    /// Sets how many alternatives per leg the timer considers (at least 1).
    pub fn timer_alternatives(mut self, count: usize) -> Self {
        self.timer_alternatives = count.max(1);
        self
    }

    /// Sets how many nearest nodes get obstacle-aware matrix entries (at least 1).
    pub fn matrix_neighbours(mut self, count: usize) -> Self {
        self.matrix_neighbours = count.max(1);
        self
    }

    /// Sets the rounds of the iterated local search.
    pub fn perturbations(mut self, rounds: usize) -> Self {
        self.perturbations = rounds;
        self
    }

    /// Sets the weight of the top-priority completion in the route cost (non-negative).
    pub fn priority_weight(mut self, weight: f64) -> Self {
        self.priority_weight = if weight.is_finite() {
            weight.max(0.0)
        } else {
            0.0
        };
        self
    }

    /// Sets the stay budget of the local search.
    pub fn max_stays(mut self, stays: u64) -> Self {
        self.max_stays = stays;
        self
    }
}

impl Default for ImproveParams {
    fn default() -> Self {
        Self::new()
    }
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
    improved_clustering_with_progress(scenario, k, seed, params, reference, &|_| {})
}

/// [`improved_clustering`], telling `progress` the share of the stay budget spent, in permille
/// (0 to 1000, rising; called at most once per permille, from the searching threads).
///
/// # Errors
/// As [`improved_clustering`].
pub fn improved_clustering_with_progress(
    scenario: &Scenario,
    k: usize,
    seed: u64,
    params: &ImproveParams,
    reference: Option<&Reference>,
    progress: &(dyn Fn(u32) + Sync),
) -> Result<ImprovedClustering, PlanError> {
    check_counts(scenario, k)?;
    let team = team_problem(scenario, k);
    let mut alternatives = improved_alternatives(scenario, seed, k);
    if !uses_visibility(scenario, params) {
        alternatives = alternatives.source(AlternativeSource::Tree);
    }
    let mut timer = RouteTimer::new(&team, alternatives, params.timer_alternatives)
        .with_priority_weight(params.priority_weight)
        .with_priority_cap(reference.map(|r| r.priority_time));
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
    let reporter = Reporter::new(budget, timer.stays(), progress);
    // The starts, searched in parallel, each by its own fork of the timer: Algorithm 2 on the
    // obstacle-aware matrix, on the paper's Euclidean matrix, and the reference's sequences.
    let euclidean =
        params.euclidean_start && scenario.sensors().len() <= params.colony_search_limit;
    let reference = reference.filter(|r| r.routes.len() == routes.len());
    let mut starts = vec![Start::Routes(routes)];
    if euclidean {
        starts.push(Start::Euclidean);
    }
    if let Some(reference) = reference {
        starts.push(Start::Routes(reference.routes.clone()));
    }
    let mut known = KnownCosts::default();
    let searched: Vec<Result<Searched<'_>, PlanError>> = starts
        .into_par_iter()
        .map(|start| {
            let routes = match start {
                Start::Routes(routes) => routes,
                Start::Euclidean => {
                    let euclidean = cluster_problem(scenario, k)?;
                    let other = cluster_nodes(&euclidean, &colony).map_err(PlanError::Cluster)?;
                    other.routes.into_iter().map(|r| r.nodes).collect()
                }
            };
            Ok(search_from(
                &timer,
                &known,
                routes,
                &neighbours,
                budget,
                &reporter,
            ))
        })
        .collect();
    let searched = searched.into_iter().collect::<Result<Vec<_>, _>>()?;
    let mut best: Option<(Vec<Vec<usize>>, CostKey)> = None;
    for candidate in &searched {
        keep_better(&mut best, &candidate.routes, &candidate.key);
    }
    let (mut routes, mut best_key) = best.expect("the first start is always searched");
    absorb_all(&mut timer, &mut known, searched);
    // Iterated local search: perturb the best routes, search again, keep the better;
    // `ROUND_BATCH` rounds at a time in parallel, each from the same best routes with its own
    // random stream, compared in round order.
    let mut round = 0;
    while round < params.perturbations && timer.stays() < budget {
        let batch = ROUND_BATCH.min(params.perturbations - round);
        let limit = (budget - timer.stays()) / batch as u64;
        let searched: Vec<Searched<'_>> = (round..round + batch)
            .into_par_iter()
            .map(|round| {
                let mut candidate = routes.clone();
                let mut rng = ChaCha8Rng::seed_from_u64(seed ^ PERTURBATION_SEED);
                rng.set_stream(round as u64);
                perturb(&mut candidate, &best_key.1, &neighbours, &mut rng);
                search_from(&timer, &known, candidate, &neighbours, limit, &reporter)
            })
            .collect();
        let mut best = Some((routes, best_key));
        for candidate in &searched {
            keep_better(&mut best, &candidate.routes, &candidate.key);
        }
        (routes, best_key) = best.expect("just set");
        absorb_all(&mut timer, &mut known, searched);
        round += batch;
    }
    // Try every end node for each route.
    let ends = team.ends();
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
    let speed = scenario.robot().speed;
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
    Ok(ImprovedClustering {
        clustering: Clustering { routes, cost },
        choices,
        alternatives: timer.alternatives(),
    })
}

/// Perturbation rounds searched in parallel at a time (fixed, whatever the thread count, so
/// the plan does not depend on it).
pub const ROUND_BATCH: usize = 2;

/// Where one local search of [`improved_clustering`] starts.
enum Start {
    /// From these routes.
    Routes(Vec<Vec<usize>>),
    /// From Algorithm 2 (improved colony) on the paper's Euclidean matrix.
    Euclidean,
}

/// [`sorted_costs`]' key: the route costs sorted from the largest, and per route its cost.
type CostKey = (Vec<f64>, Vec<f64>);

/// One searched candidate, the fork of the timer that searched it (its stays and legs) and
/// the route costs it computed.
struct Searched<'a> {
    routes: Vec<Vec<usize>>,
    key: CostKey,
    timer: RouteTimer<'a>,
    costs: RouteCosts,
}

/// The route costs computed so far, by [`route_key`]: a route's cost is a function of the
/// route alone, so a search asks the timer only for routes no earlier search has timed (a
/// perturbation round re-checks mostly unchanged routes). A search reads the costs known when
/// it started and its own, never a parallel search's, so its work stays deterministic.
type KnownCosts = Arc<RouteCosts>;

/// Route costs by [`route_key`].
type RouteCosts = HashMap<u128, f64, BuildHasherDefault<KeyHasher>>;

/// The hasher of [`RouteCosts`]: a [`route_key`] is already a hash, so it folds the key's
/// halves instead of hashing them again.
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &byte in bytes {
            self.0 = self.0.rotate_left(8) ^ u64::from(byte);
        }
    }

    fn write_u128(&mut self, key: u128) {
        self.0 = (key as u64) ^ ((key >> 64) as u64);
    }
}

/// A 128-bit fingerprint of a route (two multiplicative hashes), the key of [`KnownCosts`].
fn route_key(route: &[usize]) -> u128 {
    let (mut a, mut b) = (0x243f_6a88_85a3_08d3_u64, 0x1319_8a2e_0370_7344_u64);
    for &node in route {
        let node = node as u64;
        a = (a.rotate_left(5) ^ node).wrapping_mul(0x517c_c1b7_2722_0a95);
        b = (b.rotate_left(7) ^ node).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
    (u128::from(a) << 64) | u128::from(b ^ route.len() as u64)
}

/// Local search from `routes` under a fork of `timer` that may compute `limit` stays (after
/// which every new candidate is rejected), reading `known` costs first.
fn search_from<'a>(
    timer: &RouteTimer<'a>,
    known: &KnownCosts,
    mut routes: Vec<Vec<usize>>,
    neighbours: &[Vec<usize>],
    limit: u64,
    reporter: &Reporter<'_>,
) -> Searched<'a> {
    let mut fork = timer.fork();
    let mut costs = RouteCosts::default();
    let mut cost = |route: &[usize], fork: &mut RouteTimer<'a>, limited: bool| {
        let key = route_key(route);
        if let Some(&cost) = known.get(&key).or_else(|| costs.get(&key)) {
            return cost;
        }
        if limited && fork.stays() >= limit {
            return f64::INFINITY;
        }
        let before = fork.stays();
        let cost = fork.cost(route);
        reporter.spent(fork.stays() - before);
        costs.insert(key, cost);
        cost
    };
    improve_routes(&mut routes, neighbours, |route| {
        cost(route, &mut fork, true)
    });
    let key = sorted_costs(&routes, |route| cost(route, &mut fork, false));
    Searched {
        routes,
        key,
        timer: fork,
        costs,
    }
}

/// Tells a progress callback the share of the stay budget spent by every search together, in
/// permille, rising (the searches run in parallel, so the lock keeps the calls in order).
struct Reporter<'p> {
    budget: u64,
    spent: AtomicU64,
    reported: Mutex<u32>,
    last: AtomicU32,
    progress: &'p (dyn Fn(u32) + Sync),
}

impl<'p> Reporter<'p> {
    fn new(budget: u64, spent: u64, progress: &'p (dyn Fn(u32) + Sync)) -> Self {
        Reporter {
            budget: budget.max(1),
            spent: AtomicU64::new(spent),
            reported: Mutex::new(0),
            last: AtomicU32::new(0),
            progress,
        }
    }

    /// Counts `stays` more and reports a new permille.
    fn spent(&self, stays: u64) {
        let spent = self.spent.fetch_add(stays, Ordering::Relaxed) + stays;
        let permille = (spent.min(self.budget) * 1000 / self.budget) as u32;
        if permille <= self.last.load(Ordering::Relaxed) {
            return;
        }
        let mut reported = self.reported.lock().unwrap_or_else(PoisonError::into_inner);
        if permille > *reported {
            *reported = permille;
            self.last.store(permille, Ordering::Relaxed);
            (self.progress)(permille);
        }
    }
}

/// Takes the searches' timers and costs back into `timer` and `known`, in order.
fn absorb_all<'a>(timer: &mut RouteTimer<'a>, known: &mut KnownCosts, searched: Vec<Searched<'a>>) {
    let mut costs = Vec::with_capacity(searched.len());
    for candidate in searched {
        timer.absorb(candidate.timer);
        costs.push(candidate.costs);
    }
    // Every search's handle on `known` is gone: this does not copy the map.
    let known = Arc::make_mut(known);
    for costs in costs {
        known.extend(costs);
    }
}

/// Keeps the candidate if there is no best yet or its key is lexicographically smaller (the
/// earlier one on ties).
fn keep_better(
    best: &mut Option<(Vec<Vec<usize>>, CostKey)>,
    routes: &[Vec<usize>],
    key: &CostKey,
) {
    if best
        .as_ref()
        .is_none_or(|(_, best_key)| lexicographic_less(&key.0, &best_key.0))
    {
        *best = Some((routes.to_vec(), key.clone()));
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

/// Plans one route (`[start, sensors..., end]` in the node indexing of `team`, which
/// [`team_problem`] builds from `scenario`) with
/// Algorithms 3-5 under `params` and, if `timed` gives the timer's alternative parameters and
/// choice for it, also walks that choice; returns the sub-path with the smaller `t_full` (the
/// colony's on ties), but one that reads the route's top-priority nodes by `priority_cap`
/// first if only one of them does. The colony enumerates legs with the tree of blocking
/// obstacles only unless `use_visibility` (see [`uses_visibility`]).
///
/// # Errors
/// As [`datamule_aco_dynamic::plan_sub_path`], when the colony fails and there is no timed
/// choice to fall back on.
pub fn plan_route(
    scenario: &Scenario,
    team: &TeamProblem<'_>,
    route: &[usize],
    params: &DynamicParams,
    timed: Option<(&AlternativeParams, &[usize])>,
    use_visibility: bool,
    priority_cap: Option<f64>,
) -> Result<SubPath, DynamicError> {
    let problem = team.sub_path(route);
    let mut params = *params;
    if !use_visibility {
        params = params.alternatives(params.alternatives.source(AlternativeSource::Tree));
    }
    let planned = plan_sub_path(&problem, team.hulls, &params);
    let timed = timed.and_then(|(alternatives, choice)| {
        time_sub_path(&problem, team.hulls, alternatives, choice).ok()
    });
    let on_time = |sub_path: &SubPath| {
        let top = top_priority_completion(
            scenario,
            sub_path
                .visits
                .iter()
                .map(|visit| (visit.id.as_str(), visit.arrival_time + visit.download_time)),
        );
        priority_cap.is_none_or(|cap| top <= cap * (1.0 + 1e-9))
    };
    match (planned, timed) {
        (Ok(planned), Some(timed))
            if (on_time(&timed), -timed.t_full) > (on_time(&planned), -planned.t_full) =>
        {
            Ok(timed)
        }
        (Ok(planned), _) => Ok(planned),
        (Err(_), Some(timed)) => Ok(timed),
        (Err(error), None) => Err(error),
    }
}

/// Whether the improved preset enumerates legs with the visibility graph on `scenario`: while
/// `n · h²` is at most [`ImproveParams::visibility_budget`].
pub fn uses_visibility(scenario: &Scenario, params: &ImproveParams) -> bool {
    let hulls = scenario.hulls().len();
    scenario
        .sensors()
        .len()
        .saturating_mul(hulls.saturating_mul(hulls))
        <= params.visibility_budget
}

/// The improved preset's alternatives for Algorithms 3-5 (the same parameters
/// [`crate::params::dynamic_params`] gives the pipeline, so the timer's choice indexes the
/// same alternatives).
pub fn improved_alternatives(scenario: &Scenario, seed: u64, k: usize) -> AlternativeParams {
    let n_prime = k + scenario.sensors().len() + scenario.end_nodes().len();
    dynamic_params(scenario, Preset::Improved, seed, n_prime).alternatives
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{GenerateParams, generate};

    fn scenario(nodes: usize, obstacles: usize, agents: usize, seed: u64) -> Scenario {
        let mut model = generate(
            &GenerateParams::new(nodes, obstacles, agents)
                .seed(seed)
                .field_size(150.0),
        )
        .expect("generated");
        model.solver.cluster.cycles = Some(30);
        model.solver.dynamic.cycles = Some(5);
        Scenario::from_file_model(model).expect("valid")
    }

    #[test]
    fn improved_clustering_covers_every_sensor_once() {
        for seed in 0..4 {
            let scenario = scenario(9, 2, 3, seed);
            let improved = improved_clustering(&scenario, 3, seed, &ImproveParams::new(), None)
                .expect("plans");
            let clustering = &improved.clustering;
            let mut seen: Vec<usize> = clustering
                .routes
                .iter()
                .flat_map(|r| r.nodes[1..r.nodes.len() - 1].iter().copied())
                .collect();
            seen.sort_unstable();
            assert_eq!(seen, (3..12).collect::<Vec<_>>());
            for (agent, route) in clustering.routes.iter().enumerate() {
                assert_eq!(route.nodes[0], agent);
                assert_eq!(*route.nodes.last().expect("non-empty"), 12);
                // The estimate is the timer's time of the route: the planned route is no slower.
                let params = dynamic_params(&scenario, Preset::Improved, seed, 13);
                let choice = improved.choices[agent].as_deref().expect("timed");
                let timed = Some((&improved.alternatives, choice));
                let team = team_problem(&scenario, 3);
                let planned =
                    plan_route(&scenario, &team, &route.nodes, &params, timed, true, None)
                        .expect("plans");
                let estimate = route.length / scenario.robot().speed;
                assert!(
                    planned.t_full <= estimate + 1e-6,
                    "{} > {estimate}",
                    planned.t_full
                );
            }
        }
    }

    #[test]
    fn one_and_two_threads_give_identical_plans() {
        use crate::{PlanOptions, plan};
        for seed in [3, 11] {
            let scenario = scenario(12, 3, 3, seed);
            let options = PlanOptions::new(3).seed(seed).preset(Preset::Improved);
            let in_pool = |threads: usize| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .expect("a thread pool")
                    .install(|| plan(&scenario, &options).expect("plans"))
                    .to_json_string()
            };
            assert_eq!(in_pool(1), in_pool(2), "seed {seed}");
        }
    }

    #[test]
    fn parallel_searches_give_the_same_clustering_as_one_thread() {
        let scenario = scenario(12, 3, 3, 5);
        let params = ImproveParams::new().max_stays(200_000);
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool")
                .install(|| improved_clustering(&scenario, 3, 5, &params, None).expect("plans"))
        };
        assert_eq!(run(1), run(2));
    }

    #[test]
    fn route_keys_tell_orders_and_lengths_apart() {
        assert_ne!(route_key(&[0, 1, 2, 9]), route_key(&[0, 2, 1, 9]));
        assert_ne!(route_key(&[0, 1, 9]), route_key(&[0, 1, 9, 9]));
        assert_eq!(route_key(&[0, 1, 9]), route_key(&[0, 1, 9]));
    }

    #[test]
    fn bad_agent_counts_are_errors() {
        let scenario = scenario(3, 0, 2, 1);
        let params = ImproveParams::new();
        assert!(matches!(
            improved_clustering(&scenario, 0, 0, &params, None),
            Err(PlanError::NoAgents)
        ));
        assert!(matches!(
            improved_clustering(&scenario, 3, 0, &params, None),
            Err(PlanError::NotEnoughStarts { .. })
        ));
    }
}
