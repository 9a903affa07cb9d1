//! Smooth Gaussian random fields, and historical scenario `D`: a spatially varying error.
//!
//! # The fields
//!
//! [`SmoothGaussianField`] is a stationary Gaussian random field Z of mean 0 and variance 1
//! with the squared-exponential (Gaussian) covariance
//!
//! ```text
//! Cov(Z(x, t), Z(x + r, t + τ)) = exp(−|r|² / (2ℓ²)) · exp(−τ² / (2T²))
//! ```
//!
//! where ℓ is the **correlation length** and T the **correlation time**: the correlation is
//! e^(−1/2) ≈ 0.61 at a distance ℓ (or a lag T), e^(−2) ≈ 0.14 at 2ℓ and ≈ 0 beyond 3ℓ. A field
//! constant in time has T = ∞.
//!
//! It is drawn as random Fourier features (Rahimi & Recht 2007):
//! Z(x, t) = √(2/K) Σₖ cos(kₖ·x + ωₖ t + φₖ) with kₖ ~ N(0, I/ℓ²), ωₖ ~ N(0, 1/T²) and
//! φₖ ~ U[0, 2π), K = [`FEATURES`]. Over draws the mean is 0 and the covariance is exactly the
//! one above for any K; the marginal is Gaussian as K grows (a sum of K independent terms).
//!
//! Sampling the K cosines at every vertex of every step would be slow, so the field is
//! **pre-tabulated** on a regular grid over the domain [0, G]² — spacing h = max(ℓ/8, G/512), so
//! at most 513 × 513 nodes, and h ≤ ℓ/5 whenever ℓ ≥ G/100 (which `[historical] d_length_m`
//! must be) — and, for a field varying in time, on time slices every T/6 from t = 0: one
//! bilinear lookup (two, linear in time between them) per sample. Outside [0, G]² the table
//! clamps to its edge, before t = 0 to the first slice. A table holds at most
//! [`MAX_TABLE_NODES`] nodes (f32, 16 MiB): a run longer than its slices reach (for the paper's
//! 25 km domain and T = 30 min, 411 slices, 2050 min ≈ 34 h) keeps the last slice's values from there on
//! (documented clamp, no error). Node values depend only on the seed, the domain, ℓ and T — not
//! on the run's duration nor on the number of threads — so a forecast started from a monitoring
//! run sees the same historical fields as the run did.
//!
//! # Historical scenario D
//!
//! [`spatially_varying_historical`] turns the true inputs into D's historical ones:
//!
//! - R_hist = R_true · exp(σ Z_R(x) − σ²/2), U_hist = U_true · exp(σ Z_U(x) − σ²/2): a
//!   mean-one log-normal factor (E = 1, sd of ln = σ), constant in time;
//! - θ_hist = θ_true + s · Z_θ(x, t), an offset varying in space and time;
//!
//! Z_R, Z_U, Z_θ independent (defaults: σ = 0.3, ℓ = 2 km, s = 20°, T = 30 min). The factors
//! themselves are tabulated (exp(σZ − σ²/2) at the nodes, bilinear in between), so D costs one
//! lookup per input over the truth.
//!
//! The features are drawn from ChaCha8 seeded by the run's seed on stream
//! [`HISTORICAL_D_STREAM`] — a stream nothing else reads (the paper's fields use stream 0 of the
//! same seed, the mission's sensor noise another seed) — in the order Z_R, Z_U, Z_θ, each
//! feature k_x, k_y, (ω), φ. Runs of A, B and C draw nothing from it and are unchanged.

use super::{Field, FireInputs};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Arc;

/// Number of random Fourier features of a field.
pub const FEATURES: usize = 256;
/// Most grid nodes per axis of a table.
pub const MAX_AXIS_NODES: usize = 513;
/// Most nodes of a table (all time slices together).
pub const MAX_TABLE_NODES: usize = 4 << 20;
/// ChaCha8 stream of scenario D's fields (ASCII "HIST-D", a stream no other draw uses).
pub const HISTORICAL_D_STREAM: u64 = 0x4849_5354_2D44;

