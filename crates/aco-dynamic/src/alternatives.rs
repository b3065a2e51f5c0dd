//! Algorithms 3 and 4: the collision-free alternatives `P_ij` of one leg, from the paper's
//! tree of blocking obstacles or (beyond the paper) from a tangent visibility graph.

use std::cmp::Ordering;
use std::collections::{BTreeSet, BinaryHeap};

use datamule_geometry::{DirectedCircle, Rotation, SafetyHull, Segment, tangent_directed};
use serde::{Deserialize, Serialize};

use crate::route::{Field, Link, Waypoint, hull_of};
use crate::{AlternativeParams, AlternativeSource, DynamicError, NoAlternativeReason};

/// One hull passed by an alternative, and the side: counter-clockwise (the paper's positive
/// side) or clockwise (negative).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Pass {
    /// Index of the hull in the slice given to the planner.
    pub hull: usize,
    /// The rotation the robot drives around it.
    pub rotation: Rotation,
}

/// One collision-free way from circle `C_i` to circle `C_j` (an element of `P_ij`).
///
/// The segments run from the departure point on `C_i` (polar angle `depart_angle`) to the
/// arrival point on `C_j` (`arrive_angle`): tangents and hull arcs only, no arc on `C_i` or
/// `C_j`. Headings match at every joint (Definition 3) and at both circles' rotations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Alternative {
    /// Tangents and hull wraps in driving order (zero-length pieces dropped).
    pub segments: Vec<Segment>,
    /// Total length, metres.
    pub length: f64,
    /// Polar angle of the departure point on `C_i`.
    pub depart_angle: f64,
    /// Polar angle of the arrival point on `C_j`.
    pub arrive_angle: f64,
    /// The hulls passed, in driving order (empty for the direct tangent).
    pub passes: Vec<Pass>,
}

/// The collision-free alternatives from `from` to `to` around `hulls` (Algorithms 3 and 4).
///
/// # Parameters
/// - `from`, `to`: the leg's data collection circles with their rotations.
/// - `hulls`: the safety hulls (merged, as `datamule_geometry::safety_hulls` makes them).
/// - `params`: the depth bound, the cap on alternatives and the source graph.
///
/// # Returns
/// At most `params.max_alternatives` alternatives, shortest first (ties by their passes), none
/// passing a hull twice, each collision-free with every hull.
///
/// # Errors
/// [`DynamicError::NoAlternative`] when no collision-free alternative exists within the
/// bounds (the circles are named by their centres), [`DynamicError::EmptyHull`] for a hull
/// without corners, [`DynamicError::InvalidInput`] for a circle that is not finite with a
/// positive radius, a non-finite corner or a corner radius
/// that is not finite and positive, [`DynamicError::InvalidParameter`] for a zero cap.
///
/// # Algorithm
/// Tree (the paper, Algorithm 4):
/// 1. Take the direction-correct tangent between the two waypoints (first the two circles).
/// 2. If no hull blocks it (enters its interior), it is an edge of the tree.
/// 3. Otherwise, for each blocking hull not passed yet and each side, replace the tangent by
///    tangent → wrap around the hull in that rotation → tangent, where each tangent touches the
///    hull's corner circles as a supporting line, so the heading is continuous (Definition 3);
///    recurse on both new tangents, at most `max_detour_depth` levels deep.
/// 4. Build every route found, drop those whose wraps enter another hull, sort by length.
///
/// Visibility graph (beyond the paper): a best-first search over routes whose waypoints are
/// the two circles and every hull in both rotations, joined by collision-free supporting
/// tangents and costed by tangent plus wrap length; routes come out shortest first.
///
/// # Examples
/// ```
/// use datamule_aco_dynamic::{AlternativeParams, leg_alternatives};
/// use datamule_geometry::{DirectedCircle, Rotation, safety_hull};
/// use glam::DVec2;
/// let from = DirectedCircle::new(DVec2::new(0.0, 0.0), 4.0, Rotation::CounterClockwise)?;
/// let to = DirectedCircle::new(DVec2::new(60.0, 0.0), 4.0, Rotation::CounterClockwise)?;
/// // A square obstacle on the tangent y = -4 between the circles.
/// let square = [DVec2::new(28.0, -6.0), DVec2::new(32.0, -6.0), DVec2::new(32.0, -2.0), DVec2::new(28.0, -2.0)];
/// let hulls = vec![safety_hull(&square, 4.0, 4.0)?];
/// let alternatives = leg_alternatives(&from, &to, &hulls, &AlternativeParams::paper())?;
/// // Around the obstacle on its positive or on its negative side.
/// assert_eq!(alternatives.len(), 2);
/// assert!(alternatives.iter().all(|alt| alt.passes.len() == 1));
/// assert!(alternatives.iter().all(|alt| alt.segments.iter().all(|s| !hulls[0].enters(s))));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn leg_alternatives(
    from: &DirectedCircle,
    to: &DirectedCircle,
    hulls: &[SafetyHull],
    params: &AlternativeParams,
) -> Result<Vec<Alternative>, DynamicError> {
    params.validate()?;
    check_hulls(hulls)?;
    for circle in [from, to] {
        DirectedCircle::new(circle.center, circle.radius, circle.rotation).map_err(|_| {
            DynamicError::InvalidInput {
                what: "leg circle",
                value: circle.radius,
            }
        })?;
    }
    let name =
        |circle: &DirectedCircle| format!("circle at ({}, {})", circle.center.x, circle.center.y);
    alternatives_between(from, to, hulls, params).map_err(|reason| DynamicError::NoAlternative {
        from: name(from),
        to: name(to),
        reason,
    })
}

