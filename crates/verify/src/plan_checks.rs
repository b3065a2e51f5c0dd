//! Reading a [`ScenarioFile`] and a [`PlanFile`] into the verifier's model, and the checks on
//! the plan's own records (visit records, ids, metrics) that only the file has.

use std::collections::BTreeMap;

use datamule_format::{AfterUpload, PlanFile, RotationSpec, ScenarioFile, VisitRecord};
use glam::DVec2;

use crate::checks::{AgentOutcome, VisitOutcome, verify_model};
use crate::distance::convex_hull;
use crate::hull::safety_hulls;
use crate::model::{
    AgentPlanModel, HullModel, NodeModel, NodeRole, Orbit, PlanModel, ScenarioModel, Staircase,
    TimedSegment, TimingModel, VisitClaim,
};
use crate::options::VerifyOptions;
use crate::path::Segment;
use crate::scenario_check::scenario_problems;
use crate::scenario_copy::scenario_mismatch;
use crate::tolerance::{ROUNDING_RELATIVE_TOLERANCE, within};
use crate::violation::{VerifyReport, Violation};

/// Relative tolerance for reported rates, data amounts and transfer times (they are computed
/// from the same formulas, so they agree to rounding).
const RECORD_RELATIVE_TOLERANCE: f64 = 1e-9;

/// Verifies `plan` against `scenario` (as written in its file) with the default
/// [`VerifyOptions`].
///
/// # Returns
/// A [`VerifyReport`] listing every violation (empty: the plan is viable).
pub fn verify_plan(scenario: &ScenarioFile, plan: &PlanFile) -> VerifyReport {
    verify_plan_with(scenario, plan, &VerifyOptions::new())
}

/// Verifies `plan` against `scenario` with the given options.
///
/// The plan's scenario copy must describe the same problem as `scenario`
/// ([`scenario_mismatch`]: [`Violation::ScenarioMismatch`] names the first differing part);
/// every other check runs against `scenario`. A scenario that breaks a fact the verifier
/// relies on (see [`Violation::ScenarioInvalid`]) is reported and the plan is not checked
/// further.
pub fn verify_plan_with(
    scenario: &ScenarioFile,
    plan: &PlanFile,
    options: &VerifyOptions,
) -> VerifyReport {
    let mut violations = Vec::new();
    violations.extend(scenario_mismatch(&plan.scenario, scenario));
    let problems = scenario_problems(scenario);
    if !problems.is_empty() {
        violations.extend(problems);
        return VerifyReport { violations };
    }
    let k = plan.agents.len();
    if plan.k != k {
        violations.push(Violation::PlanMismatch {
            field: "k",
            reported: plan.k.to_string(),
            expected: format!("{k} (the number of agent plans)"),
        });
    }
    // More agent plans than start nodes is reported by the model check (`AgentCount`).
    let starts = agent_start_nodes(scenario, plan, &mut violations);
    let (model, hull_problem) = scenario_model_for(scenario, &starts);
    violations.extend(hull_problem);
    let ids = node_ids(&model);
    let mut plan_model = plan_model(&model, &ids, plan, &mut violations);
    plan_model.starts = starts;
    if let Some(replan) = &plan.replan {
        for (agent, restart) in plan_model.agents.iter_mut().zip(&replan.restarts) {
            if restart.late > 0.0 && restart.late.is_finite() {
                agent.late = Some((restart.segment, restart.late));
            }
        }
    }
    let (checked, outcomes) = verify_model(&model, &plan_model, options);
    violations.extend(checked);
    check_records(
        &model,
        &plan_model,
        scenario,
        plan,
        &outcomes,
        options,
        &mut violations,
    );
    // Issue 29: the timing block, the buffers and the stays under the scenario's tolerances.
    crate::checks::buffers::check_timing_claim(model.timing, plan.timing.as_ref(), &mut violations);
    if let Some(timing) = &model.timing {
        crate::checks::buffers::check_time_buffers(
            &model,
            &plan_model,
            plan,
            &outcomes,
            timing,
            &mut violations,
        );
    }
    if let Some(claimed) = plan.metrics.timing_margin {
        crate::checks::margin::check_timing_margin(
            &model,
            &plan_model,
            &outcomes,
            claimed,
            options,
            &mut violations,
        );
    }
    VerifyReport { violations }
}

