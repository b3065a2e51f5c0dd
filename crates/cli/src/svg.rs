//! SVG figures of a plan in the style of the paper's Fig. 4: obstacles and their safety hulls,
//! node circles with rotation marks and ids, top-priority nodes highlighted, each agent's path in
//! its own colour (lines and true SVG arcs), start and end markers, a legend and a scale bar.
//!
//! World coordinates are metres with `y` up; the SVG's `y` points down, so `y` is flipped
//! ([`Frame`](crate::svg::Frame)). The flip keeps what is seen: a counter-clockwise arc in the world is
//! counter-clockwise on screen, which is SVG sweep flag 0 (SVG's flag 1 is clockwise on screen).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};
use std::fmt::Write as _;

use datamule_geometry::{Arc, SafetyHull, Segment};
use glam::DVec2;

use datamule::PlanFile;
use datamule::Scenario;

/// Width of the drawing area (the field), pixels.
pub const DRAWING_SIZE: f64 = 800.0;
/// Margin around the field, pixels.
pub const MARGIN: f64 = 30.0;
/// Width of the legend column right of the field, pixels.
pub const LEGEND_WIDTH: f64 = 280.0;
/// Arcs with `|sweep|` within this of a full turn (radians) count as full loops.
pub const FULL_TURN_TOLERANCE: f64 = 1e-9;

/// The agents' colours, in order (repeated for more agents).
pub const AGENT_COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#e6a800", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// Maps world metres (y up) to SVG pixels (y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Pixels per metre.
    pub scale: f64,
    /// Field height, metres.
    pub height: f64,
    /// Margin, pixels.
    pub margin: f64,
}

impl Frame {
    /// The frame of a `width × height` metre field drawn [`DRAWING_SIZE`] pixels on its longer
    /// side.
    pub fn for_field(width: f64, height: f64) -> Frame {
        Frame {
            scale: DRAWING_SIZE / width.max(height),
            height,
            margin: MARGIN,
        }
    }

    /// The pixel position of world point `p`.
    pub fn point(&self, p: DVec2) -> DVec2 {
        DVec2::new(
            self.margin + p.x * self.scale,
            self.margin + (self.height - p.y) * self.scale,
        )
    }

    /// A length in pixels.
    pub fn length(&self, metres: f64) -> f64 {
        metres * self.scale
    }
}

/// The SVG document of `plan` on `scenario`.
///
/// # Examples
/// ```
/// let scenario = datamule::Scenario::from_ron_str(r#"(
///     field: (width: 60.0, height: 40.0),
///     agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
///     end_nodes: [(id: "E1", center: (50.0, 10.0), radius: 4.0, rotation: ccw)],
///     sensors: [(id: "N1", center: (30.0, 28.0), radius: 5.0, rotation: cw)],
/// )"#)?;
/// let plan = datamule::plan(&scenario, &datamule::PlanOptions::new(1))?;
/// let svg = datamule::svg::plan_svg(&scenario, &plan);
/// assert!(svg.starts_with("<svg") && svg.contains(">N1<") && svg.contains(" A "));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan_svg(scenario: &Scenario, plan: &PlanFile) -> String {
    let mut svg = String::new();
    let field = scenario.field();
    let frame = Frame::for_field(field.width, field.height);
    let (width, height) = canvas_size(&frame, field.width, field.height);
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif">"#
    );
    let title = match &plan.scenario.name {
        Some(name) => format!("{name}: k = {}", plan.k),
        None => format!("k = {}", plan.k),
    };
    let _ = writeln!(svg, "<title>{}</title>", xml_escape(&title));
    svg.push_str(&field_layer(scenario, &frame));
    svg.push_str(&paths_layer(plan, &frame));
    svg.push_str(&legend(scenario, plan, &frame, field.width));
    svg.push_str("</svg>\n");
    svg
}

/// The pixel size of the whole picture (field, margins and legend).
pub fn canvas_size(frame: &Frame, width: f64, height: f64) -> (f64, f64) {
    (
        frame.length(width) + 2.0 * frame.margin + LEGEND_WIDTH,
        frame.length(height) + 2.0 * frame.margin,
    )
}

