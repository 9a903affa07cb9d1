//! What `forecast --landscape` takes from files: a weather stream (and winds on grids) that the
//! members perturb, an ignition, barriers, and FARSITE's inputs and command files, read with the
//! rules `spread --landscape` has for them (a flag given wins; `docs/farsite-comparison.md`).

use super::forecast::ForecastArgs;
use super::forecast_landscape::{burnable_code, ignition_point, LandscapeRunArgs};
use super::spread_landscape::{
    apply_farsite_command, apply_farsite_inputs, read_on_landscape, CommonFlags, LandscapeArgs,
};
use firefront::behave::fuel_models::FuelModel;
use firefront::geometry::ring::regular_polygon;
use firefront::landscape::barriers::barrier_cells;
use firefront::landscape::Landscape;
use firefront::math::Point;
use firefront::weather::gridded::GriddedWind;
use firefront::weather::{FmsTable, Weather};
use firefront::{Error, Result};
use std::path::PathBuf;

/// The files a forecast on a landscape takes beside the flags of [`LandscapeRunArgs`] (`monitor
/// --landscape` has its own `--weather` and `--wind-grids`, for its true wind).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct LandscapeFileArgs {
    /// Weather stream the members perturb, period by period: CSV `t_min,wind_20ft_m_per_s,
    /// wind_from_deg` (optionally the five moistures per period, which then hold for every fuel
    /// model) or with a `time` column, FARSITE `.wnd`, a `.wxs`. Not with the wind flags.
    #[arg(long = "weather", help_heading = "Landscape")]
    pub weather: Option<PathBuf>,
    /// Winds on grids (WindNinja): CSV `t_min,speed_file,direction_file` or FARSITE's `.atm`;
    /// 20-ft speeds and FROM directions where they cover the landscape, the stream's or the
    /// steady wind elsewhere.
    #[arg(long = "wind-grids", help_heading = "Landscape")]
    pub wind_grids: Option<PathBuf>,
    /// Clock time of ignition (ISO 8601, e.g. 2026-07-14T13:00): a stream in clock times is read
    /// from it (default: its first time), and outputs carry clock times (`spread`'s and
    /// `monitor`'s `--start`; here `--start` chooses a continuation's start).
    #[arg(long = "clock-start", help_heading = "Landscape")]
    pub clock_start: Option<String>,
    /// Ignition: points and polygons (CSV `x_m,y_m[,fire]`, GeoJSON in WGS84, a shapefile), one
    /// fire each: every member carries them all, and a member's fires merge where they meet.
    #[arg(long = "ignition", help_heading = "Landscape")]
    pub ignition: Option<PathBuf>,
    /// Barriers (fuel breaks, roads, rivers): GeoJSON or shapefile lines or polygons, or CSV
    /// rings; the cells they cross do not burn.
    #[arg(long = "barriers", help_heading = "Landscape")]
    pub barriers: Option<PathBuf>,
    /// FARSITE's or FlamMap's inputs file (`.input`): its run length (the horizon), fuel
    /// moistures, weather, foliar moisture, crown fire method, custom fuel models, burn periods,
    /// ignition and barrier files (a flag given wins). Its time step and resolutions are not
    /// used: an ensemble's step is set by its fastest member, its vertex spacing by the cell.
    #[arg(long = "farsite-input", help_heading = "Landscape")]
    pub farsite_input: Option<PathBuf>,
    /// A `TestFARSITE` command file of one run (`LCP INPUTS IGNITION BARRIER OUTBASE OUTTYPE`):
    /// its landscape, inputs file, ignition and barrier (the outputs go to --out).
    #[arg(long = "farsite-command", help_heading = "Landscape")]
    pub farsite_command: Option<PathBuf>,
}

impl LandscapeFileArgs {
    /// The first of these flags given (for a forecast that is not on a landscape).
    pub fn first_given(&self) -> Option<&'static str> {
        [
            (self.weather.is_some(), "--weather"),
            (self.wind_grids.is_some(), "--wind-grids"),
            (self.clock_start.is_some(), "--clock-start"),
            (self.ignition.is_some(), "--ignition"),
            (self.barriers.is_some(), "--barriers"),
            (self.farsite_input.is_some(), "--farsite-input"),
            (self.farsite_command.is_some(), "--farsite-command"),
        ]
        .into_iter()
        .find_map(|(given, flag)| given.then_some(flag))
    }
}

