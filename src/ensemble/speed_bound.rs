//! The fastest a member's head fire can travel on a landscape, m/min: what sizes the time step
//! of a forecast on it (the kernel moves every vertex of every member by one Δt, so Δt is set
//! where the fastest head crosses a third of a cell) and the loop's reach.
//!
//! The bound is taken cell by cell, as the kernel evaluates a vertex: the cell's own fuel, its
//! wind adjustment factor and its slope, with the members' driest moistures (3 σ) and strongest
//! wind (3 σ above the given speed). On a cell the head rate R₀ (1 + |φ_w ŵ + φ_s ŝ|), capped or
//! not by the wind limit, is at most R₀ (1 + φ_w + φ_s), whatever the wind's direction. Where a
//! cell's stand can carry a crown fire, Rothermel's (1991) crown rate 3.34 R₁₀ at 0.4 × the
//! 20-ft wind bounds it the same way (with fuel model 10's slope factor, as FARSITE's crown rate
//! on a slope has it); Cruz et al.'s (2005) rate is taken at the densest stand.
//!
//! A bound from the fuels alone (every model at the steepest slope, the 20-ft wind at midflame)
//! held the demo's forecast to 5.9-s steps where its fastest cell can do 4 times less.

use crate::behave::crown::{cruz_active_ros_m_per_min, fm10_fuelbed, CrownMethod};
use crate::behave::fuel_models::{lookup, Fuel};
use crate::behave::surface::{FuelMoisture, SurfaceFuelbed};
use crate::behave::units::{ft_per_min_to_m_per_min, m_per_s_to_ft_per_min, m_per_s_to_km_per_h};
use crate::ensemble::fuel_swap;
use crate::ensemble::kernel::land::LandscapeLayers;
use crate::ensemble::landscape_forecast::{scaled_moisture, LandscapeForecast};
use crate::ensemble::perturb::{draw_member, draw_noise, PerturbationSpec};
use crate::landscape::Landscape;
use crate::math::pt;
use crate::weather::MoistureTable;

