//! The timing margin of a plan (issue 29): the largest start delay its robots survive open
//! loop, all late by that much and otherwise on time, with no download short.
//!
//! A robot that starts `δ` late drives its path unchanged, `δ` behind its timetable. Every node
//! kept moving, so at each circle the robot–node phase is the planned one turned back by
//! `ω δ` (`ω = v / R`, in the circle's direction) and the chord distance, hence the zone and
//! the rate, change; the stay on the circle (its arc, loops included) lasts as long as
//! planned. A download is short when `rate · stay < data`. The rate is a staircase in the
//! distance, so a visit's verdict changes only where the chord crosses a zone border: the
//! margin is found exactly, border by border, not by sampling. The start stay (when the start
//! node holds data) and every sensor visit count; the upload does not, since after its path a
//! robot keeps circling its end circle and the upload just ends later. The margin is capped at
//! the plan's full collection time: a delay as long as the mission is no timing error.

use std::f64::consts::TAU;

use datamule_format::{AgentPlan, VisitRecord};
use datamule_transmission::RateModel;

use crate::scenario::Scenario;

/// A download holds when `rate · stay ≥ data · (1 − DATA_TOLERANCE)`: the plan's own stays end
/// where the download does, up to rounding.
const DATA_TOLERANCE: f64 = 1e-9;

/// The timing margin of `agents` on `scenario`, seconds (see the module doc): the least delay
/// at which a download becomes short, at most the plan's `full_time`.
///
/// # Examples
/// ```
/// let scenario = datamule::Scenario::from_ron_str(datamule::PAPER_SCENARIO)?;
/// let plan = datamule::plan(&scenario, &datamule::PlanOptions::new(3).seed(2))?;
/// let margin = plan.metrics.timing_margin.expect("recorded");
/// assert!((0.0..=plan.metrics.full_time).contains(&margin));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub(crate) fn timing_margin(scenario: &Scenario, agents: &[AgentPlan], full_time: f64) -> f64 {
    let rates = scenario.rate();
    let mut margin = full_time;
    for agent in agents {
        if let (Some(start), Some(visit)) = (scenario.starts().get(agent.agent), &agent.start_visit)
        {
            let circle = Orbit {
                radius: start.circle.radius,
                angular_speed: scenario.robot().speed / start.circle.radius,
                sign: start.circle.rotation.sign(),
                phase: start.start_angle - start.node_angle,
            };
            margin = margin.min(circle.margin(rates, visit).unwrap_or(f64::INFINITY));
        }
        for visit in &agent.visits {
            let Some((_, sensor)) = scenario.sensor_by_id(&visit.node) else {
                continue;
            };
            let motion = &sensor.motion;
            let Ok(phase) = motion.phase(visit.arrival_angle, visit.arrival) else {
                continue;
            };
            let circle = Orbit {
                radius: motion.circle().radius,
                angular_speed: motion.angular_speed(),
                sign: motion.circle().rotation.sign(),
                phase,
            };
            margin = margin.min(circle.margin(rates, visit).unwrap_or(f64::INFINITY));
        }
    }
    margin.max(0.0)
}

/// A node's circle as a late robot meets it: the radius, the node's angular speed, the
/// direction (`+1` counter-clockwise) and the planned robot-minus-node phase.
struct Orbit {
    radius: f64,
    angular_speed: f64,
    sign: f64,
    phase: f64,
}

impl Orbit {
    /// The robot–node distance of a robot `delay` seconds late.
    fn distance(&self, delay: f64) -> f64 {
        let phase = self.phase - self.sign * self.angular_speed * delay;
        2.0 * self.radius * (0.5 * phase).sin().abs()
    }

