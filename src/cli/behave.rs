//! `firefront behave`: surface and crown fire behaviour at one point, BehavePlus style; with
//! `--landscape`, at every cell of a landscape, as FlamMap's basic fire behaviour run
//! ([`super::behave_landscape`]).

use clap::{Args, ValueEnum};
use firefront::behave::crown::CrownMethod;
use firefront::behave::fuel_models::{lookup, Fuel};
use firefront::behave::surface::{FuelMoisture, SurfaceOptions};
use firefront::behave::{units, waf, Behavior, FireBehavior, Stand, Wind};
use firefront::error::Error;
use firefront::Result;
use serde_json::json;

/// `--crown-method` values (every command that takes the flag).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum CrownMethodArg {
    /// Rothermel 1991 + Scott & Reinhardt 2001 (BehavePlus; FARSITE's and FlamMap's
    /// "ScottReinhardt" option).
    #[default]
    ScottReinhardt,
    /// Rothermel 1991 + Van Wagner's crown fraction burned as Finney 1998 (FARSITE's own
    /// default, FlamMap's "Finney" option): a passive crown fire spreads at the surface rate.
    Finney,
    /// Cruz, Alexander & Wakimoto 2005 (ELMFIRE).
    Cruz,
}

impl CrownMethodArg {
    /// The library's method.
    pub fn method(self) -> CrownMethod {
        match self {
            CrownMethodArg::ScottReinhardt => CrownMethod::ScottReinhardt,
            CrownMethodArg::Finney => CrownMethod::Finney,
            CrownMethodArg::Cruz => CrownMethod::Cruz,
        }
    }

    /// The flag value of a library method.
    pub fn of(m: CrownMethod) -> Self {
        match m {
            CrownMethod::ScottReinhardt => CrownMethodArg::ScottReinhardt,
            CrownMethod::Finney => CrownMethodArg::Finney,
            CrownMethod::Cruz => CrownMethodArg::Cruz,
        }
    }
}

