//! The cost of validating a large scenario: many sensor nodes, or one obstacle with many
//! vertices (docs/benchmarks.md § Validation).
//!
//! ```text
//! cargo build --release -p datamule --example validation
//! /usr/bin/time -f "%U user %S sys" target/release/examples/validation sensors 40000
//! /usr/bin/time -f "%U user %S sys" target/release/examples/validation vertices 100000
//! ```
//!
//! `sensors N` lays `N` sensor nodes (radius 4-8 m, alternating rotations) on a 20 m grid;
//! `vertices V` adds to 10 sensors one obstacle of `V` points on a circle of radius 50 m. The
//! scenario is written as RON text, then parsed and validated as `datamule validate` does.
//! Prints the text size, the parse and validation wall times and the outcome; measure CPU time
//! around the process (the machine is shared).

use std::fmt::Write as _;
use std::time::Instant;

use datamule::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let count: usize = args.get(1).map_or(Ok(1000), |v| v.parse())?;
    let (sensors, vertices) = match args.first().map(String::as_str) {
        Some("vertices") => (10, count),
        _ => (count, 0),
    };
    let text = scenario_text(sensors, vertices);
    let started = Instant::now();
    let outcome = Scenario::from_str_auto(&text, None, "<validation>");
    let elapsed = started.elapsed();
    println!(
        "sensors {sensors}, obstacle vertices {vertices}, {} bytes: {:.3} s, {}",
        text.len(),
        elapsed.as_secs_f64(),
        match outcome {
            Ok(scenario) => format!("valid ({} hulls)", scenario.hulls().len()),
            Err(error) => format!("invalid: {error}"),
        }
    );
    Ok(())
}

/// A valid scenario: `sensors` nodes on a grid, and (when `vertices > 0`) one round obstacle
/// of that many points beside the grid.
fn scenario_text(sensors: usize, vertices: usize) -> String {
    let columns = (sensors as f64).sqrt().ceil().max(1.0) as usize;
    let spacing = 20.0;
    let side = spacing * (columns as f64 + 2.0) + 200.0;
    let mut text = String::new();
    let _ = write!(
        text,
        "(field: (width: {side:.1}, height: {side:.1}),\n\
         agents: [(id: \"S1\", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],\n\
         end_nodes: [(id: \"E1\", center: (10.0, 30.0), radius: 4.0, rotation: ccw)],\n\
         sensors: [\n"
    );
    for node in 0..sensors {
        let (row, column) = (node / columns, node % columns);
        let x = 30.0 + spacing * column as f64;
        let y = 30.0 + spacing * row as f64;
        let radius = 4.0 + (node % 5) as f64;
        let rotation = if node.is_multiple_of(2) { "cw" } else { "ccw" };
        let _ = writeln!(
            text,
            "  (id: \"N{}\", center: ({x:.1}, {y:.1}), radius: {radius:.1}, rotation: {rotation}),",
            node + 1
        );
    }
    text.push_str("],\nobstacles: [\n");
    if vertices > 0 {
        let centre = (side - 80.0, side - 80.0);
        text.push_str("  (vertices: [");
        for vertex in 0..vertices {
            let angle = std::f64::consts::TAU * vertex as f64 / vertices as f64;
            let _ = write!(
                text,
                "({:.6}, {:.6}),",
                centre.0 + 50.0 * angle.cos(),
                centre.1 + 50.0 * angle.sin()
            );
        }
        text.push_str("]),\n");
    }
    text.push_str("],\n)\n");
    text
}
