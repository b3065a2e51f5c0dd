//! Construction of safety hulls: convex hull of the obstacle, corner circles, merging.

use std::f64::consts::{FRAC_PI_2, TAU};

use glam::DVec2;

use super::core::{Core, outward_normal};
use super::{SafetyHull, TOUCH_TOLERANCE};
use crate::GeometryError;

/// Relative tolerance (times `1 + largest |coordinate|`) under which two obstacle points count as
/// the same point, and under which a point counts as lying on the line through its neighbours.
pub const POINT_MERGE_TOLERANCE: f64 = 1e-12;

/// Largest turn (radians) of the outward normal covered by one mitred corner when offsetting.
///
/// A vertex whose normals turn by more (a sharp vertex, the ends of a segment obstacle, a point
/// obstacle) gets several corners, so no mitre reaches further than `offset / cos(π/4)`.
pub const MAX_MITRE_TURN: f64 = FRAC_PI_2;

/// The safety hull of one obstacle given as points (any order; its convex hull is used).
///
/// # Parameters
/// - `obstacle`: the obstacle's points; one point, two points and collinear points are allowed.
/// - `d_safe`: the distance the hull must keep from the obstacle (≥ 0).
/// - `r_min`: the robot's minimum turning radius, the radius of every corner arc (> 0).
///
/// # Returns
/// A [`SafetyHull`] that contains `conv(obstacle) ⊕ disc(d_safe)` and whose boundary has
/// curvature at most `1 / r_min`; `sources` is `[0]`.
///
/// # Errors
/// [`GeometryError::EmptyObstacle`] for no points, [`GeometryError::ObstacleNotFinite`] (obstacle
/// 0) for a NaN or infinite coordinate, [`GeometryError::InvalidDistance`] for a negative or
/// non-finite `d_safe`, [`GeometryError::NonPositiveRadius`] or [`GeometryError::NotFinite`] for
/// a bad `r_min`.
///
/// # Algorithm
/// 1. `K` = the convex hull of the points (parry2d's `convex_hull`), without repeated or
///    collinear points; `K` may be a point or a segment.
/// 2. If `d_safe ≥ r_min`, the corner centres are the vertices of the *mitred* outward offset of
///    `K` by `d_safe − r_min` (so `conv(corners) ⊇ K ⊕ disc(d_safe − r_min)`); a vertex whose
///    outward normal turns by more than [`MAX_MITRE_TURN`] is split into several mitres. A point
///    becomes a square, a segment a rectangle.
/// 3. If `d_safe < r_min`, each vertex of `K` moves inward along its angle bisector by
///    `r_min − d_safe` (segment ends move towards each other, at most to the midpoint), so
///    `disc(centre, r_min) ⊇ disc(vertex, d_safe)`.
/// 4. The corners are the convex hull of the centres. In both cases
///    `conv(corners) ⊕ disc(r_min) ⊇ K ⊕ disc(d_safe)`. (Eroding then dilating would cut sharp
///    corners and break the margin.)
///
/// # Examples
/// ```
/// use datamule_geometry::safety_hull;
/// use glam::DVec2;
/// // A lone point with d_safe < Rmin: the hull is one corner circle of radius Rmin.
/// let hull = safety_hull(&[DVec2::new(1.0, 2.0)], 0.5, 2.0)?;
/// assert_eq!(hull.corners, vec![DVec2::new(1.0, 2.0)]);
/// assert!((hull.signed_distance(DVec2::new(3.0, 2.0))).abs() < 1e-12);
/// # Ok::<(), datamule_geometry::GeometryError>(())
/// ```
pub fn safety_hull(
    obstacle: &[DVec2],
    d_safe: f64,
    r_min: f64,
) -> Result<SafetyHull, GeometryError> {
    check_parameters(d_safe, r_min)?;
    build(obstacle, d_safe, r_min, vec![0]).map_err(|error| match error {
        PointsError::Empty => GeometryError::EmptyObstacle,
        PointsError::NotFinite { point, value } => GeometryError::ObstacleNotFinite {
            obstacle: 0,
            point,
            value,
        },
    })
}

