//! ACO vs exact gap on random sub-paths, and what the visibility graph adds over the tree.
//!
//! ```text
//! cargo run --release -p datamule-aco-dynamic --example gap -- [cases] [seed] [ants] [budget]
//! ```
//!
//! Each case is a 200 m x 200 m field with obstacles and one visiting sequence (start, q
//! sensors in nearest-neighbour order, end), with the paper's robot (v = 4 m/s, Rmin = 4 m),
//! rates (250 kB/s, 7 zones) and data (0.5 MB per node). For each case it prints the number of
//! combinations, the exact `t_full`, the colony's gap over 5 seeds (paper parameters), and the
//! exact `t_full` when the alternatives also come from the visibility graph.

#[path = "support/field.rs"]
mod field;

use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, Decision, DynamicParams, Solver, plan_sub_path,
};
use field::random_case;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Colony runs per case.
const COLONY_SEEDS: u64 = 5;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let cases: usize = args.get(1).map_or(Ok(20), |text| text.parse())?;
    let seed: u64 = args.get(2).map_or(Ok(1), |text| text.parse())?;
    // m: ants per cycle; default `None` = max(1, n'/4) with n' the circles of the sub-path.
    let ants: Option<usize> = args.get(3).map(|text| text.parse()).transpose()?;
    // The branch and bound budget of the Auto runs (default that of `DynamicParams::new()`).
    let budget: Option<u64> = args.get(4).map(|text| text.parse()).transpose()?;
    println!(
        "| field | source | cases | median combinations | max combinations | ACO mean gap | ACO worst gap | ACO optimal runs | ACO + local search mean gap | worst | optimal runs | Auto mean gap | Auto worst gap | Auto exact/incumbent/colony | cases where Both beats Tree (exact t_full) |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (field, stops, obstacles) in [("sparse", 3..=7, 6..=14), ("dense", 5..=8, 20..=30)] {
        for source in [AlternativeSource::Tree, AlternativeSource::Both] {
            // The same cases for both sources.
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let alternatives = AlternativeParams::paper()
                .max_alternatives(6)
                .source(source);
            let mut combinations = Vec::new();
            let mut gaps = Vec::new();
            let mut searched_gaps = Vec::new();
            let mut auto_gaps = Vec::new();
            let mut decisions = [0usize; 3];
            let mut improved = 0;
            let mut gains = Vec::new();
            let mut solved = 0;
            for _case in 0..cases {
                let n_stops = rng.random_range(stops.clone());
                let n_obstacles = rng.random_range(obstacles.clone());
                let Some((problem, hulls)) = random_case(&mut rng, n_stops, n_obstacles) else {
                    continue;
                };
                let exact_params = DynamicParams::new()
                    .alternatives(alternatives)
                    .solver(Solver::Exact);
                let Ok(exact) = plan_sub_path(&problem, &hulls, &exact_params) else {
                    continue;
                };
                solved += 1;
                combinations.push(
                    exact
                        .alternatives_per_leg
                        .iter()
                        .map(|&n| n as f64)
                        .product::<f64>(),
                );
                for colony_seed in 0..COLONY_SEEDS {
                    let mut params = DynamicParams::paper()
                        .alternatives(alternatives)
                        .seed(colony_seed);
                    params.n_ants = ants;
                    let colony = plan_sub_path(&problem, &hulls, &params)?;
                    let gap = (colony.t_full - exact.t_full) / exact.t_full;
                    assert!(gap >= -1e-12, "the colony beat the exact solver");
                    gaps.push(gap);
                    let searched = plan_sub_path(&problem, &hulls, &params.local_search(true))?;
                    searched_gaps.push((searched.t_full - exact.t_full) / exact.t_full);
                    let mut auto_params = DynamicParams::new()
                        .alternatives(alternatives)
                        .seed(colony_seed);
                    auto_params.n_ants = ants;
                    if let Some(budget) = budget {
                        auto_params.exact_budget = budget;
                    }
                    let auto = plan_sub_path(&problem, &hulls, &auto_params)?;
                    auto_gaps.push((auto.t_full - exact.t_full) / exact.t_full);
                    match auto.decided_by {
                        Decision::Exact => decisions[0] += 1,
                        Decision::ExactIncumbent => decisions[1] += 1,
                        Decision::Colony | Decision::Given => decisions[2] += 1,
                    }
                }
                if source == AlternativeSource::Both {
                    let tree =
                        exact_params.alternatives(alternatives.source(AlternativeSource::Tree));
                    if let Ok(tree) = plan_sub_path(&problem, &hulls, &tree) {
                        gains.push((tree.t_full - exact.t_full) / tree.t_full);
                        if exact.t_full < tree.t_full - 1e-9 {
                            improved += 1;
                        }
                    }
                }
            }
            combinations.sort_by(f64::total_cmp);
            let median = combinations
                .get(combinations.len() / 2)
                .copied()
                .unwrap_or(0.0);
            let max = combinations.last().copied().unwrap_or(0.0);
            let (mean, worst, optimal) = summary(&gaps);
            let (searched_mean, searched_worst, searched_optimal) = summary(&searched_gaps);
            let (auto_mean, auto_worst, _) = summary(&auto_gaps);
            let improved = if source == AlternativeSource::Both {
                let mean_gain = gains.iter().sum::<f64>() / gains.len().max(1) as f64;
                let best_gain = gains.iter().copied().fold(0.0, f64::max);
                format!(
                    "{improved}/{solved} (mean {:.2} %, best {:.2} %)",
                    100.0 * mean_gain,
                    100.0 * best_gain
                )
            } else {
                "-".to_owned()
            };
            println!(
                "| {field} | {source:?} | {solved}/{cases} | {median:.0} | {max:.0} | {:.3} % | {:.3} % | {optimal}/{} | {:.3} % | {:.3} % | {searched_optimal}/{} | {:.3} % | {:.3} % | {}/{}/{} | {improved} |",
                100.0 * mean,
                100.0 * worst,
                gaps.len(),
                100.0 * searched_mean,
                100.0 * searched_worst,
                searched_gaps.len(),
                100.0 * auto_mean,
                100.0 * auto_worst,
                decisions[0],
                decisions[1],
                decisions[2],
            );
        }
    }
    Ok(())
}

/// Mean gap, worst gap and the number of optimal runs.
fn summary(gaps: &[f64]) -> (f64, f64, usize) {
    let mean = gaps.iter().sum::<f64>() / gaps.len().max(1) as f64;
    let worst = gaps.iter().copied().fold(0.0, f64::max);
    (
        mean,
        worst,
        gaps.iter().filter(|gap| **gap <= 1e-12).count(),
    )
}
