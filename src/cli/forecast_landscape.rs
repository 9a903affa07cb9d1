//! `firefront forecast --landscape FILE|demo`: an ensemble forecast on a real landscape. The
//! kernel's landscape mode computes Rothermel's surface fire per vertex from the landscape's
//! fuels and terrain at each member's fuel moistures (and crown fire under a canopy); members perturb the
//! moistures and the wind. Outputs as `forecast` writes them, in the landscape's CRS.

use super::behave::CrownMethodArg;
use super::forecast::{check_grid_cells, check_memories, positive, ForecastArgs};
use firefront::assimilation::memory::ParameterMemory;
use firefront::assimilation::observed::{ObserveSettings, TimedObservation};
use firefront::assimilation::parameters::{MemberParameters, ParameterPrior};
use firefront::behave::crown::CrownMethod;
use firefront::behave::surface::FuelMoisture;
use firefront::ensemble::assets::Asset;
use firefront::ensemble::forecast::{run_forecast_with, ForecastConfig, ForecastResult};
use firefront::ensemble::landscape_forecast::LandscapeForecast;
use firefront::ensemble::speed_bound::{fastest_head_m_per_min, largest_member_factor};
use firefront::ensemble::{Backend, PerturbationSpec};
use firefront::error::Error;
use firefront::field::FireInputs;
use firefront::fire::landscape_model::LandscapeOptions;
use firefront::fire::StepParams;
use firefront::geometry::grid::GridSpec;
use firefront::geometry::polygon::Polygon;
use firefront::geometry::RediscretiseParams;
use firefront::landscape::Landscape;
use firefront::math::{pt, Point};
use firefront::output::esri::esri_ascii;
use firefront::output::{geojson, prepare_out_dir, write_atomic};
use firefront::weather::fms::parse_fuel_moisture;
use firefront::weather::MoistureTable;
use firefront::Result;
use serde_json::json;
use std::path::Path;

/// Wind and moistures used when none are given (as `spread --landscape` takes them).
const DEFAULT_WIND_20FT_M_PER_S: f64 = 4.5;
const DEFAULT_WIND_FROM_DEG: f64 = 225.0;
const DEFAULT_MOISTURE: FuelMoisture =
    FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 60.0, woody_pct: 90.0 };
/// σ of ln(moisture factor) per member by default: ±15 % at one σ.
const DEFAULT_MOISTURE_LOG_STD: f64 = 0.15;
/// Radius of the start ring around the ignition point, m, and its vertices.
const IGNITION_RADIUS_M: f64 = 10.0;
const IGNITION_VERTICES: usize = 16;

pub fn check_range(flag: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<f64> {
    if !(v >= lo && v <= hi) {
        return Err(Error::usage(flag, format!("expected a number in [{lo}, {hi}] {unit}, got {v}")));
    }
    Ok(v)
}

/// The flags of a run on a landscape that `forecast` and `monitor` share: the weather, the
/// members' moisture spread and the ignition.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct LandscapeRunArgs {
    /// 20-ft (6.1 m) wind speed, m/s (default 4.5); in `monitor` and `study`, the true wind's.
    #[arg(long = "wind-20ft-m-s", allow_negative_numbers = true, help_heading = "Landscape")]
    pub wind_20ft_m_s: Option<f64>,
    /// Midflame wind speed, m/s (no WAF applied).
    #[arg(long = "wind-midflame-m-s", allow_negative_numbers = true, help_heading = "Landscape")]
    pub wind_midflame_m_s: Option<f64>,
    /// Where the wind blows FROM, degrees clockwise from north (default 225).
    #[arg(long = "wind-from-deg", allow_negative_numbers = true, help_heading = "Landscape")]
    pub wind_from_deg: Option<f64>,
    /// Fuel moistures `1h,10h,100h,herb,woody`, percent (default 6,7,8,60,90).
    #[arg(long = "fuel-moisture", help_heading = "Landscape")]
    pub fuel_moisture: Option<String>,
    /// Fuel moistures per fuel model: a FARSITE `.fms` file (`model 1h 10h 100h herb woody`;
    /// model 0 for every model not listed). Members scale each model's moistures by their
    /// factors. Not with --fuel-moisture.
    #[arg(long, help_heading = "Landscape")]
    pub fms: Option<std::path::PathBuf>,
    /// σ of ln(moisture factor) per member, drawn apart for the dead and the live classes
    /// (default 0.15).
    #[arg(long = "moisture-log-std", allow_negative_numbers = true, help_heading = "Landscape")]
    pub moisture_log_std: Option<f64>,
    /// Moistures learned per fuel model: each member has a (dead, live) factor pair for every
    /// burnable fuel model of the landscape, their ln correlated by this between two models (in
    /// [0, 1]; each pair keeps `--moisture-log-std`), and what the UAVs or `--observe` see
    /// corrects each model's where it burns. Default 0.5 where something learns (`monitor`,
    /// `forecast --observe`), else 1: one pair per member for all models.
    #[arg(long = "moisture-model-correlation", allow_negative_numbers = true, help_heading = "Landscape")]
    pub moisture_model_correlation: Option<f64>,
    /// σ of the ensemble members' local factor at a lattice node (ln L, 1-km nodes, 2-km
    /// correlation), on top of their moistures: the moisture forecast's error by place, which the
    /// seen fronts teach (default 0.3 with `--local-factor moisture`, 0.15 with `rate`; 0: none;
    /// at most 1). With `monitor`/`study --estimator ensemble`, and `forecast --landscape --observe`.
    #[arg(
        long = "local-log-std",
        value_name = "SIGMA",
        visible_alias = "local-ros-log-std",
        allow_negative_numbers = true,
        help_heading = "Landscape"
    )]
    pub local_ros_log_std: Option<f64>,
    /// What that local factor scales: `moisture` (the fuel moistures at the place, dead and
    /// live alike, so each fuel model's rate answers as Rothermel says: grass more than timber;
    /// the default) or `rate` (every fuel model's alike; the default before 2026-12-25's
    /// thirteenth session).
    #[arg(long = "local-factor", value_name = "moisture|rate", help_heading = "Landscape")]
    pub local_factor: Option<String>,
    /// Ignition point in the landscape's CRS, m (default: the demo's, or the burnable cell
    /// nearest the centre).
    #[arg(long = "ignition-x-m", allow_negative_numbers = true, help_heading = "Landscape")]
    pub ignition_x_m: Option<f64>,
    #[arg(long = "ignition-y-m", allow_negative_numbers = true, help_heading = "Landscape")]
    pub ignition_y_m: Option<f64>,
    /// Wind adjustment factor for every cell, (0, 1] (default: from each cell's fuel depth and
    /// canopy).
    #[arg(long, allow_negative_numbers = true, help_heading = "Landscape")]
    pub waf: Option<f64>,
    /// Crown fire model where the landscape has canopy layers (default scott-reinhardt:
    /// Rothermel 1991 with Scott & Reinhardt 2001, as FARSITE; cruz: Cruz et al. 2005, as
    /// ELMFIRE).
    #[arg(long = "crown-method", value_enum, help_heading = "Landscape")]
    pub crown_method: Option<CrownMethodArg>,
    /// Foliar moisture of the canopy, % (default 100, as FARSITE).
    #[arg(long = "foliar-moisture-pct", allow_negative_numbers = true, help_heading = "Landscape")]
    pub foliar_moisture_pct: Option<f64>,
    /// Surface fire only, even under a canopy (as runs before crown fire was in the kernel).
    #[arg(long = "no-crown-fire", help_heading = "Landscape")]
    pub no_crown_fire: bool,
    /// Dead-fuel moistures: `conditioned` through the weather stream's temperatures (the default
    /// when it has them; `forecast` only), or `fixed` at the values given.
    #[arg(long = "dead-moisture", value_enum, help_heading = "Landscape")]
    pub dead_moisture: Option<super::spread_landscape::DeadMoistureArg>,
    /// Latitude of the sun in dead-fuel moisture conditioning, degrees (default: the `.lcp`
    /// header's, else the centre of the landscape's CRS).
    #[arg(long = "latitude-deg", allow_negative_numbers = true, help_heading = "Landscape")]
    pub latitude_deg: Option<f64>,
}

/// The weather they give, defaults filled in.
pub struct LandscapeWeather {
    /// At 20 ft, or midflame when `midflame`, m/s.
    pub wind_m_s: f64,
    pub midflame: bool,
    pub from_deg: f64,
    pub moisture: FuelMoisture,
    /// Moistures per fuel model (`--fms`), beside `moisture`, the default set.
    pub moisture_by_model: std::collections::BTreeMap<u16, FuelMoisture>,
    /// The `.fms` file, and whether it had a model-0 row (else every model of the landscape
    /// must be listed: [`LandscapeWeather::check_fms_covers`]).
    pub fms: Option<(std::path::PathBuf, bool)>,
    /// None: from each cell's fuel depth and canopy.
    pub waf: Option<f64>,
}

impl LandscapeWeather {
    /// The moistures as the fire takes them: the default set and the models with their own.
    pub fn moisture_table(&self) -> MoistureTable {
        MoistureTable { default: self.moisture, by_model: self.moisture_by_model.clone() }
    }

    /// An `.fms` without a model-0 row must list every burnable model of the landscape.
    pub fn check_fms_covers(&self, land: &Landscape) -> Result<()> {
        let Some((path, default_given)) = &self.fms else { return Ok(()) };
        let t = firefront::weather::fms::FmsTable { table: self.moisture_table(), default_given: *default_given };
        t.require_covers(path, land.fuel_model.iter().copied())
    }
}

