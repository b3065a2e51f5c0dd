//! The improved preset (beyond the paper): who calls it: [`crate::plan::plan`] for
//! [`Preset::Improved`]; what it owns, one file a step:
//!
//! 1. [`search`]: the search for teams: Algorithm 2 on an obstacle-aware matrix
//!    ([`search::cost_matrix`]), then local search under the route timer's true time-dependent
//!    cost from three starts (that clustering, Algorithm 2 on the Euclidean matrix, and the
//!    paper preset's plan, whose top-priority time caps the search), iterated in parallel by
//!    `iterated`; it hands on the best distinct teams, the *finalists*.
//! 2. This file: the finalists (and, on fields small enough, the exact optimum's team) planned
//!    and separated in parallel, each route by `route` (the better of Algorithm 5's and the
//!    timer's choice of alternatives); the further finalists only when separation delays the
//!    chosen plan or none is as good as the paper preset's plan (`leaves_room`).
//! 3. `selection`: the never-worse rule: the best finalist at least as good as the paper
//!    preset's plan in full and top-priority time (or full time alone,
//!    [`NeverWorseIn::FullTime`]), else the paper preset's plan.
//!
//! Every number is in [`crate::preset`] ([`crate::preset::ImproveParams`]). Everything is
//! deterministic: seeded colonies, ordered maps, budgets counted in computed stays, never in
//! seconds; parallel work is reduced in a fixed order, so the plan is the same for every
//! thread count.

pub(crate) mod iterated;
pub(crate) mod route;
pub mod search;
pub(crate) mod selection;

use datamule_aco_cluster::evaluate_routes;
use datamule_format::{NeverWorseIn, Preset};
use rayon::prelude::*;

use crate::bounds::exact::{MAX_EXACT_AGENTS, MAX_EXACT_SENSORS, exact_optimum_capped};
use crate::error::PlanError;
use crate::plan::agents::{Planned, PlannedTeam, plan_agents};
use crate::plan::context::PlanContext;
use crate::plan::metrics::{at_most, full_time, priority_time};
use crate::plan::paper::paper_plan;
use crate::plan::progress::Progress;
use crate::plan::work::{check_cluster_work, cluster_work};
use crate::preset::improved_alternatives;
use route::{RouteLegs, plan_route};
use selection::{best_index, best_of, rule};

pub use search::{
    ImprovedClustering, Reference, cost_matrix, improved_clustering, improved_finalists,
};

/// Steps 1-3 of Algorithm 1 with the improved preset, never worse than [`paper_plan`]: the
/// search's finalists planned and separated, chosen by [`best_of`].
pub(crate) fn improved_plan(
    context: &PlanContext<'_>,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Planned, PlanError> {
    let PlanContext {
        scenario,
        k,
        seed,
        n_prime,
        improve,
        ..
    } = context;
    let (k, seed) = (*k, *seed);
    progress(Progress::Clustering);
    let sensors = scenario.sensors().len();
    check_cluster_work(&context.cluster_params(Preset::Improved), *n_prime, sensors)?;
    // The reference: the paper preset's plan, when it is cheap enough.
    let paper_work = cluster_work(&context.cluster_params(Preset::Paper), *n_prime, sensors);
    let paper = (paper_work <= improve.reference_work_limit)
        .then(|| {
            progress(Progress::Reference);
            paper_plan(context, &|_| {}).ok()
        })
        .flatten();
    let reference = paper.as_ref().map(|paper| Reference {
        routes: paper
            .clustering
            .routes
            .iter()
            .map(|r| r.nodes.clone())
            .collect(),
        priority_time: (rule(scenario) == NeverWorseIn::FullAndPriority)
            .then(|| priority_time(scenario, &paper.agents)),
    });
    let mut teams = search::finalists(context, reference.as_ref(), &|permille| {
        progress(Progress::Search { permille })
    })?;
    let cap = reference.as_ref().and_then(|r| r.priority_time);
    // The first finalists, then small fields' exact optimum's team (under the cap), then the
    // rest of the search's teams. On those small fields every finalist costs milliseconds, so
    // all are planned.
    let rest = teams.split_off(improve.finalists.clamp(1, teams.len()));
    let exact = exact_finalist(context, cap);
    let small = exact.is_some();
    teams.extend(exact);
    let first = teams.len();
    teams.extend(rest);
    let first = if small { teams.len() } else { first };
    // Only the search's teams carry the timer's choices, and the first team is one: all index
    // the alternatives of the one route timer.
    let legs = RouteLegs::new(
        improved_alternatives(scenario, seed, k, improve),
        teams[0].alternatives,
    );
    // One finalist planned and separated; only the first reports its sub-paths.
    let silent = |_: Progress| {};
    let plan_one = |index: usize, found: &ImprovedClustering| -> Result<PlannedTeam, PlanError> {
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
        let clustering =
            evaluate_routes(&context.euclidean, &routes).map_err(PlanError::Cluster)?;
        plan_agents(
            context,
            clustering,
            progress,
            context.delays_for_speed,
            |agent, route| {
                let params = context.dynamic_params(Preset::Improved, agent);
                // The route timer's choice of alternatives fits only the route it timed.
                let timed = found.choices[agent]
                    .as_deref()
                    .filter(|_| route == routes[agent].as_slice());
                plan_route(scenario, &context.team, route, &params, timed, &legs, cap)
            },
        )
    };
    // In parallel, collected in order.
    let plan_all = |range: std::ops::Range<usize>| -> Vec<Result<PlannedTeam, PlanError>> {
        teams[range.clone()]
            .par_iter()
            .zip(range)
            .map(|(found, index)| plan_one(index, found))
            .collect()
    };
    let mut planned = plan_all(0..first);
    if first < teams.len() && leaves_room(context, &planned, paper.as_ref()) {
        planned.extend(plan_all(first..teams.len()));
    }
    let planned = planned
        .into_iter()
        .map(|team| team.map(|team| team.planned))
        .collect();
    best_of(scenario, planned, paper)
}

