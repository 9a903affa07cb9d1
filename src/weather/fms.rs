//! Fuel moistures: FARSITE's `.fms` file (one row per fuel model: `model 1h 10h 100h herb
//! woody`, percent, whitespace-separated; model 0 stands for every model not listed), and the
//! `--fuel-moisture 1h,10h,100h,herb,woody` flag.

use super::MoistureTable;
use crate::behave::surface::FuelMoisture;
use crate::error::Result;
use crate::limits::{MAX_DEAD_MOISTURE_PCT, MAX_LIVE_MOISTURE_PCT, MIN_DEAD_MOISTURE_PCT, MIN_LIVE_MOISTURE_PCT};
use crate::text_input::{data_lines, number, Problems};
use std::collections::BTreeMap;
use std::path::Path;

/// The five moistures' names, in file order.
const NAMES: [&str; 5] = ["1-h", "10-h", "100-h", "herb", "woody"];

/// What an `.fms` file gives: the table, and whether it had a model-0 row. Without one, the
/// table's default is only a stand-in (the first row's moistures): the caller must check that
/// every fuel model of its landscape is listed ([`FmsTable::missing`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FmsTable {
    pub table: MoistureTable,
    pub default_given: bool,
}

impl FmsTable {
    /// The burnable models of `models` the file gives no moistures for (none when it has a
    /// model-0 row).
    pub fn missing(&self, models: impl IntoIterator<Item = u16>) -> Vec<u16> {
        if self.default_given {
            return Vec::new();
        }
        let mut out: Vec<u16> = models.into_iter().filter(|m| !self.table.by_model.contains_key(m)).collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// [`FmsTable::missing`] as an error naming the file (`path`), for the fuel models of a
    /// landscape (`models`; 0 and the non-burnable 91–99 need none).
    pub fn require_covers(&self, path: &Path, models: impl IntoIterator<Item = u16>) -> Result<()> {
        let missing = self.missing(models.into_iter().filter(|&c| c != 0 && !(91..=99).contains(&c)));
        if missing.is_empty() {
            return Ok(());
        }
        Err(crate::error::Error::Invalid {
            path: path.display().to_string(),
            problems: vec![format!(
                "no moistures for fuel model(s) {missing:?} of the landscape and no model-0 row for the rest"
            )],
        })
    }
}

/// Moistures within their ranges: dead [1, 100] %, live [10, 400] %.
pub fn check_moisture(m: &FuelMoisture) -> std::result::Result<(), String> {
    let values = [m.m1h_pct, m.m10h_pct, m.m100h_pct, m.herb_pct, m.woody_pct];
    let mut bad = Vec::new();
    for (i, (v, name)) in values.iter().zip(NAMES).enumerate() {
        let (lo, hi) = if i < 3 {
            (MIN_DEAD_MOISTURE_PCT, MAX_DEAD_MOISTURE_PCT)
        } else {
            (MIN_LIVE_MOISTURE_PCT, MAX_LIVE_MOISTURE_PCT)
        };
        if let Err(msg) = crate::limits::in_range(*v, lo, hi, false) {
            bad.push(format!("{name} moisture: {msg} %"));
        }
    }
    if bad.is_empty() {
        Ok(())
    } else {
        Err(bad.join("; "))
    }
}

/// `--fuel-moisture 1h,10h,100h,herb,woody` (percent).
pub fn parse_fuel_moisture(s: &str) -> std::result::Result<FuelMoisture, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 5 {
        return Err(format!(
            "expected five comma-separated percentages 1h,10h,100h,herb,woody (got `{}`)",
            crate::text_input::clip(s)
        ));
    }
    let mut v = [0.0; 5];
    for (i, p) in parts.iter().enumerate() {
        v[i] = number(p, &format!("{} moisture", NAMES[i]))?;
    }
    let m = FuelMoisture { m1h_pct: v[0], m10h_pct: v[1], m100h_pct: v[2], herb_pct: v[3], woody_pct: v[4] };
    check_moisture(&m)?;
    Ok(m)
}

/// Read an `.fms` file. Every problem names its line; a model listed twice is an error.
pub fn read_fms(path: &Path) -> Result<FmsTable> {
    let text = super::read_text(path)?;
    let mut problems = Problems::new();
    let table = parse_fms(&text, &mut problems);
    problems.into_result(path)?;
    table.ok_or_else(|| crate::text_input::invalid(path, "no moisture table could be read"))
}

