//! Tangents onto, off and between safety hulls, and wraps around them.

use datamule_geometry::{
    DirectedCircle, HullTangentError, Path, Rotation, SafetyHull, Segment, TOUCH_TOLERANCE,
    angle_difference, safety_hull, tangent_circle_hull, tangent_hull_circle, tangent_hull_hull,
};
use glam::DVec2;
use proptest::prelude::*;

use crate::generators::{directed_circle, hull_margins, obstacle, rotation};
use crate::oracle::signed_distance_hull;

const FIELD: f64 = 100.0;
const EPS: f64 = 1e-9 * FIELD;

/// Checks that no sampled point of `segments` is inside `hull` (independent oracle).
fn assert_outside(hull: &SafetyHull, segments: &[Segment]) {
    for segment in segments {
        assert!(!hull.enters(segment), "{segment:?} enters {hull:?}");
        for k in 0..=64 {
            let p = segment.pose_at(segment.length() * k as f64 / 64.0).position;
            let depth = -signed_distance_hull(p, &hull.corners, hull.corner_radius);
            assert!(depth < TOUCH_TOLERANCE, "sample {p} is {depth} inside");
        }
    }
}

/// Gap between the circle's disc and the hull (negative when they overlap), by the oracle.
fn gap(circle: &DirectedCircle, hull: &SafetyHull) -> f64 {
    signed_distance_hull(circle.center, &hull.corners, hull.corner_radius) - circle.radius
}

