//! Every unit conversion of the behave module, in one place.
//!
//! Rothermel's model is written in US customary units (ft, lb, Btu, min); the module computes in
//! them internally and converts at its edges with these constants, so a conversion factor is
//! never typed twice.

/// Metres per foot (exact).
pub const M_PER_FT: f64 = 0.3048;
/// Metres per statute mile (exact).
pub const M_PER_MI: f64 = 1609.344;
/// Kilograms per pound (exact).
pub const KG_PER_LB: f64 = 0.453_592_37;
/// Kilojoules per international-table Btu.
pub const KJ_PER_BTU: f64 = 1.055_055_852_62;
/// Square feet per acre (exact).
pub const FT2_PER_ACRE: f64 = 43_560.0;
/// Pounds per short ton (exact).
pub const LB_PER_TON: f64 = 2000.0;

/// ft → m.
#[inline]
pub fn ft_to_m(ft: f64) -> f64 {
    ft * M_PER_FT
}
/// m → ft.
#[inline]
pub fn m_to_ft(m: f64) -> f64 {
    m / M_PER_FT
}
/// ft/min → m/min.
#[inline]
pub fn ft_per_min_to_m_per_min(v: f64) -> f64 {
    v * M_PER_FT
}
/// m/min → ft/min.
#[inline]
pub fn m_per_min_to_ft_per_min(v: f64) -> f64 {
    v / M_PER_FT
}
/// ft/min → m/s.
#[inline]
pub fn ft_per_min_to_m_per_s(v: f64) -> f64 {
    v * M_PER_FT / 60.0
}
/// m/s → ft/min.
#[inline]
pub fn m_per_s_to_ft_per_min(v: f64) -> f64 {
    v * 60.0 / M_PER_FT
}
/// mi/h → m/s.
#[inline]
pub fn mi_per_h_to_m_per_s(v: f64) -> f64 {
    v * M_PER_MI / 3600.0
}
/// m/s → mi/h.
#[inline]
pub fn m_per_s_to_mi_per_h(v: f64) -> f64 {
    v * 3600.0 / M_PER_MI
}
/// mi/h → ft/min (88 ft/min per mi/h).
#[inline]
pub fn mi_per_h_to_ft_per_min(v: f64) -> f64 {
    v * 88.0
}
/// m/s → km/h.
#[inline]
pub fn m_per_s_to_km_per_h(v: f64) -> f64 {
    v * 3.6
}
/// lb/ft² → kg/m².
#[inline]
pub fn lb_per_ft2_to_kg_per_m2(v: f64) -> f64 {
    v * KG_PER_LB / (M_PER_FT * M_PER_FT)
}
/// kg/m² → lb/ft².
#[inline]
pub fn kg_per_m2_to_lb_per_ft2(v: f64) -> f64 {
    v * (M_PER_FT * M_PER_FT) / KG_PER_LB
}
/// short tons/acre → lb/ft² (Scott & Burgan tabulate loads in t/ac).
#[inline]
pub fn ton_per_acre_to_lb_per_ft2(v: f64) -> f64 {
    v * LB_PER_TON / FT2_PER_ACRE
}
/// kg/m³ → lb/ft³.
#[inline]
pub fn kg_per_m3_to_lb_per_ft3(v: f64) -> f64 {
    v * M_PER_FT.powi(3) / KG_PER_LB
}
/// Btu/lb → kJ/kg.
#[inline]
pub fn btu_per_lb_to_kj_per_kg(v: f64) -> f64 {
    v * KJ_PER_BTU / KG_PER_LB
}
/// kJ/kg → Btu/lb.
#[inline]
pub fn kj_per_kg_to_btu_per_lb(v: f64) -> f64 {
    v * KG_PER_LB / KJ_PER_BTU
}
/// Btu/ft² → kJ/m² (heat per unit area).
#[inline]
pub fn btu_per_ft2_to_kj_per_m2(v: f64) -> f64 {
    v * KJ_PER_BTU / (M_PER_FT * M_PER_FT)
}
/// kJ/m² → Btu/ft².
#[inline]
pub fn kj_per_m2_to_btu_per_ft2(v: f64) -> f64 {
    v * (M_PER_FT * M_PER_FT) / KJ_PER_BTU
}
/// Btu/ft²/min → kW/m² (reaction intensity).
#[inline]
pub fn btu_per_ft2_min_to_kw_per_m2(v: f64) -> f64 {
    btu_per_ft2_to_kj_per_m2(v) / 60.0
}
/// Btu/ft/s → kW/m (fireline intensity).
#[inline]
pub fn btu_per_ft_s_to_kw_per_m(v: f64) -> f64 {
    v * KJ_PER_BTU / M_PER_FT
}
/// kW/m → Btu/ft/s.
#[inline]
pub fn kw_per_m_to_btu_per_ft_s(v: f64) -> f64 {
    v * M_PER_FT / KJ_PER_BTU
}
/// Slope in percent (rise/run × 100) → degrees.
#[inline]
pub fn slope_pct_to_deg(pct: f64) -> f64 {
    (pct / 100.0).atan().to_degrees()
}
/// Slope in degrees → percent.
#[inline]
pub fn slope_deg_to_pct(deg: f64) -> f64 {
    deg.to_radians().tan() * 100.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_and_known_factors() {
        assert!((mi_per_h_to_m_per_s(1.0) - 0.44704).abs() < 1e-12);
        assert!((mi_per_h_to_ft_per_min(1.0) - m_per_s_to_ft_per_min(mi_per_h_to_m_per_s(1.0))).abs() < 1e-9);
        assert!((btu_per_ft_s_to_kw_per_m(1.0) - 3.46146).abs() < 1e-4);
        assert!((btu_per_lb_to_kj_per_kg(8000.0) - 18_608.0).abs() < 1.0);
        assert!((ton_per_acre_to_lb_per_ft2(1.0) - 0.045_913_7).abs() < 1e-6);
        assert!((lb_per_ft2_to_kg_per_m2(1.0) - 4.882_43).abs() < 1e-4);
        assert!((kg_per_m2_to_lb_per_ft2(lb_per_ft2_to_kg_per_m2(0.3)) - 0.3).abs() < 1e-12);
        assert!((kj_per_m2_to_btu_per_ft2(btu_per_ft2_to_kj_per_m2(500.0)) - 500.0).abs() < 1e-9);
        assert!((slope_pct_to_deg(100.0) - 45.0).abs() < 1e-12);
        assert!((slope_deg_to_pct(slope_pct_to_deg(30.0)) - 30.0).abs() < 1e-9);
        assert!((ft_to_m(m_to_ft(2.0)) - 2.0).abs() < 1e-12);
        assert!((kw_per_m_to_btu_per_ft_s(btu_per_ft_s_to_kw_per_m(7.0)) - 7.0).abs() < 1e-12);
        assert!((kj_per_kg_to_btu_per_lb(btu_per_lb_to_kj_per_kg(9000.0)) - 9000.0).abs() < 1e-9);
    }
}
