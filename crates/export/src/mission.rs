//! A robot's plan as MAVLink mission items ([`mission_items`](crate::mission::mission_items))
//! and as `QGC WPL 110` text ([`waypoints_text`](crate::mission::waypoints_text)); the
//! QGroundControl `.plan` JSON of the same items is in [`qgc`](crate::qgc).
//!
//! Item 0 is the home position (the robot's start point). Then a `MAV_CMD_DO_CHANGE_SPEED`
//! to the plan's ground speed `v`, and per segment, in order:
//!
//! - a line: `MAV_CMD_NAV_WAYPOINT` (16) at its end point;
//! - an arc on a node's circle (role `start`, `visit`, `upload`): `MAV_CMD_NAV_LOITER_TURNS`
//!   (18) about the circle's centre, param1 the turns (`|sweep| / 2π`), param2 "heading
//!   required" 1 (leave once heading for the next item: on the departure tangent), param3 the
//!   radius, positive clockwise as MAVLink defines it, param4 (xtrack) 1 (leave on the line
//!   from the exit point to the next item);
//! - an arc round an obstacle's hull or of an S-jog: `MAV_CMD_NAV_WAYPOINT`s along the arc,
//!   within the chord error.

use std::fmt::Write as _;

use datamule_format::{AgentPlan, SegmentRecord, SegmentRole};
use datamule_geojson::LocalProjection;
use datamule_geojson::export::arc_pieces;

use crate::error::ExportError;
use crate::georef::lat_lon;
use crate::sample::{check_robot, point_on_circle, start_point};

/// `MAV_CMD_NAV_WAYPOINT`.
pub const MAV_CMD_NAV_WAYPOINT: u16 = 16;
/// `MAV_CMD_NAV_LOITER_TURNS`.
pub const MAV_CMD_NAV_LOITER_TURNS: u16 = 18;
/// `MAV_CMD_DO_CHANGE_SPEED`.
pub const MAV_CMD_DO_CHANGE_SPEED: u16 = 178;
/// `MAV_FRAME_GLOBAL` (altitude above mean sea level): the home item's frame.
pub const MAV_FRAME_GLOBAL: u8 = 0;
/// `MAV_FRAME_MISSION`: items without a position (the speed change).
pub const MAV_FRAME_MISSION: u8 = 2;
/// `MAV_FRAME_GLOBAL_RELATIVE_ALT` (altitude above home): every positioned item but home.
pub const MAV_FRAME_GLOBAL_RELATIVE_ALT: u8 = 3;

/// One MAVLink mission item (the fields of `MISSION_ITEM`).
#[derive(Debug, Clone, PartialEq)]
pub struct MissionItem {
    /// The `MAV_CMD`.
    pub command: u16,
    /// The `MAV_FRAME`.
    pub frame: u8,
    /// param1 to param4 (NaN: "use the vehicle's default", written `nan` / JSON `null`).
    pub params: [f64; 4],
    /// Latitude (param5), degrees; 0 for items without a position.
    pub lat: f64,
    /// Longitude (param6), degrees; 0 for items without a position.
    pub lon: f64,
    /// Altitude (param7), metres in `frame`.
    pub alt: f64,
}

/// Options of the mission formats.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionOptions {
    /// Altitude of every item above home, metres (`MAV_FRAME_GLOBAL_RELATIVE_ALT`).
    pub altitude: f64,
    /// Largest distance between an obstacle or jog arc and its waypoints' chords, metres.
    pub chord_error: f64,
    /// The robot's ground speed `v`, m/s.
    pub speed: f64,
}

