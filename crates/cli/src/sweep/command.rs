//! `datamule sweep`: the arguments and the command that writes the records, charts and summary.

use std::io::Write;

use datamule::{Preset, Scenario};

use super::charts::{preset_label, presets_of};
use super::{
    ScenarioSource, Shard, SweepError, SweepRecord, SweepSpec, comparison_table, fig2_svg,
    fig3_svg, merge_shards, read_records, spread,
};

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
    /// Seeds: a comma-separated list and/or ranges `A..B` (inclusive), e.g. `1..5` or `1,4,9`
    /// [default: 0..4, five seeds from 0, the default seed of every command].
    #[arg(
        long,
        value_name = "SEEDS",
        default_value = "0..4",
        hide_default_value = true
    )]
    pub seeds: String,
    /// Agent counts k: a comma-separated list and/or ranges `A..B`, e.g. `2..5` or `2,4`.
    #[arg(long, value_name = "K,...", default_value = "2..5")]
    pub agents: String,
    /// Comma-separated presets (`paper`, `improved`), e.g. `paper,improved` to compare them
    /// (`--presets` is also accepted) [default: paper, the default preset of every command].
    #[arg(
        long = "preset",
        alias = "presets",
        value_name = "PRESET,...",
        value_delimiter = ',',
        default_value = "paper",
        hide_default_value = true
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
    /// Resume a sweep that was stopped (killed, a machine lost): the runs it finished are read
    /// back from its journal (`DIR/.sweep.jsonl.journal`) and only the others are planned;
    /// with `--no-timing` the outputs are byte-identical to an uninterrupted sweep's.
    #[arg(long, conflicts_with_all = ["charts", "merge"])]
    pub resume: bool,
    /// Draw `fig2.svg` and `fig3.svg` from these JSON-lines files (e.g. every shard's output)
    /// instead of running a sweep.
    #[arg(long, value_name = "FILE", num_args = 1..)]
    pub charts: Vec<std::path::PathBuf>,
    /// Merge the outputs of every shard (`sweep-I-of-N.jsonl` for I = 0..N-1) into `sweep.jsonl`
    /// in sweep order, then write the charts, comparison and summary as an unsharded run does
    /// (with `--no-timing` on the shards, byte-identical to it) instead of running a sweep.
    #[arg(long, value_name = "FILE", num_args = 1.., conflicts_with_all = ["charts", "shard"])]
    pub merge: Vec<std::path::PathBuf>,
    /// Time buffers in every plan (`--start-delay-tolerance S`, `--speed-tolerance PCT`,
    /// `--timing-residual S`, as for `plan`): set on every scenario, generated ones too.
    #[command(flatten)]
    pub tolerances: crate::input::TimingArgs,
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
    /// Every run failed (each is listed, one per line, with its error): nothing to chart.
    #[error("all {} runs of the sweep failed:{}", .0.len(), failure_lines(.0))]
    AllFailed(Vec<SweepRecord>),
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
    parse_list(text).ok_or_else(|| {
        SweepCommandError::Usage(format!("bad seeds `{text}`: expected e.g. 1..5 or 1,4,9"))
    })
}

/// Parses agent counts like [`parse_seeds`]: `2..5` or `2,4` (zero is rejected).
///
/// # Errors
/// [`SweepCommandError::Usage`] naming the text.
pub fn parse_counts(text: &str) -> Result<Vec<usize>, SweepCommandError> {
    parse_list::<usize>(text)
        .filter(|counts| !counts.contains(&0))
        .ok_or_else(|| {
            SweepCommandError::Usage(format!(
                "bad agent counts `{text}`: expected e.g. 2..5 or 2,4 (each at least 1)"
            ))
        })
}

