//! An independent checker of sub-paths: smoothness, curvature, collisions, timing, transfers.

use datamule_aco_dynamic::{PathPart, SubPath, SubPathProblem};
use datamule_geometry::{SafetyHull, Segment};
use datamule_timing::NodeMotion;

/// Tolerance on joints and times.
pub const TOLERANCE: f64 = 1e-6;

/// Panics with a message if `sub_path` breaks any invariant of a viable sub-path.
pub fn check_sub_path(problem: &SubPathProblem, hulls: &[SafetyHull], sub_path: &SubPath) {
    let speed = problem.speed;
    let r_min = problem.rates.r_min();
    let path = sub_path.path();
    // Definition 1, condition 1 and Definition 3: smooth, headings continuous.
    assert!(
        path.max_position_gap() < TOLERANCE,
        "position gap {}",
        path.max_position_gap()
    );
    assert!(
        path.max_heading_gap() < TOLERANCE,
        "heading gap {}",
        path.max_heading_gap()
    );
    assert!(
        path.max_curvature() <= 1.0 / r_min * (1.0 + 1e-9),
        "curvature {}",
        path.max_curvature()
    );
    // Definition 1, condition 2: collision-free.
    for (index, timed) in sub_path.segments.iter().enumerate() {
        for (hull_index, hull) in hulls.iter().enumerate() {
            assert!(
                !hull.enters(&timed.segment),
                "segment {index} enters hull {hull_index}"
            );
        }
        assert!(timed.segment.length() > 0.0, "zero-length segment {index}");
    }
    // The path starts at the start point at t = 0.
    let first = sub_path.segments.first().expect("a sub-path has segments");
    assert_eq!(first.start_time, 0.0);
    let start_point = problem.start.circle.point_at(problem.start.start_angle);
    assert!((first.segment.start_pose().position - start_point).length() < TOLERANCE);
    // Timing: contiguous, at speed v.
    for pair in sub_path.segments.windows(2) {
        assert_eq!(pair[1].start_time, pair[0].end_time);
    }
    for timed in &sub_path.segments {
        let expected = timed.segment.length() / speed;
        let got = timed.end_time - timed.start_time;
        assert!(
            (got - expected).abs() <= 1e-9 * (1.0 + expected),
            "{got} vs {expected}"
        );
    }
    let last = sub_path.segments.last().expect("segments");
    assert!(
        (last.end_time - sub_path.t_full).abs() < TOLERANCE,
        "{} vs {}",
        last.end_time,
        sub_path.t_full
    );
    assert!((sub_path.length / speed - sub_path.t_full).abs() < TOLERANCE);
    // Each stay: arrival point and time, distance to the moving node, transfer, departure.
    let circles = problem.circles();
    let mut reports = vec![&sub_path.start_visit];
    reports.extend(&sub_path.visits);
    reports.push(&sub_path.end_visit);
    assert_eq!(reports.len(), circles.len());
    for (index, report) in reports.iter().enumerate() {
        let circle = circles[index];
        let arrival_point = circle.point_at(report.arrival_angle);
        let leave_point = circle.point_at(report.departure_angle);
        // The robot is at the arrival point at the arrival time, and at the leave point at the
        // leave time.
        assert!(
            (position_at(sub_path, report.arrival_time) - arrival_point).length() < 1e-5,
            "arrival at {index}"
        );
        assert!(
            (position_at(sub_path, report.leave_time) - leave_point).length() < 1e-5,
            "leave at {index}"
        );
        assert!(report.leave_time >= report.arrival_time);
        // The start node moves on the start circle from its own angle.
        let start = &problem.start;
        let start_motion =
            NodeMotion::new(start.circle, start.node_angle, speed).expect("valid start motion");
        let (motion, bytes) = if index == 0 {
            assert_eq!(report.arrival_time, 0.0);
            (&start_motion, start.data_bytes)
        } else if index + 1 == circles.len() {
            (&problem.end.motion, problem.total_data())
        } else {
            (
                &problem.stops[index - 1].motion,
                problem.stops[index - 1].data_bytes,
            )
        };
        let node = motion
            .position_at(report.arrival_time)
            .expect("finite time");
        let distance = (node - arrival_point).length();
        assert!(
            (distance - report.distance).abs() < 1e-6,
            "distance {distance} vs {}",
            report.distance
        );
        let zone = problem.rates.zone(report.distance).expect("valid distance");
        assert_eq!(zone.map(|zone| zone.index), report.zone);
        if bytes > 0.0 {
            let rate = zone.expect("in range").rate;
            assert_eq!(report.rate, rate);
            assert!(
                (report.download_time - bytes / rate).abs() <= 1e-9 * (1.0 + report.download_time)
            );
        }
        // The transfer completes before the robot leaves (up to the loop tolerance).
        assert!(
            report.leave_time - report.arrival_time >= report.download_time - TOLERANCE,
            "node {index} leaves before its transfer completes"
        );
        // The node is still at the same distance when the robot leaves.
        let node_then = motion.position_at(report.leave_time).expect("finite time");
        assert!(((node_then - leave_point).length() - report.distance).abs() < 1e-5);
    }
    let end = &sub_path.end_visit;
    assert!((end.leave_time - sub_path.t_full).abs() < TOLERANCE);
    assert!((end.arrival_time + end.download_time - sub_path.t_full).abs() < TOLERANCE);
    // t_full is the sum of its parts (Example 1's formula): stays and legs at speed v.
    let stays: f64 = reports
        .iter()
        .map(|report| report.leave_time - report.arrival_time)
        .sum();
    let legs: f64 = sub_path.legs.iter().map(|leg| leg.length / speed).sum();
    assert!(
        (stays + legs - sub_path.t_full).abs() < TOLERANCE,
        "{stays} + {legs} vs {}",
        sub_path.t_full
    );
    // Every leg's segments are labelled and on-circle segments sit on their circle.
    for timed in &sub_path.segments {
        if let (PathPart::OnCircle { circle }, Segment::Arc(arc)) = (timed.part, timed.segment) {
            assert!((arc.center - circles[circle].center).length() < 1e-12);
            assert_eq!(arc.radius, circles[circle].radius);
        }
    }
    assert_eq!(sub_path.chosen.len(), circles.len() - 1);
    for (leg, &choice) in sub_path.chosen.iter().enumerate() {
        assert!(choice < sub_path.alternatives_per_leg[leg]);
    }
}

/// Where the robot is at time `t`.
pub fn position_at(sub_path: &SubPath, t: f64) -> glam::DVec2 {
    for timed in &sub_path.segments {
        if t <= timed.end_time {
            let fraction = (t - timed.start_time) / (timed.end_time - timed.start_time);
            let s = fraction.clamp(0.0, 1.0) * timed.segment.length();
            return timed.segment.pose_at(s).position;
        }
    }
    sub_path
        .segments
        .last()
        .expect("segments")
        .segment
        .end_pose()
        .position
}
