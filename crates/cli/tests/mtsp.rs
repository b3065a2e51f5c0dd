//! The `mtsp` command: the TSPLIB reader, the solver on the shipped instances and the command
//! line through `datamule_cli::cli::run`.

use datamule::aco_cluster::MtspError;
use datamule::aco_cluster::mtsp::{MtspPreset, mtsp_params, solve_mtsp, tour_length};
use datamule_cli::cli::{CliError, run};
use datamule_cli::mtsp::{MtspCommandError, TsplibError, parse_tsplib, read_tsplib};

/// A TSPLIB instance shipped with the colony crate (the benchmark data).
fn data(file: &str) -> String {
    format!("{}/../aco-cluster/data/{file}", env!("CARGO_MANIFEST_DIR"))
}

/// Checks that an error is the expected variant.
type ErrorCheck = fn(&TsplibError) -> bool;

const HEADER: &str = "NAME : t\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\n";

#[test]
fn reads_the_shipped_instances() {
    for (file, n, first, last) in [
        ("eil51.tsp", 51, [37.0, 52.0], [30.0, 40.0]),
        ("berlin52.tsp", 52, [565.0, 575.0], [1740.0, 245.0]),
        ("eil76.tsp", 76, [22.0, 22.0], [40.0, 40.0]),
        ("rat99.tsp", 99, [6.0, 4.0], [85.0, 204.0]),
    ] {
        let instance = read_tsplib(&data(file)).unwrap();
        assert_eq!(instance.coordinates.len(), n);
        assert_eq!(instance.coordinates[0], first);
        assert_eq!(instance.coordinates[n - 1], last);
    }
}

#[test]
fn rejects_malformed_files() {
    let coords = "NODE_COORD_SECTION\n1 0 0\n2 1 0\n3 0 1\nEOF\n";
    assert!(parse_tsplib(&format!("{HEADER}{coords}")).is_ok());
    let cases: Vec<(String, ErrorCheck)> = vec![
        (
            format!("{}{coords}", HEADER.replace("EUC_2D", "GEO")),
            |e| matches!(e, TsplibError::Unsupported { key, .. } if key == "EDGE_WEIGHT_TYPE"),
        ),
        (
            format!("{}{coords}", HEADER.replace("TYPE : TSP", "TYPE : ATSP")),
            |e| matches!(e, TsplibError::Unsupported { key, .. } if key == "TYPE"),
        ),
        (
            format!("{}{coords}", HEADER.replace("DIMENSION : 3\n", "")),
            |e| {
                matches!(
                    e,
                    TsplibError::Dimension {
                        declared: None,
                        found: 3
                    }
                )
            },
        ),
        (format!("{}{coords}", HEADER.replace("3", "4")), |e| {
            matches!(
                e,
                TsplibError::Dimension {
                    declared: Some(4),
                    found: 3
                }
            )
        }),
        (format!("{}{coords}", HEADER.replace("3", "x")), |e| {
            matches!(e, TsplibError::Malformed { line: 3, .. })
        }),
        (
            format!("{HEADER}NODE_COORD_SECTION\n1 0 0\n3 1 0\n2 0 1\n"),
            |e| {
                matches!(
                    e,
                    TsplibError::NodeId {
                        line: 7,
                        expected: 2,
                        found: 3
                    }
                )
            },
        ),
        (
            format!("{HEADER}NODE_COORD_SECTION\n1 0 0\n2 1 zero\n3 0 1\n"),
            |e| matches!(e, TsplibError::Malformed { line: 7, .. }),
        ),
        (
            format!("{HEADER}NODE_COORD_SECTION\n1 0 0\n2 1\n3 0 1\n"),
            |e| matches!(e, TsplibError::Malformed { line: 7, .. }),
        ),
        (
            format!("{HEADER}NODE_COORD_SECTION\n1 0 0\n2 inf 0\n3 0 1\n"),
            |e| matches!(e, TsplibError::Malformed { line: 7, .. }),
        ),
        (HEADER.to_string(), |e| {
            matches!(e, TsplibError::NoCoordinates)
        }),
        (
            format!("{HEADER}EDGE_WEIGHT_SECTION\n0 1 2\n"),
            |e| matches!(e, TsplibError::Unsupported { key, .. } if key == "EDGE_WEIGHT_SECTION"),
        ),
        (format!("{HEADER}garbage line\n{coords}"), |e| {
            matches!(e, TsplibError::Malformed { line: 5, .. })
        }),
    ];
    for (text, expected) in cases {
        let error = parse_tsplib(&text).unwrap_err();
        assert!(expected(&error), "{text:?} gave {error:?}");
    }
    assert!(matches!(
        read_tsplib("/nonexistent/file.tsp"),
        Err(TsplibError::Io { .. })
    ));
}

