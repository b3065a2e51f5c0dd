//! The route timer: one engine with Algorithm 5's walk, prefix resume, the priority cap, the
//! leg cost matrix.

use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, Decision, DynamicParams, EndStop, PRIORITY_CAP_PENALTY,
    RouteTimer, SharedHulls, Solver, StartStop, TeamProblem, TeamSensor, expected_download,
    leg_cost_matrix, plan_sub_path, time_sub_path,
};
use datamule_geometry::{Rotation, safety_hulls};
use datamule_transmission::{PAPER_NODE_DATA, RateModel};
use glam::DVec2;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::generators::{R_MIN, SPEED, arb_field, circle, clear_of, config, motion};

/// A team's field: the hulls and the nodes that borrow them.
struct Field {
    hulls: SharedHulls,
    starts: Vec<StartStop>,
    sensors: Vec<TeamSensor>,
    ends: Vec<EndStop>,
}

impl Field {
    fn team(&self) -> TeamProblem<'_> {
        TeamProblem {
            speed: SPEED,
            rates: RateModel::paper(R_MIN).expect("valid rate model"),
            hulls: &self.hulls,
            starts: self.starts.clone(),
            sensors: self.sensors.clone(),
            ends: self.ends.clone(),
            tolerances: Default::default(),
        }
    }
}

/// `k` starts, `n` sensors (priorities 1-3) and one end in distinct 40 m cells of a 5 x 4 grid,
/// a point obstacle at every fourth cell corner (those entering a circle removed).
fn field(k: usize, n: usize, seed: u64) -> Field {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut cells: Vec<usize> = (0..20).collect();
    for i in (1..cells.len()).rev() {
        cells.swap(i, rng.random_range(0..=i));
    }
    let mut circles = Vec::new();
    for &cell in &cells[..k + n + 1] {
        let (x, y) = (40.0 * (cell % 5) as f64, 40.0 * (cell / 5) as f64);
        let rotation = if rng.random_bool(0.5) {
            Rotation::Clockwise
        } else {
            Rotation::CounterClockwise
        };
        let radius = f64::from(rng.random_range(4u8..=8));
        circles.push(circle(
            x + rng.random_range(12.0..28.0),
            y + rng.random_range(12.0..28.0),
            radius,
            rotation,
        ));
    }
    let points: Vec<Vec<DVec2>> = (0..30)
        .filter(|corner| corner % 4 == seed as usize % 4)
        .map(|corner| {
            vec![DVec2::new(
                40.0 * (corner % 6) as f64,
                40.0 * (corner / 6) as f64,
            )]
        })
        .collect();
    let hulls = clear_of(
        safety_hulls(&points, 2.0, R_MIN).expect("valid obstacles"),
        &circles,
    );
    let starts = (0..k)
        .map(|s| {
            // Every other start node holds data, a random phase away from its robot.
            let start = StartStop::new(format!("s{s}"), circles[s], rng.random_range(0.0..6.0));
            let node_angle = start.start_angle + rng.random_range(-3.0..3.0);
            let data = if s % 2 == 1 {
                rng.random_range(0.5..2.0) * PAPER_NODE_DATA
            } else {
                0.0
            };
            start.with_node(node_angle, data)
        })
        .collect();
    let sensors = (0..n)
        .map(|i| {
            let priority = rng.random_range(1..=3u32);
            TeamSensor {
                stop: datamule_aco_dynamic::SensorStop {
                    id: format!("n{i}"),
                    motion: motion(circles[k + i], rng.random_range(0.0..6.0)),
                    data_bytes: rng.random_range(0.5..2.0) * PAPER_NODE_DATA,
                },
                priority,
                priority_weight: f64::from(4 - priority) / 3.0,
            }
        })
        .collect();
    let ends = vec![EndStop {
        id: "end".into(),
        motion: motion(circles[k + n], 0.0),
    }];
    Field {
        hulls: SharedHulls::new(hulls),
        starts,
        sensors,
        ends,
    }
}

