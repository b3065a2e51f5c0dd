//! The cost of keeping robots apart: for the embedded scenario and generated fields in the
//! paper's style (40 sensor nodes, 15 obstacles, 200 m, seeds 1..=N), k = 2..5, the paper
//! preset (or the one named by a second argument) with `robot.min_separation` 0 (off) and 1 m
//! (the default). Every plan with separation is checked by the independent verifier.
//!
//! `cargo run --release -p datamule-cli --example separation [FIELDS] [paper|improved]` (default
//! 30 fields, paper); prints a Markdown table for docs/benchmarks.md.

use datamule::generate::{GenerateParams, generate};
use datamule::{PAPER_SCENARIO, PlanOptions, Preset, Scenario, ScenarioFile, plan};

fn scenarios(fields: u64) -> Vec<ScenarioFile> {
    let embedded = Scenario::from_ron_str(PAPER_SCENARIO).expect("the embedded scenario is valid");
    let mut all = vec![embedded.model().clone()];
    for seed in 1..=fields {
        let params = GenerateParams::new(40, 15, 5).seed(seed).field_size(200.0);
        all.push(generate(&params).expect("the generator makes valid fields"));
    }
    all
}

/// What one plan gave.
struct Run {
    full_time: f64,
    closest: f64,
    /// The S-jogs its robots drive.
    jogs: usize,
    /// Whether the independent verifier found it viable.
    viable: bool,
}

/// The plan with the separation `separation`, or why not.
fn run(model: &ScenarioFile, k: usize, separation: f64, preset: Preset) -> Result<Run, String> {
    let mut model = model.clone();
    model.robot.min_separation = separation;
    let scenario = Scenario::from_file_model(model).map_err(|e| e.to_string())?;
    let options = PlanOptions::new(k).seed(scenario.seed()).preset(preset);
    let planned = plan(&scenario, &options).map_err(|e| e.to_string())?;
    let report = datamule_verify::verify_plan(scenario.model(), &planned);
    if !report.is_viable() {
        eprintln!("k = {k}: not viable: {report}");
    }
    Ok(Run {
        full_time: planned.metrics.full_time,
        closest: planned.metrics.min_separation.unwrap_or(f64::INFINITY),
        jogs: planned.jogs(),
        viable: report.is_viable(),
    })
}

fn main() {
    let fields = std::env::args()
        .nth(1)
        .and_then(|arg| arg.parse().ok())
        .unwrap_or(30);
    let preset = match std::env::args().nth(2).as_deref() {
        Some("improved") => Preset::Improved,
        _ => Preset::Paper,
    };
    let all = scenarios(fields);
    println!(
        "| k | runs | too close without (< 1 m) | min distance without (mean / worst) | full time without | full time with | change | min distance with (worst) | jogs | verified viable | refused |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for k in 2..=5 {
        let (mut runs, mut close, mut refused, mut jogs, mut viable) = (0, 0, 0, 0, 0);
        let (mut off_time, mut on_time, mut off_min, mut worst_off, mut worst_on) =
            (0.0, 0.0, 0.0, f64::INFINITY, f64::INFINITY);
        for model in &all {
            let Ok(off) = run(model, k, 0.0, preset) else {
                continue;
            };
            let (t_off, d_off) = (off.full_time, off.closest);
            match run(model, k, 1.0, preset) {
                Ok(on) => {
                    let (t_on, d_on) = (on.full_time, on.closest);
                    runs += 1;
                    jogs += on.jogs;
                    viable += usize::from(on.viable);
                    off_time += t_off;
                    on_time += t_on;
                    off_min += d_off;
                    worst_off = worst_off.min(d_off);
                    worst_on = worst_on.min(d_on);
                    close += usize::from(d_off < 1.0);
                }
                Err(error) => {
                    refused += 1;
                    eprintln!("k = {k}: {error}");
                }
            }
        }
        let n = f64::from(runs);
        println!(
            "| {k} | {runs} | {close} | {:.2} / {:.3} m | {:.1} s | {:.1} s | {:+.2} % | {:.3} m | {jogs} | {viable} | {refused} |",
            off_min / n,
            worst_off,
            off_time / n,
            on_time / n,
            100.0 * (on_time / off_time - 1.0),
            worst_on,
        );
    }
}