/// Rejects hulls without corners, with non-finite corners or a bad corner radius.
pub(crate) fn check_hulls(hulls: &[SafetyHull]) -> Result<(), DynamicError> {
    for (index, hull) in hulls.iter().enumerate() {
        if hull.corners.is_empty() {
            return Err(DynamicError::EmptyHull { hull: index });
        }
        if let Some(corner) = hull.corners.iter().find(|corner| !corner.is_finite()) {
            let value = if corner.x.is_finite() {
                corner.y
            } else {
                corner.x
            };
            return Err(DynamicError::InvalidInput {
                what: "hull corner",
                value,
            });
        }
        if !(hull.corner_radius.is_finite() && hull.corner_radius > 0.0) {
            return Err(DynamicError::InvalidInput {
                what: "hull corner radius",
                value: hull.corner_radius,
            });
        }
    }
    Ok(())
}

/// The alternatives of one leg, or why there are none.
pub(crate) fn alternatives_between(
    from: &DirectedCircle,
    to: &DirectedCircle,
    hulls: &[SafetyHull],
    params: &AlternativeParams,
) -> Result<Vec<Alternative>, NoAlternativeReason> {
    let field = Field::new(*from, *to, hulls);
    let mut routes: Vec<Vec<Pass>> = Vec::new();
    if matches!(
        params.source,
        AlternativeSource::Tree | AlternativeSource::Both
    ) {
        routes.extend(tree_routes(&field, params));
    }
    if matches!(
        params.source,
        AlternativeSource::Visibility | AlternativeSource::Both
    ) {
        routes.extend(visibility_routes(&field, params));
    }
    let mut seen = BTreeSet::new();
    let mut alternatives: Vec<Alternative> = routes
        .into_iter()
        .filter(|passes| seen.insert(route_key(passes)))
        .filter_map(|passes| field.build(&passes))
        .collect();
    alternatives.sort_by(|a, b| {
        a.length
            .total_cmp(&b.length)
            .then_with(|| route_key(&a.passes).cmp(&route_key(&b.passes)))
    });
    alternatives.truncate(params.max_alternatives);
    if alternatives.is_empty() {
        return Err(match tangent_directed(from, to) {
            Err(error) => NoAlternativeReason::NoTangent(error),
            Ok(_) => NoAlternativeReason::Blocked {
                max_detour_depth: params.max_detour_depth,
            },
        });
    }
    Ok(alternatives)
}

