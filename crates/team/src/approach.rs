//! The closest approach of two robots: a branch and bound over time with a certified error.
//!
//! Both robots move at most at speed `v_a` and `v_b`, so on a time window of width `w` around its
//! midpoint `m` each stays within `v·w/2` of where it is at `m`, and their distance is at least
//! `d(m) − (v_a + v_b)·w/2`. Windows whose bound already exceeds what is sought are dropped;
//! the rest are halved until `(v_a + v_b)·w/2` is below the tolerance. The windows start as the
//! intervals between the two trajectories' breakpoints, so each is one piece of each robot. The
//! minimum is searched best first (smallest bound first), the first conflict earliest first.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use datamule_geometry::Segment;

use crate::trajectory::Trajectory;

/// The default tolerance on distances, metres: results are within this of the exact minimum.
pub const DISTANCE_TOLERANCE: f64 = 1e-6;

/// At most this many windows are examined by one [`closest_approach`] or [`first_conflict`]
/// (a count, so the result never depends on the machine). Robots that stay just beyond the
/// separation for a long time (days of waiting loops) would otherwise be split down to the
/// finest width over the whole stretch. When the count is reached, the answer is the
/// answer given: [`closest_approach`] the least distance seen so far (a real instant, not
/// certified within the tolerance), [`first_conflict`] a conflict at the earliest window not
/// examined (the conservative answer).
pub const MAX_WINDOWS: usize = 1_000_000;

/// Where and when two robots come closest (or first come too close).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// Their distance then, metres (within the tolerance of the exact minimum, never below it).
    pub distance: f64,
    /// When, seconds.
    pub time: f64,
    /// The piece robot `a` drives then (index into its trajectory).
    pub piece_a: usize,
    /// The piece robot `b` drives then.
    pub piece_b: usize,
}

/// The closest approach of `a` and `b` over `[0, horizon]`, within `tolerance` metres of the
/// exact minimum distance.
///
/// # Examples
/// ```
/// use datamule_geometry::{Line, Segment};
/// use datamule_team::{TimedPiece, Trajectory, closest_approach};
/// use glam::DVec2;
/// let line = |from: DVec2, to: DVec2| Trajectory::new(vec![TimedPiece {
///     segment: Segment::Line(Line { from, to }), start_time: 0.0, end_time: 10.0 }]);
/// // Two robots crossing at right angles, one passing the crossing 1 s after the other.
/// let a = line(DVec2::new(-20.0, 0.0), DVec2::new(20.0, 0.0));
/// let b = line(DVec2::new(0.0, -24.0), DVec2::new(0.0, 16.0));
/// let closest = closest_approach(&a, &b, 10.0, 1e-9);
/// // Relative motion: (−20 + 4t, 24 − 4t), closest at t = 5.5 where both coordinates are ±2.
/// assert!((closest.distance - 8.0_f64.sqrt()).abs() < 1e-6);
/// assert!((closest.time - 5.5).abs() < 1e-3);
/// ```
pub fn closest_approach(a: &Trajectory, b: &Trajectory, horizon: f64, tolerance: f64) -> Approach {
    let speed = a.max_speed() + b.max_speed();
    let finest = finest_width(speed, tolerance);
    let window = |from: f64, to: f64| Window::new(a, b, from, to, speed);
    let mut best = sample(a, b, 0.0);
    // Best first: always the window with the smallest lower bound, until none can beat `best`.
    let mut heap: BinaryHeap<Reverse<Window>> = breakpoints(a, b, horizon)
        .windows(2)
        .map(|w| Reverse(window(w[0], w[1])))
        .collect();
    let mut examined = 0;
    while let Some(Reverse(current)) = heap.pop() {
        if current.lower_bound >= best.distance - tolerance {
            break;
        }
        examined += 1;
        if examined > MAX_WINDOWS {
            // Not certified within the tolerance: keep the least distance seen (a real
            // instant; robots at a constant distance, the usual cause, are exact already).
            break;
        }
        if current.middle.distance < best.distance {
            best = current.middle;
        }
        if current.to - current.from > finest {
            let middle = current.middle.time;
            heap.push(Reverse(window(current.from, middle)));
            heap.push(Reverse(window(middle, current.to)));
        }
    }
    best
}

