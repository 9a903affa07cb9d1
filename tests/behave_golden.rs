//! Surface fire behaviour against Behave (the C++ library behind BehavePlus), through
//! pyrothermel 0.1.4: `tests/fixtures/behave_golden.csv`, made by `scripts/behave-golden.py`
//! (see its header for the traps it handles). No Python at test time.

use firefront::behave::fuel_models::{lookup, Fuel};
use firefront::behave::surface::{FuelMoisture, SiteInputs, SurfaceFuelbed, SurfaceOptions};
use firefront::behave::units;

struct Row {
    fuel: String,
    moisture: FuelMoisture,
    wind_mph: f64,
    wind_from_deg: f64,
    slope_pct: f64,
    aspect_deg: f64,
    ros_ft_min: f64,
    direction_deg: f64,
    fli_btu_ft_s: f64,
    flame_ft: f64,
    ir_btu_ft2_min: f64,
    back_ft_min: f64,
}

fn rows() -> Vec<Row> {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/behave_golden.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let idx: Vec<usize> = [
        "m1h_pct",
        "m10h_pct",
        "m100h_pct",
        "mherb_pct",
        "mwoody_pct",
        "wind_midflame_mph",
        "wind_from_deg",
        "slope_pct",
        "aspect_deg",
        "ros_head_ft_per_min",
        "direction_max_deg",
        "fireline_intensity_btu_per_ft_s",
        "flame_length_ft",
        "reaction_intensity_btu_per_ft2_min",
        "ros_back_ft_per_min",
    ]
    .iter()
    .map(|n| col(n))
    .collect();
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v: Vec<f64> = idx.iter().map(|&i| f[i].parse().unwrap()).collect();
            Row {
                fuel: f[col("fuel")].to_string(),
                moisture: FuelMoisture {
                    m1h_pct: v[0],
                    m10h_pct: v[1],
                    m100h_pct: v[2],
                    herb_pct: v[3],
                    woody_pct: v[4],
                },
                wind_mph: v[5],
                wind_from_deg: v[6],
                slope_pct: v[7],
                aspect_deg: v[8],
                ros_ft_min: v[9],
                direction_deg: v[10],
                fli_btu_ft_s: v[11],
                flame_ft: v[12],
                ir_btu_ft2_min: v[13],
                back_ft_min: v[14],
            }
        })
        .collect()
}

