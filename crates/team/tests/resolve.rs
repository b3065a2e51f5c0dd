//! Prioritized separation by waiting loops and jogs, on hand-made robots that share an end
//! circle.

use std::f64::consts::TAU;

use datamule_geometry::{Arc, Line, Rotation, Segment, jogged_line};
use datamule_team::{
    AfterUpload, Delays, SeparationError, Timed, TimedPiece, Trajectory, closest_approach,
    pair_horizon, separate,
};
use glam::DVec2;

const SPEED: f64 = 4.0;
const END: DVec2 = DVec2::new(0.0, 0.0);
const END_RADIUS: f64 = 4.0;

/// A robot that loops `1 + waits[0]` times on a start circle of radius `start_radius` whose
/// lowest point is `(x, 30)`, drives straight down to the end circle's top (with a jog of
/// `jogs[0]` metres in the line's middle, `None` when it does not fit), and uploads for 30 s on
/// it clockwise (headings do not matter to distances).
fn jogging_robot(x: f64, start_radius: f64, delays: &Delays) -> Option<Timed> {
    let loops = 1.0 + f64::from(delays.waits.first().copied().unwrap_or(0));
    let start_center = DVec2::new(x, 30.0 + start_radius);
    let start = Segment::Arc(Arc {
        center: start_center,
        radius: start_radius,
        start_angle: -std::f64::consts::FRAC_PI_2,
        sweep: loops * TAU,
    });
    let top = END + DVec2::new(0.0, END_RADIUS);
    let line = Line {
        from: DVec2::new(x, 30.0),
        to: top,
    };
    let jog = delays.jogs.first().copied().unwrap_or(0.0);
    let travel = if jog > 0.0 {
        jogged_line(
            &line,
            jog,
            4.0,
            Rotation::CounterClockwise,
            0.5 * line.length(),
        )?
    } else {
        vec![Segment::Line(line)]
    };
    let upload = Segment::Arc(Arc {
        center: END,
        radius: END_RADIUS,
        start_angle: std::f64::consts::FRAC_PI_2,
        sweep: -30.0 * SPEED / END_RADIUS,
    });
    let mut time = 0.0;
    let pieces: Vec<TimedPiece> = std::iter::once(start)
        .chain(travel)
        .chain([upload])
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
    let departures = vec![pieces[0].end_time];
    Some(Timed {
        trajectory: Trajectory::new(pieces),
        departures,
    })
}

/// [`jogging_robot`] without jogs: an error for any delay but waiting loops.
fn robot(x: f64, start_radius: f64, delays: &Delays) -> Result<Timed, ()> {
    if delays.jogs.iter().any(|&j| j > 0.0) {
        return Err(());
    }
    jogging_robot(x, start_radius, delays).ok_or(())
}

fn undelayed(x: f64, start_radius: f64) -> Timed {
    robot(x, start_radius, &Delays::none(1)).unwrap()
}

fn x_of(index: usize) -> f64 {
    if index == 0 { -20.0 } else { 20.0 }
}

fn min_distance(robots: &[Timed], after: AfterUpload) -> f64 {
    let (a, b) = (&robots[0].trajectory, &robots[1].trajectory);
    closest_approach(a, b, pair_horizon(a, b, after), 1e-6).distance
}

#[test]
fn a_waiting_loop_separates_two_robots_uploading_on_one_circle() {
    // Mirror images: both reach the end circle's top at the same instant.
    let radius = 5.0;
    let robots = vec![undelayed(-20.0, radius), undelayed(20.0, radius)];
    assert!(
        min_distance(&robots, AfterUpload::Circle) < 0.1,
        "the test needs a conflict to start with"
    );
    let separated = separate(&robots, 1.0, AfterUpload::Circle, |index, delays| {
        robot(x_of(index), radius, delays)
    })
    .expect("one loop on a 5 m circle shifts the phase on the 4 m end circle");
    assert!(min_distance(&separated.robots, AfterUpload::Circle) >= 1.0 - 1e-6);
    // Exactly one robot waited, and only as long as needed.
    let waited: Vec<u32> = separated
        .delays
        .iter()
        .map(|d| d.waits.iter().sum())
        .collect();
    assert_eq!(waited.iter().filter(|&&w| w > 0).count(), 1, "{waited:?}");
    assert!(waited.iter().sum::<u32>() <= 2, "{waited:?}");
}

