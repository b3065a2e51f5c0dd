//! Algorithm 4: the tree-like graph of blocking obstacles, each passed on its positive or
//! negative side, recursively.

use std::collections::BTreeSet;

use datamule_geometry::{Rotation, Segment};

use crate::link::Waypoint;
use crate::route::{Field, hull_of, route_key};
use crate::{AlternativeParams, Pass};

/// Algorithm 4: every route of the tree of blocking obstacles, within the bounds.
pub(crate) fn tree_routes(field: &Field<'_>, params: &AlternativeParams) -> Vec<Vec<Pass>> {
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
