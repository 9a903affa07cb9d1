//! `firefront monitor --landscape FILE|demo`: the closed loop on a real landscape
//! ([`firefront::mission::landscape`]). The flags that set the landscape's weather are
//! `forecast --landscape`'s; coordinates of flags and outputs are the landscape's CRS.

use super::forecast_landscape::{check_range, ignition_point, off_landscape, open_for_kernel, LandscapeRunArgs};
use clap::Args;
use firefront::ensemble::landscape_forecast::LandscapeForecast;
use firefront::ensemble::speed_bound::fastest_head_m_per_min;
use firefront::math::Point;
use firefront::mission::landscape::{LandscapeSetup, LoopConditioning};
use firefront::scenario::Scenario;
use firefront::{Error, Result};

/// The start ring around the ignition point: radius, m, and vertices.
const IGNITION_RADIUS_M: f64 = 10.0;
const IGNITION_VERTICES: usize = 16;
/// Most fires an ignition file may start the loop with: the planner links every pair of fires
/// (their nearest waypoints) at each replan.
pub const MAX_LOOP_FIRES: usize = 64;
/// The depot's default offset from the ignition point, m east and north (the paper's
/// 1.5 km, 1.5 km).
const DEPOT_OFFSET_M: f64 = 1500.0;

#[derive(Debug, Clone, Args)]
pub struct LandscapeMonitorArgs {
    /// Run the loop on a landscape (`.lcp`, GeoTIFF, a directory of LANDFIRE layers, or `demo`)
    /// instead of the paper's fields: the fire spreads by Rothermel's surface fire on its fuels
    /// and terrain, the historical weather is a biased wind forecast (`--historical`), and the
    /// UAVs measure the perimeter and the wind. Coordinates of flags and outputs are the
    /// landscape's CRS. See docs/monitor-landscape.md.
    #[arg(long, help_heading = "Landscape")]
    pub landscape: Option<String>,
    #[command(flatten)]
    pub run: LandscapeRunArgs,
    /// σ of ln(true wind speed / the given one): the true wind's variability in space (2 km)
    /// (default 0.2; with `--true-wind-dir-std-deg 0`, 0 makes the wind steady).
    #[arg(long = "true-wind-log-std", allow_negative_numbers = true, help_heading = "Landscape")]
    pub true_wind_log_std: Option<f64>,
    /// σ of the true wind's direction about the given one, degrees, varying in space (2 km) and
    /// time (30 min) (default 20).
    #[arg(long = "true-wind-dir-std-deg", allow_negative_numbers = true, help_heading = "Landscape")]
    pub true_wind_dir_std_deg: Option<f64>,
    /// σ of ln(true moisture at a place / the given one): the true moistures, dead and live
    /// alike, × a smooth log-normal factor varying in space (2 km), drawn from the seed, which
    /// the moisture forecast knows nothing of (default 0: none; at most 1).
    #[arg(long = "true-moisture-log-std", allow_negative_numbers = true, help_heading = "Landscape")]
    pub true_moisture_log_std: Option<f64>,
    /// The truth's fuel map: a landscape on the same grid whose fuel codes the true fire burns,
    /// where the map (`--landscape`, what SWS, SWH and the members know) is wrong; its other
    /// layers are not used (the terrain and the canopy are the map's). Not with dead moistures
    /// conditioned through a station.
    #[arg(long = "true-landscape", value_name = "FILE", help_heading = "Landscape")]
    pub true_landscape: Option<std::path::PathBuf>,
    /// Fuel-map error in the ensemble (`--estimator ensemble`): the probability, in [0, 1],
    /// that a member burns a standard fuel model of the map as a neighbour in its type (GR2 as
    /// GR1 or GR3), drawn per member and model (default 0: the map's models). The members then
    /// learn their choices from the fronts the UAVs see, as they learn the moistures (see
    /// `--keep-fuel-choices`). A continuation's members keep the choices they ended with.
    #[arg(long = "fuel-swap", value_name = "P", allow_negative_numbers = true, help_heading = "Landscape")]
    pub fuel_swap: Option<f64>,
    /// With `--fuel-swap`: each member keeps the choices it drew for the whole loop instead of
    /// learning them from the seen fronts.
    #[arg(long = "keep-fuel-choices", help_heading = "Landscape")]
    pub keep_fuel_choices: bool,
    /// The loop's time step at most this, s (default 5, the paper's; shorter still where the
    /// fastest head would cross a third of a cell in one step; in [0.1, 60]). The loop senses
    /// and fuses once per step: a shorter step is more looks per minute, at more cost.
    #[arg(long = "max-dt-s", allow_negative_numbers = true, help_heading = "Landscape")]
    pub max_dt_s: Option<f64>,
    /// The moisture forecast: the true moistures (`--fuel-moisture`) × these factors for the
    /// dead and the live classes, `DEAD,LIVE` (default 1,1), and for fuel models whose forecast
    /// is off by factors of their own `CODE=DEAD,LIVE` after it, `;`-separated (e.g.
    /// `1,1;102=0.7,1;165=1.2,1`; moistures held only). SWS, SWH and the ensemble's members
    /// start from it; the ensemble learns the rest from the fronts the UAVs see.
    #[arg(long = "moisture-forecast-factor", help_heading = "Landscape")]
    pub moisture_forecast_factor: Option<String>,
    /// The UAVs' depot in the landscape's CRS, m (default: 1.5 km east and 1.5 km north of the
    /// ignition, kept on the landscape).
    #[arg(long = "depot-x-m", allow_negative_numbers = true, help_heading = "Landscape")]
    pub depot_x_m: Option<f64>,
    #[arg(long = "depot-y-m", allow_negative_numbers = true, help_heading = "Landscape")]
    pub depot_y_m: Option<f64>,
    /// The true wind over time from a weather stream (the CSV `t_min,wind_20ft_m_per_s,
    /// wind_from_deg`, FARSITE's `.wnd`, a `.wxs`), in place of `--wind-20ft-m-s` and
    /// `--wind-from-deg`: its 20-ft winds, period by period, are the truth's base wind (its
    /// variability, `--true-wind-*`, on top) and what the historical scenario biases.
    #[arg(long = "weather", help_heading = "Landscape")]
    pub weather: Option<std::path::PathBuf>,
    /// Winds on grids as the truth's base wind (WindNinja's `*_vel.asc`/`*_ang.asc` per period,
    /// listed in a CSV `t_min,speed_file,direction_file` or FARSITE's `.atm`, as `spread
    /// --wind-grids` reads them): 20-ft speeds and FROM directions where they cover the
    /// landscape, the steady wind or `--weather`'s elsewhere; the variability and the
    /// historical scenario's bias on top.
    #[arg(long = "wind-grids", help_heading = "Landscape")]
    pub wind_grids: Option<std::path::PathBuf>,
    /// Clock time of t = 0 (ISO 8601, e.g. 2026-07-14T13:00): the CSV outputs gain a `clock`
    /// column and the GeoJSON perimeters a `clock` property; a `--weather` stream in clock times
    /// is read from it (default: the stream's first time).
    #[arg(long = "start", help_heading = "Landscape")]
    pub start: Option<String>,
    /// Barriers (fuel breaks, roads, rivers): GeoJSON or shapefile lines or polygons, or CSV
    /// rings; the cells they cross do not burn, for the truth, the estimates and the members.
    #[arg(long = "barriers", help_heading = "Landscape")]
    pub barriers: Option<std::path::PathBuf>,
    /// The fire's start: GeoJSON, shapefile or CSV points or polygons in the landscape's CRS (as
    /// `spread --landscape --ignition`): one point (the scenario's 10-m circle about it), one
    /// polygon, or several fires, which the truth, SWS, SWH and MWU follow each (overlapping
    /// ones are one fire; the ensemble follows one fire only).
    #[arg(long = "ignition", help_heading = "Landscape")]
    pub ignition: Option<std::path::PathBuf>,
    /// FARSITE's or FlamMap's inputs file (`.input`): its run length (`--minutes`), fuel
    /// moistures, weather (the truth's base wind), foliar moisture, crown fire method, custom
    /// fuel models, burn periods (outside them every front holds), ignition (as `--ignition`)
    /// and barriers (a flag given wins).
    #[arg(long = "farsite-input", help_heading = "Landscape")]
    pub farsite_input: Option<std::path::PathBuf>,
    /// A `TestFARSITE` command file of one run: its landscape, inputs file, ignition (as
    /// `--ignition`) and barrier.
    #[arg(long = "farsite-command", help_heading = "Landscape")]
    pub farsite_command: Option<std::path::PathBuf>,
}

