//! The nodes of a scenario file: one circle type ([`CircleSpec`]) shared by start, end and
//! sensor nodes ([`StartSpec`], [`EndSpec`], [`SensorSpec`]).
//!
//! The file format predates the shared type and stays as it was: each kind is read and written
//! through a private flat struct with exactly its fields, in their order (`start_angle`, then
//! the optional `initial_angle` and `data`, for a start node; `initial_angle` for end and
//! sensor nodes), unknown fields rejected, defaults
//! filled in, and named as the public type in error messages.

use serde::{Deserialize, Serialize};

/// Default data stored per sensor node `g_i` in bytes (paper: 0.5 MB).
pub const DEFAULT_NODE_DATA: f64 = 500_000.0;

/// The sense a circle is travelled in, as written in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "schema", schemars(transform = rotation_with_aliases))]
#[serde(rename_all = "snake_case")]
pub enum RotationSpec {
    /// Counter-clockwise (the paper's positive direction); also written `ccw`.
    #[serde(alias = "ccw")]
    CounterClockwise,
    /// Clockwise (the paper's negative direction); also written `cw`.
    #[serde(alias = "cw")]
    Clockwise,
}

/// The schema of [`RotationSpec`] lists the short spellings `ccw` and `cw` too (schemars leaves
/// serde aliases out).
#[cfg(feature = "schema")]
fn rotation_with_aliases(schema: &mut schemars::Schema) {
    let description = schema.get("description").cloned();
    *schema = schemars::json_schema!({
        "type": "string",
        "enum": ["counter_clockwise", "ccw", "clockwise", "cw"]
    });
    if let Some(description) = description {
        schema.insert("description".into(), description);
    }
}

/// The circle of a node, shared by start, end and sensor nodes: which node, where its circle
/// is, the sense it is travelled in and the polar angle at time 0.
///
/// In a file the angle is `start_angle` for a start node and `initial_angle` for end and sensor
/// nodes; everything else is written the same for all three.
#[derive(Debug, Clone, PartialEq)]
pub struct CircleSpec {
    /// Identifier, unique among all nodes (e.g. `"S1"`, `"E1"`, `"N1"`).
    pub id: String,
    /// Centre `[x, y]`, metres (RON: `(x, y)`).
    pub center: [f64; 2],
    /// Radius, metres, in `[Rmin, 2 Rmin]` (Assumption 1).
    pub radius: f64,
    /// Direction of travel on the circle (of the robot, or of the node and a robot serving it).
    pub rotation: RotationSpec,
    /// The polar angle at time 0, radians (default 0): the robot's on a start circle, the
    /// node's on an end or sensor circle.
    pub angle: f64,
}

/// A start node: the circle an agent starts on, and where on it (written `start_angle`).
///
/// The start node is a moving node like the others (Assumption 1 covers all `n'` nodes): it
/// moves on the start circle in the circle's rotation at the robots' speed, from
/// `initial_angle` at time 0, and may hold `data` for the robot to read before it leaves.
/// Robot and node drive the same circle at the same speed, so their distance is the fixed
/// chord between `start_angle` and `initial_angle`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(from = "StartSpecRepr", into = "StartSpecRepr")]
pub struct StartSpec {
    /// The start circle; `angle` is the robot's polar angle at time 0.
    pub circle: CircleSpec,
    /// Data stored at the start node, bytes (default 0: nothing to read).
    pub data: f64,
    /// The start node's polar angle at time 0, radians; `None` (the default) puts it beside
    /// the robot, at `circle.angle`.
    pub initial_angle: Option<f64>,
}

impl StartSpec {
    /// The start node's polar angle at time 0: `initial_angle`, or the robot's start angle.
    ///
    /// # Examples
    /// ```
    /// use datamule_format::{Format, ScenarioFile};
    /// let text = r#"(
    ///     field: (width: 100.0, height: 100.0),
    ///     agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw, start_angle: 1.0,
    ///               initial_angle: 2.0, data: 1000.0)],
    ///     end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
    ///     sensors: [(id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw)],
    /// )"#;
    /// let model = ScenarioFile::parse(text, Format::Ron, "example.ron")?;
    /// let start = &model.agents[0];
    /// assert_eq!((start.circle.angle, start.node_angle(), start.data), (1.0, 2.0, 1000.0));
    /// # Ok::<(), datamule_format::ScenarioError>(())
    /// ```
    pub fn node_angle(&self) -> f64 {
        self.initial_angle.unwrap_or(self.circle.angle)
    }
}

/// An end node: a moving node on its circle where the robots upload.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(from = "EndSpecRepr", into = "EndSpecRepr")]
pub struct EndSpec {
    /// The node's circle (written with `initial_angle`).
    pub circle: CircleSpec,
}

/// A sensor node moving on its data collection circle (Assumption 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(from = "SensorSpecRepr", into = "SensorSpecRepr")]
pub struct SensorSpec {
    /// The node's data collection circle (written with `initial_angle`).
    pub circle: CircleSpec,
    /// Stored data `g_i`, bytes (default [`DEFAULT_NODE_DATA`], 500 000).
    pub data: f64,
    /// Priority, a positive integer; 1 is the most urgent (default 1).
    pub priority: u32,
}

// ---------------------------------------------------------------------------------------------
// The node types as written: flat, with exactly the fields (and order) of the file format.
// Each is named (and expected, in error messages) as the public type it stands for.
// ---------------------------------------------------------------------------------------------

