//! The hostile-input corpus (`tests/corpus/`): every file either gives a typed error whose
//! message names the culprit, or a plan that the verifier accepts; never a panic, never a hang.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use datamule::error::error_chain as chain;
use datamule::{PlanOptions, Scenario, plan};
use datamule_verify::verify_plan;

/// How long one corpus case may take before it counts as a hang (a bound, not a benchmark):
/// generous, since CI runs the suite's tests side by side on two cores (the 10 000-node case
/// alone takes about 30 s there).
pub const CASE_BOUND: Duration = Duration::from_secs(300);

/// What a corpus case must give.
#[derive(Debug, Clone, Copy)]
pub enum Expect {
    /// A typed error whose message (with its sources) contains every one of these substrings.
    Error(&'static [&'static str]),
    /// A plan for every `k` up to the number of start nodes, each verified viable.
    Plan,
    /// Either a verified plan or an error naming all of these (cases on a legitimate edge,
    /// such as a circle exactly tangent to a hull, or coordinates near the f64 range).
    PlanOrError(&'static [&'static str]),
}

use Expect::{Error, Plan, PlanOrError};

/// Every corpus file with its expected outcome.
pub const CASES: &[(&str, Expect)] = &[
    ("empty.ron", Error(&["empty.ron:"])),
    ("syntax_error.ron", Error(&["syntax_error.ron:5:"])),
    ("syntax_error.json", Error(&["syntax_error.json:2:"])),
    ("wrong_type.ron", Error(&["wrong_type.ron:5:56", "float"])),
    ("wrong_type.json", Error(&["wrong_type.json:2:", "wide"])),
    (
        "unknown_field.ron",
        Error(&["unknown_field.ron:5:", "colour"]),
    ),
    ("missing_sensors.ron", Error(&["sensors"])),
    ("huge_number.json", Error(&["huge_number.json:2:"])),
    ("zones_overflow.ron", Error(&["zones_overflow.ron:5:"])),
    (
        "nan_radius.ron",
        Error(&["sensor node `N1` (sensors[0])", "radius is not finite"]),
    ),
    (
        "infinite_center.ron",
        Error(&["sensor node `N1` (sensors[0])", "center x is not finite"]),
    ),
    (
        "nan_obstacle_vertex.ron",
        Error(&["obstacle 1", "vertex x is not finite"]),
    ),
    (
        "negative_data.ron",
        Error(&["sensor node `N1` (sensors[0])", "data must not be negative"]),
    ),
    (
        "negative_speed.ron",
        Error(&["robot: speed must be positive"]),
    ),
    (
        "huge_radius.ron",
        Error(&[
            "sensor node `N1` (sensors[0])",
            "assumption 1",
            "not inside the field",
        ]),
    ),
    ("zero_zones.ron", Error(&["rate: zones must be at least 1"])),
    (
        "zero_priority.ron",
        Error(&["sensor node `N1` (sensors[0])", "priority"]),
    ),
    ("empty_obstacle.ron", Error(&["obstacle 1", "no vertices"])),
    ("duplicate_ids.ron", Error(&["duplicate id `S1`"])),
    (
        "too_many_agents.ron",
        Error(&["2 agents but only 1 sensor nodes"]),
    ),
    ("no_end_nodes.ron", Error(&["no end nodes"])),
    (
        "outside_field.ron",
        Error(&["sensor node `N1` (sensors[0])", "not inside the field"]),
    ),
    (
        "coincident_circles.ron",
        Error(&["`N1`", "`N2`", "concentric"]),
    ),
    ("overlapping_opposite.ron", Error(&["`N1`", "`N2`"])),
    (
        "start_inside_hull.ron",
        Error(&["start node `S1` (agents[0])", "safety hull of obstacle 1"]),
    ),
    (
        "enclosed_node.ron",
        Error(&["sensor node `N1` (sensors[0])", "safety hull"]),
    ),
    ("huge_field.ron", PlanOrError(&["`S1`", "`N1`"])),
    ("huge_data.ron", Error(&["N1", "loops"])),
    ("point_obstacle.ron", Plan),
    ("collinear_obstacle.ron", Plan),
    ("repeated_point_obstacle.ron", Plan),
    ("circle_tangent_to_hull.ron", Plan),
    ("zero_data.ron", Plan),
    // Found by fuzzing: transfers at 5e73 bytes/s take less than the times' resolution.
    ("huge_base_rate.ron", Plan),
    // Found by fuzzing: a download of about 2e10 s; joints are only known to rounding.
    ("huge_data_loops.ron", Plan),
    // Found by fuzzing: a vertex 3.7e36 m away made the verifier's arc-segment distance
    // cancel to zero (a false "clearance 0"), and a vertex 1e104 m away made the safety hull
    // lose the obstacle; validation now rejects vertices far outside the field.
    (
        "far_obstacle_vertex.json",
        Error(&["obstacle 1 (obstacles[0])", "outside the field"]),
    ),
    (
        "obstacle_vertex_1e104.ron",
        Error(&["obstacle 2 (obstacles[1])", "outside the field"]),
    ),
    ("valid.json", Plan),
    // Issue 17: angles far from zero are reduced once on input, so planner and verifier agree.
    ("huge_angles.ron", Plan),
    (
        "infinite_angle.ron",
        Error(&[
            "start node `S1` (agents[0]): start_angle is not finite (-inf)",
            "sensor node `N1` (sensors[0]): initial_angle is not finite (NaN)",
        ]),
    ),
    // Issue 17: tolerances relative to the scenario's scale, at Rmin = 1 µm and 1 km.
    ("tiny_r_min.ron", Plan),
    // Issue 26, found by fuzzing: the planner's touch tolerance on hulls scales with Rmin.
    ("fuzz_micro_hull.ron", Plan),
    ("huge_r_min.ron", Plan),
    ("tiny_speed.ron", Plan),
    ("huge_speed.ron", Plan),
    // Issue 26, found by fuzzing: the verifier's margin check spans one node period at most.
    ("fuzz_fast_robot_margin.ron", Plan),
    // Issue 17: 1e8 loops on one stay; every output stays small (one circle, a count label).
    ("tiny_base_rate.ron", Plan),
    // Issue 26: two robots circling for months at once, a few tens of metres apart.
    ("many_loops_two_robots.ron", Plan),
    // Issue 17: a byte-order mark is skipped.
    ("bom.ron", Plan),
    ("bom.json", Plan),
    // Issue 17: ids that are markup, script or CSV text are escaped in every output ...
    ("hostile_ids.ron", Plan),
    // ... and control characters, which XML cannot hold, are refused.
    (
        "control_char_id.ron",
        Error(&[
            "sensor node `N\\u{1}1` (sensors[0])",
            "id holds the control character U+0001",
        ]),
    ),
    (
        "control_char_name.ron",
        Error(&["scenario: name holds the control character U+001B"]),
    ),
    // Issue 17: unbounded work. Algorithm 5 with 10^12 cycles or ants is refused by its work
    // limit before any walk; the exact search on 30 nodes and 25 obstacles stops at it.
    (
        "dynamic_cycles_1e12.ron",
        Error(&[
            "agent 1 (start `S1`)",
            "algorithm 5",
            "solver.dynamic.cycles",
        ]),
    ),
    (
        "dynamic_ants_1e12.ron",
        Error(&["agent 1 (start `S1`)", "algorithm 5", "solver.dynamic.ants"]),
    ),
    (
        "exact_search_work_limit.ron",
        Error(&[
            "agent 1 (start `S1`)",
            "exact branch and bound",
            "20000000 stays",
            "solver.dynamic.max_stays",
        ]),
    ),
];

