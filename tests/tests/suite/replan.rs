//! Replanning (issue 25): the replanned plan is checked by the independent verifier, its
//! prefixes against the original plan's segments, and its data against what was lost.

use datamule::replan::{Events, replan};
use datamule::{PlanFile, PlanOptions, Preset, Scenario};

fn paper_plan(k: usize, preset: Preset) -> PlanFile {
    let scenario = Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("embedded scenario");
    let options = PlanOptions::new(k).seed(scenario.seed()).preset(preset);
    datamule::plan(&scenario, &options).expect("plans")
}

#[test]
fn robot_two_lost_at_sixty_seconds_is_replanned_viably_with_prefixes_kept() {
    for preset in [Preset::Paper, Preset::Improved] {
        let original = paper_plan(4, preset);
        let replanned = replan(&original, &Events::at(60.0).lose(1), preset).expect("replans");
        let report = datamule_verify::verify_plan_self(&replanned);
        assert!(report.is_viable(), "{preset:?}: {report}");
        let info = replanned.replan.as_ref().expect("replan record");
        assert_eq!(replanned.agents.len(), 3);
        let prefix = datamule_verify::check_replan_prefix(&original, &replanned);
        assert!(prefix.is_empty(), "{preset:?}: {prefix:?}");
        // Every segment that ended by 60 s is the original's, bit for bit.
        for (agent, restart) in replanned.agents.iter().zip(&info.restarts) {
            let before = &original.agents[restart.agent].segments;
            let kept = before.iter().take_while(|s| s.end_time() <= 60.0).count();
            assert_eq!(agent.segments[..kept], before[..kept], "{preset:?}");
        }
        // Every node is read by a survivor or was read by robot 2 and is reported lost.
        let lost: Vec<&str> = info.lost[0]
            .lost_data
            .iter()
            .filter(|d| d.complete)
            .map(|d| d.node.as_str())
            .collect();
        for sensor in &replanned.scenario.sensors {
            let id = sensor.circle.id.as_str();
            let reads = replanned
                .agents
                .iter()
                .flat_map(|a| &a.visits)
                .filter(|v| v.node == id)
                .count();
            assert_eq!(
                reads + usize::from(lost.contains(&id)),
                1,
                "{preset:?}: {id}"
            );
        }
    }
}

#[test]
fn a_status_that_cuts_a_read_short_has_the_node_read_again_and_bad_entries_are_named() {
    let original = paper_plan(3, Preset::Paper);
    // The first node robot 1 read in full by 60 s, by the timetable.
    let first = original.agents[0]
        .visits
        .iter()
        .find(|v| v.arrival + v.download_time <= 50.0)
        .expect("robot 1 reads a node before 50 s");
    let node = first.node.clone();
    let mut events = Events::at(60.0);
    events.status = vec![datamule::format::NodeRead {
        agent: 0,
        node: node.clone(),
        bytes: first.data / 2.0,
    }];
    let replanned = replan(&original, &events, Preset::Paper).expect("replans");
    let report = datamule_verify::verify_plan_self(&replanned);
    assert!(report.is_viable(), "{report}");
    // Read once in all: the cut-short read no longer counts, a continuation reads it after 60 s.
    let reads: Vec<_> = replanned
        .agents
        .iter()
        .flat_map(|a| &a.visits)
        .filter(|v| v.node == node)
        .collect();
    assert_eq!(reads.len(), 1);
    assert!(
        reads[0].arrival >= 60.0,
        "{node} read again at {}",
        reads[0].arrival
    );

    // More bytes than the node holds, and a node robot 1 had not reached, are refused.
    events.status[0].bytes = first.data * 2.0;
    let error = replan(&original, &events, Preset::Paper)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("status entry 1") && error.contains(&node),
        "{error}"
    );
    let unreached = original.agents[0]
        .visits
        .last()
        .expect("visits")
        .node
        .clone();
    events.status[0] = datamule::format::NodeRead {
        agent: 0,
        node: unreached.clone(),
        bytes: 1.0,
    };
    let error = replan(&original, &events, Preset::Paper)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("had not begun") && error.contains(&unreached),
        "{error}"
    );
}

