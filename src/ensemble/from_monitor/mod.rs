//! A `firefront monitor` run read back as the start of a forecast (`forecast --from-monitor DIR`).
//!
//! The input is `DIR/state.json`, the monitor's final state: `t_min`, `seed`, `historical`,
//! `uavs`, `scenario_toml`, `sws_ring`, `true_ring`. Every key is required and checked (type,
//! range, finite coordinates near the domain, rings of at least 3 vertices); a problem names the
//! file and the key, never a silent default. Ring coordinates are taken to the millimetre, as
//! perimeters.csv has them. Keys this reader does not know are ignored, so a
//! later monitor may add to the file. `--from-min` earlier than the state's time takes the last
//! snapshot at or before it from `DIR/perimeters.csv` (the state holds only the end; a state
//! `monitor --state-at` kept, `DIR/states/<T>min`, is read as a run of its own: the forecast's
//! CLI points there first, [`kept_state_dir`]). A run
//! without `state.json` (an older firefront) is read from `perimeters.csv` and `summary.json`,
//! with a notice. A `monitor --landscape` run's state has a `landscape` object
//! ([`MonitorLandscape`]); its rings are in the landscape's CRS and come back in the loop's frame
//! (metres from the landscape's south-west corner).
//!
//! This module reads the file's top level and the perimeters; the `landscape` object is read in
//! `landscape_state.rs`, the assimilating ensemble's `ensemble` object in `ensemble_state.rs`.

use crate::error::{Error, Result};
use crate::limits::{fmt, MAX_DURATION_MIN, MAX_UAVS};
use crate::math::{pt, Point};
use crate::mission::Historical;
use crate::scenario::{parse_scenario, Scenario};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// Latest start time read back, min (a week, as every duration).
pub const MAX_T_MIN: f64 = MAX_DURATION_MIN;

/// What `forecast --from-monitor` starts from.
#[derive(Debug, Clone)]
pub struct MonitorStart {
    /// The scenario to run: `--scenario` when given, else the state's `scenario_toml` (the
    /// built-in paper scenario for an older run); its seed is the one resolved below.
    pub scenario: Scenario,
    /// The fused SWS perimeter the members start from (CCW); of several fires, the first.
    pub ring: Vec<Point>,
    /// SWS's other fires (a loop of several; empty for one).
    pub more_rings: Vec<Vec<Point>>,
    /// Its time, min since ignition.
    pub t_min: f64,
    /// The true perimeter at `t_min`; `None` when an older run's perimeters.csv has no `true`
    /// ring there (the caller then simulates the truth).
    pub truth_ring: Option<Vec<Point>>,
    /// The truth's other fires (a loop of several; empty for one).
    pub more_truth_rings: Vec<Vec<Point>>,
    /// The monitoring run's historical scenario (`--fields` wins over it).
    pub historical: Option<Historical>,
    /// A line for stderr (an older run read from its CSV and summary).
    pub notice: Option<String>,
    /// The assimilated ensemble at `t_min`, when the run had one (and the start is its end).
    pub ensemble: Option<AssimilatedStart>,
    /// The landscape of a `monitor --landscape` run.
    pub landscape: Option<MonitorLandscape>,
}

/// A monitoring run's assimilating ensemble at its end: each member's ring and parameters.
#[derive(Debug, Clone)]
pub struct AssimilatedStart {
    pub rings: Vec<Vec<Point>>,
    pub parameters: crate::assimilation::parameters::MemberParameters,
    /// The prior the parameters were drawn from (what they relax toward in a forecast).
    pub prior: crate::assimilation::parameters::ParameterPrior,
    /// On a landscape: each member's (dead, live) moisture factors as the loop left them, one
    /// pair per moisture group (`landscape.moisture_group_codes`; one for all models where that
    /// is empty), member-major (None in a state written before the loop learned them: the
    /// forecast draws them from the seed).
    pub moisture_factors: Option<Vec<(f64, f64)>>,
    /// How many pairs each member has in `moisture_factors`.
    pub moisture_pairs_per_member: usize,
    /// On a landscape with fuel swaps: each member's (mapped, burned) fuel codes as the loop
    /// left them (None: none kept; the forecast draws them from the seed).
    pub fuel_choices: Option<Vec<Vec<(u16, u16)>>>,
    /// Where the loop's members learned those choices: each learned model's code and choices
    /// (slowest first) and each member's latent value per model (None: a loop that kept its
    /// draws, or a state written before the values were kept; a continuation that observes
    /// then draws them within each choice's interval).
    pub fuel_latents: Option<CarriedLatents>,
    /// The shifts the loop's test found, in time order (None: a state written before they were
    /// kept, and members drawn fresh for `forecast --observe`).
    pub shifts: Option<Vec<crate::assimilation::turns::Shift>>,
}

/// The latent fuel-choice values a loop's members ended with (`ensemble.fuel_choice_orders`
/// and `ensemble.members[].fuel_latents`), as `ensemble::fuel_swap::LatentChoices` holds them.
#[derive(Debug, Clone, PartialEq)]
pub struct CarriedLatents {
    pub codes: Vec<u16>,
    pub orders: Vec<Vec<u16>>,
    /// Member × code.
    pub z: Vec<Vec<f64>>,
}

/// The checked contents of `state.json`.
#[derive(Debug, Clone)]
pub struct MonitorState {
    pub t_min: f64,
    pub seed: u64,
    pub historical: Historical,
    pub uavs: usize,
    pub scenario: Scenario,
    pub sws_ring: Vec<Point>,
    pub true_ring: Vec<Point>,
    /// A loop of several fires: SWS's and the truth's fires beyond the first (`sws_ring`,
    /// `true_ring`); empty for one.
    pub more_sws_rings: Vec<Vec<Point>>,
    pub more_true_rings: Vec<Vec<Point>>,
    pub ensemble: Option<AssimilatedStart>,
    /// The landscape of a `monitor --landscape` run (its rings are then in the loop's frame).
    pub landscape: Option<MonitorLandscape>,
}

mod ensemble_state;
mod landscape_state;

use ensemble_state::ensemble_of;
use landscape_state::landscape_of;
pub use landscape_state::{MonitorLandscape, StateConditioning, MAX_MOISTURE_FACTOR, MIN_MOISTURE_FACTOR};

/// The state with every ring moved by −`origin` (a landscape's CRS to the loop's frame).
fn shift_rings(mut doc: Value, origin: Point) -> Value {
    let shift = |ring: &mut Value| {
        if let Some(points) = ring.as_array_mut() {
            for q in points.iter_mut() {
                if let (Some(x), Some(y)) = (q[0].as_f64(), q[1].as_f64()) {
                    *q = serde_json::json!([x - origin.x, y - origin.y]);
                }
            }
        }
    };
    for key in ["sws_ring", "true_ring", "swe_ring"] {
        if let Some(r) = doc.get_mut(key) {
            shift(r);
        }
    }
    for key in ["more_sws_rings", "more_true_rings"] {
        if let Some(rings) = doc.get_mut(key).and_then(Value::as_array_mut) {
            rings.iter_mut().for_each(shift);
        }
    }
    if let Some(members) = doc.pointer_mut("/ensemble/members").and_then(Value::as_array_mut) {
        for m in members.iter_mut() {
            if let Some(r) = m.get_mut("ring") {
                shift(r);
            }
        }
    }
    doc
}

