//! FARSITE / FlamMap landscape files (`.lcp`): reader and writer.
//!
//! Layout (little-endian, as FARSITE 4 and GDAL's LCP driver document it): a 7316-byte header,
//! then one int16 per band per cell, cells row by row from the north, bands interleaved by cell:
//! elevation, slope, aspect, fuel model, canopy cover, then canopy height, canopy base height and
//! canopy bulk density when the crown flag is 21, then duff and coarse woody when the ground
//! flag is 21 (5, 7, 8 or 10 bands).
//!
//! | header bytes | what |
//! |---|---|
//! | 0, 4, 8 | crown flag (20 none, 21 present), ground flag (same), latitude (int32) |
//! | 12–43 | lo/hi east, lo/hi north (f64, legacy offsets) |
//! | 44 + 412 k | theme k (elevation … coarse woody): lo, hi, count (−1: over 100), 100 values (int32) |
//! | 4164, 4168 | columns, rows (int32) |
//! | 4172–4203 | east, west, north, south edges (f64) |
//! | 4204 | grid units: 0 m, 1 ft, 2 km |
//! | 4208, 4216 | cell width, height (f64) |
//! | 4224–4243 | unit codes (int16): elevation, slope, aspect, fuel options, cover, height, base, density, duff, woody |
//! | 4244 + 256 k | the ten source file names; 6804: description (512 bytes) |
//!
//! Unit codes: elevation 0 m, 1 ft; slope 0 degrees, 1 percent; aspect 0 GRASS categories
//! (1–24 every 15° counter-clockwise from east, 25 flat), 1 GRASS degrees (counter-clockwise
//! from east), 2 azimuth degrees; canopy cover 0 categories (1: 10 %, 2: 30 %, 3: 60 %, 4: 75 %,
//! 99: 0 %), 1 percent. Canopy height and base height: 1 m, 2 ft, 3 m × 10, 4 ft × 10; bulk
//! density 1 kg/m³, 2 lb/ft³, 3 kg/m³ × 100, 4 lb/ft³ × 1000 (GDAL's documentation). FARSITE
//! itself reads every canopy band as stored × 10 (heights, m or ft by the code) or as kg/m³ × 100
//! / lb/ft³ × 1000 (density), whatever the code says about the scale, and divides a height above
//! 100 m by 10 and a density above 1 kg/m³ by 100 ("probably got wrong units"); FARSITE's own
//! example files carry code 1. This reader reads as FARSITE does (a notice says so for codes
//! 0–2 and for the guard), so a landscape gives the same canopy here as in FARSITE.
//!
//! NODATA: −9999, and any value outside the range [lo, hi] of the band's theme summary when
//! the header declares one. An `.lcp` has no CRS: a `.prj` beside it (same stem) gives it.

use super::assemble::{self, Canopy, Decoded};
use super::Landscape;
use super::LandscapeGrid;
use crate::error::{Error, Result};
use std::io::Read;
use std::path::Path;

/// Bytes of the header.
pub const HEADER_BYTES: usize = 7316;
/// The value FARSITE and LANDFIRE write where a cell has no data.
pub const NODATA: i16 = -9999;
/// Crown (and ground) flag: the bands are absent / present.
pub const FLAG_ABSENT: i32 = 20;
pub const FLAG_PRESENT: i32 = 21;

const THEMES_AT: usize = 44;
const THEME_BYTES: usize = 412;
const NCOLS_AT: usize = 4164;
const NROWS_AT: usize = 4168;
const EAST_AT: usize = 4172;
const WEST_AT: usize = 4180;
const NORTH_AT: usize = 4188;
const SOUTH_AT: usize = 4196;
const GRID_UNITS_AT: usize = 4204;
const XRES_AT: usize = 4208;
const YRES_AT: usize = 4216;
const UNITS_AT: usize = 4224;
const FILES_AT: usize = 4244;
const FILE_NAME_BYTES: usize = 256;
const DESCRIPTION_AT: usize = 6804;
const DESCRIPTION_BYTES: usize = 512;

/// The ten themes, in header order (the cell bands follow the same order).
pub const THEME_NAMES: [&str; 10] = [
    "elevation",
    "slope",
    "aspect",
    "fuel model",
    "canopy cover",
    "canopy height",
    "canopy base height",
    "canopy bulk density",
    "duff",
    "coarse woody",
];

/// A theme summary: the band's range and (up to 100) distinct values, as FARSITE keeps them
/// for its legends.
#[derive(Debug, Clone, PartialEq)]
pub struct Theme {
    pub lo: i32,
    pub hi: i32,
    /// Distinct values, −1 when there are more than 100.
    pub num: i32,
    pub values: [i32; 100],
}

impl Theme {
    fn empty() -> Self {
        Theme { lo: 0, hi: 0, num: 0, values: [0; 100] }
    }

