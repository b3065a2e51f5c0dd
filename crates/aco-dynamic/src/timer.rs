//! The route timer: a visiting sequence timed as Algorithms 3-5 time it (start pose, leg
//! alternatives, the phase at each arrival, the zone's rate, loops, the upload), the best
//! alternative per leg chosen by a Viterbi pass; the stays are [`crate::walk`]'s.

use std::collections::BTreeMap;

use datamule_timing::NodeMotion;

use crate::fast_stay::PhaseZones;
use crate::problem::travel_time;
use crate::walk::{arrival_after, start_motion, start_stay};
use crate::{AlternativeParams, TeamProblem, leg_alternatives};

/// Seconds of route cost per second a route's top-priority completion exceeds the cap set by
/// [`RouteTimer::with_priority_cap`]: large enough that a search trades almost any full time
/// for it.
pub const PRIORITY_CAP_PENALTY: f64 = 10.0;

/// The timed cost of one route, as [`RouteTimer::time`] computes it.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteTime {
    /// When the upload completes, seconds.
    pub t_full: f64,
    /// The paper's priority term `D = Σ_i t_i P^F_i / t_full`, `t_i` the arrival at sensor `i`.
    pub priority: f64,
    /// The alternative chosen per leg (index into the leg's alternatives, shortest first).
    pub choice: Vec<usize>,
    /// When each sensor's download completes, in route order, seconds.
    pub completions: Vec<f64>,
    /// When the last top-priority node of the route has been read (0 if it has none), seconds.
    pub top_completion: f64,
}

/// Times visiting sequences the way Algorithms 3-5 do, with a cache of leg alternatives.
///
/// # Algorithm
/// Each leg keeps its `keep` shortest alternatives. A Viterbi pass walks the
/// route: for each alternative of the next leg, the earliest departure over the alternatives of
/// the previous leg (the stay on the circle in between depends on the arrival angle and time,
/// which fix the phase, hence the distance, rate, download and loops); the end stay uploads
/// everything at the rate of its arrival phase. The best final state is traced back.
/// Choices that reach a node out of radio range are dropped. Every stay is timed by the same
/// functions as Algorithm 5's walk, so the time of a choice is the `t_full` that
/// [`crate::time_sub_path`] gives it, bit for bit.
///
/// A timer is `Clone`; [`RouteTimer::fork`] gives one that keeps the leg cache but counts its
/// own stays, and [`RouteTimer::absorb`] takes a fork's legs and stays back, so parallel
/// searches each count a deterministic amount of work.
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{AlternativeParams, EndStop, RouteTimer, SensorStop, SharedHulls, StartStop, TeamProblem, TeamSensor, time_sub_path};
/// use datamule_geometry::{DirectedCircle, Rotation};
/// use datamule_timing::NodeMotion;
/// use datamule_transmission::{RateModel, PAPER_NODE_DATA};
/// use glam::DVec2;
/// let v = 4.0;
/// let circle = |x: f64, y: f64| DirectedCircle::new(DVec2::new(x, y), 5.0, Rotation::Clockwise);
/// let hulls = SharedHulls::new(Vec::new());
/// let sensor = SensorStop { id: "n1".into(), motion: NodeMotion::new(circle(60.0, 0.0)?, 1.0, v)?, data_bytes: PAPER_NODE_DATA };
/// let team = TeamProblem {
///     speed: v,
///     rates: RateModel::paper(4.0)?,
///     hulls: &hulls,
///     starts: vec![StartStop::new("s", circle(0.0, 0.0)?, 0.0)],
///     sensors: vec![TeamSensor { stop: sensor, priority: 1, priority_weight: 1.0 }],
///     ends: vec![EndStop { id: "e".into(), motion: NodeMotion::new(circle(60.0, 40.0)?, 0.0, v)? }],
///     tolerances: Default::default(),
/// };
/// let alternatives = AlternativeParams::paper();
/// let mut timer = RouteTimer::new(&team, alternatives, 2);
/// let timed = timer.time(&[0, 1, 2]).expect("drivable");
/// let walked = time_sub_path(&team.sub_path(&[0, 1, 2]), &hulls, &timer.alternatives(), &timed.choice)?;
/// assert_eq!(timed.t_full, walked.t_full);
/// assert_eq!(timed.top_completion, timed.completions[0]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct RouteTimer<'a> {
    problem: &'a TeamProblem<'a>,
    alternatives: AlternativeParams,
    keep: usize,
    /// Per `from` node, the legs computed so far: `(to, alternatives)` sorted by `to`.
    legs: Vec<Vec<(usize, Vec<LegOption>)>>,
    start_motions: Vec<Option<NodeMotion>>,
    /// Per sensor, then per end (team order), the zone thresholds of its circle.
    sensor_zones: Vec<PhaseZones>,
    end_zones: Vec<PhaseZones>,
    stays: u64,
    top_priority: Option<u32>,
    priority_weight: f64,
    priority_cap: Option<f64>,
    /// Per start node, the last route timed from it and its Viterbi state.
    prefixes: BTreeMap<usize, Prefix>,
}

