//! Clock times: a small ISO 8601 reader and writer for the forms weather streams use
//! (`2026-07-14T13:00`, optional seconds and fraction, `Z` or a `±hh:mm` offset; a space may
//! stand for the `T`), and the proleptic Gregorian calendar they count days on.
//!
//! A time without an offset is read in the offset of the reference time it is compared with
//! (`--start`, else the stream's first time that has one, else UTC): a file written in one
//! local time zone needs no offsets at all.

/// A clock time: minutes since 1970-01-01T00:00 on its own wall clock, and its UTC offset when
/// it gave one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClockTime {
    pub wall_min: f64,
    pub offset_min: Option<i32>,
}

impl ClockTime {
    /// Minutes since 1970-01-01T00:00Z, reading a time without an offset in `default_offset_min`.
    pub fn utc_min(&self, default_offset_min: i32) -> f64 {
        self.wall_min - f64::from(self.offset_min.unwrap_or(default_offset_min))
    }

    /// Minutes from `start` to `self` (times without an offset read in the other's offset).
    pub fn minutes_since(&self, start: &ClockTime) -> f64 {
        let reference = start.offset_min.or(self.offset_min).unwrap_or(0);
        self.utc_min(reference) - start.utc_min(reference)
    }

    /// From a calendar date and a wall-clock hour and minute.
    pub fn from_civil(year: i64, month: u32, day: u32, hour: u32, minute: u32) -> ClockTime {
        let days = days_from_civil(year, month, day);
        ClockTime { wall_min: (days * 1440) as f64 + f64::from(hour * 60 + minute), offset_min: None }
    }

    /// This time `t_min` minutes later, on the same offset.
    pub fn plus_min(&self, t_min: f64) -> ClockTime {
        ClockTime { wall_min: self.wall_min + t_min, offset_min: self.offset_min }
    }
}

/// Days from 1970-01-01 to `year-month-day` (proleptic Gregorian; `month` 1–12).
pub fn days_from_civil(year: i64, month: u32, day: u32) -> i64 {
    // shift the year to start in March so the leap day is the last day of the year
    let y = if month <= 2 { year - 1 } else { year };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (i64::from(month) + 9) % 12;
    let doy = (153 * mp + 2) / 5 + i64::from(day) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The calendar date `days` after 1970-01-01.
pub fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if month <= 2 { yoe + era * 400 + 1 } else { yoe + era * 400 }, month, day)
}

/// Whether `year` has a 29 February.
pub fn is_leap(year: i64) -> bool {
    (year % 4 == 0 && year % 100 != 0) || year % 400 == 0
}