/// A total order key for a route.
fn route_key(passes: &[Pass]) -> Vec<(usize, u8)> {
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

/// Algorithm 4: every route of the tree of blocking obstacles, within the bounds.
fn tree_routes(field: &Field<'_>, params: &AlternativeParams) -> Vec<Vec<Pass>> {
    let mut used = Vec::new();
    let mut budget = params.max_routes;
    expand(
        field,
        Waypoint::From,
        Waypoint::To,
        0,
        params.max_detour_depth,
        &mut used,
        &mut budget,
    )
}

/// The routes (hull passes strictly between `x` and `y`) that replace the tangent `x → y`.
fn expand(
    field: &Field<'_>,
    x: Waypoint,
    y: Waypoint,
    depth: usize,
    max_depth: usize,
    used: &mut Vec<usize>,
    budget: &mut usize,
) -> Vec<Vec<Pass>> {
    if *budget == 0 {
        return Vec::new();
    }
    *budget -= 1;
    let Some(link) = field.connect(x, y) else {
        return Vec::new();
    };
    if link.free {
        return vec![Vec::new()];
    }
    if depth >= max_depth {
        return Vec::new();
    }
    let blockers = field.blockers(&Segment::Line(link.line), [hull_of(x), hull_of(y)]);
    let mut routes = Vec::new();
    let mut seen = BTreeSet::new();
    for hull in blockers {
        if used.contains(&hull) {
            continue;
        }
        for rotation in [Rotation::CounterClockwise, Rotation::Clockwise] {
            let middle = Waypoint::Hull(hull, rotation);
            used.push(hull);
            let lefts = expand(field, x, middle, depth + 1, max_depth, used, budget);
            for left in lefts {
                let mark = used.len();
                used.extend(left.iter().map(|pass| pass.hull));
                let rights = expand(field, middle, y, depth + 1, max_depth, used, budget);
                used.truncate(mark);
                for right in rights {
                    let mut route = left.clone();
                    route.push(Pass { hull, rotation });
                    route.extend(right);
                    if seen.insert(route_key(&route)) {
                        routes.push(route);
                    }
                }
            }
            used.pop();
        }
    }
    routes
}

/// A partial route of the visibility search, ordered by its estimate (smallest first).
struct Partial {
    estimate: f64,
    order: usize,
    cost: f64,
    passes: Vec<Pass>,
    last: Waypoint,
}

impl PartialEq for Partial {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Partial {}

impl PartialOrd for Partial {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Partial {
    fn cmp(&self, other: &Self) -> Ordering {
        // Reversed: the heap pops the smallest estimate, then the earliest pushed.
        other
            .estimate
            .total_cmp(&self.estimate)
            .then_with(|| other.order.cmp(&self.order))
    }
}

/// Beyond the paper: the shortest routes of the tangent visibility graph, best first.
///
/// The graph's vertices are the leg's two circles and every hull in both rotations (a hull in
/// one rotation stands for the chain of its corner circles, joined by its edges); its edges
/// are collision-free supporting tangents. A route's cost is the length of its tangents and
/// wraps; the estimate adds the straight distance to `C_j`, which never overestimates, so
/// complete routes leave the queue in increasing length.
fn visibility_routes(field: &Field<'_>, params: &AlternativeParams) -> Vec<Vec<Pass>> {
    let mut heap = BinaryHeap::new();
    let mut order = 0;
    let to = field.to;
    let estimate_from = |link: &Link, last: Waypoint| match last {
        Waypoint::To => 0.0,
        _ => ((link.line.to - to.center).length() - to.radius).max(0.0),
    };
    let targets: Vec<Waypoint> = std::iter::once(Waypoint::To)
        .chain(field.hull_waypoints())
        .collect();
    for &target in &targets {
        if let Some(link) = field.connect(Waypoint::From, target)
            && link.free
        {
            let cost = link.line.length();
            heap.push(Partial {
                estimate: cost + estimate_from(&link, target),
                order,
                cost,
                passes: match target {
                    Waypoint::Hull(hull, rotation) => vec![Pass { hull, rotation }],
                    _ => Vec::new(),
                },
                last: target,
            });
            order += 1;
        }
    }
    let mut routes = Vec::new();
    let mut expansions = 0;
    while let Some(partial) = heap.pop() {
        if routes.len() >= params.max_alternatives || expansions >= params.max_routes {
            break;
        }
        expansions += 1;
        if partial.last == Waypoint::To {
            routes.push(partial.passes);
            continue;
        }
        let before = match partial.passes.len() {
            0 | 1 => Waypoint::From,
            n => {
                let pass = partial.passes[n - 2];
                Waypoint::Hull(pass.hull, pass.rotation)
            }
        };
        for &target in &targets {
            if let Waypoint::Hull(next_hull, _) = target
                && partial.passes.iter().any(|pass| pass.hull == next_hull)
            {
                continue;
            }
            let Some(link) = field.connect(partial.last, target) else {
                continue;
            };
            if !link.free {
                continue;
            }
            let Some(wrap_length) = field.wrap_length(before, partial.last, target) else {
                continue;
            };
            let cost = partial.cost + wrap_length + link.line.length();
            let mut passes = partial.passes.clone();
            if let Waypoint::Hull(next_hull, next_rotation) = target {
                passes.push(Pass {
                    hull: next_hull,
                    rotation: next_rotation,
                });
            }
            heap.push(Partial {
                estimate: cost + estimate_from(&link, target),
                order,
                cost,
                passes,
                last: target,
            });
            order += 1;
        }
    }
    routes
}
