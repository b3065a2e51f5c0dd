//! Blocked chains, touching tangents, enclosed circles, and the visibility graph.

use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, DynamicError, DynamicParams, NoAlternativeReason, Solver,
    leg_alternatives, plan_sub_path,
};
use datamule_geometry::{Rotation, SafetyHull, Segment, safety_hull};
use datamule_transmission::PAPER_NODE_DATA;
use glam::DVec2;
use std::f64::consts::TAU;

use crate::checker::check_sub_path;
use crate::generators::{R_MIN, circle, problem};

fn disc(x: f64, y: f64) -> SafetyHull {
    // A point obstacle with d_safe <= Rmin: one corner circle of radius Rmin.
    safety_hull(&[DVec2::new(x, y)], 2.0, R_MIN).expect("valid obstacle")
}

fn all_free(hulls: &[SafetyHull], segments: &[Segment]) -> bool {
    segments
        .iter()
        .all(|piece| hulls.iter().all(|hull| !hull.enters(piece)))
}

#[test]
fn detour_blocked_by_a_second_obstacle_is_detoured_again() {
    let from = circle(0.0, 0.0, 4.0, Rotation::CounterClockwise);
    let to = circle(100.0, 0.0, 4.0, Rotation::CounterClockwise);
    // The direct tangent runs along y = -4; a wide obstacle sits on it.
    let wide = safety_hull(
        &[
            DVec2::new(45.0, -10.0),
            DVec2::new(55.0, -10.0),
            DVec2::new(55.0, 2.0),
            DVec2::new(45.0, 2.0),
        ],
        4.0,
        R_MIN,
    )
    .expect("valid obstacle");
    let first = leg_alternatives(
        &from,
        &to,
        std::slice::from_ref(&wide),
        &AlternativeParams::paper(),
    )
    .expect("viable");
    assert_eq!(first.len(), 2);
    // Put a second obstacle in the middle of the first tangent of every detour.
    let mut hulls = vec![wide];
    for alternative in &first {
        let Segment::Line(line) = alternative.segments[0] else {
            panic!("a detour starts with a tangent");
        };
        let middle = (line.from + line.to) / 2.0;
        hulls.push(disc(middle.x, middle.y));
    }
    let alternatives = leg_alternatives(&from, &to, &hulls, &AlternativeParams::paper())
        .expect("viable after a second detour");
    assert!(!alternatives.is_empty());
    for alternative in &alternatives {
        assert!(all_free(&hulls, &alternative.segments));
        // Never the same hull twice.
        let mut seen: Vec<usize> = alternative.passes.iter().map(|pass| pass.hull).collect();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), alternative.passes.len());
        assert!(alternative.passes.iter().any(|pass| pass.hull == 0));
    }
    assert!(
        alternatives.iter().any(|alt| alt.passes.len() >= 2),
        "a chain of two detours"
    );
    // Depth 1 cannot get past both: the first detours are blocked and not detoured again.
    let shallow = leg_alternatives(
        &from,
        &to,
        &hulls,
        &AlternativeParams::paper().max_detour_depth(1),
    );
    assert_eq!(
        shallow,
        Err(DynamicError::NoAlternative {
            from: "circle at (0, 0)".into(),
            to: "circle at (100, 0)".into(),
            reason: NoAlternativeReason::Blocked {
                max_detour_depth: 1
            },
        })
    );
    // Depth 2 is enough for a chain of two.
    let deeper = leg_alternatives(
        &from,
        &to,
        &hulls,
        &AlternativeParams::paper().max_detour_depth(2),
    )
    .expect("viable at depth 2");
    assert!(deeper.iter().all(|alt| alt.passes.len() >= 2));
}

