//! A provable lower bound on the full collection time of any viable plan (beyond the paper).
//!
//! Every plan the model admits (and `datamule-verify` accepts) drives each agent at speed `v`
//! from its start pose at `t = 0`, reads each sensor node while driving on the node's circle at a
//! rate of at most `r1` (the staircase's best rate), and ends with the upload of everything it
//! collected on an end circle, again at a rate of at most `r1`. Straight-line distances between
//! the circles involved therefore bound every leg from below, and `g / r1` bounds every transfer.
//! [`lower_bound`] combines these into two bounds and takes the larger:
//!
//! - **single node**: for each sensor node `i`, the agent that reads it must first reach its
//!   circle from a start pose, read it, reach an end circle and upload at least `g_i`:
//!   `min_l d(p_l, C_i)/v + g_i/r1 + min_e d(C_i, E_e)/v + g_i/r1`; the slowest node bounds the
//!   makespan;
//! - **shared work**: the agents' times add up to at least the whole travel plus every download
//!   and every upload, `T_travel + 2 Σ g_i / r1`, so the slowest agent takes at least `1/k` of
//!   that. The travel bound is the largest of three spanning-tree bounds over the circles
//!   (see [`LowerBoundParts::travel`]).
//!
//! The proof is in `docs/lower-bound.md`. A bound on the top-priority time comes for free:
//! every top-priority node must be reached from a start pose and read,
//! `max_i (min_l d(p_l, C_i)/v + g_i/r1)`.
//!
//! ```
//! let scenario = datamule::Scenario::from_ron_str(r#"(
//!     field: (width: 100.0, height: 100.0),
//!     agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw, start_angle: 0.0)],
//!     end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
//!     sensors: [(id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw, priority: 1)],
//! )"#)?;
//! let bound = datamule::bounds::lower::lower_bound(&scenario, 1)?;
//! // The start pose (14, 10) is |(14, 10) - (50, 50)| - 5 from N1's circle; N1's circle is
//! // |(50, 50) - (90, 10)| - 5 - 4 from E1's; each transfer of 0.5 MB at 250 kB/s takes 2 s.
//! let reach = (36.0f64.hypot(40.0) - 5.0) / 4.0;
//! let home = (40.0f64.hypot(40.0) - 9.0) / 4.0;
//! assert!((bound.parts.single_node - (reach + 2.0 + home + 2.0)).abs() < 1e-9);
//! assert!((bound.parts.priority - (reach + 2.0)).abs() < 1e-9);
//! assert!(bound.value >= bound.parts.single_node && bound.value >= bound.parts.shared_work);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use datamule_geometry::DirectedCircle;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::scenario::Scenario;

/// A lower bound on the full collection time of any viable plan with `k` agents, with its parts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LowerBound {
    /// The bound on the full collection time (max over the agents of `t_full`), seconds:
    /// `max(parts.single_node, parts.shared_work)`.
    pub value: f64,
    /// The assignment bound, also valid for every viable plan and at least [`Self::value`]:
    /// `max(value, parts.assignment_work)`, seconds.
    pub assignment: f64,
    /// The terms it is made of.
    pub parts: LowerBoundParts,
}

