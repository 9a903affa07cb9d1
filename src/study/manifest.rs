//! `DIR/study.json`: the configuration of the study a directory holds.
//!
//! Written when a study starts in an empty directory; every later start (a resume, another
//! shard, a merge) compares its own configuration with it and refuses to mix results of a
//! different one, listing each key that differs. Thread count, shard and output paths are not
//! part of it: they do not change results. The scenario is stored whole, and raster inputs by
//! a content fingerprint (FNV-1a 64), so an edited raster file is noticed too.
//!
//! The same flags do not make the same results if the program changed in between (a new
//! build with a changed fire model, a cluster node with another binary). So the manifest also
//! holds a [`ModelCheck`]: the exact bits of a short run of the study's first cell, recomputed
//! by every process that starts on the directory. A different answer is refused, naming the
//! cause, instead of mixing two models' runs in one summary.

use crate::error::{Error, Result};
use crate::mission::Historical;
use crate::output::write_atomic;
use crate::scenario::Scenario;
use crate::study::arm::Arm;
use crate::study::plan::{Seeding, StudyPlan};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;

/// File name of the manifest inside a study directory.
pub const MANIFEST_FILE: &str = "study.json";
/// Version of the directory layout and record format.
pub const FORMAT: u32 = 1;

/// Everything that determines a study's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub format: u32,
    pub firefront_version: String,
    pub planners: Vec<String>,
    pub historical: Vec<String>,
    pub uavs: Vec<usize>,
    pub runs: usize,
    pub seed: u64,
    pub seeding: Seeding,
    pub minutes: f64,
    pub total_runs: usize,
    /// FNV-1a 64 (hex) of each raster input file the scenario names.
    pub input_fingerprints: Vec<(String, String)>,
    pub model_check: ModelCheck,
    pub scenario: Scenario,
    /// The landscape the runs burn on (`study --landscape`); absent for the paper's fields (and
    /// in every manifest written before landscapes could be studied).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landscape: Option<LandscapeManifest>,
}

