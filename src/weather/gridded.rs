//! Gridded winds: per period a 20-ft speed grid and a direction grid (FROM, degrees clockwise
//! from north), ESRI ASCII as WindNinja writes them (`*_vel.asc`, `*_ang.asc`), listed in a CSV
//! `t_min,speed_file,direction_file` (optional column `speed_units`: `m/s` (the default),
//! `mph` or `km/h`), or in FARSITE's `.atm` file (an optional header word and `ENGLISH` or
//! `METRIC`, then rows `month day hhmm speed_file direction_file [cloud_file]`, or with
//! temperature, humidity and rain grids before them; English speeds are 20-ft mph, metric
//! speeds 10-m km/h ÷ 1.15 as FARSITE reads them). Paths are relative to the list.

use super::check_direction;
use crate::error::{Error, Result};
use crate::field::Raster;
use crate::text_input::{number, CsvTable, Problems};
use std::path::{Path, PathBuf};

/// One period's grids, speeds already in m/s.
#[derive(Debug, Clone, PartialEq)]
pub struct WindGridPeriod {
    pub start_min: f64,
    pub speed_m_per_s: Raster,
    pub from_deg: Raster,
}

/// Winds on grids, periods in strictly increasing time.
#[derive(Debug, Clone, PartialEq)]
pub struct GriddedWind {
    pub periods: Vec<WindGridPeriod>,
}

impl GriddedWind {
    /// The period in force at `t_min` (the last one started; the first before any).
    pub fn period_index(&self, t_min: f64) -> usize {
        self.periods.partition_point(|p| p.start_min <= t_min).saturating_sub(1)
    }

    /// 20-ft wind speed (m/s) and direction FROM (degrees) at (x, y) and `t_min`; `None`
    /// outside the grids or on NODATA (the caller falls back to the stream's wind).
    pub fn wind_at(&self, x_m: f64, y_m: f64, t_min: f64) -> Option<(f64, f64)> {
        let p = self.periods.get(self.period_index(t_min))?;
        Some((cell(&p.speed_m_per_s, x_m, y_m)?, cell(&p.from_deg, x_m, y_m)?))
    }

    /// Start of the period after the one in force at `t_min`, if any.
    pub fn next_change_min(&self, t_min: f64) -> Option<f64> {
        self.periods.get(self.period_index(t_min) + 1).map(|p| p.start_min)
    }

    /// The strongest speed of any period's grid (NODATA left out), m/s; 0 without data.
    pub fn strongest_m_per_s(&self) -> f64 {
        self.periods
            .iter()
            .flat_map(|p| p.speed_m_per_s.values.iter().filter(|&&v| v != p.speed_m_per_s.nodata && v.is_finite()))
            .fold(0.0, |a, &b| a.max(b))
    }
}

/// A wind component from gridded winds as a field of a frame shifted by `origin` from the
/// landscape's CRS, `fallback` where no grid covers the point: the 20-ft speed, m/s, or the
/// direction the wind blows toward, radians (`toward`).
#[derive(Debug)]
pub struct GridWindField {
    grids: std::sync::Arc<GriddedWind>,
    origin: crate::math::Point,
    fallback: std::sync::Arc<dyn crate::field::Field>,
    toward: bool,
}

impl GridWindField {
    /// `base` with its wind taken from `grids` where they cover a point (its R kept).
    pub fn inputs(
        base: crate::field::FireInputs,
        grids: &std::sync::Arc<GriddedWind>,
        origin: crate::math::Point,
    ) -> crate::field::FireInputs {
        let field = |fallback, toward| -> std::sync::Arc<dyn crate::field::Field> {
            std::sync::Arc::new(GridWindField { grids: grids.clone(), origin, fallback, toward })
        };
        crate::field::FireInputs {
            ros_m_per_min: base.ros_m_per_min,
            wind_speed_m_per_s: field(base.wind_speed_m_per_s, false),
            wind_toward_rad: field(base.wind_toward_rad, true),
        }
    }
}

