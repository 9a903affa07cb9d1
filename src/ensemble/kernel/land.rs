//! Landscape surface fire in the Huygens kernel: the buffers of `huygens.wgsl`'s
//! `huygens_landscape` entry point (`#[repr(C)]` mirrors of its structs), their packing from a
//! [`Landscape`], and the CPU mirror of its f32 math: Rothermel's fuel bed
//! ([`crate::behave::surface::SurfaceFuelbed::new`]) and spread
//! ([`crate::behave::surface::SurfaceFuelbed::spread`]) per vertex, at each member's moistures,
//! then the ground ellipse of [`crate::fire::terrain::GroundEllipse`].
//!
//! Crown fire where a cell has a canopy (cover, height and bulk density > 0) and the layers were
//! packed with `opt.crown_fire`: Van Wagner's initiation from the surface fire's intensity, then
//! Rothermel (1991) with Scott & Reinhardt (2001) or Cruz et al. (2005), as
//! [`crate::behave::crown::crown_fire`]; a passive or active crown fire moves the vertex at the
//! crown rate with the crown fire's length-to-breadth ratio, as
//! [`crate::fire::landscape_model::LandscapeFire::ground_ellipse`] does.
//!
//! What the kernel does not do (the CPU landscape engine, `fire::landscape_model`, does):
//! moistures per fuel model (one set per member), stopping a move at the edge of a non-burnable
//! cell (a vertex in a non-burnable cell or outside the landscape stands still, but a move from a
//! burnable cell may end a step's length inside one).

use super::layout::{Batch, FieldGrid, Member32, NoiseLattice, StepParams32};
use crate::behave::crown::CrownMethod;
use crate::behave::fuel_models::{lookup, Fuel, FuelModel};
use crate::behave::surface::FuelMoisture;
use crate::behave::waf;
use crate::fire::ellipse::{head_to_back, length_to_breadth, EllipseParams};
use crate::fire::landscape_model::{CanopyWaf, CrownSpread, LandscapeOptions, SlopeLb};
use crate::fire::richards::spread_rate_sc;
use crate::landscape::Landscape;
use crate::math::Point;
use crate::weather::MoistureTable;
use bytemuck::{Pod, Zeroable};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// `fuel_row` of a cell that cannot burn (non-burnable codes 91–99, no data, unknown codes).
pub const NO_FUEL: u32 = u32::MAX;

/// Mirror of WGSL `LandParams` (uniform, 48 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LandParams32 {
    pub land_nx: u32,
    pub land_ny: u32,
    /// South-west corner relative to the ensemble's local origin, m.
    pub land_x0_m: f32,
    pub land_y0_m: f32,
    pub land_cell_m: f32,
    /// 1: cap the effective wind at 0.9 I_R (BehavePlus's default).
    pub wind_limit: u32,
    /// 1: on slopes, the length-to-breadth ratio from FARSITE's wind + slope-equivalent wind.
    pub farsite_lb: u32,
    /// [`CROWN_OFF`], [`CROWN_SCOTT_REINHARDT`], [`CROWN_CRUZ`] or [`CROWN_FINNEY`].
    pub crown_method: u32,
    /// Row of Anderson's fuel model 10 in the fuel table (Rothermel's crown rate), when crown
    /// fire is on.
    pub fm10_row: u32,
    /// Foliar moisture of the canopy, %.
    pub foliar_moisture_pct: f32,
    /// 1: the field's wind is midflame already (the crown's 20-ft wind is midflame / crown WAF).
    pub wind_is_midflame: u32,
    /// 1: the crown fire's rate on the slope and its length-to-breadth ratio as FARSITE's
    /// ([`CrownSpread::Farsite`]); 0: Behave's (flat-ground rate, Rothermel 1991's ratio).
    pub crown_farsite: u32,
    /// How many moisture sets each member has (≥ 1): member m's set for fuel row r is
    /// `moisture[m × moisture_groups + r.moisture_group]` ([`LandscapeLayers::with_moisture_groups`]).
    pub moisture_groups: u32,
    /// 1: the noise lattice's first channel (the members' local factor) scales each vertex's
    /// fuel moistures, dead and live alike, in steps of [`LOCAL_MOISTURE_STEP`] (so Rothermel
    /// turns one factor by place into each fuel model's own change of rate); 0: it scales the
    /// rate.
    pub local_moisture: u32,
    /// 1: members burn some fuel rows as others (fuel-map error, `ensemble::fuel_swap`): member
    /// m's bed in the cells of row r is row `member_bed_rows[m × rows + r]`'s, at r's moistures.
    pub fuel_swaps: u32,
    pub land_pad2: u32,
}

/// With `LandParams::local_moisture`: the local factor acts on the moistures as
/// exp(k · this), k the nearest whole number to ln(factor) / this (a member's fuel beds are then
/// a few per fuel row, which the CPU step computes once per run of vertices that share one).
pub const LOCAL_MOISTURE_STEP: f32 = 0.02;
/// With `LandParams::local_moisture`: |k| at most this (factors in [0.30, 3.3]).
pub const LOCAL_MOISTURE_MAX_STEPS: i32 = 60;

/// The step k of a local moisture factor (see [`LOCAL_MOISTURE_STEP`]); the shader's
/// `local_moisture_steps`.
#[inline]
pub fn local_moisture_steps(factor: f32) -> i32 {
    let k = (factor.ln() / LOCAL_MOISTURE_STEP + 0.5).floor();
    // (the lattice's factors are exp of a number, so > 0; defensively, 0 reads as the lower
    // limit and NaN or a negative factor as no step, as in the shader)
    if k.is_nan() {
        return 0;
    }
    (k.clamp(-(LOCAL_MOISTURE_MAX_STEPS as f32), LOCAL_MOISTURE_MAX_STEPS as f32)) as i32
}

/// The moisture multiplier of step k: exp(k · [`LOCAL_MOISTURE_STEP`]).
#[inline]
pub fn local_moisture_multiplier(k: i32) -> f32 {
    (k as f32 * LOCAL_MOISTURE_STEP).exp()
}

/// The WAF of an open cell (no canopy) whose fuel bed is `depth_ft` deep, as the kernel takes
/// it: Albini & Baughman's unsheltered factor (the cell's, and a fuel row's `waf_unsheltered`,
/// so that a member burning the mapped model gets the cell's WAF to the bit).
pub fn open_waf(depth_ft: f64) -> f32 {
    waf::unsheltered(depth_ft.max(0.01)) as f32
}

/// `LandParams::crown_method`: surface fire only.
pub const CROWN_OFF: u32 = 0;
/// `LandParams::crown_method`: Rothermel 1991 with Scott & Reinhardt 2001 (FARSITE, FlamMap).
pub const CROWN_SCOTT_REINHARDT: u32 = 1;
/// `LandParams::crown_method`: Cruz, Alexander & Wakimoto 2005 (ELMFIRE).
pub const CROWN_CRUZ: u32 = 2;
/// `LandParams::crown_method`: Rothermel 1991 with Van Wagner's CFB as Finney 1998 (FARSITE's
/// default).
pub const CROWN_FINNEY: u32 = 3;

/// Mirror of WGSL `FuelRow`: one fuel model in Rothermel's units, and the ratio of its
/// moistures to the landscape's default set (FARSITE's `.fms`: moistures per fuel model; 1 where
/// the model takes the default) by which a member's moistures are scaled in its cells (80 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct FuelRow32 {
    pub load_1h_lb_ft2: f32,
    pub load_10h_lb_ft2: f32,
    pub load_100h_lb_ft2: f32,
    pub load_herb_lb_ft2: f32,
    pub load_woody_lb_ft2: f32,
    pub sav_1h_per_ft: f32,
    pub sav_herb_per_ft: f32,
    pub sav_woody_per_ft: f32,
    pub heat_dead_btu_lb: f32,
    pub heat_live_btu_lb: f32,
    pub depth_ft: f32,
    /// Dead fuel moisture of extinction, fraction.
    pub mx_dead: f32,
    /// 1 for a dynamic model (herbs cure with herb moisture).
    pub dynamic: u32,
    /// This model's moistures / the default moistures, per class (1-h, 10-h, 100-h, herb,
    /// woody).
    pub ratio_1h: f32,
    pub ratio_10h: f32,
    pub ratio_100h: f32,
    pub ratio_herb: f32,
    pub ratio_woody: f32,
    /// Which of its member's moisture sets this row's cells burn at (0 with one set).
    pub moisture_group: u32,
    /// The unsheltered wind adjustment factor of this model's depth (Albini & Baughman): what a
    /// member that burns an open cell as this model takes there (`LandParams::fuel_swaps`).
    pub waf_unsheltered: f32,
}

impl FuelRow32 {
    /// The moisture ratios (1-h, 10-h, 100-h, herb, woody).
    pub fn ratios(&self) -> [f32; 5] {
        [self.ratio_1h, self.ratio_10h, self.ratio_100h, self.ratio_herb, self.ratio_woody]
    }

    pub fn from_model(m: &FuelModel) -> Self {
        Self {
            load_1h_lb_ft2: m.load_1h_lb_per_ft2 as f32,
            load_10h_lb_ft2: m.load_10h_lb_per_ft2 as f32,
            load_100h_lb_ft2: m.load_100h_lb_per_ft2 as f32,
            load_herb_lb_ft2: m.load_herb_lb_per_ft2 as f32,
            load_woody_lb_ft2: m.load_woody_lb_per_ft2 as f32,
            sav_1h_per_ft: m.sav_1h_per_ft as f32,
            sav_herb_per_ft: m.sav_herb_per_ft as f32,
            sav_woody_per_ft: m.sav_woody_per_ft as f32,
            heat_dead_btu_lb: m.heat_dead_btu_per_lb as f32,
            heat_live_btu_lb: m.heat_live_btu_per_lb as f32,
            depth_ft: m.depth_ft as f32,
            mx_dead: (m.mx_dead_pct / 100.0) as f32,
            dynamic: m.dynamic as u32,
            ratio_1h: 1.0,
            ratio_10h: 1.0,
            ratio_100h: 1.0,
            ratio_herb: 1.0,
            ratio_woody: 1.0,
            moisture_group: 0,
            waf_unsheltered: open_waf(m.depth_ft),
        }
    }

    /// The moistures of a member in this model's cells: the member's times this model's ratios
    /// (the same f32 products as the shader's `cell_moisture`).
    pub fn cell_moisture(&self, mo: &MemberMoisture32) -> MemberMoisture32 {
        MemberMoisture32 {
            m1h: mo.m1h * self.ratio_1h,
            m10h: mo.m10h * self.ratio_10h,
            m100h: mo.m100h * self.ratio_100h,
            herb: mo.herb * self.ratio_herb,
            woody: mo.woody * self.ratio_woody,
            ..*mo
        }
    }

