//! A plan as a ROS 2 MCAP file ([`plan_mcap`](crate::ros2::plan_mcap)): per robot `N`
//! (from 1)
//!
//! - `/datamule/robot_N/path`: one `nav_msgs/msg/Path` (frame `map`, logged at the plan's
//!   start) whose poses are the robot's samples every `dt` seconds, each stamped with its plan
//!   time, orientation the heading as a rotation about z;
//! - `/datamule/robot_N/pose`: the same samples as `geometry_msgs/msg/PoseStamped`, each logged
//!   at its time (so a player animates the robot);
//! - `/datamule/robot_N/visits`: one `std_msgs/msg/String` per stay (start, sensors, upload),
//!   logged at its arrival, holding the visit as JSON.
//!
//! Schemas are `ros2msg` text, messages CDR; times count from the plan's `t = 0` at the Unix
//! epoch (1970-01-01), since a plan has no date.

use std::collections::{BTreeMap, HashMap};
use std::io::Cursor;

use datamule_format::{AgentPlan, CircleSpec, PlanFile};
use mcap::records::MessageHeader;
use serde_json::json;

use crate::cdr::CdrWriter;
use crate::error::ExportError;
use crate::sample::{Sample, point_on_circle, sample_robot};

/// The frame every pose is in: the field's metres, x east, y north (`map`, REP 105).
pub const FRAME_ID: &str = "map";

/// `nav_msgs/msg/Path` with its dependencies, as `ros2msg` schema text.
pub const PATH_SCHEMA: &str = "std_msgs/Header header\n\
geometry_msgs/PoseStamped[] poses\n";

/// `geometry_msgs/msg/PoseStamped`, as `ros2msg` schema text (dependencies follow).
pub const POSE_STAMPED_SCHEMA: &str = "std_msgs/Header header\n\
geometry_msgs/Pose pose\n";

/// `std_msgs/msg/String`, as `ros2msg` schema text.
pub const STRING_SCHEMA: &str = "string data\n";

/// The definitions the Path and PoseStamped schemas refer to.
const DEPENDENCIES: [(&str, &str); 6] = [
    (
        "std_msgs/Header",
        "builtin_interfaces/Time stamp\nstring frame_id\n",
    ),
    ("builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"),
    ("geometry_msgs/PoseStamped", POSE_STAMPED_SCHEMA),
    (
        "geometry_msgs/Pose",
        "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
    ),
    ("geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"),
    (
        "geometry_msgs/Quaternion",
        "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n",
    ),
];

/// The MCAP file of `plan`, sampled every `dt` seconds (see the module docs).
///
/// # Errors
/// [`ExportError::Option`], [`ExportError::TooManySamples`] and the segment checks of
/// [`sample_robot`] naming the robot; [`ExportError::Mcap`] if the writer fails.
pub fn plan_mcap(plan: &PlanFile, dt: f64) -> Result<Vec<u8>, ExportError> {
    let speed = plan.scenario.robot.speed;
    let circles: HashMap<&str, &CircleSpec> = plan
        .scenario
        .circles()
        .map(|(_, circle)| (circle.id.as_str(), circle))
        .collect();
    let options = mcap::WriteOptions::new()
        .compression(None)
        .profile("ros2")
        .library("datamule-export");
    let mut writer = options
        .create(Cursor::new(Vec::new()))
        .map_err(mcap_error)?;
    let path_schema = writer
        .add_schema(
            "nav_msgs/msg/Path",
            "ros2msg",
            schema_text(PATH_SCHEMA, &[0, 1, 2, 3, 4, 5]).as_bytes(),
        )
        .map_err(mcap_error)?;
    let pose_schema = writer
        .add_schema(
            "geometry_msgs/msg/PoseStamped",
            "ros2msg",
            schema_text(POSE_STAMPED_SCHEMA, &[0, 1, 3, 4, 5]).as_bytes(),
        )
        .map_err(mcap_error)?;
    let string_schema = writer
        .add_schema("std_msgs/msg/String", "ros2msg", STRING_SCHEMA.as_bytes())
        .map_err(mcap_error)?;
    // (log time, channel, data), written in log-time order at the end.
    let mut messages: Vec<(u64, u16, Vec<u8>)> = Vec::new();
    let no_metadata = BTreeMap::new();
    for agent in &plan.agents {
        let robot = agent.agent + 1;
        let samples = sample_robot(agent, speed, dt)?;
        let topic = |name: &str| format!("/datamule/robot_{robot}/{name}");
        let path_channel = writer
            .add_channel(path_schema, &topic("path"), "cdr", &no_metadata)
            .map_err(mcap_error)?;
        let pose_channel = writer
            .add_channel(pose_schema, &topic("pose"), "cdr", &no_metadata)
            .map_err(mcap_error)?;
        let visit_channel = writer
            .add_channel(string_schema, &topic("visits"), "cdr", &no_metadata)
            .map_err(mcap_error)?;
        let start = samples.first().map_or(0.0, |s| s.t);
        messages.push((nanoseconds(start), path_channel, path_message(&samples)));
        for sample in &samples {
            let mut cdr = CdrWriter::new();
            pose_stamped_fields(&mut cdr, sample);
            messages.push((nanoseconds(sample.t), pose_channel, cdr.into_bytes()));
        }
        for (arrival, text) in visit_texts(agent, &circles) {
            let mut cdr = CdrWriter::new();
            cdr.string(&text);
            messages.push((nanoseconds(arrival), visit_channel, cdr.into_bytes()));
        }
    }
    messages.sort_by_key(|&(time, channel, _)| (time, channel));
    let mut sequences: HashMap<u16, u32> = HashMap::new();
    for (time, channel, data) in &messages {
        let sequence = sequences.entry(*channel).or_insert(0);
        let header = MessageHeader {
            channel_id: *channel,
            sequence: *sequence,
            log_time: *time,
            publish_time: *time,
        };
        *sequence += 1;
        writer
            .write_to_known_channel(&header, data)
            .map_err(mcap_error)?;
    }
    writer.finish().map_err(mcap_error)?;
    Ok(writer.into_inner().into_inner())
}

