//! GeoJSON ignitions and barriers (RFC 7946): a FeatureCollection, a Feature or a bare geometry;
//! Point, MultiPoint, LineString, MultiLineString, Polygon (outer ring; holes dropped with a
//! notice), MultiPolygon and GeometryCollection. Positions are WGS84 longitude and latitude in
//! degrees, mapped to the landscape's metres by the caller's projection.
//!
//! GeometryCollections are walked with a work list, not recursion: nesting depth comes from the
//! file (serde_json refuses documents nested more than 128 deep before that).

use super::{check_xy, Builder, VectorFeatures};
use crate::error::Result;
use crate::math::Point;
use serde_json::Value;
use std::path::Path;

/// Read a GeoJSON file; `project` maps (longitude, latitude) in degrees to (x, y) in metres
/// (`|lon, lat| Ok((lon, lat))` keeps WGS84).
pub fn read_geojson(
    path: &Path,
    project: impl Fn(f64, f64) -> std::result::Result<(f64, f64), String>,
) -> Result<VectorFeatures> {
    // serde_json's tree takes up to ~20 bytes of memory per byte of text
    let bytes = super::read_bytes(path, crate::limits::MAX_VECTOR_BYTES, 20.0)?;
    parse(&bytes, &project).finish(path)
}

pub(crate) type Project<'a> = &'a dyn Fn(f64, f64) -> std::result::Result<(f64, f64), String>;

fn parse(bytes: &[u8], project: Project) -> Builder {
    match serde_json::from_slice::<Value>(bytes) {
        Ok(doc) => parse_value(&doc, project),
        Err(e) => {
            let mut b = Builder::new();
            b.problems.push(format!("not JSON: {e}"));
            b
        }
    }
}

/// Collect the features of a parsed GeoJSON document.
pub(crate) fn parse_value(doc: &Value, project: Project) -> Builder {
    let mut b = Builder::new();
    if doc.get("crs").is_some() {
        b.out.notices.push("the `crs` member is ignored: RFC 7946 GeoJSON is WGS84 longitude, latitude".into());
    }
    match doc.get("type").and_then(Value::as_str) {
        Some("FeatureCollection") => {
            let Some(features) = doc.get("features").and_then(Value::as_array) else {
                b.problems.push("FeatureCollection: expected a `features` array");
                return b;
            };
            for (i, f) in features.iter().enumerate() {
                if b.full() || !b.feature(&format!("features[{i}]")) {
                    break;
                }
                feature(&mut b, f, i as u32, &format!("features[{i}]"), project);
            }
        }
        Some("Feature") => {
            b.feature("feature");
            feature(&mut b, doc, 0, "feature", project)
        }
        Some(_) => {
            b.feature("geometry");
            geometry(&mut b, doc, 0, "geometry", project)
        }
        None => b.problems.push("expected a GeoJSON object with a `type` (FeatureCollection, Feature or a geometry)"),
    }
    b
}

fn feature(b: &mut Builder, f: &Value, fire: u32, place: &str, project: Project) {
    if f.get("type").and_then(Value::as_str) != Some("Feature") {
        b.problems.push(format!("{place}: expected an object of type `Feature`"));
        return;
    }
    if let Some(name) = f.get("properties").and_then(|p| p.get("name")).and_then(Value::as_str) {
        b.out.names.insert(fire, name.chars().take(256).collect());
    }
    match f.get("geometry") {
        None | Some(Value::Null) => b.out.notices.push(format!("{place}: no geometry, skipped")),
        Some(g) => geometry(b, g, fire, &format!("{place}.geometry"), project),
    }
}