#[derive(Debug, Clone, Args)]
pub struct BehaveArgs {
    /// Fuel model: number or code (`1`..`13`, `FM4`, `101`, `GR2`, `NB8`). Required unless
    /// --landscape gives every cell's.
    #[arg(long = "fuel-model")]
    pub fuel_model: Option<String>,
    /// Every cell of a landscape instead of one point (as FlamMap's basic run): FARSITE `.lcp`,
    /// GeoTIFF (LANDFIRE band order), a directory of LANDFIRE layers, or `demo`. The cells give
    /// the fuel, slope, aspect and canopy; writes the head fire's rasters to --out.
    #[arg(long)]
    pub landscape: Option<String>,
    /// With --landscape: fuel moistures per fuel model, a FARSITE `.fms` file (`model 1h 10h
    /// 100h herb woody`; model 0 for every model not listed), instead of --fuel-moisture.
    #[arg(long)]
    pub fms: Option<std::path::PathBuf>,
    /// With --landscape: the output directory (created; its rasters are replaced atomically).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    /// Dead 1-h fuel moisture, % (1–100).
    #[arg(long, allow_negative_numbers = true)]
    pub m1h: Option<f64>,
    /// Dead 10-h fuel moisture, % (1–100).
    #[arg(long, allow_negative_numbers = true)]
    pub m10h: Option<f64>,
    /// Dead 100-h fuel moisture, % (1–100).
    #[arg(long, allow_negative_numbers = true)]
    pub m100h: Option<f64>,
    /// Live herbaceous fuel moisture, % (10–400).
    #[arg(long, allow_negative_numbers = true)]
    pub mherb: Option<f64>,
    /// Live woody fuel moisture, % (10–400).
    #[arg(long, allow_negative_numbers = true)]
    pub mwoody: Option<f64>,
    /// All five moistures at once, %: 1h,10h,100h,herb,woody (instead of --m1h ... --mwoody).
    #[arg(long = "fuel-moisture")]
    pub fuel_moisture: Option<String>,
    /// 20-ft (6.1 m) open wind speed, m/s (0–50); midflame = this × WAF.
    #[arg(long = "wind-20ft-m-s", allow_negative_numbers = true)]
    pub wind_20ft_m_s: Option<f64>,
    /// Midflame wind speed, m/s (0–50), instead of --wind-20ft-m-s.
    #[arg(long = "wind-midflame-m-s", allow_negative_numbers = true)]
    pub wind_midflame_m_s: Option<f64>,
    /// Wind adjustment factor (0–1]; default: from fuel bed depth and canopy (Albini & Baughman).
    #[arg(long, allow_negative_numbers = true)]
    pub waf: Option<f64>,
    /// Where the wind comes FROM, degrees clockwise from north (0–360; default 0).
    #[arg(long = "wind-from-deg", allow_negative_numbers = true)]
    pub wind_from_deg: Option<f64>,
    /// Slope, percent (0–400; default 0).
    #[arg(long = "slope-pct", allow_negative_numbers = true)]
    pub slope_pct: Option<f64>,
    /// Aspect: the direction the slope faces (downslope), degrees clockwise from north (0–360;
    /// default 0).
    #[arg(long = "aspect-deg", allow_negative_numbers = true)]
    pub aspect_deg: Option<f64>,
    /// Canopy cover, % (0–100), for the sheltered WAF.
    #[arg(long = "canopy-cover-pct", allow_negative_numbers = true)]
    pub canopy_cover_pct: Option<f64>,
    /// Canopy (stand) height, m (0–100).
    #[arg(long = "canopy-height-m", allow_negative_numbers = true)]
    pub canopy_height_m: Option<f64>,
    /// Canopy base height, m (0–100, at most the canopy height); with the bulk density it turns
    /// on crown fire.
    #[arg(long = "canopy-base-height-m", allow_negative_numbers = true)]
    pub canopy_base_height_m: Option<f64>,
    /// Canopy bulk density, kg/m³ (0.01–2).
    #[arg(long = "canopy-bulk-density-kg-m3", allow_negative_numbers = true)]
    pub canopy_bulk_density_kg_m3: Option<f64>,
    /// Foliar moisture content, % (30–300; default 100).
    #[arg(long = "foliar-moisture-pct", allow_negative_numbers = true)]
    pub foliar_moisture_pct: Option<f64>,
    /// Crown fire model (default scott-reinhardt).
    #[arg(long = "crown-method", value_enum)]
    pub crown_method: Option<CrownMethodArg>,
    /// With --landscape: FARSITE's or FlamMap's inputs file (`.input`) for the wind
    /// (`WIND_SPEED`, `WIND_DIRECTION`), the moistures, the foliar moisture and the crown fire
    /// method (a flag given wins).
    #[arg(long = "farsite-input")]
    pub farsite_input: Option<std::path::PathBuf>,
    /// With --landscape: FlamMap's fuel moisture conditioning. A weather stream with station
    /// records (`.wxs`/`.raws`: temperature, humidity, rain, cloud) conditions every cell's dead
    /// moistures from the values given (Nelson's sticks, as `spread` and FARSITE do) up to
    /// `--conditioning-end`; the rasters are for those moistures and the one wind given.
    #[arg(long)]
    pub weather: Option<std::path::PathBuf>,
    /// With --weather: the start of the conditioning period, ISO 8601 (default: the stream's
    /// first record); the moistures given stand there, and earlier records are not used.
    #[arg(long = "conditioning-start")]
    pub conditioning_start: Option<String>,
    /// With --weather: the end of the conditioning period, ISO 8601 (e.g. 2026-07-14T15:00;
    /// default: the stream's last record).
    #[arg(long = "conditioning-end")]
    pub conditioning_end: Option<String>,
    /// With --weather: latitude of the sun, degrees (default: the `.lcp` header's, else the
    /// centre of the landscape's CRS).
    #[arg(long = "latitude-deg", allow_negative_numbers = true)]
    pub latitude_deg: Option<f64>,
    /// Do not apply the wind limit (BehavePlus applies it by default).
    #[arg(long = "no-wind-limit")]
    pub no_wind_limit: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// `value` must be finite and within [lo, hi].
pub(super) fn in_range(flag: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<f64> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(Error::usage(flag, format!("must be between {lo} and {hi} {unit} (got {value})")))
    }
}

