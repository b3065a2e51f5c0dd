//! Joining each surviving robot's executed prefix and its continuation into one plan, and the
//! record of what the replan did.

use std::f64::consts::TAU;

use datamule_format::{
    AgentPlan, LostAgent, LostData, PlanFile, REPLANNED_PLAN_VERSION, Replan, Restart,
    SegmentRecord, SegmentRole, VisitRecord,
};

use super::events::Events;
use super::state::{AgentState, Doing, Replanned, StartKind, prefix, shifted};
use crate::scenario::Scenario;

/// The replanned plan: survivors in order, each its prefix and continuation; lost robots and
/// their data in the [`Replan`] record.
pub(super) fn splice(
    plan: &PlanFile,
    scenario: &Scenario,
    states: &[AgentState],
    replanned: &[Replanned],
    continuation: Option<&PlanFile>,
    events: &Events,
    resume: f64,
) -> PlanFile {
    let late = |agent: usize| {
        events
            .late
            .iter()
            .find(|&&(late, _)| late == agent)
            .map_or(0.0, |&(_, seconds)| seconds)
    };
    let at = resume;
    let mut agents = Vec::new();
    let mut restarts = Vec::new();
    let mut lost = Vec::new();
    for (agent, (original, state)) in plan.agents.iter().zip(states).enumerate() {
        if events.lost.contains(&agent) {
            lost.push(lost_agent(agent, original, state));
            continue;
        }
        let joined = replanned
            .iter()
            .position(|r| r.agent == agent)
            .zip(continuation)
            .map(|(index, continuation)| {
                let robot = &replanned[index];
                joined(original, robot, &continuation.agents[index], at)
            });
        match joined {
            Some((agent_plan, segment)) => {
                restarts.push(Restart {
                    agent,
                    segment,
                    late: late(agent),
                });
                agents.push(agent_plan);
            }
            None => {
                restarts.push(Restart {
                    agent,
                    segment: original.segments.len(),
                    late: 0.0,
                });
                agents.push(original.clone());
            }
        }
    }
    // Algorithm 2's estimate of the joined plan: the latest agent's (a kept plan keeps its own).
    let estimated_time = agents
        .iter()
        .map(|agent| agent.estimated_time)
        .fold(0.0, f64::max);
    let cluster_cost = continuation.map_or(plan.metrics.cluster_cost, |c| c.metrics.cluster_cost);
    let metrics = crate::plan::metrics::measured(scenario, &agents, estimated_time, cluster_cost);
    PlanFile {
        format: plan.format.clone(),
        version: REPLANNED_PLAN_VERSION,
        scenario: scenario.model().clone(),
        k: agents.len(),
        seed: plan.seed,
        preset: continuation.map_or(plan.preset, |c| c.preset),
        agents,
        metrics,
        timing: plan.timing,
        replan: Some(Replan {
            at: events.at,
            resumed: resume,
            original_k: plan.agents.len(),
            original_full_time: plan.metrics.full_time,
            restarts,
            lost,
            added: events.added.iter().map(|s| s.circle.id.clone()).collect(),
            removed: events.removed.clone(),
        }),
    }
}

