//! The optional geographic reference of a scenario ([`GeoReference`]): how its field coordinates
//! map back to the coordinates of the GIS file it was imported from (`datamule import`), so
//! that plans can be written in the input's coordinates again.
//!
//! A field point `(x, y)` is `projected − offset`, where `projected` is the input position in
//! metres: the position itself for [`ProjectionKind::Metres`], or its transverse Mercator
//! easting and northing (WGS 84, scale 1, about `origin`) for
//! [`ProjectionKind::TransverseMercator`]. The projection is documented in `docs/geojson.md`.

use serde::{Deserialize, Serialize};

/// How a field maps to the coordinates it was imported from (`geo` in a scenario file).
///
/// ```
/// use datamule_format::{GeoReference, ProjectionKind};
/// let geo = GeoReference {
///     projection: ProjectionKind::TransverseMercator,
///     origin: Some([-1.25, 51.75]),
///     offset: [-150.0, -120.0],
///     crs: None,
/// };
/// let text = serde_json::to_string(&geo).unwrap();
/// assert_eq!(serde_json::from_str::<GeoReference>(&text).unwrap(), geo);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct GeoReference {
    /// How input positions become metres.
    pub projection: ProjectionKind,
    /// The projection's origin `[longitude, latitude]` in degrees (WGS 84): its central
    /// meridian and the latitude of zero northing. Required for `transverse_mercator`, absent
    /// for `metres`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<[f64; 2]>,
    /// The projected position of the field's corner `(0, 0)`, metres: a field point is the
    /// projected position minus `offset`.
    pub offset: [f64; 2],
    /// The name of the input's coordinate reference system when it was read as metres (e.g.
    /// `"EPSG:32630"`), written back into exported files (default: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crs: Option<String>,
}

/// How input positions become metres.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum ProjectionKind {
    /// Longitude and latitude (RFC 7946) projected by a transverse Mercator on the WGS 84
    /// ellipsoid, scale 1 on the central meridian through `origin`.
    TransverseMercator,
    /// The input was already in metres (a projected CRS): positions are only shifted.
    Metres,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ScenarioFile;
    use crate::scenario::tests::SMALL;

    #[test]
    fn geo_is_optional_and_not_written_when_absent() {
        let model = ScenarioFile::from_ron_str(SMALL, "<ron>").expect("valid");
        assert_eq!(model.geo, None);
        assert!(!model.to_json_string().contains("geo"));
        assert!(!model.to_ron_string().contains("geo"));
    }

    #[test]
    fn geo_round_trips_in_ron_and_json() {
        let mut model = ScenarioFile::from_ron_str(SMALL, "<ron>").expect("valid");
        model.geo = Some(GeoReference {
            projection: ProjectionKind::TransverseMercator,
            origin: Some([5.663014, 51.987982]),
            offset: [-213.464, -152.003],
            crs: None,
        });
        let ron = model.to_ron_string();
        assert!(ron.contains("projection: transverse_mercator"), "{ron}");
        assert_eq!(
            ScenarioFile::from_ron_str(&ron, "<ron>").expect("ron"),
            model
        );
        let json = model.to_json_string();
        assert_eq!(
            ScenarioFile::from_json_str(&json, "<json>").expect("json"),
            model
        );
        let metres = SMALL.replace(
            "solver:",
            "geo: (projection: metres, offset: (500000.0, 5760000.0), crs: \"EPSG:32631\"),\n    solver:",
        );
        let read = ScenarioFile::from_ron_str(&metres, "<ron>").expect("ron");
        let geo = read.geo.expect("read");
        assert_eq!((geo.projection, geo.origin), (ProjectionKind::Metres, None));
        assert_eq!(geo.crs.as_deref(), Some("EPSG:32631"));
    }
}
