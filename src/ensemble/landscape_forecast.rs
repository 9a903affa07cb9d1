//! A forecast on a landscape: the ensemble's kernel in its landscape mode (Rothermel surface
//! fire per vertex from the landscape's fuels and terrain, [`crate::ensemble::kernel::land`]),
//! each member with its own fuel moistures (the base moistures times a dead and a live factor,
//! log-normal with mean 1) and its own wind speed and direction offsets (the forecast's
//! existing perturbations).
//!
//! The forecast's frame: metres east and north of the landscape's south-west corner (the
//! ensemble's domain [0, G]², G the longer side), so outputs shift by that corner to the
//! landscape's CRS. Output cells that cannot burn (their centre on a non-burnable landscape cell
//! or off the landscape) are masked: burn probability 0, no arrival time. Crown fire as the
//! landscape engine has it, where the landscape has a canopy (unless the options turn it off);
//! one set of moistures for every fuel model.

use crate::behave::fuel_models::FuelModel;
use crate::behave::surface::FuelMoisture;
use crate::ensemble::engine::{Ensemble, EnsembleLand};
use crate::ensemble::fuel_swap;
use crate::ensemble::kernel::land::{LandscapeLayers, MemberMoisture32, NO_FUEL};
use crate::ensemble::rng::{streams, CounterRng};
use crate::fire::burn_periods::BurnPeriods;
use crate::fire::landscape_model::LandscapeOptions;
use crate::geometry::grid::GridSpec;
use crate::landscape::Landscape;
use crate::math::{pt, Point};
use crate::weather::MoistureTable;

/// The base moistures with the dead classes × `dead` and the live ones × `live`, %.
pub fn scaled_moisture(base: &FuelMoisture, dead: f64, live: f64) -> FuelMoisture {
    FuelMoisture {
        m1h_pct: base.m1h_pct * dead,
        m10h_pct: base.m10h_pct * dead,
        m100h_pct: base.m100h_pct * dead,
        herb_pct: base.herb_pct * live,
        woody_pct: base.woody_pct * live,
    }
}

/// [`scaled_moisture`] of every fuel model of a table.
pub fn scaled_table(table: &MoistureTable, dead: f64, live: f64) -> MoistureTable {
    MoistureTable {
        default: scaled_moisture(&table.default, dead, live),
        by_model: table.by_model.iter().map(|(&k, m)| (k, scaled_moisture(m, dead, live))).collect(),
    }
}

/// The fuel models each member has a moisture factor pair of its own for where moistures are
/// learned per fuel model: every burnable code of `land` (built-in, or one of `custom`),
/// ascending, when it has two or more; empty otherwise (one pair for all).
pub fn moisture_group_codes_of(land: &Landscape, custom: &[FuelModel]) -> Vec<u16> {
    let custom: Vec<u16> = custom.iter().map(|m| m.number).collect();
    let codes: std::collections::BTreeSet<u16> =
        land.fuel_model.iter().copied().filter(|&c| crate::behave::fuel_models::burnable_code(c, &custom)).collect();
    match codes.len() {
        0 | 1 => Vec::new(),
        _ => codes.into_iter().collect(),
    }
}

/// Member `m`'s two standard normals (dead, live) behind its moisture factors.
fn moisture_normals(seed: u64, m: u64) -> [f64; 2] {
    let mut r = CounterRng::new(seed, m, streams::MOISTURE);
    [r.normal(), r.normal()]
}

/// [`scaled_moisture`] as the kernel takes a member's moistures.
pub fn moisture_with_factors(base: &FuelMoisture, dead: f64, live: f64) -> MemberMoisture32 {
    MemberMoisture32::from_pct(&scaled_moisture(base, dead, live))
}

