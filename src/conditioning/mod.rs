//! Dead-fuel moisture conditioning: the 1-h, 10-h and 100-h moistures of a landscape's fuels
//! followed through a station's weather (temperature, humidity, cloud, rain) and the sun, as
//! FARSITE does it.
//!
//! - [`stick`]: Nelson's (2000) fuel stick.
//! - [`solar`]: the sun on a site.
//! - here: the pipeline. From the first station record (records before the start of the fire
//!   condition the fuels before it) to one step past the end, a 10-h stick steps every 60 min
//!   and a 100-h stick every 120 min, at each *site class* of the landscape (elevation in bands
//!   of 200 m, slope in 10°, aspect in 45°, canopy cover in 15 %, FARSITE's classes) and for
//!   each distinct set of initial moistures. The station's temperature and humidity are moved to
//!   the class's elevation (Rothermel et al. 1986: 5.5 °F and 1.1 °F of dew point per 1000 ft);
//!   slope, aspect and cover shade the sun. The 1-h moisture is FARSITE's, made from the 10-h
//!   stick: (4 × its surface equilibrium + its mean) / 5. Moistures between steps are linear in
//!   time. Live moistures stay as given.
//!
//! Where firefront departs from FARSITE (each a choice for the physics over a quirk, and said
//! in `docs/weather.md`): a cell takes its nearest class (FARSITE interpolates between classes,
//! across elevation with the wrong pair of values); every distinct set of initial moistures is
//! conditioned from its own values (FARSITE groups fuel models whose values lie within 3, 4 and
//! 8 % and starts the group from its first model's); rain in the first step counts; the moisture
//! just after t = 0 is the conditioned one (FARSITE restarts from the initial values there when
//! a conditioning period comes before the fire); the station's elevation is not rounded to
//! whole feet.

pub mod daily;
pub mod solar;
pub mod stick;

use crate::behave::surface::FuelMoisture;
use crate::landscape::Landscape;
use crate::weather::clock::civil_from_days;
use crate::weather::{MoistureTable, StationWeather};
use rayon::prelude::*;
use solar::SunSite;
use std::collections::HashMap;
use stick::{Stick, StickParams, StickWeather};

/// The 10-h and 100-h sticks' steps, min.
pub const TEN_HOUR_STEP_MIN: f64 = 60.0;
pub const HUNDRED_HOUR_STEP_MIN: f64 = 120.0;
/// FARSITE's class widths: elevation (m), slope (°), aspect (°), canopy cover (%), and the
/// highest slope and cover classes.
const ELEVATION_BAND_M: f64 = 200.0;
const SLOPE_CLASS_DEG: f64 = 10.0;
const ASPECT_CLASS_DEG: f64 = 45.0;
const COVER_CLASS_PCT: f64 = 15.0;
const SLOPE_MAX_DEG: f64 = 50.0;
const COVER_MAX_PCT: f64 = 80.0;
/// How long the last station record holds, min (FARSITE's 6 h; after that it still holds).
const LAST_RECORD_SPAN_MIN: f64 = 360.0;
/// The most site classes × moisture sets conditioned (each is two sticks).
pub const MAX_STICK_SETS: usize = 200_000;
/// The most steps (a year of 10-h steps, the weather streams' span).
const MAX_STEPS: usize = 366 * 24 + 2;

/// One site class: what changes the weather and the sun a stick there sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SiteClass {
    pub elevation_m: f64,
    pub slope_deg: f64,
    pub aspect_deg: f64,
    pub canopy_cover_pct: f64,
}

/// The weather a stick sees over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StepWeather {
    air_f: f64,
    rh_pct: f64,
    cloud_pct: f64,
    rain_cum_cm: f64,
    /// Month, day and whole hour of the step's start (for the sun).
    month: u32,
    day: u32,
    hour: u32,
}

/// Fuel codes fires burn beside a map's own ([`ConditionedMoisture::condition_with`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct OtherCodes<'a> {
    /// Another fuel map's code per cell, on the map's grid (the truth's, where it burns
    /// another map): its burnable cells are classed too.
    pub per_cell: Option<&'a [u16]>,
    /// Codes any cell may be burned as (an ensemble's fuel swaps).
    pub anywhere: &'a [u16],
}

