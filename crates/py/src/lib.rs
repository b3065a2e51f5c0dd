//! `datamule-py`: the Python bindings of datamule, the extension module `datamule._datamule`
//! that the Python package `datamule` re-exports (built into a wheel by maturin; see
//! `docs/python.md`).
//!
//! Plans, scenarios and violations cross the boundary as the project's JSON: a plan is the
//! Python value of its plan JSON (`json.loads` of [`PlanFile::to_json_string`]), a scenario
//! given as a `dict` is read as scenario JSON, so Python sees exactly the schema of the files
//! and nothing is converted twice. The work is done by the `datamule` and `datamule-verify`
//! crates; this crate only moves values and errors across:
//! - bad input (a scenario with problems, a plan that cannot be made, an unknown preset) raises
//!   `datamule.DatamuleError` (a `ValueError`) with the Rust message;
//! - a file that cannot be read raises `OSError` (its errno subclass, e.g.
//!   `FileNotFoundError`) naming the file.
//!
//! ```python
//! import datamule
//! plan = datamule.plan(datamule.generate(nodes=12, obstacles=3, start_nodes=2, seed=1), k=2)
//! assert datamule.verify(plan) == []
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

use std::path::PathBuf;

use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use datamule::error::error_chain as message;
use datamule::generate::{GenerateParams, generate as generate_scenario};
use datamule::{PlanFile, PlanOptions, Preset, Scenario, ScenarioError, ScenarioFile};

create_exception!(
    datamule,
    DatamuleError,
    PyValueError,
    "Bad input for datamule: a scenario with problems, a plan that cannot be made or read, an \
     unknown preset. The message is the Rust error's, with its causes."
);

/// `OSError(errno, message, path)` (Python picks the errno's subclass, e.g. `FileNotFoundError`).
fn os_error(path: &str, error: &dyn std::error::Error, io: &std::io::Error) -> PyErr {
    match io.raw_os_error() {
        Some(errno) => PyOSError::new_err((errno, message(error), path.to_owned())),
        None => PyOSError::new_err(message(error)),
    }
}

fn scenario_error(error: &ScenarioError) -> PyErr {
    match error {
        ScenarioError::Io { path, source } => os_error(path, error, source),
        other => DatamuleError::new_err(message(other)),
    }
}

fn bad(error: &dyn std::error::Error) -> PyErr {
    DatamuleError::new_err(message(error))
}

/// Whether a `str` argument is scenario or plan text rather than a path: it holds a newline or
/// starts (after blanks) with `(`, `{` or a `//` comment.
fn looks_like_text(text: &str) -> bool {
    let start = text.trim_start();
    text.contains('\n') || start.starts_with(['(', '{']) || start.starts_with("//")
}

