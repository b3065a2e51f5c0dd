//! GeoJSON FeatureCollection → [`ScenarioFile`](datamule_format::ScenarioFile):
//! [`import_str`](crate::import::import_str) with [`ImportOptions`](crate::import::ImportOptions).

use std::collections::HashSet;

use datamule_format::{
    CircleSpec, EndSpec, FieldSpec, ObstacleSpec, RateSpec, RobotSpec, ScenarioFile, SensorSpec,
    SolverSpec, StartSpec,
};
use geojson::{Feature, GeoJson, GeometryValue, JsonObject, Position};
use serde_json::Value;

use crate::crs::{CoordinateKind, CrsChoice, collection_crs, feature_crs};
use crate::error::{FeatureProblem, FeatureRef, GeoJsonError};
use crate::polygon::obstacle_ring;
use crate::projection::LocalProjection;
use crate::properties::{self, NodeProperties, Role};

/// The default margin around the bounding box of everything imported, metres.
pub const DEFAULT_MARGIN: f64 = 10.0;
/// The default radius of a node without a `radius` property, metres (within the default
/// robot's `[Rmin, 2 Rmin]` = `[4, 8]`).
pub const DEFAULT_RADIUS: f64 = 5.0;

/// Options of [`import_str`].
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// How coordinates are read (default [`CrsChoice::Auto`]).
    pub crs: CrsChoice,
    /// Metres added on every side of the bounding box (default [`DEFAULT_MARGIN`]).
    pub margin: f64,
    /// The radius of nodes without a `radius` property (default [`DEFAULT_RADIUS`]).
    pub radius: f64,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            crs: CrsChoice::Auto,
            margin: DEFAULT_MARGIN,
            radius: DEFAULT_RADIUS,
        }
    }
}

/// A scenario read from GeoJSON, with its projection.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The scenario (default robot, radio and solver; `geo` records the projection).
    pub scenario: ScenarioFile,
    /// The map from input coordinates to the field and back.
    pub projection: LocalProjection,
    /// The bound on the relative distance error of the projection over the field (0 for
    /// metres): see [`crate::projection`].
    pub relative_error: f64,
}

/// One feature, read but not yet projected.
enum Item {
    Node {
        role: Role,
        properties: NodeProperties,
        at: [f64; 2],
    },
    Obstacle {
        rings: Vec<Vec<[f64; 2]>>,
    },
}

