//! The model's optimum for small fields (beyond the paper): the smallest full collection time
//! over every assignment of the sensor nodes to the agents, every visiting order, every end
//! node, and every choice of alternatives per leg, by exhaustive branch and bound.
//!
//! What it is optimal over (`docs/exact.md` says why): plans whose agent `l` drives
//! `(S_l, its sensors in some order, one end node)`, where the sensors are split among the `k`
//! agents in any way (an agent may read nothing and drive straight to an end node), and each
//! sequence is timed by Algorithm 5's walk with the alternatives that minimise its `t_full`
//! (the exact branch and bound of `datamule-aco-dynamic`, [`Solver::Exact`], on the improved
//! preset's alternatives: the paper's tree and the visibility graph). Waiting loops enter only
//! as Algorithm 3 adds them (a node out of radio range); the separation's waiting loops are not
//! part of it. The objective is the paper's: `max_l t_full,l`.
//!
//! ```
//! use datamule::generate::{generate, GenerateParams};
//! let model = generate(&GenerateParams::new(4, 1, 2).seed(3).field_size(80.0))?;
//! let scenario = datamule::Scenario::from_file_model(model)?;
//! let optimum = datamule::bounds::exact_optimum(&scenario, 2)?;
//! let plan = datamule::plan(&scenario, &datamule::PlanOptions::new(2).seed(3))?;
//! assert!(optimum.full_time <= plan.metrics.full_time + 1e-6);
//! assert_eq!(optimum.routes.iter().map(|r| r.sensors.len()).sum::<usize>(), 4);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::collections::HashMap;

use datamule_aco_dynamic::{DynamicParams, Solver, TeamProblem, plan_sub_path};
use datamule_format::Preset;

use crate::bounds::legs::{LegTable, download_length, start_read_length, stay_length};
use crate::error::PlanError;
use crate::preset::dynamic_params;
use crate::problem::{check_counts, team_problem};
use crate::scenario::Scenario;

/// The most sensor nodes [`exact_optimum`] accepts.
pub const MAX_EXACT_SENSORS: usize = 8;
/// The most agents [`exact_optimum`] accepts.
pub const MAX_EXACT_AGENTS: usize = 3;

/// The model's optimum and a plan that attains it.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactOptimum {
    /// The optimal full collection time `min max_l t_full,l`, seconds.
    pub full_time: f64,
    /// Per agent (in start-node order), the route that attains it.
    pub routes: Vec<ExactRoute>,
    /// How many sequences the exact sub-path solver timed (the expensive part).
    pub solved: usize,
    /// How many assignments of sensors to agents were examined (of `k^n`).
    pub assignments: usize,
}

/// One agent's route in an [`ExactOptimum`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExactRoute {
    /// The sensor nodes in visiting order (indices into [`Scenario::sensors`]).
    pub sensors: Vec<usize>,
    /// The end node (index into [`Scenario::end_nodes`]).
    pub end: usize,
    /// The route's `t_full`, seconds.
    pub t_full: f64,
}

impl ExactOptimum {
    /// The routes `[start, sensors..., end]` in the clustering's node indexing
    /// ([`crate::problem::cluster_problem`]: starts `0..k`, sensor `i` at `k + i`, end node `e`
    /// at `k + n + e`), for `n` sensor nodes.
    pub fn team_routes(&self, n: usize) -> Vec<Vec<usize>> {
        let k = self.routes.len();
        self.routes
            .iter()
            .enumerate()
            .map(|(agent, route)| team_route(agent, &route.sensors, k + n + route.end, k))
            .collect()
    }
}

/// The exact sub-path solver's parameters for `scenario` with `k` agents: the improved
/// preset's alternatives and [`Solver::Exact`].
pub fn exact_params(scenario: &Scenario, k: usize) -> DynamicParams {
    let n_prime = crate::problem::node_count(scenario, k);
    dynamic_params(scenario, Preset::Improved, 0, n_prime).solver(Solver::Exact)
}

