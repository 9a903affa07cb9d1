//! The commented TOML form of a scenario (`firefront scenario paper`).

use super::Scenario;

/// One line of documentation per key; a test checks that every key has one.
pub(super) const KEY_DOCS: &[(&str, &str)] = &[
    ("name", "free text"),
    ("seed", "seed of the random fields and of everything random in a run"),
    ("time", "time stepping (paper Table I)"),
    ("time.dt_s", "time step Δt, s (paper: 5)"),
    ("time.duration_min", "simulated time T, min (paper: 120)"),
    ("time.snapshot_every_min", "interval between perimeter snapshots in the outputs, min"),
    (
        "domain",
        "the square domain [0, size_m]², x east, y north, origin at the south-west corner; its edge is non-burnable",
    ),
    ("domain.size_m", "side G, m (paper: 25 km)"),
    (
        "georef",
        "geo-reference for GeoJSON and .prj files: WGS84 position of the domain's south-west corner, transverse Mercator centred on it",
    ),
    ("georef.origin_lat_deg", "latitude of (0, 0), degrees north"),
    ("georef.origin_lon_deg", "longitude of (0, 0), degrees east"),
    ("fire", "fire-front model"),
    ("fire.omega_m", "rediscretisation threshold Ω of eq. (4), m (paper: 50)"),
    ("fire.merge_fraction", "vertices closer than merge_fraction·Ω are merged where the front converges, in [0, 0.5)"),
    ("fire.lb_max", "cap on the length-to-breadth ratio LB (FARSITE: 8)"),
    ("ignition", "ignition: a regular polygon (the paper gives N0 = 80 around (10 km, 10 km) but no radius)"),
    ("ignition.x_m", "centre x, m"),
    ("ignition.y_m", "centre y, m"),
    ("ignition.radius_m", "radius, m"),
    ("ignition.vertices", "number of vertices N0"),
    ("fields", "inputs of the true fire: kind = \"paper\" (seeded random, Table I), \"uniform\" or \"raster\""),
    ("fields.kind", "paper | uniform | raster"),
    ("fields.paper", "the paper's random fields: R per random cell, U and θ on a smooth lattice"),
    ("fields.paper.ros_mean_max_m_per_min", "μ_R is drawn per run in (0, this], m/min (paper: 120)"),
    ("fields.paper.ros_mean_m_per_min", "fix μ_R instead of drawing it, m/min (optional)"),
    ("fields.paper.ros_rel_std", "σ_R/μ_R (paper: 0.1)"),
    ("fields.paper.cuts_min", "fewest random cut lines along each axis of the R partition"),
    ("fields.paper.cuts_max", "most random cut lines along each axis of the R partition"),
    ("fields.paper.wind_speed_mean_m_per_s", "μ_U, m/s (paper: 2)"),
    ("fields.paper.wind_speed_std_m_per_s", "σ_U, m/s (paper: 0.2)"),
    ("fields.paper.wind_dir_std_deg", "σ_θ, degrees (paper: π/36 = 5°)"),
    ("fields.paper.wind_lattice_m", "spacing of the wind lattice (bilinear in between), m"),
    ("fields.paper.wind_redraw_min", "the wind direction is re-drawn this often around μ_θ(t), min"),
    ("fields.uniform", "homogeneous inputs (also the fallback of missing rasters)"),
    ("fields.uniform.ros_m_per_min", "rate of spread R, m/min"),
    ("fields.uniform.wind_speed_m_per_s", "mid-flame wind speed U, m/s"),
    (
        "fields.uniform.wind_toward_deg",
        "direction the wind blows TOWARD (where the head fire goes), degrees clockwise from north",
    ),
    ("fields.raster", "ESRI ASCII grids in domain metres; paths relative to this file"),
    ("fields.raster.ros_path", "grid of R, m/min (required for kind = \"raster\")"),
    ("fields.raster.wind_speed_path", "grid of U, m/s (optional)"),
    (
        "fields.raster.wind_toward_deg_path",
        "grid of the direction the wind blows toward, degrees clockwise from north (optional)",
    ),
    ("uavs", "the UAV team (paper Table I)"),
    ("uavs.count", "number of UAVs M"),
    ("uavs.depot_x_m", "depot x, m (paper: 11.5 km)"),
    ("uavs.depot_y_m", "depot y, m (paper: 11.5 km)"),
    ("uavs.speed_m_per_s", "reference speed V_ref, m/s (paper: 15)"),
    ("uavs.sensor_size_mm", "camera sensor size S, mm (paper: 24)"),
    ("uavs.focal_length_mm", "lens focal length F, mm (paper: 24)"),
    ("uavs.scaling", "altitude scaling factor s ≥ 1 of eq. (10) (paper: 2)"),
    ("uavs.first_deploy_min", "the first UAV leaves the depot this long after ignition, min (paper text: 2)"),
    ("uavs.deploy_interval_min", "one more UAV leaves every this many minutes, min (paper text: 1)"),
    ("uavs.altitude_min_m", "lowest waypoint altitude, m (eq. 10 gives 0 where d = 0)"),
    ("uavs.altitude_max_m", "highest waypoint altitude, m"),
    ("uavs.wind_sense_radius_m", "measured U and θ overwrite the fused wind within this radius of the UAV, m"),
    ("uavs.noise_position_m", "σ of the noise on measured perimeter points, m (0: exact)"),
    ("uavs.noise_ros_rel", "relative σ of the noise on measured R (0: exact)"),
    ("uavs.noise_wind_speed_m_per_s", "σ of the noise on measured U, m/s"),
    ("uavs.noise_wind_dir_deg", "σ of the noise on measured θ, degrees"),
    (
        "historical",
        "historical data: A, B, C = true fields × factor (Table I: R, U and θ alike); D = a spatially varying error (not in the paper)",
    ),
    (
        "historical.scenario",
        "A (under-estimated), B (close), C (over-estimated) or D (smooth random error, the d_* keys)",
    ),
    ("historical.factor_a", "factor of scenario A (paper: 0.6)"),
    ("historical.factor_b", "factor of scenario B (paper: 1.05)"),
    ("historical.factor_c", "factor of scenario C (paper: 1.4)"),
    (
        "historical.d_log_std",
        "D: R and U are the truth × exp(σZ − σ²/2), Z a smooth unit Gaussian random field per input (mean-one factor); this is σ, in [0, 3]",
    ),
    (
        "historical.d_length_m",
        "D: correlation length ℓ of the Z fields (Gaussian covariance exp(−r²/2ℓ²), 0.61 at ℓ), m, ≥ domain/100",
    ),
    ("historical.d_dir_std_deg", "D: θ is the truth + s·Z_θ(x, y, t); this is s, degrees"),
    ("historical.d_time_min", "D: correlation time of Z_θ (exp(−τ²/2T²), 0.61 at T), min"),
];

