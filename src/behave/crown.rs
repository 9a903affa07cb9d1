//! Crown fire: initiation (Van Wagner 1977), active crown rate of spread and fire type by
//! Rothermel (1991) with Scott & Reinhardt (2001), as FARSITE and FlamMap, or by Cruz, Alexander &
//! Wakimoto (2005), as ELMFIRE.
//!
//! - Initiation: a surface fire of Byram intensity I ≥ I₀ = (0.010 CBH (460 + 25.9 FMC))^1.5
//!   kW/m (CBH m, foliar moisture %) lights the crowns. R′_init = 60 I₀ / HPA (m/min).
//! - Active crowning needs the crown rate R ≥ R′_active = 3 / CBD (m/min, CBD kg/m³).
//! - Scott & Reinhardt: R_CA = 3.34 × R(FM10), FM10 at the surface moistures with midflame
//!   wind 0.4 × the 20-ft wind on flat ground (as Behave: the correlation is for wind-driven
//!   fires). Passive fires spread at
//!   R_S + CFB (R_CA − R_S), CFB = (R_S − R′_init)/(R′_SA − R′_init), R′_SA the surface rate at
//!   the crowning-index wind (the 20-ft wind at which R_CA = R′_active). Fire types: surface,
//!   torching (passive), crowning (active), conditional (not initiated, but would be active).
//! - Finney (1998), FARSITE's default: the same R_CA; Van Wagner's (1993) crown fraction burned
//!   from the surface rate, CFB = 1 − exp(−a (R_S − R′_init)), a = −ln 0.1 / (0.9 (R′_active −
//!   R′_init)) (1 where R′_init ≥ R′_active); the crown fire spreads at R_S + CFB (R_CA − R_S),
//!   active where that reaches R′_active, and a passive one at the surface rate.
//! - Cruz et al.: R_CA = 11.02 U₁₀^0.90 CBD^0.19 e^(−0.17 EFFM) (m/min; U₁₀ the 10-m wind,
//!   km/h, taken as 1.15 × the 20-ft wind as ELMFIRE does; EFFM the 1-h moisture, %). With the
//!   criterion CAC = R_CA / R′_active: active when CAC ≥ 1, otherwise passive at R_CA e^(−CAC).
//!
//! Crown fire flame length: Thomas's, [`thomas_flame_length_m`] (intensity: the rasters'). Out of
//! scope: spotting from torching trees.

use super::fuel_models::{lookup, Fuel};
use super::surface::{FuelMoisture, SiteInputs, SurfaceFire, SurfaceFuelbed, SurfaceOptions};
use super::units::m_per_s_to_km_per_h;

/// Which crown fire model to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CrownMethod {
    /// Rothermel 1991 + Scott & Reinhardt 2001 (BehavePlus; FARSITE's and FlamMap's
    /// "ScottReinhardt" option).
    #[default]
    ScottReinhardt,
    /// Rothermel 1991 + Van Wagner's crown fraction burned as Finney 1998 (FARSITE's own
    /// default calculation, FlamMap's "Finney" option).
    Finney,
    /// Cruz, Alexander & Wakimoto 2005 (ELMFIRE).
    Cruz,
}

impl CrownMethod {
    /// Every method, in the order of [`CrownMethod::name`]'s list.
    pub const ALL: [CrownMethod; 3] = [CrownMethod::ScottReinhardt, CrownMethod::Finney, CrownMethod::Cruz];

    /// The name files and flags use: `scott-reinhardt`, `finney` or `cruz`.
    pub fn name(self) -> &'static str {
        match self {
            CrownMethod::ScottReinhardt => "scott-reinhardt",
            CrownMethod::Finney => "finney",
            CrownMethod::Cruz => "cruz",
        }
    }

    /// The method of a name (as [`CrownMethod::name`] writes it).
    pub fn from_name(name: &str) -> Option<CrownMethod> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// Fire type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FireType {
    Surface,
    /// Passive crown fire: single trees or groups torch.
    Torching,
    /// Active crown fire.
    Crowning,
    /// Not initiated from the surface, but a crown fire entering from elsewhere would be active.
    Conditional,
}