pub(crate) fn parse_fms(text: &str, problems: &mut Problems) -> Option<FmsTable> {
    let mut rows: BTreeMap<u16, (usize, FuelMoisture)> = BTreeMap::new();
    let mut first: Option<FuelMoisture> = None;
    for (count, (line, l)) in data_lines(text).enumerate() {
        if count >= crate::limits::MAX_WEATHER_PERIODS {
            problems.at(line, format!("more than {} rows", crate::limits::MAX_WEATHER_PERIODS));
            break;
        }
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() != 6 {
            problems.at(line, format!("expected 6 numbers `model 1h 10h 100h herb woody`, found {} fields", f.len()));
            continue;
        }
        let model = match number(f[0], "fuel model") {
            Ok(m) if m.fract() == 0.0 && (0.0..=crate::limits::MAX_FUEL_MODEL_NUMBER).contains(&m) => m as u16,
            Ok(m) => {
                problems.at(
                    line,
                    format!(
                        "fuel model: expected an integer in [0, {}] (0: every model), got {}",
                        crate::limits::MAX_FUEL_MODEL_NUMBER,
                        crate::limits::fmt(m)
                    ),
                );
                continue;
            }
            Err(m) => {
                problems.at(line, m);
                continue;
            }
        };
        let mut v = [0.0; 5];
        let mut ok = true;
        for i in 0..5 {
            match number(f[i + 1], &format!("{} moisture", NAMES[i])) {
                Ok(x) => v[i] = x,
                Err(m) => {
                    problems.at(line, m);
                    ok = false;
                }
            }
        }
        if !ok {
            continue;
        }
        let m = FuelMoisture { m1h_pct: v[0], m10h_pct: v[1], m100h_pct: v[2], herb_pct: v[3], woody_pct: v[4] };
        if let Err(msg) = check_moisture(&m) {
            problems.at(line, format!("model {model}: {msg}"));
            continue;
        }
        if let Some((prev, _)) = rows.get(&model) {
            problems.at(line, format!("fuel model {model} is listed twice (first on line {prev})"));
            continue;
        }
        first.get_or_insert(m);
        rows.insert(model, (line, m));
        if problems.is_full() {
            break;
        }
    }
    let Some(first) = first else {
        if problems.is_empty() {
            problems.push("no rows: expected `model 1h 10h 100h herb woody` lines (model 0: every model)");
        }
        return None;
    };
    let default_given = rows.contains_key(&0);
    let default = rows.remove(&0).map(|(_, m)| m).unwrap_or(first);
    let by_model = rows.into_iter().map(|(k, (_, m))| (k, m)).collect();
    Some(FmsTable { table: MoistureTable { default, by_model }, default_given })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> std::result::Result<FmsTable, String> {
        let mut p = Problems::new();
        let t = parse_fms(text, &mut p);
        p.into_result(Path::new("m.fms")).map_err(|e| e.to_string())?;
        Ok(t.unwrap())
    }

    #[test]
    fn default_and_per_model() {
        let t = parse("0 4 6 10 40 60\n102 3 4 5 70 100\n").unwrap();
        assert!(t.default_given);
        assert_eq!(t.table.for_model(7).m1h_pct, 4.0);
        assert_eq!(t.table.for_model(102).herb_pct, 70.0);
        assert!(t.missing([1, 102]).is_empty());
        let t = parse("1 4 6 10 40 60\n2 3 4 5 70 100\n").unwrap();
        assert!(!t.default_given);
        assert_eq!(t.missing([2, 5, 5, 3]), vec![3, 5]);
    }

    #[test]
    fn broken_rows_name_the_line() {
        for (text, want) in [
            ("0 4 6 10 40\n", "line 1: expected 6 numbers"),
            ("0 4 x 10 40 60\n", "line 1: 10-h moisture: expected a number"),
            ("0 0.5 6 10 40 60\n", "line 1: model 0: 1-h moisture"),
            ("0 4 6 10 40 900\n", "woody moisture"),
            ("1.5 4 6 10 40 60\n", "line 1: fuel model: expected an integer"),
            ("300 4 6 10 40 60\n", "fuel model: expected an integer in [0, 256]"),
            ("0 4 6 10 40 60\n0 4 6 10 40 60\n", "line 2: fuel model 0 is listed twice (first on line 1)"),
            ("\n# nothing\n", "no rows"),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.contains(want), "{text:?}: {e}");
        }
    }

    #[test]
    fn flag_parses() {
        let m = parse_fuel_moisture("6, 7,8,60,90").unwrap();
        assert_eq!((m.m1h_pct, m.m10h_pct, m.m100h_pct, m.herb_pct, m.woody_pct), (6.0, 7.0, 8.0, 60.0, 90.0));
        assert!(parse_fuel_moisture("6,7,8,60").unwrap_err().contains("five"));
        assert!(parse_fuel_moisture("6,7,8,60,inf").unwrap_err().contains("finite"));
        assert!(parse_fuel_moisture("6,7,8,5,90").unwrap_err().contains("herb moisture"));
        assert!(parse_fuel_moisture("0,7,8,60,90").unwrap_err().contains("1-h moisture"));
    }
}
