//! Invariants of the behave module and the ELMFIRE verification cases.

use super::crown::{CrownMethod, FireType};
use super::fuel_models::{lookup, Fuel};
use super::surface::{FuelMoisture, SiteInputs, SurfaceFire, SurfaceFuelbed, SurfaceOptions};
use super::{units, FireBehavior, Stand, Wind};

fn bed(code: &str, m: FuelMoisture) -> SurfaceFuelbed {
    match lookup(code) {
        Some(Fuel::Burnable(f)) => SurfaceFuelbed::new(&f, &m),
        other => panic!("{code}: {other:?}"),
    }
}

const D2L2: FuelMoisture =
    FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 60.0, woody_pct: 90.0 };

fn site(wind_m_s: f64, from: f64, slope: f64, aspect: f64) -> SiteInputs {
    SiteInputs { wind_midflame_m_per_s: wind_m_s, wind_from_deg: from, slope_pct: slope, aspect_deg: aspect }
}

fn spread(b: &SurfaceFuelbed, s: SiteInputs) -> SurfaceFire {
    b.spread(&s, &SurfaceOptions::default())
}

/// ELMFIRE verification case 01: GR2, 1-h 3 %, 10-h 4 %, 100-h 5 %, herb 30 %, 10 mi/h 20-ft
/// wind, WAF 0.362, flat: head ROS 46.15 ft/min. L/W 1.380 with the m/s curve (BehavePlus);
/// ELMFIRE's 2.236 is that curve fed 3.62 mi/h as if it were m/s.
#[test]
fn elmfire_case_01() {
    let m = FuelMoisture { m1h_pct: 3.0, m10h_pct: 4.0, m100h_pct: 5.0, herb_pct: 30.0, woody_pct: 60.0 };
    let b = bed("GR2", m);
    let mid = units::mi_per_h_to_m_per_s(10.0) * 0.362;
    let f = spread(&b, site(mid, 270.0, 0.0, 0.0));
    let ros = units::m_per_min_to_ft_per_min(f.ros_head_m_per_min);
    assert!((ros - 46.15).abs() / 46.15 < 0.01, "{ros} ft/min");
    assert!((f.length_to_breadth - 1.380).abs() < 0.001, "L/W {}", f.length_to_breadth);
    assert!(!f.wind_limited);
    assert!((f.direction_max_spread_deg - 90.0).abs() < 1e-9);
    let elmfire = crate::fire::ellipse::length_to_breadth(10.0_f64 * 0.362, 8.0);
    assert!((elmfire - 2.236).abs() < 0.001, "{elmfire}");
}

/// ELMFIRE verification case 02: Cruz et al. active crown ROS 65.63 m/min at a 12 mi/h 20-ft
/// wind (22.2 km/h at 10 m), 1-h moisture 4 %, CBD 0.18 kg/m³.
#[test]
fn elmfire_case_02_cruz() {
    let fuel = lookup("TL8").unwrap();
    let m = FuelMoisture { m1h_pct: 4.0, m10h_pct: 5.0, m100h_pct: 6.0, herb_pct: 60.0, woody_pct: 90.0 };
    let stand = Stand {
        canopy_cover_pct: 50.0,
        canopy_height_m: 20.0,
        canopy_base_height_m: 1.0,
        canopy_bulk_density_kg_per_m3: 0.18,
        foliar_moisture_pct: 100.0,
    };
    let fb = FireBehavior::new(&fuel, m, Some(stand), CrownMethod::Cruz, SurfaceOptions::default());
    let u20 = units::mi_per_h_to_m_per_s(12.0);
    assert!((units::m_per_s_to_km_per_h(1.15 * u20) - 22.2).abs() < 0.02);
    let b = fb.evaluate(Wind::TwentyFoot { speed_m_per_s: u20, waf: 0.4 }, 0.0, 0.0, 0.0);
    let c = b.crown.unwrap();
    assert!((c.crown_ros_m_per_min - 65.63).abs() / 65.63 < 0.001, "{}", c.crown_ros_m_per_min);
    assert!((super::crown::cruz_active_ros_m_per_min(22.2, 0.18, 4.0) - 65.63).abs() < 0.01);
    assert_eq!(c.fire_type, FireType::Crowning, "{c:?} surface {:?}", b.surface);
    assert_eq!(c.final_ros_m_per_min, c.crown_ros_m_per_min);
}

#[test]
fn no_wind_no_slope_is_a_circle() {
    let b = bed("GR2", D2L2);
    let a = spread(&b, site(0.0, 0.0, 0.0, 0.0));
    let c = spread(&b, site(0.0, 123.0, 0.0, 271.0));
    assert!(a.ros_head_m_per_min > 0.0);
    assert_eq!(a.ros_head_m_per_min, c.ros_head_m_per_min);
    assert_eq!(a.length_to_breadth, 1.0);
    assert!((a.ros_flank_m_per_min - a.ros_head_m_per_min).abs() < 1e-12);
    assert!((a.ros_back_m_per_min - a.ros_head_m_per_min).abs() < 1e-12);
    assert_eq!(a.effective_wind_midflame_m_per_s, 0.0);
    assert!((units::ft_per_min_to_m_per_min(b.ros0_ft_per_min) - a.ros_head_m_per_min).abs() < 1e-12);
}

