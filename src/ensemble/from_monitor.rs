//! A `firefront monitor` run read back as the start of a forecast (`forecast --from-monitor DIR`).
//!
//! The input is `DIR/state.json`, the monitor's final state: `t_min`, `seed`, `historical`,
//! `uavs`, `scenario_toml`, `sws_ring`, `true_ring`. Every key is required and checked (type,
//! range, finite coordinates near the domain, rings of at least 3 vertices); a problem names the
//! file and the key, never a silent default. Ring coordinates are taken to the millimetre, as
//! perimeters.csv has them. Keys this reader does not know are ignored, so a
//! later monitor may add to the file. `--from-min` earlier than the state's time takes the last
//! snapshot at or before it from `DIR/perimeters.csv` (the state holds only the end; a state
//! `monitor --state-at` kept, `DIR/states/<T>min`, is read as a run of its own: the forecast's
//! CLI points there first, [`kept_state_dir`]). A run
//! without `state.json` (an older firefront) is read from `perimeters.csv` and `summary.json`,
//! with a notice. A `monitor --landscape` run's state has a `landscape` object
//! ([`MonitorLandscape`]); its rings are in the landscape's CRS and come back in the loop's frame
//! (metres from the landscape's south-west corner).

use crate::error::{Error, Result};
use crate::limits::{fmt, MAX_DURATION_MIN, MAX_LEARNED_MOISTURE_MODELS, MAX_UAVS};
use crate::math::{pt, Point};
use crate::mission::Historical;
use crate::scenario::{parse_scenario, Scenario};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// Latest start time read back, min (a week, as every duration).
pub const MAX_T_MIN: f64 = MAX_DURATION_MIN;

/// What `forecast --from-monitor` starts from.
#[derive(Debug, Clone)]
pub struct MonitorStart {
    /// The scenario to run: `--scenario` when given, else the state's `scenario_toml` (the
    /// built-in paper scenario for an older run); its seed is the one resolved below.
    pub scenario: Scenario,
    /// The fused SWS perimeter the members start from (CCW).
    pub ring: Vec<Point>,
    /// Its time, min since ignition.
    pub t_min: f64,
    /// The true perimeter at `t_min`; `None` when an older run's perimeters.csv has no `true`
    /// ring there (the caller then simulates the truth).
    pub truth_ring: Option<Vec<Point>>,
    /// The monitoring run's historical scenario (`--fields` wins over it).
    pub historical: Option<Historical>,
    /// A line for stderr (an older run read from its CSV and summary).
    pub notice: Option<String>,
    /// The assimilated ensemble at `t_min`, when the run had one (and the start is its end).
    pub ensemble: Option<AssimilatedStart>,
    /// The landscape of a `monitor --landscape` run.
    pub landscape: Option<MonitorLandscape>,
}

/// A monitoring run's assimilating ensemble at its end: each member's ring and parameters.
#[derive(Debug, Clone)]
pub struct AssimilatedStart {
    pub rings: Vec<Vec<Point>>,
    pub parameters: crate::assimilation::parameters::MemberParameters,
    /// The prior the parameters were drawn from (what they relax toward in a forecast).
    pub prior: crate::assimilation::parameters::ParameterPrior,
    /// On a landscape: each member's (dead, live) moisture factors as the loop left them, one
    /// pair per moisture group (`landscape.moisture_group_codes`; one for all models where that
    /// is empty), member-major (None in a state written before the loop learned them: the
    /// forecast draws them from the seed).
    pub moisture_factors: Option<Vec<(f64, f64)>>,
    /// How many pairs each member has in `moisture_factors`.
    pub moisture_pairs_per_member: usize,
    /// The shifts the loop's test found, in time order (None: a state written before they were
    /// kept, and members drawn fresh for `forecast --observe`).
    pub shifts: Option<Vec<crate::assimilation::turns::Shift>>,
}

/// The checked contents of `state.json`.
#[derive(Debug, Clone)]
pub struct MonitorState {
    pub t_min: f64,
    pub seed: u64,
    pub historical: Historical,
    pub uavs: usize,
    pub scenario: Scenario,
    pub sws_ring: Vec<Point>,
    pub true_ring: Vec<Point>,
    pub ensemble: Option<AssimilatedStart>,
    /// The landscape of a `monitor --landscape` run (its rings are then in the loop's frame).
    pub landscape: Option<MonitorLandscape>,
}

/// What a `monitor --landscape` run ran on, as its state.json's `landscape` object says: enough
/// to rebuild [`crate::mission::landscape::LandscapeSetup`] (the landscape reopened from
/// `source_path`).
#[derive(Debug, Clone, PartialEq)]
pub struct MonitorLandscape {
    /// The landscape file (absolute), or `demo`.
    pub source_path: String,
    /// The loop's (0, 0) in the landscape's CRS.
    pub frame_origin: Point,
    pub wind_m_per_s: f64,
    pub midflame: bool,
    pub wind_from_deg: f64,
    pub waf: Option<f64>,
    /// 1-h, 10-h, 100-h, herbaceous, woody, %.
    pub moisture_pct: [f64; 5],
    /// The fuel models with moistures of their own (`.fms`), % (empty: one set; and in a
    /// state written before the loop took them).
    pub moisture_by_model: std::collections::BTreeMap<u16, crate::behave::surface::FuelMoisture>,
    pub moisture_log_std: f64,
    /// The moisture forecast's (dead, live) factors on the true moistures ((1, 1) in a state
    /// written before they existed).
    pub moisture_forecast_factor: (f64, f64),
    /// Fuel models whose moisture forecast had factors of their own (empty: none; and in a
    /// state written before they existed).
    pub moisture_forecast_factor_by_model: std::collections::BTreeMap<u16, (f64, f64)>,
    /// Moistures learned per fuel model: the members' prior correlation between models (None:
    /// one factor pair for all), and the fuel model of each member's pairs.
    pub moisture_model_correlation: Option<f64>,
    pub moisture_group_codes: Vec<u16>,
    pub variability: crate::field::gaussian::VaryingErrorParams,
    pub reach_m_per_min: f64,
    /// The true wind's base over time, (start min, m/s, FROM degrees), when a weather stream
    /// gave it (empty: steady; and in a state written before streams).
    pub wind_stream: Vec<(f64, f64, f64)>,
    /// The gridded winds' list the truth's base wind came from (absolute path), when it did.
    pub wind_grids_path: Option<String>,
    /// Crown fire where the landscape has a canopy: its method and the foliar moisture, %.
    /// None: surface fire only (`--no-crown-fire`, and every state written before the kernel
    /// had crown fire, whose loops ran without it).
    pub crown: Option<(crate::behave::crown::CrownMethod, f64)>,
    /// The clock time of the loop's t = 0 (ISO 8601, `monitor --start` or a weather stream in
    /// clock times), when it had one: a continuation's outputs carry clock times beside minutes.
    pub clock_start: Option<String>,
    /// The landscape's cells that barriers made non-burnable (empty: none; and in a state
    /// written before the loop took barriers).
    pub barrier_cells: Vec<usize>,
    /// The custom fuel models the loop's cells burned by (empty: none; and in a state written
    /// before the loop took them).
    pub custom_fuels: Vec<crate::behave::fuel_models::FuelModel>,
    /// The loop's burn periods, [start, end) min since ignition (None: always burning).
    pub burn_periods_min: Option<Vec<(f64, f64)>>,
    /// The loop's dead moistures conditioned through a station (None: held as given; and in a
    /// state written before the loop conditioned): what a continuation conditions again.
    pub dead_moisture: Option<StateConditioning>,
}

/// `landscape.dead_moisture` of a loop that conditioned its dead moistures: the station's
/// records, the sun's latitude and the slot length.
#[derive(Debug, Clone, PartialEq)]
pub struct StateConditioning {
    pub station: crate::weather::StationWeather,
    pub latitude_deg: f64,
    pub every_min: f64,
}

/// Most station records a state may carry (a year of hours, and some).
const MAX_STATION_ROWS: usize = 10_000;

/// `landscape.dead_moisture`: absent or null, held; else the object
/// [`crate::mission::landscape::LoopConditioning::to_json`] writes, every value checked.
fn dead_moisture_of(v: &Value, problems: &mut Vec<String>) -> Option<StateConditioning> {
    use crate::weather::{clock::ClockTime, StationObservation, StationWeather};
    if v.is_null() {
        return None;
    }
    let key = "landscape.dead_moisture";
    let before = problems.len();
    let mut num = |name: &str, lo: f64, hi: f64| match v[name].as_f64() {
        Some(x) if (lo..=hi).contains(&x) => x,
        _ => {
            problems.push(format!("{key}.{name}: expected a number in [{lo}, {hi}] (got {})", short(&v[name])));
            f64::NAN
        }
    };
    let latitude_deg = num("latitude_deg", -90.0, 90.0);
    let every_min = num("every_min", 0.5, 60.0);
    let st = &v["station"];
    let elevation_m = match &st["elevation_m"] {
        Value::Null => f64::NAN,
        e => match e.as_f64() {
            Some(x) if (-1000.0..=10_000.0).contains(&x) => x,
            _ => {
                problems.push(format!(
                    "{key}.station.elevation_m: expected null or metres in [-1000, 10000] (got {})",
                    short(e)
                ));
                f64::NAN
            }
        },
    };
    let Some(weather_at_step_end) = st["weather_at_step_end"].as_bool() else {
        problems.push(format!(
            "{key}.station.weather_at_step_end: expected true or false (got {})",
            short(&st["weather_at_step_end"])
        ));
        return None;
    };
    let rows = match st["rows"].as_array() {
        Some(r) if !r.is_empty() && r.len() <= MAX_STATION_ROWS => r,
        _ => {
            problems.push(format!(
                "{key}.station.rows: expected 1 to {MAX_STATION_ROWS} records [t_min, clock min, UTC offset min or null, air °C, humidity %, rain mm, cloud %, wet humidity % or null]"
            ));
            return None;
        }
    };
    let mut out = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        let a = r.as_array().map(|a| a.as_slice()).unwrap_or(&[]);
        let n = |k: usize, lo: f64, hi: f64| a.get(k).and_then(Value::as_f64).filter(|x| (lo..=hi).contains(x));
        let opt = |k: usize, lo: f64, hi: f64| match a.get(k) {
            Some(Value::Null) => Some(None),
            _ => n(k, lo, hi).map(Some),
        };
        let offset = match a.get(2) {
            Some(Value::Null) => Some(None),
            Some(x) => x.as_i64().filter(|o| o.abs() <= 24 * 60).map(|o| Some(o as i32)),
            None => None,
        };
        let row = (|| {
            Some(StationObservation {
                t_min: n(0, -1e7, 1e7)?,
                clock: ClockTime { wall_min: n(1, -1e10, 1e10)?, offset_min: offset? },
                air_c: n(3, -100.0, 100.0)?,
                rh_pct: n(4, 0.0, 100.0)?,
                precip_mm: n(5, 0.0, 1000.0)?,
                cloud_pct: n(6, 0.0, 100.0)?,
                wet_rh_pct: opt(7, 0.0, 100.0)?,
            })
        })();
        match row {
            Some(o) if a.len() == 8 && out.last().is_none_or(|p: &StationObservation| p.t_min < o.t_min) => out.push(o),
            _ => {
                problems.push(format!(
                    "{key}.station.rows[{i}]: expected [t_min (after the row before), clock min, UTC offset min or null, air °C in [-100, 100], humidity % in [0, 100], rain mm in [0, 1000], cloud % in [0, 100], wet humidity % or null] (got {})",
                    short(r)
                ));
                return None;
            }
        }
    }
    (problems.len() == before).then_some(StateConditioning {
        station: StationWeather { elevation_m, rows: out, weather_at_step_end },
        latitude_deg,
        every_min,
    })
}

