//! A bounding-volume hierarchy over safety hulls: which hulls a path piece can enter, and which
//! hulls can touch each other.

use std::ops::Deref;
use std::sync::OnceLock;

use glam::DVec2;
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};

use super::{SafetyHull, TOUCH_TOLERANCE};
use crate::Segment;

/// Hulls whose bounding box reaches beyond this coordinate (metres, in absolute value) are kept
/// out of the hierarchy and checked one by one, so the tree's box arithmetic (centres, areas)
/// never overflows.
pub const MAX_INDEXED_COORDINATE: f64 = 1e100;

/// Safety hulls with a bounding-volume hierarchy over their bounding boxes (parry2d's
/// [`Bvh`]), built once, for the queries a planner repeats for every tangent and wrap.
///
/// Every query gives exactly what a linear scan over all hulls gives: a hull is a candidate
/// when its [`SafetyHull::aabb`] and the piece's box meet within [`TOUCH_TOLERANCE`] (the boxes
/// in the tree are the hull boxes grown by [`TOUCH_TOLERANCE`], and each candidate is checked
/// against its exact box again), and it is reported when [`SafetyHull::enters`] says so.
/// Hulls with non-finite or huge boxes ([`MAX_INDEXED_COORDINATE`]) are checked linearly.
///
/// It dereferences to the hull slice, in the order given.
///
/// # Examples
/// ```
/// use datamule_geometry::{HullIndex, Line, Segment, safety_hull};
/// use glam::DVec2;
/// let square = |x: f64| {
///     [DVec2::new(x, 0.0), DVec2::new(x + 2.0, 0.0), DVec2::new(x + 2.0, 2.0), DVec2::new(x, 2.0)]
/// };
/// let hulls = vec![safety_hull(&square(0.0), 3.0, 2.0)?, safety_hull(&square(40.0), 3.0, 2.0)?];
/// let index = HullIndex::new(hulls);
/// assert_eq!(index.len(), 2);
/// // A line through both obstacles enters both hulls, ascending.
/// let line = Segment::Line(Line { from: DVec2::new(-10.0, 1.0), to: DVec2::new(50.0, 1.0) });
/// assert_eq!(index.entered_by(&line), vec![0, 1]);
/// // A line far above enters none; the hulls are too far apart to touch.
/// let above = Segment::Line(Line { from: DVec2::new(-10.0, 30.0), to: DVec2::new(50.0, 30.0) });
/// assert!(index.is_clear(&above));
/// assert!(index.neighbours(0).is_empty());
/// # Ok::<(), datamule_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone)]
pub struct HullIndex {
    hulls: Vec<SafetyHull>,
    /// Each hull's [`SafetyHull::aabb`].
    boxes: Vec<(DVec2, DVec2)>,
    /// The hierarchy over the boxes of the hulls in `indexed`; leaf `i` is hull `indexed[i]`.
    tree: Bvh,
    /// The hulls in the tree, ascending.
    indexed: Vec<usize>,
    /// Hulls with non-finite or huge boxes, ascending: always checked.
    unindexed: Vec<usize>,
    /// For each hull, the other hulls whose boxes meet its own, ascending.
    /// Computed on first use (many callers never ask).
    neighbours: Vec<OnceLock<Vec<usize>>>,
}

impl HullIndex {
    /// Indexes `hulls` (any hulls: empty, non-finite or huge ones are checked linearly).
    ///
    /// # Algorithm
    /// 1. Compute every hull's [`SafetyHull::aabb`].
    /// 2. Build a binned-SAH [`Bvh`] over the finite boxes within [`MAX_INDEXED_COORDINATE`],
    ///    each grown by [`TOUCH_TOLERANCE`].
    /// 3. Each hull's neighbours come from a query of the tree with its box, on first use.
    pub fn new(hulls: Vec<SafetyHull>) -> Self {
        Self::build(hulls, true)
    }

    /// The same queries without the tree: every query scans every hull (the brute-force
    /// reference the index is tested against; slower from a few dozen hulls on).
    pub fn without_tree(hulls: Vec<SafetyHull>) -> Self {
        Self::build(hulls, false)
    }

    fn build(hulls: Vec<SafetyHull>, with_tree: bool) -> Self {
        let boxes: Vec<(DVec2, DVec2)> = hulls.iter().map(SafetyHull::aabb).collect();
        let (indexed, unindexed): (Vec<usize>, Vec<usize>) =
            (0..hulls.len()).partition(|&hull| with_tree && indexable(boxes[hull]));
        // Dense leaf ids: parry's `from_iter` assumes ids 0 and 1 when it has one or two leaves.
        let tree = Bvh::from_iter(
            BvhBuildStrategy::Binned,
            indexed.iter().enumerate().map(|(leaf, &hull)| {
                let (low, high) = boxes[hull];
                (
                    leaf,
                    Aabb::new(
                        low - DVec2::splat(TOUCH_TOLERANCE),
                        high + DVec2::splat(TOUCH_TOLERANCE),
                    ),
                )
            }),
        );
        let neighbours = (0..hulls.len()).map(|_| OnceLock::new()).collect();
        Self {
            hulls,
            boxes,
            tree,
            indexed,
            unindexed,
            neighbours,
        }
    }

