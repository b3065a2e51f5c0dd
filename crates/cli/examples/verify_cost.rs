//! The cost of `plan` verifying what it writes: planning time against verification time on the
//! embedded scenario for k = 2..5 and both presets (docs/benchmarks.md § Verifying before
//! writing).
//!
//! ```text
//! cargo run --release -p datamule-cli --example verify_cost
//! ```
//!
//! Times are process CPU seconds (user + system, from `/proc/self/stat`, 10 ms ticks), so the
//! other jobs of a shared machine do not count; the verification is repeated `REPEATS` times
//! and averaged, since one run is close to a tick.

use datamule::{PlanOptions, Preset, Scenario, plan};
use datamule_cli::self_check::verified_plan;

/// Verifications per plan, averaged.
const REPEATS: u32 = 20;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scenario = Scenario::from_ron_str(include_str!("../../../scenarios/paper.ron"))?;
    println!("| preset | k | plan (CPU s) | verify (CPU s) | verify / plan |");
    println!("| --- | --- | --- | --- | --- |");
    for preset in [Preset::Paper, Preset::Improved] {
        for k in 2..=5 {
            let started = cpu_seconds();
            let planned = plan(&scenario, &PlanOptions::new(k).preset(preset))?;
            let planning = cpu_seconds() - started;
            let started = cpu_seconds();
            for _ in 0..REPEATS {
                verified_plan(&scenario, planned.clone(), "paper")?;
            }
            let verifying = (cpu_seconds() - started) / f64::from(REPEATS);
            println!(
                "| {preset:?} | {k} | {planning:.2} | {verifying:.4} | {:.2} % |",
                100.0 * verifying / planning
            );
        }
    }
    Ok(())
}

/// User + system CPU seconds of this process so far.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (which is in parentheses): utime is the 12th, stime the 13th.
    let after = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let fields: Vec<f64> = after
        .split_whitespace()
        .map(|field| field.parse().unwrap_or(0.0))
        .collect();
    let ticks = fields.get(11).copied().unwrap_or(0.0) + fields.get(12).copied().unwrap_or(0.0);
    ticks / 100.0
}