impl crate::field::Field for GridWindField {
    fn value(&self, x_m: f64, y_m: f64, t_min: f64) -> f64 {
        match self.grids.wind_at(x_m + self.origin.x, y_m + self.origin.y, t_min) {
            Some((_, from_deg)) if self.toward => (from_deg + 180.0).to_radians(),
            Some((speed, _)) => speed,
            None => self.fallback.value(x_m, y_m, t_min),
        }
    }
}

/// The cell value at (x, y), `None` outside or on NODATA.
fn cell(r: &Raster, x_m: f64, y_m: f64) -> Option<f64> {
    let c = ((x_m - r.xll_m) / r.cellsize_m).floor();
    let from_south = ((y_m - r.yll_m) / r.cellsize_m).floor();
    if !(c >= 0.0 && from_south >= 0.0 && c < r.ncols as f64 && from_south < r.nrows as f64) {
        return None;
    }
    let row = r.nrows - 1 - from_south as usize;
    let v = *r.values.get(row * r.ncols + c as usize)?;
    (v != r.nodata).then_some(v)
}

/// Speed units of a gridded wind row.
fn speed_factor(unit: &str) -> Option<f64> {
    match unit.to_ascii_lowercase().as_str() {
        "" | "m/s" | "mps" => Some(1.0),
        "mph" => Some(super::farsite::MPH_TO_M_PER_S),
        "km/h" | "kph" => Some(super::farsite::KM_PER_H_TO_M_PER_S),
        _ => None,
    }
}

/// Read the list of grids (a `.csv`, or FARSITE's `.atm`; `start` is `--start`, for the
/// `.atm`'s clock times), then each grid (within the memory budget, all together). Speed and
/// direction grids of a period must share their geometry; speeds within [0, 100] m/s,
/// directions within [0, 360]° (NODATA cells excepted).
pub fn read_wind_grids(path: &Path, start: Option<&str>) -> Result<GriddedWind> {
    let start = super::parse_start(start)?;
    let text = super::read_text(path)?;
    let mut problems = Problems::new();
    let is_atm = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("atm"));
    let list = if is_atm { parse_atm(&text, start.as_ref(), &mut problems) } else { parse_list(&text, &mut problems) };
    problems.into_result(path)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut bytes = 0.0;
    let mut periods = Vec::with_capacity(list.len());
    for row in list {
        let speed_path = dir.join(&row.speed_file);
        let dir_path = dir.join(&row.direction_file);
        let mut speed = Raster::read_esri_ascii(&speed_path)?;
        let from = Raster::read_esri_ascii(&dir_path)?;
        bytes += 8.0 * (speed.values.len() + from.values.len()) as f64;
        crate::budget::check(&path.display().to_string(), "the wind grids", bytes)?;
        let same = (speed.ncols, speed.nrows, speed.xll_m, speed.yll_m, speed.cellsize_m)
            == (from.ncols, from.nrows, from.xll_m, from.yll_m, from.cellsize_m);
        let line = row.line;
        let fail = |m: String| Error::Invalid {
            path: path.display().to_string(),
            problems: vec![format!("line {line}: {m}")],
        };
        if !same {
            return Err(fail(format!(
                "{} and {} do not share their grid (ncols, nrows, corner, cell size)",
                speed_path.display(),
                dir_path.display()
            )));
        }
        let nodata = speed.nodata;
        for v in speed.values.iter_mut().filter(|v| **v != nodata) {
            *v *= row.factor;
            if let Err(m) = crate::limits::in_range(*v, 0.0, crate::limits::MAX_WIND_M_PER_S, false) {
                return Err(fail(format!("{}: a wind speed cell {m} m/s", speed_path.display())));
            }
        }
        if let Some(v) = from.values.iter().find(|v| **v != from.nodata && check_direction(**v).is_err()) {
            return Err(fail(format!(
                "{}: direction cell {} outside [0, 360]°",
                dir_path.display(),
                crate::limits::fmt(*v)
            )));
        }
        periods.push(WindGridPeriod { start_min: row.t_min, speed_m_per_s: speed, from_deg: from });
    }
    Ok(GriddedWind { periods })
}