/// A comma-separated list with inclusive ranges `A..B`, order kept, duplicates dropped; `None`
/// for anything else (an empty list, or an empty item as in `1,,2`: issue 26).
fn parse_list<T>(text: &str) -> Option<Vec<T>>
where
    T: std::str::FromStr + Copy + Ord + TryInto<u64> + TryFrom<u64>,
{
    let mut values = Vec::new();
    for part in text.split(',').map(str::trim) {
        if part.is_empty() {
            return None;
        }
        if let Some((a, b)) = part.split_once("..") {
            let a: u64 = a.trim().parse::<T>().ok()?.try_into().ok()?;
            let b: u64 = b.trim().parse::<T>().ok()?.try_into().ok()?;
            if b < a || b - a > 1_000_000 {
                return None;
            }
            for value in a..=b {
                values.push(T::try_from(value).ok()?);
            }
        } else {
            values.push(part.parse().ok()?);
        }
    }
    let mut seen = std::collections::BTreeSet::new();
    values.retain(|value| seen.insert(*value));
    (!values.is_empty()).then_some(values)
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
    let records = if !args.merge.is_empty() {
        let records = merge_command(&args.merge, &args.out, out)?;
        refuse_all_failed(&records)?;
        records
    } else if args.charts.is_empty() {
        let spec = sweep_spec(args)?;
        let path = args.out.join(spec.shard.file_name());
        let journal_path = args
            .out
            .join(format!(".{}.journal", spec.shard.file_name()));
        let journal = super::journal::Journal::open(&journal_path, &spec.key(), args.resume)?;
        if !journal.is_empty() {
            writeln!(
                out,
                "resuming: {} runs already done ({})",
                journal.len(),
                journal_path.display()
            )
            .map_err(io(&journal_path))?;
        }
        let mut file = crate::atomic::AtomicFile::create(&path).map_err(io(&path))?;
        // A sweep takes minutes: a bar of runs done on a terminal, nothing otherwise.
        let bar = crate::progress::progress_bar(0);
        if let Some(bar) = &bar {
            bar.set_message("runs planned");
        }
        let records = super::runs::run_sweep_journaled(
            &spec,
            &mut file,
            Some(&journal),
            &|total| {
                if let Some(bar) = &bar {
                    bar.set_length(total as u64);
                }
            },
            &|| {
                if let Some(bar) = &bar {
                    bar.inc(1);
                }
            },
        )?;
        if let Some(bar) = bar {
            bar.finish_and_clear();
        }
        file.commit().map_err(io(&path))?;
        journal.finish();
        writeln!(out, "{}: {} runs", path.display(), records.len()).map_err(io(&path))?;
        refuse_all_failed(&records)?;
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
        refuse_all_failed(&records)?;
        records
    };
    let failed: Vec<SweepRecord> = records
        .iter()
        .filter(|r| r.error.is_some())
        .cloned()
        .collect();
    if !failed.is_empty() {
        writeln!(
            out,
            "{} of {} runs failed:{}",
            failed.len(),
            records.len(),
            failure_lines(&failed)
        )
        .map_err(io(&args.out))?;
    }
    let comparison = comparison_table(&records);
    if !comparison.is_empty() {
        let path = args.out.join("comparison.md");
        crate::atomic::write_atomic(&path, comparison).map_err(io(&path))?;
        writeln!(out, "{}", path.display()).map_err(io(&path))?;
    }
    for (name, svg) in [
        ("fig2.svg", fig2_svg(&records)),
        ("fig3.svg", fig3_svg(&records)),
    ] {
        let path = args.out.join(name);
        crate::atomic::write_atomic(&path, svg).map_err(io(&path))?;
        writeln!(out, "{}", path.display()).map_err(io(&path))?;
    }
    write_summary(&records, out).map_err(io(&args.out))?;
    Ok(())
}

/// [`SweepCommandError::AllFailed`] when there are runs and every one failed.
fn refuse_all_failed(records: &[SweepRecord]) -> Result<(), SweepCommandError> {
    if !records.is_empty() && records.iter().all(|r| r.error.is_some()) {
        return Err(SweepCommandError::AllFailed(records.to_vec()));
    }
    Ok(())
}

/// One indented line per failed run: scenario, seed, k, preset and the error.
fn failure_lines(records: &[SweepRecord]) -> String {
    records
        .iter()
        .filter_map(|r| {
            let error = r.error.as_deref()?;
            Some(format!(
                "\n  - {} seed {} k = {} {}: {error}",
                r.scenario, r.seed, r.k, r.preset
            ))
        })
        .collect()
}

/// `--merge`: every shard's file into `out/sweep.jsonl` in sweep order; the merged records.
fn merge_command(
    files: &[std::path::PathBuf],
    dir: &std::path::Path,
    out: &mut impl Write,
) -> Result<Vec<SweepRecord>, SweepCommandError> {
    let mut pieces = Vec::new();
    for path in files {
        let name = path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let shard = Shard::from_file_name(&name).ok_or(SweepError::ShardFileName { name })?;
        let text = std::fs::read_to_string(path).map_err(|source| SweepCommandError::Io {
            path: path.display().to_string(),
            source,
        })?;
        pieces.push((shard, text));
    }
    let pieces: Vec<(Shard, &str)> = pieces.iter().map(|(s, t)| (*s, t.as_str())).collect();
    let merged = merge_shards(&pieces)?;
    let records = read_records(&merged)?;
    let path = dir.join(Shard::WHOLE.file_name());
    let io = |source| SweepCommandError::Io {
        path: path.display().to_string(),
        source,
    };
    crate::atomic::write_atomic(&path, &merged).map_err(io)?;
    writeln!(out, "{}: {} runs", path.display(), records.len()).map_err(io)?;
    Ok(records)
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
    let scenarios = match scenarios {
        ScenarioSource::Fixed(list) if !args.tolerances.is_empty() => ScenarioSource::Fixed(
            list.into_iter()
                .map(|(label, scenario)| {
                    let mut model = scenario.model().clone();
                    args.tolerances.set(&mut model);
                    Scenario::from_file_model(model).map(|scenario| (label, scenario))
                })
                .collect::<Result<Vec<_>, _>>()?,
        ),
        other => other,
    };
    let shard = match &args.shard {
        Some(text) => text.parse()?,
        None => Shard::WHOLE,
    };
    Ok(SweepSpec {
        scenarios,
        seeds: parse_seeds(&args.seeds)?,
        agents: parse_counts(&args.agents)?,
        presets,
        shard,
        timing: !args.no_timing,
        tolerances: args.tolerances.clone(),
    })
}
