//! The model bound: a lower bound on the full collection time of every plan made of the
//! model's legs and stays (beyond the paper).
//!
//! [`crate::bounds::lower::lower_bound`] holds for every viable plan, whatever its legs; this one
//! holds for the plans the planner can make: every leg is an alternative `P_ij` of
//! Algorithms 3-4 (either preset's enumeration: the paper's tree, or the tree and the visibility
//! graph together), every stay on a circle runs from the incoming leg's arrival angle to the
//! outgoing leg's departure angle in the circle's rotation, whole loops added until the
//! transfer (at best at rate `r1`) is done. So each leg costs at least its shortest
//! alternative and each stay at least the arc between the two legs. The proof is in
//! `docs/lower-bound.md`.
//!
//! ```
//! use datamule::generate::{generate, GenerateParams};
//! let model = generate(&GenerateParams::new(6, 2, 2).seed(1).field_size(90.0))?;
//! let scenario = datamule::Scenario::from_file_model(model)?;
//! let plain = datamule::bounds::lower::lower_bound(&scenario, 2)?;
//! let bound = datamule::bounds::model::model_bound(&scenario, 2)?;
//! // Legs are no shorter than the gaps, stays no shorter than the downloads.
//! assert!(bound.shared_work >= plain.parts.assignment_work);
//! assert!(bound.value >= plain.assignment);
//! // And no plan of the model beats it.
//! let plan = datamule::plan(&scenario, &datamule::PlanOptions::new(2).seed(1))?;
//! assert!(bound.value <= plan.metrics.full_time + 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use datamule_format::Preset;
use serde::{Deserialize, Serialize};

use crate::bounds::legs::{LegEnds, LegTable, download_length, start_read_length, stay_length};
use crate::bounds::lower::{LowerBoundError, lower_bound, min_cost_assignment};
use crate::preset::dynamic_params;
use crate::scenario::Scenario;

/// The model bound on the full collection time of every plan of `k` agents made of the model's
/// legs and stays, with its parts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelBound {
    /// The bound, seconds: the largest of `plain`, `single_node` and `shared_work`.
    pub value: f64,
    /// The plain assignment bound ([`crate::bounds::lower::LowerBound::assignment`]), valid for
    /// every plan, seconds.
    pub plain: f64,
    /// The slowest single node: `max_i [reach_i/v + s_i/v + home_i/v + g_i/r1]`, with `s_i` the
    /// shortest stay on circle `i` between any incoming and any outgoing leg, seconds.
    pub single_node: f64,
    /// The shared work: `(travel/v + Σ g_i/r1) / k`, seconds.
    pub shared_work: f64,
    /// The cheapest assignment of successors on the legs and stays, metres: every link costs
    /// its alternative's length, the whole stay on a start circle before it, and half of the
    /// least stays at its two sensor circles (see `docs/lower-bound.md`).
    pub travel: f64,
}

/// The model bound of `scenario` with its first `k` start nodes.
///
/// # Errors
/// [`LowerBoundError::NoAgents`], [`LowerBoundError::NotEnoughStarts`].
///
/// # Algorithm
/// 1. Every leg's alternatives under both presets' parameters ([`LegTable`]).
/// 2. For sensor `j`, each incoming alternative `a` gets `A_j(a)`, the least stay from its
///    arrival angle to the departure angle of any outgoing alternative (at least the download
///    at `r1`); each outgoing alternative `b` gets `B_j(b)`, the least stay from any incoming
///    arrival angle to its departure.
/// 3. Link costs: sensor `i` → sensor `j`: `min_a len(a) + B_i(a)/2 + A_j(a)/2`; start `l` →
///    sensor `j`: `min_a len(a) + stay_l(a) + A_j(a)/2` (`stay_l` the sweep from the start
///    angle, whole loops added to cover the read of the start node's data at `r1`); to an
///    end: the same without the `A` term.
/// 4. The Hungarian algorithm on starts and sensors against sensors and `k` end slots gives
///    `travel`; shared work `(travel/v + (Σ g_i + Σ_l g_l^start)/r1) / k` (every agent uploads
///    its start node's data too).
///
/// `O(n² a² + (n + k)³)` for `n` sensors with `a` alternatives per leg, after the legs.
pub fn model_bound(scenario: &Scenario, k: usize) -> Result<ModelBound, LowerBoundError> {
    let plain = lower_bound(scenario, k)?;
    let n_prime = crate::problem::node_count(scenario, k);
    let params = [Preset::Paper, Preset::Improved]
        .map(|preset| dynamic_params(scenario, preset, 0, n_prime).alternatives);
    let table = LegTable::new(scenario, k, &params);
    Ok(model_bound_on(scenario, &table, plain.assignment, &plain))
}