/// The safety hulls of several obstacles, with overlapping hulls merged.
///
/// # Returns
/// One [`SafetyHull`] per group of obstacles whose hulls overlap, in the order of each group's
/// smallest obstacle index; `sources` lists the obstacles a hull covers.
///
/// # Errors
/// [`GeometryError::EmptyObstacleAt`] or [`GeometryError::ObstacleNotFinite`] naming the first
/// bad obstacle, and the parameter errors of [`safety_hull`].
///
/// # Algorithm
/// 1. Build each obstacle's hull with [`safety_hull`].
/// 2. While two hulls overlap — their corner polygons are closer than `2·r_min −`
///    [`TOUCH_TOLERANCE`], so their interiors share more than a touching point — replace the
///    pair (the first such pair in index order) by the hull of the union of their obstacles'
///    points, and record both groups of sources.
///
/// Merging is the paper's choice of one convex hull per blocking region: a path that wraps one
/// of two overlapping hulls would cut through the other, and the gap between them is too narrow
/// to drive through anyway. Hulls that merely touch stay separate. The merged hull covers the
/// space between the obstacles, which is the price of keeping every hull convex.
///
/// # Examples
/// ```
/// use datamule_geometry::safety_hulls;
/// use glam::DVec2;
/// let obstacles = vec![
///     vec![DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0)],
///     vec![DVec2::new(100.0, 0.0)],
///     vec![DVec2::new(3.0, 0.0), DVec2::new(4.0, 1.0)],
/// ];
/// // With d_safe = 2 the first and third obstacles' hulls overlap; the second stays alone.
/// let hulls = safety_hulls(&obstacles, 2.0, 1.0)?;
/// assert_eq!(hulls.len(), 2);
/// assert_eq!(hulls[0].sources, vec![0, 2]);
/// assert_eq!(hulls[1].sources, vec![1]);
/// # Ok::<(), datamule_geometry::GeometryError>(())
/// ```
pub fn safety_hulls(
    obstacles: &[Vec<DVec2>],
    d_safe: f64,
    r_min: f64,
) -> Result<Vec<SafetyHull>, GeometryError> {
    check_parameters(d_safe, r_min)?;
    let mut hulls = Vec::with_capacity(obstacles.len());
    for (index, points) in obstacles.iter().enumerate() {
        let hull = build(points, d_safe, r_min, vec![index]).map_err(|error| match error {
            PointsError::Empty => GeometryError::EmptyObstacleAt { obstacle: index },
            PointsError::NotFinite { point, value } => GeometryError::ObstacleNotFinite {
                obstacle: index,
                point,
                value,
            },
        })?;
        hulls.push(hull);
    }
    Ok(super::merge::merge_overlapping(
        hulls,
        |points, sources| build(points, d_safe, r_min, sources).ok(),
        hulls_overlap,
    ))
}

/// Whether two hulls' interiors overlap by more than [`TOUCH_TOLERANCE`].
pub(crate) fn hulls_overlap(a: &SafetyHull, b: &SafetyHull) -> bool {
    let gap = Core::new(&a.corners).distance_to_core(&Core::new(&b.corners));
    gap < a.corner_radius + b.corner_radius - TOUCH_TOLERANCE
}