impl LandscapeMonitorArgs {
    /// The first landscape flag given without `--landscape`.
    pub fn stray_flag(&self) -> Option<&'static str> {
        if self.landscape.is_some() || self.farsite_command.is_some() {
            return None;
        }
        if let Some(flag) = self.run.first_given() {
            return Some(flag);
        }
        [
            (self.true_wind_log_std.is_some(), "--true-wind-log-std"),
            (self.true_wind_dir_std_deg.is_some(), "--true-wind-dir-std-deg"),
            (self.true_moisture_log_std.is_some(), "--true-moisture-log-std"),
            (self.true_landscape.is_some(), "--true-landscape"),
            (self.fuel_swap.is_some(), "--fuel-swap"),
            (self.keep_fuel_choices, "--keep-fuel-choices"),
            (self.max_dt_s.is_some(), "--max-dt-s"),
            (self.moisture_forecast_factor.is_some(), "--moisture-forecast-factor"),
            (self.depot_x_m.is_some(), "--depot-x-m"),
            (self.depot_y_m.is_some(), "--depot-y-m"),
            (self.weather.is_some(), "--weather"),
            (self.wind_grids.is_some(), "--wind-grids"),
            (self.start.is_some(), "--start"),
            (self.farsite_input.is_some(), "--farsite-input"),
            (self.ignition.is_some(), "--ignition"),
            (self.barriers.is_some(), "--barriers"),
        ]
        .into_iter()
        .find_map(|(given, flag)| given.then_some(flag))
    }
}

