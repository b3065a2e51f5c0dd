//! What a simulation reports: one [`RunResult`] per run and the [`SimulationSummary`] over
//! them (serde, the JSON of `datamule simulate --json`; indices 0-based).

use serde::{Deserialize, Serialize};

use crate::params::Policy;

/// One run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// The run's index, 0-based.
    pub run: usize,
    /// Each robot's start delay, seconds (robot `l` at index `l`, 0-based).
    pub start_delays: Vec<f64>,
    /// Each robot's speed error `e` (true speed `v·(1 + e)`), a fraction.
    pub speed_errors: Vec<f64>,
    /// When the last robot's upload completed, seconds.
    pub mission_time: f64,
    /// The fraction of all bytes (every sensor's and start node's data) uploaded.
    pub data_collected: f64,
    /// Whether every node's data was read and uploaded.
    pub all_data: bool,
    /// Sensor visits and start stays left with part of the data.
    pub visits_short: usize,
    /// The least distance between two robots while both were in the field, metres (`None`
    /// for one robot).
    pub min_separation: Option<f64>,
    /// Whether two robots came closer than `robot.min_separation`.
    pub separation_violated: bool,
    /// The largest `|arrival − planned arrival|` over every sensor visit and upload, seconds.
    pub max_arrival_offset: f64,
}

/// Mission times over the runs, seconds: nearest-rank percentiles (`p50` is the
/// `⌈0.5·runs⌉`-th smallest).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MissionTimes {
    /// The shortest.
    pub min: f64,
    /// The median.
    pub p50: f64,
    /// The 95th percentile.
    pub p95: f64,
    /// The longest.
    pub max: f64,
}

/// The summary of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationSummary {
    /// The policy simulated.
    pub policy: Policy,
    /// The largest start delay drawn, seconds.
    pub start_delay: f64,
    /// The robots' speed error bound, a fraction.
    pub speed_error: f64,
    /// The nodes' speed error bound, a fraction.
    pub node_speed_error: f64,
    /// The seed.
    pub seed: u64,
    /// Number of runs.
    pub runs: usize,
    /// Runs in which every node's data was read and uploaded.
    pub runs_all_data: usize,
    /// Sensor visits over all runs (the plan's visits times the runs).
    pub visits: usize,
    /// Visits (and start stays with data) left with part of the data, over all runs.
    pub visits_short: usize,
    /// The fraction of all bytes uploaded, over all runs.
    pub data_collected: f64,
    /// Runs in which two robots came closer than `robot.min_separation`.
    pub separation_violations: usize,
    /// The least distance between two robots over all runs, metres (within
    /// `separation_tolerance` above the true minimum; `None` for one robot).
    pub min_separation: Option<f64>,
    /// The scenario's `robot.min_separation`, metres.
    pub required_separation: f64,
    /// How far `min_separation` may lie above the true minimum, metres.
    pub separation_tolerance: f64,
    /// Mission times (the last robot's upload completion) over the runs.
    pub mission_time: MissionTimes,
    /// The plan's `metrics.full_time`, seconds.
    pub planned_full_time: f64,
    /// The largest `|arrival − planned arrival|` over all runs, visits and uploads, seconds.
    pub max_arrival_offset: f64,
    /// The arrival residual the plan assumes (`timing.residual`), seconds, if it records one.
    pub residual: Option<f64>,
    /// Runs with an arrival further than `residual` from its planned time (only with a
    /// residual).
    pub runs_outside_residual: Option<usize>,
}

/// A simulation: its summary and every run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Simulation {
    /// Over all runs.
    pub summary: SimulationSummary,
    /// Each run, in order.
    pub runs: Vec<RunResult>,
}

impl Simulation {
    /// The summary as pretty JSON ending with a newline (deterministic).
    pub fn summary_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(&self.summary).unwrap_or_default();
        text.push('\n');
        text
    }
}

/// The nearest-rank `p` percentile of `sorted` (ascending, not empty).
pub(crate) fn percentile(sorted: &[f64], p: f64) -> f64 {
    let rank = (p * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let sorted: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(percentile(&sorted, 0.5), 10.0);
        assert_eq!(percentile(&sorted, 0.95), 19.0);
        assert_eq!(percentile(&[3.0], 0.95), 3.0);
    }
}
