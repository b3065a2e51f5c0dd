//! The model's legs between every pair of circles of a field, and the least time a stay on a
//! circle can take: the ingredients of the model bound ([`crate::bounds::model`]) and of the
//! exact optimum's relaxation ([`crate::bounds::exact`]).
//!
//! A leg of a plan is one of the alternatives `P_ij` that Algorithms 3-4 enumerate between two
//! circles ([`datamule_aco_dynamic::leg_alternatives`]); a stay joins the circle at the leg's
//! arrival angle and leaves it at the next leg's departure angle after at least the transfer
//! time, adding whole loops as needed (`datamule_timing::NodeMotion::visit_waiting`).
//!
//! ```
//! use datamule::bounds::legs::stay_length;
//! use datamule_geometry::{DirectedCircle, Rotation};
//! use glam::DVec2;
//! use std::f64::consts::{FRAC_PI_2, PI, TAU};
//! let circle = DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::CounterClockwise)?;
//! // A quarter turn counter-clockwise, no transfer: a quarter of the circumference.
//! assert!((stay_length(&circle, 0.0, FRAC_PI_2, 0.0) - TAU).abs() < 1e-9);
//! // With 10 m to drive while downloading, one more whole loop (2π·4 ≈ 25.1 m).
//! assert!((stay_length(&circle, 0.0, FRAC_PI_2, 10.0) - (2.0 * PI + 8.0 * PI)).abs() < 1e-9);
//! # Ok::<(), datamule_geometry::GeometryError>(())
//! ```

use std::f64::consts::TAU;

use datamule_aco_dynamic::{AlternativeParams, leg_alternatives};
use datamule_geometry::DirectedCircle;

use crate::scenario::Scenario;

/// The ends and length of one alternative of a leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegEnds {
    /// Length, metres.
    pub length: f64,
    /// Polar angle where it leaves the first circle.
    pub depart: f64,
    /// Polar angle where it joins the second circle.
    pub arrive: f64,
}

/// Every alternative between every pair of circles of a field with `k` agents, in the team
/// indexing of [`crate::problem::team_problem`] (starts `0..k`, sensors `k..k+n`, ends after).
///
/// Only legs a plan can drive are enumerated: from a start or a sensor to a different sensor or
/// an end. A pair without a collision-free alternative has none.
#[derive(Debug, Clone)]
pub struct LegTable {
    k: usize,
    sensors: usize,
    circles: Vec<DirectedCircle>,
    legs: Vec<Vec<LegEnds>>,
}

impl LegTable {
    /// The alternatives of every leg under each of `params` (their union, shortest first).
    ///
    /// # Panics
    /// When `k` exceeds the scenario's start nodes.
    pub fn new(scenario: &Scenario, k: usize, params: &[AlternativeParams]) -> Self {
        let circles: Vec<DirectedCircle> = scenario.starts()[..k]
            .iter()
            .map(|start| start.circle)
            .chain(scenario.sensors().iter().map(|s| *s.motion.circle()))
            .chain(scenario.end_nodes().iter().map(|e| *e.motion.circle()))
            .collect();
        let nodes = circles.len();
        let sensors = scenario.sensors().len();
        // One row of legs per tail, in parallel (each leg is independent; the order of the
        // rows does not depend on the threads).
        use rayon::prelude::*;
        let rows: Vec<Vec<Vec<LegEnds>>> = (0..k + sensors)
            .into_par_iter()
            .map(|from| {
                (0..nodes)
                    .map(|to| {
                        if from == to || to < k {
                            return Vec::new();
                        }
                        let mut leg: Vec<LegEnds> = params
                            .iter()
                            .filter_map(|params| {
                                leg_alternatives(
                                    &circles[from],
                                    &circles[to],
                                    scenario.hulls(),
                                    params,
                                )
                                .ok()
                            })
                            .flatten()
                            .map(|alt| LegEnds {
                                length: alt.length,
                                depart: alt.depart_angle,
                                arrive: alt.arrive_angle,
                            })
                            .collect();
                        leg.sort_by(|a, b| a.length.total_cmp(&b.length));
                        leg.dedup();
                        leg
                    })
                    .collect()
            })
            .collect();
        let mut legs: Vec<Vec<LegEnds>> = rows.into_iter().flatten().collect();
        legs.resize(nodes * nodes, Vec::new());
        LegTable {
            k,
            sensors,
            circles,
            legs,
        }
    }

