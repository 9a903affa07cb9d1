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

/// The float operations the Huygens step needs, for `f64` (the engine) and `f32` (the kernel's
/// CPU mirror), each forwarding to the type's own method so both compile to what hand-written
/// code for that type would.
///
/// Two operations have a form per type, and why: `head_to_back` and `div_by`. The `f64` engine
/// keeps the forms the paper's runs were made with (the quotient HB, dividing by D): the closed
/// loop is chaotic, and the other forms (a last-bit change) moved one seed's E_sws from 89 to
/// 45 m. The `f32` kernel (WGSL and its mirror) uses (LB + √(LB²−1))², the same number without
/// the cancellation in LB − √(LB²−1), and one reciprocal of D instead of two divisions: the
/// division forms made the CPU mirror 40 % slower (`cargo bench --bench ensemble`, cpu-1,
/// 1024×1024: 47 → 66 ms).
pub trait Float:
    Copy
    + PartialOrd
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    const ZERO: Self;
    const ONE: Self;
    /// `x` rounded to this type (exact for the constants the step uses: a test checks it).
    fn of(x: f64) -> Self;
    fn sqrt(self) -> Self;
    fn exp(self) -> Self;
    fn max(self, other: Self) -> Self;
    /// `f64::clamp` (NaN stays NaN; `lo ≤ hi` is the caller's to keep).
    fn clamp(self, lo: Self, hi: Self) -> Self;
    /// HB from LB and r = √(LB²−1) (see above for the two forms).
    fn head_to_back(lb: Self, r: Self) -> Self;
    /// (x / d, y / d) (see above for the two forms).
    fn div_by(x: Self, y: Self, d: Self) -> (Self, Self);
}

macro_rules! impl_float {
    ($t:ty, hb: |$lb:ident, $r:ident| $hb:expr, div: |$x:ident, $y:ident, $d:ident| $div:expr) => {
        impl Float for $t {
            const ZERO: $t = 0.0;
            const ONE: $t = 1.0;
            #[inline(always)]
            fn of(x: f64) -> $t {
                x as $t
            }
            #[inline(always)]
            fn sqrt(self) -> $t {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn exp(self) -> $t {
                <$t>::exp(self)
            }
            #[inline(always)]
            fn max(self, other: $t) -> $t {
                <$t>::max(self, other)
            }
            #[inline(always)]
            fn clamp(self, lo: $t, hi: $t) -> $t {
                <$t>::clamp(self, lo, hi)
            }
            #[inline(always)]
            fn head_to_back($lb: $t, $r: $t) -> $t {
                $hb
            }
            #[inline(always)]
            fn div_by($x: $t, $y: $t, $d: $t) -> ($t, $t) {
                $div
            }
        }
    };
}
impl_float!(f32, hb: |lb, r| (lb + r) * (lb + r), div: |x, y, d| {
    let inv_d = 1.0 / d;
    (x * inv_d, y * inv_d)
});
impl_float!(f64, hb: |lb, r| (lb + r) / (lb - r), div: |x, y, d| (x / d, y / d));

/// `x.ceil() as i64` (saturating; NaN gives 0) without a library call: the x86-64 baseline
/// has no rounding instruction, and the scan conversion and the cell walk round per edge
/// and per move.
#[inline]
pub fn ceil_i64(x: f64) -> i64 {
    let i = x as i64;
    if (i as f64) < x {
        i.saturating_add(1)
    } else {
        i
    }
}

/// `x.floor() as i64`, as [`ceil_i64`].
#[inline]
pub fn floor_i64(x: f64) -> i64 {
    let i = x as i64;
    if (i as f64) > x {
        i.saturating_sub(1)
    } else {
        i
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_rounding_is_the_library_s() {
        let xs = [0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 2.5, -2.5, 1e-300, -1e-300, 4.5e15, -4.5e15, 1e19, -1e19];
        for x in xs.into_iter().chain([f64::INFINITY, f64::NEG_INFINITY, f64::NAN, f64::MAX, f64::MIN]) {
            assert_eq!(ceil_i64(x), x.ceil() as i64, "ceil {x}");
            assert_eq!(floor_i64(x), x.floor() as i64, "floor {x}");
        }
        for k in -2000..2000 {
            let x = k as f64 * 0.37 - 0.123;
            assert_eq!(ceil_i64(x), x.ceil() as i64, "ceil {x}");
            assert_eq!(floor_i64(x), x.floor() as i64, "floor {x}");
        }
    }
}
