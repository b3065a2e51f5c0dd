//! Property tests of the staircase.

use datamule_transmission::TransmissionError;
use proptest::prelude::*;

use crate::generators::{model_and_distance, rate_model};

/// Relative tolerance for `δ · r(d) = g` (one division and one multiplication).
const RELATIVE_TOLERANCE: f64 = 1e-12;

// The default 256 cases; deep sweeps with `PROPTEST_CASES`.
proptest! {

    #[test]
    fn rate_never_rises_with_distance(
        (model, near) in model_and_distance(),
        fraction in 0.0..=1.0_f64,
    ) {
        let far = near + fraction * (1.3 * model.max_distance() - near);
        prop_assert!(model.rate(far)? <= model.rate(near)?);
    }

    #[test]
    fn contact_time_times_rate_is_the_data(
        (model, distance) in model_and_distance(),
        bytes in 0.0..1.0e9_f64,
    ) {
        let rate = model.rate(distance)?;
        match model.contact_time(bytes, distance) {
            Ok(time) => {
                prop_assert!(rate > 0.0);
                prop_assert!((time * rate - bytes).abs() <= RELATIVE_TOLERANCE * bytes);
            }
            Err(TransmissionError::OutOfRange { max, .. }) => {
                prop_assert_eq!(rate, 0.0);
                prop_assert!(distance > max);
            }
            Err(other) => prop_assert!(false, "unexpected error {other}"),
        }
    }

    #[test]
    fn zone_matches_eq_4(( model, distance) in model_and_distance()) {
        let zone = model.zone(distance)?;
        // An independent reading of Eq. (4): the smallest n with d <= (n+1)/2 Rmin.
        let oracle = (1..=model.zones())
            .find(|&n| distance <= (f64::from(n) + 1.0) / 2.0 * model.r_min());
        let near_bound = (1..=model.zones()).any(|n| {
            ((f64::from(n) + 1.0) / 2.0 * model.r_min() - distance).abs() < 1e-9 * model.r_min()
        });
        if !near_bound {
            prop_assert_eq!(zone.map(|zone| zone.index), oracle);
        }
        match zone {
            Some(zone) => {
                prop_assert!(zone.contains(distance));
                prop_assert_eq!(zone.rate, model.rate(distance)?);
                let expected = model.base_rate() * 2.0 / (f64::from(zone.index) + 1.0);
                prop_assert!((zone.rate - expected).abs() <= RELATIVE_TOLERANCE * expected);
            }
            None => prop_assert!(distance > model.max_distance()),
        }
    }

    #[test]
    fn zones_tile_the_range(model in rate_model()) {
        let table = model.table();
        prop_assert_eq!(table.len(), usize::from(model.zones()));
        prop_assert_eq!(table[0].min_distance, 0.0);
        prop_assert_eq!(table[0].max_distance, model.r_min());
        for pair in table.windows(2) {
            prop_assert_eq!(pair[0].max_distance, pair[1].min_distance);
            prop_assert!(pair[1].rate < pair[0].rate);
            prop_assert_eq!(pair[1].index, pair[0].index + 1);
        }
        let last = table.last().expect("at least one zone");
        prop_assert_eq!(last.max_distance, model.max_distance());
    }
}
