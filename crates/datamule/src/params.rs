//! The algorithms' parameters for a scenario: the preset, the scenario's overrides, the seed.

use datamule_aco_cluster::ClusterParams;
use datamule_aco_dynamic::{AlternativeSource, DynamicParams};

use datamule_format::{Preset, SolverSpec};

use crate::scenario::Scenario;

/// Algorithm 2's parameters: the preset ([`ClusterParams::paper`] or
/// [`ClusterParams::improved`]), then the scenario's overrides, then `seed`.
pub fn cluster_params(solver: &SolverSpec, preset: Preset, seed: u64) -> ClusterParams {
    let params = match preset {
        Preset::Paper => ClusterParams::paper(),
        Preset::Improved => ClusterParams::improved(),
    };
    let params = crate::scenario::overrides::apply_cluster_overrides(params, &solver.cluster);
    params.seed(seed)
}

/// Algorithm 5's parameters: the preset, then the scenario's overrides and field boundary, then
/// `seed`.
///
/// The paper preset is [`DynamicParams::paper`] (always the colony, 50 cycles) with
/// `m = max(1, n'/4)` ants, `n'` the number of nodes of the field (`n_prime`); the improved preset
/// is [`DynamicParams::new`] (exact when small) with the alternatives of both the tree and the
/// visibility graph.
pub fn dynamic_params(
    scenario: &Scenario,
    preset: Preset,
    seed: u64,
    n_prime: usize,
) -> DynamicParams {
    let params = match preset {
        Preset::Paper => DynamicParams::paper().n_ants((n_prime / 4).max(1)),
        Preset::Improved => {
            let base = DynamicParams::new();
            base.alternatives(base.alternatives.source(AlternativeSource::Both))
                .n_ants((n_prime / 4).max(1))
        }
    };
    let params =
        crate::scenario::overrides::apply_dynamic_overrides(params, &scenario.solver().dynamic);
    // The field's edge bounds every alternative (unless the scenario switches it off).
    let alternatives = params
        .alternatives
        .boundary(scenario.field().boundary_rect());
    params.alternatives(alternatives).seed(seed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::cluster_problem;
    use crate::{PAPER_SCENARIO, Scenario, ScenarioFile};
    use datamule_aco_cluster::{PriorityModel, cluster_nodes};

    /// The mean relative position (0 = first, 1 = last) of the priority-1 nodes of
    /// `scenario_file` in Algorithm 2's routes, over `k = 2..=4` and seeds 0 and 1.
    fn mean_urgent_position(
        scenario_file: &ScenarioFile,
        urgent: &[bool],
        model: PriorityModel,
    ) -> f64 {
        let scenario = Scenario::from_file_model(scenario_file.clone()).unwrap();
        let mut positions = Vec::new();
        for k in 2..=4 {
            let problem = cluster_problem(&scenario, k).unwrap();
            for seed in 0..2 {
                let params =
                    cluster_params(scenario.solver(), Preset::Paper, seed).priority_model(model);
                for route in cluster_nodes(&problem, &params).unwrap().routes {
                    let sensors = &route.nodes[1..route.nodes.len() - 1];
                    let last = (sensors.len().max(2) - 1) as f64;
                    for (index, node) in sensors.iter().enumerate() {
                        if urgent[node - k] {
                            positions.push(index as f64 / last);
                        }
                    }
                }
            }
        }
        positions.iter().sum::<f64>() / positions.len() as f64
    }

    /// Issue 12: under the paper preset's default reading priorities pull the priority-1 nodes
    /// forward, against both the literal reading and the same field with equal priorities.
    #[test]
    fn weighted_priorities_put_urgent_nodes_earlier_issue_12() {
        let field = ScenarioFile::from_ron_str(PAPER_SCENARIO, "paper.ron").unwrap();
        let urgent: Vec<bool> = field.sensors.iter().map(|s| s.priority == 1).collect();
        let mut equal = field.clone();
        equal.sensors.iter_mut().for_each(|s| s.priority = 1);
        let weighted = mean_urgent_position(&field, &urgent, PriorityModel::Weighted);
        let literal = mean_urgent_position(&field, &urgent, PriorityModel::Literal);
        let equal = mean_urgent_position(&equal, &urgent, PriorityModel::Weighted);
        assert!(
            weighted + 0.05 < literal,
            "weighted {weighted}, literal {literal}"
        );
        assert!(
            weighted + 0.05 < equal,
            "weighted {weighted}, equal {equal}"
        );
    }
}