/// Moistures learned per fuel model for `codes`: refused (naming the flag) past
/// [`firefront::limits::MAX_LEARNED_MOISTURE_MODELS`] models.
pub fn check_learned_models(codes: &[u16]) -> Result<()> {
    let max = firefront::limits::MAX_LEARNED_MOISTURE_MODELS;
    if codes.len() > max {
        return Err(Error::usage(
            "--moisture-model-correlation",
            format!(
                "at most {max} burnable fuel models to learn apart (the landscape has {}; 1 learns one pair for all)",
                codes.len()
            ),
        ));
    }
    Ok(())
}

impl LandscapeRunArgs {
    /// The first of these flags given (for a run that is not on a landscape).
    pub fn first_given(&self) -> Option<&'static str> {
        [
            (self.wind_20ft_m_s.is_some(), "--wind-20ft-m-s"),
            (self.wind_midflame_m_s.is_some(), "--wind-midflame-m-s"),
            (self.wind_from_deg.is_some(), "--wind-from-deg"),
            (self.fuel_moisture.is_some(), "--fuel-moisture"),
            (self.fms.is_some(), "--fms"),
            (self.moisture_log_std.is_some(), "--moisture-log-std"),
            (self.moisture_model_correlation.is_some(), "--moisture-model-correlation"),
            (self.local_ros_log_std.is_some(), "--local-log-std"),
            (self.local_factor.is_some(), "--local-factor"),
            (self.ignition_x_m.is_some(), "--ignition-x-m"),
            (self.ignition_y_m.is_some(), "--ignition-y-m"),
            (self.waf.is_some(), "--waf"),
            (self.crown_method.is_some(), "--crown-method"),
            (self.foliar_moisture_pct.is_some(), "--foliar-moisture-pct"),
            (self.no_crown_fire, "--no-crown-fire"),
            (self.dead_moisture.is_some(), "--dead-moisture"),
            (self.latitude_deg.is_some(), "--latitude-deg"),
        ]
        .into_iter()
        .find_map(|(given, flag)| given.then_some(flag))
    }

    /// The fire behaviour options of the run: the weather's wind height and WAF, and crown
    /// fire (on by default where the landscape has canopy layers).
    pub fn options(&self, w: &LandscapeWeather) -> Result<LandscapeOptions> {
        if self.no_crown_fire {
            if let Some(flag) = [
                (self.crown_method.is_some(), "--crown-method"),
                (self.foliar_moisture_pct.is_some(), "--foliar-moisture-pct"),
            ]
            .into_iter()
            .find_map(|(given, flag)| given.then_some(flag))
            {
                return Err(Error::usage(flag, "there is no crown fire with --no-crown-fire; give one or the other"));
            }
        }
        let foliar = check_range("--foliar-moisture-pct", self.foliar_moisture_pct.unwrap_or(100.0), 30.0, 300.0, "%")?;
        Ok(LandscapeOptions {
            wind_is_midflame: w.midflame,
            waf: w.waf,
            crown_fire: !self.no_crown_fire,
            crown_method: self.crown_method.map(CrownMethodArg::method).unwrap_or_default(),
            foliar_moisture_pct: foliar,
            ..LandscapeOptions::default()
        })
    }

    /// `--moisture-log-std`, checked, or its default.
    pub fn moisture_log_std(&self) -> Result<f64> {
        check_range("--moisture-log-std", self.moisture_log_std.unwrap_or(DEFAULT_MOISTURE_LOG_STD), 0.0, 2.0, "")
    }

    /// `--moisture-model-correlation`, checked: the correlation of a member's moisture factors
    /// between fuel models where they are learned per model, or None for one pair (1, and the
    /// default where nothing learns: `learning` false).
    pub fn moisture_model_correlation(&self, learning: bool) -> Result<Option<f64>> {
        use firefront::mission::landscape::DEFAULT_MOISTURE_MODEL_CORRELATION;
        match self.moisture_model_correlation {
            None => Ok(learning.then_some(DEFAULT_MOISTURE_MODEL_CORRELATION)),
            Some(r) => Ok(Some(check_range("--moisture-model-correlation", r, 0.0, 1.0, "")?).filter(|&r| r < 1.0)),
        }
    }

    /// `--local-factor` and `--local-log-std`, checked: what the members' local factors by
    /// place scale, and their σ. Their defaults where something learns (`learning`: `monitor`,
    /// `forecast --observe`); elsewhere none (σ 0), and either flag is refused.
    pub fn local_factor(&self, learning: bool) -> Result<(firefront::mission::landscape::LocalFactorOn, f64)> {
        use firefront::mission::landscape::{LocalFactorOn, DEFAULT_LOCAL_FACTOR_ON};
        if !learning {
            if let Some(flag) =
                [(self.local_factor.is_some(), "--local-factor"), (self.local_ros_log_std.is_some(), "--local-log-std")]
                    .into_iter()
                    .find_map(|(given, flag)| given.then_some(flag))
            {
                return Err(Error::usage(flag, "needs members that learn: `forecast --observe FILE` (or `monitor`)"));
            }
            return Ok((DEFAULT_LOCAL_FACTOR_ON, 0.0));
        }
        let on = match self.local_factor.as_deref() {
            None => DEFAULT_LOCAL_FACTOR_ON,
            Some(v) => LocalFactorOn::parse(v)
                .ok_or_else(|| Error::usage("--local-factor", format!("expected moisture or rate (got {v:?})")))?,
        };
        let sd = check_range("--local-log-std", self.local_ros_log_std.unwrap_or(on.default_log_std()), 0.0, 1.0, "")?;
        Ok((on, sd))
    }

    /// Check the weather flags (each error names its flag); defaults taken are said in
    /// `notices`.
    pub fn weather(&self, notices: &mut Vec<String>) -> Result<LandscapeWeather> {
        if self.wind_20ft_m_s.is_some() && self.wind_midflame_m_s.is_some() {
            return Err(Error::usage(
                "--wind-20ft-m-s",
                "give either --wind-20ft-m-s or --wind-midflame-m-s, not both",
            ));
        }
        let from_deg = check_range(
            "--wind-from-deg",
            self.wind_from_deg.unwrap_or(DEFAULT_WIND_FROM_DEG),
            -360.0,
            720.0,
            "degrees",
        )?;
        let (wind_m_s, midflame) = match (self.wind_20ft_m_s, self.wind_midflame_m_s) {
            (Some(s), _) => (check_range("--wind-20ft-m-s", s, 0.0, 100.0, "m/s")?, false),
            (None, Some(s)) => (check_range("--wind-midflame-m-s", s, 0.0, 100.0, "m/s")?, true),
            (None, None) => {
                notices.push(format!(
                    "no wind given: 20-ft wind {DEFAULT_WIND_20FT_M_PER_S} m/s from {from_deg}° (set --wind-20ft-m-s and --wind-from-deg)"
                ));
                (DEFAULT_WIND_20FT_M_PER_S, false)
            }
        };
        if self.fuel_moisture.is_some() && self.fms.is_some() {
            return Err(Error::usage("--fms", "give the moistures one way: --fuel-moisture or --fms, not both"));
        }
        let mut moisture_by_model = std::collections::BTreeMap::new();
        let mut fms = None;
        let moisture = match (self.fuel_moisture.as_deref(), &self.fms) {
            (Some(s), _) => parse_fuel_moisture(s).map_err(|e| Error::usage("--fuel-moisture", e))?,
            (None, Some(path)) => {
                let t = firefront::weather::fms::read_fms(path)?;
                moisture_by_model = t.table.by_model;
                fms = Some((path.clone(), t.default_given));
                t.table.default
            }
            (None, None) => {
                notices.push(
                    "no fuel moistures given: 6,7,8,60,90 % (1h,10h,100h,herb,woody; set --fuel-moisture or --fms)"
                        .into(),
                );
                DEFAULT_MOISTURE
            }
        };
        let waf = match self.waf {
            Some(w) if midflame => {
                return Err(Error::usage("--waf", format!("{w}: the wind is midflame already (--wind-midflame-m-s)")))
            }
            Some(w) if !(w > 0.0 && w <= 1.0) => {
                return Err(Error::usage("--waf", format!("expected a factor in (0, 1], got {w}")))
            }
            w => w,
        };
        Ok(LandscapeWeather { wind_m_s, midflame, from_deg, moisture, moisture_by_model, fms, waf })
    }
}

/// Open a landscape the ensemble's kernel will run on: every fuel code known, its per-cell
/// layers (on the host and on a GPU) within the memory budget; its notices join `notices`.
pub fn open_for_kernel(spec: &str, custom_codes: &[u16], notices: &mut Vec<String>) -> Result<Landscape> {
    let land = Landscape::open(spec)?;
    land.require_known_fuels(custom_codes)?;
    firefront::budget::check(
        "--landscape",
        &format!("the kernel's layers of {} cells", land.grid.len()),
        2.0 * land.grid.len() as f64 * std::mem::size_of::<firefront::ensemble::kernel::land::LandCell32>() as f64,
    )?;
    notices.extend(land.notices.iter().cloned());
    Ok(land)
}