/// A survivor's prefix up to its plan time `tau` and its continuation from `at`, and the index
/// of the first continuation segment.
fn joined(
    original: &AgentPlan,
    robot: &Replanned,
    continuation: &AgentPlan,
    at: f64,
) -> (AgentPlan, usize) {
    let state = &robot.state;
    let mut segments = prefix(&original.segments, state.tau);
    let first = segments.len();
    let role = robot.kind.role();
    let mut leading = true;
    for record in &continuation.segments {
        leading &= record.role() == SegmentRole::Start;
        segments.push(shifted(record, at, leading.then_some(role)));
    }
    // The visits of the prefix: those read, and the one the continuation goes on with.
    let kept: Vec<usize> = (0..original.visits.len())
        .filter(|&index| {
            state.read.contains(&index) || robot.kind == (StartKind::Visit { visit: index })
        })
        .collect();
    let mut visits: Vec<VisitRecord> = kept.iter().map(|&i| original.visits[i].clone()).collect();
    let mut start_visit = original.start_visit.clone();
    let restart_stay = continuation.start_visit.as_ref();
    let stay_record = match robot.kind {
        StartKind::Visit { visit } => kept
            .iter()
            .position(|&index| index == visit)
            .and_then(|at| visits.get_mut(at)),
        StartKind::StartCircle => start_visit.as_mut(),
        StartKind::Turn => None,
    };
    if let (Some(record), Some(stay)) = (stay_record, restart_stay) {
        if stay.data > 0.0 {
            // The transfer ends when the continuation's does (later than planned for a late
            // robot, whose node moved on meanwhile).
            record.download_time = stay.arrival + stay.download_time + at - record.arrival;
        }
        record.leave = stay.leave + at;
        record.loops = whole_turns(&segments, record, role);
    }
    let mut sequence: Vec<String> = visits.iter().map(|v| v.node.clone()).collect();
    visits.extend(continuation.visits.iter().map(|v| moved(v, at)));
    sequence.extend(continuation.sequence.iter().cloned());
    let agent_plan = AgentPlan {
        agent: original.agent,
        start: original.start.clone(),
        end: continuation.end.clone(),
        sequence,
        estimated_time: continuation.estimated_time + at,
        segments,
        start_visit,
        visits,
        end_visit: moved(&continuation.end_visit, at),
        t_full: continuation.t_full + at,
    };
    (agent_plan, first)
}

/// The full loops of a stay begun before the replan and left after it: the whole turns its
/// arcs (of role `role`, between arrival and leave) sweep, as the plan records them.
fn whole_turns(segments: &[SegmentRecord], record: &VisitRecord, role: SegmentRole) -> u32 {
    let slack = 1e-9 * record.leave.abs().max(1.0);
    let swept: f64 = segments
        .iter()
        .filter(|s| s.role() == role)
        .filter(|s| {
            s.start_time() >= record.arrival - slack && s.end_time() <= record.leave + slack
        })
        .map(|s| match *s {
            SegmentRecord::Arc { sweep, .. } => sweep.abs(),
            SegmentRecord::Line { .. } => 0.0,
        })
        .sum();
    // Whole turns, a turn short by rounding counting as whole.
    (swept / TAU + 1e-9).floor().max(0.0) as u32
}

/// `visit` with its times moved by `dt`.
fn moved(visit: &VisitRecord, dt: f64) -> VisitRecord {
    VisitRecord {
        arrival: visit.arrival + dt,
        leave: visit.leave + dt,
        ..visit.clone()
    }
}

/// A lost robot: what it drove up to the replan time and the data it had downloaded.
fn lost_agent(agent: usize, original: &AgentPlan, state: &AgentState) -> LostAgent {
    let mut lost_data: Vec<LostData> = state
        .read
        .iter()
        .map(|&visit| LostData {
            node: original.visits[visit].node.clone(),
            bytes: original.visits[visit].data,
            complete: true,
        })
        .collect();
    lost_data.extend(state.short.iter().map(|&(visit, bytes)| LostData {
        node: original.visits[visit].node.clone(),
        bytes,
        complete: false,
    }));
    if let Doing::Visit { visit, remaining } = state.doing
        && remaining > 0.0
    {
        let record = &original.visits[visit];
        lost_data.push(LostData {
            node: record.node.clone(),
            bytes: record.data - remaining,
            complete: false,
        });
    }
    if let Some(start) = &original.start_visit
        && state.start_read > 0.0
    {
        lost_data.insert(
            0,
            LostData {
                node: start.node.clone(),
                bytes: state.start_read,
                complete: state.start_read >= start.data,
            },
        );
    }
    LostAgent {
        agent,
        position: state.pose.position.to_array(),
        segments: prefix(&original.segments, state.tau),
        lost_data,
    }
}
