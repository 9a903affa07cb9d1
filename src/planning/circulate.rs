//! Baseline planner after Casbeer, Kingston, Beard & McLain (2006), "Cooperative forest fire
//! surveillance using a team of small unmanned air vehicles": the UAVs reach the perimeter and
//! circulate along it in pairs flying in opposite directions (UAV 0, 2, 4 … counter-clockwise,
//! 1, 3 … clockwise), at a fixed outward offset and a fixed altitude.
//!
//! Each step a UAV flies (Algorithm 2's velocity) toward a carrot: the point `lookahead_m` ahead
//! along the current (fused, simulated) perimeter from its nearest point, pushed `offset_m`
//! outward along that segment's normal. Casbeer et al. follow the sensed boundary; inside the
//! FOV the fused perimeter IS the sensed one, so this is the same behaviour.

use crate::math::{Point, Vector};

/// Settings of the circulation baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CirculateParams {
    /// Outward offset from the perimeter, m.
    pub offset_m: f64,
    /// Distance along the perimeter to the carrot, m.
    pub lookahead_m: f64,
}

impl Default for CirculateParams {
    fn default() -> Self {
        Self { offset_m: 100.0, lookahead_m: 250.0 }
    }
}

/// Direction of UAV `id`: counter-clockwise for even ids.
pub fn counter_clockwise(id: usize) -> bool {
    id.is_multiple_of(2)
}

/// The carrot for a UAV at ground position `p` on CCW ring `ring`.
pub fn carrot(ring: &[Point], p: Point, ccw: bool, params: &CirculateParams) -> Option<Point> {
    let n = ring.len();
    if n < 3 {
        return None;
    }
    let seg = |i: usize| (ring[i], ring[(i + 1) % n]);
    let mut cum = Vec::with_capacity(n + 1);
    cum.push(0.0);
    let mut best = (f64::INFINITY, 0usize, 0.0f64);
    for i in 0..n {
        let (a, b) = seg(i);
        let e = b - a;
        let l = e.norm();
        cum.push(cum[i] + l);
        let t = if l > 0.0 { ((p - a).dot(&e) / (l * l)).clamp(0.0, 1.0) } else { 0.0 };
        let d2 = (p - (a + e * t)).norm_squared();
        if d2 < best.0 {
            best = (d2, i, t * l);
        }
    }
    let total = cum[n];
    if !(total > 0.0) {
        return None;
    }
    let s = cum[best.1] + best.2;
    let target = (s + if ccw { params.lookahead_m } else { -params.lookahead_m }).rem_euclid(total);
    let i = cum.partition_point(|&c| c <= target).saturating_sub(1).min(n - 1);
    let (a, b) = seg(i);
    let e = b - a;
    let l = e.norm();
    if l == 0.0 {
        return Some(a);
    }
    let q = a + e * ((target - cum[i]) / l).clamp(0.0, 1.0);
    let outward = Vector::new(e.y / l, -e.x / l);
    Some(q + outward * params.offset_m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    #[test]
    fn carrot_runs_ahead_at_the_offset() {
        let sq = vec![pt(0.0, 0.0), pt(1000.0, 0.0), pt(1000.0, 1000.0), pt(0.0, 1000.0)];
        let p = CirculateParams { offset_m: 100.0, lookahead_m: 200.0 };
        // UAV just outside the bottom edge at x = 300: CCW goes east, CW goes west
        let c = carrot(&sq, pt(300.0, -100.0), true, &p).unwrap();
        assert!((c - pt(500.0, -100.0)).norm() < 1e-9, "{c:?}");
        let c = carrot(&sq, pt(300.0, -100.0), false, &p).unwrap();
        assert!((c - pt(100.0, -100.0)).norm() < 1e-9, "{c:?}");
        // around the corner
        let c = carrot(&sq, pt(900.0, -100.0), true, &p).unwrap();
        assert!((c - pt(1100.0, 100.0)).norm() < 1e-9, "{c:?}");
        assert!(counter_clockwise(0) && !counter_clockwise(1));
    }
}
