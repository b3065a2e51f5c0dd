//! The farm-block fixture imported, planned (paper preset, small k) and exported: the exported
//! paths re-projected lie on the plan's path, the densified arcs stay within the chord error of
//! the true arcs, and the nodes and obstacles come back at their input coordinates.

use std::path::Path;

use datamule::{PlanOptions, Scenario};
use datamule_format::{PlanFile, SegmentRecord};
use datamule_geojson::{ExportOptions, ImportOptions, LocalProjection, import_str, plan_geojson};
use serde_json::Value;

/// Re-projection tolerance: the transverse Mercator's inverse then forward (proj4rs) is exact to
/// well below a micrometre over the field.
const PROJECTION_TOLERANCE: f64 = 1e-6;
/// Nodes and obstacle vertices come back within this many degrees (about 0.1 mm).
const DEGREE_TOLERANCE: f64 = 1e-9;

fn fixture() -> (String, Value) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/farm-block.geojson");
    let text = std::fs::read_to_string(path).expect("fixture");
    let json = serde_json::from_str(&text).expect("JSON");
    (text, json)
}

fn planned(k: usize) -> (PlanFile, LocalProjection) {
    let (text, _) = fixture();
    let imported =
        import_str(&text, "farm-block.geojson", &ImportOptions::default()).expect("imports");
    let mut model = imported.scenario;
    // The paper preset with fewer colony cycles, to keep the test quick.
    model.solver.cluster.cycles = Some(40);
    model.solver.dynamic.cycles = Some(4);
    let scenario = Scenario::from_file_model(model).expect("valid");
    let plan = datamule::plan(&scenario, &PlanOptions::new(k).seed(3)).expect("plans");
    (plan, imported.projection)
}

fn distance_to_segment(p: [f64; 2], segment: &SegmentRecord) -> f64 {
    match *segment {
        SegmentRecord::Line { from, to, .. } => distance_to_chord(p, from, to),
        SegmentRecord::Arc {
            center,
            radius,
            start_angle,
            sweep,
            ..
        } => {
            let angle = (p[1] - center[1]).atan2(p[0] - center[0]);
            // Is the direction of p within the swept angles?
            let offset = (angle - start_angle) * sweep.signum();
            let within = sweep.abs() >= std::f64::consts::TAU
                || offset.rem_euclid(std::f64::consts::TAU) <= sweep.abs();
            if within {
                ((p[0] - center[0]).hypot(p[1] - center[1]) - radius).abs()
            } else {
                let at = |a: f64| [center[0] + radius * a.cos(), center[1] + radius * a.sin()];
                let (a, b) = (at(start_angle), at(start_angle + sweep));
                (p[0] - a[0])
                    .hypot(p[1] - a[1])
                    .min((p[0] - b[0]).hypot(p[1] - b[1]))
            }
        }
    }
}

fn distance_to_chord(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length = dx * dx + dy * dy;
    let t = if length == 0.0 {
        0.0
    } else {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length).clamp(0.0, 1.0)
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

fn sample(segment: &SegmentRecord, t: f64) -> [f64; 2] {
    match *segment {
        SegmentRecord::Line { from, to, .. } => [
            from[0] + t * (to[0] - from[0]),
            from[1] + t * (to[1] - from[1]),
        ],
        SegmentRecord::Arc {
            center,
            radius,
            start_angle,
            sweep,
            ..
        } => {
            let a = start_angle + t * sweep;
            [center[0] + radius * a.cos(), center[1] + radius * a.sin()]
        }
    }
}

fn features(text: &str) -> Vec<Value> {
    let json: Value = serde_json::from_str(text).expect("JSON");
    json["features"].as_array().expect("features").clone()
}

fn positions(geometry: &Value) -> Vec<[f64; 2]> {
    fn walk(value: &Value, out: &mut Vec<[f64; 2]>) {
        match value.as_array() {
            Some(items) if items.first().is_some_and(Value::is_number) => {
                out.push([items[0].as_f64().expect("x"), items[1].as_f64().expect("y")]);
            }
            Some(items) => items.iter().for_each(|item| walk(item, out)),
            None => {}
        }
    }
    let mut out = Vec::new();
    walk(&geometry["coordinates"], &mut out);
    out
}

/// The exported path of every agent, re-projected: (its field points, the plan's segments).
fn exported_paths(
    plan: &PlanFile,
    projection: &LocalProjection,
    chord: f64,
) -> Vec<(Vec<[f64; 2]>, Vec<SegmentRecord>)> {
    let options = ExportOptions {
        chord_error: chord,
        scenario: false,
    };
    let text = plan_geojson(plan, &options).expect("exports");
    let paths: Vec<Value> = features(&text)
        .into_iter()
        .filter(|f| f["properties"]["kind"] == "path")
        .collect();
    assert_eq!(paths.len(), plan.k);
    paths
        .iter()
        .map(|path| {
            let agent = path["properties"]["agent"].as_u64().expect("agent") as usize;
            let points = positions(&path["geometry"])
                .into_iter()
                .map(|p| projection.forward(p).expect("projects"))
                .collect();
            (points, plan.agents[agent - 1].segments.clone())
        })
        .collect()
}

#[test]
fn exported_paths_lie_on_the_plan_and_within_the_chord_error_of_it() {
    let (plan, projection) = planned(2);
    for chord in [datamule_geojson::DEFAULT_CHORD_ERROR, 0.5] {
        let mut worst_gap: f64 = 0.0;
        for (points, segments) in exported_paths(&plan, &projection, chord) {
            // Every exported vertex is on the plan's path.
            for p in &points {
                let d = segments
                    .iter()
                    .map(|s| distance_to_segment(*p, s))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d <= PROJECTION_TOLERANCE,
                    "vertex {p:?} is {d} m off the path"
                );
            }
            // Every point of the plan's path is within the chord error of the exported line.
            for segment in &segments {
                for i in 0..=64 {
                    let q = sample(segment, f64::from(i) / 64.0);
                    let d = points
                        .windows(2)
                        .map(|w| distance_to_chord(q, w[0], w[1]))
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        d <= chord + PROJECTION_TOLERANCE,
                        "{q:?} is {d} m from the line (chord error {chord})"
                    );
                    worst_gap = worst_gap.max(d);
                }
            }
        }
        // The bound is used, not beaten by a wide margin: the arcs are cut no finer than needed.
        assert!(
            worst_gap > chord / 4.0,
            "worst gap {worst_gap} for chord error {chord}"
        );
    }
}