/// A smooth unit-variance Gaussian random field (or a function of one), tabulated on a regular
/// grid over [0, G]² and, when it varies in time, on time slices. See the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothGaussianField {
    pub nx: usize,
    pub ny: usize,
    /// Number of time slices (1: constant in time).
    pub nt: usize,
    pub spacing_m: f64,
    /// Interval between time slices, min (∞ when `nt` = 1).
    pub slice_min: f64,
    /// Node values, slice-major, then row-major (row = y index).
    pub values: Vec<f32>,
}

/// One random Fourier feature: cos(kx·x + ky·y + ω·t + φ).
#[derive(Debug, Clone, Copy)]
struct Feature {
    kx: f64,
    ky: f64,
    omega: f64,
    phi: f64,
}

impl SmoothGaussianField {
    /// Draw a field over [0, `domain_m`]² with correlation length `length_m` and, when
    /// `time` = Some((correlation time T, duration)), varying in time with slices every T/6
    /// up to the duration (within [`MAX_TABLE_NODES`]). `length_m` and T must be finite and
    /// positive (the scenario's checks see to it). Draws 3K (constant: k_x, k_y, φ per feature)
    /// or 4K (varying: k_x, k_y, ω, φ) numbers from `rng`.
    pub fn draw(rng: &mut ChaCha8Rng, domain_m: f64, length_m: f64, time: Option<(f64, f64)>) -> Self {
        let features: Vec<Feature> = (0..FEATURES)
            .map(|_| {
                let kx = rng.sample::<f64, _>(StandardNormal) / length_m;
                let ky = rng.sample::<f64, _>(StandardNormal) / length_m;
                let omega = match time {
                    Some((t_corr, _)) => rng.sample::<f64, _>(StandardNormal) / t_corr,
                    None => 0.0,
                };
                let phi = rng.random::<f64>() * std::f64::consts::TAU;
                Feature { kx, ky, omega, phi }
            })
            .collect();
        let domain_m = if domain_m.is_finite() && domain_m > 0.0 { domain_m } else { 1.0 };
        let spacing_m = (length_m / 8.0).max(domain_m / (MAX_AXIS_NODES - 1) as f64);
        let n = (((domain_m / spacing_m).ceil() as usize) + 1).clamp(2, MAX_AXIS_NODES);
        let (nt, slice_min) = match time {
            Some((t_corr, duration_min)) => {
                let slice = t_corr / 6.0;
                let want = (duration_min.max(0.0) / slice).ceil() + 1.0;
                let fit = (MAX_TABLE_NODES / (n * n)).max(2);
                ((want.min(fit as f64) as usize).max(2), slice)
            }
            None => (1, f64::INFINITY),
        };
        let coords: Vec<f64> = (0..n).map(|i| i as f64 * spacing_m).collect();
        // cos and sin of kx·x per feature and column, shared by every slice
        let ex: Vec<(f64, f64)> =
            features.iter().flat_map(|f| coords.iter().map(move |&x| (f.kx * x).sin_cos())).collect();
        let amp = (2.0 / FEATURES as f64).sqrt();
        let mut values = vec![0f32; n * n * nt];
        values.par_chunks_mut(n * n).enumerate().for_each(|(s, slice)| {
            let t = if nt > 1 { s as f64 * slice_min } else { 0.0 };
            let mut acc = vec![0f64; n * n];
            for (fi, f) in features.iter().enumerate() {
                let exf = &ex[fi * n..(fi + 1) * n];
                for (j, &y) in coords.iter().enumerate() {
                    // cos(a + b) = cos a cos b − sin a sin b, a = kx·x, b = ky·y + ω t + φ
                    let (sb, cb) = (f.ky * y + f.omega * t + f.phi).sin_cos();
                    for (a, &(sa, ca)) in acc[j * n..(j + 1) * n].iter_mut().zip(exf) {
                        *a += ca * cb - sa * sb;
                    }
                }
            }
            for (v, a) in slice.iter_mut().zip(&acc) {
                *v = (amp * a) as f32;
            }
        });
        Self { nx: n, ny: n, nt, spacing_m, slice_min, values }
    }

