//! Where each robot of a plan is at the replan time, and what it has read: read off the plan's
//! own segments and visit records (the plan's timetable, shifted for a late robot).

use datamule_format::{AgentPlan, SegmentRecord, SegmentRole, StartSpec};
use glam::DVec2;

/// A robot's pose: position and heading (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pose {
    /// Position, metres.
    pub position: DVec2,
    /// Heading, radians.
    pub heading: f64,
}

/// What the robot is doing at its plan time `tau`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Doing {
    /// On its start circle before leaving it, with the start node's bytes still to read.
    Start { remaining: f64 },
    /// On the circle of visit `visit` (an index into the agent's visits), with `remaining`
    /// bytes still to download (0: reading done, waiting to leave).
    Visit { visit: usize, remaining: f64 },
    /// Driving between circles (a tangent, a hull arc or a jog).
    Driving,
    /// Uploading at its end node, or done: it keeps its plan.
    Uploading,
}

/// One robot at the replan time.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AgentState {
    /// The plan time of the robot's pose: the replan time minus how late the robot is.
    pub tau: f64,
    /// The index of the segment under way at `tau` (`segments.len()` when done).
    pub segment: usize,
    /// The pose at `tau`.
    pub pose: Pose,
    /// What it is doing.
    pub doing: Doing,
    /// The visits (indices) whose downloads were complete by `tau`.
    pub read: Vec<usize>,
    /// The bytes it carries: every complete download, the start node's bytes read and the part
    /// of a download under way.
    pub carried: f64,
    /// The start node's bytes read by `tau` (0 when it holds none).
    pub start_read: f64,
    /// Visits (indices) the timetable has complete but the robots' status says were cut short,
    /// with the bytes read: the node is read again in full, the part read does not count.
    pub short: Vec<(usize, f64)>,
}

/// Which circle a replanned robot's continuation starts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StartKind {
    /// Its own start circle (it had not left it).
    StartCircle,
    /// The circle of its visit `visit` (it was reading there, or waiting to leave).
    Visit {
        /// The visit's index in the agent's visits.
        visit: usize,
    },
    /// A minimum-radius circle tangent to its heading.
    Turn,
}

impl StartKind {
    /// The role the continuation's first arcs (its "start" arcs) take in the joined plan.
    pub(crate) fn role(self) -> SegmentRole {
        match self {
            StartKind::StartCircle => SegmentRole::Start,
            StartKind::Visit { .. } => SegmentRole::Visit,
            StartKind::Turn => SegmentRole::Turn,
        }
    }
}

/// A robot that is replanned: its index, its state and its start circle.
pub(crate) struct Replanned {
    /// The agent's index (0-based).
    pub agent: usize,
    /// Where it is at the replan time.
    pub state: AgentState,
    /// Its start circle in the continuation's scenario.
    pub start: StartSpec,
    /// Which circle that is.
    pub kind: StartKind,
}

/// The state of `agent` at plan time `tau`.
pub(crate) fn agent_state(agent: &AgentPlan, tau: f64) -> AgentState {
    let segments = &agent.segments;
    let segment = segments
        .iter()
        .position(|s| tau < s.end_time())
        .unwrap_or(segments.len());
    let pose = match segments.get(segment).or(segments.last()) {
        Some(record) => pose_at(record, tau.clamp(record.start_time(), record.end_time())),
        None => Pose {
            position: DVec2::ZERO,
            heading: 0.0,
        },
    };
    let read: Vec<usize> = agent
        .visits
        .iter()
        .enumerate()
        .filter(|(_, v)| v.arrival + v.download_time <= tau)
        .map(|(index, _)| index)
        .collect();
    let mut carried: f64 = read.iter().map(|&i| agent.visits[i].data).sum();
    let start_read = agent.start_visit.as_ref().map_or(0.0, |visit| {
        (visit.rate * (tau - visit.arrival).max(0.0)).min(visit.data)
    });
    carried += start_read;
    let role = segments.get(segment).map(SegmentRecord::role);
    let doing = if agent.end_visit.arrival <= tau || role.is_none() {
        Doing::Uploading
    } else if role == Some(SegmentRole::Start) {
        let data = agent.start_visit.as_ref().map_or(0.0, |visit| visit.data);
        Doing::Start {
            remaining: (data - start_read).max(0.0),
        }
    } else if let Some(visit) = agent
        .visits
        .iter()
        .position(|v| role == Some(SegmentRole::Visit) && v.arrival <= tau && tau < v.leave)
    {
        let record = &agent.visits[visit];
        let done = (record.rate * (tau - record.arrival)).min(record.data);
        let remaining = if read.contains(&visit) {
            0.0
        } else {
            carried += done;
            record.data - done
        };
        Doing::Visit { visit, remaining }
    } else {
        Doing::Driving
    };
    AgentState {
        tau,
        segment,
        pose,
        doing,
        read,
        carried,
        start_read,
        short: Vec::new(),
    }
}

