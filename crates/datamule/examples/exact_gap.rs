//! Both presets against the model's optimum on 30 small generated fields (docs/benchmarks.md,
//! "Gap to the exact optimum").
//!
//! `cargo run --release -p datamule --example exact_gap [-- FIELDS]`
//!
//! Field `f` (0-based): `n = 6 + f % 3` sensor nodes, `1 + f % 3` obstacles, `k = 2 + f % 2`
//! agents, generator seed `100 + f`, side `200 √(n / 40)` m (the paper's density).

use std::time::Instant;

use datamule::bounds::exact::{exact_optimum, exact_optimum_capped};
use datamule::format::NeverWorseIn;
use datamule::generate::{GenerateParams, generate};
use datamule::{PlanOptions, Preset, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fields: usize = std::env::args()
        .nth(1)
        .map(|arg| arg.parse())
        .transpose()?
        .unwrap_or(30);
    println!(
        "field  n  obst  k   optimum  capped  paper  improved   gap_paper  gap_improved  gap_no_delays  gap_unseparated  gap_to_capped  gap_full_time_rule  solved  assign  t_exact"
    );
    let mut gaps: [Vec<f64>; 6] = Default::default();
    let mut exact_seconds = 0.0;
    for field in 0..fields {
        let (n, obstacles, k) = (6 + field % 3, 1 + field % 3, 2 + field % 2);
        let seed = 100 + field as u64;
        let side = 200.0 * (n as f64 / 40.0).sqrt();
        let model = generate(
            &GenerateParams::new(n, obstacles, k)
                .seed(seed)
                .field_size(side),
        )?;
        let mut unseparated = model.clone();
        unseparated.robot.min_separation = 0.0;
        let mut full_time_rule = model.clone();
        full_time_rule.solver.never_worse_in = Some(NeverWorseIn::FullTime);
        let scenario = Scenario::from_file_model(model)?;
        let unseparated = Scenario::from_file_model(unseparated)?;
        let full_time_rule = Scenario::from_file_model(full_time_rule)?;
        let clock = Instant::now();
        let optimum = exact_optimum(&scenario, k)?;
        let elapsed = clock.elapsed().as_secs_f64();
        exact_seconds += elapsed;
        let mut times = [0.0; 2];
        let mut plans = Vec::new();
        for (slot, preset) in [Preset::Paper, Preset::Improved].into_iter().enumerate() {
            let options = PlanOptions::new(k).seed(seed).preset(preset);
            let plan = datamule::plan(&scenario, &options)?;
            times[slot] = plan.metrics.full_time;
            gaps[slot].push(times[slot] / optimum.full_time - 1.0);
            plans.push(plan);
        }
        // The optimum under the improved preset's never-worse rule: top-priority reads no
        // later than the paper preset's plan.
        let capped = exact_optimum_capped(&scenario, k, Some(plans[0].metrics.priority_time))
            .map_or(f64::NAN, |optimum| optimum.full_time);
        gaps[4].push(times[1] / capped - 1.0);
        // The improved preset without the separation's waiting loops (which the optimum omits).
        let options = PlanOptions::new(k).seed(seed).preset(Preset::Improved);
        let free = datamule::plan(&unseparated, &options)?.metrics.full_time;
        gaps[3].push(free / optimum.full_time - 1.0);
        // The improved preset without delays for speed: inside the optimum's model.
        let inside = datamule::plan(&scenario, &options.delays_for_speed(false))?;
        gaps[2].push(inside.metrics.full_time / optimum.full_time - 1.0);
        // The improved preset never worse in full time only: the optimum's own objective.
        let traded = datamule::plan(&full_time_rule, &options)?.metrics.full_time;
        gaps[5].push(traded / optimum.full_time - 1.0);
        // `*`: the improved preset returned the paper preset's plan (it did not dominate it).
        let fallback = if plans[0].agents == plans[1].agents {
            "*"
        } else {
            " "
        };
        println!(
            "{field:>5} {n:>2} {obstacles:>5} {k:>2} {:>9.1} {:>7.1} {:>6.1} {:>9.1} {:>10.2}% {:>12.2}%{fallback} {:>13.2}% {:>15.2}% {:>13.2}% {:>18.2}% {:>6} {:>7} {:>7.2}s",
            optimum.full_time,
            capped,
            times[0],
            times[1],
            100.0 * gaps[0].last().expect("pushed"),
            100.0 * gaps[1].last().expect("pushed"),
            100.0 * gaps[2].last().expect("pushed"),
            100.0 * gaps[3].last().expect("pushed"),
            100.0 * gaps[4].last().expect("pushed"),
            100.0 * gaps[5].last().expect("pushed"),
            optimum.solved,
            optimum.assignments,
            elapsed
        );
    }
    for (name, gaps) in [
        "paper",
        "improved",
        "improved, no delays for speed",
        "improved without separation",
        "improved, to the capped optimum",
        "improved, never worse in full time only",
    ]
    .iter()
    .zip(&gaps)
    {
        let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
        let worst = gaps.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let best = gaps.iter().copied().fold(f64::INFINITY, f64::min);
        println!(
            "{name:<40} gap mean {:.2} %, worst {:.2} %, best {:.2} %",
            100.0 * mean,
            100.0 * worst,
            100.0 * best
        );
    }
    println!("exact optimum: {exact_seconds:.1} s wall over {fields} fields");
    Ok(())
}
