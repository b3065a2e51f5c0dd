//! The checks a team in a real field needs beyond Definition 1: every path stays in the field,
//! and no two robots come closer than the scenario's `min_separation` at any instant.
//!
//! Separation is checked by sampling, independently of the planner's branch and bound: both
//! robots move at most at `v`, so between samples `h` apart their distance changes by at most
//! `2 v h / 2 = v h` from the nearer sample. The step is chosen so that `v h` is at most
//! [`SEPARATION_RESOLUTION`](crate::checks::team::SEPARATION_RESOLUTION) of the separation (1 %): a reported distance is within that of the
//! true minimum. A pair is checked while both robots are in the field: until the first of them
//! finishes when robots dock after their upload, or until the last finishes (plus one second)
//! when they keep circling their end circles.

use glam::DVec2;

use crate::model::{PlanModel, ScenarioModel, TimedSegment};
use crate::path::Segment;
use crate::violation::Violation;

/// The largest error of the sampled separation, as a fraction of the separation.
pub const SEPARATION_RESOLUTION: f64 = 0.01;

/// At most this many samples per robot pair (the step grows on very long plans, and the
/// reported bound with it).
pub const MAX_SEPARATION_SAMPLES: f64 = 2e7;

/// Every segment of `agent` inside `[0, width] × [0, height]` (exact for lines and arcs).
pub fn check_field(
    agent: usize,
    segments: &[TimedSegment],
    field: (f64, f64),
    scale: crate::tolerance::Scale,
    violations: &mut Vec<Violation>,
) {
    for (segment, timed) in segments.iter().enumerate() {
        let excursion = excursion(&timed.segment, field);
        if excursion > scale.distance() {
            violations.push(Violation::OutsideField {
                agent,
                segment,
                excursion,
            });
            return;
        }
    }
}

/// How far `segment` leaves the field: its endpoints and, for an arc, the points of its circle
/// at polar angles 0, π/2, π, 3π/2 that it passes.
pub(crate) fn excursion(segment: &Segment, (width, height): (f64, f64)) -> f64 {
    let outside = |p: DVec2| (-p.x).max(p.x - width).max(-p.y).max(p.y - height).max(0.0);
    match segment {
        Segment::Line(line) => outside(line.from).max(outside(line.to)),
        Segment::Arc(arc) => {
            let mut worst = outside(arc.center + arc.radius * DVec2::from_angle(arc.start_angle));
            worst = worst.max(outside(
                arc.center + arc.radius * DVec2::from_angle(arc.start_angle + arc.sweep),
            ));
            for quarter in 0..4 {
                let angle = f64::from(quarter) * std::f64::consts::FRAC_PI_2;
                if passes(arc.start_angle, arc.sweep, angle) {
                    worst = worst.max(outside(arc.center + arc.radius * DVec2::from_angle(angle)));
                }
            }
            worst
        }
    }
}

/// Whether an arc from `start` sweeping `sweep` passes polar angle `angle`.
fn passes(start: f64, sweep: f64, angle: f64) -> bool {
    if sweep.abs() >= std::f64::consts::TAU {
        return true;
    }
    let travelled = (sweep.signum() * (angle - start)).rem_euclid(std::f64::consts::TAU);
    travelled <= sweep.abs()
}

/// The robots' positions sampled for the separation checks: every `step` seconds up to a
/// second after the last robot's end; `None` when the check is off or there is one robot.
struct SampledTeam {
    separation: f64,
    ends: Vec<f64>,
    step: f64,
    samples: usize,
    tracks: Vec<Vec<DVec2>>,
}

