//! Builders and proptest strategies for sub-path problems.

use datamule_aco_dynamic::{EndStop, SensorStop, StartStop, SubPathProblem};
use datamule_geometry::{DirectedCircle, Rotation, SafetyHull, Segment, safety_hulls};
use datamule_timing::NodeMotion;
use datamule_transmission::{PAPER_NODE_DATA, RateModel};
use glam::DVec2;
use proptest::prelude::*;
use std::f64::consts::TAU;

/// A proptest configuration with `default_cases` cases, or `PROPTEST_CASES` when it is set
/// (deep sweeps).
pub fn config(default_cases: u32) -> ProptestConfig {
    datamule_testkit::proptest_config(default_cases)
}

/// The paper's robot: v = 4 m/s, u_M = 1 rad/s, so Rmin = 4 m.
pub const SPEED: f64 = 4.0;
/// The paper's minimum turning radius.
pub const R_MIN: f64 = 4.0;

/// A valid directed circle.
pub fn circle(x: f64, y: f64, radius: f64, rotation: Rotation) -> DirectedCircle {
    DirectedCircle::new(DVec2::new(x, y), radius, rotation).expect("valid circle")
}

/// A node moving on `circle` at the robot's speed.
pub fn motion(circle: DirectedCircle, initial_angle: f64) -> NodeMotion {
    NodeMotion::new(circle, initial_angle, SPEED).expect("valid motion")
}

/// A problem with the paper's rate model: start circle and angle, sensors (circle, initial
/// angle, bytes), end circle and initial angle.
pub fn problem(
    start: (DirectedCircle, f64),
    stops: &[(DirectedCircle, f64, f64)],
    end: (DirectedCircle, f64),
) -> SubPathProblem {
    SubPathProblem::new(
        SPEED,
        RateModel::paper(R_MIN).expect("valid rate model"),
        StartStop::new("start", start.0, start.1),
        stops
            .iter()
            .enumerate()
            .map(|(index, &(circle, angle, bytes))| SensorStop {
                id: format!("n{}", index + 1),
                motion: motion(circle, angle),
                data_bytes: bytes,
            })
            .collect(),
        EndStop {
            id: "end".into(),
            motion: motion(end.0, end.1),
        },
    )
}

fn rotation_of(flag: bool) -> Rotation {
    if flag {
        Rotation::CounterClockwise
    } else {
        Rotation::Clockwise
    }
}

prop_compose! {
    /// A circle in grid cell `(column, row)` of 40 m cells, radius 4..=8 m (Assumption 1).
    fn arb_circle_in(column: usize, row: usize)(
        dx in 10.0..30.0f64,
        dy in 10.0..30.0f64,
        radius in 4u8..=8,
        ccw in any::<bool>(),
    ) -> DirectedCircle {
        circle(40.0 * column as f64 + dx, 40.0 * row as f64 + dy, f64::from(radius), rotation_of(ccw))
    }
}

prop_compose! {
    /// A field of 40 m cells: start, 0-3 sensors and end in distinct cells of a 3 x 3 grid,
    /// point and polygon obstacles anywhere, with the hulls that would enter a circle removed;
    /// about half the start nodes hold data.
    pub fn arb_field()(
        order in Just((0..9usize).collect::<Vec<_>>()).prop_shuffle(),
        n_stops in 0usize..=3,
    )(
        circles in order[..n_stops + 2]
            .iter()
            .map(|&cell| arb_circle_in(cell % 3, cell / 3))
            .collect::<Vec<_>>(),
        angles in prop::collection::vec(0.0..TAU, n_stops + 2),
        data in prop::collection::vec(0.0..2.0 * PAPER_NODE_DATA, n_stops),
        obstacles in prop::collection::vec(
            (0.0..120.0f64, 0.0..120.0f64, prop::collection::vec((-4.0..4.0f64, -4.0..4.0f64), 1..4)),
            0..5,
        ),
        d_safe in 1.0..6.0f64,
        start_node in prop::option::of((-3.0..3.0f64, 0.0..2.0 * PAPER_NODE_DATA)),
    ) -> (SubPathProblem, Vec<SafetyHull>) {
        let (mut problem, hulls) = field_of(&circles, &angles, &data, &obstacles, d_safe);
        // About half the start nodes hold data, some phase away from the robot (every chord of
        // a circle of at most 2 Rmin is within the paper's seven zones).
        if let Some((offset, bytes)) = start_node {
            let angle = problem.start.start_angle;
            problem.start = problem.start.with_node(angle + offset, bytes);
        }
        (problem, hulls)
    }
}

