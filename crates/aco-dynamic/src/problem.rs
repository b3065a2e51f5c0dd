//! The input of one sub-path: a visiting sequence of moving nodes (Algorithm 3's Σ).

use datamule_geometry::DirectedCircle;
use datamule_timing::{NodeMotion, StayTolerance};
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
    /// Data the robot already carries when it starts here, bytes (0 but for a robot replanned
    /// mid-mission): uploaded at the end node with the rest, never read here.
    pub carried_bytes: f64,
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
            carried_bytes: 0.0,
        }
    }

    /// The same start with the node at `node_angle` at `t = 0`, holding `data_bytes`.
    pub fn with_node(mut self, node_angle: f64, data_bytes: f64) -> Self {
        self.node_angle = node_angle;
        self.data_bytes = data_bytes;
        self
    }

    /// The same start with the robot carrying `carried_bytes` already (a replanned robot).
    pub fn carrying(mut self, carried_bytes: f64) -> Self {
        self.carried_bytes = carried_bytes;
        self
    }

    /// The bytes this start puts into the upload: the start node's data and what the robot
    /// carries (`data_bytes + carried_bytes`).
    pub fn upload_bytes(&self) -> f64 {
        self.data_bytes + self.carried_bytes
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
    /// The timing errors every stay must survive (default none: the paper's exact timing).
    #[serde(default, skip_serializing_if = "StayTolerances::is_exact")]
    pub tolerances: StayTolerances,
    /// Seconds of arrival error per circle on top of `tolerances.visit.arrival`, indexed as
    /// `waits` (missing entries are 0): what a leg too short for its whole time buffer leaves
    /// uncorrected (`docs/model.md`, Time buffers).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub arrival_slack: Vec<f64>,
    /// When set, every leg is timed with the S-jog its time buffer will need
    /// ([`BufferEstimate`]), so that the colonies choose among alternatives as they will be
    /// driven; `None` (the default) times the legs' own geometry.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub buffer_estimate: Option<BufferEstimate>,
}

/// The time buffers a plan will carry (`docs/model.md`, Time buffers), as the colonies
/// estimate them: each leg lengthened by the jog that covers the start delay (first leg) and
/// what the speed error builds up since the last arrival.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BufferEstimate {
    /// The start delay tolerance, seconds.
    pub start_delay: f64,
    /// The speed tolerance, a fraction.
    pub speed: f64,
}

impl BufferEstimate {
    /// The travel time of a leg of `length` metres at `speed` after a stay of `dwell`
    /// seconds (the first leg after the start stay when `first`), with its buffer's jog `J`:
    /// `J = v (1 + E) (D·[first] + (dwell + (length + J)/v) E / (1 − E))`, solved for `J`.
    ///
    /// ```
    /// use datamule_aco_dynamic::BufferEstimate;
    /// let none = BufferEstimate { start_delay: 0.0, speed: 0.0 };
    /// assert_eq!(none.travel_time(true, 10.0, 40.0, 4.0), 10.0);
    /// // 1 s of start delay: a jog of v (1 + E) s at least.
    /// let late = BufferEstimate { start_delay: 1.0, speed: 0.0 };
    /// assert_eq!(late.travel_time(true, 10.0, 40.0, 4.0), 11.0);
    /// assert_eq!(late.travel_time(false, 10.0, 40.0, 4.0), 10.0);
    /// ```
    pub fn travel_time(&self, first: bool, dwell: f64, length: f64, speed: f64) -> f64 {
        let e = self.speed;
        let growth = (1.0 + e) * e / (1.0 - e);
        let delay = if first { self.start_delay } else { 0.0 };
        let jog =
            speed * (1.0 + e) * (delay + (dwell + length / speed) * e / (1.0 - e)) / (1.0 - growth);
        (length + jog) / speed
    }
}