/// The start node (index into the scenario's) of each agent plan: the first `k` in order, or,
/// in a replanned plan, the survivors' own (its `restarts`, which must match the agents).
fn agent_start_nodes(
    scenario: &ScenarioFile,
    plan: &PlanFile,
    violations: &mut Vec<Violation>,
) -> Vec<usize> {
    let k = plan.agents.len().min(scenario.agents.len());
    let Some(replan) = &plan.replan else {
        return (0..k).collect();
    };
    let starts: Vec<usize> = replan.restarts.iter().map(|r| r.agent).collect();
    let ordered = starts.windows(2).all(|pair| pair[0] < pair[1]);
    let lost_apart = replan
        .lost
        .iter()
        .all(|lost| !starts.contains(&lost.agent) && lost.agent < replan.original_k);
    if starts.len() != plan.agents.len()
        || !ordered
        || !lost_apart
        || starts.iter().any(|&start| start >= scenario.agents.len())
    {
        violations.push(Violation::Replan {
            reason: format!(
                "restarts name agents {starts:?} for {} agent plans (increasing, distinct from \
                 the lost robots, each a start node of the scenario)",
                plan.agents.len()
            ),
        });
        return (0..k).collect();
    }
    starts
}

/// Verifies `plan` against the copy of the scenario it carries (`plan.scenario`), for plan
/// files that travel without their scenario.
pub fn verify_plan_self(plan: &PlanFile) -> VerifyReport {
    verify_plan(&plan.scenario, plan)
}

/// The verifier's model of `scenario` for a run with its first `k` start nodes.
///
/// Nodes are listed sensors first (in file order), then the first `k` start nodes, then the
/// end nodes. `Rmin = speed / max_turn_rate`. The hulls come from the verifier's own
/// [`safety_hulls`] (Definition 2); if they cannot be built, the second value says why and the
/// hull check is skipped. On a scenario that breaks the facts [`verify_plan`] checks first the
/// model is still built (never a panic), but its numbers may be NaN or infinite.
pub fn scenario_model(scenario: &ScenarioFile, k: usize) -> (ScenarioModel, Option<Violation>) {
    let starts: Vec<usize> = (0..k.min(scenario.agents.len())).collect();
    scenario_model_for(scenario, &starts)
}

/// The verifier's model of `scenario` for a run whose agents start on the start nodes `starts`
/// (indices into the scenario's start nodes, one per agent in order; a replanned plan's
/// survivors keep their start nodes).
pub fn scenario_model_for(
    scenario: &ScenarioFile,
    starts: &[usize],
) -> (ScenarioModel, Option<Violation>) {
    let speed = scenario.robot.speed;
    let r_min = speed / scenario.robot.max_turn_rate;
    let d_safe = scenario.robot.d_safe;
    let node =
        |id: &str, role, center: [f64; 2], radius, rotation, initial_angle, data| NodeModel {
            id: id.to_string(),
            role,
            orbit: orbit(center, radius, rotation, initial_angle, speed),
            data,
        };
    let mut nodes = Vec::new();
    for sensor in &scenario.sensors {
        nodes.push(node(
            &sensor.circle.id,
            NodeRole::Sensor,
            sensor.circle.center,
            sensor.circle.radius,
            sensor.circle.rotation,
            sensor.circle.angle,
            sensor.data,
        ));
    }
    let mut agent_starts = Vec::new();
    let mut start_angles = Vec::new();
    for start in starts
        .iter()
        .filter_map(|&index| scenario.agents.get(index))
    {
        agent_starts.push(nodes.len());
        start_angles.push(start.circle.angle);
        // The start node moves on the start circle from its own angle (by default the robot's).
        nodes.push(node(
            &start.circle.id,
            NodeRole::Start,
            start.circle.center,
            start.circle.radius,
            start.circle.rotation,
            start.initial_angle.unwrap_or(start.circle.angle),
            start.data,
        ));
    }
    for end in &scenario.end_nodes {
        nodes.push(node(
            &end.circle.id,
            NodeRole::End,
            end.circle.center,
            end.circle.radius,
            end.circle.rotation,
            end.circle.angle,
            0.0,
        ));
    }
    let raw: Vec<Vec<DVec2>> = scenario
        .obstacles
        .iter()
        .map(|o| o.vertices.iter().copied().map(DVec2::from_array).collect())
        .collect();
    let (hulls, problem): (Vec<HullModel>, _) = match safety_hulls(&raw, d_safe, r_min) {
        Ok(hulls) => (hulls, None),
        Err(reason) => (Vec::new(), Some(Violation::HullsUnavailable { reason })),
    };
    let model = ScenarioModel {
        speed,
        r_min,
        d_safe,
        field: scenario
            .field
            .boundary
            .then_some((scenario.field.width, scenario.field.height)),
        min_separation: scenario.robot.min_separation,
        circles_after_upload: scenario.robot.after_upload == AfterUpload::Circle,
        rates: Staircase {
            base_rate: scenario.rate.base_rate,
            r_min,
            zones: scenario.rate.zones,
        },
        nodes,
        agent_starts,
        start_angles,
        obstacles: raw.iter().map(|points| convex_hull(points)).collect(),
        hulls,
        timing: scenario.robot.timing().map(|timing| TimingModel {
            start_delay: timing.start_delay,
            speed: timing.speed,
            residual: timing.residual,
        }),
    };
    (model, problem)
}

