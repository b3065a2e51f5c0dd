//! Parameters: how alternatives are enumerated and how one is chosen per leg.

use datamule_geometry::Rect;
use serde::{Deserialize, Serialize};

use crate::DynamicError;

/// Which graph the alternatives of a leg come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AlternativeSource {
    /// The paper's tree-like graph (Algorithm 4): the direct tangent, and every blocking obstacle
    /// passed on its positive or negative side, recursively.
    Tree,
    /// Beyond the paper: the k shortest routes in the tangent visibility graph over the two
    /// circles and every hull in both rotations (also detours around hulls that do not block
    /// the direct tangent).
    Visibility,
    /// The union of both, deduplicated, shortest first.
    Both,
}

/// How the alternatives `P_ij` of one leg are enumerated (Algorithms 3 and 4).
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{AlternativeParams, AlternativeSource};
/// let params = AlternativeParams::paper().max_alternatives(8).source(AlternativeSource::Both);
/// assert_eq!(params.max_detour_depth, 4);
/// assert_eq!(params.max_alternatives, 8);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AlternativeParams {
    /// Recursion bound of the tree: a detour tangent that is blocked again is detoured again,
    /// at most this many nested times (default 4). The number of hulls one alternative passes
    /// is at most `2^max_detour_depth - 1`, and never more than the number of hulls, since no
    /// alternative passes the same hull twice.
    pub max_detour_depth: usize,
    /// Keep at most this many alternatives per leg, the shortest (default 16, at least 1).
    pub max_alternatives: usize,
    /// Stop enumerating after this many candidate routes (tree) or search expansions
    /// (visibility graph), default 20 000, at least 1. Bounds the work on crowded fields.
    pub max_routes: usize,
    /// Which graph the alternatives come from (default [`AlternativeSource::Tree`], the paper).
    pub source: AlternativeSource,
    /// The field the robots must stay inside (default none: no boundary). Alternatives with a
    /// piece outside it by more than [`crate::BOUNDARY_TOLERANCE`] are discarded before the
    /// shortest are kept.
    pub boundary: Option<Rect>,
}

impl AlternativeParams {
    /// The paper's tree (Algorithm 4) with depth 4, at most 16 alternatives per leg and
    /// 20 000 candidate routes.
    pub fn paper() -> Self {
        Self {
            max_detour_depth: 4,
            max_alternatives: 16,
            max_routes: 20_000,
            source: AlternativeSource::Tree,
            boundary: None,
        }
    }

    /// Sets [`Self::max_detour_depth`].
    pub fn max_detour_depth(mut self, depth: usize) -> Self {
        self.max_detour_depth = depth;
        self
    }

    /// Sets [`Self::max_alternatives`].
    pub fn max_alternatives(mut self, count: usize) -> Self {
        self.max_alternatives = count;
        self
    }

    /// Sets [`Self::max_routes`].
    pub fn max_routes(mut self, count: usize) -> Self {
        self.max_routes = count;
        self
    }

    /// Sets [`Self::source`].
    pub fn source(mut self, source: AlternativeSource) -> Self {
        self.source = source;
        self
    }

    /// Sets [`Self::boundary`].
    pub fn boundary(mut self, boundary: Option<Rect>) -> Self {
        self.boundary = boundary;
        self
    }

    pub(crate) fn validate(&self) -> Result<(), DynamicError> {
        if self.max_alternatives == 0 {
            return Err(DynamicError::InvalidParameter {
                what: "max_alternatives",
                value: 0.0,
            });
        }
        if self.max_routes == 0 {
            return Err(DynamicError::InvalidParameter {
                what: "max_routes",
                value: 0.0,
            });
        }
        Ok(())
    }
}

impl Default for AlternativeParams {
    /// Same as [`AlternativeParams::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

/// Which search picks one alternative per leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Solver {
    /// Exact when the product of the alternative counts is at most
    /// [`DynamicParams::exact_limit`]; otherwise the branch and bound within
    /// [`DynamicParams::exact_budget`], and the colony if that does not complete.
    Auto,
    /// Always the colony of Algorithm 5.
    Aco,
    /// Always the exact branch and bound (exponential in the worst case).
    Exact,
}