#[test]
fn an_added_node_inside_a_safety_hull_is_refused_by_name() {
    let original = paper_plan(3, Preset::Paper);
    let obstacle = &original.scenario.obstacles[0].vertices;
    let centre = obstacle
        .iter()
        .fold([0.0, 0.0], |sum, p| [sum[0] + p[0], sum[1] + p[1]]);
    let centre = [
        centre[0] / obstacle.len() as f64,
        centre[1] / obstacle.len() as f64,
    ];
    let text = format!(
        "[(id: \"INSIDE\", center: ({}, {}), radius: 5.0, rotation: ccw)]",
        centre[0], centre[1]
    );
    let mut events = Events::at(60.0);
    events.added = ron::from_str(&text).expect("a sensor entry");
    let error = replan(&original, &events, Preset::Paper)
        .unwrap_err()
        .to_string();
    assert!(error.contains("INSIDE"), "{error}");
}

#[test]
fn the_prefix_check_passes_a_replanned_plan_and_fails_a_changed_prefix() {
    let original = paper_plan(3, Preset::Paper);
    let events = Events::at(70.0).lose(2).late(0, 0.8);
    let replanned = replan(&original, &events, Preset::Paper).expect("replans");
    assert!(datamule_verify::verify_plan_self(&replanned).is_viable());
    assert_eq!(
        datamule_verify::check_replan_prefix(&original, &replanned),
        vec![]
    );
    // A prefix segment moved by a millimetre, a lost robot's path changed, and the original
    // checked against itself: each is reported.
    let mut moved = replanned.clone();
    let (datamule::SegmentRecord::Line { to, .. }
    | datamule::SegmentRecord::Arc { center: to, .. }) = &mut moved.agents[1].segments[1];
    to[0] += 1e-3;
    let found = datamule_verify::check_replan_prefix(&original, &moved);
    assert!(
        found.len() == 1 && found[0].to_string().contains("agent 2 segment 2"),
        "{found:?}"
    );
    let mut lost = replanned.clone();
    let info = lost.replan.as_mut().expect("replan");
    info.lost[0].segments.pop();
    assert_eq!(
        datamule_verify::check_replan_prefix(&original, &lost).len(),
        1
    );
    assert_eq!(
        datamule_verify::check_replan_prefix(&original, &original).len(),
        1
    );
}

#[test]
fn a_plan_with_time_buffers_is_refused_rather_than_replanned_unchecked() {
    let text = datamule::PAPER_SCENARIO.replace(
        "robot: (",
        "robot: (start_delay_tolerance: 1.0, speed_tolerance: 0.01, ",
    );
    let scenario = Scenario::from_ron_str(&text).expect("tolerances parse");
    let plan =
        datamule::plan(&scenario, &PlanOptions::new(2).seed(scenario.seed())).expect("plans");
    assert!(plan.timing.is_some());
    let error = replan(&plan, &Events::at(30.0).lose(0), Preset::Paper).unwrap_err();
    assert!(error.to_string().contains("timing tolerances"), "{error}");
}

#[test]
fn robots_already_uploading_keep_their_plans_and_the_joined_plan_still_verifies() {
    let original = paper_plan(4, Preset::Paper);
    // Late in the mission: some robots are uploading already and keep their plans.
    let replanned = replan(&original, &Events::at(201.8).lose(2), Preset::Paper).expect("replans");
    let report = datamule_verify::verify_plan_self(&replanned);
    assert!(report.is_viable(), "{report}");
    let info = replanned.replan.as_ref().expect("replan record");
    let kept: Vec<usize> = replanned
        .agents
        .iter()
        .zip(&info.restarts)
        .filter(|(agent, restart)| restart.segment == agent.segments.len())
        .map(|(_, restart)| restart.agent)
        .collect();
    assert!(!kept.is_empty(), "no robot kept its plan at 201.8 s");
    for agent in kept {
        let position = info
            .restarts
            .iter()
            .position(|r| r.agent == agent)
            .expect("restart");
        assert_eq!(replanned.agents[position], original.agents[agent]);
    }
    assert!(datamule_verify::check_replan_prefix(&original, &replanned).is_empty());
}
