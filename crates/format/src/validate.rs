//! Field-level validation of a [`ScenarioFile`]: every check that needs no geometry.
//!
//! Numbers finite, positive or non-negative; zones and priorities at least 1; ids present and
//! unique; counts of agents, end nodes and sensors; radii in `[Rmin, 2 Rmin]` (Assumption 1);
//! circles inside the field; obstacles non-empty and near the field; solver overrides in range.
//! The planner (`datamule`) adds the geometric checks (safety hulls, tangents) on top, looking
//! only at the circles and obstacles that pass these ([`ScenarioFile::sound_circles`],
//! [`ScenarioFile::sound_obstacles`]).

use crate::node::CircleSpec;
use crate::problem::{ScenarioProblem, Subject};
use crate::scenario::{
    FieldSpec, ObstacleSpec, RADIUS_TOLERANCE, RobotSpec, ScenarioFile, SolverSpec,
};
use crate::timing::MAX_SPEED_TOLERANCE;

impl ScenarioFile {
    /// Every field-level problem, in file order: field, robot, rate, counts, ids, the nodes
    /// (start, end, sensor), the obstacles, and last the solver section.
    ///
    /// # Examples
    /// ```
    /// use datamule_format::{Format, ScenarioFile, ScenarioProblem};
    /// let text = r#"(
    ///     field: (width: 100.0, height: 100.0),
    ///     agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
    ///     end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
    ///     sensors: [(id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw, priority: 0)],
    /// )"#;
    /// let model = ScenarioFile::parse(text, Format::Ron, "example.ron")?;
    /// let problems = model.field_problems();
    /// assert!(matches!(problems[..], [ScenarioProblem::ZeroPriority { .. }]));
    /// # Ok::<(), datamule_format::ScenarioError>(())
    /// ```
    pub fn field_problems(&self) -> Vec<ScenarioProblem> {
        let mut problems = Vec::new();
        let checks = &mut Checks {
            problems: &mut problems,
        };
        checks.sections(self);
        checks.counts(self);
        checks.ids(self);
        checks.printable(self);
        checks.nodes(self);
        checks.obstacles(self);
        checks.solver(&self.solver);
        problems
    }

    /// The node circles whose centre and radius pass every field-level check (finite, radius
    /// positive and in `[Rmin, 2 Rmin]` when `Rmin` is known, inside the field when the field
    /// is valid), in [`ScenarioFile::circles`] order. Their angles are not looked at.
    pub fn sound_circles(&self) -> impl Iterator<Item = (Subject, &CircleSpec)> {
        let field = sound_field(&self.field);
        let r_min = self.robot.r_min();
        self.circles().filter(move |(subject, circle)| {
            let mut problems = Vec::new();
            Checks {
                problems: &mut problems,
            }
            .circle(subject, circle, r_min, field);
            problems.is_empty()
        })
    }

    /// The obstacles with at least one vertex, every vertex finite and none far outside the
    /// field (when the field is valid), with their index in `obstacles`.
    pub fn sound_obstacles(&self) -> impl Iterator<Item = (usize, &ObstacleSpec)> {
        let field = sound_field(&self.field);
        self.obstacles
            .iter()
            .enumerate()
            .filter(move |(index, obstacle)| {
                let mut problems = Vec::new();
                Checks {
                    problems: &mut problems,
                }
                .obstacle(*index, obstacle, field);
                problems.is_empty()
            })
    }
}

impl RobotSpec {
    /// The minimum turning radius `Rmin = v / u_M` (Eq. 2), metres, when the speed and the
    /// turn rate are both finite and positive.
    pub fn r_min(&self) -> Option<f64> {
        let valid = |value: f64| value.is_finite() && value > 0.0;
        (valid(self.speed) && valid(self.max_turn_rate)).then(|| self.speed / self.max_turn_rate)
    }

    /// The safety distance `d_safe`, metres, when it is finite and not negative.
    pub fn safe_distance(&self) -> Option<f64> {
        (self.d_safe.is_finite() && self.d_safe >= 0.0).then_some(self.d_safe)
    }
}

