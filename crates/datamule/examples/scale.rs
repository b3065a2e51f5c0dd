//! Time and peak memory of Algorithm 1 against the number of nodes, obstacles and agents.
//!
//! ```text
//! cargo run --release -p datamule --example scale                 # the default grid
//! cargo run --release -p datamule --example scale -- --quick      # 40 and 100 nodes only
//! cargo run --release -p datamule --example scale -- --preset paper --timeout 120
//! cargo run --release -p datamule --example scale -- --one 1000 100 10 improved
//! ```
//!
//! Every configuration runs in its own child process (this binary with `--one`), so the peak
//! resident set (`VmHWM` of `/proc/self/status`) is that run's alone; the parent kills a child
//! after `--timeout` seconds (default 300) and reports it as timed out. Scenarios come from
//! `datamule::generate` with seed 1 in a square field of side `200 · sqrt(n / 40)` m (the paper's
//! density: 40 nodes on 200 m × 200 m). Stage times come from the planner's progress callback:
//! `cluster` is Algorithm 2, `paths` Algorithms 3-5 for all agents.
//!
//! Output: one Markdown table row per configuration.

use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use datamule::bounds::lower::lower_bound;
use datamule::generate::{GenerateParams, generate};
use datamule::{PlanError, PlanOptions, Preset, Progress, Scenario, plan_with_progress};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(position) = args.iter().position(|a| a == "--one") {
        let value = |offset: usize| args.get(position + offset).cloned().unwrap_or_default();
        let nodes: usize = value(1).parse()?;
        let obstacles: usize = value(2).parse()?;
        let k: usize = value(3).parse()?;
        let preset = parse_preset(&value(4))?;
        return run_one(nodes, obstacles, k, preset);
    }
    let flag = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|p| args.get(p + 1))
            .cloned()
    };
    let timeout: u64 = flag("--timeout").map_or(Ok(300), |v| v.parse())?;
    let presets: Vec<Preset> = match flag("--preset").as_deref() {
        None | Some("both") => vec![Preset::Paper, Preset::Improved],
        Some(name) => vec![parse_preset(name)?],
    };
    let quick = args.iter().any(|a| a == "--quick");
    let node_counts: &[usize] = if quick {
        &[40, 100]
    } else {
        &[40, 100, 200, 500, 1000]
    };
    let mut grid = Vec::new();
    for &nodes in node_counts {
        for obstacles in [15, 50, 100] {
            grid.push((nodes, obstacles, 5));
        }
    }
    for &nodes in node_counts {
        for k in [2, 10] {
            grid.push((nodes, 15, k));
        }
    }
    grid.push((1000, 100, 10));
    grid.sort_unstable();
    grid.dedup();
    let exe = std::env::current_exe()?;
    println!(
        "| nodes | obstacles | k | preset | field m | total s | cluster s | paths s | peak RSS MiB | full time s | LB s | ratio |"
    );
    println!("|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for preset in presets {
        let mut timed_out_at: Option<usize> = None;
        for &(nodes, obstacles, k) in &grid {
            if quick && nodes > 100 {
                continue;
            }
            if timed_out_at.is_some_and(|limit| nodes >= limit) {
                println!(
                    "| {nodes} | {obstacles} | {k} | {} | | skipped (a run this size timed out) | | | | | | |",
                    preset_name(preset)
                );
                continue;
            }
            let mut child = Command::new(&exe)
                .args([
                    "--one",
                    &nodes.to_string(),
                    &obstacles.to_string(),
                    &k.to_string(),
                    preset_name(preset),
                ])
                .stdout(Stdio::piped())
                .spawn()?;
            let started = Instant::now();
            let mut finished = None;
            while started.elapsed() < Duration::from_secs(timeout) {
                if let Some(status) = child.try_wait()? {
                    finished = Some(status);
                    break;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            match finished {
                Some(_) => {
                    let output = child.wait_with_output()?;
                    print!("{}", String::from_utf8_lossy(&output.stdout));
                }
                None => {
                    child.kill()?;
                    child.wait()?;
                    timed_out_at = Some(timed_out_at.map_or(nodes, |n| n.min(nodes)));
                    println!(
                        "| {nodes} | {obstacles} | {k} | {} | | > {timeout} (timed out) | | | | | | |",
                        preset_name(preset)
                    );
                }
            }
        }
    }
    Ok(())
}

/// Generates, plans and prints one table row.
fn run_one(
    nodes: usize,
    obstacles: usize,
    k: usize,
    preset: Preset,
) -> Result<(), Box<dyn std::error::Error>> {
    let field = 200.0 * (nodes as f64 / 40.0).sqrt();
    let started = Instant::now();
    let model = generate(
        &GenerateParams::new(nodes, obstacles, k)
            .seed(1)
            .field_size(field),
    )?;
    let scenario = Scenario::from_file_model(model)?;
    // The first event of each kind (the agents' sub-paths are planned in parallel).
    let (cluster_start, paths_start, done) = (OnceLock::new(), OnceLock::new(), OnceLock::new());
    let planned = plan_with_progress(
        &scenario,
        &PlanOptions::new(k).seed(1).preset(preset),
        &|progress| {
            let first = match progress {
                Progress::Clustering => &cluster_start,
                Progress::SubPath { .. } => &paths_start,
                Progress::Done => &done,
                // Part of the clustering stage (the improved preset's reference and search).
                Progress::Reference | Progress::Search { .. } => return,
            };
            let _ = first.set(Instant::now());
        },
    );
    let plan = match planned {
        Err(PlanError::TooLarge { work, limit, .. }) => {
            println!(
                "| {nodes} | {obstacles} | {k} | {} | {field:.0} | refused up front (work {work:.1e} > {limit:.0e}) | | | | | | |",
                preset_name(preset)
            );
            return Ok(());
        }
        planned => planned?,
    };
    let total = started.elapsed().as_secs_f64();
    let span = |a: Option<&Instant>, b: Option<&Instant>| match (a, b) {
        (Some(a), Some(b)) => format!("{:.2}", b.duration_since(*a).as_secs_f64()),
        _ => String::new(),
    };
    let bound = lower_bound(&scenario, k)?;
    println!(
        "| {nodes} | {obstacles} | {k} | {} | {field:.0} | {total:.2} | {} | {} | {:.0} | {:.1} | {:.1} | {:.2} |",
        preset_name(preset),
        span(cluster_start.get(), paths_start.get()),
        span(paths_start.get(), done.get()),
        peak_rss_mib(),
        plan.metrics.full_time,
        bound.value,
        bound.ratio(plan.metrics.full_time),
    );
    Ok(())
}

/// `VmHWM` of this process, MiB (0 if unreadable).
fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|status| {
            status
                .lines()
                .find(|line| line.starts_with("VmHWM:"))
                .and_then(|line| line.split_whitespace().nth(1))
                .and_then(|kib| kib.parse::<f64>().ok())
        })
        .map_or(0.0, |kib| kib / 1024.0)
}

fn parse_preset(name: &str) -> Result<Preset, String> {
    match name {
        "paper" => Ok(Preset::Paper),
        "improved" => Ok(Preset::Improved),
        other => Err(format!("unknown preset `{other}` (paper or improved)")),
    }
}

fn preset_name(preset: Preset) -> &'static str {
    match preset {
        Preset::Paper => "paper",
        Preset::Improved => "improved",
    }
}
