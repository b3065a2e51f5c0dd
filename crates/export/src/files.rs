//! One entry point for every format: [`export_plan`](crate::files::export_plan) turns a plan
//! into the files of a [`Format`](crate::files::Format), named after the plan's stem, robots
//! numbered from 1.

use datamule_format::PlanFile;

use crate::csv::waypoints_csv;
use crate::error::ExportError;
use crate::georef::{LatLon, geo_projection};
use crate::mission::{MissionOptions, mission_items, waypoints_text};
use crate::qgc::qgc_plan_json;
use crate::ros2::plan_mcap;
use crate::sample::check_dt;

/// The default altitude of the MAVLink items above home, metres (`--altitude`).
pub const DEFAULT_ALTITUDE: f64 = 30.0;
/// The default sampling step of the MCAP poses and CSV rows, seconds (`--dt`).
pub const DEFAULT_DT: f64 = 0.5;
/// The default chord error of obstacle and jog arcs as waypoints, metres.
pub const DEFAULT_CHORD_ERROR: f64 = datamule_geojson::DEFAULT_CHORD_ERROR;

/// An export format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// QGroundControl `.plan` JSON, one file per robot (`STEM-robotN.plan`).
    QgcPlan,
    /// `QGC WPL 110` text, one file per robot (`STEM-robotN.waypoints`).
    Waypoints,
    /// One ROS 2 MCAP file for the team (`STEM.mcap`).
    Mcap,
    /// CSV waypoints, one file per robot (`STEM-robotN.csv`).
    Csv,
}

impl Format {
    /// The format's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Format::QgcPlan => "qgc-plan",
            Format::Waypoints => "waypoints",
            Format::Mcap => "mcap",
            Format::Csv => "csv",
        }
    }
}

/// Options of [`export_plan`]; [`ExportOptions::default`] gives the documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// Where the field's corner `(0, 0)` is, for plans whose scenario has no geographic
    /// reference (default none: the scenario's `geo`).
    pub origin: Option<LatLon>,
    /// Altitude above home of the MAVLink items, metres (default [`DEFAULT_ALTITUDE`]).
    pub altitude: f64,
    /// Sampling step of the MCAP and CSV formats, seconds (default [`DEFAULT_DT`]).
    pub dt: f64,
    /// Chord error of obstacle and jog arcs as waypoints, metres (default
    /// [`DEFAULT_CHORD_ERROR`]).
    pub chord_error: f64,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            origin: None,
            altitude: DEFAULT_ALTITUDE,
            dt: DEFAULT_DT,
            chord_error: DEFAULT_CHORD_ERROR,
        }
    }
}

/// One file to write: its name (no directory) and bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportFile {
    /// The file name, e.g. `plan-k3-robot1.waypoints`.
    pub name: String,
    /// The contents.
    pub bytes: Vec<u8>,
}

/// The files of `plan` in `format`, named after `stem` (the plan file's name without
/// `.json`). Deterministic: the same plan and options give the same bytes.
///
/// # Errors
/// [`ExportError`] naming the option, or the robot and segment, that cannot be exported.
pub fn export_plan(
    plan: &PlanFile,
    stem: &str,
    format: Format,
    options: &ExportOptions,
) -> Result<Vec<ExportFile>, ExportError> {
    let speed = plan.scenario.robot.speed;
    match format {
        Format::Mcap => {
            check_dt(options.dt)?;
            Ok(vec![ExportFile {
                name: format!("{stem}.mcap"),
                bytes: plan_mcap(plan, options.dt)?,
            }])
        }
        Format::Csv => {
            check_dt(options.dt)?;
            plan.agents
                .iter()
                .map(|agent| {
                    Ok(ExportFile {
                        name: format!("{stem}-robot{}.csv", agent.agent + 1),
                        bytes: waypoints_csv(agent, speed, options.dt)?.into_bytes(),
                    })
                })
                .collect()
        }
        Format::Waypoints | Format::QgcPlan => {
            check_positive("--altitude", options.altitude, true)?;
            check_positive("--chord-error", options.chord_error, false)?;
            let projection = geo_projection(&plan.scenario, options.origin, format.name())?;
            let mission = MissionOptions {
                altitude: options.altitude,
                chord_error: options.chord_error,
                speed,
            };
            plan.agents
                .iter()
                .map(|agent| {
                    let items = mission_items(agent, &projection, &mission)?;
                    let robot = agent.agent + 1;
                    Ok(if format == Format::Waypoints {
                        ExportFile {
                            name: format!("{stem}-robot{robot}.waypoints"),
                            bytes: waypoints_text(&items).into_bytes(),
                        }
                    } else {
                        ExportFile {
                            name: format!("{stem}-robot{robot}.plan"),
                            bytes: qgc_plan_json(&items, speed).into_bytes(),
                        }
                    })
                })
                .collect()
        }
    }
}

fn check_positive(name: &'static str, value: f64, zero_ok: bool) -> Result<(), ExportError> {
    if value.is_finite() && (value > 0.0 || (zero_ok && value == 0.0)) {
        Ok(())
    } else {
        Err(ExportError::Option {
            name,
            expected: if zero_ok {
                "a finite number of metres, 0 or more"
            } else {
                "a positive number of metres"
            },
            value: value.to_string(),
        })
    }
}
