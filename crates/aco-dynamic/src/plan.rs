//! Algorithm 3 end to end: alternatives for every leg, the time-dependent choice, and the
//! timed sub-path.

use std::f64::consts::TAU;

use datamule_geometry::{Arc, Path, Segment};
use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::aco::{Solution, solve_aco};
use crate::alternatives::{alternatives_between, check_hulls};
use crate::exact::{ExactOutcome, solve_exact};
use crate::leg_cache::LegCache;
use crate::route::MIN_SEGMENT_LENGTH;
use crate::shared::{HullSet, SharedHulls};
use crate::waiting::add_wait_before;
use crate::walk::{Stay, WalkError, Walker};
use crate::{Alternative, AlternativeParams, DynamicError, DynamicParams, Solver, SubPathProblem};

/// Relative tolerance when comparing a circle radius with `Rmin` and a node speed with `v`.
pub const RELATIVE_TOLERANCE: f64 = 1e-9;

/// What a timed segment belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PathPart {
    /// Driving on circle `circle` of the sequence (0 = start, then the sensors, last = end).
    OnCircle {
        /// Index of the circle in the sequence.
        circle: usize,
    },
    /// Between circle `leg` and circle `leg + 1`, on the chosen alternative.
    Leg {
        /// Index of the leg.
        leg: usize,
    },
    /// One of the three arcs of a jog that delays the robot on leg `leg` ([`crate::Jog`]).
    Jog {
        /// Index of the leg.
        leg: usize,
    },
}

/// A segment with the times the robot starts and ends it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimedSegment {
    /// The geometry.
    pub segment: Segment,
    /// When the robot starts it, seconds.
    pub start_time: f64,
    /// When the robot ends it (`start_time + length / v`), seconds.
    pub end_time: f64,
    /// What it belongs to.
    pub part: PathPart,
}

/// The robot's stay on one circle of the sequence, with the radio numbers that decided it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VisitReport {
    /// The node id.
    pub id: String,
    /// When the robot joins the circle (0 at the start circle), seconds.
    pub arrival_time: f64,
    /// When it leaves (at the end circle, when the upload completes), seconds.
    pub leave_time: f64,
    /// Where it joins, polar angle in `[0, 2π)`.
    pub arrival_angle: f64,
    /// Where it leaves (or ends), polar angle in `[0, 2π)`.
    pub departure_angle: f64,
    /// The constant robot-node distance during the stay, metres (phase chord).
    pub distance: f64,
    /// The transmission zone of that distance (Table 1), `None` out of range with nothing to
    /// transfer.
    pub zone: Option<u8>,
    /// The rate in that zone, bytes/s (0 out of range).
    pub rate: f64,
    /// Transfer time: download at a sensor or start node, upload at the end node. Seconds.
    pub download_time: f64,
    /// Extra loops before the departure (sensors), full loops during the upload (end node).
    pub loops: u32,
}

/// A planned sub-path: timed segments, per-visit reports and `t_full`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubPath {
    /// Every segment in driving order, zero-length ones dropped; each starts when the previous
    /// ends.
    pub segments: Vec<TimedSegment>,
    /// The stay on the start circle.
    pub start_visit: VisitReport,
    /// The stays at the sensor nodes, in visiting order.
    pub visits: Vec<VisitReport>,
    /// The stay on the end circle (the upload).
    pub end_visit: VisitReport,
    /// When the upload at the end node completes, seconds.
    pub t_full: f64,
    /// Total length driven, metres (`t_full · v` up to rounding).
    pub length: f64,
    /// The alternative chosen for each leg (index into that leg's alternatives, shortest
    /// first).
    pub chosen: Vec<usize>,
    /// How many alternatives each leg had.
    pub alternatives_per_leg: Vec<usize>,
    /// The chosen alternatives themselves, one per leg.
    pub legs: Vec<Alternative>,
    /// Who chose the alternatives.
    pub decided_by: Decision,
    /// The waiting loops driven per circle (as [`SubPathProblem::waits`]): those the problem
    /// asked for plus any Algorithm 3 added to reach a node in radio range.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub waits: Vec<u32>,
}

/// Who chose the alternatives of a [`SubPath`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Decision {
    /// The colony of Algorithm 5.
    Colony,
    /// The exact branch and bound (the choice is optimal).
    Exact,
    /// The best choice the branch and bound found before its budget ran out, better than the
    /// colony's (not proven optimal).
    ExactIncumbent,
    /// The caller, through [`time_sub_path`].
    Given,
}

