//! UAVs of the paper's Section III: dynamics (eq. 5), the downward camera and its square field of
//! view (eq. 6), deployment from the depot, and what a UAV senses inside its FOV.
//!
//! - Position p = (x, y, z) in metres, z above ground; `p(t+Δt) = p(t) + v(t)·Δt` (eq. 5, Δt in s,
//!   v in m/s).
//! - FOV: a square of side l = 2 z tan(φ/2) centred under the UAV, φ = 2 atan(S / 2F) (eq. 6);
//!   with Table I's S = F = 24 mm, tan(φ/2) = 0.5 and l = z.
//! - Sensing (MODEL.md): inside its FOV a UAV measures the true perimeter (the arcs of q(t) in the
//!   square, with their crossing points on its edges, and the burned part of the square), R over
//!   the ground it sees, and U, θ at its own position. Noise is a parameter, zero by default, drawn
//!   from the run's seeded RNG: Gaussian on perimeter vertices (m), relative Gaussian on R, Gaussian
//!   on U (m/s) and θ (degrees).
//! - Deployment (paper text, Section V): UAV j (0-based) leaves the depot at
//!   `first_deploy_min + j · deploy_interval_min` (2, 3, 4 … min). Table I's "t_j = j min" disagrees
//!   with the text; we follow the text. Before that it sits on the ground at the depot and senses
//!   nothing.

use crate::geometry::Aabb;
use crate::math::{pt, Point};
use crate::scenario::UavCfg;
use nalgebra::{Point3, Vector3};
use rand::Rng;
use rand_distr::{Distribution, Normal};

/// The downward camera: tan(φ/2) = S / (2F).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// tan(φ/2), dimensionless.
    pub tan_half_fov: f64,
}

impl Camera {
    /// From sensor size S and focal length F (both mm): φ = 2 atan(S / 2F).
    ///
    /// ```
    /// use firefront::uav::Camera;
    /// let c = Camera::from_mm(24.0, 24.0);
    /// assert!((c.tan_half_fov - 0.5).abs() < 1e-12);
    /// assert!((c.fov_side_m(100.0) - 100.0).abs() < 1e-9);
    /// ```
    pub fn from_mm(sensor_size_mm: f64, focal_length_mm: f64) -> Self {
        let phi = 2.0 * (sensor_size_mm / (2.0 * focal_length_mm)).atan();
        Self { tan_half_fov: (phi / 2.0).tan() }
    }

    /// Angular field of view φ, rad.
    pub fn fov_rad(&self) -> f64 {
        2.0 * self.tan_half_fov.atan()
    }

    /// Eq. (6): side of the square FOV at altitude `z_m`, m (0 on or below the ground).
    pub fn fov_side_m(&self, z_m: f64) -> f64 {
        2.0 * z_m.max(0.0) * self.tan_half_fov
    }
}

/// A square field of view on the ground, axis-aligned, centred under the UAV.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fov {
    pub center: Point,
    pub half_side_m: f64,
}

impl Fov {
    pub fn new(center: Point, side_m: f64) -> Self {
        Self { center, half_side_m: 0.5 * side_m.max(0.0) }
    }
    pub fn side_m(&self) -> f64 {
        2.0 * self.half_side_m
    }
    pub fn min(&self) -> Point {
        pt(self.center.x - self.half_side_m, self.center.y - self.half_side_m)
    }
    pub fn max(&self) -> Point {
        pt(self.center.x + self.half_side_m, self.center.y + self.half_side_m)
    }
    /// Closed square test.
    #[inline]
    pub fn contains(&self, p: Point) -> bool {
        (p.x - self.center.x).abs() <= self.half_side_m && (p.y - self.center.y).abs() <= self.half_side_m
    }
    /// The square as a CCW ring.
    pub fn ring(&self) -> Vec<Point> {
        let (lo, hi) = (self.min(), self.max());
        vec![lo, pt(hi.x, lo.y), hi, pt(lo.x, hi.y)]
    }
    /// The square as a box.
    pub fn aabb(&self) -> Aabb {
        Aabb::new(self.min(), self.max())
    }
    /// True when the square has positive area.
    pub fn is_empty(&self) -> bool {
        !(self.half_side_m > 0.0)
    }
}

