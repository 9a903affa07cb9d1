//! A fire front (one CCW ring and its time) and the full step of the paper's eq. (1):
//! Huygens move (eq. 2–3) → domain edge → merge crowded vertices → loop clipping → eq. (4).

use crate::field::FireInputs;
use crate::fire::ellipse::{EllipseParams, DEFAULT_LB_MAX};
use crate::fire::richards::spread_rate;
use crate::geometry::clip::{clip_loops_grown, is_star_ccw};
use crate::geometry::rediscretise::{merge_close, split_by_eq4};
use crate::geometry::{signed_area, RediscretiseParams};
use crate::math::{Point, Real, Vector};
use std::borrow::Cow;

/// Parameters of one step of the fire model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepParams {
    /// Time step Δt, s (paper: 5 s).
    pub dt_s: Real,
    /// Cap on the length-to-breadth ratio (FARSITE: 8).
    pub lb_max: Real,
    /// Ω and the merge fraction.
    pub rediscretise: RediscretiseParams,
    /// Side of the square domain [0, G]², m. Its edge is non-burnable: vertices stop there.
    pub domain_m: Real,
}

impl Default for StepParams {
    fn default() -> Self {
        Self { dt_s: 5.0, lb_max: DEFAULT_LB_MAX, rediscretise: RediscretiseParams::default(), domain_m: 25_000.0 }
    }
}

/// A perimeter at a snapshot time with its role (`true`, `sws`, `swh`, `mwu`, …).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub t_min: f64,
    pub role: String,
    pub ring: Vec<Point>,
    /// Which of the role's separate fires this ring is (0 but in a loop of several fires).
    pub fire: usize,
}

/// A fire perimeter at a time.
#[derive(Debug, Clone, PartialEq)]
pub struct Front {
    /// Counter-clockwise ring, first vertex not repeated, m.
    pub ring: Vec<Point>,
    /// Time since ignition, min.
    pub t_min: Real,
}

/// Huygens displacement Δt·Q_i (m) of every vertex, fields sampled at q_i(t).
pub fn huygens_displacements(ring: &[Point], inputs: &FireInputs, t_min: Real, p: &StepParams) -> Vec<Vector> {
    let n = ring.len();
    let dt_min = p.dt_s / 60.0;
    (0..n)
        .map(|i| {
            let q = ring[i];
            let prev = ring[(i + n - 1) % n];
            let next = ring[(i + 1) % n];
            let s = inputs.sample(q.x, q.y, t_min);
            let e = EllipseParams::new(s.ros_m_per_min, s.wind_speed_m_per_s, p.lb_max);
            spread_rate(next.x - prev.x, next.y - prev.y, &e, s.wind_toward_rad) * dt_min
        })
        .collect()
}

/// The topology part of a step, applied to the moved ring: domain edge, merge, loop clipping
/// against the previous front (see [`crate::geometry::clip::clip_loops_grown`]: burned ground
/// stays burned, so the area never shrinks even when the front pinches into pieces), eq. (4).
/// Every engine uses it: [`Front::step`] (`spread`, `monitor`) and the ensemble. Returns `None`
/// only if nothing with positive area is left.
pub fn finish_step_grown(previous: &[Point], moved: Vec<Point>, p: &StepParams) -> Option<Vec<Point>> {
    finish_step(previous.len(), || signed_area(previous), || Cow::Borrowed(previous), moved, p)
}

/// [`finish_step_grown`] with the front before the step given by its vertex count, its signed
/// area and the ring itself, the last two computed only when needed (the ensemble keeps its rings
/// in f32 and builds the f64 ring only when the shortcut does not apply). Shortcut: a merged ring
/// that is star-shaped and CCW ([`is_star_ccw`]) and did not lose area is what loop clipping
/// would return unchanged, so the sweep and the overlay run only for the rest (a test checks the
/// result is the same).
pub fn finish_step<'a>(
    previous_len: usize,
    previous_signed_area_m2: impl FnOnce() -> Real,
    previous: impl FnOnce() -> Cow<'a, [Point]>,
    mut moved: Vec<Point>,
    p: &StepParams,
) -> Option<Vec<Point>> {
    let g = p.domain_m;
    // a vertex the step could not place (NaN: an ensemble member whose factors overflowed) is
    // dropped rather than handed to the overlay, which cannot take it; the domain's edge holds
    // the infinite ones
    moved.retain(|q| !(q.x.is_nan() || q.y.is_nan()));
    for q in &mut moved {
        q.x = q.x.clamp(0.0, g);
        q.y = q.y.clamp(0.0, g);
    }
    let merged = merge_close(&moved, p.rediscretise.merge_fraction * p.rediscretise.omega_m);
    let keep = is_star_ccw(&merged) && (previous_len < 3 || signed_area(&merged) >= previous_signed_area_m2());
    let clipped = if keep { merged } else { clip_loops_grown(&merged, &previous())? };
    Some(split_by_eq4(&clipped, p.rediscretise.omega_m))
}

