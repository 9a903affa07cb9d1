//! Richards' differential equations (paper eq. 3): the spread-rate vector of one vertex, written
//! once for any float type (the f64 engine and the f32 CPU mirror of the WGSL kernel).
//!
//! Geometrically (X, Y) is the support point, in the outward normal direction of the chord
//! q_{i−1} → q_{i+1}, of the spread ellipse (semi-axes b along the wind w = (sin θ, cos θ),
//! a across it, centred c·w downwind). With the ring counter-clockwise this moves vertices
//! outward; with U = 0 it is R times the outward unit normal.

use crate::fire::ellipse::EllipseParams;
use crate::math::Float;
use crate::math::Vector;

/// Spread-rate vector (X, Y), m/min, for chord differential (x_s, y_s) = q_{i+1} − q_{i−1},
/// ellipse `e` and the wind direction given by (sin θ, cos θ) (θ clockwise from north, blowing
/// toward). Zero when the chord is degenerate (coincident neighbours).
#[inline(always)]
pub fn spread_rate_sc<T: Float>(xs: T, ys: T, e: &EllipseParams<T>, sin_theta: T, cos_theta: T) -> [T; 2] {
    let (s, c) = (sin_theta, cos_theta);
    let a2 = e.a * e.a;
    let b2 = e.b * e.b;
    let p = xs * s + ys * c; // chord component along the wind
    let q = xs * c - ys * s; // chord component across the wind
    let d2 = b2 * q * q + a2 * p * p;
    if !(d2 > T::ZERO) {
        return [T::ZERO, T::ZERO];
    }
    let (x, y) = T::div_by(a2 * c * p - b2 * s * q, -a2 * s * p - b2 * c * q, d2.sqrt());
    [x + e.c * s, y + e.c * c]
}

/// [`spread_rate_sc`] in the f64 engine's types, θ in radians.
#[inline(always)]
pub fn spread_rate(xs: f64, ys: f64, e: &EllipseParams, wind_toward_rad: f64) -> Vector {
    let (s, c) = wind_toward_rad.sin_cos();
    let [x, y] = spread_rate_sc(xs, ys, e, s, c);
    Vector::new(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_wind_moves_along_outward_normal() {
        let e = EllipseParams::new(3.0, 0.0, 8.0);
        // CCW circle, vertex at (1, 0): neighbours at (1, -h) and (1, h) → chord (0, 2h)
        let q = spread_rate(0.0, 2.0, &e, 0.7);
        assert!((q.x - 3.0).abs() < 1e-12 && q.y.abs() < 1e-12);
    }

    #[test]
    fn head_fire_goes_where_the_wind_blows() {
        let e = EllipseParams::new(10.0, 4.0, 8.0);
        // vertex at the north of a CCW ring: chord points west (−x)
        let north = spread_rate(-2.0, 0.0, &e, 0.0);
        assert!((north.y - 10.0).abs() < 1e-9 && north.x.abs() < 1e-9, "{north:?}");
        // θ = 90°: head goes east; the east vertex has chord pointing north (+y)
        let east = spread_rate(0.0, 2.0, &e, std::f64::consts::FRAC_PI_2);
        assert!((east.x - 10.0).abs() < 1e-9 && east.y.abs() < 1e-9, "{east:?}");
    }

    #[test]
    fn degenerate_chord_is_zero() {
        let e = EllipseParams::new(10.0, 4.0, 8.0);
        assert_eq!(spread_rate(0.0, 0.0, &e, 1.0), Vector::zeros());
        let e32 = EllipseParams::new(10.0f32, 4.0, 8.0);
        assert_eq!(spread_rate_sc(0.0, 0.0, &e32, 0.0, 1.0), [0.0, 0.0]);
    }
}
