//! The closest-approach search against brute force and closed forms.

use std::f64::consts::{PI, TAU};

use datamule_geometry::{Arc, Line, Segment};
use datamule_team::{TimedPiece, Trajectory, closest_approach, first_conflict};
use glam::DVec2;
use proptest::prelude::*;

const SPEED: f64 = 4.0;

/// Pieces back to back from `t = 0` at `SPEED`.
fn trajectory(segments: Vec<Segment>) -> Trajectory {
    let mut time = 0.0;
    let pieces = segments
        .into_iter()
        .map(|segment| {
            let start_time = time;
            time += segment.length() / SPEED;
            TimedPiece {
                segment,
                start_time,
                end_time: time,
            }
        })
        .collect();
    Trajectory::new(pieces)
}

fn point() -> impl Strategy<Value = DVec2> {
    (-30.0..30.0, -30.0..30.0).prop_map(|(x, y)| DVec2::new(x, y))
}

/// One step of a path: a line to a point, or an arc of a circle through the current point.
#[derive(Debug, Clone)]
enum Step {
    LineTo(DVec2),
    Arc { radius: f64, phase: f64, sweep: f64 },
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        point().prop_map(Step::LineTo),
        (4.0..8.0, -PI..PI, -3.0 * TAU..3.0 * TAU).prop_map(|(radius, phase, sweep)| Step::Arc {
            radius,
            phase,
            sweep
        }),
    ]
}

/// A continuous path from `start` (positions join; headings need not, distances do not care).
fn chain(start: DVec2, steps: Vec<Step>) -> Vec<Segment> {
    let mut at = start;
    steps
        .into_iter()
        .map(|step| {
            let segment = match step {
                Step::LineTo(to) => Segment::Line(Line { from: at, to }),
                Step::Arc {
                    radius,
                    phase,
                    sweep,
                } => Segment::Arc(Arc {
                    center: at - radius * DVec2::from_angle(phase),
                    radius,
                    start_angle: phase,
                    sweep,
                }),
            };
            at = segment.end_pose().position;
            segment
        })
        .collect()
}

fn robot() -> impl Strategy<Value = Trajectory> {
    (point(), prop::collection::vec(step(), 1..4))
        .prop_map(|(start, steps)| trajectory(chain(start, steps)))
}

/// The minimum over samples every `step` seconds, and the step's error bound `2 v step / 2`.
fn brute_force(a: &Trajectory, b: &Trajectory, horizon: f64, step: f64) -> (f64, f64) {
    let samples = (horizon / step).ceil() as usize;
    let min = (0..=samples)
        .map(|i| (i as f64 * step).min(horizon))
        .map(|t| a.position(t).distance(b.position(t)))
        .fold(f64::INFINITY, f64::min);
    (min, SPEED * step)
}

proptest! {
    #![proptest_config(datamule_testkit::proptest_config(24))]

    /// Never above a sampled distance (it is a minimum), and not below the true minimum, which
    /// dense samples bound from below up to their step's error.
    #[test]
    fn closest_approach_brackets_the_sampled_minimum(a in robot(), b in robot()) {
        let horizon = a.end_time().max(b.end_time()) + 5.0;
        let tolerance = 1e-6;
        let closest = closest_approach(&a, &b, horizon, tolerance);
        let (sampled, error) = brute_force(&a, &b, horizon, 1e-3);
        prop_assert!(closest.distance <= sampled + tolerance, "{} > sampled {}", closest.distance, sampled);
        prop_assert!(closest.distance >= sampled - error - tolerance, "{} < sampled {} - {}", closest.distance, sampled, error);
        // The reported instant is real: the distance there is the one reported.
        let there = a.position(closest.time).distance(b.position(closest.time));
        prop_assert!((there - closest.distance).abs() < 1e-9);
    }

    /// The first conflict is a real conflict, and no sample before it is in conflict.
    #[test]
    fn first_conflict_is_the_earliest(a in robot(), b in robot(), separation in 0.5..20.0f64) {
        let horizon = a.end_time().max(b.end_time()) + 5.0;
        let tolerance = 1e-6;
        let step = 1e-3;
        match first_conflict(&a, &b, separation, horizon, tolerance) {
            Some(conflict) => {
                let there = a.position(conflict.time).distance(b.position(conflict.time));
                prop_assert!(there < separation);
                if conflict.time > 2.0 * step {
                    let (earlier, error) = brute_force(&a, &b, conflict.time - 2.0 * step, step);
                    prop_assert!(
                        earlier >= separation - error - tolerance,
                        "sampled {earlier} before {}",
                        conflict.time
                    );
                }
            }
            None => {
                let (sampled, _) = brute_force(&a, &b, horizon, step);
                prop_assert!(sampled >= separation - tolerance, "sampled {sampled} < {separation}");
            }
        }
    }
}

#[test]
fn two_lines_meet_at_the_closed_form_minimum() {
    let a = trajectory(vec![Segment::Line(Line {
        from: DVec2::new(0.0, 0.0),
        to: DVec2::new(40.0, 0.0),
    })]);
    let b = Trajectory::new(vec![TimedPiece {
        segment: Segment::Line(Line {
            from: DVec2::new(30.0, -12.0),
            to: DVec2::new(70.0, 8.0),
        }),
        start_time: 0.0,
        end_time: 10.0,
    }]);
    // b's speed (√20 m/s) is not a's: the search takes each robot's own speed.
    let closest = closest_approach(&a, &b, 10.0, 1e-9);
    // Exact: minimise |p_a(t) - p_b(t)| with p_a = (4t, 0), p_b = (30 + 4t, -12 + 2t).
    // Difference (-30, 12 - 2t): minimum 30 at t = 6.
    assert!(
        (closest.distance - 30.0).abs() < 1e-6,
        "{}",
        closest.distance
    );
    assert!((closest.time - 6.0).abs() < 1e-3, "{}", closest.time);
}

#[test]
fn robots_on_one_circle_keep_their_chord() {
    let arc = |start_angle: f64| {
        trajectory(vec![Segment::Arc(Arc {
            center: DVec2::new(5.0, 5.0),
            radius: 4.0,
            start_angle,
            sweep: 6.0 * TAU,
        })])
    };
    let delta = 0.3;
    let closest = closest_approach(&arc(0.0), &arc(delta), 1000.0, 1e-9);
    let chord = 2.0 * 4.0 * (delta / 2.0).sin();
    assert!(
        (closest.distance - chord).abs() < 1e-9,
        "{} vs {chord}",
        closest.distance
    );
    assert!(first_conflict(&arc(0.0), &arc(delta), chord - 1e-3, 1000.0, 1e-6).is_none());
    assert!(first_conflict(&arc(0.0), &arc(delta), chord + 1e-3, 1000.0, 1e-6).is_some());
}

#[test]
fn a_finished_robot_keeps_circling() {
    let robot = trajectory(vec![Segment::Arc(Arc {
        center: DVec2::ZERO,
        radius: 4.0,
        start_angle: 0.0,
        sweep: PI, // 4π m at 4 m/s: at (-4, 0) at t = π s
    })]);
    let later = robot.position(2.0 * PI); // another half turn on
    assert!((later - DVec2::new(4.0, 0.0)).length() < 1e-9, "{later}");
}