/// The model's optimum full collection time of `scenario` with its first `k` start nodes.
///
/// # Errors
/// [`PlanError::NoAgents`], [`PlanError::NotEnoughStarts`], [`PlanError::TooManyAgents`];
/// [`PlanError::TooLargeForExact`] with more than [`MAX_EXACT_SENSORS`] sensor nodes or
/// [`MAX_EXACT_AGENTS`] agents; [`PlanError::SubPath`] when no plan is viable (every sequence
/// of some agent fails).
///
/// # Algorithm
/// 1. A relaxation: every leg's alternatives ([`LegTable`]) and, for every set `R` of sensors
///    and circle `j ∉ R` joined along alternative `e`, the least time to visit `R` in any order
///    and reach an end, with legs at their lengths and stays at least the arc between the legs
///    and the download at `r1` ([`stay_length`]), by dynamic programming over subsets. It
///    bounds every sequence's exact `t_full` from below (the model bound's argument,
///    `docs/lower-bound.md`).
/// 2. Every assignment of sensors to agents, in increasing order of its relaxed value
///    (`max_l` of agent `l`'s best relaxed sequence); stop when it reaches the best plan.
/// 3. Per agent and set, the orders depth first, pruned by the relaxation; each surviving
///    sequence and end node is timed by the exact solver, once (memoised).
pub fn exact_optimum(scenario: &Scenario, k: usize) -> Result<ExactOptimum, PlanError> {
    exact_optimum_capped(scenario, k, None)
}

/// [`exact_optimum`] among the sequences whose fastest timing reads every top-priority node
/// by `priority_cap` seconds (`None`: no cap), the improved preset's never-worse rule: the
/// least full time of the plans that read the top-priority nodes no later than the cap (a
/// sequence whose fastest choice of alternatives misses the cap is left out, even if a slower
/// choice would meet it).
///
/// # Errors
/// As [`exact_optimum`]; [`PlanError::SubPath`] also when no sequence meets the cap.
pub fn exact_optimum_capped(
    scenario: &Scenario,
    k: usize,
    priority_cap: Option<f64>,
) -> Result<ExactOptimum, PlanError> {
    check_counts(scenario, k)?;
    let n = scenario.sensors().len();
    if n > MAX_EXACT_SENSORS || k > MAX_EXACT_AGENTS {
        return Err(PlanError::TooLargeForExact {
            sensors: n,
            k,
            max_sensors: MAX_EXACT_SENSORS,
            max_agents: MAX_EXACT_AGENTS,
        });
    }
    let params = exact_params(scenario, k);
    let table = LegTable::new(scenario, k, &[params.alternatives]);
    let relaxation = Relaxation::new(scenario, &table);
    let mut search = ExactSearch {
        scenario,
        table: &table,
        relaxation: &relaxation,
        team: team_problem(scenario, k),
        params,
        priority_cap,
        solved: HashMap::new(),
        sets: HashMap::new(),
        first_error: None,
    };
    // Every assignment of sensors to agents, as one agent index per sensor.
    let mut assignments: Vec<(f64, Vec<usize>)> = (0..k.pow(n as u32))
        .map(|code| {
            let sets = sets_of(code, k, n);
            let bound = (0..k)
                .map(|agent| relaxation.set_bound(agent, sets[agent]))
                .fold(0.0, f64::max);
            (bound, sets)
        })
        .collect();
    assignments.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
    let mut best = f64::INFINITY;
    let mut best_routes: Option<Vec<ExactRoute>> = None;
    let mut examined = 0;
    for (bound, sets) in &assignments {
        if *bound >= best {
            break;
        }
        examined += 1;
        // The agents with the largest relaxed value first: they decide most often.
        let mut agents: Vec<usize> = (0..k).collect();
        agents.sort_by(|&a, &b| {
            let bound = |agent: usize| relaxation.set_bound(agent, sets[agent]);
            bound(b).total_cmp(&bound(a))
        });
        let mut routes: Vec<Option<ExactRoute>> = vec![None; k];
        let mut worst: f64 = 0.0;
        for &agent in &agents {
            match search.best_route(agent, sets[agent], best) {
                Some(route) if route.t_full < best => {
                    worst = worst.max(route.t_full);
                    routes[agent] = Some(route);
                }
                _ => {
                    worst = f64::INFINITY;
                    break;
                }
            }
        }
        if worst < best {
            best = worst;
            best_routes = Some(routes.into_iter().map(|r| r.expect("set")).collect());
        }
    }
    let routes = best_routes.ok_or_else(|| PlanError::SubPath {
        agent: 0,
        start: scenario.starts()[0].id.clone(),
        source: search.first_error.clone().unwrap_or(
            datamule_aco_dynamic::DynamicError::InvalidParameter {
                what: "sequences",
                value: 0.0,
            },
        ),
    })?;
    Ok(ExactOptimum {
        full_time: best,
        routes,
        solved: search.solved.len(),
        assignments: examined,
    })
}

