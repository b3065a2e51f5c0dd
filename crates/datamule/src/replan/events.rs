//! What happened by the replan time: the input of [`super::replan`].

use datamule_format::{NodeRead, SensorSpec};

/// What happened by the replan time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Events {
    /// The replan time `T`, seconds on the mission clock.
    pub at: f64,
    /// Robots (0-based agent indices) that stop at `T`.
    pub lost: Vec<usize>,
    /// Robots (0-based) behind their timetable at `T`, with by how many seconds.
    pub late: Vec<(usize, f64)>,
    /// Sensor nodes found by `T` (`initial_angle` at mission time 0).
    pub added: Vec<SensorSpec>,
    /// Ids of sensor nodes no longer to read.
    pub removed: Vec<String>,
    /// What the robots' logs say they read by `at` (a status file's entries): each overrides
    /// the timetable for its node and robot.
    pub status: Vec<NodeRead>,
}

impl Events {
    /// Nothing happened yet, at time `at`.
    pub fn at(at: f64) -> Self {
        Events {
            at,
            ..Events::default()
        }
    }

    /// Robot `agent` (0-based) is lost at the replan time.
    pub fn lose(mut self, agent: usize) -> Self {
        self.lost.push(agent);
        self
    }

    /// Robot `agent` (0-based) is `seconds` behind its timetable.
    pub fn late(mut self, agent: usize, seconds: f64) -> Self {
        self.late.push((agent, seconds));
        self
    }
}
