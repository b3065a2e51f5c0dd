//! Min-max local search over k routes (beyond the paper): 2-opt and or-opt inside a route,
//! relocate, swap, cross-exchange and 2-opt* (tail exchange) between routes.
//!
//! The search sees a route only through a cost closure, so any per-route cost works (the paper's
//! J_s, a plain tour length, an obstacle-aware length). Moves are restricted to neighbour lists: a
//! move is tried only if it puts a node next to one of its listed neighbours.

use crate::cost::{RouteCoster, route_cost, sensor_filter};
use crate::problem::ClusterProblem;

/// Relative tolerance under which a cost change does not count as an improvement.
pub const IMPROVEMENT_TOLERANCE: f64 = 1e-10;

/// The longest segment moved by or-opt, relocate and cross-exchange.
pub const MAX_SEGMENT: usize = 3;

/// Number of nearest neighbours per node used by [`improve`].
pub const DEFAULT_NEIGHBOURS: usize = 12;

/// Improves `routes` for the lexicographic objective (max route cost, then the sorted costs below
/// it) until no move helps, and returns the new max route cost.
///
/// # Parameters
///
/// * `routes`: each `[first, interior…, last]`; first and last stay fixed, interior nodes move
///   between routes; every route keeps at least one interior node. Interior nodes must be distinct
///   and `< neighbours.len()`.
/// * `neighbours`: for each node, the nodes a move may place it next to (nearest first is best).
/// * `route_cost`: the cost of one route (the whole slice, first and last included).
///
/// # Algorithm
///
/// Repeat until a full pass finds nothing: for each route, 2-opt (reverse a segment so a node
/// meets a neighbour) and or-opt (move a segment of ≤ 3 nodes next to a neighbour), accepted when
/// the route's cost drops; then for each node u and each neighbour w in another route, relocate a
/// segment starting at u next to w (both orientations), exchange it with a segment next to w
/// (cross-exchange, ≤ 3 nodes each), and exchange tails (2-opt*); a two-route move is accepted when
/// the larger of the two costs drops, or stays and their sum drops. First improvement is applied.
///
/// # Examples
///
/// ```
/// use datamule_aco_cluster::improve_routes;
/// // Nodes on a line at x = node index; 0 is the depot for both routes (first and last).
/// let cost = |r: &[usize]| r.windows(2).map(|p| (p[0] as f64 - p[1] as f64).abs()).sum::<f64>();
/// let all: Vec<usize> = (0..5).collect();
/// let neighbours = vec![all.clone(); 5];
/// let mut routes = vec![vec![0, 4, 1, 3, 0], vec![0, 2, 0]]; // costs 12 and 4
/// let longest = improve_routes(&mut routes, &neighbours, cost);
/// assert_eq!(longest, 8.0); // whoever holds node 4 travels at least 8
/// ```
pub fn improve_routes<F>(routes: &mut [Vec<usize>], neighbours: &[Vec<usize>], route_cost: F) -> f64
where
    F: FnMut(&[usize]) -> f64,
{
    improve_routes_screened(routes, neighbours, route_cost, None)
}

/// A cheap estimate that spares a costly route cost the moves it would surely reject:
/// [`improve_routes_screened`] computes a move's cost only when, for every route it changes,
/// the route's cost plus the estimate's change (`estimate(new) − estimate(old)`) exceeds what
/// the move must beat (the route's cost, or the pair's larger cost) by at most `margin`.
///
/// The screen is a heuristic: a move it skips might have been accepted (where the estimate
/// errs by more than `margin`), so the search's path changes. With an infinite `margin` it
/// skips nothing.
#[derive(Clone, Copy)]
pub struct Screen<'e> {
    /// The estimate of a route's cost, in the cost's units (for example a matrix length over
    /// the speed).
    pub estimate: &'e (dyn Fn(&[usize]) -> f64 + Sync),
    /// How much worse than what it must beat a move may look and still be costed.
    pub margin: f64,
}

