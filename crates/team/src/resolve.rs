//! Prioritized planning with waiting loops: robots are fixed one at a time, each later robot
//! waiting whole loops on earlier circles until it keeps clear of every fixed one.

use glam::DVec2;

use crate::approach::{Approach, DISTANCE_TOLERANCE, first_conflict};
use crate::trajectory::Trajectory;

/// At most this many rounds (one added waiting loop each) per robot and priority order.
pub const MAX_ROUNDS: usize = 40;

/// At most this many circles before a conflict are tried for a waiting loop.
pub const CANDIDATE_CIRCLES: usize = 8;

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
/// radio range). The robots are fixed in order of decreasing end time (the longest is never
/// delayed), then in the rotations of that order if one fails; each robot, against the fixed
/// ones, finds its first conflict and waits one more loop on the circle (among the
/// [`CANDIDATE_CIRCLES`] left last before the conflict) that moves the conflict furthest, at
/// most [`MAX_ROUNDS`] times.
///
/// # Errors
/// [`SeparationError::Unresolved`] naming the robots, time and place of the last conflict.
pub fn separate<E>(
    robots: &[Timed],
    separation: f64,
    mut retime: impl FnMut(usize, &[u32]) -> Result<Timed, E>,
) -> Result<Separated, SeparationError> {
    let mut base: Vec<usize> = (0..robots.len()).collect();
    base.sort_by(|&a, &b| {
        let end = |r: usize| robots[r].trajectory.end_time();
        end(b).total_cmp(&end(a)).then(a.cmp(&b))
    });
    let mut last_error = None;
    for rotation in 0..robots.len().max(1) {
        let mut order = base.clone();
        order.rotate_left(rotation);
        match separate_in_order(robots, separation, &order, &mut retime) {
            Ok(separated) => return Ok(separated),
            Err(error) => last_error = Some(error),
        }
    }
    Err(last_error.expect("at least one order is tried"))
}

fn separate_in_order<E>(
    robots: &[Timed],
    separation: f64,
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
        while let Some((other, conflict)) = earliest_conflict(&current, robot, &fixed, separation) {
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
                let mut scratch = current.clone();
                scratch[robot] = timed.clone();
                let found = earliest_conflict(&scratch, robot, &fixed, separation);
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

/// The earliest conflict of `robot` with any of `fixed`, and with whom.
fn earliest_conflict(
    robots: &[Timed],
    robot: usize,
    fixed: &[usize],
    separation: f64,
) -> Option<(usize, Approach)> {
    let horizon = horizon(robots);
    fixed
        .iter()
        .filter_map(|&other| {
            first_conflict(
                &robots[robot].trajectory,
                &robots[other].trajectory,
                separation,
                horizon,
                DISTANCE_TOLERANCE,
            )
            .map(|conflict| (other, conflict))
        })
        .min_by(|a, b| a.1.time.total_cmp(&b.1.time))
}

/// Until every robot has finished, plus one second of circling (robots on one end circle keep
/// a constant distance from then on).
pub fn horizon(robots: &[Timed]) -> f64 {
    robots
        .iter()
        .map(|robot| robot.trajectory.end_time())
        .fold(0.0, f64::max)
        + 1.0
}
