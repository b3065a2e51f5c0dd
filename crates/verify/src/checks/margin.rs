//! The plan's timing margin (issue 29) checked on the verifier's own model: no start delay
//! below the claimed `metrics.timing_margin` may leave a download short when every robot drives
//! its path unchanged, that many seconds late.
//!
//! A robot `δ` late meets every node `δ` later on its orbit, which is the planned path read
//! against the orbit advanced by `δ`. The robot–node chord crosses a zone border only at delays
//! solved in closed form (the robot and the node both move on the circle), so each interval
//! between two such delays below the claim is re-integrated once, at its middle, with
//! [`integrate_transfer`]. The claim itself may not exceed the full collection time.

use std::f64::consts::TAU;

use crate::angle::rotation_sign;
use crate::checks::AgentOutcome;
use crate::checks::contact::{VisitOutcome, integrate_transfer};
use crate::model::{Orbit, PlanModel, ScenarioModel, TimedSegment};
use crate::options::VerifyOptions;
use crate::violation::Violation;

/// [`Violation::TimingMarginOverstated`] for the first stay of each agent (start stay, then
/// visits in order) that a delay below `claimed` leaves short; a
/// [`Violation::MetricMismatch`] for a claim above the full collection time.
pub fn check_timing_margin(
    scenario: &ScenarioModel,
    plan: &PlanModel,
    outcomes: &[AgentOutcome],
    claimed: f64,
    options: &VerifyOptions,
    violations: &mut Vec<Violation>,
) {
    let full_time = plan.agents.iter().map(|a| a.t_full).fold(0.0, f64::max);
    let scale = scenario.scale();
    if !(claimed >= 0.0 && claimed <= full_time + scale.time(full_time)) {
        violations.push(Violation::MetricMismatch {
            metric: "timing_margin".into(),
            reported: claimed,
            expected: full_time.min(claimed.max(0.0)),
        });
        return;
    }
    for (agent, (outcome, agent_plan)) in outcomes.iter().zip(&plan.agents).enumerate() {
        let stays = outcome.start.iter().chain(&outcome.visits);
        for outcome in stays {
            let node = &scenario.nodes[outcome.node];
            if node.data <= 0.0 {
                continue;
            }
            let segments: Vec<TimedSegment> = agent_plan
                .segments
                .iter()
                .filter(|s| {
                    s.start_time >= outcome.arrival - scale.time(outcome.arrival)
                        && s.end_time <= outcome.leave + scale.time(outcome.leave)
                })
                .cloned()
                .collect();
            let Some(first) = segments.first() else {
                continue;
            };
            let robot = first.segment.start_pose().position - node.orbit.center;
            let theta = robot.y.atan2(robot.x);
            if let Some(delay) = first_short_delay(
                scenario,
                &node.orbit,
                &segments,
                outcome,
                theta,
                claimed,
                options,
            ) {
                violations.push(Violation::TimingMarginOverstated {
                    agent,
                    node: node.id.clone(),
                    delay,
                    claimed,
                });
                break;
            }
        }
    }
}

/// The least delay below `claimed` (less the time tolerance) at which the stay on `segments`
/// reads less than the node's data, judged once per interval between border crossings.
fn first_short_delay(
    scenario: &ScenarioModel,
    orbit: &Orbit,
    segments: &[TimedSegment],
    outcome: &VisitOutcome,
    theta: f64,
    claimed: f64,
    options: &VerifyOptions,
) -> Option<f64> {
    let omega = orbit.speed / orbit.radius;
    if !(omega > 0.0 && omega.is_finite()) {
        return None;
    }
    let sign = rotation_sign(orbit.rotation);
    let rates = &scenario.rates;
    let limit = claimed - scenario.scale().time(claimed);
    // Robot minus node angle at the planned arrival; a delay turns it back by `ω δ`.
    let phase = theta - orbit.angle_at(outcome.arrival);
    // A delay of one whole period of the node finds it where it was: the reads repeat, so one
    // period holds the first short delay if any (a fast robot's margin spans millions of them).
    let horizon = limit.min(TAU / omega);
    let mut delays = vec![0.0, horizon.max(0.0)];
    for zone in 1..=rates.zones {
        let border = (f64::from(zone) + 1.0) / 2.0 * rates.r_min;
        if border >= 2.0 * orbit.radius {
            continue;
        }
        let half = (border / (2.0 * orbit.radius)).asin();
        for target in [2.0 * half, -2.0 * half] {
            let mut delay = (sign * (phase - target)).rem_euclid(TAU) / omega;
            while delay < horizon {
                delays.push(delay);
                delay += TAU / omega;
            }
        }
    }
    delays.sort_by(f64::total_cmp);
    let required = scenario.nodes[outcome.node].data;
    let step = scenario.scale().time_step(options.time_step);
    for pair in delays.windows(2) {
        let (left, right) = (pair[0], pair[1]);
        if right <= left || left >= limit {
            continue;
        }
        let middle = 0.5 * (left + right);
        let late = Orbit {
            initial_angle: orbit.initial_angle + sign * omega * middle,
            ..*orbit
        };
        let (read, _) = integrate_transfer(segments, &late, rates, step, required);
        if read < required * (1.0 - options.data_tolerance) {
            return Some(left);
        }
    }
    None
}