    /// True when the header declares a range for the band (a writer that keeps no summaries
    /// leaves lo = hi = num = 0).
    pub fn declared(&self) -> bool {
        self.lo <= self.hi && !(self.lo == 0 && self.hi == 0 && self.num == 0)
    }

    /// The summary of a band's stored values (NODATA left out).
    fn of(values: impl Iterator<Item = i16>) -> Self {
        let mut distinct = std::collections::BTreeSet::new();
        let (mut lo, mut hi) = (i32::MAX, i32::MIN);
        for v in values.filter(|&v| v != NODATA) {
            lo = lo.min(v as i32);
            hi = hi.max(v as i32);
            if distinct.len() <= 100 {
                distinct.insert(v as i32);
            }
        }
        if lo > hi {
            return Theme::empty();
        }
        let mut t = Theme { lo, hi, num: -1, values: [0; 100] };
        if distinct.len() <= 100 {
            t.num = distinct.len() as i32;
            for (slot, v) in t.values.iter_mut().zip(distinct) {
                *slot = v;
            }
        }
        t
    }
}

/// The header of an `.lcp`.
#[derive(Debug, Clone, PartialEq)]
pub struct LcpHeader {
    pub crown_flag: i32,
    pub ground_flag: i32,
    pub latitude: i32,
    pub themes: [Theme; 10],
    pub ncols: i32,
    pub nrows: i32,
    pub east: f64,
    pub west: f64,
    pub north: f64,
    pub south: f64,
    /// 0 m, 1 ft, 2 km.
    pub grid_units: i32,
    pub x_res: f64,
    pub y_res: f64,
    /// Unit codes in theme order (index 3 is the fuel options, 9 the coarse woody options).
    pub units: [i16; 10],
    pub files: [String; 10],
    pub description: String,
}

fn i32_at(b: &[u8; HEADER_BYTES], at: usize) -> i32 {
    i32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}
fn i16_at(b: &[u8; HEADER_BYTES], at: usize) -> i16 {
    i16::from_le_bytes([b[at], b[at + 1]])
}
fn f64_at(b: &[u8; HEADER_BYTES], at: usize) -> f64 {
    let mut x = [0u8; 8];
    x.copy_from_slice(&b[at..at + 8]);
    f64::from_le_bytes(x)
}
fn text_at(b: &[u8; HEADER_BYTES], at: usize, len: usize) -> String {
    let raw = &b[at..at + len];
    let end = raw.iter().position(|&c| c == 0).unwrap_or(len);
    String::from_utf8_lossy(&raw[..end]).trim().to_string()
}

impl LcpHeader {
    /// Parse the first [`HEADER_BYTES`] of `bytes`.
    pub fn parse(bytes: &[u8]) -> std::result::Result<Self, String> {
        let Some(head) = bytes.get(..HEADER_BYTES) else {
            return Err(format!("truncated: {} bytes, shorter than the {HEADER_BYTES}-byte LCP header", bytes.len()));
        };
        let mut b = [0u8; HEADER_BYTES];
        b.copy_from_slice(head);
        let theme = |k: usize| {
            let at = THEMES_AT + k * THEME_BYTES;
            let mut t = Theme { lo: i32_at(&b, at), hi: i32_at(&b, at + 4), num: i32_at(&b, at + 8), values: [0; 100] };
            for (j, v) in t.values.iter_mut().enumerate() {
                *v = i32_at(&b, at + 12 + 4 * j);
            }
            t
        };
        Ok(LcpHeader {
            crown_flag: i32_at(&b, 0),
            ground_flag: i32_at(&b, 4),
            latitude: i32_at(&b, 8),
            themes: std::array::from_fn(theme),
            ncols: i32_at(&b, NCOLS_AT),
            nrows: i32_at(&b, NROWS_AT),
            east: f64_at(&b, EAST_AT),
            west: f64_at(&b, WEST_AT),
            north: f64_at(&b, NORTH_AT),
            south: f64_at(&b, SOUTH_AT),
            grid_units: i32_at(&b, GRID_UNITS_AT),
            x_res: f64_at(&b, XRES_AT),
            y_res: f64_at(&b, YRES_AT),
            units: std::array::from_fn(|k| i16_at(&b, UNITS_AT + 2 * k)),
            files: std::array::from_fn(|k| text_at(&b, FILES_AT + k * FILE_NAME_BYTES, FILE_NAME_BYTES)),
            description: text_at(&b, DESCRIPTION_AT, DESCRIPTION_BYTES),
        })
    }

