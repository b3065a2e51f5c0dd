//! The JSON Schemas under docs/ (`scenario.schema.json`, `plan.schema.json`) are generated from
//! the format types (`datamule-format`, feature `schema`), are current, accept every committed
//! scenario and every plan `datamule plan` writes, and reject what the readers reject.
//!
//! `DATAMULE_UPDATE_SCHEMAS=1 cargo test -p datamule-cli --test lib schema` rewrites them.

use std::path::{Path, PathBuf};

use datamule_format::{PlanFile, ScenarioFile};
use serde_json::Value;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// The schema generated from `T`, pretty-printed with a trailing newline.
fn generated<T: schemars::JsonSchema>() -> String {
    let schema = schemars::schema_for!(T);
    format!(
        "{}\n",
        serde_json::to_string_pretty(&schema).expect("schema serializes")
    )
}

/// Compares the checked-in schema with the generated one (or rewrites it when asked).
fn check_current(file: &str, text: &str) -> Value {
    let path = repo(file);
    if std::env::var_os("DATAMULE_UPDATE_SCHEMAS").is_some() {
        std::fs::write(&path, text).expect("write schema");
    }
    let committed = std::fs::read_to_string(&path).expect("schema checked in");
    assert_eq!(
        committed, text,
        "{file} is stale: run DATAMULE_UPDATE_SCHEMAS=1 cargo test -p datamule-cli --test lib schema"
    );
    serde_json::from_str(text).expect("schema is JSON")
}

fn validator(schema: &Value) -> jsonschema::Validator {
    jsonschema::validator_for(schema).expect("a valid JSON Schema")
}

fn assert_valid(validator: &jsonschema::Validator, instance: &Value, what: &str) {
    let errors: Vec<String> = validator
        .iter_errors(instance)
        .map(|error| format!("{} at {}", error, error.instance_path()))
        .collect();
    assert!(errors.is_empty(), "{what}: {errors:#?}");
}

fn scenario_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo("scenarios"))
        .expect("scenarios/")
        .flatten()
        .map(|entry| entry.path())
        // Scenarios only: a GeoJSON field (`farm-block.geojson`) is imported, not read.
        .filter(|path| {
            path.extension()
                .is_some_and(|ext| ext == "ron" || ext == "json")
        })
        .collect();
    files.sort();
    assert!(files.len() >= 6, "{files:?}");
    files
}

/// A scenario file as the JSON a reader sees: JSON files as written, RON through the format
/// types (the same types read both).
fn scenario_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).expect("read scenario");
    if path.extension().is_some_and(|ext| ext == "json") {
        return serde_json::from_str(&text).expect("JSON scenario");
    }
    let model = ScenarioFile::from_ron_str(&text, "scenario").expect("RON scenario");
    serde_json::to_value(&model).expect("scenario serializes")
}

#[test]
fn scenario_schema_is_current_and_accepts_every_scenario() {
    let schema = check_current("docs/scenario.schema.json", &generated::<ScenarioFile>());
    let validator = validator(&schema);
    for path in scenario_files() {
        assert_valid(
            &validator,
            &scenario_json(&path),
            &path.display().to_string(),
        );
    }
    // What the reader rejects, the schema rejects too.
    let mut bad = scenario_json(&repo("scenarios/fig1.ron"));
    bad["colour"] = Value::from(3);
    assert!(!validator.is_valid(&bad), "an unknown field");
    let mut bad = scenario_json(&repo("scenarios/fig1.ron"));
    bad["field"]["width"] = Value::from("wide");
    assert!(!validator.is_valid(&bad), "a string for a number");
}

#[test]
fn plan_schema_is_current_and_accepts_every_plan_written() {
    let schema = check_current("docs/plan.schema.json", &generated::<PlanFile>());
    let validator = validator(&schema);
    let root = std::env::temp_dir().join(format!("datamule-schema-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let mut checked = 0;
    for path in scenario_files() {
        let mut args = vec![
            "plan".to_string(),
            path.display().to_string(),
            "--no-svg".into(),
            "--no-animation".into(),
            "--out".into(),
            root.display().to_string(),
        ];
        // The paper field's default k = 2..5 takes long in a debug build: k = 2 stands for it.
        if path.file_stem().is_some_and(|stem| stem == "paper") {
            args.extend(["--agents".to_string(), "2".to_string()]);
        }
        datamule_cli::cli::run(args, &mut Vec::new()).expect("plan runs");
        let stem = path
            .file_stem()
            .expect("stem")
            .to_string_lossy()
            .into_owned();
        for entry in std::fs::read_dir(root.join(&stem))
            .expect("plan folder")
            .flatten()
        {
            if entry.path().extension().is_some_and(|ext| ext == "json") {
                let text = std::fs::read_to_string(entry.path()).expect("read plan");
                PlanFile::from_json_str(&text, "plan").expect("a plan");
                let plan: Value = serde_json::from_str(&text).expect("JSON");
                assert_valid(&validator, &plan, &entry.path().display().to_string());
                checked += 1;
            }
        }
    }
    assert!(checked >= 5, "{checked} plans");
    let mut bad: Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("fig1/plan-k1.json")).expect("fig1 plan"),
    )
    .expect("JSON");
    bad["k"] = Value::from("one");
    assert!(!validator.is_valid(&bad), "a string for k");
}
