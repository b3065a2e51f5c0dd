//! `datamule validate SCENARIO...` and `datamule verify [--scenario S] PLAN...`: many files,
//! one line per file on standard output (a failing file's problems follow it, indented), and
//! one summary error when any file fails.

use std::io::Write;
use std::path::{Path, PathBuf};

use datamule::{PlanFile, Scenario};

use crate::error::{CliError, EXIT_IO, usage};
use crate::input::{embedded_scenario, load_scenario, read_plan};

/// `datamule validate SCENARIO...`: `FILE: ok (...)` or `FILE: N problems` and the problems.
pub(crate) fn run_validate(paths: &[PathBuf], out: &mut impl Write) -> Result<(), CliError> {
    let mut tally = Tally::default();
    for path in paths {
        match load_scenario(Some(path)) {
            Ok((origin, scenario)) => {
                writeln!(out, "{origin}: ok ({})", describe(&scenario))
                    .map_err(CliError::Stdout)?;
            }
            Err(error) => {
                tally.count(&error);
                write_failure(out, path, &error)?;
            }
        }
    }
    tally.finish(paths.len(), "scenario")
}

/// `datamule verify [--scenario S] PLAN...`: each plan against its own scenario copy, or, with
/// `--scenario`, against `S` (and a copy that differs from `S` is reported as that alone).
pub(crate) fn run_verify(
    scenario: Option<&Path>,
    original: Option<&Path>,
    plans: &[PathBuf],
    out: &mut impl Write,
) -> Result<(), CliError> {
    if let Some(path) = plans
        .iter()
        .find(|path| path.extension().is_some_and(|ext| ext == "ron"))
    {
        return Err(usage(format!(
            "{} looks like a scenario, not a plan: give it as `--scenario {}`",
            path.display(),
            path.display()
        )));
    }
    let reference = scenario.map(|path| load_scenario(Some(path))).transpose()?;
    let original = original.map(read_plan).transpose()?;
    let mut tally = Tally::default();
    for path in plans {
        let verdict = read_plan(path).and_then(|plan| {
            let verdict = verify_one(&plan, path, reference.as_ref())?;
            Ok(match &original {
                Some(original) => with_prefix_check(verdict, original, &plan),
                None => verdict,
            })
        });
        match verdict {
            Ok(Verdict::Viable { k, full_time }) => {
                writeln!(
                    out,
                    "{}: viable (k = {k}, t_full = {full_time:.1} s)",
                    path.display()
                )
                .map_err(CliError::Stdout)?;
            }
            Ok(Verdict::OtherScenario { scenario, mismatch }) => {
                tally.failed += 1;
                writeln!(
                    out,
                    "{}: not checked: planned for another scenario than {scenario} ({mismatch})",
                    path.display()
                )
                .map_err(CliError::Stdout)?;
            }
            Ok(Verdict::Violations(violations)) => {
                tally.failed += 1;
                let n = violations.len();
                let plural = if n == 1 { "" } else { "s" };
                writeln!(out, "{}: not viable, {n} violation{plural}", path.display())
                    .map_err(CliError::Stdout)?;
                for violation in violations {
                    writeln!(out, "  {violation}").map_err(CliError::Stdout)?;
                }
            }
            Err(error) => {
                tally.count(&error);
                write_failure(out, path, &error)?;
            }
        }
    }
    tally.finish(plans.len(), "plan")
}

/// What `verify` found for one plan.
enum Verdict {
    Viable {
        k: usize,
        full_time: f64,
    },
    OtherScenario {
        scenario: String,
        mismatch: datamule_verify::Violation,
    },
    Violations(Vec<datamule_verify::Violation>),
}

/// `verdict` with the violations of the plan's prefixes against `original` added.
fn with_prefix_check(verdict: Verdict, original: &PlanFile, plan: &PlanFile) -> Verdict {
    let prefix = datamule_verify::check_replan_prefix(original, plan);
    match verdict {
        Verdict::Viable { .. } if prefix.is_empty() => verdict,
        Verdict::Viable { .. } => Verdict::Violations(prefix),
        Verdict::Violations(mut violations) => {
            violations.extend(prefix);
            Verdict::Violations(violations)
        }
        other => other,
    }
}

fn verify_one(
    plan: &PlanFile,
    path: &Path,
    reference: Option<&(String, Scenario)>,
) -> Result<Verdict, CliError> {
    let report = match reference {
        Some((origin, scenario)) => {
            // A copy that differs says the plan is for another scenario: report that alone,
            // not the follow-on violations of checking it against the wrong one.
            if let Some(mismatch) =
                datamule_verify::scenario_mismatch(&plan.scenario, scenario.model())
            {
                return Ok(Verdict::OtherScenario {
                    scenario: origin.clone(),
                    mismatch,
                });
            }
            datamule_verify::verify_plan(scenario.model(), plan)
        }
        None => datamule_verify::verify_plan(embedded_scenario(plan, path)?.model(), plan),
    };
    Ok(if report.is_viable() {
        Verdict::Viable {
            k: plan.k,
            full_time: plan.metrics.full_time,
        }
    } else {
        Verdict::Violations(report.violations)
    })
}

/// Counts of failing files: not valid (exit 1) and unreadable (exit 3).
#[derive(Default)]
struct Tally {
    failed: usize,
    unreadable: usize,
}

impl Tally {
    fn count(&mut self, error: &CliError) {
        if error.exit_code() == EXIT_IO {
            self.unreadable += 1;
        } else {
            self.failed += 1;
        }
    }

    fn finish(self, total: usize, noun: &'static str) -> Result<(), CliError> {
        if self.failed + self.unreadable == 0 {
            return Ok(());
        }
        Err(CliError::Checked {
            failed: self.failed,
            unreadable: self.unreadable,
            total,
            noun,
        })
    }
}

/// One line for a file that failed (its problems indented below it).
fn write_failure(out: &mut impl Write, path: &Path, error: &CliError) -> Result<(), CliError> {
    let name = path.display().to_string();
    let text = match error {
        CliError::InvalidScenario { origin, problems } => {
            let n = problems.len();
            let plural = if n == 1 { "" } else { "s" };
            let mut text = format!("{origin}: not valid, {n} problem{plural}");
            for problem in problems {
                text.push_str(&format!("\n  {problem}"));
            }
            text
        }
        other => {
            let message = other.message();
            if message.starts_with(&name) {
                message
            } else {
                format!("{name}: {message}")
            }
        }
    };
    writeln!(out, "{text}").map_err(CliError::Stdout)
}

fn describe(scenario: &Scenario) -> String {
    let count =
        |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    format!(
        "{}, {}, {}, {} in {}, Rmin = {} m",
        count(scenario.starts().len(), "start node", "start nodes"),
        count(scenario.sensors().len(), "sensor node", "sensor nodes"),
        count(scenario.end_nodes().len(), "end node", "end nodes"),
        count(scenario.obstacles().len(), "obstacle", "obstacles"),
        count(scenario.hulls().len(), "safety hull", "safety hulls"),
        scenario.r_min(),
    )
}