/// Days in `month` (1–12) of `year`.
pub fn days_in_month(year: i64, month: u32) -> u32 {
    match month {
        2 if is_leap(year) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

const EXPECTED: &str = "expected an ISO 8601 clock time such as 2026-07-14T13:00 (optional :ss, and Z or ±hh:mm)";

/// Read an ISO 8601 date and time: `YYYY-MM-DDThh:mm[:ss[.f]][Z|±hh:mm|±hhmm]`.
pub fn parse_iso8601(s: &str) -> Result<ClockTime, String> {
    let s = s.trim();
    let bad = || format!("`{}`: {EXPECTED}", crate::text_input::clip(s));
    if !s.is_ascii() || s.len() < 16 {
        return Err(bad());
    }
    let b = s.as_bytes();
    if b[4] != b'-' || b[7] != b'-' || !(b[10] == b'T' || b[10] == b't' || b[10] == b' ') || b[13] != b':' {
        return Err(bad());
    }
    let int = |r: std::ops::Range<usize>| -> Option<u32> {
        let t = &s[r];
        t.bytes().all(|c| c.is_ascii_digit()).then(|| t.parse().ok()).flatten()
    };
    let (Some(year), Some(month), Some(day), Some(hour), Some(minute)) =
        (int(0..4), int(5..7), int(8..10), int(11..13), int(14..16))
    else {
        return Err(bad());
    };
    let mut rest = &s[16..];
    let mut seconds = 0.0;
    if let Some(r) = rest.strip_prefix(':') {
        let end = r.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(r.len());
        let sec = &r[..end];
        if sec.len() < 2 || !sec.as_bytes()[..2].iter().all(u8::is_ascii_digit) || sec.ends_with('.') {
            return Err(bad());
        }
        seconds = sec.parse::<f64>().map_err(|_| bad())?;
        rest = &r[end..];
    }
    let offset_min = match rest {
        "" => None,
        "Z" | "z" => Some(0),
        _ => {
            let sign = match rest.as_bytes()[0] {
                b'+' => 1,
                b'-' => -1,
                _ => return Err(bad()),
            };
            let o = &rest[1..];
            let (h, m) = match o.len() {
                5 if o.as_bytes()[2] == b':' => (&o[0..2], &o[3..5]),
                4 => (&o[0..2], &o[2..4]),
                2 => (&o[0..2], "00"),
                _ => return Err(bad()),
            };
            let num = |t: &str| t.bytes().all(|c| c.is_ascii_digit()).then(|| t.parse::<i32>().ok()).flatten();
            let (Some(h), Some(m)) = (num(h), num(m)) else { return Err(bad()) };
            if h > 18 || m > 59 {
                return Err(format!("`{s}`: UTC offset out of range (at most ±18:00)"));
            }
            Some(sign * (h * 60 + m))
        }
    };
    if year < 1 || !(1..=12).contains(&month) {
        return Err(format!("`{s}`: no month {month:02} (expected 01–12)"));
    }
    if day < 1 || day > days_in_month(i64::from(year), month) {
        return Err(format!("`{s}`: {year:04}-{month:02} has no day {day:02}"));
    }
    if hour > 24 || minute > 59 || seconds >= 60.0 || (hour == 24 && (minute > 0 || seconds > 0.0)) {
        return Err(format!("`{s}`: no such time of day (expected hh 00–23, mm 00–59, ss 00–59)"));
    }
    let days = days_from_civil(i64::from(year), month, day);
    let wall_min = (days * 1440) as f64 + f64::from(hour * 60 + minute) + seconds / 60.0;
    Ok(ClockTime { wall_min, offset_min })
}

/// The clock time `t_min` minutes after `start` (ISO 8601), on the start's UTC offset; None
/// when `start` does not parse.
pub fn clock_after(start: &str, t_min: f64) -> Option<String> {
    let start = parse_iso8601(start).ok()?;
    Some(format_iso8601(&start.plus_min(t_min)))
}

/// Write a clock time as ISO 8601: `YYYY-MM-DDThh:mm`, `:ss` when the seconds are not zero, and
/// the offset when it has one (`Z` for UTC).
pub fn format_iso8601(t: &ClockTime) -> String {
    let total_s = (t.wall_min * 60.0).round();
    let days = (total_s / 86_400.0).floor();
    let sec_of_day = (total_s - days * 86_400.0) as i64;
    let (y, mo, d) = civil_from_days(days as i64);
    let (h, mi, s) = (sec_of_day / 3600, (sec_of_day / 60) % 60, sec_of_day % 60);
    let mut out = format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}");
    if s != 0 {
        out.push_str(&format!(":{s:02}"));
    }
    match t.offset_min {
        None => {}
        Some(0) => out.push('Z'),
        Some(o) => out.push_str(&format!("{}{:02}:{:02}", if o < 0 { '-' } else { '+' }, o.abs() / 60, o.abs() % 60)),
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calendar_round_trips() {
        assert_eq!(days_from_civil(1970, 1, 1), 0);
        assert_eq!(days_from_civil(2000, 3, 1), 11_017);
        assert_eq!(days_from_civil(1969, 12, 31), -1);
        for d in [-800_000, -1, 0, 59, 11_016, 20_000, 2_000_000] {
            let (y, m, dd) = civil_from_days(d);
            assert_eq!(days_from_civil(y, m, dd), d);
        }
        assert_eq!(civil_from_days(days_from_civil(2024, 2, 29)), (2024, 2, 29));
        assert!(is_leap(2000) && !is_leap(1900) && is_leap(2024) && !is_leap(2026));
    }

    #[test]
    fn parses_the_forms() {
        let a = parse_iso8601("2026-07-14T13:00").unwrap();
        let b = parse_iso8601("2026-07-14T14:30:30Z").unwrap();
        assert_eq!(a.offset_min, None);
        assert_eq!(b.offset_min, Some(0));
        assert!((b.minutes_since(&a) - 90.5).abs() < 1e-9);
        // 13:00-07:00 is 20:00Z
        let c = parse_iso8601("2026-07-14T13:00-07:00").unwrap();
        let d = parse_iso8601("2026-07-14T20:00Z").unwrap();
        assert_eq!(d.minutes_since(&c), 0.0);
        assert_eq!(parse_iso8601("2026-07-14 13:00+0530").unwrap().offset_min, Some(330));
        // across a month end and a leap day
        let e = parse_iso8601("2024-02-28T23:00").unwrap();
        let f = parse_iso8601("2024-03-01T01:00").unwrap();
        assert_eq!(f.minutes_since(&e), 26.0 * 60.0);
    }

    #[test]
    fn refuses_broken_times() {
        for s in [
            "",
            "2026-07-14",
            "2026/07/14T13:00",
            "2026-13-01T00:00",
            "2026-02-29T00:00",
            "2026-07-14T25:00",
            "2026-07-14T13:60",
            "2026-07-14T13:00:60",
            "2026-07-14T13:00+19:00",
            "2026-07-14T13:00Q",
            "2026-07-14T13:00:",
            "２０２６-07-14T13:00",
            "+026-07-14T13:00",
        ] {
            assert!(parse_iso8601(s).is_err(), "{s}");
        }
    }

    #[test]
    fn formats_back() {
        for s in ["2026-07-14T13:00", "2026-07-14T13:00:30Z", "1999-12-31T23:59-07:00", "2026-01-01T00:00+05:30"] {
            assert_eq!(format_iso8601(&parse_iso8601(s).unwrap()), s);
        }
        let t = parse_iso8601("2026-12-31T23:00Z").unwrap().plus_min(90.0);
        assert_eq!(format_iso8601(&t), "2027-01-01T00:30Z");
    }
}
