//! Landscape scenario files: a TOML file that names a landscape, its weather, moistures,
//! ignition, barriers, custom fuel models and run settings instead of the paper's fields.
//! `firefront spread --scenario FILE` runs it (flags given on the command line win);
//! `firefront scenario landscape` prints a commented example; `firefront check FILE` checks it.
//!
//! A file is a landscape scenario when it has a `[landscape]` table. Paths are relative to the
//! file. Unknown keys are errors, as in the paper's scenario files.

use crate::behave::fuel_models::{lookup, FuelModel};
use crate::error::{Error, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// `[landscape]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LandscapeSection {
    /// `.lcp`, `.tif`, a directory of LANDFIRE layers, or `demo`.
    pub file: String,
    /// `scott-reinhardt` (default), `finney` (FARSITE's own) or `cruz`.
    pub crown_method: Option<String>,
    pub foliar_moisture_pct: Option<f64>,
    pub waf: Option<f64>,
}

/// `[weather]`: a constant wind or a stream.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WeatherSection {
    pub wind_20ft_m_per_s: Option<f64>,
    pub wind_midflame_m_per_s: Option<f64>,
    pub wind_from_deg: Option<f64>,
    pub file: Option<String>,
    pub start: Option<String>,
    pub wind_grids: Option<String>,
}

/// `[moisture]`: one set for all models, or an `.fms` file.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MoistureSection {
    /// 1-h, 10-h, 100-h, live herbaceous, live woody, %.
    pub fuel_moisture: Option<[f64; 5]>,
    pub fms: Option<String>,
    /// `"conditioned"` (through the stream's temperatures, the default when it has them) or
    /// `"fixed"`: spread's `--dead-moisture`.
    pub dead_moisture: Option<String>,
}

/// `[ignition]`: a point, or a file of points and polygons.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct IgnitionSection {
    pub x_m: Option<f64>,
    pub y_m: Option<f64>,
    pub file: Option<String>,
    pub radius_m: Option<f64>,
    pub vertices: Option<usize>,
}

/// `[run]`: duration, snapshots and resolution.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RunSection {
    pub minutes: Option<f64>,
    pub snapshot_every_min: Option<f64>,
    pub dt_s: Option<f64>,
    pub omega_m: Option<f64>,
    pub max_spacing_m: Option<f64>,
    pub distance_resolution_m: Option<f64>,
}

/// A landscape scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LandscapeScenario {
    pub landscape: LandscapeSection,
    #[serde(default)]
    pub weather: WeatherSection,
    #[serde(default)]
    pub moisture: MoistureSection,
    #[serde(default)]
    pub ignition: IgnitionSection,
    /// Barrier lines or polygons (GeoJSON, shapefile, CSV rings).
    pub barriers: Option<String>,
    #[serde(default)]
    pub run: RunSection,
    /// Custom fuel models (the fields of BehavePlus's fuel model table, US units), for codes
    /// the landscape uses beyond the standard 53.
    #[serde(default)]
    pub fuel_models: Vec<FuelModel>,
}

/// True when the TOML text has a top-level `[landscape]` table (a cheap test before parsing).
pub fn is_landscape_scenario(text: &str) -> bool {
    text.lines().any(|l| l.trim_start().starts_with("[landscape]"))
}

