//! Routes of one leg: the tangents and hull wraps between two directed circles through a
//! sequence of hull passes, built over the hulls' corner circles.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

use datamule_geometry::{
    DirectedCircle, Line, Rotation, SafetyHull, Segment, TOUCH_TOLERANCE, tangent_directed,
};
use glam::DVec2;

use crate::{Alternative, Pass};

/// Segments shorter than this (metres) are dropped from alternatives and sub-paths.
pub const MIN_SEGMENT_LENGTH: f64 = 1e-12;

/// A sweep within this many radians of a full turn counts as zero on a hull corner (the
/// arrival and departure points coincide up to rounding).
pub const WRAP_SNAP: f64 = 1e-9;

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
    links: RefCell<BTreeMap<(usize, usize), Option<Link>>>,
}

impl<'a> Field<'a> {
    pub fn new(from: DirectedCircle, to: DirectedCircle, hulls: &'a [SafetyHull]) -> Self {
        Self {
            hulls,
            from,
            to,
            boxes: hulls.iter().map(SafetyHull::aabb).collect(),
            links: RefCell::new(BTreeMap::new()),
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
        let (low, high) = segment_box(segment);
        (0..self.hulls.len())
            .filter(|&hull| !skip.contains(&Some(hull)))
            .filter(|&hull| {
                let (box_low, box_high) = self.boxes[hull];
                low.x <= box_high.x + TOUCH_TOLERANCE
                    && low.y <= box_high.y + TOUCH_TOLERANCE
                    && high.x >= box_low.x - TOUCH_TOLERANCE
                    && high.y >= box_low.y - TOUCH_TOLERANCE
                    && self.hulls[hull].enters(segment)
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
        let key = (self.key(x), self.key(y));
        if let Some(link) = self.links.borrow().get(&key) {
            return *link;
        }
        let link = self.compute_link(x, y);
        self.links.borrow_mut().insert(key, link);
        link
    }

    /// The segments from `(from_corner, from_angle)` to `(to_corner, to_angle)` around `hull`
    /// in `rotation`: corner arcs joined by the hull's edges.
    pub fn wrap(
        &self,
        hull: usize,
        rotation: Rotation,
        (from_corner, from_angle): (usize, f64),
        (to_corner, to_angle): (usize, f64),
    ) -> Vec<Segment> {
        let corners = &self.hulls[hull].corners;
        let n = corners.len();
        let mut segments = Vec::new();
        let snap = |sweep: f64| if sweep > TAU - WRAP_SNAP { 0.0 } else { sweep };
        if n == 1 {
            let circle = self.corner_circle(hull, 0, rotation);
            segments.push(Segment::Arc(
                circle.arc(from_angle, snap(circle.sweep_to(from_angle, to_angle))),
            ));
            return segments;
        }
        let mut corner = from_corner;
        let mut angle = from_angle;
        // At most one full turn around the corners, plus the last corner again.
        for _ in 0..=n + 1 {
            let circle = self.corner_circle(hull, corner, rotation);
            let next = next_corner(n, corner, rotation);
            let edge = tangent_directed(&circle, &self.corner_circle(hull, next, rotation));
            let Ok(edge) = edge else {
                break;
            };
            let to_edge = snap(circle.sweep_to(angle, edge.depart_angle));
            if corner == to_corner {
                let to_target = snap(circle.sweep_to(angle, to_angle));
                if to_target <= to_edge + WRAP_SNAP {
                    segments.push(Segment::Arc(circle.arc(angle, to_target)));
                    return segments;
                }
            }
            segments.push(Segment::Arc(circle.arc(angle, to_edge)));
            segments.push(Segment::Line(edge.line));
            corner = next;
            angle = edge.arrive_angle;
        }
        segments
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
                );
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

    /// The heading-consistent circles a waypoint offers: the leg circle, or the hull's corner
    /// circles in the pass rotation.
    fn circles(&self, waypoint: Waypoint) -> Vec<DirectedCircle> {
        match waypoint {
            Waypoint::From => vec![self.from],
            Waypoint::To => vec![self.to],
            Waypoint::Hull(hull, rotation) => (0..self.hulls[hull].corners.len())
                .map(|corner| self.corner_circle(hull, corner, rotation))
                .collect(),
        }
    }

    fn corner_circle(&self, hull: usize, corner: usize, rotation: Rotation) -> DirectedCircle {
        DirectedCircle {
            center: self.hulls[hull].corners[corner],
            radius: self.hulls[hull].corner_radius,
            rotation,
        }
    }

    fn key(&self, waypoint: Waypoint) -> usize {
        match waypoint {
            Waypoint::From => 0,
            Waypoint::To => 1,
            Waypoint::Hull(hull, Rotation::CounterClockwise) => 2 + 2 * hull,
            Waypoint::Hull(hull, Rotation::Clockwise) => 3 + 2 * hull,
        }
    }

    fn compute_link(&self, x: Waypoint, y: Waypoint) -> Option<Link> {
        let mut best: Option<Link> = None;
        let x_circles = self.circles(x);
        let y_circles = self.circles(y);
        for (from_corner, x_circle) in x_circles.iter().enumerate() {
            for (to_corner, y_circle) in y_circles.iter().enumerate() {
                let Ok(tangent) = tangent_directed(x_circle, y_circle) else {
                    continue;
                };
                let heading = DVec2::from_angle(x_circle.heading_at(tangent.depart_angle));
                let supported = |waypoint: Waypoint, point: DVec2| match waypoint {
                    Waypoint::Hull(hull, rotation) => {
                        supports(&self.hulls[hull], rotation, point, heading)
                    }
                    _ => true,
                };
                if !supported(x, tangent.line.from) || !supported(y, tangent.line.to) {
                    continue;
                }
                let length = tangent.line.length();
                if best.is_none_or(|current| length < current.line.length()) {
                    best = Some(Link {
                        line: tangent.line,
                        from_corner,
                        from_angle: tangent.depart_angle,
                        to_corner,
                        to_angle: tangent.arrive_angle,
                        free: false,
                    });
                }
            }
        }
        best.map(|mut link| {
            link.free = self.is_free(&Segment::Line(link.line));
            link
        })
    }
}

/// The hull waypoint of a route, if it is one.
pub(crate) fn hull_of(waypoint: Waypoint) -> Option<usize> {
    match waypoint {
        Waypoint::Hull(hull, _) => Some(hull),
        _ => None,
    }
}

/// Whether the line through `point` with direction `heading`, touching a corner circle of
/// `hull` driven in `rotation`, supports the hull: every corner centre lies on the centre side
/// at least `corner_radius` away (up to [`TOUCH_TOLERANCE`]).
fn supports(hull: &SafetyHull, rotation: Rotation, point: DVec2, heading: DVec2) -> bool {
    let inward = rotation.sign() * heading.perp();
    hull.corners
        .iter()
        .all(|corner| (*corner - point).dot(inward) >= hull.corner_radius - TOUCH_TOLERANCE)
}

/// The next corner (counter-clockwise list) when driving around the hull in `rotation`.
fn next_corner(n: usize, corner: usize, rotation: Rotation) -> usize {
    match rotation {
        Rotation::CounterClockwise => (corner + 1) % n,
        Rotation::Clockwise => (corner + n - 1) % n,
    }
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