impl SubPath {
    /// The untimed path, for smoothness checks.
    pub fn path(&self) -> Path {
        Path::new(self.segments.iter().map(|timed| timed.segment).collect())
    }
}

/// Plans one sub-path (Algorithm 3): alternatives per leg (Algorithm 4), then the choice that
/// minimises `t_full` (Algorithm 5, or exact), with a `ChaCha8Rng` seeded from `params.seed`.
///
/// # Parameters
/// - `problem`: the visiting sequence with its timing and radio model.
/// - `hulls`: the safety hulls (merged) the path must stay out of: a slice or `Vec`, or a
///   [`SharedHulls`] built once for many calls (same result, faster).
/// - `params`: alternatives, solver and colony parameters.
///
/// # Returns
/// A [`SubPath`] whose segments join with continuous position and heading, curve at most
/// `1 / Rmin`, stay out of every hull, and are timed at speed `v`; every download completes
/// before the robot leaves the node.
///
/// # Errors
/// Input errors ([`DynamicError::InvalidSpeed`], [`DynamicError::SpeedMismatch`],
/// [`DynamicError::CircleTooTight`], [`DynamicError::HullTooSharp`],
/// [`DynamicError::EmptyHull`], [`DynamicError::CircleBlocked`],
/// [`DynamicError::InvalidInput`], [`DynamicError::InvalidParameter`]);
/// [`DynamicError::NoAlternative`] naming both nodes of a leg that cannot be driven;
/// [`DynamicError::OutOfRange`] when every choice reaches some node out of radio range;
/// [`DynamicError::WorkLimit`] when the colony would need, or [`Solver::Exact`] reaches, more
/// than [`DynamicParams::max_stays`] stays.
///
/// # Algorithm
/// 1. Validate; reject circles that enter a hull (the robot drives whole loops on them).
/// 2. For each leg, [`crate::leg_alternatives`].
/// 3. Choose: exact branch and bound if `solver` is [`Solver::Exact`], or [`Solver::Auto`] with
///    the product of the alternative counts at most `exact_limit`; with [`Solver::Auto`] and
///    more combinations, the branch and bound within `exact_budget` stays, then (if it did not
///    complete) the colony, keeping the better; the colony alone with [`Solver::Aco`].
/// 4. Walk the choice from `t = 0` and emit the timed segments and visit reports.
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{plan_sub_path, DynamicParams, EndStop, SensorStop, StartStop, SubPathProblem};
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use datamule_timing::NodeMotion;
/// use datamule_transmission::{RateModel, PAPER_NODE_DATA};
/// use glam::DVec2;
/// let v = 4.0;
/// let circle = |x: f64, y: f64, rotation| DirectedCircle::new(DVec2::new(x, y), 4.0, rotation);
/// let problem = SubPathProblem::new(
///     v,
///     RateModel::paper(4.0)?,
///     StartStop::new("start", circle(0.0, 0.0, Rotation::CounterClockwise)?, 0.0),
///     vec![SensorStop {
///         id: "n1".into(),
///         motion: NodeMotion::new(circle(40.0, 0.0, Rotation::Clockwise)?, 0.0, v)?,
///         data_bytes: PAPER_NODE_DATA,
///     }],
///     EndStop { id: "end".into(), motion: NodeMotion::new(circle(80.0, 0.0, Rotation::CounterClockwise)?, 1.0, v)? },
/// );
/// let sub_path = plan_sub_path(&problem, &[], &DynamicParams::new())?;
/// assert_eq!(sub_path.alternatives_per_leg, vec![1, 1]);
/// assert!((sub_path.t_full - sub_path.length / v).abs() < 1e-9);
/// let visit = &sub_path.visits[0];
/// assert!(visit.leave_time - visit.arrival_time >= visit.download_time - 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan_sub_path<H: HullSet + ?Sized>(
    problem: &SubPathProblem,
    hulls: &H,
    params: &DynamicParams,
) -> Result<SubPath, DynamicError> {
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    plan_sub_path_with_rng(&mut rng, problem, hulls, params)
}

