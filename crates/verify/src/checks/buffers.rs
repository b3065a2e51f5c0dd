//! Time buffers (issue 29, docs/model.md "Time buffers"), re-derived from the plan file: the
//! plan's `timing` block states the scenario's tolerances; every travel into a sensor visit or
//! the upload carries a buffer that covers what can build up since the last arrival and that its
//! S-jog can give (shortened to nothing) and take (grown in place); every stay with data is long
//! enough at the worst phase a robot within the tolerances can meet.
//!
//! Notation as in the doc: stays `c = 0` (start), `1..n` (sensors), `n + 1` (upload), planned
//! arrivals `A_c` (`A_0 = 0`) and departures `L_c`, leg `c` the travel from stay `c − 1` into
//! stay `c`; `D`, `E`, `ρ` the start delay, speed and residual tolerances.

use std::f64::consts::PI;

use datamule_format::{PlanFile, SegmentRole, TimeBuffer, TimingTolerances, VisitRecord};

use crate::angle::angle_difference;
use crate::checks::AgentOutcome;
use crate::checks::contact::runs_on_orbit;
use crate::checks::jogs::{Jog, grown_jog_problem, jogs_in, shortened_jog_problem};
use crate::checks::team::TimingSlack;
use crate::model::{NodeModel, ScenarioModel, Staircase, TimedSegment, TimingModel};
use crate::violation::Violation;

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
        slacks.push(timing_slack(timing, start, &legs, &ledgers));
    }
    let reach = scenario.speed * timing.fastest();
    crate::checks::team::check_robust_separation(scenario, plan_model, &slacks, reach, violations);
}

/// The [`TimingSlack`] of a robot with the timetable and ledger given (`legs[c]` and `ledgers[c]`
/// the travel into stay `c + 1`; the start stay ends at `start_leave`):
/// - the start stay: `D + t E/(1−E)`;
/// - leg `c`: from `ρ + max(in_late, in_early)` as it starts to `ρ + max(out_late,
///   out_early)` on arrival, linearly;
/// - stay `c` (the upload too, and on after it): `ρ + out + (t − A_c) E/(1−E)`.
fn timing_slack(
    timing: &TimingModel,
    start: Option<(f64, &crate::model::Orbit)>,
    legs: &[Leg<'_>],
    ledgers: &[LegLedger],
) -> TimingSlack {
    let late = timing.late_rate();
    let early = timing.early_rate();
    let rho = timing.residual;
    let start_leave = start.map_or(0.0, |(leave, _)| leave);
    let mut knots = vec![
        (0.0, timing.start_delay),
        (start_leave, timing.start_delay + start_leave * late),
    ];
    let mut confined = Vec::new();
    if let Some((leave, orbit)) = start {
        confined.push((0.0, leave - leave * early, orbit.center, orbit.radius));
    }
    for (index, (leg, ledger)) in legs.iter().zip(ledgers).enumerate() {
        knots.push((leg.previous_leave, rho + ledger.before()));
        knots.push((leg.arrival, rho + ledger.after()));
        knots.push((leg.arrival, rho + ledger.after()));
        knots.push((
            leg.leave,
            rho + ledger.after() + (leg.leave - leg.arrival) * late,
        ));
        let joined = rho + ledger.after();
        let leaves = if index + 1 == legs.len() && leg.claim.is_none() {
            f64::INFINITY
        } else {
            leg.leave - joined - (leg.leave - leg.arrival) * early
        };
        let orbit = &leg.node.orbit;
        confined.push((leg.arrival + joined, leaves, orbit.center, orbit.radius));
    }
    TimingSlack { knots, confined }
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
