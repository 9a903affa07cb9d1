//! Planar ring geometry: orientation, area, loop clipping, rediscretisation, booleans.
//!
//! A ring is a closed polygon stored counter-clockwise without repeating its first vertex.

pub mod aabb;
pub mod boolean;
pub mod clip;
pub mod crossings;
pub mod rediscretise;
pub mod ring;
pub mod simplify;

pub use aabb::Aabb;
pub use clip::clip_loops;
pub use rediscretise::{rediscretise, RediscretiseParams};
pub use ring::*;