/// [`improve_routes`] with an optional [`Screen`]: with `None` they are the same search.
///
/// # Examples
///
/// ```
/// use datamule_aco_cluster::{Screen, improve_routes_screened};
/// let cost = |r: &[usize]| r.windows(2).map(|p| (p[0] as f64 - p[1] as f64).abs()).sum::<f64>();
/// let neighbours = vec![(0..5).collect::<Vec<usize>>(); 5];
/// let mut routes = vec![vec![0, 4, 1, 3, 0], vec![0, 2, 0]];
/// // The cost is its own exact estimate: the screen only skips moves that cannot win.
/// let screen = Screen { estimate: &cost, margin: 0.0 };
/// assert_eq!(improve_routes_screened(&mut routes, &neighbours, cost, Some(screen)), 8.0);
/// ```
pub fn improve_routes_screened<F>(
    routes: &mut [Vec<usize>],
    neighbours: &[Vec<usize>],
    route_cost: F,
    screen: Option<Screen<'_>>,
) -> f64
where
    F: FnMut(&[usize]) -> f64,
{
    let mut search = Search::new(routes, neighbours, route_cost, screen);
    search.run();
    search
        .costs
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Improves `routes` of `problem` (validated or produced by the colony) for the min-max J of
/// Eqs. (10)–(11), also trying every end node for each route, and returns the new J.
///
/// Routes that are not valid for `problem` are left as they are, and their J is returned
/// (`evaluate_routes` tells what is wrong).
pub fn improve(problem: &ClusterProblem, routes: &mut [Vec<usize>]) -> f64 {
    if crate::cost::check_routes(problem, routes).is_err() {
        let filter = sensor_filter(problem);
        return routes
            .iter()
            .map(|r| route_cost(problem, &filter, r))
            .fold(0.0, f64::max);
    }
    let neighbours = neighbour_lists(problem, DEFAULT_NEIGHBOURS);
    let mut scratch = Vec::new();
    improve_with_neighbours(problem, routes, &neighbours, &mut scratch)
}

/// For every node, its `count` nearest sensor nodes (by the matrix row), nearest first.
pub fn neighbour_lists(problem: &ClusterProblem, count: usize) -> Vec<Vec<usize>> {
    let distances = problem.distances();
    (0..problem.n_nodes())
        .map(|node| {
            let mut others: Vec<usize> = problem.sensor_nodes().filter(|&s| s != node).collect();
            others.sort_by(|&a, &b| {
                distances
                    .get(node, a)
                    .total_cmp(&distances.get(node, b))
                    .then(a.cmp(&b))
            });
            others.truncate(count);
            others
        })
        .collect()
}

pub(crate) fn improve_with_neighbours(
    problem: &ClusterProblem,
    routes: &mut [Vec<usize>],
    neighbours: &[Vec<usize>],
    scratch: &mut Vec<usize>,
) -> f64 {
    let filter = sensor_filter(problem);
    let coster = RouteCoster::new(problem, &filter);
    loop {
        improve_routes(routes, neighbours, |r| coster.cost(r));
        // Try every end node for each route; repeat the search if an end changed.
        let mut changed = false;
        if problem.n_ends() > 1 {
            for route in routes.iter_mut() {
                let last = route.len() - 1;
                let mut route_best = coster.cost(route);
                scratch.clear();
                scratch.extend_from_slice(route);
                for end in problem.end_nodes() {
                    scratch[last] = end;
                    let cost = coster.cost(scratch);
                    if is_better(cost, route_best) {
                        route_best = cost;
                        route[last] = end;
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            return routes
                .iter()
                .map(|r| route_cost(problem, &filter, r))
                .fold(0.0, f64::max);
        }
    }
}

fn is_better(new: f64, old: f64) -> bool {
    new < old - IMPROVEMENT_TOLERANCE * old.abs().max(1.0)
}

fn is_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= IMPROVEMENT_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

/// Whether the pair (new_a, new_b) is lexicographically better than (old_a, old_b): smaller max,
/// or equal max and smaller sum.
fn pair_better(new_a: f64, new_b: f64, old_a: f64, old_b: f64) -> bool {
    let (new_max, old_max) = (new_a.max(new_b), old_a.max(old_b));
    is_better(new_max, old_max)
        || (is_close(new_max, old_max) && is_better(new_a + new_b, old_a + old_b))
}

const NOT_INTERIOR: usize = usize::MAX;

struct Search<'a, F> {
    routes: &'a mut [Vec<usize>],
    neighbours: &'a [Vec<usize>],
    cost_fn: F,
    costs: Vec<f64>,
    screen: Option<Screen<'a>>,
    /// Per route, the screen's estimate (empty without a screen).
    estimates: Vec<f64>,
    /// The screen's estimates of `buf_a` and `buf_b`.
    estimate_a: f64,
    estimate_b: f64,
    /// Don't-look bits: a node is re-examined only after its route changed.
    active: Vec<bool>,
    /// Routes changed since their last intra-route search.
    dirty: Vec<bool>,
    /// Moves applied so far: the clock of `changed_at` and `checked_at`.
    moves: u64,
    /// Per route, the move that last changed it.
    changed_at: Vec<u64>,
    /// Per node, the move count when its two-route moves were last found to bring nothing.
    checked_at: Vec<u64>,
    route_of: Vec<usize>,
    pos_of: Vec<usize>,
    buf_a: Vec<usize>,
    buf_b: Vec<usize>,
}

impl<'a, F: FnMut(&[usize]) -> f64> Search<'a, F> {
    fn new(
        routes: &'a mut [Vec<usize>],
        neighbours: &'a [Vec<usize>],
        mut cost_fn: F,
        screen: Option<Screen<'a>>,
    ) -> Self {
        let costs = routes.iter().map(|r| cost_fn(r)).collect();
        let estimates = screen.map_or_else(Vec::new, |screen| {
            routes.iter().map(|r| (screen.estimate)(r)).collect()
        });
        let mut search = Self {
            screen,
            estimates,
            estimate_a: 0.0,
            estimate_b: 0.0,
            active: vec![true; neighbours.len()],
            dirty: vec![true; routes.len()],
            moves: 0,
            changed_at: vec![0; routes.len()],
            checked_at: vec![0; neighbours.len()],
            route_of: vec![NOT_INTERIOR; neighbours.len()],
            pos_of: vec![0; neighbours.len()],
            routes,
            neighbours,
            cost_fn,
            costs,
            buf_a: Vec::new(),
            buf_b: Vec::new(),
        };
        for r in 0..search.routes.len() {
            search.index_route(r);
        }
        search
    }

    fn index_route(&mut self, r: usize) {
        let route = &self.routes[r];
        self.dirty[r] = true;
        self.changed_at[r] = self.moves;
        for (pos, &node) in route.iter().enumerate().take(route.len() - 1).skip(1) {
            if node < self.route_of.len() {
                self.route_of[node] = r;
                self.pos_of[node] = pos;
                self.active[node] = true;
            }
        }
    }

    /// Sweeps with don't-look bits until quiet, then re-checks everything; stops when a sweep with
    /// every node active finds nothing (a true local optimum of the neighbourhood).
    ///
    /// A re-check skips what cannot have changed, exactly: a route not changed since its last
    /// intra-route search found nothing, and a node none of whose moves' routes (its own, its
    /// neighbours') changed since its two-route moves were last found to bring nothing. Both
    /// would find nothing again (costs depend on the routes only), so the search takes the same
    /// moves as re-checking them, with fewer cost evaluations.
    fn run(&mut self) {
        if self.routes.iter().any(|r| r.len() < 3) {
            return;
        }
        self.active.fill(true);
        self.dirty.fill(true);
        let mut recheck = false;
        while self.sweep(recheck) {
            recheck = true;
        }
    }

    /// Whether a route of a move of node `u` changed since `u` was last checked (true for a
    /// node never checked).
    fn stale(&self, u: usize) -> bool {
        let checked = self.checked_at[u];
        let changed = |node: usize| {
            let r = self.route_of[node];
            r != NOT_INTERIOR && self.changed_at[r] > checked
        };
        changed(u) || self.neighbours[u].iter().any(|&w| changed(w))
    }

    /// Applies improving moves while any node is active; returns whether any move was applied.
    /// A `recheck` sweep's first pass also takes every [`Self::stale`] node (where re-checking
    /// every node and route would find something, it finds the same).
    fn sweep(&mut self, recheck: bool) -> bool {
        let mut any = false;
        let mut first_pass = true;
        loop {
            let mut improved = false;
            for r in 0..self.routes.len() {
                if self.dirty[r] {
                    while self.intra(r) {
                        improved = true;
                    }
                    self.dirty[r] = false;
                }
            }
            for u in 0..self.neighbours.len() {
                if self.route_of[u] == NOT_INTERIOR
                    || !(self.active[u] || (recheck && first_pass && self.stale(u)))
                {
                    continue;
                }
                if self.inter(u) {
                    improved = true;
                } else {
                    self.active[u] = false;
                    self.checked_at[u] = self.moves;
                }
            }
            first_pass = false;
            if !improved {
                return any;
            }
            any = true;
        }
    }

    /// One improving 2-opt or or-opt move inside route `r`, if any.
    fn intra(&mut self, r: usize) -> bool {
        let len = self.routes[r].len();
        for i in 1..len - 1 {
            let u = self.routes[r][i];
            for idx in 0..self.neighbours.get(u).map_or(0, Vec::len) {
                let w = self.neighbours[u][idx];
                if self.route_of[w] != r {
                    continue;
                }
                let j = self.pos_of[w];
                // 2-opt: make u and w adjacent by one reversal.
                let reversal = if j > i + 1 {
                    Some((i + 1, j))
                } else if j + 1 < i {
                    Some((j + 1, i))
                } else {
                    None
                };
                if let Some((from, to)) = reversal {
                    self.buf_a.clear();
                    self.buf_a.extend_from_slice(&self.routes[r]);
                    self.buf_a[from..=to].reverse();
                    if self.try_single(r) {
                        return true;
                    }
                }
                // Or-opt: move the segment starting at u next to w.
                for seg_len in 1..=MAX_SEGMENT {
                    if i + seg_len > len - 1 || (i..i + seg_len).contains(&j) {
                        break;
                    }
                    for after in [true, false] {
                        for reversed in [false, true] {
                            if seg_len == 1 && reversed {
                                continue;
                            }
                            self.build_intra_move(r, i, seg_len, j, after, reversed);
                            if self.try_single(r) {
                                return true;
                            }
                        }
                    }
                }
            }
        }
        false
    }

    fn build_intra_move(
        &mut self,
        r: usize,
        i: usize,
        seg_len: usize,
        j: usize,
        after: bool,
        reversed: bool,
    ) {
        let route = &self.routes[r];
        let insert_at = if after { j + 1 } else { j };
        self.buf_a.clear();
        self.buf_b.clear();
        self.buf_b.extend_from_slice(&route[i..i + seg_len]);
        if reversed {
            self.buf_b.reverse();
        }
        for (pos, &node) in route.iter().enumerate() {
            if pos == insert_at {
                self.buf_a.extend_from_slice(&self.buf_b);
            }
            if !(i..i + seg_len).contains(&pos) {
                self.buf_a.push(node);
            }
        }
    }

    /// Whether the [`Screen`] lets the move to `buf_a` (for route `a`) and, with `b`, `buf_b`
    /// be costed, when it must beat `to_beat`; keeps their estimates for [`Self::accept`].
    fn screened_in(&mut self, a: usize, b: Option<usize>, to_beat: f64) -> bool {
        let Some(screen) = self.screen else {
            return true;
        };
        self.estimate_a = (screen.estimate)(&self.buf_a);
        let looks = |cost: f64, new: f64, old: f64| cost + (new - old) <= to_beat + screen.margin;
        if !looks(self.costs[a], self.estimate_a, self.estimates[a]) {
            return false;
        }
        let Some(b) = b else {
            return true;
        };
        self.estimate_b = (screen.estimate)(&self.buf_b);
        looks(self.costs[b], self.estimate_b, self.estimates[b])
    }

    /// Records route `r`, just changed by a move, with its `cost` and the screen's `estimate`.
    fn accept(&mut self, r: usize, cost: f64, estimate: f64) {
        self.costs[r] = cost;
        if let Some(kept) = self.estimates.get_mut(r) {
            *kept = estimate;
        }
        self.index_route(r);
    }

    fn try_single(&mut self, r: usize) -> bool {
        if !self.screened_in(r, None, self.costs[r]) {
            return false;
        }
        let cost = (self.cost_fn)(&self.buf_a);
        if is_better(cost, self.costs[r]) {
            std::mem::swap(&mut self.routes[r], &mut self.buf_a);
            self.moves += 1;
            self.accept(r, cost, self.estimate_a);
            true
        } else {
            false
        }
    }

    /// Tries two-route moves for node u; applies the first improving one.
    fn inter(&mut self, u: usize) -> bool {
        for idx in 0..self.neighbours[u].len() {
            let w = self.neighbours[u][idx];
            let (a, b) = (self.route_of[u], self.route_of[w]);
            if b == NOT_INTERIOR || a == b {
                continue;
            }
            let (i, j) = (self.pos_of[u], self.pos_of[w]);
            let len_a = self.routes[a].len();
            let len_b = self.routes[b].len();
            // Relocate a segment starting at u next to w.
            for seg_len in 1..=MAX_SEGMENT {
                if i + seg_len > len_a - 1 || len_a - 2 - seg_len == 0 {
                    break;
                }
                for after in [true, false] {
                    for reversed in [false, true] {
                        if seg_len == 1 && reversed {
                            continue;
                        }
                        let insert_at = if after { j + 1 } else { j };
                        self.build_exchange(a, i, seg_len, b, insert_at, 0, reversed);
                        if self.try_pair(a, b) {
                            return true;
                        }
                    }
                }
            }
            // Cross-exchange: swap the segment at u with a segment right after or right before w.
            for seg_a in 1..=MAX_SEGMENT {
                if i + seg_a > len_a - 1 {
                    break;
                }
                for seg_b in 1..=MAX_SEGMENT {
                    // Segment after w: b[j+1 .. j+1+seg_b]; before w: b[j-seg_b .. j].
                    if j + 1 + seg_b < len_b {
                        self.build_exchange(a, i, seg_a, b, j + 1, seg_b, false);
                        if self.try_pair(a, b) {
                            return true;
                        }
                    }
                    if j > seg_b {
                        self.build_exchange(a, i, seg_a, b, j - seg_b, seg_b, false);
                        if self.try_pair(a, b) {
                            return true;
                        }
                    }
                }
            }
            // 2-opt*: exchange tails so that w is followed by u, or u by w.
            for (cut_a, cut_b) in [(i, j + 1), (i + 1, j)] {
                self.build_tails(a, cut_a, b, cut_b);
                if self.buf_a.len() >= 3 && self.buf_b.len() >= 3 && self.try_pair(a, b) {
                    return true;
                }
            }
        }
        false
    }

    /// New route a: a without a[i..i+seg_a], with b[at..at+seg_b] put in its place.
    /// New route b: b with b[at..at+seg_b] replaced by a[i..i+seg_a] (reversed if asked).
    #[allow(clippy::too_many_arguments)]
    fn build_exchange(
        &mut self,
        a: usize,
        i: usize,
        seg_a: usize,
        b: usize,
        at: usize,
        seg_b: usize,
        reversed: bool,
    ) {
        let (route_a, route_b) = (&self.routes[a], &self.routes[b]);
        self.buf_a.clear();
        self.buf_a.extend_from_slice(&route_a[..i]);
        self.buf_a.extend_from_slice(&route_b[at..at + seg_b]);
        self.buf_a.extend_from_slice(&route_a[i + seg_a..]);
        self.buf_b.clear();
        self.buf_b.extend_from_slice(&route_b[..at]);
        if reversed {
            self.buf_b.extend(route_a[i..i + seg_a].iter().rev());
        } else {
            self.buf_b.extend_from_slice(&route_a[i..i + seg_a]);
        }
        self.buf_b.extend_from_slice(&route_b[at + seg_b..]);
    }

    /// New a: a[..cut_a] + b[cut_b..last) + a's last; new b: b[..cut_b] + a[cut_a..last) + b's last.
    fn build_tails(&mut self, a: usize, cut_a: usize, b: usize, cut_b: usize) {
        let (route_a, route_b) = (&self.routes[a], &self.routes[b]);
        let (last_a, last_b) = (route_a.len() - 1, route_b.len() - 1);
        self.buf_a.clear();
        self.buf_a.extend_from_slice(&route_a[..cut_a]);
        self.buf_a.extend_from_slice(&route_b[cut_b..last_b]);
        self.buf_a.push(route_a[last_a]);
        self.buf_b.clear();
        self.buf_b.extend_from_slice(&route_b[..cut_b]);
        self.buf_b.extend_from_slice(&route_a[cut_a..last_a]);
        self.buf_b.push(route_b[last_b]);
    }

    fn try_pair(&mut self, a: usize, b: usize) -> bool {
        if self.buf_a.len() < 3 || self.buf_b.len() < 3 {
            return false;
        }
        let old_max = self.costs[a].max(self.costs[b]);
        if !self.screened_in(a, Some(b), old_max) {
            return false;
        }
        let cost_a = (self.cost_fn)(&self.buf_a);
        if cost_a > old_max && !is_close(cost_a, old_max) {
            // The pair's max can only be worse, whatever route b costs: no need to time it.
            return false;
        }
        let cost_b = (self.cost_fn)(&self.buf_b);
        if pair_better(cost_a, cost_b, self.costs[a], self.costs[b]) {
            std::mem::swap(&mut self.routes[a], &mut self.buf_a);
            std::mem::swap(&mut self.routes[b], &mut self.buf_b);
            self.moves += 1;
            self.accept(a, cost_a, self.estimate_a);
            self.accept(b, cost_b, self.estimate_b);
            true
        } else {
            false
        }
    }
}
