//! The plan file (JSON, schema `datamule-plan` version 1): what `datamule plan` writes for each
//! number of agents, self-contained so that it can be verified and drawn on its own.
//!
//! The schema is documented in `docs/plan-format.md`. Units: metres, seconds, radians, bytes.
//! Field order is fixed by the struct order below, floats are written as they are (shortest
//! round-trip form), so the same scenario and seed give byte-identical files.

use serde::{Deserialize, Serialize};

use crate::scenario::{Preset, ScenarioFile};

/// The value of [`PlanFile::format`].
pub const PLAN_FORMAT: &str = "datamule-plan";
/// The schema version written by this crate, the value of [`PlanFile::version`].
pub const PLAN_VERSION: u32 = 1;
/// The schema version of a replanned plan (one with a [`PlanFile::replan`] section, issue 25):
/// version 1 readers refuse it rather than misread it.
pub const REPLANNED_PLAN_VERSION: u32 = 2;

/// A complete plan for `k` agents on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct PlanFile {
    /// Always [`PLAN_FORMAT`] (`"datamule-plan"`).
    pub format: String,
    /// The schema version: [`PLAN_VERSION`] (1), or [`REPLANNED_PLAN_VERSION`] (2) for a
    /// replanned plan.
    pub version: u32,
    /// The scenario the plan was made for, as read (with its defaults filled in).
    pub scenario: ScenarioFile,
    /// The number of agents `k`; the plan uses the scenario's first `k` start nodes.
    pub k: usize,
    /// The seed the planner ran with.
    pub seed: u64,
    /// The parameter preset the planner ran with.
    pub preset: Preset,
    /// One entry per agent, in start-node order.
    pub agents: Vec<AgentPlan>,
    /// The paper's measurements (section 4) and Algorithm 2's estimate.
    pub metrics: Metrics,
    /// The timing errors the plan was made to survive and the arrival residual it assumes
    /// (absent in plans made without tolerances; the execution simulator reads `residual`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timing: Option<TimingTolerances>,
    /// What a replanned plan executed before the replan time and what it replanned (version 2
    /// only; absent in a plan made from the start nodes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replan: Option<Replan>,
}

/// A replanned plan's record of the replan (issue 25): `agents` hold the surviving robots,
/// each its executed prefix up to `at` (the original plan's segments, the one under way at `at`
/// cut there) followed by the continuation planned from its pose at `at`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Replan {
    /// The replan time, seconds on the mission clock: the lost robots stop then.
    pub at: f64,
    /// When the survivors' continuations start: `at`, or up to 10 s later when a robot had no
    /// turning circle clear of the obstacles and circles at `at` (or the joined plan brought
    /// robots too close); meanwhile every robot kept to its plan.
    pub resumed: f64,
    /// How many robots set out (the original plan's `k`; `agents` hold the survivors).
    pub original_k: usize,
    /// The original plan's full time, seconds.
    pub original_full_time: f64,
    /// One entry per surviving agent, in the order of `agents`.
    pub restarts: Vec<Restart>,
    /// The robots that stopped at `at`, with what they had driven and read.
    pub lost: Vec<LostAgent>,
    /// Ids of the sensor nodes added at `at` (they are in the plan's scenario).
    pub added: Vec<String>,
    /// Ids of the sensor nodes removed at `at` (unread then, and no longer in the scenario).
    pub removed: Vec<String>,
}

/// Where a surviving agent's continuation starts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Restart {
    /// The agent's index (0-based, as [`AgentPlan::agent`]).
    pub agent: usize,
    /// The index (0-based) of the agent's first replanned segment: the ones before it are the
    /// executed prefix; `segments.len()` when the agent keeps its plan (its upload had begun).
    pub segment: usize,
    /// Seconds the robot was behind its timetable at `at`: the prefix ends at the planned pose
    /// of `at - late` and the continuation starts there at `at` (0: on time).
    pub late: f64,
}

/// A robot that stopped at the replan time: the data it downloaded was never uploaded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct LostAgent {
    /// The agent's index (0-based).
    pub agent: usize,
    /// Where it stopped, `[x, y]`, metres.
    pub position: [f64; 2],
    /// What it drove, up to the replan time.
    pub segments: Vec<SegmentRecord>,
    /// The downloads it had begun by then, by node.
    pub lost_data: Vec<LostData>,
}

