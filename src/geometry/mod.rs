//! Planar geometry, the only home of planar algorithms: ring measures ([`ring`]), the crossing
//! sweep and `is_simple` ([`crossings`]), loop clipping with its star-shape shortcut ([`clip`]),
//! rediscretisation ([`rediscretise`]), boxes with segment and ring clipping ([`aabb`]), convex
//! hull ([`hull`]), the segment index for nearest-point and line queries ([`segment_index`]),
//! grids and scan conversion ([`grid`]), contouring ([`contour`]), polygons with holes
//! ([`polygon`]) and the one adapter to i_overlay ([`boolean`]).
//!
//! A ring is a closed polygon stored counter-clockwise without repeating its first vertex.

pub mod aabb;
pub mod boolean;
pub mod clip;
pub mod contour;
pub mod crossings;
pub mod grid;
pub mod hull;
pub mod polygon;
pub mod rediscretise;
pub mod ring;
pub mod segment_index;
pub mod simplify;

pub use aabb::Aabb;
pub use clip::clip_loops;
pub use crossings::is_simple;
pub use hull::convex_hull;
pub use polygon::Polygon;
pub use rediscretise::{rediscretise, RediscretiseParams};
pub use ring::*;
pub use segment_index::SegmentIndex;
