//! The safety hulls of Definition 2, built by the verifier itself from the scenario's
//! obstacles (the construction docs/geometry.md states, written out independently).
//!
//! A safety hull is a convex corner polygon inflated by `Rmin`: its boundary is straight edges
//! and arcs of radius `Rmin` (curvature at most `1/Rmin`, Definition 2), and it contains the
//! obstacle's convex hull `K` grown by `d_safe`:
//! 1. `K` is the convex hull of the obstacle's points (a point, a segment or a polygon).
//! 2. If `d_safe ≥ Rmin`, the corner centres are the vertices of `K`'s mitred outward offset by
//!    `d_safe − Rmin`, a vertex whose outward normal turns by more than [`MAX_MITRE_TURN`](crate::hull::MAX_MITRE_TURN)
//!    getting several mitres; if `d_safe < Rmin`, each vertex of `K` moves inward along its
//!    bisector by `Rmin − d_safe` (a segment's ends at most to its midpoint).
//! 3. The corner polygon is the convex hull of the centres.
//! 4. Hulls whose interiors overlap (corner polygons closer than `2·Rmin −`
//!    [`TOUCH_TOLERANCE`](crate::hull::TOUCH_TOLERANCE)) are replaced, first pair in index order first, by the hull of the
//!    union of their obstacles, until none overlap.

use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, TAU};

use glam::DVec2;

use crate::distance::{convex_hull, distance_polygon_polygon};
use crate::model::HullModel;

/// Relative tolerance (times `1 + largest |coordinate|`) under which two obstacle points are
/// the same point and a vertex lies on the line through its neighbours.
pub const POINT_MERGE_TOLERANCE: f64 = 1e-12;
/// Largest turn (radians) of the outward normal one mitre covers; sharper vertices get several
/// mitres, so no mitre reaches further than `offset / cos(π/4)`.
pub const MAX_MITRE_TURN: f64 = FRAC_PI_2;
/// Slack (radians) on the mitre count, so a turn of exactly [`MAX_MITRE_TURN`] up to rounding
/// takes one mitre.
pub const MITRE_TURN_SLACK: f64 = 1e-9;
/// Hulls closer than their two inflations minus this (metres) overlap and are merged; hulls
/// that merely touch stay apart.
pub const TOUCH_TOLERANCE: f64 = 1e-6;

/// The safety hulls of `obstacles` (each a list of points), merged where they overlap.
///
/// # Returns
/// One [`HullModel`] per group of overlapping obstacles, in the order of each group's smallest
/// obstacle index (which it reports as its `obstacle`); every inflation is `r_min`.
///
/// # Errors
/// A sentence naming the first empty obstacle, non-finite vertex, negative or non-finite
/// `d_safe`, or non-positive or non-finite `r_min`.
///
/// # Examples
/// ```
/// use datamule_verify::hull::safety_hulls;
/// use glam::DVec2;
/// let obstacles = vec![
///     vec![DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0)],
///     vec![DVec2::new(100.0, 0.0)],
///     vec![DVec2::new(3.0, 0.0), DVec2::new(4.0, 1.0)],
/// ];
/// // With d_safe = 2 the first and third obstacles' hulls overlap; the second stays alone.
/// let hulls = safety_hulls(&obstacles, 2.0, 1.0)?;
/// assert_eq!(hulls.len(), 2);
/// assert_eq!((hulls[0].obstacle, hulls[1].obstacle), (0, 1));
/// // A lone point with d_safe < Rmin is one corner circle of radius Rmin.
/// let point = safety_hulls(&[vec![DVec2::new(100.0, 0.0)]], 0.5, 2.0)?;
/// assert_eq!(point[0].core, vec![DVec2::new(100.0, 0.0)]);
/// # Ok::<(), String>(())
/// ```
pub fn safety_hulls(
    obstacles: &[Vec<DVec2>],
    d_safe: f64,
    r_min: f64,
) -> Result<Vec<HullModel>, String> {
    if !d_safe.is_finite() || d_safe < 0.0 {
        return Err(format!(
            "d_safe must be finite and not negative, got {d_safe}"
        ));
    }
    if !r_min.is_finite() || r_min <= 0.0 {
        return Err(format!("Rmin must be finite and positive, got {r_min}"));
    }
    let mut groups = Vec::with_capacity(obstacles.len());
    for (index, points) in obstacles.iter().enumerate() {
        if points.is_empty() {
            return Err(format!("obstacle {} has no vertices", index + 1));
        }
        if let Some(point) = points.iter().position(|p| !p.is_finite()) {
            return Err(format!(
                "obstacle {} vertex {} is not finite",
                index + 1,
                point + 1
            ));
        }
        groups.push(Group::new(points, index, d_safe, r_min));
    }
    while let Some((first, second)) = first_overlap(&groups, r_min) {
        let absorbed = groups.remove(second);
        let mut points = groups[first].obstacle.clone();
        points.extend_from_slice(&absorbed.obstacle);
        let smallest = groups[first].smallest_source.min(absorbed.smallest_source);
        groups[first] = Group::new(&points, smallest, d_safe, r_min);
    }
    Ok(groups
        .into_iter()
        .map(|group| HullModel {
            core: group.corners,
            inflation: r_min,
            obstacle: group.smallest_source,
        })
        .collect())
}

