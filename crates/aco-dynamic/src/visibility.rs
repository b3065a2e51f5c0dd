//! Beyond the paper: the k shortest routes of the tangent visibility graph over the leg's two
//! circles and every hull in both rotations.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::link::{Link, Waypoint};
use crate::route::Field;
use crate::{AlternativeParams, Pass};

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
pub(crate) fn visibility_routes(field: &Field<'_>, params: &AlternativeParams) -> Vec<Vec<Pass>> {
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
