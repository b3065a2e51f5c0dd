//! What a sweep runs ([`SweepSpec`](crate::sweep::SweepSpec), [`runs`](fn@crate::sweep::runs)) and running it ([`run_sweep`](crate::sweep::run_sweep)).

use std::collections::BTreeMap;
use std::io::Write;
use std::time::Instant;

use rayon::prelude::*;

use datamule::bounds::lower_bound;
use datamule::generate::{GenerateParams, generate};
use datamule::plan::{PlanOptions, plan};
use datamule::{Preset, Scenario};

use super::journal::Journal;
use super::{Shard, SweepError, SweepRecord};

/// Where the scenarios of a sweep come from.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioSource {
    /// Fixed scenarios, each run with every seed as the planner's seed.
    Fixed(Vec<(String, Scenario)>),
    /// A generated scenario per seed (`datamule generate` with that seed, the given counts and
    /// field side, as many start nodes as the largest `k`); the seed also seeds the planner.
    Generated {
        /// Sensor nodes.
        nodes: usize,
        /// Obstacles.
        obstacles: usize,
        /// Field side, metres.
        field: f64,
    },
}

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// The scenarios.
    pub scenarios: ScenarioSource,
    /// The seeds.
    pub seeds: Vec<u64>,
    /// The agent counts.
    pub agents: Vec<usize>,
    /// The presets.
    pub presets: Vec<Preset>,
    /// Which piece of the sweep to run.
    pub shard: Shard,
    /// Record wall-clock seconds per run (`false`: 0, for byte-identical outputs).
    pub timing: bool,
    /// Timing tolerances set on every generated scenario (fixed ones carry them already).
    pub tolerances: crate::input::TimingArgs,
}

impl SweepSpec {
    /// A text that tells this sweep from any other (scenarios, by label and content, seeds,
    /// agent counts, presets, shard and timing): the key of its [`Journal`].
    pub fn key(&self) -> String {
        use std::hash::{Hash, Hasher};
        let scenarios = match &self.scenarios {
            ScenarioSource::Fixed(list) => list
                .iter()
                .map(|(label, scenario)| {
                    // SipHash with fixed keys: the same text on every run and machine.
                    let mut hasher = std::collections::hash_map::DefaultHasher::new();
                    scenario.model().to_json_string().hash(&mut hasher);
                    format!("{label}:{:016x}", hasher.finish())
                })
                .collect::<Vec<_>>()
                .join(","),
            ScenarioSource::Generated {
                nodes,
                obstacles,
                field,
            } => format!("generated {nodes},{obstacles} field {field}"),
        };
        let key = format!(
            "scenarios {scenarios}; seeds {:?}; agents {:?}; presets {:?}; shard {}; timing {}",
            self.seeds, self.agents, self.presets, self.shard, self.timing
        );
        if self.tolerances.is_empty() {
            key
        } else {
            format!("{key}; tolerances {:?}", self.tolerances)
        }
    }
}

/// One run of the sweep, before it runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSpec {
    /// Index of the fixed scenario (0 for generated ones).
    pub scenario: usize,
    /// The seed.
    pub seed: u64,
    /// The preset.
    pub preset: Preset,
    /// Agents.
    pub k: usize,
}

/// Every run of `spec` in sweep order (scenario, seed, preset, k), before sharding.
pub fn runs(spec: &SweepSpec) -> Vec<RunSpec> {
    let scenarios = match &spec.scenarios {
        ScenarioSource::Fixed(list) => list.len(),
        ScenarioSource::Generated { .. } => 1,
    };
    let mut all = Vec::new();
    for scenario in 0..scenarios {
        for &seed in &spec.seeds {
            for &preset in &spec.presets {
                for &k in &spec.agents {
                    all.push(RunSpec {
                        scenario,
                        seed,
                        preset,
                        k,
                    });
                }
            }
        }
    }
    all
}

/// Runs this shard of the sweep and writes one JSON line per run to `out`, in sweep order,
/// and returns the records. A run whose planning fails is recorded with its error (the sweep
/// goes on).
///
/// The runs are independent and run in parallel on rayon's pool (`RAYON_NUM_THREADS` sets its
/// size); the output does not depend on the pool size, except for the `seconds` measured.
///
/// # Errors
/// [`SweepError::Empty`], [`SweepError::Generate`], [`SweepError::Scenario`],
/// [`SweepError::Write`].
pub fn run_sweep(spec: &SweepSpec, out: &mut impl Write) -> Result<Vec<SweepRecord>, SweepError> {
    run_sweep_with_progress(spec, out, &|_| {}, &|| {})
}

