"""Reads `datamule export`'s files back with the formats' own tools and checks them against the
plan they came from (docs/export.md).

    python check_exports.py PLAN.json DIR [--origin LAT,LON] [--dt S] [--altitude M]

DIR holds the exports of PLAN.json in every format (`STEM-robotN.waypoints`, `.plan`, `.csv`,
`STEM.mcap`). Checks:

- pymavlink's `mavwp.MAVWPLoader` loads every `.waypoints` file with the expected item count and
  commands (home, speed, per line a waypoint, per stay on a node's circle a loiter, per hull or
  jog arc its chord waypoints); loiter centres and line ends land on the plan's points within
  5 cm (a local east/north approximation about the origin, good to millimetres over a field);
- every `.plan` file has QGroundControl's documented structure and the same items;
- `mcap_ros2.reader.read_ros2_messages` decodes every message; each robot's Path poses lie on the
  plan's segments within 5 cm at their stamps, the stamps are monotone, every `dt` from 0 and
  the last at `t_full`; orientations match the headings; the pose topic repeats the samples and
  the visits topic holds every stay in order;
- every `.csv` has the documented columns and the same samples.

Exits non-zero with a message naming the file and item on the first failure.
"""

import argparse
import csv
import json
import math
import sys
from pathlib import Path

from mcap_ros2.reader import read_ros2_messages
from pymavlink import mavwp

TOLERANCE = 0.05  # metres
CHORD_ERROR = 0.05  # metres, the export's default
WGS84_A = 6378137.0
WGS84_F = 1 / 298.257223563
NODE_ROLES = {"start", "visit", "upload"}


def fail(message):
    print(f"check_exports: {message}", file=sys.stderr)
    sys.exit(1)


def arc_pieces(radius, sweep, chord_error):
    cos = max(1.0 - chord_error / radius, -1.0)
    step = min(2.0 * math.acos(cos), math.pi / 2)
    return max(math.ceil(abs(sweep) / step), 1)


def point_on_circle(center, radius, angle):
    return [center[0] + radius * math.cos(angle), center[1] + radius * math.sin(angle)]


def pose_at(segment, t):
    """The plan's position and heading on `segment` at time `t`."""
    start, end = segment["start_time"], segment["end_time"]
    f = min(max((t - start) / (end - start), 0.0), 1.0) if end > start else 0.0
    if segment["kind"] == "line":
        (x0, y0), (x1, y1) = segment["from"], segment["to"]
        return [x0 + f * (x1 - x0), y0 + f * (y1 - y0)], math.atan2(y1 - y0, x1 - x0)
    angle = segment["start_angle"] + f * segment["sweep"]
    heading = angle + math.copysign(math.pi / 2, segment["sweep"])
    return point_on_circle(segment["center"], segment["radius"], angle), heading


def segment_at(segments, t):
    for segment in segments:
        if t <= segment["end_time"] + 1e-9:
            return segment
    return segments[-1]


def distance_to_segment(point, segment):
    """The distance from `point` to the segment's geometry (not its timing)."""
    px, py = point
    if segment["kind"] == "line":
        (x0, y0), (x1, y1) = segment["from"], segment["to"]
        dx, dy = x1 - x0, y1 - y0
        length2 = dx * dx + dy * dy
        u = 0.0 if length2 == 0 else min(max(((px - x0) * dx + (py - y0) * dy) / length2, 0), 1)
        return math.hypot(px - (x0 + u * dx), py - (y0 + u * dy))
    cx, cy = segment["center"]
    r = segment["radius"]
    sweep = segment["sweep"]
    angle = math.atan2(py - cy, px - cx)
    travelled = math.copysign(1, sweep) * (angle - segment["start_angle"]) % (2 * math.pi)
    if abs(sweep) >= 2 * math.pi or travelled <= abs(sweep):
        return abs(math.hypot(px - cx, py - cy) - r)
    ends = [point_on_circle([cx, cy], r, segment["start_angle"] + s) for s in (0, sweep)]
    return min(math.hypot(px - ex, py - ey) for ex, ey in ends)


