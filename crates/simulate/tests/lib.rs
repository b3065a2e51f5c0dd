//! The simulator through its public API: exact reproduction without errors, known answers on a
//! hand-built plan, the embedded scenario's plans under delays and speed errors, the policies,
//! determinism and the typed errors.

use std::f64::consts::PI;

use datamule_format::{PlanFile, TimeBuffer, TimingTolerances};
use datamule_simulate::{
    Policy, RunNoise, SEPARATION_TOLERANCE, SimulationError, SimulationParams, run_once, simulate,
};

mod support;

use support::{DATA, one_node_plan, paper_plans};

fn noise(plan: &PlanFile, delay: f64, speed: f64) -> RunNoise {
    let mut noise = RunNoise::none(plan);
    noise.start_delays.fill(delay);
    noise.speed_errors.fill(speed);
    noise
}

#[test]
fn the_one_node_fixture_file_is_current() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/one-node.json");
    let text = one_node_plan().to_json_string();
    if std::env::var_os("DATAMULE_UPDATE_FIXTURES").is_some() {
        std::fs::write(path, &text).expect("write fixture");
    }
    let committed = std::fs::read_to_string(path).expect("fixture checked in");
    assert_eq!(
        committed, text,
        "tests/data/one-node.json is stale: run DATAMULE_UPDATE_FIXTURES=1 cargo test -p datamule-simulate"
    );
}

#[test]
fn no_error_reproduces_the_one_node_plan() {
    let plan = one_node_plan();
    for policy in [Policy::Open, Policy::Reactive, Policy::Resync] {
        let run = run_once(&plan, &RunNoise::none(&plan), policy).expect("runs");
        assert!(run.all_data && run.visits_short == 0, "{policy:?}: {run:?}");
        assert!((run.mission_time - (20.0 + PI)).abs() < 1e-9, "{run:?}");
        assert!(run.max_arrival_offset < 1e-9);
    }
}

#[test]
fn a_delay_across_the_zone_border_leaves_the_node_short_open_loop() {
    // 0.2 s late: N1 is 0.1 rad past the zone-1 border, the read runs at zone 2's rate
    // (2/3 of the base rate) for the half turn of π s; the end node is 0.2 rad away (zone 1).
    let plan = one_node_plan();
    let run = run_once(&plan, &noise(&plan, 0.2, 0.0), Policy::Open).expect("runs");
    let read = 250_000.0 * 2.0 / 3.0 * PI;
    assert_eq!(run.visits_short, 1);
    assert!((run.data_collected - read / DATA).abs() < 1e-12, "{run:?}");
    let mission = 17.7 + PI + read / 250_000.0;
    assert!((run.mission_time - mission).abs() < 1e-9, "{run:?}");
    // 0.05 s late stays in zone 1.
    let run = run_once(&plan, &noise(&plan, 0.05, 0.0), Policy::Open).expect("runs");
    assert_eq!((run.visits_short, run.all_data), (0, true));
}

#[test]
fn a_reactive_robot_loops_once_and_shifts_everything_after() {
    // Zone 2 needs 3.75 s, the half turn gives π: one more loop (2π s), then the end node is
    // again 0.2 rad away and the whole 625 kB uploads in 2.5 s.
    let plan = one_node_plan();
    let run = run_once(&plan, &noise(&plan, 0.2, 0.0), Policy::Reactive).expect("runs");
    assert!(run.all_data && run.visits_short == 0, "{run:?}");
    assert!(
        (run.mission_time - (20.2 + 3.0 * PI)).abs() < 1e-9,
        "{run:?}"
    );
}

#[test]
fn a_fast_node_drifts_across_the_border_during_the_stay() {
    // N1 0.9 % fast from t = 0: the phase grows by 0.009 rad/s, 0.09 rad by the arrival at
    // t = 10 s, and reaches the border (0.1 rad) `crossing` seconds into the stay; the rest of
    // the half turn reads at zone 2's rate.
    let plan = one_node_plan();
    let mut noise = RunNoise::none(&plan);
    noise.node_speed_errors[2] = 0.009; // start nodes, end nodes, sensors: N1 is third
    let run = run_once(&plan, &noise, Policy::Open).expect("runs");
    let crossing = 0.1 / 0.009 - 10.0;
    let read = 250_000.0 * crossing + 250_000.0 * 2.0 / 3.0 * (PI - crossing);
    assert!((run.data_collected - read / DATA).abs() < 1e-9, "{run:?}");
    assert_eq!(run.visits_short, 1);
}

