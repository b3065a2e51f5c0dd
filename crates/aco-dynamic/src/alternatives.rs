//! Algorithms 3 and 4: the collision-free alternatives `P_ij` of one leg, from the paper's
//! tree of blocking obstacles or (beyond the paper) from a tangent visibility graph.

use std::collections::BTreeSet;

use datamule_geometry::{DirectedCircle, Rect, Rotation, SafetyHull, Segment, tangent_directed};
use serde::{Deserialize, Serialize};

use crate::jog::Jog;
use crate::route::{Field, route_key};
use crate::shared::{HullSet, SharedHulls};
use crate::tree::tree_routes;
use crate::visibility::visibility_routes;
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
    /// The S-jog that lengthens it, if any ([`Alternative::lengthened`]; never in Algorithms
    /// 3-4's alternatives).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jog: Option<Jog>,
}

/// The collision-free alternatives from `from` to `to` around `hulls` (Algorithms 3 and 4).
///
/// # Parameters
/// - `from`, `to`: the leg's data collection circles with their rotations.
/// - `hulls`: the safety hulls (merged, as `datamule_geometry::safety_hulls` makes them): a
///   slice or `Vec`, or a [`SharedHulls`] built once for many legs (same result, faster).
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
pub fn leg_alternatives<H: HullSet + ?Sized>(
    from: &DirectedCircle,
    to: &DirectedCircle,
    hulls: &H,
    params: &AlternativeParams,
) -> Result<Vec<Alternative>, DynamicError> {
    params.validate()?;
    let hulls = hulls.shared_hulls();
    check_hulls(&hulls)?;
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
    alternatives_between(from, to, &hulls, params).map_err(|reason| DynamicError::NoAlternative {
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

/// How far outside its boundary an alternative may go, metres (rounding of hull arcs that run
/// along the boundary).
pub const BOUNDARY_TOLERANCE: f64 = 1e-9;

/// Whether every piece of `alternative` stays inside `boundary`.
fn inside(boundary: &Rect, alternative: &Alternative) -> bool {
    alternative
        .segments
        .iter()
        .all(|segment| boundary.excursion(segment) <= BOUNDARY_TOLERANCE)
}

/// The alternatives of one leg, or why there are none.
pub(crate) fn alternatives_between(
    from: &DirectedCircle,
    to: &DirectedCircle,
    hulls: &SharedHulls,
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
    let all = alternatives.len();
    if let Some(boundary) = params.boundary {
        alternatives.retain(|alternative| inside(&boundary, alternative));
    }
    alternatives.sort_by(|a, b| {
        a.length
            .total_cmp(&b.length)
            .then_with(|| route_key(&a.passes).cmp(&route_key(&b.passes)))
    });
    alternatives.truncate(params.max_alternatives);
    if alternatives.is_empty() && all > 0 {
        return Err(NoAlternativeReason::LeavesField { candidates: all });
    }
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
