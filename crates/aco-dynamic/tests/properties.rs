//! Properties over random fields: every produced sub-path is viable; the colony never beats
//! the exact solver.

use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, DynamicError, DynamicParams, Solver, plan_sub_path,
};
use proptest::prelude::*;

use crate::checker::check_sub_path;
use crate::generators::arb_field;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn every_sub_path_is_viable(
        (problem, hulls) in arb_field(),
        seed in 0u64..1000,
        source in prop_oneof![
            Just(AlternativeSource::Tree),
            Just(AlternativeSource::Visibility),
            Just(AlternativeSource::Both),
        ],
        solver in prop_oneof![Just(Solver::Auto), Just(Solver::Aco)],
    ) {
        let params = DynamicParams::new()
            .seed(seed)
            .solver(solver)
            .alternatives(AlternativeParams::paper().source(source));
        match plan_sub_path(&problem, &hulls, &params) {
            Ok(sub_path) => check_sub_path(&problem, &hulls, &sub_path),
            Err(DynamicError::NoAlternative { from, to, .. }) => {
                prop_assert!(problem.ids().windows(2).any(|pair| pair == [from.as_str(), to.as_str()]));
            }
            Err(DynamicError::OutOfRange { .. }) => {}
            Err(other) => prop_assert!(false, "unexpected error {other}"),
        }
    }

    #[test]
    fn colony_never_beats_exact((problem, hulls) in arb_field(), seed in 0u64..1000) {
        let alternatives = AlternativeParams::paper().max_alternatives(4).source(AlternativeSource::Both);
        let exact = plan_sub_path(&problem, &hulls, &DynamicParams::new().alternatives(alternatives).solver(Solver::Exact));
        let colony = plan_sub_path(&problem, &hulls, &DynamicParams::paper().alternatives(alternatives).seed(seed).n_cycles(10));
        match (exact, colony) {
            (Ok(exact), Ok(colony)) => {
                check_sub_path(&problem, &hulls, &colony);
                prop_assert!(colony.t_full >= exact.t_full);
            }
            (Err(exact), Err(colony)) => {
                prop_assert_eq!(std::mem::discriminant(&exact), std::mem::discriminant(&colony));
            }
            (exact, colony) => prop_assert!(false, "solvers disagree on feasibility: {exact:?} / {colony:?}"),
        }
    }
}
