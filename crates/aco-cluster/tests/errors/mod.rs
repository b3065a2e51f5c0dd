//! Bad input gives typed errors.

use datamule_aco_cluster::{
    ClusterError, ClusterParams, ClusterProblem, DistanceMatrix, SensorNode, cluster_nodes,
    evaluate_routes,
};

fn sensors(n: usize) -> Vec<SensorNode> {
    vec![
        SensorNode {
            data: 1.0,
            priority: 1
        };
        n
    ]
}

fn matrix(n: usize) -> DistanceMatrix {
    let points: Vec<[f64; 2]> = (0..n).map(|i| [i as f64, 0.0]).collect();
    DistanceMatrix::from_points(&points).unwrap()
}

#[test]
fn zero_agents_is_rejected() {
    assert_eq!(
        ClusterProblem::new(0, sensors(3), 1, matrix(4), 1.0, 1.0),
        Err(ClusterError::NoAgents)
    );
}

#[test]
fn missing_end_node_is_rejected() {
    assert_eq!(
        ClusterProblem::new(1, sensors(3), 0, matrix(4), 1.0, 1.0),
        Err(ClusterError::NoEndNodes)
    );
}

#[test]
fn more_agents_than_sensor_nodes_is_rejected() {
    assert_eq!(
        ClusterProblem::new(4, sensors(3), 1, matrix(8), 1.0, 1.0),
        Err(ClusterError::TooManyAgents {
            agents: 4,
            sensors: 3
        })
    );
}

#[test]
fn nan_and_negative_distances_are_rejected() {
    let mut data = matrix(3).as_slice().to_vec();
    data[5] = f64::NAN;
    assert!(matches!(
        DistanceMatrix::new(3, data.clone()),
        Err(ClusterError::InvalidDistance { from: 1, to: 2, .. })
    ));
    data[5] = -1.0;
    assert_eq!(
        DistanceMatrix::new(3, data.clone()),
        Err(ClusterError::InvalidDistance {
            from: 1,
            to: 2,
            value: -1.0
        })
    );
    data[5] = f64::INFINITY;
    assert!(matches!(
        DistanceMatrix::new(3, data),
        Err(ClusterError::InvalidDistance { .. })
    ));
    assert!(matches!(
        DistanceMatrix::from_points(&[[0.0, f64::NAN], [1.0, 1.0]]),
        Err(ClusterError::InvalidDistance { .. })
    ));
}

#[test]
fn wrong_matrix_size_is_rejected() {
    assert_eq!(
        DistanceMatrix::new(3, vec![0.0; 8]),
        Err(ClusterError::MatrixSize {
            nodes: 3,
            expected: 9,
            got: 8
        })
    );
    assert!(matches!(
        ClusterProblem::new(1, sensors(3), 1, matrix(6), 1.0, 1.0),
        Err(ClusterError::MatrixSize {
            nodes: 5,
            expected: 25,
            got: 36
        })
    ));
}

#[test]
fn bad_sensor_data_priority_speed_and_rate_are_rejected() {
    let mut bad = sensors(2);
    bad[1].priority = 0;
    assert_eq!(
        ClusterProblem::new(1, bad, 1, matrix(4), 1.0, 1.0),
        Err(ClusterError::ZeroPriority { sensor: 1 })
    );
    let mut bad = sensors(2);
    bad[0].data = -3.0;
    assert_eq!(
        ClusterProblem::new(1, bad, 1, matrix(4), 1.0, 1.0),
        Err(ClusterError::InvalidData {
            sensor: 0,
            value: -3.0
        })
    );
    assert!(matches!(
        ClusterProblem::new(1, sensors(2), 1, matrix(4), 0.0, 1.0),
        Err(ClusterError::InvalidRateOrSpeed { name: "speed", .. })
    ));
    assert!(matches!(
        ClusterProblem::new(1, sensors(2), 1, matrix(4), 1.0, f64::NAN),
        Err(ClusterError::InvalidRateOrSpeed {
            name: "base_rate",
            ..
        })
    ));
}

#[test]
fn out_of_range_params_are_rejected() {
    let problem = ClusterProblem::new(1, sensors(3), 1, matrix(5), 1.0, 1.0).unwrap();
    for (params, name) in [
        (ClusterParams::paper().rho(1.5), "rho"),
        (ClusterParams::paper().q0(-0.1), "q0"),
        (ClusterParams::paper().cycles(0), "cycles"),
        (ClusterParams::paper().teams(Some(0)), "teams"),
        (ClusterParams::paper().alpha(f64::NAN), "alpha"),
        (
            ClusterParams::paper().candidate_fraction(0.0),
            "candidate_fraction",
        ),
    ] {
        match cluster_nodes(&problem, &params) {
            Err(ClusterError::InvalidParam { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

#[test]
fn malformed_routes_are_rejected() {
    // 2 agents (0, 1), sensors 2, 3, 4, end 5.
    let problem = ClusterProblem::new(2, sensors(3), 1, matrix(6), 1.0, 1.0).unwrap();
    let check = |routes: &[Vec<usize>], expected: ClusterError| {
        assert_eq!(evaluate_routes(&problem, routes), Err(expected))
    };
    check(
        &[vec![0, 2, 3, 4, 5]],
        ClusterError::RouteCount {
            expected: 2,
            got: 1,
        },
    );
    check(
        &[vec![1, 2, 3, 5], vec![0, 4, 5]],
        ClusterError::RouteShape { agent: 0 },
    );
    check(
        &[vec![0, 2, 3, 4, 5], vec![1, 5]],
        ClusterError::RouteShape { agent: 1 },
    );
    check(
        &[vec![0, 2, 3, 4], vec![1, 4, 5]],
        ClusterError::RouteEnd { agent: 0, node: 4 },
    );
    check(
        &[vec![0, 2, 1, 5], vec![1, 3, 4, 5]],
        ClusterError::NotASensor { agent: 0, node: 1 },
    );
    check(
        &[vec![0, 2, 3, 5], vec![1, 3, 4, 5]],
        ClusterError::SensorRepeated { node: 3 },
    );
    check(
        &[vec![0, 2, 5], vec![1, 3, 5]],
        ClusterError::SensorMissing { node: 4 },
    );
    check(
        &[vec![0, 2, 9, 5], vec![1, 3, 4, 5]],
        ClusterError::NotASensor { agent: 0, node: 9 },
    );
}
