//! The tables `datamule plan` prints: the paper's Fig. 2 and Fig. 3 numbers and Table 2.

use std::fmt::Write as _;
use std::path::Path;

use datamule::bounds::{lower_bound, model_bound, ratio};
use datamule::format::NeverWorseIn;
use datamule::{PlanFile, Preset, Scenario};

/// The summary printed by `datamule plan`: a times table (per k: Algorithm 2's estimate, the
/// planned full collection time, the top-priority collection time) and the zone histogram
/// (zones down, k across), both aligned, then the files written.
///
/// # Examples
/// ```
/// use datamule_cli::report::times_table;
/// let table = times_table(&[]);
/// assert!(table.lines().next().unwrap().contains("estimate"));
/// ```
pub fn summary_tables(origin: &str, plans: &[PlanFile], out_dir: &Path) -> String {
    let mut text = String::new();
    if let Some(first) = plans.first() {
        let _ = match &first.scenario.name {
            Some(name) => writeln!(text, "Scenario \"{name}\" ({origin})"),
            None => writeln!(text, "Scenario {origin}"),
        };
        // The improved preset's settings, when the scenario sets them.
        let mut settings = String::new();
        if first.preset == Preset::Improved {
            if let Some(effort) = first.scenario.solver.effort {
                let _ = write!(settings, ", effort {effort}");
            }
            if first.scenario.solver.never_worse_in == Some(NeverWorseIn::FullTime) {
                settings.push_str(", never worse in full time only");
            }
        }
        let _ = writeln!(
            text,
            "{} sensor nodes, {} obstacles; preset {}{settings}, seed {}",
            first.scenario.sensors.len(),
            first.scenario.obstacles.len(),
            first.preset,
            first.seed
        );
        text.push('\n');
    }
    text.push_str("Collection times in seconds (paper Fig. 2 and Fig. 3)\n");
    text.push_str(&times_table(plans));
    text.push('\n');
    text.push_str(
        "Visits per transmission zone, counted as the paper's Table 2 (sensor nodes, starts, end uploads)\n",
    );
    text.push_str(&zone_table(plans));
    text.push('\n');
    for plan in plans {
        let separation = match plan.metrics.min_separation {
            Some(distance) => format!(
                "robots at least {distance:.2} m apart, {} m wanted{}",
                plan.scenario.robot.min_separation,
                match plan.jogs() {
                    0 => String::new(),
                    1 => "; 1 jog".to_string(),
                    n => format!("; {n} jogs"),
                }
            ),
            None => "one robot".to_string(),
        };
        let buffers = match &plan.timing {
            Some(timing) => format!(
                "; buffered for start delays up to {} s and speeds off by up to {} %, arrivals within {} s",
                timing.start_delay_tolerance,
                timing.speed_tolerance * 100.0,
                timing.residual
            ),
            None => String::new(),
        };
        let margin = match plan.metrics.timing_margin {
            Some(margin) if margin >= plan.metrics.full_time => {
                "; no start delay leaves a download short".to_string()
            }
            Some(margin) if plan.timing.is_some() => format!(
                "; open loop, without the buffers, a start delay over {margin:.2} s leaves a download short"
            ),
            Some(margin) => format!("; a start delay over {margin:.2} s leaves a download short"),
            None => String::new(),
        };
        let _ = writeln!(
            text,
            "k = {}: {} ({separation}{buffers}{margin})",
            plan.k,
            out_dir.join(format!("plan-k{}.json", plan.k)).display()
        );
    }
    text
}

/// The metrics as CSV, one row per plan:
/// `scenario,preset,seed,k,estimated_time,full_time,priority_time,zone_1,...` (the scenario's
/// name as `plan` names its folder; seconds; zone counts), for plotting the paper's Fig. 2,
/// Fig. 3 and Table 2.
pub fn metrics_csv(scenario: &str, plans: &[PlanFile]) -> String {
    let scenario = crate::escape::csv_field(scenario);
    let zones = plans
        .iter()
        .map(|plan| plan.metrics.zone_counts.len())
        .max()
        .unwrap_or(0);
    let mut text = String::from("scenario,preset,seed,k,estimated_time,full_time,priority_time");
    for zone in 1..=zones {
        let _ = write!(text, ",zone_{zone}");
    }
    text.push('\n');
    for plan in plans {
        let m = &plan.metrics;
        let _ = write!(
            text,
            "{scenario},{},{},{},{},{},{}",
            plan.preset, plan.seed, plan.k, m.estimated_time, m.full_time, m.priority_time
        );
        for zone in 0..zones {
            let _ = write!(text, ",{}", m.zone_counts.get(zone).copied().unwrap_or(0));
        }
        text.push('\n');
    }
    text
}

