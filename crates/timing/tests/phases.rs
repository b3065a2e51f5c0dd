//! Arriving at different phases gives the expected distances and zones.

use datamule_geometry::{DirectedCircle, Rotation};
use datamule_timing::NodeMotion;
use datamule_transmission::{RateModel, TABLE_1_BASE_RATE};
use glam::DVec2;
use std::f64::consts::PI;

/// Paper Sect. 5: Rmin = 4 m, v = 4 m/s; the largest circle R = 2 Rmin = 8 m.
const R_MIN: f64 = 4.0;

fn largest_node(rotation: Rotation) -> NodeMotion {
    let circle =
        DirectedCircle::new(DVec2::new(30.0, 40.0), 2.0 * R_MIN, rotation).expect("valid circle");
    NodeMotion::new(circle, 0.3, 4.0).expect("valid node")
}

#[test]
fn phases_map_to_table_1_zones() {
    let rates = RateModel::new(TABLE_1_BASE_RATE, R_MIN).expect("valid model");
    // (target distance in metres, zone of Table 1 holding it).
    let cases = [
        (0.0, 1),
        (2.0, 1),
        (5.0, 2),
        (7.0, 3),
        (9.0, 4),
        (11.0, 5),
        (13.0, 6),
        (15.0, 7),
    ];
    for rotation in [Rotation::CounterClockwise, Rotation::Clockwise] {
        let node = largest_node(rotation);
        let arrival_time = 12.5;
        let node_angle = node.angle_at(arrival_time).expect("finite time");
        for (target, zone) in cases {
            // The chord 2R sin(Δ/2) equals the target for Δ = 2 asin(target / 2R), ahead of or
            // behind the node.
            let phase = 2.0 * (target / (4.0 * R_MIN)).asin();
            for arrival_angle in [node_angle + phase, node_angle - phase] {
                let visit = node
                    .visit(arrival_angle, arrival_time, 1.0, arrival_angle)
                    .expect("valid visit");
                assert!(
                    (visit.distance - target).abs() < 1e-9,
                    "{target}: {}",
                    visit.distance
                );
                let found = rates
                    .zone(visit.distance)
                    .expect("valid distance")
                    .expect("in range");
                assert_eq!(found.index, zone, "target {target} m");
            }
        }
    }
}

#[test]
fn opposite_phase_is_the_diameter_at_the_edge_of_zone_7() {
    let rates = RateModel::paper(R_MIN).expect("valid model");
    let node = largest_node(Rotation::Clockwise);
    let node_angle = node.angle_at(0.0).expect("finite time");
    let distance = node
        .phase_distance(node_angle + PI, 0.0)
        .expect("valid input");
    assert_eq!(distance, 16.0);
    assert_eq!(
        rates.zone(distance).expect("valid").map(|zone| zone.index),
        Some(7)
    );
}

#[test]
fn meeting_the_node_is_zone_1_at_any_time() {
    let rates = RateModel::paper(R_MIN).expect("valid model");
    let node = largest_node(Rotation::CounterClockwise);
    for arrival_time in [0.0, 1.0, 17.3, 1000.0] {
        let meet = node.angle_at(arrival_time).expect("finite time");
        let distance = node.phase_distance(meet, arrival_time).expect("valid");
        assert!(distance < 1e-9);
        assert_eq!(
            rates.zone(distance).expect("valid").map(|zone| zone.index),
            Some(1)
        );
    }
}

#[test]
fn the_same_point_reached_later_is_a_different_phase() {
    // Joining at the same angle a quarter period later: the node has moved a quarter turn, so
    // the chord is R √2.
    let node = largest_node(Rotation::CounterClockwise);
    let meet = node.angle_at(0.0).expect("finite time");
    let later = node
        .phase_distance(meet, node.period() / 4.0)
        .expect("valid");
    assert!((later - 2.0 * R_MIN * 2.0_f64.sqrt()).abs() < 1e-9);
}
