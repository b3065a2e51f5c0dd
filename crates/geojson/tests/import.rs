//! Importing GeoJSON: what a good field becomes, and a typed error naming the feature for each
//! kind of bad input.

use datamule_format::{ProjectionKind, RotationSpec};
use datamule_geojson::{
    CrsChoice, FeatureProblem, FeatureRef, GeoJsonError, ImportOptions, import_str,
};

/// A Point feature with the given properties (JSON object text) at `[x, y]`.
fn point(properties: &str, at: [f64; 2]) -> String {
    format!(
        r#"{{"type":"Feature","properties":{properties},"geometry":{{"type":"Point","coordinates":[{},{}]}}}}"#,
        at[0], at[1]
    )
}

fn polygon(properties: &str, rings: &[&[[f64; 2]]]) -> String {
    let rings: Vec<String> = rings
        .iter()
        .map(|ring| {
            let points: Vec<String> = ring
                .iter()
                .map(|p| format!("[{},{}]", p[0], p[1]))
                .collect();
            format!("[{}]", points.join(","))
        })
        .collect();
    format!(
        r#"{{"type":"Feature","properties":{properties},"geometry":{{"type":"Polygon","coordinates":[{}]}}}}"#,
        rings.join(",")
    )
}

fn collection(features: &[String]) -> String {
    format!(
        r#"{{"type":"FeatureCollection","features":[{}]}}"#,
        features.join(",")
    )
}

