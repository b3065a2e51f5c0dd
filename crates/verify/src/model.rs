//! The verifier's own plain model of a scenario and a plan: node orbits, the rate staircase,
//! obstacles and hulls, and timed segments. Everything here is re-derived from the scenario and
//! the plan file, never taken from the planner.

use datamule_format::RotationSpec;
use glam::DVec2;

use crate::angle::rotation_sign;
use crate::path::Segment;

/// A node moving on its data collection circle at constant speed in the circle's rotation
/// (Assumption 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Centre of the data collection circle.
    pub center: DVec2,
    /// Radius of the circle, metres.
    pub radius: f64,
    /// Direction of travel.
    pub rotation: RotationSpec,
    /// Polar angle of the node at time 0, radians.
    pub initial_angle: f64,
    /// Speed of the node (equal to the robots' speed), m/s.
    pub speed: f64,
}

impl Orbit {
    /// Polar angle (not wrapped) of the node at time `t`.
    pub fn angle_at(&self, t: f64) -> f64 {
        self.initial_angle + rotation_sign(self.rotation) * self.speed / self.radius * t
    }

    /// Position of the node at time `t`.
    pub fn position_at(&self, t: f64) -> DVec2 {
        self.center + self.radius * DVec2::from_angle(self.angle_at(t))
    }
}

/// The staircase rate of Eqs. (4)-(5):
/// zone 1 is `0 ≤ d ≤ Rmin` at `r1`; zone `n ≥ 2` is `(n/2)·Rmin < d ≤ ((n+1)/2)·Rmin` at
/// `r1·2/(n+1)`; beyond the last zone the rate is zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Staircase {
    /// Zone-1 rate `r1`, bytes per second.
    pub base_rate: f64,
    /// Minimum turning radius `Rmin`, metres.
    pub r_min: f64,
    /// Number of zones.
    pub zones: u8,
}

impl Staircase {
    /// The rate at distance `d`, bytes per second (zero beyond the last zone or for a
    /// non-finite distance).
    pub fn rate(&self, d: f64) -> f64 {
        if !d.is_finite() {
            return 0.0;
        }
        if d <= self.r_min {
            return self.base_rate;
        }
        for zone in 2..=self.zones {
            let n = f64::from(zone);
            if d <= (n + 1.0) / 2.0 * self.r_min {
                return self.base_rate * 2.0 / (n + 1.0);
            }
        }
        0.0
    }

    /// The rate at distance `d` read with [`Staircase::slack`] towards the closer zone (a NaN
    /// distance still gives zero).
    pub fn rate_with_slack(&self, d: f64) -> f64 {
        self.rate(self.with_slack(d))
    }

    /// The zone of distance `d` read with the same slack as [`Staircase::rate_with_slack`].
    pub fn zone_with_slack(&self, d: f64) -> Option<u8> {
        self.zone(self.with_slack(d))
    }

    /// The slack at zone bounds, metres: [`crate::tolerance::DISTANCE_TOLERANCE`] times `Rmin`
    /// (the zones are `Rmin / 2` wide, so the slack is the same fraction of a zone at any
    /// scale).
    pub fn slack(&self) -> f64 {
        crate::tolerance::Scale::new(self.r_min, 1.0).distance()
    }

    /// `d − slack`, clamped at zero; NaN stays NaN (so it reads as out of range).
    fn with_slack(&self, d: f64) -> f64 {
        let slack = d - self.slack();
        if slack < 0.0 { 0.0 } else { slack }
    }

    /// The rate of zone `zone` (1 the closest), bytes per second; zero for zone 0.
    pub fn zone_rate(&self, zone: u8) -> f64 {
        match zone {
            0 => 0.0,
            1 => self.base_rate,
            n => self.base_rate * 2.0 / (f64::from(n) + 1.0),
        }
    }

    /// The zone index of distance `d` (1 the closest), `None` beyond the last zone.
    pub fn zone(&self, d: f64) -> Option<u8> {
        if !d.is_finite() {
            return None;
        }
        if d <= self.r_min {
            return Some(1);
        }
        (2..=self.zones).find(|&zone| d <= (f64::from(zone) + 1.0) / 2.0 * self.r_min)
    }
}

