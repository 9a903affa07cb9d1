//! Nelson's (2000) dead-fuel stick: a wooden cylinder whose temperature, bound water and free
//! water move radially, driven at its surface by the air's temperature and humidity, the sun and
//! rain.
//!
//! Sources: Nelson, R. M. (2000), "Prediction of diurnal change in 10-h fuel stick moisture
//! content", Can. J. For. Res. 30: 1071–1087 (the physics: the surface energy balance, the
//! sorption isotherm, bound-water diffusivity, rain, free water); the parameters of the 10-h and
//! 100-h sticks and the discretisation are those of the model as FARSITE runs it (Bevins'
//! "Fms 0.7.0" implementation of Nelson's model: 11 radial nodes, explicit steps of 0.1 h for
//! the 10-h stick and 0.2 h for the 100-h one, the diffusivity refreshed every 0.25 h), so that a
//! stick here follows FARSITE's. `docs/weather.md` ("Dead-fuel moisture conditioning") says what
//! was checked against FARSITE.
//!
//! Units inside follow Nelson's paper: cm, hours, calories, °C, moisture as a fraction of dry
//! weight (g/g). Callers give air temperature in °C, relative humidity as a fraction, solar
//! radiation in W/m² and cumulative rain in cm.

/// The constants of Nelson's model (his symbols in brackets).
mod c {
    /// Permeability of the stick when saturated, cm² [ks].
    pub const PERMEABILITY_CM2: f64 = 2.0e-13;
    /// Pressure-to-temperature factor of the surface vapour pressure [Ap].
    pub const AP: f64 = 0.000772;
    /// Area fraction of the cell cavities (for the capillary term) [aw].
    pub const CAVITY_AREA_FRACTION: f64 = 0.8;
    /// Highest relative humidity at the stick surface [hfs].
    pub const SURFACE_RH_MAX: f64 = 0.99;
    pub const KELVIN: f64 = 273.2;
    /// π to five decimals, as the model writes it where it divides the rain by it (kept so that
    /// rain wets a stick here as much as FARSITE's).
    #[allow(clippy::approx_constant)]
    pub const PI: f64 = 3.14159;
    /// Prandtl and Schmidt numbers of air [Pr, Sc].
    pub const PRANDTL: f64 = 0.7;
    pub const SCHMIDT: f64 = 0.58;
    /// Pyranometer calibration: W/m² per millivolt (the model's radiation input is a voltage).
    pub const W_PER_M2_PER_MV: f64 = 94.743;
    /// Fraction of the solar constant per millivolt.
    pub const SOLAR_FRACTION_PER_MV: f64 = 0.07;
    /// Surface tension of water, dyn/cm [st].
    pub const SURFACE_TENSION: f64 = 72.8;
    /// Sky temperature by day and by night, °C [tcd, tcn].
    pub const SKY_DAY_C: f64 = 6.0;
    pub const SKY_NIGHT_C: f64 = 3.0;
    /// Thermal diffusivity of the stick, cm²/h [thdiff].
    pub const THERMAL_DIFFUSIVITY: f64 = 8.0;
    /// Width of a cell's lumen (for the capillary term), cm [wl].
    pub const LUMEN_WIDTH_CM: f64 = 0.0023;
    /// Solar radiation absorbed by half the stick at the solar constant, cal/(cm² h) [srf].
    pub const SOLAR_FULL: f64 = 14.82052;
    /// −ln(1 − 0.99): the isotherm's argument at the fibre saturation point [wsf].
    pub const FSP_ARG: f64 = 4.60517;
    /// Long-wave radiative heat transfer coefficients, day and night, cal/(cm² h °C) [hrd, hrn].
    pub const RADIATIVE_DAY: f64 = 0.116171;
    pub const RADIATIVE_NIGHT: f64 = 0.112467;
    /// Irreducible and critical free-water saturations [sir, scr].
    pub const SAT_IRREDUCIBLE: f64 = 0.0714285;
    pub const SAT_CRITICAL: f64 = 0.285714;
    /// Density of cell-wall substance, g/cm³ (gives the most water a stick can hold).
    pub const WALL_DENSITY: f64 = 1.53;
    /// Highest temperature of an interior node, °C.
    pub const NODE_MAX_C: f64 = 71.0;
}