#[test]
fn nodes_and_obstacles_come_back_at_their_input_coordinates() {
    let (plan, _) = planned(2);
    let (_, input) = fixture();
    let exported = plan_geojson(&plan, &ExportOptions::default()).expect("exports");
    let exported = features(&exported);
    let inputs = input["features"].as_array().expect("features");
    // Nodes by role, in order (the ids of the sensors were generated in file order).
    for role in ["start", "end", "sensor"] {
        let of = |list: &[Value]| -> Vec<[f64; 2]> {
            list.iter()
                .filter(|f| f["properties"]["role"] == role)
                .flat_map(|f| positions(&f["geometry"]))
                .collect()
        };
        let (before, after) = (of(inputs), of(&exported));
        assert!(!before.is_empty());
        assert_eq!(before.len(), after.len(), "{role}");
        for (a, b) in before.iter().zip(&after) {
            assert!(
                (a[0] - b[0]).abs() < DEGREE_TOLERANCE && (a[1] - b[1]).abs() < DEGREE_TOLERANCE,
                "{role}: {a:?} vs {b:?}"
            );
        }
    }
    let obstacles = |list: &[Value], keep: &dyn Fn(&Value) -> bool| -> Vec<Vec<[f64; 2]>> {
        list.iter()
            .filter(|f| f["geometry"]["type"] == "Polygon" && keep(f))
            .map(|f| positions(&f["geometry"]))
            .collect()
    };
    let before = obstacles(inputs, &|_| true);
    let after = obstacles(&exported, &|f| f["properties"]["role"] == "obstacle");
    assert_eq!(before.len(), 33);
    assert_eq!(before.len(), after.len());
    for (a, b) in before.iter().zip(&after) {
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(b) {
            assert!(
                (p[0] - q[0]).abs() < DEGREE_TOLERANCE && (p[1] - q[1]).abs() < DEGREE_TOLERANCE
            );
        }
    }
}

#[test]
fn visits_are_points_on_their_nodes_circles_with_one_based_agents() {
    let (plan, projection) = planned(3);
    let text = plan_geojson(&plan, &ExportOptions::default()).expect("exports");
    let visits: Vec<Value> = features(&text)
        .into_iter()
        .filter(|f| f["properties"]["kind"] == "visit")
        .collect();
    let expected: usize = plan
        .agents
        .iter()
        .map(|a| a.visits.len() + 1 + usize::from(a.start_visit.is_some()))
        .sum();
    assert_eq!(visits.len(), expected);
    for visit in &visits {
        let properties = &visit["properties"];
        let agent = properties["agent"].as_u64().expect("agent") as usize;
        assert!((1..=3).contains(&agent));
        let node = properties["node"].as_str().expect("node");
        let (_, circle) = plan
            .scenario
            .circles()
            .find(|(_, c)| c.id == node)
            .expect("a node of the scenario");
        let p = projection
            .forward(positions(&visit["geometry"])[0])
            .expect("projects");
        let r = (p[0] - circle.center[0]).hypot(p[1] - circle.center[1]);
        assert!(
            (r - circle.radius).abs() < PROJECTION_TOLERANCE,
            "{node}: {r} vs {}",
            circle.radius
        );
        assert!(properties["departure"].as_f64() >= properties["arrival"].as_f64());
        assert!(
            properties["zone"]
                .as_u64()
                .is_some_and(|z| (1..=7).contains(&z))
        );
    }
}
