//! Mutation tests: corrupt a viable plan and expect the verifier to name the right violation.

use datamule::{PlanFile, Scenario, SegmentRecord, SegmentRole};
use datamule_verify::{VerifyReport, Violation, verify_plan};

use super::fixtures::{
    BuildOptions, ONE_SENSOR, TWO_AGENTS, build_plan, one_sensor_plan, two_agent_plan,
};

/// A description of the expected violation and a predicate that recognises it.
type Expected<'a> = Option<(&'a str, fn(&Violation) -> bool)>;

/// Verifies `plan` and checks that some violation matches `expected` (or, with `None`, that
/// the plan is viable).
fn check(scenario: &Scenario, plan: &PlanFile, expected: Expected<'_>) {
    let report = verify_plan(scenario.model(), plan);
    match expected {
        None => assert!(report.is_viable(), "expected viable, got:\n{report}"),
        Some((what, matches)) => assert!(
            report.violations.iter().any(matches),
            "expected {what}, got:\n{report}"
        ),
    }
}

fn index_of(plan: &PlanFile, agent: usize, role: SegmentRole, nth: usize) -> usize {
    plan.agents[agent]
        .segments
        .iter()
        .enumerate()
        .filter(|(_, s)| s.role() == role)
        .nth(nth)
        .map(|(i, _)| i)
        .expect("fixture has the segment")
}

#[test]
fn hand_built_plans_are_viable() {
    let (scenario, plan) = one_sensor_plan();
    check(&scenario, &plan, None);
    let (scenario, plan) = two_agent_plan();
    check(&scenario, &plan, None);
}

#[test]
fn viable_report_reads_viable() {
    let (scenario, plan) = one_sensor_plan();
    assert_eq!(verify_plan(scenario.model(), &plan).to_string(), "viable");
}

#[test]
fn moved_joint_is_a_position_gap() {
    let (scenario, mut plan) = two_agent_plan();
    let line = index_of(&plan, 0, SegmentRole::Travel, 1);
    if let SegmentRecord::Line { to, .. } = &mut plan.agents[0].segments[line] {
        to[1] += 0.5;
    }
    check(
        &scenario,
        &plan,
        Some((
            "position gap after agent 0's second tangent",
            |v| matches!(v, Violation::PositionGap { agent: 0, gap, .. } if (*gap - 0.5).abs() < 1e-3),
        )),
    );
}

#[test]
fn flipped_arc_sweep_is_a_heading_gap_and_an_undriven_visit() {
    let (scenario, mut plan) = one_sensor_plan();
    let visit = index_of(&plan, 0, SegmentRole::Visit, 0);
    if let SegmentRecord::Arc { sweep, .. } = &mut plan.agents[0].segments[visit] {
        *sweep = -*sweep;
    }
    let report = verify_plan(scenario.model(), &plan);
    assert!(
        report.violations.iter().any(
            |v| matches!(v, Violation::HeadingGap { agent: 0, segment, .. } if *segment == visit)
        ),
        "{report}"
    );
    assert!(
        report
            .violations
            .iter()
            .any(|v| matches!(v, Violation::VisitNotDriven { agent: 0, node, .. } if node == "N1")),
        "{report}"
    );
}

#[test]
fn tightened_arc_breaks_the_curvature_bound() {
    let (scenario, mut plan) = one_sensor_plan();
    let start = index_of(&plan, 0, SegmentRole::Start, 0);
    if let SegmentRecord::Arc { radius, .. } = &mut plan.agents[0].segments[start] {
        *radius = 2.0; // Rmin is 4 m
    }
    check(
        &scenario,
        &plan,
        Some((
            "curvature 1/2 > 1/4 on the start arc",
            |v| matches!(v, Violation::Curvature { agent: 0, segment: 0, curvature, .. } if (*curvature - 0.5).abs() < 1e-12),
        )),
    );
}

