//! Queries on a safety hull: signed distance, containment, whether a path piece enters it,
//! clearance to the raw obstacle, bounding box.

use glam::DVec2;

use super::core::{Core, distance_point_arc, distance_point_segment};
use super::{SafetyHull, TOUCH_TOLERANCE};
use crate::Segment;

impl SafetyHull {
    /// Signed distance from `p` to the hull's boundary: negative inside, positive outside.
    ///
    /// Exact: the distance to the corner polygon (per-edge point–segment distances, or the
    /// largest signed edge-line distance inside) minus the corner radius.
    ///
    /// # Examples
    /// ```
    /// use datamule_geometry::safety_hull;
    /// use glam::DVec2;
    /// let hull = safety_hull(&[DVec2::ZERO, DVec2::new(10.0, 0.0)], 1.0, 1.0)?;
    /// assert!((hull.signed_distance(DVec2::new(5.0, 3.0)) - 2.0).abs() < 1e-12);
    /// assert!((hull.signed_distance(DVec2::new(5.0, 0.0)) + 1.0).abs() < 1e-12);
    /// # Ok::<(), datamule_geometry::GeometryError>(())
    /// ```
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        self.core().signed_distance_to_point(p) - self.corner_radius
    }

    /// How deep (metres) a path may reach into this hull and still count as outside:
    /// [`TOUCH_TOLERANCE`], scaled down with the corner radius (`Rmin`) below one metre, so a
    /// field of micrometre robots is held to the same relative tolerance as the verifier's.
    ///
    /// ```
    /// use datamule_geometry::{TOUCH_TOLERANCE, safety_hull};
    /// use glam::DVec2;
    /// let metres = safety_hull(&[DVec2::ZERO], 4.0, 1.0)?;
    /// let micro = safety_hull(&[DVec2::ZERO], 1e-6, 1e-6)?;
    /// assert_eq!(metres.touch_tolerance(), TOUCH_TOLERANCE);
    /// assert_eq!(micro.touch_tolerance(), TOUCH_TOLERANCE * 1e-6);
    /// # Ok::<(), datamule_geometry::GeometryError>(())
    /// ```
    pub fn touch_tolerance(&self) -> f64 {
        TOUCH_TOLERANCE * self.corner_radius.min(1.0)
    }

    /// Whether `p` lies inside the hull deeper than [`Self::touch_tolerance`] (points on the
    /// boundary are outside).
    pub fn contains_point(&self, p: DVec2) -> bool {
        self.signed_distance(p) < -self.touch_tolerance()
    }

    /// How deep (metres) the piece reaches into the hull: the largest `−signed_distance` over its
    /// points, or 0 when it stays outside.
    ///
    /// Exact for lines (per-edge segment–segment distances, and the exact depth inside) and arcs
    /// (arc–segment distances to every edge, any sweep, full circles included).
    pub fn penetration(&self, piece: &Segment) -> f64 {
        if self.clearly_misses(piece) {
            return 0.0;
        }
        (self.corner_radius - min_signed(&self.core(), piece)).max(0.0)
    }

    /// Whether the piece gets deeper than [`Self::touch_tolerance`] into the hull (paper,
    /// Definition 1 condition 2). A tangent or a wrap that only touches the boundary does not enter.
    ///
    /// # Examples
    /// ```
    /// use datamule_geometry::{safety_hull, Line, Segment};
    /// use glam::DVec2;
    /// let hull = safety_hull(&[DVec2::ZERO], 1.0, 1.0)?; // a disc of radius 1
    /// let grazing = Segment::Line(Line { from: DVec2::new(-5.0, 1.0), to: DVec2::new(5.0, 1.0) });
    /// let cutting = Segment::Line(Line { from: DVec2::new(-5.0, 0.5), to: DVec2::new(5.0, 0.5) });
    /// assert!(!hull.enters(&grazing));
    /// assert!(hull.enters(&cutting));
    /// # Ok::<(), datamule_geometry::GeometryError>(())
    /// ```
    pub fn enters(&self, piece: &Segment) -> bool {
        !self.clearly_misses(piece)
            && min_signed(&self.core(), piece) < self.corner_radius - self.touch_tolerance()
    }

    /// Distance from the piece to the raw obstacle `conv(obstacle)` (0 when it touches or
    /// crosses it). A path outside the hull keeps at least `d_safe` (up to tolerance).
    pub fn clearance_to_obstacle(&self, piece: &Segment) -> f64 {
        min_signed(&Core::new(&self.obstacle), piece).max(0.0)
    }

    /// The bounding box `(min, max)` of the rounded shape.
    pub fn aabb(&self) -> (DVec2, DVec2) {
        let (low, high) = self.corners.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(low, high), c| (low.min(*c), high.max(*c)),
        );
        (
            low - DVec2::splat(self.corner_radius),
            high + DVec2::splat(self.corner_radius),
        )
    }

    pub(crate) fn core(&self) -> Core<'_> {
        Core::new(&self.corners)
    }

    /// Whether the piece stays outside a disc that holds the whole hull (a cheap early exit that
    /// needs no allocation).
    fn clearly_misses(&self, piece: &Segment) -> bool {
        if self.corners.is_empty() {
            return true;
        }
        let (low, high) = self.aabb();
        let centre = 0.5 * (low + high);
        let radius = 0.5 * low.distance(high);
        let distance = match piece {
            Segment::Line(line) => distance_point_segment(centre, line.from, line.to),
            Segment::Arc(arc) => distance_point_arc(centre, arc),
        };
        distance > radius
    }
}

fn min_signed(core: &Core, piece: &Segment) -> f64 {
    match piece {
        Segment::Line(line) => core.min_signed_on_line(line.from, line.to),
        Segment::Arc(arc) => core.min_signed_on_arc(arc),
    }
}