/// The terms of a [`LowerBound`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LowerBoundParts {
    /// The slowest single node: `max_i [reach_i/v + g_i/r1 + home_i/v + g_i/r1]`, seconds.
    pub single_node: f64,
    /// The sensor node that attains [`LowerBoundParts::single_node`] (`None` without sensors).
    pub slowest_node: Option<String>,
    /// The shared work: `(travel/v + 2 Σ g_i/r1) / k`, seconds.
    pub shared_work: f64,
    /// The total travel of all agents together, metres: the largest of the three forest bounds
    /// `MST(root ∪ sensors) + Σ_l last_l`, `MST(sink ∪ sensors) + Σ_l first_l` and
    /// `MST(hub ∪ sensors)` (see `docs/lower-bound.md`).
    pub travel: f64,
    /// Every download and every upload at the best rate, `2 Σ g_i / r1`, seconds.
    pub transfer: f64,
    /// A bound on the time by which every top-priority node has been read (the plan's
    /// `priority_time`): `max_i [reach_i/v + g_i/r1]` over the top-priority nodes, seconds.
    pub priority: f64,
    /// The total travel of all agents together by assignment on the circle gaps, metres (0, not
    /// computed, with more than [`ASSIGNMENT_MAX_NODES`] start and sensor nodes): the
    /// cheapest way to give every start and every sensor one successor (a different sensor or
    /// an end node) and every sensor one predecessor, each link costing the gap between its
    /// circles (see `docs/lower-bound.md`).
    pub assignment_travel: f64,
    /// The shared work with that travel: `(assignment_travel/v + 2 Σ g_i/r1) / k`, seconds.
    pub assignment_work: f64,
    /// Every sensor node's single-node term `reach_i/v + 2 g_i/r1 + home_i/v` (scenario order),
    /// seconds; [`LowerBoundParts::single_node`] is the largest.
    pub node_times: Vec<f64>,
}

/// The most start and sensor nodes (`k + n`) whose assignment term [`lower_bound`] computes:
/// the Hungarian algorithm takes `O((k + n)³)` time and `(k + n)²` 8-byte costs, about 1 s at the
/// limit; `datamule plan` on 10 000 nodes spent hours in it after planning.
pub const ASSIGNMENT_MAX_NODES: usize = 1000;

/// Why a lower bound could not be computed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LowerBoundError {
    /// `k = 0`: a bound needs at least one agent.
    #[error("k = 0: a lower bound needs at least one agent")]
    NoAgents,
    /// The scenario lists fewer start nodes than agents requested.
    #[error("{k} agents requested but the scenario lists only {starts} start nodes")]
    NotEnoughStarts {
        /// Agents requested.
        k: usize,
        /// Start nodes listed.
        starts: usize,
    },
}

impl LowerBound {
    /// `makespan / value`: how far a plan's full collection time is above the bound (at least 1
    /// for every viable plan; `f64::INFINITY` when the bound is 0 and the makespan is not).
    pub fn ratio(&self, makespan: f64) -> f64 {
        ratio(makespan, self.value)
    }
}

/// `makespan / bound`, `f64::INFINITY` when the bound is 0 and the makespan is not, 1 when both
/// are 0.
///
/// ```
/// assert_eq!(datamule::bounds::lower::ratio(3.0, 2.0), 1.5);
/// assert_eq!(datamule::bounds::lower::ratio(0.0, 0.0), 1.0);
/// ```
pub fn ratio(makespan: f64, bound: f64) -> f64 {
    if bound > 0.0 {
        makespan / bound
    } else if makespan > 0.0 {
        f64::INFINITY
    } else {
        1.0
    }
}