/// The canopy, for crown fire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrownInputs {
    pub canopy_base_height_m: f64,
    pub canopy_bulk_density_kg_per_m3: f64,
    pub foliar_moisture_pct: f64,
    /// 20-ft (6.1 m) open wind, m/s.
    pub wind_20ft_m_per_s: f64,
    /// Wind adjustment factor of the surface fuel (for the crowning-index surface rate).
    pub surface_waf: f64,
    pub method: CrownMethod,
    /// Rothermel's crown rate on the site's slope (FARSITE: fuel model 10's slope factor vectored
    /// with its wind factor, `Mechanix::VecCrown`) instead of on flat ground (Behave).
    pub rate_on_slope: bool,
}

/// Crown fire results.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CrownFire {
    pub fire_type: FireType,
    /// Active crown fire rate of spread of the chosen method, m/min.
    pub crown_ros_m_per_min: f64,
    /// Rate of spread of the fire given its type (surface, passive or active), m/min.
    pub final_ros_m_per_min: f64,
    /// Critical surface fireline intensity for initiation, kW/m.
    pub critical_intensity_kw_per_m: f64,
    /// Critical surface rate for initiation, m/min.
    pub critical_surface_ros_m_per_min: f64,
    /// Critical crown rate for active crowning, 3/CBD, m/min.
    pub critical_active_ros_m_per_min: f64,
    /// Crown fraction burned: Scott & Reinhardt's CFB; for Cruz, whose model has none, the
    /// criterion CAC capped at 1. 0 for surface fires, 1 for active ones.
    pub crown_fraction_burned: f64,
    /// 20-ft wind at which an active crown fire can be sustained (Scott & Reinhardt), m/s.
    pub crowning_index_20ft_m_per_s: Option<f64>,
}

/// Thomas's flame length of a crown fire, m, from Byram's fireline intensity, kW/m: Rothermel
/// (1991) gives it in English units, L = 0.2 I^(2/3) with L in ft and I in Btu/ft/s, and FARSITE
/// and FlamMap take it so (`Crown::CrownIntensity`). In SI that is 0.0266 I^(2/3), not 0.2 I^(2/3).
pub fn thomas_flame_length_m(intensity_kw_per_m: f64) -> f64 {
    let btu_per_ft_s = super::units::kw_per_m_to_btu_per_ft_s(intensity_kw_per_m.max(0.0));
    super::units::ft_to_m(0.2 * btu_per_ft_s.powf(2.0 / 3.0))
}

/// Van Wagner's critical surface fireline intensity, kW/m.
pub fn critical_intensity_kw_per_m(cbh_m: f64, foliar_moisture_pct: f64) -> f64 {
    (0.010 * cbh_m.max(0.0) * (460.0 + 25.9 * foliar_moisture_pct)).powf(1.5)
}

/// Cruz et al. (2005) active crown rate of spread, m/min (10-m wind km/h, CBD kg/m³, EFFM %).
pub fn cruz_active_ros_m_per_min(wind_10m_km_per_h: f64, cbd_kg_per_m3: f64, effm_pct: f64) -> f64 {
    11.02 * wind_10m_km_per_h.max(0.0).powf(0.90) * cbd_kg_per_m3.max(0.0).powf(0.19) * (-0.17 * effm_pct).exp()
}

/// Fuel model 10's bed at `moisture`, for Rothermel's crown rate.
pub fn fm10_fuelbed(moisture: &FuelMoisture) -> SurfaceFuelbed {
    match lookup("10") {
        Some(Fuel::Burnable(m)) => SurfaceFuelbed::new(&m, moisture),
        _ => SurfaceFuelbed::non_burnable(), // unreachable: model 10 is in the table
    }
}

