//! FARSITE's and FlamMap's weather streams, read as FARSITE reads them (its public source,
//! `icf_input.cpp` and `Farsite5.cpp`, and its user guide), with their units converted to
//! firefront's (20-ft wind in m/s, °C, mm, m):
//!
//! - `.wnd` wind stream: an optional first line `English` or `Metric`, then rows
//!   `month day hhmm speed direction cloud_cover_pct`. English speeds are 20-ft mph; metric
//!   speeds are 10-m km/h, which FARSITE turns into 20-ft speeds by dividing by 1.15.
//! - `.wtr` daily weather: the same units line, then rows `month day precip hhmm_tmin
//!   hhmm_tmax tmin tmax rh_max rh_min elevation [hhmm_rain_start hhmm_rain_end]`; English:
//!   precipitation in hundredths of an inch, °F, feet; metric: mm, °C, m. It feeds dead-fuel
//!   moisture conditioning (an inputs file's `WEATHER_FILE`).
//! - `.wxs` (also `.raws`) hourly weather stream: `RAWS_UNITS: English|Metric`,
//!   `RAWS_ELEVATION: z`, `RAWS: n`, then n rows `year month day hhmm temp rh hourly_precip
//!   wind_speed wind_direction cloud_cover_pct`; English: °F, inches, 20-ft mph, feet; metric:
//!   °C, mm, 10-m km/h (÷ 1.15 for 20 ft, as FARSITE does), metres.
//!
//! Directions are where the wind comes FROM, degrees clockwise from north. Rows without a
//! year (`.wnd`, `.wtr`) take the year of `--start`, else a common year (a leap year when the
//! file has a 29 February), and the next year when the date goes from December to January
//! (any other step back is an error).

use super::clock::{self, ClockTime};
use super::{
    check_direction, check_wind, periods_from_rows, StationObservation, StationWeather, Weather, WeatherPeriod,
};
use crate::error::Result;
use crate::text_input::{clip, data_lines, number, Problems};
use std::path::Path;

/// 1 mph in m/s.
pub const MPH_TO_M_PER_S: f64 = 0.44704;
/// 1 km/h in m/s.
pub const KM_PER_H_TO_M_PER_S: f64 = 1.0 / 3.6;
/// 10-m wind over 20-ft wind, the ratio FARSITE and FlamMap use for metric streams.
pub const WIND_10M_OVER_20FT: f64 = 1.15;

/// The unit system a FARSITE file declares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    /// mph (20 ft), °F, inches (hundredths in `.wtr`), feet.
    English,
    /// km/h (10 m), °C, mm, metres.
    Metric,
}

impl Units {
    fn parse(word: &str) -> Option<Units> {
        match word.to_ascii_lowercase().as_str() {
            "english" => Some(Units::English),
            "metric" => Some(Units::Metric),
            _ => None,
        }
    }

    /// A stream's wind speed as 20-ft m/s.
    pub fn wind_20ft_m_per_s(self, speed: f64) -> f64 {
        match self {
            Units::English => speed * MPH_TO_M_PER_S,
            Units::Metric => speed * KM_PER_H_TO_M_PER_S / WIND_10M_OVER_20FT,
        }
    }

    fn speed_unit(self) -> &'static str {
        match self {
            Units::English => "mph (20 ft)",
            Units::Metric => "km/h (10 m)",
        }
    }

    /// A temperature in °C.
    pub fn celsius(self, t: f64) -> f64 {
        match self {
            Units::English => (t - 32.0) / 1.8,
            Units::Metric => t,
        }
    }

    /// An elevation in metres.
    pub fn metres(self, z: f64) -> f64 {
        match self {
            Units::English => z * 0.3048,
            Units::Metric => z,
        }
    }
}

/// One day of a `.wtr` file, in metric units.
#[derive(Debug, Clone, PartialEq)]
pub struct DailyWeatherRow {
    pub month: u32,
    pub day: u32,
    pub precip_mm: f64,
    pub hhmm_t_min: u32,
    pub hhmm_t_max: u32,
    pub t_min_c: f64,
    pub t_max_c: f64,
    pub rh_max_pct: f64,
    pub rh_min_pct: f64,
    pub elevation_m: f64,
    /// Start and end of the rain (hhmm), when the row gives them.
    pub rain_hhmm: Option<(u32, u32)>,
}

