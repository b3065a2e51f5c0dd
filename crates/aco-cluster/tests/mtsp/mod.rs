//! The min-max mTSP mode on coordinates: the mapping onto a cluster problem, the solver and the
//! caller's stop check (the TSPLIB reader and the command are tested in `datamule-cli`).

use datamule_aco_cluster::MtspError;
use datamule_aco_cluster::mtsp::{
    MtspPreset, mtsp_params, mtsp_problem, solve_mtsp, solve_mtsp_until, tour_length,
};
use std::cell::Cell;

/// A depot at the origin and twelve cities on two rings around it.
fn cities() -> Vec<[f64; 2]> {
    let mut points = vec![[0.0, 0.0]];
    for i in 0..12 {
        let angle = i as f64 * std::f64::consts::TAU / 12.0;
        let radius = if i % 2 == 0 { 10.0 } else { 17.0 };
        points.push([radius * angle.cos(), radius * angle.sin()]);
    }
    points
}

#[test]
fn solves_with_valid_closed_tours() {
    let coordinates = cities();
    for (m, params) in [
        (4, mtsp_params(MtspPreset::Paper).cycles(20)),
        (3, mtsp_params(MtspPreset::Improved).cycles(5)),
    ] {
        let solution = solve_mtsp(&coordinates, m, &params).unwrap();
        assert_eq!(solution.tours.len(), m);
        let mut visited: Vec<usize> = solution
            .tours
            .iter()
            .flat_map(|t| t[1..t.len() - 1].to_vec())
            .collect();
        visited.sort();
        assert_eq!(visited, (1..13).collect::<Vec<_>>());
        for (tour, length) in solution.tours.iter().zip(&solution.lengths) {
            assert_eq!((tour[0], tour[tour.len() - 1]), (0, 0));
            assert!((tour_length(&coordinates, tour) - length).abs() < 1e-9);
        }
        assert_eq!(
            solution.longest,
            solution.lengths.iter().copied().fold(0.0, f64::max)
        );
        // Every tour reaches a city on the outer ring at least once: 2 · 17 is a lower bound.
        assert!(solution.longest >= 34.0 - 1e-9);
    }
}

#[test]
fn a_stop_that_never_fires_changes_nothing() {
    let coordinates = cities();
    let params = mtsp_params(MtspPreset::Improved).cycles(15).seed(4);
    let checks = Cell::new(0);
    let stop = || {
        checks.set(checks.get() + 1);
        false
    };
    assert_eq!(
        solve_mtsp_until(&coordinates, 3, &params, &stop).unwrap(),
        solve_mtsp(&coordinates, 3, &params).unwrap()
    );
    // Asked before every cycle after the first.
    assert_eq!(checks.get(), 14);
}

#[test]
fn a_stop_that_fires_ends_after_the_first_cycle() {
    let coordinates = cities();
    let params = mtsp_params(MtspPreset::Paper).seed(2);
    let stopped = solve_mtsp_until(&coordinates, 3, &params.clone().cycles(500), &|| true).unwrap();
    assert_eq!(
        stopped,
        solve_mtsp(&coordinates, 3, &params.cycles(1)).unwrap()
    );
}

#[test]
fn rejects_bad_salesman_counts() {
    for salesmen in [0, 13] {
        assert!(matches!(
            mtsp_problem(&cities(), salesmen),
            Err(MtspError::Salesmen { cities: 12, .. })
        ));
    }
    assert!(mtsp_problem(&cities(), 12).is_ok());
}
