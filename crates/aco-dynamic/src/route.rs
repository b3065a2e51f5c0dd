//! Routes of one leg: the tangents and hull wraps between two directed circles through a
//! sequence of hull passes, built with `datamule-geometry`'s hull tangents and wraps.

use std::cell::RefCell;
use std::collections::BTreeMap;

use datamule_geometry::{
    DirectedCircle, Rotation, Segment, tangent_circle_hull, tangent_directed, tangent_hull_circle,
};

use crate::link::{Link, Waypoint, link_of, wrap_length_between};
use crate::shared::{CircleLinks, SharedHulls, hull_key};
use crate::{Alternative, Pass};
use std::sync::Arc;

/// Segments shorter than this (metres) are dropped from alternatives and sub-paths.
pub const MIN_SEGMENT_LENGTH: f64 = 1e-12;

/// One leg's circles over the field's [`SharedHulls`], with caches of the circle–hull and
/// circle–circle tangents and of the wraps next to them (the hull–hull ones are shared).
pub(crate) struct Field<'a> {
    pub shared: &'a SharedHulls,
    pub from: DirectedCircle,
    pub to: DirectedCircle,
    /// The field-wide caches of the links and wraps next to each circle alone.
    from_links: Arc<CircleLinks>,
    to_links: Arc<CircleLinks>,
    /// Links from a circle, indexed by `2 · key(y) + circle` (circle 0 for `From`, 1 for `To`).
    links_from_circle: RefCell<Vec<Option<Option<Link>>>>,
    /// Links from a hull to a circle, indexed by `2 · key(x) + circle`.
    links_to_circle: RefCell<Vec<Option<Option<Link>>>>,
    /// Wraps next to a circle (before or after is `From` or `To`).
    wraps: RefCell<BTreeMap<(usize, usize, usize), Option<f64>>>,
}

impl<'a> Field<'a> {
    pub fn new(from: DirectedCircle, to: DirectedCircle, shared: &'a SharedHulls) -> Self {
        let n_waypoints = 2 * shared.len() + 2;
        Self {
            shared,
            from,
            to,
            from_links: shared.circle_links(&from),
            to_links: shared.circle_links(&to),
            links_from_circle: RefCell::new(vec![None; 2 * n_waypoints]),
            links_to_circle: RefCell::new(vec![None; 2 * n_waypoints]),
            wraps: RefCell::new(BTreeMap::new()),
        }
    }