/// A small valid field near 52° N: start, end, two sensors and a square barn.
fn base() -> Vec<String> {
    vec![
        point(r#"{"role":"start","id":"gate"}"#, [5.6600, 51.9870]),
        point(r#"{"role":"end"}"#, [5.6620, 51.9870]),
        point(
            r#"{"role":"sensor","priority":2,"rotation":"cw","radius":6}"#,
            [5.6605, 51.9880],
        ),
        point(r#"{"role":"sensor","data":1000}"#, [5.6615, 51.9880]),
        polygon(
            r#"{"name":"barn","building":"yes"}"#,
            &[&[
                [5.6609, 51.9874],
                [5.6611, 51.9874],
                [5.6611, 51.9876],
                [5.6609, 51.9876],
                [5.6609, 51.9874],
            ]],
        ),
    ]
}

fn import(features: &[String]) -> Result<datamule_geojson::Imported, GeoJsonError> {
    import_str(
        &collection(features),
        "field.geojson",
        &ImportOptions::default(),
    )
}

/// The problem and the feature an import fails with.
fn feature_error(features: &[String]) -> (FeatureRef, FeatureProblem) {
    match import(features) {
        Err(GeoJsonError::Feature {
            feature, problem, ..
        }) => (feature, problem),
        other => panic!("expected a feature error, got {other:?}"),
    }
}

#[test]
fn a_field_becomes_a_valid_scenario_with_defaults_and_generated_ids() {
    let imported = import(&base()).expect("valid");
    let scenario = &imported.scenario;
    assert_eq!(scenario.agents[0].circle.id, "gate");
    assert_eq!(scenario.end_nodes[0].circle.id, "E1");
    let ids: Vec<&str> = scenario
        .sensors
        .iter()
        .map(|s| s.circle.id.as_str())
        .collect();
    assert_eq!(ids, ["N1", "N2"]);
    assert_eq!(scenario.sensors[0].priority, 2);
    assert_eq!(scenario.sensors[0].circle.rotation, RotationSpec::Clockwise);
    assert_eq!(scenario.sensors[0].circle.radius, 6.0);
    assert_eq!(
        scenario.sensors[1].circle.radius,
        datamule_geojson::DEFAULT_RADIUS
    );
    assert_eq!(scenario.sensors[1].data, 1000.0);
    assert_eq!(scenario.obstacles[0].vertices.len(), 4);
    let geo = scenario.geo.as_ref().expect("recorded");
    assert_eq!(geo.projection, ProjectionKind::TransverseMercator);
    // The field starts at (0, 0): the margin (10 m) plus the start's radius (5 m) from the
    // westernmost node's centre, and every circle is inside.
    let west = scenario.agents[0].circle.center[0];
    assert!((west - 15.0).abs() < 0.002, "{west}");
    for (_, circle) in scenario.circles() {
        let [x, y] = circle.center;
        assert!(x - circle.radius >= 10.0 - 1e-9 && y - circle.radius >= 10.0 - 1e-9);
        assert!(x + circle.radius <= scenario.field.width - 10.0 + 1e-9);
        assert!(y + circle.radius <= scenario.field.height - 10.0 + 1e-9);
    }
    // 0.002° of longitude at 51.987° N is 137.4 m between start and end.
    let end = scenario.end_nodes[0].circle.center;
    let start = scenario.agents[0].circle.center;
    assert!(
        ((end[0] - start[0]) - 137.4).abs() < 0.2,
        "{end:?} {start:?}"
    );
    assert!(datamule::Scenario::from_file_model(scenario.clone()).is_ok());
}

#[test]
fn generated_ids_skip_ids_written_elsewhere() {
    let mut features = base();
    features.push(point(r#"{"role":"sensor","id":"N1"}"#, [5.6610, 51.9885]));
    let scenario = import(&features).expect("valid").scenario;
    let ids: Vec<&str> = scenario
        .sensors
        .iter()
        .map(|s| s.circle.id.as_str())
        .collect();
    assert_eq!(ids, ["N2", "N3", "N1"]);
    features.push(point(r#"{"role":"end","id":"N1"}"#, [5.6610, 51.9865]));
    let (feature, problem) = feature_error(&features);
    assert_eq!(feature.index, 6);
    assert_eq!(problem, FeatureProblem::DuplicateId("N1".into()));
}

#[test]
fn errors_name_the_feature_one_based_with_its_id_or_name() {
    let mut features = base();
    features[4] = polygon(
        r#"{"name":"bow-tie barn"}"#,
        &[&[
            [5.6609, 51.9874],
            [5.6611, 51.9876],
            [5.6611, 51.9874],
            [5.6609, 51.9876],
            [5.6609, 51.9874],
        ]],
    );
    let error = import(&features).unwrap_err();
    let message = error.to_string();
    assert!(
        message.starts_with("field.geojson: feature 5 (`bow-tie barn`)"),
        "{message}"
    );
    assert!(message.contains("crosses itself"), "{message}");
}

#[test]
fn each_kind_of_bad_feature_is_its_own_problem() {
    let with = |index: usize, feature: String| {
        let mut features = base();
        features[index] = feature;
        feature_error(&features).1
    };
    assert_eq!(
        with(3, point(r#"{"id":"x"}"#, [5.6615, 51.988])),
        FeatureProblem::MissingRole
    );
    assert_eq!(
        with(3, point(r#"{"role":"relay"}"#, [5.6615, 51.988])),
        FeatureProblem::UnknownRole("relay".into())
    );
    assert!(matches!(
        with(3, point(r#"{"role":"sensor","radius":"6"}"#, [5.6615, 51.988])),
        FeatureProblem::PropertyType { key, .. } if key == "radius"
    ));
    assert!(matches!(
        with(3, point(r#"{"role":"sensor","radius_m":6}"#, [5.6615, 51.988])),
        FeatureProblem::UnknownProperty { key, .. } if key == "radius_m"
    ));
    let line = r#"{"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[5.66,51.98],[5.67,51.99]]}}"#;
    assert_eq!(
        with(4, line.into()),
        FeatureProblem::UnsupportedGeometry {
            found: "LineString"
        }
    );
    let null = r#"{"type":"Feature","properties":{"role":"sensor"},"geometry":null}"#;
    assert_eq!(with(3, null.into()), FeatureProblem::NoGeometry);
    let square: &[[f64; 2]] = &[
        [5.6609, 51.9874],
        [5.6611, 51.9874],
        [5.6611, 51.9876],
        [5.6609, 51.9876],
        [5.6609, 51.9874],
    ];
    assert!(matches!(
        with(4, polygon(r#"{"role":"sensor"}"#, &[square])),
        FeatureProblem::RoleGeometry {
            found: "Polygon",
            ..
        }
    ));
    let hole: &[[f64; 2]] = &[
        [5.66095, 51.98745],
        [5.66105, 51.98745],
        [5.66105, 51.98755],
        [5.66095, 51.98745],
    ];
    assert_eq!(
        with(4, polygon("{}", &[square, hole])),
        FeatureProblem::Holes(1)
    );
    assert_eq!(
        with(4, polygon("{}", &[&square[..4]])),
        FeatureProblem::RingNotClosed
    );
    assert!(matches!(
        with(3, point(r#"{"role":"sensor"}"#, [560000.0, 5760000.0])),
        FeatureProblem::NotLonLat(..)
    ));
}

#[test]
fn mixed_crs_and_non_collections_are_errors() {
    let mut features = base();
    features[3] = features[3].replacen(
        r#"{"type":"Feature","#,
        r#"{"type":"Feature","crs":{"type":"name","properties":{"name":"EPSG:32631"}},"#,
        1,
    );
    let (feature, problem) = feature_error(&features);
    assert_eq!(feature.index, 3);
    assert!(
        matches!(problem, FeatureProblem::MixedCrs { .. }),
        "{problem:?}"
    );

    let feature = point(r#"{"role":"sensor"}"#, [5.66, 51.98]);
    assert!(matches!(
        import_str(&feature, "f", &ImportOptions::default()),
        Err(GeoJsonError::NotFeatureCollection {
            found: "Feature",
            ..
        })
    ));
    match import_str(
        "{\"type\": \"FeatureCollection\",\n \"features\": [}",
        "f",
        &ImportOptions::default(),
    ) {
        Err(GeoJsonError::Parse { line, .. }) => assert_eq!(line, 2),
        other => panic!("expected a parse error, got {other:?}"),
    }
    let no_end: Vec<String> = base()
        .into_iter()
        .enumerate()
        .filter(|(i, _)| *i != 1)
        .map(|(_, f)| f)
        .collect();
    assert!(matches!(
        import(&no_end),
        Err(GeoJsonError::Missing { role: "end", .. })
    ));
}

#[test]
fn metres_are_read_as_they_are_from_a_declared_crs_or_the_option() {
    let features = [
        point(r#"{"role":"start"}"#, [500_000.0, 5_760_000.0]),
        point(r#"{"role":"end"}"#, [500_100.0, 5_760_000.0]),
        point(r#"{"role":"sensor"}"#, [500_050.0, 5_760_040.0]),
    ];
    let text = collection(&features).replacen(
        r#""type":"FeatureCollection","#,
        r#""type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32631"}},"#,
        1,
    );
    let imported = import_str(&text, "utm.geojson", &ImportOptions::default()).expect("valid");
    let scenario = &imported.scenario;
    assert_eq!(scenario.agents[0].circle.center, [15.0, 15.0]);
    assert_eq!(scenario.end_nodes[0].circle.center, [115.0, 15.0]);
    assert_eq!((scenario.field.width, scenario.field.height), (130.0, 70.0));
    let geo = scenario.geo.as_ref().expect("recorded");
    assert_eq!(geo.projection, ProjectionKind::Metres);
    assert_eq!(geo.offset, [499_985.0, 5_759_985.0]);
    assert_eq!(geo.crs.as_deref(), Some("urn:ogc:def:crs:EPSG::32631"));
    assert_eq!(imported.relative_error, 0.0);

    let options = ImportOptions {
        crs: CrsChoice::Metres,
        ..ImportOptions::default()
    };
    let plain = import_str(&collection(&features), "utm.geojson", &options).expect("valid");
    assert_eq!(plain.scenario.agents[0].circle.center, [15.0, 15.0]);
    assert_eq!(plain.scenario.geo.expect("recorded").crs, None);
    let lonlat = ImportOptions {
        crs: CrsChoice::LonLat,
        ..ImportOptions::default()
    };
    assert!(matches!(
        import_str(&text, "utm.geojson", &lonlat),
        Err(GeoJsonError::Crs { .. })
    ));
}

#[test]
fn each_part_of_a_multipolygon_is_an_obstacle() {
    let mut features = base();
    features[4] = r#"{"type":"Feature","properties":{"name":"sheds"},"geometry":{"type":"MultiPolygon","coordinates":[
        [[[5.6609,51.9874],[5.6610,51.9874],[5.6610,51.9875],[5.6609,51.9874]]],
        [[[5.6611,51.9876],[5.6612,51.9876],[5.6612,51.9877],[5.6611,51.9877],[5.6611,51.9876]]]]}}"#
        .to_string();
    let scenario = import(&features).expect("valid").scenario;
    let sizes: Vec<usize> = scenario
        .obstacles
        .iter()
        .map(|o| o.vertices.len())
        .collect();
    assert_eq!(sizes, [3, 4]);
}