impl MonitorLandscape {
    /// The fire behaviour options the loop ran with.
    pub fn options(&self) -> crate::fire::landscape_model::LandscapeOptions {
        use crate::fire::landscape_model::LandscapeOptions;
        let d = LandscapeOptions::default();
        LandscapeOptions {
            wind_is_midflame: self.midflame,
            waf: self.waf,
            crown_fire: self.crown.is_some(),
            crown_method: self.crown.map_or(d.crown_method, |c| c.0),
            foliar_moisture_pct: self.crown.map_or(d.foliar_moisture_pct, |c| c.1),
            ..d
        }
    }
}

/// The `landscape.crown_fire` object: absent or null, surface fire only; else its method and
/// foliar moisture.
fn crown_of(v: &Value, problems: &mut Vec<String>) -> Option<(crate::behave::crown::CrownMethod, f64)> {
    use crate::behave::crown::CrownMethod;
    let c = match v.get("crown_fire") {
        None | Some(Value::Null) => return None,
        Some(c) => c,
    };
    let method = c["method"].as_str().and_then(CrownMethod::from_name);
    let foliar = c["foliar_moisture_pct"].as_f64().filter(|f| (30.0..=300.0).contains(f));
    match (method, foliar) {
        (Some(m), Some(f)) => Some((m, f)),
        _ => {
            problems.push(format!(
                "landscape.crown_fire: expected null or {{\"method\": \"scott-reinhardt\", \"finney\" or \"cruz\", \
                 \"foliar_moisture_pct\": a number in [30, 300]}} (got {})",
                short(c)
            ));
            None
        }
    }
}

/// The range of a moisture forecast factor (`monitor --moisture-forecast-factor`).
pub const MIN_MOISTURE_FACTOR: f64 = 0.2;
pub const MAX_MOISTURE_FACTOR: f64 = 5.0;

/// The `landscape` object, every key checked.
fn landscape_of(v: &Value, problems: &mut Vec<String>) -> Option<MonitorLandscape> {
    let before = problems.len();
    let mut num = |key: &str, lo: f64, hi: f64| -> f64 {
        match v[key].as_f64() {
            Some(x) if x >= lo && x <= hi => x,
            _ => {
                problems.push(format!("landscape.{key}: expected a number in [{lo}, {hi}] (got {})", short(&v[key])));
                f64::NAN
            }
        }
    };
    let wind_m_per_s = num("true_wind_m_per_s", 0.0, 100.0);
    let wind_from_deg = num("true_wind_from_deg", -360.0, 720.0);
    let moisture_log_std = num("moisture_log_std", 0.0, 2.0);
    let reach_m_per_min = num("reach_m_per_min", 1e-6, 1e6);
    let origin = &v["frame_origin_m"];
    let (ox, oy) = (origin[0].as_f64(), origin[1].as_f64());
    let waf = match &v["waf"] {
        Value::Null => None,
        w => match w.as_f64() {
            Some(x) if x > 0.0 && x <= 1.0 => Some(x),
            _ => {
                problems.push(format!("landscape.waf: expected null or a factor in (0, 1] (got {})", short(w)));
                None
            }
        },
    };
    let midflame = match v["wind_height"].as_str() {
        Some("midflame") => true,
        Some("20ft") => false,
        _ => {
            problems.push(format!(
                "landscape.wind_height: expected \"20ft\" or \"midflame\" (got {})",
                short(&v["wind_height"])
            ));
            false
        }
    };
    let moisture: Vec<f64> =
        v["fuel_moisture_pct"].as_array().map_or(Vec::new(), |a| a.iter().filter_map(Value::as_f64).collect());
    if moisture.len() != 5 || !moisture.iter().all(|m| (0.0..=1000.0).contains(m)) {
        problems.push("landscape.fuel_moisture_pct: expected five moistures in [0, 1000] %".into());
    }
    let moisture_by_model = moisture_by_model_of(v, &moisture, problems);
    let wind_grids_path = match v.get("true_wind_grids") {
        None | Some(Value::Null) => None,
        Some(Value::String(p)) if !p.is_empty() => Some(p.clone()),
        Some(other) => {
            problems.push(format!(
                "landscape.true_wind_grids: expected null or the path of a gridded-wind list (got {})",
                short(other)
            ));
            None
        }
    };
    let moisture_forecast_factor = match v.get("moisture_forecast_factor") {
        None => (1.0, 1.0),
        Some(f) => match f.as_array().filter(|a| a.len() == 2).and_then(|a| Some((a[0].as_f64()?, a[1].as_f64()?))) {
            Some((d, l)) if [d, l].iter().all(|x| *x >= MIN_MOISTURE_FACTOR && *x <= MAX_MOISTURE_FACTOR) => (d, l),
            _ => {
                problems.push(format!(
                    "landscape.moisture_forecast_factor: expected [dead, live], two factors in [{MIN_MOISTURE_FACTOR}, \
                     {MAX_MOISTURE_FACTOR}] (got {})",
                    short(f)
                ));
                (1.0, 1.0)
            }
        },
    };
    let moisture_forecast_factor_by_model = match v.get("moisture_forecast_factor_by_model") {
        None | Some(Value::Null) => Default::default(),
        Some(f) => {
            let entries: Option<std::collections::BTreeMap<u16, (f64, f64)>> =
                f.as_object().filter(|o| o.len() <= MAX_LEARNED_MOISTURE_MODELS).and_then(|o| {
                    o.iter()
                        .map(|(code, pair)| {
                            let code = code.parse::<u16>().ok()?;
                            let a = pair.as_array().filter(|a| a.len() == 2)?;
                            let (d, l) = (a[0].as_f64()?, a[1].as_f64()?);
                            [d, l]
                                .iter()
                                .all(|x| *x >= MIN_MOISTURE_FACTOR && *x <= MAX_MOISTURE_FACTOR)
                                .then_some((code, (d, l)))
                        })
                        .collect()
                });
            entries.unwrap_or_else(|| {
                problems.push(format!(
                    "landscape.moisture_forecast_factor_by_model: expected an object of fuel codes to [dead, live], \
                     factors in [{MIN_MOISTURE_FACTOR}, {MAX_MOISTURE_FACTOR}] (got {})",
                    short(f)
                ));
                Default::default()
            })
        }
    };
    let moisture_model_correlation = match v.get("moisture_model_correlation") {
        None | Some(Value::Null) => None,
        Some(c) => match c.as_f64() {
            Some(x) if (0.0..=1.0).contains(&x) => Some(x),
            _ => {
                problems.push(format!(
                    "landscape.moisture_model_correlation: expected null or a number in [0, 1] (got {})",
                    short(c)
                ));
                None
            }
        },
    };
    let moisture_group_codes = match v.get("moisture_group_codes") {
        None | Some(Value::Null) => Vec::new(),
        Some(c) => {
            let codes: Option<Vec<u16>> = c
                .as_array()
                .filter(|a| a.len() <= MAX_LEARNED_MOISTURE_MODELS)
                .and_then(|a| a.iter().map(|x| x.as_u64().filter(|&n| n > 0 && n < 1000).map(|n| n as u16)).collect());
            codes.unwrap_or_else(|| {
                problems.push(format!(
                    "landscape.moisture_group_codes: expected an array of at most {MAX_LEARNED_MOISTURE_MODELS} fuel codes \
                     (1–999) (got {})",
                    short(c)
                ));
                Vec::new()
            })
        }
    };
    // (only where the correlation itself was read: a refused one is named above)
    let correlation_null = v.get("moisture_model_correlation").is_none_or(Value::is_null);
    if correlation_null && !moisture_group_codes.is_empty() {
        problems.push("landscape.moisture_group_codes: expected none where moisture_model_correlation is null".into());
    }
    let wind_stream = match v.get("true_wind_stream") {
        None | Some(Value::Null) => Vec::new(),
        Some(s) => {
            let periods: Option<Vec<(f64, f64, f64)>> = s.as_array().and_then(|a| {
                a.iter()
                    .map(|p| {
                        let p = p.as_array().filter(|p| p.len() == 3)?;
                        let (t, speed, from) = (p[0].as_f64()?, p[1].as_f64()?, p[2].as_f64()?);
                        ((0.0..=1e7).contains(&t) && (0.0..=100.0).contains(&speed) && (-360.0..=720.0).contains(&from))
                            .then_some((t, speed, from))
                    })
                    .collect()
            });
            match periods {
                Some(p)
                    if p.len() <= crate::limits::MAX_WEATHER_PERIODS
                        && p.windows(2).all(|w| w[0].0 < w[1].0)
                        && p.first().is_none_or(|f| f.0 == 0.0) =>
                {
                    p
                }
                _ => {
                    problems.push(format!(
                        "landscape.true_wind_stream: expected [[start min, m/s, FROM degrees], ...], starts increasing \
                         from 0, speeds in [0, 100] (got {})",
                        short(s)
                    ));
                    Vec::new()
                }
            }
        }
    };
    let crown = crown_of(v, problems);
    let clock_start = match v.get("clock_start") {
        None | Some(Value::Null) => None,
        Some(Value::String(c)) if crate::weather::clock::parse_iso8601(c).is_ok() => Some(c.clone()),
        Some(other) => {
            problems.push(format!(
                "landscape.clock_start: expected null or an ISO 8601 clock time such as 2026-07-14T13:00 (got {})",
                short(other)
            ));
            None
        }
    };
    let barrier_cells = match v.get("barrier_cells") {
        None | Some(Value::Null) => Vec::new(),
        Some(b) => {
            // (indices only here: the continuation checks them against the landscape it reopens)
            let max = crate::limits::MAX_GRID_CELLS as u64;
            let cells: Option<Vec<usize>> = b
                .as_array()
                .and_then(|a| a.iter().map(|c| c.as_u64().filter(|&c| c < max).map(|c| c as usize)).collect());
            cells.unwrap_or_else(|| {
                problems.push(format!(
                    "landscape.barrier_cells: expected the indices of the landscape's non-burnable barrier cells (got {})",
                    short(b)
                ));
                Vec::new()
            })
        }
    };
    let custom_fuels = custom_fuels_of(v.get("custom_fuel_models"), problems);
    let burn_periods_min = burn_periods_of(v.get("burn_periods_min"), problems);
    let var = &v["true_wind_variability"];
    let (ls, dd, lm, tm) =
        (var["log_std"].as_f64(), var["dir_std_deg"].as_f64(), var["length_m"].as_f64(), var["time_min"].as_f64());
    let variability = match (ls, dd, lm, tm) {
        (Some(a), Some(b), Some(c), Some(d))
            if (0.0..=1.0).contains(&a)
                && (0.0..=90.0).contains(&b)
                && c > 0.0
                && d > 0.0
                && c.is_finite()
                && d.is_finite() =>
        {
            Some(crate::field::gaussian::VaryingErrorParams { log_std: a, dir_std_deg: b, length_m: c, time_min: d })
        }
        _ => {
            problems
                .push("landscape.true_wind_variability: expected {log_std, dir_std_deg, length_m, time_min}".into());
            None
        }
    };
    let source_path = match v["source_path"].as_str() {
        Some(p) if !p.is_empty() && p.len() <= 4096 => p.to_string(),
        _ => {
            problems.push(format!(
                "landscape.source_path: expected the landscape's path (got {})",
                short(&v["source_path"])
            ));
            String::new()
        }
    };
    let frame_origin = match (ox, oy) {
        (Some(x), Some(y)) if x.is_finite() && y.is_finite() && x.abs() < 1e9 && y.abs() < 1e9 => Point::new(x, y),
        _ => {
            problems.push("landscape.frame_origin_m: expected [x, y] in the landscape's CRS".into());
            Point::origin()
        }
    };
    let dead_moisture = dead_moisture_of(&v["dead_moisture"], problems);
    (problems.len() == before).then(|| MonitorLandscape {
        source_path,
        frame_origin,
        wind_m_per_s,
        midflame,
        wind_from_deg,
        waf,
        moisture_pct: [moisture[0], moisture[1], moisture[2], moisture[3], moisture[4]],
        moisture_by_model,
        moisture_log_std,
        moisture_forecast_factor,
        moisture_forecast_factor_by_model,
        moisture_model_correlation,
        moisture_group_codes,
        variability: variability.expect("checked"),
        reach_m_per_min,
        wind_stream,
        wind_grids_path,
        crown,
        clock_start,
        barrier_cells,
        custom_fuels,
        burn_periods_min,
        dead_moisture,
    })
}