    /// The hulls, in the order given to [`HullIndex::new`].
    pub fn hulls(&self) -> &[SafetyHull] {
        &self.hulls
    }

    /// The hulls (indices, ascending) whose bounding boxes meet the box `(low, high)` within
    /// [`TOUCH_TOLERANCE`].
    pub fn meeting(&self, (low, high): (DVec2, DVec2)) -> Vec<usize> {
        let mut found: Vec<usize> = self.candidates((low, high)).collect();
        found.sort_unstable();
        found
    }

    /// The hulls (indices, ascending) that `piece` enters ([`SafetyHull::enters`]).
    pub fn entered_by(&self, piece: &Segment) -> Vec<usize> {
        let mut found: Vec<usize> = self
            .candidates(piece_box(piece))
            .filter(|&hull| self.hulls[hull].enters(piece))
            .collect();
        found.sort_unstable();
        found
    }

    /// Whether `piece` stays out of every hull.
    pub fn is_clear(&self, piece: &Segment) -> bool {
        !self
            .candidates(piece_box(piece))
            .any(|hull| self.hulls[hull].enters(piece))
    }

    /// Whether `piece` enters hull `hull` (the box test first), `false` for an index out of
    /// range.
    pub fn enters(&self, hull: usize, piece: &Segment) -> bool {
        match (self.hulls.get(hull), self.boxes.get(hull)) {
            (Some(safety_hull), Some(&hull_box)) => {
                boxes_meet(piece_box(piece), hull_box) && safety_hull.enters(piece)
            }
            _ => false,
        }
    }

    /// The other hulls (ascending) whose bounding boxes meet hull `hull`'s within
    /// [`TOUCH_TOLERANCE`]: the only ones a path along its boundary can enter. Empty for an
    /// index out of range.
    pub fn neighbours(&self, hull: usize) -> &[usize] {
        self.neighbours.get(hull).map_or(&[], |cell| {
            cell.get_or_init(|| {
                let mut found = self.meeting(self.boxes[hull]);
                found.retain(|&other| other != hull);
                found
            })
        })
    }

    /// The hulls whose boxes meet `query`, in no particular order.
    fn candidates(&self, query: (DVec2, DVec2)) -> impl Iterator<Item = usize> + '_ {
        let query_box = Aabb::new(query.0, query.1);
        let from_tree: Vec<usize> = if query.0.is_nan() || query.1.is_nan() {
            Vec::new()
        } else {
            self.tree
                .intersect_aabb(&query_box)
                .filter_map(|leaf| self.indexed.get(leaf as usize).copied())
                .collect()
        };
        from_tree
            .into_iter()
            .chain(self.unindexed.iter().copied())
            .filter(move |&hull| boxes_meet(query, self.boxes[hull]))
    }
}

impl Deref for HullIndex {
    type Target = [SafetyHull];

    fn deref(&self) -> &[SafetyHull] {
        &self.hulls
    }
}

impl PartialEq for HullIndex {
    /// Equal when the hulls are (the index is derived from them).
    fn eq(&self, other: &Self) -> bool {
        self.hulls == other.hulls
    }
}

impl From<Vec<SafetyHull>> for HullIndex {
    fn from(hulls: Vec<SafetyHull>) -> Self {
        Self::new(hulls)
    }
}

impl<'a> IntoIterator for &'a HullIndex {
    type Item = &'a SafetyHull;
    type IntoIter = std::slice::Iter<'a, SafetyHull>;

    fn into_iter(self) -> Self::IntoIter {
        self.hulls.iter()
    }
}

/// Whether two boxes meet (within [`TOUCH_TOLERANCE`]).
pub(crate) fn boxes_meet((low_a, high_a): (DVec2, DVec2), (low_b, high_b): (DVec2, DVec2)) -> bool {
    low_a.x <= high_b.x + TOUCH_TOLERANCE
        && low_a.y <= high_b.y + TOUCH_TOLERANCE
        && high_a.x >= low_b.x - TOUCH_TOLERANCE
        && high_a.y >= low_b.y - TOUCH_TOLERANCE
}

/// A bounding box of a path piece (the whole circle for arcs).
pub(crate) fn piece_box(piece: &Segment) -> (DVec2, DVec2) {
    match piece {
        Segment::Line(line) => (line.from.min(line.to), line.from.max(line.to)),
        Segment::Arc(arc) => (
            arc.center - DVec2::splat(arc.radius),
            arc.center + DVec2::splat(arc.radius),
        ),
    }
}

