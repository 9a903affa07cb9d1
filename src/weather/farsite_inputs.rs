//! FARSITE's and FlamMap's inputs file (the `.input` file `TestFARSITE` and `TestFlamMap` take:
//! `KEYWORD: value` lines, some followed by counted rows), read into the settings a fire on a
//! landscape takes, so that a FARSITE user's run can be repeated as it stands
//! (`firefront spread --landscape FILE.lcp --farsite-input RUN.input`).
//!
//! Read: the start and end times (the run's length and clock), the time step, the visible step
//! (snapshots), the distance and perimeter resolutions, fuel moistures (rows or a `.fms`), the
//! weather (`RAWS` rows or a `.wxs`, a `.wnd`, or FlamMap's constant `WIND_SPEED` and
//! `WIND_DIRECTION`; gridded winds by hour from an `.atm`), the foliar moisture, the crown fire
//! method, custom fuel models (rows or an `.fmd`), the burn periods, and the ignition and barrier
//! shapefiles. Keywords for what firefront does not model and that do not change a fire's
//! spread (spotting's settings with no spotting, outputs to write, processors, memory) are
//! listed in one notice; those that would change it and cannot be honoured (rate adjustments,
//! embedded `.wnd` rows, gridded winds to generate with WindNinja) are errors that say what to
//! give instead. A keyword neither program knows is an error naming its line. The weather's
//! temperatures and humidities (RAWS rows, a `.wxs`, or a `.wtr` as `WEATHER_FILE` beside a
//! `.wnd`) condition the dead-fuel moistures in `spread` (`crate::conditioning`).

use super::farsite::parse_wxs;
use super::fms::{parse_fms, FmsTable};
use super::{clock, Weather};
use crate::error::Result;
use crate::text_input::{clip, data_lines, number, Problems};
use std::path::{Path, PathBuf};

/// What an inputs file gives. Paths are resolved against the file's directory.
#[derive(Debug, Clone, Default)]
pub struct FarsiteInputs {
    /// Clock time of t = 0, ISO 8601, when the year is known (from the weather rows).
    pub start_clock: Option<String>,
    /// From `FARSITE_START_TIME` to one `FARSITE_TIMESTEP` past `FARSITE_END_TIME` (FARSITE
    /// steps while its clock is at or before the end time), min.
    pub minutes: Option<f64>,
    /// `FARSITE_TIMESTEP`, min (the longest step).
    pub timestep_min: Option<f64>,
    /// `FARSITE_VISIBLESTEP`, min (how often a perimeter is kept).
    pub visible_step_min: Option<f64>,
    /// `FARSITE_DISTANCE_RES`, m.
    pub distance_res_m: Option<f64>,
    /// `FARSITE_PERIMETER_RES`, m (the longest distance between vertices).
    pub perimeter_res_m: Option<f64>,
    /// `FOLIAR_MOISTURE_CONTENT`, %.
    pub foliar_moisture_pct: Option<f64>,
    /// `CROWN_FIRE_METHOD` as the library names it (`scott-reinhardt`, `finney`).
    pub crown_method: Option<&'static str>,
    /// `FUEL_MOISTURES_DATA` rows.
    pub moisture: Option<FmsTable>,
    /// `FUEL_MOISTURE_FILE`.
    pub moisture_file: Option<PathBuf>,
    /// `RAWS` rows.
    pub weather: Option<Weather>,
    /// `RAWS_FILE` (`.wxs`) or `WIND_FILE` (`.wnd`).
    pub weather_file: Option<PathBuf>,
    /// `WEATHER_FILE` (`.wtr`): daily temperatures, humidities and rain, for dead-fuel moisture
    /// conditioning beside a `.wnd`.
    pub daily_weather_file: Option<PathBuf>,
    /// `WIND_SPEED` (20-ft, mph as FlamMap takes it) as m/s and `WIND_DIRECTION` (from, °).
    pub wind: Option<(f64, f64)>,
    /// `FARSITE_IGNITION_FILE`.
    pub ignition_file: Option<PathBuf>,
    /// `FARSITE_BARRIER_FILE`.
    pub barrier_file: Option<PathBuf>,
    /// `CUSTOM_FUELS_DATA` rows or `CUSTOM_FUELS_FILE` (FARSITE's `.fmd`), as custom fuel
    /// models.
    pub custom_fuels: Vec<crate::behave::fuel_models::FuelModel>,
    /// `FARSITE_ATM_FILE`: FARSITE's list of wind grids by hour (as `--wind-grids`).
    pub atm_file: Option<PathBuf>,
    /// `FARSITE_BURN_PERIODS`: the windows `[start, end)` in which the fire spreads, min since
    /// the start.
    pub burn_periods_min: Option<Vec<(f64, f64)>>,
    /// FlamMap's `CONDITIONING_PERIOD_END` (month, day, hour, minute): the time fuel moisture
    /// conditioning runs to (the year is the weather's).
    pub conditioning_end: Option<(u32, u32, u32, u32)>,
    /// FlamMap's `CONDITIONING_PERIOD_START`: where it starts (`behave --landscape` only;
    /// FARSITE, and `spread`, condition from the first record).
    pub conditioning_start: Option<(u32, u32, u32, u32)>,
    /// What was read but not used, for the user.
    pub notices: Vec<String>,
}

