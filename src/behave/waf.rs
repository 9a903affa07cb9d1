//! Wind adjustment factor: midflame wind = 20-ft wind × WAF (Albini & Baughman 1979, as
//! BehavePlus and FARSITE use it; Andrews 2012, RMRS-GTR-266).
//!
//! - Unsheltered (no canopy over the fuel): WAF = 1.83 / ln((20 + 0.36 H) / (0.13 H)), H the fuel
//!   bed depth in ft.
//! - Sheltered: WAF = 0.555 / (√(f H_c) ln((20 + 0.36 H_c) / (0.13 H_c))), H_c the canopy height in
//!   ft and f = CC × CR / 3 the crown fill portion (canopy cover and crown ratio as fractions).
//!   As in BehavePlus, the fuel counts as sheltered only when f ≥ 0.05 and H_c ≥ 6 ft; otherwise
//!   the unsheltered form applies.
//! - Or a value the user gives.

use super::units::m_to_ft;

/// How the wind adjustment factor is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WafMethod {
    /// A given factor in (0, 1].
    Given(f64),
    /// From fuel bed depth and, where present, the canopy.
    Computed(Canopy),
}

/// Canopy over the surface fuel, for the sheltered WAF.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Canopy {
    /// Canopy cover, percent.
    pub cover_pct: f64,
    /// Stand (canopy top) height, m.
    pub height_m: f64,
    /// Crown ratio (crown length / stand height), fraction.
    pub crown_ratio: f64,
}

/// Unsheltered WAF from the fuel bed depth (ft).
///
/// ```
/// // GR2 (depth 1 ft): BehavePlus 0.36.
/// let w = firefront::behave::waf::unsheltered(1.0);
/// assert!((w - 0.3621).abs() < 1e-4);
/// ```
pub fn unsheltered(depth_ft: f64) -> f64 {
    let h = depth_ft.max(1e-6);
    (1.83 / ((20.0 + 0.36 * h) / (0.13 * h)).ln()).min(1.0)
}

/// WAF for a fuel bed of `depth_ft` under `canopy`.
pub fn wind_adjustment_factor(depth_ft: f64, canopy: &Canopy) -> f64 {
    let hc = m_to_ft(canopy.height_m);
    let f = canopy.cover_pct / 100.0 * canopy.crown_ratio / 3.0;
    if f < 0.05 || hc < 6.0 {
        return unsheltered(depth_ft);
    }
    (0.555 / ((f * hc).sqrt() * ((20.0 + 0.36 * hc) / (0.13 * hc)).ln())).min(1.0)
}

/// FARSITE's WAF (`FELocalSite::windreduct`): unsheltered as [`unsheltered`] where the canopy
/// cover is at most 5 % or there is no canopy height, otherwise sheltered with the crown fill
/// f = CC / 3 × π / 4 (a cone in a cylinder, a circle in a square) — the crown ratio plays no part,
/// where BehavePlus takes f = CC × CR / 3 — and no minimum fill or height.
pub fn farsite_wind_adjustment_factor(depth_ft: f64, cover_pct: f64, height_m: f64) -> f64 {
    let hc = m_to_ft(height_m);
    if !(cover_pct > 5.0) || !(hc > 0.0) {
        return unsheltered(depth_ft);
    }
    let f = cover_pct / 100.0 / 3.0 * std::f64::consts::FRAC_PI_4;
    (0.555 / ((f * hc).sqrt() * ((20.0 + 0.36 * hc) / (0.13 * hc)).ln())).min(1.0)
}

impl WafMethod {
    /// The factor for a fuel bed of `depth_ft`.
    pub fn factor(&self, depth_ft: f64) -> f64 {
        match self {
            WafMethod::Given(w) => *w,
            WafMethod::Computed(c) => wind_adjustment_factor(depth_ft, c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::behave::units::ft_to_m;

    /// pyrothermel 0.1.4 (Behave) midflame/20-ft ratios, 20-ft wind 10 mi/h, crown ratio given.
    #[test]
    fn matches_behave() {
        let cases = [
            // depth ft, cover %, height ft, crown ratio, WAF
            (1.0, 0.0, 0.0, 0.0, 0.362_104_263),
            (6.0, 0.0, 0.0, 0.0, 0.546_799_097),
            (0.3, 0.0, 0.0, 0.0, 0.293_019_817),
            (1.0, 10.0, 30.0, 0.5, 0.362_104_263),
            (6.0, 20.0, 60.0, 0.25, 0.546_799_097),
            (0.3, 30.0, 5.0, 0.9, 0.293_019_817),
            (1.0, 50.0, 60.0, 0.5, 0.148_271_828),
            (6.0, 80.0, 100.0, 0.6, 0.095_008_065),
        ];
        for (depth, cc, h, cr, want) in cases {
            let c = Canopy { cover_pct: cc, height_m: ft_to_m(h), crown_ratio: cr };
            let got = wind_adjustment_factor(depth, &c);
            assert!((got - want).abs() < 1e-6 * want.max(1.0), "{depth} {cc} {h} {cr}: {got} vs {want}");
        }
        assert_eq!(WafMethod::Given(0.4).factor(1.0), 0.4);
    }

    /// FARSITE's sheltered WAF is BehavePlus's with the crown ratio π/4 (its fill f = CC/3 · π/4),
    /// switched on from a cover above 5 % (BehavePlus: f ≥ 0.05 and 6 ft); worked by hand for the
    /// FARSITE comparison's crown stand (cover 50 %, 15 m: 0.1233) and the LANDFIRE clip's TL6
    /// cell (75 %, 19 m: 0.0959).
    #[test]
    fn farsite_rule() {
        for (cc, h) in [(50.0, 15.0), (75.0, 19.0), (30.0, 8.0), (90.0, 30.0)] {
            let b = wind_adjustment_factor(
                0.6,
                &Canopy { cover_pct: cc, height_m: h, crown_ratio: std::f64::consts::FRAC_PI_4 },
            );
            let f = farsite_wind_adjustment_factor(0.6, cc, h);
            assert!((f - b).abs() < 1e-12, "{cc} {h}: {f} vs {b}");
        }
        assert!((farsite_wind_adjustment_factor(1.0, 50.0, 15.0) - 0.1233).abs() < 5e-4);
        assert!((farsite_wind_adjustment_factor(1.0, 75.0, 19.0) - 0.0959).abs() < 5e-4);
        // below BehavePlus's minimum fill FARSITE still shelters; at 5 % cover it does not
        let sparse = farsite_wind_adjustment_factor(0.3, 10.0, 15.0);
        assert!(sparse != unsheltered(0.3) && sparse < 1.0);
        assert_eq!(farsite_wind_adjustment_factor(0.3, 5.0, 15.0), unsheltered(0.3));
        assert_eq!(farsite_wind_adjustment_factor(0.3, 60.0, 0.0), unsheltered(0.3));
    }
}
