//! Piecewise-constant field over a rectangular cell partition with random cut lines.
//!
//! The paper divides the G × G grid "into a random number of cells" and gives each cell an R
//! drawn from N(μ_R, 0.1 μ_R). We cut the domain by `nx − 1` random vertical and `ny − 1`
//! random horizontal lines; the value at any point is its cell's value, found by binary search,
//! so the field is exact at any resolution.

use super::Field;

/// Values on a random tensor-product partition of [0, size]².
#[derive(Debug, Clone, PartialEq)]
pub struct CellPartition {
    /// Interior cut positions along x, increasing, m.
    pub x_cuts_m: Vec<f64>,
    /// Interior cut positions along y, increasing, m.
    pub y_cuts_m: Vec<f64>,
    /// Row-major values, `(x_cuts.len()+1) * (y_cuts.len()+1)`, row = y index.
    pub values: Vec<f64>,
}

impl CellPartition {
    /// Index of the cell containing (x, y).
    #[inline]
    pub fn cell_of(&self, x_m: f64, y_m: f64) -> usize {
        let ix = self.x_cuts_m.partition_point(|&c| c <= x_m);
        let iy = self.y_cuts_m.partition_point(|&c| c <= y_m);
        iy * (self.x_cuts_m.len() + 1) + ix
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.values.len()
    }
}

impl Field for CellPartition {
    #[inline]
    fn value(&self, x_m: f64, y_m: f64, _t: f64) -> f64 {
        self.values[self.cell_of(x_m, y_m)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_is_exact_at_cuts() {
        let f = CellPartition { x_cuts_m: vec![10.0], y_cuts_m: vec![5.0], values: vec![1.0, 2.0, 3.0, 4.0] };
        assert_eq!(f.value(9.999, 0.0, 0.0), 1.0);
        assert_eq!(f.value(10.0, 0.0, 0.0), 2.0);
        assert_eq!(f.value(0.0, 5.0, 0.0), 3.0);
        assert_eq!(f.value(20.0, 20.0, 0.0), 4.0);
    }
}
