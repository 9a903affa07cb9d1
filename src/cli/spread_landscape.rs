//! `firefront spread --landscape …`: a fire on a real landscape (fuels, terrain, weather), with
//! the perimeters and the rasters FARSITE and FlamMap users expect.

use clap::Args;
use firefront::behave::crown::CrownMethod;
use firefront::behave::surface::FuelMoisture;
use firefront::fire::arrival::ArrivalGrid;
use firefront::fire::behaviour_rasters::behaviour_rasters;
use firefront::fire::burn_periods::{BurnPeriods, WithinBurnPeriods};
use firefront::fire::fronts::{Fronts, FrontsParams, Islands};
use firefront::fire::landscape_model::{
    earliest, moisture_slot_end, next_weather_change_min, LandscapeFire, LandscapeOptions,
};
use firefront::fire::simulate::{simulate_fronts, FrontsSchedule};
use firefront::geometry::aabb::Aabb;
use firefront::geometry::ring::regular_polygon;
use firefront::geometry::RediscretiseParams;
use firefront::landscape::barriers::barrier_cells;
use firefront::landscape::Landscape;
use firefront::math::{pt, Point};
use firefront::output::{geojson, perimeters, prepare_out_dir, write_atomic};
use firefront::weather::fms::{check_moisture, parse_fuel_moisture, read_fms};
use firefront::weather::{MoistureTable, Weather};
use firefront::{Error, Result};
use serde_json::{json, Value};
use std::path::PathBuf;
use std::time::Instant;

/// Flags of `spread` on a landscape.
#[derive(Debug, Args, Default, Clone)]
pub struct LandscapeArgs {
    /// Landscape: FARSITE `.lcp`, GeoTIFF (LANDFIRE band order), a directory of LANDFIRE layers,
    /// or `demo` (built in). Coordinates of every other input and output are the landscape's.
    #[arg(long, help_heading = "Landscape")]
    pub landscape: Option<String>,
    /// Weather stream: CSV `t_min,wind_20ft_m_per_s,wind_from_deg[,moistures]` or with a `time`
    /// column, FARSITE `.wnd`, `.wxs`.
    #[arg(long, help_heading = "Landscape")]
    pub weather: Option<PathBuf>,
    /// Clock time at t = 0 (ISO 8601, e.g. 2026-07-14T13:00), for weather streams with clock times.
    #[arg(long, help_heading = "Landscape")]
    pub start: Option<String>,
    /// Winds on grids (WindNinja): CSV `t_min,speed_file,direction_file`.
    #[arg(long = "wind-grids", help_heading = "Landscape")]
    pub wind_grids: Option<PathBuf>,
    /// 20-ft (6.1 m) wind speed, m/s.
    #[arg(long = "wind-20ft-m-s", allow_negative_numbers = true, help_heading = "Landscape")]
    pub wind_20ft_m_s: Option<f64>,
    /// Midflame wind speed, m/s (no WAF applied).
    #[arg(long = "wind-midflame-m-s", allow_negative_numbers = true, help_heading = "Landscape")]
    pub wind_midflame_m_s: Option<f64>,
    /// Where the wind blows FROM, degrees clockwise from north.
    #[arg(long = "wind-from-deg", allow_negative_numbers = true, help_heading = "Landscape")]
    pub wind_from_deg: Option<f64>,
    /// Fuel moistures `1h,10h,100h,herb,woody`, percent.
    #[arg(long = "fuel-moisture", help_heading = "Landscape")]
    pub fuel_moisture: Option<String>,
    /// FARSITE fuel moisture file (`model 1h 10h 100h herb woody` rows; model 0 for all).
    #[arg(long, help_heading = "Landscape")]
    pub fms: Option<PathBuf>,
    /// 1-h dead fuel moisture, %.
    #[arg(long, allow_negative_numbers = true, help_heading = "Landscape")]
    pub m1h: Option<f64>,
    /// 10-h dead fuel moisture, %.
    #[arg(long, allow_negative_numbers = true, help_heading = "Landscape")]
    pub m10h: Option<f64>,
    /// 100-h dead fuel moisture, %.
    #[arg(long, allow_negative_numbers = true, help_heading = "Landscape")]
    pub m100h: Option<f64>,
    /// Live herbaceous fuel moisture, %.
    #[arg(long, allow_negative_numbers = true, help_heading = "Landscape")]
    pub mherb: Option<f64>,
    /// Live woody fuel moisture, %.
    #[arg(long, allow_negative_numbers = true, help_heading = "Landscape")]
    pub mwoody: Option<f64>,
    /// Ignition file: CSV `x_m,y_m[,fire]`, GeoJSON (WGS84) points or polygons, or a shapefile.
    #[arg(long, help_heading = "Landscape")]
    pub ignition: Option<PathBuf>,
    /// Barriers (fuel breaks, roads, rivers): GeoJSON or shapefile lines or polygons, or CSV rings.
    #[arg(long, help_heading = "Landscape")]
    pub barriers: Option<PathBuf>,
    /// Wind adjustment factor for every cell (default: from each cell's fuel depth and canopy).
    #[arg(long, allow_negative_numbers = true, help_heading = "Landscape")]
    pub waf: Option<f64>,
    /// Cap on the vertex spacing beside eq. (4), m (default: twice the cell size).
    #[arg(long = "max-spacing-m", allow_negative_numbers = true, help_heading = "Landscape")]
    pub max_spacing_m: Option<f64>,
    /// Farthest a vertex moves in one step, m (FARSITE's distance resolution; default: the cell size).
    #[arg(long = "distance-resolution-m", allow_negative_numbers = true, help_heading = "Landscape")]
    pub distance_resolution_m: Option<f64>,
    /// Crown fire rate: Scott & Reinhardt (FARSITE, FlamMap) or Cruz et al. (ELMFIRE).
    #[arg(long = "crown-method", value_enum, help_heading = "Landscape")]
    pub crown_method: Option<CrownMethodArg>,
    /// Foliar moisture of the canopy, %.
    #[arg(long = "foliar-moisture-pct", allow_negative_numbers = true, help_heading = "Landscape")]
    pub foliar_moisture_pct: Option<f64>,
    /// Dead-fuel moistures: `conditioned` through the weather stream's temperature, humidity,
    /// cloud and rain and the sun, as FARSITE does (the default when the stream has them: `.wxs`,
    /// an inputs file's RAWS rows), or `fixed` at the values given.
    #[arg(long = "dead-moisture", value_enum, help_heading = "Landscape")]
    pub dead_moisture: Option<DeadMoistureArg>,
    /// Latitude for the sun in conditioning, degrees (default: an `.lcp` header's, else the
    /// landscape's centre through its CRS).
    #[arg(long = "latitude-deg", allow_negative_numbers = true, help_heading = "Landscape")]
    pub latitude_deg: Option<f64>,
    /// How often the conditioned moistures are taken anew in the spread, min.
    #[arg(long = "moisture-every-min", allow_negative_numbers = true, help_heading = "Landscape")]
    pub moisture_every_min: Option<f64>,
    /// FARSITE's or FlamMap's inputs file (`.input`): its start and end times, time step,
    /// visible step, distance and perimeter resolutions, fuel moistures, weather, foliar
    /// moisture, crown fire method, ignition and barrier files (a flag given wins).
    #[arg(long = "farsite-input", help_heading = "Landscape")]
    pub farsite_input: Option<PathBuf>,
    /// A `TestFARSITE` command file of one run (`LCP INPUTS IGNITION BARRIER OUTBASE OUTTYPE`):
    /// its landscape, inputs file, ignition and barrier (its outputs go to --out).
    #[arg(long = "farsite-command", help_heading = "Landscape")]
    pub farsite_command: Option<PathBuf>,
    /// The weather of an inputs file's `RAWS` rows (set from `--farsite-input`, not a flag).
    #[arg(skip)]
    pub inline_weather: Option<Weather>,
    /// An inputs file's `WEATHER_FILE` (`.wtr`), for conditioning beside its `.wnd`.
    #[arg(skip)]
    pub daily_weather: Option<PathBuf>,
    /// The moistures of an inputs file's `FUEL_MOISTURES_DATA` rows, and the file.
    #[arg(skip)]
    pub inline_moisture: Option<(firefront::weather::FmsTable, PathBuf)>,
    /// An inputs file's `FARSITE_BURN_PERIODS`: the windows the fire spreads in, min.
    #[arg(skip)]
    pub burn_periods_min: Option<Vec<(f64, f64)>>,
}

