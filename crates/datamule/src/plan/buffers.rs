//! Time buffers (issue 29; `docs/model.md`, Time buffers): with timing tolerances set, every
//! leg carries an S-jog long enough that a late robot can take out what can build up since
//! its last arrival (the start delay too, on the first leg), and with room to grow in place
//! for an early one. [`crate::plan::separation::delayed`] applies the rule every time it
//! re-times a sub-path, so the tuning and the separation only ever see buffered sub-paths.

use datamule_aco_dynamic::{Alternative, DynamicError, PathPart, SubPath};
use datamule_format::{RobotTiming, TimeBuffer};

use datamule_geometry::{HullIndex, Rect};

use crate::Scenario;

/// Rounds of "measure the buffers, lengthen the short jogs, re-time" before giving up: each
/// round solves a leg's own growth exactly, so only phase changes downstream need another.
pub(crate) const BUFFER_ROUNDS: usize = 8;

/// Metres added to every buffer jog beyond the rule's bound, so that rounding never leaves
/// one a hair short.
const JOG_MARGIN: f64 = 1e-6;

/// What a jog may use: the hulls to keep clear of, the field to stay in and the turning radius.
#[derive(Clone, Copy)]
pub(crate) struct JogRoom<'a> {
    /// The safety hulls.
    pub hulls: &'a HullIndex,
    /// The field boundary, `None` when it is switched off.
    pub boundary: Option<Rect>,
    /// The jog's arc radius, `Rmin`.
    pub radius: f64,
    /// The time-buffer rule when the scenario sets timing tolerances.
    pub buffers: Option<BufferRule>,
}

impl<'a> JogRoom<'a> {
    /// The room on `scenario`'s field around `hulls` (its safety hulls), with arcs of `Rmin`.
    pub fn new(scenario: &Scenario, hulls: &'a HullIndex) -> Self {
        Self {
            hulls,
            boundary: scenario.field().boundary_rect(),
            radius: scenario.r_min(),
            buffers: scenario.timing().map(|timing| BufferRule {
                timing,
                speed: scenario.robot().speed,
            }),
        }
    }
}

/// The buffer rule of a scenario with timing tolerances, for robots at speed `speed`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BufferRule {
    /// The tolerances.
    pub timing: RobotTiming,
    /// The robots' planned speed `v`, m/s.
    pub speed: f64,
}

impl BufferRule {
    /// The `(late, early)` bounds of leg `leg` (0-based: leg 0 leaves the start circle) whose
    /// planned stretch since the last arrival (the start stay's `t = 0` for leg 0) is `since`
    /// seconds.
    pub fn bounds(&self, leg: usize, since: f64) -> (f64, f64) {
        let e = self.timing.speed;
        let start = if leg == 0 {
            self.timing.start_delay
        } else {
            0.0
        };
        (start + since * e / (1.0 - e), since * e / (1.0 + e))
    }

    /// The jog metres that give `seconds` of buffer to a robot up to `1 + E` times too fast.
    pub fn metres(&self, seconds: f64) -> f64 {
        seconds * self.speed * (1.0 + self.timing.speed)
    }

    /// The seconds of buffer a jog of `metres` gives (the inverse of [`BufferRule::metres`]).
    pub fn seconds(&self, metres: f64) -> f64 {
        metres / (self.speed * (1.0 + self.timing.speed))
    }

    /// Every leg's planned stretch since the last arrival, seconds: leg 0 from `t = 0`.
    fn stretches(sub_path: &SubPath) -> Vec<f64> {
        let arrivals: Vec<f64> = std::iter::once(0.0)
            .chain(sub_path.visits.iter().map(|visit| visit.arrival_time))
            .chain(std::iter::once(sub_path.end_visit.arrival_time))
            .collect();
        arrivals.windows(2).map(|pair| pair[1] - pair[0]).collect()
    }

