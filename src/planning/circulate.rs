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

/// Which fire each circulating UAV follows when there are several: fire i gets UAVs in
/// proportion to its perimeter (largest remainders; every fire one while there are UAVs
/// enough), and the fires, longest first, take the nearest UAVs not yet taken. One fire: all 0.
pub fn share_fires(fires: &[Vec<Point>], uavs: &[Point]) -> Vec<usize> {
    let (n, k) = (uavs.len(), fires.len());
    if k <= 1 || n == 0 {
        return vec![0; n];
    }
    let lengths: Vec<f64> = fires.iter().map(|r| crate::geometry::perimeter_length(r)).collect();
    let total: f64 = lengths.iter().sum();
    let floor = usize::from(n >= k);
    let spare = n - floor * k;
    let quota: Vec<f64> =
        lengths.iter().map(|l| if total > 0.0 { spare as f64 * l / total } else { spare as f64 / k as f64 }).collect();
    let mut count: Vec<usize> = quota.iter().map(|q| floor + q.floor() as usize).collect();
    let mut by_rest: Vec<usize> = (0..k).collect();
    by_rest.sort_by(|&a, &b| (quota[b] - quota[b].floor()).total_cmp(&(quota[a] - quota[a].floor())).then(a.cmp(&b)));
    for &f in by_rest.iter().cycle().take(n.saturating_sub(count.iter().sum())) {
        count[f] += 1;
    }
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&a, &b| lengths[b].total_cmp(&lengths[a]).then(a.cmp(&b)));
    let mut fire_of = vec![0; n];
    let mut free: Vec<usize> = (0..n).collect();
    for f in order {
        for _ in 0..count[f] {
            let near = |j: &usize| {
                crate::geometry::nearest_point_on_ring(&fires[f], uavs[*j])
                    .map_or(f64::INFINITY, |q| (q - uavs[*j]).norm())
            };
            let Some(at) = (0..free.len()).min_by(|&a, &b| near(&free[a]).total_cmp(&near(&free[b])).then(a.cmp(&b)))
            else {
                break;
            };
            fire_of[free.remove(at)] = f;
        }
    }
    fire_of
}

/// Which fire each circulating UAV follows over time, with several fires. UAVs are shared out by
/// [`share_fires`] when the fires or the tracking UAVs change. Where there are more fires than
/// UAVs, a UAV that has flown one lap of its fire (its perimeter, counted from when it came
/// within `arrive_m` of it) moves on to the unfollowed fire that was left longest ago (one never
/// followed first, then the nearest), so no fire stays unseen.
#[derive(Debug, Clone, Default)]
pub struct FireRounds {
    fires: usize,
    tracking: Vec<usize>,
    /// By UAV id: the fire followed, whether the UAV has reached it, metres flown there since.
    fire_of: Vec<usize>,
    arrived: Vec<bool>,
    flown_m: Vec<f64>,
    /// By fire: the step a UAV last left it (None: never followed).
    left_at: Vec<Option<usize>>,
}

impl FireRounds {
    /// Bring the rounds to step `k`: `fires` the estimated fires, `uavs` every UAV's ground
    /// position, `tracking` the ids of the tracking ones, `step_m` how far a UAV flies in a step.
    pub fn update(
        &mut self,
        fires: &[Vec<Point>],
        uavs: &[Point],
        tracking: &[usize],
        step_m: f64,
        arrive_m: f64,
        k: usize,
    ) {
        if self.fires != fires.len() || self.tracking != tracking {
            let at: Vec<Point> = tracking.iter().map(|&j| uavs[j]).collect();
            self.fire_of = vec![0; uavs.len()];
            for (&j, f) in tracking.iter().zip(share_fires(fires, &at)) {
                self.fire_of[j] = f;
            }
            self.arrived = vec![false; uavs.len()];
            self.flown_m = vec![0.0; uavs.len()];
            self.left_at = vec![None; fires.len()];
            self.fires = fires.len();
            self.tracking = tracking.to_vec();
        }
        if fires.len() <= tracking.len() {
            return;
        }
        for &j in tracking {
            let f = self.fire_of[j];
            let here = uavs[j];
            let near =
                crate::geometry::nearest_point_on_ring(&fires[f], here).map_or(f64::INFINITY, |q| (q - here).norm());
            if !self.arrived[j] {
                self.arrived[j] = near <= arrive_m;
                continue;
            }
            self.flown_m[j] += step_m;
            if self.flown_m[j] < crate::geometry::perimeter_length(&fires[f]) {
                continue;
            }
            // a lap done: on to the unfollowed fire left longest ago, else stay
            let followed: Vec<usize> = tracking.iter().map(|&u| self.fire_of[u]).collect();
            let dist = |g: usize| {
                crate::geometry::nearest_point_on_ring(&fires[g], here).map_or(f64::INFINITY, |q| (q - here).norm())
            };
            let next = (0..fires.len()).filter(|g| !followed.contains(g)).min_by(|&a, &b| {
                let key = |g: usize| self.left_at[g].map_or((0, 0), |s| (1, s));
                key(a).cmp(&key(b)).then(dist(a).total_cmp(&dist(b))).then(a.cmp(&b))
            });
            if let Some(g) = next {
                self.left_at[f] = Some(k);
                self.fire_of[j] = g;
                self.arrived[j] = false;
                self.flown_m[j] = 0.0;
            }
        }
    }

