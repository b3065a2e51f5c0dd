//! Which plan the improved preset returns: of its planned and separated finalists, the best
//! one that is at least as good as the paper preset's plan in both full time and top-priority
//! time, else the paper preset's plan (the never-worse rule, `docs/model.md`).

use datamule_aco_cluster::Clustering;
use datamule_format::AgentPlan;

use crate::error::PlanError;
use crate::problem::top_priority_completion;
use crate::scenario::Scenario;

/// A planned team: Algorithm 2's view of its routes and the agents' plans.
pub(crate) type Planned = (Clustering, Vec<AgentPlan>);

/// Of the planned finalists no worse than the paper preset's plan in both times ([`no_worse`]; all
/// when there is none), the one with the least full time, then top-priority time (the earlier
/// on ties); the paper preset's plan when none does; the first finalist's error when every
/// finalist failed and there is no paper plan.
pub(crate) fn best_of(
    scenario: &Scenario,
    mut finalists: Vec<Result<Planned, PlanError>>,
    paper: Option<Planned>,
) -> Result<Planned, PlanError> {
    let chosen = best_index(
        scenario,
        finalists
            .iter()
            .map(|finalist| finalist.as_ref().ok().map(|plan| plan.1.as_slice())),
        paper.as_ref().map(|paper| paper.1.as_slice()),
    );
    match (chosen, paper) {
        (Some(index), _) => finalists.swap_remove(index),
        (None, Some(paper)) => Ok(paper),
        (None, None) => finalists
            .into_iter()
            .find_map(Result::err)
            // No finalists at all (the search always hands on one).
            .map_or(Err(PlanError::NoAgents), Err),
    }
}

/// The index of the finalist [`best_of`] chooses among `finalists` (the agents' plans, `None`
/// for one that failed), `None` when it chooses the paper preset's plan or there is none.
pub(crate) fn best_index<'a>(
    scenario: &Scenario,
    finalists: impl IntoIterator<Item = Option<&'a [AgentPlan]>>,
    paper: Option<&[AgentPlan]>,
) -> Option<usize> {
    let bar = paper.map(|paper| times(scenario, paper));
    let mut best: Option<((f64, f64), usize)> = None;
    for (index, agents) in finalists.into_iter().enumerate() {
        let Some(agents) = agents else { continue };
        let times = times(scenario, agents);
        if bar.is_some_and(|bar| !no_worse(times, bar)) {
            continue;
        }
        if best.is_none_or(|(best, _)| times < best) {
            best = Some((times, index));
        }
    }
    best.map(|(_, index)| index)
}

/// Whether `ours` is at least as good as `theirs` in both full time and top-priority time (up
/// to a relative `1e-9`).
#[cfg(test)]
pub(crate) fn dominates(scenario: &Scenario, ours: &[AgentPlan], theirs: &[AgentPlan]) -> bool {
    no_worse(times(scenario, ours), times(scenario, theirs))
}

/// `(full time, top-priority time)` of a plan, seconds.
fn times(scenario: &Scenario, agents: &[AgentPlan]) -> (f64, f64) {
    (full_time(agents), priority_time(scenario, agents))
}

/// Whether times `ours` are at most `theirs` in both parts (up to a relative `1e-9`).
fn no_worse(ours: (f64, f64), theirs: (f64, f64)) -> bool {
    let at_most = |a: f64, b: f64| a <= b * (1.0 + 1e-9);
    at_most(ours.0, theirs.0) && at_most(ours.1, theirs.1)
}

/// When every top-priority node has been read (the latest end of their downloads), seconds.
pub(crate) fn priority_time(scenario: &Scenario, agents: &[AgentPlan]) -> f64 {
    top_priority_completion(
        scenario,
        agents
            .iter()
            .flat_map(|a| &a.visits)
            .map(|visit| (visit.node.as_str(), visit.arrival + visit.download_time)),
    )
}

/// The plan's full collection time: the latest agent's `t_full`, seconds.
pub(crate) fn full_time(agents: &[AgentPlan]) -> f64 {
    agents.iter().map(|a| a.t_full).fold(0.0, f64::max)
}
