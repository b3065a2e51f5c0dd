//! `datamule export PLAN --format F --out DIR`: a plan in the formats robots load (MAVLink
//! missions, ROS 2 MCAP, CSV); the conversions are the `datamule-export` crate's
//! (`docs/export.md`), this module reads the plan and writes the files.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use datamule_export::georef::LatLon;
use datamule_export::{DEFAULT_ALTITUDE, DEFAULT_DT, ExportOptions, Format, export_plan};

use crate::error::{CliError, usage};
use crate::input::read_plan;

/// The arguments of `datamule export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The plan JSON written by `datamule plan`.
    plan: PathBuf,
    /// The format: `qgc-plan` (QGroundControl .plan) and `waypoints` (QGC WPL 110) one file per
    /// robot, `mcap` (ROS 2) one file, `csv` one file per robot.
    #[arg(long, value_enum)]
    format: FormatArg,
    /// Output directory (created if missing); files are named after the plan
    /// (`plan-k3-robot1.waypoints`, `plan-k3.mcap`).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Latitude and longitude (degrees) of the field's corner (0, 0), for plans whose scenario
    /// was not imported from longitude/latitude GeoJSON (MAVLink formats only).
    #[arg(long, value_name = "LAT,LON", allow_hyphen_values = true)]
    origin: Option<String>,
    /// Altitude of the MAVLink items above home, metres.
    #[arg(long, value_name = "METRES", default_value_t = DEFAULT_ALTITUDE)]
    altitude: f64,
    /// Sampling step of the MCAP poses and CSV rows, seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_DT)]
    dt: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum FormatArg {
    /// QGroundControl `.plan` JSON (MAVLink mission), one file per robot.
    QgcPlan,
    /// `QGC WPL 110` waypoint text (MAVLink mission), one file per robot.
    Waypoints,
    /// ROS 2 MCAP: `nav_msgs/msg/Path`, poses and visits per robot, one file.
    Mcap,
    /// CSV waypoints `agent,t,x,y,heading,turn_rate,role,node`, one file per robot.
    Csv,
}

impl From<FormatArg> for Format {
    fn from(format: FormatArg) -> Format {
        match format {
            FormatArg::QgcPlan => Format::QgcPlan,
            FormatArg::Waypoints => Format::Waypoints,
            FormatArg::Mcap => Format::Mcap,
            FormatArg::Csv => Format::Csv,
        }
    }
}

/// Runs `datamule export`: reads the plan, converts it, writes the files into `--out` and
/// prints one `wrote FILE` line per file.
///
/// # Errors
/// [`CliError::Usage`] for a malformed `--origin`, [`CliError::Export`] for what the plan or
/// options cannot give (no geographic reference, a bad `--dt`), [`CliError::Read`] /
/// [`CliError::Write`] naming the file or directory.
pub fn run_export(args: &ExportArgs, out: &mut impl Write) -> Result<(), CliError> {
    let origin = args.origin.as_deref().map(parse_origin).transpose()?;
    let plan = read_plan(&args.plan)?;
    let options = ExportOptions {
        origin,
        altitude: args.altitude,
        dt: args.dt,
        ..ExportOptions::default()
    };
    let stem = args
        .plan
        .file_stem()
        .map_or_else(|| "plan".to_string(), |s| s.to_string_lossy().into_owned());
    let files =
        export_plan(&plan, &stem, args.format.into(), &options).map_err(CliError::Export)?;
    std::fs::create_dir_all(&args.out).map_err(|source| write_error(&args.out, source))?;
    for file in &files {
        let path = args.out.join(&file.name);
        crate::atomic::write_atomic(&path, &file.bytes)
            .map_err(|source| write_error(&path, source))?;
        writeln!(out, "wrote {}", path.display()).map_err(CliError::Stdout)?;
    }
    Ok(())
}

/// `LAT,LON` in degrees.
fn parse_origin(text: &str) -> Result<LatLon, CliError> {
    let parsed = text.split_once(',').and_then(|(lat, lon)| {
        Some(LatLon {
            lat: lat.trim().parse().ok()?,
            lon: lon.trim().parse().ok()?,
        })
    });
    parsed.ok_or_else(|| {
        usage(format!(
            "--origin takes LAT,LON in degrees (e.g. 51.987982,5.663014), got `{text}`"
        ))
    })
}

fn write_error(path: &Path, source: std::io::Error) -> CliError {
    CliError::Write {
        path: path.display().to_string(),
        source,
    }
}