/// One row of the grid list.
#[derive(Debug, PartialEq)]
struct ListRow {
    line: usize,
    t_min: f64,
    speed_file: PathBuf,
    direction_file: PathBuf,
    factor: f64,
}

/// A FARSITE `.atm` list (see the module doc).
fn parse_atm(text: &str, start: Option<&super::clock::ClockTime>, problems: &mut Problems) -> Vec<ListRow> {
    use super::farsite::{hhmm, int_in, minutes, Units, YearlessDates};
    let mut units = None;
    let mut lines = crate::text_input::data_lines(text).peekable();
    // header words before the first row: a title (WINDS_AND_CLOUDS) and the units
    while let Some(&(line, l)) = lines.peek() {
        let first = l.split_whitespace().next().unwrap_or("");
        if first.parse::<f64>().is_ok() {
            break;
        }
        for w in l.split_whitespace() {
            match w.to_ascii_lowercase().as_str() {
                "english" => units = Some(Units::English),
                "metric" => units = Some(Units::Metric),
                _ if units.is_some() => {
                    problems.at(line, format!("unexpected `{}` after the units", crate::text_input::clip(w)))
                }
                _ => {}
            }
        }
        lines.next();
    }
    let units = units.unwrap_or(Units::English);
    let rows: Vec<(usize, Vec<&str>)> = lines
        .take(crate::limits::MAX_WIND_GRID_PERIODS + 1)
        .map(|(n, l)| (n, l.split_whitespace().collect()))
        .collect();
    if rows.len() > crate::limits::MAX_WIND_GRID_PERIODS {
        problems.push(format!("more than {} periods", crate::limits::MAX_WIND_GRID_PERIODS));
        return Vec::new();
    }
    let first_md = rows.first().and_then(|(_, f)| Some((f.first()?.parse().ok()?, f.get(1)?.parse().ok()?)));
    let leap = rows.iter().any(|(_, f)| f.len() > 1 && f[0].parse() == Ok(2.0) && f[1].parse() == Ok(29.0));
    let mut dates = YearlessDates::new(first_md, start, leap);
    let mut first = None;
    let factor = units.wind_20ft_m_per_s(1.0);
    let mut out: Vec<ListRow> = Vec::new();
    for (line, f) in &rows {
        // month day hhmm [temp humid rain] speed direction [cloud]
        let (si, di) = match f.len() {
            5 | 6 => (3, 4),
            9 => (6, 7),
            n => {
                problems.at(
                    *line,
                    format!("expected `month day hhmm speed_file direction_file [cloud_file]` (or 9 fields), found {n} fields"),
                );
                continue;
            }
        };
        let when = int_in(f[0], "month", 1, 12).and_then(|m| {
            let d = int_in(f[1], "day", 1, 31)?;
            let (h, mi) = hhmm(f[2], "hhmm")?;
            dates.at(m, d, h, mi)
        });
        match when {
            Ok(t) => {
                let t_min = minutes(&t, start, &mut first);
                out.push(ListRow {
                    line: *line,
                    t_min,
                    speed_file: f[si].into(),
                    direction_file: f[di].into(),
                    factor,
                });
            }
            Err(m) => problems.at(*line, m),
        }
        if problems.is_full() {
            return Vec::new();
        }
    }
    check_times(&out, problems);
    out
}