    /// [`FuelRow32::cell_moisture`] times a local moisture multiplier (the shader's
    /// `scaled_moisture` of `cell_moisture`; `by` 1 leaves it as it is).
    pub fn cell_moisture_scaled(&self, mo: &MemberMoisture32, by: f32) -> MemberMoisture32 {
        let c = self.cell_moisture(mo);
        if by == 1.0 {
            return c;
        }
        MemberMoisture32 {
            m1h: c.m1h * by,
            m10h: c.m10h * by,
            m100h: c.m100h * by,
            herb: c.herb * by,
            woody: c.woody * by,
            ..c
        }
    }
}

/// Mirror of WGSL `LandCell` (32 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LandCell32 {
    /// Row of the fuel table, or [`NO_FUEL`].
    pub fuel_row: u32,
    /// Midflame / 20-ft wind (1 when the weather's wind is midflame already).
    pub waf: f32,
    /// rise / run, ≥ 0.
    pub slope_tan: f32,
    /// Horizontal unit vector pointing upslope (aspect + 180°), (sin, cos) of its azimuth.
    pub upslope_sin: f32,
    pub upslope_cos: f32,
    /// The surface WAF crown fire uses (Scott & Reinhardt's surface rate at the crowning
    /// index; with a midflame wind, also the way back to the 20-ft wind): `waf`, or with a
    /// midflame wind the sheltered WAF of the stand.
    pub crown_waf: f32,
    /// Canopy base height, m.
    pub cbh_m: f32,
    /// Canopy bulk density, kg/m³; 0 where the cell has no stand (or crown fire is off).
    pub cbd_kg_per_m3: f32,
}

/// Mirror of WGSL `MemberMoisture`: one member's fuel moistures, fractions (32 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MemberMoisture32 {
    pub m1h: f32,
    pub m10h: f32,
    pub m100h: f32,
    pub herb: f32,
    pub woody: f32,
    pub moisture_pad0: f32,
    pub moisture_pad1: f32,
    pub moisture_pad2: f32,
}

impl MemberMoisture32 {
    /// From percentages.
    pub fn from_pct(m: &FuelMoisture) -> Self {
        let f = |pct: f64| (pct / 100.0) as f32;
        Self {
            m1h: f(m.m1h_pct),
            m10h: f(m.m10h_pct),
            m100h: f(m.m100h_pct),
            herb: f(m.herb_pct),
            woody: f(m.woody_pct),
            moisture_pad0: 0.0,
            moisture_pad1: 0.0,
            moisture_pad2: 0.0,
        }
    }
}

/// The landscape as the kernel reads it: fuel table, cells (row 0 south), grid.
#[derive(Debug, Clone, PartialEq)]
pub struct LandscapeLayers {
    pub params: LandParams32,
    pub fuel_table: Vec<FuelRow32>,
    /// Fuel code of each table row (for messages and tests).
    pub fuel_codes: Vec<u16>,
    pub cells: Vec<LandCell32>,
    /// Whether each cell's WAF is the unsheltered one of its fuel model's depth (no canopy, no
    /// fixed WAF, not a midflame wind), cell by cell as `cells`.
    pub waf_from_depth: Vec<bool>,
    /// The rows [`LandscapeLayers::with_fuel_swaps`] added: beds a member may burn another
    /// row's cells with, which no cell maps to (empty without swaps).
    pub swap_rows: std::ops::Range<u32>,
    /// Where dead moistures are conditioned per site class
    /// ([`LandscapeLayers::with_site_rows`]): the table's last rows are one per (fuel row,
    /// site class) that cells have, in this order; each names its model's row and its class.
    /// Empty otherwise.
    pub site_rows: Vec<(u32, u32)>,
}

impl LandscapeLayers {
    /// Pack `land` relative to the local `origin`. The WAF is `opt.waf`, 1 when the wind is
    /// midflame, else computed per cell as the CPU landscape engine does (unsheltered from the
    /// fuel depth; sheltered where the canopy layers give a cover and a height, crown fire on
    /// or off, as `LandscapeFire` does). With `opt.crown_fire` and canopy
    /// layers, cells with a stand carry it for crown fire by `opt.crown_method`, and the fuel
    /// table holds fuel model 10 (Rothermel's crown rate) whether or not a cell has it.
    pub fn from_landscape(land: &Landscape, origin: Point, opt: &LandscapeOptions) -> Self {
        Self::from_landscape_with_custom(land, origin, opt, &[])
    }

    /// [`LandscapeLayers::from_landscape`] with custom fuel models (a scenario's or a FARSITE
    /// inputs file's), which take the place of a built-in model of the same number, as the
    /// CPU landscape engine's `with_custom_models` does.
    pub fn from_landscape_with_custom(
        land: &Landscape,
        origin: Point,
        opt: &LandscapeOptions,
        custom: &[FuelModel],
    ) -> Self {
        let crown_on = opt.crown_fire && land.has_canopy;
        let mut rows: BTreeMap<u16, u32> = BTreeMap::new();
        let mut fuel_table = Vec::new();
        let mut fuel_codes = Vec::new();
        let mut models: BTreeMap<u16, Option<FuelModel>> = BTreeMap::new();
        for &code in &land.fuel_model {
            models.entry(code).or_insert_with(|| match custom.iter().find(|m| m.number == code && code != 0) {
                Some(m) => Some(m.clone()),
                None => burnable_model(code),
            });
        }
        for (&code, m) in &models {
            if let Some(m) = m {
                rows.insert(code, fuel_table.len() as u32);
                fuel_table.push(FuelRow32::from_model(m));
                fuel_codes.push(code);
            }
        }
        // Rothermel's crown rate is the built-in model 10's, whatever a custom 10 says
        let custom_10 = custom.iter().any(|m| m.number == 10);
        let mut fm10_row = rows.get(&10).copied().filter(|_| !custom_10).unwrap_or(0);
        if crown_on && (!rows.contains_key(&10) || custom_10) {
            if let Some(m) = burnable_model(10) {
                fm10_row = fuel_table.len() as u32;
                fuel_table.push(FuelRow32::from_model(&m));
                fuel_codes.push(10);
            }
        }
        let g = &land.grid;
        let mut cells = Vec::with_capacity(g.len());
        let mut waf_from_depth = Vec::with_capacity(g.len());
        for iy in 0..g.nrows {
            // kernel row iy (from the south) is landscape row nrows − 1 − iy (row 0 north)
            let row = g.nrows - 1 - iy;
            for col in 0..g.ncols {
                let c = land.cell(row * g.ncols + col);
                let Some(&fuel_row) = rows.get(&c.fuel_model) else {
                    cells.push(LandCell32 { fuel_row: NO_FUEL, upslope_cos: 1.0, ..LandCell32::zeroed() });
                    waf_from_depth.push(false);
                    continue;
                };
                let depth_ft = models[&c.fuel_model].as_ref().map_or(1.0, |m| m.depth_ft);
                // the canopy and the stand as `LandscapeFire::canopy` and `::stand` give them:
                // a canopy shelters the surface wind whether or not crown fire is on
                let ok = |v: f32| v.is_finite() && v > 0.0;
                let canopy = land.has_canopy && ok(c.canopy_cover_pct) && ok(c.canopy_height_m);
                let stand = crown_on && canopy && ok(c.canopy_bulk_density_kg_per_m3);
                let base_m =
                    if c.canopy_base_height_m.is_finite() { c.canopy_base_height_m.max(0.0) as f64 } else { 0.0 };
                let sheltered_waf = || {
                    let h = c.canopy_height_m as f64;
                    match opt.canopy_waf {
                        CanopyWaf::Farsite => {
                            waf::farsite_wind_adjustment_factor(depth_ft.max(0.01), c.canopy_cover_pct as f64, h)
                        }
                        CanopyWaf::Behave => {
                            let canopy = waf::Canopy {
                                cover_pct: c.canopy_cover_pct as f64,
                                height_m: h,
                                crown_ratio: ((h - base_m) / h).clamp(0.0, 1.0),
                            };
                            waf::wind_adjustment_factor(depth_ft.max(0.01), &canopy)
                        }
                    }
                };
                let from_depth = !opt.wind_is_midflame && opt.waf.is_none() && !canopy;
                waf_from_depth.push(from_depth);
                let waf = if opt.wind_is_midflame {
                    1.0
                } else if let Some(w) = opt.waf {
                    w
                } else if canopy {
                    sheltered_waf()
                } else {
                    open_waf(depth_ft) as f64
                };
                let (crown_waf, cbh_m, cbd) = match (stand, opt.wind_is_midflame) {
                    (false, _) => (0.0, 0.0, 0.0),
                    (true, false) => (waf, base_m, c.canopy_bulk_density_kg_per_m3 as f64),
                    (true, true) => (sheltered_waf(), base_m, c.canopy_bulk_density_kg_per_m3 as f64),
                };
                let slope_pct = if c.slope_pct.is_finite() { c.slope_pct.max(0.0) as f64 } else { 0.0 };
                let aspect = if c.aspect_deg.is_finite() { c.aspect_deg as f64 } else { 0.0 };
                let (us, uc) = (aspect + 180.0).to_radians().sin_cos();
                cells.push(LandCell32 {
                    fuel_row,
                    waf: waf as f32,
                    slope_tan: (slope_pct / 100.0) as f32,
                    upslope_sin: us as f32,
                    upslope_cos: uc as f32,
                    crown_waf: crown_waf as f32,
                    cbh_m: cbh_m as f32,
                    cbd_kg_per_m3: cbd as f32,
                });
            }
        }
        let params = LandParams32 {
            land_nx: g.ncols as u32,
            land_ny: g.nrows as u32,
            land_x0_m: (g.x_min_m - origin.x) as f32,
            land_y0_m: (g.y_min_m - origin.y) as f32,
            land_cell_m: g.cell_m as f32,
            wind_limit: opt.surface.wind_limit as u32,
            farsite_lb: (opt.slope_lb == SlopeLb::Farsite) as u32,
            crown_method: match (crown_on, opt.crown_method) {
                (false, _) => CROWN_OFF,
                (true, CrownMethod::ScottReinhardt) => CROWN_SCOTT_REINHARDT,
                (true, CrownMethod::Cruz) => CROWN_CRUZ,
                (true, CrownMethod::Finney) => CROWN_FINNEY,
            },
            fm10_row,
            foliar_moisture_pct: opt.foliar_moisture_pct as f32,
            wind_is_midflame: opt.wind_is_midflame as u32,
            crown_farsite: (opt.crown_spread == CrownSpread::Farsite) as u32,
            moisture_groups: 1,
            local_moisture: 0,
            fuel_swaps: 0,
            land_pad2: 0,
        };
        Self { params, fuel_table, fuel_codes, cells, waf_from_depth, swap_rows: 0..0, site_rows: Vec::new() }
    }

