//! Reading a node's properties: typed values with the scenario format's names and defaults.

use datamule_format::RotationSpec;
use geojson::JsonObject;
use serde_json::Value;

use crate::error::FeatureProblem;

/// A node's role, from its `role` property.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// A start node (`agents`).
    Start,
    /// An end node.
    End,
    /// A sensor node.
    Sensor,
}

impl Role {
    /// The role as written.
    pub fn name(self) -> &'static str {
        match self {
            Role::Start => "start",
            Role::End => "end",
            Role::Sensor => "sensor",
        }
    }

    /// The prefix of generated ids (`S1`, `E1`, `N1`).
    pub fn prefix(self) -> &'static str {
        match self {
            Role::Start => "S",
            Role::End => "E",
            Role::Sensor => "N",
        }
    }

    /// The properties a node of this role reads (besides `name`, `description`, `marker-*`).
    pub fn known(self) -> &'static str {
        match self {
            Role::Start => "role, id, radius, rotation, start_angle, initial_angle, data",
            Role::End => "role, id, radius, rotation, initial_angle",
            Role::Sensor => "role, id, radius, rotation, initial_angle, data, priority",
        }
    }

    fn reads(self, key: &str) -> bool {
        let common = matches!(
            key,
            "role" | "id" | "radius" | "rotation" | "name" | "description"
        ) || key.starts_with("marker-");
        common
            || match self {
                Role::Start => matches!(key, "start_angle" | "initial_angle" | "data"),
                Role::End => key == "initial_angle",
                Role::Sensor => matches!(key, "initial_angle" | "data" | "priority"),
            }
    }
}

/// The `role` of a feature: `None` when absent.
pub fn role(properties: Option<&JsonObject>) -> Result<Option<String>, FeatureProblem> {
    match properties.and_then(|p| p.get("role")) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(role)) => Ok(Some(role.clone())),
        Some(other) => Err(type_error("role", "a string", other)),
    }
}

/// The label naming a feature in errors: its `id` property, its GeoJSON `id`, or its `name`.
pub fn label(feature: &geojson::Feature) -> Option<String> {
    let property = |key: &str| match feature.property(key) {
        Some(Value::String(s)) => Some(s.clone()),
        Some(Value::Number(n)) => Some(n.to_string()),
        _ => None,
    };
    property("id")
        .or_else(|| match &feature.id {
            Some(geojson::feature::Id::String(s)) => Some(s.clone()),
            Some(geojson::feature::Id::Number(n)) => Some(n.to_string()),
            None => None,
        })
        .or_else(|| property("name"))
}

/// The node's own properties, read and checked against its role.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeProperties {
    /// `id` (a string, or an integer written as a string), if given.
    pub id: Option<String>,
    /// `radius`, metres.
    pub radius: f64,
    /// `rotation` (default counter-clockwise).
    pub rotation: RotationSpec,
    /// `start_angle` / `initial_angle`, radians (default 0).
    pub angle: f64,
    /// A start node's `initial_angle` (the node's angle at t = 0), radians, if given.
    pub node_angle: Option<f64>,
    /// `data`, bytes (sensors: default 500 000; start nodes: default 0).
    pub data: f64,
    /// `priority` (sensors, default 1).
    pub priority: u32,
}

/// Reads a node's properties; `radius` defaults to `default_radius`.
pub fn node(
    role: Role,
    properties: Option<&JsonObject>,
    default_radius: f64,
) -> Result<NodeProperties, FeatureProblem> {
    let empty = JsonObject::new();
    let properties = properties.unwrap_or(&empty);
    if let Some(key) = properties.keys().find(|key| !role.reads(key)) {
        return Err(FeatureProblem::UnknownProperty {
            key: key.clone(),
            role: role.name(),
            known: role.known(),
        });
    }
    let id = match properties.get("id") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) if !s.is_empty() => Some(s.clone()),
        Some(Value::Number(n)) if n.is_u64() || n.is_i64() => Some(n.to_string()),
        Some(other) => return Err(type_error("id", "a non-empty string or an integer", other)),
    };
    let rotation = match properties.get("rotation") {
        None | Some(Value::Null) => RotationSpec::CounterClockwise,
        Some(Value::String(s)) => match s.as_str() {
            "ccw" | "counter_clockwise" => RotationSpec::CounterClockwise,
            "cw" | "clockwise" => RotationSpec::Clockwise,
            _ => {
                return Err(type_error(
                    "rotation",
                    "`cw` or `ccw`",
                    &Value::String(s.clone()),
                ));
            }
        },
        Some(other) => return Err(type_error("rotation", "`cw` or `ccw`", other)),
    };
    let angle_key = match role {
        Role::Start => "start_angle",
        Role::End | Role::Sensor => "initial_angle",
    };
    let priority = match properties.get("priority") {
        None | Some(Value::Null) => 1,
        Some(Value::Number(n)) => n
            .as_u64()
            .and_then(|p| u32::try_from(p).ok())
            .filter(|&p| p >= 1)
            .ok_or_else(|| {
                type_error("priority", "a positive integer", &Value::Number(n.clone()))
            })?,
        Some(other) => return Err(type_error("priority", "a positive integer", other)),
    };
    let default_data = match role {
        Role::Start => 0.0,
        Role::End | Role::Sensor => datamule_format::DEFAULT_NODE_DATA,
    };
    let node_angle = match role {
        Role::Start => number(properties, "initial_angle")?,
        Role::End | Role::Sensor => None,
    };
    Ok(NodeProperties {
        id,
        radius: number(properties, "radius")?.unwrap_or(default_radius),
        rotation,
        angle: number(properties, angle_key)?.unwrap_or(0.0),
        node_angle,
        data: number(properties, "data")?.unwrap_or(default_data),
        priority,
    })
}

