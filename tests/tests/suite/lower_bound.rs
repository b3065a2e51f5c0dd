//! The lower bound against real plans: for generated scenarios, every plan the verifier accepts
//! takes at least the bound (full collection time and top-priority time), and the bound is not
//! vacuous.

use datamule::bounds::lower::{LowerBoundError, lower_bound};
use datamule::bounds::model_bound;
use datamule::generate::{GenerateParams, generate};
use datamule::{PlanOptions, Preset, Scenario};
use datamule_verify::verify_plan;
use proptest::prelude::*;

/// Slack for comparing the bound with a plan's times (the verifier accepts transfers that fall
/// short by a relative 1e-4 of the data; the planner's own times are exact up to rounding).
const SLACK: f64 = 1e-6;

/// A small generated scenario with light solver settings so each case plans quickly; with
/// `start_data` every start node holds data, its node some phase ahead of the robot.
fn small_scenario(
    nodes: usize,
    obstacles: usize,
    agents: usize,
    seed: u64,
    start_data: bool,
) -> Scenario {
    let mut model = generate(
        &GenerateParams::new(nodes, obstacles, agents)
            .seed(seed)
            .field_size(120.0),
    )
    .expect("the generator places a handful of nodes in a 120 m field");
    model.solver.cluster.cycles = Some(40);
    model.solver.dynamic.cycles = Some(8);
    if start_data {
        for (index, start) in model.agents.iter_mut().enumerate() {
            start.data = 400_000.0 * (index + 1) as f64;
            start.initial_angle = Some(start.circle.angle + 0.7 * (index + 1) as f64);
        }
    }
    Scenario::from_file_model(model).expect("generated scenarios are valid")
}

proptest! {
    // 12 cases here (about 1.4 s each in the test build); `just soak` runs 256 in release.
    #![proptest_config(datamule_testkit::proptest_config(12))]

    /// Never above a verified plan, for both presets and every k the scenario allows.
    #[test]
    fn bound_never_exceeds_a_verified_plan(
        nodes in 2usize..9,
        obstacles in 0usize..4,
        agents in 1usize..4,
        seed in 0u64..1_000,
        improved in any::<bool>(),
        start_data in any::<bool>(),
    ) {
        let agents = agents.min(nodes);
        let scenario = small_scenario(nodes, obstacles, agents, seed, start_data);
        let preset = if improved { Preset::Improved } else { Preset::Paper };
        for k in 1..=agents {
            let bound = lower_bound(&scenario, k).expect("k is within the start nodes");
            let Ok(plan) = datamule::plan(&scenario, &PlanOptions::new(k).seed(seed).preset(preset))
            else {
                continue; // an unplannable case says nothing about the bound
            };
            let report = verify_plan(scenario.model(), &plan);
            prop_assert!(report.is_viable(), "planner output rejected: {report}");
            let full = plan.metrics.full_time;
            prop_assert!(bound.value <= full + SLACK, "bound {} > full time {full}", bound.value);
            // The assignment bound (every plan) and the model bound (every plan of the model's
            // legs and stays, which both presets make) hold too.
            prop_assert!(bound.assignment <= full + SLACK, "assignment {} > {full}", bound.assignment);
            let model = model_bound(&scenario, k).expect("k is within the start nodes");
            prop_assert!(model.value <= full + SLACK, "model bound {} > {full}", model.value);
            // The theory: legs are no shorter than the gaps and stays no shorter than the
            // downloads, so the model's shared work is at least the assignment's.
            prop_assert!(model.shared_work + SLACK >= bound.parts.assignment_work);
            prop_assert!(model.value + SLACK >= bound.assignment);
            prop_assert!(bound.assignment + SLACK >= bound.value);
            prop_assert!(bound.ratio(full) >= 1.0 - SLACK);
            prop_assert!(
                bound.parts.priority <= plan.metrics.priority_time + SLACK,
                "priority bound {} > priority time {}",
                bound.parts.priority,
                plan.metrics.priority_time
            );
            // The proof's premise: no transfer is faster than the best rate.
            for agent in &plan.agents {
                for visit in &agent.visits {
                    prop_assert!(visit.download_time + SLACK >= visit.data / scenario.rate().base_rate());
                }
            }
        }
    }
}

#[test]
fn bound_is_not_vacuous_on_the_paper_scenario() {
    let scenario = Scenario::from_path(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/paper.ron"
    )))
    .expect("the paper scenario parses");
    // Every byte is read once and uploaded once at the base rate at best: the transfer part,
    // computed here from the scenario's own numbers (40 nodes of 0.5 MB at 250 kB/s: 160 s).
    let base_rate = scenario.rate().base_rate();
    let transfer: f64 = scenario
        .sensors()
        .iter()
        .map(|s| 2.0 * s.data / base_rate)
        .sum();
    assert!((transfer - 160.0).abs() < 1e-9, "{transfer}");
    let mut previous = f64::INFINITY;
    for k in 1..=5 {
        let bound = lower_bound(&scenario, k).expect("five start nodes");
        assert!((bound.parts.transfer - transfer).abs() < 1e-6, "k = {k}");
        // Travel counts too: the shared work is more than the transfer shared by k.
        assert!(
            bound.parts.shared_work > transfer / k as f64 + 1.0,
            "k = {k}"
        );
        // More agents never raise the shared work (more starts can only shorten the travel).
        assert!(bound.parts.shared_work <= previous + 1e-9);
        previous = bound.parts.shared_work;
    }
}

/// On the embedded scenario, every plan either preset makes for k = 2..5 takes at least all
/// three bounds, and the bounds are ordered as the theory says.
#[test]
fn every_bound_holds_for_both_presets_on_the_paper_scenario() {
    let scenario = Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("the paper scenario");
    for k in 2..=5 {
        let plain = lower_bound(&scenario, k).expect("five start nodes");
        let model = model_bound(&scenario, k).expect("five start nodes");
        assert!(plain.assignment >= plain.value);
        assert!(model.shared_work >= plain.parts.assignment_work);
        assert!(model.value >= plain.assignment);
        // The model bound counts the arcs on the circles: well above the plain bound here.
        assert!(model.value > 1.2 * plain.assignment, "k = {k}");
        for preset in [Preset::Paper, Preset::Improved] {
            let options = PlanOptions::new(k).seed(scenario.seed()).preset(preset);
            let plan = datamule::plan(&scenario, &options).expect("plans");
            let full = plan.metrics.full_time;
            assert!(
                model.value <= full + SLACK,
                "{preset:?} k = {k}: {} > {full}",
                model.value
            );
            // Not vacuous: docs/benchmarks.md measures ratios of about 1.6 to the model bound.
            assert!(
                full <= 2.5 * model.value,
                "{preset:?} k = {k}: {full} against {}",
                model.value
            );
        }
    }
}

#[test]
fn bad_agent_counts_are_typed_errors() {
    let scenario = small_scenario(3, 0, 2, 1, false);
    assert_eq!(lower_bound(&scenario, 0), Err(LowerBoundError::NoAgents));
    assert_eq!(
        lower_bound(&scenario, 3),
        Err(LowerBoundError::NotEnoughStarts { k: 3, starts: 2 })
    );
}
