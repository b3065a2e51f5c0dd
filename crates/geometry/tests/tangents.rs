//! Direction-correct tangents of two directed circles: properties and degenerate cases.

use datamule_geometry::{
    DirectedCircle, Rotation, TangentError, angle_difference, tangent_directed,
};
use glam::DVec2;
use proptest::prelude::*;

use crate::generators::{directed_circle, rotation};

const FIELD: f64 = 100.0;
/// Absolute tolerance for coordinates of size `FIELD`.
const EPS: f64 = 1e-9 * FIELD;

/// Checks every contract of a tangent from `a` to `b`.
fn check_tangent(a: &DirectedCircle, b: &DirectedCircle) {
    let tangent = tangent_directed(a, b).unwrap();
    let line = tangent.line;
    // End points on both circles, at the reported angles.
    assert!((line.from.distance(a.center) - a.radius).abs() < EPS);
    assert!((line.to.distance(b.center) - b.radius).abs() < EPS);
    assert!(line.from.distance(a.point_at(tangent.depart_angle)) < EPS);
    assert!(line.to.distance(b.point_at(tangent.arrive_angle)) < EPS);
    if line.length() > 1e-6 {
        let direction = (line.to - line.from) / line.length();
        // Orthogonal to both radii.
        assert!(direction.dot((line.from - a.center) / a.radius).abs() < 1e-9);
        assert!(direction.dot((line.to - b.center) / b.radius).abs() < 1e-9);
        // The direction of travel equals both circles' headings at the tangent points.
        let heading = direction.y.atan2(direction.x);
        assert!(angle_difference(heading, a.heading_at(tangent.depart_angle)).abs() < 1e-9);
        assert!(angle_difference(heading, b.heading_at(tangent.arrive_angle)).abs() < 1e-9);
    } else {
        // A zero-length tangent: both circles head the same way at the touching point.
        let ha = a.heading_at(tangent.depart_angle);
        let hb = b.heading_at(tangent.arrive_angle);
        assert!(angle_difference(ha, hb).abs() < 1e-6);
    }
}

proptest! {
    #![proptest_config(datamule_testkit::proptest_config(256))]

    #[test]
    fn tangent_exists_exactly_when_geometry_allows_and_is_direction_correct(
        a in directed_circle(FIELD, 0.5..30.0),
        b in directed_circle(FIELD, 0.5..30.0),
        rotation_a in rotation(),
        rotation_b in rotation(),
    ) {
        let a = DirectedCircle { rotation: rotation_a, ..a };
        let b = DirectedCircle { rotation: rotation_b, ..b };
        let distance = a.center.distance(b.center);
        let limit = if rotation_a == rotation_b { (a.radius - b.radius).abs() } else { a.radius + b.radius };
        // Stay clear of the touching boundary, where either answer is right.
        prop_assume!((distance - limit).abs() > 1e-6);
        match tangent_directed(&a, &b) {
            Ok(_) => {
                prop_assert!(distance > limit);
                check_tangent(&a, &b);
            }
            Err(TangentError::Containment { .. }) => {
                prop_assert!(rotation_a == rotation_b && distance < limit);
            }
            Err(TangentError::Overlap { .. }) => {
                prop_assert!(rotation_a != rotation_b && distance < limit);
            }
            Err(TangentError::Concentric { .. }) => prop_assert!(distance < 1e-9),
            Err(error @ TangentError::TooFar { .. }) => {
                prop_assert!(false, "field-sized circles are never too far: {}", error);
            }
        }
    }
}

fn circle(x: f64, y: f64, radius: f64, rotation: Rotation) -> DirectedCircle {
    DirectedCircle::new(DVec2::new(x, y), radius, rotation).unwrap()
}

use Rotation::{Clockwise as Cw, CounterClockwise as Ccw};

#[test]
fn externally_touching_circles_give_a_zero_length_crossing_tangent() {
    let a = circle(0.0, 0.0, 2.0, Ccw);
    let b = circle(5.0, 0.0, 3.0, Cw);
    let tangent = tangent_directed(&a, &b).unwrap();
    assert!(tangent.line.length() < 1e-9);
    assert!(tangent.line.from.distance(DVec2::new(2.0, 0.0)) < 1e-12);
    check_tangent(&a, &b);
    // The same pair in equal rotations has a proper outer tangent.
    check_tangent(&a, &DirectedCircle { rotation: Ccw, ..b });
}

