//! A short human summary of a landscape (what `firefront check FILE.lcp|FILE.tif` prints):
//! size, cell size, extent, CRS, fuels with their cell counts, the range of every layer.

use super::Landscape;
use crate::behave::fuel_models::{lookup, Fuel};
use std::collections::BTreeMap;
use std::fmt::Write;

/// (min, max, NODATA cells) of a layer; min and max NaN when every cell is NODATA.
pub fn range(values: &[f32]) -> (f32, f32, usize) {
    let mut lo = f32::INFINITY;
    let mut hi = f32::NEG_INFINITY;
    let mut nodata = 0;
    for &v in values {
        if v.is_nan() {
            nodata += 1;
        } else {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if lo > hi {
        (f32::NAN, f32::NAN, nodata)
    } else {
        (lo, hi, nodata)
    }
}

/// Fuel codes present with their cell counts, in code order.
pub fn fuel_counts(l: &Landscape) -> BTreeMap<u16, usize> {
    let mut m = BTreeMap::new();
    for &f in &l.fuel_model {
        *m.entry(f).or_default() += 1;
    }
    m
}

/// The short code of a fuel number (`GR2`, `NB8`), `NODATA` for 0, `?` when unknown.
pub fn fuel_code(number: u16) -> String {
    if number == 0 {
        return "NODATA".into();
    }
    match lookup(&number.to_string()) {
        Some(Fuel::Burnable(m)) => m.code,
        Some(Fuel::NonBurnable { code, .. }) => code.to_string(),
        None => "?".into(),
    }
}

/// `v` with at most three decimals, for reading (truncated: an aspect of 359.9998 shows as
/// 359.999, not 360).
fn round3(v: f32) -> f64 {
    (v as f64 * 1000.0).floor() / 1000.0
}

/// The summary, several lines, the first naming the source.
pub fn summary(l: &Landscape) -> String {
    let g = &l.grid;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: landscape of {} × {} cells of {} m ({:.2} km × {:.2} km)",
        l.source,
        g.ncols,
        g.nrows,
        g.cell_m,
        g.ncols as f64 * g.cell_m / 1000.0,
        g.nrows as f64 * g.cell_m / 1000.0
    );
    let _ = writeln!(s, "  extent: x {} to {} m, y {} to {} m", g.x_min_m, g.x_max_m(), g.y_min_m, g.y_max_m());
    let _ = writeln!(s, "  CRS: {}", l.crs.as_ref().map_or("none".to_string(), |c| c.name.clone()));
    let fuels: Vec<String> = fuel_counts(l).iter().map(|(&f, &n)| format!("{} {f}: {n}", fuel_code(f))).collect();
    let _ = writeln!(s, "  fuels (code: cells): {}", fuels.join(", "));
    let mut layers: Vec<(&str, &[f32])> = vec![
        ("elevation_m", &l.elevation_m),
        ("slope_pct", &l.slope_pct),
        ("aspect_deg", &l.aspect_deg),
        ("canopy_cover_pct", &l.canopy_cover_pct),
    ];
    if l.has_canopy {
        layers.push(("canopy_height_m", &l.canopy_height_m));
        layers.push(("canopy_base_height_m", &l.canopy_base_height_m));
        layers.push(("canopy_bulk_density_kg_per_m3", &l.canopy_bulk_density_kg_per_m3));
    } else {
        let _ = writeln!(s, "  canopy: none (no canopy height, base height, bulk density)");
    }
    for (name, v) in layers {
        let (lo, hi, nodata) = range(v);
        let nd = if nodata > 0 { format!(" ({nodata} NODATA)") } else { String::new() };
        let _ = writeln!(s, "  {name}: {} to {}{nd}", round3(lo), round3(hi));
    }
    for n in &l.notices {
        let _ = writeln!(s, "  notice: {n}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::landscape::LandscapeGrid;

    #[test]
    fn summary_names_fuels_and_ranges() {
        let grid = LandscapeGrid { ncols: 2, nrows: 1, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
        let mut l = Landscape::uniform(grid, 102, 10.0, 180.0);
        l.fuel_model[1] = 98;
        l.elevation_m = vec![5.0, f32::NAN];
        let s = summary(&l);
        assert!(s.contains("GR2 102: 1") && s.contains("NB8 98: 1"), "{s}");
        assert!(s.contains("elevation_m: 5 to 5 (1 NODATA)"), "{s}");
        assert!(s.contains("CRS: none"), "{s}");
        assert_eq!(fuel_code(0), "NODATA");
        assert_eq!(fuel_code(57), "?");
    }
}
