//! What to plan: the number of agents, the seed, the preset.

use datamule_format::Preset;

/// What to plan: the number of agents, the seed and the preset.
///
/// # Examples
/// ```
/// use datamule::{PlanOptions, Preset};
/// let options = PlanOptions::new(3).seed(7).preset(Preset::Improved);
/// assert_eq!((options.k, options.seed, options.preset), (3, 7, Preset::Improved));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanOptions {
    /// The number of agents `k`; the scenario's first `k` start nodes are used.
    pub k: usize,
    /// The seed of both colonies (default 0; the CLI passes the scenario's seed unless told).
    pub seed: u64,
    /// The parameter preset (default [`Preset::Paper`]).
    pub preset: Preset,
    /// Whether the improved preset may add waiting loops and S-jogs that make a robot finish
    /// sooner (`docs/model.md`, delays for speed; default `true`; the paper preset never does).
    /// The exact optimum's model has no such delays: `false` keeps the plans inside it.
    pub delays_for_speed: bool,
}

impl PlanOptions {
    /// Options for `k` agents with seed 0 and the paper preset.
    pub fn new(k: usize) -> Self {
        PlanOptions {
            k,
            seed: 0,
            preset: Preset::Paper,
            delays_for_speed: true,
        }
    }

    /// Sets the seed (default 0).
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the preset (default [`Preset::Paper`]).
    pub fn preset(mut self, preset: Preset) -> Self {
        self.preset = preset;
        self
    }

    /// Sets [`PlanOptions::delays_for_speed`] (default `true`).
    pub fn delays_for_speed(mut self, allowed: bool) -> Self {
        self.delays_for_speed = allowed;
        self
    }
}
