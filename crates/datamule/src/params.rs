//! The algorithms' parameters for a scenario: the preset, the scenario's overrides, the seed.

use datamule_aco_cluster::ClusterParams;
use datamule_aco_dynamic::{AlternativeSource, DynamicParams};

use datamule_format::{Preset, SolverSpec};

/// Algorithm 2's parameters: the preset ([`ClusterParams::paper`] or
/// [`ClusterParams::improved`]), then the scenario's overrides, then `seed`.
pub fn cluster_params(solver: &SolverSpec, preset: Preset, seed: u64) -> ClusterParams {
    let mut params = match preset {
        Preset::Paper => ClusterParams::paper(),
        Preset::Improved => ClusterParams::improved(),
    };
    let o = &solver.cluster;
    if let Some(v) = o.cycles {
        params = params.cycles(v);
    }
    if let Some(v) = o.teams {
        params = params.teams(Some(v));
    }
    if let Some(v) = o.alpha {
        params = params.alpha(v);
    }
    if let Some(v) = o.beta {
        params = params.beta(v);
    }
    if let Some(v) = o.rho {
        params = params.rho(v);
    }
    if let Some(v) = o.q0 {
        params = params.q0(v);
    }
    if let Some(v) = o.candidate_fraction {
        params = params.candidate_fraction(v);
    }
    params.seed(seed)
}

/// Algorithm 5's parameters: the preset, then the scenario's overrides, then `seed`.
///
/// The paper preset is [`DynamicParams::paper`] (always the colony, 50 cycles) with
/// `m = max(1, n'/4)` ants, `n'` the number of nodes of the field (`n_prime`); the improved preset
/// is [`DynamicParams::new`] (exact when small) with the alternatives of both the tree and the
/// visibility graph.
pub fn dynamic_params(
    solver: &SolverSpec,
    preset: Preset,
    seed: u64,
    n_prime: usize,
) -> DynamicParams {
    let mut params = match preset {
        Preset::Paper => DynamicParams::paper().n_ants((n_prime / 4).max(1)),
        Preset::Improved => {
            let base = DynamicParams::new();
            base.alternatives(base.alternatives.source(AlternativeSource::Both))
                .n_ants((n_prime / 4).max(1))
        }
    };
    let o = &solver.dynamic;
    if let Some(v) = o.cycles {
        params = params.n_cycles(v);
    }
    if let Some(v) = o.ants {
        params = params.n_ants(v);
    }
    if let Some(v) = o.alpha {
        params = params.alpha(v);
    }
    if let Some(v) = o.beta {
        params = params.beta(v);
    }
    if let Some(v) = o.q0 {
        params = params.q0(v);
    }
    if let Some(v) = o.solver {
        params = params.solver(crate::scenario::solver(v));
    }
    if let Some(v) = o.alternatives {
        params = params.alternatives(
            params
                .alternatives
                .source(crate::scenario::alternative_source(v)),
        );
    }
    if let Some(v) = o.max_alternatives {
        params = params.alternatives(params.alternatives.max_alternatives(v));
    }
    params.seed(seed)
}