/// The conditioned dead moistures of a landscape over the run.
#[derive(Debug, Clone)]
pub struct ConditionedMoisture {
    /// Minutes since the start of the fire at which conditioning starts (≤ 0).
    pub start_min: f64,
    pub sites: Vec<SiteClass>,
    /// Per cell, its site class.
    cell_site: Vec<u32>,
    /// The distinct initial (1-h, 10-h, 100-h) sets, and each fuel code's.
    sets: Vec<[f64; 3]>,
    set_of_code: HashMap<u16, usize>,
    /// Per 10-h step end (start + 60 k, k = 0 the initial values), per (site, set): the 10-h
    /// stick's mean moisture and surface equilibrium, g/g.
    ten: Vec<Vec<(f64, f64)>>,
    /// Per 100-h step end (start + 120 k), per (site, set): the 100-h stick's mean moisture.
    hundred: Vec<Vec<f64>>,
    /// Stick steps whose weather lay outside the model's range (humidity below 0.1 %, air
    /// below −40 or above 50 °C): the stick held its moisture over them, as FARSITE's does.
    pub skipped_steps: usize,
}

/// The site class of a cell's layers (NaN layers count as flat, open ground at the lowest
/// elevation).
fn class_of(
    elevation_m: f32,
    slope_pct: f32,
    aspect_deg: f32,
    cover_pct: f32,
    elevation_lo_m: f64,
) -> (u32, u32, u32, u32) {
    let ok = |v: f32| if v.is_finite() { v as f64 } else { 0.0 };
    let e = ((ok(elevation_m) - elevation_lo_m).max(0.0) / ELEVATION_BAND_M).round();
    let slope_deg = (ok(slope_pct).max(0.0) / 100.0).atan().to_degrees().min(SLOPE_MAX_DEG);
    let s = (slope_deg / SLOPE_CLASS_DEG).round();
    let a = (ok(aspect_deg).rem_euclid(360.0) / ASPECT_CLASS_DEG).round() as u32 % 8;
    let c = (ok(cover_pct).clamp(0.0, COVER_MAX_PCT) / COVER_CLASS_PCT)
        .round()
        .min((COVER_MAX_PCT / COVER_CLASS_PCT).floor());
    (e.min(1e6) as u32, s as u32, a, c as u32)
}

/// A station's temperature (°F) and humidity (%) moved `rise_ft` feet up (negative: down), as
/// FARSITE does after Rothermel et al. (1986): the air cools 5.5 °F and the dew point 1.1 °F per
/// 1000 ft; the humidity follows from the two, at most 99 %.
pub fn site_air(air_f: f64, rh_pct: f64, rise_ft: f64) -> (f64, f64) {
    let dew = -398.0 - 7469.0 / ((rh_pct / 100.0).ln() - 7469.0 / (air_f + 398.0));
    let t = air_f - 5.5 * rise_ft / 1000.0;
    let d = dew - 1.1 * rise_ft / 1000.0;
    let rh = 100.0 * (7469.0 * (1.0 / (t + 398.0) - 1.0 / (d + 398.0))).exp();
    (t, rh.min(99.0))
}

