//! The improved preset's local search under the route timer, in parallel (rayon), with the same
//! result for every thread count.
//!
//! The starts are searched in parallel, then the perturbation rounds ([`ROUND_BATCH`] at a
//! time, each from the same best routes with its own random stream, the larger and the
//! smaller kick in turn), each search on a fork of the timer with its own stay count, reduced
//! in a fixed order (ties keep the earlier). Route costs computed by earlier searches are reused
//! ([`KnownCosts`]). What comes out is not one team but the [`BestTeams`]: the few best distinct
//! teams seen, best first, which the pipeline plans and separates before choosing
//! ([`super::search`]).

use datamule_aco_cluster::iterated::{lexicographic_less, perturb, sorted_costs};
use datamule_aco_cluster::{Screen, improve_routes_screened};
use datamule_aco_dynamic::RouteTimer;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use crate::error::PlanError;
use crate::preset::{ROUND_BATCH, kick};

/// Mixed into the seed of the perturbations so they do not replay the colony's draws.
const PERTURBATION_SEED: u64 = 0x1e50_a7c0_ffee_d00d;

/// What bounds and seeds one [`iterated_search`].
pub(crate) struct Settings<'a> {
    /// Stays each start may compute, and all the perturbation rounds together.
    pub budget: u64,
    /// Perturbation rounds at most.
    pub perturbations: usize,
    /// The seed of the perturbations.
    pub seed: u64,
    /// How many distinct teams to keep (at least 1).
    pub finalists: usize,
    /// The searches' [`Screen`] (its margin in seconds), `None` for none; the last search,
    /// from the best team, runs without it.
    pub screen: Option<Screen<'a>>,
}

/// Searches from every start (made from `starts` by `routes_of`, in parallel), then perturbs
/// and searches again, then searches once more from the best team without the screen (so no
/// move the screen skipped is left there); returns the [`BestTeams`]' teams, best first (at
/// least one).
///
/// # Errors
/// The first start (in order) that `routes_of` fails to make.
pub(crate) fn iterated_search<'a, S: Send>(
    timer: &mut RouteTimer<'a>,
    starts: Vec<S>,
    routes_of: impl Fn(S) -> Result<Vec<Vec<usize>>, PlanError> + Sync,
    neighbours: &[Vec<usize>],
    settings: &Settings<'_>,
    progress: &(dyn Fn(u32) + Sync),
) -> Result<Vec<Vec<Vec<usize>>>, PlanError> {
    let budget = settings.budget;
    let reporter = Reporter::new(budget, timer.stays(), progress);
    let mut known = KnownCosts::default();
    let mut finalists = BestTeams::new(settings.finalists);
    let searched: Vec<Result<Searched<'_>, PlanError>> = starts
        .into_par_iter()
        .map(|start| {
            let routes = routes_of(start)?;
            let search = LocalSearch {
                neighbours,
                limit: budget,
                reporter: &reporter,
                screen: settings.screen,
            };
            Ok(search.from(timer, &known, routes))
        })
        .collect();
    let searched = searched.into_iter().collect::<Result<Vec<_>, _>>()?;
    for candidate in &searched {
        finalists.offer(&candidate.routes, &candidate.key);
    }
    absorb_all(timer, &mut known, searched);
    let mut round = 0;
    while round < settings.perturbations && timer.stays() < budget {
        let batch = ROUND_BATCH.min(settings.perturbations - round);
        let limit = (budget - timer.stays()) / batch as u64;
        let (routes, key) = finalists
            .best()
            .expect("the first start is always searched");
        let searched: Vec<Searched<'_>> = (round..round + batch)
            .into_par_iter()
            .map(|round| {
                let mut candidate = routes.clone();
                let mut rng = ChaCha8Rng::seed_from_u64(settings.seed ^ PERTURBATION_SEED);
                rng.set_stream(round as u64);
                perturb(&mut candidate, &key.1, neighbours, kick(round), &mut rng);
                let search = LocalSearch {
                    neighbours,
                    limit,
                    reporter: &reporter,
                    screen: settings.screen,
                };
                search.from(timer, &known, candidate)
            })
            .collect();
        for candidate in &searched {
            finalists.offer(&candidate.routes, &candidate.key);
        }
        absorb_all(timer, &mut known, searched);
        round += batch;
    }
    if settings.screen.is_some() {
        // Whatever the rounds left of the budget, and a tenth of it at least.
        let (routes, _) = finalists
            .best()
            .expect("the first start is always searched");
        let search = LocalSearch {
            neighbours,
            limit: budget.saturating_sub(timer.stays()).max(budget / 10),
            reporter: &reporter,
            screen: None,
        };
        let polished = search.from(timer, &known, routes);
        finalists.offer(&polished.routes, &polished.key);
        absorb_all(timer, &mut known, vec![polished]);
    }
    reporter.finish();
    Ok(finalists
        .teams
        .into_iter()
        .map(|(routes, _)| routes)
        .collect())
}

