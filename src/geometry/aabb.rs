//! Axis-aligned boxes: growing and merging (the segment index's tree), distance and line
//! intervals (its queries), and clipping of segments (Liang–Barsky) and rings
//! (Sutherland–Hodgman) to a box (camera footprints, plot panels).

use crate::geometry::ring::signed_area;
use crate::math::{pt, Point, Vector};

/// A closed axis-aligned box [min, max]; empty when min > max on an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Point,
    pub max: Point,
}

impl Aabb {
    /// The empty box: growing it by a point gives that point.
    pub const EMPTY: Aabb =
        Aabb { min: Point::new(f64::INFINITY, f64::INFINITY), max: Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY) };

    pub fn new(min: Point, max: Point) -> Self {
        Self { min, max }
    }

    /// The smallest box holding every point (empty for none).
    pub fn around(points: &[Point]) -> Self {
        let mut b = Self::EMPTY;
        for &p in points {
            b.grow(p);
        }
        b
    }

    /// True when the box holds no point.
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y)
    }

    pub fn grow(&mut self, p: Point) {
        for k in 0..2 {
            self.min[k] = self.min[k].min(p[k]);
            self.max[k] = self.max[k].max(p[k]);
        }
    }

    pub fn merge(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: pt(self.min[0].min(o.min[0]), self.min[1].min(o.min[1])),
            max: pt(self.max[0].max(o.max[0]), self.max[1].max(o.max[1])),
        }
    }

    /// True when the two closed boxes share a point (touching counts).
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.min.x <= o.max.x && o.min.x <= self.max.x && self.min.y <= o.max.y && o.min.y <= self.max.y
    }

    /// True when `p` is in the closed box.
    pub fn contains(&self, p: Point) -> bool {
        self.min.x <= p.x && p.x <= self.max.x && self.min.y <= p.y && p.y <= self.max.y
    }

    /// Squared distance from `p` to the box (0 inside).
    pub fn dist2(&self, p: Point) -> f64 {
        let mut d2 = 0.0;
        for k in 0..2 {
            let d = (self.min[k] - p[k]).max(0.0).max(p[k] - self.max[k]);
            d2 += d * d;
        }
        d2
    }

    /// Parameter interval [t0, t1] over which `o + t·d` lies in the box, clipped to
    /// [lo, hi]; `None` when empty (slab method, with the axis-parallel case done apart so a
    /// zero direction component never divides).
    pub fn line_interval(&self, o: Point, d: Vector, lo: f64, hi: f64) -> Option<(f64, f64)> {
        // (a zero component's inverse is infinite and never used)
        self.line_interval_inv(o, d, Vector::new(1.0 / d.x, 1.0 / d.y), lo, hi)
    }

    /// [`Self::line_interval`] given `inv` = (1/d.x, 1/d.y), for many boxes against one line:
    /// the same arithmetic without two divisions per box.
    pub fn line_interval_inv(&self, o: Point, d: Vector, inv: Vector, lo: f64, hi: f64) -> Option<(f64, f64)> {
        let (mut t0, mut t1) = (lo, hi);
        for k in 0..2 {
            if d[k] == 0.0 {
                if o[k] < self.min[k] || o[k] > self.max[k] {
                    return None;
                }
            } else {
                let (mut a, mut b) = ((self.min[k] - o[k]) * inv[k], (self.max[k] - o[k]) * inv[k]);
                if a > b {
                    std::mem::swap(&mut a, &mut b);
                }
                t0 = t0.max(a);
                t1 = t1.min(b);
                if t0 > t1 {
                    return None;
                }
            }
        }
        Some((t0, t1))
    }

    /// Clip segment a→b to the box (Liang–Barsky). Returns the parameters (t0, t1) of the part
    /// inside, if any.
    pub fn clip_segment(&self, a: Point, b: Point) -> Option<(f64, f64)> {
        let d = b - a;
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in
            [(-d.x, a.x - self.min.x), (d.x, self.max.x - a.x), (-d.y, a.y - self.min.y), (d.y, self.max.y - a.y)]
        {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    if r > t1 {
                        return None;
                    }
                    t0 = t0.max(r);
                } else {
                    if r < t0 {
                        return None;
                    }
                    t1 = t1.min(r);
                }
            }
        }
        (t0 <= t1).then_some((t0, t1))
    }

    /// Sutherland–Hodgman clip of a ring to the box. The result may run along the box's edges
    /// (zero-width bridges between pieces), but its winding-number region is exactly
    /// ring ∩ box, which is what a boolean on it needs. Empty when they do not overlap.
    pub fn clip_ring(&self, ring: &[Point]) -> Vec<Point> {
        let mut poly: Vec<Point> = ring.to_vec();
        // (axis, bound, keep >= bound?)
        for (axis, bound, keep_ge) in
            [(0usize, self.min.x, true), (0, self.max.x, false), (1, self.min.y, true), (1, self.max.y, false)]
        {
            if poly.is_empty() {
                break;
            }
            let inside = |p: &Point| {
                let v = if axis == 0 { p.x } else { p.y };
                if keep_ge {
                    v >= bound
                } else {
                    v <= bound
                }
            };
            let cut = |a: Point, b: Point| {
                let (va, vb) = if axis == 0 { (a.x, b.x) } else { (a.y, b.y) };
                let t = (bound - va) / (vb - va);
                let mut p = a + (b - a) * t;
                if axis == 0 {
                    p.x = bound;
                } else {
                    p.y = bound;
                }
                p
            };
            let mut out = Vec::with_capacity(poly.len() + 4);
            let n = poly.len();
            for i in 0..n {
                let cur = poly[i];
                let prev = poly[(i + n - 1) % n];
                let (ic, ip) = (inside(&cur), inside(&prev));
                if ic {
                    if !ip {
                        out.push(cut(prev, cur));
                    }
                    out.push(cur);
                } else if ip {
                    out.push(cut(prev, cur));
                }
            }
            out.dedup();
            if out.len() > 1 && out.first() == out.last() {
                out.pop();
            }
            poly = out;
        }
        if poly.len() < 3 || signed_area(&poly).abs() < 1e-6 {
            return Vec::new();
        }
        poly
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::ring::area;

    #[test]
    fn segment_clip_parameters() {
        let b = Aabb::new(pt(0.0, 0.0), pt(10.0, 10.0));
        assert_eq!(b.clip_segment(pt(-5.0, 5.0), pt(15.0, 5.0)), Some((0.25, 0.75)));
        assert_eq!(b.clip_segment(pt(-5.0, 15.0), pt(15.0, 15.0)), None);
        assert_eq!(b.clip_segment(pt(2.0, 2.0), pt(3.0, 3.0)), Some((0.0, 1.0)));
        assert!(Aabb::EMPTY.is_empty() && !b.is_empty());
        assert_eq!(Aabb::around(&[pt(1.0, 5.0), pt(3.0, -2.0)]), Aabb::new(pt(1.0, -2.0), pt(3.0, 5.0)));
    }

    #[test]
    fn clipped_ring_has_the_intersection_area() {
        let sq = vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, 10.0), pt(0.0, 10.0)];
        let c = Aabb::new(pt(5.0, 5.0), pt(20.0, 20.0)).clip_ring(&sq);
        assert!((area(&c) - 25.0).abs() < 1e-9);
        assert!(Aabb::new(pt(20.0, 20.0), pt(30.0, 30.0)).clip_ring(&sq).is_empty());
        // concave U shape: two prongs in the box joined along the box edge (degenerate bridge)
        let u = vec![
            pt(0.0, 0.0),
            pt(30.0, 0.0),
            pt(30.0, 30.0),
            pt(20.0, 30.0),
            pt(20.0, 10.0),
            pt(10.0, 10.0),
            pt(10.0, 30.0),
            pt(0.0, 30.0),
        ];
        let c = Aabb::new(pt(-5.0, 20.0), pt(35.0, 40.0)).clip_ring(&u);
        assert!((signed_area(&c) - 200.0).abs() < 1e-9, "{}", signed_area(&c));
    }
}