def angle_gap(a, b):
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


class Local:
    """Latitude/longitude → field metres by a local east/north approximation about the
    projection's origin (radii of curvature of WGS 84 there): within millimetres of the
    transverse Mercator over a field a few hundred metres wide."""

    def __init__(self, lat0, lon0, offset):
        e2 = WGS84_F * (2 - WGS84_F)
        s = math.sin(math.radians(lat0))
        w = math.sqrt(1 - e2 * s * s)
        self.n = WGS84_A / w
        self.m = WGS84_A * (1 - e2) / w**3
        self.lat0, self.lon0, self.offset = lat0, lon0, offset

    def field(self, lat, lon):
        x = math.radians(lon - self.lon0) * self.n * math.cos(math.radians(self.lat0))
        y = math.radians(lat - self.lat0) * self.m
        return [x - self.offset[0], y - self.offset[1]]


def local_frame(plan, origin):
    if origin is not None:
        return Local(origin[0], origin[1], [0.0, 0.0])
    geo = plan["scenario"].get("geo")
    if not geo or geo["projection"] != "transverse_mercator":
        fail("the plan has no longitude/latitude reference and no --origin was given")
    lon0, lat0 = geo["origin"]
    return Local(lat0, lon0, geo["offset"])


def expected_items(agent):
    """(command, field point or None) per item after home and the speed change."""
    items = []
    for segment in agent["segments"]:
        if segment["kind"] == "line":
            items.append((16, segment["to"]))
        elif segment["role"] in NODE_ROLES:
            items.append((18, segment["center"]))
        else:
            n = arc_pieces(segment["radius"], segment["sweep"], CHORD_ERROR)
            for i in range(1, n + 1):
                angle = segment["start_angle"] + segment["sweep"] * i / n
                items.append((16, point_on_circle(segment["center"], segment["radius"], angle)))
    return items


def check_waypoints(path, agent, frame, plan, altitude):
    loader = mavwp.MAVWPLoader()
    count = loader.load(str(path))
    items = expected_items(agent)
    if count != 2 + len(items):
        fail(f"{path}: pymavlink loaded {count} items, expected {2 + len(items)}")
    points = [loader.wp(i) for i in range(count)]
    home, speed = points[0], points[1]
    if (home.command, home.frame, home.current) != (16, 0, 1):
        fail(f"{path}: item 0 is not the home waypoint")
    first = agent["segments"][0]
    start = pose_at(first, first["start_time"])[0]
    check_point(path, 0, frame.field(home.x, home.y), start)
    if (speed.command, speed.param1, speed.param2) != (178, 1, plan["scenario"]["robot"]["speed"]):
        fail(f"{path}: item 1 is not DO_CHANGE_SPEED to the plan's ground speed")
    arcs = iter(s for s in agent["segments"] if s["kind"] == "arc" and s["role"] in NODE_ROLES)
    for index, ((command, point), item) in enumerate(zip(items, points[2:]), start=2):
        if item.command != command or item.frame != 3 or abs(item.z - altitude) > 1e-6:
            fail(f"{path}: item {index} is command {item.command} frame {item.frame} "
                 f"altitude {item.z}, expected {command} in frame 3 at {altitude}")
        check_point(path, index, frame.field(item.x, item.y), point)
        if command == 18:
            arc = next(arcs)
            turns = abs(arc["sweep"]) / (2 * math.pi)
            radius = arc["radius"] if arc["sweep"] < 0 else -arc["radius"]
            if abs(item.param1 - turns) > 1e-4 or abs(item.param3 - radius) > 1e-4:
                fail(f"{path}: loiter {index} has turns {item.param1}, radius {item.param3}; "
                     f"expected {turns}, {radius} (positive clockwise)")
    return points


def check_point(path, index, got, want):
    error = math.hypot(got[0] - want[0], got[1] - want[1])
    if error > TOLERANCE:
        fail(f"{path}: item {index} lies {error:.3f} m from the plan's point {want}")


