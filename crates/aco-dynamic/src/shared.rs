//! The per-field part of leg enumeration, built once and shared by every leg and thread: the
//! hull index, the hull–hull tangents and wraps, which do not depend on a leg's circles, and per
//! circle the tangents and wraps between it and the hulls, which depend on that circle alone.

use std::borrow::Cow;
use std::collections::HashMap;
use std::fmt;
use std::ops::Deref;
use std::sync::{Arc, Mutex, MutexGuard, OnceLock, PoisonError};

use datamule_geometry::{
    DirectedCircle, HullIndex, Rotation, SafetyHull, Segment, tangent_hull_hull,
};

use crate::link::{Link, Waypoint, link_of, wrap_length_between};

/// Safety hulls indexed once for many legs: a [`HullIndex`] (a bounding-volume hierarchy over
/// the hull boxes) and caches of the hull–hull supporting tangents and of the wraps between
/// them, and per circle (bit for bit) of its tangents to and from the hulls and the wraps next
/// to them, filled lazily and shared by every leg planned on the field.
///
/// Pass it wherever the planners take hulls ([`crate::leg_alternatives`],
/// [`crate::plan_sub_path`], [`crate::time_sub_path`]): the results are bit-identical to
/// passing the plain slice, only faster when many legs share the field. It is `Send + Sync`
/// (each cache entry is a [`OnceLock`], computed by whichever thread needs it first; every
/// entry is a pure function of the hulls and its circle, so the order of evaluation changes
/// nothing), and it
/// dereferences to the hull slice.
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{AlternativeParams, SharedHulls, leg_alternatives};
/// use datamule_geometry::{DirectedCircle, Rotation, safety_hull};
/// use glam::DVec2;
/// let square = [DVec2::new(28.0, -6.0), DVec2::new(32.0, -6.0), DVec2::new(32.0, -2.0), DVec2::new(28.0, -2.0)];
/// let plain = vec![safety_hull(&square, 4.0, 4.0)?];
/// let shared = SharedHulls::new(plain.clone());
/// assert_eq!(shared.len(), 1);
/// let from = DirectedCircle::new(DVec2::new(0.0, 0.0), 4.0, Rotation::CounterClockwise)?;
/// let to = DirectedCircle::new(DVec2::new(60.0, 0.0), 4.0, Rotation::CounterClockwise)?;
/// let params = AlternativeParams::paper();
/// // The same alternatives, bit for bit, from the slice and from the shared index.
/// assert_eq!(
///     leg_alternatives(&from, &to, &plain, &params)?,
///     leg_alternatives(&from, &to, &shared, &params)?,
/// );
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct SharedHulls {
    index: HullIndex,
    /// Hull–hull links, by the two hull waypoints' keys ([`hull_key`]).
    links: LazyGrid<Option<Link>>,
    /// Hull–hull–hull wrap lengths: by the middle waypoint's key, then before × after.
    wraps: Box<[OnceLock<LazyGrid<Option<f64>>>]>,
    /// Per circle (by [`circle_key`]) the links between it and the hulls and the wraps next to
    /// them: a circle starts or ends many legs.
    circles: Mutex<HashMap<CircleKey, Arc<CircleLinks>>>,
}

impl Clone for SharedHulls {
    fn clone(&self) -> Self {
        Self {
            index: self.index.clone(),
            links: self.links.clone(),
            wraps: self.wraps.clone(),
            circles: Mutex::new(self.lock_circles().clone()),
        }
    }
}

/// A circle's bits: its centre and radius, and whether it turns clockwise.
pub(crate) type CircleKey = (u64, u64, u64, bool);

/// The key of `circle` in the caches: equal circles, bit for bit, share it.
pub(crate) fn circle_key(circle: &DirectedCircle) -> CircleKey {
    (
        circle.center.x.to_bits(),
        circle.center.y.to_bits(),
        circle.radius.to_bits(),
        circle.rotation == Rotation::Clockwise,
    )
}

/// One circle's links with the hulls and the wraps next to them, each computed on first use
/// (by the hull waypoints' keys, [`hull_key`]).
pub(crate) struct CircleLinks {
    /// The link from the circle to a hull waypoint.
    pub to_hull: Box<[OnceLock<Option<Link>>]>,
    /// The link from a hull waypoint to the circle.
    pub from_hull: Box<[OnceLock<Option<Link>>]>,
    /// The wrap around `middle` after the link from the circle, before the link to `after`:
    /// by middle × after.
    pub wraps_after: LazyGrid<Option<f64>>,
    /// The wrap around `middle` after the link from `before`, before the link to the circle:
    /// by before × middle.
    pub wraps_before: LazyGrid<Option<f64>>,
}