/// The static background: field, hulls, obstacles, node circles with marks and ids.
pub fn field_layer(scenario: &Scenario, frame: &Frame) -> String {
    let mut svg = String::new();
    let field = scenario.field();
    let top_left = frame.point(DVec2::new(0.0, field.height));
    let _ = writeln!(
        svg,
        r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#fbfbf8" stroke="#444" stroke-width="1"/>"##,
        top_left.x,
        top_left.y,
        frame.length(field.width),
        frame.length(field.height)
    );
    svg.push_str("<g id=\"hulls\">\n");
    for hull in scenario.hulls() {
        let _ = writeln!(
            svg,
            r##"<path class="hull" d="{}" fill="#e8e8e8" stroke="#999" stroke-width="1" stroke-dasharray="4 3"/>"##,
            hull_path(hull, frame)
        );
    }
    svg.push_str("</g>\n<g id=\"obstacles\">\n");
    for (index, obstacle) in scenario.obstacles().iter().enumerate() {
        let points = convex_hull(&obstacle.vertices);
        let mut d = String::new();
        for (i, p) in points.iter().enumerate() {
            let q = frame.point(*p);
            let _ = write!(
                d,
                "{}{:.2} {:.2} ",
                if i == 0 { "M " } else { "L " },
                q.x,
                q.y
            );
        }
        d.push('Z');
        let centroid = points.iter().copied().sum::<DVec2>() / points.len().max(1) as f64;
        let label = frame.point(centroid);
        let _ = writeln!(
            svg,
            r##"<path class="obstacle" d="{d}" fill="#6b6b6b" stroke="#333" stroke-width="1"/><text x="{:.2}" y="{:.2}" font-size="9" fill="#fff" text-anchor="middle" dominant-baseline="middle">o{}</text>"##,
            label.x,
            label.y,
            index + 1
        );
    }
    svg.push_str("</g>\n<g id=\"nodes\">\n");
    let top = scenario.top_priority();
    for sensor in scenario.sensors() {
        let circle = sensor.motion.circle();
        let highlighted = Some(sensor.priority) == top;
        let (stroke, width) = if highlighted {
            ("#c2185b", 2.0)
        } else {
            ("#555", 1.0)
        };
        svg.push_str(&node_circle(
            &sensor.id,
            circle.center,
            circle.radius,
            circle.rotation.sign(),
            sensor.motion.initial_angle(),
            stroke,
            width,
            frame,
        ));
    }
    for end in scenario.end_nodes() {
        let circle = end.motion.circle();
        svg.push_str(&node_circle(
            &end.id,
            circle.center,
            circle.radius,
            circle.rotation.sign(),
            end.motion.initial_angle(),
            "#000",
            2.0,
            frame,
        ));
    }
    for start in scenario.starts() {
        let circle = &start.circle;
        svg.push_str(&node_circle(
            &start.id,
            circle.center,
            circle.radius,
            circle.rotation.sign(),
            start.start_angle,
            "#777",
            1.0,
            frame,
        ));
    }
    svg.push_str("</g>\n");
    svg
}

/// The SVG path data (`d`) of a sequence of segments starting with a move to the first point.
pub fn segments_path_data(segments: &[Segment], frame: &Frame) -> String {
    let mut d = String::new();
    let mut last: Option<DVec2> = None;
    for segment in segments {
        let start = segment.start_pose().position;
        let needs_move = last.is_none_or(|p| p.distance(start) > 1e-6);
        if needs_move {
            let p = frame.point(start);
            let _ = write!(d, "M {:.2} {:.2} ", p.x, p.y);
        }
        match segment {
            Segment::Line(line) => {
                let p = frame.point(line.to);
                let _ = write!(d, "L {:.2} {:.2} ", p.x, p.y);
            }
            Segment::Arc(arc) => d.push_str(&arc_commands(arc, frame)),
        }
        last = Some(segment.end_pose().position);
    }
    d.trim_end().to_string()
}

