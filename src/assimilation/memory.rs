//! How long a learned parameter stays true after the UAVs stop looking: the parameters of an
//! assimilated ensemble carried into a forecast relax toward their prior, each kind on its own
//! time scale.
//!
//! What the loop learned is an error of the historical fields *now*. An error of the fuels
//! (the R factors) is a property of the ground and persists; an error of the weather forecast
//! (wind speed and direction offsets) is not: when the wind turns, the offset learned before
//! the turn is as likely wrong as right. A forecast that froze the offsets would carry a stale
//! correction, confidently. So in a forecast each parameter x follows an Ornstein–Uhlenbeck
//! process toward the prior (mean μ, σ):
//!
//!   x(t + Δ) = μ + a (x(t) − μ) + σ √(1 − a²) ξ,   a = exp(−Δ/τ),
//!
//! exact for any Δ; ξ is a standard normal (for the lattice nodes, white noise smoothed as the
//! prior is, so the new spread has the prior's spatial correlation). A prior draw stays a prior
//! draw; a learned value forgets its correction with memory τ, and the spread grows back to the
//! prior's. τ = ∞ keeps the learned value (R's default, except in a continuation of the loop:
//! [`CONTINUATION_ROS_MEMORY_MIN`]).

use crate::assimilation::parameters::{
    LatticeLayout, MemberParameters, ParameterPrior, Smoother, FIRST_NODE, LN_ROS, WIND_DIR, WIND_SPEED,
};
use crate::ensemble::rng::{streams, CounterRng};
use rayon::prelude::*;

/// Memory of each kind of parameter, min (∞: never forgets).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ParameterMemory {
    /// Of the R factors (global and lattice).
    #[serde(serialize_with = "finite_or_null")]
    pub ros_min: f64,
    /// Of the wind speed and direction offsets (global and lattice).
    #[serde(serialize_with = "finite_or_null")]
    pub wind_min: f64,
}

/// The R factors' memory when a forecast continues a monitoring run's assimilated ensemble, min.
/// Not forever there: the loop learns how small the local R error is (its lattice narrows to a
/// tenth in Table I's A, B and C), and a continuation that kept that spread was too sure of
/// itself when the wind turned. 60 min was the better of ∞, 60 and 30 on development seeds 5, 6
/// and 8 (docs/assimilation.md). Fresh members (`forecast --observe`) keep ∞: their R is a
/// prior draw their fronts must stay correlated with.
pub const CONTINUATION_ROS_MEMORY_MIN: f64 = 60.0;

/// The wind offsets' memory when a forecast continues a landscape loop's assimilated ensemble,
/// min. There the truth's wind is a steady (or streamed) wind with gusts, and the historical a
/// forecast of it biased for the whole run (Table I's A, B, C; D's direction error alone
/// changes, every 30 min): what the loop learned of the bias holds in the hour after. 120 beat
/// the paper's 30 in every scenario (A, B, C, D on the demo, 60-min loops, +60 min, a steady
/// wind and a stream that changes twice; ∞ was better still in A, B and C but worse in D;
/// docs/monitor-landscape.md, *The wind's memory after a landscape loop*).
pub const LANDSCAPE_CONTINUATION_WIND_MEMORY_MIN: f64 = 120.0;

impl Default for ParameterMemory {
    fn default() -> Self {
        // a wind-forecast error decorrelates within the hour (the paper's winds are re-drawn every
        // 10 min and change regime every 30 min). 30 min since the forecast redraws a stale
        // offset at a turn (assimilation::turns): the memory no longer has to do that job, and
        // 30 beat 15 and 60 on the development seeds (15 had been the best before the redraw;
        // docs/assimilation.md). Fuels do not change during a forecast (but see
        // CONTINUATION_ROS_MEMORY_MIN).
        Self { ros_min: f64::INFINITY, wind_min: 30.0 }
    }
}

impl ParameterMemory {
    /// Nothing relaxes.
    pub fn forever() -> Self {
        Self { ros_min: f64::INFINITY, wind_min: f64::INFINITY }
    }

    pub fn is_forever(&self) -> bool {
        self.ros_min.is_infinite() && self.wind_min.is_infinite()
    }
}

fn finite_or_null<S: serde::Serializer>(v: &f64, s: S) -> std::result::Result<S::Ok, S::Error> {
    match v.is_finite() {
        true => s.serialize_f64(*v),
        false => s.serialize_none(),
    }
}