/// The lower bound on the full collection time of any viable plan of `scenario` with its first
/// `k` start nodes.
///
/// # Errors
/// [`LowerBoundError::NoAgents`], [`LowerBoundError::NotEnoughStarts`].
///
/// # Algorithm
/// With `p_l` the start pose of agent `l < k`, `C_i` sensor `i`'s circle, `E_e` the end circles,
/// `d` the smallest Euclidean distance between a point and a circle or between two circles
/// ([`point_circle_distance`], [`circle_distance`]):
/// 1. `reach_i = min_l d(p_l, C_i)`, `home_i = min_e d(C_i, E_e)`;
/// 2. single node `= max_i (reach_i + home_i)/v + 2 g_i/r1`;
/// 3. travel `=` the largest of: Prim's minimum spanning tree over the sensors plus a root joined
///    to sensor `i` at `reach_i`, plus `Σ_l` agent `l`'s cheapest last leg
///    `min(min_i home_i, min_e d(p_l, E_e))`; the tree with a sink joined at `home_i`, plus
///    `Σ_l` agent `l`'s cheapest first leg `min(min_i d(p_l, C_i), min_e d(p_l, E_e))`; the tree
///    with one hub joined at `min(reach_i, home_i)`;
/// 4. shared work `= (travel/v + 2 Σ g_i/r1) / k`; the bound is the larger of 2 and 4.
///
/// `O(n² + n k)` time, `O(n)` memory, plus the assignment term's `O((k + n)³)` time and
/// `O((k + n)²)` memory up to [`ASSIGNMENT_MAX_NODES`] nodes (left out above).
pub fn lower_bound(scenario: &Scenario, k: usize) -> Result<LowerBound, LowerBoundError> {
    if k == 0 {
        return Err(LowerBoundError::NoAgents);
    }
    if k > scenario.starts().len() {
        return Err(LowerBoundError::NotEnoughStarts {
            k,
            starts: scenario.starts().len(),
        });
    }
    let speed = scenario.robot().speed;
    let best_rate = scenario.rate().base_rate();
    let poses: Vec<DVec2> = scenario.starts()[..k]
        .iter()
        .map(|start| start.circle.point_at(start.start_angle))
        .collect();
    let circles: Vec<DirectedCircle> = scenario
        .sensors()
        .iter()
        .map(|sensor| *sensor.motion.circle())
        .collect();
    let ends: Vec<DirectedCircle> = scenario
        .end_nodes()
        .iter()
        .map(|end| *end.motion.circle())
        .collect();
    let reach: Vec<f64> = circles
        .iter()
        .map(|circle| min_of(poses.iter().map(|&p| point_circle_distance(p, circle))))
        .collect();
    let home: Vec<f64> = circles
        .iter()
        .map(|circle| min_of(ends.iter().map(|end| circle_distance(circle, end))))
        .collect();
    let transfer_of = |data: f64| data / best_rate;

    let mut single_node = 0.0;
    let mut slowest_node = None;
    let mut priority: f64 = 0.0;
    let mut node_times = Vec::with_capacity(circles.len());
    let top = scenario.top_priority();
    for (i, sensor) in scenario.sensors().iter().enumerate() {
        let read = transfer_of(sensor.data);
        let time = (reach[i] + home[i]) / speed + 2.0 * read;
        node_times.push(time);
        if slowest_node.is_none() || time > single_node {
            single_node = time;
            slowest_node = Some(sensor.id.clone());
        }
        if Some(sensor.priority) == top {
            priority = priority.max(reach[i] / speed + read);
        }
    }

    // Direct start → end legs of agents that read nothing.
    let direct: Vec<f64> = poses
        .iter()
        .map(|&p| min_of(ends.iter().map(|end| point_circle_distance(p, end))))
        .collect();
    let cheapest_home = min_of(home.iter().copied());
    let last_legs: f64 = direct.iter().map(|&d| d.min(cheapest_home)).sum();
    let first_legs: f64 = poses
        .iter()
        .zip(&direct)
        .map(|(&p, &d)| d.min(min_of(circles.iter().map(|c| point_circle_distance(p, c)))))
        .sum();
    let hub: Vec<f64> = reach.iter().zip(&home).map(|(r, h)| r.min(*h)).collect();
    let travel = if circles.is_empty() {
        // No sensors: every agent drives from its pose to an end circle.
        last_legs
    } else {
        (spanning_tree(&circles, &reach) + last_legs)
            .max(spanning_tree(&circles, &home) + first_legs)
            .max(spanning_tree(&circles, &hub))
    };
    // Each sensor's data is read and uploaded; each start node's is uploaded too (its read on
    // the start circle may overlap the drive away from the start pose, so it is not counted).
    let transfer: f64 = 2.0
        * scenario
            .sensors()
            .iter()
            .map(|sensor| transfer_of(sensor.data))
            .sum::<f64>()
        + scenario.starts()[..k]
            .iter()
            .map(|start| transfer_of(start.data))
            .sum::<f64>();
    let shared_work = (travel / speed + transfer) / k as f64;
    // The Hungarian algorithm is cubic in time and quadratic in memory: above the limit the
    // assignment term is left out (0, so `assignment` is `value`).
    let assignment_travel = if k + circles.len() <= ASSIGNMENT_MAX_NODES {
        gap_assignment(&poses, &circles, &home, &direct)
    } else {
        0.0
    };
    let assignment_work = (assignment_travel / speed + transfer) / k as f64;
    let value = single_node.max(shared_work);
    Ok(LowerBound {
        value,
        assignment: value.max(assignment_work),
        parts: LowerBoundParts {
            single_node,
            slowest_node,
            shared_work,
            travel,
            transfer,
            priority,
            assignment_travel,
            assignment_work,
            node_times,
        },
    })
}

