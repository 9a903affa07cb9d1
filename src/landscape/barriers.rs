//! Barriers (fuel breaks, roads, rivers) on the landscape's grid: the cells a barrier line
//! crosses, and the cells of a barrier polygon (centre inside, or crossed by its edge), become
//! non-burnable. A line therefore blocks the fire over at least one cell's width, as a
//! rasterised barrier does in FARSITE and FlamMap.

use crate::geometry::ring::contains_point;
use crate::landscape::LandscapeGrid;
use crate::math::{pt, Point};
use std::collections::BTreeSet;

/// The cells (row-major, row 0 north) segment a→b passes through, clipped to the grid.
pub fn segment_cells(grid: &LandscapeGrid, a: Point, b: Point, out: &mut BTreeSet<usize>) {
    let u = |p: Point| ((p.x - grid.x_min_m) / grid.cell_m, (grid.y_max_m() - p.y) / grid.cell_m);
    let (u0, v0) = u(a);
    let (u1, v1) = u(b);
    if !(u0.is_finite() && v0.is_finite() && u1.is_finite() && v1.is_finite()) {
        return;
    }
    // sample at a quarter cell: every cell the segment enters gets a sample inside it, except
    // corner grazes, which a barrier a cell wide does not need
    let steps = ((u1 - u0).abs().max((v1 - v0).abs()) * 4.0).ceil().clamp(1.0, 4.0e6) as usize;
    for k in 0..=steps {
        let t = k as f64 / steps as f64;
        let (c, r) = ((u0 + t * (u1 - u0)).floor(), (v0 + t * (v1 - v0)).floor());
        if c >= 0.0 && r >= 0.0 && c < grid.ncols as f64 && r < grid.nrows as f64 {
            out.insert(r as usize * grid.ncols + c as usize);
        }
    }
}

/// The cells of barrier lines and polygons.
pub fn barrier_cells(grid: &LandscapeGrid, lines: &[Vec<Point>], polygons: &[Vec<Point>]) -> BTreeSet<usize> {
    let mut out = BTreeSet::new();
    for l in lines {
        for w in l.windows(2) {
            segment_cells(grid, w[0], w[1], &mut out);
        }
    }
    for ring in polygons {
        let n = ring.len();
        for i in 0..n {
            segment_cells(grid, ring[i], ring[(i + 1) % n], &mut out);
        }
        let (lo, hi) = crate::geometry::bbox(ring);
        let c0 = (((lo.x - grid.x_min_m) / grid.cell_m).floor().max(0.0)) as usize;
        let c1 = (((hi.x - grid.x_min_m) / grid.cell_m).ceil().max(0.0) as usize).min(grid.ncols);
        let r0 = (((grid.y_max_m() - hi.y) / grid.cell_m).floor().max(0.0)) as usize;
        let r1 = (((grid.y_max_m() - lo.y) / grid.cell_m).ceil().max(0.0) as usize).min(grid.nrows);
        for row in r0..r1 {
            for col in c0..c1 {
                let (x, y) = grid.centre(col, row);
                if contains_point(ring, pt(x, y)) {
                    out.insert(row * grid.ncols + col);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_blocks_every_cell_it_crosses() {
        let g = LandscapeGrid { ncols: 10, nrows: 10, x_min_m: 0.0, y_min_m: 0.0, cell_m: 10.0 };
        // a north–south road at x = 45
        let cells = barrier_cells(&g, &[vec![pt(45.0, -5.0), pt(45.0, 105.0)]], &[]);
        assert_eq!(cells.len(), 10);
        assert!(cells.iter().all(|&i| i % 10 == 4));
        // a diagonal line crosses at least one cell per column
        let d = barrier_cells(&g, &[vec![pt(0.5, 0.5), pt(99.5, 99.5)]], &[]);
        let cols: BTreeSet<usize> = d.iter().map(|i| i % 10).collect();
        assert_eq!(cols.len(), 10);
        // a polygon covers its inside
        let sq = vec![pt(20.0, 20.0), pt(60.0, 20.0), pt(60.0, 60.0), pt(20.0, 60.0)];
        let p = barrier_cells(&g, &[], &[sq]);
        assert!(p.len() >= 16, "{}", p.len());
    }
}
