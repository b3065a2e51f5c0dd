//! Scenario files: the serde input model ([`ScenarioFile`]) as written in RON or JSON.
//!
//! [`ScenarioFile`] is a plain serde model that rejects unknown fields; the planner crate
//! `datamule` validates it into its `Scenario`. Units: metres, seconds, radians, bytes. The
//! field spans `[0, width] × [0, height]` with `x` to the right and `y` up. Angles are polar
//! angles around a circle's centre, counter-clockwise from `+x`. The format is documented field
//! by field in `docs/scenario-format.md`.

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::geo::GeoReference;
use crate::node::{CircleSpec, EndSpec, SensorSpec, StartSpec};
use crate::problem::{ScenarioError, Subject};

/// Default robot speed `v` in m/s (paper, section 5).
pub const DEFAULT_SPEED: f64 = 4.0;
/// Default maximum angular velocity `u_M` in rad/s (paper, section 5).
pub const DEFAULT_MAX_TURN_RATE: f64 = 1.0;
/// Default safety distance `d_safe` in metres. The paper gives no value; 1 m is our choice.
pub const DEFAULT_D_SAFE: f64 = 1.0;
/// Default least distance between two robots, metres. Not in the paper: our choice.
pub const DEFAULT_MIN_SEPARATION: f64 = 1.0;
/// Default base transmission rate `r1` in bytes/s (the transmission crate's paper preset).
pub const DEFAULT_BASE_RATE: f64 = 250_000.0;
/// Default number of transmission zones (paper, Table 1).
pub const DEFAULT_ZONES: u8 = 7;

/// The seed of a scenario that names none, and the default seed of every `datamule` command.
pub const DEFAULT_SEED: u64 = 0;
/// Relative slack allowed on the Assumption 1 bounds `Rmin <= R <= 2 Rmin`, so that a radius
/// written as `4.0` passes when `Rmin = 4.0 / 1.0` is computed with rounding.
pub const RADIUS_TOLERANCE: f64 = 1e-9;

// ---------------------------------------------------------------------------------------------
// The serde input model.
// ---------------------------------------------------------------------------------------------

/// The serde model of a scenario file, exactly as written (RON or JSON).
///
/// Unknown fields are errors. Optional fields take the defaults stated on them. Build a
/// validated scenario with `datamule::Scenario::from_file_model`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// A free-form name, shown in outputs (default: none).
    #[serde(default)]
    pub name: Option<String>,
    /// The size of the sensing field.
    pub field: FieldSpec,
    /// The robots' kinematics and safety distance (default: the paper's robot).
    #[serde(default)]
    pub robot: RobotSpec,
    /// The radio model (default: the paper's staircase).
    #[serde(default)]
    pub rate: RateSpec,
    /// The start nodes, one per agent. A run with `k` agents uses the first `k`.
    pub agents: Vec<StartSpec>,
    /// The end nodes (at least one), where the robots upload.
    pub end_nodes: Vec<EndSpec>,
    /// The sensor nodes.
    pub sensors: Vec<SensorSpec>,
    /// The obstacles (default: none).
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// Solver preset and overrides (default: the paper's preset, no overrides).
    #[serde(default)]
    pub solver: SolverSpec,
    /// Seed of every random number generator of the planner (default [`DEFAULT_SEED`], 0).
    #[serde(default)]
    pub seed: u64,
    /// Where the field lies on Earth, for a scenario imported from GeoJSON (default: none; not
    /// written when absent, so files and plans without it are unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geo: Option<GeoReference>,
}

/// The sensing field `[0, width] × [0, height]`, metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct FieldSpec {
    /// Extent along `x`, metres, positive.
    pub width: f64,
    /// Extent along `y`, metres, positive.
    pub height: f64,
    /// Whether the field's edge is a boundary no path may cross (default `true`; `false` lets
    /// paths run round hulls that reach past the edge, as the paper's model does).
    #[serde(default = "default_boundary")]
    pub boundary: bool,
}