    /// Every hull waypoint, positive rotation first.
    pub fn hull_waypoints(&self) -> impl Iterator<Item = Waypoint> + '_ {
        (0..self.shared.len()).flat_map(|hull| {
            [Rotation::CounterClockwise, Rotation::Clockwise]
                .into_iter()
                .map(move |rotation| Waypoint::Hull(hull, rotation))
        })
    }

    /// The hulls (other than `skip`) that `segment` enters, ascending.
    pub fn blockers(&self, segment: &Segment, skip: [Option<usize>; 2]) -> Vec<usize> {
        let mut blockers = self.shared.index().entered_by(segment);
        blockers.retain(|&hull| !skip.contains(&Some(hull)));
        blockers
    }

    /// Whether `segment` stays out of every hull.
    pub fn is_free(&self, segment: &Segment) -> bool {
        self.shared.index().is_clear(segment)
    }

    /// The direction-correct tangent from `x` to `y` that touches each hull end on its
    /// boundary (a supporting line), the shortest if several do; `None` if there is none.
    pub fn connect(&self, x: Waypoint, y: Waypoint) -> Option<Link> {
        let (cache, key) = match (x, y) {
            (Waypoint::Hull(a, rotation_a), Waypoint::Hull(b, rotation_b)) => {
                return self.shared.hull_link((a, rotation_a), (b, rotation_b));
            }
            // A link between one circle and a hull: cached with the circle, for every leg.
            (Waypoint::From, Waypoint::Hull(hull, rotation)) => {
                return *self.from_links.to_hull[hull_key(hull, rotation)]
                    .get_or_init(|| self.compute_link(x, y));
            }
            (Waypoint::Hull(hull, rotation), Waypoint::To) => {
                return *self.to_links.from_hull[hull_key(hull, rotation)]
                    .get_or_init(|| self.compute_link(x, y));
            }
            (Waypoint::From, _) => (&self.links_from_circle, 2 * self.key(y)),
            (Waypoint::To, _) => (&self.links_from_circle, 2 * self.key(y) + 1),
            (_, Waypoint::From) => (&self.links_to_circle, 2 * self.key(x)),
        };
        if let Some(link) = cache.borrow()[key] {
            return link;
        }
        let link = self.compute_link(x, y);
        cache.borrow_mut()[key] = Some(link);
        link
    }

    /// The segments from `(from_corner, from_angle)` to `(to_corner, to_angle)` around `hull`
    /// in `rotation` (corner arcs joined by the hull's edges), or `None` for a bad corner.
    pub fn wrap(
        &self,
        hull: usize,
        rotation: Rotation,
        (from_corner, from_angle): (usize, f64),
        (to_corner, to_angle): (usize, f64),
    ) -> Option<Vec<Segment>> {
        self.shared[hull]
            .wrap(rotation, from_corner, from_angle, to_corner, to_angle)
            .ok()
    }

    /// The length of the wrap around hull waypoint `middle` between the links `before → middle`
    /// and `middle → after`, or `None` when a link is missing or the wrap enters a hull.
    pub fn wrap_length(&self, before: Waypoint, middle: Waypoint, after: Waypoint) -> Option<f64> {
        let hull_middle = SharedHulls::as_hull(middle)?;
        if let (Some(hull_before), Some(hull_after)) =
            (SharedHulls::as_hull(before), SharedHulls::as_hull(after))
        {
            return self
                .shared
                .hull_wrap_length(hull_before, hull_middle, hull_after);
        }
        let compute = || {
            self.connect(before, middle).and_then(|arrive| {
                let leave = self.connect(middle, after)?;
                wrap_length_between(self.shared.index(), hull_middle, &arrive, &leave)
            })
        };
        // Next to one circle and between hulls otherwise: cached with the circle.
        let middle_key = hull_key(hull_middle.0, hull_middle.1);
        match (before, after) {
            (Waypoint::From, Waypoint::Hull(hull, rotation)) => {
                return *self.from_links.wraps_after.get_or_init(
                    middle_key,
                    hull_key(hull, rotation),
                    compute,
                );
            }
            (Waypoint::Hull(hull, rotation), Waypoint::To) => {
                return *self.to_links.wraps_before.get_or_init(
                    hull_key(hull, rotation),
                    middle_key,
                    compute,
                );
            }
            _ => {}
        }
        let key = (self.key(before), self.key(middle), self.key(after));
        if let Some(length) = self.wraps.borrow().get(&key) {
            return *length;
        }
        let length = compute();
        self.wraps.borrow_mut().insert(key, length);
        length
    }

    /// The alternative through `passes`, or `None` if a tangent is missing or a piece enters a
    /// hull.
    pub fn build(&self, passes: &[Pass]) -> Option<Alternative> {
        let mut waypoints = Vec::with_capacity(passes.len() + 2);
        waypoints.push(Waypoint::From);
        waypoints.extend(
            passes
                .iter()
                .map(|pass| Waypoint::Hull(pass.hull, pass.rotation)),
        );
        waypoints.push(Waypoint::To);
        let links: Vec<Link> = waypoints
            .windows(2)
            .map(|pair| self.connect(pair[0], pair[1]))
            .collect::<Option<_>>()?;
        let mut segments = Vec::new();
        for (index, link) in links.iter().enumerate() {
            if !link.free {
                return None;
            }
            segments.push(Segment::Line(link.line));
            if let Some(next) = links.get(index + 1) {
                let pass = passes[index];
                let wrap = self.wrap(
                    pass.hull,
                    pass.rotation,
                    (link.to_corner, link.to_angle),
                    (next.from_corner, next.from_angle),
                )?;
                if !wrap.iter().all(|piece| self.is_free(piece)) {
                    return None;
                }
                segments.extend(wrap);
            }
        }
        segments.retain(|piece| piece.length() > MIN_SEGMENT_LENGTH);
        let first = links.first()?;
        let last = links.last()?;
        Some(Alternative {
            length: segments.iter().map(Segment::length).sum(),
            segments,
            depart_angle: first.from_angle,
            arrive_angle: last.to_angle,
            passes: passes.to_vec(),
            jog: None,
        })
    }

    fn key(&self, waypoint: Waypoint) -> usize {
        match waypoint {
            Waypoint::From => 0,
            Waypoint::To => 1,
            Waypoint::Hull(hull, Rotation::CounterClockwise) => 2 + 2 * hull,
            Waypoint::Hull(hull, Rotation::Clockwise) => 3 + 2 * hull,
        }
    }

    fn circle(&self, waypoint: Waypoint) -> Option<&DirectedCircle> {
        match waypoint {
            Waypoint::From => Some(&self.from),
            Waypoint::To => Some(&self.to),
            Waypoint::Hull(..) => None,
        }
    }

    /// The supporting direction-correct tangent of `datamule-geometry` for a pair with at
    /// least one circle (hull pairs come from [`SharedHulls`]).
    fn compute_link(&self, x: Waypoint, y: Waypoint) -> Option<Link> {
        let link = match (x, y) {
            (Waypoint::Hull(a, rotation_a), Waypoint::Hull(b, rotation_b)) => {
                return self.shared.hull_link((a, rotation_a), (b, rotation_b));
            }
            (Waypoint::Hull(hull, rotation), other) => {
                let tangent =
                    tangent_hull_circle(&self.shared[hull], rotation, self.circle(other)?).ok()?;
                link_of(tangent.tangent, tangent.corner, 0)
            }
            (other, Waypoint::Hull(hull, rotation)) => {
                let tangent =
                    tangent_circle_hull(self.circle(other)?, &self.shared[hull], rotation).ok()?;
                link_of(tangent.tangent, 0, tangent.corner)
            }
            (a, b) => link_of(
                tangent_directed(self.circle(a)?, self.circle(b)?).ok()?,
                0,
                0,
            ),
        };
        Some(Link {
            free: self.is_free(&Segment::Line(link.line)),
            ..link
        })
    }
}