    /// Every leg's buffer on `sub_path` ([`LegBuffer`]), in leg order: what its jog gives,
    /// what builds up before it, what it leaves uncorrected.
    pub fn ledger(&self, sub_path: &SubPath, room: JogRoom<'_>) -> Vec<LegBuffer> {
        let (mut out_late, mut out_early) = (0.0_f64, 0.0_f64);
        Self::stretches(sub_path)
            .into_iter()
            .zip(&sub_path.legs)
            .enumerate()
            .map(|(leg, (since, alternative))| {
                let (late, early) = self.bounds(leg, since);
                let (in_late, in_early) = (out_late + late, out_early + early);
                let jog = alternative.jog.map_or(0.0, |jog| jog.extra);
                let late_cap = self.seconds(jog);
                let early_cap = self.growth(alternative, in_early, room);
                out_late = (in_late - late_cap).max(0.0);
                out_early = (in_early - early_cap).max(0.0);
                LegBuffer {
                    buffer: TimeBuffer {
                        late: late_cap,
                        early: early_cap,
                    },
                    own: (late, early),
                    in_late,
                    in_early,
                    out: out_late.max(out_early),
                }
            })
            .collect()
    }

    /// The separation rule's view of `sub_path` ([`Slack`]).
    pub fn slack(&self, sub_path: &SubPath, room: JogRoom<'_>) -> Slack {
        Slack {
            rule: *self,
            ledger: self.ledger(sub_path, room),
            stays: std::iter::once(&sub_path.start_visit)
                .chain(&sub_path.visits)
                .chain(std::iter::once(&sub_path.end_visit))
                .map(|visit| (visit.arrival_time, visit.leave_time))
                .collect(),
        }
    }

    /// The seconds, up to `wanted`, by which `alternative`'s jog can grow in place
    /// ([`datamule_aco_dynamic::Alternative::grown`]): `wanted` itself, else the most a
    /// bisection finds, 0 without a jog.
    fn growth(&self, alternative: &Alternative, wanted: f64, room: JogRoom<'_>) -> f64 {
        let fits = |seconds: f64| {
            seconds <= 0.0
                || alternative
                    .grown(
                        self.metres(seconds),
                        room.radius,
                        room.hulls,
                        room.boundary.as_ref(),
                    )
                    .is_some()
        };
        if alternative.jog.is_none() {
            return 0.0;
        }
        if fits(wanted) {
            return wanted;
        }
        largest(0.0, wanted, fits)
    }
}

/// The largest value in `[low, high]` that `fits` (taken as monotone), by [`BISECTIONS`]
/// halvings: `low` when none above it does.
fn largest(mut low: f64, mut high: f64, fits: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..BISECTIONS {
        let middle = 0.5 * (low + high);
        if fits(middle) {
            low = middle;
        } else {
            high = middle;
        }
    }
    low
}

/// Halvings of a search for the largest jog or growth that fits: `2^-12` of the wanted
/// amount is well below a millimetre.
const BISECTIONS: usize = 12;

/// One leg's time buffer and what it leaves to the next circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LegBuffer {
    /// What the leg's jog gives: `late` all of it, `early` what it can grow in place (up to
    /// `in_early`).
    pub buffer: TimeBuffer,
    /// The `(late, early)` offsets the leg's own stretch builds up (the start delay too on
    /// the first leg), before anything carried from the legs before it, seconds.
    pub own: (f64, f64),
    /// How late a robot can be before the leg's correction, seconds.
    pub in_late: f64,
    /// How early, seconds.
    pub in_early: f64,
    /// How far off its timetable it can still arrive after the correction (beyond the
    /// residual), seconds: the arrival slack of the circle the leg enters.
    pub out: f64,
}

/// Where a robot driving a sub-path under the tolerances can be (the separation rule,
/// `docs/model.md`, Time buffers): how far from its planned position, and when it cannot have
/// left the circle it is planned on.
#[derive(Debug, Clone)]
pub(crate) struct Slack {
    rule: BufferRule,
    ledger: Vec<LegBuffer>,
    /// `(A_c, L_c)` per circle: the start (`A_0 = 0`), the sensors, the upload.
    stays: Vec<(f64, f64)>,
}