/// Whether a box can go into a tree: finite, ordered, within [`MAX_INDEXED_COORDINATE`] (the
/// hull index's and [`crate::meeting_pairs`]'s rule).
pub(crate) fn indexable((low, high): (DVec2, DVec2)) -> bool {
    low.is_finite()
        && high.is_finite()
        && low.x <= high.x
        && low.y <= high.y
        && low.abs().max_element() <= MAX_INDEXED_COORDINATE
        && high.abs().max_element() <= MAX_INDEXED_COORDINATE
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Line, safety_hull};

    fn square_at(x: f64, y: f64) -> SafetyHull {
        let corners = [
            DVec2::new(x, y),
            DVec2::new(x + 2.0, y),
            DVec2::new(x + 2.0, y + 2.0),
            DVec2::new(x, y + 2.0),
        ];
        safety_hull(&corners, 3.0, 2.0).expect("a square makes a hull")
    }

    fn line(from: (f64, f64), to: (f64, f64)) -> Segment {
        Segment::Line(Line {
            from: DVec2::new(from.0, from.1),
            to: DVec2::new(to.0, to.1),
        })
    }

    #[test]
    fn reports_blockers_ascending_whatever_the_tree_order() {
        let hulls: Vec<SafetyHull> = (0..12)
            .rev()
            .map(|i| square_at(20.0 * i as f64, 0.0))
            .collect();
        let index = HullIndex::new(hulls);
        let across = line((-10.0, 1.0), (300.0, 1.0));
        assert_eq!(index.entered_by(&across), (0..12).collect::<Vec<_>>());
        let part = line((35.0, 1.0), (85.0, 1.0));
        // Squares at x = 40, 60, 80 are hulls 12 - 1 - 2 = 9, 8, 7.
        assert_eq!(index.entered_by(&part), vec![7, 8, 9]);
    }

    #[test]
    fn neighbours_are_the_hulls_whose_boxes_meet() {
        // Boxes of half-width 1 + 3 = 4 around each square's centre: 6 m apart meet, 20 m not.
        let index = HullIndex::new(vec![
            square_at(0.0, 0.0),
            square_at(6.0, 0.0),
            square_at(40.0, 0.0),
        ]);
        assert_eq!(index.neighbours(0), &[1]);
        assert_eq!(index.neighbours(1), &[0]);
        assert!(index.neighbours(2).is_empty());
        assert!(index.neighbours(3).is_empty());
    }

    /// The linear scan the index must agree with.
    fn linear(index: &HullIndex, piece: &Segment) -> Vec<usize> {
        (0..index.len())
            .filter(|&hull| {
                boxes_meet(piece_box(piece), index.hulls()[hull].aabb())
                    && index.hulls()[hull].enters(piece)
            })
            .collect()
    }

    #[test]
    fn checks_hulls_outside_the_tree_linearly() {
        let mut far = square_at(0.0, 0.0);
        for corner in &mut far.corners {
            *corner *= 1e101;
        }
        let mut broken = square_at(0.0, 0.0);
        broken.corners[0].x = f64::NAN;
        let index = HullIndex::new(vec![square_at(0.0, 0.0), far, broken]);
        assert!(index.unindexed.contains(&1));
        let near = line((-10.0, 1.0), (10.0, 1.0));
        assert_eq!(index.entered_by(&near), linear(&index, &near));
        assert!(index.entered_by(&near).contains(&0));
        let far_line = line((-1e102, 1e101), (1e102, 1e101));
        assert!(index.hulls()[1].enters(&far_line));
        assert_eq!(index.entered_by(&far_line), linear(&index, &far_line));
        assert!(index.entered_by(&far_line).contains(&1));
        assert!(!index.enters(7, &near));
    }

    #[test]
    fn a_nan_piece_enters_nothing_and_does_not_panic() {
        let index = HullIndex::new(vec![square_at(0.0, 0.0)]);
        let nan = line((f64::NAN, 0.0), (1.0, 1.0));
        assert_eq!(index.entered_by(&nan), linear(&index, &nan));
        assert_eq!(index.is_clear(&nan), linear(&index, &nan).is_empty());
    }

    #[test]
    fn without_tree_scans_every_hull_and_agrees() {
        let hulls: Vec<SafetyHull> = (0..6).map(|i| square_at(5.0 * i as f64, 0.0)).collect();
        let linear_index = HullIndex::without_tree(hulls.clone());
        let tree_index = HullIndex::new(hulls);
        assert_eq!(linear_index.unindexed, (0..6).collect::<Vec<_>>());
        assert!(tree_index.unindexed.is_empty());
        let across = line((-10.0, 1.0), (12.0, 1.0));
        assert_eq!(
            linear_index.entered_by(&across),
            tree_index.entered_by(&across)
        );
        for hull in 0..6 {
            assert_eq!(linear_index.neighbours(hull), tree_index.neighbours(hull));
        }
    }

    #[test]
    fn empty_index_answers_nothing() {
        let index = HullIndex::new(Vec::new());
        assert!(index.is_empty());
        assert!(index.is_clear(&line((0.0, 0.0), (1.0, 1.0))));
        assert!(index.meeting((DVec2::ZERO, DVec2::ONE)).is_empty());
    }
}
