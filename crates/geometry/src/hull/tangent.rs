//! Travelling around safety hulls: corner circles, tangents onto and off hulls, boundary wraps
//! (what Algorithm 4 needs: arrival and departure tangent points, arcs along the obstacles).

use serde::{Deserialize, Serialize};

use super::core::outward_normal;
use super::{SafetyHull, TOUCH_TOLERANCE};
use crate::{
    DirectedCircle, GeometryError, HullTangentError, Line, Rotation, Segment, Tangent,
    tangent_directed,
};

/// Angle (radians) under which a boundary arc counts as empty rather than a full turn, when
/// rounding puts a tangent point a hair past the end of its corner arc.
pub const WRAP_ANGLE_TOLERANCE: f64 = 1e-9;

/// Relative difference (times `1 +` the largest coordinate) under which two candidate tangents
/// support a hull equally well, as when a tangent runs along an edge and touches two corners.
const TIE_TOLERANCE: f64 = 1e-10;

/// A tangent between a directed circle and a safety hull travelled in a rotation.
///
/// `corner` is the hull corner whose corner circle the tangent touches; continue with
/// [`SafetyHull::wrap`] from (or to) `corner` at the tangent's angle on it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HullTangent {
    /// The tangent segment. For [`tangent_circle_hull`], `arrive_angle` is the polar angle on the
    /// corner circle; for [`tangent_hull_circle`], `depart_angle` is.
    pub tangent: Tangent,
    /// Index of the corner circle the tangent touches.
    pub corner: usize,
}

/// A tangent from one safety hull to another, each travelled in its rotation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HullHullTangent {
    /// The tangent segment: `depart_angle` on the first hull's corner circle `from_corner`,
    /// `arrive_angle` on the second hull's corner circle `to_corner`.
    pub tangent: Tangent,
    /// Corner of the first hull the tangent leaves.
    pub from_corner: usize,
    /// Corner of the second hull the tangent joins.
    pub to_corner: usize,
}

impl SafetyHull {
    /// Corner circle `corner` travelled in `rotation`: a hull travelled in a rotation is the ring
    /// of its corner circles in that rotation.
    ///
    /// # Errors
    /// [`GeometryError::CornerOutOfRange`] for an index past the corners.
    pub fn corner_circle(
        &self,
        corner: usize,
        rotation: Rotation,
    ) -> Result<DirectedCircle, GeometryError> {
        let center = *self
            .corners
            .get(corner)
            .ok_or(GeometryError::CornerOutOfRange {
                corner,
                n_corners: self.corners.len(),
            })?;
        Ok(DirectedCircle {
            center,
            radius: self.corner_radius,
            rotation,
        })
    }

    /// The corner visited after `corner` when travelling in `rotation` (counter-clockwise is
    /// the corners' order).
    pub fn next_corner(&self, corner: usize, rotation: Rotation) -> usize {
        let n = self.corners.len().max(1);
        match rotation {
            Rotation::CounterClockwise => (corner + 1) % n,
            Rotation::Clockwise => (corner + n - 1) % n,
        }
    }

    /// Polar angle (on its corner circle) where the boundary travelled in `rotation` leaves
    /// `corner` along the edge to [`SafetyHull::next_corner`]; `None` for a one-corner hull or a
    /// bad index.
    pub fn exit_angle(&self, corner: usize, rotation: Rotation) -> Option<f64> {
        let n = self.corners.len();
        if n < 2 || corner >= n {
            return None;
        }
        let next = self.next_corner(corner, rotation);
        let normal = match rotation {
            Rotation::CounterClockwise => outward_normal(self.corners[corner], self.corners[next]),
            Rotation::Clockwise => outward_normal(self.corners[next], self.corners[corner]),
        };
        Some(normal.y.atan2(normal.x))
    }

    /// Polar angle where the boundary travelled in `rotation` arrives at `corner` from the
    /// previous corner; `None` for a one-corner hull or a bad index.
    pub fn entry_angle(&self, corner: usize, rotation: Rotation) -> Option<f64> {
        let n = self.corners.len();
        if n < 2 || corner >= n {
            return None;
        }
        let previous = self.next_corner(corner, rotation.reversed());
        self.exit_angle(previous, rotation)
    }

