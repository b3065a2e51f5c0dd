//! Proptest generators: random clustering problems and brute-force oracles.

use datamule_aco_cluster::{
    ClusterProblem, DistanceMatrix, PriorityModel, SensorNode, evaluate_routes,
};
use proptest::prelude::*;

/// A random problem description: points, sensors, agent and end counts.
#[derive(Debug, Clone)]
pub struct ProblemSpec {
    pub n_agents: usize,
    pub n_ends: usize,
    pub sensors: Vec<SensorNode>,
    pub points: Vec<[f64; 2]>,
}

impl ProblemSpec {
    pub fn build(&self) -> ClusterProblem {
        let distances = DistanceMatrix::from_points(&self.points).expect("finite points");
        ClusterProblem::new(
            self.n_agents,
            self.sensors.clone(),
            self.n_ends,
            distances,
            4.0,
            250_000.0,
        )
        .expect("valid spec")
    }
}

prop_compose! {
    /// k = 1–4 agents, n = k + 0..=`max_extra` sensor nodes, 1–3 end nodes, points in a 200 m
    /// square, data 0–1 MB, priorities 1–3.
    pub fn problem_spec(max_extra: usize)
        (n_agents in 1usize..=4, extra in 0..=max_extra, n_ends in 1usize..=3)
        (sensors in proptest::collection::vec((0.0f64..1.0e6, 1u32..=3), n_agents + extra),
         points in proptest::collection::vec((0.0f64..200.0, 0.0f64..200.0), 2 * n_agents + extra + n_ends),
         n_agents in Just(n_agents), n_ends in Just(n_ends))
        -> ProblemSpec
    {
        let sensors = sensors.into_iter().map(|(data, priority)| SensorNode { data, priority }).collect();
        let points = points.into_iter().map(|(x, y)| [x, y]).collect();
        ProblemSpec { n_agents, n_ends, sensors, points }
    }
}

/// The optimal J over every assignment of sensor nodes to ordered routes and every end choice.
/// Exponential: only for n ≤ 8 and k ≤ 3.
pub fn brute_force_optimum(problem: &ClusterProblem) -> f64 {
    let k = problem.n_agents();
    let sensors: Vec<usize> = problem.sensor_nodes().collect();
    let mut best = f64::INFINITY;
    let mut perm = sensors.clone();
    // Heap's algorithm over permutations, then every way to cut into k non-empty consecutive parts.
    let n = perm.len();
    let mut c = vec![0usize; n];
    let visit = |perm: &[usize], best: &mut f64| {
        let mut cuts = vec![0usize; k + 1];
        cuts[k] = n;
        split(problem, perm, 1, 1, &mut cuts, best);
    };
    visit(&perm, &mut best);
    let mut i = 0;
    while i < n {
        if c[i] < i {
            if i % 2 == 0 {
                perm.swap(0, i)
            } else {
                perm.swap(c[i], i)
            }
            visit(&perm, &mut best);
            c[i] += 1;
            i = 0;
        } else {
            c[i] = 0;
            i += 1;
        }
    }
    best
}

fn split(
    problem: &ClusterProblem,
    perm: &[usize],
    part: usize,
    from: usize,
    cuts: &mut [usize],
    best: &mut f64,
) {
    let k = cuts.len() - 1;
    if part == k {
        // Each route independently takes its best end node.
        let mut worst: f64 = 0.0;
        for agent in 0..k {
            let interior = &perm[cuts[agent]..cuts[agent + 1]];
            let route_best = problem
                .end_nodes()
                .map(|end| {
                    let mut route = vec![agent];
                    route.extend_from_slice(interior);
                    route.push(end);
                    route_cost_via_public(problem, agent, &route)
                })
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(route_best);
            if worst >= *best {
                return;
            }
        }
        *best = best.min(worst);
        return;
    }
    for cut in from..perm.len() - (k - 1 - part) {
        cuts[part] = cut;
        split(problem, perm, part + 1, cut + 1, cuts, best);
    }
}

/// Cost of one route computed from the definition in the docs (independent of the crate's code):
/// L_s(i) is the length-time on arrival at i, D_s = Σ L_s(i) P^F_i / L_s (literal) or
/// Σ L_s(i) P^F_i (weighted, issue 12).
pub fn route_cost_via_public(problem: &ClusterProblem, _agent: usize, route: &[usize]) -> f64 {
    let max_priority = problem
        .sensors()
        .iter()
        .map(|s| s.priority)
        .max()
        .unwrap_or(1) as f64;
    let mut length = 0.0;
    let mut weighted = 0.0;
    for pair in route.windows(2) {
        length += problem.distances().get(pair[0], pair[1]);
        if problem.is_sensor(pair[1]) {
            let sensor = problem.sensors()[pair[1] - problem.n_agents()];
            weighted += length * (max_priority + 1.0 - sensor.priority as f64) / max_priority;
            length += problem.speed() * sensor.data / problem.base_rate();
        }
    }
    let priority = match problem.priority_model() {
        _ if !problem.priority_term() => 0.0,
        PriorityModel::Literal if length > 0.0 => weighted / length,
        PriorityModel::Literal => 0.0,
        PriorityModel::Weighted => weighted,
    };
    length + priority
}

/// Asserts the structural contract of a clustering and that its reported costs re-evaluate.
pub fn assert_valid(problem: &ClusterProblem, clustering: &datamule_aco_cluster::Clustering) {
    let routes: Vec<Vec<usize>> = clustering.routes.iter().map(|r| r.nodes.clone()).collect();
    let evaluated = evaluate_routes(problem, &routes).expect("valid routes");
    assert_eq!(&evaluated, clustering);
    let mut seen = vec![0usize; problem.n_nodes()];
    for (agent, route) in clustering.routes.iter().enumerate() {
        assert_eq!(route.agent, agent);
        assert_eq!(route.nodes[0], agent, "route starts at its Start");
        assert!(
            problem.is_end(*route.nodes.last().unwrap()),
            "route ends at an End"
        );
        assert!(route.nodes.len() >= 3, "no empty tour");
        for &node in &route.nodes[1..route.nodes.len() - 1] {
            assert!(problem.is_sensor(node));
            seen[node] += 1;
        }
    }
    for node in problem.sensor_nodes() {
        assert_eq!(seen[node], 1, "sensor {node} visited once");
    }
}
