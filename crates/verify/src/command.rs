//! `datamule verify SCENARIO PLAN.json`: reading both files, verifying, writing the report.

use std::io::Write;
use std::path::Path;

use datamule_format::{Format, PlanFile, PlanFileError, ScenarioError, ScenarioFile};

use crate::plan_checks::verify_plan;
use crate::violation::VerifyReport;
#[cfg(doc)]
use crate::violation::Violation;

/// Why `datamule verify` could not run (a plan that runs but fails is not an error: see
/// [`verify_command`]'s return value).
#[derive(Debug, thiserror::Error)]
pub enum VerifyError {
    /// The scenario could not be read or parsed: fix it first (a scenario that parses but
    /// breaks a fact the verifier relies on is reported as [`Violation::ScenarioInvalid`]).
    #[error("scenario: {0}")]
    Scenario(#[from] ScenarioError),
    /// The plan file could not be read: check the path.
    #[error("cannot read plan {path}")]
    Io {
        /// The path given.
        path: String,
        /// The IO error.
        #[source]
        source: std::io::Error,
    },
    /// The plan file is not plan JSON: fix it.
    #[error("plan: {0}")]
    Plan(#[from] PlanFileError),
    /// Writing the report failed.
    #[error("cannot write the report")]
    Write(#[source] std::io::Error),
}

/// `datamule verify SCENARIO PLAN.json`: reads both files, verifies, and writes `viable` or one
/// violation per line to `out`.
///
/// # Returns
/// `Ok(true)` for a viable plan, `Ok(false)` when violations were printed (the CLI then exits
/// non-zero).
///
/// # Errors
/// [`VerifyError`] when a file cannot be read or parsed, or `out` cannot be written.
pub fn verify_command(
    scenario_path: &Path,
    plan_path: &Path,
    out: &mut impl Write,
) -> Result<bool, VerifyError> {
    let origin = scenario_path.display().to_string();
    let scenario_text =
        std::fs::read_to_string(scenario_path).map_err(|source| ScenarioError::Io {
            path: origin.clone(),
            source,
        })?;
    let format = Format::detect(Some(scenario_path), &scenario_text);
    let scenario = ScenarioFile::parse(&scenario_text, format, &origin)?;
    let text = std::fs::read_to_string(plan_path).map_err(|source| VerifyError::Io {
        path: plan_path.display().to_string(),
        source,
    })?;
    let plan = PlanFile::from_json_str(&text, &plan_path.display().to_string())?;
    let report = verify_plan(&scenario, &plan);
    writeln!(out, "{report}").map_err(VerifyError::Write)?;
    if !report.is_viable() {
        writeln!(out, "{} violation(s)", report.violations.len()).map_err(VerifyError::Write)?;
    }
    Ok(report.is_viable())
}

/// Verifies plan JSON against scenario text (RON or JSON, detected from the content).
///
/// # Errors
/// [`VerifyError::Scenario`] or [`VerifyError::Plan`] when a text cannot be parsed.
pub fn verify_plan_json(scenario_text: &str, plan_json: &str) -> Result<VerifyReport, VerifyError> {
    let format = Format::detect(None, scenario_text);
    let scenario = ScenarioFile::parse(scenario_text, format, "<scenario>")?;
    let plan = PlanFile::from_json_str(plan_json, "<plan>")?;
    Ok(verify_plan(&scenario, &plan))
}
