//! Field fusion: R_f, U_f, θ_f start as the historical fields R_d, U_d, θ_d and UAV measurements
//! overwrite them where they were taken (paper IV-B).
//!
//! Each fused field is a [`Field`] wrapper over the historical field plus a record of measured
//! ground: a coarse regular grid ([`MeasuredGrid`]) whose cells hold the latest measured value
//! (NaN where nothing was measured). Sampling is one index computation and, where unmeasured, the
//! historical field: cheap enough for every vertex of every step.
//!
//! - R is measured over the FOV square: every grid cell whose centre lies in the square takes the
//!   true R at its centre (times 1 + noise). Cells are `ros_cell_m` wide (default 50 m; the true R
//!   of the paper's fields is piecewise constant over kilometre-sized cells, so the only error is
//!   a strip of at most half a cell along the true cell edges). A cell is re-measured at most
//!   every `remeasure_min` (default 1 min): R does not change in time in the paper's fields, and
//!   it keeps the cost of large FOVs low.
//! - U and θ are measured at the UAV position and written into every wind-grid cell (default
//!   100 m) whose centre lies within `wind_sense_radius_m` of the UAV (Table I gives none: 500 m,
//!   `[uavs] wind_sense_radius_m`). The latest measurement wins; with a radius of 0 only the
//!   UAV's own cell is written.

use crate::field::{Field, FireInputs};
use crate::uav::Fov;
use std::sync::Arc;

/// Latest measured values on a regular grid over [0, size]², NaN where nothing was measured.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredGrid {
    pub cell_m: f64,
    pub n: usize,
    pub values: Vec<f64>,
    /// Time of the latest measurement per cell, min (−∞ where none).
    pub t_min: Vec<f64>,
}

impl MeasuredGrid {
    /// A grid over [0, size_m]² with cells of `cell_m` (at most 2048 per side: coarser if needed).
    pub fn new(size_m: f64, cell_m: f64) -> Self {
        let size = if size_m.is_finite() && size_m > 0.0 { size_m } else { 1.0 };
        let cell = cell_m.max(size / 2048.0).max(1e-3);
        let n = ((size / cell).ceil() as usize).max(1);
        Self { cell_m: cell, n, values: vec![f64::NAN; n * n], t_min: vec![f64::NEG_INFINITY; n * n] }
    }

    #[inline]
    fn index(&self, x_m: f64, y_m: f64) -> Option<usize> {
        let fx = x_m / self.cell_m;
        let fy = y_m / self.cell_m;
        if !(fx >= 0.0 && fy >= 0.0) {
            return None;
        }
        let (ix, iy) = (fx as usize, fy as usize);
        (ix < self.n && iy < self.n).then(|| iy * self.n + ix)
    }

    /// The measured value at a point, if any.
    #[inline]
    pub fn get(&self, x_m: f64, y_m: f64) -> Option<f64> {
        let v = self.values[self.index(x_m, y_m)?];
        (!v.is_nan()).then_some(v)
    }

    /// Index range (inclusive) of cells whose centres lie in [lo, hi] along one axis.
    fn centre_range(&self, lo: f64, hi: f64) -> Option<(usize, usize)> {
        // centre of cell i is (i + 0.5)·cell
        let a = ((lo / self.cell_m) - 0.5).ceil().max(0.0);
        let b = ((hi / self.cell_m) - 0.5).floor().min(self.n as f64 - 1.0);
        (a.is_finite() && b.is_finite() && a <= b).then_some((a as usize, b as usize))
    }

    /// Number of cells holding a measurement.
    pub fn measured_cells(&self) -> usize {
        self.values.iter().filter(|v| !v.is_nan()).count()
    }

