//! `firefront spread`: the fire alone, on the truth fields.

use clap::Args;
use firefront::fire::simulate::simulate_within;
use firefront::fire::Front;
use firefront::output::{geojson, perimeters, prepare_out_dir, write_atomic};
use firefront::scenario::FieldKind;
use firefront::Result;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Args)]
pub struct SpreadArgs {
    /// Scenario file (TOML); default: the built-in paper scenario with its seeded random fields.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Seed of the random fields (default: the scenario's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Simulated time, min.
    #[arg(long, allow_negative_numbers = true)]
    pub minutes: Option<f64>,
    /// Time step, s.
    #[arg(long = "dt-s", allow_negative_numbers = true)]
    pub dt_s: Option<f64>,
    /// Rediscretisation threshold Ω, m.
    #[arg(long = "omega-m", allow_negative_numbers = true)]
    pub omega_m: Option<f64>,
    /// Homogeneous rate of spread, m/min (switches to uniform fields).
    #[arg(long = "ros", allow_negative_numbers = true)]
    pub ros_m_per_min: Option<f64>,
    /// Homogeneous mid-flame wind speed, m/s (switches to uniform fields).
    #[arg(long = "wind-speed", allow_negative_numbers = true)]
    pub wind_speed_m_per_s: Option<f64>,
    /// Direction the wind blows TOWARD (where the head fire goes), degrees clockwise from north
    /// (switches to uniform fields).
    #[arg(long = "wind-toward-deg", allow_negative_numbers = true)]
    pub wind_toward_deg: Option<f64>,
    /// Ignition centre x, m.
    #[arg(long = "ignition-x-m", allow_negative_numbers = true)]
    pub ignition_x_m: Option<f64>,
    /// Ignition centre y, m.
    #[arg(long = "ignition-y-m", allow_negative_numbers = true)]
    pub ignition_y_m: Option<f64>,
    /// Ignition radius, m.
    #[arg(long = "ignition-radius-m", allow_negative_numbers = true)]
    pub ignition_radius_m: Option<f64>,
    /// Number of ignition vertices.
    #[arg(long = "ignition-vertices")]
    pub ignition_vertices: Option<usize>,
    /// Interval between perimeter snapshots, min.
    #[arg(long = "snapshot-every-min", allow_negative_numbers = true)]
    pub snapshot_every_min: Option<f64>,
    /// Output directory.
    #[arg(long, default_value = "out/spread")]
    pub out: PathBuf,
    #[command(flatten)]
    pub land: super::spread_landscape::LandscapeArgs,
}

