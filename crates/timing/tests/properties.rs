//! Property tests: constant distance, enough dwell, minimal loops, exact departure point.

use datamule_timing::{LOOP_TOLERANCE, NodeMotion, Visit};
use glam::DVec2;
use proptest::prelude::*;

use crate::generators::node_and_visit;

/// Positions and distances agree to this many metres (angles up to ~10^4 rad are involved).
const POSITION_TOLERANCE: f64 = 1e-7;

/// The node's position from Assumption 1, written out independently of the crate.
fn node_position(node: &NodeMotion, t: f64) -> DVec2 {
    let circle = node.circle();
    let angle = node.initial_angle() + circle.rotation.sign() * node.speed() / circle.radius * t;
    circle.center + circle.radius * DVec2::new(angle.cos(), angle.sin())
}

/// The robot's position on the circle, written out independently of the crate.
fn robot_position(visit: &Visit, t: f64) -> DVec2 {
    let circle = visit.circle;
    let angle = visit.arrival_angle
        + circle.rotation.sign() * visit.speed / circle.radius * (t - visit.arrival_time);
    circle.center + circle.radius * DVec2::new(angle.cos(), angle.sin())
}

// The default 256 cases; deep sweeps with `PROPTEST_CASES`.
proptest! {

    #[test]
    fn distance_to_node_is_constant_on_the_circle((node, input) in node_and_visit()) {
        let visit = node.visit(
            input.arrival_angle,
            input.arrival_time,
            input.download_time,
            input.departure_angle,
        )?;
        let expected = node.phase_distance(input.arrival_angle, input.arrival_time)?;
        prop_assert_eq!(visit.distance, expected);
        for step in 0..=8 {
            let t = visit.arrival_time + f64::from(step) / 8.0 * visit.dwell;
            let t = t.min(visit.departure_time);
            let robot = robot_position(&visit, t);
            let measured = robot.distance(node_position(&node, t));
            prop_assert!((measured - visit.distance).abs() < POSITION_TOLERANCE,
                "t = {t}: measured {measured}, visit {}", visit.distance);
            // The crate's own positions agree with the independent formulas.
            prop_assert!((visit.robot_position_at(t)? - robot).length() < POSITION_TOLERANCE);
            prop_assert!((node.position_at(t)? - node_position(&node, t)).length()
                < POSITION_TOLERANCE);
            // And the arc driven passes through the robot's position.
            let pose = visit.arc().pose_at(visit.speed * (t - visit.arrival_time));
            prop_assert!((pose.position - robot).length() < POSITION_TOLERANCE);
        }
    }

    #[test]
    fn stay_covers_the_download_with_fewest_loops((node, input) in node_and_visit()) {
        let visit = node.visit(
            input.arrival_angle,
            input.arrival_time,
            input.download_time,
            input.departure_angle,
        )?;
        let period = node.period();
        prop_assert!(visit.dwell >= input.download_time - LOOP_TOLERANCE * period);
        prop_assert!(visit.dwell - input.download_time < period * (1.0 + LOOP_TOLERANCE));
        // Dropping one loop would make the stay too short.
        if visit.loops > 0 {
            prop_assert!(visit.dwell - period < input.download_time);
        }
        prop_assert_eq!(visit.departure_time, visit.arrival_time + visit.dwell);
        prop_assert!((visit.length() / node.speed() - visit.dwell).abs() < 1e-9 * period);
        prop_assert!((visit.arc().length() - visit.length()).abs() < 1e-12 * visit.length().max(1.0));
        // The sweep goes in the circle's rotation.
        prop_assert!(visit.sweep * node.circle().rotation.sign() >= 0.0);
    }

    #[test]
    fn robot_leaves_at_the_departure_angle((node, input) in node_and_visit()) {
        let visit = node.visit(
            input.arrival_angle,
            input.arrival_time,
            input.download_time,
            input.departure_angle,
        )?;
        let circle = node.circle();
        let target = circle.point_at(input.departure_angle);
        prop_assert!((visit.arc().end_pose().position - target).length() < POSITION_TOLERANCE);
        prop_assert!((robot_position(&visit, visit.departure_time) - target).length()
            < POSITION_TOLERANCE);
        prop_assert!((circle.point_at(visit.departure_angle) - target).length() < 1e-9);
        // The heading at departure is the circle's heading there (smooth exit).
        let heading = DVec2::from_angle(visit.arc().end_pose().heading);
        let expected = DVec2::from_angle(circle.heading_at(input.departure_angle));
        prop_assert!((heading - expected).length() < 1e-7);
        // The arc starts at the arrival point.
        let start = visit.arc().pose_at(0.0).position;
        prop_assert!((start - circle.point_at(input.arrival_angle)).length() < 1e-9);
    }

    #[test]
    fn start_circle_is_the_direct_travel((node, input) in node_and_visit()) {
        let leg = node.start(input.arrival_angle, input.departure_angle)?;
        prop_assert_eq!(leg.loops, 0);
        prop_assert_eq!(leg.arrival_time, 0.0);
        prop_assert!(leg.dwell < node.period());
        let target = node.circle().point_at(input.departure_angle);
        prop_assert!((leg.arc().end_pose().position - target).length() < POSITION_TOLERANCE);
    }

    #[test]
    fn end_circle_stops_when_the_upload_completes((node, input) in node_and_visit()) {
        let upload = input.download_time;
        let finish = node.finish(input.arrival_angle, input.arrival_time, upload)?;
        prop_assert_eq!(finish.departure_time, input.arrival_time + upload);
        prop_assert_eq!(finish.dwell, upload);
        let expected_loops = (upload / node.period()).floor();
        prop_assert!((f64::from(finish.loops) - expected_loops).abs() <= 1.0);
        prop_assert!(f64::from(finish.loops) * node.period() <= upload * (1.0 + 1e-9) + 1e-12);
        prop_assert!(f64::from(finish.loops + 1) * node.period() > upload);
        let end = robot_position(&finish, finish.departure_time);
        prop_assert!((node.circle().point_at(finish.departure_angle) - end).length()
            < POSITION_TOLERANCE);
        prop_assert!((finish.arc().end_pose().position - end).length() < POSITION_TOLERANCE);
        // The distance to the end node is constant during the upload too.
        let middle = input.arrival_time + 0.5 * upload;
        let measured = robot_position(&finish, middle).distance(node_position(&node, middle));
        prop_assert!((measured - finish.distance).abs() < POSITION_TOLERANCE);
    }
}