/// The field when both extents are finite and positive.
fn sound_field(field: &FieldSpec) -> Option<FieldSpec> {
    let valid = |value: f64| value.is_finite() && value > 0.0;
    (valid(field.width) && valid(field.height)).then_some(*field)
}

/// How a node kind names its angle in the file.
fn angle_field(subject: &Subject) -> &'static str {
    match subject {
        Subject::Start { .. } => "start_angle",
        _ => "initial_angle",
    }
}

/// The problem list being filled.
struct Checks<'a> {
    problems: &'a mut Vec<ScenarioProblem>,
}

impl Checks<'_> {
    /// The field, robot and rate sections.
    fn sections(&mut self, model: &ScenarioFile) {
        self.positive(&Subject::Field, "width", model.field.width);
        self.positive(&Subject::Field, "height", model.field.height);
        self.positive(&Subject::Robot, "speed", model.robot.speed);
        self.positive(&Subject::Robot, "max_turn_rate", model.robot.max_turn_rate);
        self.non_negative(&Subject::Robot, "d_safe", model.robot.d_safe);
        self.non_negative(
            &Subject::Robot,
            "min_separation",
            model.robot.min_separation,
        );
        self.non_negative(
            &Subject::Robot,
            "start_delay_tolerance",
            model.robot.start_delay_tolerance,
        );
        if self.non_negative(
            &Subject::Robot,
            "speed_tolerance",
            model.robot.speed_tolerance,
        ) && model.robot.speed_tolerance >= MAX_SPEED_TOLERANCE
        {
            self.problems.push(ScenarioProblem::OutOfRange {
                subject: Subject::Robot,
                field: "speed_tolerance",
                value: model.robot.speed_tolerance,
                expected: "a fraction below 0.5 (0.01 is 1 %)",
            });
        }
        if let Some(residual) = model.robot.timing_residual {
            self.non_negative(&Subject::Robot, "timing_residual", residual);
        }
        self.positive(&Subject::Rate, "base_rate", model.rate.base_rate);
        if model.rate.zones == 0 {
            self.problems.push(ScenarioProblem::NoZones {
                subject: Subject::Rate,
            });
        }
    }

    /// At least one agent and one end node, no more agents than sensor nodes.
    fn counts(&mut self, model: &ScenarioFile) {
        if model.agents.is_empty() {
            self.problems.push(ScenarioProblem::NoAgents);
        }
        if model.end_nodes.is_empty() {
            self.problems.push(ScenarioProblem::NoEndNodes);
        }
        if model.agents.len() > model.sensors.len() {
            self.problems.push(ScenarioProblem::TooManyAgents {
                agents: model.agents.len(),
                sensors: model.sensors.len(),
            });
        }
    }

    /// Ids: empty and duplicates, in file order (starts, ends, sensors); a duplicate names the
    /// id's first node. A hash map of first occurrences keeps this linear in the node count.
    fn ids(&mut self, model: &ScenarioFile) {
        let mut first_of: std::collections::HashMap<&str, Subject> =
            std::collections::HashMap::new();
        for (subject, circle) in model.circles() {
            if circle.id.is_empty() {
                self.problems.push(ScenarioProblem::EmptyId { subject });
                continue;
            }
            match first_of.entry(circle.id.as_str()) {
                std::collections::hash_map::Entry::Occupied(first) => {
                    self.problems.push(ScenarioProblem::DuplicateId {
                        id: circle.id.clone(),
                        first: first.get().clone(),
                        second: subject,
                    });
                }
                std::collections::hash_map::Entry::Vacant(slot) => {
                    slot.insert(subject);
                }
            }
        }
    }

    /// Ids and the name: no control characters (outputs are XML, HTML, CSV and terminal text).
    fn printable(&mut self, model: &ScenarioFile) {
        let first_control = |text: &str| text.chars().find(|c| c.is_control());
        if let Some(character) = model.name.as_deref().and_then(first_control) {
            self.problems.push(ScenarioProblem::ControlCharacter {
                subject: Subject::Scenario,
                field: "name",
                character,
            });
        }
        for (subject, circle) in model.circles() {
            if let Some(character) = first_control(&circle.id) {
                self.problems.push(ScenarioProblem::ControlCharacter {
                    subject,
                    field: "id",
                    character,
                });
            }
        }
    }

    /// Every node: its circle, its angle, a start node's node angle and data, and a sensor
    /// node's data and priority.
    fn nodes(&mut self, model: &ScenarioFile) {
        let field = sound_field(&model.field);
        let r_min = model.robot.r_min();
        for (subject, circle) in model.circles() {
            self.circle(&subject, circle, r_min, field);
            self.finite(&subject, angle_field(&subject), circle.angle);
            if let Subject::Start { index, .. } = subject
                && let Some(start) = model.agents.get(index)
            {
                if let Some(angle) = start.initial_angle {
                    self.finite(&subject, "initial_angle", angle);
                }
                self.non_negative(&subject, "data", start.data);
            }
            if let Subject::Sensor { index, .. } = subject
                && let Some(sensor) = model.sensors.get(index)
            {
                self.non_negative(&subject, "data", sensor.data);
                if sensor.priority == 0 {
                    self.problems
                        .push(ScenarioProblem::ZeroPriority { subject });
                }
            }
        }
    }

    /// A node circle: centre and radius finite, radius positive, Assumption 1 (when `Rmin` is
    /// known), inside the field (when the field is valid).
    fn circle(
        &mut self,
        subject: &Subject,
        circle: &CircleSpec,
        r_min: Option<f64>,
        field: Option<FieldSpec>,
    ) {
        let [x, y] = circle.center;
        let x_ok = self.finite(subject, "center x", x);
        let y_ok = self.finite(subject, "center y", y);
        let radius_ok = self.positive(subject, "radius", circle.radius);
        if !(x_ok && y_ok && radius_ok) {
            return;
        }
        let radius = circle.radius;
        if let Some(r_min) = r_min {
            let slack = RADIUS_TOLERANCE * r_min;
            if radius < r_min - slack || radius > 2.0 * r_min + slack {
                self.problems.push(ScenarioProblem::RadiusOutOfRange {
                    subject: subject.clone(),
                    radius,
                    r_min,
                });
            }
        }
        if let Some(field) = field {
            let inside = x - radius >= 0.0
                && x + radius <= field.width
                && y - radius >= 0.0
                && y + radius <= field.height;
            if !inside {
                self.problems.push(ScenarioProblem::OutsideField {
                    subject: subject.clone(),
                    center: circle.center,
                    radius,
                });
            }
        }
    }

    fn obstacles(&mut self, model: &ScenarioFile) {
        let field = sound_field(&model.field);
        for (index, obstacle) in model.obstacles.iter().enumerate() {
            self.obstacle(index, obstacle, field);
        }
    }

    /// An obstacle: at least one vertex, each finite and (with a valid field) not more than one
    /// field size outside it (walls may reach past the border, but not by that much).
    fn obstacle(&mut self, index: usize, obstacle: &ObstacleSpec, field: Option<FieldSpec>) {
        let subject = Subject::Obstacle { index };
        if obstacle.vertices.is_empty() {
            self.problems
                .push(ScenarioProblem::EmptyObstacle { subject });
            return;
        }
        for vertex in &obstacle.vertices {
            let finite_x = self.finite(&subject, "vertex x", vertex[0]);
            let finite_y = self.finite(&subject, "vertex y", vertex[1]);
            if let (Some(field), true) = (field, finite_x && finite_y) {
                let far = vertex[0] < -field.width
                    || vertex[0] > 2.0 * field.width
                    || vertex[1] < -field.height
                    || vertex[1] > 2.0 * field.height;
                if far {
                    self.problems.push(ScenarioProblem::VertexFarOutside {
                        subject: subject.clone(),
                        vertex: *vertex,
                    });
                }
            }
        }
    }

    /// The solver overrides, each against its range.
    fn solver(&mut self, solver: &SolverSpec) {
        let count = |value: Option<usize>| value.map(|v| v as f64);
        let at_least_one: fn(f64) -> bool = |v| v >= 1.0;
        let exponent: fn(f64) -> bool = |v| v.is_finite() && v >= 0.0;
        let unit: fn(f64) -> bool = |v| (0.0..=1.0).contains(&v);
        let fraction: fn(f64) -> bool = |v| v > 0.0 && v <= 1.0;
        let c = &solver.cluster;
        let d = &solver.dynamic;
        let ranges = [
            ("cluster.cycles", count(c.cycles), at_least_one, ">= 1"),
            ("cluster.teams", count(c.teams), at_least_one, ">= 1"),
            ("cluster.alpha", c.alpha, exponent, "finite, >= 0"),
            ("cluster.beta", c.beta, exponent, "finite, >= 0"),
            ("cluster.rho", c.rho, unit, "[0, 1]"),
            ("cluster.q0", c.q0, unit, "[0, 1]"),
            (
                "cluster.priority_exponent",
                c.priority_exponent,
                exponent,
                "finite, >= 0",
            ),
            (
                "cluster.candidate_fraction",
                c.candidate_fraction,
                fraction,
                "(0, 1]",
            ),
            ("dynamic.cycles", count(d.cycles), at_least_one, ">= 1"),
            ("dynamic.ants", count(d.ants), at_least_one, ">= 1"),
            ("dynamic.alpha", d.alpha, exponent, "finite, >= 0"),
            ("dynamic.beta", d.beta, exponent, "finite, >= 0"),
            ("dynamic.q0", d.q0, unit, "[0, 1]"),
            (
                "dynamic.max_alternatives",
                count(d.max_alternatives),
                at_least_one,
                ">= 1",
            ),
            (
                "dynamic.max_stays",
                d.max_stays.map(|v| v as f64),
                at_least_one,
                ">= 1",
            ),
            (
                "effort",
                solver.effort.map(f64::from),
                |v| (1.0..=1000.0).contains(&v),
                "1 to 1000",
            ),
        ];
        for (field, value, ok, expected) in ranges {
            if let Some(value) = value
                && !ok(value)
            {
                self.problems.push(ScenarioProblem::SolverOutOfRange {
                    subject: Subject::Solver,
                    field,
                    value,
                    expected,
                });
            }
        }
    }

    /// Pushes a problem unless `value` is finite; returns whether it is.
    fn finite(&mut self, subject: &Subject, field: &'static str, value: f64) -> bool {
        if !value.is_finite() {
            self.problems.push(ScenarioProblem::NotFinite {
                subject: subject.clone(),
                field,
                value,
            });
        }
        value.is_finite()
    }

    /// Pushes a problem unless `value` is finite and positive; returns whether it is.
    fn positive(&mut self, subject: &Subject, field: &'static str, value: f64) -> bool {
        if !self.finite(subject, field, value) {
            return false;
        }
        if value <= 0.0 {
            self.problems.push(ScenarioProblem::NotPositive {
                subject: subject.clone(),
                field,
                value,
            });
        }
        value > 0.0
    }

    /// Pushes a problem unless `value` is finite and not negative; returns whether it is.
    fn non_negative(&mut self, subject: &Subject, field: &'static str, value: f64) -> bool {
        if !self.finite(subject, field, value) {
            return false;
        }
        if value < 0.0 {
            self.problems.push(ScenarioProblem::Negative {
                subject: subject.clone(),
                field,
                value,
            });
        }
        value >= 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::tests::SMALL;

    fn problems_of(text: &str) -> Vec<ScenarioProblem> {
        ScenarioFile::from_ron_str(text, "<ron>")
            .expect("parses")
            .field_problems()
    }

    fn invalid(text: &str) -> Vec<ScenarioProblem> {
        let problems = problems_of(text);
        assert!(!problems.is_empty(), "expected problems");
        problems
    }

    #[test]
    fn small_scenario_has_no_field_problems() {
        assert_eq!(problems_of(SMALL), vec![]);
    }

    #[test]
    fn rejects_obstacle_vertex_far_outside_the_field() {
        let text = SMALL.replace("(25.0, 80.0)", "(25.0, 3.0e36)");
        let problems = invalid(&text);
        assert_eq!(problems.len(), 1, "{problems:?}");
        let message = problems[0].to_string();
        assert!(message.contains("obstacle 1 (obstacles[0])"), "{message}");
        assert!(message.contains("outside the field"), "{message}");
        // A vertex just past the border is allowed (walls may reach beyond the field).
        assert!(problems_of(&SMALL.replace("(25.0, 80.0)", "(25.0, 120.0)")).is_empty());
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
    fn bad_start_data_and_node_angle_name_the_start_node() {
        let start = "(id: \"S1\", center: (10.0, 10.0), radius: 4.0, rotation: ccw)";
        for (written, field) in [
            ("data: -1.0", "data"),
            ("data: inf", "data"),
            ("initial_angle: NaN", "initial_angle"),
        ] {
            let with = start.replace("ccw)", &format!("ccw, {written})"));
            let problems = invalid(&SMALL.replace(start, &with));
            assert_eq!(problems.len(), 1, "{written}: {problems:?}");
            let message = problems[0].to_string();
            assert!(
                message.contains("start node `S1`") && message.contains(field),
                "{message}"
            );
        }
        let fine = start.replace("ccw)", "ccw, data: 10.0, initial_angle: -1.0)");
        let model =
            ScenarioFile::from_ron_str(&SMALL.replace(start, &fine), "<ron>").expect("parses");
        assert_eq!(model.field_problems(), vec![]);
        assert_eq!(
            model.agents[0].initial_angle,
            Some(std::f64::consts::TAU - 1.0)
        );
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
    fn timing_tolerances_are_range_checked() {
        let robot = |fields: &str| {
            SMALL.replace(
                "field: (width: 100.0, height: 100.0),",
                &format!("field: (width: 100.0, height: 100.0), robot: ({fields}),"),
            )
        };
        let text = robot("start_delay_tolerance: 1.0, speed_tolerance: 0.01");
        assert_eq!(problems_of(&text), Vec::new());
        let problems = invalid(&robot(
            "start_delay_tolerance: -1.0, speed_tolerance: 0.5, timing_residual: Some(-0.1)",
        ));
        let fields: Vec<&str> = problems
            .iter()
            .map(|problem| match problem {
                ScenarioProblem::Negative { field, .. }
                | ScenarioProblem::OutOfRange { field, .. } => *field,
                other => panic!("unexpected {other:?}"),
            })
            .collect();
        assert_eq!(
            fields,
            [
                "start_delay_tolerance",
                "speed_tolerance",
                "timing_residual"
            ]
        );
    }

    #[test]
    fn solver_overrides_are_range_checked() {
        let text = SMALL.replace(
            "cluster: (cycles: 10)",
            "cluster: (cycles: 0, rho: 1.5, priority_exponent: Some(-2.0)), dynamic: (q0: -0.1), effort: Some(0)",
        );
        let problems = invalid(&text);
        let fields: Vec<&str> = problems
            .iter()
            .map(|p| match p {
                ScenarioProblem::SolverOutOfRange { field, .. } => *field,
                _ => "other",
            })
            .collect();
        assert_eq!(
            fields,
            vec![
                "cluster.cycles",
                "cluster.rho",
                "cluster.priority_exponent",
                "dynamic.q0",
                "effort"
            ]
        );
        // The largest effort is allowed, one more is not.
        let at = |effort: u32| {
            SMALL.replace(
                "cluster: (cycles: 10)",
                &format!("cluster: (cycles: 10), effort: Some({effort})"),
            )
        };
        assert_eq!(problems_of(&at(1000)), vec![]);
        assert_eq!(invalid(&at(1001)).len(), 1);
    }

    #[test]
    fn sound_circles_and_obstacles_skip_the_faulty_ones() {
        let text = SMALL
            .replace("radius: 8.0", "radius: 9.0")
            .replace("(25.0, 80.0)", "(25.0, 3.0e36)");
        let model = ScenarioFile::from_ron_str(&text, "<ron>").expect("parses");
        let ids: Vec<&str> = model.sound_circles().map(|(_, c)| c.id.as_str()).collect();
        assert_eq!(ids, vec!["S1", "E1", "N1"]);
        assert_eq!(model.sound_obstacles().count(), 0);
        assert_eq!(model.robot.r_min(), Some(4.0));
    }
}
