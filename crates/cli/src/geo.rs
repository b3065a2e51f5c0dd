//! `datamule import` (GeoJSON → scenario) and the `--geojson` output of `plan` and `draw`; the
//! conversions are the `datamule-geojson` crate's.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use datamule::{PlanFile, Scenario, ScenarioError};
use datamule_geojson::{
    CrsChoice, DEFAULT_CHORD_ERROR, DEFAULT_MARGIN, DEFAULT_RADIUS, ExportOptions, ImportOptions,
};

use crate::error::CliError;

/// The arguments of `datamule import`.
#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The GeoJSON FeatureCollection: Points with a `role` (sensor, start, end) are nodes,
    /// Polygons obstacles (see docs/geojson.md).
    field: PathBuf,
    /// The scenario to write [default: FIELD with the extension .ron]; `.json` writes JSON.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// How coordinates are read: `auto` follows the file's `crs` member (longitude/latitude
    /// without one, RFC 7946), `lonlat` projects them, `metres` reads a projected CRS as is.
    #[arg(long, value_enum, default_value = "auto")]
    crs: CrsArg,
    /// Metres added on every side of the bounding box of the nodes' circles and the obstacles.
    #[arg(long, value_name = "METRES", default_value_t = DEFAULT_MARGIN)]
    margin: f64,
    /// The radius of nodes without a `radius` property, metres.
    #[arg(long, value_name = "METRES", default_value_t = DEFAULT_RADIUS)]
    radius: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum CrsArg {
    /// From the file's `crs` member (longitude/latitude when it has none).
    Auto,
    /// Longitude/latitude degrees (WGS 84), projected to metres.
    Lonlat,
    /// Metres of a projected CRS, read as they are.
    Metres,
}

/// The `--geojson` options of `plan` and `draw`.
#[derive(Debug, Args, Clone)]
pub struct GeoJsonArgs {
    /// Also write `<plan>.geojson` beside each plan: the paths as LineStrings, the visits as
    /// Points, the nodes and obstacles, in the coordinates the scenario was imported from.
    #[arg(long)]
    pub geojson: bool,
    /// The largest distance between an arc and the chords that draw it in --geojson, metres.
    #[arg(long, value_name = "METRES", default_value_t = DEFAULT_CHORD_ERROR)]
    pub chord_error: f64,
    /// Write only the paths and visits in --geojson, not the nodes and obstacles.
    #[arg(long)]
    pub geojson_paths_only: bool,
}

impl Default for GeoJsonArgs {
    fn default() -> Self {
        GeoJsonArgs {
            geojson: false,
            chord_error: DEFAULT_CHORD_ERROR,
            geojson_paths_only: false,
        }
    }
}

impl GeoJsonArgs {
    /// Writes `dir/{stem}.geojson` when `--geojson` is given; returns the path written.
    pub(crate) fn write(
        &self,
        plan: &PlanFile,
        dir: &Path,
        stem: &str,
    ) -> Result<Option<PathBuf>, CliError> {
        if !self.geojson {
            return Ok(None);
        }
        let options = ExportOptions {
            chord_error: self.chord_error,
            scenario: !self.geojson_paths_only,
        };
        let text = datamule_geojson::plan_geojson(plan, &options).map_err(CliError::GeoJson)?;
        let path = dir.join(format!("{stem}.geojson"));
        crate::atomic::write_atomic(&path, text).map_err(|source| CliError::Write {
            path: path.display().to_string(),
            source,
        })?;
        Ok(Some(path))
    }

    /// Checks `--chord-error` before any planning.
    pub(crate) fn check(&self) -> Result<(), CliError> {
        if self.chord_error.is_finite() && self.chord_error > 0.0 {
            Ok(())
        } else {
            Err(crate::error::usage(format!(
                "--chord-error must be a positive number of metres, got {}",
                self.chord_error
            )))
        }
    }
}

/// `datamule import`: reads the GeoJSON, validates the scenario and writes it.
pub(crate) fn run_import(args: &ImportArgs, out: &mut impl Write) -> Result<(), CliError> {
    let origin = args.field.display().to_string();
    let text = std::fs::read_to_string(&args.field).map_err(|source| CliError::Read {
        path: origin.clone(),
        source,
    })?;
    let options = ImportOptions {
        crs: match args.crs {
            CrsArg::Auto => CrsChoice::Auto,
            CrsArg::Lonlat => CrsChoice::LonLat,
            CrsArg::Metres => CrsChoice::Metres,
        },
        margin: args.margin,
        radius: args.radius,
    };
    let imported =
        datamule_geojson::import_str(&text, &origin, &options).map_err(CliError::GeoJson)?;
    let model = imported.scenario;
    Scenario::from_file_model(model.clone()).map_err(|error| match error {
        ScenarioError::Invalid(problems) => CliError::InvalidScenario {
            origin: format!("the scenario imported from {origin}"),
            problems,
        },
        other => CliError::Scenario(other),
    })?;
    let path = args
        .out
        .clone()
        .unwrap_or_else(|| args.field.with_extension("ron"));
    let projection = match &model.geo.as_ref().and_then(|geo| geo.origin) {
        Some([lon, lat]) => format!(
            "transverse Mercator about ({lon}, {lat}); distances within {:.1e} relative of the \
             ellipsoid's",
            imported.relative_error
        ),
        None => "metres, shifted".to_string(),
    };
    let text = match datamule::Format::detect(Some(&path), "") {
        datamule::Format::Json => model.to_json_string(),
        datamule::Format::Ron => format!(
            "// Imported by `datamule import {}`: {projection}.\n{}",
            args.field.display(),
            model.to_ron_string()
        ),
    };
    crate::atomic::write_atomic(&path, text).map_err(|source| CliError::Write {
        path: path.display().to_string(),
        source,
    })?;
    let count = |n: usize, noun: &str| format!("{n} {noun}{}", if n == 1 { "" } else { "s" });
    writeln!(
        out,
        "wrote {}: {}, {}, {}, {}, field {} m x {} m; {projection}",
        path.display(),
        count(model.sensors.len(), "sensor node"),
        count(model.agents.len(), "start node"),
        count(model.end_nodes.len(), "end node"),
        count(model.obstacles.len(), "obstacle"),
        model.field.width,
        model.field.height,
    )
    .map_err(CliError::Stdout)
}
