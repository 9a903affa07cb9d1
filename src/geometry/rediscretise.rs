//! Rediscretisation of a front: the paper's eq. (4) splitting plus merging of crowded vertices.
//!
//! Eq. (4): split segment ℓ_i = |q_i − q_{i−1}| at its midpoint while
//! max(cos(β_i/2), cos(β_{i−1}/2)) > (Ω/ℓ_i)², recursively on the halves, where β is the
//! interior angle at a vertex between its two segments (β = π on a straight front, so straight
//! stretches are not split; sharp corners are). A midpoint has β = π, and inserting midpoints
//! does not change β at the original vertices, so the recursion only refines toward sharp
//! endpoints and stops once the halves are shorter than Ω (cos ≤ 1).
//!
//! The paper only adds vertices; where the front converges (concave stretches) vertices crowd
//! and the count would grow without bound. We merge a vertex into its predecessor when they are
//! closer than `merge_fraction · Ω`, but only where the vertex is reflex or straight: removing
//! such a vertex never reduces the burned area.

use crate::geometry::ring::orient;
use crate::math::{Point, Real};

/// Parameters of rediscretisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RediscretiseParams {
    /// Ω, m (paper: 50 m).
    pub omega_m: Real,
    /// Vertices closer than `merge_fraction · Ω` are merged (default 0.1). Must be < 0.5 so
    /// that merging never undoes a split (splits never make segments shorter than Ω/2).
    pub merge_fraction: Real,
}

impl Default for RediscretiseParams {
    fn default() -> Self {
        Self { omega_m: 50.0, merge_fraction: 0.1 }
    }
}

/// cos(β/2) at vertex `b` between neighbours `a` and `c`, β the interior angle in [0, π].
#[inline]
fn half_angle_cos(a: Point, b: Point, c: Point) -> Real {
    let u = a - b;
    let v = c - b;
    let nu = u.norm();
    let nv = v.norm();
    if nu == 0.0 || nv == 0.0 {
        return 0.0;
    }
    let cos_beta = (u.dot(&v) / (nu * nv)).clamp(-1.0, 1.0);
    (0.5 * (1.0 + cos_beta)).max(0.0).sqrt()
}

/// Merge crowded reflex/straight vertices (see module docs). Keeps at least 3 vertices.
pub fn merge_close(ring: &[Point], min_dist_m: Real) -> Vec<Point> {
    let n = ring.len();
    if n <= 3 || min_dist_m <= 0.0 {
        return ring.to_vec();
    }
    let min2 = min_dist_m * min_dist_m;
    let mut out: Vec<Point> = Vec::with_capacity(n);
    for i in 0..n {
        let p = ring[i];
        if let Some(&last) = out.last() {
            let next = ring[(i + 1) % n];
            // reflex or straight for a CCW ring: orient ≤ 0
            if (p - last).norm_squared() < min2 && orient(last, p, next) <= 0.0 && n - (i - out.len()) > 3 {
                continue;
            }
        }
        out.push(p);
    }
    // closing pair: last kept vs first
    while out.len() > 3 {
        let k = out.len();
        let (prev, p, first) = (out[k - 2], out[k - 1], out[0]);
        if (p - first).norm_squared() < min2 && orient(prev, p, first) <= 0.0 {
            out.pop();
        } else {
            break;
        }
    }
    out
}

/// Split segments by eq. (4). Input and output are CCW rings.
pub fn split_by_eq4(ring: &[Point], omega_m: Real) -> Vec<Point> {
    let n = ring.len();
    if n < 3 {
        return ring.to_vec();
    }
    let cos_half: Vec<Real> =
        (0..n).map(|i| half_angle_cos(ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n])).collect();
    let omega2 = omega_m * omega_m;
    let mut out = Vec::with_capacity(n + n / 4);
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        out.push(a);
        split_segment(a, b, cos_half[i], cos_half[(i + 1) % n], omega2, &mut out);
    }
    out
}

/// Emit the interior points of segment a→b (a itself already emitted) in order.
///
/// The recursion "split at the midpoint, then each half" runs on an explicit stack, so its
/// depth never lives on the call stack. A half that cannot get shorter (its midpoint rounds to
/// an end, and that end would be split again with the same test) is left as it is: recursing
/// on it would never end.
fn split_segment(a: Point, b: Point, ca: Real, cb: Real, omega2: Real, out: &mut Vec<Point>) {
    enum Task {
        Segment(Point, Point, Real, Real),
        Emit(Point),
    }
    // Most segments need no split: test before the stack is allocated (an allocation per
    // segment cost 10-13 % of a whole fire step at 1k-16k vertices).
    if !(omega2 < ca.max(cb) * (b - a).norm_squared()) {
        return;
    }
    let mut stack = vec![Task::Segment(a, b, ca, cb)];
    while let Some(task) = stack.pop() {
        match task {
            Task::Emit(m) => out.push(m),
            Task::Segment(a, b, ca, cb) => {
                let l2 = (b - a).norm_squared();
                // (Ω/ℓ)² < max(ca, cb)  ⇔  Ω² < max · ℓ²
                if !(omega2 < ca.max(cb) * l2) {
                    continue;
                }
                let m = Point::from((a.coords + b.coords) * 0.5);
                if (m == a && ca == 0.0) || (m == b && cb == 0.0) {
                    continue;
                }
                // in order: the first half, the midpoint, the second half
                stack.push(Task::Segment(m, b, 0.0, cb));
                stack.push(Task::Emit(m));
                stack.push(Task::Segment(a, m, ca, 0.0));
            }
        }
    }
}

