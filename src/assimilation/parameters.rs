//! The spread parameters an assimilating ensemble learns, member by member:
//!
//! - `ln f`: the log of a global R multiplier;
//! - `du`: a wind speed offset, m/s (added to U);
//! - `dθ`: a wind direction offset, rad (added to θ);
//! - `ln L_k`: the log of a local R multiplier at the nodes of a lattice over the domain
//!   (bilinear between nodes, as the ensemble kernel's noise lattice), so that one look corrects
//!   the ground near it and not the far side of the fire;
//! - `δ_k`: a local wind-direction offset (rad) at the same nodes (the kernel lattice's second
//!   channel), for historical winds whose direction error varies in space (scenario D);
//! - `ln V_k`: the log of a local wind-speed multiplier at the same nodes (the kernel lattice's
//!   third channel), for historical winds whose speed error varies in space (scenario D again:
//!   a global `du` learned from one place is wrong 2 km away).
//!
//! The state vector of a member is `[ln f, du, dθ, ln L_0 … ln L_{K−1}, δ_0 … δ_{K−1},
//! ln V_0 … ln V_{K−1}]` (the `ln V` block only with a speed lattice: prior
//! `local_speed_log_std` > 0; state files written before it existed have none); R at a point is
//! R_historical · f · L(x, y), U is U_historical · V(x, y) + du and θ is
//! θ_historical + dθ + δ(x, y). The prior: independent normals for the three globals; for the
//! lattice, white noise smoothed by a Gaussian kernel and renormalised per node, so the prior
//! field has unit-σ-scaled Gaussian covariance exp(−r²/2ℓ²) of correlation length ℓ — a look at
//! one place informs the nodes within about ℓ of it, through the ensemble's own covariance.

use crate::ensemble::kernel::layout::{Member32, NoiseLattice};
use crate::ensemble::rng::{streams, CounterRng};
use crate::field::gaussian::{FieldProduct, FieldSum};
use crate::field::{Field, FireInputs, Lattice, Uniform};
use crate::math::Point;
use rayon::prelude::*;
use std::sync::Arc;

/// The kinds of a member's state components: a log factor (`ln f`, `ln L_k`, `ln V_k`), a
/// wind-speed offset (`du`, m/s) or an angle (`dθ`, `δ_k`, rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ComponentKind {
    LnFactor,
    SpeedOffset,
    Angle,
}

/// Index of `ln f`, `du`, `dθ` in the state; the lattice follows.
pub const LN_ROS: usize = 0;
pub const WIND_SPEED: usize = 1;
pub const WIND_DIR: usize = 2;
pub const FIRST_NODE: usize = 3;

/// The prior of the parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ParameterPrior {
    /// σ of ln f.
    pub ros_log_std: f64,
    /// σ of du, m/s.
    pub wind_speed_std_m_per_s: f64,
    /// σ of dθ, degrees.
    pub wind_dir_std_deg: f64,
    /// σ of ln L at a node (0 with `local_dir_std_deg` 0: no lattice).
    pub local_log_std: f64,
    /// σ of the local direction offset δ at a node, degrees.
    pub local_dir_std_deg: f64,
    /// σ of ln V (the local wind-speed multiplier) at a node; 0: no speed lattice.
    pub local_speed_log_std: f64,
    /// Node spacing of the lattice, m.
    pub lattice_m: f64,
    /// Correlation length ℓ of the prior lattice field, m.
    pub correlation_m: f64,
}

impl Default for ParameterPrior {
    fn default() -> Self {
        Self {
            ros_log_std: 0.3,
            wind_speed_std_m_per_s: 0.5,
            wind_dir_std_deg: 15.0,
            local_log_std: 0.3,
            local_dir_std_deg: 15.0,
            // scenario D's σ of its speed error; A, B, C learn ln V ≈ 0 from the first looks
            local_speed_log_std: 0.3,
            lattice_m: 1000.0,
            correlation_m: 2000.0,
        }
    }
}

