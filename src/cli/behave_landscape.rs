//! `firefront behave --landscape FILE --out DIR`: the head fire of every cell under one weather,
//! as FlamMap's basic fire behaviour run reports it: rasters on the landscape's grid (GeoTIFF
//! with its CRS) and a summary. Each cell's fuel, slope, aspect and canopy come from the
//! landscape; the wind, moistures, WAF and crown fire options from the flags, with the
//! landscape rules `spread` uses (FARSITE's sheltered WAF, crown ratio and crown rate on slopes).

use super::behave::{in_range, BehaveArgs};
use clap::ValueEnum;
use firefront::behave::surface::SurfaceOptions;
use firefront::error::Error;
use firefront::fire::behaviour_rasters::head_fire_rasters;
use firefront::fire::landscape_model::{LandscapeFire, LandscapeOptions};
use firefront::landscape::Landscape;
use firefront::output::{prepare_out_dir, write_atomic};
use firefront::weather::{MoistureTable, Weather};
use firefront::Result;
use serde_json::json;
use std::time::Instant;

/// The rasters written, in order: file name and what it holds.
const FILES: [&str; 6] = [
    "rate_of_spread_m_per_min.tif",
    "horizontal_rate_of_spread_m_per_min.tif",
    "fireline_intensity_kw_per_m.tif",
    "flame_length_m.tif",
    "direction_max_spread_deg.tif",
    "crown_fire_activity.tif",
];

