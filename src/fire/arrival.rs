//! Arrival time on a grid: when the fire first covered each cell's centre.
//!
//! After every step the burned polygons are scan-converted (a cell is covered when its centre is
//! inside an outer ring and inside none of that polygon's holes); a cell not covered before gets
//! the step's end time. The time is therefore late by at most one step. Each row remembers the
//! runs of cells that already have a time, so a step visits only the cells not yet burned.
//!
//! The table is stored zeroed-means-unburned: a zeroed allocation comes from the OS untouched
//! (its pages are mapped on first write), so a run pays for the rows its fire reaches, not for
//! the whole landscape (filling 300 × 300 cells with NaN up front was 0.25 ms, a third of a
//! 5-h fire's simulation on FARSITE's flat case).

use crate::fire::fronts::Fronts;
use crate::geometry::grid::rasterize;
use crate::landscape::LandscapeGrid;

/// Arrival times, min, row-major with row 0 north (the landscape's order); NaN: not burned.
#[derive(Debug, Clone)]
pub struct ArrivalGrid {
    pub grid: LandscapeGrid,
    /// Per cell 0 (not burned) or the arrival time's f32 bits + 1 (times are ≥ 0 and finite,
    /// so the sum never wraps): see the module docs for why zero means unburned.
    coded: Vec<u32>,
    /// Per row, sorted disjoint column runs `[start, end)` of cells that already have a time:
    /// a step's scan skips them, so it costs the cells the front newly covers (and the holes),
    /// not the whole burned area again.
    known: Vec<Vec<(u32, u32)>>,
}

impl PartialEq for ArrivalGrid {
    fn eq(&self, other: &Self) -> bool {
        self.grid == other.grid && self.coded == other.coded
    }
}

fn encode(t_min: f32) -> u32 {
    t_min.max(0.0).to_bits() + 1
}

fn decode(coded: u32) -> f32 {
    if coded == 0 {
        f32::NAN
    } else {
        f32::from_bits(coded - 1)
    }
}

impl ArrivalGrid {
    /// Nothing burned yet.
    pub fn new(grid: LandscapeGrid) -> Self {
        Self { grid, coded: vec![0; grid.len()], known: vec![Vec::new(); grid.nrows] }
    }

    /// Arrival time of cell `index` (row-major, row 0 north), min; NaN where not burned or
    /// outside the grid.
    pub fn t_min_at(&self, index: usize) -> f32 {
        self.coded.get(index).map_or(f32::NAN, |&c| decode(c))
    }

    /// Arrival times, min, row-major with row 0 north; NaN where not burned (a new table: the
    /// raster to write).
    pub fn t_min(&self) -> Vec<f32> {
        self.coded.iter().map(|&c| decode(c)).collect()
    }

    /// Give every cell the fronts cover and no earlier step did the time `fronts.t_min`.
    pub fn record(&mut self, fronts: &Fronts) {
        let spec = self.grid.grid_spec();
        let (ncols, nrows) = (self.grid.ncols, self.grid.nrows);
        let t = encode(fronts.t_min as f32);
        for poly in &fronts.polygons {
            // the holes' cells, as spans (row from the south, start, end), sorted: a hole's
            // cells stay without a time and are met again every step, so a point-in-ring test
            // per cell would cost the hole's vertex count each time
            let mut hole_spans: Vec<(usize, usize, usize)> = Vec::new();
            for h in &poly.holes {
                rasterize(h, &spec, |r, a, b| hole_spans.push((r, a, b)));
            }
            hole_spans.sort_unstable();
            let coded = &mut self.coded;
            let known = &mut self.known;
            rasterize(&poly.outer, &spec, |row_south, c0, c1| {
                let row = nrows - 1 - row_south;
                let holes_here = {
                    let lo = hole_spans.partition_point(|s| s.0 < row_south);
                    let hi = hole_spans.partition_point(|s| s.0 <= row_south);
                    &hole_spans[lo..hi]
                };
                let Some(runs) = known.get_mut(row) else {
                    return;
                };
                let old = runs.len();
                let mut k = runs.partition_point(|r| r.1 as usize <= c0);
                let mut col = c0;
                while col < c1 {
                    if k < old && runs[k].0 as usize <= col {
                        col = col.max(runs[k].1 as usize);
                        k += 1;
                        continue;
                    }
                    // a gap: no cell of it has a time yet
                    let gap_end = if k < old { (runs[k].0 as usize).min(c1) } else { c1 };
                    let mut run_start: Option<usize> = None;
                    for c in col..gap_end {
                        if !holes_here.iter().any(|&(_, a, b)| a <= c && c < b) {
                            coded[row * ncols + c] = t;
                            run_start.get_or_insert(c);
                        } else if let Some(s) = run_start.take() {
                            runs.push((s as u32, c as u32));
                        }
                    }
                    if let Some(s) = run_start {
                        runs.push((s as u32, gap_end as u32));
                    }
                    col = gap_end;
                }
                if runs.len() > old {
                    // sort and join touching runs in place (no allocation per row and step)
                    runs.sort_unstable();
                    let mut w = 0;
                    for k in 1..runs.len() {
                        if runs[k].0 <= runs[w].1 {
                            runs[w].1 = runs[w].1.max(runs[k].1);
                        } else {
                            w += 1;
                            runs[w] = runs[k];
                        }
                    }
                    runs.truncate(w + 1);
                }
            });
        }
    }

