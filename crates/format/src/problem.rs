//! What can be wrong with a scenario: [`ScenarioProblem`] (where, naming the node or obstacle)
//! and [`ScenarioError`] (cannot read, cannot parse, or invalid with every problem listed).

use std::fmt;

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
    /// A start node holds data but sits out of radio range of its robot: both drive the start
    /// circle at the same speed, so the chord between `start_angle` and `initial_angle` never
    /// changes and no waiting helps. Move `initial_angle` closer to `start_angle`.
    #[error(
        "{subject}: holds {data} bytes but the robot-node distance on the start circle is {distance} m, beyond the last zone's {max} m (no waiting changes it); put initial_angle closer to start_angle"
    )]
    StartDataOutOfRange {
        /// The start node.
        subject: Subject,
        /// The data read, bytes.
        data: f64,
        /// The chord between the robot's and the node's angle, metres.
        distance: f64,
        /// The largest distance of any zone, metres.
        max: f64,
    },
    /// An id is empty: give every node a name.
    #[error("{subject}: id is empty")]
    EmptyId {
        /// Where.
        subject: Subject,
    },
    /// An id or the scenario's name holds a control character (a line break, an escape, ...),
    /// which no output can show and XML cannot hold at all: use printable characters.
    #[error(
        "{subject}: {field} holds the control character U+{code:04X}; use printable characters",
        code = u32::from(*character)
    )]
    ControlCharacter {
        /// The node ([`Subject::Start`], [`Subject::End`], [`Subject::Sensor`]) or
        /// [`Subject::Scenario`] for `name`.
        subject: Subject,
        /// `id` or `name`.
        field: &'static str,
        /// The first control character.
        character: char,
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
    /// An obstacle's safety hull has more corners than the planner handles in bounded time
    /// (every tangent and collision query walks them): simplify the obstacle's outline.
    #[error(
        "{subject}: its safety hull has {corners} corners, more than the limit of {limit} \
         (the planner's work grows with their square); simplify the obstacle's outline to fewer \
         vertices on its convex hull"
    )]
    HullTooDetailed {
        /// The obstacle (always [`Subject::Obstacle`]; a merged hull is named by its first).
        subject: Subject,
        /// Corners of its safety hull.
        corners: usize,
        /// The limit (`datamule::scenario::MAX_HULL_CORNERS`).
        limit: usize,
    },
    /// A node's circle enters an obstacle's safety hull: move the node or the obstacle.
    #[error("{subject}: circle enters the safety hull of {obstacle}")]
    CircleEntersHull {
        /// The node.
        subject: Subject,
        /// The obstacle (always [`Subject::Obstacle`]).
        obstacle: Subject,
    },
    /// A value is out of its range: use one in the stated range.
    #[error("{subject}: {field} = {value} is out of range (expected {expected})")]
    OutOfRange {
        /// Where the value is.
        subject: Subject,
        /// Which field.
        field: &'static str,
        /// The value read.
        value: f64,
        /// The allowed range.
        expected: &'static str,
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
        reason: String,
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
        reason: String,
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

/// The problems as one message: a count, then one indented line per problem.
pub fn list_problems(problems: &[ScenarioProblem]) -> String {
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

/// An id as messages show it: control characters as `\u{..}` escapes, so a message never
/// carries a raw line break or terminal escape.
struct Printable<'a>(&'a str);

impl fmt::Display for Printable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for c in self.0.chars() {
            if c.is_control() {
                write!(f, "\\u{{{:x}}}", u32::from(c))?;
            } else {
                fmt::Write::write_char(f, c)?;
            }
        }
        Ok(())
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
            Subject::Start { index, id } => {
                write!(f, "start node `{}` (agents[{index}])", Printable(id))
            }
            Subject::End { index, id } => {
                write!(f, "end node `{}` (end_nodes[{index}])", Printable(id))
            }
            Subject::Sensor { index, id } => {
                write!(f, "sensor node `{}` (sensors[{index}])", Printable(id))
            }
            // People count from 1 (the figures label obstacles o1, o2, ...); the JSON path
            // in parentheses stays 0-based.
            Subject::Obstacle { index } => {
                write!(f, "obstacle {} (obstacles[{index}])", index + 1)
            }
        }
    }
}
