//! The paper preset's plan (Algorithm 1 with the paper's parameters): Algorithm 2 on the
//! Euclidean matrix, then one Algorithm 5 run per route, re-sequenced and separated by
//! `super::agents::plan_agents`.

use datamule_aco_cluster::cluster_nodes;
use datamule_aco_dynamic::plan_sub_path;
use datamule_format::Preset;

use crate::error::PlanError;
use crate::plan::agents::{Planned, plan_agents};
use crate::plan::context::PlanContext;
use crate::plan::progress::Progress;
use crate::plan::work::check_cluster_work;

/// Steps 1-3 of Algorithm 1 with the paper's parameters.
pub(crate) fn paper_plan(
    context: &PlanContext<'_>,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Planned, PlanError> {
    progress(Progress::Clustering);
    let params = context.cluster_params(Preset::Paper);
    check_cluster_work(&params, context.n_prime, context.scenario.sensors().len())?;
    let clustering = cluster_nodes(&context.euclidean, &params).map_err(PlanError::Cluster)?;
    let team = plan_agents(context, clustering, progress, false, |agent, route| {
        let params = context.dynamic_params(Preset::Paper, agent);
        plan_sub_path(&context.team.sub_path(route), context.team.hulls, &params)
    })?;
    Ok(team.planned)
}
