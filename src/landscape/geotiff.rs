//! Landscapes from GeoTIFF, through the `tiff` crate (the only module that names it): one
//! multi-band file in LANDFIRE's band order, one file per layer, or a directory of LANDFIRE
//! layer files.
//!
//! Band order of a multi-band file (LANDFIRE's landscape GeoTIFF, the `.lcp` order): elevation,
//! slope, aspect, fuel model, canopy cover, canopy height, canopy base height, canopy bulk
//! density (5 bands: no canopy layers; 10: duff and coarse woody follow, and are ignored).
//!
//! Units ([`GeoTiffUnits::LANDFIRE`], LANDFIRE's storage units): elevation m; slope degrees
//! (LANDFIRE's `SlpD`; its `SlpP` product is percent, which [`read_landfire_dir`] recognises by
//! name); aspect degrees clockwise from north, −1 flat; fuel model numbers (FBFM40 or FBFM13);
//! canopy cover percent; canopy height and canopy base height m × 10; canopy bulk density
//! kg/m³ × 100.
//!
//! Georeference: ModelPixelScale (33550) with ModelTiepoint (33922), or ModelTransformation
//! (34264) when it is north-up (a rotated or sheared raster is refused); PixelIsPoint rasters
//! (GTRasterTypeGeoKey 1025 = 2) are shifted half a cell. The GeoKeys (34735–34737) go to
//! [`crate::crs::Crs::from_geokeys`]; GDAL_NODATA (42113) gives the NODATA value (−9999, LANDFIRE's
//! convention, without it; NaN in float rasters is NODATA too). Any integer or float sample type, stripped or tiled, chunky or
//! planar, with the compressions the crate decodes (none, LZW, Deflate, PackBits).

use super::assemble::{self, Canopy, Decoded};
use super::{Landscape, LandscapeGrid};
use crate::crs::GeoKeys;
use crate::error::{Error, Result};
use std::io::{Read, Seek};
use std::path::{Path, PathBuf};
use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::tags::Tag;

/// LANDFIRE's band order of a multi-band landscape GeoTIFF: the first eight themes of an `.lcp`.
pub const LANDFIRE_BANDS: usize = 8;

/// How a file stores slope.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlopeUnits {
    Degrees,
    Percent,
}

/// The units of the stored values: each layer is multiplied by its factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoTiffUnits {
    pub elevation_m_per_unit: f64,
    pub slope: SlopeUnits,
    pub canopy_cover_pct_per_unit: f64,
    pub canopy_height_m_per_unit: f64,
    pub canopy_base_height_m_per_unit: f64,
    pub canopy_bulk_density_kg_per_m3_per_unit: f64,
}

impl GeoTiffUnits {
    /// LANDFIRE's storage units (see the module documentation).
    pub const LANDFIRE: GeoTiffUnits = GeoTiffUnits {
        elevation_m_per_unit: 1.0,
        slope: SlopeUnits::Degrees,
        canopy_cover_pct_per_unit: 1.0,
        canopy_height_m_per_unit: 0.1,
        canopy_base_height_m_per_unit: 0.1,
        canopy_bulk_density_kg_per_m3_per_unit: 0.01,
    };
}

/// One GeoTIFF per layer. Elevation and fuel model are required; slope and aspect are derived
/// from the elevation when absent; without canopy cover it is 0 %; the three canopy layers go
/// together (all or none).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LayerPaths {
    pub elevation: PathBuf,
    pub slope: Option<PathBuf>,
    pub aspect: Option<PathBuf>,
    pub fuel_model: PathBuf,
    pub canopy_cover: Option<PathBuf>,
    pub canopy_height: Option<PathBuf>,
    pub canopy_base_height: Option<PathBuf>,
    pub canopy_bulk_density: Option<PathBuf>,
}

/// A decoded raster: bands of NODATA-as-NaN values, row 0 north.
struct Raster {
    grid: LandscapeGrid,
    bands: Vec<Vec<f32>>,
    geokeys: Option<GeoKeys>,
}

/// Largest IFD value (tag array) the decoder reads, bytes: strip and tile tables of the largest
/// grid the limits allow fit.
const MAX_IFD_VALUE_BYTES: usize = 64 << 20;

/// NODATA of a file without GDAL_NODATA (LANDFIRE's and FARSITE's −9999).
const CONVENTIONAL_NODATA: f64 = -9999.0;

