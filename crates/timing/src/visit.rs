//! A robot's stay on a data collection circle: arrival, transfer, loops and departure.

use std::f64::consts::TAU;

use datamule_geometry::{Arc, DirectedCircle, normalize_angle};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::motion::{check_duration, check_finite, chord};
use crate::{NodeMotion, TimingError};

/// A stay on the circle may fall short of the transfer time by at most this fraction of one
/// loop period and still count as long enough.
///
/// Without it, a transfer time that equals the travel time from arrival to departure (up to
/// rounding) would add a spurious full loop. `1e-9` of a period is about 10 nm of travel on an
/// 8 m circle.
pub const LOOP_TOLERANCE: f64 = 1e-9;

/// A travel angle within this many radians of a full turn counts as zero: a departure point
/// that coincides with the arrival point up to rounding is reached at once, not after one loop.
pub const ANGLE_TOLERANCE: f64 = 1e-9;

/// What the robot does on the circle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VisitKind {
    /// The start circle: from the start angle (at time 0) to the departure angle, reading the
    /// start node's data if it holds any.
    Start,
    /// A sensor node: download, then leave at the departure angle (extra loops if needed).
    Sensor,
    /// The end circle: upload everything; the path ends when the upload completes.
    End,
}

/// The robot's stay on one data collection circle.
///
/// Angles are polar angles around the circle's centre in `[0, 2π)`; times in seconds;
/// distances in metres. On the circle the robot moves at the node's speed in the circle's
/// rotation, so `distance` is constant during the whole stay.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Visit {
    /// Which kind of circle this is.
    pub kind: VisitKind,
    /// The circle driven.
    pub circle: DirectedCircle,
    /// The speed on the circle, m/s.
    pub speed: f64,
    /// When the robot joins the circle, seconds.
    pub arrival_time: f64,
    /// Where it joins, polar angle in `[0, 2π)`.
    pub arrival_angle: f64,
    /// The signed phase difference, robot minus node, in `(-π, π]`.
    pub phase: f64,
    /// The constant robot-node distance, metres (the chord of `phase`).
    pub distance: f64,
    /// The transfer time needed: download at a sensor or start node (zero at a start node
    /// without data), upload at the end node. Seconds.
    pub download_time: f64,
    /// Extra full loops: at a sensor node, loops added beyond the direct travel from arrival to
    /// departure so that the stay covers the download; at the end node, the full loops
    /// completed during the upload; at the start node, the loops added for its download and
    /// the waiting loops before leaving.
    pub loops: u32,
    /// When the robot leaves the circle (or, at the end node, when the path ends), seconds.
    pub departure_time: f64,
    /// Where it leaves (or where the path ends), polar angle in `[0, 2π)`.
    pub departure_angle: f64,
    /// Time on the circle, `departure_time - arrival_time`, seconds.
    pub dwell: f64,
    /// Total signed angle travelled on the circle, loops included (positive counter-clockwise).
    pub sweep: f64,
}

impl Visit {
    /// The arc the robot drives on the circle: from the arrival angle, `sweep` radians
    /// (possibly more than one turn).
    pub fn arc(&self) -> Arc {
        Arc {
            center: self.circle.center,
            radius: self.circle.radius,
            start_angle: self.arrival_angle,
            sweep: self.sweep,
        }
    }

    /// The length driven on the circle, metres.
    pub fn length(&self) -> f64 {
        self.circle.radius * self.sweep.abs()
    }

    /// The robot's polar angle (in `[0, 2π)`) at time `t` during the stay.
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] for a non-finite `t`, [`TimingError::OutsideVisit`] when `t`
    /// is before arrival or after departure.
    pub fn robot_angle_at(&self, t: f64) -> Result<f64, TimingError> {
        check_finite("time", t)?;
        if t < self.arrival_time || t > self.departure_time {
            return Err(TimingError::OutsideVisit {
                time: t,
                arrival_time: self.arrival_time,
                departure_time: self.departure_time,
            });
        }
        let angular_speed = self.speed / self.circle.radius;
        let travelled = self.circle.rotation.sign() * angular_speed * (t - self.arrival_time);
        Ok(normalize_angle(self.arrival_angle + travelled))
    }

    /// The robot's position at time `t` during the stay.
    ///
    /// # Errors
    ///
    /// As [`Visit::robot_angle_at`].
    pub fn robot_position_at(&self, t: f64) -> Result<DVec2, TimingError> {
        Ok(self.circle.point_at(self.robot_angle_at(t)?))
    }
}