/// What a forecast on a landscape adds to a [`crate::ensemble::forecast::ForecastConfig`] (whose
/// rings, domain and wind fields are then in this forecast's frame).
#[derive(Debug, Clone)]
pub struct LandscapeForecast<'a> {
    pub land: &'a Landscape,
    pub options: LandscapeOptions,
    /// The base moistures, %: `default` the set the members' factors scale, `by_model` the
    /// models with their own (`.fms`), scaled by the same factors.
    pub moisture: MoistureTable,
    /// σ of ln(moisture factor) per member, for the dead and the live classes (drawn apart).
    pub moisture_log_std: f64,
    /// Moistures per fuel model: each member has a (dead, live) factor pair for each of these
    /// fuel codes (cells of any other code take the first's), so a filter can learn them apart.
    /// Empty: one pair per member for every model.
    pub moisture_group_codes: Vec<u16>,
    /// With `moisture_group_codes`: the correlation of a member's ln factors between two fuel
    /// models (1: the same draw for all; each is still N(−σ²/2, σ²)).
    pub moisture_model_correlation: f64,
    /// Custom fuel models (a scenario's or a FARSITE inputs file's), in place of a built-in
    /// model of the same number.
    pub custom_fuels: Vec<FuelModel>,
    /// The moistures of a weather stream's periods: (start, min since ignition; the period's
    /// moistures for every fuel model, or `None`: `moisture`). Sorted by start; empty: `moisture`
    /// throughout.
    pub moisture_periods: Vec<(f64, Option<FuelMoisture>)>,
    /// When the weather changes (a stream's period starts, the wind grids'), min since ignition,
    /// sorted: the kernel's wind is sampled again at the first step after each.
    pub weather_changes_min: Vec<f64>,
    /// FARSITE's burn periods: outside them the fronts hold (`None`: the fire always spreads).
    pub burn_periods: Option<BurnPeriods>,
    /// Dead moistures conditioned per site class: the members' moistures (`moisture_periods`,
    /// one class's) reach every class through the kernel's site rows. None: one set for all.
    pub sites: Option<SiteConditioning>,
    /// The members' local factors (the noise lattice's first channel) scale the fuel moistures
    /// at each vertex, not the rate: one factor by place then changes each fuel model's rate as
    /// Rothermel says (grass more than timber), as a moisture error by place does
    /// (`LandParams32::local_moisture`). False: they scale the rate.
    pub local_factor_on_moisture: bool,
    /// Fuel-map error: the probability that a member burns a standard fuel model of the
    /// landscape as one of its neighbours in its type (`ensemble::fuel_swap`; 0: never).
    pub fuel_swap_probability: f64,
    /// With fuel swaps and observations: each member keeps its fuel choices instead of learning
    /// them (`forecast --keep-fuel-choices`).
    pub fuel_choices_kept: bool,
}

/// Conditioned dead moistures for the kernel: every (fuel model, site class) of the landscape
/// takes its own, as a multiple of the members' set (one class's and one model's, what
/// `moisture_periods` hold), anew every slot.
#[derive(Debug, Clone)]
pub struct SiteConditioning {
    pub moisture: std::sync::Arc<crate::conditioning::ConditionedMoisture>,
    /// The initial moistures conditioning started from, per fuel model (their live ones hold).
    pub table: MoistureTable,
    /// The members' set is this fuel model's at this site class.
    pub members_code: u16,
    pub members_site: u32,
    /// Slot length, min (each slot takes its middle's moistures).
    pub every_min: f64,
}

impl SiteConditioning {
    /// The members' moistures slot by slot from 0 to `end_min` (each slot's start, min; `base`,
    /// the members' model's moistures, with the dead ones conditioned at the slot's middle and
    /// × `dead_factor`), as [`LandscapeForecast::moisture_periods`] takes them.
    pub fn member_periods(
        &self,
        base: &FuelMoisture,
        dead_factor: f64,
        end_min: f64,
    ) -> Vec<(f64, Option<FuelMoisture>)> {
        let every = self.every_min;
        let slots = (end_min.max(every) / every).ceil() as usize;
        (0..slots)
            .map(|k| {
                let t = k as f64 * every;
                let m = self.moisture.moisture(*base, self.members_code, self.members_site, t + 0.5 * every);
                (t, Some(scaled_moisture(&m, dead_factor, 1.0)))
            })
            .collect()
    }

    /// The middle of the slot that holds `t_min`.
    pub fn slot_middle(&self, t_min: f64) -> f64 {
        ((t_min.max(0.0) / self.every_min).floor() + 0.5) * self.every_min
    }

    /// Fuel `code` at site class `site` as multiples of the members' set, at `t_min`.
    pub fn ratios(&self, code: u16, site: u32, t_min: f64) -> [f64; 5] {
        let c = &self.moisture;
        let m = c.moisture(self.table.for_model(code), code, site, t_min);
        let b = c.moisture(self.table.for_model(self.members_code), self.members_code, self.members_site, t_min);
        let r = |x: f64, base: f64| if base > 0.0 { x / base } else { 1.0 };
        [
            r(m.m1h_pct, b.m1h_pct),
            r(m.m10h_pct, b.m10h_pct),
            r(m.m100h_pct, b.m100h_pct),
            r(m.herb_pct, b.herb_pct),
            r(m.woody_pct, b.woody_pct),
        ]
    }

    /// Give `layers` (with site rows) the ratios of the slot that holds `t_min`; true when
    /// they changed (a GPU then uploads the table again).
    pub fn apply(&self, layers: &mut LandscapeLayers, t_min: f64) -> bool {
        let before: Vec<[f32; 5]> = layers.fuel_table.iter().map(|r| r.ratios()).collect();
        let t = self.slot_middle(t_min);
        layers.set_site_ratios(|code, site| self.ratios(code, site, t));
        layers.fuel_table.iter().zip(&before).any(|(r, b)| r.ratios() != *b)
    }

