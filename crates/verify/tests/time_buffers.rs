//! Issue 29: the verifier's time-buffer checks on hand-built plans (no planner): a viable plan
//! with tolerances, and mutations that each break one rule of docs/model.md "Time buffers".
//!
//! The fixture: robots on a straight lane `y = base − 4`, start circle at `x = 20`, one
//! sensor at `x = 80`, the end circle at `x = 140` (all radius `Rmin` = 4, counter-clockwise,
//! so every leg is the circles' lower tangent), an S-jog on each leg, one loop on the sensor,
//! a 4 s upload. Data 1 MB: zone 2 reads it in 6 s, zone 3 in 8 s, one loop lasts 2π s.

use std::f64::consts::{FRAC_PI_2, TAU};

use datamule_format::{
    AgentPlan, Metrics, PLAN_FORMAT, PLAN_VERSION, PlanFile, Preset, ScenarioFile, SegmentRecord,
    SegmentRole, TimeBuffer, TimingTolerances, VisitRecord,
};
use datamule_verify::checks::jogs::{jog_arcs, jog_extra};
use datamule_verify::path::Segment;
use datamule_verify::{VerifyReport, Violation, verify_plan};
use glam::DVec2;

const SPEED: f64 = 4.0;
const R: f64 = 4.0;
const DATA: f64 = 1e6;
const BASE_RATE: f64 = 250_000.0;
const D: f64 = 1.0;
const E: f64 = 0.01;
const RHO: f64 = 0.1;

/// What to build.
#[derive(Debug, Clone)]
struct Params {
    /// The circles' centre height of the first robot's lane.
    base: f64,
    /// Further lanes (a second robot), offset in `y` from the first.
    lanes: Vec<f64>,
    /// First turns of the jogs on leg 1 and leg 2 (`None`: no jog).
    jogs: [Option<f64>; 2],
    /// The jogs' sense (`+1` to the left of the travel).
    side: f64,
    /// The planned robot–node chord at the sensor, metres.
    chord: f64,
    /// Write timing tolerances (scenario, timing block, buffers).
    tolerances: bool,
    /// A point obstacle.
    obstacle: Option<[f64; 2]>,
    /// Field height.
    height: f64,
    /// How far along leg 1 its jog starts, metres.
    jog_at: f64,
    /// Data on the start nodes (read during one loop of the start circle) and the chord to the
    /// start node then.
    start: Option<(f64, f64)>,
    /// The planned robot–node chord at the end node, metres.
    end_chord: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            base: 50.0,
            lanes: Vec::new(),
            jogs: [Some(1.3), Some(0.75)],
            side: 1.0,
            chord: 5.0,
            tolerances: true,
            obstacle: None,
            height: 100.0,
            jog_at: 20.0,
            start: None,
            end_chord: 0.0,
        }
    }
}

/// Appends timed segments at speed `SPEED`.
struct Path {
    t: f64,
    segments: Vec<SegmentRecord>,
}

impl Path {
    fn line(&mut self, from: DVec2, to: DVec2, role: SegmentRole) {
        let start_time = self.t;
        self.t += from.distance(to) / SPEED;
        self.segments.push(SegmentRecord::Line {
            role,
            from: from.to_array(),
            to: to.to_array(),
            start_time,
            end_time: self.t,
        });
    }

    fn arc(&mut self, center: DVec2, start_angle: f64, sweep: f64, radius: f64, role: SegmentRole) {
        let start_time = self.t;
        self.t += radius * sweep.abs() / SPEED;
        self.segments.push(SegmentRecord::Arc {
            role,
            center: center.to_array(),
            radius,
            start_angle,
            sweep,
            start_time,
            end_time: self.t,
        });
    }

    /// A leg along `y` from `x0` to `x1` with a jog of first turn `turn` starting `at` metres
    /// in; returns the jog's extra length.
    fn leg(&mut self, y: f64, x0: f64, x1: f64, turn: Option<f64>, side: f64, at: f64) -> f64 {
        let from = DVec2::new(x0, y);
        let to = DVec2::new(x1, y);
        let Some(turn) = turn else {
            self.line(from, to, SegmentRole::Travel);
            return 0.0;
        };
        let enter = DVec2::new(x0 + at, y);
        self.line(from, enter, SegmentRole::Travel);
        let mut end = enter;
        for arc in jog_arcs(enter, 0.0, R, turn, side) {
            self.arc(arc.center, arc.start_angle, arc.sweep, R, SegmentRole::Jog);
            end = Segment::Arc(arc).end_pose().position;
        }
        // The arcs end on the lane up to rounding; the line starts where they end (none when
        // the jog is flush with the end).
        if end.distance(to) > 1e-9 {
            self.line(end, to, SegmentRole::Travel);
        } else if let Some(SegmentRecord::Arc { end_time, .. }) = self.segments.last_mut() {
            *end_time = self.t;
        }
        jog_extra(R, turn)
    }
}