impl LandscapeArgs {
    /// The first landscape-only flag given, if any (for a run without `--landscape`).
    pub fn landscape_only_flag(&self) -> Option<&'static str> {
        [
            (self.weather.is_some(), "--weather"),
            (self.start.is_some(), "--start"),
            (self.wind_grids.is_some(), "--wind-grids"),
            (self.wind_20ft_m_s.is_some(), "--wind-20ft-m-s"),
            (self.wind_midflame_m_s.is_some(), "--wind-midflame-m-s"),
            (self.wind_from_deg.is_some(), "--wind-from-deg"),
            (self.fuel_moisture.is_some(), "--fuel-moisture"),
            (self.fms.is_some(), "--fms"),
            (self.m1h.is_some() || self.m10h.is_some() || self.m100h.is_some(), "--m1h/--m10h/--m100h"),
            (self.mherb.is_some() || self.mwoody.is_some(), "--mherb/--mwoody"),
            (self.ignition.is_some(), "--ignition"),
            (self.barriers.is_some(), "--barriers"),
            (self.waf.is_some(), "--waf"),
            (self.max_spacing_m.is_some(), "--max-spacing-m"),
            (self.distance_resolution_m.is_some(), "--distance-resolution-m"),
            (self.crown_method.is_some(), "--crown-method"),
            (self.foliar_moisture_pct.is_some(), "--foliar-moisture-pct"),
            (self.farsite_input.is_some(), "--farsite-input"),
            (self.farsite_command.is_some(), "--farsite-command"),
            (self.dead_moisture.is_some(), "--dead-moisture"),
            (self.latitude_deg.is_some(), "--latitude-deg"),
            (self.moisture_every_min.is_some(), "--moisture-every-min"),
        ]
        .into_iter()
        .find_map(|(given, flag)| given.then_some(flag))
    }
}

/// A landscape scenario file's values under the flags: a flag given wins.
pub fn apply_scenario(
    s: &firefront::scenario::landscape::LandscapeScenario,
    a: &mut LandscapeArgs,
    c: &mut CommonFlags,
) -> Result<()> {
    fn or<T: Clone>(flag: &mut Option<T>, file: &Option<T>) {
        if flag.is_none() {
            *flag = file.clone();
        }
    }
    let l = &s.landscape;
    or(&mut a.landscape, &Some(l.file.clone()));
    if a.crown_method.is_none() {
        // the scenario's reader checked the name
        a.crown_method = l.crown_method.as_deref().and_then(CrownMethod::from_name).map(CrownMethodArg::of);
    }
    or(&mut a.foliar_moisture_pct, &l.foliar_moisture_pct);
    or(&mut a.waf, &l.waf);
    let w = &s.weather;
    let wind_flags = a.weather.is_some() || a.wind_20ft_m_s.is_some() || a.wind_midflame_m_s.is_some();
    if !wind_flags {
        a.weather = w.file.as_ref().map(PathBuf::from);
        a.wind_20ft_m_s = w.wind_20ft_m_per_s;
        a.wind_midflame_m_s = w.wind_midflame_m_per_s;
        if a.weather.is_none() {
            or(&mut a.wind_from_deg, &w.wind_from_deg);
        }
    }
    or(&mut a.start, &w.start);
    or(&mut a.wind_grids, &w.wind_grids.as_ref().map(PathBuf::from));
    let m = &s.moisture;
    let moisture_flags = a.fuel_moisture.is_some() || a.fms.is_some() || a.m1h.is_some() || a.mherb.is_some();
    if !moisture_flags {
        a.fuel_moisture = m.fuel_moisture.map(|v| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(","));
        a.fms = m.fms.as_ref().map(PathBuf::from);
    }
    if a.dead_moisture.is_none() {
        // (the scenario's reader checked the word)
        a.dead_moisture = match m.dead_moisture.as_deref() {
            Some("fixed") => Some(DeadMoistureArg::Fixed),
            Some("conditioned") => Some(DeadMoistureArg::Conditioned),
            _ => None,
        };
    }
    let i = &s.ignition;
    if a.ignition.is_none() && c.ignition_x_m.is_none() && c.ignition_y_m.is_none() {
        a.ignition = i.file.as_ref().map(PathBuf::from);
        c.ignition_x_m = i.x_m;
        c.ignition_y_m = i.y_m;
    }
    or(&mut c.ignition_radius_m, &i.radius_m);
    or(&mut c.ignition_vertices, &i.vertices);
    or(&mut a.barriers, &s.barriers.as_ref().map(PathBuf::from));
    let r = &s.run;
    or(&mut c.minutes, &r.minutes);
    or(&mut c.snapshot_every_min, &r.snapshot_every_min);
    or(&mut c.dt_s, &r.dt_s);
    or(&mut c.omega_m, &r.omega_m);
    or(&mut a.max_spacing_m, &r.max_spacing_m);
    or(&mut a.distance_resolution_m, &r.distance_resolution_m);
    Ok(())
}

