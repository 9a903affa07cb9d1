//! Observations of a fire for `forecast --observe FILE`: a GeoJSON FeatureCollection (RFC 7946,
//! WGS84) whose features each carry `properties.t_min` (minutes since ignition, the forecast's
//! clock) and a geometry: a Polygon or MultiPolygon is an observed perimeter (outer rings; holes
//! are dropped with a notice), a Point or MultiPoint holds hotspot detections. The geometry is
//! read by the ignition reader ([`super::geojson`]), so its caps and coordinate checks hold.
//! Observations come back sorted by time (file order among equal times); the perimeters of one
//! time (several features, or a MultiPolygon) are one observation: the fire as mapped then.

use super::geojson::{parse_value, Project};
use crate::assimilation::observed::{Observed, TimedObservation};
use crate::error::Result;
use crate::text_input::invalid;
use serde_json::Value;
use std::path::Path;

/// Read an observation file; `project` maps (longitude, latitude) in degrees to the forecast's
/// metres. Returns the observations and one-line notices.
pub fn read_observations_geojson(
    path: &Path,
    project: impl Fn(f64, f64) -> std::result::Result<(f64, f64), String>,
) -> Result<(Vec<TimedObservation>, Vec<String>)> {
    let bytes = super::read_bytes(path, crate::limits::MAX_VECTOR_BYTES, 20.0)?;
    parse_observations(&bytes, &project, path)
}