/// [`plan_sub_path`] with the caller's random number generator (only the colony draws from it).
///
/// # Errors
/// As [`plan_sub_path`].
pub fn plan_sub_path_with_rng<H: HullSet + ?Sized>(
    rng: &mut impl RngCore,
    problem: &SubPathProblem,
    hulls: &H,
    params: &DynamicParams,
) -> Result<SubPath, DynamicError> {
    plan_with_legs(rng, problem, &hulls.shared_hulls(), params, None)
}

/// [`plan_sub_path_with_rng`] with the legs' alternatives from `legs` (asked for once per leg
/// over every sub-path planned with the cache; when `legs` was made with other parameters
/// than `params.alternatives`, it is not used). The same sub-path, bit for bit.
///
/// # Errors
/// As [`plan_sub_path`].
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{plan_sub_path, plan_sub_path_with_legs, DynamicParams, EndStop, LegCache, SensorStop, StartStop, SubPathProblem};
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use datamule_timing::NodeMotion;
/// use datamule_transmission::{RateModel, PAPER_NODE_DATA};
/// use glam::DVec2;
/// use rand::SeedableRng;
/// let v = 4.0;
/// let circle = |x: f64, rotation| DirectedCircle::new(DVec2::new(x, 0.0), 4.0, rotation);
/// let problem = SubPathProblem::new(
///     v,
///     RateModel::paper(4.0)?,
///     StartStop::new("S", circle(0.0, Rotation::CounterClockwise)?, 0.0),
///     vec![SensorStop { id: "N".into(), motion: NodeMotion::new(circle(40.0, Rotation::Clockwise)?, 0.0, v)?, data_bytes: PAPER_NODE_DATA }],
///     EndStop { id: "E".into(), motion: NodeMotion::new(circle(80.0, Rotation::CounterClockwise)?, 1.0, v)? },
/// );
/// let params = DynamicParams::new();
/// let legs = LegCache::new(params.alternatives);
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(params.seed);
/// let cached = plan_sub_path_with_legs(&mut rng, &problem, &[], &params, &legs)?;
/// assert_eq!(cached, plan_sub_path(&problem, &[], &params)?);
/// assert_eq!(legs.len(), 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan_sub_path_with_legs<H: HullSet + ?Sized>(
    rng: &mut impl RngCore,
    problem: &SubPathProblem,
    hulls: &H,
    params: &DynamicParams,
    legs: &LegCache,
) -> Result<SubPath, DynamicError> {
    plan_with_legs(rng, problem, &hulls.shared_hulls(), params, Some(legs))
}

fn plan_with_legs(
    rng: &mut impl RngCore,
    problem: &SubPathProblem,
    hulls: &SharedHulls,
    params: &DynamicParams,
    cache: Option<&LegCache>,
) -> Result<SubPath, DynamicError> {
    params.validate()?;
    let legs = prepare(problem, hulls, &params.alternatives, cache)?;
    let mut problem = problem.clone();
    loop {
        match choose(rng, &problem, &legs, params) {
            Err(DynamicError::OutOfRange {
                node,
                distance,
                max,
            }) => {
                // Every choice reaches `node` at a phase out of radio range: wait a loop
                // somewhere before it, which shifts the phase there, and search again.
                if !add_wait_before(&mut problem, &node) {
                    return Err(DynamicError::OutOfRange {
                        node,
                        distance,
                        max,
                    });
                }
            }
            Err(error) => return Err(error),
            Ok((solution, decision)) => return Ok(assemble(&problem, &legs, solution, decision)),
        }
    }
}

