//! Geometry for datamule: directed circles, common tangents, safety hulls and path primitives.
//!
//! Entry points:
//! - [`DirectedCircle`]: a data collection circle with its rotation; poses on it (paper §2,
//!   Assumption 1).
//! - [`tangent_directed`]: the direction-correct common tangent of two directed circles (Algorithm
//!   3, step 1); [`common_tangents`] for the four undirected ones.
//! - [`Line`], [`Arc`], [`Segment`], [`Path`]: what a Dubins car drives, with exact length, pose at
//!   arc length, curvature, and the joint gaps that measure smoothness (Definition 1, condition 1;
//!   Definition 3).
//! - [`jogged_line`]: a line made a chosen amount longer by an S-jog of three arcs (a delay for a
//!   car that cannot slow down; not in the paper).
//! - [`safety_hull`], [`safety_hulls`] → [`SafetyHull`]: the safety convex hull of obstacles
//!   (§2.2, Definition 2), corner circles of radius `Rmin` round the obstacle grown by `d_safe`;
//!   overlapping hulls merged. Queries: [`SafetyHull::signed_distance`], [`SafetyHull::enters`]
//!   (Definition 1 condition 2, within [`TOUCH_TOLERANCE`]), [`SafetyHull::penetration`],
//!   [`SafetyHull::clearance_to_obstacle`], [`SafetyHull::aabb`]. [`convex_hull_ccw`]: the convex
//!   hull of an obstacle's vertices, as the safety hull builds it (the CLI draws it).
//! - [`HullIndex`]: the hulls with a bounding-volume hierarchy (parry2d's `Bvh`) over their
//!   boxes, built once: the hulls a piece enters and each hull's neighbours, exactly as a linear
//!   scan gives them.
//! - [`tangent_circle_hull`], [`tangent_hull_circle`], [`tangent_hull_hull`] and
//!   [`SafetyHull::wrap`]: arrival and departure tangents round blocking obstacles and the arcs
//!   along them (Algorithm 4).
//! - `generators` (feature `generators`): proptest strategies for circles, obstacles, lines and
//!   arcs.
//!
//! ```
//! use datamule_geometry::{tangent_directed, DirectedCircle, Path, Rotation, Segment};
//! use glam::DVec2;
//! let a = DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::CounterClockwise)?;
//! let b = DirectedCircle::new(DVec2::new(20.0, 5.0), 6.0, Rotation::Clockwise)?;
//! let tangent = tangent_directed(&a, &b)?;
//! // Drive a quarter turn on `a`, leave on the tangent, then a quarter turn on `b`.
//! let before = a.arc(tangent.depart_angle - a.rotation.sign() * 1.0, 1.0);
//! let after = b.arc(tangent.arrive_angle, 1.0);
//! let path = Path::new(vec![Segment::Arc(before), Segment::Line(tangent.line), Segment::Arc(after)]);
//! assert!(path.max_position_gap() < 1e-9);
//! assert!(path.max_heading_gap() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Going round an obstacle that blocks the tangent (Algorithm 4): arrive on the hull, wrap its
//! boundary, leave it.
//!
//! ```
//! use datamule_geometry::{
//!     safety_hull, tangent_circle_hull, tangent_directed, tangent_hull_circle, DirectedCircle,
//!     Path, Rotation, Segment,
//! };
//! use glam::DVec2;
//! let a = DirectedCircle::new(DVec2::new(-30.0, 0.0), 4.0, Rotation::CounterClockwise)?;
//! let b = DirectedCircle::new(DVec2::new(30.0, 0.0), 4.0, Rotation::CounterClockwise)?;
//! let obstacle = [DVec2::new(-3.0, -8.0), DVec2::new(3.0, -8.0), DVec2::new(0.0, 2.0)];
//! let hull = safety_hull(&obstacle, 2.0, 4.0)?;
//! // The direct tangent runs along y = -4, through the obstacle's hull.
//! assert!(hull.enters(&Segment::Line(tangent_directed(&a, &b)?.line)));
//! // Go round below, counter-clockwise.
//! let arrive = tangent_circle_hull(&a, &hull, Rotation::CounterClockwise)?;
//! let depart = tangent_hull_circle(&hull, Rotation::CounterClockwise, &b)?;
//! let mut pieces = vec![Segment::Line(arrive.tangent.line)];
//! pieces.extend(hull.wrap(
//!     Rotation::CounterClockwise,
//!     arrive.corner,
//!     arrive.tangent.arrive_angle,
//!     depart.corner,
//!     depart.tangent.depart_angle,
//! )?);
//! pieces.push(Segment::Line(depart.tangent.line));
//! assert!(pieces.iter().all(|piece| !hull.enters(piece)));
//! let path = Path::new(pieces);
//! assert!(path.max_position_gap() < 1e-9 && path.max_heading_gap() < 1e-9);
//! assert!(path.max_curvature() <= 1.0 / 4.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

// Lets `generators` name this crate the same way from inside it and from the integration tests.
#[cfg(feature = "generators")]
extern crate self as datamule_geometry;

mod angle;
mod circle;
mod error;
#[cfg(feature = "generators")]
pub mod generators;
mod hull;
mod jog;
mod pairs;
mod path;
mod rect;
mod tangents;

pub use angle::{angle_difference, heading_of, normalize_angle};
pub use circle::{DirectedCircle, Pose, Rotation};
pub use error::{GeometryError, HullTangentError, TangentError};
pub use hull::{
    HullHullTangent, HullIndex, HullTangent, MAX_INDEXED_COORDINATE, MAX_MITRE_TURN,
    POINT_MERGE_TOLERANCE, SafetyHull, TOUCH_TOLERANCE, WRAP_ANGLE_TOLERANCE, convex_hull_ccw,
    safety_hull, safety_hulls, tangent_circle_hull, tangent_hull_circle, tangent_hull_hull,
};
pub use jog::{
    JOG_SLIVER, MAX_JOG_TURN, jog_extra, jog_footprint, jog_turn, jogged_line, jogged_line_turning,
};
pub use pairs::meeting_pairs;
pub use path::{Arc, Line, Path, Segment};
pub use rect::Rect;
pub use tangents::{
    CONCENTRIC_TOLERANCE, Tangent, common_tangents, inner_tangents_circle_circle,
    outer_tangents_circle_circle, tangent_directed,
};

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