/// The fastest head any member can have anywhere on `land`, m/min: members whose 20-ft wind
/// (midflame when the options say so) is at most `wind_m_s` + 3 `wind_std` m/s and whose
/// moistures are at least the base ones × exp(−3 σ) of `lf`.
pub fn fastest_head_m_per_min(land: &Landscape, lf: &LandscapeForecast, wind_m_s: f64, wind_std: f64) -> f64 {
    let dry = (-3.0 * lf.moisture_log_std).exp();
    let wind = (wind_m_s + 3.0 * wind_std).max(0.0);
    let layers = LandscapeLayers::from_landscape_with_custom(land, pt(0.0, 0.0), &lf.options, &lf.custom_fuels);
    // (over a weather stream's periods, the driest moistures of any)
    let table = driest_over_periods(lf);
    // each table row's beds at its driest moistures: its model's, and with fuel swaps the
    // neighbours' a member may burn its cells as (at the row's moistures, as the kernel does),
    // each with its unsheltered WAF (an open cell's for a member that burns it so)
    let custom_codes: Vec<u16> = lf.custom_fuels.iter().map(|m| m.number).collect();
    let open_waf =
        |fm: &crate::behave::fuel_models::FuelModel| crate::ensemble::kernel::land::open_waf(fm.depth_ft) as f64;
    let beds: Vec<Vec<(SurfaceFuelbed, f64)>> = layers
        .fuel_codes
        .iter()
        .map(|&code| {
            let custom = lf.custom_fuels.iter().find(|m| m.number == code).cloned();
            let moisture = scaled_moisture(&table.for_model(code), dry, dry);
            let mut beds = Vec::new();
            if let Some(Fuel::Burnable(fm)) = custom.map(Fuel::Burnable).or_else(|| lookup(&code.to_string())) {
                if code != 0 {
                    beds.push((SurfaceFuelbed::new(&fm, &moisture), open_waf(&fm)));
                }
            }
            if lf.fuel_swap_probability > 0.0 && !beds.is_empty() && !custom_codes.contains(&code) {
                for alt in fuel_swap::neighbours(code).into_iter().filter(|c| !custom_codes.contains(c)) {
                    if let Some(Fuel::Burnable(fm)) = lookup(&alt.to_string()) {
                        beds.push((SurfaceFuelbed::new(&fm, &moisture), open_waf(&fm)));
                    }
                }
            }
            beds
        })
        .collect();
    let head_ft = |bed: &SurfaceFuelbed, mid_m_s: f64, slope_tan: f64| {
        bed.ros0_ft_per_min * (1.0 + bed.wind_factor(m_per_s_to_ft_per_min(mid_m_s)) + bed.slope_factor(slope_tan))
    };
    // the crown rate's fuel model 10 at the driest moistures of any model (each class on its own)
    let crown_bed = fm10_fuelbed(&driest(&table, dry));
    let rothermel_crown = matches!(lf.options.crown_method, CrownMethod::ScottReinhardt | CrownMethod::Finney);
    let mut fastest_ft = 0.0f64;
    let mut cbd_max = 0.0f64;
    let mut stand_wind_20ft = 0.0f64;
    for (c, &from_depth) in layers.cells.iter().zip(&layers.waf_from_depth) {
        // (a cell without fuel has the row `NO_FUEL`, past the table)
        let Some(cell_beds) = beds.get(c.fuel_row as usize).filter(|b| !b.is_empty()) else {
            continue;
        };
        let slope_tan = c.slope_tan.max(0.0) as f64;
        for (bed, open_waf) in cell_beds {
            let waf = if from_depth { *open_waf } else { c.waf as f64 };
            fastest_ft = fastest_ft.max(head_ft(bed, wind * waf, slope_tan));
        }
        if c.cbd_kg_per_m3 > 0.0 {
            // the 20-ft wind over the stand: with a midflame wind, back through its WAF
            let wind_20ft = if lf.options.wind_is_midflame { wind / (c.crown_waf as f64).max(1e-3) } else { wind };
            stand_wind_20ft = stand_wind_20ft.max(wind_20ft);
            cbd_max = cbd_max.max(c.cbd_kg_per_m3 as f64);
            if rothermel_crown {
                fastest_ft = fastest_ft.max(3.34 * head_ft(&crown_bed, 0.4 * wind_20ft, slope_tan));
            }
        }
    }
    let mut fastest = ft_per_min_to_m_per_min(fastest_ft);
    if lf.options.crown_method == CrownMethod::Cruz && cbd_max > 0.0 {
        let m1h = driest(&table, dry).m1h_pct;
        fastest = fastest.max(cruz_active_ros_m_per_min(m_per_s_to_km_per_h(1.15 * stand_wind_20ft), cbd_max, m1h));
    }
    fastest
}

/// The largest factor on the head rate that a member of a fresh forecast draws (its R factor
/// times the largest node of its correlated-noise lattice; the kernel interpolates between the
/// nodes), drawn as [`crate::ensemble::forecast::build_ensemble`] draws them over a domain of
/// `domain_m` a side. The landscape kernel scales its Rothermel rate by it, so the time step's
/// bound must too: at the default σ (0.2 and 0.1) the fastest of 256 members on the demo (seed
/// 1) is about twice the unperturbed rate (1.95–1.97, from the two time steps it gives).
pub fn largest_member_factor(spec: &PerturbationSpec, seed: u64, members: usize, domain_m: f64) -> f64 {
    let noise = draw_noise(spec, seed, members, 0.0, 0.0, domain_m, domain_m);
    let nodes = noise.as_ref().map_or(0, |n| (n.nx * n.ny * n.channels) as usize);
    (0..members)
        .map(|m| {
            let ros = draw_member(spec, seed, m as u64).ros_factor;
            let local = noise.as_ref().map_or(1.0, |n| {
                n.factors[m * nodes..(m + 1) * nodes].iter().step_by(n.channels as usize).fold(0.0f32, |a, &f| a.max(f))
                    as f64
            });
            ros * local
        })
        .fold(0.0, f64::max)
}

