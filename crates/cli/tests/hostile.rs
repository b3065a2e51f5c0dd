//! Issue 17, through the built binary: no aborts (trajectory samples capped), no hangs (a stay of
//! millions of loops drawn as one circle), no plan the verifier rejects (huge angles, a
//! micrometre-sized robot), outputs that parse whatever the ids, a byte-order mark skipped,
//! and a sweep whose every run failed says so.

use std::path::Path;
use std::process::{Command, Output};

use crate::common::repo;
use datamule_testkit::outputs::{check_csv, check_html, check_svg};

fn datamule(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_datamule"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// `datamule plan SCENARIO --agents K --out DIR extra...`; returns the output.
fn plan(scenario: &str, dir: &Path, agents: &str, extra: &[&str]) -> Output {
    let dir = dir.display().to_string();
    let mut args = vec!["plan", scenario, "--agents", agents, "--out", &dir];
    args.extend_from_slice(extra);
    datamule(&args)
}

fn plan_files(dir: &Path) -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .expect("plan folder")
        .filter_map(|e| e.ok())
        .map(|e| e.path().display().to_string())
        .filter(|p| p.ends_with(".json"))
        .collect();
    files.sort();
    files
}

#[test]
fn a_tiny_dt_is_refused_naming_the_agent_the_count_and_the_cap() {
    let dir = crate::common::temp_dir("hostile", "tiny-dt");
    let output = plan(
        &repo("tests/corpus/valid.json"),
        &dir,
        "1",
        &[
            "--trajectory",
            "--dt",
            "1e-12",
            "--no-svg",
            "--no-animation",
        ],
    );
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    for part in ["agent 1", "samples", "cap of 1000000", "--dt"] {
        assert!(stderr.contains(part), "`{part}` missing: {stderr}");
    }
    // Nothing was written: the refusal comes before any output.
    assert!(plan_files(&dir.join("valid")).is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_plan_lasting_years_gets_a_refusal_not_an_abort_and_small_figures() {
    // 1e-3 bytes/s: a stay of 5e8 s, about 1e8 loops.
    let dir = crate::common::temp_dir("hostile", "long-plan");
    let scenario = repo("tests/corpus/tiny_base_rate.ron");
    let output = plan(&scenario, &dir, "1", &["--trajectory"]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("agent 1") && stderr.contains("cap of"),
        "{stderr}"
    );
    // Without the trajectory the figures are written, small, and parse.
    let output = plan(&scenario, &dir, "1", &[]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    let folder = dir.join("tiny_base_rate");
    let svg = std::fs::read_to_string(folder.join("plan-k1.svg")).expect("svg");
    assert!(svg.len() < 100_000, "SVG of {} bytes", svg.len());
    check_svg(&svg).expect("SVG parses");
    assert!(
        svg.contains("class=\"loops\""),
        "the loop count is labelled"
    );
    let html = std::fs::read_to_string(folder.join("plan-k1.html")).expect("html");
    check_html(&html).expect("HTML parses");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plans_from_huge_angles_and_tiny_or_huge_robots_verify() {
    for (name, agents) in [
        ("huge_angles", "1,2"),
        ("tiny_r_min", "1"),
        ("huge_r_min", "1,2"),
    ] {
        let dir = crate::common::temp_dir("hostile", name);
        let scenario = repo(&format!("tests/corpus/{name}.ron"));
        let output = plan(&scenario, &dir, agents, &["--no-svg", "--no-animation"]);
        assert_eq!(
            output.status.code(),
            Some(0),
            "{name}: {}",
            text(&output.stderr)
        );
        let plans = plan_files(&dir.join(name));
        assert_eq!(plans.len(), agents.split(',').count(), "{name}");
        let mut args = vec!["verify", "--scenario", &scenario];
        args.extend(plans.iter().map(String::as_str));
        let verified = datamule(&args);
        assert_eq!(
            verified.status.code(),
            Some(0),
            "{name}: {}",
            text(&verified.stdout)
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn the_plan_carries_the_reduced_angles() {
    let dir = crate::common::temp_dir("hostile", "reduced");
    let output = plan(
        &repo("tests/corpus/huge_angles.ron"),
        &dir,
        "1",
        &["--no-svg", "--no-animation"],
    );
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    let plan = std::fs::read_to_string(dir.join("huge_angles/plan-k1.json")).expect("plan");
    let plan: serde_json::Value = serde_json::from_str(&plan).expect("json");
    let angle = plan["scenario"]["agents"][0]["start_angle"]
        .as_f64()
        .expect("start angle");
    assert!((0.0..std::f64::consts::TAU).contains(&angle), "{angle}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn hostile_ids_leave_every_output_parseable() {
    let dir = crate::common::temp_dir("hostile", "ids");
    let output = plan(
        &repo("tests/corpus/hostile_ids.ron"),
        &dir,
        "2",
        &["--trajectory", "--dt", "1"],
    );
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    let folder = dir.join("hostile_ids");
    let read = |file: &str| std::fs::read_to_string(folder.join(file)).expect(file);
    check_svg(&read("plan-k2.svg")).expect("SVG");
    check_svg(&read("times.svg")).expect("times chart");
    let data = check_html(&read("plan-k2.html")).expect("HTML");
    let ids: Vec<&str> = data["nodes"]
        .as_array()
        .expect("nodes")
        .iter()
        .filter_map(|n| n["id"].as_str())
        .collect();
    assert!(ids.contains(&"</script>E1&amp;"), "{ids:?}");
    assert!(ids.contains(&"N1\u{2028}\u{2029}"), "{ids:?}");
    for agent in 1..=2 {
        let csv = read(&format!("plan-k2-agent{agent}.csv"));
        let rows = check_csv(&csv, 7).expect("trajectory CSV");
        assert!(rows > 2);
    }
    let trajectories = read("plan-k2-agent1.csv") + &read("plan-k2-agent2.csv");
    assert!(
        trajectories.contains(",\"a,b\"\"c\"\n") || trajectories.contains(",\"S,\"\"2\"\"\"\n"),
        "a quoted id in a node column"
    );
    let metrics = read("metrics.csv");
    let columns = metrics.lines().next().expect("header").split(',').count();
    check_csv(&metrics, columns).expect("metrics CSV");
    // `draw` re-renders from the plan file alone.
    let plan = folder.join("plan-k2.json").display().to_string();
    let drawn = dir.join("drawn").display().to_string();
    let output = datamule(&["draw", &plan, "--out", &drawn]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    check_svg(&std::fs::read_to_string(dir.join("drawn/plan-k2.svg")).expect("drawn"))
        .expect("drawn SVG");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_control_character_in_an_id_is_a_validation_error_naming_the_node() {
    let output = datamule(&["validate", &repo("tests/corpus/control_char_id.ron")]);
    let stdout = text(&output.stdout);
    assert_eq!(output.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("sensor node `N\\u{1}1` (sensors[0])"),
        "{stdout}"
    );
    assert!(
        stdout.contains("id holds the control character U+0001"),
        "{stdout}"
    );
    assert!(
        !stdout.contains('\u{1}'),
        "the message shows no raw control character"
    );
}

#[test]
fn a_byte_order_mark_is_skipped_in_scenarios_and_plans() {
    let dir = crate::common::temp_dir("hostile", "bom");
    for file in ["bom.ron", "bom.json"] {
        let output = datamule(&["validate", &repo(&format!("tests/corpus/{file}"))]);
        assert_eq!(
            output.status.code(),
            Some(0),
            "{file}: {}",
            text(&output.stdout)
        );
    }
    let output = plan(
        &repo("tests/corpus/bom.ron"),
        &dir,
        "1",
        &["--no-svg", "--no-animation"],
    );
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    let plan = dir.join("bom/plan-k1.json");
    let mut bytes = b"\xef\xbb\xbf".to_vec();
    bytes.extend(std::fs::read(&plan).expect("plan"));
    let with_bom = dir.join("with-bom.json");
    std::fs::write(&with_bom, bytes).expect("write");
    let output = datamule(&["verify", &with_bom.display().to_string()]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stdout));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_sweep_whose_every_run_failed_exits_1_listing_the_failures() {
    let dir = crate::common::temp_dir("hostile", "sweep");
    let out = dir.display().to_string();
    let output = datamule(&[
        "sweep",
        &repo("tests/corpus/huge_data.ron"),
        "--seeds",
        "1..2",
        "--agents",
        "1",
        "--preset",
        "paper",
        "--no-timing",
        "--out",
        &out,
    ]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("all 2 runs of the sweep failed"),
        "{stderr}"
    );
    assert!(
        stderr.contains("seed 1") && stderr.contains("seed 2"),
        "{stderr}"
    );
    assert!(stderr.contains("loops"), "each failure's reason: {stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