#[test]
fn solves_eil51_with_valid_closed_tours() {
    let instance = read_tsplib(&data("eil51.tsp")).unwrap();
    // The trivial bound 2·max_i d(1, i) = 112.071 (benchmarks README).
    let lower_bound = 2.0
        * (1..51)
            .map(|i| tour_length(&instance.coordinates, &[0, i]))
            .fold(0.0, f64::max);
    assert!((lower_bound - 112.071).abs() < 1e-3);
    for (m, params) in [
        (7, mtsp_params(MtspPreset::Paper).cycles(20)),
        (3, mtsp_params(MtspPreset::Improved).cycles(5)),
    ] {
        let solution = solve_mtsp(&instance.coordinates, m, &params).unwrap();
        assert_eq!(solution.tours.len(), m);
        let mut cities: Vec<usize> = solution
            .tours
            .iter()
            .flat_map(|t| t[1..t.len() - 1].to_vec())
            .collect();
        cities.sort();
        assert_eq!(cities, (1..51).collect::<Vec<_>>());
        for (tour, length) in solution.tours.iter().zip(&solution.lengths) {
            assert_eq!((tour[0], tour[tour.len() - 1]), (0, 0));
            assert!((tour_length(&instance.coordinates, tour) - length).abs() < 1e-9);
        }
        assert_eq!(
            solution.longest,
            solution.lengths.iter().copied().fold(0.0, f64::max)
        );
        assert!(solution.longest >= lower_bound - 1e-9);
    }
}

#[test]
fn improved_preset_beats_paper_preset_on_eil51() {
    let instance = read_tsplib(&data("eil51.tsp")).unwrap();
    let paper = solve_mtsp(
        &instance.coordinates,
        3,
        &mtsp_params(MtspPreset::Paper).cycles(100),
    )
    .unwrap();
    let improved = solve_mtsp(
        &instance.coordinates,
        3,
        &mtsp_params(MtspPreset::Improved).cycles(40),
    )
    .unwrap();
    assert!(
        improved.longest < paper.longest,
        "{} vs {}",
        improved.longest,
        paper.longest
    );
    // Within 10 % of the best known 159.57 even with few cycles.
    assert!(improved.longest < 159.57 * 1.10, "{}", improved.longest);
}

#[test]
fn cli_prints_tours_and_longest_on_the_last_line() {
    let file = data("eil51.tsp");
    let mut out = Vec::new();
    run(
        [
            "mtsp",
            file.as_str(),
            "--salesmen",
            "2",
            "--preset",
            "paper",
            "--seed",
            "3",
            "--cycles",
            "10",
        ],
        &mut out,
    )
    .unwrap();
    let instance = read_tsplib(&file).unwrap();
    let solution = solve_mtsp(
        &instance.coordinates,
        2,
        &mtsp_params(MtspPreset::Paper).seed(3).cycles(10),
    )
    .unwrap();
    let text = String::from_utf8(out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(
        lines[0],
        "instance eil51 with 2 salesmen, preset paper, seed 3"
    );
    let last: f64 = lines[3].rsplit(' ').next().unwrap().parse().unwrap();
    assert!((last - solution.longest).abs() < 1e-4);
    assert!(lines[1].starts_with("tour 1 length"));
    let ids: Vec<usize> = lines[1]
        .split(": ")
        .nth(1)
        .unwrap()
        .split(' ')
        .map(|s| s.parse().unwrap())
        .collect();
    assert_eq!((ids[0], ids[ids.len() - 1]), (1, 1));
}

#[test]
fn cli_time_limit_still_returns_valid_tours() {
    let file = data("eil51.tsp");
    let mut out = Vec::new();
    run(
        ["mtsp", file.as_str(), "-m", "3", "--time-limit", "0.05"],
        &mut out,
    )
    .unwrap();
    let text = String::from_utf8(out).unwrap();
    assert_eq!(text.lines().count(), 5, "{text}");
    assert!(
        text.lines()
            .last()
            .unwrap()
            .starts_with("longest tour length: ")
    );
}

#[test]
fn cli_rejects_bad_arguments() {
    let file = data("eil51.tsp");
    let run = |args: &[&str]| run(["mtsp"].iter().chain(args), &mut Vec::new());
    for args in [
        &[file.as_str()][..],
        &["--salesmen", "2"],
        &[file.as_str(), "--salesmen", "two"],
        &[file.as_str(), "--salesmen", "2", "--preset", "best"],
        &[file.as_str(), "--salesmen", "2", "--time-limit", "-1"],
        &[file.as_str(), "--salesmen", "2", "--time-limit", "0"],
        &[file.as_str(), "--salesmen", "2", "--bogus"],
    ] {
        assert!(matches!(run(args), Err(CliError::Usage(_))), "{args:?}");
    }
    for salesmen in ["0", "51"] {
        let result = run(&[file.as_str(), "--salesmen", salesmen]);
        assert!(
            matches!(
                result,
                Err(CliError::Mtsp(MtspCommandError::Solve(
                    MtspError::Salesmen { cities: 50, .. }
                )))
            ),
            "{salesmen}: {result:?}"
        );
    }
    assert!(matches!(
        run(&["/nonexistent/file.tsp", "-m", "2"]),
        Err(CliError::Mtsp(MtspCommandError::Tsplib(
            TsplibError::Io { .. }
        )))
    ));
}