impl ParameterPrior {
    /// The prior on a landscape: no R multipliers (there the fuels, the moistures and the wind
    /// make R, and no R is measured that would correct one), the wind's globals and local fields
    /// as they are. The members' moisture factors, which the fronts correct, are kept beside it.
    pub fn on_landscape(self) -> Self {
        Self { ros_log_std: 0.0, local_log_std: 0.0, ..self }
    }
}

/// Where the lattice nodes lie: a regular grid from the domain's (0, 0) corner, covering
/// [0, domain_m]².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticeLayout {
    pub nx: usize,
    pub ny: usize,
    pub spacing_m: f64,
}

impl LatticeLayout {
    /// Nodes every `spacing_m` over [0, domain_m]² (at least 2 × 2; coarser if it would exceed
    /// 128 × 128 nodes).
    pub fn covering(domain_m: f64, spacing_m: f64) -> Self {
        let spacing = spacing_m.max(domain_m / 127.0).max(1.0);
        let n = ((domain_m / spacing).ceil() as usize + 1).max(2);
        Self { nx: n, ny: n, spacing_m: spacing }
    }

    pub fn nodes(&self) -> usize {
        self.nx * self.ny
    }

    /// Absolute position of node k.
    pub fn node(&self, k: usize) -> Point {
        Point::new((k % self.nx) as f64 * self.spacing_m, (k / self.nx) as f64 * self.spacing_m)
    }

    /// The four nodes around p with their bilinear weights (clamped at the edges, as the
    /// kernel's noise lattice).
    pub fn weights(&self, p: Point) -> [(usize, f64); 4] {
        let gx = (p.x / self.spacing_m).clamp(0.0, (self.nx - 1) as f64);
        let gy = (p.y / self.spacing_m).clamp(0.0, (self.ny - 1) as f64);
        let ix = (gx.floor() as usize).min(self.nx - 2);
        let iy = (gy.floor() as usize).min(self.ny - 2);
        let (tx, ty) = (gx - ix as f64, gy - iy as f64);
        let k = iy * self.nx + ix;
        [
            (k, (1.0 - tx) * (1.0 - ty)),
            (k + 1, tx * (1.0 - ty)),
            (k + self.nx, (1.0 - tx) * ty),
            (k + self.nx + 1, tx * ty),
        ]
    }
}

/// The parameter vectors of all members and the lattice they share.
#[derive(Debug, Clone, PartialEq)]
pub struct MemberParameters {
    pub layout: LatticeLayout,
    /// One state vector per member (see the module docs).
    pub states: Vec<Vec<f64>>,
    /// The lattice is on (`local_log_std`, `local_dir_std_deg` or `local_speed_log_std` > 0):
    /// K R nodes and K direction nodes follow the globals.
    pub local: bool,
    /// With the lattice, K wind-speed nodes follow the direction nodes.
    pub speed: bool,
}