/// Parameters of the time-dependent choice (Algorithm 5) and of the alternatives.
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{DynamicParams, Solver};
/// let params = DynamicParams::paper().seed(7).n_cycles(20);
/// assert_eq!(params.solver, Solver::Aco);
/// assert_eq!((params.q0, params.alpha, params.beta), (0.9, 1.0, 2.0));
/// assert_eq!(params.n_cycles, 20);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DynamicParams {
    /// How the alternatives of each leg are enumerated.
    pub alternatives: AlternativeParams,
    /// Which search chooses among them.
    pub solver: Solver,
    /// With [`Solver::Auto`], use the exact solver when the product of the alternative counts
    /// is at most this (default 4096; 0 = never).
    pub exact_limit: u64,
    /// With [`Solver::Auto`] and more combinations than `exact_limit`: first run the branch and
    /// bound for at most this many evaluated stays (default 200 000; 0 = skip). If it completes,
    /// its choice is optimal and is used; otherwise the colony runs and the better of the two
    /// is used. Counting stays, not seconds, keeps the result deterministic.
    pub exact_budget: u64,
    /// N_c, the number of colony cycles (paper: 50), at least 1.
    pub n_cycles: usize,
    /// m, ants per cycle; `None` = `max(1, n'/4)` with n' the number of circles of the
    /// sub-path (start, sensors, end). The paper's n' counts every node of the field: the
    /// caller that knows it sets `n_ants` to `max(1, n'/4)` explicitly.
    pub n_ants: Option<usize>,
    /// q0 in `[0, 1]` (paper: 0.9): an ant draws q in `[0, 1)` and picks a uniformly random
    /// alternative when `q > q0`, else by the probabilities of Eq. (16).
    pub q0: f64,
    /// α, the exponent of the normalised pheromone in Eq. (16) (paper: 1), finite and `>= 0`.
    pub alpha: f64,
    /// β, the exponent of η = 1/length in Eq. (16) (paper: 2), finite and `>= 0`.
    pub beta: f64,
    /// The initial pheromone of every alternative (default 1), finite and `> 0`.
    pub initial_pheromone: f64,
    /// Times below this many seconds count as this in the deposits of Eq. (17) (default 1 s),
    /// so a zero dwell on the start circle cannot deposit an infinite amount. Finite, `> 0`.
    pub deposit_time_floor: f64,
    /// Beyond the paper: after the colony, improve its best choice by coordinate descent
    /// (every other alternative of every leg, the others fixed, until no single change helps).
    /// Paper: `false`; [`DynamicParams::new`]: `true`.
    pub local_search: bool,
    /// Seed of the `ChaCha8Rng` created by [`crate::plan_sub_path`].
    pub seed: u64,
    /// The work limit of one sub-path's search, in stays on circles (the branch and bound's
    /// unit, [`DynamicParams::exact_budget`]): the colony is refused up front when
    /// `n_cycles × ants × circles` exceeds it, and [`Solver::Exact`] stops with an error when
    /// its search reaches it ([`DynamicError::WorkLimit`](crate::DynamicError::WorkLimit)).
    /// Default [`DEFAULT_MAX_STAYS`], at least 1. Deterministic: a count, never a clock.
    pub max_stays: u64,
}

/// The default [`DynamicParams::max_stays`]: 20 million stays, a few seconds to a minute of one
/// core in a release build (the paper scenario's colony needs about 10⁴ per agent).
pub const DEFAULT_MAX_STAYS: u64 = 20_000_000;

impl DynamicParams {
    /// The paper's Algorithm 5 as stated (Sect. 5): always the colony, N_c = 50,
    /// m = n'/4, q0 = 0.9, α = 1, β = 2; the paper's tree of alternatives; seed 0.
    pub fn paper() -> Self {
        Self {
            alternatives: AlternativeParams::paper(),
            solver: Solver::Aco,
            exact_limit: 4096,
            exact_budget: 200_000,
            n_cycles: 50,
            n_ants: None,
            q0: 0.9,
            alpha: 1.0,
            beta: 2.0,
            initial_pheromone: 1.0,
            deposit_time_floor: 1.0,
            local_search: false,
            seed: 0,
            max_stays: DEFAULT_MAX_STAYS,
        }
    }

