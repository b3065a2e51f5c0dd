//! datamule-team: keeping a team of robots apart.
//!
//! The sub-paths of Algorithms 3-5 are planned one agent at a time; nothing in the paper stops
//! two robots from meeting (uploading side by side on a shared end circle, passing the same hull
//! in opposite senses). This crate gives the team view:
//!
//! - [`Trajectory`]: a robot's position at every instant (timed pieces, then circling on its
//!   end circle for ever, since a Dubins car cannot stop).
//! - [`closest_approach`] / [`first_conflict`]: the minimum distance of two robots over time, by
//!   a branch and bound with a certified error ([`DISTANCE_TOLERANCE`]).
//! - [`separate`]: prioritized planning with waiting loops and jogs, the delays a constant-speed
//!   car has.
//!
//! It knows geometry and time only: no radio, no colonies, no files.

/// Closest approach between two robots.
pub mod approach;
/// Prioritized conflict resolution by waiting loops and jogs.
pub mod resolve;
/// A robot's motion in time.
pub mod trajectory;

pub use approach::{Approach, DISTANCE_TOLERANCE, MAX_WINDOWS, closest_approach, first_conflict};
pub use resolve::{
    AfterUpload, Delays, JOG_LEGS, JOG_STEPS, Separated, SeparationError, Timed, pair_horizon,
    separate,
};
pub use trajectory::{TimedPiece, Trajectory};

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