impl MemberParameters {
    /// Draw `members` state vectors from the prior, keyed by (seed, member): the same members
    /// for any thread count or backend.
    pub fn draw(prior: &ParameterPrior, domain_m: f64, seed: u64, members: usize) -> Self {
        let speed = prior.local_speed_log_std > 0.0;
        let local = prior.local_log_std > 0.0 || prior.local_dir_std_deg > 0.0 || speed;
        let layout = LatticeLayout::covering(domain_m, prior.lattice_m);
        let k = if local { layout.nodes() } else { 0 };
        let smoother = local.then(|| Smoother::new(&layout, prior.correlation_m));
        let states = (0..members as u64)
            .map(|m| {
                let mut r = CounterRng::new(seed, m, streams::ASSIMILATION_PRIOR);
                let mut s = Vec::with_capacity(FIRST_NODE + k);
                s.push(prior.ros_log_std * r.normal() - 0.5 * prior.ros_log_std.powi(2));
                s.push(prior.wind_speed_std_m_per_s * r.normal());
                s.push(prior.wind_dir_std_deg.to_radians() * r.normal());
                if let Some(sm) = &smoother {
                    let white: Vec<f64> = (0..k).map(|_| r.normal()).collect();
                    let sd = prior.local_log_std;
                    s.extend(sm.apply(&white).into_iter().map(|z| sd * z - 0.5 * sd * sd));
                    let white: Vec<f64> = (0..k).map(|_| r.normal()).collect();
                    let sd = prior.local_dir_std_deg.to_radians();
                    s.extend(sm.apply(&white).into_iter().map(|z| sd * z));
                    if speed {
                        // drawn after the others: the R and direction lattices are the same
                        // draws with or without it
                        let white: Vec<f64> = (0..k).map(|_| r.normal()).collect();
                        let sd = prior.local_speed_log_std;
                        s.extend(sm.apply(&white).into_iter().map(|z| sd * z - 0.5 * sd * sd));
                    }
                }
                s
            })
            .collect();
        Self { layout, states, local, speed }
    }

    /// Values per lattice node in the state: 0 without the lattice, 2 (R, direction) or 3 (and
    /// speed).
    pub fn channels(&self) -> usize {
        match (self.local, self.speed) {
            (false, _) => 0,
            (true, false) => 2,
            (true, true) => 3,
        }
    }

    /// Length of each member's state vector.
    pub fn dims(&self) -> usize {
        FIRST_NODE + self.channels() * self.layout.nodes()
    }

    pub fn members(&self) -> usize {
        self.states.len()
    }

    /// Parameters read back (a monitoring run's state): `None` when the state vectors do not
    /// fit the lattice (each must hold the 3 globals and, with the lattice, 2 or 3 values per
    /// node, all members alike) or hold a non-finite value.
    pub fn from_parts(layout: LatticeLayout, local: bool, states: Vec<Vec<f64>>) -> Option<Self> {
        let k = layout.nx.checked_mul(layout.ny)?;
        let len = states.first()?.len();
        let speed = local && len == FIRST_NODE + 3 * k;
        let want = FIRST_NODE + if local { (2 + speed as usize) * k } else { 0 };
        let ok = layout.nx >= 2
            && layout.ny >= 2
            && layout.spacing_m.is_finite()
            && layout.spacing_m > 0.0
            && !states.is_empty()
            && states.iter().all(|s| s.len() == want && s.iter().all(|v| v.is_finite()));
        ok.then_some(Self { layout, states, local, speed })
    }

    /// What component `d` of a member's state is (see the module docs for the layout).
    pub fn component_kind(&self, d: usize) -> ComponentKind {
        let k = self.layout.nodes();
        match d {
            WIND_SPEED => ComponentKind::SpeedOffset,
            WIND_DIR => ComponentKind::Angle,
            d if d >= FIRST_NODE + k && d < FIRST_NODE + 2 * k => ComponentKind::Angle,
            _ => ComponentKind::LnFactor,
        }
    }

    /// ln of member m's R multiplier at p: ln f + ln L(p), L bilinear between the nodes' L.
    pub fn ln_ros_factor(&self, m: usize, p: Point) -> f64 {
        let s = &self.states[m];
        if !self.local {
            return s[LN_ROS];
        }
        let l: f64 = self.layout.weights(p).iter().map(|&(k, w)| w * s[FIRST_NODE + k].exp()).sum();
        s[LN_ROS] + l.ln()
    }

    /// Index in the state of direction node k.
    pub fn dir_node(&self, k: usize) -> usize {
        FIRST_NODE + self.layout.nodes() + k
    }

    /// Member m's wind-direction offset at p: dθ + δ(p), rad.
    pub fn dir_offset(&self, m: usize, p: Point) -> f64 {
        let s = &self.states[m];
        if !self.local {
            return s[WIND_DIR];
        }
        let k0 = FIRST_NODE + self.layout.nodes();
        s[WIND_DIR] + self.layout.weights(p).iter().map(|&(k, w)| w * s[k0 + k]).sum::<f64>()
    }

