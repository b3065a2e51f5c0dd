//! What every step of one plan call reads, built once per call ([`PlanContext::new`]) and passed
//! down: the scenario, `k`, the seed, the preset's parameters and the algorithms' inputs.

use datamule_aco_cluster::{ClusterParams, ClusterProblem};
use datamule_aco_dynamic::{DynamicParams, TeamProblem};
use datamule_format::Preset;

use crate::error::PlanError;
use crate::plan::options::PlanOptions;
use crate::plan::work::check_matrix_memory;
use crate::preset::{ImproveParams, cluster_params, dynamic_params, improve_params};
use crate::problem::{check_counts, cluster_problem, node_count, team_problem};
use crate::scenario::Scenario;

/// One plan call's inputs: built once, read by the paper preset, the improved preset and the
/// per-agent planning alike.
pub(crate) struct PlanContext<'a> {
    /// The validated scenario.
    pub scenario: &'a Scenario,
    /// The number of agents; the scenario's first `k` start nodes.
    pub k: usize,
    /// The seed of both colonies.
    pub seed: u64,
    /// Whether the improved preset may delay a robot to make it finish sooner.
    pub delays_for_speed: bool,
    /// `n'`: the nodes of the clustering's indexing ([`node_count`]).
    pub n_prime: usize,
    /// Algorithm 2's problem on the Euclidean distances between circle centres.
    pub euclidean: ClusterProblem,
    /// Every node's circle, motion and data, and the hulls: each route's sub-path problem is
    /// cut from it.
    pub team: TeamProblem<'a>,
    /// The improved preset's search parameters ([`improve_params`]).
    pub improve: ImproveParams,
}

impl<'a> PlanContext<'a> {
    /// The context of planning `options.k` agents on `scenario`.
    ///
    /// # Errors
    /// [`PlanError::NoAgents`], [`PlanError::NotEnoughStarts`], [`PlanError::TooManyAgents`],
    /// [`PlanError::Cluster`].
    pub fn new(scenario: &'a Scenario, options: &PlanOptions) -> Result<Self, PlanError> {
        let k = options.k;
        check_counts(scenario, k)?;
        check_matrix_memory(k, scenario.sensors().len(), scenario.end_nodes().len())?;
        Ok(PlanContext {
            scenario,
            k,
            seed: options.seed,
            delays_for_speed: options.delays_for_speed,
            n_prime: node_count(scenario, k),
            euclidean: cluster_problem(scenario, k)?,
            team: team_problem(scenario, k),
            improve: improve_params(scenario),
        })
    }

    /// Algorithm 2's parameters under `preset` ([`cluster_params`]), seeded with the plan's
    /// seed.
    pub fn cluster_params(&self, preset: Preset) -> ClusterParams {
        cluster_params(self.scenario.solver(), preset, self.seed)
    }

    /// Algorithms 3-5's parameters under `preset` for agent `agent` (0-based), seeded with
    /// `seed + 1 + agent` ([`dynamic_params`]).
    pub fn dynamic_params(&self, preset: Preset, agent: usize) -> DynamicParams {
        let seed = self.seed.wrapping_add(1 + agent as u64);
        dynamic_params(self.scenario, preset, seed, self.n_prime)
    }
}