/// The parameters of one stick size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickParams {
    /// Radial nodes, surface to centre.
    pub nodes: usize,
    pub radius_cm: f64,
    pub length_cm: f64,
    /// Stick density, g/cm³.
    pub density: f64,
    /// Moisture and temperature step, h.
    pub step_h: f64,
    /// Diffusivity refresh interval, h.
    pub diffusivity_every_h: f64,
    /// Barometric pressure, cal/cm³ (0.0242 at sea level).
    pub pressure: f64,
    /// Highest moisture rain can bring the surface to, g/g.
    pub max_local_moisture: f64,
    /// Planar heat transfer rate, cal/(cm² h °C).
    pub heat_transfer: f64,
    /// Surface mass transfer rates for adsorption and desorption, cm³/(cm² h).
    pub adsorption_rate: f64,
    pub desorption_rate: f64,
    /// Rain runoff factors: the first observation with rain, and later ones.
    pub runoff_first: f64,
    pub runoff_later: f64,
    /// Rain per observation (÷ π, cm) from which a storm saturates the surface.
    pub storm_cm: f64,
    /// Water film on the stick in a storm, g/g.
    pub water_film: f64,
}

impl StickParams {
    /// The 10-h stick (1.28 cm across) as FARSITE conditions it.
    pub fn ten_hour() -> Self {
        Self {
            nodes: 11,
            radius_cm: 0.64,
            length_cm: 50.0,
            density: 0.40,
            step_h: 0.10,
            diffusivity_every_h: 0.25,
            pressure: 0.0218,
            max_local_moisture: 0.60,
            heat_transfer: 0.38,
            adsorption_rate: 0.02,
            desorption_rate: 0.06,
            runoff_first: 0.55,
            runoff_later: 0.15,
            storm_cm: 0.05,
            water_film: 0.05,
        }
    }

    /// The 100-h stick (4 cm across) as FARSITE conditions it.
    pub fn hundred_hour() -> Self {
        Self {
            nodes: 11,
            radius_cm: 2.0,
            length_cm: 100.0,
            density: 0.40,
            step_h: 0.20,
            diffusivity_every_h: 0.25,
            pressure: 0.0218,
            max_local_moisture: 0.40,
            heat_transfer: 0.30,
            adsorption_rate: 0.012,
            desorption_rate: 0.06,
            runoff_first: 0.05,
            runoff_later: 0.12,
            storm_cm: 5.0,
            water_film: 0.005,
        }
    }
}

/// One weather observation at the stick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickWeather {
    pub air_c: f64,
    /// Relative humidity of the air, fraction in (0, 1].
    pub rh: f64,
    /// Solar radiation on the stick's site, W/m².
    pub solar_w_m2: f64,
    /// Rain since the stick started, cm (never decreasing).
    pub rain_cum_cm: f64,
}

/// Saturation vapour pressure of water at `tk` kelvin, cal/cm³ (Nelson's form).
fn saturation_pressure(tk: f64) -> f64 {
    0.0000239 * (20.58 - 5205.0 / tk).exp()
}

/// Nelson's sorption isotherm parameters at `t_c`: EMC = c1 (−ln(1 − h))^c2.
fn isotherm(t_c: f64) -> (f64, f64) {
    (0.1617 - 0.001419 * t_c, 0.4657 + 0.003578 * t_c)
}

