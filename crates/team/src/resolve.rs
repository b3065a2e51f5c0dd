//! Prioritized planning with waiting loops: robots are fixed one at a time, each later robot
//! waiting whole loops on earlier circles until it keeps clear of every fixed one.

use glam::DVec2;

use crate::approach::{Approach, DISTANCE_TOLERANCE, first_conflict};
use crate::trajectory::Trajectory;

/// At most this many rounds (one added waiting loop each) per robot and priority order.
pub const MAX_ROUNDS: usize = 40;

/// At most this many circles before a conflict are tried for a waiting loop.
pub const CANDIDATE_CIRCLES: usize = 8;

/// Up to this many robots every priority order is tried (5! = 120 orders); beyond, the
/// rotations of the longest-first order.
pub const MAX_PERMUTED: usize = 5;

/// A robot's plan as the resolver sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Timed {
    /// Where the robot is at every instant.
    pub trajectory: Trajectory,
    /// When it leaves each circle it may wait on (0 the start circle, then the sensor nodes in
    /// visiting order), seconds.
    pub departures: Vec<f64>,
}

/// The outcome: the waiting loops per robot and circle, and the re-timed robots.
#[derive(Debug, Clone, PartialEq)]
pub struct Separated {
    /// `waits[robot][circle]`: whole waiting loops (indexing as [`Timed::departures`]).
    pub waits: Vec<Vec<u32>>,
    /// The robots with those waits.
    pub robots: Vec<Timed>,
    /// The order in which the robots were fixed (the first is never delayed).
    pub order: Vec<usize>,
}

/// Why no separation was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SeparationError {
    /// Every priority order tried left two robots too close.
    #[error(
        "agents {} and {} come within {distance:.3} m of each other (at least {separation} m wanted) at t = {time:.2} s near ({:.2}, {:.2}); no waiting loops keep them apart",
        first + 1,
        second + 1,
        position.x,
        position.y
    )]
    Unresolved {
        /// The robot that could not be delayed enough (0-based).
        first: usize,
        /// The robot it meets (0-based).
        second: usize,
        /// When, seconds.
        time: f64,
        /// Where (robot `first`'s position).
        position: DVec2,
        /// Their distance then, metres.
        distance: f64,
        /// The separation wanted, metres.
        separation: f64,
    },
}

/// Keeps every pair of robots at least `separation` apart by waiting loops.
///
/// `robots` are the plans without waits; `retime(robot, waits)` drives robot `robot` again with
/// `waits[circle]` waiting loops (an error when that timing is infeasible, say a node out of
/// radio range). Robots are fixed one at a time in a priority order; each robot, against the
/// fixed ones, finds its first conflict and waits one more loop on the circle (among the
/// [`CANDIDATE_CIRCLES`] left last before the conflict) that moves the conflict furthest, at
/// most [`MAX_ROUNDS`] times. Every order is tried for up to [`MAX_PERMUTED`] robots (the
/// rotations of the longest-first order beyond), and the separated team that finishes first
/// (then with the least total time) is kept.
///
/// # Errors
/// [`SeparationError::Unresolved`] naming the robots, time and place of the last conflict.
pub fn separate<E>(
    robots: &[Timed],
    separation: f64,
    after: AfterUpload,
    mut retime: impl FnMut(usize, &[u32]) -> Result<Timed, E>,
) -> Result<Separated, SeparationError> {
    let mut base: Vec<usize> = (0..robots.len()).collect();
    base.sort_by(|&a, &b| {
        let end = |r: usize| robots[r].trajectory.end_time();
        end(b).total_cmp(&end(a)).then(a.cmp(&b))
    });
    let mut best: Option<(f64, f64, Separated)> = None;
    let mut last_error = None;
    for order in orders(&base) {
        match separate_in_order(robots, separation, after, &order, &mut retime) {
            Ok(separated) => {
                let ends = separated.robots.iter().map(|r| r.trajectory.end_time());
                let makespan = ends.clone().fold(0.0, f64::max);
                let total: f64 = ends.sum();
                let better = best
                    .as_ref()
                    .is_none_or(|(m, t, _)| makespan < *m || (makespan == *m && total < *t));
                if better {
                    best = Some((makespan, total, separated));
                }
                if best
                    .as_ref()
                    .is_some_and(|(_, _, s)| s.waits.iter().flatten().all(|&w| w == 0))
                {
                    break; // Nothing had to wait: no order does better.
                }
            }
            Err(error) => last_error = Some(error),
        }
    }
    match (best, last_error) {
        (Some((_, _, separated)), _) => Ok(separated),
        (None, Some(error)) => Err(error),
        (None, None) => Ok(Separated {
            waits: Vec::new(),
            robots: Vec::new(),
            order: Vec::new(),
        }),
    }
}

/// The priority orders tried: every permutation of `base` for up to [`MAX_PERMUTED`] robots
/// (starting with `base` itself), otherwise the rotations of `base`.
fn orders(base: &[usize]) -> Vec<Vec<usize>> {
    if base.len() > MAX_PERMUTED {
        return (0..base.len())
            .map(|rotation| {
                let mut order = base.to_vec();
                order.rotate_left(rotation);
                order
            })
            .collect();
    }
    let mut all = Vec::new();
    permute(base.to_vec(), 0, &mut all);
    all
}