/// A `.wtr` file: its days and what the reader has to say about them.
#[derive(Debug, Clone, PartialEq)]
pub struct DailyWeather {
    pub units: Units,
    pub days: Vec<DailyWeatherRow>,
    pub notices: Vec<String>,
}

/// The units line of a `.wnd`/`.wtr`, if the first data line is one. A first line that is
/// neither a number nor `English`/`Metric` is a problem.
fn units_line<'a>(
    lines: &mut std::iter::Peekable<impl Iterator<Item = (usize, &'a str)>>,
    problems: &mut Problems,
    notices: &mut Vec<String>,
) -> Units {
    let Some(&(line, text)) = lines.peek() else { return Units::English };
    let first = text.split_whitespace().next().unwrap_or("");
    if first.parse::<f64>().is_ok() {
        notices.push("no units line: read as English (mph), as FARSITE does".into());
        return Units::English;
    }
    lines.next();
    match Units::parse(text) {
        Some(u) => u,
        None => {
            problems.at(line, format!("unknown units `{}` (expected English or Metric)", clip(text)));
            Units::English
        }
    }
}

/// An integer field in `[lo, hi]`.
pub(crate) fn int_in(token: &str, name: &str, lo: u32, hi: u32) -> std::result::Result<u32, String> {
    let v = number(token, name)?;
    if v.fract() != 0.0 || v < f64::from(lo) || v > f64::from(hi) {
        return Err(format!("{name}: expected an integer in [{lo}, {hi}], got {}", crate::limits::fmt(v)));
    }
    Ok(v as u32)
}

/// A time of day `hhmm` (0–2359) as (hour, minute).
pub(crate) fn hhmm(token: &str, name: &str) -> std::result::Result<(u32, u32), String> {
    let v = int_in(token, name, 0, 2359)?;
    if v % 100 > 59 {
        return Err(format!("{name}: `{token}` is not a time hhmm (minutes 00–59)"));
    }
    Ok((v / 100, v % 100))
}

/// Years for rows that give only month and day.
pub(crate) struct YearlessDates {
    year: i64,
    prev: Option<(u32, u32)>,
}

impl YearlessDates {
    /// The first year: that of `start` (or the one before or after, whichever puts the first
    /// row nearest to it), else 2001, or 2000 when a 29 February appears.
    pub(crate) fn new(first: Option<(u32, u32)>, start: Option<&ClockTime>, has_leap_day: bool) -> Self {
        let year = match (start, first) {
            (Some(s), Some((m, d))) => {
                let (y, _, _) = clock::civil_from_days((s.wall_min / 1440.0).floor() as i64);
                let near = |y: i64| {
                    let d = d.min(clock::days_in_month(y, m));
                    (ClockTime::from_civil(y, m, d, 0, 0).wall_min - s.wall_min).abs()
                };
                [y - 1, y, y + 1].into_iter().min_by(|a, b| near(*a).total_cmp(&near(*b))).unwrap_or(y)
            }
            (Some(s), None) => clock::civil_from_days((s.wall_min / 1440.0).floor() as i64).0,
            (None, _) if has_leap_day => 2000,
            (None, _) => 2001,
        };
        Self { year, prev: None }
    }

    /// The wall-clock time of (month, day, hour, minute), or why it is no date.
    pub(crate) fn at(
        &mut self,
        month: u32,
        day: u32,
        hour: u32,
        minute: u32,
    ) -> std::result::Result<ClockTime, String> {
        if let Some(p) = self.prev.filter(|p| (month, day) < *p) {
            next_year(p, (month, day))?;
            self.year += 1;
        }
        self.prev = Some((month, day));
        if day > clock::days_in_month(self.year, month) {
            return Err(format!("{:04}-{month:02} has no day {day}", self.year));
        }
        Ok(ClockTime::from_civil(self.year, month, day, hour, minute))
    }
}

