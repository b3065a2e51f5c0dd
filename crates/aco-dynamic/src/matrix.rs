//! The leg cost matrix: Algorithm 2's matrix from the real leg machinery and the expected
//! stay on each circle (beyond the paper).

use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

use datamule_transmission::RateModel;

use crate::RouteTimer;

/// Samples of the phase used by [`expected_download`].
pub const PHASE_SAMPLES: usize = 720;

/// The expected time to transfer `bytes` on a circle of `radius` when the robot joins at a
/// uniformly random phase: the mean over [`PHASE_SAMPLES`] phases of `bytes / r(chord)`;
/// phases out of radio range count at the slowest zone's rate.
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::expected_download;
/// use datamule_transmission::RateModel;
/// let rates = RateModel::paper(4.0)?;
/// let best = 500_000.0 / rates.base_rate();
/// let expected = expected_download(&rates, 6.0, 500_000.0);
/// assert!(expected > best && expected < 4.0 * best);
/// # Ok::<(), datamule_transmission::TransmissionError>(())
/// ```
pub fn expected_download(rates: &RateModel, radius: f64, bytes: f64) -> f64 {
    if !(bytes.is_finite() && bytes > 0.0) {
        return 0.0;
    }
    let slowest = rates
        .table()
        .last()
        .map_or(rates.base_rate(), |zone| zone.rate);
    let mut total = 0.0;
    for sample in 0..PHASE_SAMPLES {
        let phase = (sample as f64 + 0.5) / PHASE_SAMPLES as f64 * TAU;
        let chord = 2.0 * radius * (phase / 2.0).sin().abs();
        let rate = match rates.rate(chord) {
            Ok(rate) if rate > 0.0 => rate,
            _ => slowest,
        };
        total += bytes / rate;
    }
    total / PHASE_SAMPLES as f64
}

/// The obstacle-aware matrix of Algorithm 2 over the timer's [`crate::TeamProblem`] (team
/// indexing), in metres (time × `v`), row-major, `len × len`.
///
/// Entry `(i, j)`: the shortest alternative from circle `i` to circle `j` (start circles leave
/// from their start pose's circle), or the centre distance scaled by the mean leg/centre ratio
/// for pairs beyond the `neighbours` nearest (by centre distance; every end node is kept); for
/// a sensor `j`, plus `v (E[δ_j] + P_j / 2 − g_j / r1) + v g_j E_end[1/r]`: the expected stay
/// beyond what Algorithm 2 already counts (`v g_j / r1`), half a loop of period `P_j` to reach
/// the departure tangent, and the expected upload of `g_j` at the best end node's circle.
/// Pairs with no alternative (a leg that cannot be driven) cost `unreachable`.
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{AlternativeParams, EndStop, RouteTimer, SharedHulls, StartStop, TeamProblem, leg_cost_matrix};
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use datamule_timing::NodeMotion;
/// use datamule_transmission::RateModel;
/// use glam::DVec2;
/// let circle = |x: f64| DirectedCircle::new(DVec2::new(x, 0.0), 5.0, Rotation::Clockwise);
/// let hulls = SharedHulls::new(Vec::new());
/// let team = TeamProblem {
///     speed: 4.0,
///     rates: RateModel::paper(4.0)?,
///     hulls: &hulls,
///     starts: vec![StartStop::new("s", circle(0.0)?, 0.0)],
///     sensors: Vec::new(),
///     ends: vec![EndStop { id: "e".into(), motion: NodeMotion::new(circle(50.0)?, 0.0, 4.0)? }],
///     tolerances: Default::default(),
/// };
/// let mut timer = RouteTimer::new(&team, AlternativeParams::paper(), 2);
/// let matrix = leg_cost_matrix(&mut timer, 30, 1e6);
/// // Two clockwise circles 50 m apart: the outer tangent, 50 m long.
/// assert!((matrix[1] - 50.0).abs() < 1e-9);
/// assert_eq!((matrix[0], matrix[3]), (0.0, 0.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn leg_cost_matrix(
    timer: &mut RouteTimer<'_>,
    neighbours: usize,
    unreachable: f64,
) -> Vec<f64> {
    let nodes = timer.problem();
    let size = nodes.len();
    let speed = nodes.speed;
    let rates = &nodes.rates;
    let best = rates.base_rate();
    let upload_factor = nodes
        .ends
        .iter()
        .map(|end| expected_download(rates, end.motion.circle().radius, 1.0))
        .fold(f64::INFINITY, f64::min);
    let upload_factor = if upload_factor.is_finite() {
        upload_factor
    } else {
        1.0 / best
    };
    let stay_extra: Vec<f64> = (0..size)
        .map(|node| match nodes.sensor(node) {
            Some(index) => {
                let sensor = &nodes.sensors[index].stop;
                let radius = sensor.motion.circle().radius;
                let expected = expected_download(rates, radius, sensor.data_bytes);
                speed * (expected - sensor.data_bytes / best).max(0.0)
                    + PI * radius
                    + speed * sensor.data_bytes * upload_factor
            }
            None => 0.0,
        })
        .collect();
    // Leg lengths for the nearest pairs, the ratio for the rest.
    let centre = |i: usize, j: usize| (nodes.circle(i).center - nodes.circle(j).center).length();
    let mut legs: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let penalty = unreachable;
    for i in 0..size {
        if nodes.is_end(i) {
            continue;
        }
        let mut targets: Vec<usize> = (0..size)
            .filter(|&j| j != i && !nodes.is_start(j))
            .collect();
        targets.sort_by(|&a, &b| centre(i, a).total_cmp(&centre(i, b)).then(a.cmp(&b)));
        if neighbours < targets.len() {
            // Keep the nearest, but every end node too (every route ends at one).
            let (near, far) = targets.split_at(neighbours);
            let mut kept = near.to_vec();
            kept.extend(far.iter().copied().filter(|&j| nodes.is_end(j)));
            targets = kept;
        }
        for j in targets {
            let length = timer.leg_length(i, j).unwrap_or(penalty);
            legs.insert((i, j), length);
        }
    }
    let (mut sum_leg, mut sum_centre) = (0.0, 0.0);
    for (&(i, j), &length) in &legs {
        if length < penalty {
            sum_leg += length;
            sum_centre += centre(i, j);
        }
    }
    let ratio = if sum_centre > 0.0 {
        (sum_leg / sum_centre).max(1.0)
    } else {
        1.0
    };
    let mut data = Vec::with_capacity(size * size);
    for i in 0..size {
        for (j, extra) in stay_extra.iter().enumerate() {
            let entry = if i == j {
                0.0
            } else {
                legs.get(&(i, j)).copied().unwrap_or(ratio * centre(i, j)) + extra
            };
            data.push(entry);
        }
    }
    data
}