#[test]
fn segment_pushed_into_a_hull_is_a_penetration_and_a_clearance_violation() {
    let (scenario, mut plan) = two_agent_plan();
    let line = index_of(&plan, 1, SegmentRole::Travel, 1);
    // Route agent 1's last tangent through the obstacle's centroid.
    if let SegmentRecord::Line { from, to, .. } = &mut plan.agents[1].segments[line] {
        *from = [100.0, 150.0];
        *to = [110.0, 80.0];
    }
    let report = verify_plan(scenario.model(), &plan);
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            Violation::HullPenetration { agent: 1, segment, hull: 0, depth } if *segment == line && *depth > 1.0
        )),
        "{report}"
    );
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            Violation::Clearance { agent: 1, segment, obstacle: 0, clearance, .. } if *segment == line && *clearance == 0.0
        )),
        "{report}"
    );
}

#[test]
fn downloads_cut_short_are_exactly_the_ones_that_needed_loops() {
    let scenario = Scenario::from_ron_str(TWO_AGENTS).expect("valid");
    let sequences: &[&[&str]] = &[&["N1", "N2"], &["N3"]];
    let full = build_plan(&scenario, sequences, BuildOptions::default());
    let mut needed_loops: Vec<String> = full
        .agents
        .iter()
        .flat_map(|a| a.visits.iter())
        .filter(|v| v.loops > 0)
        .map(|v| v.node.clone())
        .collect();
    needed_loops.sort();
    // N2 holds 2 MB: at any rate of Table 1 that needs more than one loop of its 7 m circle.
    assert!(needed_loops.contains(&"N2".to_string()));
    let cut = build_plan(&scenario, sequences, BuildOptions { skip_loops: true });
    let report = verify_plan(scenario.model(), &cut);
    let mut incomplete: Vec<String> = report
        .violations
        .iter()
        .filter_map(|v| match v {
            Violation::DownloadIncomplete {
                node,
                downloaded,
                required,
                ..
            } => {
                assert!(downloaded < required);
                Some(node.clone())
            }
            _ => None,
        })
        .collect();
    incomplete.sort();
    assert_eq!(incomplete, needed_loops, "{report}");
}

#[test]
fn more_data_than_the_stay_allows_is_incomplete() {
    let (_, plan) = one_sensor_plan();
    // The same plan against a scenario whose node stores ten times more.
    let heavier = ONE_SENSOR.replace("data: 500000.0", "data: 5000000.0");
    let scenario = Scenario::from_ron_str(&heavier).expect("valid");
    check(
        &scenario,
        &plan,
        Some((
            "N1 incomplete",
            |v| matches!(v, Violation::DownloadIncomplete { node, .. } if node == "N1"),
        )),
    );
}

#[test]
fn shortened_upload_is_incomplete() {
    let (scenario, mut plan) = two_agent_plan();
    let last = plan.agents[1].segments.len() - 1;
    if let SegmentRecord::Arc {
        sweep,
        start_time,
        end_time,
        ..
    } = &mut plan.agents[1].segments[last]
    {
        *sweep *= 0.5;
        *end_time = *start_time + 0.5 * (*end_time - *start_time);
    }
    check(
        &scenario,
        &plan,
        Some((
            "agent 1's upload incomplete",
            |v| matches!(v, Violation::UploadIncomplete { agent: 1, node, .. } if node == "E1"),
        )),
    );
}

#[test]
fn dropped_node_is_missing() {
    let (scenario, mut plan) = two_agent_plan();
    plan.agents[0].visits.remove(0);
    plan.agents[0].sequence.remove(0);
    let report = verify_plan(scenario.model(), &plan);
    assert!(
        report
            .violations
            .iter()
            .any(|v| matches!(v, Violation::NodeMissing { node } if node == "N1")),
        "{report}"
    );
    assert!(
        !report
            .violations
            .iter()
            .any(|v| matches!(v, Violation::NodeMissing { node } if node != "N1")),
        "{report}"
    );
}

