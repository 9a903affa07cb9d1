//! Data fusion of the paper's Section IV-B: historical fields merged with the UAVs' field
//! measurements ([`field`]), and the simulated perimeter merged with the measured one inside the
//! FOVs ([`perimeter`]).

pub mod field;
pub mod fires;
pub mod perimeter;

pub use field::{FusedField, FusedInputs, MeasuredGrid, MeasuredOverlay};
pub use fires::fuse_fires;
pub use perimeter::{fuse_perimeter, Sighting};
