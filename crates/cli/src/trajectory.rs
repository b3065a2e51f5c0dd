//! Sampled trajectories for robot controllers and simulators:
//! `agent, t, x, y, heading, turn_rate, node`.

use std::fmt::Write as _;

use datamule_geometry::{Pose, Segment, angle_difference};

use datamule::{AgentPlan, SegmentRecord};

/// The header line of [`trajectory_csv`].
pub const TRAJECTORY_HEADER: &str = "agent,t,x,y,heading,turn_rate,node";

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

/// The trajectory as CSV with the header `agent,t,x,y,heading,turn_rate,node`: the agent's number
/// (counted from 1, as the figures label it), seconds, metres, radians, rad/s, and the node the
/// robot is reading (or uploading to) at `t`, empty while it travels. Times are rounded to the
/// nanosecond, so a step of 0.1 s prints `0.3`, not `0.30000000000000004`.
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
///     start_visit: None, visits: vec![], end_visit: visit, t_full: 2.0,
/// };
/// let csv = datamule_cli::trajectory::trajectory_csv(&agent, 4.0, 1.0);
/// assert_eq!(csv.lines().nth(2), Some("1,1,4,0,0,0,"));
/// assert_eq!(csv.lines().last(), Some("1,2,8,0,0,0,E1"));
/// ```
pub fn trajectory_csv(agent: &AgentPlan, speed: f64, dt: f64) -> String {
    let mut text = String::from(TRAJECTORY_HEADER);
    text.push('\n');
    for s in sample(agent, speed, dt) {
        let t = (s.t * 1e9).round() / 1e9;
        let node = agent
            .visits
            .iter()
            .chain(std::iter::once(&agent.end_visit))
            // Within rounding: the last sample is at the last segment's end, which may differ
            // from `t_full` in the last bit.
            .find(|visit| {
                let slack = 1e-9 * visit.leave.abs().max(1.0);
                visit.arrival - slack <= s.t && s.t <= visit.leave + slack
            })
            .map_or("", |visit| visit.node.as_str());
        let _ = writeln!(
            text,
            "{},{t},{},{},{},{},{node}",
            agent.agent + 1,
            s.pose.position.x,
            s.pose.position.y,
            s.pose.heading,
            s.turn_rate
        );
    }
    text
}

fn sample_segment(record: &SegmentRecord, speed: f64, t: f64) -> Sample {
    let segment = datamule::record::record_segment(record);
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

#[cfg(test)]
mod tests {
    use super::*;
    use datamule::{PlanOptions, Scenario, plan};

    const SCENARIO: &str = r#"(
        field: (width: 100.0, height: 80.0),
        agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw, start_angle: 1.0)],
        end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: cw)],
        sensors: [
            (id: "N1", center: (30.0, 60.0), radius: 5.0, rotation: cw),
            (id: "N2", center: (70.0, 50.0), radius: 8.0, rotation: ccw, initial_angle: 2.0),
        ],
        obstacles: [(vertices: [(45.0, 20.0), (55.0, 22.0), (50.0, 35.0)])],
    )"#;

    #[test]
    fn samples_move_at_the_robot_speed_and_turn_as_reported() {
        let scenario = Scenario::from_ron_str(SCENARIO).expect("valid");
        let plan = plan(&scenario, &PlanOptions::new(1)).expect("plans");
        let agent = &plan.agents[0];
        let (speed, dt) = (scenario.robot().speed, 0.05);
        let samples = sample(agent, speed, dt);
        assert_eq!(samples.first().map(|s| s.t), Some(0.0));
        assert_eq!(samples.last().map(|s| s.t), Some(agent.t_full));
        for pair in samples.windows(2) {
            let step = pair[1].t - pair[0].t;
            let moved = pair[0].pose.position.distance(pair[1].pose.position);
            // A chord is never longer than the arc driven at speed v.
            assert!(moved <= speed * step + 1e-9, "moved {moved} in {step} s");
            // Within one segment the heading changes by turn_rate · dt.
            if pair[0].turn_rate == pair[1].turn_rate {
                let turned = angle_difference(pair[1].pose.heading, pair[0].pose.heading);
                let expected = angle_difference(pair[0].turn_rate * step, 0.0);
                assert!((turned - expected).abs() < 1e-6 || moved < speed * step - 1e-6);
            }
            assert!(pair[0].pose.heading > -std::f64::consts::PI - 1e-12);
            assert!(pair[0].pose.heading <= std::f64::consts::PI + 1e-12);
        }
        // The start is the start pose on the start circle.
        let start = scenario.starts()[0]
            .circle
            .pose_at(scenario.starts()[0].start_angle);
        assert!(samples[0].pose.position.distance(start.position) < 1e-9);
        // Turn rates are 0 or ±v/R for the radii in the plan.
        assert!(samples.iter().all(|s| s.turn_rate == 0.0
            || (s.turn_rate.abs() * 8.0 - speed).abs() < 1e-9
            || (s.turn_rate.abs() * 5.0 - speed).abs() < 1e-9
            || (s.turn_rate.abs() * 4.0 - speed).abs() < 1e-9));
    }

    #[test]
    fn no_segments_no_samples() {
        let scenario = Scenario::from_ron_str(SCENARIO).expect("valid");
        let mut agent = plan(&scenario, &PlanOptions::new(1))
            .expect("plans")
            .agents
            .remove(0);
        agent.segments.clear();
        assert!(sample(&agent, 4.0, 0.1).is_empty());
        assert_eq!(
            trajectory_csv(&agent, 4.0, 0.1),
            "agent,t,x,y,heading,turn_rate,node\n"
        );
    }
}