#[test]
fn node_visited_by_two_agents_is_reported_with_both() {
    let (scenario, mut plan) = two_agent_plan();
    let stolen = plan.agents[0].visits[0].clone();
    plan.agents[1].visits.push(stolen);
    plan.agents[1].sequence.push("N1".to_string());
    let report = verify_plan(scenario.model(), &plan);
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            Violation::NodeVisitedTwice { node, agents } if node == "N1" && agents == &vec![0, 1]
        )),
        "{report}"
    );
    // Agent 1 never drives N1's circle.
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            Violation::VisitNotDriven { agent: 1, node, .. } if node == "N1"
        )),
        "{report}"
    );
}

#[test]
fn node_listed_twice_by_one_agent_is_visited_twice() {
    let (scenario, mut plan) = two_agent_plan();
    let again = plan.agents[1].visits[0].clone();
    plan.agents[1].visits.push(again);
    plan.agents[1].sequence.push("N3".to_string());
    check(
        &scenario,
        &plan,
        Some((
            "N3 twice by agent 1",
            |v| matches!(v, Violation::NodeVisitedTwice { node, agents } if node == "N3" && agents == &vec![1, 1]),
        )),
    );
}

#[test]
fn shifted_start_is_a_wrong_start() {
    let (_, plan) = one_sensor_plan();
    let moved = ONE_SENSOR.replace("start_angle: 1.0", "start_angle: 1.5");
    let scenario = Scenario::from_ron_str(&moved).expect("valid");
    check(
        &scenario,
        &plan,
        Some((
            "agent 0 starts away from S1",
            |v| matches!(v, Violation::WrongStart { agent: 0, node, distance, .. } if node == "S1" && *distance > 1.0),
        )),
    );
}

#[test]
fn path_cut_before_the_end_circle_is_a_wrong_end() {
    let (scenario, mut plan) = one_sensor_plan();
    // Without the upload arc and the last tangent the path ends on the sensor's circle.
    plan.agents[0].segments.pop();
    plan.agents[0].segments.pop();
    check(
        &scenario,
        &plan,
        Some(("agent 0 does not end on E1", |v| {
            matches!(v, Violation::WrongEnd { agent: 0, .. })
        })),
    );
}

#[test]
fn path_that_stops_on_reaching_the_end_circle_has_not_uploaded() {
    let (scenario, mut plan) = one_sensor_plan();
    plan.agents[0].segments.pop();
    let report = verify_plan(scenario.model(), &plan);
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            Violation::UploadIncomplete { agent: 0, node, uploaded, .. } if node == "E1" && *uploaded == 0.0
        )),
        "{report}"
    );
    assert!(
        !report
            .violations
            .iter()
            .any(|v| matches!(v, Violation::WrongEnd { .. })),
        "{report}"
    );
}

#[test]
fn stretched_segment_time_is_a_time_mismatch() {
    let (scenario, mut plan) = one_sensor_plan();
    if let SegmentRecord::Line { end_time, .. } = &mut plan.agents[0].segments[1] {
        *end_time += 1.0;
    }
    check(
        &scenario,
        &plan,
        Some(("duration of segment 1", |v| {
            matches!(
                v,
                Violation::TimeMismatch {
                    agent: 0,
                    segment: 1,
                    what: "duration",
                    ..
                }
            )
        })),
    );
}

#[test]
fn wrong_full_time_is_a_metric_mismatch() {
    let (scenario, mut plan) = two_agent_plan();
    plan.metrics.full_time += 3.0;
    check(
        &scenario,
        &plan,
        Some((
            "full_time",
            |v| matches!(v, Violation::MetricMismatch { metric, .. } if metric == "full_time"),
        )),
    );
}

#[test]
fn wrong_zone_in_a_visit_record_is_a_visit_mismatch() {
    let (scenario, mut plan) = two_agent_plan();
    plan.agents[1].visits[0].zone += 1;
    check(
        &scenario,
        &plan,
        Some((
            "zone of N3",
            |v| matches!(v, Violation::VisitMismatch { agent: 1, node, field: "zone", .. } if node == "N3"),
        )),
    );
}