fn rel(got: f64, want: f64) -> f64 {
    if want.abs() < 1e-9 {
        got.abs()
    } else {
        (got - want).abs() / want.abs()
    }
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

#[test]
fn surface_fire_matches_behave() {
    let rows = rows();
    assert!(rows.len() > 1300, "the table has {} rows", rows.len());
    let models: std::collections::BTreeSet<&str> = rows.iter().map(|r| r.fuel.as_str()).collect();
    assert_eq!(models.len(), 53, "every standard model is in the table");
    let mut worst = [0.0f64; 6];
    let mut failures = Vec::new();
    let mut limited = 0;
    for r in &rows {
        let Some(Fuel::Burnable(model)) = lookup(&r.fuel.replace("FM", "")) else { panic!("{}", r.fuel) };
        let bed = SurfaceFuelbed::new(&model, &r.moisture);
        let site = SiteInputs {
            wind_midflame_m_per_s: units::mi_per_h_to_m_per_s(r.wind_mph),
            wind_from_deg: r.wind_from_deg,
            slope_pct: r.slope_pct,
            aspect_deg: r.aspect_deg,
        };
        let fire = bed.spread(&site, &SurfaceOptions::default());
        let ros = units::m_per_min_to_ft_per_min(fire.ros_head_m_per_min);
        limited += fire.wind_limited as usize;
        let errs = [
            rel(ros, r.ros_ft_min),
            if r.ros_ft_min > 1e-6 && (r.wind_mph > 0.0 || r.slope_pct > 0.0) {
                angle_diff(fire.direction_max_spread_deg, r.direction_deg)
            } else {
                0.0
            },
            rel(units::kw_per_m_to_btu_per_ft_s(fire.fireline_intensity_kw_per_m), r.fli_btu_ft_s),
            rel(units::m_to_ft(fire.flame_length_m), r.flame_ft),
            rel(bed.reaction_intensity_btu_per_ft2_min, r.ir_btu_ft2_min),
            rel(units::m_per_min_to_ft_per_min(fire.ros_back_m_per_min), r.back_ft_min),
        ];
        let limits = [0.01, 1.0, 0.02, 0.02, 0.01, 0.02];
        for k in 0..6 {
            worst[k] = worst[k].max(errs[k]);
        }
        if errs.iter().zip(&limits).any(|(e, l)| e > l) {
            failures.push(format!(
                "{} m={:?} wind={} from={} slope={} aspect={}: ros {ros:.4} vs {:.4}, dir {:.2} vs {:.2}, errs {errs:.4?}",
                r.fuel,
                r.moisture,
                r.wind_mph,
                r.wind_from_deg,
                r.slope_pct,
                r.aspect_deg,
                r.ros_ft_min,
                fire.direction_max_spread_deg,
                r.direction_deg
            ));
        }
    }
    println!(
        "{} rows ({limited} wind-limited); worst: head ROS {:.4} %, direction {:.4} deg, fireline intensity {:.4} %, flame length {:.4} %, \
         reaction intensity {:.4} %, back ROS {:.4} %",
        rows.len(),
        worst[0] * 100.0,
        worst[1],
        worst[2] * 100.0,
        worst[3] * 100.0,
        worst[4] * 100.0,
        worst[5] * 100.0
    );
    assert!(
        failures.is_empty(),
        "{} of {} rows off:\n{}",
        failures.len(),
        rows.len(),
        failures[..failures.len().min(30)].join("\n")
    );
}

/// Crown fire (Scott & Reinhardt) against Behave's doCrownRunScottAndReinhardt:
/// `tests/fixtures/behave_crown_golden.csv` (`scripts/behave-golden.py crown`).
#[test]
fn crown_fire_matches_behave() {
    use firefront::behave::crown::{CrownMethod, FireType};
    use firefront::behave::{FireBehavior, Stand, Wind};
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/behave_crown_golden.csv"))
        .unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut n = 0;
    let mut types = std::collections::BTreeMap::new();
    let mut failures = Vec::new();
    let mut worst = [0.0f64; 4];
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let get = |name: &str| -> f64 { f[header.iter().position(|h| *h == name).unwrap()].parse().unwrap() };
        let fuel = lookup(&f[0].replace("FM", "")).unwrap();
        let moisture = FuelMoisture {
            m1h_pct: get("m1h_pct"),
            m10h_pct: get("m10h_pct"),
            m100h_pct: get("m100h_pct"),
            herb_pct: get("mherb_pct"),
            woody_pct: get("mwoody_pct"),
        };
        let stand = Stand {
            canopy_cover_pct: get("canopy_cover_pct"),
            canopy_height_m: units::ft_to_m(get("canopy_height_ft")),
            canopy_base_height_m: units::ft_to_m(get("canopy_base_height_ft")),
            canopy_bulk_density_kg_per_m3: get("canopy_bulk_density_kg_per_m3"),
            foliar_moisture_pct: get("foliar_moisture_pct"),
        };
        let fb =
            FireBehavior::new(&fuel, moisture, Some(stand), CrownMethod::ScottReinhardt, SurfaceOptions::default());
        let wind = Wind::TwentyFoot { speed_m_per_s: units::mi_per_h_to_m_per_s(get("wind_20ft_mph")), waf: fb.waf() };
        let b = fb.evaluate(wind, 180.0, get("slope_pct"), 180.0);
        let c = b.crown.unwrap();
        let want_type = match *f.last().unwrap() {
            "surface" => FireType::Surface,
            "torching" => FireType::Torching,
            "crowning" => FireType::Crowning,
            "conditional_crown_fire" => FireType::Conditional,
            t => panic!("fire type {t}"),
        };
        *types.entry(format!("{want_type:?}")).or_insert(0) += 1;
        let errs = [
            rel(units::m_per_min_to_ft_per_min(b.surface.ros_head_m_per_min), get("surface_ros_ft_per_min")),
            rel(b.surface.fireline_intensity_kw_per_m / c.critical_intensity_kw_per_m, get("transition_ratio")),
            rel(c.crown_ros_m_per_min / c.critical_active_ros_m_per_min, get("active_ratio")),
            rel(units::m_per_min_to_ft_per_min(c.final_ros_m_per_min), get("final_ros_ft_per_min")),
        ];
        for k in 0..4 {
            worst[k] = worst[k].max(errs[k]);
        }
        if c.fire_type != want_type || errs[0] > 0.01 || errs[1] > 0.02 || errs[2] > 0.01 || errs[3] > 0.02 {
            failures.push(format!(
                "{l}\n   got {:?} final {:.4} ft/min, errs {errs:.4?}",
                c.fire_type,
                units::m_per_min_to_ft_per_min(c.final_ros_m_per_min)
            ));
        }
        n += 1;
    }
    println!(
        "{n} crown rows {types:?}; worst: surface ROS {:.4} %, transition ratio {:.4} %, active ratio {:.4} %, final ROS {:.4} %",
        worst[0] * 100.0,
        worst[1] * 100.0,
        worst[2] * 100.0,
        worst[3] * 100.0
    );
    assert!(n > 200 && types.len() == 4, "{n} rows, types {types:?}");
    assert!(
        failures.is_empty(),
        "{} of {n} rows off:\n{}",
        failures.len(),
        failures[..failures.len().min(20)].join("\n")
    );
}