    /// The boundary path travelled in `rotation` from the point at polar angle `from_angle` on
    /// corner circle `from_corner` to the point at `to_angle` on `to_corner`.
    ///
    /// # Returns
    /// Corner arc, edge, corner arc, …: every arc has radius `corner_radius`, every edge is the
    /// outer tangent of consecutive equal corner circles, and consecutive pieces join with zero
    /// position and heading gaps. Empty arcs are left out. When `from_corner == to_corner` and
    /// `to_angle` comes before the corner's exit, the path is one arc; otherwise it goes once
    /// round the hull. The angles should lie on their corner's boundary arc (tangent points do);
    /// one rounded a hair past its arc's end counts as on it (a corner arc spans at most a half
    /// turn, so no such angle yields a loop round the corner circle; on a one-corner hull the
    /// margin is [`WRAP_ANGLE_TOLERANCE`]).
    ///
    /// # Errors
    /// [`GeometryError::CornerOutOfRange`] for a corner index past the corners.
    ///
    /// # Examples
    /// ```
    /// use datamule_geometry::{safety_hull, Path, Rotation};
    /// use glam::DVec2;
    /// let square = [DVec2::new(0.0, 0.0), DVec2::new(4.0, 0.0), DVec2::new(4.0, 4.0), DVec2::new(0.0, 4.0)];
    /// let hull = safety_hull(&square, 1.0, 1.0)?; // corners are the square's vertices
    /// // From the bottom of corner 0 to the right of corner 1, counter-clockwise:
    /// let wrap = hull.wrap(Rotation::CounterClockwise, 0, -std::f64::consts::FRAC_PI_2, 1, 0.0)?;
    /// let path = Path::new(wrap);
    /// assert_eq!(path.segments.len(), 2); // the bottom edge, then a quarter arc round corner 1
    /// assert!((path.length() - (4.0 + std::f64::consts::FRAC_PI_2)).abs() < 1e-12);
    /// assert!(path.max_heading_gap() < 1e-12);
    /// # Ok::<(), datamule_geometry::GeometryError>(())
    /// ```
    pub fn wrap(
        &self,
        rotation: Rotation,
        from_corner: usize,
        from_angle: f64,
        to_corner: usize,
        to_angle: f64,
    ) -> Result<Vec<Segment>, GeometryError> {
        let first = self.corner_circle(from_corner, rotation)?;
        self.corner_circle(to_corner, rotation)?;
        let n = self.corners.len();
        let mut segments = Vec::new();
        let (Some(first_exit), true) = (self.exit_angle(from_corner, rotation), n >= 2) else {
            // One corner: the hull is its corner circle.
            let sweep = boundary_sweep(&first, from_angle, to_angle);
            if sweep > 0.0 {
                segments.push(Segment::Arc(first.arc(from_angle, sweep)));
            }
            return Ok(segments);
        };
        let push_arc = |corner: usize,
                        from: f64,
                        to: f64,
                        out: &mut Vec<Segment>|
         -> Result<(), GeometryError> {
            let circle = self.corner_circle(corner, rotation)?;
            let sweep = self.corner_arc_sweep(corner, rotation, from, to);
            if sweep > 0.0 {
                out.push(Segment::Arc(circle.arc(from, sweep)));
            }
            Ok(())
        };
        if from_corner == to_corner
            && boundary_sweep(&first, from_angle, to_angle)
                <= self.corner_arc_sweep(from_corner, rotation, from_angle, first_exit)
                    + WRAP_ANGLE_TOLERANCE
        {
            push_arc(from_corner, from_angle, to_angle, &mut segments)?;
            return Ok(segments);
        }
        let mut corner = from_corner;
        let mut angle = from_angle;
        // At most a full loop: n edges.
        for _ in 0..n {
            let circle = self.corner_circle(corner, rotation)?;
            let exit = self.exit_angle(corner, rotation).unwrap_or(angle);
            push_arc(corner, angle, exit, &mut segments)?;
            let next = self.next_corner(corner, rotation);
            let next_circle = self.corner_circle(next, rotation)?;
            let entry = self.entry_angle(next, rotation).unwrap_or(exit);
            segments.push(Segment::Line(Line {
                from: circle.point_at(exit),
                to: next_circle.point_at(entry),
            }));
            corner = next;
            angle = entry;
            if corner == to_corner {
                push_arc(corner, angle, to_angle, &mut segments)?;
                break;
            }
        }
        Ok(segments)
    }

