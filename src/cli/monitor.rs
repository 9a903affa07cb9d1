//! `firefront monitor`: the paper's closed-loop multi-UAV monitoring run, with its files.

use clap::Args;
use firefront::ensemble::from_monitor::state_dir_name;
use firefront::ensemble::kernel::BackendChoice;
use firefront::math::Point;
use firefront::mission::swe::SweConfig;
use firefront::mission::{
    run_monitor_detailed, DetailOptions, Frame, Historical, MonitorConfig, MonitorDetail, PlannerKind,
};
use firefront::output::plot;
use firefront::output::replay as plot_replay;
use firefront::output::{fmt_f64, geojson, perimeters, prepare_out_dir, write_atomic};
use firefront::{Error, Result};
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct MonitorArgs {
    /// Scenario file (TOML); default: the built-in paper scenario (Table I).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Number of UAVs (default: the scenario's, 3).
    #[arg(long, allow_negative_numbers = true)]
    pub uavs: Option<usize>,
    /// Historical data scenario of Table I: A (×0.6), B (×1.05) or C (×1.4); or D, a spatially
    /// varying error (R, U × smooth log-normal factors, θ + a smooth offset; the scenario's
    /// `[historical] d_*` keys) (default: the scenario's, A).
    #[arg(long, value_enum)]
    pub historical: Option<Historical>,
    /// Seed of the random fields and of the sensor noise (default: the scenario's, 1).
    #[arg(long, allow_negative_numbers = true)]
    pub seed: Option<u64>,
    /// Simulated time, min (default: the scenario's, 120).
    #[arg(long, allow_negative_numbers = true)]
    pub minutes: Option<f64>,
    /// Planner: `paper` (Algorithm 1), `circulate` (Casbeer et al. 2006 baseline) or
    /// `uncertainty` (Algorithm 1 with waypoints where the assimilating ensemble's fronts spread
    /// most; runs the ensemble even with `--estimator sws`).
    #[arg(long, value_enum, default_value_t = PlannerKind::Paper)]
    pub planner: PlannerKind,
    /// The estimate the UAVs plan on: `sws` (the paper's system) or `ensemble` (an assimilating
    /// ensemble, SWE, run beside SWS, SWH and MWU; the UAVs then plan on SWE).
    #[arg(long, value_enum, default_value_t = EstimatorChoice::Sws)]
    pub estimator: EstimatorChoice,
    /// Members of the assimilating ensemble (with `--estimator ensemble`).
    #[arg(long, default_value_t = 256, allow_negative_numbers = true)]
    pub members: i64,
    /// Where the ensemble's Huygens kernel runs: `auto` (a real GPU if there is one, else the
    /// CPU), `cpu` or `gpu` (any adapter, lavapipe included; an error when there is none).
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// The ensemble takes the UAVs' observations this often, s (a multiple of the time step).
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    pub assimilate_every_s: f64,
    /// Inflation of the ensemble's parameters after each analysis: relaxation to the prior
    /// spread, in [0, 1] (0: none).
    #[arg(long, default_value_t = SweConfig::default().rtps, allow_negative_numbers = true)]
    pub rtps: f64,
    /// No parameter's spread falls below this fraction of its prior spread, in [0, 1].
    #[arg(long, default_value_t = SweConfig::default().spread_floor, allow_negative_numbers = true)]
    pub spread_floor: f64,
    /// Parameter drift between analyses: σ of a random walk over 10 min as a fraction of each
    /// parameter's prior σ (on a landscape, the moisture factors' too), in [0, 1].
    #[arg(long, default_value_t = SweConfig::default().drift, allow_negative_numbers = true)]
    pub drift: f64,
    /// Time constant of the two-sided adaptive inflation, minutes: the parameters' spread is
    /// scaled by the fronts' innovation ratio λ over this time (narrowed when the UAVs find the
    /// members' fronts closer to the truth than their spread says, widened when farther); 0
    /// leaves λ scaling only the drift. In [0, 600].
    #[arg(long, default_value_t = SweConfig::default().inflation_time_min, allow_negative_numbers = true)]
    pub inflation_time_min: f64,
    /// The two-sided inflation narrows no parameter's spread below this fraction of its prior
    /// σ, in [0, 1].
    #[arg(long, default_value_t = SweConfig::default().min_spread, allow_negative_numbers = true)]
    pub min_spread: f64,
    /// A member whose front lies farther than this many robust σ of the members (and than
    /// `--escape-floor-m`) from their median, where a UAV sees the true front, takes another
    /// member's front before the FOVs are fused (a fire that ran ahead cannot un-burn, and a
    /// FOV corrects only what it sees). 0: off. In [0, 100].
    #[arg(long, default_value_t = SweConfig::default().escape_sigmas, allow_negative_numbers = true)]
    pub escape_sigmas: f64,
    /// The least distance from the members' median that counts as an escape, m, in [0, 10000].
    #[arg(long, default_value_t = SweConfig::default().escape_floor_m, allow_negative_numbers = true)]
    pub escape_floor_m: f64,
    /// σ of a seen front's position as an observation of the members' parameters, m: in each
    /// FOV the members' mean offset from the true front (before they take it) corrects their R
    /// factors, wind offsets and, on a landscape, moisture factors through the ensemble's
    /// covariance with it. 0: the fronts correct the fronts only. In [0, 10000]. Default: 1
    /// on a landscape (where no UAV measures R and nothing else teaches the moistures), 0 on
    /// the paper's fields (their R is measured in every FOV; on development seeds the update
    /// from the fronts added nothing there).
    #[arg(long, allow_negative_numbers = true)]
    pub front_obs_error_m: Option<f64>,
    /// Half-width (Gaspari–Cohn) of the update of the members' fronts beyond the FOVs, m: what
    /// a FOV shows of the true front moves each member's front elsewhere too, as far as the
    /// members' own covariance between their fronts there and at the FOV says (a member that ran
    /// ahead everywhere is pulled back everywhere). 0: off (the fronts take what the FOVs show,
    /// inside them only). In [0, 100000].
    #[arg(long, default_value_t = SweConfig::default().front_state_localisation_m, allow_negative_numbers = true)]
    pub front_update_localisation_m: f64,
    /// Learn how large the historical fields' local error is: pairs of the UAVs' measurements
    /// (R, wind speed, wind direction, each less the historical) within this many minutes of
    /// each other and 500 m or more apart give a variogram, and the local lattice's spread
    /// follows the σ it fits (0.1–1.5 × the prior's). 0: off, the lattice keeps its prior
    /// spread. In [0, 60].
    #[arg(long, default_value_t = SweConfig::default().local_amplitude_window_min, allow_negative_numbers = true)]
    pub local_amplitude_window_min: f64,
    /// A UAV's measurement (R, wind speed or direction) this many σ from what the members
    /// predict of it (their spread and its error together) is read as a change, a wind shift:
    /// the members' global offset moves to it and its spread reopens to the prior's before
    /// the update. 0: off. In [0, 100].
    #[arg(long, default_value_t = SweConfig::default().shift_sigmas, allow_negative_numbers = true)]
    pub shift_sigmas: f64,
    /// The same test on the mean of each channel's measurements of the last this many minutes:
    /// a change too small for one measurement to reveal beside its error (a 12° turn of the
    /// wind measured to 5°) is plain in the mean of a dozen. 0: one measurement at a time only.
    /// In [0, 60].
    #[arg(long, default_value_t = SweConfig::default().shift_window_min, allow_negative_numbers = true)]
    pub shift_window_min: f64,
    /// Also keep the loop's state at these times, whole minutes before the end, comma-separated
    /// (`--state-at 30,60`): each in `OUT/states/<T>min/` (state.json and SWS's fused fields, as
    /// the end's), so `forecast --from-monitor OUT --from-min T` continues the assimilated
    /// ensemble from T without a second loop.
    #[arg(long = "state-at", value_delimiter = ',', allow_negative_numbers = true)]
    pub state_at: Vec<f64>,
    /// Output directory.
    #[arg(long, default_value = "out/monitor")]
    pub out: PathBuf,
    #[command(flatten)]
    pub land: super::monitor_landscape::LandscapeMonitorArgs,
}

