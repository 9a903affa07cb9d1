//! Sampling the model's input fields (any [`FireInputs`]) onto the f32 grid the kernels read.

use crate::ensemble::kernel::layout::FieldGrid;
use crate::field::FireInputs;
use crate::math::Point;
use rayon::prelude::*;

/// Sample `inputs` at time `t_min` at the centres of a grid of `cell_m` cells covering the
/// domain `[0, domain_m]²`, expressed in the frame of `origin` (absolute coordinates of the
/// local origin). Values are what [`FireInputs::sample`] returns at the cell centre.
pub fn sample_grid(inputs: &FireInputs, origin: Point, domain_m: f64, cell_m: f64, t_min: f64) -> FieldGrid {
    let n = ((domain_m / cell_m).ceil() as usize).max(1);
    let cells: Vec<[f32; 4]> = (0..n * n)
        .into_par_iter()
        .with_min_len(1024)
        .map(|k| {
            let (ix, iy) = (k % n, k / n);
            let x = (ix as f64 + 0.5) * cell_m;
            let y = (iy as f64 + 0.5) * cell_m;
            let s = inputs.sample(x, y, t_min);
            let (sn, cs) = s.wind_toward_rad.sin_cos();
            [s.ros_m_per_min as f32, s.wind_speed_m_per_s as f32, sn as f32, cs as f32]
        })
        .collect();
    FieldGrid {
        nx: n as u32,
        ny: n as u32,
        x0_m: (-origin.x) as f32,
        y0_m: (-origin.y) as f32,
        cell_m: cell_m as f32,
        cells,
    }
}

/// Re-sample the cells of `grid` (made by [`sample_grid`], covering the domain from (0, 0))
/// whose centres lie in the box `lo..hi` (absolute m) at time `t_min`; cells outside keep their
/// values. Returns true when any cell changed.
pub fn resample_window(inputs: &FireInputs, grid: &mut FieldGrid, lo: Point, hi: Point, t_min: f64) -> bool {
    let cell = grid.cell_m as f64;
    let (nx, ny) = (grid.nx as usize, grid.ny as usize);
    let idx = |v: f64, n: usize| ((v / cell).floor().max(0.0) as usize).min(n);
    let (c0, c1) = (idx(lo.x, nx), (idx(hi.x, nx) + 1).min(nx));
    let (r0, r1) = (idx(lo.y, ny), (idx(hi.y, ny) + 1).min(ny));
    if c0 >= c1 || r0 >= r1 {
        return false;
    }
    let rows: Vec<bool> = grid.cells[r0 * nx..r1 * nx]
        .par_chunks_mut(nx)
        .enumerate()
        .map(|(k, row)| {
            let y = ((r0 + k) as f64 + 0.5) * cell;
            let mut changed = false;
            for (ix, c) in row.iter_mut().enumerate().take(c1).skip(c0) {
                let x = (ix as f64 + 0.5) * cell;
                let s = inputs.sample(x, y, t_min);
                let (sn, cs) = s.wind_toward_rad.sin_cos();
                let v = [s.ros_m_per_min as f32, s.wind_speed_m_per_s as f32, sn as f32, cs as f32];
                if *c != v {
                    *c = v;
                    changed = true;
                }
            }
            changed
        })
        .collect();
    rows.into_iter().any(|c| c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::kernel::cpu::sample_field;
    use crate::field::{CellPartition, FireInputs, Uniform};
    use crate::math::pt;
    use std::sync::Arc;

    #[test]
    fn grid_reproduces_a_cell_partition() {
        let ros = CellPartition { x_cuts_m: vec![500.0], y_cuts_m: vec![250.0], values: vec![1.0, 2.0, 3.0, 4.0] };
        let inputs = FireInputs {
            ros_m_per_min: Arc::new(ros),
            wind_speed_m_per_s: Arc::new(Uniform(2.0)),
            wind_toward_rad: Arc::new(Uniform(0.5)),
        };
        let origin = pt(400.0, 400.0);
        let g = sample_grid(&inputs, origin, 1000.0, 50.0, 0.0);
        assert_eq!((g.nx, g.ny), (20, 20));
        // re-sampling a window of a later, different field changes only that window
        let later = FireInputs { ros_m_per_min: Arc::new(Uniform(9.0)), ..inputs.clone() };
        let mut h = g.clone();
        assert!(resample_window(&later, &mut h, pt(0.0, 0.0), pt(120.0, 120.0), 1.0));
        assert_eq!(sample_field(&h, [(60.0 - origin.x) as f32, (60.0 - origin.y) as f32])[0], 9.0);
        assert_eq!(sample_field(&h, [(900.0 - origin.x) as f32, (900.0 - origin.y) as f32])[0], 4.0);
        assert!(!resample_window(&later, &mut h, pt(0.0, 0.0), pt(120.0, 120.0), 2.0));
        for &(x, y, want) in &[(100.0, 100.0, 1.0), (700.0, 100.0, 2.0), (100.0, 600.0, 3.0), (900.0, 900.0, 4.0)] {
            let v = sample_field(&g, [(x - origin.x) as f32, (y - origin.y) as f32]);
            assert_eq!(v[0], want, "({x}, {y})");
            assert_eq!(v[1], 2.0);
            assert!((v[2] - 0.5f32.sin()).abs() < 1e-7 && (v[3] - 0.5f32.cos()).abs() < 1e-7);
        }
    }
}