/// The cheapest assignment of one successor to every start pose and every sensor circle (a
/// different sensor, or one of `k` end slots) on the gaps between them (metres): `poses` the
/// start poses, `home[i]` sensor `i`'s gap to the nearest end circle, `direct[l]` pose `l`'s.
fn gap_assignment(
    poses: &[DVec2],
    circles: &[DirectedCircle],
    home: &[f64],
    direct: &[f64],
) -> f64 {
    let (k, n) = (poses.len(), circles.len());
    // Tails: poses 0..k, sensors k..k+n; heads: sensors 0..n, end slots n..n+k.
    min_cost_assignment(k + n, |tail, head| match (tail < k, head < n) {
        (true, true) => point_circle_distance(poses[tail], &circles[head]),
        (true, false) => direct[tail],
        (false, true) if tail - k == head => f64::INFINITY,
        (false, true) => circle_distance(&circles[tail - k], &circles[head]),
        (false, false) => home[tail - k],
    })
}

/// The least total cost of a perfect matching of `size` rows to `size` columns under `cost`
/// (`f64::INFINITY`: not allowed), by the Hungarian algorithm on costs rounded down to
/// micrometres, so the result never exceeds the true minimum by more than rounding
/// (`pathfinding::kuhn_munkres`). Forbidden pairs cost 10⁹ m, so a matrix without any allowed
/// perfect matching gives at least that.
pub(crate) fn min_cost_assignment(size: usize, cost: impl Fn(usize, usize) -> f64) -> f64 {
    const SCALE: f64 = 1e6;
    const FORBIDDEN: i64 = 1_000_000_000_000_000;
    if size == 0 {
        return 0.0;
    }
    let weights: Vec<i64> = (0..size * size)
        .map(|cell| {
            let c = cost(cell / size, cell % size);
            if c.is_finite() {
                ((c * SCALE).floor() as i64).min(FORBIDDEN)
            } else {
                FORBIDDEN
            }
        })
        .collect();
    let matrix =
        pathfinding::matrix::Matrix::from_vec(size, size, weights).expect("size × size weights");
    let (total, _) = pathfinding::kuhn_munkres::kuhn_munkres_min(&matrix);
    total as f64 / SCALE
}

/// The smallest distance from point `p` to a point of `circle`: `| |p - c| - R |`.
///
/// # Examples
/// ```
/// use datamule::bounds::lower::point_circle_distance;
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use glam::DVec2;
/// let circle = DirectedCircle::new(DVec2::ZERO, 5.0, Rotation::Clockwise)?;
/// assert_eq!(point_circle_distance(DVec2::new(8.0, 0.0), &circle), 3.0);
/// assert_eq!(point_circle_distance(DVec2::new(0.0, 1.0), &circle), 4.0); // inside
/// # Ok::<(), datamule_geometry::GeometryError>(())
/// ```
pub fn point_circle_distance(p: DVec2, circle: &DirectedCircle) -> f64 {
    ((p - circle.center).length() - circle.radius).abs()
}

