//! One route of an improved plan planned with Algorithms 3-5 ([`plan_route`]), with the leg
//! caches every route of the plan shares ([`RouteLegs`]).

use datamule_aco_dynamic::{
    AlternativeParams, DynamicError, DynamicParams, LegCache, SubPath, TeamProblem,
    plan_sub_path_with_legs, time_sub_path_with_legs,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::plan::metrics::at_most;
use crate::problem::top_priority_completion;
use crate::scenario::Scenario;

/// The leg caches ([`LegCache`]) of one improved plan: the alternatives of Algorithms 3-5 and
/// those of the route timer, shared by every route [`plan_route`] plans for it.
#[derive(Debug)]
pub(crate) struct RouteLegs {
    planned: LegCache,
    timed: LegCache,
}

impl RouteLegs {
    /// Caches for Algorithms 3-5's alternatives `planned` and for the `timed` alternatives
    /// that the route timer's choices index ([`super::ImprovedClustering::alternatives`]).
    pub(crate) fn new(planned: AlternativeParams, timed: AlternativeParams) -> Self {
        RouteLegs {
            planned: LegCache::new(planned),
            timed: LegCache::new(timed),
        }
    }
}

/// Plans one route (`[start, sensors..., end]` in the node indexing of `team`, which
/// [`crate::problem::team_problem`] builds from `scenario`) with Algorithms 3-5 under `params` (with the
/// alternatives of `legs`) and, if `timed` gives the timer's choice for it, also walks that
/// choice; returns the sub-path with the smaller `t_full` (the colony's on ties), but one that
/// reads the route's top-priority nodes by `priority_cap` first if only one of them does.
///
/// # Errors
/// As [`datamule_aco_dynamic::plan_sub_path`], when the colony fails and there is no timed
/// choice to fall back on.
pub(crate) fn plan_route(
    scenario: &Scenario,
    team: &TeamProblem<'_>,
    route: &[usize],
    params: &DynamicParams,
    timed: Option<&[usize]>,
    legs: &RouteLegs,
    priority_cap: Option<f64>,
) -> Result<SubPath, DynamicError> {
    let problem = team.sub_path(route);
    let params = params.alternatives(*legs.planned.params());
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let planned = plan_sub_path_with_legs(&mut rng, &problem, team.hulls, &params, &legs.planned);
    let timed = timed
        .and_then(|choice| time_sub_path_with_legs(&problem, team.hulls, &legs.timed, choice).ok());
    let on_time = |sub_path: &SubPath| {
        let top = top_priority_completion(
            scenario,
            sub_path
                .visits
                .iter()
                .map(|visit| (visit.id.as_str(), visit.arrival_time + visit.download_time)),
        );
        priority_cap.is_none_or(|cap| at_most(top, cap))
    };
    match (planned, timed) {
        (Ok(planned), Some(timed))
            if (on_time(&timed), -timed.t_full) > (on_time(&planned), -planned.t_full) =>
        {
            Ok(timed)
        }
        (Ok(planned), _) => Ok(planned),
        (Err(_), Some(timed)) => Ok(timed),
        (Err(error), None) => Err(error),
    }
}
