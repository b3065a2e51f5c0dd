//! Sweeps like the paper's figures: many runs over seeds, agent counts and presets, one JSON
//! line per run, and the charts of Fig. 2 (Algorithm 2's estimate against the planned time) and
//! Fig. 3 (full and top-priority collection time) with the spread over seeds.
//!
//! A sweep is a fixed, ordered list of runs ([`runs`]): scenario, then seed, then preset, then
//! `k`. [`Shard`] `I/N` keeps the runs whose position is `I` modulo `N`, so `N` independent
//! jobs (a job array on a cluster scheduler) cover the sweep exactly once and their JSON lines,
//! concatenated in any order, chart the same as one run ([`read_records`], [`fig2_svg`],
//! [`fig3_svg`] sort and group them).
//!
//! ```
//! use datamule::sweep::Shard;
//! let shard: Shard = "1/3".parse()?;
//! let kept: Vec<usize> = (0..7).filter(|&run| shard.keeps(run)).collect();
//! assert_eq!(kept, vec![1, 4]);
//! assert!("3/3".parse::<Shard>().is_err());
//! # Ok::<(), datamule::sweep::SweepError>(())
//! ```

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write;
use std::str::FromStr;
use std::time::Instant;

use plotters::prelude::*;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use datamule::generate::{GenerateParams, generate};
use datamule::lower_bound::lower_bound;
use datamule::pipeline::{PlanOptions, plan};
use datamule::{Preset, Scenario};

/// Chart size, pixels.
pub const CHART_SIZE: (u32, u32) = (720, 480);

/// One piece `index` of `count` of a sweep (`index` in `0..count`), written `I/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This piece, `0..count`.
    pub index: usize,
    /// How many pieces.
    pub count: usize,
}

