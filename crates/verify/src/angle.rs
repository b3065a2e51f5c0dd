//! The verifier's own angle helpers (radians) and the sign of a rotation as the scenario file
//! writes it.

use std::f64::consts::{PI, TAU};

use datamule_format::RotationSpec;

/// Maps any finite angle to `[0, 2π)` (NaN stays NaN).
///
/// # Examples
/// ```
/// use datamule_verify::angle::normalize_angle;
/// use std::f64::consts::PI;
/// assert!((normalize_angle(-PI / 2.0) - 1.5 * PI).abs() < 1e-12);
/// assert_eq!(normalize_angle(2.0 * PI), 0.0);
/// ```
pub fn normalize_angle(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(TAU);
    // `rem_euclid` returns exactly 2π for tiny negative inputs.
    if wrapped >= TAU { 0.0 } else { wrapped }
}

/// The signed difference `a − b` wrapped to `(−π, π]`.
///
/// # Examples
/// ```
/// use datamule_verify::angle::angle_difference;
/// use std::f64::consts::TAU;
/// assert!((angle_difference(0.1, TAU - 0.1) - 0.2).abs() < 1e-12);
/// ```
pub fn angle_difference(a: f64, b: f64) -> f64 {
    let difference = normalize_angle(a - b);
    if difference > PI {
        difference - TAU
    } else {
        difference
    }
}

/// `+1` for counter-clockwise (the paper's positive direction), `−1` for clockwise.
pub fn rotation_sign(rotation: RotationSpec) -> f64 {
    match rotation {
        RotationSpec::CounterClockwise => 1.0,
        RotationSpec::Clockwise => -1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_wrap_to_the_short_way_round() {
        assert!((angle_difference(-3.0, 3.0) - (TAU - 6.0)).abs() < 1e-12);
        assert_eq!(angle_difference(PI, 0.0), PI);
        assert_eq!(angle_difference(0.0, PI), PI);
        assert!(angle_difference(f64::NAN, 0.0).is_nan());
        assert_eq!(normalize_angle(-1e-300), 0.0);
    }

    #[test]
    fn rotation_signs() {
        assert_eq!(rotation_sign(RotationSpec::CounterClockwise), 1.0);
        assert_eq!(rotation_sign(RotationSpec::Clockwise), -1.0);
    }
}
