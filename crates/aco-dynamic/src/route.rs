//! Routes of one leg: the tangents and hull wraps between two directed circles through a
//! sequence of hull passes, built with `datamule-geometry`'s hull tangents and wraps.

use std::cell::RefCell;
use std::collections::BTreeMap;

use datamule_geometry::{
    DirectedCircle, Line, Rotation, SafetyHull, Segment, TOUCH_TOLERANCE, Tangent,
    tangent_circle_hull, tangent_directed, tangent_hull_circle, tangent_hull_hull,
};
use glam::DVec2;

use crate::{Alternative, Pass};

/// Segments shorter than this (metres) are dropped from alternatives and sub-paths.
pub const MIN_SEGMENT_LENGTH: f64 = 1e-12;

/// One waypoint of a route: the leg's two circles or a hull passed in a rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Waypoint {
    From,
    To,
    Hull(usize, Rotation),
}

/// The tangent from one waypoint to the next, with the corner circles it touches.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Link {
    pub line: Line,
    pub from_corner: usize,
    pub from_angle: f64,
    pub to_corner: usize,
    pub to_angle: f64,
    /// Whether the tangent stays out of every hull.
    pub free: bool,
}

/// The leg's circles and the hulls, with caches of the tangents computed so far.
pub(crate) struct Field<'a> {
    pub hulls: &'a [SafetyHull],
    pub from: DirectedCircle,
    pub to: DirectedCircle,
    boxes: Vec<(DVec2, DVec2)>,
    /// For each hull, the other hulls whose bounding boxes meet its own: the only ones a wrap
    /// around it can enter.
    neighbours: Vec<Vec<usize>>,
    /// Tangents computed so far, indexed by `key(x) * n_waypoints + key(y)`.
    links: RefCell<Vec<Option<Option<Link>>>>,
    wraps: RefCell<BTreeMap<(usize, usize, usize), Option<f64>>>,
}

impl<'a> Field<'a> {
    pub fn new(from: DirectedCircle, to: DirectedCircle, hulls: &'a [SafetyHull]) -> Self {
        let boxes: Vec<(DVec2, DVec2)> = hulls.iter().map(SafetyHull::aabb).collect();
        let neighbours = (0..hulls.len())
            .map(|hull| {
                (0..hulls.len())
                    .filter(|&other| other != hull && boxes_meet(boxes[hull], boxes[other]))
                    .collect()
            })
            .collect();
        Self {
            hulls,
            from,
            to,
            boxes,
            neighbours,
            links: RefCell::new(vec![None; (2 * hulls.len() + 2).pow(2)]),
            wraps: RefCell::new(BTreeMap::new()),
        }
    }

