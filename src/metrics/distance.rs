//! Symmetric distances between two perimeters: nearest-point distance, symmetric mean
//! distance (SMD) and Hausdorff distance. Unlike eq. (8) they are two-sided (an estimate
//! that misses a lobe of the truth is penalised) and they integrate along the curves, so vertex
//! density does not bias them.

use crate::geometry::SegmentIndex;
use crate::math::Point;

/// Distance from `p` to the closest point of the closed ring (∞ for an empty ring). One query,
/// so a linear scan: build a [`SegmentIndex`] for many queries against one ring.
pub fn nearest_distance(p: Point, ring: &[Point]) -> f64 {
    crate::geometry::nearest_point_on_ring(ring, p).map_or(f64::INFINITY, |q| (p - q).norm())
}

fn dist(p: Point, idx: &SegmentIndex) -> f64 {
    idx.nearest(p).map_or(f64::NAN, |n| n.distance_m)
}

/// One pass along the closed ring `a` against `b`: the length-weighted mean distance (the
/// line integral ∫_a d(x, b) ds / |a| by Simpson's rule on every edge: ends and midpoint) and
/// the largest sampled distance (vertices and edge midpoints, for the Hausdorff distance).
/// A ring of zero length (coincident vertices) averages its vertices. NaN for an empty `a`.
pub fn directed_stats(a: &[Point], b: &SegmentIndex) -> (f64, f64) {
    directed_stats_of_fires(std::slice::from_ref(&a), b)
}

/// [`directed_stats`] along every ring of `a` (several separate fires): the line integral and
/// the length summed over the rings, the largest sampled distance over all of them. NaN when `a`
/// has no vertex.
pub fn directed_stats_of_fires<R: AsRef<[Point]>>(a: &[R], b: &SegmentIndex) -> (f64, f64) {
    let (mut integral, mut length, mut max) = (0.0, 0.0, 0.0f64);
    let (mut vertex_sum, mut vertices) = (0.0, 0usize);
    for ring in a {
        let a = ring.as_ref();
        let n = a.len();
        if n == 0 {
            continue;
        }
        let dv: Vec<f64> = a.iter().map(|&p| dist(p, b)).collect();
        max = dv.iter().copied().fold(max, f64::max);
        for i in 0..n {
            let (p, q) = (a[i], a[(i + 1) % n]);
            let l = (q - p).norm();
            if l > 0.0 {
                let dm = dist(Point::from((p.coords + q.coords) * 0.5), b);
                max = max.max(dm);
                integral += l * (dv[i] + 4.0 * dm + dv[(i + 1) % n]) / 6.0;
                length += l;
            }
        }
        vertex_sum += dv.iter().sum::<f64>();
        vertices += n;
    }
    if vertices == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mean = if length > 0.0 { integral / length } else { vertex_sum / vertices as f64 };
    (mean, max)
}

/// Mean distance from the closed ring `a` to `b`, averaged along `a`'s length (see
/// [`directed_stats`]).
pub fn directed_mean_distance(a: &[Point], b: &SegmentIndex) -> f64 {
    directed_stats(a, b).0
}

/// Symmetric mean distance: ½ (mean distance from `a` to `b` + mean from `b` to `a`), each a
/// length-weighted mean along the ring (see [`directed_mean_distance`]), m. 0 for two empty
/// rings, NaN when exactly one is empty.
///
/// ```
/// use firefront::geometry::regular_polygon;
/// use firefront::math::pt;
/// use firefront::metrics::symmetric_mean_distance;
/// let a = regular_polygon(pt(0.0, 0.0), 100.0, 400);
/// let b = regular_polygon(pt(0.0, 0.0), 90.0, 400);
/// assert!((symmetric_mean_distance(&a, &b) - 10.0).abs() < 0.05);
/// ```
pub fn symmetric_mean_distance(a: &[Point], b: &[Point]) -> f64 {
    symmetric_mean_distance_indexed(a, &SegmentIndex::from_ring(a), b, &SegmentIndex::from_ring(b))
}

/// [`symmetric_mean_distance`] with both rings already indexed.
pub fn symmetric_mean_distance_indexed(a: &[Point], a_idx: &SegmentIndex, b: &[Point], b_idx: &SegmentIndex) -> f64 {
    match (a.is_empty(), b.is_empty()) {
        (true, true) => 0.0,
        (false, false) => 0.5 * (directed_mean_distance(a, b_idx) + directed_mean_distance(b, a_idx)),
        _ => f64::NAN,
    }
}

/// Directed Hausdorff distance max_{x∈a} d(x, b), sampled at `a`'s vertices and edge
/// midpoints. Since d(·, b) is 1-Lipschitz, the true value lies in [h, h + L/4] where L is
/// `a`'s longest edge (12.5 m for Ω = 50 m segments; usually far less, because the maximum
/// is mostly reached at a vertex of a convex bulge).
pub fn directed_hausdorff(a: &[Point], b: &SegmentIndex) -> f64 {
    directed_stats(a, b).1
}

/// SMD and Hausdorff together from one pass in each direction: (smd_m, hausdorff_m).
pub fn smd_and_hausdorff_indexed(a: &[Point], a_idx: &SegmentIndex, b: &[Point], b_idx: &SegmentIndex) -> (f64, f64) {
    smd_and_hausdorff_of_fires(&[a], a_idx, &[b], b_idx)
}