/// The times table: one row per plan.
pub fn times_table(plans: &[PlanFile]) -> String {
    let headers = [
        "k",
        "Alg. 2 estimate",
        "planned t_full",
        "top-priority time",
    ];
    let rows: Vec<Vec<String>> = plans
        .iter()
        .map(|plan| {
            vec![
                plan.k.to_string(),
                format!("{:.1}", plan.metrics.estimated_time),
                format!("{:.1}", plan.metrics.full_time),
                format!("{:.1}", plan.metrics.priority_time),
            ]
        })
        .collect();
    aligned(&headers.map(String::from), &rows)
}

/// The zone histogram as the paper's Table 2 counts it: one row per zone with the sensor
/// visits, the `k` start visits and the `k` end-node uploads together (so the total is
/// `n + 2k`), one column per plan; then the rows `sensors` (the sensor visits alone), `start`
/// and `end` (the start visits and uploads, whatever their zone), and `total`. Plans written
/// before issue 12 have no start and end counts, so their zone rows hold the sensor visits only.
pub fn zone_table(plans: &[PlanFile]) -> String {
    let mut headers = vec!["zone".to_string()];
    headers.extend(plans.iter().map(|plan| format!("k={}", plan.k)));
    let zones = plans
        .iter()
        .map(|plan| plan.metrics.zone_counts.len())
        .max()
        .unwrap_or(0);
    let at = |counts: &[u32], zone: usize| counts.get(zone).copied().unwrap_or(0);
    let all = |plan: &PlanFile, zone: usize| {
        let m = &plan.metrics;
        at(&m.zone_counts, zone) + at(&m.start_zone_counts, zone) + at(&m.end_zone_counts, zone)
    };
    let mut rows: Vec<Vec<String>> = (0..zones)
        .map(|zone| {
            let mut row = vec![(zone + 1).to_string()];
            row.extend(plans.iter().map(|plan| all(plan, zone).to_string()));
            row
        })
        .collect();
    let summary: [(&str, PlanCount); 4] = [
        ("sensors", |plan| plan.metrics.zone_counts.iter().sum()),
        ("start", |plan| plan.metrics.start_zone_counts.iter().sum()),
        ("end", |plan| plan.metrics.end_zone_counts.iter().sum()),
        ("total", |plan| {
            let m = &plan.metrics;
            m.zone_counts
                .iter()
                .chain(&m.start_zone_counts)
                .chain(&m.end_zone_counts)
                .sum()
        }),
    ];
    for (name, value) in summary {
        let mut row = vec![name.to_string()];
        row.extend(plans.iter().map(|plan| value(plan).to_string()));
        rows.push(row);
    }
    aligned(&headers, &rows)
}

/// A number read off a plan, for a summary row.
type PlanCount = fn(&PlanFile) -> u32;

