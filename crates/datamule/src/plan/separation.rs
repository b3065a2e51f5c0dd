//! Robots kept apart: after every agent's sub-path is planned, the team is re-timed with
//! waiting loops and S-jogs until every pair stays `robot.min_separation` apart at every
//! instant (`datamule-team`'s prioritized planning), and the plan reports the least distance
//! reached.

use datamule_aco_dynamic::{
    DynamicError, PathPart, SubPath, SubPathProblem, TimedSegment, retime_sub_path,
};
use datamule_format::AgentPlan;
use datamule_geometry::{Arc, Segment};
use datamule_team::{
    AfterUpload, DISTANCE_TOLERANCE, Delays, Separated, Timed, TimedPiece, Trajectory,
    closest_approach, pair_horizon, separate,
};

use crate::error::PlanError;
use crate::plan::buffers::{JogRoom, settle};
use crate::record::record_segment;

/// The sub-paths re-timed so that no two robots come closer than `separation` metres (no
/// change when `separation` is 0 or there is one robot).
///
/// # Errors
/// [`PlanError::Separation`] naming the two agents, the time and the place where no waiting
/// loops or jogs keep them apart.
pub(crate) fn separate_sub_paths(
    problems: &[SubPathProblem],
    sub_paths: Vec<SubPath>,
    separation: f64,
    after: AfterUpload,
    room: JogRoom<'_>,
) -> Result<Vec<SubPath>, PlanError> {
    if separation <= 0.0 || sub_paths.len() < 2 {
        return Ok(sub_paths);
    }
    let robots: Vec<Timed> = sub_paths
        .iter()
        .map(|sub_path| timed(sub_path, room))
        .collect();
    let retimed = |agent: usize, delays: &Delays| {
        delayed(&problems[agent], &sub_paths[agent], delays, room)
            .map(|sub_path| timed(&sub_path, room))
    };
    let Separated { delays, .. } =
        separate(&robots, separation, after, retimed).map_err(|error| match room.buffers {
            None => PlanError::Separation(error),
            Some(_) => PlanError::SeparationUnderTolerances(error),
        })?;
    sub_paths
        .iter()
        .zip(problems)
        .zip(&delays)
        .map(|((sub_path, problem), delays)| {
            if delays.is_none() {
                Ok(sub_path.clone())
            } else {
                // The resolver drove exactly these delays, so they succeed.
                delayed(problem, sub_path, delays, room)
                    .map_err(|source| PlanError::Retime { source })
            }
        })
        .collect()
}

/// `sub_path` driven with `delays`' waiting loops on top of its own and its legs lengthened by
/// `delays`' jogs; with timing tolerances, the jogs grown further until every leg carries its
/// time buffer ([`crate::plan::buffers::settle`]).
pub(crate) fn delayed(
    problem: &SubPathProblem,
    sub_path: &SubPath,
    delays: &Delays,
    room: JogRoom<'_>,
) -> Result<SubPath, DynamicError> {
    let extra = &delays.waits;
    let circles = extra.len().max(sub_path.waits.len());
    let waits = (0..circles)
        .map(|c| sub_path.waits.get(c).copied().unwrap_or(0) + extra.get(c).copied().unwrap_or(0))
        .collect();
    // Real jogs from here on: no estimated ones on top.
    let problem = problem.clone().with_waits(waits).with_buffer_estimate(None);
    let retime = |jogs: &[f64], slack: &[f64]| {
        let mut jogged = sub_path.clone();
        for (leg, &metres) in jogs.iter().enumerate() {
            if metres > 0.0 {
                let no_room = DynamicError::NoJogRoom { leg, extra: metres };
                let original = sub_path.legs.get(leg).ok_or(no_room.clone())?;
                jogged.legs[leg] = original
                    .lengthened(metres, room.radius, room.hulls, room.boundary.as_ref())
                    .ok_or(no_room)?;
            }
        }
        if slack.is_empty() {
            retime_sub_path(&problem, &jogged)
        } else {
            retime_sub_path(&problem.clone().with_arrival_slack(slack.to_vec()), &jogged)
        }
    };
    match &room.buffers {
        None => retime(&delays.jogs, &[]),
        Some(rule) => {
            let jogs = (0..sub_path.legs.len())
                .map(|leg| delays.jogs.get(leg).copied().unwrap_or(0.0))
                .collect();
            settle(rule, room, &sub_path.legs, jogs, retime)
        }
    }
}

