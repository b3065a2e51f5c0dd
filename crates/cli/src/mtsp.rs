//! The `mtsp` command: reads a TSPLIB `EUC_2D` file and solves it as a single-depot min-max
//! mTSP with Algorithm 2 ([`datamule::aco_cluster::mtsp`]); `--time-limit` is a clock read here.

use std::io::Write;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};
use datamule::aco_cluster::MtspError;
use datamule::aco_cluster::mtsp::{MtspPreset, MtspSolution, mtsp_params, solve_mtsp_until};

/// The arguments of `datamule mtsp`.
#[derive(Debug, Args)]
pub struct MtspArgs {
    /// The TSPLIB file (EUC_2D).
    pub file: PathBuf,
    /// Number of salesmen.
    #[arg(long, short = 'm', value_name = "M")]
    pub salesmen: usize,
    /// Seed of the colony [default: 0, the default seed of every command].
    #[arg(long, value_name = "S", default_value_t = datamule::format::DEFAULT_SEED, hide_default_value = true)]
    pub seed: u64,
    /// Wall-clock budget; lifts the cycle bound (unless --cycles is given) and makes the result
    /// machine-dependent.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub time_limit: Option<f64>,
    /// Number of cycles (overrides the preset).
    #[arg(long, value_name = "N")]
    pub cycles: Option<usize>,
    /// Parameter preset [default: paper, the default preset of every command].
    #[arg(long, value_enum, default_value_t = MtspPresetArg::Paper, hide_default_value = true)]
    pub preset: MtspPresetArg,
}

/// The `--preset` values of `mtsp`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MtspPresetArg {
    /// The paper's values (section 5).
    Paper,
    /// Tuned values beyond the paper, with symmetric pheromone.
    Improved,
}

impl From<MtspPresetArg> for MtspPreset {
    fn from(preset: MtspPresetArg) -> MtspPreset {
        match preset {
            MtspPresetArg::Paper => MtspPreset::Paper,
            MtspPresetArg::Improved => MtspPreset::Improved,
        }
    }
}

/// Why `datamule mtsp` failed.
#[derive(Debug, thiserror::Error)]
pub enum MtspCommandError {
    /// The TSPLIB file could not be read.
    #[error(transparent)]
    Tsplib(TsplibError),
    /// The TSPLIB file is not valid TSPLIB `EUC_2D` (the message names the file and line).
    #[error("{path}: {source}")]
    Parse {
        /// The file.
        path: String,
        /// What is wrong, and on which line.
        source: TsplibError,
    },
    /// The solver rejected the instance (salesman count, coordinates).
    #[error(transparent)]
    Solve(MtspError),
    /// Standard output could not be written.
    #[error("cannot write output")]
    Write(#[source] std::io::Error),
}

/// Errors of the TSPLIB reader.
#[derive(Debug, thiserror::Error)]
pub enum TsplibError {
    /// The file could not be read.
    #[error("cannot read {path}")]
    Io {
        /// Path as given.
        path: String,
        /// The IO error.
        #[source]
        source: std::io::Error,
    },
    /// A header line is malformed (not `KEY : VALUE`) or a value cannot be parsed.
    #[error("line {line}: {message}")]
    Malformed {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The file is not of a supported kind: only `TYPE : TSP` with `EDGE_WEIGHT_TYPE : EUC_2D` and a
    /// `NODE_COORD_SECTION` are read.
    #[error(
        "unsupported TSPLIB {key} {value:?}: only TYPE TSP with EDGE_WEIGHT_TYPE EUC_2D and NODE_COORD_SECTION are supported"
    )]
    Unsupported {
        /// Header key.
        key: String,
        /// Its value.
        value: String,
    },
    /// `DIMENSION` is missing, or the number of coordinate lines differs from it.
    #[error("DIMENSION is {declared:?} but the NODE_COORD_SECTION has {found} nodes")]
    Dimension {
        /// Declared dimension, if any.
        declared: Option<usize>,
        /// Coordinate lines found.
        found: usize,
    },
    /// Node ids are not 1..=n in order.
    #[error("line {line}: node id {found}, expected {expected} (ids must be 1..=n in order)")]
    NodeId {
        /// 1-based line number.
        line: usize,
        /// Expected id.
        expected: usize,
        /// Id found.
        found: usize,
    },
    /// No `NODE_COORD_SECTION`.
    #[error("no NODE_COORD_SECTION found")]
    NoCoordinates,
}

