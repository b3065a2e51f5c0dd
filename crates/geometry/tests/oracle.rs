//! Independent brute-force distances used as oracles (no code shared with the crate).

use glam::DVec2;

/// Distance from `p` to the segment `a → b`.
pub fn point_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    if d.length_squared() == 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
    p.distance(a + t * d)
}

/// Signed distance from `p` to the convex hull of `ccw` (counter-clockwise vertices, any count).
pub fn signed_distance_polygon(p: DVec2, ccw: &[DVec2]) -> f64 {
    let n = ccw.len();
    if n == 1 {
        return p.distance(ccw[0]);
    }
    let boundary = (0..n)
        .map(|i| point_segment(p, ccw[i], ccw[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min);
    let inside = n >= 3 && (0..n).all(|i| (ccw[(i + 1) % n] - ccw[i]).perp_dot(p - ccw[i]) > 0.0);
    if inside { -boundary } else { boundary }
}

/// Signed distance from `p` to a safety hull given by its corners and corner radius.
pub fn signed_distance_hull(p: DVec2, corners: &[DVec2], radius: f64) -> f64 {
    signed_distance_polygon(p, corners) - radius
}

/// Points on the boundary of `conv(points) ⊕ disc(margin)`, one per direction.
pub fn grown_boundary(points: &[DVec2], margin: f64, n_directions: usize) -> Vec<DVec2> {
    (0..n_directions)
        .map(|k| {
            let direction =
                DVec2::from_angle(k as f64 * std::f64::consts::TAU / n_directions as f64);
            let support = points.iter().copied().fold(points[0], |best, p| {
                if p.dot(direction) > best.dot(direction) {
                    p
                } else {
                    best
                }
            });
            support + margin * direction
        })
        .collect()
}