/// The time-dependent choice among the legs' alternatives for one set of waiting loops.
fn choose(
    rng: &mut impl RngCore,
    problem: &SubPathProblem,
    legs: &[Vec<Alternative>],
    params: &DynamicParams,
) -> Result<(Solution, Decision), DynamicError> {
    let walker = Walker::new(problem, legs)?;
    let combinations = legs
        .iter()
        .try_fold(1u64, |product, leg| product.checked_mul(leg.len() as u64));
    let exact_without_limit = match params.solver {
        Solver::Exact => true,
        Solver::Aco => false,
        Solver::Auto => {
            params.exact_limit > 0 && combinations.is_some_and(|count| count <= params.exact_limit)
        }
    };
    let (solution, decision) = if exact_without_limit {
        // Bounded by the work limit only: `Exact` asked for the optimum, so reaching the limit
        // is an error; `Auto` gets here with at most `exact_limit` combinations, well below it,
        // and would fall back to the colony.
        match solve_exact(&walker, Some(params.max_stays))? {
            ExactOutcome::Optimal(solution) => (solution, Decision::Exact),
            ExactOutcome::Exhausted(_) if params.solver == Solver::Exact => {
                return Err(DynamicError::WorkLimit {
                    search: "the exact branch and bound",
                    stays: params.max_stays as f64,
                    limit: params.max_stays,
                });
            }
            ExactOutcome::Exhausted(_) => (solve_aco(rng, &walker, params)?, Decision::Colony),
        }
    } else if params.solver == Solver::Auto && params.exact_budget > 0 {
        match solve_exact(&walker, Some(params.exact_budget.min(params.max_stays)))? {
            ExactOutcome::Optimal(solution) => (solution, Decision::Exact),
            ExactOutcome::Exhausted(incumbent) => {
                let colony = solve_aco(rng, &walker, params)?;
                match incumbent {
                    Some(incumbent) if incumbent.walk.t_full < colony.walk.t_full => {
                        (incumbent, Decision::ExactIncumbent)
                    }
                    _ => (colony, Decision::Colony),
                }
            }
        }
    } else {
        (solve_aco(rng, &walker, params)?, Decision::Colony)
    };
    Ok((solution, decision))
}

/// The sub-path for a given choice of alternatives (one index per leg into the alternatives
/// [`crate::leg_alternatives`] returns with the same `alternatives` parameters): the walk of
/// Algorithm 5 for one ant, without any search. Useful to compare choices or to re-time a plan.
///
/// # Errors
/// As [`plan_sub_path`], plus [`DynamicError::InvalidChoice`] for a choice of the wrong length
/// or with an index out of range, and [`DynamicError::OutOfRange`] when this choice reaches a
/// node out of radio range.
pub fn time_sub_path<H: HullSet + ?Sized>(
    problem: &SubPathProblem,
    hulls: &H,
    alternatives: &AlternativeParams,
    choice: &[usize],
) -> Result<SubPath, DynamicError> {
    time_with_legs(problem, &hulls.shared_hulls(), alternatives, choice, None)
}

/// [`time_sub_path`] for alternatives enumerated with `legs`' parameters, read from `legs`
/// ([`plan_sub_path_with_legs`]). The same sub-path, bit for bit.
///
/// # Errors
/// As [`time_sub_path`].
pub fn time_sub_path_with_legs<H: HullSet + ?Sized>(
    problem: &SubPathProblem,
    hulls: &H,
    legs: &LegCache,
    choice: &[usize],
) -> Result<SubPath, DynamicError> {
    time_with_legs(
        problem,
        &hulls.shared_hulls(),
        legs.params(),
        choice,
        Some(legs),
    )
}

fn time_with_legs(
    problem: &SubPathProblem,
    hulls: &SharedHulls,
    alternatives: &AlternativeParams,
    choice: &[usize],
    cache: Option<&LegCache>,
) -> Result<SubPath, DynamicError> {
    alternatives.validate()?;
    let legs = prepare(problem, hulls, alternatives, cache)?;
    if choice.len() != legs.len() {
        return Err(DynamicError::InvalidChoice {
            leg: choice.len().min(legs.len()),
            index: choice.len(),
            count: legs.len(),
        });
    }
    for (leg, (&index, alternatives)) in choice.iter().zip(&legs).enumerate() {
        if index >= alternatives.len() {
            return Err(DynamicError::InvalidChoice {
                leg,
                index,
                count: alternatives.len(),
            });
        }
    }
    let walker = Walker::new(problem, &legs)?;
    let walk = walker.walk(choice).map_err(|error| match error {
        WalkError::Infeasible(error) | WalkError::Fatal(error) => error,
    })?;
    let solution = Solution {
        choice: choice.to_vec(),
        walk,
    };
    Ok(assemble(problem, &legs, solution, Decision::Given))
}

