//! Safety hulls of obstacles (paper §2.2, Definition 2): construction, queries and tangents.
//!
//! A [`SafetyHull`] is the convex hull of equal *corner circles* of radius `Rmin`: its boundary
//! is made of corner arcs (radius exactly `Rmin`, so curvature `1 / Rmin`) joined by straight
//! edges, the outer common tangents of consecutive corner circles. It contains the obstacle
//! grown by `d_safe`.

mod build;
mod core;
pub(crate) mod index;
mod merge;
mod query;
mod tangent;
mod unique;

use glam::DVec2;
use serde::{Deserialize, Serialize};

pub use build::{
    MAX_MITRE_TURN, POINT_MERGE_TOLERANCE, convex_hull_ccw, safety_hull, safety_hulls,
};
pub use index::{HullIndex, MAX_INDEXED_COORDINATE};
pub use tangent::{
    HullHullTangent, HullTangent, WRAP_ANGLE_TOLERANCE, tangent_circle_hull, tangent_hull_circle,
    tangent_hull_hull,
};

/// How far (metres) a path may reach into a hull's interior and still count as outside.
///
/// Touching a hull's boundary, as a tangent or a wrap around it does, is allowed; rounding makes
/// such paths graze the boundary by about `1e-12` of the field size, far below this tolerance.
pub const TOUCH_TOLERANCE: f64 = 1e-6;

/// The safety convex hull of one obstacle (or of several merged ones), paper Definition 2.
///
/// The shape is `conv(corners) ⊕ disc(corner_radius)`: the convex hull of the corner circles.
/// Its boundary is corner arcs of radius `corner_radius` (= `Rmin`) and straight edges, so a
/// Dubins car can drive around it, and it contains `conv(obstacle) ⊕ disc(d_safe)`, so
/// everything on or outside it keeps at least `d_safe` from the obstacle.
///
/// Build one with [`safety_hull`] or [`safety_hulls`]; the fields are public for reading. If you
/// edit them, keep `corners` a strictly convex counter-clockwise polygon.
///
/// # Examples
/// ```
/// use datamule_geometry::safety_hull;
/// use glam::DVec2;
/// let square = [DVec2::new(0.0, 0.0), DVec2::new(4.0, 0.0), DVec2::new(4.0, 4.0), DVec2::new(0.0, 4.0)];
/// let hull = safety_hull(&square, 3.0, 2.0)?;
/// assert_eq!(hull.corners.len(), 4);
/// // The corners are the square offset (mitred) by d_safe − Rmin = 1.
/// assert!(hull.corners.contains(&DVec2::new(-1.0, -1.0)));
/// // A point 3 m left of the obstacle's edge lies on the hull's boundary.
/// assert!(hull.signed_distance(DVec2::new(-3.0, 2.0)).abs() < 1e-12);
/// # Ok::<(), datamule_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SafetyHull {
    /// Centres of the corner circles: a strictly convex counter-clockwise polygon with at least
    /// one point (one point for a lone point obstacle with `d_safe ≤ Rmin`, two for a segment).
    pub corners: Vec<DVec2>,
    /// Radius of every corner circle, the minimum turning radius `Rmin`.
    pub corner_radius: f64,
    /// The convex hull of the obstacle's points, counter-clockwise without repeated or collinear
    /// points (one point, two points for a segment, or a polygon).
    pub obstacle: Vec<DVec2>,
    /// The safety distance the hull keeps from the obstacle.
    pub d_safe: f64,
    /// Indices of the input obstacles this hull covers, ascending (`[0]` from [`safety_hull`]).
    pub sources: Vec<usize>,
}