/// Data a lost robot downloaded from one node and never uploaded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct LostData {
    /// The node's id.
    pub node: String,
    /// The bytes downloaded and lost.
    pub bytes: f64,
    /// Whether the download was complete: a complete one took the node's data with it (the
    /// node is not read again); an incomplete one left the node to be read in full by another.
    pub complete: bool,
}

/// The timing errors a plan was made to survive (issue 29), in the plan's top level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct TimingTolerances {
    /// The largest start delay of a robot the buffers cover, seconds.
    pub start_delay_tolerance: f64,
    /// The largest relative speed error of a robot the buffers cover (a fraction: 0.01 is 1 %).
    pub speed_tolerance: f64,
    /// How far from its planned time a robot within the tolerances may still arrive at a circle
    /// when it uses the buffers (the `resync` policy), seconds.
    pub residual: f64,
}

/// Planned slack on the travel into a visit (issue 29): a late robot can take out up to `late`
/// seconds (a shorter S-jog), an early robot add up to `early` seconds (a longer one).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct TimeBuffer {
    /// Seconds the travel into the visit can be shortened by, at least 0.
    pub late: f64,
    /// Seconds the travel into the visit can be lengthened by, at least 0.
    pub early: f64,
}

/// One agent's sub-path `P_l`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct AgentPlan {
    /// The agent's index `l - 1` (0-based), also the index of its start node.
    pub agent: usize,
    /// The id of the start node the agent starts on.
    pub start: String,
    /// The id of the end node the agent uploads at.
    pub end: String,
    /// The ids of the sensor nodes in visiting order (Algorithm 2's sub-permutation).
    pub sequence: Vec<String>,
    /// Algorithm 2's estimate of this agent's collection time `L_s / v`, seconds.
    pub estimated_time: f64,
    /// Everything the robot drives, in order, each with its times; consecutive segments join
    /// (position and heading) and `end_time` of one is `start_time` of the next.
    pub segments: Vec<SegmentRecord>,
    /// The stay on the start node's circle, from `t = 0` to the departure: its distance and
    /// zone are counted in Table 2 as the paper counts them (absent in plans written before
    /// issue 12).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_visit: Option<VisitRecord>,
    /// One visit per sensor node of `sequence`, in the same order.
    pub visits: Vec<VisitRecord>,
    /// The upload at the end node.
    pub end_visit: VisitRecord,
    /// `t_full`, the time the upload completes, seconds.
    pub t_full: f64,
}

/// What a segment is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum SegmentRole {
    /// Driving on the start circle before leaving it.
    Start,
    /// A common tangent between two circles (or a circle and a hull).
    Travel,
    /// An arc along an obstacle's safety hull.
    Obstacle,
    /// An arc of an S-jog on a travel line: a swerve that delays the robot (to keep clear of
    /// another robot, or to reach a node at a better phase). Not in the paper.
    Jog,
    /// Driving on a sensor node's data collection circle (download and any extra loops).
    Visit,
    /// Driving on the end node's circle while uploading.
    Upload,
    /// An arc of minimum radius on which a replanned robot turns from its pose at the replan
    /// time onto its new route (issue 25; only in replanned plans).
    Turn,
}

/// One timed piece of a sub-path: a `line` or an `arc`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SegmentRecord {
    /// A straight piece from `from` to `to`.
    Line {
        /// What the piece is for.
        role: SegmentRole,
        /// Start point `[x, y]`, metres.
        from: [f64; 2],
        /// End point `[x, y]`, metres.
        to: [f64; 2],
        /// When the robot is at `from`, seconds.
        start_time: f64,
        /// When the robot is at `to`, seconds.
        end_time: f64,
    },
    /// A circular piece: centre, radius, start polar angle, signed sweep (positive is
    /// counter-clockwise; `|sweep|` may exceed `2π` for extra loops).
    Arc {
        /// What the piece is for.
        role: SegmentRole,
        /// Centre `[x, y]`, metres.
        center: [f64; 2],
        /// Radius, metres.
        radius: f64,
        /// Polar angle of the start point, radians.
        start_angle: f64,
        /// Signed angle travelled, radians.
        sweep: f64,
        /// When the robot is at the start point, seconds.
        start_time: f64,
        /// When the robot is at the end point, seconds.
        end_time: f64,
    },
}

