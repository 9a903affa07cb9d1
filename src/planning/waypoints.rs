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
//! The normal-line distances are those of the metric (`metrics::segment_distances`, BVH-indexed),
//! so the planner and the score agree on what "distance between perimeters" means.

use crate::geometry::SegmentIndex;
use crate::math::Point;
use crate::metrics::segment_distances;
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

pub use crate::geometry::nearest_point_on_ring;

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
    let index = SegmentIndex::from_ring(measured);
    segment_distances(simulated, &index)
        .into_iter()
        .map(|sd| (sd.midpoint, if sd.distance_m.is_finite() { sd.distance_m } else { 0.0 }))
        .map(|(m, d)| Waypoint {
            pos: Point3::new(m.x, m.y, altitude_m(d, scaling, tan_half_fov, z_min_m, z_max_m)),
            d_m: d,
        })
        .collect()
}

/// [`generate`] for several separate fires: each simulated fire's waypoints against every
/// measured fire, fire after fire, with the count of each fire's waypoints. One fire of each is
/// [`generate`].
pub fn generate_for_fires(
    simulated: &[Vec<Point>],
    measured: &[Vec<Point>],
    scaling: f64,
    tan_half_fov: f64,
    z_min_m: f64,
    z_max_m: f64,
) -> (Vec<Waypoint>, Vec<usize>) {
    if let ([sim], [mea]) = (simulated, measured) {
        let w = generate(sim, mea, scaling, tan_half_fov, z_min_m, z_max_m);
        let n = w.len();
        return (w, vec![n]);
    }
    let refs: Vec<&[Point]> = measured.iter().map(Vec::as_slice).collect();
    let index = SegmentIndex::from_rings(&refs);
    let mut out = Vec::new();
    let mut per_fire = Vec::with_capacity(simulated.len());
    for sim in simulated {
        if sim.len() < 3 {
            per_fire.push(0);
            continue;
        }
        let before = out.len();
        out.extend(segment_distances(sim, &index).into_iter().map(|sd| {
            let d = if sd.distance_m.is_finite() { sd.distance_m } else { 0.0 };
            Waypoint {
                pos: Point3::new(sd.midpoint.x, sd.midpoint.y, altitude_m(d, scaling, tan_half_fov, z_min_m, z_max_m)),
                d_m: d,
            }
        }));
        per_fire.push(out.len() - before);
    }
    (out, per_fire)
}

/// Waypoints at the midpoints of `simulated`'s segments with given distances (one per segment,
/// e.g. the ensemble's front-position spread there for the `uncertainty` planner), the altitude
/// from eq. (10) as for d^m.
pub fn from_distances(
    simulated: &[Point],
    distances_m: &[f64],
    scaling: f64,
    tan_half_fov: f64,
    z_min_m: f64,
    z_max_m: f64,
) -> Vec<Waypoint> {
    let n = simulated.len();
    if n < 3 || distances_m.len() != n {
        return Vec::new();
    }
    (0..n)
        .map(|i| {
            let m = Point::from((simulated[i].coords + simulated[(i + 1) % n].coords) * 0.5);
            let d = if distances_m[i].is_finite() { distances_m[i].max(0.0) } else { 0.0 };
            Waypoint { pos: Point3::new(m.x, m.y, altitude_m(d, scaling, tan_half_fov, z_min_m, z_max_m)), d_m: d }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    #[test]
    fn each_fire_s_waypoints_measure_against_every_seen_fire() {
        let (a, b) = (pt(0.0, 0.0), pt(5000.0, 0.0));
        let sim = vec![regular_polygon(a, 100.0, 50), regular_polygon(b, 200.0, 80)];
        let seen = vec![regular_polygon(a, 130.0, 400), regular_polygon(b, 210.0, 400)];
        let (w, per_fire) = generate_for_fires(&sim, &seen, 2.0, 0.5, 0.0, 1e9);
        assert_eq!(per_fire, vec![50, 80]);
        assert!(w[..50].iter().all(|x| (x.d_m - 30.0).abs() < 0.5), "first fire against its own seen ring");
        assert!(w[50..].iter().all(|x| (x.d_m - 10.0).abs() < 0.5), "second fire against its own");
        // one fire each: generate
        let (one, n) = generate_for_fires(&sim[..1], &seen[..1], 2.0, 0.5, 0.0, 1e9);
        assert_eq!((one, n), (generate(&sim[0], &seen[0], 2.0, 0.5, 0.0, 1e9), vec![50]));
    }

    #[test]
    fn concentric_circles_give_the_radius_gap() {
        let inner = regular_polygon(pt(1000.0, 1000.0), 100.0, 200);
        let outer = regular_polygon(pt(1000.0, 1000.0), 130.0, 400);
        let w = generate(&inner, &outer, 2.0, 0.5, 0.0, 1e9);
        assert_eq!(w.len(), 200);
        for x in &w {
            assert!((x.d_m - 30.0).abs() < 0.2 && (x.pos.z - 8.0 * x.d_m).abs() < 1e-9, "{x:?}");
        }
    }

    #[test]
    fn given_distances_set_the_altitudes() {
        let sim = vec![pt(0.0, 0.0), pt(100.0, 0.0), pt(100.0, 100.0), pt(0.0, 100.0)];
        let w = from_distances(&sim, &[10.0, 0.0, f64::NAN, 200.0], 2.0, 0.5, 50.0, 1000.0);
        assert_eq!(w.iter().map(|x| x.pos.z).collect::<Vec<_>>(), vec![80.0, 50.0, 50.0, 1000.0]);
        assert_eq!((w[3].pos.x, w[3].pos.y, w[3].d_m), (0.0, 50.0, 200.0));
        assert!(from_distances(&sim, &[1.0], 2.0, 0.5, 50.0, 1000.0).is_empty());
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