pub fn run(a: &BehaveArgs) -> Result<()> {
    let mut a: BehaveArgs = a.clone();
    let mut file_moisture = None;
    let mut file_stream = None;
    if let Some(path) = a.farsite_input.clone() {
        (file_moisture, file_stream) = apply_farsite_inputs(&path, &mut a)?;
    }
    let a = &a;
    for (given, flag) in [
        (a.fuel_model.is_some(), "--fuel-model"),
        (a.slope_pct.is_some(), "--slope-pct"),
        (a.aspect_deg.is_some(), "--aspect-deg"),
        (a.canopy_cover_pct.is_some(), "--canopy-cover-pct"),
        (a.canopy_height_m.is_some(), "--canopy-height-m"),
        (a.canopy_base_height_m.is_some(), "--canopy-base-height-m"),
        (a.canopy_bulk_density_kg_m3.is_some(), "--canopy-bulk-density-kg-m3"),
        (a.json, "--json"),
    ] {
        if given {
            return Err(Error::usage(
                flag,
                "does not apply with --landscape (every cell's fuel, terrain and canopy come from the landscape; the rasters go to --out)",
            ));
        }
    }
    let Some(out_flag) = &a.out else {
        return Err(Error::usage("--out", "missing: the directory for the rasters of --landscape"));
    };
    let spec = a.landscape.as_deref().unwrap_or("demo");
    let land = Landscape::open(spec)?;
    land.require_known_fuels(&[])?;
    let mut notices: Vec<String> = land.notices.clone();
    let moisture = if let Some((t, path)) = file_moisture {
        // the inputs file's FUEL_MOISTURES_DATA rows
        t.require_covers(&path, land.fuel_model.iter().copied())?;
        t.table
    } else {
        match &a.fms {
            Some(path) => {
                let singles = [a.m1h, a.m10h, a.m100h, a.mherb, a.mwoody];
                if a.fuel_moisture.is_some() || singles.iter().any(Option::is_some) {
                    return Err(Error::usage(
                        "--fms",
                        "give the moistures one way: --fms, or --fuel-moisture (or --m1h … --mwoody)",
                    ));
                }
                let t = firefront::weather::fms::read_fms(path)?;
                t.require_covers(path, land.fuel_model.iter().copied())?;
                t.table
            }
            None => MoistureTable::uniform(super::behave::moisture(a)?),
        }
    };
    let wind_from = in_range("--wind-from-deg", a.wind_from_deg(), 0.0, 360.0, "deg")?;
    let (speed, midflame) = match (a.wind_20ft_m_s, a.wind_midflame_m_s) {
        (Some(_), Some(_)) => {
            return Err(Error::usage("--wind-20ft-m-s", "give either it or --wind-midflame-m-s, not both"))
        }
        (None, None) => return Err(Error::usage("--wind-20ft-m-s", "missing: give it or --wind-midflame-m-s")),
        (Some(u), None) => (in_range("--wind-20ft-m-s", u, 0.0, 50.0, "m/s")?, false),
        (None, Some(u)) => (in_range("--wind-midflame-m-s", u, 0.0, 50.0, "m/s")?, true),
    };
    let waf = match a.waf {
        Some(_) if midflame => {
            return Err(Error::usage("--waf", "applies to --wind-20ft-m-s only, not to a midflame wind"))
        }
        Some(w) if !(w > 0.0 && w <= 1.0) => return Err(Error::usage("--waf", format!("must be in (0, 1] (got {w})"))),
        w => w,
    };
    let foliar = in_range("--foliar-moisture-pct", a.foliar_moisture_pct(), 30.0, 300.0, "%")?;
    let options = LandscapeOptions {
        waf,
        wind_is_midflame: midflame,
        crown_method: a.crown_method.unwrap_or_default().method(),
        foliar_moisture_pct: foliar,
        surface: SurfaceOptions { wind_limit: !a.no_wind_limit, ..SurfaceOptions::default() },
        ..Default::default()
    };
    // six rasters of 4 bytes and one of 1 per cell, and one GeoTIFF's bytes at a time
    firefront::budget::check(
        "--landscape",
        &format!("the head fire rasters of {} cells", land.grid.len()),
        land.grid.len() as f64 * 29.0,
    )?;
    let weather = Weather::constant(speed, wind_from);
    let conditioned = conditioning(a, file_stream, &land, &moisture, &mut notices)?;
    let mut model = LandscapeFire::new(&land, &weather, &moisture, options);
    if let Some(c) = &conditioned {
        model = model.with_conditioned_moisture_at(&c.moisture, c.at_min);
    }
    for n in notices.drain(..) {
        eprintln!("notice: {n}");
    }
    let out = prepare_out_dir(out_flag, "--out")?;
    let start = Instant::now();
    let r = head_fire_rasters(&mut model, conditioned.as_ref().map_or(0.0, |c| c.at_min));
    let compute_s = start.elapsed().as_secs_f64();

    let staged = firefront::staged::Staged::new(&out)?;
    let dir = staged.dir().to_path_buf();
    let g = land.grid;
    let crs = land.crs.as_ref();
    let tif = |name: &str, values: &[f32]| -> Result<()> {
        // cells that cannot burn (NaN) are the file's NODATA
        let cells: Vec<f32> = values.iter().map(|&v| if v.is_nan() { -9999.0 } else { v }).collect();
        let bytes = firefront::output::geotiff::try_geotiff_f32(&g, &cells, -9999.0, crs).map_err(Error::Runtime)?;
        write_atomic(&dir.join(name), &bytes)
    };
    tif(FILES[0], &r.ros_m_per_min)?;
    tif(FILES[1], &r.horizontal_ros_m_per_min)?;
    tif(FILES[2], &r.fireline_intensity_kw_per_m)?;
    tif(FILES[3], &r.flame_length_m)?;
    tif(FILES[4], &r.direction_max_spread_deg)?;
    let activity =
        firefront::output::geotiff::try_geotiff_u8(&g, &r.crown_fire_activity, None, crs).map_err(Error::Runtime)?;
    write_atomic(&dir.join(FILES[5]), &activity)?;
    // FlamMap's conditioned moisture grids: every burnable cell at the end of conditioning
    if let Some(c) = &conditioned {
        for (k, name) in MOISTURE_FILES.iter().enumerate() {
            let cells: Vec<f32> = (0..land.fuel_model.len())
                .map(|i| {
                    let code = land.fuel_model[i];
                    if model.fuel_burnable(code) {
                        c.moisture.dead_pct(code, c.moisture.site_of(i), c.at_min)[k] as f32
                    } else {
                        f32::NAN
                    }
                })
                .collect();
            tif(name, &cells)?;
        }
    }
    let counts = |k: u8| r.crown_fire_activity.iter().filter(|&&v| v == k).count();
    let burnable = g.len() - counts(0);
    let max = |v: &[f32]| {
        v.iter().copied().filter(|x| !x.is_nan()).fold(None, |m: Option<f32>, x| Some(m.map_or(x, |m| m.max(x))))
    };
    let m = &moisture.default;
    let summary = json!({
        "landscape": land.source,
        "crs": crs.map(|c| c.name.clone()),
        "cell_m": g.cell_m,
        "ncols": g.ncols,
        "nrows": g.nrows,
        "wind_m_per_s": speed,
        "wind_height": if midflame { "midflame" } else { "20ft" },
        "wind_from_deg": wind_from,
        "waf": waf,
        "fuel_moisture_pct": [m.m1h_pct, m.m10h_pct, m.m100h_pct, m.herb_pct, m.woody_pct],
        "fms": a.fms.as_ref().map(|p| p.display().to_string()),
        // the dead moistures conditioned through --weather up to its end (null: as given)
        "dead_moisture": conditioned.as_ref().map(|c| {
            let mut v = c.facts.clone();
            if let Some(o) = v.as_object_mut() {
                o.insert("weather".into(), json!(c.source));
                o.insert("conditioning_end".into(), json!(c.end_clock));
                o.insert("conditioning_end_min".into(), json!(c.end_min));
                o.insert("files".into(), json!(MOISTURE_FILES));
            }
            v
        }),
        "foliar_moisture_pct": foliar,
        "crown_method": a.crown_method.unwrap_or_default().to_possible_value().map(|v| v.get_name().to_string()),
        "wind_limit": !a.no_wind_limit,
        "burnable_cells": burnable,
        "crown_fire_cells": { "surface": counts(1), "passive": counts(2), "active": counts(3) },
        "max_rate_of_spread_m_per_min": max(&r.ros_m_per_min),
        "max_flame_length_m": max(&r.flame_length_m),
        "compute_s": compute_s,
        "files": FILES,
    });
    write_atomic(&dir.join("summary.json"), serde_json::to_string_pretty(&summary).expect("json").as_bytes())?;
    staged.commit()?;
    let moisture_files = if conditioned.is_some() { format!(", {}", MOISTURE_FILES.join(", ")) } else { String::new() };
    println!(
        "behave: {burnable} burnable cells of {} on {} in {compute_s:.3} s ({} surface, {} passive, {} active crown fire)\nwrote {}/{}{moisture_files}, summary.json",
        g.len(),
        land.source,
        counts(1),
        counts(2),
        counts(3),
        out.display(),
        FILES.join(", ")
    );
    Ok(())
}