#[test]
fn too_wet_to_burn_and_non_burnable() {
    // Every dead class at or above GR2's extinction (15 %) and herbs cured (all dead): no fire.
    let wet = FuelMoisture { m1h_pct: 15.0, m10h_pct: 16.0, m100h_pct: 17.0, herb_pct: 30.0, woody_pct: 90.0 };
    let f = spread(&bed("GR2", wet), site(5.0, 0.0, 40.0, 0.0));
    assert_eq!(f.ros_head_m_per_min, 0.0);
    assert_eq!(f.fireline_intensity_kw_per_m, 0.0);
    assert_eq!(f.flame_length_m, 0.0);
    // Just below extinction it does burn.
    let damp = FuelMoisture { m1h_pct: 14.0, m10h_pct: 14.0, m100h_pct: 14.0, ..wet };
    assert!(spread(&bed("GR2", damp), site(5.0, 0.0, 40.0, 0.0)).ros_head_m_per_min > 0.0);
    let nb = FireBehavior::new(&lookup("NB9").unwrap(), D2L2, None, CrownMethod::default(), SurfaceOptions::default());
    let f = nb.evaluate(Wind::Midflame { speed_m_per_s: 10.0 }, 0.0, 100.0, 0.0).surface;
    assert_eq!((f.ros_head_m_per_min, f.fireline_intensity_kw_per_m, f.reaction_intensity_kw_per_m2), (0.0, 0.0, 0.0));
}

#[test]
fn ros_grows_with_wind_and_slope() {
    for code in ["1", "GR2", "SH5", "TU5", "TL8", "SB4"] {
        let b = bed(code, D2L2);
        let mut last = 0.0;
        for k in 0..30 {
            let r = spread(&b, site(k as f64 * 0.5, 180.0, 20.0, 180.0)).ros_head_m_per_min;
            assert!(r >= last, "{code}: wind {} m/s: {r} < {last}", k as f64 * 0.5);
            last = r;
        }
        let mut last = 0.0;
        for k in 0..20 {
            let r = spread(&b, site(2.0, 180.0, k as f64 * 5.0, 180.0)).ros_head_m_per_min;
            assert!(r > last, "{code}: slope {} %: {r} <= {last}", k * 5);
            last = r;
        }
    }
}

#[test]
fn wind_limit_caps_the_effective_wind() {
    let b = bed("TL3", D2L2); // low reaction intensity: a low limit
    let strong = site(15.0, 0.0, 0.0, 0.0);
    let on = spread(&b, strong);
    let off = b.spread(&strong, &SurfaceOptions { wind_limit: false, ..SurfaceOptions::default() });
    assert!(on.wind_limited && !off.wind_limited);
    assert!((on.effective_wind_midflame_m_per_s - b.wind_limit_m_per_s()).abs() < 1e-9);
    assert!(off.effective_wind_midflame_m_per_s > on.effective_wind_midflame_m_per_s);
    assert!(off.ros_head_m_per_min > on.ros_head_m_per_min);
    // Above the limit, more wind changes nothing.
    let stronger = spread(&b, site(25.0, 0.0, 0.0, 0.0));
    assert_eq!(stronger.ros_head_m_per_min, on.ros_head_m_per_min);
    // A light wind is not limited, and on/off agree.
    let light = site(1.0, 0.0, 0.0, 0.0);
    assert_eq!(spread(&b, light), b.spread(&light, &SurfaceOptions { wind_limit: false, ..SurfaceOptions::default() }));
}

#[test]
fn rotating_wind_and_aspect_rotates_the_head() {
    let b = bed("GS2", D2L2);
    let base = spread(&b, site(3.0, 200.0, 40.0, 250.0));
    for d in [10.0, 90.0, 145.0, 300.0] {
        let r = spread(&b, site(3.0, 200.0 + d, 40.0, 250.0 + d));
        assert!((r.ros_head_m_per_min - base.ros_head_m_per_min).abs() < 1e-9 * base.ros_head_m_per_min);
        let want = (base.direction_max_spread_deg + d).rem_euclid(360.0);
        let diff = (r.direction_max_spread_deg - want).rem_euclid(360.0);
        assert!(diff.min(360.0 - diff) < 1e-9, "rotate {d}: {} vs {want}", r.direction_max_spread_deg);
    }
    // Wind from the south (blowing north) on a slope facing south (upslope north): head north.
    let n = spread(&b, site(3.0, 180.0, 40.0, 180.0));
    assert!(n.direction_max_spread_deg.min(360.0 - n.direction_max_spread_deg) < 1e-9);
    // No wind: the head goes upslope, opposite the aspect.
    assert!((spread(&b, site(0.0, 0.0, 40.0, 30.0)).direction_max_spread_deg - 210.0).abs() < 1e-9);
}

