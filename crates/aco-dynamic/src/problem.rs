//! The input of one sub-path: a visiting sequence of moving nodes (Algorithm 3's Σ).

use datamule_geometry::DirectedCircle;
use datamule_timing::NodeMotion;
use datamule_transmission::RateModel;
use serde::{Deserialize, Serialize};

/// The start node: the robot is on `circle` at polar angle `start_angle` at `t = 0`; the node
/// moves on the same circle at the robot's speed from `node_angle` (Assumption 1) and holds
/// `data_bytes` for the robot to read before it leaves (one function, the walk's start stay,
/// times it for every planner).
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::StartStop;
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use glam::DVec2;
/// let circle = DirectedCircle::new(DVec2::ZERO, 5.0, Rotation::Clockwise)?;
/// let beside = StartStop::new("S1", circle, 1.0);
/// assert_eq!((beside.node_angle, beside.data_bytes), (1.0, 0.0));
/// let reading = beside.with_node(2.0, 1e5);
/// assert_eq!((reading.start_angle, reading.node_angle, reading.data_bytes), (1.0, 2.0, 1e5));
/// # Ok::<(), datamule_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartStop {
    /// The node id used in reports and error messages.
    pub id: String,
    /// The start circle, travelled in its rotation.
    pub circle: DirectedCircle,
    /// Where the robot is at `t = 0`, polar angle in radians.
    pub start_angle: f64,
    /// Where the start node is at `t = 0`, polar angle in radians.
    pub node_angle: f64,
    /// The data to read at the start node, bytes, finite and `>= 0`.
    pub data_bytes: f64,
}

impl StartStop {
    /// A start node beside the robot (at `start_angle`) with nothing to read.
    pub fn new(id: impl Into<String>, circle: DirectedCircle, start_angle: f64) -> Self {
        Self {
            id: id.into(),
            circle,
            start_angle,
            node_angle: start_angle,
            data_bytes: 0.0,
        }
    }

    /// The same start with the node at `node_angle` at `t = 0`, holding `data_bytes`.
    pub fn with_node(mut self, node_angle: f64, data_bytes: f64) -> Self {
        self.node_angle = node_angle;
        self.data_bytes = data_bytes;
        self
    }
}

/// A sensor node to read: its motion on its data collection circle and the data it holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorStop {
    /// The node id used in reports and error messages.
    pub id: String,
    /// The node's circle, initial angle and speed (the robot's speed, Assumption 1).
    pub motion: NodeMotion,
    /// The data `g_i` to download, bytes, finite and `>= 0`.
    pub data_bytes: f64,
}

/// The end node, which receives everything the robot collected; it moves on its circle too.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EndStop {
    /// The node id used in reports and error messages.
    pub id: String,
    /// The end node's circle, initial angle and speed.
    pub motion: NodeMotion,
}

/// One sub-permutation `(Start, n_1, ..., n_q, End)` with everything its timing needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubPathProblem {
    /// The robot's speed `v`, m/s.
    pub speed: f64,
    /// The staircase rate model (its `r_min` is the robot's minimum turning radius).
    pub rates: RateModel,
    /// Where the robot starts.
    pub start: StartStop,
    /// The sensor nodes in visiting order (may be empty).
    pub stops: Vec<SensorStop>,
    /// Where the robot uploads.
    pub end: EndStop,
    /// Whole waiting loops before leaving each circle: index 0 the start circle, `i` the
    /// `i`-th sensor node (1-based in visiting order); missing entries are 0. A loop delays
    /// everything after it by the circle's period and shifts the phase at every later node.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub waits: Vec<u32>,
}

impl SubPathProblem {
    /// A problem from its parts (validated by [`crate::plan_sub_path`]).
    pub fn new(
        speed: f64,
        rates: RateModel,
        start: StartStop,
        stops: Vec<SensorStop>,
        end: EndStop,
    ) -> Self {
        Self {
            speed,
            rates,
            start,
            stops,
            end,
            waits: Vec::new(),
        }
    }

    /// The same problem with `waits` waiting loops per circle (see [`SubPathProblem::waits`]).
    pub fn with_waits(mut self, waits: Vec<u32>) -> Self {
        self.waits = waits;
        self
    }

    /// The waiting loops before leaving circle `circle` (0 the start, `i` the `i`-th sensor).
    pub fn waits_at(&self, circle: usize) -> u32 {
        self.waits.get(circle).copied().unwrap_or(0)
    }

    /// The node ids in visiting order: start, sensors, end.
    pub fn ids(&self) -> Vec<&str> {
        let mut ids = Vec::with_capacity(self.stops.len() + 2);
        ids.push(self.start.id.as_str());
        ids.extend(self.stops.iter().map(|stop| stop.id.as_str()));
        ids.push(self.end.id.as_str());
        ids
    }

    /// The circles in visiting order: start, sensors, end.
    pub fn circles(&self) -> Vec<DirectedCircle> {
        let mut circles = Vec::with_capacity(self.stops.len() + 2);
        circles.push(self.start.circle);
        circles.extend(self.stops.iter().map(|stop| *stop.motion.circle()));
        circles.push(*self.end.motion.circle());
        circles
    }

    /// Σ g_i, the bytes uploaded at the end node: the start node's data, then every sensor's.
    pub fn total_data(&self) -> f64 {
        self.stops
            .iter()
            .fold(self.start.data_bytes, |total, stop| total + stop.data_bytes)
    }
}
