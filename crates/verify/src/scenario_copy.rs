//! The plan's scenario copy against the scenario given: the first part where they differ.
//!
//! A plan file carries the scenario it was made for (`PlanFile::scenario`, as read, defaults
//! filled in). Verified against another scenario file, the two must describe the same problem:
//! the same field, robot, rate model, start nodes, end nodes, sensors and obstacles, value for
//! value. The scenario's `name`, `solver` and `seed` are not compared: they say how to plan,
//! not what a viable plan is (the plan records its own `seed` and `preset`).

use std::fmt::Debug;

use datamule_format::{CircleSpec, EndSpec, ObstacleSpec, ScenarioFile, SensorSpec, StartSpec};

use crate::violation::Violation;

/// The first part where `copy` (the plan's) differs from `given`, in file order: field, robot,
/// rate, start nodes, end nodes, sensors, obstacles (within a list: element by element, then
/// the count). `None` when they agree on all of them.
///
/// Floats are compared exactly: the copy is written with shortest round-trip floats, so a plan
/// made for the scenario reads back bit for bit.
///
/// # Examples
/// ```
/// use datamule_verify::{Violation, scenario_mismatch};
/// let text = r#"(
///     field: (width: 100.0, height: 100.0),
///     agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
///     end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
///     sensors: [(id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw)],
/// )"#;
/// let given = datamule_format::ScenarioFile::from_ron_str(text, "<ron>")?;
/// assert_eq!(scenario_mismatch(&given, &given), None);
/// let mut copy = given.clone();
/// copy.sensors[0].data = 1.0;
/// copy.name = Some("renamed".into()); // not compared
/// assert_eq!(
///     scenario_mismatch(&copy, &given),
///     Some(Violation::ScenarioMismatch {
///         part: "sensor N1 data".into(),
///         reported: "1.0".into(),
///         expected: "500000.0".into(),
///     })
/// );
/// # Ok::<(), datamule_format::ScenarioError>(())
/// ```
pub fn scenario_mismatch(copy: &ScenarioFile, given: &ScenarioFile) -> Option<Violation> {
    let mut diff = Diff::default();
    diff.value("field width", &copy.field.width, &given.field.width);
    diff.value("field height", &copy.field.height, &given.field.height);
    diff.value("robot speed", &copy.robot.speed, &given.robot.speed);
    diff.value(
        "robot max_turn_rate",
        &copy.robot.max_turn_rate,
        &given.robot.max_turn_rate,
    );
    diff.value("robot d_safe", &copy.robot.d_safe, &given.robot.d_safe);
    // Issue 29: the timing errors a plan must survive are part of the problem.
    diff.value(
        "robot start_delay_tolerance",
        &copy.robot.start_delay_tolerance,
        &given.robot.start_delay_tolerance,
    );
    diff.value(
        "robot speed_tolerance",
        &copy.robot.speed_tolerance,
        &given.robot.speed_tolerance,
    );
    diff.value(
        "robot timing_residual",
        &copy.robot.timing_residual,
        &given.robot.timing_residual,
    );
    diff.value(
        "rate base_rate",
        &copy.rate.base_rate,
        &given.rate.base_rate,
    );
    diff.value("rate zones", &copy.rate.zones, &given.rate.zones);
    diff.list("start node", &copy.agents, &given.agents);
    diff.list("end node", &copy.end_nodes, &given.end_nodes);
    diff.list("sensor", &copy.sensors, &given.sensors);
    diff.list("obstacle", &copy.obstacles, &given.obstacles);
    diff.found
}

/// Collects the first difference.
#[derive(Default)]
struct Diff {
    found: Option<Violation>,
}

impl Diff {
    /// Records `part` if nothing differed before and `copy != given`.
    fn value<T: PartialEq + Debug + ?Sized>(&mut self, part: &str, copy: &T, given: &T) {
        if self.found.is_none() && copy != given {
            self.found = Some(Violation::ScenarioMismatch {
                part: part.to_string(),
                reported: format!("{copy:?}"),
                expected: format!("{given:?}"),
            });
        }
    }

