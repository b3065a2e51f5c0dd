//! Architecture invariants that are facts of the manifests: the verifier depends on the format
//! crate and on no planner crate (issue 13).

use std::path::Path;

/// The planner's crates: the verifier must name none of them in any dependency table.
const PLANNER_CRATES: [&str; 6] = [
    "datamule",
    "datamule-geometry",
    "datamule-timing",
    "datamule-transmission",
    "datamule-aco-cluster",
    "datamule-aco-dynamic",
];

/// The crates named in the dependency tables (`[dependencies]`, `[dev-dependencies]`,
/// `[build-dependencies]`, target-specific ones, and `[dependencies.NAME]` tables) of a
/// manifest.
fn dependency_names(manifest: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut in_table = false;
    for line in manifest.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            let header = line.trim_matches(|c| c == '[' || c == ']');
            let parts: Vec<&str> = header.split('.').collect();
            let position = parts.iter().position(|part| part.ends_with("dependencies"));
            in_table = false;
            if let Some(position) = position {
                match parts.get(position + 1) {
                    Some(name) => names.push(name.trim_matches('"').to_string()),
                    None => in_table = true,
                }
            }
            continue;
        }
        if in_table && let Some((key, value)) = line.split_once('=') {
            let key = key.trim().trim_matches('"');
            let name = key.split('.').next().unwrap_or(key).to_string();
            names.push(name);
            // A renamed dependency: `alias = { package = "datamule", ... }`.
            if let Some(rest) = value.split("package").nth(1)
                && let Some(package) = rest.split('"').nth(1)
            {
                names.push(package.to_string());
            }
        }
    }
    names
}

#[test]
fn the_verifier_depends_on_no_planner_crate() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/verify/Cargo.toml");
    let text = std::fs::read_to_string(&manifest).expect("the verifier's manifest");
    let names = dependency_names(&text);
    assert!(
        names.iter().any(|name| name == "datamule-format"),
        "{names:?}"
    );
    for planner in PLANNER_CRATES {
        assert!(
            !names.iter().any(|name| name == planner),
            "crates/verify/Cargo.toml depends on the planner crate {planner}: {names:?}"
        );
    }
}

#[test]
fn dependency_names_reads_every_kind_of_table() {
    let manifest = r#"
[package]
name = "x"

[dependencies]
datamule-format.workspace = true
glam = "0.30"

[dev-dependencies]
datamule-timing.workspace = true

[target.'cfg(unix)'.dependencies]
alias = { package = "datamule-geometry", version = "1" }

[build-dependencies.datamule]
path = "../datamule"

[lints]
workspace = true
"#;
    assert_eq!(
        dependency_names(manifest),
        [
            "datamule-format",
            "glam",
            "datamule-timing",
            "alias",
            "datamule-geometry",
            "datamule",
        ]
    );
}