fn orbit(
    center: [f64; 2],
    radius: f64,
    rotation: RotationSpec,
    initial_angle: f64,
    speed: f64,
) -> Orbit {
    Orbit {
        center: DVec2::from_array(center),
        radius,
        rotation,
        initial_angle,
        speed,
    }
}

/// Node ids to model indices (ids are unique in a validated scenario; the first wins).
type NodeIds<'a> = BTreeMap<&'a str, usize>;

fn node_ids(model: &ScenarioModel) -> NodeIds<'_> {
    let mut ids = BTreeMap::new();
    for (index, node) in model.nodes.iter().enumerate() {
        ids.entry(node.id.as_str()).or_insert(index);
    }
    ids
}

/// The plan's agents as the model sees them; unknown node ids are reported and skipped.
fn plan_model(
    model: &ScenarioModel,
    ids: &NodeIds<'_>,
    plan: &PlanFile,
    violations: &mut Vec<Violation>,
) -> PlanModel {
    let mut agents = Vec::new();
    for (agent, agent_plan) in plan.agents.iter().enumerate() {
        let segments = agent_plan
            .segments
            .iter()
            .map(|record| TimedSegment {
                segment: Segment::from_record(record),
                start_time: record.start_time(),
                end_time: record.end_time(),
            })
            .collect();
        let mut visits = Vec::new();
        for (record_index, record) in agent_plan.visits.iter().enumerate() {
            match ids.get(record.node.as_str()).copied() {
                Some(node) => visits.push(VisitClaim {
                    node,
                    arrival: record.arrival,
                    leave: record.leave,
                    record: record_index,
                }),
                None => violations.push(Violation::UnknownNode {
                    agent,
                    node: record.node.clone(),
                }),
            }
        }
        let end_node = ids
            .get(agent_plan.end.as_str())
            .copied()
            .filter(|&index| model.nodes[index].role == NodeRole::End);
        if end_node.is_none() {
            violations.push(Violation::WrongEnd {
                agent,
                reason: format!("`{}` is not an end node of the scenario", agent_plan.end),
            });
        }
        agents.push(AgentPlanModel {
            segments,
            visits,
            end_node,
            t_full: agent_plan.t_full,
            late: None,
        });
    }
    let lost = plan
        .replan
        .iter()
        .flat_map(|replan| &replan.lost)
        .flat_map(|robot| {
            robot
                .lost_data
                .iter()
                .filter(|data| data.complete)
                .filter_map(|data| ids.get(data.node.as_str()).map(|&node| (node, robot.agent)))
        })
        .collect();
    PlanModel {
        agents,
        metrics: Vec::new(),
        starts: (0..plan.agents.len()).collect(),
        lost,
    }
}