/// The smallest distance between a point of circle `a` and a point of circle `b`:
/// `max(0, d - Ra - Rb, |Ra - Rb| - d)` with `d` the centre distance (0 when they cross, the
/// annulus width when one lies inside the other).
///
/// # Examples
/// ```
/// use datamule::bounds::lower::circle_distance;
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use glam::DVec2;
/// let c = |x: f64, r: f64| DirectedCircle::new(DVec2::new(x, 0.0), r, Rotation::Clockwise);
/// assert_eq!(circle_distance(&c(0.0, 4.0)?, &c(20.0, 6.0)?), 10.0);
/// assert_eq!(circle_distance(&c(0.0, 4.0)?, &c(8.0, 6.0)?), 0.0); // they cross
/// assert_eq!(circle_distance(&c(0.0, 8.0)?, &c(1.0, 4.0)?), 3.0); // nested
/// # Ok::<(), datamule_geometry::GeometryError>(())
/// ```
pub fn circle_distance(a: &DirectedCircle, b: &DirectedCircle) -> f64 {
    let d = (a.center - b.center).length();
    (d - a.radius - b.radius)
        .max((a.radius - b.radius).abs() - d)
        .max(0.0)
}

// ---------------------------------------------------------------------------------------------

/// The minimum of `values`, `f64::INFINITY` when empty.
fn min_of(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(f64::INFINITY, f64::min)
}

