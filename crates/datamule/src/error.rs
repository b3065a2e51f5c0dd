//! The facade's error: why a plan could not be made.

use datamule_aco_cluster::ClusterError;
use datamule_aco_dynamic::DynamicError;

/// An error's message followed by each cause's, joined by `: ` (`outer: inner: ...`).
///
/// # Examples
/// ```
/// let error = datamule::Scenario::from_ron_str("(").unwrap_err();
/// assert!(datamule::error::error_chain(&error).starts_with(&error.to_string()));
/// ```
pub fn error_chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut source = error.source();
    while let Some(cause) = source {
        text.push_str(": ");
        text.push_str(&cause.to_string());
        source = cause.source();
    }
    text
}

/// Why a plan could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// `k = 0`: plan with at least one agent.
    #[error("k = 0: plan with at least one agent")]
    NoAgents,
    /// The scenario lists fewer start nodes than agents requested: add start nodes or use fewer
    /// agents.
    #[error("{k} agents requested but the scenario lists only {starts} start nodes")]
    NotEnoughStarts {
        /// Agents requested.
        k: usize,
        /// Start nodes listed.
        starts: usize,
    },
    /// More agents than sensor nodes: every agent needs a node to read.
    #[error("{k} agents requested but the scenario has only {sensors} sensor nodes")]
    TooManyAgents {
        /// Agents requested.
        k: usize,
        /// Sensor nodes listed.
        sensors: usize,
    },
    /// Algorithm 2's `n' × n'` tables (distances, heuristic, pheromone, the improved preset's
    /// obstacle-aware matrix) would need more memory than [`crate::plan::MATRIX_MEMORY_LIMIT`]:
    /// plan fewer sensor nodes at once (split the field).
    #[error(
        "{sensors} sensor nodes: with {k} start nodes and {ends} end nodes algorithm 2 holds \
         {nodes} × {nodes} tables needing about {bytes_gb:.1} GB, more than the limit of \
         {limit_gb:.1} GB ({max_nodes} nodes); plan at most {max_sensors} sensor nodes at once \
         (split the field into parts)",
        bytes_gb = *bytes / 1e9,
        limit_gb = *limit / 1e9,
    )]
    TooManyNodes {
        /// Sensor nodes in the scenario.
        sensors: usize,
        /// Agents (start nodes) of the run.
        k: usize,
        /// End nodes in the scenario.
        ends: usize,
        /// `n'`: start, sensor and end nodes of the clustering's indexing.
        nodes: usize,
        /// The estimated bytes ([`crate::plan::MATRIX_BYTES_PER_ENTRY`] · `n'²`).
        bytes: f64,
        /// [`crate::plan::MATRIX_MEMORY_LIMIT`].
        limit: f64,
        /// The largest `n'` within the limit.
        max_nodes: usize,
        /// The most sensor nodes within the limit with these start and end nodes.
        max_sensors: usize,
    },
    /// Algorithm 2 would run far too long with these parameters (the paper's `m = n'/2` teams
    /// and 20 % candidate lists grow as `n³` per cycle): lower `solver.cluster.cycles`,
    /// `solver.cluster.teams` or `solver.cluster.candidate_fraction`.
    #[error(
        "{sensors} sensor nodes: algorithm 2 would evaluate about {work:.1e} candidates \
         (limit {limit:.0e}); lower solver.cluster.cycles, solver.cluster.teams or \
         solver.cluster.candidate_fraction"
    )]
    TooLarge {
        /// Sensor nodes in the scenario.
        sensors: usize,
        /// Estimated candidate evaluations: cycles × teams × n × candidate-list size.
        work: f64,
        /// [`crate::plan::CLUSTER_WORK_LIMIT`].
        limit: f64,
    },
    /// The exact optimum ([`crate::bounds::exact::exact_optimum`]) is exhaustive and refuses fields
    /// beyond its limits: use at most `max_sensors` sensor nodes and `max_agents` agents.
    #[error(
        "the exact optimum takes at most {max_sensors} sensor nodes and {max_agents} agents, \
         not {sensors} and {k}"
    )]
    TooLargeForExact {
        /// Sensor nodes in the scenario.
        sensors: usize,
        /// Agents requested.
        k: usize,
        /// [`crate::bounds::exact::MAX_EXACT_SENSORS`].
        max_sensors: usize,
        /// [`crate::bounds::exact::MAX_EXACT_AGENTS`].
        max_agents: usize,
    },
    /// Algorithm 2 failed (bad parameters).
    #[error("clustering (algorithm 2) failed")]
    Cluster(#[source] ClusterError),
    /// Algorithms 3-5 failed for one agent's sequence (a leg that cannot be driven, a node out
    /// of range): change the scenario near the nodes named.
    #[error("planning the sub-path of agent {} (start `{start}`) failed", agent + 1)]
    SubPath {
        /// The agent index (0-based).
        agent: usize,
        /// Its start node.
        start: String,
        /// The planner's error.
        #[source]
        source: DynamicError,
    },
    /// One agent's choice among its alternatives would exceed the work limit
    /// (`DynamicError::WorkLimit`): `advice` names the scenario fields that change it.
    #[error("agent {number} (start `{start}`): {cause}; {advice}", number = agent + 1)]
    SearchTooLarge {
        /// The agent index (0-based; the message counts from 1).
        agent: usize,
        /// Its start node.
        start: String,
        /// The planner's [`DynamicError::WorkLimit`] (in the message, so not a `source`).
        cause: DynamicError,
        /// Which scenario fields to change.
        advice: &'static str,
    },
    /// An agent's legs leave no room for the time buffers its tolerances need (issue 29):
    /// lower `robot.start_delay_tolerance` or `robot.speed_tolerance` (the `plan` flags
    /// `--start-delay-tolerance`, `--speed-tolerance`).
    #[error(
        "agent {number}: no time buffer fits: {source}; lower robot.start_delay_tolerance or robot.speed_tolerance (plan --start-delay-tolerance, --speed-tolerance)",
        number = agent + 1
    )]
    TimeBuffer {
        /// The agent (0-based; the message counts from 1).
        agent: usize,
        /// The leg without room.
        source: DynamicError,
    },
    /// Under the timing tolerances no waiting loops or jogs keep two robots apart once each
    /// may be off its timetable by what the tolerances allow (docs/model.md, Time buffers,
    /// separation rule): lower the tolerances, move the start nodes apart, or lower the
    /// separation.
    #[error(
        "{}",
        match .0 {
            datamule_team::SeparationError::Unresolved { first, second, time, position, separation, .. } => format!(
                "agents {} and {} cannot be kept {separation} m apart when each may be as far off its timetable as the tolerances allow (at t = {time:.2} s near ({:.2}, {:.2})); lower robot.start_delay_tolerance or robot.speed_tolerance (plan --start-delay-tolerance, --speed-tolerance), move their start nodes apart or lower robot.min_separation",
                first + 1, second + 1, position.x, position.y
            ),
        }
    )]
    SeparationUnderTolerances(datamule_team::SeparationError),
    /// No waiting loops keep two robots `robot.min_separation` apart: move their start nodes,
    /// give the shared end node a radius other than the circles before it, or lower the
    /// separation.
    #[error(transparent)]
    Separation(datamule_team::SeparationError),
    /// Re-timing a sub-path with the waiting loops the separation chose failed (a bug: the
    /// resolver drove exactly that timing).
    #[error("re-timing a sub-path with its waiting loops failed")]
    Retime {
        /// The planner's error.
        #[source]
        source: DynamicError,
    },
}
