//! Spread rates on a landscape: fuels, terrain, weather and fuel moisture through [`crate::behave`]
//! (Rothermel's surface fire, the WAF, crown fire), turned into the ground ellipse of each cell.
//!
//! Everything depends only on the cell and the weather period, so a cell is evaluated once per
//! period and cached; the fuel beds (what depends on the fuel model and moistures only) are
//! built once per period for the fuel models present. A vertex samples the cell it stands in.
//!
//! Non-burnable ground (codes 91–99, cells without data, barrier cells, the landscape's edge)
//! stops a vertex where its move would enter it ([`SpreadModel::limit_move`]: a walk through the
//! cells the move crosses), so fronts wrap around lakes and stop at fuel breaks.
//!
//! Crown fire (when the landscape has canopy layers): passive or active crown fire spreads at
//! the crown model's final rate, with Rothermel's (1991) crown-fire length-to-breadth ratio
//! 1 + 0.125·U₂₀ (U₂₀ the 20-ft wind in mi/h), capped as the surface ratio is. Spotting and
//! FARSITE's point-ignition acceleration are out of scope: rates are steady-state.

use crate::behave::crown::{CrownMethod, FireType};
use crate::behave::fuel_models::{lookup, Fuel};
use crate::behave::surface::{FuelMoisture, SurfaceOptions};
use crate::behave::units::{ft_per_min_to_m_per_s, m_per_s_to_ft_per_min, m_per_s_to_mi_per_h};
use crate::behave::{Behavior, FireBehavior, Stand, Wind};
use crate::conditioning::ConditionedMoisture;
use crate::fire::ellipse::length_to_breadth;
use crate::fire::ellipse::EllipseParams;
use crate::fire::fronts::SpreadModel;
use crate::fire::place_moisture::PlaceMoisture;
use crate::fire::terrain::{CrownEllipse, GroundEllipse, SlopePlane};
use crate::landscape::{CellLayers, Landscape};
use crate::math::floor_i64;
use crate::math::Point;
use crate::weather::gridded::GriddedWind;
use crate::weather::{MoistureTable, Weather};
use std::collections::{HashMap, HashSet};

/// Options of fire behaviour on a landscape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandscapeOptions {
    /// A wind adjustment factor for every cell; `None`: from each cell's fuel bed depth and
    /// canopy (Albini & Baughman, as BehavePlus and FARSITE).
    pub waf: Option<f64>,
    /// The weather's wind speeds are midflame already (no WAF applied).
    pub wind_is_midflame: bool,
    pub crown_method: CrownMethod,
    /// Foliar moisture of the canopy, % (FARSITE's default 100).
    pub foliar_moisture_pct: f64,
    /// Wind limit and the length-to-breadth cap.
    pub surface: SurfaceOptions,
    /// Crown fire where the landscape has canopy layers.
    pub crown_fire: bool,
    /// The wind the surface length-to-breadth ratio comes from on a slope.
    pub slope_lb: SlopeLb,
    /// The crown fire's rate on slopes and its length-to-breadth ratio.
    pub crown_spread: CrownSpread,
    /// The rule of the computed WAF under a canopy.
    pub canopy_waf: CanopyWaf,
}

/// How a computed wind adjustment factor treats a canopy (without one both are Albini &
/// Baughman's unsheltered WAF from the fuel bed depth).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CanopyWaf {
    /// FARSITE's: sheltered above 5 % cover, crown fill CC/3 · π/4 without the crown ratio (the
    /// default: fronts under canopies compare with FARSITE's; on the LANDFIRE clip of the tests
    /// BehavePlus's rule gave a 25–30 % faster midflame wind under its TL6 stands).
    #[default]
    Farsite,
    /// BehavePlus's: crown fill CC × CR / 3, sheltered from f ≥ 0.05 and 6 ft (as `behave`).
    Behave,
}

/// The crown fire's ellipse: its rate on a slope and its length-to-breadth ratio.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CrownSpread {
    /// FARSITE's (the default, so crown fires compare with FARSITE's): Rothermel's crown rate with
    /// fuel model 10's slope factor vectored with its wind factor (`Mechanix::VecCrown`; 7 % faster
    /// up a 30 % slope at 20 mph than on flat ground), and Anderson's curve (the surface one) at
    /// half the 20-ft wind, vector-summed on a slope with fuel model 10's slope-equivalent wind
    /// (`vectorspd`): 2.78 at a 20-mph wind on flat ground. A vertex whose surface fire lights the
    /// crowns moves with the crown fire at Rothermel's full rate R_CA as FARSITE's vertices do:
    /// with Scott & Reinhardt passive or active (FARSITE's ScottReinhardt mode grows them on the
    /// crown ellipse whatever it calls the fire: on a stand that can only torch its head runs at
    /// R_CA), with Finney where the fire is active (a passive one spreads as the surface fire, in
    /// FARSITE's Finney mode too).
    #[default]
    Farsite,
    /// Behave's: the crown rate on flat ground, Rothermel's (1991) 1 + 0.125 · U20 (mi/h), as
    /// BehavePlus's crown fire size (3.5 at 20 mph), and the method's own rate of a passive fire
    /// (Scott & Reinhardt's R_S + CFB (R_CA − R_S); Finney's surface rate).
    Behave,
}

/// Which wind gives the surface fire's length-to-breadth ratio on a slope (on flat ground both
/// are BehavePlus's effective wind).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SlopeLb {
    /// FARSITE's: the vector sum of the midflame wind and the slope's equivalent wind (the wind
    /// whose wind factor equals the slope factor), as FARSITE feeds its ellipse (the default:
    /// fronts on slopes compare with FARSITE's).
    #[default]
    Farsite,
    /// BehavePlus's effective wind of the combined wind and slope factors (narrower on slopes).
    Behave,
}

