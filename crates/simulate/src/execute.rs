//! One run of one robot: its plan driven at its true speed under a policy, the downloads
//! integrated on every stay, the pieces it drove kept for the separation check.

use std::f64::consts::TAU;

use crate::download::{Phase, transfer};
use crate::model::{NodeModel, PlannedSegment, RobotModel, Shape, SimModel, StayKind};
use crate::params::Policy;
use crate::trajectory::{Motion, Trajectory};

/// A download counts as complete when at most this fraction of the node's data is missing
/// (the plan's own rounding).
pub const DATA_TOLERANCE: f64 = 1e-9;

/// Extra loops a reactive robot drives on one circle at most (a node out of range for ever
/// would otherwise keep it there).
pub const MAX_EXTRA_LOOPS: u32 = 1000;

/// What one robot did in one run.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RobotRun {
    pub trajectory: Trajectory,
    /// When its upload completed (the end of its driven plan if it never did), seconds.
    pub end_time: f64,
    /// Bytes it read (start node and sensors).
    pub collected: f64,
    /// Bytes it uploaded.
    pub uploaded: f64,
    /// Sensor visits and start stays left with part of the data.
    pub short: usize,
    /// The largest `|arrival − planned arrival|` over its sensor visits and the upload, seconds.
    pub max_arrival_offset: f64,
}

/// The errors of one robot in one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RobotNoise {
    pub delay: f64,
    /// `1 + e`.
    pub speed_factor: f64,
}

/// Drives `robot` once. `node_factors[i]` is node `i`'s `1 + e_n`.
pub(crate) fn execute(
    model: &SimModel,
    robot: &RobotModel,
    noise: RobotNoise,
    node_factors: &[f64],
    policy: Policy,
) -> RobotRun {
    let speed = model.speed * noise.speed_factor;
    let mut run = RobotRun {
        trajectory: Trajectory::default(),
        end_time: 0.0,
        collected: 0.0,
        uploaded: 0.0,
        short: 0,
        max_arrival_offset: 0.0,
    };
    // Before its delayed start the robot circles its start circle (the start stay below).
    let mut t = noise.delay;
    for stay in &robot.stays {
        let node = &model.nodes[stay.node];
        let omega_robot = stay.sign * speed / node.orbit.radius;
        // The travel leg, stretched by the buffer under resync.
        let leg = &robot.segments[stay.leg.clone()];
        let leg_time: f64 = leg.iter().map(|s| s.end - s.start).sum::<f64>() / noise.speed_factor;
        let mut stretch = 1.0;
        if let (Policy::Resync, Some(buffer)) = (policy, stay.buffer) {
            let offset = t + leg_time - stay.planned_arrival;
            let corrected = if offset > 0.0 {
                leg_time - offset.min(buffer.late)
            } else {
                leg_time + (-offset).min(buffer.early)
            };
            if leg_time > 0.0 {
                stretch = corrected.max(0.0) / leg_time;
            }
        }
        t = drive(&mut run.trajectory, leg, t, stretch / noise.speed_factor);
        // The stay: the robot's angle is linear in time from its arrival.
        let (t_from, angle_from) = if stay.kind == StayKind::Start {
            // It has circled its start circle since t = 0, reaching the start angle at t.
            (0.0, stay.arrival_angle - omega_robot * t)
        } else {
            (t, stay.arrival_angle)
        };
        if stay.kind == StayKind::Start && t > 0.0 {
            let orbit = node.orbit;
            run.trajectory.push(
                0.0,
                t,
                Motion::Arc {
                    center: orbit.center,
                    radius: orbit.radius,
                    angle0: angle_from,
                    omega: omega_robot,
                },
            );
        }
        if stay.kind != StayKind::Start {
            run.max_arrival_offset = run.max_arrival_offset.max((t - stay.planned_arrival).abs());
        }
        t = drive(
            &mut run.trajectory,
            &robot.segments[stay.arcs.clone()],
            t,
            1.0 / noise.speed_factor,
        );
        let phase = stay_phase(
            node,
            node_factors[stay.node],
            model.speed,
            omega_robot,
            t_from,
            angle_from,
        );
        match stay.kind {
            StayKind::Start | StayKind::Sensor => {
                let data = node.data;
                let mut done = transfer(&model.rates, &phase, t, data);
                if done.completion.is_none() && policy == Policy::Reactive {
                    let period = TAU / omega_robot.abs();
                    let later = transfer(
                        &model.rates,
                        &phase,
                        t + f64::from(MAX_EXTRA_LOOPS) * period,
                        data,
                    );
                    if let Some(completion) = later.completion {
                        let loops = ((completion - t) / period - 1e-9).ceil().max(0.0);
                        let angle = angle_from + omega_robot * (t - t_from);
                        run.trajectory.push(
                            t,
                            t + loops * period,
                            Motion::Arc {
                                center: node.orbit.center,
                                radius: node.orbit.radius,
                                angle0: angle,
                                omega: omega_robot,
                            },
                        );
                        t += loops * period;
                    }
                    done = later;
                }
                let complete = done.bytes >= data * (1.0 - DATA_TOLERANCE);
                if !complete {
                    run.short += 1;
                }
                run.collected += if complete { data } else { done.bytes };
            }
            StayKind::Upload => {
                // After its last segment the robot circles the end circle for ever.
                let angle = angle_from + omega_robot * (t - t_from);
                run.trajectory.push(
                    t,
                    f64::INFINITY,
                    Motion::Arc {
                        center: node.orbit.center,
                        radius: node.orbit.radius,
                        angle0: angle,
                        omega: omega_robot,
                    },
                );
                let done = transfer(&model.rates, &phase, f64::INFINITY, run.collected);
                match done.completion {
                    Some(completion) => {
                        run.end_time = completion;
                        run.uploaded = run.collected;
                    }
                    None => run.end_time = t,
                }
            }
        }
    }
    run
}