/// A finite number property, `None` when absent.
fn number(properties: &JsonObject, key: &str) -> Result<Option<f64>, FeatureProblem> {
    match properties.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Number(n)) => match n.as_f64() {
            Some(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(type_error(
                key,
                "a finite number",
                &Value::Number(n.clone()),
            )),
        },
        Some(other) => Err(type_error(key, "a number", other)),
    }
}

fn type_error(key: &str, expected: &'static str, found: &Value) -> FeatureProblem {
    FeatureProblem::PropertyType {
        key: key.to_string(),
        expected,
        found: found.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn props(json: &str) -> JsonObject {
        serde_json::from_str(json).expect("object")
    }

    #[test]
    fn defaults_mirror_the_scenario_format() {
        let read = node(Role::Sensor, Some(&props(r#"{"role":"sensor"}"#)), 5.0).expect("ok");
        assert_eq!(read.id, None);
        assert_eq!(read.radius, 5.0);
        assert_eq!(read.rotation, RotationSpec::CounterClockwise);
        assert_eq!(read.angle, 0.0);
        assert_eq!(read.data, datamule_format::DEFAULT_NODE_DATA);
        assert_eq!(read.priority, 1);
        let read = node(
            Role::Sensor,
            Some(&props(
                r#"{"id":7,"radius":6.5,"rotation":"cw","initial_angle":1.5,"data":1000,"priority":2}"#,
            )),
            5.0,
        )
        .expect("ok");
        assert_eq!(read.id.as_deref(), Some("7"));
        assert_eq!(
            (
                read.radius,
                read.rotation,
                read.angle,
                read.data,
                read.priority
            ),
            (6.5, RotationSpec::Clockwise, 1.5, 1000.0, 2)
        );
    }

    #[test]
    fn a_start_node_reads_its_node_angle_and_data() {
        let beside = node(Role::Start, Some(&props(r#"{"start_angle":1}"#)), 5.0).expect("ok");
        assert_eq!(
            (beside.angle, beside.node_angle, beside.data),
            (1.0, None, 0.0)
        );
        let reading = node(
            Role::Start,
            Some(&props(r#"{"start_angle":1,"initial_angle":2,"data":300}"#)),
            5.0,
        )
        .expect("ok");
        assert_eq!(
            (reading.angle, reading.node_angle, reading.data),
            (1.0, Some(2.0), 300.0)
        );
    }

    #[test]
    fn ill_typed_and_unknown_properties_are_named() {
        let error = node(Role::Sensor, Some(&props(r#"{"radius":"big"}"#)), 5.0).unwrap_err();
        assert!(
            error.to_string().contains("`radius` must be a number"),
            "{error}"
        );
        let error = node(Role::Sensor, Some(&props(r#"{"priority":1.5}"#)), 5.0).unwrap_err();
        assert!(error.to_string().contains("`priority`"), "{error}");
        let error = node(Role::Sensor, Some(&props(r#"{"priority":0}"#)), 5.0).unwrap_err();
        assert!(error.to_string().contains("positive integer"), "{error}");
        let error = node(Role::Start, Some(&props(r#"{"priority":1}"#)), 5.0).unwrap_err();
        assert!(
            error.to_string().contains("unknown property `priority`"),
            "{error}"
        );
        let error = node(Role::End, Some(&props(r#"{"data":1}"#)), 5.0).unwrap_err();
        assert!(
            error.to_string().contains("unknown property `data`"),
            "{error}"
        );
        let error = node(Role::End, Some(&props(r#"{"rotation":"left"}"#)), 5.0).unwrap_err();
        assert!(error.to_string().contains("`rotation`"), "{error}");
        assert!(node(Role::End, Some(&props(r#"{"marker-color":"red"}"#)), 5.0).is_ok());
    }
}