/// The resolver's view of a sub-path: its timed pieces (each with its reach under the time
/// buffers' separation rule, when the scenario sets tolerances) and when it leaves each
/// circle it may wait on (the start, then every sensor node).
fn timed(sub_path: &SubPath, room: JogRoom<'_>) -> Timed {
    let departures = std::iter::once(sub_path.start_visit.leave_time)
        .chain(sub_path.visits.iter().map(|visit| visit.leave_time))
        .collect();
    let piece = |timed: &TimedSegment| TimedPiece {
        segment: timed.segment,
        start_time: timed.start_time,
        end_time: timed.end_time,
    };
    let trajectory = match &room.buffers {
        None => Trajectory::new(sub_path.segments.iter().map(piece).collect()),
        Some(rule) => {
            // Each stay's arc cut where the robot is surely on its circle, so that two robots
            // surely on two circles are taken at the circles' gap.
            let slack = rule.slack(sub_path, room);
            let (mut pieces, mut reach, mut confined) = (Vec::new(), Vec::new(), Vec::new());
            for timed in &sub_path.segments {
                let cuts = match (timed.part, timed.segment) {
                    (PathPart::OnCircle { circle }, Segment::Arc(arc)) => {
                        let (from, to) = slack.confined(circle);
                        split_arc(arc, timed.start_time, timed.end_time, from, to)
                    }
                    _ => vec![(piece(timed), false)],
                };
                for (cut, surely_on) in cuts {
                    reach.push(slack.reach(timed.part, cut.start_time, cut.end_time));
                    confined.push(surely_on);
                    pieces.push(cut);
                }
            }
            Trajectory::with_reach(pieces, reach).with_confinement(confined)
        }
    };
    Timed {
        trajectory,
        departures,
    }
}

/// `arc`, driven from `start` to `end`, cut at `from` and `to` (where they fall inside): the
/// pieces in order, each marked whether it lies within `[from, to]`.
fn split_arc(arc: Arc, start: f64, end: f64, from: f64, to: f64) -> Vec<(TimedPiece, bool)> {
    let mut times = vec![start];
    times.extend([from, to].into_iter().filter(|&t| t > start && t < end));
    times.push(end);
    let duration = end - start;
    let angle_at = |t: f64| {
        if duration > 0.0 {
            arc.start_angle + arc.sweep * (t - start) / duration
        } else {
            arc.start_angle
        }
    };
    times
        .windows(2)
        .filter(|w| w[1] > w[0] || duration <= 0.0)
        .map(|w| {
            let piece = TimedPiece {
                segment: Segment::Arc(Arc {
                    center: arc.center,
                    radius: arc.radius,
                    start_angle: angle_at(w[0]),
                    sweep: angle_at(w[1]) - angle_at(w[0]),
                }),
                start_time: w[0],
                end_time: w[1],
            };
            let middle = 0.5 * (w[0] + w[1]);
            (piece, middle >= from && middle <= to)
        })
        .collect()
}

/// The least distance between two robots of the plan while both are in the field (see
/// [`AfterUpload`]), metres; `None` for one robot.
pub(crate) fn min_separation(agents: &[AgentPlan], after: AfterUpload) -> Option<f64> {
    let robots: Vec<Timed> = agents
        .iter()
        .map(|agent| Timed {
            trajectory: Trajectory::new(
                agent
                    .segments
                    .iter()
                    .map(|record| TimedPiece {
                        segment: record_segment(record),
                        start_time: record.start_time(),
                        end_time: record.end_time(),
                    })
                    .collect(),
            ),
            departures: Vec::new(),
        })
        .collect();
    (0..robots.len())
        .flat_map(|a| (a + 1..robots.len()).map(move |b| (a, b)))
        .map(|(a, b)| {
            let (a, b) = (&robots[a].trajectory, &robots[b].trajectory);
            closest_approach(a, b, pair_horizon(a, b, after), DISTANCE_TOLERANCE).distance
        })
        .reduce(f64::min)
}
