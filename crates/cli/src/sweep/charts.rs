//! The paper's Fig. 2 and Fig. 3 from sweep records: the mean over the seeds per `k` with
//! min-max bars, drawn by [`crate::chart::line_chart`] in the palette of every other figure.

use datamule::Preset;

use super::{Spread, SweepRecord, spread};
use crate::chart::{LinePoint, LineSeries, NEUTRAL, line_chart, palette_colour};

/// The paper's Fig. 2: Algorithm 2's estimate and the planned full collection time against
/// `k`, per preset, mean over the seeds with min-max bars, and the lower bound.
pub fn fig2_svg(records: &[SweepRecord]) -> String {
    let mut series = Vec::new();
    for (i, preset) in presets_of(records).into_iter().enumerate() {
        let colour = palette_colour(i);
        series.push(line(
            format!("Alg. 2 estimate ({})", preset_label(preset)),
            colour,
            true,
            &spread(records, preset, |r| r.estimated_time),
        ));
        series.push(line(
            format!("planned t_full ({})", preset_label(preset)),
            colour,
            false,
            &spread(records, preset, |r| r.full_time),
        ));
    }
    if let Some(&first) = presets_of(records).first() {
        series.push(line(
            "lower bound".to_owned(),
            NEUTRAL,
            true,
            &spread(records, first, |r| r.lower_bound),
        ));
    }
    line_chart(
        "Data collection time of Algorithm 2 and Algorithm 3 (Fig. 2)",
        &series,
    )
}

/// The paper's Fig. 3: the full and the top-priority collection time against `k`, per preset,
/// mean over the seeds with min-max bars.
pub fn fig3_svg(records: &[SweepRecord]) -> String {
    let mut series = Vec::new();
    for (i, preset) in presets_of(records).into_iter().enumerate() {
        let colour = palette_colour(i);
        series.push(line(
            format!("full ({})", preset_label(preset)),
            colour,
            false,
            &spread(records, preset, |r| r.full_time),
        ));
        series.push(line(
            format!("top priority ({})", preset_label(preset)),
            colour,
            true,
            &spread(records, preset, |r| r.priority_time),
        ));
    }
    line_chart(
        "Full and high-priority data collection time (Fig. 3)",
        &series,
    )
}

/// A chart line through the means of `points`, with min-max bars where there is more than one run.
fn line(label: String, colour: &'static str, dashed: bool, points: &[Spread]) -> LineSeries {
    LineSeries {
        label,
        colour,
        dashed,
        points: points
            .iter()
            .map(|p| LinePoint {
                k: p.k,
                mean: p.mean,
                min: p.min,
                max: p.max,
                with_range: p.runs > 1,
            })
            .collect(),
    }
}

/// The presets present in `records`, paper first.
pub(crate) fn presets_of(records: &[SweepRecord]) -> Vec<Preset> {
    [Preset::Paper, Preset::Improved]
        .into_iter()
        .filter(|p| records.iter().any(|r| r.preset == *p))
        .collect()
}

pub(crate) fn preset_label(preset: Preset) -> &'static str {
    match preset {
        Preset::Paper => "paper",
        Preset::Improved => "improved",
    }
}
