//! Slope and aspect from an elevation grid by Horn's (1981) method, the 3 × 3 finite
//! difference that GDAL's `gdaldem`, ArcGIS and FARSITE's landscape tools use.
//!
//! Slope in percent (rise/run × 100); aspect the direction the slope faces (downslope),
//! degrees clockwise from north in [0, 360), 0 on flat cells. Rows run north to south, as in
//! the landscape files. At the grid's edges and next to NODATA a missing neighbour is
//! extrapolated linearly through the centre from the opposite neighbour (exact on planes; a
//! corner's from its two axis neighbours), or takes the centre's value when nothing is left; a NODATA centre gives NaN.

/// (slope %, aspect °) of every cell of a row-major `ncols × nrows` elevation grid (row 0
/// north) of square cells of `cell_m`. NaN elevations are NODATA.
pub fn slope_aspect_horn(elevation_m: &[f32], ncols: usize, nrows: usize, cell_m: f64) -> (Vec<f32>, Vec<f32>) {
    let n = ncols * nrows;
    let mut slope = vec![f32::NAN; n];
    let mut aspect = vec![f32::NAN; n];
    if elevation_m.len() != n || !(cell_m > 0.0) {
        return (slope, aspect);
    }
    let at = |c: isize, r: isize| -> Option<f64> {
        if c < 0 || r < 0 || c >= ncols as isize || r >= nrows as isize {
            return None;
        }
        let v = elevation_m[r as usize * ncols + c as usize] as f64;
        (!v.is_nan()).then_some(v)
    };
    for r in 0..nrows {
        for c in 0..ncols {
            let i = r * ncols + c;
            let e = elevation_m[i] as f64;
            if e.is_nan() {
                continue;
            }
            let (ci, ri) = (c as isize, r as isize);
            // a missing neighbour is extrapolated through the centre from the opposite one
            // (exact on a plane), or takes the centre's value when both are missing
            let axis = |dc: isize, dr: isize| {
                at(ci + dc, ri + dr).or_else(|| at(ci - dc, ri - dr).map(|o| 2.0 * e - o)).unwrap_or(e)
            };
            // a diagonal with both ends missing (a corner) from the two axis neighbours
            let z = |dc: isize, dr: isize| {
                if dc == 0 || dr == 0 {
                    return axis(dc, dr);
                }
                at(ci + dc, ri + dr)
                    .or_else(|| at(ci - dc, ri - dr).map(|o| 2.0 * e - o))
                    .unwrap_or_else(|| axis(dc, 0) + axis(0, dr) - e)
            };
            // a b c / d e f / g h i, row above (north) first
            let (a, b, cc) = (z(-1, -1), z(0, -1), z(1, -1));
            let (d, f) = (z(-1, 0), z(1, 0));
            let (g, h, ii) = (z(-1, 1), z(0, 1), z(1, 1));
            let dz_dx = ((cc + 2.0 * f + ii) - (a + 2.0 * d + g)) / (8.0 * cell_m);
            let dz_dy_north = ((a + 2.0 * b + cc) - (g + 2.0 * h + ii)) / (8.0 * cell_m);
            let (s, asp) = slope_aspect_from_gradient(dz_dx, dz_dy_north);
            slope[i] = s as f32;
            aspect[i] = asp as f32;
        }
    }
    (slope, aspect)
}

/// (slope %, aspect °) of a plane whose elevation rises by `dz_dx` per metre east and
/// `dz_dy_north` per metre north. Aspect is the downslope direction, clockwise from north;
/// 0 on a flat plane.
pub fn slope_aspect_from_gradient(dz_dx: f64, dz_dy_north: f64) -> (f64, f64) {
    let rise = dz_dx.hypot(dz_dy_north);
    if !(rise > 1e-12) {
        return (0.0, 0.0);
    }
    // downslope = −gradient; azimuth = atan2(east, north)
    let az = (-dz_dx).atan2(-dz_dy_north).to_degrees();
    let az = if az < 0.0 { az + 360.0 } else { az + 0.0 }; // + 0.0: no −0
    (rise * 100.0, if az >= 360.0 { 0.0 } else { az })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane z = gx·x + gy·y sampled at cell centres (row 0 north).
    fn plane(gx: f64, gy: f64, n: usize, cell: f64) -> Vec<f32> {
        let mut z = Vec::new();
        for r in 0..n {
            for c in 0..n {
                let x = (c as f64 + 0.5) * cell;
                let y = ((n - r) as f64 - 0.5) * cell;
                z.push((1000.0 + gx * x + gy * y) as f32);
            }
        }
        z
    }

    #[test]
    fn plane_rising_north_faces_south_at_100_percent() {
        let (s, a) = slope_aspect_horn(&plane(0.0, 1.0, 5, 30.0), 5, 5, 30.0);
        for i in 0..25 {
            assert!((s[i] - 100.0).abs() < 1e-3, "slope {} at {i}", s[i]);
            assert!((a[i] - 180.0).abs() < 1e-3, "aspect {} at {i}", a[i]);
        }
    }

    #[test]
    fn planes_in_every_direction() {
        // (gx, gy) → downslope azimuth
        for (gx, gy, az) in [(-0.3, 0.0, 90.0), (0.3, 0.0, 270.0), (0.0, -0.3, 0.0), (-0.2, -0.2, 45.0)] {
            let (s, a) = slope_aspect_horn(&plane(gx, gy, 4, 10.0), 4, 4, 10.0);
            let want = 100.0 * gx.hypot(gy);
            assert!((s[5] as f64 - want).abs() < 1e-2, "slope {} want {want}", s[5]);
            assert!((a[5] as f64 - az).abs() < 1e-2, "aspect {} want {az}", a[5]);
        }
    }

    #[test]
    fn flat_and_nodata() {
        let mut z = vec![500.0f32; 9];
        z[4] = f32::NAN;
        let (s, a) = slope_aspect_horn(&z, 3, 3, 30.0);
        assert!(s[4].is_nan() && a[4].is_nan());
        assert_eq!((s[0], a[0]), (0.0, 0.0));
        let (s, _) = slope_aspect_horn(&z, 4, 3, 30.0); // wrong length: all NODATA
        assert!(s.iter().all(|v| v.is_nan()));
    }
}
