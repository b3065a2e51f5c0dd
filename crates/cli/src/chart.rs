//! The small SVG writer behind every chart: one palette, one layout (title, y grid with ticks,
//! k categories on x, a legend column on the right) and one way of drawing bars, lines, markers
//! and min-max bars. `times.svg` ([`times_chart`](crate::chart::times_chart)) and the sweep's `fig2.svg` / `fig3.svg` use it;
//! the plan figure takes its agent colours from [`PALETTE`](crate::chart::PALETTE).

use std::fmt::Write as _;

use datamule::PlanFile;

/// The colours of agents and chart series, in order (repeated for more).
pub const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#e6a800", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// The colour of estimates and bounds (what is not a planned result).
pub const NEUTRAL: &str = "#7f7f7f";

/// Width and height of every chart, pixels.
pub const CHART_SIZE: (f64, f64) = (760.0, 420.0);

/// Space around the plot area: left (tick labels), right (legend), top (title), bottom (k labels).
const LEFT: f64 = 64.0;
const RIGHT: f64 = 220.0;
const TOP: f64 = 44.0;
const BOTTOM: f64 = 52.0;
/// Number of y grid intervals.
const Y_TICKS: u32 = 5;
/// Dash pattern of dashed series.
const DASH: &str = "6 4";

/// The colour of series or agent `index` (0-based).
pub fn palette_colour(index: usize) -> &'static str {
    PALETTE[index % PALETTE.len()]
}

pub use crate::escape::xml_escape;

/// 1, 2 or 5 times a power of ten, the largest not above `length` (at least 1e-3).
pub fn nice_length(length: f64) -> f64 {
    let length = length.max(1e-3);
    let power = 10f64.powf(length.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&candidate| candidate <= length)
        .unwrap_or(power)
}

/// One point of a [`LineSeries`]: the mean over the runs at one k and their range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinePoint {
    /// Agents (the category on x).
    pub k: usize,
    /// Where the line passes.
    pub mean: f64,
    /// Bottom of the min-max bar.
    pub min: f64,
    /// Top of the min-max bar.
    pub max: f64,
    /// Whether to draw the min-max bar (more than one run).
    pub with_range: bool,
}

/// One line of [`line_chart`].
#[derive(Debug, Clone, PartialEq)]
pub struct LineSeries {
    /// Legend text.
    pub label: String,
    /// Stroke and marker colour.
    pub colour: &'static str,
    /// Dashed (estimates, bounds) or solid (planned results).
    pub dashed: bool,
    /// The points, any order of k.
    pub points: Vec<LinePoint>,
}

/// A line chart of time against the number of agents: one line per series through the means,
/// a marker at each, and min-max bars where a point has a range.
pub fn line_chart(title: &str, series: &[LineSeries]) -> String {
    let mut ks: Vec<usize> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.k))
        .collect();
    ks.sort_unstable();
    ks.dedup();
    let mut chart = Chart::new(title);
    if ks.is_empty() {
        return chart.empty("no runs");
    }
    let max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.max.max(p.mean)))
        .fold(0.0, f64::max);
    chart.axes(max, &ks);
    for s in series {
        let mut points = s.points.clone();
        points.sort_by_key(|p| p.k);
        let positions: Vec<(f64, f64)> = points
            .iter()
            .map(|p| {
                let index = ks.binary_search(&p.k).unwrap_or(0);
                (chart.category_x(index, ks.len()), chart.y_of(p.mean))
            })
            .collect();
        let coordinates: Vec<String> = positions
            .iter()
            .map(|(x, y)| format!("{x:.1},{y:.1}"))
            .collect();
        let dash = if s.dashed {
            format!(r#" stroke-dasharray="{DASH}""#)
        } else {
            String::new()
        };
        let _ = writeln!(
            chart.svg,
            r#"<polyline class="series" points="{}" fill="none" stroke="{}" stroke-width="2"{dash}><title>{}</title></polyline>"#,
            coordinates.join(" "),
            s.colour,
            xml_escape(&s.label)
        );
        for (p, &(x, y)) in points.iter().zip(&positions) {
            if p.with_range {
                let (top, bottom) = (chart.y_of(p.max), chart.y_of(p.min));
                let _ = writeln!(
                    chart.svg,
                    r#"<path class="range" d="M {:.1} {top:.1} H {:.1} M {x:.1} {top:.1} V {bottom:.1} M {:.1} {bottom:.1} H {:.1}" stroke="{}" stroke-width="1" fill="none"/>"#,
                    x - 4.0,
                    x + 4.0,
                    x - 4.0,
                    x + 4.0,
                    s.colour
                );
            }
            let _ = writeln!(
                chart.svg,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="3" fill="{}"><title>k = {}: {} {:.1} s (min {:.1}, max {:.1})</title></circle>"#,
                s.colour,
                p.k,
                xml_escape(&s.label),
                p.mean,
                p.min,
                p.max
            );
        }
    }
    let entries: Vec<(Swatch, &str, &str)> = series
        .iter()
        .map(|s| {
            let swatch = if s.dashed {
                Swatch::Dashed
            } else {
                Swatch::Solid
            };
            (swatch, s.colour, s.label.as_str())
        })
        .collect();
    chart.legend(&entries);
    chart.finish()
}

