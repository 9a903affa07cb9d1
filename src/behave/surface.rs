//! Rothermel's (1972) surface fire spread model with Albini's (1976) changes, as BehavePlus
//! computes it (Andrews 2018, RMRS-GTR-371): fuel bed intermediates, reaction intensity, no-wind
//! no-slope rate, wind and slope factors combined as vectors, the wind limit, the fire ellipse
//! (firefront's length-to-breadth curve), Byram's fireline intensity and flame length.
//!
//! Split for the landscape engine: [`SurfaceFuelbed::new`] does everything that depends only on
//! the fuel model and the moistures (a few hundred flops, once per cell and weather period);
//! [`SurfaceFuelbed::spread`] adds wind and slope (a few `powf`s, per vertex).
//!
//! Internals are in Rothermel's units (lb, ft, Btu, min); inputs and outputs are metric, converted
//! in `units.rs`. Directions: wind FROM, degrees clockwise from north; aspect is the direction the
//! slope faces (downslope); the output direction is where the head goes TO.
//!
//! Out of scope: spotting, FARSITE's point-ignition acceleration (fires here are at their
//! steady-state rate), dead-fuel moisture conditioning (moistures are inputs).

use super::fuel_models::FuelModel;
use super::units;
use crate::fire::ellipse::{head_to_back, length_to_breadth, DEFAULT_LB_MAX};

/// Oven-dry particle density, lb/ft³ (Rothermel 1972).
const PARTICLE_DENSITY_LB_FT3: f64 = 32.0;
/// Total mineral content, fraction.
const TOTAL_MINERAL: f64 = 0.0555;
/// Effective (silica-free) mineral content, fraction.
const EFFECTIVE_MINERAL: f64 = 0.01;
/// SAV of the 10-h and 100-h classes, 1/ft (Rothermel 1972, all standard models).
const SAV_10H_PER_FT: f64 = 109.0;
const SAV_100H_PER_FT: f64 = 30.0;

/// Fuel moistures, percent of oven-dry weight.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuelMoisture {
    pub m1h_pct: f64,
    pub m10h_pct: f64,
    pub m100h_pct: f64,
    pub herb_pct: f64,
    pub woody_pct: f64,
}

/// Options of the surface model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceOptions {
    /// Cap the effective wind at 0.9 × reaction intensity (ft/min with I_R in Btu/ft²/min), as
    /// BehavePlus does by default (Rothermel 1972; Andrews 2018).
    pub wind_limit: bool,
    /// Cap of the length-to-breadth ratio (FARSITE: 8).
    pub lb_max: f64,
}

impl Default for SurfaceOptions {
    fn default() -> Self {
        Self { wind_limit: true, lb_max: DEFAULT_LB_MAX }
    }
}

/// Wind and terrain at one place and time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SiteInputs {
    /// Midflame wind speed, m/s.
    pub wind_midflame_m_per_s: f64,
    /// Where the wind comes FROM, degrees clockwise from north.
    pub wind_from_deg: f64,
    /// Slope, percent (rise/run × 100).
    pub slope_pct: f64,
    /// Direction the slope faces (downslope), degrees clockwise from north.
    pub aspect_deg: f64,
}

/// Surface fire behaviour at the head, metric.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct SurfaceFire {
    pub ros_head_m_per_min: f64,
    /// Half-width growth rate of the ellipse, (head + back) / (2 L/W), as BehavePlus.
    pub ros_flank_m_per_min: f64,
    /// head / HB, as `fire::ellipse`.
    pub ros_back_m_per_min: f64,
    /// Where the head goes TO, degrees clockwise from north, in [0, 360).
    pub direction_max_spread_deg: f64,
    pub effective_wind_midflame_m_per_s: f64,
    pub length_to_breadth: f64,
    pub fireline_intensity_kw_per_m: f64,
    pub flame_length_m: f64,
    pub heat_per_unit_area_kj_per_m2: f64,
    pub reaction_intensity_kw_per_m2: f64,
    /// The effective wind was capped by the wind limit.
    pub wind_limited: bool,
}

