//! Fuzz target: arbitrary bytes as a plan file against a fixed valid scenario. The verifier
//! must never panic or hang on hostile plans (NaN, huge sweeps, empty agents, unknown ids):
//! it returns a parse error or a report.
#![no_main]

use datamule_verify::verify_plan_json;
use libfuzzer_sys::fuzz_target;

const SCENARIO: &str = r#"(
    field: (width: 200.0, height: 200.0),
    agents: [
        (id: "S1", center: (20.0, 20.0), radius: 4.0, rotation: ccw),
        (id: "S2", center: (20.0, 180.0), radius: 5.0, rotation: cw, start_angle: 3.0),
    ],
    end_nodes: [(id: "E1", center: (180.0, 100.0), radius: 6.0, rotation: ccw, initial_angle: 1.0)],
    sensors: [
        (id: "N1", center: (80.0, 40.0), radius: 5.0, rotation: cw, initial_angle: 0.3),
        (id: "N2", center: (130.0, 60.0), radius: 7.0, rotation: ccw, initial_angle: 2.0),
        (id: "N3", center: (90.0, 160.0), radius: 4.0, rotation: ccw, initial_angle: 4.0),
    ],
    obstacles: [(vertices: [(100.0, 95.0), (115.0, 95.0), (110.0, 110.0)])],
)"#;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(report) = verify_plan_json(SCENARIO, text) {
        // Display must not panic either.
        let _ = report.to_string();
    }
});
