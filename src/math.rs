//! Scalar and point types: one decision for the whole CPU engine.
//!
//! The vector fire-front engine works in `f64` metres in the plane (x east, y north,
//! origin at the domain's south-west corner). The GPU ensemble works in `f32`
//! relative to a local origin; see `ensemble`.

/// Scalar type of the CPU engine.
pub type Real = f64;
/// A point in the plane, metres.
pub type Point = nalgebra::Point2<Real>;
/// A displacement or rate in the plane (metres, or metres per minute).
pub type Vector = nalgebra::Vector2<Real>;

/// Shorthand constructor for a [`Point`].
#[inline]
pub fn pt(x: Real, y: Real) -> Point {
    Point::new(x, y)
}