#[test]
fn tangent_touching_a_hull_is_not_blocked() {
    let from = circle(0.0, 0.0, 4.0, Rotation::CounterClockwise);
    let to = circle(100.0, 0.0, 4.0, Rotation::CounterClockwise);
    // The tangent runs along y = -4; a disc of radius Rmin centred at y = -8 touches it.
    let hulls = vec![disc(50.0, -8.0)];
    let alternatives =
        leg_alternatives(&from, &to, &hulls, &AlternativeParams::paper()).expect("viable");
    assert_eq!(alternatives.len(), 1);
    assert!(alternatives[0].passes.is_empty());
    assert!((alternatives[0].length - 100.0).abs() < 1e-9);
    // A hull whose top edge lies along the tangent (d_safe = 6, Rmin = 4: corners 2 m out
    // from the rectangle, boundary 6 m out, at y = -4).
    let rectangle = [
        DVec2::new(40.0, -20.0),
        DVec2::new(60.0, -20.0),
        DVec2::new(60.0, -10.0),
        DVec2::new(40.0, -10.0),
    ];
    let flat = vec![safety_hull(&rectangle, 6.0, R_MIN).expect("valid obstacle")];
    assert!(flat[0].signed_distance(DVec2::new(50.0, -4.0)).abs() < 1e-9);
    let alternatives =
        leg_alternatives(&from, &to, &flat, &AlternativeParams::paper()).expect("viable");
    assert!(alternatives[0].passes.is_empty());
    assert!((alternatives[0].length - 100.0).abs() < 1e-9);
}

#[test]
fn circle_running_into_a_hull_is_a_typed_error() {
    let start = circle(0.0, 0.0, 4.0, Rotation::CounterClockwise);
    let n1 = circle(40.0, 0.0, 4.0, Rotation::Clockwise);
    let end = circle(80.0, 0.0, 4.0, Rotation::CounterClockwise);
    let problem = problem((start, 0.0), &[(n1, 0.0, PAPER_NODE_DATA)], (end, 0.0));
    let hulls = vec![disc(40.0, 6.0)];
    assert_eq!(
        plan_sub_path(&problem, &hulls, &DynamicParams::new()),
        Err(DynamicError::CircleBlocked {
            node: "n1".into(),
            hull: 0
        })
    );
}

#[test]
fn circle_that_cannot_be_left_gives_an_error_naming_both_nodes() {
    // A ring of touching discs around the start circle: every way out enters one of them.
    let start = circle(0.0, 0.0, 4.0, Rotation::CounterClockwise);
    let n1 = circle(60.0, 0.0, 4.0, Rotation::Clockwise);
    let end = circle(60.0, 40.0, 4.0, Rotation::CounterClockwise);
    let problem = problem((start, 0.0), &[(n1, 0.0, PAPER_NODE_DATA)], (end, 0.0));
    let ring = 16;
    let hulls: Vec<SafetyHull> = (0..ring)
        .map(|k| {
            let angle = TAU * k as f64 / ring as f64;
            disc(14.0 * angle.cos(), 14.0 * angle.sin())
        })
        .collect();
    let params = DynamicParams::new().alternatives(AlternativeParams::paper().max_routes(2000));
    match plan_sub_path(&problem, &hulls, &params) {
        Err(DynamicError::NoAlternative { from, to, .. }) => {
            assert_eq!((from.as_str(), to.as_str()), ("start", "n1"));
        }
        other => panic!("expected no alternative, got {other:?}"),
    }
}

