//! The command line through `datamule_cli::cli::run` with real argument vectors, and one end-to-end
//! run of the built binary on `scenarios/fig1.ron`.

use std::path::{Path, PathBuf};
use std::process::Command;

use datamule::{PlanFile, Scenario, ScenarioError, ScenarioProblem};
use datamule_cli::cli::{CliError, run};

use crate::common::repo;

/// A fresh directory under the system temp dir.
fn temp_dir(name: &str) -> PathBuf {
    crate::common::temp_dir("cli", name)
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write test file");
    path.display().to_string()
}

fn run_ok(args: &[&str]) -> String {
    let mut out = Vec::new();
    if let Err(error) = run(args.iter().copied(), &mut out) {
        panic!("{args:?} failed: {error}");
    }
    String::from_utf8(out).expect("utf-8 output")
}

fn run_err(args: &[&str]) -> CliError {
    let mut out = Vec::new();
    match run(args.iter().copied(), &mut out) {
        Ok(()) => panic!("{args:?} succeeded"),
        Err(error) => error,
    }
}

/// The typed error of loading a scenario (what `validate` reports on the file's line).
fn load_err(path: &str) -> CliError {
    match datamule_cli::cli::load_scenario(Some(Path::new(path))) {
        Ok(_) => panic!("{path} loaded"),
        Err(error) => error,
    }
}

const SMALL: &str = r#"(
    field: (width: 100.0, height: 100.0),
    agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
    end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
    sensors: [
        (id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw, priority: 1),
        (id: "N2", center: (70.0, 60.0), radius: 8.0, rotation: cw, priority: 2),
    ],
)"#;

#[test]
fn validate_accepts_every_committed_scenario() {
    for name in [
        "paper.ron",
        "fig1.ron",
        "corridor.ron",
        "two-ends.ron",
        "open-field.json",
        "start-data.ron",
    ] {
        let out = run_ok(&["validate", &repo(&format!("scenarios/{name}"))]);
        assert!(out.contains(": ok ("), "{name}: {out}");
    }
}

#[test]
fn paper_scenario_has_the_papers_setup() {
    let scenario = Scenario::from_path(Path::new(&repo("scenarios/paper.ron"))).expect("valid");
    assert_eq!(
        (scenario.field().width, scenario.field().height),
        (200.0, 200.0)
    );
    assert_eq!(scenario.sensors().len(), 40);
    assert_eq!(scenario.obstacles().len(), 15);
    assert_eq!(scenario.starts().len(), 5);
    assert_eq!(scenario.end_nodes().len(), 1);
    assert_eq!(
        (scenario.robot().speed, scenario.robot().max_turn_rate),
        (4.0, 1.0)
    );
    for radius in [4.0, 5.0, 6.0, 7.0, 8.0] {
        let count = scenario
            .sensors()
            .iter()
            .filter(|s| s.motion.circle().radius == radius)
            .count();
        assert_eq!(count, 8, "radius {radius}");
    }
    let priorities: Vec<u32> = scenario.sensors().iter().map(|s| s.priority).collect();
    assert!(priorities[..10].iter().all(|&p| p == 1));
    assert!(priorities[10..].iter().all(|&p| p == 2));
    assert!(scenario.sensors().iter().all(|s| s.data == 500_000.0));
    // The end node is in the lower-left corner.
    let end = scenario.end_nodes()[0].motion.circle().center;
    assert!(end.x < 20.0 && end.y < 20.0);
    // The embedded default is the same file.
    assert_eq!(
        datamule::PAPER_SCENARIO,
        std::fs::read_to_string(repo("scenarios/paper.ron")).expect("read")
    );
}

#[test]
fn syntax_error_gives_file_line_and_column() {
    let dir = temp_dir("syntax");
    let path = write(
        &dir,
        "bad.ron",
        &SMALL.replace("radius: 5.0,", "radius: 5.0 priority: 1,"),
    );
    let error = load_err(&path);
    let CliError::Scenario(ScenarioError::Parse { line, column, .. }) = &error else {
        panic!("expected a parse error, got {error:?}");
    };
    assert_eq!(*line, 6);
    assert!(*column > 1);
    assert!(
        error.to_string().starts_with(&format!("{path}:6:")),
        "{error}"
    );
}

