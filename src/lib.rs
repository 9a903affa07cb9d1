//! # firefront
//!
//! Wildfire perimeter forecasting with a FARSITE-style vector fire-front model (Richards'
//! elliptical Huygens step, loop clipping, rediscretisation), closed-loop multi-UAV monitoring
//! after Heracleous, Kolios & Panayiotou ("Multi-UAV Wildfire Perimeter Monitoring System"),
//! Monte Carlo studies, and GPU ensembles.
//!
//! ## Conventions
//! - Plane coordinates in metres: x east, y north, origin at the domain's south-west corner.
//! - R in m/min, U in m/s, Δt in s, times in minutes.
//! - Wind direction θ: radians clockwise from north, the direction the wind blows TOWARD
//!   (where the head fire goes). Meteorological "from" directions are the opposite.
//! - Perimeters are counter-clockwise rings without a repeated first vertex.
//!
//! ## Data flow
//! `scenario` → `field` → `fire` (the model) → `uav` / `fusion` / `planning` (with guidance) →
//! `mission` (the closed loop) → `metrics` → `study` (Monte Carlo) / `ensemble` (forecasts) →
//! `output`. `behave` (fuel models, Rothermel surface fire, WAF, crown fire) turns fuels, weather
//! and terrain into R, U and the spread direction, with the fire community's conventions (wind
//! FROM, aspect downslope, slope in percent; see `docs/behave.md`).

pub mod assimilation;
pub mod behave;
pub mod budget;
pub mod conditioning;
pub mod crs;
pub mod ensemble;
pub mod error;
pub mod field;
pub mod fire;
pub mod fusion;
pub mod geometry;
pub mod landscape;
pub mod limits;
pub mod math;
pub mod metrics;
pub mod mission;
pub mod output;
pub mod planning;
pub mod scenario;
pub mod staged;
pub mod study;
pub mod text_input;
pub mod uav;
pub mod vector_input;
pub mod weather;

pub use error::{Error, Result};
