//! The time-dependent walk of Algorithm 5: from `t = 0` along one choice of alternatives, each
//! arrival time fixing a node's phase, hence distance, rate, download time and loops.

//!
//! The stay functions at the end of this file ([`start_stay`], [`sensor_stay`], [`end_stay`],
//! [`arrival_after`]) are the one timing of a circle: the walker, the exact search and the
//! route timer ([`crate::RouteTimer`]) all call them.

use datamule_timing::{NodeMotion, StayTolerance, TimingError, Visit, VisitKind};
use datamule_transmission::{RateModel, TransmissionError};

use crate::problem::travel_time;
use crate::waiting::moves_phase;
use crate::{Alternative, BufferEstimate, DynamicError, StartStop, SubPathProblem};

/// One stay on a circle of the sequence, with the radio numbers that decided it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Stay {
    /// The timing of the stay (arrival, loops, departure, on-circle arc).
    pub visit: Visit,
    /// Zone index, `None` when nothing is transferred out of range.
    pub zone: Option<u8>,
    /// Transfer rate, bytes/s (zero out of range).
    pub rate: f64,
}

/// The outcome of one walk.
#[derive(Debug, Clone)]
pub(crate) struct Walk {
    /// Stays in order: start, sensors, end.
    pub stays: Vec<Stay>,
    /// `t_full`, when the upload at the end node completes.
    pub t_full: f64,
    /// The waiting loops driven per circle (the problem's, plus those the walk added to reach
    /// a node in radio range), as [`SubPathProblem::waits`].
    pub waits: Vec<u32>,
}

/// Why a walk failed.
#[derive(Debug, Clone)]
pub(crate) enum WalkError {
    /// This choice reaches a node out of radio range; another choice may not.
    Infeasible(DynamicError),
    /// Bad input that no choice can fix.
    Fatal(DynamicError),
}

/// How many circles before an out-of-range node a walk may wait on to reach it in range.
pub const REPAIR_CIRCLES: usize = 3;

/// Everything a walk needs, built once per sub-path.
pub(crate) struct Walker<'a> {
    problem: &'a SubPathProblem,
    legs: &'a [Vec<Alternative>],
    start_motion: NodeMotion,
    total_data: f64,
}

impl<'a> Walker<'a> {
    /// A walker over the legs' alternatives (`legs.len() == stops + 1`).
    pub fn new(
        problem: &'a SubPathProblem,
        legs: &'a [Vec<Alternative>],
    ) -> Result<Self, DynamicError> {
        let start_motion =
            start_motion(&problem.start, problem.speed).map_err(|source| DynamicError::Timing {
                node: problem.start.id.clone(),
                source,
            })?;
        Ok(Self {
            problem,
            legs,
            start_motion,
            total_data: problem.total_data(),
        })
    }

    /// The legs' alternatives.
    pub fn legs(&self) -> &[Vec<Alternative>] {
        self.legs
    }

    /// The problem.
    pub fn problem(&self) -> &SubPathProblem {
        self.problem
    }

    /// The whole walk for `choice` (one alternative index per leg).
    ///
    /// When a node is reached at a phase out of radio range, the walk waits whole loops on one
    /// earlier circle whose loops move the phase there (of the [`REPAIR_CIRCLES`] nearest
    /// such, nearest first, up to [`crate::MAX_WAITS_PER_CIRCLE`] loops) and drives on from
    /// there; only when none helps is the choice infeasible.
    pub fn walk(&self, choice: &[usize]) -> Result<Walk, WalkError> {
        let circles = self.legs.len();
        let mut waits: Vec<u32> = (0..circles).map(|c| self.problem.waits_at(c)).collect();
        let mut stays: Vec<Stay> = Vec::with_capacity(circles + 1);
        while stays.len() <= circles {
            let circle = stays.len();
            match self.stay_at(circle, choice, &stays, &waits) {
                Ok(stay) => stays.push(stay),
                Err(WalkError::Infeasible(error)) => {
                    if !self.repair(circle, choice, &mut stays, &mut waits) {
                        return Err(WalkError::Infeasible(error));
                    }
                }
                Err(fatal) => return Err(fatal),
            }
        }
        let t_full = stays[circles].visit.departure_time;
        Ok(Walk {
            stays,
            t_full,
            waits,
        })
    }

