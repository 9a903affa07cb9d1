//! Data assimilation: the pieces that let an ensemble of fires learn from what the UAVs see.
//!
//! - [`ensrf`]: the serial ensemble square-root filter with localisation and inflation, for the
//!   members' spread parameters;
//! - [`parameters`]: the parameter state of a member (R, wind speed and wind direction biases,
//!   and a spatially correlated R factor field on a lattice), its prior and its mapping onto the
//!   ensemble kernel's inputs;
//! - [`memory`]: how the learned parameters forget in a forecast (wind offsets relax toward the
//!   prior within the hour, R factors within about an hour);
//! - [`observed`]: observed perimeters and hotspots from a file (`forecast --observe`) through
//!   the same filter, the front position as the observation;
//! - [`front_update`]: the parameters from front positions (the members' covariance between
//!   their fronts' offsets and their parameters), for `--observe` and the loop's FOVs;
//! - [`front_offsets`]: the members' fronts measured along a reference ring's normals: the
//!   calibration scores against the truth and the ensemble's median (P50) front;
//! - [`front_state`]: the members' fronts beyond the FOVs, moved along the normals by what the
//!   FOVs show (a localised update of front markers);
//! - [`local_amplitude`]: how large the historical fields' local error is, from a variogram of
//!   the measurements' innovations, so the lattice's spread on unseen ground can follow it;
//! - [`turns`]: the historical wind's turns, and whether a forecast forgets its learned wind
//!   offsets at them (the loop's shifts after its own turns say).
//!
//! The assimilating estimator of the monitoring loop (SWE) is `mission::swe`.

pub mod ensrf;
pub mod front_offsets;
pub mod front_state;
pub mod front_update;
pub mod local_amplitude;
pub mod memory;
pub mod observed;
pub mod parameters;
pub mod turns;
