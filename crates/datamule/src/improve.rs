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
//!    its circle (the download at the rate of a uniformly random phase, [`expected_download`],
//!    plus half a loop to reach the departure tangent) and its share of the expected upload.
//! 2. Algorithm 2 (the improved colony, [`crate::pipeline::cluster_params`]) on that matrix;
//!    above [`ImproveParams::colony_search_limit`] nodes, where the colony runs without its own
//!    local search, one descent of its routes on the matrix instead.
//! 3. [`RouteTimer`]: every candidate sequence timed as Algorithms 3-5 time it (start pose, leg
//!    alternatives, the phase at each arrival, the zone's rate, loops, the upload), choosing one
//!    alternative per leg by a Viterbi pass over the earliest arrival per alternative; the
//!    routes are improved by `datamule_aco_cluster::improve_routes` (2-opt, or-opt, relocate,
//!    swap, cross-exchange, 2-opt*) for the min-max of `t_full + D/v`, the paper's priority
//!    term `D = Σ t_i P^F_i / t_full` kept, then iterated (perturb, search again); every end
//!    node is tried per route.
//!
//! The local search starts from three clusterings and keeps the best: Algorithm 2 on
//! [`cost_matrix`], Algorithm 2 on the paper's Euclidean matrix, and the [`Reference`] (the
//! paper preset's own sequences for the same seed, which the pipeline computes first); the
//! reference's top-priority time caps the search's ([`PRIORITY_CAP_PENALTY`]).
//!
//! [`plan_route`] then plans each sequence with Algorithms 3-5 and keeps the better of the
//! colony's choice and the timer's choice, so the planned time never exceeds the estimate. The
//! pipeline returns the paper preset's plan instead if the improved plan is not at least as
//! good in both full time and top-priority time, so the preset never loses to the paper's.
//! Everything is deterministic: seeded colonies, ordered maps, budgets counted in computed
//! stays, never in seconds.

use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

use datamule_aco_cluster::{
    Clustering, DistanceMatrix, LocalSearchMode, Route, cluster_nodes, improve_routes,
    neighbour_lists, priority_filter,
};
use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, DynamicError, DynamicParams, EndStop, SensorStop,
    StartStop, SubPath, SubPathProblem, leg_alternatives, plan_sub_path, time_sub_path,
};
use datamule_geometry::DirectedCircle;
use datamule_timing::NodeMotion;
use datamule_transmission::RateModel;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::pipeline::{PlanError, cluster_params, dynamic_params};
use crate::scenario::Scenario;
use datamule_format::Preset;

/// Samples of the phase used by [`expected_download`].
pub const PHASE_SAMPLES: usize = 720;

/// Seconds of route cost per second a route's top-priority completion exceeds the cap of a
/// [`Reference`]: large enough that the local search trades almost any full time for it.
pub const PRIORITY_CAP_PENALTY: f64 = 10.0;

/// What the improved preset must not be worse than: the paper preset's plan for the same
/// scenario, `k` and seed (the pipeline computes it).
///
/// Its routes are one more start of the local search, and its top-priority time caps the
/// search's: a route whose last top-priority node is read after `priority_time` pays
/// [`PRIORITY_CAP_PENALTY`] per second late.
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

/// The expected time to transfer `bytes` on a circle of `radius` when the robot joins at a
/// uniformly random phase: the mean over [`PHASE_SAMPLES`] phases of `bytes / r(chord)`;
/// phases out of radio range count at the slowest zone's rate.
///
/// # Examples
/// ```
/// use datamule::improve::expected_download;
/// use datamule_transmission::RateModel;
/// let rates = RateModel::paper(4.0)?;
/// let best = 500_000.0 / rates.base_rate();
/// let expected = expected_download(&rates, 6.0, 500_000.0);
/// assert!(expected > best && expected < 4.0 * best);
/// # Ok::<(), datamule_transmission::TransmissionError>(())
/// ```
pub fn expected_download(rates: &RateModel, radius: f64, bytes: f64) -> f64 {
    if !(bytes.is_finite() && bytes > 0.0) {
        return 0.0;
    }
    let slowest = rates
        .table()
        .last()
        .map_or(rates.base_rate(), |zone| zone.rate);
    let mut total = 0.0;
    for sample in 0..PHASE_SAMPLES {
        let phase = (sample as f64 + 0.5) / PHASE_SAMPLES as f64 * TAU;
        let chord = 2.0 * radius * (phase / 2.0).sin().abs();
        let rate = match rates.rate(chord) {
            Ok(rate) if rate > 0.0 => rate,
            _ => slowest,
        };
        total += bytes / rate;
    }
    total / PHASE_SAMPLES as f64
}