impl Default for LandscapeOptions {
    fn default() -> Self {
        Self {
            waf: None,
            wind_is_midflame: false,
            crown_method: CrownMethod::default(),
            foliar_moisture_pct: 100.0,
            surface: SurfaceOptions::default(),
            crown_fire: true,
            slope_lb: SlopeLb::default(),
            crown_spread: CrownSpread::default(),
            canopy_waf: CanopyWaf::default(),
        }
    }
}

/// The fire behaviour of one cell in one weather period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellFire {
    pub behavior: Behavior,
    /// The 20-ft wind used, m/s (with a midflame wind and a stand, the midflame wind back
    /// through the stand's WAF, as the crown fire takes it).
    pub wind_20ft_m_per_s: f64,
    /// The surface fire's length-to-breadth ratio ([`SlopeLb`]).
    pub surface_lb: f64,
    /// The crown fire's length-to-breadth ratio ([`CrownSpread`]; at least the surface one).
    pub crown_lb: f64,
}

/// A landscape, its weather and moistures as a [`SpreadModel`].
pub struct LandscapeFire<'a> {
    pub land: &'a Landscape,
    pub weather: &'a Weather,
    pub moisture: &'a MoistureTable,
    /// Winds on grids (WindNinja), in place of the weather's wind where they cover a cell.
    pub gridded: Option<&'a GriddedWind>,
    /// Winds from fields (the monitoring loop's true, fused or historical wind), in place of
    /// the weather's and the grids' everywhere.
    field_wind: Option<FieldWind>,
    pub opt: LandscapeOptions,
    /// Cells that barriers make non-burnable.
    blocked: HashSet<usize>,
    /// Fuel code → its model, for the codes present.
    fuels: HashMap<u16, Option<Fuel>>,
    /// The weather period the beds and the cache are for (`usize::MAX`: none yet), and the
    /// gridded-wind period.
    period: usize,
    wind_period: usize,
    /// The fuel beds of this period by (fuel code, moisture site class, place zone; each 0
    /// unless moistures are conditioned, or vary by place).
    beds: HashMap<(u16, u32, u8), FireBehavior>,
    /// Dead moistures conditioned through the weather, how often they are taken anew (min;
    /// each slot takes them at its middle) and the factor on them (1; a moisture forecast's
    /// bias in the monitoring loop), with the slot the beds are for.
    conditioned: Option<(&'a ConditionedMoisture, f64, f64)>,
    /// With [`LandscapeFire::with_conditioned_moisture_at`]: the one time they are taken at.
    conditioned_at_min: Option<f64>,
    moisture_slot: usize,
    /// Moistures × a factor by place (the monitoring loop's truth; None: as given everywhere).
    place: Option<std::sync::Arc<PlaceMoisture>>,
    /// Per cell: can it burn (its fuel model, barriers). Asked for every cell a move crosses,
    /// so it is a table, not two hash lookups.
    burnable_cells: Vec<bool>,
    cache: BehaviourCache,
}

/// A multiply-rotate hasher for [`LayersKey`] (the std hasher resists crafted keys, which a
/// landscape cannot send, at several times the cost of the lookup it serves).
#[derive(Debug, Default, Clone, Copy)]
struct KeyHasher(u64);

impl std::hash::Hasher for KeyHasher {
    // (LayersKey writes u64 words only; bytes are taken one by one for completeness)
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

/// What a cell's behaviour depends on besides the weather: its layers, elevation aside (the
/// float layers by their bits, so that equal keys are equal inputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct LayersKey {
    fuel_model: u16,
    /// The cell's moisture site class when moistures are conditioned (0 otherwise).
    site: u32,
    /// The cell's place zone when moistures vary by place (0 otherwise).
    zone: u8,
    bits: [u32; 6],
}

impl std::hash::Hash for LayersKey {
    // four words, not a length and 24 bytes one by one (asked once per new cell a vertex meets)
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        let b = &self.bits;
        h.write_u64(self.fuel_model as u64 | (self.site as u64) << 16 | (self.zone as u64) << 48);
        h.write_u64((b[0] as u64) << 32 | b[1] as u64);
        h.write_u64((b[2] as u64) << 32 | b[3] as u64);
        h.write_u64((b[4] as u64) << 32 | b[5] as u64);
    }
}

impl LayersKey {
    fn of(c: &CellLayers, site: u32, zone: u8) -> Self {
        LayersKey {
            fuel_model: c.fuel_model,
            site,
            zone,
            bits: [
                c.slope_pct.to_bits(),
                c.aspect_deg.to_bits(),
                c.canopy_cover_pct.to_bits(),
                c.canopy_height_m.to_bits(),
                c.canopy_base_height_m.to_bits(),
                c.canopy_bulk_density_kg_per_m3.to_bits(),
            ],
        }
    }
}

/// The behaviours evaluated in this weather period: one entry per evaluation, found by cell
/// (a dense slot per cell: the vertices ask many times per step, and a hash lookup each cost
/// more than the answer) and, while the wind is the same everywhere, by layers (cells with the
/// same layers burn alike, and on real landscapes many share them: a flat stand of one fuel
/// model is one evaluation, not thousands).
///
/// The entries sit in one table and the maps hold their indices: a hash table of whole entries
/// (about 300 bytes each) touched a new page for most of its inserts, and its page faults were
/// a tenth of a short run. The slots are zeroed-means-unasked, so a run maps the pages of the
/// rows its fire reaches, not the whole landscape's.
#[derive(Debug, Clone, Default)]
struct BehaviourCache {
    entries: Vec<(CellFire, GroundEllipse)>,
    /// Per cell: 0 not asked yet, [`Self::STILL`] cannot burn, else the entry's index + 1.
    slot: Vec<u32>,
    /// The cells whose slot is set, so that a new period clears only those.
    filled: Vec<usize>,
    by_layers: HashMap<LayersKey, u32, std::hash::BuildHasherDefault<KeyHasher>>,
}