    /// Tries waiting loops on the circles before `failed` until circle `failed` is in range;
    /// on success `stays` and `waits` hold the repaired walk up to and including `failed`.
    fn repair(
        &self,
        failed: usize,
        choice: &[usize],
        stays: &mut Vec<Stay>,
        waits: &mut [u32],
    ) -> bool {
        let radius = self.circle_radius(failed);
        let useful = (0..failed)
            .rev()
            .filter(|&c| moves_phase(self.circle_radius(c), radius))
            .take(REPAIR_CIRCLES);
        for circle in useful {
            for extra in 1..=crate::MAX_WAITS_PER_CIRCLE {
                let mut trial_waits = waits.to_vec();
                trial_waits[circle] += extra;
                let mut trial: Vec<Stay> = stays[..circle].to_vec();
                let reached = (circle..=failed).all(|c| {
                    match self.stay_at(c, choice, &trial, &trial_waits) {
                        Ok(stay) => {
                            trial.push(stay);
                            true
                        }
                        Err(_) => false,
                    }
                });
                if reached {
                    *stays = trial;
                    waits.copy_from_slice(&trial_waits);
                    return true;
                }
            }
        }
        false
    }

    /// The radius of circle `circle` of the sequence (0 the start, `legs.len()` the end).
    fn circle_radius(&self, circle: usize) -> f64 {
        if circle == 0 {
            self.problem.start.circle.radius
        } else if circle > self.problem.stops.len() {
            self.problem.end.motion.circle().radius
        } else {
            self.problem.stops[circle - 1].motion.circle().radius
        }
    }

    /// The stay on circle `circle` (0 the start, `legs.len()` the end) after `stays` (the
    /// circles before it), with `waits[circle]` waiting loops.
    fn stay_at(
        &self,
        circle: usize,
        choice: &[usize],
        stays: &[Stay],
        waits: &[u32],
    ) -> Result<Stay, WalkError> {
        if circle == 0 {
            let first = &self.legs[0][choice[0]];
            return self.start_stay_waiting(first.depart_angle, waits[0]);
        }
        let incoming = &self.legs[circle - 1][choice[circle - 1]];
        let time = arrival_after(
            &stays[circle - 1],
            incoming.length,
            self.problem.speed,
            self.problem.buffer_estimate,
        );
        if circle == self.legs.len() {
            return self.end_stay(incoming.arrive_angle, time);
        }
        let outgoing = &self.legs[circle][choice[circle]];
        self.sensor_stay_waiting(
            circle - 1,
            incoming.arrive_angle,
            time,
            outgoing.depart_angle,
            waits[circle],
        )
    }

    /// The stay on the start circle, leaving at `depart_angle`.
    pub fn start_stay(&self, depart_angle: f64) -> Result<Stay, WalkError> {
        self.start_stay_waiting(depart_angle, self.problem.waits_at(0))
    }

    /// The stay on the start circle, leaving at `depart_angle` after `waiting` loops.
    fn start_stay_waiting(&self, depart_angle: f64, waiting: u32) -> Result<Stay, WalkError> {
        let start = &self.problem.start;
        start_stay(
            &self.problem.rates,
            self.problem.stay_tolerance(0),
            &self.start_motion,
            start,
            depart_angle,
            waiting,
        )
        .map_err(|error| error.for_node(&start.id))
    }

    /// The stay at sensor `stop` (0-based), joined at `arrival_angle` at `arrival_time` and
    /// left at `depart_angle`.
    pub fn sensor_stay(
        &self,
        stop: usize,
        arrival_angle: f64,
        arrival_time: f64,
        depart_angle: f64,
    ) -> Result<Stay, WalkError> {
        let waiting = self.problem.waits_at(stop + 1);
        self.sensor_stay_waiting(stop, arrival_angle, arrival_time, depart_angle, waiting)
    }

    /// [`Walker::sensor_stay`] with `waiting` waiting loops.
    fn sensor_stay_waiting(
        &self,
        stop: usize,
        arrival_angle: f64,
        arrival_time: f64,
        depart_angle: f64,
        waiting: u32,
    ) -> Result<Stay, WalkError> {
        let sensor = &self.problem.stops[stop];
        sensor_stay(
            &self.problem.rates,
            self.problem.stay_tolerance(stop + 1),
            &sensor.motion,
            sensor.data_bytes,
            arrival_angle,
            arrival_time,
            depart_angle,
            waiting,
        )
        .map_err(|error| error.for_node(&sensor.id))
    }

    /// The stay on the end circle, joined at `arrival_angle` at `arrival_time`; it lasts the
    /// upload of everything collected.
    pub fn end_stay(&self, arrival_angle: f64, arrival_time: f64) -> Result<Stay, WalkError> {
        let end = &self.problem.end;
        end_stay(
            &self.problem.rates,
            self.problem.stay_tolerance(self.problem.stops.len() + 1),
            &end.motion,
            self.total_data,
            arrival_angle,
            arrival_time,
        )
        .map_err(|error| error.for_node(&end.id))
    }

