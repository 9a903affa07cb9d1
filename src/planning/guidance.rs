//! Guidance and control (paper IV-D, Algorithm 2): constant speed V_ref toward the current
//! waypoint in 3-D polar coordinates, switching to the next waypoint within ε = V_ref·Δt.
//!
//! Lines 10–11 use atan2 (the printed tan⁻¹ loses the quadrant): φ = atan2(d_y, d_x) on the
//! xy plane from +x, ϑ = atan2(√(d_x² + d_y²), d_z) from +z; v = V_ref (cos φ sin ϑ,
//! sin φ sin ϑ, cos ϑ). A UAV exactly on its waypoint gets v = 0 (atan2(0, 0) would send it
//! straight up). The trajectory is done when the UAV is within ε of its last waypoint (line 5).

use nalgebra::{Point3, Vector3};

/// Alg. 2 lines 9–14: the velocity toward `w` at speed `v_ref_m_per_s`.
///
/// ```
/// use firefront::planning::guidance::velocity_toward;
/// use nalgebra::Point3;
/// let v = velocity_toward(&Point3::new(0.0, 0.0, 100.0), &Point3::new(-30.0, 40.0, 100.0), 15.0);
/// assert!((v.x + 9.0).abs() < 1e-12 && (v.y - 12.0).abs() < 1e-12 && v.z.abs() < 1e-12);
/// ```
pub fn velocity_toward(p: &Point3<f64>, w: &Point3<f64>, v_ref_m_per_s: f64) -> Vector3<f64> {
    let d = w - p;
    let horiz = (d.x * d.x + d.y * d.y).sqrt();
    if horiz == 0.0 && d.z == 0.0 {
        return Vector3::zeros();
    }
    let phi = d.y.atan2(d.x);
    let theta = horiz.atan2(d.z);
    Vector3::new(
        v_ref_m_per_s * phi.cos() * theta.sin(),
        v_ref_m_per_s * phi.sin() * theta.sin(),
        v_ref_m_per_s * theta.cos(),
    )
}

/// A UAV following a trajectory T_j = [w_1 … w_Nw].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Follower {
    pub waypoints: Vec<Point3<f64>>,
    /// Index of the waypoint being flown to.
    pub current: usize,
}

impl Follower {
    pub fn new(waypoints: Vec<Point3<f64>>) -> Self {
        Self { waypoints, current: 0 }
    }

    /// Line 5: within ε of the last waypoint (an empty trajectory is always done).
    pub fn done(&self, p: &Point3<f64>, eps_m: f64) -> bool {
        self.waypoints.last().is_none_or(|w| (p - w).norm() <= eps_m)
    }

    /// One pass of lines 6–14: advance the waypoint index if within ε, then the velocity
    /// (zero when done or empty).
    pub fn command(&mut self, p: &Point3<f64>, v_ref_m_per_s: f64, eps_m: f64) -> Vector3<f64> {
        if self.done(p, eps_m) {
            return Vector3::zeros();
        }
        if (p - self.waypoints[self.current]).norm() <= eps_m && self.current + 1 < self.waypoints.len() {
            self.current += 1;
        }
        velocity_toward(p, &self.waypoints[self.current], v_ref_m_per_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan2_keeps_the_quadrant_and_speed() {
        for (dx, dy, dz) in [(1.0, 1.0, 0.0), (-1.0, 2.0, 3.0), (-2.0, -1.0, -5.0), (0.0, 0.0, -3.0)] {
            let p = Point3::new(10.0, 20.0, 30.0);
            let w = p + Vector3::new(dx, dy, dz);
            let v = velocity_toward(&p, &w, 15.0);
            assert!((v.norm() - 15.0).abs() < 1e-9);
            let u = Vector3::new(dx, dy, dz).normalize();
            assert!((v / 15.0 - u).norm() < 1e-12, "{v:?} vs {u:?}");
        }
        assert_eq!(velocity_toward(&Point3::origin(), &Point3::origin(), 15.0), Vector3::zeros());
    }

    #[test]
    fn follower_reaches_all_its_waypoints() {
        let dt = 5.0;
        let v = 15.0;
        let eps = v * dt;
        let wps =
            vec![Point3::new(500.0, 0.0, 100.0), Point3::new(500.0, 800.0, 300.0), Point3::new(-200.0, 800.0, 50.0)];
        let mut f = Follower::new(wps.clone());
        let mut p = Point3::new(0.0, 0.0, 0.0);
        let mut visited = vec![f64::INFINITY; wps.len()];
        for _ in 0..1000 {
            if f.done(&p, eps) {
                break;
            }
            let vel = f.command(&p, v, eps);
            assert!((vel.norm() - v).abs() < 1e-9);
            p += vel * dt;
            for (k, w) in wps.iter().enumerate() {
                visited[k] = visited[k].min((p - w).norm());
            }
        }
        assert!(f.done(&p, eps));
        assert!(visited.iter().all(|&d| d <= eps), "{visited:?}");
        assert_eq!(f.command(&p, v, eps), Vector3::zeros());
    }
}