    /// Index in the state of speed node k (with a speed lattice).
    pub fn speed_node(&self, k: usize) -> usize {
        FIRST_NODE + 2 * self.layout.nodes() + k
    }

    /// Member m's local wind-speed multiplier at p: V(p), bilinear between the nodes' V (1
    /// without a speed lattice).
    pub fn speed_factor(&self, m: usize, p: Point) -> f64 {
        if !self.speed {
            return 1.0;
        }
        let s = &self.states[m];
        let k0 = FIRST_NODE + 2 * self.layout.nodes();
        self.layout.weights(p).iter().map(|&(k, w)| w * s[k0 + k].exp()).sum()
    }

    /// The kernel's view of member m.
    pub fn member32(&self, m: usize) -> Member32 {
        let s = &self.states[m];
        let (sn, cs) = s[WIND_DIR].sin_cos();
        Member32 {
            ros_factor: s[LN_ROS].exp() as f32,
            wind_speed_add_m_per_s: s[WIND_SPEED] as f32,
            dir_sin: sn as f32,
            dir_cos: cs as f32,
        }
    }

    /// The kernel's noise lattice of all members, in the frame of `origin` (`None` without a
    /// lattice).
    pub fn lattice32(&self, origin: Point) -> Option<NoiseLattice> {
        if !self.local {
            return None;
        }
        let k = self.layout.nodes();
        let channels = self.channels();
        // member by member in parallel (two exponentials per node), collected in member order
        let factors = self
            .states
            .par_iter()
            .flat_map_iter(|s| {
                (0..k).flat_map(move |j| {
                    let speed = if channels == 3 { s[FIRST_NODE + 2 * k + j].exp() as f32 } else { f32::NAN };
                    [s[FIRST_NODE + j].exp() as f32, s[FIRST_NODE + k + j] as f32, speed].into_iter().take(channels)
                })
            })
            .collect();
        Some(NoiseLattice {
            nx: self.layout.nx as u32,
            ny: self.layout.ny as u32,
            x0_m: (-origin.x) as f32,
            y0_m: (-origin.y) as f32,
            spacing_m: self.layout.spacing_m as f32,
            channels: channels as u32,
            factors,
        })
    }

    /// The historical inputs corrected by the ensemble-mean parameters (the mean of each state
    /// component): what one deterministic front on the ensemble's best guess runs on.
    pub fn mean_inputs(&self, historical: &FireInputs) -> FireInputs {
        let (mean, _) = crate::assimilation::ensrf::mean_and_sd(&self.states);
        let k = self.layout.nodes();
        let lattice = |values: Vec<f64>| Lattice {
            nx: self.layout.nx,
            ny: self.layout.ny,
            spacing_m: self.layout.spacing_m,
            values,
        };
        // the globals folded into the lattices (bilinear interpolation is linear in the values)
        let (f, du, dth) = (mean[LN_ROS].exp(), mean[WIND_SPEED], mean[WIND_DIR]);
        let ros_factor: Arc<dyn Field> = match self.local {
            true => Arc::new(lattice(mean[FIRST_NODE..FIRST_NODE + k].iter().map(|v| f * v.exp()).collect())),
            false => Arc::new(Uniform(f)),
        };
        let dir_offset: Arc<dyn Field> = match self.local {
            true => Arc::new(lattice(mean[FIRST_NODE + k..FIRST_NODE + 2 * k].iter().map(|v| dth + v).collect())),
            false => Arc::new(Uniform(dth)),
        };
        let speed: Arc<dyn Field> = match self.speed {
            true => Arc::new(FieldProduct {
                inner: historical.wind_speed_m_per_s.clone(),
                factor: Arc::new(lattice(mean[FIRST_NODE + 2 * k..].iter().map(|v| v.exp()).collect())),
            }),
            false => historical.wind_speed_m_per_s.clone(),
        };
        FireInputs {
            ros_m_per_min: Arc::new(FieldProduct { inner: historical.ros_m_per_min.clone(), factor: ros_factor }),
            wind_speed_m_per_s: Arc::new(FieldSum { inner: speed, offset: Arc::new(Uniform(du)) }),
            wind_toward_rad: Arc::new(FieldSum { inner: historical.wind_toward_rad.clone(), offset: dir_offset }),
        }
    }
}

