//! Scenario files: the serde input model ([`ScenarioFile`]) and the validated [`Scenario`].
//!
//! A scenario is read from RON (the default) or JSON into [`ScenarioFile`], a plain serde model
//! that rejects unknown fields. [`Scenario::from_file_model`] then checks every value at once and
//! converts the model into validated domain types (geometry
//! [`DirectedCircle`](datamule_geometry::DirectedCircle), transmission
//! [`RateModel`](datamule_transmission::RateModel), timing
//! [`NodeMotion`](datamule_timing::NodeMotion)). Every problem found is reported, each naming where it
//! is (see [`ScenarioProblem`] and [`Subject`]).
//!
//! Units: metres, seconds, radians, bytes. The field spans `[0, width] × [0, height]` with `x`
//! to the right and `y` up. Angles are polar angles around a circle's centre, counter-clockwise
//! from `+x`. The format is documented field by field in `docs/scenario-format.md`.

use std::fmt;
use std::path::Path;

use datamule_aco_dynamic::{AlternativeSource, SharedHulls, Solver};
use datamule_geometry::{
    Arc, DirectedCircle, Rotation, SafetyHull, Segment, safety_hulls, tangent_directed,
};
use datamule_timing::NodeMotion;
use datamule_transmission::{PAPER_BASE_RATE, PAPER_NODE_DATA, PAPER_ZONES, RateModel};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Default robot speed `v` in m/s (paper, section 5).
pub const DEFAULT_SPEED: f64 = 4.0;
/// Default maximum angular velocity `u_M` in rad/s (paper, section 5).
pub const DEFAULT_MAX_TURN_RATE: f64 = 1.0;
/// Default safety distance `d_safe` in metres. The paper gives no value; 1 m is our choice.
pub const DEFAULT_D_SAFE: f64 = 1.0;
/// Default data stored per sensor node `g_i` in bytes (paper: 0.5 MB).
pub const DEFAULT_NODE_DATA: f64 = PAPER_NODE_DATA;
/// Default base transmission rate `r1` in bytes/s (the transmission crate's paper preset).
pub const DEFAULT_BASE_RATE: f64 = PAPER_BASE_RATE;
/// Default number of transmission zones (paper, Table 1).
pub const DEFAULT_ZONES: u8 = PAPER_ZONES;
/// Relative slack allowed on the Assumption 1 bounds `Rmin <= R <= 2 Rmin`, so that a radius
/// written as `4.0` passes when `Rmin = 4.0 / 1.0` is computed with rounding.
pub const RADIUS_TOLERANCE: f64 = 1e-9;

// ---------------------------------------------------------------------------------------------
// The serde input model.
// ---------------------------------------------------------------------------------------------

/// The serde model of a scenario file, exactly as written (RON or JSON).
///
/// Unknown fields are errors. Optional fields take the defaults stated on them. Build a
/// validated [`Scenario`] with [`Scenario::from_file_model`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// A free-form name, shown in outputs (default: none).
    #[serde(default)]
    pub name: Option<String>,
    /// The size of the sensing field.
    pub field: FieldSpec,
    /// The robots' kinematics and safety distance (default: the paper's robot).
    #[serde(default)]
    pub robot: RobotSpec,
    /// The radio model (default: the paper's staircase).
    #[serde(default)]
    pub rate: RateSpec,
    /// The start nodes, one per agent. A run with `k` agents uses the first `k`.
    pub agents: Vec<StartSpec>,
    /// The end nodes (at least one), where the robots upload.
    pub end_nodes: Vec<EndSpec>,
    /// The sensor nodes.
    pub sensors: Vec<SensorSpec>,
    /// The obstacles (default: none).
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// Solver preset and overrides (default: the paper's preset, no overrides).
    #[serde(default)]
    pub solver: SolverSpec,
    /// Seed of every random number generator of the planner (default 0).
    #[serde(default)]
    pub seed: u64,
}

/// The sensing field `[0, width] × [0, height]`, metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldSpec {
    /// Extent along `x`, metres, positive.
    pub width: f64,
    /// Extent along `y`, metres, positive.
    pub height: f64,
}

/// The robots (all agents are identical Dubins cars).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotSpec {
    /// Constant speed `v`, m/s (default [`DEFAULT_SPEED`], 4).
    pub speed: f64,
    /// Maximum angular velocity `u_M`, rad/s (default [`DEFAULT_MAX_TURN_RATE`], 1). The minimum
    /// turning radius is `Rmin = v / u_M` (Eq. 2).
    pub max_turn_rate: f64,
    /// Safety distance `d_safe` between an obstacle and its safety hull, metres (default
    /// [`DEFAULT_D_SAFE`], 1; the paper gives no value).
    pub d_safe: f64,
}

/// The staircase rate model of Eqs. (4)-(5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RateSpec {
    /// Base rate `r1` (zone 1), bytes/s (default [`DEFAULT_BASE_RATE`], 250 000).
    pub base_rate: f64,
    /// Number of zones (default [`DEFAULT_ZONES`], 7).
    pub zones: u8,
}

/// The sense a circle is travelled in, as written in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RotationSpec {
    /// Counter-clockwise (the paper's positive direction); also written `ccw`.
    #[serde(alias = "ccw")]
    CounterClockwise,
    /// Clockwise (the paper's negative direction); also written `cw`.
    #[serde(alias = "cw")]
    Clockwise,
}

/// A start node: the circle an agent starts on, and where on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// Identifier, unique among all nodes (e.g. `"S1"`).
    pub id: String,
    /// Centre `[x, y]`, metres (RON: `(x, y)`).
    pub center: [f64; 2],
    /// Radius, metres, in `[Rmin, 2 Rmin]` (Assumption 1).
    pub radius: f64,
    /// Direction of travel on the circle.
    pub rotation: RotationSpec,
    /// The robot's polar angle on the circle at time 0, radians (default 0).
    #[serde(default)]
    pub start_angle: f64,
}

/// An end node: a moving node on its circle where the robots upload.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndSpec {
    /// Identifier, unique among all nodes (e.g. `"E1"`).
    pub id: String,
    /// Centre `[x, y]`, metres.
    pub center: [f64; 2],
    /// Radius, metres, in `[Rmin, 2 Rmin]`.
    pub radius: f64,
    /// Direction the node (and a robot uploading to it) travels.
    pub rotation: RotationSpec,
    /// The node's polar angle at time 0, radians (default 0).
    #[serde(default)]
    pub initial_angle: f64,
}

