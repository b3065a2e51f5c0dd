//! The improved preset's timing engine and one improved plan (issue 14): the route timer over
//! the 2-opt neighbourhood of one route (every reversal of the interior, as the local search
//! asks for them, shared prefixes resumed), and one whole improved plan, k = 3 on the embedded
//! scenario.
//!
//! `cargo bench -p datamule-bench --bench timer`. On the loaded 2-core machine compare instruction
//! counts (`perf stat -e instructions:u`) rather than these wall times.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use datamule::PAPER_SCENARIO;
use datamule::aco_dynamic::RouteTimer;
use datamule::plan::improved::cost_matrix;
use datamule::preset::{ImproveParams, improved_alternatives};
use datamule::problem::team_problem;
use datamule::{PlanOptions, Preset, Scenario, plan};

fn paper() -> Scenario {
    Scenario::from_ron_str(PAPER_SCENARIO).expect("the embedded scenario is valid")
}

/// Every 2-opt reversal of one 14-sensor route of the k = 3 team, timed one after another.
fn bench_timer(c: &mut Criterion) {
    let scenario = paper();
    let k = 3;
    let team = team_problem(&scenario, k);
    let alternatives = improved_alternatives(&scenario, scenario.seed(), k, &ImproveParams::new());
    let mut timer = RouteTimer::new(&team, alternatives, 2);
    cost_matrix(&scenario, k, &mut timer, &ImproveParams::new()).expect("matrix");
    // Start 0, sensors k..k + 14, the first end.
    let route: Vec<usize> = std::iter::once(0)
        .chain(k..k + 14)
        .chain(std::iter::once(team.ends().start))
        .collect();
    let last = route.len() - 1;
    let mut group = c.benchmark_group("timer");
    group.bench_function("2-opt neighbourhood of a 14-sensor route", |b| {
        b.iter(|| {
            let mut total = 0.0;
            let mut candidate = route.clone();
            for i in 1..last {
                for j in i + 1..last {
                    candidate.copy_from_slice(&route);
                    candidate[i..=j].reverse();
                    total += timer.cost(&candidate).min(1e9);
                }
            }
            total
        })
    });
    group.finish();
}

/// One improved plan, k = 3 (the whole pipeline: reference, clustering, search, Algorithms
/// 3-5, team separation).
fn bench_improved_plan(c: &mut Criterion) {
    let scenario = paper();
    let options = PlanOptions::new(3)
        .seed(scenario.seed())
        .preset(Preset::Improved);
    let mut group = c.benchmark_group("improved plan");
    group.sample_size(10);
    group.bench_function("k=3 embedded scenario", |b| {
        b.iter(|| plan(&scenario, &options).expect("plans"))
    });
    group.finish();
}

criterion_group!(benches, bench_timer, bench_improved_plan);
criterion_main!(benches);
