//! The CSV weather stream: a header naming the columns (any order), then one row per period.
//!
//! Columns: `t_min` (minutes since the start) or `time` (ISO 8601 clock time, with `--start`
//! or else the first row as the start), `wind_20ft_m_per_s`, `wind_from_deg`, and optionally
//! all five of `m1h_pct,m10h_pct,m100h_pct,herb_pct,woody_pct`. Any other column is an error.

use super::{check_direction, check_wind, clock, periods_from_rows, Weather, WeatherPeriod};
use crate::behave::surface::FuelMoisture;
use crate::error::Result;
use crate::text_input::{number, CsvTable, Problems};
use std::path::Path;

const MOISTURE_COLUMNS: [&str; 5] = ["m1h_pct", "m10h_pct", "m100h_pct", "herb_pct", "woody_pct"];

/// Read a CSV weather stream. `start` is `--start` (ISO 8601): with a `t_min` column it only
/// sets the clock time of t = 0; with a `time` column the times become minutes since it.
pub fn read_weather_csv(path: &Path, start: Option<&str>) -> Result<Weather> {
    let start = super::parse_start(start)?;
    let text = super::read_text(path)?;
    let mut problems = Problems::new();
    let weather = parse(&text, start, &mut problems);
    problems.into_result(path)?;
    weather.ok_or_else(|| crate::text_input::invalid(path, "no weather stream could be read"))
}

