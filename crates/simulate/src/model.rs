//! The simulator's own compact model of a plan: node orbits, the rate staircase, and per robot
//! its segments cut into stays (on a node's circle) and the travel legs between them. Read from
//! the plan file and its scenario copy alone, every number checked.

use std::ops::Range;

use datamule_format::{
    AfterUpload, PlanFile, RotationSpec, ScenarioFile, SegmentRecord, SegmentRole, TimeBuffer,
};
use glam::DVec2;

use crate::error::SimulationError;

/// A zone border within this fraction of `Rmin` reads as the closer zone when the robot–node
/// distance is constant (the plan's own rounding must not flip a zone).
pub const BORDER_SLACK: f64 = 1e-9;

/// A node moving on its circle: polar angle `initial_angle + sign·(speed/radius)·t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Orbit {
    pub center: DVec2,
    pub radius: f64,
    /// `+1` counter-clockwise, `−1` clockwise.
    pub sign: f64,
    pub initial_angle: f64,
}

/// The staircase rate of Eqs. 4-5: zone 1 up to `Rmin` at `r1`, zone `n ≥ 2` up to
/// `(n+1)/2·Rmin` at `r1·2/(n+1)`, nothing beyond the last zone.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Staircase {
    /// The outer border of each zone, metres, increasing.
    pub borders: Vec<f64>,
    /// The rate of each zone, bytes/s.
    pub rates: Vec<f64>,
    /// The slack at borders for constant distances, metres.
    pub slack: f64,
}

impl Staircase {
    fn new(base_rate: f64, r_min: f64, zones: u8) -> Self {
        let mut borders = vec![r_min];
        let mut rates = vec![base_rate];
        for zone in 2..=zones {
            let n = f64::from(zone);
            borders.push((n + 1.0) / 2.0 * r_min);
            rates.push(base_rate * 2.0 / (n + 1.0));
        }
        Staircase {
            borders,
            rates,
            slack: BORDER_SLACK * r_min,
        }
    }

    /// The rate at distance `d`, bytes/s.
    pub fn rate(&self, d: f64) -> f64 {
        self.borders
            .iter()
            .position(|&border| d <= border)
            .map_or(0.0, |zone| self.rates[zone])
    }

    /// The rate at a constant distance `d`, read with the slack towards the closer zone.
    pub fn rate_with_slack(&self, d: f64) -> f64 {
        self.rate(d - self.slack)
    }
}

/// One node the plan uses.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct NodeModel {
    pub orbit: Orbit,
    pub data: f64,
}

/// A plan segment's geometry and its planned times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Shape {
    Line {
        from: DVec2,
        to: DVec2,
    },
    Arc {
        center: DVec2,
        radius: f64,
        start_angle: f64,
        sweep: f64,
    },
}

/// A segment: its shape and planned start and end times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PlannedSegment {
    pub shape: Shape,
    pub start: f64,
    pub end: f64,
}

/// What a stay is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StayKind {
    Start,
    Sensor,
    Upload,
}

/// A stay on a node's circle: the segments driven there, and the travel leg before it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Stay {
    pub kind: StayKind,
    /// Index into [`SimModel::nodes`].
    pub node: usize,
    /// The travel before the stay (empty for the start stay).
    pub leg: Range<usize>,
    /// The stay's own arcs (may be empty).
    pub arcs: Range<usize>,
    /// The planned arrival on the circle, seconds.
    pub planned_arrival: f64,
    /// The robot's polar angle on the circle at arrival, radians.
    pub arrival_angle: f64,
    /// The robot's sense on the circle.
    pub sign: f64,
    /// The buffer on the leg, seconds.
    pub buffer: Option<TimeBuffer>,
}

/// One robot's plan as the simulator drives it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RobotModel {
    pub segments: Vec<PlannedSegment>,
    /// The start stay, the sensor stays in order, then the upload.
    pub stays: Vec<Stay>,
}

/// Everything the simulator needs from a plan.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SimModel {
    pub speed: f64,
    pub min_separation: f64,
    pub circles_after_upload: bool,
    pub rates: Staircase,
    /// Every node of the scenario: start nodes, end nodes, sensors, in file order.
    pub nodes: Vec<NodeModel>,
    pub robots: Vec<RobotModel>,
    /// Bytes a run must upload in all: every sensor visited plus the start nodes' data.
    pub total_data: f64,
    /// Sensor visits per run.
    pub visits: usize,
    pub planned_full_time: f64,
    pub residual: Option<f64>,
}

