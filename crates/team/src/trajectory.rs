//! A robot's motion in time: timed segments back to back, then circling on for ever.

use datamule_geometry::Segment;
use glam::DVec2;

/// One segment driven from `start_time` to `end_time` at constant speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedPiece {
    /// The geometry.
    pub segment: Segment,
    /// When the robot starts it, seconds.
    pub start_time: f64,
    /// When the robot ends it, seconds.
    pub end_time: f64,
}

/// Where a robot is at every instant from `t = 0`.
///
/// After its last piece (the upload arc on the end circle) the position goes on round that
/// circle at the same speed, for robots that keep circling instead of docking
/// ([`crate::AfterUpload`]); a last piece that is a line leaves the robot at the line's end.
///
/// # Examples
/// ```
/// use datamule_geometry::{Line, Segment};
/// use datamule_team::{TimedPiece, Trajectory};
/// use glam::DVec2;
/// let line = Segment::Line(Line { from: DVec2::ZERO, to: DVec2::new(8.0, 0.0) });
/// let robot = Trajectory::new(vec![TimedPiece { segment: line, start_time: 0.0, end_time: 2.0 }]);
/// assert_eq!(robot.position(1.0), DVec2::new(4.0, 0.0));
/// assert_eq!(robot.position(5.0), DVec2::new(8.0, 0.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pieces: Vec<TimedPiece>,
    reach: Vec<f64>,
    confined: Vec<bool>,
}

impl Trajectory {
    /// The trajectory of `pieces`, in time order (each starting when the previous ends).
    pub fn new(pieces: Vec<TimedPiece>) -> Self {
        Self {
            pieces,
            reach: Vec::new(),
            confined: Vec::new(),
        }
    }

    /// The trajectory of `pieces` for a robot that may be up to `reach[i]` metres from its
    /// planned position while it drives piece `i` (timing error, issue 29): every distance to
    /// it is taken at its worst, `reach` less. Missing entries are 0.
    ///
    /// ```
    /// use datamule_geometry::{Line, Segment};
    /// use datamule_team::{TimedPiece, Trajectory, closest_approach};
    /// use glam::DVec2;
    /// let line = |y: f64| vec![TimedPiece {
    ///     segment: Segment::Line(Line { from: DVec2::new(0.0, y), to: DVec2::new(40.0, y) }),
    ///     start_time: 0.0, end_time: 10.0 }];
    /// let (a, b) = (Trajectory::new(line(0.0)), Trajectory::with_reach(line(5.0), vec![1.5]));
    /// assert!((closest_approach(&a, &b, 10.0, 1e-9).distance - 3.5).abs() < 1e-9);
    /// ```
    pub fn with_reach(pieces: Vec<TimedPiece>, reach: Vec<f64>) -> Self {
        Self {
            pieces,
            reach,
            confined: Vec::new(),
        }
    }

    /// The same trajectory with `confined[i]` saying that, whatever its timing error, the
    /// robot is on the circle of piece `i` (an arc) all the while it drives it: two robots
    /// confined to two circles are at least the circles' gap apart. Missing entries are
    /// `false`.
    pub fn with_confinement(mut self, confined: Vec<bool>) -> Self {
        self.confined = confined;
        self
    }

    /// How far from its planned position the robot may be on piece `index`, metres.
    pub fn reach(&self, index: usize) -> f64 {
        self.reach.get(index).copied().unwrap_or(0.0)
    }

    /// The circle (centre, radius) the robot cannot leave while on piece `index`, if any.
    pub fn confinement(&self, index: usize) -> Option<(DVec2, f64)> {
        if !self.confined.get(index).copied().unwrap_or(false) {
            return None;
        }
        match self.pieces.get(index)?.segment {
            Segment::Arc(arc) => Some((arc.center, arc.radius)),
            Segment::Line(_) => None,
        }
    }

    /// The pieces.
    pub fn pieces(&self) -> &[TimedPiece] {
        &self.pieces
    }

    /// When the last piece ends (0 for an empty trajectory).
    pub fn end_time(&self) -> f64 {
        self.pieces.last().map_or(0.0, |piece| piece.end_time)
    }

    /// The speed on piece `index` (its length over its duration; 0 for an instant).
    pub fn speed(&self, index: usize) -> f64 {
        let piece = &self.pieces[index];
        let duration = piece.end_time - piece.start_time;
        if duration > 0.0 {
            piece.segment.length() / duration
        } else {
            0.0
        }
    }

    /// The largest speed of any piece, the bound on how fast the robot moves.
    pub fn max_speed(&self) -> f64 {
        (0..self.pieces.len())
            .map(|index| self.speed(index))
            .fold(0.0, f64::max)
    }

    /// The index of the piece driven at time `t`: the last piece starting at or before `t`
    /// (the first before 0, the last after the end).
    pub fn piece_at(&self, t: f64) -> usize {
        self.pieces
            .partition_point(|piece| piece.start_time <= t)
            .saturating_sub(1)
    }

    /// The position at time `t` (the start for `t < 0`).
    pub fn position(&self, t: f64) -> DVec2 {
        if self.pieces.is_empty() {
            return DVec2::ZERO;
        }
        let index = self.piece_at(t);
        let piece = &self.pieces[index];
        let travelled = (t - piece.start_time).max(0.0) * self.speed(index);
        match piece.segment {
            // The last arc goes on: the robot keeps circling after its upload.
            Segment::Arc(arc) if index + 1 == self.pieces.len() && t > piece.end_time => {
                let angle = arc.start_angle + arc.turn_sign() * travelled / arc.radius;
                arc.center + arc.radius * DVec2::from_angle(angle)
            }
            segment => segment.pose_at(travelled).position,
        }
    }

    /// Every instant at which a piece starts or ends, sorted.
    pub(crate) fn breakpoints(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces
            .iter()
            .map(|piece| piece.start_time)
            .chain(self.pieces.last().map(|piece| piece.end_time))
    }
}