    /// The sweep from `from` to `to` on the boundary arc of `corner` (a hull of two or more
    /// corners). The arc spans the corner's exterior angle (at most a half turn), so a sweep
    /// beyond halfway between that and a full turn means `to` lies a hair *before* `from`
    /// (rounding at an arc's end) and counts as 0.
    fn corner_arc_sweep(&self, corner: usize, rotation: Rotation, from: f64, to: f64) -> f64 {
        let (Some(entry), Some(exit)) = (
            self.entry_angle(corner, rotation),
            self.exit_angle(corner, rotation),
        ) else {
            return 0.0;
        };
        let sign = rotation.sign();
        let exterior = crate::normalize_angle(sign * (exit - entry));
        let sweep = crate::normalize_angle(sign * (to - from));
        if sweep > exterior + 0.5 * (std::f64::consts::TAU - exterior) {
            0.0
        } else {
            sweep
        }
    }
}

/// The direction-correct tangent from the directed circle `from` onto `hull` travelled in
/// `rotation` (paper, Algorithm 4: an arrival tangent point).
///
/// # Returns
/// The tangent to the corner circle whose line supports the hull: the line touches the hull and
/// does not enter it, with the hull on the `rotation` side of the direction of travel. When the
/// line runs along an edge (two corners qualify), the nearer corner is chosen.
///
/// # Errors
/// [`HullTangentError::Overlap`] when the rotations differ and the circle overlaps the hull;
/// [`HullTangentError::Containment`] when the rotations agree and one contains the other;
/// [`HullTangentError::NoSupportingTangent`] when no candidate stays out of the hull (a
/// numerically degenerate configuration, or a hull without corners).
///
/// # Algorithm
/// For each corner `i`, take [`tangent_directed`] from `from` to corner circle `i` in `rotation`
/// and measure how far the other corner circles reach across its line; keep the candidate that
/// no corner circle crosses (within [`TOUCH_TOLERANCE`]).
///
/// # Examples
/// ```
/// use datamule_geometry::{safety_hull, tangent_circle_hull, DirectedCircle, Rotation, Segment};
/// use glam::DVec2;
/// let hull = safety_hull(&[DVec2::new(10.0, -1.0), DVec2::new(10.0, 1.0)], 1.0, 1.0)?;
/// let start = DirectedCircle::new(DVec2::ZERO, 2.0, Rotation::CounterClockwise)?;
/// let arrival = tangent_circle_hull(&start, &hull, Rotation::CounterClockwise)?;
/// assert!(!hull.enters(&Segment::Line(arrival.tangent.line)));
/// // The robot arrives at the bottom corner, which is corner circle `arrival.corner`.
/// assert_eq!(hull.corners[arrival.corner], DVec2::new(10.0, -1.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn tangent_circle_hull(
    from: &DirectedCircle,
    hull: &SafetyHull,
    rotation: Rotation,
) -> Result<HullTangent, HullTangentError> {
    check_circle_hull(from, hull, from.rotation != rotation)?;
    let candidates = (0..hull.corners.len()).filter_map(|corner| {
        let target = hull.corner_circle(corner, rotation).ok()?;
        let tangent = tangent_directed(from, &target).ok()?;
        let violation = support_violation(hull, &target, tangent.arrive_angle);
        Some((tangent, violation, HullTangent { tangent, corner }))
    });
    best(candidates)
}

/// The direction-correct tangent from `hull` travelled in `rotation` to the directed circle `to`
/// (paper, Algorithm 4: a departure tangent point).
///
/// # Returns
/// As [`tangent_circle_hull`], with the tangent leaving corner circle `corner` at
/// `tangent.depart_angle`; when two corners qualify the later one (shorter line) is chosen.
///
/// # Errors
/// As [`tangent_circle_hull`].
pub fn tangent_hull_circle(
    hull: &SafetyHull,
    rotation: Rotation,
    to: &DirectedCircle,
) -> Result<HullTangent, HullTangentError> {
    check_circle_hull(to, hull, to.rotation != rotation)?;
    let candidates = (0..hull.corners.len()).filter_map(|corner| {
        let source = hull.corner_circle(corner, rotation).ok()?;
        let tangent = tangent_directed(&source, to).ok()?;
        let violation = support_violation(hull, &source, tangent.depart_angle);
        Some((tangent, violation, HullTangent { tangent, corner }))
    });
    best(candidates)
}

