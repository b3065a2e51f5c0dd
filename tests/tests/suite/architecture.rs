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

/// The crates named in the normal dependency tables of a manifest: [`dependency_names`] with
/// the `[dev-dependencies]` and `[build-dependencies]` tables left out.
fn normal_dependency_names(manifest: &str) -> Vec<String> {
    let mut kept = String::new();
    let mut keep = true;
    for line in manifest.lines() {
        let trimmed = line.trim();
        if trimmed.starts_with('[') {
            keep =
                !(trimmed.contains("dev-dependencies") || trimmed.contains("build-dependencies"));
        }
        if keep {
            kept.push_str(line);
            kept.push('\n');
        }
    }
    dependency_names(&kept)
}

/// The simulator has an execution model of its own: among datamule crates it depends on the
/// format crate only (the planner `datamule` is a dev-dependency of its tests, which plan the
/// embedded scenario themselves).
#[test]
fn the_simulator_depends_on_the_format_crate_only() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/simulate/Cargo.toml");
    let text = std::fs::read_to_string(&manifest).expect("the simulator's manifest");
    let names = normal_dependency_names(&text);
    let ours: Vec<&String> = names
        .iter()
        .filter(|name| name.starts_with("datamule"))
        .collect();
    assert_eq!(
        ours,
        ["datamule-format"],
        "crates/simulate/Cargo.toml: {names:?}"
    );
    for planner in PLANNER_CRATES
        .iter()
        .chain(&["datamule-verify", "datamule-team"])
    {
        assert!(
            !names.iter().any(|name| name == planner),
            "{planner}: {names:?}"
        );
    }
    // The test-only dependency on the planner is allowed, and seen.
    assert!(
        dependency_names(&text)
            .iter()
            .any(|name| name == "datamule")
    );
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

/// The module path of `file` under `src` (`plan/improved/search.rs` is `plan::improved::search`,
/// `plan/mod.rs` is `plan`); `None` for a crate root (`lib.rs`, `main.rs`), which is the
/// catalogue of re-exports and not a node of the module graph.
fn module_path(src: &Path, file: &Path) -> Option<Vec<String>> {
    let relative = file.strip_prefix(src).ok()?;
    let mut path: Vec<String> = relative
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = path.pop()?;
    let stem = last.trim_end_matches(".rs");
    if path.is_empty() && (stem == "lib" || stem == "main") {
        return None;
    }
    if stem != "mod" {
        path.push(stem.to_string());
    }
    Some(path)
}

/// A file's code without comments, without re-exports (`pub use`, `pub(crate) use`: a
/// module's catalogue of its children, like the crate root, not a use of their items) and
/// without its test module (`#[cfg(test)] mod ...` and what follows): test modules may use
/// anything, and doc links are not imports.
fn code_of(text: &str) -> String {
    let mut end = text.len();
    for (index, _) in text.match_indices("#[cfg(test)]") {
        let after = text[index + "#[cfg(test)]".len()..].trim_start();
        if after.starts_with("mod ") || after.starts_with("pub(crate) mod ") {
            end = index;
            break;
        }
    }
    let mut code = String::new();
    let mut in_reexport = false;
    for line in text[..end].lines() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("//") {
            continue;
        }
        if trimmed.starts_with("pub use ") || trimmed.starts_with("pub(crate) use ") {
            in_reexport = true;
        }
        if !in_reexport {
            code.push_str(line);
            code.push('\n');
        }
        if in_reexport && line.contains(';') {
            in_reexport = false;
        }
    }
    code
}