    /// Layers for members that burn some fuel rows as others (`ensemble::fuel_swap`): rows for
    /// the standard models of `codes` that no cell has, `LandParams::fuel_swaps` on, and the
    /// cells whose WAF is their model's unsheltered one marked by a negative WAF, so that a
    /// member takes its bed row's there (a deeper bed stands in more wind). Before
    /// [`LandscapeLayers::with_site_rows`], whose rows must stay last.
    pub fn with_fuel_swaps(mut self, codes: &[u16]) -> Self {
        debug_assert!(self.site_rows.is_empty(), "site rows stay last");
        let first = self.fuel_table.len() as u32;
        for &code in codes {
            if let (false, Some(m)) = (self.fuel_codes.contains(&code), burnable_model(code)) {
                self.fuel_table.push(FuelRow32::from_model(&m));
                self.fuel_codes.push(code);
            }
        }
        for (cell, &from_depth) in self.cells.iter_mut().zip(&self.waf_from_depth) {
            if from_depth && cell.fuel_row != NO_FUEL {
                cell.waf = -cell.waf;
            }
        }
        self.swap_rows = first..self.fuel_table.len() as u32;
        self.params.fuel_swaps = 1;
        self
    }

    /// A cell's WAF for a member that burns it with the bed of `bed_row`: the cell's, or where
    /// it is marked as its model's unsheltered one ([`LandscapeLayers::with_fuel_swaps`]) the
    /// bed row's (as `huygens_landscape` takes it).
    #[inline]
    pub fn cell_waf(&self, cell: &LandCell32, bed_row: u32) -> f32 {
        match self.params.fuel_swaps != 0 && cell.waf < 0.0 {
            true => self.fuel_table[bed_row as usize].waf_unsheltered,
            false => cell.waf,
        }
    }

    /// One table row per (fuel model, moisture site class) that burnable cells have, the cells
    /// pointing at theirs (`site_of`: the class of landscape cell index i, row 0 north): the
    /// members' one set of moistures then reaches each class through its row's ratios
    /// ([`LandscapeLayers::set_site_ratios`]), as `spread` conditions each class. The model
    /// rows stay (crown fire reads model 10's).
    pub fn with_site_rows(mut self, site_of: impl Fn(usize) -> u32) -> Self {
        let (nx, ny) = (self.params.land_nx as usize, self.params.land_ny as usize);
        let mut index: std::collections::HashMap<(u32, u32), u32> = Default::default();
        for iy in 0..ny {
            let row = ny - 1 - iy;
            for col in 0..nx {
                let cell = &mut self.cells[iy * nx + col];
                if cell.fuel_row == NO_FUEL {
                    continue;
                }
                let key = (cell.fuel_row, site_of(row * nx + col));
                cell.fuel_row = *index.entry(key).or_insert_with(|| {
                    self.fuel_table.push(self.fuel_table[key.0 as usize]);
                    self.fuel_codes.push(self.fuel_codes[key.0 as usize]);
                    self.site_rows.push(key);
                    (self.fuel_table.len() - 1) as u32
                });
            }
        }
        self
    }

    /// Moistures per fuel model for each member: the rows of `codes[g]` (their site rows too)
    /// read each member's set g, every other row set 0; the members' moistures then hold
    /// `codes.len()` sets each, member-major. An empty `codes` is one set.
    pub fn with_moisture_groups(mut self, codes: &[u16]) -> Self {
        self.params.moisture_groups = codes.len().max(1) as u32;
        for (row, code) in self.fuel_table.iter_mut().zip(&self.fuel_codes) {
            row.moisture_group = codes.iter().position(|c| c == code).unwrap_or(0) as u32;
        }
        self
    }

    /// The moisture group of the cell at `q` (local m), None off the landscape or where nothing
    /// burns.
    pub fn moisture_group_at(&self, q: [f32; 2]) -> Option<u32> {
        self.fuel_row_at(q).and_then(|row| self.fuel_table.get(row as usize).map(|r| r.moisture_group))
    }

    /// The fuel code the map gives the cell at `q` (local m), None off the landscape or where
    /// nothing burns.
    pub fn fuel_code_at(&self, q: [f32; 2]) -> Option<u16> {
        self.fuel_row_at(q).and_then(|row| self.fuel_codes.get(row as usize).copied())
    }

    /// The fuel-table row of the cell at `q` (local m), None off the landscape or where nothing
    /// burns.
    fn fuel_row_at(&self, q: [f32; 2]) -> Option<u32> {
        let lp = &self.params;
        let (fx, fy) =
            (((q[0] - lp.land_x0_m) / lp.land_cell_m).floor(), ((q[1] - lp.land_y0_m) / lp.land_cell_m).floor());
        if !(fx >= 0.0 && fy >= 0.0 && fx < lp.land_nx as f32 && fy < lp.land_ny as f32) {
            return None;
        }
        let row = self.cells.get((fy as u32 * lp.land_nx + fx as u32) as usize)?.fuel_row;
        (row != NO_FUEL).then_some(row)
    }

    /// How many moisture sets each member has.
    pub fn moisture_groups(&self) -> usize {
        self.params.moisture_groups.max(1) as usize
    }

    /// Set the site rows' moisture ratios: `ratios(code, class)` gives (1-h, 10-h, 100-h,
    /// herb, woody) as multiples of the members' moistures.
    pub fn set_site_ratios(&mut self, ratios: impl Fn(u16, u32) -> [f64; 5]) {
        let first = self.fuel_table.len() - self.site_rows.len();
        for (i, &(model_row, class)) in self.site_rows.iter().enumerate() {
            let r = ratios(self.fuel_codes[model_row as usize], class);
            let row = &mut self.fuel_table[first + i];
            row.ratio_1h = r[0] as f32;
            row.ratio_10h = r[1] as f32;
            row.ratio_100h = r[2] as f32;
            row.ratio_herb = r[3] as f32;
            row.ratio_woody = r[4] as f32;
        }
    }

    /// Moistures per fuel model (FARSITE's `.fms`): each row listed in `table.by_model` takes
    /// the ratios of its moistures to `table.default`, the set the members' moistures scale
    /// (rows not listed keep 1: the member's moistures as they are). All moistures of a checked
    /// table are > 0.
    pub fn with_moisture_table(mut self, table: &MoistureTable) -> Self {
        let d = &table.default;
        let ratio = |m: f64, base: f64| if base > 0.0 { (m / base) as f32 } else { 1.0 };
        for (row, code) in self.fuel_table.iter_mut().zip(&self.fuel_codes) {
            if let Some(m) = table.by_model.get(code) {
                row.ratio_1h = ratio(m.m1h_pct, d.m1h_pct);
                row.ratio_10h = ratio(m.m10h_pct, d.m10h_pct);
                row.ratio_100h = ratio(m.m100h_pct, d.m100h_pct);
                row.ratio_herb = ratio(m.herb_pct, d.herb_pct);
                row.ratio_woody = ratio(m.woody_pct, d.woody_pct);
            }
        }
        self
    }

    /// Whether some cell can crown (crown fire on, and a stand somewhere).
    pub fn has_crown_fire(&self) -> bool {
        self.params.crown_method != CROWN_OFF && self.cells.iter().any(|c| c.cbd_kg_per_m3 > 0.0)
    }
}

/// The built-in model of `code` when it can burn (not 0, not 91–99, known).
fn burnable_model(code: u16) -> Option<FuelModel> {
    match (code, lookup(&code.to_string())) {
        (0, _) => None,
        (_, Some(Fuel::Burnable(m))) => Some(m),
        _ => None,
    }
}

/// What a landscape kernel run reads besides [`super::KernelInput`]: the layers with their
/// version (a GPU backend re-uploads them only when it changes) and every member's moistures
/// (indexed by global member, as `members`).
#[derive(Debug, Clone, Copy)]
pub struct LandInput<'a> {
    pub layers: (&'a LandscapeLayers, u64),
    pub moisture: &'a [MemberMoisture32],
    /// With `LandParams::fuel_swaps`: each member's bed row for every fuel-table row, member-major
    /// (`ensemble::fuel_swap::bed_rows`); empty otherwise.
    pub bed_rows: &'a [u32],
}

impl<'a> LandInput<'a> {
    /// The layers and the members' moistures, every member burning the mapped fuel models.
    pub fn new(layers: (&'a LandscapeLayers, u64), moisture: &'a [MemberMoisture32]) -> Self {
        Self { layers, moisture, bed_rows: &[] }
    }
}

// ---- CPU mirror of the shader's Rothermel (f32, same operations in the same order) ----

#[derive(Debug, Clone, Copy, Default)]
struct Particle {
    load: f32,
    sav: f32,
    moisture: f32,
    heat: f32,
}

#[derive(Debug, Clone, Copy, Default)]
struct Category {
    area: f32,
    sav: f32,
    moisture: f32,
    heat: f32,
    net_load: f32,
    heat_sink: f32,
}

/// `Bed` of the shader: what depends on the fuel and the moistures only (ft/min, Btu).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bed32 {
    pub ros0_ft_per_min: f32,
    pub wind_coef: f32,
    pub wind_b: f32,
    pub slope_coef: f32,
    pub wind_limit_ft_per_min: f32,
    /// Heat per unit area I_R · 384/σ, Btu/ft² (Byram's intensity, for crown initiation).
    pub hpa_btu_per_ft2: f32,
}

fn size_class(sav: f32) -> usize {
    match sav {
        s if s >= 1200.0 => 0,
        s if s >= 192.0 => 1,
        s if s >= 96.0 => 2,
        s if s >= 48.0 => 3,
        s if s >= 16.0 => 4,
        _ => 5,
    }
}

fn moisture_damping(moisture: f32, extinction: f32) -> f32 {
    if extinction <= 0.0 {
        return 0.0;
    }
    let r = moisture / extinction;
    if r >= 1.0 {
        return 0.0;
    }
    (1.0 - 2.59 * r + 5.11 * r * r - 3.52 * r * r * r).clamp(0.0, 1.0)
}

fn category(p: &[Particle; 4]) -> Category {
    let mut area = 0.0f32;
    for x in p {
        area += x.sav * x.load / 32.0;
    }
    if area <= 0.0 {
        return Category::default();
    }
    let mut cf = [0.0f32; 6];
    for x in p {
        cf[size_class(x.sav)] += x.sav * x.load / 32.0 / area;
    }
    let mut c = Category { area, ..Category::default() };
    for x in p {
        let f = x.sav * x.load / 32.0 / area;
        c.sav += f * x.sav;
        c.moisture += f * x.moisture;
        c.heat += f * x.heat;
        c.net_load += cf[size_class(x.sav)] * x.load * 0.9445;
        if x.sav > 0.0 {
            c.heat_sink += f * (-138.0 / x.sav).exp() * (250.0 + 1116.0 * x.moisture);
        }
    }
    c
}

fn fine_load(p: &Particle, k: f32) -> f32 {
    if p.sav > 0.0 {
        p.load * (-k / p.sav).exp()
    } else {
        0.0
    }
}

fn live_extinction(dead: &[Particle; 4], live: &[Particle; 4], mx_dead: f32) -> f32 {
    let (mut dead_fine, mut dead_fine_m, mut live_fine) = (0.0f32, 0.0f32, 0.0f32);
    for i in 0..4 {
        let fd = fine_load(&dead[i], 138.0);
        dead_fine += fd;
        dead_fine_m += fd * dead[i].moisture;
        live_fine += fine_load(&live[i], 500.0);
    }
    if live_fine <= 0.0 {
        return 0.0;
    }
    let fdm = if dead_fine > 0.0 { dead_fine_m / dead_fine } else { 0.0 };
    let w = dead_fine / live_fine;
    (2.9 * w * (1.0 - fdm / mx_dead) - 0.226).max(mx_dead)
}

