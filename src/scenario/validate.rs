//! Validation of scenario files: syntax, unknown keys, types and ranges, all at once.

use super::Scenario;
use serde_spanned::Spanned;
use std::fmt;
use toml::de::{DeTable, DeValue};

/// One problem of a scenario file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Dotted key path (`fire.omega_m`), empty for syntax errors.
    pub key: String,
    /// 1-based line and column in the TOML text, when known.
    pub line_col: Option<(usize, usize)>,
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some((l, c)) = self.line_col {
            write!(f, "line {l}, column {c}: ")?;
        }
        if self.key.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.key, self.message)
        }
    }
}

/// Keys that may be absent from the defaults (Options), with the type they take.
const OPTIONAL_KEYS: &[(&str, Kind)] = &[
    ("fields.paper.ros_mean_m_per_min", Kind::Number),
    ("fields.raster.ros_path", Kind::Text),
    ("fields.raster.wind_speed_path", Kind::Text),
    ("fields.raster.wind_toward_deg_path", Kind::Text),
];

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Number,
    Integer,
    Text,
    Bool,
    Table,
    Other,
}

impl Kind {
    fn of_schema(v: &toml::Value) -> Kind {
        match v {
            toml::Value::Float(_) => Kind::Number,
            toml::Value::Integer(_) => Kind::Integer,
            toml::Value::String(_) => Kind::Text,
            toml::Value::Boolean(_) => Kind::Bool,
            toml::Value::Table(_) => Kind::Table,
            _ => Kind::Other,
        }
    }
    fn of_user(v: &DeValue) -> Kind {
        match v {
            DeValue::Float(_) => Kind::Number,
            DeValue::Integer(_) => Kind::Integer,
            DeValue::String(_) => Kind::Text,
            DeValue::Boolean(_) => Kind::Bool,
            DeValue::Table(_) => Kind::Table,
            _ => Kind::Other,
        }
    }
    fn accepts(self, user: Kind) -> bool {
        self == user || (self == Kind::Number && user == Kind::Integer)
    }
    fn name(self) -> &'static str {
        match self {
            Kind::Number => "a number",
            Kind::Integer => "an integer",
            Kind::Text => "a string",
            Kind::Bool => "true or false",
            Kind::Table => "a table",
            Kind::Other => "an array or date",
        }
    }
}

/// Line starts of a text, so that any offset maps to line:column in O(log lines).
pub struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    pub fn new(text: &'a str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.bytes().enumerate().filter(|(_, b)| *b == b'\n').map(|(i, _)| i + 1));
        Self { text, starts }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line - 1];
        let mut end = offset;
        while !self.text.is_char_boundary(end) {
            end -= 1;
        }
        (line, self.text[start..end].chars().count() + 1)
    }

    /// The text of 1-based line `line`.
    fn line(&self, line: usize) -> &'a str {
        let start = self.starts[line - 1];
        let end = self.starts.get(line).map_or(self.text.len(), |&e| e - 1);
        &self.text[start..end]
    }

    /// The dotted key whose `key = value` line holds `offset`, by the text alone (for values the
    /// TOML parser could not read): the last `[table]` header above, and the key.
    fn key_at(&self, offset: usize) -> String {
        let (line, _) = self.line_col(offset);
        let Some((lhs, _)) = self.line(line).split_once('=') else {
            return String::new();
        };
        let key = lhs.trim().trim_matches('"');
        if key.is_empty() || key.starts_with('[') || key.contains(char::is_whitespace) {
            return String::new();
        }
        let table = (1..line)
            .rev()
            .map(|l| self.line(l).trim())
            .find(|l| l.starts_with('['))
            .map(|h| h.trim_start_matches('[').split(']').next().unwrap_or("").trim().to_string());
        match table {
            Some(t) if !t.is_empty() => format!("{t}.{key}"),
            _ => key.to_string(),
        }
    }
}

/// A problem and the byte offset it was found at, before line:column are worked out.
struct Found {
    offset: Option<usize>,
    key: String,
    message: String,
}