/// The pose on `record` at time `t` (within its times).
pub(crate) fn pose_at(record: &SegmentRecord, t: f64) -> Pose {
    let (position, heading) = record.pose_at(t);
    Pose {
        position: DVec2::from_array(position),
        heading,
    }
}

/// `record` cut at time `t` (strictly inside it): the part driven before `t`.
pub(crate) fn cut(record: &SegmentRecord, t: f64) -> SegmentRecord {
    let mut piece = *record;
    let fraction = (t - record.start_time()) / (record.end_time() - record.start_time());
    match &mut piece {
        SegmentRecord::Line { to, end_time, .. } => {
            *to = pose_at(record, t).position.to_array();
            *end_time = t;
        }
        SegmentRecord::Arc {
            sweep, end_time, ..
        } => {
            *sweep *= fraction;
            *end_time = t;
        }
    }
    piece
}

/// The driven prefix of `segments` up to plan time `tau`, the segment under way cut at `tau`.
pub(crate) fn prefix(segments: &[SegmentRecord], tau: f64) -> Vec<SegmentRecord> {
    let mut driven: Vec<SegmentRecord> = segments
        .iter()
        .take_while(|s| s.end_time() <= tau)
        .copied()
        .collect();
    if let Some(under_way) = segments.get(driven.len())
        && under_way.start_time() < tau
    {
        driven.push(cut(under_way, tau));
    }
    driven
}

/// `record` with its times moved by `dt` and, if given, its role replaced.
pub(crate) fn shifted(record: &SegmentRecord, dt: f64, role: Option<SegmentRole>) -> SegmentRecord {
    let mut moved = *record;
    match &mut moved {
        SegmentRecord::Line {
            start_time,
            end_time,
            role: r,
            ..
        }
        | SegmentRecord::Arc {
            start_time,
            end_time,
            role: r,
            ..
        } => {
            *start_time += dt;
            *end_time += dt;
            if let Some(role) = role {
                *r = role;
            }
        }
    }
    moved
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arc() -> SegmentRecord {
        SegmentRecord::Arc {
            role: SegmentRole::Visit,
            center: [1.0, 2.0],
            radius: 5.0,
            start_angle: 0.5,
            sweep: -3.0,
            start_time: 10.0,
            end_time: 25.0,
        }
    }

    #[test]
    fn a_cut_arc_ends_where_the_whole_arc_is_at_that_time_and_keeps_its_start() {
        let whole = arc();
        let piece = cut(&whole, 14.0);
        let (at, end) = (pose_at(&whole, 14.0), pose_at(&piece, 14.0));
        assert!((at.position - end.position).length() < 1e-12);
        assert!((at.heading - end.heading).abs() < 1e-12);
        assert_eq!(pose_at(&piece, 10.0), pose_at(&whole, 10.0));
        // Clockwise: the heading is the radius direction turned by -π/2.
        let radial = at.position - DVec2::new(1.0, 2.0);
        assert!(radial.dot(DVec2::from_angle(at.heading)).abs() < 1e-9);
        assert!(radial.perp_dot(DVec2::from_angle(at.heading)) < 0.0);
    }

    #[test]
    fn the_prefix_keeps_whole_segments_and_cuts_the_one_under_way() {
        let line = SegmentRecord::Line {
            role: SegmentRole::Travel,
            from: [0.0, 0.0],
            to: [10.0, 0.0],
            start_time: 0.0,
            end_time: 10.0,
        };
        let segments = [line, shifted(&arc(), 0.0, None)];
        assert_eq!(prefix(&segments, 10.0), vec![line]);
        let driven = prefix(&segments, 12.0);
        assert_eq!(driven.len(), 2);
        assert_eq!(driven[0], line);
        assert_eq!(driven[1].end_time(), 12.0);
        assert_eq!(prefix(&segments, 5.0)[0].end_time(), 5.0);
    }
}