fn mcap_error(error: mcap::McapError) -> ExportError {
    ExportError::Mcap(Box::new(error))
}

/// A plan time in integer nanoseconds (negative times, which plans do not have, become 0).
pub fn nanoseconds(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}

/// The orientation quaternion `[x, y, z, w]` of `heading` (a rotation about z).
pub fn quaternion(heading: f64) -> [f64; 4] {
    let half = heading / 2.0;
    [0.0, 0.0, half.sin(), half.cos()]
}

/// A message definition followed by the dependencies `used` (indices into the dependency
/// list), each after the line of 80 `=` and `MSG: NAME` that ROS 2 bags use.
fn schema_text(main: &str, used: &[usize]) -> String {
    let mut text = main.to_string();
    for &index in used {
        let (name, body) = DEPENDENCIES[index];
        text.push_str(&format!("{}\nMSG: {name}\n{body}", "=".repeat(80)));
    }
    text
}

fn path_message(samples: &[Sample]) -> Vec<u8> {
    let mut cdr = CdrWriter::new();
    header_fields(&mut cdr, samples.first().map_or(0.0, |s| s.t));
    cdr.sequence_length(samples.len());
    for sample in samples {
        pose_stamped_fields(&mut cdr, sample);
    }
    cdr.into_bytes()
}

fn header_fields(cdr: &mut CdrWriter, t: f64) {
    let time = nanoseconds(t);
    cdr.i32(i32::try_from(time / 1_000_000_000).unwrap_or(i32::MAX));
    cdr.u32((time % 1_000_000_000) as u32);
    cdr.string(FRAME_ID);
}

fn pose_stamped_fields(cdr: &mut CdrWriter, sample: &Sample) {
    header_fields(cdr, sample.t);
    let [x, y] = sample.pose.position;
    for value in [x, y, 0.0]
        .into_iter()
        .chain(quaternion(sample.pose.heading))
    {
        cdr.f64(value);
    }
}

/// `(arrival, JSON)` per stay of `agent`: robot (from 1), node, kind, times, zone, distance,
/// data, loops, and where the robot joins the circle (`x`, `y`, metres in `map`).
fn visit_texts(agent: &AgentPlan, circles: &HashMap<&str, &CircleSpec>) -> Vec<(f64, String)> {
    let robot = agent.agent + 1;
    let mut kinds: Vec<(&str, &datamule_format::VisitRecord)> = Vec::new();
    if let Some(visit) = &agent.start_visit {
        kinds.push(("start", visit));
    }
    kinds.extend(agent.visits.iter().map(|visit| ("sensor", visit)));
    kinds.push(("end", &agent.end_visit));
    kinds
        .into_iter()
        .map(|(kind, visit)| {
            let at = circles
                .get(visit.node.as_str())
                .map(|circle| point_on_circle(circle.center, circle.radius, visit.arrival_angle));
            let text = json!({
                "robot": robot,
                "kind": kind,
                "node": visit.node,
                "arrival": visit.arrival,
                "leave": visit.leave,
                "download_time": visit.download_time,
                "zone": visit.zone,
                "distance": visit.distance,
                "data": visit.data,
                "loops": visit.loops,
                "x": at.map(|p| p[0]),
                "y": at.map(|p| p[1]),
            });
            (visit.arrival, text.to_string())
        })
        .collect()
}