pub(super) fn moisture(a: &BehaveArgs) -> Result<FuelMoisture> {
    let single =
        [("--m1h", a.m1h), ("--m10h", a.m10h), ("--m100h", a.m100h), ("--mherb", a.mherb), ("--mwoody", a.mwoody)];
    let given: Vec<&str> = single.iter().filter(|(_, v)| v.is_some()).map(|(f, _)| *f).collect();
    let values: Vec<(&str, f64)> = match &a.fuel_moisture {
        Some(_) if !given.is_empty() => {
            return Err(Error::usage("--fuel-moisture", format!("give either it or {}, not both", given.join(", "))))
        }
        Some(list) => {
            let parts: Vec<&str> = list.split(',').map(str::trim).collect();
            if parts.len() != 5 {
                return Err(Error::usage(
                    "--fuel-moisture",
                    format!("expected five comma-separated percentages 1h,10h,100h,herb,woody (got `{list}`)"),
                ));
            }
            let names = ["1h", "10h", "100h", "herb", "woody"];
            let mut v = Vec::with_capacity(5);
            for (p, n) in parts.iter().zip(names) {
                let x: f64 = p
                    .parse()
                    .map_err(|_| Error::usage("--fuel-moisture", format!("{n} moisture `{p}` is not a number")))?;
                v.push(("--fuel-moisture", x));
            }
            v
        }
        None => {
            if let Some((flag, _)) = single.iter().find(|(_, v)| v.is_none()) {
                return Err(Error::usage(
                    *flag,
                    "missing: give all of --m1h --m10h --m100h --mherb --mwoody, or --fuel-moisture",
                ));
            }
            single.iter().map(|(f, v)| (*f, v.unwrap_or(0.0))).collect()
        }
    };
    let label = ["1-h", "10-h", "100-h", "herb", "woody"];
    let check = |i: usize, lo: f64, hi: f64| -> Result<f64> {
        let (flag, v) = values[i];
        let flag = if flag == "--fuel-moisture" { format!("--fuel-moisture ({})", label[i]) } else { flag.to_string() };
        in_range(&flag, v, lo, hi, "%")
    };
    Ok(FuelMoisture {
        m1h_pct: check(0, 1.0, 100.0)?,
        m10h_pct: check(1, 1.0, 100.0)?,
        m100h_pct: check(2, 1.0, 100.0)?,
        herb_pct: check(3, 10.0, 400.0)?,
        woody_pct: check(4, 10.0, 400.0)?,
    })
}

/// Canopy cover (%) and height (m) over the fuel, for the sheltered WAF.
type CanopyOverFuel = Option<(f64, f64)>;

