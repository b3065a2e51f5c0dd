//! Zone lookup and contact time over a fixed sweep of distances.
// `criterion_group!` generates an undocumented function.
#![allow(missing_docs)]

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use datamule_transmission::{PAPER_NODE_DATA, RateModel};

fn bench_rate(c: &mut Criterion) {
    let model = RateModel::paper(4.0).expect("valid model");
    // 1000 distances from 0 to 17 m (the last few beyond zone 7).
    let distances: Vec<f64> = (0..1000).map(|i| f64::from(i) * 0.017).collect();
    c.bench_function("rate_1000_distances", |b| {
        b.iter(|| {
            distances
                .iter()
                .map(|&d| model.rate(black_box(d)).unwrap_or(0.0))
                .sum::<f64>()
        })
    });
    c.bench_function("contact_time_1000_distances", |b| {
        b.iter(|| {
            distances
                .iter()
                .filter_map(|&d| model.contact_time(PAPER_NODE_DATA, black_box(d)).ok())
                .sum::<f64>()
        })
    });
}

criterion_group!(benches, bench_rate);
criterion_main!(benches);
