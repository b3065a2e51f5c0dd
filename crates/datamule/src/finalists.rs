//! The improved preset's plan: the search's finalists planned with Algorithms 3-5, separated,
//! and chosen by the never-worse rule ([`best_of`]).
//!
//! The first [`ImproveParams::finalists`] teams (and, on small fields, the exact optimum's
//! team) are planned in parallel. The rest of the search's teams, up to
//! [`ImproveParams::finalists_when_delayed`], are planned too only when those first ones leave
//! something to win: when the robots' separation delays the chosen plan's finish, or when none
//! is as good as the paper preset's plan; and always on fields small enough for the exact
//! optimum, where each costs milliseconds. Where separation costs nothing, the search's order is
//! the plans' order and a later team rarely wins; where it delays, a team the search ranked
//! lower is often the better separated plan.

use datamule_aco_cluster::{Clustering, evaluate_routes};
use datamule_format::{NeverWorseIn, Preset};
use rayon::prelude::*;

use crate::agents::{Separated, check_cluster_work, cluster_work, paper_plan, plan_agents};
use crate::error::PlanError;
use crate::improve::{ImproveParams, ImprovedClustering, Reference, RouteLegs};
use crate::params::{cluster_params, dynamic_params};
use crate::problem::{check_counts, cluster_problem, team_problem};
use crate::progress::Progress;
use crate::scenario::Scenario;
use crate::selection::{Planned, best_index, best_of, full_time, priority_time, rule};