/// A sensor node moving on its data collection circle (Assumption 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Identifier, unique among all nodes (e.g. `"N1"`).
    pub id: String,
    /// Centre `[x, y]`, metres.
    pub center: [f64; 2],
    /// Radius, metres, in `[Rmin, 2 Rmin]`.
    pub radius: f64,
    /// Direction the node (and a robot reading it) travels.
    pub rotation: RotationSpec,
    /// The node's polar angle at time 0, radians (default 0).
    #[serde(default)]
    pub initial_angle: f64,
    /// Stored data `g_i`, bytes (default [`DEFAULT_NODE_DATA`], 500 000).
    #[serde(default = "default_node_data")]
    pub data: f64,
    /// Priority, a positive integer; 1 is the most urgent (default 1).
    #[serde(default = "default_priority")]
    pub priority: u32,
}

/// An obstacle: the vertices of a polygon (its convex hull is used).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Vertices `[x, y]`, metres, in any order; at least one.
    pub vertices: Vec<[f64; 2]>,
}

/// Which parameter preset the two colonies start from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// The paper's values (section 5).
    #[default]
    Paper,
    /// Tuned values beyond the paper (faster, better plans; still deterministic).
    Improved,
}

/// Solver parameters: a preset plus per-colony overrides.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSpec {
    /// The preset (default [`Preset::Paper`]).
    pub preset: Preset,
    /// Overrides of the clustering colony (Algorithm 2).
    pub cluster: ClusterOverrides,
    /// Overrides of the dynamic-graph colony (Algorithm 5).
    pub dynamic: DynamicOverrides,
}

/// Overrides of Algorithm 2's parameters; each `None` keeps the preset's value.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClusterOverrides {
    /// `N_c`, cycles (paper 2000).
    pub cycles: Option<usize>,
    /// `m`, ant teams per cycle (paper `n'/2`).
    pub teams: Option<usize>,
    /// `α`, pheromone exponent (paper 1).
    pub alpha: Option<f64>,
    /// `β`, heuristic exponent (paper 2).
    pub beta: Option<f64>,
    /// `ρ`, evaporation in `[0, 1]` (paper 0.1).
    pub rho: Option<f64>,
    /// `q0` in `[0, 1]` (paper 0.9).
    pub q0: Option<f64>,
    /// Candidate list size as a fraction of `n` (paper 0.2).
    pub candidate_fraction: Option<f64>,
}

/// Overrides of Algorithm 5's parameters; each `None` keeps the preset's value.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicOverrides {
    /// `N_c`, cycles (paper 50).
    pub cycles: Option<usize>,
    /// `m`, ants per cycle (paper `n'/4`).
    pub ants: Option<usize>,
    /// `α`, pheromone exponent (paper 1).
    pub alpha: Option<f64>,
    /// `β`, heuristic exponent (paper 2).
    pub beta: Option<f64>,
    /// `q0` in `[0, 1]` (paper 0.9).
    pub q0: Option<f64>,
    /// Which search picks one alternative per leg: `aco` (paper), `exact` or `auto` (exact
    /// when the product of the alternative counts is at most 4096; the improved preset).
    pub solver: Option<Solver>,
    /// Where the alternatives of a leg come from: `tree` (paper, Algorithm 4), `visibility`
    /// or `both` (the improved preset).
    pub alternatives: Option<AlternativeSource>,
    /// Keep at most this many alternatives per leg, the shortest (default 16).
    pub max_alternatives: Option<usize>,
}

/// The text format of a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Rusty Object Notation (`.ron`), the default.
    Ron,
    /// JSON (`.json`).
    Json,
}

// ---------------------------------------------------------------------------------------------
// The validated domain types.
// ---------------------------------------------------------------------------------------------

/// A validated scenario: every value finite and in range, every leg possible.
///
/// Build it with [`Scenario::from_file_model`], [`Scenario::from_ron_str`],
/// [`Scenario::from_json_str`], [`Scenario::from_str_auto`] or [`Scenario::from_path`].
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    model: ScenarioFile,
    field: Field,
    robot: Robot,
    rate: RateModel,
    starts: Vec<StartNode>,
    end_nodes: Vec<EndNode>,
    sensors: Vec<SensorNode>,
    obstacles: Vec<Obstacle>,
    /// Indexed once: every leg planned on the scenario shares the index and tangent caches.
    hulls: SharedHulls,
}

/// The validated field size, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Extent along `x`, metres.
    pub width: f64,
    /// Extent along `y`, metres.
    pub height: f64,
}

/// The validated robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Robot {
    /// Speed `v`, m/s.
    pub speed: f64,
    /// Maximum angular velocity `u_M`, rad/s.
    pub max_turn_rate: f64,
    /// Safety distance `d_safe`, metres.
    pub d_safe: f64,
}

/// A validated start node.
#[derive(Debug, Clone, PartialEq)]
pub struct StartNode {
    /// Identifier.
    pub id: String,
    /// The start circle with its rotation.
    pub circle: DirectedCircle,
    /// The robot's polar angle on the circle at time 0, radians.
    pub start_angle: f64,
}

/// A validated end node.
#[derive(Debug, Clone, PartialEq)]
pub struct EndNode {
    /// Identifier.
    pub id: String,
    /// The node's motion on its circle (speed `v`).
    pub motion: NodeMotion,
}

/// A validated sensor node.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorNode {
    /// Identifier.
    pub id: String,
    /// The node's motion on its data collection circle (speed `v`).
    pub motion: NodeMotion,
    /// Stored data `g_i`, bytes.
    pub data: f64,
    /// Priority, 1 the most urgent.
    pub priority: u32,
}

/// A validated obstacle polygon.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// The vertices as written, metres.
    pub vertices: Vec<DVec2>,
}

// ---------------------------------------------------------------------------------------------
// Errors.
// ---------------------------------------------------------------------------------------------

/// Where in a scenario a problem is.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Subject {
    /// The `field` section.
    Field,
    /// The `robot` section.
    Robot,
    /// The `rate` section.
    Rate,
    /// The `solver` section.
    Solver,
    /// The whole scenario (counts of things).
    Scenario,
    /// `agents[index]`, the start node `id`.
    Start {
        /// Position in `agents`.
        index: usize,
        /// The node's id.
        id: String,
    },
    /// `end_nodes[index]`, the end node `id`.
    End {
        /// Position in `end_nodes`.
        index: usize,
        /// The node's id.
        id: String,
    },
    /// `sensors[index]`, the sensor node `id`.
    Sensor {
        /// Position in `sensors`.
        index: usize,
        /// The node's id.
        id: String,
    },
    /// `obstacles[index]`.
    Obstacle {
        /// Position in `obstacles`.
        index: usize,
    },
}