    /// The header as bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = vec![0u8; HEADER_BYTES];
        let mut put = |at: usize, bytes: &[u8]| b[at..at + bytes.len()].copy_from_slice(bytes);
        put(0, &self.crown_flag.to_le_bytes());
        put(4, &self.ground_flag.to_le_bytes());
        put(8, &self.latitude.to_le_bytes());
        for (k, v) in [self.west, self.east, self.south, self.north].iter().enumerate() {
            put(12 + 8 * k, &v.to_le_bytes());
        }
        for (k, t) in self.themes.iter().enumerate() {
            let at = THEMES_AT + k * THEME_BYTES;
            put(at, &t.lo.to_le_bytes());
            put(at + 4, &t.hi.to_le_bytes());
            put(at + 8, &t.num.to_le_bytes());
            for (j, v) in t.values.iter().enumerate() {
                put(at + 12 + 4 * j, &v.to_le_bytes());
            }
        }
        put(NCOLS_AT, &self.ncols.to_le_bytes());
        put(NROWS_AT, &self.nrows.to_le_bytes());
        put(EAST_AT, &self.east.to_le_bytes());
        put(WEST_AT, &self.west.to_le_bytes());
        put(NORTH_AT, &self.north.to_le_bytes());
        put(SOUTH_AT, &self.south.to_le_bytes());
        put(GRID_UNITS_AT, &self.grid_units.to_le_bytes());
        put(XRES_AT, &self.x_res.to_le_bytes());
        put(YRES_AT, &self.y_res.to_le_bytes());
        for (k, u) in self.units.iter().enumerate() {
            put(UNITS_AT + 2 * k, &u.to_le_bytes());
        }
        for (k, f) in self.files.iter().enumerate() {
            let s = &f.as_bytes()[..f.len().min(FILE_NAME_BYTES - 1)];
            put(FILES_AT + k * FILE_NAME_BYTES, s);
        }
        let d = &self.description.as_bytes()[..self.description.len().min(DESCRIPTION_BYTES - 1)];
        put(DESCRIPTION_AT, d);
        b
    }

    /// Bands per cell from the crown and ground flags.
    pub fn bands(&self) -> std::result::Result<usize, String> {
        let flag = |name: &str, v: i32| match v {
            FLAG_ABSENT => Ok(false),
            FLAG_PRESENT => Ok(true),
            _ => Err(format!("{name} flag: {v}, expected 20 (absent) or 21 (present)")),
        };
        let crown = flag("crown fuels", self.crown_flag)?;
        let ground = flag("ground fuels", self.ground_flag)?;
        Ok(5 + if crown { 3 } else { 0 } + if ground { 2 } else { 0 })
    }

    /// The grid the header declares, in metres, checked against the limits.
    pub fn grid(&self) -> std::result::Result<LandscapeGrid, String> {
        if self.ncols < 1 || self.nrows < 1 {
            return Err(format!("columns × rows: {} × {}, must be at least 1 × 1", self.ncols, self.nrows));
        }
        let to_m = match self.grid_units {
            0 => 1.0,
            2 => 1000.0,
            1 => {
                return Err("grid units: feet (1); firefront needs a projected grid in metres \
                            (reproject the landscape, e.g. with gdalwarp)"
                    .into())
            }
            u => return Err(format!("grid units: code {u}, expected 0 (m), 1 (ft) or 2 (km)")),
        };
        let grid = LandscapeGrid {
            ncols: self.ncols as usize,
            nrows: self.nrows as usize,
            x_min_m: self.west * to_m,
            y_min_m: self.south * to_m,
            cell_m: self.x_res * to_m,
        };
        assemble::check_grid(&grid)?;
        if !(self.y_res.is_finite() && (self.y_res - self.x_res).abs() <= 1e-6 * self.x_res) {
            return Err(format!("cell size: {} × {} (x × y); firefront needs square cells", self.x_res, self.y_res));
        }
        // the edges must agree with columns × resolution (within half a cell)
        for (what, span, n) in
            [("east − west", self.east - self.west, self.ncols), ("north − south", self.north - self.south, self.nrows)]
        {
            let want = n as f64 * self.x_res;
            if !((span - want).abs() <= 0.5 * self.x_res) {
                return Err(format!("georeference: {what} = {span}, but {n} cells of {} make {want}", self.x_res));
            }
        }
        Ok(grid)
    }
}

