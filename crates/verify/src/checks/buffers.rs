//! Time buffers (issue 29, docs/model.md "Time buffers"), re-derived from the plan file: the
//! plan's `timing` block states the scenario's tolerances; every travel into a sensor visit or
//! the upload carries a buffer that covers what can build up since the last arrival and that its
//! S-jog can give (shortened to nothing) and take (grown in place); every stay with data is long
//! enough at the worst phase a robot within the tolerances can meet.
//!
//! Notation as in the doc: stays `c = 0` (start), `1..n` (sensors), `n + 1` (upload), planned
//! arrivals `A_c` (`A_0 = 0`) and departures `L_c`, leg `c` the travel from stay `c − 1` into
//! stay `c`; `D`, `E`, `ρ` the start delay, speed and residual tolerances.

use std::f64::consts::{FRAC_PI_2, PI};

use datamule_format::{PlanFile, SegmentRole, TimeBuffer, TimingTolerances, VisitRecord};
use glam::DVec2;

use crate::angle::angle_difference;
use crate::checks::AgentOutcome;
use crate::checks::contact::runs_on_orbit;
use crate::checks::team::TimingSlack;
use crate::checks::team::excursion;
use crate::distance::distance_segment_polygon;
use crate::model::{NodeModel, ScenarioModel, Staircase, TimedSegment, TimingModel};
use crate::path::{Arc, Line, Segment};
use crate::tolerance::{HEADING_TOLERANCE, Scale, heading_slack, rounding_slack};
use crate::violation::Violation;

/// The largest first turn of a jog, radians (`0.9 π`, as the planner's geometry).
pub const MAX_JOG_TURN: f64 = 0.9 * PI;

/// Relative tolerance on the three turns of a jog (`θ`, `2θ`, `θ`).
const JOG_TURN_TOLERANCE: f64 = 1e-6;

/// [`Violation::TimingClaimMismatch`] unless the plan's `timing` block states exactly the
/// scenario's tolerances (both absent is fine).
pub fn check_timing_claim(
    scenario: Option<TimingModel>,
    claim: Option<&TimingTolerances>,
    violations: &mut Vec<Violation>,
) {
    let describe = |start_delay: f64, speed: f64, residual: f64| {
        format!(
            "(start_delay_tolerance {start_delay}, speed_tolerance {speed}, residual {residual})"
        )
    };
    let same = |a: f64, b: f64| a == b || (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    let mismatch = match (scenario, claim) {
        (None, None) => None,
        (Some(expected), Some(claim))
            if same(claim.start_delay_tolerance, expected.start_delay)
                && same(claim.speed_tolerance, expected.speed)
                && same(claim.residual, expected.residual) =>
        {
            None
        }
        (expected, claim) => Some((
            claim.map_or("absent".to_string(), |c| {
                describe(c.start_delay_tolerance, c.speed_tolerance, c.residual)
            }),
            expected.map_or("none".to_string(), |e| {
                describe(e.start_delay, e.speed, e.residual)
            }),
        )),
    };
    if let Some((reported, expected)) = mismatch {
        violations.push(Violation::TimingClaimMismatch { reported, expected });
    }
}

/// One S-jog of a leg: three arcs of role `jog`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jog {
    /// Index of its first arc.
    pub first: usize,
    /// The arcs' radius, metres.
    pub radius: f64,
    /// The first turn `θ`, radians.
    pub turn: f64,
    /// The first arc's turn sense, `±1`.
    pub side: f64,
    /// The first arc's start point (on the base line).
    pub start: DVec2,
    /// The base line's heading, radians.
    pub heading: f64,
}

impl Jog {
    /// The extra length `4 r (θ − sin θ)`, metres.
    pub fn extra(&self) -> f64 {
        jog_extra(self.radius, self.turn)
    }

    /// The unit vector along the base line.
    pub fn along(&self) -> DVec2 {
        DVec2::from_angle(self.heading)
    }

    /// The midpoint of the footprint: `start + 2 r sin θ` along the base line.
    pub fn centre(&self) -> DVec2 {
        self.start + self.along() * (0.5 * jog_footprint(self.radius, self.turn))
    }
}

