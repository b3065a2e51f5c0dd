//! The `simulate` command: Monte Carlo execution of plan files (`datamule-simulate`) under start
//! delays and speed errors, a summary per plan, `--json` and an SVG chart.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use datamule_simulate::{
    DEFAULT_RUNS, Policy, SimulationParams, SimulationSummary, simulate_with_progress,
};
use serde::Serialize;

use crate::chart::{LinePoint, LineSeries, NEUTRAL, line_chart, palette_colour};
use crate::error::{CliError, usage};
use crate::input::read_plan;

/// The arguments of `datamule simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Plan files written by `datamule plan`.
    #[arg(value_name = "PLAN", required = true)]
    pub plans: Vec<PathBuf>,
    /// Number of runs per plan.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_RUNS)]
    pub runs: usize,
    /// Each robot starts late by a uniform draw in [0, S] seconds.
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub start_delay: f64,
    /// Each robot's true speed is v·(1 + e), e uniform in ±PCT percent, fixed per run.
    #[arg(long, value_name = "PCT", default_value_t = 0.0)]
    pub speed_error: f64,
    /// The same for every node on its circle.
    #[arg(long, value_name = "PCT", default_value_t = 0.0)]
    pub node_speed_error: f64,
    /// What a robot does about it.
    #[arg(long, value_enum, default_value_t = PolicyArg::Open)]
    pub policy: PolicyArg,
    /// Seed of the draws [default: 0, the default seed of every command].
    #[arg(long, value_name = "S", default_value_t = datamule::format::DEFAULT_SEED, hide_default_value = true)]
    pub seed: u64,
    /// Write the summaries as JSON: a list, one entry per plan in the order given.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Draw the mission times (median with the runs' range, 95th percentile, planned) per plan as
    /// SVG; the data collected is in the title.
    #[arg(long, value_name = "FILE.svg")]
    pub chart: Option<PathBuf>,
    /// Robot N (1-based) breaks down at T seconds: without --replan the others carry on and
    /// its data is lost; with --replan the plan is replanned at T without it first.
    #[arg(long, value_name = "N@T")]
    pub fail: Option<String>,
    /// With --fail: simulate the plan replanned at T without the robot (`datamule replan`).
    #[arg(long, requires = "fail")]
    pub replan: bool,
}

/// The `--policy` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PolicyArg {
    /// Drive the plan as written at the true speed, no correction: late downloads are short.
    Open,
    /// Stay whole extra loops on a circle until its download is complete, then go on.
    Reactive,
    /// Use the plan's time buffers to be back on the timetable before each arrival.
    Resync,
}

impl From<PolicyArg> for Policy {
    fn from(policy: PolicyArg) -> Policy {
        match policy {
            PolicyArg::Open => Policy::Open,
            PolicyArg::Reactive => Policy::Reactive,
            PolicyArg::Resync => Policy::Resync,
        }
    }
}

/// One entry of the `--json` list.
#[derive(Debug, Serialize)]
struct PlanSummary<'a> {
    /// The plan file as given.
    plan: String,
    /// Its number of agents.
    k: usize,
    /// Its preset.
    preset: datamule::Preset,
    summary: &'a SimulationSummary,
}

