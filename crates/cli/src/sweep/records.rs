//! The records of a sweep: one JSON line per run ([`SweepRecord`]), reading them back, their
//! spread over seeds and the paired comparison of the presets.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use datamule::Preset;

/// One run of a sweep: one JSON line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRecord {
    /// The scenario's label (file name, `paper`, or `generated-N-M-sS`).
    pub scenario: String,
    /// The seed (planner; for generated scenarios also the generator).
    pub seed: u64,
    /// Agents.
    pub k: usize,
    /// The preset.
    pub preset: Preset,
    /// Full collection time, seconds (`None` if planning failed).
    pub full_time: Option<f64>,
    /// When every top-priority node has been read, seconds.
    pub priority_time: Option<f64>,
    /// Algorithm 2's estimate, seconds.
    pub estimated_time: Option<f64>,
    /// Sensor-node visits per transmission zone.
    pub zone_counts: Vec<u32>,
    /// The lower bound on the full collection time ([`datamule::bounds::lower_bound`]), seconds.
    pub lower_bound: Option<f64>,
    /// `full_time / lower_bound`.
    pub ratio: Option<f64>,
    /// Wall-clock seconds of the run (0 without timing).
    pub seconds: f64,
    /// Why planning failed, if it did.
    pub error: Option<String>,
}

/// Why a sweep could not run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// `I/N` is not two integers with `0 <= I < N`.
    #[error("bad shard `{text}`: expected I/N with 0 <= I < N, e.g. 0/4")]
    BadShard {
        /// What was given.
        text: String,
    },
    /// Nothing to sweep: give at least one seed, agent count and preset.
    #[error("empty sweep: give at least one seed, one agent count and one preset")]
    Empty,
    /// A generated scenario could not be made.
    #[error("generating the scenario for seed {seed} failed")]
    Generate {
        /// The seed.
        seed: u64,
        /// Why.
        #[source]
        source: datamule::generate::GenerateError,
    },
    /// A generated scenario is invalid (a generator bug).
    #[error("the generated scenario for seed {seed} is invalid")]
    Scenario {
        /// The seed.
        seed: u64,
        /// Why.
        #[source]
        source: datamule::ScenarioError,
    },
    /// Writing a record failed.
    #[error("cannot write the sweep output")]
    Write(#[source] std::io::Error),
    /// `--resume` found the journal of another sweep (other scenarios, seeds, agent counts,
    /// presets, shard or timing): run without `--resume` to start again, or resume with the
    /// arguments of that sweep.
    #[error(
        "{path}: the journal of another sweep (other arguments); run without --resume to start \
         again"
    )]
    Journal {
        /// The journal file.
        path: String,
    },
    /// A file given to `--merge` is not named like a shard's output.
    #[error("{name}: not a shard's output: `sweep --shard I/N` writes sweep-I-of-N.jsonl")]
    ShardFileName {
        /// The file name.
        name: String,
    },
    /// The shards given to `--merge` are not every piece of one sweep exactly once.
    #[error("cannot merge the shards: {problem}")]
    ShardSet {
        /// What is wrong, naming the shards (`I/N`).
        problem: String,
    },
    /// Line `line` of a sweep file is not a record.
    #[error("line {line} of the sweep output is not a record")]
    Parse {
        /// 1-based line number.
        line: usize,
        /// Why.
        #[source]
        source: serde_json::Error,
    },
}

/// Reads JSON lines of [`SweepRecord`]s (blank lines skipped), e.g. the concatenated outputs
/// of every shard.
///
/// # Errors
/// [`SweepError::Parse`] naming the first line that is not a record.
pub fn read_records(text: &str) -> Result<Vec<SweepRecord>, SweepError> {
    text.lines()
        .enumerate()
        .filter(|(_, line)| !line.trim().is_empty())
        .map(|(index, line)| {
            serde_json::from_str(line).map_err(|source| SweepError::Parse {
                line: index + 1,
                source,
            })
        })
        .collect()
}

/// Mean, minimum and maximum of one quantity per (series, k) over the seeds (and scenarios).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Agents.
    pub k: usize,
    /// The mean.
    pub mean: f64,
    /// The smallest value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
    /// How many runs.
    pub runs: usize,
}

/// The spread of `value` per `k` over the records of `preset` that have it, ordered by `k`.
pub fn spread(
    records: &[SweepRecord],
    preset: Preset,
    value: impl Fn(&SweepRecord) -> Option<f64>,
) -> Vec<Spread> {
    let mut by_k: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
    for record in records.iter().filter(|r| r.preset == preset) {
        if let Some(v) = value(record).filter(|v| v.is_finite()) {
            by_k.entry(record.k).or_default().push(v);
        }
    }
    by_k.into_iter()
        .map(|(k, values)| Spread {
            k,
            mean: values.iter().sum::<f64>() / values.len() as f64,
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            runs: values.len(),
        })
        .collect()
}

/// The paired comparison of the two presets in Markdown: one row per (scenario, seed, k) run by
/// both, with the gain `1 - improved / paper` of the full time, both top-priority times, the
/// lower bound and both ratios; then the mean, smallest and largest gain per `k`, and how many
/// runs have a worse top-priority time. Empty when no run pairs up.
pub fn comparison_table(records: &[SweepRecord]) -> String {
    let mut pairs: BTreeMap<(String, u64, usize), [Option<&SweepRecord>; 2]> = BTreeMap::new();
    for record in records {
        let slot = match record.preset {
            Preset::Paper => 0,
            Preset::Improved => 1,
        };
        pairs
            .entry((record.scenario.clone(), record.seed, record.k))
            .or_default()[slot] = Some(record);
    }
    let mut text = String::from(
        "| scenario | seed | k | paper full s | improved full s | gain | paper top-priority s \
         | improved top-priority s | LB s | paper ratio | improved ratio |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut gains: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
    let (mut runs, mut worse) = (0, 0);
    let number =
        |v: Option<f64>, digits: usize| v.map_or("-".to_owned(), |v| format!("{v:.digits$}"));
    for ((scenario, seed, k), [paper, improved]) in &pairs {
        let (Some(paper), Some(improved)) = (paper, improved) else {
            continue;
        };
        let (Some(p), Some(i)) = (paper.full_time, improved.full_time) else {
            continue;
        };
        let gain = 100.0 * (1.0 - i / p);
        gains.entry(*k).or_default().push(gain);
        runs += 1;
        if let (Some(a), Some(b)) = (paper.priority_time, improved.priority_time)
            && b > a
        {
            worse += 1;
        }
        let _ = writeln!(
            text,
            "| {scenario} | {seed} | {k} | {p:.1} | {i:.1} | {gain:.1} % | {} | {} | {} | {} | {} |",
            number(paper.priority_time, 1),
            number(improved.priority_time, 1),
            number(paper.lower_bound, 1),
            number(paper.ratio, 2),
            number(improved.ratio, 2),
        );
    }
    if runs == 0 {
        return String::new();
    }
    text.push_str("\n| k | mean gain | min | max |\n|---:|---:|---:|---:|\n");
    let row = |label: String, values: &[f64], text: &mut String| {
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let _ = writeln!(text, "| {label} | {mean:.1} % | {min:.1} % | {max:.1} % |");
    };
    let mut all = Vec::new();
    for (k, values) in &gains {
        row(k.to_string(), values, &mut text);
        all.extend_from_slice(values);
    }
    row("all".to_owned(), &all, &mut text);
    let _ = writeln!(
        text,
        "\nTop-priority time worse than the paper preset's in {worse} of {runs} runs."
    );
    text
}