/// The earliest instant in `[0, horizon]` at which `a` and `b` are closer than `separation`
/// (found to within the time resolution that `tolerance` metres give), or `None` when they
/// never are by more than `tolerance`.
///
/// # Examples
/// ```
/// use datamule_geometry::{Line, Segment};
/// use datamule_team::{TimedPiece, Trajectory, first_conflict};
/// use glam::DVec2;
/// let line = |from: DVec2, to: DVec2| Trajectory::new(vec![TimedPiece {
///     segment: Segment::Line(Line { from, to }), start_time: 0.0, end_time: 10.0 }]);
/// let a = line(DVec2::new(0.0, 0.0), DVec2::new(40.0, 0.0));
/// let b = line(DVec2::new(40.0, 0.5), DVec2::new(0.0, 0.5)); // head-on, 0.5 m apart
/// let conflict = first_conflict(&a, &b, 1.0, 10.0, 1e-6).expect("they pass too close");
/// assert!(conflict.distance < 1.0 && conflict.time < 5.0);
/// assert!(first_conflict(&a, &b, 0.4, 10.0, 1e-6).is_none());
/// ```
pub fn first_conflict(
    a: &Trajectory,
    b: &Trajectory,
    separation: f64,
    horizon: f64,
    tolerance: f64,
) -> Option<Approach> {
    let mut found: Option<Approach> = None;
    let unexamined = search(a, b, horizon, tolerance, |window| {
        let later = found.is_some_and(|conflict| window.from >= conflict.time);
        if later || window.lower_bound >= separation - tolerance {
            return Verdict::Drop;
        }
        if window.middle.distance < separation - tolerance {
            found = Some(window.middle);
        }
        // Split even then: the first half may hold an earlier conflict.
        Verdict::Split
    });
    match unexamined {
        // The budget ran out before this window: count it as a conflict (the conservative
        // answer), unless a conflict was found before it.
        Some(window) if found.is_none_or(|conflict| conflict.time > window.from) => {
            Some(Approach {
                distance: window.lower_bound.max(0.0),
                ..window.middle
            })
        }
        _ => found,
    }
}

/// A time window with the robots' distance at its middle and a lower bound over the window.
struct Window {
    from: f64,
    to: f64,
    middle: Approach,
    lower_bound: f64,
}

impl Window {
    /// The window `[from, to]`: robots within `speed · width / 2` (together) of where they are
    /// at the middle, exactly where both drive one circle alike.
    fn new(a: &Trajectory, b: &Trajectory, from: f64, to: f64, speed: f64) -> Self {
        let middle = sample(a, b, 0.5 * (from + to));
        let rate = same_circle_rate(a, middle.piece_a, b, middle.piece_b).unwrap_or(speed);
        let reach = 0.5 * rate * (to - from);
        // Two robots confined to two circles for the whole window are at least their gap apart;
        // two driving arcs of two circles (the window lies in one piece of each) are at least
        // the circles' distance apart, less their reaches, however long they circle.
        let (pa, pb) = (middle.piece_a, middle.piece_b);
        let gap = confined_gap(a, pa, b, pb)
            .unwrap_or(f64::NEG_INFINITY)
            .max(arc_gap(a, pa, b, pb).unwrap_or(f64::NEG_INFINITY));
        Window {
            from,
            to,
            middle,
            lower_bound: (middle.distance - reach).max(gap),
        }
    }
}

impl PartialEq for Window {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other).is_eq()
    }
}

impl Eq for Window {}

impl PartialOrd for Window {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Window {
    /// By lower bound, then by time (earlier first), so the search is deterministic.
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.lower_bound
            .total_cmp(&other.lower_bound)
            .then(self.from.total_cmp(&other.from))
    }
}