/// The robots (all agents are identical Dubins cars).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields, default)]
pub struct RobotSpec {
    /// Constant speed `v`, m/s (default [`DEFAULT_SPEED`], 4).
    pub speed: f64,
    /// Maximum angular velocity `u_M`, rad/s (default [`DEFAULT_MAX_TURN_RATE`], 1). The minimum
    /// turning radius is `Rmin = v / u_M` (Eq. 2).
    pub max_turn_rate: f64,
    /// Safety distance `d_safe` between an obstacle and its safety hull, metres (default
    /// [`DEFAULT_D_SAFE`], 1; the paper gives no value).
    pub d_safe: f64,
    /// The least distance between any two robots at any instant, metres (default
    /// [`DEFAULT_MIN_SEPARATION`], 1; 0 switches the check off). Not in the paper: a team that
    /// drives the plan must not collide.
    pub min_separation: f64,
    /// What a robot does once its upload is complete (default [`AfterUpload::Dock`]): the
    /// separation is kept while both robots of a pair are in the field.
    pub after_upload: AfterUpload,
    /// The largest start delay of a robot that the plan's time buffers cover, seconds (default
    /// 0). Not in the paper (issue 29): see [`RobotSpec::timing`].
    #[serde(skip_serializing_if = "is_zero")]
    pub start_delay_tolerance: f64,
    /// The largest relative error of a robot's speed that the plan's time buffers cover, a
    /// fraction (default 0; 0.01 is 1 %, below 0.5). Not in the paper (issue 29).
    #[serde(skip_serializing_if = "is_zero")]
    pub speed_tolerance: f64,
    /// How far from its planned time a robot within the tolerances may still arrive at a circle
    /// when it uses the buffers, seconds (default [`crate::DEFAULT_TIMING_RESIDUAL`] when a tolerance is
    /// set; setting it alone makes every stay survive that arrival error, with no buffers).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timing_residual: Option<f64>,
}

/// What a robot does once its upload at the end node is complete.
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AfterUpload {
    /// It docks at the end node and leaves the field (the default).
    #[default]
    Dock,
    /// It keeps circling its end circle at its speed for ever, a Dubins car that cannot stop;
    /// every later robot must keep clear of it.
    Circle,
}

/// The staircase rate model of Eqs. (4)-(5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields, default)]
pub struct RateSpec {
    /// Base rate `r1` (zone 1), bytes/s (default [`DEFAULT_BASE_RATE`], 250 000).
    pub base_rate: f64,
    /// Number of zones (default [`DEFAULT_ZONES`], 7).
    pub zones: u8,
}

/// An obstacle: the vertices of a polygon (its convex hull is used).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Vertices `[x, y]`, metres, in any order; at least one.
    pub vertices: Vec<[f64; 2]>,
}

/// Which parameter preset the two colonies start from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// The paper's values (section 5).
    #[default]
    Paper,
    /// Tuned values beyond the paper (faster, better plans; still deterministic).
    Improved,
}

/// Solver parameters: a preset plus per-colony overrides.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields, default)]
pub struct SolverSpec {
    /// The preset (default [`Preset::Paper`]).
    pub preset: Preset,
    /// Overrides of the clustering colony (Algorithm 2).
    pub cluster: ClusterOverrides,
    /// Overrides of the dynamic-graph colony (Algorithm 5).
    pub dynamic: DynamicOverrides,
    /// What the improved preset's plan is never worse in than the paper preset's plan for the
    /// same seed (unset: [`NeverWorseIn::FullAndPriority`]); the paper preset ignores it. Not
    /// written when unset, so files and plans without it stay as they were.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub never_worse_in: Option<NeverWorseIn>,
    /// The improved preset's search effort, 1 to 1000 (unset: 1): its perturbation rounds and
    /// its stay budget are this many times the defaults, so planning takes up to about this
    /// many times as long for shorter plans (`docs/benchmarks.md`); the paper preset ignores
    /// it. Not written when unset.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub effort: Option<u32>,
}

/// What the improved preset's plan is never worse in than the paper preset's plan for the same
/// seed (`docs/model.md`, presets).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum NeverWorseIn {
    /// Both the full collection time and the top-priority time (the default): the search caps
    /// every route's top-priority completion at the paper preset's.
    #[default]
    FullAndPriority,
    /// The full collection time only: the search minimises it without the top-priority cap,
    /// so urgent nodes may be read later than the paper preset reads them.
    FullTime,
}