/// What a landscape study's runs burn on, besides the scenario (stored whole, in the
/// landscape's frame): the landscape by content and the weather and moistures of the loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LandscapeManifest {
    /// The landscape: `demo`, or its file or directory (absolute).
    pub source: String,
    /// FNV-1a 64 (hex) of the file's bytes (a directory: of its files' names and bytes, in
    /// name order); `built-in` for the demo.
    pub fingerprint: String,
    /// The true wind at the weather's height, m/s, and where it blows FROM, degrees.
    pub wind_m_per_s: f64,
    pub wind_is_midflame: bool,
    pub wind_from_deg: f64,
    pub waf: Option<f64>,
    /// The true moistures, %: 1 h, 10 h, 100 h, herbaceous, woody.
    pub fuel_moisture_pct: [f64; 5],
    /// The fuel models with moistures of their own (`--fms`), by code; absent for one set
    /// (and in every manifest written before the loop took them).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub fuel_moisture_pct_by_model: std::collections::BTreeMap<u16, [f64; 5]>,
    pub moisture_log_std: f64,
    /// The moisture forecast's (dead, live) factors on the true moistures.
    pub moisture_forecast_factor: (f64, f64),
    /// Fuel models whose moisture forecast has factors of its own; absent for none (and in
    /// every manifest written before they existed).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub moisture_forecast_factor_by_model: std::collections::BTreeMap<u16, (f64, f64)>,
    /// Moistures learned per fuel model: the members' prior correlation between models;
    /// absent: one factor pair for all (and in every manifest written before).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moisture_model_correlation: Option<f64>,
    pub true_wind_log_std: f64,
    pub true_wind_dir_std_deg: f64,
    /// σ of ln(true moisture at a place / the given one) (`--true-moisture-log-std`); absent
    /// for none (and in every manifest written before it existed).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub true_moisture_log_std: f64,
    /// σ of the members' local factors (`--local-log-std`); absent for none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub local_ros_log_std: f64,
    /// What those factors scale (`--local-factor`); absent for the rate (and in every manifest
    /// written before the choice).
    #[serde(default, skip_serializing_if = "is_rate")]
    pub local_factor: crate::mission::landscape::LocalFactorOn,
    /// The true wind's base over time from `--weather` (start min, m/s, FROM degrees); empty
    /// for a steady wind.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wind_stream: Vec<(f64, f64, f64)>,
    /// The gridded winds of the truth (`--wind-grids`): the list's path and an FNV-1a 64 (hex)
    /// of the grids as read (start times, headers and values); absent without them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind_grids: Option<(String, String)>,
    /// The truth's own fuel map (`--true-landscape`): its path and an FNV-1a 64 (hex) of its
    /// fuel codes as the truth burns them; absent where the map is right.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub true_landscape: Option<(String, String)>,
    /// The members' fuel swaps (`--fuel-swap`); absent for none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub fuel_swap_probability: f64,
    /// The members kept the fuel choices they drew (`--keep-fuel-choices`); absent where they
    /// learned them.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub fuel_choices_kept: bool,
    /// Crown fire where the landscape has a canopy: `scott-reinhardt`, `finney` or `cruz`; absent for
    /// surface fire only (`--no-crown-fire`, and every manifest written before the loop had
    /// crown fire, whose runs had none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crown_method: Option<String>,
    /// Foliar moisture of the canopy, %, with crown fire.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub foliar_moisture_pct: Option<f64>,
    /// The cells barriers made non-burnable (`--barriers`, a FARSITE barrier file); absent
    /// without barriers (and in every manifest written before the loop took them).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub barrier_cells: Vec<usize>,
    /// The custom fuel models the cells burn by (an inputs file's), whole; absent without them
    /// (and in every manifest written before the loop took them).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub custom_fuel_models: Vec<crate::behave::fuel_models::FuelModel>,
    /// FARSITE's burn periods, [start, end) min since ignition; absent: always burning.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub burn_periods_min: Option<Vec<(f64, f64)>>,
    /// The ignition polygon (an ignition file's), [x, y] in the loop's frame; absent for the
    /// scenario's circle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ignition_ring_m: Option<Vec<(f64, f64)>>,
    /// The other fires of an ignition file of several, [x, y] in the loop's frame; absent for
    /// one fire.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub more_fires_m: Vec<Vec<(f64, f64)>>,
    /// Dead moistures conditioned through the stream's station: the slot length, the latitude
    /// and an FNV-1a 64 (hex) of the station's records; absent: held as given (and in every
    /// manifest written before the loop conditioned).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dead_moisture: Option<String>,
}

impl LandscapeManifest {
    /// The manifest entry of a landscape loop's setup (reads the landscape's file(s) for the
    /// fingerprint).
    pub fn of(setup: &crate::mission::landscape::LandscapeSetup) -> Result<Self> {
        let source = setup.source_path.clone();
        let fingerprint = if source == "demo" && !Path::new(&source).exists() {
            "built-in".to_string()
        } else {
            format!("{:016x}", fingerprint_path(Path::new(&source))?)
        };
        let m = &setup.moisture;
        Ok(Self {
            source,
            fingerprint,
            wind_m_per_s: setup.wind_m_per_s,
            wind_is_midflame: setup.options.wind_is_midflame,
            wind_from_deg: setup.wind_from_deg,
            waf: setup.options.waf,
            fuel_moisture_pct: [m.m1h_pct, m.m10h_pct, m.m100h_pct, m.herb_pct, m.woody_pct],
            fuel_moisture_pct_by_model: setup
                .moisture_by_model
                .iter()
                .map(|(&k, m)| (k, [m.m1h_pct, m.m10h_pct, m.m100h_pct, m.herb_pct, m.woody_pct]))
                .collect(),
            moisture_log_std: setup.moisture_log_std,
            moisture_forecast_factor: setup.moisture_forecast_factor,
            moisture_forecast_factor_by_model: setup.moisture_forecast_factor_by_model.clone(),
            moisture_model_correlation: setup.moisture_model_correlation,
            true_wind_log_std: setup.variability.log_std,
            true_wind_dir_std_deg: setup.variability.dir_std_deg,
            true_moisture_log_std: setup.true_moisture_by_place.log_std,
            local_ros_log_std: setup.local_ros_log_std,
            local_factor: setup.local_factor_on,
            wind_stream: setup.wind_stream.clone(),
            wind_grids: setup.wind_grids.as_ref().map(|(p, g)| (p.clone(), format!("{:016x}", grids_fingerprint(g)))),
            true_landscape: setup.true_fuel_map.as_ref().map(|t| {
                let codes: Vec<u8> = t.land.fuel_model.iter().flat_map(|c| c.to_le_bytes()).collect();
                (t.source_path.clone(), format!("{:016x}", fnv1a64(&codes)))
            }),
            fuel_swap_probability: setup.fuel_swap_probability,
            fuel_choices_kept: setup.fuel_choices_kept,
            crown_method: setup.options.crown_fire.then(|| setup.options.crown_method.name().to_string()),
            foliar_moisture_pct: setup.options.crown_fire.then_some(setup.options.foliar_moisture_pct),
            barrier_cells: setup.barrier_cells.clone(),
            custom_fuel_models: setup.custom_fuels.clone(),
            burn_periods_min: setup.burn_periods.as_ref().map(|b| b.windows().to_vec()),
            ignition_ring_m: setup.ignition_ring.as_ref().map(|r| r.iter().map(|p| (p.x, p.y)).collect()),
            more_fires_m: setup.more_fires.iter().map(|r| r.iter().map(|p| (p.x, p.y)).collect()).collect(),
            dead_moisture: setup.conditioning.as_ref().map(|c| {
                let station = c.to_json()["station"].to_string();
                format!(
                    "conditioned every {} min at latitude {}°, station records {:016x}",
                    c.every_min,
                    c.latitude_deg,
                    fnv1a64(station.as_bytes())
                )
            }),
        })
    }
}