/// `landscape.frame_origin_m` where it reads as [x, y] (the check of the landscape names it
/// otherwise).
fn frame_origin_of(landscape: &Value) -> Option<Point> {
    let o = &landscape["frame_origin_m"];
    match (o[0].as_f64(), o[1].as_f64()) {
        (Some(x), Some(y)) if x.is_finite() && y.is_finite() && x.abs() < 1e9 && y.abs() < 1e9 => Some(pt(x, y)),
        _ => None,
    }
}

/// Largest monitor file read, bytes: an eighth of the memory budget, at most 4 GiB (the text
/// and its parsed values must fit beside the forecast).
fn max_file_bytes() -> u64 {
    (crate::budget::budget().0 / 8).min(4 << 30)
}

fn invalid(path: &str, problems: Vec<String>) -> Error {
    Error::Invalid { path: path.to_string(), problems }
}

/// Coordinates a monitoring run of a domain of side `g` can have written: the domain widened by
/// one domain on every side.
fn coord_problem(what: &str, v: f64, g: f64) -> Option<String> {
    (!(-g..=2.0 * g).contains(&v)).then(|| {
        format!("{what}: {} m is far outside the scenario's domain [0, {g}] m (allowed: [−{g}, {}])", fmt(v), 2.0 * g)
    })
}

/// A ring `[[x, y], …]` of `key`; problems are pushed, the ring returned when it is good.
fn ring_of(v: Option<&Value>, key: &str, g: f64, problems: &mut Vec<String>) -> Option<Vec<Point>> {
    let Some(v) = v else {
        problems.push(format!("{key}: missing"));
        return None;
    };
    let Some(items) = v.as_array() else {
        problems.push(format!("{key}: expected an array of [x_m, y_m] pairs (got {})", kind(v)));
        return None;
    };
    if items.len() < 3 {
        problems.push(format!("{key}: a ring needs at least 3 vertices (got {})", items.len()));
        return None;
    }
    let mut ring = Vec::with_capacity(items.len());
    for (i, p) in items.iter().enumerate() {
        let xy = p.as_array().filter(|a| a.len() == 2).and_then(|a| Some((a[0].as_f64()?, a[1].as_f64()?)));
        let Some((x, y)) = xy else {
            problems.push(format!("{key}[{i}]: expected a pair of numbers [x_m, y_m] (got {})", short(p)));
            return None;
        };
        // serde_json never yields a non-finite f64, but the range check also covers it
        for (what, c) in [("x_m", x), ("y_m", y)] {
            if let Some(m) = coord_problem(&format!("{key}[{i}] {what}"), c, g) {
                problems.push(m);
                return None;
            }
        }
        ring.push(pt(mm(x), mm(y)));
    }
    Some(ring)
}

/// `v` m to the millimetre, exactly as perimeters.csv writes it (`{:.3}`) and reads it back: a
/// run's forecast is then the same number for number whichever of the two files it starts
/// from (the monitor's rings are otherwise kept at full precision; 0.5 mm is far below any
/// scale of the model).
fn mm(v: f64) -> f64 {
    format!("{v:.3}").parse().unwrap_or(v)
}

/// What a JSON value is, for a message.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// A value for a message, cut short.
fn short(v: &Value) -> String {
    let s = v.to_string();
    match s.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s,
    }
}

/// Parse and check `state.json` text; `path` names the file in messages. Coordinates are checked
/// against `domain_m` when given (the `--scenario` in use), else against the state's scenario.
/// Every problem is listed at once.
// Long by design: one block per key, in the order monitor writes them.
pub fn parse_state(text: &str, path: &str, domain_m: Option<f64>) -> Result<MonitorState> {
    let doc: Value = serde_json::from_str(text).map_err(|e| invalid(path, vec![format!("not valid JSON: {e}")]))?;
    let Some(obj) = doc.as_object() else {
        return Err(invalid(path, vec![format!("expected a JSON object (got {})", kind(&doc))]));
    };
    // a landscape run wrote its rings in the landscape's CRS: back to the loop's frame first
    let mut problems = Vec::new();
    let landscape = obj.get("landscape").and_then(|v| landscape_of(v, &mut problems));
    // (a landscape with a bad key still says where its frame is: the rings are checked in it,
    // so that one bad key is one message, not one more for every ring)
    let origin = landscape.as_ref().map(|l| l.frame_origin).or_else(|| obj.get("landscape").and_then(frame_origin_of));
    let shifted;
    let obj = match origin {
        Some(o) => {
            shifted = shift_rings(doc.clone(), o);
            shifted.as_object().expect("an object stays one")
        }
        None => obj,
    };
    let t_min = match obj.get("t_min") {
        None => {
            problems.push("t_min: missing".into());
            None
        }
        Some(v) => match v.as_f64() {
            Some(t) if (0.0..=MAX_T_MIN).contains(&t) => Some(t),
            Some(t) => {
                problems.push(format!("t_min: must be between 0 and {MAX_T_MIN} min (got {})", fmt(t)));
                None
            }
            None => {
                problems.push(format!("t_min: expected a number of minutes (got {})", short(v)));
                None
            }
        },
    };
    let seed = match obj.get("seed") {
        None => {
            problems.push("seed: missing".into());
            None
        }
        Some(v) => v.as_u64().or_else(|| {
            problems.push(format!("seed: must be an integer in [0, 2^64) (got {})", short(v)));
            None
        }),
    };
    let historical = match obj.get("historical") {
        None => {
            problems.push("historical: missing".into());
            None
        }
        Some(v) => v.as_str().and_then(Historical::parse).or_else(|| {
            problems.push(format!("historical: must be \"A\", \"B\", \"C\" or \"D\" (got {})", short(v)));
            None
        }),
    };
    let uavs = match obj.get("uavs") {
        None => {
            problems.push("uavs: missing".into());
            None
        }
        Some(v) => match v.as_u64() {
            Some(n) if n <= MAX_UAVS as u64 => Some(n as usize),
            _ => {
                problems.push(format!("uavs: must be an integer in [0, {MAX_UAVS}] (got {})", short(v)));
                None
            }
        },
    };
    let scenario = match obj.get("scenario_toml") {
        None => {
            problems.push("scenario_toml: missing".into());
            None
        }
        Some(Value::String(t)) if t.len() as u64 > crate::limits::MAX_SCENARIO_BYTES => {
            problems.push(format!(
                "scenario_toml: at most {} bytes, as a scenario file (got {})",
                crate::limits::MAX_SCENARIO_BYTES,
                t.len()
            ));
            None
        }
        Some(Value::String(t)) => match parse_scenario(t) {
            Ok(s) => Some(s),
            Err(ps) => {
                problems.extend(ps.iter().map(|p| format!("scenario_toml: {p}")));
                None
            }
        },
        Some(v) => {
            problems.push(format!("scenario_toml: expected the scenario as a TOML string (got {})", kind(v)));
            None
        }
    };
    // without a scenario the domain is unknown; the rings are still checked for shape
    let g = domain_m.or(scenario.as_ref().map(|s| s.domain.size_m)).unwrap_or(crate::limits::MAX_DOMAIN_M);
    let sws_ring = ring_of(obj.get("sws_ring"), "sws_ring", g, &mut problems);
    // a loop of several fires: the fires beyond the first (a landscape's only, and never with an
    // ensemble, which follows one fire)
    let [more_sws_rings, more_true_rings] = ["more_sws_rings", "more_true_rings"].map(|key| match obj.get(key) {
        None => Vec::new(),
        Some(_) if landscape.is_none() => {
            problems.push(format!("{key}: several fires are a landscape loop's, and this state has no `landscape`"));
            Vec::new()
        }
        Some(_) if obj.contains_key("ensemble") => {
            problems.push(format!("{key}: a loop of several fires has no ensemble (SWE follows one fire)"));
            Vec::new()
        }
        Some(Value::Array(rings)) if rings.len() < crate::limits::MAX_FIRES => rings
            .iter()
            .enumerate()
            .filter_map(|(i, r)| ring_of(Some(r), &format!("{key}[{i}]"), g, &mut problems))
            .collect(),
        Some(v) => {
            problems.push(format!(
                "{key}: expected a list of fewer than {} rings of [x_m, y_m] pairs (got {})",
                crate::limits::MAX_FIRES,
                short(v)
            ));
            Vec::new()
        }
    });
    let true_ring = ring_of(obj.get("true_ring"), "true_ring", g, &mut problems);
    let ensemble = ensemble_of(obj.get("ensemble"), g, &mut problems);
    // moistures learned per fuel model: a pair per model for every member
    if let (Some(e), Some(l)) = (&ensemble, &landscape) {
        let want = l.moisture_group_codes.len().max(1);
        if e.moisture_factors.is_some() && e.moisture_pairs_per_member != want {
            problems.push(format!(
                "ensemble.members[].moisture_factors: expected {want} (dead, live) pair(s) per member, one per fuel \
                 model of landscape.moisture_group_codes (got {})",
                e.moisture_pairs_per_member
            ));
        }
    }
    match (t_min, seed, historical, uavs, scenario, sws_ring, true_ring) {
        (Some(t_min), Some(seed), Some(historical), Some(uavs), Some(scenario), Some(sws_ring), Some(true_ring))
            if problems.is_empty() =>
        {
            Ok(MonitorState {
                t_min,
                seed,
                historical,
                uavs,
                scenario,
                sws_ring,
                true_ring,
                more_sws_rings,
                more_true_rings,
                ensemble,
                landscape,
            })
        }
        _ => Err(invalid(path, problems)),
    }
}

