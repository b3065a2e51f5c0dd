//! Colony parameters: the paper's preset, the improved preset and chained setters.

use serde::{Deserialize, Serialize};

use crate::error::ClusterError;

/// How an ant picks its next node from the feasible set N_i (Eq. 14).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ChoiceRule {
    /// As the paper states it: draw q ∈ [0, 1); if q > q0 pick uniformly at random from N_i,
    /// otherwise sample j with probability ∝ τ_ij^α η_ij^β P^F_j (Eq. 13).
    Paper,
    /// The usual Ant Colony System rule: if q ≤ q0 take the arg-max of τ_ij^α η_ij^β P^F_j
    /// (exploitation), otherwise sample by Eq. (13) (biased exploration).
    Acs,
}

/// Which solution receives the extra deposit Q_best/J_best of Eq. (9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BestDeposit {
    /// The best team of the current cycle (the paper).
    CycleBest,
    /// The best solution found so far (global best, as in ACS).
    GlobalBest,
}

/// Where the min-max local search runs (beyond the paper).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LocalSearchMode {
    /// No local search (the paper).
    Off,
    /// On the best team of each cycle, before the pheromone update.
    CycleBest,
    /// On every team's solution, before the pheromone update.
    EveryTeam,
}

/// How the priority filter P^F enters the cost (Eq. 10) and the priority deposit (Eq. 8).
///
/// The literal formulas make priorities inert (issue 12): Eq. (10)'s `D_s = Σ L_s(i)·P^F_i / L_s`
/// has no unit and is at most n while `L_s` is in metres, and Eq. (8)'s `Q2/D_s(j)` deposit is
/// proportional to `1/P^F_j`, so edges into low-priority nodes receive more pheromone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PriorityModel {
    /// The formulas as printed: `D_s = Σ_i L_s(i)·P^F_i / L_s` (no unit) and the deposit
    /// `Q2 / D_s(j)` with `D_s(j) = L_s(j)·P^F_j / L_s`.
    Literal,
    /// Consistent in units (metres), priorities steer (the paper preset's default):
    /// `D_s = Σ_i P^F_i·L_s(i)`, the priority-weighted sum of the arrival length-times of the
    /// route's sensor nodes (Eq. 10 without the division by `L_s`), so `J_s = L_s + D_s` adds
    /// metres to metres; the deposit on the edge into sensor node j is `Q2 / D_s(j)` with
    /// `D_s(j) = L_s(j) / P^F_j`, the sub-path length up to j stretched by its priority (metres,
    /// like `J` in `Q1/J`), which grows with the priority and the earliness of the visit.
    Weighted,
}

impl PriorityModel {
    /// The model's exponent γ on P^F_j in the choice rule (Eq. 13): 1 under
    /// [`PriorityModel::Literal`] (as printed); 2 under [`PriorityModel::Weighted`], the least of
    /// the exponents measured (1, 1.5, 2) at which the top-priority time falls by at least 15 %
    /// against equal priorities for at most 5 % more full collection time (docs/benchmarks.md,
    /// "Priorities").
    pub fn choice_exponent(self) -> f64 {
        match self {
            PriorityModel::Literal => 1.0,
            PriorityModel::Weighted => 2.0,
        }
    }
}