/// A `TestFARSITE` command file's landscape, inputs file, ignition and barrier under the flags:
/// the same flags given as well win over it (said in a notice). `ignition_given`: the ignition
/// point's flags were given.
pub fn apply_farsite_command(path: &std::path::Path, l: &mut LandscapeArgs, ignition_given: bool) -> Result<()> {
    let c = firefront::weather::farsite_inputs::read_farsite_command(path)?;
    let given = [
        (l.landscape.is_some(), "--landscape"),
        (l.farsite_input.is_some(), "--farsite-input"),
        (l.ignition.is_some() || ignition_given, "the ignition flags"),
        (l.barriers.is_some() && c.barrier.is_some(), "--barriers"),
    ];
    let overridden: Vec<&str> = given.iter().filter(|g| g.0).map(|g| g.1).collect();
    l.landscape.get_or_insert_with(|| c.landscape.display().to_string());
    l.farsite_input.get_or_insert(c.inputs);
    if l.ignition.is_none() && !ignition_given {
        l.ignition = Some(c.ignition);
    }
    if l.barriers.is_none() {
        l.barriers = c.barrier;
    }
    if !overridden.is_empty() {
        eprintln!(
            "notice: {}: given on the command line, so not taken from the file: {}",
            path.display(),
            overridden.join(", ")
        );
    }
    Ok(())
}

/// A FARSITE/FlamMap inputs file's values under the flags: a flag given wins (said in a
/// notice, where the run's length is `minutes_flag`). Its notices are printed here.
pub fn apply_farsite_inputs(
    path: &std::path::Path,
    a: &mut LandscapeArgs,
    c: &mut CommonFlags,
    minutes_flag: &'static str,
) -> Result<Vec<firefront::behave::fuel_models::FuelModel>> {
    let f = firefront::weather::farsite_inputs::read_farsite_inputs(path)?;
    let mut overridden: Vec<&str> = Vec::new();
    let mut or = |flag: &mut Option<f64>, file: Option<f64>, name: &'static str| {
        if let Some(v) = file {
            if flag.is_some() {
                overridden.push(name);
            } else {
                *flag = Some(v);
            }
        }
    };
    or(&mut c.minutes, f.minutes, minutes_flag);
    // FARSITE's time step caps the step only where it is shorter than this run's own cap:
    // longer steps lose agreement on slow fires (docs/spread-landscape.md)
    or(&mut c.dt_s, f.timestep_min.map(|m| (m * 60.0).min(DEFAULT_DT_MAX_S)), "--dt-s");
    or(&mut c.snapshot_every_min, f.visible_step_min, "--snapshot-every-min");
    or(&mut a.distance_resolution_m, f.distance_res_m, "--distance-resolution-m");
    or(&mut a.max_spacing_m, f.perimeter_res_m, "--max-spacing-m");
    or(&mut a.foliar_moisture_pct, f.foliar_moisture_pct, "--foliar-moisture-pct");
    if let Some(m) = f.crown_method.and_then(CrownMethod::from_name) {
        if a.crown_method.is_some() {
            overridden.push("--crown-method");
        } else {
            a.crown_method = Some(CrownMethodArg::of(m));
        }
    }
    let file_weather = f.weather.is_some() || f.weather_file.is_some() || f.wind.is_some();
    let wind_flags =
        a.weather.is_some() || a.wind_20ft_m_s.is_some() || a.wind_midflame_m_s.is_some() || a.wind_from_deg.is_some();
    if file_weather && wind_flags {
        overridden.push("the wind flags");
    } else if file_weather {
        a.inline_weather = f.weather;
        a.weather = f.weather_file;
        a.daily_weather = f.daily_weather_file;
        // (beside a stream, FlamMap's WIND_SPEED is its conditioning run's fire wind: the
        // stream's winds drive this spread)
        let stream = a.inline_weather.is_some() || a.weather.is_some();
        match f.wind {
            Some((speed, from)) if !stream => {
                a.wind_20ft_m_s = Some(speed);
                a.wind_from_deg = Some(from);
            }
            Some(_) => eprintln!(
                "notice: {}: WIND_SPEED/WIND_DIRECTION: not used: the weather stream's winds drive the spread",
                path.display()
            ),
            None => {}
        }
    }
    if a.start.is_none() {
        a.start = f.start_clock;
    }
    a.burn_periods_min = f.burn_periods_min;
    if let Some(atm) = f.atm_file {
        if a.wind_grids.is_some() {
            overridden.push("--wind-grids");
        } else {
            a.wind_grids = Some(atm);
        }
    }
    let file_moisture = f.moisture.is_some() || f.moisture_file.is_some();
    let moisture_flags = a.fuel_moisture.is_some() || a.fms.is_some() || a.m1h.is_some() || a.mherb.is_some();
    if file_moisture && moisture_flags {
        overridden.push("the moisture flags");
    } else if file_moisture {
        a.inline_moisture = f.moisture.map(|m| (m, path.to_path_buf()));
        a.fms = f.moisture_file;
    }
    if f.ignition_file.is_some() {
        if a.ignition.is_some() || c.ignition_x_m.is_some() || c.ignition_y_m.is_some() {
            overridden.push("the ignition flags");
        } else {
            a.ignition = f.ignition_file;
        }
    }
    if f.barrier_file.is_some() {
        if a.barriers.is_some() {
            overridden.push("--barriers");
        } else {
            a.barriers = f.barrier_file;
        }
    }
    let name = path.display();
    for n in &f.notices {
        eprintln!("notice: {name}: {n}");
    }
    if f.conditioning_end.is_some() || f.conditioning_start.is_some() {
        eprintln!(
            "notice: {name}: CONDITIONING_PERIOD_START/_END: not used here: the moistures are conditioned from the first weather record through the run, as FARSITE does (FlamMap's conditioning period is `behave --landscape`'s)"
        );
    }
    if !overridden.is_empty() {
        eprintln!("notice: {name}: given on the command line, so not taken from the file: {}", overridden.join(", "));
    }
    Ok(f.custom_fuels)
}

pub use super::behave::CrownMethodArg;

/// The flags of dead-fuel moisture conditioning.
#[derive(Debug, Clone, Copy, Default)]
pub struct ConditioningFlags {
    pub dead_moisture: Option<DeadMoistureArg>,
    pub latitude_deg: Option<f64>,
    pub moisture_every_min: Option<f64>,
}

