//! The CPU part of an ensemble step: domain edge, merging, loop clipping and eq. (4)
//! rediscretisation of each member's moved ring — the same operations as the `spread` engine's
//! [`crate::fire::front::finish_step_grown`] (clipping that keeps burned ground burned), with a
//! linear-time shortcut for the common case.
//!
//! Shortcut: a ring whose every edge turns counter-clockwise around its vertex centroid and
//! winds around it exactly once is star-shaped about that point, hence simple and CCW; if it
//! also did not lose area against the previous front, loop clipping would return it unchanged.
//! Only rings that fail these O(N) tests go through the sweep-line crossing search and the
//! polygon overlay. The result is identical to `finish_step_grown` (a test checks it).

use crate::fire::StepParams;
use crate::geometry::clip::clip_loops_grown;
use crate::geometry::{rediscretise::merge_close, rediscretise::split_by_eq4, signed_area};
use crate::math::{pt, Point};

/// True when `ring` is strictly star-shaped about its vertex centroid with winding number 1
/// (so it is simple and counter-clockwise).
pub fn is_star_ccw(ring: &[Point]) -> bool {
    let n = ring.len();
    if n < 3 {
        return false;
    }
    let (mut cx, mut cy) = (0.0, 0.0);
    for p in ring {
        cx += p.x;
        cy += p.y;
    }
    let c = pt(cx / n as f64, cy / n as f64);
    let mut crossings = 0usize;
    for i in 0..n {
        let a = ring[i] - c;
        let b = ring[(i + 1) % n] - c;
        if a.x * b.y - a.y * b.x <= 0.0 {
            return false;
        }
        // Each edge turns CCW by less than π, so the total turn is 2π·(crossings of +x ray).
        if a.y < 0.0 && b.y >= 0.0 {
            crossings += 1;
        }
    }
    crossings == 1
}

/// [`crate::fire::front::finish_step_grown`] (`previous`: the front before the step) with the
/// star-shape shortcut; same result.
pub fn finish_step_fast(previous: &[Point], moved: Vec<Point>, p: &StepParams) -> Option<Vec<Point>> {
    finish_step_lazy(previous.len(), signed_area(previous), || previous.to_vec(), moved, p)
}

/// [`finish_step_fast`] with the previous front given by its vertex count and signed area, and
/// built only when the shortcut does not apply.
pub fn finish_step_lazy(
    previous_len: usize,
    previous_area: f64,
    previous: impl FnOnce() -> Vec<Point>,
    mut moved: Vec<Point>,
    p: &StepParams,
) -> Option<Vec<Point>> {
    let g = p.domain_m;
    for q in &mut moved {
        q.x = q.x.clamp(0.0, g);
        q.y = q.y.clamp(0.0, g);
    }
    let merged = merge_close(&moved, p.rediscretise.merge_fraction * p.rediscretise.omega_m);
    let keep = is_star_ccw(&merged) && (previous_len < 3 || signed_area(&merged) >= previous_area);
    let clipped = if keep { merged } else { clip_loops_grown(&merged, &previous())? };
    Some(split_by_eq4(&clipped, p.rediscretise.omega_m))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::rng::CounterRng;
    use crate::fire::front::finish_step_grown;
    use crate::geometry::{is_simple, regular_polygon};

    #[test]
    fn star_test_accepts_convex_and_rejects_loops() {
        assert!(is_star_ccw(&regular_polygon(pt(5.0, 5.0), 10.0, 30)));
        let mut cw = regular_polygon(pt(5.0, 5.0), 10.0, 30);
        cw.reverse();
        assert!(!is_star_ccw(&cw));
        // winding twice around the centre
        let twice: Vec<Point> = (0..40)
            .map(|i| {
                let a = std::f64::consts::TAU * 2.0 * i as f64 / 40.0;
                pt(a.cos(), a.sin())
            })
            .collect();
        assert!(!is_star_ccw(&twice));
        let bow = vec![pt(0.0, 0.0), pt(2.0, 2.0), pt(2.0, 0.0), pt(0.0, 2.0)];
        assert!(!is_star_ccw(&bow));
    }

    #[test]
    fn fast_path_equals_finish_step_on_random_rings() {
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
            let a = finish_step_grown(&prev, ring.clone(), &p);
            let b = finish_step_fast(&prev, ring.clone(), &p);
            assert_eq!(a, b, "ring {k}");
            if is_star_ccw(&ring) {
                assert!(is_simple(&ring));
            }
        }
    }
}