/// Most custom fuel models a state may carry (FARSITE's numbers 14–99 and 150–256 and a few
/// more would all fit).
const MAX_CUSTOM_FUELS: usize = 256;

/// `landscape.custom_fuel_models`: absent, null or `[]`, none; else fuel models as the loop
/// wrote them, each checked as a scenario's custom model is.
fn custom_fuels_of(v: Option<&Value>, problems: &mut Vec<String>) -> Vec<crate::behave::fuel_models::FuelModel> {
    use crate::behave::fuel_models::FuelModel;
    let list = match v {
        None | Some(Value::Null) => return Vec::new(),
        Some(Value::Array(a)) if a.len() <= MAX_CUSTOM_FUELS => a,
        Some(other) => {
            problems.push(format!(
                "landscape.custom_fuel_models: expected a list of at most {MAX_CUSTOM_FUELS} fuel models (got {})",
                short(other)
            ));
            return Vec::new();
        }
    };
    let mut out: Vec<FuelModel> = Vec::with_capacity(list.len());
    for (i, m) in list.iter().enumerate() {
        match serde_json::from_value::<FuelModel>(m.clone()) {
            Ok(model) => {
                let p = model.check();
                if p.is_empty() && out.iter().all(|o| o.number != model.number) {
                    out.push(model);
                } else if p.is_empty() {
                    problems.push(format!("landscape.custom_fuel_models[{i}]: fuel model {} twice", model.number));
                } else {
                    problems.extend(p.into_iter().map(|e| format!("landscape.custom_fuel_models[{i}].{e}")));
                }
            }
            Err(e) => problems.push(format!("landscape.custom_fuel_models[{i}]: {e}")),
        }
    }
    out
}

/// `landscape.burn_periods_min`: absent or null, always burning; else `[[start, end], ...]` in
/// minutes since ignition, each finite with start < end.
fn burn_periods_of(v: Option<&Value>, problems: &mut Vec<String>) -> Option<Vec<(f64, f64)>> {
    let b = match v {
        None | Some(Value::Null) => return None,
        Some(b) => b,
    };
    let windows: Option<Vec<(f64, f64)>> =
        b.as_array().filter(|a| a.len() <= crate::limits::MAX_WEATHER_PERIODS).and_then(|a| {
            a.iter()
                .map(|w| {
                    match w
                        .as_array()
                        .map(|p| (p.len(), p.first().and_then(Value::as_f64), p.get(1).and_then(Value::as_f64)))
                    {
                        Some((2, Some(s), Some(e)))
                            if s.is_finite() && e.is_finite() && s < e && s.abs() <= MAX_T_MIN * 10.0 =>
                        {
                            Some((s, e))
                        }
                        _ => None,
                    }
                })
                .collect()
        });
    if windows.is_none() {
        problems.push(format!(
            "landscape.burn_periods_min: expected null or [[start min, end min], ...] with start < end (got {})",
            short(b)
        ));
    }
    windows
}

/// `landscape.fuel_moisture_pct_by_model`: absent, null or `{}`, one set for every model; else
/// `{"code": [1h, 10h, 100h, herb, woody], …}`, each set within the moistures' ranges, and the
/// default set (`fuel_moisture_pct`) within them too (the kernel scales by their ratios).
fn moisture_by_model_of(
    v: &Value,
    default: &[f64],
    problems: &mut Vec<String>,
) -> std::collections::BTreeMap<u16, crate::behave::surface::FuelMoisture> {
    use crate::behave::surface::FuelMoisture;
    let mut out = std::collections::BTreeMap::new();
    let obj = match v.get("fuel_moisture_pct_by_model") {
        None | Some(Value::Null) => return out,
        Some(Value::Object(o)) => o,
        Some(other) => {
            problems.push(format!(
                "landscape.fuel_moisture_pct_by_model: expected an object {{\"fuel model\": [1h, 10h, 100h, herb, woody]}} (got {})",
                short(other)
            ));
            return out;
        }
    };
    let set =
        |a: &[f64]| FuelMoisture { m1h_pct: a[0], m10h_pct: a[1], m100h_pct: a[2], herb_pct: a[3], woody_pct: a[4] };
    for (key, value) in obj.iter().take(crate::limits::MAX_WEATHER_PERIODS) {
        let code = key.parse::<u16>().ok().filter(|&c| c > 0 && f64::from(c) <= crate::limits::MAX_FUEL_MODEL_NUMBER);
        let nums: Vec<f64> = value.as_array().map_or(Vec::new(), |a| a.iter().filter_map(Value::as_f64).collect());
        let m = (nums.len() == 5).then(|| set(&nums));
        match (code, m.map(|m| crate::weather::fms::check_moisture(&m).map(|_| m))) {
            (Some(c), Some(Ok(m))) => {
                out.insert(c, m);
            }
            (None, _) => problems.push(format!(
                "landscape.fuel_moisture_pct_by_model: \"{key}\" is not a fuel model number in [1, {}]",
                crate::limits::MAX_FUEL_MODEL_NUMBER
            )),
            (_, Some(Err(msg))) => problems.push(format!("landscape.fuel_moisture_pct_by_model.{key}: {msg}")),
            (_, None) => problems.push(format!(
                "landscape.fuel_moisture_pct_by_model.{key}: expected five moistures [1h, 10h, 100h, herb, woody] (got {})",
                short(value)
            )),
        }
    }
    if !out.is_empty() && default.len() == 5 {
        if let Err(msg) = crate::weather::fms::check_moisture(&set(default)) {
            problems.push(format!("landscape.fuel_moisture_pct (beside fuel_moisture_pct_by_model): {msg}"));
        }
    }
    out
}

