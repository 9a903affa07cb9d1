//! Coordinate reference systems: the landscape's projected CRS (from a GeoTIFF's GeoKeys, a
//! `.prj` beside an `.lcp` or ESRI grid, an EPSG code), the paper scenario's local plane, and
//! WGS84 copies of outputs through a real projection library (`proj4rs`).
//!
//! SKELETON: the API the rest of the code uses; the implementation lands with the CRS work.

/// The raw GeoKey directory of a GeoTIFF (tags 34735, 34736, 34737).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GeoKeys {
    /// GeoKeyDirectoryTag (34735), as u16 values: header then (key, location, count, value).
    pub directory: Vec<u16>,
    /// GeoDoubleParamsTag (34736).
    pub doubles: Vec<f64>,
    /// GeoAsciiParamsTag (34737).
    pub ascii: String,
}

/// A projected (or geographic) CRS.
#[derive(Debug, Clone, PartialEq)]
pub struct Crs {
    /// A short human name (EPSG code or the definition's name).
    pub name: String,
}

impl Crs {
    /// From ESRI or OGC WKT (a `.prj`).
    pub fn from_wkt(_wkt: &str) -> Result<Crs, String> {
        Err("CRS support is not built yet".into())
    }
    /// From an EPSG code.
    pub fn from_epsg(_code: u32) -> Result<Crs, String> {
        Err("CRS support is not built yet".into())
    }
    /// From a GeoTIFF's GeoKeys.
    pub fn from_geokeys(_keys: &GeoKeys) -> Result<Crs, String> {
        Err("CRS support is not built yet".into())
    }
    /// WGS84 (longitude, latitude), degrees, of a point in this CRS.
    pub fn to_wgs84(&self, _x_m: f64, _y_m: f64) -> Result<(f64, f64), String> {
        Err("CRS support is not built yet".into())
    }
    /// A point in this CRS from WGS84 (longitude, latitude), degrees.
    pub fn from_wgs84(&self, _lon_deg: f64, _lat_deg: f64) -> Result<(f64, f64), String> {
        Err("CRS support is not built yet".into())
    }
    /// ESRI WKT for a `.prj` beside an ESRI grid or shapefile.
    pub fn to_esri_wkt(&self) -> String {
        String::new()
    }
    /// GeoKeys for a GeoTIFF writer.
    pub fn to_geokeys(&self) -> GeoKeys {
        GeoKeys::default()
    }
}
