//! Unit tests of the improved clustering: every sensor once, the same result for every thread
//! count, the search's finalists, and bad agent counts.

use super::*;
use crate::generate::{GenerateParams, generate};
use crate::plan::improved::route::{RouteLegs, plan_route};
use crate::preset::dynamic_params;
use crate::problem::team_problem;

fn scenario(nodes: usize, obstacles: usize, agents: usize, seed: u64) -> Scenario {
    let mut model = generate(
        &GenerateParams::new(nodes, obstacles, agents)
            .seed(seed)
            .field_size(150.0),
    )
    .expect("generated");
    model.solver.cluster.cycles = Some(30);
    model.solver.dynamic.cycles = Some(5);
    Scenario::from_file_model(model).expect("valid")
}

#[test]
fn improved_clustering_covers_every_sensor_once() {
    for seed in 0..4 {
        let scenario = scenario(9, 2, 3, seed);
        let improved =
            improved_clustering(&scenario, 3, seed, &ImproveParams::new(), None).expect("plans");
        let clustering = &improved.clustering;
        let mut seen: Vec<usize> = clustering
            .routes
            .iter()
            .flat_map(|r| r.nodes[1..r.nodes.len() - 1].iter().copied())
            .collect();
        seen.sort_unstable();
        assert_eq!(seen, (3..12).collect::<Vec<_>>());
        for (agent, route) in clustering.routes.iter().enumerate() {
            assert_eq!(route.nodes[0], agent);
            assert_eq!(*route.nodes.last().expect("non-empty"), 12);
            // The estimate is the timer's time of the route: the planned route is no slower.
            let params = dynamic_params(&scenario, Preset::Improved, seed, 13);
            let choice = improved.choices[agent].as_deref();
            assert!(choice.is_some(), "timed");
            let legs = RouteLegs::new(params.alternatives, improved.alternatives);
            let team = team_problem(&scenario, 3);
            let planned = plan_route(&scenario, &team, &route.nodes, &params, choice, &legs, None)
                .expect("plans");
            let estimate = route.length / scenario.robot().speed;
            assert!(
                planned.t_full <= estimate + 1e-6,
                "{} > {estimate}",
                planned.t_full
            );
        }
    }
}

#[test]
fn one_and_two_threads_give_identical_plans() {
    use crate::{PlanOptions, plan};
    for seed in [3, 11] {
        let scenario = scenario(12, 3, 3, seed);
        let options = PlanOptions::new(3).seed(seed).preset(Preset::Improved);
        let in_pool = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool")
                .install(|| plan(&scenario, &options).expect("plans"))
                .to_json_string()
        };
        assert_eq!(in_pool(1), in_pool(2), "seed {seed}");
    }
}

#[test]
fn parallel_searches_give_the_same_clustering_as_one_thread() {
    let scenario = scenario(12, 3, 3, 5);
    let params = ImproveParams::new().max_stays(200_000);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool")
            .install(|| improved_clustering(&scenario, 3, 5, &params, None).expect("plans"))
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn finalists_are_distinct_teams_best_first() {
    let scenario = scenario(12, 3, 3, 7);
    let mut params = ImproveParams::new().max_stays(300_000).finalists(2);
    params.finalists_when_delayed = 3;
    let alone = improved_finalists(&scenario, 3, 7, &params, None, &|_| {}).expect("plans");
    assert_eq!(alone.len(), 1, "without a reference, the best team only");
    // A reference that caps nothing: the search's key is the plain route costs.
    let reference = Reference {
        routes: alone[0]
            .clustering
            .routes
            .iter()
            .map(|r| r.nodes.clone())
            .collect(),
        priority_time: None,
    };
    let finalists =
        improved_finalists(&scenario, 3, 7, &params, Some(&reference), &|_| {}).expect("plans");
    assert!((2..=3).contains(&finalists.len()), "{}", finalists.len());
    let teams: Vec<Vec<&[usize]>> = finalists
        .iter()
        .map(|f| {
            f.clustering
                .routes
                .iter()
                .map(|r| r.nodes.as_slice())
                .collect()
        })
        .collect();
    for (i, team) in teams.iter().enumerate() {
        assert!(!teams[i + 1..].contains(team), "team {i} repeated");
    }
    // The search's key starts with the largest route cost.
    assert!(
        finalists
            .windows(2)
            .all(|w| w[0].clustering.cost <= w[1].clustering.cost),
        "not best first"
    );
    // The perturbation rounds only ever hand on better teams: without them the best team is
    // no better.
    let unperturbed = params.perturbations(0);
    let first =
        improved_clustering(&scenario, 3, 7, &unperturbed, Some(&reference)).expect("plans");
    assert!(
        finalists[0].clustering.cost <= first.clustering.cost + 1e-9,
        "{} > {}",
        finalists[0].clustering.cost,
        first.clustering.cost
    );
}

#[test]
fn bad_agent_counts_are_errors() {
    let scenario = scenario(3, 0, 2, 1);
    let params = ImproveParams::new();
    assert!(matches!(
        improved_clustering(&scenario, 0, 0, &params, None),
        Err(PlanError::NoAgents)
    ));
    assert!(matches!(
        improved_clustering(&scenario, 3, 0, &params, None),
        Err(PlanError::NotEnoughStarts { .. })
    ));
}
