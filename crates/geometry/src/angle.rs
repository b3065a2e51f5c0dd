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
    // Within one turn of zero, `angle % TAU` is `angle` itself (the remainder is exact), so
    // `rem_euclid` is one conditional addition: the same bits without the software `fmod`.
    let wrapped = if angle.abs() < TAU {
        if angle < 0.0 { angle + TAU } else { angle }
    } else {
        angle.rem_euclid(TAU)
    };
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

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The reference: `rem_euclid` everywhere, as before the one-turn shortcut.
    fn by_rem_euclid(angle: f64) -> f64 {
        let wrapped = angle.rem_euclid(TAU);
        if wrapped >= TAU { 0.0 } else { wrapped }
    }

    #[test]
    fn shortcut_keeps_the_edge_cases_bit_for_bit() {
        for angle in [
            0.0,
            -0.0,
            -1e-300,
            -1e-17,
            TAU,
            -TAU,
            TAU.next_down(),
            -TAU.next_down(),
        ] {
            assert_eq!(
                normalize_angle(angle).to_bits(),
                by_rem_euclid(angle).to_bits(),
                "{angle:e}"
            );
        }
    }

    proptest! {
        #[test]
        fn shortcut_equals_rem_euclid(angle in -20.0f64..20.0, scale in prop::sample::select(vec![1.0, 1e-12, 1e3])) {
            let angle = angle * scale;
            prop_assert_eq!(normalize_angle(angle).to_bits(), by_rem_euclid(angle).to_bits());
        }
    }
}
