//! The paper's measurements of a plan (§4): the full collection time, the time by which every
//! top-priority node has been read, the visits per transmission zone, and Algorithm 2's
//! estimate and cost.

use datamule_aco_cluster::Clustering;
use datamule_format::{AgentPlan, Metrics, VisitRecord};

use crate::problem::top_priority_completion;
use crate::scenario::Scenario;

/// Two plan times within this relative difference are equal: the improved preset's comparisons
/// (the never-worse rule, the priority cap, "did separation delay it") use it so that rounding
/// in the last digits never decides.
pub(crate) const RELATIVE_TIME_TIE: f64 = 1e-9;

/// Whether time `a` is at most `b`, up to [`RELATIVE_TIME_TIE`].
pub(crate) fn at_most(a: f64, b: f64) -> bool {
    a <= b * (1.0 + RELATIVE_TIME_TIE)
}

/// The plan file's metrics of `agents`, planned from `clustering` on `scenario`.
pub(crate) fn metrics(
    scenario: &Scenario,
    clustering: &Clustering,
    agents: &[AgentPlan],
) -> Metrics {
    let speed = scenario.robot().speed;
    let estimated_time = clustering
        .routes
        .iter()
        .map(|r| r.length / speed)
        .fold(0.0, f64::max);
    measured(scenario, agents, estimated_time, clustering.cost)
}

/// The metrics of `agents` on `scenario`, with Algorithm 2's estimate and cost as given (a
/// replanned plan takes them from its continuation's clustering).
pub(crate) fn measured(
    scenario: &Scenario,
    agents: &[AgentPlan],
    estimated_time: f64,
    cluster_cost: f64,
) -> Metrics {
    let full_time = full_time(agents);
    let top_priority = scenario.top_priority().unwrap_or(1);
    let priority_time = priority_time(scenario, agents);
    let zones = usize::from(scenario.rate().zones());
    let zone_counts = count_zones(zones, agents.iter().flat_map(|a| &a.visits));
    let start_zone_counts =
        count_zones(zones, agents.iter().filter_map(|a| a.start_visit.as_ref()));
    let end_zone_counts = count_zones(zones, agents.iter().map(|a| &a.end_visit));
    Metrics {
        full_time,
        top_priority,
        priority_time,
        zone_counts,
        start_zone_counts,
        end_zone_counts,
        estimated_time,
        cluster_cost,
        min_separation: super::separation::min_separation(agents, scenario.robot().after_upload),
        timing_margin: Some(super::margin::timing_margin(scenario, agents, full_time)),
    }
}

/// Visits per zone: entry `z - 1` counts zone `z`; visits without a zone are not counted.
fn count_zones<'a>(zones: usize, visits: impl IntoIterator<Item = &'a VisitRecord>) -> Vec<u32> {
    let mut counts = vec![0u32; zones];
    for visit in visits {
        if visit.zone >= 1
            && let Some(count) = counts.get_mut(usize::from(visit.zone) - 1)
        {
            *count += 1;
        }
    }
    counts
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
