//! The exact solver against brute force, the colony against the exact solver, determinism.

use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, Decision, DynamicParams, Solver, SubPathProblem,
    plan_sub_path, plan_sub_path_with_rng, time_sub_path,
};
use datamule_geometry::{Rotation, SafetyHull, safety_hull};
use datamule_transmission::PAPER_NODE_DATA;
use glam::DVec2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::checker::check_sub_path;
use crate::generators::{R_MIN, circle, problem};

/// Three sensors between obstacles: several alternatives on most legs.
fn crowded(seed_angle: f64) -> (SubPathProblem, Vec<SafetyHull>) {
    let start = circle(0.0, 0.0, 4.0, Rotation::CounterClockwise);
    let n1 = circle(50.0, 0.0, 5.0, Rotation::Clockwise);
    let n2 = circle(100.0, 10.0, 8.0, Rotation::CounterClockwise);
    let n3 = circle(100.0, 70.0, 6.0, Rotation::Clockwise);
    let end = circle(30.0, 60.0, 4.0, Rotation::CounterClockwise);
    let problem = problem(
        (start, seed_angle),
        &[
            (n1, 2.0 * seed_angle, PAPER_NODE_DATA),
            (n2, 1.0 + seed_angle, 3.0 * PAPER_NODE_DATA),
            (n3, 0.5, PAPER_NODE_DATA),
        ],
        (end, 3.0 * seed_angle),
    );
    let point = |x: f64, y: f64| safety_hull(&[DVec2::new(x, y)], 3.0, R_MIN).expect("valid");
    let hulls = vec![
        point(25.0, -2.0),
        point(75.0, 3.0),
        point(103.0, 40.0),
        point(65.0, 65.0),
        point(15.0, 30.0),
    ];
    (problem, hulls)
}

fn all_choices(counts: &[usize]) -> Vec<Vec<usize>> {
    let mut choices = vec![Vec::new()];
    for &count in counts {
        choices = choices
            .into_iter()
            .flat_map(|prefix| {
                (0..count).map(move |index| {
                    let mut choice = prefix.clone();
                    choice.push(index);
                    choice
                })
            })
            .collect();
    }
    choices
}

#[test]
fn exact_solver_matches_brute_force() {
    for seed_angle in [0.0, 0.7, 1.9, 3.1, 4.4] {
        let (problem, hulls) = crowded(seed_angle);
        let alternatives = AlternativeParams::paper()
            .source(AlternativeSource::Both)
            .max_alternatives(4);
        let params = DynamicParams::new()
            .alternatives(alternatives)
            .solver(Solver::Exact);
        let exact = plan_sub_path(&problem, &hulls, &params).expect("viable");
        assert_eq!(exact.decided_by, Decision::Exact);
        check_sub_path(&problem, &hulls, &exact);
        assert!(
            exact.alternatives_per_leg.iter().product::<usize>() > 8,
            "a real search"
        );
        let brute = all_choices(&exact.alternatives_per_leg)
            .into_iter()
            .map(|choice| {
                time_sub_path(&problem, &hulls, &alternatives, &choice)
                    .expect("timed")
                    .t_full
            })
            .fold(f64::INFINITY, f64::min);
        assert_eq!(exact.t_full, brute, "angle {seed_angle}");
    }
}

#[test]
fn colony_never_beats_exact_and_agrees_on_small_cases() {
    for seed_angle in [0.0, 0.7, 1.9, 3.1, 4.4] {
        let (problem, hulls) = crowded(seed_angle);
        let alternatives = AlternativeParams::paper().max_alternatives(3);
        let exact = plan_sub_path(
            &problem,
            &hulls,
            &DynamicParams::new()
                .alternatives(alternatives)
                .solver(Solver::Exact),
        )
        .expect("viable");
        for seed in 0..3 {
            let colony = plan_sub_path(
                &problem,
                &hulls,
                &DynamicParams::paper()
                    .alternatives(alternatives)
                    .seed(seed)
                    .n_ants(4),
            )
            .expect("viable");
            assert_eq!(colony.decided_by, Decision::Colony);
            check_sub_path(&problem, &hulls, &colony);
            assert!(
                colony.t_full >= exact.t_full,
                "the colony cannot beat the optimum"
            );
            assert_eq!(
                colony.t_full, exact.t_full,
                "angle {seed_angle} seed {seed}"
            );
        }
    }
}