/// The mission items of `agent`: home, the speed change, then the segments' items (module
/// docs), positions mapped by `projection`.
///
/// # Errors
/// [`ExportError::Projection`] naming the robot and segment, and what
/// [`check_robot`] finds.
pub fn mission_items(
    agent: &AgentPlan,
    projection: &LocalProjection,
    options: &MissionOptions,
) -> Result<Vec<MissionItem>, ExportError> {
    check_robot(agent)?;
    let robot = agent.agent + 1;
    let positioned = |command, params, point, segment: usize| {
        let at = lat_lon(projection, point, robot, segment)?;
        Ok::<_, ExportError>(MissionItem {
            command,
            frame: MAV_FRAME_GLOBAL_RELATIVE_ALT,
            params,
            lat: at.lat,
            lon: at.lon,
            alt: options.altitude,
        })
    };
    let home = lat_lon(projection, start_point(&agent.segments[0]), robot, 1)?;
    let mut items = vec![
        MissionItem {
            command: MAV_CMD_NAV_WAYPOINT,
            frame: MAV_FRAME_GLOBAL,
            params: [0.0; 4],
            lat: home.lat,
            lon: home.lon,
            alt: 0.0,
        },
        MissionItem {
            command: MAV_CMD_DO_CHANGE_SPEED,
            frame: MAV_FRAME_MISSION,
            // Ground speed (1), v, throttle unchanged (-1).
            params: [1.0, options.speed, -1.0, 0.0],
            lat: 0.0,
            lon: 0.0,
            alt: 0.0,
        },
    ];
    let waypoint = [0.0, 0.0, 0.0, f64::NAN];
    for (index, segment) in agent.segments.iter().enumerate() {
        let number = index + 1;
        match *segment {
            SegmentRecord::Line { to, .. } => {
                items.push(positioned(MAV_CMD_NAV_WAYPOINT, waypoint, to, number)?);
            }
            SegmentRecord::Arc {
                role,
                center,
                radius,
                start_angle,
                sweep,
                ..
            } => {
                if is_loiter(role) {
                    let turns = sweep.abs() / std::f64::consts::TAU;
                    // MAVLink: a positive radius loiters clockwise; a clockwise arc has a
                    // negative sweep.
                    let signed = if sweep < 0.0 { radius } else { -radius };
                    let params = [turns, 1.0, signed, 1.0];
                    items.push(positioned(
                        MAV_CMD_NAV_LOITER_TURNS,
                        params,
                        center,
                        number,
                    )?);
                } else {
                    let pieces = arc_pieces(radius, sweep, options.chord_error);
                    for piece in 1..=pieces {
                        let angle = start_angle + sweep * piece as f64 / pieces as f64;
                        let point = point_on_circle(center, radius, angle);
                        items.push(positioned(MAV_CMD_NAV_WAYPOINT, waypoint, point, number)?);
                    }
                }
            }
        }
    }
    Ok(items)
}

/// Whether an arc of `role` becomes a loiter (a stay on a node's circle) rather than
/// waypoints.
pub fn is_loiter(role: SegmentRole) -> bool {
    matches!(
        role,
        SegmentRole::Start | SegmentRole::Visit | SegmentRole::Upload
    )
}

/// `items` as a `QGC WPL 110` file: the header line, then one tab-separated line per item
/// (`index, current, frame, command, param1..param4, lat, lon, alt, autocontinue`), item 0
/// (home) current, every item auto-continuing.
///
/// ```
/// use datamule_export::mission::{MissionItem, waypoints_text};
/// let home = MissionItem { command: 16, frame: 0, params: [0.0; 4], lat: 52.5, lon: 5.25,
///     alt: 0.0 };
/// let text = waypoints_text(&[home]);
/// assert_eq!(text, "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t52.5\t5.25\t0\t1\n");
/// ```
pub fn waypoints_text(items: &[MissionItem]) -> String {
    let mut text = String::from("QGC WPL 110\n");
    for (index, item) in items.iter().enumerate() {
        let current = u8::from(index == 0);
        let _ = write!(text, "{index}\t{current}\t{}\t{}", item.frame, item.command);
        for value in item.params.iter().chain([&item.lat, &item.lon, &item.alt]) {
            let _ = write!(text, "\t{}", number(*value));
        }
        text.push_str("\t1\n");
    }
    text
}

/// A number as the text formats write it: shortest round-trip form, `nan` for NaN.
fn number(value: f64) -> String {
    if value.is_nan() {
        "nan".into()
    } else {
        format!("{value}")
    }
}