#[test]
fn loops_of_the_end_circle_s_period_cannot_help_and_the_error_names_the_agents() {
    // A start circle of the end circle's radius: a loop there is a loop of the end node too,
    // so the robots meet at the same phase however long one waits.
    let radius = END_RADIUS;
    let robots = vec![undelayed(-20.0, radius), undelayed(20.0, radius)];
    let error = separate(&robots, 1.0, AfterUpload::Circle, |index, delays| {
        robot(x_of(index), radius, delays)
    })
    .expect_err("no waiting loop changes the phase");
    let SeparationError::Unresolved {
        first,
        second,
        separation,
        ..
    } = &error;
    assert_ne!(first, second);
    assert_eq!(*separation, 1.0);
    let message = error.to_string();
    assert!(
        message.contains("agents 1 and 2") || message.contains("agents 2 and 1"),
        "{message}"
    );
}

#[test]
fn robots_already_apart_are_left_alone() {
    // One robot a loop later than the other: apart by some margin; ask for half of it.
    let once = Delays {
        waits: vec![1],
        jogs: vec![0.0],
    };
    let far = vec![undelayed(-20.0, 5.0), robot(20.0, 5.0, &once).unwrap()];
    let min = min_distance(&far, AfterUpload::Circle);
    let separated = separate(&far, min * 0.5, AfterUpload::Circle, |_, _| {
        Err::<Timed, ()>(())
    })
    .expect("apart");
    assert_eq!(separated.delays, vec![Delays::none(1), Delays::none(1)]);
    assert_eq!(separated.robots, far);
}

#[test]
fn docking_robots_only_wait_until_the_other_has_left() {
    // Equal radii: no loop shifts the phase, but with docking robots the later one only has to
    // arrive after the earlier one's 30 s upload: five loops of 2π s.
    let radius = END_RADIUS;
    let robots = vec![undelayed(-20.0, radius), undelayed(20.0, radius)];
    let separated = separate(&robots, 1.0, AfterUpload::Dock, |index, delays| {
        robot(x_of(index), radius, delays)
    })
    .expect("waiting out the other robot's upload works");
    assert!(min_distance(&separated.robots, AfterUpload::Dock) >= 1.0 - 1e-6);
    let waited: u32 = separated.delays.iter().flat_map(|d| &d.waits).sum();
    assert_eq!(waited, 5, "{:?}", separated.delays);
    // Circling robots could never be separated this way (the test above).
    assert!(min_distance(&separated.robots, AfterUpload::Circle) < 1.0);
}

#[test]
fn a_short_jog_separates_robots_that_no_waiting_loop_can() {
    // The end circle's radius on the start circles: loops cannot help (the test above), but a
    // jog of a metre or two on the way down shifts the phase on the end circle continuously.
    let radius = END_RADIUS;
    let robots = vec![undelayed(-20.0, radius), undelayed(20.0, radius)];
    let separated = separate(&robots, 1.0, AfterUpload::Circle, |index, delays| {
        jogging_robot(x_of(index), radius, delays).ok_or(())
    })
    .expect("a jog shifts the phase");
    assert!(min_distance(&separated.robots, AfterUpload::Circle) >= 1.0 - 1e-6);
    let jogged: Vec<f64> = separated.delays.iter().map(|d| d.jogs[0]).collect();
    assert!(
        separated.delays.iter().all(|d| d.waits == [0]),
        "{:?}",
        separated.delays
    );
    assert_eq!(jogged.iter().filter(|&&j| j > 0.0).count(), 1, "{jogged:?}");
    // Two robots 1 m apart on a 4 m circle are 2 asin(1/8) · 4 ≈ 1.0 m apart along it: a
    // jog of at most 2 m (the ladder's next step past that) is enough.
    let delay = jogged.iter().sum::<f64>() / SPEED;
    assert!(delay > 0.0 && delay <= 2.0 / SPEED, "{delay} s");
    let ends: Vec<f64> = separated
        .robots
        .iter()
        .map(|r| r.trajectory.end_time())
        .collect();
    let before = robots[0].trajectory.end_time();
    assert!(
        ends.iter().all(|&end| end <= before + 2.0 / SPEED + 1e-9),
        "{ends:?}"
    );
}