/// `t_min,role,vertex,x_m,y_m` rows → rings by (t, role), in file order of vertices (of a loop of
/// several fires, the first fire's). Times must lie in [0, a week], coordinates within `[0, g]²`
/// widened by one domain on every side.
pub fn parse_perimeters(text: &str, path: &str, g: f64) -> Result<BTreeMap<(u64, String), Vec<Point>>> {
    parse_perimeters_in(text, path, g, pt(0.0, 0.0))
}

/// Rings by (t as bits, role): one per fire.
pub type FiresByTimeAndRole = BTreeMap<(u64, String), Vec<Vec<Point>>>;

/// The perimeters of a loop's `perimeters.csv` by (t, role), one ring per fire in the order of
/// its `fire` column (a file without one: one fire), coordinates shifted by −`origin`.
pub fn parse_perimeters_by_fire(text: &str, path: &str, g: f64, origin: Point) -> Result<FiresByTimeAndRole> {
    let mut out = FiresByTimeAndRole::new();
    for ((t, role, _), ring) in parse_rows(text, path, g, origin)? {
        let rings = out.entry((t, role)).or_default();
        if ring.len() >= 3 {
            rings.push(ring);
        }
    }
    Ok(out)
}

/// [`parse_perimeters`] of a file whose coordinates are the frame's shifted by `origin` (a
/// landscape run's, in the landscape's CRS): the rings come back in the frame (of several
/// fires, the first's).
pub fn parse_perimeters_in(
    text: &str,
    path: &str,
    g: f64,
    origin: Point,
) -> Result<BTreeMap<(u64, String), Vec<Point>>> {
    let rows = parse_rows(text, path, g, origin)?;
    Ok(rows.into_iter().filter(|((_, _, f), _)| *f == 0).map(|((t, r, _), v)| ((t, r), v)).collect())
}

/// The rows of a `perimeters.csv` as rings by (t, role, fire), vertices in file order; the
/// fire is the `fire` column's (0 without one).
fn parse_rows(text: &str, path: &str, g: f64, origin: Point) -> Result<BTreeMap<(u64, String, usize), Vec<Point>>> {
    let bad = |line: usize, msg: String| invalid(path, vec![format!("line {line}: {msg}")]);
    let mut lines = text.lines().enumerate();
    let fire_col = match lines.next() {
        Some((_, h)) if h.trim().starts_with("t_min,role,vertex,x_m,y_m") => {
            h.trim().split(',').position(|c| c == "fire")
        }
        _ => return Err(bad(1, "expected the header `t_min,role,vertex,x_m,y_m`".into())),
    };
    let mut out: BTreeMap<(u64, String, usize), Vec<Point>> = BTreeMap::new();
    for (no, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() < 5 {
            return Err(bad(no + 1, format!("expected 5 fields, found {}", f.len())));
        }
        let num = |s: &str, what: &str| -> Result<f64> {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(no + 1, format!("{what}: expected a number, got `{s}`")))
        };
        let t = num(f[0], "t_min")?;
        if !(0.0..=MAX_T_MIN).contains(&t) {
            return Err(bad(no + 1, format!("t_min: must be between 0 and {MAX_T_MIN} min (got {})", fmt(t))));
        }
        let (x, y) = (num(f[3], "x_m")? - origin.x, num(f[4], "y_m")? - origin.y);
        for (what, v) in [("x_m", x), ("y_m", y)] {
            if let Some(m) = coord_problem(what, v, g) {
                return Err(bad(no + 1, m));
            }
        }
        let fire = match fire_col.map(|i| f.get(i).copied().unwrap_or("")) {
            None => 0,
            Some(v) => match v.trim().parse::<usize>() {
                Ok(k) if k < crate::limits::MAX_FIRES => k,
                _ => {
                    let most = crate::limits::MAX_FIRES;
                    return Err(bad(no + 1, format!("fire: expected a fire number below {most} (got `{v}`)")));
                }
            },
        };
        out.entry((t.to_bits(), f[1].trim().to_string(), fire)).or_default().push(pt(x, y));
    }
    Ok(out)
}