    /// The least delay at which `visit`'s download is short, `None` if no delay makes it
    /// short (or there is nothing to read).
    fn margin(&self, rates: &RateModel, visit: &VisitRecord) -> Option<f64> {
        let stay = visit.leave - visit.arrival;
        if visit.data <= 0.0
            || self.angular_speed.is_nan()
            || self.angular_speed <= 0.0
            || !stay.is_finite()
        {
            return None;
        }
        let holds = |delay: f64| {
            rates.rate(self.distance(delay)).unwrap_or(0.0) * stay
                >= visit.data * (1.0 - DATA_TOLERANCE)
        };
        // The delays (within one period of the phase) at which the chord crosses a border.
        let period = TAU / self.angular_speed;
        let mut borders = vec![period];
        for zone in 1..=rates.zones() {
            let Ok((_, border)) = rates.zone_bounds(zone) else {
                continue;
            };
            if border >= 2.0 * self.radius {
                continue;
            }
            let half = (border / (2.0 * self.radius)).asin();
            for target in [2.0 * half, -2.0 * half] {
                let turn = (self.sign * (self.phase - target)).rem_euclid(TAU);
                borders.push(turn / self.angular_speed);
            }
        }
        borders.sort_by(f64::total_cmp);
        // Between two crossings the verdict is constant: judge each interval at its middle.
        let mut left = 0.0;
        for right in borders {
            if right <= left {
                continue;
            }
            if !holds(0.5 * (left + right)) {
                return Some(left);
            }
            left = right;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn visit(stay: f64, data: f64) -> VisitRecord {
        VisitRecord {
            node: "N1".into(),
            arrival: 10.0,
            leave: 10.0 + stay,
            arrival_angle: 0.0,
            distance: 0.0,
            zone: 1,
            rate: 250_000.0,
            data,
            download_time: data / 250_000.0,
            loops: 0,
            buffer: None,
        }
    }

    /// A circle of radius 8 m at 1 rad/s, counter-clockwise, the robot on the node.
    const ON_THE_NODE: Orbit = Orbit {
        radius: 8.0,
        angular_speed: 1.0,
        sign: 1.0,
        phase: 0.0,
    };

    /// Paper zones (`Rmin` 4 m: zone 1 up to 4 m at 250 kB/s, zone 2 up to 6 m, ...) on a
    /// circle of radius 8 m at 1 rad/s: a robot on the node (phase 0) with a stay exactly as
    /// long as zone 1's download fails when the chord passes 4 m, at phase 2 asin(1/4).
    #[test]
    fn a_tight_stay_fails_where_the_chord_leaves_its_zone() {
        let rates = RateModel::paper(4.0).expect("paper rates");
        let orbit = ON_THE_NODE;
        let margin = orbit.margin(&rates, &visit(2.0, 500_000.0)).expect("fails");
        let expected = 2.0 * (4.0_f64 / 16.0).asin();
        assert!(
            (margin - expected).abs() < 1e-12,
            "{margin} against {expected}"
        );
        // Just before it the distance is in zone 1, just after in zone 2.
        assert!(orbit.distance(margin - 1e-6) < 4.0 && orbit.distance(margin + 1e-6) > 4.0);
        // Clockwise, the phase turns the other way: the same border is reached at the same
        // delay by symmetry of the chord.
        let clockwise = Orbit {
            sign: -1.0,
            ..orbit
        };
        let margin_cw = clockwise
            .margin(&rates, &visit(2.0, 500_000.0))
            .expect("fails");
        assert!((margin_cw - expected).abs() < 1e-12);
    }

    /// A stay long enough for the slowest zone's rate never fails; nothing to read never
    /// fails; a stay that only zone 1 fits, met at a phase already in zone 2's reach after a
    /// while, fails at that border and not before.
    #[test]
    fn slack_in_the_stay_moves_the_margin_to_a_later_border() {
        let rates = RateModel::paper(4.0).expect("paper rates");
        let orbit = ON_THE_NODE;
        let slowest = rates.rate(rates.max_distance()).expect("rate");
        assert_eq!(
            orbit.margin(&rates, &visit(500_000.0 / slowest, 500_000.0)),
            None
        );
        assert_eq!(orbit.margin(&rates, &visit(2.0, 0.0)), None);
        // Zone 2's rate is enough for this stay, zone 3's is not: the margin is where the
        // chord passes zone 2's outer border (6 m).
        let zone_2 = rates.rate(5.0).expect("rate");
        let stay = 500_000.0 / zone_2;
        let margin = orbit
            .margin(&rates, &visit(stay, 500_000.0))
            .expect("fails");
        let expected = 2.0 * (6.0_f64 / 16.0).asin();
        assert!(
            (margin - expected).abs() < 1e-12,
            "{margin} against {expected}"
        );
    }
}
