//! The staircase rate model of Eqs. (4)-(5) and the contact time of Eq. (3).

use serde::{Deserialize, Serialize};

use crate::TransmissionError;

/// One kilobyte, in bytes (SI: 1 kB = 1000 B, as the paper's "kB/s" and "MB" are read here).
pub const KILOBYTE: f64 = 1_000.0;

/// One megabyte, in bytes (SI: 1 MB = 10^6 B).
pub const MEGABYTE: f64 = 1_000_000.0;

/// The base rate `r1` stated in the paper's text (Sect. 5): 250 kB/s, in bytes per second.
///
/// This is the default of [`RateModel::paper`]. Table 1 of the paper lists 25.000 for zone 1
/// (labelled kB/s); that table is reproduced with [`TABLE_1_BASE_RATE`] instead. See the crate
/// docs for why the text wins.
pub const PAPER_BASE_RATE: f64 = 250.0 * KILOBYTE;

/// The zone-1 rate printed in the paper's Table 1: `25`, in whatever unit the table uses.
///
/// `RateModel::new(TABLE_1_BASE_RATE, 4.0)` reproduces Table 1 digit for digit.
pub const TABLE_1_BASE_RATE: f64 = 25.0;

/// The number of zones of the paper (Table 1): 7.
///
/// Seven zones cover every chord of a data collection circle: the radius is at most
/// `2 Rmin` (Assumption 1), so the largest robot-node distance on the circle is `4 Rmin`,
/// the outer bound of zone 7.
pub const PAPER_ZONES: u8 = 7;

/// The data each sensor node stores in the paper's simulation (Sect. 5): 0.5 MB, in bytes.
pub const PAPER_NODE_DATA: f64 = 0.5 * MEGABYTE;

/// The staircase data transmission rate `r(d)` of Eqs. (4)-(5).
///
/// Zone 1 is `0 <= d <= Rmin` at rate `r1`; zone `n >= 2` is `(n/2) Rmin < d <= ((n+1)/2) Rmin`
/// at rate `r_n = r1 * 2 / (n + 1)`; beyond the last zone the rate is zero. Intervals are
/// closed on the right, as in Eq. (4), and `d = 0` belongs to zone 1.
///
/// Units: distances in metres, rates in bytes per second, data in bytes, times in seconds.
///
/// Output contract: the rate never rises with distance.
///
/// # Examples
///
/// ```
/// use datamule_transmission::{RateModel, PAPER_BASE_RATE};
///
/// let model = RateModel::paper(4.0)?;
/// assert_eq!(model.base_rate(), PAPER_BASE_RATE);
/// assert_eq!(model.rate(4.0)?, 250_000.0); // zone 1 is closed on the right
/// assert_eq!(model.rate(8.0)?, 125_000.0); // zone 3: r1 * 2 / 4
/// assert_eq!(model.rate(16.5)?, 0.0); // beyond zone 7
/// # Ok::<(), datamule_transmission::TransmissionError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RateModelSpec")]
pub struct RateModel {
    base_rate: f64,
    r_min: f64,
    zones: u8,
}

/// One zone of the staircase: its index, distance interval and rate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Zone {
    /// The zone number, from 1 (the closest) as in Table 1.
    pub index: u8,
    /// The inner bound, metres (exclusive, except zone 1 which starts at 0 inclusive).
    pub min_distance: f64,
    /// The outer bound, metres (inclusive).
    pub max_distance: f64,
    /// The transmission rate in this zone, bytes per second.
    pub rate: f64,
}