/// A hull slice given to a planner is indexed with a tree from this many hulls on (below, its
/// queries scan the hulls; [`SharedHulls::new`] always builds the tree).
pub const SLICE_TREE_MIN_HULLS: usize = 64;

/// Safety hulls as the planners take them: a slice, a `Vec` or an array of [`SafetyHull`]s
/// (indexed for the one call), or a [`SharedHulls`] (indexed once, borrowed).
///
/// Sealed: implemented by this crate only.
pub trait HullSet: sealed::Sealed {
    /// The hulls as a [`SharedHulls`]: borrowed when they already are one, else indexed now.
    fn shared_hulls(&self) -> Cow<'_, SharedHulls>;
}

impl SharedHulls {
    /// Indexes `hulls` ([`HullIndex::new`]); the tangent caches start empty.
    pub fn new(hulls: Vec<SafetyHull>) -> Self {
        Self::with_index(HullIndex::new(hulls))
    }

    /// Uses a given hull index (for example [`HullIndex::without_tree`], the brute-force
    /// reference); the tangent caches start empty.
    pub fn with_index(index: HullIndex) -> Self {
        let n_keys = 2 * index.len();
        Self {
            index,
            links: LazyGrid::new(n_keys, n_keys),
            wraps: (0..n_keys).map(|_| OnceLock::new()).collect(),
            circles: Mutex::new(HashMap::new()),
        }
    }

    /// The cached links and wraps of `circle` (empty on its first use).
    pub(crate) fn circle_links(&self, circle: &DirectedCircle) -> Arc<CircleLinks> {
        let n_keys = 2 * self.hulls().len();
        Arc::clone(
            self.lock_circles()
                .entry(circle_key(circle))
                .or_insert_with(|| {
                    Arc::new(CircleLinks {
                        to_hull: (0..n_keys).map(|_| OnceLock::new()).collect(),
                        from_hull: (0..n_keys).map(|_| OnceLock::new()).collect(),
                        wraps_after: LazyGrid::new(n_keys, n_keys),
                        wraps_before: LazyGrid::new(n_keys, n_keys),
                    })
                }),
        )
    }

    fn lock_circles(&self) -> MutexGuard<'_, HashMap<CircleKey, Arc<CircleLinks>>> {
        // An entry is inserted whole, so a panic elsewhere cannot leave one half-written.
        self.circles.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The hull index (the hulls, the hierarchy over their boxes, their neighbours).
    pub fn index(&self) -> &HullIndex {
        &self.index
    }

    /// The hulls, in the order given to [`SharedHulls::new`].
    pub fn hulls(&self) -> &[SafetyHull] {
        self.index.hulls()
    }

    /// The link between two hull waypoints (cached).
    pub(crate) fn hull_link(&self, (a, rotation_a): Hw, (b, rotation_b): Hw) -> Option<Link> {
        *self
            .links
            .get_or_init(hull_key(a, rotation_a), hull_key(b, rotation_b), || {
                let tangent =
                    tangent_hull_hull(&self.hulls()[a], rotation_a, &self.hulls()[b], rotation_b)
                        .ok()?;
                let link = link_of(tangent.tangent, tangent.from_corner, tangent.to_corner);
                Some(Link {
                    free: self.index.is_clear(&Segment::Line(link.line)),
                    ..link
                })
            })
    }

    /// The length of the wrap around `middle` between the hull links `before → middle` and
    /// `middle → after` (cached), `None` when a link is missing or the wrap enters a hull.
    pub(crate) fn hull_wrap_length(&self, before: Hw, middle: Hw, after: Hw) -> Option<f64> {
        let n_keys = 2 * self.hulls().len();
        let grid =
            self.wraps[hull_key(middle.0, middle.1)].get_or_init(|| LazyGrid::new(n_keys, n_keys));
        *grid.get_or_init(
            hull_key(before.0, before.1),
            hull_key(after.0, after.1),
            || {
                let arrive = self.hull_link(before, middle)?;
                let leave = self.hull_link(middle, after)?;
                wrap_length_between(&self.index, middle, &arrive, &leave)
            },
        )
    }

    /// The hull waypoint as a pair, if it is one.
    pub(crate) fn as_hull(waypoint: Waypoint) -> Option<Hw> {
        match waypoint {
            Waypoint::Hull(hull, rotation) => Some((hull, rotation)),
            _ => None,
        }
    }
}