/// A stick's state: per node (surface first) its temperature, moisture and free-water
/// saturation, and the bound-water diffusivity.
#[derive(Debug, Clone)]
pub struct Stick {
    p: StickParams,
    /// Node spacing, cm, and each node's distance from the centre.
    dx_cm: f64,
    radius_of: Vec<f64>,
    /// Share of the stick's cross-section each node stands for (sums to 1).
    volume_share: Vec<f64>,
    /// Heat conduction coefficient per node (thermal diffusivity × radius).
    heat: Vec<f64>,
    /// Most water the wood can hold, g/g.
    moisture_cap: f64,
    temp_c: Vec<f64>,
    moisture: Vec<f64>,
    saturation: Vec<f64>,
    diffusivity: Vec<f64>,
    /// Surface relative humidity and equilibrium moisture of the last step.
    surface_rh: f64,
    surface_emc: f64,
    /// Water film on the surface (a storm's), g/g.
    film: f64,
    /// Fibre saturation point at the surface temperature, g/g.
    fsp: f64,
    /// The previous observation (the model interpolates linearly from it to the next one) and
    /// the rain (÷ π, cm) of the observation before.
    last: StickWeather,
    last_rain: f64,
}

impl Stick {
    /// A stick of uniform moisture `moisture` (g/g) at the air's temperature, its surface at the
    /// air's humidity, under `weather`.
    pub fn new(p: StickParams, weather: StickWeather, moisture: f64) -> Self {
        let n = p.nodes.max(3);
        let dx = p.radius_cm / (n - 1) as f64;
        let radius_of: Vec<f64> = (0..n).map(|i| p.radius_cm - dx * i as f64).collect();
        // Node 0 holds the outer half-cell, the centre node the inner disc, the others a ring
        // of width dx.
        let a2 = p.radius_cm * p.radius_cm;
        let mut volume_share = Vec::with_capacity(n);
        let mut outer = p.radius_cm;
        let mut inner = outer - 0.5 * dx;
        volume_share.push((outer * outer - inner * inner) / a2);
        for _ in 1..n - 1 {
            outer = inner;
            inner = outer - dx;
            volume_share.push((outer * outer - inner * inner) / a2);
        }
        volume_share.push(inner * inner / a2);
        let mut s = Self {
            p: StickParams { nodes: n, ..p },
            dx_cm: dx,
            heat: radius_of.iter().map(|r| c::THERMAL_DIFFUSIVITY * r).collect(),
            radius_of,
            volume_share,
            moisture_cap: 1.0 / p.density - 1.0 / c::WALL_DENSITY,
            temp_c: vec![weather.air_c; n],
            moisture: vec![moisture; n],
            saturation: vec![0.0; n],
            diffusivity: vec![0.0; n],
            surface_rh: weather.rh,
            surface_emc: moisture,
            film: 0.0,
            fsp: moisture + 0.1,
            last: weather,
            last_rain: 0.0,
        };
        s.update_diffusivity();
        s
    }

    /// Mean moisture over the cross-section with the water film, g/g (what FARSITE reports
    /// for a size class).
    pub fn mean_moisture(&self) -> f64 {
        let w: f64 = self.moisture.iter().zip(&self.volume_share).map(|(m, v)| m * v).sum();
        (w + self.film).min(self.p.max_local_moisture)
    }

    /// The equilibrium moisture of the surface in the last step, g/g (FARSITE's 1-h moisture
    /// is made from the 10-h stick's).
    pub fn surface_emc(&self) -> f64 {
        self.surface_emc
    }