/// A total order key for a route.
pub(crate) fn route_key(passes: &[Pass]) -> Vec<(usize, u8)> {
    passes
        .iter()
        .map(|pass| {
            let side = match pass.rotation {
                Rotation::CounterClockwise => 0,
                Rotation::Clockwise => 1,
            };
            (pass.hull, side)
        })
        .collect()
}

/// The hull waypoint of a route, if it is one.
pub(crate) fn hull_of(waypoint: Waypoint) -> Option<usize> {
    match waypoint {
        Waypoint::Hull(hull, _) => Some(hull),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use datamule_geometry::safety_hull;
    use glam::DVec2;

    /// Everything a [`Field`] caches per circle for one leg, as exact bits: the links from
    /// `From` and to `To` for every hull waypoint, and the wraps next to either circle; through
    /// the caches, or (`direct`) computed from the tangents without them.
    fn values(field: &Field<'_>, direct: bool) -> Vec<Option<[u64; 8]>> {
        let bits = |link: Option<Link>| {
            link.map(|link| {
                [
                    link.line.from.x.to_bits(),
                    link.line.from.y.to_bits(),
                    link.line.to.x.to_bits(),
                    link.line.to.y.to_bits(),
                    link.from_angle.to_bits(),
                    link.to_angle.to_bits(),
                    (link.from_corner * 2 + link.to_corner) as u64,
                    u64::from(link.free),
                ]
            })
        };
        let link = |x, y| {
            if direct {
                field.compute_link(x, y)
            } else {
                field.connect(x, y)
            }
        };
        let wrap = |before, middle, after| {
            let length = if direct {
                let hull = SharedHulls::as_hull(middle).expect("a hull");
                field.compute_link(before, middle).and_then(|arrive| {
                    let leave = field.compute_link(middle, after)?;
                    wrap_length_between(field.shared.index(), hull, &arrive, &leave)
                })
            } else {
                field.wrap_length(before, middle, after)
            };
            length.map(|length| [length.to_bits(), 0, 0, 0, 0, 0, 0, 0])
        };
        let hulls: Vec<Waypoint> = field.hull_waypoints().collect();
        let mut values = Vec::new();
        for &m in &hulls {
            values.push(bits(link(Waypoint::From, m)));
            values.push(bits(link(m, Waypoint::To)));
            values.push(wrap(Waypoint::From, m, Waypoint::To));
            for &other in &hulls {
                values.push(wrap(Waypoint::From, m, other));
                values.push(wrap(other, m, Waypoint::To));
            }
        }
        values
    }

    /// The circle caches shared by every leg on a field give, bit for bit, what the tangents
    /// give without them, whichever legs asked first: the cache keys tell every hull waypoint,
    /// rotation and circle apart.
    #[test]
    fn circle_caches_match_fresh_fields() {
        let square = |x: f64, y: f64| {
            let corners = [(0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)];
            let points: Vec<DVec2> = corners
                .iter()
                .map(|&(dx, dy)| DVec2::new(x + dx, y + dy))
                .collect();
            safety_hull(&points, 2.0, 4.0).expect("valid obstacle")
        };
        let hulls = vec![square(20.0, 0.0), square(30.0, 14.0), square(12.0, 24.0)];
        let circle = |x: f64, y: f64, rotation| {
            DirectedCircle::new(DVec2::new(x, y), 4.0, rotation).expect("valid circle")
        };
        let circles = [
            circle(0.0, 0.0, Rotation::CounterClockwise),
            circle(50.0, 5.0, Rotation::Clockwise),
            circle(40.0, 40.0, Rotation::CounterClockwise),
            circle(0.0, 40.0, Rotation::Clockwise),
            // The first circle turning the other way: its own cache entry.
            circle(0.0, 0.0, Rotation::Clockwise),
        ];
        let shared = SharedHulls::new(hulls.clone());
        let mut found = 0;
        for from in 0..circles.len() {
            for to in (0..circles.len()).rev().filter(|&to| to != from) {
                let cached = Field::new(circles[from], circles[to], &shared);
                let expected = values(&cached, true);
                found += expected.iter().flatten().count();
                assert_eq!(values(&cached, false), expected, "leg {from} -> {to}");
            }
        }
        assert!(
            found > 500,
            "too few links and wraps exist to test anything: {found}"
        );
    }
}