/// Problems in file order (those without a place last), at most
/// [`MAX_PROBLEMS_LISTED`](crate::limits::MAX_PROBLEMS_LISTED) of them and a line counting the rest.
fn finish(index: &LineIndex, mut found: Vec<Found>) -> Vec<Problem> {
    found.sort_by_key(|f| f.offset.unwrap_or(usize::MAX));
    let max = crate::limits::MAX_PROBLEMS_LISTED;
    let rest = found.len().saturating_sub(max);
    found.truncate(max);
    let mut out: Vec<Problem> = found
        .into_iter()
        .map(|f| Problem { key: f.key, line_col: f.offset.map(|o| index.line_col(o)), message: f.message })
        .collect();
    if rest > 0 {
        out.push(Problem { key: String::new(), line_col: None, message: format!("… and {rest} more problem(s)") });
    }
    out
}

/// Parse a scenario; on failure return every problem found, in file order.
pub fn parse_scenario(text: &str) -> Result<Scenario, Vec<Problem>> {
    let index = LineIndex::new(text);
    let doc = match DeTable::parse(text) {
        Ok(d) => d,
        Err(e) => {
            let at = e.span().map(|s| s.start);
            return Err(finish(
                &index,
                vec![Found {
                    offset: at,
                    key: at.map(|o| index.key_at(o)).unwrap_or_default(),
                    message: format!("invalid TOML: {}", e.message().trim()),
                }],
            ));
        }
    };
    let schema = toml::Value::try_from(Scenario::default()).expect("defaults serialise");
    let mut problems = Vec::new();
    walk(doc.get_ref(), schema.as_table().expect("table"), "", &mut problems);
    if !problems.is_empty() {
        return Err(finish(&index, problems));
    }
    let scenario: Scenario = match toml::from_str(text) {
        Ok(s) => s,
        Err(e) => {
            let at = e.span().map(|s| s.start);
            let key = at.and_then(|o| key_of_offset(doc.get_ref(), "", o)).unwrap_or_default();
            return Err(finish(&index, vec![Found { offset: at, key, message: e.message().trim().to_string() }]));
        }
    };
    let range = check_ranges(&scenario);
    if range.is_empty() {
        return Ok(scenario);
    }
    Err(finish(
        &index,
        range
            .into_iter()
            .map(|(key, message)| {
                let offset = find_value_span(doc.get_ref(), &key).map(|s| s.start);
                Found { offset, key, message }
            })
            .collect(),
    ))
}

/// The dotted key whose value holds byte `offset`.
fn key_of_offset(table: &DeTable, prefix: &str, offset: usize) -> Option<String> {
    for (k, v) in table.iter() {
        let path = if prefix.is_empty() { k.get_ref().to_string() } else { format!("{prefix}.{}", k.get_ref()) };
        if let DeValue::Table(t) = v.get_ref() {
            if let Some(p) = key_of_offset(t, &path, offset) {
                return Some(p);
            }
        }
        let span = v.span();
        if span.start <= offset && offset < span.end.max(span.start + 1) {
            return Some(path);
        }
    }
    None
}

