//! Why a command failed ([`CliError`](crate::error::CliError)), its exit code, and the one
//! message `main` prints.

use datamule::generate::GenerateError;
use datamule::plan::PlanError;
use datamule::{ScenarioError, ScenarioProblem};

/// Exit code of a successful run.
pub const EXIT_OK: u8 = 0;
/// Exit code when a scenario or plan is not valid or not viable (validation problems, a parse
/// error, verifier violations, a scenario the planner cannot plan).
pub const EXIT_INVALID: u8 = 1;
/// Exit code of a usage error: wrong arguments (clap's own code).
pub const EXIT_USAGE: u8 = 2;
/// Exit code when a file or standard output could not be read or written.
pub const EXIT_IO: u8 = 3;

/// The exit codes, as `--help` and the README state them.
pub const EXIT_CODES_HELP: &str = "Exit codes: 0 success; 1 a scenario or plan that is not \
valid or not viable; 2 usage error; 3 a file could not be read or written.";

/// Why a command failed. `main` prints `error: {message}` ([`CliError::message`]) once and
/// exits with [`CliError::exit_code`].
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The arguments are wrong: see `datamule --help`.
    #[error("{}", strip_error_prefix(.0))]
    Usage(clap::Error),
    /// The scenario could not be read or parsed (the message names the file, line and column).
    #[error(transparent)]
    Scenario(ScenarioError),
    /// The scenario has problems; each is listed.
    #[error("{origin}: {}", datamule::format::list_problems(.problems))]
    InvalidScenario {
        /// The file (or `embedded paper scenario`).
        origin: String,
        /// Every problem found.
        problems: Vec<ScenarioProblem>,
    },
    /// Planning failed for one number of agents.
    #[error("planning {origin} with k = {k} agents failed")]
    Plan {
        /// The scenario.
        origin: String,
        /// The number of agents.
        k: usize,
        /// Why (boxed: the planner's errors are large).
        #[source]
        source: Box<PlanError>,
    },
    /// `--trajectory` would write more than
    /// [`MAX_TRAJECTORY_SAMPLES`](crate::trajectory::MAX_TRAJECTORY_SAMPLES) samples for an
    /// agent: use a larger `--dt`.
    #[error("--dt: {0}")]
    Trajectory(crate::trajectory::TooManySamples),
    /// The planner made a plan the independent verifier rejects (a planner bug): nothing was
    /// written. Exit code 1, like any plan that is not viable.
    #[error(
        "internal error: the plan for {origin} with k = {k} agents fails the independent \
         verifier, so nothing was written; this is a planner bug, please report it with the \
         scenario:\n{violations}"
    )]
    PlannerBug {
        /// The scenario.
        origin: String,
        /// The number of agents.
        k: usize,
        /// The verifier's violations, one per line.
        violations: String,
    },
    /// A file could not be written: check the output directory.
    #[error("cannot write {path}")]
    Write {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A file could not be read: check the path.
    #[error("cannot read {path}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A plan file is not valid plan JSON.
    #[error(transparent)]
    PlanFile(datamule::PlanFileError),
    /// Standard output could not be written.
    #[error("cannot write to standard output")]
    Stdout(#[source] std::io::Error),
    /// `generate` failed: the message says which argument to change.
    #[error("generate: {0}")]
    Generate(GenerateError),
    /// `mtsp` failed.
    #[error(transparent)]
    Mtsp(crate::mtsp::MtspCommandError),
    /// `sweep` failed.
    #[error(transparent)]
    Sweep(crate::sweep::SweepCommandError),
    /// `simulate` refused a plan (a number out of range, a node its scenario does not hold,
    /// segments that do not drive a visit): regenerate the plan or check it with `verify`.
    #[error("{origin}")]
    Simulate {
        /// The plan file.
        origin: String,
        /// What the simulator found.
        #[source]
        source: datamule_simulate::SimulationError,
    },
    /// `replan` refused (the message names the option, robot, node or time at fault).
    #[error(transparent)]
    Replan(#[from] ReplanCommandError),
    /// A GeoJSON field could not be imported or a plan not exported (the message names the
    /// feature).
    #[error(transparent)]
    GeoJson(datamule_geojson::GeoJsonError),
    /// A plan could not be exported (the message names the option, or the robot and segment).
    #[error(transparent)]
    Export(datamule_export::ExportError),
    /// `verify` or `validate` checked several files and some failed (each is reported on its
    /// own line of standard output).
    #[error("{}", checked_message(*.failed, *.unreadable, *.total, .noun))]
    Checked {
        /// Files that are not valid (or not viable).
        failed: usize,
        /// Files that could not be read.
        unreadable: usize,
        /// Files checked.
        total: usize,
        /// `plan` or `scenario`.
        noun: &'static str,
    },
}

/// Why `replan` could not run.
#[derive(Debug, thiserror::Error)]
pub enum ReplanCommandError {
    /// `--late` is not `N:S`.
    #[error("--late {0}: write the robot (1-based) and the seconds as N:S, e.g. 2:1.5")]
    Late(String),
    /// `--lost 0` or `--late 0:S`: robots are numbered from 1.
    #[error("robot 0: robots are numbered from 1, as `plan` prints them")]
    RobotZero,
    /// The `--add` file is not a list of sensor entries.
    #[error("--add {path}: {message}")]
    Add {
        /// The file.
        path: String,
        /// What the parser said (with line and column).
        message: String,
    },
    /// The replanned plan failed the independent verifier (a planner bug: please report it
    /// with the plan and the command).
    #[error("{path}: the replanned plan is not viable (the verifier's findings are above)")]
    NotViable {
        /// The plan written.
        path: String,
    },
    /// The `--status` file is not a status file.
    #[error("--status {0}")]
    Status(datamule::format::StatusFileError),
    /// The library refused the replan.
    #[error("{origin}: {source}")]
    Replan {
        /// The plan file.
        origin: String,
        /// Why.
        #[source]
        source: datamule::replan::ReplanError,
    },
}

impl CliError {
    /// The process exit code: [`EXIT_INVALID`], [`EXIT_USAGE`] or [`EXIT_IO`].
    pub fn exit_code(&self) -> u8 {
        use crate::mtsp::{MtspCommandError, TsplibError};
        use crate::sweep::SweepCommandError;
        use datamule_export::ExportError;
        match self {
            CliError::Usage(_)
            | CliError::Sweep(SweepCommandError::Usage(_))
            | CliError::Trajectory(_) => EXIT_USAGE,
            CliError::Write { .. }
            | CliError::Read { .. }
            | CliError::Stdout(_)
            | CliError::Scenario(ScenarioError::Io { .. })
            | CliError::Sweep(
                SweepCommandError::Io { .. }
                | SweepCommandError::Scenario(ScenarioError::Io { .. }),
            )
            | CliError::Mtsp(
                MtspCommandError::Write(_) | MtspCommandError::Tsplib(TsplibError::Io { .. }),
            ) => EXIT_IO,
            CliError::Checked { unreadable, .. } if *unreadable > 0 => EXIT_IO,
            CliError::Generate(_)
            | CliError::GeoJson(datamule_geojson::GeoJsonError::Option { .. })
            | CliError::Export(
                ExportError::Option { .. }
                | ExportError::NoGeoReference { .. }
                | ExportError::TooManySamples { .. },
            ) => EXIT_USAGE,
            _ => EXIT_INVALID,
        }
    }

    /// The one-line message `main` prints after `error: `: this error's message and then each
    /// cause's, joined by `: `, with a cause left out when the text so far already says it.
    pub fn message(&self) -> String {
        let mut message = self.to_string();
        let mut source = std::error::Error::source(self);
        while let Some(cause) = source {
            let text = cause.to_string();
            if !message.contains(&text) {
                message.push_str(": ");
                message.push_str(&text);
            }
            source = cause.source();
        }
        message
    }
}

/// A writer for standard output that stops writing, quietly, once the reader has gone (a closed
/// pipe, as in `datamule verify plans/*.json | head`): the command runs on and its exit code
/// still says what it found.
#[derive(Debug)]
pub struct ClosedPipeTolerant<W> {
    inner: W,
    closed: bool,
}

impl<W: std::io::Write> ClosedPipeTolerant<W> {
    /// Wraps `inner`.
    pub fn new(inner: W) -> Self {
        ClosedPipeTolerant {
            inner,
            closed: false,
        }
    }
}

impl<W: std::io::Write> std::io::Write for ClosedPipeTolerant<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.closed {
            return Ok(buf.len());
        }
        match self.inner.write(buf) {
            Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => {
                self.closed = true;
                Ok(buf.len())
            }
            other => other,
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if self.closed {
            return Ok(());
        }
        match self.inner.flush() {
            Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => {
                self.closed = true;
                Ok(())
            }
            other => other,
        }
    }
}

/// A usage error with clap's formatting (and so exit code 2).
pub fn usage(message: impl std::fmt::Display) -> CliError {
    CliError::Usage(clap::Error::raw(
        clap::error::ErrorKind::InvalidValue,
        format!("{message}\n"),
    ))
}

fn checked_message(failed: usize, unreadable: usize, total: usize, noun: &str) -> String {
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    let verdict = if noun == "plan" {
        "not viable"
    } else {
        "not valid"
    };
    let mut parts = Vec::new();
    if failed > 0 {
        parts.push(format!("{failed} {verdict}"));
    }
    if unreadable > 0 {
        parts.push(format!("{unreadable} could not be read"));
    }
    format!(
        "of {total} {noun}{}, {} (see the lines above)",
        plural(total),
        parts.join(" and ")
    )
}

/// clap renders its errors with a leading `error: `, which `main` adds itself.
fn strip_error_prefix(error: &clap::Error) -> String {
    let text = error.render().to_string();
    let text = text.trim_end();
    text.strip_prefix("error: ").unwrap_or(text).to_string()
}