    /// A lower bound on the time from leaving circle `circle` (0 = start) to `t_full`: the
    /// shortest alternative of every remaining leg at speed `v`, every remaining download
    /// and the upload at the base (largest) rate.
    pub fn remaining_bound(&self, circle: usize) -> f64 {
        let speed = self.problem.speed;
        let base_rate = self.problem.rates.base_rate();
        let travel: f64 = self.legs[circle..]
            .iter()
            .map(|leg| {
                leg.iter()
                    .map(|alt| alt.length)
                    .fold(f64::INFINITY, f64::min)
                    / speed
            })
            .sum();
        let downloads: f64 = self.problem.stops[circle.min(self.problem.stops.len())..]
            .iter()
            .map(|stop| stop.data_bytes / base_rate)
            .sum();
        travel + downloads + self.total_data / base_rate
    }
}

/// Why a stay cannot be timed.
#[derive(Debug, Clone)]
pub(crate) enum StayError {
    /// The node's motion refused the numbers.
    Timing(TimingError),
    /// The radio model refused them (out of range, or a bad amount or distance).
    Transmission(TransmissionError),
}

impl StayError {
    /// The walk error naming `node`: out of range is [`WalkError::Infeasible`] (another choice
    /// may arrive at a better phase), everything else [`WalkError::Fatal`].
    fn for_node(self, node: &str) -> WalkError {
        match self {
            StayError::Timing(source) => WalkError::Fatal(DynamicError::Timing {
                node: node.to_owned(),
                source,
            }),
            StayError::Transmission(TransmissionError::OutOfRange { distance, max }) => {
                WalkError::Infeasible(DynamicError::OutOfRange {
                    node: node.to_owned(),
                    distance,
                    max,
                })
            }
            StayError::Transmission(source) => WalkError::Fatal(DynamicError::Transmission {
                node: node.to_owned(),
                source,
            }),
        }
    }
}

/// The motion of a start node: on the robot's start circle at speed `speed`, from its node
/// angle at `t = 0`.
pub(crate) fn start_motion(start: &StartStop, speed: f64) -> Result<NodeMotion, TimingError> {
    NodeMotion::new(start.circle, start.node_angle, speed)
}

/// When the robot joins the next circle after leaving `stay` along a leg of `length` metres
/// at `speed`, with the jog of its time buffer when `estimate` is set.
pub(crate) fn arrival_after(
    stay: &Stay,
    length: f64,
    speed: f64,
    estimate: Option<BufferEstimate>,
) -> f64 {
    let visit = &stay.visit;
    let first = visit.kind == VisitKind::Start;
    let dwell = visit.departure_time - visit.arrival_time;
    visit.departure_time + travel_time(estimate, first, dwell, length, speed)
}

/// The stay on a start circle (`motion` from [`start_motion`]), the one timing of every start
/// stay: from the robot's start angle at `t = 0`, long enough to read the start node's data at
/// the rate of their fixed distance (whole loops added as needed, then `waiting` more), left at
/// `depart_angle`. Without data it is the drive to `depart_angle`; the zone is that of the
/// distance all the same (Table 2 counts it).
pub(crate) fn start_stay(
    rates: &RateModel,
    tolerance: StayTolerance,
    motion: &NodeMotion,
    start: &StartStop,
    depart_angle: f64,
    waiting: u32,
) -> Result<Stay, StayError> {
    let (zone, rate, download_time) =
        contact(rates, motion, start.data_bytes, start.start_angle, 0.0)?;
    let needed = stay_time(
        rates,
        tolerance,
        motion,
        start.data_bytes,
        start.start_angle,
        0.0,
        download_time,
    )?;
    let mut visit = motion
        .start_reading(start.start_angle, needed, depart_angle, waiting)
        .map_err(StayError::Timing)?;
    visit.download_time = download_time;
    Ok(Stay { visit, zone, rate })
}

/// The stay on a sensor's circle: joined at `arrival_angle` at `arrival_time` (which fix the
/// phase, hence the distance, zone and rate), long enough to download `bytes` (whole loops
/// added as needed, then `waiting` more), left at `depart_angle`.
#[allow(clippy::too_many_arguments)] // The stay's inputs, each a number of its own.
pub(crate) fn sensor_stay(
    rates: &RateModel,
    tolerance: StayTolerance,
    motion: &NodeMotion,
    bytes: f64,
    arrival_angle: f64,
    arrival_time: f64,
    depart_angle: f64,
    waiting: u32,
) -> Result<Stay, StayError> {
    let (zone, rate, download_time) = contact(rates, motion, bytes, arrival_angle, arrival_time)?;
    let needed = stay_time(
        rates,
        tolerance,
        motion,
        bytes,
        arrival_angle,
        arrival_time,
        download_time,
    )?;
    let mut visit = motion
        .visit_waiting(arrival_angle, arrival_time, needed, depart_angle, waiting)
        .map_err(StayError::Timing)?;
    visit.download_time = download_time;
    Ok(Stay { visit, zone, rate })
}

