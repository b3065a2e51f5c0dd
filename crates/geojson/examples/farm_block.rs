//! Writes `scenarios/farm-block.geojson`: a made-up but real-looking experimental farm block
//! (420 m × 300 m near Wageningen, the Netherlands) with a farmyard, greenhouses, ponds, tree
//! rows and cottages (33 obstacles), 44 soil sensors on a jittered grid, five start nodes on the
//! machinery lane and one end node at the farm office.
//!
//! ```text
//! cargo run -p datamule-geojson --example farm_block > scenarios/farm-block.geojson
//! ```
//!
//! The layout is drawn in local metres and mapped to longitude/latitude with the crate's own
//! transverse Mercator; the sensors' jitter, radii, senses and priorities come from a seeded
//! ChaCha8 generator, so the file is the same on every run.

use std::f64::consts::TAU;

use datamule_geojson::LocalProjection;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

/// The site's centre, `[longitude, latitude]`.
const CENTRE: [f64; 2] = [5.6630, 51.9880];
const WIDTH: f64 = 420.0;
const HEIGHT: f64 = 300.0;

fn rectangle(c: [f64; 2], w: f64, h: f64, angle: f64) -> Vec<[f64; 2]> {
    let (s, k) = angle.sin_cos();
    [[-w, -h], [w, -h], [w, h], [-w, h]]
        .iter()
        .map(|[x, y]| [c[0] + (x * k - y * s) / 2.0, c[1] + (x * s + y * k) / 2.0])
        .collect()
}

fn ellipse(c: [f64; 2], w: f64, h: f64, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let a = TAU * i as f64 / n as f64;
            [c[0] + w / 2.0 * a.cos(), c[1] + h / 2.0 * a.sin()]
        })
        .collect()
}

fn obstacles() -> Vec<(&'static str, &'static str, Vec<[f64; 2]>)> {
    let mut list = vec![
        ("barn", "barn A", rectangle([45.0, 45.0], 34.0, 16.0, 0.05)),
        ("barn", "barn B", rectangle([45.0, 80.0], 34.0, 14.0, 0.05)),
        (
            "barn",
            "machine shed",
            vec![
                [84.0, 28.0],
                [108.0, 28.0],
                [108.0, 36.0],
                [94.0, 36.0],
                [94.0, 54.0],
                [84.0, 54.0],
            ],
        ),
        ("silo", "silo 1", ellipse([92.0, 78.0], 8.0, 8.0, 8)),
        ("silo", "silo 2", ellipse([106.0, 78.0], 8.0, 8.0, 8)),
        (
            "barn",
            "dairy shed",
            rectangle([128.0, 50.0], 18.0, 26.0, 0.0),
        ),
        (
            "building",
            "manure store",
            rectangle([128.0, 92.0], 14.0, 10.0, 0.0),
        ),
        ("water", "pond", ellipse([200.0, 160.0], 24.0, 16.0, 10)),
        ("water", "east pond", ellipse([382.0, 95.0], 18.0, 14.0, 10)),
        (
            "water",
            "duck pond",
            ellipse([150.0, 250.0], 16.0, 12.0, 10),
        ),
        (
            "tree_row",
            "hedge 1",
            rectangle([205.0, 130.0], 90.0, 3.0, 0.0),
        ),
        (
            "tree_row",
            "hedge 2",
            rectangle([250.0, 60.0], 3.0, 70.0, 0.0),
        ),
        (
            "tree_row",
            "hedge 3",
            rectangle([65.0, 190.0], 90.0, 3.0, 0.0),
        ),
        (
            "tree_row",
            "poplars",
            rectangle([405.0, 180.0], 3.0, 60.0, 0.0),
        ),
        (
            "tree_row",
            "willows",
            rectangle([330.0, 140.0], 60.0, 3.0, 0.5),
        ),
        (
            "tree_row",
            "hedge 4",
            rectangle([60.0, 150.0], 50.0, 3.0, -0.2),
        ),
        (
            "house",
            "cottage 1",
            rectangle([165.0, 60.0], 12.0, 9.0, 0.0),
        ),
        (
            "house",
            "cottage 2",
            rectangle([190.0, 62.0], 12.0, 9.0, 0.1),
        ),
        (
            "house",
            "cottage 3",
            rectangle([214.0, 58.0], 10.0, 10.0, 0.0),
        ),
        (
            "building",
            "pump house",
            rectangle([215.0, 195.0], 6.0, 5.0, 0.0),
        ),
        (
            "building",
            "weather hut",
            rectangle([240.0, 262.0], 5.0, 5.0, 0.0),
        ),
        (
            "barn",
            "grain store",
            rectangle([60.0, 232.0], 24.0, 14.0, 0.0),
        ),
        (
            "solar",
            "solar array",
            rectangle([195.0, 282.0], 30.0, 8.0, 0.0),
        ),
    ];
    for (i, y) in [215.0, 240.0, 265.0].iter().enumerate() {
        for (j, x) in [295.0, 358.0].iter().enumerate() {
            let names = [
                "greenhouse 1",
                "greenhouse 2",
                "greenhouse 3",
                "greenhouse 4",
                "greenhouse 5",
                "greenhouse 6",
            ];
            list.push((
                "greenhouse",
                names[2 * i + j],
                rectangle([*x, *y], 44.0, 10.0, 0.0),
            ));
        }
    }
    for (name, c) in [
        ("oak", [300.0, 60.0]),
        ("ash", [320.0, 78.0]),
        ("lime", [340.0, 60.0]),
        ("elm", [320.0, 42.0]),
    ] {
        list.push(("tree", name, ellipse(c, 6.0, 6.0, 8)));
    }
    list
}