/// FNV-1a 64 of gridded winds as read: each period's start and its two grids' headers and values.
fn grids_fingerprint(g: &crate::weather::gridded::GriddedWind) -> u64 {
    let mut bytes = Vec::new();
    for p in &g.periods {
        bytes.extend_from_slice(&p.start_min.to_le_bytes());
        for r in [&p.speed_m_per_s, &p.from_deg] {
            for v in [r.ncols as f64, r.nrows as f64, r.xll_m, r.yll_m, r.cellsize_m, r.nodata] {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
            for v in &r.values {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    fnv1a64(&bytes)
}

/// FNV-1a 64 of a file's bytes, or of a directory's files (names and bytes, in name order; one
/// level: a LANDFIRE layer directory).
fn fingerprint_path(p: &Path) -> Result<u64> {
    if p.is_dir() {
        let mut names: Vec<std::path::PathBuf> = std::fs::read_dir(p)
            .map_err(|source| Error::Read { path: p.into(), source })?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|f| f.is_file())
            .collect();
        names.sort();
        let mut all = Vec::new();
        for f in names {
            all.extend_from_slice(
                f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default().as_bytes(),
            );
            all.push(0);
            all.extend_from_slice(
                &fnv1a64(&std::fs::read(&f).map_err(|source| Error::Read { path: f.clone(), source })?).to_le_bytes(),
            );
        }
        Ok(fnv1a64(&all))
    } else {
        Ok(fnv1a64(&std::fs::read(p).map_err(|source| Error::Read { path: p.into(), source })?))
    }
}

/// A short run of the grid's first cell (run 0's seed, at most `MODEL_CHECK_MINUTES` simulated
/// minutes) and the exact bits of its E_sws, E_swh, E_mwu: same program, same bits. A study
/// with an assimilating-ensemble arm also checks that arm's first cell, by its E_swe: run 0 is
/// often a `paper` arm, whose numbers do not see a change in the ensemble.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelCheck {
    pub minutes: f64,
    /// `f64::to_bits` of E_sws_m, E_swh_m, E_mwu_m, in hex (exact, unlike decimal JSON floats).
    pub e_bits: Vec<String>,
    /// The bits of E_swe_m of the first ensemble arm's first run, as long (none: no ensemble
    /// arm, or a manifest written before 2026-12-24's seventh session).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swe_bits: Option<String>,
}

fn bits(v: f64) -> String {
    format!("{:016x}", v.to_bits())
}

/// Length of the model check run, simulated minutes.
pub const MODEL_CHECK_MINUTES: f64 = 10.0;

impl ModelCheck {
    /// From the three E_d values of the check run.
    pub fn from_values(minutes: f64, e_m: [f64; 3]) -> Self {
        Self { minutes, e_bits: e_m.iter().map(|v| bits(*v)).collect(), swe_bits: None }
    }

    /// With the E_swe of the first ensemble arm's check run.
    pub fn with_swe(mut self, e_swe_m: Option<f64>) -> Self {
        self.swe_bits = e_swe_m.map(bits);
        self
    }

    /// The three values, and E_swe where checked, readable.
    pub fn values(&self) -> Vec<f64> {
        let read = |b: &String| u64::from_str_radix(b, 16).map_or(f64::NAN, f64::from_bits);
        self.e_bits.iter().chain(&self.swe_bits).map(read).collect()
    }
}

impl Manifest {
    pub fn new(
        plan: &StudyPlan,
        scenario: &Scenario,
        landscape: Option<LandscapeManifest>,
        model_check: ModelCheck,
    ) -> Result<Self> {
        let r = &scenario.fields.raster;
        let mut input_fingerprints = Vec::new();
        for p in [&r.ros_path, &r.wind_speed_path, &r.wind_toward_deg_path].into_iter().flatten() {
            let bytes = std::fs::read(p).map_err(|source| Error::Read { path: p.into(), source })?;
            input_fingerprints.push((p.clone(), format!("{:016x}", fnv1a64(&bytes))));
        }
        Ok(Self {
            format: FORMAT,
            firefront_version: env!("CARGO_PKG_VERSION").to_string(),
            planners: plan.planners.iter().map(|p| p.name().to_string()).collect(),
            historical: plan.historical.iter().map(|h| h.letter().to_string()).collect(),
            uavs: plan.uavs.clone(),
            runs: plan.runs,
            seed: plan.seed,
            seeding: plan.seeding,
            minutes: plan.minutes,
            total_runs: plan.total_runs(),
            input_fingerprints,
            model_check,
            scenario: scenario.clone(),
            landscape,
        })
    }

    /// The grid this manifest describes.
    pub fn plan(&self) -> std::result::Result<StudyPlan, String> {
        let planners = self
            .planners
            .iter()
            .map(|p| Arm::parse(p).ok_or_else(|| format!("unknown planner (arm) '{p}'")))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let historical = self
            .historical
            .iter()
            .map(|h| Historical::parse(h).ok_or_else(|| format!("unknown historical scenario '{h}'")))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        if planners.is_empty() || historical.is_empty() || self.uavs.is_empty() || self.runs == 0 {
            return Err("empty grid".into());
        }
        let max = crate::limits::MAX_STUDY_RUNS;
        let cells = planners.len().checked_mul(historical.len()).and_then(|c| c.checked_mul(self.uavs.len()));
        if cells.and_then(|c| c.checked_mul(self.runs)).is_none_or(|t| t > max) {
            return Err(format!("more than {max} runs: not a study this firefront runs"));
        }
        if let Some(&u) = self.uavs.iter().find(|&&u| u == 0 || u > crate::limits::MAX_UAVS) {
            return Err(format!("UAV count {u} outside 1..={}", crate::limits::MAX_UAVS));
        }
        let plan = StudyPlan {
            planners,
            historical,
            uavs: self.uavs.clone(),
            runs: self.runs,
            seed: self.seed,
            seeding: self.seeding,
            minutes: self.minutes,
        };
        if plan.total_runs() != self.total_runs {
            return Err(format!("total_runs {} does not match the grid ({})", self.total_runs, plan.total_runs()));
        }
        Ok(plan)
    }

    /// Canonical JSON text.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("manifest serialises");
        s.push('\n');
        s
    }

    /// Read `DIR/study.json` if there is one.
    pub fn load(dir: &Path) -> Result<Option<Self>> {
        let path = dir.join(MANIFEST_FILE);
        if !path.exists() {
            return Ok(None);
        }
        let text = crate::budget::read_text_limited(&path, 64 << 20)?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| Error::Invalid {
            path: path.display().to_string(),
            problems: vec![format!("not a firefront study manifest (format {FORMAT}): {e}")],
        })?;
        Ok(Some(m))
    }

    /// Keys whose values differ between `self` (stored) and `now`, as `key: stored X, now Y`.
    /// Input files are compared by content: how their paths are spelled (`rs.toml` or
    /// `./rs.toml`, another working directory) does not matter.
    pub fn differences(&self, now: &Manifest) -> Vec<String> {
        // Compare both through the same text → Value path, so float formatting cannot differ.
        let a: Value = content_only(serde_json::from_str(&self.to_json()).expect("json"));
        let b: Value = content_only(serde_json::from_str(&now.to_json()).expect("json"));
        let mut out = Vec::new();
        diff_values("", &a, &b, &mut out);
        out
    }

    /// Create `DIR/study.json` if absent, else check that it matches. The file is created
    /// exclusively and whole (written beside, then hard-linked into place, which fails if it
    /// exists), so of two studies started at once on one empty directory exactly one creates
    /// it and the other is compared with it. Returns whether this call created it. `flag`
    /// names the flag that chose DIR in the message.
    pub fn create_or_check(&self, dir: &Path, flag: &str) -> Result<bool> {
        let path = dir.join(MANIFEST_FILE);
        if !path.exists() {
            let tmp = dir.join(format!(".{MANIFEST_FILE}.new{}", std::process::id()));
            write_atomic(&tmp, self.to_json().as_bytes())?;
            let linked = std::fs::hard_link(&tmp, &path);
            let _ = std::fs::remove_file(&tmp);
            match linked {
                Ok(()) => return Ok(true),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                // a file system without hard links: create it exclusively and write it in place
                Err(_) => match create_new(&path, self.to_json().as_bytes()) {
                    Ok(()) => return Ok(true),
                    Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                    Err(source) => return Err(Error::Write { path, source }),
                },
            }
        }
        self.check_stored(dir, flag).map(|()| false)
    }

    /// Write `DIR/study.json` if absent, else check that it matches (see [`Self::create_or_check`]).
    pub fn write_or_check(&self, dir: &Path, flag: &str) -> Result<()> {
        self.create_or_check(dir, flag).map(|_| ())
    }

    fn check_stored(&self, dir: &Path, flag: &str) -> Result<()> {
        match Self::load(dir)? {
            None => {
                Err(Error::Runtime(format!("{} vanished while this study started", dir.join(MANIFEST_FILE).display())))
            }
            Some(stored) => {
                // a manifest from before the ensemble arm was checked: check what it has
                let unchecked_swe = stored.model_check.swe_bits.is_none() && self.model_check.swe_bits.is_some();
                let now = if unchecked_swe {
                    let mut m = self.clone();
                    m.model_check.swe_bits = None;
                    std::borrow::Cow::Owned(m)
                } else {
                    std::borrow::Cow::Borrowed(self)
                };
                let diffs = stored.differences(&now);
                if diffs.is_empty() {
                    if unchecked_swe {
                        eprintln!(
                            "study: notice: {} was written before studies checked their ensemble arm; its \
                             recorded SWE runs may come from another version of the filter than the runs \
                             added now",
                            dir.join(MANIFEST_FILE).display()
                        );
                    }
                    Ok(())
                } else if diffs.iter().all(|d| d.starts_with("model_check")) {
                    let f = |v: Vec<f64>| v.iter().map(|x| format!("{x}")).collect::<Vec<_>>().join(", ");
                    Err(Error::usage(
                        flag,
                        format!(
                            "{} holds runs computed by a firefront whose results differ from this one's: the \
                             model check run (first cell, {} min) gave E_sws, E_swh, E_mwu{} = {} m then and {} m now. \
                             Resuming would mix two models in one study; use the build that started it, or a new \
                             directory.",
                            dir.display(),
                            self.model_check.minutes,
                            if now.model_check.swe_bits.is_some() {
                                " (and E_swe of the first ensemble arm)"
                            } else {
                                ""
                            },
                            f(stored.model_check.values()),
                            f(now.model_check.values())
                        ),
                    ))
                } else {
                    Err(Error::usage(
                        flag,
                        format!(
                            "{} holds a study with a different configuration, refusing to mix results:\n  {}\n\
                             Run with the stored configuration to resume it, or choose a new directory.",
                            dir.display(),
                            diffs.join("\n  ")
                        ),
                    ))
                }
            }
        }
    }
}

