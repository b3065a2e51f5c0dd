//! The nodes of a scenario file: one circle type ([`CircleSpec`]) shared by start, end and
//! sensor nodes ([`StartSpec`], [`EndSpec`], [`SensorSpec`]).
//!
//! The file format predates the shared type and stays as it was: each kind is read and written
//! through a private flat struct with exactly its fields, in their order (`start_angle` for a
//! start node, `initial_angle` for end and sensor nodes), unknown fields rejected, defaults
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(from = "StartSpecRepr", into = "StartSpecRepr")]
pub struct StartSpec {
    /// The start circle; `angle` is the robot's polar angle at time 0.
    pub circle: CircleSpec,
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
        } = repr;
        StartSpec {
            circle: CircleSpec {
                id,
                center,
                radius,
                rotation,
                angle: start_angle,
            },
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
