//! The verifier's re-derivations checked against the planner crates they must agree with: the
//! rate staircase against `datamule-transmission`, node orbits and loop counts against
//! `datamule-timing`, the safety hulls, hull depths and clearances against `datamule-geometry`,
//! and segment reading against the library's record conversion. (The verifier itself depends
//! on none of these crates; these tests are where the two meet.)

use std::f64::consts::TAU;

use datamule_format::{RotationSpec, SegmentRecord, SegmentRole};
use datamule_geometry::{DirectedCircle, Rotation};
use datamule_verify::checks::{loops_agree, swept_angle};
use datamule_verify::distance::{convex_hull, distance_segment_polygon};
use datamule_verify::hull::safety_hulls;
use datamule_verify::model::{Orbit, Staircase, TimedSegment};
use datamule_verify::path::{self, Segment};
use glam::DVec2;

/// The verifier's piece for a geometry-crate piece.
fn ours(piece: &datamule_geometry::Segment) -> Segment {
    match *piece {
        datamule_geometry::Segment::Line(line) => Segment::Line(path::Line {
            from: line.from,
            to: line.to,
        }),
        datamule_geometry::Segment::Arc(arc) => Segment::Arc(path::Arc {
            center: arc.center,
            radius: arc.radius,
            start_angle: arc.start_angle,
            sweep: arc.sweep,
        }),
    }
}

fn rotation_spec(rotation: Rotation) -> RotationSpec {
    match rotation {
        Rotation::CounterClockwise => RotationSpec::CounterClockwise,
        Rotation::Clockwise => RotationSpec::Clockwise,
    }
}

#[test]
fn staircase_agrees_with_the_transmission_crate() {
    for zones in [1_u8, 3, 7, 12] {
        let model = datamule_transmission::RateModel::new(250_000.0, 4.0)
            .and_then(|m| m.with_zones(zones))
            .expect("valid model");
        let rates = Staircase {
            base_rate: 250_000.0,
            r_min: 4.0,
            zones,
        };
        // Every bound, just above and below it, and a fine sweep.
        let mut distances: Vec<f64> = (0..=4000).map(|i| f64::from(i) * 0.01).collect();
        for zone in 1..=zones {
            let bound = (f64::from(zone) + 1.0) / 2.0 * 4.0;
            distances.extend([bound, bound.next_up(), bound.next_down()]);
        }
        for d in distances {
            let expected = model.rate(d).expect("valid distance");
            assert_eq!(rates.rate(d), expected, "rate at {d} with {zones} zones");
            let zone = model.zone(d).expect("valid distance").map(|z| z.index);
            assert_eq!(rates.zone(d), zone, "zone at {d}");
            if let Some(index) = zone {
                assert_eq!(rates.zone_rate(index), expected);
            }
        }
    }
}

#[test]
fn orbit_agrees_with_the_timing_crate() {
    for (rotation, initial_angle) in [
        (Rotation::Clockwise, 0.3),
        (Rotation::CounterClockwise, -2.0),
    ] {
        let circle =
            DirectedCircle::new(DVec2::new(3.0, -1.0), 6.0, rotation).expect("valid circle");
        let motion = datamule_timing::NodeMotion::new(circle, initial_angle, 4.0).expect("valid");
        let orbit = Orbit {
            center: circle.center,
            radius: 6.0,
            rotation: rotation_spec(rotation),
            initial_angle,
            speed: 4.0,
        };
        for i in 0..100 {
            let t = f64::from(i) * 0.731;
            let expected = motion.position_at(t).expect("finite time");
            assert!((orbit.position_at(t) - expected).length() < 1e-9, "t = {t}");
        }
    }
}

/// The timing crate's count passes; one more passes only when the partial turn is within the
/// tolerance of a full turn, one fewer only when it is within the tolerance of none.
fn assert_only_neighbours_at_whole_turns(visit: &datamule_timing::Visit) {
    let stay = [TimedSegment {
        segment: ours(&datamule_geometry::Segment::Arc(visit.arc())),
        start_time: 0.0,
        end_time: 0.0,
    }];
    let (swept, tolerance) = swept_angle(&stay);
    assert_eq!(swept, visit.sweep.abs());
    let rest = swept - TAU * f64::from(visit.loops);
    assert!(loops_agree(visit.loops, swept, tolerance), "{visit:?}");
    assert_eq!(
        loops_agree(visit.loops + 1, swept, tolerance),
        rest >= TAU - tolerance,
        "{visit:?}"
    );
    if visit.loops > 0 {
        assert_eq!(
            loops_agree(visit.loops - 1, swept, tolerance),
            rest <= tolerance,
            "{visit:?}"
        );
    }
}