impl Shard {
    /// The whole sweep, `0/1`.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Whether run number `run` (its position in [`runs`]) belongs to this piece.
    pub fn keeps(&self, run: usize) -> bool {
        run % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = SweepError;

    fn from_str(text: &str) -> Result<Self, SweepError> {
        let bad = || SweepError::BadShard {
            text: text.to_owned(),
        };
        let (index, count) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = index.trim().parse().map_err(|_| bad())?;
        let count: usize = count.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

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
}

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
    /// The lower bound on the full collection time ([`crate::lower_bound`]), seconds.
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
    /// Line `line` of a sweep file is not a record.
    #[error("line {line} of the sweep output is not a record")]
    Parse {
        /// 1-based line number.
        line: usize,
        /// Why.
        #[source]
        source: serde_json::Error,
    },
    /// Drawing a chart failed.
    #[error("drawing the chart failed: {0}")]
    Chart(String),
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
    if spec.seeds.is_empty() || spec.agents.is_empty() || spec.presets.is_empty() {
        return Err(SweepError::Empty);
    }
    let max_k = spec.agents.iter().copied().max().unwrap_or(1);
    let mine: Vec<RunSpec> = runs(spec)
        .into_iter()
        .enumerate()
        .filter(|(position, _)| spec.shard.keeps(*position))
        .map(|(_, run)| run)
        .collect();
    // Generated scenarios first (one per seed this shard needs), in seed order.
    let mut generated: BTreeMap<u64, (String, Scenario)> = BTreeMap::new();
    if let ScenarioSource::Generated {
        nodes,
        obstacles,
        field,
    } = &spec.scenarios
    {
        for run in &mine {
            if let std::collections::btree_map::Entry::Vacant(entry) = generated.entry(run.seed) {
                let model = generate(
                    &GenerateParams::new(*nodes, *obstacles, max_k)
                        .seed(run.seed)
                        .field_size(*field),
                )
                .map_err(|source| SweepError::Generate {
                    seed: run.seed,
                    source,
                })?;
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
        .filter_map(|run| {
            scenario_of(run).map(|(label, scenario)| run_one(label, scenario, *run, spec.timing))
        })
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
        Err(error) => {
            let mut message = error.to_string();
            let mut source = std::error::Error::source(&error);
            while let Some(cause) = source {
                let _ = write!(message, ": {cause}");
                source = cause.source();
            }
            record.error = Some(message);
        }
    }
    record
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

/// One line of a chart: a label, a colour and its points.
struct Series {
    label: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<Spread>,
}

/// The presets present in `records`, paper first.
fn presets_of(records: &[SweepRecord]) -> Vec<Preset> {
    [Preset::Paper, Preset::Improved]
        .into_iter()
        .filter(|p| records.iter().any(|r| r.preset == *p))
        .collect()
}

fn preset_label(preset: Preset) -> &'static str {
    match preset {
        Preset::Paper => "paper",
        Preset::Improved => "improved",
    }
}

/// The paper's Fig. 2: Algorithm 2's estimate and the planned full collection time against
/// `k`, per preset, mean over the seeds with min-max bars, and the lower bound.
///
/// # Errors
/// [`SweepError::Chart`] if drawing fails.
pub fn fig2_svg(records: &[SweepRecord]) -> Result<String, SweepError> {
    let mut series = Vec::new();
    for (i, preset) in presets_of(records).into_iter().enumerate() {
        let color = palette(i);
        series.push(Series {
            label: format!("Alg. 2 estimate ({})", preset_label(preset)),
            color,
            dashed: true,
            points: spread(records, preset, |r| r.estimated_time),
        });
        series.push(Series {
            label: format!("planned t_full ({})", preset_label(preset)),
            color,
            dashed: false,
            points: spread(records, preset, |r| r.full_time),
        });
    }
    if let Some(&first) = presets_of(records).first() {
        series.push(Series {
            label: "lower bound".to_owned(),
            color: RGBColor(90, 90, 90),
            dashed: true,
            points: spread(records, first, |r| r.lower_bound),
        });
    }
    chart(
        "Data collection time of Algorithm 2 and Algorithm 3 (Fig. 2)",
        &series,
    )
}

/// The paper's Fig. 3: the full and the top-priority collection time against `k`, per preset,
/// mean over the seeds with min-max bars.
///
/// # Errors
/// [`SweepError::Chart`] if drawing fails.
pub fn fig3_svg(records: &[SweepRecord]) -> Result<String, SweepError> {
    let mut series = Vec::new();
    for (i, preset) in presets_of(records).into_iter().enumerate() {
        let color = palette(i);
        series.push(Series {
            label: format!("full ({})", preset_label(preset)),
            color,
            dashed: false,
            points: spread(records, preset, |r| r.full_time),
        });
        series.push(Series {
            label: format!("top priority ({})", preset_label(preset)),
            color,
            dashed: true,
            points: spread(records, preset, |r| r.priority_time),
        });
    }
    chart(
        "Full and high-priority data collection time (Fig. 3)",
        &series,
    )
}

fn palette(index: usize) -> RGBColor {
    const COLORS: [RGBColor; 4] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
    ];
    COLORS[index % COLORS.len()]
}

/// A line chart of time against k with min-max error bars.
fn chart(title: &str, series: &[Series]) -> Result<String, SweepError> {
    let err = |e: &dyn std::fmt::Display| SweepError::Chart(e.to_string());
    let ks: Vec<usize> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.k))
        .collect();
    let k_min = ks.iter().copied().min().unwrap_or(1) as f64;
    let k_max = ks.iter().copied().max().unwrap_or(1) as f64;
    let y_max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.max))
        .fold(0.0, f64::max)
        .max(1.0)
        * 1.1;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, CHART_SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((k_min - 0.5)..(k_max + 0.5), 0.0..y_max)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("number of agents k")
            .y_desc("time [s]")
            .x_labels(((k_max - k_min) as usize + 1).max(2))
            .x_label_formatter(&|x| format!("{x:.0}"))
            .draw()
            .map_err(|e| err(&e))?;
        for s in series {
            let color = s.color;
            let points: Vec<(f64, f64)> = s.points.iter().map(|p| (p.k as f64, p.mean)).collect();
            let style = ShapeStyle {
                color: color.to_rgba(),
                filled: false,
                stroke_width: 2,
            };
            let drawn = if s.dashed {
                chart.draw_series(DashedLineSeries::new(points.clone(), 6, 4, style))
            } else {
                chart.draw_series(LineSeries::new(points.clone(), style))
            }
            .map_err(|e| err(&e))?;
            let dashed = s.dashed;
            drawn.label(s.label.clone()).legend(move |(x, y)| {
                let pen = color.stroke_width(2);
                let piece = |from: i32, to: i32| PathElement::new(vec![(from, 0), (to, 0)], pen);
                // Three pieces: with gaps for a dashed series, touching for a solid one.
                let [a, b, c] = if dashed {
                    [(0, 6), (10, 16), (20, 24)]
                } else {
                    [(0, 8), (8, 16), (16, 24)]
                };
                EmptyElement::at((x, y)) + piece(a.0, a.1) + piece(b.0, b.1) + piece(c.0, c.1)
            });
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|&(x, y)| Circle::new((x, y), 3, color.filled())),
                )
                .map_err(|e| err(&e))?;
            chart
                .draw_series(s.points.iter().filter(|p| p.runs > 1).map(|p| {
                    ErrorBar::new_vertical(
                        p.k as f64,
                        p.min,
                        p.mean,
                        p.max,
                        color.stroke_width(1),
                        8,
                    )
                }))
                .map_err(|e| err(&e))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}