/// A stay on a node's circle: a download at a sensor node, the stay on the start circle (a
/// download when the start node holds data) or the upload at the end node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct VisitRecord {
    /// The node's id.
    pub node: String,
    /// When the robot joins the circle, seconds.
    pub arrival: f64,
    /// When the robot leaves the circle (for the upload: when it ends), seconds.
    pub leave: f64,
    /// The robot's polar angle on the circle when it joins, radians.
    pub arrival_angle: f64,
    /// The constant robot-node distance during the transfer, metres.
    pub distance: f64,
    /// The transmission zone of `distance` (1-based, Table 1).
    pub zone: u8,
    /// The transmission rate `r(distance)`, bytes/s.
    pub rate: f64,
    /// The data moved, bytes (`g_i` for a sensor node, the start node's data for the start
    /// stay, the sum carried, start node's data included, for the end node).
    pub data: f64,
    /// The transfer time `data / rate` (Eq. 3), seconds; the transfer ends at
    /// `arrival + download_time`.
    pub download_time: f64,
    /// Full loops of the circle driven while the robot waits to leave on its departure tangent.
    pub loops: u32,
    /// The time buffer on the travel into this visit (absent: none; the `resync` policy of the
    /// execution simulator uses it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub buffer: Option<TimeBuffer>,
}

/// The paper's three measurements (section 4) and Algorithm 2's estimate (Fig. 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Metrics {
    /// The full collection time, `max_l t_full`, seconds (Fig. 3).
    pub full_time: f64,
    /// The smallest priority value among the sensor nodes (the top priority).
    pub top_priority: u32,
    /// The time by which every top-priority node has been read: the latest
    /// `arrival + download_time` over those nodes, seconds (Fig. 3).
    pub priority_time: f64,
    /// Visits per transmission zone over all sensor-node visits: entry `z - 1` counts zone `z`
    /// (Table 2); the length is the scenario's number of zones.
    pub zone_counts: Vec<u32>,
    /// Start visits per zone, as `zone_counts` (the paper's Table 2 counts them with the sensor
    /// visits; empty in plans written before issue 12).
    #[serde(default)]
    pub start_zone_counts: Vec<u32>,
    /// End-node uploads per zone, as `zone_counts` (counted in Table 2 too; empty in plans
    /// written before issue 12).
    #[serde(default)]
    pub end_zone_counts: Vec<u32>,
    /// Algorithm 2's estimate `max_l L_l / v`, seconds (Fig. 2).
    pub estimated_time: f64,
    /// Algorithm 2's team cost `J = max_s J_s` (Eq. 11), metres.
    pub cluster_cost: f64,
    /// The least distance between two robots at any instant of the plan (each robot circling
    /// its end circle after its upload), metres; absent for one robot. Not in the paper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_separation: Option<f64>,
    /// The plan's timing margin, seconds: the largest start delay, the same for every robot,
    /// that leaves no download short when the robots drive their paths unchanged (open
    /// loop), at most `full_time` (`docs/model.md`, timing margin). Absent in plans written
    /// before issue 29.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timing_margin: Option<f64>,
}

/// Why a plan file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanFileError {
    /// The text is not plan JSON: fix it at the given line and column.
    #[error("{origin}:{line}:{column}: {message}")]
    Parse {
        /// The file name (or `<json>`).
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// The `format` field is not `"datamule-plan"`: this is not a plan file.
    #[error("{origin}: format is `{found}`, expected `datamule-plan`")]
    WrongFormat {
        /// The file name.
        origin: String,
        /// The value found.
        found: String,
    },
    /// The schema version is not one this build reads: regenerate the plan.
    #[error("{origin}: plan version {found} is not supported (this build reads versions 1 and 2)")]
    UnsupportedVersion {
        /// The file name.
        origin: String,
        /// The version found.
        found: u32,
    },
}

impl PlanFile {
    /// How many S-jogs the plan's robots drive: three arcs of role [`SegmentRole::Jog`] each.
    pub fn jogs(&self) -> usize {
        let arcs = self
            .agents
            .iter()
            .flat_map(|agent| &agent.segments)
            .filter(|segment| segment.role() == SegmentRole::Jog)
            .count();
        arcs / 3
    }

