//! Forecast ensembles: many perturbed copies of a fire stepped together.
//!
//! The Huygens step of every vertex of every member runs in one WGSL dispatch or in its CPU
//! mirror (rayon, the same f32 math): [`kernel`] keeps the shader, its layout, the mirror and the
//! backends together. Loop clipping and rediscretisation run on the CPU between steps, rayon
//! over members, with the spread engine's own topology step
//! ([`crate::fire::front::finish_step`]). Members are perturbed ([`perturb`]) with draws from a
//! counter-based RNG keyed by (seed, member) ([`rng`]), so both backends draw the same members.
//! [`forecast`] turns an ensemble into burn-probability and arrival-time grids, P10/P50/P90
//! perimeters and skill scores, and with [`assets`] when the fire reaches given assets;
//! [`mod@bench`] times the backends. [`landscape_forecast`] runs a forecast on a landscape: the
//! kernel's landscape mode (Rothermel surface and crown fire per vertex), members
//! perturbing the fuel moistures and the wind.
//!
//! Data layout ([`kernel::layout`]): struct of arrays over all vertices (f32 positions relative
//! to a local origin, member index), member offsets (from which the (prev, next) neighbour indices
//! follow), per-member perturbation structs, and the input fields sampled on a grid of
//! (R, U, sin θ, cos θ). On a GPU the members go in groups so that the CPU clips one group while
//! the GPU moves the next.

pub mod assets;
pub mod bench;
pub mod engine;
pub mod fields;
pub mod forecast;
pub mod from_monitor;
pub mod fuel_swap;
pub mod grid;
pub mod kernel;
pub mod landscape_forecast;
pub mod perturb;
pub mod rng;
pub mod skill;
pub mod speed_bound;

pub use engine::{Ensemble, Timings};
pub use kernel::layout::{Batch, FieldGrid, Member32, NoiseLattice, StepParams32};
pub use kernel::{AdapterSummary, Backend, BackendChoice};
pub use perturb::PerturbationSpec;
