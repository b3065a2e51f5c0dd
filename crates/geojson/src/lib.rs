//! datamule-geojson: fields from GIS files in, plans back onto the map out.
//!
//! - [`import_str`]: a GeoJSON FeatureCollection → a [`ScenarioFile`](datamule_format::ScenarioFile).
//!   Points with a `role` (`sensor`, `start`, `end`) are nodes, Polygons obstacles;
//!   longitude/latitude is projected by a local transverse Mercator
//!   ([`LocalProjection`]), recorded in the scenario's `geo`.
//! - [`plan_geojson`]: a [`PlanFile`](datamule_format::PlanFile) → GeoJSON: each agent's path as
//!   a LineString (arcs within a chord error), the visits as Points, the nodes and obstacles, in
//!   the input's coordinates.
//! - [`GeoJsonError`]: what is wrong, naming the feature (1-based, with its id or name).
//!
//! The format, the projection and its error are documented in `docs/geojson.md`.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

/// The collection's coordinate reference system.
mod crs;
/// Errors naming the feature.
pub mod error;
/// Plan → GeoJSON.
pub mod export;
/// GeoJSON → scenario.
pub mod import;
/// Checks of obstacle rings.
mod polygon;
/// Input coordinates ↔ field metres.
pub mod projection;
/// Typed node properties.
mod properties;

pub use crs::CrsChoice;
pub use error::{FeatureProblem, FeatureRef, GeoJsonError};
pub use export::{DEFAULT_CHORD_ERROR, ExportOptions, plan_geojson};
pub use import::{DEFAULT_MARGIN, DEFAULT_RADIUS, ImportOptions, Imported, import_str};
pub use projection::LocalProjection;