/// [`sorted_costs`]' key: the route costs sorted from the largest, and per route its cost.
type CostKey = (Vec<f64>, Vec<f64>);

/// The best distinct teams seen, by [`lexicographic_less`] on their keys, the earlier one first
/// on ties; at most `keep` of them.
struct BestTeams {
    keep: usize,
    teams: Vec<(Vec<Vec<usize>>, CostKey)>,
}

impl BestTeams {
    fn new(keep: usize) -> Self {
        BestTeams {
            keep: keep.max(1),
            teams: Vec::new(),
        }
    }

    /// The best team and its key.
    fn best(&self) -> Option<(Vec<Vec<usize>>, CostKey)> {
        self.teams.first().cloned()
    }

    /// Keeps `routes` if it is not kept yet and among the `keep` best.
    fn offer(&mut self, routes: &[Vec<usize>], key: &CostKey) {
        if self.teams.iter().any(|(kept, _)| kept == routes) {
            return;
        }
        let at = self
            .teams
            .iter()
            .position(|(_, kept)| lexicographic_less(&key.0, &kept.0))
            .unwrap_or(self.teams.len());
        if at < self.keep {
            self.teams.insert(at, (routes.to_vec(), key.clone()));
            self.teams.truncate(self.keep);
        }
    }
}

/// One searched candidate, the fork of the timer that searched it (its stays and legs) and
/// the route costs it computed.
struct Searched<'a> {
    routes: Vec<Vec<usize>>,
    key: CostKey,
    timer: RouteTimer<'a>,
    costs: RouteCosts,
}

/// The route costs computed so far, by [`route_key`]: a route's cost is a function of the
/// route alone, so a search asks the timer only for routes no earlier search has timed (a
/// perturbation round re-checks mostly unchanged routes). A search reads the costs known when
/// it started and its own, never a parallel search's, so its work stays deterministic.
type KnownCosts = Arc<RouteCosts>;

/// Route costs by [`route_key`].
type RouteCosts = HashMap<u128, f64, BuildHasherDefault<KeyHasher>>;

/// The hasher of [`RouteCosts`]: a [`route_key`] is already a hash, so it folds the key's
/// halves instead of hashing them again.
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &byte in bytes {
            self.0 = self.0.rotate_left(8) ^ u64::from(byte);
        }
    }

    fn write_u128(&mut self, key: u128) {
        self.0 = (key as u64) ^ ((key >> 64) as u64);
    }
}

/// A 128-bit fingerprint of a route (two multiplicative hashes), the key of [`KnownCosts`].
fn route_key(route: &[usize]) -> u128 {
    let (mut a, mut b) = (0x243f_6a88_85a3_08d3_u64, 0x1319_8a2e_0370_7344_u64);
    for &node in route {
        let node = node as u64;
        a = (a.rotate_left(5) ^ node).wrapping_mul(0x517c_c1b7_2722_0a95);
        b = (b.rotate_left(7) ^ node).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
    (u128::from(a) << 64) | u128::from(b ^ route.len() as u64)
}

/// One local search: its neighbour lists, the stays its fork of the timer may compute (after
/// which every new candidate is rejected), where it reports them, and its screen.
struct LocalSearch<'s> {
    neighbours: &'s [Vec<usize>],
    limit: u64,
    reporter: &'s Reporter<'s>,
    screen: Option<Screen<'s>>,
}

