//! Hand-built viable plans for small obstacle-free (or obstacle-avoiding) scenarios, made with
//! geometry primitives only, so the verifier can be tested without the planner.

use std::f64::consts::TAU;

use datamule::{
    AgentPlan, Metrics, PLAN_FORMAT, PLAN_VERSION, PlanFile, Preset, Scenario, SegmentRecord,
    SegmentRole, VisitRecord,
};
use datamule_geometry::{DirectedCircle, Segment, tangent_directed};

/// One sensor, one agent, no obstacles, paper robot and radio.
pub const ONE_SENSOR: &str = r#"(
    field: (width: 100.0, height: 100.0),
    agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw, start_angle: 1.0)],
    end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 5.0, rotation: cw, initial_angle: 2.0)],
    sensors: [(id: "N1", center: (50.0, 60.0), radius: 6.0, rotation: cw, initial_angle: 0.5, data: 500000.0)],
)"#;

/// Three sensors, two agents, one obstacle clear of the legs used by [`two_agent_plan`].
pub const TWO_AGENTS: &str = r#"(
    field: (width: 200.0, height: 200.0),
    agents: [
        (id: "S1", center: (20.0, 20.0), radius: 4.0, rotation: ccw),
        (id: "S2", center: (20.0, 180.0), radius: 5.0, rotation: cw, start_angle: 3.0),
    ],
    end_nodes: [(id: "E1", center: (180.0, 100.0), radius: 6.0, rotation: ccw, initial_angle: 1.0)],
    sensors: [
        (id: "N1", center: (80.0, 40.0), radius: 5.0, rotation: cw, initial_angle: 0.3, priority: 1),
        (id: "N2", center: (130.0, 60.0), radius: 7.0, rotation: ccw, initial_angle: 2.0, data: 2000000.0, priority: 2),
        (id: "N3", center: (90.0, 160.0), radius: 4.0, rotation: ccw, initial_angle: 4.0, priority: 1),
    ],
    obstacles: [(vertices: [(100.0, 95.0), (115.0, 95.0), (110.0, 110.0)])],
)"#;

/// How the builder should (mis)behave.
#[derive(Debug, Clone, Copy, Default)]
pub struct BuildOptions {
    /// Leave each sensor circle after the direct sweep, without the loops the download needs.
    pub skip_loops: bool,
}

