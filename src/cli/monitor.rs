//! `firefront monitor`: the paper's closed-loop multi-UAV monitoring run, with its files.

use clap::Args;
use firefront::math::Point;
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
    /// Planner: `paper` (Algorithm 1) or `circulate` (Casbeer et al. 2006 baseline).
    #[arg(long, value_enum, default_value_t = PlannerKind::Paper)]
    pub planner: PlannerKind,
    /// Output directory.
    #[arg(long, default_value = "out/monitor")]
    pub out: PathBuf,
}

/// Most UAVs a run accepts.
const MAX_UAVS: usize = firefront::limits::MAX_UAVS;

pub fn run(a: MonitorArgs) -> Result<()> {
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
    let out = prepare_out_dir(&a.out, "--out")?;
    let cfg = MonitorConfig {
        scenario: s.clone(),
        uavs: s.uavs.count,
        historical,
        seed: s.seed,
        minutes: s.time.duration_min,
        planner,
    };
    eprintln!(
        "monitor: {} min, {} UAV(s), historical {}, seed {}, planner {} …",
        fmt_f64(cfg.minutes),
        cfg.uavs,
        historical.letter(),
        cfg.seed,
        planner.name()
    );
    let d = run_monitor_detailed(&cfg, &DetailOptions::full())?;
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
    println!("E_d (eq. 7, mean over minutes of eq. 8 ε_d):");
    println!("  SWS (system: model on fused perimeter and fields)  {:>9.1} m", o.e_sws_m);
    println!("  SWH (model on historical fields only)              {:>9.1} m", o.e_swh_m);
    println!("  MWU (UAV measurements only, no model)              {:>9.1} m", o.e_mwu_m);
    println!("wrote {}/{{{}}}", out.display(), written.join(", "));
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
    h.push_str(",true_area_m2,sws_area_m2,swh_area_m2,mwu_area_m2,airborne_uavs\n");
    let mut s = h;
    for m in &d.outcome.minutes {
        let mut row = vec![f(m.t_min), f(m.eps_sws_m), f(m.eps_swh_m), f(m.eps_mwu_m), f(m.true_perimeter_m)];
        row.extend([m.lw_sws_m, m.lw_swh_m, m.lw_mwu_m].map(f));
        for arr in [m.smd_m, m.hausdorff_m, m.sorensen, m.jaccard] {
            row.extend(arr.map(f));
        }
        row.extend([m.true_area_m2, m.sws_area_m2, m.swh_area_m2, m.mwu_area_m2].map(f));
        row.push(m.airborne.to_string());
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

fn fov_ring(x: f64, y: f64, side: f64) -> Vec<Point> {
    let h = side / 2.0;
    vec![Point::new(x - h, y - h), Point::new(x + h, y - h), Point::new(x + h, y + h), Point::new(x - h, y + h)]
}

/// Write every output file; returns their names.
// Long by design: one block per output file, in the order the docs list them.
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
    put("metrics.csv", metrics_csv(d).as_bytes())?;
    put("perimeters.csv", perimeters::perimeters_csv(&d.snapshots).as_bytes())?;
    put("uavs.csv", uavs_csv(d).as_bytes())?;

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
    if cfg.historical == Historical::D {
        // no single factor (historical_factor is null): D's parameters instead
        summary["historical_d"] = serde_json::to_value(s.historical.varying_error()).expect("json");
    }
    put("summary.json", serde_json::to_string_pretty(&summary).expect("json").as_bytes())?;

    let perims: Vec<_> = d
        .snapshots
        .iter()
        .map(|snap| geojson::polygon_feature(geo, &snap.ring, json!({ "t_min": snap.t_min, "role": snap.role })))
        .collect();
    put("perimeters.geojson", to_json(&geojson::collection(perims)).as_bytes())?;
    let tracks: Vec<_> = d
        .tracks
        .iter()
        .enumerate()
        .filter(|(_, t)| t.len() >= 2)
        .map(|(j, t)| {
            let line: Vec<Point> = t.iter().map(|q| Point::new(q.x, q.y)).collect();
            geojson::line_feature(geo, &line, json!({ "uav": j }))
        })
        .collect();
    put("tracks.geojson", to_json(&geojson::collection(tracks)).as_bytes())?;
    let fovs: Vec<_> = d
        .frames
        .iter()
        .flat_map(|fr: &Frame| {
            fr.uavs.iter().enumerate().filter(|(_, u)| u.fov_side_m > 0.0).map(move |(j, u)| {
                geojson::polygon_feature(
                    geo,
                    &fov_ring(u.x_m, u.y_m, u.fov_side_m),
                    json!({ "t_min": fr.t_min, "uav": j, "z_m": u.z_m, "fov_side_m": u.fov_side_m }),
                )
            })
        })
        .collect();
    put("fovs.geojson", to_json(&geojson::collection(fovs)).as_bytes())?;

    let scenario_toml =
        toml::to_string(s).map_err(|e| Error::Runtime(format!("cannot serialise the scenario as TOML: {e}")))?;
    let state = json!({
        "t_min": d.final_t_min,
        "seed": cfg.seed,
        "historical": cfg.historical.letter(),
        "uavs": cfg.uavs,
        "scenario_toml": scenario_toml,
        "sws_ring": ring_json(&d.final_sws),
        "true_ring": ring_json(&d.final_truth),
    });
    put("state.json", to_json(&state).as_bytes())?;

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
    put("replay.html", plot_replay::replay_html(figure_frames, &title).as_bytes())?;
    Ok(names)
}
