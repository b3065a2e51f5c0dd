//! The exports of a committed plan (`scenarios/fig1.ron`, k = 1, made by `datamule plan`):
//! mission items where the segments are, loiter radii signed by direction, positions that map
//! back to the field, the `.plan` structure, the MCAP's topics and messages, the CSV, the
//! typed errors, and byte-identical output for the same input.

use std::f64::consts::TAU;

use datamule_export::georef::LatLon;
use datamule_export::mission::{MissionOptions, mission_items};
use datamule_export::{ExportError, ExportOptions, Format, export_plan};
use datamule_format::{GeoReference, PlanFile, ProjectionKind, SegmentRecord};
use datamule_geojson::LocalProjection;

const FIG1: &str = include_str!("fixtures/fig1-k1.json");

fn plan() -> PlanFile {
    PlanFile::from_json_str(FIG1, "fig1-k1.json").expect("fixture")
}

/// The fixture with the farm block's geographic reference, as `import` records it.
fn geo_plan() -> PlanFile {
    let mut plan = plan();
    plan.scenario.geo = Some(GeoReference {
        projection: ProjectionKind::TransverseMercator,
        origin: Some([5.663014, 51.987982]),
        offset: [-213.464, -152.003],
        crs: None,
    });
    plan
}

fn text(plan: &PlanFile, format: Format, options: &ExportOptions) -> Vec<(String, String)> {
    export_plan(plan, "plan-k1", format, options)
        .expect("exports")
        .into_iter()
        .map(|file| (file.name, String::from_utf8(file.bytes).expect("UTF-8")))
        .collect()
}

#[test]
fn waypoints_have_one_item_per_line_and_stay_and_chords_for_hull_arcs() {
    let plan = geo_plan();
    let files = text(&plan, Format::Waypoints, &ExportOptions::default());
    assert_eq!(files.len(), 1);
    assert_eq!(files[0].0, "plan-k1-robot1.waypoints");
    let lines: Vec<&str> = files[0].1.lines().collect();
    assert_eq!(lines[0], "QGC WPL 110");
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split('\t').collect()).collect();
    assert!(rows.iter().all(|row| row.len() == 12));
    // Home (current, absolute frame), then the speed change.
    assert_eq!(&rows[0][..4], &["0", "1", "0", "16"]);
    assert_eq!(&rows[1][2..6], &["2", "178", "1", "4"]);
    let mut expected = vec![];
    for segment in &plan.agents[0].segments {
        match *segment {
            SegmentRecord::Line { .. } => expected.push("16"),
            SegmentRecord::Arc {
                role,
                radius,
                sweep,
                ..
            } => {
                if datamule_export::mission::is_loiter(role) {
                    expected.push("18");
                } else {
                    let pieces = datamule_geojson::export::arc_pieces(radius, sweep, 0.05);
                    expected.extend(std::iter::repeat_n("16", pieces));
                }
            }
        }
    }
    let commands: Vec<&str> = rows[2..].iter().map(|row| row[3]).collect();
    assert_eq!(commands, expected);
    assert!(rows[2..].iter().all(|row| row[2] == "3" && row[10] == "30"));
}

#[test]
fn loiters_circle_the_node_centre_with_turns_and_a_radius_signed_clockwise_positive() {
    let plan = geo_plan();
    let projection = LocalProjection::new(plan.scenario.geo.clone().expect("geo")).expect("tm");
    let options = MissionOptions {
        altitude: 30.0,
        chord_error: 0.05,
        speed: 4.0,
    };
    let items = mission_items(&plan.agents[0], &projection, &options).expect("items");
    let loiters: Vec<_> = items.iter().filter(|item| item.command == 18).collect();
    let arcs: Vec<_> = plan.agents[0]
        .segments
        .iter()
        .filter(|s| datamule_export::mission::is_loiter(s.role()))
        .collect();
    assert_eq!(loiters.len(), arcs.len());
    for (item, arc) in loiters.iter().zip(arcs) {
        let SegmentRecord::Arc {
            center,
            radius,
            sweep,
            ..
        } = *arc
        else {
            panic!("a loiter from a line");
        };
        assert!((item.params[0] - sweep.abs() / TAU).abs() < 1e-12);
        // Clockwise (negative sweep) is a positive MAVLink radius.
        assert_eq!(item.params[2], if sweep < 0.0 { radius } else { -radius });
        let back = projection.forward([item.lon, item.lat]).expect("forward");
        let error = (back[0] - center[0]).hypot(back[1] - center[1]);
        assert!(error < 1e-6, "centre off by {error} m");
    }
}

