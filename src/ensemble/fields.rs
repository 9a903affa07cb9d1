//! Sampling the model's input fields (any [`FireInputs`]) onto the f32 grid the kernels read.

use crate::ensemble::layout::FieldGrid;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::cpu::huygens::sample_field;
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
        for &(x, y, want) in &[(100.0, 100.0, 1.0), (700.0, 100.0, 2.0), (100.0, 600.0, 3.0), (900.0, 900.0, 4.0)] {
            let v = sample_field(&g, [(x - origin.x) as f32, (y - origin.y) as f32]);
            assert_eq!(v[0], want, "({x}, {y})");
            assert_eq!(v[1], 2.0);
            assert!((v[2] - 0.5f32.sin()).abs() < 1e-7 && (v[3] - 0.5f32.cos()).abs() < 1e-7);
        }
    }
}