/// Overrides of Algorithm 2's parameters; each `None` keeps the preset's value.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields, default)]
pub struct ClusterOverrides {
    /// `N_c`, cycles (paper 2000).
    pub cycles: Option<usize>,
    /// `m`, ant teams per cycle (paper `n'/2`).
    pub teams: Option<usize>,
    /// `α`, pheromone exponent (paper 1).
    pub alpha: Option<f64>,
    /// `β`, heuristic exponent (paper 2).
    pub beta: Option<f64>,
    /// `ρ`, evaporation in `[0, 1]` (paper 0.1).
    pub rho: Option<f64>,
    /// `q0` in `[0, 1]` (paper 0.9).
    pub q0: Option<f64>,
    /// Candidate list size as a fraction of `n` (paper 0.2).
    pub candidate_fraction: Option<f64>,
    /// How priorities enter Eqs. (8) and (10): `weighted` (default, priorities steer) or
    /// `literal` (the formulas as printed); see `docs/model.md`.
    pub priority_model: Option<PriorityModelChoice>,
    /// `γ`, the exponent on the priority filter in the choice rule (Eq. 13 with `(P^F_j)^γ`),
    /// finite and non-negative; unset: 2 under `weighted`, 1 under `literal` (as printed).
    /// Not written when unset, so files and plans without it stay as they were.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub priority_exponent: Option<f64>,
}

/// How priorities enter Algorithm 2's cost and deposit (`datamule_aco_cluster::PriorityModel`).
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PriorityModelChoice {
    /// Eqs. (8) and (10) as printed: `D_s = Σ L_s(i)·P^F_i / L_s`, deposit `Q2/D_s(j)`.
    Literal,
    /// `D_s = Σ P^F_i·L_s(i)` in metres, deposit `Q2·P^F_j / L_s(j)` (default).
    Weighted,
}

/// Overrides of Algorithm 5's parameters; each `None` keeps the preset's value.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields, default)]
pub struct DynamicOverrides {
    /// `N_c`, cycles (paper 50).
    pub cycles: Option<usize>,
    /// `m`, ants per cycle (paper `n'/4`).
    pub ants: Option<usize>,
    /// `α`, pheromone exponent (paper 1).
    pub alpha: Option<f64>,
    /// `β`, heuristic exponent (paper 2).
    pub beta: Option<f64>,
    /// `q0` in `[0, 1]` (paper 0.9).
    pub q0: Option<f64>,
    /// Which search picks one alternative per leg: `aco` (paper), `exact` or `auto` (exact
    /// when the product of the alternative counts is at most 4096; the improved preset).
    pub solver: Option<SolverChoice>,
    /// Where the alternatives of a leg come from: `tree` (paper, Algorithm 4), `visibility`
    /// or `both` (the improved preset).
    pub alternatives: Option<AlternativeChoice>,
    /// Keep at most this many alternatives per leg, the shortest (default 16).
    pub max_alternatives: Option<usize>,
    /// The work limit of one agent's search, in stays on circles (default 2·10⁷): the colony
    /// is refused when `cycles × ants × circles` exceeds it, the exact search stops with an
    /// error on reaching it. Not written when unset, so files and plans without it stay as
    /// they were.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_stays: Option<u64>,
}

/// The text format of a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Rusty Object Notation (`.ron`), the default.
    Ron,
    /// JSON (`.json`).
    Json,
}

/// Which search picks one alternative per leg (the planner's `datamule_aco_dynamic::Solver`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum SolverChoice {
    /// Exact when small enough, otherwise branch and bound within a budget, then the colony.
    Auto,
    /// Always the colony of Algorithm 5.
    Aco,
    /// Always the exact branch and bound.
    Exact,
}

/// Where the alternatives of a leg come from (the planner's
/// `datamule_aco_dynamic::AlternativeSource`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum AlternativeChoice {
    /// The paper's tree-like graph (Algorithm 4).
    Tree,
    /// The k shortest routes in the tangent visibility graph.
    Visibility,
    /// The union of both.
    Both,
}

/// Whether a tolerance is unset (serde's `skip_serializing_if`: plans without tolerances keep
/// their bytes).
fn is_zero(value: &f64) -> bool {
    *value == 0.0
}

