//! The facts of a scenario file the verifier relies on and validation would establish,
//! checked by the verifier itself: positive and finite speed, turn rate, radii and base rate,
//! finite centres, angles and clearances, non-negative data, at least one zone, unique ids.

use std::collections::BTreeSet;

use datamule_format::{MAX_SPEED_TOLERANCE, ScenarioFile, Subject};

use crate::violation::Violation;

/// Every fact the verifier relies on that `scenario` breaks, as
/// [`Violation::ScenarioInvalid`]s (empty: the scenario can be verified against).
pub fn scenario_problems(scenario: &ScenarioFile) -> Vec<Violation> {
    let mut problems = Vec::new();
    let mut problem = |part: String, reason: String| {
        problems.push(Violation::ScenarioInvalid { part, reason });
    };
    let robot = &scenario.robot;
    for (field, value) in [
        ("speed", robot.speed),
        ("max_turn_rate", robot.max_turn_rate),
    ] {
        if !is_positive(value) {
            problem(format!("robot {field}"), positive_reason(value));
        }
    }
    if !(robot.d_safe.is_finite() && robot.d_safe >= 0.0) {
        problem(
            "robot d_safe".into(),
            format!("must be finite and not negative, got {}", robot.d_safe),
        );
    }
    // Issue 29: the timing tolerances (the buffer and stay rules divide by `1 − E`).
    for (field, value, below) in [
        (
            "start_delay_tolerance",
            robot.start_delay_tolerance,
            f64::INFINITY,
        ),
        (
            "speed_tolerance",
            robot.speed_tolerance,
            MAX_SPEED_TOLERANCE,
        ),
        (
            "timing_residual",
            robot.timing_residual.unwrap_or(0.0),
            f64::INFINITY,
        ),
    ] {
        if !(value.is_finite() && value >= 0.0 && value < below) {
            let bound = if below.is_finite() {
                format!(" and below {below}")
            } else {
                String::new()
            };
            problem(
                format!("robot {field}"),
                format!("must be finite, not negative{bound}, got {value}"),
            );
        }
    }
    if !is_positive(scenario.rate.base_rate) {
        problem(
            "rate base_rate".into(),
            positive_reason(scenario.rate.base_rate),
        );
    }
    if scenario.rate.zones == 0 {
        problem("rate zones".into(), "must be at least 1, got 0".into());
    }
    let mut ids = BTreeSet::new();
    for (subject, circle) in scenario.circles() {
        let kind = match subject {
            Subject::Start { .. } => "start",
            Subject::End { .. } => "end",
            _ => "sensor",
        };
        let (id, center, radius, angle) = (
            circle.id.as_str(),
            circle.center,
            circle.radius,
            circle.angle,
        );
        if !center.iter().all(|c| c.is_finite()) {
            problem(
                format!("{kind} {id} center"),
                format!("is not finite: {center:?}"),
            );
        }
        if !is_positive(radius) {
            problem(format!("{kind} {id} radius"), positive_reason(radius));
        }
        if !angle.is_finite() {
            problem(
                format!("{kind} {id} angle"),
                format!("is not finite: {angle}"),
            );
        }
        if !ids.insert(id) {
            problem(format!("node id {id}"), "names two nodes".into());
        }
    }
    for sensor in &scenario.sensors {
        if !(sensor.data.is_finite() && sensor.data >= 0.0) {
            problem(
                format!("sensor {} data", sensor.circle.id),
                format!("must be finite and not negative, got {}", sensor.data),
            );
        }
    }
    problems
}

fn is_positive(value: f64) -> bool {
    value.is_finite() && value > 0.0
}

fn positive_reason(value: f64) -> String {
    format!("must be positive and finite, got {value}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario() -> ScenarioFile {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/paper.ron"
        ))
        .expect("the paper scenario");
        ScenarioFile::from_ron_str(&text, "paper.ron").expect("parses")
    }

    #[test]
    fn the_paper_scenario_has_no_problem() {
        assert_eq!(scenario_problems(&scenario()), Vec::new());
    }

    /// A change that breaks one fact.
    type Breakage = fn(&mut ScenarioFile);

    #[test]
    fn each_broken_fact_is_named() {
        let cases: [(Breakage, &str); 7] = [
            (|s| s.robot.speed = 0.0, "robot speed"),
            (|s| s.robot.max_turn_rate = f64::NAN, "robot max_turn_rate"),
            (|s| s.robot.d_safe = -1.0, "robot d_safe"),
            (|s| s.rate.zones = 0, "rate zones"),
            (|s| s.sensors[0].circle.radius = -2.0, "radius"),
            (|s| s.sensors[1].data = f64::INFINITY, "data"),
            (
                |s| s.sensors[1].circle.id = s.sensors[0].circle.id.clone(),
                "names two nodes",
            ),
        ];
        for (break_it, expected) in cases {
            let mut broken = scenario();
            break_it(&mut broken);
            let problems = scenario_problems(&broken);
            assert_eq!(problems.len(), 1, "{problems:?}");
            assert!(
                problems[0].to_string().contains(expected),
                "{}",
                problems[0]
            );
        }
    }
}