impl RateModel {
    /// A model with base rate `base_rate` (bytes/s, the zone-1 rate `r1`) and minimum turning
    /// radius `r_min` (metres), with [`PAPER_ZONES`] zones.
    ///
    /// # Errors
    ///
    /// [`TransmissionError::InvalidBaseRate`] or [`TransmissionError::InvalidMinTurningRadius`]
    /// when a value is not finite and positive.
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_transmission::{RateModel, TransmissionError};
    ///
    /// assert!(RateModel::new(25.0, 4.0).is_ok());
    /// assert!(matches!(RateModel::new(f64::NAN, 4.0), Err(TransmissionError::InvalidBaseRate { .. })));
    /// assert!(matches!(RateModel::new(25.0, -1.0), Err(TransmissionError::InvalidMinTurningRadius { .. })));
    /// ```
    pub fn new(base_rate: f64, r_min: f64) -> Result<Self, TransmissionError> {
        if !(base_rate.is_finite() && base_rate > 0.0) {
            return Err(TransmissionError::InvalidBaseRate { base_rate });
        }
        if !(r_min.is_finite() && r_min > 0.0) {
            return Err(TransmissionError::InvalidMinTurningRadius { r_min });
        }
        Ok(Self {
            base_rate,
            r_min,
            zones: PAPER_ZONES,
        })
    }

    /// The paper's preset: base rate [`PAPER_BASE_RATE`] (250 kB/s, the value the paper's text
    /// states), 7 zones, and the given minimum turning radius (4 m in the paper).
    ///
    /// # Errors
    ///
    /// [`TransmissionError::InvalidMinTurningRadius`] when `r_min` is not finite and positive.
    pub fn paper(r_min: f64) -> Result<Self, TransmissionError> {
        Self::new(PAPER_BASE_RATE, r_min)
    }

    /// The same model with `zones` zones instead of 7 (default [`PAPER_ZONES`]).
    ///
    /// With fewer zones the rate drops to zero sooner; with more, the staircase continues with
    /// `r_n = r1 * 2 / (n + 1)`.
    ///
    /// # Errors
    ///
    /// [`TransmissionError::NoZones`] when `zones == 0`.
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_transmission::RateModel;
    ///
    /// let model = RateModel::new(25.0, 4.0)?.with_zones(3)?;
    /// assert_eq!(model.max_distance(), 8.0);
    /// assert_eq!(model.rate(9.0)?, 0.0);
    /// # Ok::<(), datamule_transmission::TransmissionError>(())
    /// ```
    pub fn with_zones(self, zones: u8) -> Result<Self, TransmissionError> {
        if zones == 0 {
            return Err(TransmissionError::NoZones);
        }
        Ok(Self { zones, ..self })
    }

    /// The base rate `r1`, bytes per second.
    pub fn base_rate(&self) -> f64 {
        self.base_rate
    }

    /// The minimum turning radius `Rmin`, metres.
    pub fn r_min(&self) -> f64 {
        self.r_min
    }

    /// The number of zones (7 by default).
    pub fn zones(&self) -> u8 {
        self.zones
    }

    /// The outer bound of the last zone, metres: `(zones + 1) / 2 * Rmin` (16 m in Table 1).
    /// Beyond it the rate is zero.
    pub fn max_distance(&self) -> f64 {
        self.upper_bound(self.zones)
    }

    /// The zone containing distance `d` (metres), or `None` beyond the last zone.
    ///
    /// # Errors
    ///
    /// [`TransmissionError::InvalidDistance`] when `d` is NaN, infinite or negative.
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_transmission::RateModel;
    ///
    /// let model = RateModel::new(25.0, 4.0)?;
    /// assert_eq!(model.zone(0.0)?.map(|zone| zone.index), Some(1));
    /// assert_eq!(model.zone(6.0)?.map(|zone| zone.index), Some(2)); // right-closed
    /// assert_eq!(model.zone(6.001)?.map(|zone| zone.index), Some(3));
    /// assert_eq!(model.zone(16.001)?, None);
    /// # Ok::<(), datamule_transmission::TransmissionError>(())
    /// ```
    pub fn zone(&self, d: f64) -> Result<Option<Zone>, TransmissionError> {
        let d = check_distance(d)?;
        Ok(self.zone_index(d).map(|index| self.make_zone(index)))
    }

    /// The rate `r(d)` at distance `d` (metres), bytes per second; zero beyond the last zone.
    ///
    /// # Errors
    ///
    /// [`TransmissionError::InvalidDistance`] when `d` is NaN, infinite or negative.
    pub fn rate(&self, d: f64) -> Result<f64, TransmissionError> {
        let d = check_distance(d)?;
        Ok(self
            .zone_index(d)
            .map_or(0.0, |index| self.rate_of_index(index)))
    }