/// The travel time of a leg of `length` metres at `speed` after a stay of `dwell` seconds:
/// with its buffer's jog under `estimate` ([`BufferEstimate::travel_time`]), `length / speed`
/// without.
pub(crate) fn travel_time(
    estimate: Option<BufferEstimate>,
    first: bool,
    dwell: f64,
    length: f64,
    speed: f64,
) -> f64 {
    match estimate {
        None => length / speed,
        Some(estimate) => estimate.travel_time(first, dwell, length, speed),
    }
}

/// The timing errors the stays of a plan must survive (issue 29; `docs/model.md`, Time
/// buffers): the start stay's arrival error is the start delay tolerance, every other stay's
/// the residual; the speed error is the same everywhere.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StayTolerances {
    /// The start stay's.
    pub start: StayTolerance,
    /// Every sensor visit's and the upload's.
    pub visit: StayTolerance,
}

impl StayTolerances {
    /// No timing error (the default).
    pub const EXACT: StayTolerances = StayTolerances {
        start: StayTolerance::EXACT,
        visit: StayTolerance::EXACT,
    };

    /// The stays' tolerances of robots that start up to `start_delay` seconds late, drive up to
    /// `speed` (a fraction) off their planned speed and join each circle within `residual`
    /// seconds of their timetable.
    ///
    /// ```
    /// use datamule_aco_dynamic::StayTolerances;
    /// let tolerances = StayTolerances::new(1.0, 0.01, 0.1);
    /// assert_eq!((tolerances.start.arrival, tolerances.visit.arrival), (1.0, 0.1));
    /// assert!(StayTolerances::new(0.0, 0.0, 0.0).is_exact());
    /// ```
    pub fn new(start_delay: f64, speed: f64, residual: f64) -> Self {
        StayTolerances {
            start: StayTolerance {
                arrival: start_delay,
                speed,
            },
            visit: StayTolerance {
                arrival: residual,
                speed,
            },
        }
    }

    /// Whether no stay has any tolerance.
    pub fn is_exact(&self) -> bool {
        self.start.is_exact() && self.visit.is_exact()
    }

    /// The buffers these tolerances need, `None` when neither a start delay nor a speed error
    /// is tolerated (the residual alone needs none).
    pub fn buffer_estimate(&self) -> Option<BufferEstimate> {
        (self.start.arrival > 0.0 || self.visit.speed > 0.0).then_some(BufferEstimate {
            start_delay: self.start.arrival,
            speed: self.visit.speed,
        })
    }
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
            tolerances: StayTolerances::EXACT,
            arrival_slack: Vec::new(),
            buffer_estimate: None,
        }
    }

    /// The same problem timed with (or, `None`, without) the buffers' jogs estimated (see
    /// [`SubPathProblem::buffer_estimate`]).
    pub fn with_buffer_estimate(mut self, estimate: Option<BufferEstimate>) -> Self {
        self.buffer_estimate = estimate;
        self
    }

    /// The same problem with stays that survive `tolerances`.
    pub fn with_tolerances(mut self, tolerances: StayTolerances) -> Self {
        self.tolerances = tolerances;
        self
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

    /// The same problem with `slack` seconds of extra arrival error per circle (see
    /// [`SubPathProblem::arrival_slack`]).
    pub fn with_arrival_slack(mut self, slack: Vec<f64>) -> Self {
        self.arrival_slack = slack;
        self
    }

    /// The tolerance of the stay on circle `circle` (0 the start, then the sensors in order,
    /// last the end).
    pub fn stay_tolerance(&self, circle: usize) -> StayTolerance {
        if circle == 0 {
            return self.tolerances.start;
        }
        let visit = self.tolerances.visit;
        StayTolerance {
            arrival: visit.arrival + self.arrival_slack.get(circle).copied().unwrap_or(0.0),
            speed: visit.speed,
        }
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

    /// Σ g_i, the bytes uploaded at the end node: the start node's data (with anything the
    /// robot carried from before a replan), then every sensor's.
    pub fn total_data(&self) -> f64 {
        self.stops
            .iter()
            .fold(self.start.upload_bytes(), |total, stop| {
                total + stop.data_bytes
            })
    }
}
