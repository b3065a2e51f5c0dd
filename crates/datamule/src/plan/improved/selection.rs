//! Which plan the improved preset returns: of its planned and separated finalists, the best
//! one that is at least as good as the paper preset's plan in both full time and top-priority
//! time (or in full time alone, [`NeverWorseIn::FullTime`]), else the paper preset's plan (the
//! never-worse rule, `docs/model.md`).

use datamule_format::{AgentPlan, NeverWorseIn};

use crate::error::PlanError;
use crate::plan::agents::Planned;
use crate::plan::metrics::{at_most, full_time, priority_time};
use crate::scenario::Scenario;

/// Of the planned finalists no worse than the paper preset's plan in what the scenario's
/// [`rule`] names ([`no_worse`]; all when there is no paper plan), the one with the least full time, then
/// top-priority time (the earlier on ties); the paper preset's plan when none is; the first
/// finalist's error when every finalist failed and there is no paper plan.
pub(crate) fn best_of(
    scenario: &Scenario,
    mut finalists: Vec<Result<Planned, PlanError>>,
    paper: Option<Planned>,
) -> Result<Planned, PlanError> {
    let chosen = best_index(
        scenario,
        finalists
            .iter()
            .map(|finalist| finalist.as_ref().ok().map(|plan| plan.agents.as_slice())),
        paper.as_ref().map(|paper| paper.agents.as_slice()),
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
    let rule = rule(scenario);
    let bar = paper.map(|paper| times(scenario, paper));
    let mut best: Option<((f64, f64), usize)> = None;
    for (index, agents) in finalists.into_iter().enumerate() {
        let Some(agents) = agents else { continue };
        let times = times(scenario, agents);
        if bar.is_some_and(|bar| !no_worse(times, bar, rule)) {
            continue;
        }
        if best.is_none_or(|(best, _)| times < best) {
            best = Some((times, index));
        }
    }
    best.map(|(_, index)| index)
}

/// What the improved preset's plan must not be worse in than the paper preset's: the
/// scenario's `solver.never_worse_in`, both times unless it says otherwise.
pub(crate) fn rule(scenario: &Scenario) -> NeverWorseIn {
    scenario.solver().never_worse_in.unwrap_or_default()
}

/// Whether `ours` is at least as good as `theirs` in both full time and top-priority time (up
/// to a relative `1e-9`).
#[cfg(test)]
pub(crate) fn dominates(scenario: &Scenario, ours: &[AgentPlan], theirs: &[AgentPlan]) -> bool {
    no_worse(
        times(scenario, ours),
        times(scenario, theirs),
        NeverWorseIn::FullAndPriority,
    )
}

/// `(full time, top-priority time)` of a plan, seconds.
fn times(scenario: &Scenario, agents: &[AgentPlan]) -> (f64, f64) {
    (full_time(agents), priority_time(scenario, agents))
}

/// Whether times `ours` are at most `theirs` (up to a relative `1e-9`) in both parts, or in
/// the full time alone under [`NeverWorseIn::FullTime`].
fn no_worse(ours: (f64, f64), theirs: (f64, f64), rule: NeverWorseIn) -> bool {
    at_most(ours.0, theirs.0) && (rule == NeverWorseIn::FullTime || at_most(ours.1, theirs.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_names_what_may_not_be_worse() {
        let paper = (100.0, 50.0);
        // Shorter but later on the top-priority nodes: only the full-time rule takes it.
        let later = (90.0, 60.0);
        assert!(!no_worse(later, paper, NeverWorseIn::FullAndPriority));
        assert!(no_worse(later, paper, NeverWorseIn::FullTime));
        // Longer is refused by both; equal (to 1e-9) is taken by both.
        let longer = (101.0, 40.0);
        assert!(!no_worse(longer, paper, NeverWorseIn::FullAndPriority));
        assert!(!no_worse(longer, paper, NeverWorseIn::FullTime));
        let equal = (100.0 * (1.0 + 1e-10), 50.0);
        assert!(no_worse(equal, paper, NeverWorseIn::FullAndPriority));
        assert!(no_worse(equal, paper, NeverWorseIn::FullTime));
    }
}