/// A forecast's landscape inputs with the files resolved: the inputs file's values under the
/// flags, the command file's landscape, ignition and barrier.
pub struct ResolvedInputs {
    /// The landscape to open (`--landscape`, or the command file's).
    pub landscape: String,
    /// The weather and moisture flags, with an inputs file's constant wind, `.fms`, foliar
    /// moisture and crown method filled in where no flag was given.
    pub run: LandscapeRunArgs,
    /// `--horizon-min`, or the inputs file's run length.
    pub horizon_min: Option<f64>,
    /// The weather stream (`--weather`, or the inputs file's).
    pub stream: Option<(Weather, String)>,
    pub wind_grids: Option<PathBuf>,
    pub clock_start: Option<String>,
    /// The inputs file's `FUEL_MOISTURES_DATA` rows, and the file.
    pub inline_moisture: Option<(FmsTable, PathBuf)>,
    pub ignition: Option<PathBuf>,
    pub barriers: Option<PathBuf>,
    pub burn_periods_min: Option<Vec<(f64, f64)>>,
    pub custom_fuels: Vec<FuelModel>,
}

impl ResolvedInputs {
    /// The custom fuel models' numbers.
    pub fn custom_codes(&self) -> Vec<u16> {
        self.custom_fuels.iter().map(|m| m.number).collect()
    }
}

/// The files a run names beside the flags of [`LandscapeRunArgs`], for [`carry`].
#[derive(Default)]
pub struct CarriedFiles {
    pub landscape: Option<String>,
    pub weather: Option<PathBuf>,
    pub start: Option<String>,
    pub wind_grids: Option<PathBuf>,
    pub ignition: Option<PathBuf>,
    pub barriers: Option<PathBuf>,
    pub farsite_input: Option<PathBuf>,
    pub farsite_command: Option<PathBuf>,
}

/// `spread`'s flags carrying a forecast's or a loop's (`run`, `files`, the run's length
/// `minutes` when given), with a FARSITE command file's landscape, inputs file, ignition and
/// barrier under them: what [`apply_farsite_inputs`] then fills with spread's rules.
pub fn carry(
    run: &LandscapeRunArgs,
    files: CarriedFiles,
    minutes: Option<f64>,
) -> Result<(LandscapeArgs, CommonFlags)> {
    let r = run;
    let mut la = LandscapeArgs {
        landscape: files.landscape,
        weather: files.weather,
        start: files.start,
        wind_grids: files.wind_grids,
        wind_20ft_m_s: r.wind_20ft_m_s,
        wind_midflame_m_s: r.wind_midflame_m_s,
        wind_from_deg: r.wind_from_deg,
        fuel_moisture: r.fuel_moisture.clone(),
        fms: r.fms.clone(),
        ignition: files.ignition,
        barriers: files.barriers,
        waf: r.waf,
        crown_method: r.crown_method,
        foliar_moisture_pct: r.foliar_moisture_pct,
        farsite_input: files.farsite_input,
        farsite_command: files.farsite_command.clone(),
        dead_moisture: r.dead_moisture,
        latitude_deg: r.latitude_deg,
        ..Default::default()
    };
    let ignition_point_given = r.ignition_x_m.is_some() || r.ignition_y_m.is_some();
    if let Some(path) = &files.farsite_command {
        apply_farsite_command(path, &mut la, ignition_point_given)?;
    }
    let c = CommonFlags {
        minutes,
        dt_s: None,
        omega_m: None,
        snapshot_every_min: None,
        ignition_x_m: r.ignition_x_m,
        ignition_y_m: r.ignition_y_m,
        ignition_radius_m: None,
        ignition_vertices: None,
        out: PathBuf::new(),
    };
    Ok((la, c))
}

/// An inputs file's FlamMap wind, `.fms`, foliar moisture and crown method, from the carrier
/// back into the run's flags.
pub fn take_back(run: &mut LandscapeRunArgs, la: &LandscapeArgs) {
    run.wind_20ft_m_s = la.wind_20ft_m_s;
    run.wind_from_deg = la.wind_from_deg;
    run.fms = la.fms.clone();
    run.crown_method = la.crown_method;
    run.foliar_moisture_pct = la.foliar_moisture_pct;
}