/// Refuse landscape flags without `--landscape`, and `--scenario` beside it (`what`: "run",
/// "study", for the message).
pub fn refuse_strays(a: &LandscapeMonitorArgs, scenario_given: bool, what: &str) -> Result<()> {
    if let Some(flag) = a.stray_flag() {
        return Err(Error::usage(
            flag,
            format!("applies only to a {what} on a landscape (give --landscape FILE|demo)"),
        ));
    }
    if a.landscape.is_some() && scenario_given {
        return Err(Error::usage(
            "--scenario",
            format!(
                "does not apply beside --landscape (the landscape, its weather flags and the {what}'s flags set it)"
            ),
        ));
    }
    Ok(())
}

/// The scenario to run and the landscape: `base` itself without `--landscape`, else the
/// landscape's run built on it (notices printed).
pub fn open_landscape(
    a: &LandscapeMonitorArgs,
    base: Scenario,
    minutes_given: bool,
) -> Result<(Scenario, Option<std::sync::Arc<LandscapeSetup>>)> {
    if a.landscape.is_none() && a.farsite_command.is_none() {
        return Ok((base, None));
    }
    let (a, inline, base) = with_farsite_files(a, base, minutes_given)?;
    let spec = a.landscape.clone().unwrap_or_else(|| "demo".into());
    let run = setup(&a, &spec, base, inline)?;
    for n in &run.notices {
        eprintln!("notice: {n}");
    }
    super::recheck(&run.scenario, &[])?;
    Ok((run.scenario, Some(std::sync::Arc::new(run.setup))))
}

/// What a landscape run is set up from: the landscape and its weather, and the loop's scenario
/// in the landscape's frame (metres from its south-west corner).
pub struct LandscapeRun {
    pub setup: LandscapeSetup,
    pub scenario: Scenario,
    pub notices: Vec<String>,
}

/// What an inputs file gives the loop beyond its flags: its RAWS rows as the truth's stream
/// (with the file's name), its `FUEL_MOISTURES_DATA` rows (with the file), its custom fuel
/// models and its burn periods (minutes since ignition).
#[derive(Default)]
pub struct InlineInputs {
    pub stream: Option<(firefront::weather::Weather, String)>,
    pub moisture: Option<(firefront::weather::FmsTable, std::path::PathBuf)>,
    pub custom_fuels: Vec<firefront::behave::fuel_models::FuelModel>,
    pub burn_periods_min: Option<Vec<(f64, f64)>>,
    /// An ignition file's one polygon, in the landscape's CRS, with the file's name; of
    /// several fires, the first.
    pub ignition_polygon: Option<(Vec<Point>, String)>,
    /// The file's other fires (several points or polygons that do not overlap into one), in
    /// the landscape's CRS.
    pub more_fires: Vec<Vec<Point>>,
}