#[test]
fn internally_touching_circles_give_a_zero_length_outer_tangent() {
    let big = circle(0.0, 0.0, 5.0, Cw);
    let small = circle(3.0, 0.0, 2.0, Cw);
    let tangent = tangent_directed(&big, &small).unwrap();
    assert!(tangent.line.length() < 1e-9);
    assert!(tangent.line.to.distance(DVec2::new(5.0, 0.0)) < 1e-12);
    assert!(matches!(
        tangent_directed(
            &big,
            &DirectedCircle {
                rotation: Ccw,
                ..small
            }
        ),
        Err(TangentError::Overlap { .. })
    ));
}

#[test]
fn equal_circles_have_parallel_outer_tangents_offset_by_the_radius() {
    let a = circle(0.0, 0.0, 2.0, Cw);
    let b = circle(10.0, 0.0, 2.0, Cw);
    let tangent = tangent_directed(&a, &b).unwrap();
    // Clockwise side by side: along the top, y = 2.
    assert!(tangent.line.from.distance(DVec2::new(0.0, 2.0)) < 1e-12);
    assert!(tangent.line.to.distance(DVec2::new(10.0, 2.0)) < 1e-12);
    assert!((tangent.line.length() - 10.0).abs() < 1e-12);
}

#[test]
fn concentric_circles_have_no_tangent() {
    let a = circle(1.0, 1.0, 2.0, Ccw);
    for (radius, rotation) in [(2.0, Ccw), (3.0, Ccw), (3.0, Cw)] {
        assert!(matches!(
            tangent_directed(&a, &circle(1.0, 1.0, radius, rotation)),
            Err(TangentError::Concentric { .. })
        ));
    }
}

#[test]
fn contained_circle_has_no_outer_tangent_and_overlapping_no_crossing_one() {
    let big = circle(0.0, 0.0, 10.0, Ccw);
    assert!(matches!(
        tangent_directed(&big, &circle(1.0, 0.0, 2.0, Ccw)),
        Err(TangentError::Containment { .. })
    ));
    assert!(matches!(
        tangent_directed(&big, &circle(12.0, 0.0, 3.0, Cw)),
        Err(TangentError::Overlap { .. })
    ));
}

#[test]
fn huge_coordinates_are_too_far_not_concentric() {
    // Regression (issue #7): |c|² overflows beyond about 1e154, and the concentric test used to
    // scale its tolerance by the infinite length, reporting distinct circles as concentric.
    for (from, to) in [
        ((1e300, 1e300), (1.5e300, 1e300)),
        ((-1e308, 0.0), (1e308, 0.0)),
        ((10.0, 10.0), (5e299, 5e299)),
        ((1e200, -1e200), (1e200 + 1e190, -1e200)),
    ] {
        let a = circle(from.0, from.1, 4.0, Ccw);
        let b = circle(to.0, to.1, 4.0, Ccw);
        let largest = [from.0, from.1, to.0, to.1]
            .iter()
            .fold(0.0_f64, |m, c| m.max(c.abs()));
        assert_eq!(
            tangent_directed(&a, &b),
            Err(TangentError::TooFar { largest }),
            "{from:?} → {to:?}"
        );
    }
    // Up to 1e150 the squares stay finite: the tangent is computed as usual (side by side
    // along +x, counter-clockwise: the robot leaves from the bottom, polar angle −π/2).
    let a = circle(1e150, 1e150, 4.0, Ccw);
    let b = circle(2e150, 1e150, 4.0, Ccw);
    let tangent = tangent_directed(&a, &b).expect("finite squares");
    assert!((tangent.depart_angle + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert!(tangent.line.to.x > tangent.line.from.x);
    // Coincident huge centres are still concentric.
    let huge = circle(1e150, 1e150, 4.0, Ccw);
    assert!(matches!(
        tangent_directed(&huge, &circle(1e150, 1e150, 6.0, Ccw)),
        Err(TangentError::Concentric { .. })
    ));
}