/// Resolve the files of a forecast on a landscape (their notices printed). The readers name a
/// bad clock time `--start`, spread's flag: here it is `--clock-start`.
pub fn resolve(a: &ForecastArgs) -> Result<ResolvedInputs> {
    resolve_files(a).map_err(|e| match e {
        Error::Usage { flag, message } if flag == "--start" => Error::Usage { flag: "--clock-start".into(), message },
        e => e,
    })
}

fn resolve_files(a: &ForecastArgs) -> Result<ResolvedInputs> {
    let f = &a.land_files;
    let r = &a.land;
    let files = CarriedFiles {
        landscape: a.landscape.clone(),
        weather: f.weather.clone(),
        start: f.clock_start.clone(),
        wind_grids: f.wind_grids.clone(),
        ignition: f.ignition.clone(),
        barriers: f.barriers.clone(),
        farsite_input: f.farsite_input.clone(),
        farsite_command: f.farsite_command.clone(),
    };
    let (mut la, mut c) = carry(r, files, a.horizon_min)?;
    let custom_fuels = match la.farsite_input.clone() {
        Some(path) => {
            let custom = apply_farsite_inputs(&path, &mut la, &mut c, "--horizon-min")?;
            let unused: Vec<&str> = [
                (c.dt_s.is_some(), "FARSITE_TIMESTEP"),
                (c.snapshot_every_min.is_some(), "FARSITE_VISIBLE_TIMESTEP"),
                (la.distance_resolution_m.is_some(), "FARSITE_DISTANCE_RES"),
                (la.max_spacing_m.is_some(), "FARSITE_PERIMETER_RES"),
            ]
            .into_iter()
            .filter_map(|(given, key)| given.then_some(key))
            .collect();
            if !unused.is_empty() {
                eprintln!(
                    "notice: {}: not used by an ensemble forecast (its time step is set by its fastest member, its \
                     vertex spacing by the landscape's cell): {}",
                    path.display(),
                    unused.join(", ")
                );
            }
            custom
        }
        None => Vec::new(),
    };
    let mut run = r.clone();
    take_back(&mut run, &la);
    let stream = match (&la.inline_weather, &la.weather) {
        (None, None) => None,
        (inline, path) => {
            // (spread's reader: the wind flags beside --weather are refused there)
            let (w, _, _) = super::spread_landscape::weather(&la)?;
            let source = match (inline, path) {
                (Some(_), _) => la.farsite_input.as_ref().map(|p| p.display().to_string()).unwrap_or_default(),
                (None, Some(p)) => p.display().to_string(),
                (None, None) => String::new(),
            };
            for n in &w.notices {
                eprintln!("notice: {source}: {n}");
            }
            if w.periods.is_empty() {
                return Err(Error::Invalid { path: source, problems: vec!["no weather period".into()] });
            }
            Some((w, source))
        }
    };
    if stream.is_none() {
        firefront::weather::parse_start(la.start.as_deref())?;
    }
    let clock_start = stream.as_ref().and_then(|(w, _)| w.clock_start.clone()).or_else(|| la.start.clone());
    Ok(ResolvedInputs {
        landscape: la.landscape.clone().unwrap_or_else(|| "demo".into()),
        run,
        horizon_min: c.minutes,
        stream,
        wind_grids: la.wind_grids.clone(),
        clock_start,
        inline_moisture: la.inline_moisture.clone(),
        ignition: la.ignition.clone(),
        barriers: la.barriers.clone(),
        burn_periods_min: la.burn_periods_min.clone(),
        custom_fuels,
    })
}

/// The gridded winds of `--wind-grids` (20-ft winds: not with a midflame wind).
pub fn wind_grids(r: &ResolvedInputs, midflame: bool) -> Result<Option<GriddedWind>> {
    match &r.wind_grids {
        None => Ok(None),
        Some(_) if midflame => Err(Error::usage(
            "--wind-grids",
            "gridded winds are 20-ft winds: not with --wind-midflame-m-s (give --wind-20ft-m-s)",
        )),
        Some(path) => firefront::weather::gridded::read_wind_grids(path, r.clock_start.as_deref()).map(Some),
    }
}

