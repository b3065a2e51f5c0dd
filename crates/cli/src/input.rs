//! Reading the inputs of the commands: a scenario file (or the embedded paper scenario), a plan
//! file and the scenario copy inside it.

use std::path::Path;

use datamule::{PAPER_SCENARIO, PlanFile, Scenario, ScenarioError, ScenarioFile};

use crate::error::CliError;

/// Reads and validates a scenario file, or the embedded paper scenario for `None`.
///
/// # Errors
/// [`CliError::Scenario`] for IO and parse errors, [`CliError::InvalidScenario`] listing every
/// problem.
pub fn load_scenario(path: Option<&Path>) -> Result<(String, Scenario), CliError> {
    let (origin, result) = match path {
        Some(path) => (path.display().to_string(), Scenario::from_path(path)),
        None => {
            let origin = "embedded paper scenario".to_string();
            let result = Scenario::from_str_auto(PAPER_SCENARIO, None, &origin);
            (origin, result)
        }
    };
    match result {
        Ok(scenario) => Ok((origin, scenario)),
        Err(ScenarioError::Invalid(problems)) => {
            Err(CliError::InvalidScenario { origin, problems })
        }
        Err(error) => Err(CliError::Scenario(error)),
    }
}

/// The `plan` and `sweep` flags that set the scenario's timing tolerances (issue 29;
/// docs/model.md, Time buffers): each overrides the scenario's `robot` field of the same name.
#[derive(Debug, Clone, Default, PartialEq, clap::Args)]
pub struct TimingArgs {
    /// Plan time buffers for robots that start up to S seconds late (`robot.start_delay_tolerance`).
    #[arg(long, value_name = "S")]
    pub start_delay_tolerance: Option<f64>,
    /// Plan time buffers for robots up to PCT percent faster or slower than planned
    /// (`robot.speed_tolerance`, a fraction in the scenario).
    #[arg(long, value_name = "PCT")]
    pub speed_tolerance: Option<f64>,
    /// How far from its timetable a robot using the buffers may still arrive, seconds
    /// (`robot.timing_residual`) [default: 0.1 when a tolerance is set].
    #[arg(long, value_name = "S")]
    pub timing_residual: Option<f64>,
}

impl TimingArgs {
    /// `scenario` with the flags' tolerances in its `robot` section (itself when none is
    /// given), validated again.
    ///
    /// # Errors
    /// [`CliError::InvalidScenario`] naming the field when a value is out of range.
    pub fn apply(&self, origin: &str, scenario: Scenario) -> Result<Scenario, CliError> {
        if self.is_empty() {
            return Ok(scenario);
        }
        let mut model = scenario.model().clone();
        self.set(&mut model);
        match Scenario::from_file_model(model) {
            Ok(scenario) => Ok(scenario),
            Err(ScenarioError::Invalid(problems)) => Err(CliError::InvalidScenario {
                origin: format!("{origin} with the timing flags"),
                problems,
            }),
            Err(error) => Err(CliError::Scenario(error)),
        }
    }

    /// No flag given.
    pub fn is_empty(&self) -> bool {
        self == &Self::default()
    }

    /// Writes the flags given into `model`'s `robot` section (not validated: build the
    /// [`Scenario`] from it).
    pub fn set(&self, model: &mut ScenarioFile) {
        if let Some(seconds) = self.start_delay_tolerance {
            model.robot.start_delay_tolerance = seconds;
        }
        if let Some(percent) = self.speed_tolerance {
            model.robot.speed_tolerance = percent / 100.0;
        }
        if let Some(seconds) = self.timing_residual {
            model.robot.timing_residual = Some(seconds);
        }
    }
}

pub(crate) fn read_plan(path: &Path) -> Result<PlanFile, CliError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: origin.clone(),
        source,
    })?;
    PlanFile::from_json_str(&text, &origin).map_err(|error| {
        // A scenario where a plan belongs gets a message saying so, not a parse error.
        let model = datamule_format::ScenarioFile::from_json_str(&text, &origin)
            .or_else(|_| datamule_format::ScenarioFile::from_ron_str(&text, &origin));
        match model {
            Ok(_) => crate::error::usage(format!(
                "{origin} is a scenario, not a plan: give a plan-k*.json that `datamule plan` \
                 wrote (`verify` takes a scenario as --scenario)"
            )),
            Err(_) => CliError::PlanFile(error),
        }
    })
}

pub(crate) fn embedded_scenario(plan: &PlanFile, path: &Path) -> Result<Scenario, CliError> {
    Scenario::from_file_model(plan.scenario.clone()).map_err(|error| match error {
        ScenarioError::Invalid(problems) => CliError::InvalidScenario {
            origin: format!("scenario copy in {}", path.display()),
            problems,
        },
        other => CliError::Scenario(other),
    })
}

/// The `--preset` values of `plan` and `replan`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum PresetArg {
    /// The paper's values (section 5).
    Paper,
    /// Tuned values beyond the paper: shorter plans, but planning takes longer (about 4 times
    /// the paper preset's CPU on the paper scenario, on both cores).
    Improved,
}

impl From<PresetArg> for datamule::Preset {
    fn from(preset: PresetArg) -> datamule::Preset {
        match preset {
            PresetArg::Paper => datamule::Preset::Paper,
            PresetArg::Improved => datamule::Preset::Improved,
        }
    }
}