/// The state with every ring moved by −`origin` (a landscape's CRS to the loop's frame).
fn shift_rings(mut doc: Value, origin: Point) -> Value {
    let shift = |ring: &mut Value| {
        if let Some(points) = ring.as_array_mut() {
            for q in points.iter_mut() {
                if let (Some(x), Some(y)) = (q[0].as_f64(), q[1].as_f64()) {
                    *q = serde_json::json!([x - origin.x, y - origin.y]);
                }
            }
        }
    };
    for key in ["sws_ring", "true_ring", "swe_ring"] {
        if let Some(r) = doc.get_mut(key) {
            shift(r);
        }
    }
    if let Some(members) = doc.pointer_mut("/ensemble/members").and_then(Value::as_array_mut) {
        for m in members.iter_mut() {
            if let Some(r) = m.get_mut("ring") {
                shift(r);
            }
        }
    }
    doc
}

/// A member's `moisture_factors`: `[dead, live]` (one pair) or `[[dead, live], ...]` (one per
/// fuel model), each factor finite in (0, 100].
fn moisture_pairs_of(v: &Value) -> Option<Vec<(f64, f64)>> {
    let pair = |p: &Value| -> Option<(f64, f64)> {
        let a = p.as_array().filter(|a| a.len() == 2)?;
        let (d, l) = (a[0].as_f64()?, a[1].as_f64()?);
        [d, l].iter().all(|v| v.is_finite() && *v > 0.0 && *v <= 100.0).then_some((d, l))
    };
    let a = v.as_array()?;
    if a.first().is_some_and(Value::is_array) {
        (a.len() <= MAX_LEARNED_MOISTURE_MODELS).then(|| a.iter().map(pair).collect::<Option<Vec<_>>>())?
    } else {
        pair(v).map(|p| vec![p])
    }
}

/// The optional `ensemble` key: `{lattice: {nx, ny, spacing_m, local, channels}, members:
/// [{ring, parameters}, …]}` (`channels`, 2 or 3 values per node, since the speed lattice; the
/// parameters' length must agree with it).
fn ensemble_of(v: Option<&Value>, g: f64, problems: &mut Vec<String>) -> Option<AssimilatedStart> {
    use crate::assimilation::parameters::{LatticeLayout, MemberParameters};
    let v = v?;
    let lat = &v["lattice"];
    let dim = |k: &str| lat[k].as_u64().filter(|&n| (2..=128).contains(&n)).map(|n| n as usize);
    let (Some(nx), Some(ny), Some(spacing_m), Some(local)) =
        (dim("nx"), dim("ny"), lat["spacing_m"].as_f64(), lat["local"].as_bool())
    else {
        problems.push("ensemble.lattice: expected {nx, ny (2..=128), spacing_m, local}".into());
        return None;
    };
    let Some(items) = v["members"].as_array().filter(|a| a.len() >= 2 && a.len() <= crate::limits::MAX_MEMBERS) else {
        problems.push(format!("ensemble.members: expected an array of 2 to {} members", crate::limits::MAX_MEMBERS));
        return None;
    };
    let mut rings = Vec::with_capacity(items.len());
    let mut states = Vec::with_capacity(items.len());
    let mut moisture = Vec::new();
    let mut members_with_moisture = 0;
    let mut pairs_per_member = None;
    for (m, item) in items.iter().enumerate() {
        if let Some(f) = item.get("moisture_factors") {
            match moisture_pairs_of(f).filter(|p| pairs_per_member.is_none_or(|n| n == p.len())) {
                Some(pairs) => {
                    pairs_per_member = Some(pairs.len());
                    members_with_moisture += 1;
                    moisture.extend(pairs);
                }
                None => {
                    problems.push(format!(
                        "ensemble.members[{m}].moisture_factors: expected [dead, live], two numbers in (0, 100], or \
                         one such pair per fuel model ([[dead, live], ...], at most {MAX_LEARNED_MOISTURE_MODELS}), as many \
                         for every member"
                    ));
                    return None;
                }
            }
        }
        rings.push(ring_of(item.get("ring"), &format!("ensemble.members[{m}].ring"), g, problems)?);
        let st: Option<Vec<f64>> =
            item["parameters"].as_array().and_then(|a| a.iter().map(Value::as_f64).collect::<Option<Vec<f64>>>());
        let Some(st) = st else {
            problems.push(format!("ensemble.members[{m}].parameters: expected an array of numbers"));
            return None;
        };
        states.push(st);
    }
    let prior = prior_of(v.get("prior"), problems)?;
    let shifts = shifts_of(v.get("shifts"), problems)?;
    if members_with_moisture != 0 && members_with_moisture != items.len() {
        problems.push("ensemble.members[].moisture_factors: given for some members only (all or none)".into());
        return None;
    }
    let moisture_factors = (!moisture.is_empty()).then_some(moisture);
    let moisture_pairs_per_member = pairs_per_member.unwrap_or(1);
    match MemberParameters::from_parts(LatticeLayout { nx, ny, spacing_m }, local, states) {
        Some(parameters) if lat.get("channels").is_some_and(|c| c.as_u64() != Some(parameters.channels() as u64)) => {
            problems.push(format!(
                "ensemble.lattice.channels: expected {} (what the members' parameters hold)",
                parameters.channels()
            ));
            None
        }
        Some(parameters) => {
            Some(AssimilatedStart { rings, parameters, prior, moisture_factors, moisture_pairs_per_member, shifts })
        }
        None => {
            problems
                .push("ensemble.members[].parameters: do not fit the lattice (3 + 2·nx·ny or 3 + 3·nx·ny finite numbers each, all members alike)".into());
            None
        }
    }
}

/// Most shifts read back (a loop logs one per measurement at most; a week of three UAVs' minutes
/// is far below this).
const MAX_SHIFTS: usize = 1_000_000;

/// The optional `ensemble.shifts`: `[{channel: "ros"|"direction"|"speed", t_min, jump}, …]` (absent in
/// a state written before the log was kept: `Some(None)`; a bad entry: `None`, with a problem).
#[allow(clippy::option_option)]
fn shifts_of(v: Option<&Value>, problems: &mut Vec<String>) -> Option<Option<Vec<crate::assimilation::turns::Shift>>> {
    use crate::assimilation::turns::{Shift, ShiftChannel};
    let Some(v) = v.filter(|v| !v.is_null()) else { return Some(None) };
    let entry = |e: &Value| {
        let channel = e["channel"].as_str().and_then(ShiftChannel::parse)?;
        let t_min = e["t_min"].as_f64().filter(|t| t.is_finite() && (0.0..=MAX_T_MIN).contains(t))?;
        // an innovation: a wrapped angle, a wind speed, a log factor (their spread sizes a redraw)
        let most = match channel {
            ShiftChannel::Direction => 180.0,
            ShiftChannel::Speed => 100.0,
            ShiftChannel::Ros => 20.0,
        };
        let jump = e["jump"].as_f64().filter(|j| j.is_finite() && j.abs() <= most)?;
        Some(Shift { channel, t_min, jump })
    };
    let got =
        v.as_array().filter(|a| a.len() <= MAX_SHIFTS).and_then(|a| a.iter().map(entry).collect::<Option<Vec<_>>>());
    if got.is_none() {
        problems.push(format!(
            "ensemble.shifts: expected an array of at most {MAX_SHIFTS} {{\"channel\": \"ros\", \"direction\" or \"speed\", \"t_min\": a number in [0, {}], \"jump\": within ±180 (direction, °), ±100 (speed, m/s) or ±20 (ros, ln)}}",
            fmt(MAX_T_MIN)
        ));
        return None;
    }
    Some(got)
}

/// The optional `ensemble.prior` (a run before it was written: the monitor's default prior, the
/// only one it has used).
fn prior_of(v: Option<&Value>, problems: &mut Vec<String>) -> Option<crate::assimilation::parameters::ParameterPrior> {
    use crate::assimilation::parameters::ParameterPrior;
    let Some(v) = v.filter(|v| !v.is_null()) else { return Some(ParameterPrior::default()) };
    let num = |k: &str, lo: f64, hi: f64| v[k].as_f64().filter(|x| x.is_finite() && (lo..=hi).contains(x));
    let keys = [
        ("ros_log_std", 0.0, 3.0),
        ("wind_speed_std_m_per_s", 0.0, 50.0),
        ("wind_dir_std_deg", 0.0, 180.0),
        ("local_log_std", 0.0, 3.0),
        ("local_dir_std_deg", 0.0, 180.0),
        ("lattice_m", 1.0, 1e6),
        ("correlation_m", 1.0, 1e6),
    ];
    let got: Vec<Option<f64>> = keys.iter().map(|&(k, lo, hi)| num(k, lo, hi)).collect();
    if let Some(i) = got.iter().position(Option::is_none) {
        let (k, lo, hi) = keys[i];
        problems.push(format!("ensemble.prior.{k}: expected a number in [{lo}, {hi}]"));
        return None;
    }
    let g: Vec<f64> = got.into_iter().flatten().collect();
    // written since the speed lattice exists; a state before it has no speed lattice
    let local_speed_log_std = match v.get("local_speed_log_std").filter(|x| !x.is_null()) {
        None => 0.0,
        Some(x) => match x.as_f64().filter(|x| x.is_finite() && (0.0..=3.0).contains(x)) {
            Some(x) => x,
            None => {
                problems.push("ensemble.prior.local_speed_log_std: expected a number in [0, 3]".into());
                return None;
            }
        },
    };
    Some(ParameterPrior {
        local_speed_log_std,
        ros_log_std: g[0],
        wind_speed_std_m_per_s: g[1],
        wind_dir_std_deg: g[2],
        local_log_std: g[3],
        local_dir_std_deg: g[4],
        lattice_m: g[5],
        correlation_m: g[6],
    })
}

/// Largest monitor file read, bytes: an eighth of the memory budget, at most 4 GiB (the text
/// and its parsed values must fit beside the forecast).
fn max_file_bytes() -> u64 {
    (crate::budget::budget().0 / 8).min(4 << 30)
}

fn invalid(path: &str, problems: Vec<String>) -> Error {
    Error::Invalid { path: path.to_string(), problems }
}

/// Coordinates a monitoring run of a domain of side `g` can have written: the domain widened by
/// one domain on every side.
fn coord_problem(what: &str, v: f64, g: f64) -> Option<String> {
    (!(-g..=2.0 * g).contains(&v)).then(|| {
        format!("{what}: {} m is far outside the scenario's domain [0, {g}] m (allowed: [−{g}, {}])", fmt(v), 2.0 * g)
    })
}

