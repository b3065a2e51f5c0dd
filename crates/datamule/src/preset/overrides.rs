//! Solver overrides through serde: the preset's parameters are written as a JSON value, the
//! override fields that are set are laid over it, and the value is read back.
//!
//! The override structs of `datamule-format` ([`ClusterOverrides`], [`DynamicOverrides`]) and
//! the algorithm crates' parameter structs ([`ClusterParams`], [`DynamicParams`]) are all serde
//! types; where an override is named differently from the parameter it sets, one table says so
//! ([`CLUSTER_RENAMES`], [`DYNAMIC_RENAMES`]).

use datamule_aco_cluster::ClusterParams;
use datamule_aco_dynamic::DynamicParams;
use datamule_format::{ClusterOverrides, DynamicOverrides};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// Where each override of Algorithm 2 lands in [`ClusterParams`]: the names are the same.
pub const CLUSTER_RENAMES: &[(&str, &[&str])] = &[];

/// Where each override of Algorithm 5 lands in [`DynamicParams`], when not under the same name:
/// the alternatives' source and count live in the nested `alternatives` struct.
pub const DYNAMIC_RENAMES: &[(&str, &[&str])] = &[
    ("cycles", &["n_cycles"]),
    ("ants", &["n_ants"]),
    ("alternatives", &["alternatives", "source"]),
    ("max_alternatives", &["alternatives", "max_alternatives"]),
];

/// `params` with every set field of `overrides` in place ([`CLUSTER_RENAMES`]).
pub fn apply_cluster_overrides(
    params: ClusterParams,
    overrides: &ClusterOverrides,
) -> ClusterParams {
    apply_overrides(params, overrides, CLUSTER_RENAMES)
}

/// `params` with every set field of `overrides` in place ([`DYNAMIC_RENAMES`]).
pub fn apply_dynamic_overrides(
    params: DynamicParams,
    overrides: &DynamicOverrides,
) -> DynamicParams {
    apply_overrides(params, overrides, DYNAMIC_RENAMES)
}

/// Lays the non-null fields of `overrides` over the serde form of `params` and reads it back.
///
/// # Parameters
/// - `renames`: for an override whose parameter has another name or sits in a nested struct,
///   the path of field names from the top of `params`; other overrides keep their name.
///
/// # Algorithm
/// 1. Write `params` and `overrides` as JSON values (numbers stay `f64`/`u64`, so the values
///    are exact; enums are written by their snake-case names on both sides).
/// 2. For each override that is not `null`, replace the field at its path.
/// 3. Read the value back as `P`.
///
/// # Panics
/// When an override's path does not name a field of `P` or its value has the wrong type: both
/// are programming errors of the tables above, caught by this module's tests.
fn apply_overrides<P, O>(params: P, overrides: &O, renames: &[(&str, &[&str])]) -> P
where
    P: Serialize + DeserializeOwned,
    O: Serialize,
{
    let mut value = to_value(&params);
    let Value::Object(fields) = to_value(overrides) else {
        panic!("overrides are a struct");
    };
    for (name, field_value) in fields {
        if field_value.is_null() {
            continue;
        }
        let path = renames
            .iter()
            .find(|(from, _)| *from == name)
            .map_or_else(|| vec![name.as_str()], |(_, path)| path.to_vec());
        let slot = path
            .iter()
            .try_fold(&mut value, |slot, key| slot.as_object_mut()?.get_mut(*key));
        match slot {
            Some(slot) => *slot = field_value,
            None => panic!("override `{name}` names no parameter ({path:?})"),
        }
    }
    match serde_json::from_value(value) {
        Ok(params) => params,
        Err(error) => panic!("overridden parameters do not read back: {error}"),
    }
}

