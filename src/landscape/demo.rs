//! The built-in demo landscape (`--landscape demo`): generated on the fly, no file, the same
//! values every time.
//!
//! 200 × 200 cells of 30 m (6 km × 6 km) in NAD83 / CONUS Albers (EPSG:5070), where LANDFIRE's
//! grids are, at foothill coordinates in the northern Sierra Nevada. Three smooth hills on a
//! ground that rises to the north-east; a lake of about 6 ha (NB8, fuel 98) in the valley south
//! of the centre, which a fire lit west of it wraps around; grass (GR2, 102) on the low ground,
//! shrub (SH5, 145) on the lower slopes, timber understory (TU5, 165) and timber litter (TL3,
//! 183) on the hills, and a band of Anderson's model 10 on the northern hill; canopy layers where
//! there is timber. Slope and aspect come from the elevation by Horn's method.

use super::{terrain, Landscape, LandscapeGrid};

/// Cells per side.
pub const DEMO_CELLS: usize = 200;
/// Cell size, m.
pub const DEMO_CELL_M: f64 = 30.0;
/// South-west corner in EPSG:5070, m (a multiple of 30 m, on LANDFIRE's grid).
pub const DEMO_X_MIN_M: f64 = -2_100_000.0;
pub const DEMO_Y_MIN_M: f64 = 2_040_000.0;
/// The lake: centre (m from the south-west corner) and semi-axes, m.
pub const DEMO_LAKE_CENTRE_M: (f64, f64) = (3300.0, 2400.0);
pub const DEMO_LAKE_SEMI_AXES_M: (f64, f64) = (160.0, 120.0);

/// Where a demo fire starts when no ignition is given, m from the south-west corner: on grass
/// south-west of the lake, so the default wind (from the south-west) drives it around the lake.
pub const DEMO_IGNITION_M: (f64, f64) = (2700.0, 1800.0);

/// (x, y) m from the south-west corner, height m, σ m of each hill.
const HILLS: [(f64, f64, f64, f64); 3] =
    [(1500.0, 4300.0, 380.0, 700.0), (4400.0, 4000.0, 450.0, 900.0), (4200.0, 1200.0, 220.0, 600.0)];

const GR2: u16 = 102;
const SH5: u16 = 145;
const TU5: u16 = 165;
const TL3: u16 = 183;
const FM10: u16 = 10;
const NB8_WATER: u16 = 98;

/// Ground elevation (before the lake is levelled), m, at (x, y) m from the south-west corner.
fn ground_m(x: f64, y: f64) -> f64 {
    let mut z = 420.0 + 0.012 * x + 0.018 * y;
    for (hx, hy, h, s) in HILLS {
        let d2 = (x - hx).powi(2) + (y - hy).powi(2);
        z += h * (-d2 / (2.0 * s * s)).exp();
    }
    // a shallow valley running east–west through the lake
    z -= 25.0 * (-(y - DEMO_LAKE_CENTRE_M.1).powi(2) / (2.0 * 500.0f64.powi(2))).exp();
    z
}

fn in_lake(x: f64, y: f64) -> bool {
    let (cx, cy) = DEMO_LAKE_CENTRE_M;
    let (a, b) = DEMO_LAKE_SEMI_AXES_M;
    ((x - cx) / a).powi(2) + ((y - cy) / b).powi(2) <= 1.0
}

