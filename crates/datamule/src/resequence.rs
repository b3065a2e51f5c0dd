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

use datamule_aco_dynamic::DynamicError;

use crate::scenario::Scenario;

/// The places tried for one out-of-range node (nearest first in added route length).
pub const MAX_CANDIDATES: usize = 16;

/// At most this many out-of-range nodes moved in one route.
pub const MAX_MOVES: usize = 8;

/// Plans `route` (clustering indexing: start, sensors, end) with `plan_route`; when a node is
/// out of range, moves it elsewhere in the route as the module says. Returns the route driven
/// (equal to `route` unless a node had to move) and its sub-path, or the first error.
pub(crate) fn plan_resequencing<T>(
    scenario: &Scenario,
    k: usize,
    route: &[usize],
    plan_route: impl Fn(&[usize]) -> Result<T, DynamicError>,
) -> Result<(Vec<usize>, T), DynamicError> {
    let first_error = match plan_route(route) {
        Ok(sub_path) => return Ok((route.to_vec(), sub_path)),
        Err(error) => error,
    };
    let nodes = NodeTable::new(scenario, k);
    let mut current = route.to_vec();
    let mut error = first_error.clone();
    let mut moved: Vec<usize> = Vec::new();
    for _ in 0..MAX_MOVES {
        let Some(from) = nodes.failed_position(&current, &error) else {
            break;
        };
        moved.push(current[from]);
        let mut candidates: Vec<(f64, Vec<usize>)> = (1..current.len() - 1)
            .filter(|&to| to != from)
            .map(|to| {
                let mut moved = current.clone();
                let node = moved.remove(from);
                moved.insert(to, node);
                (nodes.length(&moved), moved)
            })
            .collect();
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut progress: Option<(usize, Vec<usize>, DynamicError)> = None;
        for (_, candidate) in candidates.into_iter().take(MAX_CANDIDATES) {
            match plan_route(&candidate) {
                Ok(sub_path) => return Ok((candidate, sub_path)),
                Err(next) => {
                    let Some(at) = nodes.failed_position(&candidate, &next) else {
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

/// Ids and centres in the clustering's node indexing (starts `0..k`, sensors, end nodes).
struct NodeTable<'s> {
    ids: Vec<&'s str>,
    centres: Vec<glam::DVec2>,
}

impl<'s> NodeTable<'s> {
    fn new(scenario: &'s Scenario, k: usize) -> Self {
        let mut ids = Vec::new();
        let mut centres = Vec::new();
        for start in &scenario.starts()[..k] {
            ids.push(start.id.as_str());
            centres.push(start.circle.center);
        }
        for sensor in scenario.sensors() {
            ids.push(sensor.id.as_str());
            centres.push(sensor.motion.circle().center);
        }
        for end in scenario.end_nodes() {
            ids.push(end.id.as_str());
            centres.push(end.motion.circle().center);
        }
        NodeTable { ids, centres }
    }

    /// The position in `route` of the sensor node `error` finds out of range, if it is one.
    fn failed_position(&self, route: &[usize], error: &DynamicError) -> Option<usize> {
        let DynamicError::OutOfRange { node, .. } = error else {
            return None;
        };
        let position = route
            .iter()
            .position(|&i| self.ids.get(i) == Some(&node.as_str()))?;
        (position > 0 && position + 1 < route.len()).then_some(position)
    }

    /// The route's centre-to-centre length, metres.
    fn length(&self, route: &[usize]) -> f64 {
        route
            .windows(2)
            .map(|pair| self.centres[pair[0]].distance(self.centres[pair[1]]))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's field with three zones (8 m of range): agent 2 of k = 2 meets four radius-8 m
    /// circles back to back, where no waiting loop can fix a wrong phase.
    fn three_zones() -> Scenario {
        let text = include_str!("../../../scenarios/paper.ron").replace("zones: 7", "zones: 3");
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
        let (driven, _) = plan_resequencing(&scenario, 2, &route, |r| {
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
        let error = plan_resequencing(&scenario, 2, &route, |r| -> Result<(), _> {
            // Whatever is at position 1 fails: no progress, so the search stops.
            Err(out_of_range(&scenario.sensors()[r[1] - 2].id))
        })
        .unwrap_err();
        assert_eq!(error, out_of_range(&first));
    }
}
