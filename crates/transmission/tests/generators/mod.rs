//! Shared proptest strategies.

use datamule_transmission::RateModel;
use proptest::prelude::*;

prop_compose! {
    /// A valid rate model: base rate 1 B/s .. 10 MB/s, Rmin 0.1 .. 50 m, 1 .. 12 zones.
    pub fn rate_model()(
        base_rate in 1.0..1.0e7_f64,
        r_min in 0.1..50.0_f64,
        zones in 1_u8..=12,
    ) -> RateModel {
        RateModel::new(base_rate, r_min)
            .and_then(|model| model.with_zones(zones))
            .expect("generator produces valid parameters")
    }
}

prop_compose! {
    /// A model and a distance from 0 to 1.2 times its range (so some lie beyond the last zone).
    pub fn model_and_distance()(model in rate_model())(
        distance in 0.0..=(1.2 * model.max_distance()),
        model in Just(model),
    ) -> (RateModel, f64) {
        (model, distance)
    }
}
