//! `enters`, `penetration`, `clearance_to_obstacle` and `aabb` against dense sampling.

use datamule_geometry::{Arc, Line, SafetyHull, Segment, TOUCH_TOLERANCE, safety_hull};
use glam::DVec2;
use proptest::prelude::*;

use crate::generators::{hull_margins, obstacle, segment};
use crate::oracle::{signed_distance_hull, signed_distance_polygon};

const FIELD: f64 = 60.0;
const N_SAMPLES: usize = 4000;

/// The deepest sampled point of the piece inside the hull, and the sampling step.
fn sampled_depth(hull: &SafetyHull, piece: &Segment) -> (f64, f64) {
    let length = piece.length();
    let depth = (0..=N_SAMPLES)
        .map(|k| {
            let p = piece.pose_at(length * k as f64 / N_SAMPLES as f64).position;
            -signed_distance_hull(p, &hull.corners, hull.corner_radius)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    (depth, length / N_SAMPLES as f64)
}

proptest! {
    #![proptest_config(datamule_testkit::proptest_config(256))]

    #[test]
    fn enters_and_penetration_agree_with_dense_sampling(
        points in obstacle(20.0, 15.0, 6),
        (d_safe, r_min) in hull_margins(),
        piece in segment(FIELD),
    ) {
        let hull = safety_hull(&points, d_safe, r_min).unwrap();
        let penetration = hull.penetration(&piece);
        let (sampled, step) = sampled_depth(&hull, &piece);
        // The exact maximum is at least every sample, and within half a step of the best one
        // (signed distance is 1-Lipschitz along the arc length).
        prop_assert!(penetration >= sampled.max(0.0) - 1e-9, "{} < sampled {}", penetration, sampled);
        prop_assert!(penetration <= sampled.max(0.0) + step / 2.0 + 1e-9, "{} > sampled {} (step {})", penetration, sampled, step);
        prop_assert_eq!(hull.enters(&piece), penetration > hull.touch_tolerance());
        if sampled > TOUCH_TOLERANCE {
            prop_assert!(hull.enters(&piece));
        }
        if sampled + step / 2.0 < hull.touch_tolerance() {
            prop_assert!(!hull.enters(&piece));
        }
    }

    #[test]
    fn clearance_agrees_with_dense_sampling(
        points in obstacle(20.0, 15.0, 6),
        (d_safe, r_min) in hull_margins(),
        piece in segment(FIELD),
    ) {
        let hull = safety_hull(&points, d_safe, r_min).unwrap();
        let clearance = hull.clearance_to_obstacle(&piece);
        let length = piece.length();
        let sampled = (0..=N_SAMPLES)
            .map(|k| {
                let p = piece.pose_at(length * k as f64 / N_SAMPLES as f64).position;
                signed_distance_polygon(p, &hull.obstacle).max(0.0)
            })
            .fold(f64::INFINITY, f64::min);
        let step = length / N_SAMPLES as f64;
        prop_assert!(clearance <= sampled + 1e-9);
        prop_assert!(clearance >= sampled - step / 2.0 - 1e-9);
        // A piece outside the hull keeps d_safe from the obstacle.
        if !hull.enters(&piece) {
            prop_assert!(clearance >= d_safe - TOUCH_TOLERANCE - 1e-9);
        }
    }

    #[test]
    fn aabb_is_the_tight_box_of_the_rounded_shape(
        points in obstacle(20.0, 15.0, 6),
        (d_safe, r_min) in hull_margins(),
    ) {
        let hull = safety_hull(&points, d_safe, r_min).unwrap();
        let (low, high) = hull.aabb();
        for (direction, bound) in [
            (DVec2::X, high.x), (DVec2::Y, high.y), (-DVec2::X, -low.x), (-DVec2::Y, -low.y),
        ] {
            // The support of the rounded shape in each axis direction is the box's side.
            let support = hull.corners.iter().map(|c| c.dot(direction)).fold(f64::MIN, f64::max)
                + hull.corner_radius;
            prop_assert!((support - bound).abs() < 1e-12);
            let touching = hull.corners.iter().copied().fold(hull.corners[0], |b, c| if c.dot(direction) > b.dot(direction) { c } else { b })
                + hull.corner_radius * direction;
            prop_assert!(hull.signed_distance(touching).abs() < 1e-9);
        }
    }
}

fn disc_hull() -> SafetyHull {
    // A point obstacle with d_safe < Rmin: the disc of radius 2 round the origin.
    safety_hull(&[DVec2::ZERO], 1.0, 2.0).unwrap()
}

#[test]
fn full_circle_and_multi_turn_arcs_are_checked_all_round() {
    let hull = disc_hull();
    // A circle of radius 5 round (6, 0) passes 1 m from the origin on its far side: it enters.
    for sweep in [std::f64::consts::TAU, 9.0, -20.0] {
        let arc = Segment::Arc(Arc {
            center: DVec2::new(6.0, 0.0),
            radius: 5.0,
            start_angle: 0.0,
            sweep,
        });
        assert!(hull.enters(&arc));
        assert!((hull.penetration(&arc) - 1.0).abs() < 1e-12);
    }
    // A short arc on the near side of that circle stays out.
    let near = Segment::Arc(Arc {
        center: DVec2::new(6.0, 0.0),
        radius: 5.0,
        start_angle: -0.5,
        sweep: 1.0,
    });
    assert!(!hull.enters(&near));
}

#[test]
fn arc_grazing_the_hull_does_not_enter_and_one_inside_does() {
    let hull = disc_hull();
    // Externally tangent circle of radius 3 at distance 5.
    let grazing = Segment::Arc(Arc {
        center: DVec2::new(5.0, 0.0),
        radius: 3.0,
        start_angle: 2.0,
        sweep: 2.5,
    });
    assert!(!hull.enters(&grazing));
    assert!(hull.penetration(&grazing) < 1e-12);
    // An arc wholly inside the hull.
    let inside = Segment::Arc(Arc {
        center: DVec2::ZERO,
        radius: 0.5,
        start_angle: 0.0,
        sweep: 1.0,
    });
    assert!(hull.enters(&inside));
    assert!((hull.penetration(&inside) - 1.5).abs() < 1e-12);
    assert!(hull.contains_point(DVec2::new(0.5, 0.0)));
}

#[test]
fn line_through_a_polygon_hull_reports_its_deepest_point() {
    let square = [
        DVec2::new(-5.0, -5.0),
        DVec2::new(5.0, -5.0),
        DVec2::new(5.0, 5.0),
        DVec2::new(-5.0, 5.0),
    ];
    let hull = safety_hull(&square, 2.0, 2.0).unwrap();
    // Through the middle: deepest at the centre, 5 from the corner polygon's edges, plus Rmin.
    let through = Segment::Line(Line {
        from: DVec2::new(-20.0, 0.0),
        to: DVec2::new(20.0, 0.0),
    });
    assert!((hull.penetration(&through) - 7.0).abs() < 1e-12);
    // Along the boundary edge y = −7: touching, not entering.
    let along = Segment::Line(Line {
        from: DVec2::new(-20.0, -7.0),
        to: DVec2::new(20.0, -7.0),
    });
    assert!(!hull.enters(&along));
    assert!((hull.clearance_to_obstacle(&along) - 2.0).abs() < 1e-12);
    // A zero-length line is a point.
    let dot = Segment::Line(Line {
        from: DVec2::new(0.0, 1.0),
        to: DVec2::new(0.0, 1.0),
    });
    assert!((hull.penetration(&dot) - 6.0).abs() < 1e-12);
}

/// Regression (found by fuzzing the verifier): an obstacle edge with one end far away used to
/// cancel the arc–segment distance to zero (the quadratic's terms of 1e36 cancelled).
#[test]
fn clearance_to_far_reaching_obstacle_edge_is_exact() {
    let arc = Segment::Arc(Arc {
        center: DVec2::new(50.0, 50.0),
        radius: 5.0,
        start_angle: 2.5159724775652648,
        sweep: -4.669216633942785,
    });
    let near = DVec2::new(30.0, 60.0);
    // Towards +x the edge passes about 10 m above the centre (5 m from the circle); towards −x
    // its nearest point is its end (30, 60), more than 17 m from the arc.
    for (far, low, high) in [
        (DVec2::new(1e9, 70.0), 4.9, 5.1),
        (DVec2::new(-1e15, 60.0), 17.3, 17.5),
    ] {
        for sliver in [[near, far], [far, near]] {
            let hull = safety_hull(&sliver, 1.0, 4.0).unwrap();
            let clearance = hull.clearance_to_obstacle(&arc);
            assert!(
                clearance > low && clearance < high,
                "{far}: clearance {clearance}"
            );
        }
    }
}