    /// Bound-water diffusivity at every node, cm²/h (Nelson's D as a function of the node's
    /// temperature and moisture).
    fn update_diffusivity(&mut self) {
        for i in 0..self.p.nodes {
            let t = self.temp_c[i];
            let tk = t + c::KELVIN;
            let latent = 13550.0 - 10.22 * tk; // cal/mol
            let cp_vapour = 7.22 + 0.002374 * tk + 2.67e-07 * tk * tk; // cal/(mol K)
            let vapour_diff = 0.22 * 3600.0 * (0.0242 / self.p.pressure) * (tk / 273.2).powf(1.75); // cm²/h
            let ps = saturation_pressure(tk);
            let (c1, c2) = isotherm(t);
            // Bound water (capped at the fibre saturation point) and the isotherm's dh/dm.
            let (wc, dh_dm) = if self.moisture[i] < self.fsp {
                let h = self.surface_rh;
                (self.moisture[i], (1.0 - h) * (-(1.0 - h).ln()).powf(1.0 - c2) / (c1 * c2))
            } else {
                (self.fsp, (1.0 - c::SURFACE_RH_MAX) * c::FSP_ARG.powf(1.0 - c2) / (c1 * c2))
            };
            let adsorbed_volume = wc / (1.3 - 0.64 * wc);
            let adsorbed_fraction = adsorbed_volume / (0.685 + adsorbed_volume);
            let wall_fraction = (0.685 + adsorbed_volume) / (1.0 / self.p.density + adsorbed_volume);
            let wall_radius = 1.0 - (1.0 - wall_fraction).sqrt();
            let whole_wood = 1.0 / (wall_radius * wall_fraction);
            let tortuosity = 1.0 / (2.0 - adsorbed_fraction);
            let sorption_heat = 5040.0 * (-14.0 * wc).exp();
            let activation = (latent + sorption_heat - cp_vapour * tk) / 1.2;
            // Vapour through the lumens (hindered 62.5× against free air) plus bound water
            // through the walls.
            let vapour =
                18.0 * 0.016 * (1.0 - wall_fraction) * vapour_diff * ps * dh_dm / (self.p.density * 1.987 * tk);
            self.diffusivity[i] =
                vapour + 3600.0 * 0.0985 * tortuosity * whole_wood * (-activation / (1.987 * tk)).exp();
        }
    }

