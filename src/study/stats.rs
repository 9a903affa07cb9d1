//! Sample statistics for the summaries: mean, sample standard deviation, and the Student-t
//! 95 % confidence interval of the mean, `mean ± t(0.975, n−1) · s / √n`.
//!
//! The t quantile is found by bisection on the t distribution's CDF, written with the
//! regularised incomplete beta function (continued fraction, Lentz's method; Numerical Recipes
//! §6.4), so it is exact to ~1e-12 for any n and needs no table. Every sum runs in the order
//! the values are given, so the same values give the same bits.

/// Mean, sample std and t-based 95 % CI of a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleStats {
    pub n: usize,
    pub mean: f64,
    /// Sample standard deviation (n − 1 in the denominator); `None` for n < 2.
    pub std: Option<f64>,
    /// Half-width of the 95 % CI of the mean; `None` for n < 2.
    pub ci95_half: Option<f64>,
}

impl SampleStats {
    /// Statistics of `values` (in the given order). An empty sample has mean NaN.
    ///
    /// ```
    /// use firefront::study::stats::SampleStats;
    /// let s = SampleStats::of(&[1.0, 2.0, 3.0]);
    /// assert_eq!(s.mean, 2.0);
    /// assert_eq!(s.std, Some(1.0));
    /// assert!((s.ci95_half.unwrap() - 4.302652729911275 / 3f64.sqrt()).abs() < 1e-9);
    /// ```
    pub fn of(values: &[f64]) -> Self {
        let n = values.len();
        let mean = if n == 0 { f64::NAN } else { values.iter().sum::<f64>() / n as f64 };
        if n < 2 {
            return Self { n, mean, std: None, ci95_half: None };
        }
        let ss: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
        let std = (ss / (n - 1) as f64).sqrt();
        let half = t_quantile(0.975, (n - 1) as f64) * std / (n as f64).sqrt();
        Self { n, mean, std: Some(std), ci95_half: Some(half) }
    }

    pub fn ci95_low(&self) -> Option<f64> {
        self.ci95_half.map(|h| self.mean - h)
    }
    pub fn ci95_high(&self) -> Option<f64> {
        self.ci95_half.map(|h| self.mean + h)
    }
}

/// Difference of the means of two independent samples, `mean(a) − mean(b)`, and the half-width
/// of its Welch 95 % CI (Welch–Satterthwaite degrees of freedom); `None` half-width for n < 2.
pub fn welch_diff(a: &[f64], b: &[f64]) -> (f64, Option<f64>) {
    let (sa, sb) = (SampleStats::of(a), SampleStats::of(b));
    let diff = sa.mean - sb.mean;
    let (Some(da), Some(db)) = (sa.std, sb.std) else { return (diff, None) };
    let (va, vb) = (da * da / sa.n as f64, db * db / sb.n as f64);
    let se2 = va + vb;
    if se2 <= 0.0 {
        return (diff, Some(0.0));
    }
    let df = se2 * se2 / (va * va / (sa.n - 1) as f64 + vb * vb / (sb.n - 1) as f64);
    (diff, Some(t_quantile(0.975, df) * se2.sqrt()))
}

/// Least-squares slope and intercept of y on x (`None` when x has no spread).
pub fn linear_fit(xs: &[f64], ys: &[f64]) -> Option<(f64, f64)> {
    let n = xs.len().min(ys.len());
    if n < 2 {
        return None;
    }
    let mx = xs[..n].iter().sum::<f64>() / n as f64;
    let my = ys[..n].iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for i in 0..n {
        sxy += (xs[i] - mx) * (ys[i] - my);
        sxx += (xs[i] - mx) * (xs[i] - mx);
    }
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    Some((slope, my - slope * mx))
}

/// Quantile `p` (0.5 < p < 1) of Student's t distribution with `df` degrees of freedom.
pub fn t_quantile(p: f64, df: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    while t_cdf(hi, df) < p && hi < 1e12 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if t_cdf(mid, df) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-13 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// CDF of Student's t at `t` with `df` degrees of freedom.
pub fn t_cdf(t: f64, df: f64) -> f64 {
    let x = df / (df + t * t);
    let tail = 0.5 * incomplete_beta(0.5 * df, 0.5, x);
    if t >= 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// Regularised incomplete beta function I_x(a, b).
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_cf(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_cf(b, a, 1.0 - x) / b
    }
}

/// Continued fraction of the incomplete beta function (modified Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, n = 9; ~1e-15 relative).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_tables() {
        for (df, q) in [
            (1.0, 12.706204736),
            (2.0, 4.302652730),
            (5.0, 2.570581836),
            (10.0, 2.228138852),
            (49.0, 2.009575237),
            (249.0, 1.969536868),
        ] {
            let got = t_quantile(0.975, df);
            assert!((got - q).abs() < 1e-7, "df {df}: {got} vs {q}");
        }
        assert!((t_quantile(0.975, 1e7) - 1.959963985).abs() < 1e-6);
    }

    #[test]
    fn small_samples() {
        let s = SampleStats::of(&[4.0]);
        assert_eq!((s.n, s.mean, s.std, s.ci95_half), (1, 4.0, None, None));
        assert!(SampleStats::of(&[]).mean.is_nan());
    }

    #[test]
    fn fit() {
        let (m, c) = linear_fit(&[0.0, 1.0, 2.0], &[1.0, 3.0, 5.0]).unwrap();
        assert!((m - 2.0).abs() < 1e-12 && (c - 1.0).abs() < 1e-12);
        assert!(linear_fit(&[1.0, 1.0], &[0.0, 2.0]).is_none());
    }
}