/// The node's phase against the robot on the node's circle, from `t0` when the robot is at
/// `angle0` with angular rate `omega_robot`.
fn stay_phase(
    node: &NodeModel,
    factor: f64,
    speed: f64,
    omega_robot: f64,
    t0: f64,
    angle0: f64,
) -> Phase {
    let orbit = node.orbit;
    let omega_node = orbit.sign * speed * factor / orbit.radius;
    Phase {
        radius: orbit.radius,
        delta0: orbit.initial_angle + omega_node * t0 - angle0,
        slope: omega_node - omega_robot,
        t0,
    }
}

/// Appends `segments` from `t`, each lasting its planned duration times `scale`, and returns
/// when the last ends. Times are taken from the plan's absolute times (`t + (start − first
/// start)·scale`), so no rounding builds up along a long leg.
fn drive(trajectory: &mut Trajectory, segments: &[PlannedSegment], t: f64, scale: f64) -> f64 {
    let Some(first) = segments.first() else {
        return t;
    };
    let base = first.start;
    let at = |plan_time: f64| t + (plan_time - base) * scale;
    for segment in segments {
        let (t0, t1) = (at(segment.start), at(segment.end));
        let duration = t1 - t0;
        if duration <= 0.0 {
            continue;
        }
        let motion = match segment.shape {
            Shape::Line { from, to } => Motion::Line {
                from,
                velocity: (to - from) / duration,
            },
            Shape::Arc {
                center,
                radius,
                start_angle,
                sweep,
            } => Motion::Arc {
                center,
                radius,
                angle0: start_angle,
                omega: sweep / duration,
            },
        };
        trajectory.push(t0, t1, motion);
    }
    segments.last().map_or(t, |last| at(last.end))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drive_keeps_the_plans_times_under_scale_one() {
        let segments = [
            PlannedSegment {
                shape: Shape::Line {
                    from: glam::DVec2::ZERO,
                    to: glam::DVec2::new(4.0, 0.0),
                },
                start: 0.1,
                end: 1.1,
            },
            PlannedSegment {
                shape: Shape::Line {
                    from: glam::DVec2::new(4.0, 0.0),
                    to: glam::DVec2::new(8.0, 0.0),
                },
                start: 1.1,
                end: 2.1,
            },
        ];
        let mut trajectory = Trajectory::default();
        let end = drive(&mut trajectory, &segments, 0.1, 1.0);
        assert_eq!(end, 2.1);
        let end = drive(&mut Trajectory::default(), &segments, 1.0, 0.5);
        assert_eq!(end, 2.0);
        let p = trajectory.pieces[1].position(1.6);
        assert!((p - glam::DVec2::new(6.0, 0.0)).length() < 1e-12);
    }
}