/// `4 r (θ − sin θ)`: what a jog of first turn `θ` adds to its line.
pub fn jog_extra(radius: f64, turn: f64) -> f64 {
    4.0 * radius * (turn - turn.sin())
}

/// `4 r sin θ`: the length of line a jog of first turn `θ` replaces.
pub fn jog_footprint(radius: f64, turn: f64) -> f64 {
    4.0 * radius * turn.sin()
}

/// The first turn `θ ≤` [`MAX_JOG_TURN`] with `4 r (θ − sin θ) = extra` (bisection), `None`
/// when `extra` needs more.
pub fn jog_turn(radius: f64, extra: f64) -> Option<f64> {
    if !(extra.is_finite() && radius > 0.0 && radius.is_finite()) {
        return None;
    }
    if extra <= 0.0 {
        return Some(0.0);
    }
    if extra > jog_extra(radius, MAX_JOG_TURN) {
        return None;
    }
    let (mut low, mut high) = (0.0, MAX_JOG_TURN);
    for _ in 0..100 {
        let middle = 0.5 * (low + high);
        if jog_extra(radius, middle) < extra {
            low = middle;
        } else {
            high = middle;
        }
    }
    Some(high)
}

/// The three arcs of the jog of first turn `turn` and sense `side` starting at `start` heading
/// `heading`.
pub fn jog_arcs(start: DVec2, heading: f64, radius: f64, turn: f64, side: f64) -> [Arc; 3] {
    let mut position = start;
    let mut direction = heading;
    let sweeps = [side * turn, -side * 2.0 * turn, side * turn];
    sweeps.map(|sweep| {
        let sense = if sweep < 0.0 { -1.0 } else { 1.0 };
        let arc = Arc {
            center: position + radius * DVec2::from_angle(direction + sense * FRAC_PI_2),
            radius,
            start_angle: direction - sense * FRAC_PI_2,
            sweep,
        };
        let end = Segment::Arc(arc).end_pose();
        position = end.position;
        direction = end.heading;
        arc
    })
}

/// The jogs among `segments[range]`; groups of role-`jog` arcs that are not an S-jog are
/// reported as [`Violation::JogMalformed`] and left out.
fn jogs_in(
    agent: usize,
    segments: &[TimedSegment],
    roles: &[SegmentRole],
    range: std::ops::Range<usize>,
    scale: Scale,
    violations: &mut Vec<Violation>,
) -> Vec<Jog> {
    let mut jogs = Vec::new();
    let mut index = range.start;
    while index < range.end {
        if roles.get(index) != Some(&SegmentRole::Jog) {
            index += 1;
            continue;
        }
        let group_end = (index..range.end)
            .take_while(|&i| roles.get(i) == Some(&SegmentRole::Jog))
            .last()
            .map_or(index + 1, |last| last + 1);
        let arcs: Vec<Option<Arc>> = (index..group_end.min(index + 3))
            .map(|i| match segments[i].segment {
                Segment::Arc(arc) => Some(arc),
                Segment::Line(_) => None,
            })
            .collect();
        match jog_shape(&arcs, scale) {
            Ok(jog) => {
                jogs.push(Jog {
                    first: index,
                    ..jog
                });
                index += 3;
            }
            Err(reason) => {
                violations.push(Violation::JogMalformed {
                    agent,
                    segment: index,
                    reason,
                });
                index = group_end;
            }
        }
    }
    jogs
}