/// WGS84 longitude, latitude → the forecast's frame (the landscape's CRS less `frame`), for the
/// GeoJSON file `path` given to `flag`; exit 2 naming both where the landscape has no CRS.
fn wgs84_to_frame<'a>(
    flag: &str,
    path: &Path,
    land: &'a Landscape,
    frame: Point,
) -> Result<impl Fn(f64, f64) -> std::result::Result<(f64, f64), String> + 'a> {
    let Some(crs) = &land.crs else {
        return Err(Error::usage(
            flag,
            format!(
                "{}: the landscape {} has no CRS (no .prj beside the .lcp, no GeoKeys), so WGS84 features cannot be \
                 placed on it",
                path.display(),
                land.source
            ),
        ));
    };
    Ok(move |lon: f64, lat: f64| crs.from_wgs84(lon, lat).map(|(x, y)| (x - frame.x, y - frame.y)))
}

/// The observations of `--observe FILE` (WGS84) in the forecast's frame (the landscape's CRS
/// less `frame`), those within the forecast's window [start, end) min since ignition; the others
/// are named on stderr.
/// `--keep-fuel-choices`: only where members have fuel swaps (probability `p`) and observations
/// to learn them from.
fn keep_fuel_choices(a: &ForecastArgs, p: f64) -> Result<bool> {
    if a.keep_fuel_choices && !(p > 0.0 && a.observe.is_some()) {
        return Err(Error::usage(
            "--keep-fuel-choices",
            "applies where the members have fuel swaps (--fuel-swap P, or the loop's) and --observe something to learn them from",
        ));
    }
    Ok(a.keep_fuel_choices)
}

fn read_observations_on_landscape(
    path: &Path,
    land: &Landscape,
    frame: Point,
    (start_min, end_min): (f64, f64),
) -> Result<Vec<TimedObservation>> {
    let file = path.display();
    let project = wgs84_to_frame("--observe", path, land, frame)?;
    let (observations, notices) = firefront::vector_input::read_observations_geojson(path, project)
        .map_err(|e| super::forecast::flag_error("--observe", super::forecast::OBSERVE_EXPECTED, e))?;
    for n in notices {
        eprintln!("notice: --observe {file}: {n}");
    }
    Ok(super::forecast::observations_in_window(observations, start_min, end_min))
}

/// The assets of `--assets FILE` (WGS84 GeoJSON) in the forecast's frame (`frame`: the
/// landscape's CRS point at the frame's (0, 0)), with a notice for what the reader dropped and
/// for each asset wholly off the landscape; their arrival-time tracker checked against the
/// memory budget for `members`.
fn read_assets_on_landscape(path: &Path, land: &Landscape, frame: Point, members: usize) -> Result<Vec<Asset>> {
    let file = path.display();
    let project = wgs84_to_frame("--assets", path, land, frame)?;
    let (assets, notices) = firefront::vector_input::read_assets_geojson(path, project)
        .map_err(|e| super::forecast::flag_error("--assets", super::forecast::ASSETS_EXPECTED, e))?;
    for n in notices {
        eprintln!("notice: --assets {file}: {n}");
    }
    let g = &land.grid;
    let extent = firefront::geometry::Aabb::new(pt(0.0, 0.0), pt(g.x_max_m() - g.x_min_m, g.y_max_m() - g.y_min_m));
    for a in &assets {
        if !a.shape.bbox().overlaps(&extent) {
            eprintln!(
                "notice: --assets {file}: `{}` lies off the landscape {}; no fire reaches it",
                a.name, land.source
            );
        }
    }
    if !assets.is_empty() {
        firefront::budget::check(
            "--assets",
            &format!("the arrival times of {members} members at {} assets", assets.len()),
            firefront::ensemble::assets::AssetTracker::bytes(assets.len(), members),
        )?;
    }
    Ok(assets)
}

/// Members that `--observe` can teach, all at `ring`: their parameters drawn from `prior` and
/// their moisture factors as the forecast draws them (from `seed`), within the memory budget.
fn learnable_start(
    ring: &[Point],
    members: usize,
    prior: &ParameterPrior,
    domain_m: f64,
    seed: u64,
    lf: &LandscapeForecast,
) -> Result<firefront::ensemble::from_monitor::AssimilatedStart> {
    // the moisture factors (two per moisture group) ride along with the parameters
    super::forecast::check_observe_members(members, prior, domain_m, 2 * lf.moisture_groups())?;
    Ok(firefront::ensemble::from_monitor::AssimilatedStart {
        rings: vec![ring.to_vec(); members],
        parameters: MemberParameters::draw(prior, domain_m, seed, members),
        prior: *prior,
        moisture_factors: Some((0..members as u64).flat_map(|m| lf.member_factors(seed, m)).collect()),
        moisture_pairs_per_member: lf.moisture_groups(),
        fuel_choices: None,
        fuel_latents: None,
        shifts: None,
    })
}

/// The horizon, cells and snapshot interval of a forecast on a landscape.
fn check_lengths(a: &ForecastArgs, horizon_min: f64) -> Result<()> {
    positive("--horizon-min", horizon_min)?;
    check_range("--horizon-min", horizon_min, 0.0, firefront::ensemble::from_monitor::MAX_T_MIN, "min")?;
    positive("--cell-m", a.cell_m)?;
    positive("--field-cell-m", a.field_cell_m)?;
    positive("--snapshot-every-min", a.snapshot_every_min)
}

/// The flags of the paper's forecast that have no meaning on a landscape.
fn paper_only_flag(a: &ForecastArgs) -> Option<&'static str> {
    [
        (a.scenario.is_some(), "--scenario"),
        (a.from_monitor.is_some(), "--from-monitor"),
        (a.from_min.is_some(), "--from-min"),
        (a.start.is_some(), "--start"),
        (a.fields.is_some(), "--fields"),
    ]
    .into_iter()
    .find_map(|(given, flag)| given.then_some(flag))
}

/// Moistures per fuel model as summaries and states write them: `{"code": [1h, 10h, 100h, herb,
/// woody]}`, % (`{}` for one set).
pub fn moisture_by_model_json(by_model: &std::collections::BTreeMap<u16, FuelMoisture>) -> serde_json::Value {
    by_model
        .iter()
        .map(|(code, m)| (code.to_string(), json!([m.m1h_pct, m.m10h_pct, m.m100h_pct, m.herb_pct, m.woody_pct])))
        .collect::<serde_json::Map<_, _>>()
        .into()
}

/// The crown fire setting as summaries and states write it: null for surface fire only, else
/// `{method, foliar_moisture_pct}` (crown fire where the landscape has a canopy).
pub fn crown_json(options: &LandscapeOptions) -> serde_json::Value {
    if !options.crown_fire {
        return serde_json::Value::Null;
    }
    json!({
        "method": options.crown_method.name(),
        "foliar_moisture_pct": options.foliar_moisture_pct,
    })
}

/// What the kernel computes per vertex (summary.json → `kernel`).
pub fn kernel_physics(options: &LandscapeOptions, land: &Landscape) -> String {
    match (options.crown_fire && land.has_canopy, options.crown_method) {
        (false, _) => "landscape surface fire (Rothermel per vertex; no crown fire)".into(),
        (true, CrownMethod::ScottReinhardt) => "landscape fire (Rothermel surface fire per vertex; crown fire by \
             Van Wagner 1977 initiation and Rothermel 1991 / Scott & Reinhardt 2001 rates)"
            .into(),
        (true, CrownMethod::Finney) => "landscape fire (Rothermel surface fire per vertex; crown fire by Van Wagner \
             1977 initiation and Rothermel 1991 rates with Van Wagner's crown fraction burned, as Finney 1998)"
            .into(),
        (true, CrownMethod::Cruz) => "landscape fire (Rothermel surface fire per vertex; crown fire by Van Wagner \
             1977 initiation and Cruz et al. 2005 rates)"
            .into(),
    }
}

/// The usage error of a point `flag` put off the landscape.
pub fn off_landscape(flag: &str, p: Point, land: &Landscape) -> Error {
    let g = &land.grid;
    Error::usage(
        flag,
        format!(
            "({}, {}) is not on the landscape (x {}..{}, y {}..{}, its CRS's metres)",
            p.x,
            p.y,
            g.x_min_m,
            g.x_max_m(),
            g.y_min_m,
            g.y_max_m()
        ),
    )
}

/// Whether cells of fuel code `code` can burn: a built-in burnable model, or one of the custom
/// models' `custom_codes`.
pub fn burnable_code(code: u16, custom_codes: &[u16]) -> bool {
    firefront::behave::fuel_models::burnable_code(code, custom_codes)
}

