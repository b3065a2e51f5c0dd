//! Criterion benches of the geometry kernels: directed tangents, safety hull construction, and
//! the `enters` test for lines and arcs (fixed inputs, no randomness).
// `criterion_group!` generates an undocumented function.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use datamule_geometry::{
    Arc, DirectedCircle, Line, Rotation, Segment, safety_hull, tangent_circle_hull,
    tangent_directed,
};
use glam::DVec2;

fn octagon(centre: DVec2, radius: f64) -> Vec<DVec2> {
    (0..8)
        .map(|k| centre + radius * DVec2::from_angle(k as f64 * std::f64::consts::TAU / 8.0 + 0.1))
        .collect()
}

fn bench_tangents(c: &mut Criterion) {
    let a = DirectedCircle {
        center: DVec2::new(0.0, 0.0),
        radius: 5.0,
        rotation: Rotation::CounterClockwise,
    };
    let b = DirectedCircle {
        center: DVec2::new(40.0, 15.0),
        radius: 8.0,
        rotation: Rotation::Clockwise,
    };
    c.bench_function("tangent_directed", |bench| {
        bench.iter(|| tangent_directed(black_box(&a), black_box(&b)))
    });
    let hull = safety_hull(&octagon(DVec2::new(60.0, 0.0), 10.0), 4.0, 3.0).expect("valid hull");
    c.bench_function("tangent_circle_hull (8 corners)", |bench| {
        bench.iter(|| tangent_circle_hull(black_box(&a), black_box(&hull), Rotation::Clockwise))
    });
}

fn bench_hulls(c: &mut Criterion) {
    let obstacle = octagon(DVec2::new(10.0, -5.0), 12.0);
    c.bench_function("safety_hull (8 points, d_safe > r_min)", |bench| {
        bench.iter(|| safety_hull(black_box(&obstacle), 5.0, 3.0))
    });
    c.bench_function("safety_hull (8 points, d_safe < r_min)", |bench| {
        bench.iter(|| safety_hull(black_box(&obstacle), 1.0, 3.0))
    });
}

fn bench_enters(c: &mut Criterion) {
    let hull = safety_hull(&octagon(DVec2::ZERO, 10.0), 4.0, 3.0).expect("valid hull");
    let missing_line = Segment::Line(Line {
        from: DVec2::new(-50.0, 30.0),
        to: DVec2::new(50.0, 25.0),
    });
    let cutting_line = Segment::Line(Line {
        from: DVec2::new(-50.0, 3.0),
        to: DVec2::new(50.0, -2.0),
    });
    let missing_arc = Segment::Arc(Arc {
        center: DVec2::new(0.0, 60.0),
        radius: 20.0,
        start_angle: -2.5,
        sweep: 2.0,
    });
    let cutting_arc = Segment::Arc(Arc {
        center: DVec2::new(0.0, 25.0),
        radius: 20.0,
        start_angle: -2.5,
        sweep: 2.0,
    });
    // Inside the bounding disc but outside the hull: the exact test runs.
    let near_line = Segment::Line(Line {
        from: DVec2::new(-50.0, 15.5),
        to: DVec2::new(50.0, 15.5),
    });
    let near_arc = Segment::Arc(Arc {
        center: DVec2::new(0.0, 35.5),
        radius: 20.0,
        start_angle: -2.5,
        sweep: 2.0,
    });
    for (name, piece) in [
        ("enters line (far miss)", missing_line),
        ("enters line (near miss)", near_line),
        ("enters line (cut)", cutting_line),
        ("enters arc (far miss)", missing_arc),
        ("enters arc (near miss)", near_arc),
        ("enters arc (cut)", cutting_arc),
    ] {
        c.bench_function(name, |bench| bench.iter(|| hull.enters(black_box(&piece))));
    }
}

criterion_group!(benches, bench_tangents, bench_hulls, bench_enters);
criterion_main!(benches);