/// [`smd_and_hausdorff_indexed`] between two sets of separate fires, each set indexed whole.
pub fn smd_and_hausdorff_of_fires<R: AsRef<[Point]>>(
    a: &[R],
    a_idx: &SegmentIndex,
    b: &[R],
    b_idx: &SegmentIndex,
) -> (f64, f64) {
    let empty = |r: &[R]| r.iter().all(|x| x.as_ref().is_empty());
    match (empty(a), empty(b)) {
        (true, true) => (0.0, 0.0),
        (false, false) => {
            let (ma, ha) = directed_stats_of_fires(a, b_idx);
            let (mb, hb) = directed_stats_of_fires(b, a_idx);
            (0.5 * (ma + mb), ha.max(hb))
        }
        _ => (f64::NAN, f64::NAN),
    }
}

/// Hausdorff distance between two closed rings, max of the two directed distances, m; an
/// approximation from below by at most a quarter of the longest edge (see
/// [`directed_hausdorff`]). 0 for two empty rings, NaN when exactly one is empty.
pub fn hausdorff(a: &[Point], b: &[Point]) -> f64 {
    hausdorff_indexed(a, &SegmentIndex::from_ring(a), b, &SegmentIndex::from_ring(b))
}

/// [`hausdorff`] with both rings already indexed.
pub fn hausdorff_indexed(a: &[Point], a_idx: &SegmentIndex, b: &[Point], b_idx: &SegmentIndex) -> f64 {
    match (a.is_empty(), b.is_empty()) {
        (true, true) => 0.0,
        (false, false) => directed_hausdorff(a, b_idx).max(directed_hausdorff(b, a_idx)),
        _ => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    fn square(x0: f64, y0: f64, side: f64) -> Vec<Point> {
        vec![pt(x0, y0), pt(x0 + side, y0), pt(x0 + side, y0 + side), pt(x0, y0 + side)]
    }

    #[test]
    fn nearest_distance_by_hand() {
        let sq = square(0.0, 0.0, 2.0);
        assert!((nearest_distance(pt(1.0, 1.0), &sq) - 1.0).abs() < 1e-12);
        assert!((nearest_distance(pt(5.0, 6.0), &sq) - 5.0).abs() < 1e-12);
        assert!(nearest_distance(pt(0.0, 0.0), &[]).is_infinite());
    }

    fn subdivide(r: &[Point], k: usize) -> Vec<Point> {
        let n = r.len();
        (0..n).flat_map(|i| (0..k).map(move |j| r[i] + (r[(i + 1) % n] - r[i]) * (j as f64 / k as f64))).collect()
    }

    /// Side-2 squares a = [0,2]² and b = a shifted by (1, 0), worked by hand.
    /// Hausdorff: a's left edge is 1 from b's left edge (x = 1), b's right edge likewise: 1.
    /// Mean from a to b along a's boundary: left edge d = 1 (length 2); bottom edge d = 1 − x
    /// for x ∈ [0, 1] (nearest is b's corner (1, 0)), 0 for x ∈ [1, 2]: integral ½; top the
    /// same; right edge x = 2 lies inside b, d = min(y, 2 − y): integral 1. Total 4 over
    /// length 8: 0.5, and b to a is the mirror image, so SMD = 0.5.
    #[test]
    fn shifted_squares_by_hand() {
        let a = square(0.0, 0.0, 2.0);
        let b = square(1.0, 0.0, 2.0);
        assert!((hausdorff(&a, &b) - 1.0).abs() < 1e-12);
        // Simpson is not exact on the kinked distance functions of single 2 m edges; with the
        // edges cut into 200 pieces it is, up to O(h²) at the kinks.
        let smd_dense = symmetric_mean_distance(&subdivide(&a, 200), &subdivide(&b, 200));
        assert!((smd_dense - 0.5).abs() < 1e-4, "{smd_dense}");
        let smd = symmetric_mean_distance(&a, &b);
        assert!((smd - 0.5).abs() < 0.1, "{smd}");
    }

    #[test]
    fn concentric_circles() {
        let a = regular_polygon(pt(5000.0, 5000.0), 300.0, 300);
        let b = regular_polygon(pt(5000.0, 5000.0), 250.0, 1000);
        let h = hausdorff(&a, &b);
        // Polygon sag bounds: 300 − 250 ± (300·(1 − cos(π/300)) + 250·(1 − cos(π/1000))).
        let sag = 300.0 * (1.0 - (std::f64::consts::PI / 300.0).cos())
            + 250.0 * (1.0 - (std::f64::consts::PI / 1000.0).cos());
        assert!((h - 50.0).abs() <= sag + 1e-9, "{h}");
        let smd = symmetric_mean_distance(&a, &b);
        assert!((smd - 50.0).abs() <= sag + 1e-9, "{smd}");
    }

    #[test]
    fn identical_and_empty() {
        let r = regular_polygon(pt(1.0, 2.0), 30.0, 50);
        assert!(hausdorff(&r, &r) < 1e-12 && symmetric_mean_distance(&r, &r) < 1e-12);
        assert_eq!(hausdorff(&[], &[]), 0.0);
        assert!(hausdorff(&r, &[]).is_nan() && symmetric_mean_distance(&[], &r).is_nan());
        let p = [pt(31.0, 2.0)];
        assert!((symmetric_mean_distance(&p, &p)).abs() < 1e-12);
    }

    /// Hausdorff sees a lobe that the one-sided eps_d of a small estimate does not weigh.
    #[test]
    fn hausdorff_sees_missing_lobe() {
        let truth = vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, 10.0), pt(5.0, 40.0), pt(0.0, 10.0)];
        let est = square(0.0, 0.0, 10.0);
        assert!((hausdorff(&est, &truth) - 30.0).abs() < 1e-9);
    }
}