enum Verdict {
    Drop,
    Split,
}

/// Depth-first, earliest window first, over the breakpoint intervals of `[0, horizon]`; the
/// first window not examined when [`MAX_WINDOWS`] were, if any.
fn search(
    a: &Trajectory,
    b: &Trajectory,
    horizon: f64,
    tolerance: f64,
    mut judge: impl FnMut(&Window) -> Verdict,
) -> Option<Window> {
    let speed = a.max_speed() + b.max_speed();
    let finest = finest_width(speed, tolerance);
    let cuts = breakpoints(a, b, horizon);
    let mut stack: Vec<(f64, f64)> = cuts.windows(2).rev().map(|w| (w[0], w[1])).collect();
    let mut examined = 0;
    while let Some((from, to)) = stack.pop() {
        let window = Window::new(a, b, from, to, speed);
        examined += 1;
        if examined > MAX_WINDOWS {
            return Some(window);
        }
        if let Verdict::Split = judge(&window)
            && to - from > finest
        {
            // Later half first on the stack, so the earlier half is searched first.
            let middle = window.middle.time;
            stack.push((middle, to));
            stack.push((from, middle));
        }
    }
    None
}

/// `0`, `horizon` and every piece boundary of either robot in between, sorted.
fn breakpoints(a: &Trajectory, b: &Trajectory, horizon: f64) -> Vec<f64> {
    let mut cuts: Vec<f64> = a
        .breakpoints()
        .chain(b.breakpoints())
        .filter(|t| *t > 0.0 && *t < horizon)
        .collect();
    cuts.push(0.0);
    cuts.push(horizon.max(0.0));
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    cuts
}

/// The narrowest window worth splitting: below it the bound is within the tolerance.
fn finest_width(speed: f64, tolerance: f64) -> f64 {
    if speed > 0.0 {
        2.0 * tolerance / speed
    } else {
        f64::INFINITY
    }
}

/// When pieces `pa` of `a` and `pb` of `b` are arcs of one circle driven in one sense, how fast
/// the robots' distance can change: at most `|v_a − v_b|` (the chord between two points of a
/// circle changes no faster than their arc speeds differ), so nearly nothing when they drive
/// the circle alike; `None` for other pieces.
fn same_circle_rate(a: &Trajectory, pa: usize, b: &Trajectory, pb: usize) -> Option<f64> {
    let (first, second) = (a.pieces().get(pa)?, b.pieces().get(pb)?);
    match (first.segment, second.segment) {
        (Segment::Arc(x), Segment::Arc(y))
            if x.center == y.center && x.radius == y.radius && x.turn_sign() == y.turn_sign() =>
        {
            Some((a.speed(pa) - b.speed(pb)).abs())
        }
        _ => None,
    }
}

/// The least distance of robots `a` on piece `pa` and `b` on piece `pb` when both pieces are
/// arcs: the distance between the arcs' two circles as point sets, less both reaches.
fn arc_gap(a: &Trajectory, pa: usize, b: &Trajectory, pb: usize) -> Option<f64> {
    let (Segment::Arc(x), Segment::Arc(y)) =
        (a.pieces().get(pa)?.segment, b.pieces().get(pb)?.segment)
    else {
        return None;
    };
    let apart = x.center.distance(y.center);
    let circles = (apart - x.radius - y.radius).max((x.radius - y.radius).abs() - apart);
    Some(circles.max(0.0) - a.reach(pa) - b.reach(pb))
}

/// The gap between the two different circles robots `a` (on piece `pa`) and `b` (on `pb`) are
/// confined to, if both are.
fn confined_gap(a: &Trajectory, pa: usize, b: &Trajectory, pb: usize) -> Option<f64> {
    let ((ca, ra), (cb, rb)) = (a.confinement(pa)?, b.confinement(pb)?);
    (ca != cb).then(|| ca.distance(cb) - ra - rb)
}