impl<'a> RouteTimer<'a> {
    /// A timer for `problem`'s routes, enumerating alternatives with `alternatives` and
    /// keeping the `keep` shortest per leg (at least 1).
    pub fn new(problem: &'a TeamProblem<'a>, alternatives: AlternativeParams, keep: usize) -> Self {
        let start_motions = problem
            .starts
            .iter()
            .map(|start| start_motion(start, problem.speed).ok())
            .collect();
        let keep = keep.max(1);
        RouteTimer {
            problem,
            // The shortest `keep` of a leg are the same whether the search stops after `keep`
            // or after more, so enumerate only those.
            alternatives: alternatives.max_alternatives(keep.min(alternatives.max_alternatives)),
            keep,
            legs: vec![Vec::new(); problem.len()],
            start_motions,
            sensor_zones: problem
                .sensors
                .iter()
                .map(|sensor| PhaseZones::new(&problem.rates, &sensor.stop.motion))
                .collect(),
            end_zones: problem
                .ends
                .iter()
                .map(|end| PhaseZones::new(&problem.rates, &end.motion))
                .collect(),
            stays: 0,
            top_priority: problem.top_priority(),
            priority_weight: 0.0,
            priority_cap: None,
            prefixes: BTreeMap::new(),
        }
    }

    /// The alternative parameters the timer enumerates legs with (its `choice` indexes the
    /// alternatives these give).
    pub fn alternatives(&self) -> AlternativeParams {
        self.alternatives
    }

    /// The problem whose routes the timer times.
    pub fn problem(&self) -> &'a TeamProblem<'a> {
        self.problem
    }

    /// How many circle stays the timer has computed so far (its work counter).
    pub fn stays(&self) -> u64 {
        self.stays
    }

    /// A timer with this one's settings and cached legs, its stay counter at zero and no
    /// resumable prefixes: what it times, and the stays it counts for that, do not depend on
    /// what this timer timed before (only on the routes given to it).
    pub fn fork(&self) -> Self {
        RouteTimer {
            stays: 0,
            prefixes: BTreeMap::new(),
            ..self.clone()
        }
    }

    /// Takes `fork`'s cached legs (those this timer lacks) and adds its stays to this one's.
    pub fn absorb(&mut self, fork: RouteTimer<'a>) {
        self.stays += fork.stays;
        for (from, targets) in fork.legs.into_iter().enumerate() {
            for (to, options) in targets {
                if let Err(at) = self.legs[from].binary_search_by_key(&to, |(target, _)| *target) {
                    self.legs[from].insert(at, (to, options));
                }
            }
        }
    }

    /// The length of the shortest alternative from node `from` to node `to` (team
    /// indexing), computing and caching the leg; `None` when the leg cannot be driven.
    pub fn leg_length(&mut self, from: usize, to: usize) -> Option<f64> {
        self.ensure_leg(from, to);
        leg_options(&self.legs, from, to)
            .first()
            .map(|option| option.length)
    }

    /// The route's cost `t_full + D / v + w · t_top`, plus [`PRIORITY_CAP_PENALTY`] per
    /// second `t_top` exceeds the cap if one is set, seconds (`f64::INFINITY` if it cannot be
    /// driven).
    pub fn cost(&mut self, route: &[usize]) -> f64 {
        let speed = self.problem.speed;
        let weight = self.priority_weight;
        let cap = self.priority_cap;
        self.timed(route, false).map_or(f64::INFINITY, |t| {
            let late = cap.map_or(0.0, |cap| (t.top_completion - cap).max(0.0));
            t.t_full + t.priority / speed + weight * t.top_completion + PRIORITY_CAP_PENALTY * late
        })
    }

