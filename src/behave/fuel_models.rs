//! Standard surface fuel models as data: Anderson's 13 and Scott & Burgan's 40, the non-burnable
//! codes, lookup by number or code, and custom models (serde).
//!
//! Sources (tables carried in as data, not code):
//! - Anderson, H.E. 1982. *Aids to determining fuel models for estimating fire behavior.*
//!   USDA For. Serv. Gen. Tech. Rep. INT-122. Models 1–13. Loads here are the lb/ft² values of
//!   Albini 1976 (INT-30) / Rothermel 1972, of which Anderson's t/ac figures are the rounding
//!   (e.g. model 1: 0.034 lb/ft² = 0.74 t/ac); BehavePlus uses the same values.
//! - Scott, J.H.; Burgan, R.E. 2005. *Standard fire behavior fuel models: a comprehensive set for
//!   use with Rothermel's surface fire spread model.* RMRS-GTR-153, Table 7 (loads t/ac, SAV 1/ft,
//!   depth ft, dead moisture of extinction %, heat content Btu/lb). Models 101–204 and the
//!   non-burnable codes 91–99 (NB1 urban, NB2 snow/ice, NB3 agriculture, NB8 water, NB9 bare).
//! - 10-h and 100-h SAV are 109 and 30 1/ft for every model; particle density 32 lb/ft³, total
//!   mineral 5.55 %, effective mineral 1 % (Rothermel 1972) live in `surface.rs`.
//!
//! One known difference: Anderson's model 7 live woody SAV is 1550 1/ft; Behave (the C++
//! library behind BehavePlus and pyrothermel) carries 1500. This table follows the publication.

use serde::{Deserialize, Serialize};

use super::units::ton_per_acre_to_lb_per_ft2;

/// A burnable surface fuel model in the units of the published tables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuelModel {
    /// Fuel model number (1–13 Anderson, 101–204 Scott & Burgan, other numbers for custom ones).
    pub number: u16,
    /// Short code (`"GR2"`, `"FM1"`).
    pub code: String,
    /// Dead 1-h, 10-h, 100-h loads, lb/ft².
    pub load_1h_lb_per_ft2: f64,
    pub load_10h_lb_per_ft2: f64,
    pub load_100h_lb_per_ft2: f64,
    /// Live herbaceous load, lb/ft².
    pub load_herb_lb_per_ft2: f64,
    /// Live woody load, lb/ft².
    pub load_woody_lb_per_ft2: f64,
    /// Surface-area-to-volume ratio of the 1-h class, 1/ft.
    pub sav_1h_per_ft: f64,
    /// SAV of the live herbaceous class, 1/ft.
    pub sav_herb_per_ft: f64,
    /// SAV of the live woody class, 1/ft.
    pub sav_woody_per_ft: f64,
    /// Fuel bed depth, ft.
    pub depth_ft: f64,
    /// Dead fuel moisture of extinction, percent.
    pub mx_dead_pct: f64,
    /// Low heat content of dead fuel, Btu/lb.
    pub heat_dead_btu_per_lb: f64,
    /// Low heat content of live fuel, Btu/lb.
    pub heat_live_btu_per_lb: f64,
    /// Dynamic model: live herbaceous load cures into dead 1-h fuel as herb moisture falls.
    pub dynamic: bool,
}

