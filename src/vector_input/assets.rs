//! Assets a forecast reports on (towns, roads, power lines): a GeoJSON FeatureCollection (RFC
//! 7946, WGS84) of Point, MultiPoint, LineString, MultiLineString, Polygon or MultiPolygon
//! features, one asset per feature in file order, all its parts together. Its name is the
//! feature's `name` property, else `asset N` (N its index from 1). Polygon holes are dropped
//! with a notice (an asset is reached when the fire touches its outer ring or anything inside).
//!
//! The geometry is read by the ignition and barrier reader ([`super::geojson`]), so the same caps
//! and coordinate checks hold; this file adds what an asset list needs on top: a
//! FeatureCollection, at least one feature, every feature with a geometry of one of those kinds.

use super::geojson::{parse_value, Project};
use crate::ensemble::assets::{Asset, AssetShape};
use crate::error::Result;
use crate::text_input::invalid;
use serde_json::Value;
use std::path::Path;

/// The kinds of geometry an asset may have.
const KINDS: [&str; 6] = ["Point", "MultiPoint", "LineString", "MultiLineString", "Polygon", "MultiPolygon"];

/// Read an asset file; `project` maps (longitude, latitude) in degrees to the forecast's metres.
/// Returns the assets and one-line notices (what was dropped).
pub fn read_assets_geojson(
    path: &Path,
    project: impl Fn(f64, f64) -> std::result::Result<(f64, f64), String>,
) -> Result<(Vec<Asset>, Vec<String>)> {
    let bytes = super::read_bytes(path, crate::limits::MAX_VECTOR_BYTES, 20.0)?;
    parse_assets(&bytes, &project, path)
}

