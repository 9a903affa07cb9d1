//! Counter-based random numbers keyed by (seed, member, stream): draw `k` of member `m` is a
//! pure function of (seed, m, stream, k), so any backend, thread count or member order draws the
//! same members. The mixing function is SplitMix64's finaliser (Steele, Lea & Flood 2014), which
//! passes BigCrush as a counter-mode generator; keys are chained through it.

/// SplitMix64 finaliser: a bijective 64-bit mix. The crate's only copy: the study's per-run
/// seeds (`study::seeds::splitmix64`) call it as well.
#[inline]
pub fn mix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A stream of draws for one (seed, member, stream) key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CounterRng {
    key: u64,
    counter: u64,
}

/// Streams used by the ensemble, so adding one never shifts another.
pub mod streams {
    /// The member's scalar perturbations (R factor, wind speed, direction).
    pub const SCALARS: u64 = 1;
    /// The member's correlated-noise lattice.
    pub const NOISE: u64 = 2;
    /// The prior of an assimilating ensemble's parameters (`assimilation::parameters`).
    pub const ASSIMILATION_PRIOR: u64 = 3;
    /// The random-walk drift of an assimilating ensemble's parameters between analyses.
    pub const ASSIMILATION_DRIFT: u64 = 4;
    /// The relaxation of an assimilated ensemble's parameters in a forecast (`assimilation::memory`).
    pub const FORECAST_MEMORY: u64 = 5;
    /// The member's fuel moisture factors (dead, live) of a forecast on a landscape.
    pub const MOISTURE: u64 = 6;
    /// The donor an assimilating ensemble's escaped member takes its front from.
    pub const ASSIMILATION_DONOR: u64 = 7;
    /// The fuel models' own parts of a member's moisture factors (moistures per fuel model).
    pub const MOISTURE_BY_MODEL: u64 = 8;
    /// Which fuel models a member of a forecast on a landscape burns as a neighbour
    /// (`ensemble::fuel_swap`).
    pub const FUEL_SWAP: u64 = 9;
    /// Where in its choice's interval a loop member's fuel-choice latent value starts
    /// (`ensemble::fuel_swap::latent_of_choice`).
    pub const FUEL_LATENT: u64 = 10;
}

impl CounterRng {
    /// The stream of `member` under `seed`.
    pub fn new(seed: u64, member: u64, stream: u64) -> Self {
        let key = mix64(mix64(mix64(seed) ^ member.wrapping_mul(0xD1B5_4A32_D192_ED03)) ^ stream);
        Self { key, counter: 0 }
    }

    /// Draw number `k` of this stream, without advancing.
    #[inline]
    pub fn at(&self, k: u64) -> u64 {
        mix64(self.key ^ mix64(k))
    }

    /// Next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let v = self.at(self.counter);
        self.counter += 1;
        v
    }

    /// Uniform in the open interval (0, 1).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        let bits = self.next_u64();
        Self::to_unit(bits)
    }

    /// Draw number `k` of this stream as a uniform in (0, 1), without advancing (what
    /// [`CounterRng::uniform`] gives as its k-th draw).
    #[inline]
    pub fn uniform_at(&self, k: u64) -> f64 {
        Self::to_unit(self.at(k))
    }

    #[inline]
    fn to_unit(bits: u64) -> f64 {
        ((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box–Muller, one of the pair; two draws per value so that draw k of a
    /// stream always means the same thing).
    #[inline]
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mix64_reference_values() {
        // First outputs of the reference SplitMix64 generator seeded with 0 (state += golden each call).
        assert_eq!(mix64(0), 0xE220A8397B1DCDAF);
        assert_eq!(mix64(0x9E37_79B9_7F4A_7C15), 0x6E789E6AA1B965F4);
    }

    #[test]
    fn keyed_and_reproducible() {
        let mut a = CounterRng::new(7, 3, streams::SCALARS);
        let mut b = CounterRng::new(7, 3, streams::SCALARS);
        let c = CounterRng::new(7, 4, streams::SCALARS);
        let d = CounterRng::new(8, 3, streams::SCALARS);
        let xs: Vec<u64> = (0..10).map(|_| a.next_u64()).collect();
        let ys: Vec<u64> = (0..10).map(|_| b.next_u64()).collect();
        assert_eq!(xs, ys);
        assert_ne!(xs[0], c.at(0));
        assert_ne!(xs[0], d.at(0));
        assert_eq!(xs[5], CounterRng::new(7, 3, streams::SCALARS).at(5));
    }

    #[test]
    fn uniform_and_normal_moments() {
        let mut r = CounterRng::new(1, 0, 9);
        let n = 200_000;
        let u: Vec<f64> = (0..n).map(|_| r.uniform()).collect();
        let mean = u.iter().sum::<f64>() / n as f64;
        let var = u.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.005 && (var - 1.0 / 12.0).abs() < 0.002, "{mean} {var}");
        assert!(u.iter().all(|&x| x > 0.0 && x < 1.0));
        let z: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let m = z.iter().sum::<f64>() / n as f64;
        let v = z.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n as f64;
        let k4 = z.iter().map(|x| (x - m).powi(4)).sum::<f64>() / n as f64 / (v * v);
        assert!(m.abs() < 0.01 && (v - 1.0).abs() < 0.015 && (k4 - 3.0).abs() < 0.1, "{m} {v} {k4}");
        // Kolmogorov–Smirnov against Φ: D·√n below the 1 % critical value 1.63
        let mut s = z.clone();
        s.sort_by(f64::total_cmp);
        let phi = |x: f64| 0.5 * (1.0 + erf(x / std::f64::consts::SQRT_2));
        let d = s
            .iter()
            .enumerate()
            .map(|(i, &x)| (phi(x) - i as f64 / n as f64).abs().max((phi(x) - (i + 1) as f64 / n as f64).abs()))
            .fold(0.0, f64::max);
        assert!(d * (n as f64).sqrt() < 1.63, "KS {}", d * (n as f64).sqrt());
    }

    /// Abramowitz–Stegun 7.1.26 (|error| < 1.5e-7), enough for a KS test.
    pub(crate) fn erf(x: f64) -> f64 {
        let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
        let y = 1.0
            - (((((1.061_405_429 * t - 1.453_152_027) * t) + 1.421_413_741) * t - 0.284_496_736) * t + 0.254_829_592)
                * t
                * (-x * x).exp();
        if x >= 0.0 {
            y
        } else {
            -y
        }
    }
}
