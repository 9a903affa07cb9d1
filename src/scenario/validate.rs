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

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
    (line, col)
}

/// Parse a scenario; on failure return every problem found.
pub fn parse_scenario(text: &str) -> Result<Scenario, Vec<Problem>> {
    let doc = match DeTable::parse(text) {
        Ok(d) => d,
        Err(e) => {
            return Err(vec![Problem {
                key: String::new(),
                line_col: e.span().map(|s| line_col(text, s.start)),
                message: format!("invalid TOML: {}", e.message().trim()),
            }])
        }
    };
    let schema = toml::Value::try_from(Scenario::default()).expect("defaults serialise");
    let mut problems = Vec::new();
    walk(text, doc.get_ref(), schema.as_table().expect("table"), "", &mut problems);
    if !problems.is_empty() {
        return Err(problems);
    }
    let scenario: Scenario = match toml::from_str(text) {
        Ok(s) => s,
        Err(e) => {
            return Err(vec![Problem {
                key: String::new(),
                line_col: e.span().map(|s| line_col(text, s.start)),
                message: e.message().trim().to_string(),
            }])
        }
    };
    let range = check_ranges(&scenario);
    if range.is_empty() {
        return Ok(scenario);
    }
    Err(range
        .into_iter()
        .map(|(key, message)| {
            let line_col = find_value_span(doc.get_ref(), &key).map(|s| line_col(text, s.start));
            Problem { key, line_col, message }
        })
        .collect())
}