/// The canopy flags: the canopy over the fuel and the crown stand.
fn stand(a: &BehaveArgs) -> Result<(CanopyOverFuel, Option<Stand>)> {
    let cover = a.canopy_cover_pct.map(|v| in_range("--canopy-cover-pct", v, 0.0, 100.0, "%")).transpose()?;
    let height = a.canopy_height_m.map(|v| in_range("--canopy-height-m", v, 0.0, 100.0, "m")).transpose()?;
    let base = a.canopy_base_height_m.map(|v| in_range("--canopy-base-height-m", v, 0.0, 100.0, "m")).transpose()?;
    let cbd = a
        .canopy_bulk_density_kg_m3
        .map(|v| in_range("--canopy-bulk-density-kg-m3", v, 0.01, 2.0, "kg/m³"))
        .transpose()?;
    let fmc = in_range("--foliar-moisture-pct", a.foliar_moisture_pct(), 30.0, 300.0, "%")?;
    let canopy = match (cover, height) {
        (Some(c), Some(h)) => Some((c, h)),
        (None, None) => None,
        (Some(_), None) => return Err(Error::usage("--canopy-height-m", "needed with --canopy-cover-pct")),
        (None, Some(_)) => return Err(Error::usage("--canopy-cover-pct", "needed with --canopy-height-m")),
    };
    if let (Some(b), Some(h)) = (base, height) {
        if b > h {
            return Err(Error::usage(
                "--canopy-base-height-m",
                format!("must not exceed --canopy-height-m {h} (got {b})"),
            ));
        }
    }
    let crown = match (base, cbd) {
        (Some(b), Some(d)) => Some(Stand {
            canopy_cover_pct: canopy.map_or(0.0, |c| c.0),
            canopy_height_m: canopy.map_or(0.0, |c| c.1),
            canopy_base_height_m: b,
            canopy_bulk_density_kg_per_m3: d,
            foliar_moisture_pct: fmc,
        }),
        (None, None) => None,
        (Some(_), None) => {
            return Err(Error::usage("--canopy-bulk-density-kg-m3", "needed with --canopy-base-height-m"))
        }
        (None, Some(_)) => {
            return Err(Error::usage("--canopy-base-height-m", "needed with --canopy-bulk-density-kg-m3"))
        }
    };
    Ok((canopy, crown))
}

impl BehaveArgs {
    /// `--wind-from-deg`, default 0 (as given: its range is checked where it is used).
    pub fn wind_from_deg(&self) -> f64 {
        self.wind_from_deg.unwrap_or(0.0)
    }

    /// `--foliar-moisture-pct`, default 100 (FARSITE's).
    pub fn foliar_moisture_pct(&self) -> f64 {
        self.foliar_moisture_pct.unwrap_or(100.0)
    }
}

pub fn run(a: BehaveArgs) -> Result<()> {
    if a.landscape.is_some() {
        return super::behave_landscape::run(&a);
    }
    for (given, flag) in [
        (a.fms.is_some(), "--fms"),
        (a.out.is_some(), "--out"),
        (a.farsite_input.is_some(), "--farsite-input"),
        (a.weather.is_some(), "--weather"),
        (a.conditioning_start.is_some(), "--conditioning-start"),
        (a.conditioning_end.is_some(), "--conditioning-end"),
        (a.latitude_deg.is_some(), "--latitude-deg"),
    ] {
        if given {
            return Err(Error::usage(flag, "applies with --landscape only (one point prints its table)"));
        }
    }
    let Some(code) = a.fuel_model.as_deref() else {
        return Err(Error::usage("--fuel-model", "missing: give the fuel model (or --landscape FILE for every cell)"));
    };
    let fuel = lookup(code).ok_or_else(|| {
        Error::usage(
            "--fuel-model",
            format!("unknown fuel model `{code}` (1–13, 101–204 by number or code such as GR2, or NB1/2/3/8/9)"),
        )
    })?;
    let m = moisture(&a)?;
    let wind_from = in_range("--wind-from-deg", a.wind_from_deg(), 0.0, 360.0, "deg")?;
    let slope = in_range("--slope-pct", a.slope_pct.unwrap_or(0.0), 0.0, 400.0, "%")?;
    let aspect = in_range("--aspect-deg", a.aspect_deg.unwrap_or(0.0), 0.0, 360.0, "deg")?;
    let (canopy, crown_stand) = stand(&a)?;
    let method = a.crown_method.unwrap_or_default().method();
    let options = SurfaceOptions { wind_limit: !a.no_wind_limit, ..SurfaceOptions::default() };
    let fb = FireBehavior::new(&fuel, m, crown_stand, method, options);
    let depth_ft = fb.depth_ft.max(0.01);
    let computed_waf = match canopy {
        Some((cover, height)) => {
            let base = crown_stand.map_or(0.0, |s| s.canopy_base_height_m);
            let crown_ratio = if height > 0.0 { ((height - base) / height).clamp(0.0, 1.0) } else { 0.0 };
            waf::wind_adjustment_factor(depth_ft, &waf::Canopy { cover_pct: cover, height_m: height, crown_ratio })
        }
        None => waf::unsheltered(depth_ft),
    };
    let (wind, waf_used) = match (a.wind_20ft_m_s, a.wind_midflame_m_s) {
        (Some(_), Some(_)) => {
            return Err(Error::usage("--wind-20ft-m-s", "give either it or --wind-midflame-m-s, not both"));
        }
        (None, None) => return Err(Error::usage("--wind-20ft-m-s", "missing: give it or --wind-midflame-m-s")),
        (Some(u), None) => {
            let u = in_range("--wind-20ft-m-s", u, 0.0, 50.0, "m/s")?;
            let w = match a.waf {
                Some(w) if !(w > 0.0 && w <= 1.0) => {
                    return Err(Error::usage("--waf", format!("must be in (0, 1] (got {w})")));
                }
                Some(w) => w,
                None => computed_waf,
            };
            (Wind::TwentyFoot { speed_m_per_s: u, waf: w }, Some(w))
        }
        (None, Some(u)) => {
            if a.waf.is_some() {
                return Err(Error::usage("--waf", "applies to --wind-20ft-m-s only, not to a midflame wind"));
            }
            (Wind::Midflame { speed_m_per_s: in_range("--wind-midflame-m-s", u, 0.0, 50.0, "m/s")? }, None)
        }
    };
    let b = fb.evaluate(wind, wind_from, slope, aspect);
    let (code, burnable) = match &fuel {
        Fuel::Burnable(f) => (f.code.clone(), true),
        Fuel::NonBurnable { code, .. } => (code.to_string(), false),
    };
    let fire_type = match (&b.crown, burnable) {
        (_, false) => "non_burnable".to_string(),
        (Some(c), true) => {
            serde_json::to_value(c.fire_type).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default()
        }
        (None, true) => "surface".to_string(),
    };
    let report = Report {
        b: &b,
        fb: &fb,
        code,
        fire_type,
        waf: waf_used,
        moisture: m,
        method: a.crown_method.unwrap_or_default(),
    };
    if a.json {
        print_json(&report)
    } else {
        print_table(&report);
        Ok(())
    }
}

