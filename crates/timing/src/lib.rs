//! Moving sensor nodes on their data collection circles: phase, distance and time on circle
//! (paper Sect. 2, Assumption 1, and the "constant distance" remark after Eq. 5).
//!
//! Each node moves on its data collection circle at the robots' speed `v`, in the circle's
//! rotation. A robot that joins the circle also drives at `v` in that rotation, so the phase
//! difference to the node, hence the distance (the chord `2R |sin(Δ/2)|`) and the transmission
//! rate, stay constant while it is on the circle. Units: metres, seconds, radians (polar angles
//! around the circle's centre, counter-clockwise from +x, whatever the rotation).
//!
//! # Catalogue
//!
//! - [`NodeMotion`]: a node on its circle (Assumption 1); [`NodeMotion::angle_at`] and
//!   [`NodeMotion::position_at`] give where it is at time `t`.
//! - [`NodeMotion::phase_distance`]: the constant robot-node distance of a robot joining at a
//!   given angle and time.
//! - [`NodeMotion::visit`]: a sensor node visit: download, extra loops if needed, departure
//!   at a given angle ([`Visit`]).
//! - [`NodeMotion::start`]: the start circle (no download; from the start angle at `t = 0`).
//! - [`NodeMotion::finish`]: the end circle (upload; the path ends when the upload completes).
//! - [`Visit::arc`]: the on-circle [`datamule_geometry::Arc`] the robot drives;
//!   [`Visit::robot_position_at`] where it is during the stay.
//! - [`StayTolerance`], [`NodeMotion::worst_phase_distance`]: stays that survive a late or
//!   early arrival and a speed error (issue 29).
//! - [`LOOP_TOLERANCE`], [`ANGLE_TOLERANCE`]: the named tolerances against spurious loops.
//! - [`TimingError`]: typed errors for every bad input.
//!
//! This crate does not depend on the rate model: the caller turns the distance into a transfer
//! time (with `datamule-transmission`, say) and passes it in.
//!
//! # Examples
//!
//! Composing with the rate model of `datamule-transmission`:
//!
//! ```
//! use datamule_geometry::{DirectedCircle, Rotation};
//! use datamule_timing::NodeMotion;
//! use datamule_transmission::{PAPER_NODE_DATA, RateModel};
//! use glam::DVec2;
//! use std::f64::consts::PI;
//!
//! let r_min = 4.0; // v = 4 m/s, u_M = 1 rad/s (Sect. 5)
//! let rates = RateModel::paper(r_min)?; // 250 kB/s base rate
//! let circle = DirectedCircle::new(DVec2::new(50.0, 20.0), 4.0, Rotation::CounterClockwise)?;
//! let node = NodeMotion::new(circle, 0.0, 4.0)?; // one radian per second
//! node.check_assumption_1(r_min)?;
//!
//! // The robot joins half a turn ahead of the node at t = 0: the distance is the diameter.
//! let distance = node.phase_distance(PI, 0.0)?;
//! assert!((distance - 8.0).abs() < 1e-12);
//! let zone = rates.zone(distance)?.expect("on-circle distances are in range");
//! assert_eq!(zone.index, 3); // (6, 8] m
//!
//! // 0.5 MB at r1 / 2 = 125 kB/s takes 4 s; leaving a quarter turn later (π/2 s) is too
//! // soon, so the robot makes one extra loop.
//! let download_time = rates.contact_time(PAPER_NODE_DATA, distance)?;
//! assert_eq!(download_time, 4.0);
//! let visit = node.visit(PI, 0.0, download_time, 1.5 * PI)?;
//! assert_eq!(visit.loops, 1);
//! assert!((visit.dwell - 2.5 * PI).abs() < 1e-12);
//! assert!(visit.dwell >= download_time);
//! assert!((visit.arc().end_pose().position - circle.point_at(1.5 * PI)).length() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]
#![forbid(unsafe_code)]

/// Typed errors.
pub mod error;
/// A node moving on its data collection circle.
pub mod motion;
/// Stays that survive timing error.
pub mod tolerance;
/// A robot's stay on a circle.
pub mod visit;

pub use error::TimingError;
pub use motion::NodeMotion;
pub use tolerance::StayTolerance;
pub use visit::{ANGLE_TOLERANCE, LOOP_TOLERANCE, Visit, VisitKind};

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