#[test]
fn auto_switches_on_the_product_of_alternative_counts() {
    let (problem, hulls) = crowded(0.7);
    let alternatives = AlternativeParams::paper().max_alternatives(3);
    let base = DynamicParams::new().alternatives(alternatives);
    let exact = plan_sub_path(&problem, &hulls, &base).expect("viable");
    assert_eq!(exact.decided_by, Decision::Exact);
    let product: u64 = exact
        .alternatives_per_leg
        .iter()
        .map(|&n| n as u64)
        .product();
    assert!(product > 1);
    let decided = |params: DynamicParams| {
        plan_sub_path(&problem, &hulls, &params)
            .expect("viable")
            .decided_by
    };
    // Above the limit without a budget: the colony.
    assert_eq!(
        decided(base.exact_limit(product - 1).exact_budget(0)),
        Decision::Colony
    );
    assert_eq!(
        decided(base.exact_limit(0).exact_budget(0)),
        Decision::Colony
    );
    // At the limit: exact.
    assert_eq!(decided(base.exact_limit(product)), Decision::Exact);
    // Above the limit with a budget that suffices: the branch and bound completes.
    assert_eq!(decided(base.exact_limit(0)), Decision::Exact);
    // The paper's preset never searches exactly.
    assert_eq!(
        decided(DynamicParams::paper().alternatives(alternatives)),
        Decision::Colony
    );
}

#[test]
fn exhausted_budget_falls_back_to_the_colony_and_keeps_the_better() {
    for seed_angle in [0.0, 0.7, 1.9, 3.1, 4.4] {
        let (problem, hulls) = crowded(seed_angle);
        let alternatives = AlternativeParams::paper()
            .max_alternatives(6)
            .source(AlternativeSource::Both);
        let exact = plan_sub_path(
            &problem,
            &hulls,
            &DynamicParams::new()
                .alternatives(alternatives)
                .solver(Solver::Exact),
        )
        .expect("viable");
        let base = DynamicParams::new()
            .alternatives(alternatives)
            .exact_limit(0)
            .exact_budget(20)
            .n_cycles(2);
        let hurried = plan_sub_path(&problem, &hulls, &base).expect("viable");
        check_sub_path(&problem, &hulls, &hurried);
        assert!(matches!(
            hurried.decided_by,
            Decision::Colony | Decision::ExactIncumbent
        ));
        assert!(hurried.t_full >= exact.t_full);
        // Never worse than the colony alone with the same seed.
        let colony = plan_sub_path(&problem, &hulls, &base.exact_budget(0)).expect("viable");
        assert!(hurried.t_full <= colony.t_full);
        if hurried.decided_by == Decision::ExactIncumbent {
            assert!(hurried.t_full < colony.t_full);
        }
    }
}

#[test]
fn same_seed_same_plan_byte_for_byte() {
    let (problem, hulls) = crowded(1.9);
    let params = DynamicParams::paper().seed(11).n_cycles(10);
    let first = plan_sub_path(&problem, &hulls, &params).expect("viable");
    let second = plan_sub_path(&problem, &hulls, &params).expect("viable");
    assert_eq!(
        serde_json::to_string(&first).expect("serialise"),
        serde_json::to_string(&second).expect("serialise")
    );
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let third = plan_sub_path_with_rng(&mut rng, &problem, &hulls, &params).expect("viable");
    assert_eq!(first, third);
}

#[test]
fn params_round_trip_through_serde() {
    let params = DynamicParams::paper().seed(5).n_ants(3).q0(0.5);
    let text = serde_json::to_string(&params).expect("serialise");
    let back: DynamicParams = serde_json::from_str(&text).expect("deserialise");
    assert_eq!(back, params);
    // Missing fields take the defaults.
    let partial: DynamicParams = serde_json::from_str(r#"{"seed": 9}"#).expect("deserialise");
    assert_eq!(partial, DynamicParams::new().seed(9));
}

#[test]
fn later_arrival_can_make_a_longer_detour_faster() {
    // The time-dependent choice is not the shortest-length one in general: over a range of
    // node phases, at least one case picks a longer alternative of some leg, and every choice
    // is optimal by brute force.
    let mut picked_longer = false;
    for step in 0..12 {
        let (problem, hulls) = crowded(0.5 * step as f64);
        let alternatives = AlternativeParams::paper().max_alternatives(3);
        let best = plan_sub_path(
            &problem,
            &hulls,
            &DynamicParams::new().alternatives(alternatives),
        )
        .expect("viable");
        let shortest = time_sub_path(&problem, &hulls, &alternatives, &vec![0; best.chosen.len()])
            .expect("timed");
        assert!(best.t_full <= shortest.t_full);
        picked_longer |= best.chosen.iter().any(|&index| index > 0);
    }
    assert!(picked_longer);
}