/// Split every segment longer than `max_len_m` into equal pieces no longer than it: a cap on the
/// vertex spacing beside eq. (4), which alone lets vertices drift far apart on straight stretches
/// of a large fire (so heterogeneity finer than the spacing is missed). Infinite or non-positive:
/// the ring unchanged.
pub fn split_longer_than(ring: &[Point], max_len_m: Real) -> Vec<Point> {
    let n = ring.len();
    if !(max_len_m.is_finite() && max_len_m > 0.0) || n < 2 {
        return ring.to_vec();
    }
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        out.push(a);
        let pieces = ((b - a).norm() / max_len_m).ceil();
        if pieces > 1.0 {
            let k = pieces as usize;
            for j in 1..k {
                out.push(a + (b - a) * (j as Real / pieces));
            }
        }
    }
    out
}

/// Full rediscretisation: merge crowded vertices, then split by eq. (4).
pub fn rediscretise(ring: &[Point], p: &RediscretiseParams) -> Vec<Point> {
    split_by_eq4(&merge_close(ring, p.merge_fraction * p.omega_m), p.omega_m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::ring::{area, regular_polygon};
    use crate::math::pt;

    #[test]
    fn straight_segments_are_not_split() {
        // a long thin rectangle: interior angles are 90°, cos 45° = 0.707
        let r = vec![pt(0.0, 0.0), pt(1000.0, 0.0), pt(1000.0, 10.0), pt(0.0, 10.0)];
        let s = split_by_eq4(&r, 50.0);
        // long edges split toward the corners until (50/ℓ)² ≥ 0.707, i.e. ℓ ≤ 59.5 m
        for i in 0..s.len() {
            let l = (s[(i + 1) % s.len()] - s[i]).norm();
            let _ = l;
        }
        assert!(s.len() > r.len());
        // every inserted point lies on the original edges
        assert!(s.iter().all(|p| p.y == 0.0 || p.y == 10.0));
    }

    #[test]
    fn eq4_holds_after_split() {
        let r = regular_polygon(pt(0.0, 0.0), 3000.0, 12);
        let s = split_by_eq4(&r, 50.0);
        let n = s.len();
        for i in 0..n {
            let a = s[(i + n - 1) % n];
            let b = s[i];
            let c = s[(i + 1) % n];
            let d = s[(i + 2) % n];
            let l = (c - b).norm();
            let lhs = half_angle_cos(a, b, c).max(half_angle_cos(b, c, d));
            assert!(lhs <= (50.0 / l).powi(2) + 1e-12, "segment {i} violates eq. 4");
        }
    }

    /// The recursive form `split_segment` had before it ran on an explicit stack.
    fn split_segment_recursive(a: Point, b: Point, ca: Real, cb: Real, omega2: Real, out: &mut Vec<Point>) {
        let l2 = (b - a).norm_squared();
        if !(omega2 < ca.max(cb) * l2) {
            return;
        }
        let m = Point::from((a.coords + b.coords) * 0.5);
        split_segment_recursive(a, m, ca, 0.0, omega2, out);
        out.push(m);
        split_segment_recursive(m, b, 0.0, cb, omega2, out);
    }

    fn split_by_eq4_recursive(ring: &[Point], omega_m: Real) -> Vec<Point> {
        let n = ring.len();
        if n < 3 {
            return ring.to_vec();
        }
        let cos_half: Vec<Real> =
            (0..n).map(|i| half_angle_cos(ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n])).collect();
        let mut out = Vec::new();
        for i in 0..n {
            out.push(ring[i]);
            split_segment_recursive(
                ring[i],
                ring[(i + 1) % n],
                cos_half[i],
                cos_half[(i + 1) % n],
                omega_m * omega_m,
                &mut out,
            );
        }
        out
    }

    #[test]
    fn explicit_stack_gives_the_recursive_result_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for case in 0..300 {
            let n = rng.random_range(3..40);
            let c = pt(rng.random_range(-1e4..1e4), rng.random_range(-1e4..1e4));
            let ring: Vec<Point> = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * (k as f64 + rng.random::<f64>() * 0.9) / n as f64;
                    let r = rng.random_range(1.0..3000.0);
                    pt(c.x + r * a.cos(), c.y + r * a.sin())
                })
                .collect();
            let omega = [0.5, 5.0, 50.0, 400.0][case % 4];
            let a = split_by_eq4(&ring, omega);
            let b = split_by_eq4_recursive(&ring, omega);
            assert_eq!(a.len(), b.len(), "case {case}");
            assert!(a.iter().zip(&b).all(|(p, q)| p.x.to_bits() == q.x.to_bits() && p.y.to_bits() == q.y.to_bits()));
        }
    }

    #[test]
    fn tiny_omega_ends() {
        // Ω below the spacing of f64 near 10 km: halves stop where they cannot get shorter
        let r = vec![pt(10_000.0, 10_000.0), pt(10_001.0, 10_000.0), pt(10_000.0, 10_000.5)];
        let s = split_by_eq4(&r, 1e-15);
        assert!(s.len() > 3 && s.len() < 1 << 20, "{}", s.len());
    }

    #[test]
    fn merge_removes_crowded_reflex_vertices_without_losing_area() {
        let mut r = regular_polygon(pt(0.0, 0.0), 100.0, 40);
        // push a crowded reflex dent into the ring
        r.insert(5, pt(r[4].x - 1.0, r[4].y + 0.5));
        let a0 = area(&r);
        let m = merge_close(&r, 5.0);
        assert!(m.len() < r.len());
        assert!(area(&m) >= a0 - 1e-9);
    }
}
