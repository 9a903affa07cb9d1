//! Scenario files: TOML, Table I of the paper as defaults, every problem reported at once.
//!
//! Unknown keys are rejected, values are checked for type and range, and each problem names its
//! key path and TOML line:column. `firefront scenario paper` prints the built-in scenario as a
//! commented TOML file; `firefront check FILE` lists all problems of a file.

mod docs;
pub mod landscape;
mod validate;

use crate::error::{Error, Result};
use crate::field::paper::PaperFieldParams;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub use validate::{parse_scenario, Problem};

/// A complete scenario. Every section and key has a default (Table I of the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Free text.
    pub name: String,
    /// Seed of the random fields (and of everything random in a run).
    pub seed: u64,
    pub time: TimeCfg,
    pub domain: DomainCfg,
    pub georef: GeoRef,
    pub fire: FireCfg,
    pub ignition: IgnitionCfg,
    pub fields: FieldsCfg,
    pub uavs: UavCfg,
    pub historical: HistoricalCfg,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            name: "paper".into(),
            seed: 1,
            time: TimeCfg::default(),
            domain: DomainCfg::default(),
            georef: GeoRef::default(),
            fire: FireCfg::default(),
            ignition: IgnitionCfg::default(),
            fields: FieldsCfg::default(),
            uavs: UavCfg::default(),
            historical: HistoricalCfg::default(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeCfg {
    pub dt_s: f64,
    pub duration_min: f64,
    pub snapshot_every_min: f64,
}
impl Default for TimeCfg {
    fn default() -> Self {
        Self { dt_s: 5.0, duration_min: 120.0, snapshot_every_min: 10.0 }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DomainCfg {
    pub size_m: f64,
}
impl Default for DomainCfg {
    fn default() -> Self {
        Self { size_m: 25_000.0 }
    }
}

/// Geo-reference of the local plane: the domain's south-west corner in WGS84; the plane is the
/// transverse Mercator centred on it (`crate::crs::Crs::local_plane`, see `GeoRef::crs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeoRef {
    pub origin_lat_deg: f64,
    pub origin_lon_deg: f64,
}
impl Default for GeoRef {
    fn default() -> Self {
        // Central Cyprus, where the paper's authors work; an arbitrary but real place.
        Self { origin_lat_deg: 35.0, origin_lon_deg: 33.0 }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FireCfg {
    pub omega_m: f64,
    pub merge_fraction: f64,
    pub lb_max: f64,
}
impl Default for FireCfg {
    fn default() -> Self {
        Self { omega_m: 50.0, merge_fraction: 0.1, lb_max: crate::fire::DEFAULT_LB_MAX }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IgnitionCfg {
    pub x_m: f64,
    pub y_m: f64,
    pub radius_m: f64,
    pub vertices: usize,
}
impl Default for IgnitionCfg {
    fn default() -> Self {
        Self { x_m: 10_000.0, y_m: 10_000.0, radius_m: 100.0, vertices: 80 }
    }
}

/// Which fields drive the true fire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FieldKind {
    /// The paper's seeded random fields (Table I).
    Paper,
    /// Homogeneous R, U, θ.
    Uniform,
    /// ESRI ASCII grids (missing ones fall back to the uniform values).
    Raster,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FieldsCfg {
    pub kind: FieldKind,
    pub paper: PaperFieldParams,
    pub uniform: UniformFieldCfg,
    pub raster: RasterFieldCfg,
}
impl Default for FieldsCfg {
    fn default() -> Self {
        Self {
            kind: FieldKind::Paper,
            paper: PaperFieldParams::default(),
            uniform: UniformFieldCfg::default(),
            raster: RasterFieldCfg::default(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UniformFieldCfg {
    pub ros_m_per_min: f64,
    pub wind_speed_m_per_s: f64,
    /// Direction the wind blows toward, degrees clockwise from north.
    pub wind_toward_deg: f64,
}
impl Default for UniformFieldCfg {
    fn default() -> Self {
        Self { ros_m_per_min: 30.0, wind_speed_m_per_s: 2.0, wind_toward_deg: 45.0 }
    }
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RasterFieldCfg {
    /// ESRI ASCII grid of R, m/min (relative paths are relative to the scenario file).
    pub ros_path: Option<String>,
    /// ESRI ASCII grid of U, m/s.
    pub wind_speed_path: Option<String>,
    /// ESRI ASCII grid of the direction the wind blows toward, degrees clockwise from north.
    pub wind_toward_deg_path: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UavCfg {
    pub count: usize,
    pub depot_x_m: f64,
    pub depot_y_m: f64,
    pub speed_m_per_s: f64,
    pub sensor_size_mm: f64,
    pub focal_length_mm: f64,
    pub scaling: f64,
    pub first_deploy_min: f64,
    pub deploy_interval_min: f64,
    pub altitude_min_m: f64,
    pub altitude_max_m: f64,
    pub wind_sense_radius_m: f64,
    pub noise_position_m: f64,
    pub noise_ros_rel: f64,
    pub noise_wind_speed_m_per_s: f64,
    pub noise_wind_dir_deg: f64,
}
impl Default for UavCfg {
    fn default() -> Self {
        Self {
            count: 3,
            depot_x_m: 11_500.0,
            depot_y_m: 11_500.0,
            speed_m_per_s: 15.0,
            sensor_size_mm: 24.0,
            focal_length_mm: 24.0,
            scaling: 2.0,
            first_deploy_min: 2.0,
            deploy_interval_min: 1.0,
            altitude_min_m: 50.0,
            altitude_max_m: 1000.0,
            wind_sense_radius_m: 500.0,
            noise_position_m: 0.0,
            noise_ros_rel: 0.0,
            noise_wind_speed_m_per_s: 0.0,
            noise_wind_dir_deg: 0.0,
        }
    }
}

/// Historical data. Scenarios A, B, C of Table I: the true fields scaled by a factor (A 0.6,
/// B 1.05, C 1.4, applied to R, U and θ alike). Scenario D (not in the paper): a spatially
/// varying error, R and U times mean-one log-normal factors exp(σZ − σ²/2) and θ plus s·Z, with
/// Z smooth Gaussian random fields drawn from the run's seed ([`crate::field::gaussian`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HistoricalCfg {
    pub scenario: String,
    pub factor_a: f64,
    pub factor_b: f64,
    pub factor_c: f64,
    /// D: σ of ln(R_hist/R_true) and ln(U_hist/U_true).
    pub d_log_std: f64,
    /// D: correlation length ℓ of the error fields, m (correlation e^(−1/2) at ℓ).
    pub d_length_m: f64,
    /// D: σ s of the wind direction offset, degrees.
    pub d_dir_std_deg: f64,
    /// D: correlation time of the wind direction offset, min.
    pub d_time_min: f64,
}
impl Default for HistoricalCfg {
    fn default() -> Self {
        let d = crate::field::gaussian::VaryingErrorParams::default();
        Self {
            scenario: "A".into(),
            factor_a: 0.6,
            factor_b: 1.05,
            factor_c: 1.4,
            d_log_std: d.log_std,
            d_length_m: d.length_m,
            d_dir_std_deg: d.dir_std_deg,
            d_time_min: d.time_min,
        }
    }
}

impl HistoricalCfg {
    /// Factor of scenario `A`, `B` or `C` (None for D, which has no single factor, and for
    /// anything else).
    pub fn factor(&self, scenario: &str) -> Option<f64> {
        match scenario {
            "A" | "a" => Some(self.factor_a),
            "B" | "b" => Some(self.factor_b),
            "C" | "c" => Some(self.factor_c),
            _ => None,
        }
    }

    /// Parameters of scenario D.
    pub fn varying_error(&self) -> crate::field::gaussian::VaryingErrorParams {
        crate::field::gaussian::VaryingErrorParams {
            log_std: self.d_log_std,
            length_m: self.d_length_m,
            dir_std_deg: self.d_dir_std_deg,
            time_min: self.d_time_min,
        }
    }
}

impl Scenario {
    /// The built-in paper scenario (Table I).
    pub fn paper() -> Self {
        Self::default()
    }

    /// Read and validate a scenario file; all problems are reported in one error.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::budget::read_text_limited(path, crate::limits::MAX_SCENARIO_BYTES)?;
        let mut s = parse_scenario(&text).map_err(|problems| Error::Invalid {
            path: path.display().to_string(),
            problems: problems.iter().map(|p| p.to_string()).collect(),
        })?;
        // Raster paths are relative to the scenario file.
        let base = path.parent().unwrap_or(Path::new("."));
        for p in [
            &mut s.fields.raster.ros_path,
            &mut s.fields.raster.wind_speed_path,
            &mut s.fields.raster.wind_toward_deg_path,
        ]
        .into_iter()
        .flatten()
        {
            if Path::new(p.as_str()).is_relative() {
                *p = base.join(&*p).display().to_string();
            }
        }
        Ok(s)
    }

    /// The scenario as a commented TOML document a user can edit.
    pub fn to_commented_toml(&self) -> String {
        docs::commented_toml(self)
    }

    /// Range checks on a typed scenario: `(key path, message)` for every problem.
    pub fn check(&self) -> Vec<(String, String)> {
        validate::check_ranges(self)
    }

    /// Fire-step parameters of this scenario.
    pub fn step_params(&self) -> crate::fire::StepParams {
        crate::fire::StepParams {
            dt_s: self.time.dt_s,
            lb_max: self.fire.lb_max,
            rediscretise: crate::geometry::RediscretiseParams {
                omega_m: self.fire.omega_m,
                merge_fraction: self.fire.merge_fraction,
            },
            domain_m: self.domain.size_m,
        }
    }

    /// Ignition ring: a regular polygon, counter-clockwise.
    pub fn ignition_ring(&self) -> Vec<crate::math::Point> {
        crate::geometry::regular_polygon(
            crate::math::pt(self.ignition.x_m, self.ignition.y_m),
            self.ignition.radius_m,
            self.ignition.vertices,
        )
    }

    /// The historical inputs of scenario `h` built from the true ones `truth` of run `seed`:
    /// A, B, C the truth × their factor; D the truth with [`crate::field::gaussian`]'s spatially
    /// varying error drawn from `seed` over the domain and t ∈ [0, `duration_min`] (its own
    /// random stream: nothing else a run draws changes). The one place a historical scenario
    /// becomes fields (the monitor's loop, `forecast --fields`).
    pub fn historical_inputs(
        &self,
        truth: &crate::field::FireInputs,
        h: crate::mission::Historical,
        seed: u64,
        duration_min: f64,
    ) -> crate::field::FireInputs {
        match self.historical.factor(h.letter()) {
            Some(f) => truth.scaled(f),
            None => crate::field::gaussian::spatially_varying_historical(
                truth,
                seed,
                self.domain.size_m,
                duration_min,
                &self.historical.varying_error(),
            ),
        }
    }

    /// Build the true fields of this scenario for `seed`. Their size is checked against the
    /// memory budget first; raster cells must be finite and within the physical ranges.
    // Long by design: one arm per field source (paper, uniform, rasters), each building R, U and θ.
    pub fn true_inputs(&self, seed: u64) -> Result<crate::field::FireInputs> {
        use crate::field::{FireInputs, Raster, Uniform};
        use std::sync::Arc;
        let u = &self.fields.uniform;
        Ok(match self.fields.kind {
            FieldKind::Paper => {
                let p = &self.fields.paper;
                let n = crate::limits::lattice_nodes_per_axis(self.domain.size_m, p.wind_lattice_m);
                let periods = crate::limits::wind_periods(self.time.duration_min, p.wind_redraw_min);
                crate::budget::check(
                    "fields.paper.wind_lattice_m",
                    &format!("the paper's wind fields ({n}² lattice nodes × {} periods)", periods + 1.0),
                    n * n * (periods + 1.0) * 8.0 + (p.cuts_max as f64 + 1.0).powi(2) * 8.0,
                )?;
                crate::field::paper::generate(seed, self.domain.size_m, self.time.duration_min, p).inputs
            }
            FieldKind::Uniform => {
                FireInputs::uniform(u.ros_m_per_min, u.wind_speed_m_per_s, u.wind_toward_deg.to_radians())
            }
            FieldKind::Raster => {
                let r = &self.fields.raster;
                // (key, physical range of the cells: None for directions)
                let load = |key: &str,
                            p: &Option<String>,
                            fallback: f64,
                            max: Option<f64>|
                 -> Result<Arc<dyn crate::field::Field>> {
                    Ok(match p {
                        Some(path) => {
                            let mut raster = Raster::read_esri_ascii(Path::new(path))?;
                            let bad = raster.values.iter().enumerate().find(|(_, &v)| {
                                v != raster.nodata
                                    && match max {
                                        Some(m) => !(0.0..=m).contains(&v),
                                        None => !(v.abs() <= crate::limits::MAX_ANGLE_DEG),
                                    }
                            });
                            if let Some((i, &v)) = bad {
                                let range = match max {
                                    Some(m) => format!("in [0, {}]", crate::limits::fmt(m)),
                                    None => format!("within ±{}°", crate::limits::fmt(crate::limits::MAX_ANGLE_DEG)),
                                };
                                return Err(Error::Invalid {
                                    path: path.clone(),
                                    problems: vec![format!(
                                        "{key}: cell (row {}, column {}) is {v}; cells must be {range} or NODATA",
                                        i / raster.ncols + 1,
                                        i % raster.ncols + 1
                                    )],
                                });
                            }
                            if max.is_none() {
                                raster.values.iter_mut().for_each(|v| {
                                    if *v != raster.nodata {
                                        *v = v.to_radians()
                                    }
                                });
                                raster.outside_value = fallback;
                            }
                            Arc::new(raster)
                        }
                        None => Arc::new(Uniform(fallback)),
                    })
                };
                FireInputs {
                    ros_m_per_min: load(
                        "fields.raster.ros_path",
                        &r.ros_path,
                        u.ros_m_per_min,
                        Some(crate::limits::MAX_ROS_M_PER_MIN),
                    )?,
                    wind_speed_m_per_s: load(
                        "fields.raster.wind_speed_path",
                        &r.wind_speed_path,
                        u.wind_speed_m_per_s,
                        Some(crate::limits::MAX_WIND_M_PER_S),
                    )?,
                    wind_toward_rad: load(
                        "fields.raster.wind_toward_deg_path",
                        &r.wind_toward_deg_path,
                        u.wind_toward_deg.to_radians(),
                        None,
                    )?,
                }
            }
        })
    }
}
