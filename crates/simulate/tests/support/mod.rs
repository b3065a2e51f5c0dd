//! Plans for the tests: a hand-built one-node plan whose answers are known in closed form, and
//! the embedded paper scenario's plans (planned once per test binary).

use std::f64::consts::PI;
use std::sync::OnceLock;

use datamule_format::{
    AgentPlan, Metrics, PLAN_FORMAT, PLAN_VERSION, PlanFile, Preset, ScenarioFile, SegmentRecord,
    SegmentRole, VisitRecord,
};

/// The planned phase of N1 against the robot at arrival: zone 1, 0.1 rad short of the border
/// (the chord is 4 m = `Rmin` at π/3).
pub const PHASE: f64 = PI / 3.0 - 0.1;
/// N1's data: 2.5 s at the base rate, 3.75 s at zone 2's.
pub const DATA: f64 = 625_000.0;

const SCENARIO: &str = r#"(
    name: "one node",
    field: (width: 100.0, height: 60.0),
    agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
    end_nodes: [(id: "E1", center: (20.0, 18.0), radius: 4.0, rotation: cw)],
    sensors: [(id: "N1", center: (50.0, 10.0), radius: 4.0, rotation: ccw, data: 625000.0)],
)"#;

fn visit(node: &str, arrival: f64, leave: f64, distance: f64, data: f64) -> VisitRecord {
    VisitRecord {
        node: node.into(),
        arrival,
        leave,
        arrival_angle: 1.5 * PI,
        distance,
        zone: 1,
        rate: 250_000.0,
        data,
        download_time: data / 250_000.0,
        loops: 0,
        buffer: None,
    }
}

/// One robot (v = 4 m/s, so 1 rad/s on every 4 m circle): from the bottom of S1 straight to
/// the bottom of N1 (40 m, t = 10 s), half a turn on N1 (π s; the node 0.1 rad short of the
/// zone-1 border ahead of it), straight on to the bottom of E1 (30 m) and 2.5 s of upload
/// with the end node beside it. A start delay `d` moves N1's phase by `d` rad: past 0.1 s the
/// read is in zone 2 and takes 3.75 s, longer than the half turn.
pub fn one_node_plan() -> PlanFile {
    let mut scenario = ScenarioFile::from_ron_str(SCENARIO, "one node").expect("fixture scenario");
    let arrive_end = 17.5 + PI;
    scenario.agents[0].circle.angle = 1.5 * PI;
    scenario.sensors[0].circle.angle = (1.5 * PI + PHASE - 10.0).rem_euclid(2.0 * PI);
    scenario.end_nodes[0].circle.angle = (1.5 * PI + arrive_end).rem_euclid(2.0 * PI);
    let line = |from: [f64; 2], to: [f64; 2], start_time: f64, end_time: f64| SegmentRecord::Line {
        role: SegmentRole::Travel,
        from,
        to,
        start_time,
        end_time,
    };
    let arc =
        |role, center: [f64; 2], sweep: f64, start_time: f64, end_time: f64| SegmentRecord::Arc {
            role,
            center,
            radius: 4.0,
            start_angle: 1.5 * PI,
            sweep,
            start_time,
            end_time,
        };
    let t_full = arrive_end + 2.5;
    let segments = vec![
        line([10.0, 6.0], [50.0, 6.0], 0.0, 10.0),
        arc(SegmentRole::Visit, [50.0, 10.0], PI, 10.0, 10.0 + PI),
        line([50.0, 14.0], [20.0, 14.0], 10.0 + PI, arrive_end),
        arc(SegmentRole::Upload, [20.0, 18.0], -2.5, arrive_end, t_full),
    ];
    let chord = 8.0 * (0.5 * PHASE).sin();
    let agent = AgentPlan {
        agent: 0,
        start: "S1".into(),
        end: "E1".into(),
        sequence: vec!["N1".into()],
        estimated_time: t_full,
        segments,
        start_visit: Some(visit("S1", 0.0, 0.0, 0.0, 0.0)),
        visits: vec![visit("N1", 10.0, 10.0 + PI, chord, DATA)],
        end_visit: visit("E1", arrive_end, t_full, 0.0, DATA),
        t_full,
    };
    PlanFile {
        format: PLAN_FORMAT.into(),
        version: PLAN_VERSION,
        scenario,
        k: 1,
        seed: 0,
        preset: Preset::Paper,
        agents: vec![agent],
        metrics: Metrics {
            full_time: t_full,
            top_priority: 1,
            priority_time: 12.5,
            zone_counts: vec![1, 0, 0, 0, 0, 0, 0],
            start_zone_counts: vec![1, 0, 0, 0, 0, 0, 0],
            end_zone_counts: vec![1, 0, 0, 0, 0, 0, 0],
            estimated_time: t_full,
            cluster_cost: 0.0,
            min_separation: None,
            timing_margin: None,
        },
        timing: None,
        replan: None,
    }
}

/// The embedded paper scenario's paper-preset plans for k = 2..5 (its seed, 2), planned once.
pub fn paper_plans() -> &'static [PlanFile] {
    static PLANS: OnceLock<Vec<PlanFile>> = OnceLock::new();
    PLANS.get_or_init(|| {
        let scenario = datamule::Scenario::from_ron_str(datamule::PAPER_SCENARIO)
            .expect("embedded scenario is valid");
        let seed = scenario.seed();
        std::thread::scope(|scope| {
            let handles: Vec<_> = (2..=5)
                .map(|k| {
                    let scenario = &scenario;
                    scope.spawn(move || {
                        datamule::plan(scenario, &datamule::PlanOptions::new(k).seed(seed))
                            .expect("the embedded scenario plans")
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|handle| handle.join().expect("planning thread"))
                .collect()
        })
    })
}