    /// The number of agents `k`.
    pub fn k(&self) -> usize {
        self.k
    }

    /// The number of sensor nodes `n`.
    pub fn sensors(&self) -> usize {
        self.sensors
    }

    /// The number of nodes, `k + n + ends`.
    pub fn len(&self) -> usize {
        self.circles.len()
    }

    /// Whether the table has no nodes.
    pub fn is_empty(&self) -> bool {
        self.circles.is_empty()
    }

    /// The end nodes' indices.
    pub fn ends(&self) -> std::ops::Range<usize> {
        self.k + self.sensors..self.circles.len()
    }

    /// The circle of `node`.
    pub fn circle(&self, node: usize) -> &DirectedCircle {
        &self.circles[node]
    }

    /// The alternatives from `from` to `to`, shortest first (empty for a leg no plan drives).
    pub fn legs(&self, from: usize, to: usize) -> &[LegEnds] {
        &self.legs[from * self.circles.len() + to]
    }
}

/// The least length (metres) a robot drives on `circle` when it joins at `arrive` and leaves at
/// `depart` after driving at least `min_length` metres on it: the sweep from `arrive` to
/// `depart` in the circle's rotation plus the fewest whole loops that make it `≥ min_length`.
///
/// This is how `datamule_timing::NodeMotion::visit_waiting` times a stay (without waiting
/// loops, which only add loops); the tolerances are a little wider than the timer's, so the
/// result never exceeds the timer's stay.
pub fn stay_length(circle: &DirectedCircle, arrive: f64, depart: f64, min_length: f64) -> f64 {
    let mut sweep = circle.sweep_to(arrive, depart);
    if sweep > TAU - 1e-7 {
        sweep = 0.0;
    }
    let loop_length = TAU * circle.radius;
    let direct = sweep * circle.radius;
    let loops = ((min_length - direct) / loop_length - 1e-7).ceil().max(0.0);
    direct + loops * loop_length
}

/// The least length (metres) driven on sensor `sensor`'s circle while downloading its data at
/// the best rate `r1`, `v · g / r1` (a hair less, for rounding).
pub fn download_length(scenario: &Scenario, sensor: usize) -> f64 {
    least_length(scenario, scenario.sensors()[sensor].data)
}

/// The least length (metres) driven on start node `start`'s circle while reading its data
/// (0 without data) at the best rate `r1`, as [`download_length`].
pub fn start_read_length(scenario: &Scenario, start: usize) -> f64 {
    least_length(scenario, scenario.starts()[start].data)
}

/// `v · data / r1`, a hair less for rounding.
fn least_length(scenario: &Scenario, data: f64) -> f64 {
    scenario.robot().speed * data / scenario.rate().base_rate() * (1.0 - 1e-9)
}

#[cfg(test)]
mod tests {
    use datamule_geometry::Rotation;
    use datamule_timing::NodeMotion;
    use glam::DVec2;
    use proptest::prelude::*;

    use super::*;

    proptest! {
        /// The least stay is exactly the timer's stay when the download runs at the length it
        /// is given, for both rotations and any angles: never more (it is a lower bound), and
        /// not less by more than rounding (it is tight).
        #[test]
        fn stay_length_is_the_timers_stay(
            radius in 4.0f64..8.0,
            clockwise in any::<bool>(),
            arrive in -7.0f64..7.0,
            depart in -7.0f64..7.0,
            download in 0.0f64..30.0,
            arrival_time in 0.0f64..200.0,
        ) {
            let rotation = if clockwise { Rotation::Clockwise } else { Rotation::CounterClockwise };
            let circle = DirectedCircle::new(DVec2::new(3.0, -2.0), radius, rotation).unwrap();
            let speed = 4.0;
            let motion = NodeMotion::new(circle, 0.5, speed).unwrap();
            let visit = motion.visit(arrive, arrival_time, download, depart).unwrap();
            let timer = (visit.departure_time - arrival_time) * speed;
            let ours = stay_length(&circle, arrive, depart, download * speed);
            prop_assert!(ours <= timer + 1e-9, "{ours} > {timer}");
            // Equal, except where the two tolerances disagree about a whole loop.
            let loop_length = TAU * radius;
            let close = (ours - timer).abs() < 1e-6 || (timer - ours - loop_length).abs() < 1e-5;
            prop_assert!(close, "{ours} against {timer}");
        }
    }
}
