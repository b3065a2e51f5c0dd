//! A download (or upload) integrated exactly: robot and node both move on the node's circle at
//! constant angular rates, so their phase difference is linear in time, the chord distance
//! `2R|sin(Δ/2)|` crosses each zone border at phases known in closed form, and the rate is
//! constant between crossings.

use std::f64::consts::TAU;

use crate::model::Staircase;

/// At most this many zone crossings are followed in one transfer (after skipping whole periods
/// of the phase), a bound that no plan of sensible size reaches.
pub const MAX_CROSSINGS: usize = 100_000;

/// The phase of a robot against a node on the node's circle: `Δ(t) = delta0 + slope·(t − t0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Phase {
    /// The circle's radius, metres.
    pub radius: f64,
    /// Node angle minus robot angle at `t0`, radians.
    pub delta0: f64,
    /// d Δ / dt, rad/s: zero when robot and node move alike.
    pub slope: f64,
    /// When the transfer starts, seconds.
    pub t0: f64,
}

/// What a transfer moved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Transfer {
    /// Bytes moved by the end of the window (at most the data asked for).
    pub bytes: f64,
    /// When the data was complete, if it was within the window.
    pub completion: Option<f64>,
}

impl Phase {
    fn chord(&self, delta: f64) -> f64 {
        2.0 * self.radius * (0.5 * delta).sin().abs()
    }
}

/// Integrates the staircase rate from `phase.t0` to `until` (which may be infinite) until
/// `data` bytes have moved.
pub(crate) fn transfer(rates: &Staircase, phase: &Phase, until: f64, data: f64) -> Transfer {
    if data <= 0.0 {
        return Transfer {
            bytes: 0.0,
            completion: Some(phase.t0),
        };
    }
    let window = until - phase.t0;
    if phase.slope == 0.0 {
        let rate = rates.rate_with_slack(phase.chord(phase.delta0));
        return constant(rate, phase.t0, window, data);
    }
    // The phases in [0, 2π) where the chord crosses a border, increasing.
    let mut borders: Vec<f64> = Vec::with_capacity(2 * rates.borders.len());
    for &border in &rates.borders {
        if border < 2.0 * phase.radius {
            let half = (border / (2.0 * phase.radius)).asin();
            borders.push(2.0 * half);
            borders.push(TAU - 2.0 * half);
        }
    }
    borders.sort_by(f64::total_cmp);
    if borders.is_empty() {
        // One zone all round the circle.
        let rate = rates.rate(phase.chord(std::f64::consts::PI));
        return constant(rate, phase.t0, window, data);
    }
    let speed = phase.slope.abs();
    let period_bytes: f64 = {
        let mut total = 0.0;
        for (i, &from) in borders.iter().enumerate() {
            let to = borders.get(i + 1).copied().unwrap_or(borders[0] + TAU);
            total += rates.rate(phase.chord(0.5 * (from + to))) * (to - from) / speed;
        }
        total
    };
    let period = TAU / speed;
    let mut u = phase.delta0.rem_euclid(TAU);
    let mut t = phase.t0;
    let mut moved = 0.0;
    for _ in 0..MAX_CROSSINGS {
        let next = if phase.slope > 0.0 {
            borders
                .iter()
                .copied()
                .find(|&b| b > u)
                .unwrap_or(borders[0] + TAU)
        } else {
            borders
                .iter()
                .rev()
                .copied()
                .find(|&b| b < u)
                .unwrap_or(borders[borders.len() - 1] - TAU)
        };
        let rate = rates.rate(phase.chord(0.5 * (u + next)));
        let step_end = t + (next - u).abs() / speed;
        let need = data - moved;
        if rate > 0.0 && t + need / rate <= step_end.min(until) {
            return Transfer {
                bytes: data,
                completion: Some(t + need / rate),
            };
        }
        if step_end >= until {
            return Transfer {
                bytes: moved + rate * (until - t),
                completion: None,
            };
        }
        moved += rate * (step_end - t);
        t = step_end;
        u = next.rem_euclid(TAU);
        // Skip whole periods of the phase while more than two are needed.
        if period_bytes > 0.0 && data - moved > 2.0 * period_bytes {
            let mut periods = ((data - moved) / period_bytes).floor() - 1.0;
            if until.is_finite() {
                periods = periods.min(((until - t) / period).floor());
            }
            if periods >= 1.0 {
                moved += periods * period_bytes;
                t += periods * period;
            }
        }
    }
    Transfer {
        bytes: moved,
        completion: None,
    }
}