/// One series of [`times_chart`]: label, colour and the value it takes from a plan.
type BarSeries = (&'static str, &'static str, fn(&PlanFile) -> f64);

/// A bar chart of the collection times per number of agents: the paper's Fig. 2 (Algorithm 2's
/// estimate against the planned full time) and Fig. 3 (full against top-priority time), as
/// grouped bars `estimate`, `full`, `top priority` for each `k`.
///
/// # Examples
/// ```
/// let svg = datamule_cli::chart::times_chart(&[]);
/// assert!(svg.starts_with("<svg") && svg.contains("no plans"));
/// ```
pub fn times_chart(plans: &[PlanFile]) -> String {
    let series: [BarSeries; 3] = [
        ("Alg. 2 estimate", NEUTRAL, |p| p.metrics.estimated_time),
        ("planned t_full", PALETTE[0], |p| p.metrics.full_time),
        ("top-priority time", PALETTE[1], |p| p.metrics.priority_time),
    ];
    let mut chart = Chart::new("Collection time per number of agents (Fig. 2, Fig. 3)");
    if plans.is_empty() {
        return chart.empty("no plans");
    }
    let max = plans
        .iter()
        .flat_map(|p| series.iter().map(move |(_, _, value)| value(p)))
        .fold(0.0, f64::max);
    let ks: Vec<usize> = plans.iter().map(|p| p.k).collect();
    chart.axes(max, &ks);
    let group = chart.plot_width() / plans.len() as f64;
    let bar = group * 0.8 / series.len() as f64;
    for (index, plan) in plans.iter().enumerate() {
        let x0 = chart.category_x(index, plans.len()) - group * 0.4;
        for (s, (label, colour, value)) in series.iter().enumerate() {
            let v = value(plan);
            let (y, base) = (chart.y_of(v), chart.y_of(0.0));
            let _ = writeln!(
                chart.svg,
                r#"<rect class="bar" x="{:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{colour}"><title>k = {}: {label} {v:.1} s</title></rect>"#,
                x0 + bar * s as f64,
                bar * 0.95,
                base - y,
                plan.k
            );
        }
    }
    let entries: Vec<(Swatch, &str, &str)> = series
        .iter()
        .map(|(label, colour, _)| (Swatch::Bar, *colour, *label))
        .collect();
    chart.legend(&entries);
    chart.finish()
}

/// How a legend entry shows its series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Swatch {
    Bar,
    Solid,
    Dashed,
}

/// An SVG being written: the layout and the text so far.
struct Chart {
    svg: String,
    top_value: f64,
}

impl Chart {
    /// Opens the SVG and writes the title.
    fn new(title: &str) -> Chart {
        let (width, height) = CHART_SIZE;
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(
            svg,
            r##"<rect width="{width}" height="{height}" fill="#fff"/>"##
        );
        let _ = writeln!(
            svg,
            r#"<text x="{LEFT}" y="24" font-size="14" font-weight="bold">{}</text>"#,
            xml_escape(title)
        );
        Chart {
            svg,
            top_value: 1.0,
        }
    }

    fn plot_width(&self) -> f64 {
        CHART_SIZE.0 - LEFT - RIGHT
    }

    fn plot_height(&self) -> f64 {
        CHART_SIZE.1 - TOP - BOTTOM
    }

    /// The pixel row of `value` seconds.
    fn y_of(&self, value: f64) -> f64 {
        TOP + self.plot_height() * (1.0 - value / self.top_value)
    }

    /// The pixel column of the centre of category `index` of `count`.
    fn category_x(&self, index: usize, count: usize) -> f64 {
        let group = self.plot_width() / count.max(1) as f64;
        LEFT + group * (index as f64 + 0.5)
    }