/// The conditioned moisture grids, 1-h, 10-h, 100-h (FlamMap writes the same three).
const MOISTURE_FILES: [&str; 3] =
    ["dead_moisture_1h_pct.tif", "dead_moisture_10h_pct.tif", "dead_moisture_100h_pct.tif"];

/// Dead moistures conditioned through `--weather` up to `--conditioning-end`.
struct Conditioned {
    moisture: firefront::conditioning::ConditionedMoisture,
    /// The end of conditioning, minutes after its start (the moistures' time in `moisture`).
    at_min: f64,
    /// The end of conditioning, minutes after the stream's first record, and its clock time.
    end_min: f64,
    end_clock: Option<String>,
    source: String,
    facts: serde_json::Value,
}

/// FlamMap's fuel moisture conditioning (`--weather`, `--conditioning-end`, `--latitude-deg`),
/// when asked for: every burnable cell's site class conditioned from the moistures given.
fn conditioning(
    a: &BehaveArgs,
    file: Option<FileStream>,
    land: &Landscape,
    moisture: &MoistureTable,
    notices: &mut Vec<String>,
) -> Result<Option<Conditioned>> {
    let (w, source, file_start, file_end) = match (&a.weather, file) {
        (Some(path), _) => (firefront::weather::read_weather(path, None)?, path.display().to_string(), None, None),
        (None, Some(f)) => (f.weather, f.source, f.start, Some(f.end)),
        (None, None) => {
            for (given, flag) in [
                (a.conditioning_start.is_some(), "--conditioning-start"),
                (a.conditioning_end.is_some(), "--conditioning-end"),
                (a.latitude_deg.is_some(), "--latitude-deg"),
            ] {
                if given {
                    return Err(Error::usage(
                        flag,
                        "applies with --weather only (the stream that conditions the moistures)",
                    ));
                }
            }
            return Ok(None);
        }
    };
    let Some(station) = w.station.as_ref().filter(|s| !s.rows.is_empty()) else {
        return Err(Error::usage(
            "--weather",
            format!("{source} has no temperature and humidity records to condition the dead moistures from (give a .wxs or .raws stream)"),
        ));
    };
    let (first, last) = (station.rows[0].t_min, station.rows[station.rows.len() - 1].t_min);
    let clock = |t: f64| w.clock_start.as_deref().and_then(|s| firefront::weather::clock::clock_after(s, t));
    // an inputs file's CONDITIONING_PERIOD_START/_END, in the year of the stream's first record
    let in_year = |t: Option<(u32, u32, u32, u32)>| {
        let (mo, d, h, mi) = t?;
        let start = firefront::weather::clock::parse_iso8601(w.clock_start.as_deref()?).ok()?;
        let (year, _, _) = firefront::weather::clock::civil_from_days((start.wall_min / 1440.0).floor() as i64);
        Some(format!("{year:04}-{mo:02}-{d:02}T{h:02}:{mi:02}"))
    };
    // a clock time as minutes after the stream's first time, within its records
    let place = |text: &str, flag: &str| -> Result<f64> {
        let t = firefront::weather::clock::parse_iso8601(text).map_err(|e| Error::usage(flag, e))?;
        let start = w.clock_start.as_deref().map(firefront::weather::clock::parse_iso8601);
        let Some(Ok(start)) = start else {
            return Err(Error::usage(flag, format!("{source} has no clock times to place it on")));
        };
        let m = t.minutes_since(&start);
        if !(m >= first && m <= last) {
            return Err(Error::usage(
                flag,
                format!(
                    "must lie within the stream's records ({} to {}; got {text})",
                    clock(first).unwrap_or_default(),
                    clock(last).unwrap_or_default()
                ),
            ));
        }
        Ok(m)
    };
    let end_text = a.conditioning_end.clone().or(in_year(file_end));
    let end_min = match &end_text {
        None => last,
        Some(text) => place(text, "--conditioning-end")?,
    };
    let start_text = a.conditioning_start.clone().or(in_year(file_start));
    let start_min = match &start_text {
        None => first,
        Some(text) => place(text, "--conditioning-start")?,
    };
    if start_min >= end_min && start_text.is_some() {
        return Err(Error::usage("--conditioning-start", "must come before the end of conditioning"));
    }
    // FlamMap's conditioning period: the records from its start (the one in force then moved
    // to it), the moistures given standing at the start
    // (its records timed from the start, which conditioning takes as its t = 0)
    let mut w = w.clone();
    if let Some(st) = w.station.as_mut() {
        st.rows = from_start(&st.rows, start_min);
        st.rows.iter_mut().for_each(|r| r.t_min -= start_min);
    }
    let at_min = end_min - start_min;
    let flags = super::spread_landscape::ConditioningFlags {
        dead_moisture: Some(super::spread_landscape::DeadMoistureArg::Conditioned),
        latitude_deg: a.latitude_deg,
        moisture_every_min: None,
    };
    let Some((station, latitude, _)) = super::spread_landscape::conditioning_plan(&flags, land, &w, notices)? else {
        return Ok(None);
    };
    let burnable = |code: u16| firefront::behave::fuel_models::burnable_code(code, &[]);
    let c =
        firefront::conditioning::ConditionedMoisture::condition(land, station, latitude, moisture, burnable, at_min)
            .map_err(|m| Error::usage("--weather", m))?;
    // (the facts `spread` reports, less its slot length: here there is one time)
    let mut said = Vec::new();
    let mut facts = super::spread_landscape::conditioning_facts(&c, station, latitude, 0.0, &mut said);
    if let Some(o) = facts.as_object_mut() {
        o.remove("every_min");
    }
    let end_clock = clock(end_min);
    if let Some(o) = facts.as_object_mut() {
        o.insert("conditioning_start".into(), json!(clock(start_min)));
        o.insert("conditioning_start_min".into(), json!(start_min));
    }
    notices.push(format!(
        "dead-fuel moistures conditioned through {source} (Nelson's sticks, as FARSITE and FlamMap): {} site class(es), latitude {latitude:.2}°; the rasters are for the moistures at the end of conditioning ({}) and the wind given",
        c.sites.len(),
        end_clock.as_deref().unwrap_or("the stream's last record")
    ));
    notices.extend(said.into_iter().skip(1));
    Ok(Some(Conditioned { moisture: c, at_min, end_min, end_clock, source, facts }))
}

