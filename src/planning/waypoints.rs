//! Waypoint generation of Algorithm 1 (paper IV-C-1): waypoints at the midpoints κ̂^m of the
//! simulated perimeter's segments, each with d^m, its distance to the measured perimeter along the
//! segment's normal line (as in the metric, Fig. 3; nearest point when the normal line misses),
//! and an altitude from eq. (10).
//!
//! Altitude: we use eq. (10) as printed, z = 2 s d^m / tan(φ/2), clamped to
//! [`altitude_min_m`, `altitude_max_m`] (`[uavs]`, defaults 50 m and 1000 m: d^m = 0 would put
//! the UAV on the ground, and a large d^m would send it out of sight). With eq. (6) this gives a
//! FOV of side 4 s d^m, i.e. the measured perimeter at d^m lies 2 s d^m inside the square's edge
//! (eq. (6) solved for a FOV of side 2 s d would give half that altitude, s d / tan(φ/2)).
//!
//! The normal-line distances use a uniform grid of the measured ring's segments and a grid walk
//! (Amanatides–Woo) along the line in both directions, so a query costs about the cells crossed.

use crate::math::{pt, Point, Vector};
use nalgebra::Point3;

/// A waypoint w_i = [κ̂_i^m, z_i] and its d_i^m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    pub pos: Point3<f64>,
    /// Distance from the simulated to the measured perimeter at this waypoint, m.
    pub d_m: f64,
}

/// Eq. (10), clamped: z = 2 s d / tan(φ/2) in [z_min, z_max].
///
/// ```
/// use firefront::planning::waypoints::altitude_m;
/// // Table I: s = 2, tan(φ/2) = 0.5 → z = 8 d
/// assert_eq!(altitude_m(30.0, 2.0, 0.5, 50.0, 1000.0), 240.0);
/// assert_eq!(altitude_m(0.0, 2.0, 0.5, 50.0, 1000.0), 50.0);
/// assert_eq!(altitude_m(500.0, 2.0, 0.5, 50.0, 1000.0), 1000.0);
/// ```
pub fn altitude_m(d_m: f64, scaling: f64, tan_half_fov: f64, z_min_m: f64, z_max_m: f64) -> f64 {
    let z = 2.0 * scaling * d_m.max(0.0) / tan_half_fov;
    if z.is_finite() {
        z.clamp(z_min_m, z_max_m.max(z_min_m))
    } else {
        z_max_m.max(z_min_m)
    }
}