/// Gaussian smoothing of white noise on the lattice, renormalised per node to unit variance.
pub(crate) struct Smoother {
    /// Per node: (neighbour, weight) with Σ weight² = 1.
    taps: Vec<Vec<(usize, f64)>>,
}

impl Smoother {
    pub(crate) fn new(layout: &LatticeLayout, correlation_m: f64) -> Self {
        // white noise ⊛ exp(−r²/2s²) has covariance ∝ exp(−r²/4s²): s = ℓ/√2 gives exp(−r²/2ℓ²)
        let s = (correlation_m / std::f64::consts::SQRT_2).max(1e-9);
        let reach = ((3.0 * s) / layout.spacing_m).ceil() as i64;
        let (nx, ny) = (layout.nx as i64, layout.ny as i64);
        let taps = (0..layout.nodes())
            .map(|k| {
                let (ix, iy) = ((k % layout.nx) as i64, (k / layout.nx) as i64);
                let mut t = Vec::new();
                for jy in (iy - reach).max(0)..=(iy + reach).min(ny - 1) {
                    for jx in (ix - reach).max(0)..=(ix + reach).min(nx - 1) {
                        let d2 = (((jx - ix).pow(2) + (jy - iy).pow(2)) as f64) * layout.spacing_m.powi(2);
                        t.push(((jy * nx + jx) as usize, (-d2 / (2.0 * s * s)).exp()));
                    }
                }
                let norm = t.iter().map(|(_, w)| w * w).sum::<f64>().sqrt();
                t.iter_mut().for_each(|(_, w)| *w /= norm);
                t
            })
            .collect();
        Self { taps }
    }

