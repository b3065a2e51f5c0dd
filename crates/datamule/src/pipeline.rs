//! Algorithm 1 as one call: a scenario and a number of agents in, a [`PlanFile`] out.
//!
//! 1. Algorithm 2 (`datamule-aco-cluster`) clusters the sensor nodes into `k` visiting sequences
//!    on the Euclidean distances between circle centres (paper §3.1).
//! 2. Algorithms 3-5 (`datamule-aco-dynamic`) turn every sequence into a timed, smooth,
//!    collision-free sub-path around the safety hulls (paper §3.2).
//! 3. The paper's measurements (§4) are taken: the full collection time, the time by which every
//!    top-priority node has been read, and the visits per transmission zone.

use datamule_aco_cluster::{ClusterParams, Clustering, cluster_nodes, evaluate_routes};
use datamule_aco_dynamic::{
    DynamicError, PathPart, SubPath, SubPathProblem, TimedSegment, VisitReport, plan_sub_path,
};

use crate::problem::{check_counts, team_problem};
use crate::scenario::Scenario;
use crate::selection::{best_of, full_time, priority_time};
use datamule_format::Preset;
use datamule_format::{
    AgentPlan, Metrics, PLAN_FORMAT, PLAN_VERSION, PlanFile, SegmentRecord, SegmentRole,
    VisitRecord,
};

pub use crate::error::PlanError;
pub use crate::params::{cluster_params, dynamic_params};
pub use crate::problem::cluster_problem;

/// The most candidate evaluations (cycles × teams × sensor nodes × candidate-list size) that
/// `plan` lets Algorithm 2 attempt without a time limit: about a few minutes on one core. The
/// paper scenario needs about 2·10^7; 1000 nodes with the paper's parameters would need 2·10^14.
pub const CLUSTER_WORK_LIMIT: f64 = 2e10;

/// What to plan: the number of agents, the seed and the preset.
///
/// # Examples
/// ```
/// use datamule::{PlanOptions, Preset};
/// let options = PlanOptions::new(3).seed(7).preset(Preset::Improved);
/// assert_eq!((options.k, options.seed, options.preset), (3, 7, Preset::Improved));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanOptions {
    /// The number of agents `k`; the scenario's first `k` start nodes are used.
    pub k: usize,
    /// The seed of both colonies (default 0; the CLI passes the scenario's seed unless told).
    pub seed: u64,
    /// The parameter preset (default [`Preset::Paper`]).
    pub preset: Preset,
    /// Whether the improved preset may add waiting loops and S-jogs that make a robot finish
    /// sooner (`docs/model.md`, delays for speed; default `true`; the paper preset never does).
    /// The exact optimum's model has no such delays: `false` keeps the plans inside it.
    pub delays_for_speed: bool,
}

/// How far a planning run has got, for progress bars.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Algorithm 2 is about to run.
    Clustering,
    /// The improved preset: the paper preset's plan (its reference) is about to be made.
    Reference,
    /// The improved preset's search on the route timer has spent `permille` thousandths of its
    /// stay budget (rising; 1000 when the search ends, which may be before the budget is spent).
    Search {
        /// Share of the budget spent, 0 to 1000.
        permille: u32,
    },
    /// The sub-path of agent `agent` (0-based) of `agents` is about to be planned.
    SubPath {
        /// The agent index.
        agent: usize,
        /// The number of agents.
        agents: usize,
    },
    /// The plan is complete.
    Done,
}

impl PlanOptions {
    /// Options for `k` agents with seed 0 and the paper preset.
    pub fn new(k: usize) -> Self {
        PlanOptions {
            k,
            seed: 0,
            preset: Preset::Paper,
            delays_for_speed: true,
        }
    }

    /// Sets the seed (default 0).
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the preset (default [`Preset::Paper`]).
    pub fn preset(mut self, preset: Preset) -> Self {
        self.preset = preset;
        self
    }

    /// Sets [`PlanOptions::delays_for_speed`] (default `true`).
    pub fn delays_for_speed(mut self, allowed: bool) -> Self {
        self.delays_for_speed = allowed;
        self
    }
}

/// Plans `options.k` agents on `scenario` (Algorithm 1).
///
/// # Errors
/// [`PlanError::NoAgents`], [`PlanError::NotEnoughStarts`], [`PlanError::TooManyAgents`],
/// [`PlanError::Cluster`], [`PlanError::SubPath`].
pub fn plan(scenario: &Scenario, options: &PlanOptions) -> Result<PlanFile, PlanError> {
    plan_with_progress(scenario, options, &|_| {})
}

