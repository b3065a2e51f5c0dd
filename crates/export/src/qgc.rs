//! The QGroundControl `.plan` JSON of a robot's mission items
//! ([`qgc_plan_json`](crate::qgc::qgc_plan_json)), with the structure of QGroundControl's
//! "Plan File Format" (file version 1, mission version 2, `SimpleItem`s, an empty geofence and
//! rally point list).

use serde_json::{Value, json};

use crate::mission::{MAV_FRAME_GLOBAL_RELATIVE_ALT, MissionItem};

/// `MAV_AUTOPILOT_ARDUPILOTMEGA`: the `firmwareType` written (change it in QGroundControl for
/// another autopilot; the items stay valid MAVLink, `docs/export.md`).
pub const FIRMWARE_ARDUPILOT: u8 = 3;
/// `MAV_TYPE_FIXED_WING`: the `vehicleType` written (the Dubins car's usual real vehicle).
pub const VEHICLE_FIXED_WING: u8 = 1;
/// QGroundControl's `AltitudeModeRelative` (altitude above home).
pub const ALTITUDE_MODE_RELATIVE: u8 = 1;

/// The `.plan` JSON text of `items` (item 0, home, becomes `plannedHomePosition`; the others
/// are `SimpleItem`s numbered from 1 in `doJumpId`), with `cruiseSpeed` and `hoverSpeed` the
/// robot's speed `v`. Keys are sorted, as QGroundControl writes them; NaN params are `null`.
///
/// ```
/// use datamule_export::mission::MissionItem;
/// use datamule_export::qgc::qgc_plan_json;
/// let home = MissionItem { command: 16, frame: 0, params: [0.0; 4], lat: 52.5, lon: 5.25,
///     alt: 0.0 };
/// let point = MissionItem { frame: 3, alt: 30.0, ..home.clone() };
/// let plan: serde_json::Value = serde_json::from_str(&qgc_plan_json(&[home, point], 4.0))?;
/// assert_eq!(plan["fileType"], "Plan");
/// assert_eq!(plan["mission"]["items"][0]["doJumpId"], 1);
/// assert_eq!(plan["mission"]["plannedHomePosition"], serde_json::json!([52.5, 5.25, 0.0]));
/// # Ok::<(), serde_json::Error>(())
/// ```
pub fn qgc_plan_json(items: &[MissionItem], speed: f64) -> String {
    let home = items
        .first()
        .map_or(json!([0.0, 0.0, 0.0]), |h| json!([h.lat, h.lon, h.alt]));
    let simple: Vec<Value> = items
        .iter()
        .skip(1)
        .enumerate()
        .map(|(index, item)| simple_item(item, index + 1))
        .collect();
    let plan = json!({
        "fileType": "Plan",
        "version": 1,
        "groundStation": "QGroundControl",
        "mission": {
            "version": 2,
            "firmwareType": FIRMWARE_ARDUPILOT,
            "vehicleType": VEHICLE_FIXED_WING,
            "cruiseSpeed": speed,
            "hoverSpeed": speed,
            "globalPlanAltitudeMode": ALTITUDE_MODE_RELATIVE,
            "plannedHomePosition": home,
            "items": simple,
        },
        "geoFence": { "circles": [], "polygons": [], "version": 2 },
        "rallyPoints": { "points": [], "version": 2 },
    });
    let mut text = serde_json::to_string_pretty(&plan).unwrap_or_default();
    text.push('\n');
    text
}

/// One `SimpleItem`: the `MISSION_ITEM` fields, and QGroundControl's altitude fields for the
/// positioned items.
fn simple_item(item: &MissionItem, jump_id: usize) -> Value {
    let positioned = item.frame == MAV_FRAME_GLOBAL_RELATIVE_ALT;
    let params: Vec<Value> = item
        .params
        .iter()
        .chain([&item.lat, &item.lon, &item.alt])
        .map(|&value| json!(value))
        .collect();
    let mut value = json!({
        "type": "SimpleItem",
        "autoContinue": true,
        "command": item.command,
        "doJumpId": jump_id,
        "frame": item.frame,
        "params": params,
    });
    if positioned && let Value::Object(map) = &mut value {
        map.insert("AMSLAltAboveTerrain".into(), Value::Null);
        map.insert("Altitude".into(), json!(item.alt));
        map.insert("AltitudeMode".into(), json!(ALTITUDE_MODE_RELATIVE));
    }
    value
}