/// One fuel particle class: load lb/ft², SAV 1/ft, moisture fraction, heat Btu/lb.
#[derive(Debug, Clone, Copy)]
struct Particle {
    load: f64,
    sav: f64,
    moisture: f64,
    heat: f64,
}

/// Everything that depends on the fuel model and moistures only (Rothermel's units).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceFuelbed {
    /// Reaction intensity, Btu/ft²/min.
    pub reaction_intensity_btu_per_ft2_min: f64,
    /// No-wind, no-slope rate of spread, ft/min.
    pub ros0_ft_per_min: f64,
    /// Characteristic SAV, 1/ft.
    pub sav_per_ft: f64,
    /// Mean packing ratio and optimum packing ratio.
    pub packing_ratio: f64,
    pub packing_ratio_optimum: f64,
    /// Live fuel moisture of extinction, fraction (0 with no live fuel).
    pub mx_live: f64,
    /// Heat per unit area, Btu/ft² (I_R × 384/σ).
    pub heat_per_unit_area_btu_per_ft2: f64,
    /// Propagating flux ratio ξ.
    pub propagating_flux_ratio: f64,
    /// Heat sink ρ_b ε Q_ig, Btu/ft³.
    pub heat_sink_btu_per_ft3: f64,
    /// Moisture damping coefficients of the dead and live categories.
    pub eta_m_dead: f64,
    pub eta_m_live: f64,
    /// φ_w = wind_coef × U^wind_b, U in ft/min (C (β/β_op)^-E folded in).
    wind_coef: f64,
    wind_b: f64,
    /// φ_s = slope_coef × tan²(slope).
    slope_coef: f64,
    /// Effective wind limit, ft/min.
    wind_limit_ft_per_min: f64,
}

/// Size class of Albini's weighting by SAV (1/ft), for the net loads.
fn size_class(sav: f64) -> usize {
    match sav {
        s if s >= 1200.0 => 0,
        s if s >= 192.0 => 1,
        s if s >= 96.0 => 2,
        s if s >= 48.0 => 3,
        s if s >= 16.0 => 4,
        _ => 5,
    }
}

/// Rothermel's moisture damping coefficient for moisture ratio r = M/Mx.
fn moisture_damping(moisture: f64, extinction: f64) -> f64 {
    if extinction <= 0.0 {
        return 0.0;
    }
    let r = moisture / extinction;
    if r >= 1.0 {
        return 0.0; // at extinction the cubic is 0 only up to rounding
    }
    (1.0 - 2.59 * r + 5.11 * r * r - 3.52 * r * r * r).clamp(0.0, 1.0)
}

/// Per life category (dead or live) sums, weighted by surface area.
#[derive(Debug, Default, Clone, Copy)]
struct Category {
    /// Surface area per unit ground area.
    area: f64,
    /// Σ f_ij σ_ij, Σ f_ij M_ij, Σ f_ij h_ij.
    sav: f64,
    moisture: f64,
    heat: f64,
    /// Σ g_ij w_ij (1 − S_T): Albini's size-class-weighted net load.
    net_load: f64,
    /// Σ f_ij e^(−138/σ) Q_ig (heat sink per unit bulk density of the category).
    heat_sink: f64,
}

fn category(particles: &[Particle]) -> Category {
    // No allocation: this runs once per cell and weather period in the landscape engine.
    let area_of = |p: &Particle| p.sav * p.load / PARTICLE_DENSITY_LB_FT3;
    let area: f64 = particles.iter().map(area_of).sum();
    if area <= 0.0 {
        return Category::default();
    }
    let mut class_fraction = [0.0; 6];
    for p in particles {
        class_fraction[size_class(p.sav)] += area_of(p) / area;
    }
    let mut c = Category { area, ..Category::default() };
    for p in particles {
        let f = area_of(p) / area;
        c.sav += f * p.sav;
        c.moisture += f * p.moisture;
        c.heat += f * p.heat;
        // Albini 1976: weighting by the surface-area fraction of the particle's size class, so
        // that a few fine particles do not dilute the load of coarse ones of the same class.
        c.net_load += class_fraction[size_class(p.sav)] * p.load * (1.0 - TOTAL_MINERAL);
        if p.sav > 0.0 {
            c.heat_sink += f * (-138.0 / p.sav).exp() * (250.0 + 1116.0 * p.moisture);
        }
    }
    c
}