/// SVG `A` commands for an arc from its start point (the current point). An arc of more than a
/// full turn is drawn as its full loops (two half-circle commands each, since one `A` cannot draw
/// a full circle) plus the remainder with the right large-arc flag.
pub fn arc_commands(arc: &Arc, frame: &Frame) -> String {
    let mut d = String::new();
    let radius = frame.length(arc.radius);
    // World counter-clockwise stays counter-clockwise on screen, which is SVG sweep flag 0.
    let sweep_flag = u8::from(arc.sweep < 0.0);
    let magnitude = arc.sweep.abs();
    let sign = arc.sweep.signum();
    let mut full_loops = (magnitude / TAU).floor();
    let mut remainder = magnitude - full_loops * TAU;
    if remainder > TAU - FULL_TURN_TOLERANCE {
        full_loops += 1.0;
        remainder = 0.0;
    }
    let mut angle = arc.start_angle;
    let command = |angle_to: f64, large: u8, d: &mut String| {
        let p = frame.point(arc.center + arc.radius * DVec2::from_angle(angle_to));
        let _ = write!(
            d,
            "A {radius:.2} {radius:.2} 0 {large} {sweep_flag} {:.2} {:.2} ",
            p.x, p.y
        );
    };
    for _ in 0..full_loops as u64 {
        command(angle + sign * PI, 0, &mut d);
        command(angle + sign * TAU, 0, &mut d);
        angle += sign * TAU;
    }
    if remainder > 0.0 {
        command(angle + sign * remainder, u8::from(remainder > PI), &mut d);
    }
    d
}

/// The SVG path data of a safety hull: straight edges offset by the corner radius, joined by
/// corner arcs.
pub fn hull_path(hull: &SafetyHull, frame: &Frame) -> String {
    let corners = &hull.corners;
    let radius = hull.corner_radius;
    let r = frame.length(radius);
    let mut d = String::new();
    if corners.len() == 1 {
        let left = frame.point(corners[0] - DVec2::new(radius, 0.0));
        let right = frame.point(corners[0] + DVec2::new(radius, 0.0));
        let _ = write!(
            d,
            "M {:.2} {:.2} A {r:.2} {r:.2} 0 0 1 {:.2} {:.2} A {r:.2} {r:.2} 0 0 1 {:.2} {:.2} Z",
            left.x, left.y, right.x, right.y, left.x, left.y
        );
        return d;
    }
    let n = corners.len();
    // Outward normal of the edge from corner i to corner i + 1 (corners are counter-clockwise).
    let normal = |i: usize| {
        let edge = corners[(i + 1) % n] - corners[i];
        DVec2::new(edge.y, -edge.x).normalize_or_zero()
    };
    for i in 0..n {
        let from = frame.point(corners[i] + radius * normal(i));
        let to = frame.point(corners[(i + 1) % n] + radius * normal(i));
        if i == 0 {
            let _ = write!(d, "M {:.2} {:.2} ", from.x, from.y);
        }
        let _ = write!(d, "L {:.2} {:.2} ", to.x, to.y);
        let next = frame.point(corners[(i + 1) % n] + radius * normal((i + 1) % n));
        // The corner arc turns counter-clockwise in the world (sweep flag 0 on screen).
        let _ = write!(d, "A {r:.2} {r:.2} 0 0 0 {:.2} {:.2} ", next.x, next.y);
    }
    d.push('Z');
    d
}

fn paths_layer(plan: &PlanFile, frame: &Frame) -> String {
    let mut svg = String::from("<g id=\"paths\">\n");
    for agent in &plan.agents {
        let colour = agent_colour(agent.agent);
        let segments: Vec<Segment> = agent
            .segments
            .iter()
            .map(datamule::record::record_segment)
            .collect();
        let d = segments_path_data(&segments, frame);
        let _ = writeln!(
            svg,
            r#"<path class="agent-path" data-agent="{}" d="{d}" fill="none" stroke="{colour}" stroke-width="2" stroke-linejoin="round" opacity="0.9"/>"#,
            agent.agent + 1
        );
        if let (Some(first), Some(last)) = (segments.first(), segments.last()) {
            let start = frame.point(first.start_pose().position);
            let end = frame.point(last.end_pose().position);
            let _ = writeln!(
                svg,
                r##"<circle class="start-marker" cx="{:.2}" cy="{:.2}" r="5" fill="{colour}" stroke="#000"/>"##,
                start.x, start.y
            );
            let _ = writeln!(
                svg,
                r##"<rect class="end-marker" x="{:.2}" y="{:.2}" width="9" height="9" fill="{colour}" stroke="#000"/>"##,
                end.x - 4.5,
                end.y - 4.5
            );
        }
    }
    svg.push_str("</g>\n");
    svg
}