/// Agent `agent`'s route `[start, sensors..., end]` in the clustering's node indexing (starts
/// `0..k`, sensor `i` at `k + i`, `end` already a node index).
fn team_route(agent: usize, sensors: &[usize], end: usize, k: usize) -> Vec<usize> {
    std::iter::once(agent)
        .chain(sensors.iter().map(|&sensor| k + sensor))
        .chain(std::iter::once(end))
        .collect()
}

/// The sensor sets (bit masks) of the `k` agents for assignment number `code` (base `k`
/// digits, one per sensor).
fn sets_of(mut code: usize, k: usize, n: usize) -> Vec<usize> {
    let mut sets = vec![0usize; k];
    for sensor in 0..n {
        sets[code % k] |= 1 << sensor;
        code /= k;
    }
    sets
}

/// The relaxation of step 1, in metres driven except for the upload.
struct Relaxation {
    k: usize,
    n: usize,
    speed: f64,
    /// `τ_i = g_i / r1` per sensor, seconds.
    transfer: Vec<f64>,
    /// The least download length per sensor, metres.
    download: Vec<f64>,
    /// Per sensor `j`, its incoming alternatives from every tail (starts and other sensors):
    /// `(tail, arrival angle)`.
    incoming: Vec<Vec<(usize, f64)>>,
    /// `rest[R][j][e]`: the least metres from joining sensor `j` along incoming alternative `e`
    /// to the end of the drive into an end circle, visiting the sensors of `R` (`j ∉ R`).
    rest: Vec<Vec<Vec<f64>>>,
    /// Per agent and sensor `j`, the metres from the start pose along each incoming alternative
    /// of `j` from that start (the start stay plus the leg), indexed as `incoming[j]`; INF for
    /// entries from other tails.
    first: Vec<Vec<Vec<f64>>>,
    /// Per agent, the metres of the direct drive to the nearest end (an agent that reads
    /// nothing).
    direct: Vec<f64>,
}