/// η_s = min(0.174 · 0.01^−0.19, 1), the shader's literal.
pub const ETA_S: f32 = 0.417_396_93;

/// `fuel_bed` of the shader.
pub fn fuel_bed(row: &FuelRow32, mo: &MemberMoisture32) -> Bed32 {
    let mut bed = Bed32 {
        ros0_ft_per_min: 0.0,
        wind_coef: 0.0,
        wind_b: 1.0,
        slope_coef: 0.0,
        wind_limit_ft_per_min: 0.0,
        hpa_btu_per_ft2: 0.0,
    };
    let cured = if row.dynamic == 0 {
        0.0
    } else if mo.herb < 0.30 {
        1.0
    } else if mo.herb <= 1.20 {
        1.333 - 1.11 * mo.herb
    } else {
        0.0
    };
    let (hd, hl) = (row.heat_dead_btu_lb, row.heat_live_btu_lb);
    let p = |load, sav, moisture, heat| Particle { load, sav, moisture, heat };
    let dead = [
        p(row.load_1h_lb_ft2, row.sav_1h_per_ft, mo.m1h, hd),
        p(row.load_10h_lb_ft2, 109.0, mo.m10h, hd),
        p(row.load_100h_lb_ft2, 30.0, mo.m100h, hd),
        p(row.load_herb_lb_ft2 * cured, row.sav_herb_per_ft, mo.m1h, hd),
    ];
    let live = [
        p(row.load_herb_lb_ft2 * (1.0 - cured), row.sav_herb_per_ft, mo.herb, hl),
        p(row.load_woody_lb_ft2, row.sav_woody_per_ft, mo.woody, hl),
        Particle::default(),
        Particle::default(),
    ];
    let total_load = dead[0].load + dead[1].load + dead[2].load + dead[3].load + live[0].load + live[1].load;
    if total_load <= 0.0 || row.depth_ft <= 0.0 {
        return bed;
    }
    let (d, l) = (category(&dead), category(&live));
    let total_area = d.area + l.area;
    let (fd, fl) = (d.area / total_area, l.area / total_area);
    let sigma = fd * d.sav + fl * l.sav;
    let bulk = total_load / row.depth_ft;
    let beta = bulk / 32.0;
    let beta_op = 3.348 * sigma.powf(-0.8189);
    let rel = beta / beta_op;
    let s15 = sigma.powf(1.5);
    let gamma_max = s15 / (495.0 + 0.0594 * s15);
    let a = 133.0 * sigma.powf(-0.7913);
    let gamma = gamma_max * rel.powf(a) * (a * (1.0 - rel)).exp();
    let mx_live = live_extinction(&dead, &live, row.mx_dead);
    let eta_dead = moisture_damping(d.moisture, row.mx_dead);
    let eta_live = if l.area > 0.0 { moisture_damping(l.moisture, mx_live) } else { 0.0 };
    let ir = gamma * ETA_S * (d.net_load * d.heat * eta_dead + l.net_load * l.heat * eta_live);
    let xi = ((0.792 + 0.681 * sigma.sqrt()) * (beta + 0.1)).exp() / (192.0 + 0.2595 * sigma);
    let heat_sink = bulk * (fd * d.heat_sink + fl * l.heat_sink);
    if heat_sink > 0.0 {
        bed.ros0_ft_per_min = ir * xi / heat_sink;
    }
    let cw = 7.47 * (-0.133 * sigma.powf(0.55)).exp();
    let e = 0.715 * (-3.59e-4 * sigma).exp();
    bed.wind_coef = cw * rel.powf(-e);
    bed.wind_b = 0.02526 * sigma.powf(0.54);
    bed.slope_coef = 5.275 * beta.powf(-0.3);
    bed.wind_limit_ft_per_min = 0.9 * ir;
    bed.hpa_btu_per_ft2 = ir * 384.0 / sigma;
    bed
}

fn wind_factor(bed: &Bed32, u_ft_per_min: f32) -> f32 {
    if u_ft_per_min > 0.0 {
        bed.wind_coef * u_ft_per_min.powf(bed.wind_b)
    } else {
        0.0
    }
}

fn wind_for_factor(bed: &Bed32, phi: f32) -> f32 {
    if phi > 0.0 && bed.wind_coef > 0.0 {
        (phi / bed.wind_coef).powf(1.0 / bed.wind_b)
    } else {
        0.0
    }
}

/// `SurfaceFire` of the shader: head rate m/min, head direction (sin, cos of its azimuth), LB.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceFire32 {
    pub ros_m_per_min: f32,
    pub head: [f32; 2],
    pub lb: f32,
}

/// `surface_fire` of the shader: midflame wind `mid_m_s` toward the unit vector `w`, slope
/// `slope_tan` rising toward the unit vector `up`.
pub fn surface_fire(
    bed: &Bed32,
    mid_m_s: f32,
    w: [f32; 2],
    slope_tan: f32,
    up: [f32; 2],
    land: &LandParams32,
    lb_max: f32,
) -> SurfaceFire32 {
    let u = mid_m_s.max(0.0) * 196.850_39;
    let r0 = bed.ros0_ft_per_min;
    let slope_phi = bed.slope_coef * slope_tan * slope_tan;
    let slope_rate = r0 * slope_phi;
    let wind_rate = r0 * wind_factor(bed, u);
    let vx = slope_rate * up[0] + wind_rate * w[0];
    let vy = slope_rate * up[1] + wind_rate * w[1];
    let vector_rate = (vx * vx + vy * vy).sqrt();
    let head_dir = if vector_rate > 1e-12 { [vx / vector_rate, vy / vector_rate] } else { up };
    let mut head = r0 + vector_rate;
    let mut eff = if r0 > 0.0 { wind_for_factor(bed, vector_rate / r0) } else { 0.0 };
    if land.wind_limit != 0 && eff > bed.wind_limit_ft_per_min {
        eff = bed.wind_limit_ft_per_min;
        head = r0 * (1.0 + wind_factor(bed, eff));
    }
    let mut lb_wind = eff;
    if land.farsite_lb != 0 && slope_tan > 0.0 {
        let us = wind_for_factor(bed, slope_phi);
        let cos_t = w[0] * up[0] + w[1] * up[1];
        lb_wind = (u * u + us * us + 2.0 * u * us * cos_t).max(0.0).sqrt();
    }
    let lb = length_to_breadth(lb_wind * 0.005_08, lb_max);
    SurfaceFire32 { ros_m_per_min: head * 0.3048, head: head_dir, lb }
}

/// Btu/ft² → kJ/m² (1.055056 kJ/Btu over 0.3048² m²/ft²), the shader's literal.
pub const KJ_M2_PER_BTU_FT2: f32 = 11.356_539;
/// m/s → mi/h, the shader's literal.
pub const MI_H_PER_M_S: f32 = 2.236_936_3;

/// The crown fire of a cell whose head fire lights the crowns (`crown_ground` of the shader):
/// its head rate and length-to-breadth ratio, and the surface rate of travel from which a
/// vertex moves with it ([`crate::fire::terrain::CrownEllipse`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrownGround32 {
    pub ros_m_per_min: f32,
    pub lb: f32,
    pub initiation_ros_m_per_min: f32,
}