impl Default for RobotSpec {
    fn default() -> Self {
        RobotSpec {
            speed: DEFAULT_SPEED,
            max_turn_rate: DEFAULT_MAX_TURN_RATE,
            d_safe: DEFAULT_D_SAFE,
            min_separation: DEFAULT_MIN_SEPARATION,
            after_upload: AfterUpload::Dock,
            start_delay_tolerance: 0.0,
            speed_tolerance: 0.0,
            timing_residual: None,
        }
    }
}

impl Default for RateSpec {
    fn default() -> Self {
        RateSpec {
            base_rate: DEFAULT_BASE_RATE,
            zones: DEFAULT_ZONES,
        }
    }
}

impl Preset {
    /// The preset's name as written in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Improved => "improved",
        }
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Format {
    /// The format of a file: `.json` is JSON, `.ron` is RON, anything else is JSON when the first
    /// non-blank character of `text` is `{` and RON otherwise.
    pub fn detect(path: Option<&Path>, text: &str) -> Format {
        let extension = path
            .and_then(|p| p.extension())
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("json") => Format::Json,
            Some("ron") => Format::Ron,
            _ if strip_bom(text).trim_start().starts_with('{') => Format::Json,
            _ => Format::Ron,
        }
    }
}

impl ScenarioFile {
    /// Parses RON text (the `implicit_some` extension is on, so `cycles: 200` may stand for
    /// `cycles: Some(200)`). `origin` names the text in errors (a file name). A leading UTF-8
    /// byte-order mark is skipped; every angle is reduced to `[0, 2π)`
    /// ([`ScenarioFile::reduce_angles`]).
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] with line and column.
    pub fn from_ron_str(text: &str, origin: &str) -> Result<ScenarioFile, ScenarioError> {
        let mut model: ScenarioFile =
            ron_options()
                .from_str(strip_bom(text))
                .map_err(|error| ScenarioError::Parse {
                    origin: origin.to_string(),
                    line: error.position.line,
                    column: error.position.col,
                    message: error.code.to_string(),
                })?;
        model.reduce_angles();
        Ok(model)
    }

    /// Parses JSON text. `origin` names the text in errors (a file name). A leading UTF-8
    /// byte-order mark is skipped; every angle is reduced to `[0, 2π)`
    /// ([`ScenarioFile::reduce_angles`]).
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] with line and column.
    pub fn from_json_str(text: &str, origin: &str) -> Result<ScenarioFile, ScenarioError> {
        let mut model: ScenarioFile =
            serde_json::from_str(strip_bom(text)).map_err(|error| ScenarioError::Parse {
                origin: origin.to_string(),
                line: error.line(),
                column: error.column(),
                message: strip_json_position(&error.to_string()),
            })?;
        model.reduce_angles();
        Ok(model)
    }

    /// Reduces every node's angle (`start_angle`, `initial_angle`, a start node's
    /// `initial_angle` too) to `[0, 2π)` with
    /// [`reduce_angle`], once, so that everything reading the model (the planner, the
    /// verifier, the plan's copy of the scenario) sees the same value. Parsing does it; call it
    /// on a model built in code. Reducing twice changes nothing.
    ///
    /// # Examples
    /// ```
    /// use datamule_format::{Format, ScenarioFile};
    /// let text = r#"(
    ///     field: (width: 100.0, height: 100.0),
    ///     agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw, start_angle: -1.0)],
    ///     end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw, initial_angle: 1e300)],
    ///     sensors: [(id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw)],
    /// )"#;
    /// let model = ScenarioFile::parse(text, Format::Ron, "example.ron")?;
    /// assert_eq!(model.agents[0].circle.angle, std::f64::consts::TAU - 1.0);
    /// assert!((0.0..std::f64::consts::TAU).contains(&model.end_nodes[0].circle.angle));
    /// # Ok::<(), datamule_format::ScenarioError>(())
    /// ```
    pub fn reduce_angles(&mut self) {
        let circles = self
            .agents
            .iter_mut()
            .map(|node| &mut node.circle)
            .chain(self.end_nodes.iter_mut().map(|node| &mut node.circle))
            .chain(self.sensors.iter_mut().map(|node| &mut node.circle));
        for circle in circles {
            circle.angle = reduce_angle(circle.angle);
        }
        for start in &mut self.agents {
            start.initial_angle = start.initial_angle.map(reduce_angle);
        }
    }

    /// Parses text in the given format.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] with line and column.
    pub fn parse(text: &str, format: Format, origin: &str) -> Result<ScenarioFile, ScenarioError> {
        match format {
            Format::Ron => ScenarioFile::from_ron_str(text, origin),
            Format::Json => ScenarioFile::from_json_str(text, origin),
        }
    }

    /// Every node's circle with the node it belongs to, in file order: the start nodes
    /// (`agents`), then `end_nodes`, then `sensors`.
    pub fn circles(&self) -> impl Iterator<Item = (Subject, &CircleSpec)> {
        let starts = self.agents.iter().enumerate().map(|(index, node)| {
            let id = node.circle.id.clone();
            (Subject::Start { index, id }, &node.circle)
        });
        let ends = self.end_nodes.iter().enumerate().map(|(index, node)| {
            let id = node.circle.id.clone();
            (Subject::End { index, id }, &node.circle)
        });
        let sensors = self.sensors.iter().enumerate().map(|(index, node)| {
            let id = node.circle.id.clone();
            (Subject::Sensor { index, id }, &node.circle)
        });
        starts.chain(ends).chain(sensors)
    }

    /// The model as pretty RON (with `#![enable(implicit_some)]`), ending with a newline.
    pub fn to_ron_string(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .struct_names(false)
            .depth_limit(2)
            .indentor("  ".to_string())
            .extensions(ron::extensions::Extensions::IMPLICIT_SOME);
        // Serialising plain data structs (no maps with non-string keys) cannot fail.
        let mut text = ron::Options::default()
            .to_string_pretty(self, config)
            .unwrap_or_default();
        text.push('\n');
        text
    }

    /// The model as pretty JSON, ending with a newline.
    pub fn to_json_string(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }
}

