//! The `datamule` command line: `plan`, `validate`, `generate`, `mtsp`, `verify` and `draw`.
//!
//! [`run`](crate::cli::run) takes the arguments (without the program name) and a writer for standard output, so
//! tests call it with real argument vectors. With no subcommand it runs `plan` with its
//! defaults: the embedded paper scenario for k = 2, 3, 4, 5.

use std::ffi::OsString;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand, ValueEnum};
use rayon::prelude::*;

use crate::report;
use datamule::PlanFile;
use datamule::generate::{GenerateError, GenerateParams, generate};
use datamule::pipeline::{PlanError, PlanOptions, Progress, plan_with_progress};
use datamule::{Format, Preset, Scenario, ScenarioError, ScenarioProblem};

/// The paper's scenario (`scenarios/paper.ron`), embedded as the default of `plan`.
pub use datamule::PAPER_SCENARIO;

/// The default output directory of `plan`.
pub const DEFAULT_OUT_DIR: &str = "plans";

/// The default agent counts of `plan`: the paper's k = 2..5.
pub const DEFAULT_AGENTS: [usize; 4] = [2, 3, 4, 5];

/// Why a command failed. `main` prints `error: {self}` and the source chain, and exits 1.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The arguments are wrong: see `datamule --help`.
    #[error("{}", strip_error_prefix(.0))]
    Usage(#[source] clap::Error),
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
    /// `generate` failed.
    #[error("generate failed")]
    Generate(#[source] GenerateError),
    /// `mtsp` failed.
    #[error("mtsp failed")]
    Mtsp(#[source] crate::mtsp::MtspCommandError),
    /// `sweep` failed.
    #[error("sweep failed")]
    Sweep(#[source] crate::sweep::SweepCommandError),
    /// `verify` ran and found violations (listed on standard output).
    #[error("{plan} violates the plan conditions (see the report above)")]
    PlanRejected {
        /// The plan file.
        plan: String,
    },
}

#[derive(Debug, Parser)]
#[command(
    name = "datamule",
    version,
    about = "Path planning for data-collecting Dubins-car teams with priority and moving sensor nodes",
    long_about = "Path planning for data-collecting Dubins-car teams with priority and moving \
                  sensor nodes (Algorithms 1-5 of the paper).\n\nWithout a subcommand, runs \
                  `datamule plan` on the embedded paper scenario for k = 2, 3, 4, 5."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Plan a scenario for each number of agents; print the paper's tables and write plans,
    /// figures and animations.
    Plan(PlanArgs),
    /// Check a scenario and list every problem with where it is.
    Validate {
        /// The scenario file (RON, or JSON for `.json` or text starting with `{`).
        scenario: PathBuf,
    },
    /// Generate a random valid scenario in the paper's style (RON on standard output or to
    /// --out).
    Generate(GenerateArgs),
    /// Solve a TSPLIB instance as a min-max mTSP with Algorithm 2 (benchmark mode); the last
    /// line printed is the longest tour length.
    Mtsp(crate::mtsp::MtspArgs),
    /// Run many plans over seeds, agent counts and presets: one JSON line per run, the
    /// paper's Fig. 2 and Fig. 3 as SVG with the spread over seeds; `--shard I/N` for job
    /// arrays.
    Sweep(crate::sweep::SweepArgs),
    /// Check a plan file against its scenario (Definition 1); exits non-zero on a violation.
    ///
    /// `datamule verify SCENARIO PLAN.json` checks the plan against the scenario file;
    /// `datamule verify PLAN.json` against the copy of the scenario inside the plan.
    Verify {
        /// `SCENARIO PLAN.json`, or just `PLAN.json`.
        #[arg(value_name = "[SCENARIO] PLAN", num_args = 1..=2, required = true)]
        files: Vec<PathBuf>,
    },
    /// Draw a plan file on its own: write its SVG figure and HTML animation (from the scenario
    /// copy inside the plan).
    Draw {
        /// The plan JSON written by `datamule plan`.
        plan: PathBuf,
        /// Output directory [default: the plan's directory]; files are named after the plan.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
}

#[derive(Debug, Args, Default)]
struct PlanArgs {
    /// The scenario file (default: the embedded paper scenario, scenarios/paper.ron).
    scenario: Option<PathBuf>,
    /// Comma-separated agent counts k; each run uses the scenario's first k start nodes
    /// [default: 2,3,4,5, limited to the start nodes listed].
    #[arg(long, value_delimiter = ',', value_name = "K,...")]
    agents: Option<Vec<usize>>,
    /// Seed of both colonies [default: the scenario's seed].
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR", default_value = DEFAULT_OUT_DIR)]
    out: PathBuf,
    /// Parameter preset [default: the scenario's, `paper` unless it says otherwise].
    #[arg(long, value_enum)]
    preset: Option<PresetArg>,
    /// Also write a trajectory CSV per agent (t, x, y, heading, turn rate) sampled every --dt.
    #[arg(long)]
    trajectory: bool,
    /// Sampling step of --trajectory, seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.1)]
    dt: f64,
    /// Do not write the SVG figures.
    #[arg(long)]
    no_svg: bool,
    /// Do not write the HTML animations.
    #[arg(long)]
    no_animation: bool,
}

#[derive(Debug, Args)]
struct GenerateArgs {
    /// Number of sensor nodes.
    #[arg(long, value_name = "N", default_value_t = 40)]
    nodes: usize,
    /// Number of obstacles.
    #[arg(long, value_name = "M", default_value_t = 15)]
    obstacles: usize,
    /// Number of start nodes (agents) listed.
    #[arg(long, value_name = "K", default_value_t = 5)]
    agents: usize,
    /// Seed of the generator; also written as the scenario's seed.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// Side of the square field, metres.
    #[arg(long, value_name = "METRES", default_value_t = 200.0)]
    field: f64,
    /// Write to this file instead of standard output (`.json` writes JSON).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum PresetArg {
    /// The paper's values (section 5).
    Paper,
    /// Tuned values beyond the paper.
    Improved,
}

impl From<PresetArg> for Preset {
    fn from(preset: PresetArg) -> Preset {
        match preset {
            PresetArg::Paper => Preset::Paper,
            PresetArg::Improved => Preset::Improved,
        }
    }
}

/// Runs the command line `args` (without the program name), writing to `out`.
///
/// `--help` and `--version` print to `out` and succeed.
///
/// # Errors
/// A [`CliError`] naming what failed.
///
/// # Examples
/// ```
/// let mut out = Vec::new();
/// datamule_cli::cli::run(["validate", "--help"], &mut out)?;
/// assert!(String::from_utf8_lossy(&out).contains("SCENARIO"));
/// # Ok::<(), datamule_cli::cli::CliError>(())
/// ```
pub fn run<I, T>(args: I, out: &mut impl Write) -> Result<(), CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let argv = std::iter::once(OsString::from("datamule")).chain(args.into_iter().map(Into::into));
    let cli = match Cli::try_parse_from(argv) {
        Ok(cli) => cli,
        Err(error) => {
            use clap::error::ErrorKind;
            return match error.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    write!(out, "{}", error.render()).map_err(CliError::Stdout)
                }
                _ => Err(CliError::Usage(error)),
            };
        }
    };
    match cli.command {
        None => run_plan(&PlanArgs::default_for_bare_run(), out),
        Some(Command::Plan(args)) => run_plan(&args, out),
        Some(Command::Validate { scenario }) => run_validate(&scenario, out),
        Some(Command::Generate(args)) => run_generate(&args, out),
        Some(Command::Mtsp(args)) => crate::mtsp::mtsp_command(&args, out)
            .map(|_| ())
            .map_err(CliError::Mtsp),
        Some(Command::Sweep(args)) => {
            crate::sweep::sweep_command(&args, out).map_err(CliError::Sweep)
        }
        Some(Command::Verify { files }) => match files.as_slice() {
            [scenario, plan] => run_verify(scenario, plan, out),
            [plan] => run_verify_embedded(plan, out),
            _ => unreachable!("clap takes one or two files"),
        },
        Some(Command::Draw { plan, out: dir }) => run_draw(&plan, dir.as_deref(), out),
    }
}