/// The convex hull of `points`, counter-clockwise, without repeated or collinear points.
///
/// Returns one point when all points coincide (within [`POINT_MERGE_TOLERANCE`]), two for
/// collinear points, and an empty vector for no points.
pub fn convex_hull_ccw(points: &[DVec2]) -> Vec<DVec2> {
    let scale = 1.0
        + points
            .iter()
            .fold(0.0_f64, |m, p| m.max(p.abs().max_element()));
    let eps = POINT_MERGE_TOLERANCE * scale;
    let unique = super::unique::unique_points(points, eps);
    if unique.len() <= 1 {
        return unique;
    }
    // The two mutually farthest-ish points span the set; if every point is within `eps` of the
    // line through them, the set is a segment. (parry's hull also needs this: it can miss an
    // end of a vertical collinear set.)
    let a = farthest_from(&unique, unique[0]);
    let b = farthest_from(&unique, a);
    let axis = b - a;
    let length = axis.length();
    let collinear = unique
        .iter()
        .all(|p| (axis.perp_dot(*p - a) / length).abs() <= eps);
    if collinear {
        let t_of = |p: &DVec2| axis.dot(*p - a);
        let lo = unique
            .iter()
            .copied()
            .fold(a, |m, p| if t_of(&p) < t_of(&m) { p } else { m });
        let hi = unique
            .iter()
            .copied()
            .fold(b, |m, p| if t_of(&p) > t_of(&m) { p } else { m });
        return vec![lo, hi];
    }
    let mut hull = parry2d_f64::transformation::convex_hull(&unique);
    if signed_area(&hull) < 0.0 {
        hull.reverse();
    }
    remove_flat_vertices(&mut hull, eps);
    hull
}

#[derive(Debug)]
enum PointsError {
    Empty,
    NotFinite { point: usize, value: f64 },
}

fn check_parameters(d_safe: f64, r_min: f64) -> Result<(), GeometryError> {
    if !d_safe.is_finite() || d_safe < 0.0 {
        return Err(GeometryError::InvalidDistance {
            what: "d_safe",
            value: d_safe,
        });
    }
    if !r_min.is_finite() {
        return Err(GeometryError::NotFinite {
            what: "r_min",
            value: r_min,
        });
    }
    if r_min <= 0.0 {
        return Err(GeometryError::NonPositiveRadius { radius: r_min });
    }
    Ok(())
}

fn build(
    points: &[DVec2],
    d_safe: f64,
    r_min: f64,
    sources: Vec<usize>,
) -> Result<SafetyHull, PointsError> {
    if points.is_empty() {
        return Err(PointsError::Empty);
    }
    for (point, p) in points.iter().enumerate() {
        for value in [p.x, p.y] {
            if !value.is_finite() {
                return Err(PointsError::NotFinite { point, value });
            }
        }
    }
    let obstacle = convex_hull_ccw(points);
    let centres = if d_safe >= r_min {
        mitred_offset(&obstacle, d_safe - r_min)
    } else {
        inward_centres(&obstacle, r_min - d_safe)
    };
    let corners = convex_hull_ccw(&centres);
    Ok(SafetyHull {
        corners,
        corner_radius: r_min,
        obstacle,
        d_safe,
        sources,
    })
}

/// The vertices of the mitred outward offset of a clean convex polygon (or point, or segment).
fn mitred_offset(polygon: &[DVec2], offset: f64) -> Vec<DVec2> {
    let n = polygon.len();
    let mut out = Vec::with_capacity(4 * n);
    if n == 1 {
        mitre_vertex(polygon[0], DVec2::X, DVec2::X, TAU, offset, &mut out);
        return out;
    }
    for i in 0..n {
        let prev = polygon[(i + n - 1) % n];
        let vertex = polygon[i];
        let next = polygon[(i + 1) % n];
        let normal_in = outward_normal(prev, vertex);
        let normal_out = outward_normal(vertex, next);
        let mut turn = normal_in
            .perp_dot(normal_out)
            .atan2(normal_in.dot(normal_out));
        if turn <= 0.0 {
            // Only a segment's ends (normals exactly opposite) land here: a half turn.
            turn += TAU;
        }
        mitre_vertex(vertex, normal_in, normal_out, turn, offset, &mut out);
    }
    out
}

/// Pushes the mitre points around `vertex` for normals turning from `normal_in` by `turn`
/// (counter-clockwise) to `normal_out`.
fn mitre_vertex(
    vertex: DVec2,
    normal_in: DVec2,
    normal_out: DVec2,
    turn: f64,
    offset: f64,
    out: &mut Vec<DVec2>,
) {
    let steps = ((turn / MAX_MITRE_TURN) - 1e-9).ceil().max(1.0) as usize;
    let step = turn / steps as f64;
    let normal_at = |j: usize| {
        if j == 0 {
            normal_in
        } else if j == steps {
            normal_out
        } else {
            DVec2::from_angle(j as f64 * step).rotate(normal_in)
        }
    };
    for j in 0..steps {
        let (m0, m1) = (normal_at(j), normal_at(j + 1));
        out.push(vertex + offset * (m0 + m1) / (1.0 + m0.dot(m1)));
    }
}

