//! A robot's executed motion: timed pieces (lines and arcs driven uniformly), contiguous from
//! `t = 0`, the last one circling for ever.

use glam::DVec2;

/// How a piece moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Motion {
    /// `from + velocity·(t − t0)`.
    Line { from: DVec2, velocity: DVec2 },
    /// `center + radius·(cos, sin)(angle0 + omega·(t − t0))`.
    Arc {
        center: DVec2,
        radius: f64,
        angle0: f64,
        omega: f64,
    },
}

/// One piece of a robot's motion over `[t0, t1]` (`t1` may be infinite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piece {
    pub t0: f64,
    pub t1: f64,
    pub motion: Motion,
}

impl Piece {
    /// The position at `t` (the piece's own formula, also outside its window).
    pub fn position(&self, t: f64) -> DVec2 {
        let dt = t - self.t0;
        match self.motion {
            Motion::Line { from, velocity } => from + velocity * dt,
            Motion::Arc {
                center,
                radius,
                angle0,
                omega,
            } => center + radius * DVec2::from_angle(angle0 + omega * dt),
        }
    }

    /// The speed along the piece, m/s.
    pub fn speed(&self) -> f64 {
        match self.motion {
            Motion::Line { velocity, .. } => velocity.length(),
            Motion::Arc { radius, omega, .. } => radius * omega.abs(),
        }
    }
}

/// A robot's pieces, kept contiguous: a gap is filled by standing still.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Trajectory {
    pub pieces: Vec<Piece>,
}

impl Trajectory {
    /// When the pieces so far end (0 before the first).
    pub fn end_time(&self) -> f64 {
        self.pieces.last().map_or(0.0, |piece| piece.t1)
    }

    /// Appends `motion` over `[t0, t1]`; nothing for an empty window.
    pub fn push(&mut self, t0: f64, t1: f64, motion: Motion) {
        if t1 <= t0 {
            return;
        }
        let end = self.end_time();
        if t0 > end {
            let from = match self.pieces.last() {
                Some(last) => last.position(end),
                None => Piece { t0, t1, motion }.position(t0),
            };
            self.pieces.push(Piece {
                t0: end,
                t1: t0,
                motion: Motion::Line {
                    from,
                    velocity: DVec2::ZERO,
                },
            });
        }
        self.pieces.push(Piece {
            t0: t0.max(end),
            t1,
            motion,
        });
    }
}
