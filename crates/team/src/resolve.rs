//! Prioritized planning with delays: robots are fixed one at a time, each later robot waiting
//! whole loops on earlier circles or lengthening earlier legs by S-jogs until it keeps clear of
//! every fixed one.

use glam::DVec2;

use crate::approach::{Approach, DISTANCE_TOLERANCE, first_conflict};
use crate::trajectory::Trajectory;

/// At most this many rounds (one added waiting loop each) per robot and priority order.
pub const MAX_ROUNDS: usize = 40;

/// At most this many circles before a conflict are tried for a waiting loop.
pub const CANDIDATE_CIRCLES: usize = 8;

/// The lengths a jog candidate adds to a leg, metres, smallest first: a waiting loop moves a
/// robot by a whole circle, a jog by any amount (a fraction of a metre separates two robots
/// that share an end circle).
pub const JOG_STEPS: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];

/// At most this many legs before a conflict are tried for a jog (the latest first).
pub const JOG_LEGS: usize = 3;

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

/// The delays of one robot.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Delays {
    /// `waits[circle]`: whole waiting loops before leaving circle `circle` (indexing as
    /// [`Timed::departures`]).
    pub waits: Vec<u32>,
    /// `jogs[leg]`: metres an S-jog adds to leg `leg`, the leg that leaves circle `leg`.
    pub jogs: Vec<f64>,
}

impl Delays {
    /// No delay on any of `circles` circles (and their legs).
    pub fn none(circles: usize) -> Self {
        Self {
            waits: vec![0; circles],
            jogs: vec![0.0; circles],
        }
    }

    /// Whether nothing is delayed.
    pub fn is_none(&self) -> bool {
        self.waits.iter().all(|&w| w == 0) && self.jogs.iter().all(|&j| j == 0.0)
    }
}

/// The outcome: the delays per robot, and the re-timed robots.
#[derive(Debug, Clone, PartialEq)]
pub struct Separated {
    /// `delays[robot]`: its waiting loops and jogs.
    pub delays: Vec<Delays>,
    /// The robots with those delays.
    pub robots: Vec<Timed>,
    /// The order in which the robots were fixed (the first is never delayed).
    pub order: Vec<usize>,
}

/// Why no separation was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SeparationError {
    /// Every priority order tried left two robots too close.
    #[error(
        "agents {} and {} come within {distance:.3} m of each other (at least {separation} m wanted) at t = {time:.2} s near ({:.2}, {:.2}); no waiting loops or jogs keep them apart",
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

/// Keeps every pair of robots at least `separation` apart by waiting loops and jogs.
///
/// `robots` are the plans without delays; `retime(robot, delays)` drives robot `robot` again
/// with those delays (an error when that timing is infeasible, say a node out of radio range
/// or no room for a jog). Robots are fixed one at a time in a priority order; each robot,
/// against the fixed ones, finds its first conflict and takes the one more delay that moves
/// the conflict furthest (then ends first): a waiting loop on one of the
/// [`CANDIDATE_CIRCLES`] circles it leaves last before the conflict, or one of the
/// [`JOG_STEPS`] added to one of the [`JOG_LEGS`] legs it starts last before it; at most
/// [`MAX_ROUNDS`] times. Every order is tried for up to [`MAX_PERMUTED`] robots (the
/// rotations of the longest-first order beyond), and the separated team that finishes first
/// (then with the least total time) is kept; the orders stop at the first team that finishes
/// when it would unseparated (its latest robot is not delayed).
///
/// # Errors
/// [`SeparationError::Unresolved`] naming the robots, time and place of the last conflict.
pub fn separate<E>(
    robots: &[Timed],
    separation: f64,
    after: AfterUpload,
    mut retime: impl FnMut(usize, &Delays) -> Result<Timed, E>,
) -> Result<Separated, SeparationError> {
    let mut base: Vec<usize> = (0..robots.len()).collect();
    base.sort_by(|&a, &b| {
        let end = |r: usize| robots[r].trajectory.end_time();
        end(b).total_cmp(&end(a)).then(a.cmp(&b))
    });
    let floor = robots
        .iter()
        .map(|robot| robot.trajectory.end_time())
        .fold(0.0, f64::max);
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
                    .is_some_and(|(m, _, s)| *m <= floor || s.delays.iter().all(Delays::is_none))
                {
                    // Nothing had to wait, or the team finishes when it would unseparated:
                    // no order finishes earlier (a delay almost never speeds a robot up).
                    break;
                }
            }
            Err(error) => last_error = Some(error),
        }
    }
    match (best, last_error) {
        (Some((_, _, separated)), _) => Ok(separated),
        (None, Some(error)) => Err(error),
        (None, None) => Ok(Separated {
            delays: Vec::new(),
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
    retime: &mut impl FnMut(usize, &Delays) -> Result<Timed, E>,
) -> Result<Separated, SeparationError> {
    let mut current = robots.to_vec();
    let mut delays: Vec<Delays> = robots
        .iter()
        .map(|robot| Delays::none(robot.departures.len()))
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
            let mut best: Option<(f64, f64, Delays, Timed)> = None;
            for trial in trials(&delays[robot], &current[robot], conflict.time) {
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
            delays[robot] = trial;
            current[robot] = timed;
        }
        fixed.push(robot);
    }
    Ok(Separated {
        delays,
        robots: current,
        order: order.to_vec(),
    })
}

/// The delays tried against a conflict at `time`, each `current` plus one more: a waiting loop
/// on each circle the robot leaves before then (latest first, at most [`CANDIDATE_CIRCLES`]),
/// then each of the [`JOG_STEPS`] on the legs that leave the latest [`JOG_LEGS`] of them.
fn trials(current: &Delays, robot: &Timed, time: f64) -> Vec<Delays> {
    let left = robot.departures.partition_point(|&t| t <= time);
    let circles = (0..left).rev();
    let waits = circles.clone().take(CANDIDATE_CIRCLES).map(|circle| {
        let mut trial = current.clone();
        trial.waits[circle] += 1;
        trial
    });
    let jogs = circles.take(JOG_LEGS).flat_map(|leg| {
        JOG_STEPS.iter().map(move |step| {
            let mut trial = current.clone();
            trial.jogs[leg] += step;
            trial
        })
    });
    waits.chain(jogs).collect()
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
