//! Do priorities steer the plan? Issue 12's benchmark: top-priority time, the mean relative
//! position of the priority-1 nodes in their routes, and the full collection time, for several
//! readings of Algorithm 2's priority terms.
//!
//! ```text
//! cargo run --release -p datamule --example priorities                  # embedded + seeds 1..30
//! cargo run --release -p datamule --example priorities -- --fields 5    # embedded + seeds 1..5
//! cargo run --release -p datamule --example priorities -- --variants weighted,equal
//! cargo run --release -p datamule --example priorities -- --variants gamma=1,gamma=1.5,equal
//! ```
//!
//! Fields: the embedded paper scenario and `datamule::generate` with 40 sensor nodes, 15
//! obstacles and 5 start nodes for seeds `1..=F` (the paper's field), each planned with
//! `k = 2..5`, plan seed 0. Variants:
//! - `weighted`: the paper preset as it is (`priority_model: weighted`, the default);
//! - `literal`: the paper preset with `priority_model: literal` (Eqs. 8 and 10 as printed);
//! - `equal`: the paper preset with every sensor node at priority 1;
//! - `improved`: the improved preset (its default priority handling);
//! - `gamma=X`: the paper preset with the choice rule's priority exponent γ = X
//!   (`solver.cluster.priority_exponent`; the default reading's own is 2).
//!
//! Every measurement uses the field's own priority-1 nodes (also for `equal`): the top-priority
//! time is their latest `arrival + download_time`, the relative position of a node is
//! `index / (route length − 1)` in its agent's sequence (0 = first, 1 = last; 0 for a route of one
//! node). Every plan is checked with `datamule-verify`... by the test suite, not here: this
//! example only measures. Output: one Markdown table, means over all runs, and the ratios of the
//! means to `equal`'s.

use std::collections::HashSet;

use datamule::format::PriorityModelChoice;
use datamule::generate::{GenerateParams, generate};
use datamule::{PAPER_SCENARIO, PlanFile, PlanOptions, Preset, Scenario, ScenarioFile, plan};
use rayon::prelude::*;

/// One plan's measurements.
#[derive(Debug, Clone, Copy)]
struct Measure {
    full_time: f64,
    priority_time: f64,
    relative_position: f64,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|p| args.get(p + 1))
            .cloned()
    };
    let n_fields: u64 = flag("--fields").map_or(Ok(30), |v| v.parse())?;
    let variants: Vec<String> = flag("--variants")
        .unwrap_or_else(|| "weighted,literal,equal,improved".to_string())
        .split(',')
        .map(str::to_string)
        .collect();
    let mut fields = vec![ScenarioFile::from_ron_str(PAPER_SCENARIO, "paper.ron")?];
    for seed in 1..=n_fields {
        fields.push(generate(&GenerateParams::new(40, 15, 5).seed(seed))?);
    }
    let runs: Vec<(usize, usize)> = (0..fields.len())
        .flat_map(|field| (2..=5).map(move |k| (field, k)))
        .collect();
    println!(
        "| variant | runs | mean top-priority time [s] | mean relative position of priority-1 nodes | mean full time [s] | top time / equal | full time / equal |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    let mut table = Vec::new();
    for variant in &variants {
        let measures: Vec<Measure> = runs
            .par_iter()
            .map(|&(field, k)| run(&fields[field], k, variant))
            .collect::<Result<_, String>>()?;
        let count = measures.len() as f64;
        let mean = |f: fn(&Measure) -> f64| measures.iter().map(f).sum::<f64>() / count;
        table.push((
            variant.clone(),
            measures.len(),
            mean(|m| m.priority_time),
            mean(|m| m.relative_position),
            mean(|m| m.full_time),
        ));
    }
    let equal = table.iter().find(|row| row.0 == "equal").cloned();
    for (variant, count, top, position, full) in &table {
        let ratio = |value: f64, of: Option<f64>| {
            of.map_or("-".to_string(), |o| format!("{:.3}", value / o))
        };
        println!(
            "| {variant} | {count} | {top:.1} | {position:.3} | {full:.1} | {} | {} |",
            ratio(*top, equal.as_ref().map(|e| e.2)),
            ratio(*full, equal.as_ref().map(|e| e.4)),
        );
    }
    Ok(())
}

/// Plans `field` with `k` agents as `variant` says and measures it.
fn run(field: &ScenarioFile, k: usize, variant: &str) -> Result<Measure, String> {
    let urgent: HashSet<String> = field
        .sensors
        .iter()
        .filter(|s| s.priority == 1)
        .map(|s| s.circle.id.clone())
        .collect();
    let mut model = field.clone();
    let mut preset = Preset::Paper;
    match variant {
        "weighted" => {}
        "literal" => model.solver.cluster.priority_model = Some(PriorityModelChoice::Literal),
        "equal" => model.sensors.iter_mut().for_each(|s| s.priority = 1),
        "improved" => preset = Preset::Improved,
        other => match other.strip_prefix("gamma=").map(str::parse::<f64>) {
            Some(Ok(gamma)) => model.solver.cluster.priority_exponent = Some(gamma),
            _ => return Err(format!("unknown variant `{other}`")),
        },
    }
    let scenario = Scenario::from_file_model(model).map_err(|e| e.to_string())?;
    let plan = plan(&scenario, &PlanOptions::new(k).preset(preset)).map_err(|e| e.to_string())?;
    Ok(measure(&plan, &urgent))
}

fn measure(plan: &PlanFile, urgent: &HashSet<String>) -> Measure {
    let mut positions = Vec::new();
    let mut priority_time: f64 = 0.0;
    for agent in &plan.agents {
        let last = agent.sequence.len().saturating_sub(1).max(1) as f64;
        for (index, visit) in agent.visits.iter().enumerate() {
            if urgent.contains(&visit.node) {
                positions.push(index as f64 / last);
                priority_time = priority_time.max(visit.arrival + visit.download_time);
            }
        }
    }
    Measure {
        full_time: plan.metrics.full_time,
        priority_time,
        relative_position: positions.iter().sum::<f64>() / positions.len().max(1) as f64,
    }
}