impl Slack {
    fn late(&self, seconds: f64) -> f64 {
        let e = self.rule.timing.speed;
        seconds * e / (1.0 - e)
    }

    /// The arrival tolerance `a_c` of circle `circle` beyond the residual: what the leg into it
    /// leaves (0 for the start).
    fn out(&self, circle: usize) -> f64 {
        circle
            .checked_sub(1)
            .and_then(|leg| self.ledger.get(leg))
            .map_or(0.0, |leg| leg.out)
    }

    /// How far (metres) from its planned position the robot may be while it drives `part`
    /// from `from` to `to`: `v (1 + E) δ`, `δ` taken at the worse end (it grows on a stay
    /// from the arrival, and on a leg goes linearly from what can be off at its start to what
    /// it leaves on arrival).
    pub fn reach(&self, part: PathPart, from: f64, to: f64) -> f64 {
        let timing = &self.rule.timing;
        let last = self.stays.len() - 1;
        let offset = match part {
            PathPart::OnCircle { circle: 0 } => timing.start_delay + self.late(to),
            PathPart::OnCircle { circle } => {
                let circle = circle.min(last);
                let (arrival, _) = self.stays[circle];
                timing.residual + self.out(circle) + self.late(to - arrival)
            }
            PathPart::Leg { leg } | PathPart::Jog { leg } if leg < last => {
                let entry = &self.ledger[leg];
                let (depart, arrive) = (self.stays[leg].1, self.stays[leg + 1].0);
                let share = |t: f64| {
                    if arrive > depart {
                        ((t - depart) / (arrive - depart)).clamp(0.0, 1.0)
                    } else {
                        1.0
                    }
                };
                let before = entry.in_late.max(entry.in_early);
                let at = |t: f64| (1.0 - share(t)) * before + share(t) * entry.out;
                timing.residual + at(from).max(at(to))
            }
            PathPart::Leg { .. } | PathPart::Jog { .. } => 0.0,
        };
        self.rule.metres(offset)
    }

    /// When the robot is surely on circle `circle` whatever its timing error: from the latest
    /// it can join (its arrival tolerance after `A_c`; the start from 0) to the earliest it
    /// can leave (its early offset and what a fast robot gains on the stay before `L_c`; the
    /// upload: never).
    pub fn confined(&self, circle: usize) -> (f64, f64) {
        let e = self.rule.timing.speed;
        let last = self.stays.len() - 1;
        let circle = circle.min(last);
        let (arrival, leave) = self.stays[circle];
        if circle == 0 {
            return (0.0, leave - leave * e / (1.0 + e));
        }
        let joined = self.rule.timing.residual + self.out(circle);
        if circle == last {
            return (arrival + joined, f64::INFINITY);
        }
        (
            arrival + joined,
            leave - joined - (leave - arrival) * e / (1.0 + e),
        )
    }
}

