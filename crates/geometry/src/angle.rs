//! Angle helpers: normalisation and signed differences, in radians.

use std::f64::consts::{PI, TAU};

/// Maps any finite angle to `[0, 2π)`.
///
/// # Examples
/// ```
/// use datamule_geometry::normalize_angle;
/// assert!((normalize_angle(-std::f64::consts::FRAC_PI_2) - 1.5 * std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn normalize_angle(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(TAU);
    // `rem_euclid` can return exactly TAU for tiny negative inputs.
    if wrapped >= TAU { 0.0 } else { wrapped }
}

/// The signed difference `a - b` wrapped to `(-π, π]`.
///
/// # Examples
/// ```
/// use datamule_geometry::angle_difference;
/// assert!((angle_difference(0.1, 2.0 * std::f64::consts::PI - 0.1) - 0.2).abs() < 1e-12);
/// ```
pub fn angle_difference(a: f64, b: f64) -> f64 {
    let diff = normalize_angle(a - b);
    if diff > PI { diff - TAU } else { diff }
}

/// The heading (angle of the direction) of a non-zero vector, in `(-π, π]`.
pub fn heading_of(direction: glam::DVec2) -> f64 {
    direction.y.atan2(direction.x)
}