proptest! {
    // Circles that overlap the hull are skipped (about one case in twenty).
    #![proptest_config(ProptestConfig { max_global_rejects: 1 << 20, ..datamule_testkit::proptest_config(128) })]

    #[test]
    fn circle_hull_wrap_hull_circle_path_is_smooth_and_stays_outside(
        from in directed_circle(FIELD, 1.0..20.0),
        to in directed_circle(FIELD, 1.0..20.0),
        points in obstacle(30.0, 15.0, 6),
        (d_safe, r_min) in hull_margins(),
        hull_rotation in rotation(),
    ) {
        let hull = safety_hull(&points, d_safe, r_min).unwrap();
        prop_assume!(gap(&from, &hull) > 1e-3 && gap(&to, &hull) > 1e-3);
        let arrival = tangent_circle_hull(&from, &hull, hull_rotation).unwrap();
        let departure = tangent_hull_circle(&hull, hull_rotation, &to).unwrap();
        let wrap = hull
            .wrap(
                hull_rotation,
                arrival.corner,
                arrival.tangent.arrive_angle,
                departure.corner,
                departure.tangent.depart_angle,
            )
            .unwrap();
        // Arcs on the circles before and after, to check the joints' headings.
        let before = from.arc(arrival.tangent.depart_angle - from.rotation.sign() * 0.5, 0.5);
        let after = to.arc(departure.tangent.arrive_angle, 0.5);
        let mut segments = vec![Segment::Arc(before), Segment::Line(arrival.tangent.line)];
        segments.extend(wrap.iter().copied());
        segments.push(Segment::Line(departure.tangent.line));
        segments.push(Segment::Arc(after));
        let path = Path::new(segments);
        prop_assert!(path.max_position_gap() < EPS, "position gap {}", path.max_position_gap());
        prop_assert!(path.max_heading_gap() < 1e-9, "heading gap {}", path.max_heading_gap());
        // The wrap's arcs are corner arcs: radius Rmin, the hull's rotation.
        for segment in &wrap {
            if let Segment::Arc(arc) = segment {
                prop_assert_eq!(arc.radius, r_min);
                prop_assert_eq!(Rotation::of_sweep(arc.sweep), hull_rotation);
            }
        }
        assert_outside(&hull, &[Segment::Line(arrival.tangent.line)]);
        assert_outside(&hull, &wrap);
        assert_outside(&hull, &[Segment::Line(departure.tangent.line)]);
    }

    #[test]
    fn path_round_two_hulls_is_smooth_and_stays_outside_both(
        from in directed_circle(FIELD, 1.0..10.0),
        to in directed_circle(FIELD, 1.0..10.0),
        points_a in obstacle(FIELD, 10.0, 5),
        points_b in obstacle(FIELD, 10.0, 5),
        (d_safe, r_min) in hull_margins(),
        rotation_a in rotation(),
        rotation_b in rotation(),
    ) {
        let a = safety_hull(&points_a, d_safe, r_min).unwrap();
        let b = safety_hull(&points_b, d_safe, r_min).unwrap();
        prop_assume!(gap(&from, &a) > 1e-3 && gap(&to, &b) > 1e-3);
        let (Ok(arrival), Ok(between), Ok(departure)) = (
            tangent_circle_hull(&from, &a, rotation_a),
            tangent_hull_hull(&a, rotation_a, &b, rotation_b),
            tangent_hull_circle(&b, rotation_b, &to),
        ) else {
            // Overlapping or nested hulls: covered by the hull–hull property.
            return Ok(());
        };
        let wrap_a = a
            .wrap(rotation_a, arrival.corner, arrival.tangent.arrive_angle, between.from_corner, between.tangent.depart_angle)
            .unwrap();
        let wrap_b = b
            .wrap(rotation_b, between.to_corner, between.tangent.arrive_angle, departure.corner, departure.tangent.depart_angle)
            .unwrap();
        let mut segments = vec![Segment::Line(arrival.tangent.line)];
        segments.extend(wrap_a.iter().copied());
        segments.push(Segment::Line(between.tangent.line));
        segments.extend(wrap_b.iter().copied());
        segments.push(Segment::Line(departure.tangent.line));
        let path = Path::new(segments);
        prop_assert!(path.max_position_gap() < EPS, "position gap {}", path.max_position_gap());
        prop_assert!(path.max_heading_gap() < 1e-9, "heading gap {}", path.max_heading_gap());
        prop_assert!(path.max_curvature() <= 1.0 / r_min);
        assert_outside(&a, &wrap_a);
        assert_outside(&b, &wrap_b);
        assert_outside(&a, &[Segment::Line(between.tangent.line)]);
        assert_outside(&b, &[Segment::Line(between.tangent.line)]);
    }

    #[test]
    fn crossing_tangent_onto_an_overlapping_circle_is_refused(
        points in obstacle(30.0, 15.0, 6),
        (d_safe, r_min) in hull_margins(),
        radius in 1.0..10.0f64,
        hull_rotation in rotation(),
    ) {
        let hull = safety_hull(&points, d_safe, r_min).unwrap();
        // A circle centred on the obstacle overlaps the hull.
        let circle = DirectedCircle { center: points[0], radius, rotation: hull_rotation.reversed() };
        let onto = matches!(
            tangent_circle_hull(&circle, &hull, hull_rotation),
            Err(HullTangentError::Overlap { .. })
        );
        let off = matches!(
            tangent_hull_circle(&hull, hull_rotation, &circle),
            Err(HullTangentError::Overlap { .. })
        );
        prop_assert!(onto && off);
    }

    #[test]
    fn hull_hull_tangent_supports_both_hulls_and_is_direction_correct(
        points_a in obstacle(FIELD, 12.0, 5),
        points_b in obstacle(FIELD, 12.0, 5),
        (d_safe, r_min) in hull_margins(),
        rotation_a in rotation(),
        rotation_b in rotation(),
    ) {
        let a = safety_hull(&points_a, d_safe, r_min).unwrap();
        let b = safety_hull(&points_b, d_safe, r_min).unwrap();
        match tangent_hull_hull(&a, rotation_a, &b, rotation_b) {
            Ok(result) => {
                let line = result.tangent.line;
                let source = a.corner_circle(result.from_corner, rotation_a).unwrap();
                let target = b.corner_circle(result.to_corner, rotation_b).unwrap();
                prop_assert!(line.from.distance(source.point_at(result.tangent.depart_angle)) < EPS);
                prop_assert!(line.to.distance(target.point_at(result.tangent.arrive_angle)) < EPS);
                if line.length() > 1e-6 {
                    let heading = (line.to - line.from).to_angle();
                    prop_assert!(angle_difference(heading, source.heading_at(result.tangent.depart_angle)).abs() < 1e-9);
                    prop_assert!(angle_difference(heading, target.heading_at(result.tangent.arrive_angle)).abs() < 1e-9);
                }
                assert_outside(&a, &[Segment::Line(line)]);
                assert_outside(&b, &[Segment::Line(line)]);
            }
            Err(HullTangentError::Overlap { .. }) => {
                prop_assert!(rotation_a != rotation_b);
                // Some corner of one hull's boundary is inside the other, or they touch.
                let close = a.corners.iter().any(|c| b.signed_distance(*c) < r_min + 1e-5)
                    || b.corners.iter().any(|c| a.signed_distance(*c) < r_min + 1e-5)
                    || overlapping_edges(&a, &b);
                prop_assert!(close);
            }
            Err(HullTangentError::Containment) => prop_assert!(rotation_a == rotation_b),
            Err(error) => prop_assert!(false, "unexpected {error}"),
        }
    }
}

