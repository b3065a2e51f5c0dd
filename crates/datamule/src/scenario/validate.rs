//! The geometric checks of a scenario, after the field-level ones of `datamule-format`
//! ([`ScenarioFile::field_problems`]): the safety hulls can be built (Definition 2), no node
//! circle enters one, and every leg has its direction-correct tangent.

use datamule_format::{ScenarioFile, ScenarioProblem, Subject};
use datamule_geometry::{
    Arc, DirectedCircle, HullIndex, SafetyHull, Segment, meeting_pairs, safety_hulls,
    tangent_directed,
};
use datamule_transmission::RateModel;
use glam::DVec2;

use super::build::directed_circle;

/// Every problem of `model`, or the safety hulls of its obstacles when there is none.
///
/// # Algorithm
/// 1. The field-level problems ([`ScenarioFile::field_problems`]).
/// 2. The geometric problems, looking only at the circles and obstacles that passed step 1
///    ([`ScenarioFile::sound_circles`], [`ScenarioFile::sound_obstacles`]): impossible legs,
///    then the safety hulls, then circles entering a hull.
/// 3. The problems in file order: the geometric ones stand before those of the solver
///    section, which comes last in the file.
pub(super) fn validate(model: &ScenarioFile) -> Result<Vec<SafetyHull>, Vec<ScenarioProblem>> {
    let mut problems = model.field_problems();
    let mut geometric = Vec::new();
    let circles = Circles::of(model);
    check_legs(&mut geometric, &circles);
    check_start_data(&mut geometric, model, &circles);
    let hulls = hulls(&mut geometric, model);
    if let Some((hulls, file_index)) = &hulls {
        check_hull_corners(&mut geometric, hulls, file_index);
        check_hull_entries(&mut geometric, &circles, hulls, file_index);
    }
    let solver_at = problems
        .iter()
        .position(|problem| matches!(problem, ScenarioProblem::SolverOutOfRange { .. }))
        .unwrap_or(problems.len());
    problems.splice(solver_at..solver_at, geometric);
    match hulls {
        Some((hulls, _)) if problems.is_empty() => Ok(hulls),
        _ => Err(problems),
    }
}

/// The sound node circles by kind, each with the node it belongs to.
struct Circles {
    starts: Vec<(Subject, DirectedCircle)>,
    end_nodes: Vec<(Subject, DirectedCircle)>,
    sensors: Vec<(Subject, DirectedCircle)>,
}

impl Circles {
    fn of(model: &ScenarioFile) -> Circles {
        let mut circles = Circles {
            starts: Vec::new(),
            end_nodes: Vec::new(),
            sensors: Vec::new(),
        };
        for (subject, spec) in model.sound_circles() {
            let Some(circle) = directed_circle(spec) else {
                continue;
            };
            let list = match subject {
                Subject::Start { .. } => &mut circles.starts,
                Subject::End { .. } => &mut circles.end_nodes,
                _ => &mut circles.sensors,
            };
            list.push((subject, circle));
        }
        circles
    }
}

/// Every start → sensor, sensor → sensor and sensor → end leg between sound circles must have
/// its direction-correct tangent.
///
/// # Algorithm
/// A tangent can only be missing when the circles overlap or contain one another, when their
/// centres coincide (within [`datamule_geometry::CONCENTRIC_TOLERANCE`] times their scale) or
/// when their distance overflows (`TangentError`), so only the pairs whose grown boxes meet
/// ([`leg_box`], [`meeting_pairs`]) are checked, in `O(n log n + pairs)` instead of every pair.
/// The legs are checked and reported in the order of a full scan: each start's sensors, then
/// each sensor's later sensors and the end nodes.
fn check_legs(problems: &mut Vec<ScenarioProblem>, circles: &Circles) {
    // All circles in one list: starts, sensors, end nodes; a leg runs from the lower index.
    let all: Vec<&(Subject, DirectedCircle)> = circles
        .starts
        .iter()
        .chain(&circles.sensors)
        .chain(&circles.end_nodes)
        .collect();
    let sensors = circles.starts.len()..circles.starts.len() + circles.sensors.len();
    let boxes: Vec<(DVec2, DVec2)> = all.iter().map(|(_, circle)| leg_box(circle)).collect();
    for (from, to) in meeting_pairs(&boxes) {
        // Start → sensor, sensor → sensor, sensor → end: at least one end is a sensor, and the
        // lower index never belongs to an end node nor the higher one to a start node.
        if !(sensors.contains(&from) || sensors.contains(&to)) {
            continue;
        }
        let (from, to) = (all[from], all[to]);
        // The tangent exists one way exactly when it exists the other way (containment and
        // overlap are symmetric), so each pair is checked once.
        if let Err(reason) = tangent_directed(&from.1, &to.1) {
            problems.push(ScenarioProblem::ImpossibleLeg {
                from: from.0.clone(),
                to: to.0.clone(),
                reason: reason.to_string(),
            });
        }
    }
}

