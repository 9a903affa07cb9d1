//! Weather and fuel moisture on a landscape: a constant wind, or a stream of periods (CSV,
//! FARSITE `.wtr`/`.wnd`, `.wxs`), optional gridded winds per period, and fuel moistures for
//! all fuel models or per model (`.fms`).
//!
//! Conventions: wind speed at 20 ft (6.1 m) above the vegetation, m/s; wind direction where
//! the wind comes FROM, degrees clockwise from north; times in minutes since the start of the
//! simulation. Temperatures, humidities, rain and cloud (`.wxs`, RAWS rows, a `.wtr` beside a
//! `.wnd`) feed dead-fuel moisture conditioning ([`crate::conditioning`]). The file formats
//! and their units: `docs/weather.md`.

pub mod clock;
pub mod farsite;
pub mod farsite_inputs;
pub mod fms;
pub mod gridded;
pub mod stream_csv;

pub use farsite::{read_wnd, read_wtr, read_wxs, DailyWeather, DailyWeatherRow};
pub use fms::{check_moisture, parse_fuel_moisture, read_fms, FmsTable};
pub use gridded::{read_wind_grids, GriddedWind, WindGridPeriod};
pub use stream_csv::read_weather_csv;

use crate::behave::surface::FuelMoisture;
use crate::error::{Error, Result};
use crate::text_input::Problems;
use std::collections::BTreeMap;
use std::path::Path;

/// One period of weather, in force from `start_min` until the next period starts.
#[derive(Debug, Clone, PartialEq)]
pub struct WeatherPeriod {
    pub start_min: f64,
    pub wind_20ft_m_per_s: f64,
    pub wind_from_deg: f64,
    /// Moistures for this period (all fuel models), when the stream gives them.
    pub moisture: Option<FuelMoisture>,
}

/// Weather over the simulation: periods in increasing `start_min`, the first at or before 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Weather {
    pub periods: Vec<WeatherPeriod>,
    /// The clock time at t = 0 (ISO 8601), when the stream or `--start` gives one.
    pub clock_start: Option<String>,
    /// One-line notices for the user: a default the reader assumed, something it read and
    /// does not use.
    pub notices: Vec<String>,
    /// The temperatures, humidities, rain and cloud a station stream recorded beside its
    /// winds (`.wxs`, RAWS rows), for dead-fuel moisture conditioning.
    pub station: Option<StationWeather>,
    /// (minutes since the start, cloud cover %) of each row of a `.wnd`, for conditioning from
    /// a `.wtr` beside it.
    pub cloud_pct: Vec<(f64, f64)>,
}

/// What a weather station recorded beside the wind: the input of dead-fuel moisture
/// conditioning ([`crate::conditioning`]).
#[derive(Debug, Clone, PartialEq)]
pub struct StationWeather {
    /// The station's elevation, m (`RAWS_ELEVATION`).
    pub elevation_m: f64,
    /// Observations in increasing time.
    pub rows: Vec<StationObservation>,
    /// Each row holds the weather at the end of its hour, the sun taken there too (a `.wtr`'s
    /// hours, as FARSITE makes them); else the weather from the row's time on.
    pub weather_at_step_end: bool,
}

/// One station observation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationObservation {
    /// Minutes since the start of the simulation (negative before it).
    pub t_min: f64,
    /// Its clock time (for the sun).
    pub clock: clock::ClockTime,
    pub air_c: f64,
    pub rh_pct: f64,
    /// Rain in the hour the row stands for, mm.
    pub precip_mm: f64,
    pub cloud_pct: f64,
    /// The humidity of any step with rain, where the stream sets one (a `.wtr`'s: its day's
    /// maximum, at least 90 %, and overcast, as FARSITE makes it).
    pub wet_rh_pct: Option<f64>,
}

impl Weather {
    /// The same wind for the whole run.
    pub fn constant(wind_20ft_m_per_s: f64, wind_from_deg: f64) -> Self {
        Self {
            periods: vec![WeatherPeriod { start_min: 0.0, wind_20ft_m_per_s, wind_from_deg, moisture: None }],
            clock_start: None,
            notices: Vec::new(),
            station: None,
            cloud_pct: Vec::new(),
        }
    }