impl PlanArgs {
    fn default_for_bare_run() -> PlanArgs {
        PlanArgs {
            out: PathBuf::from(DEFAULT_OUT_DIR),
            dt: 0.1,
            ..PlanArgs::default()
        }
    }
}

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

fn run_plan(args: &PlanArgs, out: &mut impl Write) -> Result<(), CliError> {
    let (origin, scenario) = load_scenario(args.scenario.as_deref())?;
    if !(args.dt.is_finite() && args.dt > 0.0) {
        return Err(CliError::Usage(clap::Error::raw(
            clap::error::ErrorKind::InvalidValue,
            format!("--dt must be a positive number of seconds, got {}", args.dt),
        )));
    }
    let agent_counts = match &args.agents {
        Some(counts) => counts.clone(),
        None => default_agent_counts(&scenario),
    };
    let seed = args.seed.unwrap_or(scenario.seed());
    let preset = args.preset.map_or(scenario.solver().preset, Preset::from);
    std::fs::create_dir_all(&args.out).map_err(|source| CliError::Write {
        path: args.out.display().to_string(),
        source,
    })?;

    let bar = progress_bar(agent_counts.iter().sum::<usize>() + agent_counts.len());
    // The agent counts are independent runs: plan them in parallel, collect in order (so the
    // first failing k is reported, whatever the threads).
    let results: Vec<Result<PlanFile, CliError>> = agent_counts
        .par_iter()
        .map(|&k| {
            let options = PlanOptions::new(k).seed(seed).preset(preset);
            plan_with_progress(&scenario, &options, &|event| {
                if let Some(bar) = &bar {
                    match event {
                        Progress::Clustering => bar.set_message(format!("k = {k}: clustering")),
                        Progress::SubPath { agent, .. } => {
                            bar.inc(1);
                            bar.set_message(format!("k = {k}: sub-path {}", agent + 1));
                        }
                        Progress::Done => bar.inc(1),
                    }
                }
            })
            .map_err(|source| CliError::Plan {
                origin: origin.clone(),
                k,
                source: Box::new(source),
            })
        })
        .collect();
    let mut plans: Vec<PlanFile> = Vec::with_capacity(agent_counts.len());
    for plan in results {
        let plan = plan?;
        write_outputs(&scenario, &plan, args)?;
        plans.push(plan);
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let summary = report::summary_tables(&origin, &plans, &args.out);
    let summary = format!(
        "{summary}\n{}",
        datamule::lower_bound::bound_table(&scenario, &plans)
    );
    write_file(&args.out.join("summary.txt"), &summary)?;
    write_file(&args.out.join("metrics.csv"), &report::metrics_csv(&plans))?;
    if !args.no_svg {
        write_file(
            &args.out.join("times.svg"),
            &crate::chart::times_chart(&plans),
        )?;
    }
    out.write_all(summary.as_bytes()).map_err(CliError::Stdout)
}

/// The default agent counts for a scenario: 2, 3, 4, 5 limited to the start nodes listed (and
/// the sensor nodes), or the largest possible count if that leaves none.
pub fn default_agent_counts(scenario: &Scenario) -> Vec<usize> {
    let max = scenario.starts().len().min(scenario.sensors().len());
    let counts: Vec<usize> = DEFAULT_AGENTS
        .iter()
        .copied()
        .filter(|&k| k <= max)
        .collect();
    if counts.is_empty() {
        vec![max.max(1)]
    } else {
        counts
    }
}

fn write_outputs(scenario: &Scenario, plan: &PlanFile, args: &PlanArgs) -> Result<(), CliError> {
    let stem = format!("plan-k{}", plan.k);
    write_file(
        &args.out.join(format!("{stem}.json")),
        &plan.to_json_string(),
    )?;
    if !args.no_svg {
        write_file(
            &args.out.join(format!("{stem}.svg")),
            &crate::svg::plan_svg(scenario, plan),
        )?;
    }
    if !args.no_animation {
        write_file(
            &args.out.join(format!("{stem}.html")),
            &crate::animation::plan_html(scenario, plan),
        )?;
    }
    if args.trajectory {
        for agent in &plan.agents {
            let path = args
                .out
                .join(format!("{stem}-agent{}.csv", agent.agent + 1));
            write_file(
                &path,
                &crate::trajectory::trajectory_csv(agent, scenario.robot().speed, args.dt),
            )?;
        }
    }
    Ok(())
}

fn write_file(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|source| CliError::Write {
        path: path.display().to_string(),
        source,
    })
}