fn sign_of(rotation: RotationSpec) -> f64 {
    match rotation {
        RotationSpec::CounterClockwise => 1.0,
        RotationSpec::Clockwise => -1.0,
    }
}

fn positive(item: String, value: f64) -> Result<f64, SimulationError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SimulationError::Scenario {
            item,
            value,
            expected: "a finite positive number",
        })
    }
}

fn finite(item: String, value: f64) -> Result<f64, SimulationError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SimulationError::Scenario {
            item,
            value,
            expected: "a finite number",
        })
    }
}

fn non_negative(item: String, value: f64) -> Result<f64, SimulationError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SimulationError::Scenario {
            item,
            value,
            expected: "a finite number, at least 0",
        })
    }
}

/// The nodes of a scenario in the order start nodes, end nodes, sensors, with their ids.
fn read_nodes(scenario: &ScenarioFile) -> Result<Vec<(String, NodeModel)>, SimulationError> {
    let starts = scenario
        .agents
        .iter()
        .map(|start| (&start.circle, start.node_angle(), start.data));
    let ends = scenario
        .end_nodes
        .iter()
        .map(|end| (&end.circle, end.circle.angle, 0.0));
    let sensors = scenario
        .sensors
        .iter()
        .map(|sensor| (&sensor.circle, sensor.circle.angle, sensor.data));
    starts
        .chain(ends)
        .chain(sensors)
        .map(|(circle, angle, data)| {
            let id = &circle.id;
            let center = DVec2::new(
                finite(format!("node {id} centre x"), circle.center[0])?,
                finite(format!("node {id} centre y"), circle.center[1])?,
            );
            let orbit = Orbit {
                center,
                radius: positive(format!("node {id} radius"), circle.radius)?,
                sign: sign_of(circle.rotation),
                initial_angle: finite(format!("node {id} angle"), angle)?,
            };
            let data = non_negative(format!("node {id} data"), data)?;
            Ok((id.clone(), NodeModel { orbit, data }))
        })
        .collect()
}

impl SimModel {
    /// Reads and checks a plan.
    pub fn from_plan(plan: &PlanFile) -> Result<SimModel, SimulationError> {
        let scenario = &plan.scenario;
        let speed = positive("robot speed".into(), scenario.robot.speed)?;
        let turn = positive("robot max_turn_rate".into(), scenario.robot.max_turn_rate)?;
        let base_rate = positive("rate base_rate".into(), scenario.rate.base_rate)?;
        let min_separation =
            non_negative("robot min_separation".into(), scenario.robot.min_separation)?;
        let named = read_nodes(scenario)?;
        if plan.agents.is_empty() {
            return Err(SimulationError::NoAgents);
        }
        let starts = scenario.agents.len();
        let ends = starts..starts + scenario.end_nodes.len();
        let sensors = ends.end..named.len();
        let find = |id: &str, range: Range<usize>| range.clone().find(|&i| named[i].0 == id);
        let nodes: Vec<NodeModel> = named.iter().map(|(_, node)| node.clone()).collect();
        let mut robots = Vec::new();
        let mut total_data = 0.0;
        let mut visits = 0;
        for agent in &plan.agents {
            let number = agent.agent + 1;
            let unknown = |role, node: &str| SimulationError::UnknownNode {
                agent: number,
                role,
                node: node.to_string(),
            };
            let start =
                find(&agent.start, 0..starts).ok_or_else(|| unknown("start", &agent.start))?;
            let end = find(&agent.end, ends.clone()).ok_or_else(|| unknown("end", &agent.end))?;
            let mut stops = Vec::new();
            for visit in &agent.visits {
                let node = find(&visit.node, sensors.clone())
                    .ok_or_else(|| unknown("sensor", &visit.node))?;
                stops.push((node, visit));
            }
            let segments = read_segments(number, &agent.segments)?;
            let robot = RobotReader {
                agent: number,
                segments: &segments,
                roles: agent.segments.iter().map(SegmentRecord::role).collect(),
                nodes: &nodes,
                ids: &named,
            };
            let start_angle = scenario.agents[start].circle.angle;
            let stays = robot.stays(start, start_angle, &stops, end, &agent.end_visit)?;
            total_data +=
                nodes[start].data + stops.iter().map(|&(n, _)| nodes[n].data).sum::<f64>();
            visits += stops.len();
            robots.push(RobotModel { segments, stays });
        }
        // A replanned plan: the data lost with a robot was there to collect too.
        total_data += plan
            .replan
            .iter()
            .flat_map(|replan| &replan.lost)
            .flat_map(|lost| &lost.lost_data)
            .filter(|data| data.complete)
            .map(|data| data.bytes)
            .sum::<f64>();
        let residual = plan.timing.map(|timing| timing.residual);
        Ok(SimModel {
            speed,
            min_separation,
            circles_after_upload: scenario.robot.after_upload == AfterUpload::Circle,
            rates: Staircase::new(base_rate, speed / turn, scenario.rate.zones),
            nodes,
            robots,
            total_data,
            visits,
            planned_full_time: plan.metrics.full_time,
            residual,
        })
    }
}