    /// This table with `f` applied to every node value (a function of the Gaussian field,
    /// interpolated bilinearly in turn).
    pub fn mapped(mut self, f: impl Fn(f64) -> f64) -> Self {
        self.values.iter_mut().for_each(|v| *v = f(*v as f64) as f32);
        self
    }

    /// Bilinear value in slice `s`.
    #[inline]
    fn bilinear(&self, s: usize, ix: usize, iy: usize, tx: f64, ty: f64) -> f64 {
        let base = s * self.nx * self.ny;
        let v = |i: usize, j: usize| self.values[base + j * self.nx + i] as f64;
        let a = v(ix, iy) * (1.0 - tx) + v(ix + 1, iy) * tx;
        let b = v(ix, iy + 1) * (1.0 - tx) + v(ix + 1, iy + 1) * tx;
        a * (1.0 - ty) + b * ty
    }
}

impl Field for SmoothGaussianField {
    #[inline]
    fn value(&self, x_m: f64, y_m: f64, t_min: f64) -> f64 {
        // NaN coordinates read as the origin (clamp keeps NaN, so map it first)
        let c = |v: f64, n: usize| if v.is_nan() { 0.0 } else { v.clamp(0.0, (n - 1) as f64) };
        let fx = c(x_m / self.spacing_m, self.nx);
        let fy = c(y_m / self.spacing_m, self.ny);
        let ix = (fx as usize).min(self.nx - 2);
        let iy = (fy as usize).min(self.ny - 2);
        let (tx, ty) = (fx - ix as f64, fy - iy as f64);
        if self.nt == 1 {
            return self.bilinear(0, ix, iy, tx, ty);
        }
        let ft = c(t_min / self.slice_min, self.nt);
        let it = (ft as usize).min(self.nt - 2);
        let tt = ft - it as f64;
        let a = self.bilinear(it, ix, iy, tx, ty);
        if tt == 0.0 {
            return a;
        }
        a * (1.0 - tt) + self.bilinear(it + 1, ix, iy, tx, ty) * tt
    }
}

/// A field times another (D's R and U: the truth times a log-normal factor field).
#[derive(Debug, Clone)]
pub struct FieldProduct {
    pub inner: Arc<dyn Field>,
    pub factor: Arc<dyn Field>,
}

impl Field for FieldProduct {
    #[inline]
    fn value(&self, x: f64, y: f64, t: f64) -> f64 {
        self.inner.value(x, y, t) * self.factor.value(x, y, t)
    }
}

/// A field plus another (D's θ: the truth plus an offset field).
#[derive(Debug, Clone)]
pub struct FieldSum {
    pub inner: Arc<dyn Field>,
    pub offset: Arc<dyn Field>,
}

impl Field for FieldSum {
    #[inline]
    fn value(&self, x: f64, y: f64, t: f64) -> f64 {
        self.inner.value(x, y, t) + self.offset.value(x, y, t)
    }
}

/// Parameters of historical scenario D (`[historical] d_*` of a scenario).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VaryingErrorParams {
    /// σ of ln(R_hist/R_true) and of ln(U_hist/U_true).
    pub log_std: f64,
    /// Correlation length ℓ of Z_R, Z_U and Z_θ, m.
    pub length_m: f64,
    /// s: σ of the direction offset θ_hist − θ_true, degrees.
    pub dir_std_deg: f64,
    /// Correlation time T of Z_θ, min.
    pub time_min: f64,
}

impl Default for VaryingErrorParams {
    fn default() -> Self {
        Self { log_std: 0.3, length_m: 2000.0, dir_std_deg: 20.0, time_min: 30.0 }
    }
}