/// One problem found by validation; [`ScenarioError::Invalid`] lists all of them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioProblem {
    /// A number is NaN or infinite: write a finite number.
    #[error("{subject}: {field} is not finite ({value})")]
    NotFinite {
        /// Where.
        subject: Subject,
        /// Which field.
        field: &'static str,
        /// The value read.
        value: f64,
    },
    /// A number that must be strictly positive is not: write a positive number.
    #[error("{subject}: {field} must be positive, got {value}")]
    NotPositive {
        /// Where.
        subject: Subject,
        /// Which field.
        field: &'static str,
        /// The value read.
        value: f64,
    },
    /// A number that must not be negative is: write zero or more.
    #[error("{subject}: {field} must not be negative, got {value}")]
    Negative {
        /// Where.
        subject: Subject,
        /// Which field.
        field: &'static str,
        /// The value read.
        value: f64,
    },
    /// The rate model has no zones: use 7 (Table 1).
    #[error("{subject}: zones must be at least 1, got 0")]
    NoZones {
        /// Always [`Subject::Rate`].
        subject: Subject,
    },
    /// A sensor node has priority 0: priorities start at 1 (the most urgent).
    #[error("{subject}: priority must be at least 1, got 0")]
    ZeroPriority {
        /// Where.
        subject: Subject,
    },
    /// A circle's radius breaks Assumption 1: use a radius in `[Rmin, 2 Rmin]`.
    #[error(
        "{subject}: radius {radius} m is outside [Rmin, 2 Rmin] = [{r_min}, {max}] m (assumption 1)",
        max = 2.0 * r_min
    )]
    RadiusOutOfRange {
        /// Where.
        subject: Subject,
        /// The radius read.
        radius: f64,
        /// `Rmin = v / u_M`.
        r_min: f64,
    },
    /// A circle does not lie inside the field: move it or enlarge the field.
    #[error("{subject}: circle at ({x}, {y}) with radius {radius} m is not inside the field", x = center[0], y = center[1])]
    OutsideField {
        /// Where.
        subject: Subject,
        /// The centre read.
        center: [f64; 2],
        /// The radius read.
        radius: f64,
    },
    /// An id is empty: give every node a name.
    #[error("{subject}: id is empty")]
    EmptyId {
        /// Where.
        subject: Subject,
    },
    /// Two nodes share an id: ids are unique across start, end and sensor nodes.
    #[error("duplicate id `{id}`: {first} and {second}")]
    DuplicateId {
        /// The shared id.
        id: String,
        /// The first node with it.
        first: Subject,
        /// A later node with it.
        second: Subject,
    },
    /// No start node is listed: list at least one agent.
    #[error("no agents: list at least one start node in `agents`")]
    NoAgents,
    /// No end node is listed: list at least one.
    #[error("no end nodes: list at least one in `end_nodes`")]
    NoEndNodes,
    /// More start nodes than sensor nodes: every agent needs a sensor node to read.
    #[error(
        "{agents} agents but only {sensors} sensor nodes: use at most as many agents as sensor nodes"
    )]
    TooManyAgents {
        /// Start nodes listed.
        agents: usize,
        /// Sensor nodes listed.
        sensors: usize,
    },
    /// An obstacle has no vertices: give at least one or remove it.
    #[error("{subject}: obstacle has no vertices")]
    EmptyObstacle {
        /// Where.
        subject: Subject,
    },
    /// An obstacle vertex lies more than one field size outside the field (a typo, or a number
    /// so large that the hull geometry loses precision): move it into or near the field.
    #[error(
        "{subject}: vertex ({x}, {y}) lies more than one field size outside the field",
        x = vertex[0],
        y = vertex[1]
    )]
    VertexFarOutside {
        /// The obstacle (always [`Subject::Obstacle`]).
        subject: Subject,
        /// The vertex read.
        vertex: [f64; 2],
    },
    /// A node's circle enters an obstacle's safety hull: move the node or the obstacle.
    #[error("{subject}: circle enters the safety hull of {obstacle}")]
    CircleEntersHull {
        /// The node.
        subject: Subject,
        /// The obstacle (always [`Subject::Obstacle`]).
        obstacle: Subject,
    },
    /// A solver override is out of range: use a value in the stated range.
    #[error("{subject}: {field} = {value} is out of range (expected {expected})")]
    SolverOutOfRange {
        /// Always [`Subject::Solver`].
        subject: Subject,
        /// Which override, e.g. `cluster.rho`.
        field: &'static str,
        /// The value read.
        value: f64,
        /// The allowed range.
        expected: &'static str,
    },
    /// The safety hulls could not be built from the obstacles (Definition 2).
    #[error("the safety hulls cannot be built: {reason}")]
    HullConstruction {
        /// The geometry crate's reason.
        #[source]
        reason: datamule_geometry::GeometryError,
    },
    /// Two circles are placed so that the direction-correct tangent from one to the other does
    /// not exist, so a robot could never drive that leg: move them apart.
    #[error("no direction-correct tangent from {from} to {to}: {reason}")]
    ImpossibleLeg {
        /// The circle the leg leaves.
        from: Subject,
        /// The circle the leg reaches.
        to: Subject,
        /// Why the tangent does not exist.
        #[source]
        reason: datamule_geometry::TangentError,
    },
}

/// Why a scenario could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read: check the path.
    #[error("cannot read {path}")]
    Io {
        /// The path given.
        path: String,
        /// The IO error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not a valid scenario (syntax, a missing or unknown field, a wrong type): fix
    /// the text at the given line and column.
    #[error("{origin}:{line}:{column}: {message}")]
    Parse {
        /// The file name (or `<ron>` / `<json>` for text).
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// The scenario parsed but has problems; all are listed.
    #[error("{}", list_problems(.0))]
    Invalid(Vec<ScenarioProblem>),
}

// ---------------------------------------------------------------------------------------------
// Implementations.
// ---------------------------------------------------------------------------------------------

impl Default for RobotSpec {
    fn default() -> Self {
        RobotSpec {
            speed: DEFAULT_SPEED,
            max_turn_rate: DEFAULT_MAX_TURN_RATE,
            d_safe: DEFAULT_D_SAFE,
        }
    }
}

impl Default for RateSpec {
    fn default() -> Self {
        RateSpec {
            base_rate: DEFAULT_BASE_RATE,
            zones: DEFAULT_ZONES,
        }
    }
}

impl From<RotationSpec> for Rotation {
    fn from(rotation: RotationSpec) -> Rotation {
        match rotation {
            RotationSpec::CounterClockwise => Rotation::CounterClockwise,
            RotationSpec::Clockwise => Rotation::Clockwise,
        }
    }
}

impl From<Rotation> for RotationSpec {
    fn from(rotation: Rotation) -> RotationSpec {
        match rotation {
            Rotation::CounterClockwise => RotationSpec::CounterClockwise,
            Rotation::Clockwise => RotationSpec::Clockwise,
        }
    }
}

impl Preset {
    /// The preset's name as written in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Improved => "improved",
        }
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Format {
    /// The format of a file: `.json` is JSON, `.ron` is RON, anything else is JSON when the first
    /// non-blank character of `text` is `{` and RON otherwise.
    pub fn detect(path: Option<&Path>, text: &str) -> Format {
        let extension = path
            .and_then(|p| p.extension())
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("json") => Format::Json,
            Some("ron") => Format::Ron,
            _ if text.trim_start().starts_with('{') => Format::Json,
            _ => Format::Ron,
        }
    }
}

