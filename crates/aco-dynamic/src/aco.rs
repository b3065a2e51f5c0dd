//! Algorithm 5: the ant colony that picks one alternative per leg to minimise `t_full`.

use datamule_colony::{paper_rule, roulette_cumulative};
use rand::{Rng, RngCore};

use crate::walk::{Walk, WalkError, Walker};
use crate::{DynamicError, DynamicParams};

/// The shortest alternative length used in η = 1/length, metres, so touching circles (a
/// zero-length tangent) get a large but finite heuristic.
pub const MIN_HEURISTIC_LENGTH: f64 = 1e-6;

/// The best choice the colony found, with its walk.
#[derive(Debug, Clone)]
pub(crate) struct Solution {
    pub choice: Vec<usize>,
    pub walk: Walk,
}

/// Runs Algorithm 5.
///
/// # Algorithm
/// 1. η = 1/length of each alternative, τ = `initial_pheromone` (per leg, per alternative).
/// 2. For each of N_c cycles: normalise τ per leg by its maximum (Eq. 15); each of m ants picks,
///    for every leg with several alternatives, a uniformly random one when `q > q0`, else one
///    with probability ∝ τ^α η^β (Eq. 16); walks the choice from `t = 0` to get `t_full`.
/// 3. Every ant with a feasible walk deposits Δτ = 1/t_travel + 1/t_visit_i + 1/t_visit_j
///    (Eq. 17) on the alternative it chose for each leg i→j; τ ← τ^(n) + Σ Δτ. There is no
///    evaporation beyond the normalisation, as in the paper.
/// 4. The best walk of each cycle is kept; the result is the best of those (first found on ties).
/// 5. Beyond the paper, with `local_search`: [`improve_locally`] on the result.
///
/// # Errors
/// [`DynamicError::WorkLimit`] before any walk when `n_cycles × ants × circles` exceeds
/// [`DynamicParams::max_stays`]; the first infeasible walk's error when no walk is feasible.
pub(crate) fn solve_aco(
    rng: &mut impl RngCore,
    walker: &Walker<'_>,
    params: &DynamicParams,
) -> Result<Solution, DynamicError> {
    let legs = walker.legs();
    let speed = walker.problem().speed;
    let n_ants = params.ants_for(legs.len() + 1);
    // The work limit, checked before any walk: every ant of every cycle times every circle.
    let stays = params.n_cycles as f64 * n_ants as f64 * (legs.len() + 1) as f64;
    if stays > params.max_stays as f64 {
        return Err(DynamicError::WorkLimit {
            search: "algorithm 5",
            stays,
            limit: params.max_stays,
        });
    }
    let heuristic: Vec<Vec<f64>> = legs
        .iter()
        .map(|leg| {
            leg.iter()
                .map(|alt| (1.0 / alt.length.max(MIN_HEURISTIC_LENGTH)).powf(params.beta))
                .collect()
        })
        .collect();
    let mut pheromone: Vec<Vec<f64>> = legs
        .iter()
        .map(|leg| vec![params.initial_pheromone; leg.len()])
        .collect();
    let mut best: Option<Solution> = None;
    let mut first_infeasible: Option<DynamicError> = None;
    let mut choice = vec![0; legs.len()];
    let mut weights = Vec::new();
    for _cycle in 0..params.n_cycles {
        normalise(&mut pheromone);
        let mut deposits: Vec<Vec<f64>> = legs.iter().map(|leg| vec![0.0; leg.len()]).collect();
        let mut cycle_best: Option<Solution> = None;
        for _ant in 0..n_ants {
            for (leg_index, leg) in legs.iter().enumerate() {
                choice[leg_index] = if leg.len() == 1 {
                    0
                } else {
                    let q = rng.random::<f64>();
                    paper_rule(rng, q, params.q0, leg.len(), |rng| {
                        weights.clear();
                        weights.extend(
                            pheromone[leg_index]
                                .iter()
                                .zip(&heuristic[leg_index])
                                .map(|(tau, eta)| tau.powf(params.alpha) * eta),
                        );
                        roulette_cumulative(rng, &weights)
                    })
                };
            }
            let walk = match walker.walk(&choice) {
                Ok(walk) => walk,
                Err(WalkError::Infeasible(error)) => {
                    first_infeasible.get_or_insert(error);
                    continue;
                }
                Err(WalkError::Fatal(error)) => return Err(error),
            };
            deposit(&mut deposits, &choice, &walk, walker, speed, params);
            if cycle_best
                .as_ref()
                .is_none_or(|current| walk.t_full < current.walk.t_full)
            {
                cycle_best = Some(Solution {
                    choice: choice.clone(),
                    walk,
                });
            }
        }
        for (tau_leg, deposit_leg) in pheromone.iter_mut().zip(&deposits) {
            for (tau, delta) in tau_leg.iter_mut().zip(deposit_leg) {
                *tau += delta;
            }
        }
        if let Some(candidate) = cycle_best
            && best
                .as_ref()
                .is_none_or(|current| candidate.walk.t_full < current.walk.t_full)
        {
            best = Some(candidate);
        }
    }
    let best = best.ok_or_else(|| {
        first_infeasible.unwrap_or(DynamicError::InvalidParameter {
            what: "n_cycles",
            value: 0.0,
        })
    })?;
    if params.local_search {
        improve_locally(walker, best)
    } else {
        Ok(best)
    }
}

/// The largest number of improvement passes of the local search
/// ([`crate::DynamicParams::local_search`]).
pub const MAX_LOCAL_SEARCH_PASSES: usize = 100;

