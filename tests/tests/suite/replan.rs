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