/// Read an `.lcp` (and the `.prj` beside it). The header is checked and the declared size
/// compared with the file's before anything else is read or allocated.
pub fn read_lcp(path: &Path) -> Result<Landscape> {
    let name = path.display().to_string();
    let invalid = |problems: Vec<String>| Error::Invalid { path: name.clone(), problems };
    let rerr = |source| Error::Read { path: path.to_path_buf(), source };
    let file_len = std::fs::metadata(path).map_err(rerr)?.len();
    let mut f = std::fs::File::open(path).map_err(rerr)?;
    let mut head = Vec::with_capacity(HEADER_BYTES);
    f.by_ref().take(HEADER_BYTES as u64).read_to_end(&mut head).map_err(rerr)?;
    let header = LcpHeader::parse(&head).map_err(|p| invalid(vec![p]))?;
    let (grid, bands) = layout(&header).map_err(|p| invalid(vec![p]))?;
    let mut notices = Vec::new();
    let need = body_bytes(&grid, bands);
    let have = file_len.saturating_sub(HEADER_BYTES as u64) as f64;
    size_problem(&grid, bands, have, &mut notices).map_err(|p| invalid(vec![p]))?;
    assemble::check_budget(&grid, 2.0 * bands as f64).map_err(|p| invalid(vec![p]))?;
    let mut body = Vec::with_capacity(need as usize);
    f.take(need as u64).read_to_end(&mut body).map_err(rerr)?;
    if (body.len() as f64) < need {
        return Err(invalid(vec![format!("truncated while reading: {} of {need} bytes of cells", body.len())]));
    }
    let (crs, crs_notice) = crs_beside(path);
    notices.extend(crs_notice);
    let mut decoded = decode_cells(&header, grid, bands, &body).map_err(invalid)?;
    decoded.crs = crs;
    notices.append(&mut decoded.notices);
    decoded.notices = notices;
    let mut land = assemble::assemble(decoded, &name).map_err(invalid)?;
    land.header_latitude_deg = Some(header.latitude as f64);
    Ok(land)
}

/// Parse a whole `.lcp` held in memory (no `.prj`): what [`read_lcp`] does after reading.
pub fn parse_lcp(bytes: &[u8], source: &str) -> std::result::Result<Landscape, Vec<String>> {
    let header = LcpHeader::parse(bytes).map_err(|p| vec![p])?;
    let (grid, bands) = layout(&header).map_err(|p| vec![p])?;
    let mut notices = Vec::new();
    let have = (bytes.len() - HEADER_BYTES) as f64;
    size_problem(&grid, bands, have, &mut notices).map_err(|p| vec![p])?;
    assemble::check_budget(&grid, 2.0 * bands as f64).map_err(|p| vec![p])?;
    let body = &bytes[HEADER_BYTES..];
    let mut decoded = decode_cells(&header, grid, bands, body)?;
    notices.append(&mut decoded.notices);
    decoded.notices = notices;
    let mut land = assemble::assemble(decoded, source)?;
    land.header_latitude_deg = Some(header.latitude as f64);
    Ok(land)
}

fn layout(h: &LcpHeader) -> std::result::Result<(LandscapeGrid, usize), String> {
    let bands = h.bands()?;
    Ok((h.grid()?, bands))
}

fn body_bytes(grid: &LandscapeGrid, bands: usize) -> f64 {
    grid.ncols as f64 * grid.nrows as f64 * bands as f64 * 2.0
}

/// The problem, if any, of `have` bytes of cells for a header that declares `bands` bands.
fn size_problem(
    grid: &LandscapeGrid,
    bands: usize,
    have: f64,
    notices: &mut Vec<String>,
) -> std::result::Result<(), String> {
    let need = body_bytes(grid, bands);
    if have == need {
        return Ok(());
    }
    let fits = [5usize, 7, 8, 10].into_iter().find(|&k| k != bands && body_bytes(grid, k) == have);
    if let Some(k) = fits {
        return Err(format!(
            "wrong band count: the cells hold {k} bands of {} × {} cells, the header's crown/ground flags declare {bands}",
            grid.ncols, grid.nrows
        ));
    }
    if have < need {
        return Err(format!(
            "truncated or declared larger than it is: the header declares {} × {} cells × {bands} bands = {need} bytes \
             of cells, the file holds {have}",
            grid.ncols, grid.nrows
        ));
    }
    notices.push(format!("{} bytes after the last cell ignored", have - need));
    Ok(())
}

/// A band's stored values in cell order.
fn band(body: &[u8], bands: usize, k: usize, cells: usize) -> impl Iterator<Item = i16> + '_ {
    (0..cells).map(move |i| {
        let at = 2 * (i * bands + k);
        match body.get(at..at + 2) {
            Some(&[a, b]) => i16::from_le_bytes([a, b]),
            _ => NODATA,
        }
    })
}

