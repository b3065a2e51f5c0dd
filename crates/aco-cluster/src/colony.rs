//! Algorithm 2: m ant teams of k ants build k sub-permutations per cycle on shared pheromone.

use datamule_colony::{paper_rule, roulette_subtracting};
use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

use crate::cost::{Clustering, clustering_from_routes, route_cost, sensor_filter};
use crate::error::ClusterError;
use crate::local_search::{DEFAULT_NEIGHBOURS, improve_with_neighbours, neighbour_lists};
use crate::params::{BestDeposit, ChoiceRule, ClusterParams, LocalSearchMode, PriorityModel};
use crate::problem::ClusterProblem;

/// Distances below this fraction of the largest distance count as this fraction for η = 1/d, so
/// coincident nodes do not give infinite attractiveness.
pub const RELATIVE_DISTANCE_FLOOR: f64 = 1e-6;

/// Smallest D_s(j) used in the deposit Q2/D_s(j) of Eq. (8), relative to its largest value
/// (`PriorityModel::Literal`: D_s(j) ∈ [0, 1]; `PriorityModel::Weighted`: D_s(j) ≤ L_s/P^F_j, floored
/// at this fraction of L_s), so a node reached at length-time 0 does not deposit an infinite
/// amount.
pub const MIN_PRIORITY_COST: f64 = 1e-6;

/// When the lazy evaporation factor falls below this, the pheromone matrix is rescaled.
const SCALE_FLOOR: f64 = 1e-150;

/// Runs Algorithm 2 (section 3.1) with a `ChaCha8Rng` seeded from `params.seed`.
///
/// # Returns
///
/// The best clustering over all cycles: route `l` is `[Start_l, sensor nodes…, End]`, every sensor
/// node in exactly one route, every route with at least one sensor node.
///
/// # Errors
///
/// [`ClusterError::InvalidParam`] for parameters out of range (the problem is validated when it is
/// built).
///
/// # Algorithm
///
/// 1. Compute η = 1/d, the candidate lists (closest `candidate_fraction · n` sensor nodes per start
///    and sensor node; the end nodes are in every list), P^F (Eq. 12) and τ0.
/// 2. Each cycle, m teams each place k ants at their start nodes; the ants of a team step in turn.
///    An ant's feasible set is N_i of Eq. (14) over the team's unvisited sensor nodes, plus the end
///    nodes once its tour holds a sensor node, minus the end nodes while it is the last ant running
///    and sensor nodes remain. The next node follows `params.rule` (Eq. 13 with P^F).
/// 3. Cost each team by Eqs. (10)–(11), optionally improve by local search, keep the best.
/// 4. Evaporate and deposit (Eqs. 6–9): every team Q1/J^h + Q2/D_s^h(j) on its edges, the best
///    Q_best/J_best. D_s and D_s(j) follow `params.priority_model`, which replaces the problem's.
/// 5. After N_c cycles (or the time limit) return the best solution found.
///
/// # Examples
///
/// ```
/// use datamule_aco_cluster::{cluster_nodes, ClusterParams, ClusterProblem, DistanceMatrix, SensorNode};
/// // Two agents at x = 0, four sensors, one end node at x = 0.
/// let points = [[0.0, 0.0], [0.0, 0.0], [1.0, 1.0], [2.0, 1.0], [1.0, -1.0], [2.0, -1.0], [0.0, 0.0]];
/// let sensors = vec![SensorNode { data: 0.0, priority: 1 }; 4];
/// let problem = ClusterProblem::new(2, sensors, 1, DistanceMatrix::from_points(&points)?, 1.0, 1.0)?;
/// let clustering = cluster_nodes(&problem, &ClusterParams::paper().cycles(50))?;
/// assert_eq!(clustering.routes.len(), 2);
/// let mut visited: Vec<usize> = clustering.routes.iter().flat_map(|r| r.nodes[1..r.nodes.len() - 1].to_vec()).collect();
/// visited.sort();
/// assert_eq!(visited, vec![2, 3, 4, 5]);
/// # Ok::<(), datamule_aco_cluster::ClusterError>(())
/// ```
pub fn cluster_nodes(
    problem: &ClusterProblem,
    params: &ClusterParams,
) -> Result<Clustering, ClusterError> {
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    cluster_nodes_with_rng(&mut rng, problem, params)
}