def check_qgc_plan(path, points, speed):
    plan = json.loads(path.read_text())
    for key, value in [("fileType", "Plan"), ("version", 1), ("groundStation", "QGroundControl")]:
        if plan.get(key) != value:
            fail(f"{path}: {key} is {plan.get(key)!r}, expected {value!r}")
    mission = plan["mission"]
    for key in ["version", "firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed",
                "plannedHomePosition", "items"]:
        if key not in mission:
            fail(f"{path}: mission has no {key}")
    if mission["version"] != 2 or mission["cruiseSpeed"] != speed:
        fail(f"{path}: mission version {mission['version']}, cruiseSpeed {mission['cruiseSpeed']}")
    home = mission["plannedHomePosition"]
    if len(home) != 3 or abs(home[0] - points[0].x) > 1e-9 or abs(home[1] - points[0].y) > 1e-9:
        fail(f"{path}: plannedHomePosition {home} is not the waypoints' home")
    items = mission["items"]
    if len(items) != len(points) - 1:
        fail(f"{path}: {len(items)} items, the waypoints have {len(points) - 1} after home")
    for index, (item, point) in enumerate(zip(items, points[1:])):
        keys = {"type", "command", "frame", "params", "autoContinue", "doJumpId"}
        if not keys <= item.keys() or item["type"] != "SimpleItem":
            fail(f"{path}: item {index} lacks {keys - item.keys()} or is not a SimpleItem")
        if item["doJumpId"] != index + 1 or len(item["params"]) != 7:
            fail(f"{path}: item {index} has doJumpId {item['doJumpId']}, "
                 f"{len(item['params'])} params")
        if item["command"] != point.command or item["frame"] != point.frame:
            fail(f"{path}: item {index} differs from the .waypoints item")
        if item["frame"] == 3 and not {"AMSLAltAboveTerrain", "Altitude", "AltitudeMode"} <= item.keys():
            fail(f"{path}: positioned item {index} lacks QGroundControl's altitude fields")
        lat, lon = item["params"][4], item["params"][5]
        if item["frame"] == 3 and (abs(lat - point.x) > 1e-9 or abs(lon - point.y) > 1e-9):
            fail(f"{path}: item {index} is at {lat}, {lon}, the .waypoints item at "
                 f"{point.x}, {point.y}")
    for key in ["geoFence", "rallyPoints"]:
        if plan.get(key, {}).get("version") != 2:
            fail(f"{path}: {key} is not a version 2 object")


