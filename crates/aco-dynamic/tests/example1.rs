//! The paper's Example 1 (Fig. 1): Start, one node, End; one obstacle blocks the only
//! direction-correct tangent between C_Start and C_1.

use datamule_aco_dynamic::{
    AlternativeParams, Decision, DynamicParams, Solver, leg_alternatives, plan_sub_path,
    time_sub_path,
};
use datamule_geometry::{Rotation, SafetyHull, Segment, safety_hull, tangent_directed};
use datamule_transmission::PAPER_NODE_DATA;
use glam::DVec2;

use crate::checker::check_sub_path;
use crate::generators::{R_MIN, SPEED, circle, problem};

/// Start positive (counter-clockwise), N1 negative (clockwise), End positive, as in Fig. 1 (a).
fn field() -> (datamule_aco_dynamic::SubPathProblem, Vec<SafetyHull>) {
    let start = circle(0.0, 0.0, 4.0, Rotation::CounterClockwise);
    let n1 = circle(60.0, 0.0, 5.0, Rotation::Clockwise);
    let end = circle(60.0, 50.0, 6.0, Rotation::CounterClockwise);
    let square = [
        DVec2::new(25.0, -2.0),
        DVec2::new(29.0, -2.0),
        DVec2::new(29.0, 2.0),
        DVec2::new(25.0, 2.0),
    ];
    let hulls = vec![safety_hull(&square, 3.0, R_MIN).expect("valid obstacle")];
    let problem = problem((start, 1.0), &[(n1, 2.5, PAPER_NODE_DATA)], (end, 0.3));
    (problem, hulls)
}

#[test]
fn the_obstacle_blocks_the_only_direction_correct_tangent() {
    let (problem, hulls) = field();
    let circles = problem.circles();
    let tangent = tangent_directed(&circles[0], &circles[1]).expect("disjoint circles");
    assert!(hulls[0].enters(&Segment::Line(tangent.line)));
    let onward = tangent_directed(&circles[1], &circles[2]).expect("disjoint circles");
    assert!(!hulls[0].enters(&Segment::Line(onward.line)));
}

#[test]
fn blocked_leg_has_exactly_two_alternatives_one_per_side() {
    let (problem, hulls) = field();
    let circles = problem.circles();
    let alternatives = leg_alternatives(
        &circles[0],
        &circles[1],
        &hulls,
        &AlternativeParams::paper(),
    )
    .expect("viable leg");
    assert_eq!(alternatives.len(), 2);
    let mut sides: Vec<Rotation> = alternatives
        .iter()
        .map(|alt| {
            assert_eq!(alt.passes.len(), 1);
            assert_eq!(alt.passes[0].hull, 0);
            alt.passes[0].rotation
        })
        .collect();
    sides.sort_by_key(|rotation| rotation.sign() as i32);
    assert_eq!(sides, vec![Rotation::Clockwise, Rotation::CounterClockwise]);
    for alt in &alternatives {
        // T1, the wrap O1 around the hull, T2.
        assert!(matches!(alt.segments.first(), Some(Segment::Line(_))));
        assert!(matches!(alt.segments.last(), Some(Segment::Line(_))));
        assert!(alt.segments.iter().all(|piece| !hulls[0].enters(piece)));
        let length: f64 = alt.segments.iter().map(Segment::length).sum();
        assert!((length - alt.length).abs() < 1e-9);
        // The pieces start and end on the two circles at the reported angles.
        let first = alt.segments[0].start_pose().position;
        let last = alt.segments[alt.segments.len() - 1].end_pose().position;
        assert!((first - circles[0].point_at(alt.depart_angle)).length() < 1e-9);
        assert!((last - circles[1].point_at(alt.arrive_angle)).length() < 1e-9);
        // Longer than the blocked straight tangent.
        let direct = tangent_directed(&circles[0], &circles[1]).expect("tangent");
        assert!(alt.length > direct.line.length());
    }
    let onward = leg_alternatives(
        &circles[1],
        &circles[2],
        &hulls,
        &AlternativeParams::paper(),
    )
    .expect("viable leg");
    assert_eq!(onward.len(), 1);
    assert!(onward[0].passes.is_empty());
}