#[test]
fn visibility_graph_finds_a_leg_the_tree_cannot() {
    // Overlapping circles of opposite rotations have no direction-correct tangent; going
    // around a distant hull is still possible.
    let from = circle(0.0, 0.0, 5.0, Rotation::CounterClockwise);
    let to = circle(7.0, 0.0, 5.0, Rotation::Clockwise);
    let hulls = vec![disc(3.5, 40.0)];
    let tree = leg_alternatives(&from, &to, &hulls, &AlternativeParams::paper());
    assert!(matches!(
        tree,
        Err(DynamicError::NoAlternative {
            reason: NoAlternativeReason::NoTangent(_),
            ..
        })
    ));
    let params = AlternativeParams::paper().source(AlternativeSource::Visibility);
    let found = leg_alternatives(&from, &to, &hulls, &params).expect("around the hull");
    assert!(!found.is_empty());
    for alternative in &found {
        assert_eq!(alternative.passes.len(), 1);
        assert!(all_free(&hulls, &alternative.segments));
        let path = datamule_geometry::Path::new(alternative.segments.clone());
        assert!(path.max_position_gap() < 1e-9 && path.max_heading_gap() < 1e-9);
        // Leaves `from` and joins `to` with their headings.
        let leave = alternative.segments[0].start_pose();
        let join = alternative.segments[alternative.segments.len() - 1].end_pose();
        assert!((leave.position - from.point_at(alternative.depart_angle)).length() < 1e-9);
        assert!(
            datamule_geometry::angle_difference(
                leave.heading,
                from.heading_at(alternative.depart_angle)
            )
            .abs()
                < 1e-9
        );
        assert!((join.position - to.point_at(alternative.arrive_angle)).length() < 1e-9);
        assert!(
            datamule_geometry::angle_difference(
                join.heading,
                to.heading_at(alternative.arrive_angle)
            )
            .abs()
                < 1e-9
        );
    }
}

#[test]
fn visibility_alternatives_are_shortest_first_and_include_the_trees_best() {
    let from = circle(0.0, 0.0, 4.0, Rotation::CounterClockwise);
    let to = circle(100.0, 10.0, 6.0, Rotation::Clockwise);
    let hulls = vec![disc(50.0, 5.0), disc(30.0, 25.0), disc(70.0, -20.0)];
    let tree = leg_alternatives(&from, &to, &hulls, &AlternativeParams::paper()).expect("tree");
    let graph = leg_alternatives(
        &from,
        &to,
        &hulls,
        &AlternativeParams::paper().source(AlternativeSource::Visibility),
    )
    .expect("graph");
    assert!(
        graph
            .windows(2)
            .all(|pair| pair[0].length <= pair[1].length)
    );
    // The shortest route of the graph is at most as long as the tree's shortest.
    assert!(graph[0].length <= tree[0].length + 1e-9);
    let both = leg_alternatives(
        &from,
        &to,
        &hulls,
        &AlternativeParams::paper().source(AlternativeSource::Both),
    )
    .expect("both");
    assert!(both.len() >= tree.len().max(graph.len()).min(16));
    for alternative in graph.iter().chain(&both) {
        assert!(all_free(&hulls, &alternative.segments));
    }
}

#[test]
fn sub_path_around_several_obstacles_is_viable_for_every_source_and_solver() {
    let start = circle(0.0, 0.0, 4.0, Rotation::CounterClockwise);
    let n1 = circle(60.0, 5.0, 5.0, Rotation::Clockwise);
    let n2 = circle(110.0, 40.0, 6.0, Rotation::CounterClockwise);
    let end = circle(40.0, 60.0, 4.0, Rotation::Clockwise);
    let problem = problem(
        (start, 0.5),
        &[(n1, 1.0, PAPER_NODE_DATA), (n2, 4.0, 2.0 * PAPER_NODE_DATA)],
        (end, 2.0),
    );
    let hulls = vec![
        disc(30.0, 0.0),
        disc(85.0, 25.0),
        disc(75.0, 45.0),
        disc(20.0, 35.0),
    ];
    for source in [
        AlternativeSource::Tree,
        AlternativeSource::Visibility,
        AlternativeSource::Both,
    ] {
        for solver in [Solver::Aco, Solver::Exact] {
            let params = DynamicParams::new()
                .alternatives(AlternativeParams::paper().source(source))
                .solver(solver);
            let sub_path = plan_sub_path(&problem, &hulls, &params).expect("viable");
            check_sub_path(&problem, &hulls, &sub_path);
        }
    }
}