// Long by design: flag checks in --help order, the run, then its files; a straight sequence.
pub fn run(mut a: SpreadArgs) -> Result<()> {
    if let Some(path) = a.land.farsite_command.clone() {
        let ignition_given = a.ignition_x_m.is_some() || a.ignition_y_m.is_some();
        super::spread_landscape::apply_farsite_command(&path, &mut a.land, ignition_given)?;
    }
    if let Some(flag) = a.land.landscape_only_flag() {
        if a.land.landscape.is_none() && a.scenario.is_none() {
            return Err(firefront::Error::usage(flag, "applies to a landscape run: add --landscape FILE (or demo)"));
        }
    }
    let scenario = match &a.scenario {
        Some(path) => {
            let text = firefront::budget::read_text_limited(path, firefront::limits::MAX_SCENARIO_BYTES)?;
            if firefront::scenario::landscape::is_landscape_scenario(&text) {
                Some(firefront::scenario::landscape::LandscapeScenario::from_file(path)?)
            } else {
                None
            }
        }
        None => None,
    };
    if a.land.landscape.is_some() || scenario.is_some() {
        let mut land = a.land.clone();
        let mut common = super::spread_landscape::CommonFlags {
            minutes: a.minutes,
            dt_s: a.dt_s,
            omega_m: a.omega_m,
            snapshot_every_min: a.snapshot_every_min,
            ignition_x_m: a.ignition_x_m,
            ignition_y_m: a.ignition_y_m,
            ignition_radius_m: a.ignition_radius_m,
            ignition_vertices: a.ignition_vertices,
            out: a.out.clone(),
        };
        let paper = super::spread_landscape::PaperFlags {
            ros: a.ros_m_per_min.is_some(),
            wind_speed: a.wind_speed_m_per_s.is_some(),
            wind_toward: a.wind_toward_deg.is_some(),
            scenario: a.scenario.is_some() && scenario.is_none(),
        };
        let mut custom = match a.land.farsite_input.clone() {
            Some(path) => super::spread_landscape::apply_farsite_inputs(&path, &mut land, &mut common, "--minutes")?,
            None => Vec::new(),
        };
        if let Some(s) = &scenario {
            super::spread_landscape::apply_scenario(s, &mut land, &mut common)?;
            if !custom.is_empty() && !s.fuel_models.is_empty() {
                return Err(firefront::Error::usage(
                    "--farsite-input",
                    "custom fuel models come from the inputs file and from --scenario: give them in one",
                ));
            }
            custom.extend(s.fuel_models.iter().cloned());
        }
        return super::spread_landscape::run(&land, &common, &paper, &custom);
    }
    let mut s = super::load_scenario(a.scenario.as_deref())?;
    if let Some(v) = a.seed {
        s.seed = v;
    }
    if let Some(v) = a.minutes {
        s.time.duration_min = v;
    }
    if let Some(v) = a.dt_s {
        s.time.dt_s = v;
    }
    if let Some(v) = a.omega_m {
        s.fire.omega_m = v;
    }
    if let Some(v) = a.snapshot_every_min {
        s.time.snapshot_every_min = v;
    }
    if a.ros_m_per_min.is_some() || a.wind_speed_m_per_s.is_some() || a.wind_toward_deg.is_some() {
        s.fields.kind = FieldKind::Uniform;
        if let Some(v) = a.ros_m_per_min {
            s.fields.uniform.ros_m_per_min = v;
        }
        if let Some(v) = a.wind_speed_m_per_s {
            s.fields.uniform.wind_speed_m_per_s = v;
        }
        if let Some(v) = a.wind_toward_deg {
            s.fields.uniform.wind_toward_deg = v;
        }
    }
    if let Some(v) = a.ignition_x_m {
        s.ignition.x_m = v;
    }
    if let Some(v) = a.ignition_y_m {
        s.ignition.y_m = v;
    }
    if let Some(v) = a.ignition_radius_m {
        s.ignition.radius_m = v;
    }
    if let Some(v) = a.ignition_vertices {
        s.ignition.vertices = v;
    }
    super::recheck(
        &s,
        &[
            ("time.duration_min", "--minutes"),
            ("time.dt_s", "--dt-s"),
            ("fire.omega_m", "--omega-m"),
            ("time.snapshot_every_min", "--snapshot-every-min"),
            ("fields.uniform.ros_m_per_min", "--ros"),
            ("fields.uniform.wind_speed_m_per_s", "--wind-speed"),
            ("fields.uniform.wind_toward_deg", "--wind-toward-deg"),
            ("ignition.x_m", "--ignition-x-m/--ignition-y-m"),
            ("ignition.y_m", "--ignition-y-m"),
            ("ignition.radius_m", "--ignition-radius-m"),
            ("ignition.vertices", "--ignition-vertices"),
        ],
    )?;
    let inputs = s.true_inputs(s.seed)?;
    let out = prepare_out_dir(&a.out, "--out")?;
    let staged = firefront::staged::Staged::new(&out)?;
    let dir = staged.dir().to_path_buf();
    let p = s.step_params();
    let start = Instant::now();
    let (limit, _) = firefront::budget::budget();
    let max_vertices = limit as f64 / firefront::mission::closed_loop::RING_VERTEX_BYTES;
    let run = simulate_within(
        Front::new(s.ignition_ring(), 0.0),
        &inputs,
        &p,
        s.time.duration_min,
        s.time.snapshot_every_min,
        "true",
        max_vertices,
    )
    .map_err(|g| outgrown_error(g.vertices, g.run.front.t_min, limit))?;
    let wall_s = start.elapsed().as_secs_f64();

    write_atomic(&dir.join("perimeters.csv"), perimeters::perimeters_csv(&run.snapshots).as_bytes())?;
    let features = run
        .snapshots
        .iter()
        .map(|snap| geojson::polygon_feature(&s.georef, &snap.ring, json!({ "t_min": snap.t_min, "role": snap.role })))
        .collect();
    write_atomic(
        &dir.join("perimeters.geojson"),
        serde_json::to_string(&geojson::collection(features)).expect("json").as_bytes(),
    )?;
    let f = &run.front;
    let summary = json!({
        "t_min": f.t_min,
        "area_m2": f.area_m2(),
        "perimeter_m": f.perimeter_m(),
        "vertices": f.ring.len(),
        "steps": run.steps,
        "wall_s": wall_s,
        "seed": s.seed,
        "fields": format!("{:?}", s.fields.kind).to_lowercase(),
    });
    write_atomic(&dir.join("summary.json"), serde_json::to_string_pretty(&summary).expect("json").as_bytes())?;
    staged.commit()?;
    println!(
        "spread: {:.0} min in {} steps ({:.3} s wall): area {:.3} km², perimeter {:.2} km, {} vertices\nwrote {}/perimeters.csv, perimeters.geojson, summary.json",
        f.t_min,
        run.steps,
        wall_s,
        f.area_m2() / 1e6,
        f.perimeter_m() / 1e3,
        f.ring.len(),
        out.display()
    );
    Ok(())
}

/// The run-time failure of a fire whose vertices outgrew the memory budget.
pub fn outgrown_error(vertices: usize, t_min: f64, budget_bytes: u64) -> firefront::Error {
    firefront::Error::Runtime(format!(
        "the fire's perimeters grew to {vertices} vertices at t = {t_min:.1} min; at {} B a vertex \
         that is more than the memory budget ({}): a larger --omega-m (or --max-spacing-m), a \
         shorter run or --max-memory",
        firefront::mission::closed_loop::RING_VERTEX_BYTES,
        firefront::budget::human(budget_bytes as f64)
    ))
}
