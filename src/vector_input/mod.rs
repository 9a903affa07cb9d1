//! Ignitions and barriers: points, rings and lines read from an ignition CSV (`x_m,y_m[,fire]`),
//! GeoJSON (RFC 7946, WGS84, mapped through a projection the caller gives) or an ESRI
//! shapefile (its own coordinates, with the `.prj` beside it handed back).
//!
//! Rings come out counter-clockwise without a repeated closing vertex (the project's
//! convention), whatever their orientation in the file; polygon holes are dropped with a
//! notice. Every reader bounds what it keeps ([`crate::limits::MAX_VECTOR_FEATURES`],
//! [`crate::limits::MAX_VECTOR_VERTICES`]) and refuses non-finite coordinates. The formats:
//! `docs/weather.md`.

pub mod assets;
pub mod csv;
pub mod geojson;
pub mod observations;
pub mod shp;

pub use assets::read_assets_geojson;
pub use csv::read_ignition_csv;
pub use geojson::read_geojson;
pub use observations::read_observations_geojson;
pub use shp::read_shapefile;

use crate::error::Result;
use crate::math::Point;
use crate::text_input::Problems;
use std::collections::BTreeMap;
use std::path::Path;

/// What an ignition or barrier file holds. `fire` numbers the fire a point or ring belongs to:
/// the CSV's `fire` column (0 without one), the feature's index in a GeoJSON FeatureCollection,
/// the shape's index in a shapefile (both from 0, in file order).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VectorFeatures {
    pub points: Vec<(u32, Point)>,
    /// Counter-clockwise, not closed, at least 3 vertices and a non-zero area.
    pub rings: Vec<(u32, Vec<Point>)>,
    /// Polylines (barriers: roads, fuel breaks, rivers), at least 2 vertices.
    pub lines: Vec<Vec<Point>>,
    /// The fire number of each line (parallel to `lines`): the feature or shape it came from.
    pub line_fires: Vec<u32>,
    /// A feature's `name` property (GeoJSON), by fire number.
    pub names: BTreeMap<u32, String>,
    /// One-line notices: what was dropped or assumed.
    pub notices: Vec<String>,
    /// The text of the `.prj` beside a shapefile (its CRS, ESRI WKT), when there is one.
    pub crs_wkt: Option<String>,
}

impl VectorFeatures {
    /// Number of vertices of all points, rings and lines.
    pub fn vertex_count(&self) -> usize {
        self.points.len()
            + self.rings.iter().map(|(_, r)| r.len()).sum::<usize>()
            + self.lines.iter().map(Vec::len).sum::<usize>()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty() && self.rings.is_empty() && self.lines.is_empty()
    }
}

/// Read an ignition or barrier file by its extension: `.csv`, `.geojson`/`.json` (through
/// `project`, from WGS84 longitude and latitude in degrees to the landscape's metres), `.shp`.
pub fn read_vector_file(
    path: &Path,
    project: impl Fn(f64, f64) -> std::result::Result<(f64, f64), String>,
) -> Result<VectorFeatures> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    match ext.as_str() {
        "csv" => read_ignition_csv(path),
        "geojson" | "json" => read_geojson(path, project),
        "shp" => read_shapefile(path),
        _ => Err(crate::text_input::invalid(
            path,
            format!("unknown file type `.{ext}` (expected .csv, .geojson, .json or .shp)"),
        )),
    }
}

/// Collects features within the caps, checking every vertex.
pub(crate) struct Builder {
    pub out: VectorFeatures,
    pub problems: Problems,
    vertices: usize,
    features: usize,
}

impl Builder {
    pub fn new() -> Self {
        Self { out: VectorFeatures::default(), problems: Problems::new(), vertices: 0, features: 0 }
    }

    /// Count one more feature; false (with a problem) past the cap.
    pub fn feature(&mut self, place: &str) -> bool {
        self.features += 1;
        if self.features > crate::limits::MAX_VECTOR_FEATURES {
            if self.features == crate::limits::MAX_VECTOR_FEATURES + 1 {
                self.problems.push(format!("{place}: more than {} features", crate::limits::MAX_VECTOR_FEATURES));
            }
            return false;
        }
        true
    }

    /// Reserve `n` vertices; false (with a problem) past the cap.
    pub fn vertices(&mut self, n: usize, place: &str) -> bool {
        self.vertices = self.vertices.saturating_add(n);
        if self.vertices > crate::limits::MAX_VECTOR_VERTICES {
            self.problems.push(format!(
                "{place}: more than {} vertices in all (the most an ignition or barrier file may hold)",
                crate::limits::MAX_VECTOR_VERTICES
            ));
            return false;
        }
        true
    }

    /// True once no more features should be read.
    pub fn full(&self) -> bool {
        self.problems.is_full()
            || self.vertices > crate::limits::MAX_VECTOR_VERTICES
            || self.features > crate::limits::MAX_VECTOR_FEATURES
    }

