//! Benchmark mode: the single-depot min-max mTSP on TSPLIB `EUC_2D` instances.
//!
//! Every salesman starts and ends at the depot (node 1 of the file, index 0 here), every other city
//! is visited once by one salesman, and the objective is the longest closed tour with real
//! (unrounded) Euclidean distances. The instance is mapped onto a [`ClusterProblem`] with m start
//! copies of the depot, the cities 2..=n as sensor nodes (no data, equal priority), one end copy
//! of the depot, and the priority term dropped (J_s = L_s = the closed tour length).

use std::io::Write;

use serde::{Deserialize, Serialize};

use crate::colony::cluster_nodes;
use crate::error::MtspError;
use crate::params::ClusterParams;
use crate::problem::{ClusterProblem, DistanceMatrix, SensorNode};

/// A TSPLIB instance as read by [`parse_tsplib`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TsplibInstance {
    /// The `NAME` field (empty if absent).
    pub name: String,
    /// City coordinates, city `i` (0-based) = TSPLIB node `i + 1`.
    pub coordinates: Vec<[f64; 2]>,
}

/// A min-max mTSP solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MtspSolution {
    /// One closed tour per salesman, 0-based city indices, each `[0, …, 0]`.
    pub tours: Vec<Vec<usize>>,
    /// Length of each tour (real Euclidean).
    pub lengths: Vec<f64>,
    /// The longest tour length (the objective).
    pub longest: f64,
}

/// Named parameter sets for the mTSP mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MtspPreset {
    /// [`ClusterParams::paper`] unchanged.
    Paper,
    /// [`ClusterParams::improved`] with symmetric pheromone (tour direction does not matter).
    Improved,
}

/// The parameters of `preset`.
pub fn mtsp_params(preset: MtspPreset) -> ClusterParams {
    match preset {
        MtspPreset::Paper => ClusterParams::paper(),
        MtspPreset::Improved => ClusterParams::improved().symmetric_pheromone(true),
    }
}

