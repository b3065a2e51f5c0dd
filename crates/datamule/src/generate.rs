//! Random scenarios in the paper's style (section 5), valid by construction.
//!
//! The generator places the obstacles first, then the end node in the lower-left corner, the
//! start nodes and the sensor nodes by rejection sampling: every circle lies inside the field,
//! keeps [`CIRCLE_GAP`] from every other circle (so every direction-correct tangent exists,
//! whatever the rotations) and [`HULL_GAP`] from every safety hull. The result is validated
//! before it is returned. The same parameters and seed give the same scenario.

use std::f64::consts::TAU;

use datamule_geometry::{SafetyHull, safety_hulls};
use glam::DVec2;
use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::scenario::Scenario;
use datamule_format::{
    CircleSpec, DEFAULT_D_SAFE, DEFAULT_NODE_DATA, EndSpec, FieldSpec, ObstacleSpec, RateSpec,
    RobotSpec, RotationSpec, ScenarioError, ScenarioFile, SensorSpec, SolverSpec, StartSpec,
};

/// The smallest gap between two node circles, metres.
pub const CIRCLE_GAP: f64 = 2.0;
/// The smallest gap between a node circle and a safety hull, metres.
pub const HULL_GAP: f64 = 1.0;
/// How many random positions are tried for one circle or obstacle before giving up.
pub const MAX_ATTEMPTS: usize = 20_000;

/// The field area one generated obstacle needs, m²: the square around its largest outline
/// (18 m across). A field of side `s` holds at most `s² / OBSTACLE_AREA` obstacles (123 in the
/// paper's 200 m field); more are refused before any is placed, since they would only pile up
/// into one hull (100 000 obstacles in a 200 m field ran for minutes merging them).
pub const OBSTACLE_AREA: f64 = 324.0;

/// What to generate.
///
/// # Examples
/// ```
/// use datamule::generate::{generate, GenerateParams};
/// let model = generate(&GenerateParams::new(12, 3, 2).seed(5))?;
/// assert_eq!(model.sensors.len(), 12);
/// assert_eq!(model.agents.len(), 2);
/// assert!(datamule::Scenario::from_file_model(model).is_ok());
/// # Ok::<(), datamule::generate::GenerateError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GenerateParams {
    /// Number of sensor nodes `n`.
    pub nodes: usize,
    /// Number of obstacles `m`.
    pub obstacles: usize,
    /// Number of start nodes (agents) listed.
    pub agents: usize,
    /// Seed of the generator (default 0).
    pub seed: u64,
    /// Side of the square field, metres (default 200, the paper's field).
    pub field_size: f64,
    /// How many of the first sensor nodes get priority 1; the rest get 2 (default: a quarter of
    /// the nodes, rounded up, as the paper's 10 of 40).
    pub top_priority_nodes: Option<usize>,
}

/// Why a scenario could not be generated.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// A count is zero or the field size is not positive: ask for at least one agent and one
    /// node, and at least as many nodes as agents.
    #[error("cannot generate {nodes} nodes for {agents} agents in a {field_size} m field")]
    BadCounts {
        /// Nodes requested.
        nodes: usize,
        /// Agents requested.
        agents: usize,
        /// Field side requested.
        field_size: f64,
    },
    /// The field is too crowded to place everything: use a bigger field or fewer things.
    #[error("could not place {what} after {attempts} attempts: the field is too crowded")]
    Crowded {
        /// What could not be placed, e.g. `sensor node N12`.
        what: String,
        /// Attempts made.
        attempts: usize,
    },
    /// More obstacles than the field holds ([`OBSTACLE_AREA`] each): ask for fewer obstacles
    /// or a bigger field.
    #[error(
        "{obstacles} obstacles do not fit a {field_size} m field: it holds at most {most} \
         ({OBSTACLE_AREA} m² each); lower --obstacles or raise --field (at least {needed:.0} m)"
    )]
    TooManyObstacles {
        /// Obstacles requested.
        obstacles: usize,
        /// Field side requested.
        field_size: f64,
        /// The most obstacles the field holds.
        most: usize,
        /// The smallest field side that holds them, metres.
        needed: f64,
    },
    /// The generated scenario failed validation (a generator bug).
    #[error("the generated scenario is invalid")]
    Invalid(#[source] ScenarioError),
}