/// Every permutation of `items[from..]` after `items[..from]`, in lexicographic order of
/// positions (the identity first).
fn permute(items: Vec<usize>, from: usize, out: &mut Vec<Vec<usize>>) {
    if from + 1 >= items.len() {
        out.push(items);
        return;
    }
    for pick in from..items.len() {
        let mut next = items.clone();
        let chosen = next.remove(pick);
        next.insert(from, chosen);
        permute(next, from + 1, out);
    }
}

fn separate_in_order<E>(
    robots: &[Timed],
    separation: f64,
    after: AfterUpload,
    order: &[usize],
    retime: &mut impl FnMut(usize, &[u32]) -> Result<Timed, E>,
) -> Result<Separated, SeparationError> {
    let mut current = robots.to_vec();
    let mut waits: Vec<Vec<u32>> = robots
        .iter()
        .map(|robot| vec![0; robot.departures.len()])
        .collect();
    let mut fixed: Vec<usize> = Vec::new();
    for &robot in order {
        let mut rounds = 0;
        while let Some((other, conflict)) =
            earliest_conflict(&current[robot], &current, &fixed, separation, after)
        {
            let unresolved = || SeparationError::Unresolved {
                first: robot,
                second: other,
                time: conflict.time,
                position: current[robot].trajectory.position(conflict.time),
                distance: conflict.distance,
                separation,
            };
            if rounds == MAX_ROUNDS {
                return Err(unresolved());
            }
            rounds += 1;
            let delay_before = delay(&robots[robot], &current[robot]);
            let progress_of = |timed: &Timed, found: Option<(usize, Approach)>| match found {
                None => f64::INFINITY,
                Some((_, next)) => {
                    (next.time - delay(&robots[robot], timed)) - (conflict.time - delay_before)
                }
            };
            let mut best: Option<(f64, f64, Vec<u32>, Timed)> = None;
            for circle in candidates(&current[robot], conflict.time) {
                let mut trial = waits[robot].clone();
                trial[circle] += 1;
                let Ok(timed) = retime(robot, &trial) else {
                    continue;
                };
                let found = earliest_conflict(&timed, &current, &fixed, separation, after);
                let progress = progress_of(&timed, found);
                let end = timed.trajectory.end_time();
                let better = best
                    .as_ref()
                    .is_none_or(|(p, e, ..)| progress > *p || (progress == *p && end < *e));
                if better {
                    best = Some((progress, end, trial, timed));
                }
            }
            let Some((_, _, trial, timed)) = best else {
                return Err(unresolved());
            };
            waits[robot] = trial;
            current[robot] = timed;
        }
        fixed.push(robot);
    }
    Ok(Separated {
        waits,
        robots: current,
        order: order.to_vec(),
    })
}

/// The circles `robot` may wait on to delay a conflict at `time`: those it leaves before then,
/// latest first, at most [`CANDIDATE_CIRCLES`].
fn candidates(robot: &Timed, time: f64) -> Vec<usize> {
    let left = robot.departures.partition_point(|&t| t <= time);
    (0..left).rev().take(CANDIDATE_CIRCLES).collect()
}

/// How much later `timed` ends than `original`, seconds.
fn delay(original: &Timed, timed: &Timed) -> f64 {
    timed.trajectory.end_time() - original.trajectory.end_time()
}

/// The earliest conflict of `timed` with any of the robots `fixed` (indices into `robots`),
/// and with whom.
fn earliest_conflict(
    timed: &Timed,
    robots: &[Timed],
    fixed: &[usize],
    separation: f64,
    after: AfterUpload,
) -> Option<(usize, Approach)> {
    let own = &timed.trajectory;
    fixed
        .iter()
        .filter_map(|&other| {
            let theirs = &robots[other].trajectory;
            first_conflict(
                own,
                theirs,
                separation,
                pair_horizon(own, theirs, after),
                DISTANCE_TOLERANCE,
            )
            .map(|conflict| (other, conflict))
        })
        .min_by(|a, b| a.1.time.total_cmp(&b.1.time))
}

/// What a robot does once its upload is complete.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum AfterUpload {
    /// It docks at the end node and leaves the field: it meets no robot after its `t_full`.
    #[default]
    Dock,
    /// It keeps circling its end circle at its speed for ever (a Dubins car cannot stop).
    Circle,
}

/// Until when two robots share the field: the earlier end when robots dock, the later end plus
/// one second when they circle on (robots on one end circle keep a constant distance from then
/// on, and distinct end circles are checked at validation to be far enough apart).
pub fn pair_horizon(a: &Trajectory, b: &Trajectory, after: AfterUpload) -> f64 {
    match after {
        AfterUpload::Dock => a.end_time().min(b.end_time()),
        AfterUpload::Circle => a.end_time().max(b.end_time()) + 1.0,
    }
}
