//! Typed errors of the sub-path planner.

use datamule_geometry::TangentError;
use datamule_timing::TimingError;
use datamule_transmission::TransmissionError;
use thiserror::Error;

/// Everything that can go wrong when planning one sub-path (Algorithms 3-5).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DynamicError {
    /// The robot speed is not finite and positive: pass `v` in m/s (4 in the paper).
    #[error("robot speed must be finite and positive (m/s), got {speed}")]
    InvalidSpeed {
        /// The rejected speed.
        speed: f64,
    },
    /// A node moves at another speed than the robot, which breaks the constant-distance model of
    /// Assumption 1: give every node the robot's speed.
    #[error("node {node} moves at {node_speed} m/s but the robot drives at {speed} m/s")]
    SpeedMismatch {
        /// The node id.
        node: String,
        /// The node's speed.
        node_speed: f64,
        /// The robot's speed.
        speed: f64,
    },
    /// A data collection circle is tighter than the robot can turn: its radius must be at least
    /// `Rmin` (Assumption 1).
    #[error(
        "circle of node {node} has radius {radius} m, below the minimum turning radius {r_min} m"
    )]
    CircleTooTight {
        /// The node id.
        node: String,
        /// The circle's radius.
        radius: f64,
        /// The minimum turning radius.
        r_min: f64,
    },
    /// A safety hull's corners are tighter than the robot can turn: build hulls with
    /// `corner_radius >= Rmin` (Definition 2).
    #[error(
        "safety hull {} has corner radius {corner_radius} m, below the minimum turning radius {r_min} m",
        hull + 1
    )]
    HullTooSharp {
        /// Index of the hull (0-based; messages count from 1).
        hull: usize,
        /// Its corner radius.
        corner_radius: f64,
        /// The minimum turning radius.
        r_min: f64,
    },
    /// A safety hull has no corner: build hulls with `datamule_geometry::safety_hulls`.
    #[error("safety hull {} has no corners", hull + 1)]
    EmptyHull {
        /// Index of the hull (0-based; messages count from 1).
        hull: usize,
    },
    /// A node's data collection circle runs into a safety hull, so the robot cannot drive on it
    /// without collision: move the node or the obstacle.
    #[error("circle of node {node} enters safety hull {}", hull + 1)]
    CircleBlocked {
        /// The node id.
        node: String,
        /// Index of the hull it enters (0-based; messages count from 1).
        hull: usize,
    },
    /// No line of leg `leg`'s alternative has room for a jog of `extra` metres clear of the
    /// hulls and inside the field ([`crate::Alternative::lengthened`]).
    #[error("leg {} has no room for a jog of {extra:.2} m", leg + 1)]
    NoJogRoom {
        /// The leg (0-based: leg `i` leaves circle `i`; messages count from 1).
        leg: usize,
        /// The length the jog was to add, metres.
        extra: f64,
    },
    /// An input number is NaN, infinite or out of range: pass a finite value in range.
    #[error("{what} is invalid: {value}")]
    InvalidInput {
        /// Which input was bad.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A parameter is out of range: see the setter's documentation for the valid range.
    #[error("parameter {what} is invalid: {value}")]
    InvalidParameter {
        /// Which parameter was bad.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A given choice of alternatives does not fit the legs: pass one index per leg, each below
    /// that leg's alternative count.
    #[error("choice {index} for leg {leg} is invalid ({count} available)")]
    InvalidChoice {
        /// The leg (or, for a wrong length, the shorter of the two lengths).
        leg: usize,
        /// The index given (or, for a wrong length, the choice's length).
        index: usize,
        /// The number of alternatives of the leg (or, for a wrong length, the number of legs).
        count: usize,
    },
    /// No collision-free alternative joins two consecutive circles of the sequence: move the
    /// nodes, reverse a circle's rotation, or raise `max_detour_depth`.
    #[error("no collision-free path from {from} to {to}: {reason}")]
    NoAlternative {
        /// The node the leg leaves.
        from: String,
        /// The node the leg joins.
        to: String,
        /// Why no alternative was found.
        reason: NoAlternativeReason,
    },
    /// Every choice of alternatives reaches some node at a distance beyond the last
    /// transmission zone, so its transfer never completes: use more zones or smaller circles.
    #[error("node {node} is reached at {distance:.3} m, beyond the last zone (max {max} m)")]
    OutOfRange {
        /// The node id.
        node: String,
        /// The robot-node distance.
        distance: f64,
        /// The outer bound of the last zone.
        max: f64,
    },
    /// The search would do more work than [`crate::DynamicParams::max_stays`] allows: lower
    /// the colony's cycles or ants, use [`crate::Solver::Auto`] instead of the exact search, or
    /// raise the limit.
    #[error("{search} needs more than {limit} stays on circles (about {stays:.1e})")]
    WorkLimit {
        /// Which search: `algorithm 5` (the colony) or `the exact branch and bound`.
        search: &'static str,
        /// The stays it would compute (the colony's estimate, or the limit reached).
        stays: f64,
        /// [`crate::DynamicParams::max_stays`].
        limit: u64,
    },
    /// The rate model rejected a query (a bad data amount, say).
    #[error("rate model rejected node {node}")]
    Transmission {
        /// The node id.
        node: String,
        /// The cause.
        #[source]
        source: TransmissionError,
    },
    /// The timing model rejected a visit (too many loops for a `u32`, say).
    #[error("timing of node {node} failed")]
    Timing {
        /// The node id.
        node: String,
        /// The cause.
        #[source]
        source: TimingError,
    },
}

/// Why a leg has no collision-free alternative.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NoAlternativeReason {
    /// The two circles have no direction-correct tangent (they overlap or one contains the
    /// other), and no detour was found either.
    #[error("no direction-correct tangent")]
    NoTangent(#[source] TangentError),
    /// Every candidate is blocked even after detours `max_detour_depth` deep.
    #[error("every candidate is blocked (detour depth {max_detour_depth})")]
    Blocked {
        /// The depth bound used.
        max_detour_depth: usize,
    },
    /// Every collision-free candidate leaves the field (round a hull that reaches past its
    /// edge): move the obstacle or the node, or switch the boundary off.
    #[error("every one of the {candidates} collision-free candidates leaves the field")]
    LeavesField {
        /// How many collision-free candidates there were.
        candidates: usize,
    },
}