/// The verifier's loop definition agrees with `datamule-timing`'s (the planner's) counts: its
/// count passes, one more or one fewer fails, at sensor stays (partial turn plus loops) and at
/// uploads (full turns completed), including stays that end on a whole turn.
#[test]
fn loop_counts_agree_with_the_timing_crate() {
    for rotation in [Rotation::CounterClockwise, Rotation::Clockwise] {
        let circle =
            DirectedCircle::new(DVec2::new(20.0, -7.0), 6.0, rotation).expect("valid circle");
        let motion = datamule_timing::NodeMotion::new(circle, 0.4, 4.0).expect("valid motion");
        let period = motion.period();
        let mut checked = 0;
        for i in 0..40_u32 {
            let arrival_angle = -3.0 + 0.37 * f64::from(i);
            let arrival_time = 1.3 * f64::from(i);
            // Departure angles on the far side, just past the arrival and exactly at it.
            for departure_angle in [arrival_angle + 2.0, arrival_angle + 1e-12, arrival_angle] {
                // Downloads shorter than the direct travel, a few loops, and exactly whole
                // periods after the direct travel.
                let direct = circle.sweep_to(arrival_angle, departure_angle);
                let direct_time = direct / motion.angular_speed();
                for download in [
                    0.0,
                    0.25 * f64::from(i) * period,
                    direct_time + 3.0 * period,
                ] {
                    let visit = motion
                        .visit(arrival_angle, arrival_time, download, departure_angle)
                        .expect("valid visit");
                    assert_only_neighbours_at_whole_turns(&visit);
                    checked += 1;
                }
            }
            for upload in [0.3 * f64::from(i) * period, f64::from(i % 4) * period] {
                let finish = motion
                    .finish(arrival_angle, arrival_time, upload)
                    .expect("valid upload");
                assert_only_neighbours_at_whole_turns(&finish);
                checked += 1;
            }
        }
        assert_eq!(checked, 40 * (3 * 3 + 2));
    }
}

#[test]
fn hull_depth_agrees_with_the_geometry_crate() {
    // A small deterministic sweep of pieces against a triangle's and a segment's hulls.
    let obstacles = [
        vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 1.0),
            DVec2::new(4.0, 8.0),
        ],
        vec![DVec2::new(-3.0, 2.0), DVec2::new(6.0, -4.0)],
    ];
    for (obstacle, d_safe) in obstacles.iter().zip([1.0, 6.0]) {
        let hull = datamule_geometry::safety_hull(obstacle, d_safe, 4.0).expect("valid hull");
        let own = safety_hulls(std::slice::from_ref(obstacle), d_safe, 4.0).expect("builds");
        for i in 0..40 {
            let a = f64::from(i) * 0.37;
            let from = DVec2::new(-15.0 + 0.9 * f64::from(i), 20.0 * a.sin());
            let to = DVec2::new(18.0 * a.cos(), -12.0 + 0.6 * f64::from(i));
            let pieces = [
                datamule_geometry::Segment::Line(datamule_geometry::Line { from, to }),
                datamule_geometry::Segment::Arc(datamule_geometry::Arc {
                    center: from,
                    radius: 4.0 + f64::from(i % 5),
                    start_angle: a,
                    sweep: if i % 2 == 0 { 2.5 } else { -7.0 },
                }),
            ];
            for piece in pieces {
                let mine = ours(&piece);
                // Our depth stops at the corner radius once the piece reaches the corner
                // polygon (the distance is then zero); the geometry crate goes on inside.
                let theirs = hull.penetration(&piece).min(hull.corner_radius);
                for core in [&hull.corners, &own[0].core] {
                    let depth =
                        (hull.corner_radius - distance_segment_polygon(&mine, core)).max(0.0);
                    assert!(
                        (depth - theirs).abs() < 1e-9,
                        "piece {piece:?}: {depth} vs {theirs}"
                    );
                }
                let clearance = distance_segment_polygon(&mine, &convex_hull(obstacle));
                assert!((clearance - hull.clearance_to_obstacle(&piece)).abs() < 1e-9);
            }
        }
    }
}