    /// Sets the cap on the route's top-priority completion in [`RouteTimer::cost`] (default
    /// none).
    pub fn with_priority_cap(mut self, cap: Option<f64>) -> Self {
        self.priority_cap = cap.filter(|cap| cap.is_finite());
        self
    }

    /// Sets the weight `w` of the top-priority completion in [`RouteTimer::cost`] (default 0).
    pub fn with_priority_weight(mut self, weight: f64) -> Self {
        self.priority_weight = if weight.is_finite() {
            weight.max(0.0)
        } else {
            0.0
        };
        self
    }

    /// Times `route` (`[start, sensors..., end]` in the team indexing); `None`
    /// when a leg cannot be driven or every choice reaches a node out of range.
    pub fn time(&mut self, route: &[usize]) -> Option<RouteTime> {
        self.timed(route, true)
    }

    /// [`RouteTimer::time`]; without `every_completion` only the top-priority reads are timed
    /// (all [`RouteTimer::cost`] needs) and [`RouteTime::completions`] is left empty.
    fn timed(&mut self, route: &[usize], every_completion: bool) -> Option<RouteTime> {
        if route.len() < 2 {
            return None;
        }
        let problem = self.problem;
        let speed = problem.speed;
        let estimate = problem.tolerances.buffer_estimate();
        let legs = route.len() - 1;
        for pair in route.windows(2) {
            self.ensure_leg(pair[0], pair[1]);
        }
        let keep = self.keep;
        let table = &self.legs;
        let leg = |index: usize| leg_options(table, route[index], route[index + 1]);
        let mut stays = 0u64;
        let start_motion = self.start_motions.get(route[0]).copied().flatten()?;
        let start = &problem.starts[route[0]];
        // The Viterbi state of leg m depends only on route[..m + 2]: resume after the prefix
        // this start's previous route shares with this one.
        let mut prefix = self.prefixes.remove(&route[0]).unwrap_or_default();
        let common = prefix
            .route
            .iter()
            .zip(route)
            .take_while(|(a, b)| a == b)
            .count();
        let reused = common.saturating_sub(1).min(legs);
        prefix.arrival.truncate(reused * keep);
        prefix.back.truncate(reused * keep);
        prefix.route.clear();
        // arrival[m * keep + a]: arrival time at circle m + 1 through alternative a of leg m
        // (infinite for alternatives the leg lacks); back: the best alternative of leg m - 1.
        let Prefix {
            mut arrival,
            mut back,
            ..
        } = prefix;
        if arrival.is_empty() {
            for a in 0..keep {
                let time = leg(0).get(a).map_or(f64::INFINITY, |option| {
                    start_stay(
                        &problem.rates,
                        problem.tolerances.start,
                        &start_motion,
                        start,
                        option.depart_angle,
                        0,
                    )
                    .map_or(f64::INFINITY, |stay| {
                        arrival_after(&stay, option.length, speed, estimate)
                    })
                });
                arrival.push(time);
                back.push(0);
            }
        }
        for m in arrival.len() / keep..legs {
            let index = problem.sensor(route[m])?;
            let (sensor, zones) = (&problem.sensors[index].stop, &self.sensor_zones[index]);
            let (previous, current) = (leg(m - 1), leg(m));
            for a in 0..keep {
                let mut best = (f64::INFINITY, 0);
                if let Some(option) = current.get(a) {
                    for (b, incoming) in previous.iter().enumerate() {
                        let time = arrival[(m - 1) * keep + b];
                        if !time.is_finite() {
                            continue;
                        }
                        stays += 1;
                        let Ok(departure) = zones.sensor_departure(
                            &problem.rates,
                            problem.tolerances.visit,
                            sensor.data_bytes,
                            incoming.arrive_angle,
                            time,
                            option.depart_angle,
                        ) else {
                            continue;
                        };
                        // As `arrival_after`.
                        let next = departure
                            + travel_time(estimate, false, departure - time, option.length, speed);
                        if next < best.0 {
                            best = (next, b);
                        }
                    }
                }
                arrival.push(best.0);
                back.push(best.1);
            }
        }
        let end_zones = &self.end_zones[problem.end(route[legs])?];
        // As `SubPathProblem::total_data`: the start node's data, then the sensors'.
        let total = route[1..legs]
            .iter()
            .filter_map(|&node| problem.sensor(node))
            .fold(start.upload_bytes(), |total, index| {
                total + problem.sensors[index].stop.data_bytes
            });
        let mut best = (f64::INFINITY, 0);
        for (a, incoming) in leg(legs - 1).iter().enumerate() {
            let time = arrival[(legs - 1) * keep + a];
            if !time.is_finite() {
                continue;
            }
            let Ok(departure) = end_zones.end_departure(
                &problem.rates,
                problem.tolerances.visit,
                total,
                incoming.arrive_angle,
                time,
            ) else {
                continue;
            };
            if departure < best.0 {
                best = (departure, a);
            }
        }
        self.stays += stays + legs as u64;
        if !best.0.is_finite() {
            return None;
        }
        let mut choice = vec![0; legs];
        choice[legs - 1] = best.1;
        for m in (1..legs).rev() {
            choice[m - 1] = back[m * keep + choice[m]];
        }
        // Arrivals and completions along the chosen chain.
        let mut weighted = 0.0;
        let mut top_completion: f64 = 0.0;
        let mut completions = Vec::with_capacity(if every_completion { legs - 1 } else { 0 });
        for m in 1..legs {
            let index = problem.sensor(route[m])?;
            let sensor = &problem.sensors[index];
            let time = arrival[(m - 1) * keep + choice[m - 1]];
            weighted += time * sensor.priority_weight;
            let top = Some(sensor.priority) == self.top_priority;
            if !(every_completion || top) {
                continue;
            }
            let angle = leg(m - 1)[choice[m - 1]].arrive_angle;
            let (_, _, download) = self.sensor_zones[index]
                .contact(&problem.rates, sensor.stop.data_bytes, angle, time)
                .ok()?;
            let completion = time + download;
            if top {
                top_completion = top_completion.max(completion);
            }
            if every_completion {
                completions.push(completion);
            }
        }
        let t_full = best.0;
        let prefix = Prefix {
            route: route.to_vec(),
            arrival,
            back,
        };
        self.prefixes.insert(route[0], prefix);
        Some(RouteTime {
            t_full,
            priority: if t_full > 0.0 { weighted / t_full } else { 0.0 },
            top_completion,
            choice,
            completions,
        })
    }

