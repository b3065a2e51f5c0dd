//! The planner's timing margin (`metrics.timing_margin`, its own closed-form model) checked
//! from outside by the simulator (`datamule-simulate`, an execution model of its own): every
//! robot late by a little less than the margin reads every node in full open loop, and a little
//! more leaves a download short.

use datamule::{PlanOptions, Preset, Scenario};
use datamule_simulate::{Policy, RunNoise, run_once};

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
