//! Distances from points, lines and arcs to a convex set: a point, a segment or a polygon.
//!
//! Set–set distances (hull merging, hull–hull overlap) come from parry2d. Points, lines and arcs
//! use exact per-edge distances (point–segment, segment–segment, arc–segment), because parry's
//! GJK stops early on small far polygons (1.7e-7 m off at 80 m from a 1 cm square), which is
//! too close to [`super::TOUCH_TOLERANCE`] for tangents that touch a hull. Depths inside a
//! polygon are exact maxima of the edges' signed line distances (parry's EPA is not used).

use glam::DVec2;
use parry2d_f64::math::Pose;
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, ConvexPolygon, Segment as ParrySegment, Shape};

use crate::Arc;

/// A convex set given by its counter-clockwise vertices (borrowed: building one allocates only
/// the polygon's edge normals).
#[derive(Debug, Clone)]
pub(crate) enum Core<'a> {
    /// No vertices (only reachable through hand-edited fields): infinitely far from everything.
    Empty,
    /// One vertex.
    Point(DVec2),
    /// Two vertices.
    Segment(DVec2, DVec2),
    /// Three or more vertices, with the outward unit normal of each edge `v_i → v_{i+1}`.
    Polygon {
        vertices: &'a [DVec2],
        normals: Vec<DVec2>,
    },
}

impl<'a> Core<'a> {
    /// The convex set of clean counter-clockwise vertices.
    pub(crate) fn new(vertices: &'a [DVec2]) -> Core<'a> {
        match vertices {
            [] => Core::Empty,
            [point] => Core::Point(*point),
            [a, b] => Core::Segment(*a, *b),
            _ if edges(vertices).any(|(a, b)| a == b) => {
                // Repeated vertices (hand-edited fields): fall back to a segment, never panic.
                Core::Segment(vertices[0], vertices[vertices.len() / 2])
            }
            _ => Core::Polygon {
                vertices,
                normals: edges(vertices).map(|(a, b)| outward_normal(a, b)).collect(),
            },
        }
    }

    /// Signed distance from `p`: positive outside, negative inside (polygons only).
    pub(crate) fn signed_distance_to_point(&self, p: DVec2) -> f64 {
        match self {
            Core::Empty => f64::INFINITY,
            Core::Point(q) => p.distance(*q),
            Core::Segment(a, b) => distance_point_segment(p, *a, *b),
            Core::Polygon {
                vertices, normals, ..
            } => {
                let depth = max_edge_offset(vertices, normals, p);
                if depth <= 0.0 {
                    depth
                } else {
                    edges(vertices)
                        .map(|(a, b)| distance_point_segment(p, a, b))
                        .fold(f64::INFINITY, f64::min)
                }
            }
        }
    }

    /// Distance between two convex sets (0 when they intersect).
    pub(crate) fn distance_to_core(&self, other: &Core) -> f64 {
        match (self, other) {
            (Core::Empty, _) | (_, Core::Empty) => f64::INFINITY,
            _ => self.with_shape(|pose_a, shape_a| {
                other.with_shape(|pose_b, shape_b| parry_distance(pose_a, shape_a, pose_b, shape_b))
            }),
        }
    }

    /// The smallest signed distance of any point of the segment `a → b`.
    pub(crate) fn min_signed_on_line(&self, a: DVec2, b: DVec2) -> f64 {
        match self {
            Core::Empty => f64::INFINITY,
            Core::Point(q) => distance_point_segment(*q, a, b),
            Core::Segment(p, q) => distance_segment_segment(a, b, *p, *q),
            Core::Polygon {
                vertices, normals, ..
            } => {
                let distance = edges(vertices)
                    .map(|(p, q)| distance_segment_segment(a, b, p, q))
                    .fold(f64::INFINITY, f64::min);
                if distance > 0.0 && max_edge_offset(vertices, normals, a) > 0.0 {
                    distance
                } else {
                    min_max_affine(vertices, normals, a, b)
                }
            }
        }
    }

    /// The smallest signed distance of any point of `arc`.
    pub(crate) fn min_signed_on_arc(&self, arc: &Arc) -> f64 {
        match self {
            Core::Empty => f64::INFINITY,
            Core::Point(q) => distance_point_arc(*q, arc),
            Core::Segment(a, b) => distance_arc_segment(arc, *a, *b),
            Core::Polygon {
                vertices, normals, ..
            } => {
                let distance = edges(vertices)
                    .map(|(p, q)| distance_arc_segment(arc, p, q))
                    .fold(f64::INFINITY, f64::min);
                let start = arc.pose_at(0.0).position;
                if distance > 0.0 && max_edge_offset(vertices, normals, start) > 0.0 {
                    distance
                } else {
                    min_max_sinusoid(vertices, normals, arc)
                }
            }
        }
    }

    fn with_shape<T>(&self, f: impl FnOnce(&Pose, &dyn Shape) -> T) -> T {
        match self {
            Core::Empty => f(&Pose::IDENTITY, &Ball::new(0.0)),
            Core::Point(q) => f(&Pose::from_translation(*q), &Ball::new(0.0)),
            Core::Segment(a, b) => f(&Pose::IDENTITY, &ParrySegment::new(*a, *b)),
            Core::Polygon { vertices, .. } => {
                match ConvexPolygon::from_convex_polyline_unmodified(vertices.to_vec()) {
                    Some(shape) => f(&Pose::IDENTITY, &shape),
                    None => f(
                        &Pose::IDENTITY,
                        &ParrySegment::new(vertices[0], vertices[vertices.len() / 2]),
                    ),
                }
            }
        }
    }
}

/// The edges `(v_i, v_{i+1})` of a closed polygon.
fn edges(vertices: &[DVec2]) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
    let n = vertices.len();
    (0..n).map(move |i| (vertices[i], vertices[(i + 1) % n]))
}

