//! The serial ensemble square-root filter (EnSRF, Whitaker & Hamill 2002): observations are
//! assimilated one at a time; each moves the ensemble mean by the Kalman gain times the
//! innovation and shrinks the perturbations by the square-root factor, so the analysis mean and
//! covariance are the Kalman filter's for the ensemble's own (sample) prior — no perturbed
//! observations, hence no sampling noise and no random draws (same answer on every run).
//!
//! Localisation is a weight per state component (Schur product of the gain with a taper such as
//! [`gaspari_cohn`]): 1 for a component the observation may correct fully, 0 for one it must not
//! touch. Inflation by relaxation to the prior spread (RTPS, Whitaker & Hamill 2012) and a floor
//! on each component's spread keep the ensemble from collapsing onto a parameter that can drift
//! (the wind changes; a new place has its own error).

use rayon::prelude::*;

/// One scalar observation of the ensemble state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// The observed value.
    pub value: f64,
    /// Variance of its error (instrument and representativeness), in the value's units².
    pub error_var: f64,
    /// An angle in radians: innovations are wrapped into (−π, π].
    pub angular: bool,
}

/// Wrap an angle difference into (−π, π].
pub fn wrap_angle(d: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let w = d - t * (d / t).round();
    if w <= -std::f64::consts::PI {
        w + t
    } else {
        w
    }
}

/// Gaspari & Cohn's (1999) compactly supported fifth-order taper: 1 at r = 0, 0 for
/// r ≥ 2·`half_width`, close to a Gaussian of that length in between.
pub fn gaspari_cohn(r: f64, half_width: f64) -> f64 {
    if !(half_width > 0.0) {
        return if r == 0.0 { 1.0 } else { 0.0 };
    }
    let z = (r / half_width).abs();
    if z >= 2.0 {
        0.0
    } else if z <= 1.0 {
        -0.25 * z.powi(5) + 0.5 * z.powi(4) + 0.625 * z.powi(3) - 5.0 / 3.0 * z * z + 1.0
    } else {
        z.powi(5) / 12.0 - 0.5 * z.powi(4) + 0.625 * z.powi(3) + 5.0 / 3.0 * z * z - 5.0 * z + 4.0 - 2.0 / (3.0 * z)
    }
}

/// The members' predicted observations about their mean: anomalies, variance and the
/// innovation (observation − mean), both filters' common start.
struct Predicted {
    anomalies: Vec<f64>,
    var_h: f64,
    innovation: f64,
}

impl Predicted {
    /// `None` with fewer than 2 members or a non-finite prediction.
    fn of(predicted: &[f64], obs: &Observation) -> Option<Self> {
        let nf = predicted.len() as f64;
        if predicted.len() < 2 {
            return None;
        }
        // angles relative to the first member, so that a spread across ±π is not torn apart
        let h: Vec<f64> = if obs.angular {
            predicted.iter().map(|&p| predicted[0] + wrap_angle(p - predicted[0])).collect()
        } else {
            predicted.to_vec()
        };
        if h.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let h_mean = h.iter().sum::<f64>() / nf;
        let anomalies: Vec<f64> = h.iter().map(|v| v - h_mean).collect();
        let var_h = anomalies.iter().map(|v| v * v).sum::<f64>() / (nf - 1.0);
        let innovation = if obs.angular { wrap_angle(obs.value - h_mean) } else { obs.value - h_mean };
        Some(Self { anomalies, var_h, innovation })
    }
}

