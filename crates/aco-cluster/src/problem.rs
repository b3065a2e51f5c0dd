//! The validated clustering problem: node layout, sensor data and priorities, and the distance matrix.
//!
//! # Node indexing
//!
//! A problem with `k` agents, `n` sensor nodes and `e` end nodes has `n' = k + n + e` nodes, indexed
//!
//! * `0 .. k`: the start nodes, `Start_l` = node `l` for agent `l`;
//! * `k .. k + n`: the sensor nodes, sensor `i` (0-based) = node `k + i`;
//! * `k + n .. n'`: the end nodes.
//!
//! The distance matrix is `n' × n'` in this order, row-major, `d[from * n' + to]`.

use serde::{Deserialize, Serialize};

use crate::error::ClusterError;
use crate::params::PriorityModel;

/// A dense `n × n` matrix of travel distances (any units, finite, non-negative; need not be symmetric
/// nor satisfy the triangle inequality).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DistanceMatrix {
    size: usize,
    data: Vec<f64>,
}

/// One sensor node: the data it stores and its priority.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorNode {
    /// Stored data g_i in bytes (finite, non-negative).
    pub data: f64,
    /// Priority P_i, a positive integer; 1 is the most urgent.
    pub priority: u32,
}

/// A validated clustering problem (see the module docs for the node indexing).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClusterProblem {
    n_agents: usize,
    sensors: Vec<SensorNode>,
    n_ends: usize,
    distances: DistanceMatrix,
    speed: f64,
    base_rate: f64,
    priority_term: bool,
    priority_model: PriorityModel,
}

impl DistanceMatrix {
    /// A matrix of `size × size` entries from row-major `data`.
    ///
    /// # Errors
    ///
    /// [`ClusterError::MatrixSize`] if `data.len() != size²`, [`ClusterError::InvalidDistance`] for a
    /// NaN, infinite or negative entry.
    pub fn new(size: usize, data: Vec<f64>) -> Result<Self, ClusterError> {
        let expected = size * size;
        if data.len() != expected {
            return Err(ClusterError::MatrixSize {
                nodes: size,
                expected,
                got: data.len(),
            });
        }
        if let Some(pos) = data.iter().position(|d| !d.is_finite() || *d < 0.0) {
            return Err(ClusterError::InvalidDistance {
                from: pos / size,
                to: pos % size,
                value: data[pos],
            });
        }
        Ok(Self { size, data })
    }

    /// The Euclidean (unrounded) distance matrix between `points`.
    ///
    /// # Errors
    ///
    /// [`ClusterError::InvalidDistance`] if a coordinate is not finite.
    pub fn from_points(points: &[[f64; 2]]) -> Result<Self, ClusterError> {
        let size = points.len();
        let mut data = Vec::with_capacity(size * size);
        for a in points {
            for b in points {
                data.push((a[0] - b[0]).hypot(a[1] - b[1]));
            }
        }
        Self::new(size, data)
    }

    /// Number of nodes (rows).
    pub fn size(&self) -> usize {
        self.size
    }

    /// Distance from node `from` to node `to`.
    ///
    /// # Panics
    ///
    /// If either index is `>= size()`.
    #[inline]
    pub fn get(&self, from: usize, to: usize) -> f64 {
        self.data[from * self.size + to]
    }

    /// The row-major entries.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// Whether `d(i, j) == d(j, i)` for every pair.
    pub fn is_symmetric(&self) -> bool {
        (0..self.size).all(|i| (0..i).all(|j| self.get(i, j) == self.get(j, i)))
    }
}

