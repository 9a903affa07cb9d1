//! From decoded layers to a checked [`Landscape`]: the rules every reader shares (grid limits,
//! fuel codes, NODATA everywhere, slope and aspect derived when the file lacks them), so an
//! `.lcp` and a GeoTIFF with the same cells give the same landscape and the same messages.

use super::{terrain, Landscape, LandscapeGrid};
use crate::crs::Crs;
use std::collections::BTreeMap;

/// Bytes a landscape takes in memory per cell once read: eight 4-byte layers (the fuel layer is
/// held as f32 while it is checked) and the slope/aspect work arrays.
pub(crate) const LANDSCAPE_BYTES_PER_CELL: f64 = 8.0 * 4.0 + 2.0 * 4.0;

/// Problems of a grid as a file declares it, found before anything is allocated: axes integers
/// in [1, 10⁶], at most 10⁹ cells, a finite georeference and a cell size in (0, 1000 km].
pub fn check_grid(grid: &LandscapeGrid) -> Result<(), String> {
    use crate::limits::{MAX_DOMAIN_M, MAX_GRID_AXIS, MAX_GRID_CELLS};
    for (k, v) in [("columns", grid.ncols), ("rows", grid.nrows)] {
        if !(1.0..=MAX_GRID_AXIS).contains(&(v as f64)) {
            return Err(format!("{k}: must be between 1 and {MAX_GRID_AXIS} (the file declares {v})"));
        }
    }
    let cells = grid.ncols as f64 * grid.nrows as f64;
    if cells > MAX_GRID_CELLS {
        return Err(format!(
            "{} × {} = {cells:e} cells declared, more than {MAX_GRID_CELLS:e}",
            grid.ncols, grid.nrows
        ));
    }
    if !(grid.cell_m > 0.0 && grid.cell_m <= MAX_DOMAIN_M) {
        return Err(format!("cell size: must be > 0 and ≤ {MAX_DOMAIN_M} m (the file declares {})", grid.cell_m));
    }
    let edges = [grid.x_min_m, grid.y_min_m, grid.x_max_m(), grid.y_max_m()];
    if !edges.iter().all(|v| v.is_finite() && v.abs() < 1e12) {
        return Err(format!(
            "georeference: the corner ({}, {}) and cell size {} must be finite coordinates (|x|, |y| < 10¹²)",
            grid.x_min_m, grid.y_min_m, grid.cell_m
        ));
    }
    Ok(())
}

/// Error unless `cells` cells of `raw_bytes_per_cell` bytes as read, plus the landscape built
/// from them, fit the memory budget. The message is for a list under the file's name.
pub(crate) fn check_budget(grid: &LandscapeGrid, raw_bytes_per_cell: f64) -> Result<(), String> {
    let cells = grid.ncols as f64 * grid.nrows as f64;
    crate::budget::check(
        "declared size",
        &format!("a landscape of {} × {} cells", grid.ncols, grid.nrows),
        cells * (raw_bytes_per_cell + LANDSCAPE_BYTES_PER_CELL),
    )
    .map_err(|e| e.to_string())
}

/// Canopy layers as decoded, in the landscape's units.
pub(crate) struct Canopy {
    pub height_m: Vec<f32>,
    pub base_height_m: Vec<f32>,
    pub bulk_density_kg_per_m3: Vec<f32>,
}

/// The layers a reader decoded, NODATA as NaN, in the landscape's units; slope and aspect
/// `None` when the file does not have them.
pub(crate) struct Decoded {
    pub grid: LandscapeGrid,
    pub elevation_m: Vec<f32>,
    pub slope_pct: Option<Vec<f32>>,
    pub aspect_deg: Option<Vec<f32>>,
    /// Fuel model numbers as read (NaN: NODATA).
    pub fuel: Vec<f32>,
    /// `None`: the file has no canopy cover (0 % everywhere).
    pub canopy_cover_pct: Option<Vec<f32>>,
    pub canopy: Option<Canopy>,
    pub crs: Option<Crs>,
    pub notices: Vec<String>,
}

/// The notice of a landscape without a CRS.
pub(crate) const NO_CRS: &str = "no CRS: outputs stay in the file's coordinates, WGS84 copies are skipped";

/// Most distinct unknown fuel codes listed in one message.
const MAX_LISTED_CODES: usize = 8;