    /// Number of burned cells.
    pub fn burned_cells(&self) -> usize {
        self.coded.iter().filter(|&&c| c != 0).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polygon::Polygon;
    use crate::math::pt;

    /// The remembered runs skip only cells that have a time: on fronts that grow, merge and
    /// keep holes (an island that shrinks and burns out, two fires meeting) the grid is what
    /// a scan of every cell of every front gives.
    #[test]
    fn runs_give_the_full_scan() {
        use crate::geometry::{contains_point, regular_polygon};
        let grid = LandscapeGrid { ncols: 60, nrows: 50, x_min_m: 1000.0, y_min_m: 2000.0, cell_m: 10.0 };
        let mut fast = ArrivalGrid::new(grid);
        let mut full = vec![f32::NAN; grid.len()];
        let spec = grid.grid_spec();
        for step in 1..40 {
            let t = step as f64;
            let r = 20.0 + 6.0 * t;
            let mut island = regular_polygon(pt(1300.0, 2250.0), (60.0 - 2.0 * t).max(0.0), 23);
            island.reverse();
            let mut polygons = vec![Polygon {
                outer: regular_polygon(pt(1250.0, 2230.0), r, 57),
                holes: if t < 30.0 { vec![island] } else { vec![] },
            }];
            if t < 20.0 {
                polygons.push(Polygon { outer: regular_polygon(pt(1520.0, 2300.0), 3.0 * t, 31), holes: vec![] });
            }
            let fronts = Fronts { polygons, t_min: t };
            fast.record(&fronts);
            for row_south in 0..grid.nrows {
                for col in 0..grid.ncols {
                    let i = (grid.nrows - 1 - row_south) * grid.ncols + col;
                    let c = pt(spec.x0_m + (col as f64 + 0.5) * 10.0, spec.y0_m + (row_south as f64 + 0.5) * 10.0);
                    let covered = fronts
                        .polygons
                        .iter()
                        .any(|p| contains_point(&p.outer, c) && !p.holes.iter().any(|h| contains_point(h, c)));
                    if full[i].is_nan() && covered {
                        full[i] = t as f32;
                    }
                }
            }
            let same = fast.t_min().iter().zip(&full).all(|(a, b)| a == b || (a.is_nan() && b.is_nan()));
            assert!(same, "step {step}");
        }
        assert!(fast.burned_cells() > 1000);
    }

    #[test]
    fn holes_stay_unburned() {
        let grid = LandscapeGrid { ncols: 10, nrows: 10, x_min_m: 0.0, y_min_m: 0.0, cell_m: 10.0 };
        let mut a = ArrivalGrid::new(grid);
        let square = |x0: f64, x1: f64| vec![pt(x0, x0), pt(x1, x0), pt(x1, x1), pt(x0, x1)];
        let mut hole = square(40.0, 60.0);
        hole.reverse();
        let f = Fronts { polygons: vec![Polygon { outer: square(0.0, 100.0), holes: vec![hole] }], t_min: 3.0 };
        a.record(&f);
        assert_eq!(a.burned_cells(), 96);
        let f2 = Fronts { polygons: vec![Polygon { outer: square(0.0, 100.0), holes: vec![] }], t_min: 5.0 };
        a.record(&f2);
        assert_eq!(a.burned_cells(), 100);
        // row 0 is north: the cell (col 4, row 4) from the north is y in [50, 60]
        assert_eq!(a.t_min_at(4 * 10 + 4), 5.0);
        assert_eq!(a.t_min_at(0), 3.0);
        assert!(a.t_min_at(100).is_nan(), "past the grid");
        // the time 0 (an ignition) is a time, not "unburned"
        let mut b = ArrivalGrid::new(grid);
        b.record(&Fronts { t_min: 0.0, ..f2 });
        assert_eq!(b.t_min_at(0), 0.0);
        assert_eq!(b.burned_cells(), 100);
    }
}