impl Landscape {
    /// The demo landscape (see the module documentation), in EPSG:5070 (`None`, with the usual
    /// notice, only if the CRS module cannot build that CRS).
    pub fn demo() -> Landscape {
        let n = DEMO_CELLS;
        let grid =
            LandscapeGrid { ncols: n, nrows: n, x_min_m: DEMO_X_MIN_M, y_min_m: DEMO_Y_MIN_M, cell_m: DEMO_CELL_M };
        let lake_level_m = ground_m(DEMO_LAKE_CENTRE_M.0, DEMO_LAKE_CENTRE_M.1);
        let local = |c: usize, r: usize| ((c as f64 + 0.5) * DEMO_CELL_M, ((n - r) as f64 - 0.5) * DEMO_CELL_M);
        let mut elevation_m = Vec::with_capacity(n * n);
        for r in 0..n {
            for c in 0..n {
                let (x, y) = local(c, r);
                let z = if in_lake(x, y) { lake_level_m } else { ground_m(x, y) };
                // whole decimetres: the same values after an .lcp round trip would be metres
                elevation_m.push(((z * 10.0).round() / 10.0) as f32);
            }
        }
        let (slope_pct, aspect_deg) = terrain::slope_aspect_horn(&elevation_m, n, n, DEMO_CELL_M);
        let mut fuel_model = Vec::with_capacity(n * n);
        let mut cover = Vec::with_capacity(n * n);
        let mut height = Vec::with_capacity(n * n);
        let mut base = Vec::with_capacity(n * n);
        let mut density = Vec::with_capacity(n * n);
        for r in 0..n {
            for c in 0..n {
                let (x, y) = local(c, r);
                let z = elevation_m[r * n + c] as f64;
                let above_valley = z - (420.0 + 0.012 * x + 0.018 * y);
                let fuel = if in_lake(x, y) {
                    NB8_WATER
                } else if above_valley < 40.0 {
                    GR2
                } else if above_valley < 110.0 {
                    SH5
                } else if y > 3800.0 && (x - 1500.0).abs() < 250.0 {
                    FM10
                } else if aspect_deg[r * n + c] > 270.0 || aspect_deg[r * n + c] < 90.0 {
                    TU5 // north-facing slopes hold the denser timber
                } else {
                    TL3
                };
                let (cc, ch, cbh, cbd) = match fuel {
                    TU5 => (70.0, 22.0, 2.0, 0.15),
                    FM10 => (65.0, 25.0, 1.5, 0.18),
                    TL3 => (50.0, 18.0, 4.0, 0.08),
                    _ => (0.0, 0.0, 0.0, 0.0),
                };
                fuel_model.push(fuel);
                cover.push(cc);
                height.push(ch);
                base.push(cbh);
                density.push(cbd);
            }
        }
        let crs = crate::crs::Crs::from_epsg(5070).ok();
        let mut notices = Vec::new();
        if crs.is_none() {
            notices.push(super::assemble::NO_CRS.into());
        }
        Landscape {
            grid,
            elevation_m,
            slope_pct,
            aspect_deg,
            fuel_model,
            canopy_cover_pct: cover,
            canopy_height_m: height,
            canopy_base_height_m: base,
            canopy_bulk_density_kg_per_m3: density,
            has_canopy: true,
            crs,
            source: "demo".into(),
            notices,
            unknown_fuel_codes: Vec::new(),
            unknown_fuel_message: None,
            header_latitude_deg: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn demo_has_hills_a_lake_and_several_fuels() {
        let l = Landscape::demo();
        assert_eq!(l, Landscape::demo(), "deterministic");
        assert_eq!(l.grid.len(), DEMO_CELLS * DEMO_CELLS);
        let count = |f: u16| l.fuel_model.iter().filter(|&&x| x == f).count();
        let lake_ha = count(NB8_WATER) as f64 * DEMO_CELL_M * DEMO_CELL_M / 1e4;
        assert!((3.0..=10.0).contains(&lake_ha), "lake {lake_ha} ha");
        for f in [GR2, SH5, TU5, TL3, FM10] {
            assert!(count(f) > 200, "fuel {f}: {} cells", count(f));
            assert!(crate::behave::fuel_models::lookup(&f.to_string()).is_some());
        }
        let (lo, hi) = l.elevation_m.iter().fold((f32::MAX, f32::MIN), |(a, b), &z| (a.min(z), b.max(z)));
        assert!(hi - lo > 200.0, "relief {lo}..{hi}");
        let max_slope = l.slope_pct.iter().copied().fold(0.0f32, f32::max);
        assert!((20.0..150.0).contains(&max_slope), "max slope {max_slope}");
        // the lake is flat and surrounded by burnable ground on every side
        let g = &l.grid;
        let (cx, cy) = (DEMO_X_MIN_M + DEMO_LAKE_CENTRE_M.0, DEMO_Y_MIN_M + DEMO_LAKE_CENTRE_M.1);
        let i = g.index(cx, cy).unwrap();
        assert_eq!(l.fuel_model[i], NB8_WATER);
        assert!(l.slope_pct[i] < 0.5);
        for (dx, dy) in [(400.0, 0.0), (-400.0, 0.0), (0.0, 300.0), (0.0, -300.0)] {
            let j = g.index(cx + dx, cy + dy).unwrap();
            assert_ne!(l.fuel_model[j], NB8_WATER);
        }
        // canopy only where there is timber
        for k in 0..g.len() {
            let timber = matches!(l.fuel_model[k], TU5 | TL3 | FM10);
            assert_eq!(l.canopy_cover_pct[k] > 0.0, timber);
        }
    }
}