/// Assimilate one observation into `states` (one state vector per member, all the same
/// length). `predicted[m]` is member m's predicted observation H(x_m); `localisation[d]` tapers
/// the update of component d. Returns the innovation (observation − predicted mean), or `None`
/// when nothing could be learned (fewer than 2 members, no predicted spread and no gain, a
/// non-finite value).
pub fn assimilate(states: &mut [Vec<f64>], predicted: &[f64], obs: &Observation, localisation: &[f64]) -> Option<f64> {
    let n = states.len();
    if n < 2 || predicted.len() != n || !obs.value.is_finite() || !(obs.error_var > 0.0) {
        return None;
    }
    let dims = states[0].len();
    if localisation.len() != dims || states.iter().any(|s| s.len() != dims) {
        return None;
    }
    let nf = n as f64;
    let Predicted { anomalies: hp, var_h, innovation } = Predicted::of(predicted, obs)?;
    let denom = var_h + obs.error_var;
    if !(var_h > 0.0) {
        return Some(innovation);
    }
    // square-root factor of the perturbation update
    let alpha = 1.0 / (1.0 + (obs.error_var / denom).sqrt());
    // Per component d the observation may correct (localisation ≠ 0; a localised observation
    // reaches a few of the lattice's nodes): mean, covariance with the predicted observation,
    // gain; computed in passes over the members' rows (cache-friendly; the sums run over members
    // in order, as a per-component loop would, so the result is the same to the bit). The
    // components it may not correct are left as they are.
    let active: Vec<usize> = (0..dims).filter(|&d| localisation[d] != 0.0).collect();
    let mut mean = vec![-0.0f64; active.len()];
    for s in states.iter() {
        for (acc, &d) in mean.iter_mut().zip(&active) {
            *acc += s[d];
        }
    }
    mean.iter_mut().for_each(|v| *v /= nf);
    let mut cov = vec![-0.0f64; active.len()];
    for (s, &p) in states.iter().zip(&hp) {
        for ((acc, &d), &mu) in cov.iter_mut().zip(&active).zip(&mean) {
            *acc += (s[d] - mu) * p;
        }
    }
    let gain: Vec<f64> = active
        .iter()
        .zip(&cov)
        .map(|(&d, &c)| {
            let g = localisation[d] * (c / (nf - 1.0)) / denom;
            if g.is_finite() {
                g
            } else {
                0.0
            }
        })
        .collect();
    // each member's update is its own: in parallel
    states.par_iter_mut().zip(&hp).with_min_len(32).for_each(|(s, &p)| {
        for ((&d, &g), &mu) in active.iter().zip(&gain).zip(&mean) {
            if g == 0.0 {
                continue;
            }
            let new_mean = mu + g * innovation;
            let pert = s[d] - mu - alpha * g * p;
            s[d] = new_mean + pert;
        }
    });
    Some(innovation)
}

/// A measurement that disagrees with the members far beyond their spread says the quantity
/// itself has changed (a wind shift), not that the members were a little off: the filter would
/// take tens of analyses to walk a collapsed ensemble over to it. When the innovation exceeds
/// `sigmas` standard deviations of its expected size (√(var of the prediction + error var)),
/// every member's `component` moves by the innovation and its spread is reopened to at least
/// `min_sd`; `predicted` is updated with it (it must be `component` plus terms that do not
/// depend on it). The update that follows then settles on the measurement. Returns the shift,
/// or `None` when there was none (also with `sigmas` 0 or a non-finite value).
pub fn recentre_on_shift(
    states: &mut [Vec<f64>],
    predicted: &mut [f64],
    obs: &Observation,
    component: usize,
    min_sd: f64,
    sigmas: f64,
) -> Option<f64> {
    let n = states.len();
    if !(sigmas > 0.0) || n < 2 || predicted.len() != n || !obs.value.is_finite() || !(obs.error_var > 0.0) {
        return None;
    }
    if states.iter().any(|s| s.len() <= component) {
        return None;
    }
    let nf = n as f64;
    let Predicted { var_h, innovation: d, .. } = Predicted::of(predicted, obs)?;
    if !(d * d > sigmas * sigmas * (var_h + obs.error_var)) {
        return None;
    }
    let mean = states.iter().map(|s| s[component]).sum::<f64>() / nf;
    let sd = (states.iter().map(|s| (s[component] - mean).powi(2)).sum::<f64>() / (nf - 1.0)).sqrt();
    let k = if sd > 0.0 && sd < min_sd { min_sd / sd } else { 1.0 };
    for (s, p) in states.iter_mut().zip(predicted.iter_mut()) {
        let anomaly = s[component] - mean;
        s[component] = mean + d + k * anomaly;
        *p += d + (k - 1.0) * anomaly;
    }
    Some(d)
}