/// The seed and historical scenario of an older run's `summary.json` text; each only when its
/// flag does not give it (`None` there).
pub fn parse_summary(
    text: &str,
    path: &str,
    need_seed: bool,
    need_historical: bool,
) -> Result<(Option<u64>, Option<Historical>)> {
    let summary: Value = serde_json::from_str(text).map_err(|e| invalid(path, vec![format!("not valid JSON: {e}")]))?;
    let seed = if need_seed {
        Some(match summary.get("seed") {
            Some(v) => v.as_u64().ok_or_else(|| {
                invalid(path, vec![format!("seed: must be an integer in [0, 2^64) (got {})", short(v))])
            })?,
            None => return Err(invalid(path, vec!["seed: missing (or give --seed)".into()])),
        })
    } else {
        None
    };
    let historical = if need_historical {
        Some(match summary.get("historical") {
            Some(v) => v.as_str().and_then(Historical::parse).ok_or_else(|| {
                invalid(path, vec![format!("historical: must be \"A\", \"B\", \"C\" or \"D\" (got {})", short(v))])
            })?,
            None => return Err(invalid(path, vec!["historical: missing (or give --fields)".into()])),
        })
    } else {
        None
    };
    Ok((seed, historical))
}

/// Where `monitor --state-at` keeps its states, under the run's folder.
pub const STATES_DIR: &str = "states";

/// The folder, under the run's, of the state `monitor --state-at` kept at `t_min` (a whole
/// minute): `states/60min`.
pub fn state_dir_name(t_min: f64) -> String {
    format!("{STATES_DIR}/{}min", t_min.round() as i64)
}

/// The folder of the state `monitor --state-at` kept at exactly `from_min` in the run `dir`,
/// when there is one (its `state.json` exists): the start `--from-min` then continues from.
pub fn kept_state_dir(dir: &Path, from_min: Option<f64>) -> Option<std::path::PathBuf> {
    let t = from_min.filter(|t| t.is_finite() && *t == t.round() && *t > 0.0 && *t <= MAX_T_MIN)?;
    let sub = dir.join(state_dir_name(t));
    sub.join("state.json").is_file().then_some(sub)
}

/// The times, min, of the states `monitor --state-at` kept in the run `dir` (ascending; empty
/// when it kept none).
pub fn kept_state_times(dir: &Path) -> Vec<i64> {
    let Ok(entries) = std::fs::read_dir(dir.join(STATES_DIR)) else {
        return Vec::new();
    };
    let mut times: Vec<i64> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("state.json").is_file())
        .filter_map(|e| e.file_name().to_str()?.strip_suffix("min")?.parse().ok())
        .collect();
    times.sort_unstable();
    times
}

/// The `sws` ring of perimeters.csv at its last time at or before `from_min` (or its last time),
/// with the `true` ring of the same time when there is one.
/// The `sws` fires at the last snapshot at or before `from_min` (the last one without it) and
/// the true fires then, one ring each.
type CsvSnapshot = (f64, Vec<Vec<Point>>, Option<Vec<Vec<Point>>>);

fn snapshot_from_csv(path: &Path, g: f64, from_min: Option<f64>, origin: Point) -> Result<CsvSnapshot> {
    let shown = path.display().to_string();
    let text = crate::budget::read_text_limited(path, max_file_bytes())?;
    let rings = parse_perimeters_by_fire(&text, &shown, g, origin)?;
    let sws = rings.keys().filter(|(_, r)| r == "sws").map(|(t, _)| f64::from_bits(*t));
    let t = match from_min {
        Some(want) => sws.filter(|&t| t <= want + 1e-9).reduce(f64::max),
        None => sws.reduce(f64::max),
    }
    .ok_or_else(|| match from_min {
        Some(w) => Error::usage("--from-min", format!("{shown} has no `sws` perimeter at or before {w} min")),
        None => invalid(&shown, vec!["no rows with role `sws`".into()]),
    })?;
    let fires = rings[&(t.to_bits(), "sws".to_string())].clone();
    if fires.is_empty() {
        return Err(invalid(&shown, vec![format!("the `sws` ring at {t} min has fewer than 3 vertices")]));
    }
    let truth = rings.get(&(t.to_bits(), "true".to_string())).cloned().filter(|r| !r.is_empty());
    Ok((t, fires, truth))
}

/// The first fire and the others.
fn split_first(fires: Option<Vec<Vec<Point>>>) -> (Option<Vec<Point>>, Vec<Vec<Point>>) {
    match fires {
        Some(mut f) if !f.is_empty() => {
            let first = f.remove(0);
            (Some(first), f)
        }
        _ => (None, Vec::new()),
    }
}

/// Read a monitoring run's directory as a forecast's start. `scenario_flag` (`--scenario`),
/// `seed_flag` (`--seed`) and `fields_flag` (whether `--fields` is given) win over the run's
/// values; `from_min` picks an earlier snapshot.
pub fn read_monitor_start(
    dir: &Path,
    from_min: Option<f64>,
    scenario_flag: Option<Scenario>,
    seed_flag: Option<u64>,
    fields_flag: bool,
) -> Result<MonitorStart> {
    let state_path = dir.join("state.json");
    let per = dir.join("perimeters.csv");
    match std::fs::metadata(&state_path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        // present (or unreadable for another reason: the read below says why)
        _ => {
            let shown = state_path.display().to_string();
            let text = crate::budget::read_text_limited(&state_path, max_file_bytes())?;
            let st = parse_state(&text, &shown, scenario_flag.as_ref().map(|s| s.domain.size_m))?;
            let mut scenario = scenario_flag.unwrap_or(st.scenario);
            scenario.seed = seed_flag.unwrap_or(st.seed);
            let (t_min, mut fires, truth_fires, ensemble) = match from_min {
                // the state holds only the end; an earlier start is a snapshot of the CSV (a
                // landscape run's in the landscape's CRS: back to the loop's frame)
                Some(want) if want + 1e-9 < st.t_min => {
                    // a state `monitor --state-at` kept has no snapshots of its own: the run's
                    // folder (two up) has them
                    let kept_in = dir.parent().filter(|p| p.file_name().is_some_and(|n| n == STATES_DIR));
                    if let (false, Some(run)) = (per.is_file(), kept_in.and_then(Path::parent)) {
                        return Err(Error::usage(
                            "--from-min",
                            format!(
                                "{} is the state the loop kept at {} min, which has no earlier snapshots; \
                                 for a start at {} min give the run's folder: --from-monitor {} --from-min {}",
                                dir.display(),
                                fmt(st.t_min),
                                fmt(want),
                                run.display(),
                                fmt(want)
                            ),
                        ));
                    }
                    let origin = st.landscape.as_ref().map_or(pt(0.0, 0.0), |l| l.frame_origin);
                    let (t, r, tr) = snapshot_from_csv(&per, scenario.domain.size_m, Some(want), origin)?;
                    (t, r, tr, None)
                }
                _ => {
                    let sws = std::iter::once(st.sws_ring).chain(st.more_sws_rings).collect();
                    let truth = std::iter::once(st.true_ring).chain(st.more_true_rings).collect();
                    (st.t_min, sws, Some(truth), st.ensemble)
                }
            };
            let ring = fires.remove(0);
            let (truth_ring, more_truth_rings) = split_first(truth_fires);
            return Ok(MonitorStart {
                scenario,
                ring,
                more_rings: fires,
                t_min,
                truth_ring,
                more_truth_rings,
                historical: Some(st.historical),
                notice: None,
                ensemble,
                landscape: st.landscape,
            });
        }
    }
    // an older run: perimeters.csv and summary.json
    let mut scenario = scenario_flag.unwrap_or_else(Scenario::paper);
    let (t_min, mut fires, truth_fires) = snapshot_from_csv(&per, scenario.domain.size_m, from_min, pt(0.0, 0.0))?;
    let ring = fires.remove(0);
    let (truth_ring, more_truth_rings) = split_first(truth_fires);
    let summary_path = dir.join("summary.json");
    let (seed, historical) = if seed_flag.is_some() && fields_flag {
        (None, None)
    } else {
        let text = crate::budget::read_text_limited(&summary_path, 1 << 20)?;
        parse_summary(&text, &summary_path.display().to_string(), seed_flag.is_none(), !fields_flag)?
    };
    scenario.seed = seed_flag.or(seed).unwrap_or(scenario.seed);
    Ok(MonitorStart {
        scenario,
        ring,
        more_rings: fires,
        t_min,
        truth_ring,
        more_truth_rings,
        historical,
        notice: Some(format!(
            "notice: no {} (a run of an older firefront); reading {} and {}",
            state_path.display(),
            per.display(),
            summary_path.display()
        )),
        ensemble: None,
        landscape: None,
    })
}