impl ConditioningFlags {
    pub fn of(a: &LandscapeArgs) -> Self {
        Self { dead_moisture: a.dead_moisture, latitude_deg: a.latitude_deg, moisture_every_min: a.moisture_every_min }
    }
}

/// `--dead-moisture` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
pub enum DeadMoistureArg {
    /// Followed through the weather (Nelson's sticks, as FARSITE).
    Conditioned,
    /// Held at the values given.
    Fixed,
}

/// A `.wtr` beside a `.wnd` (an inputs file's `WEATHER_FILE`): hourly station weather made from
/// its days, for conditioning, when the wind stream has none and the days reach the start.
fn with_daily_weather(
    w: &mut Weather,
    wtr: &std::path::Path,
    start: Option<&str>,
    notices: &mut Vec<String>,
) -> Result<()> {
    let daily = firefront::weather::read_wtr(wtr)?;
    notices.extend(daily.notices.iter().map(|n| format!("{}: {n}", wtr.display())));
    if w.station.is_some() {
        notices.push(format!("{}: not used: the wind stream has its own temperatures and humidities", wtr.display()));
        return Ok(());
    }
    let clock = start
        .and_then(|s| firefront::weather::clock::parse_iso8601(s).ok())
        .or_else(|| w.clock_start.as_deref().and_then(|s| firefront::weather::clock::parse_iso8601(s).ok()));
    let Some(clock) = clock else {
        notices.push(format!("{}: not used: the run has no clock start to date its days", wtr.display()));
        return Ok(());
    };
    // through the file's last day (the conditioning takes the hours it needs)
    let until = firefront::limits::MAX_WEATHER_SPAN_MIN;
    match firefront::conditioning::daily::hourly_from_daily(&daily, &clock, until, |t| w.cloud_at(t)) {
        Some(s) => w.station = Some(s),
        None => notices.push(format!(
            "{}: not used: its days begin after the start of the fire (conditioning starts at 00:00 of its second day)",
            wtr.display()
        )),
    }
    Ok(())
}

/// How often conditioned moistures are taken anew in the spread when not given, min.
const DEFAULT_MOISTURE_EVERY_MIN: f64 = 15.0;

/// Whether and how dead moistures are to be conditioned (`--dead-moisture`, by default whenever
/// the stream has temperatures): the station's records, the latitude of the sun and the slot
/// length, min. None: held at the values given (said in `notices` where the stream could
/// have conditioned them).
pub fn conditioning_plan<'w>(
    a: &ConditioningFlags,
    land: &Landscape,
    weather: &'w Weather,
    notices: &mut Vec<String>,
) -> Result<Option<(&'w firefront::weather::StationWeather, f64, f64)>> {
    let station = weather.station.as_ref().filter(|s| !s.rows.is_empty());
    let want = match (a.dead_moisture, station) {
        (Some(DeadMoistureArg::Fixed), _) => false,
        (Some(DeadMoistureArg::Conditioned), None) => {
            return Err(Error::usage(
                "--dead-moisture",
                "conditioning needs weather with temperature and humidity (a .wxs/.raws, an inputs file's RAWS rows, or its WEATHER_FILE .wtr)",
            ))
        }
        (_, Some(_)) => true,
        (None, None) => false,
    };
    if !want {
        if station.is_some() {
            notices.push("dead-fuel moistures held as given (--dead-moisture fixed): the stream's temperatures, humidities, cloud and rain are not used".into());
        }
        return Ok(None);
    }
    let Some(station) = station else { return Ok(None) };
    let every = check_range(
        "--moisture-every-min",
        a.moisture_every_min.unwrap_or(DEFAULT_MOISTURE_EVERY_MIN),
        0.5,
        60.0,
        "min",
    )?;
    let latitude = match a.latitude_deg {
        Some(l) => check_range("--latitude-deg", l, -90.0, 90.0, "degrees")?,
        None => match land.header_latitude_deg {
            Some(l) if (-90.0..=90.0).contains(&l) => l,
            _ => {
                let g = &land.grid;
                let centre = (0.5 * (g.x_min_m + g.x_max_m()), 0.5 * (g.y_min_m + g.y_max_m()));
                match land.crs.as_ref().and_then(|c| c.to_wgs84(centre.0, centre.1).ok()) {
                    Some((_, lat)) => lat,
                    None => {
                        return Err(Error::usage(
                            "--latitude-deg",
                            "the landscape gives no latitude (no .lcp header, no CRS) for the sun in dead-fuel moisture conditioning: give --latitude-deg (or hold the moistures as given: --dead-moisture fixed, or no station stream)",
                        ))
                    }
                }
            }
        },
    };
    Ok(Some((station, latitude, every)))
}

/// What the outputs say of conditioned moistures (`summary.json` → `dead_moisture`), with the
/// notices of a run that conditions.
pub fn conditioning_facts(
    c: &firefront::conditioning::ConditionedMoisture,
    station: &firefront::weather::StationWeather,
    latitude: f64,
    every: f64,
    notices: &mut Vec<String>,
) -> Value {
    notices.push(format!(
        "dead-fuel moistures conditioned through the weather from {:.0} min (Nelson's sticks, as FARSITE): {} site class(es), {} moisture set(s), latitude {latitude:.2}°, taken anew every {every} min",
        c.start_min,
        c.sites.len(),
        c.sets()
    ));
    if c.skipped_steps > 0 {
        notices.push(format!(
            "dead-fuel moisture conditioning: {} stick step(s) had weather outside Nelson's model (humidity under 0.1 %, air under −40 or over 50 °C at a site) and held their moisture, as FARSITE's do",
            c.skipped_steps
        ));
    }
    json!({
        "conditioned": true,
        "from_min": c.start_min,
        "site_classes": c.sites.len(),
        "moisture_sets": c.sets(),
        "latitude_deg": latitude,
        "every_min": every,
        "skipped_stick_steps": c.skipped_steps,
        "station_elevation_m": if station.elevation_m.is_finite() { Some(station.elevation_m) } else { None },
    })
}

/// The dead moistures conditioned through the stream's station weather, if they are to be
/// ([`conditioning_plan`]), with the facts the summary reports.
/// `other`: the codes fires burn beside the map's (an ensemble's fuel swaps).
#[allow(clippy::too_many_arguments)]
pub fn conditioned_moisture(
    a: &ConditioningFlags,
    land: &Landscape,
    other: firefront::conditioning::OtherCodes<'_>,
    weather: &Weather,
    moist: &MoistureTable,
    burnable: impl Fn(u16) -> bool,
    minutes: f64,
    notices: &mut Vec<String>,
) -> Result<Option<(firefront::conditioning::ConditionedMoisture, f64, Value)>> {
    let Some((station, latitude, every)) = conditioning_plan(a, land, weather, notices)? else { return Ok(None) };
    let c = firefront::conditioning::ConditionedMoisture::condition_with(
        land, other, station, latitude, moist, burnable, minutes,
    )
    .map_err(|m| Error::usage("--dead-moisture", m))?;
    let facts = conditioning_facts(&c, station, latitude, every, notices);
    Ok(Some((c, every, facts)))
}