    /// The driest each class gets at any site class and slot up to the end of conditioning
    /// (a bound on the members' fastest spread).
    pub fn driest(&self) -> FuelMoisture {
        let c = &self.moisture;
        let slots = (c.end_min().max(self.every_min) / self.every_min).ceil() as usize;
        let mut d = FuelMoisture { m1h_pct: f64::MAX, m10h_pct: f64::MAX, m100h_pct: f64::MAX, ..self.table.default };
        for k in 0..slots {
            let t = (k as f64 + 0.5) * self.every_min;
            for site in 0..c.sites.len() as u32 {
                for set in 0..c.sets() {
                    let [m1, m10, m100] = c.dead_pct_of_set(set, site, t);
                    d.m1h_pct = d.m1h_pct.min(m1);
                    d.m10h_pct = d.m10h_pct.min(m10);
                    d.m100h_pct = d.m100h_pct.min(m100);
                }
            }
        }
        d
    }
}

impl<'a> LandscapeForecast<'a> {
    /// A forecast at one set of moistures (per fuel model as `moisture` gives them), the
    /// built-in fuel models, a fire that always spreads.
    pub fn new(land: &'a Landscape, options: LandscapeOptions, moisture: MoistureTable, moisture_log_std: f64) -> Self {
        Self {
            land,
            options,
            moisture,
            moisture_log_std,
            moisture_group_codes: Vec::new(),
            moisture_model_correlation: 1.0,
            custom_fuels: Vec::new(),
            moisture_periods: Vec::new(),
            weather_changes_min: Vec::new(),
            burn_periods: None,
            sites: None,
            local_factor_on_moisture: false,
            fuel_swap_probability: 0.0,
            fuel_choices_kept: false,
        }
    }

    /// The moistures in force at `t_min`: the stream period's for every model where it has
    /// its own, else `moisture`.
    pub fn moisture_at(&self, t_min: f64) -> MoistureTable {
        match self.moisture_periods.get(self.moisture_period(t_min)).and_then(|p| p.1) {
            Some(m) => MoistureTable::uniform(m),
            None => self.moisture.clone(),
        }
    }

    /// Index of the moisture period in force at `t_min` (0 before the first starts).
    pub fn moisture_period(&self, t_min: f64) -> usize {
        self.moisture_periods.partition_point(|p| p.0 <= t_min).saturating_sub(1)
    }

    /// Whether the weather changes in (`from_min`, `to_min`].
    pub fn weather_changes_in(&self, from_min: f64, to_min: f64) -> bool {
        let k = self.weather_changes_min.partition_point(|&t| t <= from_min);
        self.weather_changes_min.get(k).is_some_and(|&t| t <= to_min)
    }

    /// Whether the fire spreads at `t_min` (within a burn period, or always without them).
    pub fn burning(&self, t_min: f64) -> bool {
        self.burn_periods.as_ref().is_none_or(|b| b.burning(t_min))
    }

    /// The kernel's layers at `table`'s moistures, relative to `origin_crs` (the landscape's CRS).
    pub fn layers(&self, origin_crs: Point, table: &MoistureTable) -> LandscapeLayers {
        let mut layers =
            LandscapeLayers::from_landscape_with_custom(self.land, origin_crs, &self.options, &self.custom_fuels);
        if self.fuel_swap_probability > 0.0 {
            // rows for the models a member may burn instead (before the site rows)
            let missing = fuel_swap::missing_codes(&layers.fuel_codes, &self.custom_codes());
            layers = layers.with_fuel_swaps(&missing);
        }
        let mut layers = layers.with_moisture_table(table).with_moisture_groups(&self.moisture_group_codes);
        layers.params.local_moisture = self.local_factor_on_moisture as u32;
        layers
    }

    /// The numbers of the custom fuel models.
    fn custom_codes(&self) -> Vec<u16> {
        self.custom_fuels.iter().map(|m| m.number).collect()
    }

    /// Every member's bed row for each row of `layers` (`ensemble::fuel_swap::bed_rows`), or
    /// none without fuel swaps.
    pub fn bed_rows(&self, layers: &LandscapeLayers, seed: u64, members: usize) -> Vec<u32> {
        match layers.params.fuel_swaps != 0 {
            true => fuel_swap::bed_rows(layers, seed, members, self.fuel_swap_probability, &self.custom_codes()),
            false => Vec::new(),
        }
    }

    /// The frame's origin in the landscape's CRS: its south-west corner.
    pub fn frame_origin(&self) -> Point {
        pt(self.land.grid.x_min_m, self.land.grid.y_min_m)
    }

    /// Side of the square domain that holds the landscape, m.
    pub fn domain_m(&self) -> f64 {
        let g = &self.land.grid;
        (g.ncols as f64 * g.cell_m).max(g.nrows as f64 * g.cell_m)
    }