/// A ring `[[x, y], …]` of `key`; problems are pushed, the ring returned when it is good.
fn ring_of(v: Option<&Value>, key: &str, g: f64, problems: &mut Vec<String>) -> Option<Vec<Point>> {
    let Some(v) = v else {
        problems.push(format!("{key}: missing"));
        return None;
    };
    let Some(items) = v.as_array() else {
        problems.push(format!("{key}: expected an array of [x_m, y_m] pairs (got {})", kind(v)));
        return None;
    };
    if items.len() < 3 {
        problems.push(format!("{key}: a ring needs at least 3 vertices (got {})", items.len()));
        return None;
    }
    let mut ring = Vec::with_capacity(items.len());
    for (i, p) in items.iter().enumerate() {
        let xy = p.as_array().filter(|a| a.len() == 2).and_then(|a| Some((a[0].as_f64()?, a[1].as_f64()?)));
        let Some((x, y)) = xy else {
            problems.push(format!("{key}[{i}]: expected a pair of numbers [x_m, y_m] (got {})", short(p)));
            return None;
        };
        // serde_json never yields a non-finite f64, but the range check also covers it
        for (what, c) in [("x_m", x), ("y_m", y)] {
            if let Some(m) = coord_problem(&format!("{key}[{i}] {what}"), c, g) {
                problems.push(m);
                return None;
            }
        }
        ring.push(pt(mm(x), mm(y)));
    }
    Some(ring)
}

/// `v` m to the millimetre, exactly as perimeters.csv writes it (`{:.3}`) and reads it back: a
/// run's forecast is then the same number for number whichever of the two files it starts
/// from (the monitor's rings are otherwise kept at full precision; 0.5 mm is far below any
/// scale of the model).
fn mm(v: f64) -> f64 {
    format!("{v:.3}").parse().unwrap_or(v)
}

/// What a JSON value is, for a message.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// A value for a message, cut short.
fn short(v: &Value) -> String {
    let s = v.to_string();
    match s.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s,
    }
}

/// Parse and check `state.json` text; `path` names the file in messages. Coordinates are checked
/// against `domain_m` when given (the `--scenario` in use), else against the state's scenario.
/// Every problem is listed at once.
// Long by design: one block per key, in the order monitor writes them.
pub fn parse_state(text: &str, path: &str, domain_m: Option<f64>) -> Result<MonitorState> {
    let doc: Value = serde_json::from_str(text).map_err(|e| invalid(path, vec![format!("not valid JSON: {e}")]))?;
    let Some(obj) = doc.as_object() else {
        return Err(invalid(path, vec![format!("expected a JSON object (got {})", kind(&doc))]));
    };
    // a landscape run wrote its rings in the landscape's CRS: back to the loop's frame first
    let mut problems = Vec::new();
    let landscape = obj.get("landscape").and_then(|v| landscape_of(v, &mut problems));
    let shifted;
    let obj = match &landscape {
        Some(l) => {
            shifted = shift_rings(doc.clone(), l.frame_origin);
            shifted.as_object().expect("an object stays one")
        }
        None => obj,
    };
    let t_min = match obj.get("t_min") {
        None => {
            problems.push("t_min: missing".into());
            None
        }
        Some(v) => match v.as_f64() {
            Some(t) if (0.0..=MAX_T_MIN).contains(&t) => Some(t),
            Some(t) => {
                problems.push(format!("t_min: must be between 0 and {MAX_T_MIN} min (got {})", fmt(t)));
                None
            }
            None => {
                problems.push(format!("t_min: expected a number of minutes (got {})", short(v)));
                None
            }
        },
    };
    let seed = match obj.get("seed") {
        None => {
            problems.push("seed: missing".into());
            None
        }
        Some(v) => v.as_u64().or_else(|| {
            problems.push(format!("seed: must be an integer in [0, 2^64) (got {})", short(v)));
            None
        }),
    };
    let historical = match obj.get("historical") {
        None => {
            problems.push("historical: missing".into());
            None
        }
        Some(v) => v.as_str().and_then(Historical::parse).or_else(|| {
            problems.push(format!("historical: must be \"A\", \"B\", \"C\" or \"D\" (got {})", short(v)));
            None
        }),
    };
    let uavs = match obj.get("uavs") {
        None => {
            problems.push("uavs: missing".into());
            None
        }
        Some(v) => match v.as_u64() {
            Some(n) if n <= MAX_UAVS as u64 => Some(n as usize),
            _ => {
                problems.push(format!("uavs: must be an integer in [0, {MAX_UAVS}] (got {})", short(v)));
                None
            }
        },
    };
    let scenario = match obj.get("scenario_toml") {
        None => {
            problems.push("scenario_toml: missing".into());
            None
        }
        Some(Value::String(t)) if t.len() as u64 > crate::limits::MAX_SCENARIO_BYTES => {
            problems.push(format!(
                "scenario_toml: at most {} bytes, as a scenario file (got {})",
                crate::limits::MAX_SCENARIO_BYTES,
                t.len()
            ));
            None
        }
        Some(Value::String(t)) => match parse_scenario(t) {
            Ok(s) => Some(s),
            Err(ps) => {
                problems.extend(ps.iter().map(|p| format!("scenario_toml: {p}")));
                None
            }
        },
        Some(v) => {
            problems.push(format!("scenario_toml: expected the scenario as a TOML string (got {})", kind(v)));
            None
        }
    };
    // without a scenario the domain is unknown; the rings are still checked for shape
    let g = domain_m.or(scenario.as_ref().map(|s| s.domain.size_m)).unwrap_or(crate::limits::MAX_DOMAIN_M);
    let sws_ring = ring_of(obj.get("sws_ring"), "sws_ring", g, &mut problems);
    let true_ring = ring_of(obj.get("true_ring"), "true_ring", g, &mut problems);
    let ensemble = ensemble_of(obj.get("ensemble"), g, &mut problems);
    // moistures learned per fuel model: a pair per model for every member
    if let (Some(e), Some(l)) = (&ensemble, &landscape) {
        let want = l.moisture_group_codes.len().max(1);
        if e.moisture_factors.is_some() && e.moisture_pairs_per_member != want {
            problems.push(format!(
                "ensemble.members[].moisture_factors: expected {want} (dead, live) pair(s) per member, one per fuel \
                 model of landscape.moisture_group_codes (got {})",
                e.moisture_pairs_per_member
            ));
        }
    }
    match (t_min, seed, historical, uavs, scenario, sws_ring, true_ring) {
        (Some(t_min), Some(seed), Some(historical), Some(uavs), Some(scenario), Some(sws_ring), Some(true_ring))
            if problems.is_empty() =>
        {
            Ok(MonitorState { t_min, seed, historical, uavs, scenario, sws_ring, true_ring, ensemble, landscape })
        }
        _ => Err(invalid(path, problems)),
    }
}

/// `t_min,role,vertex,x_m,y_m` rows → rings by (t, role), in file order of vertices. Times must
/// lie in [0, a week], coordinates within `[0, g]²` widened by one domain on every side.
pub fn parse_perimeters(text: &str, path: &str, g: f64) -> Result<BTreeMap<(u64, String), Vec<Point>>> {
    parse_perimeters_in(text, path, g, pt(0.0, 0.0))
}

/// [`parse_perimeters`] of a file whose coordinates are the frame's shifted by `origin` (a
/// landscape run's, in the landscape's CRS): the rings come back in the frame.
pub fn parse_perimeters_in(
    text: &str,
    path: &str,
    g: f64,
    origin: Point,
) -> Result<BTreeMap<(u64, String), Vec<Point>>> {
    let bad = |line: usize, msg: String| invalid(path, vec![format!("line {line}: {msg}")]);
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim().starts_with("t_min,role,vertex,x_m,y_m") => {}
        _ => return Err(bad(1, "expected the header `t_min,role,vertex,x_m,y_m`".into())),
    }
    let mut out: BTreeMap<(u64, String), Vec<Point>> = BTreeMap::new();
    for (no, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() < 5 {
            return Err(bad(no + 1, format!("expected 5 fields, found {}", f.len())));
        }
        let num = |s: &str, what: &str| -> Result<f64> {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(no + 1, format!("{what}: expected a number, got `{s}`")))
        };
        let t = num(f[0], "t_min")?;
        if !(0.0..=MAX_T_MIN).contains(&t) {
            return Err(bad(no + 1, format!("t_min: must be between 0 and {MAX_T_MIN} min (got {})", fmt(t))));
        }
        let (x, y) = (num(f[3], "x_m")? - origin.x, num(f[4], "y_m")? - origin.y);
        for (what, v) in [("x_m", x), ("y_m", y)] {
            if let Some(m) = coord_problem(what, v, g) {
                return Err(bad(no + 1, m));
            }
        }
        out.entry((t.to_bits(), f[1].trim().to_string())).or_default().push(pt(x, y));
    }
    Ok(out)
}

/// The seed and historical scenario of an older run's `summary.json` text; each only when its
/// flag does not give it (`None` there).
pub fn parse_summary(
    text: &str,
    path: &str,
    need_seed: bool,
    need_historical: bool,
) -> Result<(Option<u64>, Option<Historical>)> {
    let summary: Value = serde_json::from_str(text).map_err(|e| invalid(path, vec![format!("not valid JSON: {e}")]))?;
    let seed = if need_seed {
        Some(match summary.get("seed") {
            Some(v) => v.as_u64().ok_or_else(|| {
                invalid(path, vec![format!("seed: must be an integer in [0, 2^64) (got {})", short(v))])
            })?,
            None => return Err(invalid(path, vec!["seed: missing (or give --seed)".into()])),
        })
    } else {
        None
    };
    let historical = if need_historical {
        Some(match summary.get("historical") {
            Some(v) => v.as_str().and_then(Historical::parse).ok_or_else(|| {
                invalid(path, vec![format!("historical: must be \"A\", \"B\", \"C\" or \"D\" (got {})", short(v))])
            })?,
            None => return Err(invalid(path, vec!["historical: missing (or give --fields)".into()])),
        })
    } else {
        None
    };
    Ok((seed, historical))
}