/// A TSPLIB instance as read by [`parse_tsplib`].
#[derive(Debug, Clone, PartialEq)]
pub struct TsplibInstance {
    /// The `NAME` field (empty if absent).
    pub name: String,
    /// City coordinates, city `i` (0-based) = TSPLIB node `i + 1`.
    pub coordinates: Vec<[f64; 2]>,
}

/// Runs `datamule mtsp`: prints one line per tour (1-based TSPLIB ids) and, as the LAST line,
/// `longest tour length: X`. Without `--time-limit` the run is deterministic for a seed.
///
/// # Errors
///
/// [`MtspCommandError`] naming what failed.
pub fn mtsp_command(
    args: &MtspArgs,
    out: &mut impl Write,
) -> Result<MtspSolution, MtspCommandError> {
    let instance = read_tsplib(&args.file.display().to_string()).map_err(|error| match error {
        TsplibError::Io { .. } => MtspCommandError::Tsplib(error),
        source => MtspCommandError::Parse {
            path: args.file.display().to_string(),
            source,
        },
    })?;
    let mut params = mtsp_params(args.preset.into()).seed(args.seed);
    if args.time_limit.is_some() {
        params = params.cycles(usize::MAX);
    }
    if let Some(cycles) = args.cycles {
        params = params.cycles(cycles);
    }
    let started = Instant::now();
    let budget = args.time_limit.map(Duration::from_secs_f64);
    // A bar of cycles done (or of tenths of the time budget) on a terminal, nothing otherwise.
    let bar = crate::progress::progress_bar(match budget {
        Some(budget) => (budget.as_secs_f64() * 10.0).ceil() as usize,
        None => params.cycles,
    });
    if let Some(bar) = &bar {
        bar.set_message("algorithm 2 cycles");
    }
    // Asked before each cycle after the first.
    let stop = || {
        if let Some(bar) = &bar {
            match budget {
                Some(_) => bar.set_position((started.elapsed().as_secs_f64() * 10.0) as u64),
                None => bar.inc(1),
            }
        }
        budget.is_some_and(|budget| started.elapsed() >= budget)
    };
    let solution = solve_mtsp_until(&instance.coordinates, args.salesmen, &params, &stop)
        .map_err(MtspCommandError::Solve)?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    write_solution(out, &instance, args, &solution).map_err(MtspCommandError::Write)?;
    Ok(solution)
}

