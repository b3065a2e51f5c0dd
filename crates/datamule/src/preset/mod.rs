//! Every number of each preset, in one place: Algorithm 2's colony ([`cluster_params`]),
//! Algorithms 3-5 and their alternatives ([`dynamic_params`], [`improved_alternatives`]), the
//! improved preset's search ([`ImproveParams`], [`improve_params`] with the scenario's
//! `solver.effort`), its delays for speed ([`TUNE_ROUNDS`], [`TUNE_CIRCLES`], [`JOG_STEP`]) and
//! its perturbation schedule ([`ROUND_BATCH`], [`kick`]). [`overrides`] lays the scenario's
//! `solver` overrides over them. Who reads it: `plan/` (through its `PlanContext`) and
//! `bounds/` (the exact optimum and the model bound take the improved preset's alternatives);
//! every other module reads its numbers from here, and the docs point here instead of
//! repeating them.
//!
//! Two sets of values live with their algorithm, because the algorithm crates are reused on
//! their own and need a default: the paper's (Table 1 and §5: `ClusterParams::paper`,
//! `DynamicParams::paper`, `AlternativeParams::paper`, checked against the paper there) and
//! the colony's tuned values `ClusterParams::improved`, which the mTSP benchmark mode
//! (`datamule_aco_cluster::mtsp`) uses too. Every departure from them is written below.
//!
//! ```
//! use datamule::preset::{cluster_params, improve_params};
//! use datamule::{Preset, Scenario};
//! let scenario = Scenario::from_ron_str(datamule::PAPER_SCENARIO)?;
//! assert_eq!(cluster_params(scenario.solver(), Preset::Paper, 7).cycles, 2000);
//! assert_eq!(cluster_params(scenario.solver(), Preset::Improved, 7).cycles, 300);
//! assert_eq!(improve_params(&scenario).perturbations, 70);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use datamule_aco_cluster::ClusterParams;
use datamule_aco_cluster::iterated::Kick;
use datamule_aco_dynamic::{AlternativeParams, AlternativeSource, DynamicParams, Solver};

use datamule_format::{Preset, SolverSpec};

use crate::problem::node_count;
use crate::scenario::Scenario;

pub mod overrides;

/// Algorithm 2's parameters: the preset ([`ClusterParams::paper`] or
/// [`ClusterParams::improved`]), then the scenario's overrides, then `seed`.
pub fn cluster_params(solver: &SolverSpec, preset: Preset, seed: u64) -> ClusterParams {
    let params = match preset {
        Preset::Paper => ClusterParams::paper(),
        Preset::Improved => ClusterParams::improved(),
    };
    let params = overrides::apply_cluster_overrides(params, &solver.cluster);
    params.seed(seed)
}

/// Algorithm 5's parameters: the preset, then the scenario's overrides and field boundary, then
/// `seed`.
///
/// Both presets use `m = max(1, n'/4)` ants, `n'` the number of nodes of the field
/// (`n_prime`, [`node_count`]). The paper preset is [`DynamicParams::paper`] (always the
/// colony, 50 cycles); the improved preset solves small instances exactly
/// ([`Solver::Auto`]), improves the colony's result by local search, and takes the alternatives
/// of both the tree and the visibility graph.
pub fn dynamic_params(
    scenario: &Scenario,
    preset: Preset,
    seed: u64,
    n_prime: usize,
) -> DynamicParams {
    let n_ants = (n_prime / 4).max(1);
    let params = match preset {
        Preset::Paper => DynamicParams::paper().n_ants(n_ants),
        Preset::Improved => {
            let base = DynamicParams::paper()
                .solver(Solver::Auto)
                .local_search(true);
            base.alternatives(base.alternatives.source(AlternativeSource::Both))
                .n_ants(n_ants)
        }
    };
    let params = overrides::apply_dynamic_overrides(params, &scenario.solver().dynamic);
    // The field's edge bounds every alternative (unless the scenario switches it off).
    let alternatives = params
        .alternatives
        .boundary(scenario.field().boundary_rect());
    params.alternatives(alternatives).seed(seed)
}

/// The improved preset's search parameters for `scenario`: [`ImproveParams::new`] times the
/// scenario's `solver.effort` (default 1).
pub fn improve_params(scenario: &Scenario) -> ImproveParams {
    ImproveParams::new().effort(scenario.solver().effort.unwrap_or(1))
}

