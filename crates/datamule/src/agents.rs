//! Steps 2-3 of Algorithm 1 for one clustering: every agent's route planned (in parallel),
//! re-sequenced when a node is out of radio range, made to finish sooner (the improved preset),
//! separated, and recorded as the plan file's agents; and the paper preset's plan.

use datamule_aco_cluster::{ClusterParams, Clustering, cluster_nodes, evaluate_routes};
use datamule_aco_dynamic::{
    DynamicError, PathPart, SubPath, SubPathProblem, TimedSegment, VisitReport, plan_sub_path,
};
use datamule_format::{AgentPlan, Preset, SegmentRecord, SegmentRole, VisitRecord};

use crate::error::PlanError;
use crate::params::{cluster_params, dynamic_params};
use crate::problem::{cluster_problem, team_problem};
use crate::progress::Progress;
use crate::scenario::Scenario;
use crate::selection::Planned;

/// The most candidate evaluations (cycles × teams × sensor nodes × candidate-list size) that
/// `plan` lets Algorithm 2 attempt without a time limit: about a few minutes on one core. The
/// paper scenario needs about 2·10^7; 1000 nodes with the paper's parameters would need 2·10^14.
pub const CLUSTER_WORK_LIMIT: f64 = 2e10;

/// Steps 1-3 of Algorithm 1 with the paper's parameters.
pub(crate) fn paper_plan(
    scenario: &Scenario,
    k: usize,
    seed: u64,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<(Clustering, Vec<AgentPlan>), PlanError> {
    let problem = cluster_problem(scenario, k)?;
    progress(Progress::Clustering);
    let params = cluster_params(scenario.solver(), Preset::Paper, seed);
    check_cluster_work(&params, problem.n_nodes(), scenario.sensors().len())?;
    let clustering = cluster_nodes(&problem, &params).map_err(PlanError::Cluster)?;
    let n_prime = problem.n_nodes();
    let team = team_problem(scenario, k);
    let separated = plan_agents(scenario, clustering, progress, false, |agent, route| {
        let params = dynamic_params(
            scenario,
            Preset::Paper,
            seed.wrapping_add(1 + agent as u64),
            n_prime,
        );
        plan_sub_path(&team.sub_path(route), team.hulls, &params)
    })?;
    Ok(separated.planned)
}

/// Plans every route of `clustering` with `plan_route(agent, route)`, in parallel, collected in
/// agent order; a route with a node no waiting loop makes readable is re-sequenced
/// ([`crate::resequence`]), and then the clustering's lengths and cost are those of the routes
/// driven.
/// With `finish_sooner` (the improved preset) each sub-path then takes the delays that make it
/// finish earlier ([`crate::tune`]); last the team is separated.
pub(crate) fn plan_agents(
    scenario: &Scenario,
    mut clustering: Clustering,
    progress: &(dyn Fn(Progress) + Sync),
    finish_sooner: bool,
    plan_route: impl Fn(usize, &[usize]) -> Result<SubPath, DynamicError> + Sync,
) -> Result<Separated, PlanError> {
    use rayon::prelude::*;
    let k = clustering.routes.len();
    let speed = scenario.robot().speed;
    let team = team_problem(scenario, k);
    let euclidean = cluster_problem(scenario, k)?;
    let driven: Vec<(Vec<usize>, SubPath)> = clustering
        .routes
        .par_iter()
        .enumerate()
        .map(|(agent, route)| {
            progress(Progress::SubPath { agent, agents: k });
            crate::resequence::plan_resequencing(
                &team,
                euclidean.distances(),
                &route.nodes,
                |nodes| plan_route(agent, nodes),
            )
            .map_err(|source| sub_path_error(agent, scenario.starts()[agent].id.clone(), source))
        })
        .collect::<Result<_, _>>()?;
    let routes: Vec<Vec<usize>> = driven.iter().map(|(route, _)| route.clone()).collect();
    if routes
        .iter()
        .zip(&clustering.routes)
        .any(|(a, b)| *a != b.nodes)
    {
        clustering = evaluate_routes(&euclidean, &routes).map_err(PlanError::Cluster)?;
    }
    let planned: Vec<SubPath> = driven.into_iter().map(|(_, sub_path)| sub_path).collect();
    let problems: Vec<SubPathProblem> = clustering
        .routes
        .iter()
        .map(|route| team.sub_path(&route.nodes))
        .collect();
    let robot = scenario.robot();
    let room = crate::separation::JogRoom::new(scenario, team.hulls.index());
    let planned = if finish_sooner {
        crate::tune::finish_all_sooner(scenario, &problems, planned, room)
    } else {
        planned
    };
    let unseparated = planned
        .iter()
        .map(|sub_path| sub_path.t_full)
        .fold(0.0, f64::max);
    let separated = crate::separation::separate_sub_paths(
        &problems,
        planned,
        robot.min_separation,
        robot.after_upload,
        room,
    )?;
    let agents = separated
        .iter()
        .zip(&problems)
        .zip(&clustering.routes)
        .enumerate()
        .map(|(agent, ((sub_path, problem), route))| {
            agent_plan(agent, problem, sub_path, route.length / speed)
        })
        .collect();
    Ok(Separated {
        planned: (clustering, agents),
        unseparated,
    })
}

/// A team planned by [`plan_agents`], and its full time before the robots were separated.
pub(crate) struct Separated {
    pub planned: Planned,
    /// The latest `t_full` of the sub-paths before separation, seconds.
    pub unseparated: f64,
}

/// The error of agent `agent`'s sub-path: [`PlanError::SearchTooLarge`] for a work limit
/// (with the scenario fields that set it), else [`PlanError::SubPath`].
fn sub_path_error(agent: usize, start: String, source: DynamicError) -> PlanError {
    match source {
        DynamicError::WorkLimit { search, .. } => PlanError::SearchTooLarge {
            agent,
            start,
            advice: if search == "algorithm 5" {
                "lower solver.dynamic.cycles or solver.dynamic.ants, or raise \
                 solver.dynamic.max_stays"
            } else {
                "use solver.dynamic.solver: auto (the exact search within a budget, then the \
                 colony) or raise solver.dynamic.max_stays"
            },
            cause: source,
        },
        source => PlanError::SubPath {
            agent,
            start,
            source,
        },
    }
}

/// Refuses Algorithm 2 runs whose estimated work exceeds [`CLUSTER_WORK_LIMIT`], so that `plan`
/// never hangs on a huge scenario.
pub(crate) fn check_cluster_work(
    params: &ClusterParams,
    n_prime: usize,
    sensors: usize,
) -> Result<(), PlanError> {
    let work = cluster_work(params, n_prime, sensors);
    if work > CLUSTER_WORK_LIMIT {
        return Err(PlanError::TooLarge {
            sensors,
            work,
            limit: CLUSTER_WORK_LIMIT,
        });
    }
    Ok(())
}

/// The estimated work of an Algorithm 2 run: cycles × teams × sensor nodes × candidate-list
/// size (candidate evaluations).
pub(crate) fn cluster_work(params: &ClusterParams, n_prime: usize, sensors: usize) -> f64 {
    let teams = datamule_aco_cluster::team_count(params, n_prime);
    let candidates = datamule_aco_cluster::candidate_count(params, sensors);
    params.cycles as f64 * teams as f64 * sensors as f64 * candidates as f64
}

// ---------------------------------------------------------------------------------------------

fn agent_plan(
    agent: usize,
    problem: &SubPathProblem,
    sub_path: &SubPath,
    estimated_time: f64,
) -> AgentPlan {
    let last_circle = problem.stops.len() + 1;
    let segments = sub_path
        .segments
        .iter()
        .map(|timed| segment_record(timed, last_circle))
        .collect();
    let visits = sub_path
        .visits
        .iter()
        .zip(&problem.stops)
        .map(|(report, stop)| visit_record(report, stop.data_bytes))
        .collect();
    AgentPlan {
        agent,
        start: problem.start.id.clone(),
        end: problem.end.id.clone(),
        sequence: problem.stops.iter().map(|s| s.id.clone()).collect(),
        estimated_time,
        segments,
        start_visit: Some(visit_record(
            &sub_path.start_visit,
            problem.start.data_bytes,
        )),
        visits,
        end_visit: visit_record(&sub_path.end_visit, problem.total_data()),
        t_full: sub_path.t_full,
    }
}

fn segment_record(timed: &TimedSegment, last_circle: usize) -> SegmentRecord {
    let role = match timed.part {
        PathPart::OnCircle { circle: 0 } => SegmentRole::Start,
        PathPart::OnCircle { circle } if circle == last_circle => SegmentRole::Upload,
        PathPart::OnCircle { .. } => SegmentRole::Visit,
        PathPart::Jog { .. } => SegmentRole::Jog,
        PathPart::Leg { .. } => match timed.segment {
            datamule_geometry::Segment::Line(_) => SegmentRole::Travel,
            datamule_geometry::Segment::Arc(_) => SegmentRole::Obstacle,
        },
    };
    crate::record::segment_record(&timed.segment, role, timed.start_time, timed.end_time)
}

fn visit_record(report: &VisitReport, data: f64) -> VisitRecord {
    VisitRecord {
        node: report.id.clone(),
        arrival: report.arrival_time,
        leave: report.leave_time,
        arrival_angle: report.arrival_angle,
        distance: report.distance,
        zone: report.zone.unwrap_or(0),
        rate: report.rate,
        data,
        download_time: report.download_time,
        loops: report.loops,
        buffer: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{GenerateParams, generate};

    fn scenario_with(nodes: usize) -> Scenario {
        let file = generate(&GenerateParams::new(nodes, 0, 2).seed(1).field_size(2000.0))
            .expect("generated");
        Scenario::from_file_model(file).expect("valid")
    }

    #[test]
    fn refuses_a_paper_preset_run_that_would_not_finish() {
        let scenario = scenario_with(1000);
        let params = cluster_params(scenario.solver(), Preset::Paper, 0);
        let n_prime = 2 + 1000 + scenario.end_nodes().len();
        let error = check_cluster_work(&params, n_prime, 1000).unwrap_err();
        assert!(matches!(error, PlanError::TooLarge { sensors: 1000, .. }));
        let message = error.to_string();
        assert!(message.contains("1000 sensor nodes"), "{message}");
        assert!(message.contains("solver.cluster.cycles"), "{message}");
        // Capping the teams and the candidate lists brings it back in.
        let capped = params.clone().max_teams(Some(20)).max_candidates(Some(20));
        assert!(check_cluster_work(&capped, n_prime, 1000).is_ok());
    }

    #[test]
    fn the_work_advice_names_fields_the_scenario_format_accepts_and_they_help() {
        let mut scenario = scenario_with(1000);
        let params = cluster_params(scenario.solver(), Preset::Paper, 0);
        let n_prime = 2 + 1000 + scenario.end_nodes().len();
        let message = check_cluster_work(&params, n_prime, 1000)
            .unwrap_err()
            .to_string();
        let advised: Vec<&str> = message
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter_map(|word| word.strip_prefix("solver.cluster."))
            .collect();
        assert!(advised.len() >= 2, "{message}");
        let mut model = scenario.model().clone();
        for field in &advised {
            let value = if *field == "candidate_fraction" {
                "0.02"
            } else {
                "20"
            };
            let text = format!(
                "(field: (width: 10.0, height: 10.0), agents: [], end_nodes: [], sensors: [], \
                 solver: (cluster: ({field}: {value})))"
            );
            let parsed = datamule_format::ScenarioFile::from_ron_str(&text, "advice.ron");
            assert!(parsed.is_ok(), "`{field}` from the advice: {parsed:?}");
            let cluster = parsed.expect("parsed").solver.cluster;
            model.solver.cluster.cycles = model.solver.cluster.cycles.or(cluster.cycles);
            model.solver.cluster.teams = model.solver.cluster.teams.or(cluster.teams);
            model.solver.cluster.candidate_fraction = model
                .solver
                .cluster
                .candidate_fraction
                .or(cluster.candidate_fraction);
        }
        // Following the advice (all but the cycles) brings the run within the limit.
        model.solver.cluster.cycles = None;
        scenario = Scenario::from_file_model(model).expect("valid");
        let params = cluster_params(scenario.solver(), Preset::Paper, 0);
        assert!(check_cluster_work(&params, n_prime, 1000).is_ok());
    }

    #[test]
    fn lets_the_paper_scenario_run() {
        let scenario =
            Scenario::from_ron_str(include_str!("../../../scenarios/paper.ron")).expect("valid");
        let params = cluster_params(scenario.solver(), Preset::Paper, 0);
        assert!(check_cluster_work(&params, 46, scenario.sensors().len()).is_ok());
    }
}