/// The robots' distance at `time`, at its worst over their reaches ([`Trajectory::with_reach`]),
/// but never below the gap of two different circles both are confined to
/// ([`Trajectory::with_confinement`]).
fn sample(a: &Trajectory, b: &Trajectory, time: f64) -> Approach {
    let (piece_a, piece_b) = (a.piece_at(time), b.piece_at(time));
    let nominal = a.position(time).distance(b.position(time));
    let mut distance = nominal - a.reach(piece_a) - b.reach(piece_b);
    if let Some(gap) = confined_gap(a, piece_a, b, piece_b) {
        distance = distance.max(gap);
    }
    Approach {
        distance,
        time,
        piece_a,
        piece_b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::TimedPiece;
    use datamule_geometry::Line;
    use glam::DVec2;

    /// A robot driving 400 m along `y` in 100 s.
    fn along(y: f64) -> Trajectory {
        Trajectory::new(vec![TimedPiece {
            segment: Segment::Line(Line {
                from: DVec2::new(0.0, y),
                to: DVec2::new(400.0, y),
            }),
            start_time: 0.0,
            end_time: 100.0,
        }])
    }

    /// Two robots side by side 1 m apart for 100 s, asked about a separation 10 µm below
    /// that: certifying it would split [0, 100] into windows of about 2.7 µs (3.6·10⁷ of them).
    /// The window budget stops the search with the conservative answer.
    #[test]
    fn a_search_that_would_split_too_finely_stops_at_the_window_budget() {
        let (a, b) = (along(0.0), along(1.0));
        let conflict = first_conflict(&a, &b, 1.0 - 1e-5, 100.0, DISTANCE_TOLERANCE)
            .expect("an uncertified stretch counts as a conflict");
        assert!(conflict.distance <= 1.0 && conflict.distance >= 0.0);
        assert!((0.0..=100.0).contains(&conflict.time));
        let closest = closest_approach(&a, &b, 100.0, 1e-9);
        assert!(
            (closest.distance - 1.0).abs() < 1e-9,
            "the least distance seen: {}",
            closest.distance
        );
        // A looser question is answered exactly, well within the budget.
        assert!(first_conflict(&a, &b, 0.5, 100.0, DISTANCE_TOLERANCE).is_none());
    }

    /// A robot circling `center` (radius 5 m, 1 m/s) from polar angle `start_angle` for `seconds`.
    fn circling(center: DVec2, start_angle: f64, seconds: f64) -> Trajectory {
        let sweep = seconds / 5.0;
        Trajectory::new(vec![TimedPiece {
            segment: Segment::Arc(datamule_geometry::Arc {
                center,
                radius: 5.0,
                start_angle,
                sweep,
            }),
            start_time: 0.0,
            end_time: seconds,
        }])
    }

    /// Two robots circling two circles 4 m apart for four months (a download of millions of
    /// loops, issue 26): the circles' distance bounds every window, so the answer comes at
    /// once and exactly, where halving the whole stretch would run out of windows and call it
    /// a conflict.
    #[test]
    fn robots_circling_two_circles_for_months_are_their_gap_apart_at_once() {
        let seconds = 1e7;
        let a = circling(DVec2::ZERO, 0.0, seconds);
        let b = circling(DVec2::new(14.0, 0.0), 0.0, seconds);
        assert!(first_conflict(&a, &b, 1.0, seconds, DISTANCE_TOLERANCE).is_none());
        let closest = closest_approach(&a, &b, seconds, DISTANCE_TOLERANCE);
        assert!(closest.distance >= 4.0 - DISTANCE_TOLERANCE, "{closest:?}");
        // Closer than the circles allow is still found: 1 m apart at the start, 2 m wanted.
        let near = circling(DVec2::new(11.0, 0.0), std::f64::consts::PI, seconds);
        let conflict = first_conflict(&a, &near, 2.0, seconds, DISTANCE_TOLERANCE)
            .expect("the circles are 1 m apart");
        assert!(conflict.distance < 2.0);
    }
}
