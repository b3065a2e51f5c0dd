//! Random fields with one visiting sequence, shared by the `gap` example and the benches.

use std::f64::consts::TAU;

use datamule_aco_dynamic::{EndStop, SensorStop, StartStop, SubPathProblem};
use datamule_geometry::{DirectedCircle, Rotation, SafetyHull, Segment, safety_hulls};
use datamule_timing::NodeMotion;
use datamule_transmission::{PAPER_NODE_DATA, RateModel};
use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The paper's robot speed, m/s.
pub const SPEED: f64 = 4.0;
/// The paper's minimum turning radius, m.
pub const R_MIN: f64 = 4.0;
/// The side of the square field, m.
pub const FIELD: f64 = 200.0;

/// The case of `seed`: `stops` sensors and `obstacles` obstacles (retrying seeds that do not
/// fit).
#[allow(dead_code)] // Not every user needs it.
pub fn seeded_case(seed: u64, stops: usize, obstacles: usize) -> (SubPathProblem, Vec<SafetyHull>) {
    seeded_case_in(seed, stops, obstacles, FIELD)
}

/// As [`seeded_case`] in a square field of side `field` metres.
#[allow(dead_code)] // Not every user needs it.
pub fn seeded_case_in(
    seed: u64,
    stops: usize,
    obstacles: usize,
    field: f64,
) -> (SubPathProblem, Vec<SafetyHull>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    loop {
        if let Some(case) = random_case_in(&mut rng, stops, obstacles, field) {
            return case;
        }
    }
}

/// A random field and one visiting sequence, or `None` when the circles do not fit.
#[allow(dead_code)] // Not every user needs it.
pub fn random_case(
    rng: &mut ChaCha8Rng,
    stops: usize,
    obstacles: usize,
) -> Option<(SubPathProblem, Vec<SafetyHull>)> {
    random_case_in(rng, stops, obstacles, FIELD)
}

/// As [`random_case`] in a square field of side `field` metres.
pub fn random_case_in(
    rng: &mut ChaCha8Rng,
    stops: usize,
    obstacles: usize,
    field: f64,
) -> Option<(SubPathProblem, Vec<SafetyHull>)> {
    let polygons: Vec<Vec<DVec2>> = (0..obstacles)
        .map(|_| {
            let center = DVec2::new(
                rng.random_range(10.0..field - 10.0),
                rng.random_range(10.0..field - 10.0),
            );
            let size = rng.random_range(2.0..9.0);
            (0..rng.random_range(1..=5))
                .map(|_| center + size * DVec2::from_angle(rng.random_range(0.0..TAU)))
                .collect()
        })
        .collect();
    let hulls = safety_hulls(&polygons, 2.0, R_MIN).ok()?;
    let mut circles: Vec<DirectedCircle> = Vec::new();
    let mut attempts = 0;
    while circles.len() < stops + 2 {
        attempts += 1;
        if attempts > 10_000 {
            return None;
        }
        let radius = f64::from(rng.random_range(4u8..=8));
        let center = DVec2::new(
            rng.random_range(radius..field - radius),
            rng.random_range(radius..field - radius),
        );
        let rotation = if rng.random::<bool>() {
            Rotation::CounterClockwise
        } else {
            Rotation::Clockwise
        };
        let circle = DirectedCircle::new(center, radius, rotation).ok()?;
        let apart = circles
            .iter()
            .all(|other| (other.center - center).length() > other.radius + radius + 2.0);
        let loop_arc = Segment::Arc(circle.arc(0.0, TAU));
        if apart && hulls.iter().all(|hull| !hull.enters(&loop_arc)) {
            circles.push(circle);
        }
    }
    // Nearest-neighbour order from the start, the end last.
    let end = circles.pop()?;
    let mut ordered = vec![circles.remove(0)];
    while !circles.is_empty() {
        let last = ordered[ordered.len() - 1].center;
        let (index, _) = circles.iter().enumerate().min_by(|a, b| {
            (a.1.center - last)
                .length()
                .total_cmp(&(b.1.center - last).length())
        })?;
        ordered.push(circles.remove(index));
    }
    let motion = |circle: DirectedCircle, rng: &mut ChaCha8Rng| {
        NodeMotion::new(circle, rng.random_range(0.0..TAU), SPEED).ok()
    };
    let sensors = ordered[1..]
        .iter()
        .enumerate()
        .map(|(index, circle)| {
            Some(SensorStop {
                id: format!("n{}", index + 1),
                motion: motion(*circle, rng)?,
                data_bytes: PAPER_NODE_DATA,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    let problem = SubPathProblem::new(
        SPEED,
        RateModel::paper(R_MIN).ok()?,
        StartStop::new("start", ordered[0], rng.random_range(0.0..TAU)),
        sensors,
        EndStop {
            id: "end".into(),
            motion: motion(end, rng)?,
        },
    );
    Some((problem, hulls))
}
