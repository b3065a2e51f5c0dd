//! Zero-length and full-circle edge cases.

use datamule_geometry::{DirectedCircle, Rotation};
use datamule_timing::{ANGLE_TOLERANCE, NodeMotion, VisitKind};
use glam::DVec2;
use std::f64::consts::{PI, TAU};

fn node(rotation: Rotation) -> NodeMotion {
    let circle = DirectedCircle::new(DVec2::new(-3.0, 7.0), 5.0, rotation).expect("valid circle");
    NodeMotion::new(circle, 2.0, 2.5).expect("valid node")
}

#[test]
fn same_point_without_download_is_instant() {
    for rotation in [Rotation::CounterClockwise, Rotation::Clockwise] {
        let visit = node(rotation).visit(1.0, 3.0, 0.0, 1.0).expect("valid");
        assert_eq!(visit.kind, VisitKind::Sensor);
        assert_eq!((visit.loops, visit.dwell, visit.sweep), (0, 0.0, 0.0));
        assert_eq!(visit.departure_time, 3.0);
        assert_eq!(visit.arc().length(), 0.0);
        // Equal up to a multiple of 2π counts as the same point.
        let wrapped = node(rotation)
            .visit(1.0, 3.0, 0.0, 1.0 + TAU)
            .expect("valid");
        assert_eq!((wrapped.loops, wrapped.dwell), (0, 0.0));
    }
}

#[test]
fn departure_a_hair_behind_arrival_is_not_a_loop() {
    let ccw = node(Rotation::CounterClockwise);
    let visit = ccw
        .visit(1.0, 0.0, 0.0, 1.0 - 0.1 * ANGLE_TOLERANCE)
        .expect("valid");
    assert_eq!((visit.loops, visit.dwell), (0, 0.0));
    // Further behind than the tolerance, the robot must drive (almost) a whole turn.
    let visit = ccw.visit(1.0, 0.0, 0.0, 1.0 - 1e-6).expect("valid");
    assert_eq!(visit.loops, 0);
    assert!((visit.dwell - (TAU - 1e-6) / ccw.angular_speed()).abs() < 1e-9);
}

#[test]
fn same_point_with_download_takes_whole_loops() {
    let node = node(Rotation::Clockwise);
    let period = node.period(); // 2π · 5 / 2.5 = 4π s
    assert!((period - 4.0 * PI).abs() < 1e-12);
    // Exactly one period of download: exactly one loop.
    let one = node.visit(0.5, 0.0, period, 0.5).expect("valid");
    assert_eq!(one.loops, 1);
    assert_eq!(one.dwell, period);
    assert!((one.sweep + TAU).abs() < 1e-12);
    // A bit more than one period: two loops.
    let two = node.visit(0.5, 0.0, period + 1e-3, 0.5).expect("valid");
    assert_eq!(two.loops, 2);
    assert!((two.dwell - 2.0 * period).abs() < 1e-12);
    // A bit less: one.
    let short = node.visit(0.5, 0.0, 0.5 * period, 0.5).expect("valid");
    assert_eq!((short.loops, short.dwell), (1, period));
}

#[test]
fn start_circle_at_the_departure_point_is_instant() {
    let start = node(Rotation::CounterClockwise)
        .start(4.0, 4.0)
        .expect("valid");
    assert_eq!(start.kind, VisitKind::Start);
    assert_eq!(
        (start.loops, start.dwell, start.departure_time),
        (0, 0.0, 0.0)
    );
    assert_eq!(start.download_time, 0.0);
}

#[test]
fn end_circle_with_nothing_to_upload_ends_on_arrival() {
    let finish = node(Rotation::Clockwise)
        .finish(2.0, 30.0, 0.0)
        .expect("valid");
    assert_eq!(finish.kind, VisitKind::End);
    assert_eq!((finish.loops, finish.dwell, finish.sweep), (0, 0.0, 0.0));
    assert_eq!(finish.departure_time, 30.0);
    assert_eq!(finish.departure_angle, 2.0);
}

#[test]
fn end_circle_upload_of_exactly_one_loop_ends_where_it_started() {
    let node = node(Rotation::Clockwise);
    let finish = node.finish(2.0, 0.0, node.period()).expect("valid");
    assert_eq!(finish.loops, 1);
    assert!((finish.sweep + TAU).abs() < 1e-12);
    let end = node.circle().point_at(finish.departure_angle);
    assert!((end - node.circle().point_at(2.0)).length() < 1e-9);
}

#[test]
fn angles_are_reported_in_zero_to_two_pi() {
    let visit = node(Rotation::CounterClockwise)
        .visit(-1.0, 0.0, 0.0, 9.0)
        .expect("valid");
    assert!((visit.arrival_angle - (TAU - 1.0)).abs() < 1e-12);
    assert!((visit.departure_angle - (9.0 - TAU)).abs() < 1e-12);
    // Counter-clockwise from 2π - 1 to 9 - 2π is 10 - 2π ≈ 3.717 rad.
    assert!((visit.sweep - (10.0 - TAU)).abs() < 1e-12);
}

#[test]
fn serde_round_trip_validates() {
    let node = node(Rotation::Clockwise);
    let json = serde_json::to_string(&node).expect("serializes");
    let back: NodeMotion = serde_json::from_str(&json).expect("deserializes");
    assert_eq!(back, node);
    let bad = json.replace("\"speed\":2.5", "\"speed\":-2.5");
    assert_ne!(bad, json);
    assert!(serde_json::from_str::<NodeMotion>(&bad).is_err());
}