fn zone_rate(chord: f64) -> (u8, f64) {
    if chord <= R {
        (1, BASE_RATE)
    } else if chord <= 1.5 * R {
        (2, BASE_RATE * 2.0 / 3.0)
    } else {
        (3, BASE_RATE / 2.0)
    }
}

fn record(node: &str, arrival: f64, leave: f64, chord: f64, data: f64, loops: u32) -> VisitRecord {
    let (zone, rate) = zone_rate(chord);
    VisitRecord {
        node: node.into(),
        arrival,
        leave,
        arrival_angle: -FRAC_PI_2,
        distance: chord,
        zone,
        rate,
        data,
        download_time: data / rate,
        loops,
        buffer: None,
    }
}

/// The scenario and a viable plan for it.
fn build(params: &Params) -> (ScenarioFile, PlanFile) {
    let phase = 2.0 * (params.chord / (2.0 * R)).asin();
    let mut lanes = vec![0.0];
    lanes.extend(&params.lanes);
    let mut agents = Vec::new();
    let (mut starts, mut ends, mut sensors) = (String::new(), String::new(), String::new());
    let mut priority_time: f64 = 0.0;
    let mut full_time: f64 = 0.0;
    let mut zone_counts = vec![0_u32; 7];
    for (index, offset) in lanes.iter().enumerate() {
        let centre = params.base + offset;
        let y = centre - R;
        let number = index + 1;
        let mut path = Path {
            t: 0.0,
            segments: Vec::new(),
        };
        let (start_data, start_chord) = params.start.unwrap_or((0.0, 0.0));
        if start_data > 0.0 {
            path.arc(
                DVec2::new(20.0, centre),
                -FRAC_PI_2,
                TAU,
                R,
                SegmentRole::Start,
            );
        }
        let start_phase = 2.0 * (start_chord / (2.0 * R)).asin();
        let extra1 = path.leg(y, 20.0, 80.0, params.jogs[0], params.side, params.jog_at);
        let a1 = path.t;
        path.arc(
            DVec2::new(80.0, centre),
            -FRAC_PI_2,
            TAU,
            R,
            SegmentRole::Visit,
        );
        let l1 = path.t;
        let extra2 = path.leg(y, 80.0, 140.0, params.jogs[1], params.side, 20.0);
        let a2 = path.t;
        // With tolerances the upload lasts `ρ` longer: a robot that joins the circle up to `ρ`
        // late still ends it by `t_full`.
        let upload = (DATA + start_data) / zone_rate(params.end_chord).1
            + if params.tolerances { RHO } else { 0.0 };
        path.arc(
            DVec2::new(140.0, centre),
            -FRAC_PI_2,
            upload * SPEED / R,
            R,
            SegmentRole::Upload,
        );
        let t_full = path.t;
        // The sensor is `phase` behind the robot when it arrives; the end node beside it.
        let sensor_angle = -FRAC_PI_2 - phase - SPEED / R * a1;
        let end_phase = 2.0 * (params.end_chord / (2.0 * R)).asin();
        let end_angle = -FRAC_PI_2 - end_phase - SPEED / R * a2;
        starts.push_str(&format!(
            "(id: \"S{number}\", center: (20.0, {centre:?}), radius: 4.0, rotation: ccw, start_angle: {:?}, initial_angle: {:?}, data: {start_data:?}),",
            -FRAC_PI_2,
            -FRAC_PI_2 - start_phase
        ));
        ends.push_str(&format!(
            "(id: \"E{number}\", center: (140.0, {centre:?}), radius: 4.0, rotation: ccw, initial_angle: {end_angle:?}),"
        ));
        sensors.push_str(&format!(
            "(id: \"N{number}\", center: (80.0, {centre:?}), radius: 4.0, rotation: ccw, initial_angle: {sensor_angle:?}, data: {DATA:?}),"
        ));
        let mut visit = record(&format!("N{number}"), a1, l1, params.chord, DATA, 1);
        let mut end_visit = record(
            &format!("E{number}"),
            a2,
            t_full,
            params.end_chord,
            DATA + start_data,
            (upload * SPEED / R / TAU).floor() as u32,
        );
        if params.tolerances {
            let fastest = SPEED * (1.0 + E);
            visit.buffer = Some(TimeBuffer {
                late: extra1 / fastest,
                early: a1 * E / (1.0 + E),
            });
            end_visit.buffer = Some(TimeBuffer {
                late: extra2 / fastest,
                early: (a2 - a1) * E / (1.0 + E),
            });
        }
        priority_time = priority_time.max(a1 + visit.download_time);
        full_time = full_time.max(t_full);
        zone_counts[usize::from(visit.zone) - 1] += 1;
        agents.push(AgentPlan {
            agent: index,
            start: format!("S{number}"),
            end: format!("E{number}"),
            sequence: vec![format!("N{number}")],
            estimated_time: 0.0,
            segments: path.segments,
            start_visit: None,
            visits: vec![visit],
            end_visit,
            t_full,
        });
    }
    let robot = if params.tolerances {
        format!(
            "robot: (start_delay_tolerance: {D:?}, speed_tolerance: {E:?}, timing_residual: {RHO:?}),"
        )
    } else {
        String::new()
    };
    let obstacles = params.obstacle.map_or(String::new(), |[x, y]| {
        format!("obstacles: [(vertices: [({x:?}, {y:?})])],")
    });
    let text = format!(
        "(field: (width: 200.0, height: {:?}), {robot} agents: [{starts}], end_nodes: [{ends}], \
         sensors: [{sensors}], {obstacles})",
        params.height
    );
    let scenario = ScenarioFile::from_ron_str(&text, "<fixture>").expect("fixture parses");
    let plan = PlanFile {
        format: PLAN_FORMAT.into(),
        version: PLAN_VERSION,
        scenario: scenario.clone(),
        k: agents.len(),
        seed: 0,
        preset: Preset::Paper,
        agents,
        metrics: Metrics {
            full_time,
            top_priority: 1,
            priority_time,
            zone_counts,
            start_zone_counts: Vec::new(),
            end_zone_counts: Vec::new(),
            estimated_time: 0.0,
            cluster_cost: 0.0,
            min_separation: None,
            timing_margin: None,
        },
        timing: params.tolerances.then_some(TimingTolerances {
            start_delay_tolerance: D,
            speed_tolerance: E,
            residual: RHO,
        }),
        replan: None,
    };
    (scenario, plan)
}