impl LandscapeScenario {
    /// Parse and check a landscape scenario; relative paths become relative to the file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::budget::read_text_limited(path, crate::limits::MAX_SCENARIO_BYTES)?;
        let invalid = |problems: Vec<String>| Error::Invalid { path: path.display().to_string(), problems };
        let mut s: LandscapeScenario =
            toml::from_str(&text).map_err(|e| invalid(vec![e.to_string().trim().to_string()]))?;
        let problems = s.check();
        if !problems.is_empty() {
            return Err(invalid(problems));
        }
        let base = path.parent().unwrap_or(Path::new("."));
        let rel = |p: &mut String| {
            if Path::new(p.as_str()).is_relative() {
                *p = base.join(&*p).display().to_string();
            }
        };
        if s.landscape.file != "demo" || base.join("demo").exists() {
            rel(&mut s.landscape.file);
        }
        for p in
            [&mut s.weather.file, &mut s.weather.wind_grids, &mut s.moisture.fms, &mut s.ignition.file, &mut s.barriers]
                .into_iter()
                .flatten()
        {
            rel(p);
        }
        Ok(s)
    }

    /// Every problem, `key: message` (ranges the command checks again are left to it; these
    /// are the file's own rules).
    pub fn check(&self) -> Vec<String> {
        let mut p = Vec::new();
        if let Some(m) = &self.landscape.crown_method {
            if crate::behave::crown::CrownMethod::from_name(m).is_none() {
                p.push(format!(
                    "landscape.crown_method: expected \"scott-reinhardt\", \"finney\" or \"cruz\", got \"{m}\""
                ));
            }
        }
        let w = &self.weather;
        if w.file.is_some() && (w.wind_20ft_m_per_s.is_some() || w.wind_midflame_m_per_s.is_some()) {
            p.push("weather.file: give a stream or a constant wind, not both".into());
        }
        if w.wind_20ft_m_per_s.is_some() && w.wind_midflame_m_per_s.is_some() {
            p.push("weather.wind_20ft_m_per_s: give it or weather.wind_midflame_m_per_s, not both".into());
        }
        if self.moisture.fuel_moisture.is_some() && self.moisture.fms.is_some() {
            p.push("moisture.fms: give moisture.fuel_moisture or moisture.fms, not both".into());
        }
        if let Some(d) = self.moisture.dead_moisture.as_deref().filter(|d| !matches!(*d, "conditioned" | "fixed")) {
            p.push(format!("moisture.dead_moisture: `{d}` is not one of \"conditioned\", \"fixed\""));
        }
        let i = &self.ignition;
        if i.file.is_some() && (i.x_m.is_some() || i.y_m.is_some()) {
            p.push("ignition.file: give a file or ignition.x_m/y_m, not both".into());
        }
        if i.x_m.is_some() != i.y_m.is_some() {
            p.push("ignition.x_m: give both ignition.x_m and ignition.y_m".into());
        }
        for (k, m) in self.fuel_models.iter().enumerate() {
            for e in m.check() {
                p.push(format!("fuel_models[{k}].{e}"));
            }
            if lookup(&m.number.to_string()).is_some() || m.number == 0 {
                p.push(format!(
                    "fuel_models[{k}].number: {} is a standard or reserved code; custom models take other numbers",
                    m.number
                ));
            }
        }
        let mut numbers: Vec<u16> = self.fuel_models.iter().map(|m| m.number).collect();
        numbers.sort_unstable();
        if numbers.windows(2).any(|w| w[0] == w[1]) {
            p.push("fuel_models: two models with one number".into());
        }
        p
    }

    /// Paths named by the file, for messages.
    pub fn paths(&self) -> Vec<PathBuf> {
        [&self.weather.file, &self.weather.wind_grids, &self.moisture.fms, &self.ignition.file, &self.barriers]
            .into_iter()
            .flatten()
            .map(PathBuf::from)
            .collect()
    }
}

/// The commented example `firefront scenario landscape` prints (it runs as it is: the demo).
pub const EXAMPLE: &str = r#"# A firefront landscape scenario: `firefront spread --scenario THIS.toml [--out DIR]`.
# Flags given on the command line win over the file. Paths are relative to this file.
# Conventions (the fire community's): wind FROM, degrees clockwise from north; 20-ft wind
# unless named midflame; slope in percent; coordinates in the landscape's own CRS, metres.

[landscape]
file = "demo"                  # FARSITE .lcp, GeoTIFF (LANDFIRE band order), a LANDFIRE directory, or demo
crown_method = "scott-reinhardt" # or "finney" (FARSITE's default calculation), "cruz" (ELMFIRE's)
foliar_moisture_pct = 100
# waf = 0.4                    # one wind adjustment factor for all cells (default: per cell)

