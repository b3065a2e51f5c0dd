//! `datamule verify SCENARIO PLAN.json` through [`verify_command`] with real files, and the
//! verifier on plan JSON written by hand (another tool) in the documented format.

use std::path::PathBuf;

use datamule::{PlanFileError, SegmentRecord};
use datamule_verify::{VerifyError, verify_command, verify_plan_json};

use super::fixtures::{ONE_SENSOR, one_sensor_plan};

fn scratch(name: &str, contents: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("verify-{name}"));
    std::fs::write(&path, contents).expect("scratch file can be written");
    path
}

#[test]
fn viable_plan_prints_viable_and_passes() {
    let (_, plan) = one_sensor_plan();
    let scenario_path = scratch("ok.ron", ONE_SENSOR);
    let plan_path = scratch("ok.json", &plan.to_json_string());
    let mut out = Vec::new();
    let passed = verify_command(&scenario_path, &plan_path, &mut out).expect("runs");
    assert!(passed);
    assert_eq!(String::from_utf8(out).expect("utf-8"), "viable\n");
}

#[test]
fn broken_plan_prints_each_violation_and_fails() {
    let (_, mut plan) = one_sensor_plan();
    plan.agents[0].visits.clear();
    plan.agents[0].sequence.clear();
    if let SegmentRecord::Line { to, .. } = &mut plan.agents[0].segments[1] {
        to[0] += 1.0;
    }
    let scenario_path = scratch("bad.ron", ONE_SENSOR);
    let plan_path = scratch("bad.json", &plan.to_json_string());
    let mut out = Vec::new();
    let passed = verify_command(&scenario_path, &plan_path, &mut out).expect("runs");
    assert!(!passed);
    let text = String::from_utf8(out).expect("utf-8");
    assert!(text.contains("node N1: not visited by any agent"), "{text}");
    assert!(
        text.contains("agent 1 segment 3: position jumps by 1.000000 m"),
        "{text}"
    );
    assert!(text.trim_end().ends_with("violation(s)"), "{text}");
}

#[test]
fn unreadable_inputs_are_typed_errors() {
    let scenario_path = scratch("io.ron", ONE_SENSOR);
    let missing = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("verify-no-such-plan.json");
    let error = verify_command(&scenario_path, &missing, &mut Vec::new()).expect_err("missing");
    assert!(matches!(error, VerifyError::Io { .. }), "{error}");

    let garbage = scratch("garbage.json", "{\"format\": \"datamule-plan\", ");
    let error = verify_command(&scenario_path, &garbage, &mut Vec::new()).expect_err("garbage");
    assert!(
        matches!(
            error,
            VerifyError::Plan(PlanFileError::Parse { line: 1, .. })
        ),
        "{error}"
    );

    let bad_scenario = scratch("bad-scenario.ron", "(field: (width: -1.0, height: 1.0))");
    let plan_path = scratch("any.json", &one_sensor_plan().1.to_json_string());
    let error = verify_command(&bad_scenario, &plan_path, &mut Vec::new()).expect_err("invalid");
    assert!(matches!(error, VerifyError::Scenario(_)), "{error}");

    // A scenario that parses but breaks a fact the verifier relies on is a report, not an
    // error: the verifier checks it itself and does not judge the plan against it.
    let (scenario, _) = one_sensor_plan();
    let mut broken = scenario.model().clone();
    broken.robot.speed = 0.0;
    let zero_speed = scratch("zero-speed.ron", &broken.to_ron_string());
    let mut out = Vec::new();
    let passed = verify_command(&zero_speed, &plan_path, &mut out).expect("runs");
    assert!(!passed);
    let printed = String::from_utf8(out).expect("utf-8");
    assert!(
        printed.contains("scenario: robot speed must be positive"),
        "{printed}"
    );
}