/// Most that compressed pixels expand, decoded bytes per stored byte (Deflate's bound is about
/// 1032; LZW and PackBits stay below it).
const MAX_EXPANSION: f64 = 1100.0;

/// Read a multi-band landscape GeoTIFF (LANDFIRE's band order).
pub fn read_geotiff(path: &Path, units: &GeoTiffUnits) -> Result<Landscape> {
    let name = path.display().to_string();
    let invalid = |problems: Vec<String>| Error::Invalid { path: name.clone(), problems };
    let file = std::fs::File::open(path).map_err(|source| Error::Read { path: path.to_path_buf(), source })?;
    let len = file.metadata().map_err(|source| Error::Read { path: path.to_path_buf(), source })?.len();
    let raster = decode(std::io::BufReader::new(file), len).map_err(|p| invalid(vec![p]))?;
    from_bands(raster, &name, units).map_err(invalid)
}

/// [`read_geotiff`] on a file held in memory.
pub fn parse_geotiff(bytes: &[u8], source: &str, units: &GeoTiffUnits) -> std::result::Result<Landscape, Vec<String>> {
    let raster = decode(std::io::Cursor::new(bytes), bytes.len() as u64).map_err(|p| vec![p])?;
    from_bands(raster, source, units)
}

fn from_bands(raster: Raster, source: &str, units: &GeoTiffUnits) -> std::result::Result<Landscape, Vec<String>> {
    let count = raster.bands.len();
    if !matches!(count, 5 | 8 | 10) {
        return Err(vec![format!(
            "wrong band count: {count} band(s); a landscape GeoTIFF has 5, 8 or 10 in LANDFIRE's order ({}) \
             (for one file per layer, name the directory that holds them)",
            super::lcp::THEME_NAMES[..LANDFIRE_BANDS].join(", ")
        )]);
    }
    let mut notices = Vec::new();
    let crs = crs_of(raster.geokeys.as_ref(), &mut notices);
    let mut bands = raster.bands.into_iter();
    let mut next = || bands.next().unwrap_or_default();
    let (elevation, slope, aspect, fuel, cover) = (next(), next(), next(), next(), next());
    let canopy = if count >= 8 { Some([next(), next(), next()]) } else { None };
    let layers = Layers { elevation, slope: Some(slope), aspect: Some(aspect), fuel, cover: Some(cover), canopy };
    assemble::assemble(convert(layers, raster.grid, crs, units, notices), source)
}

/// Read one GeoTIFF per layer; every layer must be on the elevation's grid.
pub fn read_geotiff_layers(paths: &LayerPaths, units: &GeoTiffUnits) -> Result<Landscape> {
    let source = paths.elevation.parent().map_or_else(
        || paths.elevation.display().to_string(),
        |p| if p.as_os_str().is_empty() { ".".to_string() } else { p.display().to_string() },
    );
    read_layers(paths, units, &source, Vec::new())
}

fn read_layers(paths: &LayerPaths, units: &GeoTiffUnits, source: &str, mut notices: Vec<String>) -> Result<Landscape> {
    let canopy_paths = [&paths.canopy_height, &paths.canopy_base_height, &paths.canopy_bulk_density];
    let given = canopy_paths.iter().filter(|p| p.is_some()).count();
    if given != 0 && given != 3 {
        return Err(Error::Invalid {
            path: source.to_string(),
            problems: vec!["canopy layers: give all three (canopy height, base height, bulk density) or none".into()],
        });
    }
    let elevation = read_single(&paths.elevation, None)?;
    let grid = elevation.grid;
    let crs = crs_of(elevation.geokeys.as_ref(), &mut notices);
    let first = |r: Raster| r.bands.into_iter().next().unwrap_or_default();
    let optional = |p: &Option<PathBuf>| -> Result<Option<Vec<f32>>> {
        p.as_ref().map(|p| read_single(p, Some((&grid, &paths.elevation))).map(first)).transpose()
    };
    let fuel = first(read_single(&paths.fuel_model, Some((&grid, &paths.elevation)))?);
    let slope = optional(&paths.slope)?;
    let aspect = optional(&paths.aspect)?;
    let cover = optional(&paths.canopy_cover)?;
    let canopy = if given == 3 {
        Some(
            [optional(canopy_paths[0])?, optional(canopy_paths[1])?, optional(canopy_paths[2])?]
                .map(Option::unwrap_or_default),
        )
    } else {
        None
    };
    let layers = Layers { elevation: first(elevation), slope, aspect, fuel, cover, canopy };
    assemble::assemble(convert(layers, grid, crs, units, notices), source)
        .map_err(|problems| Error::Invalid { path: source.to_string(), problems })
}