/// `angle` reduced to `[0, 2π)` (`rem_euclid`, with the `2π` it returns for tiny negative
/// angles mapped to 0), so a second reduction changes nothing; NaN and infinities are kept (and
/// reported by validation). Far from zero the result is exact arithmetic on the `f64` given, not
/// the angle meant: at 1e15 rad one ulp is already 0.125 rad.
///
/// # Examples
/// ```
/// use datamule_format::scenario::reduce_angle;
/// use std::f64::consts::TAU;
/// assert_eq!(reduce_angle(-1e-20), 0.0);
/// assert_eq!(reduce_angle(TAU + 1.0), (TAU + 1.0) - TAU);
/// let once = reduce_angle(-7e22);
/// assert!((0.0..TAU).contains(&once) && reduce_angle(once) == once);
/// assert!(reduce_angle(f64::NAN).is_nan());
/// ```
pub fn reduce_angle(angle: f64) -> f64 {
    if !angle.is_finite() {
        return angle;
    }
    let reduced = angle.rem_euclid(std::f64::consts::TAU);
    if reduced >= std::f64::consts::TAU {
        0.0
    } else {
        reduced
    }
}

/// `text` without a leading UTF-8 byte-order mark (U+FEFF), which some editors write.
///
/// # Examples
/// ```
/// assert_eq!(datamule_format::scenario::strip_bom("\u{feff}(x: 1)"), "(x: 1)");
/// assert_eq!(datamule_format::scenario::strip_bom("(x: 1)"), "(x: 1)");
/// ```
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// serde_json appends " at line L column C" to its messages; the position is reported apart.
fn strip_json_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(pos) => message[..pos].to_string(),
        None => message.to_string(),
    }
}