/// A plan written by hand in the documented format (`docs/plan-format.md`): one agent drives
/// straight from its start circle to the sensor, reads it during one loop, and uploads.
/// The numbers are chosen so that the plan is exactly viable.
#[test]
fn hand_written_plan_json_is_read_and_checked() {
    // Start circle at the origin side, radius 4, ccw, robot at angle -π/2 heading +x; sensor
    // circle radius 4, ccw, centred 20 m to the right; end circle 40 m to the right.
    let scenario = r#"(
        field: (width: 100.0, height: 40.0),
        agents: [(id: "S", center: (10.0, 20.0), radius: 4.0, rotation: ccw, start_angle: -1.5707963267948966)],
        end_nodes: [(id: "E", center: (50.0, 20.0), radius: 4.0, rotation: ccw, initial_angle: -1.5707963267948966)],
        sensors: [(id: "N", center: (30.0, 20.0), radius: 4.0, rotation: ccw, initial_angle: -1.5707963267948966, data: 250000.0)],
    )"#;
    // t = 0: the robot leaves S at (10, 16) and drives 20 m to (30, 16) in 5 s. The sensor
    // node started at (30, 16) and went 20 m = 5 rad around its 4 m circle; the robot then
    // follows for a full loop (2π s): the distance is the chord of 5 rad, 4.79 m (zone 2,
    // 166.7 kB/s), so 250 kB take 1.5 s. It leaves at (30, 16), drives 20 m to (50, 16) in 5 s
    // and uploads 250 kB at the rate of its chord to the end node, which has gone t3 rad.
    let pi = std::f64::consts::PI;
    let t1 = 5.0;
    let t2 = t1 + 2.0 * pi;
    let t3 = t2 + 5.0;
    let chord = |phase: f64| 2.0 * 4.0 * (0.5 * phase).sin().abs();
    let sensor_distance = chord(5.0);
    let end_distance = chord(t3); // the end node has moved t3 rad; the robot is back at -π/2
    let zone_rate = |d: f64| {
        let zones = [
            (4.0, 250000.0),
            (6.0, 250000.0 * 2.0 / 3.0),
            (8.0, 125000.0),
            (10.0, 100000.0),
        ];
        zones
            .iter()
            .find(|(max, _)| d <= *max)
            .map(|(_, r)| *r)
            .expect("in range")
    };
    let zone_of = |d: f64| {
        [4.0, 6.0, 8.0, 10.0]
            .iter()
            .position(|max| d <= *max)
            .expect("in range")
            + 1
    };
    let upload_rate = zone_rate(end_distance);
    let upload_time = 250000.0 / upload_rate;
    let t4 = t3 + upload_time;
    let sensor_rate = zone_rate(sensor_distance);
    let mut zone_counts = vec![0; 7];
    zone_counts[zone_of(sensor_distance) - 1] = 1;
    let plan = format!(
        r#"{{
  "format": "datamule-plan", "version": 1,
  "scenario": {{"field": {{"width": 100.0, "height": 40.0}},
    "agents": [{{"id": "S", "center": [10.0, 20.0], "radius": 4.0, "rotation": "ccw", "start_angle": {a}}}],
    "end_nodes": [{{"id": "E", "center": [50.0, 20.0], "radius": 4.0, "rotation": "ccw", "initial_angle": {a}}}],
    "sensors": [{{"id": "N", "center": [30.0, 20.0], "radius": 4.0, "rotation": "ccw", "initial_angle": {a}, "data": 250000.0}}]}},
  "k": 1, "seed": 0, "preset": "paper",
  "agents": [{{
    "agent": 0, "start": "S", "end": "E", "sequence": ["N"], "estimated_time": 0.0,
    "segments": [
      {{"kind": "line", "role": "travel", "from": [10.0, 16.0], "to": [30.0, 16.0], "start_time": 0.0, "end_time": {t1}}},
      {{"kind": "arc", "role": "visit", "center": [30.0, 20.0], "radius": 4.0, "start_angle": {a}, "sweep": {tau}, "start_time": {t1}, "end_time": {t2}}},
      {{"kind": "line", "role": "travel", "from": [30.0, 16.0], "to": [50.0, 16.0], "start_time": {t2}, "end_time": {t3}}},
      {{"kind": "arc", "role": "upload", "center": [50.0, 20.0], "radius": 4.0, "start_angle": {a}, "sweep": {upload_sweep}, "start_time": {t3}, "end_time": {t4}}}
    ],
    "visits": [{{"node": "N", "arrival": {t1}, "leave": {t2}, "arrival_angle": {a}, "distance": {sensor_distance},
      "zone": {sensor_zone}, "rate": {sensor_rate}, "data": 250000.0, "download_time": {sensor_time}, "loops": 1}}],
    "end_visit": {{"node": "E", "arrival": {t3}, "leave": {t4}, "arrival_angle": {a}, "distance": {end_distance},
      "zone": {end_zone}, "rate": {upload_rate}, "data": 250000.0, "download_time": {upload_time}, "loops": 0}},
    "t_full": {t4}
  }}],
  "metrics": {{"full_time": {t4}, "top_priority": 1, "priority_time": {priority_time},
    "zone_counts": {zone_counts:?}, "estimated_time": 0.0, "cluster_cost": 0.0}}
}}"#,
        a = -pi / 2.0,
        tau = 2.0 * pi,
        upload_sweep = upload_time, // 1 rad per second on a 4 m circle at 4 m/s
        sensor_zone = zone_of(sensor_distance),
        sensor_time = 250000.0 / sensor_rate,
        end_zone = zone_of(end_distance),
        priority_time = t1 + 250000.0 / sensor_rate,
    );
    let report = verify_plan_json(scenario, &plan).expect("both parse");
    assert!(report.is_viable(), "{report}");

    // The same plan against a node holding 2 MB: 12 s at 166.7 kB/s, longer than the 2π s loop.
    let heavier = scenario.replace("data: 250000.0", "data: 2000000.0");
    let report = verify_plan_json(&heavier, &plan).expect("both parse");
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            datamule_verify::Violation::DownloadIncomplete { node, .. } if node == "N"
        )),
        "{report}"
    );
}