/// `previous` (a sub-path of `problem`'s sequence) driven again along the same alternatives
/// with `problem.waits` waiting loops.
///
/// # Errors
/// [`DynamicError::OutOfRange`] when the new timing reaches a node out of radio range, and the
/// input errors of [`crate::time_sub_path`].
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{plan_sub_path, retime_sub_path, DynamicParams, EndStop, SensorStop, StartStop, SubPathProblem};
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use datamule_timing::NodeMotion;
/// use datamule_transmission::{RateModel, PAPER_NODE_DATA};
/// use glam::DVec2;
/// let v = 4.0;
/// let circle = |x: f64, rotation| DirectedCircle::new(DVec2::new(x, 0.0), 4.0, rotation);
/// let problem = SubPathProblem::new(
///     v,
///     RateModel::paper(4.0)?,
///     StartStop::new("S", circle(0.0, Rotation::CounterClockwise)?, 0.0),
///     vec![SensorStop { id: "N".into(), motion: NodeMotion::new(circle(40.0, Rotation::Clockwise)?, 0.0, v)?, data_bytes: PAPER_NODE_DATA }],
///     EndStop { id: "E".into(), motion: NodeMotion::new(circle(80.0, Rotation::CounterClockwise)?, 1.0, v)? },
/// );
/// let planned = plan_sub_path(&problem, &[], &DynamicParams::new())?;
/// // One loop on the start circle: everything happens 2π s later (period 2π·4 m / 4 m/s).
/// let later = retime_sub_path(&problem.clone().with_waits(vec![1]), &planned)?;
/// let period = std::f64::consts::TAU;
/// assert!((later.visits[0].arrival_time - planned.visits[0].arrival_time - period).abs() < 1e-9);
/// assert_eq!(later.legs, planned.legs);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn retime_sub_path(
    problem: &SubPathProblem,
    previous: &SubPath,
) -> Result<SubPath, DynamicError> {
    let legs: Vec<Vec<_>> = previous.legs.iter().map(|leg| vec![leg.clone()]).collect();
    if legs.len() != problem.stops.len() + 1 {
        return Err(DynamicError::InvalidChoice {
            leg: legs.len().min(problem.stops.len() + 1),
            index: 0,
            count: problem.stops.len() + 1,
        });
    }
    let choice = vec![0; legs.len()];
    let walker = Walker::new(problem, &legs)?;
    let walk = walker.walk(&choice).map_err(|error| match error {
        WalkError::Infeasible(error) | WalkError::Fatal(error) => error,
    })?;
    let mut sub_path = assemble(problem, &legs, Solution { choice, walk }, Decision::Given);
    sub_path.alternatives_per_leg = previous.alternatives_per_leg.clone();
    sub_path.chosen = previous.chosen.clone();
    sub_path.decided_by = previous.decided_by;
    Ok(sub_path)
}

/// Validates the problem and enumerates the alternatives of every leg.
fn prepare(
    problem: &SubPathProblem,
    hulls: &SharedHulls,
    params: &AlternativeParams,
    cache: Option<&LegCache>,
) -> Result<Vec<Vec<Alternative>>, DynamicError> {
    let cache = cache.filter(|cache| cache.params() == params);
    validate(problem, hulls)?;
    let ids = problem.ids();
    let circles = problem.circles();
    let mut legs = Vec::with_capacity(circles.len() - 1);
    for (leg, pair) in circles.windows(2).enumerate() {
        let alternatives = match cache {
            Some(cache) => cache.alternatives(&pair[0], &pair[1], hulls),
            None => alternatives_between(&pair[0], &pair[1], hulls, params),
        };
        let alternatives = alternatives.map_err(|reason| DynamicError::NoAlternative {
            from: ids[leg].to_owned(),
            to: ids[leg + 1].to_owned(),
            reason,
        })?;
        legs.push(alternatives);
    }
    Ok(legs)
}