/// Crown fire from a computed surface fire. `fm10` is [`fm10_fuelbed`] at the same moistures
/// (passed in so a caller can cache it with the surface bed).
pub fn crown_fire(
    surface_bed: &SurfaceFuelbed,
    surface: &SurfaceFire,
    fm10: &SurfaceFuelbed,
    moisture: &FuelMoisture,
    site: &SiteInputs,
    crown: &CrownInputs,
    opt: &SurfaceOptions,
) -> CrownFire {
    let i0 = critical_intensity_kw_per_m(crown.canopy_base_height_m, crown.foliar_moisture_pct);
    let hpa = surface.heat_per_unit_area_kj_per_m2;
    let r_init = if hpa > 0.0 { 60.0 * i0 / hpa } else { f64::INFINITY };
    let cbd = crown.canopy_bulk_density_kg_per_m3;
    let r_active = if cbd > 0.0 { 3.0 / cbd } else { f64::INFINITY };
    let initiated = surface.ros_head_m_per_min > 0.0 && surface.fireline_intensity_kw_per_m >= i0;
    let rs = surface.ros_head_m_per_min;
    let mut out = CrownFire {
        fire_type: FireType::Surface,
        crown_ros_m_per_min: 0.0,
        final_ros_m_per_min: rs,
        critical_intensity_kw_per_m: i0,
        critical_surface_ros_m_per_min: r_init,
        critical_active_ros_m_per_min: r_active,
        crown_fraction_burned: 0.0,
        crowning_index_20ft_m_per_s: None,
    };
    match crown.method {
        CrownMethod::ScottReinhardt => scott_reinhardt(&mut out, initiated, surface_bed, fm10, site, crown, opt),
        CrownMethod::Finney => finney(&mut out, initiated, fm10, site, crown, opt),
        CrownMethod::Cruz => cruz(&mut out, initiated, moisture.m1h_pct, crown),
    }
    out
}

fn fire_type(initiated: bool, active: bool) -> FireType {
    match (initiated, active) {
        (false, false) => FireType::Surface,
        (false, true) => FireType::Conditional,
        (true, false) => FireType::Torching,
        (true, true) => FireType::Crowning,
    }
}

/// Rothermel 1991 crown rate with Scott & Reinhardt 2001 fire types and passive rate.
fn scott_reinhardt(
    out: &mut CrownFire,
    initiated: bool,
    surface_bed: &SurfaceFuelbed,
    fm10: &SurfaceFuelbed,
    site: &SiteInputs,
    crown: &CrownInputs,
    opt: &SurfaceOptions,
) {
    let (rs, r_init, r_active) =
        (out.final_ros_m_per_min, out.critical_surface_ros_m_per_min, out.critical_active_ros_m_per_min);
    let (r_ca, ci) = rothermel_crown_rate(out, fm10, site, crown, opt);
    out.fire_type = fire_type(initiated, r_ca >= r_active);
    match out.fire_type {
        FireType::Crowning => {
            out.crown_fraction_burned = 1.0;
            out.final_ros_m_per_min = r_ca.max(rs);
        }
        FireType::Torching => {
            // R'_SA: the surface rate at the crowning-index wind.
            let r_sa = ci.map_or(f64::INFINITY, |ci_m_s| {
                let s = SiteInputs { wind_midflame_m_per_s: ci_m_s * crown.surface_waf, ..*site };
                surface_bed.spread(&s, opt).ros_head_m_per_min
            });
            let cfb = if r_sa > r_init { ((rs - r_init) / (r_sa - r_init)).clamp(0.0, 1.0) } else { 1.0 };
            out.crown_fraction_burned = cfb;
            // As published (and Behave): below a slow crown rate this is under R_S.
            out.final_ros_m_per_min = rs + cfb * (r_ca - rs);
        }
        _ => {}
    }
}

