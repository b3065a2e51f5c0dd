//! Re-sequencing a route whose node cannot be read: when Algorithms 3-5 reach a node out of
//! radio range whatever the alternatives and waiting loops ([`DynamicError::OutOfRange`]), that
//! node is moved to another place in the same agent's sequence and the route is planned again.
//!
//! Waiting loops cannot always help: a loop on a circle of radius `R_c` shifts the phase of a
//! later node of radius `R` by `R_c / R` turns, the same shift for every later node of that
//! radius. In a run of equal circles (four radius-8 m nodes back to back on the paper's field
//! with `zones: 3`), no loop before the run changes their phases relative to each other and no
//! loop inside it moves any of them, so a node whose phase is wrong stays wrong. Reading it at
//! another place in the sequence changes every arrival phase.
//!
//! The search is greedy and bounded: the candidates are the node's other places, shortest
//! Euclidean route first, at most [`MAX_CANDIDATES`] per move; a candidate is kept when it plans,
//! or when it fails at a later circle than before, or at the same circle but at a node not moved
//! yet (progress), and at most [`MAX_MOVES`] nodes are moved. Everything is deterministic (the planner's seeds do not depend on the order).

use datamule_aco_cluster::DistanceMatrix;
use datamule_aco_cluster::iterated::matrix_route_cost;
use datamule_aco_dynamic::{DynamicError, TeamProblem};

/// The places tried for one out-of-range node (nearest first in added route length).
pub const MAX_CANDIDATES: usize = 16;

/// At most this many out-of-range nodes moved in one route.
pub const MAX_MOVES: usize = 8;

/// Plans `route` (the clustering's indexing of `team` and `distances`: start, sensors, end) with
/// `plan_route`; when a node is out of range, moves it elsewhere in the route as the module
/// says, shortest centre-to-centre route first. Returns the route driven (equal to `route`
/// unless a node had to move) and its sub-path, or the first error.
pub(crate) fn plan_resequencing<T>(
    team: &TeamProblem<'_>,
    distances: &DistanceMatrix,
    route: &[usize],
    plan_route: impl Fn(&[usize]) -> Result<T, DynamicError>,
) -> Result<(Vec<usize>, T), DynamicError> {
    let first_error = match plan_route(route) {
        Ok(sub_path) => return Ok((route.to_vec(), sub_path)),
        Err(error) => error,
    };
    let mut current = route.to_vec();
    let mut error = first_error.clone();
    let mut moved: Vec<usize> = Vec::new();
    for _ in 0..MAX_MOVES {
        let Some(from) = failed_position(team, &current, &error) else {
            break;
        };
        moved.push(current[from]);
        let mut candidates: Vec<(f64, Vec<usize>)> = (1..current.len() - 1)
            .filter(|&to| to != from)
            .map(|to| {
                let mut moved = current.clone();
                let node = moved.remove(from);
                moved.insert(to, node);
                (matrix_route_cost(distances, &moved), moved)
            })
            .collect();
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut progress: Option<(usize, Vec<usize>, DynamicError)> = None;
        for (_, candidate) in candidates.into_iter().take(MAX_CANDIDATES) {
            match plan_route(&candidate) {
                Ok(sub_path) => return Ok((candidate, sub_path)),
                Err(next) => {
                    let Some(at) = failed_position(team, &candidate, &next) else {
                        continue;
                    };
                    // Progress: the walk gets further, or as far but stuck at a node not
                    // moved yet (so a run of equal circles can be broken up node by node).
                    let fresh = !moved.contains(&candidate[at]);
                    let better = match &progress {
                        None => at > from || (at == from && fresh),
                        Some((best, ..)) => at > *best,
                    };
                    if better {
                        progress = Some((at, candidate, next));
                    }
                }
            }
        }
        let Some((_, candidate, next)) = progress else {
            break;
        };
        current = candidate;
        error = next;
    }
    Err(first_error)
}

/// The position in `route` of the sensor node `error` finds out of range, if it is one (the
/// sub-path's ids are the route's nodes in order).
fn failed_position(team: &TeamProblem<'_>, route: &[usize], error: &DynamicError) -> Option<usize> {
    let DynamicError::OutOfRange { node, .. } = error else {
        return None;
    };
    let position = team
        .sub_path(route)
        .ids()
        .iter()
        .position(|id| id == node)?;
    (position > 0 && position + 1 < route.len()).then_some(position)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;
    use crate::problem::{cluster_problem, team_problem};

    /// The paper's field with three zones (8 m of range): agent 2 of k = 2 meets four radius-8 m
    /// circles back to back, where no waiting loop can fix a wrong phase.
    fn three_zones() -> Scenario {
        let text = crate::PAPER_SCENARIO.replace("zones: 7", "zones: 3");
        Scenario::from_ron_str(&text).expect("valid")
    }

    #[test]
    fn moves_an_unreadable_node_and_plans_the_route() {
        let scenario = three_zones();
        let options = crate::PlanOptions::new(2).seed(scenario.seed());
        let plan = crate::plan(&scenario, &options).expect("re-sequencing finds a readable order");
        // Every sensor node is read exactly once, within the three zones.
        let mut read: Vec<&str> = plan
            .agents
            .iter()
            .flat_map(|a| a.visits.iter().map(|v| v.node.as_str()))
            .collect();
        read.sort_unstable();
        read.dedup();
        assert_eq!(read.len(), scenario.sensors().len());
        for visit in plan.agents.iter().flat_map(|a| &a.visits) {
            assert!(
                (1..=3).contains(&visit.zone),
                "{} in zone {}",
                visit.node,
                visit.zone
            );
        }
    }

    #[test]
    fn keeps_a_route_that_plans() {
        let scenario = three_zones();
        let route = vec![0, 2, 3, 1 + scenario.sensors().len() + 1];
        let calls = std::cell::Cell::new(0);
        let (team, problem) = (
            team_problem(&scenario, 2),
            cluster_problem(&scenario, 2).expect("k = 2"),
        );
        let (driven, _) = plan_resequencing(&team, problem.distances(), &route, |r| {
            calls.set(calls.get() + 1);
            assert_eq!(r, route.as_slice());
            Ok(())
        })
        .expect("plans");
        assert_eq!((driven, calls.get()), (route, 1));
    }

    #[test]
    fn gives_the_first_error_when_no_place_works() {
        let scenario = three_zones();
        let route = vec![0, 2, 3, 4, 1 + scenario.sensors().len() + 1];
        let out_of_range = |node: &str| DynamicError::OutOfRange {
            node: node.to_string(),
            distance: 15.9,
            max: 8.0,
        };
        let first = scenario.sensors()[0].id.clone();
        let (team, problem) = (
            team_problem(&scenario, 2),
            cluster_problem(&scenario, 2).expect("k = 2"),
        );
        let error = plan_resequencing(&team, problem.distances(), &route, |r| -> Result<(), _> {
            // Whatever is at position 1 fails: no progress, so the search stops.
            Err(out_of_range(&scenario.sensors()[r[1] - 2].id))
        })
        .unwrap_err();
        assert_eq!(error, out_of_range(&first));
    }
}