/// Whether the hulls overlap, sampled along `a`'s corner polygon edges.
fn overlapping_edges(a: &SafetyHull, b: &SafetyHull) -> bool {
    let n = a.corners.len();
    (0..n).any(|i| {
        let (p, q) = (a.corners[i], a.corners[(i + 1) % n]);
        (0..=200).any(|k| b.signed_distance(p.lerp(q, k as f64 / 200.0)) < a.corner_radius + 1e-5)
    })
}

fn square_hull() -> SafetyHull {
    let square = [
        DVec2::new(-5.0, -5.0),
        DVec2::new(5.0, -5.0),
        DVec2::new(5.0, 5.0),
        DVec2::new(-5.0, 5.0),
    ];
    // d_safe = Rmin: the corners are the square's vertices.
    safety_hull(&square, 2.0, 2.0).unwrap()
}

#[test]
fn tangent_onto_square_hull_arrives_at_the_expected_corner() {
    let hull = square_hull();
    // A counter-clockwise circle far left and a little below the top: the robot passes below
    // the hull travelling counter-clockwise round it, arriving at the bottom-left corner (the
    // line falls to the right, so the bottom-right corner stays above it).
    let start =
        DirectedCircle::new(DVec2::new(-40.0, -3.0), 2.0, Rotation::CounterClockwise).unwrap();
    let arrival = tangent_circle_hull(&start, &hull, Rotation::CounterClockwise).unwrap();
    assert_eq!(hull.corners[arrival.corner], DVec2::new(-5.0, -5.0));
    // Equal radii: the tangent is parallel to the centre line, offset by 2 to the right.
    let direction = DVec2::new(35.0, -2.0).normalize();
    let offset = -2.0 * direction.perp();
    assert!(
        arrival
            .tangent
            .line
            .from
            .distance(DVec2::new(-40.0, -3.0) + offset)
            < 1e-12
    );
    assert!(
        arrival
            .tangent
            .line
            .to
            .distance(DVec2::new(-5.0, -5.0) + offset)
            < 1e-12
    );
    // Travelling clockwise round the hull instead, the robot passes above it: top-left corner.
    let cw_start = DirectedCircle {
        rotation: Rotation::Clockwise,
        ..start
    };
    let arrival = tangent_circle_hull(&cw_start, &hull, Rotation::Clockwise).unwrap();
    assert_eq!(hull.corners[arrival.corner], DVec2::new(-5.0, 5.0));
}

#[test]
fn tangent_along_an_edge_prefers_the_nearer_corner_and_wraps_along_the_edge() {
    let hull = square_hull();
    // The tangent runs along the bottom edge line y = −7: both bottom corners touch it.
    let start =
        DirectedCircle::new(DVec2::new(-40.0, -5.0), 2.0, Rotation::CounterClockwise).unwrap();
    let arrival = tangent_circle_hull(&start, &hull, Rotation::CounterClockwise).unwrap();
    assert_eq!(hull.corners[arrival.corner], DVec2::new(-5.0, -5.0));
    let exit_corner = hull.next_corner(arrival.corner, Rotation::CounterClockwise);
    let wrap = hull
        .wrap(
            Rotation::CounterClockwise,
            arrival.corner,
            arrival.tangent.arrive_angle,
            exit_corner,
            0.0,
        )
        .unwrap();
    // No arc at the first corner (the tangent arrives exactly where the edge leaves), then the
    // bottom edge and a quarter turn.
    assert_eq!(wrap.len(), 2);
    assert!(matches!(wrap[0], Segment::Line(_)));
    assert!((wrap[0].length() - 10.0).abs() < 1e-9);
}

#[test]
fn clockwise_wrap_visits_corners_in_clockwise_order() {
    let hull = square_hull();
    let previous = hull.next_corner(0, Rotation::Clockwise);
    assert_eq!(previous, 3);
    let exit = hull.exit_angle(0, Rotation::Clockwise).unwrap();
    let entry = hull.entry_angle(3, Rotation::Clockwise).unwrap();
    assert!(angle_difference(exit, entry).abs() < 1e-12);
    let wrap = hull
        .wrap(
            Rotation::Clockwise,
            0,
            exit,
            2,
            hull.entry_angle(2, Rotation::Clockwise).unwrap(),
        )
        .unwrap();
    // Edge 0→3, arc round 3, edge 3→2.
    assert_eq!(wrap.len(), 3);
    let path = Path::new(wrap);
    assert!(path.max_heading_gap() < 1e-12);
    assert!((path.length() - (20.0 + std::f64::consts::FRAC_PI_2 * 2.0)).abs() < 1e-9);
}