/// Several recent observations of one quantity (the same parameter seen at different places
/// and minutes) as one: the mean of their values and of each member's predictions, with the
/// error variance of a mean of independent errors (Σ error var / k²). A change too small for
/// one measurement to reveal beside its error (a wind that turned by 12° measured to 5°) is
/// plain in the mean of a dozen; [`recentre_on_shift`] tests it as it tests one. Angles are
/// averaged relative to member 0's prediction of each, so a spread across ±π is not torn
/// apart. `predicted[i][m]` is member m's prediction of `obs[i]`. `None` with no observation,
/// fewer than 2 members, ragged predictions or a non-finite value.
pub fn window_mean(predicted: &[Vec<f64>], obs: &[Observation]) -> Option<(Vec<f64>, Observation)> {
    let k = obs.len();
    let n = predicted.first().map_or(0, Vec::len);
    if k == 0 || predicted.len() != k || n < 2 || predicted.iter().any(|p| p.len() != n) {
        return None;
    }
    let angular = obs[0].angular;
    let (mut mean_pred, mut value, mut error_var) = (vec![0.0; n], 0.0, 0.0);
    for (p, o) in predicted.iter().zip(obs) {
        if !o.value.is_finite() || !(o.error_var > 0.0) || p.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let base = p[0];
        let rel = |v: f64| if angular { base + wrap_angle(v - base) } else { v };
        for (acc, &v) in mean_pred.iter_mut().zip(p) {
            *acc += rel(v);
        }
        value += rel(o.value);
        error_var += o.error_var;
    }
    let kf = k as f64;
    mean_pred.iter_mut().for_each(|v| *v /= kf);
    Some((mean_pred, Observation { value: value / kf, error_var: error_var / (kf * kf), angular }))
}

/// Components per parallel task of [`mean_and_sd`].
const MEAN_SD_BLOCK: usize = 256;

/// Per-component sample mean and standard deviation.
pub fn mean_and_sd(states: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let n = states.len();
    let dims = states.first().map_or(0, Vec::len);
    let mut mean = vec![0.0; dims];
    let mut sd = vec![0.0; dims];
    if n == 0 {
        return (mean, sd);
    }
    // blocks of components in parallel, each summed over the members in their order: the
    // same bits as one pass for any thread count
    mean.par_chunks_mut(MEAN_SD_BLOCK).zip(sd.par_chunks_mut(MEAN_SD_BLOCK)).enumerate().for_each(|(b, (mean, sd))| {
        let start = b * MEAN_SD_BLOCK;
        // a short row adds what it has, as a zip over the whole row would
        fn block(s: &[f64], start: usize) -> &[f64] {
            &s[start.min(s.len())..(start + MEAN_SD_BLOCK).min(s.len())]
        }
        for s in states {
            for (m, v) in mean.iter_mut().zip(block(s, start)) {
                *m += v;
            }
        }
        mean.iter_mut().for_each(|m| *m /= n as f64);
        if n > 1 {
            for s in states {
                for ((q, v), m) in sd.iter_mut().zip(block(s, start)).zip(mean.iter()) {
                    *q += (v - m) * (v - m);
                }
            }
            sd.iter_mut().for_each(|q| *q = (*q / (n as f64 - 1.0)).sqrt());
        }
    });
    (mean, sd)
}

/// Inflation after an analysis: each component's perturbations are scaled so that its spread
/// is `rtps`·prior + (1 − `rtps`)·posterior (relaxation to prior spread), and at least
/// `floor_sd[d]`.
pub fn inflate(states: &mut [Vec<f64>], prior_sd: &[f64], rtps: f64, floor_sd: &[f64]) {
    let (mean, sd) = mean_and_sd(states);
    for d in 0..mean.len() {
        let post = sd[d];
        if !(post > 0.0) {
            continue;
        }
        let relaxed = rtps * prior_sd[d] + (1.0 - rtps) * post;
        let target = relaxed.max(floor_sd.get(d).copied().unwrap_or(0.0));
        let k = target / post;
        if k.is_finite() && k != 1.0 {
            for s in states.iter_mut() {
                s[d] = mean[d] + k * (s[d] - mean[d]);
            }
        }
    }
}

