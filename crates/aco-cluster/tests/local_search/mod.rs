//! The min-max local search with a custom cost closure.

use datamule_aco_cluster::{Screen, improve_routes, improve_routes_screened};
use proptest::prelude::*;

fn euclid(points: &[[f64; 2]]) -> impl Fn(&[usize]) -> f64 + '_ {
    move |route: &[usize]| {
        route
            .windows(2)
            .map(|p| (points[p[0]][0] - points[p[1]][0]).hypot(points[p[0]][1] - points[p[1]][1]))
            .sum()
    }
}

fn all_neighbours(n: usize) -> Vec<Vec<usize>> {
    (0..n)
        .map(|i| (1..n).filter(|&j| j != i).collect())
        .collect()
}

proptest! {
    #![proptest_config(datamule_testkit::proptest_config(64))]

    /// The search keeps every interior node exactly once, keeps first and last nodes, never empties
    /// a route, never raises the max, and reports the true max.
    #[test]
    fn keeps_nodes_and_never_worsens(points in proptest::collection::vec((0.0f64..100.0, 0.0f64..100.0), 4..30), k in 1usize..5, seed in any::<u64>()) {
        let points: Vec<[f64; 2]> = points.into_iter().map(|(x, y)| [x, y]).collect();
        let n = points.len();
        prop_assume!(k < n);
        // Node 0 is the depot; deal cities 1..n round-robin from a seed-dependent offset.
        let mut routes: Vec<Vec<usize>> = vec![vec![0]; k];
        for (idx, city) in (1..n).enumerate() {
            routes[(idx + seed as usize) % k].push(city);
        }
        prop_assume!(routes.iter().all(|r| r.len() >= 2));
        for r in routes.iter_mut() { r.push(0); }
        let cost = euclid(&points);
        let before = routes.iter().map(|r| cost(r)).fold(0.0, f64::max);
        let after = improve_routes(&mut routes, &all_neighbours(n), &cost);
        prop_assert!(after <= before + 1e-9);
        prop_assert!((after - routes.iter().map(|r| cost(r)).fold(0.0, f64::max)).abs() < 1e-9);
        let mut interior: Vec<usize> = routes.iter().flat_map(|r| r[1..r.len() - 1].to_vec()).collect();
        interior.sort();
        prop_assert_eq!(interior, (1..n).collect::<Vec<_>>());
        for r in &routes {
            prop_assert!(r.len() >= 3);
            prop_assert_eq!(r[0], 0);
            prop_assert_eq!(r[r.len() - 1], 0);
        }
    }
}

/// `k` routes from the depot 0 and back, cities `1..n` dealt in turn.
fn dealt(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut routes = vec![vec![0]; k];
    for city in 1..n {
        routes[city % k].push(city);
    }
    for route in &mut routes {
        route.push(0);
    }
    routes
}

/// Each node's `count` nearest other cities (node 0 is the depot, never a neighbour).
fn nearest_neighbours(points: &[[f64; 2]], count: usize) -> Vec<Vec<usize>> {
    let distance =
        |a: usize, b: usize| (points[a][0] - points[b][0]).hypot(points[a][1] - points[b][1]);
    (0..points.len())
        .map(|i| {
            let mut others: Vec<usize> = (1..points.len()).filter(|&j| j != i).collect();
            others.sort_by(|&a, &b| distance(i, a).total_cmp(&distance(i, b)));
            others.truncate(count);
            others
        })
        .collect()
}

proptest! {
    #![proptest_config(datamule_testkit::proptest_config(64))]

    /// What the search returns is a local optimum of its whole neighbourhood: a second search,
    /// which starts by trying every move of every node, changes nothing. The search's re-checks
    /// skip nodes and routes none of whose moves can have changed; a wrong skip would leave a
    /// move for the second search to find.
    #[test]
    fn the_result_is_a_local_optimum_of_every_move(points in proptest::collection::vec((0.0f64..100.0, 0.0f64..100.0), 6..40), k in 2usize..6, count in 2usize..6) {
        let points: Vec<[f64; 2]> = points.into_iter().map(|(x, y)| [x, y]).collect();
        let n = points.len();
        prop_assume!(2 * k < n);
        let mut routes = dealt(n, k);
        let neighbours = nearest_neighbours(&points, count);
        let cost = euclid(&points);
        improve_routes(&mut routes, &neighbours, &cost);
        let mut again = routes.clone();
        improve_routes(&mut again, &neighbours, &cost);
        prop_assert_eq!(again, routes);
    }
}

proptest! {
    #![proptest_config(datamule_testkit::proptest_config(64))]

    /// A screen whose estimate is the cost itself skips only moves that could not win, so the
    /// search ends where the unscreened one does, with fewer cost evaluations; an infinite
    /// margin skips nothing; a screen that lets nothing through changes nothing.
    #[test]
    fn a_screen_skips_only_what_its_estimate_rules_out(points in proptest::collection::vec((0.0f64..100.0, 0.0f64..100.0), 6..30), k in 2usize..5) {
        let points: Vec<[f64; 2]> = points.into_iter().map(|(x, y)| [x, y]).collect();
        let n = points.len();
        prop_assume!(2 * k < n);
        let start = dealt(n, k);
        let neighbours = nearest_neighbours(&points, 5);
        let cost = euclid(&points);
        let run = |screen: Option<Screen<'_>>| {
            let mut calls = 0;
            let mut routes = start.clone();
            let counted = |route: &[usize]| { calls += 1; cost(route) };
            improve_routes_screened(&mut routes, &neighbours, counted, screen);
            (routes, calls)
        };
        let (plain, plain_calls) = run(None);
        let (exact, exact_calls) = run(Some(Screen { estimate: &cost, margin: 0.0 }));
        prop_assert_eq!(&exact, &plain);
        prop_assert!(exact_calls <= plain_calls);
        let (open, open_calls) = run(Some(Screen { estimate: &cost, margin: f64::INFINITY }));
        prop_assert_eq!((&open, open_calls), (&plain, plain_calls));
        let (shut, shut_calls) = run(Some(Screen { estimate: &|_: &[usize]| 0.0, margin: -1.0 }));
        prop_assert_eq!((shut, shut_calls), (start.clone(), k));
    }
}

#[test]
fn balances_two_routes_on_a_symmetric_star() {
    // Depot at the origin, four cities at distance 1 on the axes: the optimum gives each of two
    // salesmen two adjacent cities, longest tour 2 + √2.
    let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];
    let mut routes = vec![vec![0, 1, 3, 2, 0], vec![0, 4, 0]];
    let longest = improve_routes(&mut routes, &all_neighbours(5), euclid(&points));
    assert!(
        (longest - (2.0 + 2f64.sqrt())).abs() < 1e-12,
        "{longest} {routes:?}"
    );
}

#[test]
fn custom_cost_closure_is_respected() {
    // A cost that counts only the number of interior nodes: the search must balance the counts.
    let count = |r: &[usize]| (r.len() - 2) as f64;
    let mut routes = vec![vec![0, 1, 2, 3, 4, 5, 0], vec![0, 6, 0], vec![0, 7, 0]];
    let longest = improve_routes(&mut routes, &all_neighbours(8), count);
    assert_eq!(longest, 3.0);
}