/// Times strictly increasing, within a year, the first at or before t = 0.
fn check_times(rows: &[ListRow], problems: &mut Problems) {
    for w in rows.windows(2) {
        if !(w[1].t_min > w[0].t_min) {
            problems.at(
                w[1].line,
                format!(
                    "time {} min is not after line {}'s: times must increase strictly",
                    crate::limits::fmt(w[1].t_min),
                    w[0].line
                ),
            );
        }
    }
    for r in rows {
        if !(r.t_min.abs() <= crate::limits::MAX_WEATHER_SPAN_MIN) {
            problems
                .at(r.line, format!("time {} min must lie within a year of the start", crate::limits::fmt(r.t_min)));
        }
    }
    match rows.first() {
        None if problems.is_empty() => problems.push("no rows: expected one row per period"),
        Some(r) if r.t_min > 0.0 => problems.at(r.line, "the first period must start at or before t = 0"),
        _ => {}
    }
}

fn parse_list(text: &str, problems: &mut Problems) -> Vec<ListRow> {
    let Some(table) = CsvTable::parse(text, crate::limits::MAX_WIND_GRID_PERIODS, problems) else { return Vec::new() };
    let known = ["t_min", "speed_file", "direction_file", "speed_units"];
    let unknown: Vec<&String> = table.columns.iter().filter(|c| !known.contains(&c.as_str())).collect();
    if !unknown.is_empty() {
        problems.at(
            1,
            format!(
                "unknown column(s) {} (expected t_min, speed_file, direction_file and optionally speed_units)",
                unknown.iter().map(|c| format!("`{c}`")).collect::<Vec<_>>().join(", ")
            ),
        );
    }
    let cols: Vec<Option<usize>> = known[..3].iter().map(|c| table.column(c)).collect();
    for (c, name) in cols.iter().zip(known) {
        if c.is_none() {
            problems.push(format!("header: missing column `{name}`"));
        }
    }
    let (Some(tc), Some(sc), Some(dc)) = (cols[0], cols[1], cols[2]) else { return Vec::new() };
    let uc = table.column("speed_units");
    let mut rows: Vec<ListRow> = Vec::new();
    for (line, f) in &table.rows {
        let t = match number(f[tc], "t_min") {
            Ok(t) => t,
            Err(m) => {
                problems.at(*line, m);
                continue;
            }
        };
        let unit = uc.map(|c| f[c]).unwrap_or("");
        let Some(factor) = speed_factor(unit) else {
            problems.at(*line, format!("speed_units: unknown `{unit}` (expected m/s, mph or km/h)"));
            continue;
        };
        if f[sc].is_empty() || f[dc].is_empty() {
            problems.at(*line, "speed_file and direction_file must name files");
            continue;
        }
        rows.push(ListRow { line: *line, t_min: t, speed_file: f[sc].into(), direction_file: f[dc].into(), factor });
    }
    check_times(&rows, problems);
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_parse_and_refuse() {
        let mut p = Problems::new();
        let rows = parse_list(
            "t_min,speed_file,direction_file,speed_units\n0,a_vel.asc,a_ang.asc,mph\n60,b.asc,c.asc,\n",
            &mut p,
        );
        assert!(p.is_empty());
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].factor, super::super::farsite::MPH_TO_M_PER_S);
        assert_eq!(rows[1].factor, 1.0);
        for (t, want) in [
            ("t_min,speed_file\n0,a\n", "missing column `direction_file`"),
            ("t_min,speed_file,direction_file,height\n0,a,b,7\n", "unknown column(s) `height`"),
            ("t_min,speed_file,direction_file\n0,a,b\n0,a,b\n", "line 3: time 0 min is not after line 2's"),
            ("t_min,speed_file,direction_file\n0,a,b\n1e9,a,b\n", "line 3: time 1000000000 min must lie within a year"),
            ("t_min,speed_file,direction_file,speed_units\n0,a,b,knots\n", "line 2: speed_units: unknown `knots`"),
            ("t_min,speed_file,direction_file\n30,a,b\n", "line 2: the first period must start at or before"),
        ] {
            let mut p = Problems::new();
            parse_list(t, &mut p);
            let e = p.into_result(Path::new("g.csv")).unwrap_err().to_string();
            assert!(e.contains(want), "{t:?}: {e}");
        }
    }

    #[test]
    fn atm_lists_parse_as_farsite() {
        let mut p = Problems::new();
        let t = "WINDS_AND_CLOUDS\nMETRIC\n08 10 1200 a_vel.asc a_ang.asc a_cld.asc\n08 10 1300 b_vel.asc b_ang.asc b_cld.asc\n";
        let rows = parse_atm(t, None, &mut p);
        assert!(p.is_empty());
        assert_eq!(rows.iter().map(|r| r.t_min).collect::<Vec<_>>(), [0.0, 60.0]);
        assert_eq!(rows[1].speed_file, PathBuf::from("b_vel.asc"));
        // metric: 10-m km/h → 20-ft m/s
        assert!((rows[0].factor - 1.0 / 3.6 / 1.15).abs() < 1e-12);
        // no header: English, 20-ft mph; the nine-field form takes speed and direction from 7 and 8
        let rows = parse_atm("8 10 1200 t.asc h.asc r.asc s.asc d.asc c.asc\n", None, &mut p);
        assert!(p.is_empty());
        assert_eq!(
            (rows[0].speed_file.to_str(), rows[0].factor),
            (Some("s.asc"), super::super::farsite::MPH_TO_M_PER_S)
        );
        let start = super::super::clock::parse_iso8601("2015-08-10T11:00").unwrap();
        parse_atm("08 10 1200 a b c\n", Some(&start), &mut p);
        let e = p.into_result(Path::new("w.atm")).unwrap_err().to_string();
        assert!(e.contains("line 1: the first period must start at or before t = 0"), "{e}");
        let mut p = Problems::new();
        parse_atm("08 10 1200 a b c\n08 10 1100 a b c\n08 32 1100 a b c\n8 10 1200 a\n08 09 0 a b c\n", None, &mut p);
        let e = p.into_result(Path::new("w.atm")).unwrap_err().to_string();
        assert!(e.contains("line 2: time -60 min is not after line 1's"), "{e}");
        assert!(e.contains("line 3: day: expected an integer in [1, 31]"), "{e}");
        assert!(e.contains("line 4: expected `month day hhmm speed_file"), "{e}");
        assert!(e.contains("line 5: date 08-09 goes back from 08-10"), "{e}");
    }

    #[test]
    fn wind_at_picks_period_and_cell() {
        let grid = |v: [f64; 4]| Raster {
            ncols: 2,
            nrows: 2,
            xll_m: 0.0,
            yll_m: 0.0,
            cellsize_m: 10.0,
            nodata: -9999.0,
            values: v.to_vec(),
            outside_value: 0.0,
        };
        let g = GriddedWind {
            periods: vec![
                WindGridPeriod {
                    start_min: 0.0,
                    speed_m_per_s: grid([1.0, 2.0, 3.0, -9999.0]),
                    from_deg: grid([10.0, 20.0, 30.0, 40.0]),
                },
                WindGridPeriod { start_min: 60.0, speed_m_per_s: grid([5.0; 4]), from_deg: grid([270.0; 4]) },
            ],
        };
        assert_eq!(g.wind_at(5.0, 15.0, 0.0), Some((1.0, 10.0))); // north-west cell
        assert_eq!(g.wind_at(5.0, 5.0, 59.0), Some((3.0, 30.0))); // south-west
        assert_eq!(g.wind_at(15.0, 5.0, 10.0), None); // NODATA
        assert_eq!(g.wind_at(25.0, 5.0, 10.0), None); // outside
        assert_eq!(g.wind_at(15.0, 5.0, 60.0), Some((5.0, 270.0)));
        assert_eq!(g.next_change_min(0.0), Some(60.0));
        assert_eq!(g.wind_at(f64::NAN, 5.0, 0.0), None);
    }
}
