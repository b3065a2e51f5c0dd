//! The plan figure in the style of the paper's Fig. 4: obstacles and their safety hulls, node
//! circles with rotation marks and ids, top-priority nodes highlighted, each agent's path in its
//! own colour (lines and true SVG arcs), start and end markers, a legend and a scale bar.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
use std::fmt::Write as _;

use datamule::geometry::{Segment, convex_hull_ccw};
use glam::DVec2;

use super::frame::{Frame, canvas_size, hull_path, segments_path_data};
use crate::chart::{nice_length, palette_colour, xml_escape};
use datamule::PlanFile;
use datamule::Scenario;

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
/// let svg = datamule_cli::svg::plan_svg(&scenario, &plan);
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
    svg.push_str(&readers_layer(scenario, plan, &frame));
    svg.push_str(&paths_layer(plan, &frame));
    svg.push_str(&legend(scenario, plan, &frame, field.width));
    svg.push_str("</svg>\n");
    svg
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
        let points = convex_hull_ccw(&obstacle.vertices);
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
            r##"<path class="obstacle" d="{d}" fill="#6b6b6b" stroke="#333" stroke-width="1"/><text x="{:.2}" y="{:.2}" font-size="9" fill="#fff" stroke="#333" stroke-width="2" paint-order="stroke" text-anchor="middle" dominant-baseline="middle">o{}</text>"##,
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

/// Each sensor node's circle outlined in the colour of the agent that reads it (top-priority
/// nodes keep their highlight), so the figure shows who reads what.
fn readers_layer(scenario: &Scenario, plan: &PlanFile, frame: &Frame) -> String {
    let mut svg = String::from("<g id=\"readers\">\n");
    let top = scenario.top_priority();
    for sensor in scenario.sensors() {
        let reader = plan
            .agents
            .iter()
            .find(|agent| agent.sequence.contains(&sensor.id));
        let Some(reader) = reader else { continue };
        if Some(sensor.priority) == top {
            continue;
        }
        let circle = sensor.motion.circle();
        let c = frame.point(circle.center);
        let _ = writeln!(
            svg,
            r#"<circle class="reader" cx="{:.2}" cy="{:.2}" r="{:.2}" fill="none" stroke="{}" stroke-width="1.5"/>"#,
            c.x,
            c.y,
            frame.length(circle.radius),
            palette_colour(reader.agent)
        );
    }
    svg.push_str("</g>\n");
    svg
}