/// [`model_bound`] on a built leg table.
fn model_bound_on(
    scenario: &Scenario,
    table: &LegTable,
    plain_value: f64,
    plain: &crate::bounds::lower::LowerBound,
) -> ModelBound {
    let (k, n) = (table.k(), table.sensors());
    let speed = scenario.robot().speed;
    let base_rate = scenario.rate().base_rate();
    // Every agent uploads its start node's data too.
    let upload: f64 = scenario
        .sensors()
        .iter()
        .map(|s| s.data)
        .chain(scenario.starts()[..k].iter().map(|s| s.data))
        .map(|data| data / base_rate)
        .sum();
    let ends = table.ends();
    // Incoming and outgoing alternatives of sensor node `k + j`.
    let incoming = |j: usize| {
        (0..k + n)
            .filter(move |&from| from != k + j)
            .flat_map(move |from| table.legs(from, k + j).iter())
    };
    let outgoing = |j: usize| {
        (k..table.len())
            .filter(move |&to| to != k + j)
            .flat_map(move |to| table.legs(k + j, to).iter())
    };
    // Least stays, keyed by the alternative's angle (A: arrival, B: departure).
    let mut least_stay = vec![f64::INFINITY; n];
    let arrive_cost: Vec<Vec<(f64, f64)>> = (0..n)
        .map(|j| {
            let circle = table.circle(k + j);
            let download = download_length(scenario, j);
            let departures: Vec<f64> = outgoing(j).map(|b| b.depart).collect();
            incoming(j)
                .map(|a| {
                    let cost = departures
                        .iter()
                        .map(|&depart| stay_length(circle, a.arrive, depart, download))
                        .fold(f64::INFINITY, f64::min);
                    least_stay[j] = least_stay[j].min(cost);
                    (a.arrive, cost)
                })
                .collect()
        })
        .collect();
    let depart_cost: Vec<Vec<(f64, f64)>> = (0..n)
        .map(|j| {
            let circle = table.circle(k + j);
            let download = download_length(scenario, j);
            let arrivals: Vec<f64> = incoming(j).map(|a| a.arrive).collect();
            outgoing(j)
                .map(|b| {
                    let cost = arrivals
                        .iter()
                        .map(|&arrive| stay_length(circle, arrive, b.depart, download))
                        .fold(f64::INFINITY, f64::min);
                    (b.depart, cost)
                })
                .collect()
        })
        .collect();
    let lookup = |costs: &[(f64, f64)], angle: f64| {
        costs
            .iter()
            .filter(|(a, _)| *a == angle)
            .map(|(_, c)| *c)
            .fold(f64::INFINITY, f64::min)
    };
    let start_angles: Vec<f64> = scenario.starts()[..k]
        .iter()
        .map(|s| s.start_angle)
        .collect();
    let start_reads: Vec<f64> = (0..k).map(|l| start_read_length(scenario, l)).collect();
    // The cost of leaving tail `from` along `leg` into head sensor `to` (None: an end), with
    // the weights `(before, after)` that split each sensor's stay between its two links.
    let link = |from: usize, to: Option<usize>, leg: &LegEnds, (wb, wa): (f64, f64)| {
        let before = if from < k {
            stay_length(
                table.circle(from),
                start_angles[from],
                leg.depart,
                start_reads[from],
            )
        } else if wb > 0.0 {
            wb * lookup(&depart_cost[from - k], leg.depart)
        } else {
            0.0
        };
        let after = match to {
            Some(j) if wa > 0.0 => wa * lookup(&arrive_cost[j], leg.arrive),
            _ => 0.0,
        };
        leg.length + before + after
    };
    let cheapest = |from: usize, to: usize, head: Option<usize>, weights: (f64, f64)| {
        table
            .legs(from, to)
            .iter()
            .map(|leg| link(from, head, leg, weights))
            .fold(f64::INFINITY, f64::min)
    };
    // Tails: starts 0..k, sensors k..k+n (node indices); heads: sensors 0..n, end slots after.
    let travel_with = |weights: (f64, f64)| {
        let to_end: Vec<f64> = (0..k + n)
            .map(|from| {
                ends.clone()
                    .map(|end| cheapest(from, end, None, weights))
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        min_cost_assignment(k + n, |tail, head| {
            if head >= n {
                to_end[tail]
            } else if tail == k + head {
                f64::INFINITY
            } else {
                cheapest(tail, k + head, Some(head), weights)
            }
        })
    };
    // Each split is a valid bound (docs/lower-bound.md); the largest is kept.
    let travel = [(1.0, 0.0), (0.0, 1.0), (0.5, 0.5)]
        .map(travel_with)
        .into_iter()
        .fold(0.0, f64::max);
    let shared_work = (travel / speed + upload) / k as f64;
    // Single node: the plain reach and home legs, the least stay, the upload.
    let single_node = (0..n)
        .map(|j| {
            let data = scenario.sensors()[j].data / base_rate;
            plain.parts.node_times[j] + (least_stay[j] / speed - data).max(0.0)
        })
        .fold(0.0, f64::max);
    ModelBound {
        value: plain_value.max(single_node).max(shared_work),
        plain: plain_value,
        single_node,
        shared_work,
        travel,
    }
}