#[test]
fn resync_takes_the_delay_out_of_the_buffer() {
    let mut plan = one_node_plan();
    let late = noise(&plan, 0.2, 0.0);
    // Without buffers resync is open.
    let open = run_once(&plan, &late, Policy::Open).expect("runs");
    assert_eq!(run_once(&plan, &late, Policy::Resync).expect("runs"), open);
    plan.agents[0].visits[0].buffer = Some(TimeBuffer {
        late: 0.5,
        early: 0.5,
    });
    let run = run_once(&plan, &late, Policy::Resync).expect("runs");
    assert!(run.all_data, "{run:?}");
    assert!(run.max_arrival_offset < 1e-9, "{run:?}");
    assert!((run.mission_time - (20.0 + PI)).abs() < 1e-9, "{run:?}");
    // A buffer of 0.05 s leaves it 0.15 s late: still past the border.
    plan.agents[0].visits[0].buffer = Some(TimeBuffer {
        late: 0.05,
        early: 0.05,
    });
    let run = run_once(&plan, &late, Policy::Resync).expect("runs");
    assert_eq!(run.visits_short, 1);
    // 0.15 s late at N1 and at E1 (no buffer on the upload's travel).
    assert!((run.max_arrival_offset - 0.15).abs() < 1e-9, "{run:?}");
}

#[test]
fn every_policy_reproduces_the_paper_plans_without_errors() {
    for plan in paper_plans() {
        for policy in [Policy::Open, Policy::Reactive, Policy::Resync] {
            let summary = simulate(plan, &SimulationParams::new(2).policy(policy))
                .expect("simulates")
                .summary;
            let k = plan.k;
            assert_eq!(summary.runs_all_data, 2, "k = {k} {policy:?}");
            assert_eq!(summary.visits_short, 0, "k = {k} {policy:?}");
            assert_eq!(summary.separation_violations, 0, "k = {k} {policy:?}");
            assert!(
                (summary.mission_time.max - plan.metrics.full_time).abs() < 1e-6
                    && (summary.mission_time.p50 - plan.metrics.full_time).abs() < 1e-6,
                "k = {k} {policy:?}: {:?} against {}",
                summary.mission_time,
                plan.metrics.full_time
            );
            assert!(summary.max_arrival_offset < 1e-6, "k = {k}");
            let kept = plan.metrics.min_separation.expect("k ≥ 2");
            let found = summary.min_separation.expect("k ≥ 2");
            assert!(
                found >= kept - 1e-6 && found <= kept + SEPARATION_TOLERANCE + 1e-6,
                "k = {k} {policy:?}: {found} against the plan's {kept}"
            );
        }
    }
}

#[test]
fn open_loop_with_a_start_delay_leaves_a_few_visits_short() {
    let params = SimulationParams::new(50).start_delay(1.0).seed(1);
    let (mut short, mut visits) = (0, 0);
    for plan in paper_plans() {
        let summary = simulate(plan, &params).expect("simulates").summary;
        short += summary.visits_short;
        visits += summary.visits;
    }
    let share = short as f64 / visits as f64;
    assert!(short > 0 && share < 0.2, "{short} of {visits}");
}

#[test]
fn reactive_reads_everything_under_delay_and_speed_error() {
    let params = SimulationParams::new(50)
        .start_delay(1.0)
        .speed_error(0.01)
        .policy(Policy::Reactive)
        .seed(3);
    for plan in paper_plans() {
        let summary = simulate(plan, &params).expect("simulates").summary;
        assert_eq!(summary.runs_all_data, summary.runs, "k = {}", plan.k);
        assert_eq!(summary.visits_short, 0);
        assert!(summary.mission_time.p50 >= plan.metrics.full_time - 1e-6);
    }
}

#[test]
fn the_same_seed_gives_the_same_bytes() {
    let plan = &paper_plans()[1];
    let params = SimulationParams::new(20)
        .start_delay(1.0)
        .speed_error(0.01)
        .seed(9);
    let once = simulate(plan, &params).expect("simulates");
    let again = simulate(plan, &params).expect("simulates");
    assert_eq!(once.summary_json(), again.summary_json());
    let runs = |s: &datamule_simulate::Simulation| serde_json::to_string(&s.runs).expect("json");
    assert_eq!(runs(&once), runs(&again));
    let other = simulate(plan, &params.seed(10)).expect("simulates");
    assert_ne!(once.runs[0].start_delays, other.runs[0].start_delays);
    assert_ne!(runs(&once), runs(&other));
}

