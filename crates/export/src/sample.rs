//! Poses on a plan's segments at given times ([`pose_at`](crate::sample::pose_at)), sampled
//! every `dt` seconds ([`sample_robot`](crate::sample::sample_robot)), with the segment's role
//! and the node being read at each sample.
//!
//! Positions lie on the segments exactly: a line's point at the fraction of its time elapsed,
//! an arc's point at its start angle plus that fraction of its sweep (a robot drives at
//! constant speed, so time and arc length are proportional).

use datamule_format::{AgentPlan, SegmentRecord, SegmentRole, VisitRecord};

use crate::error::ExportError;

/// The most samples one robot gets (the CLI's trajectory cap): a plan lasting days at a small
/// step, or a tiny `--dt`, is refused with [`ExportError::TooManySamples`] naming the robot.
pub const MAX_SAMPLES: u64 = 1_000_000;

/// A robot's pose: position (metres, field frame) and heading (radians counter-clockwise from
/// the x axis, in `(−π, π]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// `[x, y]`, metres.
    pub position: [f64; 2],
    /// Heading, radians in `(−π, π]`.
    pub heading: f64,
}

/// One sample of a robot's plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time, seconds from the plan's start.
    pub t: f64,
    /// Pose at `t`.
    pub pose: Pose,
    /// Angular velocity, rad/s: 0 on lines, `±v / radius` on arcs (positive counter-clockwise).
    pub turn_rate: f64,
    /// The role of the segment driven at `t` (at a joint, the earlier segment's).
    pub role: SegmentRole,
    /// The node being read (or uploaded to) at `t`, if any.
    pub node: Option<String>,
}

/// The pose on `segment` at time `t` (clamped to the segment's times).
///
/// ```
/// use datamule_format::{SegmentRecord, SegmentRole};
/// use datamule_export::sample::pose_at;
/// let arc = SegmentRecord::Arc { role: SegmentRole::Visit, center: [0.0, 0.0], radius: 2.0,
///     start_angle: 0.0, sweep: std::f64::consts::PI, start_time: 0.0, end_time: 4.0 };
/// let half = pose_at(&arc, 2.0); // a quarter turn counter-clockwise: (0, 2), heading west
/// assert!(half.position[0].abs() < 1e-12 && (half.position[1] - 2.0).abs() < 1e-12);
/// assert!((half.heading - std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn pose_at(segment: &SegmentRecord, t: f64) -> Pose {
    let (position, heading) = segment.pose_at(t);
    let heading = match segment {
        SegmentRecord::Line { .. } => heading,
        SegmentRecord::Arc { .. } => wrap_angle(heading),
    };
    Pose { position, heading }
}

/// The point of the circle (`center`, `radius`) at polar angle `angle`.
pub fn point_on_circle(center: [f64; 2], radius: f64, angle: f64) -> [f64; 2] {
    [
        center[0] + radius * angle.cos(),
        center[1] + radius * angle.sin(),
    ]
}

/// The point where `segment` starts.
pub fn start_point(segment: &SegmentRecord) -> [f64; 2] {
    pose_at(segment, segment.start_time()).position
}

/// The point where `segment` ends.
pub fn end_point(segment: &SegmentRecord) -> [f64; 2] {
    match *segment {
        SegmentRecord::Line { to, .. } => to,
        SegmentRecord::Arc {
            center,
            radius,
            start_angle,
            sweep,
            ..
        } => point_on_circle(center, radius, start_angle + sweep),
    }
}

/// Checks that every segment of `agent` has finite numbers, a positive radius and times that
/// do not run backwards.
///
/// # Errors
/// [`ExportError::EmptyRobot`], [`ExportError::BadSegment`] naming the robot and segment (from 1).
pub fn check_robot(agent: &AgentPlan) -> Result<(), ExportError> {
    let robot = agent.agent + 1;
    if agent.segments.is_empty() {
        return Err(ExportError::EmptyRobot { robot });
    }
    let mut previous_end = f64::NEG_INFINITY;
    for (index, segment) in agent.segments.iter().enumerate() {
        let bad = |problem| ExportError::BadSegment {
            robot,
            segment: index + 1,
            problem,
        };
        let numbers: Vec<f64> = match *segment {
            SegmentRecord::Line { from, to, .. } => vec![from[0], from[1], to[0], to[1]],
            SegmentRecord::Arc {
                center,
                radius,
                start_angle,
                sweep,
                ..
            } => {
                if radius.is_nan() || radius <= 0.0 {
                    return Err(bad("an arc's radius is not positive"));
                }
                vec![center[0], center[1], radius, start_angle, sweep]
            }
        };
        let (start, end) = (segment.start_time(), segment.end_time());
        if !numbers.iter().chain([&start, &end]).all(|v| v.is_finite()) {
            return Err(bad("a number is not finite"));
        }
        if end < start || start < previous_end - 1e-9 * start.abs().max(1.0) {
            return Err(bad("its times run backwards"));
        }
        previous_end = end;
    }
    Ok(())
}