/// A date that goes back from `prev` starts a new year only from December to January; any
/// other step back is a mistake in the file.
fn next_year(prev: (u32, u32), now: (u32, u32)) -> std::result::Result<(), String> {
    if prev.0 == 12 && now.0 == 1 {
        Ok(())
    } else {
        Err(format!(
            "date {:02}-{:02} goes back from {:02}-{:02} (only December → January starts a new year)",
            now.0, now.1, prev.0, prev.1
        ))
    }
}

/// Minutes from the start: `--start` when given, else the first row.
pub(crate) fn minutes(t: &ClockTime, start: Option<&ClockTime>, first: &mut Option<ClockTime>) -> f64 {
    let s = *start.or(first.as_ref()).unwrap_or(t);
    first.get_or_insert(*t);
    t.minutes_since(&s)
}

/// Read a FARSITE `.wnd` wind stream. `start` is `--start` (ISO 8601); without it t = 0 is
/// the first row.
pub fn read_wnd(path: &Path, start: Option<&str>) -> Result<Weather> {
    let start = super::parse_start(start)?;
    let text = super::read_text(path)?;
    let mut problems = Problems::new();
    let w = parse_wnd(&text, start.as_ref(), &mut problems);
    problems.into_result(path)?;
    Ok(w)
}

fn parse_wnd(text: &str, start: Option<&ClockTime>, problems: &mut Problems) -> Weather {
    let mut notices = Vec::new();
    let mut lines = data_lines(text).peekable();
    let units = units_line(&mut lines, problems, &mut notices);
    let rows: Vec<(usize, &str)> = lines.take(crate::limits::MAX_WEATHER_PERIODS + 1).collect();
    if rows.len() > crate::limits::MAX_WEATHER_PERIODS {
        problems.push(format!("more than {} rows", crate::limits::MAX_WEATHER_PERIODS));
    }
    let fields: Vec<(usize, Vec<&str>)> = rows.iter().map(|(n, l)| (*n, l.split_whitespace().collect())).collect();
    let first_md = fields.first().and_then(|(_, f)| Some((f.first()?.parse().ok()?, f.get(1)?.parse().ok()?)));
    let leap = fields.iter().any(|(_, f)| f.len() > 1 && f[0].parse() == Ok(2.0) && f[1].parse() == Ok(29.0));
    let mut dates = YearlessDates::new(first_md, start, leap);
    let mut first = None;
    let mut periods = Vec::new();
    let mut clouds = Vec::new();
    for (line, f) in fields.iter().take(crate::limits::MAX_WEATHER_PERIODS) {
        if f.len() != 6 {
            problems.at(
                *line,
                format!("expected 6 fields `month day hhmm speed direction cloud_cover`, found {}", f.len()),
            );
            continue;
        }
        let mut row = || -> std::result::Result<(WeatherPeriod, f64), String> {
            let month = int_in(f[0], "month", 1, 12)?;
            let day = int_in(f[1], "day", 1, 31)?;
            let (h, m) = hhmm(f[2], "hhmm")?;
            let speed = number(f[3], "wind speed")?;
            let v = units.wind_20ft_m_per_s(speed);
            check_wind(v, &format!("{speed} {}", units.speed_unit()))?;
            let dir = number(f[4], "wind direction")?;
            check_direction(dir)?;
            let cloud = crate::text_input::number_in(f[5], "cloud cover (%)", 0.0, 100.0)?;
            let t = dates.at(month, day, h, m)?;
            Ok((
                WeatherPeriod {
                    start_min: minutes(&t, start, &mut first),
                    wind_20ft_m_per_s: v,
                    wind_from_deg: dir,
                    moisture: None,
                },
                cloud,
            ))
        };
        match row() {
            Ok((p, cloud)) => {
                clouds.push((p.start_min, cloud));
                periods.push((*line, p));
            }
            Err(m) => problems.at(*line, m),
        }
        if problems.is_full() {
            break;
        }
    }
    let periods = periods_from_rows(periods, problems);
    let clock_start = start.map(clock::format_iso8601);
    Weather { periods, clock_start, notices, station: None, cloud_pct: clouds }
}