/// `crown_ground` of the shader: the crown fire of a cell with a stand, from its surface fire
/// `fire` (of the bed `bed`, the wind toward `w`, the cell's slope), the 20-ft wind
/// `wind_20ft_m_s`, the member's 1-h moisture (fraction) and fuel model 10's bed at its
/// moistures (`fm10`, called only when the surface fire lights the crowns); `None` where the head
/// fire stays a surface fire.
#[allow(clippy::too_many_arguments)]
pub fn crown_ground(
    bed: &Bed32,
    fire: &SurfaceFire32,
    w: [f32; 2],
    cell: &LandCell32,
    wind_20ft_m_s: f32,
    m1h: f32,
    fm10: impl Fn() -> Bed32,
    land: &LandParams32,
    lb_max: f32,
) -> Option<CrownGround32> {
    let rs = fire.ros_m_per_min;
    let cbd = cell.cbd_kg_per_m3;
    if land.crown_method == CROWN_OFF || !(cbd > 0.0) || !(rs > 0.0) {
        return None;
    }
    // Van Wagner: the surface intensity that lights the crowns, kW/m
    let x0 = 0.010 * cell.cbh_m * (460.0 + 25.9 * land.foliar_moisture_pct);
    let i0 = if x0 > 0.0 { x0.powf(1.5) } else { 0.0 };
    let hpa = bed.hpa_btu_per_ft2 * KJ_M2_PER_BTU_FT2;
    if !(hpa * rs / 60.0 >= i0) {
        return None;
    }
    let r_init = 60.0 * i0 / hpa;
    let r_active = 3.0 / cbd;
    // fuel model 10's bed, where Rothermel's crown rate or FARSITE's crown ratio on a slope needs it
    let b10 = (land.crown_method != CROWN_CRUZ || (land.crown_farsite != 0 && cell.slope_tan > 0.0)).then(&fm10);
    // Finney's passive crown fire spreads as the surface fire: its ellipse is the surface one
    let mut spreads_as_surface = false;
    let final_ros = if land.crown_method == CROWN_CRUZ {
        let u10 = 1.15 * wind_20ft_m_s.max(0.0) * 3.6;
        let wind_term = if u10 > 0.0 { u10.powf(0.9) } else { 0.0 };
        let r_ca = 11.02 * wind_term * cbd.powf(0.19) * (-0.17 * (m1h * 100.0)).exp();
        let cac = r_ca / r_active;
        if cac >= 1.0 {
            r_ca.max(rs)
        } else {
            (r_ca * (-cac).exp()).max(rs)
        }
    } else {
        // Rothermel 1991: 3.34 × fuel model 10's rate at 0.4 × the 20-ft wind, on flat ground
        // (Behave) or with the slope as a vector (FARSITE)
        let b10 = b10.unwrap_or_else(&fm10);
        let (slope_tan, up) =
            if land.crown_farsite != 0 { (cell.slope_tan, [cell.upslope_sin, cell.upslope_cos]) } else { (0.0, w) };
        let r_ca = 3.34 * surface_fire(&b10, 0.4 * wind_20ft_m_s, w, slope_tan, up, land, lb_max).ros_m_per_min;
        if land.crown_method == CROWN_FINNEY {
            // Van Wagner's CFB from the surface rate, 0.9 at 90 % of the way to active crowning
            let cfb = if r_active > r_init {
                let a = std::f32::consts::LN_10 / (0.9 * (r_active - r_init));
                (1.0 - (-a * (rs - r_init)).exp()).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let blended = rs + cfb * (r_ca - rs);
            if blended < r_active {
                spreads_as_surface = true;
                rs
            } else if land.crown_farsite != 0 {
                // FARSITE moves an active crowning vertex at the full crown rate
                r_ca.max(rs)
            } else {
                blended.max(rs)
            }
        } else if land.crown_farsite != 0 {
            // FARSITE moves a crowning vertex at the full crown rate, passive or active
            r_ca.max(rs)
        } else if r_ca >= r_active {
            r_ca.max(rs)
        } else {
            // passive: CFB from R'_SA, the surface rate at the crowning-index wind
            let r10_0 = b10.ros0_ft_per_min * 0.3048;
            let cfb = if r10_0 > 0.0 {
                let phi = (r_active / (3.34 * r10_0) - 1.0).max(0.0);
                let ci_m_s = wind_for_factor(&b10, phi) * 0.005_08 / 0.4;
                let up = [cell.upslope_sin, cell.upslope_cos];
                let r_sa =
                    surface_fire(bed, ci_m_s * cell.crown_waf, w, cell.slope_tan, up, land, lb_max).ros_m_per_min;
                if r_sa > r_init {
                    ((rs - r_init) / (r_sa - r_init)).clamp(0.0, 1.0)
                } else {
                    1.0
                }
            } else {
                0.0
            };
            rs + cfb * (r_ca - rs)
        }
    };
    let lb_crown = if land.crown_farsite != 0 {
        // FARSITE: half the 20-ft wind (ft/min) and fuel model 10's slope-equivalent wind as vectors
        let u = 0.5 * wind_20ft_m_s.max(0.0) * 196.850_39;
        let us = match b10 {
            Some(b10) if cell.slope_tan > 0.0 => {
                wind_for_factor(&b10, b10.slope_coef * cell.slope_tan * cell.slope_tan)
            }
            _ => 0.0,
        };
        let cos_t = w[0] * cell.upslope_sin + w[1] * cell.upslope_cos;
        length_to_breadth((u * u + us * us + 2.0 * u * us * cos_t).max(0.0).sqrt() * 0.005_08, lb_max)
    } else {
        (1.0 + 0.125 * (wind_20ft_m_s.max(0.0) * MI_H_PER_M_S)).clamp(1.0, lb_max.max(1.0))
    };
    if spreads_as_surface {
        return Some(CrownGround32 { ros_m_per_min: rs, lb: fire.lb, initiation_ros_m_per_min: r_init });
    }
    Some(CrownGround32 {
        ros_m_per_min: final_ros.max(rs),
        lb: lb_crown.max(fire.lb),
        initiation_ros_m_per_min: r_init,
    })
}

/// The ellipse (a, b, c) of a head rate and length-to-breadth ratio
/// ([`EllipseParams::from_head_and_lb`] in f32).
#[inline]
fn ellipse_of(ros: f32, lb: f32) -> EllipseParams<f32> {
    let back = ros / head_to_back(lb);
    let b = 0.5 * (ros + back);
    EllipseParams { a: b / lb, b, c: b - back }
}

/// The row whose fuel bed a member burns in the cells of `row`: `bed_rows[row]` (one member's
/// slice), or `row` itself where there is none (no swaps, or a row past the slice).
#[inline]
pub fn bed_row(bed_rows: &[u32], row: u32) -> u32 {
    bed_rows.get(row as usize).copied().unwrap_or(row)
}

/// The body of `huygens_landscape` for one vertex: its new position (`bed_rows`: this member's
/// bed row of every fuel row, empty where it burns the mapped models).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn landscape_vertex(
    q: [f32; 2],
    prev: [f32; 2],
    next: [f32; 2],
    m: u32,
    mp: &Member32,
    params: &StepParams32,
    grid: &FieldGrid,
    noise: Option<&NoiseLattice>,
    layers: &LandscapeLayers,
    mo: &[MemberMoisture32],
    bed_rows: &[u32],
) -> [f32; 2] {
    let table = &layers.fuel_table;
    let moisture_of = |row: u32, k: i32| {
        let r = &table[row as usize];
        r.cell_moisture_scaled(&mo[r.moisture_group as usize], local_moisture_multiplier(k))
    };
    let bed_of = |row: u32, k: i32| fuel_bed(&table[bed_row(bed_rows, row) as usize], &moisture_of(row, k));
    let crown_bed_of = |row: u32, k: i32| fuel_bed(&table[layers.params.fm10_row as usize], &moisture_of(row, k));
    landscape_vertex_with(q, prev, next, m, mp, params, grid, noise, layers, (mo, bed_rows), bed_of, crown_bed_of)
}

/// [`landscape_vertex`] with the member's fuel bed of a fuel row at local moisture step k
/// (0 unless `LandParams::local_moisture`) from `bed_of`, and the fuel model 10 bed of
/// Rothermel's crown rate at the moistures of a row's cells from `crown_bed_of` (the CPU step
/// takes both from tables it fills once per call, or computes them once per run of vertices that
/// share them: the same f32 values the shader computes per vertex), and the member's moisture
/// sets `mo` (one per group; Cruz's crown rate takes the 1-h of the cell's, scaled by the row's
/// ratio and the local step as the shader's `cell_moisture` and `scaled_moisture` do) and bed
/// rows (empty: none swapped; they give an open cell's WAF).
#[allow(clippy::too_many_arguments)]
#[inline]
fn landscape_vertex_with(
    q: [f32; 2],
    prev: [f32; 2],
    next: [f32; 2],
    m: u32,
    mp: &Member32,
    params: &StepParams32,
    grid: &FieldGrid,
    noise: Option<&NoiseLattice>,
    layers: &LandscapeLayers,
    (mo, bed_rows): (&[MemberMoisture32], &[u32]),
    bed_of: impl Fn(u32, i32) -> Bed32,
    crown_bed_of: impl Fn(u32, i32) -> Bed32,
) -> [f32; 2] {
    use super::cpu::{floor, noise_values, sample_field};
    let lp = &layers.params;
    let fx = floor((q[0] - lp.land_x0_m) / lp.land_cell_m);
    let fy = floor((q[1] - lp.land_y0_m) / lp.land_cell_m);
    if !(fx >= 0.0 && fy >= 0.0 && fx < lp.land_nx as f32 && fy < lp.land_ny as f32) {
        return q;
    }
    let cell = &layers.cells[(fy as u32 * lp.land_nx + fx as u32) as usize];
    if cell.fuel_row == NO_FUEL {
        return q;
    }
    let mut nv = noise_values(noise, m, q);
    // the local factor on the moistures (then not on the rate)
    let k = if lp.local_moisture != 0 { local_moisture_steps(nv.factor) } else { 0 };
    if lp.local_moisture != 0 {
        nv.factor = 1.0;
    }
    let bed = bed_of(cell.fuel_row, k);
    if !(bed.ros0_ft_per_min > 0.0) {
        return q;
    }
    let f = sample_field(grid, q);
    let u = (f[1] * nv.speed + mp.wind_speed_add_m_per_s).max(0.0);
    let mut s = f[2] * mp.dir_cos + f[3] * mp.dir_sin;
    let mut c = f[3] * mp.dir_cos - f[2] * mp.dir_sin;
    if params.noise_on >= 2 {
        let d = nv.dir_rad;
        let (sd, cd) = (d.sin(), d.cos());
        (s, c) = (s * cd + c * sd, c * cd - s * sd);
    }
    let up = [cell.upslope_sin, cell.upslope_cos];
    let mid = u * layers.cell_waf(cell, bed_row(bed_rows, cell.fuel_row));
    let fire = surface_fire(&bed, mid, [s, c], cell.slope_tan, up, lp, params.lb_max);
    let crown = if cell.cbd_kg_per_m3 > 0.0 {
        let wind_20ft = if lp.wind_is_midflame == 0 {
            u
        } else if cell.crown_waf > 0.0 {
            mid / cell.crown_waf
        } else {
            0.0
        };
        let row = &layers.fuel_table[cell.fuel_row as usize];
        let cell_m1h = row.cell_moisture_scaled(&mo[row.moisture_group as usize], local_moisture_multiplier(k)).m1h;
        crown_ground(
            &bed,
            &fire,
            [s, c],
            cell,
            wind_20ft,
            cell_m1h,
            || crown_bed_of(cell.fuel_row, k),
            lp,
            params.lb_max,
        )
    } else {
        None
    };
    let scale = mp.ros_factor * nv.factor;
    let ros = (fire.ros_m_per_min * scale).max(0.0);
    if !(ros > 0.0) {
        return q;
    }
    // the surface ellipse's rate; the crown fire's where the surface rate of travel lights the
    // crowns (GroundEllipse::spread_rate)
    let rate_in = |xs: f32, ys: f32, hs: f32, hc: f32| -> [f32; 2] {
        let rate = spread_rate_sc(xs, ys, &ellipse_of(ros, fire.lb), hs, hc);
        match crown {
            Some(k) if (rate[0] * rate[0] + rate[1] * rate[1]).sqrt() >= k.initiation_ros_m_per_min => {
                spread_rate_sc(xs, ys, &ellipse_of((k.ros_m_per_min * scale).max(0.0), k.lb), hs, hc)
            }
            _ => rate,
        }
    };
    let (mut xs, mut ys) = (next[0] - prev[0], next[1] - prev[1]);
    let [mut hs, mut hc] = fire.head;
    if cell.slope_tan > 0.0 {
        let cos_slope = 1.0 / (1.0 + cell.slope_tan * cell.slope_tan).sqrt();
        let k_up = 1.0 / cos_slope - 1.0;
        let dc = up[0] * xs + up[1] * ys;
        xs += k_up * dc * up[0];
        ys += k_up * dc * up[1];
        let dh = up[0] * hs + up[1] * hc;
        let (ax, ay) = (hs + k_up * dh * up[0], hc + k_up * dh * up[1]);
        let n = (ax * ax + ay * ay).sqrt();
        if n > 0.0 {
            (hs, hc) = (ax / n, ay / n);
        }
        let rs = rate_in(xs, ys, hs, hc);
        let dr = up[0] * rs[0] + up[1] * rs[1];
        let rate = [rs[0] + (cos_slope - 1.0) * dr * up[0], rs[1] + (cos_slope - 1.0) * dr * up[1]];
        return [q[0] + params.dt_min * rate[0], q[1] + params.dt_min * rate[1]];
    }
    let rate = rate_in(xs, ys, hs, hc);
    [q[0] + params.dt_min * rate[0], q[1] + params.dt_min * rate[1]]
}