/// `datamule sweep`: the arguments.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    /// Scenario files (default: the embedded paper scenario); every seed plans each of them.
    pub scenarios: Vec<std::path::PathBuf>,
    /// Instead of files, generate a scenario per seed with NODES sensor nodes and OBSTACLES
    /// obstacles (as many start nodes as the largest k), e.g. `--generate 40,15`.
    #[arg(long, value_name = "NODES,OBSTACLES", value_delimiter = ',')]
    pub generate: Option<Vec<usize>>,
    /// Field side of generated scenarios, metres.
    #[arg(long, value_name = "METRES", default_value_t = 200.0)]
    pub field: f64,
    /// Seeds: a comma-separated list and/or ranges `A..B` (inclusive), e.g. `1..5` or `1,4,9`.
    #[arg(long, value_name = "SEEDS", default_value = "1..5")]
    pub seeds: String,
    /// Comma-separated agent counts.
    #[arg(
        long,
        value_name = "K,...",
        value_delimiter = ',',
        default_value = "2,3,4,5"
    )]
    pub agents: Vec<usize>,
    /// Comma-separated presets (`paper`, `improved`).
    #[arg(
        long,
        value_name = "PRESET,...",
        value_delimiter = ',',
        default_value = "paper,improved"
    )]
    pub presets: Vec<String>,
    /// Run only piece I of N (0 <= I < N): runs whose position in the sweep is I modulo N.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Output directory (created if missing): `sweep.jsonl` (or `sweep-I-of-N.jsonl`), and for an
    /// unsharded sweep `fig2.svg` and `fig3.svg`.
    #[arg(long, value_name = "DIR", default_value = "sweep")]
    pub out: std::path::PathBuf,
    /// Record 0 instead of wall-clock seconds (byte-identical outputs).
    #[arg(long)]
    pub no_timing: bool,
    /// Draw `fig2.svg` and `fig3.svg` from these JSON-lines files (e.g. every shard's output)
    /// instead of running a sweep.
    #[arg(long, value_name = "FILE", num_args = 1..)]
    pub charts: Vec<std::path::PathBuf>,
}