impl Relaxation {
    fn new(scenario: &Scenario, table: &LegTable) -> Self {
        let (k, n) = (table.k(), table.sensors());
        let speed = scenario.robot().speed;
        let base_rate = scenario.rate().base_rate();
        let transfer = scenario
            .sensors()
            .iter()
            .map(|s| s.data / base_rate)
            .collect();
        let download: Vec<f64> = (0..n).map(|j| download_length(scenario, j)).collect();
        let incoming: Vec<Vec<(usize, f64)>> = (0..n)
            .map(|j| {
                (0..k + n)
                    .filter(|&tail| tail != k + j)
                    .flat_map(|tail| {
                        table
                            .legs(tail, k + j)
                            .iter()
                            .map(move |l| (tail, l.arrive))
                    })
                    .collect()
            })
            .collect();
        // The leg from sensor j into sensor m along its b-th alternative lands on entry
        // `offset[j][m] + b` of `incoming[m]`.
        let offset = |j: usize, m: usize| {
            incoming[m]
                .iter()
                .position(|&(tail, _)| tail == k + j)
                .unwrap_or(0)
        };
        let sets = 1usize << n;
        let mut rest = vec![vec![Vec::new(); n]; sets];
        // By increasing size of R, so every R \ {m} is done first.
        let mut order: Vec<usize> = (0..sets).collect();
        order.sort_by_key(|set| set.count_ones());
        for &set in &order {
            for j in (0..n).filter(|&j| set & (1 << j) == 0) {
                let circle = table.circle(k + j);
                let values = incoming[j]
                    .iter()
                    .map(|&(_, arrive)| {
                        let mut best = f64::INFINITY;
                        if set == 0 {
                            for end in table.ends() {
                                for leg in table.legs(k + j, end) {
                                    let stay = stay_length(circle, arrive, leg.depart, download[j]);
                                    best = best.min(stay + leg.length);
                                }
                            }
                        }
                        for m in (0..n).filter(|&m| set & (1 << m) != 0) {
                            let after = &rest[set & !(1 << m)][m];
                            let base = offset(j, m);
                            for (b, leg) in table.legs(k + j, k + m).iter().enumerate() {
                                let stay = stay_length(circle, arrive, leg.depart, download[j]);
                                best = best.min(stay + leg.length + after[base + b]);
                            }
                        }
                        best
                    })
                    .collect();
                rest[set][j] = values;
            }
        }
        let first = (0..k)
            .map(|agent| {
                let circle = table.circle(agent);
                let start_angle = scenario.starts()[agent].start_angle;
                let read = start_read_length(scenario, agent);
                (0..n)
                    .map(|j| {
                        let mut values = vec![f64::INFINITY; incoming[j].len()];
                        let base = incoming[j]
                            .iter()
                            .position(|&(tail, _)| tail == agent)
                            .unwrap_or(0);
                        for (b, leg) in table.legs(agent, k + j).iter().enumerate() {
                            values[base + b] =
                                stay_length(circle, start_angle, leg.depart, read) + leg.length;
                        }
                        values
                    })
                    .collect()
            })
            .collect();
        let direct = (0..k)
            .map(|agent| {
                let circle = table.circle(agent);
                let start_angle = scenario.starts()[agent].start_angle;
                let read = start_read_length(scenario, agent);
                table
                    .ends()
                    .flat_map(|end| table.legs(agent, end).iter())
                    .map(|leg| stay_length(circle, start_angle, leg.depart, read) + leg.length)
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        Relaxation {
            k,
            n,
            speed,
            transfer,
            download,
            incoming,
            rest,
            first,
            direct,
        }
    }

    /// Seconds for `metres` driven plus the upload of the sensors in `set` at `r1`.
    fn seconds(&self, metres: f64, set: usize) -> f64 {
        let upload: f64 = (0..self.n)
            .filter(|&i| set & (1 << i) != 0)
            .map(|i| self.transfer[i])
            .sum();
        metres / self.speed + upload
    }

    /// A lower bound on agent `agent`'s exact `t_full` over every order of `set` and every end.
    fn set_bound(&self, agent: usize, set: usize) -> f64 {
        if set == 0 {
            return self.seconds(self.direct[agent], 0);
        }
        let metres = (0..self.n)
            .filter(|&j| set & (1 << j) != 0)
            .map(|j| min_sum(&self.first[agent][j], &self.rest[set & !(1 << j)][j]))
            .fold(f64::INFINITY, f64::min);
        self.seconds(metres, set)
    }

    /// The state after the first sensor `j` of agent `agent`'s order: metres per incoming entry.
    fn start(&self, agent: usize, j: usize) -> Vec<f64> {
        self.first[agent][j].clone()
    }

    /// The state after driving on from sensor `j` (state `state`) into sensor `m`.
    fn extend(&self, table: &LegTable, state: &[f64], j: usize, m: usize) -> Vec<f64> {
        let k = self.k;
        let mut next = vec![f64::INFINITY; self.incoming[m].len()];
        let base = self.incoming[m]
            .iter()
            .position(|&(tail, _)| tail == k + j)
            .unwrap_or(0);
        let circle = table.circle(k + j);
        for (b, leg) in table.legs(k + j, k + m).iter().enumerate() {
            next[base + b] = state
                .iter()
                .zip(&self.incoming[j])
                .filter(|(cost, _)| cost.is_finite())
                .map(|(cost, &(_, arrive))| {
                    cost + stay_length(circle, arrive, leg.depart, self.download[j]) + leg.length
                })
                .fold(f64::INFINITY, f64::min);
        }
        next
    }

    /// A lower bound (seconds) on every completion of a prefix ending at sensor `j` in `state`,
    /// visiting `rest` next and reading `set` in all.
    fn prefix_bound(&self, state: &[f64], j: usize, rest: usize, set: usize) -> f64 {
        self.seconds(min_sum(state, &self.rest[rest][j]), set)
    }

    /// A lower bound (seconds) on the complete order ending at sensor `j` in `state` and
    /// driving into end node `end` (node index), reading `set`.
    fn end_bound(&self, table: &LegTable, state: &[f64], j: usize, end: usize, set: usize) -> f64 {
        let circle = table.circle(self.k + j);
        let metres = table
            .legs(self.k + j, end)
            .iter()
            .flat_map(|leg| {
                state
                    .iter()
                    .zip(&self.incoming[j])
                    .map(move |(cost, &(_, arrive))| {
                        cost + stay_length(circle, arrive, leg.depart, self.download[j])
                            + leg.length
                    })
            })
            .fold(f64::INFINITY, f64::min);
        self.seconds(metres, set)
    }
}

/// `min_e a[e] + b[e]`.
fn min_sum(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| x + y)
        .fold(f64::INFINITY, f64::min)
}

/// The search of steps 2-3 with its memo tables.
struct ExactSearch<'a> {
    scenario: &'a Scenario,
    table: &'a LegTable,
    relaxation: &'a Relaxation,
    team: TeamProblem<'a>,
    params: DynamicParams,
    /// The latest a sequence may read its top-priority nodes, seconds (`None`: no cap).
    priority_cap: Option<f64>,
    /// Exact `t_full` per `(agent, order, end)`; INF when the sequence cannot be planned (or
    /// misses the priority cap).
    solved: HashMap<(usize, Vec<usize>, usize), f64>,
    /// Per `(agent, set)`: the best route found below the cap it was searched with, and that
    /// cap (a route `None` or at the cap means "no route below the cap").
    sets: HashMap<(usize, usize), (Option<ExactRoute>, f64)>,
    first_error: Option<datamule_aco_dynamic::DynamicError>,
}

