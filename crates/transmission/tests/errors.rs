//! Bad input gives typed errors.

use datamule_transmission::{RateModel, TransmissionError};

fn model() -> RateModel {
    RateModel::new(25.0, 4.0).expect("valid model")
}

#[test]
fn rejects_bad_base_rates() {
    for base_rate in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(
                RateModel::new(base_rate, 4.0),
                Err(TransmissionError::InvalidBaseRate { .. })
            ),
            "{base_rate}"
        );
    }
}

#[test]
fn rejects_bad_turning_radii() {
    for r_min in [0.0, -4.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            RateModel::new(25.0, r_min),
            Err(TransmissionError::InvalidMinTurningRadius { .. })
        ));
        assert!(matches!(
            RateModel::paper(r_min),
            Err(TransmissionError::InvalidMinTurningRadius { .. })
        ));
    }
}

#[test]
fn rejects_zero_zones() {
    assert_eq!(model().with_zones(0), Err(TransmissionError::NoZones));
}

#[test]
fn rejects_bad_distances() {
    for distance in [-1.0, -1e-300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(
            model().zone(distance),
            Err(TransmissionError::InvalidDistance { .. })
        ));
        assert!(matches!(
            model().rate(distance),
            Err(TransmissionError::InvalidDistance { .. })
        ));
        assert!(matches!(
            model().contact_time(1.0, distance),
            Err(TransmissionError::InvalidDistance { .. })
        ));
    }
}

#[test]
fn rejects_bad_data_amounts() {
    for bytes in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            model().contact_time(bytes, 1.0),
            Err(TransmissionError::InvalidDataAmount { .. })
        ));
    }
}

#[test]
fn out_of_range_reports_the_range() {
    assert_eq!(
        model().contact_time(10.0, 20.0),
        Err(TransmissionError::OutOfRange {
            distance: 20.0,
            max: 16.0
        })
    );
}

#[test]
fn rejects_missing_zones() {
    for zone in [0, 8, u8::MAX] {
        assert_eq!(
            model().zone_bounds(zone),
            Err(TransmissionError::NoSuchZone { zone, zones: 7 })
        );
    }
}

#[test]
fn messages_are_lowercase_without_period() {
    let message = TransmissionError::OutOfRange {
        distance: 20.0,
        max: 16.0,
    }
    .to_string();
    assert_eq!(
        message,
        "distance 20 m is beyond the last zone (max 16 m): no transfer"
    );
}

#[test]
fn deserialization_validates() {
    let model: RateModel =
        serde_json::from_str(r#"{"base_rate": 25.0, "r_min": 4.0}"#).expect("valid json");
    assert_eq!(model, RateModel::new(25.0, 4.0).expect("valid"));
    let round_trip: RateModel =
        serde_json::from_str(&serde_json::to_string(&model).expect("serializes"))
            .expect("round trip");
    assert_eq!(round_trip, model);
    assert!(serde_json::from_str::<RateModel>(r#"{"base_rate": -1.0, "r_min": 4.0}"#).is_err());
    assert!(
        serde_json::from_str::<RateModel>(r#"{"base_rate": 1.0, "r_min": 4.0, "zones": 0}"#)
            .is_err()
    );
}