/// Read a one-band layer file; with `on`, it must lie on that grid (of that file).
fn read_single(path: &Path, on: Option<(&LandscapeGrid, &Path)>) -> Result<Raster> {
    let name = path.display().to_string();
    let invalid = |p: String| Error::Invalid { path: name.clone(), problems: vec![p] };
    let file = std::fs::File::open(path).map_err(|source| Error::Read { path: path.to_path_buf(), source })?;
    let len = file.metadata().map_err(|source| Error::Read { path: path.to_path_buf(), source })?.len();
    let raster = decode(std::io::BufReader::new(file), len).map_err(invalid)?;
    if raster.bands.len() != 1 {
        return Err(invalid(format!("wrong band count: {} bands, a layer file has one", raster.bands.len())));
    }
    if let Some((g, other)) = on {
        let r = &raster.grid;
        let tol = 1e-6 * g.cell_m;
        if r.ncols != g.ncols
            || r.nrows != g.nrows
            || (r.cell_m - g.cell_m).abs() > tol
            || (r.x_min_m - g.x_min_m).abs() > tol
            || (r.y_min_m - g.y_min_m).abs() > tol
        {
            return Err(invalid(format!(
                "not on the grid of {}: {} × {} cells of {} m from ({}, {}), expected {} × {} of {} m from ({}, {})",
                other.display(),
                r.ncols,
                r.nrows,
                r.cell_m,
                r.x_min_m,
                r.y_min_m,
                g.ncols,
                g.nrows,
                g.cell_m,
                g.x_min_m,
                g.y_min_m
            )));
        }
    }
    Ok(raster)
}

/// Read a directory of LANDFIRE layer files (as LANDFIRE's download names them:
/// `LC20_Elev_220.tif`, `LC20_SlpD_220.tif` or `…SlpP…`, `…_Asp_…`, `…_F40_…` (or `F13`),
/// `…_CC_…`, `…_CH_…`, `…_CBH_…`, `…_CBD_…`; plain names `elevation.tif`, `slope.tif`,
/// `aspect.tif`, `fuel.tif`, `cover.tif`, `height.tif`, `base.tif`, `density.tif` work too),
/// in LANDFIRE's units; slope in percent where the name says `SlpP`.
pub fn read_landfire_dir(dir: &Path) -> Result<Landscape> {
    let name = dir.display().to_string();
    let invalid = |problems: Vec<String>| Error::Invalid { path: name.clone(), problems };
    let entries = std::fs::read_dir(dir).map_err(|source| Error::Read { path: dir.to_path_buf(), source })?;
    let mut found: Vec<(DirLayer, PathBuf)> = Vec::new();
    for e in entries.flatten() {
        let p = e.path();
        let ext = p.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase());
        if !matches!(ext.as_deref(), Some("tif") | Some("tiff")) {
            continue;
        }
        let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or_default().to_ascii_lowercase();
        if let Some(layer) = stem.split(['_', '-', '.']).find_map(DirLayer::from_token) {
            found.push((layer, p));
        }
    }
    found.sort();
    let mut problems = Vec::new();
    let mut notices = Vec::new();
    let mut pick = |want: &[DirLayer], what: &str| -> Option<PathBuf> {
        for w in want {
            let hits: Vec<&PathBuf> = found.iter().filter(|(l, _)| l == w).map(|(_, p)| p).collect();
            match hits.len() {
                0 => continue,
                1 => return Some(hits[0].clone()),
                _ => {
                    let names: Vec<String> = hits.iter().map(|p| p.display().to_string()).collect();
                    problems.push(format!("{what}: {} files ({}), expected one", hits.len(), names.join(", ")));
                    return None;
                }
            }
        }
        None
    };
    use DirLayer::*;
    let elevation = pick(&[Elevation], "elevation");
    let slope_deg = pick(&[SlopeDegrees], "slope");
    let slope_pct = pick(&[SlopePercent], "slope");
    let aspect = pick(&[Aspect], "aspect");
    let fuel40 = pick(&[Fuel40], "fuel model (FBFM40)");
    let fuel13 = pick(&[Fuel13], "fuel model (FBFM13)");
    let cover = pick(&[Cover], "canopy cover");
    let height = pick(&[Height], "canopy height");
    let base = pick(&[Base], "canopy base height");
    let density = pick(&[Density], "canopy bulk density");
    let mut units = GeoTiffUnits::LANDFIRE;
    let slope = match (slope_deg, slope_pct) {
        (Some(d), Some(_)) => {
            notices.push("slope: both SlpD and SlpP layers, reading SlpD (degrees)".into());
            Some(d)
        }
        (Some(d), None) => Some(d),
        (None, Some(p)) => {
            units.slope = SlopeUnits::Percent;
            Some(p)
        }
        (None, None) => None,
    };
    let fuel = match (fuel40, fuel13) {
        (Some(f), Some(_)) => {
            notices.push("fuel model: both FBFM40 and FBFM13 layers, reading FBFM40".into());
            Some(f)
        }
        (a, b) => a.or(b),
    };
    if elevation.is_none() {
        problems.push("no elevation layer (a .tif named like LC20_Elev_220.tif or elevation.tif)".into());
    }
    if fuel.is_none() {
        problems.push("no fuel model layer (a .tif named like LC22_F40_230.tif or fuel.tif)".into());
    }
    if !problems.is_empty() {
        return Err(invalid(problems));
    }
    let paths = LayerPaths {
        elevation: elevation.unwrap_or_default(),
        slope,
        aspect,
        fuel_model: fuel.unwrap_or_default(),
        canopy_cover: cover,
        canopy_height: height,
        canopy_base_height: base,
        canopy_bulk_density: density,
    };
    read_layers(&paths, &units, &name, notices)
}

