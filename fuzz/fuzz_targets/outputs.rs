//! Fuzz target: any bytes → scenario text → (small valid scenarios only) plan for k = 1 → the
//! SVG figure, the HTML page and every CSV (trajectories, metrics) must parse, whatever the ids,
//! the name, the numbers. The same checks (`datamule_testkit::outputs`) run in the test suite
//! over the hostile corpus.
#![no_main]

use datamule::{Format, PlanOptions, Scenario, ScenarioFile, plan};
use datamule_cli::trajectory::{TRAJECTORY_HEADER, check_sample_count, trajectory_csv};
use datamule_testkit::outputs::{check_csv, check_html, check_svg};
use libfuzzer_sys::fuzz_target;

const MAX_SENSORS: usize = 6;
const MAX_OBSTACLES: usize = 3;
const MAX_VERTICES: usize = 16;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut file) = ScenarioFile::parse(text, Format::detect(None, text), "<fuzz>") else {
        return;
    };
    let small = file.sensors.len() <= MAX_SENSORS
        && file.obstacles.len() <= MAX_OBSTACLES
        && file.obstacles.iter().all(|o| o.vertices.len() <= MAX_VERTICES);
    if !small {
        return;
    }
    file.solver.cluster.cycles = Some(2);
    file.solver.cluster.teams = Some(1);
    file.solver.dynamic.cycles = Some(2);
    file.solver.dynamic.ants = Some(1);
    let Ok(scenario) = Scenario::from_file_model(file) else {
        return;
    };
    let Ok(plan_file) = plan(&scenario, &PlanOptions::new(1)) else {
        return;
    };
    let svg = datamule_cli::svg::plan_svg(&scenario, &plan_file);
    check_svg(&svg).unwrap_or_else(|e| panic!("{e}"));
    let html = datamule_cli::animation::plan_html(&scenario, &plan_file);
    check_html(&html).unwrap_or_else(|e| panic!("{e}"));
    // A step that gives at most a few thousand samples.
    let duration = plan_file.metrics.full_time.max(1e-9);
    let dt = duration / 2000.0;
    let columns = TRAJECTORY_HEADER.split(',').count();
    for agent in &plan_file.agents {
        if check_sample_count(agent, dt).is_ok() {
            let csv = trajectory_csv(agent, scenario.robot().speed, dt).expect("within the cap");
            check_csv(&csv, columns).unwrap_or_else(|e| panic!("{e}"));
        }
    }
    let name = scenario.model().name.clone().unwrap_or_default();
    let metrics = datamule_cli::report::metrics_csv(&name, std::slice::from_ref(&plan_file));
    let columns = metrics.lines().next().unwrap_or_default().split(',').count();
    check_csv(&metrics, columns).unwrap_or_else(|e| panic!("{e}"));
    check_svg(&datamule_cli::chart::times_chart(std::slice::from_ref(&plan_file)))
        .unwrap_or_else(|e| panic!("{e}"));
});
