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
//!    node is tried per route. A move is timed only when the matrix's estimate says it may win
//!    ([`ImproveParams::screen_loops`], [`datamule_aco_cluster::Screen`]); a last search from
//!    the best team runs without that screen.
//!
//! The local search starts from three clusterings: Algorithm 2 on [`cost_matrix`], Algorithm 2
//! on the paper's Euclidean matrix, and the [`Reference`] (the paper preset's own sequences for
//! the same seed, which the pipeline computes first); the reference's top-priority time caps
//! the search's ([`datamule_aco_dynamic::PRIORITY_CAP_PENALTY`]). The starts and the
//! perturbation rounds ([`ROUND_BATCH`] at a time) run in parallel (rayon), each on a fork of
//! the timer with its own stay count and random stream, reduced in a fixed order, so the plan
//! is the same for every thread count (`crate::search`).
//!
//! The search hands on not one team but its [`ImproveParams::finalists`] best distinct ones
//! ([`improved_finalists`]). For each, [`plan_route`] plans every sequence with Algorithms 3-5
//! and keeps the better of the colony's choice and the timer's choice (so the planned time
//! never exceeds the estimate), then the pipeline re-sequences and separates the robots, and
//! keeps the finalist whose separated plan has the least full time among those at least as
//! good as the paper preset's plan in both full time and top-priority time; if none is, it
//! returns the paper preset's plan, so the preset never loses to the paper's. The finalists
//! exist because the search's cap acts on the timer's unseparated times: the separation's
//! waiting loops can make the search's best team read its top-priority nodes after the
//! reference, and a slightly worse team by the timer is often the better separated plan
//! (`docs/model.md`, presets).
//!
//! This module only wires those pieces together. Everything is deterministic: seeded
//! colonies, ordered maps, budgets counted in computed stays, never in seconds.

