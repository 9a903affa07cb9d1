//! Per-member perturbations of the inputs, drawn from the counter-based RNG keyed by
//! (seed, member), so every backend draws the same members.
//!
//! - R multiplier: log-normal, ln f ~ N(−σ²/2, σ²) with σ = `ros_log_std` (mean 1, never < 0).
//! - Wind speed offset: N(0, `wind_speed_std_m_per_s`), added to U (U floored at 0).
//! - Wind direction offset: N(0, `wind_dir_std_deg`), added to θ (toward, clockwise).
//! - Optional spatially correlated R noise: i.i.d. log-normal factors (log σ = `noise_log_std`,
//!   mean 1) at the nodes of a lattice of spacing `noise_length_m`, bilinear in between, so the
//!   noise decorrelates over about one spacing. Off when `noise_log_std` is 0.
//!
//! Member 0 is always the unperturbed control run when `control_member` is set.

use crate::ensemble::kernel::layout::{Member32, NoiseLattice};
use crate::ensemble::rng::{streams, CounterRng};
use serde::{Deserialize, Serialize};

/// How members are perturbed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PerturbationSpec {
    /// σ of ln(R factor).
    pub ros_log_std: f64,
    /// σ of the wind speed offset, m/s.
    pub wind_speed_std_m_per_s: f64,
    /// σ of the wind direction offset, degrees.
    pub wind_dir_std_deg: f64,
    /// σ of ln(correlated R factor) at the lattice nodes; 0 turns the noise off.
    pub noise_log_std: f64,
    /// Lattice spacing of the correlated noise, m.
    pub noise_length_m: f64,
    /// Member 0 unperturbed.
    pub control_member: bool,
}

impl Default for PerturbationSpec {
    fn default() -> Self {
        Self {
            ros_log_std: 0.2,
            wind_speed_std_m_per_s: 0.5,
            wind_dir_std_deg: 10.0,
            noise_log_std: 0.1,
            noise_length_m: 2000.0,
            control_member: false,
        }
    }
}

impl PerturbationSpec {
    /// No perturbation at all: every member is the control run.
    pub fn none() -> Self {
        Self {
            ros_log_std: 0.0,
            wind_speed_std_m_per_s: 0.0,
            wind_dir_std_deg: 0.0,
            noise_log_std: 0.0,
            noise_length_m: 2000.0,
            control_member: false,
        }
    }

    /// Problems with the spec, each naming its CLI flag.
    pub fn problems(&self) -> Vec<(&'static str, String)> {
        let mut p = Vec::new();
        let mut nonneg = |flag: &'static str, v: f64| {
            if !(v.is_finite() && v >= 0.0) {
                p.push((flag, format!("must be a finite number ≥ 0 (got {v})")));
            }
        };
        nonneg("--ros-log-std", self.ros_log_std);
        nonneg("--wind-speed-std", self.wind_speed_std_m_per_s);
        nonneg("--wind-dir-std-deg", self.wind_dir_std_deg);
        nonneg("--noise-log-std", self.noise_log_std);
        if !(self.noise_length_m.is_finite() && self.noise_length_m > 0.0) {
            p.push(("--noise-length-m", format!("must be > 0 (got {})", self.noise_length_m)));
        }
        p
    }
}

/// The scalar perturbation of one member, in f64 (what was drawn) and as the GPU struct.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemberDraw {
    pub ros_factor: f64,
    pub wind_speed_add_m_per_s: f64,
    pub wind_dir_add_rad: f64,
}

impl MemberDraw {
    /// The f32 struct the kernels read.
    pub fn to_gpu(&self) -> Member32 {
        let (s, c) = self.wind_dir_add_rad.sin_cos();
        Member32 {
            ros_factor: self.ros_factor as f32,
            wind_speed_add_m_per_s: self.wind_speed_add_m_per_s as f32,
            dir_sin: s as f32,
            dir_cos: c as f32,
        }
    }
}

/// Draw member `m`'s scalar perturbation.
pub fn draw_member(spec: &PerturbationSpec, seed: u64, m: u64) -> MemberDraw {
    if spec.control_member && m == 0 {
        return MemberDraw { ros_factor: 1.0, wind_speed_add_m_per_s: 0.0, wind_dir_add_rad: 0.0 };
    }
    let mut r = CounterRng::new(seed, m, streams::SCALARS);
    let (z1, z2, z3) = (r.normal(), r.normal(), r.normal());
    let s = spec.ros_log_std;
    MemberDraw {
        ros_factor: (s * z1 - 0.5 * s * s).exp(),
        wind_speed_add_m_per_s: spec.wind_speed_std_m_per_s * z2,
        wind_dir_add_rad: spec.wind_dir_std_deg.to_radians() * z3,
    }
}

