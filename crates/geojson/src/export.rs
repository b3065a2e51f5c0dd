//! [`PlanFile`](datamule_format::PlanFile) → GeoJSON: each agent's path as a LineString (arcs densified within a chord
//! error), the visits as Points, and optionally the nodes and obstacles, in the coordinates the
//! scenario was imported from ([`plan_geojson`](crate::export::plan_geojson)).

use std::collections::HashMap;

use datamule_format::{
    CircleSpec, PlanFile, ProjectionKind, RotationSpec, ScenarioFile, SegmentRecord, Subject,
    VisitRecord,
};
use geojson::{Feature, Geometry, JsonObject};
use serde_json::{Value, json};

use crate::error::GeoJsonError;
use crate::projection::LocalProjection;

/// The default chord error of densified arcs, metres.
pub const DEFAULT_CHORD_ERROR: f64 = 0.05;

/// Options of [`plan_geojson`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// The largest distance between an arc and its chords, metres (default
    /// [`DEFAULT_CHORD_ERROR`]).
    pub chord_error: f64,
    /// Also write the nodes (Points with their role and properties) and obstacles (Polygons)
    /// (default `true`).
    pub scenario: bool,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            chord_error: DEFAULT_CHORD_ERROR,
            scenario: true,
        }
    }
}

/// The number of equal chords that keep an arc of `radius` and `sweep` within `chord_error`:
/// a chord spanning the angle `θ` is at most `radius · (1 − cos(θ/2))` from its arc.
///
/// ```
/// use datamule_geojson::export::arc_pieces;
/// // A quarter circle of radius 4 m within 5 cm: θ ≤ 2·acos(1 − 0.05/4) ≈ 0.316 rad.
/// assert_eq!(arc_pieces(4.0, std::f64::consts::FRAC_PI_2, 0.05), 5);
/// ```
pub fn arc_pieces(radius: f64, sweep: f64, chord_error: f64) -> usize {
    let cos = (1.0 - chord_error / radius).max(-1.0);
    let step = (2.0 * cos.acos()).min(std::f64::consts::FRAC_PI_2);
    let pieces = (sweep.abs() / step).ceil();
    if pieces.is_finite() {
        (pieces as usize).max(1)
    } else {
        1
    }
}

/// An agent's path as field points: every segment's start, each arc cut into
/// [`arc_pieces`] chords, and the last segment's end.
pub fn densify(segments: &[SegmentRecord], chord_error: f64) -> Vec<[f64; 2]> {
    let mut points: Vec<[f64; 2]> = Vec::new();
    for segment in segments {
        match *segment {
            SegmentRecord::Line { from, to, .. } => {
                if points.is_empty() {
                    points.push(from);
                }
                points.push(to);
            }
            SegmentRecord::Arc {
                center,
                radius,
                start_angle,
                sweep,
                ..
            } => {
                let at = |angle: f64| {
                    [
                        center[0] + radius * angle.cos(),
                        center[1] + radius * angle.sin(),
                    ]
                };
                if points.is_empty() {
                    points.push(at(start_angle));
                }
                let n = arc_pieces(radius, sweep, chord_error);
                for i in 1..=n {
                    points.push(at(start_angle + sweep * i as f64 / n as f64));
                }
            }
        }
    }
    points
}

/// The plan as a GeoJSON FeatureCollection text (one feature per line): per agent a
/// LineString (`kind: "path"`), one Point per visit (`kind: "visit"`), and with
/// `options.scenario` the nodes (`role`, as `datamule import` reads them) and obstacles.
/// Positions are in the scenario's input coordinates (longitude/latitude when it was imported
/// from them, else field metres).
///
/// ```
/// use datamule_geojson::{ExportOptions, plan_geojson};
/// let scenario = datamule::Scenario::from_ron_str(datamule::PAPER_SCENARIO)?;
/// let options = datamule::PlanOptions::new(2).seed(1);
/// # let mut model = scenario.model().clone();
/// # model.solver.cluster.cycles = Some(5);
/// # model.solver.dynamic.cycles = Some(2);
/// # let scenario = datamule::Scenario::from_file_model(model)?;
/// let plan = datamule::plan(&scenario, &options)?;
/// let text = plan_geojson(&plan, &ExportOptions::default())?;
/// let parsed: geojson::GeoJson = text.parse()?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`GeoJsonError::Option`] for a chord error that is not positive, [`GeoJsonError::Reference`]
/// for a scenario `geo` that cannot be used or a visit of a node the scenario lacks.
pub fn plan_geojson(plan: &PlanFile, options: &ExportOptions) -> Result<String, GeoJsonError> {
    let chord = options.chord_error;
    if !(chord.is_finite() && chord > 0.0) {
        return Err(GeoJsonError::Option {
            name: "--chord-error",
            expected: "a positive number of metres",
            value: chord,
        });
    }
    let scenario = &plan.scenario;
    let projection = match &scenario.geo {
        Some(reference) => LocalProjection::new(reference.clone())?,
        None => LocalProjection::metres([0.0, 0.0], None),
    };
    let map = |p: [f64; 2]| projection.inverse(p).map(|q| q.to_vec());
    let circles: HashMap<&str, (Subject, &CircleSpec)> = scenario
        .circles()
        .map(|(subject, circle)| (circle.id.as_str(), (subject, circle)))
        .collect();
    let mut features = Vec::new();
    for agent in &plan.agents {
        let points: Vec<Vec<f64>> = densify(&agent.segments, chord)
            .into_iter()
            .map(map)
            .collect::<Result<_, _>>()?;
        let properties = json!({
            "kind": "path",
            "agent": agent.agent + 1,
            "k": plan.k,
            "start": agent.start,
            "end": agent.end,
            "sequence": agent.sequence,
            "t_full": agent.t_full,
            "chord_error": chord,
        });
        features.push(feature(Geometry::new_line_string(points), properties));
        let visits = agent.start_visit.iter().chain(&agent.visits);
        for visit in visits.chain(std::iter::once(&agent.end_visit)) {
            let (_, circle) = circles.get(visit.node.as_str()).ok_or_else(|| {
                GeoJsonError::Reference(format!(
                    "a visit of node `{}`, which the scenario lacks",
                    visit.node
                ))
            })?;
            features.push(visit_feature(visit, circle, agent.agent + 1, &map)?);
        }
    }
    if options.scenario {
        features.extend(scenario_features(scenario, &map)?);
    }
    let mut members = JsonObject::new();
    if let Some(name) = &scenario.name {
        members.insert("name".into(), Value::String(name.clone()));
    }
    if let Some(reference) = &scenario.geo
        && reference.projection == ProjectionKind::Metres
        && let Some(crs) = &reference.crs
    {
        members.insert(
            "crs".into(),
            json!({"type": "name", "properties": {"name": crs}}),
        );
    }
    Ok(collection_text(&members, &features))
}

