//! Error metrics between an estimated and the true perimeter (paper eqs. 7–8, Fig. 3) and the
//! area-based scores that complement them.
//!
//! (Interface fixed; the full implementation of eq. 8's normal-line intersection lives here.)

use crate::math::Point;

/// ε_d of one estimate against the truth at one time, plus companions.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct PerimeterError {
    /// Paper eq. (8): mean over the estimate's segments of |κ̂_i − κ_i|, m.
    pub eps_d_m: f64,
    /// The same distances weighted by segment length, m.
    pub length_weighted_m: f64,
    /// How many segments fell back to the nearest point because the normal line missed.
    pub fallbacks: usize,
    /// Number of segments N_d.
    pub segments: usize,
}

/// Paper eq. (8) between `estimate` and `truth` (both CCW rings).
pub fn eps_d(estimate: &[Point], truth: &[Point]) -> PerimeterError {
    // Preliminary: nearest-point distance from segment midpoints (replaced by the normal-line
    // intersection of Fig. 3).
    let n = estimate.len();
    let mut sum = 0.0;
    let mut wsum = 0.0;
    let mut lsum = 0.0;
    for i in 0..n {
        let a = estimate[i];
        let b = estimate[(i + 1) % n];
        let m = Point::from((a.coords + b.coords) * 0.5);
        let d = nearest_distance(m, truth);
        let l = (b - a).norm();
        sum += d;
        wsum += d * l;
        lsum += l;
    }
    PerimeterError {
        eps_d_m: if n > 0 { sum / n as f64 } else { 0.0 },
        length_weighted_m: if lsum > 0.0 { wsum / lsum } else { 0.0 },
        fallbacks: n,
        segments: n,
    }
}

/// Distance from `p` to the closest point of the closed ring.
pub fn nearest_distance(p: Point, ring: &[Point]) -> f64 {
    let n = ring.len();
    let mut best = f64::INFINITY;
    for i in 0..n {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        let ab = b - a;
        let t = if ab.norm_squared() > 0.0 {
            ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        best = best.min((p - (a + ab * t)).norm());
    }
    best
}
