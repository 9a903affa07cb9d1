//! Basic measures of a ring: signed area, length, orientation, simplicity.

use crate::math::{pt, Point, Real};

/// Signed area (shoelace), positive for counter-clockwise rings, m².
///
/// ```
/// use firefront::geometry::signed_area;
/// use firefront::math::pt;
/// let sq = [pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)];
/// assert_eq!(signed_area(&sq), 1.0);
/// ```
pub fn signed_area(ring: &[Point]) -> Real {
    let n = ring.len();
    if n < 3 {
        return 0.0;
    }
    // Relative to the first vertex: keeps precision for rings far from the origin.
    let o = ring[0];
    let mut s = 0.0;
    for i in 1..n - 1 {
        let a = ring[i] - o;
        let b = ring[i + 1] - o;
        s += a.x * b.y - a.y * b.x;
    }
    0.5 * s
}

/// Unsigned area, m².
pub fn area(ring: &[Point]) -> Real {
    signed_area(ring).abs()
}

/// Closed length of the ring, m.
pub fn perimeter_length(ring: &[Point]) -> Real {
    let n = ring.len();
    if n < 2 {
        return 0.0;
    }
    (0..n).map(|i| (ring[(i + 1) % n] - ring[i]).norm()).sum()
}

/// True when the ring is counter-clockwise (positive signed area).
pub fn is_ccw(ring: &[Point]) -> bool {
    signed_area(ring) > 0.0
}

/// Reverse the ring in place if it is clockwise.
pub fn make_ccw(ring: &mut [Point]) {
    if signed_area(ring) < 0.0 {
        ring.reverse();
    }
}

/// Area centroid of a simple ring (vertex mean for degenerate rings).
pub fn centroid(ring: &[Point]) -> Point {
    let n = ring.len();
    if n == 0 {
        return pt(0.0, 0.0);
    }
    let o = ring[0];
    let (mut cx, mut cy, mut a2) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let p = ring[i] - o;
        let q = ring[(i + 1) % n] - o;
        let cross = p.x * q.y - q.x * p.y;
        a2 += cross;
        cx += (p.x + q.x) * cross;
        cy += (p.y + q.y) * cross;
    }
    if a2.abs() < 1e-12 {
        let m = ring.iter().fold(pt(0.0, 0.0), |acc, p| pt(acc.x + p.x, acc.y + p.y));
        return pt(m.x / n as Real, m.y / n as Real);
    }
    pt(o.x + cx / (3.0 * a2), o.y + cy / (3.0 * a2))
}

/// A regular `n`-gon of circumradius `radius_m` around `center`, counter-clockwise,
/// first vertex due east.
pub fn regular_polygon(center: Point, radius_m: Real, n: usize) -> Vec<Point> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as Real / n as Real;
            pt(center.x + radius_m * a.cos(), center.y + radius_m * a.sin())
        })
        .collect()
}

/// Axis-aligned bounding box `(min, max)` of a point set.
pub fn bbox(points: &[Point]) -> (Point, Point) {
    let mut lo = pt(Real::INFINITY, Real::INFINITY);
    let mut hi = pt(Real::NEG_INFINITY, Real::NEG_INFINITY);
    for p in points {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    (lo, hi)
}

/// Even-odd point-in-ring test (boundary points may go either way).
pub fn contains_point(ring: &[Point], p: Point) -> bool {
    let n = ring.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (ring[i], ring[j]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Closest point of segment [a, b] to `p` (a itself for a zero-length segment).
#[inline]
pub fn closest_on_segment(p: Point, a: Point, b: Point) -> Point {
    let ab = b - a;
    let l2 = ab.norm_squared();
    if l2 > 0.0 {
        a + ab * ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        a
    }
}

/// Closest point of a closed ring to `p`, by a scan of its edges (`None` for an empty ring).
/// For many queries against one ring use [`crate::geometry::SegmentIndex`].
pub fn nearest_point_on_ring(ring: &[Point], p: Point) -> Option<Point> {
    let n = ring.len();
    (0..n)
        .map(|i| closest_on_segment(p, ring[i], ring[(i + 1) % n]))
        .min_by(|q, r| (p - q).norm_squared().total_cmp(&(p - r).norm_squared()))
}

/// Orientation of the triple (a, b, c): > 0 left turn, < 0 right turn, 0 collinear.
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> Real {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::crossings::is_simple;

    #[test]
    fn square_measures() {
        let sq = vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)];
        assert_eq!(signed_area(&sq), 4.0);
        assert_eq!(perimeter_length(&sq), 8.0);
        assert!(is_ccw(&sq));
        assert_eq!(centroid(&sq), pt(1.0, 1.0));
        assert!(is_simple(&sq));
        assert!(contains_point(&sq, pt(1.0, 1.0)));
        assert!(!contains_point(&sq, pt(3.0, 1.0)));
    }

    #[test]
    fn bow_tie_is_not_simple() {
        let bow = vec![pt(0.0, 0.0), pt(2.0, 2.0), pt(2.0, 0.0), pt(0.0, 2.0)];
        assert!(!is_simple(&bow));
        // a vertex lying exactly on another edge
        let touch = vec![pt(0.0, 0.0), pt(4.0, 0.0), pt(4.0, 4.0), pt(2.0, 0.0), pt(0.0, 4.0)];
        assert!(!is_simple(&touch));
    }

    #[test]
    fn polygon_area_converges_to_circle() {
        let p = regular_polygon(pt(5.0, 5.0), 10.0, 1000);
        let exact = std::f64::consts::PI * 100.0;
        assert!((area(&p) - exact).abs() / exact < 1e-4);
    }
}
