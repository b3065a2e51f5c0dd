//! Sampled trajectories for robot controllers and simulators: `t, x, y, heading, turn_rate`.

use std::fmt::Write as _;

use datamule_geometry::{Pose, Segment, angle_difference};

use crate::plan_file::{AgentPlan, SegmentRecord};

/// One sample of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, seconds.
    pub t: f64,
    /// Pose at `t` (metres; heading in radians, in `(-π, π]`).
    pub pose: Pose,
    /// Angular velocity `u(t)`, rad/s: 0 on lines, `±v / radius` on arcs (positive
    /// counter-clockwise).
    pub turn_rate: f64,
}

/// The state of `agent` at time `t`, clamped to `[0, t_full]`; `None` for an agent without
/// segments.
pub fn sample_at(agent: &AgentPlan, speed: f64, t: f64) -> Option<Sample> {
    let first = agent.segments.first()?;
    let last = agent.segments.last()?;
    let t = t.clamp(first.start_time(), last.end_time());
    let record = agent
        .segments
        .iter()
        .find(|s| t <= s.end_time())
        .unwrap_or(last);
    Some(sample_segment(record, speed, t))
}

/// Samples every `dt` seconds from 0 to `t_full`, the last sample at `t_full` exactly.
pub fn sample(agent: &AgentPlan, speed: f64, dt: f64) -> Vec<Sample> {
    let Some(last) = agent.segments.last() else {
        return Vec::new();
    };
    let end = last.end_time();
    if !(dt.is_finite() && dt > 0.0) {
        return Vec::new();
    }
    let steps = (end / dt).floor() as u64;
    let mut samples: Vec<Sample> = (0..=steps)
        .filter_map(|i| sample_at(agent, speed, i as f64 * dt))
        .collect();
    if samples.last().is_none_or(|s| s.t < end) {
        samples.extend(sample_at(agent, speed, end));
    }
    samples
}

/// The trajectory as CSV with the header `t,x,y,heading,turn_rate` (seconds, metres, radians,
/// rad/s).
///
/// # Examples
/// ```
/// use datamule::{AgentPlan, SegmentRecord, SegmentRole, VisitRecord};
/// let visit = VisitRecord { node: "E1".into(), arrival: 2.0, leave: 2.0, arrival_angle: 0.0,
///     distance: 0.0, zone: 1, rate: 1.0, data: 0.0, download_time: 0.0, loops: 0 };
/// let agent = AgentPlan {
///     agent: 0, start: "S1".into(), end: "E1".into(), sequence: vec![], estimated_time: 2.0,
///     segments: vec![SegmentRecord::Line { role: SegmentRole::Travel, from: [0.0, 0.0],
///         to: [8.0, 0.0], start_time: 0.0, end_time: 2.0 }],
///     visits: vec![], end_visit: visit, t_full: 2.0,
/// };
/// let csv = datamule::trajectory::trajectory_csv(&agent, 4.0, 1.0);
/// assert_eq!(csv.lines().nth(2), Some("1,4,0,0,0"));
/// ```
pub fn trajectory_csv(agent: &AgentPlan, speed: f64, dt: f64) -> String {
    let mut text = String::from("t,x,y,heading,turn_rate\n");
    for s in sample(agent, speed, dt) {
        let _ = writeln!(
            text,
            "{},{},{},{},{}",
            s.t, s.pose.position.x, s.pose.position.y, s.pose.heading, s.turn_rate
        );
    }
    text
}

fn sample_segment(record: &SegmentRecord, speed: f64, t: f64) -> Sample {
    let segment = record.segment();
    let duration = record.end_time() - record.start_time();
    let fraction = if duration > 0.0 {
        ((t - record.start_time()) / duration).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut pose = segment.pose_at(fraction * segment.length());
    // Headings are reported in (-π, π].
    pose.heading = angle_difference(pose.heading, 0.0);
    let turn_rate = match segment {
        Segment::Line(_) => 0.0,
        Segment::Arc(arc) => arc.turn_sign() * speed / arc.radius,
    };
    Sample { t, pose, turn_rate }
}
