//! Fire behaviour from fuels, weather and terrain: Rothermel's surface fire (as BehavePlus),
//! the wind adjustment factor, and crown fire (Van Wagner; Scott & Reinhardt or Cruz et al.).
//!
//! - [`units`]: every unit conversion.
//! - [`fuel_models`]: Anderson's 13 and Scott & Burgan's 40 models as data, non-burnable codes,
//!   custom models.
//! - [`surface`]: Rothermel 1972 + Albini 1976; [`surface::SurfaceFuelbed`] caches what depends on
//!   fuel and moisture only.
//! - [`waf`]: midflame wind from the 20-ft wind.
//! - [`crown`]: crown fire initiation, rate and type.
//! - [`FireBehavior`]: the three together, built once per (fuel, moisture, canopy) and evaluated
//!   per site (wind, slope).
//!
//! Conventions (those of the fire community's files, see `docs/behave.md`): wind direction is
//! where the wind comes FROM, degrees clockwise from north; aspect is the direction the slope
//! faces; slope in percent; the spread direction is where the head goes TO.
//!
//! Out of scope: spotting and FARSITE's point-ignition acceleration (rates are steady-state).
//! Moistures are inputs here; [`crate::conditioning`] follows dead ones through the weather.

pub mod crown;
pub mod fuel_models;
pub mod surface;
pub mod units;
pub mod waf;

use crown::{CrownFire, CrownMethod};
use fuel_models::Fuel;
use surface::{FuelMoisture, SiteInputs, SurfaceFire, SurfaceFuelbed, SurfaceOptions};

/// The canopy of a stand, for the sheltered WAF and crown fire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stand {
    pub canopy_cover_pct: f64,
    pub canopy_height_m: f64,
    pub canopy_base_height_m: f64,
    pub canopy_bulk_density_kg_per_m3: f64,
    pub foliar_moisture_pct: f64,
}

/// Everything precomputed for one fuel, moisture set and canopy; evaluate per site.
#[derive(Debug, Clone)]
pub struct FireBehavior {
    pub surface_bed: SurfaceFuelbed,
    /// Fuel model 10 at the same moistures (Rothermel's crown rate), present with a stand.
    fm10: Option<SurfaceFuelbed>,
    moisture: FuelMoisture,
    /// Fuel bed depth, ft (for the unsheltered WAF).
    pub depth_ft: f64,
    pub stand: Option<Stand>,
    pub crown_method: CrownMethod,
    pub options: SurfaceOptions,
    /// Rothermel's crown rate on the slope, as FARSITE ([`crown::CrownInputs::rate_on_slope`]).
    pub crown_rate_on_slope: bool,
}

impl FireBehavior {
    /// Fuel model 10's bed at this fuel's moistures (Rothermel's crown rate), when a stand
    /// brought it in.
    pub fn fm10_bed(&self) -> Option<&SurfaceFuelbed> {
        self.fm10.as_ref()
    }
}

/// One evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Behavior {
    pub surface: SurfaceFire,
    /// Midflame wind used, m/s.
    pub wind_midflame_m_per_s: f64,
    pub crown: Option<CrownFire>,
}

/// Wind as given: at midflame already, or at 20 ft with a wind adjustment factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wind {
    Midflame { speed_m_per_s: f64 },
    TwentyFoot { speed_m_per_s: f64, waf: f64 },
}

impl FireBehavior {
    /// Precompute for `fuel` at `moisture`; `stand` enables crown fire.
    pub fn new(
        fuel: &Fuel,
        moisture: FuelMoisture,
        stand: Option<Stand>,
        crown_method: CrownMethod,
        options: SurfaceOptions,
    ) -> Self {
        let (surface_bed, depth_ft) = match fuel {
            Fuel::Burnable(m) => (SurfaceFuelbed::new(m, &moisture), m.depth_ft),
            Fuel::NonBurnable { .. } => (SurfaceFuelbed::non_burnable(), 0.0),
        };
        let fm10 = stand.map(|_| crown::fm10_fuelbed(&moisture));
        Self { surface_bed, fm10, moisture, depth_ft, stand, crown_method, options, crown_rate_on_slope: false }
    }

