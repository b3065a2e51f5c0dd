//! Unit tests of the colony's internals: team construction, candidate lists, the local search memo.

use super::*;
use crate::problem::{DistanceMatrix, SensorNode};

fn line_problem(n_agents: usize, n_sensors: usize, n_ends: usize) -> ClusterProblem {
    let n = n_agents + n_sensors + n_ends;
    // Points on a slightly bent line so that distances are all distinct.
    let points: Vec<[f64; 2]> = (0..n)
        .map(|i| [(i * 7 % n) as f64, (i * i % 5) as f64])
        .collect();
    let sensors = (0..n_sensors)
        .map(|i| SensorNode {
            data: i as f64,
            priority: 1 + (i % 3) as u32,
        })
        .collect();
    ClusterProblem::new(
        n_agents,
        sensors,
        n_ends,
        DistanceMatrix::from_points(&points).unwrap(),
        2.0,
        4.0,
    )
    .unwrap()
}

/// A team searched before takes that search's result: the same routes and cost as a fresh
/// search of the built team, and the memo does not hand back the built team itself.
#[test]
fn a_repeated_team_takes_the_earlier_search() {
    let problem = line_problem(3, 12, 2);
    let params = ClusterParams::improved();
    let mut colony = Colony::new(&problem, &params);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut searched = SearchedTeams::new();
    let mut improved_any = false;
    for _ in 0..20 {
        let mut built = vec![Vec::new(); 3];
        colony.build_team(&mut rng, &mut built);
        let mut fresh = built.clone();
        let fresh_cost =
            improve_with_neighbours(&problem, &mut fresh, &colony.neighbours, &mut Vec::new());
        improved_any |= fresh != built;
        for _ in 0..2 {
            let mut team = Team {
                routes: built.clone(),
                cost: f64::INFINITY,
            };
            colony.improve(&mut team, &mut searched);
            assert_eq!(team.routes, fresh);
            assert_eq!(team.cost.to_bits(), fresh_cost.to_bits());
        }
    }
    assert!(
        improved_any,
        "the search changed no built team: the test shows nothing"
    );
}

/// Every team built (not only the returned best) obeys the End rules: no route ends without a
/// sensor node, all sensor nodes are visited exactly once, every route finishes at an end node.
#[test]
fn every_constructed_team_obeys_end_rules() {
    for (k, n, e) in [(1, 5, 1), (2, 7, 2), (3, 9, 1), (4, 4, 2), (5, 12, 3)] {
        let problem = line_problem(k, n, e);
        for params in [
            ClusterParams::paper(),
            ClusterParams::improved(),
            ClusterParams::paper()
                .strict_candidate_ends(false)
                .rule(ChoiceRule::Acs),
        ] {
            let mut colony = Colony::new(&problem, &params);
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let mut routes = vec![Vec::new(); k];
            for _ in 0..200 {
                colony.build_team(&mut rng, &mut routes);
                assert!(
                    crate::cost::check_routes(&problem, &routes).is_ok(),
                    "{routes:?}"
                );
            }
        }
    }
}

#[test]
fn candidate_lists_exclude_starts_and_self() {
    let problem = line_problem(3, 10, 2);
    let params = ClusterParams::paper();
    let colony = Colony::new(&problem, &params);
    assert_eq!(colony.n_candidates, 2); // 20 % of 10
    for node in 0..problem.n_agents() + problem.n_sensors() {
        let row = &colony.candidates[node * colony.n_candidates..(node + 1) * colony.n_candidates];
        for &c in row {
            assert!(problem.is_sensor(c) && c != node);
        }
        // The listed candidates are the closest sensor nodes.
        let farthest = row
            .iter()
            .map(|&c| problem.distances().get(node, c))
            .fold(0.0, f64::max);
        let closer = problem
            .sensor_nodes()
            .filter(|&s| s != node && problem.distances().get(node, s) < farthest)
            .count();
        assert!(closer < colony.n_candidates);
    }
}

#[test]
fn strict_rule_forces_end_when_candidates_are_exhausted() {
    let problem = line_problem(2, 6, 1);
    let params = ClusterParams::paper();
    let mut colony = Colony::new(&problem, &params);
    // Mark every candidate of sensor node 2 as visited.
    colony.visited.fill(false);
    colony.unvisited.clear();
    colony.unvisited.extend(problem.sensor_nodes());
    for node in problem.sensor_nodes() {
        colony.unvisited_pos[node] = node - 2;
    }
    let row: Vec<usize> =
        colony.candidates[2 * colony.n_candidates..3 * colony.n_candidates].to_vec();
    colony.mark_visited(2);
    for c in row {
        colony.mark_visited(c);
    }
    colony.collect_feasible(2, true);
    assert_eq!(colony.feasible, vec![problem.n_nodes() - 1]);
    // Not allowed to end: the whole tabu set is used.
    colony.collect_feasible(2, false);
    let mut feasible = colony.feasible.clone();
    feasible.sort();
    let mut expected = colony.unvisited.clone();
    expected.sort();
    assert_eq!(feasible, expected);
    // Non-strict: the whole tabu set plus End.
    let loose = params.clone().strict_candidate_ends(false);
    colony.params = &loose;
    colony.collect_feasible(2, true);
    assert_eq!(colony.feasible.len(), expected.len() + 1);
}

#[test]
fn team_count_and_candidate_count_follow_caps() {
    let paper = ClusterParams::paper();
    assert_eq!(team_count(&paper, 43), 21);
    assert_eq!(team_count(&paper.clone().max_teams(Some(10)), 43), 10);
    assert_eq!(team_count(&paper, 1), 1);
    assert_eq!(candidate_count(&paper, 40), 8);
    assert_eq!(candidate_count(&paper, 2), 1);
    assert_eq!(
        candidate_count(&paper.clone().max_candidates(Some(5)), 1000),
        5
    );
    assert_eq!(candidate_count(&ClusterParams::improved(), 7), 7);
    assert_eq!(candidate_count(&ClusterParams::improved(), 40), 10);
    assert_eq!(candidate_count(&ClusterParams::improved(), 1000), 15);
}