/// A manifest as JSON without what names input files rather than says what they hold: the
/// raster paths of the scenario and the paths beside the input fingerprints (their order is
/// fixed: R, U, θ).
fn content_only(mut v: Value) -> Value {
    if let Some(r) = v.pointer_mut("/scenario/fields/raster").and_then(Value::as_object_mut) {
        for k in ["ros_path", "wind_speed_path", "wind_toward_deg_path"] {
            if let Some(p) = r.get_mut(k) {
                if !p.is_null() {
                    *p = Value::String("(a file, compared by content)".into());
                }
            }
        }
    }
    if let Some(list) = v.get_mut("input_fingerprints").and_then(Value::as_array_mut) {
        for pair in list.iter_mut() {
            if let Some(name) = pair.get_mut(0) {
                *name = Value::String("(path)".into());
            }
        }
    }
    v
}

/// Create `path` (failing if it exists) and write `bytes` into it.
fn create_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let mut f = std::fs::OpenOptions::new().write(true).create_new(true).open(path)?;
    f.write_all(bytes)?;
    f.sync_all()
}

fn diff_values(path: &str, a: &Value, b: &Value, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let p = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
                match (x.get(k), y.get(k)) {
                    (Some(u), Some(v)) => diff_values(&p, u, v, out),
                    (u, v) => out.push(format!("{p}: stored {}, now {}", show(u), show(v))),
                }
            }
        }
        _ if a != b => out.push(format!("{}: stored {a}, now {b}", if path.is_empty() { "(root)" } else { path })),
        _ => {}
    }
}