    /// Parses plan JSON (a leading UTF-8 byte-order mark is skipped) and checks `format` and
    /// `version`. `origin` names the text in errors.
    ///
    /// # Errors
    /// [`PlanFileError::Parse`] (with line and column), [`PlanFileError::WrongFormat`],
    /// [`PlanFileError::UnsupportedVersion`].
    pub fn from_json_str(text: &str, origin: &str) -> Result<PlanFile, PlanFileError> {
        let text = crate::scenario::strip_bom(text);
        let plan: PlanFile = serde_json::from_str(text).map_err(|error| {
            let (line, column, message) = json_error_place(&error);
            PlanFileError::Parse {
                origin: origin.to_string(),
                line,
                column,
                message,
            }
        })?;
        if plan.format != PLAN_FORMAT {
            return Err(PlanFileError::WrongFormat {
                origin: origin.to_string(),
                found: plan.format,
            });
        }
        let expected = if plan.replan.is_some() {
            REPLANNED_PLAN_VERSION
        } else {
            PLAN_VERSION
        };
        if plan.version != expected {
            return Err(PlanFileError::UnsupportedVersion {
                origin: origin.to_string(),
                found: plan.version,
            });
        }
        Ok(plan)
    }

    /// The plan as pretty JSON, ending with a newline (deterministic).
    pub fn to_json_string(&self) -> String {
        // Serialising these plain structs cannot fail (no maps, no non-string keys); a
        // non-finite float would be written as `null`.
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }
}

impl SegmentRecord {
    /// What the segment is for.
    pub fn role(&self) -> SegmentRole {
        match *self {
            SegmentRecord::Line { role, .. } | SegmentRecord::Arc { role, .. } => role,
        }
    }

    /// When the robot starts the segment, seconds.
    pub fn start_time(&self) -> f64 {
        match *self {
            SegmentRecord::Line { start_time, .. } | SegmentRecord::Arc { start_time, .. } => {
                start_time
            }
        }
    }

    /// When the robot ends the segment, seconds.
    pub fn end_time(&self) -> f64 {
        match *self {
            SegmentRecord::Line { end_time, .. } | SegmentRecord::Arc { end_time, .. } => end_time,
        }
    }

    /// The fraction of the segment's time elapsed at `t`, in `[0, 1]` (0 for a segment that
    /// takes no time).
    pub fn fraction_at(&self, t: f64) -> f64 {
        let (start, end) = (self.start_time(), self.end_time());
        if end > start {
            ((t - start) / (end - start)).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// The robot's position `[x, y]` and heading (radians; on an arc the polar angle plus or
    /// minus `π/2`, not reduced) at time `t`, clamped to the segment's times.
    ///
    /// ```
    /// use datamule_format::{SegmentRecord, SegmentRole};
    /// let line = SegmentRecord::Line { role: SegmentRole::Travel, from: [0.0, 0.0],
    ///     to: [4.0, 0.0], start_time: 1.0, end_time: 3.0 };
    /// assert_eq!(line.pose_at(2.0), ([2.0, 0.0], 0.0));
    /// ```
    pub fn pose_at(&self, t: f64) -> ([f64; 2], f64) {
        let fraction = self.fraction_at(t);
        match *self {
            SegmentRecord::Line { from, to, .. } => {
                let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
                let heading = if dx == 0.0 && dy == 0.0 {
                    0.0
                } else {
                    dy.atan2(dx)
                };
                ([from[0] + fraction * dx, from[1] + fraction * dy], heading)
            }
            SegmentRecord::Arc {
                center,
                radius,
                start_angle,
                sweep,
                ..
            } => {
                let angle = start_angle + fraction * sweep;
                (
                    [
                        center[0] + radius * angle.cos(),
                        center[1] + radius * angle.sin(),
                    ],
                    angle + sweep.signum() * std::f64::consts::FRAC_PI_2,
                )
            }
        }
    }
}

/// Where a JSON parse error is: 1-based line and column and the message without serde_json's
/// own " at line L column C" tail (the file readers name the place themselves).
pub(crate) fn json_error_place(error: &serde_json::Error) -> (usize, usize, String) {
    let message = error.to_string();
    let message = match message.rfind(" at line ") {
        Some(pos) => message[..pos].to_string(),
        None => message,
    };
    (error.line(), error.column(), message)
}