/// The stream in `text`; `None` when the header is unusable (the problems say why).
fn parse(text: &str, start: Option<clock::ClockTime>, problems: &mut Problems) -> Option<Weather> {
    let table = CsvTable::parse(text, crate::limits::MAX_WEATHER_PERIODS, problems)?;
    let known =
        |c: &str| ["t_min", "time", "wind_20ft_m_per_s", "wind_from_deg"].contains(&c) || MOISTURE_COLUMNS.contains(&c);
    let unknown: Vec<&str> = table.columns.iter().map(String::as_str).filter(|c| !known(c)).collect();
    if !unknown.is_empty() {
        problems.at(
            1,
            format!(
                "unknown column(s) {} (expected t_min or time, wind_20ft_m_per_s, wind_from_deg, and optionally {})",
                unknown.iter().map(|c| format!("`{c}`")).collect::<Vec<_>>().join(", "),
                MOISTURE_COLUMNS.join(",")
            ),
        );
    }
    let (t_col, time_col) = (table.column("t_min"), table.column("time"));
    if t_col.is_some() && time_col.is_some() {
        problems.push("header: give either a `t_min` or a `time` column, not both");
    } else if t_col.is_none() && time_col.is_none() {
        problems.push("header: missing column `t_min` (minutes since the start) or `time` (ISO 8601 clock time)");
    }
    let wind_col = table.column("wind_20ft_m_per_s");
    let dir_col = table.column("wind_from_deg");
    for (name, col) in [("wind_20ft_m_per_s", wind_col), ("wind_from_deg", dir_col)] {
        if col.is_none() {
            problems.push(format!("header: missing column `{name}`"));
        }
    }
    let m_cols: Vec<Option<usize>> = MOISTURE_COLUMNS.iter().map(|c| table.column(c)).collect();
    let m_given = m_cols.iter().filter(|c| c.is_some()).count();
    if m_given != 0 && m_given != 5 {
        let missing: Vec<&str> =
            MOISTURE_COLUMNS.iter().zip(&m_cols).filter(|(_, c)| c.is_none()).map(|(n, _)| *n).collect();
        problems.push(format!("header: moisture columns come all five or none; missing {}", missing.join(", ")));
    }
    let (Some(wind_col), Some(dir_col)) = (wind_col, dir_col) else { return None };
    if !problems.is_empty() {
        return None;
    }
    // with clock times and no --start, the first row is t = 0
    let mut notices = Vec::new();
    let start = match (time_col, start, table.rows.first()) {
        (Some(c), None, Some((line, f))) => match clock::parse_iso8601(f[c]) {
            Ok(s) => {
                notices.push(format!("no --start: t = 0 is the first weather time, {}", clock::format_iso8601(&s)));
                Some(s)
            }
            Err(m) => {
                problems.at(*line, format!("time: {m}"));
                return None;
            }
        },
        (_, s, _) => s,
    };
    let mut rows = Vec::with_capacity(table.rows.len());
    for (line, f) in &table.rows {
        let mut bad = |m: String| problems.at(*line, m);
        let t = match (t_col, time_col, &start) {
            (Some(c), _, _) => number(f[c], "t_min").map_err(&mut bad).ok(),
            (_, Some(c), Some(s)) => match clock::parse_iso8601(f[c]) {
                Ok(t) => Some(t.minutes_since(s)),
                Err(m) => {
                    bad(format!("time: {m}"));
                    None
                }
            },
            _ => None,
        };
        let wind = number(f[wind_col], "wind_20ft_m_per_s")
            .and_then(|v| check_wind(v, &format!("{v} m/s")).map(|_| v))
            .map_err(&mut bad)
            .ok();
        let dir =
            number(f[dir_col], "wind_from_deg").and_then(|v| check_direction(v).map(|_| v)).map_err(&mut bad).ok();
        let moisture = if m_given == 5 {
            let v: Vec<Option<f64>> = m_cols
                .iter()
                .zip(MOISTURE_COLUMNS)
                .map(|(c, n)| number(f[c.unwrap_or(0)], n).map_err(&mut bad).ok())
                .collect();
            match v[..] {
                [Some(a), Some(b), Some(c), Some(d), Some(e)] => {
                    let m = FuelMoisture { m1h_pct: a, m10h_pct: b, m100h_pct: c, herb_pct: d, woody_pct: e };
                    super::check_moisture(&m).map_err(&mut bad).ok().map(|_| Some(m))
                }
                _ => None,
            }
        } else {
            Some(None)
        };
        if let (Some(t), Some(wind), Some(dir), Some(moisture)) = (t, wind, dir, moisture) {
            rows.push((*line, WeatherPeriod { start_min: t, wind_20ft_m_per_s: wind, wind_from_deg: dir, moisture }));
        }
        if problems.is_full() {
            return None;
        }
    }
    let periods = periods_from_rows(rows, problems);
    Some(Weather {
        periods,
        clock_start: start.as_ref().map(clock::format_iso8601),
        notices,
        station: None,
        cloud_pct: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, start: Option<&str>) -> std::result::Result<Weather, String> {
        let mut p = Problems::new();
        let s = start.map(|s| clock::parse_iso8601(s).unwrap());
        let w = parse(text, s, &mut p);
        p.into_result(Path::new("w.csv")).map_err(|e| e.to_string())?;
        Ok(w.unwrap())
    }

    #[test]
    fn minutes_and_any_column_order() {
        let w = read("wind_from_deg,t_min,wind_20ft_m_per_s\n180,0,4.5\n270,60,8\n", None).unwrap();
        assert_eq!(w.periods.len(), 2);
        assert_eq!(w.periods[1].start_min, 60.0);
        assert_eq!(w.periods[1].wind_20ft_m_per_s, 8.0);
        assert_eq!(w.periods[1].wind_from_deg, 270.0);
        assert_eq!(w.clock_start, None);
    }

    #[test]
    fn moistures_ride_along() {
        let w = read(
            "t_min,wind_20ft_m_per_s,wind_from_deg,m1h_pct,m10h_pct,m100h_pct,herb_pct,woody_pct\n0,3,90,6,7,8,60,90\n",
            None,
        )
        .unwrap();
        let m = w.periods[0].moisture.unwrap();
        assert_eq!((m.m1h_pct, m.m100h_pct, m.woody_pct), (6.0, 8.0, 90.0));
        let e = read("t_min,wind_20ft_m_per_s,wind_from_deg,m1h_pct\n0,3,90,6\n", None).unwrap_err();
        assert!(e.contains("all five or none"), "{e}");
        let e = read(
            "t_min,wind_20ft_m_per_s,wind_from_deg,m1h_pct,m10h_pct,m100h_pct,herb_pct,woody_pct\n0,3,90,0,7,8,60,90\n",
            None,
        )
        .unwrap_err();
        assert!(e.contains("line 2: 1-h moisture"), "{e}");
    }

    #[test]
    fn clock_times_become_minutes() {
        let t = "time,wind_20ft_m_per_s,wind_from_deg\n2026-07-14T12:00,3,90\n2026-07-14T13:30,5,100\n";
        let w = read(t, Some("2026-07-14T13:00")).unwrap();
        assert_eq!(w.periods[0].start_min, -60.0);
        assert_eq!(w.periods[1].start_min, 30.0);
        assert_eq!(w.clock_start.as_deref(), Some("2026-07-14T13:00"));
        // without --start the first row is t = 0
        let w = read(t, None).unwrap();
        assert_eq!(w.periods[1].start_min, 90.0);
        assert_eq!(w.clock_at(90.0).as_deref(), Some("2026-07-14T13:30"));
        // offsets are honoured: 20:00Z is 13:00-07:00
        let t = "time,wind_20ft_m_per_s,wind_from_deg\n2026-07-14T20:00Z,3,90\n";
        assert_eq!(read(t, Some("2026-07-14T13:00-07:00")).unwrap().periods[0].start_min, 0.0);
    }

    #[test]
    fn broken_files_name_the_line() {
        let cases = [
            ("t_min,wind_20ft_m_per_s,wind_from_deg\n0,abc,90\n", "line 2: wind_20ft_m_per_s: expected a number"),
            ("t_min,wind_20ft_m_per_s,wind_from_deg\n0,150,90\n", "line 2: wind speed 150 m/s"),
            ("t_min,wind_20ft_m_per_s,wind_from_deg\n0,5,400\n", "line 2: wind direction"),
            ("t_min,wind_20ft_m_per_s,wind_from_deg\n0,5,NaN\n", "line 2: wind_from_deg: expected a finite number"),
            ("t_min,wind_20ft_m_per_s,wind_from_deg\n0,5,90\n60,5,90\n30,5,90\n", "line 4: time 30 min is not after"),
            ("0,5,90\n", "line 1: expected a header"),
            ("t_min,wind_20ft_m_per_s,wind_from_deg,gust\n0,5,90,7\n", "unknown column(s) `gust`"),
            ("t_min,wind_from_deg\n0,90\n", "missing column `wind_20ft_m_per_s`"),
            ("wind_20ft_m_per_s,wind_from_deg\n5,90\n", "missing column `t_min`"),
            ("t_min,wind_20ft_m_per_s,wind_from_deg\n0,5\n", "line 2: expected 3 comma-separated fields"),
            ("time,wind_20ft_m_per_s,wind_from_deg\n2026-07-14T13:00,5,90\n2026-07-14T25:00,5,90\n", "line 3: time:"),
            ("t_min,wind_20ft_m_per_s,wind_from_deg\n", "no data rows"),
        ];
        for (text, want) in cases {
            let e = read(text, None).unwrap_err();
            assert!(e.starts_with("w.csv:") && e.contains(want), "{text:?}: {e}");
        }
    }
}
