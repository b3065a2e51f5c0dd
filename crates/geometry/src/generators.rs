//! proptest strategies for geometry inputs: rotations, points, directed circles, obstacles,
//! lines, arcs and hull margins (enable the `generators` feature to use them from other crates).
//!
//! Every strategy takes the half size of the square field it draws from, so callers can scale
//! tolerances with it. Obstacle strategies include the degenerate shapes (one point, repeated
//! points, collinear points).

use std::f64::consts::PI;
use std::ops::Range;

use datamule_geometry::{Arc, DirectedCircle, Line, Rotation, Segment};
use glam::DVec2;
use proptest::prelude::*;

/// Either rotation, equally likely.
pub fn rotation() -> impl Strategy<Value = Rotation> {
    prop_oneof![Just(Rotation::CounterClockwise), Just(Rotation::Clockwise)]
}

/// A point of the square `[-half_size, half_size]²`.
pub fn point(half_size: f64) -> impl Strategy<Value = DVec2> {
    (-half_size..half_size, -half_size..half_size).prop_map(|(x, y)| DVec2::new(x, y))
}

/// A directed circle with its centre in the field and a radius drawn from `radius`.
pub fn directed_circle(
    half_size: f64,
    radius: Range<f64>,
) -> impl Strategy<Value = DirectedCircle> {
    (point(half_size), radius, rotation()).prop_map(|(center, radius, rotation)| DirectedCircle {
        center,
        radius,
        rotation,
    })
}

/// An obstacle: 1 to `max_points` points within `spread` of a centre in the field, sometimes
/// collinear, sometimes with repeated points, sometimes all within `1e-6 · spread`.
pub fn obstacle(
    half_size: f64,
    spread: f64,
    max_points: usize,
) -> impl Strategy<Value = Vec<DVec2>> {
    let max_points = max_points.max(1);
    let scattered = (
        point(half_size),
        prop::collection::vec(point(spread), 1..=max_points),
    )
        .prop_map(|(centre, offsets)| offsets.into_iter().map(|o| centre + o).collect::<Vec<_>>());
    let collinear = (
        point(half_size),
        -PI..PI,
        prop::collection::vec(-spread..spread, 2..=max_points.max(2)),
    )
        .prop_map(|(centre, angle, ts)| {
            let axis = DVec2::from_angle(angle);
            ts.into_iter()
                .map(|t| centre + t * axis)
                .collect::<Vec<_>>()
        });
    let repeated = (point(half_size), point(spread), 1..4usize).prop_map(|(centre, offset, n)| {
        let mut points = vec![centre; n];
        points.push(centre + offset);
        points
    });
    // Nearly degenerate: all points within a micrometre-scale patch.
    let tiny = (
        point(half_size),
        prop::collection::vec(point(1e-6 * spread), 1..=max_points),
    )
        .prop_map(|(centre, offsets)| offsets.into_iter().map(|o| centre + o).collect::<Vec<_>>());
    prop_oneof![6 => scattered, 2 => collinear, 1 => repeated, 1 => tiny]
}

/// `(d_safe, r_min)`: a safety distance in `[0, 8)` and a turning radius in `[0.5, 6)`, so both
/// `d_safe < r_min` and `d_safe ≥ r_min` occur.
pub fn hull_margins() -> impl Strategy<Value = (f64, f64)> {
    (0.0..8.0, 0.5..6.0)
}

/// A straight segment with both ends in the field.
pub fn line(half_size: f64) -> impl Strategy<Value = Line> {
    (point(half_size), point(half_size)).prop_map(|(from, to)| Line { from, to })
}

/// An arc with its centre in the field, radius in `radius`, any start angle and a sweep of up to
/// ±8 radians (more than a full turn included).
pub fn arc(half_size: f64, radius: Range<f64>) -> impl Strategy<Value = Arc> {
    (point(half_size), radius, -PI..PI, -8.0..8.0).prop_map(
        |(center, radius, start_angle, sweep)| Arc {
            center,
            radius,
            start_angle,
            sweep,
        },
    )
}

/// A line or an arc.
pub fn segment(half_size: f64) -> impl Strategy<Value = Segment> {
    prop_oneof![
        line(half_size).prop_map(Segment::Line),
        arc(half_size, 0.5..half_size).prop_map(Segment::Arc),
    ]
}