    /// The cloud cover of the `.wnd` row in force at `t_min` (0 without rows).
    pub fn cloud_at(&self, t_min: f64) -> f64 {
        let k = self.cloud_pct.partition_point(|c| c.0 <= t_min);
        self.cloud_pct.get(k.saturating_sub(1)).map_or(0.0, |c| c.1)
    }

    /// The clock time `t_min` minutes after the start, ISO 8601 on the start's UTC offset
    /// (`None` without a clock start).
    pub fn clock_at(&self, t_min: f64) -> Option<String> {
        clock::clock_after(self.clock_start.as_deref()?, t_min)
    }

    /// Index of the period in force at `t_min` (the last one that has started; the first before
    /// any has).
    pub fn period_index(&self, t_min: f64) -> usize {
        self.periods.partition_point(|p| p.start_min <= t_min).saturating_sub(1)
    }

    /// Start of the period after the one in force at `t_min`, if any.
    pub fn next_change_min(&self, t_min: f64) -> Option<f64> {
        self.periods.get(self.period_index(t_min) + 1).map(|p| p.start_min)
    }

    /// The wind of every period as (start, min; 20-ft speed, m/s; FROM, degrees), the first
    /// starting at 0 (a reader starts it at or before 0) and a period that a later one starts at
    /// the same time replaced by it.
    pub fn wind_periods(&self) -> Vec<(f64, f64, f64)> {
        let mut out: Vec<(f64, f64, f64)> =
            self.periods.iter().map(|p| (p.start_min.max(0.0), p.wind_20ft_m_per_s, p.wind_from_deg)).collect();
        out.dedup_by(|later, earlier| {
            let same = later.0 == earlier.0;
            if same {
                *earlier = *later;
            }
            same
        });
        out
    }
}

/// Fuel moistures: one set for all fuel models, optionally overridden per model number.
#[derive(Debug, Clone, PartialEq)]
pub struct MoistureTable {
    pub default: FuelMoisture,
    pub by_model: BTreeMap<u16, FuelMoisture>,
}

impl MoistureTable {
    /// One set for every model.
    pub fn uniform(m: FuelMoisture) -> Self {
        Self { default: m, by_model: BTreeMap::new() }
    }

    /// The moistures of fuel model `number`.
    pub fn for_model(&self, number: u16) -> FuelMoisture {
        self.by_model.get(&number).copied().unwrap_or(self.default)
    }
}

/// Read a wind stream by its extension: `.csv` ([`read_weather_csv`]), `.wnd` ([`read_wnd`]),
/// `.wxs` or `.raws` ([`read_wxs`]). `start` is `--start`, an ISO 8601 clock time.
pub fn read_weather(path: &Path, start: Option<&str>) -> Result<Weather> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    match ext.as_str() {
        "csv" => read_weather_csv(path, start),
        "wnd" => read_wnd(path, start),
        "wxs" | "raws" => read_wxs(path, start),
        "wtr" => Err(crate::text_input::invalid(
            path,
            "a .wtr holds temperatures and humidities, no wind: give the .wnd (or a .wxs) as the weather",
        )),
        _ => Err(crate::text_input::invalid(
            path,
            format!("unknown weather file type `.{ext}` (expected .csv, .wnd, .wxs or .raws)"),
        )),
    }
}

/// `--start` as a clock time (a bad one is a usage error naming `--start`).
pub fn parse_start(start: Option<&str>) -> Result<Option<clock::ClockTime>> {
    start.map(|s| clock::parse_iso8601(s).map_err(|m| Error::usage("--start", m))).transpose()
}

/// Read a weather file's text within [`crate::limits::MAX_WEATHER_BYTES`].
pub(crate) fn read_text(path: &Path) -> Result<String> {
    crate::budget::read_text_limited(path, crate::limits::MAX_WEATHER_BYTES)
}

/// A 20-ft wind speed (m/s, converted from `as_written`) in range, else the problem.
pub(crate) fn check_wind(speed_m_per_s: f64, as_written: &str) -> std::result::Result<(), String> {
    crate::limits::in_range(speed_m_per_s, 0.0, crate::limits::MAX_WIND_M_PER_S, false).map_err(|m| {
        if as_written.ends_with(" m/s") {
            format!("wind speed {as_written}: {m} m/s")
        } else {
            format!("wind speed {as_written} is {speed_m_per_s:.1} m/s: {m} m/s")
        }
    })
}

