//! Bilinear interpolation over a coarse regular lattice: a smooth, cheap wind field.

use super::Field;

/// Node values on a regular lattice with spacing `spacing_m`, origin at (0, 0), clamped outside.
#[derive(Debug, Clone, PartialEq)]
pub struct Lattice {
    pub nx: usize,
    pub ny: usize,
    pub spacing_m: f64,
    /// Row-major node values, row = y index.
    pub values: Vec<f64>,
}

impl Field for Lattice {
    fn value(&self, x_m: f64, y_m: f64, _t: f64) -> f64 {
        let fx = (x_m / self.spacing_m).clamp(0.0, (self.nx - 1) as f64);
        let fy = (y_m / self.spacing_m).clamp(0.0, (self.ny - 1) as f64);
        let ix = (fx.floor() as usize).min(self.nx.saturating_sub(2));
        let iy = (fy.floor() as usize).min(self.ny.saturating_sub(2));
        let (tx, ty) = (fx - ix as f64, fy - iy as f64);
        let v = |i: usize, j: usize| self.values[j * self.nx + i];
        if self.nx == 1 || self.ny == 1 {
            return self.values[0];
        }
        let a = v(ix, iy) * (1.0 - tx) + v(ix + 1, iy) * tx;
        let b = v(ix, iy + 1) * (1.0 - tx) + v(ix + 1, iy + 1) * tx;
        a * (1.0 - ty) + b * ty
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_midpoint() {
        let l = Lattice { nx: 2, ny: 2, spacing_m: 10.0, values: vec![0.0, 1.0, 2.0, 3.0] };
        assert_eq!(l.value(5.0, 5.0, 0.0), 1.5);
        assert_eq!(l.value(-100.0, -100.0, 0.0), 0.0);
        assert_eq!(l.value(100.0, 100.0, 0.0), 3.0);
    }
}