#[test]
fn plan_verifies_against_its_own_scenario_copy() {
    let (_, plan) = one_sensor_plan();
    let report = datamule_verify::verify_plan_self(&plan);
    assert!(report.is_viable(), "{report}");
    let mut broken = plan.clone();
    broken.scenario.sensors[0].data *= 100.0;
    let report = datamule_verify::verify_plan_self(&broken);
    assert!(!report.is_viable());
}

/// Hostile plan files: the verifier answers with a parse error or a report, never a panic or a
/// hang, and never calls a broken plan viable.
#[test]
fn hostile_plans_give_reports_not_panics() {
    let (_, plan) = one_sensor_plan();
    let good = plan.to_json_string();
    let first_sweep = match plan.agents[0].segments[0] {
        SegmentRecord::Arc { sweep, .. } => sweep,
        SegmentRecord::Line { .. } => unreachable!("the fixture starts with an arc"),
    };
    // Replace only inside the agents' part (the file also carries the scenario copy).
    let in_agents = |from: &str, to: &str| {
        let split = good
            .find("\"agents\": [\n    {\n      \"agent\"")
            .expect("agents list");
        let (head, tail) = good.split_at(split);
        assert!(tail.contains(from), "{from} not in the plan's agents");
        format!("{head}{}", tail.replacen(from, to, 1))
    };
    let replace_sweep = |with: &str| {
        good.replacen(
            &format!("\"sweep\": {first_sweep}"),
            &format!("\"sweep\": {with}"),
            1,
        )
    };
    let cases: Vec<(&str, String)> = vec![
        ("huge sweep", replace_sweep("1e300")),
        ("negative huge sweep", replace_sweep("-1e300")),
        (
            "huge radius",
            in_agents("\"radius\": 4.0", "\"radius\": 1e300"),
        ),
        (
            "zero radius",
            in_agents("\"radius\": 4.0", "\"radius\": 0.0"),
        ),
        (
            "negative radius",
            in_agents("\"radius\": 4.0", "\"radius\": -4.0"),
        ),
        (
            "huge end time",
            good.replacen("\"end_time\": ", "\"end_time\": 1e308, \"x\": ", 1),
        ),
        (
            "infinite times",
            good.replacen("\"start_time\": 0.0", "\"start_time\": -1.7e308", 1),
        ),
        ("no agents", {
            let mut p = plan.clone();
            p.agents.clear();
            p.to_json_string()
        }),
        ("no segments", {
            let mut p = plan.clone();
            p.agents[0].segments.clear();
            p.to_json_string()
        }),
        ("unknown node", good.replace("\"N1\"", "\"N404\"")),
        ("unknown end", good.replace("\"E1\"", "\"E404\"")),
        ("too many agents", {
            let mut p = plan.clone();
            p.agents.push(p.agents[0].clone());
            p.k = 2;
            p.to_json_string()
        }),
        ("k disagrees", {
            let mut p = plan.clone();
            p.k = 7;
            p.to_json_string()
        }),
        ("huge coordinates", {
            let mut p = plan.clone();
            if let SegmentRecord::Line { to, .. } = &mut p.agents[0].segments[1] {
                *to = [1e308, -1e308];
            }
            p.to_json_string()
        }),
        ("not json", "}{".to_string()),
        ("wrong format", good.replace("datamule-plan", "other-plan")),
        (
            "wrong version",
            good.replacen("\"version\": 1", "\"version\": 99", 1),
        ),
    ];
    for (name, json) in cases {
        let outcome = super::corpus::bounded(name, move || {
            verify_plan_json(ONE_SENSOR, &json)
                .map(|report| (report.is_viable(), report.to_string()))
        });
        if let Ok((viable, text)) = outcome {
            assert!(!viable, "{name}: a broken plan passed");
            assert!(!text.is_empty());
        }
    }
}
