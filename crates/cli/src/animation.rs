//! A self-contained HTML page that animates a plan: the sensor nodes move on their circles, the
//! robots drive their paths in time, and each download shows as a line between robot and node
//! (the node fills in once read). No network access is needed: the page embeds the figure, the
//! plan's data and a small script.

use std::fmt::Write as _;

use serde::Serialize;

use crate::chart::{palette_colour, xml_escape};
use crate::svg::{Frame, plan_svg};
use datamule::Scenario;
use datamule::{PlanFile, SegmentRecord};

#[derive(Serialize)]
struct AnimationData {
    scale: f64,
    height: f64,
    margin: f64,
    speed: f64,
    t_end: f64,
    nodes: Vec<NodeData>,
    agents: Vec<AgentData>,
}

#[derive(Serialize)]
struct NodeData {
    id: String,
    center: [f64; 2],
    radius: f64,
    sign: f64,
    angle0: f64,
    top: bool,
    end: bool,
}

#[derive(Serialize)]
struct AgentData {
    colour: &'static str,
    segments: Vec<SegmentData>,
    visits: Vec<VisitData>,
}

/// `[kind, t0, t1, a, b, c, d, e]`: a line `[0, t0, t1, x0, y0, x1, y1, 0]` or an arc
/// `[1, t0, t1, cx, cy, radius, start_angle, sweep]`.
type SegmentData = [f64; 8];

#[derive(Serialize)]
struct VisitData {
    node: String,
    from: f64,
    to: f64,
}

/// The HTML page animating `plan` on `scenario`.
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
/// let html = datamule_cli::animation::plan_html(&scenario, &plan);
/// assert!(html.starts_with("<!DOCTYPE html>") && html.contains("requestAnimationFrame"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan_html(scenario: &Scenario, plan: &PlanFile) -> String {
    let field = scenario.field();
    let frame = Frame::for_field(field.width, field.height);
    let top = scenario.top_priority();
    let mut nodes: Vec<NodeData> = scenario
        .sensors()
        .iter()
        .map(|s| NodeData {
            id: s.id.clone(),
            center: s.motion.circle().center.to_array(),
            radius: s.motion.circle().radius,
            sign: s.motion.circle().rotation.sign(),
            angle0: s.motion.initial_angle(),
            top: Some(s.priority) == top,
            end: false,
        })
        .collect();
    nodes.extend(scenario.end_nodes().iter().map(|e| NodeData {
        id: e.id.clone(),
        center: e.motion.circle().center.to_array(),
        radius: e.motion.circle().radius,
        sign: e.motion.circle().rotation.sign(),
        angle0: e.motion.initial_angle(),
        top: false,
        end: true,
    }));
    let agents = plan
        .agents
        .iter()
        .map(|agent| AgentData {
            colour: palette_colour(agent.agent),
            segments: agent.segments.iter().map(segment_data).collect(),
            visits: agent
                .visits
                .iter()
                .chain(std::iter::once(&agent.end_visit))
                .map(|v| VisitData {
                    node: v.node.clone(),
                    from: v.arrival,
                    to: v.arrival + v.download_time,
                })
                .collect(),
        })
        .collect();
    let data = AnimationData {
        scale: frame.scale,
        height: frame.height,
        margin: frame.margin,
        speed: scenario.robot().speed,
        t_end: plan.metrics.full_time,
        nodes,
        agents,
    };
    let json = serde_json::to_string(&data).unwrap_or_else(|_| "null".to_string());
    // Neither `</script` nor `<!--` may appear inside the script element.
    let json = crate::escape::script_json(&json);
    let title = xml_escape(&format!("datamule plan, k = {}", plan.k));
    let mut html = String::new();
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n\
<style>body{{font-family:sans-serif;margin:12px}}#controls{{margin:8px 0}}#clock{{display:inline-block;min-width:9em}}</style>\n\
</head>\n<body>\n<h1 style=\"font-size:18px\">{title}</h1>\n\
<div id=\"controls\"><button id=\"play\">pause</button> <span id=\"clock\">t = 0.0 s</span> \
<input id=\"time\" type=\"range\" min=\"0\" max=\"1000\" value=\"0\" style=\"width:400px\"> \
speed <select id=\"rate\"><option>1</option><option>5</option><option selected>20</option><option>50</option><option>100</option></select>× \
<span id=\"done\"></span></div>\n<div id=\"figure\">\n"
    );
    html.push_str(&plan_svg(scenario, plan));
    let _ = write!(
        html,
        "</div>\n<script id=\"plan-data\" type=\"application/json\">{json}</script>\n<script>\n{SCRIPT}</script>\n</body>\n</html>\n"
    );
    html
}

fn segment_data(record: &SegmentRecord) -> SegmentData {
    match *record {
        SegmentRecord::Line {
            from,
            to,
            start_time,
            end_time,
            ..
        } => [
            0.0, start_time, end_time, from[0], from[1], to[0], to[1], 0.0,
        ],
        SegmentRecord::Arc {
            center,
            radius,
            start_angle,
            sweep,
            start_time,
            end_time,
            ..
        } => [
            1.0,
            start_time,
            end_time,
            center[0],
            center[1],
            radius,
            start_angle,
            sweep,
        ],
    }
}

