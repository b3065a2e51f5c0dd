//! proptest generators of small valid scenarios (STYLE §13): 2-6 sensor nodes, 1-3 agents,
//! 1-2 end nodes, 0-3 small obstacles kept clear of every circle, random radii in
//! `[Rmin, 2 Rmin]`, rotations, initial phases, data (zero for about one node in eight; about
//! half the start nodes hold data, their node some phase away from the robot) and
//! priorities, and small solver
//! parameters so each case plans fast.
//!
//! Layout: the 200 m × 200 m field is a 5 × 5 grid of 40 m cells; every circle and obstacle
//! gets its own cell and stays within 14 m of the cell centre (circles: centre jitter ≤ 6 m,
//! radius ≤ 8 m; obstacles: points within 4 m of a centre jittered ≤ 4 m, so the hull reaches
//! at most 4 + 4 + Rmin = 12 m), so circles never overlap each other or a hull, and every
//! direction-correct tangent exists.

use std::f64::consts::TAU;

use datamule::Preset;
use datamule::format::{
    CircleSpec, ClusterOverrides, DynamicOverrides, EndSpec, FieldSpec, ObstacleSpec, RateSpec,
    RobotSpec, RotationSpec, ScenarioFile, SensorSpec, SolverSpec, StartSpec,
};
use proptest::prelude::*;

/// Cell size of the placement grid, metres.
pub const CELL: f64 = 40.0;
/// Cells per side.
pub const CELLS: usize = 5;

/// A circle before it is given an id and a role: cell offset, radius, rotation, angle.
#[derive(Debug, Clone, Copy)]
pub struct CircleDraw {
    /// Offset of the centre from the cell centre, metres (each coordinate in `[-6, 6]`).
    pub jitter: (f64, f64),
    /// Radius, metres, in `[4, 8]`.
    pub radius: f64,
    /// Counter-clockwise or clockwise.
    pub counter_clockwise: bool,
    /// Initial (or start) polar angle, radians.
    pub angle: f64,
}

prop_compose! {
    /// One circle's draw.
    pub fn circle_draw()(
        jx in -6.0..6.0_f64,
        jy in -6.0..6.0_f64,
        radius in 4.0..=8.0_f64,
        counter_clockwise in any::<bool>(),
        angle in 0.0..TAU,
    ) -> CircleDraw {
        CircleDraw { jitter: (jx, jy), radius, counter_clockwise, angle }
    }
}

prop_compose! {
    /// One obstacle: 1-5 points within 4 m of a centre jittered by at most 4 m (so points,
    /// segments and collinear sets occur too).
    pub fn obstacle_draw()(
        jx in -4.0..4.0_f64,
        jy in -4.0..4.0_f64,
        points in prop::collection::vec((0.0..TAU, 0.0..4.0_f64), 1..=5),
    ) -> ((f64, f64), Vec<(f64, f64)>) {
        ((jx, jy), points)
    }
}

