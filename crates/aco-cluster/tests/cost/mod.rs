//! Eqs. (10)–(12) on hand-computed cases.

use datamule_aco_cluster::{
    ClusterProblem, DistanceMatrix, PriorityModel, SensorNode, evaluate_routes, priority_filter,
};

const TOLERANCE: f64 = 1e-12;

fn check(got: f64, expected: f64) {
    assert!(
        (got - expected).abs() < TOLERANCE,
        "got {got}, expected {expected}"
    );
}

#[test]
fn priority_filter_matches_eq_12_by_hand() {
    // max P = 3: P^F = (3 + 1 − P) / 3.
    let filter = priority_filter(&[3, 1, 2, 3]);
    for (got, expected) in filter.iter().zip([1.0 / 3.0, 1.0, 2.0 / 3.0, 1.0 / 3.0]) {
        check(*got, expected);
    }
    // Equal priorities all map to 1 / P (Eq. 12 normalises by the largest priority).
    assert_eq!(priority_filter(&[5, 5]), vec![0.2, 0.2]);
    assert_eq!(priority_filter(&[1, 1]), vec![1.0, 1.0]);
}

/// Starts S0 = (0,0), S1 = (10,0); sensors A = (0,3) g = 4, P = 1; B = (0,7) g = 0, P = 2;
/// C = (10,4) g = 2, P = 2; end E = (5,10); v = 2, r1 = 4, so v·g/r1 is 2 for A, 0 for B, 1 for C.
fn hand_problem() -> ClusterProblem {
    let points = [
        [0.0, 0.0],
        [10.0, 0.0],
        [0.0, 3.0],
        [0.0, 7.0],
        [10.0, 4.0],
        [5.0, 10.0],
    ];
    let sensors = vec![
        SensorNode {
            data: 4.0,
            priority: 1,
        },
        SensorNode {
            data: 0.0,
            priority: 2,
        },
        SensorNode {
            data: 2.0,
            priority: 2,
        },
    ];
    ClusterProblem::new(
        2,
        sensors,
        1,
        DistanceMatrix::from_points(&points).unwrap(),
        2.0,
        4.0,
    )
    .unwrap()
}

#[test]
fn cost_of_hand_built_tour_matches_eqs_10_11() {
    let problem = hand_problem().with_priority_model(PriorityModel::Literal);
    let clustering = evaluate_routes(&problem, &[vec![0, 2, 3, 5], vec![1, 4, 5]]).unwrap();
    // Route 0: S0 -3-> A (collect 2) -4-> B -√34-> E. L(A) = 3, L(B) = 9, L = 9 + √34.
    // P^F(A) = 1, P^F(B) = 0.5: D = (3·1 + 9·0.5) / L.
    let length_0 = 9.0 + 34f64.sqrt();
    let priority_0 = 7.5 / length_0;
    // Route 1: S1 -4-> C (collect 1) -√61-> E. L(C) = 4, L = 5 + √61, D = 4·0.5 / L.
    let length_1 = 5.0 + 61f64.sqrt();
    let priority_1 = 2.0 / length_1;
    let r = &clustering.routes;
    check(r[0].length, length_0);
    check(r[0].priority_cost, priority_0);
    check(r[0].cost, length_0 + priority_0);
    check(r[1].length, length_1);
    check(r[1].priority_cost, priority_1);
    check(r[1].cost, length_1 + priority_1);
    check(
        clustering.cost,
        (length_0 + priority_0).max(length_1 + priority_1),
    );
}

#[test]
fn dropping_the_priority_term_leaves_length_only() {
    let problem = hand_problem().with_priority_term(false);
    let clustering = evaluate_routes(&problem, &[vec![0, 2, 3, 5], vec![1, 4, 5]]).unwrap();
    check(clustering.routes[0].priority_cost, 0.0);
    check(clustering.cost, 9.0 + 34f64.sqrt());
}

#[test]
fn visiting_the_urgent_node_first_lowers_the_priority_cost() {
    let problem = hand_problem().with_priority_model(PriorityModel::Literal);
    // B (P = 2) before A (P = 1) on the same route: same nodes, different order.
    let urgent_first = evaluate_routes(&problem, &[vec![0, 2, 3, 5], vec![1, 4, 5]]).unwrap();
    let urgent_last = evaluate_routes(&problem, &[vec![0, 3, 2, 5], vec![1, 4, 5]]).unwrap();
    // By hand: S0 -7-> B -4-> A (collect 2) -√74-> E. L(B) = 7, L(A) = 11, L = 13 + √74.
    let length = 13.0 + 74f64.sqrt();
    check(
        urgent_last.routes[0].priority_cost,
        (7.0 * 0.5 + 11.0) / length,
    );
    assert!(urgent_last.routes[0].priority_cost > urgent_first.routes[0].priority_cost);
}

/// Issue 12: the weighted reading `D_s = Σ P^F_i·L_s(i)` is in metres, like `L_s`.
#[test]
fn weighted_priority_cost_is_the_weighted_sum_of_arrivals_in_metres() {
    let problem = hand_problem();
    assert_eq!(problem.priority_model(), PriorityModel::Weighted);
    let clustering = evaluate_routes(&problem, &[vec![0, 2, 3, 5], vec![1, 4, 5]]).unwrap();
    // Route 0: L(A) = 3 (P^F 1), L(B) = 9 (P^F 0.5): D = 3 + 4.5. Route 1: L(C) = 4, D = 2.
    let r = &clustering.routes;
    check(r[0].priority_cost, 7.5);
    check(r[0].cost, 9.0 + 34f64.sqrt() + 7.5);
    check(r[1].priority_cost, 2.0);
    check(r[1].cost, 5.0 + 61f64.sqrt() + 2.0);
    // Urgent node last: L(B) = 7, L(A) = 11: D = 3.5 + 11, more than urgent first.
    let urgent_last = evaluate_routes(&problem, &[vec![0, 3, 2, 5], vec![1, 4, 5]]).unwrap();
    check(urgent_last.routes[0].priority_cost, 14.5);
}