/// What a cell's slot says.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    Unasked,
    Still,
    Entry(usize),
}

impl BehaviourCache {
    const STILL: u32 = u32::MAX;

    fn new(cells: usize) -> Self {
        BehaviourCache { slot: vec![0; cells], ..Default::default() }
    }

    fn slot(&self, index: usize) -> Slot {
        match self.slot.get(index) {
            None | Some(0) => Slot::Unasked,
            Some(&Self::STILL) => Slot::Still,
            Some(&k) => Slot::Entry(k as usize - 1),
        }
    }

    /// Remember what cell `index` is (a cell past the table is simply not remembered).
    fn set_slot(&mut self, index: usize, entry: Option<usize>) {
        // a landscape has far fewer than u32::MAX cells (the readers refuse larger ones)
        let code = match entry {
            Some(k) if k + 1 < Self::STILL as usize => k as u32 + 1,
            Some(_) => return,
            None => Self::STILL,
        };
        if let Some(s) = self.slot.get_mut(index) {
            if *s == 0 {
                self.filled.push(index);
            }
            *s = code;
        }
    }

    fn push(&mut self, e: (CellFire, GroundEllipse)) -> usize {
        self.entries.push(e);
        self.entries.len() - 1
    }

    fn clear(&mut self) {
        for &i in &self.filled {
            self.slot[i] = 0;
        }
        self.filled.clear();
        self.entries.clear();
        self.by_layers.clear();
    }
}

/// Wind from fields given in a frame of their own (the loop's: metres from the landscape's
/// south-west corner), as a landscape's weather: the speed at the weather's height (20 ft or
/// midflame, as [`LandscapeOptions::wind_is_midflame`] says) and the direction the wind blows
/// toward (radians clockwise from north, the fields' convention).
#[derive(Debug, Clone)]
pub struct FieldWind {
    pub speed_m_per_s: std::sync::Arc<dyn crate::field::Field>,
    pub toward_rad: std::sync::Arc<dyn crate::field::Field>,
    /// Where the fields' (0, 0) lies in the landscape's CRS.
    pub origin: Point,
}

impl FieldWind {
    /// (speed m/s, FROM direction in degrees clockwise from north) at a point of the landscape.
    pub fn at(&self, x_m: f64, y_m: f64, t_min: f64) -> (f64, f64) {
        let (x, y) = (x_m - self.origin.x, y_m - self.origin.y);
        let u = self.speed_m_per_s.value(x, y, t_min);
        let toward = self.toward_rad.value(x, y, t_min);
        let speed = if u.is_finite() && u > 0.0 { u } else { 0.0 };
        let from_deg = if toward.is_finite() { (toward.to_degrees() + 180.0).rem_euclid(360.0) } else { 0.0 };
        (speed, from_deg)
    }
}

/// A fire that does not spread (non-burnable ground, outside the landscape).
pub(crate) const STILL: GroundEllipse = GroundEllipse {
    ellipse: EllipseParams { a: 0.0, b: 0.0, c: 0.0 },
    heading: (0.0, 1.0),
    plane: SlopePlane::FLAT,
    crown: None,
};

/// Rothermel's (1991) crown fire length-to-breadth ratio from the 20-ft wind.
pub fn crown_length_to_breadth(wind_20ft_m_per_s: f64, lb_max: f64) -> f64 {
    (1.0 + 0.125 * m_per_s_to_mi_per_h(wind_20ft_m_per_s.max(0.0))).clamp(1.0, lb_max.max(1.0))
}

impl<'a> LandscapeFire<'a> {
    pub fn new(land: &'a Landscape, weather: &'a Weather, moisture: &'a MoistureTable, opt: LandscapeOptions) -> Self {
        // the distinct codes first: a hash lookup per cell cost more than the rest of the setup
        let mut seen = vec![false; 1 << 16];
        let mut fuels = HashMap::new();
        for &code in &land.fuel_model {
            if !std::mem::replace(&mut seen[code as usize], true) {
                fuels.insert(code, if code == 0 { None } else { lookup(&code.to_string()) });
            }
        }
        Self {
            land,
            weather,
            moisture,
            gridded: None,
            field_wind: None,
            opt,
            blocked: HashSet::new(),
            fuels,
            period: usize::MAX,
            wind_period: usize::MAX,
            beds: HashMap::new(),
            conditioned: None,
            conditioned_at_min: None,
            moisture_slot: usize::MAX,
            place: None,
            burnable_cells: Vec::new(),
            cache: BehaviourCache::new(land.fuel_model.len()),
        }
        .with_burnable_cells()
    }

    /// Fill the table of burnable cells from the fuel models and barriers.
    fn with_burnable_cells(mut self) -> Self {
        self.refresh_burnable_cells();
        self
    }

    fn refresh_burnable_cells(&mut self) {
        let mut by_code = vec![false; 1 << 16];
        for (&code, fuel) in &self.fuels {
            by_code[code as usize] = matches!(fuel, Some(Fuel::Burnable(_)));
        }
        let mut cells: Vec<bool> = self.land.fuel_model.iter().map(|&code| by_code[code as usize]).collect();
        for &i in &self.blocked {
            if let Some(c) = cells.get_mut(i) {
                *c = false;
            }
        }
        self.burnable_cells = cells;
    }

    /// Custom fuel models (a scenario file's), for the codes of the landscape they number; they
    /// take the place of a standard model of the same number.
    pub fn with_custom_models(mut self, models: &[crate::behave::fuel_models::FuelModel]) -> Self {
        for m in models {
            if self.fuels.contains_key(&m.number) {
                self.fuels.insert(m.number, Some(Fuel::Burnable(m.clone())));
            }
        }
        self.period = usize::MAX;
        self.refresh_burnable_cells();
        self
    }