/// Make the cells the barriers of `path` cross non-burnable (fuel code 99), said in `notices`;
/// the cells, sorted.
pub fn apply_barriers(
    path: Option<&std::path::Path>,
    land: &mut Landscape,
    notices: &mut Vec<String>,
) -> Result<Vec<usize>> {
    let Some(path) = path else { return Ok(Vec::new()) };
    let f = read_on_landscape(path, land)?;
    notices.extend(f.notices.iter().cloned());
    let rings: Vec<Vec<Point>> = f.rings.iter().map(|(_, r)| r.clone()).collect();
    let cells = barrier_cells(&land.grid, &f.lines, &rings);
    notices.push(format!("barriers: {} cells made non-burnable", cells.len()));
    for &i in &cells {
        land.fuel_model[i] = firefront::mission::landscape::NON_BURNABLE_BARRIER;
    }
    Ok(cells.into_iter().collect())
}

/// The members' start rings in the landscape's CRS (CCW), one per fire: `--ignition`'s points
/// (circles of `radius_m` with `vertices`) and polygons, else the point of the flags, the
/// demo's or the burnable cell nearest the centre; and the point, where the one fire is one.
pub fn start_rings(
    r: &ResolvedInputs,
    land: &Landscape,
    (radius_m, vertices): (f64, usize),
    notices: &mut Vec<String>,
) -> Result<(Vec<Vec<Point>>, Option<Point>)> {
    let custom = r.custom_codes();
    let Some(path) = &r.ignition else {
        let p = ignition_point(r.run.ignition_x_m, r.run.ignition_y_m, land, &custom, notices)?;
        return Ok((vec![regular_polygon(p, radius_m, vertices)], Some(p)));
    };
    if r.run.ignition_x_m.is_some() || r.run.ignition_y_m.is_some() {
        return Err(Error::usage("--ignition", "give --ignition or --ignition-x-m/--ignition-y-m, not both"));
    }
    let file = path.display().to_string();
    let f = read_on_landscape(path, land)?;
    notices.extend(f.notices.iter().cloned());
    if f.rings.len() + f.points.len() > MAX_FIRES {
        return Err(Error::Invalid {
            path: file,
            problems: vec![format!(
                "{} ignitions (points and polygons): an ensemble carries at most {MAX_FIRES} fires",
                f.rings.len() + f.points.len()
            )],
        });
    }
    let g = land.grid;
    let on_land = |p: Point| g.index(p.x, p.y).is_some();
    let off = |p: Point| Error::Invalid {
        path: file.clone(),
        problems: vec![format!(
            "the ignition's ({:.1}, {:.1}) is not on the landscape (x {}..{}, y {}..{}, its CRS's metres)",
            p.x,
            p.y,
            g.x_min_m,
            g.x_max_m(),
            g.y_min_m,
            g.y_max_m()
        )],
    };
    let mut fires = Vec::with_capacity(f.points.len() + f.rings.len());
    for &(_, p) in &f.points {
        let Some(i) = g.index(p.x, p.y) else { return Err(off(p)) };
        if !burnable_code(land.fuel_model[i], &custom) {
            return Err(Error::Invalid {
                path: file,
                problems: vec![format!(
                    "the ignition ({:.1}, {:.1}) is on non-burnable ground (fuel code {})",
                    p.x, p.y, land.fuel_model[i]
                )],
            });
        }
        fires.push(regular_polygon(p, radius_m, vertices));
    }
    for (_, mut ring) in f.rings {
        if let Some(&p) = ring.iter().find(|&&p| !on_land(p)) {
            return Err(off(p));
        }
        firefront::geometry::make_ccw(&mut ring);
        fires.push(ring);
    }
    if fires.is_empty() {
        return Err(Error::Invalid { path: file, problems: vec!["no ignition point or polygon".into()] });
    }
    let point = (fires.len() == 1 && f.points.len() == 1).then(|| f.points[0].1);
    Ok((fires, point))
}

/// Most fires a landscape ensemble starts from (each member carries them all).
pub use firefront::limits::MAX_FIRES;