/// The layers a directory may hold, told apart by a token of the file name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum DirLayer {
    Elevation,
    SlopeDegrees,
    SlopePercent,
    Aspect,
    Fuel40,
    Fuel13,
    Cover,
    Height,
    Base,
    Density,
}

impl DirLayer {
    fn from_token(t: &str) -> Option<DirLayer> {
        use DirLayer::*;
        Some(match t {
            "elev" | "elevation" | "dem" => Elevation,
            "slpd" | "slope" => SlopeDegrees,
            "slpp" => SlopePercent,
            "asp" | "aspect" => Aspect,
            "f40" | "fbfm40" | "fuel" => Fuel40,
            "f13" | "fbfm13" => Fuel13,
            "cc" | "cover" => Cover,
            "ch" | "height" => Height,
            "cbh" | "base" => Base,
            "cbd" | "density" => Density,
            _ => return None,
        })
    }
}

/// Layers as stored, before the units.
struct Layers {
    elevation: Vec<f32>,
    slope: Option<Vec<f32>>,
    aspect: Option<Vec<f32>>,
    fuel: Vec<f32>,
    cover: Option<Vec<f32>>,
    canopy: Option<[Vec<f32>; 3]>,
}

/// Stored values into the landscape's units.
fn convert(
    l: Layers,
    grid: LandscapeGrid,
    crs: Option<crate::crs::Crs>,
    u: &GeoTiffUnits,
    notices: Vec<String>,
) -> Decoded {
    let scale = |v: Vec<f32>, k: f64, lo: f32, hi: f32| -> Vec<f32> {
        v.into_iter()
            .map(|x| {
                let y = (x as f64 * k) as f32;
                if y >= lo && y <= hi {
                    y
                } else {
                    f32::NAN
                }
            })
            .collect()
    };
    let slope_pct = l.slope.map(|s| match u.slope {
        SlopeUnits::Percent => scale(s, 1.0, 0.0, f32::INFINITY),
        SlopeUnits::Degrees => s
            .into_iter()
            .map(|d| if (0.0..90.0).contains(&d) { ((d as f64).to_radians().tan() * 100.0) as f32 } else { f32::NAN })
            .collect(),
    });
    // azimuth degrees; LANDFIRE writes −1 on flat ground
    let aspect_deg = l.aspect.map(|a| {
        a.into_iter()
            .map(|x| {
                if x.is_nan() {
                    f32::NAN
                } else if x < 0.0 {
                    0.0
                } else {
                    let w = x.rem_euclid(360.0);
                    if w >= 360.0 {
                        0.0
                    } else {
                        w
                    }
                }
            })
            .collect()
    });
    let canopy = l.canopy.map(|[h, b, d]| Canopy {
        height_m: scale(h, u.canopy_height_m_per_unit, 0.0, f32::INFINITY),
        base_height_m: scale(b, u.canopy_base_height_m_per_unit, 0.0, f32::INFINITY),
        bulk_density_kg_per_m3: scale(d, u.canopy_bulk_density_kg_per_m3_per_unit, 0.0, f32::INFINITY),
    });
    Decoded {
        grid,
        elevation_m: scale(l.elevation, u.elevation_m_per_unit, f32::NEG_INFINITY, f32::INFINITY),
        slope_pct,
        aspect_deg,
        fuel: l.fuel,
        canopy_cover_pct: l.cover.map(|c| scale(c, u.canopy_cover_pct_per_unit, 0.0, 100.0)),
        canopy,
        crs,
        notices,
    }
}