/// A FARSITE command file's landscape, inputs file and ignition, and the inputs file's values,
/// under the loop's flags (`spread`'s rules: a flag given wins): the flags as they then stand,
/// the inputs file's RAWS rows as a stream (with the file's name), and `base` with its run's
/// length unless `--minutes` was given.
fn with_farsite_files(
    a: &LandscapeMonitorArgs,
    mut base: Scenario,
    minutes_given: bool,
) -> Result<(LandscapeMonitorArgs, InlineInputs, Scenario)> {
    use super::forecast_landscape_inputs::{carry, take_back, CarriedFiles};
    let mut out = a.clone();
    if a.farsite_command.is_none() && a.farsite_input.is_none() && a.ignition.is_none() {
        return Ok((out, InlineInputs::default(), base));
    }
    if a.ignition.is_some() && (a.run.ignition_x_m.is_some() || a.run.ignition_y_m.is_some()) {
        return Err(Error::usage("--ignition", "give --ignition or --ignition-x-m/--ignition-y-m, not both"));
    }
    let files = CarriedFiles {
        landscape: a.landscape.clone(),
        weather: a.weather.clone(),
        start: a.start.clone(),
        wind_grids: a.wind_grids.clone(),
        barriers: a.barriers.clone(),
        ignition: a.ignition.clone(),
        farsite_input: a.farsite_input.clone(),
        farsite_command: a.farsite_command.clone(),
    };
    let (mut la, mut c) = carry(&a.run, files, minutes_given.then_some(base.time.duration_min))?;
    let (name, custom_fuels) = match la.farsite_input.clone() {
        Some(input) => {
            let custom = super::spread_landscape::apply_farsite_inputs(&input, &mut la, &mut c, "--minutes")?;
            (input.display().to_string(), custom)
        }
        None if a.farsite_command.is_some() => {
            return Err(Error::usage("--farsite-command", "names no inputs file"));
        }
        // (an ignition file alone)
        None => (String::new(), Vec::new()),
    };
    if let Some(m) = c.minutes.filter(|_| !minutes_given) {
        base.time.duration_min = m;
    }
    // an ignition file's one point, its one polygon, or its points and polygons as the fires
    // they make: overlapping ones are one fire (a perimeter mapped in pieces), and the loop
    // follows each of several
    let mut ignition_polygon = None;
    let mut more_fires = Vec::new();
    if let Some(path) = &la.ignition {
        let land = firefront::landscape::Landscape::open(la.landscape.as_deref().unwrap_or("demo"))?;
        let f = super::spread_landscape::read_on_landscape(path, &land)?;
        let file = path.display().to_string();
        let circle = |p: Point| firefront::geometry::regular_polygon(p, IGNITION_RADIUS_M, IGNITION_VERTICES);
        let pieces: Vec<((), Vec<Point>)> = f
            .points
            .iter()
            .map(|&(_, p)| ((), circle(p)))
            .chain(f.rings.iter().map(|(_, r)| ((), r.clone())))
            .collect();
        if pieces.len() > firefront::limits::MAX_FIRES {
            return Err(Error::Invalid {
                path: file,
                problems: vec![format!(
                    "{} ignitions (points and polygons): at most {}",
                    pieces.len(),
                    firefront::limits::MAX_FIRES
                )],
            });
        }
        match (f.points.as_slice(), f.rings.as_slice()) {
            ([(_, p)], []) => {
                out.run.ignition_x_m = Some(p.x);
                out.run.ignition_y_m = Some(p.y);
            }
            ([], [(_, ring)]) => ignition_polygon = Some((ring.clone(), file)),
            _ => {
                // their union (formed only where every vertex lies on the landscape: the polygon
                // overlay takes no coordinates from beyond it)
                if let Some(q) = off_grid(&pieces, &land) {
                    return Err(Error::Invalid {
                        path: file,
                        problems: vec![format!(
                            "{} points and {} polygons: ({:.1}, {:.1}) is not on the landscape",
                            f.points.len(),
                            f.rings.len(),
                            q.x,
                            q.y
                        )],
                    });
                }
                let union = ignition_region(&pieces);
                if union.polygons.iter().any(|p| !p.holes.is_empty()) {
                    return Err(Error::Invalid {
                        path: file,
                        problems: vec![format!(
                            "{} points and {} polygons make a fire with an unburned island: the monitoring loop \
                             burns its pockets, so give the fire's outer perimeter (`spread --landscape` and \
                             `forecast --landscape` keep islands)",
                            f.points.len(),
                            f.rings.len()
                        )],
                    });
                }
                if union.polygons.len() > MAX_LOOP_FIRES {
                    return Err(Error::Invalid {
                        path: file,
                        problems: vec![format!(
                            "{} points and {} polygons make {} separate fires: the loop follows at most {}",
                            f.points.len(),
                            f.rings.len(),
                            union.polygons.len(),
                            MAX_LOOP_FIRES
                        )],
                    });
                }
                let mut fires = union.polygons.into_iter().map(|p| p.outer).filter(|r| r.len() >= 3);
                ignition_polygon = fires.next().map(|r| (r, file));
                more_fires = fires.collect();
            }
        }
    }
    out.landscape = la.landscape.clone();
    out.barriers = la.barriers.clone();
    take_back(&mut out.run, &la);
    out.weather = la.weather.clone();
    out.wind_grids = la.wind_grids.clone();
    out.start = la.start.clone();
    let inline = InlineInputs {
        stream: la.inline_weather.clone().map(|w| (w, name)),
        moisture: la.inline_moisture.clone(),
        custom_fuels,
        burn_periods_min: la.burn_periods_min.clone(),
        ignition_polygon,
        more_fires,
    };
    Ok((out, inline, base))
}