    /// Member `m`'s (dead, live) moisture factors: log-normal, mean 1.
    pub fn moisture_factors(&self, seed: u64, m: u64) -> (f64, f64) {
        let s = self.moisture_log_std;
        if s <= 0.0 {
            return (1.0, 1.0);
        }
        let [z1, z2] = moisture_normals(seed, m);
        ((s * z1 - 0.5 * s * s).exp(), (s * z2 - 0.5 * s * s).exp())
    }

    /// How many (dead, live) factor pairs each member has: one per fuel model of
    /// `moisture_group_codes`, or one.
    pub fn moisture_groups(&self) -> usize {
        self.moisture_group_codes.len().max(1)
    }

    /// Member `m`'s (dead, live) factors, one pair per moisture group: the pair of
    /// [`LandscapeForecast::moisture_factors`] (the member's common part, z) mixed with a draw of
    /// each model's own (y) as ln f = σ(√ρ z + √(1−ρ) y) − σ²/2, so every pair keeps the prior's
    /// distribution and two models' pairs correlate by ρ. With one group or ρ = 1 every pair
    /// is the common one, to the bit.
    pub fn member_factors(&self, seed: u64, m: u64) -> Vec<(f64, f64)> {
        let groups = self.moisture_groups();
        let common = self.moisture_factors(seed, m);
        let (s, rho) = (self.moisture_log_std, self.moisture_model_correlation.clamp(0.0, 1.0));
        if groups == 1 || rho >= 1.0 || s <= 0.0 {
            return vec![common; groups];
        }
        let z = moisture_normals(seed, m);
        let mut yr = CounterRng::new(seed, m, streams::MOISTURE_BY_MODEL);
        let (a, b) = (rho.sqrt(), (1.0 - rho).sqrt());
        (0..groups)
            .map(|_| {
                let y = [yr.normal(), yr.normal()];
                let f = |k: usize| (s * (a * z[k] + b * y[k]) - 0.5 * s * s).exp();
                (f(0), f(1))
            })
            .collect()
    }

    /// Every member's moistures at `t_min`: [`LandscapeForecast::moisture_groups`] sets per
    /// member, member-major, as the kernel reads them.
    pub fn member_moistures(&self, seed: u64, members: usize, t_min: f64) -> Vec<MemberMoisture32> {
        let base = self.moisture_at(t_min).default;
        (0..members as u64)
            .flat_map(|m| self.member_factors(seed, m))
            .map(|(d, l)| moisture_with_factors(&base, d, l))
            .collect()
    }

    /// Put the ensemble's kernel in landscape mode (its origin is in the forecast's frame), at
    /// the moistures of the ensemble's time.
    pub fn attach(&self, ens: &mut Ensemble, seed: u64) {
        let origin_crs = self.origin_crs(ens);
        let mut layers = self.layers(origin_crs, &self.moisture_at(ens.t_min));
        if let Some(s) = &self.sites {
            layers = layers.with_site_rows(|i| s.moisture.site_of(i));
            s.apply(&mut layers, ens.t_min);
        }
        let moisture = self.member_moistures(seed, ens.members.len(), ens.t_min);
        let bed_rows = self.bed_rows(&layers, seed, ens.members.len());
        ens.land = Some(EnsembleLand { layers, version: 1, moisture, bed_rows });
    }

    /// The ensemble's local origin in the landscape's CRS.
    fn origin_crs(&self, ens: &Ensemble) -> Point {
        let f = self.frame_origin();
        pt(f.x + ens.origin.x, f.y + ens.origin.y)
    }

    /// Set the kernel's moistures to `table` (from `previous`) with each member's (dead, live)
    /// `factors` ([`LandscapeForecast::moisture_groups`] pairs per member, member-major): the
    /// members' moistures, and the layers' per-model ratios (re-uploaded) where
    /// a model has its own in either table (one set for all has every ratio 1: a stream's
    /// periods then cost no pass over the landscape).
    pub fn set_moistures(
        &self,
        ens: &mut Ensemble,
        previous: &MoistureTable,
        table: &MoistureTable,
        factors: &[(f64, f64)],
    ) {
        let ratios_may_change = previous != table && !(previous.by_model.is_empty() && table.by_model.is_empty());
        let layers = ratios_may_change.then(|| {
            let l = self.layers(self.origin_crs(ens), table);
            match &self.sites {
                Some(s) => {
                    let mut l = l.with_site_rows(|i| s.moisture.site_of(i));
                    s.apply(&mut l, ens.t_min);
                    l
                }
                None => l,
            }
        });
        if let Some(el) = ens.land.as_mut() {
            if let Some(layers) = layers.filter(|l| *l != el.layers) {
                el.layers = layers;
                el.version += 1;
            }
            el.moisture = factors.iter().map(|&(d, l)| moisture_with_factors(&table.default, d, l)).collect();
        }
    }

    /// Where moistures are conditioned per site class: the kernel's site rows take the ratios
    /// of the slot that holds `t_min` (a new version when they changed).
    pub fn set_site_ratios(&self, ens: &mut Ensemble, t_min: f64) {
        if let (Some(s), Some(el)) = (&self.sites, ens.land.as_mut()) {
            if s.apply(&mut el.layers, t_min) {
                el.version += 1;
            }
        }
    }