    /// Write `value(x, y)` into every cell whose centre is in the square and whose latest
    /// measurement is older than `remeasure_min`.
    pub fn record_square(&mut self, fov: &Fov, t_min: f64, remeasure_min: f64, mut value: impl FnMut(f64, f64) -> f64) {
        if fov.is_empty() {
            return;
        }
        let (lo, hi) = (fov.min(), fov.max());
        let (Some((x0, x1)), Some((y0, y1))) = (self.centre_range(lo.x, hi.x), self.centre_range(lo.y, hi.y)) else {
            return;
        };
        for iy in y0..=y1 {
            let y = (iy as f64 + 0.5) * self.cell_m;
            for ix in x0..=x1 {
                let k = iy * self.n + ix;
                if t_min - self.t_min[k] >= remeasure_min {
                    let x = (ix as f64 + 0.5) * self.cell_m;
                    self.values[k] = value(x, y);
                    self.t_min[k] = t_min;
                }
            }
        }
    }

    /// Write `value` into every cell whose centre lies within `radius_m` of (x, y) (at least the
    /// cell holding the point).
    pub fn record_disc(&mut self, x_m: f64, y_m: f64, radius_m: f64, t_min: f64, value: f64) {
        if let Some(k) = self.index(x_m, y_m) {
            self.values[k] = value;
            self.t_min[k] = t_min;
        }
        if !(radius_m > 0.0) {
            return;
        }
        let (Some((x0, x1)), Some((y0, y1))) =
            (self.centre_range(x_m - radius_m, x_m + radius_m), self.centre_range(y_m - radius_m, y_m + radius_m))
        else {
            return;
        };
        let r2 = radius_m * radius_m;
        for iy in y0..=y1 {
            let dy = (iy as f64 + 0.5) * self.cell_m - y_m;
            for ix in x0..=x1 {
                let dx = (ix as f64 + 0.5) * self.cell_m - x_m;
                if dx * dx + dy * dy <= r2 {
                    let k = iy * self.n + ix;
                    self.values[k] = value;
                    self.t_min[k] = t_min;
                }
            }
        }
    }
}

impl MeasuredGrid {
    /// The grid as cells over the domain's local metres (row 0 south) and its values through
    /// `unit` (e.g. radians to degrees), NaN where nothing was measured: what the monitor writes
    /// as `sws_fused_*.asc`, cropped to the measured cells.
    pub fn cells(&self, unit: impl Fn(f64) -> f64) -> (crate::geometry::grid::GridSpec, Vec<f32>) {
        let g = crate::geometry::grid::GridSpec { nx: self.n, ny: self.n, x0_m: 0.0, y0_m: 0.0, cell_m: self.cell_m };
        (g, self.values.iter().map(|&v| if v.is_nan() { f32::NAN } else { unit(v) as f32 }).collect())
    }
}

/// A field read back from a measured grid (a monitoring run's `sws_fused_*.asc`): the grid's
/// value where it has one, `base` (the historical field) elsewhere and outside it.
#[derive(Debug, Clone)]
pub struct MeasuredOverlay {
    /// NODATA and outside read as NaN (see [`MeasuredOverlay::new`]).
    pub measured: crate::field::Raster,
    pub base: Arc<dyn Field>,
}

impl MeasuredOverlay {
    /// `unit` maps the file's values to the field's (degrees to radians for a direction).
    pub fn new(mut measured: crate::field::Raster, base: Arc<dyn Field>, unit: impl Fn(f64) -> f64) -> Self {
        let nodata = measured.nodata;
        for v in &mut measured.values {
            *v = if *v == nodata { f64::NAN } else { unit(*v) };
        }
        measured.nodata = f64::NAN;
        measured.outside_value = f64::NAN;
        Self { measured, base }
    }
}

impl Field for MeasuredOverlay {
    #[inline]
    fn value(&self, x_m: f64, y_m: f64, t_min: f64) -> f64 {
        let v = self.measured.value(x_m, y_m, t_min);
        if v.is_nan() {
            self.base.value(x_m, y_m, t_min)
        } else {
            v
        }
    }
}

/// A fused field: measured where measured, historical elsewhere.
#[derive(Debug, Clone)]
pub struct FusedField {
    pub historical: Arc<dyn Field>,
    pub measured: MeasuredGrid,
}

impl Field for FusedField {
    #[inline]
    fn value(&self, x_m: f64, y_m: f64, t_min: f64) -> f64 {
        match self.measured.get(x_m, y_m) {
            Some(v) => v,
            None => self.historical.value(x_m, y_m, t_min),
        }
    }
}