impl NodeMotion {
    /// A robot visiting this sensor node: it joins the circle at `arrival_angle` at
    /// `arrival_time`, drives in the circle's rotation at the node's speed, downloads for
    /// `download_time` seconds, and leaves at `departure_angle`.
    ///
    /// The caller computes `download_time` from [`NodeMotion::phase_distance`] with its rate
    /// model (see the crate docs for an example with `datamule-transmission`).
    ///
    /// # Algorithm
    ///
    /// 1. The distance is the chord of the phase difference at arrival (constant afterwards).
    /// 2. The direct travel angle from arrival to departure in the circle's rotation is
    ///    `circle.sweep_to(a, b)` in `[0, 2π)`; within [`ANGLE_TOLERANCE`] of a full turn it
    ///    counts as zero.
    /// 3. Add the fewest full loops so that the stay is at least `download_time`, allowing a
    ///    shortfall of [`LOOP_TOLERANCE`] periods (no spurious loop on exact ties).
    ///
    /// # Returns
    ///
    /// A [`Visit`] with `dwell >= download_time - LOOP_TOLERANCE * period` and
    /// `dwell - download_time < period`; the departure point is `circle.point_at(b)`.
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] for a non-finite angle or time,
    /// [`TimingError::InvalidDuration`] for a bad `download_time`,
    /// [`TimingError::TooManyLoops`] when the loop count does not fit a `u32`.
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_geometry::{DirectedCircle, Rotation};
    /// use datamule_timing::NodeMotion;
    /// use glam::DVec2;
    /// use std::f64::consts::PI;
    ///
    /// // One radian per second, one loop every 2π s.
    /// let circle = DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::CounterClockwise)?;
    /// let node = NodeMotion::new(circle, 0.0, 4.0)?;
    /// // A quarter turn takes π/2 s: enough for a 1 s download, not for a 2 s one.
    /// let quick = node.visit(0.0, 0.0, 1.0, PI / 2.0)?;
    /// assert_eq!((quick.loops, quick.dwell), (0, PI / 2.0));
    /// let slow = node.visit(0.0, 0.0, 2.0, PI / 2.0)?;
    /// assert_eq!(slow.loops, 1);
    /// assert!((slow.dwell - 2.5 * PI).abs() < 1e-12);
    /// # Ok::<(), datamule_timing::TimingError>(())
    /// ```
    pub fn visit(
        &self,
        arrival_angle: f64,
        arrival_time: f64,
        download_time: f64,
        departure_angle: f64,
    ) -> Result<Visit, TimingError> {
        self.visit_waiting(
            arrival_angle,
            arrival_time,
            download_time,
            departure_angle,
            0,
        )
    }

    /// [`NodeMotion::visit`] with `waiting_loops` more whole loops after the download: the
    /// robot leaves one period later per loop, at the same angle (a constant-speed car's only
    /// way to wait; it shifts the phase at every later node).
    ///
    /// # Errors
    ///
    /// As [`NodeMotion::visit`].
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_geometry::{DirectedCircle, Rotation};
    /// use datamule_timing::NodeMotion;
    /// use glam::DVec2;
    /// use std::f64::consts::PI;
    ///
    /// let node = NodeMotion::new(DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::CounterClockwise)?, 0.0, 4.0)?;
    /// let direct = node.visit(0.0, 0.0, 1.0, PI / 2.0)?;
    /// let waiting = node.visit_waiting(0.0, 0.0, 1.0, PI / 2.0, 2)?;
    /// assert_eq!(waiting.loops, direct.loops + 2);
    /// assert!((waiting.departure_time - direct.departure_time - 2.0 * node.period()).abs() < 1e-12);
    /// assert_eq!(waiting.departure_angle, direct.departure_angle);
    /// # Ok::<(), datamule_timing::TimingError>(())
    /// ```
    pub fn visit_waiting(
        &self,
        arrival_angle: f64,
        arrival_time: f64,
        download_time: f64,
        departure_angle: f64,
        waiting_loops: u32,
    ) -> Result<Visit, TimingError> {
        check_finite("arrival angle", arrival_angle)?;
        check_finite("arrival time", arrival_time)?;
        check_duration("download time", download_time)?;
        check_finite("departure angle", departure_angle)?;
        let mut direct = self.circle().sweep_to(arrival_angle, departure_angle);
        if direct > TAU - ANGLE_TOLERANCE {
            direct = 0.0;
        }
        let direct_time = direct / self.angular_speed();
        let shortfall_in_periods = (download_time - direct_time) / self.period();
        let loops =
            (shortfall_in_periods - LOOP_TOLERANCE).ceil().max(0.0) + f64::from(waiting_loops);
        if loops > f64::from(u32::MAX) {
            return Err(TimingError::TooManyLoops { loops });
        }
        let magnitude = direct + loops * TAU;
        let mut visit = self.stay(
            VisitKind::Sensor,
            arrival_angle,
            arrival_time,
            download_time,
            magnitude,
        )?;
        // The loop count was range-checked above, so the cast is exact.
        visit.loops = loops as u32;
        visit.departure_angle = normalize_angle(departure_angle);
        Ok(visit)
    }

    /// The start circle: the robot is at `start_angle` at time 0 with nothing to download and
    /// drives in the circle's rotation to `departure_angle` (no loops; zero time when the two
    /// coincide).
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] for a non-finite angle.
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_geometry::{DirectedCircle, Rotation};
    /// use datamule_timing::{NodeMotion, VisitKind};
    /// use glam::DVec2;
    /// use std::f64::consts::PI;
    ///
    /// let circle = DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::Clockwise)?;
    /// let start = NodeMotion::new(circle, 0.0, 4.0)?;
    /// // Clockwise from angle 0 to angle π/2 is three quarters of a turn: 3π/2 s.
    /// let leg = start.start(0.0, PI / 2.0)?;
    /// assert_eq!(leg.kind, VisitKind::Start);
    /// assert!((leg.departure_time - 1.5 * PI).abs() < 1e-12);
    /// assert!((leg.sweep + 1.5 * PI).abs() < 1e-12);
    /// # Ok::<(), datamule_timing::TimingError>(())
    /// ```
    pub fn start(&self, start_angle: f64, departure_angle: f64) -> Result<Visit, TimingError> {
        self.start_waiting(start_angle, departure_angle, 0)
    }

    /// [`NodeMotion::start`] with `waiting_loops` whole loops before leaving (a later start).
    ///
    /// # Errors
    ///
    /// As [`NodeMotion::start`].
    pub fn start_waiting(
        &self,
        start_angle: f64,
        departure_angle: f64,
        waiting_loops: u32,
    ) -> Result<Visit, TimingError> {
        self.start_reading(start_angle, 0.0, departure_angle, waiting_loops)
    }

    /// The start circle when this motion is the start node's and it holds data: the robot is
    /// at `start_angle` at time 0, reads for `download_time` seconds while driving the circle
    /// (the distance to the node stays the chord of their angles), and leaves at
    /// `departure_angle` after the fewest whole loops that cover the download, then
    /// `waiting_loops` more (as [`NodeMotion::visit_waiting`] from time 0).
    ///
    /// # Errors
    ///
    /// As [`NodeMotion::visit`].
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_geometry::{DirectedCircle, Rotation};
    /// use datamule_timing::{NodeMotion, VisitKind};
    /// use glam::DVec2;
    /// use std::f64::consts::PI;
    ///
    /// // One radian per second; the node a quarter turn ahead of the robot.
    /// let circle = DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::CounterClockwise)?;
    /// let node = NodeMotion::new(circle, PI / 2.0, 4.0)?;
    /// // Leaving at π/2 takes π/2 s, too short for a 2 s read: one more loop.
    /// let stay = node.start_reading(0.0, 2.0, PI / 2.0, 0)?;
    /// assert_eq!((stay.kind, stay.loops), (VisitKind::Start, 1));
    /// assert!((stay.departure_time - 2.5 * PI).abs() < 1e-12);
    /// assert!((stay.distance - 4.0 * 2f64.sqrt()).abs() < 1e-12);
    /// # Ok::<(), datamule_timing::TimingError>(())
    /// ```
    pub fn start_reading(
        &self,
        start_angle: f64,
        download_time: f64,
        departure_angle: f64,
        waiting_loops: u32,
    ) -> Result<Visit, TimingError> {
        let mut visit = self.visit_waiting(
            start_angle,
            0.0,
            download_time,
            departure_angle,
            waiting_loops,
        )?;
        visit.kind = VisitKind::Start;
        Ok(visit)
    }

    /// The end circle: the robot joins at `arrival_angle` at `arrival_time` and uploads for
    /// `upload_time` seconds while driving in the circle's rotation; the path ends when the
    /// upload completes, wherever the robot then is (`departure_angle` of the result).
    ///
    /// `loops` counts the full turns completed during the upload (a turn that completes within
    /// [`LOOP_TOLERANCE`] periods of the end counts).
    ///
    /// # Errors
    ///
    /// [`TimingError::NotFinite`] for a non-finite angle or time,
    /// [`TimingError::InvalidDuration`] for a bad `upload_time`,
    /// [`TimingError::TooManyLoops`] when the loop count does not fit a `u32`.
    ///
    /// # Examples
    ///
    /// ```
    /// use datamule_geometry::{DirectedCircle, Rotation};
    /// use datamule_timing::NodeMotion;
    /// use glam::DVec2;
    /// use std::f64::consts::PI;
    ///
    /// let circle = DirectedCircle::new(DVec2::ZERO, 4.0, Rotation::CounterClockwise)?;
    /// let end = NodeMotion::new(circle, 0.0, 4.0)?;
    /// // A 7 s upload at one radian per second: one full loop, then 7 - 2π rad more.
    /// let finish = end.finish(0.0, 100.0, 7.0)?;
    /// assert_eq!(finish.departure_time, 107.0);
    /// assert_eq!(finish.loops, 1);
    /// assert!((finish.departure_angle - (7.0 - 2.0 * PI)).abs() < 1e-12);
    /// # Ok::<(), datamule_timing::TimingError>(())
    /// ```
    pub fn finish(
        &self,
        arrival_angle: f64,
        arrival_time: f64,
        upload_time: f64,
    ) -> Result<Visit, TimingError> {
        check_finite("arrival angle", arrival_angle)?;
        check_finite("arrival time", arrival_time)?;
        check_duration("upload time", upload_time)?;
        let loops = (upload_time / self.period() + LOOP_TOLERANCE).floor();
        if loops > f64::from(u32::MAX) {
            return Err(TimingError::TooManyLoops { loops });
        }
        let magnitude = upload_time * self.angular_speed();
        let mut visit = self.stay(
            VisitKind::End,
            arrival_angle,
            arrival_time,
            upload_time,
            magnitude,
        )?;
        // The loop count was range-checked above, so the cast is exact.
        visit.loops = loops as u32;
        // The path ends when the upload completes, not after the rounded sweep.
        visit.dwell = upload_time;
        visit.departure_time = arrival_time + upload_time;
        Ok(visit)
    }

    /// A stay of `magnitude` radians in the circle's rotation, from `arrival_angle` at
    /// `arrival_time`; `loops` is left at zero for the caller to fill.
    fn stay(
        &self,
        kind: VisitKind,
        arrival_angle: f64,
        arrival_time: f64,
        download_time: f64,
        magnitude: f64,
    ) -> Result<Visit, TimingError> {
        let phase = self.phase(arrival_angle, arrival_time)?;
        let sweep = self.circle().rotation.sign() * magnitude;
        let dwell = magnitude / self.angular_speed();
        let departure_time = arrival_time + dwell;
        check_finite("departure time", departure_time)?;
        Ok(Visit {
            kind,
            circle: *self.circle(),
            speed: self.speed(),
            arrival_time,
            arrival_angle: normalize_angle(arrival_angle),
            phase,
            distance: chord(self.circle().radius, phase),
            download_time,
            loops: 0,
            departure_time,
            departure_angle: normalize_angle(arrival_angle + sweep),
            dwell,
            sweep,
        })
    }
}