/// The distance from `p` to a polygon (0 inside).
fn distance(p: [f64; 2], polygon: &[[f64; 2]]) -> f64 {
    let n = polygon.len();
    let mut inside = false;
    let mut best = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            inside = !inside;
        }
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
        best = best.min((p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy));
    }
    if inside { 0.0 } else { best }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let projection = LocalProjection::transverse_mercator(CENTRE, [-WIDTH / 2.0, -HEIGHT / 2.0])?;
    let lon_lat = |p: [f64; 2]| -> Result<Value, Box<dyn std::error::Error>> {
        let q = projection.inverse(p)?;
        Ok(json!([
            (q[0] * 1e7).round() / 1e7,
            (q[1] * 1e7).round() / 1e7
        ]))
    };
    let obstacles = obstacles();
    let mut features = Vec::new();
    for (kind, name, ring) in &obstacles {
        let mut ring: Vec<Value> = ring.iter().map(|&p| lon_lat(p)).collect::<Result<_, _>>()?;
        ring.push(ring[0].clone());
        features.push(
            json!({"type": "Feature", "properties": {"name": name, "landuse": kind},
            "geometry": {"type": "Polygon", "coordinates": [ring]}}),
        );
    }
    let mut circles: Vec<([f64; 2], f64)> = Vec::new();
    let clear = |p: [f64; 2], r: f64, circles: &[([f64; 2], f64)]| {
        obstacles
            .iter()
            .all(|(_, _, ring)| distance(p, ring) > r + 4.0)
            && circles
                .iter()
                .all(|(q, s)| (p[0] - q[0]).hypot(p[1] - q[1]) > r + s + 3.0)
            && p[0] > r + 2.0
            && p[1] > r + 2.0
            && p[0] < WIDTH - r - 2.0
            && p[1] < HEIGHT - r - 2.0
    };
    let mut node = |role: &str,
                    p: [f64; 2],
                    mut properties: Value,
                    circles: &mut Vec<([f64; 2], f64)>|
     -> Result<(), Box<dyn std::error::Error>> {
        let r = properties["radius"].as_f64().unwrap_or(5.0);
        assert!(clear(p, r, circles), "{role} at {p:?} is not clear");
        circles.push((p, r));
        properties["role"] = json!(role);
        features.push(json!({"type": "Feature", "properties": properties,
            "geometry": {"type": "Point", "coordinates": lon_lat(p)?}}));
        Ok(())
    };
    for (i, x) in [230.0, 262.0, 294.0, 326.0, 358.0].iter().enumerate() {
        let rotation = if i % 2 == 0 { "ccw" } else { "cw" };
        node(
            "start",
            [*x, 10.0],
            json!({"id": format!("S{}", i + 1), "radius": 4.0, "rotation": rotation, "start_angle": 1.57}),
            &mut circles,
        )?;
    }
    node(
        "end",
        [75.0, 115.0],
        json!({"id": "E1", "name": "farm office", "radius": 5.0, "rotation": "ccw"}),
        &mut circles,
    )?;
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let mut sensors = 0;
    for row in 0..6 {
        for column in 0..9 {
            let base = [
                25.0 + 46.0 * f64::from(column),
                30.0 + 48.0 * f64::from(row),
            ];
            let radius = (rng.random_range(4.0..8.0_f64) * 10.0).round() / 10.0;
            let rotation = if rng.random_bool(0.5) { "cw" } else { "ccw" };
            let priority = if rng.random_bool(0.25) { 1 } else { 2 };
            let angle = (rng.random_range(0.0..TAU) * 100.0).round() / 100.0;
            // Up to 40 tries to find a clear place near the grid point.
            for _ in 0..40 {
                let p = [
                    base[0] + rng.random_range(-14.0..14.0),
                    base[1] + rng.random_range(-14.0..14.0),
                ];
                let p = [(p[0] * 10.0).round() / 10.0, (p[1] * 10.0).round() / 10.0];
                if clear(p, radius, &circles) {
                    let properties = json!({"radius": radius, "rotation": rotation, "initial_angle": angle, "priority": priority});
                    node("sensor", p, properties, &mut circles)?;
                    sensors += 1;
                    break;
                }
            }
        }
    }
    assert!(sensors >= 40, "only {sensors} sensors placed");
    let lines: Vec<String> = features.iter().map(Value::to_string).collect();
    println!(
        "{{\"type\":\"FeatureCollection\",\"name\":\"farm block: 33 obstacles, {sensors} sensors, 5 starts, 1 end (made up, near Wageningen)\",\"features\":[\n{}\n]}}",
        lines.join(",\n")
    );
    Ok(())
}
