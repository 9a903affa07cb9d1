//! Landscapes: the gridded layers fire analysts already have (FARSITE `.lcp`, LANDFIRE-style
//! GeoTIFF): elevation, slope, aspect, fuel model, canopy cover, canopy height, canopy base
//! height, canopy bulk density, on one grid in the file's own projected CRS (metres).
//!
//! Conventions (those of the files): slope in percent, aspect the direction the slope faces
//! (downslope), degrees clockwise from north; rows north to south as the files store them.
//! A cell without data holds NaN in the float layers and fuel code 0 (non-burnable).

use crate::crs::Crs;
use crate::error::{Error, Result};
use std::path::Path;

mod assemble;
pub mod barriers;
pub mod demo;
pub mod geotiff;
pub mod lcp;
pub mod summary;
pub mod terrain;

pub use assemble::check_grid;

/// The grid of a landscape: `ncols × nrows` square cells of `cell_m`, south-west corner at
/// (`x_min_m`, `y_min_m`) in the landscape's CRS. Row 0 is the northern-most row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandscapeGrid {
    pub ncols: usize,
    pub nrows: usize,
    pub x_min_m: f64,
    pub y_min_m: f64,
    pub cell_m: f64,
}

impl LandscapeGrid {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.ncols * self.nrows
    }

    /// True when the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// East edge, m.
    pub fn x_max_m(&self) -> f64 {
        self.x_min_m + self.ncols as f64 * self.cell_m
    }

    /// North edge, m.
    pub fn y_max_m(&self) -> f64 {
        self.y_min_m + self.nrows as f64 * self.cell_m
    }

    /// Row-major index (row 0 north) of the cell holding (x, y), `None` outside the grid.
    #[inline]
    pub fn index(&self, x_m: f64, y_m: f64) -> Option<usize> {
        let c = (x_m - self.x_min_m) / self.cell_m;
        let r = (self.y_max_m() - y_m) / self.cell_m;
        if !(c >= 0.0 && r >= 0.0 && c < self.ncols as f64 && r < self.nrows as f64) {
            return None;
        }
        Some(r as usize * self.ncols + c as usize)
    }

    /// (column, row) of a row-major index.
    pub fn col_row(&self, index: usize) -> (usize, usize) {
        (index % self.ncols, index / self.ncols)
    }

    /// Centre of cell (column, row), m.
    pub fn centre(&self, col: usize, row: usize) -> (f64, f64) {
        (self.x_min_m + (col as f64 + 0.5) * self.cell_m, self.y_max_m() - (row as f64 + 0.5) * self.cell_m)
    }

    /// The same grid as a [`crate::geometry::grid::GridSpec`] (whose row 0 is south).
    pub fn grid_spec(&self) -> crate::geometry::grid::GridSpec {
        crate::geometry::grid::GridSpec {
            nx: self.ncols,
            ny: self.nrows,
            x0_m: self.x_min_m,
            y0_m: self.y_min_m,
            cell_m: self.cell_m,
        }
    }
}

/// A landscape: the eight layers on one grid. Every layer has `grid.len()` values, row 0 north.
#[derive(Debug, Clone, PartialEq)]
pub struct Landscape {
    pub grid: LandscapeGrid,
    pub elevation_m: Vec<f32>,
    /// Percent (rise/run × 100).
    pub slope_pct: Vec<f32>,
    /// Direction the slope faces, degrees clockwise from north, in [0, 360).
    pub aspect_deg: Vec<f32>,
    /// Fuel model numbers (Anderson 1–13, Scott & Burgan 101–204, non-burnable 91–99, custom);
    /// 0 where the file has no data (non-burnable).
    pub fuel_model: Vec<u16>,
    pub canopy_cover_pct: Vec<f32>,
    pub canopy_height_m: Vec<f32>,
    pub canopy_base_height_m: Vec<f32>,
    pub canopy_bulk_density_kg_per_m3: Vec<f32>,
    /// False when the file has no canopy bands (no crown fire, unsheltered WAF).
    pub has_canopy: bool,
    /// The landscape's CRS, when the file or a `.prj` beside it gives one.
    pub crs: Option<Crs>,
    /// Where it came from (a path, or `demo`), for messages and outputs.
    pub source: String,
    /// One-line notices for the user about how the file was read (no CRS, units guessed,
    /// slope derived from elevation, cells without data), in the order they arose.
    pub notices: Vec<String>,
    /// Fuel codes the standard tables do not know (a scenario's custom models may define them;
    /// [`Landscape::require_known_fuels`]), and the message naming them with their cell counts.
    pub unknown_fuel_codes: Vec<u16>,
    pub unknown_fuel_message: Option<String>,
    /// The latitude an `.lcp` header gives (whole degrees, as FARSITE keeps it), for the sun in
    /// dead-fuel moisture conditioning; other files take it from their CRS.
    pub header_latitude_deg: Option<f64>,
}