/// The ignition point (CRS m): the flags', the demo's, or the burnable cell nearest the centre
/// (`custom_codes`: the custom fuel models', which burn).
pub fn ignition_point(
    x_m: Option<f64>,
    y_m: Option<f64>,
    land: &Landscape,
    custom_codes: &[u16],
    notices: &mut Vec<String>,
) -> Result<Point> {
    let g = land.grid;
    let burnable = |i: usize| burnable_code(land.fuel_model[i], custom_codes);
    let p = match (x_m, y_m) {
        (Some(x), Some(y)) => pt(x, y),
        (None, None) if land.source == "demo" => {
            let (dx, dy) = firefront::landscape::demo::DEMO_IGNITION_M;
            let p = pt(g.x_min_m + dx, g.y_min_m + dy);
            notices.push(format!("no ignition given: the demo's, at ({:.1}, {:.1}), south-west of its lake", p.x, p.y));
            p
        }
        (None, None) => {
            let (cc, cr) = (g.ncols as i64 / 2, g.nrows as i64 / 2);
            let i = (0..g.len())
                .filter(|&i| burnable(i))
                .min_by_key(|&i| {
                    let (c, r) = g.col_row(i);
                    let (dc, dr) = (c as i64 - cc, r as i64 - cr);
                    (dc * dc + dr * dr, i)
                })
                .ok_or_else(|| Error::Invalid {
                    path: land.source.clone(),
                    problems: vec!["no burnable cell on the landscape".into()],
                })?;
            let (c, r) = g.col_row(i);
            let (x, y) = g.centre(c, r);
            notices.push(format!("no ignition given: at ({x:.1}, {y:.1}), the burnable cell nearest the centre"));
            pt(x, y)
        }
        _ => return Err(Error::usage("--ignition-x-m/--ignition-y-m", "give both coordinates")),
    };
    let flag = "--ignition-x-m/--ignition-y-m";
    match g.index(p.x, p.y) {
        None => Err(off_landscape(flag, p, land)),
        Some(i) if !burnable(i) => Err(Error::usage(
            flag,
            format!("({:.1}, {:.1}) is on non-burnable ground (fuel code {})", p.x, p.y, land.fuel_model[i]),
        )),
        Some(_) => Ok(p),
    }
}

/// The dead moistures conditioned through the stream (as `spread` does, by default when it has
/// temperatures): the members' moistures are one set, so the periods of `lf` (every
/// `--moisture-every-min` of spread's, 15 min) take the conditioned moistures of the landscape's
/// most common site class and of its most common burnable fuel model's initial values, and
/// `lf.sites` gives every other (fuel model, site class) its own as a multiple of them. What
/// `forecast.json` says of it, if anything was conditioned.
fn conditioned_periods(
    files: &super::forecast_landscape_inputs::ResolvedInputs,
    land: &firefront::landscape::Landscape,
    table: &firefront::weather::MoistureTable,
    horizon_min: f64,
    lf: &mut LandscapeForecast,
    notices: &mut Vec<String>,
) -> Result<Option<serde_json::Value>> {
    let Some((w, _)) = &files.stream else { return Ok(None) };
    let flags = super::spread_landscape::ConditioningFlags {
        dead_moisture: files.run.dead_moisture,
        latitude_deg: files.run.latitude_deg,
        ..Default::default()
    };
    let custom_codes = files.custom_codes();
    let burnable = |code: u16| burnable_code(code, &custom_codes);
    // the models members burn in place of the map's get their initial moistures' sets too
    let swapped =
        firefront::ensemble::fuel_swap::swap_targets(&land.fuel_model, lf.fuel_swap_probability, &custom_codes);
    let other = firefront::conditioning::OtherCodes { per_cell: None, anywhere: &swapped };
    let Some((c, every, mut facts)) =
        super::spread_landscape::conditioned_moisture(&flags, land, other, w, table, burnable, horizon_min, notices)?
    else {
        return Ok(None);
    };
    let (site, share) = c.most_common_site();
    let code = land.most_common_code(burnable);
    let s = &c.sites[site as usize];
    notices.push(format!(
        "the members' conditioned dead moistures are fuel model {code}'s at the most common site class ({:.0} m, slope {}°, aspect {}°, cover {} %; {:.0} % of the burnable cells), and every other (fuel model, site class) its own through the kernel's fuel table, as `spread` conditions each class",
        s.elevation_m, s.slope_deg, s.aspect_deg, s.canopy_cover_pct, 100.0 * share
    ));
    if let Some(o) = facts.as_object_mut() {
        o.insert("site_class".into(), serde_json::json!({ "elevation_m": s.elevation_m, "slope_deg": s.slope_deg, "aspect_deg": s.aspect_deg, "canopy_cover_pct": s.canopy_cover_pct, "share_of_burnable_cells": share }));
        o.insert("fuel_model".into(), serde_json::json!(code));
        o.insert("per_site_class".into(), serde_json::json!(true));
    }
    let sites = firefront::ensemble::landscape_forecast::SiteConditioning {
        moisture: std::sync::Arc::new(c),
        table: table.clone(),
        members_code: code,
        members_site: site,
        every_min: every,
    };
    lf.moisture_periods = sites.member_periods(&table.for_model(code), 1.0, horizon_min);
    lf.sites = Some(sites);
    Ok(Some(facts))
}

/// A state's latent fuel-choice values make the choices its members burn (`fuel_models`) at
/// the loop's swap probability `p`; the first member and model where one does not is named.
fn check_carried_latents(e: &firefront::ensemble::from_monitor::AssimilatedStart, p: f64, shown: &str) -> Result<()> {
    use firefront::ensemble::fuel_swap::choice_of_latent;
    let (Some(c), Some(choices)) = (&e.fuel_latents, &e.fuel_choices) else { return Ok(()) };
    for (m, (zm, pairs)) in c.z.iter().zip(choices).enumerate() {
        for (k, (&code, order)) in c.codes.iter().zip(&c.orders).enumerate() {
            let burned = pairs.iter().find(|x| x.0 == code).map_or(code, |x| x.1);
            let chosen = choice_of_latent(code, zm[k], p, order);
            if chosen != burned {
                return Err(Error::Invalid {
                    path: shown.to_string(),
                    problems: vec![format!(
                        "ensemble.members[{m}].fuel_latents[{k}]: {} chooses fuel model {chosen} for {code} at \
                         landscape.fuel_swap_probability {p}, but the member's fuel_models burn {burned}",
                        zm[k]
                    )],
                });
            }
        }
    }
    Ok(())
}