/// `json.dumps(value)`.
fn to_json(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<String> {
    py.import("json")?
        .call_method1("dumps", (value,))?
        .extract::<String>()
}

/// `json.loads(text)`.
fn from_json(py: Python<'_>, text: &str) -> PyResult<Py<PyAny>> {
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// What a `scenario` argument is: `None` (the paper scenario), a `dict` (scenario JSON), a
/// `str` of RON or JSON text (see [`looks_like_text`]), or else a path (`str` or
/// `os.PathLike`).
fn read_scenario(py: Python<'_>, scenario: Option<&Bound<'_, PyAny>>) -> PyResult<Scenario> {
    let Some(value) = scenario.filter(|value| !value.is_none()) else {
        return Scenario::from_ron_str(datamule::PAPER_SCENARIO).map_err(|e| scenario_error(&e));
    };
    if value.is_instance_of::<PyDict>() {
        let text = to_json(py, value)?;
        return ScenarioFile::from_json_str(&text, "<dict>")
            .and_then(Scenario::from_file_model)
            .map_err(|e| scenario_error(&e));
    }
    if value.is_instance_of::<PyString>() {
        let text: String = value.extract()?;
        if looks_like_text(&text) {
            return Scenario::from_str_auto(&text, None, "<text>").map_err(|e| scenario_error(&e));
        }
    }
    let path: PathBuf = value.extract()?;
    Scenario::from_path(&path).map_err(|e| scenario_error(&e))
}

/// What a `plan` argument is: a `dict` (plan JSON), a `str` of JSON text, or a path.
fn read_plan(py: Python<'_>, plan: &Bound<'_, PyAny>) -> PyResult<PlanFile> {
    let (text, origin) = if plan.is_instance_of::<PyDict>() {
        (to_json(py, plan)?, "<dict>".to_owned())
    } else if plan.is_instance_of::<PyString>() && looks_like_text(&plan.extract::<String>()?) {
        (plan.extract::<String>()?, "<text>".to_owned())
    } else {
        let path: PathBuf = plan.extract()?;
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|source| {
            let error = ScenarioError::Io {
                path: origin.clone(),
                source,
            };
            scenario_error(&error)
        })?;
        (text, origin)
    };
    PlanFile::from_json_str(&text, &origin).map_err(|e| bad(&e))
}

fn preset_of(name: &str) -> PyResult<Preset> {
    [Preset::Paper, Preset::Improved]
        .into_iter()
        .find(|preset| preset.name() == name)
        .ok_or_else(|| {
            DatamuleError::new_err(format!("unknown preset `{name}` (paper or improved)"))
        })
}

/// Plans `scenario` with `k` agents (Algorithm 1) and returns the plan as the Python value of its
/// plan JSON. `preset` and `seed` default to the scenario's. `start_delay_tolerance` (seconds),
/// `speed_tolerance` (a fraction: 0.01 is 1 %) and `timing_residual` (seconds) override the
/// scenario's `robot` fields of those names: the plan then carries time buffers (issue 29).
#[pyfunction]
#[pyo3(signature = (scenario=None, k=3, preset=None, seed=None, start_delay_tolerance=None, speed_tolerance=None, timing_residual=None))]
#[allow(clippy::too_many_arguments)] // Python keyword arguments, each with its default.
fn plan(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    k: usize,
    preset: Option<&str>,
    seed: Option<u64>,
    start_delay_tolerance: Option<f64>,
    speed_tolerance: Option<f64>,
    timing_residual: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let mut scenario = read_scenario(py, scenario)?;
    if start_delay_tolerance.is_some() || speed_tolerance.is_some() || timing_residual.is_some() {
        let mut model = scenario.model().clone();
        if let Some(seconds) = start_delay_tolerance {
            model.robot.start_delay_tolerance = seconds;
        }
        if let Some(fraction) = speed_tolerance {
            model.robot.speed_tolerance = fraction;
        }
        if timing_residual.is_some() {
            model.robot.timing_residual = timing_residual;
        }
        scenario = datamule::Scenario::from_file_model(model).map_err(|e| bad(&e))?;
    }
    let preset = preset.map_or(Ok(scenario.solver().preset), preset_of)?;
    let options = PlanOptions::new(k)
        .seed(seed.unwrap_or(scenario.seed()))
        .preset(preset);
    // Planning takes seconds: let other Python threads run meanwhile.
    let plan = py
        .detach(|| datamule::plan(&scenario, &options))
        .map_err(|e| bad(&e))?;
    from_json(py, &plan.to_json_string())
}

/// Checks `plan` (Definition 1) against `scenario` if given (a plan for another scenario gives
/// that one mismatch alone), else against the scenario copy in the plan; returns the violations
/// as messages, an empty list when the plan is viable.
#[pyfunction]
#[pyo3(signature = (plan, scenario=None))]
fn verify(
    py: Python<'_>,
    plan: &Bound<'_, PyAny>,
    scenario: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<String>> {
    let plan = read_plan(py, plan)?;
    let scenario = match scenario.filter(|value| !value.is_none()) {
        Some(value) => Some(read_scenario(py, Some(value))?),
        None => None,
    };
    let report = py.detach(|| match &scenario {
        Some(scenario) => {
            match datamule_verify::scenario_mismatch(&plan.scenario, scenario.model()) {
                Some(mismatch) => datamule_verify::VerifyReport {
                    violations: vec![mismatch],
                },
                None => datamule_verify::verify_plan(scenario.model(), &plan),
            }
        }
        None => datamule_verify::verify_plan_self(&plan),
    });
    Ok(report.violations.iter().map(ToString::to_string).collect())
}

/// Runs `plan` `runs` times with robots that start up to `start_delay` s late and drive up to
/// `speed_error` % off their speed (nodes `node_speed_error` %), under `policy` (`open`,
/// `reactive`, `resync`), and returns the summary as the Python value of its JSON (the
/// `summary` of an entry of `datamule simulate --json`).
#[pyfunction]
#[pyo3(signature = (plan, runs=200, start_delay=0.0, speed_error=0.0, node_speed_error=0.0, policy="open", seed=0))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    plan: &Bound<'_, PyAny>,
    runs: usize,
    start_delay: f64,
    speed_error: f64,
    node_speed_error: f64,
    policy: &str,
    seed: u64,
) -> PyResult<Py<PyAny>> {
    use datamule_simulate::{Policy, SimulationParams};
    let plan = read_plan(py, plan)?;
    let policy = [Policy::Open, Policy::Reactive, Policy::Resync]
        .into_iter()
        .find(|choice| choice.name() == policy)
        .ok_or_else(|| {
            DatamuleError::new_err(format!(
                "unknown policy `{policy}` (open, reactive or resync)"
            ))
        })?;
    let params = SimulationParams::new(runs)
        .start_delay(start_delay)
        .speed_error(speed_error / 100.0)
        .node_speed_error(node_speed_error / 100.0)
        .policy(policy)
        .seed(seed);
    let simulation = py
        .detach(|| datamule_simulate::simulate(&plan, &params))
        .map_err(|e| bad(&e))?;
    from_json(py, &simulation.summary_json())
}

/// Replans `plan` at time `at` from where the team is (issue 25): robots in `lost` (numbered
/// from 1, as `plan` prints them) stop at `at`, robots in `late` (a dict robot -> seconds) are
/// behind their timetable, `added` sensor entries (dicts as a scenario's `sensors`, their
/// `initial_angle` at mission time 0) are read too and `removed` ids are not. Returns the
/// replanned plan (version 2, its `replan` section says what was executed and lost).
#[pyfunction]
#[pyo3(signature = (plan, at, lost=Vec::new(), late=None, added=None, removed=Vec::new(), preset=None))]
#[allow(clippy::too_many_arguments)] // Python keyword arguments, each with its default.
fn replan(
    py: Python<'_>,
    plan: &Bound<'_, PyAny>,
    at: f64,
    lost: Vec<usize>,
    late: Option<std::collections::BTreeMap<usize, f64>>,
    added: Option<&Bound<'_, PyAny>>,
    removed: Vec<String>,
    preset: Option<&str>,
) -> PyResult<Py<PyAny>> {
    let plan = read_plan(py, plan)?;
    let robot = |number: usize| {
        number.checked_sub(1).ok_or_else(|| {
            DatamuleError::new_err("robot 0: robots are numbered from 1, as `plan` prints them")
        })
    };
    let mut events = datamule::replan::Events::at(at);
    for number in lost {
        events.lost.push(robot(number)?);
    }
    for (number, seconds) in late.unwrap_or_default() {
        events.late.push((robot(number)?, seconds));
    }
    if let Some(added) = added.filter(|value| !value.is_none()) {
        let text = to_json(py, added)?;
        events.added = serde_json::from_str(&text).map_err(|e| bad(&e))?;
    }
    events.removed = removed;
    let preset = preset.map_or(Ok(plan.preset), preset_of)?;
    let replanned = py
        .detach(|| datamule::replan::replan(&plan, &events, preset))
        .map_err(|e| bad(&e))?;
    from_json(py, &replanned.to_json_string())
}

/// The files of `plan` in `format` (`qgc-plan`, `waypoints`, `mcap`, `csv`, as `datamule
/// export --format`), named after `stem`, as a dict of file name to bytes; robots are
/// numbered from 1 in the names. `origin` is `(lat, lon)` of the field's corner `(0, 0)` for
/// plans whose scenario has no geographic reference (`docs/export.md`).
#[pyfunction]
#[pyo3(signature = (plan, format, stem="plan", origin=None, altitude=datamule_export::DEFAULT_ALTITUDE, dt=datamule_export::DEFAULT_DT))]
fn export(
    py: Python<'_>,
    plan: &Bound<'_, PyAny>,
    format: &str,
    stem: &str,
    origin: Option<(f64, f64)>,
    altitude: f64,
    dt: f64,
) -> PyResult<Py<PyAny>> {
    use datamule_export::{ExportOptions, Format, georef::LatLon};
    let plan = read_plan(py, plan)?;
    let format = [
        Format::QgcPlan,
        Format::Waypoints,
        Format::Mcap,
        Format::Csv,
    ]
    .into_iter()
    .find(|choice| choice.name() == format)
    .ok_or_else(|| {
        DatamuleError::new_err(format!(
            "unknown format `{format}` (qgc-plan, waypoints, mcap or csv)"
        ))
    })?;
    let options = ExportOptions {
        origin: origin.map(|(lat, lon)| LatLon { lat, lon }),
        altitude,
        dt,
        ..ExportOptions::default()
    };
    let files = py
        .detach(|| datamule_export::export_plan(&plan, stem, format, &options))
        .map_err(|e| bad(&e))?;
    let dict = pyo3::types::PyDict::new(py);
    for file in files {
        dict.set_item(file.name, pyo3::types::PyBytes::new(py, &file.bytes))?;
    }
    Ok(dict.into_any().unbind())
}

/// A random valid scenario in the paper's style (`datamule generate`), as the Python value of its
/// scenario JSON.
#[pyfunction]
#[pyo3(signature = (nodes=40, obstacles=15, start_nodes=5, seed=0, field=200.0, top_priority_nodes=None))]
fn generate(
    py: Python<'_>,
    nodes: usize,
    obstacles: usize,
    start_nodes: usize,
    seed: u64,
    field: f64,
    top_priority_nodes: Option<usize>,
) -> PyResult<Py<PyAny>> {
    let mut params = GenerateParams::new(nodes, obstacles, start_nodes)
        .seed(seed)
        .field_size(field);
    if let Some(count) = top_priority_nodes {
        params = params.top_priority_nodes(count);
    }
    let model = generate_scenario(&params).map_err(|e| bad(&e))?;
    from_json(py, &model.to_json_string())
}

/// Reads and validates a scenario file (RON or JSON) and returns it as the Python value of its
/// scenario JSON (defaults filled in).
#[pyfunction]
fn load_scenario(py: Python<'_>, path: PathBuf) -> PyResult<Py<PyAny>> {
    let scenario = Scenario::from_path(&path).map_err(|e| scenario_error(&e))?;
    from_json(py, &scenario.model().to_json_string())
}

/// The extension module `datamule._datamule`.
#[pymodule]
fn _datamule(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DatamuleError", m.py().get_type::<DatamuleError>())?;
    m.add("PAPER_SCENARIO", datamule::PAPER_SCENARIO)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(verify, m)?)?;
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    m.add_function(wrap_pyfunction!(load_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(export, m)?)?;
    m.add_function(wrap_pyfunction!(replan, m)?)?;
    Ok(())
}