/// [`run_sweep`], telling `start` how many runs this shard has and calling `done` after each.
///
/// # Errors
/// As [`run_sweep`].
pub fn run_sweep_with_progress(
    spec: &SweepSpec,
    out: &mut impl Write,
    start: &dyn Fn(usize),
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SweepRecord>, SweepError> {
    run_sweep_journaled(spec, out, None, start, done)
}

/// [`run_sweep_with_progress`] with a [`Journal`]: runs it already holds are taken from it,
/// every other finished run is appended to it, so a killed sweep resumes where it was.
///
/// # Errors
/// As [`run_sweep`], and [`SweepError::Write`] when the journal cannot be written.
pub fn run_sweep_journaled(
    spec: &SweepSpec,
    out: &mut impl Write,
    journal: Option<&Journal>,
    start: &dyn Fn(usize),
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SweepRecord>, SweepError> {
    if spec.seeds.is_empty() || spec.agents.is_empty() || spec.presets.is_empty() {
        return Err(SweepError::Empty);
    }
    let max_k = spec.agents.iter().copied().max().unwrap_or(1);
    let mine: Vec<(usize, RunSpec)> = runs(spec)
        .into_iter()
        .enumerate()
        .filter(|(position, _)| spec.shard.keeps(*position))
        .collect();
    start(mine.len());
    // Generated scenarios first (one per seed this shard needs), in seed order.
    let mut generated: BTreeMap<u64, (String, Scenario)> = BTreeMap::new();
    if let ScenarioSource::Generated {
        nodes,
        obstacles,
        field,
    } = &spec.scenarios
    {
        for (_, run) in &mine {
            if let std::collections::btree_map::Entry::Vacant(entry) = generated.entry(run.seed) {
                let mut model = generate(
                    &GenerateParams::new(*nodes, *obstacles, max_k)
                        .seed(run.seed)
                        .field_size(*field),
                )
                .map_err(|source| SweepError::Generate {
                    seed: run.seed,
                    source,
                })?;
                spec.tolerances.set(&mut model);
                let scenario =
                    Scenario::from_file_model(model).map_err(|source| SweepError::Scenario {
                        seed: run.seed,
                        source,
                    })?;
                let label = format!("generated-{nodes}-{obstacles}-s{}", run.seed);
                entry.insert((label, scenario));
            }
        }
    }
    let scenario_of = |run: &RunSpec| -> Option<&(String, Scenario)> {
        match &spec.scenarios {
            ScenarioSource::Fixed(list) => list.get(run.scenario),
            ScenarioSource::Generated { .. } => generated.get(&run.seed),
        }
    };
    let records: Vec<SweepRecord> = mine
        .par_iter()
        .map(|(position, run)| {
            if let Some(record) = journal.and_then(|journal| journal.done(*position)) {
                done();
                return Ok(Some(record.clone()));
            }
            let record = scenario_of(run)
                .map(|(label, scenario)| run_one(label, scenario, *run, spec.timing));
            if let (Some(journal), Some(record)) = (journal, &record) {
                journal.append(*position, record)?;
            }
            done();
            Ok(record)
        })
        .collect::<Result<Vec<_>, SweepError>>()?
        .into_iter()
        .flatten()
        .collect();
    for record in &records {
        let line = serde_json::to_string(record).map_err(|e| SweepError::Write(e.into()))?;
        writeln!(out, "{line}").map_err(SweepError::Write)?;
    }
    Ok(records)
}

/// Plans one run and measures it.
fn run_one(label: &str, scenario: &Scenario, run: RunSpec, timing: bool) -> SweepRecord {
    let started = timing.then(Instant::now);
    let result = plan(
        scenario,
        &PlanOptions::new(run.k).seed(run.seed).preset(run.preset),
    );
    let seconds = started.map_or(0.0, |s| s.elapsed().as_secs_f64());
    let bound = lower_bound(scenario, run.k).ok().map(|b| b.value);
    let mut record = SweepRecord {
        scenario: label.to_owned(),
        seed: run.seed,
        k: run.k,
        preset: run.preset,
        full_time: None,
        priority_time: None,
        estimated_time: None,
        zone_counts: Vec::new(),
        lower_bound: bound,
        ratio: None,
        seconds,
        error: None,
    };
    match result {
        Ok(plan) => {
            let m = &plan.metrics;
            record.full_time = Some(m.full_time);
            record.priority_time = Some(m.priority_time);
            record.estimated_time = Some(m.estimated_time);
            record.zone_counts = m.zone_counts.clone();
            record.ratio = bound.filter(|&b| b > 0.0).map(|b| m.full_time / b);
        }
        Err(error) => record.error = Some(datamule::error::error_chain(&error)),
    }
    record
}