fn walk(user: &DeTable, schema: &toml::Table, prefix: &str, out: &mut Vec<Found>) {
    for (k, v) in user.iter() {
        let key = k.get_ref().to_string();
        let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
        let at = Some(k.span().start);
        let uk = Kind::of_user(v.get_ref());
        let expected: Option<(Kind, Option<&toml::Value>)> = match schema.get(&key) {
            Some(s) => Some((Kind::of_schema(s), Some(s))),
            None => OPTIONAL_KEYS.iter().find(|(p, _)| *p == path).map(|(_, k)| (*k, None)),
        };
        match expected {
            None => {
                let mut known: Vec<&str> = schema.keys().map(|s| s.as_str()).collect();
                let dotted = format!("{prefix}.");
                known.extend(
                    OPTIONAL_KEYS
                        .iter()
                        .filter_map(|(p, _)| if prefix.is_empty() { Some(*p) } else { p.strip_prefix(dotted.as_str()) })
                        .filter(|r| !r.contains('.')),
                );
                out.push(Found {
                    key: path,
                    offset: at,
                    message: format!("unknown key (expected one of: {})", known.join(", ")),
                });
            }
            Some((Kind::Table, s)) => match (v.get_ref(), s) {
                (DeValue::Table(t), Some(toml::Value::Table(st))) => walk(t, st, &path, out),
                _ => out.push(Found { key: path, offset: at, message: format!("expected a table, got {}", uk.name()) }),
            },
            Some((kind, _)) => {
                if !kind.accepts(uk) {
                    out.push(Found {
                        key: path,
                        offset: Some(v.span().start),
                        message: format!("expected {}, got {}", kind.name(), uk.name()),
                    });
                }
            }
        }
    }
}

fn find_value_span(doc: &DeTable, path: &str) -> Option<std::ops::Range<usize>> {
    let mut table = doc;
    let parts: Vec<&str> = path.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        let (_, v): (&Spanned<_>, &Spanned<DeValue>) = table.iter().find(|(k, _)| k.get_ref().as_ref() == *part)?;
        if i + 1 == parts.len() {
            return Some(v.span());
        }
        match v.get_ref() {
            DeValue::Table(t) => table = t,
            _ => return Some(v.span()),
        }
    }
    None
}

