//! Elliptical fire shape from rate of spread and wind speed (Anderson's length-to-breadth ratio,
//! as in FARSITE), written once for any float type: the f64 engine and the f32 CPU mirror of the
//! WGSL kernel call this same code; `ensemble/kernel/huygens.wgsl` is the only second copy (a test
//! in `ensemble::kernel` ties its coefficients to [`LB_COEFFICIENTS`]).

use crate::math::Float;

/// FARSITE caps the length-to-breadth ratio at 8.
pub const DEFAULT_LB_MAX: f64 = 8.0;

/// Anderson's curve LB(U) = k0·e^(k1·U) + k2·e^(−k3·U) − k4, U in m/s (FARSITE's mi/h form
/// 0.936·e^(0.1147·U) + 0.461·e^(−0.0692·U) − 0.397 is the same curve).
pub const LB_COEFFICIENTS: [f64; 5] = [0.936, 0.2566, 0.461, 0.1548, 0.397];

/// Ellipse of the spread rates at one vertex, all m/min.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseParams<T = f64> {
    /// Semi-axis across the wind.
    pub a: T,
    /// Semi-axis along the wind.
    pub b: T,
    /// Offset of the ellipse centre downwind of the ignition point.
    pub c: T,
}

/// `x` as `T` (the coefficients above are exact in f32 too: a test checks it).
#[inline(always)]
fn k<T: Float>(x: f64) -> T {
    T::of(x)
}

/// Length-to-breadth ratio LB(U), U in m/s, clamped to [1, lb_max] (NaN stays NaN, as
/// `f64::clamp` does).
#[inline(always)]
pub fn length_to_breadth<T: Float>(wind_speed_m_per_s: T, lb_max: T) -> T {
    let u = wind_speed_m_per_s;
    let [k0, k1, k2, k3, k4] = LB_COEFFICIENTS;
    let lb = k::<T>(k0) * (k::<T>(k1) * u).exp() + k::<T>(k2) * (-k::<T>(k3) * u).exp() - k::<T>(k4);
    // lb_max.max(1) ≥ 1, so clamp's lo ≤ hi holds (and a NaN cap reads as 1)
    lb.clamp(T::ONE, lb_max.max(T::ONE))
}

/// Head-to-back ratio HB(LB) = (LB + √(LB²−1)) / (LB − √(LB²−1)), in the form of `T`
/// ([`crate::math::Float::head_to_back`]: the quotient in f64, the equal (LB + √(LB²−1))² in f32).
#[inline(always)]
pub fn head_to_back<T: Float>(lb: T) -> T {
    let r = (lb * lb - T::ONE).max(T::ZERO).sqrt();
    T::head_to_back(lb, r)
}

impl<T: Float> EllipseParams<T> {
    /// a, b, c for rate of spread R (m/min) and wind speed U (m/s). Head spread b + c = R.
    ///
    /// ```
    /// use firefront::fire::EllipseParams;
    /// let e = EllipseParams::new(10.0_f64, 0.0, 8.0);
    /// assert!((e.a - 10.0).abs() < 1e-9 && (e.b - 10.0).abs() < 1e-9 && e.c.abs() < 1e-9);
    /// let w = EllipseParams::new(10.0_f64, 5.0, 8.0);
    /// assert!((w.b + w.c - 10.0).abs() < 1e-9 && w.a < w.b);
    /// ```
    #[inline(always)]
    pub fn new(ros_m_per_min: T, wind_speed_m_per_s: T, lb_max: T) -> Self {
        let lb = length_to_breadth(wind_speed_m_per_s, lb_max);
        let hb = head_to_back(lb);
        let back = ros_m_per_min / hb;
        let b = k::<T>(0.5) * (ros_m_per_min + back);
        Self { a: b / lb, b, c: b - back }
    }
}

impl EllipseParams<f64> {
    /// a, b, c for a head rate of spread (m/min) and a length-to-breadth ratio given directly
    /// (landscapes: Rothermel's head rate and the ratio of the effective wind or of a crown
    /// fire). Same forms as [`EllipseParams::new`]: head b + c = R, back R/HB, a = b/LB.
    pub fn from_head_and_lb(ros_head_m_per_min: f64, length_to_breadth: f64) -> Self {
        let lb = if length_to_breadth >= 1.0 { length_to_breadth } else { 1.0 };
        let back = ros_head_m_per_min / head_to_back(lb);
        let b = 0.5 * (ros_head_m_per_min + back);
        Self { a: b / lb, b, c: b - back }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lb_matches_farsite_mph_form() {
        // FARSITE: LB = 0.936 e^(0.1147 U_mph) + 0.461 e^(-0.0692 U_mph) - 0.397
        for u in [0.5f64, 2.0, 5.0, 10.0] {
            let mph: f64 = u * 2.236_936;
            let far = 0.936 * (0.1147 * mph).exp() + 0.461 * (-0.0692 * mph).exp() - 0.397;
            assert!((length_to_breadth(u, 100.0) - far.max(1.0)).abs() < 1e-3 * far, "u={u}");
        }
    }

    #[test]
    fn lb_is_clamped() {
        assert_eq!(length_to_breadth(0.0, 8.0), 1.0);
        assert_eq!(length_to_breadth(100.0, 8.0), 8.0);
        assert_eq!(length_to_breadth(100.0f32, 8.0), 8.0);
        assert_eq!(head_to_back(1.0), 1.0);
        assert!(length_to_breadth(f64::NAN, 8.0).is_nan());
    }

    #[test]
    fn coefficients_are_the_f32_literals() {
        // The f32 mirror must compute what the shader's f32 literals say.
        let f32_literals = [0.936f32, 0.2566, 0.461, 0.1548, 0.397, 0.5];
        for (x, lit) in LB_COEFFICIENTS.iter().chain([0.5].iter()).zip(f32_literals) {
            assert_eq!(k::<f32>(*x).to_bits(), lit.to_bits(), "{x}");
        }
    }

    #[test]
    fn f32_and_f64_agree() {
        for (r, u) in [(10.0, 0.0), (30.0, 4.0), (80.0, 9.0), (5.0, 30.0)] {
            let e64 = EllipseParams::new(r, u, 8.0);
            let e32 = EllipseParams::new(r as f32, u as f32, 8.0);
            for (x, y) in [(e64.a, e32.a), (e64.b, e32.b), (e64.c, e32.c)] {
                assert!((x - y as f64).abs() < 1e-5 * r, "{r} {u}: {x} vs {y}");
            }
        }
    }
}
