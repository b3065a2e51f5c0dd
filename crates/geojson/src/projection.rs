//! The map between input coordinates and a field's metres:
//! [`LocalProjection`](crate::projection::LocalProjection).
//!
//! Longitude/latitude (RFC 7946, WGS 84) is projected by a transverse Mercator on the WGS 84
//! ellipsoid (proj4rs' exact Poder/Engsager algorithm) with scale 1 on the central meridian
//! through the field's centre and zero northing at the centre's latitude, then shifted so that
//! the field starts at `(0, 0)`. Positions already in metres are only shifted.
//!
//! **Error.** The transverse Mercator's point scale is `k ≥ 1`, equal to 1 on the central
//! meridian and growing as `k − 1 ≈ E² / (2 ρ ν)` with the easting `E` (ρ, ν the ellipsoid's
//! radii of curvature, both at least `b²/a` = 6 335 439 m). So the projected distance `d` of two
//! field points and their geodesic distance `s` satisfy `s ≤ d ≤ k_max · s`: the relative error
//! is at most [`relative_distance_bound`](crate::projection::relative_distance_bound)`(w) = 1.01 · w² / (2 (b²/a)²)` for a field reaching
//! `w` metres east or west of the central meridian (the factor 1.01 covers the higher-order
//! terms for `w` up to 500 km). A 1 km wide field (`w` = 500 m) is off by at most 3.2 nm per metre.

use datamule_format::{GeoReference, ProjectionKind};
use proj4rs::Proj;
use proj4rs::adaptors::transform_xy;

use crate::error::GeoJsonError;

/// WGS 84 semi-major axis `a`, metres.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS 84 flattening `f`.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// The smallest radius of curvature of the WGS 84 ellipsoid, `b² / a` (the meridian's at the
/// equator), metres.
pub fn min_radius_of_curvature() -> f64 {
    let b = WGS84_A * (1.0 - WGS84_F);
    b * b / WGS84_A
}

/// The bound on the relative distance error of the transverse Mercator over a field that
/// reaches `half_width` metres east or west of the central meridian (see the module docs).
///
/// ```
/// let bound = datamule_geojson::projection::relative_distance_bound(500.0);
/// assert!(bound < 3.2e-9 && bound > 3.0e-9);
/// ```
pub fn relative_distance_bound(half_width: f64) -> f64 {
    let r = min_radius_of_curvature();
    1.01 * half_width * half_width / (2.0 * r * r)
}

/// A map from input coordinates (longitude/latitude degrees, or metres) to field metres and
/// back, built from a scenario's [`GeoReference`].
///
/// ```
/// use datamule_geojson::projection::LocalProjection;
/// let projection = LocalProjection::transverse_mercator([-1.25, 51.75], [0.0, 0.0])?;
/// let field = projection.forward([-1.25, 51.75])?;
/// assert!(field[0].abs() < 1e-6 && field[1].abs() < 1e-6); // the origin maps to (0, 0)
/// let back = projection.inverse([100.0, 50.0])?;
/// let again = projection.forward(back)?;
/// assert!((again[0] - 100.0).abs() < 1e-6 && (again[1] - 50.0).abs() < 1e-6);
/// # Ok::<(), datamule_geojson::GeoJsonError>(())
/// ```
#[derive(Clone)]
pub struct LocalProjection {
    reference: GeoReference,
    /// `(longitude/latitude, transverse Mercator)` for a projection, none for metres.
    projs: Option<(Proj, Proj)>,
}

impl std::fmt::Debug for LocalProjection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LocalProjection")
            .field("reference", &self.reference)
            .finish()
    }
}

impl LocalProjection {
    /// A transverse Mercator about `origin` (`[longitude, latitude]`, degrees), the field's
    /// corner at projected `offset`.
    ///
    /// # Errors
    /// [`GeoJsonError::Reference`] for an origin that is not a finite longitude/latitude.
    pub fn transverse_mercator(
        origin: [f64; 2],
        offset: [f64; 2],
    ) -> Result<LocalProjection, GeoJsonError> {
        LocalProjection::new(GeoReference {
            projection: ProjectionKind::TransverseMercator,
            origin: Some(origin),
            offset,
            crs: None,
        })
    }

