//! The algorithms' inputs built from a scenario: Algorithm 2's clustering problem and the team
//! problem that Algorithms 3-5 and the route timer take.

use datamule_aco_cluster::{
    ClusterProblem, DistanceMatrix, SensorNode as ClusterSensor, priority_filter,
};
use datamule_aco_dynamic::{EndStop, SensorStop, StartStop, TeamProblem, TeamSensor};

use crate::error::PlanError;
use crate::scenario::Scenario;

/// Checks that `k` agents can be planned: at least one, no more than the start nodes listed and
/// no more than the sensor nodes.
pub fn check_counts(scenario: &Scenario, k: usize) -> Result<(), PlanError> {
    if k == 0 {
        return Err(PlanError::NoAgents);
    }
    if k > scenario.starts().len() {
        return Err(PlanError::NotEnoughStarts {
            k,
            starts: scenario.starts().len(),
        });
    }
    if k > scenario.sensors().len() {
        return Err(PlanError::TooManyAgents {
            k,
            sensors: scenario.sensors().len(),
        });
    }
    Ok(())
}

/// `n'`, the number of nodes of the field for `k` agents: the first `k` start nodes, every
/// sensor node and every end node (the size of the clustering's node indexing,
/// [`cluster_problem`]).
pub fn node_count(scenario: &Scenario, k: usize) -> usize {
    k + scenario.sensors().len() + scenario.end_nodes().len()
}

/// The clustering problem of Algorithm 2 for the first `k` start nodes.
///
/// Node indexing (as `datamule-aco-cluster` documents): start nodes `0..k`, sensor `i` is node
/// `k + i`, end node `e` is node `k + n + e`. Distances are Euclidean between circle centres.
///
/// # Errors
/// [`PlanError::NoAgents`], [`PlanError::NotEnoughStarts`], [`PlanError::TooManyAgents`],
/// [`PlanError::Cluster`].
pub fn cluster_problem(scenario: &Scenario, k: usize) -> Result<ClusterProblem, PlanError> {
    check_counts(scenario, k)?;
    let centres = scenario.starts()[..k]
        .iter()
        .map(|s| s.circle.center)
        .chain(scenario.sensors().iter().map(|s| s.motion.circle().center))
        .chain(
            scenario
                .end_nodes()
                .iter()
                .map(|e| e.motion.circle().center),
        )
        .map(|c| c.to_array())
        .collect::<Vec<_>>();
    let distances = DistanceMatrix::from_points(&centres).map_err(PlanError::Cluster)?;
    cluster_problem_on(scenario, k, distances)
}

/// The clustering problem of Algorithm 2 for the first `k` start nodes on a given matrix (node
/// indexing as [`cluster_problem`]): the scenario's sensors, end nodes, `v` and `r1`.
pub fn cluster_problem_on(
    scenario: &Scenario,
    k: usize,
    distances: DistanceMatrix,
) -> Result<ClusterProblem, PlanError> {
    let sensors = scenario
        .sensors()
        .iter()
        .map(|s| ClusterSensor {
            data: s.data,
            priority: s.priority,
        })
        .collect();
    ClusterProblem::new(
        k,
        sensors,
        scenario.end_nodes().len(),
        distances,
        scenario.robot().speed,
        scenario.rate().base_rate(),
    )
    .map_err(PlanError::Cluster)
}

/// The team problem of the first `k` start nodes (node indexing as [`cluster_problem`]): every
/// node's circle, motion and data, the sensors' priorities and priority filter `P^F` (Eq. 12),
/// the rate model, the robots' speed and the scenario's hulls. Every route's sub-path problem
/// is cut from it ([`TeamProblem::sub_path`]).
///
/// # Examples
/// ```
/// use datamule::{Scenario, problem::team_problem};
/// let scenario = Scenario::from_ron_str(datamule::PAPER_SCENARIO)?;
/// let team = team_problem(&scenario, 2);
/// assert_eq!(team.len(), datamule::problem::node_count(&scenario, 2));
/// assert_eq!(team.sub_path(&[0, 2, 3, team.len() - 1]).stops.len(), 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn team_problem(scenario: &Scenario, k: usize) -> TeamProblem<'_> {
    let priorities: Vec<u32> = scenario.sensors().iter().map(|s| s.priority).collect();
    let filter = priority_filter(&priorities);
    TeamProblem {
        speed: scenario.robot().speed,
        rates: *scenario.rate(),
        hulls: scenario.hulls(),
        starts: scenario.starts()[..k.min(scenario.starts().len())]
            .iter()
            .map(|start| {
                StartStop::new(start.id.clone(), start.circle, start.start_angle)
                    .with_node(start.node_angle, start.data)
                    .carrying(start.carried)
            })
            .collect(),
        sensors: scenario
            .sensors()
            .iter()
            .zip(filter)
            .map(|(sensor, priority_weight)| TeamSensor {
                stop: SensorStop {
                    id: sensor.id.clone(),
                    motion: sensor.motion,
                    data_bytes: sensor.data,
                },
                priority: sensor.priority,
                priority_weight,
            })
            .collect(),
        ends: scenario
            .end_nodes()
            .iter()
            .map(|end| EndStop {
                id: end.id.clone(),
                motion: end.motion,
            })
            .collect(),
        tolerances: scenario.stay_tolerances(),
    }
}

/// The latest of the `(node id, download end)` pairs whose node has the scenario's top
/// priority (0 if none), seconds.
pub fn top_priority_completion<'a>(
    scenario: &'a Scenario,
    downloads: impl IntoIterator<Item = (&'a str, f64)>,
) -> f64 {
    let top_priority = scenario.top_priority().unwrap_or(1);
    let urgent: std::collections::HashSet<&str> = scenario
        .sensors()
        .iter()
        .filter(|s| s.priority == top_priority)
        .map(|s| s.id.as_str())
        .collect();
    downloads
        .into_iter()
        .filter(|(node, _)| urgent.contains(node))
        .map(|(_, end)| end)
        .fold(0.0, f64::max)
}