fn paths_layer(plan: &PlanFile, frame: &Frame) -> String {
    let mut svg = String::from("<g id=\"paths\">\n");
    for agent in &plan.agents {
        let colour = palette_colour(agent.agent);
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
        svg.push_str(&loop_labels(agent.agent, &segments, frame));
        svg.push_str(&jog_labels(
            agent,
            &segments,
            frame,
            plan.scenario.robot.speed,
        ));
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

/// A label `×N` (with a tooltip) above every arc of one or more full turns: the path draws
/// such an arc's turns as one circle ([`super::arc_commands`]), so the count is written instead.
fn loop_labels(agent: usize, segments: &[Segment], frame: &Frame) -> String {
    let mut svg = String::new();
    for segment in segments {
        let Segment::Arc(arc) = segment else { continue };
        let (turns, _) = super::full_turns(arc);
        if turns < 1.0 {
            continue;
        }
        let at = frame.point(arc.center + DVec2::new(0.0, arc.radius));
        let _ = writeln!(
            svg,
            r#"<text class="loops" data-agent="{}" x="{:.2}" y="{:.2}" font-size="9" text-anchor="middle" fill="{}">×{turns:.0}<title>agent {}: {turns:.0} full turns on this circle</title></text>"#,
            agent + 1,
            at.x,
            at.y - 3.0,
            palette_colour(agent),
            agent + 1,
        );
    }
    svg
}

/// A label `jog` (with a tooltip giving the delay) beside every S-jog of `agent`: three arcs of
/// role `jog` in a row, which swerve off a travel line and back to delay the robot.
fn jog_labels(
    agent: &datamule::AgentPlan,
    segments: &[Segment],
    frame: &Frame,
    speed: f64,
) -> String {
    let mut svg = String::new();
    let roles: Vec<datamule::SegmentRole> = agent.segments.iter().map(|s| s.role()).collect();
    let mut index = 0;
    while index + 3 <= segments.len() {
        if !roles[index..index + 3]
            .iter()
            .all(|role| *role == datamule::SegmentRole::Jog)
        {
            index += 1;
            continue;
        }
        let jog = &segments[index..index + 3];
        let start = jog[0].start_pose().position;
        let end = jog[2].end_pose().position;
        let extra = jog.iter().map(Segment::length).sum::<f64>() - (end - start).length();
        let middle = jog[1].pose_at(jog[1].length() / 2.0).position;
        let at = frame.point(middle);
        let _ = writeln!(
            svg,
            r#"<text class="jog" data-agent="{}" x="{:.2}" y="{:.2}" font-size="9" text-anchor="middle" fill="{}">jog<title>agent {}: S-jog, {extra:.2} m longer ({:.2} s later)</title></text>"#,
            agent.agent + 1,
            at.x,
            at.y - 4.0,
            palette_colour(agent.agent),
            agent.agent + 1,
            extra / speed,
        );
        index += 3;
    }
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
        for line in wrap_words(name, LEGEND_LINE_CHARS, LEGEND_NAME_LINES) {
            let _ = writeln!(
                svg,
                r#"<text x="{x:.1}" y="{y:.1}" font-style="italic">{}</text>"#,
                xml_escape(&line)
            );
            y += 15.0;
        }
        y += 3.0;
    }
    let mut lines = vec![
        format!("full collection time: {:.1} s", plan.metrics.full_time),
        format!(
            "top-priority (P = {}) read by: {:.1} s",
            plan.metrics.top_priority, plan.metrics.priority_time
        ),
        format!("Algorithm 2 estimate: {:.1} s", plan.metrics.estimated_time),
    ];
    if let Some(timing) = &plan.timing {
        // The jogs of such a plan are its time buffers (docs/model.md, Time buffers).
        lines.push(format!(
            "time buffers (jogs): start up to {} s late,",
            timing.start_delay_tolerance
        ));
        lines.push(format!(
            "speed ±{} %, arrivals within {} s",
            timing.speed_tolerance * 100.0,
            timing.residual
        ));
    }
    for line in lines {
        let _ = writeln!(svg, r#"<text x="{x:.1}" y="{y:.1}">{line}</text>"#);
        y += 16.0;
    }
    y += 8.0;
    for agent in &plan.agents {
        let colour = palette_colour(agent.agent);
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

/// Characters of 12 px sans-serif text that fit in the legend's width (about 6.6 px each).
const LEGEND_LINE_CHARS: usize = 40;

/// Lines the scenario's name may take in the legend; a longer name ends with `…`.
const LEGEND_NAME_LINES: usize = 3;

/// `text` broken at spaces into at most `max_lines` lines of at most `width` characters (a word
/// longer than `width` is cut); what does not fit ends the last line with `…`.
fn wrap_words(text: &str, width: usize, max_lines: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for word in text.split_whitespace() {
        let fits =
            current.is_empty() || current.chars().count() + 1 + word.chars().count() <= width;
        if !fits {
            lines.push(std::mem::take(&mut current));
        }
        if !current.is_empty() {
            current.push(' ');
        }
        current.push_str(word);
        while current.chars().count() > width {
            let head: String = current.chars().take(width).collect();
            current = current.chars().skip(width).collect();
            lines.push(head);
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    if lines.len() > max_lines {
        lines.truncate(max_lines);
        let last = &mut lines[max_lines - 1];
        let kept: String = last.chars().take(width.saturating_sub(1)).collect();
        *last = format!("{kept}…");
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::wrap_words;

    #[test]
    fn a_plan_with_time_buffers_says_so_in_its_legend() {
        let scenario = datamule::Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("valid");
        let plain = datamule::plan(&scenario, &datamule::PlanOptions::new(2)).expect("plans");
        assert!(!super::plan_svg(&scenario, &plain).contains("time buffers"));
        let mut buffered = plain;
        buffered.timing = Some(datamule::format::TimingTolerances {
            start_delay_tolerance: 1.0,
            speed_tolerance: 0.01,
            residual: 0.1,
        });
        let svg = super::plan_svg(&scenario, &buffered);
        assert!(
            svg.contains("time buffers (jogs): start up to 1 s late,"),
            "{svg}"
        );
        assert!(svg.contains("speed ±1 %, arrivals within 0.1 s"));
    }

    #[test]
    fn every_jog_gets_a_label_with_its_delay() {
        // The embedded scenario at k = 5 (paper preset) has one robot swerve by a jog.
        let scenario = datamule::Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("valid");
        let plan = datamule::plan(&scenario, &datamule::PlanOptions::new(5)).expect("plans");
        assert!(plan.jogs() >= 1);
        let svg = super::plan_svg(&scenario, &plan);
        assert_eq!(svg.matches(r#"<text class="jog""#).count(), plan.jogs());
        assert!(svg.contains(" m longer ("), "{svg}");
    }

    #[test]
    fn wraps_names_at_spaces_within_the_width() {
        assert_eq!(wrap_words("a bb ccc", 4, 3), ["a bb", "ccc"]);
        assert_eq!(wrap_words("abcdefgh", 3, 5), ["abc", "def", "gh"]);
        assert_eq!(wrap_words("a bb ccc dddd", 4, 2), ["a bb", "ccc…"]);
        let name = "paper-style field (the generator's seed 2), a long name for the legend";
        let lines = wrap_words(name, 40, 3);
        assert!(lines.iter().all(|l| l.chars().count() <= 40), "{lines:?}");
        assert_eq!(lines.join(" "), name);
    }
}
