//! Algorithm 2's work limit: a run whose estimated work is too large is refused before it
//! starts, so that `plan` never hangs on a huge scenario.

use datamule_aco_cluster::ClusterParams;

use crate::error::PlanError;

/// The most candidate evaluations (cycles × teams × sensor nodes × candidate-list size) that
/// `plan` lets Algorithm 2 attempt without a time limit: about a few minutes on one core. The
/// paper scenario needs about 2·10^7; 1000 nodes with the paper's parameters would need 2·10^14.
pub const CLUSTER_WORK_LIMIT: f64 = 2e10;

/// The most memory that `plan` lets Algorithm 2's `n' × n'` tables take, bytes (4 GB). The
/// tables are sized by the input alone, so without this a 10 MB scenario of 135 000 sensor
/// nodes asked for 146 GB at once and aborted; the 10 000-node grid of the suite needs 3.2 GB.
pub const MATRIX_MEMORY_LIMIT: f64 = 4e9;

/// Bytes per entry of `n'²` that a plan holds at its peak: four tables of 8-byte numbers (the
/// distances, Algorithm 2's heuristic and pheromone, and the improved preset's obstacle-aware
/// matrix or the copy the paper preset's problem takes); 3.1 GB measured for `n'` = 10 003.
pub const MATRIX_BYTES_PER_ENTRY: f64 = 32.0;

/// Refuses a plan whose `n' × n'` tables would need more than [`MATRIX_MEMORY_LIMIT`], before
/// any of them is allocated.
pub(crate) fn check_matrix_memory(k: usize, sensors: usize, ends: usize) -> Result<(), PlanError> {
    let nodes = k + sensors + ends;
    let bytes = MATRIX_BYTES_PER_ENTRY * (nodes as f64) * (nodes as f64);
    if bytes > MATRIX_MEMORY_LIMIT {
        let max_nodes = (MATRIX_MEMORY_LIMIT / MATRIX_BYTES_PER_ENTRY)
            .sqrt()
            .floor() as usize;
        return Err(PlanError::TooManyNodes {
            sensors,
            k,
            ends,
            nodes,
            bytes,
            limit: MATRIX_MEMORY_LIMIT,
            max_nodes,
            max_sensors: max_nodes.saturating_sub(k + ends),
        });
    }
    Ok(())
}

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
    fn refuses_tables_larger_than_the_memory_limit_before_allocating_them() {
        // 135 000 sensor nodes: the 146 GB a 10 MB scenario once asked for in one allocation.
        let error = check_matrix_memory(2, 135_000, 1).unwrap_err();
        let message = error.to_string();
        assert!(message.contains("135000 sensor nodes"), "{message}");
        assert!(message.contains("135003 × 135003"), "{message}");
        assert!(message.contains("583.2 GB"), "{message}");
        assert!(
            message.contains("limit of 4.0 GB (11180 nodes)"),
            "{message}"
        );
        assert!(message.contains("at most 11177 sensor nodes"), "{message}");
        assert!(check_matrix_memory(2, 11_177, 1).is_ok());
        assert!(check_matrix_memory(2, 11_178, 1).is_err());
        // The suite's 10 000-node grid stays within it.
        assert!(check_matrix_memory(2, 10_000, 1).is_ok());
    }

    #[test]
    fn a_plan_call_refuses_a_huge_field_before_building_its_matrix() {
        // 20 000 sensor nodes: before the bound, the paper preset built a 3.2 GB distance
        // matrix (12 s) and Algorithm 2's tables before refusing on its work limit, and the
        // improved preset more; now both refuse before any table exists.
        let sensors: Vec<String> = (0..20_000)
            .map(|i| {
                format!(
                    "(id: \"N{i}\", center: ({}.0, {}.0), radius: 4.0, rotation: clockwise, \
                     initial_angle: 0.0, data: 1.0, priority: 1)",
                    (i % 200) * 20 + 10,
                    (i / 200) * 20 + 10
                )
            })
            .collect();
        let text = format!(
            "(field: (width: 4100.0, height: 2000.0), \
             agents: [(id: \"S1\", center: (4050.0, 20.0), radius: 4.0, rotation: clockwise, start_angle: 0.0), \
                      (id: \"S2\", center: (4050.0, 60.0), radius: 4.0, rotation: clockwise, start_angle: 0.0)], \
             end_nodes: [(id: \"E1\", center: (4050.0, 1000.0), radius: 4.0, rotation: clockwise, initial_angle: 0.0)], \
             sensors: [{}])",
            sensors.join(", ")
        );
        let scenario = Scenario::from_ron_str(&text).expect("valid");
        for preset in [Preset::Paper, Preset::Improved] {
            let options = crate::PlanOptions::new(2).preset(preset);
            let error = crate::plan(&scenario, &options).unwrap_err();
            assert!(
                matches!(
                    error,
                    PlanError::TooManyNodes {
                        sensors: 20_000,
                        nodes: 20_003,
                        ..
                    }
                ),
                "{error}"
            );
        }
    }

    #[test]
    fn lets_the_paper_scenario_run() {
        let scenario = Scenario::from_ron_str(crate::PAPER_SCENARIO).expect("valid");
        let params = cluster_params(scenario.solver(), Preset::Paper, 0);
        assert!(check_cluster_work(&params, 46, scenario.sensors().len()).is_ok());
    }
}