    /// The planner's default: [`DynamicParams::paper`] with [`Solver::Auto`], so small
    /// instances (at most 4096 combinations) are solved exactly, and with the colony's result
    /// improved by local search.
    pub fn new() -> Self {
        Self::paper().solver(Solver::Auto).local_search(true)
    }

    /// Sets [`Self::alternatives`].
    pub fn alternatives(mut self, alternatives: AlternativeParams) -> Self {
        self.alternatives = alternatives;
        self
    }

    /// Sets [`Self::solver`].
    pub fn solver(mut self, solver: Solver) -> Self {
        self.solver = solver;
        self
    }

    /// Sets [`Self::exact_limit`].
    pub fn exact_limit(mut self, limit: u64) -> Self {
        self.exact_limit = limit;
        self
    }

    /// Sets [`Self::exact_budget`].
    pub fn exact_budget(mut self, stays: u64) -> Self {
        self.exact_budget = stays;
        self
    }

    /// Sets [`Self::n_cycles`].
    pub fn n_cycles(mut self, cycles: usize) -> Self {
        self.n_cycles = cycles;
        self
    }

    /// Sets [`Self::n_ants`].
    pub fn n_ants(mut self, ants: usize) -> Self {
        self.n_ants = Some(ants);
        self
    }

    /// Sets [`Self::q0`].
    pub fn q0(mut self, q0: f64) -> Self {
        self.q0 = q0;
        self
    }

    /// Sets [`Self::alpha`].
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }

    /// Sets [`Self::beta`].
    pub fn beta(mut self, beta: f64) -> Self {
        self.beta = beta;
        self
    }

    /// Sets [`Self::initial_pheromone`].
    pub fn initial_pheromone(mut self, tau0: f64) -> Self {
        self.initial_pheromone = tau0;
        self
    }

    /// Sets [`Self::deposit_time_floor`].
    pub fn deposit_time_floor(mut self, floor: f64) -> Self {
        self.deposit_time_floor = floor;
        self
    }

    /// Sets [`Self::local_search`].
    pub fn local_search(mut self, on: bool) -> Self {
        self.local_search = on;
        self
    }

    /// Sets [`Self::seed`].
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets [`Self::max_stays`].
    pub fn max_stays(mut self, stays: u64) -> Self {
        self.max_stays = stays;
        self
    }

    /// The number of ants for a sub-path of `n_circles` circles.
    pub(crate) fn ants_for(&self, n_circles: usize) -> usize {
        self.n_ants.unwrap_or((n_circles / 4).max(1))
    }

    pub(crate) fn validate(&self) -> Result<(), DynamicError> {
        self.alternatives.validate()?;
        let bad =
            |what: &'static str, value: f64| Err(DynamicError::InvalidParameter { what, value });
        if self.n_cycles == 0 {
            return bad("n_cycles", 0.0);
        }
        if self.max_stays == 0 {
            return bad("max_stays", 0.0);
        }
        if self.n_ants == Some(0) {
            return bad("n_ants", 0.0);
        }
        if !(0.0..=1.0).contains(&self.q0) {
            return bad("q0", self.q0);
        }
        if !(self.alpha.is_finite() && self.alpha >= 0.0) {
            return bad("alpha", self.alpha);
        }
        if !(self.beta.is_finite() && self.beta >= 0.0) {
            return bad("beta", self.beta);
        }
        if !(self.initial_pheromone.is_finite() && self.initial_pheromone > 0.0) {
            return bad("initial_pheromone", self.initial_pheromone);
        }
        if !(self.deposit_time_floor.is_finite() && self.deposit_time_floor > 0.0) {
            return bad("deposit_time_floor", self.deposit_time_floor);
        }
        Ok(())
    }
}

impl Default for DynamicParams {
    /// Same as [`DynamicParams::new`].
    fn default() -> Self {
        Self::new()
    }
}
