//! Pieces of an iterated local search over routes under any route cost: the descent on a
//! matrix, the random kick, and the comparison of two sets of routes (beyond the paper).

use rand::Rng;

use crate::{DistanceMatrix, improve_routes};

/// Improves `routes` by [`improve_routes`] for the min-max of the routes' matrix costs (sums
/// of the entries along each route, [`matrix_route_cost`]).
///
/// # Examples
/// ```
/// use datamule_aco_cluster::{DistanceMatrix, iterated::{matrix_descent, matrix_route_cost}};
/// // Start 0 and end 3 at x = 0 and 3; sensors 1, 2 at x = 2, 1: the descent reorders them.
/// let matrix = DistanceMatrix::from_points(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [3.0, 0.0]])?;
/// let mut routes = vec![vec![0, 1, 2, 3]];
/// matrix_descent(&mut routes, &[vec![2], vec![1], vec![1], vec![2]], &matrix);
/// assert_eq!(routes[0], vec![0, 2, 1, 3]);
/// assert_eq!(matrix_route_cost(&matrix, &routes[0]), 3.0);
/// # Ok::<(), datamule_aco_cluster::ClusterError>(())
/// ```
pub fn matrix_descent(
    routes: &mut [Vec<usize>],
    neighbours: &[Vec<usize>],
    matrix: &DistanceMatrix,
) {
    improve_routes(routes, neighbours, |route| matrix_route_cost(matrix, route));
}

/// The sum of `matrix`'s entries along `route`.
pub fn matrix_route_cost(matrix: &DistanceMatrix, route: &[usize]) -> f64 {
    route
        .windows(2)
        .map(|pair| matrix.get(pair[0], pair[1]))
        .sum()
}

/// The route costs sorted from the largest down, and the unsorted costs.
///
/// # Examples
/// ```
/// use datamule_aco_cluster::iterated::sorted_costs;
/// let routes = vec![vec![0, 2, 4], vec![1, 3, 4]];
/// let (sorted, costs) = sorted_costs(&routes, |route| route[1] as f64);
/// assert_eq!((sorted, costs), (vec![3.0, 2.0], vec![2.0, 3.0]));
/// ```
pub fn sorted_costs(
    routes: &[Vec<usize>],
    mut route_cost: impl FnMut(&[usize]) -> f64,
) -> (Vec<f64>, Vec<f64>) {
    let costs: Vec<f64> = routes.iter().map(|route| route_cost(route)).collect();
    let mut sorted = costs.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    (sorted, costs)
}

/// Whether `a` is lexicographically smaller than `b` by more than a relative `1e-9` (compare
/// [`sorted_costs`] keys: the longest route first, then the next).
///
/// # Examples
/// ```
/// use datamule_aco_cluster::iterated::lexicographic_less;
/// assert!(lexicographic_less(&[5.0, 1.0], &[5.0, 2.0]));
/// // Differences within the relative tolerance do not count.
/// assert!(!lexicographic_less(&[5.0, 1.0], &[5.0 * (1.0 + 1e-12), 1.0]));
/// assert!(!lexicographic_less(&[6.0, 0.0], &[5.0, 9.0]));
/// ```
pub fn lexicographic_less(a: &[f64], b: &[f64]) -> bool {
    for (x, y) in a.iter().zip(b) {
        if *x < *y * (1.0 - 1e-9) {
            return true;
        }
        if *x > *y * (1.0 + 1e-9) {
            return false;
        }
    }
    false
}

/// How much a random kick of [`perturb`] changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kick {
    /// A segment of one to three nodes leaves the costliest route for the route of one of its
    /// first node's neighbours (after that neighbour).
    Segment,
    /// The segment move, and two random nodes of two random routes swap (with three routes or
    /// more): a larger kick, which the local search repairs less often.
    SegmentAndSwap,
}

