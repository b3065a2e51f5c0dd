//! Algorithm 1 as one call: a scenario and a number of agents in, a [`PlanFile`] out.
//!
//! 1. Algorithm 2 (`datamule-aco-cluster`) clusters the sensor nodes into `k` visiting sequences
//!    on the Euclidean distances between circle centres (paper §3.1).
//! 2. Algorithms 3-5 (`datamule-aco-dynamic`) turn every sequence into a timed, smooth,
//!    collision-free sub-path around the safety hulls (paper §3.2).
//! 3. The paper's measurements (§4) are taken: the full collection time, the time by which every
//!    top-priority node has been read, and the visits per transmission zone.

use datamule_aco_cluster::Clustering;
use datamule_format::Preset;
use datamule_format::{AgentPlan, Metrics, PLAN_FORMAT, PLAN_VERSION, PlanFile, VisitRecord};

use crate::scenario::Scenario;
use crate::selection::{full_time, priority_time};

pub use crate::agents::CLUSTER_WORK_LIMIT;
pub use crate::error::PlanError;
pub use crate::params::{cluster_params, dynamic_params};
pub use crate::problem::cluster_problem;
pub use crate::progress::Progress;

/// What to plan: the number of agents, the seed and the preset.
///
/// # Examples
/// ```
/// use datamule::{PlanOptions, Preset};
/// let options = PlanOptions::new(3).seed(7).preset(Preset::Improved);
/// assert_eq!((options.k, options.seed, options.preset), (3, 7, Preset::Improved));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanOptions {
    /// The number of agents `k`; the scenario's first `k` start nodes are used.
    pub k: usize,
    /// The seed of both colonies (default 0; the CLI passes the scenario's seed unless told).
    pub seed: u64,
    /// The parameter preset (default [`Preset::Paper`]).
    pub preset: Preset,
    /// Whether the improved preset may add waiting loops and S-jogs that make a robot finish
    /// sooner (`docs/model.md`, delays for speed; default `true`; the paper preset never does).
    /// The exact optimum's model has no such delays: `false` keeps the plans inside it.
    pub delays_for_speed: bool,
}

impl PlanOptions {
    /// Options for `k` agents with seed 0 and the paper preset.
    pub fn new(k: usize) -> Self {
        PlanOptions {
            k,
            seed: 0,
            preset: Preset::Paper,
            delays_for_speed: true,
        }
    }

    /// Sets the seed (default 0).
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the preset (default [`Preset::Paper`]).
    pub fn preset(mut self, preset: Preset) -> Self {
        self.preset = preset;
        self
    }

    /// Sets [`PlanOptions::delays_for_speed`] (default `true`).
    pub fn delays_for_speed(mut self, allowed: bool) -> Self {
        self.delays_for_speed = allowed;
        self
    }
}

/// Plans `options.k` agents on `scenario` (Algorithm 1).
///
/// # Errors
/// [`PlanError::NoAgents`], [`PlanError::NotEnoughStarts`], [`PlanError::TooManyAgents`],
/// [`PlanError::Cluster`], [`PlanError::SubPath`].
pub fn plan(scenario: &Scenario, options: &PlanOptions) -> Result<PlanFile, PlanError> {
    plan_with_progress(scenario, options, &|_| {})
}