// Long by design: the flags checked in --help order, then the config, the run and the files.
pub fn run(a: &ForecastArgs) -> Result<()> {
    if let Some(flag) = paper_only_flag(a) {
        return Err(Error::usage(flag, "does not apply to a forecast on a landscape (--landscape)"));
    }
    if a.members == 0 || a.members > 65_536 {
        return Err(Error::usage("--members", format!("must be between 1 and 65536 (got {})", a.members)));
    }
    let files = super::forecast_landscape_inputs::resolve(a)?;
    let horizon_min = files.horizon_min.unwrap_or(super::forecast::DEFAULT_HORIZON_MIN);
    check_lengths(a, horizon_min)?;
    let perturb = super::forecast::perturbation_flags(a)?;
    firefront::limits::in_range(a.snapshot_every_min, 0.0, horizon_min.max(1.0), false)
        .map_err(|m| Error::usage("--snapshot-every-min", m))?;
    let moisture_log_std = files.run.moisture_log_std()?;
    let mut notices = Vec::new();
    let stream_moistures_throughout =
        files.stream.as_ref().is_some_and(|(w, _)| w.periods.iter().all(|p| p.moisture.is_some()));
    let mut weather = {
        // (with a stream or an inputs file's moistures, the defaults' notices do not apply)
        let mut wn = Vec::new();
        let w = files.run.weather(&mut wn)?;
        notices.extend(wn.into_iter().filter(|n| {
            !(files.stream.is_some() && n.starts_with("no wind given")
                || (files.inline_moisture.is_some() || stream_moistures_throughout)
                    && n.starts_with("no fuel moistures given"))
        }));
        w
    };
    if let Some((t, path)) = &files.inline_moisture {
        // (only where no moisture flag was given: apply_farsite_inputs keeps the flags' then)
        weather.moisture = t.table.default;
        weather.moisture_by_model = t.table.by_model.clone();
        weather.fms = Some((path.clone(), t.default_given));
    }
    if files.stream.is_some() && weather.midflame {
        return Err(Error::usage(
            "--wind-midflame-m-s",
            "the wind comes from --weather (20-ft winds); give one or the other",
        ));
    }
    let options = files.run.options(&weather)?;
    let custom_codes = files.custom_codes();
    let mut land = open_for_kernel(&files.landscape, &custom_codes, &mut notices)?;
    super::forecast_landscape_inputs::apply_barriers(files.barriers.as_deref(), &mut land, &mut notices)?;
    weather.check_fms_covers(&land)?;
    let grids = super::forecast_landscape_inputs::wind_grids(&files, weather.midflame)?.map(std::sync::Arc::new);
    let moisture_table = weather.moisture_table();
    let LandscapeWeather { midflame, moisture, waf, .. } = weather;
    let (wind_m_s, from_deg) = match &files.stream {
        // (a stream's first period stands for it where one wind is written)
        Some((w, _)) => (w.periods[0].wind_20ft_m_per_s, w.periods[0].wind_from_deg),
        None => (weather.wind_m_s, weather.from_deg),
    };
    // the strongest wind the members perturb: the stream's and the grids'
    let strongest_m_s = match &files.stream {
        Some((w, _)) => w.periods.iter().map(|p| p.wind_20ft_m_per_s).fold(0.0, f64::max),
        None => wind_m_s,
    };
    let strongest_m_s = grids.as_ref().map_or(strongest_m_s, |g| g.strongest_m_per_s().max(strongest_m_s));
    let cell = land.grid.cell_m;
    let mut lf = LandscapeForecast::new(&land, options, moisture_table, moisture_log_std);
    lf.custom_fuels = files.custom_fuels.clone();
    lf.fuel_swap_probability = check_range("--fuel-swap", a.fuel_swap.unwrap_or(0.0), 0.0, 1.0, "")?;
    lf.fuel_choices_kept = keep_fuel_choices(a, lf.fuel_swap_probability)?;
    // moistures per fuel model where an observation can teach them
    if let Some(r) = files.run.moisture_model_correlation(a.observe.is_some())? {
        lf.moisture_group_codes =
            firefront::ensemble::landscape_forecast::moisture_group_codes_of(&land, &lf.custom_fuels);
        lf.moisture_model_correlation = r;
        check_learned_models(&lf.moisture_group_codes)?;
    }
    if let Some((w, _)) = &files.stream {
        if w.periods.iter().any(|p| p.moisture.is_some()) {
            lf.moisture_periods = w.periods.iter().map(|p| (p.start_min.max(0.0), p.moisture)).collect();
        }
        lf.weather_changes_min = w.wind_periods().iter().map(|p| p.0).filter(|&t| t > 0.0).collect();
    }
    if let Some(g) = &grids {
        lf.weather_changes_min.extend(g.periods.iter().map(|p| p.start_min).filter(|&t| t > 0.0));
        lf.weather_changes_min.sort_by(f64::total_cmp);
        lf.weather_changes_min.dedup();
    }
    lf.burn_periods = files.burn_periods_min.clone().map(firefront::fire::burn_periods::BurnPeriods::new);
    let table = lf.moisture.clone();
    let conditioning = conditioned_periods(&files, &land, &table, horizon_min, &mut lf, &mut notices)?;
    let (ignition_rings, ignition_point_m) = super::forecast_landscape_inputs::start_rings(
        &files,
        &land,
        (IGNITION_RADIUS_M, IGNITION_VERTICES),
        &mut notices,
    )?;
    // every member carries every fire from the start
    let start_vertices: usize = ignition_rings.iter().map(Vec::len).sum();
    firefront::budget::check(
        "--members",
        &format!("the start perimeters of {} members ({start_vertices} vertices each)", a.members.max(2)),
        a.members.max(2) as f64 * start_vertices as f64 * firefront::ensemble::engine::MEMBER_VERTEX_BYTES,
    )?;
    let domain_m = lf.domain_m();
    check_grid_cells(a, domain_m)?;
    let cells = (domain_m / a.cell_m).ceil().powi(2);
    firefront::budget::check(
        "--members",
        &format!("the arrival bits of {} members over {cells} cells", a.members),
        a.members as f64 * (cells / 8.0).ceil(),
    )?;
    let seed = a.seed.unwrap_or(1);
    let frame = lf.frame_origin();
    // with --observe: members with learnable parameters, drawn from the loop's landscape prior,
    // with its local factors by place (on the moistures by default)
    let (local_on, local_log_std) = files.run.local_factor(a.observe.is_some())?;
    let prior = ParameterPrior { local_log_std, ..ParameterPrior::default().on_landscape() };
    lf.local_factor_on_moisture = local_on == firefront::mission::landscape::LocalFactorOn::Moisture;
    let observations = match &a.observe {
        Some(path) => {
            check_memories(a)?;
            read_observations_on_landscape(path, &land, frame, (0.0, horizon_min))?
        }
        None => Vec::new(),
    };
    // the time step: the fastest head crosses at most a third of a cell per step (with
    // --observe, the prior's wind: its local speed factor at 2 σ and its offset's σ; and its
    // local factors at 2 σ: moistures that much drier beside the members' 3 σ, or a rate that
    // much faster)
    let fastest = match &a.observe {
        None => fastest_head_m_per_min(&land, &lf, strongest_m_s, a.wind_speed_std),
        Some(_) => {
            let mut bound = lf.clone();
            if lf.local_factor_on_moisture {
                bound.moisture_log_std += 2.0 * local_log_std / 3.0;
            }
            let rate = if lf.local_factor_on_moisture { 1.0 } else { (2.0 * local_log_std).exp() };
            rate * fastest_head_m_per_min(
                &land,
                &bound,
                strongest_m_s * (2.0 * prior.local_speed_log_std).exp(),
                prior.wind_speed_std_m_per_s,
            )
        }
    }
    .max(1e-3);
    // (times the members' largest R factor: the kernel scales its Rothermel rate by it; the
    // members with learnable parameters of --observe have none), and a whole number of steps in
    // every scored lead (30 min), so the leads and a horizon of whole half hours end on a step
    let factor = match &a.observe {
        None => largest_member_factor(&perturb, seed, a.members, domain_m),
        Some(_) => 1.0,
    };
    let lead_s = 60.0 * firefront::ensemble::forecast::LEAD_EVERY_MIN;
    let dt_s = lead_s / (lead_s / (60.0 * cell / 3.0 / (fastest * factor)).clamp(1.0, 60.0)).ceil();
    if horizon_min * 60.0 <= dt_s {
        return Err(Error::usage("--horizon-min", format!("must be longer than one time step ({dt_s:.1} s)")));
    }
    let in_frame = |r: &Vec<Point>| -> Vec<Point> { r.iter().map(|p| pt(p.x - frame.x, p.y - frame.y)).collect() };
    let start_ring = in_frame(&ignition_rings[0]);
    let more_fires: Vec<Vec<Point>> = ignition_rings[1..].iter().map(in_frame).collect();
    let assets = match &a.assets {
        Some(path) => read_assets_on_landscape(path, &land, frame, a.members.max(2))?,
        None => Vec::new(),
    };
    // the wind the members perturb: steady, or the stream's periods, and the grids' where they
    // cover the landscape; R here is only the kernel grid's reach (the landscape kernel
    // computes R itself)
    let inputs = match &files.stream {
        Some((w, _)) => firefront::field::schedule::wind_stream_inputs(fastest, &w.wind_periods()),
        None => FireInputs::uniform(fastest, wind_m_s, (from_deg + 180.0).to_radians()),
    };
    let inputs = match &grids {
        Some(g) => firefront::weather::gridded::GridWindField::inputs(inputs, g, frame),
        None => inputs,
    };
    let assimilated = match &a.observe {
        None => None,
        Some(_) => {
            let members = a.members.max(2);
            let start = learnable_start(&start_ring, members, &prior, domain_m, seed, &lf)?;
            eprintln!(
                "forecast: --observe: {members} members drawn from the assimilation's landscape prior (wind speed and \
                 direction offsets, local wind fields, moisture factors of --moisture-log-std {moisture_log_std}, \
                 and local factors by place on the {} of --local-log-std {local_log_std}); --wind-speed-std and \
                 --wind-dir-std-deg are not used",
                local_on.name()
            );
            Some(start)
        }
    };
    let cfg = ForecastConfig {
        start_ring,
        more_fires,
        start_t_min: 0.0,
        horizon_min,
        members: a.members,
        seed,
        perturb,
        inputs,
        truth: None,
        step: StepParams {
            dt_s,
            lb_max: options.surface.lb_max,
            rediscretise: RediscretiseParams { omega_m: cell, merge_fraction: 0.1 },
            domain_m,
        },
        field_cell_m: a.field_cell_m,
        field_refresh_min: a.field_refresh_min,
        grid_cell_m: a.cell_m,
        snapshot_every_min: a.snapshot_every_min,
        assimilated,
        memory: match &a.observe {
            Some(_) => ParameterMemory { ros_min: a.ros_memory(false), wind_min: a.wind_memory(false) },
            None => Default::default(),
        },
        turns: Default::default(),
        assets,
        observations,
        observe: ObserveSettings::on_landscape(cell),
    };
    for n in &notices {
        eprintln!("notice: {n}");
    }
    let out = prepare_out_dir(&a.out, "--out")?;
    let (mut backend, notice) = Backend::select(a.backend)?;
    if let Some(n) = notice {
        eprintln!("{n}");
    }
    let r = run_forecast_with(&cfg, &mut backend, Some(&lf))?;
    let staged = firefront::staged::Staged::new(&out)?;
    let weather = json!({
        "wind_m_per_s": wind_m_s,
        "wind_height": if midflame { "midflame" } else { "20ft" },
        "wind_from_deg": from_deg,
        // null: per cell from the fuel depth and canopy
        "waf": waf,
        "fuel_moisture_pct": [moisture.m1h_pct, moisture.m10h_pct, moisture.m100h_pct, moisture.herb_pct, moisture.woody_pct],
        // the models with their own moistures (`--fms`), by fuel model code; the members'
        // factors scale them too
        "fuel_moisture_pct_by_model": moisture_by_model_json(&lf.moisture.by_model),
        "fms": weather.fms.as_ref().map(|(p, _)| p.display().to_string()),
        "moisture_log_std": moisture_log_std,
        // moistures per fuel model: the members' prior correlation between models (null: one
        // factor pair for all) and the model of each member's pairs
        "moisture_model_correlation": (!lf.moisture_group_codes.is_empty()).then_some(lf.moisture_model_correlation),
        "moisture_group_codes": lf.moisture_group_codes,
        // a weather stream the members perturb (null: the steady wind above), its periods, and
        // whether they carry their own moistures; winds on grids
        "stream": files.stream.as_ref().map(|(w, source)| json!({
            "file": source,
            "periods": w.wind_periods().len(),
            "moistures_per_period": !lf.moisture_periods.is_empty(),
            "dead_moisture": conditioning.clone().unwrap_or_else(|| json!({ "conditioned": false })),
        })),
        "wind_grids": files.wind_grids.as_ref().map(|p| p.display().to_string()),
        "clock_start": files.clock_start,
        "burn_periods_min": lf.burn_periods.as_ref().map(|b| b.windows().to_vec()),
        "custom_fuel_models": files.custom_codes(),
        // fuel-map error: the probability that a member burns a standard model as a neighbour
        // in its type (0: never)
        "fuel_swap_probability": lf.fuel_swap_probability,
        "barriers": files.barriers.as_ref().map(|p| p.display().to_string()),
        "crown_fire": crown_json(&lf.options),
        // the ignition point, or null for an ignition polygon or several fires (`ignition_file`)
        "ignition_m": ignition_point_m.map(|p| [p.x, p.y]),
        "ignition_file": files.ignition.as_ref().map(|p| p.display().to_string()),
        // the fires every member starts from (`perimeters_probability.geojson` → `start`)
        "ignition_fires": 1 + cfg.more_fires.len(),
    });
    // with --observe: the prior the members were drawn from, the update's settings and what
    // each observation did
    let observations = a.observe.as_ref().map(|p| {
        json!({
            "file": p.display().to_string(),
            "prior": prior,
            // what the prior's local factors (σ `prior.local_log_std`) scale
            "local_factor": local_on.name(),
            "parameter_memory_min": cfg.memory,
            "settings": cfg.observe,
            "analyses": r.analyses,
        })
    });
    write_outputs(
        staged.dir(),
        &land,
        &cfg,
        &r,
        frame,
        &lf.options,
        weather,
        observations,
        files.clock_start.as_deref(),
    )?;
    staged.commit()?;
    let t = &r.timings;
    println!(
        "forecast on landscape {}: {} members × {} steps (Δt {:.1} s) to t = {:.1} min on {}{} in {:.2} s (kernel {:.3} s, transfers {:.3} s, topology {:.3} s)",
        land.source,
        r.members,
        r.steps,
        cfg.step.dt_s,
        r.end_t_min,
        r.backend,
        r.adapter.as_ref().map(|a| format!(" ({}, {})", a.name, a.device_type)).unwrap_or_default(),
        r.wall_s,
        t.kernel_s,
        t.upload_s + t.download_s,
        t.topology_s
    );
    print_analyses(&r);
    for asset in &r.assets {
        println!("{}", super::forecast::asset_line(asset, r.members));
    }
    println!(
        "wrote {}/burn_probability.asc, .png, arrival_p{{10,50,90}}_min.asc, perimeters_probability.csv/.geojson, forecast.json",
        out.display()
    );
    Ok(())
}

