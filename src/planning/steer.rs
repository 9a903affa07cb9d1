//! The `uncertainty` planner: circulation (as [`super::circulate`]) steered by the ensemble's
//! front-position spread. A circulating UAV that finds the front ahead of it sure (spread low
//! for a long stretch) cuts across to the next stretch that is unsure, when the straight flight
//! is clearly shorter than the way round.
//!
//! Why circulation and not Algorithm 1's waypoints: a UAV's fused view makes the front exact
//! where it looks, and the error then regrows there at a rate the ensemble's spread measures. A
//! UAV that keeps moving along the front refreshes it at the highest rate its speed allows;
//! Algorithm 1 sends it back and forth inside its region and revisits less (measured: the
//! waypoint form, `uncertainty-waypoints`, lost to plain circulation on SWS in most study
//! cells). What the spread adds is where not to go: the stretch a UAV (or its partner flying
//! the other way) has just seen, and the slow flanks and back, are sure, so a lap skips them.

use crate::math::{Point, Vector};
use crate::planning::circulate::CirculateParams;

/// When a circulating UAV cuts across.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerParams {
    /// A segment is sure when its spread is below this share of the ring's 90th percentile.
    pub sure_fraction: f64,
    /// ... or below this spread, m, whatever the ring's (all sure: circulate).
    pub sure_floor_m: f64,
    /// The sure stretch ahead must be at least this long to be skipped, m.
    pub min_skip_m: f64,
    /// The straight flight must be at most this share of the way round.
    pub max_chord_ratio: f64,
    /// A shortcut ends within this horizontal distance of its target, m.
    pub arrive_m: f64,
    /// No shortcut to a target within this distance of another UAV, m: UAVs that all cut to
    /// the one unsure stretch would bunch there and leave the rest unwatched.
    pub clear_m: f64,
}

impl Default for SteerParams {
    fn default() -> Self {
        Self {
            sure_fraction: 0.15,
            sure_floor_m: 5.0,
            min_skip_m: 1500.0,
            max_chord_ratio: 0.5,
            arrive_m: 60.0,
            clear_m: 2000.0,
        }
    }
}

/// Arc-length positions of a ring's vertices (n + 1 values, the last the perimeter).
fn cumulative(ring: &[Point]) -> Vec<f64> {
    let n = ring.len();
    let mut cum = Vec::with_capacity(n + 1);
    cum.push(0.0);
    for i in 0..n {
        cum.push(cum[i] + (ring[(i + 1) % n] - ring[i]).norm());
    }
    cum
}

/// The segment nearest to `p` and the arc position of the nearest point on it.
fn nearest_arc(ring: &[Point], cum: &[f64], p: Point) -> (usize, f64) {
    let n = ring.len();
    let mut best = (f64::INFINITY, 0usize, 0.0f64);
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let e = b - a;
        let l2 = e.norm_squared();
        let t = if l2 > 0.0 { ((p - a).dot(&e) / l2).clamp(0.0, 1.0) } else { 0.0 };
        let d2 = (p - (a + e * t)).norm_squared();
        if d2 < best.0 {
            best = (d2, i, t);
        }
    }
    (best.1, cum[best.1] + best.2 * (cum[best.1 + 1] - cum[best.1]))
}

/// The spread below which a segment counts as sure on this ring.
pub fn sure_threshold_m(spread_m: &[f64], params: &SteerParams) -> f64 {
    let mut s: Vec<f64> = spread_m.iter().copied().filter(|v| v.is_finite()).collect();
    if s.is_empty() {
        return params.sure_floor_m;
    }
    s.sort_by(f64::total_cmp);
    let p90 = s[((s.len() - 1) as f64 * 0.9).round() as usize];
    (params.sure_fraction * p90).max(params.sure_floor_m)
}