/// The estimate the UAVs plan on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum EstimatorChoice {
    /// The paper's system (model on the fused perimeter and fields).
    Sws,
    /// The assimilating ensemble (SWE).
    Ensemble,
}

/// The ensemble's settings from the flags (None for `--estimator sws` with the paper or
/// circulate planner, which have no ensemble and ignore its flags).
fn ensemble_config(a: &MonitorArgs, dt_s: f64) -> Result<Option<SweConfig>> {
    // the uncertainty planner needs the ensemble's spread even when the UAVs plan on SWS
    if a.estimator == EstimatorChoice::Sws && !a.planner.needs_spread() {
        return Ok(None);
    }
    if !(2..=firefront::limits::MAX_MEMBERS as i64).contains(&a.members) {
        return Err(Error::usage(
            "--members",
            format!("must be between 2 and {} (got {})", firefront::limits::MAX_MEMBERS, a.members),
        ));
    }
    let every = a.assimilate_every_s;
    if !(every.is_finite() && every >= dt_s && every <= 3600.0) {
        return Err(Error::usage(
            "--assimilate-every-s",
            format!("must be between the time step ({} s) and 3600 s (got {every})", fmt_f64(dt_s)),
        ));
    }
    let front_obs_error_m = a.front_obs_error_m.unwrap_or(if a.land.landscape.is_some() {
        firefront::mission::swe::LANDSCAPE_FRONT_OBS_ERROR_M
    } else {
        SweConfig::default().front_obs_error_m
    });
    let tau = a.inflation_time_min;
    if !(tau.is_finite() && (0.0..=600.0).contains(&tau)) {
        return Err(Error::usage("--inflation-time-min", format!("must be between 0 and 600 minutes (got {tau})")));
    }
    for (flag, v, hi) in [
        ("--escape-sigmas", a.escape_sigmas, 100.0),
        ("--escape-floor-m", a.escape_floor_m, 1e4),
        ("--front-obs-error-m", front_obs_error_m, 1e4),
        ("--front-update-localisation-m", a.front_update_localisation_m, 1e5),
        ("--local-amplitude-window-min", a.local_amplitude_window_min, 60.0),
        ("--shift-sigmas", a.shift_sigmas, 100.0),
        ("--shift-window-min", a.shift_window_min, 60.0),
    ] {
        if !(v.is_finite() && (0.0..=hi).contains(&v)) {
            return Err(Error::usage(flag, format!("must be between 0 and {hi} (got {v})")));
        }
    }
    for (flag, v) in
        [("--rtps", a.rtps), ("--spread-floor", a.spread_floor), ("--drift", a.drift), ("--min-spread", a.min_spread)]
    {
        if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
            return Err(Error::usage(flag, format!("must be between 0 and 1 (got {v})")));
        }
    }
    Ok(Some(SweConfig {
        rtps: a.rtps,
        spread_floor: a.spread_floor,
        drift: a.drift,
        inflation_time_min: tau,
        min_spread: a.min_spread,
        escape_sigmas: a.escape_sigmas,
        escape_floor_m: a.escape_floor_m,
        front_obs_error_m,
        front_state_localisation_m: a.front_update_localisation_m,
        local_amplitude_window_min: a.local_amplitude_window_min,
        shift_sigmas: a.shift_sigmas,
        shift_window_min: a.shift_window_min,
        members: a.members as usize,
        backend: a.backend,
        assimilate_every_s: every,
        plan_on_swe: a.estimator == EstimatorChoice::Ensemble,
        ..SweConfig::default()
    }))
}