/// The S-jog the arcs form (its `first` left 0), or why they form none.
fn jog_shape(arcs: &[Option<Arc>], scale: Scale) -> Result<Jog, String> {
    let [Some(a), Some(b), Some(c)] = arcs else {
        return Err("a jog is three arcs of role jog".into());
    };
    let radius = a.radius;
    let length_tolerance = scale.position();
    if (b.radius - radius).abs() > length_tolerance || (c.radius - radius).abs() > length_tolerance
    {
        return Err(format!(
            "radii {}, {}, {} differ",
            a.radius, b.radius, c.radius
        ));
    }
    let turn = a.sweep.abs();
    let slack = HEADING_TOLERANCE
        + JOG_TURN_TOLERANCE * turn
        + heading_slack(&Segment::Arc(*a))
        + heading_slack(&Segment::Arc(*b))
        + heading_slack(&Segment::Arc(*c));
    let senses_alternate = a.sweep.signum() == c.sweep.signum()
        && b.sweep.signum() == -a.sweep.signum()
        && a.sweep != 0.0;
    if !senses_alternate
        || (b.sweep.abs() - 2.0 * turn).abs() > 2.0 * slack
        || (c.sweep.abs() - turn).abs() > slack
        || turn > PI + slack
    {
        return Err(format!(
            "turns {:.6}, {:.6}, {:.6} rad are not θ, −2θ, θ with 0 < θ ≤ π",
            a.sweep, b.sweep, c.sweep
        ));
    }
    let start = Segment::Arc(*a).start_pose();
    Ok(Jog {
        first: 0,
        radius,
        turn,
        side: a.turn_sign(),
        start: start.position,
        heading: start.heading,
    })
}

/// How far the straight pieces next to the jog run along its base line from its ends: before
/// its first arc (walking back) and after its last (walking on), metres. Zero-length pieces are
/// passed over; the walk stops at the first piece that is not a line on the base line heading
/// the same way.
fn line_room(segments: &[TimedSegment], jog: &Jog, scale: Scale) -> (f64, f64) {
    let along = jog.along();
    let on_base = |line: &Line, slack: f64| {
        let off = |p: DVec2| (p - jog.start).perp_dot(along).abs();
        let reach = (line.from - jog.start)
            .length()
            .max((line.to - jog.start).length());
        let tolerance = scale.position() + slack + HEADING_TOLERANCE * reach;
        off(line.from) <= tolerance
            && off(line.to) <= tolerance
            && (line.to - line.from).dot(along) >= 0.0
    };
    let walk = |indices: &mut dyn Iterator<Item = usize>| {
        let mut room = 0.0;
        for i in indices {
            let timed = &segments[i];
            match timed.segment {
                Segment::Line(line) if line.length() == 0.0 => {}
                Segment::Line(line) if on_base(&line, rounding_slack(&timed.segment)) => {
                    room += line.length();
                }
                _ => break,
            }
        }
        room
    };
    let before = walk(&mut (0..jog.first).rev());
    let after = walk(&mut (jog.first + 3..segments.len()));
    (before, after)
}

/// Why `pieces` cannot be driven: the first safety hull one enters (deeper than the hull
/// tolerance) or the field it leaves.
fn blocked(pieces: &[Segment], scenario: &ScenarioModel) -> Option<String> {
    let scale = scenario.scale();
    for piece in pieces {
        for hull in &scenario.hulls {
            let depth = hull.inflation - distance_segment_polygon(piece, &hull.core);
            if depth > scale.hull() {
                return Some(format!(
                    "enters the safety hull of obstacle {} by {depth:.6} m",
                    hull.obstacle + 1
                ));
            }
        }
        if let Some(field) = scenario.field {
            let outside = excursion(piece, field);
            if outside > scale.distance() {
                return Some(format!("leaves the field by {outside:.6} m"));
            }
        }
    }
    None
}

/// Why the jog cannot take `grow` metres more in place (same base line, centre and side), or
/// `None` when it can: the turn it needs, the line it needs on each side of its centre, the
/// hulls and the field.
pub fn grown_jog_problem(
    segments: &[TimedSegment],
    jog: &Jog,
    grow: f64,
    scenario: &ScenarioModel,
) -> Option<String> {
    let scale = scenario.scale();
    let extra = jog.extra() + grow;
    let Some(turn) = jog_turn(jog.radius, extra) else {
        return Some(format!(
            "grown by {grow:.6} m to {extra:.6} m it needs a first turn beyond 0.9π"
        ));
    };
    let half_now = 0.5 * jog_footprint(jog.radius, jog.turn);
    let half = 0.5 * jog_footprint(jog.radius, turn);
    let (before, after) = line_room(segments, jog, scale);
    let tolerance = scale.position();
    if half > half_now + before + tolerance || half > half_now + after + tolerance {
        return Some(format!(
            "grown by {grow:.6} m it needs {half:.6} m of line on each side of its centre, \
             the line gives {:.6} m before and {:.6} m after",
            half_now + before,
            half_now + after
        ));
    }
    let along = jog.along();
    let centre = jog.centre();
    let enter = centre - along * half;
    let mut pieces: Vec<Segment> = jog_arcs(enter, jog.heading, jog.radius, turn, jog.side)
        .into_iter()
        .map(Segment::Arc)
        .collect();
    // A grown jog with a shorter footprint (a first turn past π/2) leaves some base line.
    if half < half_now {
        pieces.push(Segment::Line(Line {
            from: jog.start,
            to: enter,
        }));
        pieces.push(Segment::Line(Line {
            from: centre + along * half,
            to: centre + along * half_now,
        }));
    }
    blocked(&pieces, scenario).map(|why| format!("grown by {grow:.6} m it {why}"))
}