/// Every sensor in index order from start 0.
fn all_sensors(team: &TeamProblem<'_>) -> Vec<usize> {
    let k = team.starts.len();
    std::iter::once(0)
        .chain(k..k + team.sensors.len())
        .chain(team.ends())
        .collect()
}

fn both() -> AlternativeParams {
    AlternativeParams::paper().source(AlternativeSource::Both)
}

#[test]
fn the_timer_is_algorithm_5s_walk_and_no_faster_than_the_exact_choice() {
    let mut checked = 0;
    for seed in 0..8 {
        let field = field(2, 4, seed);
        let team = field.team();
        let route = all_sensors(&team);
        let mut timer = RouteTimer::new(&team, both(), 3);
        let Some(timed) = timer.time(&route) else {
            continue;
        };
        let problem = team.sub_path(&route);
        // The timer's time of its choice is the walk's, bit for bit (one engine).
        let walked = time_sub_path(&problem, team.hulls, &timer.alternatives(), &timed.choice)
            .expect("the timer's choice is drivable");
        assert_eq!(walked.t_full, timed.t_full, "seed {seed}");
        for (visit, completion) in walked.visits.iter().zip(&timed.completions) {
            assert_eq!(visit.arrival_time + visit.download_time, *completion);
        }
        // Algorithm 5's exact choice over the same alternatives is never slower.
        let params = DynamicParams::new()
            .solver(Solver::Exact)
            .alternatives(timer.alternatives());
        let planned = plan_sub_path(&problem, team.hulls, &params).expect("plans");
        assert_eq!(planned.decided_by, Decision::Exact);
        assert!(
            planned.t_full <= timed.t_full * (1.0 + 1e-12),
            "seed {seed}: exact {} > timer {}",
            planned.t_full,
            timed.t_full
        );
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} routes could be timed");
}

proptest! {
    #![proptest_config(config(24))]

    /// On generated fields, the route that Algorithm 5 plans is timed by the timer at the
    /// planned `t_full` whenever every leg has one alternative (so both take the same choice),
    /// and never faster than the exact plan otherwise.
    #[test]
    fn the_timer_times_planned_routes_at_their_t_full((problem, hulls) in arb_field()) {
        let hulls = SharedHulls::new(hulls);
        let team = TeamProblem {
            speed: problem.speed,
            rates: problem.rates,
            hulls: &hulls,
            starts: vec![problem.start.clone()],
            sensors: problem.stops.iter().map(|stop| TeamSensor {
                stop: stop.clone(),
                priority: 1,
                priority_weight: 1.0,
            }).collect(),
            ends: vec![problem.end.clone()],
            tolerances: Default::default(),
        };
        let params = DynamicParams::new().solver(Solver::Exact);
        let Ok(planned) = plan_sub_path(&problem, &hulls, &params) else {
            return Ok(());
        };
        let route: Vec<usize> = (0..team.len()).collect();
        prop_assert_eq!(&team.sub_path(&route), &problem);
        let keep = planned.alternatives_per_leg.iter().copied().max().unwrap_or(1);
        let mut timer = RouteTimer::new(&team, params.alternatives, keep);
        let timed = timer.time(&route);
        if planned.alternatives_per_leg.iter().all(|&count| count == 1) {
            let timed = timed.expect("the planned choice is drivable");
            prop_assert_eq!(timed.t_full, planned.t_full);
            prop_assert_eq!(timed.choice, planned.chosen);
        } else if let Some(timed) = timed {
            prop_assert!(planned.t_full <= timed.t_full * (1.0 + 1e-12));
        }
    }
}