/// The most rows of `dead_moisture.csv` (beyond, it keeps every n-th hour).
const MAX_MOISTURE_ROWS: usize = 1_000_000;

/// The conditioned moistures hour by hour, per site class and set of initial moistures (the fuel
/// models of a set, space-separated, share its values), CSV.
pub fn dead_moisture_csv(
    c: &firefront::conditioning::ConditionedMoisture,
    minutes: f64,
    clock: impl Fn(f64) -> Option<String>,
) -> String {
    let sets = c.initial_sets();
    let mut out = String::from(
        "t_min,clock,site,elevation_m,slope_deg,aspect_deg,canopy_cover_pct,fuel_models,initial_m1h_pct,initial_m10h_pct,initial_m100h_pct,m1h_pct,m10h_pct,m100h_pct\n",
    );
    let hours = (minutes / 60.0).ceil() as usize;
    let per_hour = (c.sites.len() * sets.len()).max(1);
    let every = (per_hour * (hours + 1)).div_ceil(MAX_MOISTURE_ROWS).max(1);
    let mut times: Vec<f64> = (0..=hours).step_by(every).map(|h| (h as f64 * 60.0).min(minutes)).collect();
    times.dedup();
    if times.last() != Some(&minutes) {
        times.push(minutes);
    }
    let codes: Vec<String> =
        sets.iter().map(|(_, codes)| codes.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(" ")).collect();
    for t in times {
        let clock = clock(t).unwrap_or_default();
        for (k, site) in c.sites.iter().enumerate() {
            for (set, (initial, _)) in sets.iter().enumerate() {
                let [m1, m10, m100] = c.dead_pct_of_set(set, k as u32, t);
                out.push_str(&format!(
                    "{t},{clock},{k},{:.1},{},{},{},{},{:.4},{:.4},{:.4},{m1:.4},{m10:.4},{m100:.4}\n",
                    site.elevation_m,
                    site.slope_deg,
                    site.aspect_deg,
                    site.canopy_cover_pct,
                    codes[set],
                    initial[0],
                    initial[1],
                    initial[2]
                ));
            }
        }
    }
    out
}

/// The longest step when `--dt-s` is not given, s.
const DEFAULT_DT_MAX_S: f64 = 600.0;

/// Wind and moistures used when none are given (and said so on stderr): a moderate dry day.
const DEFAULT_WIND_20FT_M_PER_S: f64 = 4.5;
const DEFAULT_WIND_FROM_DEG: f64 = 225.0;
const DEFAULT_MOISTURE: FuelMoisture =
    FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 60.0, woody_pct: 90.0 };

/// The paper's flags that make no sense beside `--landscape`.
pub struct PaperFlags {
    pub ros: bool,
    pub wind_speed: bool,
    pub wind_toward: bool,
    pub scenario: bool,
}

/// Everything else `spread` takes that a landscape run uses too.
pub struct CommonFlags {
    pub minutes: Option<f64>,
    pub dt_s: Option<f64>,
    pub omega_m: Option<f64>,
    pub snapshot_every_min: Option<f64>,
    pub ignition_x_m: Option<f64>,
    pub ignition_y_m: Option<f64>,
    pub ignition_radius_m: Option<f64>,
    pub ignition_vertices: Option<usize>,
    pub out: PathBuf,
}

