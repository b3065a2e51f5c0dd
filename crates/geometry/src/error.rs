//! Typed errors of the geometry crate.

use glam::DVec2;

/// Why a geometric construction could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// A coordinate or length is NaN or infinite: pass finite numbers.
    #[error("{what} is not finite ({value})")]
    NotFinite {
        /// Which quantity was bad.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A radius is zero or negative: radii must be strictly positive.
    #[error("radius must be positive, got {radius}")]
    NonPositiveRadius {
        /// The offending radius.
        radius: f64,
    },
    /// An obstacle has no points: give at least one vertex.
    #[error("obstacle has no points")]
    EmptyObstacle,
    /// A distance parameter (for example `d_safe`) is negative or not finite.
    #[error("{what} must be a finite non-negative number, got {value}")]
    InvalidDistance {
        /// Which parameter was bad.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
}

/// Why the direction-correct tangent of two directed circles does not exist.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TangentError {
    /// The circles share their centre: no common tangent is defined.
    #[error("circles are concentric at ({x}, {y})", x = center.x, y = center.y)]
    Concentric {
        /// The shared centre.
        center: DVec2,
    },
    /// One circle lies inside the other, so no outer tangent exists (equal rotations).
    #[error(
        "one circle contains the other (centre distance {distance} < radius difference {limit})"
    )]
    Containment {
        /// Distance between the centres.
        distance: f64,
        /// `|r_a - r_b|`.
        limit: f64,
    },
    /// The circles overlap, so no inner tangent exists (opposite rotations).
    #[error("circles overlap (centre distance {distance} < radius sum {limit})")]
    Overlap {
        /// Distance between the centres.
        distance: f64,
        /// `r_a + r_b`.
        limit: f64,
    },
}