/// The verifier builds the same hulls as the planner's geometry crate (Definition 2): the same
/// grouping of obstacles, and corner polygons that agree point for point up to rounding, on
/// points, segments, triangles and overlapping clusters, for `d_safe` below, at and above
/// `Rmin`.
#[test]
fn safety_hulls_agree_with_the_geometry_crate() {
    let mut layouts: Vec<Vec<Vec<DVec2>>> = vec![
        vec![vec![DVec2::new(5.0, 5.0)]],
        vec![vec![DVec2::new(0.0, 0.0), DVec2::new(0.0, 9.0)]],
        vec![
            vec![
                DVec2::new(0.0, 0.0),
                DVec2::new(1.0, 0.0),
                DVec2::new(0.0, 1.0),
            ],
            vec![DVec2::new(100.0, 0.0)],
            vec![DVec2::new(3.0, 0.0), DVec2::new(4.0, 1.0)],
        ],
    ];
    // Deterministic pseudo-random clusters, some overlapping, with repeated and collinear
    // points.
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1_u64 << 53) as f64
    };
    for _ in 0..30 {
        let mut layout = Vec::new();
        for _ in 0..(1 + (next() * 6.0) as usize) {
            let centre = DVec2::new(next() * 80.0, next() * 80.0);
            let mut points: Vec<DVec2> = (0..(1 + (next() * 7.0) as usize))
                .map(|_| centre + DVec2::new(next() * 12.0 - 6.0, next() * 12.0 - 6.0))
                .collect();
            points.push(points[0]);
            points.push(points[0].lerp(points[points.len() - 2], 0.5));
            layout.push(points);
        }
        layouts.push(layout);
    }
    for layout in &layouts {
        for d_safe in [0.0, 1.5, 4.0, 7.0] {
            let theirs = datamule_geometry::safety_hulls(layout, d_safe, 4.0).expect("builds");
            let mine = safety_hulls(layout, d_safe, 4.0).expect("builds");
            assert_eq!(mine.len(), theirs.len(), "{layout:?} d_safe {d_safe}");
            for (own, hull) in mine.iter().zip(&theirs) {
                assert_eq!(own.obstacle, hull.sources[0]);
                assert_eq!(own.inflation, hull.corner_radius);
                assert_eq!(
                    own.core.len(),
                    hull.corners.len(),
                    "{layout:?} d_safe {d_safe}"
                );
                for corner in &hull.corners {
                    let nearest = own
                        .core
                        .iter()
                        .map(|c| c.distance(*corner))
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        nearest < 1e-9,
                        "corner {corner} of {layout:?} d_safe {d_safe}"
                    );
                }
            }
        }
    }
}

/// Reading a plan's segment records gives the library's pieces: the same length and the same
/// pose along them.
#[test]
fn segment_records_read_as_the_library_reads_them() {
    let records = [
        SegmentRecord::Line {
            role: SegmentRole::Travel,
            from: [1.0, -2.0],
            to: [7.5, 3.25],
            start_time: 0.0,
            end_time: 1.0,
        },
        SegmentRecord::Arc {
            role: SegmentRole::Visit,
            center: [-3.0, 4.0],
            radius: 5.5,
            start_angle: 2.0,
            sweep: -9.0,
            start_time: 0.0,
            end_time: 1.0,
        },
        SegmentRecord::Arc {
            role: SegmentRole::Obstacle,
            center: [10.0, 0.0],
            radius: 4.0,
            start_angle: -0.5,
            sweep: 1.25,
            start_time: 0.0,
            end_time: 1.0,
        },
    ];
    for record in &records {
        let theirs = datamule::record::record_segment(record);
        let mine = Segment::from_record(record);
        assert_eq!(mine.length(), theirs.length());
        for i in 0..=20 {
            let s = theirs.length() * f64::from(i) / 20.0;
            let (a, b) = (mine.pose_at(s), theirs.pose_at(s));
            assert!(
                (a.position - b.position).length() < 1e-12,
                "{record:?} at {s}"
            );
            assert!((a.heading - b.heading).abs() < 1e-12, "{record:?} at {s}");
        }
        assert_eq!(mine.curvature(), theirs.curvature());
    }
}
