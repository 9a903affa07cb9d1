//! Input fields u = [R, U, θ]: anything that answers "value at (x, y, t)".
//!
//! The paper's grid is 25 km at 1 m (625 M cells a matrix), so nothing here stores a dense 1 m
//! raster: fields are uniform, piecewise-constant over a random cell partition (exact at any
//! resolution), bilinear over a coarse lattice, a raster at its own resolution, a schedule
//! in time of other fields, or a smooth Gaussian random field tabulated on a grid
//! ([`gaussian`], historical scenario D).
//!
//! Units: R in m/min, U in m/s, θ in radians clockwise from north, the direction the wind blows
//! TOWARD (where the head fire goes).

pub mod cells;
pub mod gaussian;
pub mod lattice;
pub mod paper;
pub mod raster;
pub mod schedule;

use std::sync::Arc;

pub use cells::CellPartition;
pub use gaussian::SmoothGaussianField;
pub use lattice::Lattice;
pub use raster::Raster;
pub use schedule::Schedule;

/// A scalar field over the plane and time. `x_m`, `y_m` in metres, `t_min` in minutes.
pub trait Field: Send + Sync + std::fmt::Debug {
    /// Value at a point and time.
    fn value(&self, x_m: f64, y_m: f64, t_min: f64) -> f64;
}

/// A field with the same value everywhere and always.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Uniform(pub f64);

impl Field for Uniform {
    fn value(&self, _x: f64, _y: f64, _t: f64) -> f64 {
        self.0
    }
}

/// Another field multiplied by a constant (historical data: the truth scaled by 0.6/1.05/1.4).
#[derive(Debug, Clone)]
pub struct Scaled {
    pub inner: Arc<dyn Field>,
    pub factor: f64,
}

impl Field for Scaled {
    fn value(&self, x: f64, y: f64, t: f64) -> f64 {
        self.factor * self.inner.value(x, y, t)
    }
}

/// The three inputs of the fire model, sampled together.
#[derive(Debug, Clone)]
pub struct FireInputs {
    /// Steady-state rate of spread R, m/min.
    pub ros_m_per_min: Arc<dyn Field>,
    /// Mid-flame wind speed U, m/s.
    pub wind_speed_m_per_s: Arc<dyn Field>,
    /// Wind direction θ, radians clockwise from north, blowing toward.
    pub wind_toward_rad: Arc<dyn Field>,
}

/// One sample of the inputs at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputSample {
    pub ros_m_per_min: f64,
    pub wind_speed_m_per_s: f64,
    pub wind_toward_rad: f64,
}

impl FireInputs {
    /// Homogeneous inputs.
    pub fn uniform(ros_m_per_min: f64, wind_speed_m_per_s: f64, wind_toward_rad: f64) -> Self {
        Self {
            ros_m_per_min: Arc::new(Uniform(ros_m_per_min)),
            wind_speed_m_per_s: Arc::new(Uniform(wind_speed_m_per_s)),
            wind_toward_rad: Arc::new(Uniform(wind_toward_rad)),
        }
    }

    /// Sample all three at (x, y, t). Negative or non-finite R reads as 0 (non-burnable).
    #[inline]
    pub fn sample(&self, x_m: f64, y_m: f64, t_min: f64) -> InputSample {
        let r = self.ros_m_per_min.value(x_m, y_m, t_min);
        let u = self.wind_speed_m_per_s.value(x_m, y_m, t_min);
        InputSample {
            ros_m_per_min: if r.is_finite() && r > 0.0 { r } else { 0.0 },
            wind_speed_m_per_s: if u.is_finite() && u > 0.0 { u } else { 0.0 },
            wind_toward_rad: self.wind_toward_rad.value(x_m, y_m, t_min),
        }
    }

    /// These inputs with R, U and θ each multiplied by `factor` (the paper's historical data).
    pub fn scaled(&self, factor: f64) -> Self {
        let s = |f: &Arc<dyn Field>| -> Arc<dyn Field> { Arc::new(Scaled { inner: f.clone(), factor }) };
        Self {
            ros_m_per_min: s(&self.ros_m_per_min),
            wind_speed_m_per_s: s(&self.wind_speed_m_per_s),
            wind_toward_rad: s(&self.wind_toward_rad),
        }
    }
}