/// Condition 6 on the file's own records: ids, visit records and the metrics.
fn check_records(
    model: &ScenarioModel,
    plan_model: &PlanModel,
    scenario: &ScenarioFile,
    plan: &PlanFile,
    outcomes: &[AgentOutcome],
    options: &VerifyOptions,
    violations: &mut Vec<Violation>,
) {
    let scale = model.scale();
    let mut zone_counts = vec![0_u32; usize::from(model.rates.zones)];
    let mut start_zone_counts = zone_counts.clone();
    let mut end_zone_counts = zone_counts.clone();
    let top_priority = scenario.sensors.iter().map(|s| s.priority).min();
    let mut priority_time: f64 = 0.0;
    for (agent, (agent_plan, outcome)) in plan.agents.iter().zip(outcomes).enumerate() {
        let start_node = plan_model.starts.get(agent).copied().unwrap_or(agent);
        if agent_plan.agent != start_node {
            violations.push(Violation::RecordMismatch {
                agent,
                field: "agent",
                reported: agent_plan.agent.to_string(),
                expected: start_node.to_string(),
            });
        }
        if let Some(start) = scenario.agents.get(start_node)
            && agent_plan.start != start.circle.id
        {
            violations.push(Violation::RecordMismatch {
                agent,
                field: "start",
                reported: agent_plan.start.clone(),
                expected: start.circle.id.clone(),
            });
        }
        if let (Some(record), Some(start), Some(read)) = (
            &agent_plan.start_visit,
            scenario.agents.get(start_node),
            &outcome.start,
        ) && record_names_start(agent, record, start, violations)
            && let Some(zone) =
                check_visit_record(agent, record, start.data, read, model, options, violations)
        {
            start_zone_counts[usize::from(zone) - 1] += 1;
        }
        let visited: Vec<&str> = agent_plan.visits.iter().map(|v| v.node.as_str()).collect();
        let sequence: Vec<&str> = agent_plan.sequence.iter().map(String::as_str).collect();
        if visited != sequence {
            violations.push(Violation::RecordMismatch {
                agent,
                field: "sequence",
                reported: sequence.join(","),
                expected: visited.join(","),
            });
        }
        let mut collected = outcome
            .start
            .map_or(0.0, |read| model.nodes[read.node].data);
        for visit in &outcome.visits {
            let Some(record) = plan_model.agents[agent]
                .visits
                .get(visit.claim)
                .and_then(|claim| agent_plan.visits.get(claim.record))
            else {
                continue;
            };
            let node = &model.nodes[visit.node];
            collected += node.data;
            let zone =
                check_visit_record(agent, record, node.data, visit, model, options, violations);
            if let Some(zone) = zone {
                zone_counts[usize::from(zone) - 1] += 1;
            }
            let priority = scenario
                .sensors
                .iter()
                .find(|sensor| sensor.circle.id == node.id)
                .map(|sensor| sensor.priority);
            if priority.is_some() && priority == top_priority {
                priority_time = priority_time.max(visit.completion.unwrap_or(f64::INFINITY));
            }
        }
        if let Some(upload) = &outcome.upload {
            let record = &agent_plan.end_visit;
            if record.node != agent_plan.end {
                violations.push(Violation::RecordMismatch {
                    agent,
                    field: "end_visit.node",
                    reported: record.node.clone(),
                    expected: agent_plan.end.clone(),
                });
            }
            let zone =
                check_visit_record(agent, record, collected, upload, model, options, violations);
            if let Some(zone) = zone {
                end_zone_counts[usize::from(zone) - 1] += 1;
            }
        }
    }
    let t_full_max = plan.agents.iter().map(|a| a.t_full).fold(0.0, f64::max);
    let driven_max = plan
        .agents
        .iter()
        .filter_map(|a| a.segments.last().map(|s| s.end_time()))
        .fold(0.0, f64::max);
    let estimated_max = plan
        .agents
        .iter()
        .map(|a| a.estimated_time)
        .fold(0.0, f64::max);
    let metrics = &plan.metrics;
    let mut compare = |metric: &str, reported: f64, expected: f64, tolerance: f64| {
        if !within(reported, expected, tolerance) {
            violations.push(Violation::MetricMismatch {
                metric: metric.to_string(),
                reported,
                expected,
            });
        }
    };
    compare(
        "full_time",
        metrics.full_time,
        driven_max,
        scale.time(driven_max),
    );
    if (t_full_max - driven_max).abs() > scale.time(driven_max) {
        compare(
            "max agent t_full",
            t_full_max,
            driven_max,
            scale.time(driven_max),
        );
    }
    compare(
        "estimated_time",
        metrics.estimated_time,
        estimated_max,
        scale.time(estimated_max),
    );
    if let Some(top) = top_priority {
        compare(
            "top_priority",
            f64::from(metrics.top_priority),
            f64::from(top),
            0.0,
        );
        compare(
            "priority_time",
            metrics.priority_time,
            priority_time,
            scale.time_step(options.time_step) + scale.time(priority_time),
        );
    }
    if metrics.zone_counts != zone_counts {
        let reported: u32 = metrics.zone_counts.iter().sum();
        let expected: u32 = zone_counts.iter().sum();
        violations.push(Violation::PlanMismatch {
            field: "metrics.zone_counts",
            reported: format!("{:?} ({reported} visits)", metrics.zone_counts),
            expected: format!("{zone_counts:?} ({expected} visits)"),
        });
    }
    // Plans written before issue 12 have neither start records nor start and end counts.
    let has_start_records = plan.agents.iter().any(|a| a.start_visit.is_some());
    for (field, reported, expected, present) in [
        (
            "metrics.start_zone_counts",
            &metrics.start_zone_counts,
            &start_zone_counts,
            has_start_records || !metrics.start_zone_counts.is_empty(),
        ),
        (
            "metrics.end_zone_counts",
            &metrics.end_zone_counts,
            &end_zone_counts,
            !metrics.end_zone_counts.is_empty(),
        ),
    ] {
        if present && reported != expected {
            violations.push(Violation::PlanMismatch {
                field,
                reported: format!("{reported:?}"),
                expected: format!("{expected:?}"),
            });
        }
    }
}

