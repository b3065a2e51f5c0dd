//! Merging repeated points in linear time (the first step of [`crate::convex_hull_ccw`]).

use glam::DVec2;

/// The points, in order, each kept when it is farther than `eps` from every point kept before
/// it.
///
/// # Algorithm
/// The kept points are hashed on a grid of cell side `2·eps`; a point within `eps` of a kept one
/// lies in the same or an adjacent cell, so each point is compared with the few kept points of
/// 9 cells (kept points are more than `eps` apart, so a cell holds at most a handful): `O(n)`
/// instead of comparing every pair. With a non-finite point or `eps` (or cells beyond `i64`) it
/// falls back to comparing every pair, which gives the same result.
pub(crate) fn unique_points(points: &[DVec2], eps: f64) -> Vec<DVec2> {
    let cell_side = 2.0 * eps;
    let cell_of = |p: DVec2| {
        let cell = (p / cell_side).floor();
        (cell.abs().max_element() < 1e15).then_some((cell.x as i64, cell.y as i64))
    };
    let gridded = eps.is_finite() && eps > 0.0 && points.iter().all(|p| cell_of(*p).is_some());
    let mut unique: Vec<DVec2> = Vec::with_capacity(points.len());
    if !gridded {
        for &point in points {
            if unique.iter().all(|u| u.distance(point) > eps) {
                unique.push(point);
            }
        }
        return unique;
    }
    let mut grid: std::collections::HashMap<(i64, i64), Vec<usize>> =
        std::collections::HashMap::new();
    for &point in points {
        let Some((cx, cy)) = cell_of(point) else {
            continue;
        };
        let near = (cx - 1..=cx + 1)
            .flat_map(|x| (cy - 1..=cy + 1).map(move |y| (x, y)))
            .filter_map(|cell| grid.get(&cell))
            .flatten()
            .any(|&kept| unique[kept].distance(point) <= eps);
        if !near {
            grid.entry((cx, cy)).or_default().push(unique.len());
            unique.push(point);
        }
    }
    unique
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unique_points_keeps_what_comparing_every_pair_keeps() {
        // Clusters of points closer than eps, on and across grid cell borders.
        let eps = 1e-3;
        let mut points = Vec::new();
        for i in 0..300 {
            let base = DVec2::new((i % 17) as f64 * 0.0015, (i / 17) as f64 * 0.0009);
            points.push(base);
            points.push(base + DVec2::new(0.9e-3, 0.0));
            points.push(base + DVec2::new(-0.4e-3, 0.6e-3));
        }
        let mut brute: Vec<DVec2> = Vec::new();
        for &point in &points {
            if brute.iter().all(|u| u.distance(point) > eps) {
                brute.push(point);
            }
        }
        assert!(brute.len() < points.len() / 2, "the clusters merge");
        assert_eq!(unique_points(&points, eps), brute);
    }
}
