//! The robots' own account of what they read (`--status`): it overrides the timetable's bytes
//! for the visits it names.

use datamule_format::{NodeRead, PlanFile};

use super::error::ReplanError;
use super::state::{AgentState, Doing};

/// Applies `status` to the robots' `states` (at their plan times).
///
/// A visit the timetable has complete but the status cuts short is dropped (its node read
/// again in full); the download under way continues with what the status leaves.
///
/// # Errors
/// [`ReplanError::Status`] naming the entry: a robot or node the plan does not have, more
/// bytes than the node holds, or a node the robot had not begun to read by the replan time.
pub(super) fn apply_status(
    plan: &PlanFile,
    states: &mut [AgentState],
    status: &[NodeRead],
) -> Result<(), ReplanError> {
    for (index, entry) in status.iter().enumerate() {
        let bad = |reason: String| ReplanError::Status {
            entry: index + 1,
            reason,
        };
        let (Some(agent), Some(state)) =
            (plan.agents.get(entry.agent), states.get_mut(entry.agent))
        else {
            return Err(bad(format!(
                "agent {} (robot {}): the plan has agents 0 to {}",
                entry.agent,
                entry.agent + 1,
                plan.agents.len().saturating_sub(1)
            )));
        };
        let Some(visit) = agent
            .visits
            .iter()
            .position(|v| v.node == entry.node && v.arrival <= state.tau)
        else {
            return Err(bad(format!(
                "robot {} had not begun to read node {} by the replan time in its plan",
                entry.agent + 1,
                entry.node
            )));
        };
        let data = agent.visits[visit].data;
        if !(entry.bytes.is_finite() && (0.0..=data).contains(&entry.bytes)) {
            return Err(bad(format!(
                "node {}: {} bytes read, but it holds {data} bytes",
                entry.node, entry.bytes
            )));
        }
        let complete = entry.bytes >= data;
        if let Some(at) = state.read.iter().position(|&v| v == visit) {
            if !complete {
                state.read.remove(at);
                state.carried -= data;
                state.short.push((visit, entry.bytes));
                // Waiting on that circle: it leaves it, and the node is read again later.
                if state.doing
                    == (Doing::Visit {
                        visit,
                        remaining: 0.0,
                    })
                {
                    state.doing = Doing::Driving;
                }
            }
        } else if let Doing::Visit {
            visit: under_way,
            remaining,
        } = state.doing
            && under_way == visit
        {
            state.carried += entry.bytes - (data - remaining);
            state.doing = Doing::Visit {
                visit,
                remaining: data - entry.bytes,
            };
            if complete {
                state.read.push(visit);
                state.read.sort_unstable();
            }
        }
    }
    Ok(())
}