/// The three tabulated error fields of scenario D for `seed`: the R factor, the U factor and
/// the θ offset (radians), over [0, `domain_m`]² and t ∈ [0, `duration_min`].
pub fn varying_error_fields(
    seed: u64,
    domain_m: f64,
    duration_min: f64,
    p: &VaryingErrorParams,
) -> [SmoothGaussianField; 3] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(HISTORICAL_D_STREAM);
    let s = p.log_std;
    let lognormal = move |z: f64| (s * z - 0.5 * s * s).exp();
    let z_r = SmoothGaussianField::draw(&mut rng, domain_m, p.length_m, None);
    let z_u = SmoothGaussianField::draw(&mut rng, domain_m, p.length_m, None);
    let z_th = SmoothGaussianField::draw(&mut rng, domain_m, p.length_m, Some((p.time_min, duration_min)));
    let dir = p.dir_std_deg.to_radians();
    [z_r.mapped(lognormal), z_u.mapped(lognormal), z_th.mapped(move |z| dir * z)]
}

/// Scenario D's historical inputs from the true ones (see the module documentation).
pub fn spatially_varying_historical(
    truth: &FireInputs,
    seed: u64,
    domain_m: f64,
    duration_min: f64,
    p: &VaryingErrorParams,
) -> FireInputs {
    let [fr, fu, fth] = varying_error_fields(seed, domain_m, duration_min, p);
    FireInputs {
        ros_m_per_min: Arc::new(FieldProduct { inner: truth.ros_m_per_min.clone(), factor: Arc::new(fr) }),
        wind_speed_m_per_s: Arc::new(FieldProduct { inner: truth.wind_speed_m_per_s.clone(), factor: Arc::new(fu) }),
        wind_toward_rad: Arc::new(FieldSum { inner: truth.wind_toward_rad.clone(), offset: Arc::new(fth) }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(seed: u64, domain: f64, len: f64, time: Option<(f64, f64)>) -> SmoothGaussianField {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        SmoothGaussianField::draw(&mut rng, domain, len, time)
    }

    /// Mean and variance of Z, and its correlation at pairs (p, p + lag) for each lag, over
    /// many seeds and points of a `domain`-metre domain (ℓ = 2 km), the points in
    /// [500, 500 + `side`]².
    fn moments(
        seeds: u64,
        domain: f64,
        side: f64,
        time: Option<(f64, f64)>,
        lags: &[(f64, f64, f64)],
    ) -> (f64, f64, Vec<f64>) {
        let (mut n, mut s, mut ss) = (0.0, 0.0, 0.0);
        let mut sp = vec![0.0; lags.len()];
        for seed in 0..seeds {
            let f = field(1000 + seed, domain, 2000.0, time);
            for i in 0..16 {
                let (x, y, t) = spread(seed, i, side);
                let a = f.value(x, y, t);
                n += 1.0;
                s += a;
                ss += a * a;
                for (k, lag) in lags.iter().enumerate() {
                    sp[k] += a * f.value(x + lag.0, y + lag.1, t + lag.2);
                }
            }
        }
        let mean = s / n;
        let var = ss / n - mean * mean;
        (mean, var, sp.iter().map(|v| (v / n - mean * mean) / var).collect())
    }

    /// Pseudo-random points in [500, 500 + side]² and times in [0, 40] min.
    fn spread(seed: u64, i: usize, side: f64) -> (f64, f64, f64) {
        let h = |k: u64| ((seed * 7919 + i as u64 * 104_729 + k * 15_485_863) % 10_007) as f64 / 10_007.0;
        (500.0 + side * h(1), 500.0 + side * h(2), 40.0 * h(3))
    }

    #[test]
    fn unit_variance_zero_mean_and_the_gaussian_covariance_in_space() {
        let d = 2000.0 / 2f64.sqrt();
        let lags = [(2000.0, 0.0, 0.0), (d, d, 0.0), (0.0, 4000.0, 0.0), (10_000.0, 0.0, 0.0), (20.0, 20.0, 0.0)];
        let (mean, var, c) = moments(300, 20_000.0, 9000.0, None, &lags);
        assert!(mean.abs() < 0.05, "mean {mean}");
        assert!((var - 1.0).abs() < 0.08, "variance {var}");
        let want = (-0.5f64).exp(); // 0.607 at r = ℓ
        assert!((c[0] - want).abs() < 0.08, "corr at 2 km {} vs {want}", c[0]);
        assert!((c[1] - want).abs() < 0.08, "corr at 2 km diagonal {} (isotropic)", c[1]);
        assert!((c[2] - (-2f64).exp()).abs() < 0.08, "corr at 4 km {}", c[2]);
        assert!(c[3].abs() < 0.08, "corr at 10 km {}", c[3]);
        assert!(c[4] > 0.98, "corr at 28 m {}", c[4]);
    }

    #[test]
    fn correlation_time_and_constant_in_time() {
        let time = Some((30.0, 120.0));
        let (mean, var, c) =
            moments(300, 10_000.0, 9000.0, time, &[(0.0, 0.0, 30.0), (0.0, 0.0, 75.0), (0.0, 0.0, 1.0)]);
        assert!(mean.abs() < 0.07 && (var - 1.0).abs() < 0.08, "mean {mean} variance {var}");
        assert!((c[0] - (-0.5f64).exp()).abs() < 0.08, "corr at 30 min {}", c[0]);
        assert!(c[1].abs() < 0.08, "corr at 75 min {}", c[1]);
        assert!(c[2] > 0.98, "corr at 1 min {}", c[2]);
        // a field constant in time
        let f = field(3, 20_000.0, 2000.0, None);
        assert_eq!(f.nt, 1);
        assert_eq!(f.value(1234.0, 5678.0, 0.0), f.value(1234.0, 5678.0, 95.0));
    }

    #[test]
    fn smooth_deterministic_clamped_and_independent_of_duration() {
        let f = field(5, 25_000.0, 2000.0, Some((30.0, 120.0)));
        assert_eq!((f.nx, f.spacing_m, f.nt), (101, 250.0, 25));
        let mut worst: f64 = 0.0;
        for i in 0..200 {
            let (x, y) = (100.0 + 120.0 * i as f64, 24_000.0 - 110.0 * i as f64);
            worst = worst.max((f.value(x, y, 10.0) - f.value(x + 20.0, y - 20.0, 10.3)).abs());
        }
        // |∇Z| ~ 1/ℓ: 28 m and 0.3 min apart change Z by about 0.02, never by 0.2
        assert!(worst < 0.2, "largest jump over 28 m: {worst}");
        // same seed: same table; longer run: same values where both are defined
        let g = field(5, 25_000.0, 2000.0, Some((30.0, 600.0)));
        assert_eq!(g.nt, 121);
        for &(x, y, t) in &[(0.0, 0.0, 0.0), (7_777.0, 12_345.0, 44.4), (25_000.0, 25_000.0, 120.0)] {
            assert_eq!(f.value(x, y, t), g.value(x, y, t));
        }
        assert_eq!(f, field(5, 25_000.0, 2000.0, Some((30.0, 120.0))));
        assert_ne!(f.values, field(6, 25_000.0, 2000.0, Some((30.0, 120.0))).values);
        // clamped outside the domain and the duration
        assert_eq!(f.value(-500.0, 3000.0, 10.0), f.value(0.0, 3000.0, 10.0));
        assert_eq!(f.value(30_000.0, 3000.0, 10.0), f.value(25_000.0, 3000.0, 10.0));
        assert_eq!(f.value(100.0, 100.0, 500.0), f.value(100.0, 100.0, 120.0));
        assert_eq!(f.value(100.0, 100.0, -5.0), f.value(100.0, 100.0, 0.0));
        assert!(f.value(f64::NAN, 100.0, 0.0).is_finite());
    }

    #[test]
    fn table_size_is_capped() {
        // 1000 km, ℓ = 10 km: 513 nodes a side; a week: slices capped
        let f = field(1, 1_000_000.0, 10_000.0, Some((30.0, 10_080.0)));
        assert!(f.nx <= MAX_AXIS_NODES);
        assert!(f.values.len() <= MAX_TABLE_NODES, "{}", f.values.len());
        assert!(f.nt >= 2);
        assert!(f.value(500_000.0, 500_000.0, 10_080.0).is_finite());
        // the paper's domain: 101² nodes a slice, 411 slices of 5 min reach 2050 min
        let g = field(1, 25_000.0, 2000.0, Some((30.0, 10_080.0)));
        assert_eq!((g.nx, g.nt), (101, 411));
        assert_eq!(g.value(1000.0, 1000.0, 3000.0), g.value(1000.0, 1000.0, 2050.0));
        assert_ne!(g.value(1000.0, 1000.0, 2050.0), g.value(1000.0, 1000.0, 2000.0));
    }

    #[test]
    fn thread_count_does_not_change_the_table() {
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let a = one.install(|| field(9, 25_000.0, 2000.0, Some((30.0, 120.0))));
        let four = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
        let b = four.install(|| field(9, 25_000.0, 2000.0, Some((30.0, 120.0))));
        assert_eq!(a, b);
    }

    #[test]
    fn scenario_d_has_mean_one_factors_and_the_asked_spreads() {
        let p = VaryingErrorParams::default();
        let truth = FireInputs::uniform(40.0, 2.0, 1.0);
        let (mut n, mut ratio, mut ln, mut ln2, mut u_ratio, mut th2, mut th) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for seed in 0..400 {
            let h = spatially_varying_historical(&truth, seed, 10_000.0, 60.0, &p);
            for i in 0..64 {
                let (x, y, t) = spread(seed, i, 9000.0);
                let s = h.sample(x, y, t);
                let q = s.ros_m_per_min / 40.0;
                n += 1.0;
                ratio += q;
                ln += q.ln();
                ln2 += q.ln() * q.ln();
                u_ratio += s.wind_speed_m_per_s / 2.0;
                let off = (s.wind_toward_rad - 1.0).to_degrees();
                th += off;
                th2 += off * off;
            }
        }
        let (ratio, u_ratio, ln_mean) = (ratio / n, u_ratio / n, ln / n);
        let ln_sd = (ln2 / n - ln_mean * ln_mean).sqrt();
        let th_sd = (th2 / n - (th / n).powi(2)).sqrt();
        assert!((ratio - 1.0).abs() < 0.03, "E[R_hist/R_true] {ratio}");
        assert!((u_ratio - 1.0).abs() < 0.03, "E[U_hist/U_true] {u_ratio}");
        assert!((ln_mean + 0.045).abs() < 0.03, "E ln ratio {ln_mean} (−σ²/2 = −0.045)");
        assert!((ln_sd - 0.3).abs() < 0.03, "sd of ln ratio {ln_sd}");
        assert!((th_sd - 20.0).abs() < 2.0, "sd of the θ offset {th_sd}°");
        assert!((th / n).abs() < 2.0, "mean θ offset {}", th / n);
    }

    #[test]
    fn scenario_d_is_deterministic_and_seeded() {
        let p = VaryingErrorParams::default();
        let truth = FireInputs::uniform(40.0, 2.0, 1.0);
        let a = spatially_varying_historical(&truth, 7, 25_000.0, 120.0, &p);
        let b = spatially_varying_historical(&truth, 7, 25_000.0, 120.0, &p);
        let c = spatially_varying_historical(&truth, 8, 25_000.0, 120.0, &p);
        let pts = [(1000.0, 2000.0, 0.0), (12_000.0, 9_000.0, 47.0), (24_000.0, 100.0, 110.0)];
        for &(x, y, t) in &pts {
            assert_eq!(a.sample(x, y, t), b.sample(x, y, t));
            assert_ne!(a.sample(x, y, t), c.sample(x, y, t));
        }
        // R and U errors are independent fields, θ's varies in time, R's does not
        let s0 = a.sample(12_000.0, 9_000.0, 0.0);
        let s1 = a.sample(12_000.0, 9_000.0, 60.0);
        assert_ne!(s0.ros_m_per_min / 40.0, s0.wind_speed_m_per_s / 2.0);
        assert_eq!(s0.ros_m_per_min, s1.ros_m_per_min);
        assert_ne!(s0.wind_toward_rad, s1.wind_toward_rad);
    }
}
