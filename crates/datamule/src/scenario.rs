//! The validated [`Scenario`]: a [`ScenarioFile`] checked value by value and converted into the
//! algorithm crates' domain types (geometry [`DirectedCircle`], transmission [`RateModel`],
//! timing [`NodeMotion`]). Every problem found is reported, each naming where it is (see
//! [`ScenarioProblem`] and [`Subject`]).
//!
//! The file model itself lives in `datamule-format`; units: metres, seconds, radians, bytes.

use std::path::Path;

use datamule_aco_dynamic::{AlternativeSource, SharedHulls, Solver};
use datamule_format::{
    AlternativeChoice, Format, RADIUS_TOLERANCE, RotationSpec, ScenarioError, ScenarioFile,
    ScenarioProblem, SolverChoice, SolverSpec, Subject,
};
use datamule_geometry::{
    Arc, DirectedCircle, Rotation, SafetyHull, Segment, safety_hulls, tangent_directed,
};
use datamule_timing::NodeMotion;
use datamule_transmission::RateModel;
use glam::DVec2;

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
    let circle =
        DirectedCircle::new(DVec2::from_array(center), radius, self::rotation(rotation)).ok()?;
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
                    problems.push(ScenarioProblem::HullConstruction {
                        reason: reason.to_string(),
                    });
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
                reason: reason.to_string(),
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

#[cfg(test)]
mod tests {
    use super::*;
    use datamule_format::{
        DEFAULT_BASE_RATE, DEFAULT_D_SAFE, DEFAULT_NODE_DATA, DEFAULT_SPEED, Preset,
    };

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