/// Segments of a closed ring binned on a uniform grid.
#[derive(Debug, Clone)]
pub struct SegmentGrid {
    ring: Vec<Point>,
    lo: Point,
    cell_m: f64,
    nx: usize,
    ny: usize,
    /// CSR layout: segments of cell k are `items[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl SegmentGrid {
    /// Bin the segments of `ring` (closed) on a grid of about √N × √N cells.
    pub fn new(ring: &[Point]) -> Self {
        let n = ring.len();
        let (lo, hi) = crate::geometry::bbox(ring);
        let ext = (hi.x - lo.x).max(hi.y - lo.y).max(1e-6);
        let side = ((n as f64).sqrt().ceil() as usize).clamp(1, 256);
        let cell_m = ext / side as f64 * (1.0 + 1e-9);
        let nx = (((hi.x - lo.x) / cell_m).floor() as usize + 1).min(side);
        let ny = (((hi.y - lo.y) / cell_m).floor() as usize + 1).min(side);
        let mut g = Self { ring: ring.to_vec(), lo, cell_m, nx, ny, start: vec![0; nx * ny + 1], items: Vec::new() };
        if n < 2 {
            return g;
        }
        let cells_of = |g: &Self, i: usize| {
            let a = ring[i];
            let b = ring[(i + 1) % n];
            let (x0, y0) = g.cell_xy(pt(a.x.min(b.x), a.y.min(b.y)));
            let (x1, y1) = g.cell_xy(pt(a.x.max(b.x), a.y.max(b.y)));
            (x0, y0, x1, y1)
        };
        let mut count = vec![0u32; nx * ny];
        for i in 0..n {
            let (x0, y0, x1, y1) = cells_of(&g, i);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    count[y * nx + x] += 1;
                }
            }
        }
        let mut acc = 0u32;
        for k in 0..nx * ny {
            g.start[k] = acc;
            acc += count[k];
        }
        g.start[nx * ny] = acc;
        g.items = vec![0; acc as usize];
        let mut fill = g.start.clone();
        for i in 0..n {
            let (x0, y0, x1, y1) = cells_of(&g, i);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let k = y * nx + x;
                    g.items[fill[k] as usize] = i as u32;
                    fill[k] += 1;
                }
            }
        }
        g
    }

    #[inline]
    fn cell_xy(&self, p: Point) -> (usize, usize) {
        let fx = ((p.x - self.lo.x) / self.cell_m).floor().max(0.0) as usize;
        let fy = ((p.y - self.lo.y) / self.cell_m).floor().max(0.0) as usize;
        (fx.min(self.nx - 1), fy.min(self.ny - 1))
    }

    fn segment(&self, i: usize) -> (Point, Point) {
        let n = self.ring.len();
        (self.ring[i], self.ring[(i + 1) % n])
    }

    /// Smallest t ≥ 0 where the ray o + t·dir (dir unit) meets a segment of the ring.
    pub fn ray_hit(&self, o: Point, dir: Vector) -> Option<f64> {
        if self.ring.len() < 2 {
            return None;
        }
        // clip the ray to the grid's box
        let hi = pt(self.lo.x + self.nx as f64 * self.cell_m, self.lo.y + self.ny as f64 * self.cell_m);
        let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
        for (o_, d_, l_, h_) in [(o.x, dir.x, self.lo.x, hi.x), (o.y, dir.y, self.lo.y, hi.y)] {
            if d_.abs() < 1e-300 {
                if o_ < l_ || o_ > h_ {
                    return None;
                }
            } else {
                let (a, b) = ((l_ - o_) / d_, (h_ - o_) / d_);
                t0 = t0.max(a.min(b));
                t1 = t1.min(a.max(b));
            }
        }
        if t0 > t1 {
            return None;
        }
        let entry = o + dir * t0;
        let (mut cx, mut cy) = self.cell_xy(entry);
        let step_x: isize = if dir.x > 0.0 { 1 } else { -1 };
        let step_y: isize = if dir.y > 0.0 { 1 } else { -1 };
        let next_boundary = |c: usize, lo: f64, d: f64| lo + (c as f64 + if d > 0.0 { 1.0 } else { 0.0 }) * self.cell_m;
        let mut t_max_x =
            if dir.x.abs() < 1e-300 { f64::INFINITY } else { (next_boundary(cx, self.lo.x, dir.x) - o.x) / dir.x };
        let mut t_max_y =
            if dir.y.abs() < 1e-300 { f64::INFINITY } else { (next_boundary(cy, self.lo.y, dir.y) - o.y) / dir.y };
        let t_delta_x = if dir.x.abs() < 1e-300 { f64::INFINITY } else { self.cell_m / dir.x.abs() };
        let t_delta_y = if dir.y.abs() < 1e-300 { f64::INFINITY } else { self.cell_m / dir.y.abs() };
        let mut best = f64::INFINITY;
        loop {
            let k = cy * self.nx + cx;
            for &s in &self.items[self.start[k] as usize..self.start[k + 1] as usize] {
                let (a, b) = self.segment(s as usize);
                if let Some(t) = ray_segment(o, dir, a, b) {
                    if t < best {
                        best = t;
                    }
                }
            }
            let t_exit = t_max_x.min(t_max_y);
            if best <= t_exit || t_exit > t1 {
                break;
            }
            if t_max_x < t_max_y {
                let nx = cx as isize + step_x;
                if nx < 0 || nx >= self.nx as isize {
                    break;
                }
                cx = nx as usize;
                t_max_x += t_delta_x;
            } else {
                let ny = cy as isize + step_y;
                if ny < 0 || ny >= self.ny as isize {
                    break;
                }
                cy = ny as usize;
                t_max_y += t_delta_y;
            }
        }
        best.is_finite().then_some(best)
    }

    /// Closest point of the ring to `p` (brute force; used for fallbacks and transit targets).
    pub fn nearest_point(&self, p: Point) -> Option<Point> {
        nearest_point_on_ring(&self.ring, p)
    }
}

/// t ≥ 0 where ray o + t·dir meets segment [a, b], if it does.
#[inline]
fn ray_segment(o: Point, dir: Vector, a: Point, b: Point) -> Option<f64> {
    let e = b - a;
    let den = dir.x * e.y - dir.y * e.x;
    if den.abs() < 1e-12 * e.norm().max(1e-12) {
        return None;
    }
    let w = a - o;
    let t = (w.x * e.y - w.y * e.x) / den;
    let u = (w.x * dir.y - w.y * dir.x) / den;
    (t >= 0.0 && (-1e-12..=1.0 + 1e-12).contains(&u)).then_some(t)
}