/// One line per observation assimilated (`--observe`).
fn print_analyses(r: &ForecastResult) {
    for o in &r.analyses {
        let [dead, live] = o.mean_moisture_factors.unwrap_or([f64::NAN; 2]);
        println!(
            "observed {} at t = {} min (features[{}]): {} probes, fronts {:.0} m RMS from it before; mean moisture \
             factors now dead {dead:.3}, live {live:.3}, wind direction offset {:+.1}°",
            o.what(),
            firefront::limits::fmt(o.t_min),
            o.feature,
            o.probes,
            o.rms_offset_before_m,
            o.mean_wind_dir_add_deg
        );
    }
}

/// The forecast's files, as `forecast` writes them, shifted from the forecast's frame to the
/// landscape's CRS.
fn write_outputs(
    out: &Path,
    land: &Landscape,
    cfg: &ForecastConfig,
    r: &ForecastResult,
    frame: Point,
    options: &LandscapeOptions,
    weather: serde_json::Value,
    observations: Option<serde_json::Value>,
    clock_start: Option<&str>,
) -> Result<()> {
    let w = r.window;
    // clock times beside minutes since ignition, where the run has a clock
    let clock = |t_min: f64| clock_start.and_then(|c| firefront::weather::clock::clock_after(c, t_min));
    let grid = GridSpec { x0_m: r.grid.x0_m + frame.x, y0_m: r.grid.y0_m + frame.y, ..r.grid };
    let prj = land.crs.as_ref().map(|c| c.to_esri_wkt());
    let write_grid = |name: &str, text: String| -> Result<()> {
        write_atomic(&out.join(name), text.as_bytes())?;
        if let Some(p) = &prj {
            write_atomic(&out.join(Path::new(name).with_extension("prj")), p.as_bytes())?;
        }
        Ok(())
    };
    write_grid("burn_probability.asc", esri_ascii(&grid, w, &r.probability, 4))?;
    let starts: Vec<&[Point]> =
        std::iter::once(cfg.start_ring.as_slice()).chain(cfg.more_fires.iter().map(Vec::as_slice)).collect();
    firefront::output::plot::burn_probability_png(&out.join("burn_probability.png"), r, &starts)?;
    let mut grids = Vec::new();
    for (q, g) in &r.arrival_quantiles {
        let name = format!("arrival_p{:02}_min.asc", (q * 100.0).round() as u32);
        write_grid(&name, esri_ascii(&grid, w, g, 2))?;
        grids.push(name);
    }
    let mut csv = String::from("level,name,polygon,ring,vertex,x_m,y_m\n");
    for lp in &r.contours {
        let name = format!("P{:02}", (lp.level * 100.0).round() as u32);
        for (k, poly) in lp.polygons.iter().enumerate() {
            for (j, ring) in std::iter::once(&poly.outer).chain(&poly.holes).enumerate() {
                for (v, p) in ring.iter().enumerate() {
                    csv.push_str(&format!(
                        "{},{name},{k},{j},{v},{:.3},{:.3}\n",
                        lp.level,
                        p.x + frame.x,
                        p.y + frame.y
                    ));
                }
            }
        }
    }
    // the truth at the horizon (a continuation of a monitoring run), level empty; a polygon
    // per true fire
    for (k, tr) in r.truth_final.iter().flatten().enumerate() {
        for (v, p) in tr.iter().enumerate() {
            csv.push_str(&format!(",true,{k},0,{v},{:.3},{:.3}\n", p.x + frame.x, p.y + frame.y));
        }
    }
    write_atomic(&out.join("perimeters_probability.csv"), csv.as_bytes())?;
    // GeoJSON (WGS84) needs the landscape's CRS
    match &land.crs {
        Some(crs) => {
            let shift = |r: &[Point]| r.iter().map(|p| pt(p.x + frame.x, p.y + frame.y)).collect::<Vec<Point>>();
            let mut features = Vec::new();
            for lp in &r.contours {
                let polygons: Vec<Polygon> = lp
                    .polygons
                    .iter()
                    .map(|poly| Polygon {
                        outer: shift(&poly.outer),
                        holes: poly.holes.iter().map(|h| shift(h)).collect(),
                    })
                    .collect();
                let name = format!("P{:02}", (lp.level * 100.0).round() as u32);
                features.push(geojson::multipolygon_feature(
                    crs,
                    &polygons,
                    json!({ "name": name, "level": lp.level, "t_min": r.end_t_min, "clock": clock(r.end_t_min) }),
                ));
            }
            if let Some(fires) = &r.truth_final {
                let truth: Vec<Polygon> =
                    fires.iter().map(|tr| Polygon { outer: shift(tr), holes: Vec::new() }).collect();
                features.push(geojson::multipolygon_feature(
                    crs,
                    &truth,
                    json!({ "name": "true", "t_min": r.end_t_min, "clock": clock(r.end_t_min) }),
                ));
            }
            let start: Vec<Polygon> = std::iter::once(&cfg.start_ring)
                .chain(&cfg.more_fires)
                .map(|r| Polygon { outer: shift(r), holes: Vec::new() })
                .collect();
            features.push(geojson::multipolygon_feature(
                crs,
                &start,
                json!({ "name": "start", "t_min": cfg.start_t_min, "clock": clock(cfg.start_t_min) }),
            ));
            let fc = geojson::collection(features);
            write_atomic(
                &out.join("perimeters_probability.geojson"),
                serde_json::to_string(&fc).expect("json").as_bytes(),
            )?;
        }
        None => eprintln!("notice: the landscape has no CRS: no perimeters_probability.geojson (WGS84)"),
    }
    let (c0, c1, r0, r1) = w;
    let sub = grid.crop(c0, c1, r0, r1);
    let t = &r.timings;
    let mut doc = json!({
        "backend": r.backend,
        "adapter": r.adapter.as_ref().map(|a| json!({ "name": a.name, "type": a.device_type, "api": a.backend, "driver": a.driver })),
        "kernel": kernel_physics(options, land),
        "landscape": land.source,
        "crs": land.crs.as_ref().map(|c| c.name.clone()),
        "members": r.members,
        "steps": r.steps,
        "dt_s": cfg.step.dt_s,
        "omega_m": cfg.step.rediscretise.omega_m,
        "seed": cfg.seed,
        "start_t_min": cfg.start_t_min,
        "end_t_min": r.end_t_min,
        "horizon_min": cfg.horizon_min,
        "weather": weather,
        "perturbation": cfg.perturb,
        "grid": { "cell_m": sub.cell_m, "xll_m": sub.x0_m, "yll_m": sub.y0_m, "ncols": sub.nx, "nrows": sub.ny,
                  "frame": "the landscape's CRS, m",
                  "arrival_unit": "min since ignition", "files": grids,
                  "masked": "cells whose centre cannot burn (non-burnable fuel, no data, off the landscape): probability 0, no arrival" },
        // with a truth (a continuation of a monitoring run): its skill, at the horizon and by lead
        "skill": r.skill,
        "skill_by_lead": r.leads,
        "vertex_steps": r.vertex_steps,
        "final_vertices": { "min": r.final_vertices.0, "mean": r.final_vertices.1, "max": r.final_vertices.2 },
        "timings_s": {
            "gpu_kernel": if r.adapter.is_some() { t.kernel_s } else { 0.0 },
            "cpu_kernel": if r.adapter.is_none() { t.kernel_s } else { 0.0 },
            "transfers": t.upload_s + t.download_s,
            "cpu_topology": t.topology_s,
            "rasterise": r.accumulate_s,
            "ensemble_wall": r.ensemble_s,
            "wall": r.wall_s,
        },
    });
    if let (Some(o), Some(map)) = (observations, doc.as_object_mut()) {
        map.insert("observations".into(), o);
    }
    if !cfg.assets.is_empty() {
        let with_clocks = |a: &firefront::ensemble::assets::AssetResult| {
            let mut v = super::forecast::asset_json(a);
            if clock_start.is_some() {
                for (q, t) in &a.arrival_quantiles_min {
                    v[format!("arrival_p{:02}_clock", (q * 100.0).round() as u32)] = json!(t.and_then(clock));
                }
                if let Some(t) = a.true_arrival_min {
                    v["true_arrival_clock"] = json!(t.and_then(clock));
                }
            }
            v
        };
        doc["assets"] = serde_json::Value::Array(r.assets.iter().map(with_clocks).collect());
    }
    if let Some(c) = clock_start {
        doc["clock_start"] = json!(c);
        doc["start_clock"] = json!(clock(cfg.start_t_min));
        doc["end_clock"] = json!(clock(r.end_t_min));
        if let Some(leads) = doc["skill_by_lead"].as_array_mut() {
            for l in leads {
                let t = l["t_min"].as_f64();
                l["clock"] = json!(t.and_then(clock));
            }
        }
    }
    write_atomic(&out.join("forecast.json"), serde_json::to_string_pretty(&doc).expect("json").as_bytes())?;
    Ok(())
}

