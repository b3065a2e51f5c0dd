//! Scenario texts shared by the crates' tests, so that one small field is written once.

/// A small valid scenario in RON: one start, one end node, two sensor nodes (priorities 1 and
/// 2, one with 1000 bytes), one triangular obstacle, both rotation spellings (`cw`/`clockwise`,
/// `ccw`/`counter_clockwise`) and solver overrides (`preset: improved`, 10 cluster cycles).
///
/// ```
/// let text = datamule_testkit::fixtures::SMALL_SCENARIO;
/// assert!(text.contains("counter_clockwise") && text.contains("obstacles"));
/// ```
pub const SMALL_SCENARIO: &str = r#"(
    field: (width: 100.0, height: 100.0),
    agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
    end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: counter_clockwise)],
    sensors: [
        (id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw, priority: 1),
        (id: "N2", center: (70.0, 60.0), radius: 8.0, rotation: clockwise, data: 1000.0, priority: 2),
    ],
    obstacles: [(vertices: [(20.0, 70.0), (30.0, 70.0), (25.0, 80.0)])],
    solver: (preset: improved, cluster: (cycles: 10)),
)"#;
