//! Each stage of Algorithm 1 on its own, the paper scenario for k = 2..5 in one go (the speed
//! target: under 1 s in total with the paper parameters), generated fields of 100 and 200
//! nodes, and the lower bound.
//!
//! `cargo bench -p datamule-bench --bench stages` (add `-- <filter>` to run one group).
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use datamule::PAPER_SCENARIO;
use datamule::aco_dynamic::RouteTimer;
use datamule::bounds::lower::lower_bound;
use datamule::generate::{GenerateParams, generate};
use datamule::plan::improved::cost_matrix;
use datamule::preset::{ImproveParams, improved_alternatives};
use datamule::preset::{cluster_params, dynamic_params};
use datamule::problem::cluster_problem;
use datamule::problem::team_problem;
use datamule::{PlanOptions, Preset, Scenario, plan};
use datamule_aco_cluster::cluster_nodes;
use datamule_aco_dynamic::{AlternativeParams, leg_alternatives, plan_sub_path};

fn paper() -> Scenario {
    Scenario::from_ron_str(PAPER_SCENARIO).expect("the embedded scenario is valid")
}

fn generated(nodes: usize, obstacles: usize, agents: usize) -> Scenario {
    let field = 200.0 * (nodes as f64 / 40.0).sqrt();
    let model = generate(
        &GenerateParams::new(nodes, obstacles, agents)
            .seed(1)
            .field_size(field),
    )
    .expect("the generator fills a field of the paper's density");
    Scenario::from_file_model(model).expect("generated scenarios are valid")
}

/// The whole paper run: k = 2, 3, 4, 5 with the paper parameters.
fn bench_paper_run(c: &mut Criterion) {
    let scenario = paper();
    let seed = scenario.seed();
    let mut group = c.benchmark_group("paper run");
    group.sample_size(10);
    for preset in [Preset::Paper, Preset::Improved] {
        group.bench_function(format!("k=2..5 {preset:?}"), |b| {
            b.iter(|| {
                for k in 2..=5 {
                    plan(&scenario, &PlanOptions::new(k).seed(seed).preset(preset)).expect("plans");
                }
            })
        });
    }
    // As `datamule plan` runs it: the four agent counts in parallel (rayon).
    group.bench_function("k=2..5 Paper, parallel k", |b| {
        b.iter(|| {
            use rayon::prelude::*;
            (2..=5usize)
                .into_par_iter()
                .map(|k| plan(&scenario, &PlanOptions::new(k).seed(seed)).expect("plans"))
                .collect::<Vec<_>>()
        })
    });
    group.finish();
}

/// Stages on the paper scenario, k = 3.
fn bench_stages(c: &mut Criterion) {
    let scenario = paper();
    let seed = scenario.seed();
    let k = 3;
    let mut group = c.benchmark_group("stages");
    group.sample_size(10);
    group.bench_function("validate (hulls)", |b| {
        b.iter(|| Scenario::from_ron_str(PAPER_SCENARIO).expect("valid"))
    });
    let problem = cluster_problem(&scenario, k).expect("problem");
    let params = cluster_params(scenario.solver(), Preset::Paper, seed);
    group.bench_function("algorithm 2 (paper)", |b| {
        b.iter(|| cluster_nodes(&problem, &params).expect("clusters"))
    });
    let clustering = cluster_nodes(&problem, &params).expect("clusters");
    let route = clustering.routes[0].nodes.clone();
    let team = team_problem(&scenario, k);
    let sub_problem = team.sub_path(&route);
    let n_prime = problem.n_nodes();
    for preset in [Preset::Paper, Preset::Improved] {
        let dynamic = dynamic_params(&scenario, preset, seed, n_prime);
        group.bench_function(format!("algorithms 3-5, one agent ({preset:?})"), |b| {
            b.iter(|| plan_sub_path(&sub_problem, scenario.hulls(), &dynamic).expect("plans"))
        });
    }
    let circles = sub_problem.circles();
    for (name, alternatives) in [
        ("tree", AlternativeParams::paper()),
        (
            "both",
            improved_alternatives(&scenario, seed, k, &ImproveParams::new()),
        ),
    ] {
        group.bench_function(format!("leg alternatives, whole route ({name})"), |b| {
            b.iter(|| {
                for pair in circles.windows(2) {
                    let _ = leg_alternatives(&pair[0], &pair[1], scenario.hulls(), &alternatives);
                }
            })
        });
    }
    let alternatives = improved_alternatives(&scenario, seed, k, &ImproveParams::new());
    group.bench_function("improved: obstacle-aware matrix", |b| {
        b.iter(|| {
            let mut timer = RouteTimer::new(&team, alternatives, 2);
            cost_matrix(&scenario, k, &mut timer, &ImproveParams::new()).expect("matrix")
        })
    });
    let mut timer = RouteTimer::new(&team, alternatives, 2);
    timer.time(&route);
    group.bench_function("improved: time one route (cached legs)", |b| {
        b.iter(|| timer.time(&route))
    });
    group.bench_function("lower bound", |b| {
        b.iter(|| lower_bound(&scenario, k).expect("bound"))
    });
    group.finish();
}

/// Generated fields of 100 and 200 nodes (50 obstacles, k = 5).
fn bench_generated(c: &mut Criterion) {
    let mut group = c.benchmark_group("generated");
    group.sample_size(10);
    for nodes in [100, 200] {
        let scenario = generated(nodes, 50, 5);
        for preset in [Preset::Paper, Preset::Improved] {
            if preset == Preset::Paper && nodes > 100 {
                continue; // about 15 s per plan: see examples/scale.rs for the numbers
            }
            group.bench_with_input(
                BenchmarkId::new(format!("plan k=5 {preset:?}"), nodes),
                &scenario,
                |b, scenario| {
                    b.iter(|| plan(scenario, &PlanOptions::new(5).seed(1).preset(preset)))
                },
            );
        }
        group.bench_with_input(
            BenchmarkId::new("lower bound k=5", nodes),
            &scenario,
            |b, scenario| b.iter(|| lower_bound(scenario, 5).expect("bound")),
        );
    }
    group.finish();
}

criterion_group!(benches, bench_paper_run, bench_stages, bench_generated);
criterion_main!(benches);