fn check_range(flag: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<f64> {
    if !(v >= lo && v <= hi) {
        return Err(Error::usage(flag, format!("expected a number in [{lo}, {hi}] {unit}, got {v}")));
    }
    Ok(v)
}

pub fn weather(a: &LandscapeArgs) -> Result<(Weather, bool, Vec<String>)> {
    let mut notices = Vec::new();
    if a.wind_20ft_m_s.is_some() && a.wind_midflame_m_s.is_some() {
        return Err(Error::usage("--wind-20ft-m-s", "give either --wind-20ft-m-s or --wind-midflame-m-s, not both"));
    }
    if let Some(w) = &a.inline_weather {
        // from `--farsite-input`'s RAWS rows (the wind flags then were not given)
        return Ok((w.clone(), false, notices));
    }
    if let Some(path) = &a.weather {
        for (given, flag) in [
            (a.wind_20ft_m_s.is_some(), "--wind-20ft-m-s"),
            (a.wind_midflame_m_s.is_some(), "--wind-midflame-m-s"),
            (a.wind_from_deg.is_some(), "--wind-from-deg"),
        ] {
            if given {
                return Err(Error::usage(flag, "the wind comes from --weather; give one or the other"));
            }
        }
        let mut w = firefront::weather::read_weather(path, a.start.as_deref())?;
        if let Some(wtr) = &a.daily_weather {
            with_daily_weather(&mut w, wtr, a.start.as_deref(), &mut notices)?;
        }
        return Ok((w, false, notices));
    }
    let from = match a.wind_from_deg {
        Some(d) => check_range("--wind-from-deg", d, -360.0, 720.0, "degrees")?,
        None => DEFAULT_WIND_FROM_DEG,
    };
    let (speed, midflame) = match (a.wind_20ft_m_s, a.wind_midflame_m_s) {
        (Some(s), _) => (check_range("--wind-20ft-m-s", s, 0.0, 100.0, "m/s")?, false),
        (None, Some(s)) => (check_range("--wind-midflame-m-s", s, 0.0, 100.0, "m/s")?, true),
        (None, None) => {
            notices.push(format!(
                "no wind given: 20-ft wind {DEFAULT_WIND_20FT_M_PER_S} m/s from {from}° (set --wind-20ft-m-s and --wind-from-deg, or --weather)"
            ));
            (DEFAULT_WIND_20FT_M_PER_S, false)
        }
    };
    let mut w = Weather::constant(speed, from);
    // a steady wind has no stream to check `--start` against: check it here
    firefront::weather::parse_start(a.start.as_deref())?;
    w.clock_start = a.start.clone();
    Ok((w, midflame, notices))
}

fn moisture(a: &LandscapeArgs, land: &Landscape) -> Result<(MoistureTable, Vec<String>)> {
    let singles = [a.m1h, a.m10h, a.m100h, a.mherb, a.mwoody];
    let any_single = singles.iter().any(|v| v.is_some());
    let ways = [a.fuel_moisture.is_some(), a.fms.is_some(), any_single].iter().filter(|&&b| b).count();
    if ways > 1 {
        return Err(Error::usage(
            "--fuel-moisture",
            "give the moistures one way: --fuel-moisture, --fms, or the single flags --m1h … --mwoody",
        ));
    }
    if let Some(s) = &a.fuel_moisture {
        let m = parse_fuel_moisture(s).map_err(|e| Error::usage("--fuel-moisture", e))?;
        return Ok((MoistureTable::uniform(m), Vec::new()));
    }
    if let Some((t, path)) = &a.inline_moisture {
        t.require_covers(path, land.fuel_model.iter().copied())?;
        return Ok((t.table.clone(), Vec::new()));
    }
    if let Some(path) = &a.fms {
        let t = read_fms(path)?;
        t.require_covers(path, land.fuel_model.iter().copied())?;
        return Ok((t.table, Vec::new()));
    }
    if any_single {
        let names = ["--m1h", "--m10h", "--m100h", "--mherb", "--mwoody"];
        if let Some(k) = singles.iter().position(|v| v.is_none()) {
            return Err(Error::usage(names[k], "give all five moistures (--m1h --m10h --m100h --mherb --mwoody)"));
        }
        let v: Vec<f64> = singles.iter().map(|v| v.unwrap_or(0.0)).collect();
        let m = FuelMoisture { m1h_pct: v[0], m10h_pct: v[1], m100h_pct: v[2], herb_pct: v[3], woody_pct: v[4] };
        check_moisture(&m).map_err(|e| Error::usage("--m1h", e))?;
        return Ok((MoistureTable::uniform(m), Vec::new()));
    }
    Ok((
        MoistureTable::uniform(DEFAULT_MOISTURE),
        vec!["no fuel moistures given: 6,7,8,60,90 % (1h,10h,100h,herb,woody; set --fuel-moisture or --fms)".into()],
    ))
}

/// The ignition rings: from `--ignition`, or a small circle at `--ignition-x-m/-y-m`, or at the
/// burnable cell nearest the landscape's centre.
fn ignitions(
    a: &LandscapeArgs,
    c: &CommonFlags,
    land: &Landscape,
    model: &LandscapeFire,
    notices: &mut Vec<String>,
) -> Result<Vec<Vec<Point>>> {
    let radius = check_range("--ignition-radius-m", c.ignition_radius_m.unwrap_or(2.0), 0.01, 1000.0, "m")?;
    let vertices = c.ignition_vertices.unwrap_or(16);
    if !(3..=firefront::limits::MAX_IGNITION_VERTICES).contains(&vertices) {
        return Err(Error::usage(
            "--ignition-vertices",
            format!("expected an integer in [3, {}]", firefront::limits::MAX_IGNITION_VERTICES),
        ));
    }
    let g = land.grid;
    let inside = |p: Point| g.index(p.x, p.y).is_some();
    if let Some(path) = &a.ignition {
        if c.ignition_x_m.is_some() || c.ignition_y_m.is_some() {
            return Err(Error::usage("--ignition", "give --ignition or --ignition-x-m/--ignition-y-m, not both"));
        }
        let f = read_on_landscape(path, land)?;
        notices.extend(f.notices.iter().cloned());
        let mut rings: Vec<Vec<Point>> = f.rings.into_iter().map(|(_, r)| r).collect();
        rings.extend(f.points.iter().map(|&(_, p)| regular_polygon(p, radius, vertices)));
        let outside: Vec<String> = rings
            .iter()
            .filter(|r| !r.iter().any(|&p| inside(p)))
            .take(3)
            .map(|r| format!("({:.1}, {:.1})", r[0].x, r[0].y))
            .collect();
        if rings.is_empty() {
            return Err(Error::Invalid {
                path: path.display().to_string(),
                problems: vec!["no ignition point or polygon in the file".into()],
            });
        }
        if !outside.is_empty() {
            return Err(Error::Invalid {
                path: path.display().to_string(),
                problems: vec![format!(
                    "ignition(s) outside the landscape (x {}..{}, y {}..{}): {}",
                    g.x_min_m,
                    g.x_max_m(),
                    g.y_min_m,
                    g.y_max_m(),
                    outside.join(", ")
                )],
            });
        }
        return Ok(rings);
    }
    let p = match (c.ignition_x_m, c.ignition_y_m) {
        (Some(x), Some(y)) => {
            let p = pt(x, y);
            if !x.is_finite() || !y.is_finite() || !inside(p) {
                return Err(Error::usage(
                    "--ignition-x-m/--ignition-y-m",
                    format!(
                        "({x}, {y}) is not on the landscape (x {}..{}, y {}..{}, its CRS's metres)",
                        g.x_min_m,
                        g.x_max_m(),
                        g.y_min_m,
                        g.y_max_m()
                    ),
                ));
            }
            p
        }
        (None, None) if land.source == "demo" => {
            let (dx, dy) = firefront::landscape::demo::DEMO_IGNITION_M;
            let p = pt(g.x_min_m + dx, g.y_min_m + dy);
            notices.push(format!("no ignition given: the demo's, at ({:.1}, {:.1}), south-west of its lake", p.x, p.y));
            p
        }
        (None, None) => {
            let p = nearest_burnable_to_centre(land, model).ok_or_else(|| Error::Invalid {
                path: land.source.clone(),
                problems: vec!["no burnable cell on the landscape".into()],
            })?;
            notices
                .push(format!("no ignition given: at ({:.1}, {:.1}), the burnable cell nearest the centre", p.x, p.y));
            p
        }
        _ => return Err(Error::usage("--ignition-x-m/--ignition-y-m", "give both coordinates")),
    };
    if let Some(i) = g.index(p.x, p.y) {
        if !model.burnable(i) {
            let why = if model.fuel_burnable(land.fuel_model[i]) {
                "inside a barrier".to_string()
            } else {
                format!("on non-burnable ground (fuel code {})", land.fuel_model[i])
            };
            return Err(Error::usage("--ignition-x-m/--ignition-y-m", format!("({:.1}, {:.1}) is {why}", p.x, p.y)));
        }
    }
    Ok(vec![regular_polygon(p, radius, vertices)])
}

/// An ignition or barrier file in the landscape's coordinates (GeoJSON's WGS84 through its CRS).
pub fn read_on_landscape(path: &std::path::Path, land: &Landscape) -> Result<firefront::vector_input::VectorFeatures> {
    firefront::vector_input::read_vector_file(path, |lon, lat| match &land.crs {
        Some(crs) => crs.from_wgs84(lon, lat),
        None => Err("the landscape has no CRS, so WGS84 coordinates cannot be placed on it".into()),
    })
}

fn nearest_burnable_to_centre(land: &Landscape, model: &LandscapeFire) -> Option<Point> {
    let g = land.grid;
    let (cc, cr) = (g.ncols / 2, g.nrows / 2);
    (0..g.len())
        .filter(|&i| model.burnable(i))
        .min_by_key(|&i| {
            let (c, r) = g.col_row(i);
            let (dc, dr) = (c as i64 - cc as i64, r as i64 - cr as i64);
            (dc * dc + dr * dr, i)
        })
        .map(|i| {
            let (c, r) = g.col_row(i);
            let (x, y) = g.centre(c, r);
            pt(x, y)
        })
}

// Long by design: the inputs in --help order, the run, then its files; a straight sequence.
pub fn run(
    a: &LandscapeArgs,
    c: &CommonFlags,
    paper: &PaperFlags,
    custom_models: &[firefront::behave::fuel_models::FuelModel],
) -> Result<()> {
    for (given, flag) in [
        (paper.ros, "--ros"),
        (paper.wind_speed, "--wind-speed"),
        (paper.wind_toward, "--wind-toward-deg"),
        (paper.scenario, "--scenario"),
    ] {
        if given {
            return Err(Error::usage(
                format!("{flag} and --landscape"),
                "the paper's fields do not apply on a landscape: give the wind as --wind-20ft-m-s (or --wind-midflame-m-s) with --wind-from-deg, or --weather",
            ));
        }
    }
    let spec = a.landscape.as_deref().unwrap_or("demo");
    let land = Landscape::open(spec)?;
    land.require_known_fuels(&custom_models.iter().map(|m| m.number).collect::<Vec<_>>())?;
    let mut notices: Vec<String> = land.notices.clone();
    let (weather, midflame, wn) = weather(a)?;
    notices.extend(wn);
    let gridded = match &a.wind_grids {
        Some(p) => Some(firefront::weather::gridded::read_wind_grids(p, a.start.as_deref())?),
        None => None,
    };
    let (moist, mn) = moisture(a, &land)?;
    notices.extend(mn);
    let cell = land.grid.cell_m;
    let minutes =
        check_range("--minutes", c.minutes.unwrap_or(120.0), 1e-3, firefront::limits::MAX_DURATION_MIN, "min")?;
    let dt_max_s = check_range("--dt-s", c.dt_s.unwrap_or(DEFAULT_DT_MAX_S), 0.01, firefront::limits::MAX_DT_S, "s")?;
    // Vertices and steps finer than a tenth of a cell add nothing (fuels, terrain and wind are
    // constant within a cell) and would let a run grow without end: the floors below.
    let tenth = (cell / 10.0).max(firefront::limits::MIN_OMEGA_M);
    let omega = check_range("--omega-m", c.omega_m.unwrap_or(cell), tenth, 1e5, "m (at least a tenth of the cell)")?;
    let max_spacing = check_range(
        "--max-spacing-m",
        a.max_spacing_m.unwrap_or(2.0 * cell),
        (omega / 2.0).max(tenth),
        1e6,
        "m (at least Ω/2 and a tenth of the cell)",
    )?;
    let dres = check_range(
        "--distance-resolution-m",
        a.distance_resolution_m.unwrap_or(cell),
        tenth,
        1e5,
        "m (at least a tenth of the cell)",
    )?;
    let every = check_range("--snapshot-every-min", c.snapshot_every_min.unwrap_or(60.0), 1e-3, 1e6, "min")?;
    if minutes / every > firefront::limits::MAX_SNAPSHOTS {
        return Err(Error::usage(
            "--snapshot-every-min",
            format!("{minutes} min / {every} min is over {} snapshots", firefront::limits::MAX_SNAPSHOTS),
        ));
    }
    if minutes * 60.0 / dt_max_s > firefront::limits::MAX_STEPS {
        return Err(Error::usage(
            "--dt-s",
            format!("{minutes} min in steps of {dt_max_s} s is over {} steps", firefront::limits::MAX_STEPS),
        ));
    }
    let waf = match a.waf {
        Some(w) => Some(check_range("--waf", w, 0.01, 1.0, "")?),
        None => None,
    };
    let foliar = check_range("--foliar-moisture-pct", a.foliar_moisture_pct.unwrap_or(100.0), 30.0, 300.0, "%")?;
    let opt = LandscapeOptions {
        waf,
        wind_is_midflame: midflame,
        crown_method: a.crown_method.map(CrownMethodArg::method).unwrap_or_default(),
        foliar_moisture_pct: foliar,
        ..Default::default()
    };
    let mut model = LandscapeFire::new(&land, &weather, &moist, opt).with_custom_models(custom_models);
    if let Some(g) = &gridded {
        model = model.with_gridded_wind(g);
    }
    let conditioned = {
        let burnable = |code: u16| model.fuel_burnable(code);
        conditioned_moisture(
            &ConditioningFlags::of(a),
            &land,
            Default::default(),
            &weather,
            &moist,
            burnable,
            minutes,
            &mut notices,
        )?
    };
    if let Some((c, every, _)) = &conditioned {
        model = model.with_conditioned_moisture(c, *every);
    }
    if let Some(path) = &a.barriers {
        let f = read_on_landscape(path, &land)?;
        let rings: Vec<Vec<Point>> = f.rings.iter().map(|(_, r)| r.clone()).collect();
        let cells = barrier_cells(&land.grid, &f.lines, &rings);
        notices.push(format!("barriers: {} cells made non-burnable", cells.len()));
        model.block_cells(cells);
    }
    let rings = ignitions(a, c, &land, &model, &mut notices)?;
    for n in &notices {
        eprintln!("notice: {n}");
    }

    let out = prepare_out_dir(&c.out, "--out")?;
    let staged = firefront::staged::Staged::new(&out)?;
    let dir = staged.dir().to_path_buf();
    let g = land.grid;
    let params = FrontsParams {
        rediscretise: RediscretiseParams { omega_m: omega, merge_fraction: 0.1 },
        bounds: Aabb::new(pt(g.x_min_m, g.y_min_m), pt(g.x_max_m(), g.y_max_m())),
        max_spacing_m: max_spacing,
        islands: Islands::Keep { min_area_m2: 2.0 * cell * cell },
    };
    let (limit, _) = firefront::budget::budget();
    let max_vertices = limit as f64 / firefront::mission::closed_loop::RING_VERTEX_BYTES;
    let schedule =
        FrontsSchedule { minutes, snapshot_every_min: every, dt_max_s, distance_resolution_m: dres, max_vertices };
    let start = Instant::now();
    let mut arrival = ArrivalGrid::new(g);
    let fronts = Fronts::from_rings(&rings, 0.0);
    arrival.record(&fronts);
    let burn = a.burn_periods_min.clone().map(BurnPeriods::new);
    let moisture_every = conditioned.as_ref().map(|(_, every, _)| *every);
    let breaks = |t: f64| {
        earliest(
            earliest(
                next_weather_change_min(&weather, gridded.as_ref(), t),
                burn.as_ref().and_then(|b| b.next_edge_after(t)),
            ),
            moisture_every.map(|every| moisture_slot_end(every, t)),
        )
    };
    let run = match &burn {
        // FARSITE's burn periods: the fire holds outside them
        Some(periods) => simulate_fronts(
            fronts,
            &mut WithinBurnPeriods { model: &mut model, periods },
            &params,
            &schedule,
            breaks,
            |after| arrival.record(after),
        ),
        None => simulate_fronts(fronts, &mut model, &params, &schedule, breaks, |after| arrival.record(after)),
    };
    if let Some(v) = run.outgrown {
        return Err(super::spread::outgrown_error(v, run.fronts.t_min, limit));
    }
    let sim_s = start.elapsed().as_secs_f64();
    let rasters = behaviour_rasters(&mut model, &arrival);
    let rasters_s = start.elapsed().as_secs_f64() - sim_s;

    write_atomic(
        &dir.join("perimeters.csv"),
        perimeters::fronts_csv(&run.snapshots, |t| weather.clock_at(t), "spread").as_bytes(),
    )?;
    let crs = land.crs.as_ref();
    match crs {
        Some(crs) => {
            let features: Vec<Value> = run.snapshots.iter().map(|f| {
                    let props = json!({ "t_min": f.t_min, "clock": weather.clock_at(f.t_min), "role": "spread", "area_m2": f.area_m2() });
                    geojson::multipolygon_feature(crs, &f.polygons, props)
                }).collect();
            write_atomic(
                &dir.join("perimeters.geojson"),
                serde_json::to_string(&geojson::collection(features)).expect("json").as_bytes(),
            )?;
        }
        None => eprintln!("notice: the landscape has no CRS: perimeters.geojson (WGS84) skipped; perimeters.csv and the rasters are in the file's coordinates"),
    }
    let tif = |name: &str, values: &[f32]| -> Result<()> {
        // unburned cells (NaN) are the file's NODATA
        let cells: Vec<f32> = values.iter().map(|&v| if v.is_nan() { -9999.0 } else { v }).collect();
        let bytes = firefront::output::geotiff::try_geotiff_f32(&g, &cells, -9999.0, crs).map_err(Error::Runtime)?;
        write_atomic(&dir.join(name), &bytes)
    };
    if let Some((c, _, _)) = &conditioned {
        let csv = dead_moisture_csv(c, minutes, |t| weather.clock_at(t));
        write_atomic(&dir.join("dead_moisture.csv"), csv.as_bytes())?;
        // FARSITE's moisture maps at the end of the run (its output type 4), NODATA where
        // nothing burns
        for (k, name) in [(0, "dead_moisture_1h_pct.tif"), (1, "dead_moisture_10h_pct.tif")] {
            let cells: Vec<f32> = (0..land.fuel_model.len())
                .map(|i| {
                    let code = land.fuel_model[i];
                    if model.fuel_burnable(code) {
                        c.dead_pct(code, c.site_of(i), run.fronts.t_min)[k] as f32
                    } else {
                        f32::NAN
                    }
                })
                .collect();
            tif(name, &cells)?;
        }
    }
    tif("arrival_time_min.tif", &arrival.t_min())?;
    tif("rate_of_spread_m_per_min.tif", &rasters.ros_m_per_min)?;
    tif("fireline_intensity_kw_per_m.tif", &rasters.fireline_intensity_kw_per_m)?;
    tif("flame_length_m.tif", &rasters.flame_length_m)?;
    let activity = firefront::output::geotiff::try_geotiff_u8(&g, &rasters.crown_fire_activity, None, crs)
        .map_err(Error::Runtime)?;
    write_atomic(&dir.join("crown_fire_activity.tif"), &activity)?;
    let f = &run.fronts;
    let counts = |k: u8| rasters.crown_fire_activity.iter().filter(|&&v| v == k).count();
    let summary = json!({
        "t_min": f.t_min,
        "clock": weather.clock_at(f.t_min),
        "area_m2": f.area_m2(),
        "perimeter_m": f.perimeter_m(),
        "polygons": f.polygons.len(),
        "holes": f.polygons.iter().map(|p| p.holes.len()).sum::<usize>(),
        "vertices": f.vertex_count(),
        "steps": run.steps,
        "simulation_s": sim_s,
        "rasters_s": rasters_s,
        "landscape": land.source,
        "crs": crs.map(|c| c.name.clone()),
        "cell_m": cell,
        "burned_cells": arrival.burned_cells(),
        "crown_fire_cells": { "surface": counts(1), "passive": counts(2), "active": counts(3) },
        "omega_m": omega,
        "max_spacing_m": max_spacing,
        "distance_resolution_m": dres,
        "dt_max_s": dt_max_s,
        "dead_moisture": conditioned.as_ref().map_or(json!({ "conditioned": false }), |(_, _, facts)| facts.clone()),
    });
    write_atomic(&dir.join("summary.json"), serde_json::to_string_pretty(&summary).expect("json").as_bytes())?;
    staged.commit()?;
    println!(
        "spread: {:.0} min on {} in {} steps ({:.3} s simulation, {:.3} s rasters): {} fire(s), {} island(s), area {:.3} km², {} vertices\nwrote {}/perimeters.csv{}, arrival_time_min.tif, rate_of_spread_m_per_min.tif, fireline_intensity_kw_per_m.tif, flame_length_m.tif, crown_fire_activity.tif{}, summary.json",
        f.t_min,
        land.source,
        run.steps,
        sim_s,
        rasters_s,
        f.polygons.len(),
        f.polygons.iter().map(|p| p.holes.len()).sum::<usize>(),
        f.area_m2() / 1e6,
        f.vertex_count(),
        out.display(),
        if crs.is_some() { ", perimeters.geojson" } else { "" },
        if conditioned.is_some() { ", dead_moisture.csv, dead_moisture_1h_pct.tif, dead_moisture_10h_pct.tif" } else { "" },
    );
    Ok(())
}
