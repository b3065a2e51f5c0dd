//! Bad input gives typed errors, never a panic.

use datamule_geometry::{DirectedCircle, Rotation};
use datamule_timing::{NodeMotion, TimingError};
use glam::DVec2;

fn node() -> NodeMotion {
    let circle =
        DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::CounterClockwise).expect("valid circle");
    NodeMotion::new(circle, 0.0, 4.0).expect("valid node")
}

const NOT_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

#[test]
fn rejects_bad_circles() {
    for radius in [0.0, -1.0, f64::NAN] {
        // Public fields let a caller build an invalid circle without `DirectedCircle::new`.
        let circle = DirectedCircle {
            center: DVec2::ZERO,
            radius,
            rotation: Rotation::Clockwise,
        };
        assert!(matches!(
            NodeMotion::new(circle, 0.0, 1.0),
            Err(TimingError::InvalidCircle(_))
        ));
    }
    let circle = DirectedCircle {
        center: DVec2::new(f64::NAN, 0.0),
        radius: 1.0,
        rotation: Rotation::Clockwise,
    };
    assert!(matches!(
        NodeMotion::new(circle, 0.0, 1.0),
        Err(TimingError::InvalidCircle(_))
    ));
}

#[test]
fn rejects_bad_speeds_and_angles() {
    let circle = *node().circle();
    for speed in [0.0, -4.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            NodeMotion::new(circle, 0.0, speed),
            Err(TimingError::InvalidSpeed { .. })
        ));
    }
    for angle in NOT_FINITE {
        assert!(matches!(
            NodeMotion::new(circle, angle, 4.0),
            Err(TimingError::NotFinite { .. })
        ));
    }
}

#[test]
fn rejects_non_finite_times_and_angles() {
    let node = node();
    for bad in NOT_FINITE {
        assert!(matches!(
            node.angle_at(bad),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.position_at(bad),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.phase(bad, 0.0),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.phase_distance(0.0, bad),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.visit(bad, 0.0, 1.0, 0.0),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.visit(0.0, bad, 1.0, 0.0),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.visit(0.0, 0.0, 1.0, bad),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.start(bad, 0.0),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.start(0.0, bad),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.finish(bad, 0.0, 1.0),
            Err(TimingError::NotFinite { .. })
        ));
        assert!(matches!(
            node.finish(0.0, bad, 1.0),
            Err(TimingError::NotFinite { .. })
        ));
    }
}

#[test]
fn rejects_bad_durations() {
    let node = node();
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            node.visit(0.0, 0.0, bad, 1.0),
            Err(TimingError::InvalidDuration {
                what: "download time",
                ..
            })
        ));
        assert!(matches!(
            node.finish(0.0, 0.0, bad),
            Err(TimingError::InvalidDuration {
                what: "upload time",
                ..
            })
        ));
    }
}

#[test]
fn rejects_uncountable_loops() {
    let node = node();
    assert!(matches!(
        node.visit(0.0, 0.0, 1e300, 1.0),
        Err(TimingError::TooManyLoops { .. })
    ));
    assert!(matches!(
        node.finish(0.0, 0.0, 1e300),
        Err(TimingError::TooManyLoops { .. })
    ));
}

#[test]
fn overflowing_angles_are_errors() {
    // A millimetre circle at 1000 km/s turns 10^9 rad/s: at t = 10^300 s the angle overflows.
    let circle = DirectedCircle::new(DVec2::ZERO, 1e-3, Rotation::Clockwise).expect("valid circle");
    let node = NodeMotion::new(circle, 0.0, 1e6).expect("valid node");
    assert!(matches!(
        node.angle_at(1e300),
        Err(TimingError::NotFinite {
            what: "node angle",
            ..
        })
    ));
    assert!(matches!(
        node.visit(0.0, 1e300, 0.0, 0.0),
        Err(TimingError::NotFinite {
            what: "node angle",
            ..
        })
    ));
}

#[test]
fn rejects_degenerate_motion() {
    let circle =
        DirectedCircle::new(DVec2::ZERO, 1e-300, Rotation::Clockwise).expect("valid circle");
    assert!(matches!(
        NodeMotion::new(circle, 0.0, 1e10),
        Err(TimingError::DegenerateMotion { .. })
    ));
}

#[test]
fn robot_position_only_during_the_visit() {
    let visit = node().visit(0.0, 10.0, 1.0, 2.0).expect("valid");
    assert!(visit.robot_position_at(10.0).is_ok());
    assert!(visit.robot_position_at(visit.departure_time).is_ok());
    assert!(matches!(
        visit.robot_position_at(9.0),
        Err(TimingError::OutsideVisit { .. })
    ));
    assert!(matches!(
        visit.robot_position_at(f64::NAN),
        Err(TimingError::NotFinite { .. })
    ));
}

#[test]
fn assumption_1_bounds() {
    let node = node(); // R = 4 m
    assert_eq!(node.check_assumption_1(4.0), Ok(()));
    assert_eq!(node.check_assumption_1(2.0), Ok(()));
    assert_eq!(
        node.check_assumption_1(1.9),
        Err(TimingError::RadiusOutsideAssumption1 {
            radius: 4.0,
            r_min: 1.9
        })
    );
    assert!(matches!(
        node.check_assumption_1(4.1),
        Err(TimingError::RadiusOutsideAssumption1 { .. })
    ));
    assert!(matches!(
        node.check_assumption_1(f64::NAN),
        Err(TimingError::InvalidMinTurningRadius { .. })
    ));
}

#[test]
fn messages_are_lowercase() {
    let message = TimingError::InvalidSpeed { speed: -1.0 }.to_string();
    assert_eq!(message, "speed must be finite and positive (m/s), got -1");
}
