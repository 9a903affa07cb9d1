//! The fire model of the paper's Section II: ellipse shape (LB, HB, a, b, c), the Richards
//! differential equations (eq. 2–3), and the front that steps with loop clipping and
//! rediscretisation.

pub mod arrival;
pub mod behaviour_rasters;
pub mod burn_periods;
pub mod ellipse;
pub mod front;
pub mod fronts;
pub mod landscape_model;
pub mod place_moisture;
pub mod richards;
pub mod simulate;
pub mod terrain;

pub use ellipse::{EllipseParams, DEFAULT_LB_MAX};
pub use front::{Front, Snapshot, StepParams};
pub use richards::spread_rate;