    /// The y grid up to a round value above `max` seconds, its labels, the axis titles, the
    /// `k = …` category labels and the base line.
    fn axes(&mut self, max: f64, ks: &[usize]) {
        let step = nice_length(max / f64::from(Y_TICKS));
        self.top_value = step * (max / step).ceil().max(1.0);
        let intervals = (self.top_value / step).round() as u32;
        let right = LEFT + self.plot_width();
        let decimals = if step >= 1.0 {
            0
        } else {
            (-step.log10().floor()) as usize
        };
        for tick in 0..=intervals {
            let value = step * f64::from(tick);
            let y = self.y_of(value);
            let _ = writeln!(
                self.svg,
                r##"<line x1="{LEFT}" y1="{y:.1}" x2="{right:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{value:.decimals$}</text>"##,
                LEFT - 6.0,
                y + 4.0
            );
        }
        let middle = TOP + self.plot_height() / 2.0;
        let _ = writeln!(
            self.svg,
            r#"<text x="16" y="{middle:.1}" transform="rotate(-90 16 {middle:.1})" text-anchor="middle">time [s]</text>"#
        );
        let base = self.y_of(0.0);
        for (index, k) in ks.iter().enumerate() {
            let _ = writeln!(
                self.svg,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">k = {k}</text>"#,
                self.category_x(index, ks.len()),
                base + 18.0
            );
        }
        let _ = writeln!(
            self.svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">number of agents</text>"#,
            LEFT + self.plot_width() / 2.0,
            base + 40.0
        );
        let _ = writeln!(
            self.svg,
            r##"<line x1="{LEFT}" y1="{base:.1}" x2="{right:.1}" y2="{base:.1}" stroke="#000"/>"##
        );
    }

    /// The legend column right of the plot.
    fn legend(&mut self, entries: &[(Swatch, &str, &str)]) {
        let x = LEFT + self.plot_width() + 16.0;
        for (index, (swatch, colour, label)) in entries.iter().enumerate() {
            let y = TOP + 10.0 + 20.0 * index as f64;
            match swatch {
                Swatch::Bar => {
                    let _ = write!(
                        self.svg,
                        r#"<rect x="{:.1}" y="{:.1}" width="24" height="12" fill="{colour}"/>"#,
                        x,
                        y - 10.0
                    );
                }
                Swatch::Solid | Swatch::Dashed => {
                    let dash = if *swatch == Swatch::Dashed {
                        format!(r#" stroke-dasharray="{DASH}""#)
                    } else {
                        String::new()
                    };
                    let _ = write!(
                        self.svg,
                        r#"<line x1="{x:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="2"{dash}/><circle cx="{:.1}" cy="{:.1}" r="3" fill="{colour}"/>"#,
                        y - 4.0,
                        x + 24.0,
                        y - 4.0,
                        x + 12.0,
                        y - 4.0
                    );
                }
            }
            let _ = writeln!(
                self.svg,
                r#"<text x="{:.1}" y="{y:.1}">{}</text>"#,
                x + 30.0,
                xml_escape(label)
            );
        }
    }

    /// A chart without data: the title and `message`.
    fn empty(mut self, message: &str) -> String {
        let _ = writeln!(
            self.svg,
            r#"<text x="{LEFT}" y="{:.1}">{message}</text>"#,
            CHART_SIZE.1 / 2.0
        );
        self.finish()
    }

    fn finish(mut self) -> String {
        self.svg.push_str("</svg>\n");
        self.svg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(k: usize, mean: f64, with_range: bool) -> LinePoint {
        LinePoint {
            k,
            mean,
            min: mean - 1.0,
            max: mean + 1.0,
            with_range,
        }
    }

    #[test]
    fn nice_lengths_are_one_two_five() {
        assert_eq!(nice_length(40.0), 20.0);
        assert_eq!(nice_length(12.0), 10.0);
        assert_eq!(nice_length(7.0), 5.0);
    }

    #[test]
    fn line_chart_draws_a_line_per_series_and_ranges_only_where_asked() {
        let series = [
            LineSeries {
                label: "a & b".into(),
                colour: PALETTE[0],
                dashed: false,
                points: vec![point(3, 50.0, true), point(2, 80.0, true)],
            },
            LineSeries {
                label: "bound".into(),
                colour: NEUTRAL,
                dashed: true,
                points: vec![point(2, 40.0, false), point(3, 30.0, false)],
            },
        ];
        let svg = line_chart("t", &series);
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert_eq!(svg.matches("class=\"range\"").count(), 2);
        assert_eq!(
            svg.matches("stroke-dasharray").count(),
            2,
            "line and legend"
        );
        assert!(svg.contains("a &amp; b") && !svg.contains("a & b"));
        assert!(svg.contains(">k = 2<") && svg.contains(">k = 3<"));
        // The top grid line is a round value above the largest max (81 s).
        assert!(svg.contains(">90</text>") && !svg.contains(">100</text>"));
        assert!(svg.ends_with("</svg>\n"));
    }

    #[test]
    fn empty_charts_say_so() {
        assert!(line_chart("t", &[]).contains("no runs"));
        assert!(times_chart(&[]).contains("no plans"));
    }
}