    /// Take the dead moistures from `conditioned`, anew every `every_min` minutes (the value at
    /// each slot's middle); the live ones stay the table's.
    pub fn with_conditioned_moisture(self, conditioned: &'a ConditionedMoisture, every_min: f64) -> Self {
        self.with_scaled_conditioned_moisture(conditioned, every_min, 1.0)
    }

    /// The same with the conditioned dead moistures × `dead_factor` (a forecast of them that is
    /// biased by that factor: the estimates' model in the monitoring loop).
    pub fn with_scaled_conditioned_moisture(
        mut self,
        conditioned: &'a ConditionedMoisture,
        every_min: f64,
        dead_factor: f64,
    ) -> Self {
        self.conditioned = Some((conditioned, every_min.max(1e-3), dead_factor));
        self.period = usize::MAX;
        self
    }

    /// Take the dead moistures from `conditioned` as they are at `at_min` (minutes since the
    /// start), whatever time the fire is asked about: FlamMap's fuel moisture conditioning, the
    /// moistures at the end of its conditioning period.
    pub fn with_conditioned_moisture_at(mut self, conditioned: &'a ConditionedMoisture, at_min: f64) -> Self {
        self.conditioned = Some((conditioned, f64::INFINITY, 1.0));
        self.conditioned_at_min = Some(at_min);
        self.period = usize::MAX;
        self
    }

    /// Take every cell's moistures × its place factor (dead and live alike).
    pub fn with_place_moisture(mut self, place: std::sync::Arc<PlaceMoisture>) -> Self {
        self.place = Some(place);
        self.period = usize::MAX;
        self
    }

    /// Use winds on grids where they cover a cell.
    pub fn with_gridded_wind(mut self, gridded: &'a GriddedWind) -> Self {
        self.gridded = Some(gridded);
        self.period = usize::MAX;
        self
    }

    /// Take the wind from fields from now on (the cached cells are evaluated again).
    pub fn set_field_wind(&mut self, wind: FieldWind) {
        self.field_wind = Some(wind);
        self.cache.clear();
    }

    /// Make these cells non-burnable (barriers).
    pub fn block_cells(&mut self, cells: impl IntoIterator<Item = usize>) {
        self.blocked.extend(cells);
        self.refresh_burnable_cells();
        self.cache.clear();
    }

    /// True when fuel code `code` is a burnable model.
    pub fn fuel_burnable(&self, code: u16) -> bool {
        matches!(self.fuels.get(&code), Some(Some(Fuel::Burnable(_))))
    }

    /// True when cell `index` can burn (a burnable fuel model, not behind a barrier).
    pub fn burnable(&self, index: usize) -> bool {
        self.burnable_cells.get(index).copied().unwrap_or(false)
    }

    /// Build the fuel beds for the period in force at `t_min` (once per period).
    fn enter_period(&mut self, t_min: f64) {
        let p = self.weather.period_index(t_min);
        let q = self.gridded.map_or(0, |g| g.period_index(t_min));
        if q != self.wind_period {
            self.wind_period = q;
            self.cache.clear();
        }
        let slot = self.conditioned.map_or(0, |(_, every, _)| (t_min.max(0.0) / every).floor() as usize);
        if p == self.period && slot == self.moisture_slot {
            return;
        }
        self.period = p;
        self.moisture_slot = slot;
        self.cache.clear();
        self.beds.clear();
        if self.conditioned.is_some() || self.place.is_some() {
            return; // beds by (code, site, zone), made as cells ask (`bed_for`)
        }
        let period_moisture = self.weather.periods.get(p).and_then(|w| w.moisture);
        let codes: Vec<u16> = self.fuels.keys().copied().collect();
        for code in codes {
            let m = period_moisture.unwrap_or_else(|| self.moisture.for_model(code));
            if let Some(fb) = self.new_bed(code, m) {
                self.beds.insert((code, 0, 0), fb);
            }
        }
    }

    /// The fuel bed of fuel `code` at moistures `m`, if it burns.
    fn new_bed(&self, code: u16, m: FuelMoisture) -> Option<FireBehavior> {
        let Some(Some(fuel @ Fuel::Burnable(_))) = self.fuels.get(&code) else { return None };
        let mut fb = FireBehavior::new(fuel, m, None, self.opt.crown_method, self.opt.surface);
        fb.crown_rate_on_slope = self.opt.crown_spread == CrownSpread::Farsite;
        if self.opt.crown_fire && self.land.has_canopy {
            fb = fb.with_crown_bed();
        }
        Some(fb)
    }

    /// The moisture site class of cell `index` (0 unless moistures are conditioned).
    fn site_of(&self, index: usize) -> u32 {
        self.conditioned.map_or(0, |(c, _, _)| c.site_of(index))
    }

    /// The place zone of cell `index` (0 unless moistures vary by place).
    fn zone_of(&self, index: usize) -> u8 {
        self.place.as_ref().map_or(0, |p| p.zone_of(index))
    }

    /// Make the bed cell `index` burns in this period, where moistures are conditioned or vary
    /// by place (the beds of the period otherwise are all made on entering it).
    fn bed_for(&mut self, index: usize) {
        if self.conditioned.is_none() && self.place.is_none() {
            return;
        }
        let code = self.land.fuel_model[index];
        let (site, zone) = (self.site_of(index), self.zone_of(index));
        if self.beds.contains_key(&(code, site, zone)) {
            return;
        }
        let base = self
            .weather
            .periods
            .get(self.period)
            .and_then(|w| w.moisture)
            .unwrap_or_else(|| self.moisture.for_model(code));
        let mut m = match self.conditioned {
            None => base,
            Some((c, every, dead_factor)) => {
                let t_mid = self.conditioned_at_min.unwrap_or((self.moisture_slot as f64 + 0.5) * every);
                let mut m = c.moisture(base, code, site, t_mid);
                // (× 1 leaves the conditioned values exactly as they are)
                for v in [&mut m.m1h_pct, &mut m.m10h_pct, &mut m.m100h_pct] {
                    *v *= dead_factor;
                }
                m
            }
        };
        if let Some(p) = &self.place {
            let f = p.factor_of_zone(zone);
            for v in [&mut m.m1h_pct, &mut m.m10h_pct, &mut m.m100h_pct, &mut m.herb_pct, &mut m.woody_pct] {
                *v *= f;
            }
        }
        if let Some(fb) = self.new_bed(code, m) {
            self.beds.insert((code, site, zone), fb);
        }
    }