/// Exact distance between the segments `a → b` and `p → q` (0 when they cross or touch).
pub(crate) fn distance_segment_segment(a: DVec2, b: DVec2, p: DVec2, q: DVec2) -> f64 {
    let side = |from: DVec2, to: DVec2, point: DVec2| (to - from).perp_dot(point - from);
    let (s1, s2) = (side(a, b, p), side(a, b, q));
    let (s3, s4) = (side(p, q, a), side(p, q, b));
    let proper = s1 * s2 < 0.0 && s3 * s4 < 0.0;
    if proper {
        return 0.0;
    }
    distance_point_segment(a, p, q)
        .min(distance_point_segment(b, p, q))
        .min(distance_point_segment(p, a, b))
        .min(distance_point_segment(q, a, b))
}

/// Distance from `p` to the segment `a → b`.
///
/// Measured along and across the unit direction from `a`, so a far end point does not cancel the
/// precision of a nearby `p`.
pub(crate) fn distance_point_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let length = d.length();
    if length == 0.0 {
        return p.distance(a);
    }
    let unit = d / length;
    let offset = p - a;
    let along = offset.dot(unit);
    if along <= 0.0 {
        p.distance(a)
    } else if along >= length {
        p.distance(b)
    } else {
        offset.perp_dot(unit).abs()
    }
}

/// Distance from `p` to the arc.
pub(crate) fn distance_point_arc(p: DVec2, arc: &Arc) -> f64 {
    let offset = p - arc.center;
    let from_centre = offset.length();
    if from_centre > 0.0 && arc.contains_angle(offset.y.atan2(offset.x)) {
        return (from_centre - arc.radius).abs();
    }
    if from_centre == 0.0 {
        return arc.radius;
    }
    let start = arc.pose_at(0.0).position;
    let end = arc.end_pose().position;
    p.distance(start).min(p.distance(end))
}

/// Exact distance between an arc and the segment `a → b` (0 when they cross).
///
/// Works in the frame of the segment's unit direction `u` and normal `w`, with the circle's centre
/// at `along · u + across · w` from `a`, so a segment end far from the arc does not cancel the
/// precision of the parts near it.
pub(crate) fn distance_arc_segment(arc: &Arc, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let length = d.length();
    if length == 0.0 {
        return distance_point_arc(a, arc);
    }
    let unit = d / length;
    let normal = unit.perp();
    let to_centre = arc.center - a;
    let along = to_centre.dot(unit);
    let across = to_centre.dot(normal);
    // Crossing points of the segment and the circle, if on the arc.
    if across.abs() <= arc.radius {
        let half_chord = ((arc.radius - across.abs()) * (arc.radius + across.abs())).sqrt();
        for offset in [-half_chord, half_chord] {
            let s = along + offset;
            if (0.0..=length).contains(&s) {
                // The crossing point relative to the centre.
                let q = offset * unit - across * normal;
                if arc.contains_angle(q.y.atan2(q.x)) {
                    return 0.0;
                }
            }
        }
    }
    let start = arc.pose_at(0.0).position;
    let end = arc.end_pose().position;
    let mut best = distance_point_segment(start, a, b)
        .min(distance_point_segment(end, a, b))
        .min(distance_point_arc(a, arc))
        .min(distance_point_arc(b, arc));
    // Interior–interior critical pairs: the circle points whose radius is normal to the segment.
    // Both project onto the segment at `along`; their distance to the line is `|across ± r|`.
    if (0.0..=length).contains(&along) {
        for side in [1.0, -1.0] {
            let direction = side * normal;
            if arc.contains_angle(direction.y.atan2(direction.x)) {
                best = best.min((across + side * arc.radius).abs());
            }
        }
    }
    best
}

