//! The closest approach of two executed robots, certified within [`SEPARATION_TOLERANCE`].
//!
//! The time axis is cut at both robots' piece boundaries, so each window holds one piece of
//! each. Two lines (relative motion linear) and two arcs on one centre (distance a function of
//! the phase difference, linear in time) are solved exactly. Any other pair is searched by
//! branch and bound: on a window of width `w` around `m` each robot stays within `speed·w/2`
//! of where it is at `m`, so the distance is at least `d(m) − (s_a + s_b)·w/2`; windows whose
//! bound cannot beat the least distance found by more than the tolerance are dropped, the rest
//! halved. The result is a distance actually reached, at most the tolerance above the true
//! minimum.

use std::f64::consts::TAU;

use crate::trajectory::{Motion, Piece, Trajectory};

/// The reported least distance is within this of the true minimum (never below it), metres.
pub const SEPARATION_TOLERANCE: f64 = 1e-4;

/// At most this many branch-and-bound windows per pair of robots (a count, so the result never
/// depends on the machine); beyond it the least distance seen is kept, not certified.
pub const MAX_WINDOWS: usize = 1_000_000;

/// Lowers `best` to the least distance of `a` and `b` over `[0, horizon]` when it is below.
pub(crate) fn closest_approach(a: &Trajectory, b: &Trajectory, horizon: f64, best: &mut f64) {
    let (mut i, mut j) = (0, 0);
    let mut t = 0.0;
    let mut budget = MAX_WINDOWS;
    while t < horizon && i < a.pieces.len() && j < b.pieces.len() {
        let (pa, pb) = (&a.pieces[i], &b.pieces[j]);
        let end = pa.t1.min(pb.t1).min(horizon);
        if end > t {
            window(pa, pb, t, end, best, &mut budget);
        }
        t = t.max(end);
        if pa.t1 <= t {
            i += 1;
        }
        if pb.t1 <= t {
            j += 1;
        }
    }
}

fn window(pa: &Piece, pb: &Piece, t0: f64, t1: f64, best: &mut f64, budget: &mut usize) {
    match (pa.motion, pb.motion) {
        (Motion::Line { velocity: va, .. }, Motion::Line { velocity: vb, .. }) => {
            let p0 = pa.position(t0) - pb.position(t0);
            let w = va - vb;
            let s = if w.length_squared() > 0.0 {
                (-p0.dot(w) / w.length_squared()).clamp(0.0, t1 - t0)
            } else {
                0.0
            };
            *best = best.min((p0 + w * s).length());
        }
        (
            Motion::Arc {
                center: ca,
                radius: ra,
                angle0: a0,
                omega: wa,
            },
            Motion::Arc {
                center: cb,
                radius: rb,
                angle0: b0,
                omega: wb,
            },
        ) if (ca - cb).length() <= 1e-9 * (1.0 + ca.abs().max_element()) => {
            // Distance² = ra² + rb² − 2·ra·rb·cos φ, φ linear in t.
            let phi = |t: f64| (a0 + wa * (t - pa.t0)) - (b0 + wb * (t - pb.t0));
            let (f0, f1) = (phi(t0), phi(t1));
            let (low, high) = (f0.min(f1), f0.max(f1));
            let distance = |f: f64| {
                (ra * ra + rb * rb - 2.0 * ra * rb * f.cos())
                    .max(0.0)
                    .sqrt()
            };
            let mut least = distance(f0).min(distance(f1));
            if (low / TAU).ceil() * TAU <= high {
                least = least.min((ra - rb).abs());
            }
            *best = best.min(least);
        }
        _ => branch_and_bound(pa, pb, t0, t1, best, budget),
    }
}

fn branch_and_bound(pa: &Piece, pb: &Piece, t0: f64, t1: f64, best: &mut f64, budget: &mut usize) {
    let speed = pa.speed() + pb.speed();
    let mut stack = vec![(t0, t1)];
    while let Some((from, to)) = stack.pop() {
        if *budget == 0 {
            return;
        }
        *budget -= 1;
        let mid = 0.5 * (from + to);
        let distance = (pa.position(mid) - pb.position(mid)).length();
        *best = best.min(distance);
        let reach = speed * 0.5 * (to - from);
        if reach > SEPARATION_TOLERANCE && distance - reach < *best - SEPARATION_TOLERANCE {
            stack.push((mid, to));
            stack.push((from, mid));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn line(from: DVec2, velocity: DVec2, t1: f64) -> Trajectory {
        let mut trajectory = Trajectory::default();
        trajectory.push(0.0, t1, Motion::Line { from, velocity });
        trajectory
    }

    fn arc(center: DVec2, radius: f64, angle0: f64, omega: f64) -> Trajectory {
        let mut trajectory = Trajectory::default();
        let motion = Motion::Arc {
            center,
            radius,
            angle0,
            omega,
        };
        trajectory.push(0.0, f64::INFINITY, motion);
        trajectory
    }

    #[test]
    fn crossing_lines_are_exact() {
        // Relative motion (−20 + 4t, 24 − 4t): closest at t = 5.5, distance √8.
        let a = line(DVec2::new(-20.0, 0.0), DVec2::new(4.0, 0.0), 10.0);
        let b = line(DVec2::new(0.0, -24.0), DVec2::new(0.0, 4.0), 10.0);
        let mut best = f64::INFINITY;
        closest_approach(&a, &b, 10.0, &mut best);
        assert!((best - 8.0_f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn one_circle_two_robots_keep_their_chord() {
        let a = arc(DVec2::ZERO, 4.0, 0.0, 1.0);
        let b = arc(DVec2::ZERO, 4.0, 0.5, 1.0);
        let mut best = f64::INFINITY;
        closest_approach(&a, &b, 100.0, &mut best);
        assert!((best - 8.0 * 0.25_f64.sin()).abs() < 1e-12);
    }

    #[test]
    fn a_line_past_a_circle_is_within_the_tolerance() {
        // A robot circling radius 4 about the origin at 1 rad/s, another passing on y = 6.
        let a = arc(DVec2::ZERO, 4.0, 0.0, 1.0);
        let b = line(DVec2::new(-40.0, 6.0), DVec2::new(4.0, 0.0), 20.0);
        let mut best = f64::INFINITY;
        closest_approach(&a, &b, 20.0, &mut best);
        // Sampled finely: the true minimum.
        let truth = (0..2_000_001)
            .map(|i| {
                let t = f64::from(i) * 1e-5;
                (a.pieces[0].position(t) - b.pieces[0].position(t)).length()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            best >= truth - 1e-4 && best <= truth + SEPARATION_TOLERANCE,
            "{best} {truth}"
        );
    }
}