fn read_segments(
    agent: usize,
    records: &[SegmentRecord],
) -> Result<Vec<PlannedSegment>, SimulationError> {
    records
        .iter()
        .enumerate()
        .map(|(index, record)| {
            let check = |field: &'static str, value: f64| {
                if value.is_finite() {
                    Ok(value)
                } else {
                    Err(SimulationError::Segment {
                        agent,
                        segment: index + 1,
                        field,
                        value,
                    })
                }
            };
            let (shape, start, end) = match *record {
                SegmentRecord::Line {
                    from,
                    to,
                    start_time,
                    end_time,
                    ..
                } => (
                    Shape::Line {
                        from: DVec2::new(check("from x", from[0])?, check("from y", from[1])?),
                        to: DVec2::new(check("to x", to[0])?, check("to y", to[1])?),
                    },
                    start_time,
                    end_time,
                ),
                SegmentRecord::Arc {
                    center,
                    radius,
                    start_angle,
                    sweep,
                    start_time,
                    end_time,
                    ..
                } => {
                    let radius = check("radius", radius)?;
                    if radius <= 0.0 {
                        return Err(SimulationError::Segment {
                            agent,
                            segment: index + 1,
                            field: "radius",
                            value: radius,
                        });
                    }
                    (
                        Shape::Arc {
                            center: DVec2::new(
                                check("center x", center[0])?,
                                check("center y", center[1])?,
                            ),
                            radius,
                            start_angle: check("start_angle", start_angle)?,
                            sweep: check("sweep", sweep)?,
                        },
                        start_time,
                        end_time,
                    )
                }
            };
            let start = check("start_time", start)?;
            let end = check("end_time", end)?;
            if end < start {
                return Err(SimulationError::Segment {
                    agent,
                    segment: index + 1,
                    field: "duration",
                    value: end - start,
                });
            }
            Ok(PlannedSegment { shape, start, end })
        })
        .collect()
}

/// Cuts one agent's segments into stays and legs.
struct RobotReader<'a> {
    agent: usize,
    segments: &'a [PlannedSegment],
    roles: Vec<SegmentRole>,
    nodes: &'a [NodeModel],
    ids: &'a [(String, NodeModel)],
}

