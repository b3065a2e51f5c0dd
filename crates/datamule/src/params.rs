//! The algorithms' parameters for a scenario: the preset, the scenario's overrides, the seed.

use datamule_aco_cluster::ClusterParams;
use datamule_aco_dynamic::{AlternativeSource, DynamicParams};

use datamule_format::{Preset, SolverSpec};

use crate::scenario::Scenario;

/// Algorithm 2's parameters: the preset ([`ClusterParams::paper`] or
/// [`ClusterParams::improved`]), then the scenario's overrides, then `seed`.
pub fn cluster_params(solver: &SolverSpec, preset: Preset, seed: u64) -> ClusterParams {
    let params = match preset {
        Preset::Paper => ClusterParams::paper(),
        Preset::Improved => ClusterParams::improved(),
    };
    let params = crate::scenario::overrides::apply_cluster_overrides(params, &solver.cluster);
    params.seed(seed)
}

/// Algorithm 5's parameters: the preset, then the scenario's overrides and field boundary, then
/// `seed`.
///
/// The paper preset is [`DynamicParams::paper`] (always the colony, 50 cycles) with
/// `m = max(1, n'/4)` ants, `n'` the number of nodes of the field (`n_prime`); the improved preset
/// is [`DynamicParams::new`] (exact when small) with the alternatives of both the tree and the
/// visibility graph.
pub fn dynamic_params(
    scenario: &Scenario,
    preset: Preset,
    seed: u64,
    n_prime: usize,
) -> DynamicParams {
    let params = match preset {
        Preset::Paper => DynamicParams::paper().n_ants((n_prime / 4).max(1)),
        Preset::Improved => {
            let base = DynamicParams::new();
            base.alternatives(base.alternatives.source(AlternativeSource::Both))
                .n_ants((n_prime / 4).max(1))
        }
    };
    let params =
        crate::scenario::overrides::apply_dynamic_overrides(params, &scenario.solver().dynamic);
    // The field's edge bounds every alternative (unless the scenario switches it off).
    let alternatives = params
        .alternatives
        .boundary(scenario.field().boundary_rect());
    params.alternatives(alternatives).seed(seed)
}