#[test]
fn report_lists_every_violation_once_per_line() {
    let (scenario, mut plan) = two_agent_plan();
    plan.agents[0].visits.remove(0);
    plan.agents[0].sequence.remove(0);
    plan.metrics.full_time += 3.0;
    let report: VerifyReport = verify_plan(scenario.model(), &plan);
    let text = report.to_string();
    assert_eq!(text.lines().count(), report.violations.len());
    assert!(text.contains("node N1: not visited by any agent"), "{text}");
}

/// The planner's plans of the paper scenario (40 nodes, 15 obstacles) for k = 2..5.
#[test]
fn planner_plans_of_the_paper_scenario_are_viable() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/paper.ron");
    let scenario = Scenario::from_path(&path).expect("the paper scenario is valid");
    for k in 2..=5 {
        let plan_file = datamule::plan(&scenario, &datamule::PlanOptions::new(k)).expect("plans");
        check(&scenario, &plan_file, None);
        // One loop more on the first stay that loops (else the first stay), and on an upload.
        let (agent, visit) = (0..k)
            .flat_map(|a| (0..plan_file.agents[a].visits.len()).map(move |v| (a, v)))
            .find(|&(a, v)| plan_file.agents[a].visits[v].loops > 0)
            .unwrap_or((0, 0));
        let loops = plan_file.agents[agent].visits[visit].loops;
        expect_loops_mismatch(
            &scenario,
            &plan_file,
            agent,
            Record::Visit(visit),
            loops + 1,
        );
        let loops = plan_file.agents[k - 1].end_visit.loops;
        expect_loops_mismatch(&scenario, &plan_file, k - 1, Record::Upload, loops + 1);
    }
}

/// Mutations of a planner-made plan (not only of hand-built ones) are caught too.
#[test]
fn mutated_planner_plans_are_rejected() {
    let scenario = Scenario::from_ron_str(TWO_AGENTS).expect("valid");
    let original = datamule::plan(&scenario, &datamule::PlanOptions::new(2)).expect("plans");
    check(&scenario, &original, None);

    // Drop the first visit of the agent with the most visits.
    let busiest = (0..2)
        .max_by_key(|&a| original.agents[a].visits.len())
        .expect("two agents");
    let mut dropped = original.clone();
    let node = dropped.agents[busiest].visits.remove(0).node;
    dropped.agents[busiest].sequence.retain(|id| *id != node);
    let report = verify_plan(scenario.model(), &dropped);
    assert!(
        report
            .violations
            .iter()
            .any(|v| matches!(v, Violation::NodeMissing { node: n } if *n == node)),
        "{report}"
    );

    // Claim that node for the other agent too.
    let other = 1 - busiest;
    let mut twice = original.clone();
    let visit = twice.agents[busiest].visits[0].clone();
    twice.agents[other].visits.push(visit.clone());
    twice.agents[other].sequence.push(visit.node.clone());
    let report = verify_plan(scenario.model(), &twice);
    assert!(
        report.violations.iter().any(
            |v| matches!(v, Violation::NodeVisitedTwice { node, agents } if *node == visit.node && agents.len() == 2)
        ),
        "{report}"
    );

    // Move every joint of one segment sideways.
    let mut moved = original.clone();
    let middle = moved.agents[0].segments.len() / 2;
    match &mut moved.agents[0].segments[middle] {
        SegmentRecord::Line { from, to, .. } => {
            from[1] += 0.3;
            to[1] += 0.3;
        }
        SegmentRecord::Arc { center, .. } => center[1] += 0.3,
    }
    let report = verify_plan(scenario.model(), &moved);
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            Violation::PositionGap { agent: 0, segment, .. } if *segment == middle || *segment == middle + 1
        )),
        "{report}"
    );
}

/// Which visit record of a plan: a sensor visit by index, or the agent's upload.
#[derive(Debug, Clone, Copy)]
enum Record {
    Visit(usize),
    Upload,
}

fn record_mut(plan: &mut PlanFile, agent: usize, record: Record) -> &mut datamule::VisitRecord {
    match record {
        Record::Visit(index) => &mut plan.agents[agent].visits[index],
        Record::Upload => &mut plan.agents[agent].end_visit,
    }
}

