//! Axis-aligned rectangles: the sensing field as a boundary the robots must stay inside.

use std::f64::consts::FRAC_PI_2;

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{Arc, Segment};

/// The rectangle `[min.x, max.x] × [min.y, max.y]`.
///
/// # Examples
/// ```
/// use datamule_geometry::{Arc, Rect, Segment};
/// use glam::DVec2;
/// let field = Rect::new(DVec2::ZERO, DVec2::new(100.0, 50.0));
/// // A half turn round (10, 10) with radius 8 dips to y = 2: inside. With radius 12, out.
/// let arc = |radius| Segment::Arc(Arc { center: DVec2::new(10.0, 10.0), radius, start_angle: 0.0, sweep: -std::f64::consts::PI });
/// assert_eq!(field.excursion(&arc(8.0)), 0.0);
/// assert!((field.excursion(&arc(12.0)) - 2.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// The lower-left corner.
    pub min: DVec2,
    /// The upper-right corner.
    pub max: DVec2,
}

impl Rect {
    /// The rectangle with corners `min` and `max`.
    pub fn new(min: DVec2, max: DVec2) -> Self {
        Self { min, max }
    }

    /// How far `point` lies outside (0 inside or on the boundary), metres.
    pub fn point_excursion(&self, point: DVec2) -> f64 {
        let below = self.min - point;
        let above = point - self.max;
        below.max(above).max(DVec2::ZERO).max_element()
    }

    /// How far `segment` goes outside (0 when it stays inside), metres. Exact: a line's
    /// extremes are its endpoints (the rectangle is convex); an arc's are its endpoints and the
    /// points of its circle at polar angles 0, π/2, π, 3π/2 that it passes.
    pub fn excursion(&self, segment: &Segment) -> f64 {
        match segment {
            Segment::Line(line) => self
                .point_excursion(line.from)
                .max(self.point_excursion(line.to)),
            Segment::Arc(arc) => arc_extremes(arc)
                .map(|point| self.point_excursion(point))
                .fold(0.0, f64::max),
        }
    }
}

/// The arc's endpoints and its axis-extreme points.
fn arc_extremes(arc: &Arc) -> impl Iterator<Item = DVec2> + '_ {
    let ends = [arc.start_angle, arc.end_angle()];
    let axes = (0..4)
        .map(|quarter| f64::from(quarter) * FRAC_PI_2)
        .filter(|angle| arc.contains_angle(*angle));
    ends.into_iter()
        .chain(axes)
        .map(|angle| arc.center + arc.radius * DVec2::from_angle(angle))
}