/// [`cluster_nodes`] that also ends early, before a cycle, once `stop()` returns `true` and a
/// solution exists (at least one cycle always runs). The caller owns the clock: a time budget is
/// `|| started.elapsed() >= budget`, which makes the result depend on the machine. With a `stop`
/// that never fires the result equals [`cluster_nodes`]'s.
///
/// # Errors
///
/// As [`cluster_nodes`].
pub fn cluster_nodes_until(
    problem: &ClusterProblem,
    params: &ClusterParams,
    stop: &dyn Fn() -> bool,
) -> Result<Clustering, ClusterError> {
    params.validate()?;
    let problem = &problem.clone().with_priority_model(params.priority_model);
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut colony = Colony::new(problem, params);
    let routes = colony.run(&mut rng, stop);
    Ok(clustering_from_routes(problem, &colony.filter, &routes))
}

/// [`cluster_nodes`] with a caller-supplied random number generator (`params.seed` is ignored).
///
/// # Errors
///
/// As [`cluster_nodes`].
pub fn cluster_nodes_with_rng(
    rng: &mut impl RngCore,
    problem: &ClusterProblem,
    params: &ClusterParams,
) -> Result<Clustering, ClusterError> {
    params.validate()?;
    let problem = &problem.clone().with_priority_model(params.priority_model);
    let mut colony = Colony::new(problem, params);
    let routes = colony.run(rng, &|| false);
    Ok(clustering_from_routes(problem, &colony.filter, &routes))
}

/// The number of candidates per node for `n_sensors` sensor nodes: `candidate_fraction · n`
/// rounded, at most `max_candidates`, at least `min_candidates` and 1, at most n.
pub fn candidate_count(params: &ClusterParams, n_sensors: usize) -> usize {
    let raw = (params.candidate_fraction * n_sensors as f64).round() as usize;
    let capped = params.max_candidates.map_or(raw, |cap| raw.min(cap));
    capped
        .max(params.min_candidates)
        .max(1)
        .min(n_sensors.max(1))
}

/// The number of ant teams per cycle for `n_nodes` nodes: `teams` or n'/2, at least 1, at most
/// `max_teams`.
pub fn team_count(params: &ClusterParams, n_nodes: usize) -> usize {
    let raw = params.teams.unwrap_or(n_nodes / 2).max(1);
    params.max_teams.map_or(raw, |cap| raw.min(cap))
}

struct Team {
    routes: Vec<Vec<usize>>,
    cost: f64,
}

/// The local search's result per team it was given, by the team's routes.
type SearchedTeams = HashMap<Vec<Vec<usize>>, Team>;

struct Colony<'p> {
    problem: &'p ClusterProblem,
    params: &'p ClusterParams,
    n_nodes: usize,
    eta_beta: Vec<f64>,
    filter: Vec<f64>,
    /// `(P^F)^γ` per node, the choice rule's priority factor (Eq. 13).
    choice_filter: Vec<f64>,
    candidates: Vec<usize>,
    n_candidates: usize,
    tau: Vec<f64>,
    scale: f64,
    tau0: f64,
    neighbours: Vec<Vec<usize>>,
    // Construction buffers, reused for every team (no allocation in the ants' loop).
    visited: Vec<bool>,
    unvisited: Vec<usize>,
    unvisited_pos: Vec<usize>,
    finished: Vec<bool>,
    feasible: Vec<usize>,
    weights: Vec<f64>,
    scratch: Vec<usize>,
}

