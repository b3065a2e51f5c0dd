//! datamule-cli: the `datamule` command line and the outputs it writes.
//!
//! - [`cli::run`]: the command line with an injected writer (what `main` calls).
//! - [`svg::plan_svg`] (Fig. 4), [`chart::times_chart`], [`animation::plan_html`], [`trajectory::trajectory_csv`],
//!   [`report::summary_tables`] (Fig. 2, Fig. 3, Table 2): the outputs of `datamule plan`.
//! - [`mtsp::mtsp_command`], [`mtsp::parse_tsplib`]: the min-max mTSP benchmark on TSPLIB files.
//! - [`sweep`]: many plans over seeds, agent counts and presets, with the paper's charts.
//! - [`simulate::run_simulate`]: Monte Carlo execution of plan files (`datamule-simulate`).
//!
//! The planning itself is the `datamule` library; the verifier is `datamule-verify`.

/// The HTML animation of a plan.
pub mod animation;
/// Output files written whole or not at all.
pub mod atomic;
/// The SVG writer of the charts, and the palette of every figure.
pub mod chart;
/// `validate` and `verify` over many files.
mod check;
/// The `datamule` command line.
pub mod cli;
/// Why a command failed, exit codes, and the closed-pipe-tolerant standard output.
pub mod error;
/// Escaping of ids and names for XML, HTML script blocks and CSV.
pub mod escape;
/// The `export` command: plans as MAVLink missions, ROS 2 MCAP and CSV.
pub mod export;
/// `import` and the `--geojson` output.
pub mod geo;
/// Reading scenario and plan files.
mod input;
/// The `mtsp` command and the TSPLIB reader.
pub mod mtsp;
/// Progress bars on standard error.
mod progress;
/// The `replan` command: a plan replanned from where the team is.
pub mod replan;
/// The tables `datamule plan` prints.
pub mod report;
pub mod self_check;
/// The `simulate` command: Monte Carlo execution of plans.
pub mod simulate;
/// SVG figures of plans (the paper's Fig. 4).
pub mod svg;
/// Sweeps over seeds, agent counts and presets, with the paper's charts.
pub mod sweep;
/// Sampled trajectories (CSV) for controllers and simulators.
pub mod trajectory;

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
