//! The checks of Definition 1 over the verifier's plain model
//! ([`ScenarioModel`](crate::model::ScenarioModel),
//! [`PlanModel`](crate::model::PlanModel)); each appends the violations it finds. The contact
//! time checks (condition 3 and the stays) are in [`contact`](mod@crate::checks::contact).

/// Time buffers and robust stays (issue 29).
pub mod buffers;
/// Condition 3: the stays on the nodes' circles and the transfers integrated over them.
pub mod contact;
/// The S-jogs that realise the time buffers.
pub mod jogs;
/// The claimed timing margin against delays that break it (issue 29).
pub mod margin;
/// The field boundary and robot separation.
pub mod team;

pub use contact::{
    ContactOutcomes, VisitOutcome, check_contact, integrate_transfer, loops_agree, on_orbit,
    runs_on_orbit, swept_angle,
};

use std::f64::consts::FRAC_PI_2;

use crate::angle::{angle_difference, rotation_sign};
use crate::distance::distance_segment_polygon;
use crate::model::{AgentPlanModel, NodeRole, PlanModel, ScenarioModel, TimedSegment};
use crate::options::VerifyOptions;
use crate::path::Segment;
use crate::tolerance::{
    CURVATURE_RELATIVE_TOLERANCE, HEADING_TOLERANCE, Scale, heading_slack, rounding_slack,
};
use crate::violation::Violation;

/// What the verifier re-derived for one agent.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AgentOutcome {
    /// The stay on the start circle (its read of the start node's data).
    pub start: Option<VisitOutcome>,
    /// One entry per driven sensor visit.
    pub visits: Vec<VisitOutcome>,
    /// The upload at the end circle, if the path ends on one.
    pub upload: Option<VisitOutcome>,
}

/// Runs every check of Definition 1 (and the plan's self-consistency) on the plain model.
///
/// # Returns
/// The violations, and per agent what was re-derived (empty for agents whose segments are
/// missing or malformed).
pub fn verify_model(
    scenario: &ScenarioModel,
    plan: &PlanModel,
    options: &VerifyOptions,
) -> (Vec<Violation>, Vec<AgentOutcome>) {
    let mut violations = Vec::new();
    let mut outcomes = Vec::with_capacity(plan.agents.len());
    if plan.agents.len() != scenario.agent_starts.len() {
        violations.push(Violation::AgentCount {
            reported: plan.agents.len(),
            expected: scenario.agent_starts.len(),
        });
    }
    for (agent, agent_plan) in plan.agents.iter().enumerate() {
        let segments = &agent_plan.segments;
        if segments.is_empty() {
            violations.push(Violation::EmptyPath { agent });
            outcomes.push(AgentOutcome::default());
            continue;
        }
        if !check_well_formed(agent, segments, &mut violations) {
            // The geometry of a malformed segment is meaningless; report it and go on.
            outcomes.push(AgentOutcome::default());
            continue;
        }
        check_smooth(agent, segments, scenario.r_min, &mut violations);
        check_collisions(agent, segments, scenario, &mut violations);
        let (start, visits, upload) =
            check_contact(agent, agent_plan, scenario, options, &mut violations);
        outcomes.push(AgentOutcome {
            start,
            visits,
            upload,
        });
        if let Some(&start) = scenario.agent_starts.get(agent) {
            check_start(agent, segments, scenario, start, &mut violations);
        }
        check_times(
            agent,
            agent_plan,
            scenario.speed,
            scenario.scale(),
            &mut violations,
        );
        if let Some(field) = scenario.field {
            team::check_field(agent, segments, field, scenario.scale(), &mut violations);
        }
    }
    check_coverage(scenario, plan, &mut violations);
    // Issue 29: with timing tolerances the separation grows with each robot's slack, which
    // its buffers decide: the time-buffer checks check it.
    if scenario.timing.is_none() {
        team::check_separation(scenario, plan, &mut violations);
    }
    (violations, outcomes)
}