/// Right-aligned columns separated by two spaces, with a rule under the header.
fn aligned(headers: &[String], rows: &[Vec<String>]) -> String {
    let widths: Vec<usize> = (0..headers.len())
        .map(|column| {
            rows.iter()
                .filter_map(|row| row.get(column))
                .chain(std::iter::once(&headers[column]))
                .map(|cell| cell.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |cells: &[String]| {
        let mut text = String::new();
        for (column, width) in widths.iter().enumerate() {
            let cell = cells.get(column).map_or("", String::as_str);
            if column > 0 {
                text.push_str("  ");
            }
            let _ = write!(text, "{cell:>width$}");
        }
        text.push('\n');
        text
    };
    let mut text = line(headers);
    let rule_length = widths.iter().sum::<usize>() + 2 * widths.len().saturating_sub(1);
    text.push_str(&"-".repeat(rule_length));
    text.push('\n');
    for row in rows {
        text.push_str(&line(row));
    }
    text
}

/// The table `datamule plan` prints after the paper's tables: per plan, the full collection
/// time, the lower bound and their ratio, the top-priority time against its bound, then the
/// assignment bound and the model bound ([`model_bound`], valid for plans made of the model's
/// legs and stays) with their ratios.
pub fn bound_table(scenario: &Scenario, plans: &[PlanFile]) -> String {
    use std::fmt::Write as _;
    let mut text = String::from(
        "Lower bound on the full collection time (docs/lower-bound.md; the model bound holds for \
         plans made of the model's legs and stays)\n\
         k  planned t_full  lower bound  ratio  top-priority  its bound  assignment  ratio  \
         model bound  ratio\n\
         ----------------------------------------------------------------------------------\
         -------------------------\n",
    );
    let large = scenario.sensors().len() > TABLE_MODEL_BOUND_MAX_SENSORS;
    for plan in plans {
        let Ok(bound) = lower_bound(scenario, plan.k) else {
            continue;
        };
        let m = &plan.metrics;
        let model = if large {
            format!("{:>12} {:>6}", "-", "-")
        } else {
            let model = model_bound(scenario, plan.k).map_or(bound.assignment, |model| model.value);
            format!("{model:>12.1} {:>6.2}", ratio(m.full_time, model))
        };
        let _ = writeln!(
            text,
            "{:<2} {:>15.1} {:>12.1} {:>6.2} {:>13.1} {:>10.1} {:>11.1} {:>6.2} {model}",
            plan.k,
            m.full_time,
            bound.value,
            bound.ratio(m.full_time),
            m.priority_time,
            bound.parts.priority,
            bound.assignment,
            ratio(m.full_time, bound.assignment),
        );
    }
    if large {
        let _ = writeln!(
            text,
            "(model bound left out above {TABLE_MODEL_BOUND_MAX_SENSORS} sensor nodes: it \
             enumerates every leg of every pair of circles; datamule::bounds::model::model_bound \
             computes it)"
        );
    }
    text
}

/// Above this many sensor nodes [`bound_table`] leaves the model bound out: its leg table has
/// `n²` legs (about 1 s on the 40-node paper field, 137 s on 250 nodes with 25 obstacles).
pub const TABLE_MODEL_BOUND_MAX_SENSORS: usize = 100;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_right_aligned_to_the_widest_cell() {
        let headers = vec!["k".to_string(), "time".to_string()];
        let rows = vec![
            vec!["2".to_string(), "1234.5".to_string()],
            vec!["10".to_string(), "7.0".to_string()],
        ];
        let text = aligned(&headers, &rows);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], " k    time");
        assert_eq!(lines[1], "----------");
        assert_eq!(lines[2], " 2  1234.5");
        assert_eq!(lines[3], "10     7.0");
    }

    #[test]
    fn bound_table_prints_each_plan_against_its_bound() {
        let mut model = datamule::generate::generate(
            &datamule::generate::GenerateParams::new(5, 1, 2)
                .seed(7)
                .field_size(120.0),
        )
        .expect("generated");
        model.solver.cluster.cycles = Some(40);
        model.solver.dynamic.cycles = Some(8);
        let scenario = Scenario::from_file_model(model).expect("valid");
        let plans: Vec<_> = (1..=2)
            .map(|k| {
                datamule::plan(&scenario, &datamule::PlanOptions::new(k).seed(7)).expect("plans")
            })
            .collect();
        let table = bound_table(&scenario, &plans);
        let rows: Vec<&str> = table.lines().skip(3).collect();
        assert_eq!(rows.len(), 2);
        for (row, plan) in rows.iter().zip(&plans) {
            let fields: Vec<f64> = row
                .split_whitespace()
                .map(|f| f.parse().expect("numbers"))
                .collect();
            let bound = lower_bound(&scenario, plan.k).expect("bound");
            assert_eq!(fields[0], plan.k as f64);
            assert!((fields[1] - plan.metrics.full_time).abs() < 0.051);
            assert!((fields[2] - bound.value).abs() < 0.051);
            assert!((fields[3] - plan.metrics.full_time / bound.value).abs() < 0.0051);
            assert!(fields[3] >= 1.0);
            // The assignment bound and the model bound, each with its ratio.
            let model = model_bound(&scenario, plan.k).expect("bound");
            assert!((fields[6] - bound.assignment).abs() < 0.051);
            assert!((fields[7] - plan.metrics.full_time / bound.assignment).abs() < 0.0051);
            assert!((fields[8] - model.value).abs() < 0.051);
            assert!((fields[9] - plan.metrics.full_time / model.value).abs() < 0.0051);
            assert!(fields[7] >= 1.0 && fields[9] >= 1.0 && fields[9] <= fields[7]);
        }
    }
}
