//! Priorities steer the paper preset (issue 12): on a small fixed sample, the default reading of
//! Algorithm 2's priority terms reads the priority-1 nodes earlier, and places them earlier in
//! their routes, than the same fields with every node at priority 1 and than the literal reading.
//! Measured on the plans alone (visit times and sequences), every plan checked by the verifier.

use std::collections::HashSet;

use datamule::format::PriorityModelChoice;
use datamule::generate::{GenerateParams, generate};
use datamule::{PlanFile, PlanOptions, Scenario, ScenarioFile, plan};
use datamule_verify::verify_plan;

/// Latest `arrival + download_time` of the `urgent` nodes, and their mean relative position in
/// their agents' sequences (0 first, 1 last).
fn measure(plan: &PlanFile, urgent: &HashSet<String>) -> (f64, f64) {
    let mut latest: f64 = 0.0;
    let mut positions = Vec::new();
    for agent in &plan.agents {
        let last = agent.sequence.len().saturating_sub(1).max(1) as f64;
        for (index, visit) in agent.visits.iter().enumerate() {
            if urgent.contains(&visit.node) {
                latest = latest.max(visit.arrival + visit.download_time);
                positions.push(index as f64 / last);
            }
        }
    }
    assert!(!positions.is_empty(), "no priority-1 node visited");
    (
        latest,
        positions.iter().sum::<f64>() / positions.len() as f64,
    )
}

/// Mean top-priority time and mean relative position over the sample, for fields changed by
/// `variant` (measured on each field's own priority-1 nodes).
fn sample_means(variant: impl Fn(&mut ScenarioFile)) -> (f64, f64) {
    let mut sums = (0.0, 0.0);
    let mut runs = 0.0;
    for seed in 1..=3 {
        let mut field = generate(&GenerateParams::new(40, 15, 5).seed(seed)).unwrap();
        let urgent: HashSet<String> = field
            .sensors
            .iter()
            .filter(|s| s.priority == 1)
            .map(|s| s.circle.id.clone())
            .collect();
        variant(&mut field);
        let scenario = Scenario::from_file_model(field).unwrap();
        let plan_file = plan(&scenario, &PlanOptions::new(3)).unwrap();
        let report = verify_plan(scenario.model(), &plan_file);
        assert!(report.is_viable(), "seed {seed}: {report}");
        let (time, position) = measure(&plan_file, &urgent);
        sums.0 += time;
        sums.1 += position;
        runs += 1.0;
    }
    (sums.0 / runs, sums.1 / runs)
}

#[test]
fn the_default_reading_reads_priority_nodes_sooner_than_equal_priorities_or_the_literal_one() {
    let default = sample_means(|_| {});
    let equal = sample_means(|m| m.sensors.iter_mut().for_each(|s| s.priority = 1));
    let literal = sample_means(|m| {
        m.solver.cluster.priority_model = Some(PriorityModelChoice::Literal);
    });
    for (name, other) in [("equal", equal), ("literal", literal)] {
        assert!(
            default.0 < 0.95 * other.0,
            "top-priority time {:.1} s not 5 % below {name}'s {:.1} s",
            default.0,
            other.0
        );
        assert!(
            default.1 < other.1 - 0.05,
            "relative position {:.3} not below {name}'s {:.3}",
            default.1,
            other.1
        );
    }
}
