//! The `replan` command: a plan replanned at time `T` from where the team is (issue 25), written
//! as a version 2 plan and checked by the verifier.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use datamule::format::{Format, SensorSpec};
use datamule::replan::{Events, replan};

use crate::error::{CliError, ReplanCommandError};
use crate::input::{PresetArg, read_plan};

/// The arguments of `datamule replan`.
#[derive(Debug, Args)]
pub struct ReplanArgs {
    /// The plan file to replan (written by `datamule plan`).
    #[arg(value_name = "PLAN")]
    pub(crate) plan: PathBuf,
    /// The replan time, seconds on the mission clock.
    #[arg(long, value_name = "T")]
    pub(crate) at: f64,
    /// Robot N (1-based, as printed) stops at T: the data it downloaded is lost, its unread
    /// nodes go to the others. Repeat for several robots.
    #[arg(long, value_name = "N")]
    pub(crate) lost: Vec<usize>,
    /// Robot N is S seconds behind its timetable at T. Repeat for several robots.
    #[arg(long, value_name = "N:S")]
    pub(crate) late: Vec<String>,
    /// Sensor nodes to add: a file holding a list of sensor entries as a scenario's `sensors`
    /// (RON, or JSON for `.json`), their `initial_angle` at mission time 0.
    #[arg(long, value_name = "FILE")]
    pub(crate) add: Option<PathBuf>,
    /// What the robots read by T, from their logs: a `datamule-status` JSON file
    /// (docs/status.schema.json); its entries override the plan's timetable.
    #[arg(long, value_name = "FILE")]
    pub(crate) status: Option<PathBuf>,
    /// Sensor node ids no longer to read (they must be unread at T).
    #[arg(long, value_name = "ID", num_args = 1..)]
    pub(crate) remove: Vec<String>,
    /// The preset of the continuation [default: the plan's].
    #[arg(long, value_enum)]
    pub(crate) preset: Option<PresetArg>,
    /// Where to write `plan-replanned.json`.
    #[arg(long, value_name = "DIR", default_value = "plans/replan")]
    pub(crate) out: PathBuf,
}

/// Runs `datamule replan`: writes `OUT/plan-replanned.json` and prints what was replanned.
///
/// # Errors
/// [`CliError::Replan`] naming the option, robot or node at fault; [`CliError::Write`].
pub fn run_replan(args: &ReplanArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let plan = read_plan(&args.plan)?;
    let mut events = Events::at(args.at);
    for &robot in &args.lost {
        events
            .lost
            .push(robot.checked_sub(1).ok_or(ReplanCommandError::RobotZero)?);
    }
    for late in &args.late {
        let (robot, seconds) = parse_late(late)?;
        events.late.push((robot, seconds));
    }
    if let Some(path) = &args.add {
        events.added = read_sensors(path)?;
    }
    events.removed = args.remove.clone();
    if let Some(path) = &args.status {
        let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
            path: path.display().to_string(),
            source,
        })?;
        let status =
            datamule::format::StatusFile::from_json_str(&text, &path.display().to_string())
                .map_err(ReplanCommandError::Status)?;
        events.status = status.read;
    }
    let preset = args.preset.map_or(plan.preset, Into::into);
    let replanned =
        replan(&plan, &events, preset).map_err(|source| ReplanCommandError::Replan {
            origin: args.plan.display().to_string(),
            source,
        })?;
    std::fs::create_dir_all(&args.out).map_err(|source| CliError::Write {
        path: args.out.display().to_string(),
        source,
    })?;
    let path = args.out.join("plan-replanned.json");
    crate::atomic::write_atomic(&path, replanned.to_json_string()).map_err(|source| {
        CliError::Write {
            path: path.display().to_string(),
            source,
        }
    })?;
    let report = datamule_verify::verify_plan_self(&replanned);
    summary(&replanned, &report, &path, out).map_err(CliError::Stdout)?;
    if report.is_viable() {
        Ok(())
    } else {
        Err(ReplanCommandError::NotViable {
            path: path.display().to_string(),
        }
        .into())
    }
}

/// `N:S` as a 0-based robot and seconds.
fn parse_late(text: &str) -> Result<(usize, f64), ReplanCommandError> {
    let bad = || ReplanCommandError::Late(text.to_string());
    let (robot, seconds) = text.split_once(':').ok_or_else(bad)?;
    let robot: usize = robot.trim().parse().map_err(|_| bad())?;
    let seconds: f64 = seconds.trim().parse().map_err(|_| bad())?;
    Ok((
        robot.checked_sub(1).ok_or(ReplanCommandError::RobotZero)?,
        seconds,
    ))
}

/// The sensor entries of an `--add` file.
fn read_sensors(path: &Path) -> Result<Vec<SensorSpec>, CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: path.display().to_string(),
        source,
    })?;
    let error = |message: String| ReplanCommandError::Add {
        path: path.display().to_string(),
        message,
    };
    let parsed = match Format::detect(Some(path), &text) {
        Format::Json => serde_json::from_str(&text).map_err(|e| error(e.to_string())),
        Format::Ron => ron::from_str(&text).map_err(|e| error(e.to_string())),
    };
    Ok(parsed?)
}

/// What `replan` prints: robots (1-based) continuing and lost, the data lost, the times, and
/// the verifier's verdict.
fn summary(
    plan: &datamule::PlanFile,
    report: &datamule_verify::VerifyReport,
    path: &Path,
    out: &mut dyn Write,
) -> std::io::Result<()> {
    let Some(info) = &plan.replan else {
        return Ok(());
    };
    let robots = |agents: &mut dyn Iterator<Item = usize>| {
        agents
            .map(|agent| (agent + 1).to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    writeln!(out, "replanned at t = {} s: {}", info.at, path.display())?;
    writeln!(
        out,
        "  robots continuing: {}",
        robots(&mut info.restarts.iter().map(|r| r.agent))
    )?;
    for lost in &info.lost {
        writeln!(
            out,
            "  robot {} lost at ({:.2}, {:.2})",
            lost.agent + 1,
            lost.position[0],
            lost.position[1]
        )?;
        for data in &lost.lost_data {
            let how = if data.complete {
                "lost"
            } else {
                "partly read, lost; read again by another robot"
            };
            writeln!(out, "    node {}: {:.0} bytes {how}", data.node, data.bytes)?;
        }
    }
    writeln!(
        out,
        "  full time {:.1} s (planned before: {:.1} s)",
        plan.metrics.full_time, info.original_full_time
    )?;
    if let Some(margin) = plan.metrics.timing_margin {
        writeln!(
            out,
            "  timing margin {margin:.2} s (start delay survived open loop)"
        )?;
    }
    writeln!(out, "  verifier: {report}")
}
