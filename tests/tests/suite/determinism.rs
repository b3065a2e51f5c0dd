//! Determinism: the same scenario and seed give byte-identical plan files, run after run and
//! whether runs happen one after another or on several threads at once.

use datamule::{PlanOptions, Scenario, plan};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use super::fixtures::{ONE_SENSOR, TWO_AGENTS};
use super::generators::scenario_file;

fn plan_bytes(scenario: &Scenario, k: usize, seed: u64) -> String {
    plan(scenario, &PlanOptions::new(k).seed(seed))
        .expect("the scenario can be planned")
        .to_json_string()
}

/// A few fixed scenarios: the fixtures and generated ones from a fixed proptest seed.
fn scenarios() -> Vec<Scenario> {
    let mut scenarios = vec![
        Scenario::from_ron_str(ONE_SENSOR).expect("valid"),
        Scenario::from_ron_str(TWO_AGENTS).expect("valid"),
    ];
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    );
    for _ in 0..4 {
        let file = scenario_file()
            .new_tree(&mut runner)
            .expect("generator works")
            .current();
        scenarios.push(Scenario::from_file_model(file).expect("generated scenarios are valid"));
    }
    scenarios
}

#[test]
fn same_seed_gives_identical_bytes_run_after_run() {
    for scenario in scenarios() {
        let k = scenario.starts().len();
        for seed in [0, 1, 0xdead_beef] {
            let first = plan_bytes(&scenario, k, seed);
            let second = plan_bytes(&scenario, k, seed);
            assert_eq!(first, second, "seed {seed}");
        }
    }
}

#[test]
fn same_seed_gives_identical_bytes_across_threads() {
    for scenario in scenarios() {
        let k = scenario.starts().len();
        let sequential = plan_bytes(&scenario, k, 42);
        let parallel: Vec<String> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..3)
                .map(|_| scope.spawn(|| plan_bytes(&scenario, k, 42)))
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("planning does not panic"))
                .collect()
        });
        for bytes in parallel {
            assert_eq!(bytes, sequential);
        }
    }
}

#[test]
fn plan_files_round_trip_byte_for_byte() {
    for scenario in scenarios() {
        let k = scenario.starts().len();
        let bytes = plan_bytes(&scenario, k, 3);
        let parsed =
            datamule::PlanFile::from_json_str(&bytes, "<plan>").expect("own output parses");
        assert_eq!(parsed.to_json_string(), bytes);
    }
}

proptest! {
    #![proptest_config(datamule_testkit::proptest_config_saving_to(
        8,
        "proptest-regressions/determinism.txt"
    ))]

    #[test]
    fn different_seeds_still_verify(file in scenario_file(), seed in any::<u64>()) {
        let scenario = Scenario::from_file_model(file).expect("valid");
        let k = scenario.starts().len();
        let plan_file = plan(&scenario, &PlanOptions::new(k).seed(seed)).expect("plannable");
        let report = datamule_verify::verify_plan(scenario.model(), &plan_file);
        prop_assert!(report.is_viable(), "{}", report);
    }
}

#[test]
fn rayon_pool_size_does_not_change_the_plan() {
    // Algorithm 1 plans the agents' sub-paths in parallel: one worker or two, the bytes agree,
    // for both presets.
    let in_pool = |threads: usize, scenario: &Scenario, options: &PlanOptions| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool")
            .install(|| {
                plan(scenario, options)
                    .expect("the scenario can be planned")
                    .to_json_string()
            })
    };
    for scenario in scenarios().iter().skip(2) {
        let k = scenario.starts().len();
        for preset in [datamule::Preset::Paper, datamule::Preset::Improved] {
            let options = PlanOptions::new(k).seed(5).preset(preset);
            assert_eq!(
                in_pool(1, scenario, &options),
                in_pool(2, scenario, &options),
                "{preset:?}"
            );
        }
    }
}
