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
    /// An obstacle of a list has no points: give each obstacle at least one vertex.
    #[error("obstacle {number} has no points", number = .obstacle + 1)]
    EmptyObstacleAt {
        /// Index of the obstacle in the input list.
        obstacle: usize,
    },
    /// A coordinate of an obstacle point is NaN or infinite: pass finite coordinates.
    #[error(
        "point {point_number} of obstacle {obstacle_number} has a non-finite coordinate ({value})",
        point_number = .point + 1,
        obstacle_number = .obstacle + 1
    )]
    ObstacleNotFinite {
        /// Index of the obstacle in the input list (0 for [`crate::safety_hull`]).
        obstacle: usize,
        /// Index of the point inside the obstacle.
        point: usize,
        /// The offending coordinate.
        value: f64,
    },
    /// A corner index is not one of the hull's corners: use `0..hull.corners.len()`.
    #[error("corner {corner} is out of range (the hull has {n_corners} corners)")]
    CornerOutOfRange {
        /// The offending index.
        corner: usize,
        /// How many corners the hull has.
        n_corners: usize,
    },
}

/// Why a tangent between a directed circle and a safety hull (or two hulls) does not exist.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HullTangentError {
    /// The circle (or the other hull) overlaps the hull, so no crossing tangent exists (opposite
    /// rotations): pick equal rotations or move the circle away from the obstacle.
    #[error("shapes overlap (gap {gap} < 0), so no crossing tangent exists")]
    Overlap {
        /// Distance between the shapes' boundaries, negative when they overlap.
        gap: f64,
    },
    /// One shape contains the other, so no outer tangent exists (equal rotations): move the
    /// circle out of the hull.
    #[error("one shape contains the other, so no outer tangent exists")]
    Containment,
    /// No corner circle gives a tangent that stays outside the hull (numerically degenerate
    /// input, for example a circle that touches the hull along an arc).
    #[error("no supporting tangent found (smallest violation {violation})")]
    NoSupportingTangent {
        /// How far the best candidate line entered a hull.
        violation: f64,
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
    /// A centre, or the distance between the centres, is so large (beyond about 1e154 m) that
    /// its square overflows `f64`: keep coordinates within a field of sensible size.
    #[error("circle centres too far out for f64 arithmetic (largest coordinate {largest:e} m)")]
    TooFar {
        /// The largest absolute centre coordinate.
        largest: f64,
    },
}
