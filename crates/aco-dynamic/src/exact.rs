//! The exact choice: depth-first branch and bound over the legs.

use crate::DynamicError;
use crate::aco::Solution;
use crate::walk::{WalkError, Walker, arrival_after};

/// The result of the branch and bound.
pub(crate) enum ExactOutcome {
    /// The search completed: this choice is optimal.
    Optimal(Solution),
    /// The budget ran out; the best choice found so far, if any.
    Exhausted(Option<Solution>),
}

/// Finds the choice of alternatives with the smallest `t_full`, evaluating at most `budget`
/// stays on circles (`None`: no limit).
///
/// # Algorithm
/// Depth-first over the legs, alternatives in increasing length. On reaching circle `j` at
/// time `t`, the branch is pruned when
/// `t + g_j / r1 + Σ_{later legs} min length / v + Σ_{later sensors} g / r1 + (Σ g) / r1`
/// is not below the best `t_full` found so far. The bound is valid because on-circle travel,
/// loops and transfers take non-negative time, no alternative of a leg is shorter than its
/// shortest one, and no rate exceeds the base rate `r1`. Ties keep the first choice found.
pub(crate) fn solve_exact(
    walker: &Walker<'_>,
    budget: Option<u64>,
) -> Result<ExactOutcome, DynamicError> {
    let legs = walker.legs();
    let problem = walker.problem();
    let orders: Vec<Vec<usize>> = legs
        .iter()
        .map(|leg| {
            let mut order: Vec<usize> = (0..leg.len()).collect();
            order.sort_by(|&a, &b| leg[a].length.total_cmp(&leg[b].length).then(a.cmp(&b)));
            order
        })
        .collect();
    let base_rate = problem.rates.base_rate();
    let bounds: Vec<f64> = (0..legs.len())
        .map(|circle| {
            let own = if circle == 0 {
                0.0
            } else {
                problem.stops[circle - 1].data_bytes / base_rate
            };
            own + walker.remaining_bound(circle)
        })
        .collect();
    let mut search = Search {
        walker,
        orders: &orders,
        bounds: &bounds,
        choice: vec![0; legs.len()],
        best_time: f64::INFINITY,
        best_choice: None,
        first_infeasible: None,
        budget,
        stays: 0,
        exhausted: false,
    };
    search.descend(0, problem.start.start_angle, 0.0)?;
    let best = match search.best_choice {
        Some(choice) => {
            let walk = walker.walk(&choice).map_err(|error| match error {
                WalkError::Infeasible(error) | WalkError::Fatal(error) => error,
            })?;
            Some(Solution { choice, walk })
        }
        None => None,
    };
    match (best, search.exhausted) {
        (best, true) => Ok(ExactOutcome::Exhausted(best)),
        (Some(best), false) => Ok(ExactOutcome::Optimal(best)),
        (None, false) => Err(search
            .first_infeasible
            .unwrap_or(DynamicError::InvalidParameter {
                what: "legs",
                value: 0.0,
            })),
    }
}

struct Search<'a, 'w> {
    walker: &'a Walker<'w>,
    orders: &'a [Vec<usize>],
    bounds: &'a [f64],
    choice: Vec<usize>,
    best_time: f64,
    best_choice: Option<Vec<usize>>,
    first_infeasible: Option<DynamicError>,
    budget: Option<u64>,
    stays: u64,
    exhausted: bool,
}

impl Search<'_, '_> {
    /// Explores every alternative of leg `leg`, the robot having joined circle `leg` at
    /// `angle` at `time` (the start angle at 0 for the start circle).
    fn descend(&mut self, leg: usize, angle: f64, time: f64) -> Result<(), DynamicError> {
        let legs = self.walker.legs();
        let speed = self.walker.problem().speed;
        for &index in &self.orders[leg] {
            if self.budget.is_some_and(|budget| self.stays >= budget) {
                self.exhausted = true;
                return Ok(());
            }
            self.stays += 1;
            let alternative = &legs[leg][index];
            let stay = if leg == 0 {
                self.walker.start_stay(alternative.depart_angle)
            } else {
                self.walker
                    .sensor_stay(leg - 1, angle, time, alternative.depart_angle)
            };
            let stay = match stay {
                Ok(stay) => stay,
                Err(WalkError::Infeasible(error)) => {
                    self.first_infeasible.get_or_insert(error);
                    // The stay does not depend on the alternative's geometry except through
                    // the departure angle, but the distance is the same for every departure:
                    // no alternative of this leg can help.
                    return Ok(());
                }
                Err(WalkError::Fatal(error)) => return Err(error),
            };
            self.choice[leg] = index;
            let estimate = self.walker.problem().buffer_estimate;
            let arrival = arrival_after(&stay, alternative.length, speed, estimate);
            if leg + 1 == legs.len() {
                match self.walker.end_stay(alternative.arrive_angle, arrival) {
                    Ok(end) => {
                        if end.visit.departure_time < self.best_time {
                            self.best_time = end.visit.departure_time;
                            self.best_choice = Some(self.choice.clone());
                        }
                    }
                    Err(WalkError::Infeasible(error)) => {
                        self.first_infeasible.get_or_insert(error);
                    }
                    Err(WalkError::Fatal(error)) => return Err(error),
                }
            } else if arrival + self.bounds[leg + 1] < self.best_time {
                self.descend(leg + 1, alternative.arrive_angle, arrival)?;
            }
        }
        Ok(())
    }
}
