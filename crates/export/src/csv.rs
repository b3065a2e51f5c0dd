//! A robot's plan as CSV waypoints ([`waypoints_csv`](crate::csv::waypoints_csv)), with the
//! header [`CSV_HEADER`](crate::csv::CSV_HEADER): samples every `dt` seconds, in field metres.

use std::fmt::Write as _;

use datamule_format::AgentPlan;

use crate::error::ExportError;
use crate::sample::{role_name, sample_robot};

/// The header line of [`waypoints_csv`].
pub const CSV_HEADER: &str = "agent,t,x,y,heading,turn_rate,role,node";

/// The robot's samples every `dt` seconds from 0 to `t_full` (the last at `t_full`) as CSV:
/// the robot's number (from 1), time (s, rounded to the nanosecond, so a step of 0.1 s prints
/// `0.3`), position (m), heading (rad, `(−π, π]`), turn rate (rad/s, positive
/// counter-clockwise), the role of the segment driven (`start`, `travel`, `obstacle`, `jog`,
/// `visit`, `upload`) and the node being read or uploaded to (empty while travelling; quoted
/// by RFC 4180 when it holds a comma, a quote or a line break).
///
/// # Errors
/// [`ExportError::Option`] for a `dt` that is not positive, [`ExportError::TooManySamples`]
/// naming the robot, and the segment checks of [`sample_robot`].
///
/// # Examples
/// ```
/// use datamule_format::{AgentPlan, SegmentRecord, SegmentRole, VisitRecord};
/// let visit = VisitRecord { node: "E1".into(), arrival: 2.0, leave: 2.0, arrival_angle: 0.0,
///     distance: 0.0, zone: 1, rate: 1.0, data: 0.0, download_time: 0.0, loops: 0, buffer: None };
/// let agent = AgentPlan {
///     agent: 0, start: "S1".into(), end: "E1".into(), sequence: vec![], estimated_time: 2.0,
///     segments: vec![SegmentRecord::Line { role: SegmentRole::Travel, from: [0.0, 0.0],
///         to: [8.0, 0.0], start_time: 0.0, end_time: 2.0 }],
///     start_visit: None, visits: vec![], end_visit: visit, t_full: 2.0,
/// };
/// let csv = datamule_export::csv::waypoints_csv(&agent, 4.0, 1.0)?;
/// assert_eq!(csv.lines().nth(2), Some("1,1,4,0,0,0,travel,"));
/// assert_eq!(csv.lines().last(), Some("1,2,8,0,0,0,travel,E1"));
/// # Ok::<(), datamule_export::ExportError>(())
/// ```
pub fn waypoints_csv(agent: &AgentPlan, speed: f64, dt: f64) -> Result<String, ExportError> {
    let mut text = String::from(CSV_HEADER);
    text.push('\n');
    for sample in sample_robot(agent, speed, dt)? {
        let t = (sample.t * 1e9).round() / 1e9;
        let [x, y] = sample.pose.position;
        let node = sample.node.as_deref().map_or(String::new(), csv_field);
        let _ = writeln!(
            text,
            "{},{t},{x},{y},{},{},{},{node}",
            agent.agent + 1,
            sample.pose.heading,
            sample.turn_rate,
            role_name(sample.role),
        );
    }
    Ok(text)
}

/// A CSV field: as is, or quoted (quotes doubled) when it holds a comma, a quote or a line
/// break (RFC 4180).
fn csv_field(value: &str) -> String {
    if value.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", value.replace('"', "\"\""))
    } else {
        value.to_string()
    }
}
