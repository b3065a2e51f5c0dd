//! The `datamule` command line: `plan`, `validate`, `generate`, `import`, `mtsp`, `verify` and
//! `draw`.
//!
//! [`run`](crate::cli::run) takes the arguments (without the program name) and a writer for standard output, so
//! tests call it with real argument vectors. With no subcommand it runs `plan` with its
//! defaults: the embedded paper scenario for k = 2, 3, 4, 5.

use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};
use rayon::prelude::*;

pub use crate::error::CliError;
use crate::error::usage;
use crate::input::PresetArg;
pub use crate::input::load_scenario;
use crate::input::{embedded_scenario, read_plan};
use crate::report;
use datamule::PlanFile;
use datamule::generate::{GenerateParams, generate};
use datamule::plan::{PlanOptions, Progress, plan_with_progress};
use datamule::{Format, Preset, Scenario};

/// The paper's scenario (`scenarios/paper.ron`), embedded as the default of `plan`.
pub use datamule::PAPER_SCENARIO;

/// The default output directory of `plan`.
pub const DEFAULT_OUT_DIR: &str = "plans";

/// The default agent counts of `plan`: the paper's k = 2..5.
pub const DEFAULT_AGENTS: [usize; 4] = [2, 3, 4, 5];

#[derive(Debug, Parser)]
#[command(
    name = "datamule",
    version,
    about = "Path planning for data-collecting Dubins-car teams with priority and moving sensor nodes",
    long_about = "Path planning for data-collecting Dubins-car teams with priority and moving \
                  sensor nodes (Algorithms 1-5 of the paper).\n\nWithout a subcommand, runs \
                  `datamule plan` on the embedded paper scenario for k = 2, 3, 4, 5.",
    after_help = crate::error::EXIT_CODES_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Plan a scenario for each number of agents; print the paper's tables and write plans,
    /// figures and animations.
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Plan(PlanArgs),
    /// Check scenario files: one line per file, `FILE: ok (...)` or its problems.
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Validate {
        /// Scenario files (RON, or JSON for `.json` or text starting with `{`).
        #[arg(value_name = "SCENARIO", required = true)]
        scenarios: Vec<PathBuf>,
    },
    /// Generate a random valid scenario in the paper's style (RON on standard output or to
    /// --out).
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Generate(GenerateArgs),
    /// Import a GeoJSON field (Points with a `role` are nodes, Polygons obstacles; longitude/
    /// latitude projected to metres) and write it as a scenario (see docs/geojson.md).
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Import(crate::geo::ImportArgs),
    /// Solve a TSPLIB instance as a min-max mTSP with Algorithm 2 (benchmark mode); the last
    /// line printed is the longest tour length.
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Mtsp(crate::mtsp::MtspArgs),
    /// Run many plans over seeds, agent counts and presets: one JSON line per run, the
    /// paper's Fig. 2 and Fig. 3 as SVG with the spread over seeds; `--shard I/N` for job
    /// arrays.
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Sweep(crate::sweep::SweepArgs),
    /// Execute plan files many times with robots that start late and drive a little off their
    /// speed (Monte Carlo): data collected, visits short, mission times, separation.
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Simulate(crate::simulate::SimulateArgs),
    /// Replan a plan at time T from where the team is: a robot lost (--lost N) or late (--late
    /// N:S), sensor nodes added (--add FILE) or removed (--remove ID); writes a version 2 plan.
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Replan(crate::replan::ReplanArgs),
    /// Export a plan for the robots: MAVLink missions (QGroundControl .plan, QGC WPL 110
    /// waypoints), ROS 2 MCAP or CSV waypoints (see docs/export.md).
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Export(crate::export::ExportArgs),
    /// Check plan files (Definition 1): one line per plan, `PLAN: viable (...)` or its
    /// violations.
    ///
    /// Each plan is checked against the copy of its scenario inside the plan; with `--scenario
    /// S`, that copy must equal S and the plan is checked against S.
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Verify {
        /// Check every plan against this scenario file (RON or JSON).
        #[arg(long, value_name = "SCENARIO")]
        scenario: Option<PathBuf>,
        /// Replanned plans: also check that every executed prefix is this original plan's.
        #[arg(long, value_name = "PLAN")]
        original: Option<PathBuf>,
        /// Plan files written by `datamule plan`.
        #[arg(value_name = "PLAN", required = true)]
        plans: Vec<PathBuf>,
    },
    /// Draw a plan file on its own: write its SVG figure and HTML animation (from the scenario
    /// copy inside the plan).
    #[command(after_help = crate::error::EXIT_CODES_HELP)]
    Draw {
        /// The plan JSON written by `datamule plan`.
        plan: PathBuf,
        /// Output directory [default: the plan's directory]; files are named after the plan.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        #[command(flatten)]
        geojson: crate::geo::GeoJsonArgs,
    },
}

