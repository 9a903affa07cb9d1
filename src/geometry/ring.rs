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

/// True when `p` is inside the ring or on its boundary (one pass: the even-odd crossings and,
/// exactly, whether `p` lies on an edge).
pub fn covers_point(ring: &[Point], p: Point) -> bool {
    let n = ring.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (ring[i], ring[j]);
        if on_segment(a, b, p) {
            return true;
        }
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

/// True when `p` lies on the closed segment [a, b] (exact orientation test).
#[inline]
pub fn on_segment(a: Point, b: Point, p: Point) -> bool {
    orient(a, b, p) == 0.0 && in_span(a, b, p)
}

/// `p` within the bounding box of [a, b].
#[inline]
fn in_span(a: Point, b: Point, p: Point) -> bool {
    a.x.min(b.x) <= p.x && p.x <= a.x.max(b.x) && a.y.min(b.y) <= p.y && p.y <= a.y.max(b.y)
}

/// True when the closed segments [a, b] and [c, d] share a point: a proper crossing, an
/// endpoint on the other segment, or a collinear overlap.
pub fn segments_touch(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    (d1 == 0.0 && in_span(c, d, a))
        || (d2 == 0.0 && in_span(c, d, b))
        || (d3 == 0.0 && in_span(a, b, c))
        || (d4 == 0.0 && in_span(a, b, d))
}

/// True when two closed rings share ground: their boundaries touch or cross, or one lies
/// inside the other. Only the segments within both rings' boxes are compared, pair by pair.
pub fn rings_touch(a: &[Point], b: &[Point]) -> bool {
    use crate::geometry::aabb::Aabb;
    if a.is_empty() || b.is_empty() {
        return false;
    }
    let (ba, bb) = (Aabb::around(a), Aabb::around(b));
    if !ba.overlaps(&bb) {
        return false;
    }
    let both = Aabb::new(
        Point::new(ba.min.x.max(bb.min.x), ba.min.y.max(bb.min.y)),
        Point::new(ba.max.x.min(bb.max.x), ba.max.y.min(bb.max.y)),
    );
    let near = |r: &[Point]| -> Vec<(Point, Point)> {
        let n = r.len();
        (0..n).map(|i| (r[i], r[(i + 1) % n])).filter(|&(p, q)| Aabb::around(&[p, q]).overlaps(&both)).collect()
    };
    let (sa, sb) = (near(a), near(b));
    if sa.iter().any(|&(p, q)| sb.iter().any(|&(c, d)| segments_touch(p, q, c, d))) {
        return true;
    }
    contains_point(b, a[0]) || contains_point(a, b[0])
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

/// The closest point to `p` on any of several rings (separate fires); the first ring's on ties.
pub fn nearest_point_on_fires(rings: &[Vec<Point>], p: Point) -> Option<Point> {
    rings.iter().filter_map(|r| nearest_point_on_ring(r, p)).reduce(|a, b| {
        if (p - b).norm_squared() < (p - a).norm_squared() {
            b
        } else {
            a
        }
    })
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
    fn boundary_points_and_touching_segments() {
        let sq = vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)];
        assert!(covers_point(&sq, pt(1.0, 1.0)));
        assert!(covers_point(&sq, pt(2.0, 1.0)), "on an edge");
        assert!(covers_point(&sq, pt(0.0, 0.0)), "a vertex");
        assert!(!covers_point(&sq, pt(2.0 + 1e-9, 1.0)));
        let (a, b) = (pt(0.0, 0.0), pt(2.0, 2.0));
        assert!(segments_touch(a, b, pt(0.0, 2.0), pt(2.0, 0.0)), "proper crossing");
        assert!(segments_touch(a, b, pt(1.0, 1.0), pt(3.0, 0.0)), "endpoint on the other");
        assert!(segments_touch(a, b, pt(2.0, 2.0), pt(3.0, 3.0)), "shared endpoint, collinear");
        assert!(segments_touch(a, b, pt(1.0, 1.0), pt(3.0, 3.0)), "collinear overlap");
        assert!(!segments_touch(a, b, pt(2.5, 2.5), pt(3.0, 3.0)), "collinear, apart");
        assert!(!segments_touch(a, b, pt(0.0, 1.0), pt(0.9, 1.0)), "short of the diagonal");
        assert!(!segments_touch(a, b, pt(3.0, 0.0), pt(3.0, 5.0)), "beyond the end");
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

    #[test]
    fn rings_touch_when_they_cross_touch_or_nest() {
        let sq = |x: f64, y: f64, w: f64| vec![pt(x, y), pt(x + w, y), pt(x + w, y + w), pt(x, y + w)];
        assert!(rings_touch(&sq(0.0, 0.0, 10.0), &sq(5.0, 5.0, 10.0)), "crossing");
        assert!(rings_touch(&sq(0.0, 0.0, 10.0), &sq(10.0, 2.0, 5.0)), "an edge on an edge");
        assert!(rings_touch(&sq(0.0, 0.0, 10.0), &sq(2.0, 2.0, 3.0)), "nested");
        assert!(rings_touch(&sq(2.0, 2.0, 3.0), &sq(0.0, 0.0, 10.0)), "nested, the other way");
        assert!(!rings_touch(&sq(0.0, 0.0, 10.0), &sq(10.5, 0.0, 10.0)), "apart");
        // an L whose box overlaps a square it does not reach
        let l = vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, 2.0), pt(2.0, 2.0), pt(2.0, 10.0), pt(0.0, 10.0)];
        assert!(!rings_touch(&l, &sq(5.0, 5.0, 4.0)), "boxes overlap, rings apart");
        assert!(!rings_touch(&[], &sq(0.0, 0.0, 1.0)));
    }
}