/// The station's weather over (`a_min`, `b_min`]: temperature, humidity and cloud weighted by
/// the time each record covers in the window (a record holds until the next, the last for
/// 6 h and then on), cloud in whole percent, rain summed from `from_min` to `b_min` with each
/// record's rain spread over its span.
fn step_weather(station: &StationWeather, from_min: f64, a_min: f64, b_min: f64) -> StepWeather {
    let rows = &station.rows;
    let span_end = |k: usize| rows.get(k + 1).map_or(rows[k].t_min + LAST_RECORD_SPAN_MIN, |r| r.t_min);
    // a `.wtr`'s hours hold the weather at their end: the step takes its last hour's, and the
    // sun at its end
    let window_start = a_min;
    let (a_min, sun_min) =
        if station.weather_at_step_end { (b_min - TEN_HOUR_STEP_MIN, b_min) } else { (a_min, a_min) };
    let mut wet_rh = None;
    let (mut w, mut t, mut h, mut cl) = (0.0, 0.0, 0.0, 0.0);
    let mut rain_mm = 0.0;
    for (k, r) in rows.iter().enumerate() {
        let end = if k + 1 == rows.len() { f64::INFINITY } else { span_end(k) };
        let overlap = (end.min(b_min) - r.t_min.max(a_min)).max(0.0);
        if overlap > 0.0 {
            w += overlap;
            t += overlap * (r.air_c * 1.8 + 32.0);
            h += overlap * r.rh_pct.min(99.0);
            cl += overlap * r.cloud_pct;
        }
        if r.precip_mm > 0.0 && r.t_min >= window_start && r.t_min < b_min {
            wet_rh = wet_rh.or(Some(r.wet_rh_pct));
        }
        let rain_span = span_end(k) - r.t_min;
        if rain_span > 0.0 {
            let wet = (span_end(k).min(b_min) - r.t_min.max(from_min)).max(0.0);
            rain_mm += r.precip_mm * wet / rain_span;
        }
    }
    let first = &rows[0];
    let (air_f, mut rh_pct, mut cloud_pct) = if w > 0.0 {
        (t / w, h / w, (cl / w).trunc())
    } else {
        (first.air_c * 1.8 + 32.0, first.rh_pct.min(99.0), first.cloud_pct.trunc())
    };
    // a rainy step of a stream that sets the humidity of rain (a `.wtr`'s): humid and overcast
    if let Some(Some(rh)) = wet_rh {
        rh_pct = rh;
        cloud_pct = 100.0;
    }
    // the clock at the window's start, from the first record's
    let wall = first.clock.wall_min + (sun_min - first.t_min);
    let days = (wall / 1440.0).floor();
    let (_, month, day) = civil_from_days(days as i64);
    let hour = ((wall - days * 1440.0) / 60.0).floor().clamp(0.0, 23.0) as u32;
    StepWeather { air_f, rh_pct, cloud_pct, rain_cum_cm: rain_mm / 10.0, month, day, hour }
}

impl ConditionedMoisture {
    /// Condition the dead moistures of `land`'s burnable codes (`moisture`, the initial values)
    /// through `station` until `end_min` (the end of the run), the sun at `latitude_deg`.
    /// `burnable(code)` says which codes burn. Errors name what is wrong.
    pub fn condition(
        land: &Landscape,
        station: &StationWeather,
        latitude_deg: f64,
        moisture: &MoistureTable,
        burnable: impl Fn(u16) -> bool,
        end_min: f64,
    ) -> Result<Self, String> {
        Self::condition_with(land, OtherCodes::default(), station, latitude_deg, moisture, burnable, end_min)
    }

