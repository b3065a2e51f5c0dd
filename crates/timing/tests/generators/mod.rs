//! Shared proptest strategies.

use datamule_geometry::{DirectedCircle, Rotation};
use datamule_timing::NodeMotion;
use glam::DVec2;
use proptest::prelude::*;

/// Either rotation.
pub fn rotation() -> impl Strategy<Value = Rotation> {
    prop_oneof![Just(Rotation::CounterClockwise), Just(Rotation::Clockwise)]
}

prop_compose! {
    /// A node: centre in a 200 m field, radius 1..16 m, any rotation and initial angle,
    /// speed 0.5..10 m/s.
    pub fn node_motion()(
        x in -100.0..100.0_f64,
        y in -100.0..100.0_f64,
        radius in 1.0..16.0_f64,
        rotation in rotation(),
        initial_angle in -10.0..10.0_f64,
        speed in 0.5..10.0_f64,
    ) -> NodeMotion {
        let circle = DirectedCircle::new(DVec2::new(x, y), radius, rotation)
            .expect("generator produces a valid circle");
        NodeMotion::new(circle, initial_angle, speed).expect("generator produces a valid node")
    }
}

/// The inputs of one visit.
#[derive(Debug, Clone, Copy)]
pub struct VisitInput {
    /// Where the robot joins, radians.
    pub arrival_angle: f64,
    /// When it joins, seconds.
    pub arrival_time: f64,
    /// How long the download takes, seconds.
    pub download_time: f64,
    /// Where it must leave, radians.
    pub departure_angle: f64,
}

prop_compose! {
    /// A node and visit inputs; the download lasts up to four loop periods.
    pub fn node_and_visit()(node in node_motion())(
        arrival_angle in -7.0..7.0_f64,
        arrival_time in -100.0..1000.0_f64,
        download_time in prop_oneof![Just(0.0), 0.0..(4.0 * node.period())],
        departure_angle in -7.0..7.0_f64,
        node in Just(node),
    ) -> (NodeMotion, VisitInput) {
        (node, VisitInput { arrival_angle, arrival_time, download_time, departure_angle })
    }
}