impl fmt::Display for Subject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Subject::Field => f.write_str("field"),
            Subject::Robot => f.write_str("robot"),
            Subject::Rate => f.write_str("rate"),
            Subject::Solver => f.write_str("solver"),
            Subject::Scenario => f.write_str("scenario"),
            Subject::Start { index, id } => write!(f, "start node `{id}` (agents[{index}])"),
            Subject::End { index, id } => write!(f, "end node `{id}` (end_nodes[{index}])"),
            Subject::Sensor { index, id } => write!(f, "sensor node `{id}` (sensors[{index}])"),
            Subject::Obstacle { index } => write!(f, "obstacle {index} (obstacles[{index}])"),
        }
    }
}

impl ScenarioFile {
    /// Parses RON text (the `implicit_some` extension is on, so `cycles: 200` may stand for
    /// `cycles: Some(200)`). `origin` names the text in errors (a file name).
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] with line and column.
    pub fn from_ron_str(text: &str, origin: &str) -> Result<ScenarioFile, ScenarioError> {
        ron_options()
            .from_str(text)
            .map_err(|error| ScenarioError::Parse {
                origin: origin.to_string(),
                line: error.position.line,
                column: error.position.col,
                message: error.code.to_string(),
            })
    }

    /// Parses JSON text. `origin` names the text in errors (a file name).
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] with line and column.
    pub fn from_json_str(text: &str, origin: &str) -> Result<ScenarioFile, ScenarioError> {
        serde_json::from_str(text).map_err(|error| ScenarioError::Parse {
            origin: origin.to_string(),
            line: error.line(),
            column: error.column(),
            message: strip_json_position(&error.to_string()),
        })
    }

    /// Parses text in the given format.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] with line and column.
    pub fn parse(text: &str, format: Format, origin: &str) -> Result<ScenarioFile, ScenarioError> {
        match format {
            Format::Ron => ScenarioFile::from_ron_str(text, origin),
            Format::Json => ScenarioFile::from_json_str(text, origin),
        }
    }

    /// The model as pretty RON (with `#![enable(implicit_some)]`), ending with a newline.
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .struct_names(false)
            .depth_limit(2)
            .indentor("  ".to_string())
            .extensions(ron::extensions::Extensions::IMPLICIT_SOME);
        // Serialising plain data structs (no maps with non-string keys) cannot fail.
        let mut text = ron::Options::default()
            .to_string_pretty(self, config)
            .unwrap_or_default();
        text.push('\n');
        text
    }

    /// The model as pretty JSON, ending with a newline.
    pub fn to_json_string(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }

    /// Every problem of the model (empty when it is valid).
    pub fn problems(&self) -> Vec<ScenarioProblem> {
        match Scenario::from_file_model(self.clone()) {
            Ok(_) => Vec::new(),
            Err(ScenarioError::Invalid(problems)) => problems,
            // `from_file_model` only ever returns `Invalid`.
            Err(_) => Vec::new(),
        }
    }
}

impl Scenario {
    /// Validates the model and converts it into domain types.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] listing every problem (see [`ScenarioProblem`]).
    pub fn from_file_model(model: ScenarioFile) -> Result<Scenario, ScenarioError> {
        let mut problems = Vec::new();
        let built = build(&model, &mut problems);
        match built {
            Some(parts) if problems.is_empty() => Ok(Scenario {
                model,
                field: parts.field,
                robot: parts.robot,
                rate: parts.rate,
                starts: parts.starts,
                end_nodes: parts.end_nodes,
                sensors: parts.sensors,
                obstacles: parts.obstacles,
                hulls: SharedHulls::new(parts.hulls),
            }),
            _ => Err(ScenarioError::Invalid(problems)),
        }
    }

    /// Parses and validates RON text.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] or [`ScenarioError::Invalid`].
    ///
    /// # Examples
    /// ```
    /// let text = r#"(
    ///     field: (width: 100.0, height: 100.0),
    ///     agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
    ///     end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
    ///     sensors: [(id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw, priority: 1)],
    /// )"#;
    /// let scenario = datamule::Scenario::from_ron_str(text)?;
    /// assert_eq!(scenario.r_min(), 4.0);
    /// assert_eq!(scenario.sensors()[0].data, 500_000.0);
    /// # Ok::<(), datamule::ScenarioError>(())
    /// ```
    pub fn from_ron_str(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::from_file_model(ScenarioFile::from_ron_str(text, "<ron>")?)
    }

    /// Parses and validates JSON text.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] or [`ScenarioError::Invalid`].
    pub fn from_json_str(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::from_file_model(ScenarioFile::from_json_str(text, "<json>")?)
    }

    /// Parses (format from [`Format::detect`]) and validates text; `origin` names it in errors.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] or [`ScenarioError::Invalid`].
    pub fn from_str_auto(
        text: &str,
        path: Option<&Path>,
        origin: &str,
    ) -> Result<Scenario, ScenarioError> {
        let format = Format::detect(path, text);
        Scenario::from_file_model(ScenarioFile::parse(text, format, origin)?)
    }