    /// Input already in metres (named `crs`, if known), the field's corner at `offset`.
    pub fn metres(offset: [f64; 2], crs: Option<String>) -> LocalProjection {
        LocalProjection {
            reference: GeoReference {
                projection: ProjectionKind::Metres,
                origin: None,
                offset,
                crs,
            },
            projs: None,
        }
    }

    /// The projection a scenario's `geo` reference records.
    ///
    /// # Errors
    /// [`GeoJsonError::Reference`] when a transverse Mercator has no origin, or a number is not
    /// finite or out of range.
    pub fn new(reference: GeoReference) -> Result<LocalProjection, GeoJsonError> {
        if !reference.offset.iter().all(|v| v.is_finite()) {
            return Err(GeoJsonError::Reference(format!(
                "offset {:?} is not finite",
                reference.offset
            )));
        }
        let projs = match reference.projection {
            ProjectionKind::Metres => None,
            ProjectionKind::TransverseMercator => {
                let [lon, lat] = reference.origin.ok_or_else(|| {
                    GeoJsonError::Reference(
                        "a transverse_mercator reference needs an origin [lon, lat]".into(),
                    )
                })?;
                if !(lon.is_finite() && lat.is_finite() && lon.abs() <= 180.0 && lat.abs() < 90.0) {
                    return Err(GeoJsonError::Reference(format!(
                        "origin [{lon}, {lat}] is not a longitude/latitude"
                    )));
                }
                let geographic = Proj::from_proj_string("+proj=longlat +ellps=WGS84 +no_defs")
                    .map_err(|e| GeoJsonError::Reference(e.to_string()))?;
                let tmerc = Proj::from_proj_string(&format!(
                    "+proj=tmerc +lat_0={lat} +lon_0={lon} +k_0=1 +x_0=0 +y_0=0 +ellps=WGS84 \
                     +units=m +no_defs"
                ))
                .map_err(|e| GeoJsonError::Reference(e.to_string()))?;
                Some((geographic, tmerc))
            }
        };
        Ok(LocalProjection { reference, projs })
    }

    /// The reference to record in the scenario (`geo`).
    pub fn reference(&self) -> &GeoReference {
        &self.reference
    }

    /// Whether input positions are longitude/latitude (else metres).
    pub fn is_lon_lat(&self) -> bool {
        self.projs.is_some()
    }

    /// The projected position (metres, before the shift) of an input position.
    ///
    /// # Errors
    /// [`GeoJsonError::Reference`] when the position cannot be projected.
    pub fn project(&self, input: [f64; 2]) -> Result<[f64; 2], GeoJsonError> {
        match &self.projs {
            None => Ok(input),
            Some((geographic, tmerc)) => {
                let (x, y) = transform_xy(
                    geographic,
                    tmerc,
                    input[0].to_radians(),
                    input[1].to_radians(),
                )
                .map_err(|e| GeoJsonError::Reference(format!("{input:?}: {e}")))?;
                finite([x, y], input)
            }
        }
    }

    /// The field position of an input position: projected, then shifted by the offset.
    ///
    /// # Errors
    /// [`GeoJsonError::Reference`] when the position cannot be projected.
    pub fn forward(&self, input: [f64; 2]) -> Result<[f64; 2], GeoJsonError> {
        let [x, y] = self.project(input)?;
        Ok([x - self.reference.offset[0], y - self.reference.offset[1]])
    }

    /// The input position (longitude/latitude degrees, or metres) of a field position.
    ///
    /// # Errors
    /// [`GeoJsonError::Reference`] when the position cannot be mapped back.
    pub fn inverse(&self, field: [f64; 2]) -> Result<[f64; 2], GeoJsonError> {
        let projected = [
            field[0] + self.reference.offset[0],
            field[1] + self.reference.offset[1],
        ];
        match &self.projs {
            None => Ok(projected),
            Some((geographic, tmerc)) => {
                let (lon, lat) = transform_xy(tmerc, geographic, projected[0], projected[1])
                    .map_err(|e| GeoJsonError::Reference(format!("{field:?}: {e}")))?;
                finite([lon.to_degrees(), lat.to_degrees()], field)
            }
        }
    }