/// Every number finite, every arc radius positive, times ordered.
pub fn check_well_formed(
    agent: usize,
    segments: &[TimedSegment],
    violations: &mut Vec<Violation>,
) -> bool {
    let before = violations.len();
    for (index, timed) in segments.iter().enumerate() {
        let numbers: Vec<f64> = match timed.segment {
            Segment::Line(line) => vec![line.from.x, line.from.y, line.to.x, line.to.y],
            Segment::Arc(arc) => vec![
                arc.center.x,
                arc.center.y,
                arc.radius,
                arc.start_angle,
                arc.sweep,
            ],
        };
        let reason = if numbers.iter().any(|value| !value.is_finite()) {
            Some("non-finite coordinate".to_string())
        } else if !(timed.start_time.is_finite() && timed.end_time.is_finite()) {
            Some("non-finite time".to_string())
        } else if !(timed.end_time - timed.start_time).is_finite()
            || !timed.segment.length().is_finite()
        {
            Some("infinite length or duration".to_string())
        } else if timed.end_time < timed.start_time {
            Some(format!(
                "ends at {} s before it starts at {} s",
                timed.end_time, timed.start_time
            ))
        } else if let Segment::Arc(arc) = timed.segment
            && arc.radius <= 0.0
        {
            Some(format!("arc radius {} is not positive", arc.radius))
        } else {
            None
        };
        if let Some(reason) = reason {
            violations.push(Violation::MalformedSegment {
                agent,
                segment: index,
                reason,
            });
        }
    }
    violations.len() == before
}

/// Condition 1: positions and headings continuous at every joint, curvature at most 1/Rmin.
///
/// Zero-length segments are skipped at joints (their heading is not defined by geometry).
pub fn check_smooth(
    agent: usize,
    segments: &[TimedSegment],
    r_min: f64,
    violations: &mut Vec<Violation>,
) {
    let max_curvature = 1.0 / r_min;
    let position_tolerance = Scale::new(r_min, 1.0).position();
    for (index, timed) in segments.iter().enumerate() {
        let curvature = timed.segment.curvature();
        if timed.segment.length() > 0.0
            && curvature > max_curvature * (1.0 + CURVATURE_RELATIVE_TOLERANCE)
        {
            violations.push(Violation::Curvature {
                agent,
                segment: index,
                curvature,
                max: max_curvature,
            });
        }
    }
    let mut previous: Option<&TimedSegment> = None;
    for (index, timed) in segments.iter().enumerate() {
        if let Some(before) = previous {
            let end = before.segment.end_pose();
            let start = timed.segment.start_pose();
            let gap = (end.position - start.position).length();
            let slack = rounding_slack(&before.segment) + rounding_slack(&timed.segment);
            if gap > position_tolerance + slack {
                violations.push(Violation::PositionGap {
                    agent,
                    segment: index,
                    gap,
                });
            }
        }
        // Headings only count between segments that have a direction.
        if timed.segment.length() > 0.0 {
            if let Some(before) = previous.filter(|s| s.segment.length() > 0.0) {
                let gap = angle_difference(
                    timed.segment.start_pose().heading,
                    before.segment.end_pose().heading,
                )
                .abs();
                let slack = heading_slack(&before.segment) + heading_slack(&timed.segment);
                if gap > HEADING_TOLERANCE + slack {
                    violations.push(Violation::HeadingGap {
                        agent,
                        segment: index,
                        gap,
                    });
                }
            }
            previous = Some(timed);
        } else if previous.is_none_or(|s| s.segment.length() == 0.0) {
            previous = Some(timed);
        }
    }
}

/// Condition 2: no segment enters a safety hull, and every segment keeps `d_safe` from every
/// raw obstacle (exact distances, see [`super::distance`]).
pub fn check_collisions(
    agent: usize,
    segments: &[TimedSegment],
    scenario: &ScenarioModel,
    violations: &mut Vec<Violation>,
) {
    for (index, timed) in segments.iter().enumerate() {
        for hull in &scenario.hulls {
            let depth = hull.inflation - distance_segment_polygon(&timed.segment, &hull.core);
            if depth > scenario.scale().hull() {
                violations.push(Violation::HullPenetration {
                    agent,
                    segment: index,
                    hull: hull.obstacle,
                    depth,
                });
            }
        }
        for (obstacle_index, obstacle) in scenario.obstacles.iter().enumerate() {
            let clearance = distance_segment_polygon(&timed.segment, obstacle);
            if clearance < scenario.d_safe - scenario.scale().clearance() {
                violations.push(Violation::Clearance {
                    agent,
                    segment: index,
                    obstacle: obstacle_index,
                    clearance,
                    d_safe: scenario.d_safe,
                });
            }
        }
    }
}