/// Why the jog cannot be shortened to nothing: its footprint line enters a hull or leaves
/// the field.
fn shortened_jog_problem(jog: &Jog, scenario: &ScenarioModel) -> Option<String> {
    let line = Line {
        from: jog.start,
        to: jog.start + jog.along() * jog_footprint(jog.radius, jog.turn),
    };
    blocked(&[Segment::Line(line)], scenario).map(|why| format!("shortened, its footprint {why}"))
}

/// The worst-case transfer time `t*` of the stay rule for `data` bytes at planned phase
/// `phase` (robot minus node angle) on a circle of radius `radius`, joined within `joined`
/// seconds and drifting by `E ω` rad/s: `Ok(t*)`, or `Err(distance)` when a phase the
/// window reaches puts the node beyond the last zone.
///
/// ```
/// use datamule_verify::checks::buffers::worst_transfer;
/// use datamule_verify::model::Staircase;
/// let rates = Staircase { base_rate: 250_000.0, r_min: 4.0, zones: 7 };
/// // At the node (zone 1) and a window that stays in zone 1: 1 MB in 4 s.
/// assert_eq!(worst_transfer(&rates, 1e6, 0.0, 4.0, 1.0, 0.1, 0.01), Ok(4.0));
/// // Just inside zone 2 the window crosses into zone 3: 1 MB at 125 kB/s.
/// let phase = 2.0 * (5.9_f64 / 8.0).asin();
/// assert_eq!(worst_transfer(&rates, 1e6, phase, 4.0, 1.0, 0.1, 0.01), Ok(8.0));
/// ```
pub fn worst_transfer(
    rates: &Staircase,
    data: f64,
    phase: f64,
    radius: f64,
    omega: f64,
    joined: f64,
    drift: f64,
) -> Result<f64, f64> {
    if data <= 0.0 {
        return Ok(0.0);
    }
    let phase = angle_difference(phase, 0.0).abs();
    let chord = |angle: f64| 2.0 * radius * (0.5 * angle.min(PI)).sin();
    let time_at = |angle: f64| {
        let distance = chord(angle);
        let rate = rates.rate_with_slack(distance);
        if rate > 0.0 {
            Ok(data / rate)
        } else {
            Err(distance)
        }
    };
    let mut t = time_at(phase)?;
    // The rate falls a zone at a time: at most one step per zone.
    for _ in 0..=usize::from(rates.zones) + 1 {
        let next = time_at(phase + omega * (joined + drift * t))?;
        if next <= t {
            break;
        }
        t = next;
    }
    Ok(t)
}

/// One leg as the buffer rule sees it.
pub(crate) struct Leg<'a> {
    /// The node the leg leads to.
    pub(crate) node: &'a NodeModel,
    /// The visit record at its end (the buffer is on it).
    pub(crate) record: &'a VisitRecord,
    /// The index of that visit among the agent's claims, `None` for the upload.
    pub(crate) claim: Option<usize>,
    /// `A_{c−1}`, the previous stay's planned arrival (0 for the start).
    pub(crate) previous_arrival: f64,
    /// `L_{c−1}`, when the previous stay ends.
    pub(crate) previous_leave: f64,
    /// `A_c`.
    pub(crate) arrival: f64,
    /// `L_c`, when the stay it leads to ends (the upload's: the path's end).
    pub(crate) leave: f64,
    /// Whether this is leg 1 (the start delay adds to it).
    pub(crate) first: bool,
}

