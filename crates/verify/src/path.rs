//! The verifier's own path pieces, read straight from the plan's [`SegmentRecord`](datamule_format::SegmentRecord)s: position
//! and heading at an arc length, length, end points and curvature.

use std::f64::consts::{FRAC_PI_2, TAU};

use datamule_format::SegmentRecord;
use glam::DVec2;

use crate::angle::normalize_angle;

/// A position with a heading (radians, the direction of travel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Where the robot is.
    pub position: DVec2,
    /// The direction of travel, radians.
    pub heading: f64,
}

/// A straight piece from `from` to `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Start point.
    pub from: DVec2,
    /// End point.
    pub to: DVec2,
}

/// A circular piece: centre, radius, polar angle of the start point and signed sweep
/// (positive counter-clockwise; beyond a full turn for extra loops).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Centre of the arc's circle.
    pub center: DVec2,
    /// Radius, metres.
    pub radius: f64,
    /// Polar angle of the start point, radians.
    pub start_angle: f64,
    /// Signed angle travelled, radians.
    pub sweep: f64,
}

/// One piece of a driven path.
///
/// # Examples
/// ```
/// use datamule_verify::path::{Arc, Segment};
/// use glam::DVec2;
/// let quarter = Segment::Arc(Arc { center: DVec2::ZERO, radius: 2.0, start_angle: 0.0, sweep: -std::f64::consts::FRAC_PI_2 });
/// assert!((quarter.length() - std::f64::consts::PI).abs() < 1e-12);
/// assert!((quarter.end_pose().position - DVec2::new(0.0, -2.0)).length() < 1e-12);
/// assert!((quarter.start_pose().heading + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// A straight piece.
    Line(Line),
    /// A circular piece.
    Arc(Arc),
}

impl Segment {
    /// The piece a plan record describes (its role and times are read elsewhere).
    pub fn from_record(record: &SegmentRecord) -> Segment {
        match *record {
            SegmentRecord::Line { from, to, .. } => Segment::Line(Line {
                from: DVec2::from_array(from),
                to: DVec2::from_array(to),
            }),
            SegmentRecord::Arc {
                center,
                radius,
                start_angle,
                sweep,
                ..
            } => Segment::Arc(Arc {
                center: DVec2::from_array(center),
                radius,
                start_angle,
                sweep,
            }),
        }
    }

    /// Length of the piece, metres.
    pub fn length(&self) -> f64 {
        match self {
            Segment::Line(line) => line.length(),
            Segment::Arc(arc) => arc.length(),
        }
    }

    /// Pose after arc length `s` (clamped to the piece).
    pub fn pose_at(&self, s: f64) -> Pose {
        match self {
            Segment::Line(line) => line.pose_at(s),
            Segment::Arc(arc) => arc.pose_at(s),
        }
    }

    /// Pose at the start.
    pub fn start_pose(&self) -> Pose {
        self.pose_at(0.0)
    }

    /// Pose at the end.
    pub fn end_pose(&self) -> Pose {
        self.pose_at(self.length())
    }

    /// Curvature magnitude: zero for lines, `1 / radius` for arcs.
    pub fn curvature(&self) -> f64 {
        match self {
            Segment::Line(_) => 0.0,
            Segment::Arc(arc) => 1.0 / arc.radius,
        }
    }
}

impl Line {
    /// Length of the line.
    pub fn length(&self) -> f64 {
        self.from.distance(self.to)
    }

    /// Pose after arc length `s` (clamped); a zero-length line heads along +x.
    pub fn pose_at(&self, s: f64) -> Pose {
        let length = self.length();
        if length > 0.0 {
            let direction = self.to - self.from;
            Pose {
                position: self.from.lerp(self.to, (s / length).clamp(0.0, 1.0)),
                heading: direction.y.atan2(direction.x),
            }
        } else {
            Pose {
                position: self.from,
                heading: 0.0,
            }
        }
    }
}

impl Arc {
    /// Length `radius · |sweep|`.
    pub fn length(&self) -> f64 {
        self.radius * self.sweep.abs()
    }

    /// `+1` for a counter-clockwise (or zero) sweep, `−1` for a clockwise one.
    pub fn turn_sign(&self) -> f64 {
        if self.sweep < 0.0 { -1.0 } else { 1.0 }
    }

    /// Pose after arc length `s` (clamped); the heading is the polar angle plus a quarter
    /// turn in the arc's direction.
    pub fn pose_at(&self, s: f64) -> Pose {
        let travelled = s.clamp(0.0, self.length());
        let angle = self.start_angle + self.turn_sign() * travelled / self.radius;
        Pose {
            position: self.center + self.radius * DVec2::from_angle(angle),
            heading: angle + self.turn_sign() * FRAC_PI_2,
        }
    }

    /// The start point.
    pub fn start_point(&self) -> DVec2 {
        self.center + self.radius * DVec2::from_angle(self.start_angle)
    }

    /// The end point.
    pub fn end_point(&self) -> DVec2 {
        self.center + self.radius * DVec2::from_angle(self.start_angle + self.sweep)
    }

    /// Whether polar angle `angle` lies on the arc (every angle once the arc turns fully).
    pub fn contains_angle(&self, angle: f64) -> bool {
        if self.sweep.abs() >= TAU {
            return true;
        }
        normalize_angle(self.turn_sign() * (angle - self.start_angle)) <= self.sweep.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use datamule_format::SegmentRole;

    #[test]
    fn records_read_as_pieces() {
        let line = SegmentRecord::Line {
            role: SegmentRole::Travel,
            from: [0.0, 0.0],
            to: [3.0, 4.0],
            start_time: 0.0,
            end_time: 1.0,
        };
        let piece = Segment::from_record(&line);
        assert_eq!(piece.length(), 5.0);
        assert_eq!(piece.pose_at(2.5).position, DVec2::new(1.5, 2.0));
        assert_eq!(piece.pose_at(99.0).position, DVec2::new(3.0, 4.0));
        assert_eq!(piece.curvature(), 0.0);
        let arc = SegmentRecord::Arc {
            role: SegmentRole::Visit,
            center: [1.0, 1.0],
            radius: 2.0,
            start_angle: 0.0,
            sweep: TAU + FRAC_PI_2,
            start_time: 0.0,
            end_time: 1.0,
        };
        let Segment::Arc(arc) = Segment::from_record(&arc) else {
            panic!("an arc record reads as an arc");
        };
        assert!((arc.end_point() - DVec2::new(1.0, 3.0)).length() < 1e-12);
        let end = Segment::Arc(arc).end_pose();
        assert!((end.position - arc.end_point()).length() < 1e-12);
        assert!((end.heading - (TAU + FRAC_PI_2 + FRAC_PI_2)).abs() < 1e-12);
        assert!(arc.contains_angle(-1.0));
    }

    #[test]
    fn zero_length_line_heads_along_x() {
        let point = Line {
            from: DVec2::new(2.0, 2.0),
            to: DVec2::new(2.0, 2.0),
        };
        assert_eq!(point.pose_at(1.0).heading, 0.0);
        assert_eq!(point.pose_at(1.0).position, DVec2::new(2.0, 2.0));
    }
}