/// Reads a TSPLIB file of `TYPE : TSP`, `EDGE_WEIGHT_TYPE : EUC_2D` with a `NODE_COORD_SECTION`.
///
/// # Errors
///
/// [`TsplibError::Malformed`] for a bad header or coordinate line, [`TsplibError::Unsupported`] for
/// another type, edge weight type or section, [`TsplibError::Dimension`] if `DIMENSION` is missing or
/// disagrees with the coordinates, [`TsplibError::NodeId`] for ids not `1..=n` in order,
/// [`TsplibError::NoCoordinates`] without a `NODE_COORD_SECTION`.
///
/// # Examples
///
/// ```
/// let text = "NAME : tiny\nTYPE : TSP\nDIMENSION : 2\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 3 4\nEOF\n";
/// let instance = datamule_cli::mtsp::parse_tsplib(text)?;
/// assert_eq!(instance.coordinates, vec![[0.0, 0.0], [3.0, 4.0]]);
/// # Ok::<(), datamule_cli::mtsp::TsplibError>(())
/// ```
pub fn parse_tsplib(text: &str) -> Result<TsplibInstance, TsplibError> {
    let mut name = String::new();
    let mut dimension = None;
    let mut in_coordinates = false;
    let mut seen_coordinates = false;
    let mut coordinates = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if line == "EOF" {
            break;
        }
        if in_coordinates {
            let fields: Vec<&str> = line.split_whitespace().collect();
            if fields.len() == 3 {
                let malformed = |what: &str| TsplibError::Malformed {
                    line: line_no,
                    message: format!("{what} in coordinate line {line:?}"),
                };
                let id: usize = fields[0].parse().map_err(|_| malformed("bad node id"))?;
                let x: f64 = fields[1].parse().map_err(|_| malformed("bad x"))?;
                let y: f64 = fields[2].parse().map_err(|_| malformed("bad y"))?;
                if !(x.is_finite() && y.is_finite()) {
                    return Err(malformed("non-finite coordinate"));
                }
                if id != coordinates.len() + 1 {
                    return Err(TsplibError::NodeId {
                        line: line_no,
                        expected: coordinates.len() + 1,
                        found: id,
                    });
                }
                coordinates.push([x, y]);
                continue;
            }
            if fields.first().is_some_and(|f| f.parse::<f64>().is_ok()) {
                return Err(TsplibError::Malformed {
                    line: line_no,
                    message: format!("coordinate line needs `id x y`, got {line:?}"),
                });
            }
            in_coordinates = false;
        }
        let (key, value) = match line.split_once(':') {
            Some((key, value)) => (key.trim(), value.trim()),
            None => (line, ""),
        };
        match key {
            "NAME" => name = value.to_string(),
            "COMMENT" => {}
            "TYPE" => {
                if value != "TSP" {
                    return Err(TsplibError::Unsupported {
                        key: key.into(),
                        value: value.into(),
                    });
                }
            }
            "DIMENSION" => {
                dimension = Some(value.parse::<usize>().map_err(|_| TsplibError::Malformed {
                    line: line_no,
                    message: format!("DIMENSION must be a positive integer, got {value:?}"),
                })?);
            }
            "EDGE_WEIGHT_TYPE" => {
                if value != "EUC_2D" {
                    return Err(TsplibError::Unsupported {
                        key: key.into(),
                        value: value.into(),
                    });
                }
            }
            "NODE_COORD_SECTION" => {
                in_coordinates = true;
                seen_coordinates = true;
            }
            _ if key.ends_with("_SECTION")
                || key.ends_with("_TYPE")
                || key.ends_with("_FORMAT") =>
            {
                return Err(TsplibError::Unsupported {
                    key: key.into(),
                    value: value.into(),
                });
            }
            _ if line.contains(':') => {}
            _ => {
                return Err(TsplibError::Malformed {
                    line: line_no,
                    message: format!("expected `KEY : VALUE`, got {line:?}"),
                });
            }
        }
    }
    if !seen_coordinates {
        return Err(TsplibError::NoCoordinates);
    }
    if dimension != Some(coordinates.len()) {
        return Err(TsplibError::Dimension {
            declared: dimension,
            found: coordinates.len(),
        });
    }
    Ok(TsplibInstance { name, coordinates })
}

/// Reads and parses the TSPLIB file at `path` (see [`parse_tsplib`]).
///
/// # Errors
///
/// [`TsplibError::Io`] if the file cannot be read, else as [`parse_tsplib`].
pub fn read_tsplib(path: &str) -> Result<TsplibInstance, TsplibError> {
    let text = std::fs::read_to_string(path).map_err(|source| TsplibError::Io {
        path: path.to_string(),
        source,
    })?;
    parse_tsplib(&text)
}

fn write_solution(
    out: &mut impl Write,
    instance: &TsplibInstance,
    args: &MtspArgs,
    solution: &MtspSolution,
) -> std::io::Result<()> {
    let preset_name = match args.preset {
        MtspPresetArg::Paper => "paper",
        MtspPresetArg::Improved => "improved",
    };
    writeln!(
        out,
        "instance {} with {} salesmen, preset {}, seed {}",
        instance.name, args.salesmen, preset_name, args.seed
    )?;
    for (idx, (tour, length)) in solution.tours.iter().zip(&solution.lengths).enumerate() {
        let ids: Vec<String> = tour.iter().map(|c| (c + 1).to_string()).collect();
        writeln!(
            out,
            "tour {} length {:.4}: {}",
            idx + 1,
            length,
            ids.join(" ")
        )?;
    }
    writeln!(out, "longest tour length: {:.4}", solution.longest)
}

/// `--time-limit` must be a finite, positive number of seconds.
fn parse_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(seconds) if seconds.is_finite() && seconds > 0.0 => Ok(seconds),
        _ => Err(format!(
            "must be a positive number of seconds, got {text:?}"
        )),
    }
}