/// `forecast --from-monitor DIR` on a `monitor --landscape` run: its assimilated ensemble
/// continues on the landscape (the kernel's landscape mode, each member at the moistures it had
/// in the loop, its learned parameters relaxing as in any continuation) on the run's historical
/// wind, and is scored against the run's truth carried on (the same landscape, true wind and
/// model as the loop's). Outputs as `forecast --landscape` writes them, in the landscape's CRS,
/// with the skill.
// Long by design: the refused flags, the landscape rebuilt, the config, the run and its files.
pub fn run_from_monitor(
    a: &ForecastArgs,
    dir: &Path,
    m: firefront::ensemble::from_monitor::MonitorStart,
) -> Result<()> {
    use firefront::ensemble::forecast::TruthSpec;
    use firefront::mission::landscape::LandscapeSetup;
    let refused = [
        (a.scenario.is_some(), "--scenario"),
        (a.fields.is_some(), "--fields"),
        (a.seed.is_some(), "--seed"),
        (a.fuel_swap.is_some(), "--fuel-swap"),
    ];
    if let Some((_, flag)) = refused.iter().find(|(given, _)| *given) {
        return Err(Error::usage(
            *flag,
            "does not apply to a continuation of a `monitor --landscape` run (its state gives the landscape, \
             the fields, the seed the members' moistures and perturbations are drawn from, and their fuel swaps: \
             `monitor --fuel-swap`)",
        ));
    }
    let shown = dir.join("state.json").display().to_string();
    let (Some(l), Some(truth_ring), Some(historical)) = (m.landscape, m.truth_ring, m.historical) else {
        return Err(Error::Invalid {
            path: shown,
            problems: vec!["a landscape run's state needs its `landscape`, `true_ring` and `historical`".into()],
        });
    };
    // the assimilated ensemble (the default, where the state has one at the start's time), or
    // fresh members about the SWS perimeter as `forecast --landscape` draws them (`--start sws`,
    // an earlier `--from-min`, a run without an ensemble)
    let ensemble = match (a.start, m.ensemble) {
        (Some(super::forecast::StartChoice::Sws), _) => None,
        (_, Some(e)) => Some(e),
        (Some(super::forecast::StartChoice::Ensemble), None) => {
            return Err(Error::usage(
                "--start ensemble",
                format!(
                    "{shown} holds no assimilated ensemble at {} min (a run of `monitor --landscape … --estimator \
                     ensemble` writes one at its end; an earlier --from-min starts from the SWS snapshot)",
                    firefront::limits::fmt(m.t_min)
                ),
            ))
        }
        (None, None) => None,
    };
    if let Some(e) = &ensemble {
        check_carried_latents(e, l.fuel_swap_probability, &shown)?;
    }
    let perturb = match &ensemble {
        Some(_) => PerturbationSpec::default(),
        None => super::forecast::perturbation_flags(a)?,
    };
    check_memories(a)?;
    check_lengths(a, a.horizon_min())?;
    let s = m.scenario;
    if a.horizon_min() * 60.0 <= s.time.dt_s {
        return Err(Error::usage("--horizon-min", format!("must be longer than one time step ({} s)", s.time.dt_s)));
    }
    let mut notices = Vec::new();
    let custom_codes: Vec<u16> = l.custom_fuels.iter().map(|m| m.number).collect();
    let land = open_for_kernel(&l.source_path, &custom_codes, &mut notices).map_err(|e| match e {
        Error::Invalid { path, mut problems } => {
            problems.push(format!("(the landscape {shown} names in landscape.source_path)"));
            Error::Invalid { path, problems }
        }
        e => e,
    })?;
    let corner = pt(land.grid.x_min_m, land.grid.y_min_m);
    if (corner - l.frame_origin).norm() > 1e-6 {
        return Err(Error::Invalid {
            path: shown,
            problems: vec![format!(
                "landscape.frame_origin_m: ({}, {}) is not the south-west corner of {} now ({}, {}): the landscape changed",
                l.frame_origin.x, l.frame_origin.y, l.source_path, corner.x, corner.y
            )],
        });
    }
    if let Some(&i) = l.barrier_cells.iter().find(|&&i| i >= land.grid.len()) {
        return Err(Error::Invalid {
            path: shown,
            problems: vec![format!(
                "landscape.barrier_cells: cell {i} is past the {} cells of {} now: the landscape changed",
                land.grid.len(),
                l.source_path
            )],
        });
    }
    for n in &notices {
        eprintln!("notice: {n}");
    }
    let [m1h, m10h, m100h, herb, woody] = l.moisture_pct;
    let moisture = FuelMoisture { m1h_pct: m1h, m10h_pct: m10h, m100h_pct: m100h, herb_pct: herb, woody_pct: woody };
    let options = l.options();
    let mut setup = LandscapeSetup::new(
        land,
        options,
        moisture,
        l.moisture_log_std,
        l.wind_m_per_s,
        l.wind_from_deg,
        l.reach_m_per_min,
        l.variability,
    )
    .with_moisture_by_model(l.moisture_by_model.clone())
    .with_moisture_forecast_factor(l.moisture_forecast_factor.0, l.moisture_forecast_factor.1)
    .with_moisture_forecast_factor_by_model(l.moisture_forecast_factor_by_model.clone())
    .with_moisture_model_correlation(l.moisture_model_correlation)
    .with_wind_stream(l.wind_stream.clone())
    .with_barrier_cells(l.barrier_cells.iter().copied())
    .with_custom_fuels(l.custom_fuels.clone())
    .with_burn_periods(l.burn_periods_min.clone())
    .with_true_moisture_by_place(l.true_moisture_by_place)
    .with_local_factor_on(l.local_factor_on)
    .with_fuel_swap(l.fuel_swap_probability);
    // the truth's own fuel map, reopened from where the loop read it
    if let Some(p) = &l.true_landscape {
        let mut tn = Vec::new();
        let t = super::monitor_landscape::open_true_fuel_map(Path::new(p), &setup.land, &custom_codes, &mut tn)
            .map_err(|e| {
                let message = match e {
                    Error::Usage { message, .. } => message,
                    e => e.to_string(),
                };
                Error::Invalid { path: shown.clone(), problems: vec![format!("landscape.true_landscape: {message}")] }
            })?;
        setup = setup.with_true_fuel_map(Some(t));
    }
    // moistures learned per fuel model: the reopened landscape must have the loop's models
    let codes = setup.moisture_group_codes();
    if codes != l.moisture_group_codes {
        return Err(Error::Invalid {
            path: shown,
            problems: vec![format!(
                "landscape.moisture_group_codes: {:?} are not the burnable fuel models of {} now ({codes:?}): the \
                 landscape changed",
                l.moisture_group_codes, l.source_path
            )],
        });
    }
    // the truth's gridded winds, read again from where the loop read them
    if let Some(p) = &l.wind_grids_path {
        let grids = firefront::weather::gridded::read_wind_grids(Path::new(p), None).map_err(|e| match e {
            Error::Invalid { path, mut problems } => {
                problems.push(format!("(the gridded winds {shown} names in landscape.true_wind_grids)"));
                Error::Invalid { path, problems }
            }
            e => e,
        })?;
        setup = setup.with_wind_grids(p.clone(), grids);
    }
    // the loop's conditioned dead moistures, conditioned again from its station's records
    // through the horizon (the same values over the loop's minutes)
    let end_min = m.t_min + a.horizon_min();
    if let Some(c) = &l.dead_moisture {
        let lc = firefront::mission::landscape::LoopConditioning::new(
            &setup,
            c.station.clone(),
            c.latitude_deg,
            c.every_min,
            end_min,
        )
        .map_err(|e| Error::Invalid { path: shown.clone(), problems: vec![format!("landscape.dead_moisture: {e}")] })?;
        setup = setup.with_conditioning(Some(lc));
    }
    let setup = std::sync::Arc::new(setup);
    // the loop's fields, drawn again from its seed (they do not depend on the duration)
    let truth_inputs = setup.true_inputs(s.seed, end_min);
    let factor = s.historical.factor(historical.letter());
    let inputs =
        setup.historical_inputs(&truth_inputs, historical, factor, s.seed, end_min, &s.historical.varying_error());
    let domain_m = setup.domain_m();
    check_grid_cells(a, domain_m)?;
    let members = ensemble.as_ref().map_or(a.members, |e| e.rings.len());
    let cells = (domain_m / a.cell_m).ceil().powi(2);
    firefront::budget::check(
        "--cell-m",
        &format!("the arrival bits of {members} members over {cells} cells"),
        members as f64 * (cells / 8.0).ceil(),
    )?;
    // the members' moistures: the loop's moisture forecast × what each member learned
    let mut lf =
        LandscapeForecast::new(&setup.land, setup.options, setup.forecast_moisture_table(), l.moisture_log_std);
    lf.custom_fuels = setup.custom_fuels.clone();
    lf.burn_periods = setup.burn_periods.clone();
    lf.moisture_group_codes = codes;
    lf.moisture_model_correlation = setup.moisture_model_correlation.unwrap_or(1.0);
    lf.moisture_periods = setup.members_moisture_periods();
    lf.sites = setup.site_conditioning();
    // the members' local factors act where the loop's did, and they burn the fuel models the
    // loop's burned (their swaps drawn from the loop's seed again)
    lf.local_factor_on_moisture = l.local_factor_on == firefront::mission::landscape::LocalFactorOn::Moisture;
    lf.fuel_swap_probability = l.fuel_swap_probability;
    lf.fuel_choices_kept = keep_fuel_choices(a, lf.fuel_swap_probability)?;
    // --observe: the observations of the forecast's window; members that can learn from them
    // (the assimilated ensemble, or fresh ones drawn from the loop's landscape prior)
    let observations = match &a.observe {
        Some(path) => read_observations_on_landscape(path, &setup.land, lf.frame_origin(), (m.t_min, end_min))?,
        None => Vec::new(),
    };
    // (fresh members: the loop's local factors by place, at its prior σ)
    let prior = ParameterPrior { local_log_std: l.local_log_std, ..ParameterPrior::default().on_landscape() };
    let from_loop = ensemble.is_some();
    if let (false, Some(_)) = (m.more_rings.is_empty(), &a.observe) {
        return Err(Error::usage(
            "--observe",
            format!(
                "the loop followed {} separate fires, and a forecast learns from observations for one fire only",
                m.more_rings.len() + 1
            ),
        ));
    }
    let ensemble = match (ensemble, &a.observe) {
        (None, Some(_)) => {
            let start = learnable_start(&m.ring, members.max(2), &prior, domain_m, s.seed, &lf)?;
            eprintln!(
                "forecast: --observe: {} fresh members drawn from the loop's landscape prior (wind speed and \
                 direction offsets, local wind fields, moisture factors, local factors by place on the {} of σ {}), \
                 to learn from the observations",
                start.rings.len(),
                l.local_factor_on.name(),
                l.local_log_std
            );
            Some(start)
        }
        (e, _) => e,
    };
    let members = ensemble.as_ref().map_or(members, |e| e.rings.len());
    let cell = setup.land.grid.cell_m;
    let assets = match &a.assets {
        Some(path) => read_assets_on_landscape(path, &setup.land, lf.frame_origin(), members)?,
        None => Vec::new(),
    };
    // the learned wind offsets at the turns of the loop's wind forecast
    let turns = super::forecast::wind_turn_plan(a, &inputs, domain_m, m.t_min, end_min, ensemble.as_ref());
    let cfg = ForecastConfig {
        start_ring: m.ring,
        // (a loop of several fires: its SWS fires beyond the first)
        more_fires: m.more_rings,
        start_t_min: m.t_min,
        horizon_min: a.horizon_min(),
        members,
        // the members' moistures: the ones the loop learned (drawn from its seed again in a state
        // written before it learned them, and for fresh members)
        seed: s.seed,
        perturb,
        inputs,
        truth: Some(TruthSpec {
            rings: std::iter::once(truth_ring).chain(m.more_truth_rings).collect(),
            inputs: truth_inputs,
            place_moisture: setup.true_place_moisture(s.seed),
            landscape: Some(setup.clone()),
        }),
        step: s.step_params(),
        field_cell_m: a.field_cell_m,
        field_refresh_min: a.field_refresh_min,
        grid_cell_m: a.cell_m,
        snapshot_every_min: a.snapshot_every_min,
        assimilated: ensemble,
        memory: ParameterMemory { ros_min: a.ros_memory(false), wind_min: a.wind_memory(from_loop) },
        turns,
        assets,
        observations,
        observe: ObserveSettings::on_landscape(cell),
    };
    if from_loop {
        eprintln!(
            "forecast: continuing the assimilated ensemble of {} on landscape {} ({members} members at {} min; memory \
             of the wind offsets {}, of the R factors {}; the moisture factors as learned, {})",
            dir.display(),
            setup.land.source,
            firefront::limits::fmt(m.t_min),
            super::forecast::memory_text(a.wind_memory(from_loop)),
            super::forecast::memory_text(a.ros_memory(false)),
            match lf.moisture_group_codes.len() {
                0 => "one pair for all fuel models".to_string(),
                n => format!("per fuel model ({n})"),
            }
        );
    } else if a.observe.is_none() {
        eprintln!(
            "forecast: {members} fresh members from the SWS perimeter of {} at {} min on landscape {} (the loop's \
             moisture forecast and wind, perturbed as `forecast --landscape` perturbs them)",
            dir.display(),
            firefront::limits::fmt(m.t_min),
            setup.land.source,
        );
    }
    let out = prepare_out_dir(&a.out, "--out")?;
    let (mut backend, notice) = Backend::select(a.backend)?;
    if let Some(n) = notice {
        eprintln!("{n}");
    }
    let r = run_forecast_with(&cfg, &mut backend, Some(&lf))?;
    let staged = firefront::staged::Staged::new(&out)?;
    let weather = json!({
        "from_monitor": dir.display().to_string(),
        "historical": historical.letter(),
        "true_wind_m_per_s": l.wind_m_per_s,
        "wind_height": if l.midflame { "midflame" } else { "20ft" },
        "true_wind_from_deg": l.wind_from_deg,
        "true_wind_stream": l.wind_stream.iter().map(|&(t, s, d)| [t, s, d]).collect::<Vec<_>>(),
        "true_wind_grids": l.wind_grids_path,
        "waf": l.waf,
        "fuel_moisture_pct": l.moisture_pct,
        "fuel_moisture_pct_by_model": moisture_by_model_json(&l.moisture_by_model),
        "moisture_log_std": l.moisture_log_std,
        // moistures per fuel model, as the loop learned them (null: one pair for all)
        "moisture_model_correlation": l.moisture_model_correlation,
        "moisture_group_codes": l.moisture_group_codes,
        "start": if from_loop { "ensemble" } else { "sws" },
        "start_t_min": m.t_min,
        "crown_fire": crown_json(&lf.options),
        "custom_fuel_models": setup.custom_codes(),
        "burn_periods_min": l.burn_periods_min,
        // the loop's dead moistures conditioned again through its station (null: held)
        "dead_moisture": setup.conditioning.as_ref().map(|c| {
            let mut v = c.to_json();
            if let Some(o) = v.as_object_mut() {
                o.remove("station");
            }
            v
        }),
        "parameter_memory_min": cfg.memory,
        "wind_turns": cfg.assimilated.as_ref().map(|_| &cfg.turns),
    });
    let observations = a.observe.as_ref().map(|p| {
        let mut o = json!({
            "file": p.display().to_string(),
            "settings": cfg.observe,
            "analyses": r.analyses,
        });
        // where the members learn their fuel choices: from the loop's latent values or drawn
        if let Some(c) = r.fuel_latents_carried {
            o["fuel_latents"] = json!(if c { "loop" } else { "drawn" });
        }
        o
    });
    let clock_start = l.clock_start.as_deref();
    write_outputs(
        staged.dir(),
        &setup.land,
        &cfg,
        &r,
        lf.frame_origin(),
        &lf.options,
        weather,
        observations,
        clock_start,
    )?;
    staged.commit()?;
    let at = |t: f64| match clock_start.and_then(|c| firefront::weather::clock::clock_after(c, t)) {
        Some(c) => format!("{} min ({c})", firefront::limits::fmt(t)),
        None => format!("{} min", firefront::limits::fmt(t)),
    };
    println!(
        "forecast from {} on landscape {}: {members} members, {} to {} on {} in {:.2} s",
        dir.display(),
        setup.land.source,
        at(m.t_min),
        at(r.end_t_min),
        r.backend,
        r.wall_s
    );
    if let Some(sk) = &r.skill {
        println!(
            "skill: Brier {:.4} (climatology {:.4}), Sørensen(P50, truth) {:.3}, CRPS of arrival {:.2} min",
            sk.brier, sk.brier_reference, sk.sorensen_p50, sk.crps_arrival_min
        );
    }
    print_analyses(&r);
    for asset in &r.assets {
        println!("{}", super::forecast::asset_line(asset, r.members));
    }
    Ok(())
}