/// The corner polygon of one obstacle's safety hull (inflated by `r_min` it is the hull).
///
/// The points must be finite and non-empty, `d_safe ≥ 0` and `r_min > 0`
/// ([`safety_hulls`] checks them).
pub fn corner_polygon(points: &[DVec2], d_safe: f64, r_min: f64) -> Vec<DVec2> {
    let obstacle = clean_convex_hull(points);
    let centres = if d_safe >= r_min {
        mitred_offset(&obstacle, d_safe - r_min)
    } else {
        inward_centres(&obstacle, r_min - d_safe)
    };
    clean_convex_hull(&centres)
}

/// One hull while merging: its obstacle polygon `K`, its corners, its smallest obstacle index.
struct Group {
    obstacle: Vec<DVec2>,
    corners: Vec<DVec2>,
    smallest_source: usize,
}

impl Group {
    fn new(points: &[DVec2], smallest_source: usize, d_safe: f64, r_min: f64) -> Group {
        Group {
            obstacle: clean_convex_hull(points),
            corners: corner_polygon(points, d_safe, r_min),
            smallest_source,
        }
    }
}

fn first_overlap(groups: &[Group], r_min: f64) -> Option<(usize, usize)> {
    (0..groups.len()).find_map(|first| {
        (first + 1..groups.len())
            .find(|&second| {
                let gap = distance_polygon_polygon(&groups[first].corners, &groups[second].corners);
                gap < 2.0 * r_min - TOUCH_TOLERANCE
            })
            .map(|second| (first, second))
    })
}