/// Check the flags and build the run; `base` is the paper scenario with the loop's flags
/// (`--seed`, `--minutes`, `--uavs`, `--historical`) applied; `inline`: the truth's stream read
/// already (an inputs file's RAWS rows, and the file's name) and its moistures.
pub fn setup(a: &LandscapeMonitorArgs, spec: &str, mut base: Scenario, inline: InlineInputs) -> Result<LandscapeRun> {
    let moisture_log_std = a.run.moisture_log_std()?;
    let d = firefront::mission::landscape::DEFAULT_VARIABILITY;
    let variability = firefront::field::gaussian::VaryingErrorParams {
        log_std: check_range("--true-wind-log-std", a.true_wind_log_std.unwrap_or(d.log_std), 0.0, 1.0, "")?,
        dir_std_deg: check_range(
            "--true-wind-dir-std-deg",
            a.true_wind_dir_std_deg.unwrap_or(d.dir_std_deg),
            0.0,
            90.0,
            "degrees",
        )?,
        ..d
    };
    let true_moisture_by_place = firefront::fire::place_moisture::PlaceMoistureParams {
        log_std: check_range("--true-moisture-log-std", a.true_moisture_log_std.unwrap_or(0.0), 0.0, 1.0, "")?,
        ..firefront::fire::place_moisture::PlaceMoistureParams::OFF
    };
    let max_dt_s = check_range("--max-dt-s", a.max_dt_s.unwrap_or(base.time.dt_s), 0.1, 60.0, "s")?;
    let (local_factor_on, local_ros_log_std) = a.run.local_factor(true)?;
    let ((dead, live), forecast_factor_by_model) = moisture_forecast_factor(a.moisture_forecast_factor.as_deref())?;
    let moisture_model_correlation = a.run.moisture_model_correlation(true)?;
    let mut notices = Vec::new();
    let mut stream = match (&a.weather, inline.stream) {
        (_, Some((w, name))) => Some(stream_periods(w, &name, &mut notices)?),
        (None, None) => None,
        (Some(path), None) => {
            for (given, flag) in [
                (a.run.wind_20ft_m_s.is_some(), "--wind-20ft-m-s"),
                (a.run.wind_midflame_m_s.is_some(), "--wind-midflame-m-s"),
                (a.run.wind_from_deg.is_some(), "--wind-from-deg"),
            ] {
                if given {
                    return Err(Error::usage(flag, "the true wind comes from --weather; give one or the other"));
                }
            }
            Some(wind_stream(path, a.start.as_deref(), &mut notices)?)
        }
    };
    firefront::weather::parse_start(a.start.as_deref())?;
    let station = stream.as_mut().and_then(|s| s.2.take());
    let w = {
        // (with a stream, the steady wind's "no wind given" notice does not apply)
        let mut wn = Vec::new();
        let mut w = a.run.weather(&mut wn)?;
        let from_file = inline.moisture.is_some();
        notices.extend(wn.into_iter().filter(|n| {
            !(stream.is_some() && n.starts_with("no wind given")
                || from_file && n.starts_with("no fuel moistures given"))
        }));
        if let Some((t, path)) = inline.moisture {
            // (the inputs file's FUEL_MOISTURES_DATA rows, as an .fms gives them)
            w.moisture = t.table.default;
            w.moisture_by_model = t.table.by_model;
            w.fms = Some((path, t.default_given));
        }
        w
    };
    let grids = match &a.wind_grids {
        None => None,
        Some(_) if w.midflame => {
            return Err(Error::usage(
                "--wind-grids",
                "gridded winds are 20-ft winds: not with --wind-midflame-m-s (give --wind-20ft-m-s)",
            ))
        }
        Some(path) => Some(firefront::weather::gridded::read_wind_grids(path, None)?),
    };
    // the reach is sized for the strongest wind the truth will have
    let strongest_m_s = stream.as_ref().map_or(w.wind_m_s, |s| s.0.iter().map(|p| p.1).fold(0.0, f64::max));
    let strongest_m_s = grids.as_ref().map_or(strongest_m_s, |g| g.strongest_m_per_s().max(strongest_m_s));
    let options = a.run.options(&w)?;
    let custom_codes: Vec<u16> = inline.custom_fuels.iter().map(|m| m.number).collect();
    let mut land = open_for_kernel(spec, &custom_codes, &mut notices)?;
    let barrier_cells =
        super::forecast_landscape_inputs::apply_barriers(a.barriers.as_deref(), &mut land, &mut notices)?;
    w.check_fms_covers(&land)?;
    let true_map = match &a.true_landscape {
        None => None,
        Some(path) => {
            let t = open_true_fuel_map(path, &land, &custom_codes, &mut notices).map_err(|e| match e {
                Error::Invalid { path, mut problems } => {
                    problems.push("(the true fuel map, --true-landscape)".into());
                    Error::Invalid { path, problems }
                }
                e => e,
            })?;
            w.check_fms_covers(&t.land)?;
            let differ = t.cells_differing(&land);
            notices.push(format!(
                "--true-landscape {}: the truth burns its fuel codes, which differ from the map's on {differ} of {} cells \
                 ({:.1} %)",
                path.display(),
                land.fuel_model.len(),
                100.0 * differ as f64 / land.fuel_model.len().max(1) as f64
            ));
            Some(t)
        }
    };
    let ignition = match &inline.ignition_polygon {
        None => ignition_point(a.run.ignition_x_m, a.run.ignition_y_m, &land, &custom_codes, &mut notices)?,
        Some((ring, file)) => {
            for more in &inline.more_fires {
                polygon_on_landscape(more, file, &land, &custom_codes)?;
            }
            polygon_on_landscape(ring, file, &land, &custom_codes)?
        }
    };
    let g = land.grid;
    let on_land = |p: Point| p.x >= g.x_min_m && p.x <= g.x_max_m() && p.y >= g.y_min_m && p.y <= g.y_max_m();
    let depot = match (a.depot_x_m, a.depot_y_m) {
        (Some(x), Some(y)) => {
            let p = Point::new(x, y);
            if !(x.is_finite() && y.is_finite() && on_land(p)) {
                return Err(off_landscape("--depot-x-m/--depot-y-m", p, &land));
            }
            p
        }
        (None, None) => {
            Point::new((ignition.x + DEPOT_OFFSET_M).min(g.x_max_m()), (ignition.y + DEPOT_OFFSET_M).min(g.y_max_m()))
        }
        _ => return Err(Error::usage("--depot-x-m/--depot-y-m", "give both coordinates")),
    };
    // (the reach at the true moistures or the forecast's, whichever is drier; with moistures by
    // place, at the truth's driest places, 3 σ below)
    let s = true_moisture_by_place.log_std;
    let driest = (-3.0 * s - 0.5 * s * s).exp();
    let mut lf = LandscapeForecast::new(
        &land,
        options,
        firefront::ensemble::landscape_forecast::scaled_table(
            &w.moisture_table(),
            dead.min(1.0) * driest,
            live.min(1.0) * driest,
        ),
        moisture_log_std,
    );
    lf.custom_fuels = inline.custom_fuels.clone();
    // (members that burn a model as a faster neighbour are bounded too)
    let fuel_swap = check_range("--fuel-swap", a.fuel_swap.unwrap_or(0.0), 0.0, 1.0, "")?;
    if a.keep_fuel_choices && !(fuel_swap > 0.0) {
        return Err(Error::usage("--keep-fuel-choices", "needs fuel swaps to keep (--fuel-swap P with P > 0)"));
    }
    lf.fuel_swap_probability = fuel_swap;
    // the fastest a member can go: the true wind's gusts (3 σ), historical C (×1.4) and the
    // members' wind offsets (σ 0.5 m/s) within
    let gust = (3.0 * variability.log_std).exp();
    // (the members' local R factors are left out: the truth's time step, which the reach sets,
    // stays the same whatever the members' prior; the loop's kernel window has a fixed margin)
    let mut reach = fastest_head_m_per_min(&land, &lf, 1.4 * gust * strongest_m_s, 0.5).max(1e-3);
    if let Some(t) = &true_map {
        // (the truth on its own map may be faster than anything on the map)
        reach = reach.max(fastest_head_m_per_min(&t.land, &lf, 1.4 * gust * strongest_m_s, 0.5));
    }
    let domain_m = lf.domain_m();
    let origin = lf.frame_origin();
    // Ω: the landscape's cell (its resolution); the time step: the paper's 5 s, shorter where the
    // fastest head would cross more than a third of a cell in one step
    let cell = g.cell_m;
    base.domain.size_m = domain_m;
    base.fire.omega_m = cell;
    // (a whole number of steps a minute, as the loop scores every minute)
    let dt_s = max_dt_s.min((60.0 * cell / 3.0 / reach).max(1.0));
    base.time.dt_s = 60.0 / (60.0 / dt_s).ceil();
    base.ignition.x_m = ignition.x - origin.x;
    base.ignition.y_m = ignition.y - origin.y;
    base.ignition.radius_m = IGNITION_RADIUS_M;
    base.ignition.vertices = IGNITION_VERTICES;
    base.uavs.depot_x_m = depot.x - origin.x;
    base.uavs.depot_y_m = depot.y - origin.y;
    base.name = format!("monitor on landscape {}", land.source);
    let mut setup =
        LandscapeSetup::new(land, options, w.moisture, moisture_log_std, w.wind_m_s, w.from_deg, reach, variability)
            .with_moisture_by_model(w.moisture_by_model.clone())
            .with_moisture_forecast_factor(dead, live)
            .with_moisture_forecast_factor_by_model(forecast_factor_by_model)
            .with_moisture_model_correlation(moisture_model_correlation)
            .with_wind_stream(stream.as_ref().map(|s| s.0.clone()).unwrap_or_default())
            .with_clock_start(stream.and_then(|s| s.1).or_else(|| a.start.clone()))
            .with_barrier_cells(barrier_cells)
            .with_custom_fuels(inline.custom_fuels)
            .with_burn_periods(inline.burn_periods_min)
            .with_ignition_polygon(inline.ignition_polygon.map(|(ring, _)| ring))
            .with_more_fires(inline.more_fires)
            .with_true_moisture_by_place(true_moisture_by_place)
            .with_local_ros_log_std(local_ros_log_std)
            .with_local_factor_on(local_factor_on)
            .with_true_fuel_map(true_map)
            .with_fuel_swap(fuel_swap)
            .with_fuel_choices_kept(a.keep_fuel_choices);
    if let (Some(path), Some(g)) = (&a.wind_grids, grids) {
        let shown = std::fs::canonicalize(path).unwrap_or_else(|_| path.clone()).display().to_string();
        setup = setup.with_wind_grids(shown, g);
    }
    // dead moistures conditioned through the stream's station records, as `spread` does
    let conditioning = conditioning(a, &setup, station, base.time.duration_min, &mut notices)?;
    if conditioning.is_some() && !setup.moisture_forecast_factor_by_model.is_empty() {
        // the conditioned estimates take one dead factor on every class's moistures
        return Err(Error::usage(
            "--moisture-forecast-factor",
            "factors per fuel model need the dead moistures held (--dead-moisture fixed): the weather's station \
             records condition them here",
        ));
    }
    for code in setup.moisture_forecast_factor_by_model.keys() {
        if !setup.land.fuel_model.contains(code) {
            notices.push(format!(
                "--moisture-forecast-factor: fuel model {code} is not on the landscape (its factors are unused)"
            ));
        }
    }
    super::forecast_landscape::check_learned_models(&setup.moisture_group_codes())?;
    let mut setup = setup.with_conditioning(conditioning);
    // what `forecast --from-monitor` reopens, wherever it runs from
    if spec != "demo" || std::path::Path::new(spec).exists() {
        if let Ok(p) = std::fs::canonicalize(spec) {
            setup.source_path = p.display().to_string();
        }
    }
    Ok(LandscapeRun { setup, scenario: base, notices })
}

