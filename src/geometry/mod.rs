//! Planar ring geometry: orientation, area, loop clipping, rediscretisation, booleans.
//!
//! A ring is a closed polygon stored counter-clockwise without repeating its first vertex.

pub mod aabb;
pub mod boolean;
pub mod clip;
pub mod crossings;
pub mod hull;
pub mod rediscretise;
pub mod ring;
pub mod segment_index;

pub use aabb::Aabb;
pub use clip::clip_loops;
pub use crossings::is_simple;
pub use hull::convex_hull;
pub use rediscretise::{rediscretise, RediscretiseParams};
pub use ring::*;
pub use segment_index::SegmentIndex;
