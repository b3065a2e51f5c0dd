//! Algorithm 2 end to end: invariants, optimality on small instances, determinism.

use datamule_aco_cluster::{
    ChoiceRule, ClusterParams, ClusterProblem, DistanceMatrix, LocalSearchMode, PriorityModel,
    SensorNode, cluster_nodes, cluster_nodes_with_rng,
};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::generators::{assert_valid, brute_force_optimum, problem_spec};

/// Relative tolerance for comparing J with the brute-force optimum.
const OPTIMUM_TOLERANCE: f64 = 1e-9;

proptest! {
    #![proptest_config(datamule_testkit::proptest_config(48))]

    #[test]
    fn paper_preset_returns_a_valid_partition(spec in problem_spec(10), seed in 0u64..1000) {
        let problem = spec.build();
        let clustering = cluster_nodes(&problem, &ClusterParams::paper().cycles(20).seed(seed)).unwrap();
        assert_valid(&problem, &clustering);
    }

    #[test]
    fn improved_preset_returns_a_valid_partition(spec in problem_spec(10), seed in 0u64..1000) {
        let problem = spec.build();
        let clustering = cluster_nodes(&problem, &ClusterParams::improved().cycles(10).seed(seed)).unwrap();
        assert_valid(&problem, &clustering);
    }

    #[test]
    fn local_search_never_worsens_the_colony(spec in problem_spec(10), seed in 0u64..1000) {
        let problem = spec.build();
        let plain = ClusterParams::paper().cycles(5).seed(seed);
        let without = cluster_nodes(&problem, &plain).unwrap();
        let mut routes: Vec<Vec<usize>> = without.routes.iter().map(|r| r.nodes.clone()).collect();
        let improved = datamule_aco_cluster::improve(&problem, &mut routes);
        let evaluated = datamule_aco_cluster::evaluate_routes(&problem, &routes).unwrap();
        prop_assert!((evaluated.cost - improved).abs() <= 1e-9 * improved.max(1.0));
        prop_assert!(improved <= without.cost * (1.0 + 1e-12));
    }
}

/// 7 sensor nodes, 2 agents, 2 end nodes, mixed priorities and data.
fn small_problem(seed: u64) -> ClusterProblem {
    use rand::Rng;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let points: Vec<[f64; 2]> = (0..11)
        .map(|_| [rng.random_range(0.0..200.0), rng.random_range(0.0..200.0)])
        .collect();
    let sensors = (0..7)
        .map(|i| SensorNode {
            data: rng.random_range(0.0..500_000.0),
            priority: if i < 3 { 1 } else { 2 },
        })
        .collect();
    ClusterProblem::new(
        2,
        sensors,
        2,
        DistanceMatrix::from_points(&points).unwrap(),
        4.0,
        250_000.0,
    )
    .unwrap()
}

#[test]
fn improved_preset_finds_brute_force_optimum_on_7_nodes() {
    for seed in 0..4 {
        let problem = small_problem(seed);
        let optimum = brute_force_optimum(&problem);
        let found = cluster_nodes(&problem, &ClusterParams::improved()).unwrap();
        assert_valid(&problem, &found);
        assert!(
            (found.cost - optimum).abs() <= OPTIMUM_TOLERANCE * optimum,
            "instance {seed}: {} vs optimum {optimum}",
            found.cost
        );
    }
}

/// The colonies alone (no local search) come close to the optimum (best of three seeds); a broken
/// choice rule or pheromone update would not (random valid solutions of these instances are
/// 30–100 % worse).
#[test]
fn colonies_without_local_search_come_within_5_percent_of_the_optimum_on_7_nodes() {
    for seed in 0..4 {
        let problem = small_problem(seed);
        let optimum = brute_force_optimum(&problem);
        for (variant, params) in [
            ClusterParams::paper().cycles(400).candidate_fraction(1.0),
            ClusterParams::paper()
                .cycles(400)
                .candidate_fraction(1.0)
                .team_deposits(false),
            ClusterParams::improved()
                .local_search(LocalSearchMode::Off)
                .cycles(1000),
        ]
        .into_iter()
        .enumerate()
        {
            let best = (0..3)
                .map(|run| {
                    cluster_nodes(&problem, &params.clone().seed(run))
                        .unwrap()
                        .cost
                })
                .fold(f64::INFINITY, f64::min);
            assert!(best >= optimum * (1.0 - OPTIMUM_TOLERANCE));
            assert!(
                best <= optimum * 1.05,
                "instance {seed} variant {variant}: {best} vs optimum {optimum}"
            );
        }
    }
}

/// With the literal 20 % rule, 7 sensor nodes give candidate lists of one node: the ants' first
/// moves are forced and the optimum can be out of reach. The result is still valid and never below
/// the optimum.
#[test]
fn literal_paper_preset_is_valid_and_bounded_by_the_optimum() {
    for seed in 0..4 {
        let problem = small_problem(seed);
        let optimum = brute_force_optimum(&problem);
        let found = cluster_nodes(&problem, &ClusterParams::paper().cycles(200)).unwrap();
        assert_valid(&problem, &found);
        assert!(found.cost >= optimum * (1.0 - OPTIMUM_TOLERANCE));
    }
}

#[test]
fn same_seed_gives_same_result() {
    let problem = small_problem(9);
    for params in [
        ClusterParams::paper().cycles(50),
        ClusterParams::improved().cycles(20),
        ClusterParams::paper()
            .cycles(30)
            .rule(ChoiceRule::Acs)
            .local_search(LocalSearchMode::EveryTeam),
    ] {
        let a = cluster_nodes(&problem, &params.clone().seed(5)).unwrap();
        let b = cluster_nodes(&problem, &params.clone().seed(5)).unwrap();
        assert_eq!(a, b);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let c = cluster_nodes_with_rng(&mut rng, &problem, &params).unwrap();
        assert_eq!(a, c);
    }
}

#[test]
fn urgent_nodes_come_early_when_detour_is_cheap() {
    // One agent on a line: start at 0, sensors at 1 (priority 2) and 1.1 (priority 1), end at 10.
    // Visiting 1.1 first costs 0.2 more length but lowers D. Literal: J(0,1.1,1) = 10.2 +
    // (1.1·1 + 1.2·0.5)/10.2 vs J(0,1,1.1) = 10 + (1·0.5 + 1.1·1)/10. Weighted: 10.2 + 1.7 vs
    // 10 + 1.6. The plain order is cheaper in both, which the colony must find.
    let points = [[0.0, 0.0], [1.0, 0.0], [1.1, 0.0], [10.0, 0.0]];
    let sensors = vec![
        SensorNode {
            data: 0.0,
            priority: 2,
        },
        SensorNode {
            data: 0.0,
            priority: 1,
        },
    ];
    let problem = ClusterProblem::new(
        1,
        sensors,
        1,
        DistanceMatrix::from_points(&points).unwrap(),
        1.0,
        1.0,
    )
    .unwrap();
    let found = cluster_nodes(&problem, &ClusterParams::paper().cycles(30)).unwrap();
    assert_eq!(found.routes[0].nodes, vec![0, 1, 2, 3]);
    assert!((found.cost - (10.0 + 1.6)).abs() < 1e-12);
    let literal = ClusterParams::paper()
        .cycles(30)
        .priority_model(PriorityModel::Literal);
    let found = cluster_nodes(&problem, &literal).unwrap();
    assert_eq!(found.routes[0].nodes, vec![0, 1, 2, 3]);
    assert!((found.cost - (10.0 + 1.6 / 10.0)).abs() < 1e-12);
}