/// The periods of a weather stream as the loop's true wind: (start min, 20-ft speed m/s, FROM
/// degrees), all of them (a forecast from the run's end continues into the later ones).
/// Moistures in the stream are not used (the loop's are `--fuel-moisture`): said in `notices`.
/// Also the stream's clock time of t = 0, when it has clock times, and its station records
/// (temperatures, humidities, cloud, rain), when it has them.
type WindStream = (Vec<(f64, f64, f64)>, Option<String>, Option<firefront::weather::StationWeather>);

fn wind_stream(path: &std::path::Path, start: Option<&str>, notices: &mut Vec<String>) -> Result<WindStream> {
    let w = firefront::weather::read_weather(path, start)?;
    stream_periods(w, &path.display().to_string(), notices)
}

/// A stream read already (`source`: its file) as the loop's true wind.
fn stream_periods(w: firefront::weather::Weather, source: &str, notices: &mut Vec<String>) -> Result<WindStream> {
    notices.extend(w.notices.iter().cloned());
    if w.periods.iter().any(|p| p.moisture.is_some()) {
        notices.push(format!(
            "{source}: the stream's fuel moistures are not used by the loop (its moistures are --fuel-moisture's or --fms's)"
        ));
    }
    let out = w.wind_periods();
    if out.is_empty() {
        return Err(Error::Invalid { path: source.to_string(), problems: vec!["no weather period".into()] });
    }
    let station = w.station.filter(|s| !s.rows.is_empty());
    Ok((out, w.clock_start, station))
}