/// The obstacle-aware matrix of Algorithm 2 for the first `k` start nodes (node indexing as
/// [`crate::pipeline::cluster_problem`]: starts `0..k`, sensors `k..k+n`, ends after), in
/// metres (time × `v`).
///
/// Entry `(i, j)`: the shortest alternative from circle `i` to circle `j` (start circles leave
/// from their start pose's circle), or the centre distance scaled by the mean leg/centre ratio
/// for pairs beyond `params.matrix_neighbours`; for a sensor `j`, plus
/// `v (E[δ_j] + P_j / 2 − g_j / r1) + v g_j E_end[1/r]`: the expected stay beyond what
/// Algorithm 2 already counts (`v g_j / r1`), half a loop of period `P_j` to reach the
/// departure tangent, and the expected upload of `g_j` at the best end node's circle. Pairs with
/// no alternative (a leg that cannot be driven) get a large finite penalty.
///
/// # Errors
/// [`PlanError::NoAgents`], [`PlanError::NotEnoughStarts`], [`PlanError::TooManyAgents`].
pub fn cost_matrix(
    scenario: &Scenario,
    k: usize,
    timer: &mut RouteTimer<'_>,
    params: &ImproveParams,
) -> Result<DistanceMatrix, PlanError> {
    crate::pipeline::check_counts(scenario, k)?;
    let nodes = Nodes::new(scenario, k);
    let size = nodes.len();
    let speed = scenario.robot().speed;
    let rates = scenario.rate();
    let best = rates.base_rate();
    let upload_factor = scenario
        .end_nodes()
        .iter()
        .map(|end| expected_download(rates, end.motion.circle().radius, 1.0))
        .fold(f64::INFINITY, f64::min);
    let upload_factor = if upload_factor.is_finite() {
        upload_factor
    } else {
        1.0 / best
    };
    let stay_extra: Vec<f64> = (0..size)
        .map(|node| match nodes.sensor(node) {
            Some(index) => {
                let sensor = &scenario.sensors()[index];
                let radius = sensor.motion.circle().radius;
                let expected = expected_download(rates, radius, sensor.data);
                speed * (expected - sensor.data / best).max(0.0)
                    + PI * radius
                    + speed * sensor.data * upload_factor
            }
            None => 0.0,
        })
        .collect();
    // Leg lengths for the nearest pairs, the ratio for the rest.
    let centre = |i: usize, j: usize| (nodes.circle(i).center - nodes.circle(j).center).length();
    let mut legs: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let penalty = 10.0 * (scenario.field().width + scenario.field().height);
    for i in 0..size {
        if nodes.is_end(i) {
            continue;
        }
        let mut targets: Vec<usize> = (0..size)
            .filter(|&j| j != i && !nodes.is_start(j))
            .collect();
        targets.sort_by(|&a, &b| centre(i, a).total_cmp(&centre(i, b)).then(a.cmp(&b)));
        if params.matrix_neighbours < targets.len() {
            // Keep the nearest, but every end node too (every route ends at one).
            let (near, far) = targets.split_at(params.matrix_neighbours);
            let mut kept = near.to_vec();
            kept.extend(far.iter().copied().filter(|&j| nodes.is_end(j)));
            targets = kept;
        }
        for j in targets {
            let length = timer.leg_length(i, j).unwrap_or(penalty);
            legs.insert((i, j), length);
        }
    }
    let (mut sum_leg, mut sum_centre) = (0.0, 0.0);
    for (&(i, j), &length) in &legs {
        if length < penalty {
            sum_leg += length;
            sum_centre += centre(i, j);
        }
    }
    let ratio = if sum_centre > 0.0 {
        (sum_leg / sum_centre).max(1.0)
    } else {
        1.0
    };
    let mut data = Vec::with_capacity(size * size);
    for i in 0..size {
        for (j, extra) in stay_extra.iter().enumerate() {
            let entry = if i == j {
                0.0
            } else {
                legs.get(&(i, j)).copied().unwrap_or(ratio * centre(i, j)) + extra
            };
            data.push(entry);
        }
    }
    DistanceMatrix::new(size, data).map_err(PlanError::Cluster)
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
    crate::pipeline::check_counts(scenario, k)?;
    let mut alternatives = improved_alternatives(scenario, seed, k);
    if !uses_visibility(scenario, params) {
        alternatives = alternatives.source(AlternativeSource::Tree);
    }
    let mut timer = RouteTimer::new(scenario, k, alternatives, params.timer_alternatives)
        .with_priority_weight(params.priority_weight)
        .with_priority_cap(reference.map(|r| r.priority_time));
    let matrix = cost_matrix(scenario, k, &mut timer, params)?;
    let problem = crate::pipeline::cluster_problem_on(scenario, k, matrix)?;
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
    let search = |routes: &mut Vec<Vec<usize>>, timer: &mut RouteTimer<'_>| {
        improve_routes(routes, &neighbours, |route| {
            if timer.stays() >= budget {
                return f64::INFINITY;
            }
            timer.cost(route)
        });
    };
    search(&mut routes, &mut timer);
    let mut best_key = sorted_costs(&mut timer, &routes);
    if params.euclidean_start && scenario.sensors().len() <= params.colony_search_limit {
        // A second start: the paper's Euclidean clustering with the improved colony.
        let euclidean = crate::pipeline::cluster_problem(scenario, k)?;
        let other = cluster_nodes(&euclidean, &colony).map_err(PlanError::Cluster)?;
        let mut candidate: Vec<Vec<usize>> = other.routes.into_iter().map(|r| r.nodes).collect();
        search(&mut candidate, &mut timer);
        let key = sorted_costs(&mut timer, &candidate);
        if lexicographic_less(&key.0, &best_key.0) {
            routes = candidate;
            best_key = key;
        }
    }
    if let Some(reference) = reference.filter(|r| r.routes.len() == routes.len()) {
        // Another start: the reference's own sequences.
        let mut candidate = reference.routes.clone();
        search(&mut candidate, &mut timer);
        let key = sorted_costs(&mut timer, &candidate);
        if lexicographic_less(&key.0, &best_key.0) {
            routes = candidate;
            best_key = key;
        }
    }
    // Iterated local search: perturb the best routes, search again, keep the better.
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ PERTURBATION_SEED);
    for _ in 0..params.perturbations {
        if timer.stays() >= budget {
            break;
        }
        let mut candidate = routes.clone();
        perturb(&mut candidate, &best_key.1, &neighbours, &mut rng);
        search(&mut candidate, &mut timer);
        let key = sorted_costs(&mut timer, &candidate);
        if lexicographic_less(&key.0, &best_key.0) {
            routes = candidate;
            best_key = key;
        }
    }
    // Try every end node for each route.
    let ends = Nodes::new(scenario, k).ends();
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