/// Condition 4 (start): the first segment starts where the robot is at time 0 (its start
/// angle on the start circle), heading along the circle.
pub fn check_start(
    agent: usize,
    segments: &[TimedSegment],
    scenario: &ScenarioModel,
    start: usize,
    violations: &mut Vec<Violation>,
) {
    let Some(node) = scenario.nodes.get(start) else {
        return;
    };
    let orbit = &node.orbit;
    let robot_angle = scenario
        .start_angles
        .get(agent)
        .copied()
        .unwrap_or(orbit.initial_angle);
    let expected_position = orbit.center + orbit.radius * glam::DVec2::from_angle(robot_angle);
    let expected_heading = robot_angle + rotation_sign(orbit.rotation) * FRAC_PI_2;
    let first = segments[0].segment.start_pose();
    let distance = (first.position - expected_position).length();
    let heading_gap = segments
        .iter()
        .find(|s| s.segment.length() > 0.0)
        .map_or(0.0, |s| {
            angle_difference(s.segment.start_pose().heading, expected_heading).abs()
        });
    if distance > scenario.scale().position() || heading_gap > HEADING_TOLERANCE {
        violations.push(Violation::WrongStart {
            agent,
            node: node.id.clone(),
            distance,
            heading_gap,
        });
    }
}

/// Condition 6 (consistency): the first segment starts at 0, each starts when the previous
/// ends, each lasts `length / v`, and the agent's `t_full` is its last end time.
pub fn check_times(
    agent: usize,
    agent_plan: &AgentPlanModel,
    speed: f64,
    scale: Scale,
    violations: &mut Vec<Violation>,
) {
    let mut expected_start = 0.0;
    for (index, timed) in agent_plan.segments.iter().enumerate() {
        if let Some((segment, late)) = agent_plan.late
            && segment == index
        {
            expected_start += late;
        }
        if (timed.start_time - expected_start).abs() > scale.time(expected_start) {
            violations.push(Violation::TimeMismatch {
                agent,
                segment: index,
                what: "start time",
                reported: timed.start_time,
                expected: expected_start,
            });
        }
        let expected_duration = timed.segment.length() / speed;
        let duration = timed.end_time - timed.start_time;
        if (duration - expected_duration).abs() > scale.time(timed.end_time) {
            violations.push(Violation::TimeMismatch {
                agent,
                segment: index,
                what: "duration",
                reported: duration,
                expected: expected_duration,
            });
        }
        expected_start = timed.end_time;
    }
    if (agent_plan.t_full - expected_start).abs() > scale.time(expected_start) {
        violations.push(Violation::MetricMismatch {
            metric: format!("agent {} t_full", agent + 1),
            reported: agent_plan.t_full,
            expected: expected_start,
        });
    }
}

/// Condition 5: every sensor node is claimed by exactly one visit, and no visit names a node
/// that is not a sensor.
pub fn check_coverage(scenario: &ScenarioModel, plan: &PlanModel, violations: &mut Vec<Violation>) {
    let mut visitors: Vec<Vec<usize>> = vec![Vec::new(); scenario.nodes.len()];
    for (agent, agent_plan) in plan.agents.iter().enumerate() {
        for claim in &agent_plan.visits {
            match scenario.nodes.get(claim.node) {
                Some(node) if node.role == NodeRole::Sensor => visitors[claim.node].push(agent),
                Some(node) => violations.push(Violation::UnknownNode {
                    agent,
                    node: node.id.clone(),
                }),
                None => violations.push(Violation::UnknownNode {
                    agent,
                    node: format!("#{}", claim.node),
                }),
            }
        }
    }
    for (index, (node, agents)) in scenario.nodes.iter().zip(&visitors).enumerate() {
        if node.role != NodeRole::Sensor {
            continue;
        }
        if let Some(&(_, lost)) = plan.lost.iter().find(|&&(lost_node, _)| lost_node == index) {
            violations.extend(agents.iter().map(|&agent| Violation::LostDataClaimed {
                node: node.id.clone(),
                lost,
                agent,
            }));
            continue;
        }
        match agents.len() {
            0 => violations.push(Violation::NodeMissing {
                node: node.id.clone(),
            }),
            1 => {}
            _ => violations.push(Violation::NodeVisitedTwice {
                node: node.id.clone(),
                agents: agents.clone(),
            }),
        }
    }
}