#[test]
fn chosen_path_has_the_smaller_t_full_which_is_the_sum_of_its_parts() {
    let (problem, hulls) = field();
    let params = AlternativeParams::paper();
    let first = time_sub_path(&problem, &hulls, &params, &[0, 0]).expect("timed");
    let second = time_sub_path(&problem, &hulls, &params, &[1, 0]).expect("timed");
    assert_eq!(first.decided_by, Decision::Given);
    for timed in [&first, &second] {
        check_sub_path(&problem, &hulls, timed);
        let formula = t_full_by_the_papers_formula(&problem, timed);
        assert!(
            (formula - timed.t_full).abs() < 1e-9,
            "{formula} vs {}",
            timed.t_full
        );
    }
    let best = first.t_full.min(second.t_full);
    for solver in [Solver::Exact, Solver::Aco, Solver::Auto] {
        let planned = plan_sub_path(&problem, &hulls, &DynamicParams::paper().solver(solver))
            .expect("viable");
        check_sub_path(&problem, &hulls, &planned);
        assert_eq!(planned.t_full, best, "{solver:?}");
        let expected = if first.t_full <= second.t_full { 0 } else { 1 };
        assert_eq!(planned.chosen, vec![expected, 0]);
    }
}

/// t_full = t_Start^(v) + |T1| + |O1| + |T2| + t_1^(v) + |T3| + t_End^(v) (lengths over v),
/// each stay recomputed from the node's motion and the rate model.
fn t_full_by_the_papers_formula(
    problem: &datamule_aco_dynamic::SubPathProblem,
    sub_path: &datamule_aco_dynamic::SubPath,
) -> f64 {
    let circles = problem.circles();
    let (to_n1, to_end) = (&sub_path.legs[0], &sub_path.legs[1]);
    let start = &circles[0];
    let t_start =
        start.sweep_to(problem.start.start_angle, to_n1.depart_angle) * start.radius / SPEED;
    let arrival = t_start + to_n1.length / SPEED;
    let node = &problem.stops[0].motion;
    let distance = node
        .phase_distance(to_n1.arrive_angle, arrival)
        .expect("finite");
    let download = problem
        .rates
        .contact_time(PAPER_NODE_DATA, distance)
        .expect("in range");
    let visit = node
        .visit(to_n1.arrive_angle, arrival, download, to_end.depart_angle)
        .expect("visit");
    let t_1 = visit.dwell;
    let end_arrival = arrival + t_1 + to_end.length / SPEED;
    let end = &problem.end.motion;
    let end_distance = end
        .phase_distance(to_end.arrive_angle, end_arrival)
        .expect("finite");
    let t_end = problem
        .rates
        .contact_time(PAPER_NODE_DATA, end_distance)
        .expect("in range");
    // Summed in the order of the paper's formula; the planner sums in driving order too.
    ((t_start + to_n1.length / SPEED) + t_1 + to_end.length / SPEED) + t_end
}

/// Issue 17: the work limit, in stays on circles. The colony is refused before any walk when
/// `cycles × ants × circles` exceeds it; the exact search errs when it reaches it (and `auto`
/// falls back to the colony instead); just enough work passes.
#[test]
fn the_work_limit_refuses_the_colony_and_stops_the_exact_search() {
    use datamule_aco_dynamic::DynamicError;
    let (problem, hulls) = field();
    // Three circles (Start, N1, End): 10 cycles × 2 ants × 3 circles = 60 stays.
    let colony = DynamicParams::paper().n_cycles(10).n_ants(2);
    assert!(plan_sub_path(&problem, &hulls, &colony.max_stays(60)).is_ok());
    assert_eq!(
        plan_sub_path(&problem, &hulls, &colony.max_stays(59)).map(|_| ()),
        Err(DynamicError::WorkLimit {
            search: "algorithm 5",
            stays: 60.0,
            limit: 59
        })
    );
    let exact = DynamicParams::new().solver(Solver::Exact);
    assert!(plan_sub_path(&problem, &hulls, &exact).is_ok());
    assert!(matches!(
        plan_sub_path(&problem, &hulls, &exact.max_stays(1)),
        Err(DynamicError::WorkLimit {
            search: "the exact branch and bound",
            limit: 1,
            ..
        })
    ));
    let auto = DynamicParams::new().max_stays(1).n_cycles(1).n_ants(1);
    let error = plan_sub_path(&problem, &hulls, &auto).expect_err("the colony needs 3 stays");
    assert!(matches!(
        error,
        DynamicError::WorkLimit {
            search: "algorithm 5",
            ..
        }
    ));
    let fallback = plan_sub_path(&problem, &hulls, &auto.max_stays(3)).expect("colony fits");
    assert_eq!(fallback.decided_by, Decision::Colony);
}
