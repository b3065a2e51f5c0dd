//! The typed violations of Definition 1 the verifier reports, and the report itself.

use std::fmt;

/// One way a plan breaks Definition 1 (or disagrees with itself), with where it happens.
///
/// `agent` is the 0-based agent index, `segment` the 0-based index into that agent's segment
/// list, `node` the scenario's node id; the messages count agents, segments and obstacles from 1,
/// as the figures label them (`agent 0` is "agent 1"). Lengths in metres, times in seconds, data in bytes.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Violation {
    /// Condition 1: the end of `segment - 1` and the start of `segment` are apart.
    #[error("agent {agent_number} segment {segment_number}: position jumps by {gap:.6} m at the joint", agent_number = .agent + 1, segment_number = .segment + 1)]
    PositionGap {
        /// Agent index.
        agent: usize,
        /// Index of the segment after the joint.
        segment: usize,
        /// Distance between the two poses, metres.
        gap: f64,
    },
    /// Condition 1 (Definition 3): the heading changes abruptly at the joint before `segment`.
    #[error("agent {agent_number} segment {segment_number}: heading jumps by {gap:.6} rad at the joint", agent_number = .agent + 1, segment_number = .segment + 1)]
    HeadingGap {
        /// Agent index.
        agent: usize,
        /// Index of the segment after the joint.
        segment: usize,
        /// Absolute heading change, radians.
        gap: f64,
    },
    /// Condition 1: an arc is tighter than the minimum turning radius.
    #[error("agent {agent_number} segment {segment_number}: curvature {curvature:.6} exceeds 1/Rmin = {max:.6}", agent_number = .agent + 1, segment_number = .segment + 1)]
    Curvature {
        /// Agent index.
        agent: usize,
        /// Segment index.
        segment: usize,
        /// Curvature of the arc, 1/m.
        curvature: f64,
        /// The bound `1 / Rmin`.
        max: f64,
    },
    /// A segment is degenerate (non-finite numbers, negative or zero radius).
    #[error("agent {agent_number} segment {segment_number}: malformed segment ({reason})", agent_number = .agent + 1, segment_number = .segment + 1)]
    MalformedSegment {
        /// Agent index.
        agent: usize,
        /// Segment index.
        segment: usize,
        /// What is wrong.
        reason: String,
    },
    /// Beyond Definition 1: a segment leaves the field `[0, width] × [0, height]`.
    #[error(
        "agent {} segment {}: leaves the field by {excursion:.6} m",
        agent + 1,
        segment + 1
    )]
    OutsideField {
        /// Agent index.
        agent: usize,
        /// Segment index.
        segment: usize,
        /// How far outside, metres.
        excursion: f64,
    },
    /// Beyond Definition 1: two robots come closer than `robot.min_separation`.
    #[error(
        "agents {} and {} are {distance:.3} m apart at t = {time:.2} s (at least {separation} m \
         wanted; sampled to within {resolution:.4} m), on their segments {} and {}",
        first + 1,
        second + 1,
        first_segment + 1,
        second_segment + 1
    )]
    RobotsTooClose {
        /// The first agent's index.
        first: usize,
        /// The second agent's index.
        second: usize,
        /// When they are closest, seconds.
        time: f64,
        /// Their distance then, metres.
        distance: f64,
        /// The separation wanted, metres.
        separation: f64,
        /// The segment the first agent drives then (index into its segments).
        first_segment: usize,
        /// The segment the second agent drives then.
        second_segment: usize,
        /// The sampling's bound on the error of `distance`, metres.
        resolution: f64,
    },
    /// Condition 2: a segment enters a safety hull.
    #[error(
        "agent {agent_number} segment {segment_number}: enters the safety hull of obstacle {hull_number} by {depth:.3e} m", agent_number = .agent + 1, segment_number = .segment + 1, hull_number = .hull + 1)]
    HullPenetration {
        /// Agent index.
        agent: usize,
        /// Segment index.
        segment: usize,
        /// Obstacle (hull) index.
        hull: usize,
        /// Penetration depth, metres.
        depth: f64,
    },
    /// Condition 2: a segment comes closer than `d_safe` to a raw obstacle.
    #[error(
        "agent {agent_number} segment {segment_number}: clearance {clearance:.6} m to obstacle {obstacle_number} is below d_safe = {d_safe}", agent_number = .agent + 1, segment_number = .segment + 1, obstacle_number = .obstacle + 1)]
    Clearance {
        /// Agent index.
        agent: usize,
        /// Segment index.
        segment: usize,
        /// Obstacle index.
        obstacle: usize,
        /// Distance from the segment to the obstacle, metres.
        clearance: f64,
        /// The required clearance.
        d_safe: f64,
    },
    /// Condition 3: the robot does not stay on the node's circle long enough (or close enough)
    /// to download all its data.
    #[error("agent {agent_number} node {node}: downloaded {downloaded:.1} of {required:.1} bytes", agent_number = .agent + 1)]
    DownloadIncomplete {
        /// Agent index.
        agent: usize,
        /// Node id.
        node: String,
        /// Data integrated along the re-simulated visit, bytes.
        downloaded: f64,
        /// Data stored on the node, bytes.
        required: f64,
    },
    /// Condition 3: the upload at the end node does not finish.
    #[error("agent {agent_number} end node {node}: uploaded {uploaded:.1} of {required:.1} bytes", agent_number = .agent + 1)]
    UploadIncomplete {
        /// Agent index.
        agent: usize,
        /// End node id.
        node: String,
        /// Data integrated on the end circle, bytes.
        uploaded: f64,
        /// Data the agent collected, bytes.
        required: f64,
    },
    /// A claimed visit is not driven: the robot never follows the node's circle in its
    /// rotation at the reported times.
    #[error(
        "agent {agent_number} node {node}: claimed visit at t = {arrival:.3} s is not on the node's circle", agent_number = .agent + 1)]
    VisitNotDriven {
        /// Agent index.
        agent: usize,
        /// Node id.
        node: String,
        /// Reported arrival time.
        arrival: f64,
    },
    /// A visit record disagrees with the driven plan or with the rate model (arrival, leave,
    /// distance, zone, rate, data, download time).
    #[error("agent {agent_number} node {node}: reported {field} {reported:.6}, re-derived {expected:.6}", agent_number = .agent + 1)]
    VisitMismatch {
        /// Agent index.
        agent: usize,
        /// Node id.
        node: String,
        /// Which field of the visit record.
        field: &'static str,
        /// The reported value.
        reported: f64,
        /// The value re-derived from the segments, the scenario and the rate model.
        expected: f64,
    },
    /// A visit record's `loops` disagrees with the stay driven on the node's circle: the stay
    /// turns `turns` times, so it drives `⌊turns⌋` full loops (a sensor node: beyond the
    /// partial turn from arrival to departure; the end node: completed during the upload), and
    /// `reported` is off by at least one whole loop (see `checks::loops_agree`).
    #[error(
        "agent {agent_number} node {node}: reported {reported} loops, but the stay turns {turns:.6} times on the circle", agent_number = .agent + 1)]
    LoopsMismatch {
        /// Agent index.
        agent: usize,
        /// Node id (a sensor node, or the end node for the upload).
        node: String,
        /// The reported `loops`.
        reported: u32,
        /// The turns driven on the circle during the stay, `swept angle / 2π`.
        turns: f64,
    },
    /// The scenario copy the plan carries (`plan.scenario`) differs from the scenario it is
    /// verified against, first at `part` (checked in file order: field, robot, rate, start
    /// nodes, end nodes, sensors, obstacles).
    #[error(
        "plan: its scenario copy differs at {part}: `{reported}` in the plan, `{expected}` given"
    )]
    ScenarioMismatch {
        /// The first differing part, e.g. `sensor N3 data`, `obstacle 2 vertices`,
        /// `robot speed`, `sensors count`.
        part: String,
        /// The value in the plan's copy.
        reported: String,
        /// The value in the scenario given.
        expected: String,
    },
    /// A record names the wrong thing (agent index, start node id, end node id, sequence).
    #[error("agent {agent_number}: {field} is `{reported}`, expected `{expected}`", agent_number = .agent + 1)]
    RecordMismatch {
        /// Agent index (position in the plan's agent list).
        agent: usize,
        /// Which field.
        field: &'static str,
        /// The reported value.
        reported: String,
        /// The value expected from the scenario or the rest of the plan.
        expected: String,
    },
    /// A plan-level record disagrees with the rest of the plan (`k`, `metrics.zone_counts`).
    #[error("plan: {field} is `{reported}`, expected `{expected}`")]
    PlanMismatch {
        /// Which field.
        field: &'static str,
        /// The reported value.
        reported: String,
        /// The value re-derived from the plan.
        expected: String,
    },
    /// The scenario breaks a fact the verifier relies on (validation would reject it: a speed,
    /// turn rate, radius or rate that is not positive, a number that is not finite, two nodes
    /// with one id), so the plan was not checked against it.
    #[error("scenario: {part} {reason}")]
    ScenarioInvalid {
        /// What is wrong, e.g. `robot speed`, `sensor N3 radius`, `node id N3`.
        part: String,
        /// Why, e.g. `must be positive and finite, got 0`.
        reason: String,
    },
    /// The scenario's safety hulls could not be built, so hull penetration was not checked.
    #[error("safety hulls could not be built: {reason}")]
    HullsUnavailable {
        /// Why.
        reason: String,
    },
    /// Condition 4: the sub-path does not start at its agent's start pose.
    #[error(
        "agent {agent_number}: starts {distance:.6} m / {heading_gap:.6} rad away from its start pose on node {node}", agent_number = .agent + 1)]
    WrongStart {
        /// Agent index.
        agent: usize,
        /// Start node id.
        node: String,
        /// Distance from the start point, metres.
        distance: f64,
        /// Heading difference, radians.
        heading_gap: f64,
    },
    /// Condition 4: the sub-path does not end on an end node's circle.
    #[error("agent {agent_number}: does not end on an end node's circle ({reason})", agent_number = .agent + 1)]
    WrongEnd {
        /// Agent index.
        agent: usize,
        /// What is wrong.
        reason: String,
    },
    /// The agent has no segments at all.
    #[error("agent {agent_number}: empty sub-path", agent_number = .agent + 1)]
    EmptyPath {
        /// Agent index.
        agent: usize,
    },
    /// Condition 5: no sub-path visits this sensor node.
    #[error("node {node}: not visited by any agent")]
    NodeMissing {
        /// Node id.
        node: String,
    },
    /// Condition 5: more than one visit of this sensor node.
    #[error("node {node}: visited more than once (by agents {agent_numbers:?})", agent_numbers = .agents.iter().map(|agent| agent + 1).collect::<Vec<_>>())]
    NodeVisitedTwice {
        /// Node id.
        node: String,
        /// The visiting agents, one entry per visit.
        agents: Vec<usize>,
    },
    /// A replanned plan: a survivor claims a node whose data was lost with a lost robot.
    #[error(
        "node {node}: its data was lost with robot {lost_number}, but agent {agent_number} claims to read it",
        lost_number = .lost + 1,
        agent_number = .agent + 1
    )]
    LostDataClaimed {
        /// Node id.
        node: String,
        /// The lost robot's agent index.
        lost: usize,
        /// The claiming agent's index.
        agent: usize,
    },
    /// A replanned plan's record disagrees with its agents, or (against the original plan) a
    /// segment of an executed prefix was changed.
    #[error("replan: {reason}")]
    Replan {
        /// What is wrong, naming the agent (1-based) and segment.
        reason: String,
    },
    /// The plan names a node that is not a sensor node of the scenario.
    #[error("agent {agent_number}: visit of unknown or non-sensor node {node}", agent_number = .agent + 1)]
    UnknownNode {
        /// Agent index.
        agent: usize,
        /// The name the plan uses.
        node: String,
    },
    /// The plan has a different number of agents than the scenario.
    #[error("plan has {reported} agents, scenario has {expected}")]
    AgentCount {
        /// Agents in the plan.
        reported: usize,
        /// Agents in the scenario.
        expected: usize,
    },
    /// Reported segment times disagree with length / v, or do not chain.
    #[error(
        "agent {agent_number} segment {segment_number}: reported {what} {reported:.6} s, expected {expected:.6} s", agent_number = .agent + 1, segment_number = .segment + 1)]
    TimeMismatch {
        /// Agent index.
        agent: usize,
        /// Segment index.
        segment: usize,
        /// `"duration"` or `"start time"`.
        what: &'static str,
        /// The reported value.
        reported: f64,
        /// The value re-derived from the geometry.
        expected: f64,
    },
    /// The plan claims a timing margin (`metrics.timing_margin`) that a smaller start delay
    /// already breaks: every robot late by `delay` seconds, driving its path unchanged, leaves
    /// the node with part of its data (issue 29).
    #[error(
        "agent {agent_number} node {node}: a start delay of {delay:.3} s leaves the download short, \
         but the plan claims a timing margin of {claimed:.3} s",
        agent_number = .agent + 1
    )]
    TimingMarginOverstated {
        /// Agent index.
        agent: usize,
        /// Node id.
        node: String,
        /// The least delay found that leaves the download short, seconds.
        delay: f64,
        /// The plan's claimed margin, seconds.
        claimed: f64,
    },
    /// Issue 29: the plan's `timing` block does not state the scenario's timing tolerances
    /// (absent although the scenario sets them, different, or present although it sets none).
    #[error("plan: timing is {reported}, but the scenario's tolerances give {expected}")]
    TimingClaimMismatch {
        /// The plan's block, e.g. `absent` or `(start_delay_tolerance 1, speed_tolerance 0.01,
        /// residual 0.1)`.
        reported: String,
        /// What the scenario's `robot` section gives, in the same form.
        expected: String,
    },
    /// Issue 29: the travel into a node has a buffer to take out (`late > 0`) but no S-jog to
    /// shorten or grow.
    #[error(
        "agent {agent_number} node {node}: the travel into it needs a buffer of {late:.6} s \
         but has no jog (three arcs of role jog)",
        agent_number = .agent + 1
    )]
    BufferWithoutJog {
        /// Agent index.
        agent: usize,
        /// The node the travel leads to.
        node: String,
        /// The late buffer needed (the larger of the record's and the bound), seconds.
        late: f64,
    },
    /// Issue 29: shortening the leg's jogs to nothing saves less than `late` at the fastest
    /// speed: `late · v (1 + E)` exceeds the jogs' extra length `X`.
    #[error(
        "agent {agent_number} node {node}: buffer late {late:.6} s needs {needed:.6} m of jog \
         to take out at the fastest speed, but the jogs of the travel add {extra:.6} m",
        agent_number = .agent + 1
    )]
    BufferExceedsJog {
        /// Agent index.
        agent: usize,
        /// The node the travel leads to.
        node: String,
        /// The buffer's `late`, seconds.
        late: f64,
        /// `late · v (1 + E)`, metres.
        needed: f64,
        /// `X`, the jogs' arc length minus their footprint, metres.
        extra: f64,
    },
    /// Issue 29: the leg's jog cannot be shortened or grown as its buffer needs: the grown jog
    /// (same base line, centre and side, extra `X + early · v (1 + E)`) needs a turn beyond
    /// 0.9π, does not fit on the line around it, enters a safety hull or leaves the field, or
    /// the shortened jog's footprint line enters a hull or leaves the field.
    #[error(
        "agent {agent_number} segment {segment_number} (the jog into node {node}): {reason}",
        agent_number = .agent + 1,
        segment_number = .segment + 1
    )]
    JogNotRealizable {
        /// Agent index.
        agent: usize,
        /// Index of the jog's first arc.
        segment: usize,
        /// The node the travel leads to.
        node: String,
        /// Why.
        reason: String,
    },
    /// Issue 29: three arcs of role `jog` that are not an S-jog (equal radii, turns `θ`, `2θ`,
    /// `θ` in alternating senses, `0 < θ ≤ π`), on a plan with timing tolerances.
    #[error(
        "agent {agent_number} segment {segment_number}: the jog is malformed ({reason})",
        agent_number = .agent + 1,
        segment_number = .segment + 1
    )]
    JogMalformed {
        /// Agent index.
        agent: usize,
        /// Index of the first arc of the group.
        segment: usize,
        /// What is wrong.
        reason: String,
    },
    /// Issue 29 (stay rule): a stay is shorter than a robot within the tolerances needs to
    /// read (or upload) everything at the worst phase its arrival and drift allow.
    #[error(
        "agent {agent_number} node {node}: the {what} lasts {stay:.6} s, but a robot within the \
         timing tolerances needs {required:.6} s",
        agent_number = .agent + 1
    )]
    StayNotRobust {
        /// Agent index.
        agent: usize,
        /// Node id (start, sensor or end node).
        node: String,
        /// `"stay"` (start or sensor: leave − arrival) or `"upload"` (`t_full` − arrival).
        what: &'static str,
        /// The planned duration, seconds.
        stay: f64,
        /// `(1 + E) t*` for a stay, `t*` for the upload, seconds.
        required: f64,
    },
    /// Issue 29 (stay rule): the worst phase a robot within the tolerances may meet puts the
    /// node beyond the last zone (rate 0), so no stay is long enough.
    #[error(
        "agent {agent_number} node {node}: a robot within the timing tolerances may be \
         {distance:.6} m from the node, beyond the last zone",
        agent_number = .agent + 1
    )]
    StayOutOfRange {
        /// Agent index.
        agent: usize,
        /// Node id.
        node: String,
        /// The worst distance, metres.
        distance: f64,
    },
    /// Issue 29 (separation rule): two robots, each within its timing slack of its planned
    /// position, may come closer than `min_separation`: their planned distance is below
    /// `min_separation + v (1 + E) (δ_a + δ_b)`.
    #[error(
        "agents {} and {} are {distance:.3} m apart at t = {time:.2} s, but robots within the \
         timing tolerances need {required:.3} m (sampled to within {resolution:.4} m), on their \
         segments {} and {}",
        first + 1,
        second + 1,
        first_segment + 1,
        second_segment + 1
    )]
    RobotsTooCloseForTolerances {
        /// The first agent's index.
        first: usize,
        /// The second agent's index.
        second: usize,
        /// When the shortfall is largest, seconds.
        time: f64,
        /// Their planned distance then, metres.
        distance: f64,
        /// `min_separation + v (1 + E) (δ_a + δ_b)` then, metres.
        required: f64,
        /// The segment the first agent drives then.
        first_segment: usize,
        /// The segment the second agent drives then.
        second_segment: usize,
        /// The sampling's bound on the error of `distance`, metres.
        resolution: f64,
    },
    /// A reported metric disagrees with the plan.
    #[error("metric {metric}: reported {reported:.6}, expected {expected:.6}")]
    MetricMismatch {
        /// The metric's name.
        metric: String,
        /// The reported value.
        reported: f64,
        /// The value re-derived from the plan.
        expected: f64,
    },
}

/// Every violation found in a plan; empty means the plan is viable.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VerifyReport {
    /// The violations, grouped by check in a fixed order (condition 1 to 6).
    pub violations: Vec<Violation>,
}

impl VerifyReport {
    /// Whether no violation was found (Definition 1 holds).
    pub fn is_viable(&self) -> bool {
        self.violations.is_empty()
    }
}

impl fmt::Display for VerifyReport {
    /// `viable` or one violation per line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.violations.is_empty() {
            return write!(f, "viable");
        }
        for (index, violation) in self.violations.iter().enumerate() {
            if index > 0 {
                writeln!(f)?;
            }
            write!(f, "{violation}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