impl SampledTeam {
    fn of(scenario: &ScenarioModel, plan: &PlanModel) -> Option<SampledTeam> {
        let separation = scenario.min_separation;
        if separation.is_nan() || separation <= 0.0 || plan.agents.len() < 2 {
            return None;
        }
        let ends: Vec<f64> = plan
            .agents
            .iter()
            .map(|agent| agent.segments.last().map_or(0.0, |s| s.end_time))
            .collect();
        let horizon = ends.iter().copied().fold(0.0, f64::max) + 1.0;
        let step = (SEPARATION_RESOLUTION * separation / scenario.speed)
            .max(horizon / MAX_SEPARATION_SAMPLES);
        let samples = (horizon / step).ceil() as usize;
        let tracks = plan
            .agents
            .iter()
            .map(|agent| track(&agent.segments, step, samples))
            .collect();
        Some(SampledTeam {
            separation,
            ends,
            step,
            samples,
            tracks,
        })
    }

    /// The last sample at which robots `first` and `second` are both in the field.
    fn together(&self, scenario: &ScenarioModel, first: usize, second: usize) -> usize {
        if scenario.circles_after_upload {
            self.samples
        } else {
            ((self.ends[first].min(self.ends[second]) / self.step).floor() as usize)
                .min(self.samples)
        }
    }
}

/// Every pair of robots at least `scenario.min_separation` apart at every sampled instant;
/// one violation per pair, at the closest sample.
pub fn check_separation(
    scenario: &ScenarioModel,
    plan: &PlanModel,
    violations: &mut Vec<Violation>,
) {
    let Some(team) = SampledTeam::of(scenario, plan) else {
        return;
    };
    let SampledTeam {
        separation,
        step,
        ref tracks,
        ..
    } = team;
    let speed = scenario.speed;
    for first in 0..tracks.len() {
        for second in first + 1..tracks.len() {
            let together = team.together(scenario, first, second);
            let closest = (0..=together)
                .map(|i| (i, tracks[first][i].distance(tracks[second][i])))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((i, distance)) = closest
                && distance < separation
            {
                let time = i as f64 * step;
                violations.push(Violation::RobotsTooClose {
                    first,
                    second,
                    time,
                    distance,
                    separation,
                    first_segment: segment_at(&plan.agents[first].segments, time),
                    second_segment: segment_at(&plan.agents[second].segments, time),
                    resolution: speed * step,
                });
            }
        }
    }
}

/// One robot's timing slack `δ(t)` (issue 29, docs/model.md "Time buffers", separation rule):
/// knots `(t, δ)` in time order, `δ` linear between two knots (a jump where two share a time)
/// and holding on after the last.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimingSlack {
    /// The knots `(t, δ)`, seconds.
    pub knots: Vec<(f64, f64)>,
    /// `(from, to, centre, radius)`: while `from ≤ t ≤ to` the robot is on that circle
    /// whatever its timing error (its stay there, shrunk by how late it can join and how early
    /// it can leave).
    pub confined: Vec<(f64, f64, DVec2, f64)>,
}

impl TimingSlack {
    /// The circle the robot surely is on at `t`, if any.
    pub fn confined_at(&self, t: f64) -> Option<(DVec2, f64)> {
        self.confined
            .iter()
            .find(|&&(from, to, _, _)| from <= t && t <= to)
            .map(|&(_, _, centre, radius)| (centre, radius))
    }

    /// `δ(t)`, seconds (0 without knots).
    ///
    /// ```
    /// use datamule_verify::checks::team::TimingSlack;
    /// let knots = vec![(0.0, 1.0), (2.0, 3.0), (2.0, 0.5), (4.0, 0.5)];
    /// let slack = TimingSlack { knots, confined: Vec::new() };
    /// assert_eq!(slack.at(1.0), 2.0);
    /// assert_eq!(slack.at(3.0), 0.5);
    /// assert_eq!(slack.at(9.0), 0.5);
    /// ```
    pub fn at(&self, t: f64) -> f64 {
        let index = self.knots.partition_point(|&(time, _)| time <= t);
        match (
            index.checked_sub(1).map(|i| self.knots[i]),
            self.knots.get(index),
        ) {
            (Some((t0, d0)), Some(&(t1, d1))) if t1 > t0 => d0 + (d1 - d0) * (t - t0) / (t1 - t0),
            (Some((_, d0)), _) => d0,
            (None, Some(&(_, d1))) => d1,
            (None, None) => 0.0,
        }
    }
}

