//! The route timer's fast path through one stay: the same departure time as
//! [`crate::walk`]'s stay functions, bit for bit, without their `fmod` and `sin`.
//!
//! A stay's zone depends only on the chord `d = 2R |sin(Δ/2)|` of the phase gap `Δ`, and `d`
//! grows with `|Δ|` on `[0, π]`, so `d ≤ u` (a zone's outer bound) is `|Δ| ≤ 2 asin(u / 2R)`:
//! a [`PhaseZones`] table holds those angle thresholds per circle. The phase gap is reduced by
//! a rounding division instead of `fmod` (a few ulps off); whenever it falls within a guard
//! band of a threshold, or anything is unusual (a non-finite number, a huge angle, a loop count
//! out of range), the exact stay functions decide instead. The download time depends on the
//! zone alone (`bytes / rate`), so the fast path's times equal the exact path's bit for bit.

use std::f64::consts::TAU;

use datamule_timing::{ANGLE_TOLERANCE, LOOP_TOLERANCE, NodeMotion, StayTolerance};
use datamule_transmission::RateModel;

use crate::walk::{StayError, contact, end_stay, sensor_stay};

/// Phase gaps within this many radians of a zone threshold go to the exact path (the reduced
/// gap is off by at most `|Δ| · 1e-15`, the exact chord by a few ulps: far below this).
const PHASE_GUARD: f64 = 1e-9;

/// Where the chord is this flat (`cos(θ/2)` below it, `θ` within about 2e-3 of π), a tiny
/// chord error is a large phase error: such a threshold gets [`FLAT_GUARD`] instead.
const FLAT_SLOPE: f64 = 1e-3;

/// The guard band around a threshold in the flat part of the chord, radians.
const FLAT_GUARD: f64 = 1e-2;

/// Unreduced phase gaps beyond this many radians go to the exact path.
const MAX_FAST_GAP: f64 = 1e5;

/// One zone of a circle: the largest phase gap (radians) still in it, the guard band around
/// that threshold, and the zone's index and rate.
#[derive(Debug, Clone, Copy)]
struct PhaseZone {
    threshold: f64,
    guard: f64,
    index: u8,
    rate: f64,
}

/// The transmission zones of one circle as phase-gap thresholds, with the node's motion
/// constants (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct PhaseZones {
    motion: NodeMotion,
    sign: f64,
    angular_speed: f64,
    period: f64,
    zones: Vec<PhaseZone>,
}

impl PhaseZones {
    /// The table of `motion`'s circle under `rates`.
    pub fn new(rates: &RateModel, motion: &NodeMotion) -> Self {
        let radius = motion.circle().radius;
        let diameter = 2.0 * radius;
        let zones = rates
            .table()
            .into_iter()
            .map(|zone| {
                // Every chord is at most the diameter, so a zone reaching past it takes all.
                let (threshold, guard) = if zone.max_distance >= diameter {
                    (f64::INFINITY, 0.0)
                } else {
                    let threshold = 2.0 * (zone.max_distance / diameter).asin();
                    let flat = (0.5 * threshold).cos() < FLAT_SLOPE;
                    (threshold, if flat { FLAT_GUARD } else { PHASE_GUARD })
                };
                PhaseZone {
                    threshold,
                    guard,
                    index: zone.index,
                    rate: zone.rate,
                }
            })
            .collect();
        Self {
            motion: *motion,
            sign: motion.circle().rotation.sign(),
            angular_speed: motion.angular_speed(),
            period: motion.period(),
            zones,
        }
    }

    /// The zone (`Some(None)` out of range) of a robot joining at `arrival_angle` at
    /// `arrival_time`, or `None` when the fast path cannot decide it safely.
    fn zone(&self, arrival_angle: f64, arrival_time: f64) -> Option<Option<&PhaseZone>> {
        // As `NodeMotion::phase`: the robot's angle minus the node's unwrapped angle.
        let node = self.motion.initial_angle() + self.sign * self.angular_speed * arrival_time;
        let gap = arrival_angle - node;
        if gap.is_nan() || gap.abs() > MAX_FAST_GAP {
            return None;
        }
        let reduced = (gap - (gap / TAU).round() * TAU).abs();
        for zone in &self.zones {
            if reduced < zone.threshold - zone.guard {
                return Some(Some(zone));
            }
            if reduced <= zone.threshold + zone.guard {
                return None;
            }
        }
        Some(None)
    }

