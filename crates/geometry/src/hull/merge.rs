//! Step 2 of the safety hulls: merging the hulls that overlap, first pair in index order first.

use std::collections::BTreeSet;

use glam::DVec2;

use super::index::indexable;
use super::{SafetyHull, TOUCH_TOLERANCE};

/// Merges overlapping hulls, the first overlapping pair in index order first, until no two
/// overlap (step 2 of [`super::safety_hulls`]).
///
/// Hulls keep their index (`None` once absorbed), so index order is the order of the list
/// the merges leave. The pairs whose boxes meet ([`hull_box`]) are the candidates: those not
/// tested yet and those tested and overlapping are kept in two ordered sets, so each pair is
/// tested once between changes of its hulls, and a merge replaces only the merged hulls'
/// pairs (its box compared with every live box). Before, every merge rebuilt the pairs of all
/// hulls and tested them again from the first: 20 000 obstacles took minutes.
///
/// `build` makes the hull of a merged group from its points and sources (`None`: keep the
/// pair apart and stop merging), `overlap` is the test of two hulls; the caller's, so that this
/// module needs nothing of the construction.
pub(super) fn merge_overlapping(
    hulls: Vec<SafetyHull>,
    build: impl Fn(&[DVec2], Vec<usize>) -> Option<SafetyHull>,
    overlap: impl Fn(&SafetyHull, &SafetyHull) -> bool,
) -> Vec<SafetyHull> {
    let mut boxes: Vec<(DVec2, DVec2)> = hulls.iter().map(hull_box).collect();
    let mut live: Vec<Option<SafetyHull>> = hulls.into_iter().map(Some).collect();
    let mut untested: BTreeSet<(usize, usize)> = BTreeSet::new();
    let mut overlapping: BTreeSet<(usize, usize)> = BTreeSet::new();
    let mut partners: Vec<Vec<usize>> = vec![Vec::new(); live.len()];
    for (first, second) in crate::meeting_pairs(&boxes) {
        untested.insert((first, second));
        partners[first].push(second);
        partners[second].push(first);
    }
    loop {
        // The first overlapping pair: test the untested pairs before the first known overlap.
        let next = loop {
            let known = overlapping.first().copied();
            match untested.first().copied() {
                Some(pair) if known.is_none_or(|known| pair < known) => {
                    untested.remove(&pair);
                    if let (Some(a), Some(b)) = (&live[pair.0], &live[pair.1])
                        && overlap(a, b)
                    {
                        overlapping.insert(pair);
                    }
                }
                _ => break known,
            }
        };
        let Some((first, second)) = next else {
            break;
        };
        let (Some(kept), Some(absorbed)) = (&live[first], &live[second]) else {
            break;
        };
        let mut points = kept.obstacle.clone();
        points.extend_from_slice(&absorbed.obstacle);
        let mut sources = kept.sources.clone();
        sources.extend_from_slice(&absorbed.sources);
        sources.sort_unstable();
        // The points are finite and non-empty, so building cannot fail; keep the pair apart
        // rather than panic if it ever did.
        let Some(merged) = build(&points, sources) else {
            break;
        };
        for gone in [first, second] {
            for partner in std::mem::take(&mut partners[gone]) {
                let pair = (gone.min(partner), gone.max(partner));
                untested.remove(&pair);
                overlapping.remove(&pair);
            }
        }
        boxes[first] = hull_box(&merged);
        live[first] = Some(merged);
        live[second] = None;
        for other in (0..live.len()).filter(|&other| other != first && live[other].is_some()) {
            let candidate = !indexable(boxes[first])
                || !indexable(boxes[other])
                || crate::pairs::meet(boxes[first], boxes[other]);
            if candidate {
                untested.insert((first.min(other), first.max(other)));
                partners[first].push(other);
                partners[other].push(first);
            }
        }
    }
    live.into_iter().flatten().collect()
}

/// A hull's bounding box grown by [`TOUCH_TOLERANCE`] and a relative `1e-9` for rounding:
/// overlapping hulls have meeting boxes.
fn hull_box(hull: &SafetyHull) -> (DVec2, DVec2) {
    let (low, high) = hull.aabb();
    let scale = 1.0 + low.abs().max_element().max(high.abs().max_element());
    let pad = DVec2::splat(TOUCH_TOLERANCE + 1e-9 * scale);
    (low - pad, high + pad)
}
