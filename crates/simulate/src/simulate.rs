//! The entry points: many runs with drawn errors ([`simulate`]) and one run with given errors
//! ([`run_once`]). The one random number generator is created here, from the seed.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::SimulationError;
use crate::execute::{DATA_TOLERANCE, RobotNoise, RobotRun, execute};
use crate::model::SimModel;
use crate::params::{Policy, SimulationParams};
use crate::separation::{SEPARATION_TOLERANCE, closest_approach};
use crate::summary::{MissionTimes, RunResult, Simulation, SimulationSummary, percentile};
use datamule_format::PlanFile;

/// The errors of one run, as fractions and seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct RunNoise {
    /// Per robot (plan order), the start delay, seconds.
    pub start_delays: Vec<f64>,
    /// Per robot, the speed error `e` (true speed `v·(1 + e)`).
    pub speed_errors: Vec<f64>,
    /// Per node of the plan's scenario, in the order start nodes, end nodes, sensors, the
    /// node's speed error `e_n`.
    pub node_speed_errors: Vec<f64>,
}

impl RunNoise {
    /// No error at all for `plan`: every robot on time at the planned speed.
    pub fn none(plan: &PlanFile) -> RunNoise {
        let scenario = &plan.scenario;
        let nodes = scenario.agents.len() + scenario.end_nodes.len() + scenario.sensors.len();
        RunNoise {
            start_delays: vec![0.0; plan.agents.len()],
            speed_errors: vec![0.0; plan.agents.len()],
            node_speed_errors: vec![0.0; nodes],
        }
    }
}

/// Runs `params.runs` executions of `plan`, each with errors drawn from one
/// `ChaCha8Rng::seed_from_u64(params.seed)`.
///
/// # Errors
/// [`SimulationError`] for parameters out of range and for plans the simulator cannot read
/// (each names the item).
pub fn simulate(plan: &PlanFile, params: &SimulationParams) -> Result<Simulation, SimulationError> {
    simulate_with_progress(plan, params, &mut |_| {})
}

/// [`simulate`], calling `progress(done)` after each run.
///
/// # Errors
/// As [`simulate`].
pub fn simulate_with_progress(
    plan: &PlanFile,
    params: &SimulationParams,
    progress: &mut dyn FnMut(usize),
) -> Result<Simulation, SimulationError> {
    check_params(params)?;
    let model = SimModel::from_plan(plan)?;
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let nodes = model.nodes.len();
    let mut runs = Vec::with_capacity(params.runs);
    for run in 0..params.runs {
        let mut noise = RunNoise {
            start_delays: Vec::with_capacity(model.robots.len()),
            speed_errors: Vec::with_capacity(model.robots.len()),
            node_speed_errors: Vec::with_capacity(nodes),
        };
        for _ in &model.robots {
            noise
                .start_delays
                .push(params.start_delay * rng.random::<f64>());
            noise
                .speed_errors
                .push(params.speed_error * (2.0 * rng.random::<f64>() - 1.0));
        }
        for _ in 0..nodes {
            noise
                .node_speed_errors
                .push(params.node_speed_error * (2.0 * rng.random::<f64>() - 1.0));
        }
        let mut result = execute_run(&model, &noise, params.policy, params.failure);
        result.run = run;
        runs.push(result);
        progress(run + 1);
    }
    Ok(Simulation {
        summary: summarise(&model, params, &runs),
        runs,
    })
}

/// One execution of `plan` with the errors `noise` under `policy`.
///
/// # Errors
/// [`SimulationError::NoiseCount`] when `noise` does not have one entry per robot and per
/// node, [`SimulationError::Parameter`] for a negative or non-finite delay or an error of 100 %
/// or more, and the plan errors of [`simulate`].
pub fn run_once(
    plan: &PlanFile,
    noise: &RunNoise,
    policy: Policy,
) -> Result<RunResult, SimulationError> {
    let model = SimModel::from_plan(plan)?;
    let counts = [
        ("start delays", noise.start_delays.len(), model.robots.len()),
        ("speed errors", noise.speed_errors.len(), model.robots.len()),
        (
            "node speed errors",
            noise.node_speed_errors.len(),
            model.nodes.len(),
        ),
    ];
    for (what, found, needed) in counts {
        if found != needed {
            return Err(SimulationError::NoiseCount {
                what,
                found,
                needed,
            });
        }
    }
    for &delay in &noise.start_delays {
        check_delay("start delay", delay)?;
    }
    for &error in noise.speed_errors.iter().chain(&noise.node_speed_errors) {
        check_fraction("speed error", error.abs())?;
    }
    Ok(execute_run(&model, noise, policy, None))
}