#[test]
fn one_corner_hull_wraps_on_its_circle() {
    let hull = safety_hull(&[DVec2::new(3.0, 4.0)], 0.5, 2.0).unwrap();
    let wrap = hull.wrap(Rotation::Clockwise, 0, 0.0, 0, -1.0).unwrap();
    assert_eq!(wrap.len(), 1);
    assert!((wrap[0].length() - 2.0).abs() < 1e-12);
}

#[test]
fn bad_corner_indices_are_typed_errors() {
    let hull = square_hull();
    assert!(hull.corner_circle(4, Rotation::Clockwise).is_err());
    assert!(hull.wrap(Rotation::Clockwise, 0, 0.0, 9, 0.0).is_err());
    assert_eq!(hull.exit_angle(7, Rotation::Clockwise), None);
}

#[test]
fn circle_inside_the_hull_or_around_it_has_no_outer_tangent() {
    let hull = square_hull();
    let inside = DirectedCircle::new(DVec2::ZERO, 1.0, Rotation::Clockwise).unwrap();
    assert_eq!(
        tangent_circle_hull(&inside, &hull, Rotation::Clockwise),
        Err(HullTangentError::Containment)
    );
    let around = DirectedCircle::new(DVec2::ZERO, 50.0, Rotation::Clockwise).unwrap();
    assert_eq!(
        tangent_hull_circle(&hull, Rotation::Clockwise, &around),
        Err(HullTangentError::Containment)
    );
}

#[test]
fn wrap_reads_an_angle_a_hair_past_its_arc_end_as_on_it() {
    let hull = square_hull();
    for rotation in [Rotation::CounterClockwise, Rotation::Clockwise] {
        let exit = hull.exit_angle(0, rotation).unwrap();
        let next = hull.next_corner(0, rotation);
        let entry = hull.entry_angle(next, rotation).unwrap();
        // Start 1e-7 rad past corner 0's exit and stop 1e-7 rad before the next corner's entry.
        let past = exit + rotation.sign() * 1e-7;
        let before = entry - rotation.sign() * 1e-7;
        let wrap = hull.wrap(rotation, 0, past, next, before).unwrap();
        assert_eq!(wrap.len(), 1, "{wrap:?}");
        assert!((Path::new(wrap).length() - 10.0).abs() < 1e-9);
    }
}

#[test]
fn wrap_from_a_corner_back_to_an_earlier_point_of_it_goes_once_round() {
    let hull = square_hull();
    let entry = hull.entry_angle(0, Rotation::CounterClockwise).unwrap();
    let exit = hull.exit_angle(0, Rotation::CounterClockwise).unwrap();
    let middle = entry + 0.5 * angle_difference(exit, entry);
    // From the middle of corner 0's arc to its start: the rest of the loop.
    let wrap = hull
        .wrap(Rotation::CounterClockwise, 0, middle, 0, entry)
        .unwrap();
    let length = Path::new(wrap).length();
    let full = 40.0 + std::f64::consts::TAU * 2.0;
    assert!(
        (length - (full - std::f64::consts::FRAC_PI_4 * 2.0)).abs() < 1e-9,
        "{length}"
    );
    // From the start to the middle: one arc.
    let short = hull
        .wrap(Rotation::CounterClockwise, 0, entry, 0, middle)
        .unwrap();
    assert_eq!(short.len(), 1);
    assert!((short[0].length() - std::f64::consts::FRAC_PI_4 * 2.0).abs() < 1e-12);
}

#[test]
fn hull_hull_tangent_errors_for_overlap_and_nesting() {
    let a = square_hull();
    let b = safety_hull(&[DVec2::new(8.0, 0.0)], 1.0, 2.0).unwrap(); // disc from x = 6, a reaches x = 7
    assert!(matches!(
        tangent_hull_hull(&a, Rotation::Clockwise, &b, Rotation::CounterClockwise),
        Err(HullTangentError::Overlap { .. })
    ));
    // Equal rotations: the outer tangent of overlapping hulls exists and supports both.
    let outer = tangent_hull_hull(&a, Rotation::Clockwise, &b, Rotation::Clockwise).unwrap();
    assert!(!a.enters(&Segment::Line(outer.tangent.line)));
    assert!(!b.enters(&Segment::Line(outer.tangent.line)));
    let nested = safety_hull(&[DVec2::new(1.0, 1.0)], 0.5, 2.0).unwrap();
    assert_eq!(
        tangent_hull_hull(&a, Rotation::Clockwise, &nested, Rotation::Clockwise),
        Err(HullTangentError::Containment)
    );
}