impl<'p> Colony<'p> {
    fn new(problem: &'p ClusterProblem, params: &'p ClusterParams) -> Self {
        let n_nodes = problem.n_nodes();
        let distances = problem.distances();
        let max_distance = distances.as_slice().iter().copied().fold(0.0, f64::max);
        let floor = (max_distance * RELATIVE_DISTANCE_FLOOR).max(f64::MIN_POSITIVE);
        let eta_beta = distances
            .as_slice()
            .iter()
            .map(|&d| (1.0 / d.max(floor)).powf(params.beta))
            .collect();
        let n_candidates = candidate_count(params, problem.n_sensors());
        let mut candidates = Vec::with_capacity(n_nodes * n_candidates);
        let mut sorted: Vec<usize> = Vec::with_capacity(problem.n_sensors());
        for node in 0..n_nodes {
            sorted.clear();
            sorted.extend(problem.sensor_nodes().filter(|&s| s != node));
            sorted.sort_by(|&a, &b| {
                distances
                    .get(node, a)
                    .total_cmp(&distances.get(node, b))
                    .then(a.cmp(&b))
            });
            // A sensor's own slot is excluded, so its list may be one shorter: pad with itself
            // (always visited when the ant stands on it, so never feasible).
            for slot in 0..n_candidates {
                candidates.push(sorted.get(slot).copied().unwrap_or(node));
            }
        }
        let filter = sensor_filter(problem);
        let gamma = params.choice_exponent();
        let choice_filter = if gamma == 1.0 {
            filter.clone()
        } else {
            filter.iter().map(|f| f.powf(gamma)).collect()
        };
        let tau0 = params.initial_pheromone.unwrap_or_else(|| {
            let nearest = nearest_neighbour_length(problem);
            if nearest > 0.0 {
                1.0 / (n_nodes as f64 * nearest)
            } else {
                1.0
            }
        });
        let neighbours = if params.local_search == LocalSearchMode::Off {
            Vec::new()
        } else {
            neighbour_lists(problem, DEFAULT_NEIGHBOURS)
        };
        Self {
            problem,
            params,
            n_nodes,
            eta_beta,
            filter,
            choice_filter,
            candidates,
            n_candidates,
            tau: vec![tau0; n_nodes * n_nodes],
            scale: 1.0,
            tau0,
            neighbours,
            visited: vec![false; n_nodes],
            unvisited: Vec::with_capacity(problem.n_sensors()),
            unvisited_pos: vec![usize::MAX; n_nodes],
            finished: vec![false; problem.n_agents()],
            feasible: Vec::with_capacity(n_nodes),
            weights: Vec::with_capacity(n_nodes),
            scratch: Vec::with_capacity(n_nodes),
        }
    }

    fn run(&mut self, rng: &mut impl RngCore, stop: &dyn Fn() -> bool) -> Vec<Vec<usize>> {
        let params = self.params;
        let n_teams = team_count(params, self.n_nodes);
        let k = self.problem.n_agents();
        let mut teams: Vec<Team> = (0..n_teams)
            .map(|_| Team {
                routes: (0..k).map(|_| Vec::with_capacity(self.n_nodes)).collect(),
                cost: f64::INFINITY,
            })
            .collect();
        let mut best_routes: Vec<Vec<usize>> = Vec::new();
        let mut best_cost = f64::INFINITY;
        let mut since_improvement = 0;
        let mut searched = SearchedTeams::new();
        for _cycle in 0..params.cycles {
            if !best_routes.is_empty() && stop() {
                break;
            }
            for team in teams.iter_mut() {
                self.build_team(rng, &mut team.routes);
                team.cost = self.team_cost(&team.routes);
                if params.local_search == LocalSearchMode::EveryTeam {
                    self.improve(team, &mut searched);
                }
            }
            let cycle_best = (0..n_teams)
                .min_by(|&a, &b| teams[a].cost.total_cmp(&teams[b].cost))
                .unwrap_or(0);
            if params.local_search == LocalSearchMode::CycleBest {
                self.improve(&mut teams[cycle_best], &mut searched);
            }
            if teams[cycle_best].cost < best_cost {
                best_cost = teams[cycle_best].cost;
                best_routes.clone_from(&teams[cycle_best].routes);
                since_improvement = 0;
            } else {
                since_improvement += 1;
            }
            self.evaporate();
            if params.team_deposits {
                for team in &teams {
                    self.deposit_team(&team.routes, team.cost);
                }
            }
            let (deposit_routes, deposit_cost) = match params.best_deposit {
                BestDeposit::CycleBest => (&teams[cycle_best].routes, teams[cycle_best].cost),
                BestDeposit::GlobalBest => (&best_routes, best_cost),
            };
            if deposit_cost > 0.0 {
                let amount = params.q_best / deposit_cost;
                for route in deposit_routes {
                    for pair in route.windows(2) {
                        self.add_pheromone(pair[0], pair[1], amount);
                    }
                }
            }
            if params
                .restart_after
                .is_some_and(|limit| since_improvement >= limit)
            {
                self.tau.fill(self.tau0);
                self.scale = 1.0;
                since_improvement = 0;
            }
        }
        best_routes
    }