const SCRIPT: &str = r#"(function () {
  const data = JSON.parse(document.getElementById('plan-data').textContent);
  const svg = document.querySelector('#figure svg');
  const ns = 'http://www.w3.org/2000/svg';
  const px = (x, y) => [data.margin + x * data.scale, data.margin + (data.height - y) * data.scale];
  const layer = document.createElementNS(ns, 'g');
  layer.setAttribute('id', 'animation');
  svg.appendChild(layer);
  const make = (tag, attrs) => {
    const el = document.createElementNS(ns, tag);
    for (const k in attrs) el.setAttribute(k, attrs[k]);
    layer.appendChild(el);
    return el;
  };
  const sensors = data.nodes.filter(n => !n.end).length;
  const nodeIndex = {};
  const nodes = data.nodes.map((n, i) => {
    nodeIndex[n.id] = i;
    return make('circle', { r: 4, fill: n.end ? '#000' : (n.top ? '#c2185b' : '#555'), 'fill-opacity': 0.35, stroke: '#000' });
  });
  const links = [];
  const robots = data.agents.map(a => {
    const link = make('line', { stroke: a.colour, 'stroke-width': 2, 'stroke-dasharray': '3 2', visibility: 'hidden' });
    links.push(link);
    return make('circle', { r: 6, fill: a.colour, stroke: '#000', 'stroke-width': 1.5 });
  });
  const nodeAt = (n, t) => {
    const a = n.angle0 + n.sign * (data.speed / n.radius) * t;
    return [n.center[0] + n.radius * Math.cos(a), n.center[1] + n.radius * Math.sin(a)];
  };
  const robotAt = (agent, t) => {
    const segs = agent.segments;
    if (segs.length === 0) return null;
    let s = segs[segs.length - 1];
    for (const seg of segs) { if (t <= seg[2]) { s = seg; break; } }
    const d = s[2] - s[1];
    const f = d > 0 ? Math.min(1, Math.max(0, (t - s[1]) / d)) : 0;
    if (s[0] === 0) return [s[3] + f * (s[5] - s[3]), s[4] + f * (s[6] - s[4])];
    const a = s[6] + f * s[7];
    return [s[3] + s[5] * Math.cos(a), s[4] + s[5] * Math.sin(a)];
  };
  const slider = document.getElementById('time');
  const clock = document.getElementById('clock');
  const play = document.getElementById('play');
  const rate = document.getElementById('rate');
  const done = document.getElementById('done');
  let t = 0, playing = true, last = null;
  // `#t=SECONDS` or `#t=end` opens the page paused at that time (a link to a moment; the
  // browser test, contrib/browser/test.sh).
  const start = /^#t=(end|[0-9]+(?:[.][0-9]+)?)$/.exec(location.hash);
  if (start) {
    t = start[1] === 'end' ? data.t_end : Math.min(Number(start[1]), data.t_end);
    playing = false; play.textContent = 'play';
  }
  const draw = () => {
    const read = new Set();
    data.nodes.forEach((n, i) => {
      const [x, y] = px(...nodeAt(n, t));
      nodes[i].setAttribute('cx', x); nodes[i].setAttribute('cy', y);
      nodes[i].setAttribute('fill-opacity', 0.35);
    });
    data.agents.forEach((agent, k) => {
      const p = robotAt(agent, t);
      if (!p) return;
      const [x, y] = px(...p);
      robots[k].setAttribute('cx', x); robots[k].setAttribute('cy', y);
      links[k].setAttribute('visibility', 'hidden');
      for (const v of agent.visits) {
        const i = nodeIndex[v.node];
        if (i === undefined) continue;
        if (t >= v.to) { nodes[i].setAttribute('fill-opacity', 1); if (!data.nodes[i].end) read.add(v.node); }
        else if (t >= v.from) {
          const [nx, ny] = px(...nodeAt(data.nodes[i], t));
          links[k].setAttribute('x1', x); links[k].setAttribute('y1', y);
          links[k].setAttribute('x2', nx); links[k].setAttribute('y2', ny);
          links[k].setAttribute('visibility', 'visible');
          nodes[i].setAttribute('fill-opacity', 0.7);
        }
      }
    });
    clock.textContent = 't = ' + t.toFixed(1) + ' s';
    done.textContent = read.size + ' of ' + sensors + ' sensor nodes read';
    slider.value = data.t_end > 0 ? Math.round(1000 * t / data.t_end) : 0;
  };
  const frame = now => {
    if (last !== null && playing) {
      t += (now - last) / 1000 * Number(rate.value);
      if (t > data.t_end) t = 0;
    }
    last = now;
    draw();
    requestAnimationFrame(frame);
  };
  play.addEventListener('click', () => { playing = !playing; play.textContent = playing ? 'pause' : 'play'; });
  slider.addEventListener('input', () => { t = data.t_end * slider.value / 1000; draw(); });
  draw();
  requestAnimationFrame(frame);
})();
"#;