/// Step every vertex of `batch` on the landscape into `out_pos` (resized), rayon over vertices.
pub fn huygens_step_landscape(
    batch: &Batch,
    members: &[Member32],
    params: &StepParams32,
    grid: &FieldGrid,
    noise: Option<&NoiseLattice>,
    land: &LandInput,
    out_pos: &mut Vec<[f32; 2]>,
) {
    out_pos.resize(batch.pos.len(), [0.0; 2]);
    let noise = if params.noise_on != 0 { noise } else { None };
    let layers = land.layers.0;
    let rows = layers.fuel_table.len();
    let m0 = batch.member_base as usize;
    let table = &layers.fuel_table;
    let groups = layers.moisture_groups();
    // member m's moistures in the cells of `row` (the set of the row's group)
    let moisture_of = |m: usize, row: u32, k: i32| {
        let r = &table[row as usize];
        r.cell_moisture_scaled(&land.moisture[m * groups + r.moisture_group as usize], local_moisture_multiplier(k))
    };
    // member m's bed row in the cells of `row` (another where its fuel model is swapped)
    let swapped = layers.params.fuel_swaps != 0 && land.bed_rows.len() >= (m0 + batch.members()) * rows;
    debug_assert!(layers.params.fuel_swaps == 0 || swapped, "fuel swaps without every member's bed rows");
    let bed_row_of = |m: usize, row: u32| match swapped {
        true => land.bed_rows[m * rows + row as usize],
        false => row,
    };
    let bed = |m: usize, row: u32, k: i32| fuel_bed(&table[bed_row_of(m, row) as usize], &moisture_of(m, row, k));
    let crown_bed =
        |m: usize, row: u32, k: i32| fuel_bed(&table[layers.params.fm10_row as usize], &moisture_of(m, row, k));
    let crown_on = layers.params.crown_method != CROWN_OFF;
    // A few model rows: the fuel bed of every (member of the batch, row) once, not per vertex
    // (it depends on nothing else). Rows per site class (hundreds), or local moisture steps:
    // each vertex's bed, made again only where it differs from the vertex before's (neighbours
    // share a class and a step).
    let per_vertex = !layers.site_rows.is_empty() || layers.params.local_moisture != 0;
    let table_of = |f: &(dyn Fn(usize, u32, i32) -> Bed32 + Sync)| -> Vec<Bed32> {
        if per_vertex {
            return Vec::new();
        }
        // (a swap's own rows hold no cells: their entries are never read)
        let unread = Bed32 {
            ros0_ft_per_min: 0.0,
            wind_coef: 0.0,
            wind_b: 0.0,
            slope_coef: 0.0,
            wind_limit_ft_per_min: 0.0,
            hpa_btu_per_ft2: 0.0,
        };
        (0..batch.members() * rows)
            .into_par_iter()
            .map(|k| match layers.swap_rows.contains(&((k % rows) as u32)) {
                true => unread,
                false => f(m0 + k / rows, (k % rows) as u32, 0),
            })
            .collect()
    };
    let beds = table_of(&bed);
    let crown_beds = if crown_on { table_of(&crown_bed) } else { Vec::new() };
    type Memo = std::cell::Cell<Option<(usize, u32, i32, Bed32)>>;
    out_pos.par_chunks_mut(4096).enumerate().for_each(|(k, chunk)| {
        let v0 = k * 4096;
        let last = Memo::new(None);
        let last_crown = Memo::new(None);
        let memo = |cell: &Memo, m: usize, row: u32, step: i32, f: &dyn Fn(usize, u32, i32) -> Bed32| match cell.get() {
            Some((lm, lr, ls, b)) if lm == m && lr == row && ls == step => b,
            _ => {
                let b = f(m, row, step);
                cell.set(Some((m, row, step, b)));
                b
            }
        };
        for (j, out) in chunk.iter_mut().enumerate() {
            let v = v0 + j;
            let m = batch.vertex_member[v];
            let mi = m as usize;
            let [ip, inx] = Batch::neighbours(&batch.offsets, m - batch.member_base, v as u32);
            *out = landscape_vertex_with(
                batch.pos[v],
                batch.pos[ip as usize],
                batch.pos[inx as usize],
                m,
                &members[mi],
                params,
                grid,
                noise,
                layers,
                (
                    &land.moisture[mi * groups..(mi + 1) * groups],
                    if swapped { &land.bed_rows[mi * rows..(mi + 1) * rows] } else { &[] },
                ),
                |row, step| match per_vertex {
                    false => beds[(mi - m0) * rows + row as usize],
                    true => memo(&last, mi, row, step, &bed),
                },
                |row, step| match per_vertex {
                    false => crown_beds[(mi - m0) * rows + row as usize],
                    true => memo(&last_crown, mi, row, step, &crown_bed),
                },
            );
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::behave::surface::{SiteInputs, SurfaceFuelbed, SurfaceOptions};
    use crate::fire::fronts::SpreadModel;
    use crate::fire::landscape_model::LandscapeFire;
    use crate::landscape::LandscapeGrid;
    use crate::weather::{MoistureTable, Weather};

    fn model(code: &str) -> FuelModel {
        match lookup(code) {
            Some(Fuel::Burnable(m)) => m,
            other => panic!("{code}: {other:?}"),
        }
    }

    fn moisture(m: [f64; 5]) -> FuelMoisture {
        FuelMoisture { m1h_pct: m[0], m10h_pct: m[1], m100h_pct: m[2], herb_pct: m[3], woody_pct: m[4] }
    }

    fn land_params(farsite_lb: bool) -> LandParams32 {
        LandParams32 {
            land_nx: 1,
            land_ny: 1,
            land_x0_m: 0.0,
            land_y0_m: 0.0,
            land_cell_m: 1.0,
            wind_limit: 1,
            farsite_lb: farsite_lb as u32,
            ..LandParams32::zeroed()
        }
    }

    fn sin_cos_deg(deg: f64) -> [f32; 2] {
        let (s, c) = deg.to_radians().sin_cos();
        [s as f32, c as f32]
    }

    #[test]
    fn eta_s_is_the_f64_expression() {
        let e = (0.174f64 * 0.01f64.powf(-0.19)).min(1.0);
        assert!((ETA_S as f64 - e).abs() < 1e-7, "{e}");
        assert_eq!(196.850_39f32, (60.0 / 0.3048) as f32);
        assert_eq!(0.005_08f32, (0.3048 / 60.0) as f32);
    }

    /// The f32 Rothermel of the kernel (through its CPU mirror) against `behave::surface` in f64:
    /// head rate, direction of maximum spread and length-to-breadth ratio.
    #[test]
    fn mirror_rothermel_matches_behave_surface() {
        let (mut worst_ros, mut worst_dir_deg, mut worst_lb, mut cases) = (0.0f64, 0.0f64, 0.0f64, 0);
        let models = ["GR2", "TU5", "1", "4", "SH5", "GS2", "TL3", "10"];
        let moistures = [[3.0, 4.0, 5.0, 30.0, 60.0], [6.0, 7.0, 8.0, 60.0, 90.0], [10.0, 11.0, 12.0, 120.0, 150.0]];
        for code in models {
            let fm = model(code);
            let row = FuelRow32::from_model(&fm);
            for mo in moistures {
                let mo = moisture(mo);
                let bed64 = SurfaceFuelbed::new(&fm, &mo);
                let bed32 = fuel_bed(&row, &MemberMoisture32::from_pct(&mo));
                for wind in [0.0, 1.5, 4.0, 9.0] {
                    for (slope, aspect, from) in
                        [(0.0, 0.0, 225.0), (25.0, 135.0, 0.0), (70.0, 250.0, 90.0), (40.0, 180.0, 180.0)]
                    {
                        let site = SiteInputs {
                            wind_midflame_m_per_s: wind,
                            wind_from_deg: from,
                            slope_pct: slope,
                            aspect_deg: aspect,
                        };
                        let want = bed64.spread(&site, &SurfaceOptions::default());
                        let got = surface_fire(
                            &bed32,
                            wind as f32,
                            sin_cos_deg(from + 180.0),
                            (slope / 100.0) as f32,
                            sin_cos_deg(aspect + 180.0),
                            &land_params(false),
                            8.0,
                        );
                        let r = want.ros_head_m_per_min;
                        if r == 0.0 {
                            assert_eq!(got.ros_m_per_min, 0.0, "{code} {mo:?}");
                            continue;
                        }
                        cases += 1;
                        let rel = (got.ros_m_per_min as f64 - r).abs() / r;
                        worst_ros = worst_ros.max(rel);
                        assert!(rel < 5e-3, "{code} {mo:?} wind {wind} slope {slope}: {} vs {r}", got.ros_m_per_min);
                        let rel_lb = (got.lb as f64 - want.length_to_breadth).abs() / want.length_to_breadth;
                        worst_lb = worst_lb.max(rel_lb);
                        assert!(
                            rel_lb < 5e-3,
                            "{code} wind {wind} slope {slope}: LB {} vs {}",
                            got.lb,
                            want.length_to_breadth
                        );
                        if wind > 0.0 || slope > 0.0 {
                            let got_deg = (got.head[0] as f64).atan2(got.head[1] as f64).to_degrees();
                            let d = (got_deg - want.direction_max_spread_deg).rem_euclid(360.0);
                            let d = d.min(360.0 - d);
                            worst_dir_deg = worst_dir_deg.max(d);
                            assert!(
                                d < 0.05,
                                "{code} wind {wind} slope {slope}: {got_deg} vs {}",
                                want.direction_max_spread_deg
                            );
                        }
                    }
                }
            }
        }
        eprintln!(
            "mirror vs behave: {cases} burning cases, max rel. head ROS error {worst_ros:.2e}, LB {worst_lb:.2e}, direction {worst_dir_deg:.2e} deg"
        );
        assert!(cases > 300);
    }

    fn demo_like(fuel: u16, slope: f32, aspect: f32) -> Landscape {
        let grid = LandscapeGrid { ncols: 8, nrows: 6, x_min_m: 1000.0, y_min_m: 2000.0, cell_m: 30.0 };
        Landscape::uniform(grid, fuel, slope, aspect)
    }

    /// One vertex step of the mirror against the f64 landscape engine's ground ellipse (surface
    /// fire only): WAF, slope vectoring, FARSITE's LB and the slope-plane projection.
    #[test]
    fn mirror_step_matches_the_landscape_engine() {
        let mo = moisture([6.0, 7.0, 8.0, 60.0, 90.0]);
        let mut worst = 0.0f64;
        for (fuel, slope, aspect, wind, from) in [
            (102u16, 0.0f32, 0.0f32, 6.0, 225.0),
            (165, 45.0, 200.0, 4.0, 300.0),
            (145, 80.0, 90.0, 8.0, 10.0),
            (1, 30.0, 0.0, 0.0, 0.0),
        ] {
            let land = demo_like(fuel, slope, aspect);
            let weather = Weather::constant(wind, from);
            let table = MoistureTable::uniform(mo);
            let opt = LandscapeOptions { crown_fire: false, ..LandscapeOptions::default() };
            let mut lf = LandscapeFire::new(&land, &weather, &table, opt);
            let origin = Point::new(1100.0, 2080.0);
            let layers = LandscapeLayers::from_landscape(&land, origin, &opt);
            let grid = FieldGrid::uniform(0.0, wind as f32, ((from + 180.0) as f32).to_radians());
            let params = StepParams32 {
                vertex_count: 0,
                dt_min: 1.0,
                lb_max: 8.0,
                field_nx: 1,
                field_ny: 1,
                field_x0_m: 0.0,
                field_y0_m: 0.0,
                field_cell_m: 1.0,
                noise_nx: 2,
                noise_ny: 2,
                noise_x0_m: 0.0,
                noise_y0_m: 0.0,
                noise_spacing_m: 1.0,
                noise_on: 0,
                row_stride: 0,
                member_base: 0,
            };
            let q = [3.0f32, 4.0];
            let ge = lf.ellipse_at(origin.x + q[0] as f64, origin.y + q[1] as f64, 0.0);
            for k in 0..16 {
                let a = k as f64 * std::f64::consts::TAU / 16.0;
                let chord = [a.cos() as f32 * 2.0, a.sin() as f32 * 2.0];
                let prev = [q[0] - chord[0] / 2.0, q[1] - chord[1] / 2.0];
                let next = [q[0] + chord[0] / 2.0, q[1] + chord[1] / 2.0];
                let out = landscape_vertex(
                    q,
                    prev,
                    next,
                    0,
                    &Member32::IDENTITY,
                    &params,
                    &grid,
                    None,
                    &layers,
                    &[MemberMoisture32::from_pct(&mo)],
                    &[],
                );
                let want = ge.spread_rate((next[0] - prev[0]) as f64, (next[1] - prev[1]) as f64);
                let got = [(out[0] - q[0]) as f64, (out[1] - q[1]) as f64];
                let err = (got[0] - want.x).hypot(got[1] - want.y) / want.norm().max(1e-3);
                worst = worst.max(err);
                assert!(err < 5e-3, "fuel {fuel} slope {slope} k {k}: {got:?} vs {want:?}");
            }
        }
        eprintln!("mirror step vs landscape engine: max rel. error {worst:.2e}");
    }

    fn with_canopy(mut land: Landscape, cover: f32, height: f32, base: f32, cbd: f32) -> Landscape {
        let n = land.grid.len();
        land.canopy_cover_pct = vec![cover; n];
        land.canopy_height_m = vec![height; n];
        land.canopy_base_height_m = vec![base; n];
        land.canopy_bulk_density_kg_per_m3 = vec![cbd; n];
        land.has_canopy = true;
        land
    }

    /// The kernel's crown fire (through its CPU mirror, f32) against `behave::crown` in f64 as
    /// the landscape engine uses it: over fuels, moistures, winds, slopes and stands, both
    /// methods, every fire type; the rate and ratio that move a vertex.
    #[test]
    fn mirror_crown_fire_matches_behave_crown() {
        use crate::behave::crown::FireType;
        use crate::behave::{FireBehavior, Stand, Wind};
        let mut types = std::collections::BTreeMap::new();
        let mut worst = 0.0f64;
        for method in [CrownMethod::ScottReinhardt, CrownMethod::Finney, CrownMethod::Cruz] {
            for code in ["10", "TU5", "SH5", "TL3", "GS2", "165"] {
                let fm = model(code);
                for mo in [[3.0, 4.0, 5.0, 70.0, 70.0], [6.0, 7.0, 8.0, 100.0, 120.0], [10.0, 11.0, 12.0, 120.0, 150.0]]
                {
                    let mo = moisture(mo);
                    for (cover, height, base, cbd) in [
                        (60.0, 18.0, 1.0, 0.25),
                        (40.0, 12.0, 4.0, 0.08),
                        (80.0, 25.0, 0.3, 0.4),
                        (20.0, 8.0, 2.0, 0.12),
                    ] {
                        for wind_20ft in [0.5, 3.0, 7.0, 12.0, 20.0] {
                            for (slope, aspect, from) in [(0.0, 0.0, 225.0), (35.0, 120.0, 330.0), (70.0, 200.0, 20.0)]
                            {
                                let stand = Stand {
                                    canopy_cover_pct: cover,
                                    canopy_height_m: height,
                                    canopy_base_height_m: base,
                                    canopy_bulk_density_kg_per_m3: cbd,
                                    foliar_moisture_pct: 100.0,
                                };
                                let fb = FireBehavior::new(
                                    &Fuel::Burnable(fm.clone()),
                                    mo,
                                    Some(stand),
                                    method,
                                    SurfaceOptions::default(),
                                );
                                let waf = fb.waf();
                                let b = fb.evaluate(
                                    Wind::TwentyFoot { speed_m_per_s: wind_20ft, waf },
                                    from,
                                    slope,
                                    aspect,
                                );
                                let crown = b.crown.expect("a stand");
                                let rs = b.surface.ros_head_m_per_min;
                                if rs == 0.0 {
                                    continue;
                                }
                                *types.entry(format!("{method:?} {:?}", crown.fire_type)).or_insert(0) += 1;
                                let lb_s = b.surface.length_to_breadth;
                                let row = FuelRow32::from_model(&fm);
                                let mo32 = MemberMoisture32::from_pct(&mo);
                                let bed = fuel_bed(&row, &mo32);
                                let mut lp = land_params(false);
                                lp.crown_method = match method {
                                    CrownMethod::Cruz => CROWN_CRUZ,
                                    CrownMethod::Finney => CROWN_FINNEY,
                                    CrownMethod::ScottReinhardt => CROWN_SCOTT_REINHARDT,
                                };
                                lp.foliar_moisture_pct = 100.0;
                                let w = sin_cos_deg(from + 180.0);
                                let up = sin_cos_deg(aspect + 180.0);
                                let cell = LandCell32 {
                                    fuel_row: 0,
                                    waf: waf as f32,
                                    slope_tan: (slope / 100.0) as f32,
                                    upslope_sin: up[0],
                                    upslope_cos: up[1],
                                    crown_waf: waf as f32,
                                    cbh_m: base as f32,
                                    cbd_kg_per_m3: cbd as f32,
                                };
                                let fire =
                                    surface_fire(&bed, (wind_20ft * waf) as f32, w, cell.slope_tan, up, &lp, 8.0);
                                let fm10 = || fuel_bed(&FuelRow32::from_model(&model("10")), &mo32);
                                // both crown ratios: Rothermel 1991's, and FARSITE's from half the
                                // 20-ft wind and fuel model 10's slope-equivalent wind (f64 here)
                                let b10 = fb.fm10_bed().expect("a stand brings fuel model 10");
                                let u = 0.5 * crate::behave::units::m_per_s_to_ft_per_min(wind_20ft);
                                let us = if slope > 0.0 {
                                    b10.wind_for_factor(b10.slope_factor(slope / 100.0))
                                } else {
                                    0.0
                                };
                                let cos_t = (from - aspect).to_radians().cos();
                                let farsite_wind = (u * u + us * us + 2.0 * u * us * cos_t).max(0.0).sqrt();
                                for (farsite, want_lb) in [
                                    (0u32, crate::fire::landscape_model::crown_length_to_breadth(wind_20ft, 8.0)),
                                    (
                                        1,
                                        crate::fire::ellipse::length_to_breadth(
                                            crate::behave::units::ft_per_min_to_m_per_s(farsite_wind),
                                            8.0,
                                        ),
                                    ),
                                ] {
                                    lp.crown_farsite = farsite;
                                    // FARSITE's crown rate takes the slope: its f64 reference too
                                    let mut fb_rule = fb.clone();
                                    fb_rule.crown_rate_on_slope = farsite == 1;
                                    let crown = fb_rule
                                        .evaluate(
                                            Wind::TwentyFoot { speed_m_per_s: wind_20ft, waf },
                                            from,
                                            slope,
                                            aspect,
                                        )
                                        .crown
                                        .expect("a stand");
                                    let crowns = matches!(crown.fire_type, FireType::Torching | FireType::Crowning);
                                    let got =
                                        crown_ground(&bed, &fire, w, &cell, wind_20ft as f32, mo32.m1h, fm10, &lp, 8.0);
                                    let Some(k) = got else {
                                        assert!(
                                            !crowns,
                                            "{method:?} {code} {mo:?} wind {wind_20ft}: no crown fire, {crown:?}"
                                        );
                                        continue;
                                    };
                                    assert!(crowns, "{method:?} {code} {mo:?} wind {wind_20ft}: {k:?} for {crown:?}");
                                    // FARSITE's vertices move at the full crown rate
                                    let want_ros = if farsite == 1
                                        && (method == CrownMethod::ScottReinhardt
                                            || method == CrownMethod::Finney && crown.fire_type == FireType::Crowning)
                                    {
                                        crown.crown_ros_m_per_min.max(rs)
                                    } else {
                                        crown.final_ros_m_per_min.max(rs)
                                    };
                                    let e = (k.ros_m_per_min as f64 - want_ros).abs() / want_ros;
                                    worst = worst.max(e);
                                    assert!(
                                        e < 5e-3,
                                        "{method:?} {code} {mo:?} stand {cbd} wind {wind_20ft} slope {slope}: {:?} ros {} vs {want_ros}",
                                        crown.fire_type, k.ros_m_per_min
                                    );
                                    // Finney's passive crown fire keeps the surface ellipse
                                    let want_lb =
                                        if method == CrownMethod::Finney && crown.fire_type == FireType::Torching {
                                            lb_s
                                        } else {
                                            want_lb.max(lb_s)
                                        };
                                    assert!(
                                        (k.lb as f64 - want_lb).abs() / want_lb < 5e-3,
                                        "{method:?} {code} wind {wind_20ft} slope {slope} farsite {farsite}: lb {} vs {want_lb}",
                                        k.lb
                                    );
                                    let want_init = crown.critical_surface_ros_m_per_min;
                                    assert!(
                                        (k.initiation_ros_m_per_min as f64 - want_init).abs() / want_init < 5e-3,
                                        "{method:?} {code}: initiation {} vs {want_init}",
                                        k.initiation_ros_m_per_min
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
        eprintln!("mirror crown vs behave: max rel. error {worst:.2e}; cases by fire type {types:?}");
        // every fire type that moves a vertex differently is exercised, for both methods
        for t in ["ScottReinhardt Torching", "ScottReinhardt Crowning", "Cruz Torching", "Cruz Crowning"] {
            assert!(types.get(t).copied().unwrap_or(0) >= 10, "{t}: {types:?}");
        }
    }

    /// One vertex step under a canopy against the landscape engine's ground ellipse, with crown
    /// fire on: surface cells, torching and crowning ones, a 20-ft and a midflame wind.
    #[test]
    fn mirror_crown_step_matches_the_landscape_engine() {
        use crate::behave::crown::FireType;
        let mo = moisture([4.0, 5.0, 6.0, 80.0, 90.0]);
        let mut kinds = Vec::new();
        for (fuel, slope, aspect, wind, from, cbh, cbd, midflame, method) in [
            (165u16, 0.0f32, 0.0f32, 10.0, 225.0, 1.0f32, 0.25f32, false, CrownMethod::ScottReinhardt),
            (165, 40.0, 200.0, 5.0, 300.0, 0.5, 0.08, false, CrownMethod::ScottReinhardt),
            (10, 20.0, 90.0, 12.0, 10.0, 2.0, 0.3, false, CrownMethod::ScottReinhardt),
            (165, 0.0, 0.0, 2.0, 90.0, 6.0, 0.1, false, CrownMethod::ScottReinhardt),
            (10, 30.0, 45.0, 8.0, 100.0, 1.0, 0.2, false, CrownMethod::Cruz),
            (165, 0.0, 0.0, 1.5, 180.0, 0.5, 0.15, true, CrownMethod::Cruz),
            (10, 0.0, 0.0, 2.5, 270.0, 1.0, 0.2, true, CrownMethod::ScottReinhardt),
        ] {
            let land = with_canopy(demo_like(fuel, slope, aspect), 60.0, 18.0, cbh, cbd);
            let weather = Weather::constant(wind, from);
            // one set for every model, or (`.fms`) the cell's model with its own moistures,
            // the member's (the default set) wetter
            for per_model in [false, true] {
                let (table, member) = if per_model {
                    let mut t = MoistureTable::uniform(moisture([9.0, 11.0, 12.0, 120.0, 140.0]));
                    t.by_model.insert(fuel, mo);
                    (t, moisture([9.0, 11.0, 12.0, 120.0, 140.0]))
                } else {
                    (MoistureTable::uniform(mo), mo)
                };
                let opt = LandscapeOptions {
                    crown_method: method,
                    wind_is_midflame: midflame,
                    ..LandscapeOptions::default()
                };
                let mut lf = LandscapeFire::new(&land, &weather, &table, opt);
                let origin = Point::new(1100.0, 2080.0);
                let layers = LandscapeLayers::from_landscape(&land, origin, &opt).with_moisture_table(&table);
                assert!(layers.has_crown_fire());
                assert_eq!(layers.fuel_codes[layers.params.fm10_row as usize], 10);
                let (x, y) = (origin.x + 3.0, origin.y + 4.0);
                let index = land.grid.index(x, y).expect("on the landscape");
                let kind = lf.cell_behavior(index, 0.0).and_then(|f| f.behavior.crown).map(|c| c.fire_type);
                if per_model {
                    assert_eq!(kind, *kinds.last().expect("the one-set case ran first"), "fuel {fuel}");
                }
                kinds.push(kind);
                let ge = lf.ellipse_at(x, y, 0.0);
                let grid = FieldGrid::uniform(0.0, wind as f32, ((from + 180.0) as f32).to_radians());
                let mut params = StepParams32::zeroed();
                (params.dt_min, params.lb_max, params.field_nx, params.field_ny, params.field_cell_m) =
                    (1.0, 8.0, 1, 1, 1.0);
                let q = [3.0f32, 4.0];
                for k in 0..16 {
                    let a = k as f64 * std::f64::consts::TAU / 16.0;
                    let chord = [a.cos() as f32 * 2.0, a.sin() as f32 * 2.0];
                    let prev = [q[0] - chord[0] / 2.0, q[1] - chord[1] / 2.0];
                    let next = [q[0] + chord[0] / 2.0, q[1] + chord[1] / 2.0];
                    let m32 = MemberMoisture32::from_pct(&member);
                    let out = landscape_vertex(
                        q,
                        prev,
                        next,
                        0,
                        &Member32::IDENTITY,
                        &params,
                        &grid,
                        None,
                        &layers,
                        &[m32],
                        &[],
                    );
                    let want = ge.spread_rate((next[0] - prev[0]) as f64, (next[1] - prev[1]) as f64);
                    let got = [(out[0] - q[0]) as f64, (out[1] - q[1]) as f64];
                    let err = (got[0] - want.x).hypot(got[1] - want.y) / want.norm().max(1e-3);
                    assert!(err < 5e-3, "fuel {fuel} {kind:?} per model {per_model} k {k}: {got:?} vs {want:?}");
                }
            }
        }
        for t in [FireType::Surface, FireType::Torching, FireType::Crowning] {
            assert!(kinds.contains(&Some(t)), "{t:?} not exercised: {kinds:?}");
        }
    }

    /// Crown fire off (the option, or no canopy layers) packs no stand and no extra fuel row.
    #[test]
    fn crown_fire_off_packs_no_stand() {
        let land = with_canopy(demo_like(165, 0.0, 0.0), 60.0, 18.0, 1.0, 0.25);
        let off = LandscapeOptions { crown_fire: false, ..LandscapeOptions::default() };
        let layers = LandscapeLayers::from_landscape(&land, Point::new(0.0, 0.0), &off);
        assert!(!layers.has_crown_fire());
        assert_eq!(layers.fuel_codes, vec![165]);
        assert!(layers.cells.iter().all(|c| c.cbd_kg_per_m3 == 0.0));
        let mut bare = land.clone();
        bare.has_canopy = false;
        let layers = LandscapeLayers::from_landscape(&bare, Point::new(0.0, 0.0), &LandscapeOptions::default());
        assert!(!layers.has_crown_fire());
        // and with it on, the sheltered WAF, the stand and fuel model 10 are there
        let on = LandscapeLayers::from_landscape(&land, Point::new(0.0, 0.0), &LandscapeOptions::default());
        assert_eq!(on.fuel_codes, vec![165, 10]);
        let c = on.cells[0];
        assert_eq!((c.cbh_m, c.cbd_kg_per_m3), (1.0, 0.25));
        assert!(c.waf < waf::unsheltered(model("165").depth_ft) as f32 && c.crown_waf == c.waf);
    }

    #[test]
    fn non_burnable_and_outside_stand_still() {
        let mut land = demo_like(102, 0.0, 0.0);
        land.fuel_model[0] = 98; // north-west cell: water
        land.fuel_model[1] = 0; // no data
        let opt = LandscapeOptions::default();
        let layers = LandscapeLayers::from_landscape(&land, Point::new(1000.0, 2000.0), &opt);
        assert_eq!(layers.fuel_codes, vec![102]);
        // landscape row 0 (north) is the kernel's last row
        let top = (land.grid.nrows - 1) * land.grid.ncols;
        assert_eq!(layers.cells[top].fuel_row, NO_FUEL);
        assert_eq!(layers.cells[top + 1].fuel_row, NO_FUEL);
        assert_eq!(layers.cells[0].fuel_row, 0);
        assert!((layers.cells[0].waf - waf::unsheltered(1.0) as f32).abs() < 1e-6);
        let mut params = StepParams32::zeroed();
        params.dt_min = 1.0;
        params.lb_max = 8.0;
        params.field_nx = 1;
        params.field_ny = 1;
        params.field_cell_m = 1.0;
        let grid = FieldGrid::uniform(0.0, 5.0, 0.3);
        let mo = MemberMoisture32::from_pct(&moisture([6.0, 7.0, 8.0, 60.0, 90.0]));
        let step = |q: [f32; 2]| {
            landscape_vertex(
                q,
                [q[0], q[1] - 1.0],
                [q[0], q[1] + 1.0],
                0,
                &Member32::IDENTITY,
                &params,
                &grid,
                None,
                &layers,
                &[mo],
                &[],
            )
        };
        // in the water cell (x 0..30, y 150..180 from the corner), outside, and in grass
        assert_eq!(step([10.0, 170.0]), [10.0, 170.0]);
        assert_eq!(step([40.0, 170.0]), [40.0, 170.0]);
        assert_eq!(step([-5.0, 10.0]), [-5.0, 10.0]);
        assert_eq!(step([10.0, 190.0]), [10.0, 190.0]);
        assert_ne!(step([10.0, 10.0]), [10.0, 10.0]);
    }

    #[test]
    fn wetter_members_spread_slower() {
        let row = FuelRow32::from_model(&model("GR2"));
        let dry = fuel_bed(&row, &MemberMoisture32::from_pct(&moisture([4.0, 5.0, 6.0, 40.0, 70.0])));
        let wet = fuel_bed(&row, &MemberMoisture32::from_pct(&moisture([12.0, 13.0, 14.0, 90.0, 120.0])));
        assert!(dry.ros0_ft_per_min > wet.ros0_ft_per_min && wet.ros0_ft_per_min > 0.0);
        let out = fuel_bed(&row, &MemberMoisture32::from_pct(&moisture([16.0, 17.0, 18.0, 200.0, 200.0])));
        assert_eq!(out.ros0_ft_per_min, 0.0, "above the dead extinction moisture (15 %)");
    }
}

#[cfg(test)]
mod moisture_group_tests {
    use super::*;
    use crate::ensemble::kernel::verify::random_landscape_case;

    /// The fuel code of the cell `q` stands in (None off the landscape or where nothing burns).
    fn code_at(layers: &LandscapeLayers, q: [f32; 2]) -> Option<u16> {
        let lp = &layers.params;
        let (fx, fy) =
            (((q[0] - lp.land_x0_m) / lp.land_cell_m).floor(), ((q[1] - lp.land_y0_m) / lp.land_cell_m).floor());
        if !(fx >= 0.0 && fy >= 0.0 && fx < lp.land_nx as f32 && fy < lp.land_ny as f32) {
            return None;
        }
        let row = layers.cells[(fy as u32 * lp.land_nx + fx as u32) as usize].fuel_row;
        (row != NO_FUEL).then(|| layers.fuel_codes[row as usize])
    }

    /// Moisture sets per fuel model: with every member's sets equal to its one set, the step is
    /// the one-set step to the bit; a model's set made too wet to burn stops exactly the vertices
    /// in that model's cells and leaves every other vertex's move as it was.
    #[test]
    fn a_models_moisture_set_reaches_its_cells_only() {
        for seed in [60u64, 62] {
            let c = random_landscape_case(seed, 24, (seed % 3) as u32);
            assert_eq!(c.layers.moisture_groups(), 1);
            let step = |layers: &LandscapeLayers, moisture: &[MemberMoisture32]| {
                let land = LandInput::new((layers, 1), moisture);
                let mut out = Vec::new();
                huygens_step_landscape(&c.batch, &c.members, &c.params, &c.grid, c.noise.as_ref(), &land, &mut out);
                out
            };
            let one = step(&c.layers, &c.moisture);
            let codes = [102u16, 1, 145];
            let grouped = c.layers.clone().with_moisture_groups(&codes);
            assert_eq!(grouped.moisture_groups(), 3);
            let same: Vec<MemberMoisture32> = c.moisture.iter().flat_map(|m| [*m; 3]).collect();
            assert!(one == step(&grouped, &same), "seed {seed}: equal sets, one-set bits");
            // FM1's set (group 1) soaked: above every extinction moisture
            let soaked = MemberMoisture32::from_pct(&crate::behave::surface::FuelMoisture {
                m1h_pct: 300.0,
                m10h_pct: 300.0,
                m100h_pct: 300.0,
                herb_pct: 300.0,
                woody_pct: 300.0,
            });
            let wet: Vec<MemberMoisture32> = c.moisture.iter().flat_map(|m| [*m, soaked, *m]).collect();
            let out = step(&grouped, &wet);
            let (mut in_fm1, mut moved_elsewhere) = (0, 0);
            for v in 0..c.batch.vertices() {
                let q = c.batch.pos[v];
                if code_at(&grouped, q) == Some(1) {
                    in_fm1 += 1;
                    assert_eq!(out[v], q, "seed {seed}, vertex {v} in FM1 moved");
                } else {
                    assert_eq!(out[v], one[v], "seed {seed}, vertex {v} outside FM1 changed");
                    moved_elsewhere += (out[v] != q) as usize;
                }
            }
            assert!(
                in_fm1 > 0 && moved_elsewhere > 0,
                "seed {seed}: {in_fm1} in FM1, {moved_elsewhere} moved elsewhere"
            );
        }
    }
}