/// The outcome of one scenario text: `Ok(number of verified plans)` or the error message with
/// its sources.
pub fn run_text(text: &str, path: Option<&Path>, origin: &str) -> Result<usize, String> {
    let scenario = Scenario::from_str_auto(text, path, origin).map_err(|e| chain(&e))?;
    let mut plans = 0;
    for k in 1..=scenario.starts().len().min(scenario.sensors().len()) {
        let plan_file = plan(&scenario, &PlanOptions::new(k)).map_err(|e| chain(&e))?;
        let report = verify_plan(scenario.model(), &plan_file);
        assert!(
            report.is_viable(),
            "{origin}: the planner's plan for k = {k} is not viable:\n{report}"
        );
        check_outputs(&scenario, &plan_file, &format!("{origin} k = {k}"));
        plans += 1;
    }
    Ok(plans)
}

/// Renders every output `datamule plan` writes for `plan_file` and checks that each parses:
/// the SVG figure and the HTML page (its figure and its embedded data), every agent's
/// trajectory CSV at the default step (or the typed refusal naming the agent when it would be
/// too long), and the metrics CSV. A renderer that hangs on a corpus file fails the case's
/// time bound.
pub fn check_outputs(scenario: &Scenario, plan_file: &datamule::PlanFile, what: &str) {
    use datamule_cli::trajectory::{TRAJECTORY_HEADER, check_sample_count, trajectory_csv};
    use datamule_testkit::outputs::{check_csv, check_html, check_svg};
    let svg = datamule_cli::svg::plan_svg(scenario, plan_file);
    check_svg(&svg).unwrap_or_else(|e| panic!("{what}: {e}"));
    let html = datamule_cli::animation::plan_html(scenario, plan_file);
    let data = check_html(&html).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!(
        data["agents"].as_array().map(Vec::len),
        Some(plan_file.agents.len()),
        "{what}: the page's data lists every agent"
    );
    let columns = TRAJECTORY_HEADER.split(',').count();
    let dt = datamule_cli::cli::DEFAULT_DT;
    for agent in &plan_file.agents {
        match check_sample_count(agent, dt) {
            Ok(()) => {
                let csv = trajectory_csv(agent, scenario.robot().speed, dt)
                    .unwrap_or_else(|e| panic!("{what}: {e}"));
                let rows = check_csv(&csv, columns).unwrap_or_else(|e| panic!("{what}: {e}"));
                assert!(rows >= 2, "{what}: a trajectory of {rows} samples");
            }
            Err(refusal) => {
                let message = refusal.to_string();
                assert!(
                    message.contains(&format!("agent {}", agent.agent + 1)),
                    "{what}: {message}"
                );
            }
        }
    }
    let metrics = datamule_cli::report::metrics_csv(what, std::slice::from_ref(plan_file));
    let header = metrics.lines().next().unwrap_or_default();
    let columns = header.split(',').count();
    check_csv(&metrics, columns).unwrap_or_else(|e| panic!("{what}: {e}"));
}

