//! The 10,000-node case, generated here rather than committed: it must parse, validate, plan
//! (with a few solver cycles) and verify within the corpus bound, or refuse with a clear
//! message — never hang.

use datamule::format::{
    CircleSpec, ClusterOverrides, DynamicOverrides, EndSpec, FieldSpec, RateSpec, RobotSpec,
    RotationSpec, ScenarioFile, SensorSpec, SolverSpec, StartSpec,
};
use datamule::{PlanOptions, Preset, Scenario, plan};
use datamule_verify::verify_plan;

use super::corpus::bounded;

/// Sensor nodes in the large case.
pub const LARGE_NODES: usize = 10_000;

/// `n` sensors on a 100-column grid of 20 m cells (radii 4-8 m, so neighbours never overlap),
/// two start nodes and one end node in a column of their own, a few solver cycles.
pub fn grid_scenario(n: usize) -> ScenarioFile {
    let columns = 100;
    let rows = n.div_ceil(columns);
    let width = columns as f64 * 20.0 + 100.0;
    let height = (rows as f64 * 20.0).max(200.0);
    let sensors = (0..n)
        .map(|i| SensorSpec {
            circle: CircleSpec {
                id: format!("N{}", i + 1),
                center: [
                    (i % columns) as f64 * 20.0 + 10.0,
                    (i / columns) as f64 * 20.0 + 10.0,
                ],
                radius: 4.0 + (i % 5) as f64,
                rotation: if i % 3 == 0 {
                    RotationSpec::CounterClockwise
                } else {
                    RotationSpec::Clockwise
                },
                angle: (i as f64 * 0.37) % std::f64::consts::TAU,
            },
            data: 500_000.0,
            priority: 1 + (i % 3) as u32,
        })
        .collect();
    let side = |y: f64, id: &str, rotation| StartSpec {
        circle: CircleSpec {
            id: id.to_string(),
            center: [width - 50.0, y],
            radius: 4.0,
            rotation,
            angle: 0.0,
        },
        data: 0.0,
        initial_angle: None,
    };
    ScenarioFile {
        name: Some(format!("grid of {n} sensor nodes")),
        field: FieldSpec {
            width,
            height,
            boundary: true,
        },
        robot: RobotSpec::default(),
        rate: RateSpec::default(),
        agents: vec![
            side(20.0, "S1", RotationSpec::CounterClockwise),
            side(height - 20.0, "S2", RotationSpec::Clockwise),
        ],
        end_nodes: vec![EndSpec {
            circle: CircleSpec {
                id: "E1".to_string(),
                center: [width - 50.0, height / 2.0],
                radius: 5.0,
                rotation: RotationSpec::CounterClockwise,
                angle: 0.0,
            },
        }],
        sensors,
        obstacles: Vec::new(),
        solver: SolverSpec {
            preset: Preset::Paper,
            cluster: ClusterOverrides {
                cycles: Some(1),
                teams: Some(1),
                ..ClusterOverrides::default()
            },
            dynamic: DynamicOverrides {
                cycles: Some(1),
                ants: Some(1),
                ..DynamicOverrides::default()
            },
            ..SolverSpec::default()
        },
        seed: 1,
        geo: None,
    }
}

/// Parse (from RON text, as a user would give it) → validate → plan k = 2 → verify.
fn run(n: usize) -> Result<usize, String> {
    let text = grid_scenario(n).to_ron_string();
    let scenario = Scenario::from_ron_str(&text).map_err(|e| e.to_string())?;
    assert_eq!(scenario.sensors().len(), n);
    let plan_file = plan(&scenario, &PlanOptions::new(2)).map_err(|e| e.to_string())?;
    let report = verify_plan(scenario.model(), &plan_file);
    assert!(report.is_viable(), "{n} nodes: plan not viable:\n{report}");
    Ok(plan_file.agents.iter().map(|a| a.visits.len()).sum())
}

#[test]
fn ten_thousand_nodes_plan_and_verify_or_refuse_clearly() {
    match bounded("10,000 nodes", || run(LARGE_NODES)) {
        Ok(visits) => assert_eq!(visits, LARGE_NODES),
        Err(message) => assert!(
            message.contains("10000") || message.contains("too many"),
            "refusal does not say why: {message}"
        ),
    }
}

#[test]
fn a_few_hundred_grid_nodes_plan_and_verify() {
    assert_eq!(bounded("300 nodes", || run(300)), Ok(300));
}