/// The stay on the end circle: joined at `arrival_angle` at `arrival_time`, it lasts the
/// upload of `bytes` (its departure is `t_full`).
pub(crate) fn end_stay(
    rates: &RateModel,
    tolerance: StayTolerance,
    motion: &NodeMotion,
    bytes: f64,
    arrival_angle: f64,
    arrival_time: f64,
) -> Result<Stay, StayError> {
    let (zone, rate, upload_time) = contact(rates, motion, bytes, arrival_angle, arrival_time)?;
    // The robot circles until the upload is done, so no `1 + E` for leaving sooner; one that
    // joins up to `tolerance.arrival` late still ends it by the planned end.
    let needed = if tolerance.is_exact() {
        upload_time
    } else {
        tolerance.arrival
            + worst_transfer_time(
                rates,
                tolerance,
                motion,
                bytes,
                arrival_angle,
                arrival_time,
                upload_time,
            )?
    };
    let mut visit = motion
        .finish(arrival_angle, arrival_time, needed)
        .map_err(StayError::Timing)?;
    visit.download_time = upload_time;
    Ok(Stay { visit, zone, rate })
}

/// How long a sensor or start stay must last to move `bytes` for every timing error within
/// `tolerance` (`docs/model.md`, Time buffers, stay rule): `(1 + E) t*`, as a fast robot
/// leaves its planned arc sooner; `nominal` itself (bit for bit) under exact timing.
pub(crate) fn stay_time(
    rates: &RateModel,
    tolerance: StayTolerance,
    motion: &NodeMotion,
    bytes: f64,
    arrival_angle: f64,
    arrival_time: f64,
    nominal: f64,
) -> Result<f64, StayError> {
    if tolerance.is_exact() || bytes == 0.0 {
        return Ok(nominal);
    }
    let worst = worst_transfer_time(
        rates,
        tolerance,
        motion,
        bytes,
        arrival_angle,
        arrival_time,
        nominal,
    )?;
    Ok((1.0 + tolerance.speed) * worst)
}

/// The stay rule's fixed point `t*`: the transfer time of `bytes` at the worst distance over
/// the phase window that `tolerance` opens during the transfer itself, from `nominal` (the
/// on-time transfer time) up, a zone at a time.
fn worst_transfer_time(
    rates: &RateModel,
    tolerance: StayTolerance,
    motion: &NodeMotion,
    bytes: f64,
    arrival_angle: f64,
    arrival_time: f64,
    nominal: f64,
) -> Result<f64, StayError> {
    if bytes == 0.0 {
        return Ok(0.0);
    }
    let mut time = nominal;
    // The time grows only when the worst zone does: at most one step per zone, and one more
    // to see it settle.
    for _ in 0..=usize::from(rates.zones()) + 1 {
        let width = tolerance.half_width(motion.angular_speed(), time);
        let distance = motion
            .worst_phase_distance(arrival_angle, arrival_time, width)
            .map_err(StayError::Timing)?;
        let next = rates
            .contact_time(bytes, distance)
            .map_err(StayError::Transmission)?;
        if next <= time {
            return Ok(time);
        }
        time = next;
    }
    Ok(time)
}

/// Zone, rate and transfer time of `bytes` for a robot joining `motion`'s circle at
/// `arrival_angle` at `arrival_time`. Nothing to transfer takes no time even out of range.
pub(crate) fn contact(
    rates: &RateModel,
    motion: &NodeMotion,
    bytes: f64,
    arrival_angle: f64,
    arrival_time: f64,
) -> Result<(Option<u8>, f64, f64), StayError> {
    let distance = motion
        .phase_distance(arrival_angle, arrival_time)
        .map_err(StayError::Timing)?;
    let zone = rates.zone(distance).map_err(StayError::Transmission)?;
    let rate = zone.map_or(0.0, |zone| zone.rate);
    let index = zone.map(|zone| zone.index);
    if bytes == 0.0 {
        return Ok((index, rate, 0.0));
    }
    let time = rates
        .contact_time(bytes, distance)
        .map_err(StayError::Transmission)?;
    Ok((index, rate, time))
}
