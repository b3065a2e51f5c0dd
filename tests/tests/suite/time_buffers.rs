//! Plans with time buffers (issue 29) across the planner, the verifier and the simulator: a
//! plan made for start delays up to 1 s and ±1 % of speed is accepted by the independent
//! verifier, and the simulator (an execution model of its own) drives it with such errors
//! under the `resync` policy without a short visit or two robots too close; the same scenario
//! planned without tolerances does not survive them.

use datamule::{PlanFile, PlanOptions, Preset, Scenario};
use datamule_simulate::{Policy, SimulationParams, SimulationSummary, simulate};
use datamule_verify::{Violation, verify_plan_self};

/// The embedded scenario with `robot.start_delay_tolerance = 1` and `speed_tolerance = 0.01`.
fn tolerant() -> Scenario {
    let plain = Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("the paper scenario");
    let mut model = plain.model().clone();
    model.robot.start_delay_tolerance = 1.0;
    model.robot.speed_tolerance = 0.01;
    Scenario::from_file_model(model).expect("valid tolerances")
}

fn plan(scenario: &Scenario, k: usize) -> PlanFile {
    let options = PlanOptions::new(k)
        .seed(scenario.seed())
        .preset(Preset::Paper);
    datamule::plan(scenario, &options).expect("plans")
}

fn resync(plan: &PlanFile, runs: usize) -> SimulationSummary {
    let params = SimulationParams::new(runs)
        .start_delay(1.0)
        .speed_error(0.01)
        .policy(Policy::Resync)
        .seed(7);
    simulate(plan, &params).expect("simulates").summary
}

#[test]
fn buffered_plans_survive_the_errors_they_were_made_for_and_plain_ones_do_not() {
    let scenario = tolerant();
    let plain = Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("the paper scenario");
    for k in [2, 4] {
        let buffered = plan(&scenario, k);
        let report = verify_plan_self(&buffered);
        assert!(report.is_viable(), "k = {k}: {report}");
        let timing = buffered.timing.expect("the plan states its tolerances");
        assert_eq!(
            (
                timing.start_delay_tolerance,
                timing.speed_tolerance,
                timing.residual
            ),
            (1.0, 0.01, datamule::format::DEFAULT_TIMING_RESIDUAL)
        );
        for agent in &buffered.agents {
            let visits = agent.visits.iter().chain([&agent.end_visit]);
            assert!(
                visits.clone().all(|visit| visit.buffer.is_some()),
                "k = {k}"
            );
            // Every buffer is one the robot can use: late is what the leg's jog gives.
            assert!(
                visits
                    .clone()
                    .any(|visit| visit.buffer.is_some_and(|b| b.late > 0.0))
            );
        }
        let summary = resync(&buffered, 200);
        assert_eq!(summary.runs_all_data, 200, "k = {k}: {summary:?}");
        assert_eq!(summary.separation_violations, 0, "k = {k}: {summary:?}");
        // Open loop, every robot within the residual of its timetable: no visit is short.
        let open = SimulationParams::new(200)
            .start_delay(timing.residual)
            .policy(Policy::Open)
            .seed(7);
        let open = simulate(&buffered, &open).expect("simulates").summary;
        assert_eq!(open.visits_short, 0, "k = {k}: {open:?}");
        // Without tolerances the same errors leave visits short even with `resync` (the plan
        // has no buffers to use).
        let unbuffered = plan(&plain, k);
        assert!(unbuffered.timing.is_none());
        let summary = resync(&unbuffered, 200);
        assert!(summary.runs_all_data < 200, "k = {k}: {summary:?}");
    }
}

#[test]
fn the_verifier_rejects_a_buffered_plan_that_breaks_its_promise() {
    let buffered = plan(&tolerant(), 3);
    assert!(verify_plan_self(&buffered).is_viable());
    // No late buffer into the first visit: the start delay reaches that stay, timed for 0.1 s.
    let mut cut = buffered.clone();
    cut.agents[0].visits[0].buffer = None;
    let report = verify_plan_self(&cut);
    assert!(
        report
            .violations
            .iter()
            .any(|v| matches!(v, Violation::StayNotRobust { agent: 0, .. })),
        "{report}"
    );
    // A timing block that promises more than the scenario was planned for.
    let mut bold = buffered.clone();
    bold.timing.as_mut().expect("stated").start_delay_tolerance = 2.0;
    let report = verify_plan_self(&bold);
    assert!(
        report
            .violations
            .iter()
            .any(|v| matches!(v, Violation::TimingClaimMismatch { .. })),
        "{report}"
    );
    // A late buffer beyond what the jog can give.
    let mut greedy = buffered;
    let buffer = greedy.agents[1].visits[2]
        .buffer
        .as_mut()
        .expect("buffered");
    buffer.late += 1.0;
    let report = verify_plan_self(&greedy);
    assert!(
        report
            .violations
            .iter()
            .any(|v| matches!(v, Violation::BufferExceedsJog { agent: 1, .. })),
        "{report}"
    );
}
