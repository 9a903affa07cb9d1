//! The `landscape` object of a `monitor --landscape` run's `state.json`, read back and checked
//! key by key ([`MonitorLandscape`]): what a continuation needs to reopen the landscape and run
//! it as the loop did.

use super::{short, MAX_T_MIN};
use crate::limits::MAX_LEARNED_MOISTURE_MODELS;
use crate::math::Point;
use serde_json::Value;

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
    /// The true moistures' error by place (σ 0: none; and in a state written before it existed).
    pub true_moisture_by_place: crate::fire::place_moisture::PlaceMoistureParams,
    /// The truth's own fuel map (`--true-landscape`, absolute), which a continuation's truth
    /// burns (None: the map's; and in a state written before it existed).
    pub true_landscape: Option<String>,
    /// The members' fuel swaps (`--fuel-swap`; 0: none, and in a state written before them).
    pub fuel_swap_probability: f64,
    /// What the members' local factor scaled (rate in a state written before the choice).
    pub local_factor_on: crate::mission::landscape::LocalFactorOn,
    /// σ of those factors (`local_ros_log_std`; 0 in a state written before it existed).
    pub local_log_std: f64,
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
pub(super) fn dead_moisture_of(v: &Value, problems: &mut Vec<String>) -> Option<StateConditioning> {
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
pub(super) fn landscape_of(v: &Value, problems: &mut Vec<String>) -> Option<MonitorLandscape> {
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
    let local_log_std = match v.get("local_ros_log_std") {
        None | Some(Value::Null) => 0.0,
        Some(_) => num("local_ros_log_std", 0.0, 1.0),
    };
    let reach_m_per_min = num("reach_m_per_min", 1e-6, 1e6);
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
    let true_moisture_by_place = true_moisture_by_place_of(v.get("true_moisture_by_place"), problems);
    let fuel_swap_probability = match v.get("fuel_swap_probability") {
        None | Some(Value::Null) => 0.0,
        Some(x) => match x.as_f64().filter(|p| (0.0..=1.0).contains(p)) {
            Some(p) => p,
            None => {
                problems
                    .push(format!("landscape.fuel_swap_probability: expected a number in [0, 1] (got {})", short(x)));
                0.0
            }
        },
    };
    let true_landscape = match v.get("true_landscape") {
        None | Some(Value::Null) => None,
        Some(Value::String(p)) if !p.is_empty() && p.len() <= 4096 => Some(p.clone()),
        Some(other) => {
            problems.push(format!(
                "landscape.true_landscape: expected null or the true fuel map's path (got {})",
                short(other)
            ));
            None
        }
    };
    let local_factor_on = match v.get("local_factor") {
        None | Some(serde_json::Value::Null) => crate::mission::landscape::LocalFactorOn::Rate,
        Some(x) => match x.as_str().and_then(crate::mission::landscape::LocalFactorOn::parse) {
            Some(on) => on,
            None => {
                problems.push(format!("landscape.local_factor: expected \"rate\" or \"moisture\" (got {})", short(x)));
                crate::mission::landscape::LocalFactorOn::Rate
            }
        },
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
    let frame_origin = match super::frame_origin_of(v) {
        Some(o) => o,
        None => {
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
        true_moisture_by_place,
        true_landscape,
        fuel_swap_probability,
        local_factor_on,
        local_log_std,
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

/// `landscape.true_moisture_by_place`: `{log_std, length_m}`, σ in [0, 1] and ℓ in (0, 1000 km];
/// absent or null: none (a state written before it existed).
fn true_moisture_by_place_of(
    v: Option<&serde_json::Value>,
    problems: &mut Vec<String>,
) -> crate::fire::place_moisture::PlaceMoistureParams {
    use crate::fire::place_moisture::PlaceMoistureParams;
    let off = PlaceMoistureParams::OFF;
    let Some(v) = v.filter(|v| !v.is_null()) else { return off };
    match (v["log_std"].as_f64(), v["length_m"].as_f64()) {
        (Some(s), Some(l)) if (0.0..=1.0).contains(&s) && l > 0.0 && l <= 1e6 => {
            PlaceMoistureParams { log_std: s, length_m: l }
        }
        _ => {
            problems.push(format!(
                "landscape.true_moisture_by_place: expected {{log_std in [0, 1], length_m in (0, 1e6]}} or null (got {})",
                short(v)
            ));
            off
        }
    }
}