fn legend(scenario: &Scenario, plan: &PlanFile, frame: &Frame, field_width: f64) -> String {
    let mut svg = String::from("<g id=\"legend\" font-size=\"12\">\n");
    let x = frame.margin * 2.0 + frame.length(field_width);
    let mut y = frame.margin + 12.0;
    let _ = writeln!(
        svg,
        r#"<text x="{x:.1}" y="{y:.1}" font-size="14" font-weight="bold">k = {} {}</text>"#,
        plan.k,
        if plan.k == 1 { "agent" } else { "agents" }
    );
    y += 20.0;
    if let Some(name) = &plan.scenario.name {
        let _ = writeln!(
            svg,
            r#"<text x="{x:.1}" y="{y:.1}" font-style="italic">{}</text>"#,
            xml_escape(name)
        );
        y += 18.0;
    }
    let lines = [
        format!("full collection time: {:.1} s", plan.metrics.full_time),
        format!(
            "top-priority (P = {}) read by: {:.1} s",
            plan.metrics.top_priority, plan.metrics.priority_time
        ),
        format!("Algorithm 2 estimate: {:.1} s", plan.metrics.estimated_time),
    ];
    for line in lines {
        let _ = writeln!(svg, r#"<text x="{x:.1}" y="{y:.1}">{line}</text>"#);
        y += 16.0;
    }
    y += 8.0;
    for agent in &plan.agents {
        let colour = agent_colour(agent.agent);
        let _ = writeln!(
            svg,
            r#"<line x1="{x:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="3"/><text x="{:.1}" y="{y:.1}">agent {} ({} → {}): {} node{}, {:.1} s</text>"#,
            y - 4.0,
            x + 22.0,
            y - 4.0,
            x + 28.0,
            agent.agent + 1,
            xml_escape(&agent.start),
            xml_escape(&agent.end),
            agent.sequence.len(),
            if agent.sequence.len() == 1 { "" } else { "s" },
            agent.t_full
        );
        y += 16.0;
    }
    y += 8.0;
    let entries: [(&str, &str); 5] = [
        (
            r##"<circle cx="{cx}" cy="{cy}" r="6" fill="none" stroke="#c2185b" stroke-width="2"/>"##,
            "top-priority sensor node",
        ),
        (
            r##"<circle cx="{cx}" cy="{cy}" r="6" fill="none" stroke="#555"/>"##,
            "sensor node (arrow: rotation)",
        ),
        (
            r##"<rect x="{x0}" y="{y0}" width="12" height="10" fill="#6b6b6b"/>"##,
            "obstacle",
        ),
        (
            r##"<rect x="{x0}" y="{y0}" width="12" height="10" fill="#e8e8e8" stroke="#999" stroke-dasharray="3 2"/>"##,
            "safety hull",
        ),
        (
            r##"<circle cx="{cx}" cy="{cy}" r="4" fill="#fff" stroke="#000"/>"##,
            "start (circle) / end (square) of a path",
        ),
    ];
    for (shape, label) in entries {
        let shape = shape
            .replace("{cx}", &format!("{:.1}", x + 11.0))
            .replace("{cy}", &format!("{:.1}", y - 4.0))
            .replace("{x0}", &format!("{:.1}", x + 5.0))
            .replace("{y0}", &format!("{:.1}", y - 9.0));
        let _ = writeln!(
            svg,
            r#"{shape}<text x="{:.1}" y="{y:.1}">{label}</text>"#,
            x + 28.0
        );
        y += 18.0;
    }
    // Scale bar: a round length near a fifth of the field.
    let bar = nice_length(field_width / 5.0);
    y += 10.0;
    let bar_px = frame.length(bar);
    let _ = writeln!(
        svg,
        r##"<g class="scale"><line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#000" stroke-width="2"/><line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#000"/><line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#000"/><text x="{:.1}" y="{:.1}" text-anchor="middle">{bar} m</text></g>"##,
        x + bar_px,
        y - 4.0,
        y + 4.0,
        x + bar_px,
        y - 4.0,
        x + bar_px,
        y + 4.0,
        x + bar_px / 2.0,
        y - 8.0
    );
    let _ = scenario;
    svg.push_str("</g>\n");
    svg
}

#[allow(clippy::too_many_arguments)]
fn node_circle(
    id: &str,
    center: DVec2,
    radius: f64,
    sign: f64,
    initial_angle: f64,
    stroke: &str,
    stroke_width: f64,
    frame: &Frame,
) -> String {
    let c = frame.point(center);
    let r = frame.length(radius);
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<g class="node" data-id="{id}"><circle cx="{:.2}" cy="{:.2}" r="{r:.2}" fill="{stroke}" fill-opacity="{fill_opacity}" stroke="{stroke}" stroke-width="{stroke_width}"/>"#,
        c.x,
        c.y,
        id = xml_escape(id),
        // Highlighted (thick) circles get a light fill.
        fill_opacity = if stroke_width > 1.5 { 0.12 } else { 0.0 },
    );
    // Rotation mark: an arrowhead on the circle at 45°, pointing along the direction of travel.
    let angle = FRAC_PI_4;
    let tip_world = center + radius * DVec2::from_angle(angle);
    let heading = angle + sign * FRAC_PI_2;
    let along = DVec2::from_angle(heading);
    let across = along.perp();
    let size = (radius * 0.35).max(1.0);
    let tip = frame.point(tip_world + along * size * 0.5);
    let left = frame.point(tip_world - along * size * 0.5 + across * size * 0.4);
    let right = frame.point(tip_world - along * size * 0.5 - across * size * 0.4);
    let _ = write!(
        svg,
        r#"<path class="rotation" d="M {:.2} {:.2} L {:.2} {:.2} L {:.2} {:.2} Z" fill="{stroke}"/>"#,
        tip.x, tip.y, left.x, left.y, right.x, right.y
    );
    // The node's (or the robot's) position at time 0.
    let p0 = frame.point(center + radius * DVec2::from_angle(initial_angle));
    let _ = write!(
        svg,
        r#"<circle cx="{:.2}" cy="{:.2}" r="2" fill="{stroke}"/>"#,
        p0.x, p0.y
    );
    let _ = writeln!(
        svg,
        r#"<text x="{:.2}" y="{:.2}" font-size="10" text-anchor="middle" dominant-baseline="middle" fill="{stroke}">{}</text></g>"#,
        c.x,
        c.y,
        xml_escape(id)
    );
    svg
}