/// Reads a GeoJSON FeatureCollection into a scenario: Points with a `role` are nodes, Polygons
/// (and each part of a MultiPolygon) obstacles. `origin` names the text in errors.
///
/// ```
/// use datamule_geojson::{ImportOptions, import_str};
/// let text = r#"{"type": "FeatureCollection", "features": [
///   {"type": "Feature", "properties": {"role": "start", "initial_angle": 0.5, "data": 1000},
///    "geometry": {"type": "Point", "coordinates": [-1.2500, 51.7500]}},
///   {"type": "Feature", "properties": {"role": "end"}, "geometry": {"type": "Point", "coordinates": [-1.2490, 51.7500]}},
///   {"type": "Feature", "properties": {"role": "sensor", "priority": 2}, "geometry": {"type": "Point", "coordinates": [-1.2495, 51.7504]}},
///   {"type": "Feature", "properties": {"name": "barn"}, "geometry": {"type": "Polygon", "coordinates":
///     [[[-1.2496, 51.7501], [-1.2494, 51.7501], [-1.2494, 51.7502], [-1.2496, 51.7501]]]}}
/// ]}"#;
/// let imported = import_str(text, "field.geojson", &ImportOptions::default())?;
/// let scenario = &imported.scenario;
/// assert_eq!((scenario.agents.len(), scenario.sensors.len(), scenario.obstacles.len()), (1, 1, 1));
/// assert_eq!(scenario.sensors[0].circle.id, "N1");
/// assert_eq!(scenario.sensors[0].priority, 2);
/// // The start node starts half a radian from its robot and holds 1000 bytes.
/// assert_eq!((scenario.agents[0].initial_angle, scenario.agents[0].data), (Some(0.5), 1000.0));
/// // About 69 m from start to end (0.001° of longitude at 51.75° N), plus the margins.
/// assert!((scenario.field.width - (69.1 + 2.0 * (10.0 + 5.0))).abs() < 0.5);
/// # Ok::<(), datamule_geojson::GeoJsonError>(())
/// ```
///
/// # Errors
/// A [`GeoJsonError`] naming the feature (1-based, with its id or name) for anything that is
/// not a field: see `docs/geojson.md`.
pub fn import_str(
    text: &str,
    origin: &str,
    options: &ImportOptions,
) -> Result<Imported, GeoJsonError> {
    check_option(
        "--margin",
        "finite and at least 0",
        options.margin,
        options.margin >= 0.0,
    )?;
    check_option("--radius", "positive", options.radius, options.radius > 0.0)?;
    let geojson: GeoJson = text.parse().map_err(|error| parse_error(error, origin))?;
    let collection = match geojson {
        GeoJson::FeatureCollection(collection) => collection,
        GeoJson::Feature(_) => return Err(not_collection(origin, "Feature")),
        GeoJson::Geometry(_) => return Err(not_collection(origin, "Geometry")),
    };
    let (kind, crs_name) =
        collection_crs(collection.foreign_members.as_ref(), options.crs, origin)?;
    let at = |index: usize, feature: &Feature| FeatureRef {
        index,
        label: properties::label(feature),
    };
    let fail = |index: usize, feature: &Feature, problem: FeatureProblem| GeoJsonError::Feature {
        origin: origin.to_string(),
        feature: at(index, feature),
        problem,
    };

    let mut items = Vec::with_capacity(collection.features.len());
    for (index, feature) in collection.features.iter().enumerate() {
        feature_crs(feature, &crs_name).map_err(|p| fail(index, feature, p))?;
        let item =
            read_feature(feature, kind, options.radius).map_err(|p| fail(index, feature, p))?;
        items.push(item);
    }

    // Project about the centre of everything's bounding box, then shift into the field.
    let all = items.iter().flat_map(|item| match item {
        Item::Node { at, .. } => vec![*at],
        Item::Obstacle { rings } => rings.iter().flatten().copied().collect(),
    });
    let Some(bbox) = bounding_box(all) else {
        return Err(GeoJsonError::Missing {
            origin: origin.to_string(),
            role: "sensor",
        });
    };
    let unshifted = match kind {
        CoordinateKind::LonLat => {
            let centre = [(bbox[0] + bbox[2]) / 2.0, (bbox[1] + bbox[3]) / 2.0];
            LocalProjection::transverse_mercator(round_to(centre, 1e6), [0.0, 0.0])?
        }
        CoordinateKind::Metres => LocalProjection::metres([0.0, 0.0], crs_name.clone()),
    };
    let mut projected = Vec::with_capacity(items.len());
    let mut extent: Vec<[f64; 2]> = Vec::new();
    for (index, item) in items.into_iter().enumerate() {
        let feature = &collection.features[index];
        let project = |p: [f64; 2]| {
            unshifted
                .project(p)
                .map_err(|_| fail(index, feature, FeatureProblem::Projection(p[0], p[1])))
        };
        match item {
            Item::Node {
                role,
                properties,
                at,
            } => {
                let centre = project(at)?;
                let r = properties.radius;
                extent.push([centre[0] - r, centre[1] - r]);
                extent.push([centre[0] + r, centre[1] + r]);
                projected.push((index, Projected::Node(role, properties, centre)));
            }
            Item::Obstacle { rings } => {
                for ring in rings {
                    let ring: Vec<[f64; 2]> =
                        ring.into_iter().map(project).collect::<Result<_, _>>()?;
                    extent.extend(&ring);
                    projected.push((index, Projected::Ring(ring)));
                }
            }
        }
    }
    let bbox = bounding_box(extent.into_iter()).unwrap_or([0.0; 4]);
    let offset = [
        floor_mm(bbox[0] - options.margin),
        floor_mm(bbox[1] - options.margin),
    ];
    let field = FieldSpec {
        width: ceil_mm(bbox[2] + options.margin - offset[0]),
        height: ceil_mm(bbox[3] + options.margin - offset[1]),
        boundary: true,
    };
    let mut reference = unshifted.reference().clone();
    reference.offset = offset;
    let projection = LocalProjection::new(reference)?;
    let shift = |p: [f64; 2]| [p[0] - offset[0], p[1] - offset[1]];

    let mut scenario = ScenarioFile {
        name: collection_name(collection.foreign_members.as_ref(), origin),
        field,
        robot: RobotSpec::default(),
        rate: RateSpec::default(),
        agents: Vec::new(),
        end_nodes: Vec::new(),
        sensors: Vec::new(),
        obstacles: Vec::new(),
        solver: SolverSpec::default(),
        seed: 0,
        geo: Some(projection.reference().clone()),
    };
    let mut ids = NodeIds::new(&projected, |index| {
        fail_duplicate(&fail, &collection.features, index)
    })?;
    for (index, item) in projected {
        let feature = &collection.features[index];
        match item {
            Projected::Node(role, properties, centre) => {
                let circle = CircleSpec {
                    id: ids.take(role, properties.id.clone()),
                    center: shift(centre),
                    radius: properties.radius,
                    rotation: properties.rotation,
                    angle: properties.angle,
                };
                match role {
                    Role::Start => scenario.agents.push(StartSpec {
                        circle,
                        data: properties.data,
                        initial_angle: properties.node_angle,
                    }),
                    Role::End => scenario.end_nodes.push(EndSpec { circle }),
                    Role::Sensor => scenario.sensors.push(SensorSpec {
                        circle,
                        data: properties.data,
                        priority: properties.priority,
                    }),
                }
            }
            Projected::Ring(ring) => {
                let ring: Vec<[f64; 2]> = ring.into_iter().map(shift).collect();
                let vertices = obstacle_ring(&ring).map_err(|p| fail(index, feature, p))?;
                scenario.obstacles.push(ObstacleSpec { vertices });
            }
        }
    }
    for (role, count) in [
        ("sensor", scenario.sensors.len()),
        ("start", scenario.agents.len()),
        ("end", scenario.end_nodes.len()),
    ] {
        if count == 0 {
            return Err(GeoJsonError::Missing {
                origin: origin.to_string(),
                role,
            });
        }
    }
    let relative_error = projection.relative_error_over(scenario.field.width);
    Ok(Imported {
        scenario,
        projection,
        relative_error,
    })
}