/// Check the decoded layers and build the landscape. Problems: fuel codes unknown to
/// [`crate::behave::fuel_models::lookup`] (0 is NODATA, allowed), NODATA in every fuel or
/// elevation cell, layers of the wrong length. Slope and aspect come from the elevation by
/// Horn's method when the file lacks them or has no data in them.
pub(crate) fn assemble(d: Decoded, source: &str) -> Result<Landscape, Vec<String>> {
    let n = d.grid.len();
    let mut problems = Vec::new();
    let mut notices = d.notices;
    let lens = [
        ("elevation", d.elevation_m.len()),
        ("fuel model", d.fuel.len()),
        ("slope", d.slope_pct.as_ref().map_or(n, Vec::len)),
        ("aspect", d.aspect_deg.as_ref().map_or(n, Vec::len)),
        ("canopy cover", d.canopy_cover_pct.as_ref().map_or(n, Vec::len)),
    ];
    for (name, len) in lens {
        if len != n {
            problems.push(format!("{name}: {len} cells, the grid has {n}"));
        }
    }
    if let Some(c) = &d.canopy {
        for (name, len) in [
            ("canopy height", c.height_m.len()),
            ("canopy base height", c.base_height_m.len()),
            ("canopy bulk density", c.bulk_density_kg_per_m3.len()),
        ] {
            if len != n {
                problems.push(format!("{name}: {len} cells, the grid has {n}"));
            }
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }

    let (fuel_model, fuel_nodata, unknown) = fuel_codes(&d.fuel);
    let mut unknown_message = None;
    if fuel_nodata == n {
        problems.push("fuel model: NODATA in every cell (nothing to burn or to check)".into());
    } else if fuel_nodata > 0 {
        notices.push(format!("fuel model: {fuel_nodata} cells without data, read as non-burnable"));
    }
    if !unknown.is_empty() {
        let listed: Vec<String> =
            unknown.iter().take(MAX_LISTED_CODES).map(|(code, count)| format!("{code} ({count} cells)")).collect();
        let more = if unknown.len() > MAX_LISTED_CODES {
            format!(" and {} more", unknown.len() - MAX_LISTED_CODES)
        } else {
            String::new()
        };
        let message = format!(
            "fuel model: unknown code(s) {}{more}; known: Anderson 1–13, Scott & Burgan 101–204, \
             non-burnable 91–99, 0 or NODATA, and custom models of a scenario file",
            listed.join(", ")
        );
        if unknown.keys().all(|k| k.parse::<u16>().is_ok()) {
            // whole numbers are not a problem of the file yet: a scenario's custom fuel models
            // may define them (`Landscape::require_known_fuels` is the check every command makes)
            unknown_message = Some(message);
        } else {
            problems.push(message);
        }
    }
    let elevation_nodata = d.elevation_m.iter().filter(|v| v.is_nan()).count();
    if elevation_nodata == n {
        problems.push("elevation: NODATA in every cell".into());
    }
    if !problems.is_empty() {
        return Err(problems);
    }

    let (slope_pct, aspect_deg) =
        slope_aspect(&d.grid, &d.elevation_m, d.slope_pct, d.aspect_deg, &fuel_model, &mut notices);
    if d.crs.is_none() && !notices.iter().any(|n| n.starts_with("CRS:")) {
        notices.push(NO_CRS.into());
    }
    let has_canopy = d.canopy.is_some();
    let canopy = d.canopy.unwrap_or_else(|| Canopy {
        height_m: vec![0.0; n],
        base_height_m: vec![0.0; n],
        bulk_density_kg_per_m3: vec![0.0; n],
    });
    Ok(Landscape {
        grid: d.grid,
        elevation_m: d.elevation_m,
        slope_pct,
        aspect_deg,
        fuel_model,
        canopy_cover_pct: d.canopy_cover_pct.unwrap_or_else(|| vec![0.0; n]),
        canopy_height_m: canopy.height_m,
        canopy_base_height_m: canopy.base_height_m,
        canopy_bulk_density_kg_per_m3: canopy.bulk_density_kg_per_m3,
        has_canopy,
        crs: d.crs,
        source: source.to_string(),
        notices,
        unknown_fuel_codes: unknown.keys().filter_map(|k| k.parse().ok()).collect(),
        unknown_fuel_message: unknown_message,
        header_latitude_deg: None,
    })
}

/// Slope and aspect: as decoded, with Horn's from the elevation for a layer the file lacks (or
/// holds no data in), and for burnable cells whose slope or aspect alone is NODATA.
fn slope_aspect(
    g: &LandscapeGrid,
    elevation_m: &[f32],
    slope_pct: Option<Vec<f32>>,
    aspect_deg: Option<Vec<f32>>,
    fuel: &[u16],
    notices: &mut Vec<String>,
) -> (Vec<f32>, Vec<f32>) {
    let all_nan = |v: &Option<Vec<f32>>| v.as_ref().is_none_or(|v| v.iter().all(|x| x.is_nan()));
    let (no_slope, no_aspect) = (all_nan(&slope_pct), all_nan(&aspect_deg));
    let mut slope = slope_pct.filter(|_| !no_slope).unwrap_or_default();
    let mut aspect = aspect_deg.filter(|_| !no_aspect).unwrap_or_default();
    let gaps =
        |v: &[f32]| (0..fuel.len()).filter(|&i| fuel[i] != 0 && v[i].is_nan() && !elevation_m[i].is_nan()).count();
    let holes = if no_slope || no_aspect { 0 } else { gaps(&slope) + gaps(&aspect) };
    if !(no_slope || no_aspect || holes > 0) {
        return (slope, aspect);
    }
    let (s, a) = terrain::slope_aspect_horn(elevation_m, g.ncols, g.nrows, g.cell_m);
    if no_slope || no_aspect {
        let which = match (no_slope, no_aspect) {
            (true, true) => "slope and aspect",
            (true, false) => "slope",
            _ => "aspect",
        };
        notices.push(format!("{which}: not in the file, derived from the elevation (Horn's method)"));
    }
    if no_slope {
        slope = s;
    } else {
        fill_burnable(&mut slope, &s, fuel);
    }
    if no_aspect {
        aspect = a;
    } else {
        fill_burnable(&mut aspect, &a, fuel);
    }
    if holes > 0 {
        notices.push(format!(
            "slope/aspect: {holes} NODATA values on burnable cells filled from the elevation (Horn's method)"
        ));
    }
    (slope, aspect)
}

/// NaN values of burnable cells replaced by the derived ones.
fn fill_burnable(v: &mut [f32], derived: &[f32], fuel: &[u16]) {
    for i in 0..v.len() {
        if fuel[i] != 0 && v[i].is_nan() {
            v[i] = derived[i];
        }
    }
}

/// Fuel numbers from the decoded values: (codes with NODATA as 0, NODATA cells, unknown codes
/// with their cell counts). A value that is not a whole number in [0, 65535] is unknown.
fn fuel_codes(values: &[f32]) -> (Vec<u16>, usize, BTreeMap<String, usize>) {
    // per code: 0 not yet seen, 1 a known model (or 0, no fuel), 2 unknown (a table, not a
    // map: it is asked once per cell)
    let mut known = vec![0u8; 1 << 16];
    let mut unknown: BTreeMap<String, usize> = BTreeMap::new();
    let mut nodata = 0;
    let codes = values
        .iter()
        .map(|&v| {
            if v.is_nan() {
                nodata += 1;
                return 0;
            }
            if !(v >= 0.0 && v <= u16::MAX as f32 && v.fract() == 0.0) {
                *unknown.entry(format!("{v}")).or_default() += 1;
                return 0;
            }
            let code = v as u16;
            if known[code as usize] == 0 {
                let ok = code == 0 || crate::behave::fuel_models::lookup(&code.to_string()).is_some();
                known[code as usize] = if ok { 1 } else { 2 };
            }
            if known[code as usize] == 2 {
                *unknown.entry(code.to_string()).or_default() += 1;
            }
            code
        })
        .collect();
    (codes, nodata, unknown)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize) -> LandscapeGrid {
        LandscapeGrid { ncols: n, nrows: n, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 }
    }

    fn decoded(fuel: Vec<f32>) -> Decoded {
        let n = fuel.len();
        let side = (n as f64).sqrt() as usize;
        Decoded {
            grid: grid(side),
            elevation_m: (0..n).map(|i| i as f32).collect(),
            slope_pct: None,
            aspect_deg: None,
            fuel,
            canopy_cover_pct: None,
            canopy: None,
            crs: None,
            notices: vec![],
        }
    }

    #[test]
    fn grids_outside_the_limits_are_refused() {
        assert!(check_grid(&grid(10)).is_ok());
        let big = LandscapeGrid { ncols: 100_000, nrows: 100_000, ..grid(1) };
        assert!(check_grid(&big).unwrap_err().contains("cells declared"));
        assert!(check_grid(&LandscapeGrid { cell_m: f64::NAN, ..grid(2) }).is_err());
        assert!(check_grid(&LandscapeGrid { x_min_m: f64::INFINITY, ..grid(2) }).is_err());
        assert!(check_grid(&LandscapeGrid { ncols: 0, ..grid(2) }).is_err());
    }

    #[test]
    fn unknown_codes_and_nodata_everywhere_are_problems() {
        let p = assemble(decoded(vec![102.0, 57.0, 57.0, 1.5]), "x").unwrap_err();
        assert!(p[0].contains("57 (2 cells)") && p[0].contains("1.5 (1 cells)"), "{p:?}");
        let p = assemble(decoded(vec![f32::NAN; 4]), "x").unwrap_err();
        assert!(p[0].contains("NODATA in every cell"), "{p:?}");
        let mut d = decoded(vec![102.0, 0.0, f32::NAN, 98.0]);
        d.slope_pct = Some(vec![f32::NAN, 5.0, f32::NAN, 5.0]);
        d.aspect_deg = Some(vec![90.0; 4]);
        let l = assemble(d, "x").unwrap();
        // cell 0 (burnable, slope NODATA) filled from the elevation, cell 2 (NODATA fuel) left
        assert!(l.slope_pct[0].is_finite() && l.slope_pct[2].is_nan(), "{:?}", l.slope_pct);
        assert!(l.notices.iter().any(|n| n.contains("1 NODATA values on burnable cells")), "{:?}", l.notices);
        let l = assemble(decoded(vec![102.0, 0.0, f32::NAN, 98.0]), "x").unwrap();
        assert_eq!(l.fuel_model, vec![102, 0, 0, 98]);
        assert!(l.notices.iter().any(|n| n.contains("derived from the elevation")));
        assert!(l.notices.iter().any(|n| n.contains("no CRS")));
        assert!(!l.has_canopy);
    }
}