/// One geometry and, for collections, everything inside it (a work list, no recursion).
fn geometry(b: &mut Builder, g: &Value, fire: u32, place: &str, project: Project) {
    let mut work: Vec<(&Value, String)> = vec![(g, place.to_string())];
    let mut holes = 0usize;
    while let Some((g, place)) = work.pop() {
        if b.full() {
            return;
        }
        let kind = g.get("type").and_then(Value::as_str).unwrap_or("");
        if kind == "GeometryCollection" {
            match g.get("geometries").and_then(Value::as_array) {
                Some(gs) => {
                    // reversed so they are read in file order
                    work.extend(gs.iter().enumerate().rev().map(|(k, g)| (g, format!("{place}.geometries[{k}]"))))
                }
                None => b.problems.push(format!("{place}: GeometryCollection without a `geometries` array")),
            }
            continue;
        }
        let Some(c) = g.get("coordinates") else {
            b.problems.push(format!("{place}: expected a geometry with `type` and `coordinates` (got type `{kind}`)"));
            continue;
        };
        let at = format!("{place}.coordinates");
        match kind {
            "Point" => {
                if let Some(p) = position(b, c, &at, project) {
                    b.point(fire, p)
                }
            }
            "MultiPoint" => {
                for p in positions(b, c, &at, project).unwrap_or_default() {
                    b.point(fire, p);
                }
            }
            "LineString" => {
                if let Some(l) = positions(b, c, &at, project) {
                    b.line(fire, l, &at);
                }
            }
            "MultiLineString" => {
                for (k, l) in array(b, c, &at).iter().enumerate() {
                    let at = format!("{at}[{k}]");
                    if let Some(l) = positions(b, l, &at, project) {
                        b.line(fire, l, &at);
                    }
                }
            }
            "Polygon" => holes += polygon(b, c, fire, &at, project),
            "MultiPolygon" => {
                for (k, p) in array(b, c, &at).iter().enumerate() {
                    holes += polygon(b, p, fire, &format!("{at}[{k}]"), project);
                }
            }
            _ => b.problems.push(format!(
                "{place}: unknown geometry type `{}` (expected Point, MultiPoint, LineString, MultiLineString, Polygon, \
                 MultiPolygon or GeometryCollection)",
                crate::text_input::clip(kind)
            )),
        }
    }
    if holes > 0 {
        b.out.notices.push(format!("{place}: {holes} polygon hole(s) ignored (only outer rings are read)"));
    }
}

/// The outer ring of a polygon; returns the number of holes dropped.
fn polygon(b: &mut Builder, c: &Value, fire: u32, at: &str, project: Project) -> usize {
    let rings = array(b, c, at);
    match rings.first() {
        None => {
            b.problems.push(format!("{at}: a polygon needs an outer ring"));
            0
        }
        Some(outer) => {
            let at0 = format!("{at}[0]");
            if let Some(r) = positions(b, outer, &at0, project) {
                b.ring(fire, r, &at0);
            }
            rings.len() - 1
        }
    }
}

fn array<'a>(b: &mut Builder, c: &'a Value, at: &str) -> &'a [Value] {
    match c.as_array() {
        Some(a) => a,
        None => {
            b.problems.push(format!("{at}: expected an array"));
            &[]
        }
    }
}

/// An array of positions, within the vertex cap.
fn positions(b: &mut Builder, c: &Value, at: &str, project: Project) -> Option<Vec<Point>> {
    let list = c.as_array().or_else(|| {
        b.problems.push(format!("{at}: expected an array of positions"));
        None
    })?;
    if !b.vertices(list.len(), at) {
        return None;
    }
    let mut out = Vec::with_capacity(list.len());
    for (k, p) in list.iter().enumerate() {
        out.push(position(b, p, &format!("{at}[{k}]"), project)?);
    }
    Some(out)
}