def check_mcap(path, plan, dt):
    paths, poses, visits = {}, {}, {}
    topics = set()
    for message in read_ros2_messages(str(path)):
        topic = message.channel.topic
        topics.add((topic, message.schema.name))
        robot = int(topic.split("/")[2].removeprefix("robot_"))
        if topic.endswith("/path"):
            paths[robot] = message.ros_msg
        elif topic.endswith("/pose"):
            poses.setdefault(robot, []).append(message)
        elif topic.endswith("/visits"):
            visits.setdefault(robot, []).append(json.loads(message.ros_msg.data))
    count = 0
    for agent in plan["agents"]:
        robot = agent["agent"] + 1
        for kind, schema in [("path", "nav_msgs/msg/Path"), ("pose", "geometry_msgs/msg/PoseStamped"),
                             ("visits", "std_msgs/msg/String")]:
            if (f"/datamule/robot_{robot}/{kind}", schema) not in topics:
                fail(f"{path}: no {schema} on /datamule/robot_{robot}/{kind}")
        message = paths[robot]
        if message.header.frame_id != "map":
            fail(f"{path}: robot {robot}'s Path is in frame {message.header.frame_id!r}")
        segments = agent["segments"]
        stamps = []
        for i, pose_stamped in enumerate(message.poses):
            stamp = pose_stamped.header.stamp.sec + pose_stamped.header.stamp.nanosec * 1e-9
            want = agent["t_full"] if i == len(message.poses) - 1 else i * dt
            if abs(stamp - want) > 1e-6:
                fail(f"{path}: robot {robot} pose {i} is stamped {stamp}, the plan time is {want}")
            if stamps and stamp < stamps[-1]:
                fail(f"{path}: robot {robot} pose {i}: stamps not monotone")
            stamps.append(stamp)
            position = pose_stamped.pose.position
            point = [position.x, position.y]
            at, heading = pose_at(segment_at(segments, stamp), stamp)
            error = math.hypot(point[0] - at[0], point[1] - at[1])
            on_path = min(distance_to_segment(point, s) for s in segments)
            if error > TOLERANCE or on_path > TOLERANCE:
                fail(f"{path}: robot {robot} pose {i} at t = {stamp} is {error:.3f} m from the "
                     f"plan's position then and {on_path:.3f} m from its path")
            q = pose_stamped.pose.orientation
            if angle_gap(2 * math.atan2(q.z, q.w), heading) > 1e-6 or abs(q.x) + abs(q.y) > 0:
                fail(f"{path}: robot {robot} pose {i}: orientation is not the heading {heading}")
        if len(poses.get(robot, [])) != len(message.poses):
            fail(f"{path}: robot {robot} has {len(poses.get(robot, []))} poses on /pose, "
                 f"{len(message.poses)} in the Path")
        nodes = [v["node"] for v in visits.get(robot, [])]
        want = ([agent["start_visit"]["node"]] if agent.get("start_visit") else []) + \
            agent["sequence"] + [agent["end"]]
        if nodes != want:
            fail(f"{path}: robot {robot}'s visits are {nodes}, the plan's stays {want}")
        count += len(message.poses)
    return count


def check_csv(path, agent, dt):
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    header = "agent,t,x,y,heading,turn_rate,role,node".split(",")
    if rows[0] != header:
        fail(f"{path}: header {rows[0]}, expected {header}")
    for index, row in enumerate(rows[1:]):
        t = float(row[1])
        at, _ = pose_at(segment_at(agent["segments"], t), t)
        error = math.hypot(float(row[2]) - at[0], float(row[3]) - at[1])
        if error > TOLERANCE or row[6] not in {"start", "travel", "obstacle", "jog", "visit", "upload"}:
            fail(f"{path}: row {index + 1} is {error:.3f} m off or has role {row[6]!r}")
    if abs(float(rows[-1][1]) - agent["t_full"]) > 1e-6:
        fail(f"{path}: the last row is at {rows[-1][1]}, t_full is {agent['t_full']}")
    return len(rows) - 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("plan", type=Path)
    parser.add_argument("dir", type=Path)
    parser.add_argument("--origin")
    parser.add_argument("--dt", type=float, default=0.5)
    parser.add_argument("--altitude", type=float, default=30.0)
    args = parser.parse_args()
    plan = json.loads(args.plan.read_text())
    origin = [float(v) for v in args.origin.split(",")] if args.origin else None
    frame = local_frame(plan, origin)
    stem = args.plan.stem
    speed = plan["scenario"]["robot"]["speed"]
    items = rows = 0
    for agent in plan["agents"]:
        robot = agent["agent"] + 1
        points = check_waypoints(args.dir / f"{stem}-robot{robot}.waypoints", agent, frame, plan,
                                 args.altitude)
        check_qgc_plan(args.dir / f"{stem}-robot{robot}.plan", points, speed)
        rows += check_csv(args.dir / f"{stem}-robot{robot}.csv", agent, args.dt)
        items += len(points)
    poses = check_mcap(args.dir / f"{stem}.mcap", plan, args.dt)
    if poses != rows:
        fail(f"{stem}: {poses} MCAP poses but {rows} CSV rows")
    print(f"{args.plan}: {len(plan['agents'])} robots, {items} mission items (pymavlink, .plan), "
          f"{poses} poses on the path within {TOLERANCE} m (mcap-ros2), {rows} CSV rows: ok")


if __name__ == "__main__":
    main()