/// Read a FARSITE `.wtr` daily weather file (for conditioning beside a `.wnd`:
/// [`crate::conditioning::daily`]).
pub fn read_wtr(path: &Path) -> Result<DailyWeather> {
    let text = super::read_text(path)?;
    let mut problems = Problems::new();
    let w = parse_wtr(&text, &mut problems);
    problems.into_result(path)?;
    Ok(w)
}

fn parse_wtr(text: &str, problems: &mut Problems) -> DailyWeather {
    let mut notices = Vec::new();
    let mut lines = data_lines(text).peekable();
    let units = units_line(&mut lines, problems, &mut notices);
    let mut days = Vec::new();
    let mut prev: Option<(usize, (u32, u32))> = None;
    let mut year = 2000; // a leap year, so 29 February reads; the next year after 31 Dec
    for (count, (line, l)) in lines.enumerate() {
        if count >= crate::limits::MAX_WEATHER_PERIODS {
            problems.at(line, format!("more than {} rows", crate::limits::MAX_WEATHER_PERIODS));
            break;
        }
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() != 10 && f.len() != 12 {
            problems.at(
                line,
                format!(
                    "expected 10 or 12 fields `month day precip hhmm_tmin hhmm_tmax tmin tmax rh_max rh_min elevation \
                     [rain_start rain_end]`, found {}",
                    f.len()
                ),
            );
            continue;
        }
        let row = || -> std::result::Result<DailyWeatherRow, String> {
            let month = int_in(f[0], "month", 1, 12)?;
            let day = int_in(f[1], "day", 1, 31)?;
            let precip = number(f[2], "precipitation")?;
            if !(0.0..=1e5).contains(&precip) {
                return Err(format!("precipitation: must be ≥ 0 and ≤ 100000 (got {})", crate::limits::fmt(precip)));
            }
            let (h1, m1) = hhmm(f[3], "hour of the minimum temperature")?;
            let (h2, m2) = hhmm(f[4], "hour of the maximum temperature")?;
            let t_min_c = temperature(units, f[5], "minimum temperature")?;
            let t_max_c = temperature(units, f[6], "maximum temperature")?;
            let rh_max = crate::text_input::number_in(f[7], "maximum relative humidity (%)", 0.0, 100.0)?;
            let rh_min = crate::text_input::number_in(f[8], "minimum relative humidity (%)", 0.0, 100.0)?;
            let elevation_m = elevation(units, f[9])?;
            let rain_hhmm = if f.len() == 12 {
                let (a, b) = (hhmm(f[10], "rain start")?, hhmm(f[11], "rain end")?);
                Some((a.0 * 100 + a.1, b.0 * 100 + b.1))
            } else {
                None
            };
            let precip_mm = match units {
                Units::English => precip * 0.254, // hundredths of an inch
                Units::Metric => precip,
            };
            Ok(DailyWeatherRow {
                month,
                day,
                precip_mm,
                hhmm_t_min: h1 * 100 + m1,
                hhmm_t_max: h2 * 100 + m2,
                t_min_c,
                t_max_c,
                rh_max_pct: rh_max,
                rh_min_pct: rh_min,
                elevation_m,
                rain_hhmm,
            })
        };
        match row() {
            Ok(r) => {
                if let Some((pl, p)) = prev {
                    if (r.month, r.day) <= p {
                        if (r.month, r.day) == p {
                            problems.at(line, format!("day {:02}-{:02} repeats line {pl}", r.month, r.day));
                        } else if let Err(m) = next_year(p, (r.month, r.day)) {
                            problems.at(line, m);
                        } else {
                            year += 1;
                        }
                    }
                }
                if r.day > clock::days_in_month(year, r.month) {
                    problems.at(line, format!("month {} has no day {}", r.month, r.day));
                }
                prev = Some((line, (r.month, r.day)));
                days.push(r);
            }
            Err(m) => problems.at(line, m),
        }
        if problems.is_full() {
            break;
        }
    }
    if days.is_empty() && problems.is_empty() {
        problems.push("no data rows: expected one row per day");
    }
    DailyWeather { units, days, notices }
}

