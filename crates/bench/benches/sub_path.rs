//! Criterion benchmarks of Algorithms 3-5 on fixed-seed random fields (200 m square, the
//! paper's robot, rates and data): leg alternatives (tree vs visibility graph) and whole
//! sub-paths (colony vs exact).

#![allow(missing_docs)] // criterion_group! generates an undocumented function.

#[path = "../../aco-dynamic/examples/support/field.rs"]
mod field;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, DynamicParams, SharedHulls, Solver, leg_alternatives,
    plan_sub_path,
};
use datamule_geometry::DirectedCircle;
use field::{seeded_case, seeded_case_in};

fn alternatives(c: &mut Criterion) {
    let mut group = c.benchmark_group("leg_alternatives_dense_field");
    let (problem, hulls) = seeded_case(3, 6, 25);
    let circles = problem.circles();
    for source in [
        AlternativeSource::Tree,
        AlternativeSource::Visibility,
        AlternativeSource::Both,
    ] {
        let params = AlternativeParams::paper().source(source);
        group.bench_with_input(
            BenchmarkId::from_parameter(format!("{source:?}")),
            &params,
            |b, params| {
                b.iter(|| {
                    circles
                        .windows(2)
                        .map(|pair| {
                            leg_alternatives(&pair[0], &pair[1], &hulls, params)
                                .map_or(0, |alts| alts.len())
                        })
                        .sum::<usize>()
                })
            },
        );
    }
    group.finish();
}

fn sub_paths(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan_sub_path");
    group.sample_size(20);
    for (name, stops, obstacles) in [("sparse_5_stops", 5, 10), ("dense_8_stops", 8, 25)] {
        let (problem, hulls) = seeded_case(7, stops, obstacles);
        for (solver_name, params) in [
            ("paper_aco", DynamicParams::paper()),
            ("exact", DynamicParams::new().solver(Solver::Exact)),
            ("auto", DynamicParams::new()),
            (
                "exact_both_sources",
                DynamicParams::new().solver(Solver::Exact).alternatives(
                    AlternativeParams::paper()
                        .max_alternatives(6)
                        .source(AlternativeSource::Both),
                ),
            ),
        ] {
            group.bench_function(BenchmarkId::new(name, solver_name), |b| {
                b.iter(|| plan_sub_path(&problem, &hulls, &params).map(|sub_path| sub_path.t_full))
            });
        }
    }
    group.finish();
}

/// All legs of one 6-stop route (7 legs), tree and visibility graph, on a 25-obstacle field
/// (200 m) and a 100-obstacle field (500 m): divide by 7 for the per-leg time. `Tree` and
/// `Visibility` pass the hull slice (indexed for each call, as before issue #7); the `shared`
/// variants pass one `SharedHulls`, as the facade does (its caches warm after the first
/// iteration).
fn route_legs(c: &mut Criterion) {
    let mut group = c.benchmark_group("route_legs");
    group.sample_size(10);
    for (name, obstacles, field) in [("25_obstacles", 25, 200.0), ("100_obstacles", 100, 500.0)] {
        let (problem, hulls) = seeded_case_in(3, 6, obstacles, field);
        let shared = SharedHulls::new(hulls.clone());
        let circles = problem.circles();
        for source in [AlternativeSource::Tree, AlternativeSource::Visibility] {
            let params = AlternativeParams::paper().source(source);
            let route = |alternatives: &dyn Fn(&DirectedCircle, &DirectedCircle) -> usize| {
                circles
                    .windows(2)
                    .map(|pair| alternatives(&pair[0], &pair[1]))
                    .sum::<usize>()
            };
            group.bench_function(BenchmarkId::new(name, format!("{source:?}")), |b| {
                b.iter(|| {
                    route(&|from, to| {
                        leg_alternatives(from, to, &hulls, &params).map_or(0, |alts| alts.len())
                    })
                })
            });
            group.bench_function(BenchmarkId::new(name, format!("{source:?} shared")), |b| {
                b.iter(|| {
                    route(&|from, to| {
                        leg_alternatives(from, to, &shared, &params).map_or(0, |alts| alts.len())
                    })
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, alternatives, sub_paths, route_legs);
criterion_main!(benches);
