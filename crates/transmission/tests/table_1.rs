//! The paper's Table 1, reproduced row by row.

use datamule_transmission::{PAPER_BASE_RATE, PAPER_ZONES, RateModel, TABLE_1_BASE_RATE};

/// Table 1 of the paper: zone, d_min [m], d_max [m], r(d) as printed (3 decimals).
const TABLE_1: [(u8, f64, f64, f64); 7] = [
    (1, 0.0, 4.0, 25.000),
    (2, 4.0, 6.0, 16.667),
    (3, 6.0, 8.0, 12.500),
    (4, 8.0, 10.0, 10.000),
    (5, 10.0, 12.0, 8.333),
    (6, 12.0, 14.0, 7.143),
    (7, 14.0, 16.0, 6.250),
];

fn round_3(value: f64) -> f64 {
    (value * 1000.0).round() / 1000.0
}

fn check(model: &RateModel, expected: &[(u8, f64, f64, f64)]) {
    let table = model.table();
    assert_eq!(table.len(), expected.len());
    for (zone, &(index, d_min, d_max, rate)) in table.iter().zip(expected) {
        assert_eq!(zone.index, index);
        assert_eq!(zone.min_distance, d_min, "zone {index} d_min");
        assert_eq!(zone.max_distance, d_max, "zone {index} d_max");
        assert_eq!(round_3(zone.rate), rate, "zone {index} rate");
        assert_eq!(model.zone_bounds(index), Ok((d_min, d_max)));
    }
}

#[test]
fn reproduces_table_1_with_r1_25_and_rmin_4() {
    let model = RateModel::new(TABLE_1_BASE_RATE, 4.0).expect("valid model");
    assert_eq!(model.zones(), PAPER_ZONES);
    check(&model, &TABLE_1);
}

#[test]
fn paper_preset_is_table_1_scaled_to_250_kb_per_s() {
    let model = RateModel::paper(4.0).expect("valid model");
    assert_eq!(model.base_rate(), 250_000.0);
    assert_eq!(PAPER_BASE_RATE, 10_000.0 * TABLE_1_BASE_RATE);
    let scaled: Vec<(u8, f64, f64, f64)> = TABLE_1
        .iter()
        .map(|&(index, d_min, d_max, _)| {
            // Exact rates 250 000 * 2 / (n + 1), rounded to 3 decimals like the table.
            let exact = 500_000.0 / (f64::from(index) + 1.0);
            (index, d_min, d_max, round_3(exact))
        })
        .collect();
    check(&model, &scaled);
    assert_eq!(round_3(model.table()[1].rate), 166_666.667);
}

#[test]
fn distances_inside_each_row_map_to_that_row() {
    let model = RateModel::new(TABLE_1_BASE_RATE, 4.0).expect("valid model");
    for &(index, d_min, d_max, rate) in &TABLE_1 {
        for distance in [d_min + 1e-9, 0.5 * (d_min + d_max), d_max] {
            let zone = model
                .zone(distance)
                .expect("valid distance")
                .expect("in range");
            assert_eq!(zone.index, index, "distance {distance}");
            assert_eq!(round_3(model.rate(distance).expect("valid")), rate);
        }
    }
    // Eq. (4): the inner bound of zone n >= 2 belongs to zone n - 1.
    assert_eq!(
        model.zone(6.0).expect("valid").map(|zone| zone.index),
        Some(2)
    );
    assert_eq!(
        model.zone(0.0).expect("valid").map(|zone| zone.index),
        Some(1)
    );
    assert_eq!(
        model.zone(16.0).expect("valid").map(|zone| zone.index),
        Some(7)
    );
    assert_eq!(model.zone(16.000_001).expect("valid"), None);
    assert_eq!(model.rate(16.000_001), Ok(0.0));
}

#[test]
fn paper_node_takes_2_to_8_seconds() {
    let model = RateModel::paper(4.0).expect("valid model");
    let data = datamule_transmission::PAPER_NODE_DATA;
    assert_eq!(data, 500_000.0);
    assert_eq!(model.contact_time(data, 0.0), Ok(2.0));
    assert_eq!(model.contact_time(data, 5.0), Ok(3.0)); // zone 2: r1 * 2/3
    assert_eq!(model.contact_time(data, 7.0), Ok(4.0)); // zone 3: r1 / 2
    assert_eq!(model.contact_time(data, 16.0), Ok(8.0)); // zone 7: r1 / 4
}
