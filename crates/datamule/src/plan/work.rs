//! Algorithm 2's work limit: a run whose estimated work is too large is refused before it
//! starts, so that `plan` never hangs on a huge scenario.

use datamule_aco_cluster::ClusterParams;

use crate::error::PlanError;

/// The most candidate evaluations (cycles × teams × sensor nodes × candidate-list size) that
/// `plan` lets Algorithm 2 attempt without a time limit: about a few minutes on one core. The
/// paper scenario needs about 2·10^7; 1000 nodes with the paper's parameters would need 2·10^14.
pub const CLUSTER_WORK_LIMIT: f64 = 2e10;

/// Refuses Algorithm 2 runs whose estimated work exceeds [`CLUSTER_WORK_LIMIT`], so that `plan`
/// never hangs on a huge scenario.
pub(crate) fn check_cluster_work(
    params: &ClusterParams,
    n_prime: usize,
    sensors: usize,
) -> Result<(), PlanError> {
    let work = cluster_work(params, n_prime, sensors);
    if work > CLUSTER_WORK_LIMIT {
        return Err(PlanError::TooLarge {
            sensors,
            work,
            limit: CLUSTER_WORK_LIMIT,
        });
    }
    Ok(())
}

/// The estimated work of an Algorithm 2 run: cycles × teams × sensor nodes × candidate-list
/// size (candidate evaluations).
pub(crate) fn cluster_work(params: &ClusterParams, n_prime: usize, sensors: usize) -> f64 {
    let teams = datamule_aco_cluster::team_count(params, n_prime);
    let candidates = datamule_aco_cluster::candidate_count(params, sensors);
    params.cycles as f64 * teams as f64 * sensors as f64 * candidates as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;
    use crate::generate::{GenerateParams, generate};
    use crate::preset::cluster_params;
    use datamule_format::Preset;

    fn scenario_with(nodes: usize) -> Scenario {
        let file = generate(&GenerateParams::new(nodes, 0, 2).seed(1).field_size(2000.0))
            .expect("generated");
        Scenario::from_file_model(file).expect("valid")
    }

    #[test]
    fn refuses_a_paper_preset_run_that_would_not_finish() {
        let scenario = scenario_with(1000);
        let params = cluster_params(scenario.solver(), Preset::Paper, 0);
        let n_prime = 2 + 1000 + scenario.end_nodes().len();
        let error = check_cluster_work(&params, n_prime, 1000).unwrap_err();
        assert!(matches!(error, PlanError::TooLarge { sensors: 1000, .. }));
        let message = error.to_string();
        assert!(message.contains("1000 sensor nodes"), "{message}");
        assert!(message.contains("solver.cluster.cycles"), "{message}");
        // Capping the teams and the candidate lists brings it back in.
        let capped = params.clone().max_teams(Some(20)).max_candidates(Some(20));
        assert!(check_cluster_work(&capped, n_prime, 1000).is_ok());
    }

    #[test]
    fn the_work_advice_names_fields_the_scenario_format_accepts_and_they_help() {
        let mut scenario = scenario_with(1000);
        let params = cluster_params(scenario.solver(), Preset::Paper, 0);
        let n_prime = 2 + 1000 + scenario.end_nodes().len();
        let message = check_cluster_work(&params, n_prime, 1000)
            .unwrap_err()
            .to_string();
        let advised: Vec<&str> = message
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter_map(|word| word.strip_prefix("solver.cluster."))
            .collect();
        assert!(advised.len() >= 2, "{message}");
        let mut model = scenario.model().clone();
        for field in &advised {
            let value = if *field == "candidate_fraction" {
                "0.02"
            } else {
                "20"
            };
            let text = format!(
                "(field: (width: 10.0, height: 10.0), agents: [], end_nodes: [], sensors: [], \
                 solver: (cluster: ({field}: {value})))"
            );
            let parsed = datamule_format::ScenarioFile::from_ron_str(&text, "advice.ron");
            assert!(parsed.is_ok(), "`{field}` from the advice: {parsed:?}");
            let cluster = parsed.expect("parsed").solver.cluster;
            model.solver.cluster.cycles = model.solver.cluster.cycles.or(cluster.cycles);
            model.solver.cluster.teams = model.solver.cluster.teams.or(cluster.teams);
            model.solver.cluster.candidate_fraction = model
                .solver
                .cluster
                .candidate_fraction
                .or(cluster.candidate_fraction);
        }
        // Following the advice (all but the cycles) brings the run within the limit.
        model.solver.cluster.cycles = None;
        scenario = Scenario::from_file_model(model).expect("valid");
        let params = cluster_params(scenario.solver(), Preset::Paper, 0);
        assert!(check_cluster_work(&params, n_prime, 1000).is_ok());
    }

    #[test]
    fn lets_the_paper_scenario_run() {
        let scenario = Scenario::from_ron_str(crate::PAPER_SCENARIO).expect("valid");
        let params = cluster_params(scenario.solver(), Preset::Paper, 0);
        assert!(check_cluster_work(&params, 46, scenario.sensors().len()).is_ok());
    }
}