    /// Element by element (named after the given element), then the count (`{kind}s count`).
    fn list<T: Element>(&mut self, kind: &str, copy: &[T], given: &[T]) {
        for (index, (mine, theirs)) in copy.iter().zip(given).enumerate() {
            if self.found.is_some() {
                return;
            }
            mine.compare(self, &format!("{kind} {}", theirs.name(index)), theirs);
        }
        self.value(&format!("{kind}s count"), &copy.len(), &given.len());
    }
}

/// An element of a scenario list, compared field by field.
trait Element {
    /// How it is named in messages: its id for nodes, its number for obstacles (counted from 1,
    /// as the figures label them).
    fn name(&self, index: usize) -> String;
    /// Records the first field where `self` (the copy's) differs from `given`.
    fn compare(&self, diff: &mut Diff, name: &str, given: &Self);
}

impl Element for StartSpec {
    fn name(&self, _: usize) -> String {
        self.circle.id.clone()
    }

    fn compare(&self, diff: &mut Diff, name: &str, given: &Self) {
        compare_circle(diff, name, "start_angle", &self.circle, &given.circle);
        let reduce = datamule_format::scenario::reduce_angle;
        diff.value(
            &format!("{name} initial_angle"),
            &reduce(self.node_angle()),
            &reduce(given.node_angle()),
        );
        diff.value(&format!("{name} data"), &self.data, &given.data);
    }
}

impl Element for EndSpec {
    fn name(&self, _: usize) -> String {
        self.circle.id.clone()
    }

    fn compare(&self, diff: &mut Diff, name: &str, given: &Self) {
        compare_circle(diff, name, "initial_angle", &self.circle, &given.circle);
    }
}

impl Element for SensorSpec {
    fn name(&self, _: usize) -> String {
        self.circle.id.clone()
    }

    fn compare(&self, diff: &mut Diff, name: &str, given: &Self) {
        compare_circle(diff, name, "initial_angle", &self.circle, &given.circle);
        diff.value(&format!("{name} data"), &self.data, &given.data);
        diff.value(&format!("{name} priority"), &self.priority, &given.priority);
    }
}

/// A node's circle field by field; `angle` is how the file names its angle. Angles are compared
/// reduced to `[0, 2π)` ([`datamule_format::scenario::reduce_angle`], as parsing reduces them), so
/// a copy written by another tool with `-π/2` matches a scenario file read as `3π/2`.
fn compare_circle(diff: &mut Diff, name: &str, angle: &str, copy: &CircleSpec, given: &CircleSpec) {
    diff.value(&format!("{name} id"), &copy.id, &given.id);
    diff.value(&format!("{name} center"), &copy.center, &given.center);
    diff.value(&format!("{name} radius"), &copy.radius, &given.radius);
    diff.value(&format!("{name} rotation"), &copy.rotation, &given.rotation);
    let reduce = datamule_format::scenario::reduce_angle;
    diff.value(
        &format!("{name} {angle}"),
        &reduce(copy.angle),
        &reduce(given.angle),
    );
}

impl Element for ObstacleSpec {
    fn name(&self, index: usize) -> String {
        (index + 1).to_string()
    }

    fn compare(&self, diff: &mut Diff, name: &str, given: &Self) {
        diff.value(&format!("{name} vertices"), &self.vertices, &given.vertices);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use datamule_format::RotationSpec;

    const TEXT: &str = r#"(
        name: Some("copy test"),
        field: (width: 100.0, height: 80.0),
        agents: [
            (id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw, start_angle: 0.5),
            (id: "S2", center: (10.0, 70.0), radius: 4.0, rotation: cw),
        ],
        end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
        sensors: [
            (id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw, data: 1000.0),
            (id: "N2", center: (70.0, 30.0), radius: 6.0, rotation: ccw, priority: 2),
        ],
        obstacles: [(vertices: [(30.0, 30.0), (35.0, 30.0), (32.0, 36.0)])],
        seed: 7,
    )"#;