/// The paths that `code` (of the module at `here`) names through `crate::`, `super::`,
/// `self::` or one of `children` (modules declared in it), made absolute, each with every
/// member of a `{...}` group (one level) as its own path.
fn module_references(code: &str, here: &[String], children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let is_ident = |c: char| c.is_alphanumeric() || c == '_';
    let chars: Vec<char> = code.chars().collect();
    let mut found = Vec::new();
    let mut index = 0;
    while index < chars.len() {
        if !is_ident(chars[index])
            || (index > 0
                && (is_ident(chars[index - 1])
                    || chars[index - 1] == '$'
                    || chars[index - 1] == ':'))
        {
            index += 1;
            continue;
        }
        // A path starting here: identifiers joined by `::`.
        let mut segments = Vec::new();
        let mut at = index;
        loop {
            let start = at;
            while at < chars.len() && is_ident(chars[at]) {
                at += 1;
            }
            segments.push(chars[start..at].iter().collect::<String>());
            if chars.get(at) == Some(&':')
                && chars.get(at + 1) == Some(&':')
                && chars.get(at + 2).is_some_and(|&c| is_ident(c) || c == '{')
            {
                at += 2;
                if chars[at] == '{' {
                    let close = chars[at..]
                        .iter()
                        .position(|&c| c == '}')
                        .map_or(chars.len(), |p| at + p);
                    let group: String = chars[at + 1..close].iter().collect();
                    for item in group.split(',') {
                        let item: Vec<String> = item
                            .trim()
                            .split("::")
                            .map(|s| s.trim().chars().take_while(|&c| is_ident(c)).collect())
                            .filter(|s: &String| !s.is_empty())
                            .collect();
                        if !item.is_empty() {
                            let mut path = segments.clone();
                            path.extend(item);
                            found.push(path);
                        }
                    }
                    at = close;
                    segments.clear();
                    break;
                }
                continue;
            }
            break;
        }
        if segments.len() >= 2 {
            found.push(segments);
        }
        index = at.max(index + 1);
    }
    found
        .into_iter()
        .filter_map(|path| {
            let mut absolute: Vec<String> = match path[0].as_str() {
                "crate" => Vec::new(),
                "self" => here.to_vec(),
                "super" => here[..here.len().saturating_sub(1)].to_vec(),
                child if children.contains(child) => {
                    let mut absolute = here.to_vec();
                    absolute.push(child.to_string());
                    absolute.extend(path[1..].iter().cloned());
                    return Some(absolute);
                }
                _ => return None,
            };
            let mut rest = &path[1..];
            while rest.first().is_some_and(|s| s == "super") {
                absolute.pop();
                rest = &rest[1..];
            }
            absolute.extend(rest.iter().cloned());
            Some(absolute)
        })
        .collect()
}

/// The module graph of the crate whose sources are under `src`: an edge from each module to
/// each other module whose items its code names (the longest module prefix of each path).
fn module_graph(src: &Path) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let files = rust_files(src);
    let modules: BTreeMap<Vec<String>, PathBuf> = files
        .iter()
        .filter_map(|f| module_path(src, f).map(|m| (m, f.clone())))
        .filter(|(m, _)| m.last().is_none_or(|last| last != "tests"))
        .collect();
    let mut graph: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (here, file) in &modules {
        let children: BTreeSet<String> = modules
            .keys()
            .filter(|m| m.len() == here.len() + 1 && m.starts_with(here))
            .map(|m| m[here.len()].clone())
            .collect();
        let code = code_of(&fs::read_to_string(file).expect("readable source"));
        let edges = graph.entry(here.clone()).or_default();
        for path in module_references(&code, here, &children) {
            let target = (1..=path.len())
                .rev()
                .map(|n| path[..n].to_vec())
                .find(|prefix| modules.contains_key(prefix));
            if let Some(target) = target
                && target != *here
            {
                edges.insert(target);
            }
        }
    }
    graph
}

/// The cycles of `graph` (strongly connected components of more than one module), each
/// listed as `a -> b -> ... -> a`.
fn module_cycles(graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<String> {
    let reaches = |from: &Vec<String>| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.clone()];
        while let Some(node) = stack.pop() {
            for next in graph.get(&node).into_iter().flatten() {
                if seen.insert(next.clone()) {
                    stack.push(next.clone());
                }
            }
        }
        seen
    };
    let reach: BTreeMap<&Vec<String>, BTreeSet<Vec<String>>> =
        graph.keys().map(|m| (m, reaches(m))).collect();
    let mut reported = BTreeSet::new();
    let mut cycles = Vec::new();
    for module in graph.keys() {
        if reported.contains(module) || !reach[module].contains(module) {
            continue;
        }
        let component: Vec<&Vec<String>> = graph
            .keys()
            .filter(|other| reach[module].contains(*other) && reach[*other].contains(module))
            .collect();
        reported.extend(component.iter().map(|m| (*m).clone()));
        let names: Vec<String> = component.iter().map(|m| m.join("::")).collect();
        cycles.push(format!("{} -> {}", names.join(" -> "), names[0]));
    }
    cycles
}

#[test]
fn no_module_cycle_of_any_length_in_any_crate() {
    let mut cycles = Vec::new();
    for dir in crate_dirs() {
        for cycle in module_cycles(&module_graph(&dir.join("src"))) {
            cycles.push(format!("{}: {cycle}", dir.display()));
        }
    }
    assert!(cycles.is_empty(), "module cycles: {cycles:#?}");
}