/// A wind direction (FROM, degrees) in [0, 360], else the problem.
pub(crate) fn check_direction(from_deg: f64) -> std::result::Result<(), String> {
    crate::limits::in_range(from_deg, 0.0, 360.0, false).map_err(|m| format!("wind direction (from, degrees): {m}"))
}

/// Check a stream's rows (line, period) and make the periods: times strictly increasing,
/// within a year of the start, the first at or before t = 0.
pub(crate) fn periods_from_rows(rows: Vec<(usize, WeatherPeriod)>, problems: &mut Problems) -> Vec<WeatherPeriod> {
    let span = crate::limits::MAX_WEATHER_SPAN_MIN;
    let mut prev: Option<(usize, f64)> = None;
    for (line, p) in &rows {
        if !(p.start_min.abs() <= span) {
            problems.at(
                *line,
                format!(
                    "time {} min from the start: must lie within a year (±{} min)",
                    crate::limits::fmt(p.start_min),
                    crate::limits::fmt(span)
                ),
            );
        }
        if let Some((pl, pt)) = prev {
            if !(p.start_min > pt) {
                problems.at(
                    *line,
                    format!(
                        "time {} min is not after line {pl}'s {} min: times must increase strictly",
                        crate::limits::fmt(p.start_min),
                        crate::limits::fmt(pt)
                    ),
                );
            }
        }
        prev = Some((*line, p.start_min));
    }
    match rows.first() {
        None => problems.push("no data rows: expected at least one period"),
        Some((line, p)) if p.start_min > 0.0 => problems.at(
            *line,
            format!(
                "the first period starts {} min after the start: the stream must begin at or before t = 0",
                crate::limits::fmt(p.start_min)
            ),
        ),
        _ => {}
    }
    rows.into_iter().map(|(_, p)| p).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_lookup() {
        let mut w = Weather::constant(5.0, 180.0);
        w.periods.push(WeatherPeriod { start_min: 60.0, wind_20ft_m_per_s: 8.0, wind_from_deg: 270.0, moisture: None });
        assert_eq!(w.period_index(-1.0), 0);
        assert_eq!(w.period_index(0.0), 0);
        assert_eq!(w.period_index(59.9), 0);
        assert_eq!(w.period_index(60.0), 1);
        assert_eq!(w.next_change_min(10.0), Some(60.0));
        assert_eq!(w.next_change_min(61.0), None);
    }

    #[test]
    fn clock_at_follows_the_start() {
        let mut w = Weather::constant(5.0, 180.0);
        assert_eq!(w.clock_at(10.0), None);
        w.clock_start = Some("2026-07-14T13:00-07:00".into());
        assert_eq!(w.clock_at(0.0).as_deref(), Some("2026-07-14T13:00-07:00"));
        assert_eq!(w.clock_at(665.0).as_deref(), Some("2026-07-15T00:05-07:00"));
    }

    #[test]
    fn rows_must_increase_and_start_by_zero() {
        let p = |t: f64| WeatherPeriod { start_min: t, wind_20ft_m_per_s: 1.0, wind_from_deg: 0.0, moisture: None };
        let mut pr = Problems::new();
        periods_from_rows(vec![(2, p(0.0)), (3, p(60.0)), (4, p(60.0)), (5, p(30.0))], &mut pr);
        let e = pr.into_result(Path::new("w.csv")).unwrap_err().to_string();
        assert!(e.contains("line 4: time 60 min is not after line 3's 60 min"), "{e}");
        assert!(e.contains("line 5: time 30 min is not after line 4's"), "{e}");
        let mut pr = Problems::new();
        periods_from_rows(vec![(2, p(10.0))], &mut pr);
        assert!(pr.into_result(Path::new("w")).unwrap_err().to_string().contains("at or before t = 0"));
        let mut pr = Problems::new();
        periods_from_rows(vec![(2, p(0.0)), (3, p(1e7))], &mut pr);
        assert!(pr.into_result(Path::new("w")).unwrap_err().to_string().contains("within a year"));
    }
}