/// The run's dead moistures conditioned through `station` over `minutes` (`--dead-moisture`, by
/// default when the stream has station records), its facts said in `notices`; None: held.
fn conditioning(
    a: &LandscapeMonitorArgs,
    setup: &LandscapeSetup,
    station: Option<firefront::weather::StationWeather>,
    minutes: f64,
    notices: &mut Vec<String>,
) -> Result<Option<LoopConditioning>> {
    let mut w = firefront::weather::Weather::constant(setup.wind_m_per_s, setup.wind_from_deg);
    w.station = station;
    let flags = super::spread_landscape::ConditioningFlags {
        dead_moisture: a.run.dead_moisture,
        latitude_deg: a.run.latitude_deg,
        ..Default::default()
    };
    let Some((station, latitude, every)) =
        super::spread_landscape::conditioning_plan(&flags, &setup.land, &w, notices)?
    else {
        return Ok(None);
    };
    let c = LoopConditioning::new(setup, station.clone(), latitude, every, minutes)
        .map_err(|m| Error::usage("--dead-moisture", m))?;
    super::spread_landscape::conditioning_facts(&c.moisture, station, latitude, every, notices);
    let site = &c.moisture.sites[c.members_site as usize];
    notices.push(format!(
        "the ensemble's members' conditioned dead moistures are fuel model {}'s at the most common site class ({:.0} m, slope {}°, aspect {}°, cover {} %), every other (fuel model, site class) its own through the kernel's fuel table; the truth, SWS and SWH condition each class",
        c.members_code, site.elevation_m, site.slope_deg, site.aspect_deg, site.canopy_cover_pct
    ));
    Ok(Some(c))
}

/// The burned region of an ignition file's polygons (overlapping ones merge, as `spread` merges
/// them).
fn ignition_region<T>(rings: &[(T, Vec<Point>)]) -> firefront::fire::fronts::Fronts {
    let rings: Vec<Vec<Point>> = rings.iter().map(|(_, r)| r.clone()).collect();
    firefront::fire::fronts::Fronts::from_rings(&rings, 0.0)
}

/// The first vertex of the polygons that does not lie on the landscape's grid.
fn off_grid<T>(rings: &[(T, Vec<Point>)], land: &firefront::landscape::Landscape) -> Option<Point> {
    rings.iter().flat_map(|(_, r)| r.iter()).find(|q| land.grid.index(q.x, q.y).is_none()).copied()
}