/// Most UAVs a run accepts.
const MAX_UAVS: usize = firefront::limits::MAX_UAVS;

pub fn run(a: MonitorArgs) -> Result<()> {
    super::monitor_landscape::refuse_strays(&a.land, a.scenario.is_some(), "run")?;
    let mut s = super::load_scenario(a.scenario.as_deref())?;
    if let Some(v) = a.seed {
        s.seed = v;
    }
    if let Some(v) = a.minutes {
        s.time.duration_min = v;
    }
    if let Some(v) = a.uavs {
        if v > MAX_UAVS {
            return Err(Error::usage("--uavs", format!("at most {MAX_UAVS} UAVs (got {v})")));
        }
        s.uavs.count = v;
    }
    if let Some(h) = a.historical {
        s.historical.scenario = h.letter().to_string();
    }
    let planner = a.planner;
    super::recheck(
        &s,
        &[("time.duration_min", "--minutes"), ("historical.scenario", "--historical"), ("uavs.count", "--uavs")],
    )?;
    if s.uavs.count > MAX_UAVS {
        return Err(Error::usage("uavs.count", format!("at most {MAX_UAVS} UAVs (got {})", s.uavs.count)));
    }
    let historical = Historical::parse(&s.historical.scenario).expect("checked");
    let (s, landscape) = super::monitor_landscape::open_landscape(&a.land, s, a.minutes.is_some())?;
    let mut ensemble = ensemble_config(&a, s.time.dt_s)?;
    if let (Some(_), Some(l)) = (&ensemble, landscape.as_ref().filter(|l| !l.more_fires.is_empty())) {
        return Err(Error::usage(
            "--estimator",
            format!(
                "ensemble follows one fire, and the ignition file gives {} separate fires; --estimator sws follows \
                 each of them (or run one fire at a time)",
                l.more_fires.len() + 1
            ),
        ));
    }
    if let (Some(e), Some(l)) = (ensemble.as_mut(), &landscape) {
        // (the front error is already resolved, with the landscape's default)
        *e = e.on_landscape(Some(e.front_obs_error_m), l.local_ros_log_std);
    }
    let state_at_min = state_times(&a.state_at, s.time.duration_min)?;
    let out = prepare_out_dir(&a.out, "--out")?;
    let cfg = MonitorConfig {
        scenario: s.clone(),
        uavs: s.uavs.count,
        historical,
        seed: s.seed,
        minutes: s.time.duration_min,
        planner,
        ensemble,
        landscape,
    };
    eprintln!(
        "monitor: {} min, {} UAV(s), historical {}, seed {}, planner {} …",
        fmt_f64(cfg.minutes),
        cfg.uavs,
        historical.letter(),
        cfg.seed,
        planner.name()
    );
    if let Some(e) = &cfg.ensemble {
        eprintln!("  with an assimilating ensemble of {} members (SWE; the UAVs plan on it)", e.members);
    }
    let mut d = run_monitor_detailed(&cfg, &DetailOptions { state_at_min, ..DetailOptions::full() })?;
    if let Some(n) = &d.notice {
        eprintln!("{n}");
    }
    if let Some(l) = &cfg.landscape {
        // every output in the landscape's CRS
        d.shift(l.origin());
    }
    let staged = firefront::staged::Staged::new(&out)?;
    let written = write_outputs(staged.dir(), &cfg, &d)?;
    staged.commit()?;
    let o = &d.outcome;
    println!(
        "monitor: {} min, {} UAV(s), historical {}, seed {}, planner {}: {} replans, {:.2} s wall",
        fmt_f64(cfg.minutes),
        cfg.uavs,
        historical.letter(),
        cfg.seed,
        planner.name(),
        o.replans,
        o.wall_s
    );
    if let Some(l) = cfg.landscape.as_ref().filter(|l| !l.more_fires.is_empty()) {
        let st = &d.final_state;
        println!(
            "fires: {} at the start; at the end {} true, {} in SWS (fires that meet are one)",
            l.more_fires.len() + 1,
            st.more_true_fires.len() + 1,
            st.more_sws_fires.len() + 1
        );
    }
    println!("E_d (eq. 7, mean over minutes of eq. 8 ε_d):");
    println!("  SWS (system: model on fused perimeter and fields)  {:>9.1} m", o.e_sws_m);
    println!("  SWH (model on historical fields only)              {:>9.1} m", o.e_swh_m);
    println!("  MWU (UAV measurements only, no model)              {:>9.1} m", o.e_mwu_m);
    if let Some(w) = &o.swe {
        println!("  SWE (assimilating ensemble, P50 of {} members)     {:>9.1} m", w.members, w.e_swe_m);
        println!(
            "SWE calibration: spread/skill {:.2}, P10–P90 band coverage {:.0} %, front CRPS {:.1} m ({} analyses, backend {})",
            w.spread_skill_ratio,
            100.0 * w.band_coverage,
            w.crps_front_m,
            w.analyses,
            w.backend
        );
        if let (Some(t), Some(r), Some(c)) =
            (w.first_look_min, w.spread_skill_ratio_after_first_look, w.band_coverage_after_first_look)
        {
            println!("  after the first look ({t:.1} min): spread/skill {r:.2}, band coverage {:.0} %", 100.0 * c);
        }
        // on a landscape: the moisture factors the seen fronts taught (× the moisture forecast)
        if let Some(m) = &w.final_moisture_factors {
            let pair = |d: f64, ds: f64, l: f64, ls: f64| format!("dead ×{d:.2} ± {ds:.2}, live ×{l:.2} ± {ls:.2}");
            match m.by_model.as_slice() {
                [] => println!("  learned moisture factors: {}", pair(m.dead_mean, m.dead_sd, m.live_mean, m.live_sd)),
                models => {
                    println!("  learned moisture factors per fuel model (mean ± sd over members):");
                    for x in models {
                        println!("    {:>4}: {}", x.fuel_model, pair(x.dead_mean, x.dead_sd, x.live_mean, x.live_sd));
                    }
                }
            }
            // (what the factors by place took near the fire is not in them)
            if let Some(l) = cfg.landscape.as_ref().filter(|l| l.local_ros_log_std > 0.0) {
                println!(
                    "  beside local factors by place on the {} (σ {}), which take part of any error the UAVs see near \
                     the fire",
                    match l.local_factor_on {
                        firefront::mission::landscape::LocalFactorOn::Moisture => "moistures",
                        firefront::mission::landscape::LocalFactorOn::Rate => "rate",
                    },
                    fmt_f64(l.local_ros_log_std)
                );
            }
        }
    }
    // the kept states' files in one entry (a hundred times would be seven hundred names)
    let prefix = format!("{}/", firefront::ensemble::from_monitor::STATES_DIR);
    let (kept, files): (Vec<String>, Vec<String>) = written.into_iter().partition(|n| n.starts_with(&prefix));
    let mut shown = files;
    let minutes: Vec<String> = d.states.iter().map(|st| format!("{}", st.t_min.round() as i64)).collect();
    if !kept.is_empty() {
        shown.push(format!("{prefix}{{{}}}min/ (state.json and the fused fields)", minutes.join(",")));
    }
    println!("wrote {}/{{{}}}", out.display(), shown.join(", "));
    Ok(())
}