/// Reads a TSPLIB file of `TYPE : TSP`, `EDGE_WEIGHT_TYPE : EUC_2D` with a `NODE_COORD_SECTION`.
///
/// # Errors
///
/// [`MtspError::Malformed`] for a bad header or coordinate line, [`MtspError::Unsupported`] for
/// another type, edge weight type or section, [`MtspError::Dimension`] if `DIMENSION` is missing or
/// disagrees with the coordinates, [`MtspError::NodeId`] for ids not `1..=n` in order,
/// [`MtspError::NoCoordinates`] without a `NODE_COORD_SECTION`.
///
/// # Examples
///
/// ```
/// let text = "NAME : tiny\nTYPE : TSP\nDIMENSION : 2\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 3 4\nEOF\n";
/// let instance = datamule_aco_cluster::mtsp::parse_tsplib(text)?;
/// assert_eq!(instance.coordinates, vec![[0.0, 0.0], [3.0, 4.0]]);
/// # Ok::<(), datamule_aco_cluster::MtspError>(())
/// ```
pub fn parse_tsplib(text: &str) -> Result<TsplibInstance, MtspError> {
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
                let malformed = |what: &str| MtspError::Malformed {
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
                    return Err(MtspError::NodeId {
                        line: line_no,
                        expected: coordinates.len() + 1,
                        found: id,
                    });
                }
                coordinates.push([x, y]);
                continue;
            }
            if fields.first().is_some_and(|f| f.parse::<f64>().is_ok()) {
                return Err(MtspError::Malformed {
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
                    return Err(MtspError::Unsupported {
                        key: key.into(),
                        value: value.into(),
                    });
                }
            }
            "DIMENSION" => {
                dimension = Some(value.parse::<usize>().map_err(|_| MtspError::Malformed {
                    line: line_no,
                    message: format!("DIMENSION must be a positive integer, got {value:?}"),
                })?);
            }
            "EDGE_WEIGHT_TYPE" => {
                if value != "EUC_2D" {
                    return Err(MtspError::Unsupported {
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
                return Err(MtspError::Unsupported {
                    key: key.into(),
                    value: value.into(),
                });
            }
            _ if line.contains(':') => {}
            _ => {
                return Err(MtspError::Malformed {
                    line: line_no,
                    message: format!("expected `KEY : VALUE`, got {line:?}"),
                });
            }
        }
    }
    if !seen_coordinates {
        return Err(MtspError::NoCoordinates);
    }
    if dimension != Some(coordinates.len()) {
        return Err(MtspError::Dimension {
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
/// [`MtspError::Io`] if the file cannot be read, else as [`parse_tsplib`].
pub fn read_tsplib(path: &str) -> Result<TsplibInstance, MtspError> {
    let text = std::fs::read_to_string(path).map_err(|source| MtspError::Io {
        path: path.to_string(),
        source,
    })?;
    parse_tsplib(&text)
}

/// The [`ClusterProblem`] for the min-max mTSP on `coordinates` (depot = index 0) with `salesmen`
/// tours: nodes `0..m` are depot copies (starts), `m..m+n-1` the cities `1..n`, node `m+n-1` the
/// depot copy (end).
///
/// # Errors
///
/// [`MtspError::Salesmen`] unless `1 ≤ salesmen ≤ n − 1`; [`MtspError::Cluster`] for non-finite
/// coordinates.
pub fn mtsp_problem(
    coordinates: &[[f64; 2]],
    salesmen: usize,
) -> Result<ClusterProblem, MtspError> {
    let cities = coordinates.len().saturating_sub(1);
    if salesmen == 0 || salesmen > cities {
        return Err(MtspError::Salesmen { salesmen, cities });
    }
    let depot = coordinates[0];
    let mut points = vec![depot; salesmen];
    points.extend_from_slice(&coordinates[1..]);
    points.push(depot);
    let distances = DistanceMatrix::from_points(&points)?;
    let sensors = vec![
        SensorNode {
            data: 0.0,
            priority: 1
        };
        cities
    ];
    Ok(ClusterProblem::new(salesmen, sensors, 1, distances, 1.0, 1.0)?.with_priority_term(false))
}

/// Solves the min-max mTSP on `coordinates` (depot = index 0) with `salesmen` tours.
///
/// # Errors
///
/// As [`mtsp_problem`], and [`MtspError::Cluster`] for bad `params`.
pub fn solve_mtsp(
    coordinates: &[[f64; 2]],
    salesmen: usize,
    params: &ClusterParams,
) -> Result<MtspSolution, MtspError> {
    let problem = mtsp_problem(coordinates, salesmen)?;
    let clustering = cluster_nodes(&problem, params)?;
    let to_city = |node: usize| {
        if problem.is_sensor(node) {
            node - salesmen + 1
        } else {
            0
        }
    };
    let tours: Vec<Vec<usize>> = clustering
        .routes
        .iter()
        .map(|r| r.nodes.iter().map(|&n| to_city(n)).collect())
        .collect();
    let lengths: Vec<f64> = tours.iter().map(|t| tour_length(coordinates, t)).collect();
    let longest = lengths.iter().copied().fold(0.0, f64::max);
    Ok(MtspSolution {
        tours,
        lengths,
        longest,
    })
}

/// Length of the path through `tour` (0-based city indices) with real Euclidean distances.
pub fn tour_length(coordinates: &[[f64; 2]], tour: &[usize]) -> f64 {
    tour.windows(2)
        .map(|p| {
            let (a, b) = (coordinates[p[0]], coordinates[p[1]]);
            (a[0] - b[0]).hypot(a[1] - b[1])
        })
        .sum()
}

/// The `mtsp` command line: `FILE.tsp --salesmen M [--seed S] [--time-limit SECONDS]
/// [--cycles N] [--preset paper|improved]` (`args` without the program name).
///
/// Prints one line per tour (1-based TSPLIB ids) and, as the LAST line,
/// `longest tour length: X`. A time limit lifts the cycle bound (unless `--cycles` is given) and
/// makes the result machine-dependent; without it the run is deterministic for a seed. Default
/// preset: improved; default seed: 0.
///
/// # Errors
///
/// [`MtspError::Usage`] for bad arguments, [`MtspError::Write`] if `out` fails, else as
/// [`read_tsplib`] and [`solve_mtsp`].
pub fn run_cli<I, S>(args: I, out: &mut impl Write) -> Result<MtspSolution, MtspError>
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    let args: Vec<String> = args.into_iter().map(|a| a.as_ref().to_string()).collect();
    let mut file = None;
    let mut salesmen = None;
    let mut seed = 0u64;
    let mut time_limit = None;
    let mut cycles = None;
    let mut preset = MtspPreset::Improved;
    let mut iter = args.iter();
    while let Some(arg) = iter.next() {
        let mut value = |name: &str| {
            iter.next()
                .cloned()
                .ok_or_else(|| MtspError::Usage(format!("{name} needs a value")))
        };
        let bad = |name: &str, v: &str| MtspError::Usage(format!("bad value {v:?} for {name}"));
        match arg.as_str() {
            "--salesmen" | "-m" => {
                let v = value("--salesmen")?;
                salesmen = Some(v.parse::<usize>().map_err(|_| bad("--salesmen", &v))?);
            }
            "--seed" => {
                let v = value("--seed")?;
                seed = v.parse().map_err(|_| bad("--seed", &v))?;
            }
            "--time-limit" => {
                let v = value("--time-limit")?;
                let t: f64 = v.parse().map_err(|_| bad("--time-limit", &v))?;
                if !(t.is_finite() && t > 0.0) {
                    return Err(bad("--time-limit", &v));
                }
                time_limit = Some(t);
            }
            "--cycles" => {
                let v = value("--cycles")?;
                cycles = Some(v.parse::<usize>().map_err(|_| bad("--cycles", &v))?);
            }
            "--preset" => {
                let v = value("--preset")?;
                preset = match v.as_str() {
                    "paper" => MtspPreset::Paper,
                    "improved" => MtspPreset::Improved,
                    _ => return Err(bad("--preset", &v)),
                };
            }
            other if other.starts_with('-') => {
                return Err(MtspError::Usage(format!("unknown option {other:?}")));
            }
            other => {
                if file.replace(other.to_string()).is_some() {
                    return Err(MtspError::Usage("more than one input file".into()));
                }
            }
        }
    }
    let file = file.ok_or_else(|| MtspError::Usage("missing input FILE.tsp".into()))?;
    let salesmen = salesmen.ok_or_else(|| MtspError::Usage("missing --salesmen M".into()))?;
    let instance = read_tsplib(&file)?;
    let mut params = mtsp_params(preset).seed(seed);
    if let Some(limit) = time_limit {
        params = params.time_limit(Some(limit)).cycles(usize::MAX);
    }
    if let Some(n) = cycles {
        params = params.cycles(n);
    }
    let solution = solve_mtsp(&instance.coordinates, salesmen, &params)?;
    let write = |out: &mut dyn Write, solution: &MtspSolution| -> std::io::Result<()> {
        let preset_name = match preset {
            MtspPreset::Paper => "paper",
            MtspPreset::Improved => "improved",
        };
        writeln!(
            out,
            "instance {} with {} salesmen, preset {}, seed {}",
            instance.name, salesmen, preset_name, seed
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
    };
    write(out, &solution).map_err(MtspError::Write)?;
    Ok(solution)
}
