//! The simulator's parameters: how many runs, the errors drawn per run, the policy the robots
//! follow and the seed.

use serde::{Deserialize, Serialize};

/// The number of runs of `datamule simulate` without `--runs`.
pub const DEFAULT_RUNS: usize = 200;

/// How a robot reacts when reality departs from its plan (docs/model.md, "Execution model and
/// the simulator").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Policy {
    /// Drive the segments as planned at the true speed, no correction: a download not complete
    /// when its stay ends is short.
    Open,
    /// Stay on a visit (or start) circle for whole extra loops until the download is complete,
    /// then go on; everything after shifts later.
    Reactive,
    /// Know the own delay and speed and use the plan's time buffers
    /// (`VisitRecord::buffer`) on the travel into each visit to be back on the timetable;
    /// without buffers the same as [`Policy::Open`].
    Resync,
}

impl Policy {
    /// The policy's name as the command line and the JSON write it.
    pub fn name(self) -> &'static str {
        match self {
            Policy::Open => "open",
            Policy::Reactive => "reactive",
            Policy::Resync => "resync",
        }
    }
}

/// What to simulate: `runs` runs, each drawing its own errors from `seed`.
///
/// # Examples
/// ```
/// use datamule_simulate::{Policy, SimulationParams};
/// let params = SimulationParams::new(100).start_delay(1.0).speed_error(0.01).seed(7);
/// assert_eq!((params.runs, params.policy, params.node_speed_error), (100, Policy::Open, 0.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimulationParams {
    /// Number of runs, at least 1.
    pub runs: usize,
    /// Each robot starts late by a uniform draw in `[0, start_delay]` seconds (default 0).
    pub start_delay: f64,
    /// Each robot's true speed is `v·(1 + e)`, `e` uniform in `[−speed_error, +speed_error]`,
    /// a fraction (0.01 is 1 %; default 0; less than 1).
    pub speed_error: f64,
    /// Each node's true speed is `v·(1 + e_n)`, drawn likewise (default 0; less than 1).
    pub node_speed_error: f64,
    /// What the robots do about it (default [`Policy::Open`]).
    pub policy: Policy,
    /// The seed of the one random number generator of a simulation (default 0).
    pub seed: u64,
    /// A robot that breaks down: `(agent, t)`, the agent's 0-based index in the plan and the
    /// time it stops. Unless its upload was complete by then, its data is lost and it leaves the
    /// mission (no mission time, no separation after it; default none).
    pub failure: Option<(usize, f64)>,
}

impl SimulationParams {
    /// `runs` runs with no errors, the open policy and seed 0.
    pub fn new(runs: usize) -> Self {
        SimulationParams {
            runs,
            start_delay: 0.0,
            speed_error: 0.0,
            node_speed_error: 0.0,
            policy: Policy::Open,
            seed: 0,
            failure: None,
        }
    }

    /// Sets the robot that breaks down (0-based agent index) and when (default none).
    pub fn failure(mut self, agent: usize, at: f64) -> Self {
        self.failure = Some((agent, at));
        self
    }

    /// Sets the largest start delay, seconds (default 0).
    pub fn start_delay(mut self, seconds: f64) -> Self {
        self.start_delay = seconds;
        self
    }

    /// Sets the robots' relative speed error, a fraction (default 0).
    pub fn speed_error(mut self, fraction: f64) -> Self {
        self.speed_error = fraction;
        self
    }

    /// Sets the nodes' relative speed error, a fraction (default 0).
    pub fn node_speed_error(mut self, fraction: f64) -> Self {
        self.node_speed_error = fraction;
        self
    }

    /// Sets the policy (default [`Policy::Open`]).
    pub fn policy(mut self, policy: Policy) -> Self {
        self.policy = policy;
        self
    }

    /// Sets the seed (default 0).
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}