/// A start node with data must be in radio range of its robot: both drive the start circle at
/// the same speed, so the chord between the robot's `start_angle` and the node's
/// `initial_angle` is their distance for ever, and no waiting helps.
fn check_start_data(problems: &mut Vec<ScenarioProblem>, model: &ScenarioFile, circles: &Circles) {
    let Some(rates) = model.robot.r_min().and_then(|r_min| {
        RateModel::new(model.rate.base_rate, r_min)
            .and_then(|rates| rates.with_zones(model.rate.zones))
            .ok()
    }) else {
        return;
    };
    for (subject, circle) in &circles.starts {
        let Subject::Start { index, .. } = subject else {
            continue;
        };
        let Some(start) = model.agents.get(*index).filter(|start| start.data > 0.0) else {
            continue;
        };
        let Some(distance) = super::build::start_distance(start, *circle, model.robot.speed) else {
            continue;
        };
        if matches!(rates.zone(distance), Ok(None)) {
            problems.push(ScenarioProblem::StartDataOutOfRange {
                subject: subject.clone(),
                data: start.data,
                distance,
                max: rates.max_distance(),
            });
        }
    }
}

/// A box around `circle` that meets the box of every circle it may have no direction-correct
/// tangent with: its radius plus the concentric tolerance at its scale, grown by a relative
/// `1e-9` for rounding. Centres beyond `1e100` m make a box the index pairs with every circle.
fn leg_box(circle: &DirectedCircle) -> (DVec2, DVec2) {
    let scale = 1.0 + circle.center.length();
    let half =
        (circle.radius + datamule_geometry::CONCENTRIC_TOLERANCE * scale) * (1.0 + 1e-9) + 1e-300;
    (
        circle.center - DVec2::splat(half),
        circle.center + DVec2::splat(half),
    )
}

/// The safety hulls of the sound obstacles (Definition 2), with the file index of each sound
/// obstacle; `None` without a valid `Rmin` and `d_safe`, or when the hulls cannot be built.
fn hulls(
    problems: &mut Vec<ScenarioProblem>,
    model: &ScenarioFile,
) -> Option<(Vec<SafetyHull>, Vec<usize>)> {
    let r_min = model.robot.r_min()?;
    let d_safe = model.robot.safe_distance()?;
    let (file_index, polygons): (Vec<usize>, Vec<Vec<DVec2>>) = model
        .sound_obstacles()
        .map(|(index, obstacle)| {
            let vertices = obstacle.vertices.iter().map(|v| DVec2::from_array(*v));
            (index, vertices.collect())
        })
        .unzip();
    match safety_hulls(&polygons, d_safe, r_min) {
        Ok(hulls) => Some((hulls, file_index)),
        Err(reason) => {
            problems.push(ScenarioProblem::HullConstruction {
                reason: reason.to_string(),
            });
            None
        }
    }
}

/// The most corners a safety hull may have: every tangent and collision query of the planner
/// walks a hull's corners, and the number of queries grows with them too, so planning around a
/// hull grows with the square of its corners (a round obstacle of 300 points planned in 0.9 s,
/// 1000 in 14 s, 3000 not within minutes, release build). A scenario with a hull beyond it is
/// invalid ([`datamule_format::ScenarioProblem::HullTooDetailed`], naming the obstacle).
pub const MAX_HULL_CORNERS: usize = 256;

