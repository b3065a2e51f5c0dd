//! 1000 runs of the embedded scenario's k = 3 paper plan (40 nodes) with a start delay of up to
//! 1 s and ±1 % speed error, per policy. Target (issue 29): under 2 s on one core, release.
//!
//! `cargo bench -p datamule-bench --bench simulate`

#![allow(missing_docs)] // criterion_group! generates an undocumented function.

use criterion::{Criterion, criterion_group, criterion_main};
use datamule_simulate::{Policy, SimulationParams, simulate};

fn bench(c: &mut Criterion) {
    let scenario = datamule::Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("valid");
    let plan = datamule::plan(
        &scenario,
        &datamule::PlanOptions::new(3).seed(scenario.seed()),
    )
    .expect("plans");
    let mut group = c.benchmark_group("simulate_1000_runs_k3");
    group.sample_size(10);
    for policy in [Policy::Open, Policy::Reactive, Policy::Resync] {
        let params = SimulationParams::new(1000)
            .start_delay(1.0)
            .speed_error(0.01)
            .policy(policy)
            .seed(1);
        group.bench_function(policy.name(), |b| {
            b.iter(|| simulate(&plan, &params).expect("simulates"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