/// The nodes and obstacles of a scenario as features, with the properties `import` reads.
fn scenario_features(
    scenario: &ScenarioFile,
    map: &impl Fn([f64; 2]) -> Result<Vec<f64>, GeoJsonError>,
) -> Result<Vec<Feature>, GeoJsonError> {
    let mut features = Vec::new();
    for (subject, circle) in scenario.circles() {
        let rotation = match circle.rotation {
            RotationSpec::Clockwise => "cw",
            RotationSpec::CounterClockwise => "ccw",
        };
        let mut properties = json!({
            "id": circle.id,
            "radius": circle.radius,
            "rotation": rotation,
        });
        let extra = match subject {
            Subject::Start { index, .. } => {
                let start = &scenario.agents[index];
                let mut start_properties = json!({"role": "start", "start_angle": circle.angle});
                if let Some(angle) = start.initial_angle {
                    merge(&mut start_properties, json!({"initial_angle": angle}));
                }
                if start.data != 0.0 {
                    merge(&mut start_properties, json!({"data": start.data}));
                }
                start_properties
            }
            Subject::End { .. } => json!({"role": "end", "initial_angle": circle.angle}),
            Subject::Sensor { index, .. } => {
                let sensor = &scenario.sensors[index];
                json!({"role": "sensor", "initial_angle": circle.angle, "data": sensor.data, "priority": sensor.priority})
            }
            _ => json!({}),
        };
        merge(&mut properties, extra);
        features.push(feature(
            Geometry::new_point(map(circle.center)?),
            properties,
        ));
    }
    for (index, obstacle) in scenario.obstacles.iter().enumerate() {
        let mut ring: Vec<Vec<f64>> = obstacle
            .vertices
            .iter()
            .map(|&p| map(p))
            .collect::<Result<_, _>>()?;
        if let Some(first) = ring.first().cloned() {
            ring.push(first);
        }
        let properties = json!({"role": "obstacle", "id": format!("o{}", index + 1)});
        features.push(feature(Geometry::new_polygon(vec![ring]), properties));
    }
    Ok(features)
}

fn visit_feature(
    visit: &VisitRecord,
    circle: &CircleSpec,
    agent: usize,
    map: &impl Fn([f64; 2]) -> Result<Vec<f64>, GeoJsonError>,
) -> Result<Feature, GeoJsonError> {
    let at = [
        circle.center[0] + circle.radius * visit.arrival_angle.cos(),
        circle.center[1] + circle.radius * visit.arrival_angle.sin(),
    ];
    let properties = json!({
        "kind": "visit",
        "node": visit.node,
        "agent": agent,
        "arrival": visit.arrival,
        "departure": visit.leave,
        "zone": visit.zone,
        "distance": visit.distance,
        "download_time": visit.download_time,
        "loops": visit.loops,
    });
    Ok(feature(Geometry::new_point(map(at)?), properties))
}

fn merge(into: &mut Value, from: Value) {
    if let (Value::Object(into), Value::Object(from)) = (into, from) {
        into.extend(from);
    }
}

fn feature(geometry: Geometry, properties: Value) -> Feature {
    Feature {
        geometry: Some(geometry),
        properties: match properties {
            Value::Object(map) => Some(map),
            _ => None,
        },
        ..Feature::default()
    }
}

/// `{"type": "FeatureCollection", members..., "features": [...]}` with one feature a line.
fn collection_text(members: &JsonObject, features: &[Feature]) -> String {
    let mut text = String::from("{\"type\":\"FeatureCollection\"");
    for (key, value) in members {
        text.push_str(&format!(",{}:{}", Value::String(key.clone()), value));
    }
    text.push_str(",\"features\":[\n");
    let lines: Vec<String> = features
        .iter()
        .map(|f| serde_json::to_string(f).unwrap_or_default())
        .collect();
    text.push_str(&lines.join(",\n"));
    text.push_str("\n]}\n");
    text
}
