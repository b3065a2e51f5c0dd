//! Issue 12, part 3: a start node is a moving node (Assumption 1 covers all `n'` nodes) that may
//! hold data. The robot reads it on the start circle at the rate of their fixed distance before
//! it leaves, the plan records the read, the verifier re-derives it, and the bounds hold.

use datamule::bounds::exact::exact_optimum;
use datamule::bounds::lower_bound;
use datamule::bounds::model_bound;
use datamule::format::{PlanFile, ScenarioError, ScenarioFile, ScenarioProblem, SegmentRole};
use datamule::{PlanOptions, Preset, Scenario};
use datamule_verify::{Violation, verify_plan};

/// `scenarios/start-data.ron`: the start node 1.35 rad ahead of its robot on a 4 m circle
/// (chord 5.0 m, zone 2), holding 1.5 MB; one sensor N1 with 0.5 MB.
const START_DATA: &str = include_str!("../../../scenarios/start-data.ron");

/// The start node's data in `START_DATA`, bytes.
const START_BYTES: f64 = 1_500_000.0;

fn scenario() -> Scenario {
    Scenario::from_ron_str(START_DATA).expect("scenarios/start-data.ron is valid")
}

fn plan(scenario: &Scenario, preset: Preset) -> PlanFile {
    datamule::plan(scenario, &PlanOptions::new(1).preset(preset)).expect("plans")
}

#[test]
fn a_start_node_in_zone_2_is_read_before_the_robot_leaves() {
    let scenario = scenario();
    let zone_2 = scenario.rate().zone_by_index(2).expect("seven zones").rate;
    for preset in [Preset::Paper, Preset::Improved] {
        let plan = plan(&scenario, preset);
        let report = verify_plan(scenario.model(), &plan);
        assert!(report.is_viable(), "{preset:?}: {report}");
        let agent = &plan.agents[0];
        let start = agent
            .start_visit
            .as_ref()
            .expect("the start stay is recorded");
        let chord = 2.0 * 4.0 * (0.5 * 1.35_f64).sin();
        assert!((start.distance - chord).abs() < 1e-9, "{}", start.distance);
        assert_eq!(
            (start.zone, start.rate, start.data),
            (2, zone_2, START_BYTES)
        );
        assert_eq!(start.download_time, START_BYTES / zone_2);
        // 9 s of reading on a 2π s loop: the robot leaves after at least one whole loop, and
        // no piece off the start circle begins before the read is done.
        assert!(start.loops >= 1, "{start:?}");
        assert!(start.leave >= start.download_time, "{start:?}");
        let first_off = agent
            .segments
            .iter()
            .find(|s| s.role() != SegmentRole::Start)
            .expect("the robot leaves its start circle");
        assert!(first_off.start_time() >= start.download_time);
        assert_eq!(first_off.start_time(), start.leave);
        // The end node receives the start node's data with N1's.
        assert_eq!(agent.end_visit.data, START_BYTES + 500_000.0);
        assert_eq!(plan.metrics.start_zone_counts, vec![0, 1, 0, 0, 0, 0, 0]);
    }
}

#[test]
fn the_bounds_and_the_optimum_hold_with_start_data() {
    let scenario = scenario();
    let optimum = exact_optimum(&scenario, 1).expect("one sensor is small enough");
    let plain = lower_bound(&scenario, 1).expect("bound");
    let model = model_bound(&scenario, 1).expect("bound");
    // The read of 1.5 MB (at least 6 s at r1) and its upload are in the model bound.
    let without = {
        let mut file = scenario.model().clone();
        file.agents[0].data = 0.0;
        model_bound(&Scenario::from_file_model(file).expect("valid"), 1).expect("bound")
    };
    assert!(model.value >= without.value + START_BYTES / scenario.rate().base_rate());
    for bound in [plain.value, plain.assignment, model.value] {
        assert!(
            bound <= optimum.full_time + 1e-6,
            "{bound} > {}",
            optimum.full_time
        );
    }
    // The optimum's model has no delays for speed (docs/exact.md).
    for preset in [Preset::Paper, Preset::Improved] {
        let options = PlanOptions::new(1).preset(preset).delays_for_speed(false);
        let full = datamule::plan(&scenario, &options)
            .expect("plans")
            .metrics
            .full_time;
        assert!(
            optimum.full_time <= full + 1e-6,
            "{} > {full}",
            optimum.full_time
        );
    }
}

