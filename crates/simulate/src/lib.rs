//! datamule-simulate: Monte Carlo execution of plans (issue 29). Robots start late and drive at
//! a speed a little off the plan's, nodes move a little off theirs; the simulator drives each
//! plan under such errors many times and reports what a team in a real field would collect,
//! when it would finish, and how close its robots would come.
//!
//! - [`simulate`] / [`simulate_with_progress`]: `runs` executions with errors drawn from a
//!   seed ([`SimulationParams`]: start delay `U[0, S]`, speed factors `1 + U[−P, P]` per robot
//!   and per node), under a [`Policy`] (`open`, `reactive`, `resync`), summarised in a
//!   [`SimulationSummary`] (docs/model.md, "Execution model and the simulator").
//! - [`run_once`]: one execution with given errors ([`RunNoise`]), a [`RunResult`].
//!
//! The simulator has its own execution model, read from the plan file alone (its scenario copy
//! and its timed segments): node orbits, the rate staircase of Eqs. 4-5 integrated exactly
//! (the robot–node phase is linear in time on a stay, so zone-border crossings are found in
//! closed form), and a closest approach certified within [`SEPARATION_TOLERANCE`]. It depends
//! on `datamule-format` only among datamule crates, does no IO and reads no clock.
//!
//! ```
//! use datamule_simulate::{Policy, SimulationParams, simulate};
//! let plan = datamule_format::PlanFile::from_json_str(
//!     include_str!("../tests/data/one-node.json"), "one-node.json")?;
//! // No errors: the plan as written, all data, the planned time.
//! let exact = simulate(&plan, &SimulationParams::new(3))?.summary;
//! assert_eq!((exact.runs_all_data, exact.visits_short), (3, 0));
//! assert!((exact.mission_time.max - plan.metrics.full_time).abs() < 1e-9);
//! // Up to 1 s late and open-loop, some runs leave the node with part of its data...
//! let late = SimulationParams::new(50).start_delay(1.0).seed(1);
//! assert!(simulate(&plan, &late)?.summary.visits_short > 0);
//! // ...a robot that loops until the download is complete reads everything.
//! let reactive = simulate(&plan, &late.policy(Policy::Reactive))?.summary;
//! assert_eq!(reactive.runs_all_data, 50);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

/// Exact integration of a download over a stay.
mod download;
/// Why a simulation refused.
pub mod error;
/// One robot's run under a policy.
mod execute;
/// The simulator's model of a plan.
mod model;
/// The parameters.
pub mod params;
/// The closest approach of two executed robots.
mod separation;
/// The entry points.
mod simulate;
/// Results and the summary.
pub mod summary;
/// A robot's executed motion.
mod trajectory;

pub use error::SimulationError;
pub use execute::{DATA_TOLERANCE, MAX_EXTRA_LOOPS};
pub use model::BORDER_SLACK;
pub use params::{DEFAULT_RUNS, Policy, SimulationParams};
pub use separation::{MAX_WINDOWS, SEPARATION_TOLERANCE};
pub use simulate::{RunNoise, run_once, simulate, simulate_with_progress};
pub use summary::{MissionTimes, RunResult, Simulation, SimulationSummary};