/// Rothermel's (1991) active crown rate R_CA and the crowning index (the 20-ft wind at which
/// R_CA on flat ground reaches R′_active), both also set in `out`.
fn rothermel_crown_rate(
    out: &mut CrownFire,
    fm10: &SurfaceFuelbed,
    site: &SiteInputs,
    crown: &CrownInputs,
    opt: &SurfaceOptions,
) -> (f64, Option<f64>) {
    let r_active = out.critical_active_ros_m_per_min;
    // Rothermel's correlation is for wind-driven fires: FM10 on flat ground, as Behave; FARSITE
    // (on landscapes) adds the slope as a vector
    let slope_pct = if crown.rate_on_slope { site.slope_pct } else { 0.0 };
    let crown_site = SiteInputs { wind_midflame_m_per_s: 0.4 * crown.wind_20ft_m_per_s, slope_pct, ..*site };
    let r_ca = 3.34 * fm10.spread(&crown_site, opt).ros_head_m_per_min;
    out.crown_ros_m_per_min = r_ca;
    let r10_0 = super::units::ft_per_min_to_m_per_min(fm10.ros0_ft_per_min);
    let ci = if r10_0 > 0.0 && r_active.is_finite() {
        let phi_w = (r_active / (3.34 * r10_0) - 1.0).max(0.0);
        Some(super::units::ft_per_min_to_m_per_s(fm10.wind_for_factor(phi_w)) / 0.4)
    } else {
        None
    };
    out.crowning_index_20ft_m_per_s = ci;
    (r_ca, ci)
}

/// Finney's (1998) crown fire, FARSITE's default (module docs).
fn finney(
    out: &mut CrownFire,
    initiated: bool,
    fm10: &SurfaceFuelbed,
    site: &SiteInputs,
    crown: &CrownInputs,
    opt: &SurfaceOptions,
) {
    let (rs, r_init, r_active) =
        (out.final_ros_m_per_min, out.critical_surface_ros_m_per_min, out.critical_active_ros_m_per_min);
    let (r_ca, _) = rothermel_crown_rate(out, fm10, site, crown, opt);
    if !initiated {
        out.fire_type = fire_type(false, r_ca >= r_active);
        return;
    }
    // Van Wagner's CFB reaches 0.9 at 90 % of the way from initiation to active crowning
    let cfb = if r_active > r_init {
        let a = -(0.1f64).ln() / (0.9 * (r_active - r_init));
        (1.0 - (-a * (rs - r_init)).exp()).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let blended = rs + cfb * (r_ca - rs);
    let active = blended >= r_active;
    out.fire_type = fire_type(true, active);
    out.crown_fraction_burned = cfb;
    // a passive crown fire does not spread faster than the surface fire (FARSITE)
    out.final_ros_m_per_min = if active { blended.max(rs) } else { rs };
}

/// Cruz, Alexander & Wakimoto 2005 active and passive crown rates.
fn cruz(out: &mut CrownFire, initiated: bool, effm_pct: f64, crown: &CrownInputs) {
    let rs = out.final_ros_m_per_min;
    let u10_km_h = m_per_s_to_km_per_h(1.15 * crown.wind_20ft_m_per_s);
    let r_ca = cruz_active_ros_m_per_min(u10_km_h, crown.canopy_bulk_density_kg_per_m3, effm_pct);
    out.crown_ros_m_per_min = r_ca;
    let cac = r_ca / out.critical_active_ros_m_per_min;
    out.fire_type = fire_type(initiated, cac >= 1.0);
    match out.fire_type {
        FireType::Crowning => {
            out.crown_fraction_burned = 1.0;
            out.final_ros_m_per_min = r_ca.max(rs);
        }
        FireType::Torching => {
            out.crown_fraction_burned = cac.clamp(0.0, 1.0);
            out.final_ros_m_per_min = (r_ca * (-cac).exp()).max(rs);
        }
        _ => {}
    }
}
