//! Criterion benchmarks of Algorithms 3-5 on fixed-seed random fields (200 m square, the
//! paper's robot, rates and data): leg alternatives (tree vs visibility graph) and whole
//! sub-paths (colony vs exact).

#![allow(missing_docs)] // criterion_group! generates an undocumented function.

#[path = "../examples/support/field.rs"]
mod field;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, DynamicParams, Solver, leg_alternatives, plan_sub_path,
};
use field::seeded_case;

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

criterion_group!(benches, alternatives, sub_paths);
criterion_main!(benches);