/// Draw the correlated-noise lattice of all members over the box `[x0, x0 + w] × [y0, y0 + h]`
/// (local frame, m); `None` when the noise is off.
pub fn draw_noise(
    spec: &PerturbationSpec,
    seed: u64,
    members: usize,
    x0_m: f64,
    y0_m: f64,
    width_m: f64,
    height_m: f64,
) -> Option<NoiseLattice> {
    if spec.noise_log_std <= 0.0 {
        return None;
    }
    let l = spec.noise_length_m;
    let nx = ((width_m / l).ceil() as usize + 1).max(2);
    let ny = ((height_m / l).ceil() as usize + 1).max(2);
    let s = spec.noise_log_std;
    let mut factors = Vec::with_capacity(members * nx * ny);
    for m in 0..members as u64 {
        let control = spec.control_member && m == 0;
        let mut r = CounterRng::new(seed, m, streams::NOISE);
        for _ in 0..nx * ny {
            let z = r.normal();
            factors.push(if control { 1.0 } else { (s * z - 0.5 * s * s).exp() as f32 });
        }
    }
    Some(NoiseLattice {
        nx: nx as u32,
        ny: ny as u32,
        x0_m: x0_m as f32,
        y0_m: y0_m as f32,
        spacing_m: l as f32,
        channels: 1,
        factors,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_spec_gives_identity_members() {
        let s = PerturbationSpec::none();
        for m in 0..10 {
            assert_eq!(draw_member(&s, 5, m).to_gpu(), Member32::IDENTITY);
        }
        assert!(draw_noise(&s, 5, 10, 0.0, 0.0, 1e4, 1e4).is_none());
    }

    #[test]
    fn draws_follow_their_distributions() {
        let s = PerturbationSpec {
            ros_log_std: 0.3,
            wind_speed_std_m_per_s: 0.7,
            wind_dir_std_deg: 12.0,
            ..Default::default()
        };
        let n = 40_000u64;
        let d: Vec<MemberDraw> = (0..n).map(|m| draw_member(&s, 11, m)).collect();
        let mean = |f: &dyn Fn(&MemberDraw) -> f64| d.iter().map(f).sum::<f64>() / n as f64;
        let ln_mean = mean(&|x| x.ros_factor.ln());
        let ln_var = mean(&|x| (x.ros_factor.ln() - ln_mean).powi(2));
        assert!((mean(&|x| x.ros_factor) - 1.0).abs() < 0.01, "R factor mean 1");
        assert!((ln_mean + 0.045).abs() < 0.01 && (ln_var.sqrt() - 0.3).abs() < 0.01);
        let du_var = mean(&|x| x.wind_speed_add_m_per_s.powi(2));
        assert!(mean(&|x| x.wind_speed_add_m_per_s).abs() < 0.015 && (du_var.sqrt() - 0.7).abs() < 0.015);
        let dth_sd = mean(&|x| x.wind_dir_add_rad.powi(2)).sqrt().to_degrees();
        assert!((dth_sd - 12.0).abs() < 0.25, "{dth_sd}");
        // members are independent: correlation of R factor and wind offset near 0
        let c = mean(&|x| (x.ros_factor.ln() - ln_mean) * x.wind_speed_add_m_per_s) / (0.3 * 0.7);
        assert!(c.abs() < 0.03, "{c}");
    }

    #[test]
    fn noise_lattice_has_unit_mean_and_right_spread() {
        let s = PerturbationSpec { noise_log_std: 0.2, noise_length_m: 1000.0, ..Default::default() };
        let n = draw_noise(&s, 3, 200, 0.0, 0.0, 10_000.0, 5_000.0).unwrap();
        assert_eq!((n.nx, n.ny), (11, 6));
        assert_eq!(n.factors.len(), 200 * 66);
        let mean = n.factors.iter().map(|&f| f as f64).sum::<f64>() / n.factors.len() as f64;
        let lsd = (n.factors.iter().map(|&f| (f as f64).ln().powi(2)).sum::<f64>() / n.factors.len() as f64
            - (-0.02f64).powi(2))
        .sqrt();
        assert!((mean - 1.0).abs() < 0.01 && (lsd - 0.2).abs() < 0.01, "{mean} {lsd}");
    }

    #[test]
    fn control_member_is_unperturbed() {
        let s = PerturbationSpec { control_member: true, ..Default::default() };
        assert_eq!(draw_member(&s, 1, 0).to_gpu(), Member32::IDENTITY);
        assert_ne!(draw_member(&s, 1, 1).to_gpu(), Member32::IDENTITY);
        let n = draw_noise(&s, 1, 2, 0.0, 0.0, 5000.0, 5000.0).unwrap();
        let per = (n.nx * n.ny) as usize;
        assert!(n.factors[..per].iter().all(|&f| f == 1.0));
    }
}
