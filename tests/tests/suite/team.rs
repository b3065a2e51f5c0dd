//! Deployable team plans: every pair of robots kept `robot.min_separation` apart, every path in
//! the field, and the verifier catching each of these when a plan is corrupted.

use datamule::generate::{GenerateParams, generate};
use datamule::{PlanFile, PlanOptions, Preset, Scenario, SegmentRecord, SegmentRole, plan};
use datamule_verify::{Violation, verify_plan};

/// Generated fields in the paper's style, small enough to plan quickly.
fn field(seed: u64) -> Scenario {
    let model = generate(&GenerateParams::new(16, 6, 3).seed(seed).field_size(120.0))
        .expect("generator works");
    Scenario::from_file_model(model).expect("generated scenarios are valid")
}

/// The least distance of two robots the plan reports, and the verifier's verdict.
fn checked(scenario: &Scenario, plan: &PlanFile) -> f64 {
    let report = verify_plan(scenario.model(), plan);
    assert!(report.is_viable(), "{report}");
    plan.metrics.min_separation.expect("more than one robot")
}

#[test]
fn every_plan_keeps_the_robots_apart_and_in_the_field() {
    for seed in 1..=4 {
        let scenario = field(seed);
        let separation = scenario.robot().min_separation;
        assert_eq!(separation, 1.0, "the default");
        for k in 2..=3 {
            let planned = plan(&scenario, &PlanOptions::new(k).seed(seed)).expect("plans");
            let closest = checked(&scenario, &planned);
            assert!(
                closest >= separation - 1e-6,
                "seed {seed} k {k}: {closest} m"
            );
            // Inside the field, checked here on the records themselves.
            let field = scenario.field();
            for record in planned.agents.iter().flat_map(|a| &a.segments) {
                let segment = datamule::record::record_segment(record);
                let rect = field.boundary_rect().expect("on by default");
                assert!(rect.excursion(&segment) <= 1e-9, "{record:?}");
            }
        }
    }
}

#[test]
fn separation_off_lets_robots_meet_and_on_keeps_them_apart() {
    // The embedded scenario with k = 3 under the improved preset has robots 0.17 m apart
    // without separation (both uploading at E1).
    let text =
        datamule::PAPER_SCENARIO.replace("d_safe: 1.0,", "d_safe: 1.0,\n    min_separation: 0.0,");
    let off = Scenario::from_ron_str(&text).expect("valid");
    let on = Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("valid");
    let options = PlanOptions::new(4).seed(2).preset(Preset::Paper);
    let unseparated = plan(&off, &options).expect("plans");
    let separated = plan(&on, &options).expect("plans");
    let closest_off = unseparated.metrics.min_separation.expect("four robots");
    let closest_on = checked(&on, &separated);
    assert!(closest_on >= 1.0 - 1e-6, "{closest_on}");
    assert!(closest_off <= closest_on, "{closest_off} > {closest_on}");
    // Separation only ever delays: never an earlier finish than without it.
    assert!(separated.metrics.full_time >= unseparated.metrics.full_time - 1e-9);
}

/// A plan of the embedded scenario's first two robots, for corrupting.
fn two_robots() -> (Scenario, PlanFile) {
    let scenario = Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("valid");
    let planned = plan(&scenario, &PlanOptions::new(2).seed(2)).expect("plans");
    assert!(verify_plan(scenario.model(), &planned).is_viable());
    (scenario, planned)
}

#[test]
fn robots_moved_together_are_too_close() {
    let (scenario, mut planned) = two_robots();
    // The second robot drives the first one's path: the two coincide from t = 0.
    planned.agents[1].segments = planned.agents[0].segments.clone();
    let report = verify_plan(scenario.model(), &planned);
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            Violation::RobotsTooClose { first: 0, second: 1, distance, .. } if *distance < 1e-9
        )),
        "{report}"
    );
}

#[test]
fn a_segment_pushed_outside_the_field_is_reported() {
    let (scenario, mut planned) = two_robots();
    let (index, _) = planned.agents[0]
        .segments
        .iter()
        .enumerate()
        .find(|(_, s)| s.role() == SegmentRole::Travel && matches!(s, SegmentRecord::Line { .. }))
        .expect("a travel line");
    if let SegmentRecord::Line { to, .. } = &mut planned.agents[0].segments[index] {
        to[0] = -3.0;
    }
    let report = verify_plan(scenario.model(), &planned);
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            Violation::OutsideField { agent: 0, segment, excursion }
                if *segment == index && (*excursion - 3.0).abs() < 1e-9
        )),
        "{report}"
    );
}

#[test]
fn a_loop_removed_is_caught() {
    let (scenario, mut planned) = two_robots();
    // Take a full turn off the longest visit arc (a download loop or a waiting loop).
    let (index, _) = planned.agents[0]
        .segments
        .iter()
        .enumerate()
        .filter(|(_, s)| s.role() == SegmentRole::Visit)
        .max_by(|a, b| {
            let sweep = |s: &SegmentRecord| match s {
                SegmentRecord::Arc { sweep, .. } => sweep.abs(),
                SegmentRecord::Line { .. } => 0.0,
            };
            sweep(a.1).total_cmp(&sweep(b.1))
        })
        .expect("visits");
    match &mut planned.agents[0].segments[index] {
        SegmentRecord::Arc { sweep, .. } if sweep.abs() > std::f64::consts::TAU => {
            *sweep -= sweep.signum() * std::f64::consts::TAU;
        }
        other => panic!("the fixture needs a visit with a loop, got {other:?}"),
    }
    let report = verify_plan(scenario.model(), &planned);
    assert!(!report.is_viable(), "a missing loop must not verify");
}

#[test]
fn a_jog_separates_robots_and_removing_it_is_caught() {
    // The embedded scenario at k = 5, paper preset: one robot swerves by an S-jog (three arcs
    // of radius Rmin) to keep clear of another at the end circle.
    let scenario = Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("valid");
    let planned = plan(&scenario, &PlanOptions::new(5)).expect("plans");
    let closest = checked(&scenario, &planned);
    assert!(closest >= 1.0 - 1e-6, "{closest}");
    let (agent, first) = planned
        .agents
        .iter()
        .enumerate()
        .find_map(|(agent, a)| {
            let first = a
                .segments
                .iter()
                .position(|s| s.role() == SegmentRole::Jog)?;
            Some((agent, first))
        })
        .expect("the fixture needs a jog");
    let jog = &planned.agents[agent].segments[first..first + 3];
    assert!(jog.iter().all(|s| matches!(
        s,
        SegmentRecord::Arc { radius, .. } if (*radius - scenario.r_min()).abs() < 1e-9
    )));
    // Driving the chord instead, on the same clock, is too short for the time it takes.
    let mut shortcut = planned.clone();
    let start = datamule::record::record_segment(&jog[0])
        .start_pose()
        .position;
    let end = datamule::record::record_segment(&jog[2])
        .end_pose()
        .position;
    let chord = SegmentRecord::Line {
        role: SegmentRole::Travel,
        from: start.to_array(),
        to: end.to_array(),
        start_time: jog[0].start_time(),
        end_time: jog[2].end_time(),
    };
    shortcut.agents[agent]
        .segments
        .splice(first..first + 3, [chord]);
    let report = verify_plan(scenario.model(), &shortcut);
    assert!(!report.is_viable(), "a jog removed must not verify");
}