fn parse_assets(bytes: &[u8], project: Project, path: &Path) -> Result<(Vec<Asset>, Vec<String>)> {
    let expected = "expected a GeoJSON FeatureCollection of Point, MultiPoint, LineString, MultiLineString, \
                    Polygon or MultiPolygon features";
    let doc: Value = serde_json::from_slice(bytes).map_err(|e| invalid(path, format!("not JSON ({e}): {expected}")))?;
    if doc.get("type").and_then(Value::as_str) != Some("FeatureCollection") {
        return Err(invalid(path, expected));
    }
    let Some(features) = doc.get("features").and_then(Value::as_array) else {
        return Err(invalid(path, "FeatureCollection: expected a `features` array"));
    };
    if features.is_empty() {
        return Err(invalid(path, format!("the FeatureCollection has no features ({expected})")));
    }
    if features.len() > crate::limits::MAX_VECTOR_FEATURES {
        return Err(invalid(path, format!("more than {} features", crate::limits::MAX_VECTOR_FEATURES)));
    }
    let mut kinds = Vec::with_capacity(features.len());
    let mut problems = Vec::new();
    for (i, f) in features.iter().enumerate() {
        let kind = f.get("geometry").and_then(|g| g.get("type")).and_then(Value::as_str);
        match kind {
            _ if f.get("type").and_then(Value::as_str) != Some("Feature") => {
                problems.push(format!("features[{i}]: expected an object of type `Feature`"))
            }
            Some(k) if KINDS.contains(&k) => kinds.push(k),
            Some(k) => problems.push(format!(
                "features[{i}].geometry: geometry type `{}` is not supported for an asset (expected {})",
                crate::text_input::clip(k),
                KINDS.join(", ")
            )),
            None => problems.push(format!("features[{i}]: expected a geometry (an asset needs one)")),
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
    let mut shapes: Vec<AssetShape> = kinds
        .iter()
        .map(|k| match *k {
            "Point" | "MultiPoint" => AssetShape::Points(Vec::new()),
            "LineString" | "MultiLineString" => AssetShape::Lines(Vec::new()),
            _ => AssetShape::Polygons(Vec::new()),
        })
        .collect();
    for (fire, p) in &v.points {
        if let Some(AssetShape::Points(ps)) = shapes.get_mut(*fire as usize) {
            ps.push(*p);
        }
    }
    for (fire, l) in v.line_fires.iter().zip(&v.lines) {
        if let Some(AssetShape::Lines(ls)) = shapes.get_mut(*fire as usize) {
            ls.push(l.clone());
        }
    }
    for (fire, r) in &v.rings {
        if let Some(AssetShape::Polygons(rs)) = shapes.get_mut(*fire as usize) {
            rs.push(r.clone());
        }
    }
    let mut assets = Vec::with_capacity(shapes.len());
    for (i, shape) in shapes.into_iter().enumerate() {
        if shape.is_empty() {
            // e.g. a MultiPoint with no positions
            return Err(invalid(path, format!("features[{i}].geometry: no coordinates (an asset needs a place)")));
        }
        let name = v.names.get(&(i as u32)).cloned().unwrap_or_else(|| format!("asset {}", i + 1));
        assets.push(Asset { name, shape });
    }
    Ok((assets, v.notices))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    fn plane(lon: f64, lat: f64) -> std::result::Result<(f64, f64), String> {
        Ok((lon * 1e5, lat * 1e5))
    }

    fn read(text: &str) -> std::result::Result<(Vec<Asset>, Vec<String>), String> {
        parse_assets(text.as_bytes(), &plane, Path::new("a.geojson")).map_err(|e| e.to_string())
    }

    #[test]
    fn one_asset_per_feature_in_file_order() {
        let t = r#"{"type":"FeatureCollection","features":[
          {"type":"Feature","properties":{"name":"town"},"geometry":{"type":"Point","coordinates":[1,2]}},
          {"type":"Feature","properties":{},"geometry":{"type":"MultiLineString","coordinates":[
             [[0,0],[1,0]], [[0,1],[1,1],[2,1]]]}},
          {"type":"Feature","properties":{"name":"farms"},"geometry":{"type":"MultiPolygon","coordinates":[
             [[[0,0],[0,1],[1,1],[1,0],[0,0]], [[0.2,0.2],[0.4,0.2],[0.4,0.4],[0.2,0.2]]],
             [[[5,5],[6,5],[6,6],[5,5]]]]}},
          {"type":"Feature","properties":{"name":7},"geometry":{"type":"MultiPoint","coordinates":[[3,3],[4,4]]}}
        ]}"#;
        let (a, notices) = read(t).unwrap();
        assert_eq!(a.len(), 4);
        assert_eq!(a[0].name, "town");
        assert_eq!(a[0].shape, AssetShape::Points(vec![pt(1e5, 2e5)]));
        assert_eq!(a[1].name, "asset 2");
        match &a[1].shape {
            AssetShape::Lines(ls) => assert_eq!(ls.iter().map(Vec::len).collect::<Vec<_>>(), vec![2, 3]),
            s => panic!("{s:?}"),
        }
        assert_eq!(a[2].name, "farms");
        match &a[2].shape {
            AssetShape::Polygons(rs) => {
                assert_eq!(rs.len(), 2);
                assert!(rs.iter().all(|r| crate::geometry::ring::is_ccw(r)));
            }
            s => panic!("{s:?}"),
        }
        // a name that is no string: the default
        assert_eq!(a[3].name, "asset 4");
        assert_eq!(a[3].shape.kind(), "point");
        assert!(notices.iter().any(|n| n.contains("1 polygon hole(s) ignored")), "{notices:?}");
    }

    #[test]
    fn what_is_refused() {
        let point = r#"{"type":"Feature","geometry":{"type":"Point","coordinates":[0,0]}}"#;
        for (t, want) in [
            ("{", "not JSON"),
            (point, "expected a GeoJSON FeatureCollection"),
            (r#"{"type":"Point","coordinates":[0,0]}"#, "expected a GeoJSON FeatureCollection"),
            (r#"{"type":"FeatureCollection"}"#, "expected a `features` array"),
            (r#"{"type":"FeatureCollection","features":[]}"#, "has no features"),
            (
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"type":"GeometryCollection","geometries":[]}}]}"#,
                "features[0].geometry: geometry type `GeometryCollection` is not supported for an asset",
            ),
            (r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":null}]}"#, "expected a geometry"),
            (r#"{"type":"FeatureCollection","features":[3]}"#, "features[0]: expected an object of type `Feature`"),
            (
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"type":"Point","coordinates":[1e400,0]}}]}"#,
                "not JSON",
            ),
            (
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"type":"Point","coordinates":[200,0]}}]}"#,
                "is no WGS84 longitude, latitude",
            ),
            (
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"type":"MultiPoint","coordinates":[]}}]}"#,
                "features[0].geometry: no coordinates",
            ),
        ] {
            let e = read(t).unwrap_err();
            assert!(e.starts_with("a.geojson:") && e.contains(want), "{t}: {e}");
        }
    }
}