#[test]
fn resync_with_wide_buffers_keeps_the_timetable() {
    // Buffers of 90 % of each travel (both ways) on a real plan: every arrival back on time.
    let mut plan = paper_plans()[1].clone();
    for agent in &mut plan.agents {
        let mut leg_start = agent.start_visit.as_ref().map_or(0.0, |visit| visit.leave);
        let mut stays: Vec<&mut datamule_format::VisitRecord> = agent.visits.iter_mut().collect();
        stays.push(&mut agent.end_visit);
        for visit in stays {
            let travel = visit.arrival - leg_start;
            visit.buffer = Some(TimeBuffer {
                late: 0.9 * travel,
                early: 0.9 * travel,
            });
            leg_start = visit.leave;
        }
    }
    plan.timing = Some(TimingTolerances {
        start_delay_tolerance: 1.0,
        speed_tolerance: 0.01,
        residual: 0.1,
    });
    let params = SimulationParams::new(30)
        .start_delay(1.0)
        .speed_error(0.01)
        .policy(Policy::Resync)
        .seed(4);
    let summary = simulate(&plan, &params).expect("simulates").summary;
    assert_eq!(summary.residual, Some(0.1));
    assert_eq!(summary.runs_outside_residual, Some(0), "{summary:?}");
    assert!(summary.max_arrival_offset <= 0.1, "{summary:?}");
    assert_eq!(summary.runs_all_data, 30, "{summary:?}");
    // Buffers a tenth of a second wide cannot take out a delay of up to 1 s.
    for agent in &mut plan.agents {
        for visit in agent
            .visits
            .iter_mut()
            .chain(std::iter::once(&mut agent.end_visit))
        {
            visit.buffer = Some(TimeBuffer {
                late: 0.01,
                early: 0.01,
            });
        }
    }
    let summary = simulate(&plan, &params).expect("simulates").summary;
    assert!(
        summary.runs_outside_residual.expect("residual") > 0,
        "{summary:?}"
    );
    assert!(summary.max_arrival_offset > 0.1);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let plan = one_node_plan();
    let check =
        |plan: &PlanFile, params: &SimulationParams, expected: &str| match simulate(plan, params) {
            Ok(_) => panic!("{expected}: simulated"),
            Err(error) => assert!(error.to_string().contains(expected), "{error}"),
        };
    let params = SimulationParams::new(1);
    assert_eq!(
        simulate(&plan, &SimulationParams::new(0)).unwrap_err(),
        SimulationError::NoRuns
    );
    check(&plan, &params.start_delay(-1.0), "start delay is -1");
    check(&plan, &params.speed_error(f64::NAN), "speed error is NaN");
    check(
        &plan,
        &params.node_speed_error(1.0),
        "node speed error is 1",
    );
    let mut wrong = plan.clone();
    wrong.agents[0].visits[0].node = "N9".into();
    check(
        &wrong,
        &params,
        "agent 1: sensor node `N9` is not in the plan's scenario",
    );
    let mut wrong = plan.clone();
    wrong.agents[0].end = "S1".into();
    check(&wrong, &params, "agent 1: end node `S1`");
    let mut wrong = plan.clone();
    wrong.scenario.robot.speed = f64::INFINITY;
    check(&wrong, &params, "scenario robot speed is inf");
    let mut wrong = plan.clone();
    wrong.scenario.sensors[0].circle.radius = f64::NAN;
    check(&wrong, &params, "scenario node N1 radius is NaN");
    let mut wrong = plan.clone();
    if let datamule_format::SegmentRecord::Arc { sweep, .. } = &mut wrong.agents[0].segments[1] {
        *sweep = f64::NAN;
    }
    check(&wrong, &params, "agent 1 segment 2: sweep is NaN");
    let mut wrong = plan.clone();
    wrong.agents[0].segments.remove(1);
    check(
        &wrong,
        &params,
        "agent 1: the visit to `N1` is not driven on its circle",
    );
    let mut wrong = plan.clone();
    wrong.agents[0].visits[0].buffer = Some(TimeBuffer {
        late: 11.0,
        early: 0.0,
    });
    check(
        &wrong,
        &params,
        "agent 1: the buffer on the travel into `N1` has late 11 s",
    );
    let short = RunNoise {
        start_delays: vec![],
        ..RunNoise::none(&plan)
    };
    assert!(matches!(
        run_once(&plan, &short, Policy::Open),
        Err(SimulationError::NoiseCount {
            found: 0,
            needed: 1,
            ..
        })
    ));
}
