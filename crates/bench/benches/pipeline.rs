//! Algorithm 1 end to end on fixed scenarios: the paper's field (k = 2 and 5, both presets) and
//! Example 1; plus validation, the SVG figure and plan JSON of the paper's field.
#![allow(missing_docs)] // criterion_group! generates an undocumented function.

use criterion::{Criterion, criterion_group, criterion_main};
use datamule::PAPER_SCENARIO;
use datamule::{PlanOptions, Preset, Scenario, plan};

fn paper() -> Scenario {
    Scenario::from_ron_str(PAPER_SCENARIO).expect("the embedded scenario is valid")
}

fn bench_plan(c: &mut Criterion) {
    let scenario = paper();
    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    for preset in [Preset::Paper, Preset::Improved] {
        for k in [2, 5] {
            group.bench_function(format!("paper field k={k} {preset}"), |b| {
                b.iter(|| {
                    plan(&scenario, &PlanOptions::new(k).seed(2).preset(preset)).expect("plans")
                })
            });
        }
    }
    let fig1 = Scenario::from_ron_str(include_str!("../../../scenarios/fig1.ron")).expect("valid");
    group.bench_function("fig1 k=1 paper", |b| {
        b.iter(|| plan(&fig1, &PlanOptions::new(1)).expect("plans"))
    });
    group.finish();
}

fn bench_io(c: &mut Criterion) {
    let scenario = paper();
    let planned = plan(&scenario, &PlanOptions::new(3).seed(2)).expect("plans");
    c.bench_function("validate paper field", |b| {
        b.iter(|| Scenario::from_ron_str(PAPER_SCENARIO).expect("valid"))
    });
    c.bench_function("plan json paper field k=3", |b| {
        b.iter(|| planned.to_json_string())
    });
}

criterion_group!(benches, bench_plan, bench_io);
criterion_main!(benches);
