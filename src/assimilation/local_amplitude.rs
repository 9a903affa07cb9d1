//! How large the historical fields' *local* error is, learned from the UAVs' measurements: a
//! method-of-moments fit of the prior lattice field's variance to the empirical variogram of
//! the measurements' innovations.
//!
//! The lattice prior ([`super::parameters`]) says the historical R, wind speed and direction
//! may be wrong by a smooth field of σ 0.3 (15°) that varies over 2 km. Where they are wrong by
//! one number everywhere (Table I's A, B, C), the lattice's spread on ground no UAV has seen
//! stays at its prior for the whole run, and the ensemble is far wider than its error. Where
//! they are wrong locally (scenario D), it is the spread the members need.
//!
//! Two innovations (measured minus historical) at nearly the same time and at two places h
//! apart differ by the local error's difference there plus the measurements' noise: for a field
//! of variance σ² and correlation ρ(h) = exp(−h²/2ℓ²) (the prior's), the semivariogram is
//!
//! ```text
//! γ(h) = E[(r_i − r_j)²] / 2 = c₀ + σ² (1 − ρ(h))
//! ```
//!
//! whatever the global error is (it cancels), and whatever the members' mean has learned — the
//! estimate does not chase the places just seen, as a residual against the members' mean does.
//! The nugget c₀ is the measurements' error as it is (instrument and representativeness
//! together), not as the filter assumes it: a least-squares line of (r_i − r_j)²/2 over
//! 1 − ρ(h) across all pairs gives c₀ (intercept) and σ² (slope), both kept ≥ 0. Pairs are
//! taken only within a short time window, so a wind that changes in time everywhere at once
//! (the regime changes of the paper's scenario) is not read as a local error; and where the
//! filter has seen such a change ([`crate::assimilation::ensrf::recentre_on_shift`]), not
//! across it.

use crate::math::Point;
use std::collections::VecDeque;

/// One innovation: measured minus historical, where and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Innovation {
    pub t_min: f64,
    pub at: Point,
    pub value: f64,
}

/// The running variogram fit of one channel (R, wind direction or wind speed).
#[derive(Debug, Clone)]
pub struct LocalAmplitude {
    window_min: f64,
    correlation_m: f64,
    /// Angles: differences are wrapped to (−π, π].
    angular: bool,
    recent: VecDeque<Innovation>,
    /// Over the pairs so far, with x = 1 − ρ(h) and y = (r_i − r_j)²/2: Σx, Σy, Σx², Σxy.
    sx: f64,
    sy: f64,
    sxx: f64,
    sxy: f64,
    pairs: usize,
}

impl LocalAmplitude {
    /// Pairs within `window_min` of each other, with the prior's correlation length.
    pub fn new(window_min: f64, correlation_m: f64, angular: bool) -> Self {
        Self {
            window_min,
            correlation_m,
            angular,
            recent: VecDeque::new(),
            sx: 0.0,
            sy: 0.0,
            sxx: 0.0,
            sxy: 0.0,
            pairs: 0,
        }
    }

    /// Pair an innovation with the recent ones, then keep it. Non-finite ones are ignored.
    pub fn add(&mut self, obs: Innovation) {
        if !(obs.value.is_finite() && obs.t_min.is_finite() && obs.at.x.is_finite() && obs.at.y.is_finite()) {
            return;
        }
        while self.recent.front().is_some_and(|o| obs.t_min - o.t_min > self.window_min) {
            self.recent.pop_front();
        }
        let two_l2 = 2.0 * self.correlation_m * self.correlation_m;
        for o in &self.recent {
            let h = (o.at - obs.at).norm();
            let mut d = obs.value - o.value;
            if self.angular {
                d = super::ensrf::wrap_angle(d);
            }
            let (x, y) = (1.0 - (-h * h / two_l2).exp(), 0.5 * d * d);
            self.sx += x;
            self.sy += y;
            self.sxx += x * x;
            self.sxy += x * y;
            self.pairs += 1;
        }
        self.recent.push_back(obs);
    }

    /// (σ̂², ĉ₀) once the pairs' spread of 1 − ρ(h) is enough to tell a slope from a nugget
    /// (n · var(x) ≥ `min_leverage`; a pair near and a pair far apart add about ½).
    pub fn fit(&self, min_leverage: f64) -> Option<(f64, f64)> {
        let n = self.pairs as f64;
        let leverage = self.sxx - self.sx * self.sx / n.max(1.0);
        if !(self.pairs >= 2 && leverage >= min_leverage && leverage > 0.0) {
            return None;
        }
        let slope = (self.sxy - self.sx * self.sy / n) / leverage;
        let nugget = (self.sy - slope * self.sx) / n;
        Some(if nugget < 0.0 {
            // no nugget: the line through 0
            ((self.sxy / self.sxx).max(0.0), 0.0)
        } else if slope < 0.0 {
            (0.0, self.sy / n)
        } else {
            (slope, nugget)
        })
    }

    /// The quantity has changed everywhere (a wind shift): innovations from before it are not
    /// paired with those after.
    pub fn forget_recent(&mut self) {
        self.recent.clear();
    }