/// Settings of field fusion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldFusionParams {
    /// Cell of the measured-R grid, m.
    pub ros_cell_m: f64,
    /// Cell of the measured-wind grid, m.
    pub wind_cell_m: f64,
    /// Radius around the UAV over which its U, θ measurement holds, m.
    pub wind_sense_radius_m: f64,
    /// A cell's R is re-measured at most this often, min.
    pub remeasure_min: f64,
}

impl Default for FieldFusionParams {
    fn default() -> Self {
        Self { ros_cell_m: 50.0, wind_cell_m: 100.0, wind_sense_radius_m: 500.0, remeasure_min: 1.0 }
    }
}

/// The fused inputs u_f = [R_f, U_f, θ_f].
#[derive(Debug, Clone)]
pub struct FusedInputs {
    pub ros: Arc<FusedField>,
    pub wind_speed: Arc<FusedField>,
    pub wind_dir: Arc<FusedField>,
    pub params: FieldFusionParams,
}

impl FusedInputs {
    /// Fused fields initialised to the historical ones (R_f = R_d, U_f = U_d, θ_f = θ_d).
    pub fn new(historical: &FireInputs, domain_m: f64, params: FieldFusionParams) -> Self {
        let f = |h: &Arc<dyn Field>, cell: f64| {
            Arc::new(FusedField { historical: h.clone(), measured: MeasuredGrid::new(domain_m, cell) })
        };
        Self {
            ros: f(&historical.ros_m_per_min, params.ros_cell_m),
            wind_speed: f(&historical.wind_speed_m_per_s, params.wind_cell_m),
            wind_dir: f(&historical.wind_toward_rad, params.wind_cell_m),
            params,
        }
    }

    /// The fused fields as fire-model inputs (shares the grids; drop it before recording more).
    pub fn inputs(&self) -> FireInputs {
        FireInputs {
            ros_m_per_min: self.ros.clone(),
            wind_speed_m_per_s: self.wind_speed.clone(),
            wind_toward_rad: self.wind_dir.clone(),
        }
    }

    /// The fused fields as they are now, copied: for a holder that keeps them while more is
    /// recorded (a shared [`FusedInputs::inputs`] would make every later record copy the grids).
    pub fn snapshot(&self) -> FireInputs {
        FireInputs {
            ros_m_per_min: Arc::new((*self.ros).clone()),
            wind_speed_m_per_s: Arc::new((*self.wind_speed).clone()),
            wind_toward_rad: Arc::new((*self.wind_dir).clone()),
        }
    }

    fn grid(field: &mut Arc<FusedField>) -> &mut MeasuredGrid {
        // Unique unless a FireInputs from `inputs()` is still alive; then copy (correct, slower).
        &mut Arc::make_mut(field).measured
    }

    /// Record an R measurement over a FOV square: `ros(x, y)` is the measured value at a point.
    pub fn record_ros(&mut self, fov: &Fov, t_min: f64, ros: impl FnMut(f64, f64) -> f64) {
        let re = self.params.remeasure_min;
        Self::grid(&mut self.ros).record_square(fov, t_min, re, ros);
    }

