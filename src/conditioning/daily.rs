//! Hourly station weather from a FARSITE `.wtr` file's days, the way FARSITE derives it for its
//! fuel sticks: temperature and humidity on a sine between the day's extremes (the minimum at
//! its hour, the maximum at its hour, the night curve toward the next day's minimum), the day's
//! rain spread evenly between its start and end times, a rainy hour at 90 % humidity or more and
//! overcast, the cloud cover of the wind stream (`.wnd`) otherwise. Conditioning starts at 00:00
//! of the file's second day (the first only shapes the night before it), and each hour takes
//! the weather at its end.

use crate::weather::clock::{civil_from_days, days_from_civil, ClockTime};
use crate::weather::{DailyWeather, DailyWeatherRow, StationObservation, StationWeather};

/// A clock hhmm in "decimal hundreds" (minutes as hundredths of an hour × 100).
fn decimal_hundreds(hhmm: f64) -> f64 {
    100.0 * (hhmm / 100.0).floor() + (10.0 / 6.0) * (hhmm % 100.0)
}

/// Temperature (°F) and humidity (%) at clock `hhmm` of day `k` of `days` (FARSITE's diurnal
/// curve: after the day's maximum it falls toward the next day's minimum, before the day's
/// minimum it comes from the day before's maximum).
fn diurnal(days: &[DailyWeatherRow], k: usize, hhmm: f64) -> (f64, f64) {
    let f = |c: f64| c * 1.8 + 32.0;
    let d = &days[k];
    let (mut hmin, mut hmax) = (d.hhmm_t_min as f64, d.hhmm_t_max as f64);
    let (mut t_min, mut t_max) = (f(d.t_min_c), f(d.t_max_c));
    let (mut rh_max, mut rh_min) = (d.rh_max_pct, d.rh_min_pct);
    if hhmm > hmax {
        if let Some(n) = days.get(k + 1) {
            hmin = n.hhmm_t_min as f64;
            t_min = f(n.t_min_c);
            rh_max = n.rh_max_pct;
        }
    } else if hhmm < hmin && k > 0 {
        let p = &days[k - 1];
        hmax = p.hhmm_t_max as f64;
        t_max = f(p.t_max_c);
        rh_min = p.rh_min_pct;
    }
    let (h1, h2, hour) = (decimal_hundreds(hmin), decimal_hundreds(hmax), decimal_hundreds(hhmm));
    let (tau, length, sign) = if (h1..=h2).contains(&hour) {
        (hour - h1, h2 - h1, 1.0)
    } else if hour > h2 {
        (hour - h2, 2400.0 - h2 + h1, -1.0)
    } else {
        (2400.0 - h2 + hour, 2400.0 - h2 + h1, -1.0)
    };
    if length <= 0.0 {
        return (t_max, rh_min);
    }
    let s = (std::f64::consts::PI * (tau / length - 0.5)).sin();
    let t = 0.5 * (t_max + t_min) + sign * 0.5 * (t_max - t_min) * s;
    let rh = 0.5 * (rh_max + rh_min) + sign * 0.5 * (rh_min - rh_max) * s;
    (t, rh.clamp(0.0, 99.0))
}

/// Rain (mm) of `day` between wall-clock minutes `a` and `b` of that day's date (its rain
/// spread evenly from its start to its end time, over the whole day when it gives none).
fn rain_between(day: &DailyWeatherRow, day_start_wall: f64, a: f64, b: f64) -> f64 {
    if day.precip_mm <= 0.0 {
        return 0.0;
    }
    let minute = |hhmm: u32| f64::from(hhmm / 100 * 60 + hhmm % 100);
    let (s, e) = match day.rain_hhmm {
        Some((s, e)) if e > s => (minute(s), minute(e)),
        _ => (0.0, 1440.0),
    };
    let (s, e) = (day_start_wall + s, day_start_wall + e);
    day.precip_mm * ((b.min(e) - a.max(s)).max(0.0) / (e - s))
}