/// The layers of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellLayers {
    pub elevation_m: f32,
    pub slope_pct: f32,
    pub aspect_deg: f32,
    pub fuel_model: u16,
    pub canopy_cover_pct: f32,
    pub canopy_height_m: f32,
    pub canopy_base_height_m: f32,
    pub canopy_bulk_density_kg_per_m3: f32,
}

impl Landscape {
    /// The fuel code of the most cells among those `burnable` accepts (the smaller code on a
    /// tie; 0 when none burns).
    pub fn most_common_code(&self, burnable: impl Fn(u16) -> bool) -> u16 {
        let mut counts = std::collections::BTreeMap::new();
        for &code in self.fuel_model.iter().filter(|&&c| burnable(c)) {
            *counts.entry(code).or_insert(0usize) += 1;
        }
        counts.iter().max_by_key(|&(k, &n)| (n, std::cmp::Reverse(*k))).map_or(0, |(&k, _)| k)
    }

    /// The layers of cell `index` (row-major, row 0 north).
    #[inline]
    pub fn cell(&self, index: usize) -> CellLayers {
        CellLayers {
            elevation_m: self.elevation_m[index],
            slope_pct: self.slope_pct[index],
            aspect_deg: self.aspect_deg[index],
            fuel_model: self.fuel_model[index],
            canopy_cover_pct: self.canopy_cover_pct[index],
            canopy_height_m: self.canopy_height_m[index],
            canopy_base_height_m: self.canopy_base_height_m[index],
            canopy_bulk_density_kg_per_m3: self.canopy_bulk_density_kg_per_m3[index],
        }
    }

    /// A landscape of one fuel model on a uniform plane slope (tests, examples).
    pub fn uniform(grid: LandscapeGrid, fuel_model: u16, slope_pct: f32, aspect_deg: f32) -> Self {
        let n = grid.len();
        Self {
            grid,
            elevation_m: vec![0.0; n],
            slope_pct: vec![slope_pct; n],
            aspect_deg: vec![aspect_deg; n],
            fuel_model: vec![fuel_model; n],
            canopy_cover_pct: vec![0.0; n],
            canopy_height_m: vec![0.0; n],
            canopy_base_height_m: vec![0.0; n],
            canopy_bulk_density_kg_per_m3: vec![0.0; n],
            has_canopy: false,
            crs: None,
            source: "uniform".to_string(),
            notices: Vec::new(),
            unknown_fuel_codes: Vec::new(),
            unknown_fuel_message: None,
            header_latitude_deg: None,
        }
    }

    /// Read a landscape file, by its extension: FARSITE `.lcp` (a `.prj` beside it gives the
    /// CRS), or a multi-band GeoTIFF (`.tif`, `.tiff`) in LANDFIRE's band order and units
    /// ([`geotiff::GeoTiffUnits::LANDFIRE`]). A directory is read as one GeoTIFF per layer named
    /// as LANDFIRE names them ([`geotiff::read_landfire_dir`]). Every problem is one message
    /// naming the file (exit 2).
    pub fn read(path: &Path) -> Result<Landscape> {
        if path.is_dir() {
            return geotiff::read_landfire_dir(path);
        }
        let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("lcp") => lcp::read_lcp(path),
            Some("tif") | Some("tiff") => geotiff::read_geotiff(path, &geotiff::GeoTiffUnits::LANDFIRE),
            _ => Err(Error::Invalid {
                path: path.display().to_string(),
                problems: vec![
                    "not a landscape file firefront reads: expected a FARSITE `.lcp`, a GeoTIFF `.tif`/`.tiff`, \
                     or a directory of LANDFIRE GeoTIFF layers"
                        .into(),
                ],
            }),
        }
    }

    /// Exit 2 naming the file when a fuel code is neither a standard model nor one of `custom`.
    pub fn require_known_fuels(&self, custom: &[u16]) -> Result<()> {
        let missing: Vec<u16> = self.unknown_fuel_codes.iter().copied().filter(|c| !custom.contains(c)).collect();
        if missing.is_empty() {
            return Ok(());
        }
        let msg = match (&self.unknown_fuel_message, custom.is_empty()) {
            (Some(m), true) => m.clone(),
            _ => format!("fuel model: code(s) {missing:?} are neither standard models nor the scenario's custom ones"),
        };
        Err(Error::Invalid { path: self.source.clone(), problems: vec![msg] })
    }

    /// A landscape named on the command line: `demo` is [`Landscape::demo`], anything else a
    /// path for [`Landscape::read`].
    pub fn open(spec: &str) -> Result<Landscape> {
        if spec == "demo" && !Path::new(spec).exists() {
            return Ok(Landscape::demo());
        }
        Landscape::read(Path::new(spec))
    }

    /// True when `spec` names a landscape rather than a scenario file: `demo`, a `.lcp`, a
    /// `.tif`/`.tiff`, or a directory.
    pub fn is_landscape_path(spec: &Path) -> bool {
        let ext = spec.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase());
        matches!(ext.as_deref(), Some("lcp") | Some("tif") | Some("tiff"))
            || spec.is_dir()
            || (spec == Path::new("demo") && !spec.exists())
    }
}