impl RobotReader<'_> {
    fn stays(
        &self,
        start: usize,
        start_angle: f64,
        stops: &[(usize, &datamule_format::VisitRecord)],
        end: usize,
        end_visit: &datamule_format::VisitRecord,
    ) -> Result<Vec<Stay>, SimulationError> {
        let start_orbit = self.nodes[start].orbit;
        let first_arcs = self.run(0, SegmentRole::Start, &start_orbit);
        let mut stays = vec![Stay {
            kind: StayKind::Start,
            node: start,
            leg: 0..0,
            arcs: 0..first_arcs,
            planned_arrival: 0.0,
            arrival_angle: start_angle,
            sign: start_orbit.sign,
            buffer: None,
        }];
        let mut cursor = first_arcs;
        for &(node, visit) in stops {
            let orbit = self.nodes[node].orbit;
            match self.find(cursor, SegmentRole::Visit, &orbit) {
                Some(first) => {
                    let last = self.run(first, SegmentRole::Visit, &orbit);
                    stays.push(self.stay(
                        StayKind::Sensor,
                        node,
                        cursor..first,
                        first..last,
                        visit,
                    )?);
                    cursor = last;
                }
                // A node with no data may be touched without driving its circle.
                None if self.nodes[node].data <= 0.0 => {}
                None => {
                    return Err(SimulationError::VisitNotDriven {
                        agent: self.agent,
                        node: self.ids[node].0.clone(),
                    });
                }
            }
        }
        let orbit = self.nodes[end].orbit;
        let first = self
            .find(cursor, SegmentRole::Upload, &orbit)
            .unwrap_or(self.segments.len());
        let last = self.run(first, SegmentRole::Upload, &orbit);
        stays.push(self.stay(StayKind::Upload, end, cursor..first, first..last, end_visit)?);
        Ok(stays)
    }

    fn stay(
        &self,
        kind: StayKind,
        node: usize,
        leg: Range<usize>,
        arcs: Range<usize>,
        visit: &datamule_format::VisitRecord,
    ) -> Result<Stay, SimulationError> {
        let orbit = self.nodes[node].orbit;
        let (planned_arrival, arrival_angle, sign) = match self.segments.get(arcs.start) {
            Some(PlannedSegment {
                shape: Shape::Arc {
                    start_angle, sweep, ..
                },
                start,
                ..
            }) if !arcs.is_empty() => (*start, *start_angle, if *sweep < 0.0 { -1.0 } else { 1.0 }),
            // No arc (an upload of nothing): where the leg ends.
            _ => {
                let (time, point) = match leg.end.checked_sub(1).and_then(|i| self.segments.get(i))
                {
                    Some(segment) => (segment.end, end_point(&segment.shape)),
                    None => (visit.arrival, orbit.center + DVec2::X * orbit.radius),
                };
                let offset = point - orbit.center;
                (time, offset.y.atan2(offset.x), orbit.sign)
            }
        };
        let buffer = visit.buffer;
        if let Some(buffer) = buffer {
            let leg_time = self.segments[leg.clone()]
                .iter()
                .map(|segment| segment.end - segment.start)
                .sum::<f64>();
            let problem = |field, value: f64, expected: String| SimulationError::Buffer {
                agent: self.agent,
                node: self.ids[node].0.clone(),
                field,
                value,
                expected,
            };
            if !(buffer.late.is_finite() && buffer.late >= 0.0 && buffer.late <= leg_time) {
                return Err(problem(
                    "late",
                    buffer.late,
                    format!("at least 0 and at most the travel's {leg_time} s"),
                ));
            }
            if !(buffer.early.is_finite() && buffer.early >= 0.0) {
                return Err(problem("early", buffer.early, "at least 0".into()));
            }
        }
        Ok(Stay {
            kind,
            node,
            leg,
            arcs,
            planned_arrival,
            arrival_angle,
            sign,
            buffer,
        })
    }

    /// The first segment at or after `from` with `role` that is an arc on `orbit`'s circle.
    fn find(&self, from: usize, role: SegmentRole, orbit: &Orbit) -> Option<usize> {
        (from..self.segments.len()).find(|&i| self.on_circle(i, role, orbit))
    }

    /// The end of the run of arcs with `role` on `orbit`'s circle that starts at `from`.
    fn run(&self, from: usize, role: SegmentRole, orbit: &Orbit) -> usize {
        (from..self.segments.len())
            .find(|&i| !self.on_circle(i, role, orbit))
            .unwrap_or(self.segments.len())
    }

    fn on_circle(&self, index: usize, role: SegmentRole, orbit: &Orbit) -> bool {
        let tolerance = 1e-6 * (1.0 + orbit.radius + orbit.center.abs().max_element());
        self.roles[index] == role
            && matches!(self.segments[index].shape, Shape::Arc { center, radius, .. }
                if (center - orbit.center).length() <= tolerance
                    && (radius - orbit.radius).abs() <= tolerance)
    }
}

/// Where a shape ends.
pub(crate) fn end_point(shape: &Shape) -> DVec2 {
    match *shape {
        Shape::Line { to, .. } => to,
        Shape::Arc {
            center,
            radius,
            start_angle,
            sweep,
        } => center + radius * DVec2::from_angle(start_angle + sweep),
    }
}
