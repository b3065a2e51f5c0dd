//! Common tangents of two circles and the direction-correct tangent of two directed circles.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{DirectedCircle, Line, Rotation, TangentError};

/// Relative tolerance under which two centres count as coincident.
pub const CONCENTRIC_TOLERANCE: f64 = 1e-12;

/// A tangent segment that leaves one directed circle and joins another.
///
/// `line.from` lies on the first circle at polar angle `depart_angle`; `line.to` lies on the
/// second circle at polar angle `arrive_angle`. The line's direction equals the heading of both
/// circles at those angles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tangent {
    /// The straight segment.
    pub line: Line,
    /// Polar angle of the departure point on the first circle.
    pub depart_angle: f64,
    /// Polar angle of the arrival point on the second circle.
    pub arrive_angle: f64,
}

/// The direction-correct tangent from `from` to `to` (paper, Algorithm 3 step 1).
///
/// The robot leaves `from` travelling in `from.rotation` and joins `to` travelling in
/// `to.rotation`: an outer tangent for equal rotations, an inner one for opposite rotations.
/// Externally touching circles with opposite rotations (or internally touching ones with equal
/// rotations) give a zero-length tangent at the touching point.
///
/// # Errors
/// [`TangentError::Concentric`] when the centres coincide, [`TangentError::Containment`] when
/// one circle lies inside the other (equal rotations), [`TangentError::Overlap`] when the circles
/// overlap (opposite rotations), [`TangentError::TooFar`] when a centre or their distance is
/// beyond about 1e154 m (its square overflows `f64`).
///
/// # Algorithm
/// With `n_a`, `n_b` the unit radii at the tangent points and `u` the unit direction, heading
/// continuity forces `n = -s·perp(u)` on each circle (`s` = ±1 its rotation). Writing
/// `w = perp(u)` and `D = c_b - c_a`, the segment condition `c_b + r_b n_b - c_a - r_a n_a = L u`
/// gives `D·w = -(s_a r_a - s_b r_b)` and `L = D·u > 0`, which has one solution.
///
/// # Examples
/// ```
/// use datamule_geometry::{tangent_directed, DirectedCircle, Rotation};
/// use glam::DVec2;
/// let a = DirectedCircle::new(DVec2::ZERO, 1.0, Rotation::CounterClockwise)?;
/// let b = DirectedCircle::new(DVec2::new(10.0, 0.0), 1.0, Rotation::CounterClockwise)?;
/// let tangent = tangent_directed(&a, &b)?;
/// // Counter-clockwise circles side by side: the robot drives along the bottom, y = -1.
/// assert!((tangent.line.from - DVec2::new(0.0, -1.0)).length() < 1e-12);
/// assert!((tangent.line.to - DVec2::new(10.0, -1.0)).length() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn tangent_directed(
    from: &DirectedCircle,
    to: &DirectedCircle,
) -> Result<Tangent, TangentError> {
    let offset = to.center - from.center;
    let distance = offset.length();
    let scale = 1.0 + from.center.length().max(to.center.length());
    // Beyond about 1e154 m the squared lengths overflow (the tolerance below would become
    // infinite and report every pair as concentric).
    if distance == f64::INFINITY || scale == f64::INFINITY {
        return Err(TangentError::TooFar {
            largest: from
                .center
                .abs()
                .max_element()
                .max(to.center.abs().max_element()),
        });
    }
    if distance <= CONCENTRIC_TOLERANCE * scale {
        return Err(TangentError::Concentric {
            center: from.center,
        });
    }
    let sign_from = from.rotation.sign();
    let sign_to = to.rotation.sign();
    let offset_term = sign_from * from.radius - sign_to * to.radius;
    let limit = offset_term.abs();
    // Allow a touching configuration within rounding error.
    let touching_tolerance = 1e-12 * (distance + limit);
    if distance + touching_tolerance < limit {
        return Err(if from.rotation == to.rotation {
            TangentError::Containment { distance, limit }
        } else {
            TangentError::Overlap { distance, limit }
        });
    }
    let axis = offset / distance;
    let cos_phi = (-offset_term / distance).clamp(-1.0, 1.0);
    let sin_phi = (1.0 - cos_phi * cos_phi).max(0.0).sqrt();
    // w = cos φ · axis + sin φ · perp(axis); u = -perp(w).
    let normal = cos_phi * axis + sin_phi * axis.perp();
    let direction = -normal.perp();
    let radial_from = -sign_from * normal;
    let radial_to = -sign_to * normal;
    let start = from.center + from.radius * radial_from;
    let end = to.center + to.radius * radial_to;
    debug_assert!(direction.dot(end - start) >= -1e-9 * (1.0 + distance));
    Ok(Tangent {
        line: Line {
            from: start,
            to: end,
        },
        depart_angle: radial_from.y.atan2(radial_from.x),
        arrive_angle: radial_to.y.atan2(radial_to.x),
    })
}

/// The two outer common tangents of two circles (centres and radii), or an error when one
/// contains the other.
///
/// The first is the one travelled by two counter-clockwise circles, the second by two clockwise
/// ones (each reversed is the same line travelled back).
///
/// # Errors
/// [`TangentError::Concentric`] or [`TangentError::Containment`].
pub fn outer_tangents_circle_circle(
    a: (DVec2, f64),
    b: (DVec2, f64),
) -> Result<[Tangent; 2], TangentError> {
    use Rotation::{Clockwise, CounterClockwise};
    Ok([
        tangent_directed(
            &directed(a, CounterClockwise),
            &directed(b, CounterClockwise),
        )?,
        tangent_directed(&directed(a, Clockwise), &directed(b, Clockwise))?,
    ])
}

/// The two inner common tangents of two disjoint circles, or an error when they overlap.
///
/// The first leaves `a` counter-clockwise and joins `b` clockwise; the second the other way.
///
/// # Errors
/// [`TangentError::Concentric`] or [`TangentError::Overlap`].
pub fn inner_tangents_circle_circle(
    a: (DVec2, f64),
    b: (DVec2, f64),
) -> Result<[Tangent; 2], TangentError> {
    use Rotation::{Clockwise, CounterClockwise};
    Ok([
        tangent_directed(&directed(a, CounterClockwise), &directed(b, Clockwise))?,
        tangent_directed(&directed(a, Clockwise), &directed(b, CounterClockwise))?,
    ])
}

/// Every common tangent that exists: up to two outer and two inner ones.
pub fn common_tangents(a: (DVec2, f64), b: (DVec2, f64)) -> Vec<Tangent> {
    let mut tangents = Vec::with_capacity(4);
    if let Ok(outer) = outer_tangents_circle_circle(a, b) {
        tangents.extend(outer);
    }
    if let Ok(inner) = inner_tangents_circle_circle(a, b) {
        tangents.extend(inner);
    }
    tangents
}

/// A circle given as (centre, radius) travelled in `rotation`.
fn directed((center, radius): (DVec2, f64), rotation: Rotation) -> DirectedCircle {
    DirectedCircle {
        center,
        radius,
        rotation,
    }
}
