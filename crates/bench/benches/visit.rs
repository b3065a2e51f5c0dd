//! Sensor visits over a fixed grid of arrival phases and download times.
// `criterion_group!` generates an undocumented function.
#![allow(missing_docs)]

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use datamule_geometry::{DirectedCircle, Rotation};
use datamule_timing::NodeMotion;
use glam::DVec2;

fn bench_visit(c: &mut Criterion) {
    let circle = DirectedCircle::new(DVec2::new(20.0, 30.0), 6.0, Rotation::Clockwise)
        .expect("valid circle");
    let node = NodeMotion::new(circle, 0.7, 4.0).expect("valid node");
    // 1000 visits: arrival angles, times and downloads on a fixed grid.
    let inputs: Vec<(f64, f64, f64, f64)> = (0..1000)
        .map(|i| {
            let i = f64::from(i);
            (i * 0.37, i * 1.3, (i * 0.11) % 20.0, i * 0.53)
        })
        .collect();
    c.bench_function("visit_1000", |b| {
        b.iter(|| {
            inputs
                .iter()
                .filter_map(|&(a, t, download, d)| node.visit(black_box(a), t, download, d).ok())
                .map(|visit| visit.dwell)
                .sum::<f64>()
        })
    });
}

criterion_group!(benches, bench_visit);
criterion_main!(benches);
