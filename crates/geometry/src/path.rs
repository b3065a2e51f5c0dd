//! Path primitives: straight lines, circular arcs, and paths made of them.

use std::f64::consts::FRAC_PI_2;

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{Pose, angle_difference, heading_of};

/// A straight segment from `from` to `to`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// Start point.
    pub from: DVec2,
    /// End point.
    pub to: DVec2,
}

impl Line {
    /// Length of the segment.
    pub fn length(&self) -> f64 {
        (self.to - self.from).length()
    }

    /// Pose after arc length `s` (clamped to the segment). A zero-length line heads along +x.
    pub fn pose_at(&self, s: f64) -> Pose {
        let length = self.length();
        let heading = if length > 0.0 {
            heading_of(self.to - self.from)
        } else {
            0.0
        };
        let t = if length > 0.0 {
            (s / length).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Pose {
            position: self.from.lerp(self.to, t),
            heading,
        }
    }
}

/// A circular arc: centre, radius, start polar angle and signed sweep (positive is
/// counter-clockwise). Sweeps beyond a full turn are allowed (download loops).
///
/// # Examples
/// ```
/// use datamule_geometry::Arc;
/// use glam::DVec2;
/// let quarter = Arc { center: DVec2::ZERO, radius: 2.0, start_angle: 0.0, sweep: -std::f64::consts::FRAC_PI_2 };
/// assert!((quarter.length() - std::f64::consts::PI).abs() < 1e-12);
/// assert!((quarter.end_pose().position - DVec2::new(0.0, -2.0)).length() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Arc {
    /// Centre of the arc's circle.
    pub center: DVec2,
    /// Radius, positive.
    pub radius: f64,
    /// Polar angle of the start point.
    pub start_angle: f64,
    /// Signed angle travelled: positive counter-clockwise, negative clockwise.
    pub sweep: f64,
}

impl Arc {
    /// Length `radius · |sweep|`.
    pub fn length(&self) -> f64 {
        self.radius * self.sweep.abs()
    }

    /// `+1` for counter-clockwise (or zero) sweep, `-1` for clockwise.
    pub fn turn_sign(&self) -> f64 {
        if self.sweep < 0.0 { -1.0 } else { 1.0 }
    }

    /// Polar angle of the end point (not normalised).
    pub fn end_angle(&self) -> f64 {
        self.start_angle + self.sweep
    }

    /// Pose after arc length `s` (clamped to the arc).
    pub fn pose_at(&self, s: f64) -> Pose {
        let travelled = s.clamp(0.0, self.length());
        let angle = self.start_angle + self.turn_sign() * travelled / self.radius;
        Pose {
            position: self.center + self.radius * DVec2::from_angle(angle),
            heading: angle + self.turn_sign() * FRAC_PI_2,
        }
    }

    /// Pose at the end of the arc.
    pub fn end_pose(&self) -> Pose {
        self.pose_at(self.length())
    }

    /// Whether the polar angle `angle` lies on the arc (full circle when `|sweep| ≥ 2π`).
    pub fn contains_angle(&self, angle: f64) -> bool {
        if self.sweep.abs() >= std::f64::consts::TAU {
            return true;
        }
        let from_start = crate::normalize_angle(self.turn_sign() * (angle - self.start_angle));
        from_start <= self.sweep.abs()
    }
}

/// One piece of a path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Segment {
    /// A straight piece.
    Line(Line),
    /// A circular piece.
    Arc(Arc),
}

impl Segment {
    /// Length of the piece.
    pub fn length(&self) -> f64 {
        match self {
            Segment::Line(line) => line.length(),
            Segment::Arc(arc) => arc.length(),
        }
    }

    /// Pose after arc length `s` (clamped).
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

    /// Curvature magnitude: 0 for lines, `1 / radius` for arcs.
    pub fn curvature(&self) -> f64 {
        match self {
            Segment::Line(_) => 0.0,
            Segment::Arc(arc) => 1.0 / arc.radius,
        }
    }
}

/// A sequence of segments driven one after the other.
///
/// # Examples
/// ```
/// use datamule_geometry::{Line, Path, Segment};
/// use glam::DVec2;
/// let path = Path::new(vec![
///     Segment::Line(Line { from: DVec2::ZERO, to: DVec2::new(1.0, 0.0) }),
///     Segment::Line(Line { from: DVec2::new(1.0, 0.0), to: DVec2::new(3.0, 0.0) }),
/// ]);
/// assert_eq!(path.length(), 3.0);
/// assert_eq!(path.max_position_gap(), 0.0);
/// assert_eq!(path.max_heading_gap(), 0.0);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Path {
    /// The segments in driving order.
    pub segments: Vec<Segment>,
}

impl Path {
    /// A path of the given segments.
    pub fn new(segments: Vec<Segment>) -> Path {
        Path { segments }
    }

    /// Total length.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(Segment::length).sum()
    }

    /// Largest distance between one segment's end and the next one's start.
    pub fn max_position_gap(&self) -> f64 {
        self.joints()
            .map(|(end, start)| (end.position - start.position).length())
            .fold(0.0, f64::max)
    }

    /// Largest absolute heading change (radians) at a joint. Zero-length segments are skipped,
    /// since their heading is not defined by their geometry.
    pub fn max_heading_gap(&self) -> f64 {
        self.joints()
            .map(|(end, start)| angle_difference(start.heading, end.heading).abs())
            .fold(0.0, f64::max)
    }

    /// Largest curvature of any segment.
    pub fn max_curvature(&self) -> f64 {
        self.segments
            .iter()
            .map(Segment::curvature)
            .fold(0.0, f64::max)
    }

    /// Pose after arc length `s` along the whole path (clamped to its ends).
    pub fn pose_at(&self, s: f64) -> Option<Pose> {
        let mut remaining = s.max(0.0);
        for segment in &self.segments {
            let length = segment.length();
            if remaining <= length {
                return Some(segment.pose_at(remaining));
            }
            remaining -= length;
        }
        self.segments.last().map(Segment::end_pose)
    }

    fn joints(&self) -> impl Iterator<Item = (Pose, Pose)> + '_ {
        let driven: Vec<&Segment> = self.segments.iter().filter(|s| s.length() > 0.0).collect();
        (1..driven.len()).map(move |i| (driven[i - 1].end_pose(), driven[i].start_pose()))
    }
}