fn parse_observations(bytes: &[u8], project: Project, path: &Path) -> Result<(Vec<TimedObservation>, Vec<String>)> {
    let expected = "expected a GeoJSON FeatureCollection of Polygon/MultiPolygon (observed perimeter) or \
                    Point/MultiPoint (hotspots) features, each with a `t_min` property (minutes since ignition)";
    let doc: Value = serde_json::from_slice(bytes).map_err(|e| invalid(path, format!("not JSON ({e}): {expected}")))?;
    let features = match (doc.get("type").and_then(Value::as_str), doc.get("features").and_then(Value::as_array)) {
        (Some("FeatureCollection"), Some(f)) if !f.is_empty() => f,
        _ => return Err(invalid(path, expected)),
    };
    if features.len() > crate::limits::MAX_OBSERVATIONS {
        return Err(invalid(path, format!("more than {} observations", crate::limits::MAX_OBSERVATIONS)));
    }
    let mut times = Vec::with_capacity(features.len());
    let mut problems = Vec::new();
    for (i, f) in features.iter().enumerate() {
        let t = f.get("properties").and_then(|p| p.get("t_min")).and_then(Value::as_f64);
        match t {
            Some(t) if t.is_finite() && (0.0..=crate::limits::MAX_DURATION_MIN).contains(&t) => times.push(t),
            _ => problems.push(format!(
                "features[{i}].properties.t_min: expected minutes since ignition, a number in [0, {}]",
                crate::limits::MAX_DURATION_MIN
            )),
        }
        match f.get("geometry").and_then(|g| g.get("type")).and_then(Value::as_str) {
            Some("Polygon" | "MultiPolygon" | "Point" | "MultiPoint") => {}
            Some(k) => problems.push(format!(
                "features[{i}].geometry: `{}` is not an observation (expected Polygon or MultiPolygon for a \
                 perimeter, Point or MultiPoint for hotspots)",
                crate::text_input::clip(k)
            )),
            None => problems.push(format!("features[{i}]: expected a geometry")),
        }
        if problems.len() >= 20 {
            break;
        }
    }
    if !problems.is_empty() {
        return Err(crate::error::Error::Invalid { path: path.display().to_string(), problems });
    }
    let b = parse_value(&doc, project);
    b.problems.into_result(path)?;
    let v = b.out;
    let mut obs: Vec<Option<Observed>> = vec![None; features.len()];
    for (fire, r) in &v.rings {
        match obs.get_mut(*fire as usize) {
            Some(Some(Observed::Perimeters(rs))) => rs.push(r.clone()),
            Some(o @ None) => *o = Some(Observed::Perimeters(vec![r.clone()])),
            _ => {}
        }
    }
    for (fire, p) in &v.points {
        if let Some(o) = obs.get_mut(*fire as usize) {
            match o {
                Some(Observed::Hotspots(ps)) => ps.push(*p),
                None => *o = Some(Observed::Hotspots(vec![*p])),
                Some(Observed::Perimeters(_)) => {}
            }
        }
    }
    let mut out = Vec::with_capacity(obs.len());
    for (i, (o, t)) in obs.into_iter().zip(times).enumerate() {
        match o {
            Some(what) => out.push(TimedObservation { t_min: t, what, feature: i }),
            None => return Err(invalid(path, format!("features[{i}].geometry: no usable coordinates"))),
        }
    }
    out.sort_by(|a, b| a.t_min.total_cmp(&b.t_min).then(a.feature.cmp(&b.feature)));
    // the perimeters of one time are one observation (the first feature names it)
    let mut merged: Vec<TimedObservation> = Vec::with_capacity(out.len());
    for o in out {
        match (merged.last_mut(), o.what) {
            (Some(TimedObservation { t_min, what: Observed::Perimeters(rs), .. }), Observed::Perimeters(more))
                if *t_min == o.t_min =>
            {
                rs.extend(more)
            }
            (_, what) => merged.push(TimedObservation { what, ..o }),
        }
    }
    Ok((merged, v.notices))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    fn plane(lon: f64, lat: f64) -> std::result::Result<(f64, f64), String> {
        Ok((lon * 1e5, lat * 1e5))
    }

    fn read(text: &str) -> std::result::Result<(Vec<TimedObservation>, Vec<String>), String> {
        parse_observations(text.as_bytes(), &plane, Path::new("o.geojson")).map_err(|e| e.to_string())
    }

    #[test]
    fn perimeters_and_hotspots_sorted_by_time() {
        let t = r#"{"type":"FeatureCollection","features":[
          {"type":"Feature","properties":{"t_min":50},"geometry":{"type":"MultiPoint","coordinates":[[1,2],[2,2]]}},
          {"type":"Feature","properties":{"t_min":40},"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,1],[0,1],[0,0]]]}}
        ]}"#;
        let (o, _) = read(t).unwrap();
        assert_eq!(o.len(), 2);
        assert_eq!((o[0].t_min, o[0].feature), (40.0, 1));
        match &o[0].what {
            Observed::Perimeters(r) => assert_eq!((r.len(), r[0].len()), (1, 4)),
            w => panic!("{w:?}"),
        }
        assert_eq!(o[1].what, Observed::Hotspots(vec![pt(1e5, 2e5), pt(2e5, 2e5)]));
    }

    proptest::proptest! {
        /// A good file cut and spliced with JSON-ish fragments: an error or observations that
        /// hold what the forecast needs, never a panic.
        #[test]
        fn spliced_files_never_panic(cut in 0usize..400, len in 0usize..60, insert in "[\\[\\]{}:,\"a-zA-Z0-9._e+-]{0,24}") {
            let good = r#"{"type":"FeatureCollection","features":[
              {"type":"Feature","properties":{"t_min":50},"geometry":{"type":"MultiPoint","coordinates":[[1,2],[2,2]]}},
              {"type":"Feature","properties":{"t_min":40.5},"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,1],[0,1],[0,0]]]}}
            ]}"#;
            let a = cut.min(good.len());
            let b = (a + len).min(good.len());
            let (a, b) = (floor(good, a), floor(good, b));
            let text = format!("{}{}{}", &good[..a], insert, &good[b..]);
            if let Ok((obs, _)) = read(&text) {
                for o in &obs {
                    proptest::prop_assert!(o.t_min.is_finite() && o.t_min >= 0.0);
                    match &o.what {
                        Observed::Perimeters(rs) => {
                            proptest::prop_assert!(!rs.is_empty() && rs.iter().all(|r| r.len() >= 3))
                        }
                        Observed::Hotspots(p) => proptest::prop_assert!(!p.is_empty()),
                    }
                }
            }
        }
    }

    fn floor(s: &str, mut i: usize) -> usize {
        while !s.is_char_boundary(i) {
            i -= 1;
        }
        i
    }

    #[test]
    fn bad_files_name_the_feature_and_what_was_expected() {
        let cases = [
            ("[]", "FeatureCollection"),
            (r#"{"type":"FeatureCollection","features":[]}"#, "FeatureCollection"),
            (
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":{"type":"Point","coordinates":[1,2]}}]}"#,
                "features[0].properties.t_min",
            ),
            (
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"t_min":-3},"geometry":{"type":"Point","coordinates":[1,2]}}]}"#,
                "features[0].properties.t_min",
            ),
            (
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"t_min":3},"geometry":{"type":"LineString","coordinates":[[1,2],[3,4]]}}]}"#,
                "features[0].geometry",
            ),
            (
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"t_min":3},"geometry":{"type":"Point","coordinates":[1e999,2]}}]}"#,
                "o.geojson",
            ),
        ];
        for (text, want) in cases {
            let e = read(text).unwrap_err();
            assert!(e.contains(want) && e.contains("o.geojson"), "{text}: {e}");
        }
    }
}