/// The improved preset's leg alternatives on `scenario` for `k` agents: those of
/// [`dynamic_params`] (so the route timer's choices index the alternatives Algorithms 3-5
/// plan with), with the tree of blocking obstacles alone where [`uses_visibility`] says the
/// visibility graph costs too much.
pub fn improved_alternatives(
    scenario: &Scenario,
    seed: u64,
    k: usize,
    improve: &ImproveParams,
) -> AlternativeParams {
    let alternatives =
        dynamic_params(scenario, Preset::Improved, seed, node_count(scenario, k)).alternatives;
    if uses_visibility(scenario, improve) {
        alternatives
    } else {
        alternatives.source(AlternativeSource::Tree)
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

/// Delays for speed (the improved preset): at most this many delays are added per robot.
pub const TUNE_ROUNDS: usize = 3;

/// Delays for speed: the latest this many circles are tried for one more waiting loop, and
/// their legs for a jog.
pub const TUNE_CIRCLES: usize = 2;

/// Delays for speed: the jog lengths tried on a leg are every multiple of this, metres, up to
/// the longest jog.
pub const JOG_STEP: f64 = 0.25;

/// Perturbation rounds of the improved search run in parallel at a time (fixed, whatever the
/// thread count, so the plan does not depend on it).
pub const ROUND_BATCH: usize = 2;

/// The kick of perturbation round `round`: the rounds alternate between the larger kick and
/// the segment move alone ([`Kick`]; why: `docs/benchmarks.md`, issue 14).
pub fn kick(round: usize) -> Kick {
    if round.is_multiple_of(2) {
        Kick::SegmentAndSwap
    } else {
        Kick::Segment
    }
}

/// Parameters of the improvement.
///
/// # Examples
/// ```
/// use datamule::preset::ImproveParams;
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
    /// 200): beyond, its cost grows too fast with `n` (`docs/benchmarks.md`, § Scale).
    pub colony_search_limit: usize,
    /// The visibility graph's alternatives are used only while `n · h²` (sensor nodes times
    /// the square of the number of safety hulls) is at most this (default 20 000, the paper's
    /// field is 40 · 15² = 9 000): the graph costs `O(h²)` hull tangents per leg, so larger
    /// fields enumerate legs with the paper's tree of blocking obstacles only.
    pub visibility_budget: usize,
    /// Weight `w` of the route's top-priority completion time in the local search's route cost
    /// `t_full + D/v + w · t_top` (default 0: the reference's cap on `t_top` guards the
    /// top-priority time).
    pub priority_weight: f64,
    /// Also start the local search from Algorithm 2 (improved colony) on the Euclidean matrix
    /// and keep the better start (default `true`; only up to
    /// [`ImproveParams::colony_search_limit`] nodes).
    pub euclidean_start: bool,
    /// Rounds of the iterated local search: perturb the best routes, search again, keep the
    /// better (default 70). With the screen the rounds, not the stay budget, usually end the
    /// search.
    pub perturbations: usize,
    /// The paper preset's plan is computed as the reference only while its Algorithm 2
    /// work (cycles × teams × sensor nodes × candidates) is at most this (default 2·10^9,
    /// about 10 s: up to about 200 sensor nodes with the paper's parameters); beyond, the
    /// improved preset runs without the never-worse guarantee.
    pub reference_work_limit: f64,
    /// How many of the search's best distinct teams are always planned (default 2): the
    /// planner plans and separates each and keeps the best separated plan that is at least as
    /// good as the paper preset's plan, since the search's cap acts on the timer's unseparated
    /// times (without a reference, the best team only); see
    /// [`ImproveParams::finalists_when_delayed`].
    pub finalists: usize,
    /// How many of the search's teams are planned when the first [`ImproveParams::finalists`]
    /// leave room (default 8): when separation delays the chosen plan's finish, or none is as
    /// good as the reference, the search's next teams up to this many are planned and
    /// separated too, and the best of all is kept.
    pub finalists_when_delayed: usize,
    /// The screen of the local search, in loops of the robot's tightest circle (`2π/u_M`
    /// seconds each; default 1.5, 9.4 s for the paper's robot): a move is timed only if, by
    /// the matrix's estimate (`plan::improved::cost_matrix`), the routes it changes come within
    /// this much of what the move must beat ([`datamule_aco_cluster::Screen`]); the last search,
    /// from the best team, has none. A phase can shift a stay by about a loop, so the estimate
    /// errs by that much. Infinite: no screen.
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
    /// use datamule::preset::ImproveParams;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::cluster_problem;
    use crate::{PAPER_SCENARIO, Scenario, ScenarioFile};
    use datamule_aco_cluster::{PriorityModel, cluster_nodes};

    /// The mean relative position (0 = first, 1 = last) of the priority-1 nodes of
    /// `scenario_file` in Algorithm 2's routes, over `k = 2..=4` and seeds 0 and 1.
    fn mean_urgent_position(
        scenario_file: &ScenarioFile,
        urgent: &[bool],
        model: PriorityModel,
    ) -> f64 {
        let scenario = Scenario::from_file_model(scenario_file.clone()).unwrap();
        let mut positions = Vec::new();
        for k in 2..=4 {
            let problem = cluster_problem(&scenario, k).unwrap();
            for seed in 0..2 {
                let params =
                    cluster_params(scenario.solver(), Preset::Paper, seed).priority_model(model);
                for route in cluster_nodes(&problem, &params).unwrap().routes {
                    let sensors = &route.nodes[1..route.nodes.len() - 1];
                    let last = (sensors.len().max(2) - 1) as f64;
                    for (index, node) in sensors.iter().enumerate() {
                        if urgent[node - k] {
                            positions.push(index as f64 / last);
                        }
                    }
                }
            }
        }
        positions.iter().sum::<f64>() / positions.len() as f64
    }

    /// Issue 12: under the paper preset's default reading priorities pull the priority-1 nodes
    /// forward, against both the literal reading and the same field with equal priorities.
    #[test]
    fn weighted_priorities_put_urgent_nodes_earlier_issue_12() {
        let field = ScenarioFile::from_ron_str(PAPER_SCENARIO, "paper.ron").unwrap();
        let urgent: Vec<bool> = field.sensors.iter().map(|s| s.priority == 1).collect();
        let mut equal = field.clone();
        equal.sensors.iter_mut().for_each(|s| s.priority = 1);
        let weighted = mean_urgent_position(&field, &urgent, PriorityModel::Weighted);
        let literal = mean_urgent_position(&field, &urgent, PriorityModel::Literal);
        let equal = mean_urgent_position(&equal, &urgent, PriorityModel::Weighted);
        assert!(
            weighted + 0.05 < literal,
            "weighted {weighted}, literal {literal}"
        );
        assert!(
            weighted + 0.05 < equal,
            "weighted {weighted}, equal {equal}"
        );
    }
}
