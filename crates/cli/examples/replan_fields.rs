//! Replanning after a lost robot (issue 25) on generated fields in the paper's style (40 sensor
//! nodes, 15 obstacles, 200 m, seeds 1..=N), k = 3, 4, 5 in turn: one robot (drawn with a
//! seeded ChaCha RNG) is lost at a time drawn in the first half of the mission, and the plan is
//! replanned with the same preset. Every replanned plan is checked by the independent verifier;
//! the wall time of the replan call alone is measured.
//!
//! `cargo run --release -p datamule-cli --example replan_fields [FIELDS] [paper|improved]`
//! (default 30 fields, paper); prints a Markdown table for docs/benchmarks.md.

use std::time::Instant;

use datamule::generate::{GenerateParams, generate};
use datamule::replan::{Events, replan};
use datamule::{PlanOptions, Preset, Scenario, plan};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    let fields: u64 = std::env::args()
        .nth(1)
        .and_then(|arg| arg.parse().ok())
        .unwrap_or(30);
    let preset = match std::env::args().nth(2).as_deref() {
        Some("improved") => Preset::Improved,
        _ => Preset::Paper,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    println!(
        "| field | k | lost robot | at (s) | full time before (s) | after (s) | replan wall (s) | verified |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let (mut viable, mut worst, mut total) = (0, 0.0_f64, 0.0);
    for seed in 1..=fields {
        let k = 3 + (seed as usize - 1) % 3;
        let params = GenerateParams::new(40, 15, 5).seed(seed).field_size(200.0);
        let model = generate(&params).expect("the generator makes valid fields");
        let scenario = Scenario::from_file_model(model).expect("valid");
        let options = PlanOptions::new(k).seed(scenario.seed()).preset(preset);
        let original = plan(&scenario, &options).expect("plans");
        let lost = rng.random_range(0..k);
        let at = rng.random_range(0.05..0.5) * original.metrics.full_time;
        let at = (at * 10.0).round() / 10.0;
        let clock = Instant::now();
        let result = replan(&original, &Events::at(at).lose(lost), preset);
        let wall = clock.elapsed().as_secs_f64();
        worst = worst.max(wall);
        total += wall;
        match result {
            Ok(replanned) => {
                let report = datamule_verify::verify_plan_self(&replanned);
                if report.is_viable() {
                    viable += 1;
                } else {
                    eprintln!("field {seed}: not viable: {report}");
                }
                println!(
                    "| {seed} | {k} | {} | {at} | {:.1} | {:.1} | {wall:.3} | {} |",
                    lost + 1,
                    original.metrics.full_time,
                    replanned.metrics.full_time,
                    if report.is_viable() { "yes" } else { "NO" }
                );
            }
            Err(error) => println!(
                "| {seed} | {k} | {} | {at} | {:.1} | refused: {error} | {wall:.3} | - |",
                lost + 1,
                original.metrics.full_time
            ),
        }
    }
    println!(
        "\n{viable} of {fields} replanned plans verified; replan wall time mean {:.3} s, worst {worst:.3} s ({preset:?} preset)",
        total / fields as f64
    );
}