/// Live fuel moisture of extinction (Albini 1976 / Rothermel 1972 eq. 88), fraction.
fn live_extinction(dead: &[Particle], live: &[Particle], mx_dead: f64) -> f64 {
    let fine = |p: &Particle, k: f64| if p.sav > 0.0 { p.load * (-k / p.sav).exp() } else { 0.0 };
    let dead_fine: f64 = dead.iter().map(|p| fine(p, 138.0)).sum();
    let live_fine: f64 = live.iter().map(|p| fine(p, 500.0)).sum();
    if live_fine <= 0.0 {
        return 0.0;
    }
    let fine_dead_moisture =
        if dead_fine > 0.0 { dead.iter().map(|p| fine(p, 138.0) * p.moisture).sum::<f64>() / dead_fine } else { 0.0 };
    let w = dead_fine / live_fine;
    (2.9 * w * (1.0 - fine_dead_moisture / mx_dead) - 0.226).max(mx_dead)
}

/// The dead (1-h, 10-h, 100-h, cured herb) and live (herb, woody) particle classes.
fn particles(model: &FuelModel, moisture: &FuelMoisture) -> ([Particle; 4], [Particle; 2]) {
    let m = |pct: f64| pct / 100.0;
    let herb_m = m(moisture.herb_pct);
    // Scott & Burgan 2005 dynamic curing, in BehavePlus's rounded form: all herb load is
    // cured below 30 % herb moisture, none above 120 %.
    let cured = if !model.dynamic {
        0.0
    } else if herb_m < 0.30 {
        1.0
    } else if herb_m <= 1.20 {
        1.333 - 1.11 * herb_m
    } else {
        0.0
    };
    let (hd, hl) = (model.heat_dead_btu_per_lb, model.heat_live_btu_per_lb);
    let dead = [
        Particle { load: model.load_1h_lb_per_ft2, sav: model.sav_1h_per_ft, moisture: m(moisture.m1h_pct), heat: hd },
        Particle { load: model.load_10h_lb_per_ft2, sav: SAV_10H_PER_FT, moisture: m(moisture.m10h_pct), heat: hd },
        Particle { load: model.load_100h_lb_per_ft2, sav: SAV_100H_PER_FT, moisture: m(moisture.m100h_pct), heat: hd },
        // Cured herbs burn as dead fuel at the 1-h moisture, keeping the herb SAV.
        Particle {
            load: model.load_herb_lb_per_ft2 * cured,
            sav: model.sav_herb_per_ft,
            moisture: m(moisture.m1h_pct),
            heat: hd,
        },
    ];
    let live = [
        Particle {
            load: model.load_herb_lb_per_ft2 * (1.0 - cured),
            sav: model.sav_herb_per_ft,
            moisture: herb_m,
            heat: hl,
        },
        Particle {
            load: model.load_woody_lb_per_ft2,
            sav: model.sav_woody_per_ft,
            moisture: m(moisture.woody_pct),
            heat: hl,
        },
    ];
    (dead, live)
}

impl SurfaceFuelbed {
    /// A fuel bed that does not burn (non-burnable codes).
    pub fn non_burnable() -> Self {
        Self {
            reaction_intensity_btu_per_ft2_min: 0.0,
            ros0_ft_per_min: 0.0,
            sav_per_ft: 0.0,
            packing_ratio: 0.0,
            packing_ratio_optimum: 0.0,
            mx_live: 0.0,
            heat_per_unit_area_btu_per_ft2: 0.0,
            propagating_flux_ratio: 0.0,
            heat_sink_btu_per_ft3: 0.0,
            eta_m_dead: 0.0,
            eta_m_live: 0.0,
            wind_coef: 0.0,
            wind_b: 1.0,
            slope_coef: 0.0,
            wind_limit_ft_per_min: 0.0,
        }
    }

