//! The three lower bounds on the embedded scenario for k = 2..5, how long each takes, and the
//! ratios of both presets' plans to each (docs/benchmarks.md, "Bounds that certify").
//!
//! `cargo run --release -p datamule --example bounds [-- --no-plans]`

use std::time::Instant;

use datamule::bounds::lower::{lower_bound, ratio};
use datamule::bounds::model::model_bound;
use datamule::{PAPER_SCENARIO, PlanOptions, Preset, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let plans = !std::env::args().any(|arg| arg == "--no-plans");
    let scenario = Scenario::from_ron_str(PAPER_SCENARIO)?;
    println!(
        "k  plain  assign  model   t_plain  t_model   preset    t_full  r_plain  r_assign  r_model"
    );
    for k in 2..=5 {
        let clock = Instant::now();
        let plain = lower_bound(&scenario, k)?;
        let t_plain = clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        let model = model_bound(&scenario, k)?;
        let t_model = clock.elapsed().as_secs_f64();
        let head = format!(
            "{k}  {:>5.1}  {:>6.1}  {:>5.1}  {:>7.4}s {:>7.3}s",
            plain.value, plain.assignment, model.value, t_plain, t_model
        );
        if !plans {
            println!("{head}");
            continue;
        }
        for preset in [Preset::Paper, Preset::Improved] {
            let options = PlanOptions::new(k).seed(scenario.seed()).preset(preset);
            let full = datamule::plan(&scenario, &options)?.metrics.full_time;
            println!(
                "{head}   {:<8} {:>7.1}  {:>7.2}  {:>8.2}  {:>7.2}",
                format!("{preset:?}").to_lowercase(),
                full,
                ratio(full, plain.value),
                ratio(full, plain.assignment),
                ratio(full, model.value)
            );
        }
    }
    Ok(())
}