/// Improves `routes` by aco-cluster's local search for the min-max of the routes' matrix costs
/// (sums of the entries along each route: legs plus expected stays).
fn matrix_descent(routes: &mut [Vec<usize>], neighbours: &[Vec<usize>], matrix: &DistanceMatrix) {
    improve_routes(routes, neighbours, |route| matrix_cost(matrix, route));
}

/// The sum of `matrix`'s entries along `route`.
fn matrix_cost(matrix: &DistanceMatrix, route: &[usize]) -> f64 {
    route
        .windows(2)
        .map(|pair| matrix.get(pair[0], pair[1]))
        .sum()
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

/// Plans one route (`[start, sensors..., end]` in the clustering's node indexing) with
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
    k: usize,
    route: &[usize],
    params: &DynamicParams,
    timed: Option<(&AlternativeParams, &[usize])>,
    use_visibility: bool,
    priority_cap: Option<f64>,
) -> Result<SubPath, DynamicError> {
    let problem = route_problem(scenario, k, route);
    let mut params = *params;
    if !use_visibility {
        params = params.alternatives(params.alternatives.source(AlternativeSource::Tree));
    }
    let planned = plan_sub_path(&problem, scenario.hulls(), &params);
    let timed = timed.and_then(|(alternatives, choice)| {
        time_sub_path(&problem, scenario.hulls(), alternatives, choice).ok()
    });
    let on_time = |sub_path: &SubPath| {
        let top = crate::pipeline::top_priority_completion(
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

/// The sub-path problem of a route in the clustering's node indexing (the pipeline plans every
/// route through it): the start node's circle and pose, the sensors with their motion and data, the end node.
pub fn route_problem(scenario: &Scenario, k: usize, route: &[usize]) -> SubPathProblem {
    let nodes = Nodes::new(scenario, k);
    let start = &scenario.starts()[route[0].min(k - 1)];
    let stops = route[1..route.len() - 1]
        .iter()
        .filter_map(|&node| nodes.sensor(node))
        .map(|index| {
            let sensor = &scenario.sensors()[index];
            SensorStop {
                id: sensor.id.clone(),
                motion: sensor.motion,
                data_bytes: sensor.data,
            }
        })
        .collect();
    let end = &scenario.end_nodes()[nodes.end(route[route.len() - 1]).unwrap_or(0)];
    SubPathProblem::new(
        scenario.robot().speed,
        *scenario.rate(),
        StartStop {
            id: start.id.clone(),
            circle: start.circle,
            start_angle: start.start_angle,
        },
        stops,
        EndStop {
            id: end.id.clone(),
            motion: end.motion,
        },
    )
}

/// The improved preset's alternatives for Algorithms 3-5 (the same parameters
/// [`crate::pipeline::dynamic_params`] gives the pipeline, so the timer's choice indexes the
/// same alternatives).
pub fn improved_alternatives(scenario: &Scenario, seed: u64, k: usize) -> AlternativeParams {
    let n_prime = k + scenario.sensors().len() + scenario.end_nodes().len();
    dynamic_params(scenario.solver(), Preset::Improved, seed, n_prime).alternatives
}

/// The timed cost of one route, as [`RouteTimer::time`] computes it.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteTime {
    /// When the upload completes, seconds.
    pub t_full: f64,
    /// The paper's priority term `D = Σ_i t_i P^F_i / t_full`, `t_i` the arrival at sensor `i`.
    pub priority: f64,
    /// The alternative chosen per leg (index into the leg's alternatives, shortest first).
    pub choice: Vec<usize>,
    /// When each sensor's download completes, in route order, seconds.
    pub completions: Vec<f64>,
    /// When the last top-priority node of the route has been read (0 if it has none), seconds.
    pub top_completion: f64,
}

/// Times visiting sequences the way Algorithms 3-5 do, with a cache of leg alternatives.
///
/// # Algorithm
/// Each leg keeps its `timer_alternatives` shortest alternatives. A Viterbi pass walks the
/// route: for each alternative of the next leg, the earliest departure over the alternatives of
/// the previous leg (the stay on the circle in between depends on the arrival angle and time,
/// which fix the phase, hence the distance, rate, download and loops); the end stay uploads
/// everything at the rate of its arrival phase. The best final state is traced back.
/// Choices that reach a node out of radio range are dropped.
pub struct RouteTimer<'a> {
    scenario: &'a Scenario,
    nodes: Nodes<'a>,
    alternatives: AlternativeParams,
    keep: usize,
    /// Per `from` node, the legs computed so far: `(to, alternatives)` sorted by `to`.
    legs: Vec<Vec<(usize, Vec<LegOption>)>>,
    start_motions: Vec<Option<NodeMotion>>,
    filter: Vec<f64>,
    stays: u64,
    top_priority: Option<u32>,
    priority_weight: f64,
    priority_cap: Option<f64>,
    /// Per start node, the last route timed from it and its Viterbi state.
    prefixes: BTreeMap<usize, Prefix>,
}

/// A timed route's Viterbi state, `keep` entries per leg: `arrival[m * keep + a]`, the arrival
/// at circle `m + 1` through alternative `a` of leg `m`, and `back[m * keep + a]`, the best
/// alternative of leg `m - 1` before it.
#[derive(Debug, Default)]
struct Prefix {
    route: Vec<usize>,
    arrival: Vec<f64>,
    back: Vec<usize>,
}

/// The cached alternatives of the leg `from → to` in a [`RouteTimer`]'s table (empty if not
/// computed or undrivable).
fn leg_options(table: &[Vec<(usize, Vec<LegOption>)>], from: usize, to: usize) -> &[LegOption] {
    let targets = &table[from];
    targets
        .binary_search_by_key(&to, |(target, _)| *target)
        .map_or(&[], |at| targets[at].1.as_slice())
}

/// One alternative of a leg, as the timer needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LegOption {
    length: f64,
    depart_angle: f64,
    arrive_angle: f64,
}

