//! Algorithm 1 as one call ([`plan()`]): a scenario and a number of agents in, a [`PlanFile`]
//! out. The CLI, the Python package and the sweeps call it; everything below is internal.
//!
//! The flow, one file a step:
//! 1. `context`: the plan call's inputs, built once (problems, hulls, preset parameters).
//! 2. The preset's plan: `paper` (Algorithm 2 on the Euclidean matrix, Algorithms 3-5 per
//!    route) or [`improved`] (the search under the route timer, its finalists planned and the
//!    never-worse rule applied); both plan their teams through `agents`, which plans every
//!    route, re-sequences (`resequence`), delays for speed (`tune`, the improved preset),
//!    separates the robots (`separation`) and records the agents.
//! 3. `metrics`: the paper's measurements (§4), and `margin`, the start delay the plan
//!    survives open loop. `work` refuses Algorithm 2 runs that would
//!    not finish; `progress` tells a progress bar how far a run has got.

pub(crate) mod agents;
pub(crate) mod buffers;
pub(crate) mod context;
pub mod improved;
pub(crate) mod margin;
pub(crate) mod metrics;
pub(crate) mod options;
pub(crate) mod paper;
mod progress;
pub(crate) mod resequence;
pub(crate) mod separation;
pub(crate) mod tune;
pub(crate) mod work;

use datamule_format::Preset;
use datamule_format::{PLAN_FORMAT, PLAN_VERSION, PlanFile};

use crate::scenario::Scenario;
use context::PlanContext;

pub use crate::error::PlanError;
pub use options::PlanOptions;
pub use progress::Progress;
pub use work::{CLUSTER_WORK_LIMIT, MATRIX_BYTES_PER_ENTRY, MATRIX_MEMORY_LIMIT};

/// Plans `options.k` agents on `scenario` (Algorithm 1).
///
/// # Errors
/// [`PlanError::NoAgents`], [`PlanError::NotEnoughStarts`], [`PlanError::TooManyAgents`],
/// [`PlanError::Cluster`], [`PlanError::SubPath`].
pub fn plan(scenario: &Scenario, options: &PlanOptions) -> Result<PlanFile, PlanError> {
    plan_with_progress(scenario, options, &|_| {})
}

/// [`plan()`], reporting progress to `progress` (called from the worker threads that plan the
/// agents' sub-paths, hence `Sync`).
///
/// # Errors
/// As [`plan()`].
///
/// # Algorithm
/// 1. Build the clustering problem: start nodes `0..k`, sensors `k..k+n`, end nodes after,
///    Euclidean distances between circle centres, `v` and `r1` from the scenario.
/// 2. Run Algorithm 2 with [`crate::preset::cluster_params`].
/// 3. For each route, build the sub-path problem (start circle and angle, sensor stops with
///    their motion and data, the chosen end node) and run Algorithms 3-5 with
///    [`crate::preset::dynamic_params`] (agent `l` seeded with `seed + 1 + l`). The agents are independent,
///    so they are planned in parallel (rayon); each has its own seed and the results are
///    collected in agent order, so the plan does not depend on the number of threads.
/// 4. Record segments, visits and `t_full`; take the metrics.
///
/// With [`Preset::Improved`], steps 1-3 are the improved preset's ([`improved`]): the search
/// under the route timer, started from the paper preset's plan for the same seed among others,
/// whose finalists are planned and separated, and the best one no worse than the paper
/// preset's plan is returned, else the paper preset's plan.
pub fn plan_with_progress(
    scenario: &Scenario,
    options: &PlanOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<PlanFile, PlanError> {
    let context = PlanContext::new(scenario, options)?;
    let planned = match options.preset {
        Preset::Paper => paper::paper_plan(&context, progress)?,
        Preset::Improved => improved::improved_plan(&context, progress)?,
    };
    let metrics = metrics::metrics(scenario, &planned.clustering, &planned.agents);
    progress(Progress::Done);
    Ok(PlanFile {
        format: PLAN_FORMAT.to_string(),
        version: PLAN_VERSION,
        scenario: scenario.model().clone(),
        k: options.k,
        seed: options.seed,
        preset: options.preset,
        agents: planned.agents,
        metrics,
        timing: scenario
            .timing()
            .map(|timing| datamule_format::TimingTolerances {
                start_delay_tolerance: timing.start_delay,
                speed_tolerance: timing.speed,
                residual: timing.residual,
            }),
        replan: None,
    })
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
        let scenario = Scenario::from_ron_str(crate::PAPER_SCENARIO).expect("valid");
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
