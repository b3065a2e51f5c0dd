//! Checks of an obstacle's outer ring: closed, at least three distinct vertices, no edge
//! crossing another.

use crate::error::FeatureProblem;

/// The ring's vertices without the closing repeat (and without consecutive repeats), after
/// checking that it is closed, has three distinct vertices and does not cross itself.
/// `ring` is in field metres.
pub fn obstacle_ring(ring: &[[f64; 2]]) -> Result<Vec<[f64; 2]>, FeatureProblem> {
    if ring.len() >= 2 && ring.first() != ring.last() {
        return Err(FeatureProblem::RingNotClosed);
    }
    let mut vertices: Vec<[f64; 2]> = Vec::with_capacity(ring.len());
    for point in ring.iter().take(ring.len().saturating_sub(1)) {
        if vertices.last() != Some(point) {
            vertices.push(*point);
        }
    }
    while vertices.len() > 1 && vertices.first() == vertices.last() {
        vertices.pop();
    }
    if vertices.len() < 3 {
        return Err(FeatureProblem::TooFewVertices(vertices.len()));
    }
    if let Some((first, second)) = crossing(&vertices) {
        return Err(FeatureProblem::SelfIntersecting {
            first: first + 1,
            second: second + 1,
        });
    }
    Ok(vertices)
}

/// The first pair of non-adjacent edges (0-based, edge `i` from vertex `i` to `i + 1`) that
/// touch or cross, or adjacent edges that fold back onto each other.
fn crossing(vertices: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = vertices.len();
    let edge = |i: usize| (vertices[i], vertices[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        // Adjacent edge i + 1 shares b: it overlaps edge i when it turns back along it.
        let c = vertices[(i + 2) % n];
        if orient(a, b, c) == 0.0 && dot(sub(a, b), sub(c, b)) > 0.0 {
            return Some((i, (i + 1) % n));
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // edges 0 and n - 1 share vertex 0
            }
            let (c, d) = edge(j);
            if segments_meet(a, b, c, d) {
                return Some((i, j));
            }
        }
    }
    None
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Twice the signed area of the triangle `a b c` (positive counter-clockwise).
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let (u, v) = (sub(b, a), sub(c, a));
    u[0] * v[1] - u[1] * v[0]
}

fn on_segment(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// Whether the closed segments `ab` and `cd` have a point in common.
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && on_segment(a, b, c))
        || (o2 == 0.0 && on_segment(a, b, d))
        || (o3 == 0.0 && on_segment(c, d, a))
        || (o4 == 0.0 && on_segment(c, d, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn closed(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let mut ring = points.to_vec();
        ring.push(points[0]);
        ring
    }

    #[test]
    fn a_simple_ring_keeps_its_vertices_without_the_closing_one() {
        let square = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        assert_eq!(obstacle_ring(&closed(&square)).expect("simple"), square);
        // A concave (L-shaped) ring is simple too.
        let l = [
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 4.0],
            [4.0, 4.0],
            [4.0, 10.0],
            [0.0, 10.0],
        ];
        assert_eq!(obstacle_ring(&closed(&l)).expect("simple").len(), 6);
    }

    #[test]
    fn a_bow_tie_names_its_crossing_edges() {
        let bow_tie = [[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]];
        assert_eq!(
            obstacle_ring(&closed(&bow_tie)),
            Err(FeatureProblem::SelfIntersecting {
                first: 1,
                second: 3
            })
        );
        // A ring that touches itself at a vertex is not simple either.
        let touching = [
            [0.0, 0.0],
            [10.0, 0.0],
            [5.0, 5.0],
            [10.0, 10.0],
            [0.0, 10.0],
            [5.0, 5.0],
        ];
        assert!(matches!(
            obstacle_ring(&closed(&touching)),
            Err(FeatureProblem::SelfIntersecting { .. })
        ));
        // A spike that folds back along its own edge.
        let spike = [[0.0, 0.0], [10.0, 0.0], [5.0, 0.0], [5.0, 5.0]];
        assert!(matches!(
            obstacle_ring(&closed(&spike)),
            Err(FeatureProblem::SelfIntersecting { .. })
        ));
    }

    #[test]
    fn open_and_degenerate_rings_are_errors() {
        let open = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]];
        assert_eq!(obstacle_ring(&open), Err(FeatureProblem::RingNotClosed));
        let line = [[0.0, 0.0], [10.0, 0.0], [10.0, 0.0], [0.0, 0.0]];
        assert_eq!(obstacle_ring(&line), Err(FeatureProblem::TooFewVertices(2)));
    }
}