impl GenerateParams {
    /// `nodes` sensor nodes, `obstacles` obstacles, `agents` start nodes, seed 0, a 200 m field.
    pub fn new(nodes: usize, obstacles: usize, agents: usize) -> Self {
        GenerateParams {
            nodes,
            obstacles,
            agents,
            seed: 0,
            field_size: 200.0,
            top_priority_nodes: None,
        }
    }

    /// Sets the seed (default 0).
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the field side, metres (default 200).
    pub fn field_size(mut self, size: f64) -> Self {
        self.field_size = size;
        self
    }

    /// Sets how many of the first nodes have priority 1 (default a quarter, rounded up).
    pub fn top_priority_nodes(mut self, count: usize) -> Self {
        self.top_priority_nodes = Some(count);
        self
    }
}

/// Generates a valid scenario in the paper's style.
///
/// Robot and radio take the paper's defaults (`v = 4`, `u_M = 1`, so `Rmin = 4` m); radii cycle
/// through the integers `4, 5, 6, 7, 8` m (`Rmin..2 Rmin`), so 40 nodes give 8 of each;
/// rotations and initial angles are random; every node stores 0.5 MB; the end node `E1` sits in
/// the lower-left corner; start nodes `S1..` and obstacles (random convex polygons, 3 to 6
/// vertices, 6 to 18 m across) are anywhere.
///
/// # Errors
/// [`GenerateError::BadCounts`], [`GenerateError::Crowded`], [`GenerateError::Invalid`].
pub fn generate(params: &GenerateParams) -> Result<ScenarioFile, GenerateError> {
    let size = params.field_size;
    if params.nodes == 0
        || params.agents == 0
        || params.agents > params.nodes
        || !(size.is_finite() && size > 0.0)
    {
        return Err(GenerateError::BadCounts {
            nodes: params.nodes,
            agents: params.agents,
            field_size: size,
        });
    }
    let most = (size * size / OBSTACLE_AREA).floor() as usize;
    if params.obstacles > most {
        return Err(GenerateError::TooManyObstacles {
            obstacles: params.obstacles,
            field_size: size,
            most,
            needed: (params.obstacles as f64 * OBSTACLE_AREA).sqrt().ceil(),
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let robot = RobotSpec::default();
    let r_min = robot.speed / robot.max_turn_rate;

    // Obstacles, away from the lower-left corner where the end node goes.
    let end_center = DVec2::splat(2.0 * r_min + CIRCLE_GAP);
    if end_center.x + r_min > size {
        return Err(GenerateError::Crowded {
            what: "end node E1".into(),
            attempts: 0,
        });
    }
    let mut obstacles: Vec<Vec<DVec2>> = Vec::new();
    for index in 0..params.obstacles {
        let polygon = place(&format!("obstacle {}", index + 1), || {
            // Obstacles keep 10 m from the border (less in tiny fields).
            let border = (size / 4.0).min(10.0);
            let center = DVec2::new(
                rng.random_range(border..size - border),
                rng.random_range(border..size - border),
            );
            let polygon = random_polygon(&mut rng, center);
            let clear_of_end = polygon
                .iter()
                .all(|p| p.distance(end_center) > 2.0 * r_min + DEFAULT_D_SAFE + 2.0 * r_min);
            clear_of_end.then_some(polygon)
        })?;
        obstacles.push(polygon);
    }
    let hulls =
        safety_hulls(&obstacles, DEFAULT_D_SAFE, r_min).map_err(|_| GenerateError::Crowded {
            what: "obstacle hulls".into(),
            attempts: 1,
        })?;

    let mut circles: Vec<(DVec2, f64)> = Vec::new();
    // End node in the lower-left corner.
    let end_radius = r_min;
    circles.push((end_center, end_radius));
    let end = EndSpec {
        circle: CircleSpec {
            id: "E1".into(),
            center: round_point(end_center),
            radius: end_radius,
            rotation: RotationSpec::CounterClockwise,
            angle: 0.0,
        },
    };

    let mut agents = Vec::with_capacity(params.agents);
    for index in 0..params.agents {
        let radius = r_min;
        let center = place(&format!("start node S{}", index + 1), || {
            free_spot(&mut rng, size, radius, &circles, &hulls)
        })?;
        circles.push((center, radius));
        agents.push(StartSpec {
            circle: CircleSpec {
                id: format!("S{}", index + 1),
                center: round_point(center),
                radius,
                rotation: random_rotation(&mut rng),
                angle: round(rng.random_range(0.0..TAU)),
            },
            data: 0.0,
            initial_angle: None,
        });
    }

    let top = params
        .top_priority_nodes
        .unwrap_or(params.nodes.div_ceil(4));
    let mut sensors = Vec::with_capacity(params.nodes);
    for index in 0..params.nodes {
        let radius = r_min + (index % 5) as f64 * (r_min / 4.0);
        let id = format!("N{}", index + 1);
        let center = place(&format!("sensor node {id}"), || {
            free_spot(&mut rng, size, radius, &circles, &hulls)
        })?;
        circles.push((center, radius));
        sensors.push(SensorSpec {
            circle: CircleSpec {
                id,
                center: round_point(center),
                radius,
                rotation: random_rotation(&mut rng),
                angle: round(rng.random_range(0.0..TAU)),
            },
            data: DEFAULT_NODE_DATA,
            priority: if index < top { 1 } else { 2 },
        });
    }

    let model = ScenarioFile {
        name: Some(format!(
            "generated field, seed {} ({} sensors, {} obstacles, {} start nodes)",
            params.seed, params.nodes, params.obstacles, params.agents
        )),
        field: FieldSpec {
            boundary: true,
            width: size,
            height: size,
        },
        robot,
        rate: RateSpec::default(),
        agents,
        end_nodes: vec![end],
        sensors,
        obstacles: obstacles
            .iter()
            .map(|polygon| ObstacleSpec {
                vertices: polygon.iter().map(|p| round_point(*p)).collect(),
            })
            .collect(),
        solver: SolverSpec::default(),
        seed: params.seed,
        geo: None,
    };
    Scenario::from_file_model(model.clone()).map_err(GenerateError::Invalid)?;
    Ok(model)
}

fn place<T>(what: &str, mut attempt: impl FnMut() -> Option<T>) -> Result<T, GenerateError> {
    for _ in 0..MAX_ATTEMPTS {
        if let Some(found) = attempt() {
            return Ok(found);
        }
    }
    Err(GenerateError::Crowded {
        what: what.to_string(),
        attempts: MAX_ATTEMPTS,
    })
}

/// A centre for a circle of `radius` inside the field, clear of the other circles and hulls.
/// Coordinates are rounded first, so the clearances hold for the written values.
fn free_spot(
    rng: &mut impl RngCore,
    size: f64,
    radius: f64,
    circles: &[(DVec2, f64)],
    hulls: &[SafetyHull],
) -> Option<DVec2> {
    let margin = radius + 1.0;
    if size <= 2.0 * margin {
        return None;
    }
    let center = DVec2::from_array(round_point(DVec2::new(
        rng.random_range(margin..size - margin),
        rng.random_range(margin..size - margin),
    )));
    let clear_of_circles = circles
        .iter()
        .all(|(other, other_radius)| center.distance(*other) >= radius + other_radius + CIRCLE_GAP);
    let clear_of_hulls = hulls
        .iter()
        .all(|hull| hull.signed_distance(center) >= radius + HULL_GAP);
    (clear_of_circles && clear_of_hulls).then_some(center)
}

/// A random convex polygon around `center`: 3 to 6 vertices at increasing angles, 3 to 9 m
/// from the centre.
fn random_polygon(rng: &mut impl RngCore, center: DVec2) -> Vec<DVec2> {
    let n_vertices = rng.random_range(3..=6);
    let mut angles: Vec<f64> = (0..n_vertices)
        .map(|_| rng.random_range(0.0..TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    let radius = rng.random_range(3.0..9.0);
    angles
        .iter()
        .map(|a| DVec2::from_array(round_point(center + radius * DVec2::from_angle(*a))))
        .collect()
}

fn random_rotation(rng: &mut impl RngCore) -> RotationSpec {
    if rng.random_bool(0.5) {
        RotationSpec::CounterClockwise
    } else {
        RotationSpec::Clockwise
    }
}

/// Rounds to centimetres (or centiradians) so the files stay readable.
fn round(value: f64) -> f64 {
    (value * 100.0).round() / 100.0
}

fn round_point(p: DVec2) -> [f64; 2] {
    [round(p.x), round(p.y)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_sized_scenario_is_valid_and_balanced() {
        let model = generate(&GenerateParams::new(40, 15, 5).seed(1)).expect("generated");
        let scenario = Scenario::from_file_model(model.clone()).expect("valid");
        assert_eq!(scenario.sensors().len(), 40);
        assert_eq!(scenario.obstacles().len(), 15);
        for radius in [4.0, 5.0, 6.0, 7.0, 8.0] {
            let count = model
                .sensors
                .iter()
                .filter(|s| s.circle.radius == radius)
                .count();
            assert_eq!(count, 8, "radius {radius}");
        }
        let top = model.sensors.iter().filter(|s| s.priority == 1).count();
        assert_eq!(top, 10);
        assert!(model.sensors[..10].iter().all(|s| s.priority == 1));
        // The end node is in the lower-left corner.
        let end = model.end_nodes[0].circle.center;
        assert!(end[0] < 20.0 && end[1] < 20.0);
    }

    #[test]
    fn every_node_circle_keeps_the_gap_to_every_other() {
        let model = generate(&GenerateParams::new(40, 15, 5).seed(3)).expect("generated");
        let circles: Vec<_> = model.circles().collect();
        assert_eq!(circles.len(), 40 + 5 + 1);
        for (position, (subject, a)) in circles.iter().enumerate() {
            for (other, b) in &circles[position + 1..] {
                let centers = DVec2::from_array(a.center).distance(DVec2::from_array(b.center));
                let gap = centers - a.radius - b.radius;
                // Centres are rounded when written, so allow a little less than the gap.
                assert!(gap > CIRCLE_GAP - 0.1, "{subject} and {other}: gap {gap}");
            }
        }
    }

    #[test]
    fn same_seed_same_scenario_other_seed_other_scenario() {
        let a = generate(&GenerateParams::new(10, 4, 2).seed(9)).expect("a");
        let b = generate(&GenerateParams::new(10, 4, 2).seed(9)).expect("b");
        let c = generate(&GenerateParams::new(10, 4, 2).seed(10)).expect("c");
        assert_eq!(a.to_ron_string(), b.to_ron_string());
        assert_ne!(a.sensors, c.sensors);
    }

    proptest::proptest! {
        #![proptest_config(datamule_testkit::proptest_config(16))]

        /// Every generated scenario validates, and survives RON and JSON round trips unchanged.
        #[test]
        fn generated_scenarios_validate_and_round_trip(
            seed in 0..10_000u64,
            nodes in 1..12usize,
            obstacles in 0..6usize,
        ) {
            let agents = 1 + (seed as usize) % nodes.min(3);
            let model = generate(&GenerateParams::new(nodes, obstacles, agents).seed(seed).field_size(120.0))
                .expect("a handful of nodes fits a 120 m field");
            proptest::prop_assert!(Scenario::from_file_model(model.clone()).is_ok());
            let ron = ScenarioFile::from_ron_str(&model.to_ron_string(), "ron").expect("ron parses");
            proptest::prop_assert_eq!(&ron, &model);
            let json = ScenarioFile::from_json_str(&model.to_json_string(), "json").expect("json parses");
            proptest::prop_assert_eq!(&json, &model);
        }
    }

    #[test]
    fn more_obstacles_than_the_field_holds_are_refused_naming_both_knobs() {
        // Before, 100 000 obstacles in the 200 m field ran for minutes (merging their hulls).
        let error = generate(&GenerateParams::new(40, 100_000, 5)).unwrap_err();
        let message = error.to_string();
        assert!(
            matches!(error, GenerateError::TooManyObstacles { most: 123, .. }),
            "{message}"
        );
        for part in [
            "100000 obstacles",
            "at most 123",
            "--obstacles",
            "--field (at least 5693 m)",
        ] {
            assert!(message.contains(part), "`{part}` not in: {message}");
        }
        // At the limit the count is accepted (the placement may still find the field crowded).
        assert!(!matches!(
            generate(&GenerateParams::new(5, 123, 1)),
            Err(GenerateError::TooManyObstacles { .. })
        ));
    }

    #[test]
    fn impossible_requests_are_errors() {
        assert!(matches!(
            generate(&GenerateParams::new(0, 0, 1)),
            Err(GenerateError::BadCounts { .. })
        ));
        assert!(matches!(
            generate(&GenerateParams::new(2, 0, 3)),
            Err(GenerateError::BadCounts { .. })
        ));
        assert!(matches!(
            generate(&GenerateParams::new(50, 0, 1).field_size(40.0)),
            Err(GenerateError::Crowded { .. })
        ));
        // A field too small for anything is an error, not a panic.
        assert!(matches!(
            generate(&GenerateParams::new(1, 2, 1).field_size(5.0)),
            Err(GenerateError::TooManyObstacles { most: 0, .. })
        ));
    }
}