/// What a node is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeRole {
    /// A sensor node: its data must be downloaded by exactly one agent.
    Sensor,
    /// A start node: an agent leaves from its circle.
    Start,
    /// An end node: an agent uploads everything it collected on its circle.
    End,
}

/// One node of the scenario as the verifier sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeModel {
    /// The node's id as the scenario names it (used in messages).
    pub id: String,
    /// What the node is for.
    pub role: NodeRole,
    /// Its motion on its data collection circle.
    pub orbit: Orbit,
    /// Data stored (sensor and start nodes), bytes.
    pub data: f64,
}

/// A safety hull (Definition 2) as the verifier measures it: a convex core polygon inflated by
/// `inflation`. A point's signed distance to the hull is its distance to the core minus the
/// inflation, so a piece penetrates by `inflation - distance(piece, core)` when positive (the
/// reported depth is capped at `inflation` once the piece reaches the core polygon).
#[derive(Debug, Clone, PartialEq)]
pub struct HullModel {
    /// The convex core polygon (counter-clockwise vertices; one or two for degenerate hulls).
    pub core: Vec<DVec2>,
    /// The inflation radius, metres.
    pub inflation: f64,
    /// The (first) obstacle the hull covers, for messages.
    pub obstacle: usize,
}

/// The timing errors a plan must survive (issue 29, docs/model.md "Time buffers"): the
/// scenario's `robot.start_delay_tolerance` `D`, `robot.speed_tolerance` `E` and residual `ρ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimingModel {
    /// The largest start delay `D`, seconds.
    pub start_delay: f64,
    /// The largest relative speed error `E`, a fraction below 0.5.
    pub speed: f64,
    /// The residual `ρ`: how far from its planned arrival a robot using the buffers may join a
    /// circle, seconds.
    pub residual: f64,
}

impl TimingModel {
    /// `E / (1 − E)`: the seconds a slowest robot loses per planned second.
    pub fn late_rate(&self) -> f64 {
        self.speed / (1.0 - self.speed)
    }

    /// `E / (1 + E)`: the seconds a fastest robot gains per planned second.
    pub fn early_rate(&self) -> f64 {
        self.speed / (1.0 + self.speed)
    }

    /// `1 + E`: the fastest robot's speed factor.
    pub fn fastest(&self) -> f64 {
        1.0 + self.speed
    }
}

/// Everything the verifier needs from a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioModel {
    /// Robot speed `v`, m/s.
    pub speed: f64,
    /// Minimum turning radius `Rmin`, metres.
    pub r_min: f64,
    /// Required clearance to the raw obstacles, metres.
    pub d_safe: f64,
    /// The field `(width, height)` no path may leave, `None` when its boundary is off.
    pub field: Option<(f64, f64)>,
    /// The least distance between two robots at any instant, metres (0: not checked).
    pub min_separation: f64,
    /// Whether a robot keeps circling its end circle after its upload (`false`: it docks and
    /// leaves the field).
    pub circles_after_upload: bool,
    /// The rate staircase.
    pub rates: Staircase,
    /// All nodes: sensors, starts and ends, in scenario order.
    pub nodes: Vec<NodeModel>,
    /// Per agent, the index (into `nodes`) of its start node.
    pub agent_starts: Vec<usize>,
    /// Per agent, the robot's polar angle on its start circle at time 0 (the start node itself
    /// moves on that circle from its own initial angle, in `nodes`).
    pub start_angles: Vec<f64>,
    /// The raw obstacles' vertices.
    pub obstacles: Vec<Vec<DVec2>>,
    /// The safety hulls, one per obstacle.
    pub hulls: Vec<HullModel>,
    /// The timing errors the plan must survive, `None` when the scenario sets none (issue 29).
    pub timing: Option<TimingModel>,
}

impl ScenarioModel {
    /// The length and time scales every tolerance is relative to (`Rmin`, `Rmin / v`).
    pub fn scale(&self) -> crate::tolerance::Scale {
        crate::tolerance::Scale::new(self.r_min, self.speed)
    }
}

