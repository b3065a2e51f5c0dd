//! The validated [`Scenario`]: a [`ScenarioFile`] checked value by value and converted into the
//! algorithm crates' domain types (geometry `DirectedCircle`, transmission `RateModel`,
//! timing `NodeMotion`). Every problem found is reported, each naming where it is (see
//! `ScenarioProblem` and `Subject`).
//!
//! The file model itself, and its field-level validation, live in `datamule-format`; the
//! geometric checks are in `validate`, the conversion in `build`. Units: metres, seconds,
//! radians, bytes. Who calls it: every front end (CLI, Python) to read a scenario; everything
//! else in the library takes a `Scenario`.

/// Conversion of a validated model into the algorithm crates' domain types.
pub(crate) mod build;
/// The geometric checks, after the format crate's field-level ones.
mod validate;

use std::path::Path;

use datamule_aco_dynamic::SharedHulls;
use datamule_format::{Format, ScenarioError, ScenarioFile, SolverSpec};
use datamule_transmission::RateModel;

pub use validate::MAX_HULL_CORNERS;

pub use build::{
    EndNode, Field, Obstacle, Robot, SensorNode, StartNode, alternative_source, rotation,
    rotation_spec, solver,
};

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

impl Scenario {
    /// Validates the model and converts it into domain types. Every angle is first reduced
    /// to `[0, 2π)` ([`ScenarioFile::reduce_angles`]; parsing already did it), so the planner,
    /// the verifier and the plan's copy of the scenario all see the same angle.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] listing every problem (see [`ScenarioProblem`](datamule_format::ScenarioProblem)).
    pub fn from_file_model(mut model: ScenarioFile) -> Result<Scenario, ScenarioError> {
        model.reduce_angles();
        let hulls = validate::validate(&model).map_err(ScenarioError::Invalid)?;
        let Some(parts) = build::build(&model, hulls) else {
            return Err(ScenarioError::Invalid(Vec::new()));
        };
        Ok(Scenario {
            model,
            field: parts.field,
            robot: parts.robot,
            rate: parts.rate,
            starts: parts.starts,
            end_nodes: parts.end_nodes,
            sensors: parts.sensors,
            obstacles: parts.obstacles,
            hulls: parts.hulls,
        })
    }

    /// Sets what the robot of start node `index` carries when it starts (a replan's
    /// continuation, [`crate::replan`]); an index past the start nodes is ignored.
    pub(crate) fn set_carried(&mut self, index: usize, bytes: f64) {
        if let Some(start) = self.starts.get_mut(index) {
            start.carried = bytes;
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

    /// The timing errors the plans must survive (`robot.start_delay_tolerance`,
    /// `robot.speed_tolerance`, `robot.timing_residual`), `None` when none is set.
    pub fn timing(&self) -> Option<datamule_format::RobotTiming> {
        self.model.robot.timing()
    }

    /// The stays' share of [`Scenario::timing`] (exact when none is set).
    pub fn stay_tolerances(&self) -> datamule_aco_dynamic::StayTolerances {
        self.timing()
            .map_or(datamule_aco_dynamic::StayTolerances::EXACT, |timing| {
                datamule_aco_dynamic::StayTolerances::new(
                    timing.start_delay,
                    timing.speed,
                    timing.residual,
                )
            })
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

#[cfg(test)]
mod tests {
    use super::*;
    use datamule_format::{
        DEFAULT_BASE_RATE, DEFAULT_D_SAFE, DEFAULT_NODE_DATA, DEFAULT_SPEED, Preset,
    };
    use datamule_geometry::Rotation;
    use glam::DVec2;

    const SMALL: &str = datamule_testkit::fixtures::SMALL_SCENARIO;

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
}