fn verify(scenario: &ScenarioFile, plan: &PlanFile) -> VerifyReport {
    verify_plan(scenario, plan)
}

fn viable(params: &Params) -> (ScenarioFile, PlanFile) {
    let (scenario, plan) = build(params);
    let report = verify(&scenario, &plan);
    assert!(report.is_viable(), "{params:?}:\n{report}");
    (scenario, plan)
}

/// The only violations are those `expected` accepts, and there is at least one.
fn only(report: &VerifyReport, expected: impl Fn(&Violation) -> bool) {
    assert!(
        !report.is_viable(),
        "expected a violation, got a viable plan"
    );
    for violation in &report.violations {
        assert!(
            expected(violation),
            "unexpected violation: {violation}\n{report}"
        );
    }
}

#[test]
fn the_fixture_is_viable_with_and_without_tolerances() {
    viable(&Params::default());
    viable(&Params {
        tolerances: false,
        ..Params::default()
    });
    // Without tolerances neither jogs nor buffers are needed.
    viable(&Params {
        tolerances: false,
        jogs: [None, None],
        ..Params::default()
    });
    // The jogs to the right.
    viable(&Params {
        side: -1.0,
        ..Params::default()
    });
}

#[test]
fn a_late_buffer_beyond_the_jog_is_caught() {
    let (scenario, mut plan) = viable(&Params::default());
    let buffer = plan.agents[0].visits[0].buffer.as_mut().unwrap();
    buffer.late += 0.05;
    only(
        &verify(&scenario, &plan),
        |v| matches!(v, Violation::BufferExceedsJog { agent: 0, node, .. } if node == "N1"),
    );
}

#[test]
fn a_buffer_below_the_rule_leaves_its_stay_a_wider_window() {
    // Without its late buffer the first leg carries the start delay into N1 (and, the next
    // buffer covering only its own leg, on to the upload): the stays there must then survive
    // a robot up to a second late, and they were timed for 0.1 s.
    let (scenario, mut plan) = viable(&Params::default());
    plan.agents[0].visits[0].buffer.as_mut().unwrap().late = 0.0;
    let report = verify(&scenario, &plan);
    only(&report, |v| matches!(v, Violation::StayNotRobust { .. }));
    assert!(
        report.violations.iter().any(
            |v| matches!(v, Violation::StayNotRobust { what: "stay", node, .. } if node == "N1")
        )
    );
    // Half the early buffer into the end circle: the upload must then survive an earlier
    // arrival than it was timed for.
    let (scenario, mut plan) = viable(&Params::default());
    let buffer = plan.agents[0].end_visit.buffer.as_mut().unwrap();
    buffer.early *= 0.5;
    only(
        &verify(&scenario, &plan),
        |v| matches!(v, Violation::StayNotRobust { what: "upload", node, .. } if node == "E1"),
    );
    // No buffer at all into the end circle: the same.
    let (scenario, mut plan) = viable(&Params::default());
    plan.agents[0].end_visit.buffer = None;
    only(
        &verify(&scenario, &plan),
        |v| matches!(v, Violation::StayNotRobust { what: "upload", node, .. } if node == "E1"),
    );
}