/// The relaxation of an ensemble's parameters (holds the prior's smoother, built once).
pub struct Relaxation {
    prior: ParameterPrior,
    memory: ParameterMemory,
    layout: LatticeLayout,
    smoother: Option<Smoother>,
    seed: u64,
    /// Relaxations done (keys the random draws).
    count: u64,
}

impl Relaxation {
    /// For parameters on `layout` drawn from `prior`; draws keyed by `seed`.
    pub fn new(prior: ParameterPrior, memory: ParameterMemory, params: &MemberParameters, seed: u64) -> Self {
        let smoother = params.local.then(|| Smoother::new(&params.layout, prior.correlation_m));
        Self { prior, memory, layout: params.layout, smoother, seed, count: 0 }
    }

    /// The prior the parameters relax toward.
    pub fn prior(&self) -> ParameterPrior {
        self.prior
    }

    /// Relax every member's parameters over `dt_min` (the same draws for any thread count).
    pub fn relax(&mut self, params: &mut MemberParameters, dt_min: f64) {
        if !(dt_min > 0.0) || self.memory.is_forever() {
            return;
        }
        let keep = |tau: f64| if tau.is_finite() && tau > 0.0 { (-dt_min / tau).exp() } else { 1.0 };
        let (a_ros, a_wind) = (keep(self.memory.ros_min), keep(self.memory.wind_min));
        let p = self.prior;
        let sd = [p.ros_log_std, p.wind_speed_std_m_per_s, p.wind_dir_std_deg.to_radians()];
        self.apply(params, [a_ros, a_wind, a_wind], [a_ros, a_wind, a_wind], sd);
    }

    /// Forget the global direction and/or speed offset at once: every member draws it afresh
    /// from N(0, sd²), `direction` in radians and `speed` in m/s (None: kept), as at a turn of the
    /// wind that the loop's error jumped at before ([`crate::assimilation::turns`]; sd is the
    /// regime error's spread the loop's jumps measured, or the prior's). What jumped is what the
    /// shift test moved, the global offset; the lattices hold the error of the place and keep
    /// relaxing on their memory, and the R factors keep theirs.
    pub fn forget_wind(&mut self, params: &mut MemberParameters, direction: Option<f64>, speed: Option<f64>) {
        if direction.is_none() && speed.is_none() {
            return;
        }
        let p = self.prior;
        let forget = |x: Option<f64>| if x.is_some() { 0.0 } else { 1.0 };
        let sd = [
            p.ros_log_std,
            speed.unwrap_or(p.wind_speed_std_m_per_s),
            direction.unwrap_or(p.wind_dir_std_deg.to_radians()),
        ];
        self.apply(params, [1.0, forget(direction), forget(speed)], [1.0; 3], sd);
    }