    /// Every hull waypoint, positive rotation first.
    pub fn hull_waypoints(&self) -> impl Iterator<Item = Waypoint> + '_ {
        (0..self.hulls.len()).flat_map(|hull| {
            [Rotation::CounterClockwise, Rotation::Clockwise]
                .into_iter()
                .map(move |rotation| Waypoint::Hull(hull, rotation))
        })
    }

    /// The hulls (other than `skip`) that `segment` enters, ascending.
    pub fn blockers(&self, segment: &Segment, skip: [Option<usize>; 2]) -> Vec<usize> {
        let piece_box = segment_box(segment);
        (0..self.hulls.len())
            .filter(|&hull| !skip.contains(&Some(hull)))
            .filter(|&hull| {
                boxes_meet(piece_box, self.boxes[hull]) && self.hulls[hull].enters(segment)
            })
            .collect()
    }

    /// Whether `segment` stays out of every hull.
    pub fn is_free(&self, segment: &Segment) -> bool {
        self.blockers(segment, [None, None]).is_empty()
    }

    /// The direction-correct tangent from `x` to `y` that touches each hull end on its
    /// boundary (a supporting line), the shortest if several do; `None` if there is none.
    pub fn connect(&self, x: Waypoint, y: Waypoint) -> Option<Link> {
        let key = self.key(x) * (2 * self.hulls.len() + 2) + self.key(y);
        if let Some(link) = self.links.borrow()[key] {
            return link;
        }
        let link = self.compute_link(x, y);
        self.links.borrow_mut()[key] = Some(link);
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
        self.hulls[hull]
            .wrap(rotation, from_corner, from_angle, to_corner, to_angle)
            .ok()
    }

    /// The length of the wrap around hull waypoint `middle` between the links `before → middle`
    /// and `middle → after`, or `None` when a link is missing or the wrap enters a hull.
    pub fn wrap_length(&self, before: Waypoint, middle: Waypoint, after: Waypoint) -> Option<f64> {
        let key = (self.key(before), self.key(middle), self.key(after));
        if let Some(length) = self.wraps.borrow().get(&key) {
            return *length;
        }
        let length = self.compute_wrap_length(before, middle, after);
        self.wraps.borrow_mut().insert(key, length);
        length
    }

    fn compute_wrap_length(
        &self,
        before: Waypoint,
        middle: Waypoint,
        after: Waypoint,
    ) -> Option<f64> {
        let Waypoint::Hull(hull, rotation) = middle else {
            return None;
        };
        let arrive = self.connect(before, middle)?;
        let leave = self.connect(middle, after)?;
        let wrap = self.wrap(
            hull,
            rotation,
            (arrive.to_corner, arrive.to_angle),
            (leave.from_corner, leave.from_angle),
        )?;
        // The wrap runs on the hull's own boundary, so only the neighbours can be entered
        // (`build` checks the finished alternative against every hull again).
        let free = wrap.iter().all(|piece| {
            let piece_box = segment_box(piece);
            self.neighbours[hull].iter().all(|&other| {
                !boxes_meet(piece_box, self.boxes[other]) || !self.hulls[other].enters(piece)
            })
        });
        free.then(|| wrap.iter().map(Segment::length).sum())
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

    /// The supporting direction-correct tangent of `datamule-geometry` for the pair.
    fn compute_link(&self, x: Waypoint, y: Waypoint) -> Option<Link> {
        let link = match (x, y) {
            (Waypoint::Hull(a, rotation_a), Waypoint::Hull(b, rotation_b)) => {
                let tangent =
                    tangent_hull_hull(&self.hulls[a], rotation_a, &self.hulls[b], rotation_b)
                        .ok()?;
                link_of(tangent.tangent, tangent.from_corner, tangent.to_corner)
            }
            (Waypoint::Hull(hull, rotation), other) => {
                let tangent =
                    tangent_hull_circle(&self.hulls[hull], rotation, self.circle(other)?).ok()?;
                link_of(tangent.tangent, tangent.corner, 0)
            }
            (other, Waypoint::Hull(hull, rotation)) => {
                let tangent =
                    tangent_circle_hull(self.circle(other)?, &self.hulls[hull], rotation).ok()?;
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

/// A link of a tangent and its corners, not yet checked against the hulls.
fn link_of(tangent: Tangent, from_corner: usize, to_corner: usize) -> Link {
    Link {
        line: tangent.line,
        from_corner,
        from_angle: tangent.depart_angle,
        to_corner,
        to_angle: tangent.arrive_angle,
        free: false,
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

/// Whether two boxes meet (within [`TOUCH_TOLERANCE`]).
fn boxes_meet((low_a, high_a): (DVec2, DVec2), (low_b, high_b): (DVec2, DVec2)) -> bool {
    low_a.x <= high_b.x + TOUCH_TOLERANCE
        && low_a.y <= high_b.y + TOUCH_TOLERANCE
        && high_a.x >= low_b.x - TOUCH_TOLERANCE
        && high_a.y >= low_b.y - TOUCH_TOLERANCE
}

/// A bounding box of a path piece (the whole circle for arcs).
fn segment_box(segment: &Segment) -> (DVec2, DVec2) {
    match segment {
        Segment::Line(line) => (line.from.min(line.to), line.from.max(line.to)),
        Segment::Arc(arc) => (
            arc.center - DVec2::splat(arc.radius),
            arc.center + DVec2::splat(arc.radius),
        ),
    }
}