fn walk(text: &str, user: &DeTable, schema: &toml::Table, prefix: &str, out: &mut Vec<Problem>) {
    for (k, v) in user.iter() {
        let key = k.get_ref().to_string();
        let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
        let at = Some(line_col(text, k.span().start));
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
                out.push(Problem {
                    key: path,
                    line_col: at,
                    message: format!("unknown key (expected one of: {})", known.join(", ")),
                });
            }
            Some((Kind::Table, s)) => match (v.get_ref(), s) {
                (DeValue::Table(t), Some(toml::Value::Table(st))) => walk(text, t, st, &path, out),
                _ => out.push(Problem {
                    key: path,
                    line_col: at,
                    message: format!("expected a table, got {}", uk.name()),
                }),
            },
            Some((kind, _)) => {
                if !kind.accepts(uk) {
                    out.push(Problem {
                        key: path,
                        line_col: Some(line_col(text, v.span().start)),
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

/// Range checks on a typed scenario.
pub fn check_ranges(s: &Scenario) -> Vec<(String, String)> {
    let mut p: Vec<(String, String)> = Vec::new();
    let mut positive = |key: &str, v: f64| {
        if !(v > 0.0 && v.is_finite()) {
            p.push((key.into(), format!("must be a finite number > 0 (got {v})")));
        }
    };
    positive("time.dt_s", s.time.dt_s);
    positive("time.duration_min", s.time.duration_min);
    positive("time.snapshot_every_min", s.time.snapshot_every_min);
    positive("domain.size_m", s.domain.size_m);
    positive("fire.omega_m", s.fire.omega_m);
    positive("ignition.radius_m", s.ignition.radius_m);
    positive("uavs.speed_m_per_s", s.uavs.speed_m_per_s);
    positive("uavs.sensor_size_mm", s.uavs.sensor_size_mm);
    positive("uavs.focal_length_mm", s.uavs.focal_length_mm);
    positive("uavs.altitude_min_m", s.uavs.altitude_min_m);
    positive("uavs.altitude_max_m", s.uavs.altitude_max_m);
    positive("historical.factor_a", s.historical.factor_a);
    positive("historical.factor_b", s.historical.factor_b);
    positive("historical.factor_c", s.historical.factor_c);
    positive("fields.paper.ros_mean_max_m_per_min", s.fields.paper.ros_mean_max_m_per_min);
    positive("fields.paper.wind_lattice_m", s.fields.paper.wind_lattice_m);
    positive("fields.paper.wind_redraw_min", s.fields.paper.wind_redraw_min);
    let mut non_negative = |key: &str, v: f64| {
        if !(v >= 0.0 && v.is_finite()) {
            p.push((key.into(), format!("must be a finite number ≥ 0 (got {v})")));
        }
    };
    non_negative("fields.paper.ros_rel_std", s.fields.paper.ros_rel_std);
    non_negative("fields.paper.wind_speed_mean_m_per_s", s.fields.paper.wind_speed_mean_m_per_s);
    non_negative("fields.paper.wind_speed_std_m_per_s", s.fields.paper.wind_speed_std_m_per_s);
    non_negative("fields.paper.wind_dir_std_deg", s.fields.paper.wind_dir_std_deg);
    non_negative("fields.uniform.ros_m_per_min", s.fields.uniform.ros_m_per_min);
    non_negative("fields.uniform.wind_speed_m_per_s", s.fields.uniform.wind_speed_m_per_s);
    non_negative("uavs.first_deploy_min", s.uavs.first_deploy_min);
    non_negative("uavs.deploy_interval_min", s.uavs.deploy_interval_min);
    non_negative("uavs.wind_sense_radius_m", s.uavs.wind_sense_radius_m);
    non_negative("uavs.noise_position_m", s.uavs.noise_position_m);
    non_negative("uavs.noise_ros_rel", s.uavs.noise_ros_rel);
    non_negative("uavs.noise_wind_speed_m_per_s", s.uavs.noise_wind_speed_m_per_s);
    non_negative("uavs.noise_wind_dir_deg", s.uavs.noise_wind_dir_deg);
    let mut finite = |key: &str, v: f64| {
        if !v.is_finite() {
            p.push((key.into(), format!("must be a finite number (got {v})")));
        }
    };
    finite("georef.origin_lat_deg", s.georef.origin_lat_deg);
    finite("georef.origin_lon_deg", s.georef.origin_lon_deg);
    finite("fields.uniform.wind_toward_deg", s.fields.uniform.wind_toward_deg);
    finite("ignition.x_m", s.ignition.x_m);
    finite("ignition.y_m", s.ignition.y_m);
    finite("uavs.depot_x_m", s.uavs.depot_x_m);
    finite("uavs.depot_y_m", s.uavs.depot_y_m);
    if let Some(m) = s.fields.paper.ros_mean_m_per_min {
        if !(m > 0.0 && m.is_finite()) {
            p.push(("fields.paper.ros_mean_m_per_min".into(), format!("must be a finite number > 0 (got {m})")));
        }
    }
    if !(s.georef.origin_lat_deg.abs() <= 85.0) {
        p.push(("georef.origin_lat_deg".into(), format!("must be within ±85° (got {})", s.georef.origin_lat_deg)));
    }
    if !(s.georef.origin_lon_deg.abs() <= 180.0) {
        p.push(("georef.origin_lon_deg".into(), format!("must be within ±180° (got {})", s.georef.origin_lon_deg)));
    }
    if !(s.fire.merge_fraction >= 0.0 && s.fire.merge_fraction < 0.5) {
        p.push((
            "fire.merge_fraction".into(),
            format!("must be in [0, 0.5) so merging never undoes eq. (4) splits (got {})", s.fire.merge_fraction),
        ));
    }
    if !(s.fire.lb_max >= 1.0 && s.fire.lb_max.is_finite()) {
        p.push(("fire.lb_max".into(), format!("must be a finite number ≥ 1 (got {})", s.fire.lb_max)));
    }
    if s.ignition.vertices < 3 {
        p.push(("ignition.vertices".into(), format!("must be at least 3 (got {})", s.ignition.vertices)));
    }
    let g = s.domain.size_m;
    let r = s.ignition.radius_m;
    let inside = |x: f64, y: f64| x - r > 0.0 && y - r > 0.0 && x + r < g && y + r < g;
    if s.ignition.x_m.is_finite()
        && s.ignition.y_m.is_finite()
        && g > 0.0
        && r > 0.0
        && !inside(s.ignition.x_m, s.ignition.y_m)
    {
        p.push((
            "ignition.x_m".into(),
            format!(
                "the ignition circle ({}, {}) r={r} m must lie inside the domain [0, {g}]²",
                s.ignition.x_m, s.ignition.y_m
            ),
        ));
    }
    if s.fields.paper.cuts_min > s.fields.paper.cuts_max {
        p.push((
            "fields.paper.cuts_min".into(),
            format!("must be ≤ cuts_max ({} > {})", s.fields.paper.cuts_min, s.fields.paper.cuts_max),
        ));
    }
    if s.uavs.altitude_min_m > s.uavs.altitude_max_m {
        p.push((
            "uavs.altitude_min_m".into(),
            format!("must be ≤ altitude_max_m ({} > {})", s.uavs.altitude_min_m, s.uavs.altitude_max_m),
        ));
    }
    if s.uavs.scaling < 1.0 || !s.uavs.scaling.is_finite() {
        p.push(("uavs.scaling".into(), format!("must be a finite number ≥ 1 (paper: s ≥ 1) (got {})", s.uavs.scaling)));
    }
    if s.historical.factor(&s.historical.scenario).is_none() {
        p.push(("historical.scenario".into(), format!("must be A, B or C (got `{}`)", s.historical.scenario)));
    }
    if s.fields.kind == super::FieldKind::Raster && s.fields.raster.ros_path.is_none() {
        p.push(("fields.raster.ros_path".into(), "required when fields.kind = \"raster\"".into()));
    }
    if s.time.dt_s.is_finite()
        && s.time.duration_min.is_finite()
        && s.time.dt_s > 0.0
        && s.time.duration_min * 60.0 / s.time.dt_s > 10_000_000.0
    {
        p.push(("time.dt_s".into(), "more than 10 million steps: choose a larger dt_s or a shorter duration".into()));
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
    fn range_problems_name_their_line() {
        let text = "[fire]\nomega_m = nan\n[ignition]\nvertices = 0\n";
        let e = parse_scenario(text).unwrap_err();
        let om = e.iter().find(|p| p.key == "fire.omega_m").expect("omega");
        assert_eq!(om.line_col.map(|l| l.0), Some(2));
        assert!(e.iter().any(|p| p.key == "ignition.vertices"));
    }
}