/// [`plan`], reporting progress to `progress` (called from the worker threads that plan the
/// agents' sub-paths, hence `Sync`).
///
/// # Errors
/// As [`plan`].
///
/// # Algorithm
/// 1. Build the clustering problem: start nodes `0..k`, sensors `k..k+n`, end nodes after,
///    Euclidean distances between circle centres, `v` and `r1` from the scenario.
/// 2. Run Algorithm 2 with [`cluster_params`].
/// 3. For each route, build the sub-path problem (start circle and angle, sensor stops with
///    their motion and data, the chosen end node) and run Algorithms 3-5 with
///    [`dynamic_params`] (agent `l` seeded with `seed + 1 + l`). The agents are independent,
///    so they are planned in parallel (rayon); each has its own seed and the results are
///    collected in agent order, so the plan does not depend on the number of threads.
/// 4. Record segments, visits and `t_full`; take the metrics.
///
/// With [`Preset::Improved`], steps 1-3 are [`crate::improve::improved_clustering`]
/// (obstacle-aware matrix, time-dependent local search) and [`crate::improve::plan_route`]
/// (per agent, the better of the colony's and the local search's choice of alternatives),
/// with the paper preset's plan for the same seed as a reference: its sequences are one start
/// of the local search, its top-priority time caps the search's; the search's finalists
/// ([`crate::improve::improved_finalists`]; the first two, and the rest only when separation
/// delays the chosen plan or none qualifies) are each planned and separated, and the one with
/// the least full time among those at least as good as the reference in both full time and
/// top-priority time is returned, else the paper preset's plan (see [`crate::improve`]).
pub fn plan_with_progress(
    scenario: &Scenario,
    options: &PlanOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<PlanFile, PlanError> {
    let k = options.k;
    let (clustering, agents) = match options.preset {
        Preset::Paper => crate::agents::paper_plan(scenario, k, options.seed, progress)?,
        Preset::Improved => crate::finalists::improved_plan(
            scenario,
            k,
            options.seed,
            &crate::improve::ImproveParams::new().effort(scenario.solver().effort.unwrap_or(1)),
            options.delays_for_speed,
            progress,
        )?,
    };
    let metrics = metrics(scenario, &clustering, &agents);
    progress(Progress::Done);
    Ok(PlanFile {
        format: PLAN_FORMAT.to_string(),
        version: PLAN_VERSION,
        scenario: scenario.model().clone(),
        k,
        seed: options.seed,
        preset: options.preset,
        agents,
        metrics,
        timing: None,
    })
}

fn metrics(scenario: &Scenario, clustering: &Clustering, agents: &[AgentPlan]) -> Metrics {
    let speed = scenario.robot().speed;
    let full_time = full_time(agents);
    let top_priority = scenario.top_priority().unwrap_or(1);
    let priority_time = priority_time(scenario, agents);
    let zones = usize::from(scenario.rate().zones());
    let zone_counts = count_zones(zones, agents.iter().flat_map(|a| &a.visits));
    let start_zone_counts =
        count_zones(zones, agents.iter().filter_map(|a| a.start_visit.as_ref()));
    let end_zone_counts = count_zones(zones, agents.iter().map(|a| &a.end_visit));
    let estimated_time = clustering
        .routes
        .iter()
        .map(|r| r.length / speed)
        .fold(0.0, f64::max);
    Metrics {
        full_time,
        top_priority,
        priority_time,
        zone_counts,
        start_zone_counts,
        end_zone_counts,
        estimated_time,
        cluster_cost: clustering.cost,
        min_separation: crate::separation::min_separation(agents, scenario.robot().after_upload),
    }
}

/// Visits per zone: entry `z - 1` counts zone `z`; visits without a zone are not counted.
fn count_zones<'a>(zones: usize, visits: impl IntoIterator<Item = &'a VisitRecord>) -> Vec<u32> {
    let mut counts = vec![0u32; zones];
    for visit in visits {
        if visit.zone >= 1
            && let Some(count) = counts.get_mut(usize::from(visit.zone) - 1)
        {
            *count += 1;
        }
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{GenerateParams, generate};

    #[test]
    fn the_improved_preset_reports_its_reference_and_search() {
        let mut file =
            generate(&GenerateParams::new(10, 3, 2).seed(1).field_size(150.0)).expect("generated");
        file.solver.cluster.cycles = Some(20);
        file.solver.dynamic.cycles = Some(5);
        let scenario = Scenario::from_file_model(file).expect("valid");
        let events = std::sync::Mutex::new(Vec::new());
        let options = PlanOptions::new(2).seed(1).preset(Preset::Improved);
        plan_with_progress(&scenario, &options, &|event| {
            events.lock().expect("not poisoned").push(event);
        })
        .expect("plans");
        let events = events.into_inner().expect("not poisoned");
        let position = |wanted: fn(&Progress) -> bool| events.iter().position(wanted);
        let reference = position(|e| matches!(e, Progress::Reference)).expect("a reference");
        let search = position(|e| matches!(e, Progress::Search { .. })).expect("a search");
        let sub_path = position(|e| matches!(e, Progress::SubPath { .. })).expect("sub-paths");
        assert!(reference < search && search < sub_path, "{events:?}");
        let permilles: Vec<u32> = events
            .iter()
            .filter_map(|e| match e {
                Progress::Search { permille } => Some(*permille),
                _ => None,
            })
            .collect();
        assert!(permilles.windows(2).all(|w| w[0] < w[1]), "{permilles:?}");
        assert!(permilles.iter().all(|&p| (1..=1000).contains(&p)));
        assert_eq!(events.last(), Some(&Progress::Done));
    }

    #[test]
    fn priority_time_is_the_last_top_priority_download() {
        let scenario =
            Scenario::from_ron_str(include_str!("../../../scenarios/paper.ron")).expect("valid");
        let plan = plan(&scenario, &PlanOptions::new(2)).expect("plans");
        let top = scenario.top_priority().expect("sensors");
        let mut latest: f64 = 0.0;
        for visit in plan.agents.iter().flat_map(|a| &a.visits) {
            let (_, sensor) = scenario.sensor_by_id(&visit.node).expect("known node");
            if sensor.priority == top {
                latest = latest.max(visit.arrival + visit.download_time);
            }
        }
        assert!(latest > 0.0);
        assert_eq!(plan.metrics.priority_time, latest);
    }
}