    /// The unsheltered or sheltered WAF of this fuel bed under its stand (crown ratio from the
    /// stand's base and top heights).
    pub fn waf(&self) -> f64 {
        self.waf_in(self.stand.as_ref())
    }

    /// The WAF of this fuel bed under `stand` (none: unsheltered).
    pub fn waf_in(&self, stand: Option<&Stand>) -> f64 {
        let canopy = stand.map_or(waf::Canopy::default(), |s| waf::Canopy {
            cover_pct: s.canopy_cover_pct,
            height_m: s.canopy_height_m,
            crown_ratio: if s.canopy_height_m > 0.0 {
                ((s.canopy_height_m - s.canopy_base_height_m) / s.canopy_height_m).clamp(0.0, 1.0)
            } else {
                0.0
            },
        });
        waf::wind_adjustment_factor(self.depth_ft.max(0.01), &canopy)
    }

    /// FARSITE's WAF of this fuel under `stand` ([`waf::farsite_wind_adjustment_factor`]).
    pub fn farsite_waf_in(&self, stand: Option<&Stand>) -> f64 {
        let (cover, height) = stand.map_or((0.0, 0.0), |s| (s.canopy_cover_pct, s.canopy_height_m));
        waf::farsite_wind_adjustment_factor(self.depth_ft.max(0.01), cover, height)
    }

    /// Build the fuel model 10 bed of Rothermel's crown rate too (for [`Self::evaluate_in_stand`]
    /// on landscapes, where the canopy varies from cell to cell).
    pub fn with_crown_bed(mut self) -> Self {
        if self.fm10.is_none() {
            self.fm10 = Some(crown::fm10_fuelbed(&self.moisture));
        }
        self
    }

    /// Fire behaviour at one site.
    pub fn evaluate(&self, wind: Wind, wind_from_deg: f64, slope_pct: f64, aspect_deg: f64) -> Behavior {
        self.evaluate_in_stand(self.stand.as_ref(), wind, wind_from_deg, slope_pct, aspect_deg)
    }

    /// Fire behaviour at one site under `stand` (none: surface fire only; crown fire also needs
    /// the bed of [`Self::with_crown_bed`] or a stand given at construction).
    pub fn evaluate_in_stand(
        &self,
        stand: Option<&Stand>,
        wind: Wind,
        wind_from_deg: f64,
        slope_pct: f64,
        aspect_deg: f64,
    ) -> Behavior {
        let (mid, twenty, waf) = match wind {
            Wind::Midflame { speed_m_per_s } => (speed_m_per_s, None, None),
            Wind::TwentyFoot { speed_m_per_s, waf } => (speed_m_per_s * waf, Some(speed_m_per_s), Some(waf)),
        };
        let site = SiteInputs { wind_midflame_m_per_s: mid, wind_from_deg, slope_pct, aspect_deg };
        let surface = self.surface_bed.spread(&site, &self.options);
        let crown = match (stand.copied(), &self.fm10) {
            (Some(s), Some(fm10)) => {
                // Without a 20-ft wind, assume the midflame wind came through this bed's WAF.
                let waf = waf.unwrap_or_else(|| self.waf_in(Some(&s)));
                let inputs = crown::CrownInputs {
                    canopy_base_height_m: s.canopy_base_height_m,
                    canopy_bulk_density_kg_per_m3: s.canopy_bulk_density_kg_per_m3,
                    foliar_moisture_pct: s.foliar_moisture_pct,
                    wind_20ft_m_per_s: twenty.unwrap_or(if waf > 0.0 { mid / waf } else { 0.0 }),
                    surface_waf: waf,
                    method: self.crown_method,
                    rate_on_slope: self.crown_rate_on_slope,
                };
                Some(crown::crown_fire(
                    &self.surface_bed,
                    &surface,
                    fm10,
                    &self.moisture,
                    &site,
                    &inputs,
                    &self.options,
                ))
            }
            _ => None,
        };
        Behavior { surface, wind_midflame_m_per_s: mid, crown }
    }
}

#[cfg(test)]
mod tests;