/// Multiplicative inflation (g > 1) or deflation (g < 1) of every dimension's anomalies about
/// the ensemble mean, each dimension's standard deviation kept inside [min_sd, max_sd] where the
/// scaling would take it out (a dimension already outside is not pushed further out). Returns
/// whether anything changed.
pub fn scale_anomalies(states: &mut [Vec<f64>], g: f64, min_sd: &[f64], max_sd: &[f64]) -> bool {
    if !(g.is_finite() && g > 0.0) || g == 1.0 {
        return false;
    }
    let (mean, sd) = mean_and_sd(states);
    let mut changed = false;
    for d in 0..mean.len() {
        let now = sd[d];
        if !(now > 0.0) {
            continue;
        }
        let lo = min_sd.get(d).copied().unwrap_or(0.0);
        let hi = max_sd.get(d).copied().unwrap_or(f64::INFINITY);
        let k = if g < 1.0 { g.max((lo / now).min(1.0)) } else { g.min((hi / now).max(1.0)) };
        if k.is_finite() && k != 1.0 {
            for s in states.iter_mut() {
                s[d] = mean[d] + k * (s[d] - mean[d]);
            }
            changed = true;
        }
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ensemble(values: &[[f64; 2]]) -> Vec<Vec<f64>> {
        values.iter().map(|v| v.to_vec()).collect()
    }

    #[test]
    fn scalar_update_is_the_kalman_filter_of_the_sample_prior() {
        // members with a known sample mean and variance, H = first component
        let xs: Vec<f64> = (0..40).map(|i| ((i as f64) * 0.37).sin() * 2.0 + 1.0).collect();
        let mut st: Vec<Vec<f64>> = xs.iter().map(|&x| vec![x, 3.0 * x]).collect();
        let (m0, s0) = mean_and_sd(&st);
        let (pb, r, y) = (s0[0] * s0[0], 0.5, 4.0);
        let pred: Vec<f64> = st.iter().map(|s| s[0]).collect();
        let inn = assimilate(&mut st, &pred, &Observation { value: y, error_var: r, angular: false }, &[1.0, 1.0]);
        assert!((inn.unwrap() - (y - m0[0])).abs() < 1e-12);
        let (m1, s1) = mean_and_sd(&st);
        let k = pb / (pb + r);
        assert!((m1[0] - (m0[0] + k * (y - m0[0]))).abs() < 1e-12, "{} vs {}", m1[0], m0[0] + k * (y - m0[0]));
        assert!((s1[0] * s1[0] - (1.0 - k) * pb).abs() < 1e-12, "posterior variance");
        // the second component is perfectly correlated: it moves by 3× as much
        assert!((m1[1] - (m0[1] + 3.0 * k * (y - m0[0]))).abs() < 1e-11);
        assert!((s1[1] - 3.0 * s1[0]).abs() < 1e-11);
    }

    #[test]
    fn zero_localisation_leaves_a_component_alone() {
        let mut st = ensemble(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]);
        let before: Vec<f64> = st.iter().map(|s| s[1]).collect();
        let pred: Vec<f64> = st.iter().map(|s| s[0]).collect();
        assimilate(&mut st, &pred, &Observation { value: 10.0, error_var: 1.0, angular: false }, &[1.0, 0.0]);
        assert_eq!(st.iter().map(|s| s[1]).collect::<Vec<_>>(), before);
        assert!(st[0][0] > 0.0, "the observed component moved");
    }

    #[test]
    fn angles_are_innovated_the_short_way_round() {
        let d = 1f64.to_radians();
        let mut st: Vec<Vec<f64>> = (0..8).map(|i| vec![179f64.to_radians() + (i as f64 - 3.5) * d]).collect();
        let pred: Vec<f64> = st.iter().map(|s| s[0]).collect();
        let obs = Observation { value: -179f64.to_radians(), error_var: 1e-9, angular: true };
        let inn = assimilate(&mut st, &pred, &obs, &[1.0]).unwrap();
        assert!((inn.to_degrees() - 2.0).abs() < 1e-6, "{}", inn.to_degrees());
        let (m, _) = mean_and_sd(&st);
        assert!((wrap_angle(m[0] - obs.value)).abs() < 1e-3);
    }

    #[test]
    fn inflation_relaxes_to_prior_spread_and_keeps_the_floor() {
        let mut st = ensemble(&[[0.0, 10.0], [1.0, 10.1], [2.0, 10.2]]);
        inflate(&mut st, &[2.0, 1.0], 0.5, &[0.0, 0.5]);
        let (m, s) = mean_and_sd(&st);
        assert!((m[0] - 1.0).abs() < 1e-12 && (s[0] - 1.5).abs() < 1e-12, "{s:?}");
        assert!((m[1] - 10.1).abs() < 1e-12 && (s[1] - 0.55).abs() < 1e-12, "{s:?}");
        let mut st = ensemble(&[[0.0, 10.0], [1.0, 10.1], [2.0, 10.2]]);
        inflate(&mut st, &[2.0, 0.1], 0.0, &[0.0, 0.5]);
        assert!((mean_and_sd(&st).1[1] - 0.5).abs() < 1e-12, "floor");
    }

    #[test]
    fn gaspari_cohn_is_a_taper() {
        assert_eq!(gaspari_cohn(0.0, 1.0), 1.0);
        assert!(gaspari_cohn(2.0, 1.0).abs() < 1e-12 && gaspari_cohn(5.0, 1.0) == 0.0);
        assert!((gaspari_cohn(1.0, 1.0) - 0.2083333333).abs() < 1e-6);
        let mut last = 1.0;
        for i in 1..40 {
            let v = gaspari_cohn(i as f64 * 0.05, 1.0);
            assert!(v <= last && v >= 0.0);
            last = v;
        }
    }

    #[test]
    fn scaling_anomalies_keeps_the_mean_and_respects_the_bounds() {
        let mut st: Vec<Vec<f64>> =
            (0..50).map(|i| vec![(i as f64 * 0.7).sin() + 2.0, (i as f64 * 1.3).cos()]).collect();
        let (m0, sd0) = mean_and_sd(&st);
        // deflate by half, the second dimension may not fall below 0.8 of its sd
        let changed = scale_anomalies(&mut st, 0.5, &[0.0, 0.8 * sd0[1]], &[f64::INFINITY; 2]);
        assert!(changed);
        let (m1, sd1) = mean_and_sd(&st);
        for d in 0..2 {
            assert!((m1[d] - m0[d]).abs() < 1e-12, "the mean moved");
        }
        assert!((sd1[0] / sd0[0] - 0.5).abs() < 1e-12);
        assert!((sd1[1] / sd0[1] - 0.8).abs() < 1e-12);
        // inflate by 3 with a cap at 2× the first sd: capped; the second is free
        let (_, base) = mean_and_sd(&st);
        scale_anomalies(&mut st, 3.0, &[0.0; 2], &[2.0 * base[0], f64::INFINITY]);
        let (_, sd2) = mean_and_sd(&st);
        assert!((sd2[0] / base[0] - 2.0).abs() < 1e-12);
        assert!((sd2[1] / base[1] - 3.0).abs() < 1e-12);
        // a dimension already below its floor is not deflated further, nor raised
        let (_, before) = mean_and_sd(&st);
        scale_anomalies(&mut st, 0.5, &[10.0 * before[0], 0.0], &[f64::INFINITY; 2]);
        let (_, after) = mean_and_sd(&st);
        assert!((after[0] - before[0]).abs() < 1e-12);
        assert!((after[1] / before[1] - 0.5).abs() < 1e-12);
        // no change for g = 1 or a bad g
        assert!(!scale_anomalies(&mut st, 1.0, &[], &[]));
        assert!(!scale_anomalies(&mut st, f64::NAN, &[], &[]));
        assert!(!scale_anomalies(&mut st, -2.0, &[], &[]));
    }

    #[test]
    fn a_window_of_measurements_reveals_a_shift_no_single_one_does() {
        // members' direction offsets collapsed near 0 (sd 1°), measured to 5°; the truth moved
        // by 12°: 2.3 σ for one measurement, 5.4 σ for the mean of twelve
        let deg = std::f64::consts::PI / 180.0;
        let members: Vec<f64> = (0..64).map(|i| ((i as f64) * 0.71).sin() * 1.4 * deg).collect();
        let err = (5.0 * deg).powi(2);
        let truth = 12.0 * deg;
        let noise = [2.0, -3.0, 1.0, 4.0, -1.0, 0.5, -4.5, 3.0, -2.0, 1.5, 0.0, -0.5];
        let obs: Vec<Observation> =
            noise.iter().map(|e| Observation { value: truth + e * deg, error_var: err, angular: true }).collect();
        let predicted: Vec<Vec<f64>> = obs.iter().map(|_| members.clone()).collect();
        let mut states: Vec<Vec<f64>> = members.iter().map(|&v| vec![v]).collect();
        for o in &obs {
            let mut p = members.clone();
            assert!(recentre_on_shift(&mut states.clone(), &mut p, o, 0, 0.26, 4.0).is_none(), "one alone");
        }
        let (mut p, mean) = window_mean(&predicted, &obs).unwrap();
        assert!((mean.error_var - err / 12.0).abs() < 1e-15);
        assert!((mean.value - (truth + noise.iter().sum::<f64>() / 12.0 * deg)).abs() < 1e-12);
        let d = recentre_on_shift(&mut states, &mut p, &mean, 0, 0.26, 4.0).expect("the mean of twelve");
        assert!((d - 12.0 * deg).abs() < 1.0 * deg, "shift {}°", d / deg);
        // across ±π: the same window just under π and just over −π
        let near_pi: Vec<Observation> = [-0.02, 0.02]
            .iter()
            .map(|&e| Observation { value: wrap_angle(std::f64::consts::PI + e), error_var: err, angular: true })
            .collect();
        let pred =
            vec![vec![wrap_angle(std::f64::consts::PI - 0.01); 4], vec![wrap_angle(std::f64::consts::PI + 0.01); 4]];
        let (p, m) = window_mean(&pred, &near_pi).unwrap();
        let d = wrap_angle(m.value - p[0]);
        assert!(d.abs() < 1e-9, "no tear across ±π: {d}");
        // ragged or empty windows give nothing
        assert!(window_mean(&[], &[]).is_none());
        assert!(window_mean(&[vec![0.0, 1.0], vec![0.0]], &obs[..2]).is_none());
    }

    #[test]
    fn a_measurement_far_outside_the_spread_recentres_the_members() {
        // 64 members at dθ ≈ 0.10 ± 0.01 rad, and a measurement of 1.0 (a wind shift)
        let mut states: Vec<Vec<f64>> = (0..64).map(|m| vec![0.1 + 0.01 * ((m % 8) as f64 - 3.5) / 2.3, 5.0]).collect();
        let mut predicted: Vec<f64> = states.iter().map(|s| s[0] + 0.2).collect();
        let obs = Observation { value: 1.2, error_var: 0.01, angular: true };
        let d = recentre_on_shift(&mut states, &mut predicted, &obs, 0, 0.26, 4.0).unwrap();
        assert!((d - 0.9).abs() < 1e-9, "{d}");
        let (mean, sd) = mean_and_sd(&states);
        assert!((mean[0] - 1.0).abs() < 1e-9 && (sd[0] - 0.26).abs() < 1e-9, "{mean:?} {sd:?}");
        assert_eq!(mean[1], 5.0, "the other components stay");
        for (s, p) in states.iter().zip(&predicted) {
            assert!((p - (s[0] + 0.2)).abs() < 1e-12, "the predictions follow the shift");
        }
        // now the measurement is inside the spread: no second shift
        assert!(recentre_on_shift(&mut states, &mut predicted, &obs, 0, 0.26, 4.0).is_none());
        // across ±π: a measurement just past π from members just under it is no shift
        let mut states: Vec<Vec<f64>> = (0..8).map(|m| vec![3.1 + 0.001 * m as f64]).collect();
        let mut predicted: Vec<f64> = states.iter().map(|s| s[0]).collect();
        let near = Observation { value: -3.13, error_var: 0.0025, angular: true };
        assert!(recentre_on_shift(&mut states, &mut predicted, &near, 0, 0.26, 4.0).is_none());
        assert!(recentre_on_shift(&mut states, &mut predicted, &obs, 0, 0.26, 0.0).is_none(), "0: off");
    }
}