    /// The canopy over a cell, where it shelters the surface fuel from the wind (cover and
    /// height given): whether or not crown fire is on, as FARSITE and FlamMap shelter it.
    fn canopy(&self, c: &CellLayers) -> Option<Stand> {
        let ok = |v: f32| v.is_finite() && v > 0.0;
        (self.land.has_canopy && ok(c.canopy_cover_pct) && ok(c.canopy_height_m)).then(|| Stand {
            canopy_cover_pct: c.canopy_cover_pct as f64,
            canopy_height_m: c.canopy_height_m as f64,
            canopy_base_height_m: if c.canopy_base_height_m.is_finite() {
                c.canopy_base_height_m.max(0.0) as f64
            } else {
                0.0
            },
            canopy_bulk_density_kg_per_m3: if ok(c.canopy_bulk_density_kg_per_m3) {
                c.canopy_bulk_density_kg_per_m3 as f64
            } else {
                0.0
            },
            foliar_moisture_pct: self.opt.foliar_moisture_pct,
        })
    }

    /// The WAF of fuel `fb` under `canopy` by the options' rule ([`CanopyWaf`]).
    fn computed_waf(&self, fb: &FireBehavior, canopy: Option<&Stand>) -> f64 {
        match self.opt.canopy_waf {
            CanopyWaf::Farsite => fb.farsite_waf_in(canopy),
            CanopyWaf::Behave => fb.waf_in(canopy),
        }
    }

    /// The stand of a cell, when crown fire applies there (crown fire on, a canopy with fuel).
    fn stand(&self, canopy: Option<&Stand>) -> Option<Stand> {
        canopy.filter(|s| self.opt.crown_fire && s.canopy_bulk_density_kg_per_m3 > 0.0).copied()
    }

    /// Full fire behaviour of cell `index` at `t_min` (`None` where it cannot burn).
    pub fn cell_behavior(&mut self, index: usize, t_min: f64) -> Option<CellFire> {
        self.enter_period(t_min);
        if !self.uniform_wind() {
            // winds from fields or grids: evaluated at this time, as asked
            if !self.burnable(index) {
                return None;
            }
            self.bed_for(index);
            return self.evaluate_cell(index, &self.land.cell(index), t_min);
        }
        self.entry_in_period(index, t_min).map(|k| self.cache.entries[k].0)
    }

    /// The wind is one value for the whole landscape unless fields or grids give it.
    fn uniform_wind(&self) -> bool {
        self.field_wind.is_none() && self.gridded.is_none()
    }

    /// The cache entry of cell `index` (`None` where it cannot burn), once the period is
    /// entered: its slot, else the entry of a cell with the same layers (while the wind is
    /// uniform), else a new evaluation; the cell's slot is set.
    fn entry_in_period(&mut self, index: usize, t_min: f64) -> Option<usize> {
        match self.cache.slot(index) {
            Slot::Entry(k) => return Some(k),
            Slot::Still => return None,
            Slot::Unasked => {}
        }
        let entry = self.new_entry(index, t_min);
        self.cache.set_slot(index, entry);
        entry
    }

    fn new_entry(&mut self, index: usize, t_min: f64) -> Option<usize> {
        if !self.burnable(index) {
            return None;
        }
        let c = self.land.cell(index);
        let uniform_wind = self.uniform_wind();
        let key = LayersKey::of(&c, self.site_of(index), self.zone_of(index));
        if uniform_wind {
            if let Some(&k) = self.cache.by_layers.get(&key) {
                return Some(k as usize);
            }
        }
        self.bed_for(index);
        let f = self.evaluate_cell(index, &c, t_min)?;
        let k = self.cache.push((f, self.ground_ellipse(&f, &c)));
        if uniform_wind && k < u32::MAX as usize {
            self.cache.by_layers.insert(key, k as u32);
        }
        Some(k)
    }