/// The arcs of a closed ring inside the FOV, in ring order, each starting and ending on the
/// square's edges (the crossing points) unless the whole ring is inside (then one closed arc,
/// first vertex repeated at the end).
pub fn perimeter_arcs(ring: &[Point], fov: &Fov) -> Vec<Vec<Point>> {
    let n = ring.len();
    if n < 2 || fov.is_empty() {
        return Vec::new();
    }
    let box_ = fov.aabb();
    let mut arcs: Vec<Vec<Point>> = Vec::new();
    let mut cur: Vec<Point> = Vec::new();
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        match box_.clip_segment(a, b) {
            Some((t0, t1)) => {
                let p0 = a + (b - a) * t0;
                let p1 = a + (b - a) * t1;
                if cur.is_empty() || t0 > 0.0 {
                    if !cur.is_empty() {
                        arcs.push(std::mem::take(&mut cur));
                    }
                    cur.push(p0);
                }
                cur.push(p1);
                if t1 < 1.0 {
                    arcs.push(std::mem::take(&mut cur));
                }
            }
            None => {
                if !cur.is_empty() {
                    arcs.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        // the last arc runs through vertex 0: join it with the first arc if that starts at vertex 0
        if let Some(first) = arcs.first() {
            if fov.contains(ring[0]) && first[0] == ring[0] {
                let first = arcs.remove(0);
                cur.extend(first.into_iter().skip(1));
            }
        }
        arcs.push(cur);
    }
    arcs.retain(|a| a.len() >= 2);
    arcs
}

/// Measurement noise of the sensors (all zero by default).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorNoise {
    /// σ of measured perimeter vertices, m.
    pub position_m: f64,
    /// σ of R relative to R.
    pub ros_rel: f64,
    /// σ of U, m/s.
    pub wind_speed_m_per_s: f64,
    /// σ of θ, rad.
    pub wind_dir_rad: f64,
}

impl SensorNoise {
    pub fn from_cfg(c: &UavCfg) -> Self {
        Self {
            position_m: c.noise_position_m,
            ros_rel: c.noise_ros_rel,
            wind_speed_m_per_s: c.noise_wind_speed_m_per_s,
            wind_dir_rad: c.noise_wind_dir_deg.to_radians(),
        }
    }
}

/// Zero-mean Gaussian draw with σ ≥ 0 (0 without touching the RNG when σ = 0).
pub fn gauss<R: Rng>(rng: &mut R, sigma: f64) -> f64 {
    if sigma > 0.0 && sigma.is_finite() {
        Normal::new(0.0, sigma).map(|n| n.sample(rng)).unwrap_or(0.0)
    } else {
        0.0
    }
}

/// One UAV.
#[derive(Debug, Clone, PartialEq)]
pub struct Uav {
    pub id: usize,
    /// Position (x, y, z), m.
    pub pos: Point3<f64>,
    /// When it leaves the depot, min.
    pub deploy_t_min: f64,
}

impl Uav {
    /// UAV `id` (0-based) on the ground at the depot.
    pub fn at_depot(id: usize, c: &UavCfg) -> Self {
        Self {
            id,
            pos: Point3::new(c.depot_x_m, c.depot_y_m, 0.0),
            deploy_t_min: c.first_deploy_min + id as f64 * c.deploy_interval_min,
        }
    }

    /// Has it left the depot by `t_min`?
    pub fn deployed(&self, t_min: f64) -> bool {
        t_min + 1e-9 >= self.deploy_t_min
    }

    /// Eq. (5): p ← p + v·Δt (altitude kept ≥ 0).
    pub fn advance(&mut self, v_m_per_s: Vector3<f64>, dt_s: f64) {
        self.pos += v_m_per_s * dt_s;
        self.pos.z = self.pos.z.max(0.0);
    }

    /// Ground position.
    pub fn xy(&self) -> Point {
        pt(self.pos.x, self.pos.y)
    }

    /// Its FOV now.
    pub fn fov(&self, cam: &Camera) -> Fov {
        Fov::new(self.xy(), cam.fov_side_m(self.pos.z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;

    #[test]
    fn fov_side_of_table_one_camera() {
        let c = Camera::from_mm(24.0, 24.0);
        // φ = 2 atan(0.5) ≈ 53.13°; l = 2 z · 0.5 = z
        assert!((c.fov_rad().to_degrees() - 53.130_102).abs() < 1e-5);
        assert!((c.fov_side_m(300.0) - 300.0).abs() < 1e-9);
        assert_eq!(c.fov_side_m(-5.0), 0.0);
        let wide = Camera::from_mm(36.0, 18.0); // tan(φ/2) = 1
        assert!((wide.fov_side_m(100.0) - 200.0).abs() < 1e-9);
    }

    #[test]
    fn dynamics_is_eq5() {
        let c = UavCfg::default();
        let mut u = Uav::at_depot(2, &c);
        assert_eq!(u.deploy_t_min, 4.0);
        assert!(!u.deployed(3.9) && u.deployed(4.0));
        u.advance(Vector3::new(3.0, -4.0, 1.0), 5.0);
        assert_eq!(u.pos, Point3::new(11_515.0, 11_480.0, 5.0));
    }

    #[test]
    fn arcs_of_a_square_over_a_circle_edge() {
        // circle of radius 100 at the origin; FOV of side 40 centred on (100, 0), which holds
        // vertex 0: one arc, entering through the bottom edge and leaving through the top.
        let ring = regular_polygon(pt(0.0, 0.0), 100.0, 360);
        let fov = Fov::new(pt(100.0, 0.0), 40.0);
        let arcs = perimeter_arcs(&ring, &fov);
        assert_eq!(arcs.len(), 1, "{arcs:?}");
        let a = &arcs[0];
        assert!((a[0].y + 20.0).abs() < 1e-9, "starts on the bottom edge: {:?}", a[0]);
        assert!((a[a.len() - 1].y - 20.0).abs() < 1e-9, "ends on the top edge");
        assert!(a.iter().all(|p| fov.contains(*p)));
        // a ring entirely inside: one closed arc
        let small = regular_polygon(pt(100.0, 0.0), 5.0, 8);
        let arcs = perimeter_arcs(&small, &fov);
        assert_eq!(arcs.len(), 1);
        assert_eq!(arcs[0].len(), 9);
        // disjoint
        assert!(perimeter_arcs(&ring, &Fov::new(pt(500.0, 0.0), 40.0)).is_empty());
    }
}
