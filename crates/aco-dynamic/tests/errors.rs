//! Bad input gives typed errors.

use datamule_aco_dynamic::{
    AlternativeParams, DynamicError, DynamicParams, SensorStop, plan_sub_path, time_sub_path,
};
use datamule_geometry::{Rotation, safety_hull};
use datamule_timing::NodeMotion;
use datamule_transmission::{PAPER_NODE_DATA, RateModel};
use glam::DVec2;

use crate::generators::{R_MIN, circle, problem};

fn simple() -> datamule_aco_dynamic::SubPathProblem {
    problem(
        (circle(0.0, 0.0, 4.0, Rotation::CounterClockwise), 0.0),
        &[(
            circle(40.0, 0.0, 5.0, Rotation::Clockwise),
            0.0,
            PAPER_NODE_DATA,
        )],
        (circle(80.0, 0.0, 4.0, Rotation::CounterClockwise), 0.0),
    )
}

#[test]
fn bad_speed_is_rejected() {
    let mut problem = simple();
    problem.speed = 0.0;
    assert_eq!(
        plan_sub_path(&problem, &[], &DynamicParams::new()),
        Err(DynamicError::InvalidSpeed { speed: 0.0 })
    );
}

#[test]
fn node_speed_must_match_the_robot() {
    let mut problem = simple();
    let node_circle = *problem.stops[0].motion.circle();
    problem.stops[0] = SensorStop {
        id: "n1".into(),
        motion: NodeMotion::new(node_circle, 0.0, 3.0).expect("valid"),
        data_bytes: PAPER_NODE_DATA,
    };
    assert!(matches!(
        plan_sub_path(&problem, &[], &DynamicParams::new()),
        Err(DynamicError::SpeedMismatch { node, .. }) if node == "n1"
    ));
}

#[test]
fn circle_tighter_than_rmin_is_rejected() {
    let mut problem = simple();
    problem.start.circle.radius = 3.0;
    assert!(matches!(
        plan_sub_path(&problem, &[], &DynamicParams::new()),
        Err(DynamicError::CircleTooTight { node, radius, r_min }) if node == "start" && radius == 3.0 && r_min == 4.0
    ));
}

#[test]
fn hull_tighter_than_rmin_is_rejected() {
    let problem = simple();
    let hull = safety_hull(&[DVec2::new(20.0, 30.0)], 1.0, 2.0).expect("valid");
    assert!(matches!(
        plan_sub_path(&problem, &[hull], &DynamicParams::new()),
        Err(DynamicError::HullTooSharp { hull: 0, .. })
    ));
}

#[test]
fn bad_data_and_angles_are_rejected() {
    let mut problem = simple();
    problem.stops[0].data_bytes = -1.0;
    assert!(matches!(
        plan_sub_path(&problem, &[], &DynamicParams::new()),
        Err(DynamicError::InvalidInput {
            what: "data bytes",
            ..
        })
    ));
    let mut problem = simple();
    problem.start.start_angle = f64::NAN;
    assert!(matches!(
        plan_sub_path(&problem, &[], &DynamicParams::new()),
        Err(DynamicError::InvalidInput {
            what: "start angle",
            ..
        })
    ));
}

#[test]
fn bad_parameters_are_rejected() {
    let problem = simple();
    for params in [
        DynamicParams::new().q0(1.5),
        DynamicParams::new().n_cycles(0),
        DynamicParams::new().n_ants(0),
        DynamicParams::new().alpha(f64::NAN),
        DynamicParams::new().beta(-1.0),
        DynamicParams::new().initial_pheromone(0.0),
        DynamicParams::new().deposit_time_floor(0.0),
        DynamicParams::new().alternatives(AlternativeParams::paper().max_alternatives(0)),
    ] {
        assert!(matches!(
            plan_sub_path(&problem, &[], &params),
            Err(DynamicError::InvalidParameter { .. })
        ));
    }
}

#[test]
fn bad_choice_is_rejected() {
    let problem = simple();
    let params = AlternativeParams::paper();
    assert!(matches!(
        time_sub_path(&problem, &[], &params, &[0]),
        Err(DynamicError::InvalidChoice { .. })
    ));
    assert_eq!(
        time_sub_path(&problem, &[], &params, &[0, 1]),
        Err(DynamicError::InvalidChoice {
            leg: 1,
            index: 1,
            count: 1
        })
    );
}

#[test]
fn out_of_range_everywhere_is_a_typed_error() {
    // One zone only (d <= Rmin): a node reached farther away can never be read.
    let mut problem = simple();
    problem.rates = RateModel::paper(R_MIN)
        .expect("valid")
        .with_zones(1)
        .expect("valid");
    // Node 1's circle has radius 5, so chords reach 10 m; the end node's too for the upload.
    match plan_sub_path(&problem, &[], &DynamicParams::new()) {
        Ok(sub_path) => {
            assert!(sub_path.visits[0].distance <= R_MIN);
            assert!(sub_path.end_visit.distance <= R_MIN);
        }
        Err(DynamicError::OutOfRange { distance, max, .. }) => {
            assert!(distance > max);
            assert_eq!(max, R_MIN);
        }
        Err(other) => panic!("unexpected {other}"),
    }
}

#[test]
fn messages_are_lowercase_without_trailing_period() {
    let errors = [
        DynamicError::InvalidSpeed { speed: -1.0 },
        DynamicError::CircleBlocked {
            node: "n1".into(),
            hull: 2,
        },
        DynamicError::EmptyHull { hull: 0 },
    ];
    for error in errors {
        let message = error.to_string();
        assert!(
            message.chars().next().is_some_and(char::is_lowercase),
            "{message}"
        );
        assert!(!message.ends_with('.'));
    }
}

#[test]
fn non_finite_circles_and_hulls_are_rejected() {
    let mut problem = simple();
    problem.start.circle.center.x = f64::INFINITY;
    assert!(matches!(
        plan_sub_path(&problem, &[], &DynamicParams::new()),
        Err(DynamicError::InvalidInput {
            what: "circle centre",
            ..
        })
    ));
    let problem = simple();
    let mut hull = safety_hull(&[DVec2::new(20.0, 30.0)], 1.0, R_MIN).expect("valid");
    hull.corners[0].y = f64::NAN;
    assert!(matches!(
        plan_sub_path(&problem, std::slice::from_ref(&hull), &DynamicParams::new()),
        Err(DynamicError::InvalidInput {
            what: "hull corner",
            ..
        })
    ));
    hull.corners.clear();
    assert_eq!(
        plan_sub_path(&problem, &[hull], &DynamicParams::new()),
        Err(DynamicError::EmptyHull { hull: 0 })
    );
}

#[test]
fn nothing_to_download_takes_no_time_even_out_of_range() {
    let mut problem = simple();
    problem.rates = RateModel::paper(R_MIN)
        .expect("valid")
        .with_zones(1)
        .expect("valid");
    problem.stops[0].data_bytes = 0.0;
    let sub_path = plan_sub_path(&problem, &[], &DynamicParams::new()).expect("viable");
    assert_eq!(sub_path.visits[0].download_time, 0.0);
    assert_eq!(sub_path.visits[0].loops, 0);
    assert_eq!(sub_path.end_visit.download_time, 0.0);
    assert_eq!(sub_path.t_full, sub_path.end_visit.arrival_time);
}