/// The buffer ledger, the stay rule and the separation rule for every agent (call only when
/// the scenario sets tolerances): [`Violation::BufferWithoutJog`],
/// [`Violation::BufferExceedsJog`], [`Violation::JogNotRealizable`], [`Violation::JogMalformed`],
/// [`Violation::StayNotRobust`], [`Violation::StayOutOfRange`],
/// [`Violation::RobotsTooCloseForTolerances`].
pub fn check_time_buffers(
    scenario: &ScenarioModel,
    plan_model: &crate::model::PlanModel,
    plan: &PlanFile,
    outcomes: &[AgentOutcome],
    timing: &TimingModel,
    violations: &mut Vec<Violation>,
) {
    let mut slacks = Vec::with_capacity(plan_model.agents.len());
    for (agent, ((agent_model, agent_file), outcome)) in plan_model
        .agents
        .iter()
        .zip(&plan.agents)
        .zip(outcomes)
        .enumerate()
    {
        let segments = &agent_model.segments;
        if segments.is_empty() || outcome == &AgentOutcome::default() {
            // Empty or malformed: already reported, nothing to re-derive.
            slacks.push(TimingSlack::default());
            continue;
        }
        let roles: Vec<SegmentRole> = agent_file.segments.iter().map(|s| s.role()).collect();
        let start_leave = outcome.start.map_or(0.0, |start| start.leave);
        let mut legs = Vec::new();
        let (mut previous_arrival, mut previous_leave) = (0.0, start_leave);
        for (claim_index, claim) in agent_model.visits.iter().enumerate() {
            let (Some(node), Some(record)) = (
                scenario.nodes.get(claim.node),
                agent_file.visits.get(claim.record),
            ) else {
                continue;
            };
            legs.push(Leg {
                node,
                record,
                claim: Some(claim_index),
                previous_arrival,
                previous_leave,
                arrival: record.arrival,
                leave: record.leave,
                first: legs.is_empty(),
            });
            previous_arrival = record.arrival;
            previous_leave = record.leave;
        }
        let end = segments.last().map_or(agent_model.t_full, |s| s.end_time);
        if let Some(upload) = &outcome.upload {
            legs.push(Leg {
                node: &scenario.nodes[upload.node],
                record: &agent_file.end_visit,
                claim: None,
                previous_arrival,
                previous_leave,
                arrival: agent_file.end_visit.arrival,
                leave: end,
                first: legs.is_empty(),
            });
        }
        let mut carry = LegLedger::default();
        let mut ledgers = Vec::with_capacity(legs.len());
        for leg in &legs {
            carry = check_leg(
                agent, leg, carry, segments, &roles, scenario, timing, violations,
            );
            ledgers.push(carry);
        }
        check_robust_stays(
            agent,
            agent_model,
            outcome,
            &legs,
            &ledgers,
            scenario,
            timing,
            violations,
        );
        let start = outcome
            .start
            .map(|start| (start.leave, &scenario.nodes[start.node].orbit));
        slacks.push(TimingSlack::of(timing, start, &legs, &ledgers));
    }
    let reach = scenario.speed * timing.fastest();
    crate::checks::team::check_robust_separation(scenario, plan_model, &slacks, reach, violations);
}

/// What the buffer of a leg leaves (docs/model.md, Time buffers): how late and how early a
/// robot within the tolerances can be before the leg's correction (`in`) and after it (`out`,
/// beyond the residual), seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LegLedger {
    /// `in_late_c`.
    pub in_late: f64,
    /// `in_early_c`.
    pub in_early: f64,
    /// `out_late_c`.
    pub out_late: f64,
    /// `out_early_c`.
    pub out_early: f64,
}

impl LegLedger {
    /// `max(in_late, in_early)`: the offset bound as the leg starts.
    pub fn before(&self) -> f64 {
        self.in_late.max(self.in_early)
    }

    /// `max(out_late, out_early)`: the arrival slack of the circle the leg enters.
    pub fn after(&self) -> f64 {
        self.out_late.max(self.out_early)
    }
}

