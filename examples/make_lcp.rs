//! Write the landscapes of the FARSITE comparison (docs/farsite-comparison.md) as FARSITE `.lcp`
//! files, with firefront's own writer (`landscape::lcp::write_lcp`).
//!
//! ```text
//! cargo run --release --example make_lcp -- OUT_DIR
//! ```
//! Writes `OUT_DIR/flat.lcp` (300 × 300 cells of 30 m, GR2, flat), `OUT_DIR/slope30.lcp` (the
//! same grid, GR2 on a uniform 30 % slope facing south, the elevation band level: see below) and `OUT_DIR/demo.lcp` (the built-in demo landscape: hills, a lake,
//! a fuel mosaic and canopy) and `OUT_DIR/crown.lcp` (the flat grid under a closed timber
//! canopy with low crowns, TU5: an active crown fire at a strong wind).

use firefront::landscape::lcp::write_lcp;
use firefront::landscape::{Landscape, LandscapeGrid};
use std::path::PathBuf;

fn main() {
    let out: PathBuf = std::env::args().nth(1).unwrap_or_else(|| "out/farsite-lcp".into()).into();
    std::fs::create_dir_all(&out).expect("create the output directory");
    let grid = LandscapeGrid { ncols: 300, nrows: 300, x_min_m: 500_000.0, y_min_m: 4_100_000.0, cell_m: 30.0 };

    let flat = Landscape::uniform(grid, 102, 0.0, 0.0);
    write(&out, "flat", &flat);

    // The slope band says 30 % facing south; the elevation band is kept level (500 m) on
    // purpose: FARSITE adjusts temperature and humidity by elevation (lapse rates) before it
    // conditions the dead fuel moistures, and a real 30 % ramp over 9 km (2.7 km of relief) gave
    // 1-h moistures from 4.4 % to 8.6 % across it. Neither model takes its spread slope from
    // the elevation band when a slope band is given.
    let mut slope = Landscape::uniform(grid, 102, 30.0, 180.0);
    slope.elevation_m.iter_mut().for_each(|z| *z = 500.0);
    write(&out, "slope30", &slope);

    write(&out, "demo", &Landscape::demo());

    // Timber-understory fuel under a canopy with low crowns: at a 20-mph 20-ft wind the surface
    // head fire (710 kW/m) exceeds Van Wagner's critical intensity (476 kW/m) and the crown rate
    // (19 m/min) the critical active rate (3 / CBD = 15 m/min), so the head fire crowns.
    let mut crown = Landscape::uniform(grid, 165, 0.0, 0.0);
    crown.canopy_cover_pct.iter_mut().for_each(|v| *v = 50.0);
    crown.canopy_height_m.iter_mut().for_each(|v| *v = 15.0);
    crown.canopy_base_height_m.iter_mut().for_each(|v| *v = 2.0);
    crown.canopy_bulk_density_kg_per_m3.iter_mut().for_each(|v| *v = 0.2);
    crown.has_canopy = true;
    write(&out, "crown", &crown);
    // the same stand with 2.3-m crown bases: the crowns light from 1.21 m/min of surface travel,
    // well between the flank's rate of travel (0.92) and the head's (1.46); at 2 m (0.98) the
    // flanks sit just under it and the crowning sector turns on a few percent of surface rate
    crown.canopy_base_height_m.iter_mut().for_each(|v| *v = 2.3);
    write(&out, "crown23", &crown);
    // the 2-m stand on slope30's plane (30 % facing south, elevation level as there)
    crown.canopy_base_height_m.iter_mut().for_each(|v| *v = 2.0);
    crown.slope_pct.iter_mut().for_each(|v| *v = 30.0);
    crown.aspect_deg.iter_mut().for_each(|v| *v = 180.0);
    crown.elevation_m.iter_mut().for_each(|z| *z = 500.0);
    write(&out, "crownslope", &crown);
    // the 2-m stand, flat, with a sparse canopy (0.05 kg/m³): the head fire lights the crowns
    // (710 against 476 kW/m) but no crown fire can be active (3 / CBD = 60 m/min, the crown rate
    // 19): a passive crown fire, where the methods differ in how fast it spreads
    crown.slope_pct.iter_mut().for_each(|v| *v = 0.0);
    crown.aspect_deg.iter_mut().for_each(|v| *v = 0.0);
    crown.elevation_m.iter_mut().for_each(|z| *z = 0.0);
    crown.canopy_bulk_density_kg_per_m3.iter_mut().for_each(|v| *v = 0.05);
    write(&out, "crownsparse", &crown);
}

fn write(dir: &std::path::Path, name: &str, l: &Landscape) {
    let path = dir.join(format!("{name}.lcp"));
    std::fs::write(&path, write_lcp(l)).expect("write the .lcp");
    let g = l.grid;
    println!(
        "{}: {} x {} cells of {} m, x {}..{}, y {}..{}",
        path.display(),
        g.ncols,
        g.nrows,
        g.cell_m,
        g.x_min_m,
        g.x_max_m(),
        g.y_min_m,
        g.y_max_m()
    );
}