prop_compose! {
    /// One leg: two disjoint circles 30-120 m apart with random rotations and radii, and 1-6
    /// obstacles scattered around the segment between them (hulls that would enter a circle
    /// removed).
    pub fn arb_leg()(
        distance in 30.0..120.0f64,
        heading in 0.0..TAU,
        radii in (4u8..=8, 4u8..=8),
        rotations in (any::<bool>(), any::<bool>()),
        obstacles in prop::collection::vec(
            (0.1..0.9f64, -15.0..15.0f64, prop::collection::vec((-5.0..5.0f64, -5.0..5.0f64), 1..4)),
            1..6,
        ),
        d_safe in 1.0..6.0f64,
    ) -> (DirectedCircle, DirectedCircle, Vec<SafetyHull>) {
        let from = circle(0.0, 0.0, f64::from(radii.0), rotation_of(rotations.0));
        let axis = DVec2::from_angle(heading);
        let far = distance * axis;
        let to = circle(far.x, far.y, f64::from(radii.1), rotation_of(rotations.1));
        let points: Vec<Vec<DVec2>> = obstacles
            .iter()
            .map(|(along, across, offsets)| {
                let base = along * far + across * axis.perp();
                offsets.iter().map(|(dx, dy)| base + DVec2::new(*dx, *dy)).collect()
            })
            .collect();
        let hulls = clear_of(safety_hulls(&points, d_safe, R_MIN).expect("valid obstacles"), &[from, to]);
        (from, to, hulls)
    }
}

prop_compose! {
    /// As [`arb_field`] with 4-24 obstacles, so hulls block each other's tangents and wraps.
    pub fn arb_crowded_field()(
        order in Just((0..9usize).collect::<Vec<_>>()).prop_shuffle(),
        n_stops in 1usize..=3,
    )(
        circles in order[..n_stops + 2]
            .iter()
            .map(|&cell| arb_circle_in(cell % 3, cell / 3))
            .collect::<Vec<_>>(),
        angles in prop::collection::vec(0.0..TAU, n_stops + 2),
        data in prop::collection::vec(0.0..2.0 * PAPER_NODE_DATA, n_stops),
        obstacles in prop::collection::vec(
            (0.0..120.0f64, 0.0..120.0f64, prop::collection::vec((-4.0..4.0f64, -4.0..4.0f64), 1..4)),
            4..24,
        ),
        d_safe in 1.0..4.0f64,
    ) -> (SubPathProblem, Vec<SafetyHull>) {
        field_of(&circles, &angles, &data, &obstacles, d_safe)
    }
}

/// Obstacles as `(x, y, vertex offsets)`.
type Scatter = [(f64, f64, Vec<(f64, f64)>)];

/// The sub-path problem through `circles` (start, stops, end) and the hulls of `obstacles`
/// that enter none of them.
fn field_of(
    circles: &[DirectedCircle],
    angles: &[f64],
    data: &[f64],
    obstacles: &Scatter,
    d_safe: f64,
) -> (SubPathProblem, Vec<SafetyHull>) {
    let last = circles.len() - 1;
    let stops: Vec<_> = (1..last)
        .map(|i| (circles[i], angles[i], data[i - 1]))
        .collect();
    let problem = problem(
        (circles[0], angles[0]),
        &stops,
        (circles[last], angles[last]),
    );
    let points: Vec<Vec<DVec2>> = obstacles
        .iter()
        .map(|(x, y, offsets)| {
            offsets
                .iter()
                .map(|(dx, dy)| DVec2::new(x + dx, y + dy))
                .collect()
        })
        .collect();
    let hulls = safety_hulls(&points, d_safe, R_MIN).expect("valid obstacles");
    (problem, clear_of(hulls, circles))
}

/// The `hulls` that enter none of `circles`.
pub fn clear_of(hulls: Vec<SafetyHull>, circles: &[DirectedCircle]) -> Vec<SafetyHull> {
    hulls
        .into_iter()
        .filter(|hull| {
            circles
                .iter()
                .all(|circle| !hull.enters(&Segment::Arc(circle.arc(0.0, TAU))))
        })
        .collect()
}
