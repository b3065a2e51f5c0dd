//! The exact optimum for small fields (issue 14, part 3): equal to an independent brute force,
//! never above a verified plan of either preset, never below a lower bound.

use datamule::PlanError;
use datamule::aco_dynamic::plan_sub_path;
use datamule::bounds::exact::{
    MAX_EXACT_AGENTS, MAX_EXACT_SENSORS, exact_optimum, exact_optimum_capped, exact_params,
};
use datamule::bounds::lower_bound;
use datamule::bounds::model_bound;
use datamule::generate::{GenerateParams, generate};
use datamule::problem::team_problem;
use datamule::{PlanOptions, Preset, Scenario};
use datamule_verify::verify_plan;

/// A small generated field at the paper's density, with light solver settings.
fn field(nodes: usize, obstacles: usize, agents: usize, seed: u64) -> Scenario {
    let side = 200.0 * (nodes as f64 / 40.0).sqrt();
    let mut model = generate(
        &GenerateParams::new(nodes, obstacles, agents)
            .seed(seed)
            .field_size(side.max(70.0)),
    )
    .expect("the generator places a handful of nodes");
    model.solver.cluster.cycles = Some(40);
    model.solver.dynamic.cycles = Some(8);
    Scenario::from_file_model(model).expect("generated scenarios are valid")
}

/// Every ordering of `items`.
fn permutations(items: &[usize]) -> Vec<Vec<usize>> {
    if items.is_empty() {
        return vec![Vec::new()];
    }
    let mut all = Vec::new();
    for (i, &first) in items.iter().enumerate() {
        let mut rest = items.to_vec();
        rest.remove(i);
        for mut tail in permutations(&rest) {
            tail.insert(0, first);
            all.push(tail);
        }
    }
    all
}

/// The optimum by brute force, written apart from the library's search: every split of the
/// sensors among the agents, every order, every end node, each timed by the exact sub-path
/// solver, no pruning.
fn brute_force(scenario: &Scenario, k: usize) -> f64 {
    let n = scenario.sensors().len();
    let ends = scenario.end_nodes().len();
    let team = team_problem(scenario, k);
    let params = exact_params(scenario, k);
    let time = |agent: usize, order: &[usize], end: usize| {
        let mut route = vec![agent];
        route.extend(order.iter().map(|&i| k + i));
        route.push(k + n + end);
        plan_sub_path(&team.sub_path(&route), team.hulls, &params)
            .map_or(f64::INFINITY, |sub_path| sub_path.t_full)
    };
    let mut best = f64::INFINITY;
    for code in 0..k.pow(n as u32) {
        let owner: Vec<usize> = (0..n).map(|i| code / k.pow(i as u32) % k).collect();
        let mut worst: f64 = 0.0;
        for agent in 0..k {
            let mine: Vec<usize> = (0..n).filter(|&i| owner[i] == agent).collect();
            let fastest = permutations(&mine)
                .iter()
                .flat_map(|order| (0..ends).map(move |end| (order.clone(), end)))
                .map(|(order, end)| time(agent, &order, end))
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(fastest);
        }
        best = best.min(worst);
    }
    best
}

#[test]
fn equals_an_independent_brute_force_on_three_and_four_nodes() {
    for (nodes, obstacles, seed) in [(3, 1, 11), (4, 1, 12), (4, 2, 13)] {
        let scenario = field(nodes, obstacles, 2, seed);
        let optimum = exact_optimum(&scenario, 2).expect("small enough");
        let brute = brute_force(&scenario, 2);
        assert!(
            (optimum.full_time - brute).abs() <= 1e-9 * brute,
            "seed {seed}: {} against brute force {brute}",
            optimum.full_time
        );
        // The routes it reports attain it and cover every sensor once.
        let worst = optimum.routes.iter().map(|r| r.t_full).fold(0.0, f64::max);
        assert_eq!(worst, optimum.full_time);
        let mut covered: Vec<usize> = optimum
            .routes
            .iter()
            .flat_map(|r| r.sensors.clone())
            .collect();
        covered.sort_unstable();
        assert_eq!(covered, (0..nodes).collect::<Vec<_>>());
    }
}