#[test]
fn hull_arc_waypoints_lie_on_the_arc() {
    let plan = geo_plan();
    let projection = LocalProjection::new(plan.scenario.geo.clone().expect("geo")).expect("tm");
    let options = MissionOptions {
        altitude: 30.0,
        chord_error: 0.05,
        speed: 4.0,
    };
    let items = mission_items(&plan.agents[0], &projection, &options).expect("items");
    let hull = plan.agents[0].segments.iter().find_map(|s| match *s {
        SegmentRecord::Arc {
            role: datamule_format::SegmentRole::Obstacle,
            center,
            radius,
            ..
        } => Some((center, radius)),
        _ => None,
    });
    let (center, radius) = hull.expect("fig1 passes an obstacle");
    let on_arc = items
        .iter()
        .filter(|item| item.command == 16 && item.frame == 3)
        .filter(|item| {
            let p = projection.forward([item.lon, item.lat]).expect("forward");
            ((p[0] - center[0]).hypot(p[1] - center[1]) - radius).abs() < 1e-6
        });
    assert!(on_arc.count() >= 2);
}

#[test]
fn origin_places_the_field_corner_and_overrides_nothing_else() {
    let plan = plan();
    let origin = Some(LatLon {
        lat: -33.9,
        lon: 18.4,
    });
    let options = ExportOptions {
        origin,
        altitude: 12.5,
        ..ExportOptions::default()
    };
    let files = text(&plan, Format::Waypoints, &options);
    let home: Vec<f64> = files[0]
        .1
        .lines()
        .nth(1)
        .expect("home")
        .split('\t')
        .map(|v| v.parse().unwrap_or(f64::NAN))
        .collect();
    // Home is the start point, within the 100 m field north-east of the corner.
    assert!(home[8] > -33.9 && home[8] < -33.9 + 0.001, "{home:?}");
    assert!(home[9] > 18.4 && home[9] < 18.4 + 0.0012, "{home:?}");
    assert!(
        files[0]
            .1
            .lines()
            .skip(3)
            .all(|l| l.split('\t').nth(10) == Some("12.5"))
    );
}

#[test]
fn qgc_plan_has_the_documented_structure_and_the_same_items() {
    let plan = geo_plan();
    let waypoints = text(&plan, Format::Waypoints, &ExportOptions::default());
    let files = text(&plan, Format::QgcPlan, &ExportOptions::default());
    assert_eq!(files[0].0, "plan-k1-robot1.plan");
    let json: serde_json::Value = serde_json::from_str(&files[0].1).expect("JSON");
    assert_eq!(json["fileType"], "Plan");
    assert_eq!(json["version"], 1);
    assert_eq!(json["groundStation"], "QGroundControl");
    let mission = &json["mission"];
    assert_eq!(mission["version"], 2);
    assert_eq!(mission["cruiseSpeed"], 4.0);
    assert_eq!(
        mission["plannedHomePosition"].as_array().map(Vec::len),
        Some(3)
    );
    let items = mission["items"].as_array().expect("items");
    assert_eq!(items.len(), waypoints[0].1.lines().count() - 2);
    for (index, item) in items.iter().enumerate() {
        assert_eq!(item["type"], "SimpleItem");
        assert_eq!(item["doJumpId"], index + 1);
        assert_eq!(item["params"].as_array().map(Vec::len), Some(7));
        assert_eq!(item["autoContinue"], true);
    }
    assert_eq!(json["geoFence"]["version"], 2);
    assert_eq!(json["rallyPoints"]["points"], serde_json::json!([]));
}

#[test]
fn mcap_has_three_topics_per_robot_and_a_path_of_every_sample() {
    let plan = plan();
    let files =
        export_plan(&plan, "plan-k1", Format::Mcap, &ExportOptions::default()).expect("mcap");
    assert_eq!(files[0].name, "plan-k1.mcap");
    let mut counts = std::collections::BTreeMap::new();
    let mut last = 0;
    let mut path_bytes = 0;
    for message in mcap::MessageStream::new(&files[0].bytes).expect("mcap") {
        let message = message.expect("message");
        assert!(message.log_time >= last, "log times in order");
        last = message.log_time;
        let schema = message.channel.schema.as_ref().expect("schema");
        assert_eq!(schema.encoding, "ros2msg");
        assert_eq!(message.channel.message_encoding, "cdr");
        *counts.entry(message.channel.topic.clone()).or_insert(0) += 1;
        if schema.name == "nav_msgs/msg/Path" {
            path_bytes = message.data.len();
        }
    }
    let t_full = plan.agents[0].t_full;
    let samples = (t_full / 0.5).floor() as usize + 2 - usize::from((t_full / 0.5).fract() == 0.0);
    assert_eq!(counts["/datamule/robot_1/path"], 1);
    assert_eq!(counts["/datamule/robot_1/pose"], samples);
    assert_eq!(
        counts["/datamule/robot_1/visits"],
        2 + plan.agents[0].visits.len()
    );
    // Header (4 + 8 + 4 + 4 "map\0") + count + per pose a header and 7 doubles.
    assert!(
        path_bytes > samples * 7 * 8,
        "{path_bytes} bytes for {samples} poses"
    );
}

