//! Sweeps like the paper's figures: many runs over seeds, agent counts and presets, one JSON
//! line per run, and the charts of Fig. 2 (Algorithm 2's estimate against the planned time) and
//! Fig. 3 (full and top-priority collection time) with the spread over seeds.
//!
//! A sweep is a fixed, ordered list of runs ([`runs`](fn@crate::sweep::runs)): scenario, then seed, then preset, then
//! `k`. [`Shard`](crate::sweep::Shard) `I/N` keeps the runs whose position is `I` modulo `N`, so `N` independent
//! jobs (a job array on a cluster scheduler) cover the sweep exactly once and their JSON lines,
//! concatenated in any order, chart the same as one run ([`read_records`](crate::sweep::read_records), [`fig2_svg`](crate::sweep::fig2_svg),
//! [`fig3_svg`](crate::sweep::fig3_svg) sort and group them), and
//! [`merge_shards`](crate::sweep::merge_shards) (`sweep --merge`) puts them back in sweep order,
//! byte-identical to the unsharded `sweep.jsonl` (`contrib/slurm/`, `docs/slurm.md`).
//!
//! ```
//! use datamule_cli::sweep::Shard;
//! let shard: Shard = "1/3".parse()?;
//! let kept: Vec<usize> = (0..7).filter(|&run| shard.keeps(run)).collect();
//! assert_eq!(kept, vec![1, 4]);
//! assert!("3/3".parse::<Shard>().is_err());
//! # Ok::<(), datamule_cli::sweep::SweepError>(())
//! ```

/// Fig. 2 and Fig. 3 from the records.
pub mod charts;
/// `datamule sweep`: arguments and command.
pub mod command;
/// The journal that lets a killed sweep resume.
pub mod journal;
/// Records, their spread and the preset comparison.
pub mod records;
/// The runs of a sweep and running them.
pub mod runs;
/// Pieces of a sweep for job arrays.
pub mod shard;
#[cfg(test)]
mod tests;

pub use charts::{fig2_svg, fig3_svg};
pub use command::{SweepArgs, SweepCommandError, parse_counts, parse_seeds, sweep_command};
pub use records::{Spread, SweepError, SweepRecord, comparison_table, read_records, spread};
pub use runs::{RunSpec, ScenarioSource, SweepSpec, run_sweep, run_sweep_with_progress, runs};
pub use shard::{Shard, merge_shards};
