//! A regular grid of square cells and the scan conversion of rings onto it (a cell is covered
//! when its centre is inside the ring, even-odd rule).

use crate::math::{ceil_i64, floor_i64, Point};

/// A regular grid of square cells; row 0 is the southern-most row here (ESRI output flips it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSpec {
    pub nx: usize,
    pub ny: usize,
    /// South-west corner, m.
    pub x0_m: f64,
    pub y0_m: f64,
    pub cell_m: f64,
}

impl GridSpec {
    /// Cells of `cell_m` covering `[0, domain_m]²`.
    pub fn covering_domain(domain_m: f64, cell_m: f64) -> Self {
        let n = ((domain_m / cell_m).ceil() as usize).max(1);
        Self { nx: n, ny: n, x0_m: 0.0, y0_m: 0.0, cell_m }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// True when the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Centre of cell (ix, iy).
    pub fn centre(&self, ix: usize, iy: usize) -> Point {
        crate::math::pt(self.x0_m + (ix as f64 + 0.5) * self.cell_m, self.y0_m + (iy as f64 + 0.5) * self.cell_m)
    }

    /// The sub-grid of columns `c0..c1`, rows `r0..r1`.
    pub fn crop(&self, c0: usize, c1: usize, r0: usize, r1: usize) -> Self {
        Self {
            nx: c1 - c0,
            ny: r1 - r0,
            x0_m: self.x0_m + c0 as f64 * self.cell_m,
            y0_m: self.y0_m + r0 as f64 * self.cell_m,
            cell_m: self.cell_m,
        }
    }
}

/// Call `span(row, col_start, col_end)` for every run of cells whose centre is inside `ring`
/// (even-odd rule, the half-open crossing rule of [`crate::geometry::contains_point`]).
pub fn rasterize(ring: &[Point], g: &GridSpec, mut span: impl FnMut(usize, usize, usize)) {
    let n = ring.len();
    if n < 3 || g.is_empty() {
        return;
    }
    let (lo, hi) = crate::geometry::bbox(ring);
    // rows whose centre y lies in [lo.y, hi.y]
    let r0 = ceil_i64((lo.y - g.y0_m) / g.cell_m - 0.5).max(0) as usize;
    let r1i = floor_i64((hi.y - g.y0_m) / g.cell_m - 0.5);
    if r1i < 0 || r0 >= g.ny {
        return;
    }
    let r1 = (r1i as usize).min(g.ny - 1);
    if r0 > r1 {
        return;
    }
    let mut xs: Vec<(u32, f64)> = Vec::with_capacity(2 * (r1 - r0 + 1));
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        if a.y == b.y {
            continue;
        }
        let (ylo, yhi) = if a.y < b.y { (a.y, b.y) } else { (b.y, a.y) };
        // rows with centre yc: ylo ≤ yc < yhi  ⇔  (a.y > yc) != (b.y > yc)
        let ra = ceil_i64((ylo - g.y0_m) / g.cell_m - 0.5).max(r0 as i64) as usize;
        let rb_i = ceil_i64((yhi - g.y0_m) / g.cell_m - 0.5).saturating_sub(1);
        if rb_i < ra as i64 {
            continue;
        }
        let rb = (rb_i as usize).min(r1);
        for r in ra..=rb {
            let yc = g.y0_m + (r as f64 + 0.5) * g.cell_m;
            if (a.y > yc) == (b.y > yc) {
                continue; // rounding at the ends
            }
            let x = a.x + (yc - a.y) / (b.y - a.y) * (b.x - a.x);
            xs.push((r as u32, x));
        }
    }
    // the crossings by row (a counting sort: rows are consecutive integers), then by x within
    // each row (a handful each), instead of one comparison sort of them all
    let rows = r1 - r0 + 1;
    let mut start = vec![0usize; rows + 1];
    for &(r, _) in &xs {
        start[r as usize - r0 + 1] += 1;
    }
    for i in 0..rows {
        start[i + 1] += start[i];
    }
    let mut next = start.clone();
    let mut by_row = vec![0.0f64; xs.len()];
    for &(r, x) in &xs {
        let i = r as usize - r0;
        by_row[next[i]] = x;
        next[i] += 1;
    }
    let col = |x: f64| ceil_i64((x - g.x0_m) / g.cell_m - 0.5).clamp(0, g.nx as i64) as usize;
    for i in 0..rows {
        let row = &mut by_row[start[i]..start[i + 1]];
        if row.len() == 2 {
            // the common row (one span): no call into the sort
            if row[0].total_cmp(&row[1]).is_gt() {
                row.swap(0, 1);
            }
        } else {
            row.sort_unstable_by(f64::total_cmp);
        }
        // centres with xa ≤ xc < xb, crossings taken in pairs (an odd one out, from rounding at
        // a vertex, is dropped)
        for pair in row.chunks_exact(2) {
            let (c0, c1) = (col(pair[0]), col(pair[1]));
            if c1 > c0 {
                span(r0 + i, c0, c1);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{contains_point, regular_polygon};
    use crate::math::pt;

    #[test]
    fn rasterize_agrees_with_point_in_polygon() {
        let g = GridSpec { nx: 60, ny: 50, x0_m: -30.0, y0_m: -20.0, cell_m: 2.0 };
        let mut ring = regular_polygon(pt(10.0, 15.0), 35.0, 7);
        ring.push(pt(0.0, 0.0)); // a concave notch
        let mut inside = vec![false; g.len()];
        rasterize(&ring, &g, |r, c0, c1| {
            for c in c0..c1 {
                assert!(!inside[r * g.nx + c], "cell filled twice");
                inside[r * g.nx + c] = true;
            }
        });
        for r in 0..g.ny {
            for c in 0..g.nx {
                assert_eq!(inside[r * g.nx + c], contains_point(&ring, g.centre(c, r)), "cell ({c}, {r})");
            }
        }
    }

    proptest::proptest! {
        /// Any ring (random vertices: concave, self-intersecting, partly off the grid): every
        /// cell is covered once exactly when its centre is inside by the even-odd rule.
        #[test]
        fn rasterize_agrees_with_point_in_polygon_on_any_ring(
            pts in proptest::collection::vec((-40.0f64..140.0, -40.0f64..140.0), 3..40),
        ) {
            let g = GridSpec { nx: 40, ny: 35, x0_m: 0.0, y0_m: 0.0, cell_m: 2.5 };
            let ring: Vec<_> = pts.iter().map(|&(x, y)| pt(x, y)).collect();
            let mut inside = vec![0u8; g.len()];
            rasterize(&ring, &g, |r, c0, c1| {
                for c in c0..c1 {
                    inside[r * g.nx + c] += 1;
                }
            });
            for r in 0..g.ny {
                for c in 0..g.nx {
                    let want = contains_point(&ring, g.centre(c, r)) as u8;
                    proptest::prop_assert_eq!(inside[r * g.nx + c], want, "cell ({}, {})", c, r);
                }
            }
        }
    }

    #[test]
    fn square_covers_the_expected_cells() {
        let g = GridSpec::covering_domain(100.0, 10.0);
        let sq = vec![pt(20.0, 20.0), pt(50.0, 20.0), pt(50.0, 40.0), pt(20.0, 40.0)];
        let mut n = 0;
        rasterize(&sq, &g, |_, c0, c1| n += c1 - c0);
        assert_eq!(n, 3 * 2);
    }
}