    /// Improves `team` by the min-max local search, or, when the same routes were searched
    /// before, takes that search's result (the search is a function of the routes alone: the
    /// colonies converge, and most cycles' best teams repeat an earlier one).
    fn improve(&mut self, team: &mut Team, searched: &mut SearchedTeams) {
        if let Some(known) = searched.get(&team.routes) {
            team.routes.clone_from(&known.routes);
            team.cost = known.cost;
            return;
        }
        let built = team.routes.clone();
        team.cost = improve_with_neighbours(
            self.problem,
            &mut team.routes,
            &self.neighbours,
            &mut self.scratch,
        );
        searched.insert(
            built,
            Team {
                routes: team.routes.clone(),
                cost: team.cost,
            },
        );
    }

    fn team_cost(&self, routes: &[Vec<usize>]) -> f64 {
        routes
            .iter()
            .map(|r| route_cost(self.problem, &self.filter, r))
            .fold(0.0, f64::max)
    }

    /// Builds one team's k routes in `routes` (cleared first).
    fn build_team(&mut self, rng: &mut impl RngCore, routes: &mut [Vec<usize>]) {
        let problem = self.problem;
        let k = problem.n_agents();
        self.visited.fill(false);
        self.unvisited.clear();
        for node in problem.sensor_nodes() {
            self.unvisited_pos[node] = self.unvisited.len();
            self.unvisited.push(node);
        }
        self.finished.fill(false);
        for (agent, route) in routes.iter_mut().enumerate() {
            route.clear();
            route.push(agent);
        }
        let mut running = k;
        while running > 0 {
            for (agent, route) in routes.iter_mut().enumerate() {
                if self.finished[agent] {
                    continue;
                }
                let current = route[route.len() - 1];
                let holds_sensor = route.len() > 1;
                // End needs a sensor node on the tour, and is barred to the last running ant while
                // sensor nodes remain.
                let last_running = running == 1;
                let end_allowed = holds_sensor && (!last_running || self.unvisited.is_empty());
                self.collect_feasible(current, end_allowed);
                let next = self.choose(rng, current);
                route.push(next);
                if self.params.local_update > 0.0 {
                    let xi = self.params.local_update;
                    let target = self.tau0 / self.scale;
                    let idx = current * self.n_nodes + next;
                    self.tau[idx] = (1.0 - xi) * self.tau[idx] + xi * target;
                    if self.params.symmetric_pheromone {
                        let rev = next * self.n_nodes + current;
                        self.tau[rev] = (1.0 - xi) * self.tau[rev] + xi * target;
                    }
                }
                if problem.is_end(next) {
                    self.finished[agent] = true;
                    running -= 1;
                } else {
                    self.mark_visited(next);
                }
            }
        }
    }

    fn mark_visited(&mut self, node: usize) {
        self.visited[node] = true;
        let pos = self.unvisited_pos[node];
        let last = self.unvisited.len() - 1;
        self.unvisited.swap(pos, last);
        let moved = self.unvisited[pos];
        self.unvisited_pos[moved] = pos;
        self.unvisited.pop();
    }

    /// Fills `self.feasible` with N_i of Eq. (14).
    fn collect_feasible(&mut self, current: usize, end_allowed: bool) {
        self.feasible.clear();
        if !self.problem.is_end(current) {
            let row =
                &self.candidates[current * self.n_candidates..(current + 1) * self.n_candidates];
            self.feasible
                .extend(row.iter().copied().filter(|&c| !self.visited[c]));
        }
        let candidate_sensors = self.feasible.len();
        let use_all = if self.params.strict_candidate_ends {
            candidate_sensors == 0 && !end_allowed
        } else {
            candidate_sensors == 0
        };
        if use_all {
            self.feasible.extend_from_slice(&self.unvisited);
        }
        if end_allowed || self.feasible.is_empty() {
            self.feasible.extend(self.problem.end_nodes());
        }
    }