/// One position `[lon, lat(, altitude)]`, projected.
fn position(b: &mut Builder, c: &Value, at: &str, project: Project) -> Option<Point> {
    let nums: Option<Vec<f64>> = c.as_array().and_then(|a| a.iter().take(3).map(Value::as_f64).collect());
    let Some([lon, lat, ..]) = nums.as_deref() else {
        b.problems.push(format!("{at}: expected a position [longitude, latitude]"));
        return None;
    };
    let (lon, lat) = (*lon, *lat);
    if !(lon.abs() <= 180.0 && lat.abs() <= 90.0) {
        b.problems.push(format!(
            "{at}: ({}, {}) is no WGS84 longitude, latitude (degrees, within ±180 and ±90): RFC 7946 GeoJSON is WGS84",
            crate::limits::fmt(lon),
            crate::limits::fmt(lat)
        ));
        return None;
    }
    match project(lon, lat).and_then(|(x, y)| check_xy(x, y)) {
        Ok(p) => Some(p),
        Err(m) => {
            b.problems.push(format!("{at}: cannot map ({lon}, {lat}) to the landscape: {m}"));
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    /// A simple stand-in projection: 100 km per degree.
    fn plane(lon: f64, lat: f64) -> std::result::Result<(f64, f64), String> {
        Ok((lon * 1e5, lat * 1e5))
    }

    fn read(text: &str) -> std::result::Result<VectorFeatures, String> {
        parse(text.as_bytes(), &plane).finish(Path::new("ign.geojson")).map_err(|e| e.to_string())
    }

    #[test]
    fn every_geometry_kind() {
        let t = r#"{"type":"FeatureCollection","features":[
          {"type":"Feature","properties":{"name":"camp"},"geometry":{"type":"Point","coordinates":[1,2]}},
          {"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[
             [[0,0],[0,1],[1,1],[1,0],[0,0]], [[0.2,0.2],[0.4,0.2],[0.4,0.4],[0.2,0.2]]]}},
          {"type":"Feature","properties":null,"geometry":{"type":"GeometryCollection","geometries":[
             {"type":"MultiPoint","coordinates":[[3,3],[4,4,100]]},
             {"type":"LineString","coordinates":[[0,0],[1,0]]},
             {"type":"GeometryCollection","geometries":[{"type":"MultiLineString","coordinates":[[[0,0],[0,1]]]}]},
             {"type":"MultiPolygon","coordinates":[[[[5,5],[6,5],[6,6],[5,5]]]]}]}},
          {"type":"Feature","geometry":null}
        ]}"#;
        let v = read(t).unwrap();
        assert_eq!(v.points, vec![(0, pt(1e5, 2e5)), (2, pt(3e5, 3e5)), (2, pt(4e5, 4e5))]);
        assert_eq!(v.rings.len(), 2);
        assert_eq!(v.rings[0].0, 1);
        assert_eq!(v.rings[0].1.len(), 4);
        assert!(crate::geometry::ring::is_ccw(&v.rings[0].1));
        assert_eq!(v.rings[1].0, 2);
        assert_eq!(v.lines.len(), 2);
        assert_eq!(v.line_fires, vec![2, 2]);
        assert_eq!(v.names.get(&0).map(String::as_str), Some("camp"));
        assert!(v.notices.iter().any(|n| n.contains("1 polygon hole(s) ignored")), "{:?}", v.notices);
        assert!(v.notices.iter().any(|n| n.contains("features[3]: no geometry")), "{:?}", v.notices);
        // a bare geometry and a single feature
        assert_eq!(read(r#"{"type":"Point","coordinates":[0.5,0.5]}"#).unwrap().points.len(), 1);
        let f = r#"{"type":"Feature","properties":{"name":"a"},"geometry":{"type":"Point","coordinates":[0,0]}}"#;
        assert_eq!(read(f).unwrap().names[&0], "a");
    }

    #[test]
    fn broken_files_name_the_feature() {
        for (t, want) in [
            ("{", "not JSON"),
            ("[]", "expected a GeoJSON object"),
            (r#"{"type":"FeatureCollection"}"#, "expected a `features` array"),
            (
                r#"{"type":"Point","coordinates":[500000,4000000]}"#,
                "geometry.coordinates: (500000, 4000000) is no WGS84",
            ),
            (r#"{"type":"Point","coordinates":["a",1]}"#, "expected a position"),
            (r#"{"type":"Circle","coordinates":[0,0]}"#, "unknown geometry type `Circle`"),
            (
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"type":"Point","coordinates":[0,0]}},
                   {"type":"Feature","geometry":{"type":"Polygon","coordinates":[[[0,0],[1,1],[0,0]]]}}]}"#,
                "features[1].geometry.coordinates[0]: a ring needs at least 3 distinct vertices",
            ),
            (r#"{"type":"LineString","coordinates":[[0,0]]}"#, "a line needs at least 2"),
            (r#"{"type":"Polygon","coordinates":[]}"#, "a polygon needs an outer ring"),
        ] {
            let e = read(t).unwrap_err();
            assert!(e.starts_with("ign.geojson:") && e.contains(want), "{t}: {e}");
        }
        // a projection that fails names the position
        let e = parse(br#"{"type":"Point","coordinates":[1,2]}"#, &|_, _| Err("no CRS".into()))
            .finish(Path::new("x"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("geometry.coordinates: cannot map (1, 2) to the landscape: no CRS"), "{e}");
    }

    #[test]
    fn deep_nesting_is_refused_without_overflow() {
        let depth = 100_000;
        let t = format!("{}{}", "[".repeat(depth), "]".repeat(depth));
        assert!(read(&t).unwrap_err().contains("not JSON"));
        let mut g = String::from(r#"{"type":"Point","coordinates":[0,0]}"#);
        for _ in 0..50 {
            g = format!(r#"{{"type":"GeometryCollection","geometries":[{g}]}}"#);
        }
        assert_eq!(read(&g).unwrap().points.len(), 1);
    }
}