fn default_boundary() -> bool {
    true
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::node::DEFAULT_NODE_DATA;

    /// The small valid scenario of every crate's tests.
    pub(crate) const SMALL: &str = datamule_testkit::fixtures::SMALL_SCENARIO;

    #[test]
    fn json_round_trip_gives_the_same_model() {
        let model = ScenarioFile::from_ron_str(SMALL, "<ron>").expect("valid");
        let json = model.to_json_string();
        let again = ScenarioFile::from_json_str(&json, "<json>").expect("valid json");
        assert_eq!(again, model);
        let ron = model.to_ron_string();
        let again = ScenarioFile::from_ron_str(&ron, "<ron>").expect("valid ron");
        assert_eq!(again, model);
    }

    #[test]
    fn unknown_field_is_a_parse_error_with_position() {
        let text = SMALL.replace("radius: 5.0,", "radius: 5.0, colour: 3,");
        match ScenarioFile::from_ron_str(&text, "<ron>") {
            Err(ScenarioError::Parse {
                line,
                column,
                message,
                ..
            }) => {
                assert_eq!(line, 6);
                assert!(column > 1);
                assert!(message.contains("colour"), "{message}");
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    #[test]
    fn json_errors_carry_line_and_column() {
        let text = "{\n  \"field\": {\"width\": 1.0, \"height\": 1.0},\n  \"oops\": 1\n}";
        match ScenarioFile::from_json_str(text, "<json>") {
            Err(ScenarioError::Parse {
                line,
                column,
                message,
                ..
            }) => {
                assert_eq!(line, 3);
                assert!(column > 1);
                assert!(message.contains("oops"), "{message}");
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    #[test]
    fn format_detection() {
        assert_eq!(Format::detect(Some(Path::new("a.json")), "("), Format::Json);
        assert_eq!(Format::detect(Some(Path::new("a.RON")), "{"), Format::Ron);
        assert_eq!(Format::detect(None, "  \n{"), Format::Json);
        assert_eq!(Format::detect(Some(Path::new("a.txt")), "("), Format::Ron);
    }

    #[test]
    fn each_kind_accepts_only_its_own_angle_field() {
        // A start node has both: the robot's `start_angle` and its own `initial_angle`.
        let start_with_initial =
            SMALL.replace("rotation: ccw)]", "rotation: ccw, initial_angle: 1.0)]");
        let model = ScenarioFile::from_ron_str(&start_with_initial, "<ron>").expect("accepted");
        assert_eq!(model.agents[0].initial_angle, Some(1.0));
        let end_with_start = SMALL.replace(
            "rotation: counter_clockwise)]",
            "rotation: counter_clockwise, start_angle: 1.0)]",
        );
        assert_ne!(end_with_start, SMALL);
        let error = ScenarioFile::from_ron_str(&end_with_start, "<ron>").expect_err("rejected");
        assert!(error.to_string().contains("start_angle"), "{error}");
        let sensor_with_start = SMALL.replace("rotation: cw,", "rotation: cw, start_angle: 1.0,");
        let error = ScenarioFile::from_ron_str(&sensor_with_start, "<ron>").expect_err("rejected");
        assert!(error.to_string().contains("start_angle"), "{error}");
        let model = ScenarioFile::from_ron_str(SMALL, "<ron>").expect("valid");
        assert_eq!(model.agents[0].circle.angle, 0.0);
        assert_eq!(model.sensors[0].priority, 1);
        assert_eq!(model.sensors[0].data, DEFAULT_NODE_DATA);
    }

    #[test]
    fn a_missing_node_field_names_the_node_type() {
        let text = SMALL.replace(
            "(id: \"E1\", center: (90.0, 10.0), radius: 4.0,",
            "(id: \"E1\", center: (90.0, 10.0),",
        );
        let error = ScenarioFile::from_ron_str(&text, "<ron>").expect_err("rejected");
        assert!(
            error.to_string().contains("`radius` in `EndSpec`"),
            "{error}"
        );
    }

    #[test]
    fn circles_lists_every_node_in_file_order() {
        let model = ScenarioFile::from_ron_str(SMALL, "<ron>").expect("valid");
        let subjects: Vec<String> = model
            .circles()
            .map(|(subject, _)| subject.to_string())
            .collect();
        assert_eq!(
            subjects,
            vec![
                "start node `S1` (agents[0])",
                "end node `E1` (end_nodes[0])",
                "sensor node `N1` (sensors[0])",
                "sensor node `N2` (sensors[1])",
            ]
        );
        let radii: Vec<f64> = model.circles().map(|(_, circle)| circle.radius).collect();
        assert_eq!(radii, vec![4.0, 4.0, 5.0, 8.0]);
    }
}