/// The driest of the base moistures of every model × `dry`, class by class.
fn driest(table: &MoistureTable, dry: f64) -> FuelMoisture {
    table
        .by_model
        .values()
        .fold(scaled_moisture(&table.default, dry, dry), |a, b| drier_of(&a, &scaled_moisture(b, dry, dry)))
}

/// Class by class, the drier of two sets.
fn drier_of(a: &FuelMoisture, b: &FuelMoisture) -> FuelMoisture {
    FuelMoisture {
        m1h_pct: a.m1h_pct.min(b.m1h_pct),
        m10h_pct: a.m10h_pct.min(b.m10h_pct),
        m100h_pct: a.m100h_pct.min(b.m100h_pct),
        herb_pct: a.herb_pct.min(b.herb_pct),
        woody_pct: a.woody_pct.min(b.woody_pct),
    }
}

/// The forecast's moistures, each model's (and the default) the driest it has in any period
/// of a weather stream (a period's own moistures hold for every model).
fn driest_over_periods(lf: &LandscapeForecast) -> MoistureTable {
    let mut t = lf.moisture.clone();
    for m in lf.moisture_periods.iter().filter_map(|p| p.1) {
        t.default = drier_of(&t.default, &m);
        t.by_model.values_mut().for_each(|b| *b = drier_of(b, &m));
    }
    // conditioned per site class: the driest dead moistures of any class and slot
    if let Some(s) = &lf.sites {
        let d = s.driest();
        let dead = |m: &FuelMoisture| FuelMoisture {
            m1h_pct: m.m1h_pct.min(d.m1h_pct),
            m10h_pct: m.m10h_pct.min(d.m10h_pct),
            m100h_pct: m.m100h_pct.min(d.m100h_pct),
            ..*m
        };
        t.default = dead(&t.default);
        t.by_model.values_mut().for_each(|b| *b = dead(b));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fire::landscape_model::tests::moisture;
    use crate::fire::landscape_model::LandscapeFire;
    use crate::landscape::LandscapeGrid;
    use crate::weather::Weather;

    fn forecast(land: &Landscape, crown_method: CrownMethod, log_std: f64) -> LandscapeForecast<'_> {
        let options = crate::fire::landscape_model::LandscapeOptions { crown_method, ..Default::default() };
        LandscapeForecast::new(land, options, moisture(), log_std)
    }

    /// The fastest head of any cell, by the CPU landscape engine (its ground ellipses, crown
    /// fire included), m/min.
    fn fastest_cell(land: &Landscape, lf: &LandscapeForecast, wind_m_s: f64, from_deg: f64) -> f64 {
        let weather = Weather::constant(wind_m_s, from_deg);
        let mut f = LandscapeFire::new(land, &weather, &lf.moisture, lf.options);
        (0..land.grid.len())
            .filter_map(|i| {
                let b = f.cell_behavior(i, 0.0)?;
                let g = f.ground_ellipse(&b, &land.cell(i));
                let head = |e: &crate::fire::ellipse::EllipseParams| e.b + e.c;
                Some(head(&g.ellipse).max(g.crown.map_or(0.0, |c| head(&c.ellipse))))
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_bound_holds_on_every_cell_of_the_demo_for_every_wind_and_crown_method() {
        let land = Landscape::demo();
        for method in [CrownMethod::ScottReinhardt, CrownMethod::Finney, CrownMethod::Cruz] {
            let lf = forecast(&land, method, 0.0);
            for (speed, from) in [(2.0, 270.0), (4.5, 225.0), (9.0, 45.0), (13.0, 135.0)] {
                let bound = fastest_head_m_per_min(&land, &lf, speed, 0.0);
                let actual = fastest_cell(&land, &lf, speed, from);
                assert!(actual > 0.0);
                assert!(bound >= actual * (1.0 - 1e-9), "{method:?} {speed} m/s from {from}: {bound} < {actual}");
                // and not loose: within 2.5 × the fastest cell (the wind's direction and the
                // slope's are apart on most cells; crowning stands are where the bound is)
                assert!(bound < 2.5 * actual, "{method:?} {speed} m/s from {from}: {bound} vs {actual}");
            }
            // the members' spread widens it
            let wide = forecast(&land, method, 0.3);
            assert!(fastest_head_m_per_min(&land, &wide, 4.5, 1.0) > fastest_head_m_per_min(&land, &lf, 4.5, 0.0));
        }
    }

    #[test]
    fn the_members_largest_factor_is_the_ensembles() {
        use crate::ensemble::forecast::{build_ensemble, ForecastConfig};
        let spec = PerturbationSpec::default();
        let domain_m = 6000.0;
        let want = largest_member_factor(&spec, 7, 64, domain_m);
        assert!(want > 1.5 && want < 4.0, "{want}");
        // the ensemble a forecast builds from the same spec and seed
        let start = crate::geometry::ring::regular_polygon(pt(3000.0, 3000.0), 10.0, 16);
        let cfg = ForecastConfig {
            more_fires: Vec::new(),
            assimilated: None,
            memory: Default::default(),
            turns: Default::default(),
            start_ring: start,
            start_t_min: 0.0,
            horizon_min: 60.0,
            members: 64,
            seed: 7,
            perturb: spec,
            inputs: crate::field::FireInputs::uniform(10.0, 4.0, 1.0),
            truth: None,
            step: crate::fire::StepParams { domain_m, ..Default::default() },
            field_cell_m: 50.0,
            field_refresh_min: 1.0,
            grid_cell_m: 50.0,
            snapshot_every_min: 1.0,
            assets: Vec::new(),
            observations: Vec::new(),
            observe: Default::default(),
        };
        let ens = build_ensemble(&cfg);
        let n = ens.noise.as_ref().expect("noise on");
        let nodes = (n.nx * n.ny) as usize;
        let got = ens
            .members
            .iter()
            .enumerate()
            .map(|(m, mb)| {
                mb.ros_factor as f64
                    * n.factors[m * nodes..(m + 1) * nodes].iter().fold(0.0f32, |a, &f| a.max(f)) as f64
            })
            .fold(0.0, f64::max);
        assert!((got - want).abs() <= 1e-6 * want, "{got} vs {want}");
        // no spread, no factor
        let none = PerturbationSpec { ros_log_std: 0.0, noise_log_std: 0.0, ..spec };
        assert_eq!(largest_member_factor(&none, 7, 64, domain_m), 1.0);
    }

    #[test]
    fn no_vertex_of_a_demo_forecast_moves_more_than_a_third_of_a_cell_a_step() {
        // as the forecast's members burn the map's fuel models, and with every model swapped
        // for a neighbour (the bound then takes the faster of the model and its neighbours)
        for swap in [0.0, 0.5] {
            farthest_step_within_the_bound(swap);
        }
    }

    fn farthest_step_within_the_bound(fuel_swap_probability: f64) {
        use crate::ensemble::forecast::{build_ensemble, ForecastConfig};
        use crate::ensemble::Backend;
        let land = Landscape::demo();
        let cell = land.grid.cell_m;
        // no moisture or wind-speed spread, so the bound has no 3-σ slack there: the R factors
        // are the members' only speed-up (a bound without them is crossed; tested)
        let mut lf = forecast(&land, CrownMethod::ScottReinhardt, 0.0);
        lf.fuel_swap_probability = fuel_swap_probability;
        let spec = PerturbationSpec { wind_speed_std_m_per_s: 0.0, ..PerturbationSpec::default() };
        let (seed, members, wind) = (3, 48, 9.0);
        let domain_m = lf.domain_m();
        // the time step as `forecast --landscape` sets it
        let fastest = fastest_head_m_per_min(&land, &lf, wind, spec.wind_speed_std_m_per_s);
        let factor = largest_member_factor(&spec, seed, members, domain_m);
        let dt_s = (60.0 * cell / 3.0 / (fastest * factor)).clamp(1.0, 60.0);
        let frame = lf.frame_origin();
        let ignition = pt(-2_097_300.0 - frame.x, 2_041_800.0 - frame.y);
        let cfg = ForecastConfig {
            more_fires: Vec::new(),
            assimilated: None,
            memory: Default::default(),
            turns: Default::default(),
            start_ring: crate::geometry::ring::regular_polygon(ignition, 10.0, 16),
            start_t_min: 0.0,
            horizon_min: 40.0,
            members,
            seed,
            perturb: spec,
            // blowing toward the north-east, across the demo's hills
            inputs: crate::field::FireInputs::uniform(fastest, wind, 45f64.to_radians()),
            truth: None,
            step: crate::fire::StepParams {
                dt_s,
                rediscretise: crate::geometry::RediscretiseParams { omega_m: cell, merge_fraction: 0.1 },
                domain_m,
                ..Default::default()
            },
            field_cell_m: 100.0,
            field_refresh_min: 1.0,
            grid_cell_m: cell,
            snapshot_every_min: 1.0,
            assets: Vec::new(),
            observations: Vec::new(),
            observe: Default::default(),
        };
        let mut ens = build_ensemble(&cfg);
        lf.attach(&mut ens, seed);
        let mut backend = Backend::Cpu;
        let mut farthest = 0.0f64;
        for _ in 0..(40.0 * 60.0 / dt_s) as usize {
            ens.pack();
            ens.run_kernel(&mut backend, 1).unwrap();
            let (from, to) = (&ens.batch().unwrap().pos, ens.moved().unwrap());
            assert_eq!(from.len(), to.len());
            for (a, b) in from.iter().zip(to) {
                farthest = farthest.max(((b[0] - a[0]) as f64).hypot((b[1] - a[1]) as f64));
            }
            ens.step(&mut backend).unwrap();
        }
        // (f32 positions: a few mm of rounding on a kilometre-wide frame)
        assert!(
            farthest <= cell / 3.0 + 1e-2,
            "swap {fuel_swap_probability}: a vertex moved {farthest} m in one step of {dt_s} s"
        );
        // and the bound is not idle: the fastest vertex gets a fair part of the way
        assert!(farthest > 0.5 * cell / 3.0, "swap {fuel_swap_probability}: {farthest} m in a step of {dt_s} s");
    }

    #[test]
    fn with_fuel_swaps_the_bound_is_the_fastest_neighbours() {
        let grid = LandscapeGrid { ncols: 20, nrows: 20, cell_m: 30.0, x_min_m: 0.0, y_min_m: 0.0 };
        // GR2's neighbours GR1 and GR3; SH5's SH4 and SH6
        for (code, alts) in [(102u16, [101u16, 103]), (145, [144, 146])] {
            let rate = |c: u16, swap: f64| {
                let land = Landscape::uniform(grid, c, 0.0, 0.0);
                let mut lf = forecast(&land, CrownMethod::ScottReinhardt, 0.0);
                lf.fuel_swap_probability = swap;
                fastest_head_m_per_min(&land, &lf, 3.0, 0.0)
            };
            let want = rate(code, 0.0).max(rate(alts[0], 0.0)).max(rate(alts[1], 0.0));
            let got = rate(code, 0.5);
            assert!((got - want).abs() <= 1e-9 * want, "{code}: {got} against {want}");
            // (GR3 outruns GR2; SH5 outruns both its neighbours, so its bound stays its own)
            assert_eq!(got > rate(code, 0.0), code == 102, "{code}");
        }
    }

    #[test]
    fn on_flat_uniform_ground_the_bound_is_the_head_rate() {
        let grid = LandscapeGrid { ncols: 20, nrows: 20, cell_m: 30.0, x_min_m: 0.0, y_min_m: 0.0 };
        for code in [1u16, 102, 145, 165] {
            let land = Landscape::uniform(grid, code, 0.0, 0.0);
            let lf = forecast(&land, CrownMethod::ScottReinhardt, 0.0);
            // below every model's wind limit
            let bound = fastest_head_m_per_min(&land, &lf, 3.0, 0.0);
            let actual = fastest_cell(&land, &lf, 3.0, 200.0);
            // (the kernel's layers keep the WAF in f32: 1e-8 apart)
            assert!(bound >= actual && bound - actual <= 1e-6 * actual, "fuel {code}: {bound} vs {actual}");
        }
    }
}