#[test]
fn unknown_field_is_rejected_with_its_name() {
    let dir = temp_dir("unknown");
    let path = write(
        &dir,
        "bad.ron",
        &SMALL.replace("rotation: cw, priority: 1", "rotation: cw, colour: 3"),
    );
    let message = load_err(&path).to_string();
    assert!(message.contains("colour"), "{message}");
    assert!(message.contains(":6:"), "{message}");
}

#[test]
fn json_unknown_field_is_rejected_too() {
    let dir = temp_dir("json");
    let scenario = Scenario::from_ron_str(SMALL).expect("valid");
    let json =
        scenario
            .model()
            .to_json_string()
            .replacen("\"seed\"", "\"sead\": 1,\n  \"seed\"", 1);
    let path = write(&dir, "bad.json", &json);
    let message = load_err(&path).to_string();
    assert!(message.contains("sead"), "{message}");
}

#[test]
fn nan_is_rejected_naming_the_node() {
    let dir = temp_dir("nan");
    let path = write(
        &dir,
        "nan.ron",
        &SMALL.replace("radius: 8.0", "radius: NaN"),
    );
    let error = load_err(&path);
    let CliError::InvalidScenario { problems, .. } = &error else {
        panic!("expected problems, got {error:?}");
    };
    assert_eq!(problems.len(), 1);
    let message = error.to_string();
    assert!(
        message.contains("`N2`") && message.contains("radius is not finite"),
        "{message}"
    );
}

#[test]
fn validate_reports_several_problems_at_once() {
    let dir = temp_dir("several");
    let text = SMALL
        .replace("radius: 8.0", "radius: 12.0")
        .replace("\"N1\"", "\"E1\"")
        .replace("priority: 2", "priority: 0")
        .replace("center: (10.0, 10.0)", "center: (-10.0, 10.0)");
    let path = write(&dir, "several.ron", &text);
    let error = load_err(&path);
    let CliError::InvalidScenario { problems, .. } = &error else {
        panic!("expected problems, got {error:?}");
    };
    assert!(
        problems.iter().any(
            |p| matches!(p, ScenarioProblem::RadiusOutOfRange { radius, .. } if *radius == 12.0)
        )
    );
    assert!(
        problems
            .iter()
            .any(|p| matches!(p, ScenarioProblem::DuplicateId { id, .. } if id == "E1"))
    );
    assert!(
        problems
            .iter()
            .any(|p| matches!(p, ScenarioProblem::ZeroPriority { .. }))
    );
    assert!(
        problems
            .iter()
            .any(|p| matches!(p, ScenarioProblem::OutsideField { .. }))
    );
    // One line per problem after the heading, and the file is named.
    let message = error.to_string();
    assert!(message.starts_with(&path), "{message}");
    assert_eq!(message.lines().count(), 1 + problems.len(), "{message}");
}

#[test]
fn generate_is_valid_and_deterministic_for_a_seed() {
    let args = [
        "generate",
        "--nodes",
        "12",
        "--obstacles",
        "4",
        "--start-nodes",
        "3",
        "--seed",
        "8",
    ];
    let first = run_ok(&args);
    let second = run_ok(&args);
    assert_eq!(first, second);
    let scenario = Scenario::from_ron_str(&first).expect("generated scenarios validate");
    assert_eq!(scenario.sensors().len(), 12);
    assert_eq!(scenario.obstacles().len(), 4);
    assert_eq!(scenario.starts().len(), 3);
    assert_eq!(scenario.seed(), 8);
    let other = run_ok(&[
        "generate",
        "--nodes",
        "12",
        "--obstacles",
        "4",
        "--start-nodes",
        "3",
        "--seed",
        "9",
    ]);
    assert_ne!(first, other);
}

#[test]
fn generate_writes_json_for_a_json_file() {
    let dir = temp_dir("generate-json");
    let path = dir.join("g.json").display().to_string();
    run_ok(&[
        "generate",
        "--nodes",
        "6",
        "--obstacles",
        "1",
        "--start-nodes",
        "2",
        "--out",
        &path,
    ]);
    let text = std::fs::read_to_string(&path).expect("written");
    assert!(text.starts_with('{'));
    Scenario::from_json_str(&text).expect("valid JSON scenario");
}