impl FuelModel {
    /// Every problem of a (custom) model, each as `field: message`.
    pub fn check(&self) -> Vec<String> {
        let mut p = Vec::new();
        let loads = [
            ("load_1h_lb_per_ft2", self.load_1h_lb_per_ft2),
            ("load_10h_lb_per_ft2", self.load_10h_lb_per_ft2),
            ("load_100h_lb_per_ft2", self.load_100h_lb_per_ft2),
            ("load_herb_lb_per_ft2", self.load_herb_lb_per_ft2),
            ("load_woody_lb_per_ft2", self.load_woody_lb_per_ft2),
        ];
        for (k, v) in loads {
            if !(v >= 0.0 && v.is_finite()) {
                p.push(format!("{k}: must be a finite load >= 0 (got {v})"));
            }
        }
        let positives = [
            ("sav_1h_per_ft", self.sav_1h_per_ft),
            ("sav_herb_per_ft", self.sav_herb_per_ft),
            ("sav_woody_per_ft", self.sav_woody_per_ft),
            ("depth_ft", self.depth_ft),
            ("heat_dead_btu_per_lb", self.heat_dead_btu_per_lb),
            ("heat_live_btu_per_lb", self.heat_live_btu_per_lb),
        ];
        for (k, v) in positives {
            if !(v > 0.0 && v.is_finite()) {
                p.push(format!("{k}: must be finite and > 0 (got {v})"));
            }
        }
        if !(self.mx_dead_pct > 0.0 && self.mx_dead_pct <= 100.0) {
            p.push(format!("mx_dead_pct: must be in (0, 100] (got {})", self.mx_dead_pct));
        }
        if self.load_1h_lb_per_ft2 + self.load_10h_lb_per_ft2 + self.load_100h_lb_per_ft2 <= 0.0 {
            p.push("load_1h_lb_per_ft2: a burnable model needs some dead fuel".into());
        }
        p
    }
}