/// A random kick of the given size ([`Kick`]). Every route keeps at least one interior node.
/// `costs` are the routes' costs (the second part of [`sorted_costs`]), `neighbours` as
/// [`crate::neighbour_lists`].
///
/// # Examples
/// ```
/// use datamule_aco_cluster::iterated::{Kick, perturb};
/// use rand::SeedableRng;
/// let mut routes = vec![vec![0, 3, 4, 5, 6, 9], vec![1, 7, 9], vec![2, 8, 9]];
/// let neighbours = vec![vec![]; 10];
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// perturb(&mut routes, &[4.0, 1.0, 1.0], &neighbours, Kick::SegmentAndSwap, &mut rng);
/// let mut interior: Vec<usize> = routes.iter().flat_map(|r| r[1..r.len() - 1].to_vec()).collect();
/// interior.sort_unstable();
/// assert_eq!(interior, vec![3, 4, 5, 6, 7, 8]);
/// assert!(routes[0].len() < 6, "a segment left the costliest route");
/// ```
pub fn perturb(
    routes: &mut [Vec<usize>],
    costs: &[f64],
    neighbours: &[Vec<usize>],
    kick: Kick,
    rng: &mut impl Rng,
) {
    let Some(worst) = (0..routes.len()).max_by(|&a, &b| costs[a].total_cmp(&costs[b])) else {
        return;
    };
    let interior = routes[worst].len() - 2;
    if routes.len() > 1 && interior >= 2 {
        let length = rng.random_range(1..=3usize.min(interior - 1));
        let first = rng.random_range(1..=interior + 1 - length);
        let segment: Vec<usize> = routes[worst].drain(first..first + length).collect();
        let targets: Vec<(usize, usize)> = neighbours[segment[0]]
            .iter()
            .filter_map(|&w| locate(routes, w))
            .filter(|&(route, _)| route != worst)
            .collect();
        let (route, position) = if targets.is_empty() {
            let mut other = rng.random_range(0..routes.len() - 1);
            if other >= worst {
                other += 1;
            }
            let position = rng.random_range(0..routes[other].len() - 2);
            (other, position)
        } else {
            targets[rng.random_range(0..targets.len())]
        };
        let at = position + 1;
        routes[route].splice(at..at, segment);
    }
    if kick == Kick::SegmentAndSwap && routes.len() > 2 {
        let a = rng.random_range(0..routes.len());
        let mut b = rng.random_range(0..routes.len() - 1);
        if b >= a {
            b += 1;
        }
        let i = rng.random_range(1..routes[a].len() - 1);
        let j = rng.random_range(1..routes[b].len() - 1);
        let (x, y) = (routes[a][i], routes[b][j]);
        routes[a][i] = y;
        routes[b][j] = x;
    }
}