#[test]
fn dynamic_curing_moves_herb_load_to_dead() {
    // Below 30 % herb moisture everything is cured: the herb moisture no longer matters.
    let at = |herb: f64| bed("GR4", FuelMoisture { herb_pct: herb, ..D2L2 }).ros0_ft_per_min;
    assert_eq!(at(10.0), at(29.0));
    // Curing dries the bed: more cured herb, faster fire.
    assert!(at(30.0) > at(60.0) && at(60.0) > at(110.0));
    // A static model with live herbs keeps them live (FM2): wetter herbs, slower fire.
    let fm2 = |herb: f64| bed("2", FuelMoisture { herb_pct: herb, ..D2L2 }).ros0_ft_per_min;
    assert!(fm2(10.0) > fm2(29.0));
}

#[test]
fn ellipse_is_consistent() {
    let b = bed("SH7", D2L2);
    let f = spread(&b, site(4.0, 90.0, 30.0, 0.0));
    let hb = crate::fire::ellipse::head_to_back(f.length_to_breadth);
    assert!((f.ros_back_m_per_min * hb - f.ros_head_m_per_min).abs() < 1e-9);
    let b_axis = 0.5 * (f.ros_head_m_per_min + f.ros_back_m_per_min);
    assert!((f.ros_flank_m_per_min - b_axis / f.length_to_breadth).abs() < 1e-12);
    assert!(f.length_to_breadth > 1.0 && f.length_to_breadth <= 8.0);
    // Byram: I = HPA × R, L = 0.45 I^0.46 (Btu, ft, s).
    let i = f.heat_per_unit_area_kj_per_m2 * f.ros_head_m_per_min / 60.0;
    assert!((i - f.fireline_intensity_kw_per_m).abs() < 1e-9 * i);
    let l = 0.45 * units::kw_per_m_to_btu_per_ft_s(i).powf(0.46);
    assert!((units::m_to_ft(f.flame_length_m) - l).abs() < 1e-9);
}

#[test]
fn scott_reinhardt_fire_types_follow_the_thresholds() {
    let fuel = lookup("TU5").unwrap();
    let stand = |cbh: f64, cbd: f64| Stand {
        canopy_cover_pct: 60.0,
        canopy_height_m: 20.0,
        canopy_base_height_m: cbh,
        canopy_bulk_density_kg_per_m3: cbd,
        foliar_moisture_pct: 100.0,
    };
    let run = |cbh: f64, cbd: f64, wind: f64| {
        let fb = FireBehavior::new(&fuel, D2L2, Some(stand(cbh, cbd)), CrownMethod::ScottReinhardt, Default::default());
        fb.evaluate(Wind::TwentyFoot { speed_m_per_s: wind, waf: fb.waf() }, 0.0, 0.0, 0.0).crown.unwrap()
    };
    // Very high crown base: never initiated; dense canopy, strong wind: conditional.
    assert_eq!(run(30.0, 0.01, 1.0).fire_type, FireType::Surface);
    assert_eq!(run(30.0, 0.4, 20.0).fire_type, FireType::Conditional);
    // Low base: torching at light wind on a sparse canopy, crowning when dense and windy.
    let t = run(0.5, 0.02, 3.0);
    assert_eq!(t.fire_type, FireType::Torching);
    assert!(t.crown_fraction_burned > 0.0 && t.crown_fraction_burned <= 1.0);
    let a = run(0.5, 0.4, 20.0);
    assert_eq!(a.fire_type, FireType::Crowning);
    assert!(a.crown_ros_m_per_min >= a.critical_active_ros_m_per_min);
    // The crowning index is the wind at which the crown rate meets 3/CBD.
    let ci = a.crowning_index_20ft_m_per_s.unwrap();
    let at_ci = run(0.5, 0.4, ci);
    assert!((at_ci.crown_ros_m_per_min - at_ci.critical_active_ros_m_per_min).abs() < 1e-6 * at_ci.crown_ros_m_per_min);
}

/// Thomas's crown flame length is Rothermel's (1991) English-unit form: 1000 Btu/ft/s (3461 kW/m)
/// gives 0.2 × 1000^(2/3) = 20 ft; and FlamMap's own crown cells (pyretechnics' FlamMap run on its
/// LANDFIRE landscape: 369.9 kW/m → 1.37 m, 13 698 kW/m → 15.25 m, read from its `FL_ft.tif` and
/// `FLI_BTU_ft-s.tif`).
#[test]
fn thomas_flame_length_is_in_english_units() {
    use super::crown::thomas_flame_length_m;
    let i = units::btu_per_ft_s_to_kw_per_m(1000.0);
    assert!((thomas_flame_length_m(i) - units::ft_to_m(20.0)).abs() < 1e-9);
    assert!((thomas_flame_length_m(369.9) - 1.372).abs() < 0.005);
    assert!((thomas_flame_length_m(13_698.0) - 15.25).abs() < 0.05);
    assert_eq!(thomas_flame_length_m(0.0), 0.0);
    assert_eq!(thomas_flame_length_m(-5.0), 0.0);
}