#[cfg(test)]
mod tests {
    use super::ensemble_state::moisture_pairs_of;
    use super::landscape_state::dead_moisture_of;
    use super::*;
    use crate::limits::MAX_LEARNED_MOISTURE_MODELS;

    fn state(scenario: &Scenario) -> serde_json::Map<String, Value> {
        let ring: Vec<[f64; 2]> = (0..8)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 8.0;
                [10_000.0 + 300.0 * a.cos(), 10_000.0 + 300.0 * a.sin()]
            })
            .collect();
        let v = serde_json::json!({
            "t_min": 30.0, "seed": 7, "historical": "B", "uavs": 3,
            "scenario_toml": toml::to_string(scenario).unwrap(),
            "sws_ring": ring, "true_ring": ring,
        });
        v.as_object().unwrap().clone()
    }

    #[test]
    fn a_good_state_round_trips_the_scenario() {
        let mut s = Scenario::paper();
        s.seed = 7;
        s.time.duration_min = 60.0;
        let text = Value::Object(state(&s)).to_string();
        let st = parse_state(&text, "state.json", None).unwrap();
        assert_eq!(st.scenario, s, "scenario_toml must give back the monitor's scenario exactly");
        assert_eq!((st.t_min, st.seed, st.historical, st.uavs), (30.0, 7, Historical::B, 3));
        assert_eq!(st.sws_ring.len(), 8);
    }

    #[test]
    fn rings_read_as_perimeters_csv_has_them() {
        // full-precision coordinates come back exactly as the CSV path gives them
        let ring: Vec<[f64; 2]> = (0..5).map(|k| [10_000.123_456_789 + k as f64 / 3.0, 9_999.987_654_321]).collect();
        let mut m = state(&Scenario::paper());
        m.insert("sws_ring".into(), serde_json::json!(ring));
        let st = parse_state(&Value::Object(m).to_string(), "state.json", None).unwrap();
        let mut csv = String::from("t_min,role,vertex,x_m,y_m\n");
        for (k, [x, y]) in ring.iter().enumerate() {
            csv.push_str(&format!("30,sws,{k},{x:.3},{y:.3}\n"));
        }
        let rings = parse_perimeters(&csv, "perimeters.csv", 25_000.0).unwrap();
        let from_csv = &rings[&(30f64.to_bits(), "sws".to_string())];
        assert_eq!(&st.sws_ring, from_csv);
        assert_ne!(st.sws_ring[0].x, ring[0][0], "rounded to the millimetre");
    }

    fn landscape_object() -> Value {
        serde_json::json!({
            "source_path": "demo", "frame_origin_m": [-2_100_000.0, 2_040_000.0],
            "true_wind_m_per_s": 4.5, "wind_height": "20ft", "true_wind_from_deg": 225.0, "waf": null,
            "fuel_moisture_pct": [6.0, 7.0, 8.0, 60.0, 90.0], "moisture_log_std": 0.15, "reach_m_per_min": 40.0,
            "true_wind_variability": { "log_std": 0.2, "dir_std_deg": 20.0, "length_m": 2000.0, "time_min": 30.0 },
        })
    }

    /// A good `landscape.dead_moisture` (what `LoopConditioning::to_json` writes).
    fn dead_moisture_object() -> Value {
        serde_json::json!({
            "conditioned": true, "latitude_deg": 38.9, "every_min": 15.0,
            "station": { "elevation_m": 1267.7, "weather_at_step_end": false, "rows": [
                [0.0, 29733840.0, null, 25.0, 26.0, 0.0, 25.0, null],
                [60.0, 29733900.0, null, 26.1, 23.0, 0.0, 32.0, null],
                [120.0, 29733960.0, -420, 25.6, 21.0, 0.5, 39.0, 90.0],
            ]},
        })
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// `landscape.dead_moisture` with any key or record value replaced by an extreme: no
        /// panic; what is read back is within the reader's bounds, and what is refused names
        /// the key.
        #[test]
        fn dead_moisture_reader_takes_only_what_it_bounds(
            edits in proptest::collection::vec((0usize..12, 0usize..3, 0usize..24), 1..4)
        ) {
            const EXTREMES: [&str; 24] = [
                "0", "-1", "1e308", "-1e308", "5e-324", "0.5", "100", "100.5", "-100.5", "1441",
                "null", "true", "\"x\"", "[]", "{}", "[1, 2]", "90", "-90", "90.5", "60.5",
                "18446744073709551616", "-0.0", "1e7", "[[0, 0, null, 0, 0, 0, 0, null]]",
            ];
            let mut v = dead_moisture_object();
            for (key, row, x) in edits {
                let x: Value = serde_json::from_str(EXTREMES[x]).unwrap();
                match key {
                    0 => v["latitude_deg"] = x,
                    1 => v["every_min"] = x,
                    2 => v["station"]["elevation_m"] = x,
                    3 => v["station"]["weather_at_step_end"] = x,
                    4 => v["station"]["rows"] = x,
                    // (a record's field, where the rows are still records)
                    k => {
                        if let Some(r) = v["station"]["rows"].get_mut(row).and_then(Value::as_array_mut) {
                            if let Some(f) = r.get_mut(k - 5) {
                                *f = x;
                            }
                        }
                    }
                }
            }
            let mut problems = Vec::new();
            match dead_moisture_of(&v, &mut problems) {
                Some(c) => {
                    proptest::prop_assert!(problems.is_empty());
                    proptest::prop_assert!((-90.0..=90.0).contains(&c.latitude_deg) && (0.5..=60.0).contains(&c.every_min));
                    let rows = &c.station.rows;
                    proptest::prop_assert!(!rows.is_empty() && rows.windows(2).all(|w| w[0].t_min < w[1].t_min));
                    for r in rows {
                        proptest::prop_assert!((0.0..=100.0).contains(&r.rh_pct) && (0.0..=100.0).contains(&r.cloud_pct));
                        proptest::prop_assert!((-100.0..=100.0).contains(&r.air_c) && r.precip_mm >= 0.0);
                    }
                }
                None => proptest::prop_assert!(
                    problems.iter().all(|p| p.starts_with("landscape.dead_moisture")),
                    "{:?}", problems
                ),
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// The keys of moistures learned per fuel model (`landscape.moisture_model_correlation`,
        /// `moisture_group_codes`, `moisture_forecast_factor_by_model`, and a member's
        /// `moisture_factors`) with any value replaced by an extreme: no panic; what is read back
        /// is within bounds, and what is refused names the key.
        #[test]
        fn per_model_moisture_keys_take_only_what_they_bound(
            edits in proptest::collection::vec((0usize..5, 0usize..22), 1..4)
        ) {
            const EXTREMES: [&str; 22] = [
                "0", "-1", "1e308", "0.5", "1", "1.5", "null", "true", "\"x\"", "[]", "{}", "[1, 2]",
                "[102, 145]", "[0]", "[65536]", "{\"102\": [0.7, 1]}", "{\"x\": [1, 1]}", "{\"102\": [0, 1]}",
                "[[1, 1], [0.5, 2]]", "[[1, 1], [1]]", "[[1e308, 1]]", "[0.8, 1.2]",
            ];
            let mut v = landscape_object();
            v["moisture_model_correlation"] = serde_json::json!(0.5);
            v["moisture_group_codes"] = serde_json::json!([102, 145]);
            let mut factors = serde_json::json!([[0.9, 1.1], [1.2, 0.8]]);
            for (key, x) in edits {
                let x: Value = serde_json::from_str(EXTREMES[x]).unwrap();
                match key {
                    0 => v["moisture_model_correlation"] = x,
                    1 => v["moisture_group_codes"] = x,
                    2 => v["moisture_forecast_factor_by_model"] = x,
                    3 => factors = x,
                    _ => {
                        if let Some(first) = factors.get_mut(0) {
                            *first = x;
                        }
                    }
                }
            }
            let mut problems = Vec::new();
            match landscape_of(&v, &mut problems) {
                Some(l) => {
                    proptest::prop_assert!(problems.is_empty());
                    proptest::prop_assert!(l.moisture_model_correlation.is_none_or(|r| (0.0..=1.0).contains(&r)));
                    proptest::prop_assert!(l.moisture_group_codes.iter().all(|&c| (1..1000).contains(&c)));
                    proptest::prop_assert!(l.moisture_group_codes.is_empty() || l.moisture_model_correlation.is_some());
                    for &(d, lv) in l.moisture_forecast_factor_by_model.values() {
                        proptest::prop_assert!([d, lv].iter().all(|x| (MIN_MOISTURE_FACTOR..=MAX_MOISTURE_FACTOR).contains(x)));
                    }
                }
                None => proptest::prop_assert!(
                    problems.iter().all(|p| p.starts_with("landscape.moisture_")),
                    "{:?}", problems
                ),
            }
            if let Some(pairs) = moisture_pairs_of(&factors) {
                proptest::prop_assert!(!pairs.is_empty() && pairs.len() <= MAX_LEARNED_MOISTURE_MODELS);
                for (d, lv) in pairs {
                    proptest::prop_assert!([d, lv].iter().all(|x| x.is_finite() && *x > 0.0 && *x <= 100.0));
                }
            }
        }
    }

    /// A refused correlation is named once: its codes are not refused again for it.
    #[test]
    fn a_bad_moisture_model_correlation_is_one_problem() {
        let mut v = landscape_object();
        v["moisture_model_correlation"] = serde_json::json!(7);
        v["moisture_group_codes"] = serde_json::json!([102, 145]);
        let mut problems = Vec::new();
        assert!(landscape_of(&v, &mut problems).is_none());
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(problems[0].starts_with("landscape.moisture_model_correlation"), "{problems:?}");
        // codes without a correlation: named as the codes'
        v["moisture_model_correlation"] = Value::Null;
        let mut problems = Vec::new();
        assert!(landscape_of(&v, &mut problems).is_none());
        assert!(problems.len() == 1 && problems[0].starts_with("landscape.moisture_group_codes"), "{problems:?}");
        // and both good: read back
        v["moisture_model_correlation"] = serde_json::json!(0.5);
        let mut problems = Vec::new();
        let l = landscape_of(&v, &mut problems).expect("read");
        assert_eq!((l.moisture_model_correlation, l.moisture_group_codes), (Some(0.5), vec![102, 145]));
    }

    #[test]
    fn a_good_dead_moisture_object_reads_back() {
        let mut problems = Vec::new();
        let c = dead_moisture_of(&dead_moisture_object(), &mut problems).expect("read");
        assert!(problems.is_empty(), "{problems:?}");
        assert_eq!((c.latitude_deg, c.every_min, c.station.rows.len()), (38.9, 15.0, 3));
        assert_eq!(c.station.rows[2].clock.offset_min, Some(-420));
        assert_eq!(c.station.rows[2].wet_rh_pct, Some(90.0));
        assert!(dead_moisture_of(&Value::Null, &mut problems).is_none() && problems.is_empty(), "null: held");
    }

    #[test]
    fn several_fires_read_back_from_a_landscape_state_and_a_csv_by_its_fire_column() {
        let o = (-2_100_000.0, 2_040_000.0);
        let circle = |cx: f64| -> Vec<[f64; 2]> {
            (0..8)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 8.0;
                    [o.0 + cx + 100.0 * a.cos(), o.1 + 2000.0 + 100.0 * a.sin()]
                })
                .collect()
        };
        let mut m = state(&Scenario::paper());
        m.insert("sws_ring".into(), serde_json::json!(circle(1000.0)));
        m.insert("true_ring".into(), serde_json::json!(circle(1000.0)));
        m.insert("landscape".into(), landscape_object());
        m.insert("more_sws_rings".into(), serde_json::json!([circle(3000.0)]));
        m.insert("more_true_rings".into(), serde_json::json!([circle(3000.0), circle(5000.0)]));
        let st = parse_state(&Value::Object(m.clone()).to_string(), "state.json", None).unwrap();
        assert_eq!((st.more_sws_rings.len(), st.more_true_rings.len()), (1, 2));
        assert!((st.more_true_rings[1][0].x - 5100.0).abs() < 1e-6, "in the loop's frame");
        // not without a landscape, nor beside an ensemble, nor a ring that is not one
        let named = |m: serde_json::Map<String, Value>, what: &str| {
            let e = parse_state(&Value::Object(m).to_string(), "state.json", None).unwrap_err().to_string();
            assert!(e.contains(what), "{e}");
        };
        let mut bare = m.clone();
        bare.remove("landscape");
        named(bare, "more_sws_rings: several fires are a landscape loop's");
        let mut with = m.clone();
        with.insert("ensemble".into(), serde_json::json!({}));
        named(with, "more_true_rings: a loop of several fires has no ensemble");
        let mut bad = m.clone();
        bad.insert("more_true_rings".into(), serde_json::json!([[[1.0, 2.0]]]));
        named(bad, "more_true_rings[0]: a ring needs at least 3 vertices");
        // a CSV with a fire column: rings by fire; the one-fire reader takes the first fire
        let mut csv = String::from("t_min,role,vertex,x_m,y_m,fire\n");
        for (fire, cx) in [(0, 0.0), (1, 500.0)] {
            for (i, [x, y]) in circle(cx).iter().enumerate() {
                csv += &format!("10.0,sws,{i},{x:.3},{y:.3},{fire}\n");
            }
        }
        let by_fire = parse_perimeters_by_fire(&csv, "p.csv", 10_000.0, pt(o.0, o.1)).unwrap();
        let fires = &by_fire[&(10.0f64.to_bits(), "sws".to_string())];
        assert_eq!(fires.len(), 2);
        assert!((fires[1][0].x - 600.0).abs() < 1e-6);
        let first = parse_perimeters_in(&csv, "p.csv", 10_000.0, pt(o.0, o.1)).unwrap();
        assert_eq!(first[&(10.0f64.to_bits(), "sws".to_string())], fires[0]);
        let broken = csv.replacen(",1\n", ",x\n", 1);
        let e = parse_perimeters_by_fire(&broken, "p.csv", 10_000.0, pt(o.0, o.1)).unwrap_err().to_string();
        assert!(e.contains("p.csv") && e.contains("line 10: fire: expected a fire number"), "{e}");
    }

    #[test]
    fn a_landscape_state_comes_back_in_the_loops_frame_and_bad_keys_are_named() {
        let mut m = state(&Scenario::paper());
        let o = (-2_100_000.0, 2_040_000.0);
        // rings written in the landscape's CRS
        let ring: Vec<[f64; 2]> = (0..8)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 8.0;
                [o.0 + 3000.0 + 300.0 * a.cos(), o.1 + 2000.0 + 300.0 * a.sin()]
            })
            .collect();
        m.insert("sws_ring".into(), serde_json::json!(ring));
        m.insert("true_ring".into(), serde_json::json!(ring));
        m.insert("landscape".into(), landscape_object());
        let st = parse_state(&Value::Object(m.clone()).to_string(), "state.json", None).unwrap();
        let l = st.landscape.expect("read");
        assert_eq!((l.frame_origin.x, l.frame_origin.y), o);
        assert_eq!((l.wind_m_per_s, l.midflame, l.waf, l.moisture_pct[3]), (4.5, false, None, 60.0));
        assert!((st.sws_ring[0].x - 3300.0).abs() < 1e-6 && (st.sws_ring[0].y - 2000.0).abs() < 1e-6);
        assert_eq!(l.moisture_forecast_factor, (1.0, 1.0), "a state from before the moisture forecast");
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["moisture_forecast_factor"] = serde_json::json!([1.4, 0.9]);
        with.insert("landscape".into(), lo);
        let st = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap();
        assert_eq!(st.landscape.unwrap().moisture_forecast_factor, (1.4, 0.9));
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["true_wind_stream"] = serde_json::json!([[0.0, 6.0, 270.0], [10.0, 8.0, 180.0]]);
        with.insert("landscape".into(), lo);
        let st = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap();
        assert_eq!(st.landscape.unwrap().wind_stream, vec![(0.0, 6.0, 270.0), (10.0, 8.0, 180.0)]);
        // moistures per fuel model, gridded winds, crown fire: read back; absent in older states
        let l = parse_state(&Value::Object(m.clone()).to_string(), "state.json", None).unwrap().landscape.unwrap();
        assert!(l.moisture_by_model.is_empty() && l.wind_grids_path.is_none() && l.crown.is_none());
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["fuel_moisture_pct_by_model"] = serde_json::json!({"102": [9.0, 10.0, 11.0, 90.0, 100.0]});
        lo["true_wind_grids"] = serde_json::json!("/data/grids.csv");
        lo["crown_fire"] = serde_json::json!({"method": "cruz", "foliar_moisture_pct": 90.0});
        with.insert("landscape".into(), lo);
        let l = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap().landscape.unwrap();
        assert_eq!(l.moisture_by_model[&102].herb_pct, 90.0);
        assert_eq!(l.wind_grids_path.as_deref(), Some("/data/grids.csv"));
        assert_eq!(l.crown, Some((crate::behave::crown::CrownMethod::Cruz, 90.0)));
        // the loop's clock: read back; none in a state without one
        assert!(parse_state(&Value::Object(m.clone()).to_string(), "state.json", None)
            .unwrap()
            .landscape
            .unwrap()
            .clock_start
            .is_none());
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["clock_start"] = serde_json::json!("2026-07-14T13:00-07:00");
        with.insert("landscape".into(), lo);
        let l = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap().landscape.unwrap();
        assert_eq!(l.clock_start.as_deref(), Some("2026-07-14T13:00-07:00"));
        // custom fuel models and burn periods: read back; none in a state without them
        assert!(l.custom_fuels.is_empty() && l.burn_periods_min.is_none());
        let mut fm1 = crate::behave::fuel_models::standard_models().remove(0);
        fm1.number = 150;
        let mut with = m.clone();
        let mut lo = landscape_object();
        lo["custom_fuel_models"] = serde_json::json!([fm1]);
        lo["burn_periods_min"] = serde_json::json!([[0.0, 479.0], [1500.0, 1919.0]]);
        with.insert("landscape".into(), lo);
        let l = parse_state(&Value::Object(with).to_string(), "state.json", None).unwrap().landscape.unwrap();
        assert_eq!(l.custom_fuels, vec![fm1.clone()]);
        assert_eq!(l.burn_periods_min, Some(vec![(0.0, 479.0), (1500.0, 1919.0)]));
        let wet = crate::behave::fuel_models::FuelModel { mx_dead_pct: -5.0, ..fm1.clone() };
        for (key, bad) in [
            ("custom_fuel_models", serde_json::json!("FM1")),
            ("custom_fuel_models", serde_json::json!([{"number": 150}])),
            ("custom_fuel_models", serde_json::json!([wet])),
            ("custom_fuel_models", serde_json::json!([fm1, fm1])),
            ("burn_periods_min", serde_json::json!([[10.0, 5.0]])),
            ("burn_periods_min", serde_json::json!([[0.0]])),
            ("burn_periods_min", serde_json::json!("afternoons")),
            ("clock_start", serde_json::json!("noon")),
            ("clock_start", serde_json::json!(1300)),
            ("fuel_moisture_pct_by_model", serde_json::json!({"grass": [9.0, 10.0, 11.0, 90.0, 100.0]})),
            ("fuel_moisture_pct_by_model", serde_json::json!({"0": [9.0, 10.0, 11.0, 90.0, 100.0]})),
            ("fuel_moisture_pct_by_model", serde_json::json!({"102": [9.0, 10.0]})),
            ("fuel_moisture_pct_by_model", serde_json::json!({"102": [0.0, 10.0, 11.0, 90.0, 100.0]})),
            ("fuel_moisture_pct_by_model", serde_json::json!([1, 2])),
            ("true_wind_grids", serde_json::json!(3)),
            ("true_wind_grids", serde_json::json!("")),
            ("barrier_cells", serde_json::json!("the road")),
            ("barrier_cells", serde_json::json!([1, -2])),
            ("barrier_cells", serde_json::json!([1.5])),
            ("crown_fire", serde_json::json!({"method": "elmfire"})),
            ("true_wind_stream", serde_json::json!([[0.0, 6.0]])),
            ("true_wind_stream", serde_json::json!([[5.0, 6.0, 270.0]])),
            ("true_wind_stream", serde_json::json!([[0.0, 6.0, 270.0], [0.0, 8.0, 180.0]])),
            ("true_wind_stream", serde_json::json!([[0.0, 600.0, 270.0]])),
            ("true_wind_stream", serde_json::json!("west")),
            ("moisture_forecast_factor", serde_json::json!([1.4])),
            ("moisture_forecast_factor", serde_json::json!([0.0, 1.0])),
            ("waf", serde_json::json!(2.0)),
            ("wind_height", serde_json::json!("10m")),
            ("fuel_moisture_pct", serde_json::json!([6.0, 7.0])),
            ("true_wind_variability", serde_json::json!({ "log_std": -1.0 })),
            ("source_path", serde_json::json!(7)),
            ("true_wind_m_per_s", serde_json::json!(f64::MAX)),
            ("frame_origin_m", serde_json::json!("corner")),
        ] {
            let mut l = landscape_object();
            l[key] = bad;
            let mut mm = m.clone();
            mm.insert("landscape".into(), l);
            let e = parse_state(&Value::Object(mm).to_string(), "D/state.json", None).unwrap_err().to_string();
            assert!(e.contains(&format!("landscape.{key}")), "{key}: {e}");
        }
    }

    #[test]
    fn every_key_is_required_and_named() {
        let good = state(&Scenario::paper());
        for key in good.keys() {
            let mut m = good.clone();
            m.remove(key);
            let e = parse_state(&Value::Object(m).to_string(), "D/state.json", None).unwrap_err().to_string();
            assert!(e.contains("D/state.json") && e.contains(&format!("{key}: missing")), "{key}: {e}");
        }
    }

    #[test]
    fn wrong_types_and_ranges_are_named() {
        let good = state(&Scenario::paper());
        let cases: &[(&str, Value)] = &[
            ("t_min", serde_json::json!("30")),
            ("t_min", serde_json::json!(-1.0)),
            ("t_min", serde_json::json!(1e300)),
            ("seed", serde_json::json!(-5)),
            ("seed", serde_json::json!("12")),
            ("seed", serde_json::json!(1.5)),
            ("historical", serde_json::json!("Z")),
            ("historical", serde_json::json!(1)),
            ("uavs", serde_json::json!(65)),
            ("uavs", serde_json::json!(-1)),
            ("scenario_toml", serde_json::json!(3)),
            ("scenario_toml", serde_json::json!("[domain]\nsize_m = -1\n")),
            ("sws_ring", serde_json::json!([[1.0, 2.0], [3.0, 4.0]])),
            ("sws_ring", serde_json::json!("ring")),
            ("sws_ring", serde_json::json!([[1.0, 2.0], [3.0, 4.0], [5.0, "x"]])),
            ("true_ring", serde_json::json!([[1.0, 2.0], [3.0, 4.0], [5.0, 1e300]])),
            ("true_ring", serde_json::json!([[1.0, 2.0], [3.0, 4.0], [5.0]])),
        ];
        for (key, v) in cases {
            let mut m = good.clone();
            m.insert(key.to_string(), v.clone());
            let e = parse_state(&Value::Object(m).to_string(), "D/state.json", None).unwrap_err().to_string();
            assert!(e.contains("D/state.json") && e.contains(key), "{key} = {v}: {e}");
        }
        // a --scenario with a smaller domain checks the coordinates against it
        let text = Value::Object(good).to_string();
        let e = parse_state(&text, "D/state.json", Some(1000.0)).unwrap_err().to_string();
        assert!(e.contains("sws_ring[0] x_m"), "{e}");
    }

    #[test]
    fn ensembles_with_two_or_three_lattice_channels_read_back_and_mismatches_are_named() {
        let ring = serde_json::json!([[0.0, 0.0], [100.0, 0.0], [0.0, 100.0]]);
        let ens = |len: usize, channels: Option<u64>, prior: Value| {
            let mut lat = serde_json::json!({ "nx": 2, "ny": 2, "spacing_m": 1000.0, "local": true });
            if let Some(c) = channels {
                lat["channels"] = c.into();
            }
            let member = serde_json::json!({ "ring": ring, "parameters": vec![0.01; len] });
            serde_json::json!({ "lattice": lat, "prior": prior, "members": [member.clone(), member] })
        };
        let prior = serde_json::to_value(crate::assimilation::parameters::ParameterPrior::default()).unwrap();
        let mut old_prior = prior.clone();
        old_prior.as_object_mut().unwrap().remove("local_speed_log_std");
        let read = |v: Value| {
            let mut problems = Vec::new();
            let got = ensemble_of(Some(&v), 1e4, &mut problems);
            (got, problems)
        };
        // a state from before the speed lattice: 3 + 2·4 values, no channels key, no speed prior
        let (got, problems) = read(ens(11, None, old_prior));
        let got = got.unwrap_or_else(|| panic!("{problems:?}"));
        assert!(!got.parameters.speed && got.parameters.channels() == 2);
        assert_eq!(got.prior.local_speed_log_std, 0.0);
        // today's: 3 + 3·4 values with channels 3
        let (got, problems) = read(ens(15, Some(3), prior.clone()));
        let got = got.unwrap_or_else(|| panic!("{problems:?}"));
        assert!(got.parameters.speed && got.parameters.channels() == 3);
        assert_eq!(got.prior.local_speed_log_std, 0.3);
        // channels that disagree with the parameters, lengths that fit neither, a bad speed prior
        let (got, problems) = read(ens(15, Some(2), prior.clone()));
        assert!(got.is_none() && problems[0].contains("ensemble.lattice.channels: expected 3"), "{problems:?}");
        let (got, problems) = read(ens(13, None, prior.clone()));
        assert!(got.is_none() && problems[0].contains("3 + 3·nx·ny"), "{problems:?}");
        let mut bad = prior.clone();
        bad["local_speed_log_std"] = (-1.0).into();
        let (got, problems) = read(ens(15, None, bad));
        assert!(got.is_none() && problems[0].contains("ensemble.prior.local_speed_log_std"), "{problems:?}");
        // a landscape run's moisture factors: all members or none, each two factors in (0, 100]
        assert!(read(ens(15, Some(3), prior.clone())).0.unwrap().moisture_factors.is_none());
        let with = |f: [Value; 2]| {
            let mut v = ens(15, Some(3), prior.clone());
            for (m, fm) in f.into_iter().enumerate() {
                if !fm.is_null() {
                    v["members"][m]["moisture_factors"] = fm;
                }
            }
            read(v)
        };
        let (got, problems) = with([serde_json::json!([0.8, 1.1]), serde_json::json!([0.7, 1.0])]);
        assert_eq!(got.unwrap_or_else(|| panic!("{problems:?}")).moisture_factors, Some(vec![(0.8, 1.1), (0.7, 1.0)]));
        let (got, problems) = with([serde_json::json!([0.8, 1.1]), Value::Null]);
        assert!(got.is_none() && problems[0].contains("all or none"), "{problems:?}");
        let (got, problems) = with([serde_json::json!([0.8, -1.0]), serde_json::json!([0.7, 1.0])]);
        assert!(got.is_none() && problems[0].contains("ensemble.members[0].moisture_factors"), "{problems:?}");
    }
}