/// Whether the start stay's record names the agent's start node (reported when not).
fn record_names_start(
    agent: usize,
    record: &VisitRecord,
    start: &datamule_format::StartSpec,
    violations: &mut Vec<Violation>,
) -> bool {
    let named = record.node == start.circle.id;
    if !named {
        violations.push(Violation::RecordMismatch {
            agent,
            field: "start_visit.node",
            reported: record.node.clone(),
            expected: start.circle.id.clone(),
        });
    }
    named
}

/// The fields of one visit record against what was re-derived.
fn check_visit_record(
    agent: usize,
    record: &VisitRecord,
    data: f64,
    outcome: &VisitOutcome,
    model: &ScenarioModel,
    options: &VerifyOptions,
    violations: &mut Vec<Violation>,
) -> Option<u8> {
    let node = &model.nodes[outcome.node].id;
    let scale = model.scale();
    let mut compare = |field: &'static str, reported: f64, expected: f64, tolerance: f64| {
        if !within(reported, expected, tolerance) {
            violations.push(Violation::VisitMismatch {
                agent,
                node: node.clone(),
                field,
                reported,
                expected,
            });
        }
    };
    let relative = |value: f64| RECORD_RELATIVE_TOLERANCE * (1.0 + value.abs());
    compare(
        "arrival",
        record.arrival,
        outcome.arrival,
        scale.time(outcome.arrival),
    );
    compare(
        "leave",
        record.leave,
        outcome.leave,
        scale.time(outcome.leave),
    );
    // The node's position after a very long time is only known to its angle's rounding.
    let orbit = &model.nodes[outcome.node].orbit;
    let angle_size = orbit.angle_at(outcome.arrival).abs() + orbit.initial_angle.abs();
    let rounding = ROUNDING_RELATIVE_TOLERANCE
        * (orbit.center.length()
            + orbit.radius * (1.0 + angle_size)
            + record.arrival_angle.abs() * orbit.radius);
    compare(
        "distance",
        record.distance,
        outcome.distance,
        scale.position() + rounding,
    );
    compare("data", record.data, data, relative(data));
    // At a zone bound (up to the staircase's slack) either neighbouring zone is accepted; the
    // rate and transfer time must then be those of the reported zone.
    let zone = reported_zone(model, record);
    compare(
        "zone",
        f64::from(record.zone),
        zone.map_or(0.0, f64::from),
        0.0,
    );
    let rate = zone.map_or(0.0, |zone| model.rates.zone_rate(zone));
    compare("rate", record.rate, rate, relative(rate));
    if rate > 0.0 && !outcome.time_jump {
        let transfer = data / rate;
        compare(
            "download_time",
            record.download_time,
            transfer,
            relative(transfer),
        );
    }
    if let Some(completion) = outcome.completion {
        compare(
            "arrival + download_time",
            record.arrival + record.download_time,
            completion,
            scale.time_step(options.time_step) + scale.time(completion),
        );
    }
    if !outcome.loops_agree(record.loops) {
        violations.push(Violation::LoopsMismatch {
            agent,
            node: node.clone(),
            reported: record.loops,
            turns: outcome.turns(),
        });
    }
    zone
}

/// The zone of `record.distance`: at a zone bound (up to [`Staircase::slack`](crate::model::Staircase::slack)) either
/// neighbouring zone is accepted, the reported one when it is one of them.
fn reported_zone(model: &ScenarioModel, record: &VisitRecord) -> Option<u8> {
    let below = model.rates.zone_with_slack(record.distance);
    let above = model.rates.zone(record.distance + model.rates.slack());
    if Some(record.zone) == above {
        above
    } else {
        below
    }
}