/// Why `datamule sweep` failed.
#[derive(Debug, thiserror::Error)]
pub enum SweepCommandError {
    /// Bad arguments.
    #[error("{0}")]
    Usage(String),
    /// A scenario file could not be read or is invalid.
    #[error(transparent)]
    Scenario(#[from] datamule::ScenarioError),
    /// The sweep failed.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A file could not be read or written.
    #[error("cannot access {path}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

/// Parses `1..5,8` into `[1, 2, 3, 4, 5, 8]` (ranges inclusive, order kept, duplicates dropped).
///
/// # Errors
/// [`SweepCommandError::Usage`] for anything else.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, SweepCommandError> {
    let bad =
        || SweepCommandError::Usage(format!("bad seeds `{text}`: expected e.g. 1..5 or 1,4,9"));
    let mut seeds = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        if let Some((a, b)) = part.split_once("..") {
            let a: u64 = a.trim().parse().map_err(|_| bad())?;
            let b: u64 = b.trim().parse().map_err(|_| bad())?;
            if b < a || b - a > 1_000_000 {
                return Err(bad());
            }
            seeds.extend(a..=b);
        } else {
            seeds.push(part.parse().map_err(|_| bad())?);
        }
    }
    let mut seen = std::collections::BTreeSet::new();
    seeds.retain(|s| seen.insert(*s));
    if seeds.is_empty() {
        return Err(bad());
    }
    Ok(seeds)
}

/// Runs `datamule sweep`, writing the files and a summary table to `out`.
///
/// # Errors
/// [`SweepCommandError`].
pub fn sweep_command(args: &SweepArgs, out: &mut impl Write) -> Result<(), SweepCommandError> {
    let io = |path: &std::path::Path| {
        let path = path.display().to_string();
        move |source| SweepCommandError::Io { path, source }
    };
    std::fs::create_dir_all(&args.out).map_err(io(&args.out))?;
    let records = if args.charts.is_empty() {
        let spec = sweep_spec(args)?;
        let name = if spec.shard == Shard::WHOLE {
            "sweep.jsonl".to_owned()
        } else {
            format!("sweep-{}-of-{}.jsonl", spec.shard.index, spec.shard.count)
        };
        let path = args.out.join(name);
        let mut file = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io(&path))?);
        let records = run_sweep(&spec, &mut file)?;
        file.flush().map_err(io(&path))?;
        writeln!(out, "{}: {} runs", path.display(), records.len()).map_err(io(&path))?;
        if spec.shard != Shard::WHOLE {
            return Ok(());
        }
        records
    } else {
        let mut records = Vec::new();
        for path in &args.charts {
            let text = std::fs::read_to_string(path).map_err(io(path))?;
            records.extend(read_records(&text)?);
        }
        records
    };
    let comparison = comparison_table(&records);
    if !comparison.is_empty() {
        let path = args.out.join("comparison.md");
        std::fs::write(&path, comparison).map_err(io(&path))?;
        writeln!(out, "{}", path.display()).map_err(io(&path))?;
    }
    for (name, svg) in [
        ("fig2.svg", fig2_svg(&records)?),
        ("fig3.svg", fig3_svg(&records)?),
    ] {
        let path = args.out.join(name);
        std::fs::write(&path, svg).map_err(io(&path))?;
        writeln!(out, "{}", path.display()).map_err(io(&path))?;
    }
    write_summary(&records, out).map_err(io(&args.out))?;
    Ok(())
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

/// The mean full time, top-priority time and bound ratio per preset and k.
fn write_summary(records: &[SweepRecord], out: &mut impl Write) -> std::io::Result<()> {
    writeln!(
        out,
        "preset    k  runs  full mean  (min..max)        priority mean  ratio mean"
    )?;
    for preset in presets_of(records) {
        let full = spread(records, preset, |r| r.full_time);
        let priority = spread(records, preset, |r| r.priority_time);
        let ratio = spread(records, preset, |r| r.ratio);
        for f in &full {
            let p = priority
                .iter()
                .find(|s| s.k == f.k)
                .map_or(f64::NAN, |s| s.mean);
            let q = ratio
                .iter()
                .find(|s| s.k == f.k)
                .map_or(f64::NAN, |s| s.mean);
            writeln!(
                out,
                "{:<8} {:>2} {:>5} {:>10.1}  ({:>7.1}..{:>7.1}) {:>14.1} {:>11.2}",
                preset_label(preset),
                f.k,
                f.runs,
                f.mean,
                f.min,
                f.max,
                p,
                q
            )?;
        }
    }
    Ok(())
}

