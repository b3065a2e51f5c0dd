//! Steps 2-3 of Algorithm 1 for one clustering, under either preset: every agent's route
//! planned (in parallel), re-sequenced when a node is out of radio range (`super::resequence`),
//! made to finish sooner (the improved preset, `super::tune`), separated
//! (`super::separation`), and recorded as the plan file's agents.

use datamule_aco_cluster::{Clustering, evaluate_routes};
use datamule_aco_dynamic::{
    DynamicError, PathPart, SubPath, SubPathProblem, TimedSegment, VisitReport,
};
use datamule_format::{AgentPlan, SegmentRecord, SegmentRole, VisitRecord};

use crate::error::PlanError;
use crate::plan::context::PlanContext;
use crate::plan::progress::Progress;

/// A planned team: Algorithm 2's view of its routes and the agents' plans.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Planned {
    /// The routes driven (after re-sequencing), with Algorithm 2's lengths and cost.
    pub clustering: Clustering,
    /// The plan file's agents, in start-node order.
    pub agents: Vec<AgentPlan>,
}

/// A team planned by [`plan_agents`], and its full time before the robots were separated.
pub(crate) struct PlannedTeam {
    /// The separated team.
    pub planned: Planned,
    /// The latest `t_full` of the sub-paths before separation, seconds.
    pub unseparated: f64,
}

/// Plans every route of `clustering` with `plan_route(agent, route)`, in parallel, collected in
/// agent order; a route with a node no waiting loop makes readable is re-sequenced
/// ([`crate::plan::resequence`]), and then the clustering's lengths and cost are those of the routes
/// driven.
/// With `finish_sooner` (the improved preset) each sub-path then takes the delays that make it
/// finish earlier ([`crate::plan::tune`]); last the team is separated.
pub(crate) fn plan_agents(
    context: &PlanContext<'_>,
    mut clustering: Clustering,
    progress: &(dyn Fn(Progress) + Sync),
    finish_sooner: bool,
    plan_route: impl Fn(usize, &[usize]) -> Result<SubPath, DynamicError> + Sync,
) -> Result<PlannedTeam, PlanError> {
    use rayon::prelude::*;
    let PlanContext {
        scenario,
        k,
        euclidean,
        team,
        ..
    } = context;
    let speed = scenario.robot().speed;
    let driven: Vec<(Vec<usize>, SubPath)> = clustering
        .routes
        .par_iter()
        .enumerate()
        .map(|(agent, route)| {
            progress(Progress::SubPath { agent, agents: *k });
            crate::plan::resequence::plan_resequencing(
                team,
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
        clustering = evaluate_routes(euclidean, &routes).map_err(PlanError::Cluster)?;
    }
    let planned: Vec<SubPath> = driven.into_iter().map(|(_, sub_path)| sub_path).collect();
    let problems: Vec<SubPathProblem> = clustering
        .routes
        .iter()
        .map(|route| team.sub_path(&route.nodes))
        .collect();
    let robot = scenario.robot();
    let room = crate::plan::buffers::JogRoom::new(scenario, team.hulls.index());
    let planned = match room.buffers {
        None => planned,
        Some(_) => planned
            .iter()
            .zip(&problems)
            .enumerate()
            .map(|(agent, (sub_path, problem))| {
                let none = datamule_team::Delays::none(sub_path.legs.len());
                crate::plan::separation::delayed(problem, sub_path, &none, room)
                    .map_err(|source| PlanError::TimeBuffer { agent, source })
            })
            .collect::<Result<Vec<_>, _>>()?,
    };
    let planned = if finish_sooner {
        crate::plan::tune::finish_all_sooner(scenario, &problems, planned, room)
    } else {
        planned
    };
    let unseparated = planned
        .iter()
        .map(|sub_path| sub_path.t_full)
        .fold(0.0, f64::max);
    let separated = crate::plan::separation::separate_sub_paths(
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
            let mut plan = agent_plan(agent, problem, sub_path, route.length / speed);
            if let Some(rule) = &room.buffers {
                let buffers = rule
                    .ledger(sub_path, room)
                    .into_iter()
                    .map(|leg| leg.buffer);
                let visits = plan.visits.iter_mut().chain([&mut plan.end_visit]);
                for (visit, buffer) in visits.zip(buffers) {
                    visit.buffer = Some(buffer);
                }
            }
            plan
        })
        .collect();
    Ok(PlannedTeam {
        planned: Planned { clustering, agents },
        unseparated,
    })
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