    /// x ← μ + a (x − μ) + σ √(1 − a²) ξ with a = `a[0]` for the R factors, `a[1]` for the
    /// direction offsets and `a[2]` for the speed offsets (1: unchanged), globally and on the
    /// lattices; the global offsets' σ are `sd` (ln R, m/s, radians).
    fn apply(&mut self, params: &mut MemberParameters, a: [f64; 3], a_lattice: [f64; 3], sd: [f64; 3]) {
        let [a_ros, a_dir, a_speed] = a;
        let [sd_ros, sd_speed, sd_dir] = sd;
        let [l_ros, l_dir, l_speed] = a_lattice;
        let p = self.prior;
        let (ros_mu, node_mu) = (-0.5 * p.ros_log_std.powi(2), -0.5 * p.local_log_std.powi(2));
        let k = if params.local { self.layout.nodes() } else { 0 };
        let params_channels = params.channels();
        let key = self.seed ^ self.count.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.count += 1;
        let smoother = self.smoother.as_ref();
        params.states.par_iter_mut().enumerate().for_each(|(m, s)| {
            let mut r = CounterRng::new(key, m as u64, streams::FORECAST_MEMORY);
            let ou = |x: &mut f64, mu: f64, sd: f64, a: f64, z: f64| {
                if a < 1.0 {
                    *x = mu + a * (*x - mu) + sd * (1.0 - a * a).sqrt() * z;
                }
            };
            let z = [r.normal(), r.normal(), r.normal()];
            ou(&mut s[LN_ROS], ros_mu, sd_ros, a_ros, z[0]);
            ou(&mut s[WIND_SPEED], 0.0, sd_speed, a_speed, z[1]);
            ou(&mut s[WIND_DIR], 0.0, sd_dir, a_dir, z[2]);
            if let Some(sm) = smoother {
                let speed_mu = -0.5 * p.local_speed_log_std.powi(2);
                let channels = [
                    (FIRST_NODE, node_mu, p.local_log_std, l_ros),
                    (FIRST_NODE + k, 0.0, p.local_dir_std_deg.to_radians(), l_dir),
                    (FIRST_NODE + 2 * k, speed_mu, p.local_speed_log_std, l_speed),
                ];
                for &(first, mu, sd, a) in &channels[..params_channels] {
                    let white: Vec<f64> = (0..k).map(|_| r.normal()).collect();
                    if a < 1.0 {
                        for (x, z) in s[first..first + k].iter_mut().zip(sm.apply(&white)) {
                            ou(x, mu, sd, a, z);
                        }
                    }
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assimilation::ensrf::mean_and_sd;

    fn learned(members: usize) -> MemberParameters {
        // a confident ensemble far from the prior: R ×2, +2 m/s, +60°, every node +0.5 / +20°
        let mut p = MemberParameters::draw(&ParameterPrior::default(), 6_000.0, 3, members);
        for s in &mut p.states {
            s[LN_ROS] = 2f64.ln();
            s[WIND_SPEED] = 2.0;
            s[WIND_DIR] = 60f64.to_radians();
            let k = (s.len() - FIRST_NODE) / 3;
            s[FIRST_NODE..FIRST_NODE + k].iter_mut().for_each(|v| *v = 0.5);
            s[FIRST_NODE + k..FIRST_NODE + 2 * k].iter_mut().for_each(|v| *v = 20f64.to_radians());
            s[FIRST_NODE + 2 * k..].iter_mut().for_each(|v| *v = 0.4);
        }
        p
    }

    #[test]
    fn winds_forget_on_their_time_scale_and_fuels_keep() {
        let prior = ParameterPrior::default();
        let mut p = learned(2000);
        let memory = ParameterMemory { wind_min: 30.0, ..ParameterMemory::default() };
        let mut r = Relaxation::new(prior, memory, &p, 7);
        // 30 min in 5-min steps with τ_wind = 30 min: the offsets keep e^−1 of their value
        for _ in 0..6 {
            r.relax(&mut p, 5.0);
        }
        let (mean, sd) = mean_and_sd(&p.states);
        let e = (-1f64).exp();
        assert!((mean[WIND_SPEED] - 2.0 * e).abs() < 0.05, "du {}", mean[WIND_SPEED]);
        assert!((mean[WIND_DIR].to_degrees() - 60.0 * e).abs() < 1.5, "dθ {}", mean[WIND_DIR].to_degrees());
        let want_sd = 0.5 * (1.0 - e * e).sqrt();
        assert!((sd[WIND_SPEED] - want_sd).abs() < 0.03, "spread regrows: {} vs {want_sd}", sd[WIND_SPEED]);
        // R (τ = ∞) untouched, to the bit
        assert!(p.states.iter().all(|s| s[LN_ROS] == 2f64.ln() && s[FIRST_NODE] == 0.5));
        let k = (p.states[0].len() - FIRST_NODE) / 3;
        let node = FIRST_NODE + k + k / 2;
        assert!((mean[node].to_degrees() - 20.0 * e).abs() < 1.5, "δ {}", mean[node].to_degrees());
        // the speed lattice is weather too: ln V relaxes toward its prior mean −σ²/2
        let v = p.speed_node(k / 2);
        let mu = -0.5 * 0.3f64.powi(2);
        assert!((mean[v] - (mu + (0.4 - mu) * e)).abs() < 0.02, "ln V {}", mean[v]);
        assert!((sd[v] - 0.3 * (1.0 - e * e).sqrt()).abs() < 0.02, "ln V spread {}", sd[v]);
    }

    #[test]
    fn a_turn_redraws_the_forgotten_global_offset_from_the_prior_and_leaves_the_rest() {
        let prior = ParameterPrior::default();
        let mut p = learned(3000);
        let before = p.clone();
        // τ = ∞ everywhere: only the turn changes anything
        let mut r = Relaxation::new(prior, ParameterMemory::forever(), &p, 3);
        r.forget_wind(&mut p, Some(prior.wind_dir_std_deg.to_radians()), None);
        let (mean, sd) = mean_and_sd(&p.states);
        assert!(mean[WIND_DIR].to_degrees().abs() < 1.0, "dθ {}", mean[WIND_DIR].to_degrees());
        assert!((sd[WIND_DIR].to_degrees() - prior.wind_dir_std_deg).abs() < 0.8, "σ {}", sd[WIND_DIR].to_degrees());
        // the speed offset, the R factors and every lattice (the place's error) are untouched,
        // to the bit
        for (a, b) in p.states.iter().zip(&before.states) {
            assert_eq!(a[WIND_SPEED], b[WIND_SPEED]);
            assert_eq!(a[LN_ROS], b[LN_ROS]);
            assert_eq!(a[FIRST_NODE..], b[FIRST_NODE..]);
        }
        // the speed too; nothing to forget is a no-op
        r.forget_wind(&mut p, None, Some(prior.wind_speed_std_m_per_s));
        let (mean, sd) = mean_and_sd(&p.states);
        assert!(mean[WIND_SPEED].abs() < 0.05, "du {}", mean[WIND_SPEED]);
        assert!((sd[WIND_SPEED] - prior.wind_speed_std_m_per_s).abs() < 0.03, "σ {}", sd[WIND_SPEED]);
        assert!(p.states.iter().zip(&before.states).all(|(a, b)| a[FIRST_NODE..] == b[FIRST_NODE..]));
        let now = p.clone();
        r.forget_wind(&mut p, None, None);
        assert_eq!(p.states, now.states);
        // a spread of its own: the regime error's the loop measured (B's jump of 11°: 7.8°)
        r.forget_wind(&mut p, Some(7.8f64.to_radians()), None);
        let (mean, sd) = mean_and_sd(&p.states);
        assert!(
            mean[WIND_DIR].to_degrees().abs() < 0.5 && (sd[WIND_DIR].to_degrees() - 7.8).abs() < 0.4,
            "{}",
            sd[WIND_DIR].to_degrees()
        );
    }

    #[test]
    fn a_prior_draw_stays_a_prior_draw() {
        let prior = ParameterPrior::default();
        let mut p = MemberParameters::draw(&prior, 6_000.0, 11, 3000);
        let memory = ParameterMemory { ros_min: 20.0, wind_min: 20.0 };
        let mut r = Relaxation::new(prior, memory, &p, 1);
        for _ in 0..10 {
            r.relax(&mut p, 7.0);
        }
        let (mean, sd) = mean_and_sd(&p.states);
        assert!((sd[LN_ROS] - 0.3).abs() < 0.02 && (mean[LN_ROS] + 0.045).abs() < 0.02);
        assert!((sd[WIND_DIR].to_degrees() - 15.0).abs() < 0.8);
        let centre = FIRST_NODE + (p.layout.nodes() / 2);
        assert!((sd[centre] - 0.3).abs() < 0.02, "node σ {}", sd[centre]);
        // neighbouring nodes stay correlated as the prior's (1 km apart, ℓ = 2 km: e^−1/8)
        let c = p.states.iter().map(|s| (s[centre] - mean[centre]) * (s[centre + 1] - mean[centre + 1])).sum::<f64>()
            / (p.states.len() as f64 - 1.0)
            / (sd[centre] * sd[centre + 1]);
        assert!((c - (-0.125f64).exp()).abs() < 0.06, "correlation {c}");
    }

    #[test]
    fn forever_changes_nothing_and_draws_do_not_depend_on_threads() {
        let prior = ParameterPrior::default();
        let p0 = learned(40);
        let mut p = p0.clone();
        Relaxation::new(prior, ParameterMemory::forever(), &p, 3).relax(&mut p, 60.0);
        assert_eq!(p, p0);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let mut q = p0.clone();
            pool.install(|| {
                let mut r = Relaxation::new(prior, ParameterMemory::default(), &q, 3);
                r.relax(&mut q, 5.0);
                r.relax(&mut q, 5.0);
            });
            q
        };
        assert_eq!(run(1), run(3));
        assert_ne!(run(1), p0);
    }
}