impl ClusterProblem {
    /// A validated problem.
    ///
    /// # Parameters
    ///
    /// * `n_agents`: k, the number of agents = start nodes (nodes `0..k`);
    /// * `sensors`: the n sensor nodes (nodes `k..k+n`);
    /// * `n_ends`: number of end nodes (nodes `k+n..n'`);
    /// * `distances`: the `n' × n'` matrix (Euclidean between circle centres, or any other);
    /// * `speed`: v in m/s and `base_rate`: r1 in bytes/s; the collection time of sensor i is counted
    ///   as the length `v·g_i/r1`.
    ///
    /// # Errors
    ///
    /// [`ClusterError::NoAgents`], [`ClusterError::NoEndNodes`], [`ClusterError::TooManyAgents`]
    /// (k > n), [`ClusterError::MatrixSize`], [`ClusterError::ZeroPriority`],
    /// [`ClusterError::InvalidData`], [`ClusterError::InvalidRateOrSpeed`].
    pub fn new(
        n_agents: usize,
        sensors: Vec<SensorNode>,
        n_ends: usize,
        distances: DistanceMatrix,
        speed: f64,
        base_rate: f64,
    ) -> Result<Self, ClusterError> {
        if n_agents == 0 {
            return Err(ClusterError::NoAgents);
        }
        if n_ends == 0 {
            return Err(ClusterError::NoEndNodes);
        }
        if n_agents > sensors.len() {
            return Err(ClusterError::TooManyAgents {
                agents: n_agents,
                sensors: sensors.len(),
            });
        }
        let nodes = n_agents + sensors.len() + n_ends;
        if distances.size() != nodes {
            return Err(ClusterError::MatrixSize {
                nodes,
                expected: nodes * nodes,
                got: distances.size() * distances.size(),
            });
        }
        for (sensor, node) in sensors.iter().enumerate() {
            if node.priority == 0 {
                return Err(ClusterError::ZeroPriority { sensor });
            }
            if !node.data.is_finite() || node.data < 0.0 {
                return Err(ClusterError::InvalidData {
                    sensor,
                    value: node.data,
                });
            }
        }
        for (name, value) in [("speed", speed), ("base_rate", base_rate)] {
            if !value.is_finite() || value <= 0.0 {
                return Err(ClusterError::InvalidRateOrSpeed { name, value });
            }
        }
        Ok(Self {
            n_agents,
            sensors,
            n_ends,
            distances,
            speed,
            base_rate,
            priority_term: true,
            priority_model: PriorityModel::Weighted,
        })
    }

    /// Drop (`false`) or keep (`true`, the default) the priority term D_s of Eq. (10), so that
    /// J_s = L_s. The min-max mTSP mode drops it: with equal priorities D_s is not zero but a
    /// route-dependent nuisance.
    pub fn with_priority_term(mut self, on: bool) -> Self {
        self.priority_term = on;
        self
    }

    /// How P^F enters the cost D_s (default [`PriorityModel::Weighted`]). The colony sets it
    /// from [`crate::ClusterParams::priority_model`].
    pub fn with_priority_model(mut self, model: PriorityModel) -> Self {
        self.priority_model = model;
        self
    }

    /// How P^F enters the cost D_s.
    pub fn priority_model(&self) -> PriorityModel {
        self.priority_model
    }

    /// k, the number of agents.
    pub fn n_agents(&self) -> usize {
        self.n_agents
    }

    /// n, the number of sensor nodes.
    pub fn n_sensors(&self) -> usize {
        self.sensors.len()
    }

    /// Number of end nodes.
    pub fn n_ends(&self) -> usize {
        self.n_ends
    }

    /// n' = k + n + number of end nodes.
    pub fn n_nodes(&self) -> usize {
        self.n_agents + self.sensors.len() + self.n_ends
    }

    /// The sensor nodes (sensor `i` is node `n_agents() + i`).
    pub fn sensors(&self) -> &[SensorNode] {
        &self.sensors
    }

    /// The distance matrix.
    pub fn distances(&self) -> &DistanceMatrix {
        &self.distances
    }

    /// Speed v.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Base transmission rate r1.
    pub fn base_rate(&self) -> f64 {
        self.base_rate
    }

    /// Whether the priority term D_s is part of the cost.
    pub fn priority_term(&self) -> bool {
        self.priority_term
    }

    /// Whether `node` is a start node.
    pub fn is_start(&self, node: usize) -> bool {
        node < self.n_agents
    }

    /// Whether `node` is a sensor node.
    pub fn is_sensor(&self, node: usize) -> bool {
        node >= self.n_agents && node < self.n_agents + self.sensors.len()
    }

    /// Whether `node` is an end node.
    pub fn is_end(&self, node: usize) -> bool {
        node >= self.n_agents + self.sensors.len() && node < self.n_nodes()
    }

    /// The node indices of the end nodes.
    pub fn end_nodes(&self) -> std::ops::Range<usize> {
        self.n_agents + self.sensors.len()..self.n_nodes()
    }

    /// The node indices of the sensor nodes.
    pub fn sensor_nodes(&self) -> std::ops::Range<usize> {
        self.n_agents..self.n_agents + self.sensors.len()
    }

    /// The collection term `v·g_i/r1` (a length) of `node`; 0 for start and end nodes.
    pub fn collection_length(&self, node: usize) -> f64 {
        if self.is_sensor(node) {
            self.speed * self.sensors[node - self.n_agents].data / self.base_rate
        } else {
            0.0
        }
    }
}
