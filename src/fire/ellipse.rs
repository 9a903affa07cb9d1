//! Elliptical fire shape from rate of spread and wind speed (Anderson's length-to-breadth ratio,
//! as in FARSITE).

/// FARSITE caps the length-to-breadth ratio at 8.
pub const DEFAULT_LB_MAX: f64 = 8.0;

/// Ellipse of the spread rates at one vertex, all m/min.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseParams {
    /// Semi-axis across the wind.
    pub a: f64,
    /// Semi-axis along the wind.
    pub b: f64,
    /// Offset of the ellipse centre downwind of the ignition point.
    pub c: f64,
}

/// Length-to-breadth ratio LB(U), U in m/s, clamped to [1, lb_max].
#[inline]
pub fn length_to_breadth(wind_speed_m_per_s: f64, lb_max: f64) -> f64 {
    let u = wind_speed_m_per_s;
    let lb = 0.936 * (0.2566 * u).exp() + 0.461 * (-0.1548 * u).exp() - 0.397;
    lb.clamp(1.0, lb_max.max(1.0))
}

/// Head-to-back ratio HB(LB).
#[inline]
pub fn head_to_back(lb: f64) -> f64 {
    let r = (lb * lb - 1.0).max(0.0).sqrt();
    (lb + r) / (lb - r)
}

impl EllipseParams {
    /// a, b, c for rate of spread R (m/min) and wind speed U (m/s). Head spread b + c = R.
    ///
    /// ```
    /// use firefront::fire::EllipseParams;
    /// let e = EllipseParams::new(10.0, 0.0, 8.0);
    /// assert!((e.a - 10.0).abs() < 1e-9 && (e.b - 10.0).abs() < 1e-9 && e.c.abs() < 1e-9);
    /// let w = EllipseParams::new(10.0, 5.0, 8.0);
    /// assert!((w.b + w.c - 10.0).abs() < 1e-9 && w.a < w.b);
    /// ```
    #[inline]
    pub fn new(ros_m_per_min: f64, wind_speed_m_per_s: f64, lb_max: f64) -> Self {
        let lb = length_to_breadth(wind_speed_m_per_s, lb_max);
        let hb = head_to_back(lb);
        let back = ros_m_per_min / hb;
        let b = 0.5 * (ros_m_per_min + back);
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
        assert_eq!(head_to_back(1.0), 1.0);
    }
}
