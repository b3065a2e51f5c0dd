//! `datamule import` and `plan --geojson` / `draw --geojson` through the built binary: the
//! farm-block field imports to the committed scenario, plans, and comes back as GeoJSON in
//! longitude/latitude; bad GeoJSON is an error naming the feature.

use std::path::Path;
use std::process::{Command, Output};

use datamule_format::ScenarioFile;
use serde_json::Value;

use crate::common::repo;

fn datamule(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_datamule"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn ok(args: &[&str]) -> String {
    let output = datamule(args);
    assert!(output.status.success(), "{args:?}: {output:?}");
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn without_first_line(text: &str) -> &str {
    text.split_once('\n').map_or(text, |(_, rest)| rest)
}

fn features(path: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(path).expect("geojson written");
    let json: Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(json["type"], "FeatureCollection");
    json["features"].as_array().expect("features").clone()
}

#[test]
fn import_then_plan_with_geojson_writes_the_paths_in_longitude_latitude() {
    let dir = crate::common::temp_dir("geojson", "farm");
    let imported = dir.join("farm-block.ron");
    let out = ok(&[
        "import",
        &repo("scenarios/farm-block.geojson"),
        "--out",
        &imported.display().to_string(),
    ]);
    assert!(
        out.contains("52 sensor nodes, 5 start nodes, 1 end node, 33 obstacles"),
        "{out}"
    );
    // The committed scenario is what `import` writes (below its header comment).
    let written = std::fs::read_to_string(&imported).expect("written");
    let committed = std::fs::read_to_string(repo("scenarios/farm-block.ron")).expect("committed");
    assert_eq!(without_first_line(&written), without_first_line(&committed));

    // The paper preset with fewer colony cycles, to keep the debug binary quick.
    let mut model = ScenarioFile::from_ron_str(&written, "farm-block.ron").expect("RON");
    model.solver.cluster.cycles = Some(40);
    model.solver.dynamic.cycles = Some(4);
    let quick = dir.join("farm-quick.ron");
    std::fs::write(&quick, model.to_ron_string()).expect("write");
    let plans = dir.join("plans");
    ok(&[
        "plan",
        &quick.display().to_string(),
        "--agents",
        "2",
        "--geojson",
        "--no-animation",
        "--out",
        &plans.display().to_string(),
    ]);
    let geojson = plans.join("farm-quick/plan-k2.geojson");
    let features = features(&geojson);
    let paths: Vec<&Value> = features
        .iter()
        .filter(|f| f["properties"]["kind"] == "path")
        .collect();
    let agents: Vec<u64> = paths
        .iter()
        .map(|f| f["properties"]["agent"].as_u64().expect("agent"))
        .collect();
    assert_eq!(agents, [1, 2]);
    for path in &paths {
        assert_eq!(path["geometry"]["type"], "LineString");
        for position in path["geometry"]["coordinates"]
            .as_array()
            .expect("coordinates")
        {
            let (lon, lat) = (
                position[0].as_f64().expect("lon"),
                position[1].as_f64().expect("lat"),
            );
            // Inside the farm block (about 5.660-5.666 E, 51.986-51.990 N).
            assert!(
                (5.659..5.667).contains(&lon) && (51.985..51.991).contains(&lat),
                "{lon}, {lat}"
            );
        }
    }
    let nodes = features
        .iter()
        .filter(|f| f["properties"]["role"].is_string())
        .count();
    assert_eq!(nodes, 52 + 5 + 1 + 33);

    // `draw --geojson` writes the same GeoJSON from the plan file alone.
    let plan = plans.join("farm-quick/plan-k2.json");
    let drawn = dir.join("drawn");
    ok(&[
        "draw",
        &plan.display().to_string(),
        "--geojson",
        "--geojson-paths-only",
        "--out",
        &drawn.display().to_string(),
    ]);
    let again = self::features(&drawn.join("plan-k2.geojson"));
    let paths_again: Vec<&Value> = again
        .iter()
        .filter(|f| f["properties"]["kind"] == "path")
        .collect();
    assert_eq!(paths_again, paths);
    assert!(
        again.iter().all(|f| f["properties"]["role"].is_null()),
        "paths only"
    );
}

#[test]
fn bad_geojson_exits_1_naming_the_feature_and_a_bad_chord_error_is_a_usage_error() {
    let dir = crate::common::temp_dir("geojson", "bad");
    let bad = dir.join("bad.geojson");
    std::fs::write(
        &bad,
        r#"{"type": "FeatureCollection", "features": [
  {"type": "Feature", "properties": {"role": "start"}, "geometry": {"type": "Point", "coordinates": [5.66, 51.98]}},
  {"type": "Feature", "properties": {"role": "sensor", "id": "well", "rotation": "sideways"}, "geometry": {"type": "Point", "coordinates": [5.661, 51.98]}}
]}"#,
    )
    .expect("write");
    let output = datamule(&["import", &bad.display().to_string()]);
    assert_eq!(output.status.code(), Some(1), "{output:?}");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("feature 2 (`well`)") && stderr.contains("`rotation`"),
        "{stderr}"
    );
    assert!(!dir.join("bad.ron").exists());

    let output = datamule(&[
        "draw",
        &repo("scenarios/fig1.ron"),
        "--geojson",
        "--chord-error",
        "0",
    ]);
    assert_eq!(output.status.code(), Some(2), "{output:?}");
    assert!(String::from_utf8_lossy(&output.stderr).contains("--chord-error"));
}
