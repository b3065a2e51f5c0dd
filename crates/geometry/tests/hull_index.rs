//! `HullIndex` against a linear scan over every hull (issue #7: the index must change no result).

use datamule_geometry::{HullIndex, SafetyHull, Segment, TOUCH_TOLERANCE, safety_hull};
use glam::DVec2;
use proptest::prelude::*;

use crate::generators::{hull_margins, obstacle, segment};

const FIELD: f64 = 100.0;

/// The hulls `piece` enters, by asking every hull (no box test).
fn entered_linearly(hulls: &[SafetyHull], piece: &Segment) -> Vec<usize> {
    (0..hulls.len())
        .filter(|&hull| hulls[hull].enters(piece))
        .collect()
}

/// Whether two boxes overlap within the touch tolerance.
fn boxes_meet((low_a, high_a): (DVec2, DVec2), (low_b, high_b): (DVec2, DVec2)) -> bool {
    low_a.x <= high_b.x + TOUCH_TOLERANCE
        && low_a.y <= high_b.y + TOUCH_TOLERANCE
        && high_a.x >= low_b.x - TOUCH_TOLERANCE
        && high_a.y >= low_b.y - TOUCH_TOLERANCE
}

fn hulls_of(obstacles: &[Vec<DVec2>], d_safe: f64, r_min: f64) -> Vec<SafetyHull> {
    obstacles
        .iter()
        .filter_map(|points| safety_hull(points, d_safe, r_min).ok())
        .collect()
}

proptest! {
    #![proptest_config(datamule_testkit::proptest_config(128))]

    #[test]
    fn index_queries_equal_a_linear_scan(
        obstacles in prop::collection::vec(obstacle(FIELD, 12.0, 5), 0..40),
        (d_safe, r_min) in hull_margins(),
        pieces in prop::collection::vec(segment(FIELD), 1..12),
    ) {
        // Unmerged hulls, so they overlap often and the neighbour lists are not empty.
        let hulls = hulls_of(&obstacles, d_safe, r_min);
        let index = HullIndex::new(hulls.clone());
        prop_assert_eq!(index.hulls(), hulls.as_slice());
        for piece in &pieces {
            let expected = entered_linearly(&hulls, piece);
            prop_assert_eq!(index.entered_by(piece), expected.clone());
            prop_assert_eq!(index.is_clear(piece), expected.is_empty());
            for hull in 0..hulls.len() {
                prop_assert_eq!(index.enters(hull, piece), expected.contains(&hull));
            }
        }
        for hull in 0..hulls.len() {
            let expected: Vec<usize> = (0..hulls.len())
                .filter(|&other| other != hull && boxes_meet(hulls[hull].aabb(), hulls[other].aabb()))
                .collect();
            prop_assert_eq!(index.neighbours(hull), expected.as_slice());
            let with_self: Vec<usize> = (0..hulls.len())
                .filter(|&other| boxes_meet(hulls[hull].aabb(), hulls[other].aabb()))
                .collect();
            prop_assert_eq!(index.meeting(hulls[hull].aabb()), with_self);
        }
    }
}