/// A hull waypoint: the hull's index and the rotation around it.
pub(crate) type Hw = (usize, Rotation);

/// The key of a hull waypoint in the caches: `2 · hull`, plus one for clockwise.
pub(crate) fn hull_key(hull: usize, rotation: Rotation) -> usize {
    match rotation {
        Rotation::CounterClockwise => 2 * hull,
        Rotation::Clockwise => 2 * hull + 1,
    }
}

impl Deref for SharedHulls {
    type Target = [SafetyHull];

    fn deref(&self) -> &[SafetyHull] {
        self.hulls()
    }
}

impl PartialEq for SharedHulls {
    /// Equal when the hulls are (the index and the caches are derived from them).
    fn eq(&self, other: &Self) -> bool {
        self.index == other.index
    }
}

impl fmt::Debug for SharedHulls {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SharedHulls")
            .field("hulls", &self.hulls())
            .finish_non_exhaustive()
    }
}

impl From<Vec<SafetyHull>> for SharedHulls {
    fn from(hulls: Vec<SafetyHull>) -> Self {
        Self::new(hulls)
    }
}

impl<'a> IntoIterator for &'a SharedHulls {
    type Item = &'a SafetyHull;
    type IntoIter = std::slice::Iter<'a, SafetyHull>;

    fn into_iter(self) -> Self::IntoIter {
        self.hulls().iter()
    }
}

impl HullSet for SharedHulls {
    fn shared_hulls(&self) -> Cow<'_, SharedHulls> {
        Cow::Borrowed(self)
    }
}

impl HullSet for [SafetyHull] {
    /// Indexes a copy of the hulls for this call; below [`SLICE_TREE_MIN_HULLS`] hulls without
    /// the tree (building it costs more than one call's queries save; the answers are the same).
    fn shared_hulls(&self) -> Cow<'_, SharedHulls> {
        let hulls = self.to_vec();
        Cow::Owned(if hulls.len() < SLICE_TREE_MIN_HULLS {
            SharedHulls::with_index(HullIndex::without_tree(hulls))
        } else {
            SharedHulls::new(hulls)
        })
    }
}

impl HullSet for Vec<SafetyHull> {
    fn shared_hulls(&self) -> Cow<'_, SharedHulls> {
        self.as_slice().shared_hulls()
    }
}

impl<const N: usize> HullSet for [SafetyHull; N] {
    fn shared_hulls(&self) -> Cow<'_, SharedHulls> {
        self.as_slice().shared_hulls()
    }
}

mod sealed {
    /// Keeps [`super::HullSet`] implemented by this crate only.
    pub trait Sealed {}

    impl Sealed for super::SharedHulls {}
    impl Sealed for [datamule_geometry::SafetyHull] {}
    impl Sealed for Vec<datamule_geometry::SafetyHull> {}
    impl<const N: usize> Sealed for [datamule_geometry::SafetyHull; N] {}
}

/// A `rows × columns` table whose rows are allocated, and whose entries are computed, on first
/// use (each entry once, by whichever thread asks first).
#[derive(Clone)]
pub(crate) struct LazyGrid<T> {
    columns: usize,
    rows: Box<[OnceLock<LazyRow<T>>]>,
}

/// One row of a [`LazyGrid`]: its entries, each computed on first use.
type LazyRow<T> = Box<[OnceLock<T>]>;

impl<T> LazyGrid<T> {
    fn new(rows: usize, columns: usize) -> Self {
        Self {
            columns,
            rows: (0..rows).map(|_| OnceLock::new()).collect(),
        }
    }

    /// The entry at `(row, column)`, computed with `init` if it is the first request.
    pub(crate) fn get_or_init(&self, row: usize, column: usize, init: impl FnOnce() -> T) -> &T {
        let cells =
            self.rows[row].get_or_init(|| (0..self.columns).map(|_| OnceLock::new()).collect());
        cells[column].get_or_init(init)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<SharedHulls>();
    }

    #[test]
    fn lazy_grid_computes_each_entry_once() {
        let grid: LazyGrid<usize> = LazyGrid::new(3, 4);
        let mut calls = 0;
        for _ in 0..2 {
            for row in 0..3 {
                for column in 0..4 {
                    let value = *grid.get_or_init(row, column, || {
                        calls += 1;
                        10 * row + column
                    });
                    assert_eq!(value, 10 * row + column);
                }
            }
        }
        assert_eq!(calls, 12);
    }
}