/// Steps 1-3 of Algorithm 1 with the improved preset, never worse than [`paper_plan`]: the
/// search's finalists planned and separated, chosen by [`best_of`].
pub(crate) fn improved_plan(
    scenario: &Scenario,
    k: usize,
    seed: u64,
    improve: &ImproveParams,
    delays_for_speed: bool,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Planned, PlanError> {
    check_counts(scenario, k)?;
    progress(Progress::Clustering);
    let n_prime = k + scenario.sensors().len() + scenario.end_nodes().len();
    let params = cluster_params(scenario.solver(), Preset::Improved, seed);
    check_cluster_work(&params, n_prime, scenario.sensors().len())?;
    // The reference: the paper preset's plan, when it is cheap enough.
    let paper_params = cluster_params(scenario.solver(), Preset::Paper, seed);
    let paper = (cluster_work(&paper_params, n_prime, scenario.sensors().len())
        <= improve.reference_work_limit)
        .then(|| {
            progress(Progress::Reference);
            paper_plan(scenario, k, seed, &|_| {}).ok()
        })
        .flatten();
    let reference = paper.as_ref().map(|(clustering, agents)| Reference {
        routes: clustering.routes.iter().map(|r| r.nodes.clone()).collect(),
        priority_time: (rule(scenario) == NeverWorseIn::FullAndPriority)
            .then(|| priority_time(scenario, agents)),
    });
    let mut teams = crate::improve::improved_finalists(
        scenario,
        k,
        seed,
        improve,
        reference.as_ref(),
        &|permille| progress(Progress::Search { permille }),
    )?;
    let cap = reference.as_ref().and_then(|r| r.priority_time);
    // The first finalists, then small fields' exact optimum's team (under the cap), then the
    // rest of the search's teams. On those small fields every finalist costs milliseconds, so
    // all are planned.
    let rest = teams.split_off(improve.finalists.clamp(1, teams.len()));
    let exact = crate::exact::exact_finalist(scenario, k, cap);
    let small = exact.is_some();
    teams.extend(exact);
    let first = teams.len();
    teams.extend(rest);
    let first = if small { teams.len() } else { first };
    let team = team_problem(scenario, k);
    // Only the search's teams carry the timer's choices, and the first team is one: all index
    // the alternatives of the one route timer.
    let legs = RouteLegs::new(
        &dynamic_params(scenario, Preset::Improved, seed, n_prime).alternatives,
        crate::improve::uses_visibility(scenario, improve),
        teams[0].alternatives,
    );
    // One finalist planned and separated; only the first reports its sub-paths.
    let silent = |_: Progress| {};
    let plan_one = |index: usize, found: &ImprovedClustering| -> Result<Separated, PlanError> {
        let progress: &(dyn Fn(Progress) + Sync) = if index == 0 { progress } else { &silent };
        // The improved routes carry the route timer's estimate (`t_full · v`) and cost in
        // seconds; the plan records Algorithm 2's Euclidean estimate and `J` for them, as the
        // paper preset does, so `estimated_time` and `cluster_cost` mean the same under both
        // presets.
        let routes: Vec<Vec<usize>> = found
            .clustering
            .routes
            .iter()
            .map(|r| r.nodes.clone())
            .collect();
        let clustering = euclidean_clustering(scenario, k, &routes)?;
        plan_agents(
            scenario,
            clustering,
            progress,
            delays_for_speed,
            |agent, route| {
                let params = dynamic_params(
                    scenario,
                    Preset::Improved,
                    seed.wrapping_add(1 + agent as u64),
                    n_prime,
                );
                // The route timer's choice of alternatives fits only the route it timed.
                let timed = found.choices[agent]
                    .as_deref()
                    .filter(|_| route == routes[agent].as_slice());
                crate::improve::plan_route(scenario, &team, route, &params, timed, &legs, cap)
            },
        )
    };
    // In parallel, collected in order.
    let plan_all = |range: std::ops::Range<usize>| -> Vec<Result<Separated, PlanError>> {
        teams[range.clone()]
            .par_iter()
            .zip(range)
            .map(|(found, index)| plan_one(index, found))
            .collect()
    };
    let mut planned = plan_all(0..first);
    if first < teams.len() && leaves_room(scenario, &planned, paper.as_ref()) {
        planned.extend(plan_all(first..teams.len()));
    }
    let planned = planned
        .into_iter()
        .map(|separated| separated.map(|separated| separated.planned))
        .collect();
    best_of(scenario, planned, paper)
}

/// Whether planning more finalists may win something: the plan [`best_of`] would choose among
/// `planned` finishes later than before its robots were separated, or it is not one of them.
fn leaves_room(
    scenario: &Scenario,
    planned: &[Result<Separated, PlanError>],
    paper: Option<&Planned>,
) -> bool {
    let chosen = best_index(
        scenario,
        planned.iter().map(|separated| {
            separated
                .as_ref()
                .ok()
                .map(|separated| separated.planned.1.as_slice())
        }),
        paper.map(|paper| paper.1.as_slice()),
    );
    match chosen.map(|index| &planned[index]) {
        Some(Ok(separated)) => {
            full_time(&separated.planned.1) > separated.unseparated * (1.0 + 1e-9)
        }
        _ => true,
    }
}

/// Algorithm 2's Euclidean lengths `L_s`, priority terms and `J` (Eqs. 10-11) of `routes`.
fn euclidean_clustering(
    scenario: &Scenario,
    k: usize,
    routes: &[Vec<usize>],
) -> Result<Clustering, PlanError> {
    let problem = cluster_problem(scenario, k)?;
    evaluate_routes(&problem, routes).map_err(PlanError::Cluster)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{GenerateParams, generate};
    use datamule_format::AgentPlan;

    fn small_scenario(seed: u64) -> Scenario {
        let mut file = generate(&GenerateParams::new(10, 4, 3).seed(seed).field_size(150.0))
            .expect("generated");
        file.solver.cluster.cycles = Some(20);
        file.solver.dynamic.cycles = Some(5);
        Scenario::from_file_model(file).expect("valid")
    }

    #[test]
    fn improved_is_never_worse_than_paper_in_full_or_top_priority_time() {
        for seed in 0..6 {
            let scenario = small_scenario(seed);
            let paper = paper_plan(&scenario, 3, seed, &|_| {}).expect("paper plans");
            let params = crate::improve::ImproveParams::new();
            let improved =
                improved_plan(&scenario, 3, seed, &params, true, &|_| {}).expect("improved plans");
            assert!(
                crate::selection::dominates(&scenario, &improved.1, &paper.1),
                "seed {seed}"
            );
            if improved.1 == paper.1 {
                continue;
            }
            // The selection: a plan that does not dominate the reference gives way to it.
            let swapped = best_of(&scenario, vec![Ok(paper.clone())], Some(improved.clone()));
            assert_eq!(swapped.expect("a plan").1, improved.1, "seed {seed}");
            let failed = vec![Err(PlanError::NoAgents)];
            let chosen = best_of(&scenario, failed, Some(paper.clone()));
            assert_eq!(chosen.expect("a plan").1, paper.1);
            // Of finalists that both dominate it, the one with the lesser (full, top-priority)
            // time, the earlier on ties.
            let times = |plan: &[AgentPlan]| (full_time(plan), priority_time(&scenario, plan));
            let both = vec![Ok(paper.clone()), Ok(improved.clone())];
            let chosen = best_of(&scenario, both, Some(paper.clone())).expect("a plan");
            let expected = if times(&improved.1) < times(&paper.1) {
                &improved.1
            } else {
                &paper.1
            };
            assert_eq!(&chosen.1, expected, "seed {seed}");
        }
    }

    /// More finalists are planned exactly when the chosen plan was delayed by separation or
    /// there is no finalist to choose.
    #[test]
    fn more_finalists_only_when_separation_delays_or_none_qualifies() {
        let scenario = small_scenario(2);
        let plan = paper_plan(&scenario, 3, 2, &|_| {}).expect("paper plans");
        let full = full_time(&plan.1);
        let separated = |unseparated: f64| Separated {
            planned: plan.clone(),
            unseparated,
        };
        assert!(!leaves_room(&scenario, &[Ok(separated(full))], None));
        assert!(!leaves_room(&scenario, &[Ok(separated(full))], Some(&plan)));
        assert!(leaves_room(&scenario, &[Ok(separated(full - 1.0))], None));
        assert!(leaves_room(&scenario, &[Err(PlanError::NoAgents)], None));
        // A reference that the finalist does not match in full time: none qualifies.
        let mut better = plan.clone();
        for agent in &mut better.1 {
            agent.t_full -= 1.0;
        }
        assert!(leaves_room(
            &scenario,
            &[Ok(separated(full))],
            Some(&better)
        ));
        // The chosen one decides, not the first.
        let delayed = Separated {
            planned: better.clone(),
            unseparated: full - 2.0,
        };
        assert!(leaves_room(
            &scenario,
            &[Ok(separated(full)), Ok(delayed)],
            None
        ));
    }

    /// Field `field` of the exact-gap benchmark (`examples/exact_gap.rs`): the scenario, its
    /// `k` and seed.
    fn exact_gap_field(field: usize) -> (datamule_format::ScenarioFile, usize, u64) {
        let (n, obstacles, k) = (6 + field % 3, 1 + field % 3, 2 + field % 2);
        let seed = 100 + field as u64;
        let side = 200.0 * (n as f64 / 40.0).sqrt();
        let params = GenerateParams::new(n, obstacles, k)
            .seed(seed)
            .field_size(side);
        (generate(&params).expect("generated"), k, seed)
    }

    /// On a field small enough for the exact optimum every finalist is planned: the plan is
    /// the one of 8 finalists always planned. (On this field, the exact-gap benchmark's field
    /// 15, the first two alone give a longer plan.)
    #[test]
    fn small_fields_plan_every_finalist() {
        let (model, k, seed) = exact_gap_field(15);
        let scenario = Scenario::from_file_model(model).expect("valid");
        let plan = |params: &ImproveParams| {
            improved_plan(&scenario, k, seed, params, true, &|_| {}).expect("plans")
        };
        let default = plan(&ImproveParams::new());
        let all = plan(&ImproveParams::new().finalists(8));
        assert_eq!(default.1, all.1);
    }

    /// Field 1 of the exact-gap benchmark: the optimum reads the top-priority nodes later than
    /// the paper preset's plan. The default rule keeps them as early and so stays above every
    /// plan that does not; under `full_time` the plan comes within 1 % of the optimum.
    #[test]
    fn the_full_time_rule_trades_top_priority_time_for_the_optimum() {
        let (model, k, seed) = exact_gap_field(1);
        let mut full_only = model.clone();
        full_only.solver.never_worse_in = Some(NeverWorseIn::FullTime);
        let scenario = Scenario::from_file_model(model).expect("valid");
        let full_only = Scenario::from_file_model(full_only).expect("valid");
        let optimum = crate::exact::exact_optimum(&scenario, k).expect("optimum");
        let paper = paper_plan(&scenario, k, seed, &|_| {}).expect("paper plans");
        let plan = |scenario: &Scenario| {
            let params = ImproveParams::new();
            improved_plan(scenario, k, seed, &params, true, &|_| {}).expect("plans")
        };
        let (default, traded) = (plan(&scenario), plan(&full_only));
        let paper_priority = priority_time(&scenario, &paper.1);
        assert!(priority_time(&scenario, &default.1) <= paper_priority * (1.0 + 1e-9));
        assert!(full_time(&default.1) > optimum.full_time * 1.03);
        assert!(full_time(&traded.1) <= optimum.full_time * 1.01);
        assert!(full_time(&traded.1) <= full_time(&paper.1));
        assert!(priority_time(&full_only, &traded.1) > paper_priority);
    }

    /// The scenario's `solver.effort` reaches the search: on this field four times the rounds
    /// find a shorter plan (more effort usually helps, not always: the longer search takes
    /// another path), and the plan still is never worse than the paper preset's.
    #[test]
    fn more_effort_searches_longer() {
        let model =
            generate(&GenerateParams::new(14, 4, 5).seed(7).field_size(120.0)).expect("generated");
        let mut more = model.clone();
        more.solver.effort = Some(4);
        let plan = |model: &datamule_format::ScenarioFile| {
            let scenario = Scenario::from_file_model(model.clone()).expect("valid");
            let options = crate::PlanOptions::new(3).seed(7).preset(Preset::Improved);
            crate::plan(&scenario, &options).expect("plans")
        };
        let (once, four) = (plan(&model), plan(&more));
        assert!(
            four.metrics.full_time < once.metrics.full_time - 1.0,
            "{} against {}",
            four.metrics.full_time,
            once.metrics.full_time
        );
        let scenario = Scenario::from_file_model(model).expect("valid");
        let paper = paper_plan(&scenario, 3, 7, &|_| {}).expect("paper plans");
        assert!(crate::selection::dominates(
            &scenario,
            &four.agents,
            &paper.1
        ));
    }

    /// Planning the search's further teams never gives a worse plan, and with one finalist
    /// and no further ones the plan is the first team's.
    #[test]
    fn further_finalists_never_worsen_the_plan() {
        for seed in [1, 4] {
            let scenario = small_scenario(seed);
            let times = |plan: &[AgentPlan]| (full_time(plan), priority_time(&scenario, plan));
            let plan = |finalists: usize, when_delayed: usize| {
                let mut params = ImproveParams::new().finalists(finalists);
                params.finalists_when_delayed = when_delayed;
                improved_plan(&scenario, 3, seed, &params, true, &|_| {}).expect("plans")
            };
            let alone = plan(1, 1);
            let more = plan(1, 8);
            assert!(times(&more.1) <= times(&alone.1), "seed {seed}");
        }
    }
}