fn doc(path: &str) -> Option<&'static str> {
    KEY_DOCS.iter().find(|(k, _)| *k == path).map(|(_, d)| *d)
}

/// Optional keys not present in a default scenario, shown commented out.
const OPTIONAL_SHOWN: &[(&str, &str)] = &[
    ("fields.paper", "# ros_mean_m_per_min = 60.0"),
    ("fields.raster", "# ros_path = \"ros.asc\"\n# wind_speed_path = \"wind_speed.asc\"\n# wind_toward_deg_path = \"wind_toward_deg.asc\""),
];

pub(super) fn commented_toml(s: &Scenario) -> String {
    let v = toml::Value::try_from(s).expect("scenario serialises");
    let mut out = String::from(
        "# firefront scenario. Units are in the key names; wind directions say TOWARD or FROM.\n\
         # Check a file with `firefront check FILE`.\n\n",
    );
    emit(v.as_table().expect("table"), "", &mut out);
    out
}

fn emit(t: &toml::Table, prefix: &str, out: &mut String) {
    // plain keys first, then sub-tables, as TOML requires
    for (k, v) in t.iter().filter(|(_, v)| !v.is_table()) {
        let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        let value = v.to_string();
        match doc(&path) {
            Some(d) => out.push_str(&format!("{k} = {value}  # {d}\n")),
            None => out.push_str(&format!("{k} = {value}\n")),
        }
    }
    if let Some((_, extra)) = OPTIONAL_SHOWN.iter().find(|(p, _)| *p == prefix) {
        out.push_str(extra);
        out.push('\n');
    }
    for (k, v) in t.iter().filter(|(_, v)| v.is_table()) {
        let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        out.push('\n');
        if let Some(d) = doc(&path) {
            out.push_str(&format!("# {d}\n"));
        }
        out.push_str(&format!("[{path}]\n"));
        emit(v.as_table().expect("table"), &path, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paths(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
        for (k, v) in t {
            let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
            if let Some(st) = v.as_table() {
                paths(st, &p, out);
            }
            out.push(p);
        }
    }

    #[test]
    fn every_key_is_documented() {
        let v = toml::Value::try_from(Scenario::paper()).unwrap();
        let mut all = Vec::new();
        paths(v.as_table().unwrap(), "", &mut all);
        for p in all {
            assert!(doc(&p).is_some(), "key `{p}` has no documentation in KEY_DOCS");
        }
    }
}