    fn given() -> ScenarioFile {
        ScenarioFile::from_ron_str(TEXT, "<test>").expect("valid RON")
    }

    fn part(copy: &ScenarioFile) -> Option<String> {
        match scenario_mismatch(copy, &given()) {
            Some(Violation::ScenarioMismatch { part, .. }) => Some(part),
            Some(other) => panic!("unexpected violation {other}"),
            None => None,
        }
    }

    #[test]
    fn equal_copies_agree_also_through_json() {
        assert_eq!(part(&given()), None);
        // The plan file stores the copy as JSON: it reads back bit for bit.
        let json = given().to_json_string();
        let reread = ScenarioFile::from_json_str(&json, "<json>").expect("own JSON parses");
        assert_eq!(part(&reread), None);
    }

    #[test]
    fn how_to_plan_is_not_compared() {
        let mut copy = given();
        copy.name = None;
        copy.seed = 99;
        copy.solver.preset = datamule_format::Preset::Improved;
        copy.solver.dynamic.cycles = Some(3);
        assert_eq!(part(&copy), None);
    }

    #[test]
    fn the_first_differing_part_is_named() {
        type Edit = fn(&mut ScenarioFile);
        let cases: Vec<(Edit, &str)> = vec![
            (|s| s.field.height = 81.0, "field height"),
            (|s| s.robot.speed = 5.0, "robot speed"),
            (|s| s.robot.d_safe = 2.0, "robot d_safe"),
            (
                |s| s.robot.start_delay_tolerance = 1.0,
                "robot start_delay_tolerance",
            ),
            (|s| s.robot.speed_tolerance = 0.01, "robot speed_tolerance"),
            (
                |s| s.robot.timing_residual = Some(0.1),
                "robot timing_residual",
            ),
            (|s| s.rate.zones = 6, "rate zones"),
            (
                |s| s.agents[1].circle.rotation = RotationSpec::CounterClockwise,
                "start node S2 rotation",
            ),
            (
                |s| s.agents[0].circle.angle = 0.0,
                "start node S1 start_angle",
            ),
            (|s| s.agents[0].data = 5.0, "start node S1 data"),
            (
                |s| s.agents[1].initial_angle = Some(1.0),
                "start node S2 initial_angle",
            ),
            (
                |s| {
                    s.agents.pop();
                },
                "start nodes count",
            ),
            (
                |s| s.end_nodes[0].circle.angle = 1.0,
                "end node E1 initial_angle",
            ),
            (|s| s.end_nodes[0].circle.id = "E9".into(), "end node E1 id"),
            (|s| s.sensors[0].data = 1001.0, "sensor N1 data"),
            (|s| s.sensors[1].priority = 1, "sensor N2 priority"),
            (|s| s.sensors[1].circle.center[0] = 70.5, "sensor N2 center"),
            (|s| s.sensors.swap(0, 1), "sensor N1 id"),
            (
                |s| s.obstacles[0].vertices[2][1] = 37.0,
                "obstacle 1 vertices",
            ),
            (|s| s.obstacles.clear(), "obstacles count"),
            // Two differences: the earlier part in file order is named.
            (
                |s| {
                    s.sensors[0].data = 1.0;
                    s.robot.max_turn_rate = 0.5;
                },
                "robot max_turn_rate",
            ),
        ];
        for (edit, expected) in cases {
            let mut copy = given();
            edit(&mut copy);
            assert_eq!(part(&copy).as_deref(), Some(expected));
        }
    }

    #[test]
    fn values_are_quoted_from_both_sides() {
        let mut copy = given();
        copy.sensors.push(copy.sensors[0].clone());
        let violation = scenario_mismatch(&copy, &given()).expect("differs");
        assert_eq!(
            violation,
            Violation::ScenarioMismatch {
                part: "sensors count".into(),
                reported: "3".into(),
                expected: "2".into(),
            }
        );
        assert_eq!(
            violation.to_string(),
            "plan: its scenario copy differs at sensors count: `3` in the plan, `2` given"
        );
    }
}
