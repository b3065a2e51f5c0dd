//! Why a plan could not be replanned.

use datamule_format::ScenarioError;

use crate::plan::PlanError;

/// Why a plan could not be replanned. Robots are named 1-based, as `plan` prints them.
#[derive(Debug, thiserror::Error)]
pub enum ReplanError {
    /// The replan time is not inside the mission.
    #[error("--at {at}: the replan time must lie in (0, {full_time}), the plan's mission")]
    AtOutsideMission {
        /// The time given.
        at: f64,
        /// The plan's full time.
        full_time: f64,
    },
    /// A robot number that the plan does not have.
    #[error("robot {robot}: the plan has robots 1 to {k}")]
    NoSuchRobot {
        /// The robot, 1-based.
        robot: usize,
        /// How many robots the plan has.
        k: usize,
    },
    /// A robot named twice (lost twice, late twice, or lost and late).
    #[error("robot {robot} is named twice in the events")]
    RobotTwice {
        /// The robot, 1-based.
        robot: usize,
    },
    /// A lateness that is negative, not finite or more than the replan time.
    #[error("robot {robot} late by {seconds} s: give a lateness in [0, {at}] s")]
    BadLateness {
        /// The robot, 1-based.
        robot: usize,
        /// The lateness given.
        seconds: f64,
        /// The replan time.
        at: f64,
    },
    /// A node to remove that the scenario does not have, or that was read by the replan time.
    #[error("--remove {id}: {reason}")]
    BadRemoval {
        /// The node id.
        id: String,
        /// Why.
        reason: &'static str,
    },
    /// The plan is already a replanned one.
    #[error("the plan is already replanned (at {at} s): replan the original plan")]
    AlreadyReplanned {
        /// When it was replanned.
        at: f64,
    },
    /// The plan carries time buffers (issue 29): a continuation's buffers would be checked
    /// against errors built up since the mission start, which it was not planned for.
    #[error(
        "the plan was made with timing tolerances (time buffers): replanning such a plan is not \
         supported yet; replan a plan made without them"
    )]
    WithTimeBuffers,
    /// Every robot is lost, or uploading, while nodes are left to read.
    #[error("no robot is left to read {nodes} node(s) (first: {first})")]
    NoRobotLeft {
        /// How many nodes are unread.
        nodes: usize,
        /// The first of them.
        first: String,
    },
    /// No start circle through a robot's pose passes validation (it is turning close to an
    /// obstacle or a circle): replan a little earlier or later.
    #[error(
        "robot {robot} at ({x:.2}, {y:.2}) at t = {at} s: no turning circle through its pose is \
         clear of the obstacles and circles; replan a little earlier or later"
    )]
    NoTurningCircle {
        /// The robot, 1-based.
        robot: usize,
        /// Its position.
        x: f64,
        /// Its position.
        y: f64,
        /// The replan time.
        at: f64,
    },
    /// A late robot has no unread node left to be replanned around, and its plan can only be
    /// driven on time.
    #[error(
        "robot {robot} is late, but no unread node is left to replan it for: it cannot keep its \
         plan late (replan without --late for it)"
    )]
    NothingLeftForLate {
        /// The robot, 1-based.
        robot: usize,
    },
    /// An entry of the status (`--status`, 1-based) that the plan cannot hold.
    #[error("status entry {entry}: {reason}")]
    Status {
        /// The entry, 1-based.
        entry: usize,
        /// What is wrong, naming the robot (1-based) and node.
        reason: String,
    },
    /// The scenario with the added and without the removed nodes is invalid (naming the node).
    #[error("the scenario with the changes is invalid: {0}")]
    Scenario(#[from] ScenarioError),
    /// The continuation could not be planned.
    #[error("the continuation from t = {at} s could not be planned: {source}")]
    Plan {
        /// The replan time.
        at: f64,
        /// Why.
        source: Box<PlanError>,
    },
}