/// A temperature in °C within [−60, 60] °C.
fn temperature(units: Units, token: &str, name: &str) -> std::result::Result<f64, String> {
    let t = units.celsius(number(token, name)?);
    if !(-60.0..=60.0).contains(&t) {
        return Err(format!("{name}: `{token}` is {t:.1} °C, outside [−60, 60] °C"));
    }
    Ok(t)
}

/// An elevation in metres within [−500, 9000] m.
fn elevation(units: Units, token: &str) -> std::result::Result<f64, String> {
    let z = units.metres(number(token, "elevation")?);
    if !(-500.0..=9000.0).contains(&z) {
        return Err(format!("elevation: `{token}` is {z:.0} m, outside [−500, 9000] m"));
    }
    Ok(z)
}

/// Read a FlamMap/FARSITE `.wxs` (or `.raws`) weather stream. Times become minutes since
/// `start` (`--start`, ISO 8601) or else since the first row, whose clock time is then the
/// start.
pub fn read_wxs(path: &Path, start: Option<&str>) -> Result<Weather> {
    let start = super::parse_start(start)?;
    let text = super::read_text(path)?;
    let mut problems = Problems::new();
    let w = parse_wxs(&text, start.as_ref(), &mut problems);
    problems.into_result(path)?;
    Ok(w)
}