    /// The contact time `δ = g / r(d)` of Eq. (3), seconds, to transfer `g_bytes` at distance
    /// `d` (metres). Zero data takes zero time at any in-range distance.
    ///
    /// # Errors
    ///
    /// [`TransmissionError::InvalidDataAmount`] for a bad `g_bytes`,
    /// [`TransmissionError::InvalidDistance`] for a bad `d`, and
    /// [`TransmissionError::OutOfRange`] when `d` is beyond the last zone (the rate is zero
    /// there, so the transfer would never finish).
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_transmission::{RateModel, TransmissionError, PAPER_NODE_DATA};
    ///
    /// let model = RateModel::paper(4.0)?;
    /// assert_eq!(model.contact_time(PAPER_NODE_DATA, 3.0)?, 2.0); // 0.5 MB at 250 kB/s
    /// assert_eq!(model.contact_time(PAPER_NODE_DATA, 15.0)?, 8.0); // zone 7: r1 / 4
    /// assert_eq!(
    ///     model.contact_time(PAPER_NODE_DATA, 17.0),
    ///     Err(TransmissionError::OutOfRange { distance: 17.0, max: 16.0 })
    /// );
    /// # Ok::<(), TransmissionError>(())
    /// ```
    pub fn contact_time(&self, g_bytes: f64, d: f64) -> Result<f64, TransmissionError> {
        if !(g_bytes.is_finite() && g_bytes >= 0.0) {
            return Err(TransmissionError::InvalidDataAmount { bytes: g_bytes });
        }
        let d = check_distance(d)?;
        let index = self.zone_index(d).ok_or(TransmissionError::OutOfRange {
            distance: d,
            max: self.max_distance(),
        })?;
        Ok(g_bytes / self.rate_of_index(index))
    }

    /// The distance interval `(d_min, d_max)` of zone `index` (1-based), metres.
    ///
    /// Zone 1 is `[0, Rmin]`; zone `n >= 2` is `(n/2 Rmin, (n+1)/2 Rmin]`.
    ///
    /// # Errors
    ///
    /// [`TransmissionError::NoSuchZone`] unless `1 <= index <= zones`.
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_transmission::RateModel;
    ///
    /// let model = RateModel::new(25.0, 4.0)?;
    /// assert_eq!(model.zone_bounds(1)?, (0.0, 4.0));
    /// assert_eq!(model.zone_bounds(7)?, (14.0, 16.0));
    /// assert!(model.zone_bounds(8).is_err());
    /// # Ok::<(), datamule_transmission::TransmissionError>(())
    /// ```
    pub fn zone_bounds(&self, index: u8) -> Result<(f64, f64), TransmissionError> {
        let zone = self.zone_by_index(index)?;
        Ok((zone.min_distance, zone.max_distance))
    }

    /// The zone with the given 1-based index.
    ///
    /// # Errors
    ///
    /// [`TransmissionError::NoSuchZone`] unless `1 <= index <= zones`.
    pub fn zone_by_index(&self, index: u8) -> Result<Zone, TransmissionError> {
        if index == 0 || index > self.zones {
            return Err(TransmissionError::NoSuchZone {
                zone: index,
                zones: self.zones,
            });
        }
        Ok(self.make_zone(index))
    }

    /// All zones, closest first (the rows of Table 1).
    pub fn table(&self) -> Vec<Zone> {
        (1..=self.zones)
            .map(|index| self.make_zone(index))
            .collect()
    }

    /// The outer bound of zone `index`: `(index + 1) * Rmin / 2`. Computed the same way as the
    /// inner bound of the next zone, so neighbouring zones share their bound bit for bit.
    fn upper_bound(&self, index: u8) -> f64 {
        (f64::from(index) + 1.0) * self.r_min / 2.0
    }

