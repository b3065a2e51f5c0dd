//! Safety hulls (Definition 2): margin, curvature, convexity, merging.

use std::f64::consts::TAU;

use datamule_geometry::{Path, Rotation, SafetyHull, Segment, safety_hull, safety_hulls};
use glam::DVec2;
use proptest::prelude::*;

use crate::generators::{hull_margins, obstacle, point};
use crate::oracle::{grown_boundary, signed_distance_hull};

const FIELD: f64 = 100.0;
const EPS: f64 = 1e-9 * FIELD;

fn assert_strictly_convex_ccw(corners: &[DVec2]) {
    let n = corners.len();
    if n >= 3 {
        for i in 0..n {
            let a = corners[i];
            let b = corners[(i + 1) % n];
            let c = corners[(i + 2) % n];
            assert!(
                (b - a).perp_dot(c - b) > 0.0,
                "corners not strictly convex ccw: {corners:?}"
            );
        }
    }
    if n == 2 {
        assert!(corners[0] != corners[1]);
    }
}

/// Angle left out at the end of [`full_loop`] (a full loop from a point back to itself would be
/// read as an empty wrap).
const LOOP_GAP: f64 = 1e-6;

/// The boundary travelled once round counter-clockwise from corner 0's exit point, stopping
/// `LOOP_GAP` radians short of it.
fn full_loop(hull: &SafetyHull) -> Vec<Segment> {
    let start = hull
        .exit_angle(0, Rotation::CounterClockwise)
        .unwrap_or(0.0);
    hull.wrap(Rotation::CounterClockwise, 0, start, 0, start - LOOP_GAP)
        .unwrap()
}

proptest! {
    #![proptest_config(datamule_testkit::proptest_config(128))]

    #[test]
    fn hull_contains_obstacle_with_margin_and_has_curvature_at_most_one_over_r_min(
        points in obstacle(FIELD, 15.0, 7),
        (d_safe, r_min) in hull_margins(),
    ) {
        let hull = safety_hull(&points, d_safe, r_min).unwrap();
        prop_assert_eq!(hull.corner_radius, r_min);
        assert_strictly_convex_ccw(&hull.corners);
        assert_strictly_convex_ccw(&hull.obstacle);
        // Every point of conv(obstacle) ⊕ disc(d_safe) is inside or on the hull (oracle and crate).
        for p in grown_boundary(&points, d_safe, 360) {
            let oracle = signed_distance_hull(p, &hull.corners, hull.corner_radius);
            prop_assert!(oracle <= EPS, "grown point {} outside by {}", p, oracle);
            prop_assert!((hull.signed_distance(p) - oracle).abs() < EPS);
        }
        // Every obstacle point is at least d_safe inside.
        for p in &points {
            prop_assert!(hull.signed_distance(*p) <= -d_safe + EPS);
        }
        // The boundary is arcs of radius exactly r_min and straight edges, gap-free, and its
        // length is the corner polygon's perimeter plus one corner circle.
        let boundary = Path::new(full_loop(&hull));
        for segment in &boundary.segments {
            if let Segment::Arc(arc) = segment {
                prop_assert_eq!(arc.radius, r_min);
                prop_assert!(arc.sweep > 0.0);
            }
        }
        prop_assert!(boundary.max_curvature() <= 1.0 / r_min);
        prop_assert!(boundary.max_position_gap() < EPS);
        prop_assert!(boundary.max_heading_gap() < 1e-9);
        let n = hull.corners.len();
        let perimeter: f64 = if n >= 2 {
            (0..n).map(|i| hull.corners[i].distance(hull.corners[(i + 1) % n])).sum()
        } else {
            0.0
        };
        prop_assert!((boundary.length() - (perimeter + (TAU - LOOP_GAP) * r_min)).abs() < EPS);
        // The boundary lies on the hull's boundary (independent oracle).
        for segment in &boundary.segments {
            for k in 0..=8 {
                let p = segment.pose_at(segment.length() * k as f64 / 8.0).position;
                prop_assert!(signed_distance_hull(p, &hull.corners, r_min).abs() < EPS);
            }
        }
    }

    #[test]
    fn signed_distance_matches_the_brute_force_oracle(
        points in obstacle(FIELD, 15.0, 7),
        (d_safe, r_min) in hull_margins(),
        probes in prop::collection::vec(point(FIELD), 16),
    ) {
        let hull = safety_hull(&points, d_safe, r_min).unwrap();
        for p in probes {
            let oracle = signed_distance_hull(p, &hull.corners, r_min);
            prop_assert!((hull.signed_distance(p) - oracle).abs() < EPS);
            prop_assert_eq!(hull.contains_point(p), oracle < -datamule_geometry::TOUCH_TOLERANCE);
        }
    }

    #[test]
    fn merged_hulls_cover_their_sources_and_partition_the_obstacles(
        obstacles in prop::collection::vec(obstacle(40.0, 8.0, 4), 1..6),
        (d_safe, r_min) in hull_margins(),
    ) {
        let hulls = safety_hulls(&obstacles, d_safe, r_min).unwrap();
        let mut seen: Vec<usize> = hulls.iter().flat_map(|h| h.sources.clone()).collect();
        seen.sort_unstable();
        prop_assert_eq!(seen, (0..obstacles.len()).collect::<Vec<_>>());
        for hull in &hulls {
            for &source in &hull.sources {
                for p in grown_boundary(&obstacles[source], d_safe, 90) {
                    prop_assert!(signed_distance_hull(p, &hull.corners, r_min) <= EPS);
                }
            }
        }
        // No two hulls overlap: every boundary point of one is outside the other (sampled).
        for (i, a) in hulls.iter().enumerate() {
            for b in &hulls[i + 1..] {
                for segment in full_loop(a) {
                    for k in 0..=16 {
                        let p = segment.pose_at(segment.length() * k as f64 / 16.0).position;
                        prop_assert!(b.signed_distance(p) > -1e-5);
                    }
                }
            }
        }
    }
}