impl<'a> RouteTimer<'a> {
    /// A timer for `scenario` with its first `k` start nodes, enumerating alternatives with
    /// `alternatives` and keeping the `keep` shortest per leg.
    pub fn new(
        scenario: &'a Scenario,
        k: usize,
        alternatives: AlternativeParams,
        keep: usize,
    ) -> Self {
        let speed = scenario.robot().speed;
        let start_motions = scenario.starts()[..k.min(scenario.starts().len())]
            .iter()
            .map(|start| NodeMotion::new(start.circle, 0.0, speed).ok())
            .collect();
        let priorities: Vec<u32> = scenario.sensors().iter().map(|s| s.priority).collect();
        let keep = keep.max(1);
        RouteTimer {
            scenario,
            nodes: Nodes::new(scenario, k),
            // The shortest `keep` of a leg are the same whether the search stops after `keep`
            // or after more, so enumerate only those.
            alternatives: alternatives.max_alternatives(keep.min(alternatives.max_alternatives)),
            keep,
            legs: vec![Vec::new(); Nodes::new(scenario, k).len()],
            start_motions,
            filter: priority_filter(&priorities),
            stays: 0,
            top_priority: scenario.top_priority(),
            priority_weight: 0.0,
            priority_cap: None,
            prefixes: BTreeMap::new(),
        }
    }

    /// The alternative parameters the timer enumerates legs with (its `choice` indexes the
    /// alternatives these give).
    pub fn alternatives(&self) -> AlternativeParams {
        self.alternatives
    }

    /// How many circle stays the timer has computed so far (its work counter).
    pub fn stays(&self) -> u64 {
        self.stays
    }

    /// The length of the shortest alternative from node `from` to node `to` (clustering
    /// indexing), computing and caching the leg; `None` when the leg cannot be driven.
    pub fn leg_length(&mut self, from: usize, to: usize) -> Option<f64> {
        self.ensure_leg(from, to);
        leg_options(&self.legs, from, to)
            .first()
            .map(|option| option.length)
    }

