//! datamule-export: plans in the formats robots load (`docs/export.md`).
//!
//! - [`export_plan`]: a [`PlanFile`](datamule_format::PlanFile) → the files of a [`Format`]
//!   (names and bytes; the CLI writes them), robots numbered from 1 in names and text.
//! - [`mission::mission_items`]: a robot's segments as MAVLink mission items (lines →
//!   `MAV_CMD_NAV_WAYPOINT`, stays on a node's circle → `MAV_CMD_NAV_LOITER_TURNS`, hull and
//!   jog arcs → waypoints within a chord error); [`mission::waypoints_text`] (`QGC WPL 110`)
//!   and [`qgc::qgc_plan_json`] (QGroundControl `.plan`) write them.
//! - [`ros2::plan_mcap`]: a ROS 2 MCAP file, a `nav_msgs/msg/Path` per robot and the visits,
//!   CDR-serialised by [`cdr::CdrWriter`].
//! - [`csv::waypoints_csv`]: CSV waypoints `agent,t,x,y,heading,turn_rate,role,node`.
//! - [`sample::pose_at`], [`sample::sample_robot`]: poses exactly on the plan's segments.
//! - [`georef::geo_projection`]: field metres → latitude/longitude, from the scenario's `geo`
//!   or `--origin`, through `datamule_geojson`'s [`LocalProjection`](datamule_geojson::LocalProjection).
//! - [`ExportError`]: what cannot be exported, naming the robot and segment.
//!
//! ```
//! use datamule_export::{ExportOptions, Format, export_plan};
//! use datamule_format::{AgentPlan, SegmentRecord, SegmentRole, VisitRecord};
//! let scenario = datamule_format::ScenarioFile::from_ron_str(
//!     "(field: (width: 50.0, height: 50.0), agents: [], end_nodes: [], sensors: [])", "<ron>")?;
//! let end = VisitRecord { node: "E1".into(), arrival: 2.0, leave: 2.0, arrival_angle: 0.0,
//!     distance: 0.0, zone: 1, rate: 1.0, data: 0.0, download_time: 0.0, loops: 0, buffer: None };
//! let agent = AgentPlan {
//!     agent: 0, start: "S1".into(), end: "E1".into(), sequence: vec![], estimated_time: 2.0,
//!     segments: vec![SegmentRecord::Line { role: SegmentRole::Travel, from: [0.0, 0.0],
//!         to: [8.0, 0.0], start_time: 0.0, end_time: 2.0 }],
//!     start_visit: None, visits: vec![], end_visit: end, t_full: 2.0,
//! };
//! let metrics = datamule_format::Metrics { full_time: 2.0, top_priority: 1,
//!     priority_time: 0.0, zone_counts: vec![], start_zone_counts: vec![],
//!     end_zone_counts: vec![], estimated_time: 2.0, cluster_cost: 8.0, min_separation: None,
//!     timing_margin: None };
//! let plan = datamule_format::PlanFile { format: "datamule-plan".into(), version: 1, scenario,
//!     k: 1, seed: 0, preset: datamule_format::Preset::Paper, agents: vec![agent], metrics,
//!     timing: None, replan: None };
//! // Without a geographic reference the MAVLink formats need an origin.
//! assert!(export_plan(&plan, "plan-k1", Format::Waypoints, &ExportOptions::default()).is_err());
//! let origin = Some(datamule_export::georef::LatLon { lat: 52.0, lon: 5.0 });
//! let options = ExportOptions { origin, ..ExportOptions::default() };
//! let files = export_plan(&plan, "plan-k1", Format::Waypoints, &options)?;
//! assert_eq!(files[0].name, "plan-k1-robot1.waypoints");
//! // Home, the speed change, one waypoint at the line's end.
//! assert_eq!(String::from_utf8_lossy(&files[0].bytes).lines().count(), 1 + 3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

/// A minimal CDR writer for ROS 2 messages.
pub mod cdr;
/// CSV waypoints.
pub mod csv;
/// Errors naming the robot and segment.
pub mod error;
/// The entry point: a plan → the files of a format.
pub mod files;
/// Field metres → latitude/longitude.
pub mod georef;
/// MAVLink mission items and the `QGC WPL 110` text.
pub mod mission;
/// The QGroundControl `.plan` JSON.
pub mod qgc;
/// The ROS 2 MCAP file.
pub mod ros2;
/// Poses on the plan's segments.
pub mod sample;

pub use error::ExportError;
pub use files::{
    DEFAULT_ALTITUDE, DEFAULT_CHORD_ERROR, DEFAULT_DT, ExportFile, ExportOptions, Format,
    export_plan,
};