/// Runs `datamule simulate`.
///
/// # Errors
/// A usage error (exit code 2) for `--runs 0`, a negative or non-finite delay and errors of
/// 100 % or more; [`CliError::Simulate`] for a plan the simulator cannot read; read and write
/// errors.
pub fn run_simulate(args: &SimulateArgs, out: &mut impl Write) -> Result<(), CliError> {
    let mut params = params(args)?;
    let failure = args.fail.as_deref().map(parse_failure).transpose()?;
    let mut plans = args
        .plans
        .iter()
        .map(|path| read_plan(path))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some((agent, at)) = failure {
        for (path, plan) in args.plans.iter().zip(plans.iter_mut()) {
            if agent >= plan.agents.len() {
                return Err(usage(format!(
                    "--fail {}: {} has robots 1 to {}",
                    agent + 1,
                    path.display(),
                    plan.agents.len()
                )));
            }
            if args.replan {
                let events = datamule::replan::Events::at(at).lose(agent);
                *plan = datamule::replan::replan(plan, &events, plan.preset).map_err(|source| {
                    crate::error::ReplanCommandError::Replan {
                        origin: path.display().to_string(),
                        source,
                    }
                })?;
            }
        }
        if !args.replan {
            params = params.failure(agent, at);
        }
    }
    let bar = crate::progress::progress_bar(plans.len() * params.runs);
    let mut summaries = Vec::new();
    for (path, plan) in args.plans.iter().zip(&plans) {
        if let Some(bar) = &bar {
            bar.set_message(path.display().to_string());
        }
        let simulation = simulate_with_progress(plan, &params, &mut |_| {
            if let Some(bar) = &bar {
                bar.inc(1);
            }
        })
        .map_err(|source| CliError::Simulate {
            origin: path.display().to_string(),
            source,
        })?;
        summaries.push(simulation.summary);
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let mut text = String::new();
    for ((path, plan), summary) in args.plans.iter().zip(&plans).zip(&summaries) {
        text.push_str(&summary_text(&path.display().to_string(), plan.k, summary));
    }
    if let Some(file) = &args.json {
        let entries: Vec<PlanSummary> = args
            .plans
            .iter()
            .zip(&plans)
            .zip(&summaries)
            .map(|((path, plan), summary)| PlanSummary {
                plan: path.display().to_string(),
                k: plan.k,
                preset: plan.preset,
                summary,
            })
            .collect();
        let mut json = serde_json::to_string_pretty(&entries).unwrap_or_default();
        json.push('\n');
        write_output(file, &json)?;
        text.push_str(&format!("wrote {}\n", file.display()));
    }
    if let Some(file) = &args.chart {
        let ks: Vec<usize> = plans.iter().map(|plan| plan.k).collect();
        write_output(file, &chart(args, &ks, &summaries))?;
        text.push_str(&format!("wrote {}\n", file.display()));
    }
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}

/// `--fail N@T` as a 0-based robot and a time.
fn parse_failure(text: &str) -> Result<(usize, f64), CliError> {
    let bad = || {
        usage(format!(
            "--fail {text}: write the robot (1-based) and the time as N@T, e.g. 2@60"
        ))
    };
    let (robot, at) = text.split_once('@').ok_or_else(bad)?;
    let robot: usize = robot.trim().parse().map_err(|_| bad())?;
    let at: f64 = at.trim().parse().map_err(|_| bad())?;
    if robot == 0 || !(at.is_finite() && at >= 0.0) {
        return Err(bad());
    }
    Ok((robot - 1, at))
}

fn params(args: &SimulateArgs) -> Result<SimulationParams, CliError> {
    if args.runs == 0 {
        return Err(usage("--runs must be at least 1"));
    }
    if !(args.start_delay.is_finite() && args.start_delay >= 0.0) {
        return Err(usage(format!(
            "--start-delay must be a number of seconds at least 0, got {}",
            args.start_delay
        )));
    }
    for (flag, value) in [
        ("--speed-error", args.speed_error),
        ("--node-speed-error", args.node_speed_error),
    ] {
        if !(value.is_finite() && (0.0..100.0).contains(&value)) {
            return Err(usage(format!(
                "{flag} must be a percentage at least 0 and below 100, got {value}"
            )));
        }
    }
    Ok(SimulationParams::new(args.runs)
        .start_delay(args.start_delay)
        .speed_error(args.speed_error / 100.0)
        .node_speed_error(args.node_speed_error / 100.0)
        .policy(args.policy.into())
        .seed(args.seed))
}

/// What `simulate` prints for one plan.
pub fn summary_text(origin: &str, k: usize, summary: &SimulationSummary) -> String {
    let percent = |part: usize, whole: usize| 100.0 * part as f64 / whole.max(1) as f64;
    let planned = summary.planned_full_time;
    let over = |time: f64| 100.0 * (time / planned - 1.0);
    let times = summary.mission_time;
    let mut text = format!(
        "{origin}: k = {k}, {} runs, policy {}, start delay up to {} s, speed error ±{} %, \
         node speed error ±{} %, seed {}\n",
        summary.runs,
        summary.policy.name(),
        summary.start_delay,
        100.0 * summary.speed_error,
        100.0 * summary.node_speed_error,
        summary.seed
    );
    text.push_str(&format!(
        "  all data in {} of {} runs; {} of {} visits short ({:.2} %); data collected {:.3} %\n",
        summary.runs_all_data,
        summary.runs,
        summary.visits_short,
        summary.visits,
        percent(summary.visits_short, summary.visits),
        100.0 * summary.data_collected
    ));
    text.push_str(&format!(
        "  mission time: p50 {:.1} s ({:+.1} %), p95 {:.1} s ({:+.1} %), max {:.1} s ({:+.1} %); \
         planned {planned:.1} s\n",
        times.p50,
        over(times.p50),
        times.p95,
        over(times.p95),
        times.max,
        over(times.max)
    ));
    match summary.min_separation {
        Some(closest) => text.push_str(&format!(
            "  separation: {} of {} runs closer than {} m; closest {closest:.4} m (at most {} m \
             above the true minimum)\n",
            summary.separation_violations,
            summary.runs,
            summary.required_separation,
            summary.separation_tolerance
        )),
        None => text.push_str("  separation: one robot\n"),
    }
    text.push_str(&format!(
        "  arrivals: up to {:.3} s off the timetable",
        summary.max_arrival_offset
    ));
    match (summary.residual, summary.runs_outside_residual) {
        (Some(residual), Some(outside)) => text.push_str(&format!(
            "; {outside} of {} runs beyond the plan's residual of {residual} s\n",
            summary.runs
        )),
        _ => text.push('\n'),
    }
    text
}

/// The chart: per plan (its k on x) the median mission time with the runs' range, the 95th
/// percentile and the planned full time; the data collected per plan in the title.
fn chart(args: &SimulateArgs, ks: &[usize], summaries: &[SimulationSummary]) -> String {
    let point = |k: usize, mean: f64, min: f64, max: f64, with_range: bool| LinePoint {
        k,
        mean,
        min,
        max,
        with_range,
    };
    let series = |label: &str, colour, dashed, points| LineSeries {
        label: label.to_string(),
        colour,
        dashed,
        points,
    };
    let collected: Vec<String> = ks
        .iter()
        .zip(summaries)
        .map(|(k, summary)| format!("k = {k} {:.2} %", 100.0 * summary.data_collected))
        .collect();
    let title = format!(
        "simulate --policy {} --start-delay {} --speed-error {}: data collected {}",
        Policy::from(args.policy).name(),
        args.start_delay,
        args.speed_error,
        collected.join(", ")
    );
    let lines = [
        series(
            "mission time, median (range: all runs)",
            palette_colour(0),
            false,
            ks.iter()
                .zip(summaries)
                .map(|(&k, s)| {
                    point(
                        k,
                        s.mission_time.p50,
                        s.mission_time.min,
                        s.mission_time.max,
                        s.runs > 1,
                    )
                })
                .collect(),
        ),
        series(
            "mission time, 95th percentile",
            palette_colour(1),
            false,
            ks.iter()
                .zip(summaries)
                .map(|(&k, s)| {
                    point(
                        k,
                        s.mission_time.p95,
                        s.mission_time.p95,
                        s.mission_time.p95,
                        false,
                    )
                })
                .collect(),
        ),
        series(
            "planned full time",
            NEUTRAL,
            true,
            ks.iter()
                .zip(summaries)
                .map(|(&k, s)| {
                    point(
                        k,
                        s.planned_full_time,
                        s.planned_full_time,
                        s.planned_full_time,
                        false,
                    )
                })
                .collect(),
        ),
    ];
    line_chart(&title, &lines)
}

/// Writes an output file as every command does: the whole text at once, a failure naming it.
fn write_output(path: &Path, text: &str) -> Result<(), CliError> {
    crate::atomic::write_atomic(path, text).map_err(|source| CliError::Write {
        path: path.display().to_string(),
        source,
    })
}
