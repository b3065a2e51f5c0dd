//! Why a simulation could not run: a parameter out of range or a plan the simulator cannot
//! read, each naming the item (agents and segments 1-based, as people count them).

/// Why [`simulate`](crate::simulate) or [`run_once`](crate::run_once) refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// No runs were asked for: ask for at least one.
    #[error("the number of runs must be at least 1")]
    NoRuns,
    /// A parameter is not a number in its range: fix the argument.
    #[error("{name} is {value}, expected {expected}")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The run's drawn errors do not fit the plan (one per robot, one per node): draw them for
    /// this plan.
    #[error("{what}: {found} given, the plan needs {needed}")]
    NoiseCount {
        /// Which list.
        what: &'static str,
        /// How many were given.
        found: usize,
        /// How many the plan needs.
        needed: usize,
    },
    /// A number of the plan's scenario copy is not finite or out of range: regenerate the plan.
    #[error("scenario {item} is {value}, expected {expected}")]
    Scenario {
        /// Which value (`robot speed`, `node N3 radius`, ...).
        item: String,
        /// The value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The plan has no agents: there is nothing to simulate.
    #[error("the plan has no agents")]
    NoAgents,
    /// A plan names a node its scenario copy does not hold (as the role it is used in): the plan
    /// and its scenario do not belong together.
    #[error("agent {agent}: {role} node `{node}` is not in the plan's scenario")]
    UnknownNode {
        /// The agent, 1-based.
        agent: usize,
        /// `start`, `sensor` or `end`.
        role: &'static str,
        /// The id the plan names.
        node: String,
    },
    /// A segment has a number that is not finite, a negative duration or a non-positive radius:
    /// regenerate the plan.
    #[error("agent {agent} segment {segment}: {field} is {value}")]
    Segment {
        /// The agent, 1-based.
        agent: usize,
        /// The segment, 1-based.
        segment: usize,
        /// Which field.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A visit with data has no arc on its node's circle after the previous visit: the plan's
    /// segments and visits do not agree (`datamule verify` says more).
    #[error("agent {agent}: the visit to `{node}` is not driven on its circle")]
    VisitNotDriven {
        /// The agent, 1-based.
        agent: usize,
        /// The node id.
        node: String,
    },
    /// A time buffer is negative, not finite, or takes out more than the travel lasts: fix the
    /// buffer.
    #[error(
        "agent {agent}: the buffer on the travel into `{node}` has {field} {value} s, expected {expected}"
    )]
    Buffer {
        /// The agent, 1-based.
        agent: usize,
        /// The node id of the visit.
        node: String,
        /// `late` or `early`.
        field: &'static str,
        /// The value, seconds.
        value: f64,
        /// What it must be.
        expected: String,
    },
}