    /// The bound on the relative distance error over a field `width` metres wide
    /// ([`relative_distance_bound`] of its largest distance from the central meridian; 0 for
    /// metres).
    pub fn relative_error_over(&self, width: f64) -> f64 {
        if self.projs.is_none() {
            return 0.0;
        }
        let west = self.reference.offset[0];
        let east = west + width;
        relative_distance_bound(west.abs().max(east.abs()))
    }
}

fn finite(point: [f64; 2], from: [f64; 2]) -> Result<[f64; 2], GeoJsonError> {
    if point.iter().all(|v| v.is_finite()) {
        Ok(point)
    } else {
        Err(GeoJsonError::Reference(format!(
            "{from:?} has no finite image"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_undoes_forward_within_1e_9_relative() {
        let projection =
            LocalProjection::transverse_mercator([10.75, 59.9], [-400.0, -300.0]).expect("ok");
        for i in 0..50 {
            let t = f64::from(i) / 49.0;
            let input = [10.74 + 0.02 * t, 59.895 + 0.01 * (1.0 - t) * t * 4.0];
            let back = projection
                .inverse(projection.forward(input).expect("projects"))
                .expect("inverts");
            for (a, b) in back.iter().zip(input) {
                assert!((a - b).abs() <= 1e-9 * b.abs(), "{back:?} vs {input:?}");
            }
            let field = [800.0 * t, 600.0 * (1.0 - t)];
            let again = projection
                .forward(projection.inverse(field).expect("inverts"))
                .expect("projects");
            for (a, b) in again.iter().zip(field) {
                assert!(
                    (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                    "{again:?} vs {field:?}"
                );
            }
        }
    }

    #[test]
    fn the_origin_maps_to_minus_the_offset_and_north_is_up() {
        let projection =
            LocalProjection::transverse_mercator([-3.5, 40.4], [-100.0, -50.0]).expect("ok");
        let origin = projection.forward([-3.5, 40.4]).expect("projects");
        assert!((origin[0] - 100.0).abs() < 1e-6 && (origin[1] - 50.0).abs() < 1e-6);
        let north = projection.forward([-3.5, 40.401]).expect("projects");
        let east = projection.forward([-3.499, 40.4]).expect("projects");
        // 0.001° of latitude is about 111 m, of longitude about 85 m at 40.4° N.
        assert!((north[1] - origin[1] - 111.0).abs() < 1.0, "{north:?}");
        assert!((east[0] - origin[0] - 84.8).abs() < 1.0, "{east:?}");
        assert!((north[0] - origin[0]).abs() < 1e-6);
    }

    #[test]
    fn metres_are_only_shifted() {
        let projection = LocalProjection::metres([500_000.0, 4_000_000.0], None);
        let field = projection.forward([500_010.0, 4_000_020.5]).expect("ok");
        assert_eq!(field, [10.0, 20.5]);
        assert_eq!(
            projection.inverse(field).expect("ok"),
            [500_010.0, 4_000_020.5]
        );
        assert_eq!(projection.relative_error_over(1e4), 0.0);
    }

    #[test]
    fn a_bad_reference_is_an_error() {
        let mut reference = LocalProjection::transverse_mercator([0.0, 0.0], [0.0, 0.0])
            .expect("ok")
            .reference()
            .clone();
        reference.origin = None;
        assert!(matches!(
            LocalProjection::new(reference.clone()),
            Err(GeoJsonError::Reference(m)) if m.contains("origin")
        ));
        reference.origin = Some([200.0, 0.0]);
        assert!(LocalProjection::new(reference.clone()).is_err());
        reference.origin = Some([0.0, 0.0]);
        reference.offset = [f64::NAN, 0.0];
        assert!(LocalProjection::new(reference).is_err());
    }
}