/// Closest point of a closed ring to `p`.
pub fn nearest_point_on_ring(ring: &[Point], p: Point) -> Option<Point> {
    let n = ring.len();
    let mut best: Option<(f64, Point)> = None;
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        let ab = b - a;
        let l2 = ab.norm_squared();
        let t = if l2 > 0.0 { ((p - a).dot(&ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
        let q = a + ab * t;
        let d2 = (p - q).norm_squared();
        if best.is_none_or(|(bd, _)| d2 < bd) {
            best = Some((d2, q));
        }
    }
    best.map(|b| b.1)
}

/// d_i for every segment of `estimate` against `measured`: distance from the segment midpoint to
/// the nearest crossing of its normal line with `measured`, or to the nearest point of
/// `measured` when the line misses. Returns (midpoints, distances).
pub fn normal_distances(estimate: &[Point], measured: &[Point]) -> (Vec<Point>, Vec<f64>) {
    let n = estimate.len();
    let grid = SegmentGrid::new(measured);
    let mut mids = Vec::with_capacity(n);
    let mut d = Vec::with_capacity(n);
    for i in 0..n {
        let a = estimate[i];
        let b = estimate[(i + 1) % n];
        let m = Point::from((a.coords + b.coords) * 0.5);
        mids.push(m);
        let e = b - a;
        let len = e.norm();
        let hit = if len > 0.0 && measured.len() >= 2 {
            let nrm = Vector::new(e.y / len, -e.x / len);
            match (grid.ray_hit(m, nrm), grid.ray_hit(m, -nrm)) {
                (Some(x), Some(y)) => Some(x.min(y)),
                (x, y) => x.or(y),
            }
        } else {
            None
        };
        d.push(match hit {
            Some(t) => t,
            None => grid.nearest_point(m).map(|q| (q - m).norm()).unwrap_or(0.0),
        });
    }
    (mids, d)
}

/// Algorithm 1's waypointsGeneration: one waypoint per segment of the simulated perimeter.
pub fn generate(
    simulated: &[Point],
    measured: &[Point],
    scaling: f64,
    tan_half_fov: f64,
    z_min_m: f64,
    z_max_m: f64,
) -> Vec<Waypoint> {
    if simulated.len() < 3 {
        return Vec::new();
    }
    let (mids, d) = normal_distances(simulated, measured);
    mids.into_iter()
        .zip(d)
        .map(|(m, d)| Waypoint {
            pos: Point3::new(m.x, m.y, altitude_m(d, scaling, tan_half_fov, z_min_m, z_max_m)),
            d_m: d,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;

    #[test]
    fn concentric_circles_give_the_radius_gap() {
        let inner = regular_polygon(pt(1000.0, 1000.0), 100.0, 200);
        let outer = regular_polygon(pt(1000.0, 1000.0), 130.0, 400);
        let (_, d) = normal_distances(&inner, &outer);
        for x in &d {
            assert!((x - 30.0).abs() < 0.2, "{x}");
        }
        let (_, d) = normal_distances(&outer, &inner);
        assert!(d.iter().all(|x| (x - 30.0).abs() < 0.2));
    }

    #[test]
    fn grid_walk_matches_brute_force() {
        let ring: Vec<Point> = (0..300)
            .map(|i| {
                let a = i as f64 / 300.0 * std::f64::consts::TAU;
                let r = 500.0 + 120.0 * (5.0 * a).sin();
                pt(2000.0 + r * a.cos(), 3000.0 + r * a.sin())
            })
            .collect();
        let g = SegmentGrid::new(&ring);
        for k in 0..200 {
            let a = k as f64 * 0.37;
            let o = pt(2000.0 + 300.0 * (k as f64 * 0.11).cos(), 3000.0 + 200.0 * (k as f64 * 0.07).sin());
            let dir = Vector::new(a.cos(), a.sin());
            let brute = (0..ring.len())
                .filter_map(|i| ray_segment(o, dir, ring[i], ring[(i + 1) % ring.len()]))
                .fold(f64::INFINITY, f64::min);
            let fast = g.ray_hit(o, dir).unwrap_or(f64::INFINITY);
            assert!((brute - fast).abs() < 1e-9, "{k}: {brute} vs {fast}");
        }
        // from outside the box
        let far = g.ray_hit(pt(-5000.0, 3000.0), Vector::new(1.0, 0.0)).unwrap();
        assert!((far - 6500.0).abs() < 1e-6, "{far}");
        assert!(g.ray_hit(pt(-5000.0, 3000.0), Vector::new(-1.0, 0.0)).is_none());
    }

    #[test]
    fn waypoints_sit_on_midpoints_with_eq10_altitude() {
        let sim = vec![pt(0.0, 0.0), pt(100.0, 0.0), pt(100.0, 100.0), pt(0.0, 100.0)];
        let meas = vec![pt(-10.0, -10.0), pt(110.0, -10.0), pt(110.0, 110.0), pt(-10.0, 110.0)];
        let w = generate(&sim, &meas, 2.0, 0.5, 50.0, 1000.0);
        assert_eq!(w.len(), 4);
        assert_eq!((w[0].pos.x, w[0].pos.y), (50.0, 0.0));
        assert!((w[0].d_m - 10.0).abs() < 1e-9);
        assert!((w[0].pos.z - 80.0).abs() < 1e-9);
    }
}
