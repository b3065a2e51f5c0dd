//! The JSON Schemas under docs/ (`scenario.schema.json`, `plan.schema.json`) are generated from
//! the format types (`datamule-format`, feature `schema`) and are current. That they accept every
//! committed scenario and every plan `datamule plan` writes, and reject what the readers reject,
//! is checked by a validator of their own, python-jsonschema: `contrib/schema/ci.sh` (CI).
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

#[test]
fn scenario_schema_is_current() {
    let schema = check_current("docs/scenario.schema.json", &generated::<ScenarioFile>());
    assert_eq!(schema["title"], "ScenarioFile");
    // Unknown fields are errors in the reader, so the schema says so too.
    assert_eq!(schema["additionalProperties"], Value::Bool(false));
}

#[test]
fn plan_schema_is_current() {
    let schema = check_current("docs/plan.schema.json", &generated::<PlanFile>());
    assert_eq!(schema["title"], "PlanFile");
    assert_eq!(schema["additionalProperties"], Value::Bool(false));
}

#[test]
fn status_schema_is_current() {
    let schema = check_current(
        "docs/status.schema.json",
        &generated::<datamule::format::StatusFile>(),
    );
    assert_eq!(schema["title"], "StatusFile");
    assert_eq!(schema["additionalProperties"], Value::Bool(false));
}