/// One series of [`times_chart`]: label, colour and the value it takes from a plan.
type Series = (&'static str, &'static str, fn(&datamule::PlanFile) -> f64);

/// A bar chart of the collection times per number of agents: the paper's Fig. 2 (Algorithm 2's
/// estimate against the planned full time) and Fig. 3 (full against top-priority time), as
/// grouped bars `estimate`, `full`, `top priority` for each `k`.
///
/// # Examples
/// ```
/// let svg = datamule::svg::times_chart(&[]);
/// assert!(svg.starts_with("<svg") && svg.contains("no plans"));
/// ```
pub fn times_chart(plans: &[datamule::PlanFile]) -> String {
    const WIDTH: f64 = 640.0;
    const HEIGHT: f64 = 360.0;
    const LEFT: f64 = 60.0;
    const BOTTOM: f64 = 40.0;
    const TOP: f64 = 40.0;
    const RIGHT: f64 = 150.0;
    let series: [Series; 3] = [
        ("Alg. 2 estimate", "#9e9e9e", |p| p.metrics.estimated_time),
        ("planned t_full", "#1f77b4", |p| p.metrics.full_time),
        ("top-priority time", "#c2185b", |p| p.metrics.priority_time),
    ];
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        svg,
        r#"<text x="{LEFT}" y="22" font-size="14" font-weight="bold">Collection time per number of agents (Fig. 2, Fig. 3)</text>"#
    );
    if plans.is_empty() {
        let _ = writeln!(
            svg,
            r#"<text x="{LEFT}" y="{}">no plans</text>"#,
            HEIGHT / 2.0
        );
        svg.push_str("</svg>\n");
        return svg;
    }
    let max = plans
        .iter()
        .flat_map(|p| series.iter().map(move |(_, _, value)| value(p)))
        .fold(0.0, f64::max);
    let top_value = nice_length(max) * (max / nice_length(max)).ceil().max(1.0);
    let plot_width = WIDTH - LEFT - RIGHT;
    let plot_height = HEIGHT - TOP - BOTTOM;
    let y_of = |value: f64| TOP + plot_height * (1.0 - value / top_value);
    // Axes and grid.
    let ticks = 5;
    for tick in 0..=ticks {
        let value = top_value * f64::from(tick) / f64::from(ticks);
        let y = y_of(value);
        let _ = writeln!(
            svg,
            r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{value:.0}</text>"##,
            LEFT + plot_width,
            LEFT - 6.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        svg,
        r##"<text x="16" y="{:.1}" transform="rotate(-90 16 {:.1})" text-anchor="middle">seconds</text>"##,
        TOP + plot_height / 2.0,
        TOP + plot_height / 2.0
    );
    let group = plot_width / plans.len() as f64;
    let bar = group * 0.8 / series.len() as f64;
    for (index, plan) in plans.iter().enumerate() {
        let x0 = LEFT + group * index as f64 + group * 0.1;
        for (s, (label, colour, value)) in series.iter().enumerate() {
            let v = value(plan);
            let y = y_of(v);
            let _ = writeln!(
                svg,
                r#"<rect class="bar" x="{:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{colour}"><title>k = {}: {label} {v:.1} s</title></rect>"#,
                x0 + bar * s as f64,
                bar * 0.95,
                TOP + plot_height - y,
                plan.k
            );
        }
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">k = {}</text>"#,
            x0 + group * 0.4,
            TOP + plot_height + 18.0,
            plan.k
        );
    }
    let _ = writeln!(
        svg,
        r##"<line x1="{LEFT}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#000"/>"##,
        TOP + plot_height,
        LEFT + plot_width,
        TOP + plot_height
    );
    for (s, (label, colour, _)) in series.iter().enumerate() {
        let y = TOP + 10.0 + 20.0 * s as f64;
        let x = LEFT + plot_width + 15.0;
        let _ = writeln!(
            svg,
            r#"<rect x="{x:.1}" y="{:.1}" width="12" height="12" fill="{colour}"/><text x="{:.1}" y="{y:.1}">{label}</text>"#,
            y - 10.0,
            x + 18.0
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// The colour of agent `index` (0-based).
pub fn agent_colour(index: usize) -> &'static str {
    AGENT_COLOURS[index % AGENT_COLOURS.len()]
}

/// Escapes `&`, `<`, `>` and `"` for XML text and attributes.
pub fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// 1, 2 or 5 times a power of ten, the largest not above `length` (at least 1e-3).
fn nice_length(length: f64) -> f64 {
    let length = length.max(1e-3);
    let power = 10f64.powf(length.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&candidate| candidate <= length)
        .unwrap_or(power)
}

/// The convex hull of points (monotone chain), counter-clockwise.
fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * sorted.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(sorted.iter())
        } else {
            Box::new(sorted.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame {
            scale: 2.0,
            height: 100.0,
            margin: 10.0,
        }
    }

    #[test]
    fn frame_flips_y() {
        let f = frame();
        assert_eq!(f.point(DVec2::new(0.0, 0.0)), DVec2::new(10.0, 210.0));
        assert_eq!(f.point(DVec2::new(5.0, 100.0)), DVec2::new(20.0, 10.0));
    }

    #[test]
    fn counter_clockwise_quarter_has_sweep_flag_zero_and_small_arc() {
        let arc = Arc {
            center: DVec2::new(50.0, 50.0),
            radius: 10.0,
            start_angle: 0.0,
            sweep: FRAC_PI_2,
        };
        // From (60, 50) to (50, 60) in the world: screen (130, 110) to (110, 90).
        assert_eq!(
            arc_commands(&arc, &frame()),
            "A 20.00 20.00 0 0 0 110.00 90.00 "
        );
    }

    #[test]
    fn clockwise_three_quarters_uses_the_large_arc_and_sweep_one() {
        let arc = Arc {
            center: DVec2::new(50.0, 50.0),
            radius: 10.0,
            start_angle: 0.0,
            sweep: -1.5 * PI,
        };
        // Clockwise by 270° from (60, 50) ends at (50, 60).
        assert_eq!(
            arc_commands(&arc, &frame()),
            "A 20.00 20.00 0 1 1 110.00 90.00 "
        );
    }

    #[test]
    fn multi_loop_arc_is_full_loops_plus_remainder() {
        let arc = Arc {
            center: DVec2::new(50.0, 50.0),
            radius: 10.0,
            start_angle: 0.0,
            sweep: 2.0 * TAU + FRAC_PI_2,
        };
        let d = arc_commands(&arc, &frame());
        // Two loops of two half circles each, then the quarter.
        assert_eq!(d.matches('A').count(), 5);
        assert!(d.ends_with("A 20.00 20.00 0 0 0 110.00 90.00 "));
    }

    #[test]
    fn exactly_one_loop_is_two_halves() {
        let arc = Arc {
            center: DVec2::ZERO,
            radius: 1.0,
            start_angle: 0.0,
            sweep: -TAU,
        };
        let d = arc_commands(&arc, &frame());
        assert_eq!(d.matches('A').count(), 2);
        assert!(d.contains(" 0 0 1 "));
    }

    proptest::proptest! {
        #![proptest_config(crate::generators::config(256))]

        /// Whatever the sweep, the commands end at the arc's end point, with one `A` per half
        /// loop plus one for the remainder, the flags of the remainder matching its size and
        /// direction.
        #[test]
        fn arc_commands_end_at_the_arc_end(
            cx in -50.0..250.0f64,
            cy in -50.0..250.0f64,
            radius in 1.0..20.0f64,
            start_angle in -7.0..7.0f64,
            sweep in -20.0..20.0f64,
        ) {
            proptest::prop_assume!(sweep.abs() > 1e-3);
            let arc = Arc { center: DVec2::new(cx, cy), radius, start_angle, sweep };
            let f = frame();
            let d = arc_commands(&arc, &f);
            let commands: Vec<Vec<f64>> = d
                .split('A')
                .filter(|c| !c.trim().is_empty())
                .map(|c| c.split_whitespace().map(|v| v.parse().expect("number")).collect())
                .collect();
            let loops = (sweep.abs() / TAU).floor();
            let remainder = sweep.abs() - loops * TAU;
            let expected = 2 * loops as usize + usize::from(remainder > FULL_TURN_TOLERANCE);
            // A remainder within the tolerance of a full turn counts as a loop.
            proptest::prop_assume!((TAU - remainder).abs() > 1e-6 && remainder > 1e-6);
            proptest::prop_assert_eq!(commands.len(), expected);
            let last = commands.last().expect("at least one command");
            let end = f.point(arc.center + radius * DVec2::from_angle(start_angle + sweep));
            proptest::prop_assert!((last[5] - end.x).abs() < 0.006 && (last[6] - end.y).abs() < 0.006);
            proptest::prop_assert_eq!(last[3] == 1.0, remainder > PI);
            for command in &commands {
                proptest::prop_assert_eq!(command[4] == 1.0, sweep < 0.0);
                proptest::prop_assert!((command[0] - f.length(radius)).abs() < 0.006);
            }
        }
    }

    #[test]
    fn hull_outline_points_lie_on_the_hull_boundary() {
        let f = frame();
        let obstacles = [
            vec![
                DVec2::new(40.0, 40.0),
                DVec2::new(55.0, 42.0),
                DVec2::new(47.0, 58.0),
            ],
            vec![DVec2::new(20.0, 20.0), DVec2::new(30.0, 25.0)],
            vec![DVec2::new(70.0, 70.0)],
        ];
        for (obstacle, d_safe) in obstacles.iter().zip([1.0, 6.0, 2.0]) {
            let hull = datamule_geometry::safety_hull(obstacle, d_safe, 4.0).expect("hull");
            let d = hull_path(&hull, &f);
            // Every end point of an L or A command, mapped back to the world.
            let mut numbers = Vec::new();
            for command in d
                .split(['M', 'L', 'A', 'Z'])
                .filter(|c| !c.trim().is_empty())
            {
                let values: Vec<f64> = command
                    .split_whitespace()
                    .map(|v| v.parse().expect("number"))
                    .collect();
                numbers.push((values[values.len() - 2], values[values.len() - 1]));
            }
            assert!(numbers.len() >= 2);
            for (x, y) in numbers {
                let world = DVec2::new(
                    (x - f.margin) / f.scale,
                    f.height - (y - f.margin) / f.scale,
                );
                // Coordinates are written with 2 decimals in pixels (0.005 px = 0.0025 m here).
                assert!(
                    hull.signed_distance(world).abs() < 0.01,
                    "{world} off the boundary"
                );
            }
        }
    }

    #[test]
    fn nice_lengths() {
        assert_eq!(nice_length(40.0), 20.0);
        assert_eq!(nice_length(12.0), 10.0);
        assert_eq!(nice_length(7.0), 5.0);
    }

    #[test]
    fn convex_hull_drops_interior_points() {
        let points = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(1.0, 0.5),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        let hull = convex_hull(&points);
        assert_eq!(hull.len(), 4);
        assert!(!hull.contains(&DVec2::new(1.0, 0.5)));
    }
}