/// A viable plan for `scenario` where agent `l` visits `sequences[l]` (sensor ids) and uploads
/// at the first end node.
pub fn build_plan(scenario: &Scenario, sequences: &[&[&str]], options: BuildOptions) -> PlanFile {
    let speed = scenario.robot().speed;
    let rate = *scenario.rate();
    let end = &scenario.end_nodes()[0];
    let mut agents = Vec::new();
    let mut zone_counts = vec![0_u32; usize::from(rate.zones())];
    let top = scenario.top_priority().unwrap_or(1);
    let mut priority_time: f64 = 0.0;
    for (agent, sequence) in sequences.iter().enumerate() {
        let start = &scenario.starts()[agent];
        let mut segments = Vec::new();
        let mut visits = Vec::new();
        let mut t = 0.0;
        let mut circle = start.circle;
        let mut angle = start.start_angle;
        let mut stay_needed = 0.0; // seconds the robot must stay on `circle` from `angle`
        let mut role = SegmentRole::Start;
        let mut carried = 0.0;
        let push = |segments: &mut Vec<SegmentRecord>, segment: Segment, role, t: &mut f64| {
            let record = datamule::record::segment_record_at_speed(&segment, role, *t, speed);
            *t = record.end_time();
            segments.push(record);
        };
        for id in sequence.iter() {
            let (_, sensor) = scenario.sensor_by_id(id).expect("fixture sensor exists");
            let next = *sensor.motion.circle();
            let tangent = tangent_directed(&circle, &next).expect("fixture legs exist");
            // Stay on the current circle, then leave on the tangent.
            let arc = stay_arc(
                &circle,
                angle,
                tangent.depart_angle,
                stay_needed,
                speed,
                options,
            );
            push(&mut segments, Segment::Arc(arc), role, &mut t);
            if let Some(visit) = visits.last_mut() {
                let visit: &mut VisitRecord = visit;
                visit.leave = t;
                visit.loops = loops_of(&arc, &circle, angle, tangent.depart_angle);
            }
            push(
                &mut segments,
                Segment::Line(tangent.line),
                SegmentRole::Travel,
                &mut t,
            );
            // Arrive at the sensor.
            let node_angle =
                sensor.motion.initial_angle() + next.rotation.sign() * speed / next.radius * t;
            let phase = tangent.arrive_angle - node_angle;
            let distance = 2.0 * next.radius * (0.5 * phase).sin().abs();
            let zone = rate.zone(distance).expect("in range").expect("in range");
            let download_time = sensor.data / zone.rate;
            zone_counts[usize::from(zone.index) - 1] += 1;
            if sensor.priority == top {
                priority_time = priority_time.max(t + download_time);
            }
            visits.push(VisitRecord {
                node: sensor.id.clone(),
                arrival: t,
                leave: t,
                arrival_angle: tangent.arrive_angle,
                distance,
                zone: zone.index,
                rate: zone.rate,
                data: sensor.data,
                download_time,
                loops: 0,
                buffer: None,
            });
            carried += sensor.data;
            circle = next;
            angle = tangent.arrive_angle;
            stay_needed = download_time;
            role = SegmentRole::Visit;
        }
        let next = *end.motion.circle();
        let tangent = tangent_directed(&circle, &next).expect("fixture legs exist");
        let arc = stay_arc(
            &circle,
            angle,
            tangent.depart_angle,
            stay_needed,
            speed,
            options,
        );
        push(&mut segments, Segment::Arc(arc), role, &mut t);
        if let Some(visit) = visits.last_mut() {
            visit.leave = t;
            visit.loops = loops_of(&arc, &circle, angle, tangent.depart_angle);
        }
        push(
            &mut segments,
            Segment::Line(tangent.line),
            SegmentRole::Travel,
            &mut t,
        );
        let node_angle =
            end.motion.initial_angle() + next.rotation.sign() * speed / next.radius * t;
        let distance = 2.0 * next.radius * (0.5 * (tangent.arrive_angle - node_angle)).sin().abs();
        let zone = rate.zone(distance).expect("in range").expect("in range");
        let upload_time = carried / zone.rate;
        let arrival = t;
        let upload = next.arc(tangent.arrive_angle, upload_time * speed / next.radius);
        push(
            &mut segments,
            Segment::Arc(upload),
            SegmentRole::Upload,
            &mut t,
        );
        let end_visit = VisitRecord {
            node: end.id.clone(),
            arrival,
            leave: t,
            arrival_angle: tangent.arrive_angle,
            distance,
            zone: zone.index,
            rate: zone.rate,
            data: carried,
            download_time: upload_time,
            loops: (upload_time / (TAU * next.radius / speed)).floor() as u32,
            buffer: None,
        };
        agents.push(AgentPlan {
            agent,
            start: start.id.clone(),
            end: end.id.clone(),
            sequence: sequence.iter().map(|s| s.to_string()).collect(),
            estimated_time: 0.0,
            segments,
            // Written as before issue 12: no start record, no start and end zone counts.
            start_visit: None,
            visits,
            end_visit,
            t_full: t,
        });
    }
    let full_time = agents.iter().map(|a| a.t_full).fold(0.0, f64::max);
    PlanFile {
        format: PLAN_FORMAT.to_string(),
        version: PLAN_VERSION,
        scenario: scenario.model().clone(),
        k: agents.len(),
        seed: scenario.seed(),
        preset: Preset::Paper,
        agents,
        metrics: Metrics {
            full_time,
            top_priority: top,
            priority_time,
            zone_counts,
            start_zone_counts: Vec::new(),
            end_zone_counts: Vec::new(),
            estimated_time: 0.0,
            cluster_cost: 0.0,
            min_separation: None,
            timing_margin: None,
        },
        timing: None,
        replan: None,
    }
}

/// The plan of [`ONE_SENSOR`].
pub fn one_sensor_plan() -> (Scenario, PlanFile) {
    let scenario = Scenario::from_ron_str(ONE_SENSOR).expect("fixture scenario is valid");
    let plan = build_plan(&scenario, &[&["N1"]], BuildOptions::default());
    (scenario, plan)
}

/// The plan of [`TWO_AGENTS`]: agent 0 reads N1 then N2, agent 1 reads N3.
pub fn two_agent_plan() -> (Scenario, PlanFile) {
    let scenario = Scenario::from_ron_str(TWO_AGENTS).expect("fixture scenario is valid");
    let plan = build_plan(
        &scenario,
        &[&["N1", "N2"], &["N3"]],
        BuildOptions::default(),
    );
    (scenario, plan)
}

/// The arc on `circle` from `from` to `to` in its rotation, with as many extra loops as the
/// stay of `needed` seconds requires (none with `skip_loops`).
fn stay_arc(
    circle: &DirectedCircle,
    from: f64,
    to: f64,
    needed: f64,
    speed: f64,
    options: BuildOptions,
) -> datamule_geometry::Arc {
    let direct = circle.sweep_to(from, to);
    let direct_time = direct * circle.radius / speed;
    let period = TAU * circle.radius / speed;
    let loops = if options.skip_loops {
        0.0
    } else {
        ((needed - direct_time) / period).ceil().max(0.0)
    };
    circle.arc(from, direct + loops * TAU)
}

fn loops_of(arc: &datamule_geometry::Arc, circle: &DirectedCircle, from: f64, to: f64) -> u32 {
    ((arc.sweep.abs() - circle.sweep_to(from, to)) / TAU).round() as u32
}