/// The exact optimum's team (under the priority cap, [`exact_optimum_capped`]) as one more
/// finalist, routes in the clustering's node indexing with no timed choices (each route is
/// planned with Algorithm 5), when the field is small enough for the exact optimum (at most
/// [`MAX_EXACT_SENSORS`] sensor nodes and [`MAX_EXACT_AGENTS`] agents); `None` otherwise or
/// when it finds no plan. It is then separated and judged like every finalist, so the improved
/// preset is never worse than the optimum on such fields unless separation or the never-worse
/// rule (top-priority time) says so.
fn exact_finalist(
    context: &PlanContext<'_>,
    priority_cap: Option<f64>,
) -> Option<ImprovedClustering> {
    let (scenario, k) = (context.scenario, context.k);
    let n = scenario.sensors().len();
    if n > MAX_EXACT_SENSORS || k > MAX_EXACT_AGENTS {
        return None;
    }
    let optimum = exact_optimum_capped(scenario, k, priority_cap).ok()?;
    let clustering = evaluate_routes(&context.euclidean, &optimum.team_routes(n)).ok()?;
    Some(ImprovedClustering {
        clustering,
        choices: vec![None; k],
        alternatives: crate::bounds::exact::exact_params(scenario, k).alternatives,
    })
}

/// Whether planning more finalists may win something: the plan [`best_of`] would choose among
/// `planned` finishes later than before its robots were separated, or it is not one of them.
fn leaves_room(
    context: &PlanContext<'_>,
    planned: &[Result<PlannedTeam, PlanError>],
    paper: Option<&Planned>,
) -> bool {
    let chosen = best_index(
        context.scenario,
        planned.iter().map(|separated| {
            separated
                .as_ref()
                .ok()
                .map(|separated| separated.planned.agents.as_slice())
        }),
        paper.map(|paper| paper.agents.as_slice()),
    );
    match chosen.map(|index| &planned[index]) {
        Some(Ok(team)) => !at_most(full_time(&team.planned.agents), team.unseparated),
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{GenerateParams, generate};
    use crate::plan::PlanOptions;
    use crate::preset::ImproveParams;
    use crate::scenario::Scenario;
    use datamule_format::AgentPlan;

    /// The context of planning `k` agents on `scenario` with `seed`.
    fn context(scenario: &Scenario, k: usize, seed: u64) -> PlanContext<'_> {
        PlanContext::new(scenario, &PlanOptions::new(k).seed(seed)).expect("context")
    }

    /// The paper preset's plan of `k` agents.
    fn paper(scenario: &Scenario, k: usize, seed: u64) -> Planned {
        paper_plan(&context(scenario, k, seed), &|_| {}).expect("paper plans")
    }

    /// The improved preset's plan of `k` agents under `params`.
    fn improved(scenario: &Scenario, k: usize, seed: u64, params: &ImproveParams) -> Planned {
        let mut context = context(scenario, k, seed);
        context.improve = *params;
        improved_plan(&context, &|_| {}).expect("improved plans")
    }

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
            let paper = paper(&scenario, 3, seed);
            let params = ImproveParams::new();
            let improved = improved(&scenario, 3, seed, &params);
            assert!(
                selection::dominates(&scenario, &improved.agents, &paper.agents),
                "seed {seed}"
            );
            if improved.agents == paper.agents {
                continue;
            }
            // The selection: a plan that does not dominate the reference gives way to it.
            let swapped = best_of(&scenario, vec![Ok(paper.clone())], Some(improved.clone()));
            assert_eq!(
                swapped.expect("a plan").agents,
                improved.agents,
                "seed {seed}"
            );
            let failed = vec![Err(PlanError::NoAgents)];
            let chosen = best_of(&scenario, failed, Some(paper.clone()));
            assert_eq!(chosen.expect("a plan").agents, paper.agents);
            // Of finalists that both dominate it, the one with the lesser (full, top-priority)
            // time, the earlier on ties.
            let times = |plan: &[AgentPlan]| (full_time(plan), priority_time(&scenario, plan));
            let both = vec![Ok(paper.clone()), Ok(improved.clone())];
            let chosen = best_of(&scenario, both, Some(paper.clone())).expect("a plan");
            let expected = if times(&improved.agents) < times(&paper.agents) {
                &improved.agents
            } else {
                &paper.agents
            };
            assert_eq!(&chosen.agents, expected, "seed {seed}");
        }
    }

    /// More finalists are planned exactly when the chosen plan was delayed by separation or
    /// there is no finalist to choose.
    #[test]
    fn more_finalists_only_when_separation_delays_or_none_qualifies() {
        let scenario = small_scenario(2);
        let plan = paper(&scenario, 3, 2);
        let full = full_time(&plan.agents);
        let context = context(&scenario, 3, 2);
        let separated = |unseparated: f64| PlannedTeam {
            planned: plan.clone(),
            unseparated,
        };
        assert!(!leaves_room(&context, &[Ok(separated(full))], None));
        assert!(!leaves_room(&context, &[Ok(separated(full))], Some(&plan)));
        assert!(leaves_room(&context, &[Ok(separated(full - 1.0))], None));
        assert!(leaves_room(&context, &[Err(PlanError::NoAgents)], None));
        // A reference that the finalist does not match in full time: none qualifies.
        let mut better = plan.clone();
        for agent in &mut better.agents {
            agent.t_full -= 1.0;
        }
        assert!(leaves_room(&context, &[Ok(separated(full))], Some(&better)));
        // The chosen one decides, not the first.
        let delayed = PlannedTeam {
            planned: better.clone(),
            unseparated: full - 2.0,
        };
        assert!(leaves_room(
            &context,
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
        let plan = |params: &ImproveParams| improved(&scenario, k, seed, params);
        let default = plan(&ImproveParams::new());
        let all = plan(&ImproveParams::new().finalists(8));
        assert_eq!(default.agents, all.agents);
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
        let optimum = crate::bounds::exact_optimum(&scenario, k).expect("optimum");
        let paper = paper(&scenario, k, seed);
        let plan = |scenario: &Scenario| improved(scenario, k, seed, &ImproveParams::new());
        let (default, traded) = (plan(&scenario), plan(&full_only));
        let paper_priority = priority_time(&scenario, &paper.agents);
        assert!(priority_time(&scenario, &default.agents) <= paper_priority * (1.0 + 1e-9));
        assert!(full_time(&default.agents) > optimum.full_time * 1.03);
        assert!(full_time(&traded.agents) <= optimum.full_time * 1.01);
        assert!(full_time(&traded.agents) <= full_time(&paper.agents));
        assert!(priority_time(&full_only, &traded.agents) > paper_priority);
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
        let paper = paper(&scenario, 3, 7);
        assert!(selection::dominates(&scenario, &four.agents, &paper.agents));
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
                improved(&scenario, 3, seed, &params)
            };
            let alone = plan(1, 1);
            let more = plan(1, 8);
            assert!(times(&more.agents) <= times(&alone.agents), "seed {seed}");
        }
    }
}