fn f(v: f64) -> String {
    fmt_f64(v)
}

fn ring_json(r: &[Point]) -> Vec<[f64; 2]> {
    r.iter().map(|p| [p.x, p.y]).collect()
}

/// metrics.csv text.
pub fn metrics_csv(d: &MonitorDetail) -> String {
    let roles = ["sws", "swh", "mwu"];
    let mut h = String::from("t_min,eps_sws_m,eps_swh_m,eps_mwu_m,true_perimeter_m");
    for r in roles {
        h.push_str(&format!(",lw_{r}_m"));
    }
    for (name, unit) in [("smd", "_m"), ("hausdorff", "_m"), ("sorensen", ""), ("jaccard", "")] {
        for r in roles {
            h.push_str(&format!(",{name}_{r}{unit}"));
        }
    }
    h.push_str(",true_area_m2,sws_area_m2,swh_area_m2,mwu_area_m2,airborne_uavs");
    let swe = d.outcome.swe.is_some();
    if swe {
        h.push_str(",eps_swe_m,lw_swe_m,swe_area_m2,spread_swe_m,skill_swe_m,band_coverage_swe,crps_front_swe_m");
    }
    h.push('\n');
    let mut s = h;
    for m in &d.outcome.minutes {
        let mut row = vec![f(m.t_min), f(m.eps_sws_m), f(m.eps_swh_m), f(m.eps_mwu_m), f(m.true_perimeter_m)];
        row.extend([m.lw_sws_m, m.lw_swh_m, m.lw_mwu_m].map(f));
        for arr in [m.smd_m, m.hausdorff_m, m.sorensen, m.jaccard] {
            row.extend(arr.map(f));
        }
        row.extend([m.true_area_m2, m.sws_area_m2, m.swh_area_m2, m.mwu_area_m2].map(f));
        row.push(m.airborne.to_string());
        if swe {
            let w = m.swe.unwrap_or(firefront::mission::swe::SweMinute {
                eps_swe_m: f64::NAN,
                lw_swe_m: f64::NAN,
                swe_area_m2: f64::NAN,
                spread_swe_m: f64::NAN,
                skill_swe_m: f64::NAN,
                band_coverage_swe: f64::NAN,
                crps_front_swe_m: f64::NAN,
            });
            row.extend(
                [
                    w.eps_swe_m,
                    w.lw_swe_m,
                    w.swe_area_m2,
                    w.spread_swe_m,
                    w.skill_swe_m,
                    w.band_coverage_swe,
                    w.crps_front_swe_m,
                ]
                .map(f),
            );
        }
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

/// uavs.csv text.
pub fn uavs_csv(d: &MonitorDetail) -> String {
    let mut s = String::from("t_min,uav,x_m,y_m,z_m,fov_side_m\n");
    for r in &d.uav_rows {
        s.push_str(&format!("{},{},{:.3},{:.3},{:.3},{:.3}\n", f(r.t_min), r.uav, r.x_m, r.y_m, r.z_m, r.fov_side_m));
    }
    s
}

/// What a landscape run ran on (summary.json and state.json).
fn landscape_json(l: &firefront::mission::landscape::LandscapeSetup, cfg: &MonitorConfig) -> serde_json::Value {
    let m = &l.moisture;
    let factor = cfg.scenario.historical.factor(cfg.historical.letter());
    let mut v = json!({
        "source": l.land.source,
        // what `forecast --from-monitor` reopens
        "source_path": l.source_path,
        "reach_m_per_min": l.reach_m_per_min,
        "crs": l.land.crs.as_ref().map(|c| c.name.clone()),
        "frame_origin_m": [l.origin().x, l.origin().y],
        "coordinates": "the landscape's CRS, m (the loop runs in metres from its south-west corner)",
        "fire": format!("{}, one perimeter per estimate", super::forecast_landscape::kernel_physics(&l.options, &l.land)),
        "crown_fire": super::forecast_landscape::crown_json(&l.options),
        "true_wind_m_per_s": l.wind_m_per_s,
        "wind_height": if l.options.wind_is_midflame { "midflame" } else { "20ft" },
        "true_wind_from_deg": l.wind_from_deg,
        // the true wind's base over time when a weather stream gave it: [start min, m/s, FROM °]
        "true_wind_stream": l.wind_stream.iter().map(|&(t, s, d)| [t, s, d]).collect::<Vec<_>>(),
        // the stream's clock time of t = 0 when it has clock times (the CSVs then end with a
        // `clock` column)
        "clock_start": l.clock_start,
        // the gridded winds' list (absolute path) when they gave the truth's base wind
        "true_wind_grids": l.wind_grids.as_ref().map(|(p, _)| p.clone()),
        // the cells barriers made non-burnable (a continuation makes them so again)
        "barrier_cells": l.barrier_cells,
        // custom fuel models the cells burn by (an inputs file's), whole: a continuation needs
        // no file to burn as the loop did
        "custom_fuel_models": l.custom_fuels,
        // FARSITE's burn periods, [start, end) min since ignition; outside them the fronts hold
        "burn_periods_min": l.burn_periods.as_ref().map(|b| b.windows().to_vec()),
        // the start polygon of an ignition file, in the landscape's CRS (null: the circle)
        "ignition_polygon_m": l.ignition_ring.as_ref().map(|r| {
            let o = l.origin();
            r.iter().map(|p| [p.x + o.x, p.y + o.y]).collect::<Vec<_>>()
        }),
        "waf": l.options.waf,
        "fuel_moisture_pct": [m.m1h_pct, m.m10h_pct, m.m100h_pct, m.herb_pct, m.woody_pct],
        // the fuel models with moistures of their own (`--fms`), by code
        "fuel_moisture_pct_by_model": super::forecast_landscape::moisture_by_model_json(&l.moisture_by_model),
        "moisture_log_std": l.moisture_log_std,
        // σ of the members' local R factor (ln L at a lattice node): the moistures' error by place
        "local_ros_log_std": l.local_ros_log_std,
        // what that factor scales: "rate" or "moisture"
        "local_factor": l.local_factor_on.name(),
        "moisture_forecast_factor": [l.moisture_forecast_factor.0, l.moisture_forecast_factor.1],
        // fuel models whose moisture forecast has factors of its own, by code
        "moisture_forecast_factor_by_model": l
            .moisture_forecast_factor_by_model
            .iter()
            .map(|(code, &(dead, live))| (code.to_string(), json!([dead, live])))
            .collect::<serde_json::Map<_, _>>(),
        // moistures learned per fuel model: the correlation of the members' prior between two
        // models (null: one factor pair for all), and the model of each member's pairs
        "moisture_model_correlation": l.moisture_model_correlation,
        "moisture_group_codes": l.moisture_group_codes(),
        // dead moistures conditioned through the stream's station records (null: held as
        // given), with the records a continuation conditions again from
        "dead_moisture": l.conditioning.as_ref().map(|c| c.to_json()),
        "true_wind_variability": l.variability,
        // the true moistures × a smooth factor by place (log_std 0: none)
        "true_moisture_by_place": l.true_moisture_by_place,
        // the truth's own fuel map (`--true-landscape`, absolute; null: the map's)
        "true_landscape": l.true_fuel_map.as_ref().map(|t| t.source_path.clone()),
        // the members' fuel-map error: the probability a member burns a model as a neighbour
        "fuel_swap_probability": l.fuel_swap_probability,
        "historical_wind": match factor {
            Some(f) if cfg.historical != Historical::D => json!({
                "speed_factor": f,
                "turn_deg": (f - 1.0) * firefront::mission::landscape::TURN_PER_FACTOR_DEG,
            }),
            _ => json!("D: speed × a smooth log-normal field, direction + a smooth offset (historical_d)"),
        },
        "dt_s": cfg.scenario.time.dt_s,
        "omega_m": cfg.scenario.fire.omega_m,
    });
    if !l.more_fires.is_empty() {
        // the other fires of an ignition file of several, in the landscape's CRS (absent: one)
        let o = l.origin();
        v["more_fires_m"] = json!(l
            .more_fires
            .iter()
            .map(|r| r.iter().map(|p| [p.x + o.x, p.y + o.y]).collect::<Vec<_>>())
            .collect::<Vec<_>>());
    }
    v
}

fn fov_ring(x: f64, y: f64, side: f64) -> Vec<Point> {
    let h = side / 2.0;
    vec![Point::new(x - h, y - h), Point::new(x + h, y - h), Point::new(x + h, y + h), Point::new(x - h, y + h)]
}

/// Write every output file; returns their names.
// Long by design: one block per output file, in the order the docs list them.
/// SWS's fused fields at the end of a run, as written beside state.json: R (m/min), U (m/s),
/// θ (degrees toward, clockwise from north); NODATA where nothing was measured.
pub const SWS_FUSED_FILES: [&str; 3] =
    ["sws_fused_ros_m_per_min.asc", "sws_fused_wind_speed_m_per_s.asc", "sws_fused_wind_toward_deg.asc"];

fn write_outputs(out: &Path, cfg: &MonitorConfig, d: &MonitorDetail) -> Result<Vec<String>> {
    let s = &cfg.scenario;
    let geo = &s.georef;
    let mut names: Vec<String> = Vec::new();
    let mut put = |name: &str, bytes: &[u8]| -> Result<()> {
        write_atomic(&out.join(name), bytes)?;
        names.push(name.to_string());
        Ok(())
    };
    let to_json = |v: &serde_json::Value| serde_json::to_string(v).expect("json");
    // WGS84 positions: through the scenario's plane, or a landscape's CRS (none without one)
    let lon_lat: Option<Box<dyn Fn(Point) -> [f64; 2] + '_>> = match &cfg.landscape {
        None => Some(Box::new(|p| geo.to_lon_lat(p))),
        Some(l) => {
            l.land.crs.as_ref().map(|c| Box::new(move |p| geojson::lon_lat(c, p)) as Box<dyn Fn(Point) -> [f64; 2]>)
        }
    };
    // a landscape run whose weather stream has clock times: each row's clock time too
    let clock = cfg.landscape.as_ref().filter(|l| l.clock_start.is_some());
    let clocked = |csv: String| match clock {
        Some(l) => firefront::output::append_clock_column(&csv, |t| l.clock_at(t)),
        None => csv,
    };
    put("metrics.csv", clocked(metrics_csv(d)).as_bytes())?;
    put("perimeters.csv", clocked(perimeters::perimeters_csv(&d.snapshots)).as_bytes())?;
    put("uavs.csv", clocked(uavs_csv(d)).as_bytes())?;

    let o = &d.outcome;
    let mut summary = json!({
        "E_sws_m": o.e_sws_m,
        "E_swh_m": o.e_swh_m,
        "E_mwu_m": o.e_mwu_m,
        "E_sws_length_weighted_m": o.e_sws_lw_m,
        "E_swh_length_weighted_m": o.e_swh_lw_m,
        "E_mwu_length_weighted_m": o.e_mwu_lw_m,
        "uavs": cfg.uavs,
        "historical": cfg.historical.letter(),
        "historical_factor": s.historical.factor(cfg.historical.letter()),
        "seed": cfg.seed,
        "planner": cfg.planner.name(),
        "minutes": cfg.minutes,
        "dt_s": s.time.dt_s,
        "replans": o.replans,
        "final_true_perimeter_m": o.minutes.last().map(|m| m.true_perimeter_m),
        "final_true_area_m2": o.minutes.last().map(|m| m.true_area_m2),
        "wall_s": o.wall_s,
    });
    if cfg.planner == PlannerKind::Uncertainty {
        summary["shortcuts"] = json!(o.shortcuts);
    }
    if let Some(l) = cfg.landscape.as_ref().filter(|l| !l.more_fires.is_empty()) {
        // a loop of several fires: how many it started with and how many they are at the end
        // (fires that met are one)
        let st = &d.final_state;
        summary["fires"] = json!({
            "start": l.more_fires.len() + 1,
            "true_at_end": st.more_true_fires.len() + 1,
            "sws_at_end": st.more_sws_fires.len() + 1,
        });
    }
    if let Some(w) = &o.swe {
        let extra = json!({
            "estimator": if cfg.ensemble.is_some_and(|e| e.plan_on_swe) { "ensemble" } else { "sws" },
            "E_swe_m": w.e_swe_m,
            "E_swe_length_weighted_m": w.e_swe_lw_m,
            "spread_skill_ratio": w.spread_skill_ratio,
            "band_coverage": w.band_coverage,
            "crps_front_m": w.crps_front_m,
            "spread_skill_ratio_after_first_look": w.spread_skill_ratio_after_first_look,
            "band_coverage_after_first_look": w.band_coverage_after_first_look,
            "ensemble": w,
        });
        if let (Some(obj), Some(more)) = (summary.as_object_mut(), extra.as_object()) {
            obj.extend(more.clone());
        }
    }
    if cfg.historical == Historical::D {
        // no single factor (historical_factor is null): D's parameters instead
        summary["historical_d"] = serde_json::to_value(s.historical.varying_error()).expect("json");
    }
    if let Some(l) = &cfg.landscape {
        summary["landscape"] = landscape_json(l, cfg);
    }
    put("summary.json", serde_json::to_string_pretty(&summary).expect("json").as_bytes())?;

    match &lon_lat {
        Some(ll) => {
            let several = d.snapshots.iter().any(|s| s.fire > 0);
            let perims: Vec<_> = d
                .snapshots
                .iter()
                .map(|snap| {
                    let mut props = json!({ "t_min": snap.t_min, "role": snap.role });
                    if several {
                        props["fire"] = json!(snap.fire);
                    }
                    if let Some(l) = clock {
                        props["clock"] = json!(l.clock_at(snap.t_min));
                    }
                    geojson::polygon_feature_with(ll, &snap.ring, props)
                })
                .collect();
            put("perimeters.geojson", to_json(&geojson::collection(perims)).as_bytes())?;
            let tracks: Vec<_> = d
                .tracks
                .iter()
                .enumerate()
                .filter(|(_, t)| t.len() >= 2)
                .map(|(j, t)| {
                    let line: Vec<Point> = t.iter().map(|q| Point::new(q.x, q.y)).collect();
                    geojson::line_feature_with(ll, &line, json!({ "uav": j }))
                })
                .collect();
            put("tracks.geojson", to_json(&geojson::collection(tracks)).as_bytes())?;
            let fovs: Vec<_> = d
                .frames
                .iter()
                .flat_map(|fr: &Frame| {
                    fr.uavs.iter().enumerate().filter(|(_, u)| u.fov_side_m > 0.0).map(move |(j, u)| {
                        geojson::polygon_feature_with(
                            ll,
                            &fov_ring(u.x_m, u.y_m, u.fov_side_m),
                            json!({ "t_min": fr.t_min, "uav": j, "z_m": u.z_m, "fov_side_m": u.fov_side_m }),
                        )
                    })
                })
                .collect();
            put("fovs.geojson", to_json(&geojson::collection(fovs)).as_bytes())?;
        }
        None => eprintln!("notice: the landscape has no CRS: no perimeters/tracks/fovs.geojson (WGS84)"),
    }

    // the loop's state at the end (state.json, and SWS's fused fields beside it), and at each
    // `--state-at` time in a folder of its own
    write_state(&mut put, "", cfg, &d.final_state)?;
    for st in &d.states {
        let sub = state_dir_name(st.t_min);
        let path = out.join(&sub);
        std::fs::create_dir_all(&path).map_err(|source| Error::Write { path, source })?;
        write_state(&mut put, &format!("{sub}/"), cfg, st)?;
    }

    let title = format!(
        "firefront monitor: {} UAV(s), historical {}, seed {}, planner {}",
        cfg.uavs,
        cfg.historical.letter(),
        cfg.seed,
        cfg.planner.name()
    );
    let figure_frames: &[Frame] = &d.frames;
    let every_10: Vec<Frame> =
        figure_frames.iter().filter(|fr| (fr.t_min / 10.0 - (fr.t_min / 10.0).round()).abs() < 1e-9).cloned().collect();
    plot::fig8_snapshots_png(&out.join("snapshots.png"), &every_10, &title)?;
    names.push("snapshots.png".to_string());
    let mut put = |name: &str, bytes: &[u8]| -> Result<()> {
        write_atomic(&out.join(name), bytes)?;
        names.push(name.to_string());
        Ok(())
    };
    let coordinates = match &cfg.landscape {
        None => plot_replay::DOMAIN_COORDINATES.to_string(),
        Some(l) => match &l.land.crs {
            Some(c) => format!("Coordinates in km of the landscape's CRS, {}, x east, y north.", c.name),
            None => "Coordinates in km of the landscape's grid (it has no CRS), x east, y north.".to_string(),
        },
    };
    put("replay.html", plot_replay::replay_html_in(figure_frames, &title, &coordinates).as_bytes())?;
    Ok(names)
}

/// Most states `--state-at` keeps (each holds every member's ring).
pub const MAX_STATES: usize = 100;

/// `--state-at`'s times checked (whole minutes in (0, the run's minutes)), sorted, once each.
fn state_times(times: &[f64], minutes: f64) -> Result<Vec<f64>> {
    let mut out = Vec::with_capacity(times.len());
    for &t in times {
        if !(t.is_finite() && t > 0.0 && t < minutes && t == t.round()) {
            return Err(Error::usage(
                "--state-at",
                format!(
                    "each time must be a whole minute after 0 and before the run's end at {} min (the end's state is \
                     state.json) (got {})",
                    fmt_f64(minutes),
                    fmt_f64(t)
                ),
            ));
        }
        out.push(t);
    }
    out.sort_by(f64::total_cmp);
    out.dedup();
    if out.len() > MAX_STATES {
        return Err(Error::usage("--state-at", format!("at most {MAX_STATES} times (got {})", out.len())));
    }
    Ok(out)
}

/// Write a state of the loop as `{prefix}state.json` with SWS's fused fields beside it (what
/// `forecast --from-monitor` continues from).
fn write_state(
    put: &mut impl FnMut(&str, &[u8]) -> Result<()>,
    prefix: &str,
    cfg: &MonitorConfig,
    st: &firefront::mission::LoopState,
) -> Result<()> {
    let s = &cfg.scenario;
    let to_json = |v: &serde_json::Value| serde_json::to_string(v).expect("json");
    // SWS's fused fields: what the UAVs measured (NODATA where the historical field holds), for
    // `forecast --from-monitor DIR --fields sws` and for a GIS (a .prj beside each grid); on a
    // landscape in its CRS
    let (prj, shift) = match &cfg.landscape {
        None => (s.georef.crs().ok().map(|c| c.to_esri_wkt()), Point::origin()),
        Some(l) => (l.land.crs.as_ref().map(|c| c.to_esri_wkt()), l.origin()),
    };
    let fu = &st.fused;
    let mut fused_files = Vec::new();
    for (name, grid, decimals, unit) in [
        (SWS_FUSED_FILES[0], &fu.ros.measured, 3, (|v| v) as fn(f64) -> f64),
        (SWS_FUSED_FILES[1], &fu.wind_speed.measured, 3, |v| v),
        (SWS_FUSED_FILES[2], &fu.wind_dir.measured, 2, |v: f64| v.to_degrees().rem_euclid(360.0)),
    ] {
        let (mut g, values) = grid.cells(unit);
        g.x0_m += shift.x;
        g.y0_m += shift.y;
        if values.iter().any(|v| !v.is_nan()) {
            let window = firefront::ensemble::grid::active_window(&g, |i| !values[i].is_nan(), 0);
            let text = firefront::output::esri::esri_ascii(&g, window, &values, decimals);
            put(&format!("{prefix}{name}"), text.as_bytes())?;
            if let Some(p) = &prj {
                put(&format!("{prefix}{}", std::path::Path::new(name).with_extension("prj").display()), p.as_bytes())?;
            }
            fused_files.push(name);
        }
    }
    let scenario_toml =
        toml::to_string(s).map_err(|e| Error::Runtime(format!("cannot serialise the scenario as TOML: {e}")))?;
    let state = json!({
        "t_min": st.t_min,
        "seed": cfg.seed,
        "historical": cfg.historical.letter(),
        "uavs": cfg.uavs,
        "scenario_toml": scenario_toml,
        "sws_ring": ring_json(&st.sws),
        "true_ring": ring_json(&st.truth),
        "sws_fused_files": fused_files,
    });
    let mut state = state;
    if let (Some(l), Some(obj)) = (&cfg.landscape, state.as_object_mut()) {
        // what `forecast --from-monitor` rebuilds the landscape run from
        obj.insert("landscape".into(), landscape_json(l, cfg));
    }
    if !st.swe.is_empty() {
        if let Some(obj) = state.as_object_mut() {
            obj.insert("swe_ring".into(), json!(ring_json(&st.swe)));
        }
    }
    if let (false, Some(obj)) = (st.more_true_fires.is_empty() && st.more_sws_fires.is_empty(), state.as_object_mut()) {
        // a loop of several fires: the fires beyond the first (`true_ring`, `sws_ring`)
        let rings = |r: &[Vec<Point>]| r.iter().map(|x| ring_json(x)).collect::<Vec<_>>();
        obj.insert("more_true_rings".into(), json!(rings(&st.more_true_fires)));
        obj.insert("more_sws_rings".into(), json!(rings(&st.more_sws_fires)));
    }
    if let (Some(p), Some(obj)) = (&st.parameters, state.as_object_mut()) {
        // the assimilated ensemble: what `forecast --from-monitor` continues from (rings to the
        // millimetre, as perimeters.csv has them)
        let mm = |v: f64| (v * 1000.0).round() / 1000.0;
        // moistures learned per fuel model: a pair per model and member
        let group_codes = cfg.landscape.as_ref().map_or(Vec::new(), |l| l.moisture_group_codes());
        let pairs = group_codes.len().max(1);
        let members: Vec<serde_json::Value> = st
            .members
            .iter()
            .zip(&p.states)
            .enumerate()
            .map(|(m, (ring, member))| {
                let mut v = json!({ "ring": ring.iter().map(|q| [mm(q.x), mm(q.y)]).collect::<Vec<_>>(), "parameters": member });
                // on a landscape, the (dead, live) moisture factors the seen fronts taught it
                // (per fuel model, `landscape.moisture_group_codes`, when learned so)
                if let Some(f) = st.moisture_factors.as_ref().and_then(|f| f.get(m * pairs..(m + 1) * pairs)) {
                    v["moisture_factors"] = match group_codes.is_empty() {
                        true => json!([f[0].0, f[0].1]),
                        false => json!(f.iter().map(|&(dead, live)| [dead, live]).collect::<Vec<_>>()),
                    };
                }
                // with fuel swaps, the models it burns as others: [mapped, burned] code pairs
                if let Some(c) = st.fuel_choices.as_ref().and_then(|c| c.get(m)) {
                    v["fuel_models"] = json!(c.iter().map(|&(from, to)| [from, to]).collect::<Vec<_>>());
                }
                // where it learns them: its latent value per model (`ensemble.fuel_choice_orders`)
                if let Some(z) = st.fuel_latents.as_ref().and_then(|l| l.z.get(m)) {
                    v["fuel_latents"] = json!(z);
                }
                v
            })
            .collect();
        obj.insert(
            "ensemble".into(),
            json!({
                "lattice": {
                    "nx": p.layout.nx, "ny": p.layout.ny, "spacing_m": p.layout.spacing_m, "local": p.local,
                    "channels": p.channels(),
                },
                "prior": cfg.ensemble.as_ref().map(|e| e.prior),
                // the shift test's finds: a forecast reads whether the wind error jumps with the weather
                "shifts": st.shifts,
                "members": members,
            }),
        );
        if let (Some(l), Some(e)) = (&st.fuel_latents, obj.get_mut("ensemble")) {
            // each learned model's choices, slowest first: the order its latent values cut
            e["fuel_choice_orders"] =
                json!(l.codes.iter().zip(&l.orders).map(|(c, o)| json!([c, o])).collect::<Vec<_>>());
        }
    }
    put(&format!("{prefix}state.json"), to_json(&state).as_bytes())?;
    Ok(())
}