    /// For each cell of an output grid in the forecast's frame: whether its centre can burn.
    pub fn burnable_mask(&self, grid: &GridSpec) -> Vec<bool> {
        let f = self.frame_origin();
        let layers = LandscapeLayers::from_landscape_with_custom(self.land, f, &self.options, &self.custom_fuels);
        let g = &self.land.grid;
        let mut mask = Vec::with_capacity(grid.len());
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let (x, y) = (grid.x0_m + (i as f64 + 0.5) * grid.cell_m, grid.y0_m + (j as f64 + 0.5) * grid.cell_m);
                let burnable = match g.index(f.x + x, f.y + y) {
                    // layers rows run from the south; landscape rows from the north
                    Some(k) => {
                        let (col, row) = g.col_row(k);
                        layers.cells[(g.nrows - 1 - row) * g.ncols + col].fuel_row != NO_FUEL
                    }
                    None => false,
                };
                mask.push(burnable);
            }
        }
        mask
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::behave::fuel_models::{lookup, Fuel};
    use crate::behave::surface::{SiteInputs, SurfaceFuelbed, SurfaceOptions};
    use crate::ensemble::kernel::land::FuelRow32;
    use crate::ensemble::kernel::layout::{FieldGrid, Member32};
    use crate::ensemble::Backend;
    use crate::fire::ellipse::EllipseParams;
    use crate::fire::StepParams;
    use crate::geometry::ring::{area, regular_polygon};
    use crate::geometry::RediscretiseParams;
    use crate::landscape::LandscapeGrid;

    /// `members` unperturbed members from a circle of `r0` m at `centre` (the frame's metres),
    /// grown for `t_min` in steps of `dt_s` on the CPU under a uniform 20-ft wind (m/s, FROM
    /// degrees).
    fn grow_unperturbed(
        lf: &LandscapeForecast,
        centre: Point,
        r0: f64,
        t_min: f64,
        dt_s: f64,
        (wind_20ft, from_deg): (f64, f64),
        members: usize,
    ) -> Ensemble {
        let start = regular_polygon(centre, r0, 64);
        let step = StepParams {
            dt_s,
            lb_max: 8.0,
            rediscretise: RediscretiseParams { omega_m: 10.0, merge_fraction: 0.1 },
            domain_m: lf.domain_m(),
        };
        let toward = ((from_deg + 180.0) as f32).to_radians();
        let wind = FieldGrid::uniform(0.0, wind_20ft as f32, toward);
        let mut ens = Ensemble::new(&start, 0.0, centre, vec![Member32::IDENTITY; members], None, wind, step);
        lf.attach(&mut ens, 1);
        let mut backend = Backend::Cpu;
        for _ in 0..(t_min * 60.0 / dt_s) as usize {
            ens.step(&mut backend).expect("step");
        }
        ens
    }

    /// An unperturbed member on a flat, uniform GR2 landscape grows as Rothermel's ellipse does:
    /// the start circle ⊕ the ellipse of the f64 `behave::surface` rates (area and head).
    #[test]
    fn unperturbed_member_grows_the_behave_ellipse() {
        let grid = LandscapeGrid { ncols: 100, nrows: 100, x_min_m: 500_000.0, y_min_m: 4_100_000.0, cell_m: 30.0 };
        let land = Landscape::uniform(grid, 102, 0.0, 0.0);
        let moisture = FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 60.0, woody_pct: 90.0 };
        let lf = LandscapeForecast::new(&land, LandscapeOptions::default(), MoistureTable::uniform(moisture), 0.0);
        let (wind_20ft, from_deg) = (5.0, 270.0);
        let Some(Fuel::Burnable(gr2)) = lookup("GR2") else { panic!("GR2") };
        let waf = crate::behave::waf::unsheltered(gr2.depth_ft);
        let site = SiteInputs {
            wind_midflame_m_per_s: wind_20ft * waf,
            wind_from_deg: from_deg,
            slope_pct: 0.0,
            aspect_deg: 0.0,
        };
        let fire = SurfaceFuelbed::new(&gr2, &moisture).spread(&site, &SurfaceOptions::default());
        let e = EllipseParams::from_head_and_lb(fire.ros_head_m_per_min, fire.length_to_breadth);

        let (r0, t_min) = (10.0, 20.0);
        let centre = pt(1000.0, 1500.0);
        let ens = grow_unperturbed(&lf, centre, r0, t_min, 5.0, (wind_20ft, from_deg), 2);
        let ring = ens.ring_abs(0);
        assert_eq!(ens.rings[0], ens.rings[1], "identical members differ");
        // Minkowski sum of the start disk and the ellipse grown over t: A = πr² + r·P(E) + πab
        let (a, b) = (e.a * t_min, e.b * t_min);
        let h = ((a - b) / (a + b)).powi(2);
        let perimeter = std::f64::consts::PI * (a + b) * (1.0 + 3.0 * h / (10.0 + (4.0 - 3.0 * h).sqrt()));
        let want = std::f64::consts::PI * r0 * r0 + r0 * perimeter + std::f64::consts::PI * a * b;
        let got = area(&ring);
        let rel = (got - want).abs() / want;
        // the head: wind from the west drives it east, b + c per minute beyond the circle
        let head_x = ring.iter().map(|p| p.x).fold(f64::MIN, f64::max) - centre.x;
        let want_head = r0 + (e.b + e.c) * t_min;
        eprintln!(
            "R {:.2} m/min, LB {:.2}: area {got:.0} m² vs {want:.0} (rel {rel:.2e}), head {head_x:.1} m vs {want_head:.1}",
            fire.ros_head_m_per_min, fire.length_to_breadth
        );
        assert!(rel < 0.01, "area {got} vs {want}");
        assert!((head_x - want_head).abs() < 0.01 * want_head + 1.0, "head {head_x} vs {want_head}");
    }

    /// Under a canopy that crowns, an unperturbed member's head runs at the crown fire's rate of
    /// the f64 landscape engine, both methods, far beyond the surface fire's. With crown bases of
    /// 1 m even the backing fire lights the crowns and the member sweeps the crown ellipse's
    /// Minkowski sum with the start circle; with 2.5 m only the head does, the flanks stay
    /// surface fire (the per-vertex test) and the area lies between the surface ellipse's sum
    /// and a fraction of the crown ellipse's. Without crown fire it is the surface ellipse's sum.
    #[test]
    fn unperturbed_member_runs_at_the_crown_fire_rate_with_surface_flanks() {
        use crate::behave::crown::{CrownMethod, FireType};
        use crate::fire::ellipse::EllipseParams;
        use crate::fire::fronts::SpreadModel;
        use crate::fire::landscape_model::LandscapeFire;
        use crate::weather::{MoistureTable, Weather};
        let grid = LandscapeGrid { ncols: 100, nrows: 100, x_min_m: 500_000.0, y_min_m: 4_100_000.0, cell_m: 30.0 };
        let stand = |base_m: f32| {
            let mut land = Landscape::uniform(grid, 165, 0.0, 0.0);
            let n = grid.len();
            (land.canopy_cover_pct, land.canopy_height_m) = (vec![60.0; n], vec![18.0; n]);
            (land.canopy_base_height_m, land.canopy_bulk_density_kg_per_m3) = (vec![base_m; n], vec![0.25; n]);
            land.has_canopy = true;
            land
        };
        let moisture = FuelMoisture { m1h_pct: 4.0, m10h_pct: 5.0, m100h_pct: 6.0, herb_pct: 80.0, woody_pct: 90.0 };
        let (wind_20ft, from_deg) = (10.0, 270.0);
        let (r0, t_min) = (10.0, 12.0);
        // the area a circle of radius r0 sweeps with an ellipse's rates over t_min (Minkowski sum)
        let swept = |e: &EllipseParams| {
            let (a, b) = (e.a * t_min, e.b * t_min);
            let h = ((a - b) / (a + b)).powi(2);
            let perimeter = std::f64::consts::PI * (a + b) * (1.0 + 3.0 * h / (10.0 + (4.0 - 3.0 * h).sqrt()));
            std::f64::consts::PI * r0 * r0 + r0 * perimeter + std::f64::consts::PI * a * b
        };
        let mut regimes = [0usize; 2];
        for (method, crown_fire, base_m) in [
            (CrownMethod::ScottReinhardt, true, 1.0),
            (CrownMethod::Cruz, true, 1.0),
            (CrownMethod::ScottReinhardt, true, 2.5),
            (CrownMethod::Cruz, true, 2.5),
            (CrownMethod::ScottReinhardt, false, 1.0),
        ] {
            let land = stand(base_m);
            let options = LandscapeOptions { crown_method: method, crown_fire, ..LandscapeOptions::default() };
            let lf = LandscapeForecast::new(&land, options, MoistureTable::uniform(moisture), 0.0);
            let weather = Weather::constant(wind_20ft, from_deg);
            let table = MoistureTable::uniform(moisture);
            let mut engine = LandscapeFire::new(&land, &weather, &table, options);
            let (cx, cy) = (grid.x_min_m + 900.0, grid.y_min_m + 1500.0);
            let fire_type = engine
                .cell_behavior(grid.index(cx, cy).unwrap(), 0.0)
                .and_then(|f| f.behavior.crown)
                .map(|c| c.fire_type);
            assert_eq!(fire_type, crown_fire.then_some(FireType::Crowning), "{method:?}");
            let ground = engine.ellipse_at(cx, cy, 0.0);
            let surface = ground.ellipse;
            assert_eq!(ground.crown.is_some(), crown_fire, "{method:?}");
            let head_ellipse = ground.crown.map_or(surface, |k| k.ellipse);
            let centre = pt(900.0, 1500.0);
            let ens = grow_unperturbed(&lf, centre, r0, t_min, 2.0, (wind_20ft, from_deg), 1);
            let ring = ens.ring_abs(0);
            let got = area(&ring);
            let head_x = ring.iter().map(|p| p.x).fold(f64::MIN, f64::max) - centre.x;
            let want_head = r0 + (head_ellipse.b + head_ellipse.c) * t_min;
            let (surface_area, crown_area) = (swept(&surface), swept(&head_ellipse));
            eprintln!(
                "{method:?} crown {crown_fire}: head {:.2} m/min, LB {:.2}: area {got:.0} m² (surface {surface_area:.0}, \
                 crown {crown_area:.0}), head {head_x:.1} vs {want_head:.1} m",
                head_ellipse.b + head_ellipse.c,
                head_ellipse.b / head_ellipse.a
            );
            assert!((head_x - want_head).abs() < 0.01 * want_head + 1.0, "{method:?}: head {head_x} vs {want_head}");
            match ground.crown {
                Some(k) => {
                    assert!(
                        head_ellipse.b + head_ellipse.c > 5.0,
                        "a crown fire head ({} m/min)",
                        head_ellipse.b + head_ellipse.c
                    );
                    // the backing surface fire's rate of travel: does it light the crowns too?
                    let back_crowns = surface.b - surface.c >= k.initiation_ros_m_per_min;
                    regimes[back_crowns as usize] += 1;
                    if back_crowns {
                        assert!(
                            (got - crown_area).abs() / crown_area < 0.01,
                            "{method:?} {base_m}: area {got} vs {crown_area}"
                        );
                    } else {
                        assert!(got > 2.0 * surface_area && got < 0.8 * crown_area, "{method:?} {base_m}: area {got}");
                    }
                }
                None => assert!((got - surface_area).abs() / surface_area < 0.01, "area {got} vs {surface_area}"),
            }
        }
        assert_eq!(regimes, [2, 2], "both regimes, both methods");
    }

    #[test]
    fn moisture_factors_are_lognormal_with_mean_one() {
        let land = Landscape::uniform(
            LandscapeGrid { ncols: 2, nrows: 2, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 },
            102,
            0.0,
            0.0,
        );
        let moisture = FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 60.0, woody_pct: 90.0 };
        let lf = LandscapeForecast::new(&land, LandscapeOptions::default(), MoistureTable::uniform(moisture), 0.2);
        let n = 20_000;
        let (mut sd, mut sl, mut sdl) = (0.0, 0.0, 0.0);
        for m in 0..n {
            let (d, l) = lf.moisture_factors(7, m);
            sd += d;
            sl += l;
            sdl += d.ln() * l.ln();
        }
        let n = n as f64;
        assert!((sd / n - 1.0).abs() < 0.01 && (sl / n - 1.0).abs() < 0.01, "{} {}", sd / n, sl / n);
        assert!((sdl / n - 0.02f64.powi(2)).abs() < 0.002, "dead and live drawn apart");
        let ms = lf.member_moistures(7, 3, 0.0);
        assert_eq!(ms, lf.member_moistures(7, 3, 0.0), "a pure function of (seed, member)");
        let (d, _) = lf.moisture_factors(7, 1);
        assert!((ms[1].m10h as f64 - 0.07 * d).abs() < 1e-6);
        let off = LandscapeForecast { moisture_log_std: 0.0, ..lf.clone() };
        assert_eq!(off.moisture_factors(7, 5), (1.0, 1.0));
    }

    /// A stream's periods: moistures of the period in force (its own for every model, else the
    /// table's), weather changes in a half-open window, burn periods.
    #[test]
    fn the_weather_in_force_follows_the_stream() {
        let land = Landscape::demo();
        let base = FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 60.0, woody_pct: 90.0 };
        let wet = FuelMoisture { m1h_pct: 12.0, ..base };
        let mut table = MoistureTable::uniform(base);
        table.by_model.insert(102, FuelMoisture { m1h_pct: 4.0, ..base });
        let mut lf = LandscapeForecast::new(&land, LandscapeOptions::default(), table.clone(), 0.0);
        assert_eq!(lf.moisture_at(50.0), table, "no stream: the table");
        lf.moisture_periods = vec![(0.0, None), (30.0, Some(wet)), (60.0, None)];
        assert_eq!(lf.moisture_at(29.9), table);
        assert_eq!(lf.moisture_at(30.0), MoistureTable::uniform(wet), "a period's own moistures hold for every model");
        assert_eq!(lf.moisture_at(61.0), table);
        assert_eq!((lf.moisture_period(-1.0), lf.moisture_period(45.0), lf.moisture_period(90.0)), (0, 1, 2));
        lf.weather_changes_min = vec![30.0, 60.0];
        assert!(lf.weather_changes_in(29.0, 30.0) && lf.weather_changes_in(59.5, 61.0));
        assert!(!lf.weather_changes_in(30.0, 59.9) && !lf.weather_changes_in(60.0, 500.0));
        assert!(lf.burning(1e6), "no burn periods: always");
        lf.burn_periods = Some(BurnPeriods::new(vec![(0.0, 60.0), (120.0, 180.0)]));
        assert!(lf.burning(59.9) && !lf.burning(60.0) && !lf.burning(119.9) && lf.burning(120.0));
    }

    /// Custom fuel models take the place of the built-in ones of their number in the kernel's
    /// table, and a custom model 10 leaves Rothermel's crown rate on the built-in one.
    #[test]
    fn custom_fuels_enter_the_kernels_table() {
        let grid = LandscapeGrid { ncols: 4, nrows: 4, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
        let Some(Fuel::Burnable(fm1)) = lookup("1") else { panic!("FM1") };
        let mut custom = fm1.clone();
        custom.number = 150;
        let land = Landscape::uniform(grid, 150, 0.0, 0.0);
        let plain = LandscapeLayers::from_landscape(&land, pt(0.0, 0.0), &LandscapeOptions::default());
        assert!(plain.fuel_table.is_empty(), "150 is no built-in model");
        let with =
            LandscapeLayers::from_landscape_with_custom(&land, pt(0.0, 0.0), &LandscapeOptions::default(), &[custom]);
        assert_eq!(with.fuel_codes, vec![150]);
        assert_eq!(with.fuel_table[0], FuelRow32::from_model(&fm1));
        // a custom 10 on a stand: the cells burn it, the crown rate reads the built-in 10
        let mut stand = Landscape::uniform(grid, 10, 0.0, 0.0);
        let n = grid.len();
        (stand.canopy_cover_pct, stand.canopy_height_m) = (vec![60.0; n], vec![18.0; n]);
        (stand.canopy_base_height_m, stand.canopy_bulk_density_kg_per_m3) = (vec![1.0; n], vec![0.25; n]);
        stand.has_canopy = true;
        let mut c10 = fm1.clone();
        c10.number = 10;
        let l = LandscapeLayers::from_landscape_with_custom(&stand, pt(0.0, 0.0), &LandscapeOptions::default(), &[c10]);
        let Some(Fuel::Burnable(fm10)) = lookup("10") else { panic!("FM10") };
        assert_eq!(l.fuel_codes, vec![10, 10]);
        assert_eq!(l.fuel_table[0], FuelRow32::from_model(&fm1));
        assert_eq!(l.fuel_table[l.params.fm10_row as usize], FuelRow32::from_model(&fm10));
    }

    /// Rows per (fuel model, site class) with every ratio 1 burn as the model rows they copy:
    /// the same rings, to the bit, for members of different moistures (the CPU kernel makes a
    /// vertex's bed where its class changes instead of from the per-row table).
    #[test]
    fn site_rows_at_ratio_one_burn_as_the_model_rows() {
        let land = Landscape::demo();
        let lf = LandscapeForecast::new(
            &land,
            LandscapeOptions::default(),
            crate::fire::landscape_model::tests::moisture(),
            0.3,
        );
        // (the demo's ignition is in the frame's metres already)
        let (ix, iy) = crate::landscape::demo::DEMO_IGNITION_M;
        let centre = pt(ix, iy);
        let run = |site_rows: bool| {
            let step = StepParams {
                dt_s: 10.0,
                lb_max: 8.0,
                rediscretise: RediscretiseParams { omega_m: 10.0, merge_fraction: 0.1 },
                domain_m: lf.domain_m(),
            };
            let wind = FieldGrid::uniform(0.0, 6.0, 60f32.to_radians());
            let start = regular_polygon(centre, 20.0, 32);
            let mut ens = Ensemble::new(&start, 0.0, centre, vec![Member32::IDENTITY; 3], None, wind, step);
            lf.attach(&mut ens, 7);
            if site_rows {
                let el = ens.land.as_mut().unwrap();
                el.layers = el.layers.clone().with_site_rows(|i| (i % 7) as u32);
                el.version += 1;
                assert!(el.layers.site_rows.len() >= 7, "{} site rows", el.layers.site_rows.len());
            }
            let mut backend = Backend::Cpu;
            for _ in 0..60 {
                ens.step(&mut backend).expect("step");
            }
            (0..3).map(|m| ens.ring_abs(m)).collect::<Vec<_>>()
        };
        let (plain, sited) = (run(false), run(true));
        let a = area(&plain[0]);
        assert!(a > 4.0 * std::f64::consts::PI * 400.0, "it burned: {a} m²");
        assert_ne!(plain[0], plain[1], "the members' moistures differ");
        assert_eq!(plain, sited);
    }
}