/// Parameters of the clustering colony (Algorithm 2) and its extensions.
///
/// Build from [`ClusterParams::paper`] or [`ClusterParams::improved`] and adjust with the chained
/// setters. Every field is public and serde-derivable so a RON file maps onto it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClusterParams {
    /// N_c, the number of cycles (paper: 2000). At least 1.
    pub cycles: usize,
    /// m, the number of ant teams per cycle; `None` = n'/2 (paper), at least 1.
    pub teams: Option<usize>,
    /// Upper cap on the team count (paper: none). Keeps the time per cycle gentle for large n.
    pub max_teams: Option<usize>,
    /// α, the pheromone exponent (paper: 1).
    pub alpha: f64,
    /// β, the heuristic exponent on η = 1/d (paper: 2).
    pub beta: f64,
    /// ρ ∈ [0, 1], the evaporation (paper: 0.1).
    pub rho: f64,
    /// q0 ∈ [0, 1] of the pseudo-random rule (paper: 0.9).
    pub q0: f64,
    /// Q1, the team deposit numerator of Eq. (8) (paper: 1).
    pub q1: f64,
    /// Q2, the priority deposit numerator of Eq. (8) (paper: Q1/5).
    pub q2: f64,
    /// Q_best of Eq. (9) (paper: 1).
    pub q_best: f64,
    /// τ0, the initial pheromone; `None` = 1/(n'·L_nn) with L_nn the length-time of a
    /// nearest-neighbour single-agent tour through all sensor nodes.
    pub initial_pheromone: Option<f64>,
    /// Candidate list size as a fraction of the number n of sensor nodes (paper: 0.2), at least one
    /// candidate.
    pub candidate_fraction: f64,
    /// Upper cap on the candidate list size (paper: none).
    pub max_candidates: Option<usize>,
    /// Lower floor on the candidate list size, applied after the cap (paper: 1). With 20 % of a
    /// handful of nodes the list holds one node and the ants' first moves are forced.
    pub min_candidates: usize,
    /// `true` (paper, literal Eq. 14): the end nodes belong to every candidate list, so an ant whose
    /// candidate sensors are all visited and whose End is allowed may only go to End. `false`: the
    /// fall-back to the whole tabu set happens whenever no candidate *sensor* node is left; End stays
    /// in the feasible set whenever it is allowed.
    pub strict_candidate_ends: bool,
    /// The choice rule (paper: [`ChoiceRule::Paper`]).
    pub rule: ChoiceRule,
    /// ξ ∈ [0, 1], ACS local pheromone update τ ← (1−ξ)τ + ξτ0 on each edge an ant takes
    /// (paper: 0, off).
    pub local_update: f64,
    /// Whether every team deposits Q1/J^h + Q2/D_s^h(j) (paper: `true`); `false` keeps only the
    /// best deposit.
    pub team_deposits: bool,
    /// Which solution gets Q_best/J_best (paper: cycle best).
    pub best_deposit: BestDeposit,
    /// Deposit on both directions of each edge (paper: `false`, pheromone is directed).
    pub symmetric_pheromone: bool,
    /// Local search on the min-max objective (paper: off).
    pub local_search: LocalSearchMode,
    /// Reset the pheromone to τ0 after this many cycles without a new best (paper: never).
    pub restart_after: Option<usize>,
    /// How P^F enters Eqs. (8) and (10) (paper preset: [`PriorityModel::Weighted`]; the
    /// formulas as printed are [`PriorityModel::Literal`]).
    pub priority_model: PriorityModel,
    /// γ, the exponent on the priority filter in the choice rule (Eq. 13 with `(P^F_j)^γ`, as α
    /// and β are exponents on τ and η); `None` takes the priority model's own
    /// ([`PriorityModel::choice_exponent`]: 1 as printed under [`PriorityModel::Literal`], 2 under
    /// [`PriorityModel::Weighted`]). Finite and non-negative; 0 drops P^F from the choice.
    pub priority_exponent: Option<f64>,
    /// Seed of the `ChaCha8Rng` created by [`crate::cluster_nodes`].
    pub seed: u64,
}

impl ClusterParams {
    /// The paper's values (section 5): N_c = 2000, m = n'/2, α = 1, β = 2, ρ = 0.1, q0 = 0.9,
    /// Q1 = Q_best = 1, Q2 = Q1/5, candidate lists of 20 % of n, the paper's choice rule, every team
    /// deposits, cycle-best deposit, no local search, seed 0; priorities by
    /// [`PriorityModel::Weighted`] (our reading of Eqs. 8 and 10, see there).
    pub fn paper() -> Self {
        Self {
            cycles: 2000,
            teams: None,
            max_teams: None,
            alpha: 1.0,
            beta: 2.0,
            rho: 0.1,
            q0: 0.9,
            q1: 1.0,
            q2: 0.2,
            q_best: 1.0,
            initial_pheromone: None,
            candidate_fraction: 0.2,
            max_candidates: None,
            min_candidates: 1,
            strict_candidate_ends: true,
            rule: ChoiceRule::Paper,
            local_update: 0.0,
            team_deposits: true,
            best_deposit: BestDeposit::CycleBest,
            symmetric_pheromone: false,
            local_search: LocalSearchMode::Off,
            restart_after: None,
            priority_model: PriorityModel::Weighted,
            priority_exponent: None,
            seed: 0,
        }
    }