/// Where `monitor --state-at` keeps its states, under the run's folder.
pub const STATES_DIR: &str = "states";

/// The folder, under the run's, of the state `monitor --state-at` kept at `t_min` (a whole
/// minute): `states/60min`.
pub fn state_dir_name(t_min: f64) -> String {
    format!("{STATES_DIR}/{}min", t_min.round() as i64)
}

/// The folder of the state `monitor --state-at` kept at exactly `from_min` in the run `dir`,
/// when there is one (its `state.json` exists): the start `--from-min` then continues from.
pub fn kept_state_dir(dir: &Path, from_min: Option<f64>) -> Option<std::path::PathBuf> {
    let t = from_min.filter(|t| t.is_finite() && *t == t.round() && *t > 0.0 && *t <= MAX_T_MIN)?;
    let sub = dir.join(state_dir_name(t));
    sub.join("state.json").is_file().then_some(sub)
}

/// The times, min, of the states `monitor --state-at` kept in the run `dir` (ascending; empty
/// when it kept none).
pub fn kept_state_times(dir: &Path) -> Vec<i64> {
    let Ok(entries) = std::fs::read_dir(dir.join(STATES_DIR)) else {
        return Vec::new();
    };
    let mut times: Vec<i64> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("state.json").is_file())
        .filter_map(|e| e.file_name().to_str()?.strip_suffix("min")?.parse().ok())
        .collect();
    times.sort_unstable();
    times
}

/// The `sws` ring of perimeters.csv at its last time at or before `from_min` (or its last time),
/// with the `true` ring of the same time when there is one.
fn snapshot_from_csv(
    path: &Path,
    g: f64,
    from_min: Option<f64>,
    origin: Point,
) -> Result<(f64, Vec<Point>, Option<Vec<Point>>)> {
    let shown = path.display().to_string();
    let text = crate::budget::read_text_limited(path, max_file_bytes())?;
    let rings = parse_perimeters_in(&text, &shown, g, origin)?;
    let sws = rings.keys().filter(|(_, r)| r == "sws").map(|(t, _)| f64::from_bits(*t));
    let t = match from_min {
        Some(want) => sws.filter(|&t| t <= want + 1e-9).reduce(f64::max),
        None => sws.reduce(f64::max),
    }
    .ok_or_else(|| match from_min {
        Some(w) => Error::usage("--from-min", format!("{shown} has no `sws` perimeter at or before {w} min")),
        None => invalid(&shown, vec!["no rows with role `sws`".into()]),
    })?;
    let ring = rings[&(t.to_bits(), "sws".to_string())].clone();
    if ring.len() < 3 {
        return Err(invalid(&shown, vec![format!("the `sws` ring at {t} min has fewer than 3 vertices")]));
    }
    let truth = rings.get(&(t.to_bits(), "true".to_string())).cloned();
    Ok((t, ring, truth))
}

