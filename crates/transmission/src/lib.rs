//! Staircase radio rate and contact time (paper Sect. 2, Eqs. 3-5, Table 1).
//!
//! A robot reading (or writing) a sensor node at distance `d` transfers data at the rate
//! `r(d)`, a staircase that never rises with distance; moving `g` bytes takes the contact time
//! `δ = g / r(d)`. Units are explicit everywhere: **metres, bytes, seconds** (rates in bytes
//! per second; 1 kB = 1000 B).
//!
//! # Catalogue
//!
//! - [`RateModel`]: the staircase of Eqs. (4)-(5), with [`RateModel::new`],
//!   [`RateModel::paper`] (preset) and [`RateModel::with_zones`].
//! - [`RateModel::zone`]: the [`Zone`] of a distance, `None` beyond the last zone (Eq. 4).
//! - [`RateModel::rate`]: `r(d)` in bytes/s, zero beyond the last zone (Eqs. 4-5).
//! - [`RateModel::contact_time`]: `δ = g / r(d)` in seconds (Eq. 3).
//! - [`RateModel::zone_bounds`] and [`RateModel::table`]: the rows of Table 1.
//! - Constants: [`PAPER_BASE_RATE`], [`TABLE_1_BASE_RATE`], [`PAPER_ZONES`],
//!   [`PAPER_NODE_DATA`], [`KILOBYTE`], [`MEGABYTE`].
//! - [`TransmissionError`]: typed errors for every bad input.
//!
//! # Conventions
//!
//! - **Zones** (Eq. 4): zone 1 is `0 <= d <= Rmin`, zone `n >= 2` is
//!   `(n/2) Rmin < d <= ((n+1)/2) Rmin`; intervals are closed on the right and `d = 0` is in
//!   zone 1. Zone `n` has rate `r_n = r1 * 2 / (n + 1)` (Eq. 5).
//! - **Number of zones**: configurable, 7 by default ([`PAPER_ZONES`]). Seven is exactly
//!   enough for the paper: a data collection circle has radius `R <= 2 Rmin` (Assumption 1),
//!   so the largest chord is `2R <= 4 Rmin`, the outer bound of zone 7.
//! - **Base rate default**: [`RateModel::paper`] uses 250 kB/s = 250 000 bytes/s, the value the
//!   paper's text states in Sect. 5 ("the base data transmission rate is r1 = 250 kB/s").
//!   Table 1 lists 25.000 for zone 1 (labelled kB/s). The text is chosen because it is the
//!   explicit parameter statement, and because with 0.5 MB per node it gives contact times of
//!   2-8 s, comparable with one loop of a 4-8 m circle at 4 m/s (6.3-12.6 s), which fits the
//!   paper's remark (Sect. 5) that around several nodes the robot makes no extra round trip;
//!   at 25 kB/s every read would take 20-80 s, i.e. several loops at every node. Table 1 stays reproducible with
//!   `RateModel::new(TABLE_1_BASE_RATE, 4.0)` (the zone bounds do not depend on `r1`, and the
//!   rates scale linearly).
//! - **Beyond the last zone** the rate is zero; [`RateModel::contact_time`] then returns
//!   [`TransmissionError::OutOfRange`] rather than infinity.
//!
//! # Examples
//!
//! ```
//! use datamule_transmission::{RateModel, TABLE_1_BASE_RATE};
//!
//! // Table 1 of the paper: Rmin = 4 m, r1 = 25.
//! let model = RateModel::new(TABLE_1_BASE_RATE, 4.0)?;
//! let zone = model.zone(7.0)?.expect("7 m is in range");
//! assert_eq!(zone.index, 3);
//! assert_eq!((zone.min_distance, zone.max_distance), (6.0, 8.0));
//! assert_eq!(zone.rate, 12.5);
//!
//! // The contact time of Eq. (3): 100 units at 12.5 units/s.
//! assert_eq!(model.contact_time(100.0, 7.0)?, 8.0);
//!
//! // The staircase never rises with distance.
//! let rates: Vec<f64> = model.table().iter().map(|zone| zone.rate).collect();
//! assert!(rates.windows(2).all(|pair| pair[1] <= pair[0]));
//! # Ok::<(), datamule_transmission::TransmissionError>(())
//! ```

#![warn(missing_docs)]
#![forbid(unsafe_code)]

/// Typed errors.
pub mod error;
/// The staircase rate model.
pub mod model;

pub use error::TransmissionError;
pub use model::{
    KILOBYTE, MEGABYTE, PAPER_BASE_RATE, PAPER_NODE_DATA, PAPER_ZONES, RateModel,
    TABLE_1_BASE_RATE, Zone,
};

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