    /// [`Self::cell_behavior`] without the caches.
    fn evaluate_cell(&self, index: usize, c: &CellLayers, t_min: f64) -> Option<CellFire> {
        let fb = self.beds.get(&(c.fuel_model, self.site_of(index), self.zone_of(index)))?;
        let w = self.weather.periods.get(self.period)?;
        let (x, y) = {
            let (col, row) = self.land.grid.col_row(index);
            self.land.grid.centre(col, row)
        };
        let (speed, from_deg) = match &self.field_wind {
            Some(f) => f.at(x, y, t_min),
            None => self.gridded.and_then(|g| g.wind_at(x, y, t_min)).unwrap_or((w.wind_20ft_m_per_s, w.wind_from_deg)),
        };
        let canopy = self.canopy(c);
        let stand = self.stand(canopy.as_ref());
        let slope = if c.slope_pct.is_finite() { c.slope_pct.max(0.0) as f64 } else { 0.0 };
        let aspect = if c.aspect_deg.is_finite() { c.aspect_deg as f64 } else { 0.0 };
        let wind = if self.opt.wind_is_midflame {
            // a stand's crown fire takes the 20-ft wind behind the midflame one, through the
            // WAF of the options' rule (`evaluate_in_stand` would assume BehavePlus's)
            match stand.as_ref().map(|s| self.computed_waf(fb, Some(s))) {
                Some(waf) if waf > 0.0 => Wind::TwentyFoot { speed_m_per_s: speed / waf, waf },
                _ => Wind::Midflame { speed_m_per_s: speed },
            }
        } else {
            let waf = self.opt.waf.unwrap_or_else(|| self.computed_waf(fb, canopy.as_ref()));
            Wind::TwentyFoot { speed_m_per_s: speed, waf }
        };
        let b = fb.evaluate_in_stand(stand.as_ref(), wind, from_deg, slope, aspect);
        let surface_lb = match self.opt.slope_lb {
            SlopeLb::Farsite if slope > 0.0 => {
                let bed = &fb.surface_bed;
                let u_mid = m_per_s_to_ft_per_min(b.wind_midflame_m_per_s.max(0.0));
                let u_slope = bed.wind_for_factor(bed.slope_factor(slope / 100.0));
                // wind toward (from + 180) and upslope (aspect + 180) are θ = from − aspect apart
                let theta = (from_deg - aspect).to_radians();
                let sum = (u_mid * u_mid + u_slope * u_slope + 2.0 * u_mid * u_slope * theta.cos()).max(0.0).sqrt();
                length_to_breadth(ft_per_min_to_m_per_s(sum), self.opt.surface.lb_max)
            }
            _ => b.surface.length_to_breadth,
        };
        // with a midflame wind, the crown fire's 20-ft wind is the midflame wind back through the
        // stand's WAF (as `evaluate_in_stand` takes it for the crown rate); its ratio uses it too
        let wind_20ft_m_per_s = match (&stand, self.opt.wind_is_midflame) {
            (Some(s), true) => {
                let waf = self.computed_waf(fb, Some(s));
                if waf > 0.0 {
                    speed / waf
                } else {
                    0.0
                }
            }
            _ => speed,
        };
        let lb_max = self.opt.surface.lb_max;
        let crown_lb = match self.opt.crown_spread {
            CrownSpread::Behave => crown_length_to_breadth(wind_20ft_m_per_s, lb_max),
            CrownSpread::Farsite => {
                let u = m_per_s_to_ft_per_min(0.5 * wind_20ft_m_per_s.max(0.0));
                let u_slope = match fb.fm10_bed() {
                    Some(b10) if slope > 0.0 => b10.wind_for_factor(b10.slope_factor(slope / 100.0)),
                    _ => 0.0,
                };
                let theta = (from_deg - aspect).to_radians();
                let sum = (u * u + u_slope * u_slope + 2.0 * u * u_slope * theta.cos()).max(0.0).sqrt();
                length_to_breadth(ft_per_min_to_m_per_s(sum), lb_max)
            }
        }
        .max(surface_lb);
        Some(CellFire { behavior: b, wind_20ft_m_per_s, surface_lb, crown_lb })
    }

    /// The ground ellipse of a behaviour: the surface head and ratio, and where the head fire is
    /// a passive or active crown fire, the crown fire's rate and ratio beside it, taken by the
    /// vertices whose surface fire is fast enough to light the crowns ([`CrownEllipse`]).
    pub fn ground_ellipse(&self, f: &CellFire, cell: &CellLayers) -> GroundEllipse {
        self.ground_ellipse_with(f, cell, self.opt.crown_spread == CrownSpread::Farsite)
    }

    /// [`Self::ground_ellipse`] with the crown fire at the method's own rate (its passive rate,
    /// as FlamMap reports a cell's head fire), not at the rate FARSITE moves a crowning vertex.
    pub fn method_ground_ellipse(&self, f: &CellFire, cell: &CellLayers) -> GroundEllipse {
        self.ground_ellipse_with(f, cell, false)
    }

    /// The ground ellipse; `farsite_vertices`: a crowning vertex moves at Rothermel's full crown
    /// rate, passive or active ([`CrownSpread::Farsite`]).
    fn ground_ellipse_with(&self, f: &CellFire, cell: &CellLayers, farsite_vertices: bool) -> GroundEllipse {
        let b = &f.behavior;
        let s = &b.surface;
        let ros = s.ros_head_m_per_min;
        if !(ros > 0.0) || !ros.is_finite() {
            return STILL;
        }
        let crown = match b.crown {
            Some(c) if matches!(c.fire_type, FireType::Torching | FireType::Crowning) => {
                let (head, lb) = match (self.opt.crown_method, c.fire_type) {
                    // Finney's passive crown fire spreads as the surface fire does (FARSITE, FlamMap)
                    (CrownMethod::Finney, FireType::Torching) => (ros, f.surface_lb),
                    // FARSITE moves its other crowning vertices at the full crown rate
                    (CrownMethod::ScottReinhardt | CrownMethod::Finney, _) if farsite_vertices => {
                        (c.crown_ros_m_per_min, f.crown_lb)
                    }
                    _ => (c.final_ros_m_per_min, f.crown_lb),
                };
                Some(CrownEllipse {
                    ellipse: EllipseParams::from_head_and_lb(head.max(ros), lb),
                    initiation_ros_m_per_min: c.critical_surface_ros_m_per_min,
                })
            }
            _ => None,
        };
        let slope = if cell.slope_pct.is_finite() { cell.slope_pct as f64 } else { 0.0 };
        let aspect = if cell.aspect_deg.is_finite() { cell.aspect_deg as f64 } else { 0.0 };
        GroundEllipse {
            ellipse: EllipseParams::from_head_and_lb(ros, f.surface_lb),
            heading: s.direction_max_spread_deg.to_radians().sin_cos(),
            plane: SlopePlane::new(slope, aspect),
            crown,
        }
    }

    fn passable(&self, col: i64, row: i64) -> bool {
        let g = &self.land.grid;
        if col < 0 || row < 0 || col >= g.ncols as i64 || row >= g.nrows as i64 {
            return false;
        }
        self.burnable(row as usize * g.ncols + col as usize)
    }
}