    /// [`Self::condition`] where fires burn `other` codes beside the map's: a cell is classed
    /// where its code or its `other.per_cell` code burns, and every code either gives, or
    /// `other.anywhere` lists, gets its set of initial moistures (a code with none would be
    /// read as the first set's).
    pub fn condition_with(
        land: &Landscape,
        other: OtherCodes<'_>,
        station: &StationWeather,
        latitude_deg: f64,
        moisture: &MoistureTable,
        burnable: impl Fn(u16) -> bool,
        end_min: f64,
    ) -> Result<Self, String> {
        if station.rows.is_empty() {
            return Err("the weather stream has no temperature and humidity records".into());
        }
        if !(-90.0..=90.0).contains(&latitude_deg) {
            return Err(format!("latitude {latitude_deg}° is outside [−90, 90]"));
        }
        let start_min = station.rows[0].t_min.min(0.0);
        let steps = ((end_min.max(0.0) - start_min) / TEN_HOUR_STEP_MIN).ceil() as usize + 1;
        if steps > MAX_STEPS {
            return Err(format!(
                "conditioning from {:.0} min to {:.0} min is over {MAX_STEPS} hourly steps",
                start_min, end_min
            ));
        }
        // which codes burn, asked once per code present (not once per cell)
        let mut code_burns: Vec<Option<bool>> = vec![None; 1 << 16];
        let per_cell = other.per_cell.filter(|c| c.len() == land.fuel_model.len());
        for &c in land.fuel_model.iter().chain(per_cell.unwrap_or(&[])).chain(other.anywhere) {
            code_burns[c as usize].get_or_insert_with(|| burnable(c));
        }
        let burnable = |c: u16| code_burns[c as usize] == Some(true);
        let codes: Vec<u16> = (0..=u16::MAX).filter(|&c| burnable(c)).collect();
        // a cell burns where its code or its other map's does
        let cell_burns = |i: usize| burnable(land.fuel_model[i]) || per_cell.is_some_and(|c| burnable(c[i]));
        // site classes present on burnable cells
        let elevation_lo_m = land
            .elevation_m
            .iter()
            .enumerate()
            .filter(|&(i, e)| e.is_finite() && cell_burns(i))
            .map(|(_, &e)| e as f64)
            .fold(f64::INFINITY, f64::min);
        let elevation_lo_m = if elevation_lo_m.is_finite() { elevation_lo_m } else { 0.0 };
        let mut index_of: HashMap<(u32, u32, u32, u32), u32> = HashMap::new();
        let mut sites = Vec::new();
        // (u32::MAX: a cell that does not burn)
        let mut cell_site = vec![u32::MAX; land.fuel_model.len()];
        for i in 0..land.fuel_model.len() {
            if !cell_burns(i) {
                continue;
            }
            let k = class_of(
                land.elevation_m[i],
                land.slope_pct[i],
                land.aspect_deg[i],
                land.canopy_cover_pct.get(i).copied().unwrap_or(0.0),
                elevation_lo_m,
            );
            let n = index_of.len() as u32;
            cell_site[i] = *index_of.entry(k).or_insert_with(|| {
                sites.push(SiteClass {
                    elevation_m: elevation_lo_m + k.0 as f64 * ELEVATION_BAND_M,
                    slope_deg: k.1 as f64 * SLOPE_CLASS_DEG,
                    aspect_deg: k.2 as f64 * ASPECT_CLASS_DEG,
                    canopy_cover_pct: k.3 as f64 * COVER_CLASS_PCT,
                });
                n
            });
        }
        if sites.is_empty() {
            sites.push(SiteClass {
                elevation_m: elevation_lo_m,
                slope_deg: 0.0,
                aspect_deg: 0.0,
                canopy_cover_pct: 0.0,
            });
        }
        // distinct initial dead moistures
        let mut sets: Vec<[f64; 3]> = Vec::new();
        let mut set_of_code = HashMap::new();
        for code in codes {
            let m = moisture.for_model(code);
            let v = [m.m1h_pct / 100.0, m.m10h_pct / 100.0, m.m100h_pct / 100.0];
            let k = match sets.iter().position(|s| *s == v) {
                Some(k) => k,
                None => {
                    sets.push(v);
                    sets.len() - 1
                }
            };
            set_of_code.insert(code, k);
        }
        if sets.is_empty() {
            let m = moisture.default;
            sets.push([m.m1h_pct / 100.0, m.m10h_pct / 100.0, m.m100h_pct / 100.0]);
        }
        let cells = sites.len() * sets.len();
        if cells > MAX_STICK_SETS {
            return Err(format!(
                "{} site classes × {} moisture sets is over {MAX_STICK_SETS} sticks to condition",
                sites.len(),
                sets.len()
            ));
        }
        // the stored series (10-h mean and surface per step, 100-h per two) and the sticks,
        // checked against the memory budget before any is allocated
        let series_bytes = cells as f64 * (steps as f64 + 1.0) * (16.0 + 4.0)
            + 2.0 * cells as f64 * (std::mem::size_of::<Stick>() as f64 + 11.0 * 4.0 * 8.0);
        let (limit, source) = crate::budget::budget();
        if series_bytes > limit as f64 {
            return Err(format!(
                "{} site classes × {} moisture sets over {steps} hours would need {}, more than the memory budget of {} ({source})",
                sites.len(),
                sets.len(),
                crate::budget::human(series_bytes),
                crate::budget::human(limit as f64)
            ));
        }
        let station_m = if station.elevation_m.is_finite() { Some(station.elevation_m) } else { None };
        let stick_weather = |site: &SiteClass, w: &StepWeather| {
            let rise_ft = station_m.map_or(0.0, |z| (site.elevation_m - z) * 3.2808);
            let (t_f, rh) = site_air(w.air_f, w.rh_pct, rise_ft);
            let sun = SunSite {
                latitude_deg,
                elevation_m: site.elevation_m,
                slope_deg: site.slope_deg,
                aspect_deg: site.aspect_deg,
                canopy_cover_pct: site.canopy_cover_pct,
            };
            StickWeather {
                air_c: (t_f - 32.0) / 1.8,
                rh: rh / 100.0,
                solar_w_m2: solar::radiation_w_m2(&sun, w.month, w.day, w.hour, w.cloud_pct),
                rain_cum_cm: w.rain_cum_cm,
            }
        };
        let mut ten = Vec::with_capacity(steps + 1);
        ten.push((0..cells).map(|k| (sets[k % sets.len()][1], sets[k % sets.len()][0])).collect::<Vec<_>>());
        let mut hundred = vec![(0..cells).map(|k| sets[k % sets.len()][2]).collect::<Vec<_>>()];
        // each stick starts at its initial moisture (of size `size`) under its first step's
        // weather, dry (that step's rain falls on it)
        let start = |p: StickParams, weather: &[StickWeather], size: usize| -> Vec<Stick> {
            (0..cells)
                .map(|j| {
                    let w = StickWeather { rain_cum_cm: 0.0, ..weather[j / sets.len()] };
                    Stick::new(p, w, sets[j % sets.len()][size])
                })
                .collect()
        };
        // every stick on its own: in parallel, the same values on any number of threads; each
        // stick's (mean moisture, surface equilibrium), and how many skipped the step
        let step = |sticks: &mut Vec<Stick>, hours: f64, weather: &[StickWeather]| -> (Vec<(f64, f64)>, usize) {
            let out: Vec<(f64, f64, bool)> = sticks
                .par_iter_mut()
                .enumerate()
                .map(|(j, s)| {
                    let ok = s.advance(hours, weather[j / sets.len()]);
                    (s.mean_moisture(), s.surface_emc(), ok)
                })
                .collect();
            let skipped = out.iter().filter(|v| !v.2).count();
            (out.into_iter().map(|(m, e, _)| (m, e)).collect(), skipped)
        };
        let mut ten_sticks: Vec<Stick> = Vec::new();
        let mut hundred_sticks: Vec<Stick> = Vec::new();
        let mut skipped_steps = 0;
        for k in 1..=steps {
            let b = start_min + k as f64 * TEN_HOUR_STEP_MIN;
            let w = step_weather(station, start_min, b - TEN_HOUR_STEP_MIN, b);
            let weather: Vec<StickWeather> = sites.iter().map(|s| stick_weather(s, &w)).collect();
            if k == 1 {
                ten_sticks = start(StickParams::ten_hour(), &weather, 1);
            }
            let (values, skipped) = step(&mut ten_sticks, TEN_HOUR_STEP_MIN / 60.0, &weather);
            skipped_steps += skipped;
            ten.push(values);
            if k % 2 == 0 {
                let w = step_weather(station, start_min, b - HUNDRED_HOUR_STEP_MIN, b);
                let weather: Vec<StickWeather> = sites.iter().map(|s| stick_weather(s, &w)).collect();
                if k == 2 {
                    hundred_sticks = start(StickParams::hundred_hour(), &weather, 2);
                }
                let (values, skipped) = step(&mut hundred_sticks, HUNDRED_HOUR_STEP_MIN / 60.0, &weather);
                skipped_steps += skipped;
                hundred.push(values.into_iter().map(|(m, _)| m).collect());
            }
        }
        Ok(Self { start_min, sites, cell_site, sets, set_of_code, ten, hundred, skipped_steps })
    }