/// What `run` prints, one way or the other.
struct Report<'a> {
    b: &'a Behavior,
    fb: &'a FireBehavior,
    code: String,
    fire_type: String,
    waf: Option<f64>,
    moisture: FuelMoisture,
    method: CrownMethodArg,
}

fn print_json(r: &Report) -> Result<()> {
    let (b, s) = (r.b, &r.b.surface);
    let j = json!({
        "fuel_model": r.code,
        "wind_midflame_m_per_s": b.wind_midflame_m_per_s,
        "waf": r.waf,
        "ros_head_m_per_min": s.ros_head_m_per_min,
        "ros_flank_m_per_min": s.ros_flank_m_per_min,
        "ros_back_m_per_min": s.ros_back_m_per_min,
        "direction_max_spread_deg": s.direction_max_spread_deg,
        "effective_wind_midflame_m_per_s": s.effective_wind_midflame_m_per_s,
        "length_to_breadth": s.length_to_breadth,
        "fireline_intensity_kw_per_m": s.fireline_intensity_kw_per_m,
        "flame_length_m": s.flame_length_m,
        "heat_per_unit_area_kj_per_m2": s.heat_per_unit_area_kj_per_m2,
        "reaction_intensity_kw_per_m2": s.reaction_intensity_kw_per_m2,
        "wind_limited": s.wind_limited,
        "wind_limit_m_per_s": r.fb.surface_bed.wind_limit_m_per_s(),
        "fire_type": r.fire_type,
        "crown_method": b.crown.and_then(|_| r.method.to_possible_value().map(|v| v.get_name().to_string())),
        "crown_ros_m_per_min": b.crown.map(|c| c.crown_ros_m_per_min),
        "final_ros_m_per_min": b.crown.map_or(s.ros_head_m_per_min, |c| c.final_ros_m_per_min),
        "crown_fraction_burned": b.crown.map(|c| c.crown_fraction_burned),
        "critical_surface_intensity_kw_per_m": b.crown.map(|c| c.critical_intensity_kw_per_m),
        "critical_surface_ros_m_per_min": b.crown.map(|c| c.critical_surface_ros_m_per_min),
        "critical_active_crown_ros_m_per_min": b.crown.map(|c| c.critical_active_ros_m_per_min),
        "crowning_index_20ft_m_per_s": b.crown.and_then(|c| c.crowning_index_20ft_m_per_s),
    });
    println!("{}", serde_json::to_string_pretty(&j).map_err(|e| Error::Runtime(e.to_string()))?);
    Ok(())
}

