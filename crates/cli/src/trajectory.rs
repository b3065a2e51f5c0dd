//! Sampled trajectories for robot controllers and simulators:
//! `agent, t, x, y, heading, turn_rate, node`.

use std::fmt::Write as _;

use datamule::geometry::{Pose, Segment, angle_difference};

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

/// The most samples [`sample`] and [`trajectory_csv`] write for one agent (about 60 MB of
/// CSV): a plan lasting days at the default step of 0.1 s, or a tiny `--dt`, is refused with a
/// [`TooManySamples`] naming the agent rather than filling the memory.
pub const MAX_TRAJECTORY_SAMPLES: u64 = 1_000_000;

/// A trajectory would have more than [`MAX_TRAJECTORY_SAMPLES`] samples: sample less often
/// (a larger `--dt`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "agent {agent}: a trajectory sampled every {dt} s over {duration} s would have {samples:.3e} \
     samples, more than the cap of {cap}; use --dt {suggested} or more"
)]
pub struct TooManySamples {
    /// The agent, counted from 1.
    pub agent: usize,
    /// The samples asked for.
    pub samples: f64,
    /// [`MAX_TRAJECTORY_SAMPLES`].
    pub cap: u64,
    /// The sampling step, seconds.
    pub dt: f64,
    /// The agent's plan duration, seconds.
    pub duration: f64,
    /// A step that fits: the power of ten at or above the smallest one, seconds.
    pub suggested: f64,
}

/// How many samples [`sample`] takes for `agent` at step `dt` (0 without segments or with a
/// step that is not a positive number); a float, since it may exceed every integer type.
pub fn sample_count(agent: &AgentPlan, dt: f64) -> f64 {
    match agent.segments.last() {
        Some(last) if dt.is_finite() && dt > 0.0 => (last.end_time() / dt).floor().max(0.0) + 2.0,
        _ => 0.0,
    }
}

/// Refuses `dt` when `agent`'s trajectory would have more than [`MAX_TRAJECTORY_SAMPLES`].
///
/// # Errors
/// [`TooManySamples`] naming the agent (counted from 1), the count and the cap.
pub fn check_sample_count(agent: &AgentPlan, dt: f64) -> Result<(), TooManySamples> {
    let samples = sample_count(agent, dt);
    if samples <= MAX_TRAJECTORY_SAMPLES as f64 {
        return Ok(());
    }
    let duration = agent.segments.last().map_or(0.0, SegmentRecord::end_time);
    let needed = duration / (MAX_TRAJECTORY_SAMPLES - 2) as f64;
    Err(TooManySamples {
        agent: agent.agent + 1,
        samples,
        cap: MAX_TRAJECTORY_SAMPLES,
        dt,
        duration,
        suggested: 10f64.powf(needed.log10().ceil()),
    })
}

/// Samples every `dt` seconds from 0 to `t_full`, the last sample at `t_full` exactly, in one
/// pass over the segments.
///
/// # Errors
/// [`TooManySamples`] when there would be more than [`MAX_TRAJECTORY_SAMPLES`].
pub fn sample(agent: &AgentPlan, speed: f64, dt: f64) -> Result<Vec<Sample>, TooManySamples> {
    let (Some(first), Some(last)) = (agent.segments.first(), agent.segments.last()) else {
        return Ok(Vec::new());
    };
    if !(dt.is_finite() && dt > 0.0) {
        return Ok(Vec::new());
    }
    check_sample_count(agent, dt)?;
    let end = last.end_time();
    let steps = (end / dt).floor().max(0.0) as u64;
    let mut samples = Vec::with_capacity(steps as usize + 2);
    let mut cursor = 0;
    let mut at = |t: f64| {
        let t = t.clamp(first.start_time(), end);
        while cursor + 1 < agent.segments.len() && t > agent.segments[cursor].end_time() {
            cursor += 1;
        }
        sample_segment(&agent.segments[cursor], speed, t)
    };
    for i in 0..=steps {
        samples.push(at(i as f64 * dt));
    }
    if samples.last().is_none_or(|s| s.t < end) {
        samples.push(at(end));
    }
    Ok(samples)
}

/// The trajectory as CSV with the header `agent,t,x,y,heading,turn_rate,node`: the agent's number
/// (counted from 1, as the figures label it), seconds, metres, radians, rad/s, and the node the
/// robot is reading (or uploading to) at `t`, empty while it travels (quoted as a CSV field
/// when the id holds a comma, a quote or a line break). Times are rounded to the nanosecond, so
/// a step of 0.1 s prints `0.3`, not `0.30000000000000004`.
///
/// # Errors
/// [`TooManySamples`] when there would be more than [`MAX_TRAJECTORY_SAMPLES`].
///
/// # Examples
/// ```
/// use datamule::{AgentPlan, SegmentRecord, SegmentRole, VisitRecord};
/// let visit = VisitRecord { node: "E1".into(), arrival: 2.0, leave: 2.0, arrival_angle: 0.0,
///     distance: 0.0, zone: 1, rate: 1.0, data: 0.0, download_time: 0.0, loops: 0, buffer: None };
/// let agent = AgentPlan {
///     agent: 0, start: "S1".into(), end: "E1".into(), sequence: vec![], estimated_time: 2.0,
///     segments: vec![SegmentRecord::Line { role: SegmentRole::Travel, from: [0.0, 0.0],
///         to: [8.0, 0.0], start_time: 0.0, end_time: 2.0 }],
///     start_visit: None, visits: vec![], end_visit: visit, t_full: 2.0,
/// };
/// let csv = datamule_cli::trajectory::trajectory_csv(&agent, 4.0, 1.0)?;
/// assert_eq!(csv.lines().nth(2), Some("1,1,4,0,0,0,"));
/// assert_eq!(csv.lines().last(), Some("1,2,8,0,0,0,E1"));
/// assert!(datamule_cli::trajectory::trajectory_csv(&agent, 4.0, 1e-12).is_err());
/// # Ok::<(), datamule_cli::trajectory::TooManySamples>(())
/// ```
pub fn trajectory_csv(agent: &AgentPlan, speed: f64, dt: f64) -> Result<String, TooManySamples> {
    let mut text = String::from(TRAJECTORY_HEADER);
    text.push('\n');
    let stays: Vec<&datamule::VisitRecord> = agent
        .visits
        .iter()
        .chain(std::iter::once(&agent.end_visit))
        .collect();
    let mut stay = 0;
    for s in sample(agent, speed, dt)? {
        let t = (s.t * 1e9).round() / 1e9;
        // Within rounding: the last sample is at the last segment's end, which may differ
        // from `t_full` in the last bit.
        let slack = |visit: &datamule::VisitRecord| 1e-9 * visit.leave.abs().max(1.0);
        while stay < stays.len() && s.t > stays[stay].leave + slack(stays[stay]) {
            stay += 1;
        }
        let node = stays
            .get(stay)
            .filter(|visit| visit.arrival - slack(visit) <= s.t)
            .map_or(String::new(), |visit| crate::escape::csv_field(&visit.node));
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
    Ok(text)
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
        let samples = sample(agent, speed, dt).expect("few samples");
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
        assert!(sample(&agent, 4.0, 0.1).expect("no samples").is_empty());
        assert_eq!(
            trajectory_csv(&agent, 4.0, 0.1).expect("no samples"),
            "agent,t,x,y,heading,turn_rate,node\n"
        );
    }
}