    /// Reads, parses and validates a file (`.json` is JSON, `.ron` RON, else by content).
    ///
    /// # Errors
    /// [`ScenarioError::Io`], [`ScenarioError::Parse`] or [`ScenarioError::Invalid`].
    pub fn from_path(path: &Path) -> Result<Scenario, ScenarioError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: origin.clone(),
            source,
        })?;
        Scenario::from_str_auto(&text, Some(path), &origin)
    }

    /// The model this scenario was built from (for copies in plan files).
    pub fn model(&self) -> &ScenarioFile {
        &self.model
    }

    /// The field size.
    pub fn field(&self) -> Field {
        self.field
    }

    /// The robot.
    pub fn robot(&self) -> Robot {
        self.robot
    }

    /// The minimum turning radius `Rmin = v / u_M` (Eq. 2), metres.
    pub fn r_min(&self) -> f64 {
        self.robot.r_min()
    }

    /// The radio rate model.
    pub fn rate(&self) -> &RateModel {
        &self.rate
    }

    /// All start nodes listed (a run with `k` agents uses the first `k`).
    pub fn starts(&self) -> &[StartNode] {
        &self.starts
    }

    /// The end nodes.
    pub fn end_nodes(&self) -> &[EndNode] {
        &self.end_nodes
    }

    /// The sensor nodes in file order.
    pub fn sensors(&self) -> &[SensorNode] {
        &self.sensors
    }

    /// The obstacles in file order.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The safety hulls of the obstacles (Definition 2), overlapping ones merged; each hull's
    /// `sources` lists the obstacle indices it covers. It dereferences to `[SafetyHull]`; the
    /// planners take it as is and share its index and tangent caches across legs.
    pub fn hulls(&self) -> &SharedHulls {
        &self.hulls
    }

    /// The solver section.
    pub fn solver(&self) -> &SolverSpec {
        &self.model.solver
    }

    /// The scenario's seed.
    pub fn seed(&self) -> u64 {
        self.model.seed
    }

    /// The smallest priority value among the sensor nodes (the top priority), `None` without
    /// sensor nodes.
    pub fn top_priority(&self) -> Option<u32> {
        self.sensors.iter().map(|s| s.priority).min()
    }

    /// The sensor node with id `id`, with its index.
    pub fn sensor_by_id(&self, id: &str) -> Option<(usize, &SensorNode)> {
        self.sensors.iter().enumerate().find(|(_, s)| s.id == id)
    }
}

impl Robot {
    /// The minimum turning radius `Rmin = v / u_M` (Eq. 2), metres.
    pub fn r_min(&self) -> f64 {
        self.speed / self.max_turn_rate
    }
}

// ---------------------------------------------------------------------------------------------
// Helpers.
// ---------------------------------------------------------------------------------------------

fn default_node_data() -> f64 {
    DEFAULT_NODE_DATA
}

fn default_priority() -> u32 {
    1
}

fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// serde_json appends " at line L column C" to its messages; the position is reported apart.
fn strip_json_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(pos) => message[..pos].to_string(),
        None => message.to_string(),
    }
}

pub(crate) fn list_problems(problems: &[ScenarioProblem]) -> String {
    let mut text = match problems.len() {
        1 => "the scenario has 1 problem:".to_string(),
        n => format!("the scenario has {n} problems:"),
    };
    for problem in problems {
        text.push_str("\n  - ");
        text.push_str(&problem.to_string());
    }
    text
}

struct Parts {
    field: Field,
    robot: Robot,
    rate: RateModel,
    starts: Vec<StartNode>,
    end_nodes: Vec<EndNode>,
    sensors: Vec<SensorNode>,
    obstacles: Vec<Obstacle>,
    hulls: Vec<SafetyHull>,
}

/// Pushes a problem unless `value` is finite; returns whether it is.
fn finite(
    problems: &mut Vec<ScenarioProblem>,
    subject: &Subject,
    field: &'static str,
    value: f64,
) -> bool {
    if value.is_finite() {
        true
    } else {
        problems.push(ScenarioProblem::NotFinite {
            subject: subject.clone(),
            field,
            value,
        });
        false
    }
}

fn positive(
    problems: &mut Vec<ScenarioProblem>,
    subject: &Subject,
    field: &'static str,
    value: f64,
) -> bool {
    if !finite(problems, subject, field, value) {
        return false;
    }
    if value > 0.0 {
        true
    } else {
        problems.push(ScenarioProblem::NotPositive {
            subject: subject.clone(),
            field,
            value,
        });
        false
    }
}

fn non_negative(
    problems: &mut Vec<ScenarioProblem>,
    subject: &Subject,
    field: &'static str,
    value: f64,
) -> bool {
    if !finite(problems, subject, field, value) {
        return false;
    }
    if value >= 0.0 {
        true
    } else {
        problems.push(ScenarioProblem::Negative {
            subject: subject.clone(),
            field,
            value,
        });
        false
    }
}

/// Checks a node circle (centre, radius, Assumption 1, inside the field) and builds it.
fn check_circle(
    problems: &mut Vec<ScenarioProblem>,
    subject: &Subject,
    center: [f64; 2],
    radius: f64,
    rotation: RotationSpec,
    r_min: Option<f64>,
    field: Option<Field>,
) -> Option<DirectedCircle> {
    let x_ok = finite(problems, subject, "center x", center[0]);
    let y_ok = finite(problems, subject, "center y", center[1]);
    let radius_ok = positive(problems, subject, "radius", radius);
    if !(x_ok && y_ok && radius_ok) {
        return None;
    }
    let mut ok = true;
    if let Some(r_min) = r_min {
        let slack = RADIUS_TOLERANCE * r_min;
        if radius < r_min - slack || radius > 2.0 * r_min + slack {
            problems.push(ScenarioProblem::RadiusOutOfRange {
                subject: subject.clone(),
                radius,
                r_min,
            });
            ok = false;
        }
    }
    if let Some(field) = field {
        let inside = center[0] - radius >= 0.0
            && center[0] + radius <= field.width
            && center[1] - radius >= 0.0
            && center[1] + radius <= field.height;
        if !inside {
            problems.push(ScenarioProblem::OutsideField {
                subject: subject.clone(),
                center,
                radius,
            });
            ok = false;
        }
    }
    let circle = DirectedCircle::new(DVec2::from_array(center), radius, rotation.into()).ok()?;
    ok.then_some(circle)
}