/// What a fuel code stands for.
#[derive(Debug, Clone, PartialEq)]
pub enum Fuel {
    /// A model Rothermel's equations apply to.
    Burnable(FuelModel),
    /// Scott & Burgan's non-burnable codes 91–99: no surface fire.
    NonBurnable { number: u16, code: &'static str },
}

/// Non-burnable codes of Scott & Burgan (2005).
pub const NON_BURNABLE: [(u16, &str); 5] = [(91, "NB1"), (92, "NB2"), (93, "NB3"), (98, "NB8"), (99, "NB9")];

/// One row of a published table: number, code, loads (1-h, 10-h, 100-h, herb, woody), SAV (1-h,
/// herb, woody), depth, dead moisture of extinction, heat content (dead = live), dynamic.
type Row = (u16, &'static str, [f64; 5], [f64; 3], f64, f64, f64, bool);

/// Anderson (1982) models 1–13, loads in lb/ft² (Albini 1976), SAV 1/ft, depth ft, Mx %, Btu/lb.
/// Herb SAV 1500 where a model has no herb load (it then has no effect).
const ANDERSON_LB_FT2: [Row; 13] = [
    (1, "FM1", [0.034, 0.0, 0.0, 0.0, 0.0], [3500.0, 1500.0, 1500.0], 1.0, 12.0, 8000.0, false),
    (2, "FM2", [0.092, 0.046, 0.023, 0.023, 0.0], [3000.0, 1500.0, 1500.0], 1.0, 15.0, 8000.0, false),
    (3, "FM3", [0.138, 0.0, 0.0, 0.0, 0.0], [1500.0, 1500.0, 1500.0], 2.5, 25.0, 8000.0, false),
    (4, "FM4", [0.230, 0.184, 0.092, 0.0, 0.230], [2000.0, 1500.0, 1500.0], 6.0, 20.0, 8000.0, false),
    (5, "FM5", [0.046, 0.023, 0.0, 0.0, 0.092], [2000.0, 1500.0, 1500.0], 2.0, 20.0, 8000.0, false),
    (6, "FM6", [0.069, 0.115, 0.092, 0.0, 0.0], [1750.0, 1500.0, 1500.0], 2.5, 25.0, 8000.0, false),
    (7, "FM7", [0.052, 0.086, 0.069, 0.0, 0.017], [1750.0, 1500.0, 1550.0], 2.5, 40.0, 8000.0, false),
    (8, "FM8", [0.069, 0.046, 0.115, 0.0, 0.0], [2000.0, 1500.0, 1500.0], 0.2, 30.0, 8000.0, false),
    (9, "FM9", [0.134, 0.019, 0.007, 0.0, 0.0], [2500.0, 1500.0, 1500.0], 0.2, 25.0, 8000.0, false),
    (10, "FM10", [0.138, 0.092, 0.230, 0.0, 0.092], [2000.0, 1500.0, 1500.0], 1.0, 25.0, 8000.0, false),
    (11, "FM11", [0.069, 0.207, 0.253, 0.0, 0.0], [1500.0, 1500.0, 1500.0], 1.0, 15.0, 8000.0, false),
    (12, "FM12", [0.184, 0.644, 0.759, 0.0, 0.0], [1500.0, 1500.0, 1500.0], 2.3, 20.0, 8000.0, false),
    (13, "FM13", [0.322, 1.058, 1.288, 0.0, 0.0], [1500.0, 1500.0, 1500.0], 3.0, 25.0, 8000.0, false),
];

/// Scott & Burgan (2005) Table 7, loads in t/ac. SAV of an absent class is set to a placeholder
/// (it carries no load, so it has no effect). Dynamic per the publication (GR, GS, SH1, SH9, TU1,
/// TU3); the others carry no herb load, so the flag would not matter.
const SCOTT_BURGAN_T_AC: [Row; 40] = [
    (101, "GR1", [0.10, 0.0, 0.0, 0.30, 0.0], [2200.0, 2000.0, 1500.0], 0.4, 15.0, 8000.0, true),
    (102, "GR2", [0.10, 0.0, 0.0, 1.00, 0.0], [2000.0, 1800.0, 1500.0], 1.0, 15.0, 8000.0, true),
    (103, "GR3", [0.10, 0.40, 0.0, 1.50, 0.0], [1500.0, 1300.0, 1500.0], 2.0, 30.0, 8000.0, true),
    (104, "GR4", [0.25, 0.0, 0.0, 1.90, 0.0], [2000.0, 1800.0, 1500.0], 2.0, 15.0, 8000.0, true),
    (105, "GR5", [0.40, 0.0, 0.0, 2.50, 0.0], [1800.0, 1600.0, 1500.0], 1.5, 40.0, 8000.0, true),
    (106, "GR6", [0.10, 0.0, 0.0, 3.40, 0.0], [2200.0, 2000.0, 1500.0], 1.5, 40.0, 9000.0, true),
    (107, "GR7", [1.00, 0.0, 0.0, 5.40, 0.0], [2000.0, 1800.0, 1500.0], 3.0, 15.0, 8000.0, true),
    (108, "GR8", [0.50, 1.00, 0.0, 7.30, 0.0], [1500.0, 1300.0, 1500.0], 4.0, 30.0, 8000.0, true),
    (109, "GR9", [1.00, 1.00, 0.0, 9.00, 0.0], [1800.0, 1600.0, 1500.0], 5.0, 40.0, 8000.0, true),
    (121, "GS1", [0.20, 0.0, 0.0, 0.50, 0.65], [2000.0, 1800.0, 1800.0], 0.9, 15.0, 8000.0, true),
    (122, "GS2", [0.50, 0.50, 0.0, 0.60, 1.00], [2000.0, 1800.0, 1800.0], 1.5, 15.0, 8000.0, true),
    (123, "GS3", [0.30, 0.25, 0.0, 1.45, 1.25], [1800.0, 1600.0, 1600.0], 1.8, 40.0, 8000.0, true),
    (124, "GS4", [1.90, 0.30, 0.10, 3.40, 7.10], [1800.0, 1600.0, 1600.0], 2.1, 40.0, 8000.0, true),
    (141, "SH1", [0.25, 0.25, 0.0, 0.15, 1.30], [2000.0, 1800.0, 1600.0], 1.0, 15.0, 8000.0, true),
    (142, "SH2", [1.35, 2.40, 0.75, 0.0, 3.85], [2000.0, 1800.0, 1600.0], 1.0, 15.0, 8000.0, false),
    (143, "SH3", [0.45, 3.00, 0.0, 0.0, 6.20], [1600.0, 1800.0, 1400.0], 2.4, 40.0, 8000.0, false),
    (144, "SH4", [0.85, 1.15, 0.20, 0.0, 2.55], [2000.0, 1800.0, 1600.0], 3.0, 30.0, 8000.0, false),
    (145, "SH5", [3.60, 2.10, 0.0, 0.0, 2.90], [750.0, 1800.0, 1600.0], 6.0, 15.0, 8000.0, false),
    (146, "SH6", [2.90, 1.45, 0.0, 0.0, 1.40], [750.0, 1800.0, 1600.0], 2.0, 30.0, 8000.0, false),
    (147, "SH7", [3.50, 5.30, 2.20, 0.0, 3.40], [750.0, 1800.0, 1600.0], 6.0, 15.0, 8000.0, false),
    (148, "SH8", [2.05, 3.40, 0.85, 0.0, 4.35], [750.0, 1800.0, 1600.0], 3.0, 40.0, 8000.0, false),
    (149, "SH9", [4.50, 2.45, 0.0, 1.55, 7.00], [750.0, 1800.0, 1500.0], 4.4, 40.0, 8000.0, true),
    (161, "TU1", [0.20, 0.90, 1.50, 0.20, 0.90], [2000.0, 1800.0, 1600.0], 0.6, 20.0, 8000.0, true),
    (162, "TU2", [0.95, 1.80, 1.25, 0.0, 0.20], [2000.0, 1800.0, 1600.0], 1.0, 30.0, 8000.0, false),
    (163, "TU3", [1.10, 0.15, 0.25, 0.65, 1.10], [1800.0, 1600.0, 1400.0], 1.3, 30.0, 8000.0, true),
    (164, "TU4", [4.50, 0.0, 0.0, 0.0, 2.00], [2300.0, 1800.0, 2000.0], 0.5, 12.0, 8000.0, false),
    (165, "TU5", [4.00, 4.00, 3.00, 0.0, 3.00], [1500.0, 1800.0, 750.0], 1.0, 25.0, 8000.0, false),
    (181, "TL1", [1.00, 2.20, 3.60, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 0.2, 30.0, 8000.0, false),
    (182, "TL2", [1.40, 2.30, 2.20, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 0.2, 25.0, 8000.0, false),
    (183, "TL3", [0.50, 2.20, 2.80, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 0.3, 20.0, 8000.0, false),
    (184, "TL4", [0.50, 1.50, 4.20, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 0.4, 25.0, 8000.0, false),
    (185, "TL5", [1.15, 2.50, 4.40, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 0.6, 25.0, 8000.0, false),
    (186, "TL6", [2.40, 1.20, 1.20, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 0.3, 25.0, 8000.0, false),
    (187, "TL7", [0.30, 1.40, 8.10, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 0.4, 25.0, 8000.0, false),
    (188, "TL8", [5.80, 1.40, 1.10, 0.0, 0.0], [1800.0, 1800.0, 1600.0], 0.3, 35.0, 8000.0, false),
    (189, "TL9", [6.65, 3.30, 4.15, 0.0, 0.0], [1800.0, 1800.0, 1600.0], 0.6, 35.0, 8000.0, false),
    (201, "SB1", [1.50, 3.00, 11.00, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 1.0, 25.0, 8000.0, false),
    (202, "SB2", [4.50, 4.25, 4.00, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 1.0, 25.0, 8000.0, false),
    (203, "SB3", [5.50, 2.75, 3.00, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 1.2, 25.0, 8000.0, false),
    (204, "SB4", [5.25, 3.50, 5.25, 0.0, 0.0], [2000.0, 1800.0, 1600.0], 2.7, 25.0, 8000.0, false),
];

fn from_row(r: &Row, load_to_lb_ft2: fn(f64) -> f64) -> FuelModel {
    let (number, code, load, sav, depth, mx, heat, dynamic) = *r;
    FuelModel {
        number,
        code: code.to_string(),
        load_1h_lb_per_ft2: load_to_lb_ft2(load[0]),
        load_10h_lb_per_ft2: load_to_lb_ft2(load[1]),
        load_100h_lb_per_ft2: load_to_lb_ft2(load[2]),
        load_herb_lb_per_ft2: load_to_lb_ft2(load[3]),
        load_woody_lb_per_ft2: load_to_lb_ft2(load[4]),
        sav_1h_per_ft: sav[0],
        sav_herb_per_ft: sav[1],
        sav_woody_per_ft: sav[2],
        depth_ft: depth,
        mx_dead_pct: mx,
        heat_dead_btu_per_lb: heat,
        heat_live_btu_per_lb: heat,
        dynamic,
    }
}

/// Every standard burnable model, Anderson's then Scott & Burgan's.
pub fn standard_models() -> Vec<FuelModel> {
    ANDERSON_LB_FT2
        .iter()
        .map(|r| from_row(r, |v| v))
        .chain(SCOTT_BURGAN_T_AC.iter().map(|r| from_row(r, ton_per_acre_to_lb_per_ft2)))
        .collect()
}

/// Whether cells of fuel code `code` can burn: a built-in burnable model, or one of the custom
/// models' `custom_codes`.
pub fn burnable_code(code: u16, custom_codes: &[u16]) -> bool {
    code != 0 && (custom_codes.contains(&code) || matches!(lookup(&code.to_string()), Some(Fuel::Burnable(_))))
}

/// Look a standard model up by number (`"101"`, `"1"`) or code (`"GR2"`, `"FM1"`, `"NB8"`),
/// case-insensitive. `None` when nothing matches.
///
/// ```
/// use firefront::behave::fuel_models::{lookup, Fuel};
/// let Some(Fuel::Burnable(gr2)) = lookup("gr2") else { panic!() };
/// assert_eq!(gr2.number, 102);
/// assert!(matches!(lookup("98"), Some(Fuel::NonBurnable { code: "NB8", .. })));
/// assert!(lookup("GR10").is_none());
/// ```
pub fn lookup(key: &str) -> Option<Fuel> {
    let key = key.trim();
    let number: Option<u16> = key.parse().ok();
    let upper = key.to_ascii_uppercase();
    let hit = |n: u16, code: &str| number == Some(n) || upper == code;
    if let Some(&(number, code)) = NON_BURNABLE.iter().find(|(n, c)| hit(*n, c)) {
        return Some(Fuel::NonBurnable { number, code });
    }
    ANDERSON_LB_FT2
        .iter()
        .find(|r| hit(r.0, r.1))
        .map(|r| from_row(r, |v| v))
        .or_else(|| SCOTT_BURGAN_T_AC.iter().find(|r| hit(r.0, r.1)).map(|r| from_row(r, ton_per_acre_to_lb_per_ft2)))
        .map(Fuel::Burnable)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_complete_and_valid() {
        let all = standard_models();
        assert_eq!(all.len(), 53);
        for m in &all {
            assert!(m.check().is_empty(), "{}: {:?}", m.code, m.check());
            assert!(matches!(lookup(&m.number.to_string()), Some(Fuel::Burnable(ref x)) if x == m));
            assert!(matches!(lookup(&m.code), Some(Fuel::Burnable(ref x)) if x == m));
        }
        for (n, c) in NON_BURNABLE {
            assert_eq!(lookup(c), Some(Fuel::NonBurnable { number: n, code: c }));
        }
        assert!(lookup("14").is_none() && lookup("").is_none() && lookup("NB4").is_none());
    }

    #[test]
    fn spot_values_from_the_publications() {
        let Some(Fuel::Burnable(gr2)) = lookup("GR2") else { panic!() };
        assert!((gr2.load_herb_lb_per_ft2 - 1.0 * 2000.0 / 43560.0).abs() < 1e-12);
        assert!(gr2.dynamic && gr2.sav_1h_per_ft == 2000.0);
        let Some(Fuel::Burnable(gr6)) = lookup("106") else { panic!() };
        assert_eq!(gr6.heat_dead_btu_per_lb, 9000.0);
        let Some(Fuel::Burnable(fm7)) = lookup("7") else { panic!() };
        assert_eq!(fm7.sav_woody_per_ft, 1550.0);
    }

    #[test]
    fn custom_models_reject_unknown_keys() {
        let Some(Fuel::Burnable(m)) = lookup("TL8") else { panic!() };
        let s = serde_json::to_string(&m).unwrap();
        let back: FuelModel = serde_json::from_str(&s).unwrap();
        assert_eq!(back, m);
        let bad = s.replacen("\"dynamic\"", "\"dinamic\"", 1);
        assert!(serde_json::from_str::<FuelModel>(&bad).is_err());
    }
}