#[derive(Debug, Args, Default)]
struct PlanArgs {
    /// The scenario file (default: the embedded paper scenario, scenarios/paper.ron).
    scenario: Option<PathBuf>,
    /// Agent counts k: a comma-separated list and/or ranges `A..B`, e.g. `2..5` or `2,4`; each
    /// run uses the scenario's first k start nodes [default: 2..5, limited to the start nodes
    /// listed].
    #[arg(long, value_name = "K,...")]
    agents: Option<String>,
    /// Seed of both colonies [default: the scenario's `seed`, which is 0, the default seed of
    /// every command, unless the file sets it; the embedded scenario sets 2].
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// Output directory (created if missing); each run writes into its own folder `DIR/NAME`,
    /// named after the scenario file (`paper` for the embedded scenario), replacing the plans
    /// of an earlier run there.
    #[arg(long, value_name = "DIR", default_value = DEFAULT_OUT_DIR)]
    out: PathBuf,
    /// Parameter preset [default: the scenario's `solver.preset`, which is `paper`, the default
    /// preset of every command, unless the file says otherwise].
    #[arg(long, value_enum)]
    preset: Option<PresetArg>,
    /// Also write a trajectory CSV per agent (t, x, y, heading, turn rate) sampled every --dt.
    #[arg(long)]
    trajectory: bool,
    /// Sampling step of --trajectory, seconds [default: 0.1].
    #[arg(long, value_name = "SECONDS", requires = "trajectory")]
    dt: Option<f64>,
    /// Do not write the SVG figures.
    #[arg(long)]
    no_svg: bool,
    /// Do not write the HTML animations.
    #[arg(long)]
    no_animation: bool,
    #[command(flatten)]
    geojson: crate::geo::GeoJsonArgs,
    #[command(flatten)]
    timing: crate::input::TimingArgs,
}

#[derive(Debug, Args)]
struct GenerateArgs {
    /// Number of sensor nodes.
    #[arg(long, value_name = "N", default_value_t = 40)]
    nodes: usize,
    /// Number of obstacles.
    #[arg(long, value_name = "M", default_value_t = 15)]
    obstacles: usize,
    /// Number of start nodes listed (so `plan` can use k = 1 up to this many agents).
    #[arg(long, value_name = "COUNT", default_value_t = 5)]
    start_nodes: usize,
    /// Seed of the generator, also written as the scenario's seed [default: 0, the default
    /// seed of every command].
    #[arg(long, value_name = "S", default_value_t = datamule::format::DEFAULT_SEED, hide_default_value = true)]
    seed: u64,
    /// Side of the square field, metres.
    #[arg(long, value_name = "METRES", default_value_t = 200.0)]
    field: f64,
    /// Write to this file instead of standard output (`.json` writes JSON).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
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
        Some(Command::Validate { scenarios }) => crate::check::run_validate(&scenarios, out),
        Some(Command::Generate(args)) => run_generate(&args, out),
        Some(Command::Import(args)) => crate::geo::run_import(&args, out),
        Some(Command::Mtsp(args)) => crate::mtsp::mtsp_command(&args, out)
            .map(|_| ())
            .map_err(CliError::Mtsp),
        Some(Command::Sweep(args)) => {
            crate::sweep::sweep_command(&args, out).map_err(CliError::Sweep)
        }
        Some(Command::Simulate(args)) => crate::simulate::run_simulate(&args, out),
        Some(Command::Export(args)) => crate::export::run_export(&args, out),
        Some(Command::Replan(args)) => crate::replan::run_replan(&args, out),
        Some(Command::Verify {
            scenario,
            original,
            plans,
        }) => crate::check::run_verify(scenario.as_deref(), original.as_deref(), &plans, out),
        Some(Command::Draw {
            plan,
            out: dir,
            geojson,
        }) => run_draw(&plan, dir.as_deref(), &geojson, out),
    }
}

