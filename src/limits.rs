//! Physical and size ranges of every numeric input, in one place.
//!
//! `firefront check` and every command apply the same checks (scenario keys through
//! [`crate::scenario::Scenario::check`], flags through the commands, values read back from CSV,
//! JSON and grid files through their readers), so a file `check` accepts is accepted by the
//! commands and the other way round. The ranges are generous for real fires and small enough
//! that nothing a file or flag asks for can exhaust memory or run without end:
//!
//! | input | range |
//! |---|---|
//! | `domain.size_m` | [10 m, 1000 km] |
//! | `time.duration_min`, start times, horizons | (0, one week = 10 080 min] |
//! | `time.dt_s` | (0, 3600 s], shorter than the duration, at most 10 M steps |
//! | `time.snapshot_every_min` | (0, one week], at most 100 000 snapshots a run |
//! | rates of spread R (`ros_*`, `--ros`, raster cells) | [0, 1000 m/min] |
//! | wind speeds U (`wind_speed_*`, `--wind-speed`, raster cells) | [0, 100 m/s] |
//! | relative σ (`ros_rel_std`, `uavs.noise_ros_rel`) | [0, 10] |
//! | angles (`*_deg`, toward directions) | within ±3600° (σ: [0, 360°]) |
//! | `fire.omega_m` (Ω) | [max(0.1 m, domain / 10⁵), 1000 km] |
//! | `fire.lb_max` | [1, 100] |
//! | `ignition.vertices` | [3, 10 000] |
//! | `fields.paper.cuts_min/max` | [0, 10 000] |
//! | `fields.paper.wind_lattice_m` | [max(1 m, domain / 1000), 10 000 km] |
//! | `fields.paper.wind_redraw_min` | [0.1 min, ∞), and lattice nodes × periods ≤ 10⁸ |
//! | `uavs.count`, `--uavs` | [0, 64] (a study: [1, 64]) |
//! | UAV speed | (0, 500 m/s]; altitudes (0, 20 km]; sensor/focal length (0, 1000 mm]; scaling [1, 1000] |
//! | UAV noise on positions / wind sensing radius | [0, 1000 km] |
//! | depot | within [−1000 km, 2000 km]² |
//! | historical factors | (0, 10] |
//! | historical D (`d_log_std`, `d_length_m`, `d_dir_std_deg`, `d_time_min`) | [0, 3]; [max(1 m, domain / 100), 10 000 km]; [0, 360°]; [0.1 min, 10⁶ min] |
//! | ensemble members | [1, 65 536], their arrival bits and noise lattices within the memory budget |
//! | fuel models whose moistures the members learn apart (`--moisture-model-correlation`, a state's `moisture_group_codes` and pairs), and per-model forecast factors | at most 64 |
//! | forecast σ (`--ros-log-std`, `--noise-log-std`) | [0, 3]; wind σ [0, 100 m/s]; direction σ [0, 360°] |
//! | `--noise-length-m` | ≥ max(1 m, domain / 10 000) |
//! | `--horizon-min` | longer than one time step, at most a week |
//! | `--from-monitor` files (`state.json`; an older run's CSV and summary) | every key present, times in [0, a week], coordinates in [−domain, 2 × domain], rings ≥ 3 vertices, seed a u64, historical A/B/C/D, UAVs [0, 64], `scenario_toml` as a scenario file |
//! | `study.json` read back | at most 64 MiB, 10⁷ runs, UAV counts in [1, 64] |
//! | study runs in all | [1, 10 000 000] |
//! | worker threads (`--threads`, `RAYON_NUM_THREADS`) | [1, 4096] and within the memory budget |
//! | scenario files | at most 16 MiB |
//! | ESRI grids | ncols, nrows integers in [1, 10⁶], at most 10⁹ cells, finite georeference |
//! | weather streams (CSV, `.wnd`, `.wtr`, `.wxs`), `.fms` | at most 16 MiB and 100 000 rows, times within a year (±527 040 min) of the start, strictly increasing |
//! | 20-ft wind speeds in weather streams and wind grids | [0, 100 m/s]; directions (FROM) [0, 360°] |
//! | dead fuel moistures (1-h, 10-h, 100-h) | [1, 100] % |
//! | live fuel moistures (herbaceous, woody) | [10, 400] % |
//! | `.fms` fuel model numbers | [0, 256] (0: every model) |
//! | gridded wind periods | at most 10 000, their grids within the memory budget |
//! | ignition and barrier files (CSV, GeoJSON, shapefile), `forecast --assets` (GeoJSON) | at most 64 MiB, 100 000 features, 10⁶ vertices in all, finite coordinates (projected within ±10⁸ m; longitude [−180, 180]°, latitude [−90, 90]°) |
//!
//! Sizes that depend on several inputs (lattices, grids, member arrays) are also checked
//! against the memory budget ([`crate::budget`]) before they are allocated.