/// The direction-correct tangent from hull `a` travelled in `rotation_a` to hull `b` travelled
/// in `rotation_b`: the line supports both hulls.
///
/// # Errors
/// [`HullTangentError::Overlap`] when the rotations differ and the hulls overlap;
/// [`HullTangentError::Containment`] when the rotations agree and one hull contains the other;
/// [`HullTangentError::NoSupportingTangent`] otherwise when no candidate stays out of both.
pub fn tangent_hull_hull(
    a: &SafetyHull,
    rotation_a: Rotation,
    b: &SafetyHull,
    rotation_b: Rotation,
) -> Result<HullHullTangent, HullTangentError> {
    let gap = a.core().distance_to_core(&b.core()) - a.corner_radius - b.corner_radius;
    if rotation_a != rotation_b && gap < -TOUCH_TOLERANCE {
        return Err(HullTangentError::Overlap { gap });
    }
    if rotation_a == rotation_b && (inside(a, b) || inside(b, a)) {
        return Err(HullTangentError::Containment);
    }
    let candidates = (0..a.corners.len()).flat_map(|from_corner| {
        (0..b.corners.len()).filter_map(move |to_corner| {
            let source = a.corner_circle(from_corner, rotation_a).ok()?;
            let target = b.corner_circle(to_corner, rotation_b).ok()?;
            let tangent = tangent_directed(&source, &target).ok()?;
            let violation = support_violation(a, &source, tangent.depart_angle)
                .max(support_violation(b, &target, tangent.arrive_angle));
            Some((
                tangent,
                violation,
                HullHullTangent {
                    tangent,
                    from_corner,
                    to_corner,
                },
            ))
        })
    });
    best(candidates)
}

/// The sweep travelled on `circle` from `from` to `to`, with a hair short of a full turn read as
/// no turn at all.
fn boundary_sweep(circle: &DirectedCircle, from: f64, to: f64) -> f64 {
    let sweep = circle.sweep_to(from, to);
    if sweep > std::f64::consts::TAU - WRAP_ANGLE_TOLERANCE {
        0.0
    } else {
        sweep
    }
}

/// How far the hull's corner circles reach across the tangent line of `circle` (one of them)
/// at polar angle `angle`, to the side away from the hull; ≤ 0 for a supporting line.
fn support_violation(hull: &SafetyHull, circle: &DirectedCircle, angle: f64) -> f64 {
    let pose = circle.pose_at(angle);
    let inward = circle.rotation.sign() * pose.direction().perp();
    hull.corners
        .iter()
        .map(|corner| hull.corner_radius - inward.dot(*corner - pose.position))
        .fold(f64::NEG_INFINITY, f64::max)
}

fn check_circle_hull(
    circle: &DirectedCircle,
    hull: &SafetyHull,
    crossing: bool,
) -> Result<(), HullTangentError> {
    let centre_distance = hull.signed_distance(circle.center);
    let gap = centre_distance - circle.radius;
    if crossing && gap < -TOUCH_TOLERANCE {
        return Err(HullTangentError::Overlap { gap });
    }
    let circle_inside_hull = centre_distance + circle.radius <= TOUCH_TOLERANCE;
    let hull_inside_circle = !hull.corners.is_empty()
        && hull.corners.iter().all(|corner| {
            corner.distance(circle.center) + hull.corner_radius <= circle.radius + TOUCH_TOLERANCE
        });
    if !crossing && (circle_inside_hull || hull_inside_circle) {
        return Err(HullTangentError::Containment);
    }
    Ok(())
}

/// Whether hull `b` lies inside hull `a`.
fn inside(a: &SafetyHull, b: &SafetyHull) -> bool {
    !b.corners.is_empty()
        && b.corners
            .iter()
            .all(|corner| a.signed_distance(*corner) + b.corner_radius <= TOUCH_TOLERANCE)
}

/// The candidate with the smallest violation (ties within rounding broken by the shorter line),
/// or the error naming the smallest violation when even that one enters a hull.
fn best<T>(candidates: impl Iterator<Item = (Tangent, f64, T)>) -> Result<T, HullTangentError> {
    let candidates: Vec<(Tangent, f64, T)> = candidates.collect();
    let smallest_violation = candidates
        .iter()
        .map(|(_, violation, _)| *violation)
        .fold(f64::INFINITY, f64::min);
    if smallest_violation > TOUCH_TOLERANCE {
        return Err(HullTangentError::NoSupportingTangent {
            violation: smallest_violation,
        });
    }
    let mut chosen: Option<(f64, T)> = None;
    for (tangent, violation, value) in candidates {
        let scale = 1.0
            + tangent
                .line
                .from
                .abs()
                .max_element()
                .max(tangent.line.to.abs().max_element());
        if violation <= smallest_violation + TIE_TOLERANCE * scale {
            let length = tangent.line.length();
            if chosen.as_ref().is_none_or(|(best, _)| length < *best) {
                chosen = Some((length, value));
            }
        }
    }
    chosen
        .map(|(_, value)| value)
        .ok_or(HullTangentError::NoSupportingTangent {
            violation: smallest_violation,
        })
}