/// Mutations of the start read: a plan that leaves as if the start node held nothing, a
/// shortened start stay in the record, and a wrong start zone are all rejected.
#[test]
fn a_short_start_read_or_a_wrong_start_zone_is_rejected() {
    let scenario = scenario();
    let original = plan(&scenario, Preset::Paper);
    assert!(verify_plan(scenario.model(), &original).is_viable());
    // The plan made for the same field without start data leaves the start circle too soon.
    let mut empty = scenario.model().clone();
    empty.agents[0].data = 0.0;
    let early = plan(
        &Scenario::from_file_model(empty).expect("valid"),
        Preset::Paper,
    );
    let start_leave = |plan: &PlanFile| plan.agents[0].start_visit.as_ref().map(|v| v.leave);
    assert!(start_leave(&early) < start_leave(&original));
    let report = verify_plan(scenario.model(), &early);
    assert!(
        report.violations.iter().any(|v| matches!(
            v,
            Violation::DownloadIncomplete { agent: 0, node, .. } if node == "Start"
        )),
        "{report}"
    );
    let rejected_for = |edit: fn(&mut PlanFile), field: &str| {
        let mut plan = original.clone();
        edit(&mut plan);
        let report = verify_plan(scenario.model(), &plan);
        assert!(
            report.violations.iter().any(|v| matches!(
                v,
                Violation::VisitMismatch { node, field: f, .. } if node == "Start" && *f == field
            )),
            "{field}: {report}"
        );
    };
    rejected_for(
        |plan| {
            if let Some(start) = plan.agents[0].start_visit.as_mut() {
                start.download_time *= 0.5;
            }
        },
        "download_time",
    );
    rejected_for(
        |plan| {
            if let Some(start) = plan.agents[0].start_visit.as_mut() {
                start.zone = 1;
            }
        },
        "zone",
    );
    rejected_for(
        |plan| {
            if let Some(start) = plan.agents[0].start_visit.as_mut() {
                start.data = 0.0;
            }
        },
        "data",
    );
}

fn problems(text: &str) -> Vec<ScenarioProblem> {
    match Scenario::from_ron_str(text) {
        Err(ScenarioError::Invalid(problems)) => problems,
        other => panic!("expected invalid, got {other:?}"),
    }
}

#[test]
fn bad_start_data_is_a_typed_error_naming_the_start_node() {
    let negative = START_DATA.replace("data: 1500000.0", "data: -1.0");
    let found = problems(&negative);
    assert!(
        matches!(
            &found[..],
            [ScenarioProblem::Negative { field: "data", .. }]
        ),
        "{found:?}"
    );
    assert!(
        found[0].to_string().contains("start node `Start`"),
        "{}",
        found[0]
    );
    // With one zone (d <= Rmin = 4 m) the 5 m chord is out of range for ever.
    let one_zone = START_DATA.replace("zones: 7", "zones: 1");
    let found = problems(&one_zone);
    assert!(
        matches!(
            &found[..],
            [ScenarioProblem::StartDataOutOfRange { distance, max, .. }]
                if (*distance - 5.0).abs() < 0.01 && *max == 4.0
        ),
        "{found:?}"
    );
    let message = found[0].to_string();
    assert!(message.contains("start node `Start`"), "{message}");
    // Without data the same distance is fine: nothing has to be read.
    let nothing = one_zone.replace("data: 1500000.0", "data: 0.0");
    assert!(Scenario::from_ron_str(&nothing).is_ok());
}

#[test]
fn the_start_fields_round_trip_through_ron_and_json() {
    let file = ScenarioFile::from_ron_str(START_DATA, "start-data.ron").expect("parses");
    for text in [file.to_ron_string(), file.to_json_string()] {
        let format = datamule::format::Format::detect(None, &text);
        let back = ScenarioFile::parse(&text, format, "round trip").expect("parses");
        assert_eq!(back.agents, file.agents, "{text}");
    }
    assert_eq!(file.agents[0].initial_angle, Some(4.49));
}