    /// The route's cost `t_full + D / v + w · t_top`, plus [`PRIORITY_CAP_PENALTY`] per
    /// second `t_top` exceeds the cap if one is set, seconds (`f64::INFINITY` if it cannot be
    /// driven).
    pub fn cost(&mut self, route: &[usize]) -> f64 {
        let speed = self.scenario.robot().speed;
        let weight = self.priority_weight;
        let cap = self.priority_cap;
        self.time(route).map_or(f64::INFINITY, |t| {
            let late = cap.map_or(0.0, |cap| (t.top_completion - cap).max(0.0));
            t.t_full + t.priority / speed + weight * t.top_completion + PRIORITY_CAP_PENALTY * late
        })
    }

    /// Sets the cap on the route's top-priority completion in [`RouteTimer::cost`] (default
    /// none).
    pub fn with_priority_cap(mut self, cap: Option<f64>) -> Self {
        self.priority_cap = cap.filter(|cap| cap.is_finite());
        self
    }

    /// Sets the weight `w` of the top-priority completion in [`RouteTimer::cost`] (default 0).
    pub fn with_priority_weight(mut self, weight: f64) -> Self {
        self.priority_weight = if weight.is_finite() {
            weight.max(0.0)
        } else {
            0.0
        };
        self
    }

    /// Times `route` (`[start, sensors..., end]` in the clustering's node indexing); `None`
    /// when a leg cannot be driven or every choice reaches a node out of range.
    pub fn time(&mut self, route: &[usize]) -> Option<RouteTime> {
        if route.len() < 2 {
            return None;
        }
        let speed = self.scenario.robot().speed;
        let legs = route.len() - 1;
        for pair in route.windows(2) {
            self.ensure_leg(pair[0], pair[1]);
        }
        let keep = self.keep;
        let table = &self.legs;
        let leg = |index: usize| leg_options(table, route[index], route[index + 1]);
        let mut stays = 0u64;
        let start = self.start_motions.get(route[0]).copied().flatten()?;
        let start_angle = self.scenario.starts()[route[0]].start_angle;
        // The Viterbi state of leg m depends only on route[..m + 2]: resume after the prefix
        // this start's previous route shares with this one.
        let mut prefix = self.prefixes.remove(&route[0]).unwrap_or_default();
        let common = prefix
            .route
            .iter()
            .zip(route)
            .take_while(|(a, b)| a == b)
            .count();
        let reused = common.saturating_sub(1).min(legs);
        prefix.arrival.truncate(reused * keep);
        prefix.back.truncate(reused * keep);
        prefix.route.clear();
        // arrival[m * keep + a]: arrival time at circle m + 1 through alternative a of leg m
        // (infinite for alternatives the leg lacks); back: the best alternative of leg m - 1.
        let Prefix {
            mut arrival,
            mut back,
            ..
        } = prefix;
        if arrival.is_empty() {
            for a in 0..keep {
                let time = leg(0).get(a).map_or(f64::INFINITY, |option| {
                    start
                        .start(start_angle, option.depart_angle)
                        .map_or(f64::INFINITY, |v| v.departure_time + option.length / speed)
                });
                arrival.push(time);
                back.push(0);
            }
        }
        for m in arrival.len() / keep..legs {
            let sensor = &self.scenario.sensors()[self.nodes.sensor(route[m])?];
            let (previous, current) = (leg(m - 1), leg(m));
            for a in 0..keep {
                let mut best = (f64::INFINITY, 0);
                if let Some(option) = current.get(a) {
                    for (b, incoming) in previous.iter().enumerate() {
                        let time = arrival[(m - 1) * keep + b];
                        if !time.is_finite() {
                            continue;
                        }
                        stays += 1;
                        let Some(download) =
                            self.transfer(&sensor.motion, incoming.arrive_angle, time, sensor.data)
                        else {
                            continue;
                        };
                        let Ok(visit) = sensor.motion.visit(
                            incoming.arrive_angle,
                            time,
                            download,
                            option.depart_angle,
                        ) else {
                            continue;
                        };
                        let next = visit.departure_time + option.length / speed;
                        if next < best.0 {
                            best = (next, b);
                        }
                    }
                }
                arrival.push(best.0);
                back.push(best.1);
            }
        }
        let end = &self.scenario.end_nodes()[self.nodes.end(route[legs])?];
        let total: f64 = route[1..legs]
            .iter()
            .filter_map(|&node| self.nodes.sensor(node))
            .map(|index| self.scenario.sensors()[index].data)
            .sum();
        let mut best = (f64::INFINITY, 0);
        for (a, incoming) in leg(legs - 1).iter().enumerate() {
            let time = arrival[(legs - 1) * keep + a];
            if !time.is_finite() {
                continue;
            }
            let Some(upload) = self.transfer(&end.motion, incoming.arrive_angle, time, total)
            else {
                continue;
            };
            if time + upload < best.0 {
                best = (time + upload, a);
            }
        }
        self.stays += stays + legs as u64;
        if !best.0.is_finite() {
            return None;
        }
        let mut choice = vec![0; legs];
        choice[legs - 1] = best.1;
        for m in (1..legs).rev() {
            choice[m - 1] = back[m * keep + choice[m]];
        }
        // Arrivals and completions along the chosen chain.
        let mut weighted = 0.0;
        let mut top_completion: f64 = 0.0;
        let mut completions = Vec::with_capacity(legs - 1);
        for m in 1..legs {
            let index = self.nodes.sensor(route[m])?;
            let sensor = &self.scenario.sensors()[index];
            let time = arrival[(m - 1) * keep + choice[m - 1]];
            let angle = leg(m - 1)[choice[m - 1]].arrive_angle;
            weighted += time * self.filter[index];
            let completion = time + self.transfer(&sensor.motion, angle, time, sensor.data)?;
            if Some(sensor.priority) == self.top_priority {
                top_completion = top_completion.max(completion);
            }
            completions.push(completion);
        }
        let t_full = best.0;
        let prefix = Prefix {
            route: route.to_vec(),
            arrival,
            back,
        };
        self.prefixes.insert(route[0], prefix);
        Some(RouteTime {
            t_full,
            priority: if t_full > 0.0 { weighted / t_full } else { 0.0 },
            top_completion,
            choice,
            completions,
        })
    }

