//! Field metres → latitude/longitude for the MAVLink formats
//! ([`geo_projection`](crate::georef::geo_projection)): the scenario's own transverse Mercator
//! (fields `datamule import`ed from longitude/latitude) or one about `--origin`, both
//! `datamule_geojson`'s [`LocalProjection`](datamule_geojson::LocalProjection).

use datamule_format::{ProjectionKind, ScenarioFile};
use datamule_geojson::LocalProjection;

use crate::error::ExportError;

/// A latitude/longitude in degrees (WGS 84), in the order MAVLink writes them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatLon {
    /// Latitude, degrees north.
    pub lat: f64,
    /// Longitude, degrees east.
    pub lon: f64,
}

/// The map from field metres to latitude/longitude for `scenario`.
///
/// With `origin` (`--origin LAT,LON`) the field's corner `(0, 0)` is placed there, on a local
/// transverse Mercator about that point (the same projection `import` uses; over a field of a
/// few hundred metres it is the local tangent plane to a nanometre per metre). Without it, the
/// scenario's `geo` reference, which must be a transverse Mercator (a field imported from
/// longitude/latitude).
///
/// # Errors
/// [`ExportError::NoGeoReference`] naming `format` when neither serves (no `geo`, or a `geo`
/// in metres of a projected CRS, which this crate does not transform),
/// [`ExportError::Option`] for an origin that is not a latitude/longitude.
///
/// ```
/// use datamule_export::georef::{LatLon, geo_projection};
/// let scenario = datamule_format::ScenarioFile::from_ron_str(
///     "(field: (width: 50.0, height: 50.0), agents: [], end_nodes: [], sensors: [])", "<ron>")?;
/// assert!(geo_projection(&scenario, None, "waypoints").is_err());
/// let projection = geo_projection(&scenario, Some(LatLon { lat: 52.0, lon: 5.0 }), "waypoints")?;
/// let corner = projection.inverse([0.0, 0.0])?;
/// assert!((corner[0] - 5.0).abs() < 1e-9 && (corner[1] - 52.0).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn geo_projection(
    scenario: &ScenarioFile,
    origin: Option<LatLon>,
    format: &'static str,
) -> Result<LocalProjection, ExportError> {
    let reference_error = |source| ExportError::Projection {
        robot: 0,
        segment: 0,
        source: Box::new(source),
    };
    if let Some(LatLon { lat, lon }) = origin {
        if !(lat.is_finite() && lon.is_finite() && lat.abs() < 90.0 && lon.abs() <= 180.0) {
            return Err(ExportError::Option {
                name: "--origin",
                expected: "LAT,LON in degrees (|LAT| < 90, |LON| <= 180)",
                value: format!("{lat},{lon}"),
            });
        }
        return LocalProjection::transverse_mercator([lon, lat], [0.0, 0.0])
            .map_err(reference_error);
    }
    match &scenario.geo {
        None => Err(ExportError::NoGeoReference {
            format,
            reason: "no `geo` section: the field was not imported from GeoJSON",
        }),
        Some(reference) if reference.projection == ProjectionKind::Metres => {
            Err(ExportError::NoGeoReference {
                format,
                reason: "its `geo` is in metres of a projected CRS, which is not transformed",
            })
        }
        Some(reference) => LocalProjection::new(reference.clone()).map_err(reference_error),
    }
}

/// The latitude/longitude of field point `point` on `segment` (from 1) of `robot` (from 1).
///
/// # Errors
/// [`ExportError::Projection`] naming the robot and segment.
pub fn lat_lon(
    projection: &LocalProjection,
    point: [f64; 2],
    robot: usize,
    segment: usize,
) -> Result<LatLon, ExportError> {
    let [lon, lat] = projection
        .inverse(point)
        .map_err(|source| ExportError::Projection {
            robot,
            segment,
            source: Box::new(source),
        })?;
    Ok(LatLon { lat, lon })
}