fn check_params(params: &SimulationParams) -> Result<(), SimulationError> {
    if params.runs == 0 {
        return Err(SimulationError::NoRuns);
    }
    check_delay("start delay", params.start_delay)?;
    check_fraction("speed error", params.speed_error)?;
    check_fraction("node speed error", params.node_speed_error)
}

fn check_delay(name: &'static str, value: f64) -> Result<(), SimulationError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(SimulationError::Parameter {
            name,
            value,
            expected: "a finite number of seconds, at least 0",
        })
    }
}

fn check_fraction(name: &'static str, value: f64) -> Result<(), SimulationError> {
    if value.is_finite() && (0.0..1.0).contains(&value) {
        Ok(())
    } else {
        Err(SimulationError::Parameter {
            name,
            value,
            expected: "a fraction at least 0 and below 1 (100 %)",
        })
    }
}

fn execute_run(
    model: &SimModel,
    noise: &RunNoise,
    policy: Policy,
    failure: Option<(usize, f64)>,
) -> RunResult {
    let node_factors: Vec<f64> = noise.node_speed_errors.iter().map(|e| 1.0 + e).collect();
    let robots: Vec<RobotRun> = model
        .robots
        .iter()
        .enumerate()
        .map(|(index, robot)| {
            let robot_noise = RobotNoise {
                delay: noise.start_delays[index],
                speed_factor: 1.0 + noise.speed_errors[index],
            };
            execute(model, robot, robot_noise, &node_factors, policy)
        })
        .collect();
    // A robot that broke down before its upload was complete takes its data with it.
    let failed = failure
        .filter(|&(agent, at)| robots.get(agent).is_some_and(|robot| robot.end_time > at))
        .map(|(agent, _)| agent);
    let mut least = f64::INFINITY;
    for a in 0..robots.len() {
        for b in a + 1..robots.len() {
            if failed == Some(a) || failed == Some(b) {
                continue;
            }
            let (ra, rb) = (&robots[a], &robots[b]);
            let horizon = if model.circles_after_upload {
                ra.end_time.max(rb.end_time) + 1.0
            } else {
                ra.end_time.min(rb.end_time)
            };
            closest_approach(&ra.trajectory, &rb.trajectory, horizon, &mut least);
        }
    }
    let min_separation = (robots.len() > 1).then_some(least);
    let counted = |index: &usize| failed != Some(*index);
    let uploaded: f64 = (0..robots.len())
        .filter(counted)
        .map(|index| robots[index].uploaded)
        .sum();
    let data_collected = if model.total_data > 0.0 {
        uploaded / model.total_data
    } else {
        1.0
    };
    RunResult {
        run: 0,
        start_delays: noise.start_delays.clone(),
        speed_errors: noise.speed_errors.clone(),
        mission_time: (0..robots.len())
            .filter(counted)
            .map(|index| robots[index].end_time)
            .fold(0.0, f64::max),
        data_collected,
        all_data: data_collected >= 1.0 - DATA_TOLERANCE,
        visits_short: robots.iter().map(|robot| robot.short).sum(),
        min_separation,
        separation_violated: min_separation.is_some_and(|d| d < model.min_separation),
        max_arrival_offset: robots
            .iter()
            .map(|robot| robot.max_arrival_offset)
            .fold(0.0, f64::max),
    }
}

fn summarise(model: &SimModel, params: &SimulationParams, runs: &[RunResult]) -> SimulationSummary {
    let mut times: Vec<f64> = runs.iter().map(|run| run.mission_time).collect();
    times.sort_by(f64::total_cmp);
    let count = runs.len();
    let max_arrival_offset = runs
        .iter()
        .map(|run| run.max_arrival_offset)
        .fold(0.0, f64::max);
    SimulationSummary {
        policy: params.policy,
        start_delay: params.start_delay,
        speed_error: params.speed_error,
        node_speed_error: params.node_speed_error,
        seed: params.seed,
        runs: count,
        runs_all_data: runs.iter().filter(|run| run.all_data).count(),
        visits: model.visits * count,
        visits_short: runs.iter().map(|run| run.visits_short).sum(),
        data_collected: runs.iter().map(|run| run.data_collected).sum::<f64>() / count as f64,
        separation_violations: runs.iter().filter(|run| run.separation_violated).count(),
        min_separation: runs
            .iter()
            .filter_map(|run| run.min_separation)
            .reduce(f64::min),
        required_separation: model.min_separation,
        separation_tolerance: SEPARATION_TOLERANCE,
        mission_time: MissionTimes {
            min: times[0],
            p50: percentile(&times, 0.5),
            p95: percentile(&times, 0.95),
            max: times[count - 1],
        },
        planned_full_time: model.planned_full_time,
        max_arrival_offset,
        residual: model.residual,
        runs_outside_residual: model.residual.map(|residual| {
            runs.iter()
                .filter(|run| run.max_arrival_offset > residual)
                .count()
        }),
    }
}