    /// The transfer time of `bytes` for a robot joining `motion`'s circle at `angle` at `time`;
    /// `None` out of range.
    fn transfer(&self, motion: &NodeMotion, angle: f64, time: f64, bytes: f64) -> Option<f64> {
        if bytes == 0.0 {
            return Some(0.0);
        }
        let distance = motion.phase_distance(angle, time).ok()?;
        self.scenario.rate().contact_time(bytes, distance).ok()
    }

    fn ensure_leg(&mut self, from: usize, to: usize) {
        let Err(at) = self.legs[from].binary_search_by_key(&to, |(target, _)| *target) else {
            return;
        };
        let options = leg_alternatives(
            self.nodes.circle_ref(from),
            self.nodes.circle_ref(to),
            self.scenario.hulls(),
            &self.alternatives,
        )
        .map(|alternatives| {
            // An alternative more than one loop of the target circle longer than the shortest
            // only shifts the phase by more than a period: never worth it.
            let limit = alternatives.first().map_or(0.0, |alt| alt.length)
                + self.nodes.circle_ref(to).circumference();
            alternatives
                .iter()
                .take(self.keep)
                .filter(|alt| alt.length <= limit)
                .map(|alt| LegOption {
                    length: alt.length,
                    depart_angle: alt.depart_angle,
                    arrive_angle: alt.arrive_angle,
                })
                .collect()
        })
        .unwrap_or_default();
        self.legs[from].insert(at, (to, options));
    }
}

// ---------------------------------------------------------------------------------------------

/// The clustering's node indexing over a scenario: starts `0..k`, sensors `k..k+n`, ends after.
#[derive(Clone, Copy)]
struct Nodes<'a> {
    scenario: &'a Scenario,
    k: usize,
}

impl<'a> Nodes<'a> {
    fn new(scenario: &'a Scenario, k: usize) -> Self {
        Nodes { scenario, k }
    }

    fn len(&self) -> usize {
        self.k + self.scenario.sensors().len() + self.scenario.end_nodes().len()
    }

    fn is_start(&self, node: usize) -> bool {
        node < self.k
    }

    fn is_end(&self, node: usize) -> bool {
        node >= self.k + self.scenario.sensors().len()
    }

    fn sensor(&self, node: usize) -> Option<usize> {
        (node >= self.k && node < self.k + self.scenario.sensors().len()).then(|| node - self.k)
    }

    fn end(&self, node: usize) -> Option<usize> {
        let first = self.k + self.scenario.sensors().len();
        (node >= first && node < self.len()).then(|| node - first)
    }

    fn ends(&self) -> std::ops::Range<usize> {
        self.k + self.scenario.sensors().len()..self.len()
    }

    fn circle_ref(&self, node: usize) -> &'a DirectedCircle {
        if node < self.k {
            &self.scenario.starts()[node].circle
        } else if let Some(index) = self.sensor(node) {
            self.scenario.sensors()[index].motion.circle()
        } else {
            self.scenario.end_nodes()[node - self.k - self.scenario.sensors().len()]
                .motion
                .circle()
        }
    }

    fn circle(&self, node: usize) -> DirectedCircle {
        *self.circle_ref(node)
    }
}

