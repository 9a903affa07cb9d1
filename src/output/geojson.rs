//! GeoJSON (RFC 7946): WGS84 longitude/latitude through the scenario's geo-reference.
//!
//! The local plane (x east, y north, metres from the domain's south-west corner) is mapped by a
//! local equirectangular projection around the corner (lat0, lon0):
//! lat = lat0 + y / R · 180/π, lon = lon0 + x / (R cos lat0) · 180/π, R = 6 371 008.8 m (mean
//! Earth radius). Over a 25 km domain at mid latitudes this is within a few metres of a proper
//! transverse Mercator; it is a documented reference, not survey-grade geodesy.

use crate::math::Point;
use crate::scenario::GeoRef;
use serde_json::{json, Value};

const EARTH_RADIUS_M: f64 = 6_371_008.8;

impl GeoRef {
    /// WGS84 `[lon, lat]` of a local point, degrees, rounded to 1e-7° (about 1 cm).
    pub fn to_lon_lat(&self, p: Point) -> [f64; 2] {
        let lat = self.origin_lat_deg + (p.y / EARTH_RADIUS_M).to_degrees();
        let lon = self.origin_lon_deg + (p.x / (EARTH_RADIUS_M * self.origin_lat_deg.to_radians().cos())).to_degrees();
        [(lon * 1e7).round() / 1e7, (lat * 1e7).round() / 1e7]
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

/// A Polygon feature.
pub fn polygon_feature(geo: &GeoRef, ring: &[Point], properties: Value) -> Value {
    json!({
        "type": "Feature",
        "geometry": { "type": "Polygon", "coordinates": [geo.ring_coords(ring)] },
        "properties": properties,
    })
}

/// A LineString feature.
pub fn line_feature(geo: &GeoRef, line: &[Point], properties: Value) -> Value {
    let c: Vec<[f64; 2]> = line.iter().map(|&p| geo.to_lon_lat(p)).collect();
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
    fn one_km_north_is_about_0_009_degrees() {
        let g = GeoRef { origin_lat_deg: 35.0, origin_lon_deg: 33.0 };
        let [lon, lat] = g.to_lon_lat(pt(0.0, 1000.0));
        assert_eq!(lon, 33.0);
        assert!((lat - 35.0 - 0.0089932).abs() < 1e-6);
        let [lon, _] = g.to_lon_lat(pt(1000.0, 0.0));
        assert!((lon - 33.0 - 0.0109786).abs() < 1e-6);
    }
}
