//! The property suite: random valid scenarios → plan → the verifier accepts; the verifier
//! accepts hand-built plans and rejects corrupted ones.
//!
//! Case count: 16 by default (so `cargo test` stays fast); set `PROPTEST_CASES` for deep runs,
//! e.g. `PROPTEST_CASES=2000 cargo test -p datamule-tests --release`.

use datamule::{PlanOptions, Preset, Scenario, SegmentRecord, plan};
use datamule_verify::{VerifyOptions, Violation, verify_plan, verify_plan_with};
use proptest::prelude::*;

use super::fixtures::{BuildOptions, build_plan};
use super::generators::{cluttered_scenario_file, scenario_file};

/// Cases per property unless `PROPTEST_CASES` says otherwise.
const DEFAULT_CASES: u32 = 16;

fn config() -> ProptestConfig {
    // Shrunk failures go to `tests/proptest-regressions/` (cargo runs tests from the package
    // root); commit the file so they are replayed first from then on.
    datamule_testkit::proptest_config_saving_to(
        DEFAULT_CASES,
        "proptest-regressions/properties.txt",
    )
}

/// Splits the sensors round-robin over the agents (every agent gets at least one).
fn round_robin(scenario: &Scenario) -> Vec<Vec<String>> {
    let k = scenario.starts().len();
    let mut sequences = vec![Vec::new(); k];
    for (i, sensor) in scenario.sensors().iter().enumerate() {
        sequences[i % k].push(sensor.id.clone());
    }
    sequences
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn planned_paths_pass_the_verifier(file in scenario_file()) {
        let scenario = Scenario::from_file_model(file).expect("generated scenarios are valid");
        let k = scenario.starts().len();
        let plan_file = plan(&scenario, &PlanOptions::new(k).seed(scenario.seed()))
            .expect("generated scenarios can be planned");
        let report = verify_plan(scenario.model(), &plan_file);
        prop_assert!(report.is_viable(), "k = {}:\n{}", k, report);
        // A ten times finer integration step agrees.
        let fine = verify_plan_with(scenario.model(), &plan_file, &VerifyOptions::new().time_step(0.001));
        prop_assert!(fine.is_viable(), "k = {} with 1 ms steps:\n{}", k, fine);
    }

    #[test]
    fn planned_paths_around_obstacles_pass_the_verifier(file in cluttered_scenario_file()) {
        let scenario = Scenario::from_file_model(file).expect("generated scenarios are valid");
        let k = scenario.starts().len();
        let plan_file = plan(&scenario, &PlanOptions::new(k).seed(scenario.seed()))
            .expect("generated scenarios can be planned");
        let report = verify_plan(scenario.model(), &plan_file);
        prop_assert!(report.is_viable(), "k = {}:\n{}", k, report);
    }

    #[test]
    fn improved_preset_plans_pass_the_verifier(file in cluttered_scenario_file()) {
        let scenario = Scenario::from_file_model(file).expect("generated scenarios are valid");
        let k = scenario.starts().len();
        let options = PlanOptions::new(k).seed(scenario.seed()).preset(Preset::Improved);
        let plan_file = plan(&scenario, &options).expect("generated scenarios can be planned");
        let report = verify_plan(scenario.model(), &plan_file);
        prop_assert!(report.is_viable(), "k = {}:\n{}", k, report);
    }

    #[test]
    fn hand_built_plans_pass_and_moved_joints_fail(
        mut file in scenario_file(),
        shift in 0.01..5.0_f64,
        pick in any::<prop::sample::Index>(),
    ) {
        // The hand-built plans drive straight tangents, so drop the obstacles; they are not
        // separated either (the planner's job), so switch the separation check off. They leave
        // the start circle at once, so their start nodes hold nothing.
        file.obstacles.clear();
        file.robot.min_separation = 0.0;
        for start in &mut file.agents {
            start.data = 0.0;
        }
        let scenario = Scenario::from_file_model(file).expect("generated scenarios are valid");
        let sequences = round_robin(&scenario);
        let borrowed: Vec<Vec<&str>> = sequences.iter().map(|s| s.iter().map(String::as_str).collect()).collect();
        let slices: Vec<&[&str]> = borrowed.iter().map(Vec::as_slice).collect();
        let mut plan_file = build_plan(&scenario, &slices, BuildOptions::default());
        let report = verify_plan(scenario.model(), &plan_file);
        prop_assert!(report.is_viable(), "{}", report);

        // Move the end of one tangent: the joint after it must be reported.
        let lines: Vec<(usize, usize)> = plan_file.agents.iter().enumerate().flat_map(|(a, agent)| {
            agent.segments.iter().enumerate().filter(|(_, s)| matches!(s, SegmentRecord::Line { .. })).map(move |(i, _)| (a, i))
        }).collect();
        let (agent, index) = *pick.get(&lines);
        if let SegmentRecord::Line { to, .. } = &mut plan_file.agents[agent].segments[index] {
            to[0] += shift;
        }
        let report = verify_plan(scenario.model(), &plan_file);
        prop_assert!(report.violations.iter().any(|v| matches!(
            v,
            Violation::PositionGap { agent: a, segment, gap } if *a == agent && *segment == index + 1 && (*gap - shift).abs() < 1e-6
        )), "{}", report);
    }
}
