//! ESRI ASCII grids of a forecast's cell values (burn probability, arrival times), rows north
//! to south as the format wants.

use crate::geometry::grid::GridSpec;
use crate::output::fmt_f64;

/// ESRI ASCII grid text of `values` on `window` (`(c0, c1, r0, r1)` of `g`); NaN → NODATA.
pub fn esri_ascii(g: &GridSpec, window: (usize, usize, usize, usize), values: &[f32], decimals: usize) -> String {
    let (c0, c1, r0, r1) = window;
    let sub = g.crop(c0, c1, r0, r1);
    let mut s = format!(
        "ncols {}\nnrows {}\nxllcorner {}\nyllcorner {}\ncellsize {}\nNODATA_value -9999\n",
        sub.nx,
        sub.ny,
        fmt_f64(sub.x0_m),
        fmt_f64(sub.y0_m),
        fmt_f64(sub.cell_m)
    );
    for r in (r0..r1).rev() {
        let row: Vec<String> = (c0..c1)
            .map(|c| {
                let v = values[r * g.nx + c];
                if v.is_nan() {
                    "-9999".to_string()
                } else {
                    format!("{v:.decimals$}")
                }
            })
            .collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn esri_rows_run_north_to_south() {
        let g = GridSpec { nx: 2, ny: 2, x0_m: 0.0, y0_m: 0.0, cell_m: 5.0 };
        let s = esri_ascii(&g, (0, 2, 0, 2), &[1.0, 2.0, 3.0, f32::NAN], 1);
        assert!(s.ends_with("3.0 -9999\n1.0 2.0\n"), "{s}");
        let r = crate::field::Raster::parse_esri_ascii(&s).unwrap();
        use crate::field::Field;
        assert_eq!(r.value(2.0, 2.0, 0.0), 1.0);
        assert_eq!(r.value(2.0, 7.0, 0.0), 3.0);
    }
}