impl ExactSearch<'_> {
    /// The best route of `agent` over the sensors of `set` if one is faster than `cap`.
    fn best_route(&mut self, agent: usize, set: usize, cap: f64) -> Option<ExactRoute> {
        if let Some((route, searched)) = self.sets.get(&(agent, set)) {
            match route {
                Some(route) if route.t_full < *searched => return Some(route.clone()),
                _ if *searched >= cap => return None,
                _ => {}
            }
        }
        let mut best: Option<ExactRoute> = None;
        if set == 0 {
            for end in 0..self.scenario.end_nodes().len() {
                let time = self.time(agent, &[], end);
                if time < cap && best.as_ref().is_none_or(|b| time < b.t_full) {
                    best = Some(ExactRoute {
                        sensors: Vec::new(),
                        end,
                        t_full: time,
                    });
                }
            }
        } else {
            let mut order = Vec::new();
            self.orders(agent, set, set, &[], &mut order, cap, &mut best);
        }
        self.sets.insert((agent, set), (best.clone(), cap));
        best
    }

    /// Depth first over the orders of `set`: `order` is the prefix, `left` the sensors not yet
    /// in it, `state` the relaxation's state after the prefix.
    #[allow(clippy::too_many_arguments)]
    fn orders(
        &mut self,
        agent: usize,
        set: usize,
        left: usize,
        state: &[f64],
        order: &mut Vec<usize>,
        cap: f64,
        best: &mut Option<ExactRoute>,
    ) {
        let limit = |best: &Option<ExactRoute>| best.as_ref().map_or(cap, |b| b.t_full.min(cap));
        if left == 0 {
            let last = *order.last().expect("a non-empty set");
            for end in 0..self.scenario.end_nodes().len() {
                let node = self.table.ends().start + end;
                if self
                    .relaxation
                    .end_bound(self.table, state, last, node, set)
                    >= limit(best)
                {
                    continue;
                }
                let time = self.time(agent, order, end);
                if time < limit(best) {
                    *best = Some(ExactRoute {
                        sensors: order.clone(),
                        end,
                        t_full: time,
                    });
                }
            }
            return;
        }
        // Children in increasing order of their bound, so good routes come first.
        let mut children: Vec<(f64, usize, Vec<f64>)> = (0..self.relaxation.n)
            .filter(|&m| left & (1 << m) != 0)
            .map(|m| {
                let next = match order.last() {
                    None => self.relaxation.start(agent, m),
                    Some(&j) => self.relaxation.extend(self.table, state, j, m),
                };
                let bound = self
                    .relaxation
                    .prefix_bound(&next, m, left & !(1 << m), set);
                (bound, m, next)
            })
            .collect();
        children.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (bound, m, next) in children {
            if bound >= limit(best) {
                break;
            }
            order.push(m);
            self.orders(agent, set, left & !(1 << m), &next, order, cap, best);
            order.pop();
        }
    }

    /// The exact `t_full` of `agent` reading `order` and uploading at end node `end`, memoised.
    fn time(&mut self, agent: usize, order: &[usize], end: usize) -> f64 {
        let key = (agent, order.to_vec(), end);
        if let Some(&time) = self.solved.get(&key) {
            return time;
        }
        let route = team_route(agent, order, self.table.ends().start + end, self.table.k());
        let problem = self.team.sub_path(&route);
        let top = self.scenario.top_priority();
        let time = match plan_sub_path(&problem, self.team.hulls, &self.params) {
            Ok(sub_path) => {
                let read = sub_path
                    .visits
                    .iter()
                    .zip(order)
                    .filter(|(_, sensor)| Some(self.scenario.sensors()[**sensor].priority) == top)
                    .map(|(visit, _)| visit.arrival_time + visit.download_time)
                    .fold(0.0, f64::max);
                if self.priority_cap.is_some_and(|cap| read > cap) {
                    f64::INFINITY
                } else {
                    sub_path.t_full
                }
            }
            Err(error) => {
                self.first_error.get_or_insert(error);
                f64::INFINITY
            }
        };
        self.solved.insert(key, time);
        time
    }
}