    /// The fire UAV `j` follows (0 before any sharing).
    pub fn fire_of(&self, j: usize) -> usize {
        self.fire_of.get(j).copied().unwrap_or(0)
    }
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
    fn circulating_uavs_are_shared_out_by_perimeter_and_nearness() {
        let square = |x0: f64, side: f64| vec![pt(x0, 0.0), pt(x0 + side, 0.0), pt(x0 + side, side), pt(x0, side)];
        // a fire of 12 km perimeter and one of 4 km, 10 km apart
        let fires = vec![square(0.0, 3000.0), square(13_000.0, 1000.0)];
        let near_first = |n: usize| (0..n).map(|i| pt(-100.0 - i as f64, 0.0)).collect::<Vec<_>>();
        // one UAV: the longer fire; two: one each (every fire one while there are enough)
        assert_eq!(share_fires(&fires, &near_first(1)), vec![0]);
        let two = share_fires(&fires, &near_first(2));
        assert_eq!(two.iter().filter(|&&f| f == 1).count(), 1);
        // five: one each, and the three spare by perimeter (3 : 1 → quotas 2.25, 0.75: two, and
        // the last to the largest remainder, 0.75): 3 and 2
        let five = share_fires(&fires, &near_first(5));
        assert_eq!((five.iter().filter(|&&f| f == 0).count(), five.iter().filter(|&&f| f == 1).count()), (3, 2));
        // the nearest UAV takes the fire: one beside the small fire goes to it
        let uavs = vec![pt(-100.0, 0.0), pt(14_500.0, 500.0)];
        assert_eq!(share_fires(&fires, &uavs), vec![0, 1]);
        // one fire: all follow it
        assert_eq!(share_fires(&fires[..1], &near_first(3)), vec![0, 0, 0]);
    }

    #[test]
    fn a_uav_with_more_fires_than_uavs_takes_them_in_turn() {
        let square = |x0: f64, side: f64| vec![pt(x0, 0.0), pt(x0 + side, 0.0), pt(x0 + side, side), pt(x0, side)];
        // fires of 4 km and 2 km perimeter, 5 km apart; one UAV at the first, flying 100 m a step
        let fires = vec![square(0.0, 1000.0), square(6000.0, 500.0)];
        let mut r = FireRounds::default();
        let at_first = [pt(-50.0, 500.0)];
        r.update(&fires, &at_first, &[0], 100.0, 200.0, 0);
        assert_eq!(r.fire_of(0), 0, "the longer fire first");
        // arrived at step 0; a lap is 4 km: 40 more steps, then the other fire
        for k in 1..40 {
            r.update(&fires, &at_first, &[0], 100.0, 200.0, k);
            assert_eq!(r.fire_of(0), 0, "step {k}");
        }
        r.update(&fires, &at_first, &[0], 100.0, 200.0, 40);
        assert_eq!(r.fire_of(0), 1, "a lap done: on to the unseen fire");
        // no lap counts until it has reached the second fire; there a lap is 2 km
        for k in 41..100 {
            r.update(&fires, &at_first, &[0], 100.0, 200.0, k);
        }
        assert_eq!(r.fire_of(0), 1, "still on its way");
        let at_second = [pt(6000.0, -50.0)];
        for k in 100..=120 {
            r.update(&fires, &at_second, &[0], 100.0, 200.0, k);
        }
        assert_eq!(r.fire_of(0), 0, "back to the fire left longest ago");
        // as many UAVs as fires: each keeps its own
        let mut two = FireRounds::default();
        let uavs = [pt(-50.0, 500.0), pt(6000.0, -50.0)];
        for k in 0..500 {
            two.update(&fires, &uavs, &[0, 1], 100.0, 200.0, k);
        }
        assert_eq!((two.fire_of(0), two.fire_of(1)), (0, 1));
    }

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