/// `retime(jogs, slack)` re-times the sub-path with `jogs[leg]` metres of jog on top of its
/// own and `slack[circle]` seconds of arrival slack; from `jogs` (the delays' jogs) the jogs
/// are grown, as far as each leg has room, until every leg's buffer covers what builds up
/// before it, and whatever a leg cannot take out is carried to the next circle as slack, its
/// stay timed for it ([`BufferRule::ledger`]).
///
/// # Errors
/// What `retime` returns, or [`DynamicError::NoJogRoom`] for a leg whose carry still grows
/// after [`BUFFER_ROUNDS`] rounds.
pub(crate) fn settle(
    rule: &BufferRule,
    room: JogRoom<'_>,
    original: &[Alternative],
    mut jogs: Vec<f64>,
    mut retime: impl FnMut(&[f64], &[f64]) -> Result<SubPath, DynamicError>,
) -> Result<SubPath, DynamicError> {
    let e = rule.timing.speed;
    // d(need)/d(jog): a metre more of jog is 1/v s more of stretch to cover.
    let growth = (1.0 + e) * e / (1.0 - e);
    let mut slack = vec![0.0; original.len() + 1];
    let mut timed = retime(&jogs, &slack)?;
    for round in 0..BUFFER_ROUNDS {
        let ledger = rule.ledger(&timed, room);
        let mut changed = false;
        // The carry once this round's jogs have grown, leg by leg (the ledger's is that of the
        // jogs before them): what leg `leg - 1` leaves uncorrected, late and early.
        let (mut late_carry, mut early_carry) = (0.0_f64, 0.0_f64);
        let mut wanted_slack = vec![0.0; slack.len()];
        for (leg, entry) in ledger.iter().enumerate() {
            let (bound_late, bound_early) = entry.own;
            let in_late = bound_late + late_carry;
            let in_early = bound_early + early_carry;
            let mut cap = entry.buffer.late;
            let short = in_late - cap;
            if short > 0.0 {
                let wanted = jogs[leg] + rule.metres(short) / (1.0 - growth) + JOG_MARGIN;
                let fits = |metres: f64| {
                    metres <= 0.0
                        || original[leg]
                            .lengthened(metres, room.radius, room.hulls, room.boundary.as_ref())
                            .is_some()
                };
                let grown = if fits(wanted) {
                    wanted
                } else {
                    largest(jogs[leg], wanted, fits)
                };
                if grown > jogs[leg] + JOG_MARGIN {
                    cap += rule.seconds(grown - jogs[leg]);
                    jogs[leg] = grown;
                    changed = true;
                }
            }
            // A leg with a jog is taken to grow as far as the early side needs (the next
            // round's ledger measures it).
            let early_cap = if cap > 0.0 {
                in_early.max(entry.buffer.early)
            } else {
                0.0
            };
            late_carry = (in_late - cap).max(0.0);
            early_carry = (in_early - early_cap).max(0.0);
            wanted_slack[leg + 1] = late_carry.max(early_carry).max(entry.out);
        }
        // Late rounds only let the slack grow, so that the rounds settle.
        for (have, want) in slack.iter_mut().zip(wanted_slack) {
            let next = if 2 * round < BUFFER_ROUNDS {
                want
            } else {
                want.max(*have)
            };
            if (next - *have).abs() > 1e-9 {
                *have = next;
                changed = true;
            }
        }
        if !changed {
            return Ok(timed);
        }
        timed = retime(&jogs, &slack)?;
    }
    let ledger = rule.ledger(&timed, room);
    match ledger
        .iter()
        .enumerate()
        .find(|(leg, entry)| entry.out > slack[leg + 1] + 1e-9)
    {
        None => Ok(timed),
        Some((leg, _)) => Err(DynamicError::NoJogRoom {
            leg,
            extra: jogs[leg],
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rule(start_delay: f64, speed: f64) -> BufferRule {
        BufferRule {
            timing: RobotTiming {
                start_delay,
                speed,
                residual: 0.1,
            },
            speed: 4.0,
        }
    }

    #[test]
    fn the_bounds_cover_the_build_up_of_the_slowest_and_fastest_robot() {
        let rule = rule(1.0, 0.01);
        let (late, early) = rule.bounds(0, 99.0);
        // 99 s planned take 100 s at 0.99 v, 98.0198 s at 1.01 v.
        assert!((late - (1.0 + 1.0)).abs() < 1e-12, "{late}");
        assert!((early - 99.0 * 0.01 / 1.01).abs() < 1e-12);
        // Later legs carry no start delay.
        assert!((rule.bounds(3, 99.0).0 - 1.0).abs() < 1e-12);
        // A jog of metres(s) gives s seconds to the fastest robot.
        assert!((rule.seconds(rule.metres(0.7)) - 0.7).abs() < 1e-12);
        assert!((rule.metres(1.0) - 4.04).abs() < 1e-12);
    }
}