/// The route and position of `node` (a sensor) among the routes' interiors.
fn locate(routes: &[Vec<usize>], node: usize) -> Option<(usize, usize)> {
    routes.iter().enumerate().find_map(|(r, route)| {
        route[1..route.len() - 1]
            .iter()
            .position(|&n| n == node)
            .map(|p| (r, p + 1))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// `k` starts, `n` sensors and one end at random points of a 100 m square.
    fn matrix(k: usize, n: usize, seed: u64) -> DistanceMatrix {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let points: Vec<[f64; 2]> = (0..k + n + 1)
            .map(|_| [rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)])
            .collect();
        DistanceMatrix::from_points(&points).expect("finite points")
    }

    /// Every node's other nodes by distance, the nearest `count`.
    fn nearest(matrix: &DistanceMatrix, count: usize) -> Vec<Vec<usize>> {
        (0..matrix.size())
            .map(|i| {
                let mut others: Vec<usize> = (0..matrix.size()).filter(|&j| j != i).collect();
                others.sort_by(|&a, &b| matrix.get(i, a).total_cmp(&matrix.get(i, b)));
                others.truncate(count);
                others
            })
            .collect()
    }

    /// The sensors dealt round-robin in index order: a poor start.
    fn round_robin(k: usize, n: usize) -> Vec<Vec<usize>> {
        let end = k + n;
        (0..k)
            .map(|agent| {
                std::iter::once(agent)
                    .chain((k + agent..end).step_by(k))
                    .chain(std::iter::once(end))
                    .collect()
            })
            .collect()
    }

    fn interior(routes: &[Vec<usize>]) -> Vec<usize> {
        let mut seen: Vec<usize> = routes
            .iter()
            .flat_map(|r| r[1..r.len() - 1].iter().copied())
            .collect();
        seen.sort_unstable();
        seen
    }

    #[test]
    fn the_matrix_descent_keeps_the_nodes_and_lowers_the_longest_route() {
        let (k, n) = (3, 30);
        let matrix = matrix(k, n, 9);
        let mut routes = round_robin(k, n);
        let longest = |routes: &[Vec<usize>]| {
            routes
                .iter()
                .map(|r| matrix_route_cost(&matrix, r))
                .fold(0.0, f64::max)
        };
        let before = longest(&routes);
        matrix_descent(&mut routes, &nearest(&matrix, 8), &matrix);
        assert!(
            longest(&routes) < before,
            "{} >= {before}",
            longest(&routes)
        );
        assert_eq!(interior(&routes), (k..k + n).collect::<Vec<_>>());
        for (agent, route) in routes.iter().enumerate() {
            assert_eq!((route[0], route[route.len() - 1]), (agent, k + n));
        }
    }

    #[test]
    fn a_perturbation_keeps_every_sensor_and_every_route_non_empty() {
        let (k, n) = (4, 12);
        let matrix = matrix(k, n, 3);
        let neighbours = nearest(&matrix, 5);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut routes = round_robin(k, n);
        let mut changed = 0;
        for _ in 0..50 {
            let before = routes.clone();
            let (_, costs) = sorted_costs(&routes, |r| matrix_route_cost(&matrix, r));
            perturb(
                &mut routes,
                &costs,
                &neighbours,
                Kick::SegmentAndSwap,
                &mut rng,
            );
            assert_eq!(interior(&routes), (k..k + n).collect::<Vec<_>>());
            assert!(routes.iter().all(|r| r.len() >= 3), "{routes:?}");
            for (agent, route) in routes.iter().enumerate() {
                assert_eq!((route[0], route[route.len() - 1]), (agent, k + n));
            }
            changed += usize::from(routes != before);
        }
        assert!(changed > 40, "only {changed} kicks changed the routes");
    }

    /// A segment kick changes the costliest route and one other; the larger kick, with its
    /// swap, often changes a third.
    #[test]
    fn a_segment_kick_changes_only_the_costliest_route_and_one_other() {
        let (k, n) = (4, 16);
        let matrix = matrix(k, n, 7);
        let neighbours = nearest(&matrix, 5);
        let routes = round_robin(k, n);
        let (_, costs) = sorted_costs(&routes, |r| matrix_route_cost(&matrix, r));
        let worst = (0..k).max_by(|&a, &b| costs[a].total_cmp(&costs[b]));
        let changed = |kick: Kick, seed: u64| {
            let mut kicked = routes.clone();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            perturb(&mut kicked, &costs, &neighbours, kick, &mut rng);
            assert_eq!(interior(&kicked), (k..k + n).collect::<Vec<_>>());
            (0..k)
                .filter(|&r| kicked[r] != routes[r])
                .collect::<Vec<_>>()
        };
        let mut three = 0;
        for seed in 0..40 {
            let small = changed(Kick::Segment, seed);
            assert_eq!(small.len(), 2, "seed {seed}: {small:?}");
            assert!(small.contains(&worst.expect("routes")), "seed {seed}");
            three += usize::from(changed(Kick::SegmentAndSwap, seed).len() > 2);
        }
        assert!(
            three > 10,
            "only {three} larger kicks changed a third route"
        );
    }

    #[test]
    fn lexicographic_order_decides_on_the_first_clear_difference() {
        assert!(lexicographic_less(&[3.0, 9.0], &[4.0, 0.0]));
        assert!(!lexicographic_less(&[4.0, 0.0], &[3.0, 9.0]));
        assert!(!lexicographic_less(&[3.0, 1.0], &[3.0, 1.0]));
        assert!(lexicographic_less(&[3.0, 1.0], &[3.0 * (1.0 + 1e-12), 2.0]));
    }
}