/// Runs `job` on its own thread; a panic or a run longer than [`CASE_BOUND`] fails the test.
pub fn bounded<T: Send + 'static>(name: &str, job: impl FnOnce() -> T + Send + 'static) -> T {
    let (sender, receiver) = mpsc::channel();
    let handle = std::thread::spawn(move || {
        let _ = sender.send(job());
    });
    match receiver.recv_timeout(CASE_BOUND) {
        Ok(value) => {
            let _ = handle.join();
            value
        }
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("{name}: no answer within {CASE_BOUND:?}"),
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            let panic = handle.join().err().map(|payload| {
                payload
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default()
            });
            panic!("{name}: panicked: {}", panic.unwrap_or_default())
        }
    }
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus")
}

fn check(file: &'static str, expected: Expect) {
    let path = corpus_dir().join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
    let outcome = bounded(file, move || run_text(&text, Some(&path), file));
    match (expected, outcome) {
        (Plan, Ok(plans)) => assert!(plans > 0, "{file}: no plan made"),
        (Plan, Err(message)) => panic!("{file}: expected a verified plan, got error: {message}"),
        (PlanOrError(_), Ok(plans)) => assert!(plans > 0, "{file}: no plan made"),
        (Error(parts) | PlanOrError(parts), Err(message)) => {
            for part in parts {
                assert!(message.contains(part), "{file}: `{part}` not in: {message}");
            }
        }
        (Error(parts), Ok(_)) => panic!("{file}: expected an error naming {parts:?}, got a plan"),
    }
}

#[test]
fn every_corpus_file_is_listed() {
    let mut files: Vec<String> = std::fs::read_dir(corpus_dir())
        .expect("corpus dir")
        .filter_map(|entry| entry.ok())
        .map(|entry| entry.file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".ron") || name.ends_with(".json"))
        .collect();
    files.sort();
    let mut listed: Vec<String> = CASES.iter().map(|(name, _)| name.to_string()).collect();
    listed.sort();
    assert_eq!(files, listed);
}