/// Sets one record's `loops` to `loops` and expects exactly one violation: a
/// `LoopsMismatch` naming that agent, node and count, whose turns lie strictly between the
/// original count and one more (the original is never at a whole turn in these plans).
fn expect_loops_mismatch(
    scenario: &Scenario,
    original: &PlanFile,
    agent: usize,
    record: Record,
    loops: u32,
) {
    let mut plan = original.clone();
    let target = record_mut(&mut plan, agent, record);
    let before = target.loops;
    target.loops = loops;
    let node = target.node.clone();
    let report = verify_plan(scenario.model(), &plan);
    match report.violations.as_slice() {
        [
            Violation::LoopsMismatch {
                agent: a,
                node: n,
                reported,
                turns,
            },
        ] => {
            assert_eq!((*a, n, *reported), (agent, &node, loops), "{report}");
            assert!(
                *turns > f64::from(before) && *turns < f64::from(before) + 1.0,
                "{before} loops but {turns} turns"
            );
        }
        _ => panic!("agent {agent} {record:?}: {before} → {loops} loops, got:\n{report}"),
    }
}

/// Every record of the plan with its loops one higher, and (where positive) one lower.
fn every_loop_count_off_by_one_is_caught(scenario: &Scenario, plan: &PlanFile) {
    for (agent, agent_plan) in plan.agents.iter().enumerate() {
        let records = (0..agent_plan.visits.len())
            .map(Record::Visit)
            .chain([Record::Upload]);
        for record in records {
            let loops = record_mut(&mut plan.clone(), agent, record).loops;
            expect_loops_mismatch(scenario, plan, agent, record, loops + 1);
            if loops > 0 {
                expect_loops_mismatch(scenario, plan, agent, record, loops - 1);
            }
            expect_loops_mismatch(scenario, plan, agent, record, loops + 7);
        }
    }
}

/// A planner-made plan whose loop counts are each off by one (up or down) or by seven is
/// reported with exactly that record; the counts as planned pass. N2 holds 2 MB (more than
/// one loop of its circle at any rate), so some sensor count is positive.
#[test]
fn wrong_loop_counts_of_a_planner_plan_are_loops_mismatches() {
    let scenario = Scenario::from_ron_str(TWO_AGENTS).expect("valid");
    let original = datamule::plan(&scenario, &datamule::PlanOptions::new(2)).expect("plans");
    check(&scenario, &original, None);
    let n2 = original
        .agents
        .iter()
        .flat_map(|a| &a.visits)
        .find(|v| v.node == "N2")
        .expect("N2 is visited");
    assert!(n2.loops > 0, "N2 needs loops: {n2:?}");
    every_loop_count_off_by_one_is_caught(&scenario, &original);
}

/// The same on the hand-built plans (N2's stay in the two-agent plan needs loops).
#[test]
fn wrong_loop_counts_of_hand_built_plans_are_loops_mismatches() {
    let (_, two) = two_agent_plan();
    assert!(
        two.agents[0]
            .visits
            .iter()
            .any(|v| v.node == "N2" && v.loops > 0)
    );
    for (scenario, plan) in [one_sensor_plan(), two_agent_plan()] {
        check(&scenario, &plan, None);
        every_loop_count_off_by_one_is_caught(&scenario, &plan);
    }
}

