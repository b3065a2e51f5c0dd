//! Conversion of a validated [`ScenarioFile`] into the algorithm crates' domain types: geometry
//! [`DirectedCircle`](datamule_geometry::DirectedCircle), timing [`NodeMotion`](datamule_timing::NodeMotion), transmission [`RateModel`](datamule_transmission::RateModel) and the shared safety
//! hulls ([`SharedHulls`]) of the planners.

use datamule_aco_dynamic::{AlternativeSource, SharedHulls, Solver};
use datamule_format::{
    AlternativeChoice, CircleSpec, RotationSpec, ScenarioFile, SolverChoice, StartSpec,
};
use datamule_geometry::{DirectedCircle, Rotation, SafetyHull};
use datamule_timing::NodeMotion;
use datamule_transmission::RateModel;
use glam::DVec2;

/// The validated field size, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Extent along `x`, metres.
    pub width: f64,
    /// Extent along `y`, metres.
    pub height: f64,
    /// Whether no path may leave `[0, width] × [0, height]`.
    pub boundary: bool,
}

impl Field {
    /// The rectangle paths must stay in, `None` when the boundary is switched off.
    pub fn boundary_rect(&self) -> Option<datamule_geometry::Rect> {
        self.boundary
            .then(|| datamule_geometry::Rect::new(DVec2::ZERO, DVec2::new(self.width, self.height)))
    }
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
    /// The least distance between two robots at any instant, metres (0: not checked).
    pub min_separation: f64,
    /// What a robot does after its upload.
    pub after_upload: datamule_team::AfterUpload,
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
    /// The start node's polar angle at time 0, radians (it moves on the circle like the
    /// robot; by default it starts beside it, at `start_angle`).
    pub node_angle: f64,
    /// Data stored at the start node, bytes (0: nothing to read).
    pub data: f64,
    /// Data the robot already carries when it starts, bytes: 0 in a scenario read from a file,
    /// what was read before the replan time in a replan's continuation ([`crate::replan`]).
    pub carried: f64,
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

impl Robot {
    /// The minimum turning radius `Rmin = v / u_M` (Eq. 2), metres.
    pub fn r_min(&self) -> f64 {
        self.speed / self.max_turn_rate
    }
}

/// The geometry crate's rotation for a rotation as written.
pub fn rotation(spec: RotationSpec) -> Rotation {
    match spec {
        RotationSpec::CounterClockwise => Rotation::CounterClockwise,
        RotationSpec::Clockwise => Rotation::Clockwise,
    }
}

/// The rotation as written for the geometry crate's rotation.
pub fn rotation_spec(rotation: Rotation) -> RotationSpec {
    match rotation {
        Rotation::CounterClockwise => RotationSpec::CounterClockwise,
        Rotation::Clockwise => RotationSpec::Clockwise,
    }
}

/// The planner's search for a search as written.
pub fn solver(choice: SolverChoice) -> Solver {
    match choice {
        SolverChoice::Auto => Solver::Auto,
        SolverChoice::Aco => Solver::Aco,
        SolverChoice::Exact => Solver::Exact,
    }
}

/// The planner's alternative source for a source as written.
pub fn alternative_source(choice: AlternativeChoice) -> AlternativeSource {
    match choice {
        AlternativeChoice::Tree => AlternativeSource::Tree,
        AlternativeChoice::Visibility => AlternativeSource::Visibility,
        AlternativeChoice::Both => AlternativeSource::Both,
    }
}

/// The directed circle of a node circle as written, `None` when the geometry crate rejects it.
pub(super) fn directed_circle(circle: &CircleSpec) -> Option<DirectedCircle> {
    DirectedCircle::new(
        DVec2::from_array(circle.center),
        circle.radius,
        rotation(circle.rotation),
    )
    .ok()
}

/// The domain types of a scenario, before they are put together.
pub(super) struct Parts {
    pub(super) field: Field,
    pub(super) robot: Robot,
    pub(super) rate: RateModel,
    pub(super) starts: Vec<StartNode>,
    pub(super) end_nodes: Vec<EndNode>,
    pub(super) sensors: Vec<SensorNode>,
    pub(super) obstacles: Vec<Obstacle>,
    pub(super) hulls: SharedHulls,
}

/// Converts a model that passed validation, with its safety `hulls`, into domain types.
///
/// `None` when the rate model cannot be built. A node whose circle or motion the algorithm
/// crates reject is left out (validation rules both out).
pub(super) fn build(model: &ScenarioFile, hulls: Vec<SafetyHull>) -> Option<Parts> {
    let robot = Robot {
        speed: model.robot.speed,
        max_turn_rate: model.robot.max_turn_rate,
        d_safe: model.robot.d_safe,
        min_separation: model.robot.min_separation,
        after_upload: match model.robot.after_upload {
            datamule_format::AfterUpload::Dock => datamule_team::AfterUpload::Dock,
            datamule_format::AfterUpload::Circle => datamule_team::AfterUpload::Circle,
        },
    };
    let speed = robot.speed;
    let rate = RateModel::new(model.rate.base_rate, robot.r_min())
        .and_then(|rate| rate.with_zones(model.rate.zones))
        .ok()?;
    let starts = model.agents.iter().filter_map(|start| {
        Some(StartNode {
            id: start.circle.id.clone(),
            circle: directed_circle(&start.circle)?,
            start_angle: start.circle.angle,
            node_angle: start.node_angle(),
            data: start.data,
            carried: 0.0,
        })
    });
    let end_nodes = model.end_nodes.iter().filter_map(|end| {
        Some(EndNode {
            id: end.circle.id.clone(),
            motion: motion(&end.circle, speed)?,
        })
    });
    let sensors = model.sensors.iter().filter_map(|sensor| {
        Some(SensorNode {
            id: sensor.circle.id.clone(),
            motion: motion(&sensor.circle, speed)?,
            data: sensor.data,
            priority: sensor.priority,
        })
    });
    let obstacles = model.obstacles.iter().map(|obstacle| Obstacle {
        vertices: obstacle
            .vertices
            .iter()
            .map(|v| DVec2::from_array(*v))
            .collect(),
    });
    Some(Parts {
        field: Field {
            width: model.field.width,
            height: model.field.height,
            boundary: model.field.boundary,
        },
        robot,
        rate,
        starts: starts.collect(),
        end_nodes: end_nodes.collect(),
        sensors: sensors.collect(),
        obstacles: obstacles.collect(),
        hulls: SharedHulls::new(hulls),
    })
}

/// The constant robot-node distance on a start circle (the chord between the robot's start
/// angle and the node's angle; both move at `speed`), `None` for numbers the timing rejects.
pub(super) fn start_distance(start: &StartSpec, circle: DirectedCircle, speed: f64) -> Option<f64> {
    NodeMotion::new(circle, start.node_angle(), speed)
        .and_then(|node| node.phase_distance(start.circle.angle, 0.0))
        .ok()
}

/// A node moving on its circle at the robots' speed, from its angle at time 0.
fn motion(circle: &CircleSpec, speed: f64) -> Option<NodeMotion> {
    NodeMotion::new(directed_circle(circle)?, circle.angle, speed).ok()
}