/// Checks everything no choice of alternatives can fix.
fn validate(problem: &SubPathProblem, hulls: &SharedHulls) -> Result<(), DynamicError> {
    let speed = problem.speed;
    if !(speed.is_finite() && speed > 0.0) {
        return Err(DynamicError::InvalidSpeed { speed });
    }
    if !problem.start.start_angle.is_finite() {
        return Err(DynamicError::InvalidInput {
            what: "start angle",
            value: problem.start.start_angle,
        });
    }
    let r_min = problem.rates.r_min();
    let ids = problem.ids();
    let circles = problem.circles();
    for (id, circle) in ids.iter().zip(&circles) {
        // The fields are public, so re-validate.
        if let Some(value) = [circle.center.x, circle.center.y]
            .into_iter()
            .find(|value| !value.is_finite())
        {
            return Err(DynamicError::InvalidInput {
                what: "circle centre",
                value,
            });
        }
        if !(circle.radius.is_finite() && circle.radius > 0.0) {
            return Err(DynamicError::InvalidInput {
                what: "circle radius",
                value: circle.radius,
            });
        }
        if circle.radius < r_min * (1.0 - RELATIVE_TOLERANCE) {
            return Err(DynamicError::CircleTooTight {
                node: (*id).to_owned(),
                radius: circle.radius,
                r_min,
            });
        }
    }
    let motions = problem
        .stops
        .iter()
        .map(|stop| (&stop.id, &stop.motion))
        .chain(std::iter::once((&problem.end.id, &problem.end.motion)));
    for (id, motion) in motions {
        if (motion.speed() - speed).abs() > RELATIVE_TOLERANCE * speed {
            return Err(DynamicError::SpeedMismatch {
                node: id.clone(),
                node_speed: motion.speed(),
                speed,
            });
        }
    }
    for stop in &problem.stops {
        if !(stop.data_bytes.is_finite() && stop.data_bytes >= 0.0) {
            return Err(DynamicError::InvalidInput {
                what: "data bytes",
                value: stop.data_bytes,
            });
        }
    }
    check_hulls(hulls)?;
    for (index, hull) in hulls.iter().enumerate() {
        if hull.corner_radius.is_nan() || hull.corner_radius < r_min * (1.0 - RELATIVE_TOLERANCE) {
            return Err(DynamicError::HullTooSharp {
                hull: index,
                corner_radius: hull.corner_radius,
                r_min,
            });
        }
    }
    for (id, circle) in ids.iter().zip(&circles) {
        let loop_arc = Segment::Arc(circle.arc(0.0, TAU));
        if let Some(&hull) = hulls.index().entered_by(&loop_arc).first() {
            return Err(DynamicError::CircleBlocked {
                node: (*id).to_owned(),
                hull,
            });
        }
    }
    Ok(())
}

/// Turns the chosen walk into timed segments and reports.
fn assemble(
    problem: &SubPathProblem,
    legs: &[Vec<Alternative>],
    solution: Solution,
    decided_by: Decision,
) -> SubPath {
    let speed = problem.speed;
    let ids = problem.ids();
    let mut segments = Vec::new();
    let mut time = 0.0;
    let mut push = |segment: Segment, part: PathPart, segments: &mut Vec<TimedSegment>| {
        let length = segment.length();
        if length <= MIN_SEGMENT_LENGTH {
            return;
        }
        let start_time = time;
        time += length / speed;
        segments.push(TimedSegment {
            segment,
            start_time,
            end_time: time,
            part,
        });
    };
    let stays = &solution.walk.stays;
    for (circle, stay) in stays.iter().enumerate() {
        let arc: Arc = stay.visit.arc();
        push(
            Segment::Arc(arc),
            PathPart::OnCircle { circle },
            &mut segments,
        );
        if let Some(&choice) = solution.choice.get(circle) {
            let alternative = &legs[circle][choice];
            for (index, piece) in alternative.segments.iter().enumerate() {
                let part = if alternative.jog.is_some_and(|jog| jog.holds(index)) {
                    PathPart::Jog { leg: circle }
                } else {
                    PathPart::Leg { leg: circle }
                };
                push(*piece, part, &mut segments);
            }
        }
    }
    let report = |index: usize, stay: &Stay| VisitReport {
        id: ids[index].to_owned(),
        arrival_time: stay.visit.arrival_time,
        leave_time: stay.visit.departure_time,
        arrival_angle: stay.visit.arrival_angle,
        departure_angle: stay.visit.departure_angle,
        distance: stay.visit.distance,
        zone: stay.zone,
        rate: stay.rate,
        download_time: stay.visit.download_time,
        loops: stay.visit.loops,
    };
    let last = stays.len() - 1;
    SubPath {
        length: segments.iter().map(|timed| timed.segment.length()).sum(),
        segments,
        start_visit: report(0, &stays[0]),
        visits: (1..last)
            .map(|index| report(index, &stays[index]))
            .collect(),
        end_visit: report(last, &stays[last]),
        t_full: solution.walk.t_full,
        alternatives_per_leg: legs.iter().map(Vec::len).collect(),
        legs: solution
            .choice
            .iter()
            .zip(legs)
            .map(|(&choice, leg)| leg[choice].clone())
            .collect(),
        chosen: solution.choice,
        decided_by,
        waits: solution.walk.waits,
    }
}