    /// The site class of cell `index` (`u32::MAX` for a cell that does not burn; the moistures
    /// of such a "class" are the last class's).
    pub fn site_of(&self, index: usize) -> u32 {
        self.cell_site.get(index).copied().unwrap_or(u32::MAX)
    }

    /// The site class most burnable cells have, and the share of them it holds.
    pub fn most_common_site(&self) -> (u32, f64) {
        self.most_common_site_where(|_| true)
    }

    /// [`Self::most_common_site`] among the cells `keep` keeps (by index): a map's own burnable
    /// cells where another map's were conditioned too.
    pub fn most_common_site_where(&self, keep: impl Fn(usize) -> bool) -> (u32, f64) {
        let mut count = vec![0usize; self.sites.len()];
        for (i, &s) in self.cell_site.iter().enumerate() {
            if !keep(i) {
                continue;
            }
            if let Some(c) = count.get_mut(s as usize) {
                *c += 1;
            }
        }
        let total: usize = count.iter().sum();
        let (k, n) = count.iter().enumerate().max_by_key(|&(k, &n)| (n, std::cmp::Reverse(k))).unwrap_or((0, &0));
        (k as u32, if total > 0 { *n as f64 / total as f64 } else { 1.0 })
    }

    /// The dead moistures (1-h, 10-h, 100-h, %) of fuel `code` at site class `site` and time
    /// `t_min`, linear between steps and held after the last.
    pub fn dead_pct(&self, code: u16, site: u32, t_min: f64) -> [f64; 3] {
        self.dead_pct_of_set(self.set_of_code.get(&code).copied().unwrap_or(0), site, t_min)
    }

