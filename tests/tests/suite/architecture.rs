//! The architecture invariants of docs/ARCHITECTURE.md that the code itself can show: the
//! verifier depends on the format crate and on no planner crate, file and crate sizes, no module
//! cycles, what the format crate and the library may depend on, and no clock or file IO in an
//! algorithm crate. Each test reads the sources and manifests, so it fails when a rule breaks.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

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

/// The workspace root (this crate lives in `tests/`).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in fs::read_dir(&dir).expect("readable source folder") {
            let path = entry.expect("readable entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// The crates under `crates/`, by folder name.
fn crate_dirs() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = fs::read_dir(root().join("crates"))
        .expect("crates/ exists")
        .map(|entry| entry.expect("readable entry").path())
        .filter(|path| path.join("Cargo.toml").is_file())
        .collect();
    dirs.sort();
    dirs
}

fn line_count(path: &Path) -> usize {
    fs::read_to_string(path)
        .expect("readable source")
        .lines()
        .count()
}

#[test]
fn no_source_file_is_over_700_lines() {
    let long: Vec<String> = crate_dirs()
        .iter()
        .flat_map(|dir| rust_files(&dir.join("src")))
        .filter(|file| line_count(file) > 700)
        .map(|file| format!("{} ({} lines)", file.display(), line_count(&file)))
        .collect();
    assert!(long.is_empty(), "files over 700 lines: {long:?}");
}

#[test]
fn no_crate_holds_more_than_35_percent_of_the_lines() {
    let lines: BTreeMap<String, usize> = crate_dirs()
        .iter()
        .map(|dir| {
            let name = dir
                .file_name()
                .expect("named")
                .to_string_lossy()
                .into_owned();
            (
                name,
                rust_files(&dir.join("src"))
                    .iter()
                    .map(|f| line_count(f))
                    .sum(),
            )
        })
        .collect();
    let total: usize = lines.values().sum();
    assert!(
        lines.len() >= 8,
        "expected the workspace's crates, found {lines:?}"
    );
    for (name, count) in &lines {
        assert!(
            *count * 100 <= total * 35,
            "crate {name} holds {count} of {total} lines under crates/*/src (over 35 %)"
        );
    }
}

/// The top-level modules of a crate that `file` (under `src`) names with `crate::module`.
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let relative = file.strip_prefix(src).ok()?;
    let first = relative
        .components()
        .next()?
        .as_os_str()
        .to_string_lossy()
        .into_owned();
    let name = first.trim_end_matches(".rs").to_string();
    (name != "lib" && name != "main").then_some(name)
}

/// `crate::a` paths in `text`, as the set of first segments `a`.
fn crate_paths(text: &str) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    for (index, _) in text.match_indices("crate::") {
        let before = text[..index].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
            continue; // e.g. `datamule_crate::` or `$crate::`
        }
        let rest = &text[index + "crate::".len()..];
        let segment: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if !segment.is_empty() {
            found.insert(segment);
        }
        // `crate::{a, b::c}`: every first segment inside the braces.
        if let Some(group) = rest.strip_prefix('{') {
            let group = &group[..group.find('}').unwrap_or(group.len())];
            for item in group.split(',') {
                let segment: String = item
                    .trim()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !segment.is_empty() {
                    found.insert(segment);
                }
            }
        }
    }
    found
}

#[test]
fn no_two_modules_of_a_crate_import_each_other() {
    let mut cycles = Vec::new();
    for dir in crate_dirs() {
        let src = dir.join("src");
        let files = rust_files(&src);
        let modules: BTreeSet<String> = files.iter().filter_map(|f| module_of(&src, f)).collect();
        let mut edges: BTreeSet<(String, String)> = BTreeSet::new();
        for file in &files {
            let Some(from) = module_of(&src, file) else {
                continue;
            };
            let text = fs::read_to_string(file).expect("readable source");
            // Test modules may use anything, and doc links are not imports: only code counts.
            let code: String = text
                .split("#[cfg(test)]")
                .next()
                .unwrap_or(&text)
                .lines()
                .filter(|line| !line.trim_start().starts_with("//"))
                .collect::<Vec<_>>()
                .join("\n");
            for to in crate_paths(&code) {
                if to != from && modules.contains(&to) {
                    edges.insert((from.clone(), to));
                }
            }
        }
        for (a, b) in &edges {
            if a < b && edges.contains(&(b.clone(), a.clone())) {
                cycles.push(format!("{}: {a} <-> {b}", dir.display()));
            }
        }
    }
    assert!(
        cycles.is_empty(),
        "modules that import each other: {cycles:?}"
    );
}

#[test]
fn the_format_crate_needs_only_serde_ron_thiserror_and_optional_schemars() {
    let manifest = fs::read_to_string(root().join("crates/format/Cargo.toml")).expect("manifest");
    let deps = dependency_names(&manifest);
    // schemars only behind the `schema` feature (the JSON Schemas under docs/).
    let allowed = ["serde", "serde_json", "ron", "thiserror", "schemars"];
    for dep in &deps {
        assert!(
            allowed.contains(&dep.as_str()),
            "datamule-format depends on {dep}"
        );
    }
}

#[test]
fn the_library_has_no_command_line_terminal_or_drawing_dependency() {
    let manifest = fs::read_to_string(root().join("crates/datamule/Cargo.toml")).expect("manifest");
    let deps = dependency_names(&manifest);
    for banned in [
        "clap",
        "indicatif",
        "plotters",
        "datamule-cli",
        "datamule-verify",
    ] {
        assert!(
            !deps.iter().any(|d| d == banned),
            "datamule depends on {banned}"
        );
    }
}

#[test]
fn no_algorithm_crate_reads_a_clock_or_does_file_io() {
    for name in [
        "geometry",
        "transmission",
        "timing",
        "colony",
        "aco-cluster",
        "aco-dynamic",
        "team",
        // Not an algorithm, but it returns file names and bytes: the CLI writes them.
        "export",
    ] {
        let src = root().join("crates").join(name).join("src");
        for file in rust_files(&src) {
            let text = fs::read_to_string(&file).expect("readable source");
            for banned in ["Instant::now", "SystemTime", "std::fs::", "File::open"] {
                assert!(!text.contains(banned), "{} uses {banned}", file.display());
            }
        }
    }
}