/// Keywords of FARSITE's and FlamMap's inputs files that change nothing in firefront's spread.
const IGNORED: &[&str] = &[
    "FARSITE_SECONDARY_VISIBLESTEP",
    "FARSITE_SPOT_GRID_RESOLUTION",
    "FARSITE_SPOT_IGNITION_DELAY",
    "FARSITE_MINIMUM_SPOT_DISTANCE",
    "FARSITE_MIN_IGNITION_VERTEX_DISTANCE",
    "FARSITE_FILL_BARRIERS",
    "SPOTTING_SEED",
    "NUMBER_PROCESSORS",
    "WEATHER_DATA_UNITS",
    "WIND_DATA_UNITS",
    "SPREAD_DIRECTION_FROM_NORTH",
    "SPREAD_DIRECTION_FROM_MAX",
    "USE_MEMORY_LCP",
    "USE_MEMORY_OUTPUTS",
    "TEMP_STORAGE_PATH",
    "FLAMELENGTH",
    "SPREADRATE",
    "INTENSITY",
    "HEATAREA",
    "CROWNSTATE",
    "SOLARRADIATION",
    "MIDFLAME",
    "HORIZRATE",
    "MAXSPREADDIR",
    "ELLIPSEDIM_A",
    "ELLIPSEDIM_B",
    "ELLIPSEDIM_C",
    "MAXSPOT",
    "MAXSPOT_DIR",
    "MAXSPOT_DX",
    "WINDDIRGRID",
    "WINDSPEEDGRID",
    "ANALYSIS_AREA_EAST",
    "ANALYSIS_AREA_WEST",
    "ANALYSIS_AREA_NORTH",
    "ANALYSIS_AREA_SOUTH",
    "GRIDDED_WINDS_RESOLUTION",
    "GRIDDED_WINDS_HEIGHT",
    "GRIDDED_WINDS_VEG",
    "GRIDDED_WINDS_DIURNAL",
    "GRIDDED_WINDS_DIURNAL_DATE",
    "GRIDDED_WINDS_DIURNAL_TIME",
    "GRIDDED_WINDS_DIURNAL_AIRTEMP",
    "GRIDDED_WINDS_DIURNAL_CLOUDCOVER",
    "GRIDDED_WINDS_DIURNAL_LONGITUDE",
    "GRIDDED_WINDS_LONGITUDE",
    "GRIDDED_WINDS_TIMEZONE",
    "GRIDDED_WINDS_DIRECTION_BIN",
    "GRIDDED_WINDS_SPEED_BIN",
    "MTT_RESOLUTION",
    "MTT_SIM_TIME",
    "MTT_TRAVEL_PATH_INTERVAL",
    "MTT_IGNITION_FILE",
    "MTT_BARRIER_FILE",
    "MTT_FILL_BARRIERS",
    "MTT_SPOT_PROBABILITY",
    "TREAT_RESOLUTION",
    "TREAT_IDEAL_LANDSCAPE",
    "TREAT_IGNITION",
    "TREAT_ITERATIONS",
    "TREAT_DIMENSION",
    "TREAT_FRACTION",
    "TREAT_OPPORTUNITES_ONLY",
];

/// Keywords that would change the fire and that firefront cannot honour: what to do instead.
fn refused(key: &str) -> Option<&'static str> {
    Some(match key {
        "ROS_ADJUST_FILE" => "rate-of-spread adjustment factors are not supported",
        "WIND_DATA" => "embedded .wnd rows are not read: give the winds as RAWS rows, or WIND_FILE / RAWS_FILE",
        "GRIDDED_WINDS_GENERATE" => "winds are not generated on grids here: give WindNinja's grids with --wind-grids",
        "GRIDDED_WIND_SPEED_FILE" | "GRIDDED_WINDS_DIRECTION_FILE" => "give gridded winds with --wind-grids",
        _ => return None,
    })
}

