//! Arrival time on a grid: when the fire first covered each cell's centre.
//!
//! After every step the burned polygons are scan-converted (a cell is covered when its centre is
//! inside an outer ring and inside none of that polygon's holes); a cell not covered before gets
//! the step's end time. The time is therefore late by at most one step.

use crate::fire::fronts::Fronts;
use crate::geometry::grid::rasterize;
use crate::geometry::ring::contains_point;
use crate::landscape::LandscapeGrid;
use crate::math::pt;

/// Arrival times, min, row-major with row 0 north (the landscape's order); NaN: not burned.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrivalGrid {
    pub grid: LandscapeGrid,
    pub t_min: Vec<f32>,
}

impl ArrivalGrid {
    /// Nothing burned yet.
    pub fn new(grid: LandscapeGrid) -> Self {
        Self { grid, t_min: vec![f32::NAN; grid.len()] }
    }

    /// Give every cell the fronts cover and no earlier step did the time `fronts.t_min`.
    pub fn record(&mut self, fronts: &Fronts) {
        let spec = self.grid.grid_spec();
        let (ncols, nrows) = (self.grid.ncols, self.grid.nrows);
        let t = fronts.t_min as f32;
        for poly in &fronts.polygons {
            let t_min = &mut self.t_min;
            rasterize(&poly.outer, &spec, |row_south, c0, c1| {
                let row = nrows - 1 - row_south;
                for col in c0..c1 {
                    let i = row * ncols + col;
                    if t_min[i].is_nan() {
                        let (x, y) = (
                            spec.x0_m + (col as f64 + 0.5) * spec.cell_m,
                            spec.y0_m + (row_south as f64 + 0.5) * spec.cell_m,
                        );
                        if !poly.holes.iter().any(|h| contains_point(h, pt(x, y))) {
                            t_min[i] = t;
                        }
                    }
                }
            });
        }
    }

    /// Number of burned cells.
    pub fn burned_cells(&self) -> usize {
        self.t_min.iter().filter(|t| !t.is_nan()).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polygon::Polygon;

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
        assert_eq!(a.t_min[4 * 10 + 4], 5.0);
        assert_eq!(a.t_min[0], 3.0);
    }
}
