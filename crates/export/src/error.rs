//! Why an export failed ([`ExportError`](crate::error::ExportError)), naming the robot and
//! segment (both counted from 1, as the file names and figures count them).

use datamule_geojson::GeoJsonError;

/// Why a plan could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The format needs latitude/longitude but the plan's scenario has no geographic reference
    /// and no origin was given: pass `--origin LAT,LON` (the field's corner `(0, 0)` there), or
    /// plan a field `datamule import`ed from longitude/latitude GeoJSON.
    #[error(
        "{format} needs latitude/longitude, but the plan's scenario has no geographic reference \
         ({reason}); give --origin LAT,LON, the position of the field's corner (0, 0)"
    )]
    NoGeoReference {
        /// The format asked for (`waypoints`, `qgc-plan`).
        format: &'static str,
        /// Why the scenario's own reference does not serve.
        reason: &'static str,
    },
    /// An option is out of range: the message names it and what it takes.
    #[error("{name} must be {expected}, got {value}")]
    Option {
        /// The option (`--altitude`, `--dt`, `--origin`).
        name: &'static str,
        /// What it takes.
        expected: &'static str,
        /// What it got.
        value: String,
    },
    /// A position of the plan could not be mapped to latitude/longitude (a reference that is
    /// not usable, or a point too far from the origin).
    #[error("robot {robot}, segment {segment}: cannot map to latitude/longitude")]
    Projection {
        /// The robot, from 1 (0 for the reference itself).
        robot: usize,
        /// The segment, from 1 (0 for the reference itself).
        segment: usize,
        /// Why (boxed: the GeoJSON errors are large).
        #[source]
        source: Box<GeoJsonError>,
    },
    /// A robot has no segments, so there is nothing to drive: re-plan the scenario.
    #[error("robot {robot} has no segments")]
    EmptyRobot {
        /// The robot, from 1.
        robot: usize,
    },
    /// A segment's numbers are not finite or its times run backwards: the plan file is damaged
    /// (check it with `datamule verify`).
    #[error("robot {robot}, segment {segment}: {problem}")]
    BadSegment {
        /// The robot, from 1.
        robot: usize,
        /// The segment, from 1.
        segment: usize,
        /// What is wrong.
        problem: &'static str,
    },
    /// Sampling every `dt` seconds would give more than
    /// [`MAX_SAMPLES`](crate::sample::MAX_SAMPLES) samples for a robot: use a larger `--dt`.
    #[error(
        "robot {robot}: sampled every {dt} s over {duration} s it would have {samples:.3e} \
         samples, more than the cap of {cap}; use --dt {suggested} or more"
    )]
    TooManySamples {
        /// The robot, from 1.
        robot: usize,
        /// The samples asked for.
        samples: f64,
        /// [`MAX_SAMPLES`](crate::sample::MAX_SAMPLES).
        cap: u64,
        /// The step, seconds.
        dt: f64,
        /// The robot's plan duration, seconds.
        duration: f64,
        /// A step that fits: the power of ten at or above the smallest one, seconds.
        suggested: f64,
    },
    /// The MCAP writer failed (a bug: it writes into memory).
    #[error("writing the MCAP file failed")]
    Mcap(#[source] Box<mcap::McapError>),
}