/// Corrupting one value of the plan's scenario copy gives exactly one violation naming that
/// part; verified against its own copy (`verify_plan_self`) the same plan is not compared.
#[test]
fn a_scenario_copy_that_differs_is_a_scenario_mismatch() {
    let scenario = Scenario::from_ron_str(TWO_AGENTS).expect("valid");
    let original = datamule::plan(&scenario, &datamule::PlanOptions::new(2)).expect("plans");
    check(&scenario, &original, None);
    type Edit = fn(&mut datamule::ScenarioFile);
    let cases: Vec<(Edit, &str, &str, &str)> = vec![
        (
            |s| s.sensors[2].data = 1.0,
            "sensor N3 data",
            "1.0",
            "500000.0",
        ),
        (
            |s| s.sensors[1].priority = 1,
            "sensor N2 priority",
            "1",
            "2",
        ),
        (
            |s| s.obstacles[0].vertices[1] = [116.0, 95.0],
            "obstacle 1 vertices",
            "[[100.0, 95.0], [116.0, 95.0], [110.0, 110.0]]",
            "[[100.0, 95.0], [115.0, 95.0], [110.0, 110.0]]",
        ),
        (|s| s.robot.speed = 5.0, "robot speed", "5.0", "4.0"),
        (
            |s| s.rate.base_rate = 1.0,
            "rate base_rate",
            "1.0",
            "250000.0",
        ),
        (
            |s| s.agents[1].circle.angle = 0.0,
            "start node S2 start_angle",
            "0.0",
            "3.0",
        ),
        (
            |s| s.end_nodes[0].circle.radius = 6.5,
            "end node E1 radius",
            "6.5",
            "6.0",
        ),
        (|s| s.field.width = 300.0, "field width", "300.0", "200.0"),
        (
            |s| {
                s.sensors.pop();
            },
            "sensors count",
            "2",
            "3",
        ),
    ];
    for (edit, part, reported, expected) in cases {
        let mut plan = original.clone();
        edit(&mut plan.scenario);
        let report = verify_plan(scenario.model(), &plan);
        assert_eq!(
            report.violations,
            vec![Violation::ScenarioMismatch {
                part: part.into(),
                reported: reported.into(),
                expected: expected.into(),
            }],
            "{report}"
        );
        // Against its own copy nothing is compared (the copy may break other checks).
        let own = datamule_verify::verify_plan_self(&plan);
        assert!(
            !own.violations
                .iter()
                .any(|v| matches!(v, Violation::ScenarioMismatch { .. })),
            "{own}"
        );
    }
    // How to plan (name, seed, solver) is not part of the problem.
    let mut plan = original.clone();
    plan.scenario.name = Some("renamed".into());
    plan.scenario.seed += 1;
    plan.scenario.solver.preset = datamule::Preset::Improved;
    check(&scenario, &plan, None);
}

/// Issue 12: the start record's zone and distance, and the start and end zone counts, are
/// re-derived like a sensor visit's.
#[test]
fn wrong_start_and_end_zones_of_a_planner_plan_are_caught_issue_12() {
    let scenario = Scenario::from_ron_str(TWO_AGENTS).expect("valid");
    let original = datamule::plan(&scenario, &datamule::PlanOptions::new(2)).expect("plans");
    check(&scenario, &original, None);
    assert!(original.agents.iter().all(|a| a.start_visit.is_some()));
    let mut plan = original.clone();
    if let Some(start) = plan.agents[0].start_visit.as_mut() {
        start.zone += 1;
    }
    check(
        &scenario,
        &plan,
        Some(("start zone", |v| {
            matches!(
                v,
                Violation::VisitMismatch {
                    agent: 0,
                    field: "zone",
                    ..
                }
            )
        })),
    );
    let mut plan = original.clone();
    if let Some(start) = plan.agents[1].start_visit.as_mut() {
        start.distance += 2.0;
    }
    check(
        &scenario,
        &plan,
        Some(("start distance", |v| {
            matches!(
                v,
                Violation::VisitMismatch {
                    agent: 1,
                    field: "distance",
                    ..
                }
            )
        })),
    );
    for field in ["metrics.start_zone_counts", "metrics.end_zone_counts"] {
        let mut plan = original.clone();
        let counts = if field == "metrics.start_zone_counts" {
            &mut plan.metrics.start_zone_counts
        } else {
            &mut plan.metrics.end_zone_counts
        };
        counts[6] += 1;
        let report = verify_plan(scenario.model(), &plan);
        assert!(
            report
                .violations
                .iter()
                .any(|v| matches!(v, Violation::PlanMismatch { field: f, .. } if *f == field)),
            "{field}: {report}"
        );
    }
}
