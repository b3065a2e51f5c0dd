//! Hand-worked loop cases on a 4 m circle at 4 m/s: one radian per second, a loop every 2π s.

use datamule_geometry::{DirectedCircle, Rotation};
use datamule_timing::NodeMotion;
use glam::DVec2;
use std::f64::consts::{PI, TAU};

const TOLERANCE: f64 = 1e-12;

fn node(rotation: Rotation) -> NodeMotion {
    let circle = DirectedCircle::new(DVec2::new(10.0, -5.0), 4.0, rotation).expect("valid circle");
    NodeMotion::new(circle, 0.0, 4.0).expect("valid node")
}

/// Visits `node` arriving at angle 0 at t = 10 s and leaving at `departure`; checks the loop
/// count, the dwell and the signed sweep worked out by hand.
fn check(
    rotation: Rotation,
    departure: f64,
    download_time: f64,
    loops: u32,
    dwell: f64,
    sweep: f64,
) {
    let visit = node(rotation)
        .visit(0.0, 10.0, download_time, departure)
        .expect("valid visit");
    assert_eq!(visit.loops, loops, "download {download_time}");
    assert!(
        (visit.dwell - dwell).abs() < TOLERANCE,
        "dwell {}",
        visit.dwell
    );
    assert!((visit.departure_time - (10.0 + dwell)).abs() < TOLERANCE);
    assert!(
        (visit.sweep - sweep).abs() < TOLERANCE,
        "sweep {}",
        visit.sweep
    );
}

#[test]
fn quarter_turn_counter_clockwise() {
    let ccw = Rotation::CounterClockwise;
    // The direct travel is π/2 ≈ 1.571 s.
    check(ccw, PI / 2.0, 0.0, 0, PI / 2.0, PI / 2.0);
    check(ccw, PI / 2.0, 1.5, 0, PI / 2.0, PI / 2.0);
    // 2 s > π/2 s: one extra loop, 2.5π ≈ 7.854 s.
    check(ccw, PI / 2.0, 2.0, 1, 2.5 * PI, 2.5 * PI);
    // 8 s > 2.5π s: two extra loops, 4.5π ≈ 14.137 s.
    check(ccw, PI / 2.0, 8.0, 2, 4.5 * PI, 4.5 * PI);
}

#[test]
fn quarter_turn_clockwise_is_three_quarters_of_travel() {
    let cw = Rotation::Clockwise;
    // Clockwise from 0 to π/2 travels 3π/2 ≈ 4.712 s, with a negative sweep.
    check(cw, PI / 2.0, 2.0, 0, 1.5 * PI, -1.5 * PI);
    check(cw, PI / 2.0, 5.0, 1, 3.5 * PI, -3.5 * PI);
}

#[test]
fn exact_tie_adds_no_spurious_loop() {
    let ccw = Rotation::CounterClockwise;
    // The download lasts exactly as long as the direct travel plus one loop.
    check(ccw, PI / 2.0, PI / 2.0 + TAU, 1, 2.5 * PI, 2.5 * PI);
    check(ccw, PI / 2.0, PI / 2.0, 0, PI / 2.0, PI / 2.0);
    // A rounding error in the caller's arithmetic (a few ulps too long) is absorbed.
    check(
        ccw,
        PI / 2.0,
        (PI / 2.0) * (1.0 + 1e-15),
        0,
        PI / 2.0,
        PI / 2.0,
    );
    // A genuinely longer download (a microsecond) is not.
    check(ccw, PI / 2.0, PI / 2.0 + 1e-6, 1, 2.5 * PI, 2.5 * PI);
}

#[test]
fn loops_scale_with_the_period() {
    // R = 8 m at 4 m/s: half a radian per second, a loop every 4π s.
    let circle =
        DirectedCircle::new(DVec2::ZERO, 8.0, Rotation::CounterClockwise).expect("valid circle");
    let node = NodeMotion::new(circle, 1.0, 4.0).expect("valid node");
    assert_eq!(node.period(), 4.0 * PI);
    // Half a turn takes 2π s; a 20 s download needs ceil((20 - 2π) / 4π) = 2 extra loops.
    let visit = node.visit(0.0, 0.0, 20.0, PI).expect("valid visit");
    assert_eq!(visit.loops, 2);
    assert!((visit.dwell - 10.0 * PI).abs() < TOLERANCE);
    assert!((visit.length() - 40.0 * PI).abs() < 1e-11);
}
