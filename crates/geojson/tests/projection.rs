//! The transverse Mercator's distance error against the WGS 84 geodesic distance (Karney's
//! algorithm, geographiclib): within the stated bound, and the bound is of the right size.

use datamule_geojson::LocalProjection;
use datamule_geojson::projection::relative_distance_bound;
use geographiclib_rs::{Geodesic, InverseGeodesic};

/// proj4rs and geographiclib are each accurate to nanometres; this covers both.
const NUMERIC: f64 = 1e-6;

fn geodesic(a: [f64; 2], b: [f64; 2]) -> f64 {
    Geodesic::wgs84().inverse(a[1], a[0], b[1], b[0])
}

/// Checks every pair of `points` (longitude/latitude): `s ≤ d ≤ (1 + bound) s`; returns the
/// largest relative error seen.
fn check(projection: &LocalProjection, points: &[[f64; 2]], bound: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for (i, a) in points.iter().enumerate() {
        for b in &points[i + 1..] {
            let s = geodesic(*a, *b);
            let (p, q) = (
                projection.forward(*a).expect("ok"),
                projection.forward(*b).expect("ok"),
            );
            let d = (p[0] - q[0]).hypot(p[1] - q[1]);
            assert!(
                d >= s - NUMERIC,
                "{a:?}-{b:?}: projected {d} < geodesic {s}"
            );
            assert!(
                d <= s * (1.0 + bound) + NUMERIC,
                "{a:?}-{b:?}: {d} vs {s}, bound {bound}"
            );
            worst = worst.max((d - s) / s);
        }
    }
    worst
}

#[test]
fn the_farm_block_is_within_its_bound() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/farm-block.geojson"
    ))
    .expect("fixture");
    let imported =
        datamule_geojson::import_str(&text, "farm", &Default::default()).expect("imports");
    let bound = imported.relative_error;
    // A 426 m wide field: the bound is below a nanometre per metre.
    assert!(bound > 0.0 && bound < 1e-9, "{bound}");
    let json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let points: Vec<[f64; 2]> = json["features"]
        .as_array()
        .expect("features")
        .iter()
        .filter(|f| f["geometry"]["type"] == "Point")
        .map(|f| {
            let c = &f["geometry"]["coordinates"];
            [c[0].as_f64().expect("lon"), c[1].as_f64().expect("lat")]
        })
        .collect();
    assert!(points.len() > 40);
    check(&imported.projection, &points, bound);
}

#[test]
fn the_bound_holds_and_is_tight_on_a_field_200_km_wide() {
    let origin = [5.66, 51.99];
    let projection = LocalProjection::transverse_mercator(origin, [0.0, 0.0]).expect("ok");
    // Points up to 100 km east and west of the central meridian (about 1.46° of longitude).
    let mut points = Vec::new();
    for i in -4..=4 {
        for j in -2..=2 {
            points.push([
                origin[0] + 0.365 * f64::from(i),
                origin[1] + 0.3 * f64::from(j),
            ]);
        }
    }
    let east = projection
        .forward([origin[0] + 1.46, origin[1]])
        .expect("ok")[0];
    assert!((east - 100_000.0).abs() < 500.0, "{east}");
    let bound = relative_distance_bound(100_500.0);
    let worst = check(&projection, &points, bound);
    // A north-south pair at the eastern edge is stretched by nearly the whole bound.
    assert!(worst > 0.8 * bound, "worst {worst}, bound {bound}");
}