fn build(model: &ScenarioFile, problems: &mut Vec<ScenarioProblem>) -> Option<Parts> {
    // Field.
    let width_ok = positive(problems, &Subject::Field, "width", model.field.width);
    let height_ok = positive(problems, &Subject::Field, "height", model.field.height);
    let field = (width_ok && height_ok).then_some(Field {
        width: model.field.width,
        height: model.field.height,
    });

    // Robot.
    let speed_ok = positive(problems, &Subject::Robot, "speed", model.robot.speed);
    let turn_ok = positive(
        problems,
        &Subject::Robot,
        "max_turn_rate",
        model.robot.max_turn_rate,
    );
    let d_safe_ok = non_negative(problems, &Subject::Robot, "d_safe", model.robot.d_safe);
    let robot = (speed_ok && turn_ok && d_safe_ok).then_some(Robot {
        speed: model.robot.speed,
        max_turn_rate: model.robot.max_turn_rate,
        d_safe: model.robot.d_safe,
    });
    let r_min = (speed_ok && turn_ok).then(|| model.robot.speed / model.robot.max_turn_rate);

    // Rate.
    let base_ok = positive(problems, &Subject::Rate, "base_rate", model.rate.base_rate);
    if model.rate.zones == 0 {
        problems.push(ScenarioProblem::NoZones {
            subject: Subject::Rate,
        });
    }
    let rate = match (base_ok, r_min) {
        (true, Some(r_min)) if model.rate.zones > 0 => RateModel::new(model.rate.base_rate, r_min)
            .and_then(|m| m.with_zones(model.rate.zones))
            .ok(),
        _ => None,
    };

    // Counts.
    if model.agents.is_empty() {
        problems.push(ScenarioProblem::NoAgents);
    }
    if model.end_nodes.is_empty() {
        problems.push(ScenarioProblem::NoEndNodes);
    }
    if model.agents.len() > model.sensors.len() {
        problems.push(ScenarioProblem::TooManyAgents {
            agents: model.agents.len(),
            sensors: model.sensors.len(),
        });
    }

    // Ids: empty and duplicates, in file order (starts, ends, sensors).
    let subjects = node_subjects(model);
    for (position, (id, subject)) in subjects.iter().enumerate() {
        if id.is_empty() {
            problems.push(ScenarioProblem::EmptyId {
                subject: subject.clone(),
            });
            continue;
        }
        if let Some((_, first)) = subjects[..position].iter().find(|(other, _)| other == id) {
            problems.push(ScenarioProblem::DuplicateId {
                id: id.clone(),
                first: first.clone(),
                second: subject.clone(),
            });
        }
    }

    let speed = model.robot.speed;
    // Start nodes.
    let mut starts = Vec::new();
    let mut start_circles = Vec::new();
    let mut end_circles = Vec::new();
    let mut sensor_circles = Vec::new();
    for (index, spec) in model.agents.iter().enumerate() {
        let subject = Subject::Start {
            index,
            id: spec.id.clone(),
        };
        let circle = check_circle(
            problems,
            &subject,
            spec.center,
            spec.radius,
            spec.rotation,
            r_min,
            field,
        );
        let angle_ok = finite(problems, &subject, "start_angle", spec.start_angle);
        if let Some(circle) = circle {
            start_circles.push((subject.clone(), circle));
        }
        if let (Some(circle), true) = (circle, angle_ok) {
            starts.push(StartNode {
                id: spec.id.clone(),
                circle,
                start_angle: spec.start_angle,
            });
        }
    }

    // End nodes.
    let mut end_nodes = Vec::new();
    for (index, spec) in model.end_nodes.iter().enumerate() {
        let subject = Subject::End {
            index,
            id: spec.id.clone(),
        };
        let circle = check_circle(
            problems,
            &subject,
            spec.center,
            spec.radius,
            spec.rotation,
            r_min,
            field,
        );
        let angle_ok = finite(problems, &subject, "initial_angle", spec.initial_angle);
        if let Some(circle) = circle {
            end_circles.push((subject.clone(), circle));
        }
        if let (Some(circle), true, true) = (circle, angle_ok, speed_ok)
            && let Ok(motion) = NodeMotion::new(circle, spec.initial_angle, speed)
        {
            end_nodes.push(EndNode {
                id: spec.id.clone(),
                motion,
            });
        }
    }

    // Sensor nodes.
    let mut sensors = Vec::new();
    for (index, spec) in model.sensors.iter().enumerate() {
        let subject = Subject::Sensor {
            index,
            id: spec.id.clone(),
        };
        let circle = check_circle(
            problems,
            &subject,
            spec.center,
            spec.radius,
            spec.rotation,
            r_min,
            field,
        );
        let angle_ok = finite(problems, &subject, "initial_angle", spec.initial_angle);
        let data_ok = non_negative(problems, &subject, "data", spec.data);
        if spec.priority == 0 {
            problems.push(ScenarioProblem::ZeroPriority {
                subject: subject.clone(),
            });
        }
        if let Some(circle) = circle {
            sensor_circles.push((subject.clone(), circle));
        }
        if let (Some(circle), true, true, true) = (circle, angle_ok, data_ok, speed_ok)
            && let Ok(motion) = NodeMotion::new(circle, spec.initial_angle, speed)
        {
            sensors.push(SensorNode {
                id: spec.id.clone(),
                motion,
                data: spec.data,
                priority: spec.priority,
            });
        }
    }

    // Obstacles.
    let mut obstacles = Vec::new();
    for (index, spec) in model.obstacles.iter().enumerate() {
        let subject = Subject::Obstacle { index };
        if spec.vertices.is_empty() {
            problems.push(ScenarioProblem::EmptyObstacle { subject });
            continue;
        }
        let mut ok = true;
        for vertex in &spec.vertices {
            let finite_x = finite(problems, &subject, "vertex x", vertex[0]);
            let finite_y = finite(problems, &subject, "vertex y", vertex[1]);
            ok &= finite_x && finite_y;
            if let (Some(field), true) = (field.as_ref(), finite_x && finite_y) {
                // Obstacles may reach past the border, but not by more than the field's size.
                let far = vertex[0] < -field.width
                    || vertex[0] > 2.0 * field.width
                    || vertex[1] < -field.height
                    || vertex[1] > 2.0 * field.height;
                if far {
                    problems.push(ScenarioProblem::VertexFarOutside {
                        subject: subject.clone(),
                        vertex: *vertex,
                    });
                    ok = false;
                }
            }
        }
        if ok {
            obstacles.push(Obstacle {
                vertices: spec
                    .vertices
                    .iter()
                    .map(|v| DVec2::from_array(*v))
                    .collect(),
            });
        }
    }

    // Legs: every start → sensor, sensor → sensor and sensor → end leg between valid circles
    // must have its direction-correct tangent.
    check_legs(problems, &start_circles, &sensor_circles, &end_circles);

    // Safety hulls, and no node circle may enter one (the robot drives whole loops on them).
    let hulls = match (r_min, d_safe_ok) {
        (Some(r_min), true) => {
            let polygons: Vec<Vec<DVec2>> = obstacles.iter().map(|o| o.vertices.clone()).collect();
            match safety_hulls(&polygons, model.robot.d_safe, r_min) {
                Ok(hulls) => Some(hulls),
                Err(reason) => {
                    problems.push(ScenarioProblem::HullConstruction { reason });
                    None
                }
            }
        }
        _ => None,
    };
    if let Some(hulls) = &hulls {
        // `obstacles` skips invalid ones: map hull sources back to file indices.
        let file_index: Vec<usize> = model
            .obstacles
            .iter()
            .enumerate()
            .filter(|(_, spec)| {
                !spec.vertices.is_empty() && spec.vertices.iter().flatten().all(|c| c.is_finite())
            })
            .map(|(index, _)| index)
            .collect();
        for (subject, circle) in start_circles
            .iter()
            .chain(&sensor_circles)
            .chain(&end_circles)
        {
            let loop_arc = Segment::Arc(Arc {
                center: circle.center,
                radius: circle.radius,
                start_angle: 0.0,
                sweep: std::f64::consts::TAU,
            });
            for hull in hulls {
                if hull.enters(&loop_arc) {
                    let index = hull
                        .sources
                        .first()
                        .map_or(0, |&s| file_index.get(s).copied().unwrap_or(s));
                    problems.push(ScenarioProblem::CircleEntersHull {
                        subject: subject.clone(),
                        obstacle: Subject::Obstacle { index },
                    });
                }
            }
        }
    }

    check_solver(problems, &model.solver);

    Some(Parts {
        field: field?,
        robot: robot?,
        rate: rate?,
        starts,
        end_nodes,
        sensors,
        obstacles,
        hulls: hulls?,
    })
}

