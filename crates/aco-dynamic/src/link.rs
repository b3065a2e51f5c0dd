//! The pieces routes are built from: waypoints, the tangent links between them, and the wraps
//! round a hull between two links (shared by one leg's routes and the field-wide caches).

use datamule_geometry::{HullIndex, Line, Rotation, Segment, Tangent};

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

/// The length of the wrap around hull waypoint `(hull, rotation)` from where `arrive` touches
/// it to where `leave` leaves it, or `None` for a bad corner or a wrap that enters another hull.
pub(crate) fn wrap_length_between(
    index: &HullIndex,
    (hull, rotation): (usize, Rotation),
    arrive: &Link,
    leave: &Link,
) -> Option<f64> {
    let wrap = index.hulls()[hull]
        .wrap(
            rotation,
            arrive.to_corner,
            arrive.to_angle,
            leave.from_corner,
            leave.from_angle,
        )
        .ok()?;
    // The wrap runs on the hull's own boundary, so only the neighbours can be entered
    // (`build` checks the finished alternative against every hull again).
    let free = wrap.iter().all(|piece| {
        index
            .neighbours(hull)
            .iter()
            .all(|&other| !index.enters(other, piece))
    });
    free.then(|| wrap.iter().map(Segment::length).sum())
}

/// A link of a tangent and its corners, not yet checked against the hulls.
pub(crate) fn link_of(tangent: Tangent, from_corner: usize, to_corner: usize) -> Link {
    Link {
        line: tangent.line,
        from_corner,
        from_angle: tangent.depart_angle,
        to_corner,
        to_angle: tangent.arrive_angle,
        free: false,
    }
}
