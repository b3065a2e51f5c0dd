//! Typed errors of the rate model.

use thiserror::Error;

/// Everything that can go wrong when building or querying a [`crate::RateModel`].
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum TransmissionError {
    /// The base rate `r1` is not a finite positive number of bytes per second: pass e.g.
    /// [`crate::PAPER_BASE_RATE`].
    #[error("base rate must be finite and positive (bytes/s), got {base_rate}")]
    InvalidBaseRate {
        /// The rejected base rate, bytes per second.
        base_rate: f64,
    },
    /// The minimum turning radius is not a finite positive number of metres: use `v / u_M`
    /// (Eq. 2), 4 m in the paper.
    #[error("minimum turning radius must be finite and positive (m), got {r_min}")]
    InvalidMinTurningRadius {
        /// The rejected radius, metres.
        r_min: f64,
    },
    /// The staircase needs at least one zone: use [`crate::PAPER_ZONES`] (7).
    #[error("the staircase needs at least one zone, got 0")]
    NoZones,
    /// A distance is NaN, infinite or negative: pass a finite distance in metres, `>= 0`.
    #[error("distance must be finite and non-negative (m), got {distance}")]
    InvalidDistance {
        /// The rejected distance, metres.
        distance: f64,
    },
    /// An amount of data is NaN, infinite or negative: pass a finite byte count, `>= 0`.
    #[error("data amount must be finite and non-negative (bytes), got {bytes}")]
    InvalidDataAmount {
        /// The rejected amount, bytes.
        bytes: f64,
    },
    /// The distance lies beyond the last zone, where the rate is zero and no transfer ever
    /// completes: bring the robot closer (at most `max` metres).
    #[error("distance {distance} m is beyond the last zone (max {max} m): no transfer")]
    OutOfRange {
        /// The requested distance, metres.
        distance: f64,
        /// The outer bound of the last zone, metres.
        max: f64,
    },
    /// A zone index outside `1..=zones`: zones are numbered from 1 as in Table 1.
    #[error("zone {zone} does not exist (zones are 1..={zones})")]
    NoSuchZone {
        /// The requested zone index.
        zone: u8,
        /// The number of zones of the model.
        zones: u8,
    },
}