enum Projected {
    Node(Role, NodeProperties, [f64; 2]),
    Ring(Vec<[f64; 2]>),
}

/// Node ids: the ones written, and generated ones (`S1`, `E1`, `N1`, ... per role, 1-based,
/// skipping ids written elsewhere) for the rest.
struct NodeIds {
    used: HashSet<String>,
    next: [usize; 3],
}

impl NodeIds {
    fn new(
        items: &[(usize, Projected)],
        duplicate: impl Fn(usize) -> GeoJsonError,
    ) -> Result<NodeIds, GeoJsonError> {
        let mut used = HashSet::new();
        for (index, item) in items {
            if let Projected::Node(_, NodeProperties { id: Some(id), .. }, _) = item
                && !used.insert(id.clone())
            {
                return Err(duplicate(*index));
            }
        }
        Ok(NodeIds { used, next: [0; 3] })
    }

    fn take(&mut self, role: Role, written: Option<String>) -> String {
        if let Some(id) = written {
            return id;
        }
        let slot = &mut self.next[role as usize];
        loop {
            *slot += 1;
            let id = format!("{}{}", role.prefix(), slot);
            if self.used.insert(id.clone()) {
                return id;
            }
        }
    }
}

fn fail_duplicate(
    fail: &impl Fn(usize, &Feature, FeatureProblem) -> GeoJsonError,
    features: &[Feature],
    index: usize,
) -> GeoJsonError {
    let feature = &features[index];
    let id = properties::label(feature).unwrap_or_default();
    fail(index, feature, FeatureProblem::DuplicateId(id))
}