/// The [`SweepSpec`] of the arguments.
fn sweep_spec(args: &SweepArgs) -> Result<SweepSpec, SweepCommandError> {
    let presets = args
        .presets
        .iter()
        .map(|name| match name.trim() {
            "paper" => Ok(Preset::Paper),
            "improved" => Ok(Preset::Improved),
            other => Err(SweepCommandError::Usage(format!(
                "unknown preset `{other}` (paper or improved)"
            ))),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let scenarios = match &args.generate {
        Some(counts) => match counts.as_slice() {
            &[nodes, obstacles] => ScenarioSource::Generated {
                nodes,
                obstacles,
                field: args.field,
            },
            _ => {
                return Err(SweepCommandError::Usage(
                    "--generate takes NODES,OBSTACLES".to_owned(),
                ));
            }
        },
        None if args.scenarios.is_empty() => ScenarioSource::Fixed(vec![(
            "paper".to_owned(),
            Scenario::from_ron_str(datamule::PAPER_SCENARIO)?,
        )]),
        None => ScenarioSource::Fixed(
            args.scenarios
                .iter()
                .map(|path| {
                    let label = path.file_stem().map_or_else(
                        || path.display().to_string(),
                        |s| s.to_string_lossy().into_owned(),
                    );
                    Scenario::from_path(path).map(|scenario| (label, scenario))
                })
                .collect::<Result<Vec<_>, _>>()?,
        ),
    };
    let shard = match &args.shard {
        Some(text) => text.parse()?,
        None => Shard::WHOLE,
    };
    Ok(SweepSpec {
        scenarios,
        seeds: parse_seeds(&args.seeds)?,
        agents: args.agents.clone(),
        presets,
        shard,
        timing: !args.no_timing,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small_spec(shard: Shard) -> SweepSpec {
        SweepSpec {
            scenarios: ScenarioSource::Generated {
                nodes: 5,
                obstacles: 1,
                field: 120.0,
            },
            seeds: vec![1, 2],
            agents: vec![1, 2],
            presets: vec![Preset::Paper],
            shard,
            timing: false,
        }
    }

    #[test]
    fn shards_partition_the_runs() {
        let spec = small_spec(Shard::WHOLE);
        let total = runs(&spec).len();
        assert_eq!(total, 4);
        for count in 1..=5 {
            let mut covered = vec![0; total];
            for index in 0..count {
                let shard = Shard { index, count };
                for (run, hits) in covered.iter_mut().enumerate() {
                    if shard.keeps(run) {
                        *hits += 1;
                    }
                }
            }
            assert!(
                covered.iter().all(|&hits| hits == 1),
                "{count}: {covered:?}"
            );
        }
    }

    #[test]
    fn shard_outputs_concatenate_to_the_whole_sweep() {
        let mut whole = Vec::new();
        let records = run_sweep(&small_spec(Shard::WHOLE), &mut whole).expect("sweeps");
        assert_eq!(records.len(), 4);
        assert!(
            records
                .iter()
                .all(|r| r.error.is_none() && r.full_time.is_some())
        );
        for r in &records {
            // Every plan is at least the lower bound.
            assert!(r.ratio.is_some_and(|ratio| ratio >= 1.0 - 1e-9));
        }
        let mut pieces = Vec::new();
        for index in (0..3).rev() {
            run_sweep(&small_spec(Shard { index, count: 3 }), &mut pieces).expect("sweeps");
        }
        let sorted = |bytes: &[u8]| {
            let mut lines: Vec<String> = String::from_utf8_lossy(bytes)
                .lines()
                .map(str::to_owned)
                .collect();
            lines.sort();
            lines
        };
        assert_eq!(sorted(&whole), sorted(&pieces));
        let read = read_records(&String::from_utf8_lossy(&pieces)).expect("reads");
        let fig2 = fig2_svg(&read).expect("draws");
        let fig3 = fig3_svg(&read).expect("draws");
        assert!(fig2.starts_with("<svg") && fig2.contains("lower bound"));
        assert!(fig3.contains("top priority (paper)"));
        // One preset only: nothing to pair.
        assert_eq!(comparison_table(&read), "");
        // Same records in another order: the same chart.
        let mut reversed = read.clone();
        reversed.reverse();
        assert_eq!(fig3_svg(&reversed).expect("draws"), fig3);
    }

    #[test]
    fn output_does_not_depend_on_the_thread_count() {
        let spec = SweepSpec {
            presets: vec![Preset::Paper, Preset::Improved],
            ..small_spec(Shard::WHOLE)
        };
        let run_with = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool");
            let mut bytes = Vec::new();
            pool.install(|| run_sweep(&spec, &mut bytes))
                .expect("sweeps");
            bytes
        };
        let one = run_with(1);
        assert!(!one.is_empty());
        assert_eq!(one, run_with(2));
    }

    #[test]
    fn unreadable_lines_are_named() {
        let error = read_records("\n{}\n").expect_err("not a record");
        assert!(
            matches!(error, SweepError::Parse { line: 2, .. }),
            "{error}"
        );
    }

    #[test]
    fn seeds_parse_as_lists_and_ranges() {
        assert_eq!(parse_seeds("1..3,7,2").ok(), Some(vec![1, 2, 3, 7]));
        for bad in ["", "a", "3..1", "1..x"] {
            assert!(parse_seeds(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn bad_shards_are_errors() {
        for text in ["", "1", "a/2", "2/2", "0/0", "-1/2"] {
            assert!(text.parse::<Shard>().is_err(), "{text}");
        }
        assert_eq!("0/1".parse::<Shard>().ok(), Some(Shard::WHOLE));
    }

    #[test]
    fn comparison_pairs_runs_and_computes_gains() {
        let record = |preset, seed, full, priority| SweepRecord {
            scenario: "s".into(),
            seed,
            k: 2,
            preset,
            full_time: Some(full),
            priority_time: Some(priority),
            estimated_time: None,
            zone_counts: vec![],
            lower_bound: Some(50.0),
            ratio: Some(full / 50.0),
            seconds: 0.0,
            error: None,
        };
        let records = vec![
            record(Preset::Improved, 1, 80.0, 40.0),
            record(Preset::Paper, 1, 100.0, 50.0),
            record(Preset::Paper, 2, 100.0, 50.0),
            record(Preset::Improved, 2, 90.0, 60.0),
            record(Preset::Paper, 3, 100.0, 50.0), // unpaired
        ];
        let table = comparison_table(&records);
        assert!(
            table.contains("| s | 1 | 2 | 100.0 | 80.0 | 20.0 % |"),
            "{table}"
        );
        assert!(table.contains("| s | 2 | 2 | 100.0 | 90.0 | 10.0 % |"));
        assert!(!table.contains("| s | 3 |"));
        assert!(table.contains("| 2 | 15.0 % | 10.0 % | 20.0 % |"));
        assert!(table.contains("worse than the paper preset's in 1 of 2 runs"));
    }

    #[test]
    fn spread_takes_mean_min_and_max_per_k() {
        let record = |k, seed, full| SweepRecord {
            scenario: "s".into(),
            seed,
            k,
            preset: Preset::Paper,
            full_time: Some(full),
            priority_time: None,
            estimated_time: None,
            zone_counts: vec![],
            lower_bound: None,
            ratio: None,
            seconds: 0.0,
            error: None,
        };
        let records = vec![record(3, 1, 10.0), record(2, 1, 4.0), record(2, 2, 8.0)];
        let spread = spread(&records, Preset::Paper, |r| r.full_time);
        assert_eq!(spread.len(), 2);
        assert_eq!(
            (spread[0].k, spread[0].mean, spread[0].min, spread[0].max),
            (2, 6.0, 4.0, 8.0)
        );
        assert_eq!((spread[1].k, spread[1].runs), (3, 1));
    }
}