/// The cycle check on a made-up crate: nested modules, `super::` and child paths, a cycle of
/// three and a parent that only re-exports its child.
#[test]
fn module_cycles_are_found_through_nested_paths() {
    let src = std::env::temp_dir().join(format!("datamule-architecture-{}", std::process::id()));
    let write = |path: &str, text: &str| {
        let file = src.join(path);
        fs::create_dir_all(file.parent().expect("parent")).expect("folder");
        fs::write(file, text).expect("written");
    };
    write("lib.rs", "pub mod a; pub mod b; pub use a::A;");
    write(
        "a/mod.rs",
        "mod inner;\npub use inner::{\n    A,\n};\nfn f() -> inner::A { inner::A }",
    );
    write("a/inner.rs", "use crate::b::x::B;\npub struct A;");
    write("b/mod.rs", "pub mod x;\npub mod y;");
    write("b/x.rs", "use super::y::C;\npub struct B;");
    write(
        "b/y.rs",
        "pub struct C(crate::a::A);\n// crate::b::x is only a comment\n#[cfg(test)]\nmod tests { use crate::b::x; }",
    );
    let graph = module_graph(&src);
    let edges = |from: &str| -> Vec<String> {
        let key: Vec<String> = from.split("::").map(String::from).collect();
        graph[&key].iter().map(|m| m.join("::")).collect()
    };
    assert_eq!(edges("a"), ["a::inner"]);
    assert_eq!(edges("a::inner"), ["b::x"]);
    assert_eq!(edges("b::x"), ["b::y"]);
    assert_eq!(edges("b::y"), ["a"]);
    let cycles = module_cycles(&graph);
    assert_eq!(cycles, ["a -> a::inner -> b::x -> b::y -> a"], "{graph:?}");
    // Break it: the reference to `a` goes; no cycle is left.
    write("b/y.rs", "pub struct C;");
    assert!(module_cycles(&module_graph(&src)).is_empty());
    fs::remove_dir_all(&src).expect("removed");
}

#[test]
fn the_format_crate_needs_only_serde_ron_thiserror_and_optional_schemars() {
    let manifest = fs::read_to_string(root().join("crates/format/Cargo.toml")).expect("manifest");
    let deps = dependency_names(&manifest);
    // schemars only behind the `schema` feature (the JSON Schemas under docs/); the test
    // support crate as a dev-dependency (the shared fixtures).
    let allowed = [
        "serde",
        "serde_json",
        "ron",
        "thiserror",
        "schemars",
        "datamule-testkit",
    ];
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
        "simulate",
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

/// The CLI and the Python package reach the algorithms through `datamule` (with the format,
/// verifier and GeoJSON crates beside it), never an algorithm crate directly.
#[test]
fn the_front_ends_reach_the_algorithms_through_the_library() {
    for front_end in ["cli", "py"] {
        let manifest = fs::read_to_string(root().join("crates").join(front_end).join("Cargo.toml"))
            .expect("manifest");
        let deps = dependency_names(&manifest);
        assert!(
            deps.iter().any(|d| d == "datamule"),
            "{front_end}: {deps:?}"
        );
        for algorithm in [
            "datamule-geometry",
            "datamule-transmission",
            "datamule-timing",
            "datamule-colony",
            "datamule-aco-cluster",
            "datamule-aco-dynamic",
            "datamule-team",
        ] {
            assert!(
                !deps.iter().any(|d| d == algorithm),
                "crates/{front_end}/Cargo.toml names {algorithm}: use datamule's re-export"
            );
        }
    }
}

/// The README's crate table names every crate of the workspace.
#[test]
fn the_readme_lists_every_crate() {
    let readme = fs::read_to_string(root().join("README.md")).expect("README");
    let mut manifests: Vec<PathBuf> = crate_dirs()
        .iter()
        .map(|dir| dir.join("Cargo.toml"))
        .collect();
    manifests.push(root().join("tests/Cargo.toml"));
    for manifest in manifests {
        let text = fs::read_to_string(&manifest).expect("manifest");
        let name = text
            .lines()
            .find_map(|line| line.strip_prefix("name = "))
            .map(|name| name.trim_matches('"').to_string())
            .expect("a package name");
        assert!(
            readme.contains(&format!("| `{name}`")),
            "README.md's crate table does not list {name}"
        );
    }
}

/// Issue 26: the CLI writes every output file through `atomic` (beside, then renamed), so a
/// killed run never leaves a truncated file; nothing else in it creates or writes a file.
#[test]
fn the_cli_writes_files_only_through_atomic_writes() {
    let src = root().join("crates/cli/src");
    for file in rust_files(&src) {
        // The sweep's journal is appended run by run and read back whatever a kill cut: it is
        // no output file.
        if file.ends_with("atomic.rs") || file.ends_with("sweep/journal.rs") {
            continue;
        }
        let code = code_of(&fs::read_to_string(&file).expect("readable source"));
        let plain_create = code
            .match_indices("File::create(")
            .any(|(at, _)| !code[..at].ends_with("Atomic"));
        assert!(
            !plain_create,
            "{} creates a file: use crate::atomic",
            file.display()
        );
        for banned in ["fs::write(", "OpenOptions"] {
            assert!(
                !code.contains(banned),
                "{} writes a file with {banned}: use crate::atomic",
                file.display()
            );
        }
    }
}