fn constant(rate: f64, t0: f64, window: f64, data: f64) -> Transfer {
    if rate > 0.0 && data / rate <= window {
        Transfer {
            bytes: data,
            completion: Some(t0 + data / rate),
        }
    } else {
        Transfer {
            bytes: if rate > 0.0 { rate * window } else { 0.0 },
            completion: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rates() -> Staircase {
        Staircase {
            borders: vec![4.0, 6.0, 8.0],
            rates: vec![300.0, 200.0, 150.0],
            slack: 4e-9,
        }
    }

    #[test]
    fn a_constant_phase_reads_at_one_rate() {
        // Chord 2·4·sin(π/6) = 4: on the zone-1 border, zone 1 by the slack.
        let phase = Phase {
            radius: 4.0,
            delta0: std::f64::consts::FRAC_PI_3,
            slope: 0.0,
            t0: 1.0,
        };
        let done = transfer(&rates(), &phase, 10.0, 600.0);
        assert_eq!(done.completion, Some(3.0));
        let short = transfer(&rates(), &phase, 2.0, 600.0);
        assert_eq!((short.bytes, short.completion), (300.0, None));
    }

    #[test]
    fn a_drifting_phase_changes_rate_at_the_border_crossing() {
        // Δ from 0 at 1 rad/s: the chord reaches 4 m (zone 1 → 2) at Δ = π/3, i.e. t = π/3.
        let phase = Phase {
            radius: 4.0,
            delta0: 0.0,
            slope: 1.0,
            t0: 0.0,
        };
        let crossing = std::f64::consts::FRAC_PI_3;
        let data = 300.0 * crossing + 200.0 * 0.5;
        let done = transfer(&rates(), &phase, f64::INFINITY, data);
        let completion = done.completion.expect("completes");
        assert!(
            (completion - (crossing + 0.5)).abs() < 1e-12,
            "{completion}"
        );
        // Backwards the same: Δ from 0 at −1 rad/s reaches 2π − π/3 symmetrically.
        let back = Phase {
            slope: -1.0,
            ..phase
        };
        let done = transfer(&rates(), &back, f64::INFINITY, data);
        assert!((done.completion.expect("completes") - (crossing + 0.5)).abs() < 1e-12);
    }

    #[test]
    fn whole_periods_are_skipped_exactly() {
        // 8 m circle radius 4: zones cover the diameter, one period moves a fixed amount.
        let phase = Phase {
            radius: 4.0,
            delta0: 0.3,
            slope: 2.0,
            t0: 0.0,
        };
        let small = transfer(&rates(), &phase, f64::INFINITY, 1000.0);
        let period = TAU / 2.0;
        let per_period = {
            // Bytes in one period, from the crossings.
            let one = transfer(&rates(), &phase, period, f64::MAX);
            one.bytes
        };
        let many = transfer(&rates(), &phase, f64::INFINITY, 1000.0 + 50.0 * per_period);
        let shifted = many.completion.expect("completes") - 50.0 * period;
        assert!((shifted - small.completion.expect("completes")).abs() < 1e-9);
    }

    #[test]
    fn out_of_range_for_ever_never_completes() {
        let phase = Phase {
            radius: 8.0,
            delta0: std::f64::consts::PI,
            slope: 0.0,
            t0: 0.0,
        };
        let none = transfer(&rates(), &phase, f64::INFINITY, 1.0);
        assert_eq!((none.bytes, none.completion), (0.0, None));
    }
}