/// The CRS of the GeoKeys, with a notice when there are none or they cannot be used.
fn crs_of(keys: Option<&GeoKeys>, notices: &mut Vec<String>) -> Option<crate::crs::Crs> {
    let keys = keys?;
    match crate::crs::Crs::from_geokeys(keys) {
        Ok(c) => Some(c),
        Err(e) => {
            notices.push(format!(
                "CRS: the GeoKeys could not be used ({e}); outputs stay in the file's coordinates, WGS84 copies are skipped"
            ));
            None
        }
    }
}

/// Decode a GeoTIFF: its first image, every band, georeference and GeoKeys. The declared size
/// is checked against the limits and the memory budget before the pixels are read; a panic
/// inside the decoder (it should have none) becomes a message, not a crash.
fn decode<R: Read + Seek>(reader: R, file_len: u64) -> std::result::Result<Raster, String> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| decode_inner(reader, file_len))) {
        Ok(r) => r,
        Err(_) => Err("not a GeoTIFF the decoder can read (it failed inside)".into()),
    }
}

fn tiff_err(what: &str) -> impl Fn(tiff::TiffError) -> String + '_ {
    move |e| format!("{what}: {e}")
}

// Long by design: header, georeference, budget, pixels, each step with its own message.
fn decode_inner<R: Read + Seek>(reader: R, file_len: u64) -> std::result::Result<Raster, String> {
    let (budget, _) = crate::budget::budget();
    let mut limits = Limits::default();
    limits.decoding_buffer_size = usize::try_from(budget).unwrap_or(usize::MAX);
    // no tag's values can be larger than the file that holds them
    limits.ifd_value_size = usize::try_from(file_len).unwrap_or(usize::MAX).min(MAX_IFD_VALUE_BYTES);
    let mut d = Decoder::new(reader).map_err(tiff_err("not a TIFF file"))?.with_limits(limits);
    let (w, h) = d.dimensions().map_err(tiff_err("image size"))?;
    let samples = d.find_tag_unsigned::<u16>(Tag::SamplesPerPixel).map_err(tiff_err("SamplesPerPixel"))?.unwrap_or(1);
    let bits = d
        .find_tag_unsigned_vec::<u16>(Tag::BitsPerSample)
        .map_err(tiff_err("BitsPerSample"))?
        .and_then(|v| v.first().copied())
        .unwrap_or(1);
    if samples == 0 {
        return Err("SamplesPerPixel: 0".into());
    }
    let planar =
        d.find_tag_unsigned::<u16>(Tag::PlanarConfiguration).map_err(tiff_err("PlanarConfiguration"))? == Some(2);
    let geokeys = geokeys(&mut d)?;
    let pixel_is_point = geokeys.as_ref().is_some_and(|k| geokey_short(k, 1025) == Some(2));
    let grid = georeference(&mut d, w as usize, h as usize, pixel_is_point)?;
    assemble::check_grid(&grid)?;
    let sample_bytes = samples as f64 * (bits as f64 / 8.0).max(1.0);
    // the pixels must fit in the file: stored plainly, byte for byte; compressed, within what
    // Deflate, LZW or PackBits can expand to
    let compression = d.find_tag_unsigned::<u16>(Tag::Compression).map_err(tiff_err("Compression"))?.unwrap_or(1);
    let most = file_len as f64 * if compression == 1 { 1.0 } else { MAX_EXPANSION };
    let need = grid.len() as f64 * sample_bytes;
    if need > most {
        return Err(format!(
            "declared size the bytes cannot hold: {} × {} cells × {samples} samples of {bits} bits need {need} bytes, \
             the file holds {file_len}{}",
            grid.ncols,
            grid.nrows,
            if compression == 1 { "" } else { " (compressed)" }
        ));
    }
    // the decoded samples, and each band split out as f32
    assemble::check_budget(&grid, sample_bytes + samples as f64 * 4.0)?;
    let nodata = match d.find_tag(Tag::GdalNodata).map_err(tiff_err("GDAL_NODATA"))? {
        Some(v) => {
            let s = v.into_string().map_err(tiff_err("GDAL_NODATA"))?;
            let t = s.trim_matches(char::from(0)).trim();
            Some(t.parse::<f64>().map_err(|_| format!("GDAL_NODATA: `{t}` is not a number"))?)
        }
        // LANDFIRE's and FARSITE's convention where the file names none
        None => Some(CONVENTIONAL_NODATA),
    };
    let mut result = DecodingResult::U8(Vec::new());
    let layout = d.read_image_to_buffer(&mut result).map_err(tiff_err("pixels"))?;
    let cells = grid.len();
    let bands = split(&result, cells, samples as usize, planar, nodata);
    let Some(bands) = bands.filter(|_| result.as_buffer(0).as_bytes().len() >= layout.complete_len) else {
        return Err(format!(
            "pixels: decoded fewer samples than {} × {} cells × {samples} bands",
            grid.ncols, grid.nrows
        ));
    };
    Ok(Raster { grid, bands, geokeys })
}