/// The separation rule of issue 29: every pair of robots at least
/// `min_separation + reach (δ_a(t) + δ_b(t))` apart at every sampled instant while both are
/// in the field (`reach = v (1 + E)`, `slacks` one per agent), sampled as
/// [`check_separation`]; one violation per pair, at the sample of the largest shortfall.
/// Nothing is checked when `min_separation` is 0 (the check is off).
pub fn check_robust_separation(
    scenario: &ScenarioModel,
    plan: &PlanModel,
    slacks: &[TimingSlack],
    reach: f64,
    violations: &mut Vec<Violation>,
) {
    let Some(team) = SampledTeam::of(scenario, plan) else {
        return;
    };
    let SampledTeam {
        separation,
        step,
        samples,
        ref tracks,
        ..
    } = team;
    let speed = scenario.speed;
    let slack_tracks: Vec<Vec<f64>> = (0..tracks.len())
        .map(|agent| {
            let slack = slacks.get(agent);
            (0..=samples)
                .map(|i| slack.map_or(0.0, |s| s.at(i as f64 * step)))
                .collect()
        })
        .collect();
    for first in 0..tracks.len() {
        for second in first + 1..tracks.len() {
            let together = team.together(scenario, first, second);
            let required =
                |i: usize| separation + reach * (slack_tracks[first][i] + slack_tracks[second][i]);
            // Two robots surely on two different circles are at least the circles' gap apart.
            let apart_by_circles = |i: usize| {
                let t = i as f64 * step;
                let circles = slacks
                    .get(first)
                    .and_then(|s| s.confined_at(t))
                    .zip(slacks.get(second).and_then(|s| s.confined_at(t)));
                circles.is_some_and(|((ca, ra), (cb, rb))| {
                    ca != cb && ca.distance(cb) - ra - rb >= separation
                })
            };
            let worst = (0..=together)
                .filter(|&i| !apart_by_circles(i))
                .map(|i| {
                    let distance = tracks[first][i].distance(tracks[second][i]);
                    (i, distance, required(i))
                })
                .filter(|(_, distance, required)| distance < required)
                .max_by(|a, b| (a.2 - a.1).total_cmp(&(b.2 - b.1)));
            if let Some((i, distance, required)) = worst {
                let time = i as f64 * step;
                violations.push(Violation::RobotsTooCloseForTolerances {
                    first,
                    second,
                    time,
                    distance,
                    required,
                    first_segment: segment_at(&plan.agents[first].segments, time),
                    second_segment: segment_at(&plan.agents[second].segments, time),
                    resolution: speed * step,
                });
            }
        }
    }
}

/// The robot's positions at `0, step, 2 step, …` (`samples + 1` of them), circling on after
/// its last segment when that is an arc.
fn track(segments: &[TimedSegment], step: f64, samples: usize) -> Vec<DVec2> {
    let mut positions = Vec::with_capacity(samples + 1);
    let mut index = 0;
    for i in 0..=samples {
        let t = i as f64 * step;
        while index + 1 < segments.len() && segments[index].end_time < t {
            index += 1;
        }
        let Some(timed) = segments.get(index) else {
            positions.push(DVec2::splat(f64::NAN));
            continue;
        };
        let position = match timed.segment {
            Segment::Arc(arc) if index + 1 == segments.len() && t > timed.end_time => {
                // After the upload: on round the end circle at the same speed.
                let duration = timed.end_time - timed.start_time;
                let rate = if duration > 0.0 {
                    arc.sweep / duration
                } else {
                    0.0
                };
                let angle = arc.start_angle + rate * (t - timed.start_time);
                arc.center + arc.radius * DVec2::from_angle(angle)
            }
            _ => timed.position_at(t),
        };
        positions.push(position);
    }
    positions
}

/// The index of the segment driven at `time`.
fn segment_at(segments: &[TimedSegment], time: f64) -> usize {
    segments
        .partition_point(|segment| segment.start_time <= time)
        .saturating_sub(1)
}
