//! Which of many boxes meet: the candidate pairs of an all-pairs check, in `O(n log n + pairs)`.

use glam::DVec2;
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};

use crate::hull::index::indexable;

/// Every pair `(i, j)`, `i < j`, ascending, of boxes `(low, high)` that meet (share a point,
/// borders included), found with a parry2d bounding-volume hierarchy instead of comparing every
/// pair.
///
/// A box that is not finite, not ordered or reaches beyond [`crate::MAX_INDEXED_COORDINATE`] is kept
/// out of the tree and paired with every other box, so the result is a superset of the meeting
/// pairs that callers filter with their exact test; for ordinary boxes it is exactly the meeting
/// pairs.
///
/// # Examples
/// ```
/// use datamule_geometry::meeting_pairs;
/// use glam::DVec2;
/// let unit = |x: f64| (DVec2::new(x, 0.0), DVec2::new(x + 1.0, 1.0));
/// // Boxes at x = 0, 0.5 and 3: only the first two meet.
/// assert_eq!(meeting_pairs(&[unit(0.0), unit(0.5), unit(3.0)]), vec![(0, 1)]);
/// // Touching borders count as meeting.
/// assert_eq!(meeting_pairs(&[unit(0.0), unit(1.0)]), vec![(0, 1)]);
/// ```
///
/// # Algorithm
/// 1. Build a binned-SAH [`Bvh`] over the indexable boxes (leaf `i` is the `i`-th of them).
/// 2. Query the tree with each indexable box, keeping the later boxes that meet it exactly.
/// 3. Pair each unindexable box with every other box; sort and deduplicate.
pub fn meeting_pairs(boxes: &[(DVec2, DVec2)]) -> Vec<(usize, usize)> {
    let (indexed, unindexed): (Vec<usize>, Vec<usize>) =
        (0..boxes.len()).partition(|&index| indexable(boxes[index]));
    let tree = Bvh::from_iter(
        BvhBuildStrategy::Binned,
        indexed
            .iter()
            .enumerate()
            .map(|(leaf, &index)| (leaf, Aabb::new(boxes[index].0, boxes[index].1))),
    );
    let mut pairs = Vec::new();
    for &first in &indexed {
        let (low, high) = boxes[first];
        let query = Aabb::new(low, high);
        for leaf in tree.intersect_aabb(&query) {
            let Some(&second) = indexed.get(leaf as usize) else {
                continue;
            };
            if second > first && meet(boxes[first], boxes[second]) {
                pairs.push((first, second));
            }
        }
    }
    for &lone in &unindexed {
        for other in (0..boxes.len()).filter(|&other| other != lone) {
            pairs.push((lone.min(other), lone.max(other)));
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

/// Whether two boxes share a point.
pub(crate) fn meet((low_a, high_a): (DVec2, DVec2), (low_b, high_b): (DVec2, DVec2)) -> bool {
    low_a.x <= high_b.x && low_b.x <= high_a.x && low_a.y <= high_b.y && low_b.y <= high_a.y
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The brute-force reference: every pair tested.
    fn all_pairs(boxes: &[(DVec2, DVec2)]) -> Vec<(usize, usize)> {
        let mut pairs = Vec::new();
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                if !indexable(boxes[i]) || !indexable(boxes[j]) || meet(boxes[i], boxes[j]) {
                    pairs.push((i, j));
                }
            }
        }
        pairs
    }

    #[test]
    fn agrees_with_all_pairs_on_a_dense_random_set() {
        // A deterministic pseudo-random set of 400 boxes, many overlapping.
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let boxes: Vec<(DVec2, DVec2)> = (0..400)
            .map(|_| {
                let low = DVec2::new(100.0 * next(), 100.0 * next());
                (low, low + DVec2::new(5.0 * next(), 5.0 * next()))
            })
            .collect();
        let found = meeting_pairs(&boxes);
        assert!(found.len() > 100, "the set is dense: {} pairs", found.len());
        assert_eq!(found, all_pairs(&boxes));
    }

    #[test]
    fn huge_and_non_finite_boxes_pair_with_everything() {
        let small = (DVec2::ZERO, DVec2::ONE);
        let far = (DVec2::splat(1e200), DVec2::splat(1e200));
        let nan = (DVec2::NAN, DVec2::NAN);
        let boxes = [small, far, (DVec2::splat(10.0), DVec2::splat(11.0)), nan];
        assert_eq!(
            meeting_pairs(&boxes),
            vec![(0, 1), (0, 3), (1, 2), (1, 3), (2, 3)]
        );
        assert_eq!(meeting_pairs(&boxes), all_pairs(&boxes));
    }
}