#[test]
fn plan_writes_consistent_deterministic_files() {
    let dir = temp_dir("plan");
    let root_a = dir.join("a").display().to_string();
    let root_b = dir.join("b").display().to_string();
    // Each run writes into the folder named after its scenario.
    let out_a = dir.join("a/two-ends").display().to_string();
    let out_b = dir.join("b/two-ends").display().to_string();
    let scenario_path = repo("scenarios/two-ends.ron");
    let printed = run_ok(&[
        "plan",
        &scenario_path,
        "--agents",
        "2,3",
        "--out",
        &root_a,
        "--trajectory",
        "--dt",
        "0.5",
    ]);
    run_ok(&["plan", &scenario_path, "--agents", "2..3", "--out", &root_b]);
    assert!(
        printed.contains("Alg. 2 estimate") && printed.contains("zone"),
        "{printed}"
    );
    let scenario = Scenario::from_path(Path::new(&scenario_path)).expect("valid");
    for k in [2usize, 3] {
        let name = format!("plan-k{k}.json");
        let text = std::fs::read_to_string(Path::new(&out_a).join(&name)).expect("plan written");
        let again = std::fs::read_to_string(Path::new(&out_b).join(&name)).expect("plan written");
        assert_eq!(text, again, "same scenario and seed give the same bytes");
        let plan = PlanFile::from_json_str(&text, &name).expect("plan parses");
        assert_eq!(plan.to_json_string(), text, "round trip is byte-identical");
        assert_eq!(plan.k, k);
        assert_eq!(plan.agents.len(), k);
        assert_eq!(plan.scenario, *scenario.model());
        // Every sensor node is in exactly one sequence, and visited in that order.
        let mut visited: Vec<&str> = plan
            .agents
            .iter()
            .flat_map(|a| a.sequence.iter().map(String::as_str))
            .collect();
        visited.sort_unstable();
        let mut ids: Vec<&str> = scenario.sensors().iter().map(|s| s.id.as_str()).collect();
        ids.sort_unstable();
        assert_eq!(visited, ids);
        for agent in &plan.agents {
            let visit_ids: Vec<&str> = agent.visits.iter().map(|v| v.node.as_str()).collect();
            let sequence: Vec<&str> = agent.sequence.iter().map(String::as_str).collect();
            assert_eq!(visit_ids, sequence);
            assert_eq!(agent.start, scenario.starts()[agent.agent].id);
        }
        // The metrics are what the agents say.
        let full = plan.agents.iter().map(|a| a.t_full).fold(0.0, f64::max);
        assert_eq!(plan.metrics.full_time, full);
        let priority = plan
            .agents
            .iter()
            .flat_map(|a| &a.visits)
            .filter(|v| {
                scenario
                    .sensor_by_id(&v.node)
                    .is_some_and(|(_, s)| s.priority == 1)
            })
            .map(|v| v.arrival + v.download_time)
            .fold(0.0, f64::max);
        assert_eq!(plan.metrics.priority_time, priority);
        assert!(plan.metrics.priority_time <= plan.metrics.full_time);
        assert_eq!(plan.metrics.zone_counts.len(), 7);
        assert_eq!(
            plan.metrics.zone_counts.iter().sum::<u32>() as usize,
            scenario.sensors().len()
        );
        // The independent verifier accepts it.
        let report = datamule_verify::verify_plan(scenario.model(), &plan);
        assert!(report.is_viable(), "{report}");
        // Figures, animation and trajectories.
        let svg =
            std::fs::read_to_string(Path::new(&out_a).join(format!("plan-k{k}.svg"))).expect("svg");
        assert_eq!(svg.matches("class=\"agent-path\"").count(), k);
        // Issue 15: sensor outlines take their reader's colour; obstacle labels have a dark halo
        // (readable on the light hull grey of a thin obstacle).
        let top = scenario.top_priority();
        let others = scenario
            .sensors()
            .iter()
            .filter(|s| Some(s.priority) != top)
            .count();
        assert_eq!(svg.matches("class=\"reader\"").count(), others);
        assert!(
            svg.contains(r##"fill="#fff" stroke="#333" stroke-width="2" paint-order="stroke""##)
        );
        let html = std::fs::read_to_string(Path::new(&out_a).join(format!("plan-k{k}.html")))
            .expect("html");
        assert!(html.contains("plan-data"));
        for agent in &plan.agents {
            let csv = std::fs::read_to_string(
                Path::new(&out_a).join(format!("plan-k{k}-agent{}.csv", agent.agent + 1)),
            )
            .expect("trajectory");
            let mut lines = csv.lines();
            assert_eq!(lines.next(), Some("agent,t,x,y,heading,turn_rate,node"));
            let rows: Vec<Vec<&str>> = lines.map(|line| line.split(',').collect()).collect();
            let last = rows.last().expect("samples");
            // The agent's number as the figures label it, the time rounded to the nanosecond,
            // and the end node being uploaded to at t_full.
            assert_eq!(last[0], (agent.agent + 1).to_string());
            let t: f64 = last[1].parse().expect("time");
            assert!((t - agent.t_full).abs() < 1e-9, "{t} vs {}", agent.t_full);
            assert_eq!(last[6], agent.end);
            assert!(rows.iter().all(|row| row[1].len() < 16), "short times");
            let first_visit = &agent.visits[0];
            assert!(
                rows.iter().any(|row| row[6] == first_visit.node),
                "{} is read in some sample",
                first_visit.node
            );
        }
    }
    assert!(!Path::new(&out_b).join("plan-k2-agent1.csv").exists());
    // The times chart has one bar per series and k, and the summary files are written.
    let chart = std::fs::read_to_string(Path::new(&out_a).join("times.svg")).expect("chart");
    assert_eq!(chart.matches("class=\"bar\"").count(), 3 * 2);
    let csv = std::fs::read_to_string(Path::new(&out_a).join("metrics.csv")).expect("metrics");
    assert_eq!(csv.lines().count(), 1 + 2);
    assert!(
        csv.starts_with("scenario,preset,seed,k,estimated_time,full_time,priority_time,zone_1,")
    );
    assert!(
        csv.lines()
            .nth(1)
            .is_some_and(|row| row.starts_with("two-ends,improved,11,2,")),
        "{csv}"
    );
    let summary = std::fs::read_to_string(Path::new(&out_a).join("summary.txt")).expect("summary");
    assert_eq!(summary, printed);
}

#[test]
fn plan_rejects_bad_agent_counts() {
    let dir = temp_dir("counts");
    let out = dir.display().to_string();
    let fig1 = repo("scenarios/fig1.ron");
    for agents in ["0", "3", "two", "1,3", "3..1"] {
        let error = run_err(&["plan", &fig1, "--agents", agents, "--out", &out]);
        assert!(matches!(error, CliError::Usage(_)), "{agents}: {error:?}");
    }
    // Nothing was written: the counts are checked before planning.
    assert!(!dir.join("fig1").exists());
}

#[test]
fn help_documents_every_flag() {
    let help = run_ok(&["plan", "--help"]);
    for flag in [
        "--agents",
        "--seed",
        "--out",
        "--preset",
        "--trajectory",
        "--dt",
        "--no-svg",
        "--no-animation",
    ] {
        assert!(help.contains(flag), "{flag} missing from:\n{help}");
    }
    let top = run_ok(&["--help"]);
    for command in ["plan", "validate", "generate", "mtsp", "verify", "simulate"] {
        assert!(top.contains(command), "{command} missing from:\n{top}");
    }
    let generate = run_ok(&["generate", "--help"]);
    for flag in [
        "--nodes",
        "--obstacles",
        "--start-nodes",
        "--seed",
        "--field",
        "--out",
    ] {
        assert!(generate.contains(flag), "{flag} missing");
    }
}

#[test]
fn mtsp_prints_the_longest_tour_last() {
    let out = run_ok(&[
        "mtsp",
        &repo("crates/aco-cluster/data/eil51.tsp"),
        "--salesmen",
        "2",
        "--cycles",
        "3",
    ]);
    let last = out.lines().last().expect("output");
    assert!(last.starts_with("longest tour length"), "{out}");
}

#[test]
fn binary_plans_fig1_end_to_end() {
    let root = temp_dir("binary");
    let dir = root.join("fig1");
    let output = Command::new(env!("CARGO_BIN_EXE_datamule"))
        .args(["plan", &repo("scenarios/fig1.ron"), "--out"])
        .arg(&root)
        .output()
        .expect("binary runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    // No progress bar when stderr is not a terminal.
    assert!(output.stderr.is_empty());
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("planned t_full"), "{stdout}");

    let text = std::fs::read_to_string(dir.join("plan-k1.json")).expect("plan written");
    let plan = PlanFile::from_json_str(&text, "plan-k1.json").expect("plan parses");
    assert_eq!(plan.agents[0].sequence, vec!["N1".to_string()]);
    // The obstacle blocks the direct tangent: the path wraps its hull.
    assert!(
        plan.agents[0]
            .segments
            .iter()
            .any(|s| s.role() == datamule::SegmentRole::Obstacle)
    );
    let svg = std::fs::read_to_string(dir.join("plan-k1.svg")).expect("svg written");
    assert!(svg.contains("class=\"agent-path\""));
    assert!(svg.contains("class=\"hull\""));
    assert!(svg.contains(" A "), "arcs are SVG arcs");
    assert!(dir.join("plan-k1.html").exists());

    let verify = Command::new(env!("CARGO_BIN_EXE_datamule"))
        .args(["verify", "--scenario"])
        .arg(repo("scenarios/fig1.ron"))
        .arg(dir.join("plan-k1.json"))
        .output()
        .expect("binary runs");
    assert!(
        verify.status.success(),
        "{}",
        String::from_utf8_lossy(&verify.stdout)
    );

    // A plan verifies and draws on its own, from the scenario copy it carries.
    let alone = Command::new(env!("CARGO_BIN_EXE_datamule"))
        .arg("verify")
        .arg(dir.join("plan-k1.json"))
        .output()
        .expect("binary runs");
    assert!(
        alone.status.success(),
        "{}",
        String::from_utf8_lossy(&alone.stdout)
    );
    let drawn = dir.join("drawn");
    let draw = Command::new(env!("CARGO_BIN_EXE_datamule"))
        .arg("draw")
        .arg(dir.join("plan-k1.json"))
        .arg("--out")
        .arg(&drawn)
        .output()
        .expect("binary runs");
    assert!(
        draw.status.success(),
        "{}",
        String::from_utf8_lossy(&draw.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(drawn.join("plan-k1.svg")).expect("drawn svg"),
        svg,
        "drawing a plan file alone gives the same figure"
    );

    let missing = Command::new(env!("CARGO_BIN_EXE_datamule"))
        .args(["validate", "no/such/file.ron"])
        .output()
        .expect("binary runs");
    assert_eq!(missing.status.code(), Some(3));
    let stdout = String::from_utf8_lossy(&missing.stdout);
    assert!(
        stdout.starts_with("no/such/file.ron: cannot read no/such/file.ron"),
        "{stdout}"
    );
}

#[test]
fn verify_rejects_a_tampered_plan() {
    let root = temp_dir("tampered");
    let dir = root.join("fig1");
    let out = root.display().to_string();
    let fig1 = repo("scenarios/fig1.ron");
    run_ok(&["plan", &fig1, "--out", &out, "--no-svg", "--no-animation"]);
    let path = dir.join("plan-k1.json");
    let mut plan = PlanFile::from_json_str(&std::fs::read_to_string(&path).expect("plan"), "plan")
        .expect("parses");
    // Leaving N1 before its download can complete breaks the contact-time condition.
    let visit = &mut plan.agents[0].visits[0];
    visit.download_time /= 4.0;
    plan.agents[0]
        .segments
        .retain(|s| s.role() != datamule::SegmentRole::Visit);
    let tampered = write(&dir, "tampered.json", &plan.to_json_string());
    let rejected = |error: CliError| {
        assert!(
            matches!(
                error,
                CliError::Checked {
                    failed: 1,
                    unreadable: 0,
                    total: 1,
                    ..
                }
            ),
            "{error:?}"
        );
    };
    rejected(run_err(&["verify", "--scenario", &fig1, &tampered]));
    rejected(run_err(&["verify", &tampered]));
    // The untouched plan passes both ways.
    let path = path.display().to_string();
    run_ok(&["verify", "--scenario", &fig1, &path]);
    run_ok(&["verify", &path]);
    // A scenario where a plan belongs is a usage error naming `--scenario`.
    let error = run_err(&["verify", &fig1]);
    assert!(matches!(error, CliError::Usage(_)), "{error:?}");
    assert!(
        error.message().contains("--scenario"),
        "{}",
        error.message()
    );
}

/// Issue 12: on the embedded scenario the zone table counts as the paper's Table 2 does, the
/// sensor visits, the k start visits and the k uploads: 40 + 2k.
#[test]
fn plan_zone_table_sums_to_forty_plus_two_k_on_the_paper_scenario_issue_12() {
    let dir = temp_dir("table2");
    let out = dir.display().to_string();
    let printed = run_ok(&[
        "plan",
        "--agents",
        "2,5",
        "--out",
        &out,
        "--no-svg",
        "--no-animation",
    ]);
    let row = |name: &str| {
        printed
            .lines()
            .find(|line| line.trim_start().starts_with(name))
            .map(|line| {
                line.split_whitespace()
                    .skip(1)
                    .collect::<Vec<_>>()
                    .join(" ")
            })
    };
    assert_eq!(row("sensors ").as_deref(), Some("40 40"), "{printed}");
    assert_eq!(row("start ").as_deref(), Some("2 5"), "{printed}");
    assert_eq!(row("end ").as_deref(), Some("2 5"), "{printed}");
    assert_eq!(row("total ").as_deref(), Some("44 50"), "{printed}");
    for k in [2u32, 5] {
        let path = dir.join("paper").join(format!("plan-k{k}.json"));
        let plan = PlanFile::from_json_str(&std::fs::read_to_string(&path).expect("plan"), "plan")
            .expect("plan parses");
        let m = &plan.metrics;
        let all: u32 = m
            .zone_counts
            .iter()
            .chain(&m.start_zone_counts)
            .chain(&m.end_zone_counts)
            .sum();
        assert_eq!(all, 40 + 2 * k);
        assert!(
            plan.agents
                .iter()
                .all(|a| a.start_visit.as_ref().is_some_and(|v| v.zone >= 1))
        );
    }
}

/// One default seed (0) and one default preset (`paper`) for every command; `plan` takes the
/// scenario's own, which default to the same.
#[test]
fn every_command_defaults_to_the_paper_preset_and_seed_0() {
    let dir = temp_dir("defaults");
    // generate: seed 0, written into the scenario.
    let generated = run_ok(&[
        "generate",
        "--nodes",
        "4",
        "--obstacles",
        "1",
        "--start-nodes",
        "1",
    ]);
    let model = datamule::ScenarioFile::from_ron_str(&generated, "generated").expect("parses");
    assert_eq!(model.seed, 0);
    assert!(
        model.name.as_deref().is_some_and(|n| n.contains("seed 0")),
        "{:?}",
        model.name
    );
    // sweep: seeds 0..4, the paper preset.
    let out = dir.join("sweep");
    run_ok(&[
        "sweep",
        &repo("scenarios/fig1.ron"),
        "--agents",
        "1",
        "--no-timing",
        "--out",
        out.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(out.join("sweep.jsonl")).expect("sweep.jsonl");
    let records = datamule_cli::sweep::read_records(&text).expect("records");
    let seeds: Vec<u64> = records.iter().map(|r| r.seed).collect();
    assert_eq!(seeds, [0, 1, 2, 3, 4]);
    assert!(records.iter().all(|r| r.preset == datamule::Preset::Paper));
    // mtsp: seed 0, the paper preset.
    let tsp = write(
        &dir,
        "t.tsp",
        "NAME : t\nTYPE : TSP\nDIMENSION : 4\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 10 0\n3 10 10\n4 0 10\nEOF\n",
    );
    let printed = run_ok(&["mtsp", &tsp, "--salesmen", "2", "--cycles", "2"]);
    assert!(printed.contains("preset paper, seed 0"), "{printed}");
    // plan: the scenario's seed and preset (SMALL sets neither: 0, paper).
    let small = write(&dir, "small.ron", SMALL);
    let plans = dir.join("plans");
    run_ok(&[
        "plan",
        &small,
        "--no-svg",
        "--no-animation",
        "--out",
        plans.to_str().unwrap(),
    ]);
    let plan = datamule::PlanFile::from_json_str(
        &std::fs::read_to_string(plans.join("small").join("plan-k1.json")).expect("plan"),
        "plan",
    )
    .expect("parses");
    assert_eq!((plan.seed, plan.preset), (0, datamule::Preset::Paper));
}

/// `simulate` on the two-ends plans: the summary printed, the JSON list and the chart written,
/// the same bytes for the same seed.
#[test]
fn simulate_prints_summaries_and_writes_json_and_chart() {
    let dir = temp_dir("simulate");
    let root = dir.display().to_string();
    run_ok(&[
        "plan",
        &repo("scenarios/two-ends.ron"),
        "--agents",
        "2,3",
        "--out",
        &root,
        "--no-svg",
        "--no-animation",
    ]);
    let plan2 = dir.join("two-ends/plan-k2.json").display().to_string();
    let plan3 = dir.join("two-ends/plan-k3.json").display().to_string();
    let json = dir.join("sim.json").display().to_string();
    let chart = dir.join("sim.svg").display().to_string();
    let args = [
        "simulate",
        &plan2,
        &plan3,
        "--runs",
        "30",
        "--start-delay",
        "1",
        "--speed-error",
        "1",
        "--policy",
        "reactive",
        "--seed",
        "5",
        "--json",
        &json,
        "--chart",
        &chart,
    ];
    let printed = run_ok(&args);
    assert!(
        printed.contains(&format!("{plan2}: k = 2, 30 runs, policy reactive")),
        "{printed}"
    );
    assert!(printed.contains("all data in 30 of 30 runs"), "{printed}");
    assert!(
        printed.contains("mission time: p50") && printed.contains("separation:"),
        "{printed}"
    );
    let text = std::fs::read_to_string(&json).expect("json written");
    let value: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let entries = value.as_array().expect("a list");
    assert_eq!(entries.len(), 2);
    assert_eq!(entries[1]["k"], 3);
    assert_eq!(entries[0]["summary"]["runs"], 30);
    assert_eq!(entries[0]["summary"]["runs_all_data"], 30);
    let svg = std::fs::read_to_string(&chart).expect("chart written");
    datamule_testkit::outputs::check_svg(&svg).expect("the chart is SVG");
    assert!(svg.contains("data collected"), "{svg}");
    run_ok(&args);
    assert_eq!(std::fs::read_to_string(&json).expect("again"), text);
    // Without errors every run is the plan.
    let exact = run_ok(&["simulate", &plan2, "--runs", "3"]);
    assert!(exact.contains("all data in 3 of 3 runs; 0 of"), "{exact}");
}

#[test]
fn simulate_rejects_bad_arguments_and_plans() {
    let dir = temp_dir("simulate-errors");
    let root = dir.display().to_string();
    run_ok(&[
        "plan",
        &repo("scenarios/fig1.ron"),
        "--out",
        &root,
        "--no-svg",
        "--no-animation",
    ]);
    let plan = dir.join("fig1/plan-k1.json").display().to_string();
    for (args, expected) in [
        (vec!["--runs", "0"], "--runs must be at least 1"),
        (
            vec!["--start-delay=-1"],
            "--start-delay must be a number of seconds at least 0",
        ),
        (
            vec!["--speed-error", "100"],
            "--speed-error must be a percentage",
        ),
        (
            vec!["--node-speed-error", "nan"],
            "--node-speed-error must be a percentage",
        ),
    ] {
        let mut full = vec!["simulate", plan.as_str()];
        full.extend(args);
        let error = run_err(&full);
        assert_eq!(error.exit_code(), 2, "{full:?}: {error}");
        assert!(error.message().contains(expected), "{}", error.message());
    }
    // A scenario where a plan belongs, a missing file, a plan naming a node its scenario lacks.
    let error = run_err(&["simulate", &repo("scenarios/fig1.ron")]);
    assert_eq!(error.exit_code(), 2, "{error}");
    let error = run_err(&["simulate", &dir.join("missing.json").display().to_string()]);
    assert_eq!(error.exit_code(), 3, "{error}");
    let mut bad: PlanFile =
        PlanFile::from_json_str(&std::fs::read_to_string(&plan).expect("plan"), "plan")
            .expect("plan");
    bad.agents[0].visits[0].node = "N99".into();
    let bad_path = write(&dir, "bad.json", &bad.to_json_string());
    let error = run_err(&["simulate", &bad_path]);
    assert_eq!(error.exit_code(), 1, "{error}");
    assert!(
        error
            .message()
            .contains("sensor node `N99` is not in the plan's scenario"),
        "{}",
        error.message()
    );
}

/// Plans the embedded scenario for k = 3 into `dir` (no figures); the plan file's path.
fn paper_plan_k3(dir: &Path) -> String {
    let root = dir.display().to_string();
    run_ok(&[
        "plan",
        "--agents",
        "3",
        "--out",
        &root,
        "--no-svg",
        "--no-animation",
    ]);
    dir.join("paper/plan-k3.json").display().to_string()
}

#[test]
fn replan_continues_a_late_robot_and_reads_an_added_node_issue_25() {
    let dir = temp_dir("replan");
    let plan = paper_plan_k3(&dir);
    let added = dir.join("added.ron");
    std::fs::write(
        &added,
        "[(id: \"NEW\", center: (100.0, 20.0), radius: 5.0, rotation: ccw, data: 400000.0)]",
    )
    .expect("writes");
    let out = dir.join("late").display().to_string();
    let args = ["replan", &plan, "--at", "50", "--late", "2:1.5", "--add"];
    let mut args = args.to_vec();
    let added = added.display().to_string();
    args.extend([added.as_str(), "--out", &out]);
    let printed = run_ok(&args);
    assert!(printed.contains("verifier: viable"), "{printed}");
    let text = std::fs::read_to_string(dir.join("late/plan-replanned.json")).expect("written");
    let replanned = PlanFile::from_json_str(&text, "replanned").expect("a version 2 plan");
    let info = replanned.replan.as_ref().expect("replan record");
    assert_eq!((replanned.version, info.at), (2, 50.0));
    assert_eq!(info.restarts[1].late, 1.5);
    let reads_new = replanned
        .agents
        .iter()
        .flat_map(|a| &a.visits)
        .filter(|v| v.node == "NEW")
        .count();
    assert_eq!(reads_new, 1);
    // Bad input is refused naming what is wrong.
    let error = run_err(&["replan", &plan, "--at", "50", "--lost", "7"]).to_string();
    assert!(
        error.contains("robot 7") && error.contains("1 to 3"),
        "{error}"
    );
    let error = run_err(&["replan", &plan, "--at", "1e9", "--lost", "1"]).to_string();
    assert!(error.contains("--at"), "{error}");
    // A status file: malformed (file, line and column named), then claiming too many bytes.
    let status = dir.join("status.json");
    std::fs::write(
        &status,
        "{\"format\": \"datamule-status\",\n \"version\": 1, \"read\": [}",
    )
    .expect("writes");
    let status = status.display().to_string();
    let error = run_err(&["replan", &plan, "--at", "50", "--status", &status]).to_string();
    assert!(error.contains("status.json:2:"), "{error}");
    let first = &replanned.agents[0].visits[0];
    std::fs::write(
        &status,
        format!(
            "{{\"format\": \"datamule-status\", \"version\": 1, \"read\": [{{\"agent\": 0, \"node\": \"{}\", \"bytes\": {}}}]}}",
            first.node,
            first.data * 3.0
        ),
    )
    .expect("writes");
    let error = run_err(&["replan", &plan, "--at", "50", "--status", &status]).to_string();
    assert!(
        error.contains("status entry 1") && error.contains(&first.node),
        "{error}"
    );
}

#[test]
fn simulate_fail_replan_collects_what_the_lost_robot_had_not_read_issue_25() {
    let dir = temp_dir("simulate-fail");
    let plan = paper_plan_k3(&dir);
    let json = |name: &str, replan: bool| {
        let file = dir.join(name).display().to_string();
        let mut args = vec![
            "simulate", &plan, "--runs", "5", "--fail", "2@60", "--json", &file,
        ];
        if replan {
            args.push("--replan");
        }
        run_ok(&args);
        let text = std::fs::read_to_string(&file).expect("written");
        let value: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        value[0]["summary"]["data_collected"]
            .as_f64()
            .expect("a fraction")
    };
    let (carried_on, replanned) = (json("on.json", false), json("replanned.json", true));
    // Carrying on loses everything robot 2 was to read; replanning only what it had read.
    assert!(
        carried_on < replanned && replanned < 1.0,
        "{carried_on} {replanned}"
    );
    let error = run_err(&["simulate", &plan, "--fail", "9@60"]).to_string();
    assert!(error.contains("robots 1 to 3"), "{error}");
}