    fn ensure_leg(&mut self, from: usize, to: usize) {
        let Err(at) = self.legs[from].binary_search_by_key(&to, |(target, _)| *target) else {
            return;
        };
        let options = leg_alternatives(
            self.problem.circle(from),
            self.problem.circle(to),
            self.problem.hulls,
            &self.alternatives,
        )
        .map(|alternatives| {
            // An alternative more than one loop of the target circle longer than the shortest
            // only shifts the phase by more than a period: never worth it.
            let limit = alternatives.first().map_or(0.0, |alt| alt.length)
                + self.problem.circle(to).circumference();
            alternatives
                .iter()
                .take(self.keep)
                .filter(|alt| alt.length <= limit)
                .map(|alt| LegOption {
                    length: alt.length,
                    depart_angle: alt.depart_angle,
                    arrive_angle: alt.arrive_angle,
                })
                .collect()
        })
        .unwrap_or_default();
        self.legs[from].insert(at, (to, options));
    }
}

/// A timed route's Viterbi state, `keep` entries per leg: `arrival[m * keep + a]`, the arrival
/// at circle `m + 1` through alternative `a` of leg `m`, and `back[m * keep + a]`, the best
/// alternative of leg `m - 1` before it.
#[derive(Debug, Clone, Default)]
struct Prefix {
    route: Vec<usize>,
    arrival: Vec<f64>,
    back: Vec<usize>,
}

/// The cached alternatives of the leg `from → to` in a [`RouteTimer`]'s table (empty if not
/// computed or undrivable).
fn leg_options(table: &[Vec<(usize, Vec<LegOption>)>], from: usize, to: usize) -> &[LegOption] {
    let targets = &table[from];
    targets
        .binary_search_by_key(&to, |(target, _)| *target)
        .map_or(&[], |at| targets[at].1.as_slice())
}

/// One alternative of a leg, as the timer needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LegOption {
    length: f64,
    depart_angle: f64,
    arrive_angle: f64,
}