    /// [`contact`]'s zone, rate and transfer time, bit for bit.
    pub fn contact(
        &self,
        rates: &RateModel,
        bytes: f64,
        arrival_angle: f64,
        arrival_time: f64,
    ) -> Result<(Option<u8>, f64, f64), StayError> {
        if bytes.is_finite() && bytes > 0.0 && arrival_angle.is_finite() {
            // Out of range (`Some(None)`) is an error only the exact path spells.
            if let Some(Some(zone)) = self.zone(arrival_angle, arrival_time) {
                return Ok((Some(zone.index), zone.rate, bytes / zone.rate));
            }
        }
        contact(rates, &self.motion, bytes, arrival_angle, arrival_time)
    }

    /// [`sensor_stay`]'s departure time with no waiting loops, bit for bit (`Err` exactly
    /// when it fails).
    pub fn sensor_departure(
        &self,
        rates: &RateModel,
        tolerance: StayTolerance,
        bytes: f64,
        arrival_angle: f64,
        arrival_time: f64,
        depart_angle: f64,
    ) -> Result<f64, StayError> {
        let exact = || {
            sensor_stay(
                rates,
                tolerance,
                &self.motion,
                bytes,
                arrival_angle,
                arrival_time,
                depart_angle,
                0,
            )
            .map(|stay| stay.visit.departure_time)
        };
        if !(tolerance.is_exact() && arrival_time.is_finite() && depart_angle.is_finite()) {
            return exact();
        }
        let Ok((_, _, download_time)) = self.contact(rates, bytes, arrival_angle, arrival_time)
        else {
            return exact();
        };
        // `NodeMotion::visit_waiting` and its `stay`, step by step.
        let mut direct =
            datamule_geometry::normalize_angle(self.sign * (depart_angle - arrival_angle));
        if direct > TAU - ANGLE_TOLERANCE {
            direct = 0.0;
        }
        let direct_time = direct / self.angular_speed;
        let shortfall_in_periods = (download_time - direct_time) / self.period;
        // `+ 0.0` as the exact path adds its (zero) waiting loops: it turns a -0 into +0.
        let loops = (shortfall_in_periods - LOOP_TOLERANCE).ceil().max(0.0) + 0.0;
        if !(download_time >= 0.0 && loops <= f64::from(u32::MAX)) {
            return exact();
        }
        let magnitude = direct + loops * TAU;
        let departure_time = arrival_time + magnitude / self.angular_speed;
        if !departure_time.is_finite() {
            return exact();
        }
        Ok(departure_time)
    }