/// Hourly records (each the weather at its hour's end, [`StationWeather::weather_at_step_end`])
/// from 00:00 of the second day (the first when there is one) until `until_min` after `start`
/// or the end of the last day,
/// the `.wtr` rows dated in `year` (a row before the one above it rolls into the next year), the
/// cloud cover `cloud_at(t_min)`. `None` with no day, or when the days do not reach the start.
pub fn hourly_from_daily(
    daily: &DailyWeather,
    start: &ClockTime,
    until_min: f64,
    cloud_at: impl Fn(f64) -> f64,
) -> Option<StationWeather> {
    let days = &daily.days;
    let (y0, _, _) = civil_from_days((start.wall_min / 1440.0).floor() as i64);
    // each day's date: in the start's year, or the year before when the file begins before a
    // new year the start lies after
    let mut year = y0;
    if let Some(first) = days.first() {
        let d0 = days_from_civil(y0, first.month, first.day) as f64 * 1440.0;
        if d0 > start.wall_min + 180.0 * 1440.0 {
            year -= 1;
        }
    }
    let mut dates = Vec::with_capacity(days.len());
    let mut prev: Option<(u32, u32)> = None;
    for d in days {
        if prev.is_some_and(|p| (d.month, d.day) < p) {
            year += 1;
        }
        prev = Some((d.month, d.day));
        dates.push(days_from_civil(year, d.month, d.day) as f64 * 1440.0);
    }
    let first_day = if days.len() > 1 { 1 } else { 0 };
    let begin_wall = *dates.get(first_day)?;
    if begin_wall > start.wall_min {
        return None;
    }
    let until_wall = (start.wall_min + until_min).min(dates.last().copied().unwrap_or(begin_wall) + 1440.0);
    let hours = ((until_wall - begin_wall) / 60.0).ceil() as usize + 3;
    let mut rows = Vec::with_capacity(hours.min(366 * 24 + 3));
    for h in 0..hours.min(366 * 24 + 3) {
        let a = begin_wall + 60.0 * h as f64;
        let b = a + 60.0;
        // the day holding the hour's end (the last day's curve holds after the file ends)
        let day_of = |w: f64| dates.iter().rposition(|&d| d <= w - 1e-9).unwrap_or(0);
        let k = day_of(b);
        let hhmm = {
            let m = (b - dates[k]).min(1440.0);
            (m / 60.0).floor() * 100.0 + m % 60.0
        };
        let (t_f, rh) = diurnal(days, k, hhmm);
        let mut rh = rh;
        let rain_mm: f64 = (0..days.len()).map(|j| rain_between(&days[j], dates[j], a, b)).sum();
        let t_min = a - start.wall_min;
        let mut cloud_pct = cloud_at(b - start.wall_min);
        let wet_rh = days[k].rh_max_pct.clamp(90.0, 99.0);
        if rain_mm > 0.0 {
            rh = wet_rh;
            cloud_pct = 100.0;
        }
        rows.push(StationObservation {
            t_min,
            clock: ClockTime { wall_min: a, offset_min: start.offset_min },
            air_c: (t_f - 32.0) / 1.8,
            rh_pct: rh,
            precip_mm: rain_mm,
            cloud_pct,
            wet_rh_pct: Some(wet_rh),
        });
    }
    Some(StationWeather { elevation_m: days[first_day].elevation_m, rows, weather_at_step_end: true })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn day(month: u32, day: u32) -> DailyWeatherRow {
        DailyWeatherRow {
            month,
            day,
            precip_mm: 0.0,
            hhmm_t_min: 500,
            hhmm_t_max: 1500,
            t_min_c: (55.0 - 32.0) / 1.8,
            t_max_c: (80.0 - 32.0) / 1.8,
            rh_max_pct: 70.0,
            rh_min_pct: 25.0,
            elevation_m: 152.4,
            rain_hhmm: None,
        }
    }

    /// The day's extremes at their hours, the mean half-way, and FARSITE's value at 01:00
    /// (59.71 °F: the night curve from 80 °F at 15:00 toward 55 °F at 05:00).
    #[test]
    fn the_diurnal_curve() {
        let days = vec![day(4, 25), day(4, 26), day(4, 27)];
        let (t, rh) = diurnal(&days, 1, 500.0);
        assert!((t - 55.0).abs() < 1e-9 && (rh - 70.0).abs() < 1e-9);
        let (t, rh) = diurnal(&days, 1, 1500.0);
        assert!((t - 80.0).abs() < 1e-9 && (rh - 25.0).abs() < 1e-9);
        assert!((diurnal(&days, 1, 1000.0).0 - 67.5).abs() < 1e-9);
        assert!((diurnal(&days, 1, 100.0).0 - 59.71).abs() < 0.01, "{}", diurnal(&days, 1, 100.0).0);
        // the evening falls toward the next morning
        assert!(diurnal(&days, 1, 2000.0).0 < 80.0 && diurnal(&days, 1, 2000.0).0 > 55.0);
    }

    #[test]
    fn hours_from_the_second_day_with_the_rain_spread() {
        let mut days = vec![day(4, 25), day(4, 26), day(4, 27)];
        days[1].precip_mm = 2.54;
        days[1].rain_hhmm = Some((1300, 1500));
        let daily = DailyWeather { units: crate::weather::farsite::Units::English, days, notices: vec![] };
        let start = ClockTime::from_civil(2026, 4, 26, 12, 0);
        let s = hourly_from_daily(&daily, &start, 420.0, |_| 25.0).unwrap();
        assert_eq!(s.rows[0].t_min, -720.0); // 00:00 of the second day
        assert!(s.weather_at_step_end);
        let wet: Vec<_> = s.rows.iter().filter(|r| r.precip_mm > 0.0).collect();
        assert_eq!(wet.len(), 2);
        assert_eq!((wet[0].t_min, wet[1].t_min), (60.0, 120.0));
        assert!((wet[0].precip_mm - 1.27).abs() < 1e-9 && wet[0].cloud_pct == 100.0 && wet[0].rh_pct >= 90.0);
        assert!(s.rows.iter().filter(|r| r.precip_mm == 0.0).all(|r| r.cloud_pct == 25.0));
        // a start before the days begin: nothing to condition from
        assert!(hourly_from_daily(&daily, &ClockTime::from_civil(2026, 4, 20, 12, 0), 60.0, |_| 0.0).is_none());
    }
}
