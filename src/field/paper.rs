//! The paper's seeded random fields (Table I).
//!
//! - R: a random cell partition of the domain ([`CellPartition`]) with 4–12 cuts along each axis
//!   (so 25–169 cells); μ_R drawn per run uniformly in (0, `ros_mean_max`] (paper: 120 m/min);
//!   each cell N(μ_R, 0.1 μ_R), clamped at 0. Constant in time.
//! - U: N(2, 0.2) m/s at the nodes of a `wind_lattice_m` lattice (default 2.5 km), bilinear in
//!   between, constant in time.
//! - θ: μ_θ(t) + N(0, π/36) at the same lattice nodes, re-drawn every `wind_redraw_min`
//!   (default 10 min), bilinear in space: a wind that varies smoothly over kilometres and
//!   shifts with the paper's schedule μ_θ = π/4, 19π/12, 5π/12, 5π/36 at 0, 30, 60, 90 min.
//!   The paper does not say how often or over what cells the wind is re-drawn; this is our choice.
//!
//! Every draw comes from ChaCha8 seeded by the run's seed, so the same seed gives the same fields.

use super::{CellPartition, FireInputs, Lattice, Schedule};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

/// Settings of the paper's random fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PaperFieldParams {
    /// Upper bound of μ_R, m/min (paper: 0–120).
    pub ros_mean_max_m_per_min: f64,
    /// If set, μ_R is this value instead of a random draw, m/min.
    pub ros_mean_m_per_min: Option<f64>,
    /// σ_R / μ_R (paper: 0.1).
    pub ros_rel_std: f64,
    /// Range of the number of cuts along each axis.
    pub cuts_min: usize,
    pub cuts_max: usize,
    /// Mean and σ of wind speed, m/s (paper: 2, 0.2).
    pub wind_speed_mean_m_per_s: f64,
    pub wind_speed_std_m_per_s: f64,
    /// σ of wind direction, degrees (paper: π/36 = 5°).
    pub wind_dir_std_deg: f64,
    /// Spacing of the wind lattice, m.
    pub wind_lattice_m: f64,
    /// How often the wind direction is re-drawn, min.
    pub wind_redraw_min: f64,
}

impl Default for PaperFieldParams {
    fn default() -> Self {
        Self {
            ros_mean_max_m_per_min: 120.0,
            ros_mean_m_per_min: None,
            ros_rel_std: 0.1,
            cuts_min: 4,
            cuts_max: 12,
            wind_speed_mean_m_per_s: 2.0,
            wind_speed_std_m_per_s: 0.2,
            wind_dir_std_deg: 5.0,
            wind_lattice_m: 2500.0,
            wind_redraw_min: 10.0,
        }
    }
}

/// The paper's mean wind direction μ_θ(t), radians toward, clockwise from north.
pub fn paper_mean_wind_toward_rad(t_min: f64) -> f64 {
    if t_min < 30.0 {
        PI / 4.0
    } else if t_min < 60.0 {
        19.0 * PI / 12.0
    } else if t_min < 90.0 {
        5.0 * PI / 12.0
    } else {
        5.0 * PI / 36.0
    }
}

/// The true fields of one run and the μ_R that was drawn.
#[derive(Debug, Clone)]
pub struct PaperFields {
    pub inputs: FireInputs,
    pub ros_mean_m_per_min: f64,
}

/// Draw the paper's true fields for a run.
pub fn generate(seed: u64, domain_m: f64, duration_min: f64, p: &PaperFieldParams) -> PaperFields {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mu_r = match p.ros_mean_m_per_min {
        Some(m) => m,
        None => p.ros_mean_max_m_per_min * (1.0 - rng.random::<f64>()), // (0, max]
    };
    let cuts = |rng: &mut ChaCha8Rng| {
        let k = rng.random_range(p.cuts_min..=p.cuts_max.max(p.cuts_min));
        let mut c: Vec<f64> = (0..k).map(|_| rng.random::<f64>() * domain_m).collect();
        c.sort_by(f64::total_cmp);
        c
    };
    let x_cuts_m = cuts(&mut rng);
    let y_cuts_m = cuts(&mut rng);
    let ncell = (x_cuts_m.len() + 1) * (y_cuts_m.len() + 1);
    let nr = Normal::new(mu_r, (p.ros_rel_std * mu_r).max(0.0)).expect("finite σ");
    let values = (0..ncell).map(|_| nr.sample(&mut rng).max(0.0)).collect();
    let ros = CellPartition { x_cuts_m, y_cuts_m, values };

    let n = (domain_m / p.wind_lattice_m).ceil() as usize + 1;
    let nu = Normal::new(p.wind_speed_mean_m_per_s, p.wind_speed_std_m_per_s.max(0.0)).expect("finite σ");
    let speed = Lattice {
        nx: n,
        ny: n,
        spacing_m: p.wind_lattice_m,
        values: (0..n * n).map(|_| nu.sample(&mut rng).max(0.0)).collect(),
    };

    let nd = Normal::new(0.0, p.wind_dir_std_deg.to_radians().max(0.0)).expect("finite σ");
    let mut periods: Vec<(f64, Arc<dyn super::Field>)> = Vec::new();
    let mut t = 0.0;
    let redraw = if p.wind_redraw_min > 0.0 { p.wind_redraw_min } else { f64::INFINITY };
    while t <= duration_min.max(0.0) + 1e-9 {
        let mu = paper_mean_wind_toward_rad(t);
        // Draw the period's nodes; a period straddling a change of μ_θ starts at the change.
        let field = Lattice {
            nx: n,
            ny: n,
            spacing_m: p.wind_lattice_m,
            values: (0..n * n).map(|_| mu + nd.sample(&mut rng)).collect(),
        };
        periods.push((t, Arc::new(field)));
        let next = t + redraw;
        // align period starts to the schedule's change times so μ_θ switches exactly at 30/60/90
        let change = [30.0, 60.0, 90.0].into_iter().find(|&c| c > t && c < next);
        t = change.unwrap_or(next);
        if !t.is_finite() {
            break;
        }
    }
    PaperFields {
        inputs: FireInputs {
            ros_m_per_min: Arc::new(ros),
            wind_speed_m_per_s: Arc::new(speed),
            wind_toward_rad: Arc::new(Schedule { periods }),
        },
        ros_mean_m_per_min: mu_r,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_fields() {
        let p = PaperFieldParams::default();
        let a = generate(7, 25_000.0, 120.0, &p);
        let b = generate(7, 25_000.0, 120.0, &p);
        let c = generate(8, 25_000.0, 120.0, &p);
        for &(x, y, t) in &[(10_000.0, 10_000.0, 0.0), (3_000.0, 20_000.0, 45.0), (24_000.0, 1.0, 100.0)] {
            assert_eq!(a.inputs.sample(x, y, t), b.inputs.sample(x, y, t));
        }
        assert_ne!(a.ros_mean_m_per_min, c.ros_mean_m_per_min);
        assert!(a.ros_mean_m_per_min > 0.0 && a.ros_mean_m_per_min <= 120.0);
    }

    #[test]
    fn wind_follows_the_schedule() {
        let p = PaperFieldParams::default();
        let f = generate(3, 25_000.0, 120.0, &p);
        for (t, mu) in [(10.0, PI / 4.0), (45.0, 19.0 * PI / 12.0), (75.0, 5.0 * PI / 12.0), (110.0, 5.0 * PI / 36.0)] {
            let th = f.inputs.sample(12_000.0, 9_000.0, t).wind_toward_rad;
            assert!((th - mu).abs() < 4.0 * 5f64.to_radians(), "t={t}: {th} vs {mu}");
        }
    }
}