#[test]
fn a_removed_or_shortened_jog_is_caught() {
    let (_, with_jog) = viable(&Params::default());
    let buffers: Vec<_> = [
        with_jog.agents[0].visits[0].buffer,
        with_jog.agents[0].end_visit.buffer,
    ]
    .to_vec();
    // The same buffers on a plan whose second leg has no jog.
    let (scenario, mut plan) = build(&Params {
        jogs: [Some(1.3), None],
        ..Params::default()
    });
    plan.agents[0].end_visit.buffer = buffers[1];
    only(
        &verify(&scenario, &plan),
        |v| matches!(v, Violation::BufferWithoutJog { node, .. } if node == "E1"),
    );
    // A shorter first jog, buffers as before: the late buffer exceeds it.
    let (scenario, mut plan) = build(&Params {
        jogs: [Some(1.2), Some(0.75)],
        ..Params::default()
    });
    plan.agents[0].visits[0].buffer = buffers[0];
    only(
        &verify(&scenario, &plan),
        |v| matches!(v, Violation::BufferExceedsJog { node, .. } if node == "N1"),
    );
    // A jog too small for the rule, its buffer all it can give: the rest is carried into N1,
    // whose stay was timed without it.
    let (scenario, plan) = build(&Params {
        jogs: [Some(1.0), Some(0.75)],
        ..Params::default()
    });
    let report = verify(&scenario, &plan);
    only(&report, |v| matches!(v, Violation::StayNotRobust { .. }));
    assert!(
        report
            .violations
            .iter()
            .any(|v| matches!(v, Violation::StayNotRobust { node, .. } if node == "N1"))
    );
}

#[test]
fn a_phase_next_to_a_zone_border_needs_a_longer_stay() {
    // 5.9 m is in zone 2 (6 s, one loop of 2π s suffices), but a robot 0.1 s off and 1 %
    // slow reaches zone 3 (8 s).
    let params = Params {
        chord: 5.9,
        ..Params::default()
    };
    let (scenario, plan) = build(&params);
    let report = verify(&scenario, &plan);
    only(&report, |v| {
        matches!(v, Violation::StayNotRobust { agent: 0, node, what: "stay", stay, required }
            if node == "N1" && (*stay - TAU).abs() < 1e-6 && (*required - 8.08).abs() < 1e-6)
    });
    assert!(report.violations[0].to_string().contains("agent 1 node N1"));
    // The same plan without tolerances passes the contact check.
    viable(&Params {
        tolerances: false,
        ..params
    });
}

#[test]
fn a_timing_block_that_disagrees_is_caught() {
    let (scenario, mut plan) = viable(&Params::default());
    plan.timing.as_mut().unwrap().speed_tolerance = 0.02;
    only(&verify(&scenario, &plan), |v| {
        matches!(v, Violation::TimingClaimMismatch { .. })
    });
    plan.timing = None;
    only(
        &verify(&scenario, &plan),
        |v| matches!(v, Violation::TimingClaimMismatch { reported, .. } if reported == "absent"),
    );
    // A timing block on a scenario without tolerances.
    let (scenario, mut plan) = viable(&Params {
        tolerances: false,
        ..Params::default()
    });
    plan.timing = Some(TimingTolerances {
        start_delay_tolerance: D,
        speed_tolerance: E,
        residual: RHO,
    });
    only(
        &verify(&scenario, &plan),
        |v| matches!(v, Violation::TimingClaimMismatch { expected, .. } if expected == "none"),
    );
}