impl LocalSearch<'_> {
    /// Local search from `routes` under a fork of `timer`, reading `known` costs first.
    fn from<'a>(
        &self,
        timer: &RouteTimer<'a>,
        known: &KnownCosts,
        mut routes: Vec<Vec<usize>>,
    ) -> Searched<'a> {
        let LocalSearch {
            neighbours,
            limit,
            reporter,
            screen,
        } = *self;
        let mut fork = timer.fork();
        let mut costs = RouteCosts::default();
        let mut cost = |route: &[usize], fork: &mut RouteTimer<'a>, limited: bool| {
            let key = route_key(route);
            if let Some(&cost) = known.get(&key).or_else(|| costs.get(&key)) {
                return cost;
            }
            if limited && fork.stays() >= limit {
                return f64::INFINITY;
            }
            let before = fork.stays();
            let cost = fork.cost(route);
            reporter.spent(fork.stays() - before);
            costs.insert(key, cost);
            cost
        };
        improve_routes_screened(
            &mut routes,
            neighbours,
            |route| cost(route, &mut fork, true),
            screen,
        );
        let key = sorted_costs(&routes, |route| cost(route, &mut fork, false));
        Searched {
            routes,
            key,
            timer: fork,
            costs,
        }
    }
}

/// Tells a progress callback the share of the stay budget spent by every search together, in
/// permille, rising (the searches run in parallel, so the lock keeps the calls in order).
struct Reporter<'p> {
    budget: u64,
    spent: AtomicU64,
    reported: Mutex<u32>,
    last: AtomicU32,
    progress: &'p (dyn Fn(u32) + Sync),
}

impl<'p> Reporter<'p> {
    fn new(budget: u64, spent: u64, progress: &'p (dyn Fn(u32) + Sync)) -> Self {
        Reporter {
            budget: budget.max(1),
            spent: AtomicU64::new(spent),
            reported: Mutex::new(0),
            last: AtomicU32::new(0),
            progress,
        }
    }

    /// Counts `stays` more and reports a new permille.
    fn spent(&self, stays: u64) {
        let spent = self.spent.fetch_add(stays, Ordering::Relaxed) + stays;
        self.report((spent.min(self.budget) * 1000 / self.budget) as u32);
    }

    /// Reports 1000: the search has ended, whatever it spent.
    fn finish(&self) {
        self.report(1000);
    }

    /// Reports `permille` if it is higher than the last report.
    fn report(&self, permille: u32) {
        if permille <= self.last.load(Ordering::Relaxed) {
            return;
        }
        let mut reported = self.reported.lock().unwrap_or_else(PoisonError::into_inner);
        if permille > *reported {
            *reported = permille;
            self.last.store(permille, Ordering::Relaxed);
            (self.progress)(permille);
        }
    }
}

/// Takes the searches' timers and costs back into `timer` and `known`, in order.
fn absorb_all<'a>(timer: &mut RouteTimer<'a>, known: &mut KnownCosts, searched: Vec<Searched<'a>>) {
    let mut costs = Vec::with_capacity(searched.len());
    for candidate in searched {
        timer.absorb(candidate.timer);
        costs.push(candidate.costs);
    }
    // Every search's handle on `known` is gone: this does not copy the map.
    let known = Arc::make_mut(known);
    for costs in costs {
        known.extend(costs);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(costs: &[f64]) -> CostKey {
        let mut sorted = costs.to_vec();
        sorted.sort_by(|a, b| b.total_cmp(a));
        (sorted, costs.to_vec())
    }

    #[test]
    fn best_teams_keep_the_best_distinct_teams_in_order() {
        let (a, b, c, d) = (
            vec![vec![0, 1]],
            vec![vec![0, 2]],
            vec![vec![0, 3]],
            vec![vec![0, 4]],
        );
        let mut finalists = BestTeams::new(2);
        finalists.offer(&a, &key(&[5.0]));
        finalists.offer(&b, &key(&[3.0]));
        // A team already kept is not kept twice.
        finalists.offer(&b, &key(&[3.0]));
        // A tie goes after the team kept first.
        finalists.offer(&c, &key(&[3.0]));
        finalists.offer(&d, &key(&[9.0]));
        let teams: Vec<_> = finalists.teams.iter().map(|(t, _)| t.clone()).collect();
        assert_eq!(teams, vec![b.clone(), c]);
        assert_eq!(finalists.best().map(|(t, _)| t), Some(b));
        assert_eq!(BestTeams::new(0).keep, 1);
    }

    #[test]
    fn route_keys_tell_orders_and_lengths_apart() {
        assert_ne!(route_key(&[0, 1, 2, 9]), route_key(&[0, 2, 1, 9]));
        assert_ne!(route_key(&[0, 1, 9]), route_key(&[0, 1, 9, 9]));
        assert_eq!(route_key(&[0, 1, 9]), route_key(&[0, 1, 9]));
    }
}