    /// Record a U, θ measurement taken at (x, y).
    pub fn record_wind(&mut self, x_m: f64, y_m: f64, t_min: f64, speed_m_per_s: f64, dir_rad: f64) {
        let r = self.params.wind_sense_radius_m;
        Self::grid(&mut self.wind_speed).record_disc(x_m, y_m, r, t_min, speed_m_per_s);
        Self::grid(&mut self.wind_dir).record_disc(x_m, y_m, r, t_min, dir_rad);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Uniform;
    use crate::math::pt;

    #[test]
    fn measured_grids_written_and_read_back_give_the_fused_field() {
        let hist = FireInputs::uniform(10.0, 1.0, 0.5);
        let mut f = FusedInputs::new(&hist, 10_000.0, FieldFusionParams::default());
        // written as the monitor writes them: cropped to the measured cells
        let esri = |m: &MeasuredGrid, decimals: usize, unit: fn(f64) -> f64| {
            let (g, v) = m.cells(unit);
            v.iter().any(|x| !x.is_nan()).then(|| {
                let w = crate::ensemble::grid::active_window(&g, |i| !v[i].is_nan(), 0);
                crate::output::esri::esri_ascii(&g, w, &v, decimals)
            })
        };
        assert!(esri(&f.ros.measured, 2, |v| v).is_none(), "nothing measured, nothing written");
        f.record_ros(&Fov::new(pt(5_000.0, 5_000.0), 200.0), 1.0, |x, _| 20.0 + x / 1000.0);
        f.record_wind(3_000.0, 7_000.0, 1.0, 3.0, 1.5);
        let (ros, dir) =
            (esri(&f.ros.measured, 3, |v| v).unwrap(), esri(&f.wind_dir.measured, 3, f64::to_degrees).unwrap());
        let back = |text: &str, base: &Arc<dyn Field>, unit: fn(f64) -> f64| {
            MeasuredOverlay::new(crate::field::Raster::parse_esri_ascii(text).unwrap(), base.clone(), unit)
        };
        let (r, d) = (back(&ros, &hist.ros_m_per_min, |v| v), back(&dir, &hist.wind_toward_rad, f64::to_radians));
        let fused = f.inputs();
        for &(x, y) in &[
            (5_010.0, 4_990.0),
            (5_090.0, 5_090.0),
            (4_000.0, 4_000.0),
            (3_020.0, 7_030.0),
            (3_600.0, 7_000.0),
            (-5.0, 1.0),
        ] {
            let want = fused.sample(x, y, 2.0);
            assert!((r.value(x, y, 2.0) - want.ros_m_per_min).abs() < 1e-3, "R at ({x}, {y})");
            assert!((d.value(x, y, 2.0) - want.wind_toward_rad).abs() < 1e-4, "θ at ({x}, {y})");
        }
    }

    #[test]
    fn measured_where_seen_historical_elsewhere() {
        let hist = FireInputs::uniform(10.0, 1.0, 0.5);
        let mut f = FusedInputs::new(&hist, 10_000.0, FieldFusionParams::default());
        let fov = Fov::new(pt(5_000.0, 5_000.0), 200.0);
        f.record_ros(&fov, 1.0, |_, _| 42.0);
        f.record_wind(5_000.0, 5_000.0, 1.0, 3.0, 1.5);
        let u = f.inputs();
        let s = u.sample(5_050.0, 4_950.0, 2.0);
        assert_eq!((s.ros_m_per_min, s.wind_speed_m_per_s, s.wind_toward_rad), (42.0, 3.0, 1.5));
        // outside the FOV but within the wind radius
        let s = u.sample(5_300.0, 5_000.0, 2.0);
        assert_eq!((s.ros_m_per_min, s.wind_speed_m_per_s, s.wind_toward_rad), (10.0, 3.0, 1.5));
        // far away: historical
        let s = u.sample(1_000.0, 1_000.0, 2.0);
        assert_eq!((s.ros_m_per_min, s.wind_speed_m_per_s, s.wind_toward_rad), (10.0, 1.0, 0.5));
        // the 200 m square covers 4 × 4 cells of 50 m
        assert_eq!(f.ros.measured.measured_cells(), 16);
    }

    #[test]
    fn remeasure_interval_and_latest_wins() {
        let mut g = MeasuredGrid::new(1000.0, 100.0);
        let fov = Fov::new(pt(500.0, 500.0), 100.0);
        g.record_square(&fov, 0.0, 1.0, |_, _| 1.0);
        g.record_square(&fov, 0.5, 1.0, |_, _| 2.0);
        assert_eq!(g.get(500.0, 500.0), Some(1.0));
        g.record_square(&fov, 1.0, 1.0, |_, _| 3.0);
        assert_eq!(g.get(500.0, 500.0), Some(3.0));
        assert_eq!(g.get(-1.0, 500.0), None);
        assert_eq!(g.get(5000.0, 500.0), None);
        let fused = FusedField { historical: Arc::new(Uniform(7.0)), measured: g };
        assert_eq!(fused.value(500.0, 500.0, 0.0), 3.0);
        assert_eq!(fused.value(100.0, 100.0, 0.0), 7.0);
    }
}