fn check_solver(problems: &mut Vec<ScenarioProblem>, solver: &SolverSpec) {
    let mut check = |field: &'static str, value: Option<f64>, ok: fn(f64) -> bool, expected| {
        if let Some(value) = value
            && !ok(value)
        {
            problems.push(ScenarioProblem::SolverOutOfRange {
                subject: Subject::Solver,
                field,
                value,
                expected,
            });
        }
    };
    let count = |value: Option<usize>| value.map(|v| v as f64);
    let at_least_one: fn(f64) -> bool = |v| v >= 1.0;
    let exponent: fn(f64) -> bool = |v| v.is_finite() && v >= 0.0;
    let unit: fn(f64) -> bool = |v| (0.0..=1.0).contains(&v);
    let fraction: fn(f64) -> bool = |v| v > 0.0 && v <= 1.0;
    let c = &solver.cluster;
    check("cluster.cycles", count(c.cycles), at_least_one, ">= 1");
    check("cluster.teams", count(c.teams), at_least_one, ">= 1");
    check("cluster.alpha", c.alpha, exponent, "finite, >= 0");
    check("cluster.beta", c.beta, exponent, "finite, >= 0");
    check("cluster.rho", c.rho, unit, "[0, 1]");
    check("cluster.q0", c.q0, unit, "[0, 1]");
    check(
        "cluster.candidate_fraction",
        c.candidate_fraction,
        fraction,
        "(0, 1]",
    );
    let d = &solver.dynamic;
    check("dynamic.cycles", count(d.cycles), at_least_one, ">= 1");
    check("dynamic.ants", count(d.ants), at_least_one, ">= 1");
    check("dynamic.alpha", d.alpha, exponent, "finite, >= 0");
    check("dynamic.beta", d.beta, exponent, "finite, >= 0");
    check("dynamic.q0", d.q0, unit, "[0, 1]");
    check(
        "dynamic.max_alternatives",
        count(d.max_alternatives),
        at_least_one,
        ">= 1",
    );
}

fn node_subjects(model: &ScenarioFile) -> Vec<(String, Subject)> {
    let starts = model.agents.iter().enumerate().map(|(index, s)| {
        (
            s.id.clone(),
            Subject::Start {
                index,
                id: s.id.clone(),
            },
        )
    });
    let ends = model.end_nodes.iter().enumerate().map(|(index, s)| {
        (
            s.id.clone(),
            Subject::End {
                index,
                id: s.id.clone(),
            },
        )
    });
    let sensors = model.sensors.iter().enumerate().map(|(index, s)| {
        (
            s.id.clone(),
            Subject::Sensor {
                index,
                id: s.id.clone(),
            },
        )
    });
    starts.chain(ends).chain(sensors).collect()
}