fn progress_bar(steps: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(steps as u64);
    let style = indicatif::ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    Some(bar)
}

fn run_validate(path: &Path, out: &mut impl Write) -> Result<(), CliError> {
    let (origin, scenario) = load_scenario(Some(path))?;
    writeln!(
        out,
        "{origin}: ok ({} start nodes, {} sensor nodes, {} end nodes, {} obstacles in {} safety hulls, Rmin = {} m)",
        scenario.starts().len(),
        scenario.sensors().len(),
        scenario.end_nodes().len(),
        scenario.obstacles().len(),
        scenario.hulls().len(),
        scenario.r_min(),
    )
    .map_err(CliError::Stdout)
}

fn run_generate(args: &GenerateArgs, out: &mut impl Write) -> Result<(), CliError> {
    let params = GenerateParams::new(args.nodes, args.obstacles, args.agents)
        .seed(args.seed)
        .field_size(args.field);
    let model = generate(&params).map_err(CliError::Generate)?;
    let ron = format!(
        "// Made by `datamule generate --nodes {} --obstacles {} --agents {} --seed {} --field {}`.\n{}",
        args.nodes,
        args.obstacles,
        args.agents,
        args.seed,
        args.field,
        model.to_ron_string()
    );
    match &args.out {
        Some(path) => {
            let text = match Format::detect(Some(path), "") {
                Format::Json => model.to_json_string(),
                Format::Ron => ron,
            };
            write_file(path, &text)?;
            writeln!(out, "wrote {}", path.display()).map_err(CliError::Stdout)
        }
        None => out.write_all(ron.as_bytes()).map_err(CliError::Stdout),
    }
}