/// Read a monitoring run's directory as a forecast's start. `scenario_flag` (`--scenario`),
/// `seed_flag` (`--seed`) and `fields_flag` (whether `--fields` is given) win over the run's
/// values; `from_min` picks an earlier snapshot.
pub fn read_monitor_start(
    dir: &Path,
    from_min: Option<f64>,
    scenario_flag: Option<Scenario>,
    seed_flag: Option<u64>,
    fields_flag: bool,
) -> Result<MonitorStart> {
    let state_path = dir.join("state.json");
    let per = dir.join("perimeters.csv");
    match std::fs::metadata(&state_path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        // present (or unreadable for another reason: the read below says why)
        _ => {
            let shown = state_path.display().to_string();
            let text = crate::budget::read_text_limited(&state_path, max_file_bytes())?;
            let st = parse_state(&text, &shown, scenario_flag.as_ref().map(|s| s.domain.size_m))?;
            let mut scenario = scenario_flag.unwrap_or(st.scenario);
            scenario.seed = seed_flag.unwrap_or(st.seed);
            let (t_min, ring, truth_ring, ensemble) = match from_min {
                // the state holds only the end; an earlier start is a snapshot of the CSV (a
                // landscape run's in the landscape's CRS: back to the loop's frame)
                Some(want) if want + 1e-9 < st.t_min => {
                    // a state `monitor --state-at` kept has no snapshots of its own: the run's
                    // folder (two up) has them
                    let kept_in = dir.parent().filter(|p| p.file_name().is_some_and(|n| n == STATES_DIR));
                    if let (false, Some(run)) = (per.is_file(), kept_in.and_then(Path::parent)) {
                        return Err(Error::usage(
                            "--from-min",
                            format!(
                                "{} is the state the loop kept at {} min, which has no earlier snapshots; \
                                 for a start at {} min give the run's folder: --from-monitor {} --from-min {}",
                                dir.display(),
                                fmt(st.t_min),
                                fmt(want),
                                run.display(),
                                fmt(want)
                            ),
                        ));
                    }
                    let origin = st.landscape.as_ref().map_or(pt(0.0, 0.0), |l| l.frame_origin);
                    let (t, r, tr) = snapshot_from_csv(&per, scenario.domain.size_m, Some(want), origin)?;
                    (t, r, tr, None)
                }
                _ => (st.t_min, st.sws_ring, Some(st.true_ring), st.ensemble),
            };
            return Ok(MonitorStart {
                scenario,
                ring,
                t_min,
                truth_ring,
                historical: Some(st.historical),
                notice: None,
                ensemble,
                landscape: st.landscape,
            });
        }
    }
    // an older run: perimeters.csv and summary.json
    let mut scenario = scenario_flag.unwrap_or_else(Scenario::paper);
    let (t_min, ring, truth_ring) = snapshot_from_csv(&per, scenario.domain.size_m, from_min, pt(0.0, 0.0))?;
    let summary_path = dir.join("summary.json");
    let (seed, historical) = if seed_flag.is_some() && fields_flag {
        (None, None)
    } else {
        let text = crate::budget::read_text_limited(&summary_path, 1 << 20)?;
        parse_summary(&text, &summary_path.display().to_string(), seed_flag.is_none(), !fields_flag)?
    };
    scenario.seed = seed_flag.or(seed).unwrap_or(scenario.seed);
    Ok(MonitorStart {
        scenario,
        ring,
        t_min,
        truth_ring,
        historical,
        notice: Some(format!(
            "notice: no {} (a run of an older firefront); reading {} and {}",
            state_path.display(),
            per.display(),
            summary_path.display()
        )),
        ensemble: None,
        landscape: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(scenario: &Scenario) -> serde_json::Map<String, Value> {
        let ring: Vec<[f64; 2]> = (0..8)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 8.0;
                [10_000.0 + 300.0 * a.cos(), 10_000.0 + 300.0 * a.sin()]
            })
            .collect();
        let v = serde_json::json!({
            "t_min": 30.0, "seed": 7, "historical": "B", "uavs": 3,
            "scenario_toml": toml::to_string(scenario).unwrap(),
            "sws_ring": ring, "true_ring": ring,
        });
        v.as_object().unwrap().clone()
    }

    #[test]
    fn a_good_state_round_trips_the_scenario() {
        let mut s = Scenario::paper();
        s.seed = 7;
        s.time.duration_min = 60.0;
        let text = Value::Object(state(&s)).to_string();
        let st = parse_state(&text, "state.json", None).unwrap();
        assert_eq!(st.scenario, s, "scenario_toml must give back the monitor's scenario exactly");
        assert_eq!((st.t_min, st.seed, st.historical, st.uavs), (30.0, 7, Historical::B, 3));
        assert_eq!(st.sws_ring.len(), 8);
    }

    #[test]
    fn rings_read_as_perimeters_csv_has_them() {
        // full-precision coordinates come back exactly as the CSV path gives them
        let ring: Vec<[f64; 2]> = (0..5).map(|k| [10_000.123_456_789 + k as f64 / 3.0, 9_999.987_654_321]).collect();
        let mut m = state(&Scenario::paper());
        m.insert("sws_ring".into(), serde_json::json!(ring));
        let st = parse_state(&Value::Object(m).to_string(), "state.json", None).unwrap();
        let mut csv = String::from("t_min,role,vertex,x_m,y_m\n");
        for (k, [x, y]) in ring.iter().enumerate() {
            csv.push_str(&format!("30,sws,{k},{x:.3},{y:.3}\n"));
        }
        let rings = parse_perimeters(&csv, "perimeters.csv", 25_000.0).unwrap();
        let from_csv = &rings[&(30f64.to_bits(), "sws".to_string())];
        assert_eq!(&st.sws_ring, from_csv);
        assert_ne!(st.sws_ring[0].x, ring[0][0], "rounded to the millimetre");
    }

    fn landscape_object() -> Value {
        serde_json::json!({
            "source_path": "demo", "frame_origin_m": [-2_100_000.0, 2_040_000.0],
            "true_wind_m_per_s": 4.5, "wind_height": "20ft", "true_wind_from_deg": 225.0, "waf": null,
            "fuel_moisture_pct": [6.0, 7.0, 8.0, 60.0, 90.0], "moisture_log_std": 0.15, "reach_m_per_min": 40.0,
            "true_wind_variability": { "log_std": 0.2, "dir_std_deg": 20.0, "length_m": 2000.0, "time_min": 30.0 },
        })
    }

    /// A good `landscape.dead_moisture` (what `LoopConditioning::to_json` writes).
    fn dead_moisture_object() -> Value {
        serde_json::json!({
            "conditioned": true, "latitude_deg": 38.9, "every_min": 15.0,
            "station": { "elevation_m": 1267.7, "weather_at_step_end": false, "rows": [
                [0.0, 29733840.0, null, 25.0, 26.0, 0.0, 25.0, null],
                [60.0, 29733900.0, null, 26.1, 23.0, 0.0, 32.0, null],
                [120.0, 29733960.0, -420, 25.6, 21.0, 0.5, 39.0, 90.0],
            ]},
        })
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// `landscape.dead_moisture` with any key or record value replaced by an extreme: no
        /// panic; what is read back is within the reader's bounds, and what is refused names
        /// the key.
        #[test]
        fn dead_moisture_reader_takes_only_what_it_bounds(
            edits in proptest::collection::vec((0usize..12, 0usize..3, 0usize..24), 1..4)
        ) {
            const EXTREMES: [&str; 24] = [
                "0", "-1", "1e308", "-1e308", "5e-324", "0.5", "100", "100.5", "-100.5", "1441",
                "null", "true", "\"x\"", "[]", "{}", "[1, 2]", "90", "-90", "90.5", "60.5",
                "18446744073709551616", "-0.0", "1e7", "[[0, 0, null, 0, 0, 0, 0, null]]",
            ];
            let mut v = dead_moisture_object();
            for (key, row, x) in edits {
                let x: Value = serde_json::from_str(EXTREMES[x]).unwrap();
                match key {
                    0 => v["latitude_deg"] = x,
                    1 => v["every_min"] = x,
                    2 => v["station"]["elevation_m"] = x,
                    3 => v["station"]["weather_at_step_end"] = x,
                    4 => v["station"]["rows"] = x,
                    // (a record's field, where the rows are still records)
                    k => {
                        if let Some(r) = v["station"]["rows"].get_mut(row).and_then(Value::as_array_mut) {
                            if let Some(f) = r.get_mut(k - 5) {
                                *f = x;
                            }
                        }
                    }
                }
            }
            let mut problems = Vec::new();
            match dead_moisture_of(&v, &mut problems) {
                Some(c) => {
                    proptest::prop_assert!(problems.is_empty());
                    proptest::prop_assert!((-90.0..=90.0).contains(&c.latitude_deg) && (0.5..=60.0).contains(&c.every_min));
                    let rows = &c.station.rows;
                    proptest::prop_assert!(!rows.is_empty() && rows.windows(2).all(|w| w[0].t_min < w[1].t_min));
                    for r in rows {
                        proptest::prop_assert!((0.0..=100.0).contains(&r.rh_pct) && (0.0..=100.0).contains(&r.cloud_pct));
                        proptest::prop_assert!((-100.0..=100.0).contains(&r.air_c) && r.precip_mm >= 0.0);
                    }
                }
                None => proptest::prop_assert!(
                    problems.iter().all(|p| p.starts_with("landscape.dead_moisture")),
                    "{:?}", problems
                ),
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// The keys of moistures learned per fuel model (`landscape.moisture_model_correlation`,
        /// `moisture_group_codes`, `moisture_forecast_factor_by_model`, and a member's
        /// `moisture_factors`) with any value replaced by an extreme: no panic; what is read back
        /// is within bounds, and what is refused names the key.
        #[test]
        fn per_model_moisture_keys_take_only_what_they_bound(
            edits in proptest::collection::vec((0usize..5, 0usize..22), 1..4)
        ) {
            const EXTREMES: [&str; 22] = [
                "0", "-1", "1e308", "0.5", "1", "1.5", "null", "true", "\"x\"", "[]", "{}", "[1, 2]",
                "[102, 145]", "[0]", "[65536]", "{\"102\": [0.7, 1]}", "{\"x\": [1, 1]}", "{\"102\": [0, 1]}",
                "[[1, 1], [0.5, 2]]", "[[1, 1], [1]]", "[[1e308, 1]]", "[0.8, 1.2]",
            ];
            let mut v = landscape_object();
            v["moisture_model_correlation"] = serde_json::json!(0.5);
            v["moisture_group_codes"] = serde_json::json!([102, 145]);
            let mut factors = serde_json::json!([[0.9, 1.1], [1.2, 0.8]]);
            for (key, x) in edits {
                let x: Value = serde_json::from_str(EXTREMES[x]).unwrap();
                match key {
                    0 => v["moisture_model_correlation"] = x,
                    1 => v["moisture_group_codes"] = x,
                    2 => v["moisture_forecast_factor_by_model"] = x,
                    3 => factors = x,
                    _ => {
                        if let Some(first) = factors.get_mut(0) {
                            *first = x;
                        }
                    }
                }
            }
            let mut problems = Vec::new();
            match landscape_of(&v, &mut problems) {
                Some(l) => {
                    proptest::prop_assert!(problems.is_empty());
                    proptest::prop_assert!(l.moisture_model_correlation.is_none_or(|r| (0.0..=1.0).contains(&r)));
                    proptest::prop_assert!(l.moisture_group_codes.iter().all(|&c| (1..1000).contains(&c)));
                    proptest::prop_assert!(l.moisture_group_codes.is_empty() || l.moisture_model_correlation.is_some());
                    for &(d, lv) in l.moisture_forecast_factor_by_model.values() {
                        proptest::prop_assert!([d, lv].iter().all(|x| (MIN_MOISTURE_FACTOR..=MAX_MOISTURE_FACTOR).contains(x)));
                    }
                }
                None => proptest::prop_assert!(
                    problems.iter().all(|p| p.starts_with("landscape.moisture_")),
                    "{:?}", problems
                ),
            }
            if let Some(pairs) = moisture_pairs_of(&factors) {
                proptest::prop_assert!(!pairs.is_empty() && pairs.len() <= MAX_LEARNED_MOISTURE_MODELS);
                for (d, lv) in pairs {
                    proptest::prop_assert!([d, lv].iter().all(|x| x.is_finite() && *x > 0.0 && *x <= 100.0));
                }
            }
        }
    }

    /// A refused correlation is named once: its codes are not refused again for it.
    #[test]
    fn a_bad_moisture_model_correlation_is_one_problem() {
        let mut v = landscape_object();
        v["moisture_model_correlation"] = serde_json::json!(7);
        v["moisture_group_codes"] = serde_json::json!([102, 145]);
        let mut problems = Vec::new();
        assert!(landscape_of(&v, &mut problems).is_none());
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(problems[0].starts_with("landscape.moisture_model_correlation"), "{problems:?}");
        // codes without a correlation: named as the codes'
        v["moisture_model_correlation"] = Value::Null;
        let mut problems = Vec::new();
        assert!(landscape_of(&v, &mut problems).is_none());
        assert!(problems.len() == 1 && problems[0].starts_with("landscape.moisture_group_codes"), "{problems:?}");
        // and both good: read back
        v["moisture_model_correlation"] = serde_json::json!(0.5);
        let mut problems = Vec::new();
        let l = landscape_of(&v, &mut problems).expect("read");
        assert_eq!((l.moisture_model_correlation, l.moisture_group_codes), (Some(0.5), vec![102, 145]));
    }

    #[test]
    fn a_good_dead_moisture_object_reads_back() {
        let mut problems = Vec::new();
        let c = dead_moisture_of(&dead_moisture_object(), &mut problems).expect("read");
        assert!(problems.is_empty(), "{problems:?}");
        assert_eq!((c.latitude_deg, c.every_min, c.station.rows.len()), (38.9, 15.0, 3));
        assert_eq!(c.station.rows[2].clock.offset_min, Some(-420));
        assert_eq!(c.station.rows[2].wet_rh_pct, Some(90.0));
        assert!(dead_moisture_of(&Value::Null, &mut problems).is_none() && problems.is_empty(), "null: held");
    }

    #[test]
    fn a_landscape_state_comes_back_in_the_loops_frame_and_bad_keys_are_named() {
        let mut m = state(&Scenario::paper());
        let o = (-2_100_000.0, 2_040_000.0);
        // rings written in the landscape's CRS
        let ring: Vec<[f64; 2]> = (0..8)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 8.0;
                [o.0 + 3000.0 + 300.0 * a.cos(), o.1 + 2000.0 + 300.0 * a.sin()]
            })
            .collect();
        m.insert("sws_ring".into(), serde_json::json!(ring));
        m.insert("true_ring".into(), serde_json::json!(ring));
        m.insert("landscape".into(), landscape_object());
        let st = parse_state(&Value::Object(m.clone()).to_string(), "state.json", None).unwrap();
        let l = st.landscape.expect("read");
        assert_eq!((l.frame_origin.x, l.frame_origin.y), o);
        assert_eq!((l.wind_m_per_s, l.midflame, l.waf, l.moisture_pct[3]), (4.5, false, None, 60.0));
        assert!((st.sws_ring[0].x - 3300.0).abs() < 1e-6 && (st.sws_ring[0].y - 2000.0).abs() < 1e-6);
        assert_eq!(l.moisture_forecast_factor, (1.0, 1.0), "a state from before the moisture forecast");
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["moisture_forecast_factor"] = serde_json::json!([1.4, 0.9]);
        with.insert("landscape".into(), lo);
        let st = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap();
        assert_eq!(st.landscape.unwrap().moisture_forecast_factor, (1.4, 0.9));
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["true_wind_stream"] = serde_json::json!([[0.0, 6.0, 270.0], [10.0, 8.0, 180.0]]);
        with.insert("landscape".into(), lo);
        let st = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap();
        assert_eq!(st.landscape.unwrap().wind_stream, vec![(0.0, 6.0, 270.0), (10.0, 8.0, 180.0)]);
        // moistures per fuel model, gridded winds, crown fire: read back; absent in older states
        let l = parse_state(&Value::Object(m.clone()).to_string(), "state.json", None).unwrap().landscape.unwrap();
        assert!(l.moisture_by_model.is_empty() && l.wind_grids_path.is_none() && l.crown.is_none());
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["fuel_moisture_pct_by_model"] = serde_json::json!({"102": [9.0, 10.0, 11.0, 90.0, 100.0]});
        lo["true_wind_grids"] = serde_json::json!("/data/grids.csv");
        lo["crown_fire"] = serde_json::json!({"method": "cruz", "foliar_moisture_pct": 90.0});
        with.insert("landscape".into(), lo);
        let l = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap().landscape.unwrap();
        assert_eq!(l.moisture_by_model[&102].herb_pct, 90.0);
        assert_eq!(l.wind_grids_path.as_deref(), Some("/data/grids.csv"));
        assert_eq!(l.crown, Some((crate::behave::crown::CrownMethod::Cruz, 90.0)));
        // the loop's clock: read back; none in a state without one
        assert!(parse_state(&Value::Object(m.clone()).to_string(), "state.json", None)
            .unwrap()
            .landscape
            .unwrap()
            .clock_start
            .is_none());
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["clock_start"] = serde_json::json!("2026-07-14T13:00-07:00");
        with.insert("landscape".into(), lo);
        let l = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap().landscape.unwrap();
        assert_eq!(l.clock_start.as_deref(), Some("2026-07-14T13:00-07:00"));
        // custom fuel models and burn periods: read back; none in a state without them
        assert!(l.custom_fuels.is_empty() && l.burn_periods_min.is_none());
        let mut fm1 = crate::behave::fuel_models::standard_models().remove(0);
        fm1.number = 150;
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["custom_fuel_models"] = serde_json::json!([fm1]);
        lo["burn_periods_min"] = serde_json::json!([[0.0, 479.0], [1500.0, 1919.0]]);
        with.insert("landscape".into(), lo);
        let l = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap().landscape.unwrap();
        assert_eq!(l.custom_fuels, vec![fm1.clone()]);
        assert_eq!(l.burn_periods_min, Some(vec![(0.0, 479.0), (1500.0, 1919.0)]));
        let wet = crate::behave::fuel_models::FuelModel { mx_dead_pct: -5.0, ..fm1.clone() };
        for (key, bad) in [
            ("custom_fuel_models", serde_json::json!("FM1")),
            ("custom_fuel_models", serde_json::json!([{"number": 150}])),
            ("custom_fuel_models", serde_json::json!([wet])),
            ("custom_fuel_models", serde_json::json!([fm1, fm1])),
            ("burn_periods_min", serde_json::json!([[10.0, 5.0]])),
            ("burn_periods_min", serde_json::json!([[0.0]])),
            ("burn_periods_min", serde_json::json!("afternoons")),
            ("clock_start", serde_json::json!("noon")),
            ("clock_start", serde_json::json!(1300)),
            ("fuel_moisture_pct_by_model", serde_json::json!({"grass": [9.0, 10.0, 11.0, 90.0, 100.0]})),
            ("fuel_moisture_pct_by_model", serde_json::json!({"0": [9.0, 10.0, 11.0, 90.0, 100.0]})),
            ("fuel_moisture_pct_by_model", serde_json::json!({"102": [9.0, 10.0]})),
            ("fuel_moisture_pct_by_model", serde_json::json!({"102": [0.0, 10.0, 11.0, 90.0, 100.0]})),
            ("fuel_moisture_pct_by_model", serde_json::json!([1, 2])),
            ("true_wind_grids", serde_json::json!(3)),
            ("true_wind_grids", serde_json::json!("")),
            ("barrier_cells", serde_json::json!("the road")),
            ("barrier_cells", serde_json::json!([1, -2])),
            ("barrier_cells", serde_json::json!([1.5])),
            ("crown_fire", serde_json::json!({"method": "elmfire"})),
            ("true_wind_stream", serde_json::json!([[0.0, 6.0]])),
            ("true_wind_stream", serde_json::json!([[5.0, 6.0, 270.0]])),
            ("true_wind_stream", serde_json::json!([[0.0, 6.0, 270.0], [0.0, 8.0, 180.0]])),
            ("true_wind_stream", serde_json::json!([[0.0, 600.0, 270.0]])),
            ("true_wind_stream", serde_json::json!("west")),
            ("moisture_forecast_factor", serde_json::json!([1.4])),
            ("moisture_forecast_factor", serde_json::json!([0.0, 1.0])),
            ("waf", serde_json::json!(2.0)),
            ("wind_height", serde_json::json!("10m")),
            ("fuel_moisture_pct", serde_json::json!([6.0, 7.0])),
            ("true_wind_variability", serde_json::json!({ "log_std": -1.0 })),
            ("source_path", serde_json::json!(7)),
            ("true_wind_m_per_s", serde_json::json!(f64::MAX)),
            ("frame_origin_m", serde_json::json!("corner")),
        ] {
            let mut l = landscape_object();
            l[key] = bad;
            let mut mm = m.clone();
            mm.insert("landscape".into(), l);
            let e = parse_state(&Value::Object(mm).to_string(), "D/state.json", None).unwrap_err().to_string();
            assert!(e.contains(&format!("landscape.{key}")), "{key}: {e}");
        }
    }

    #[test]
    fn every_key_is_required_and_named() {
        let good = state(&Scenario::paper());
        for key in good.keys() {
            let mut m = good.clone();
            m.remove(key);
            let e = parse_state(&Value::Object(m).to_string(), "D/state.json", None).unwrap_err().to_string();
            assert!(e.contains("D/state.json") && e.contains(&format!("{key}: missing")), "{key}: {e}");
        }
    }

    #[test]
    fn wrong_types_and_ranges_are_named() {
        let good = state(&Scenario::paper());
        let cases: &[(&str, Value)] = &[
            ("t_min", serde_json::json!("30")),
            ("t_min", serde_json::json!(-1.0)),
            ("t_min", serde_json::json!(1e300)),
            ("seed", serde_json::json!(-5)),
            ("seed", serde_json::json!("12")),
            ("seed", serde_json::json!(1.5)),
            ("historical", serde_json::json!("Z")),
            ("historical", serde_json::json!(1)),
            ("uavs", serde_json::json!(65)),
            ("uavs", serde_json::json!(-1)),
            ("scenario_toml", serde_json::json!(3)),
            ("scenario_toml", serde_json::json!("[domain]\nsize_m = -1\n")),
            ("sws_ring", serde_json::json!([[1.0, 2.0], [3.0, 4.0]])),
            ("sws_ring", serde_json::json!("ring")),
            ("sws_ring", serde_json::json!([[1.0, 2.0], [3.0, 4.0], [5.0, "x"]])),
            ("true_ring", serde_json::json!([[1.0, 2.0], [3.0, 4.0], [5.0, 1e300]])),
            ("true_ring", serde_json::json!([[1.0, 2.0], [3.0, 4.0], [5.0]])),
        ];
        for (key, v) in cases {
            let mut m = good.clone();
            m.insert(key.to_string(), v.clone());
            let e = parse_state(&Value::Object(m).to_string(), "D/state.json", None).unwrap_err().to_string();
            assert!(e.contains("D/state.json") && e.contains(key), "{key} = {v}: {e}");
        }
        // a --scenario with a smaller domain checks the coordinates against it
        let text = Value::Object(good).to_string();
        let e = parse_state(&text, "D/state.json", Some(1000.0)).unwrap_err().to_string();
        assert!(e.contains("sws_ring[0] x_m"), "{e}");
    }

    #[test]
    fn ensembles_with_two_or_three_lattice_channels_read_back_and_mismatches_are_named() {
        let ring = serde_json::json!([[0.0, 0.0], [100.0, 0.0], [0.0, 100.0]]);
        let ens = |len: usize, channels: Option<u64>, prior: Value| {
            let mut lat = serde_json::json!({ "nx": 2, "ny": 2, "spacing_m": 1000.0, "local": true });
            if let Some(c) = channels {
                lat["channels"] = c.into();
            }
            let member = serde_json::json!({ "ring": ring, "parameters": vec![0.01; len] });
            serde_json::json!({ "lattice": lat, "prior": prior, "members": [member.clone(), member] })
        };
        let prior = serde_json::to_value(crate::assimilation::parameters::ParameterPrior::default()).unwrap();
        let mut old_prior = prior.clone();
        old_prior.as_object_mut().unwrap().remove("local_speed_log_std");
        let read = |v: Value| {
            let mut problems = Vec::new();
            let got = ensemble_of(Some(&v), 1e4, &mut problems);
            (got, problems)
        };
        // a state from before the speed lattice: 3 + 2·4 values, no channels key, no speed prior
        let (got, problems) = read(ens(11, None, old_prior));
        let got = got.unwrap_or_else(|| panic!("{problems:?}"));
        assert!(!got.parameters.speed && got.parameters.channels() == 2);
        assert_eq!(got.prior.local_speed_log_std, 0.0);
        // today's: 3 + 3·4 values with channels 3
        let (got, problems) = read(ens(15, Some(3), prior.clone()));
        let got = got.unwrap_or_else(|| panic!("{problems:?}"));
        assert!(got.parameters.speed && got.parameters.channels() == 3);
        assert_eq!(got.prior.local_speed_log_std, 0.3);
        // channels that disagree with the parameters, lengths that fit neither, a bad speed prior
        let (got, problems) = read(ens(15, Some(2), prior.clone()));
        assert!(got.is_none() && problems[0].contains("ensemble.lattice.channels: expected 3"), "{problems:?}");
        let (got, problems) = read(ens(13, None, prior.clone()));
        assert!(got.is_none() && problems[0].contains("3 + 3·nx·ny"), "{problems:?}");
        let mut bad = prior.clone();
        bad["local_speed_log_std"] = (-1.0).into();
        let (got, problems) = read(ens(15, None, bad));
        assert!(got.is_none() && problems[0].contains("ensemble.prior.local_speed_log_std"), "{problems:?}");
        // a landscape run's moisture factors: all members or none, each two factors in (0, 100]
        assert!(read(ens(15, Some(3), prior.clone())).0.unwrap().moisture_factors.is_none());
        let with = |f: [Value; 2]| {
            let mut v = ens(15, Some(3), prior.clone());
            for (m, fm) in f.into_iter().enumerate() {
                if !fm.is_null() {
                    v["members"][m]["moisture_factors"] = fm;
                }
            }
            read(v)
        };
        let (got, problems) = with([serde_json::json!([0.8, 1.1]), serde_json::json!([0.7, 1.0])]);
        assert_eq!(got.unwrap_or_else(|| panic!("{problems:?}")).moisture_factors, Some(vec![(0.8, 1.1), (0.7, 1.0)]));
        let (got, problems) = with([serde_json::json!([0.8, 1.1]), Value::Null]);
        assert!(got.is_none() && problems[0].contains("all or none"), "{problems:?}");
        let (got, problems) = with([serde_json::json!([0.8, -1.0]), serde_json::json!([0.7, 1.0])]);
        assert!(got.is_none() && problems[0].contains("ensemble.members[0].moisture_factors"), "{problems:?}");
    }
}