    pub fn point(&mut self, fire: u32, p: Point) {
        self.out.points.push((fire, p));
    }

    /// Add a ring in either orientation, closed or not.
    pub fn ring(&mut self, fire: u32, mut r: Vec<Point>, place: &str) {
        if r.len() > 1 && r.first() == r.last() {
            r.pop();
        }
        r.dedup();
        if r.len() < 3 {
            self.problems.push(format!("{place}: a ring needs at least 3 distinct vertices, found {}", r.len()));
            return;
        }
        let a = crate::geometry::ring::area(&r);
        if !(a > 0.0 && a.is_finite()) {
            self.problems.push(format!("{place}: the ring has no area (its vertices are on one line)"));
            return;
        }
        crate::geometry::ring::make_ccw(&mut r);
        self.out.rings.push((fire, r));
    }

    /// Add a polyline of feature `fire`.
    pub fn line(&mut self, fire: u32, mut l: Vec<Point>, place: &str) {
        l.dedup();
        if l.len() < 2 {
            self.problems.push(format!("{place}: a line needs at least 2 distinct vertices, found {}", l.len()));
            return;
        }
        self.out.lines.push(l);
        self.out.line_fires.push(fire);
    }

    /// The features, or every problem naming `path`.
    pub fn finish(self, path: &Path) -> Result<VectorFeatures> {
        self.problems.into_result(path)?;
        if self.out.is_empty() {
            return Err(crate::text_input::invalid(path, "no points, rings or lines in the file"));
        }
        Ok(self.out)
    }
}

/// A projected coordinate pair that is finite and within ±10⁸ m, else the problem.
pub(crate) fn check_xy(x: f64, y: f64) -> std::result::Result<Point, String> {
    let lim = crate::limits::MAX_PROJECTED_COORD_M;
    if x.is_finite() && y.is_finite() && x.abs() <= lim && y.abs() <= lim {
        Ok(crate::math::pt(x, y))
    } else {
        Err(format!(
            "coordinates ({}, {}) must be finite and within ±{} m",
            crate::limits::fmt(x),
            crate::limits::fmt(y),
            crate::limits::fmt(lim)
        ))
    }
}

/// Read a vector file's bytes within `max` (never more) and the memory budget at `factor`
/// bytes of memory per byte of file.
pub(crate) fn read_bytes(path: &Path, max: u64, factor: f64) -> Result<Vec<u8>> {
    use std::io::Read;
    let rerr = |source| crate::error::Error::Read { path: path.to_path_buf(), source };
    let f = std::fs::File::open(path).map_err(rerr)?;
    if let Ok(m) = f.metadata() {
        if m.is_file() {
            crate::budget::check(&path.display().to_string(), "reading this file", m.len() as f64 * factor)?;
        }
    }
    let mut buf = Vec::new();
    f.take(max.saturating_add(1)).read_to_end(&mut buf).map_err(rerr)?;
    if buf.len() as u64 > max {
        return Err(crate::text_input::invalid(
            path,
            format!("larger than {} (the most an ignition or barrier file may be)", crate::budget::human(max as f64)),
        ));
    }
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    #[test]
    fn rings_come_out_ccw_and_open() {
        let mut b = Builder::new();
        // clockwise and closed
        b.ring(0, vec![pt(0.0, 0.0), pt(0.0, 1.0), pt(1.0, 1.0), pt(1.0, 0.0), pt(0.0, 0.0)], "f");
        let r = &b.out.rings[0].1;
        assert_eq!(r.len(), 4);
        assert!(crate::geometry::ring::is_ccw(r));
        b.ring(1, vec![pt(0.0, 0.0), pt(1.0, 1.0), pt(2.0, 2.0)], "g");
        b.ring(2, vec![pt(0.0, 0.0), pt(1.0, 1.0), pt(0.0, 0.0)], "h");
        b.line(3, vec![pt(0.0, 0.0), pt(0.0, 0.0)], "k");
        let e = b.finish(Path::new("x")).unwrap_err().to_string();
        assert!(e.contains("g: the ring has no area"), "{e}");
        assert!(e.contains("h: a ring needs at least 3 distinct vertices, found 2"), "{e}");
        assert!(e.contains("k: a line needs at least 2"), "{e}");
    }

    #[test]
    fn caps_hold() {
        let mut b = Builder::new();
        assert!(b.vertices(crate::limits::MAX_VECTOR_VERTICES, "a"));
        assert!(!b.vertices(1, "b"));
        assert!(b.full());
        assert!(check_xy(f64::NAN, 0.0).is_err());
        assert!(check_xy(1e9, 0.0).is_err());
        assert!(check_xy(5e5, 4e6).is_ok());
    }
}