#[test]
fn hull_of_square_with_large_margin_is_the_mitred_offset() {
    let square = [
        DVec2::new(0.0, 0.0),
        DVec2::new(2.0, 0.0),
        DVec2::new(2.0, 2.0),
        DVec2::new(0.0, 2.0),
    ];
    let hull = safety_hull(&square, 5.0, 2.0).unwrap();
    let expected = [
        DVec2::new(-3.0, -3.0),
        DVec2::new(5.0, -3.0),
        DVec2::new(5.0, 5.0),
        DVec2::new(-3.0, 5.0),
    ];
    assert_eq!(hull.corners.len(), 4);
    for e in expected {
        assert!(
            hull.corners.iter().any(|c| c.distance(e) < 1e-12),
            "{e} missing"
        );
    }
    // Edge midpoints of the hull sit exactly d_safe from the square's edges.
    assert!(hull.signed_distance(DVec2::new(1.0, -5.0)).abs() < 1e-12);
    // Corners of the rounded hull are farther than d_safe from the square's vertices (mitre).
    let diagonal = DVec2::new(-3.0, -3.0) - DVec2::splat(2.0 / 2f64.sqrt());
    assert!(hull.signed_distance(diagonal).abs() < 1e-12);
}

#[test]
fn hull_with_small_margin_hugs_the_obstacle() {
    let square = [
        DVec2::new(0.0, 0.0),
        DVec2::new(10.0, 0.0),
        DVec2::new(10.0, 10.0),
        DVec2::new(0.0, 10.0),
    ];
    let hull = safety_hull(&square, 1.0, 3.0).unwrap();
    // Corner centres moved inward by Rmin − d_safe = 2 along the diagonals.
    let shift = 2.0 / 2f64.sqrt();
    assert!(
        hull.corners
            .iter()
            .any(|c| c.distance(DVec2::splat(shift)) < 1e-12)
    );
    // The vertex keeps exactly d_safe.
    assert!((hull.signed_distance(DVec2::ZERO) + 1.0).abs() < 1e-12);
    // Edges are pulled in by 2·sin(45°), leaving d_safe + 2 − √2 beside an edge.
    let beside = hull.signed_distance(DVec2::new(5.0, 0.0));
    assert!((beside + (3.0 - shift)).abs() < 1e-12, "{beside}");
}