fn show(v: Option<&Value>) -> String {
    v.map_or("(absent)".into(), |v| v.to_string())
}

/// FNV-1a, 64 bit: a stable content fingerprint (not a cryptographic hash).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// For serde: leave a zero σ out of the manifest (what manifests before it had).
fn is_rate(v: &crate::mission::landscape::LocalFactorOn) -> bool {
    *v == crate::mission::landscape::LocalFactorOn::Rate
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::PlannerKind;

    fn plan() -> StudyPlan {
        StudyPlan {
            planners: vec![Arm::sws(PlannerKind::Paper)],
            historical: vec![Historical::A],
            uavs: vec![1, 2],
            runs: 3,
            seed: 5,
            seeding: Seeding::Paired,
            minutes: 20.0,
        }
    }

    #[test]
    fn round_trip_and_differences() {
        let s = Scenario::paper();
        let mc = ModelCheck::from_values(10.0, [1.5, 2.25, 1.0 / 3.0]);
        assert_eq!(mc.values(), vec![1.5, 2.25, 1.0 / 3.0]);
        let m = Manifest::new(&plan(), &s, None, mc.clone()).unwrap();
        assert!(!m.to_json().contains("landscape"), "a paper study's manifest is as before");
        let back: Manifest = serde_json::from_str(&m.to_json()).unwrap();
        assert!(back.differences(&m).is_empty());
        assert_eq!(back.plan().unwrap(), plan());
        let mut p2 = plan();
        p2.runs = 4;
        let mut s2 = s.clone();
        s2.fire.omega_m = 40.0;
        let d = m.differences(&Manifest::new(&p2, &s2, None, mc.clone()).unwrap());
        assert!(d.iter().any(|l| l.starts_with("runs: stored 3, now 4")), "{d:?}");
        assert!(d.iter().any(|l| l.starts_with("scenario.fire.omega_m")), "{d:?}");
        assert!(d.iter().any(|l| l.starts_with("total_runs")), "{d:?}");
        // a landscape study differs from the paper's, and by its weather from another one
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("x.lcp");
        std::fs::write(&f, b"not really a landscape").unwrap();
        let lm = LandscapeManifest {
            source: f.display().to_string(),
            fingerprint: format!("{:016x}", fingerprint_path(&f).unwrap()),
            wind_m_per_s: 6.0,
            wind_is_midflame: false,
            wind_from_deg: 270.0,
            waf: None,
            fuel_moisture_pct: [6.0, 7.0, 8.0, 60.0, 90.0],
            fuel_moisture_pct_by_model: Default::default(),
            moisture_log_std: 0.15,
            moisture_forecast_factor: (1.0, 1.4),
            moisture_forecast_factor_by_model: Default::default(),
            moisture_model_correlation: None,
            true_wind_log_std: 0.2,
            true_wind_dir_std_deg: 20.0,
            true_moisture_log_std: 0.0,
            local_ros_log_std: 0.0,
            local_factor: Default::default(),
            wind_stream: Vec::new(),
            wind_grids: None,
            true_landscape: None,
            fuel_swap_probability: 0.0,
            fuel_choices_kept: false,
            crown_method: Some("scott-reinhardt".into()),
            foliar_moisture_pct: Some(100.0),
            barrier_cells: Vec::new(),
            custom_fuel_models: Vec::new(),
            burn_periods_min: None,
            ignition_ring_m: None,
            more_fires_m: Vec::new(),
            dead_moisture: None,
        };
        // a manifest from before crown fire (no such keys) reads as surface fire only, and differs
        let old: LandscapeManifest = {
            let mut v = serde_json::to_value(&lm).unwrap();
            v.as_object_mut().unwrap().retain(|k, _| k != "crown_method" && k != "foliar_moisture_pct");
            serde_json::from_value(v).unwrap()
        };
        assert_eq!((old.crown_method.as_deref(), old.foliar_moisture_pct), (None, None));
        let ml = Manifest::new(&plan(), &s, Some(lm.clone()), mc.clone()).unwrap();
        let back: Manifest = serde_json::from_str(&ml.to_json()).unwrap();
        assert!(back.differences(&ml).is_empty());
        assert!(m.differences(&ml).iter().any(|l| l.starts_with("landscape")), "{:?}", m.differences(&ml));
        let windier = LandscapeManifest { wind_m_per_s: 8.0, ..lm.clone() };
        let d = ml.differences(&Manifest::new(&plan(), &s, Some(windier), mc.clone()).unwrap());
        assert!(d.iter().any(|l| l.starts_with("landscape.wind_m_per_s")), "{d:?}");
        // moistures per fuel model: a manifest without them (one set) differs from one with
        let fms = LandscapeManifest {
            fuel_moisture_pct_by_model: [(102u16, [9.0, 10.0, 11.0, 90.0, 100.0])].into_iter().collect(),
            ..lm.clone()
        };
        let mf = Manifest::new(&plan(), &s, Some(fms), mc.clone()).unwrap();
        let back: Manifest = serde_json::from_str(&mf.to_json()).unwrap();
        assert!(back.differences(&mf).is_empty());
        let d = ml.differences(&mf);
        assert!(d.iter().any(|l| l.starts_with("landscape.fuel_moisture_pct_by_model")), "{d:?}");
        // barriers: a manifest with them differs from one without, and reads back the same
        let barred = LandscapeManifest { barrier_cells: vec![3, 4, 5], ..lm.clone() };
        let mb = Manifest::new(&plan(), &s, Some(barred), mc.clone()).unwrap();
        let back: Manifest = serde_json::from_str(&mb.to_json()).unwrap();
        assert!(back.differences(&mb).is_empty());
        let d = ml.differences(&mb);
        assert!(d.iter().any(|l| l.starts_with("landscape.barrier_cells")), "{d:?}");
        // custom fuel models and burn periods likewise
        let mut fm1 = crate::behave::fuel_models::standard_models().remove(0);
        fm1.number = 150;
        for other in [
            LandscapeManifest { custom_fuel_models: vec![fm1], ..lm.clone() },
            LandscapeManifest { burn_periods_min: Some(vec![(0.0, 479.0)]), ..lm.clone() },
            LandscapeManifest { dead_moisture: Some("conditioned every 15 min".into()), ..lm.clone() },
        ] {
            let mo = Manifest::new(&plan(), &s, Some(other), mc.clone()).unwrap();
            let back: Manifest = serde_json::from_str(&mo.to_json()).unwrap();
            assert!(back.differences(&mo).is_empty());
            let d = ml.differences(&mo);
            assert!(
                d.iter().any(|l| l.starts_with("landscape.custom_fuel_models")
                    || l.starts_with("landscape.burn_periods_min")
                    || l.starts_with("landscape.dead_moisture")),
                "{d:?}"
            );
        }
        // the file's content, not only its name
        std::fs::write(&f, b"another landscape").unwrap();
        assert_ne!(format!("{:016x}", fingerprint_path(&f).unwrap()), lm.fingerprint);
    }

    #[test]
    fn fnv_reference() {
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
    }
}