#[test]
fn resuming_a_shared_prefix_gives_the_fresh_timing() {
    // One timer times a chain of routes that share prefixes with their predecessors (as the
    // local search does); each result equals a fresh timer's, which has no prefix.
    let field = field(2, 8, 5);
    let team = field.team();
    let k = 2;
    let mut reused = RouteTimer::new(&team, both(), 2);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let end = k + team.sensors.len();
    let mut sensors: Vec<usize> = (k..end).collect();
    let (mut timed, mut fresh_stays) = (0, 0);
    for step in 0..40 {
        // Mutate the tail only (a shared prefix), sometimes shorten or lengthen it.
        let from = rng.random_range(0..sensors.len());
        sensors[from..].reverse();
        let length = rng.random_range(1..=sensors.len());
        let route: Vec<usize> = std::iter::once(step % k)
            .chain(sensors[..length].iter().copied())
            .chain(std::iter::once(end))
            .collect();
        let mut fresh = RouteTimer::new(&team, both(), 2);
        let expected = fresh.time(&route);
        fresh_stays += fresh.stays();
        assert_eq!(reused.time(&route), expected, "route {route:?}");
        timed += usize::from(expected.is_some());
    }
    assert!(timed > 20, "only {timed} routes could be timed");
    // And the shared prefixes were not recomputed.
    assert!(
        reused.stays() < fresh_stays,
        "{} >= {fresh_stays}",
        reused.stays()
    );
}

#[test]
fn a_priority_cap_costs_the_penalty_per_second_late() {
    let field = field(2, 8, 3);
    let team = field.team();
    let route = all_sensors(&team);
    let mut free = RouteTimer::new(&team, both(), 2);
    let timed = free.time(&route).expect("drivable");
    assert!(
        timed.top_completion > 2.0,
        "the route reads a top-priority node"
    );
    let base = free.cost(&route);
    let mut capped =
        RouteTimer::new(&team, both(), 2).with_priority_cap(Some(timed.top_completion - 2.0));
    let late = capped.cost(&route) - base;
    assert!((late - 2.0 * PRIORITY_CAP_PENALTY).abs() < 1e-9, "{late}");
    // A cap the route meets costs nothing.
    let mut met =
        RouteTimer::new(&team, both(), 2).with_priority_cap(Some(timed.top_completion + 1.0));
    assert_eq!(met.cost(&route), base);
    // The weight adds w · t_top.
    let mut weighted = RouteTimer::new(&team, both(), 2).with_priority_weight(0.5);
    assert!((weighted.cost(&route) - base - 0.5 * timed.top_completion).abs() < 1e-9);
}

#[test]
fn expected_download_is_the_best_rate_inside_zone_one() {
    let rates = RateModel::paper(4.0).expect("rates");
    // A circle of radius 2: every chord is at most 4 = Rmin, zone 1.
    let best = 500_000.0 / rates.base_rate();
    assert!((expected_download(&rates, 2.0, 500_000.0) - best).abs() < 1e-9);
    // Radius 8: chords up to 16 m, so slower zones are met on average.
    assert!(expected_download(&rates, 8.0, 500_000.0) > 1.5 * best);
    assert_eq!(expected_download(&rates, 8.0, 0.0), 0.0);
}

#[test]
fn the_leg_cost_matrix_holds_real_legs_and_the_expected_stays() {
    let field = field(2, 6, 7);
    let team = field.team();
    let size = team.len();
    let mut timer = RouteTimer::new(&team, both(), 2);
    let matrix = leg_cost_matrix(&mut timer, usize::MAX, 1e9);
    assert_eq!(matrix.len(), size * size);
    let end = size - 1;
    for i in 0..size {
        assert_eq!(matrix[i * size + i], 0.0);
        // To the end node: the leg alone, at least the centre distance.
        if i != end
            && let Some(leg) = timer.leg_length(i, end)
        {
            assert_eq!(matrix[i * size + end], leg);
            let centre = (team.circle(i).center - team.circle(end).center).length();
            assert!(leg >= centre - team.circle(i).radius - team.circle(end).radius);
        }
    }
    // To a sensor: the leg plus at least half a loop of its circle.
    let (from, to) = (0, 2);
    let leg = timer.leg_length(from, to).expect("drivable");
    assert!(matrix[from * size + to] >= leg + std::f64::consts::PI * team.circle(to).radius);
}
