//! Properties over random fields: every produced sub-path is viable; the colony never beats
//! the exact solver.

use datamule_aco_dynamic::{
    AlternativeParams, AlternativeSource, DynamicError, DynamicParams, Solver, plan_sub_path,
};
use proptest::prelude::*;

use datamule_aco_dynamic::leg_alternatives;
use datamule_geometry::{Path, Segment, angle_difference};

use crate::checker::check_sub_path;
use crate::generators::{arb_field, arb_leg, config};

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn every_alternative_joins_the_circles_smoothly_outside_every_hull(
        (from, to, hulls) in arb_leg(),
        source in prop_oneof![
            Just(AlternativeSource::Tree),
            Just(AlternativeSource::Visibility),
            Just(AlternativeSource::Both),
        ],
    ) {
        let params = AlternativeParams::paper().source(source);
        let alternatives = match leg_alternatives(&from, &to, &hulls, &params) {
            Ok(alternatives) => alternatives,
            Err(DynamicError::NoAlternative { .. }) => return Ok(()),
            Err(other) => return Err(TestCaseError::fail(format!("unexpected error {other}"))),
        };
        prop_assert!(!alternatives.is_empty() && alternatives.len() <= params.max_alternatives);
        prop_assert!(alternatives.windows(2).all(|pair| pair[0].length <= pair[1].length));
        for alternative in &alternatives {
            let path = Path::new(alternative.segments.clone());
            prop_assert!(path.max_position_gap() < 1e-6);
            prop_assert!(path.max_heading_gap() < 1e-6);
            prop_assert!(path.max_curvature() <= 1.0 / 4.0 + 1e-12);
            prop_assert!((path.length() - alternative.length).abs() < 1e-9 * (1.0 + alternative.length));
            for piece in &alternative.segments {
                prop_assert!(hulls.iter().all(|hull| !hull.enters(piece)));
            }
            // Leaves C_i and joins C_j at the reported angles, with their headings.
            let (Some(first), Some(last)) = (alternative.segments.first(), alternative.segments.last()) else {
                // Touching circles: a zero-length tangent.
                prop_assert!(alternative.length < 1e-9);
                continue;
            };
            let leave = first.start_pose();
            let join = last.end_pose();
            prop_assert!((leave.position - from.point_at(alternative.depart_angle)).length() < 1e-6);
            prop_assert!((join.position - to.point_at(alternative.arrive_angle)).length() < 1e-6);
            prop_assert!(angle_difference(leave.heading, from.heading_at(alternative.depart_angle)).abs() < 1e-6);
            prop_assert!(angle_difference(join.heading, to.heading_at(alternative.arrive_angle)).abs() < 1e-6);
            prop_assert!(matches!(first, Segment::Line(_)) && matches!(last, Segment::Line(_)));
            // No hull twice.
            let mut hull_ids: Vec<usize> = alternative.passes.iter().map(|pass| pass.hull).collect();
            hull_ids.sort_unstable();
            hull_ids.dedup();
            prop_assert_eq!(hull_ids.len(), alternative.passes.len());
        }
    }

    #[test]
    fn a_lengthened_alternative_keeps_its_ends_and_stays_clear(
        (from, to, hulls) in arb_leg(),
        pick in any::<prop::sample::Index>(),
        extra in 0.01..40.0f64,
    ) {
        // A jog (geometry's S-bend) on an alternative of Algorithms 3-4: the same departure and
        // arrival poses, exactly `extra` longer, smooth, turning at Rmin only, clear of every
        // hull (or none: no line has room).
        let params = AlternativeParams::paper().source(AlternativeSource::Both);
        let Ok(alternatives) = leg_alternatives(&from, &to, &hulls, &params) else {
            return Ok(());
        };
        let alternative = pick.get(&alternatives);
        let index = datamule_geometry::HullIndex::new(hulls.clone());
        let Some(longer) = alternative.lengthened(extra, 4.0, &index, None) else {
            return Ok(());
        };
        let path = Path::new(longer.segments.clone());
        prop_assert!((path.length() - alternative.length - extra).abs() < 1e-6 * (1.0 + path.length()));
        prop_assert!((longer.length - path.length()).abs() < 1e-9 * (1.0 + path.length()));
        prop_assert!(path.max_position_gap() < 1e-6);
        prop_assert!(path.max_heading_gap() < 1e-6);
        prop_assert!(path.max_curvature() <= 1.0 / 4.0 + 1e-12);
        for piece in &longer.segments {
            prop_assert!(hulls.iter().all(|hull| !hull.enters(piece)));
        }
        let (first, last) = (longer.segments[0], *longer.segments.last().expect("pieces"));
        prop_assert!((first.start_pose().position - from.point_at(longer.depart_angle)).length() < 1e-6);
        prop_assert!((last.end_pose().position - to.point_at(longer.arrive_angle)).length() < 1e-6);
        prop_assert_eq!(longer.depart_angle, alternative.depart_angle);
        prop_assert_eq!(longer.arrive_angle, alternative.arrive_angle);
        let jog = longer.jog.expect("a jog");
        prop_assert_eq!(jog.extra, extra);
        prop_assert!((0..longer.segments.len()).filter(|&i| jog.holds(i)).all(|i| matches!(
            longer.segments[i], Segment::Arc(arc) if arc.radius == 4.0
        )));
    }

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