/// One driven segment with the times the plan reports for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedSegment {
    /// The line or arc.
    pub segment: Segment,
    /// When the robot starts it, seconds.
    pub start_time: f64,
    /// When the robot finishes it, seconds.
    pub end_time: f64,
}

impl TimedSegment {
    /// The robot's position at time `t`, driving the segment uniformly between its reported
    /// start and end times (clamped to the segment).
    pub fn position_at(&self, t: f64) -> DVec2 {
        let duration = self.end_time - self.start_time;
        let fraction = if duration > 0.0 {
            ((t - self.start_time) / duration).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.segment
            .pose_at(fraction * self.segment.length())
            .position
    }
}

/// A visit the plan claims: which node, and when the robot is on its circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VisitClaim {
    /// Index into [`ScenarioModel::nodes`].
    pub node: usize,
    /// Reported arrival on the circle, seconds.
    pub arrival: f64,
    /// Reported departure from the circle, seconds.
    pub leave: f64,
    /// Index of the visit record in the plan file's list (for messages and record checks).
    pub record: usize,
}

/// One agent's sub-path as the plan reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentPlanModel {
    /// The timed segments in driving order.
    pub segments: Vec<TimedSegment>,
    /// The sensor visits it claims, in order.
    pub visits: Vec<VisitClaim>,
    /// The end node it claims to upload at (index into the nodes), if any.
    pub end_node: Option<usize>,
    /// The reported completion time `t_full` of this agent, seconds.
    pub t_full: f64,
    /// A replanned robot that was late: at segment `.0` its timetable jumps ahead by `.1`
    /// seconds (the executed prefix ends at its planned pose of `at - late`, the continuation
    /// starts there at `at`).
    pub late: Option<(usize, f64)>,
}

/// A plan as the verifier reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanModel {
    /// One sub-path per agent.
    pub agents: Vec<AgentPlanModel>,
    /// Reported metrics by name, with their values.
    pub metrics: Vec<(String, f64)>,
    /// Each agent's start node, an index into the scenario's start nodes (the agent's own index
    /// but in a replanned plan, whose survivors keep their start nodes).
    pub starts: Vec<usize>,
    /// A replanned plan: the sensor nodes (indices into the nodes) whose data a lost robot took,
    /// with that robot's agent index: not to be read again.
    pub lost: Vec<(usize, usize)>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn staircase_matches_table_1() {
        let rates = Staircase {
            base_rate: 25.0,
            r_min: 4.0,
            zones: 7,
        };
        let expected = [
            (4.0, 25.0, 1),
            (6.0, 25.0 * 2.0 / 3.0, 2),
            (8.0, 12.5, 3),
            (10.0, 10.0, 4),
            (12.0, 25.0 / 3.0, 5),
            (14.0, 25.0 * 2.0 / 7.0, 6),
            (16.0, 6.25, 7),
        ];
        for (d, rate, zone) in expected {
            assert!((rates.rate(d) - rate).abs() < 1e-12, "rate at {d}");
            assert_eq!(rates.zone(d), Some(zone));
        }
        assert_eq!(rates.rate(16.0 + 1e-9), 0.0);
        assert_eq!(rates.zone(16.0 + 1e-9), None);
        assert_eq!(rates.rate(f64::NAN), 0.0);
        assert_eq!(rates.rate_with_slack(f64::NAN), 0.0);
        // A distance a hair beyond a bound keeps the closer zone's rate.
        assert_eq!(rates.rate_with_slack(4.0 + 1e-9), 25.0);
        assert_eq!(rates.zone_with_slack(16.0 + 1e-9), Some(7));
        assert_eq!(rates.zone_with_slack(-1.0), Some(1));
    }

    #[test]
    fn orbit_advances_in_its_rotation() {
        let orbit = Orbit {
            center: DVec2::new(1.0, 1.0),
            radius: 4.0,
            rotation: RotationSpec::Clockwise,
            initial_angle: 0.0,
            speed: 4.0,
        };
        // One radian per second, clockwise: after π/2 s the node is straight below the centre.
        let p = orbit.position_at(PI / 2.0);
        assert!((p - DVec2::new(1.0, -3.0)).length() < 1e-12);
    }
}