    pub(crate) fn apply(&self, white: &[f64]) -> Vec<f64> {
        self.taps.iter().map(|t| t.iter().map(|&(j, w)| w * white[j]).sum()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assimilation::ensrf::mean_and_sd;
    use crate::math::pt;

    #[test]
    fn prior_has_the_stated_spread_and_correlation() {
        let prior = ParameterPrior::default();
        let p = MemberParameters::draw(&prior, 10_000.0, 5, 4000);
        assert_eq!(p.layout.nodes(), 11 * 11);
        let (mean, sd) = mean_and_sd(&p.states);
        assert!((sd[LN_ROS] - 0.3).abs() < 0.015 && (mean[LN_ROS] + 0.045).abs() < 0.015);
        assert!((sd[WIND_SPEED] - 0.5).abs() < 0.02 && (sd[WIND_DIR].to_degrees() - 15.0).abs() < 0.6);
        let centre = FIRST_NODE + 5 * 11 + 5;
        assert!((sd[centre] - 0.3).abs() < 0.015, "node σ {}", sd[centre]);
        // correlation of two nodes 2 km apart: exp(−1/2); 5 km apart: exp(−25/8) ≈ 0.04
        let corr = |a: usize, b: usize| {
            let c = p.states.iter().map(|s| (s[a] - mean[a]) * (s[b] - mean[b])).sum::<f64>()
                / (p.states.len() as f64 - 1.0);
            c / (sd[a] * sd[b])
        };
        assert!((corr(centre, centre + 2) - (-0.5f64).exp()).abs() < 0.05, "{}", corr(centre, centre + 2));
        assert!(corr(centre, centre + 5).abs() < 0.08);
        assert!(corr(LN_ROS, centre).abs() < 0.05, "globals independent of the lattice");
        // the direction lattice: its own σ, independent of the R lattice
        let dir = p.dir_node(5 * 11 + 5);
        assert!((sd[dir].to_degrees() - 15.0).abs() < 0.8, "δ σ {}", sd[dir].to_degrees());
        assert!(corr(dir, centre).abs() < 0.05);
        // the speed lattice: its own σ (of ln V, mean −σ²/2 so V has mean 1), independent of both
        let speed = p.speed_node(5 * 11 + 5);
        assert!((sd[speed] - 0.3).abs() < 0.015 && (mean[speed] + 0.045).abs() < 0.015, "ln V σ {}", sd[speed]);
        assert!(corr(speed, centre).abs() < 0.05 && corr(speed, dir).abs() < 0.05);
        assert!((corr(speed, p.speed_node(5 * 11 + 7)) - (-0.5f64).exp()).abs() < 0.05);
        assert_eq!(p.states[0].len(), FIRST_NODE + 3 * 121);
        assert_eq!(p.dims(), FIRST_NODE + 3 * 121);
        // without a speed prior the R and direction lattices are the same draws
        let two = MemberParameters::draw(&ParameterPrior { local_speed_log_std: 0.0, ..prior }, 10_000.0, 5, 50);
        assert!(!two.speed && two.channels() == 2);
        assert!(two.states.iter().zip(&p.states).all(|(a, b)| a[..] == b[..FIRST_NODE + 2 * 121]));
    }

    #[test]
    fn kernel_views_match_the_state() {
        let p = MemberParameters::draw(&ParameterPrior::default(), 5_000.0, 9, 3);
        let origin = pt(1200.0, 800.0);
        let lat = p.lattice32(origin).unwrap();
        for m in 0..3 {
            let q = pt(2345.0, 1717.0);
            let local = [(q.x - origin.x) as f32, (q.y - origin.y) as f32];
            let kernel = crate::ensemble::kernel::cpu::noise_factor(Some(&lat), m as u32, local) as f64
                * p.member32(m).ros_factor as f64;
            assert!((kernel.ln() - p.ln_ros_factor(m, q)).abs() < 1e-5, "member {m}");
            let (sn, cs) = (p.member32(m).dir_sin as f64, p.member32(m).dir_cos as f64);
            let kernel_dir = sn.atan2(cs) + crate::ensemble::kernel::cpu::noise_dir(Some(&lat), m as u32, local) as f64;
            assert!((kernel_dir - p.dir_offset(m, q)).abs() < 1e-5, "member {m} direction");
            let kernel_speed = crate::ensemble::kernel::cpu::noise_speed(Some(&lat), m as u32, local) as f64;
            assert!((kernel_speed - p.speed_factor(m, q)).abs() < 1e-5, "member {m} speed");
            assert!((p.speed_factor(m, q) - 1.0).abs() > 1e-4, "a drawn speed lattice is not 1");
        }
        assert_eq!(lat.channels, 3);
        assert_eq!(lat.factors.len(), 3 * 3 * p.layout.nodes());
        // the mean inputs carry the mean factor
        let hist = FireInputs::uniform(10.0, 2.0, 0.3);
        let f = p.mean_inputs(&hist);
        assert!(f.sample(100.0, 100.0, 0.0).ros_m_per_min > 0.0);
        // and the mean speed: U_hist · V̄(p) + d̄u, V̄ bilinear between the nodes' exp(mean ln V)
        let (mean, _) = mean_and_sd(&p.states);
        let q = pt(2345.0, 1717.0);
        let v: f64 = p.layout.weights(q).iter().map(|&(k, w)| w * mean[p.speed_node(k)].exp()).sum();
        let want = 2.0 * v + mean[WIND_SPEED];
        assert!((f.sample(q.x, q.y, 0.0).wind_speed_m_per_s - want).abs() < 1e-9);
    }
}