/// [`plan`], reporting progress to `progress` (called from the worker threads that plan the
/// agents' sub-paths, hence `Sync`).
///
/// # Errors
/// As [`plan`].
///
/// # Algorithm
/// 1. Build the clustering problem: start nodes `0..k`, sensors `k..k+n`, end nodes after,
///    Euclidean distances between circle centres, `v` and `r1` from the scenario.
/// 2. Run Algorithm 2 with [`cluster_params`].
/// 3. For each route, build the sub-path problem (start circle and angle, sensor stops with
///    their motion and data, the chosen end node) and run Algorithms 3-5 with
///    [`dynamic_params`] (agent `l` seeded with `seed + 1 + l`). The agents are independent,
///    so they are planned in parallel (rayon); each has its own seed and the results are
///    collected in agent order, so the plan does not depend on the number of threads.
/// 4. Record segments, visits and `t_full`; take the metrics.
///
/// With [`Preset::Improved`], steps 1-3 are [`crate::improve::improved_clustering`]
/// (obstacle-aware matrix, time-dependent local search) and [`crate::improve::plan_route`]
/// (per agent, the better of the colony's and the local search's choice of alternatives),
/// with the paper preset's plan for the same seed as a reference: its sequences are one start
/// of the local search, its top-priority time caps the search's; the search's finalists
/// ([`crate::improve::improved_finalists`]) are each planned and separated, and the one with
/// the least full time among those at least as good as the reference in both full time and
/// top-priority time is returned, else the paper preset's plan (see [`crate::improve`]).
pub fn plan_with_progress(
    scenario: &Scenario,
    options: &PlanOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<PlanFile, PlanError> {
    let k = options.k;
    let (clustering, agents) = match options.preset {
        Preset::Paper => paper_plan(scenario, k, options.seed, progress)?,
        Preset::Improved => improved_plan(
            scenario,
            k,
            options.seed,
            &crate::improve::ImproveParams::new(),
            options.delays_for_speed,
            progress,
        )?,
    };
    let metrics = metrics(scenario, &clustering, &agents);
    progress(Progress::Done);
    Ok(PlanFile {
        format: PLAN_FORMAT.to_string(),
        version: PLAN_VERSION,
        scenario: scenario.model().clone(),
        k,
        seed: options.seed,
        preset: options.preset,
        agents,
        metrics,
    })
}

/// Steps 1-3 of Algorithm 1 with the paper's parameters.
fn paper_plan(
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
    plan_agents(scenario, clustering, progress, false, |agent, route| {
        let params = dynamic_params(
            scenario,
            Preset::Paper,
            seed.wrapping_add(1 + agent as u64),
            n_prime,
        );
        plan_sub_path(&team.sub_path(route), team.hulls, &params)
    })
}

/// Steps 1-3 of Algorithm 1 with the improved preset, never worse than [`paper_plan`]: every
/// finalist of the search planned and separated, chosen by [`best_of`].
fn improved_plan(
    scenario: &Scenario,
    k: usize,
    seed: u64,
    improve: &crate::improve::ImproveParams,
    delays_for_speed: bool,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<(Clustering, Vec<AgentPlan>), PlanError> {
    check_counts(scenario, k)?;
    progress(Progress::Clustering);
    let n_prime = k + scenario.sensors().len() + scenario.end_nodes().len();
    let params = cluster_params(scenario.solver(), Preset::Improved, seed);
    check_cluster_work(&params, n_prime, scenario.sensors().len())?;
    // The reference: the paper preset's plan, when it is cheap enough.
    let paper_params = cluster_params(scenario.solver(), Preset::Paper, seed);
    let paper = (cluster_work(&paper_params, n_prime, scenario.sensors().len())
        <= improve.reference_work_limit)
        .then(|| {
            progress(Progress::Reference);
            paper_plan(scenario, k, seed, &|_| {}).ok()
        })
        .flatten();
    let reference = paper
        .as_ref()
        .map(|(clustering, agents)| crate::improve::Reference {
            routes: clustering.routes.iter().map(|r| r.nodes.clone()).collect(),
            priority_time: priority_time(scenario, agents),
        });
    let mut finalists = crate::improve::improved_finalists(
        scenario,
        k,
        seed,
        improve,
        reference.as_ref(),
        &|permille| progress(Progress::Search { permille }),
    )?;
    let cap = reference.as_ref().map(|r| r.priority_time);
    // Small fields: the exact optimum's team (under the cap) too.
    finalists.extend(crate::exact::exact_finalist(scenario, k, cap));
    let team = team_problem(scenario, k);
    // Only the search's finalists carry the timer's choices; they come first and share one
    // timer's alternatives.
    let legs = crate::improve::RouteLegs::new(
        &dynamic_params(scenario, Preset::Improved, seed, n_prime).alternatives,
        crate::improve::uses_visibility(scenario, improve),
        finalists[0].alternatives,
    );
    // Every finalist planned and separated (in parallel, collected in order); only the first
    // reports its sub-paths.
    use rayon::prelude::*;
    let silent = |_: Progress| {};
    let planned: Vec<Result<(Clustering, Vec<AgentPlan>), PlanError>> = finalists
        .par_iter()
        .enumerate()
        .map(|(index, found)| {
            let progress: &(dyn Fn(Progress) + Sync) = if index == 0 { progress } else { &silent };
            // The improved routes carry the route timer's estimate (`t_full · v`) and cost in
            // seconds; the plan records Algorithm 2's Euclidean estimate and `J` for them, as
            // the paper preset does, so `estimated_time` and `cluster_cost` mean the same under
            // both presets.
            let routes: Vec<Vec<usize>> = found
                .clustering
                .routes
                .iter()
                .map(|r| r.nodes.clone())
                .collect();
            let clustering = euclidean_clustering(scenario, k, &routes)?;
            plan_agents(
                scenario,
                clustering,
                progress,
                delays_for_speed,
                |agent, route| {
                    let params = dynamic_params(
                        scenario,
                        Preset::Improved,
                        seed.wrapping_add(1 + agent as u64),
                        n_prime,
                    );
                    // The route timer's choice of alternatives fits only the route it timed.
                    let timed = found.choices[agent]
                        .as_deref()
                        .filter(|_| route == routes[agent].as_slice());
                    crate::improve::plan_route(scenario, &team, route, &params, timed, &legs, cap)
                },
            )
        })
        .collect();
    best_of(scenario, planned, paper)
}

/// Algorithm 2's Euclidean lengths `L_s`, priority terms and `J` (Eqs. 10-11) of `routes`.
fn euclidean_clustering(
    scenario: &Scenario,
    k: usize,
    routes: &[Vec<usize>],
) -> Result<Clustering, PlanError> {
    let problem = cluster_problem(scenario, k)?;
    evaluate_routes(&problem, routes).map_err(PlanError::Cluster)
}

/// Plans every route of `clustering` with `plan_route(agent, route)`, in parallel, collected in
/// agent order; a route with a node no waiting loop makes readable is re-sequenced
/// ([`crate::resequence`]), and then the clustering's lengths and cost are those of the routes
/// driven.
/// With `finish_sooner` (the improved preset) each sub-path then takes the delays that make it
/// finish earlier ([`crate::tune`]); last the team is separated.
fn plan_agents(
    scenario: &Scenario,
    mut clustering: Clustering,
    progress: &(dyn Fn(Progress) + Sync),
    finish_sooner: bool,
    plan_route: impl Fn(usize, &[usize]) -> Result<SubPath, DynamicError> + Sync,
) -> Result<(Clustering, Vec<AgentPlan>), PlanError> {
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
    Ok((clustering, agents))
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
fn check_cluster_work(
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
fn cluster_work(params: &ClusterParams, n_prime: usize, sensors: usize) -> f64 {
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
    }
}

fn metrics(scenario: &Scenario, clustering: &Clustering, agents: &[AgentPlan]) -> Metrics {
    let speed = scenario.robot().speed;
    let full_time = full_time(agents);
    let top_priority = scenario.top_priority().unwrap_or(1);
    let priority_time = priority_time(scenario, agents);
    let zones = usize::from(scenario.rate().zones());
    let zone_counts = count_zones(zones, agents.iter().flat_map(|a| &a.visits));
    let start_zone_counts =
        count_zones(zones, agents.iter().filter_map(|a| a.start_visit.as_ref()));
    let end_zone_counts = count_zones(zones, agents.iter().map(|a| &a.end_visit));
    let estimated_time = clustering
        .routes
        .iter()
        .map(|r| r.length / speed)
        .fold(0.0, f64::max);
    Metrics {
        full_time,
        top_priority,
        priority_time,
        zone_counts,
        start_zone_counts,
        end_zone_counts,
        estimated_time,
        cluster_cost: clustering.cost,
        min_separation: crate::separation::min_separation(agents, scenario.robot().after_upload),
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

    #[test]
    fn improved_is_never_worse_than_paper_in_full_or_top_priority_time() {
        for seed in 0..6 {
            let mut file = generate(&GenerateParams::new(10, 4, 3).seed(seed).field_size(150.0))
                .expect("generated");
            file.solver.cluster.cycles = Some(20);
            file.solver.dynamic.cycles = Some(5);
            let scenario = Scenario::from_file_model(file).expect("valid");
            let paper = paper_plan(&scenario, 3, seed, &|_| {}).expect("paper plans");
            let params = crate::improve::ImproveParams::new();
            let improved =
                improved_plan(&scenario, 3, seed, &params, true, &|_| {}).expect("improved plans");
            assert!(
                crate::selection::dominates(&scenario, &improved.1, &paper.1),
                "seed {seed}"
            );
            if improved.1 == paper.1 {
                continue;
            }
            // The selection: a plan that does not dominate the reference gives way to it.
            let swapped = best_of(&scenario, vec![Ok(paper.clone())], Some(improved.clone()));
            assert_eq!(swapped.expect("a plan").1, improved.1, "seed {seed}");
            let failed = vec![Err(PlanError::NoAgents)];
            let chosen = best_of(&scenario, failed, Some(paper.clone()));
            assert_eq!(chosen.expect("a plan").1, paper.1);
            // Of finalists that both dominate it, the one with the lesser (full, top-priority)
            // time, the earlier on ties.
            let times = |plan: &[AgentPlan]| (full_time(plan), priority_time(&scenario, plan));
            let both = vec![Ok(paper.clone()), Ok(improved.clone())];
            let chosen = best_of(&scenario, both, Some(paper.clone())).expect("a plan");
            let expected = if times(&improved.1) < times(&paper.1) {
                &improved.1
            } else {
                &paper.1
            };
            assert_eq!(&chosen.1, expected, "seed {seed}");
        }
    }

    #[test]
    fn the_improved_preset_reports_its_reference_and_search() {
        let mut file =
            generate(&GenerateParams::new(10, 3, 2).seed(1).field_size(150.0)).expect("generated");
        file.solver.cluster.cycles = Some(20);
        file.solver.dynamic.cycles = Some(5);
        let scenario = Scenario::from_file_model(file).expect("valid");
        let events = std::sync::Mutex::new(Vec::new());
        let options = PlanOptions::new(2).seed(1).preset(Preset::Improved);
        plan_with_progress(&scenario, &options, &|event| {
            events.lock().expect("not poisoned").push(event);
        })
        .expect("plans");
        let events = events.into_inner().expect("not poisoned");
        let position = |wanted: fn(&Progress) -> bool| events.iter().position(wanted);
        let reference = position(|e| matches!(e, Progress::Reference)).expect("a reference");
        let search = position(|e| matches!(e, Progress::Search { .. })).expect("a search");
        let sub_path = position(|e| matches!(e, Progress::SubPath { .. })).expect("sub-paths");
        assert!(reference < search && search < sub_path, "{events:?}");
        let permilles: Vec<u32> = events
            .iter()
            .filter_map(|e| match e {
                Progress::Search { permille } => Some(*permille),
                _ => None,
            })
            .collect();
        assert!(permilles.windows(2).all(|w| w[0] < w[1]), "{permilles:?}");
        assert!(permilles.iter().all(|&p| (1..=1000).contains(&p)));
        assert_eq!(events.last(), Some(&Progress::Done));
    }

    #[test]
    fn priority_time_is_the_last_top_priority_download() {
        let scenario =
            Scenario::from_ron_str(include_str!("../../../scenarios/paper.ron")).expect("valid");
        let plan = plan(&scenario, &PlanOptions::new(2)).expect("plans");
        let top = scenario.top_priority().expect("sensors");
        let mut latest: f64 = 0.0;
        for visit in plan.agents.iter().flat_map(|a| &a.visits) {
            let (_, sensor) = scenario.sensor_by_id(&visit.node).expect("known node");
            if sensor.priority == top {
                latest = latest.max(visit.arrival + visit.download_time);
            }
        }
        assert!(latest > 0.0);
        assert_eq!(plan.metrics.priority_time, latest);
    }
}