impl SpreadModel for LandscapeFire<'_> {
    fn ellipse_at(&mut self, x_m: f64, y_m: f64, t_min: f64) -> GroundEllipse {
        self.enter_period(t_min);
        let Some(index) = self.land.grid.index(x_m, y_m) else {
            return STILL;
        };
        match self.entry_in_period(index, t_min) {
            Some(k) => self.cache.entries[k].1,
            None => STILL,
        }
    }

    /// Walk the cells the move crosses (Amanatides & Woo); stop just before the first one that
    /// cannot burn.
    fn limit_move(&self, from: Point, to: Point) -> Point {
        let g = &self.land.grid;
        let u = |p: Point| ((p.x - g.x_min_m) / g.cell_m, (g.y_max_m() - p.y) / g.cell_m);
        let (u0, v0) = u(from);
        let (u1, v1) = u(to);
        if !(u0.is_finite() && v0.is_finite() && u1.is_finite() && v1.is_finite()) {
            return from;
        }
        let (mut c, mut r) = (floor_i64(u0), floor_i64(v0));
        let (c1, r1) = (floor_i64(u1), floor_i64(v1));
        if (c, r) == (c1, r1) {
            return to;
        }
        let (du, dv) = (u1 - u0, v1 - v0);
        let next = |x0: f64, d: f64, cell: i64| -> (f64, f64) {
            if d > 0.0 {
                (((cell + 1) as f64 - x0) / d, 1.0 / d)
            } else if d < 0.0 {
                ((cell as f64 - x0) / d, -1.0 / d)
            } else {
                (f64::INFINITY, f64::INFINITY)
            }
        };
        let (mut t_c, dt_c) = next(u0, du, c);
        let (mut t_r, dt_r) = next(v0, dv, r);
        let len = (to - from).norm();
        // a vertex stops 1 mm short of non-burnable ground
        let back = if len > 0.0 { 1e-3 / len } else { 0.0 };
        let cells = (c1 - c).unsigned_abs() + (r1 - r).unsigned_abs();
        for _ in 0..cells.min(1 << 20) {
            let t = if t_c < t_r {
                c += du.signum() as i64;
                let t = t_c;
                t_c += dt_c;
                t
            } else {
                r += dv.signum() as i64;
                let t = t_r;
                t_r += dt_r;
                t
            };
            if t >= 1.0 {
                return to;
            }
            if !self.passable(c, r) {
                return from + (to - from) * (t - back).max(0.0);
            }
            if (c, r) == (c1, r1) {
                return to;
            }
        }
        to
    }
}

/// The next time after `t_min` at which the weather or the gridded wind changes (a step must
/// end there: the cells' behaviour changes).
pub fn next_weather_change_min(weather: &Weather, gridded: Option<&GriddedWind>, t_min: f64) -> Option<f64> {
    earliest(weather.next_change_min(t_min), gridded.and_then(|g| g.next_change_min(t_min)))
}

/// The end of the conditioned-moisture slot (of `every_min`) that holds `t_min`.
pub fn moisture_slot_end(every_min: f64, t_min: f64) -> f64 {
    ((t_min.max(0.0) / every_min).floor() + 1.0) * every_min
}