/// Smallest domain side, m.
pub const MIN_DOMAIN_M: f64 = 10.0;
/// Largest domain side, m (1000 km).
pub const MAX_DOMAIN_M: f64 = 1_000_000.0;
/// Longest simulated duration, start time or horizon, min (a week).
pub const MAX_DURATION_MIN: f64 = 10_080.0;
/// Longest time step, s.
pub const MAX_DT_S: f64 = 3600.0;
/// Most time steps of one run.
pub const MAX_STEPS: f64 = 10_000_000.0;
/// Most perimeter snapshots of one run (duration / snapshot interval).
pub const MAX_SNAPSHOTS: f64 = 100_000.0;
/// Largest rate of spread, m/min.
pub const MAX_ROS_M_PER_MIN: f64 = 1000.0;
/// Largest wind speed, m/s.
pub const MAX_WIND_M_PER_S: f64 = 100.0;
/// Largest relative standard deviation.
pub const MAX_REL_STD: f64 = 10.0;
/// Largest |angle|, degrees (directions).
pub const MAX_ANGLE_DEG: f64 = 3600.0;
/// Largest angular σ, degrees.
pub const MAX_ANGLE_STD_DEG: f64 = 360.0;
/// Smallest Ω, m, whatever the domain.
pub const MIN_OMEGA_M: f64 = 0.1;
/// Smallest Ω as a fraction of the domain side.
pub const MIN_OMEGA_DOMAIN_FRACTION: f64 = 1e-5;
/// Largest length-to-breadth ratio of the fire ellipse.
pub const MAX_LB: f64 = 100.0;
/// Most ignition vertices.
pub const MAX_IGNITION_VERTICES: usize = 10_000;
/// Most separate fires an ignition file, a landscape ensemble or a loop's state may hold.
pub const MAX_FIRES: usize = 1000;
/// Most random cuts per axis of the paper's R partition.
pub const MAX_CUTS: usize = 10_000;
/// Smallest wind lattice spacing, m, whatever the domain.
pub const MIN_LATTICE_M: f64 = 1.0;
/// Most wind lattice intervals per axis (spacing ≥ domain / this).
pub const MAX_LATTICE_INTERVALS: f64 = 1000.0;
/// Shortest wind re-draw interval, min.
pub const MIN_REDRAW_MIN: f64 = 0.1;
/// Most lattice node values over all wind periods of a run.
pub const MAX_LATTICE_VALUES: f64 = 1e8;
/// Most UAVs of a monitoring run.
pub const MAX_UAVS: usize = 64;
/// Fastest UAV, m/s.
pub const MAX_UAV_SPEED_M_PER_S: f64 = 500.0;
/// Highest UAV altitude, m.
pub const MAX_ALTITUDE_M: f64 = 20_000.0;
/// Largest sensor size or focal length, mm.
pub const MAX_OPTICS_MM: f64 = 1000.0;
/// Largest FOV scaling s.
pub const MAX_SCALING: f64 = 1000.0;
/// Largest historical factor.
pub const MAX_FACTOR: f64 = 10.0;
/// Largest σ of ln(factor) of historical scenario D.
pub const MAX_D_LOG_STD: f64 = 3.0;
/// Largest correlation length of historical scenario D, m (10 000 km).
pub const MAX_D_LENGTH_M: f64 = 1e7;
/// Smallest correlation length of historical scenario D as a fraction of the domain side.
pub const MIN_D_LENGTH_DOMAIN_FRACTION: f64 = 0.01;
/// Longest correlation time of historical scenario D, min.
pub const MAX_D_TIME_MIN: f64 = 1e6;
/// Most fuel models whose moistures each member learns apart (a factor pair each); also the
/// most per-model moisture forecast factors a run takes.
pub const MAX_LEARNED_MOISTURE_MODELS: usize = 64;

/// Largest |ln factor| an assimilated ensemble's state may hold (an R or wind-speed multiplier,
/// or a shift of one, read back from a state file): e^20 ≈ 5·10⁸, far past any learned
/// correction (the priors' σ is at most 3), short of what overflows a member's step.
pub const MAX_LEARNED_LN_FACTOR: f64 = 20.0;