/// The route costs sorted from the largest down, and the unsorted costs.
fn sorted_costs(timer: &mut RouteTimer<'_>, routes: &[Vec<usize>]) -> (Vec<f64>, Vec<f64>) {
    let costs: Vec<f64> = routes.iter().map(|route| timer.cost(route)).collect();
    let mut sorted = costs.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    (sorted, costs)
}

/// Whether `a` is lexicographically smaller than `b` by more than a relative `1e-9`.
fn lexicographic_less(a: &[f64], b: &[f64]) -> bool {
    for (x, y) in a.iter().zip(b) {
        if *x < *y * (1.0 - 1e-9) {
            return true;
        }
        if *x > *y * (1.0 + 1e-9) {
            return false;
        }
    }
    false
}

/// A random kick: a segment of one to three nodes leaves the costliest route for the route of
/// one of its first node's neighbours (after that neighbour), and two random nodes of two other
/// routes swap. Every route keeps at least one interior node.
fn perturb(
    routes: &mut [Vec<usize>],
    costs: &[f64],
    neighbours: &[Vec<usize>],
    rng: &mut impl Rng,
) {
    let Some(worst) = (0..routes.len()).max_by(|&a, &b| costs[a].total_cmp(&costs[b])) else {
        return;
    };
    let interior = routes[worst].len() - 2;
    if routes.len() > 1 && interior >= 2 {
        let length = rng.random_range(1..=3usize.min(interior - 1));
        let first = rng.random_range(1..=interior + 1 - length);
        let segment: Vec<usize> = routes[worst].drain(first..first + length).collect();
        let targets: Vec<(usize, usize)> = neighbours[segment[0]]
            .iter()
            .filter_map(|&w| locate(routes, w))
            .filter(|&(route, _)| route != worst)
            .collect();
        let (route, position) = if targets.is_empty() {
            let mut other = rng.random_range(0..routes.len() - 1);
            if other >= worst {
                other += 1;
            }
            let position = rng.random_range(0..routes[other].len() - 2);
            (other, position)
        } else {
            targets[rng.random_range(0..targets.len())]
        };
        let at = position + 1;
        routes[route].splice(at..at, segment);
    }
    if routes.len() > 2 {
        let a = rng.random_range(0..routes.len());
        let mut b = rng.random_range(0..routes.len() - 1);
        if b >= a {
            b += 1;
        }
        let i = rng.random_range(1..routes[a].len() - 1);
        let j = rng.random_range(1..routes[b].len() - 1);
        let (x, y) = (routes[a][i], routes[b][j]);
        routes[a][i] = y;
        routes[b][j] = x;
    }
}

