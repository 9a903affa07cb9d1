//! GeoJSON (RFC 7946): WGS84 longitude/latitude through the scenario's geo-reference.
//!
//! The local plane (x east, y north, metres from the domain's south-west corner) is the CRS
//! [`Crs::local_plane`]: a transverse Mercator on WGS84 centred on the corner (lat0, lon0),
//! run by proj4rs. The same definition goes into the `.prj` beside the ESRI grids, so grids and
//! perimeters overlay in a GIS.

use crate::crs::Crs;
use crate::math::Point;
use crate::scenario::GeoRef;
use serde_json::{json, Value};
use std::cell::RefCell;

/// The cached local plane: (origin bits, the CRS or why there is none).
type Cached = Option<((u64, u64), Result<Crs, String>)>;

thread_local! {
    // Building a CRS parses its definition: keep the last one (every output of a run shares
    // one origin) instead of rebuilding it per vertex.
    static LOCAL: RefCell<Cached> = const { RefCell::new(None) };
}

impl GeoRef {
    /// The local plane's CRS (an error only for an origin outside the validated range).
    pub fn crs(&self) -> Result<Crs, String> {
        Crs::local_plane(self.origin_lat_deg, self.origin_lon_deg)
    }

    /// WGS84 `[lon, lat]` of a local point, degrees, rounded to 1e-7° (about 1 cm); NaN (null
    /// in JSON) for a point the projection cannot take.
    pub fn to_lon_lat(&self, p: Point) -> [f64; 2] {
        let key = (self.origin_lat_deg.to_bits(), self.origin_lon_deg.to_bits());
        LOCAL.with(|cell| {
            let mut c = cell.borrow_mut();
            if c.as_ref().is_none_or(|(k, _)| *k != key) {
                *c = Some((key, self.crs()));
            }
            match c.as_ref().map(|(_, crs)| crs.as_ref().map(|crs| lon_lat(crs, p))) {
                Some(Ok(ll)) => ll,
                _ => [f64::NAN, f64::NAN],
            }
        })
    }

    /// A closed GeoJSON linear ring (first position repeated last), counter-clockwise.
    pub fn ring_coords(&self, ring: &[Point]) -> Vec<[f64; 2]> {
        let mut c: Vec<[f64; 2]> = ring.iter().map(|&p| self.to_lon_lat(p)).collect();
        if let Some(&first) = c.first() {
            c.push(first);
        }
        c
    }
}

/// WGS84 `[lon, lat]` of a point in `crs`, degrees, rounded to 1e-7° (about 1 cm); NaN (null in
/// JSON) for a point the projection cannot take.
pub fn lon_lat(crs: &Crs, p: Point) -> [f64; 2] {
    match crs.to_wgs84(p.x, p.y) {
        Ok((lon, lat)) => [(lon * 1e7).round() / 1e7, (lat * 1e7).round() / 1e7],
        Err(_) => [f64::NAN, f64::NAN],
    }
}

/// A MultiPolygon feature of polygons with holes in `crs` (RFC 7946: WGS84, outer rings CCW,
/// holes CW, every ring closed).
pub fn multipolygon_feature(crs: &Crs, polygons: &[crate::geometry::polygon::Polygon], properties: Value) -> Value {
    let ring = |r: &[Point]| -> Vec<[f64; 2]> {
        let mut c: Vec<[f64; 2]> = r.iter().map(|&p| lon_lat(crs, p)).collect();
        if let Some(&first) = c.first() {
            c.push(first);
        }
        c
    };
    let coords: Vec<Vec<Vec<[f64; 2]>>> =
        polygons.iter().map(|p| std::iter::once(&p.outer).chain(&p.holes).map(|r| ring(r)).collect()).collect();
    json!({ "type": "Feature", "geometry": { "type": "MultiPolygon", "coordinates": coords }, "properties": properties })
}

/// A Polygon feature.
pub fn polygon_feature(geo: &GeoRef, ring: &[Point], properties: Value) -> Value {
    polygon_feature_with(&|p| geo.to_lon_lat(p), ring, properties)
}

/// A Polygon feature, positions from `lon_lat` (a scenario's plane or a landscape's CRS).
pub fn polygon_feature_with(lon_lat: &dyn Fn(Point) -> [f64; 2], ring: &[Point], properties: Value) -> Value {
    let mut c: Vec<[f64; 2]> = ring.iter().map(|&p| lon_lat(p)).collect();
    if let Some(&first) = c.first() {
        c.push(first);
    }
    json!({
        "type": "Feature",
        "geometry": { "type": "Polygon", "coordinates": [c] },
        "properties": properties,
    })
}

/// A LineString feature.
pub fn line_feature(geo: &GeoRef, line: &[Point], properties: Value) -> Value {
    line_feature_with(&|p| geo.to_lon_lat(p), line, properties)
}

/// A LineString feature, positions from `lon_lat`.
pub fn line_feature_with(lon_lat: &dyn Fn(Point) -> [f64; 2], line: &[Point], properties: Value) -> Value {
    let c: Vec<[f64; 2]> = line.iter().map(|&p| lon_lat(p)).collect();
    json!({ "type": "Feature", "geometry": { "type": "LineString", "coordinates": c }, "properties": properties })
}

/// A FeatureCollection.
pub fn collection(features: Vec<Value>) -> Value {
    json!({ "type": "FeatureCollection", "features": features })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    #[test]
    fn local_plane_positions_match_proj() {
        // Reference: PROJ 9.1.1, echo X Y | gdaltransform -s_srs "+proj=tmerc +lat_0=35
        // +lon_0=33 +k=1 +x_0=0 +y_0=0 +datum=WGS84 +units=m +no_defs" -t_srs EPSG:4326.
        // (The equirectangular formula used before put 1 km north at 35.0089932°, 2.3 m short.)
        let g = GeoRef { origin_lat_deg: 35.0, origin_lon_deg: 33.0 };
        assert_eq!(g.to_lon_lat(pt(0.0, 0.0)), [33.0, 35.0]);
        assert_eq!(g.to_lon_lat(pt(0.0, 1000.0)), [33.0, 35.0090138]);
        assert_eq!(g.to_lon_lat(pt(1000.0, 0.0)), [33.0109543, 34.9999995]);
        assert_eq!(g.to_lon_lat(pt(25_000.0, 25_000.0)), [33.2746116, 35.2250302]);
        // Another origin in the same thread replaces the cached CRS.
        let h = GeoRef { origin_lat_deg: -33.9, origin_lon_deg: 18.4 };
        assert_eq!(h.to_lon_lat(pt(0.0, 0.0)), [18.4, -33.9]);
        assert_eq!(g.to_lon_lat(pt(0.0, 1000.0)), [33.0, 35.0090138]);
    }
}