/// One leg's ledger, from what the leg before it left (`carry`), and its buffer's
/// realizability.
#[allow(clippy::too_many_arguments)]
fn check_leg(
    agent: usize,
    leg: &Leg<'_>,
    carry: LegLedger,
    segments: &[TimedSegment],
    roles: &[SegmentRole],
    scenario: &ScenarioModel,
    timing: &TimingModel,
    violations: &mut Vec<Violation>,
) -> LegLedger {
    let scale = scenario.scale();
    let node = leg.node.id.clone();
    let span = leg.arrival - leg.previous_arrival;
    let delay = if leg.first { timing.start_delay } else { 0.0 };
    let in_late = carry.out_late + delay + span * timing.late_rate();
    let in_early = carry.out_early + span * timing.early_rate();
    let tolerance = scale.time(leg.arrival);
    let buffer = leg.record.buffer.unwrap_or(TimeBuffer {
        late: 0.0,
        early: 0.0,
    });
    let ledger = LegLedger {
        in_late,
        in_early,
        out_late: (in_late - buffer.late.max(0.0)).max(0.0),
        out_early: (in_early - buffer.early.max(0.0)).max(0.0),
    };
    // The leg: the segments after the previous stay and before this one.
    let lo = segments.partition_point(|s| s.start_time < leg.previous_leave - tolerance);
    let hi = segments.partition_point(|s| s.end_time <= leg.arrival + tolerance);
    let jogs = jogs_in(agent, segments, roles, lo..hi.max(lo), scale, violations);
    let fastest = scenario.speed * timing.fastest();
    if jogs.is_empty() {
        if buffer.late > tolerance || buffer.early > tolerance {
            violations.push(Violation::BufferWithoutJog {
                agent,
                node,
                late: buffer.late.max(buffer.early),
            });
        }
        return ledger;
    }
    let extra: f64 = jogs.iter().map(Jog::extra).sum();
    let take_out = buffer.late.max(0.0) * fastest;
    if take_out > extra + scale.position() + fastest * tolerance {
        violations.push(Violation::BufferExceedsJog {
            agent,
            node: node.clone(),
            late: buffer.late,
            needed: take_out,
            extra,
        });
    }
    if buffer.late > tolerance {
        for jog in &jogs {
            if let Some(reason) = shortened_jog_problem(jog, scenario) {
                violations.push(Violation::JogNotRealizable {
                    agent,
                    segment: jog.first,
                    node: node.clone(),
                    reason,
                });
            }
        }
    }
    if buffer.early > tolerance {
        let grow = buffer.early * fastest;
        // Any one of the leg's jogs may take the whole growth; the first one's problem is
        // reported when none can.
        let mut first_problem = None;
        for jog in &jogs {
            match grown_jog_problem(segments, jog, grow, scenario) {
                None => return ledger,
                Some(reason) => {
                    first_problem.get_or_insert((jog.first, reason));
                }
            }
        }
        if let Some((segment, reason)) = first_problem {
            violations.push(Violation::JogNotRealizable {
                agent,
                segment,
                node,
                reason,
            });
        }
    }
    ledger
}