fn print_table(r: &Report) {
    let (b, s, m) = (r.b, &r.b.surface, &r.moisture);
    let mut rows: Vec<(String, String)> = vec![
        ("Fuel model".into(), r.code.clone()),
        (
            "Moisture 1h/10h/100h/herb/woody".into(),
            format!("{}/{}/{}/{}/{} %", m.m1h_pct, m.m10h_pct, m.m100h_pct, m.herb_pct, m.woody_pct),
        ),
    ];
    if let Some(w) = r.waf {
        rows.push(("Wind adjustment factor".into(), format!("{w:.3}")));
    }
    let mph = units::m_per_s_to_mi_per_h;
    let ftm = units::m_per_min_to_ft_per_min;
    rows.extend([
        (
            "Midflame wind".into(),
            format!("{:.2} m/s ({:.1} mi/h)", b.wind_midflame_m_per_s, mph(b.wind_midflame_m_per_s)),
        ),
        (
            "Effective midflame wind".into(),
            format!(
                "{:.2} m/s ({:.1} mi/h){}",
                s.effective_wind_midflame_m_per_s,
                mph(s.effective_wind_midflame_m_per_s),
                if s.wind_limited { "  [wind limit reached]" } else { "" }
            ),
        ),
        (
            "Rate of spread, head".into(),
            format!("{:.2} m/min ({:.1} ft/min)", s.ros_head_m_per_min, ftm(s.ros_head_m_per_min)),
        ),
        ("Rate of spread, flank".into(), format!("{:.2} m/min", s.ros_flank_m_per_min)),
        ("Rate of spread, back".into(), format!("{:.2} m/min", s.ros_back_m_per_min)),
        ("Direction of max spread (to)".into(), format!("{:.1} deg from north", s.direction_max_spread_deg)),
        ("Length-to-breadth".into(), format!("{:.3}", s.length_to_breadth)),
        ("Fireline intensity".into(), format!("{:.0} kW/m", s.fireline_intensity_kw_per_m)),
        ("Flame length".into(), format!("{:.2} m", s.flame_length_m)),
        ("Heat per unit area".into(), format!("{:.0} kJ/m²", s.heat_per_unit_area_kj_per_m2)),
        ("Reaction intensity".into(), format!("{:.0} kW/m²", s.reaction_intensity_kw_per_m2)),
        ("Fire type".into(), r.fire_type.clone()),
    ]);
    if let Some(c) = b.crown {
        rows.extend([
            ("Crown ROS (active)".into(), format!("{:.2} m/min", c.crown_ros_m_per_min)),
            ("Final ROS".into(), format!("{:.2} m/min", c.final_ros_m_per_min)),
            ("Crown fraction burned".into(), format!("{:.2}", c.crown_fraction_burned)),
            ("Critical surface intensity".into(), format!("{:.0} kW/m", c.critical_intensity_kw_per_m)),
            ("Critical active crown ROS".into(), format!("{:.2} m/min", c.critical_active_ros_m_per_min)),
        ]);
        if let Some(ci) = c.crowning_index_20ft_m_per_s {
            rows.push(("Crowning index (20-ft wind)".into(), format!("{ci:.2} m/s")));
        }
    }
    let width = rows.iter().map(|(k, _)| k.chars().count()).max().unwrap_or(0);
    for (k, v) in rows {
        println!("{k:<width$}  {v}");
    }
}