#[test]
fn csv_rows_every_dt_end_at_t_full_with_role_and_node() {
    let plan = plan();
    let options = ExportOptions {
        dt: 1.0,
        ..ExportOptions::default()
    };
    let files = text(&plan, Format::Csv, &options);
    assert_eq!(files[0].0, "plan-k1-robot1.csv");
    let lines: Vec<&str> = files[0].1.lines().collect();
    assert_eq!(lines[0], "agent,t,x,y,heading,turn_rate,role,node");
    assert!(lines[1].starts_with("1,0,"));
    let last: Vec<&str> = lines.last().expect("rows").split(',').collect();
    let t_full = plan.agents[0].t_full;
    assert!((last[1].parse::<f64>().expect("t") - t_full).abs() < 1e-9);
    assert_eq!(last[6], "upload");
    assert_eq!(last[7], plan.agents[0].end);
    let roles: std::collections::BTreeSet<&str> = lines[1..]
        .iter()
        .filter_map(|l| l.split(',').nth(6))
        .collect();
    assert!(
        roles.contains("travel") && roles.contains("visit"),
        "{roles:?}"
    );
}

#[test]
fn errors_name_what_to_fix() {
    let plan = plan();
    let no_geo = export_plan(&plan, "p", Format::QgcPlan, &ExportOptions::default());
    assert!(matches!(
        no_geo,
        Err(ExportError::NoGeoReference {
            format: "qgc-plan",
            ..
        })
    ));
    let message = no_geo.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(message.contains("--origin LAT,LON"), "{message}");
    let mut metres = plan.clone();
    metres.scenario.geo = Some(GeoReference {
        projection: ProjectionKind::Metres,
        origin: None,
        offset: [0.0, 0.0],
        crs: Some("EPSG:32631".into()),
    });
    let error = export_plan(&metres, "p", Format::Waypoints, &ExportOptions::default());
    assert!(matches!(error, Err(ExportError::NoGeoReference { .. })));
    let bad_dt = ExportOptions {
        dt: 0.0,
        ..ExportOptions::default()
    };
    assert!(matches!(
        export_plan(&plan, "p", Format::Mcap, &bad_dt),
        Err(ExportError::Option { name: "--dt", .. })
    ));
    let tiny_dt = ExportOptions {
        dt: 1e-9,
        ..ExportOptions::default()
    };
    assert!(matches!(
        export_plan(&plan, "p", Format::Csv, &tiny_dt),
        Err(ExportError::TooManySamples { robot: 1, .. })
    ));
    let origin = Some(LatLon {
        lat: 95.0,
        lon: 0.0,
    });
    let bad_origin = ExportOptions {
        origin,
        ..ExportOptions::default()
    };
    assert!(matches!(
        export_plan(&plan, "p", Format::Waypoints, &bad_origin),
        Err(ExportError::Option {
            name: "--origin",
            ..
        })
    ));
    let mut broken = plan.clone();
    if let SegmentRecord::Line { to, .. } = &mut broken.agents[0].segments[1] {
        to[0] = f64::NAN;
    }
    let error = export_plan(&broken, "p", Format::Csv, &ExportOptions::default());
    assert!(
        matches!(
            error,
            Err(ExportError::BadSegment {
                robot: 1,
                segment: 2,
                ..
            })
        ),
        "{error:?}"
    );
}

#[test]
fn every_format_is_deterministic() {
    let plan = geo_plan();
    for format in [
        Format::Waypoints,
        Format::QgcPlan,
        Format::Mcap,
        Format::Csv,
    ] {
        let once = export_plan(&plan, "p", format, &ExportOptions::default()).expect("once");
        let again = export_plan(&plan, "p", format, &ExportOptions::default()).expect("again");
        assert_eq!(once, again, "{format:?}");
    }
}