#[test]
fn corpus_gives_typed_errors_or_verified_plans() {
    let mut failures = Vec::new();
    for &(file, expected) in CASES {
        if let Err(payload) = std::panic::catch_unwind(|| check(file, expected)) {
            let message = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failures.push(message);
        }
    }
    assert!(
        failures.is_empty(),
        "{} corpus failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// A scenario too large to keep as a file: `sensors` nodes on a 20 m grid (radius 4-8 m,
/// alternating rotations), one obstacle of `vertices` points on a circle beside them, and the
/// last sensor node a copy of the first (same id, same circle).
fn large_scenario(sensors: usize, vertices: usize) -> String {
    use std::fmt::Write as _;
    let columns = (sensors as f64).sqrt().ceil() as usize;
    let side = 20.0 * (columns as f64 + 2.0) + 200.0;
    let mut text = format!(
        "(field: (width: {side:.1}, height: {side:.1}),\n\
         agents: [(id: \"S1\", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],\n\
         end_nodes: [(id: \"E1\", center: (10.0, 30.0), radius: 4.0, rotation: ccw)],\n\
         sensors: [\n"
    );
    let node = |index: usize| {
        let (x, y) = (
            30.0 + 20.0 * (index % columns) as f64,
            30.0 + 20.0 * (index / columns) as f64,
        );
        let rotation = if index.is_multiple_of(2) { "cw" } else { "ccw" };
        let radius = 4.0 + (index % 5) as f64;
        format!(
            "(id: \"N{}\", center: ({x:.1}, {y:.1}), radius: {radius:.1}, rotation: {rotation}),\n",
            index + 1
        )
    };
    for index in 0..sensors - 1 {
        text.push_str(&node(index));
    }
    text.push_str(&node(0));
    text.push_str("],\nobstacles: [(vertices: [");
    for vertex in 0..vertices {
        let angle = std::f64::consts::TAU * vertex as f64 / vertices as f64;
        let _ = write!(
            text,
            "({:.6}, {:.6}),",
            side - 80.0 + 50.0 * angle.cos(),
            side - 80.0 + 50.0 * angle.sin()
        );
    }
    text.push_str("])],\n)\n");
    text
}

/// Issue 17: validation compared every pair of sensor nodes (40 000 took a minute in a release
/// build) and every pair of an obstacle's points (100 000 took 16 s). Both now use an index;
/// the problems are still found: the duplicated last node repeats the first one's id and
/// circle (a concentric pair).
#[test]
fn large_scenarios_validate_within_the_bound() {
    let text = large_scenario(40_000, 100_000);
    let outcome = bounded("40 000 sensors, 100 000 vertices", move || {
        Scenario::from_str_auto(&text, None, "<large>")
            .map(|_| ())
            .map_err(|e| chain(&e))
    });
    let message = outcome.expect_err("the last node duplicates the first");
    for part in [
        "duplicate id `N1`",
        "sensor node `N1` (sensors[0])",
        "sensor node `N1` (sensors[39999])",
        "concentric",
    ] {
        assert!(message.contains(part), "`{part}` not in: {message}");
    }
}

/// Issue 26: one obstacle of 100 000 points in a disc (a point cloud whose hull is small): the
/// verifier merged the points within its tolerance by comparing each with every point kept
/// (30 s a plan in a release build, three times per obstacle); the plan is now made, verified
/// and rendered within the bound, and its outputs stay small (the figures draw the hull).
#[test]
fn an_obstacle_of_100_000_points_plans_verifies_and_renders_within_the_bound() {
    let text = point_obstacle_scenario(100_000, false);
    let outcome = bounded("an obstacle of 100 000 points", move || {
        let scenario = Scenario::from_ron_str(&text).map_err(|e| chain(&e))?;
        let plan_file = plan(&scenario, &PlanOptions::new(2)).map_err(|e| chain(&e))?;
        let report = verify_plan(scenario.model(), &plan_file);
        assert!(report.is_viable(), "not viable:\n{report}");
        check_outputs(&scenario, &plan_file, "an obstacle of 100 000 points");
        let svg = datamule_cli::svg::plan_svg(&scenario, &plan_file);
        let html = datamule_cli::animation::plan_html(&scenario, &plan_file);
        Ok::<_, String>((svg.len(), html.len()))
    });
    let (svg, html) = outcome.expect("plans");
    assert!(
        svg < 100_000 && html < 200_000,
        "figure {svg} B, page {html} B"
    );
}

/// Issue 26: a round obstacle of 10 000 points has a safety hull of 10 000 corners, and
/// planning around it grows with their square (1000 corners: 14 s, 3000: minutes in a release
/// build); validation now refuses it, naming the obstacle, the corners and the limit.
#[test]
fn a_hull_with_more_corners_than_the_limit_is_refused_naming_the_obstacle() {
    let text = point_obstacle_scenario(10_000, true);
    let error = bounded("a round obstacle of 10 000 points", move || {
        Scenario::from_ron_str(&text)
            .map(|_| ())
            .map_err(|e| chain(&e))
    })
    .expect_err("too many corners");
    for part in [
        "obstacle 1",
        "10000 corners",
        &format!("limit of {}", datamule::scenario::MAX_HULL_CORNERS),
        "simplify",
    ] {
        assert!(error.contains(part), "`{part}` not in: {error}");
    }
    // At the limit it still plans.
    let text = point_obstacle_scenario(datamule::scenario::MAX_HULL_CORNERS, true);
    let scenario = Scenario::from_ron_str(&text).expect("valid at the limit");
    assert_eq!(
        scenario.hulls()[0].corners.len(),
        datamule::scenario::MAX_HULL_CORNERS
    );
}

/// Issue 26: `generate --obstacles 20000 --field 6000` merged the overlapping hulls by testing
/// every candidate pair again after each merge (more than a minute in a release build, 2.5 s
/// now); 100 000 obstacles in the 200 m field are refused before any is placed.
#[test]
fn twenty_thousand_generated_obstacles_generate_and_validate_within_the_bound() {
    use datamule::generate::{GenerateError, GenerateParams, generate};
    let hulls = bounded("20 000 generated obstacles", || {
        let model = generate(&GenerateParams::new(40, 20_000, 5).field_size(6000.0))
            .map_err(|e| e.to_string())?;
        let scenario = Scenario::from_file_model(model).map_err(|e| chain(&e))?;
        Ok::<_, String>(scenario.hulls().len())
    })
    .expect("generates");
    assert!(hulls < 20_000, "{hulls} hulls: some obstacles merge");
    let crowded = generate(&GenerateParams::new(40, 100_000, 5));
    assert!(
        matches!(crowded, Err(GenerateError::TooManyObstacles { .. })),
        "{crowded:?}"
    );
}

/// Four sensor nodes and two start nodes around one obstacle of `points` points in the middle
/// of a 200 m field: on a circle of radius 30 m (`round`), else spread over that disc.
fn point_obstacle_scenario(points: usize, round: bool) -> String {
    use std::fmt::Write as _;
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut vertices = String::new();
    for index in 0..points {
        let (angle, radius) = if round {
            (std::f64::consts::TAU * index as f64 / points as f64, 30.0)
        } else {
            (std::f64::consts::TAU * next(), 30.0 * next().sqrt())
        };
        let _ = write!(
            vertices,
            "({:.6}, {:.6}),",
            100.0 + radius * angle.cos(),
            100.0 + radius * angle.sin()
        );
    }
    format!(
        "(field: (width: 200.0, height: 200.0),\n\
         agents: [(id: \"S1\", center: (20.0, 180.0), radius: 4.0, rotation: cw),\n\
                  (id: \"S2\", center: (180.0, 180.0), radius: 4.0, rotation: cw)],\n\
         end_nodes: [(id: \"E1\", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],\n\
         sensors: [\n\
           (id: \"N1\", center: (20.0, 100.0), radius: 5.0, rotation: cw, data: 500000.0),\n\
           (id: \"N2\", center: (180.0, 100.0), radius: 5.0, rotation: cw, initial_angle: 1.0, data: 500000.0),\n\
           (id: \"N3\", center: (100.0, 180.0), radius: 5.0, rotation: ccw, initial_angle: 2.0, data: 500000.0, priority: 2),\n\
           (id: \"N4\", center: (100.0, 20.0), radius: 5.0, rotation: ccw, initial_angle: 3.0, data: 500000.0, priority: 2),\n\
         ],\n\
         obstacles: [(vertices: [{vertices}])],\n)\n"
    )
}