    /// The inner bound of zone `index`: 0 for zone 1, else `index * Rmin / 2`.
    fn lower_bound(&self, index: u8) -> f64 {
        if index <= 1 {
            0.0
        } else {
            self.upper_bound(index - 1)
        }
    }

    /// `r_n = r1 * 2 / (n + 1)` (Eq. 5 simplified: `Rmin / ((n+1)/2 Rmin)`).
    fn rate_of_index(&self, index: u8) -> f64 {
        self.base_rate * 2.0 / (f64::from(index) + 1.0)
    }

    fn make_zone(&self, index: u8) -> Zone {
        Zone {
            index,
            min_distance: self.lower_bound(index),
            max_distance: self.upper_bound(index),
            rate: self.rate_of_index(index),
        }
    }

    /// The zone index of a valid distance, decided by comparing against the same bounds
    /// [`Self::zone_bounds`] reports (the arithmetic guess is only a starting point).
    fn zone_index(&self, d: f64) -> Option<u8> {
        if d > self.max_distance() {
            return None;
        }
        let guess = ((2.0 * d / self.r_min).ceil() - 1.0).clamp(1.0, f64::from(self.zones));
        // The clamp keeps the guess in 1..=zones, so the cast is exact.
        let mut index = guess as u8;
        while index < self.zones && d > self.upper_bound(index) {
            index += 1;
        }
        while index > 1 && d <= self.upper_bound(index - 1) {
            index -= 1;
        }
        Some(index)
    }
}

impl Zone {
    /// Whether distance `d` (metres) falls in this zone (right-closed; zone 1 includes 0).
    pub fn contains(&self, d: f64) -> bool {
        let above_inner = if self.index <= 1 {
            d >= self.min_distance
        } else {
            d > self.min_distance
        };
        above_inner && d <= self.max_distance
    }
}

/// The serialized form of a [`RateModel`], validated on deserialization.
#[derive(Deserialize)]
struct RateModelSpec {
    base_rate: f64,
    r_min: f64,
    #[serde(default = "default_zones")]
    zones: u8,
}

fn default_zones() -> u8 {
    PAPER_ZONES
}

impl TryFrom<RateModelSpec> for RateModel {
    type Error = TransmissionError;

    fn try_from(spec: RateModelSpec) -> Result<Self, Self::Error> {
        RateModel::new(spec.base_rate, spec.r_min)?.with_zones(spec.zones)
    }
}

fn check_distance(d: f64) -> Result<f64, TransmissionError> {
    if d.is_finite() && d >= 0.0 {
        Ok(d)
    } else {
        Err(TransmissionError::InvalidDistance { distance: d })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table_1_model() -> RateModel {
        RateModel::new(TABLE_1_BASE_RATE, 4.0).expect("valid model")
    }

    #[test]
    fn zone_one_includes_zero_and_rmin() {
        let model = table_1_model();
        assert_eq!(model.zone_index(0.0), Some(1));
        assert_eq!(model.zone_index(4.0), Some(1));
        assert_eq!(model.zone_index(4.0_f64.next_up()), Some(2));
    }

    #[test]
    fn every_bound_belongs_to_the_zone_below_it() {
        let model = table_1_model();
        for index in 1..=model.zones() {
            let upper = model.upper_bound(index);
            assert_eq!(model.zone_index(upper), Some(index), "bound {upper}");
            let next = upper.next_up();
            let expected = if index == model.zones() {
                None
            } else {
                Some(index + 1)
            };
            assert_eq!(model.zone_index(next), expected, "just above {upper}");
        }
    }

    #[test]
    fn negative_zero_is_zone_one() {
        assert_eq!(
            table_1_model().zone(-0.0).map(|zone| zone.map(|z| z.index)),
            Ok(Some(1))
        );
    }

    #[test]
    fn many_zones_do_not_overflow() {
        let model = table_1_model().with_zones(u8::MAX).expect("valid zones");
        assert_eq!(model.max_distance(), 256.0 * 4.0 / 2.0);
        assert_eq!(model.zone_index(model.max_distance()), Some(u8::MAX));
        assert_eq!(model.zone_index(model.max_distance().next_up()), None);
    }
}
