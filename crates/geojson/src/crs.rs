//! Which coordinates a collection holds: its legacy `crs` member (GeoJSON 2008), the `--crs`
//! choice, and features that declare a different one.

use geojson::{Feature, JsonObject};
use serde_json::Value;

use crate::error::{FeatureProblem, GeoJsonError};

/// How to read coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CrsChoice {
    /// From the collection's `crs` member: longitude/latitude (RFC 7946) when it has none.
    #[default]
    Auto,
    /// Longitude/latitude degrees (WGS 84), projected.
    LonLat,
    /// Metres in a projected CRS, read as they are.
    Metres,
}

/// What the positions are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateKind {
    /// Longitude/latitude degrees (WGS 84).
    LonLat,
    /// Metres of a projected CRS.
    Metres,
}

/// The coordinate kind of a collection and the name of its declared crs, if any.
///
/// A `crs` member `{"type": "name", "properties": {"name": N}}` naming `EPSG:4326` or `CRS84`
/// (in any of the usual spellings) is longitude/latitude; any other EPSG code is taken as a
/// projected CRS in metres. `choice` must agree with a declared crs.
pub fn collection_crs(
    members: Option<&JsonObject>,
    choice: CrsChoice,
    origin: &str,
) -> Result<(CoordinateKind, Option<String>), GeoJsonError> {
    let error = |message: String| GeoJsonError::Crs {
        origin: origin.to_string(),
        message,
    };
    let declared = match members.and_then(|m| m.get("crs")) {
        None | Some(Value::Null) => None,
        Some(value) => Some(crs_name(value).ok_or_else(|| {
            error(format!(
                "the crs member {value} is not {{\"type\": \"name\", \"properties\": {{\"name\": ...}}}}"
            ))
        })?),
    };
    let declared_kind = match &declared {
        None => None,
        Some(name) => Some(kind_of(name).ok_or_else(|| {
            error(format!(
                "crs `{name}` is neither EPSG:4326/CRS84 (longitude/latitude) nor an EPSG code \
                 (a projected CRS in metres)"
            ))
        })?),
    };
    let kind = match (choice, declared_kind) {
        (CrsChoice::Auto, None) | (CrsChoice::LonLat, None) => CoordinateKind::LonLat,
        (CrsChoice::Metres, None) => CoordinateKind::Metres,
        (CrsChoice::Auto, Some(kind)) => kind,
        (CrsChoice::LonLat, Some(CoordinateKind::LonLat)) => CoordinateKind::LonLat,
        (CrsChoice::Metres, Some(CoordinateKind::Metres)) => CoordinateKind::Metres,
        (CrsChoice::LonLat, Some(CoordinateKind::Metres))
        | (CrsChoice::Metres, Some(CoordinateKind::LonLat)) => {
            return Err(error(format!(
                "--crs {} contradicts the file's crs `{}`",
                if choice == CrsChoice::LonLat {
                    "lonlat"
                } else {
                    "metres"
                },
                declared.unwrap_or_default()
            )));
        }
    };
    Ok((kind, declared))
}

/// A feature's own `crs` member must name the collection's.
pub fn feature_crs(feature: &Feature, collection: &Option<String>) -> Result<(), FeatureProblem> {
    let Some(value) = feature.foreign_members.as_ref().and_then(|m| m.get("crs")) else {
        return Ok(());
    };
    let found = crs_name(value).unwrap_or_else(|| value.to_string());
    let expected = collection
        .clone()
        .unwrap_or_else(|| "EPSG:4326 (RFC 7946)".to_string());
    let same = match (
        kind_of(&found),
        collection
            .as_deref()
            .map_or(Some(CoordinateKind::LonLat), kind_of),
    ) {
        (Some(CoordinateKind::LonLat), Some(CoordinateKind::LonLat)) => true,
        _ => {
            epsg_code(&found).is_some()
                && epsg_code(&found) == collection.as_deref().and_then(epsg_code)
        }
    };
    if same {
        Ok(())
    } else {
        Err(FeatureProblem::MixedCrs { found, expected })
    }
}

fn crs_name(value: &Value) -> Option<String> {
    match value.get("properties")?.get("name")? {
        Value::String(name) => Some(name.clone()),
        _ => None,
    }
}

fn kind_of(name: &str) -> Option<CoordinateKind> {
    if name.to_ascii_uppercase().ends_with("CRS84") {
        return Some(CoordinateKind::LonLat);
    }
    match epsg_code(name)? {
        4326 => Some(CoordinateKind::LonLat),
        _ => Some(CoordinateKind::Metres),
    }
}

/// The code of `EPSG:N`, `urn:ogc:def:crs:EPSG::N` or `http://www.opengis.net/def/crs/EPSG/0/N`.
fn epsg_code(name: &str) -> Option<u32> {
    let upper = name.to_ascii_uppercase();
    let position = upper.find("EPSG")?;
    let digits = upper[position + 4..].trim_start_matches([':', '/', '0']);
    let digits = if upper[position + 4..].contains("/0/") {
        upper.rsplit('/').next()?
    } else {
        digits
    };
    digits.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn members(json: &str) -> JsonObject {
        serde_json::from_str(json).expect("object")
    }

    #[test]
    fn epsg_codes_in_their_usual_spellings() {
        assert_eq!(epsg_code("EPSG:32630"), Some(32630));
        assert_eq!(epsg_code("urn:ogc:def:crs:EPSG::27700"), Some(27700));
        assert_eq!(
            epsg_code("http://www.opengis.net/def/crs/EPSG/0/3857"),
            Some(3857)
        );
        assert_eq!(
            kind_of("urn:ogc:def:crs:OGC:1.3:CRS84"),
            Some(CoordinateKind::LonLat)
        );
        assert_eq!(kind_of("EPSG:4326"), Some(CoordinateKind::LonLat));
        assert_eq!(kind_of("EPSG:32630"), Some(CoordinateKind::Metres));
        assert_eq!(kind_of("my local grid"), None);
    }

    #[test]
    fn the_choice_must_agree_with_the_declared_crs() {
        let utm = members(r#"{"crs": {"type": "name", "properties": {"name": "EPSG:32630"}}}"#);
        assert_eq!(
            collection_crs(Some(&utm), CrsChoice::Auto, "f").expect("ok"),
            (CoordinateKind::Metres, Some("EPSG:32630".to_string()))
        );
        assert!(collection_crs(Some(&utm), CrsChoice::Metres, "f").is_ok());
        let error = collection_crs(Some(&utm), CrsChoice::LonLat, "f").unwrap_err();
        assert!(error.to_string().contains("contradicts"), "{error}");
        assert_eq!(
            collection_crs(None, CrsChoice::Auto, "f").expect("ok").0,
            CoordinateKind::LonLat
        );
        assert_eq!(
            collection_crs(None, CrsChoice::Metres, "f").expect("ok").0,
            CoordinateKind::Metres
        );
        let odd = members(r#"{"crs": {"type": "name", "properties": {"name": "grid"}}}"#);
        assert!(collection_crs(Some(&odd), CrsChoice::Auto, "f").is_err());
    }
}