/// No safety hull may have more than [`MAX_HULL_CORNERS`] corners (a round pond drawn with
/// 10 000 points: planning around it took minutes).
fn check_hull_corners(
    problems: &mut Vec<ScenarioProblem>,
    hulls: &[SafetyHull],
    file_index: &[usize],
) {
    for hull in hulls
        .iter()
        .filter(|hull| hull.corners.len() > MAX_HULL_CORNERS)
    {
        let index = hull
            .sources
            .first()
            .map_or(0, |&s| file_index.get(s).copied().unwrap_or(s));
        problems.push(ScenarioProblem::HullTooDetailed {
            subject: Subject::Obstacle { index },
            corners: hull.corners.len(),
            limit: MAX_HULL_CORNERS,
        });
    }
}

/// No node circle may enter a safety hull: the robot drives whole loops on them. A hull is
/// named by the first obstacle it covers (`file_index` maps hull sources to `obstacles`).
fn check_hull_entries(
    problems: &mut Vec<ScenarioProblem>,
    circles: &Circles,
    hulls: &[SafetyHull],
    file_index: &[usize],
) {
    let all = circles
        .starts
        .iter()
        .chain(&circles.sensors)
        .chain(&circles.end_nodes);
    // The hierarchy gives exactly the hulls a scan of every hull would (ascending), looking
    // only at those whose boxes meet the circle's.
    let index = HullIndex::new(hulls.to_vec());
    for (subject, circle) in all {
        let loop_arc = Segment::Arc(Arc {
            center: circle.center,
            radius: circle.radius,
            start_angle: 0.0,
            sweep: std::f64::consts::TAU,
        });
        for hull in index.entered_by(&loop_arc) {
            let index = index[hull]
                .sources
                .first()
                .map_or(0, |&s| file_index.get(s).copied().unwrap_or(s));
            problems.push(ScenarioProblem::CircleEntersHull {
                subject: subject.clone(),
                obstacle: Subject::Obstacle { index },
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = datamule_testkit::fixtures::SMALL_SCENARIO;

    fn model(text: &str) -> ScenarioFile {
        ScenarioFile::from_ron_str(text, "<ron>").expect("parses")
    }

    fn invalid(text: &str) -> Vec<ScenarioProblem> {
        match validate(&model(text)) {
            Err(problems) => problems,
            Ok(_) => panic!("expected problems"),
        }
    }

    /// The full scan [`check_legs`] replaced: every start → sensor, sensor → later sensor and
    /// sensor → end pair.
    fn legs_by_full_scan(circles: &Circles) -> Vec<ScenarioProblem> {
        let mut problems = Vec::new();
        let mut leg = |from: &(Subject, DirectedCircle), to: &(Subject, DirectedCircle)| {
            if let Err(reason) = tangent_directed(&from.1, &to.1) {
                problems.push(ScenarioProblem::ImpossibleLeg {
                    from: from.0.clone(),
                    to: to.0.clone(),
                    reason: reason.to_string(),
                });
            }
        };
        for start in &circles.starts {
            for sensor in &circles.sensors {
                leg(start, sensor);
            }
        }
        for (index, from) in circles.sensors.iter().enumerate() {
            for to in &circles.sensors[index + 1..] {
                leg(from, to);
            }
            for end in &circles.end_nodes {
                leg(from, end);
            }
        }
        problems
    }

    #[test]
    fn indexed_leg_check_reports_what_the_full_scan_reports_in_its_order() {
        use datamule_geometry::Rotation;
        // 3 starts, 300 sensors and 2 end nodes packed so that many overlap, touch, contain or
        // coincide, plus one circle so far away that its legs overflow.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut circle = |index: usize, id: String, kind: usize, far: bool| {
            let center = if far {
                DVec2::splat(1e200)
            } else if index.is_multiple_of(37) {
                DVec2::new(50.0, 50.0)
            } else {
                DVec2::new(300.0 * next(), 300.0 * next())
            };
            let radius = 4.0 + 4.0 * next();
            let rotation = if next() < 0.5 {
                Rotation::Clockwise
            } else {
                Rotation::CounterClockwise
            };
            let subject = match kind {
                0 => Subject::Start { index, id },
                1 => Subject::Sensor { index, id },
                _ => Subject::End { index, id },
            };
            (
                subject,
                DirectedCircle::new(center, radius, rotation).expect("valid circle"),
            )
        };
        let circles = Circles {
            starts: (0..3)
                .map(|i| circle(i, format!("S{i}"), 0, false))
                .collect(),
            sensors: (0..300)
                .map(|i| circle(i, format!("N{i}"), 1, i == 150))
                .collect(),
            end_nodes: (0..2)
                .map(|i| circle(i, format!("E{i}"), 2, false))
                .collect(),
        };
        let mut problems = Vec::new();
        check_legs(&mut problems, &circles);
        let expected = legs_by_full_scan(&circles);
        assert!(
            expected.len() > 300,
            "the set is dense: {} problems",
            expected.len()
        );
        assert_eq!(problems, expected);
    }

    #[test]
    fn small_scenario_is_valid() {
        assert_eq!(validate(&model(SMALL)).map(|hulls| hulls.len()), Ok(1));
    }

    #[test]
    fn overlapping_opposite_circles_make_an_impossible_leg() {
        // N1 is clockwise at (50, 50) r 5; a counter-clockwise node 6 m away overlaps it.
        let text = SMALL.replace(
            "(id: \"N2\", center: (70.0, 60.0), radius: 8.0, rotation: clockwise",
            "(id: \"N2\", center: (56.0, 50.0), radius: 4.0, rotation: ccw",
        );
        let problems = invalid(&text);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(matches!(
            &problems[0],
            ScenarioProblem::ImpossibleLeg { from: Subject::Sensor { id, .. }, to: Subject::Sensor { id: to, .. }, .. }
                if id == "N1" && to == "N2"
        ));
    }

    #[test]
    fn circle_entering_a_safety_hull_is_reported() {
        // The obstacle at (25, 70)-(30, 80) with d_safe 1 reaches x = 19; a circle at x = 14
        // with radius 6 reaches x = 20.
        let text = SMALL.replace(
            "(id: \"N1\", center: (50.0, 50.0), radius: 5.0",
            "(id: \"N1\", center: (14.0, 75.0), radius: 6.0",
        );
        let problems = invalid(&text);
        assert_eq!(
            problems,
            vec![ScenarioProblem::CircleEntersHull {
                subject: Subject::Sensor {
                    index: 0,
                    id: "N1".into()
                },
                obstacle: Subject::Obstacle { index: 0 },
            }]
        );
        // 2 m further left it clears the hull.
        let text = text.replace("center: (14.0, 75.0)", "center: (12.0, 75.0)");
        assert!(validate(&model(&text)).is_ok());
    }

    #[test]
    fn a_hull_is_named_by_its_obstacle_after_a_skipped_one() {
        // Obstacle 0 lies far outside (skipped for the hulls); the circle enters obstacle 1's
        // hull, which must be named obstacles[1], not the first hull's position.
        let text = SMALL
            .replace(
                "obstacles: [(vertices: [(20.0, 70.0), (30.0, 70.0), (25.0, 80.0)])]",
                "obstacles: [(vertices: [(1.0e6, 1.0e6)]), \
                 (vertices: [(20.0, 70.0), (30.0, 70.0), (25.0, 80.0)])]",
            )
            .replace(
                "(id: \"N1\", center: (50.0, 50.0), radius: 5.0",
                "(id: \"N1\", center: (14.0, 75.0), radius: 6.0",
            );
        let problems = invalid(&text);
        assert!(
            matches!(problems[..], [ScenarioProblem::VertexFarOutside { .. }, _]),
            "{problems:?}"
        );
        assert_eq!(
            problems[1],
            ScenarioProblem::CircleEntersHull {
                subject: Subject::Sensor {
                    index: 0,
                    id: "N1".into()
                },
                obstacle: Subject::Obstacle { index: 1 },
            }
        );
    }

    #[test]
    fn geometric_problems_stand_before_the_solver_section() {
        // The solver section comes last in the file, so its problems are listed last.
        let text = SMALL
            .replace(
                "(id: \"N1\", center: (50.0, 50.0), radius: 5.0",
                "(id: \"N1\", center: (14.0, 75.0), radius: 6.0",
            )
            .replace("cluster: (cycles: 10)", "cluster: (cycles: 0)");
        let problems = invalid(&text);
        assert!(
            matches!(
                problems[..],
                [
                    ScenarioProblem::CircleEntersHull { .. },
                    ScenarioProblem::SolverOutOfRange { .. }
                ]
            ),
            "{problems:?}"
        );
    }
}
