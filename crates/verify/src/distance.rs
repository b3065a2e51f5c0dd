//! Exact distances between path pieces (lines and arcs) and polygons, written out here so the
//! verifier does not depend on the planner's collision code.

use std::f64::consts::TAU;

use crate::angle::normalize_angle;
use crate::path::{Arc, Line, Segment};
use glam::DVec2;

/// The distance from point `p` to the closed segment `a`–`b`.
pub fn distance_point_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    (p - closest_point_segment(p, a, b)).length()
}

/// The distance from point `p` to the arc `arc` (a curve, not the disc sector).
pub fn distance_point_arc(p: DVec2, arc: &Arc) -> f64 {
    let offset = p - arc.center;
    let from_center = offset.length();
    let mut best = distance_to_arc_ends(p, arc);
    if from_center > 0.0 && arc_contains_angle(arc, offset.y.atan2(offset.x)) {
        best = best.min((from_center - arc.radius).abs());
    } else if from_center == 0.0 {
        best = best.min(arc.radius);
    }
    best
}

/// The distance between the closed segments `a0`–`a1` and `b0`–`b1` (zero when they cross).
pub fn distance_segment_segment(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> f64 {
    if segments_intersect(a0, a1, b0, b1) {
        return 0.0;
    }
    distance_point_segment(a0, b0, b1)
        .min(distance_point_segment(a1, b0, b1))
        .min(distance_point_segment(b0, a0, a1))
        .min(distance_point_segment(b1, a0, a1))
}

/// The distance between an arc and the closed segment `a`–`b` (zero when they cross).
///
/// # Algorithm
/// 1. Zero if the segment meets the arc (line–circle intersection, angle on the arc).
/// 2. Otherwise the minimum is attained at an end point of one of the two, or at an interior
///    pair whose connecting line is normal to both: radial for the arc and perpendicular to the
///    segment, i.e. through the foot of the perpendicular from the centre. The minimum over
///    these candidates is exact, since every candidate is a true point-to-point distance.
pub fn distance_arc_segment(arc: &Arc, a: DVec2, b: DVec2) -> f64 {
    if segment_meets_arc(arc, a, b) {
        return 0.0;
    }
    let foot = closest_point_segment(arc.center, a, b);
    distance_point_arc(a, arc)
        .min(distance_point_arc(b, arc))
        .min(distance_point_arc(foot, arc))
        .min(distance_point_segment(arc_start(arc), a, b))
        .min(distance_point_segment(arc_end(arc), a, b))
}

/// The distance from a path piece to a closed polygon region (its boundary and, for three or
/// more vertices, its interior). One vertex is a point, two a segment. An empty polygon is
/// infinitely far.
pub fn distance_segment_polygon(piece: &Segment, polygon: &[DVec2]) -> f64 {
    match polygon.len() {
        0 => f64::INFINITY,
        1 => distance_segment_point(piece, polygon[0]),
        2 => distance_segment_edge(piece, polygon[0], polygon[1]),
        n => {
            if point_in_polygon(piece.start_pose().position, polygon) {
                return 0.0;
            }
            (0..n)
                .map(|i| distance_segment_edge(piece, polygon[i], polygon[(i + 1) % n]))
                .fold(f64::INFINITY, f64::min)
        }
    }
}

/// The distance between two closed polygon regions (one vertex is a point, two a segment);
/// zero when they meet or one contains the other, infinite when either is empty.
pub fn distance_polygon_polygon(a: &[DVec2], b: &[DVec2]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return f64::INFINITY;
    }
    if point_in_polygon(b[0], a) {
        return 0.0;
    }
    let n = a.len();
    let edges = if n <= 2 { n - 1 } else { n };
    (0..edges.max(1))
        .map(|i| {
            let edge = Segment::Line(Line {
                from: a[i],
                to: a[(i + 1) % n],
            });
            distance_segment_polygon(&edge, b)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Whether `p` lies inside or on the boundary of the polygon (even-odd rule, any orientation).
pub fn point_in_polygon(p: DVec2, polygon: &[DVec2]) -> bool {
    let n = polygon.len();
    if n < 3 {
        return false;
    }
    let mut inside = false;
    for i in 0..n {
        let a = polygon[i];
        let b = polygon[(i + 1) % n];
        if distance_point_segment(p, a, b) == 0.0 {
            return true;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x_cross = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x_cross {
                inside = !inside;
            }
        }
    }
    inside
}

/// The distance from a path piece to a point.
pub fn distance_segment_point(piece: &Segment, p: DVec2) -> f64 {
    match piece {
        Segment::Line(Line { from, to }) => distance_point_segment(p, *from, *to),
        Segment::Arc(arc) => distance_point_arc(p, arc),
    }
}

/// The distance from a path piece to the closed segment `a`–`b`.
pub fn distance_segment_edge(piece: &Segment, a: DVec2, b: DVec2) -> f64 {
    match piece {
        Segment::Line(Line { from, to }) => distance_segment_segment(*from, *to, a, b),
        Segment::Arc(arc) => distance_arc_segment(arc, a, b),
    }
}

/// Whether polar angle `angle` lies on the arc (every angle when the arc turns fully).
pub fn arc_contains_angle(arc: &Arc, angle: f64) -> bool {
    if arc.sweep.abs() >= TAU {
        return true;
    }
    let sign = if arc.sweep < 0.0 { -1.0 } else { 1.0 };
    normalize_angle(sign * (angle - arc.start_angle)) <= arc.sweep.abs()
}

/// The convex hull of `points`, counter-clockwise, without repeated or collinear points (one
/// point or two for degenerate input; empty for empty input). Andrew's monotone chain.
pub fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut sorted: Vec<DVec2> = points.iter().copied().filter(|p| p.is_finite()).collect();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let mut lower: Vec<DVec2> = Vec::new();
    for &p in &sorted {
        while lower.len() >= 2
            && cross(
                lower[lower.len() - 1] - lower[lower.len() - 2],
                p - lower[lower.len() - 2],
            ) <= 0.0
        {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<DVec2> = Vec::new();
    for &p in sorted.iter().rev() {
        while upper.len() >= 2
            && cross(
                upper[upper.len() - 1] - upper[upper.len() - 2],
                p - upper[upper.len() - 2],
            ) <= 0.0
        {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

fn closest_point_segment(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    // Measure from the end nearer `p`, so a long segment far away loses no precision.
    let (base, other) = if (p - a).length_squared() <= (p - b).length_squared() {
        (a, b)
    } else {
        (b, a)
    };
    let ab = other - base;
    let length = ab.length();
    if length == 0.0 || !length.is_finite() {
        return base;
    }
    let direction = ab / length;
    let t = (p - base).dot(direction).clamp(0.0, length);
    base + t * direction
}

fn arc_start(arc: &Arc) -> DVec2 {
    arc.center + arc.radius * DVec2::from_angle(arc.start_angle)
}

fn arc_end(arc: &Arc) -> DVec2 {
    arc.center + arc.radius * DVec2::from_angle(arc.start_angle + arc.sweep)
}

fn distance_to_arc_ends(p: DVec2, arc: &Arc) -> f64 {
    (p - arc_start(arc))
        .length()
        .min((p - arc_end(arc)).length())
}

fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

fn segments_intersect(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> bool {
    let d1 = cross(b1 - b0, a0 - b0);
    let d2 = cross(b1 - b0, a1 - b0);
    let d3 = cross(a1 - a0, b0 - a0);
    let d4 = cross(a1 - a0, b1 - a0);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    // Touching and collinear cases: an end point lies on the other segment.
    distance_point_segment(a0, b0, b1) == 0.0
        || distance_point_segment(a1, b0, b1) == 0.0
        || distance_point_segment(b0, a0, a1) == 0.0
        || distance_point_segment(b1, a0, a1) == 0.0
}

fn segment_meets_arc(arc: &Arc, a: DVec2, b: DVec2) -> bool {
    // Work from the end nearer the centre, with a unit direction: squaring coordinates (the
    // textbook quadratic) cancels catastrophically for long segments far from the circle.
    let (near, far) = if (a - arc.center).length() <= (b - arc.center).length() {
        (a, b)
    } else {
        (b, a)
    };
    let length = (far - near).length();
    if length == 0.0 {
        return distance_point_arc(near, arc) == 0.0;
    }
    let direction = (far - near) / length;
    let along = (arc.center - near).dot(direction);
    let foot = near + along * direction;
    let height = (arc.center - foot).length();
    if height > arc.radius {
        return false;
    }
    let half_chord = (arc.radius * arc.radius - height * height).max(0.0).sqrt();
    [along - half_chord, along + half_chord]
        .into_iter()
        .filter(|t| (0.0..=length).contains(t))
        .any(|t| {
            let hit = near + t * direction - arc.center;
            arc_contains_angle(arc, hit.y.atan2(hit.x))
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    const EPS: f64 = 1e-12;

    fn upper_half(radius: f64) -> Arc {
        Arc {
            center: DVec2::ZERO,
            radius,
            start_angle: 0.0,
            sweep: PI,
        }
    }

    #[test]
    fn point_segment_distance_uses_perpendicular_or_end() {
        let a = DVec2::ZERO;
        let b = DVec2::new(4.0, 0.0);
        assert!((distance_point_segment(DVec2::new(2.0, 3.0), a, b) - 3.0).abs() < EPS);
        assert!((distance_point_segment(DVec2::new(7.0, 4.0), a, b) - 5.0).abs() < EPS);
    }

    #[test]
    fn crossing_segments_are_at_zero_distance() {
        let d = distance_segment_segment(
            DVec2::new(-1.0, -1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(-1.0, 1.0),
            DVec2::new(1.0, -1.0),
        );
        assert_eq!(d, 0.0);
        let parallel = distance_segment_segment(
            DVec2::ZERO,
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 2.0),
        );
        assert!((parallel - 2.0).abs() < EPS);
    }

    #[test]
    fn point_arc_distance_is_radial_inside_range_and_to_ends_outside() {
        let arc = upper_half(2.0);
        assert!((distance_point_arc(DVec2::new(0.0, 5.0), &arc) - 3.0).abs() < EPS);
        // Below the arc the nearest points are its ends (±2, 0).
        assert!((distance_point_arc(DVec2::new(0.0, -1.0), &arc) - 5.0_f64.sqrt()).abs() < EPS);
        assert!((distance_point_arc(DVec2::ZERO, &arc) - 2.0).abs() < EPS);
    }

    #[test]
    fn arc_segment_distance_finds_the_interior_pair() {
        let arc = upper_half(2.0);
        // A horizontal segment above the top of the arc: nearest pair is (0, 2)–(0, 3).
        let d = distance_arc_segment(&arc, DVec2::new(-5.0, 3.0), DVec2::new(5.0, 3.0));
        assert!((d - 1.0).abs() < EPS);
        // The same segment below the arc (the arc is only the upper half): nearest are its ends.
        let below = distance_arc_segment(&arc, DVec2::new(-5.0, -1.0), DVec2::new(5.0, -1.0));
        assert!((below - 1.0).abs() < EPS);
        // A crossing segment.
        assert_eq!(
            distance_arc_segment(&arc, DVec2::new(0.0, 0.0), DVec2::new(0.0, 9.0)),
            0.0
        );
        // Inside the circle, parallel to the diameter: the segment's ends are farthest from
        // the centre, so nearest to the arc: 2 - √1.25.
        let inside = distance_arc_segment(&arc, DVec2::new(-0.5, 1.0), DVec2::new(0.5, 1.0));
        assert!((inside - (2.0 - 1.25_f64.sqrt())).abs() < EPS);
    }

    #[test]
    fn long_far_segments_keep_their_distance() {
        // Regression (fuzzing): a 1e9 m edge ending far from the arc was "crossing" it, because
        // the quadratic's terms of 1e36 cancelled. Both directions must agree.
        let arc = Arc {
            center: DVec2::new(50.0, 50.0),
            radius: 5.0,
            start_angle: 2.5159724775652648,
            sweep: -4.669216633942785,
        };
        let near = DVec2::new(30.0, 60.0);
        for far in [
            DVec2::new(1e9, 70.0),
            DVec2::new(3.7e36, 70.0),
            DVec2::new(-1e15, 60.0),
        ] {
            let forward = distance_arc_segment(&arc, near, far);
            let backward = distance_arc_segment(&arc, far, near);
            assert!(
                forward > 4.0 && (forward - backward).abs() < 1e-6,
                "{far}: {forward} vs {backward}"
            );
        }
    }

    #[test]
    fn clockwise_arc_covers_the_other_side() {
        let arc = Arc {
            center: DVec2::ZERO,
            radius: 1.0,
            start_angle: 0.0,
            sweep: -FRAC_PI_2,
        };
        assert!(arc_contains_angle(&arc, -0.5));
        assert!(!arc_contains_angle(&arc, 0.5));
    }

    #[test]
    fn convex_hull_drops_interior_and_collinear_points() {
        let points = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(0.0, 0.0),
        ];
        let hull = convex_hull(&points);
        assert_eq!(hull.len(), 4);
        let collinear = convex_hull(&[DVec2::ZERO, DVec2::new(1.0, 1.0), DVec2::new(2.0, 2.0)]);
        assert_eq!(collinear, vec![DVec2::ZERO, DVec2::new(2.0, 2.0)]);
        assert_eq!(convex_hull(&[DVec2::ONE, DVec2::ONE]), vec![DVec2::ONE]);
    }

    #[test]
    fn polygon_distance_is_zero_inside_and_edge_distance_outside() {
        let square = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        let inside = Segment::Line(Line {
            from: DVec2::new(0.5, 0.5),
            to: DVec2::new(1.5, 1.5),
        });
        assert_eq!(distance_segment_polygon(&inside, &square), 0.0);
        let outside = Segment::Line(Line {
            from: DVec2::new(5.0, -3.0),
            to: DVec2::new(5.0, 5.0),
        });
        assert!((distance_segment_polygon(&outside, &square) - 3.0).abs() < EPS);
        let ring = Segment::Arc(Arc {
            center: DVec2::new(1.0, 1.0),
            radius: 4.0,
            start_angle: 0.0,
            sweep: TAU,
        });
        // The ring encloses the square without touching: nearest are the corners, 4 - √2.
        assert!((distance_segment_polygon(&ring, &square) - (4.0 - 2.0_f64.sqrt())).abs() < EPS);
    }
}