    /// Precompute the fuel bed of `model` at `moisture`. Inputs are assumed checked (finite,
    /// non-negative); see [`FuelModel::check`].
    ///
    /// ```
    /// use firefront::behave::fuel_models::{lookup, Fuel};
    /// use firefront::behave::surface::{FuelMoisture, SurfaceFuelbed};
    /// let Some(Fuel::Burnable(gr2)) = lookup("GR2") else { panic!() };
    /// let m = FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 60.0, woody_pct: 90.0 };
    /// assert!(SurfaceFuelbed::new(&gr2, &m).ros0_ft_per_min > 0.0);
    /// ```
    pub fn new(model: &FuelModel, moisture: &FuelMoisture) -> Self {
        let (dead, live) = particles(model, moisture);
        let total_load: f64 = dead.iter().chain(&live).map(|p| p.load).sum();
        if total_load <= 0.0 || model.depth_ft <= 0.0 {
            return Self::non_burnable();
        }
        let (d, l) = (category(&dead), category(&live));
        let total_area = d.area + l.area;
        let (fd, fl) = (d.area / total_area, l.area / total_area);
        let sigma = fd * d.sav + fl * l.sav;

        let bulk_density = total_load / model.depth_ft;
        let beta = bulk_density / PARTICLE_DENSITY_LB_FT3;
        let beta_op = 3.348 * sigma.powf(-0.8189);
        let rel = beta / beta_op;
        let s15 = sigma.powf(1.5);
        let gamma_max = s15 / (495.0 + 0.0594 * s15);
        let a = 133.0 * sigma.powf(-0.7913); // Albini 1976 (Rothermel had 1/(4.77σ^0.1 − 7.27))
        let gamma = gamma_max * rel.powf(a) * (a * (1.0 - rel)).exp();

        let mx_dead = model.mx_dead_pct / 100.0;
        let mx_live = live_extinction(&dead, &live, mx_dead);
        let eta_s = (0.174 * EFFECTIVE_MINERAL.powf(-0.19)).min(1.0);
        let eta_dead = moisture_damping(d.moisture, mx_dead);
        let eta_live = if l.area > 0.0 { moisture_damping(l.moisture, mx_live) } else { 0.0 };
        let ir = gamma * eta_s * (d.net_load * d.heat * eta_dead + l.net_load * l.heat * eta_live);

        let xi = ((0.792 + 0.681 * sigma.sqrt()) * (beta + 0.1)).exp() / (192.0 + 0.2595 * sigma);
        let heat_sink = bulk_density * (fd * d.heat_sink + fl * l.heat_sink);
        let ros0 = if heat_sink > 0.0 { ir * xi / heat_sink } else { 0.0 };

        let c = 7.47 * (-0.133 * sigma.powf(0.55)).exp();
        let b = 0.02526 * sigma.powf(0.54);
        let e = 0.715 * (-3.59e-4 * sigma).exp();
        Self {
            reaction_intensity_btu_per_ft2_min: ir,
            ros0_ft_per_min: ros0,
            sav_per_ft: sigma,
            packing_ratio: beta,
            packing_ratio_optimum: beta_op,
            mx_live,
            heat_per_unit_area_btu_per_ft2: ir * 384.0 / sigma,
            propagating_flux_ratio: xi,
            heat_sink_btu_per_ft3: heat_sink,
            eta_m_dead: eta_dead,
            eta_m_live: eta_live,
            wind_coef: c * rel.powf(-e),
            wind_b: b,
            slope_coef: 5.275 * beta.powf(-0.3),
            wind_limit_ft_per_min: 0.9 * ir,
        }
    }

    /// Wind factor φ_w at midflame wind `u` ft/min.
    #[inline]
    pub fn wind_factor(&self, u_ft_per_min: f64) -> f64 {
        if u_ft_per_min > 0.0 {
            self.wind_coef * u_ft_per_min.powf(self.wind_b)
        } else {
            0.0
        }
    }