/// Corner centres for `d_safe < r_min`: each vertex moved inward by `shift` along its bisector.
fn inward_centres(polygon: &[DVec2], shift: f64) -> Vec<DVec2> {
    match polygon {
        [] => Vec::new(),
        [point] => vec![*point],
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
                    let to_prev = (polygon[(i + n - 1) % n] - vertex).normalize();
                    let to_next = (polygon[(i + 1) % n] - vertex).normalize();
                    let bisector = (to_prev + to_next).normalize_or_zero();
                    vertex + shift * bisector
                })
                .collect()
        }
    }
}

fn farthest_from(points: &[DVec2], origin: DVec2) -> DVec2 {
    points.iter().copied().fold(origin, |best, p| {
        if p.distance_squared(origin) > best.distance_squared(origin) {
            p
        } else {
            best
        }
    })
}

fn signed_area(polygon: &[DVec2]) -> f64 {
    let n = polygon.len();
    (0..n)
        .map(|i| polygon[i].perp_dot(polygon[(i + 1) % n]))
        .sum::<f64>()
        * 0.5
}

/// Removes vertices within `eps` of the segment joining their neighbours, and repeats.
fn remove_flat_vertices(polygon: &mut Vec<DVec2>, eps: f64) {
    let mut changed = true;
    while changed && polygon.len() > 2 {
        changed = false;
        let n = polygon.len();
        for i in 0..n {
            let prev = polygon[(i + n - 1) % n];
            let next = polygon[(i + 1) % n];
            let vertex = polygon[i];
            let chord = next - prev;
            let length = chord.length();
            let flat = length <= eps || (vertex - prev).perp_dot(chord) / length <= eps;
            if flat {
                polygon.remove(i);
                changed = true;
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use glam::DVec2;

    use super::*;

    /// Points on the boundary of `conv(obstacle) ⊕ disc(d_safe)`.
    fn grown_boundary(obstacle: &[DVec2], d_safe: f64) -> Vec<DVec2> {
        let hull = convex_hull_ccw(obstacle);
        let mut samples = Vec::new();
        for k in 0..720 {
            let direction = DVec2::from_angle(k as f64 * TAU / 720.0);
            // The support point of the grown set in `direction`.
            let support = hull.iter().copied().fold(hull[0], |best, p| {
                if p.dot(direction) > best.dot(direction) {
                    p
                } else {
                    best
                }
            });
            samples.push(support + d_safe * direction);
        }
        samples
    }

    fn assert_contains_grown(obstacle: &[DVec2], d_safe: f64, r_min: f64) {
        let hull = safety_hull(obstacle, d_safe, r_min).unwrap();
        for p in grown_boundary(obstacle, d_safe) {
            let sd = hull.signed_distance(p);
            assert!(
                sd <= 1e-9,
                "grown point {p} outside the hull by {sd} ({hull:?})"
            );
        }
    }

    #[test]
    fn merging_finds_the_pairs_a_scan_of_every_pair_finds() {
        // 150 small obstacles, crowded so that many hulls merge in chains.
        let mut state = 0x853c_49e6_748f_ea9b_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let obstacles: Vec<Vec<DVec2>> = (0..150)
            .map(|_| {
                let centre = DVec2::new(200.0 * next(), 200.0 * next());
                (0..3)
                    .map(|_| centre + DVec2::new(3.0 * next(), 3.0 * next()))
                    .collect()
            })
            .collect();
        let merged = safety_hulls(&obstacles, 1.0, 4.0).expect("valid");
        // The reference: the scan of every pair this function used before.
        let mut hulls: Vec<SafetyHull> = obstacles
            .iter()
            .enumerate()
            .map(|(index, points)| build(points, 1.0, 4.0, vec![index]).expect("valid"))
            .collect();
        let scan = |hulls: &[SafetyHull]| {
            (0..hulls.len()).find_map(|first| {
                (first + 1..hulls.len())
                    .find(|&second| hulls_overlap(&hulls[first], &hulls[second]))
                    .map(|second| (first, second))
            })
        };
        while let Some((first, second)) = scan(&hulls) {
            let absorbed = hulls.remove(second);
            let mut points = hulls[first].obstacle.clone();
            points.extend_from_slice(&absorbed.obstacle);
            let mut sources = hulls[first].sources.clone();
            sources.extend_from_slice(&absorbed.sources);
            sources.sort_unstable();
            hulls[first] = build(&points, 1.0, 4.0, sources).expect("valid");
        }
        assert!(merged.len() < 120, "many merge: {} hulls", merged.len());
        assert_eq!(merged, hulls);
    }

    #[test]
    fn point_obstacle_far_margin_gives_square_of_corners() {
        let hull = safety_hull(&[DVec2::new(1.0, 1.0)], 3.0, 1.0).unwrap();
        assert_eq!(hull.corners.len(), 4);
        for c in &hull.corners {
            assert!(((*c - DVec2::new(1.0, 1.0)).abs() - DVec2::splat(2.0)).length() < 1e-12);
        }
        assert_contains_grown(&[DVec2::new(1.0, 1.0)], 3.0, 1.0);
    }

    #[test]
    fn point_obstacle_small_margin_is_one_corner() {
        let hull = safety_hull(&[DVec2::new(1.0, 1.0)], 0.3, 1.0).unwrap();
        assert_eq!(hull.corners, vec![DVec2::new(1.0, 1.0)]);
        assert_eq!(hull.obstacle, vec![DVec2::new(1.0, 1.0)]);
    }

    #[test]
    fn repeated_points_count_as_one() {
        let p = DVec2::new(-2.0, 5.0);
        let hull = safety_hull(&[p, p, p], 0.0, 1.0).unwrap();
        assert_eq!(hull.obstacle, vec![p]);
    }

    #[test]
    fn two_point_obstacle_gives_rectangle_or_shortened_segment() {
        let a = DVec2::new(0.0, 0.0);
        let b = DVec2::new(4.0, 0.0);
        let wide = safety_hull(&[a, b], 2.0, 1.0).unwrap();
        assert_eq!(wide.corners.len(), 4);
        assert_contains_grown(&[a, b], 2.0, 1.0);
        let narrow = safety_hull(&[a, b], 0.25, 1.0).unwrap();
        assert_eq!(narrow.corners.len(), 2);
        let mut xs: Vec<f64> = narrow.corners.iter().map(|c| c.x).collect();
        xs.sort_by(f64::total_cmp);
        assert!((xs[0] - 0.75).abs() < 1e-12 && (xs[1] - 3.25).abs() < 1e-12);
        assert_contains_grown(&[a, b], 0.25, 1.0);
        // A segment shorter than twice the shift collapses to its midpoint.
        let short = safety_hull(&[a, DVec2::new(1.0, 0.0)], 0.0, 1.0).unwrap();
        assert_eq!(short.corners, vec![DVec2::new(0.5, 0.0)]);
    }

    #[test]
    fn vertical_collinear_points_span_the_whole_segment() {
        let points = [
            DVec2::new(2.0, 1.0),
            DVec2::new(2.0, -3.0),
            DVec2::new(2.0, 7.0),
            DVec2::new(2.0, 0.0),
        ];
        let hull = safety_hull(&points, 1.5, 1.0).unwrap();
        let mut ys: Vec<f64> = hull.obstacle.iter().map(|p| p.y).collect();
        ys.sort_by(f64::total_cmp);
        assert_eq!(ys, vec![-3.0, 7.0]);
        assert_contains_grown(&points, 1.5, 1.0);
    }

    #[test]
    fn sharp_triangle_keeps_its_margin_both_ways() {
        let spike = [
            DVec2::new(0.0, 0.0),
            DVec2::new(20.0, 0.5),
            DVec2::new(0.0, 1.0),
        ];
        for (d_safe, r_min) in [(3.0, 1.0), (1.0, 1.0), (0.2, 2.0), (0.0, 5.0)] {
            assert_contains_grown(&spike, d_safe, r_min);
        }
        // The sharp tip splits into several mitres so no corner reaches far past it.
        let hull = safety_hull(&spike, 3.0, 1.0).unwrap();
        let reach = hull.corners.iter().map(|c| c.x).fold(f64::MIN, f64::max);
        assert!(
            reach < 20.0 + 2.0 * std::f64::consts::SQRT_2 + 1e-9,
            "reach {reach}"
        );
    }

    #[test]
    fn obstacle_is_ccw_convex_hull_without_interior_or_collinear_points() {
        let points = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 2.0),
        ];
        let hull = safety_hull(&points, 1.0, 1.0).unwrap();
        assert_eq!(hull.obstacle.len(), 4);
        assert!(signed_area(&hull.obstacle) > 0.0);
        assert!(!hull.obstacle.contains(&DVec2::new(1.0, 0.0)));
    }

    #[test]
    fn bad_input_gives_typed_errors() {
        assert_eq!(
            safety_hull(&[], 1.0, 1.0),
            Err(GeometryError::EmptyObstacle)
        );
        assert_eq!(
            safety_hull(&[DVec2::ZERO, DVec2::new(1.0, f64::NAN)], 1.0, 1.0)
                .map(|_| ())
                .unwrap_err()
                .to_string(),
            "point 2 of obstacle 1 has a non-finite coordinate (NaN)"
        );
        assert!(matches!(
            safety_hull(&[DVec2::ZERO], -1.0, 1.0),
            Err(GeometryError::InvalidDistance { what: "d_safe", .. })
        ));
        assert!(matches!(
            safety_hull(&[DVec2::ZERO], 1.0, 0.0),
            Err(GeometryError::NonPositiveRadius { .. })
        ));
        assert!(matches!(
            safety_hull(&[DVec2::ZERO], 1.0, f64::INFINITY),
            Err(GeometryError::NotFinite { what: "r_min", .. })
        ));
        let obstacles = vec![vec![DVec2::ZERO], vec![]];
        assert_eq!(
            safety_hulls(&obstacles, 1.0, 1.0),
            Err(GeometryError::EmptyObstacleAt { obstacle: 1 })
        );
        let obstacles = vec![
            vec![DVec2::ZERO],
            vec![DVec2::ZERO],
            vec![DVec2::new(f64::INFINITY, 0.0)],
        ];
        assert!(matches!(
            safety_hulls(&obstacles, 1.0, 1.0),
            Err(GeometryError::ObstacleNotFinite {
                obstacle: 2,
                point: 0,
                ..
            })
        ));
    }

    #[test]
    fn merging_chains_until_no_overlap_and_keeps_touching_hulls_apart() {
        // Point obstacles with d_safe < Rmin are discs of radius Rmin = 1.
        let obstacles = vec![
            vec![DVec2::new(0.0, 0.0)],
            vec![DVec2::new(10.0, 0.0)],
            vec![DVec2::new(1.5, 0.0)],
            vec![DVec2::new(2.8, 0.0)],
            // Exactly touching obstacle 1's disc: stays separate.
            vec![DVec2::new(12.0, 0.0)],
        ];
        let hulls = safety_hulls(&obstacles, 0.5, 1.0).unwrap();
        assert_eq!(hulls.len(), 3);
        assert_eq!(hulls[0].sources, vec![0, 2, 3]);
        assert_eq!(hulls[1].sources, vec![1]);
        assert_eq!(hulls[2].sources, vec![4]);
        for pair in [(0, 1), (0, 2), (1, 2)] {
            assert!(!hulls_overlap(&hulls[pair.0], &hulls[pair.1]));
        }
        // The merged hull covers every merged obstacle with its margin.
        for p in [
            DVec2::new(-0.5, 0.0),
            DVec2::new(3.3, 0.0),
            DVec2::new(1.5, 0.5),
        ] {
            assert!(hulls[0].signed_distance(p) <= 1e-12);
        }
    }
}