fn parry_distance(pose_a: &Pose, a: &dyn Shape, pose_b: &Pose, b: &dyn Shape) -> f64 {
    match query::distance(pose_a, a, pose_b, b) {
        Ok(result) => result.distance,
        // Every pair used here (ball, segment, convex polygon) is supported; be conservative.
        Err(_) => 0.0,
    }
}

/// `max_e n_e · (p − v_e)`: the exact signed distance for points inside the polygon.
fn max_edge_offset(vertices: &[DVec2], normals: &[DVec2], p: DVec2) -> f64 {
    vertices
        .iter()
        .zip(normals)
        .map(|(v, n)| n.dot(p - *v))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The minimum over `t ∈ [0, 1]` of `max_e n_e · (a + t (b − a) − v_e)`.
///
/// The function is convex and piecewise affine, so its minimum is at an end or where two edge
/// functions cross.
fn min_max_affine(vertices: &[DVec2], normals: &[DVec2], a: DVec2, b: DVec2) -> f64 {
    let at = |t: f64| max_edge_offset(vertices, normals, a.lerp(b, t));
    let lines: Vec<(f64, f64)> = vertices
        .iter()
        .zip(normals)
        .map(|(v, n)| (n.dot(a - *v), n.dot(b - a)))
        .collect();
    let mut best = at(0.0).min(at(1.0));
    for (i, &(offset_i, slope_i)) in lines.iter().enumerate() {
        for &(offset_j, slope_j) in &lines[i + 1..] {
            let slope = slope_i - slope_j;
            if slope != 0.0 {
                let t = (offset_j - offset_i) / slope;
                if (0.0..=1.0).contains(&t) {
                    best = best.min(at(t));
                }
            }
        }
    }
    best
}

/// The minimum over the arc of `max_e n_e · (p(θ) − v_e)`.
///
/// Each edge function is `g_e + R cos(θ − φ_e)`, so the minimum of their maximum is at an end
/// of the arc, at a single function's minimum, or where two functions cross.
fn min_max_sinusoid(vertices: &[DVec2], normals: &[DVec2], arc: &Arc) -> f64 {
    let at = |angle: f64| {
        max_edge_offset(
            vertices,
            normals,
            arc.center + arc.radius * DVec2::from_angle(angle),
        )
    };
    let mut best = at(arc.start_angle).min(at(arc.end_angle()));
    let consider = |angle: f64, best: &mut f64| {
        if arc.contains_angle(angle) {
            *best = best.min(at(angle));
        }
    };
    let offsets: Vec<f64> = vertices
        .iter()
        .zip(normals)
        .map(|(v, n)| n.dot(arc.center - *v))
        .collect();
    for (i, n_i) in normals.iter().enumerate() {
        let minimum = -*n_i;
        consider(minimum.y.atan2(minimum.x), &mut best);
        for j in i + 1..normals.len() {
            // R (n_i − n_j) · u(θ) = g_j − g_i.
            let w = arc.radius * (*n_i - normals[j]);
            let amplitude = w.length();
            if amplitude == 0.0 {
                continue;
            }
            let ratio = (offsets[j] - offsets[i]) / amplitude;
            if ratio.abs() <= 1.0 {
                let psi = w.y.atan2(w.x);
                let spread = ratio.acos();
                consider(psi + spread, &mut best);
                consider(psi - spread, &mut best);
            }
        }
    }
    best
}

/// The outward unit normal of the edge `from → to` of a counter-clockwise polygon.
pub(crate) fn outward_normal(from: DVec2, to: DVec2) -> DVec2 {
    let d = (to - from).normalize();
    DVec2::new(d.y, -d.x)
}