#[test]
fn never_above_a_verified_plan_and_never_below_a_bound() {
    let cases = [(5, 1, 2, 21), (6, 2, 3, 22), (6, 1, 2, 23), (7, 2, 3, 24)];
    for (case, (nodes, obstacles, k, seed)) in cases.into_iter().enumerate() {
        let mut scenario = field(nodes, obstacles, k, seed);
        if case % 2 == 1 {
            // Start nodes that hold data, some phase ahead of their robots (issue 12, part 3).
            let mut model = scenario.model().clone();
            for (index, start) in model.agents.iter_mut().enumerate() {
                start.data = 300_000.0 * (index + 1) as f64;
                start.initial_angle = Some(start.circle.angle + 0.9 * (index + 1) as f64);
            }
            scenario = Scenario::from_file_model(model).expect("valid");
        }
        let optimum = exact_optimum(&scenario, k).expect("small enough");
        // The optimum's model has no delays for speed (docs/exact.md): the improved preset
        // is compared without them.
        for preset in [Preset::Paper, Preset::Improved] {
            let options = PlanOptions::new(k)
                .seed(seed)
                .preset(preset)
                .delays_for_speed(false);
            let plan = datamule::plan(&scenario, &options).expect("plans");
            let report = verify_plan(scenario.model(), &plan);
            assert!(report.is_viable(), "{preset:?} seed {seed}: {report}");
            assert!(
                optimum.full_time <= plan.metrics.full_time + 1e-6,
                "{preset:?} seed {seed}: optimum {} above the plan's {}",
                optimum.full_time,
                plan.metrics.full_time
            );
        }
        let plain = lower_bound(&scenario, k).expect("bound");
        let model = model_bound(&scenario, k).expect("bound");
        for bound in [plain.value, plain.assignment, model.value] {
            assert!(
                bound <= optimum.full_time + 1e-6,
                "seed {seed}: bound {bound} above the optimum {}",
                optimum.full_time
            );
        }
    }
}

#[test]
fn fields_beyond_the_limits_are_typed_errors() {
    let nine = field(MAX_EXACT_SENSORS + 1, 0, 2, 31);
    assert!(matches!(
        exact_optimum(&nine, 2),
        Err(PlanError::TooLargeForExact {
            sensors: 9,
            k: 2,
            ..
        })
    ));
    let four = field(5, 0, MAX_EXACT_AGENTS + 1, 32);
    assert!(matches!(
        exact_optimum(&four, 4),
        Err(PlanError::TooLargeForExact {
            sensors: 5,
            k: 4,
            ..
        })
    ));
    assert!(matches!(exact_optimum(&four, 0), Err(PlanError::NoAgents)));
}

#[test]
fn the_capped_optimum_meets_its_cap_and_the_improved_preset_reaches_it() {
    // The improved preset's never-worse rule caps the top-priority time at the paper preset's;
    // on fields this small it plans the capped optimum's team among its finalists.
    // Fields 8 and 20 of the exact-gap benchmark (docs/benchmarks.md), where the search
    // alone stays 10 % and 8 % above the capped optimum, and two lighter ones.
    let benchmark = |seed: u64, nodes: usize, obstacles: usize| {
        let side = 200.0 * (nodes as f64 / 40.0).sqrt();
        generate(
            &GenerateParams::new(nodes, obstacles, 2)
                .seed(seed)
                .field_size(side),
        )
        .expect("generated")
    };
    let cases = [
        (benchmark(108, 8, 3), 2, 108),
        (benchmark(120, 8, 3), 2, 120),
        (field(6, 1, 2, 31).model().clone(), 2, 31),
        (field(7, 2, 3, 32).model().clone(), 3, 32),
    ];
    for (mut model, k, seed) in cases {
        model.robot.min_separation = 0.0;
        let scenario = Scenario::from_file_model(model).expect("valid");
        let paper = datamule::plan(&scenario, &PlanOptions::new(k).seed(seed)).expect("plans");
        let cap = paper.metrics.priority_time;
        let free = exact_optimum(&scenario, k).expect("small enough");
        let capped =
            exact_optimum_capped(&scenario, k, Some(cap)).expect("the paper plan meets it");
        assert!(capped.full_time >= free.full_time - 1e-9, "seed {seed}");
        assert!(
            capped.full_time <= paper.metrics.full_time + 1e-6,
            "seed {seed}"
        );
        let options = PlanOptions::new(k)
            .seed(seed)
            .preset(Preset::Improved)
            .delays_for_speed(false);
        let improved = datamule::plan(&scenario, &options).expect("plans");
        assert!(verify_plan(scenario.model(), &improved).is_viable());
        assert!(improved.metrics.priority_time <= cap + 1e-9, "seed {seed}");
        assert!(
            improved.metrics.full_time <= capped.full_time + 1e-6,
            "seed {seed}: improved {} above the capped optimum {}",
            improved.metrics.full_time,
            capped.full_time
        );
    }
}