/// Where a UAV at `p`, circulating CCW ring `ring` (`ccw`: in its direction) with `spread_m`
/// per segment (segment i from vertex i to i + 1), should cut across to, if anywhere: the point
/// `circ.offset_m` outside the start of the next unsure stretch, when the front from the UAV's
/// nearest point to there is sure for at least `min_skip_m` (`circ.lookahead_m` of it included)
/// and the straight flight is at most `max_chord_ratio` of the way round. None: circulate.
pub fn shortcut(
    ring: &[Point],
    spread_m: &[f64],
    p: Point,
    ccw: bool,
    others: &[Point],
    circ: &CirculateParams,
    params: &SteerParams,
) -> Option<Point> {
    let n = ring.len();
    if n < 3 || spread_m.len() != n {
        return None;
    }
    let cum = cumulative(ring);
    let total = cum[n];
    if !(total > 0.0) {
        return None;
    }
    let thr = sure_threshold_m(spread_m, params);
    let unsure = |i: usize| !(spread_m[i] < thr);
    let (i0, s0) = nearest_arc(ring, &cum, p);
    // walk the segments in the UAV's direction, measuring the way from s0 to each one's far end
    let mut i = i0;
    let mut way = if ccw { cum[i0 + 1] - s0 } else { s0 - cum[i0] };
    if unsure(i0) {
        return None;
    }
    for _ in 1..n {
        i = if ccw { (i + 1) % n } else { (i + n - 1) % n };
        let len = cum[i + 1] - cum[i];
        if unsure(i) {
            if way < circ.lookahead_m.max(params.min_skip_m) {
                return None;
            }
            // the unsure stretch starts at the near end of segment i in the direction of travel
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            let start = if ccw { a } else { b };
            let e = b - a;
            let l = e.norm();
            if !(l > 0.0) {
                return None;
            }
            let outward = Vector::new(e.y / l, -e.x / l);
            let target = start + outward * circ.offset_m;
            let clear = others.iter().all(|o| (o - target).norm() > params.clear_m);
            return (clear && (target - p).norm() <= params.max_chord_ratio * way).then_some(target);
        }
        way += len;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    fn circle() -> Vec<Point> {
        // r = 1000 m, 100 segments of about 62.8 m
        regular_polygon(pt(0.0, 0.0), 1000.0, 100)
    }

    fn spread(f: impl Fn(usize) -> f64) -> Vec<f64> {
        (0..100).map(f).collect()
    }

    #[test]
    fn a_sure_stretch_ahead_is_cut_across_in_either_direction() {
        let ring = circle();
        let circ = CirculateParams::default();
        let sp = SteerParams { min_skip_m: 500.0, max_chord_ratio: 0.85, ..SteerParams::default() };
        // unsure on segments 50..60 (the far side), sure elsewhere
        let s = spread(|i| if (50..60).contains(&i) { 50.0 } else { 1.0 });
        let at = |i: usize| Point::from(ring[i].coords * 1.1); // 100 m outside vertex i
                                                               // CCW: half the circle is sure (chord 2200 m against 3142 m round)
        let t = shortcut(&ring, &s, at(0), true, &[], &circ, &sp).expect("CCW: sure from 0 to 50");
        // (100 m out along the segment's normal, a few metres off the radial)
        assert!((t - Point::from(ring[50].coords * 1.1)).norm() < 5.0, "{t:?}");
        // CW: 40 segments sure (chord 2092 m against 2513 m)
        let t = shortcut(&ring, &s, at(0), false, &[], &circ, &sp).expect("CW: sure from 100 down to 60");
        assert!((t - Point::from(ring[60].coords * 1.1)).norm() < 5.0, "{t:?}");
        // another UAV near the target: no cutting across to bunch with it
        let near = [Point::from(ring[52].coords * 1.1)];
        assert!(shortcut(&ring, &s, at(0), true, &near, &circ, &sp).is_none());
        let far = [Point::from(ring[95].coords * 1.1)];
        assert!(shortcut(&ring, &s, at(0), true, &far, &circ, &sp).is_some());
        // the defaults take only large savings: the CW cut (chord 0.83 of the way) is refused
        assert!(shortcut(&ring, &s, at(0), false, &[], &circ, &SteerParams::default()).is_none());
        assert!(shortcut(&ring, &s, at(0), true, &[], &circ, &SteerParams::default()).is_none());
    }

    #[test]
    fn no_shortcut_when_unsure_near_short_or_no_gain() {
        let ring = circle();
        let circ = CirculateParams::default();
        let sp = SteerParams { min_skip_m: 500.0, max_chord_ratio: 0.85, ..SteerParams::default() };
        let at = |i: usize| Point::from(ring[i].coords * 1.1);
        let s = spread(|i| if (50..60).contains(&i) { 50.0 } else { 1.0 });
        // on the unsure stretch: keep circulating
        assert!(shortcut(&ring, &s, at(55), true, &[], &circ, &sp).is_none());
        // unsure 3 segments (190 m) ahead: too short a skip
        assert!(shortcut(&ring, &s, at(47), true, &[], &circ, &sp).is_none());
        // a sure stretch of 8 segments (500 m) ahead is long enough but the chord is no shorter
        assert!(shortcut(&ring, &s, at(42), true, &[], &circ, &sp).is_none());
        // everything sure, or everything equally unsure: circulate
        assert!(shortcut(&ring, &spread(|_| 1.0), at(0), true, &[], &circ, &sp).is_none());
        assert!(shortcut(&ring, &spread(|_| 30.0), at(0), true, &[], &circ, &sp).is_none());
        // bad input
        assert!(shortcut(&ring, &s[..10], at(5), true, &[], &circ, &sp).is_none());
        assert!(shortcut(&ring[..2], &s[..2], at(5), true, &[], &circ, &sp).is_none());
        let nan = spread(|i| if i == 50 { f64::NAN } else { 1.0 });
        // a NaN spread counts as unsure (never skipped), and panics nothing
        let t = shortcut(&ring, &nan, at(5), true, &[], &circ, &sp);
        assert!(t.is_none_or(|t| t.x.is_finite() && t.y.is_finite()));
    }

    #[test]
    fn the_threshold_is_relative_with_a_floor() {
        let sp = SteerParams::default();
        assert_eq!(sure_threshold_m(&spread(|_| 1.0), &sp), 5.0);
        let t = sure_threshold_m(&spread(|i| i as f64), &sp);
        assert!((t - 0.15 * 89.0).abs() < 1e-9, "{t}");
        assert_eq!(sure_threshold_m(&[], &sp), 5.0);
    }
}