/// `datamule verify SCENARIO PLAN.json`: the scenario is validated by the library first (so
/// an invalid scenario is an error naming its problems), then the plan is verified against the
/// scenario as written.
fn run_verify(
    scenario_path: &Path,
    plan_path: &Path,
    out: &mut impl Write,
) -> Result<(), CliError> {
    let (_, scenario) = load_scenario(Some(scenario_path))?;
    let plan = read_plan(plan_path)?;
    report_verdict(
        datamule_verify::verify_plan(scenario.model(), &plan),
        plan_path,
        out,
    )
}

/// Writes `viable` or the violations and their count; violations make the command fail.
fn report_verdict(
    report: datamule_verify::VerifyReport,
    plan_path: &Path,
    out: &mut impl Write,
) -> Result<(), CliError> {
    writeln!(out, "{report}").map_err(CliError::Stdout)?;
    if report.is_viable() {
        Ok(())
    } else {
        writeln!(out, "{} violation(s)", report.violations.len()).map_err(CliError::Stdout)?;
        Err(CliError::PlanRejected {
            plan: plan_path.display().to_string(),
        })
    }
}

fn read_plan(path: &Path) -> Result<PlanFile, CliError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: origin.clone(),
        source,
    })?;
    PlanFile::from_json_str(&text, &origin).map_err(CliError::PlanFile)
}

fn embedded_scenario(plan: &PlanFile, path: &Path) -> Result<Scenario, CliError> {
    Scenario::from_file_model(plan.scenario.clone()).map_err(|error| match error {
        ScenarioError::Invalid(problems) => CliError::InvalidScenario {
            origin: format!("scenario copy in {}", path.display()),
            problems,
        },
        other => CliError::Scenario(other),
    })
}

fn run_verify_embedded(path: &Path, out: &mut impl Write) -> Result<(), CliError> {
    let plan = read_plan(path)?;
    let scenario = embedded_scenario(&plan, path)?;
    report_verdict(
        datamule_verify::verify_plan(scenario.model(), &plan),
        path,
        out,
    )
}

fn run_draw(path: &Path, dir: Option<&Path>, out: &mut impl Write) -> Result<(), CliError> {
    let plan = read_plan(path)?;
    let scenario = embedded_scenario(&plan, path)?;
    let dir = dir
        .map(Path::to_path_buf)
        .or_else(|| path.parent().map(Path::to_path_buf))
        .unwrap_or_default();
    if !dir.as_os_str().is_empty() {
        std::fs::create_dir_all(&dir).map_err(|source| CliError::Write {
            path: dir.display().to_string(),
            source,
        })?;
    }
    let stem = path
        .file_stem()
        .map_or_else(|| "plan".to_string(), |s| s.to_string_lossy().into_owned());
    let svg = dir.join(format!("{stem}.svg"));
    let html = dir.join(format!("{stem}.html"));
    write_file(&svg, &crate::svg::plan_svg(&scenario, &plan))?;
    write_file(&html, &crate::animation::plan_html(&scenario, &plan))?;
    writeln!(out, "wrote {} and {}", svg.display(), html.display()).map_err(CliError::Stdout)
}

/// clap renders its errors with a leading `error: `, which `main` adds itself.
fn strip_error_prefix(error: &clap::Error) -> String {
    let text = error.render().to_string();
    let text = text.trim_end();
    text.strip_prefix("error: ").unwrap_or(text).to_string()
}
