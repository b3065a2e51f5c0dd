//! Fuzz target: any bytes → scenario text (RON or JSON) → parse → validate → (small inputs
//! only) plan for every k → the verifier must accept every plan.
//!
//! A panic anywhere, or a plan the verifier rejects, is a bug. Errors are fine: hostile input
//! must give a typed error. Inputs that validate but are large are skipped after validation
//! so each run stays fast; the solver parameters are clamped to a few cycles for the same
//! reason.
#![no_main]

use datamule::ScenarioFile;
use datamule_verify::verify_plan;
use datamule::{Format, PlanOptions, Scenario, plan};
use libfuzzer_sys::fuzz_target;

/// Largest inputs that are planned (bigger ones stop after validation).
const MAX_SENSORS: usize = 8;
const MAX_OBSTACLES: usize = 4;
const MAX_AGENTS: usize = 3;
const MAX_VERTICES: usize = 32;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let format = Format::detect(None, text);
    let Ok(mut file) = ScenarioFile::parse(text, format, "<fuzz>") else {
        return;
    };
    // Keep the planning part small and fast.
    let small = file.sensors.len() <= MAX_SENSORS
        && file.obstacles.len() <= MAX_OBSTACLES
        && file.agents.len() <= MAX_AGENTS
        && file
            .obstacles
            .iter()
            .all(|o| o.vertices.len() <= MAX_VERTICES);
    file.solver.cluster.cycles = Some(file.solver.cluster.cycles.unwrap_or(5).min(5));
    file.solver.cluster.teams = Some(file.solver.cluster.teams.unwrap_or(2).clamp(1, 2));
    file.solver.dynamic.cycles = Some(file.solver.dynamic.cycles.unwrap_or(3).min(3));
    file.solver.dynamic.ants = Some(file.solver.dynamic.ants.unwrap_or(2).clamp(1, 2));
    let Ok(scenario) = Scenario::from_file_model(file) else {
        return;
    };
    if !small {
        return;
    }
    for k in 1..=scenario.starts().len().min(scenario.sensors().len()) {
        let Ok(plan_file) = plan(&scenario, &PlanOptions::new(k)) else {
            continue;
        };
        let report = verify_plan(scenario.model(), &plan_file);
        assert!(
            report.is_viable(),
            "k = {k}: the planner's plan is not viable:\n{report}"
        );
        // The plan file must also survive its own JSON round trip.
        let json = plan_file.to_json_string();
        let reread =
            datamule::PlanFile::from_json_str(&json, "<fuzz plan>").expect("own output parses");
        assert_eq!(
            reread.to_json_string(),
            json,
            "plan JSON does not round-trip"
        );
    }
});