/// The raw GeoKeys, when the file has a GeoKey directory.
fn geokeys<R: Read + Seek>(d: &mut Decoder<R>) -> std::result::Result<Option<GeoKeys>, String> {
    let Some(dir) = d.find_tag(Tag::GeoKeyDirectoryTag).map_err(tiff_err("GeoKeyDirectory"))? else {
        return Ok(None);
    };
    let directory = dir.into_u16_vec().map_err(tiff_err("GeoKeyDirectory"))?;
    let doubles = match d.find_tag(Tag::GeoDoubleParamsTag).map_err(tiff_err("GeoDoubleParams"))? {
        Some(v) => v.into_f64_vec().map_err(tiff_err("GeoDoubleParams"))?,
        None => Vec::new(),
    };
    let ascii = match d.find_tag(Tag::GeoAsciiParamsTag).map_err(tiff_err("GeoAsciiParams"))? {
        Some(v) => v.into_string().map_err(tiff_err("GeoAsciiParams"))?,
        None => String::new(),
    };
    Ok(Some(GeoKeys { directory, doubles, ascii }))
}

/// The raw GeoKeys of a GeoTIFF (tags 34735–34737), `None` when it has none: what
/// [`crate::crs::Crs::from_geokeys`] is handed.
pub fn read_geokeys(path: &Path) -> Result<Option<GeoKeys>> {
    let name = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|source| Error::Read { path: path.to_path_buf(), source })?;
    let mut d = Decoder::new(std::io::BufReader::new(file))
        .map_err(tiff_err("not a TIFF file"))
        .map_err(|p| Error::Invalid { path: name.clone(), problems: vec![p] })?;
    geokeys(&mut d).map_err(|p| Error::Invalid { path: name, problems: vec![p] })
}

/// The value of a short GeoKey held in the directory itself (location 0).
pub fn geokey_short(keys: &GeoKeys, key: u16) -> Option<u16> {
    let count = *keys.directory.get(3)? as usize;
    keys.directory.get(4..)?.chunks_exact(4).take(count).find(|e| e[0] == key && e[1] == 0).map(|e| e[3])
}

