//! The outputs `datamule plan` writes besides the plan JSON: `cargo bench -p datamule-bench --bench outputs`.

#![allow(missing_docs)] // criterion_group! generates an undocumented function.

use criterion::{Criterion, criterion_group, criterion_main};
use datamule::{PAPER_SCENARIO, PlanOptions, Scenario, plan};

fn bench_outputs(c: &mut Criterion) {
    let scenario = Scenario::from_ron_str(PAPER_SCENARIO).expect("the embedded scenario is valid");
    let planned = plan(&scenario, &PlanOptions::new(3).seed(2)).expect("plans");
    c.bench_function("svg paper field k=3", |b| {
        b.iter(|| datamule_cli::svg::plan_svg(&scenario, &planned))
    });
    c.bench_function("html paper field k=3", |b| {
        b.iter(|| datamule_cli::animation::plan_html(&scenario, &planned))
    });
}

criterion_group!(benches, bench_outputs);
criterion_main!(benches);