    /// Advance the stick by `hours` to the observation `now`, the weather varying linearly from
    /// the previous observation. Returns false (and leaves the stick as it was) for weather out
    /// of the model's range or an interval too short to count, as FARSITE's stick skips such
    /// records.
    pub fn advance(&mut self, hours: f64, now: StickWeather) -> bool {
        let usable = (0.001..=1.0).contains(&now.rh)
            && (-40.0..=50.0).contains(&now.air_c)
            && (0.0..=2000.0).contains(&now.solar_w_m2)
            && now.rain_cum_cm >= self.last.rain_cum_cm
            && hours >= 0.0000027
            && hours.is_finite();
        if !usable {
            return false;
        }
        let prev = std::mem::replace(&mut self.last, now);
        let p = self.p;
        let n = p.nodes;
        let dt = p.step_h;
        // This observation's rain (÷ π, the model's way to spread it over the stick), and the
        // runoff-limited uptake per step: a first wet observation soaks in fast (less while the
        // air dries), later ones at the rain's rate.
        let rain = (now.rain_cum_cm - prev.rain_cum_cm) / c::PI;
        let first_rain = rain > 0.00001 && self.last_rain < 0.00001;
        self.last_rain = rain;
        let mut uptake = if first_rain {
            let u = p.runoff_first * (1.0 - (-100.0 * rain).exp());
            if now.rh < prev.rh {
                0.15 * u
            } else {
                u
            }
        } else {
            p.runoff_later * rain / hours
        };
        uptake *= dt;
        let vapour_factor = 0.622 * p.heat_transfer * (c::PRANDTL / c::SCHMIDT).powf(0.667);
        let evaporation_factor = vapour_factor / (0.24 * p.density * p.radius_cm);
        let cavity = 0.5 * c::CAVITY_AREA_FRACTION * c::LUMEN_WIDTH_CM;
        let capillary = 3600.0 * std::f64::consts::PI * c::SURFACE_TENSION * cavity * cavity
            / (16.0 * p.radius_cm * p.radius_cm * p.length_cm * p.density);
        let free_water_factor = c::SURFACE_TENSION / (p.density * c::LUMEN_WIDTH_CM * c::SAT_CRITICAL);
        let dx = self.dx_cm;
        let mut next_diffusivity = p.diffusivity_every_h;
        let (mut old_w, mut old_s, mut old_t) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut free_water, mut bound) = (vec![0.0; n], vec![0.0; n]);
        // Steps at dt, 2 dt, … while ≤ hours + dt, the time summed as FARSITE's stick sums it:
        // the last step runs a little past the observation, the weather extrapolated.
        let mut t_h = dt;
        while t_h <= hours + dt {
            let f = t_h / hours;
            let air_c = prev.air_c + (now.air_c - prev.air_c) * f;
            let rh = prev.rh + (now.rh - prev.rh) * f;
            let solar_mv = (prev.solar_w_m2 + (now.solar_w_m2 - prev.solar_w_m2) * f) / c::W_PER_M2_PER_MV;
            let sun = c::SOLAR_FRACTION_PER_MV * solar_mv;
            let air_k = air_c + c::KELVIN;
            let dew_k = 5205.0 / (5205.0 / air_k - rh.ln());
            let dew_c = dew_k - c::KELVIN;
            let day = sun >= 0.000001;
            let sky_k = if day { c::SKY_DAY_C } else { c::SKY_NIGHT_C } + c::KELVIN;
            let radiative = if day { c::RADIATIVE_DAY } else { c::RADIATIVE_NIGHT };
            let absorbed = if day { c::SOLAR_FULL * sun } else { 0.0 };
            let vapour_air = rh * saturation_pressure(air_k);

            // The surface's temperature from its energy balance (sun, sky, air), less the latent
            // heat of the water it exchanges.
            let dry_surface_c =
                air_c + (absorbed - radiative * (air_c - sky_k + c::KELVIN)) / (radiative + p.heat_transfer);
            let latent = 13550.0 - 10.22 * (dry_surface_c + c::KELVIN);
            let sorption_heat = 5040.0 * (-14.0 * self.moisture[0]).exp();
            let latent_transfer = (vapour_factor * c::AP / 0.24) * latent / 18.0;
            self.temp_c[0] = dry_surface_c
                - latent_transfer * (dry_surface_c - air_c) / (radiative + p.heat_transfer + latent_transfer);
            let surface_k = self.temp_c[0] + c::KELVIN;
            let (c1, c2) = isotherm(self.temp_c[0]);
            self.fsp = c1 * c::FSP_ARG.powf(c2);
            let free_range = self.moisture_cap - self.fsp;
            let ps_surface = saturation_pressure(surface_k);
            let vapour_surface = (vapour_air
                + c::AP * p.pressure * (latent / (latent + sorption_heat)) * (air_k - surface_k))
                .max(0.000001);
            self.surface_rh = (vapour_surface / ps_surface).min(c::SURFACE_RH_MAX);
            self.surface_emc = c1 * (-(1.0 - self.surface_rh).ln()).powf(c2);
            let viscosity = || 0.00439 + 0.00000177 * (338.76 - surface_k).powf(2.1237); // cm²/s

            // The surface node: rain; else free-water evaporation or condensation above the
            // fibre saturation point; else condensation below the dew point; else sorption
            // toward the surface's equilibrium through a mass-transfer Biot number.
            let mut stagnant = false;
            if rain > 0.0 {
                self.temp_c[0] = dry_surface_c;
                self.surface_rh = c::SURFACE_RH_MAX;
                if rain >= p.storm_cm {
                    self.film = p.water_film;
                    self.moisture[0] = p.max_local_moisture;
                } else {
                    self.film = 0.0;
                    self.moisture[0] = (self.moisture[0] + uptake).min(p.max_local_moisture);
                    self.saturation[0] = ((self.moisture[0] - self.fsp) / free_range).max(0.0);
                }
            } else {
                self.film = 0.0;
                let vapour_dew = saturation_pressure(dew_k);
                let w_old = self.moisture[0];
                if w_old > self.fsp {
                    self.surface_rh = c::SURFACE_RH_MAX;
                    let rate = if self.temp_c[0] <= dew_c && ps_surface > vapour_dew {
                        0.0
                    } else {
                        evaporation_factor * (ps_surface - vapour_dew) / p.pressure
                    };
                    let mut w = w_old - rate * 2.0 * dt;
                    if rate > 0.0 {
                        w -= dt * capillary / viscosity();
                    }
                    w = w.min(p.max_local_moisture);
                    self.moisture[0] = w;
                    if w > w_old {
                        self.saturation[0] = (w - self.fsp) / free_range;
                    } else if w == w_old {
                        stagnant = true;
                    } else {
                        self.saturation[0] = ((w - self.fsp) / free_range).max(0.0);
                    }
                } else if self.temp_c[0] <= dew_c {
                    let rate = if vapour_surface > vapour_dew {
                        0.0
                    } else {
                        evaporation_factor * (vapour_surface - vapour_dew) / p.pressure
                    };
                    self.moisture[0] = w_old - rate * 2.0 * dt;
                    self.saturation[0] = ((self.moisture[0] - self.fsp) / free_range).max(0.0);
                } else if w_old != self.surface_emc {
                    let rate = if w_old > self.surface_emc { p.desorption_rate } else { p.adsorption_rate };
                    let biot = rate * dx / self.diffusivity[0];
                    self.moisture[0] = (self.moisture[1] + biot * self.surface_emc) / (1.0 + biot);
                    self.saturation[0] = 0.0;
                }
            }

            // The interior: one explicit finite-volume step of radial diffusion for free water,
            // bound water and heat, from the values at the start of the step.
            old_w.copy_from_slice(&self.moisture);
            old_s.copy_from_slice(&self.saturation);
            old_t.copy_from_slice(&self.temp_c);
            let radius_of = &self.radius_of;
            let step_of = |coef: &[f64], old: &[f64], i: usize| {
                let (e, w) = (coef[i + 1] / dx, coef[i - 1] / dx);
                let r = radius_of[i] * dx / dt;
                (e * old[i + 1] + w * old[i - 1] + r * old[i]) / (e + w + r)
            };
            if !stagnant {
                for i in 0..n {
                    let sat = (self.moisture[i] - self.fsp) / free_range;
                    self.saturation[i] = sat.max(0.0);
                    free_water[i] = if sat > c::SAT_IRREDUCIBLE && sat < c::SAT_CRITICAL {
                        let permeability = c::PERMEABILITY_CM2 * (2.0 * (sat / c::SAT_CRITICAL).sqrt() - 1.0);
                        permeability / (viscosity() * free_range)
                            * radius_of[i]
                            * free_water_factor
                            * (c::SAT_CRITICAL / sat).powf(1.5)
                    } else {
                        0.0
                    };
                    bound[i] = radius_of[i] * self.diffusivity[i];
                }
                for i in 1..n - 1 {
                    self.saturation[i] = step_of(&free_water, &old_s, i).min(1.0);
                }
                self.saturation[n - 1] = self.saturation[n - 2];
                // Liquid runs continuously through the stick only while every interior node is
                // at or above the irreducible saturation: then free water sets the moisture.
                if (1..n - 1).all(|i| self.saturation[i] >= c::SAT_IRREDUCIBLE) {
                    for i in 1..n - 1 {
                        self.moisture[i] = (self.fsp + self.saturation[i] * free_range).min(p.max_local_moisture);
                    }
                } else {
                    for i in 1..n - 1 {
                        self.moisture[i] = step_of(&bound, &old_w, i).min(p.max_local_moisture);
                    }
                }
                self.moisture[n - 1] = self.moisture[n - 2];
            }
            for i in 1..n - 1 {
                self.temp_c[i] = step_of(&self.heat, &old_t, i).min(c::NODE_MAX_C);
            }
            self.temp_c[n - 1] = self.temp_c[n - 2];

            if next_diffusivity - t_h < 0.5 * dt {
                self.update_diffusivity();
                next_diffusivity += p.diffusivity_every_h;
            }
            t_h += dt;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn weather(air_c: f64, rh: f64, solar_w_m2: f64) -> StickWeather {
        StickWeather { air_c, rh, solar_w_m2, rain_cum_cm: 0.0 }
    }

    #[test]
    fn volume_shares_sum_to_one() {
        for p in [StickParams::ten_hour(), StickParams::hundred_hour()] {
            let vs: f64 = Stick::new(p, weather(20.0, 0.3, 0.0), 0.1).volume_share.iter().sum();
            assert!((vs - 1.0).abs() < 1e-12, "{vs}");
        }
    }

    /// Held in constant shade, a stick tends to one equilibrium from above and from below, the
    /// thin one faster. At night the surface runs cooler than the air (it radiates to a 3 °C
    /// sky), so that equilibrium is wetter than the isotherm's at the air's humidity, but not by
    /// more than a few percent.
    #[test]
    fn a_stick_in_steady_air_goes_to_equilibrium() {
        let air = weather(20.0, 0.5, 0.0);
        let (c1, c2) = isotherm(20.0);
        let emc_air = c1 * (-(1.0f64 - 0.5).ln()).powf(c2);
        let mut ends = Vec::new();
        for start in [0.03, 0.25] {
            let mut thin = Stick::new(StickParams::ten_hour(), air, start);
            let mut thick = Stick::new(StickParams::hundred_hour(), air, start);
            for hour in 1..=24 * 20 {
                assert!(thin.advance(1.0, air));
                assert!(thick.advance(1.0, air));
                if hour == 6 {
                    let (a, b) = ((thin.mean_moisture() - start).abs(), (thick.mean_moisture() - start).abs());
                    assert!(a > 2.0 * b && b > 0.0, "from {start}, 6 h: the 10-h moved {a}, the 100-h {b}");
                }
            }
            let (a, b) = (thin.mean_moisture(), thick.mean_moisture());
            for m in [a, b] {
                assert!(m > emc_air && m < emc_air + 0.05, "from {start}: {m} vs the air's EMC {emc_air}");
            }
            ends.push((a, b));
        }
        assert!((ends[0].0 - ends[1].0).abs() < 0.002, "10-h from below and above: {:?}", ends);
        assert!((ends[0].1 - ends[1].1).abs() < 0.005, "100-h from below and above: {:?}", ends);
    }

    #[test]
    fn sun_dries_and_rain_wets() {
        let mut shade = Stick::new(StickParams::ten_hour(), weather(25.0, 0.3, 0.0), 0.08);
        let mut sun = shade.clone();
        let mut rain = shade.clone();
        for h in 1..=6 {
            shade.advance(1.0, weather(25.0, 0.3, 0.0));
            sun.advance(1.0, weather(25.0, 0.3, 800.0));
            rain.advance(1.0, StickWeather { rain_cum_cm: 0.2 * h as f64, ..weather(25.0, 0.3, 0.0) });
        }
        assert!(
            sun.mean_moisture() < shade.mean_moisture() - 0.005,
            "{} {}",
            sun.mean_moisture(),
            shade.mean_moisture()
        );
        assert!(
            rain.mean_moisture() > shade.mean_moisture() + 0.05,
            "{} {}",
            rain.mean_moisture(),
            shade.mean_moisture()
        );
        assert!(rain.mean_moisture() <= StickParams::ten_hour().max_local_moisture);
    }

    #[test]
    fn bad_weather_is_skipped() {
        let mut s = Stick::new(StickParams::ten_hour(), weather(20.0, 0.3, 0.0), 0.1);
        let before = s.mean_moisture();
        assert!(!s.advance(0.0, weather(20.0, 0.3, 0.0)));
        assert!(!s.advance(1.0, weather(20.0, 0.0, 0.0)));
        assert!(!s.advance(1.0, weather(55.0, 0.3, 0.0)));
        assert!(!s.advance(1.0, weather(20.0, 0.3, f64::NAN)));
        assert_eq!(s.mean_moisture(), before);
    }
}