/// The stay rule: every stay with data lasts `(1 + E) t*` (start and sensors) or
/// `a + t*` from its arrival (the upload), `a` its arrival tolerance (`ρ` plus what the leg
/// into it leaves, `D` for the start stay).
#[allow(clippy::too_many_arguments)]
fn check_robust_stays(
    agent: usize,
    agent_model: &crate::model::AgentPlanModel,
    outcome: &AgentOutcome,
    legs: &[Leg<'_>],
    ledgers: &[LegLedger],
    scenario: &ScenarioModel,
    timing: &TimingModel,
    violations: &mut Vec<Violation>,
) {
    let segments = &agent_model.segments;
    let joined = |claim: Option<usize>| {
        let after = legs
            .iter()
            .zip(ledgers)
            .find(|(leg, _)| leg.claim == claim)
            .map_or(0.0, |(_, ledger)| ledger.after());
        timing.residual + after
    };
    let mut collected = 0.0;
    if let Some(start) = &outcome.start {
        let node = &scenario.nodes[start.node];
        collected += node.data;
        let robot = scenario
            .start_angles
            .get(agent)
            .copied()
            .unwrap_or(node.orbit.initial_angle);
        let phase = robot - node.orbit.angle_at(0.0);
        let stay = start.leave;
        robust_stay(
            agent,
            node,
            phase,
            timing.start_delay,
            stay,
            0.0,
            true,
            scenario,
            timing,
            violations,
        );
    }
    for visit in &outcome.visits {
        let node = &scenario.nodes[visit.node];
        collected += node.data;
        if node.data <= 0.0 {
            continue;
        }
        let Some(phase) = arrival_phase(segments, node, visit.arrival) else {
            continue;
        };
        robust_stay(
            agent,
            node,
            phase,
            joined(Some(visit.claim)),
            visit.leave - visit.arrival,
            visit.arrival,
            true,
            scenario,
            timing,
            violations,
        );
    }
    if let Some(upload) = &outcome.upload {
        let node = &scenario.nodes[upload.node];
        let end = segments.last().map_or(upload.leave, |s| s.end_time);
        if collected > 0.0
            && let Some(phase) = arrival_phase(segments, node, upload.arrival)
        {
            let needed = NodeModel {
                data: collected,
                ..node.clone()
            };
            robust_stay(
                agent,
                &needed,
                phase,
                joined(None),
                end - upload.arrival,
                upload.arrival,
                false,
                scenario,
                timing,
                violations,
            );
        }
    }
}

/// The planned robot-minus-node phase at the start of the stay on `node`'s circle that begins
/// at `arrival` (the first segment of the run on the orbit that starts then).
fn arrival_phase(segments: &[TimedSegment], node: &NodeModel, arrival: f64) -> Option<f64> {
    let orbit = &node.orbit;
    let (first, _) = runs_on_orbit(segments, orbit).into_iter().min_by(|a, b| {
        let gap = |run: &(usize, usize)| (segments[run.0].start_time - arrival).abs();
        gap(a).total_cmp(&gap(b))
    })?;
    let robot = segments[first].segment.start_pose().position - orbit.center;
    Some(robot.y.atan2(robot.x) - orbit.angle_at(arrival))
}

/// One stay against the stay rule.
#[allow(clippy::too_many_arguments)]
fn robust_stay(
    agent: usize,
    node: &NodeModel,
    phase: f64,
    joined: f64,
    stay: f64,
    arrival: f64,
    leaves: bool,
    scenario: &ScenarioModel,
    timing: &TimingModel,
    violations: &mut Vec<Violation>,
) {
    if node.data <= 0.0 {
        return;
    }
    let orbit = &node.orbit;
    let omega = orbit.speed / orbit.radius;
    match worst_transfer(
        &scenario.rates,
        node.data,
        phase,
        orbit.radius,
        omega,
        joined,
        timing.speed,
    ) {
        Ok(worst) => {
            // A robot joining the end circle up to `joined` late still uploads by the end.
            let required = if leaves {
                timing.fastest() * worst
            } else {
                worst + joined
            };
            if stay < required - scenario.scale().time(arrival + required) {
                violations.push(Violation::StayNotRobust {
                    agent,
                    node: node.id.clone(),
                    what: if leaves { "stay" } else { "upload" },
                    stay,
                    required,
                });
            }
        }
        Err(distance) => violations.push(Violation::StayOutOfRange {
            agent,
            node: node.id.clone(),
            distance,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jog_turn_inverts_the_extra() {
        for turn in [0.01, 0.5, 1.3, 2.0, MAX_JOG_TURN] {
            let extra = jog_extra(4.0, turn);
            let solved = jog_turn(4.0, extra).unwrap();
            assert!((solved - turn).abs() < 1e-9, "{turn}: {solved}");
        }
        assert_eq!(jog_turn(4.0, 0.0), Some(0.0));
        assert_eq!(jog_turn(4.0, jog_extra(4.0, MAX_JOG_TURN) * 1.001), None);
        assert_eq!(jog_turn(4.0, f64::NAN), None);
        assert_eq!(jog_turn(0.0, 1.0), None);
    }

    #[test]
    fn jog_arcs_rejoin_the_base_line() {
        for side in [1.0, -1.0] {
            let arcs = jog_arcs(DVec2::new(1.0, 2.0), 0.3, 4.0, 1.1, side);
            let mut length = 0.0;
            let mut pose = Segment::Arc(arcs[0]).start_pose();
            assert!((pose.position - DVec2::new(1.0, 2.0)).length() < 1e-12);
            assert!((pose.heading - 0.3).abs() < 1e-12);
            for arc in arcs {
                let piece = Segment::Arc(arc);
                assert!((piece.start_pose().position - pose.position).length() < 1e-12);
                pose = piece.end_pose();
                length += piece.length();
            }
            let footprint = jog_footprint(4.0, 1.1);
            let expected = DVec2::new(1.0, 2.0) + DVec2::from_angle(0.3) * footprint;
            assert!((pose.position - expected).length() < 1e-9);
            assert!((angle_difference(pose.heading, 0.3)).abs() < 1e-9);
            assert!((length - footprint - jog_extra(4.0, 1.1)).abs() < 1e-9);
            let shape = jog_shape(&arcs.map(Some), Scale::UNIT).unwrap();
            assert_eq!(shape.side, side);
            assert!((shape.turn - 1.1).abs() < 1e-12);
        }
    }

    #[test]
    fn malformed_jogs_are_named() {
        let arcs = jog_arcs(DVec2::ZERO, 0.0, 4.0, 1.0, 1.0);
        let mut bent = arcs;
        bent[1].sweep *= 0.9;
        assert!(jog_shape(&bent.map(Some), Scale::UNIT).is_err());
        let mut wide = arcs;
        wide[2].radius = 5.0;
        assert!(jog_shape(&wide.map(Some), Scale::UNIT).is_err());
        assert!(jog_shape(&[Some(arcs[0]), Some(arcs[1])], Scale::UNIT).is_err());
    }

    #[test]
    fn the_worst_transfer_steps_zone_by_zone() {
        let rates = Staircase {
            base_rate: 250_000.0,
            r_min: 4.0,
            zones: 7,
        };
        // No window: the planned zone's time.
        let phase = 2.0 * (5.0_f64 / 8.0).asin();
        let planned = worst_transfer(&rates, 1e6, phase, 4.0, 1.0, 0.0, 0.0).unwrap();
        assert!((planned - 6.0).abs() < 1e-9, "{planned}");
        // A window to the diameter: zone 3 at most on a circle of radius Rmin.
        assert_eq!(
            worst_transfer(&rates, 1e6, phase, 4.0, 1.0, 10.0, 0.0),
            Ok(8.0)
        );
        // A larger circle whose window reaches past the last zone.
        let three = Staircase { zones: 3, ..rates };
        assert!(worst_transfer(&three, 1e6, phase, 8.0, 0.5, 10.0, 0.0).is_err());
        // The sign of the phase does not matter.
        assert_eq!(
            worst_transfer(&rates, 1e6, -phase, 4.0, 1.0, 0.1, 0.01),
            worst_transfer(&rates, 1e6, phase, 4.0, 1.0, 0.1, 0.01)
        );
        assert_eq!(
            worst_transfer(&rates, 0.0, phase, 4.0, 1.0, 0.1, 0.01),
            Ok(0.0)
        );
    }

    #[test]
    fn the_claim_must_state_the_scenario() {
        let timing = TimingModel {
            start_delay: 1.0,
            speed: 0.01,
            residual: 0.1,
        };
        let claim = TimingTolerances {
            start_delay_tolerance: 1.0,
            speed_tolerance: 0.01,
            residual: 0.1,
        };
        let check = |scenario, claim: Option<&TimingTolerances>| {
            let mut violations = Vec::new();
            check_timing_claim(scenario, claim, &mut violations);
            violations
        };
        assert!(check(None, None).is_empty());
        assert!(check(Some(timing), Some(&claim)).is_empty());
        assert_eq!(check(Some(timing), None).len(), 1);
        assert_eq!(check(None, Some(&claim)).len(), 1);
        let other = TimingTolerances {
            residual: 0.2,
            ..claim
        };
        let violations = check(Some(timing), Some(&other));
        assert!(
            violations[0].to_string().contains("residual 0.2"),
            "{}",
            violations[0]
        );
    }
}