/// The weight of a minimum spanning tree over the circles plus one extra vertex joined to circle
/// `i` at `extra[i]` (Prim's algorithm, dense, `O(n²)`, allocation-free inner loop).
fn spanning_tree(circles: &[DirectedCircle], extra: &[f64]) -> f64 {
    let n = circles.len();
    // The extra vertex is in the tree first; `best[i]` is circle i's cheapest link to the tree.
    let mut best = extra.to_vec();
    let mut in_tree = vec![false; n];
    let mut total = 0.0;
    for _ in 0..n {
        let mut next = usize::MAX;
        let mut next_cost = f64::INFINITY;
        for i in 0..n {
            if !in_tree[i] && (next == usize::MAX || best[i] < next_cost) {
                next = i;
                next_cost = best[i];
            }
        }
        in_tree[next] = true;
        total += next_cost;
        let joined = &circles[next];
        for i in 0..n {
            if !in_tree[i] {
                best[i] = best[i].min(circle_distance(joined, &circles[i]));
            }
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use datamule_geometry::Rotation;

    use super::*;

    fn circle(x: f64, y: f64, r: f64) -> DirectedCircle {
        DirectedCircle::new(DVec2::new(x, y), r, Rotation::Clockwise).expect("valid circle")
    }

    #[test]
    fn spanning_tree_of_a_line_joins_neighbours() {
        // Circles of radius 1 at x = 0, 10, 30: gaps 8 and 18; the extra vertex reaches only
        // the middle one, at 5.
        let circles = [
            circle(0.0, 0.0, 1.0),
            circle(10.0, 0.0, 1.0),
            circle(30.0, 0.0, 1.0),
        ];
        let extra = [f64::INFINITY, 5.0, f64::INFINITY];
        assert_eq!(spanning_tree(&circles, &extra), 5.0 + 8.0 + 18.0);
    }

    #[test]
    fn spanning_tree_prefers_the_extra_vertex_when_cheaper() {
        let circles = [circle(0.0, 0.0, 1.0), circle(100.0, 0.0, 1.0)];
        assert_eq!(spanning_tree(&circles, &[1.0, 2.0]), 3.0);
    }

    #[test]
    fn distances_never_exceed_any_pair_of_points() {
        // Sample points on both circles: the bound is at most every sampled distance and is
        // attained (up to sampling) by some pair.
        let pairs = [
            (circle(0.0, 0.0, 4.0), circle(20.0, 5.0, 6.0)),
            (circle(0.0, 0.0, 8.0), circle(1.0, 1.0, 4.0)),
            (circle(0.0, 0.0, 5.0), circle(7.0, 0.0, 5.0)),
        ];
        for (a, b) in pairs {
            let bound = circle_distance(&a, &b);
            let mut smallest = f64::INFINITY;
            for i in 0..360 {
                for j in 0..360 {
                    let p = a.point_at(f64::from(i).to_radians());
                    let q = b.point_at(f64::from(j).to_radians());
                    smallest = smallest.min((p - q).length());
                }
            }
            assert!(bound <= smallest + 1e-12, "{bound} > {smallest}");
            assert!(smallest - bound < 0.2, "{bound} far below {smallest}");
        }
    }

    #[test]
    fn hand_computed_bound_on_a_line() {
        // S1's pose (14, 10); sensors of radius 4 at x = 30, 50, 70; E1 at x = 90: every gap
        // between neighbours is 12 m, the pose is 12 m from the first circle.
        let scenario = Scenario::from_ron_str(
            r#"(
            field: (width: 100.0, height: 40.0),
            agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw, start_angle: 0.0)],
            end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
            sensors: [
                (id: "N1", center: (30.0, 10.0), radius: 4.0, rotation: ccw),
                (id: "N2", center: (50.0, 10.0), radius: 4.0, rotation: ccw),
                (id: "N3", center: (70.0, 10.0), radius: 4.0, rotation: ccw),
            ],
        )"#,
        )
        .expect("valid scenario");
        let bound = lower_bound(&scenario, 1).expect("one agent");
        // Travel: 12 (pose → N1) + 12 + 12 + 12 (N3 → E1) = 48 m; transfers 3 × (2 + 2) s.
        assert!((bound.parts.travel - 48.0).abs() < 1e-9);
        assert!((bound.parts.transfer - 12.0).abs() < 1e-9);
        assert!((bound.parts.shared_work - 24.0).abs() < 1e-9);
        // N2: 32 m from the pose, 32 m from E1: 64 / 4 + 4 = 20 s (N1 and N3 tie with it).
        assert!((bound.parts.single_node - 20.0).abs() < 1e-9);
        assert_eq!(bound.value, bound.parts.shared_work);
    }

    #[test]
    fn the_assignment_term_is_left_out_above_its_node_limit() {
        // Before the limit, `datamule plan` on a 10 000-node field ran the cubic Hungarian
        // algorithm for hours after planning, for the bound table.
        let grid = |n: usize| {
            let file = crate::generate::generate(
                &crate::generate::GenerateParams::new(n, 0, 2)
                    .seed(1)
                    .field_size(1200.0),
            )
            .expect("generated");
            Scenario::from_file_model(file).expect("valid")
        };
        let small = lower_bound(&grid(20), 2).expect("bound");
        assert!(small.parts.assignment_travel > 0.0);
        let large = grid(ASSIGNMENT_MAX_NODES - 1);
        let bound = lower_bound(&large, 2).expect("bound");
        assert_eq!(bound.parts.assignment_travel, 0.0);
        assert_eq!(bound.assignment, bound.value);
    }

    #[test]
    fn ratio_handles_a_zero_bound() {
        let bound = |value| LowerBound {
            value,
            parts: LowerBoundParts {
                single_node: value,
                slowest_node: None,
                shared_work: 0.0,
                travel: 0.0,
                transfer: 0.0,
                priority: 0.0,
                assignment_travel: 0.0,
                assignment_work: 0.0,
                node_times: Vec::new(),
            },
            assignment: value,
        };
        assert_eq!(bound(2.0).ratio(3.0), 1.5);
        assert_eq!(bound(0.0).ratio(3.0), f64::INFINITY);
        assert_eq!(bound(0.0).ratio(0.0), 1.0);
    }
}