fn read_feature(
    feature: &Feature,
    kind: CoordinateKind,
    radius: f64,
) -> Result<Item, FeatureProblem> {
    let geometry = feature
        .geometry
        .as_ref()
        .ok_or(FeatureProblem::NoGeometry)?;
    let role = properties::role(feature.properties.as_ref())?;
    let position = |p: &Position| position(p, kind);
    match &geometry.value {
        GeometryValue::Point { coordinates } => {
            let role = match role.as_deref() {
                None => return Err(FeatureProblem::MissingRole),
                Some("sensor") => Role::Sensor,
                Some("start") => Role::Start,
                Some("end") => Role::End,
                Some("obstacle") => {
                    return Err(FeatureProblem::RoleGeometry {
                        role: "obstacle".into(),
                        found: "Point",
                    });
                }
                Some(other) => return Err(FeatureProblem::UnknownRole(other.to_string())),
            };
            let properties = properties::node(role, feature.properties.as_ref(), radius)?;
            Ok(Item::Node {
                role,
                properties,
                at: position(coordinates)?,
            })
        }
        GeometryValue::Polygon { .. } | GeometryValue::MultiPolygon { .. }
            if role.as_deref().is_some_and(|r| r != "obstacle") =>
        {
            let role = role.unwrap_or_default();
            if matches!(role.as_str(), "sensor" | "start" | "end") {
                Err(FeatureProblem::RoleGeometry {
                    role,
                    found: geometry.value.type_name(),
                })
            } else {
                Err(FeatureProblem::UnknownRole(role))
            }
        }
        GeometryValue::Polygon { coordinates } => Ok(Item::Obstacle {
            rings: vec![outer_ring(coordinates, position)?],
        }),
        GeometryValue::MultiPolygon { coordinates } => Ok(Item::Obstacle {
            rings: coordinates
                .iter()
                .map(|polygon| outer_ring(polygon, position))
                .collect::<Result<_, _>>()?,
        }),
        other => Err(FeatureProblem::UnsupportedGeometry {
            found: other.type_name(),
        }),
    }
}

fn outer_ring(
    polygon: &[Vec<Position>],
    position: impl Fn(&Position) -> Result<[f64; 2], FeatureProblem>,
) -> Result<Vec<[f64; 2]>, FeatureProblem> {
    match polygon {
        [] => Err(FeatureProblem::TooFewVertices(0)),
        [outer] => outer.iter().map(position).collect(),
        [_, holes @ ..] => Err(FeatureProblem::Holes(holes.len())),
    }
}

/// A position's first two coordinates (an altitude is ignored), checked for its kind.
fn position(p: &Position, kind: CoordinateKind) -> Result<[f64; 2], FeatureProblem> {
    let values = p.as_slice();
    if !values.iter().all(|v| v.is_finite()) {
        return Err(FeatureProblem::NotFinite(values.to_vec()));
    }
    let point = [values[0], values[1]];
    if kind == CoordinateKind::LonLat && (point[0].abs() > 180.0 || point[1].abs() > 90.0) {
        return Err(FeatureProblem::NotLonLat(point[0], point[1]));
    }
    Ok(point)
}

fn bounding_box(points: impl Iterator<Item = [f64; 2]>) -> Option<[f64; 4]> {
    points.fold(None, |bbox, [x, y]| {
        Some(match bbox {
            None => [x, y, x, y],
            Some([a, b, c, d]) => [a.min(x), b.min(y), c.max(x), d.max(y)],
        })
    })
}

fn round_to(point: [f64; 2], scale: f64) -> [f64; 2] {
    point.map(|v| (v * scale).round() / scale)
}

fn floor_mm(v: f64) -> f64 {
    (v * 1000.0).floor() / 1000.0
}

fn ceil_mm(v: f64) -> f64 {
    (v * 1000.0).ceil() / 1000.0
}

fn collection_name(members: Option<&JsonObject>, origin: &str) -> Option<String> {
    match members.and_then(|m| m.get("name")) {
        Some(Value::String(name)) => Some(name.clone()),
        _ => Some(format!("imported from {origin}")),
    }
}

fn check_option(
    name: &'static str,
    expected: &'static str,
    value: f64,
    ok: bool,
) -> Result<(), GeoJsonError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(GeoJsonError::Option {
            name,
            expected,
            value,
        })
    }
}

fn not_collection(origin: &str, found: &'static str) -> GeoJsonError {
    GeoJsonError::NotFeatureCollection {
        origin: origin.to_string(),
        found,
    }
}

fn parse_error(error: geojson::Error, origin: &str) -> GeoJsonError {
    let (line, column, message) = match &error {
        geojson::Error::MalformedGeoJson(json) => {
            let message = json.to_string();
            let message = match message.rfind(" at line ") {
                Some(pos) => message[..pos].to_string(),
                None => message,
            };
            (json.line(), json.column(), message)
        }
        other => (0, 0, other.to_string()),
    };
    GeoJsonError::Parse {
        origin: origin.to_string(),
        line,
        column,
        message,
    }
}
