//! `SharedHulls` (the hull index and the shared hull–hull caches, issue #7) changes no result:
//! leg alternatives and sub-paths equal, bit for bit, those of a brute-force linear scan with
//! fresh caches, whatever the order in which legs fill the shared caches, and from any thread.

use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, DynamicParams, LegCache, SharedHulls, SubPathProblem,
    leg_alternatives, plan_sub_path, plan_sub_path_with_legs, time_sub_path,
    time_sub_path_with_legs,
};
use datamule_geometry::{DirectedCircle, HullIndex, SafetyHull};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::generators::{arb_crowded_field, config};

/// Every leg's alternatives (or error) as exact text: JSON keeps every bit of the floats.
fn legs_text(
    circles: &[DirectedCircle],
    pairs: &[(usize, usize)],
    alternatives: impl Fn(&DirectedCircle, &DirectedCircle) -> String,
) -> Vec<String> {
    pairs
        .iter()
        .map(|&(from, to)| alternatives(&circles[from], &circles[to]))
        .collect()
}

fn text_of<T: serde::Serialize, E: std::fmt::Display>(result: Result<T, E>) -> String {
    match result {
        Ok(value) => serde_json::to_string(&value).expect("serialisable"),
        Err(error) => format!("error: {error}"),
    }
}

/// A brute-force reference: no tree, fresh caches for each leg.
fn linear(hulls: &[SafetyHull]) -> SharedHulls {
    SharedHulls::with_index(HullIndex::without_tree(hulls.to_vec()))
}

proptest! {
    #![proptest_config(config(24))]

    #[test]
    fn shared_index_alternatives_equal_a_linear_scan(
        (problem, hulls) in arb_crowded_field(),
        source in prop_oneof![
            Just(AlternativeSource::Tree),
            Just(AlternativeSource::Visibility),
            Just(AlternativeSource::Both),
        ],
    ) {
        let params = AlternativeParams::paper().source(source).max_alternatives(6);
        let circles = problem.circles();
        // Every ordered pair of circles: the shared caches see many legs.
        let pairs: Vec<(usize, usize)> = (0..circles.len())
            .flat_map(|from| (0..circles.len()).filter(move |&to| to != from).map(move |to| (from, to)))
            .collect();
        let expected = legs_text(&circles, &pairs, |from, to| {
            text_of(leg_alternatives(from, to, &linear(&hulls), &params))
        });
        // One shared index, filled forwards; another filled backwards, then asked again.
        let shared = SharedHulls::new(hulls.clone());
        let forwards = legs_text(&circles, &pairs, |from, to| {
            text_of(leg_alternatives(from, to, &shared, &params))
        });
        prop_assert_eq!(&forwards, &expected);
        let backwards_shared = SharedHulls::new(hulls.clone());
        let reversed: Vec<(usize, usize)> = pairs.iter().rev().copied().collect();
        let mut backwards = legs_text(&circles, &reversed, |from, to| {
            text_of(leg_alternatives(from, to, &backwards_shared, &params))
        });
        backwards.reverse();
        prop_assert_eq!(&backwards, &expected);
        let again = legs_text(&circles, &pairs, |from, to| {
            text_of(leg_alternatives(from, to, &backwards_shared, &params))
        });
        prop_assert_eq!(&again, &expected);
        // A plain slice indexes for the call: the same again.
        let from_slice = legs_text(&circles, &pairs, |from, to| {
            text_of(leg_alternatives(from, to, &hulls, &params))
        });
        prop_assert_eq!(&from_slice, &expected);
        // Two threads filling one shared index at once.
        let threaded = SharedHulls::new(hulls.clone());
        let worker = |chunk: &[(usize, usize)]| {
            legs_text(&circles, chunk, |from, to| {
                text_of(leg_alternatives(from, to, &threaded, &params))
            })
        };
        let (early, late) = pairs.split_at(pairs.len() / 2);
        let (early_texts, late_texts) = std::thread::scope(|scope| {
            let late_handle = scope.spawn(|| worker(late));
            let early_texts = worker(early);
            (early_texts, late_handle.join().expect("thread finished"))
        });
        let together: Vec<String> = early_texts.into_iter().chain(late_texts).collect();
        prop_assert_eq!(&together, &expected);
    }

    #[test]
    fn shared_index_sub_paths_equal_a_linear_scan(
        (problem, hulls) in arb_crowded_field(),
        seed in 0u64..1000,
    ) {
        let params = DynamicParams::new().seed(seed).alternatives(
            AlternativeParams::paper().source(AlternativeSource::Both).max_alternatives(4),
        );
        let shared = SharedHulls::new(hulls.clone());
        let expected = text_of(plan_sub_path(&problem, &linear(&hulls), &params));
        prop_assert_eq!(text_of(plan_sub_path(&problem, &shared, &params)), expected.clone());
        prop_assert_eq!(text_of(plan_sub_path(&problem, &shared, &params)), expected);
        let choice = vec![0; problem.circles().len() - 1];
        prop_assert_eq!(
            text_of(time_sub_path(&problem, &shared, &params.alternatives, &choice)),
            text_of(time_sub_path(&problem, &linear(&hulls), &params.alternatives, &choice)),
        );
    }

    #[test]
    fn a_leg_cache_changes_no_sub_path(
        (problem, hulls) in arb_crowded_field(),
        seed in 0u64..1000,
    ) {
        let params = DynamicParams::new().seed(seed).alternatives(
            AlternativeParams::paper().source(AlternativeSource::Both).max_alternatives(4),
        );
        let shared = SharedHulls::new(hulls.clone());
        // The problem, the same without its last sensor (sharing all legs but the last two), and
        // the problem again.
        let mut shorter = problem.clone();
        shorter.stops.pop();
        let problems = [&problem, &shorter, &problem];
        let legs = LegCache::new(params.alternatives);
        for planned in problems {
            let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
            prop_assert_eq!(
                text_of(plan_sub_path_with_legs(&mut rng, planned, &shared, &params, &legs)),
                text_of(plan_sub_path(planned, &shared, &params)),
            );
            let choice = vec![0; planned.circles().len() - 1];
            prop_assert_eq!(
                text_of(time_sub_path_with_legs(planned, &shared, &legs, &choice)),
                text_of(time_sub_path(planned, &shared, &params.alternatives, &choice)),
            );
        }
        // One entry per distinct leg: the repeated legs were read back, not enumerated again.
        prop_assert_eq!(legs.len(), distinct_legs(&[&problem, &shorter]));
        // A cache made for other parameters is not used.
        let other = LegCache::new(params.alternatives.max_alternatives(2));
        let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
        prop_assert_eq!(
            text_of(plan_sub_path_with_legs(&mut rng, &problem, &shared, &params, &other)),
            text_of(plan_sub_path(&problem, &shared, &params)),
        );
        prop_assert!(other.is_empty());
    }
}

/// How many distinct legs (pairs of consecutive circles) the problems hold.
fn distinct_legs(problems: &[&SubPathProblem]) -> usize {
    let mut legs: Vec<String> = problems
        .iter()
        .flat_map(|problem| {
            let circles = problem.circles();
            circles
                .windows(2)
                .map(|pair| serde_json::to_string(pair).expect("serialisable"))
                .collect::<Vec<_>>()
        })
        .collect();
    legs.sort();
    legs.dedup();
    legs.len()
}