/// Read an inputs file.
pub fn read_farsite_inputs(path: &Path) -> Result<FarsiteInputs> {
    let text = super::read_text(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut problems = Problems::new();
    let out = parse(&text, dir, &mut problems);
    problems.into_result(path)?;
    Ok(out)
}

// Long by design: one arm per keyword, each with its own message.
fn parse(text: &str, dir: &Path, problems: &mut Problems) -> FarsiteInputs {
    let lines: Vec<(usize, &str)> = data_lines(text).collect();
    // every line as written, by number − 1 (the counted rows are read from it)
    let all: Vec<&str> = text.lines().collect();
    let mut out = FarsiteInputs::default();
    let mut start: Option<(usize, u32, u32, u32, u32)> = None;
    let mut end: Option<(usize, u32, u32, u32, u32)> = None;
    let mut ignored: Vec<String> = Vec::new();
    // the sections handed to the .fms and .wxs readers: the file's own lines, the others blank,
    // so their messages carry this file's line numbers
    let mut fms_lines: Vec<usize> = Vec::new();
    let mut raws_lines: Vec<usize> = Vec::new();
    let mut wind_speed: Option<f64> = None;
    let mut wind_dir: Option<f64> = None;
    let mut burn_lines: Vec<usize> = Vec::new();
    let mut fuel_lines: Vec<usize> = Vec::new();
    let mut fuel_units_metric: Option<bool> = None;
    let mut fuel_file: Option<(usize, PathBuf)> = None;
    let mut k = 0;
    let file = |v: &str| beside(dir, v.trim_matches('"'));
    while k < lines.len() {
        let (line, l) = lines[k];
        k += 1;
        let upper = l.to_ascii_uppercase();
        // (FlamMap's command-line header is `FlamMap-Inputs-File-Version-1`)
        if upper.starts_with("FARSITE INPUTS FILE")
            || upper.starts_with("FLAMMAP INPUTS FILE")
            || upper.starts_with("FLAMMAP-INPUTS-FILE")
        {
            continue;
        }
        let Some((key, value)) = l.split_once(':') else {
            problems.at(line, format!("`{}` is not a `KEYWORD: value` line", clip(l)));
            continue;
        };
        let (key, value) = (key.trim().to_ascii_uppercase(), value.trim());
        // counted rows that follow a keyword (taken whatever the keyword, so a refused
        // section's rows are not read as keywords)
        let mut rows = |name: &str, problems: &mut Problems| -> Vec<usize> {
            let n = match super::farsite::int_in(value, name, 0, crate::limits::MAX_WEATHER_PERIODS as u32) {
                Ok(n) => n as usize,
                Err(m) => {
                    problems.at(line, m);
                    return Vec::new();
                }
            };
            let mut taken = Vec::new();
            while taken.len() < n && k < lines.len() {
                let (rl, r) = lines[k];
                if r.split_whitespace().next().is_some_and(|h| h.eq_ignore_ascii_case("year")) {
                    k += 1; // a column-title line of RAWS rows
                    continue;
                }
                if r.contains(':') {
                    break;
                }
                taken.push(rl);
                k += 1;
            }
            if taken.len() < n {
                problems.at(line, format!("{name}: {n} rows declared, {} found", taken.len()));
            }
            taken
        };
        let num = |name: &str, lo: f64, hi: f64, problems: &mut Problems| -> Option<f64> {
            match number(value, name) {
                Ok(v) if v >= lo && v <= hi => Some(v),
                Ok(v) => {
                    problems.at(line, format!("{name}: {v} is outside [{lo}, {hi}]"));
                    None
                }
                Err(m) => {
                    problems.at(line, m);
                    None
                }
            }
        };
        match key.as_str() {
            "FARSITE_START_TIME" | "FARSITE_END_TIME" => match month_day_hhmm(value) {
                Ok((mo, d, h, mi)) => {
                    let t = Some((line, mo, d, h, mi));
                    if key == "FARSITE_START_TIME" {
                        start = t;
                    } else {
                        end = t;
                    }
                }
                Err(m) => problems.at(line, format!("{key}: {m}")),
            },
            "FARSITE_TIMESTEP" => out.timestep_min = num("FARSITE_TIMESTEP (min)", 0.01, 1440.0, problems),
            "FARSITE_VISIBLESTEP" => out.visible_step_min = num("FARSITE_VISIBLESTEP (min)", 0.01, 1e6, problems),
            "FARSITE_DISTANCE_RES" => out.distance_res_m = num("FARSITE_DISTANCE_RES (m)", 0.01, 1e5, problems),
            "FARSITE_PERIMETER_RES" => out.perimeter_res_m = num("FARSITE_PERIMETER_RES (m)", 0.01, 1e6, problems),
            "FOLIAR_MOISTURE_CONTENT" => {
                out.foliar_moisture_pct = num("FOLIAR_MOISTURE_CONTENT (%)", 30.0, 300.0, problems)
            }
            "CROWN_FIRE_METHOD" => match value.to_ascii_lowercase().as_str() {
                "scottreinhardt" => out.crown_method = Some("scott-reinhardt"),
                "finney" => out.crown_method = Some("finney"),
                _ => problems
                    .at(line, format!("CROWN_FIRE_METHOD: `{}` (expected ScottReinhardt or Finney)", clip(value))),
            },
            "FUEL_MOISTURES_DATA" => fms_lines.extend(rows("FUEL_MOISTURES_DATA", problems)),
            "FUEL_MOISTURE_FILE" => out.moisture_file = Some(file(value)),
            "RAWS_ELEVATION" | "RAWS_UNITS" => raws_lines.push(line),
            "RAWS" => {
                raws_lines.push(line);
                raws_lines.extend(rows("RAWS", problems));
            }
            "WEATHER_FILE" => out.daily_weather_file = Some(file(value)),
            "RAWS_FILE" | "WIND_FILE" => {
                if out.weather_file.is_some() {
                    problems.at(line, "a second weather file (give RAWS_FILE or WIND_FILE, one of them)");
                }
                out.weather_file = Some(file(value));
            }
            "WIND_SPEED" => {
                // the project's bound on a 20-ft wind, in the file's mph
                let most = crate::limits::MAX_WIND_M_PER_S / crate::behave::units::mi_per_h_to_m_per_s(1.0);
                wind_speed = num("WIND_SPEED (20-ft, mph)", 0.0, most.floor(), problems)
            }
            "WIND_DIRECTION" => match number(value, "WIND_DIRECTION") {
                Ok(v) if v < 0.0 => problems
                    .at(line, "WIND_DIRECTION: uphill and downhill winds (−1, −2) are not supported: give an azimuth"),
                Ok(v) if v <= 360.0 => wind_dir = Some(v),
                Ok(v) => problems.at(line, format!("WIND_DIRECTION: {v} is outside [0, 360]")),
                Err(m) => problems.at(line, m),
            },
            "FARSITE_BURN_PERIODS" => burn_lines.extend(rows("FARSITE_BURN_PERIODS", problems)),
            "CUSTOM_FUELS_DATA" => fuel_lines.extend(rows("CUSTOM_FUELS_DATA", problems)),
            "CUSTOM_FUELS_FILE" => fuel_file = Some((line, file(value))),
            "CUSTOM_FUELS_UNITS" => match value.to_ascii_lowercase().as_str() {
                "english" => fuel_units_metric = Some(false),
                "metric" => fuel_units_metric = Some(true),
                _ => problems.at(line, format!("CUSTOM_FUELS_UNITS: `{}` (expected English or Metric)", clip(value))),
            },
            "FARSITE_ATM_FILE" => out.atm_file = Some(file(value)),
            "FARSITE_IGNITION_FILE" => out.ignition_file = Some(file(value)),
            "FARSITE_BARRIER_FILE" => out.barrier_file = Some(file(value)),
            "FARSITE_ACCELERATION_ON" => {
                if number(value, &key).is_ok_and(|v| v != 0.0) {
                    out.notices.push(format!(
                        "line {line}: FARSITE_ACCELERATION_ON: point-ignition acceleration is out of scope (rates are steady state from the first minute)"
                    ));
                }
            }
            "FARSITE_SPOT_PROBABILITY" => {
                if number(value, &key).is_ok_and(|v| v > 0.0) {
                    out.notices.push(format!(
                        "line {line}: FARSITE_SPOT_PROBABILITY: spotting is out of scope (no spot fires)"
                    ));
                }
            }
            "CONDITIONING_PERIOD_START" => match month_day_hhmm(value) {
                Ok(t) => out.conditioning_start = Some(t),
                Err(m) => problems.at(line, format!("{key}: {m}")),
            },
            "CONDITIONING_PERIOD_END" => match month_day_hhmm(value) {
                Ok(t) => out.conditioning_end = Some(t),
                Err(m) => problems.at(line, format!("{key}: {m}")),
            },
            "WEATHER_DATA" | "CONDITIONING_DATA" => {
                let _ = rows(&key, problems);
                ignored.push(key.clone());
            }
            _ => {
                if let Some(why) = refused(&key) {
                    if key == "WIND_DATA" {
                        let _ = rows(&key, problems);
                    }
                    problems.at(line, format!("{key}: {why}"));
                } else if IGNORED.contains(&key.as_str()) {
                    ignored.push(key.clone());
                } else {
                    problems.at(line, format!("unknown keyword `{}` (not one of FARSITE's or FlamMap's)", clip(&key)));
                }
            }
        }
    }
    if !ignored.is_empty() {
        out.notices.push(format!("ignored (no effect on the spread here): {}", ignored.join(", ")));
    }
    if ignored.iter().any(|k| k == "WEATHER_DATA") {
        out.notices.push(
            "WEATHER_DATA rows are not read: give the daily weather as WEATHER_FILE (.wtr) for dead-fuel moisture \
             conditioning, or RAWS rows; without, the moistures are used as given (docs/weather.md)"
                .into(),
        );
    }
    // linear in the file: a table of the kept lines, not a search per line
    let masked = |keep: &[usize]| -> String {
        let mut kept = vec![false; all.len()];
        for &l in keep {
            if let Some(k) = kept.get_mut(l - 1) {
                *k = true;
            }
        }
        let mut s = String::with_capacity(text.len());
        for (line, keep) in all.iter().zip(kept) {
            if keep {
                s.push_str(line);
            }
            s.push('\n');
        }
        s
    };
    if !fuel_lines.is_empty() {
        let rows: Vec<(usize, &str)> = fuel_lines.iter().filter_map(|&l| all.get(l - 1).map(|r| (l, *r))).collect();
        out.custom_fuels = custom_fuels(&rows, fuel_units_metric.unwrap_or(false), problems);
    }
    if let Some((line, path)) = fuel_file {
        if !fuel_lines.is_empty() {
            problems.at(line, "custom fuels given twice (CUSTOM_FUELS_DATA and CUSTOM_FUELS_FILE): give one");
        }
        match super::read_text(&path) {
            Ok(t) => {
                // an .fmd: an optional English / Metric line, then the rows
                let mut metric = fuel_units_metric.unwrap_or(false);
                let mut rows = Vec::new();
                for (l, r) in data_lines(&t) {
                    match r.to_ascii_lowercase().as_str() {
                        "english" => metric = false,
                        "metric" => metric = true,
                        _ => rows.push((l, r)),
                    }
                }
                let mut inner = Problems::new();
                out.custom_fuels = custom_fuels(&rows, metric, &mut inner);
                if let Err(crate::error::Error::Invalid { problems: list, .. }) = inner.into_result(&path) {
                    for m in list {
                        problems.at(line, format!("CUSTOM_FUELS_FILE {}: {m}", path.display()));
                    }
                }
            }
            Err(e) => problems.at(line, format!("CUSTOM_FUELS_FILE: {e}")),
        }
    }
    if !fms_lines.is_empty() {
        out.moisture = parse_fms(&masked(&fms_lines), problems);
    }
    // the year is in the weather rows; FARSITE's start and end give month, day and time only
    let raws_text = (!raws_lines.is_empty()).then(|| masked(&raws_lines));
    let year = if let Some(t) = &raws_text {
        first_row_year(t)
    } else {
        out.weather_file.as_deref().and_then(|p| super::read_text(p).ok()).and_then(|t| first_row_year(&t))
    };
    // a .wnd has no year either: its rows are placed from the start, so the start takes one
    // (a leap year when the stream has a 29 February), and the outputs' clock times show it
    let year = year.or_else(|| {
        let wnd = out
            .weather_file
            .as_deref()
            .filter(|p| p.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("wnd")))?;
        let text = super::read_text(wnd).ok()?;
        let leap = data_lines(&text).any(|(_, l)| {
            let f: Vec<&str> = l.split_whitespace().collect();
            f.len() == 6 && f[0].parse() == Ok(2.0) && f[1].parse() == Ok(29.0)
        });
        let y = if leap { 2000 } else { 2001 };
        out.notices.push(format!("{} has no year: the clock times are in {y}", wnd.display()));
        Some(y)
    });
    let clock_of = |t: (usize, u32, u32, u32, u32), y: i64| clock::ClockTime::from_civil(y, t.1, t.2, t.3, t.4);
    if let (Some(s), Some(e)) = (start, end) {
        // without a year, the minutes between them on a common (non-leap) year
        let y = year.unwrap_or(2001);
        let m = clock_of(e, y).minutes_since(&clock_of(s, y));
        if m > 0.0 {
            // FARSITE steps while its clock is at or before the end time, so its fire runs one
            // time step past it (its last perimeter is there): so does this run
            out.minutes = Some(m + out.timestep_min.unwrap_or(0.0));
        } else {
            problems.at(e.0, "FARSITE_END_TIME is not after FARSITE_START_TIME");
        }
    } else if start.is_some() != end.is_some() {
        problems.push("give both FARSITE_START_TIME and FARSITE_END_TIME");
    }
    if let (Some(s), Some(y)) = (start, year) {
        out.start_clock = Some(clock::format_iso8601(&clock_of(s, y)));
    }
    if !burn_lines.is_empty() {
        match start {
            None => problems.push("FARSITE_BURN_PERIODS needs FARSITE_START_TIME (the windows are dates and times)"),
            Some(s) => {
                let y = year.unwrap_or(2001);
                let t0 = clock_of(s, y);
                let mut windows = Vec::new();
                for &line in &burn_lines {
                    let f: Vec<&str> = all.get(line - 1).map_or(Vec::new(), |l| l.split_whitespace().collect());
                    let window = || -> std::result::Result<(f64, f64), String> {
                        if f.len() != 4 {
                            return Err(format!(
                                "expected `MM DD HHMM HHMM` (a day's start and end), found {} fields",
                                f.len()
                            ));
                        }
                        let (mo, d, h0, m0) = month_day_hhmm(&f[..3].join(" "))?;
                        let (h1, m1) = super::farsite::hhmm(f[3], "end HHMM")?;
                        let a = clock_of((line, mo, d, h0, m0), y).minutes_since(&t0);
                        let b = clock_of((line, mo, d, h1, m1), y).minutes_since(&t0);
                        if b <= a {
                            return Err("the end is not after the start".into());
                        }
                        Ok((a, b))
                    };
                    match window() {
                        Ok(w) => windows.push(w),
                        Err(m) => problems.at(line, format!("FARSITE_BURN_PERIODS: {m}")),
                    }
                }
                out.burn_periods_min = Some(windows);
            }
        }
    }
    if let Some(t) = &raws_text {
        let start = out.start_clock.as_deref().and_then(|s| clock::parse_iso8601(s).ok());
        out.weather = Some(parse_wxs(t, start.as_ref(), problems));
    }
    match (wind_speed, wind_dir) {
        (Some(s), Some(d)) => out.wind = Some((crate::behave::units::mi_per_h_to_m_per_s(s), d)),
        (None, None) => {}
        _ => problems.push("give both WIND_SPEED and WIND_DIRECTION"),
    }
    // (with FlamMap's CONDITIONING_PERIOD_END a stream conditions the moistures and WIND_SPEED
    // is the fire's wind: both are wanted)
    let wind_apart = out.conditioning_end.is_some();
    let weather_ways = [out.weather.is_some(), out.weather_file.is_some(), out.wind.is_some() && !wind_apart];
    if weather_ways.iter().filter(|&&b| b).count() > 1 {
        problems.push("the weather is given more than one way (RAWS rows, RAWS_FILE/WIND_FILE, WIND_SPEED): give one");
    }
    if out.moisture.is_some() && out.moisture_file.is_some() {
        problems.push("the fuel moistures are given twice (FUEL_MOISTURES_DATA and FUEL_MOISTURE_FILE): give one");
    }
    out
}