// Long by design: the header keys, then each row's ten fields with their own messages.
pub(crate) fn parse_wxs(text: &str, start: Option<&ClockTime>, problems: &mut Problems) -> Weather {
    let mut notices = Vec::new();
    let mut units = None;
    let mut count: Option<(usize, usize)> = None;
    let mut periods = Vec::new();
    let mut observations = Vec::new();
    let mut elevation_m = None;
    let mut first = None;
    let mut rows = 0usize;
    for (line, l) in data_lines(text) {
        let head = l.split_whitespace().next().unwrap_or("");
        if head.ends_with(':') || (head.contains(':') && head.parse::<f64>().is_err()) {
            let (key, value) = l.split_once(':').unwrap_or((l, ""));
            let (key, value) = (key.trim().to_ascii_uppercase(), value.trim());
            match key.as_str() {
                "RAWS_UNITS" => match Units::parse(value) {
                    Some(u) => units = Some(u),
                    None => problems
                        .at(line, format!("RAWS_UNITS: unknown units `{}` (expected English or Metric)", clip(value))),
                },
                "RAWS_ELEVATION" => match number(value, "RAWS_ELEVATION") {
                    Ok(z) => elevation_m = Some((line, z)),
                    Err(m) => problems.at(line, m),
                },
                "RAWS" => match int_in(value, "RAWS (number of rows)", 1, crate::limits::MAX_WEATHER_PERIODS as u32) {
                    Ok(n) => count = Some((line, n as usize)),
                    Err(m) => problems.at(line, m),
                },
                _ => notices.push(format!("line {line}: key `{}` ignored", clip(&key))),
            }
            continue;
        }
        if head.eq_ignore_ascii_case("year") {
            continue; // a column-title line
        }
        rows += 1;
        if rows > crate::limits::MAX_WEATHER_PERIODS {
            problems.at(line, format!("more than {} rows", crate::limits::MAX_WEATHER_PERIODS));
            break;
        }
        let u = match units {
            Some(u) => u,
            None => {
                notices.push("no RAWS_UNITS line: read as English (°F, mph), as FARSITE does".into());
                *units.insert(Units::English)
            }
        };
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() != 10 {
            problems.at(
                line,
                format!("expected 10 fields `year month day hhmm temp rh precip wind_speed wind_direction cloud_cover`, found {}", f.len()),
            );
            continue;
        }
        let mut row = || -> std::result::Result<(WeatherPeriod, StationObservation), String> {
            let year = int_in(f[0], "year", 1, 9999)?;
            let month = int_in(f[1], "month", 1, 12)?;
            let day = int_in(f[2], "day", 1, 31)?;
            if day > clock::days_in_month(i64::from(year), month) {
                return Err(format!("{year:04}-{month:02} has no day {day}"));
            }
            let (h, m) = hhmm(f[3], "hhmm")?;
            let air_c = temperature(u, f[4], "temperature")?;
            let rh_pct = crate::text_input::number_in(f[5], "relative humidity (%)", 0.0, 100.0)?;
            let precip = crate::text_input::number_in(f[6], "hourly precipitation", 0.0, 1e4)?;
            let speed = number(f[7], "wind speed")?;
            let v = u.wind_20ft_m_per_s(speed);
            check_wind(v, &format!("{speed} {}", u.speed_unit()))?;
            let dir = number(f[8], "wind direction")?;
            check_direction(dir)?;
            let cloud_pct = crate::text_input::number_in(f[9], "cloud cover (%)", 0.0, 100.0)?;
            let t = ClockTime::from_civil(i64::from(year), month, day, h, m);
            let t_min = minutes(&t, start, &mut first);
            let precip_mm = match u {
                Units::English => precip * 25.4, // inches
                Units::Metric => precip,
            };
            Ok((
                WeatherPeriod { start_min: t_min, wind_20ft_m_per_s: v, wind_from_deg: dir, moisture: None },
                StationObservation { t_min, clock: t, air_c, rh_pct, precip_mm, cloud_pct, wet_rh_pct: None },
            ))
        };
        match row() {
            Ok((p, o)) => {
                periods.push((line, p));
                observations.push(o);
            }
            Err(m) => problems.at(line, m),
        }
        if problems.is_full() {
            break;
        }
    }
    match count {
        None => problems.push("missing `RAWS: n` (the number of rows) before the rows"),
        Some((line, n)) if n != rows && !problems.is_full() => {
            problems.at(line, format!("RAWS: {n} rows declared, {rows} found"))
        }
        _ => {}
    }
    let periods = periods_from_rows(periods, problems);
    let units = units.unwrap_or(Units::English);
    let elevation_m = match elevation_m {
        Some((line, z)) => {
            let z = units.metres(z);
            if !(-500.0..=9000.0).contains(&z) {
                problems.at(line, format!("RAWS_ELEVATION: {z:.0} m, outside [−500, 9000] m"));
            }
            z
        }
        None => {
            notices.push("no RAWS_ELEVATION: the station is taken at the landscape's elevations".into());
            f64::NAN
        }
    };
    let clock_start = start.or(first.as_ref()).map(clock::format_iso8601);
    Weather {
        periods,
        clock_start,
        notices,
        station: Some(StationWeather { elevation_m, rows: observations, weather_at_step_end: false }),
        cloud_pct: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run<T>(f: impl FnOnce(&mut Problems) -> T) -> std::result::Result<T, String> {
        let mut p = Problems::new();
        let v = f(&mut p);
        p.into_result(Path::new("f")).map_err(|e| e.to_string())?;
        Ok(v)
    }

    #[test]
    fn units_convert_as_farsite() {
        // hand-computed: 10 mph = 4.4704 m/s; 23 km/h at 10 m = 23 / 3.6 / 1.15 = 5.5556 m/s at 20 ft
        assert!((Units::English.wind_20ft_m_per_s(10.0) - 4.4704).abs() < 1e-12);
        assert!((Units::Metric.wind_20ft_m_per_s(23.0) - 5.555_555_6).abs() < 1e-6);
        assert!((Units::English.celsius(77.0) - 25.0).abs() < 1e-12);
        assert!((Units::English.metres(4159.0) - 1267.6632).abs() < 1e-9);
    }

    #[test]
    fn wnd_reads_hourly_winds() {
        let t = "English\n4 26 1200 4 220 25\n4 26 1300 10 225 32\n4 27 0 1 17 78\n";
        let w = run(|p| parse_wnd(t, None, p)).unwrap();
        assert_eq!(w.periods.len(), 3);
        assert_eq!(w.periods[1].start_min, 60.0);
        assert_eq!(w.periods[2].start_min, 720.0);
        assert!((w.periods[1].wind_20ft_m_per_s - 4.4704).abs() < 1e-12);
        assert_eq!(w.periods[0].wind_from_deg, 220.0);
        assert_eq!(w.clock_start, None);
        // with --start: the start's year, minutes since it
        let s = clock::parse_iso8601("2013-04-26T11:00").unwrap();
        let w = run(|p| parse_wnd(t, Some(&s), p)).unwrap_err();
        assert!(w.contains("at or before t = 0"), "{w}");
        let s = clock::parse_iso8601("2013-04-26T12:30").unwrap();
        let w = run(|p| parse_wnd(t, Some(&s), p)).unwrap();
        assert_eq!(w.periods[0].start_min, -30.0);
        assert_eq!(w.clock_at(30.0).as_deref(), Some("2013-04-26T13:00"));
        // metric, across the new year
        let w = run(|p| parse_wnd("metric\n12 31 2300 23 90 0\n1 1 0 23 90 0\n", None, p)).unwrap();
        assert_eq!(w.periods[1].start_min, 60.0);
        assert!((w.periods[0].wind_20ft_m_per_s - 5.555_555_6).abs() < 1e-6);
        // a 29 February (written with a leading zero) makes the year a leap year
        let w = run(|p| parse_wnd("English\n02 28 2300 4 220 25\n02 29 0 4 220 25\n", None, p)).unwrap();
        assert_eq!(w.periods[1].start_min, 60.0);
        // no units line: English with a notice
        let w = run(|p| parse_wnd("4 26 1200 4 220 25\n", None, p)).unwrap();
        assert!(w.notices[0].contains("English"));
    }

    #[test]
    fn wnd_broken_files_name_the_line() {
        for (t, want) in [
            ("Imperial\n4 26 1200 4 220 25\n", "line 1: unknown units `Imperial`"),
            ("English\n4 26 1200 4 220\n", "line 2: expected 6 fields"),
            ("English\n4 26 1260 4 220 25\n", "line 2: hhmm: `1260` is not a time"),
            ("English\n13 26 1200 4 220 25\n", "line 2: month: expected an integer in [1, 12]"),
            ("English\n2 30 1200 4 220 25\n", "line 2: 2001-02 has no day 30"),
            ("English\n4 26 1200 300 220 25\n", "line 2: wind speed 300 mph (20 ft) is 134.1 m/s"),
            ("English\n4 26 1200 4 -10 25\n", "line 2: wind direction"),
            ("English\n4 26 1200 4 220 25\n4 26 1100 4 220 25\n", "line 3: time -60 min is not after"),
            ("English\n4 26 1200 x 220 25\n", "line 2: wind speed: expected a number"),
            ("English\n7 15 1200 4 220 25\n7 14 1300 4 220 25\n", "line 3: date 07-14 goes back from 07-15"),
        ] {
            let e = run(|p| parse_wnd(t, None, p)).unwrap_err();
            assert!(e.contains(want), "{t:?}: {e}");
        }
    }

    #[test]
    fn wtr_is_read_and_checked() {
        let t = "English\n4 26 0 2200 1300 59 79 52 19 4159 1200 2300\n4 27 10 500 1200 57 80 47 22 4159\n";
        let d = run(|p| parse_wtr(t, p)).unwrap();
        assert_eq!(d.days.len(), 2);
        assert!((d.days[0].t_min_c - 15.0).abs() < 1e-12);
        assert!((d.days[1].precip_mm - 2.54).abs() < 1e-12);
        assert_eq!(d.days[0].rain_hhmm, Some((1200, 2300)));
        assert!(!d.notices.iter().any(|n| n.contains("out of scope")), "{:?}", d.notices);
        for (t, want) in [
            ("English\n4 26 0 2200 1300 59 79 52 19\n", "line 2: expected 10 or 12 fields"),
            ("English\n4 26 0 2200 1300 59 79 152 19 4159\n", "line 2: maximum relative humidity"),
            ("Metric\n4 26 0 2200 1300 65 79 52 19 4159\n", "line 2: minimum temperature: `65` is 65.0 °C"),
            (
                "English\n4 26 0 2200 1300 59 79 52 19 4159\n4 26 0 2200 1300 59 79 52 19 4159\n",
                "line 3: day 04-26 repeats",
            ),
            ("Kelvin\n4 26 0 2200 1300 59 79 52 19 4159\n", "unknown units"),
            (
                "English\n4 27 0 2200 1300 59 79 52 19 4159\n4 26 0 2200 1300 59 79 52 19 4159\n",
                "line 3: date 04-26 goes back",
            ),
        ] {
            let e = run(|p| parse_wtr(t, p)).unwrap_err();
            assert!(e.contains(want), "{t:?}: {e}");
        }
    }

    #[test]
    fn wxs_reads_a_raws_stream() {
        let t = "RAWS_ELEVATION: 4159\nRAWS_UNITS: English\nRAWS: 3\n\
                 2013 4 26 1200 77 26 0.00 4 220 25\n2013 4 26 1300 79 23 0.00 10 225 32\n2013 4 27 0 60 52 0.00 1 84 70\n";
        let w = run(|p| parse_wxs(t, None, p)).unwrap();
        assert_eq!(w.periods.iter().map(|p| p.start_min).collect::<Vec<_>>(), [0.0, 60.0, 720.0]);
        assert!((w.periods[1].wind_20ft_m_per_s - 4.4704).abs() < 1e-12);
        assert_eq!(w.clock_start.as_deref(), Some("2013-04-26T12:00"));
        assert_eq!(w.clock_at(720.0).as_deref(), Some("2013-04-27T00:00"));
        let s = clock::parse_iso8601("2013-04-26T12:30").unwrap();
        let w = run(|p| parse_wxs(t, Some(&s), p)).unwrap();
        assert_eq!(w.periods[1].start_min, 30.0);
        // metric: km/h at 10 m
        let t = "RAWS_UNITS: Metric\nRAWS_ELEVATION: 1268\nRAWS: 1\nYear Mth Day Time Temp RH HrlyPcp WindSpd WindDir CloudCov\n\
                 2013 4 26 1200 25 26 0.0 23 220 25\n";
        let w = run(|p| parse_wxs(t, None, p)).unwrap();
        assert!((w.periods[0].wind_20ft_m_per_s - 5.555_555_6).abs() < 1e-6);
    }

    #[test]
    fn wxs_broken_files_name_the_line() {
        let head = "RAWS_ELEVATION: 4159\nRAWS_UNITS: English\nRAWS: 1\n";
        for (t, want) in [
            (
                "RAWS_UNITS: Furlongs\nRAWS: 1\n2013 4 26 1200 77 26 0.00 4 220 25\n",
                "line 1: RAWS_UNITS: unknown units `Furlongs`",
            ),
            ("RAWS_UNITS: English\n2013 4 26 1200 77 26 0.00 4 220 25\n", "missing `RAWS: n`"),
            (
                "RAWS_UNITS: English\nRAWS: 2\n2013 4 26 1200 77 26 0.00 4 220 25\n",
                "line 2: RAWS: 2 rows declared, 1 found",
            ),
            (&format!("{head}2013 4 26 1200 77 26 0.00 4 220\n"), "line 4: expected 10 fields"),
            (&format!("{head}2013 4 26 1200 77 126 0.00 4 220 25\n"), "line 4: relative humidity"),
            (&format!("{head}2013 2 29 1200 77 26 0.00 4 220 25\n"), "line 4: 2013-02 has no day 29"),
            (&format!("{head}2013 4 26 1200 77 26 0.00 250 220 25\n"), "line 4: wind speed 250 mph"),
            (&format!("{head}2013 4 26 1200 77 26 0.00 4 inf 25\n"), "line 4: wind direction: expected a finite"),
        ] {
            let e = run(|p| parse_wxs(t, None, p)).unwrap_err();
            assert!(e.contains(want), "{t:?}: {e}");
        }
        let t =
            "RAWS_UNITS: English\nRAWS: 2\n2013 4 26 1200 77 26 0.00 4 220 25\n2013 4 26 1200 77 26 0.00 4 220 25\n";
        assert!(run(|p| parse_wxs(t, None, p)).unwrap_err().contains("line 4: time 0 min is not after line 3's 0 min"));
    }
}