/// Range checks on a typed scenario: every numeric key against its range in [`crate::limits`]
/// (the table there), and the checks that involve several keys.
// Long by design: a table: one range check per scenario key, in the file's order, so each key's rule is in one place.
pub fn check_ranges(s: &Scenario) -> Vec<(String, String)> {
    use crate::limits::{self as l, in_range};
    let mut p: Vec<(String, String)> = Vec::new();
    let range = |p: &mut Vec<(String, String)>, key: &str, v: f64, lo: f64, hi: f64, lo_open: bool| {
        if let Err(m) = in_range(v, lo, hi, lo_open) {
            p.push((key.into(), m));
        }
    };
    let inf = f64::INFINITY;
    let g_ok = (l::MIN_DOMAIN_M..=l::MAX_DOMAIN_M).contains(&s.domain.size_m);
    // relative ranges use the domain when it is valid, else the largest domain
    let g = if g_ok { s.domain.size_m } else { l::MAX_DOMAIN_M };
    range(&mut p, "time.dt_s", s.time.dt_s, 0.0, l::MAX_DT_S, true);
    range(&mut p, "time.duration_min", s.time.duration_min, 0.0, l::MAX_DURATION_MIN, true);
    range(&mut p, "time.snapshot_every_min", s.time.snapshot_every_min, 0.0, l::MAX_DURATION_MIN, true);
    range(&mut p, "domain.size_m", s.domain.size_m, l::MIN_DOMAIN_M, l::MAX_DOMAIN_M, false);
    if s.fire.omega_m.is_finite() && s.fire.omega_m > 0.0 && s.fire.omega_m < l::min_omega_m(g) {
        p.push((
            "fire.omega_m".into(),
            format!(
                "must be ≥ {} m (0.1 m, and 1/100000 of domain.size_m) so that fronts keep a bounded number of vertices (got {})",
                l::fmt(l::min_omega_m(g)),
                l::fmt(s.fire.omega_m)
            ),
        ));
    } else {
        range(&mut p, "fire.omega_m", s.fire.omega_m, 0.0, l::MAX_DOMAIN_M, true);
    }
    range(&mut p, "ignition.radius_m", s.ignition.radius_m, 0.0, g, true);
    range(&mut p, "uavs.speed_m_per_s", s.uavs.speed_m_per_s, 0.0, l::MAX_UAV_SPEED_M_PER_S, true);
    range(&mut p, "uavs.sensor_size_mm", s.uavs.sensor_size_mm, 0.0, l::MAX_OPTICS_MM, true);
    range(&mut p, "uavs.focal_length_mm", s.uavs.focal_length_mm, 0.0, l::MAX_OPTICS_MM, true);
    range(&mut p, "uavs.altitude_min_m", s.uavs.altitude_min_m, 0.0, l::MAX_ALTITUDE_M, true);
    range(&mut p, "uavs.altitude_max_m", s.uavs.altitude_max_m, 0.0, l::MAX_ALTITUDE_M, true);
    range(&mut p, "historical.factor_a", s.historical.factor_a, 0.0, l::MAX_FACTOR, true);
    range(&mut p, "historical.factor_b", s.historical.factor_b, 0.0, l::MAX_FACTOR, true);
    range(&mut p, "historical.factor_c", s.historical.factor_c, 0.0, l::MAX_FACTOR, true);
    let h = &s.historical;
    range(&mut p, "historical.d_log_std", h.d_log_std, 0.0, l::MAX_D_LOG_STD, false);
    if h.d_length_m.is_finite() && h.d_length_m > 0.0 && h.d_length_m < l::min_d_length_m(g) {
        p.push((
            "historical.d_length_m".into(),
            format!(
                "must be ≥ {} m (1 m, and 1/100 of domain.size_m) so that the tabulated field resolves it (got {})",
                l::fmt(l::min_d_length_m(g)),
                l::fmt(h.d_length_m)
            ),
        ));
    } else {
        range(&mut p, "historical.d_length_m", h.d_length_m, 0.0, l::MAX_D_LENGTH_M, true);
    }
    range(&mut p, "historical.d_dir_std_deg", h.d_dir_std_deg, 0.0, l::MAX_ANGLE_STD_DEG, false);
    range(&mut p, "historical.d_time_min", h.d_time_min, l::MIN_REDRAW_MIN, l::MAX_D_TIME_MIN, false);
    let fp = &s.fields.paper;
    range(&mut p, "fields.paper.ros_mean_max_m_per_min", fp.ros_mean_max_m_per_min, 0.0, l::MAX_ROS_M_PER_MIN, true);
    if let Some(m) = fp.ros_mean_m_per_min {
        range(&mut p, "fields.paper.ros_mean_m_per_min", m, 0.0, l::MAX_ROS_M_PER_MIN, true);
    }
    range(&mut p, "fields.paper.ros_rel_std", fp.ros_rel_std, 0.0, l::MAX_REL_STD, false);
    range(&mut p, "fields.paper.wind_speed_mean_m_per_s", fp.wind_speed_mean_m_per_s, 0.0, l::MAX_WIND_M_PER_S, false);
    range(&mut p, "fields.paper.wind_speed_std_m_per_s", fp.wind_speed_std_m_per_s, 0.0, l::MAX_WIND_M_PER_S, false);
    range(&mut p, "fields.paper.wind_dir_std_deg", fp.wind_dir_std_deg, 0.0, l::MAX_ANGLE_STD_DEG, false);
    let lattice_ok = fp.wind_lattice_m.is_finite() && fp.wind_lattice_m >= l::min_lattice_m(g);
    if fp.wind_lattice_m.is_finite() && fp.wind_lattice_m > 0.0 && !lattice_ok {
        p.push((
            "fields.paper.wind_lattice_m".into(),
            format!(
                "must be ≥ {} m (1 m, and 1/1000 of domain.size_m: at most 1000 × 1000 lattice cells) (got {})",
                l::fmt(l::min_lattice_m(g)),
                l::fmt(fp.wind_lattice_m)
            ),
        ));
    } else {
        range(&mut p, "fields.paper.wind_lattice_m", fp.wind_lattice_m, 0.0, 10.0 * l::MAX_DOMAIN_M, true);
    }
    range(&mut p, "fields.paper.wind_redraw_min", fp.wind_redraw_min, l::MIN_REDRAW_MIN, inf, false);
    if lattice_ok
        && fp.wind_redraw_min >= l::MIN_REDRAW_MIN
        && s.time.duration_min.is_finite()
        && s.time.duration_min <= l::MAX_DURATION_MIN
    {
        let n = l::lattice_nodes_per_axis(g, fp.wind_lattice_m);
        let periods = l::wind_periods(s.time.duration_min.max(0.0), fp.wind_redraw_min);
        let values = n * n * (periods + 1.0);
        if values > l::MAX_LATTICE_VALUES {
            p.push((
                "fields.paper.wind_redraw_min".into(),
                format!(
                    "{n}² wind lattice nodes × {periods} wind periods are {values:.3e} values, more than {:e}: \
                     choose a larger wind_redraw_min or wind_lattice_m",
                    l::MAX_LATTICE_VALUES
                ),
            ));
        }
    }
    for (key, v) in [("fields.paper.cuts_min", fp.cuts_min), ("fields.paper.cuts_max", fp.cuts_max)] {
        if v > l::MAX_CUTS {
            p.push((key.into(), format!("must be at most {} (got {v})", l::MAX_CUTS)));
        }
    }
    let fu = &s.fields.uniform;
    range(&mut p, "fields.uniform.ros_m_per_min", fu.ros_m_per_min, 0.0, l::MAX_ROS_M_PER_MIN, false);
    range(&mut p, "fields.uniform.wind_speed_m_per_s", fu.wind_speed_m_per_s, 0.0, l::MAX_WIND_M_PER_S, false);
    range(&mut p, "fields.uniform.wind_toward_deg", fu.wind_toward_deg, -l::MAX_ANGLE_DEG, l::MAX_ANGLE_DEG, false);
    let u = &s.uavs;
    range(&mut p, "uavs.first_deploy_min", u.first_deploy_min, 0.0, l::MAX_DURATION_MIN, false);
    range(&mut p, "uavs.deploy_interval_min", u.deploy_interval_min, 0.0, l::MAX_DURATION_MIN, false);
    range(&mut p, "uavs.wind_sense_radius_m", u.wind_sense_radius_m, 0.0, l::MAX_DOMAIN_M, false);
    range(&mut p, "uavs.noise_position_m", u.noise_position_m, 0.0, l::MAX_DOMAIN_M, false);
    range(&mut p, "uavs.noise_ros_rel", u.noise_ros_rel, 0.0, l::MAX_REL_STD, false);
    range(&mut p, "uavs.noise_wind_speed_m_per_s", u.noise_wind_speed_m_per_s, 0.0, l::MAX_WIND_M_PER_S, false);
    range(&mut p, "uavs.noise_wind_dir_deg", u.noise_wind_dir_deg, 0.0, l::MAX_ANGLE_STD_DEG, false);
    range(&mut p, "uavs.depot_x_m", u.depot_x_m, -l::MAX_DOMAIN_M, 2.0 * l::MAX_DOMAIN_M, false);
    range(&mut p, "uavs.depot_y_m", u.depot_y_m, -l::MAX_DOMAIN_M, 2.0 * l::MAX_DOMAIN_M, false);
    range(&mut p, "georef.origin_lat_deg", s.georef.origin_lat_deg, -85.0, 85.0, false);
    range(&mut p, "georef.origin_lon_deg", s.georef.origin_lon_deg, -180.0, 180.0, false);
    for (key, v) in [("ignition.x_m", s.ignition.x_m), ("ignition.y_m", s.ignition.y_m)] {
        if !v.is_finite() {
            p.push((key.into(), format!("must be a finite number (got {})", l::fmt(v))));
        }
    }
    range(&mut p, "fire.lb_max", s.fire.lb_max, 1.0, l::MAX_LB, false);
    if u.count > l::MAX_UAVS {
        p.push(("uavs.count".into(), format!("at most {} UAVs (got {})", l::MAX_UAVS, u.count)));
    }
    if !(s.fire.merge_fraction >= 0.0 && s.fire.merge_fraction < 0.5) {
        p.push((
            "fire.merge_fraction".into(),
            format!("must be in [0, 0.5) so merging never undoes eq. (4) splits (got {})", s.fire.merge_fraction),
        ));
    }
    if s.ignition.vertices < 3 {
        p.push(("ignition.vertices".into(), format!("must be at least 3 (got {})", s.ignition.vertices)));
    } else if s.ignition.vertices > l::MAX_IGNITION_VERTICES {
        p.push((
            "ignition.vertices".into(),
            format!("must be at most {} (got {})", l::MAX_IGNITION_VERTICES, s.ignition.vertices),
        ));
    }
    let r = s.ignition.radius_m;
    let inside = |x: f64, y: f64| x - r > 0.0 && y - r > 0.0 && x + r < g && y + r < g;
    if g_ok
        && s.ignition.x_m.is_finite()
        && s.ignition.y_m.is_finite()
        && r > 0.0
        && r <= g
        && !inside(s.ignition.x_m, s.ignition.y_m)
    {
        p.push((
            "ignition.x_m".into(),
            format!(
                "the ignition circle ({}, {}) r={} m must lie inside the domain [0, {}]²",
                l::fmt(s.ignition.x_m),
                l::fmt(s.ignition.y_m),
                l::fmt(r),
                l::fmt(g)
            ),
        ));
    }
    if fp.cuts_min > fp.cuts_max {
        p.push(("fields.paper.cuts_min".into(), format!("must be ≤ cuts_max ({} > {})", fp.cuts_min, fp.cuts_max)));
    }
    if u.altitude_min_m > u.altitude_max_m {
        p.push((
            "uavs.altitude_min_m".into(),
            format!("must be ≤ altitude_max_m ({} > {})", l::fmt(u.altitude_min_m), l::fmt(u.altitude_max_m)),
        ));
    }
    if let Err(m) = in_range(u.scaling, 1.0, l::MAX_SCALING, false) {
        p.push(("uavs.scaling".into(), format!("{m} (paper: s ≥ 1)")));
    }
    if crate::mission::Historical::parse(&s.historical.scenario).is_none() {
        p.push(("historical.scenario".into(), format!("must be A, B, C or D (got `{}`)", s.historical.scenario)));
    }
    if s.fields.kind == super::FieldKind::Raster && s.fields.raster.ros_path.is_none() {
        p.push(("fields.raster.ros_path".into(), "required when fields.kind = \"raster\"".into()));
    }
    let snap = s.time.snapshot_every_min;
    if snap.is_finite()
        && snap > 0.0
        && s.time.duration_min.is_finite()
        && s.time.duration_min / snap > l::MAX_SNAPSHOTS
    {
        p.push((
            "time.snapshot_every_min".into(),
            format!(
                "{} min every {} min are more than {} perimeter snapshots: choose a longer interval",
                l::fmt(s.time.duration_min),
                l::fmt(snap),
                l::fmt(l::MAX_SNAPSHOTS)
            ),
        ));
    }
    let (dt, dur) = (s.time.dt_s, s.time.duration_min);
    if dt.is_finite() && dur.is_finite() && dt > 0.0 && dur > 0.0 && dt <= l::MAX_DT_S && dur <= l::MAX_DURATION_MIN {
        if dt >= dur * 60.0 {
            p.push((
                "time.duration_min".into(),
                format!(
                    "must be longer than one time step (time.dt_s = {} s): {} min would run no step at all",
                    l::fmt(dt),
                    l::fmt(dur)
                ),
            ));
        } else if dur * 60.0 / dt > l::MAX_STEPS {
            p.push((
                "time.dt_s".into(),
                format!(
                    "{} min in steps of {} s are more than 10 million steps: choose a larger dt_s or a shorter duration",
                    l::fmt(dur),
                    l::fmt(dt)
                ),
            ));
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_round_trip() {
        let text = Scenario::paper().to_commented_toml();
        let s = parse_scenario(&text).expect("the printed paper scenario parses");
        assert_eq!(s, Scenario::paper());
    }

    #[test]
    fn all_problems_at_once_with_lines() {
        let text = "seed = 3\n[fire]\nomega_m = -5\nbogus = 1\n[time]\ndt_s = \"five\"\n[nope]\n";
        let e = parse_scenario(text).unwrap_err();
        let keys: Vec<&str> = e.iter().map(|p| p.key.as_str()).collect();
        assert!(keys.contains(&"fire.bogus") && keys.contains(&"time.dt_s") && keys.contains(&"nope"), "{e:?}");
        let bogus = e.iter().find(|p| p.key == "fire.bogus").unwrap();
        assert_eq!(bogus.line_col, Some((4, 1)));
    }

    #[test]
    fn historical_d_and_its_keys() {
        let s = parse_scenario("[historical]\nscenario = \"D\"\nd_log_std = 0.5\nd_time_min = 60\n").unwrap();
        assert_eq!((s.historical.scenario.as_str(), s.historical.d_log_std), ("D", 0.5));
        assert_eq!((s.historical.d_length_m, s.historical.d_time_min), (2000.0, 60.0));
        let text = "[historical]\nscenario = \"E\"\nd_log_std = -0.1\nd_length_m = 100\n\
                    d_dir_std_deg = nan\nd_time_min = 0\n";
        let e = parse_scenario(text).unwrap_err();
        for (key, line) in [
            ("historical.scenario", 2),
            ("historical.d_log_std", 3),
            ("historical.d_length_m", 4),
            ("historical.d_dir_std_deg", 5),
            ("historical.d_time_min", 6),
        ] {
            let p = e.iter().find(|p| p.key == key).unwrap_or_else(|| panic!("{key}: {e:?}"));
            assert_eq!(p.line_col.map(|l| l.0), Some(line), "{key}");
        }
        // ℓ ≥ domain / 100: 200 m is fine on a 20 km domain, 199 m is not
        let at = |l: f64| parse_scenario(&format!("[domain]\nsize_m = 20000\n[historical]\nd_length_m = {l}\n"));
        assert!(at(200.0).is_ok(), "{:?}", at(200.0));
        assert_eq!(at(199.0).unwrap_err()[0].key, "historical.d_length_m");
        let e = parse_scenario("[historical]\nd_bogus = 1\n").unwrap_err();
        assert_eq!(e[0].key, "historical.d_bogus");
    }

    #[test]
    fn historical_inputs_a_b_c_are_the_scaled_truth_and_d_varies() {
        use crate::mission::Historical;
        let s = Scenario::paper();
        let truth = s.true_inputs(3).unwrap();
        for (h, f) in [(Historical::A, 0.6), (Historical::B, 1.05), (Historical::C, 1.4)] {
            let got = s.historical_inputs(&truth, h, 3, 120.0);
            let want = truth.scaled(f);
            for &(x, y, t) in &[(10_000.0, 10_000.0, 0.0), (3_000.0, 21_000.0, 75.0)] {
                assert_eq!(got.sample(x, y, t), want.sample(x, y, t), "{h:?}");
            }
        }
        let d = s.historical_inputs(&truth, Historical::D, 3, 120.0);
        let (p, q) = (d.sample(10_000.0, 10_000.0, 50.0), truth.sample(10_000.0, 10_000.0, 50.0));
        assert_ne!(p.ros_m_per_min, q.ros_m_per_min);
        assert_ne!(p.wind_toward_rad, q.wind_toward_rad);
        let d2 = s.historical_inputs(&truth, Historical::D, 3, 200.0);
        assert_eq!(d2.sample(10_000.0, 10_000.0, 50.0), p, "the fields do not depend on the duration");
    }

    #[test]
    fn range_problems_name_their_line() {
        let text = "[fire]\nomega_m = nan\n[ignition]\nvertices = 0\n";
        let e = parse_scenario(text).unwrap_err();
        let om = e.iter().find(|p| p.key == "fire.omega_m").expect("omega");
        assert_eq!(om.line_col.map(|l| l.0), Some(2));
        assert!(e.iter().any(|p| p.key == "ignition.vertices"));
    }
}