/// The convex hull, counter-clockwise, with points closer than the merge tolerance taken as
/// one and vertices within it of their neighbours' chord dropped.
fn clean_convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let largest = points
        .iter()
        .fold(0.0_f64, |largest, p| largest.max(p.abs().max_element()));
    let merge = POINT_MERGE_TOLERANCE * (1.0 + largest);
    let distinct = distinct_points(points, merge);
    let mut hull = convex_hull(&distinct);
    // Drop the flattest vertex (the smallest height over its neighbours' chord) while it is
    // within the tolerance, so a sliver of nearly collinear points becomes its two ends.
    while hull.len() > 2 {
        let n = hull.len();
        let height = |i: usize| {
            let previous = hull[(i + n - 1) % n];
            let chord = hull[(i + 1) % n] - previous;
            let length = chord.length();
            if length <= merge {
                0.0
            } else {
                (hull[i] - previous).perp_dot(chord).abs() / length
            }
        };
        let flattest = (0..n)
            .map(|i| (i, height(i)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .filter(|&(_, h)| h <= merge);
        match flattest {
            Some((i, _)) => {
                hull.remove(i);
            }
            None => break,
        }
    }
    hull
}

/// The points in order, each dropped when it is within `merge` of a point kept before it.
///
/// The kept points are filed in square cells of side `merge`, so a point is compared only with
/// the kept points of the cells around its own (two cells each way, a margin for the rounding
/// of the cell index): the same points as comparing with every kept point, in `O(n)` instead of
/// `O(n²)` (before, an obstacle of 100 000 points took 30 s, three times per plan).
fn distinct_points(points: &[DVec2], merge: f64) -> Vec<DVec2> {
    // |coordinate| / merge < 1e12 (merge is 1e-12 of the largest coordinate plus one), so the
    // cell indices fit an i64.
    let cell = |p: DVec2| ((p.x / merge).floor() as i64, (p.y / merge).floor() as i64);
    let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    let mut distinct: Vec<DVec2> = Vec::with_capacity(points.len());
    for &point in points {
        let (x, y) = cell(point);
        let near = (x - 2..=x + 2).any(|cx| {
            (y - 2..=y + 2).any(|cy| {
                cells
                    .get(&(cx, cy))
                    .is_some_and(|kept| kept.iter().any(|&k| distinct[k].distance(point) <= merge))
            })
        });
        if !near {
            cells.entry((x, y)).or_default().push(distinct.len());
            distinct.push(point);
        }
    }
    distinct
}

/// The vertices of the mitred outward offset of a clean convex polygon, segment or point.
fn mitred_offset(polygon: &[DVec2], offset: f64) -> Vec<DVec2> {
    let n = polygon.len();
    let mut centres = Vec::with_capacity(4 * n);
    if n == 1 {
        push_mitres(polygon[0], DVec2::X, TAU, offset, &mut centres);
        return centres;
    }
    for i in 0..n {
        let vertex = polygon[i];
        let normal_in = outward_normal(polygon[(i + n - 1) % n], vertex);
        let normal_out = outward_normal(vertex, polygon[(i + 1) % n]);
        let mut turn = normal_in
            .perp_dot(normal_out)
            .atan2(normal_in.dot(normal_out));
        if turn <= 0.0 {
            // Only a segment's two ends have opposite normals: a half turn.
            turn += TAU;
        }
        push_mitres(vertex, normal_in, turn, offset, &mut centres);
    }
    centres
}

/// The mitre points at `vertex` for outward normals turning counter-clockwise by `turn` from
/// `normal_in`, in equal steps of at most [`MAX_MITRE_TURN`].
fn push_mitres(vertex: DVec2, normal_in: DVec2, turn: f64, offset: f64, out: &mut Vec<DVec2>) {
    let steps = (turn / MAX_MITRE_TURN - MITRE_TURN_SLACK).ceil().max(1.0) as usize;
    let step = turn / steps as f64;
    let normal = |j: usize| DVec2::from_angle(j as f64 * step).rotate(normal_in);
    for j in 0..steps {
        let (from, to) = (normal(j), normal(j + 1));
        out.push(vertex + offset * (from + to) / (1.0 + from.dot(to)));
    }
}

/// Corner centres when `d_safe < Rmin`: each vertex moved inward by `shift` along its bisector.
fn inward_centres(polygon: &[DVec2], shift: f64) -> Vec<DVec2> {
    match polygon {
        [] | [_] => polygon.to_vec(),
        [a, b] => {
            let length = a.distance(*b);
            let t = shift.min(0.5 * length) / length;
            vec![a.lerp(*b, t), b.lerp(*a, t)]
        }
        _ => {
            let n = polygon.len();
            (0..n)
                .map(|i| {
                    let vertex = polygon[i];
                    let to_previous = (polygon[(i + n - 1) % n] - vertex).normalize();
                    let to_next = (polygon[(i + 1) % n] - vertex).normalize();
                    vertex + shift * (to_previous + to_next).normalize_or_zero()
                })
                .collect()
        }
    }
}

/// The outward unit normal of edge `from → to` of a counter-clockwise polygon.
fn outward_normal(from: DVec2, to: DVec2) -> DVec2 {
    let direction = (to - from).normalize();
    DVec2::new(direction.y, -direction.x)
}

#[cfg(test)]
mod tests {
    #[test]
    fn distinct_points_keep_what_comparing_with_every_kept_point_keeps() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        // Clusters of points a fraction of the tolerance apart, around cell borders.
        let merge = 0.25;
        let points: Vec<DVec2> = (0..2000)
            .map(|i| {
                let base = DVec2::new((i % 7) as f64 * 0.25, (i % 5) as f64 * 0.25);
                base + DVec2::new(next() - 0.5, next() - 0.5) * 0.3
            })
            .collect();
        let mut reference: Vec<DVec2> = Vec::new();
        for &point in &points {
            if reference.iter().all(|kept| kept.distance(point) > merge) {
                reference.push(point);
            }
        }
        assert!(reference.len() > 10);
        assert_eq!(distinct_points(&points, merge), reference);
    }

    use super::*;
    use crate::distance::{distance_segment_polygon, point_in_polygon};
    use crate::path::{Line, Segment};

    fn point(p: DVec2) -> Segment {
        Segment::Line(Line { from: p, to: p })
    }

    /// Every hull keeps `d_safe` from its obstacle: points at `d_safe` from the obstacle's
    /// convex hull are inside the inflated corner polygon, and the boundary is no further than
    /// the mitre bound.
    #[test]
    fn hulls_contain_the_grown_obstacle() {
        let obstacles = [
            vec![
                DVec2::new(0.0, 0.0),
                DVec2::new(10.0, 1.0),
                DVec2::new(4.0, 8.0),
            ],
            vec![DVec2::new(-3.0, 2.0), DVec2::new(6.0, -4.0)],
            vec![DVec2::new(5.0, 5.0)],
        ];
        for obstacle in &obstacles {
            for d_safe in [0.0, 1.0, 4.0, 6.0] {
                let hulls = safety_hulls(std::slice::from_ref(obstacle), d_safe, 4.0).unwrap();
                let core = &hulls[0].core;
                let k = convex_hull(obstacle);
                for i in 0..360 {
                    let direction = DVec2::from_angle(f64::from(i).to_radians());
                    // The farthest point of K in this direction, pushed out by d_safe.
                    let support = k
                        .iter()
                        .copied()
                        .max_by(|a, b| a.dot(direction).total_cmp(&b.dot(direction)))
                        .unwrap();
                    let probe = support + d_safe * direction;
                    let depth = 4.0 - distance_segment_polygon(&point(probe), core);
                    assert!(depth >= -1e-9, "{obstacle:?} d_safe {d_safe}: {probe}");
                    // And not much further out than the mitre bound.
                    let far = support + (2.0 * d_safe + 8.0) * direction;
                    assert!(4.0 - distance_segment_polygon(&point(far), core) < 0.0);
                }
            }
        }
    }

    #[test]
    fn overlapping_hulls_merge_and_touching_ones_stay_apart() {
        // Two points 8 m apart with d_safe < Rmin = 4: corner circles of radius 4 touch.
        let touching = [vec![DVec2::ZERO], vec![DVec2::new(8.0, 0.0)]];
        assert_eq!(safety_hulls(&touching, 1.0, 4.0).unwrap().len(), 2);
        let overlapping = [
            vec![DVec2::ZERO],
            vec![DVec2::new(7.9, 0.0)],
            vec![DVec2::new(50.0, 0.0)],
        ];
        let hulls = safety_hulls(&overlapping, 1.0, 4.0).unwrap();
        assert_eq!(hulls.len(), 2);
        assert_eq!(hulls[0].obstacle, 0);
        assert_eq!(hulls[1].obstacle, 2);
        // The merged hull covers the gap between the two obstacles.
        assert!(distance_segment_polygon(&point(DVec2::new(3.95, 0.0)), &hulls[0].core) < 1e-9);
    }

    #[test]
    fn a_square_obstacle_gets_one_mitre_per_corner() {
        let square = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 0.0),
            DVec2::new(10.0, 10.0),
            DVec2::new(0.0, 10.0),
            DVec2::new(5.0, 0.0),
            DVec2::new(5.0, 5.0),
        ];
        let hulls = safety_hulls(&[square], 6.0, 4.0).unwrap();
        let core = &hulls[0].core;
        assert_eq!(core.len(), 4);
        assert!(point_in_polygon(DVec2::new(-1.999_999, -1.999_999), core));
        assert!(!point_in_polygon(DVec2::new(-2.000_001, -2.0), core));
    }

    #[test]
    fn bad_input_is_reported_not_built() {
        let nan = [vec![DVec2::new(f64::NAN, 0.0)]];
        assert!(
            safety_hulls(&nan, 1.0, 4.0)
                .unwrap_err()
                .contains("obstacle 1 vertex 1")
        );
        assert!(
            safety_hulls(&[vec![]], 1.0, 4.0)
                .unwrap_err()
                .contains("no vertices")
        );
        assert!(safety_hulls(&[], -1.0, 4.0).is_err());
        assert!(safety_hulls(&[], 1.0, 0.0).is_err());
        assert!(safety_hulls(&[], 1.0, f64::NAN).is_err());
    }
}