/// The earlier of two times that may not come.
pub fn earliest(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::behave::surface::FuelMoisture;
    use crate::landscape::LandscapeGrid;
    use crate::math::pt;

    /// The FARSITE comparison's moistures: 6/7/8 % dead, 60 % herbaceous, 90 % woody.
    pub(crate) fn moisture() -> MoistureTable {
        MoistureTable::uniform(FuelMoisture {
            m1h_pct: 6.0,
            m10h_pct: 7.0,
            m100h_pct: 8.0,
            herb_pct: 60.0,
            woody_pct: 90.0,
        })
    }

    fn grid() -> LandscapeGrid {
        LandscapeGrid { ncols: 10, nrows: 10, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 }
    }

    /// A canopy shelters the surface wind wherever it has a cover and a height: with crown fire
    /// off, and where its bulk density is 0 (no crown fuel), the midflame wind is the sheltered
    /// one, as FARSITE and FlamMap compute it; without canopy layers it is the unsheltered one.
    #[test]
    fn a_canopy_shelters_the_wind_whether_or_not_it_can_crown() {
        let mut land = Landscape::uniform(grid(), 165, 0.0, 0.0);
        land.has_canopy = true;
        land.canopy_cover_pct.fill(60.0);
        land.canopy_height_m.fill(20.0);
        land.canopy_base_height_m.fill(4.0);
        let weather = Weather::constant(8.0, 180.0);
        let m = moisture();
        let midflame = |land: &Landscape, crown_fire: bool| {
            let opt = LandscapeOptions { crown_fire, ..Default::default() };
            let mut f = LandscapeFire::new(land, &weather, &m, opt);
            f.cell_behavior(55, 0.0).unwrap().behavior.wind_midflame_m_per_s
        };
        let depth_ft = match lookup("165") {
            Some(Fuel::Burnable(fm)) => fm.depth_ft,
            _ => panic!("TU5 is built in"),
        };
        // FARSITE's sheltered rule (the landscapes' default, `CanopyWaf::Farsite`)
        let sheltered = 8.0 * crate::behave::waf::farsite_wind_adjustment_factor(depth_ft, 60.0, 20.0);
        let unsheltered = 8.0 * crate::behave::waf::unsheltered(depth_ft);
        assert!(sheltered < 0.8 * unsheltered, "{sheltered} vs {unsheltered}");
        // no crown fuel (CBD 0), crown fire on or off
        for crown_fire in [true, false] {
            let got = midflame(&land, crown_fire);
            assert!((got - sheltered).abs() < 1e-9, "CBD 0, crown {crown_fire}: {got} vs {sheltered}");
        }
        // crown fuel, crown fire off
        land.canopy_bulk_density_kg_per_m3.fill(0.15);
        let got = midflame(&land, false);
        assert!((got - sheltered).abs() < 1e-9, "crown off: {got} vs {sheltered}");
        // no canopy layers at all
        land.has_canopy = false;
        let got = midflame(&land, true);
        assert!((got - unsheltered).abs() < 1e-9, "no canopy: {got} vs {unsheltered}");
    }

    #[test]
    fn rates_match_behave_on_flat_ground() {
        let land = Landscape::uniform(grid(), 102, 0.0, 0.0);
        let weather = Weather::constant(4.5, 180.0);
        let m = moisture();
        let opt = LandscapeOptions { waf: Some(0.4), ..Default::default() };
        let mut f = LandscapeFire::new(&land, &weather, &m, opt);
        let g = f.ellipse_at(150.0, 150.0, 0.0);
        let Some(Fuel::Burnable(gr2)) = lookup("GR2") else { panic!() };
        let fb = FireBehavior::new(&Fuel::Burnable(gr2), m.default, None, CrownMethod::default(), opt.surface);
        let b = fb.evaluate(Wind::TwentyFoot { speed_m_per_s: 4.5, waf: 0.4 }, 180.0, 0.0, 0.0);
        // wind from the south: the head goes north at the BehavePlus rate
        assert!((g.ellipse.b + g.ellipse.c - b.surface.ros_head_m_per_min).abs() < 1e-9);
        assert!((g.heading.1 - 1.0).abs() < 1e-9, "{:?}", g.heading);
        let head = g.spread_rate(-1.0, 0.0);
        assert!((head.y - b.surface.ros_head_m_per_min).abs() < 1e-9);
    }

    /// The caches (by cell, by layers) give what an evaluation of each cell without them
    /// gives, on the demo landscape (hills, a lake, canopy, a fuel mosaic) and across a
    /// weather change; with winds from fields the layer cache is not used (the wind varies
    /// from cell to cell).
    #[test]
    fn caches_give_the_uncached_behaviour() {
        let land = Landscape::demo();
        let weather = Weather::constant(6.0, 250.0);
        let m = moisture();
        let mut f = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
        let n = land.fuel_model.len();
        let mut evaluated = 0;
        for pass in 0..2 {
            for i in (0..n).step_by(7) {
                let got = f.cell_behavior(i, 10.0);
                let want = if f.burnable(i) { f.evaluate_cell(i, &land.cell(i), 10.0) } else { None };
                assert_eq!(got, want, "pass {pass}, cell {i}");
                // the ground ellipse of the cell's centre, from either cache
                let (col, row) = land.grid.col_row(i);
                let (x, y) = land.grid.centre(col, row);
                let ground = f.ellipse_at(x, y, 10.0);
                let want_ground = want.map_or(STILL, |w| f.ground_ellipse(&w, &land.cell(i)));
                assert_eq!(ground, want_ground, "pass {pass}, cell {i}");
                evaluated += usize::from(want.is_some());
            }
        }
        assert!(evaluated > 1000, "{evaluated}");
        assert!(f.cache.by_layers.len() < n / 7, "cells with equal layers share an entry: {}", f.cache.by_layers.len());
        // a uniform landscape is one evaluation however many cells burn
        let flat = Landscape::uniform(grid(), 102, 0.0, 0.0);
        let mut g = LandscapeFire::new(&flat, &weather, &m, LandscapeOptions::default());
        for i in 0..flat.fuel_model.len() {
            g.cell_behavior(i, 0.0);
        }
        assert_eq!(g.cache.by_layers.len(), 1);
        // winds from fields: no layer cache
        let speed: std::sync::Arc<dyn crate::field::Field> = std::sync::Arc::new(crate::field::Uniform(3.0));
        let toward: std::sync::Arc<dyn crate::field::Field> = std::sync::Arc::new(crate::field::Uniform(1.0));
        g.set_field_wind(FieldWind { speed_m_per_s: speed, toward_rad: toward, origin: pt(0.0, 0.0) });
        for i in 0..flat.fuel_model.len() {
            let got = g.cell_behavior(i, 0.0);
            assert_eq!(got, g.evaluate_cell(i, &flat.cell(i), 0.0));
        }
        assert!(g.cache.by_layers.is_empty());
    }

    #[test]
    fn non_burnable_cells_stop_vertices() {
        let mut land = Landscape::uniform(grid(), 102, 0.0, 0.0);
        // column 5 is water (NB8)
        for r in 0..10 {
            land.fuel_model[r * 10 + 5] = 98;
        }
        let weather = Weather::constant(4.5, 270.0);
        let m = moisture();
        let mut f = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
        // a move from x = 140 to 170 crosses into column 5 at x = 150
        let stop = f.limit_move(pt(140.0, 100.0), pt(170.0, 100.0));
        assert!((stop.x - 150.0).abs() < 0.01 && stop.x < 150.0, "{stop:?}");
        // a move inside column 4 is free
        assert_eq!(f.limit_move(pt(121.0, 100.0), pt(149.0, 105.0)), pt(149.0, 105.0));
        // leaving the landscape stops at its edge
        let edge = f.limit_move(pt(10.0, 100.0), pt(-20.0, 100.0));
        assert!(edge.x > 0.0 && edge.x < 0.01, "{edge:?}");
        assert_eq!(f.ellipse_at(160.0, 100.0, 0.0), STILL);
        f.block_cells([3 * 10 + 2]);
        assert!(!f.burnable(32));
    }

    #[test]
    fn crown_ratio_from_twenty_foot_wind() {
        // 20 mi/h → 3.5
        let u = crate::behave::units::mi_per_h_to_m_per_s(20.0);
        assert!((crown_length_to_breadth(u, 8.0) - 3.5).abs() < 1e-9);
        assert_eq!(crown_length_to_breadth(1000.0, 8.0), 8.0);
    }
}