/// Most ensemble members.
pub const MAX_MEMBERS: usize = 65_536;
/// Most runs of a study (all cells).
pub const MAX_STUDY_RUNS: usize = 10_000_000;
/// Bytes a study keeps per run (records, bookkeeping), for the budget.
pub const STUDY_BYTES_PER_RUN: f64 = 1024.0;
/// Most worker threads.
pub const MAX_THREADS: usize = 4096;
/// Address space a worker thread takes (stack and bookkeeping), bytes, for the budget.
pub const THREAD_BYTES: f64 = 4.0 * 1024.0 * 1024.0;
/// Largest scenario file, bytes.
pub const MAX_SCENARIO_BYTES: u64 = 16 * 1024 * 1024;
/// Most columns or rows of an ESRI grid.
pub const MAX_GRID_AXIS: f64 = 1_000_000.0;
/// Most cells of an ESRI grid.
pub const MAX_GRID_CELLS: f64 = 1e9;
/// Largest weather stream or `.fms` file, bytes.
pub const MAX_WEATHER_BYTES: u64 = 16 * 1024 * 1024;
/// Most rows (periods) of a weather stream.
pub const MAX_WEATHER_PERIODS: usize = 100_000;
/// Farthest a weather row may lie from the start, min (a leap year).
pub const MAX_WEATHER_SPAN_MIN: f64 = 527_040.0;
/// Smallest and largest dead fuel moisture (1-h, 10-h, 100-h), %.
pub const MIN_DEAD_MOISTURE_PCT: f64 = 1.0;
pub const MAX_DEAD_MOISTURE_PCT: f64 = 100.0;
/// Smallest and largest live fuel moisture (herbaceous, woody), %.
pub const MIN_LIVE_MOISTURE_PCT: f64 = 10.0;
pub const MAX_LIVE_MOISTURE_PCT: f64 = 400.0;
/// Largest fuel model number in an `.fms` file.
pub const MAX_FUEL_MODEL_NUMBER: f64 = 256.0;
/// Most periods of a gridded wind series.
pub const MAX_WIND_GRID_PERIODS: usize = 10_000;
/// Largest ignition or barrier file (CSV, GeoJSON, `.shp`), bytes.
pub const MAX_VECTOR_BYTES: u64 = 64 * 1024 * 1024;
/// Most features of an ignition or barrier file.
pub const MAX_VECTOR_FEATURES: usize = 100_000;
/// Most vertices of an ignition or barrier file, all features together.
pub const MAX_VECTOR_VERTICES: usize = 1_000_000;
/// Most probes one observation (`forecast --observe`) assimilates: a perimeter's probes or a
/// time's hotspots (the augmented filter costs members × (parameters + probes) per probe).
pub const MAX_OBSERVATION_PROBES: usize = 2_000;
/// Most observation times of an `--observe` file.
pub const MAX_OBSERVATIONS: usize = 10_000;
/// Largest |x| or |y| of a projected coordinate in an ignition or barrier file, m.
pub const MAX_PROJECTED_COORD_M: f64 = 1e8;
/// Most problems listed for one file (the count of the rest is given).
pub const MAX_PROBLEMS_LISTED: usize = 100;

/// Smallest Ω for a domain of side `domain_m`.
pub fn min_omega_m(domain_m: f64) -> f64 {
    MIN_OMEGA_M.max(domain_m * MIN_OMEGA_DOMAIN_FRACTION)
}

/// Smallest correlation length of historical scenario D for a domain of side `domain_m`.
pub fn min_d_length_m(domain_m: f64) -> f64 {
    1.0f64.max(domain_m * MIN_D_LENGTH_DOMAIN_FRACTION)
}

/// Smallest wind lattice spacing for a domain of side `domain_m`.
pub fn min_lattice_m(domain_m: f64) -> f64 {
    MIN_LATTICE_M.max(domain_m / MAX_LATTICE_INTERVALS)
}

/// Nodes per axis of the paper's wind lattice (as `field::paper::generate` builds it).
pub fn lattice_nodes_per_axis(domain_m: f64, spacing_m: f64) -> f64 {
    (domain_m / spacing_m).ceil() + 1.0
}

/// Upper bound of the number of wind periods of the paper's fields over `duration_min`.
pub fn wind_periods(duration_min: f64, redraw_min: f64) -> f64 {
    (duration_min / redraw_min).floor() + 5.0
}

/// `v` in `[lo, hi]` (`lo_open`: `(lo, hi]`) and finite; else a message naming the range.
pub fn in_range(v: f64, lo: f64, hi: f64, lo_open: bool) -> Result<(), String> {
    let ok = v.is_finite() && if lo_open { v > lo } else { v >= lo } && v <= hi;
    if ok {
        return Ok(());
    }
    let lo_s = if lo_open { format!("> {}", fmt(lo)) } else { format!("≥ {}", fmt(lo)) };
    if hi.is_finite() {
        Err(format!("must be a finite number {lo_s} and ≤ {} (got {})", fmt(hi), fmt(v)))
    } else {
        Err(format!("must be a finite number {lo_s} (got {})", fmt(v)))
    }
}

/// A number for a message: integers without a fraction, very large and very small numbers in
/// exponent form (`1e300`, not 301 digits), else the shortest form.
pub fn fmt(v: f64) -> String {
    if !v.is_finite() {
        format!("{v}")
    } else if v != 0.0 && (v.abs() >= 1e15 || v.abs() < 1e-4) {
        format!("{v:e}")
    } else if v == v.trunc() {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_read_well() {
        assert!(in_range(5.0, 0.0, 10.0, true).is_ok());
        assert!(in_range(0.0, 0.0, 10.0, true).unwrap_err().contains("> 0 and ≤ 10"));
        assert!(in_range(f64::NAN, 0.0, 10.0, false).unwrap_err().contains("NaN"));
        assert!(in_range(f64::INFINITY, 0.0, f64::INFINITY, false).is_err());
        assert_eq!(min_omega_m(25_000.0), 0.25);
        assert_eq!(fmt(1e300), "1e300");
        assert_eq!(fmt(-1e-12), "-1e-12");
        assert_eq!(fmt(2.5), "2.5");
        assert_eq!(fmt(25_000.0), "25000");
        assert_eq!(min_lattice_m(25_000.0), 25.0);
    }
}