    /// [`Self::dead_pct`] for the fuels of initial-moisture set `set` ([`Self::initial_sets`]).
    pub fn dead_pct_of_set(&self, set: usize, site: u32, t_min: f64) -> [f64; 3] {
        let set = set.min(self.sets.len() - 1);
        let j = (site as usize).min(self.sites.len() - 1) * self.sets.len() + set;
        let lerp = |series_len: usize, step: f64, v: &dyn Fn(usize) -> f64| {
            let x = ((t_min - self.start_min) / step).max(0.0);
            let k = (x.floor() as usize).min(series_len - 1);
            if k + 1 >= series_len {
                return v(series_len - 1);
            }
            let f = x - k as f64;
            v(k) + f * (v(k + 1) - v(k))
        };
        let m10 = lerp(self.ten.len(), TEN_HOUR_STEP_MIN, &|k| self.ten[k][j].0);
        let e10 = lerp(self.ten.len(), TEN_HOUR_STEP_MIN, &|k| self.ten[k][j].1);
        let m100 = lerp(self.hundred.len(), HUNDRED_HOUR_STEP_MIN, &|k| self.hundred[k][j]);
        [100.0 * (4.0 * e10 + m10) / 5.0, 100.0 * m10, 100.0 * m100]
    }

    /// `base` (a fuel's given moistures: its live ones stay) with the dead ones conditioned.
    pub fn moisture(&self, base: FuelMoisture, code: u16, site: u32, t_min: f64) -> FuelMoisture {
        let [m1, m10, m100] = self.dead_pct(code, site, t_min);
        FuelMoisture { m1h_pct: m1, m10h_pct: m10, m100h_pct: m100, ..base }
    }

    /// The last 10-h step's end, minutes since the start of the fire: later times hold its
    /// moistures.
    pub fn end_min(&self) -> f64 {
        self.start_min + self.ten.len().saturating_sub(1) as f64 * TEN_HOUR_STEP_MIN
    }

    /// The distinct sets of initial moistures conditioned.
    pub fn sets(&self) -> usize {
        self.sets.len()
    }