/// The grid from ModelPixelScale + ModelTiepoint or a north-up ModelTransformation.
fn georeference<R: Read + Seek>(
    d: &mut Decoder<R>,
    ncols: usize,
    nrows: usize,
    pixel_is_point: bool,
) -> std::result::Result<LandscapeGrid, String> {
    let f64s = |d: &mut Decoder<R>, tag: Tag, what: &str| -> std::result::Result<Option<Vec<f64>>, String> {
        d.find_tag(tag).map_err(tiff_err(what))?.map(|v| v.into_f64_vec().map_err(tiff_err(what))).transpose()
    };
    let scale = f64s(d, Tag::ModelPixelScaleTag, "ModelPixelScale")?;
    let tie = f64s(d, Tag::ModelTiepointTag, "ModelTiepoint")?;
    let transform = f64s(d, Tag::ModelTransformationTag, "ModelTransformation")?;
    let (sx, sy, x_left, y_top) = match (scale, tie, transform) {
        (Some(s), Some(t), _) => {
            let (Some(&[sx, sy]), Some(&[i, j, _, x, y])) = (s.get(..2), t.get(..5)) else {
                return Err(format!(
                    "georeference: ModelPixelScale needs 3 values and ModelTiepoint 6 (got {} and {})",
                    s.len(),
                    t.len()
                ));
            };
            (sx, sy, x - i * sx, y + j * sy)
        }
        (_, _, Some(m)) => {
            let Some(&[a, b, _, dx, e, f, _, dy]) = m.get(..8) else {
                return Err(format!("georeference: ModelTransformation needs 16 values (got {})", m.len()));
            };
            if b != 0.0 || e != 0.0 {
                return Err("georeference: rotated or sheared raster (ModelTransformation); \
                            firefront reads north-up grids only (resample it, e.g. with gdalwarp)"
                    .into());
            }
            (a, -f, dx, dy)
        }
        _ => {
            return Err("georeference: none (needs ModelPixelScale + ModelTiepoint, or ModelTransformation)".into());
        }
    };
    if !(sx.is_finite() && sy.is_finite() && x_left.is_finite() && y_top.is_finite()) {
        return Err(format!("georeference: non-finite values (cell {sx} × {sy}, corner ({x_left}, {y_top}))"));
    }
    if !(sx > 0.0 && sy > 0.0) {
        return Err(format!(
            "georeference: cell {sx} × {sy}; firefront reads north-up grids (positive x scale, rows north to south)"
        ));
    }
    if (sx - sy).abs() > 1e-6 * sx {
        return Err(format!("georeference: cells of {sx} × {sy}; firefront needs square cells"));
    }
    let half = if pixel_is_point { 0.5 * sx } else { 0.0 };
    Ok(LandscapeGrid { ncols, nrows, x_min_m: x_left - half, y_min_m: y_top + half - nrows as f64 * sx, cell_m: sx })
}

/// The decoded samples as one NaN-for-NODATA f32 vector per band, or `None` when the buffer
/// holds fewer than `cells × samples` values.
fn split(r: &DecodingResult, cells: usize, samples: usize, planar: bool, nodata: Option<f64>) -> Option<Vec<Vec<f32>>> {
    fn go<T: Copy>(
        data: &[T],
        f: impl Fn(T) -> f64,
        cells: usize,
        samples: usize,
        planar: bool,
        nodata: Option<f64>,
    ) -> Option<Vec<Vec<f32>>> {
        if data.len() < cells.checked_mul(samples)? {
            return None;
        }
        let value = |i: usize| {
            let v = f(data[i]);
            if v.is_nan() || nodata == Some(v) {
                f32::NAN
            } else {
                v as f32
            }
        };
        Some(
            (0..samples)
                .map(|b| {
                    if planar {
                        (0..cells).map(|i| value(b * cells + i)).collect()
                    } else {
                        (0..cells).map(|i| value(i * samples + b)).collect()
                    }
                })
                .collect(),
        )
    }
    match r {
        DecodingResult::U8(v) => go(v, f64::from, cells, samples, planar, nodata),
        DecodingResult::U16(v) => go(v, f64::from, cells, samples, planar, nodata),
        DecodingResult::U32(v) => go(v, f64::from, cells, samples, planar, nodata),
        DecodingResult::U64(v) => go(v, |x| x as f64, cells, samples, planar, nodata),
        DecodingResult::I8(v) => go(v, f64::from, cells, samples, planar, nodata),
        DecodingResult::I16(v) => go(v, f64::from, cells, samples, planar, nodata),
        DecodingResult::I32(v) => go(v, f64::from, cells, samples, planar, nodata),
        DecodingResult::I64(v) => go(v, |x| x as f64, cells, samples, planar, nodata),
        DecodingResult::F16(v) => go(v, |x| x.to_f64(), cells, samples, planar, nodata),
        DecodingResult::F32(v) => go(v, f64::from, cells, samples, planar, nodata),
        DecodingResult::F64(v) => go(v, |x| x, cells, samples, planar, nodata),
    }
}