/// Decode the cells into the landscape's units (see the module documentation).
// Long by design: one arm per band and unit code, each with its own message.
fn decode_cells(
    h: &LcpHeader,
    grid: LandscapeGrid,
    bands: usize,
    body: &[u8],
) -> std::result::Result<Decoded, Vec<String>> {
    let n = grid.len();
    let mut problems = Vec::new();
    let mut notices = Vec::new();
    let mut outside = [0usize; 10];
    // raw values with NODATA (−9999, or outside the theme's declared range) as None
    let raw = |k: usize, outside: &mut [usize; 10]| -> Vec<Option<i16>> {
        let t = &h.themes[k];
        band(body, bands, k, n)
            .map(|v| {
                if v == NODATA {
                    None
                } else if t.declared() && ((v as i32) < t.lo || (v as i32) > t.hi) {
                    outside[k] += 1;
                    None
                } else {
                    Some(v)
                }
            })
            .collect()
    };
    let unit = |k: usize| h.units[k];
    let bad_code =
        |k: usize, expected: &str| format!("{} units: code {}, expected {expected}", THEME_NAMES[k], h.units[k]);
    let nan = f32::NAN;

    let elevation_scale = match unit(0) {
        0 => 1.0,
        1 => 0.3048,
        _ => {
            problems.push(bad_code(0, "0 (m) or 1 (ft)"));
            1.0
        }
    };
    let elevation_m: Vec<f32> =
        raw(0, &mut outside).iter().map(|v| v.map_or(nan, |v| (v as f64 * elevation_scale) as f32)).collect();

    let slope_degrees = match unit(1) {
        0 => true,
        1 => false,
        _ => {
            problems.push(bad_code(1, "0 (degrees) or 1 (percent)"));
            false
        }
    };
    // whole degrees: 90 values, each computed once
    let pct_of_deg: Vec<f32> = (0..90).map(|s| ((s as f64).to_radians().tan() * 100.0) as f32).collect();
    let mut slope_pct: Vec<f32> = raw(1, &mut outside)
        .iter()
        .map(|v| match *v {
            None => nan,
            Some(s) if slope_degrees => {
                if (0..90).contains(&s) {
                    pct_of_deg[s as usize]
                } else {
                    nan
                }
            }
            Some(s) if s >= 0 => s as f32,
            Some(_) => nan,
        })
        .collect();

    let aspect_code = unit(2);
    if !(0..=2).contains(&aspect_code) {
        problems.push(bad_code(2, "0 (GRASS categories), 1 (GRASS degrees) or 2 (azimuth degrees)"));
    }
    let aspect_raw = raw(2, &mut outside);
    let mut aspect_deg = vec![nan; n];
    for (i, v) in aspect_raw.iter().enumerate() {
        let Some(a) = *v else { continue };
        aspect_deg[i] = match aspect_code {
            0 => match a {
                1..=24 => wrap_deg(105.0 - 15.0 * a as f64),
                25 => {
                    slope_pct[i] = 0.0; // GRASS's "flat"
                    0.0
                }
                _ => nan,
            },
            1 if a >= 0 => wrap_deg(90.0 - a as f64),
            // a negative azimuth is LANDFIRE's "flat" (−1)
            _ if a < 0 => 0.0,
            _ => wrap_deg(a as f64),
        };
    }

    let fuel: Vec<f32> = raw(3, &mut outside).iter().map(|v| v.map_or(nan, |v| v as f32)).collect();

    let cover_categories = match unit(4) {
        0 => true,
        1 => false,
        _ => {
            problems.push(bad_code(4, "0 (categories) or 1 (percent)"));
            false
        }
    };
    let canopy_cover_pct: Vec<f32> = raw(4, &mut outside)
        .iter()
        .map(|v| match *v {
            None => nan,
            Some(c) if cover_categories => match c {
                1 => 10.0,
                2 => 30.0,
                3 => 60.0,
                4 => 75.0,
                _ => 0.0, // 0 and 99: no canopy, as FARSITE reads them
            },
            Some(c) if (0..=100).contains(&c) => c as f32,
            Some(_) => nan,
        })
        .collect();

    let canopy = if bands == 8 || bands == 10 {
        // FARSITE reads every canopy band as stored × 10 (heights) or × 100 (density), metric
        // or imperial by the code, whatever the code says about the scale; files that FARSITE
        // and FlamMap write follow it, so this reader does too
        let band = |k: usize,
                    metric: f64,
                    imperial: f64,
                    most: f32,
                    divisor: f32,
                    unit_name: &str,
                    problems: &mut Vec<String>,
                    notices: &mut Vec<String>,
                    outside: &mut [usize; 10]| {
            let scale = match unit(k) {
                0 | 1 | 3 => metric,
                2 | 4 => imperial,
                _ => {
                    problems.push(bad_code(k, "1 or 3 (metric), 2 or 4 (imperial)"));
                    metric
                }
            };
            if matches!(unit(k), 0..=2) {
                notices.push(format!(
                    "{}: unit code {} read as FARSITE reads it ({unit_name} stored × {})",
                    THEME_NAMES[k],
                    unit(k),
                    if k == 7 { "100" } else { "10" }
                ));
            }
            let mut guarded = 0usize;
            let v: Vec<f32> = raw(k, outside)
                .iter()
                .map(|v| match *v {
                    Some(x) if x >= 0 => {
                        let y = (x as f64 * scale) as f32;
                        if y > most {
                            guarded += 1;
                            y / divisor
                        } else {
                            y
                        }
                    }
                    _ => nan,
                })
                .collect();
            if guarded > 0 {
                notices.push(format!(
                    "{}: {guarded} cells above {most} {unit_name} divided by {divisor} (stored in the wrong units), \
                     as FARSITE does",
                    THEME_NAMES[k]
                ));
            }
            v
        };
        const FT_PER_M: f64 = 3.280_839;
        const LB_PER_FT3_TO_KG_PER_M3: f64 = 16.018_463;
        let height_m = band(5, 0.1, 0.1 / FT_PER_M, 100.0, 10.0, "m", &mut problems, &mut notices, &mut outside);
        let base_height_m = band(6, 0.1, 0.1 / FT_PER_M, 100.0, 10.0, "m", &mut problems, &mut notices, &mut outside);
        let bulk_density_kg_per_m3 = band(
            7,
            0.01,
            LB_PER_FT3_TO_KG_PER_M3 / 1000.0,
            1.0,
            100.0,
            "kg/m³",
            &mut problems,
            &mut notices,
            &mut outside,
        );
        Some(Canopy { height_m, base_height_m, bulk_density_kg_per_m3 })
    } else {
        None
    };
    for (k, &count) in outside.iter().enumerate() {
        if count > 0 {
            notices.push(format!(
                "{}: {count} cells outside the header's range [{}, {}], read as NODATA",
                THEME_NAMES[k], h.themes[k].lo, h.themes[k].hi
            ));
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    Ok(Decoded {
        grid,
        elevation_m,
        slope_pct: Some(slope_pct),
        aspect_deg: Some(aspect_deg),
        fuel,
        canopy_cover_pct: Some(canopy_cover_pct),
        canopy,
        crs: None,
        notices,
    })
}

/// Degrees into [0, 360).
fn wrap_deg(a: f64) -> f32 {
    // (most azimuths are in range already; rem_euclid is a library fmod call per cell)
    if (0.0..360.0).contains(&a) {
        return a as f32;
    }
    let w = a.rem_euclid(360.0);
    (if w >= 360.0 { 0.0 } else { w }) as f32
}

const CONSEQUENCE: &str = "outputs stay in the file's coordinates, WGS84 copies are skipped";

/// The CRS from the `.prj` beside `path`, if there is one, and a notice when it cannot be used.
fn crs_beside(path: &Path) -> (Option<crate::crs::Crs>, Option<String>) {
    let prj = ["prj", "PRJ"].iter().map(|e| path.with_extension(e)).find(|p| p.is_file());
    let Some(prj) = prj else { return (None, None) };
    match crate::budget::read_text_limited(&prj, 1 << 20) {
        Ok(text) => match crate::crs::Crs::from_wkt(&text) {
            Ok(crs) => (Some(crs), None),
            Err(e) => (None, Some(format!("CRS: {} not understood ({e}); {}", prj.display(), CONSEQUENCE))),
        },
        Err(e) => (None, Some(format!("CRS: {e}; {CONSEQUENCE}"))),
    }
}

/// An `.lcp` of the landscape: elevation m, slope percent, azimuth aspect, cover percent,
/// heights m × 10, bulk density kg/m³ × 100 (codes 0, 1, 2, 1, 3, 3, 3), crown bands when it
/// has a canopy, no ground bands; NaN and fuel 0 written as −9999; theme summaries filled.
pub fn write_lcp(l: &Landscape) -> Vec<u8> {
    let n = l.grid.len();
    let q = |v: f32, scale: f32| -> i16 {
        let x = (v * scale).round();
        if x.is_nan() || x > i16::MAX as f32 || x < (NODATA as f32 + 1.0) {
            NODATA
        } else {
            x as i16
        }
    };
    let mut cols: Vec<Vec<i16>> = vec![
        l.elevation_m.iter().map(|&v| q(v, 1.0)).collect(),
        l.slope_pct.iter().map(|&v| q(v, 1.0)).collect(),
        l.aspect_deg.iter().map(|&v| if v.is_nan() { NODATA } else { q(v, 1.0).rem_euclid(360) }).collect(),
        l.fuel_model.iter().map(|&f| if f == 0 || f > i16::MAX as u16 { NODATA } else { f as i16 }).collect(),
        l.canopy_cover_pct.iter().map(|&v| q(v, 1.0)).collect(),
    ];
    if l.has_canopy {
        cols.push(l.canopy_height_m.iter().map(|&v| q(v, 10.0)).collect());
        cols.push(l.canopy_base_height_m.iter().map(|&v| q(v, 10.0)).collect());
        cols.push(l.canopy_bulk_density_kg_per_m3.iter().map(|&v| q(v, 100.0)).collect());
    }
    let bands = cols.len();
    let mut themes: [Theme; 10] = std::array::from_fn(|_| Theme::empty());
    for (k, c) in cols.iter().enumerate() {
        themes[k] = Theme::of(c.iter().copied());
    }
    let g = &l.grid;
    let centre = (0.5 * (g.x_min_m + g.x_max_m()), 0.5 * (g.y_min_m + g.y_max_m()));
    let latitude =
        l.crs.as_ref().and_then(|c| c.to_wgs84(centre.0, centre.1).ok()).map_or(0, |(_, lat)| lat.round() as i32);
    let header = LcpHeader {
        crown_flag: if l.has_canopy { FLAG_PRESENT } else { FLAG_ABSENT },
        ground_flag: FLAG_ABSENT,
        latitude,
        themes,
        ncols: g.ncols as i32,
        nrows: g.nrows as i32,
        east: g.x_max_m(),
        west: g.x_min_m,
        north: g.y_max_m(),
        south: g.y_min_m,
        grid_units: 0,
        x_res: g.cell_m,
        y_res: g.cell_m,
        units: [0, 1, 2, 0, 1, 3, 3, 3, 0, 0],
        files: std::array::from_fn(|_| String::new()),
        description: format!("written by firefront from {}", l.source),
    };
    let mut out = header.to_bytes();
    out.reserve(n * bands * 2);
    for i in 0..n {
        for c in &cols {
            out.extend_from_slice(&c[i].to_le_bytes());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> Landscape {
        let grid = LandscapeGrid { ncols: 3, nrows: 2, x_min_m: 500_000.0, y_min_m: 4_100_000.0, cell_m: 30.0 };
        let mut l = Landscape::uniform(grid, 102, 12.0, 90.0);
        l.elevation_m = vec![100.0, 101.0, 102.0, 103.0, f32::NAN, 105.0];
        l.fuel_model = vec![102, 165, 98, 0, 1, 204];
        l.aspect_deg[1] = 359.0;
        l.has_canopy = true;
        l.canopy_cover_pct = vec![0.0, 50.0, 0.0, 0.0, 10.0, 95.0];
        l.canopy_height_m = vec![0.0, 20.5, 0.0, 0.0, 3.0, 31.2];
        l.canopy_base_height_m = vec![0.0, 2.5, 0.0, 0.0, 0.3, 1.1];
        l.canopy_bulk_density_kg_per_m3 = vec![0.0, 0.12, 0.0, 0.0, 0.05, 0.33];
        l
    }

    #[test]
    fn header_is_7316_bytes_at_the_documented_offsets() {
        let bytes = write_lcp(&small());
        assert_eq!(bytes.len(), HEADER_BYTES + 6 * 8 * 2);
        let b: [u8; HEADER_BYTES] = bytes[..HEADER_BYTES].try_into().unwrap();
        assert_eq!(i32_at(&b, 0), 21);
        assert_eq!(i32_at(&b, NCOLS_AT), 3);
        assert_eq!(i32_at(&b, NROWS_AT), 2);
        assert_eq!(f64_at(&b, WEST_AT), 500_000.0);
        assert_eq!(f64_at(&b, NORTH_AT), 4_100_060.0);
        assert_eq!(i16_at(&b, UNITS_AT + 2 * 5), 3); // canopy height m × 10
                                                     // elevation theme: lo 100, hi 105, 5 distinct values (one NODATA)
        assert_eq!((i32_at(&b, 44), i32_at(&b, 48), i32_at(&b, 52)), (100, 105, 5));
        // first cell, fourth band (fuel) right after the header
        assert_eq!(i16::from_le_bytes([bytes[HEADER_BYTES + 6], bytes[HEADER_BYTES + 7]]), 102);
    }

    #[test]
    fn round_trip() {
        let l = small();
        let back = parse_lcp(&write_lcp(&l), "mem").unwrap();
        assert_eq!(back.grid, l.grid);
        assert_eq!(back.fuel_model, l.fuel_model);
        assert!(back.has_canopy);
        assert!(back.elevation_m[4].is_nan());
        for (a, b) in [
            (&back.elevation_m, &l.elevation_m),
            (&back.slope_pct, &l.slope_pct),
            (&back.aspect_deg, &l.aspect_deg),
            (&back.canopy_cover_pct, &l.canopy_cover_pct),
            (&back.canopy_height_m, &l.canopy_height_m),
            (&back.canopy_base_height_m, &l.canopy_base_height_m),
            (&back.canopy_bulk_density_kg_per_m3, &l.canopy_bulk_density_kg_per_m3),
        ] {
            for (x, y) in a.iter().zip(b.iter()) {
                assert!((x - y).abs() < 1e-4 || (x.is_nan() && y.is_nan()), "{x} vs {y}");
            }
        }
    }

    fn with_header(l: &Landscape, edit: impl Fn(&mut LcpHeader)) -> Vec<u8> {
        let bytes = write_lcp(l);
        let mut h = LcpHeader::parse(&bytes).unwrap();
        edit(&mut h);
        let mut out = h.to_bytes();
        out.extend_from_slice(&bytes[HEADER_BYTES..]);
        out
    }

    #[test]
    fn unit_codes_convert() {
        let l = small();
        // slope in degrees: 45° → 100 %; aspect in GRASS categories: 7 = north, 25 = flat
        let mut bytes = with_header(&l, |h| {
            h.units[1] = 0;
            h.units[2] = 0;
            h.units[0] = 1;
            h.units[5] = 4;
            h.units[7] = 4;
            h.units[6] = 1;
            h.themes = std::array::from_fn(|_| Theme::empty());
        });
        let cell = |i: usize, k: usize| HEADER_BYTES + 2 * (i * 8 + k);
        let mut put = |i: usize, k: usize, v: i16| {
            let at = cell(i, k);
            bytes[at..at + 2].copy_from_slice(&v.to_le_bytes());
        };
        put(0, 1, 45);
        put(0, 2, 7);
        put(1, 2, 25);
        put(2, 2, 1);
        put(0, 5, 100); // 10 ft
        put(0, 6, 25); // code 1: 2.5 m, as FARSITE reads it
        put(0, 7, 10); // 0.010 lb/ft³
        let back = parse_lcp(&bytes, "mem").unwrap();
        assert!((back.slope_pct[0] - 100.0).abs() < 1e-3);
        assert_eq!(back.aspect_deg[0], 0.0);
        assert_eq!((back.aspect_deg[1], back.slope_pct[1]), (0.0, 0.0));
        assert_eq!(back.aspect_deg[2], 90.0);
        assert!((back.elevation_m[0] - 30.48).abs() < 1e-3);
        assert!((back.canopy_height_m[0] - 3.048).abs() < 1e-4);
        assert!((back.canopy_base_height_m[0] - 2.5).abs() < 1e-5);
        assert!(back.notices.iter().any(|n| n.contains("canopy base height: unit code 1")), "{:?}", back.notices);
        assert!((back.canopy_bulk_density_kg_per_m3[0] - 0.160_18).abs() < 1e-4);
    }

    #[test]
    fn values_outside_the_theme_are_nodata() {
        let l = small();
        let bytes = with_header(&l, |h| h.themes[0].hi = 102);
        let back = parse_lcp(&bytes, "mem").unwrap();
        assert!(back.elevation_m[3].is_nan() && back.elevation_m[5].is_nan());
        assert_eq!(back.elevation_m[2], 102.0);
        assert!(back.notices.iter().any(|n| n.contains("2 cells outside")), "{:?}", back.notices);
    }

    #[test]
    fn implausible_canopy_values_are_guarded_as_farsite_does() {
        let l = small();
        let mut bytes = with_header(&l, |h| h.themes = std::array::from_fn(|_| Theme::empty()));
        let at = HEADER_BYTES + 2 * (5 * 8 + 5); // cell 5, canopy height
        bytes[at..at + 2].copy_from_slice(&3120i16.to_le_bytes()); // 312 m: stored × 100
        let at = HEADER_BYTES + 2 * (5 * 8 + 7); // cell 5, bulk density
        bytes[at..at + 2].copy_from_slice(&3300i16.to_le_bytes()); // 33 kg/m³
        let back = parse_lcp(&bytes, "mem").unwrap();
        assert!((back.canopy_height_m[5] - 31.2).abs() < 1e-4, "{}", back.canopy_height_m[5]);
        assert!((back.canopy_bulk_density_kg_per_m3[5] - 0.33).abs() < 1e-5);
        assert!((back.canopy_height_m[1] - 20.5).abs() < 1e-4, "other cells untouched");
        assert!(back.notices.iter().any(|n| n.contains("1 cells above 100 m")), "{:?}", back.notices);
    }

    #[test]
    fn header_problems() {
        let l = small();
        let e = parse_lcp(&with_header(&l, |h| h.crown_flag = 7), "m").unwrap_err();
        assert!(e[0].contains("crown fuels flag"), "{e:?}");
        let e = parse_lcp(&with_header(&l, |h| h.crown_flag = 20), "m").unwrap_err();
        assert!(e[0].contains("wrong band count: the cells hold 8"), "{e:?}");
        let e = parse_lcp(&with_header(&l, |h| h.grid_units = 1), "m").unwrap_err();
        assert!(e[0].contains("feet"), "{e:?}");
        let e = parse_lcp(&with_header(&l, |h| h.y_res = 10.0), "m").unwrap_err();
        assert!(e[0].contains("square"), "{e:?}");
        let e = parse_lcp(&with_header(&l, |h| h.west = f64::NAN), "m").unwrap_err();
        assert!(e[0].contains("georeference"), "{e:?}");
        let e = parse_lcp(&with_header(&l, |h| h.units[7] = 9), "m").unwrap_err();
        assert!(e[0].contains("canopy bulk density units: code 9"), "{e:?}");
        let e = parse_lcp(&with_header(&l, |h| (h.ncols, h.nrows) = (40_000, 25_000)), "m").unwrap_err();
        assert!(e[0].contains("georeference") || e[0].contains("truncated"), "{e:?}");
        let e = parse_lcp(&write_lcp(&l)[..HEADER_BYTES + 7], "m").unwrap_err();
        assert!(e[0].contains("truncated"), "{e:?}");
    }
}