    /// The initial (1-h, 10-h, 100-h) moistures of each set, %, and the fuel codes of each.
    pub fn initial_sets(&self) -> Vec<([f64; 3], Vec<u16>)> {
        let mut codes: Vec<Vec<u16>> = vec![Vec::new(); self.sets.len()];
        for (&code, &k) in &self.set_of_code {
            codes[k].push(code);
        }
        self.sets
            .iter()
            .zip(codes)
            .map(|(v, mut c)| {
                c.sort_unstable();
                (v.map(|x| 100.0 * x), c)
            })
            .collect()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Rothermel et al.'s adjustment: going up cools the air and raises its humidity (the dew
    /// point falls less than the air), and going up then down returns to the start.
    #[test]
    fn site_air_follows_the_lapse_rates() {
        let (t, rh) = site_air(77.0, 25.0, 1000.0);
        assert!((t - 71.5).abs() < 1e-12);
        assert!(rh > 25.0 && rh < 35.0, "{rh}");
        let (t2, rh2) = site_air(t, rh, -1000.0);
        assert!((t2 - 77.0).abs() < 1e-12 && (rh2 - 25.0).abs() < 1e-9, "{t2} {rh2}");
        assert_eq!(site_air(60.0, 98.0, 5000.0).1, 99.0);
    }

    /// A hot, dry, clear afternoon from noon, hourly.
    pub(crate) fn dry_afternoon() -> StationWeather {
        use crate::weather::{clock::ClockTime, StationObservation};
        let rows = (0..5)
            .map(|h| StationObservation {
                t_min: 60.0 * h as f64,
                clock: ClockTime::from_civil(2026, 7, 14, 12 + h, 0),
                air_c: 32.0,
                rh_pct: 12.0,
                precip_mm: 0.0,
                cloud_pct: 0.0,
                wet_rh_pct: None,
            })
            .collect();
        StationWeather { elevation_m: f64::NAN, rows, weather_at_step_end: false }
    }

    /// Another map's codes (a truth on its own fuel map, the members' swapped models): its
    /// burnable cells get the site classes conditioning that map alone gives them (here an
    /// east-facing slope the map calls rock), and a code only the other map or the swaps burn,
    /// with initial moistures of its own, gets its own set, not the first set's.
    #[test]
    fn another_maps_codes_are_conditioned_as_that_map_alone_would_be() {
        use crate::landscape::{Landscape, LandscapeGrid};
        let grid = LandscapeGrid { ncols: 4, nrows: 1, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
        let mut map = Landscape::uniform(grid, 102, 0.0, 0.0);
        // the east half: a 40 % east-facing slope, rock (99) on the map, GR3 in the truth
        for i in 2..4 {
            map.slope_pct[i] = 40.0;
            map.aspect_deg[i] = 90.0;
            map.fuel_model[i] = 99;
        }
        let mut truth = map.clone();
        truth.fuel_model[2..4].fill(103);
        let m = |d: f64| FuelMoisture {
            m1h_pct: d,
            m10h_pct: d + 1.0,
            m100h_pct: d + 2.0,
            herb_pct: 60.0,
            woody_pct: 90.0,
        };
        let mut table = MoistureTable::uniform(m(6.0));
        table.by_model.insert(102, m(9.0));
        let burns = |c: u16| c != 99;
        let station = dry_afternoon();
        let run = |land: &Landscape, other: OtherCodes<'_>| {
            ConditionedMoisture::condition_with(land, other, &station, 39.0, &table, burns, 240.0).unwrap()
        };
        let alone = run(&truth, OtherCodes::default());
        let both = run(&map, OtherCodes { per_cell: Some(&truth.fuel_model), anywhere: &[] });
        let map_only = run(&map, OtherCodes::default());
        assert_eq!(map_only.site_of(3), u32::MAX, "the map alone does not class its rock");
        assert_eq!(alone.sites.len(), 2, "flat and the east slope");
        for i in 0..4 {
            assert_eq!(both.sites[both.site_of(i) as usize], alone.sites[alone.site_of(i) as usize], "cell {i}");
            for t in [0.0, 90.0, 200.0] {
                let (s, a) = (both.site_of(i), alone.site_of(i));
                assert_eq!(both.dead_pct(truth.fuel_model[i], s, t), alone.dead_pct(truth.fuel_model[i], a, t));
            }
        }
        // GR3 (the default's 6 %) against GR2's 9 %: without it in the codes it reads GR2's set
        let gr3 = |c: &ConditionedMoisture| c.dead_pct(103, 0, 0.0)[1];
        assert!((gr3(&map_only) - 10.0).abs() < 1e-9, "the first set's 10-h: {}", gr3(&map_only));
        let swaps = run(&map, OtherCodes { per_cell: None, anywhere: &[103] });
        assert!((gr3(&swaps) - 7.0).abs() < 1e-9, "its own 10-h: {}", gr3(&swaps));
        assert!((gr3(&both) - 7.0).abs() < 1e-9);
        assert_eq!(swaps.sites, map_only.sites, "swapped codes add no cells");
    }

    #[test]
    fn classes_round_to_farsites_widths() {
        assert_eq!(class_of(100.0, 0.0, 0.0, 0.0, 100.0), (0, 0, 0, 0));
        // 30 % is 16.7°: class 20°; aspect 350° is north; 95 % cover is the top class (75 %)
        assert_eq!(class_of(410.0, 30.0, 350.0, 95.0, 100.0), (2, 2, 0, 5));
        assert_eq!(class_of(f32::NAN, f32::NAN, f32::NAN, f32::NAN, 0.0), (0, 0, 0, 0));
    }
}