/// A start node as written.
#[derive(Clone, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(
    rename = "StartSpec",
    expecting = "struct StartSpec",
    deny_unknown_fields
)]
struct StartSpecRepr {
    id: String,
    center: [f64; 2],
    radius: f64,
    rotation: RotationSpec,
    #[serde(default)]
    start_angle: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    initial_angle: Option<f64>,
    #[serde(default, skip_serializing_if = "is_zero")]
    data: f64,
}

/// An end node as written.
#[derive(Clone, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename = "EndSpec", expecting = "struct EndSpec", deny_unknown_fields)]
struct EndSpecRepr {
    id: String,
    center: [f64; 2],
    radius: f64,
    rotation: RotationSpec,
    #[serde(default)]
    initial_angle: f64,
}

/// A sensor node as written.
#[derive(Clone, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(
    rename = "SensorSpec",
    expecting = "struct SensorSpec",
    deny_unknown_fields
)]
struct SensorSpecRepr {
    id: String,
    center: [f64; 2],
    radius: f64,
    rotation: RotationSpec,
    #[serde(default)]
    initial_angle: f64,
    #[serde(default = "default_node_data")]
    data: f64,
    #[serde(default = "default_priority")]
    priority: u32,
}

impl From<StartSpecRepr> for StartSpec {
    fn from(repr: StartSpecRepr) -> Self {
        let StartSpecRepr {
            id,
            center,
            radius,
            rotation,
            start_angle,
            initial_angle,
            data,
        } = repr;
        StartSpec {
            circle: CircleSpec {
                id,
                center,
                radius,
                rotation,
                angle: start_angle,
            },
            data,
            initial_angle,
        }
    }
}

impl From<StartSpec> for StartSpecRepr {
    fn from(spec: StartSpec) -> Self {
        let CircleSpec {
            id,
            center,
            radius,
            rotation,
            angle,
        } = spec.circle;
        StartSpecRepr {
            id,
            center,
            radius,
            rotation,
            start_angle: angle,
            initial_angle: spec.initial_angle,
            data: spec.data,
        }
    }
}

impl From<EndSpecRepr> for EndSpec {
    fn from(repr: EndSpecRepr) -> Self {
        let EndSpecRepr {
            id,
            center,
            radius,
            rotation,
            initial_angle,
        } = repr;
        EndSpec {
            circle: CircleSpec {
                id,
                center,
                radius,
                rotation,
                angle: initial_angle,
            },
        }
    }
}

impl From<EndSpec> for EndSpecRepr {
    fn from(spec: EndSpec) -> Self {
        let CircleSpec {
            id,
            center,
            radius,
            rotation,
            angle,
        } = spec.circle;
        EndSpecRepr {
            id,
            center,
            radius,
            rotation,
            initial_angle: angle,
        }
    }
}

impl From<SensorSpecRepr> for SensorSpec {
    fn from(repr: SensorSpecRepr) -> Self {
        let SensorSpecRepr {
            id,
            center,
            radius,
            rotation,
            initial_angle,
            data,
            priority,
        } = repr;
        SensorSpec {
            circle: CircleSpec {
                id,
                center,
                radius,
                rotation,
                angle: initial_angle,
            },
            data,
            priority,
        }
    }
}

impl From<SensorSpec> for SensorSpecRepr {
    fn from(spec: SensorSpec) -> Self {
        let CircleSpec {
            id,
            center,
            radius,
            rotation,
            angle,
        } = spec.circle;
        let SensorSpec { data, priority, .. } = spec;
        SensorSpecRepr {
            id,
            center,
            radius,
            rotation,
            initial_angle: angle,
            data,
            priority,
        }
    }
}

/// Whether a start node's data is the default 0 (left out when written, so files and plans
/// of scenarios without start data stay as they were).
fn is_zero(data: &f64) -> bool {
    *data == 0.0
}

fn default_node_data() -> f64 {
    DEFAULT_NODE_DATA
}

fn default_priority() -> u32 {
    1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_circles_are_written_with_the_fields_of_each_kind() {
        let circle = |id: &str| CircleSpec {
            id: id.into(),
            center: [1.0, 2.0],
            radius: 4.0,
            rotation: RotationSpec::Clockwise,
            angle: 0.5,
        };
        let start = StartSpec {
            circle: circle("S1"),
            data: 0.0,
            initial_angle: None,
        };
        let reading = StartSpec {
            circle: circle("S2"),
            data: 5.0,
            initial_angle: Some(1.5),
        };
        let end = EndSpec {
            circle: circle("E1"),
        };
        let sensor = SensorSpec {
            circle: circle("N1"),
            data: 10.0,
            priority: 2,
        };
        assert_eq!(
            serde_json::to_string(&start).expect("plain data"),
            r#"{"id":"S1","center":[1.0,2.0],"radius":4.0,"rotation":"clockwise","start_angle":0.5}"#
        );
        let written = serde_json::to_string(&reading).expect("plain data");
        assert_eq!(
            written,
            r#"{"id":"S2","center":[1.0,2.0],"radius":4.0,"rotation":"clockwise","start_angle":0.5,"initial_angle":1.5,"data":5.0}"#
        );
        let read: StartSpec = serde_json::from_str(&written).expect("round trip");
        assert_eq!((read.node_angle(), read.data), (1.5, 5.0));
        assert_eq!(start.node_angle(), 0.5);
        assert_eq!(
            serde_json::to_string(&end).expect("plain data"),
            r#"{"id":"E1","center":[1.0,2.0],"radius":4.0,"rotation":"clockwise","initial_angle":0.5}"#
        );
        assert_eq!(
            serde_json::to_string(&sensor).expect("plain data"),
            r#"{"id":"N1","center":[1.0,2.0],"radius":4.0,"rotation":"clockwise","initial_angle":0.5,"data":10.0,"priority":2}"#
        );
    }
}