/// Beyond the paper: coordinate descent on a solution. Each pass tries every other alternative
/// of every leg with the others fixed and keeps any strict improvement of `t_full`; it stops
/// after a pass without improvement (a local optimum for single-leg changes) or after
/// [`MAX_LOCAL_SEARCH_PASSES`] passes.
pub(crate) fn improve_locally(
    walker: &Walker<'_>,
    mut solution: Solution,
) -> Result<Solution, DynamicError> {
    let legs = walker.legs();
    for _pass in 0..MAX_LOCAL_SEARCH_PASSES {
        let mut improved = false;
        for leg in 0..legs.len() {
            for alternative in 0..legs[leg].len() {
                if alternative == solution.choice[leg] {
                    continue;
                }
                let mut choice = solution.choice.clone();
                choice[leg] = alternative;
                match walker.walk(&choice) {
                    Ok(walk) if walk.t_full < solution.walk.t_full => {
                        solution = Solution { choice, walk };
                        improved = true;
                    }
                    Ok(_) | Err(WalkError::Infeasible(_)) => {}
                    Err(WalkError::Fatal(error)) => return Err(error),
                }
            }
        }
        if !improved {
            break;
        }
    }
    Ok(solution)
}

/// Eq. (15): τ^(n) = τ / max τ, per leg.
fn normalise(pheromone: &mut [Vec<f64>]) {
    for leg in pheromone {
        let max = leg.iter().copied().fold(0.0, f64::max);
        if max > 0.0 && max.is_finite() {
            for tau in leg.iter_mut() {
                *tau /= max;
            }
        }
    }
}

/// Eq. (17) for every leg of one ant's walk.
fn deposit(
    deposits: &mut [Vec<f64>],
    choice: &[usize],
    walk: &Walk,
    walker: &Walker<'_>,
    speed: f64,
    params: &DynamicParams,
) {
    let floor = params.deposit_time_floor;
    let inverse = |time: f64| 1.0 / time.max(floor);
    for (leg_index, &alternative) in choice.iter().enumerate() {
        let travel = walker.legs()[leg_index][alternative].length / speed;
        let visit_from = walk.stays[leg_index].visit.dwell;
        let visit_to = walk.stays[leg_index + 1].visit.dwell;
        deposits[leg_index][alternative] +=
            inverse(travel) + inverse(visit_from) + inverse(visit_to);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alternatives::alternatives_between;
    use crate::{AlternativeParams, EndStop, SensorStop, StartStop, SubPathProblem};
    use datamule_geometry::{DirectedCircle, Rotation};
    use datamule_timing::NodeMotion;
    use datamule_transmission::RateModel;
    use glam::DVec2;

    fn line_problem() -> SubPathProblem {
        let circle = |x: f64, rotation| {
            DirectedCircle::new(DVec2::new(x, 0.0), 4.0, rotation).expect("valid circle")
        };
        let motion = |x: f64, rotation| {
            NodeMotion::new(circle(x, rotation), 0.5, 4.0).expect("valid motion")
        };
        SubPathProblem::new(
            4.0,
            RateModel::paper(4.0).expect("valid rates"),
            StartStop::new(
                "s",
                circle(0.0, Rotation::CounterClockwise),
                -std::f64::consts::FRAC_PI_2,
            ),
            vec![SensorStop {
                id: "a".into(),
                motion: motion(40.0, Rotation::CounterClockwise),
                data_bytes: 3.0e6,
            }],
            EndStop {
                id: "e".into(),
                motion: motion(80.0, Rotation::CounterClockwise),
            },
        )
    }

    #[test]
    fn deposit_is_equation_17_with_the_time_floor() {
        let problem = line_problem();
        let circles = problem.circles();
        let no_hulls = crate::SharedHulls::new(Vec::new());
        let legs: Vec<Vec<_>> = circles
            .windows(2)
            .map(|pair| {
                alternatives_between(&pair[0], &pair[1], &no_hulls, &AlternativeParams::paper())
                    .expect("free leg")
            })
            .collect();
        let walker = Walker::new(&problem, &legs).expect("valid");
        let walk = walker.walk(&[0, 0]).expect("feasible");
        // The start angle is the departure point: zero dwell, floored to 1 s.
        assert_eq!(walk.stays[0].visit.dwell, 0.0);
        let params = DynamicParams::paper();
        let mut deposits = vec![vec![0.0], vec![0.0]];
        deposit(&mut deposits, &[0, 0], &walk, &walker, 4.0, &params);
        let travel = 40.0 / 4.0;
        let dwell_a = walk.stays[1].visit.dwell;
        let dwell_e = walk.stays[2].visit.dwell;
        assert!(dwell_a > 1.0 && dwell_e > 1.0);
        let expected_first = 1.0 / travel + 1.0 / 1.0 + 1.0 / dwell_a;
        let expected_second = 1.0 / travel + 1.0 / dwell_a + 1.0 / dwell_e;
        assert!((deposits[0][0] - expected_first).abs() < 1e-12);
        assert!((deposits[1][0] - expected_second).abs() < 1e-12);
    }

    #[test]
    fn normalise_makes_the_largest_one() {
        let mut pheromone = vec![vec![2.0, 4.0, 1.0], vec![0.5]];
        normalise(&mut pheromone);
        assert_eq!(pheromone, vec![vec![0.5, 1.0, 0.25], vec![1.0]]);
    }
}