/// The route and position of `node` (a sensor) among the routes' interiors.
fn locate(routes: &[Vec<usize>], node: usize) -> Option<(usize, usize)> {
    routes.iter().enumerate().find_map(|(r, route)| {
        route[1..route.len() - 1]
            .iter()
            .position(|&n| n == node)
            .map(|p| (r, p + 1))
    })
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
    fn expected_download_is_the_best_rate_inside_zone_one() {
        let rates = RateModel::paper(4.0).expect("rates");
        // A circle of radius 2: every chord is at most 4 = Rmin, zone 1.
        let best = 500_000.0 / rates.base_rate();
        assert!((expected_download(&rates, 2.0, 500_000.0) - best).abs() < 1e-9);
        // Radius 8: chords up to 16 m, so slower zones are met on average.
        assert!(expected_download(&rates, 8.0, 500_000.0) > 1.5 * best);
        assert_eq!(expected_download(&rates, 8.0, 0.0), 0.0);
    }

    #[test]
    fn timer_agrees_with_the_algorithm_3_5_walk() {
        // The timer's own time of its choice is the time aco-dynamic's walk gives that choice.
        let mut checked = 0;
        for seed in 0..6 {
            let scenario = scenario(6, 3, 2, seed);
            let k = 2;
            let alternatives = improved_alternatives(&scenario, seed, k);
            let mut timer = RouteTimer::new(&scenario, k, alternatives, 3);
            let n = scenario.sensors().len();
            let route: Vec<usize> = std::iter::once(0)
                .chain(k..k + n)
                .chain(std::iter::once(k + n))
                .collect();
            let Some(timed) = timer.time(&route) else {
                continue;
            };
            let problem = route_problem(&scenario, k, &route);
            let walked = time_sub_path(
                &problem,
                scenario.hulls(),
                &timer.alternatives(),
                &timed.choice,
            )
            .expect("the timer's choice is drivable");
            assert!(
                (walked.t_full - timed.t_full).abs() < 1e-6 * walked.t_full.max(1.0),
                "timer {} vs walk {}",
                timed.t_full,
                walked.t_full
            );
            for (visit, completion) in walked.visits.iter().zip(&timed.completions) {
                assert!((visit.arrival_time + visit.download_time - completion).abs() < 1e-6);
            }
            checked += 1;
        }
        assert!(checked >= 3, "only {checked} routes could be timed");
    }

    #[test]
    fn resuming_a_shared_prefix_gives_the_fresh_timing() {
        // One timer times a chain of routes that share prefixes with their predecessors (as
        // the local search does); each result equals a fresh timer's, which has no prefix.
        let scenario = scenario(8, 3, 2, 5);
        let k = 2;
        let alternatives = improved_alternatives(&scenario, 5, k);
        let mut reused = RouteTimer::new(&scenario, k, alternatives, 2);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let end = k + scenario.sensors().len();
        let mut sensors: Vec<usize> = (k..end).collect();
        let (mut timed, mut fresh_stays) = (0, 0);
        for step in 0..40 {
            // Mutate the tail only (a shared prefix), sometimes shorten or lengthen it.
            let from = rng.random_range(0..sensors.len());
            sensors[from..].reverse();
            let length = rng.random_range(1..=sensors.len());
            let route: Vec<usize> = std::iter::once(step % k)
                .chain(sensors[..length].iter().copied())
                .chain(std::iter::once(end))
                .collect();
            let mut fresh = RouteTimer::new(&scenario, k, alternatives, 2);
            let expected = fresh.time(&route);
            fresh_stays += fresh.stays();
            assert_eq!(reused.time(&route), expected, "route {route:?}");
            timed += usize::from(expected.is_some());
        }
        assert!(timed > 20, "only {timed} routes could be timed");
        // And the shared prefixes were not recomputed.
        assert!(
            reused.stays() < fresh_stays,
            "{} >= {fresh_stays}",
            reused.stays()
        );
    }

    #[test]
    fn a_priority_cap_costs_the_penalty_per_second_late() {
        let scenario = scenario(8, 2, 2, 3);
        let k = 2;
        let alternatives = improved_alternatives(&scenario, 3, k);
        let end = k + scenario.sensors().len();
        let route: Vec<usize> = std::iter::once(0)
            .chain(k..end)
            .chain(std::iter::once(end))
            .collect();
        let mut free = RouteTimer::new(&scenario, k, alternatives, 2);
        let timed = free.time(&route).expect("drivable");
        assert!(
            timed.top_completion > 2.0,
            "the route reads a top-priority node"
        );
        let base = free.cost(&route);
        let mut capped = RouteTimer::new(&scenario, k, alternatives, 2)
            .with_priority_cap(Some(timed.top_completion - 2.0));
        let late = capped.cost(&route) - base;
        assert!((late - 2.0 * PRIORITY_CAP_PENALTY).abs() < 1e-9, "{late}");
        // A cap the route meets costs nothing.
        let mut met = RouteTimer::new(&scenario, k, alternatives, 2)
            .with_priority_cap(Some(timed.top_completion + 1.0));
        assert_eq!(met.cost(&route), base);
    }

    #[test]
    fn the_matrix_descent_keeps_the_nodes_and_never_raises_the_longest_route() {
        let scenario = scenario(30, 4, 3, 9);
        let k = 3;
        let alternatives = improved_alternatives(&scenario, 9, k);
        let mut timer = RouteTimer::new(&scenario, k, alternatives, 2);
        let matrix = cost_matrix(&scenario, k, &mut timer, &ImproveParams::new()).expect("matrix");
        let problem =
            crate::pipeline::cluster_problem_on(&scenario, k, matrix.clone()).expect("problem");
        let neighbours = neighbour_lists(&problem, 8);
        // A poor start: the sensors dealt round-robin in index order.
        let end = k + scenario.sensors().len();
        let mut routes: Vec<Vec<usize>> = (0..k)
            .map(|agent| {
                std::iter::once(agent)
                    .chain((k + agent..end).step_by(k))
                    .chain(std::iter::once(end))
                    .collect()
            })
            .collect();
        let longest = |routes: &[Vec<usize>]| {
            routes
                .iter()
                .map(|r| matrix_cost(&matrix, r))
                .fold(0.0, f64::max)
        };
        let before = longest(&routes);
        matrix_descent(&mut routes, &neighbours, &matrix);
        assert!(
            longest(&routes) < before,
            "{} >= {before}",
            longest(&routes)
        );
        let mut seen: Vec<usize> = routes
            .iter()
            .flat_map(|r| r[1..r.len() - 1].iter().copied())
            .collect();
        seen.sort_unstable();
        assert_eq!(seen, (k..end).collect::<Vec<_>>());
        for (agent, route) in routes.iter().enumerate() {
            assert_eq!((route[0], route[route.len() - 1]), (agent, end));
        }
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
                let params = dynamic_params(scenario.solver(), Preset::Improved, seed, 13);
                let choice = improved.choices[agent].as_deref().expect("timed");
                let timed = Some((&improved.alternatives, choice));
                let planned = plan_route(&scenario, 3, &route.nodes, &params, timed, true, None)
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