    /// Slope factor φ_s at slope tan = rise/run.
    #[inline]
    pub fn slope_factor(&self, slope_tan: f64) -> f64 {
        self.slope_coef * slope_tan * slope_tan
    }

    /// Midflame wind (ft/min) whose wind factor alone is φ (the inverse of [`Self::wind_factor`]).
    #[inline]
    pub fn wind_for_factor(&self, phi: f64) -> f64 {
        if phi > 0.0 && self.wind_coef > 0.0 {
            (phi / self.wind_coef).powf(1.0 / self.wind_b)
        } else {
            0.0
        }
    }

    /// The effective wind limit, m/s.
    pub fn wind_limit_m_per_s(&self) -> f64 {
        units::ft_per_min_to_m_per_s(self.wind_limit_ft_per_min)
    }

    /// Fire behaviour at one site. Cheap: everything fuel-dependent was done in [`Self::new`].
    pub fn spread(&self, site: &SiteInputs, opt: &SurfaceOptions) -> SurfaceFire {
        let u = units::m_per_s_to_ft_per_min(site.wind_midflame_m_per_s.max(0.0));
        let r0 = self.ros0_ft_per_min;
        let slope_rate = r0 * self.slope_factor(site.slope_pct.max(0.0) / 100.0);
        let wind_rate = r0 * self.wind_factor(u);
        // Rothermel 1983 / Andrews 2018: the two rate increments add as vectors, the wind's
        // measured from upslope. Wind toward − upslope = (from + 180) − (aspect + 180).
        let upslope_deg = site.aspect_deg + 180.0;
        let theta = (site.wind_from_deg - site.aspect_deg).to_radians();
        let x = slope_rate + wind_rate * theta.cos();
        let y = wind_rate * theta.sin();
        let vector_rate = x.hypot(y);
        let rel_deg = if vector_rate > 1e-12 { y.atan2(x).to_degrees() } else { 0.0 };
        let mut head = r0 + vector_rate;
        let mut effective_wind = if r0 > 0.0 { self.wind_for_factor(vector_rate / r0) } else { 0.0 };
        let mut wind_limited = false;
        if opt.wind_limit && effective_wind > self.wind_limit_ft_per_min {
            // BehavePlus: cap the effective wind, then rebuild the head rate from it.
            wind_limited = true;
            effective_wind = self.wind_limit_ft_per_min;
            head = r0 * (1.0 + self.wind_factor(effective_wind));
        }
        let ue_m_s = units::ft_per_min_to_m_per_s(effective_wind);
        let lb = length_to_breadth(ue_m_s, opt.lb_max);
        let back = head / head_to_back(lb);
        let flank = 0.5 * (head + back) / lb;
        let fireline_btu_ft_s = self.heat_per_unit_area_btu_per_ft2 * head / 60.0;
        let flame_ft = if fireline_btu_ft_s > 0.0 { 0.45 * fireline_btu_ft_s.powf(0.46) } else { 0.0 };
        SurfaceFire {
            ros_head_m_per_min: units::ft_per_min_to_m_per_min(head),
            ros_flank_m_per_min: units::ft_per_min_to_m_per_min(flank),
            ros_back_m_per_min: units::ft_per_min_to_m_per_min(back),
            // rem_euclid can round to exactly 360 for a tiny negative angle.
            direction_max_spread_deg: match (upslope_deg + rel_deg).rem_euclid(360.0) {
                d if d >= 360.0 => 0.0,
                d => d,
            },
            effective_wind_midflame_m_per_s: ue_m_s,
            length_to_breadth: lb,
            fireline_intensity_kw_per_m: units::btu_per_ft_s_to_kw_per_m(fireline_btu_ft_s),
            flame_length_m: units::ft_to_m(flame_ft),
            heat_per_unit_area_kj_per_m2: units::btu_per_ft2_to_kj_per_m2(self.heat_per_unit_area_btu_per_ft2),
            reaction_intensity_kw_per_m2: units::btu_per_ft2_min_to_kw_per_m2(self.reaction_intensity_btu_per_ft2_min),
            wind_limited,
        }
    }
}