[weather]
wind_20ft_m_per_s = 4.5        # or wind_midflame_m_per_s
wind_from_deg = 225
# file = "weather.wxs"         # a stream instead: CSV, FARSITE .wnd, .wxs
# start = "2026-07-14T13:00"   # clock time at t = 0
# wind_grids = "winds.csv"     # WindNinja grids: t_min,speed_file,direction_file

[moisture]
fuel_moisture = [6, 7, 8, 60, 90]   # 1-h, 10-h, 100-h, live herbaceous, live woody, %
# fms = "moistures.fms"        # per fuel model instead
# dead_moisture = "fixed"      # with a stream of temperatures (.wxs), the dead moistures are
                               # conditioned through it by default, as FARSITE does

[ignition]
x_m = -2097300                 # south-west of the demo's lake
y_m = 2041800
# file = "ignition.geojson"    # points or polygons (GeoJSON in WGS84, shapefile, CSV x_m,y_m[,fire])
# radius_m = 2
# vertices = 16

# barriers = "roads.geojson"   # lines or polygons made non-burnable

[run]
minutes = 300
snapshot_every_min = 60
# dt_s = 60                    # longest step, s
# omega_m = 30                 # eq. (4) threshold (default: the cell size)
# max_spacing_m = 60           # vertex spacing cap (default: two cells)
# distance_resolution_m = 30   # farthest a vertex moves in one step (default: the cell size)

# Custom fuel models, for fuel codes beyond the standard 53 (US units, as BehavePlus):
# [[fuel_models]]
# number = 150
# code = "MYGR"
# load_1h_lb_per_ft2 = 0.05
# load_10h_lb_per_ft2 = 0.0
# load_100h_lb_per_ft2 = 0.0
# load_herb_lb_per_ft2 = 0.1
# load_woody_lb_per_ft2 = 0.0
# sav_1h_per_ft = 2000
# sav_herb_per_ft = 1800
# sav_woody_per_ft = 1500
# depth_ft = 1.0
# mx_dead_pct = 15
# heat_dead_btu_per_lb = 8000
# heat_live_btu_per_lb = 8000
# dynamic = true
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_example_parses_and_checks() {
        assert!(is_landscape_scenario(EXAMPLE));
        let s: LandscapeScenario = toml::from_str(EXAMPLE).unwrap();
        assert!(s.check().is_empty(), "{:?}", s.check());
        assert_eq!(s.landscape.file, "demo");
        assert_eq!(s.moisture.fuel_moisture, Some([6.0, 7.0, 8.0, 60.0, 90.0]));
        // the commented custom model parses once uncommented, and checks
        let model: String = EXAMPLE
            .lines()
            .skip_while(|l| !l.starts_with("# [[fuel_models]]"))
            .map(|l| format!("{}\n", l.trim_start_matches("# ")))
            .collect();
        let c: LandscapeScenario = toml::from_str(&format!("[landscape]\nfile = \"demo\"\n{model}")).unwrap();
        assert_eq!(c.fuel_models.len(), 1);
        assert!(c.check().is_empty(), "{:?}", c.check());
    }

    #[test]
    fn problems_name_the_key() {
        let bad = "[landscape]\nfile = \"demo\"\ncrown_method = \"x\"\n[ignition]\nx_m = 1\n";
        let s: LandscapeScenario = toml::from_str(bad).unwrap();
        let p = s.check();
        assert!(p.iter().any(|m| m.starts_with("landscape.crown_method")), "{p:?}");
        assert!(p.iter().any(|m| m.starts_with("ignition.x_m")), "{p:?}");
        let unknown = "[landscape]\nfile = \"demo\"\nfule = 3\n";
        let e = toml::from_str::<LandscapeScenario>(unknown).unwrap_err().to_string();
        assert!(e.contains("fule"), "{e}");
    }
}