use datamule_aco_cluster::iterated::{matrix_descent, matrix_route_cost};
use datamule_aco_cluster::{
    Clustering, DistanceMatrix, LocalSearchMode, Route, Screen, cluster_nodes, neighbour_lists,
};
use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, DynamicError, DynamicParams, LegCache, RouteTimer,
    SubPath, TeamProblem, leg_cost_matrix, plan_sub_path_with_legs, time_sub_path_with_legs,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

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
    /// the legs after the prefix it shares with the start's previous route. The last,
    /// unscreened search ([`ImproveParams::screen_loops`]) may use what is left, and a tenth of
    /// the budget at least.
    pub max_stays: u64,
    /// The budget grows to `stays_per_node · n` stays on large fields (default 60 000: 60
    /// million on 1000 nodes, where one route evaluation covers a hundred circles).
    pub stays_per_node: u64,
    /// Above this many sensor nodes Algorithm 2 runs without its own local search (default
    /// 200): beyond, it grows too fast with `n` (on 200 nodes with k = 2 it already takes a
    /// minute, but it is what makes the plans good there: 1741 s instead of 2087 s; on the
    /// 250-node field of `docs/benchmarks.md` with k = 3 it took 270 s of 276 s and the plan
    /// was 1588.8 s against 1494.9 s without it, in 3.8 s).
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
    /// better (default 70; 60 until session 9). With the screen the rounds end the search, not
    /// the stay budget: on the embedded scenario they use 3-4 million of its 40 million stays.
    pub perturbations: usize,
    /// The paper preset's plan is computed as the [`Reference`] only while its Algorithm 2
    /// work (cycles × teams × sensor nodes × candidates) is at most this (default 2·10^9,
    /// about 10 s: up to about 200 sensor nodes with the paper's parameters); beyond, the
    /// improved preset runs without the never-worse guarantee.
    pub reference_work_limit: f64,
    /// How many of the search's best distinct teams are always planned (default 2): the
    /// pipeline plans and separates each and keeps the best separated plan that is at least as
    /// good as the [`Reference`], since the search's cap acts on the timer's unseparated times
    /// (without a reference, the best team only). Each finalist costs about 0.3 s of CPU per k
    /// on the embedded scenario. On the embedded scenario (seeds 0-4) and 4 generated fields,
    /// k = 2..5 (36 plans), the geometric-mean full time is 229.58 s with 8 finalists always
    /// planned, 229.64 s with 2 or 3 and 230.97 s with 1, and the embedded scenario's plans
    /// are the same for 1 to 8; where separation delays, more of them pay
    /// ([`ImproveParams::finalists_when_delayed`]; `docs/benchmarks.md`, issue 14).
    pub finalists: usize,
    /// How many of the search's teams are planned when the first [`ImproveParams::finalists`]
    /// leave room (default 8): when separation delays the chosen plan's finish, or none is as
    /// good as the [`Reference`], the search's next teams up to this many are planned and
    /// separated too, and the best of all is kept.
    pub finalists_when_delayed: usize,
    /// The screen of the local search, in loops of the robot's tightest circle (`2π/u_M`
    /// seconds each; default 1.5, 9.4 s for the paper's robot): a move is timed only if, by
    /// the matrix's estimate ([`cost_matrix`]), the routes it changes come within this much of
    /// what the move must beat ([`datamule_aco_cluster::Screen`]); the last search, from the
    /// best team, has none. A phase can shift a stay by about a loop, so the estimate errs by
    /// that much. Infinite: no screen. On the embedded scenario and 4 generated fields
    /// (k = 2..5, 36 plans) it halves the search's CPU and shortens the plans by 0.8 % on
    /// average (`docs/benchmarks.md`, issue 14).
    pub screen_loops: f64,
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
            colony_search_limit: 200,
            visibility_budget: 20_000,
            priority_weight: 0.0,
            euclidean_start: true,
            perturbations: 70,
            reference_work_limit: 2e9,
            finalists: 2,
            finalists_when_delayed: 8,
            screen_loops: 1.5,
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

    /// Sets how many teams the search hands on (at least 1).
    pub fn finalists(mut self, teams: usize) -> Self {
        self.finalists = teams.max(1);
        self
    }

    /// Sets the screen, in loops (not a number: infinite, no screen).
    pub fn screen_loops(mut self, loops: f64) -> Self {
        self.screen_loops = if loops.is_nan() {
            f64::INFINITY
        } else {
            loops.max(0.0)
        };
        self
    }

    /// Sets the stay budget of the local search.
    pub fn max_stays(mut self, stays: u64) -> Self {
        self.max_stays = stays;
        self
    }

    /// Multiplies the search's perturbation rounds and stay budgets by `times` (at least 1):
    /// the scenario's `solver.effort`.
    ///
    /// # Examples
    /// ```
    /// use datamule::improve::ImproveParams;
    /// let more = ImproveParams::new().effort(4);
    /// assert_eq!(more.perturbations, 4 * ImproveParams::new().perturbations);
    /// assert_eq!(more.max_stays, 4 * ImproveParams::new().max_stays);
    /// assert_eq!(ImproveParams::new().effort(0), ImproveParams::new());
    /// ```
    pub fn effort(mut self, times: u32) -> Self {
        let times = times.max(1);
        self.perturbations = self.perturbations.saturating_mul(times as usize);
        self.max_stays = self.max_stays.saturating_mul(u64::from(times));
        self.stays_per_node = self.stays_per_node.saturating_mul(u64::from(times));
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
    check_counts(scenario, k)?;
    let team = team_problem(scenario, k);
    let mut alternatives = improved_alternatives(scenario, seed, k);
    if !uses_visibility(scenario, params) {
        alternatives = alternatives.source(AlternativeSource::Tree);
    }
    let mut timer = RouteTimer::new(&team, alternatives, params.timer_alternatives)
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
    let routes_of = |start: Start| match start {
        Start::Routes(routes) => Ok(routes),
        Start::Euclidean => {
            let euclidean = cluster_problem(scenario, k)?;
            let other = cluster_nodes(&euclidean, &colony).map_err(PlanError::Cluster)?;
            Ok(other.routes.into_iter().map(|r| r.nodes).collect())
        }
    };
    // The screen's estimate: the matrix length of the route over the speed, seconds.
    let speed = scenario.robot().speed;
    let estimate = |route: &[usize]| matrix_route_cost(problem.distances(), route) / speed;
    let margin = params.screen_loops * std::f64::consts::TAU / scenario.robot().max_turn_rate;
    let settings = crate::search::Settings {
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
    let teams = crate::search::iterated_search(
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

pub use crate::search::ROUND_BATCH;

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

/// The leg caches ([`LegCache`]) of one improved plan: the alternatives of Algorithms 3-5 and
/// those of the route timer, shared by every route [`plan_route`] plans for it.
#[derive(Debug)]
pub struct RouteLegs {
    planned: LegCache,
    timed: LegCache,
}

impl RouteLegs {
    /// Caches for Algorithms 3-5's alternatives `params`, with the visibility graph only if
    /// `use_visibility` (see [`uses_visibility`]; else the tree of blocking obstacles), and for
    /// the `timed` alternatives that the route timer's choices index
    /// ([`ImprovedClustering::alternatives`]).
    pub fn new(params: &AlternativeParams, use_visibility: bool, timed: AlternativeParams) -> Self {
        let planned = if use_visibility {
            *params
        } else {
            params.source(AlternativeSource::Tree)
        };
        RouteLegs {
            planned: LegCache::new(planned),
            timed: LegCache::new(timed),
        }
    }
}

/// Plans one route (`[start, sensors..., end]` in the node indexing of `team`, which
/// [`team_problem`] builds from `scenario`) with Algorithms 3-5 under `params` (with the
/// alternatives of `legs`) and, if `timed` gives the timer's choice for it, also walks that
/// choice; returns the sub-path with the smaller `t_full` (the colony's on ties), but one that
/// reads the route's top-priority nodes by `priority_cap` first if only one of them does.
///
/// # Errors
/// As [`datamule_aco_dynamic::plan_sub_path`], when the colony fails and there is no timed
/// choice to fall back on.
pub fn plan_route(
    scenario: &Scenario,
    team: &TeamProblem<'_>,
    route: &[usize],
    params: &DynamicParams,
    timed: Option<&[usize]>,
    legs: &RouteLegs,
    priority_cap: Option<f64>,
) -> Result<SubPath, DynamicError> {
    let problem = team.sub_path(route);
    let params = params.alternatives(*legs.planned.params());
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let planned = plan_sub_path_with_legs(&mut rng, &problem, team.hulls, &params, &legs.planned);
    let timed = timed
        .and_then(|choice| time_sub_path_with_legs(&problem, team.hulls, &legs.timed, choice).ok());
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
mod tests;
