//! Douglas–Peucker simplification of closed rings.

use super::closest_on_segment;
use crate::math::Point;

fn finite(p: &Point) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    (p - closest_on_segment(p, a, b)).norm()
}

/// Douglas–Peucker on the open chain `pts[lo..=hi]`, marking kept vertices (iterative, so a
/// long chain cannot overflow the stack).
fn dp_mark(pts: &[Point], lo: usize, hi: usize, tol: f64, keep: &mut [bool]) {
    let mut stack = vec![(lo, hi)];
    while let Some((a, b)) = stack.pop() {
        keep[a] = true;
        keep[b] = true;
        if b <= a + 1 {
            continue;
        }
        let (mut worst, mut at) = (-1.0, a);
        for i in a + 1..b {
            let d = point_segment_distance(pts[i], pts[a], pts[b]);
            if d > worst {
                worst = d;
                at = i;
            }
        }
        if worst > tol {
            stack.push((a, at));
            stack.push((at, b));
        }
    }
}

/// Simplify a closed ring: split it at vertex 0 and the vertex farthest from it, and run
/// Douglas–Peucker on both halves. Non-finite vertices are dropped first.
pub fn simplify_ring(ring: &[Point], tol_m: f64) -> Vec<Point> {
    let pts: Vec<Point> = ring.iter().copied().filter(finite).collect();
    let n = pts.len();
    if n <= 4 {
        return pts;
    }
    let far = (1..n).max_by(|&i, &j| (pts[i] - pts[0]).norm().total_cmp(&(pts[j] - pts[0]).norm())).unwrap_or(n / 2);
    let mut closed = pts.clone();
    closed.push(pts[0]);
    let mut keep = vec![false; n + 1];
    dp_mark(&closed, 0, far, tol_m, &mut keep);
    dp_mark(&closed, far, n, tol_m, &mut keep);
    (0..n).filter(|&i| keep[i]).map(|i| pts[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    #[test]
    fn simplify_keeps_shape_within_tolerance() {
        let ring = regular_polygon(pt(0.0, 0.0), 1000.0, 4000);
        let s = simplify_ring(&ring, 0.25);
        assert!(s.len() < ring.len() / 2, "{}", s.len());
        // Every dropped vertex is within the tolerance of the simplified ring.
        for p in &ring {
            assert!(crate::metrics::nearest_distance(*p, &s) <= 0.25 + 1e-9);
        }
        assert_eq!(simplify_ring(&[pt(0.0, 0.0), pt(f64::NAN, 0.0)], 1.0).len(), 1);
    }
}