impl PlanArgs {
    fn default_for_bare_run() -> PlanArgs {
        PlanArgs {
            out: PathBuf::from(DEFAULT_OUT_DIR),
            ..PlanArgs::default()
        }
    }
}

fn run_plan(args: &PlanArgs, out: &mut impl Write) -> Result<(), CliError> {
    let (origin, scenario) = load_scenario(args.scenario.as_deref())?;
    let scenario = args.timing.apply(&origin, scenario)?;
    args.geojson.check()?;
    let dt = args.dt.unwrap_or(DEFAULT_DT);
    if !(dt.is_finite() && dt > 0.0) {
        return Err(usage(format!(
            "--dt must be a positive number of seconds, got {dt}"
        )));
    }
    let agent_counts = match &args.agents {
        Some(text) => crate::sweep::parse_counts(text).map_err(usage)?,
        None => default_agent_counts(&scenario),
    };
    let max = scenario.starts().len().min(scenario.sensors().len());
    if let Some(k) = agent_counts.iter().find(|&&k| k > max) {
        return Err(usage(format!(
            "--agents {k}: {origin} has {} start nodes and {} sensor nodes, so k can be at most {max}",
            scenario.starts().len(),
            scenario.sensors().len(),
        )));
    }
    let seed = args.seed.unwrap_or(scenario.seed());
    let preset = args.preset.map_or(scenario.solver().preset, Preset::from);
    let dir = args.out.join(output_folder(args.scenario.as_deref()));
    std::fs::create_dir_all(&dir).map_err(|source| CliError::Write {
        path: dir.display().to_string(),
        source,
    })?;

    // Steps: per k, its sub-paths and the finished plan, and for the improved preset 100 more
    // for the search (the share of its stay budget spent, which is where its time goes).
    let search_steps = if preset == Preset::Improved { 100 } else { 0 };
    let bar = crate::progress::progress_bar(
        agent_counts.iter().sum::<usize>() + agent_counts.len() * (1 + search_steps),
    );
    // The agent counts are independent runs: plan them in parallel, collect in order (so the
    // first failing k is reported, whatever the threads).
    let results: Vec<Result<PlanFile, CliError>> = agent_counts
        .par_iter()
        .map(|&k| {
            let options = PlanOptions::new(k).seed(seed).preset(preset);
            let searched = std::sync::atomic::AtomicUsize::new(0);
            // Advances the bar to `percent` of this k's search steps.
            let search_to = |bar: &indicatif::ProgressBar, percent: usize| {
                let before = searched.fetch_max(percent, std::sync::atomic::Ordering::Relaxed);
                if percent > before {
                    bar.inc((percent - before) as u64);
                }
            };
            plan_with_progress(&scenario, &options, &|event| {
                if let Some(bar) = &bar {
                    match event {
                        Progress::Clustering => bar.set_message(format!("k = {k}: clustering")),
                        Progress::Reference => {
                            bar.set_message(format!("k = {k}: the paper preset's plan"));
                        }
                        Progress::Search { permille } => {
                            bar.set_message(format!("k = {k}: improved search"));
                            search_to(bar, permille as usize * search_steps / 1000);
                        }
                        Progress::SubPath { agent, .. } => {
                            search_to(bar, search_steps);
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
            // Every plan passes the independent verifier before anything is written.
            .and_then(|plan| crate::self_check::verified_plan(&scenario, plan, &origin))
        })
        .collect();
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    // Nothing is written unless every k planned, so a failure leaves no half-finished folder.
    let plans: Vec<PlanFile> = results.into_iter().collect::<Result<_, _>>()?;
    if args.trajectory {
        for agent in plans.iter().flat_map(|plan| &plan.agents) {
            crate::trajectory::check_sample_count(agent, dt).map_err(CliError::Trajectory)?;
        }
    }
    remove_earlier_outputs(&dir)?;
    for plan in &plans {
        write_outputs(&scenario, plan, args, &dir, dt)?;
    }
    let summary = report::summary_tables(&origin, &plans, &dir);
    let summary = format!("{summary}\n{}", report::bound_table(&scenario, &plans));
    write_file(&dir.join("summary.txt"), &summary)?;
    write_file(
        &dir.join("metrics.csv"),
        &report::metrics_csv(&output_folder(args.scenario.as_deref()), &plans),
    )?;
    if !args.no_svg {
        write_file(&dir.join("times.svg"), &crate::chart::times_chart(&plans))?;
    }
    out.write_all(summary.as_bytes()).map_err(CliError::Stdout)
}

/// The sampling step of `--trajectory` without `--dt`, seconds.
pub const DEFAULT_DT: f64 = 0.1;

/// The folder under `--out` a `plan` run writes into: the scenario file's stem, or `paper` for
/// the embedded scenario.
pub fn output_folder(scenario: Option<&Path>) -> String {
    scenario.and_then(Path::file_stem).map_or_else(
        || "paper".to_string(),
        |stem| stem.to_string_lossy().into_owned(),
    )
}

/// Removes what an earlier `plan` run wrote into `dir` (`plan-k*` files, the summary, the
/// metrics and the chart), so old and new outputs never mix; other files stay.
fn remove_earlier_outputs(dir: &Path) -> Result<(), CliError> {
    let entries = std::fs::read_dir(dir).map_err(|source| CliError::Read {
        path: dir.display().to_string(),
        source,
    })?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let ours = name.starts_with("plan-k")
            || matches!(name.as_str(), "summary.txt" | "metrics.csv" | "times.svg");
        if ours && entry.path().is_file() {
            std::fs::remove_file(entry.path()).map_err(|source| CliError::Write {
                path: entry.path().display().to_string(),
                source,
            })?;
        }
    }
    Ok(())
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

fn write_outputs(
    scenario: &Scenario,
    plan: &PlanFile,
    args: &PlanArgs,
    dir: &Path,
    dt: f64,
) -> Result<(), CliError> {
    let stem = format!("plan-k{}", plan.k);
    write_file(&dir.join(format!("{stem}.json")), &plan.to_json_string())?;
    if !args.no_svg {
        write_file(
            &dir.join(format!("{stem}.svg")),
            &crate::svg::plan_svg(scenario, plan),
        )?;
    }
    if !args.no_animation {
        write_file(
            &dir.join(format!("{stem}.html")),
            &crate::animation::plan_html(scenario, plan),
        )?;
    }
    args.geojson.write(plan, dir, &stem)?;
    if args.trajectory {
        for agent in &plan.agents {
            let path = dir.join(format!("{stem}-agent{}.csv", agent.agent + 1));
            write_file(
                &path,
                &crate::trajectory::trajectory_csv(agent, scenario.robot().speed, dt)
                    .map_err(CliError::Trajectory)?,
            )?;
        }
    }
    Ok(())
}

fn write_file(path: &Path, text: &str) -> Result<(), CliError> {
    crate::atomic::write_atomic(path, text).map_err(|source| CliError::Write {
        path: path.display().to_string(),
        source,
    })
}

fn run_generate(args: &GenerateArgs, out: &mut impl Write) -> Result<(), CliError> {
    if args.start_nodes == 0 || args.nodes == 0 {
        return Err(usage(
            "--nodes and --start-nodes must be at least 1 (every agent needs a sensor node)",
        ));
    }
    if args.nodes < args.start_nodes {
        return Err(usage(format!(
            "--nodes {} is fewer than --start-nodes {}: every agent needs a sensor node to read",
            args.nodes, args.start_nodes
        )));
    }
    if !(args.field.is_finite() && args.field > 0.0) {
        return Err(usage(format!(
            "--field must be a positive number of metres, got {}",
            args.field
        )));
    }
    let params = GenerateParams::new(args.nodes, args.obstacles, args.start_nodes)
        .seed(args.seed)
        .field_size(args.field);
    let model = generate(&params).map_err(CliError::Generate)?;
    let ron = format!(
        "// Made by `datamule generate --nodes {} --obstacles {} --start-nodes {} --seed {} --field {}`.\n{}",
        args.nodes,
        args.obstacles,
        args.start_nodes,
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

fn run_draw(
    path: &Path,
    dir: Option<&Path>,
    geojson: &crate::geo::GeoJsonArgs,
    out: &mut impl Write,
) -> Result<(), CliError> {
    geojson.check()?;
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
    if let Some(geojson) = geojson.write(&plan, &dir, &stem)? {
        writeln!(out, "wrote {}", geojson.display()).map_err(CliError::Stdout)?;
    }
    writeln!(out, "wrote {} and {}", svg.display(), html.display()).map_err(CliError::Stdout)
}