/// A FARSITE/FlamMap inputs file's wind, moistures, foliar moisture and crown method under the
/// flags (a flag given wins, said in a notice); the file's moisture rows, if it has them.
fn apply_farsite_inputs(
    path: &std::path::Path,
    a: &mut BehaveArgs,
) -> Result<(Option<FileMoisture>, Option<FileStream>)> {
    let f = firefront::weather::farsite_inputs::read_farsite_inputs(path)?;
    let mut stream = None;
    if f.weather.is_some() || f.weather_file.is_some() {
        // FlamMap's fuel moisture conditioning: the stream conditions the moistures up to
        // CONDITIONING_PERIOD_END; the rasters take the one wind
        let Some(end) = f.conditioning_end else {
            return Err(Error::Invalid {
                path: path.display().to_string(),
                problems: vec![
                    "a weather stream (RAWS rows, RAWS_FILE or WIND_FILE) without CONDITIONING_PERIOD_END: `behave --landscape` takes one wind, WIND_SPEED and WIND_DIRECTION, and conditions the moistures through a stream up to CONDITIONING_PERIOD_END (or `spread --farsite-input` runs the stream)"
                        .into(),
                ],
            });
        };
        if a.weather.is_some() {
            eprintln!("notice: {}: given on the command line, so not taken from the file: --weather", path.display());
        } else {
            let rows = f.weather.clone().map(|w| (w, format!("{}'s RAWS rows", path.display())));
            let from_file = match (&rows, &f.weather_file) {
                (None, Some(file)) => Some((firefront::weather::read_weather(file, None)?, file.display().to_string())),
                _ => None,
            };
            let start = f.conditioning_start;
            stream = rows.or(from_file).map(|(weather, source)| FileStream { weather, source, start, end });
        }
    }
    if !f.custom_fuels.is_empty() {
        return Err(Error::Invalid {
            path: path.display().to_string(),
            problems: vec![
                "custom fuel models: `behave --landscape` takes the standard ones only (`spread --farsite-input` takes these)".into(),
            ],
        });
    }
    let mut overridden: Vec<&str> = Vec::new();
    if let Some((speed, from)) = f.wind {
        if a.wind_20ft_m_s.is_some() || a.wind_midflame_m_s.is_some() || a.wind_from_deg.is_some() {
            overridden.push("the wind flags");
        } else {
            a.wind_20ft_m_s = Some(speed);
            a.wind_from_deg = Some(from);
        }
    }
    if let Some(v) = f.foliar_moisture_pct {
        if a.foliar_moisture_pct.is_some() {
            overridden.push("--foliar-moisture-pct");
        } else {
            a.foliar_moisture_pct = Some(v);
        }
    }
    if let Some(m) = f.crown_method.and_then(firefront::behave::crown::CrownMethod::from_name) {
        if a.crown_method.is_some() {
            overridden.push("--crown-method");
        } else {
            a.crown_method = Some(super::behave::CrownMethodArg::of(m));
        }
    }
    let mut rows = None;
    if f.moisture.is_some() || f.moisture_file.is_some() {
        let singles = [a.m1h, a.m10h, a.m100h, a.mherb, a.mwoody];
        if a.fms.is_some() || a.fuel_moisture.is_some() || singles.iter().any(Option::is_some) {
            overridden.push("the moisture flags");
        } else {
            a.fms = f.moisture_file;
            rows = f.moisture.map(|m| (m, path.to_path_buf()));
        }
    }
    let name = path.display();
    for n in f.notices.iter().filter(|n| !n.contains("ignored (no effect")) {
        eprintln!("notice: {name}: {n}");
    }
    if !overridden.is_empty() {
        eprintln!("notice: {name}: given on the command line, so not taken from the file: {}", overridden.join(", "));
    }
    Ok((rows, stream))
}

/// An inputs file's moisture rows, and the file.
type FileMoisture = (firefront::weather::FmsTable, std::path::PathBuf);

/// An inputs file's weather stream and its `CONDITIONING_PERIOD_START` and `_END` (month, day,
/// hour, minute).
struct FileStream {
    weather: Weather,
    source: String,
    start: Option<(u32, u32, u32, u32)>,
    end: (u32, u32, u32, u32),
}

/// The station records of a conditioning period from `start_min`: those at or after it, led by
/// the one in force at it, moved to it (a record's weather holds until the next).
fn from_start(
    rows: &[firefront::weather::StationObservation],
    start_min: f64,
) -> Vec<firefront::weather::StationObservation> {
    let k = rows.partition_point(|r| r.t_min <= start_min);
    let mut out = Vec::with_capacity(rows.len() - k + 1);
    if let Some(r) = k.checked_sub(1).and_then(|i| rows.get(i)) {
        out.push(firefront::weather::StationObservation {
            t_min: start_min,
            clock: r.clock.plus_min(start_min - r.t_min),
            ..*r
        });
    }
    out.extend_from_slice(&rows[k..]);
    out
}
