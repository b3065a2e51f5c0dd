//! Ant colony choice rules that know nothing of the domain, shared by `datamule-aco-cluster`
//! (Algorithm 2) and `datamule-aco-dynamic` (Algorithm 5).
//!
//! # Catalogue
//!
//! - [`paper_rule`]: the paper's pseudo-random-proportional rule: with a draw `q > q0` a
//!   uniformly random index, else a proportional one (Eq. 8; Algorithm 5's q0 rule).
//! - [`roulette_subtracting`] / [`roulette_cumulative`]: an index drawn with probability
//!   proportional to its weight. They take the same draw but differ in floating point at the
//!   boundaries (Algorithm 2 subtracts each weight from the target, Algorithm 5 compares the
//!   target with the running sum), so each colony keeps its own and its plans stay the same.
//!
//! # Examples
//!
//! ```
//! use datamule_colony::{paper_rule, roulette_cumulative};
//! use rand::{Rng, SeedableRng};
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
//! let weights = [0.0, 1.0, 0.0];
//! // q0 = 1: always proportional, and only index 1 has weight.
//! let q: f64 = rng.random();
//! assert_eq!(paper_rule(&mut rng, q, 1.0, 3, |rng| roulette_cumulative(rng, &weights)), 1);
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

use rand::{Rng, RngCore};

/// The paper's choice rule among `n` candidates: when `q > q0` (`q` drawn uniformly in
/// `[0, 1)` by the caller), a uniformly random index of `0..n`; otherwise `proportional(rng)`.
///
/// # Examples
/// ```
/// use datamule_colony::paper_rule;
/// use rand::SeedableRng;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// // q0 = 0 and q = 0.5: explore, uniformly.
/// assert!(paper_rule(&mut rng, 0.5, 0.0, 4, |_| unreachable!()) < 4);
/// // q <= q0: exploit.
/// assert_eq!(paper_rule(&mut rng, 0.5, 0.9, 4, |_| 2), 2);
/// ```
pub fn paper_rule<R: RngCore + ?Sized>(
    rng: &mut R,
    q: f64,
    q0: f64,
    n: usize,
    proportional: impl FnOnce(&mut R) -> usize,
) -> usize {
    if q > q0 {
        rng.random_range(0..n)
    } else {
        proportional(rng)
    }
}

/// An index of `weights` drawn with probability proportional to its weight, by subtracting
/// each weight from `u · Σw` until it drops below zero (Algorithm 2's wheel); uniform when the
/// weights sum to zero or overflow. One draw either way.
///
/// # Panics
/// When `weights` is empty.
///
/// # Examples
/// ```
/// use datamule_colony::roulette_subtracting;
/// use rand::SeedableRng;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// assert_eq!(roulette_subtracting(&mut rng, &[0.0, 0.0, 5.0]), 2);
/// ```
pub fn roulette_subtracting<R: RngCore + ?Sized>(rng: &mut R, weights: &[f64]) -> usize {
    let total: f64 = weights.iter().sum();
    if !(total.is_finite() && total > 0.0) {
        return rng.random_range(0..weights.len());
    }
    let mut target = rng.random::<f64>() * total;
    for (index, &weight) in weights.iter().enumerate() {
        target -= weight;
        if target < 0.0 {
            return index;
        }
    }
    weights.len() - 1
}

/// An index of `weights` drawn with probability proportional to its weight, by comparing
/// `u · Σw` with the running sum of the weights (Algorithm 5's wheel); uniform when the
/// weights sum to zero or overflow. One draw either way.
///
/// # Panics
/// When `weights` is empty.
///
/// # Examples
/// ```
/// use datamule_colony::roulette_cumulative;
/// use rand::SeedableRng;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// assert_eq!(roulette_cumulative(&mut rng, &[0.0, 3.0, 0.0]), 1);
/// ```
pub fn roulette_cumulative<R: RngCore + ?Sized>(rng: &mut R, weights: &[f64]) -> usize {
    let total: f64 = weights.iter().sum();
    if !(total.is_finite() && total > 0.0) {
        return rng.random_range(0..weights.len());
    }
    let target = rng.random::<f64>() * total;
    let mut cumulative = 0.0;
    for (index, weight) in weights.iter().enumerate() {
        cumulative += weight;
        if target < cumulative {
            return index;
        }
    }
    weights.len() - 1
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn counts(wheel: fn(&mut ChaCha8Rng, &[f64]) -> usize, weights: &[f64]) -> Vec<usize> {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut counts = vec![0; weights.len()];
        for _ in 0..4000 {
            counts[wheel(&mut rng, weights)] += 1;
        }
        counts
    }

    #[test]
    fn both_roulettes_follow_the_weights() {
        for wheel in [roulette_subtracting, roulette_cumulative] {
            let counts = counts(wheel, &[1.0, 0.0, 3.0]);
            assert_eq!(counts[1], 0);
            let ratio = counts[2] as f64 / counts[0] as f64;
            assert!((ratio - 3.0).abs() < 0.4, "{counts:?}");
        }
    }

    #[test]
    fn zero_or_overflowing_weights_are_uniform() {
        for wheel in [roulette_subtracting, roulette_cumulative] {
            for weights in [[0.0, 0.0], [f64::MAX, f64::MAX]] {
                let counts = counts(wheel, &weights);
                assert!(counts.iter().all(|&c| c > 1800), "{counts:?}");
            }
        }
    }

    #[test]
    fn each_wheel_takes_exactly_one_draw() {
        for wheel in [roulette_subtracting, roulette_cumulative] {
            let mut rng = ChaCha8Rng::seed_from_u64(9);
            let mut reference = rng.clone();
            wheel(&mut rng, &[1.0, 2.0]);
            let _: f64 = reference.random();
            assert_eq!(rng.random::<u64>(), reference.random::<u64>());
        }
    }

    #[test]
    fn the_paper_rule_explores_above_q0_and_exploits_below() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut explored = [0usize; 3];
        for _ in 0..300 {
            explored[paper_rule(&mut rng, 0.8, 0.5, 3, |_| panic!("explores"))] += 1;
        }
        assert!(explored.iter().all(|&c| c > 60), "{explored:?}");
        assert_eq!(paper_rule(&mut rng, 0.5, 0.5, 3, |_| 1), 1);
    }
}

/// The example in the crate's README, run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
