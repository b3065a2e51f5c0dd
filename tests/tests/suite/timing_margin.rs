//! The planner's timing margin (`metrics.timing_margin`, its own closed-form model) checked
//! from outside by the simulator (`datamule-simulate`, an execution model of its own): every
//! robot late by a little less than the margin reads every node in full open loop, and a little
//! more leaves a download short.

use datamule::{PlanOptions, Preset, Scenario};
use datamule_simulate::{Policy, RunNoise, run_once};
use datamule_verify::{Violation, verify_plan_self};

/// Both presets' plans of the embedded scenario for k = 2..5 agree with the simulator at their
/// margin: just under it nothing is short, just over it something is.
#[test]
fn the_simulator_finds_a_short_download_just_past_the_margin_and_none_before() {
    let scenario = Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("the paper scenario");
    for preset in [Preset::Paper, Preset::Improved] {
        for k in 2..=5 {
            let options = PlanOptions::new(k).seed(scenario.seed()).preset(preset);
            let plan = datamule::plan(&scenario, &options).expect("plans");
            let margin = plan
                .metrics
                .timing_margin
                .expect("every plan records its margin");
            assert!(margin >= 0.0 && margin <= plan.metrics.full_time);
            let late_by = |delay: f64| {
                let mut noise = RunNoise::none(&plan);
                noise.start_delays = vec![delay; plan.agents.len()];
                run_once(&plan, &noise, Policy::Open).expect("simulates")
            };
            let before = late_by((margin - 1e-6).max(0.0));
            assert_eq!(
                before.visits_short,
                0,
                "{preset:?} k = {k}: short at {} s, under the margin {margin} s",
                margin - 1e-6
            );
            if margin < plan.metrics.full_time {
                let after = late_by(margin + 0.01);
                assert!(
                    after.visits_short > 0,
                    "{preset:?} k = {k}: nothing short at {} s, past the margin {margin} s",
                    margin + 0.01
                );
            }
        }
    }
}

/// The verifier checks the claim on its own model: the planner's margins pass, a margin raised
/// past the first delay that breaks a download is reported with that delay, and a margin
/// beyond the mission is a metric mismatch.
#[test]
fn the_verifier_rejects_an_overstated_timing_margin() {
    let scenario = Scenario::from_ron_str(datamule::PAPER_SCENARIO).expect("the paper scenario");
    for k in [2, 4] {
        let plan =
            datamule::plan(&scenario, &PlanOptions::new(k).seed(scenario.seed())).expect("plans");
        let report = verify_plan_self(&plan);
        assert!(report.is_viable(), "k = {k}: {report}");
        let margin = plan.metrics.timing_margin.expect("recorded");
        assert!(margin < plan.metrics.full_time, "k = {k}: a margin to test");
        let mut overstated = plan.clone();
        overstated.metrics.timing_margin = Some(margin + 0.05);
        let report = verify_plan_self(&overstated);
        let found: Vec<f64> = report
            .violations
            .iter()
            .filter_map(|v| match v {
                Violation::TimingMarginOverstated { delay, .. } => Some(*delay),
                _ => None,
            })
            .collect();
        assert!(!found.is_empty(), "k = {k}: {report}");
        // The delay it names is the planner's margin: the first border a download cannot
        // cross.
        let least = found.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(
            (least - margin).abs() < 1e-6,
            "k = {k}: {least} against {margin}"
        );
        let mut beyond = plan.clone();
        beyond.metrics.timing_margin = Some(plan.metrics.full_time * 2.0);
        let report = verify_plan_self(&beyond);
        assert!(
            report.violations.iter().any(|v| matches!(
                v,
                Violation::MetricMismatch { metric, .. } if metric == "timing_margin"
            )),
            "k = {k}: {report}"
        );
    }
}