/// Samples `agent` every `dt` seconds from its first segment's start to its last segment's
/// end, the last sample at that end exactly, with the robot's `speed` for the turn rates.
///
/// # Errors
/// [`ExportError::Option`] for a `dt` that is not positive, [`ExportError::TooManySamples`]
/// beyond [`MAX_SAMPLES`], and what [`check_robot`] finds.
pub fn sample_robot(agent: &AgentPlan, speed: f64, dt: f64) -> Result<Vec<Sample>, ExportError> {
    check_dt(dt)?;
    check_robot(agent)?;
    let (first, last) = (
        &agent.segments[0],
        &agent.segments[agent.segments.len() - 1],
    );
    let (begin, end) = (first.start_time(), last.end_time());
    let steps = ((end - begin) / dt).floor().max(0.0);
    if steps + 2.0 > MAX_SAMPLES as f64 {
        let needed = (end - begin) / (MAX_SAMPLES - 2) as f64;
        return Err(ExportError::TooManySamples {
            robot: agent.agent + 1,
            samples: steps + 2.0,
            cap: MAX_SAMPLES,
            dt,
            duration: end - begin,
            suggested: 10f64.powf(needed.log10().ceil()),
        });
    }
    let stays = stays(agent);
    let mut times: Vec<f64> = (0..=steps as u64).map(|i| begin + i as f64 * dt).collect();
    if times.last().is_none_or(|&t| t < end) {
        times.push(end);
    }
    let mut cursor = 0;
    let mut stay = 0;
    let mut samples = Vec::with_capacity(times.len());
    for t in times {
        let t = t.min(end);
        while cursor + 1 < agent.segments.len() && t > agent.segments[cursor].end_time() {
            cursor += 1;
        }
        let segment = &agent.segments[cursor];
        while stay < stays.len() && t > stays[stay].leave + slack(stays[stay].leave) {
            stay += 1;
        }
        let node = stays
            .get(stay)
            .filter(|visit| visit.arrival - slack(visit.arrival) <= t)
            .map(|visit| visit.node.clone());
        samples.push(Sample {
            t,
            pose: pose_at(segment, t),
            turn_rate: turn_rate(segment, speed),
            role: segment.role(),
            node,
        });
    }
    Ok(samples)
}

/// The stays of `agent` in time order: the start stay (if recorded), the sensor visits, the
/// upload.
pub fn stays(agent: &AgentPlan) -> Vec<&VisitRecord> {
    agent
        .start_visit
        .iter()
        .chain(&agent.visits)
        .chain(std::iter::once(&agent.end_visit))
        .collect()
}

/// The snake-case name of a segment role, as the plan file writes it.
pub fn role_name(role: SegmentRole) -> &'static str {
    match role {
        SegmentRole::Start => "start",
        SegmentRole::Travel => "travel",
        SegmentRole::Obstacle => "obstacle",
        SegmentRole::Jog => "jog",
        SegmentRole::Turn => "turn",
        SegmentRole::Visit => "visit",
        SegmentRole::Upload => "upload",
    }
}

/// Refuses a sampling step that is not a positive finite number of seconds.
///
/// # Errors
/// [`ExportError::Option`] naming `--dt`.
pub fn check_dt(dt: f64) -> Result<(), ExportError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(ExportError::Option {
            name: "--dt",
            expected: "a positive number of seconds",
            value: dt.to_string(),
        })
    }
}

/// Angular velocity on `segment` at `speed`: 0 on lines, `±speed / radius` on arcs.
fn turn_rate(segment: &SegmentRecord, speed: f64) -> f64 {
    match *segment {
        SegmentRecord::Line { .. } => 0.0,
        SegmentRecord::Arc { radius, sweep, .. } => sweep.signum() * speed / radius,
    }
}

/// Rounding slack of a plan time: a sample at a stay's end belongs to the stay.
fn slack(time: f64) -> f64 {
    1e-9 * time.abs().max(1.0)
}

/// `angle` in `(−π, π]`.
fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}
