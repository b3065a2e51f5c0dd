//! `estimated_time` and `cluster_cost` mean the same under both presets: Algorithm 2's Euclidean
//! estimate of the plan's sequences (centre-to-centre distances plus `v · g_i / r1` per sensor,
//! Eq. 10's `L_s`), recomputed here from the plan's scenario copy alone.

use std::collections::HashMap;

use datamule::generate::{GenerateParams, generate};
use datamule::{PlanFile, PlanOptions, Preset, Scenario};

/// `L_s` of every agent of `plan`, metres, from the scenario copy's centres and data.
fn euclidean_lengths(plan: &PlanFile, base_rate: f64) -> Vec<f64> {
    let centres: HashMap<&str, [f64; 2]> = plan
        .scenario
        .circles()
        .map(|(_, circle)| (circle.id.as_str(), circle.center))
        .collect();
    let data: HashMap<&str, f64> = plan
        .scenario
        .sensors
        .iter()
        .map(|s| (s.circle.id.as_str(), s.data))
        .collect();
    let speed = plan.scenario.robot.speed;
    plan.agents
        .iter()
        .map(|agent| {
            let ids: Vec<&str> = std::iter::once(agent.start.as_str())
                .chain(agent.sequence.iter().map(String::as_str))
                .chain(std::iter::once(agent.end.as_str()))
                .collect();
            let travel: f64 = ids
                .windows(2)
                .map(|pair| {
                    let (a, b) = (centres[pair[0]], centres[pair[1]]);
                    (a[0] - b[0]).hypot(a[1] - b[1])
                })
                .sum();
            let reading: f64 = agent
                .sequence
                .iter()
                .map(|id| speed * data[id.as_str()] / base_rate)
                .sum();
            travel + reading
        })
        .collect()
}

#[test]
fn both_presets_record_algorithm_2s_euclidean_estimate_in_metres() {
    for seed in 0..2 {
        let mut model = generate(&GenerateParams::new(9, 3, 2).seed(seed).field_size(120.0))
            .expect("a small generated field");
        model.solver.cluster.cycles = Some(20);
        model.solver.dynamic.cycles = Some(5);
        let scenario = Scenario::from_file_model(model).expect("generated scenarios are valid");
        for preset in [Preset::Paper, Preset::Improved] {
            let plan = datamule::plan(&scenario, &PlanOptions::new(2).seed(seed).preset(preset))
                .expect("plans");
            let lengths = euclidean_lengths(&plan, scenario.rate().base_rate());
            let speed = scenario.robot().speed;
            for (agent, length) in plan.agents.iter().zip(&lengths) {
                let expected = length / speed;
                assert!(
                    (agent.estimated_time - expected).abs() <= 1e-9 * expected,
                    "seed {seed}, {preset:?}, agent {}: {} s recorded, L/v = {expected} s",
                    agent.agent + 1,
                    agent.estimated_time
                );
            }
            let longest = lengths.iter().copied().fold(0.0, f64::max);
            // J = max_s (L_s + D_s) with D_s >= 0, in metres like L_s.
            assert!(
                plan.metrics.cluster_cost >= longest * (1.0 - 1e-12),
                "seed {seed}, {preset:?}: J = {} below the longest L = {longest}",
                plan.metrics.cluster_cost
            );
        }
    }
}