impl Front {
    /// A front from an ignition ring (made CCW).
    pub fn new(mut ring: Vec<Point>, t_min: Real) -> Self {
        crate::geometry::make_ccw(&mut ring);
        Self { ring, t_min }
    }

    /// Advance by one time step with the given inputs.
    pub fn step(&mut self, inputs: &FireInputs, p: &StepParams) {
        let d = huygens_displacements(&self.ring, inputs, self.t_min, p);
        let moved: Vec<Point> = self.ring.iter().zip(&d).map(|(q, d)| q + d).collect();
        if let Some(r) = finish_step_grown(&self.ring, moved, p) {
            self.ring = r;
        }
        self.t_min += p.dt_s / 60.0;
    }

    /// Burned area, m².
    pub fn area_m2(&self) -> Real {
        crate::geometry::area(&self.ring)
    }

    /// Perimeter length, m.
    pub fn perimeter_m(&self) -> Real {
        crate::geometry::perimeter_length(&self.ring)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::rng::CounterRng;
    use crate::geometry::is_simple;
    use crate::math::pt;

    /// The step's topology with loop clipping always run.
    fn without_shortcut(previous: &[Point], mut moved: Vec<Point>, p: &StepParams) -> Option<Vec<Point>> {
        for q in &mut moved {
            q.x = q.x.clamp(0.0, p.domain_m);
            q.y = q.y.clamp(0.0, p.domain_m);
        }
        let merged = merge_close(&moved, p.rediscretise.merge_fraction * p.rediscretise.omega_m);
        Some(split_by_eq4(&clip_loops_grown(&merged, previous)?, p.rediscretise.omega_m))
    }

    /// A step whose moved vertices hold NaN (an ensemble member's overflowed factors) drops
    /// them instead of panicking in the overlay, and keeps the burned ground.
    #[test]
    fn vertices_the_step_could_not_place_are_dropped() {
        let p = StepParams::default();
        let c = pt(0.5 * p.domain_m, 0.5 * p.domain_m);
        let previous = crate::geometry::regular_polygon(c, 100.0, 32);
        let mut moved = crate::geometry::regular_polygon(c, 120.0, 32);
        // a swallowtail, so the overlay runs, and NaN and infinite vertices
        moved[5] = pt(c.x - 300.0, c.y + 10.0);
        moved[9] = pt(f64::NAN, c.y);
        moved[17] = pt(c.x, f64::NAN);
        moved[21] = pt(f64::INFINITY, c.y);
        let next = finish_step_grown(&previous, moved, &p).expect("a ring is left");
        assert!(next.iter().all(|q| q.x.is_finite() && q.y.is_finite()));
        assert!(signed_area(&next) >= signed_area(&previous));
        let all_nan = vec![pt(f64::NAN, f64::NAN); 32];
        assert!(finish_step_grown(&previous, all_nan, &p).is_none_or(|r| r.iter().all(|q| q.x.is_finite())));
    }

    #[test]
    fn shortcut_equals_clipping_on_random_rings() {
        let p = StepParams::default();
        let mut rng = CounterRng::new(42, 0, 0);
        for k in 0..300 {
            // wobbly rings, some self-intersecting
            let n = 20 + (k % 50);
            let amp = 0.05 + 0.6 * rng.uniform();
            let freq = 1 + (rng.next_u64() % 9) as usize;
            let ring: Vec<Point> = (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / n as f64;
                    let r = 500.0 * (1.0 + amp * (freq as f64 * a).sin()) + 30.0 * rng.normal();
                    pt(10_000.0 + r * a.cos(), 10_000.0 + r * a.sin())
                })
                .collect();
            // the front before: the same wobble, smaller (or, now and then, larger: area lost)
            let s = if k % 7 == 0 { 1.02 } else { 0.97 };
            let prev: Vec<Point> =
                ring.iter().map(|q| pt(10_000.0 + s * (q.x - 10_000.0), 10_000.0 + s * (q.y - 10_000.0))).collect();
            let a = without_shortcut(&prev, ring.clone(), &p);
            let b = finish_step_grown(&prev, ring.clone(), &p);
            assert_eq!(a, b, "ring {k}");
            if is_star_ccw(&ring) {
                assert!(is_simple(&ring));
            }
        }
    }
}