    fn choose(&mut self, rng: &mut impl RngCore, current: usize) -> usize {
        let feasible = &self.feasible;
        if feasible.len() == 1 {
            return feasible[0];
        }
        let q: f64 = rng.random();
        let params = self.params;
        let row = current * self.n_nodes;
        self.weights.clear();
        let alpha_one = params.alpha == 1.0;
        for &node in feasible {
            let tau = self.tau[row + node];
            let tau_alpha = if alpha_one {
                tau
            } else {
                tau.powf(params.alpha)
            };
            self.weights
                .push(tau_alpha * self.eta_beta[row + node] * self.choice_filter[node]);
        }
        match params.rule {
            ChoiceRule::Paper => {
                let weights = &self.weights;
                feasible[paper_rule(rng, q, params.q0, feasible.len(), |rng| {
                    roulette_subtracting(rng, weights)
                })]
            }
            ChoiceRule::Acs => {
                if q <= params.q0 {
                    let mut best = 0;
                    for (idx, &w) in self.weights.iter().enumerate() {
                        if w > self.weights[best] {
                            best = idx;
                        }
                    }
                    feasible[best]
                } else {
                    feasible[roulette_subtracting(rng, &self.weights)]
                }
            }
        }
    }

    fn evaporate(&mut self) {
        self.scale *= 1.0 - self.params.rho;
        if self.scale < SCALE_FLOOR {
            let scale = self.scale;
            self.tau.iter_mut().for_each(|t| *t *= scale);
            self.scale = 1.0;
        }
    }

    fn add_pheromone(&mut self, from: usize, to: usize, amount: f64) {
        if self.scale == 0.0 {
            // ρ = 1 forgets everything: restart the scale from the deposit.
            self.tau.fill(0.0);
            self.scale = 1.0;
        }
        let scaled = amount / self.scale;
        self.tau[from * self.n_nodes + to] += scaled;
        if self.params.symmetric_pheromone {
            self.tau[to * self.n_nodes + from] += scaled;
        }
    }

    /// Eq. (8) without the best term: Q1/J^h on every edge, plus Q2/D_s^h(j) on edges into sensor j.
    fn deposit_team(&mut self, routes: &[Vec<usize>], team_cost: f64) {
        let params = self.params;
        let problem = self.problem;
        let base = if team_cost > 0.0 {
            params.q1 / team_cost
        } else {
            0.0
        };
        let with_priority = problem.priority_term() && params.q2 > 0.0;
        for route in routes {
            let total = if with_priority {
                crate::cost::route_parts(problem, &self.filter, route).0
            } else {
                0.0
            };
            let mut length = 0.0;
            for pair in route.windows(2) {
                let (from, to) = (pair[0], pair[1]);
                length += problem.distances().get(from, to);
                let mut amount = base;
                if with_priority && problem.is_sensor(to) && total > 0.0 {
                    let priority_cost = match problem.priority_model() {
                        PriorityModel::Literal => {
                            (length * self.filter[to] / total).max(MIN_PRIORITY_COST)
                        }
                        PriorityModel::Weighted => {
                            length.max(MIN_PRIORITY_COST * total) / self.filter[to]
                        }
                    };
                    amount += params.q2 / priority_cost;
                }
                if problem.is_sensor(to) {
                    length += problem.collection_length(to);
                }
                if amount > 0.0 {
                    self.add_pheromone(from, to, amount);
                }
            }
        }
    }
}

/// Length-time of one agent going from start 0 always to the nearest unvisited sensor node, then to
/// the nearest end node.
fn nearest_neighbour_length(problem: &ClusterProblem) -> f64 {
    let distances = problem.distances();
    let mut unvisited: Vec<usize> = problem.sensor_nodes().collect();
    let mut current = 0;
    let mut length = 0.0;
    while !unvisited.is_empty() {
        let (pos, _) = unvisited
            .iter()
            .enumerate()
            .min_by(|a, b| {
                distances
                    .get(current, *a.1)
                    .total_cmp(&distances.get(current, *b.1))
            })
            .unwrap_or((0, &0));
        let next = unvisited.swap_remove(pos);
        length += distances.get(current, next) + problem.collection_length(next);
        current = next;
    }
    length
        + problem
            .end_nodes()
            .map(|e| distances.get(current, e))
            .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests;