    /// Pairs taken so far.
    pub fn pairs(&self) -> usize {
        self.pairs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::gaussian::SmoothGaussianField;
    use crate::field::Field;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Innovations of `global` + σ·Z(x) + noise seen by three UAVs flying 450 m between looks
    /// (15 m/s, every 30 s), turning at random, for 120 min.
    fn fit(sigma: f64, global: impl Fn(f64) -> f64, noise_sd: f64, seed: u64) -> (f64, f64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let z = SmoothGaussianField::draw(&mut rng, 20_000.0, 2000.0, None);
        let mut a = LocalAmplitude::new(2.0, 2000.0, false);
        let mut uavs: Vec<(Point, f64)> = (0..3).map(|i| (Point::new(10_000.0, 10_000.0), i as f64 * 2.1)).collect();
        for step in 0..240 {
            let t = step as f64 * 0.5;
            for (p, heading) in uavs.iter_mut() {
                *heading += rng.random_range(-0.5..0.5);
                *p = Point::new(
                    (p.x + 450.0 * heading.cos()).clamp(2000.0, 18_000.0),
                    (p.y + 450.0 * heading.sin()).clamp(2000.0, 18_000.0),
                );
                let p = *p;
                let e: f64 = rng.random_range(-1.0..1.0) * noise_sd * 3f64.sqrt();
                let value = global(t) + sigma * z.value(p.x, p.y, t) + e;
                a.add(Innovation { t_min: t, at: p, value });
            }
        }
        let (var, nugget) = a.fit(10.0).unwrap();
        (var.sqrt(), nugget)
    }

    #[test]
    fn a_local_error_is_found_at_its_size() {
        // over several fields, the mean estimate is near σ (one field's own variance varies)
        let est: Vec<f64> = (0..8).map(|s| fit(0.3, |_| 0.1, 0.05, s).0).collect();
        let mean = est.iter().sum::<f64>() / est.len() as f64;
        assert!((mean - 0.3).abs() < 0.06, "{est:?}");
        assert!(est.iter().all(|&e| e > 0.15), "{est:?}");
    }

    #[test]
    fn a_global_error_that_jumps_in_time_is_not_a_local_one() {
        // one number everywhere, changing every 30 min (the paper's wind regimes), and noise
        for s in 0..4 {
            // the pairs that straddle a jump land in the nugget, not the slope
            let (e, _) = fit(0.0, |t| 0.4 * (t / 30.0).floor(), 0.05, s);
            assert!(e < 0.06, "seed {s}: {e}");
            // without jumps the nugget is the noise, as it is (σ 0.05: γ = 0.05²)
            let (e, nugget) = fit(0.0, |_| -0.2, 0.05, s);
            assert!(e < 0.04, "seed {s}: {e}");
            assert!((nugget.sqrt() - 0.05).abs() < 0.01, "seed {s}: nugget {nugget}");
        }
    }

    #[test]
    fn angles_are_differenced_across_the_wrap() {
        let mut a = LocalAmplitude::new(2.0, 2000.0, true);
        let pi = std::f64::consts::PI;
        // two places 6 km apart, each seen twice 10 m apart: the near pairs differ by 0.02
        // (across ±π at the first place), the far ones by about 2.14 once wrapped
        for (t, x, v) in [(0.0, 0.0, pi - 0.01), (0.0, 6000.0, 1.0), (0.5, 10.0, -pi + 0.01), (0.5, 6010.0, 1.02)] {
            a.add(Innovation { t_min: t, at: Point::new(x, 0.0), value: v });
        }
        assert_eq!(a.pairs(), 6);
        let (var, nugget) = a.fit(0.1).unwrap();
        // the line runs through the near pairs' mean (the nugget) and the far pairs' mean
        let far: Vec<f64> =
            [1.0 - (pi - 0.01), 1.02 - (pi - 0.01), 1.0 - (0.01 - pi) - 2.0 * pi, 1.02 - (0.01 - pi) - 2.0 * pi]
                .iter()
                .map(|d| d * d / 2.0)
                .collect();
        let far_y = far.iter().sum::<f64>() / 4.0;
        assert!((nugget - 0.0002).abs() < 5e-5, "{nugget}");
        let x_far = 1.0 - (-4.5f64).exp();
        assert!((var - (far_y - 0.0002) / x_far).abs() < 1e-2 * var, "{var} against {}", (far_y - 0.0002) / x_far);
        // out of the window: nothing to pair with
        a.add(Innovation { t_min: 10.0, at: Point::new(9000.0, 0.0), value: 0.0 });
        assert_eq!(a.pairs(), 6);
    }

    #[test]
    fn too_little_leverage_is_no_fit() {
        let mut a = LocalAmplitude::new(2.0, 2000.0, false);
        a.add(Innovation { t_min: 0.0, at: Point::new(0.0, 0.0), value: 0.1 });
        a.add(Innovation { t_min: 0.0, at: Point::new(9000.0, 0.0), value: 0.3 });
        assert!(a.fit(0.1).is_none(), "one pair cannot tell a slope from a nugget");
        a.add(Innovation { t_min: f64::NAN, at: Point::new(1.0, 0.0), value: 0.1 });
        assert_eq!(a.pairs(), 1, "a non-finite time is ignored");
    }
}
