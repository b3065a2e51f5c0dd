//! Typed errors of the clustering colony, the route evaluator and the mTSP mode.

use thiserror::Error;

/// Everything that can be wrong with a clustering problem, its parameters or a given set of routes.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ClusterError {
    /// No agent: give at least one start node.
    #[error("need at least one agent (start node), got 0")]
    NoAgents,
    /// No end node: give at least one end node.
    #[error("need at least one end node, got 0")]
    NoEndNodes,
    /// Every agent must visit at least one sensor node: use at most as many agents as sensor nodes.
    #[error(
        "{agents} agents but only {sensors} sensor nodes; every agent needs at least one sensor node"
    )]
    TooManyAgents {
        /// Number of agents (start nodes).
        agents: usize,
        /// Number of sensor nodes.
        sensors: usize,
    },
    /// The distance matrix does not have n'×n' entries: give one row per node, starts, sensors, then ends.
    #[error("distance matrix needs {expected} entries ({nodes} nodes squared), got {got}")]
    MatrixSize {
        /// Number of nodes n'.
        nodes: usize,
        /// n'².
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// A distance is NaN, infinite or negative: fix the matrix entry.
    #[error(
        "distance from node {from} to node {to} is {value}; distances must be finite and non-negative"
    )]
    InvalidDistance {
        /// Row (from node).
        from: usize,
        /// Column (to node).
        to: usize,
        /// The offending value.
        value: f64,
    },
    /// A sensor node has priority 0: priorities are positive integers, 1 = most urgent.
    #[error("sensor node {sensor} has priority 0; priorities start at 1 (most urgent)")]
    ZeroPriority {
        /// Sensor index (0-based among the sensor nodes).
        sensor: usize,
    },
    /// A sensor node stores a NaN, infinite or negative amount of data: fix g_i.
    #[error("sensor node {sensor} stores {value} bytes; data must be finite and non-negative")]
    InvalidData {
        /// Sensor index (0-based among the sensor nodes).
        sensor: usize,
        /// The offending value.
        value: f64,
    },
    /// Speed v or base rate r1 is not a finite positive number.
    #[error("{name} must be finite and positive, got {value}")]
    InvalidRateOrSpeed {
        /// `"speed"` or `"base_rate"`.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A colony parameter is out of its range: see the field's documentation in `ClusterParams`.
    #[error("parameter {name} = {value} is out of range: {expected}")]
    InvalidParam {
        /// Field name in `ClusterParams`.
        name: &'static str,
        /// The offending value (as f64).
        value: f64,
        /// The accepted range in words.
        expected: &'static str,
    },
    /// `evaluate_routes` got a number of routes different from the number of agents.
    #[error("expected {expected} routes (one per agent), got {got}")]
    RouteCount {
        /// Number of agents.
        expected: usize,
        /// Routes given.
        got: usize,
    },
    /// A route does not begin at its agent's start node, or is shorter than Start, sensor, End.
    #[error(
        "route {agent} must be [start {agent}, sensor nodes..., end node] with at least one sensor node"
    )]
    RouteShape {
        /// Agent (route) index.
        agent: usize,
    },
    /// A route's last node is not an end node.
    #[error("route {agent} ends at node {node}, which is not an end node")]
    RouteEnd {
        /// Agent (route) index.
        agent: usize,
        /// The last node of the route.
        node: usize,
    },
    /// A route's interior holds a node that is not a sensor node (a start, an end or out of range).
    #[error("route {agent} visits node {node} in its interior, which is not a sensor node")]
    NotASensor {
        /// Agent (route) index.
        agent: usize,
        /// The offending node index.
        node: usize,
    },
    /// A sensor node is visited more than once.
    #[error("sensor node at index {node} is visited more than once")]
    SensorRepeated {
        /// Node index of the repeated sensor.
        node: usize,
    },
    /// A sensor node is visited by no route.
    #[error("sensor node at index {node} is visited by no route")]
    SensorMissing {
        /// Node index of the missing sensor.
        node: usize,
    },
}

/// Errors of the min-max mTSP mode.
#[derive(Debug, Error)]
pub enum MtspError {
    /// Bad salesman count: need 1 ≤ m ≤ number of cities − 1.
    #[error("{salesmen} salesmen for {cities} cities besides the depot; need 1..={cities}")]
    Salesmen {
        /// Requested salesmen.
        salesmen: usize,
        /// Cities besides the depot.
        cities: usize,
    },
    /// The clustering colony rejected the problem or the parameters.
    #[error(transparent)]
    Cluster(#[from] ClusterError),
}
