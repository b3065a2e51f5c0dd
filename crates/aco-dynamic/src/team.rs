//! The input of a team's routes: every node of the field in one indexing (starts, sensors,
//! ends), from which each route's [`SubPathProblem`] is cut.

use std::ops::Range;

use datamule_geometry::DirectedCircle;
use datamule_transmission::RateModel;

use crate::{EndStop, SensorStop, SharedHulls, StartStop, StayTolerances, SubPathProblem};

/// A sensor node of a [`TeamProblem`]: the stop and its priority.
#[derive(Debug, Clone, PartialEq)]
pub struct TeamSensor {
    /// The node's motion and data.
    pub stop: SensorStop,
    /// Priority `P_i`, 1 the most urgent.
    pub priority: u32,
    /// The priority filter `P^F_i` of Eq. (12) that weights its arrival in the priority term.
    pub priority_weight: f64,
}

/// Every node a team can visit, in the route indexing: start `s` is node `s` (`0..k`), sensor
/// `i` is node `k + i`, end `e` is node `k + n + e`. Routes are `[start, sensors..., end]`.
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{EndStop, SharedHulls, StartStop, TeamProblem};
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use datamule_timing::NodeMotion;
/// use datamule_transmission::RateModel;
/// use glam::DVec2;
/// let circle = DirectedCircle::new(DVec2::ZERO, 5.0, Rotation::Clockwise)?;
/// let hulls = SharedHulls::new(Vec::new());
/// let team = TeamProblem {
///     speed: 4.0,
///     rates: RateModel::paper(4.0)?,
///     hulls: &hulls,
///     starts: vec![StartStop::new("s", circle, 0.0)],
///     sensors: Vec::new(),
///     ends: vec![EndStop { id: "e".into(), motion: NodeMotion::new(circle, 0.0, 4.0)? }],
///     tolerances: Default::default(),
/// };
/// assert_eq!((team.len(), team.ends()), (2, 1..2));
/// assert_eq!(team.sub_path(&[0, 1]).end.id, "e");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct TeamProblem<'a> {
    /// The robots' speed `v`, m/s.
    pub speed: f64,
    /// The staircase rate model.
    pub rates: RateModel,
    /// The safety hulls, indexed once.
    pub hulls: &'a SharedHulls,
    /// The start nodes, one per robot (`k` of them).
    pub starts: Vec<StartStop>,
    /// The sensor nodes.
    pub sensors: Vec<TeamSensor>,
    /// The end nodes.
    pub ends: Vec<EndStop>,
    /// The timing errors every stay must survive ([`StayTolerances::EXACT`]: none).
    pub tolerances: StayTolerances,
}

impl TeamProblem<'_> {
    /// The number of nodes, `k + n + ends`.
    pub fn len(&self) -> usize {
        self.starts.len() + self.sensors.len() + self.ends.len()
    }

    /// Whether there are no nodes at all.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether `node` is a start node.
    pub fn is_start(&self, node: usize) -> bool {
        node < self.starts.len()
    }

    /// Whether `node` is an end node (or beyond the last node).
    pub fn is_end(&self, node: usize) -> bool {
        node >= self.starts.len() + self.sensors.len()
    }

    /// The sensor index of `node`, if it is a sensor node.
    pub fn sensor(&self, node: usize) -> Option<usize> {
        let k = self.starts.len();
        (node >= k && node < k + self.sensors.len()).then(|| node - k)
    }

    /// The end index of `node`, if it is an end node.
    pub fn end(&self, node: usize) -> Option<usize> {
        let first = self.starts.len() + self.sensors.len();
        (node >= first && node < self.len()).then(|| node - first)
    }

    /// The end nodes' indices.
    pub fn ends(&self) -> Range<usize> {
        self.starts.len() + self.sensors.len()..self.len()
    }

    /// The circle of `node` (a start node's own circle, a sensor's or end's data collection
    /// circle).
    ///
    /// # Panics
    /// When `node >= self.len()`.
    pub fn circle(&self, node: usize) -> &DirectedCircle {
        if let Some(start) = self.starts.get(node) {
            &start.circle
        } else if let Some(index) = self.sensor(node) {
            self.sensors[index].stop.motion.circle()
        } else {
            self.ends[node - self.starts.len() - self.sensors.len()]
                .motion
                .circle()
        }
    }

    /// The most urgent priority among the sensors (`None` without sensors).
    pub fn top_priority(&self) -> Option<u32> {
        self.sensors.iter().map(|s| s.priority).min()
    }

    /// The sub-path problem of `route` (`[start, sensors..., end]`): the start node's circle
    /// and pose (the last start if `route[0]` is not one), the sensors in order (other nodes
    /// skipped), the end node (the first if the last node is not one).
    ///
    /// # Panics
    /// When the team has no start or no end node, or `route` is empty.
    pub fn sub_path(&self, route: &[usize]) -> SubPathProblem {
        let start = &self.starts[route[0].min(self.starts.len() - 1)];
        let stops = route[1..route.len() - 1]
            .iter()
            .filter_map(|&node| self.sensor(node))
            .map(|index| self.sensors[index].stop.clone())
            .collect();
        let end = &self.ends[self.end(route[route.len() - 1]).unwrap_or(0)];
        SubPathProblem::new(self.speed, self.rates, start.clone(), stops, end.clone())
            .with_tolerances(self.tolerances)
            .with_buffer_estimate(self.tolerances.buffer_estimate())
    }
}