/// One run of a `TestFARSITE` command file: `LCP INPUTS IGNITION BARRIER OUTBASE OUTTYPE`
/// (`0` for no barrier), paths resolved against the file's directory.
#[derive(Debug, Clone, PartialEq)]
pub struct FarsiteCommand {
    pub landscape: PathBuf,
    pub inputs: PathBuf,
    pub ignition: PathBuf,
    pub barrier: Option<PathBuf>,
}

/// Read a `TestFARSITE` command file of one run (FARSITE takes one run a line; firefront runs
/// one, so a file of several is refused).
pub fn read_farsite_command(path: &Path) -> Result<FarsiteCommand> {
    let text = super::read_text(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let runs: Vec<(usize, &str)> = data_lines(&text).collect();
    let bad = |m: String| crate::text_input::invalid(path, m);
    let (line, l) = match runs.as_slice() {
        [one] => *one,
        [] => return Err(bad("no run in the file (expected `LCP INPUTS IGNITION BARRIER OUTBASE OUTTYPE`)".into())),
        more => {
            return Err(bad(format!(
                "{} runs (lines); firefront runs one: give a file of one line, or --farsite-input with --landscape",
                more.len()
            )))
        }
    };
    let f: Vec<&str> = l.split_whitespace().collect();
    if f.len() != 6 {
        return Err(bad(format!(
            "line {line}: expected 6 fields `LCP INPUTS IGNITION BARRIER OUTBASE OUTTYPE`, found {}",
            f.len()
        )));
    }
    let resolve = |v: &str| beside(dir, v);
    Ok(FarsiteCommand {
        landscape: resolve(f[0]),
        inputs: resolve(f[1]),
        ignition: resolve(f[2]),
        barrier: (f[3] != "0").then(|| resolve(f[3])),
    })
}

/// FARSITE's custom fuel model rows (`CUSTOM_FUELS_DATA`, `.fmd`): `number code h1 h10 h100
/// herb woody dynamic|static sav1 sav_herb sav_woody depth mx_dead heat_dead heat_live
/// [description]`; English: loads in tons/acre, SAVs 1/ft, depth ft, heats Btu/lb; Metric:
/// t/ha, 1/cm, cm, kJ/kg (FARSITE's own conversions, to English, then to lb/ft²).
fn custom_fuels(
    rows: &[(usize, &str)],
    metric: bool,
    problems: &mut Problems,
) -> Vec<crate::behave::fuel_models::FuelModel> {
    use crate::behave::fuel_models::{lookup, FuelModel};
    const LB_PER_FT2_PER_TON_PER_ACRE: f64 = 2000.0 / 43_560.0;
    let mut out: Vec<FuelModel> = Vec::new();
    for &(line, r) in rows {
        let f: Vec<&str> = r.split_whitespace().collect();
        let model = || -> std::result::Result<FuelModel, String> {
            if f.len() < 15 {
                return Err(format!(
                    "expected 15 fields `number code h1 h10 h100 herb woody dynamic|static sav1 sav_herb sav_woody depth mx_dead heat_dead heat_live`, found {}",
                    f.len()
                ));
            }
            let v = |k: usize, name: &str| number(f[k], name);
            let number_ = super::farsite::int_in(f[0], "fuel model number", 14, 256)? as u16;
            let dynamic = match f[7].to_ascii_lowercase().as_str() {
                "dynamic" => true,
                "static" => false,
                other => return Err(format!("`{}`: expected dynamic or static", clip(other))),
            };
            let (load, sav, depth, heat) = if metric {
                (1.0 / 2.2417, 30.480_060_96, 1.0 / 30.480_060_96, 1.0 / 2.324_375)
            } else {
                (1.0, 1.0, 1.0, 1.0)
            };
            let m = FuelModel {
                number: number_,
                code: f[1].to_string(),
                load_1h_lb_per_ft2: v(2, "1-h load")? * load * LB_PER_FT2_PER_TON_PER_ACRE,
                load_10h_lb_per_ft2: v(3, "10-h load")? * load * LB_PER_FT2_PER_TON_PER_ACRE,
                load_100h_lb_per_ft2: v(4, "100-h load")? * load * LB_PER_FT2_PER_TON_PER_ACRE,
                load_herb_lb_per_ft2: v(5, "herb load")? * load * LB_PER_FT2_PER_TON_PER_ACRE,
                load_woody_lb_per_ft2: v(6, "woody load")? * load * LB_PER_FT2_PER_TON_PER_ACRE,
                sav_1h_per_ft: v(8, "1-h SAV")? * sav,
                sav_herb_per_ft: v(9, "herb SAV")? * sav,
                sav_woody_per_ft: v(10, "woody SAV")? * sav,
                depth_ft: v(11, "depth")? * depth,
                mx_dead_pct: v(12, "dead moisture of extinction (%)")?,
                heat_dead_btu_per_lb: v(13, "dead heat content")? * heat,
                heat_live_btu_per_lb: v(14, "live heat content")? * heat,
                dynamic,
            };
            let p = m.check();
            if !p.is_empty() {
                return Err(p.join("; "));
            }
            if lookup(&m.number.to_string()).is_some() {
                return Err(format!("{} is a standard fuel model's number: custom models take others", m.number));
            }
            if out.iter().any(|o| o.number == m.number) {
                return Err(format!("fuel model {} defined twice", m.number));
            }
            Ok(m)
        };
        match model() {
            Ok(m) => out.push(m),
            Err(e) => problems.at(line, format!("custom fuel model: {e}")),
        }
    }
    out
}

/// A path a FARSITE file names: as written when absolute, else relative to the file's directory.
fn beside(dir: &Path, v: &str) -> PathBuf {
    let p = PathBuf::from(v);
    if p.is_absolute() {
        p
    } else {
        dir.join(p)
    }
}

/// `MM DD HHMM`.
fn month_day_hhmm(v: &str) -> std::result::Result<(u32, u32, u32, u32), String> {
    let f: Vec<&str> = v.split_whitespace().collect();
    if f.len() != 3 {
        return Err(format!("expected `MM DD HHMM`, got `{}`", clip(v)));
    }
    let month = super::farsite::int_in(f[0], "month", 1, 12)?;
    let day = super::farsite::int_in(f[1], "day", 1, 31)?;
    let (h, m) = super::farsite::hhmm(f[2], "HHMM")?;
    Ok((month, day, h, m))
}

/// The year of the first weather row (ten fields, the first a year) of a `.wxs` text.
fn first_row_year(text: &str) -> Option<i64> {
    data_lines(text).find_map(|(_, l)| {
        let f: Vec<&str> = l.split_whitespace().collect();
        (f.len() == 10).then(|| f[0].parse::<i64>().ok()).flatten().filter(|y| (1..=9999).contains(y))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What farsite-compare.py writes for its changing-wind case (FARSITE ran it as it is).
    const WEATHER_CASE: &str = "FARSITE INPUTS FILE VERSION 1.0
FARSITE_START_TIME: 06 01 0800
FARSITE_END_TIME: 06 01 1200
FARSITE_TIMESTEP: 60
FARSITE_DISTANCE_RES: 30.0
FARSITE_PERIMETER_RES: 60.0
FARSITE_MIN_IGNITION_VERTEX_DISTANCE: 0.5
FARSITE_SPOT_PROBABILITY: 0.0
FARSITE_ACCELERATION_ON: 0
SPOTTING_SEED: 1

FUEL_MOISTURES_DATA: 1
0 6 7 8 60 90

RAWS_ELEVATION: 0
RAWS_UNITS: English
RAWS: 3
2020 6 1 0800 80 13 0.00 10 270 100
2020 6 1 0900 80 13 0.00 14 250 100
2020 6 1 1000 80 13 0.00 18 225 100

FOLIAR_MOISTURE_CONTENT: 100
CROWN_FIRE_METHOD: ScottReinhardt
NUMBER_PROCESSORS: 1
";

    fn parsed(text: &str) -> std::result::Result<FarsiteInputs, Vec<String>> {
        let mut p = Problems::new();
        let out = parse(text, Path::new("/runs"), &mut p);
        match p.into_result(Path::new("run.input")) {
            Ok(()) => Ok(out),
            Err(crate::error::Error::Invalid { problems, .. }) => Err(problems),
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn reads_the_comparisons_inputs_file() {
        let f = parsed(WEATHER_CASE).unwrap();
        assert_eq!(f.minutes, Some(300.0), "to one 60-min step past the end, as FARSITE runs");
        assert_eq!(f.start_clock.as_deref(), Some("2020-06-01T08:00"));
        assert_eq!((f.timestep_min, f.distance_res_m, f.perimeter_res_m), (Some(60.0), Some(30.0), Some(60.0)));
        assert_eq!((f.foliar_moisture_pct, f.crown_method), (Some(100.0), Some("scott-reinhardt")));
        let m = f.moisture.unwrap();
        assert!(m.default_given);
        assert_eq!(m.table.for_model(102).m10h_pct, 7.0);
        let w = f.weather.unwrap();
        let starts: Vec<f64> = w.periods.iter().map(|p| p.start_min).collect();
        assert_eq!(starts, vec![0.0, 60.0, 120.0]);
        assert!((w.periods[1].wind_20ft_m_per_s - 14.0 * 0.44704).abs() < 1e-9);
        assert_eq!(w.periods[2].wind_from_deg, 225.0);
        assert!(f.notices.iter().any(|n| n.contains("SPOTTING_SEED") && n.contains("NUMBER_PROCESSORS")));
        // RAWS rows are conditioned from: no notice that they are not
        assert!(!f.notices.iter().any(|n| n.contains("conditions the dead-fuel moistures")), "{:?}", f.notices);
        assert!(w.station.as_ref().is_some_and(|s| s.rows.len() == 3), "{:?}", w.station);
        // no spotting asked, no acceleration asked: no notice of them
        assert!(!f.notices.iter().any(|n| n.contains("spotting is out of scope") || n.contains("acceleration")));
    }

    #[test]
    fn flammaps_constant_wind_and_files_beside_the_inputs() {
        let f = parsed(
            "WIND_SPEED: 10\nWIND_DIRECTION: 225\nFUEL_MOISTURE_FILE: moist.fms\nFARSITE_IGNITION_FILE: /abs/ign.shp\n\
             FARSITE_BARRIER_FILE: \"roads.shp\"\nFARSITE_SPOT_PROBABILITY: 0.1\nFARSITE_ACCELERATION_ON: 1\n",
        )
        .unwrap();
        let (s, d) = f.wind.unwrap();
        assert!((s - 4.4704).abs() < 1e-9 && d == 225.0);
        assert_eq!(f.moisture_file, Some(PathBuf::from("/runs/moist.fms")));
        assert_eq!(f.ignition_file, Some(PathBuf::from("/abs/ign.shp")));
        assert_eq!(f.barrier_file, Some(PathBuf::from("/runs/roads.shp")));
        assert!(f.notices.iter().any(|n| n.contains("spotting is out of scope")));
        assert!(f.notices.iter().any(|n| n.contains("acceleration is out of scope")));
        assert!(!f.notices.iter().any(|n| n.contains("conditions the dead-fuel moistures")), "one wind, no stream");
        assert_eq!(f.start_clock, None);
    }

    #[test]
    fn reads_a_command_file_of_one_run() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("cmd.txt");
        std::fs::write(&p, "a.lcp run.input /abs/ign.shp 0 out/run 1\n").unwrap();
        let c = read_farsite_command(&p).unwrap();
        assert_eq!(c.landscape, dir.path().join("a.lcp"));
        assert_eq!(c.inputs, dir.path().join("run.input"));
        assert_eq!(c.ignition, PathBuf::from("/abs/ign.shp"));
        assert_eq!(c.barrier, None);
        std::fs::write(&p, "a.lcp run.input ign.shp bar.shp out 0\nb.lcp run.input ign.shp 0 out 0\n").unwrap();
        let e = read_farsite_command(&p).unwrap_err().to_string();
        assert!(e.contains("2 runs"), "{e}");
        std::fs::write(&p, "a.lcp run.input\n").unwrap();
        let e = read_farsite_command(&p).unwrap_err().to_string();
        assert!(e.contains("line 1: expected 6 fields"), "{e}");
    }

    /// Panther's custom fuels (FARSITE's example `cust.input`), English, and one in Metric.
    #[test]
    fn custom_fuels_become_fuel_models() {
        let f = parsed(
            "CUSTOM_FUELS_DATA: 2\n\
             28 FM1  0.740  0.000  0.000  0.000  0.000 static 3500 1800 1500  1.000 11 8000 8000   Short Grass\n\
             29 FM5  1.000  0.500  0.000  0.000  2.000 static 2000 1800 1500  2.000 20 8000 8000   Short Brush\n",
        )
        .unwrap();
        assert_eq!(f.custom_fuels.len(), 2);
        let m = &f.custom_fuels[0];
        assert_eq!((m.number, m.code.as_str(), m.dynamic), (28, "FM1", false));
        // Anderson's FM1 as a custom model: its built-in loads and bed
        let Some(crate::behave::fuel_models::Fuel::Burnable(fm1)) = crate::behave::fuel_models::lookup("1") else {
            panic!("FM1 is built in")
        };
        assert!(
            (m.load_1h_lb_per_ft2 - fm1.load_1h_lb_per_ft2).abs() < 1e-4,
            "{} {}",
            m.load_1h_lb_per_ft2,
            fm1.load_1h_lb_per_ft2
        );
        assert_eq!((m.sav_1h_per_ft, m.depth_ft), (fm1.sav_1h_per_ft, fm1.depth_ft));
        assert_eq!(m.mx_dead_pct, 11.0, "as the file writes it (Anderson's is 12)");
        let g = parsed(
            "CUSTOM_FUELS_UNITS: Metric\nCUSTOM_FUELS_DATA: 1\n40 X 2.2417 0 0 0 0 dynamic 114.83 59.05 49.21 30.48 15 18597 18597\n",
        )
        .unwrap();
        let x = &g.custom_fuels[0];
        assert!((x.load_1h_lb_per_ft2 - 2000.0 / 43_560.0).abs() < 1e-9, "1 ton/acre");
        assert!((x.sav_1h_per_ft - 3500.0).abs() < 1.0 && (x.depth_ft - 1.0).abs() < 1e-5 && x.dynamic);
        assert!((x.heat_dead_btu_per_lb - 8000.0).abs() < 1.0);
        let bad =
            parsed("CUSTOM_FUELS_DATA: 1\n102 GR2x 0.1 0 0 0 0 static 2000 1800 1500 1 15 8000 8000\n").unwrap_err();
        assert!(
            bad.iter().any(|p| p.starts_with("line 2: custom fuel model: expected an integer in [14, 256]")
                || p.contains("standard fuel model")),
            "{bad:?}"
        );
    }

    #[test]
    fn burn_periods_become_windows_from_the_start() {
        let f = parsed(
            "FARSITE_START_TIME: 05 03 1200\nFARSITE_END_TIME: 05 04 2000\nFARSITE_TIMESTEP: 60\n\
             FARSITE_BURN_PERIODS: 2\n05 03 1200 1959\n05 04 1300 1959\nRAWS_UNITS: English\nRAWS: 1\n\
             2013 5 3 1200 77 26 0.00 4 220 25\n",
        )
        .unwrap();
        assert_eq!(f.burn_periods_min, Some(vec![(0.0, 479.0), (1500.0, 1919.0)]));
        assert_eq!(f.minutes, Some(1920.0 + 60.0));
        let problems =
            parsed("FARSITE_START_TIME: 05 03 1200\nFARSITE_BURN_PERIODS: 1\n05 03 1800 1200\n").unwrap_err();
        assert!(
            problems.iter().any(|p| p.starts_with("line 3: FARSITE_BURN_PERIODS: the end is not after")),
            "{problems:?}"
        );
    }

    #[test]
    fn what_cannot_be_honoured_is_refused_with_its_line() {
        let cases: [(&str, &str); 9] = [
            ("CUSTOM_FUELS_FILE: my.fmd\n", "line 1: CUSTOM_FUELS_FILE: cannot read"),
            ("FARSITE_BURN_PERIODS: 1\n05 03 1200 1959\n", "FARSITE_BURN_PERIODS needs FARSITE_START_TIME"),
            ("WIND_DATA: 1\n6 1 0800 10 270 0\nFARSITE_TIMESTEP: 60\n", "line 1: WIND_DATA: embedded .wnd rows"),
            ("FARSITE_TIMESTEPS: 60\n", "line 1: unknown keyword `FARSITE_TIMESTEPS`"),
            ("FARSITE_START_TIME: 06 01 0800\nFARSITE_END_TIME: 06 01 0700\n", "line 2: FARSITE_END_TIME is not after"),
            ("FARSITE_START_TIME: 13 01 0800\n", "line 1: FARSITE_START_TIME: month"),
            ("CROWN_FIRE_METHOD: Cruz\n", "line 1: CROWN_FIRE_METHOD: `Cruz`"),
            ("RAWS: 2\n2020 6 1 0800 80 13 0.00 10 270 100\n", "line 1: RAWS: 2 rows declared, 1 found"),
            ("WIND_SPEED: 10\n", "give both WIND_SPEED and WIND_DIRECTION"),
        ];
        for (text, want) in cases {
            let problems = parsed(text).expect_err(text);
            assert!(problems.iter().any(|p| p.contains(want)), "{text:?}: {problems:?}");
        }
        // a row that is not a keyword line
        let problems = parsed("0 6 7 8 60 90\n").unwrap_err();
        assert!(problems[0].contains("line 1") && problems[0].contains("not a `KEYWORD: value` line"), "{problems:?}");
        // the weather two ways
        let problems = parsed("WIND_SPEED: 10\nWIND_DIRECTION: 90\nRAWS_FILE: w.wxs\n").unwrap_err();
        assert!(problems.iter().any(|p| p.contains("more than one way")), "{problems:?}");
        // FlamMap's conditioning: a stream for the moistures and the fire's one wind
        let f = parsed("CONDITIONING_PERIOD_END: 04 26 1800\nWIND_SPEED: 10\nWIND_DIRECTION: 90\nRAWS_FILE: w.wxs\n")
            .expect("a stream and a wind");
        assert_eq!(f.conditioning_end, Some((4, 26, 18, 0)));
        let problems = parsed("CONDITIONING_PERIOD_END: 13 26 1800\n").unwrap_err();
        assert!(problems.iter().any(|p| p.contains("CONDITIONING_PERIOD_END")), "{problems:?}");
    }

    #[test]
    fn problems_in_the_rows_carry_the_inputs_files_line_numbers() {
        let text = WEATHER_CASE.replace("2020 6 1 0900 80 13 0.00 14 250 100", "2020 6 1 0900 80 13 0.00 NaN 250 100");
        let problems = parsed(&text).unwrap_err();
        assert!(problems.iter().any(|p| p.starts_with("line 19:") && p.contains("wind speed")), "{problems:?}");
        let text = WEATHER_CASE.replace("0 6 7 8 60 90", "0 6 7 8 60");
        let problems = parsed(&text).unwrap_err();
        assert!(problems.iter().any(|p| p.starts_with("line 13:")), "{problems:?}");
    }
}