fn check_legs(
    problems: &mut Vec<ScenarioProblem>,
    starts: &[(Subject, DirectedCircle)],
    sensors: &[(Subject, DirectedCircle)],
    end_nodes: &[(Subject, DirectedCircle)],
) {
    let mut leg = |from: &(Subject, DirectedCircle), to: &(Subject, DirectedCircle)| {
        if let Err(reason) = tangent_directed(&from.1, &to.1) {
            problems.push(ScenarioProblem::ImpossibleLeg {
                from: from.0.clone(),
                to: to.0.clone(),
                reason,
            });
        }
    };
    for start in starts {
        for sensor in sensors {
            leg(start, sensor);
        }
    }
    for (from_index, from) in sensors.iter().enumerate() {
        // The tangent exists one way exactly when it exists the other way (containment and
        // overlap are symmetric), so each pair of sensor nodes is checked once.
        for to in &sensors[from_index + 1..] {
            leg(from, to);
        }
        for end in end_nodes {
            leg(from, end);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"(
    field: (width: 100.0, height: 100.0),
    agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
    end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: counter_clockwise)],
    sensors: [
        (id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw, priority: 1),
        (id: "N2", center: (70.0, 60.0), radius: 8.0, rotation: clockwise, data: 1000.0, priority: 2),
    ],
    obstacles: [(vertices: [(20.0, 70.0), (30.0, 70.0), (25.0, 80.0)])],
    solver: (preset: improved, cluster: (cycles: 10)),
)"#;

    fn invalid(text: &str) -> Vec<ScenarioProblem> {
        match Scenario::from_ron_str(text) {
            Err(ScenarioError::Invalid(problems)) => problems,
            other => panic!("expected problems, got {other:?}"),
        }
    }

    #[test]
    fn rejects_obstacle_vertex_far_outside_the_field() {
        let text = SMALL.replace("(25.0, 80.0)", "(25.0, 3.0e36)");
        let problems = invalid(&text);
        assert_eq!(problems.len(), 1, "{problems:?}");
        let message = problems[0].to_string();
        assert!(message.contains("obstacle 0"), "{message}");
        assert!(message.contains("outside the field"), "{message}");
        // A vertex just past the border is allowed (walls may reach beyond the field).
        assert!(Scenario::from_ron_str(&SMALL.replace("(25.0, 80.0)", "(25.0, 120.0)")).is_ok());
    }

    #[test]
    fn reads_defaults_tuples_arrays_and_aliases() {
        let scenario = Scenario::from_ron_str(SMALL).expect("valid");
        assert_eq!(scenario.robot().speed, DEFAULT_SPEED);
        assert_eq!(scenario.robot().d_safe, DEFAULT_D_SAFE);
        assert_eq!(scenario.rate().base_rate(), DEFAULT_BASE_RATE);
        assert_eq!(scenario.sensors()[0].data, DEFAULT_NODE_DATA);
        assert_eq!(scenario.sensors()[1].data, 1000.0);
        assert_eq!(
            scenario.sensors()[1].motion.circle().center,
            DVec2::new(70.0, 60.0)
        );
        assert_eq!(
            scenario.sensors()[1].motion.circle().rotation,
            Rotation::Clockwise
        );
        assert_eq!(
            scenario.end_nodes()[0].motion.circle().rotation,
            Rotation::CounterClockwise
        );
        assert_eq!(scenario.solver().preset, Preset::Improved);
        assert_eq!(scenario.solver().cluster.cycles, Some(10));
        assert_eq!(scenario.top_priority(), Some(1));
    }

    #[test]
    fn json_round_trip_gives_the_same_model() {
        let scenario = Scenario::from_ron_str(SMALL).expect("valid");
        let json = scenario.model().to_json_string();
        let again = Scenario::from_json_str(&json).expect("valid json");
        assert_eq!(again.model(), scenario.model());
        let ron = scenario.model().to_ron_string();
        let again = Scenario::from_ron_str(&ron).expect("valid ron");
        assert_eq!(again.model(), scenario.model());
    }

    #[test]
    fn unknown_field_is_a_parse_error_with_position() {
        let text = SMALL.replace("radius: 5.0,", "radius: 5.0, colour: 3,");
        match Scenario::from_ron_str(&text) {
            Err(ScenarioError::Parse {
                line,
                column,
                message,
                ..
            }) => {
                assert_eq!(line, 6);
                assert!(column > 1);
                assert!(message.contains("colour"), "{message}");
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    #[test]
    fn json_errors_carry_line_and_column() {
        let text = "{\n  \"field\": {\"width\": 1.0, \"height\": 1.0},\n  \"oops\": 1\n}";
        match Scenario::from_json_str(text) {
            Err(ScenarioError::Parse {
                line,
                column,
                message,
                ..
            }) => {
                assert_eq!(line, 3);
                assert!(column > 1);
                assert!(message.contains("oops"), "{message}");
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    #[test]
    fn nan_radius_names_the_node() {
        let text = SMALL.replace("radius: 8.0", "radius: NaN");
        let problems = invalid(&text);
        assert_eq!(problems.len(), 1, "{problems:?}");
        let message = problems[0].to_string();
        assert!(
            message.contains("`N2`") && message.contains("radius"),
            "{message}"
        );
    }

    #[test]
    fn reports_every_problem_at_once() {
        let text = SMALL
            .replace("radius: 8.0", "radius: 9.0")
            .replace(
                "\"N1\", center: (50.0, 50.0)",
                "\"E1\", center: (50.0, 50.0)",
            )
            .replace("priority: 2", "priority: 0")
            .replace(
                "(id: \"S1\", center: (10.0, 10.0)",
                "(id: \"S1\", center: (-10.0, 10.0)",
            );
        let problems = invalid(&text);
        let has = |f: &dyn Fn(&ScenarioProblem) -> bool| problems.iter().any(f);
        assert!(has(
            &|p| matches!(p, ScenarioProblem::RadiusOutOfRange { radius, .. } if *radius == 9.0)
        ));
        assert!(has(
            &|p| matches!(p, ScenarioProblem::DuplicateId { id, .. } if id == "E1")
        ));
        assert!(has(&|p| matches!(p, ScenarioProblem::ZeroPriority { .. })));
        assert!(has(&|p| matches!(p, ScenarioProblem::OutsideField { .. })));
        assert_eq!(problems.len(), 4, "{problems:?}");
    }

    #[test]
    fn counts_are_checked() {
        let text = SMALL.replace(
            "agents: [(id: \"S1\", center: (10.0, 10.0), radius: 4.0, rotation: ccw)]",
            "agents: []",
        );
        assert_eq!(invalid(&text), vec![ScenarioProblem::NoAgents]);
        let three = "agents: [(id: \"S1\", center: (10.0, 10.0), radius: 4.0, rotation: ccw),
            (id: \"S2\", center: (10.0, 30.0), radius: 4.0, rotation: ccw),
            (id: \"S3\", center: (10.0, 50.0), radius: 4.0, rotation: ccw)]";
        let text = SMALL.replace(
            "agents: [(id: \"S1\", center: (10.0, 10.0), radius: 4.0, rotation: ccw)]",
            three,
        );
        assert_eq!(
            invalid(&text),
            vec![ScenarioProblem::TooManyAgents {
                agents: 3,
                sensors: 2
            }]
        );
    }

    #[test]
    fn overlapping_opposite_circles_make_an_impossible_leg() {
        // N1 is clockwise at (50, 50) r 5; a counter-clockwise node 6 m away overlaps it.
        let text = SMALL.replace(
            "(id: \"N2\", center: (70.0, 60.0), radius: 8.0, rotation: clockwise",
            "(id: \"N2\", center: (56.0, 50.0), radius: 4.0, rotation: ccw",
        );
        let problems = invalid(&text);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(matches!(
            &problems[0],
            ScenarioProblem::ImpossibleLeg { from: Subject::Sensor { id, .. }, to: Subject::Sensor { id: to, .. }, .. }
                if id == "N1" && to == "N2"
        ));
    }

    #[test]
    fn circle_entering_a_safety_hull_is_reported() {
        // The obstacle at (25, 70)-(30, 80) with d_safe 1 reaches x = 19; a circle at x = 14
        // with radius 6 reaches x = 20.
        let text = SMALL.replace(
            "(id: \"N1\", center: (50.0, 50.0), radius: 5.0",
            "(id: \"N1\", center: (14.0, 75.0), radius: 6.0",
        );
        let problems = invalid(&text);
        assert_eq!(
            problems,
            vec![ScenarioProblem::CircleEntersHull {
                subject: Subject::Sensor {
                    index: 0,
                    id: "N1".into()
                },
                obstacle: Subject::Obstacle { index: 0 },
            }]
        );
        // 2 m further left it clears the hull.
        let text = text.replace("center: (14.0, 75.0)", "center: (12.0, 75.0)");
        assert!(Scenario::from_ron_str(&text).is_ok());
    }

    #[test]
    fn solver_overrides_are_range_checked() {
        let text = SMALL.replace(
            "cluster: (cycles: 10)",
            "cluster: (cycles: 0, rho: 1.5), dynamic: (q0: -0.1)",
        );
        let problems = invalid(&text);
        let fields: Vec<&str> = problems
            .iter()
            .map(|p| match p {
                ScenarioProblem::SolverOutOfRange { field, .. } => *field,
                _ => "other",
            })
            .collect();
        assert_eq!(fields, vec!["cluster.cycles", "cluster.rho", "dynamic.q0"]);
    }

    #[test]
    fn format_detection() {
        assert_eq!(Format::detect(Some(Path::new("a.json")), "("), Format::Json);
        assert_eq!(Format::detect(Some(Path::new("a.RON")), "{"), Format::Ron);
        assert_eq!(Format::detect(None, "  \n{"), Format::Json);
        assert_eq!(Format::detect(Some(Path::new("a.txt")), "("), Format::Ron);
    }
}