prop_compose! {
    /// A small valid scenario with small solver parameters.
    pub fn scenario_file()(n_sensors in 2..=6_usize, n_obstacles in 0..=3_usize)(
        k in 1..=n_sensors.min(3),
        n_ends in 1..=2_usize,
        circles in prop::collection::vec(circle_draw(), n_sensors + 5),
        obstacles in prop::collection::vec(obstacle_draw(), n_obstacles),
        (data, start_data) in (
            prop::collection::vec(prop_oneof![1 => Just(0.0), 7 => 50_000.0..2_000_000.0_f64], n_sensors),
            prop::collection::vec(prop::option::of((-3.0..3.0_f64, 0.0..1_000_000.0_f64)), 3),
        ),
        priorities in prop::collection::vec(1..=3_u32, n_sensors),
        cells in Just((0..CELLS * CELLS).collect::<Vec<usize>>()).prop_shuffle(),
        d_safe in 0.5..3.0_f64,
        seed in any::<u64>(),
        cluster_cycles in 5..=20_usize,
        dynamic_cycles in 2..=5_usize,
        n_sensors in Just(n_sensors),
    ) -> ScenarioFile {
        let center = |cell: usize, jitter: (f64, f64)| {
            let (col, row) = (cell % CELLS, cell / CELLS);
            [
                (col as f64 + 0.5) * CELL + jitter.0,
                (row as f64 + 0.5) * CELL + jitter.1,
            ]
        };
        let rotation = |draw: &CircleDraw| if draw.counter_clockwise {
            RotationSpec::CounterClockwise
        } else {
            RotationSpec::Clockwise
        };
        let mut cell_iter = cells.iter().copied();
        let mut next_cell = || cell_iter.next().expect("25 cells are enough");
        let agents = (0..k).map(|i| {
            let draw = &circles[i];
            // About half the start nodes hold data, some phase away from their robot (every
            // chord is within Table 1's seven zones on a circle of at most 2 Rmin).
            let (initial_angle, data) = start_data[i]
                .map_or((None, 0.0), |(offset, data)| (Some(draw.angle + offset), data));
            StartSpec {
                circle: CircleSpec {
                    id: format!("S{}", i + 1),
                    center: center(next_cell(), draw.jitter),
                    radius: draw.radius,
                    rotation: rotation(draw),
                    angle: draw.angle,
                },
                data,
                initial_angle,
            }
        }).collect();
        let end_nodes = (0..n_ends).map(|i| {
            let draw = &circles[3 + i];
            EndSpec {
                circle: CircleSpec {
                    id: format!("E{}", i + 1),
                    center: center(next_cell(), draw.jitter),
                    radius: draw.radius,
                    rotation: rotation(draw),
                    angle: draw.angle,
                },
            }
        }).collect();
        let sensors = (0..n_sensors).map(|i| {
            let draw = &circles[5 + i];
            SensorSpec {
                circle: CircleSpec {
                    id: format!("N{}", i + 1),
                    center: center(next_cell(), draw.jitter),
                    radius: draw.radius,
                    rotation: rotation(draw),
                    angle: draw.angle,
                },
                data: data[i],
                priority: priorities[i],
            }
        }).collect();
        let obstacles = obstacles.iter().map(|(jitter, points)| {
            let c = center(next_cell(), *jitter);
            ObstacleSpec {
                vertices: points
                    .iter()
                    .map(|(angle, r)| [c[0] + r * angle.cos(), c[1] + r * angle.sin()])
                    .collect(),
            }
        }).collect();
        ScenarioFile {
            name: None,
            field: FieldSpec {
                width: CELL * CELLS as f64,
                height: CELL * CELLS as f64,
                boundary: true,
            },
            robot: RobotSpec { speed: 4.0, max_turn_rate: 1.0, d_safe, ..RobotSpec::default() },
            rate: RateSpec::default(),
            agents,
            end_nodes,
            sensors,
            obstacles,
            solver: SolverSpec {
                preset: Preset::Paper,
                cluster: ClusterOverrides {
                    cycles: Some(cluster_cycles),
                    teams: Some(2),
                    ..ClusterOverrides::default()
                },
                dynamic: DynamicOverrides {
                    cycles: Some(dynamic_cycles),
                    ants: Some(2),
                    ..DynamicOverrides::default()
                },
                ..SolverSpec::default()
            },
            seed,
            geo: None,
        }
    }
}

prop_compose! {
    /// A scenario from [`scenario_file`] whose obstacles (1-6, up to 6 m across each way, with
    /// `d_safe` up to 6 m) sit on interior grid vertices instead: every vertex is 28 m from the
    /// four surrounding cell centres, so hulls (at most 6 + (6 − 4)·√2 + 4 < 13 m) stay clear
    /// of circles (at most 14 m from their cell centre), but they block the diagonal legs, so
    /// the planner has to detour around them.
    pub fn cluttered_scenario_file()(base in scenario_file(), n_obstacles in 1..=6_usize)(
        vertices in Just((0..16_usize).collect::<Vec<usize>>()).prop_shuffle(),
        shapes in prop::collection::vec(prop::collection::vec((0.0..TAU, 0.0..6.0_f64), 1..=6), n_obstacles),
        d_safe in 0.5..6.0_f64,
        base in Just(base),
    ) -> ScenarioFile {
        let mut file = base;
        file.robot.d_safe = d_safe;
        file.obstacles = shapes
            .iter()
            .zip(&vertices)
            .map(|(points, &vertex)| {
                let c = [
                    (1 + vertex % 4) as f64 * CELL,
                    (1 + vertex / 4) as f64 * CELL,
                ];
                ObstacleSpec {
                    vertices: points
                        .iter()
                        .map(|(angle, r)| [c[0] + r * angle.cos(), c[1] + r * angle.sin()])
                        .collect(),
                }
            })
            .collect();
        file
    }
}