fn to_value<T: Serialize>(value: &T) -> Value {
    match serde_json::to_value(value) {
        Ok(value) => value,
        Err(error) => panic!("parameters are plain data: {error}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::build::{alternative_source, solver};
    use datamule_aco_cluster::PriorityModel;
    use datamule_aco_dynamic::AlternativeSource;
    use datamule_format::{AlternativeChoice, PriorityModelChoice, SolverChoice};

    /// The hand-written application this module replaced (pipeline.rs before issue 13).
    fn cluster_by_hand(mut params: ClusterParams, o: &ClusterOverrides) -> ClusterParams {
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
        if let Some(v) = o.priority_model {
            params = params.priority_model(match v {
                PriorityModelChoice::Literal => PriorityModel::Literal,
                PriorityModelChoice::Weighted => PriorityModel::Weighted,
            });
        }
        if let Some(v) = o.priority_exponent {
            params = params.priority_exponent(Some(v));
        }
        params
    }

    /// The hand-written application this module replaced (pipeline.rs before issue 13).
    fn dynamic_by_hand(mut params: DynamicParams, o: &DynamicOverrides) -> DynamicParams {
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
            params = params.solver(solver(v));
        }
        if let Some(v) = o.alternatives {
            params = params.alternatives(params.alternatives.source(alternative_source(v)));
        }
        if let Some(v) = o.max_alternatives {
            params = params.alternatives(params.alternatives.max_alternatives(v));
        }
        if let Some(v) = o.max_stays {
            params = params.max_stays(v);
        }
        params
    }

    fn cluster_presets() -> Vec<ClusterParams> {
        vec![ClusterParams::paper(), ClusterParams::improved().seed(9)]
    }

    fn dynamic_presets() -> Vec<DynamicParams> {
        let base = DynamicParams::new();
        vec![
            DynamicParams::paper().n_ants(3),
            base.alternatives(base.alternatives.source(AlternativeSource::Both)),
        ]
    }

    /// One override set per field, each to a value no preset has (0.123 is a valid `q0`,
    /// `rho`, exponent and fraction alike).
    fn single_cluster_overrides() -> Vec<ClusterOverrides> {
        let none = ClusterOverrides::default();
        vec![
            ClusterOverrides {
                cycles: Some(17),
                ..none
            },
            ClusterOverrides {
                teams: Some(5),
                ..none
            },
            ClusterOverrides {
                alpha: Some(0.123),
                ..none
            },
            ClusterOverrides {
                beta: Some(0.123),
                ..none
            },
            ClusterOverrides {
                rho: Some(0.123),
                ..none
            },
            ClusterOverrides {
                q0: Some(0.123),
                ..none
            },
            ClusterOverrides {
                candidate_fraction: Some(0.123),
                ..none
            },
            // The paper preset's default is `weighted`, so only `literal` moves it.
            ClusterOverrides {
                priority_model: Some(PriorityModelChoice::Literal),
                ..none
            },
            ClusterOverrides {
                priority_exponent: Some(0.123),
                ..none
            },
        ]
    }

    fn single_dynamic_overrides() -> Vec<DynamicOverrides> {
        let none = DynamicOverrides::default();
        let mut all = vec![
            DynamicOverrides {
                cycles: Some(17),
                ..none
            },
            DynamicOverrides {
                ants: Some(5),
                ..none
            },
            DynamicOverrides {
                alpha: Some(0.123),
                ..none
            },
            DynamicOverrides {
                beta: Some(0.123),
                ..none
            },
            DynamicOverrides {
                q0: Some(0.123),
                ..none
            },
            DynamicOverrides {
                max_alternatives: Some(3),
                ..none
            },
            DynamicOverrides {
                max_stays: Some(12_345),
                ..none
            },
        ];
        for choice in [SolverChoice::Auto, SolverChoice::Aco, SolverChoice::Exact] {
            all.push(DynamicOverrides {
                solver: Some(choice),
                ..none
            });
        }
        for choice in [
            AlternativeChoice::Tree,
            AlternativeChoice::Visibility,
            AlternativeChoice::Both,
        ] {
            all.push(DynamicOverrides {
                alternatives: Some(choice),
                ..none
            });
        }
        all
    }

    #[test]
    fn every_cluster_override_matches_the_hand_written_path() {
        let mut all = single_cluster_overrides();
        all.push(ClusterOverrides::default());
        all.push(
            all.iter()
                .fold(ClusterOverrides::default(), |acc, o| ClusterOverrides {
                    cycles: o.cycles.or(acc.cycles),
                    teams: o.teams.or(acc.teams),
                    alpha: o.alpha.or(acc.alpha),
                    beta: o.beta.or(acc.beta),
                    rho: o.rho.or(acc.rho),
                    q0: o.q0.or(acc.q0),
                    candidate_fraction: o.candidate_fraction.or(acc.candidate_fraction),
                    priority_model: o.priority_model.or(acc.priority_model),
                    priority_exponent: o.priority_exponent.or(acc.priority_exponent),
                }),
        );
        for preset in cluster_presets() {
            for overrides in &all {
                let by_serde = apply_cluster_overrides(preset.clone(), overrides);
                let by_hand = cluster_by_hand(preset.clone(), overrides);
                assert_eq!(by_serde, by_hand, "{overrides:?}");
            }
        }
    }

    #[test]
    fn every_dynamic_override_matches_the_hand_written_path() {
        let mut all = single_dynamic_overrides();
        all.push(DynamicOverrides::default());
        for preset in dynamic_presets() {
            for overrides in &all {
                let by_serde = apply_dynamic_overrides(preset, overrides);
                let by_hand = dynamic_by_hand(preset, overrides);
                assert_eq!(by_serde, by_hand, "{overrides:?}");
            }
        }
    }

    #[test]
    fn every_single_override_changes_a_preset() {
        // An override that silently went nowhere would equal the preset: each one must move it.
        for overrides in single_cluster_overrides() {
            let preset = ClusterParams::paper();
            assert_ne!(
                apply_cluster_overrides(preset.clone(), &overrides),
                preset,
                "{overrides:?}"
            );
        }
        for overrides in single_dynamic_overrides() {
            let changed = dynamic_presets()
                .into_iter()
                .any(|preset| apply_dynamic_overrides(preset, &overrides) != preset);
            assert!(changed, "{overrides:?}");
        }
    }
}