    /// [`end_stay`]'s departure time (`t_full`), bit for bit (`Err` exactly when it fails).
    pub fn end_departure(
        &self,
        rates: &RateModel,
        tolerance: StayTolerance,
        bytes: f64,
        arrival_angle: f64,
        arrival_time: f64,
    ) -> Result<f64, StayError> {
        let exact = || {
            end_stay(
                rates,
                tolerance,
                &self.motion,
                bytes,
                arrival_angle,
                arrival_time,
            )
            .map(|stay| stay.visit.departure_time)
        };
        if !(tolerance.is_exact() && arrival_time.is_finite()) {
            return exact();
        }
        let Ok((_, _, upload_time)) = self.contact(rates, bytes, arrival_angle, arrival_time)
        else {
            return exact();
        };
        // `NodeMotion::finish` and its `stay`, step by step.
        let loops = (upload_time / self.period + LOOP_TOLERANCE).floor();
        let magnitude = upload_time * self.angular_speed;
        let swept = arrival_time + magnitude / self.angular_speed;
        if !(upload_time >= 0.0 && loops <= f64::from(u32::MAX) && swept.is_finite()) {
            return exact();
        }
        Ok(arrival_time + upload_time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use datamule_geometry::{DirectedCircle, Rotation};
    use datamule_transmission::PAPER_NODE_DATA;
    use glam::DVec2;
    use proptest::prelude::*;

    fn motion(radius: f64, clockwise: bool, initial: f64) -> NodeMotion {
        let rotation = if clockwise {
            Rotation::Clockwise
        } else {
            Rotation::CounterClockwise
        };
        let circle = DirectedCircle::new(DVec2::new(3.0, -2.0), radius, rotation).expect("valid");
        NodeMotion::new(circle, initial, 4.0).expect("valid")
    }

    fn bits(result: Result<f64, StayError>) -> Option<u64> {
        result.ok().map(f64::to_bits)
    }

    #[test]
    fn thresholds_sit_on_the_zone_bounds() {
        let rates = RateModel::paper(4.0).expect("valid");
        let table = PhaseZones::new(&rates, &motion(6.0, false, 0.0));
        // Zone 1 ends at d = 4 m: |Δ| = 2 asin(1/3). Zone 5 (up to 12 m, the diameter) and
        // beyond take every gap.
        assert!((table.zones[0].threshold - 2.0 * (1.0f64 / 3.0).asin()).abs() < 1e-15);
        assert!(table.zones[3].threshold < std::f64::consts::PI);
        assert_eq!(table.zones[4].threshold, f64::INFINITY);
        // Just inside and just outside the first threshold.
        let theta = table.zones[0].threshold;
        let zone = |gap: f64| table.zone(gap, 0.0).map(|z| z.map(|z| z.index));
        assert_eq!(zone(theta - 1e-6), Some(Some(1)));
        assert_eq!(zone(-(theta + 1e-6)), Some(Some(2)));
        assert_eq!(zone(theta), None, "on the threshold the exact path decides");
    }

    #[test]
    fn gaps_at_the_thresholds_give_the_exact_departures() {
        let rates = RateModel::paper(4.0).expect("valid");
        for (radius, clockwise) in [(4.0, false), (5.5, true), (7.99, false), (8.0, true)] {
            let motion = motion(radius, clockwise, 1.0);
            let table = PhaseZones::new(&rates, &motion);
            for zone in table.zones.iter().filter(|zone| zone.threshold.is_finite()) {
                for offset in [-1e-8, -1e-10, 0.0, 1e-10, 1e-8, 0.02] {
                    for (time, side) in [(0.0, 1.0), (123.25, -1.0), (1999.0, 1.0)] {
                        let node = motion.angle_at(time).expect("finite");
                        let angle = node + side * (zone.threshold + offset);
                        let fast = table.sensor_departure(
                            &rates,
                            StayTolerance::EXACT,
                            PAPER_NODE_DATA,
                            angle,
                            time,
                            2.0,
                        );
                        let exact = sensor_stay(
                            &rates,
                            StayTolerance::EXACT,
                            &motion,
                            PAPER_NODE_DATA,
                            angle,
                            time,
                            2.0,
                            0,
                        )
                        .map(|stay| stay.visit.departure_time);
                        assert_eq!(
                            bits(fast),
                            bits(exact),
                            "R {radius}, zone {}, {offset:e}",
                            zone.index
                        );
                    }
                }
            }
        }
    }

    proptest! {
        #[test]
        fn fast_departures_equal_the_stay_functions(
            radius in 4.0f64..8.0,
            clockwise: bool,
            initial in 0.0f64..TAU,
            arrival_angle in 0.0f64..TAU,
            depart_angle in 0.0f64..TAU,
            arrival_time in 0.0f64..2000.0,
            scale in prop::sample::select(vec![0.01, 1.0, 10.0]),
        ) {
            let rates = RateModel::paper(4.0).expect("valid");
            let motion = motion(radius, clockwise, initial);
            let table = PhaseZones::new(&rates, &motion);
            let bytes = PAPER_NODE_DATA * scale;
            let fast = table.sensor_departure(&rates, StayTolerance::EXACT, bytes, arrival_angle, arrival_time, depart_angle);
            let exact = sensor_stay(&rates, StayTolerance::EXACT, &motion, bytes, arrival_angle, arrival_time, depart_angle, 0)
                .map(|stay| stay.visit.departure_time);
            prop_assert_eq!(bits(fast), bits(exact));
            let fast = table.end_departure(&rates, StayTolerance::EXACT, 4.0 * bytes, arrival_angle, arrival_time);
            let exact = end_stay(&rates, StayTolerance::EXACT, &motion, 4.0 * bytes, arrival_angle, arrival_time)
                .map(|stay| stay.visit.departure_time);
            prop_assert_eq!(bits(fast), bits(exact));
            let fast = table.contact(&rates, bytes, arrival_angle, arrival_time).ok();
            let exact = contact(&rates, &motion, bytes, arrival_angle, arrival_time).ok();
            prop_assert_eq!(
                fast.map(|(zone, rate, time)| (zone, rate.to_bits(), time.to_bits())),
                exact.map(|(zone, rate, time)| (zone, rate.to_bits(), time.to_bits()))
            );
        }
    }
}