    /// Beyond the paper, deterministic for a seed (iteration-bounded, no time limit): 300 cycles of
    /// 8 teams, ACS choice rule with ξ = 0.1, candidate lists of 20 % of n, at least 10 and at most 15, with the
    /// non-strict end rule, global-best deposit only, min-max local search on each cycle's best team,
    /// pheromone restart after 60 cycles without improvement; the choice rule's priority exponent
    /// γ = 1 (its search minimises J itself; a steeper bias keeps it off the optimum).
    pub fn improved() -> Self {
        Self {
            cycles: 300,
            teams: Some(8),
            max_teams: None,
            candidate_fraction: 0.2,
            max_candidates: Some(15),
            min_candidates: 10,
            strict_candidate_ends: false,
            rule: ChoiceRule::Acs,
            local_update: 0.1,
            team_deposits: false,
            best_deposit: BestDeposit::GlobalBest,
            local_search: LocalSearchMode::CycleBest,
            restart_after: Some(60),
            priority_exponent: Some(1.0),
            ..Self::paper()
        }
    }

    /// Checks every range documented on the fields.
    ///
    /// # Errors
    ///
    /// [`ClusterError::InvalidParam`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), ClusterError> {
        let bad = |name, value: f64, expected| {
            Err(ClusterError::InvalidParam {
                name,
                value,
                expected,
            })
        };
        let unit = |v: f64| v.is_finite() && (0.0..=1.0).contains(&v);
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        if self.cycles == 0 {
            return bad("cycles", 0.0, "at least 1");
        }
        if self.teams == Some(0) {
            return bad("teams", 0.0, "at least 1");
        }
        if self.max_teams == Some(0) {
            return bad("max_teams", 0.0, "at least 1");
        }
        if self.max_candidates == Some(0) {
            return bad("max_candidates", 0.0, "at least 1");
        }
        for (name, value) in [
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("q1", self.q1),
            ("q2", self.q2),
            ("q_best", self.q_best),
        ] {
            if !nonneg(value) {
                return bad(name, value, "finite and non-negative");
            }
        }
        for (name, value) in [
            ("rho", self.rho),
            ("q0", self.q0),
            ("local_update", self.local_update),
        ] {
            if !unit(value) {
                return bad(name, value, "in [0, 1]");
            }
        }
        if !(self.candidate_fraction.is_finite()
            && self.candidate_fraction > 0.0
            && self.candidate_fraction <= 1.0)
        {
            return bad("candidate_fraction", self.candidate_fraction, "in (0, 1]");
        }
        if let Some(tau) = self.initial_pheromone
            && !(tau.is_finite() && tau > 0.0)
        {
            return bad("initial_pheromone", tau, "finite and positive");
        }
        if let Some(gamma) = self.priority_exponent
            && !nonneg(gamma)
        {
            return bad("priority_exponent", gamma, "finite and non-negative");
        }
        if self.restart_after == Some(0) {
            return bad("restart_after", 0.0, "at least 1");
        }
        Ok(())
    }

    /// Sets [`Self::cycles`].
    pub fn cycles(mut self, cycles: usize) -> Self {
        self.cycles = cycles;
        self
    }
    /// Sets [`Self::teams`].
    pub fn teams(mut self, teams: Option<usize>) -> Self {
        self.teams = teams;
        self
    }
    /// Sets [`Self::max_teams`].
    pub fn max_teams(mut self, max_teams: Option<usize>) -> Self {
        self.max_teams = max_teams;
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
    /// Sets [`Self::rho`].
    pub fn rho(mut self, rho: f64) -> Self {
        self.rho = rho;
        self
    }
    /// Sets [`Self::q0`].
    pub fn q0(mut self, q0: f64) -> Self {
        self.q0 = q0;
        self
    }
    /// Sets [`Self::q1`].
    pub fn q1(mut self, q1: f64) -> Self {
        self.q1 = q1;
        self
    }
    /// Sets [`Self::q2`].
    pub fn q2(mut self, q2: f64) -> Self {
        self.q2 = q2;
        self
    }
    /// Sets [`Self::q_best`].
    pub fn q_best(mut self, q_best: f64) -> Self {
        self.q_best = q_best;
        self
    }
    /// Sets [`Self::initial_pheromone`].
    pub fn initial_pheromone(mut self, tau0: Option<f64>) -> Self {
        self.initial_pheromone = tau0;
        self
    }
    /// Sets [`Self::candidate_fraction`].
    pub fn candidate_fraction(mut self, fraction: f64) -> Self {
        self.candidate_fraction = fraction;
        self
    }
    /// Sets [`Self::max_candidates`].
    pub fn max_candidates(mut self, max: Option<usize>) -> Self {
        self.max_candidates = max;
        self
    }
    /// Sets [`Self::min_candidates`].
    pub fn min_candidates(mut self, min: usize) -> Self {
        self.min_candidates = min;
        self
    }
    /// Sets [`Self::strict_candidate_ends`].
    pub fn strict_candidate_ends(mut self, strict: bool) -> Self {
        self.strict_candidate_ends = strict;
        self
    }
    /// Sets [`Self::rule`].
    pub fn rule(mut self, rule: ChoiceRule) -> Self {
        self.rule = rule;
        self
    }
    /// Sets [`Self::local_update`].
    pub fn local_update(mut self, xi: f64) -> Self {
        self.local_update = xi;
        self
    }
    /// Sets [`Self::team_deposits`].
    pub fn team_deposits(mut self, on: bool) -> Self {
        self.team_deposits = on;
        self
    }
    /// Sets [`Self::best_deposit`].
    pub fn best_deposit(mut self, which: BestDeposit) -> Self {
        self.best_deposit = which;
        self
    }
    /// Sets [`Self::symmetric_pheromone`].
    pub fn symmetric_pheromone(mut self, on: bool) -> Self {
        self.symmetric_pheromone = on;
        self
    }
    /// Sets [`Self::local_search`].
    pub fn local_search(mut self, mode: LocalSearchMode) -> Self {
        self.local_search = mode;
        self
    }
    /// Sets [`Self::restart_after`].
    pub fn restart_after(mut self, cycles: Option<usize>) -> Self {
        self.restart_after = cycles;
        self
    }
    /// Sets [`Self::priority_model`].
    pub fn priority_model(mut self, model: PriorityModel) -> Self {
        self.priority_model = model;
        self
    }
    /// Sets [`Self::priority_exponent`].
    pub fn priority_exponent(mut self, gamma: Option<f64>) -> Self {
        self.priority_exponent = gamma;
        self
    }
    /// γ in effect: [`Self::priority_exponent`], or the priority model's own.
    ///
    /// ```
    /// use datamule_aco_cluster::{ClusterParams, PriorityModel};
    /// assert_eq!(ClusterParams::paper().choice_exponent(), 2.0);
    /// let literal = ClusterParams::paper().priority_model(PriorityModel::Literal);
    /// assert_eq!(literal.choice_exponent(), 1.0);
    /// assert_eq!(literal.priority_exponent(Some(0.5)).choice_exponent(), 0.5);
    /// ```
    pub fn choice_exponent(&self) -> f64 {
        self.priority_exponent
            .unwrap_or_else(|| self.priority_model.choice_exponent())
    }
    /// Sets [`Self::seed`].
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}