#[test]
fn a_grown_jog_into_a_hull_or_out_of_the_field_is_caught() {
    let params = Params::default();
    let turn = params.jogs[0].unwrap();
    // The first jog's peak, 20 + 2r sin θ along the lane: a point obstacle whose hull (a
    // disc of radius Rmin) clears it by 0.1 m.
    let peak = DVec2::new(
        40.0 + 2.0 * R * turn.sin(),
        params.base - R + 2.0 * R * (1.0 - turn.cos()),
    );
    let blocked = Params {
        obstacle: Some([peak.x, peak.y + R + 0.1]),
        ..params.clone()
    };
    let (scenario, plan) = build(&blocked);
    only(&verify(&scenario, &plan), |v| {
        matches!(v, Violation::JogNotRealizable { segment: 1, node, reason, .. }
            if node == "N1" && reason.contains("safety hull of obstacle 1"))
    });
    // The same plan without tolerances is viable (the jog itself clears the hull).
    viable(&Params {
        tolerances: false,
        ..blocked
    });
    // A lane near the field's lower edge, jogs to the right: the first jog reaches 0.14 m
    // above it, grown it would leave the field.
    let low = Params {
        base: 10.0,
        side: -1.0,
        ..params
    };
    let (scenario, plan) = build(&low);
    only(&verify(&scenario, &plan), |v| {
        matches!(v, Violation::JogNotRealizable { node, reason, .. }
            if node == "N1" && reason.contains("leaves the field"))
    });
    viable(&Params {
        tolerances: false,
        ..low
    });
}

#[test]
fn a_grown_jog_needs_line_on_both_sides_and_a_turn_below_0_9_pi() {
    // θ = 2.8 adds 39.4 m; the growth (about 1 m) needs a first turn past 0.9 π.
    let (scenario, plan) = build(&Params {
        jogs: [Some(2.8), Some(0.75)],
        ..Params::default()
    });
    only(&verify(&scenario, &plan), |v| {
        matches!(v, Violation::JogNotRealizable { node, reason, .. }
            if node == "N1" && reason.contains("0.9π"))
    });
    // The first jog flush with the end of its line (it rejoins the lane on the sensor's
    // circle; to the right, so its last arc is not on that circle): grown in place it needs
    // line beyond the circle.
    let turn: f64 = 1.3;
    let flush = Params {
        jog_at: 60.0 - 4.0 * R * turn.sin(),
        side: -1.0,
        ..Params::default()
    };
    let (scenario, plan) = build(&flush);
    only(&verify(&scenario, &plan), |v| {
        matches!(v, Violation::JogNotRealizable { node, reason, .. }
            if node == "N1" && reason.contains("of line on each side"))
    });
    viable(&Params {
        tolerances: false,
        ..flush
    });
}

#[test]
fn robots_need_room_for_their_slack() {
    // Two lanes 10 m apart, the robots side by side all the way: 10 m is far more than the
    // 1 m separation, but each robot may be about 1.3 s (5 m) off on its first leg.
    let near = Params {
        lanes: vec![10.0],
        ..Params::default()
    };
    let (scenario, plan) = build(&near);
    let report = verify(&scenario, &plan);
    only(&report, |v| {
        matches!(v, Violation::RobotsTooCloseForTolerances { first: 0, second: 1, distance, required, .. }
            if (*distance - 10.0).abs() < 1e-6 && *required > 10.0)
    });
    assert!(report.violations[0].to_string().contains("agents 1 and 2"));
    viable(&Params {
        tolerances: false,
        ..near
    });
    viable(&Params {
        lanes: vec![30.0],
        ..Params::default()
    });
}

#[test]
fn the_start_stay_is_timed_with_the_start_delay() {
    // 1 MB on the start node, read over one loop (2π s) at the start: in zone 1 at the node
    // (4 s, and 1 s late it is still in zone 1), but from 3.5 m a robot 1 s late reaches zone 3.
    viable(&Params {
        start: Some((DATA, 0.0)),
        ..Params::default()
    });
    let far = Params {
        start: Some((DATA, 3.5)),
        ..Params::default()
    };
    let (scenario, plan) = build(&far);
    only(
        &verify(&scenario, &plan),
        |v| matches!(v, Violation::StayNotRobust { node, what: "stay", .. } if node == "S1"),
    );
    viable(&Params {
        tolerances: false,
        ..far
    });
}

#[test]
fn the_upload_is_timed_from_its_arrival() {
    // 3.9 m from the end node is zone 1 (4 s), 0.14 rad later it is zone 2 (6 s): the plan's
    // 4.1 s upload (4 s and the residual) is too short for a robot within the tolerances.
    let near_border = Params {
        end_chord: 3.9,
        ..Params::default()
    };
    let (scenario, plan) = build(&near_border);
    only(&verify(&scenario, &plan), |v| {
        matches!(v, Violation::StayNotRobust { node, what: "upload", stay, required, .. }
            if node == "E1" && (*stay - 4.1).abs() < 1e-6 && (*required - 6.1).abs() < 1e-6)
    });
    viable(&Params {
        tolerances: false,
        ..near_border
    });
}
