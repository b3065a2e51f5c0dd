//! Criterion benchmarks of Algorithm 2: the paper's size (40 sensor nodes, k = 2..5, N_c = 2000,
//! m = n'/2) and the growth with n = 100..1000 sensor nodes (capped teams and candidate lists).

#![allow(missing_docs)] // criterion_group! generates an undocumented function.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use datamule_aco_cluster::{
    ClusterParams, ClusterProblem, DistanceMatrix, SensorNode, cluster_nodes,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The paper's scenario: a 200 m square, `n` sensor nodes (the first quarter urgent), 0.5 MB each,
/// r1 = 250 kB/s, v = 4 m/s, k random start nodes, one end node in the lower left corner.
fn field(n_sensors: usize, n_agents: usize, seed: u64) -> ClusterProblem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let side = 200.0 * (n_sensors as f64 / 40.0).sqrt();
    let mut points: Vec<[f64; 2]> = (0..n_agents + n_sensors)
        .map(|_| [rng.random_range(0.0..side), rng.random_range(0.0..side)])
        .collect();
    points.push([0.0, 0.0]);
    let sensors = (0..n_sensors)
        .map(|i| SensorNode {
            data: 500_000.0,
            priority: if i < n_sensors / 4 { 1 } else { 2 },
        })
        .collect();
    ClusterProblem::new(
        n_agents,
        sensors,
        1,
        DistanceMatrix::from_points(&points).unwrap(),
        4.0,
        250_000.0,
    )
    .unwrap()
}

fn paper_size(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper_size_40_nodes_2000_cycles");
    group.sample_size(10);
    for k in 2..=5 {
        let problem = field(40, k, 1);
        let params = ClusterParams::paper();
        group.bench_with_input(BenchmarkId::new("paper", k), &problem, |b, problem| {
            b.iter(|| cluster_nodes(problem, &params).unwrap().cost)
        });
        let improved = ClusterParams::improved();
        group.bench_with_input(BenchmarkId::new("improved", k), &problem, |b, problem| {
            b.iter(|| cluster_nodes(problem, &improved).unwrap().cost)
        });
    }
    group.finish();
}

fn growth(c: &mut Criterion) {
    let mut group = c.benchmark_group("growth_100_cycles_k3");
    group.sample_size(10);
    for n in [40, 100, 200, 500, 1000] {
        let problem = field(n, 3, 2);
        let params = ClusterParams::paper()
            .cycles(100)
            .max_teams(Some(20))
            .max_candidates(Some(20));
        group.bench_with_input(
            BenchmarkId::new("paper_capped", n),
            &problem,
            |b, problem| b.iter(|| cluster_nodes(problem, &params).unwrap().cost),
        );
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default();
    targets = paper_size, growth
}
criterion_main!(benches);