/// An ignition polygon (from `file`) that lies on the landscape with burnable ground at its
/// centroid: the centroid (the depot's default is placed from it).
fn polygon_on_landscape(
    ring: &[Point],
    file: &str,
    land: &firefront::landscape::Landscape,
    custom_codes: &[u16],
) -> Result<Point> {
    let g = land.grid;
    let bad = |what: String| Err(Error::Invalid { path: file.to_string(), problems: vec![what] });
    if let Some(p) = ring.iter().find(|p| g.index(p.x, p.y).is_none()) {
        return bad(format!("the ignition polygon's vertex ({:.1}, {:.1}) is not on the landscape", p.x, p.y));
    }
    let c = firefront::geometry::centroid(ring);
    let burnable = |p: &Point| {
        g.index(p.x, p.y).is_some_and(|i| super::forecast_landscape::burnable_code(land.fuel_model[i], custom_codes))
    };
    if !(burnable(&c) || ring.iter().any(burnable)) {
        return bad("the ignition polygon lies on non-burnable ground".into());
    }
    Ok(c)
}

/// The factors per fuel model of `--moisture-forecast-factor`, by code.
type FactorsByModel = std::collections::BTreeMap<u16, (f64, f64)>;

/// `--moisture-forecast-factor DEAD,LIVE[;CODE=DEAD,LIVE...]`, checked (default 1,1): the
/// factors of every model, and those of the models listed.
fn moisture_forecast_factor(v: Option<&str>) -> Result<((f64, f64), FactorsByModel)> {
    use firefront::ensemble::from_monitor::{MAX_MOISTURE_FACTOR, MIN_MOISTURE_FACTOR};
    use firefront::limits::MAX_LEARNED_MOISTURE_MODELS;
    let Some(v) = v else { return Ok(((1.0, 1.0), Default::default())) };
    let bad = |what: String| {
        Error::usage(
            "--moisture-forecast-factor",
            format!(
                "expected DEAD,LIVE: two factors in [{MIN_MOISTURE_FACTOR}, {MAX_MOISTURE_FACTOR}] on the true \
                 moistures, then CODE=DEAD,LIVE for fuel models of their own, ';'-separated ({what}; got {v:?})"
            ),
        )
    };
    let pair = |p: &str| -> Option<(f64, f64)> {
        let parts: Vec<Option<f64>> = p.split(',').map(|x| x.trim().parse::<f64>().ok()).collect();
        match parts.as_slice() {
            [Some(d), Some(l)] if [*d, *l].iter().all(|x| (MIN_MOISTURE_FACTOR..=MAX_MOISTURE_FACTOR).contains(x)) => {
                Some((*d, *l))
            }
            _ => None,
        }
    };
    let mut entries = v.split(';').map(str::trim);
    let all = entries.next().and_then(pair).ok_or_else(|| bad("the first entry".into()))?;
    let mut by_model = FactorsByModel::new();
    for e in entries.filter(|e| !e.is_empty()) {
        let (code, p) = e.split_once('=').ok_or_else(|| bad(format!("{e:?} has no CODE=")))?;
        let code = code.trim().parse::<u16>().ok().filter(|c| (1..1000).contains(c));
        let (Some(code), Some(p)) = (code, pair(p)) else { return Err(bad(format!("entry {e:?}"))) };
        if by_model.insert(code, p).is_some() {
            return Err(bad(format!("fuel model {code} twice")));
        }
    }
    if by_model.len() > MAX_LEARNED_MOISTURE_MODELS {
        return Err(bad(format!("more than {MAX_LEARNED_MOISTURE_MODELS} fuel models")));
    }
    Ok((all, by_model))
}

/// The truth's fuel map from `path` (`--true-landscape`, or a continuation's state): opened as
/// the map is (`custom_codes` known), on the map's grid, its fuel codes over the map's other
/// layers.
pub fn open_true_fuel_map(
    path: &std::path::Path,
    map: &firefront::landscape::Landscape,
    custom_codes: &[u16],
    notices: &mut Vec<String>,
) -> Result<firefront::mission::landscape::TrueFuelMap> {
    let shown = path.display().to_string();
    let t = open_for_kernel(&shown, custom_codes, notices)?;
    let (a, b) = (t.grid, map.grid);
    let near = |x: f64, y: f64| (x - y).abs() <= 1e-6 * (1.0 + x.abs().max(y.abs()));
    if !(a.ncols == b.ncols
        && a.nrows == b.nrows
        && near(a.cell_m, b.cell_m)
        && near(a.x_min_m, b.x_min_m)
        && near(a.y_min_m, b.y_min_m))
    {
        return Err(Error::usage(
            "--true-landscape",
            format!(
                "{shown}: its grid ({} × {} cells of {} m from ({}, {})) is not the landscape's ({} × {} cells of {} m \
                 from ({}, {}))",
                a.ncols, a.nrows, a.cell_m, a.x_min_m, a.y_min_m, b.ncols, b.nrows, b.cell_m, b.x_min_m, b.y_min_m
            ),
        ));
    }
    let source = std::fs::canonicalize(path).map_or(shown, |p| p.display().to_string());
    Ok(firefront::mission::landscape::TrueFuelMap::new(source, map, t.fuel_model))
}
