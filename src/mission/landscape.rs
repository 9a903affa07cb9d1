//! The monitoring loop on a landscape (`monitor --landscape`): the true fire, SWS, SWH and the
//! carried SWE spread by Rothermel's surface fire (and crown fire under a canopy) on the
//! landscape's fuels and terrain
//! ([`LandscapeFire`]), each with its own wind; the ensemble's members by the kernel's landscape
//! mode, each at its own fuel moistures and wind offsets.
//!
//! - **The frame.** The loop runs in metres east and north of the landscape's south-west corner
//!   (the ensemble's domain [0, G]², G the longer side, as `forecast --landscape` has it);
//!   outputs shift by the corner to the landscape's CRS.
//! - **The truth.** The weather's wind (20-ft or midflame, from a direction) with the
//!   variability a real wind has and the paper's truth has too (its wind is redrawn every
//!   30 min): the speed × exp(σZ_U − σ²/2) and the direction + a smooth offset of standard
//!   deviation s, Z_U and the offset smooth Gaussian fields of correlation length 2 km (the
//!   offset also varies in time, 30 min), drawn from the run's seed (the generator of
//!   historical D, on a stream of its own). σ = 0.2 and s = 20° by default (`--true-wind-log-std`,
//!   `--true-wind-dir-std-deg`; both 0: a steady wind, which one look at the wind tells all of).
//!   The moistures are the given ones, or those × a smooth factor by place
//!   (`true_moisture_by_place`, [`PlaceMoisture`]: off by default); the estimates (SWS, SWH, the
//!   members' base) start from a moisture forecast, the given ones × `moisture_forecast_factor`
//!   (unbiased by default), which knows nothing of the factor by place.
//! - **The historical weather: a biased forecast** of that wind, as Table I's are biased copies
//!   of the true fields. A, B and C scale the wind speed by Table I's factor (0.6, 1.05, 1.4)
//!   and turn the wind by (factor − 1) × 50° (A −20°, B +2.5°, C +20°): Table I's θ factor means
//!   nothing in compass degrees, so the turn is this module's choice. D is the paper loop's D on
//!   the wind: the speed × a smooth log-normal field and the direction + a smooth offset that
//!   also varies in time (the scenario's `[historical] d_*`).
//! - **What the UAVs measure.** The perimeter in their FOVs and the wind at their position (the
//!   weather's height); not R, which on a landscape is the fuels' and the wind's doing.
//! - **SWS** is the model on the fused perimeter with the fused wind; **SWH** the model on the
//!   historical wind. Every model here (the truth's too) takes its wind fields once a minute,
//!   at whole minutes (a field change clears the model's cell cache; once a step would
//!   evaluate every cell under the fronts every 5 s).
//! - **The same physics** for every estimate, the truth and the members: Rothermel's surface
//!   fire and, where the landscape has a canopy, crown fire (Van Wagner's initiation; Scott &
//!   Reinhardt or Cruz et al. rates) unless `options.crown_fire` is off (`--no-crown-fire`). The
//!   members' crown fire is the kernel's ([`crate::ensemble::kernel::land`]).
//! - **One perimeter per estimate**, as in the paper's loop: enclosed pockets burn at once
//!   ([`Islands::Fill`]) and, should a front pinch into pieces at non-burnable ground, the loop
//!   follows the largest.

use crate::behave::surface::FuelMoisture;
use crate::conditioning::ConditionedMoisture;
use crate::field::FireInputs;
use crate::fire::fronts::{Fronts, FrontsParams, Islands, SpreadModel};
use crate::fire::landscape_model::{FieldWind, LandscapeFire, LandscapeOptions};
use crate::fire::place_moisture::{PlaceMoisture, PlaceMoistureParams};
use crate::fire::terrain::GroundEllipse;
use crate::fire::Front;
use crate::geometry::aabb::Aabb;
use crate::landscape::Landscape;
use crate::math::{pt, Point};
use crate::mission::fires::{kept_after_step, LoopFires};
use crate::mission::Historical;
use crate::weather::{MoistureTable, StationWeather, Weather};

/// The members' prior correlation of ln moisture factors between two fuel models where the
/// loop learns moistures per fuel model (`--moisture-model-correlation`): half of a moisture
/// forecast's error shared by every model (the weather's), half each model's own. On a
/// two-model mosaic with one model's forecast too wet and the other's too dry, 0.5 and 0 both
/// cut E_swe to about a fifth of one shared pair's; unbiased, all three were alike (note of
/// issue 11, 2026-12-24).
pub const DEFAULT_MOISTURE_MODEL_CORRELATION: f64 = 0.5;

/// σ of the members' local R factor on a landscape by default with `--local-factor rate`
/// (`--local-log-std`): a moisture forecast is never right place by place, and the seen fronts
/// teach the factor where the UAVs look. Chosen on development seeds (docs/monitor-landscape.md
/// → *Moistures by place*): with a truth whose moistures are off by place (σ 0.3) 0.15 cut the
/// mean front CRPS by 5–35 % and raised the band coverage by 0.11–0.51 (mosaic and demo); with a
/// truth that has none it changed the CRPS by under 1 %.
pub const DEFAULT_LOCAL_ROS_LOG_STD: f64 = 0.15;

/// σ of ln(the members' local moisture factor) by default with `--local-factor moisture`: the
/// truth's error by place in the tests below is of that size, and on development seeds 0.3 gave
/// a lower front CRPS than 0.15 in every setup, with the truth off by place or not
/// (docs/monitor-landscape.md → *Moistures by place*).
pub const DEFAULT_LOCAL_MOISTURE_LOG_STD: f64 = 0.3;

/// What the local factor scales unless `--local-factor` says (the moistures: on development and
/// fresh seeds a lower front CRPS than the rate factors in every setup measured).
pub const DEFAULT_LOCAL_FACTOR_ON: LocalFactorOn = LocalFactorOn::Moisture;

/// What the members' local factor by place scales on a landscape (`--local-factor`). `Default`
/// is what a state or study file written before the choice meant (the rate); the flag's default
/// is [`DEFAULT_LOCAL_FACTOR_ON`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LocalFactorOn {
    /// The rate of spread, alike for every fuel model.
    #[default]
    Rate,
    /// The fuel moistures, dead and live alike: Rothermel turns one factor by place into each
    /// fuel model's own change of rate, as a moisture error by place does.
    Moisture,
}

impl LocalFactorOn {
    /// The name the flag and the state files use.
    pub fn name(self) -> &'static str {
        match self {
            LocalFactorOn::Rate => "rate",
            LocalFactorOn::Moisture => "moisture",
        }
    }

    /// The σ of the factor unless `--local-log-std` says.
    pub fn default_log_std(self) -> f64 {
        match self {
            LocalFactorOn::Rate => DEFAULT_LOCAL_ROS_LOG_STD,
            LocalFactorOn::Moisture => DEFAULT_LOCAL_MOISTURE_LOG_STD,
        }
    }

    /// From its name (None for any other).
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "rate" => Some(LocalFactorOn::Rate),
            "moisture" => Some(LocalFactorOn::Moisture),
            _ => None,
        }
    }
}

/// Turn of the historical wind per unit of (Table I factor − 1), degrees.
pub const TURN_PER_FACTOR_DEG: f64 = 50.0;

/// Mixed into the run's seed for the true wind's variability (historical D draws from the seed
/// itself: the two are independent).
const TRUE_WIND_STREAM: u64 = 0x7A0E_3E1D_0000_0001;

/// The true wind's variability by default (see the module docs).
pub const DEFAULT_VARIABILITY: crate::field::gaussian::VaryingErrorParams =
    crate::field::gaussian::VaryingErrorParams { log_std: 0.2, length_m: 2000.0, dir_std_deg: 20.0, time_min: 30.0 };

/// The fuel code barrier cells take: 99, non-burnable (Scott & Burgan's NB9, bare ground).
pub const NON_BURNABLE_BARRIER: u16 = 99;

/// The fuel map the truth burns when the map the estimates know is wrong: `land` is the
/// run's landscape with the true map's fuel codes (its terrain and canopy are the run's).
#[derive(Debug, Clone)]
pub struct TrueFuelMap {
    /// The true map's file (absolute): what the state records and a continuation reopens.
    pub source_path: String,
    pub land: Landscape,
}

impl TrueFuelMap {
    /// The run's landscape `map` with `fuel_codes` (one per cell, as `map.fuel_model`).
    pub fn new(source_path: String, map: &Landscape, fuel_codes: Vec<u16>) -> Self {
        debug_assert_eq!(fuel_codes.len(), map.fuel_model.len());
        Self { source_path, land: Landscape { fuel_model: fuel_codes, ..map.clone() } }
    }

    /// How many cells burn another code than the map's.
    pub fn cells_differing(&self, map: &Landscape) -> usize {
        self.land.fuel_model.iter().zip(&map.fuel_model).filter(|(a, b)| a != b).count()
    }
}

/// A landscape run's fixed inputs.
#[derive(Debug, Clone)]
pub struct LandscapeSetup {
    pub land: Landscape,
    /// Where the landscape came from: its file (absolute) or `demo` (what a continuation
    /// reopens).
    pub source_path: String,
    /// Fire behaviour options: the truth, SWS/SWH and the members all burn with them (crown fire
    /// included where the landscape has a canopy, unless `crown_fire` is off).
    pub options: LandscapeOptions,
    /// The true moistures, %: of every fuel model not in `moisture_by_model`.
    pub moisture: FuelMoisture,
    /// The fuel models with moistures of their own (`--fms`), %; empty: one set for all.
    pub moisture_by_model: std::collections::BTreeMap<u16, FuelMoisture>,
    /// σ of the ensemble members' ln(moisture factor), dead and live drawn apart.
    pub moisture_log_std: f64,
    /// The true wind at the weather's height, m/s, and where it blows FROM (degrees clockwise
    /// from north).
    pub wind_m_per_s: f64,
    pub wind_from_deg: f64,
    /// The fastest head rate any member can reach, m/min (the kernel grid's R, which on a
    /// landscape only sizes the grid's reach).
    pub reach_m_per_min: f64,
    /// The true wind's variability (the `log_std` of its speed, the `dir_std_deg` of its
    /// direction; see the module docs).
    pub variability: crate::field::gaussian::VaryingErrorParams,
    /// The moisture forecast: the true moistures × (dead, live) factors (1, 1: unbiased). What
    /// SWS, SWH, the carried SWE and the ensemble's members start from; the seen fronts teach
    /// the members the rest.
    pub moisture_forecast_factor: (f64, f64),
    /// Fuel models whose moisture forecast is off by factors of their own (dead, live), in
    /// place of `moisture_forecast_factor` (a forecast that has the grass drier than the timber
    /// wrong, say). Empty: every model by `moisture_forecast_factor`.
    pub moisture_forecast_factor_by_model: std::collections::BTreeMap<u16, (f64, f64)>,
    /// Moistures learned per fuel model: each member has a (dead, live) factor pair for every
    /// burnable fuel model of the landscape, their ln correlated by this between two models
    /// (each still the prior's N(−σ²/2, σ²)), and the seen fronts correct each model's where it
    /// burns. None: one pair per member for all models.
    pub moisture_model_correlation: Option<f64>,
    /// The true wind's base over time, before its variability: a weather stream's periods
    /// (start, min since ignition; speed at the weather's height, m/s; where it blows FROM,
    /// degrees), each holding until the next. Empty: `wind_m_per_s` from `wind_from_deg`
    /// throughout.
    pub wind_stream: Vec<(f64, f64, f64)>,
    /// The clock time of t = 0 (ISO 8601) when the weather stream has clock times: the loop's
    /// outputs then carry the clock time beside the minutes.
    pub clock_start: Option<String>,
    /// Winds on grids (WindNinja, `--wind-grids`): where a period's grids cover a point (not
    /// NODATA), the true wind's base there, in place of the stream's or the steady wind; with
    /// the list's absolute path (what a continuation rereads). The variability rides on it.
    pub wind_grids: Option<(String, std::sync::Arc<crate::weather::gridded::GriddedWind>)>,
    /// The landscape's cells that barriers made non-burnable (fuel code 99; sorted): what the
    /// state records, so a continuation that reopens the landscape makes them so again.
    pub barrier_cells: Vec<usize>,
    /// Custom fuel models (an inputs file's `CUSTOM_FUELS_DATA` or `.fmd`): the truth, the
    /// estimates and the members burn their cells by them (empty: the built-in models only).
    pub custom_fuels: Vec<crate::behave::fuel_models::FuelModel>,
    /// FARSITE's burn periods (minutes since ignition): outside them every front of the loop
    /// holds (the truth, SWS, SWH, the members); the UAVs fly on. None: always burning.
    pub burn_periods: Option<crate::fire::burn_periods::BurnPeriods>,
    /// The fire's start as a polygon (an ignition file's), in the loop's frame, CCW: the truth,
    /// SWS, SWH and the members start from it. None: the scenario's circle at the ignition point.
    pub ignition_ring: Option<Vec<Point>>,
    /// The other fires of an ignition file of several (each CCW, in the loop's frame), beside
    /// `ignition_ring`'s first; empty: one fire.
    pub more_fires: Vec<Vec<Point>>,
    /// Dead-fuel moistures conditioned through the truth's weather station (None: held at the
    /// given ones).
    pub conditioning: Option<LoopConditioning>,
    /// The true moistures' error by place (σ 0: none): the truth's moistures × a smooth
    /// log-normal factor drawn from the run's seed ([`PlaceMoisture`]), which the moisture
    /// forecast knows nothing of.
    pub true_moisture_by_place: PlaceMoistureParams,
    /// σ of the ensemble members' local R factor (ln L at a lattice node) on this landscape:
    /// the moisture forecast's error by place, which the seen fronts teach, beside the
    /// moistures. `monitor`/`study --landscape` give [`DEFAULT_LOCAL_ROS_LOG_STD`] unless told;
    /// [`LandscapeSetup::new`] leaves 0 (none).
    pub local_ros_log_std: f64,
    /// What that local factor scales: the rate, or the moistures (then each fuel model's rate
    /// answers it as Rothermel says).
    pub local_factor_on: LocalFactorOn,
    /// The truth's fuel map where it is not the map's (`monitor --true-landscape`): the true fire
    /// burns these fuel codes, SWS, SWH and the members the map's. None: the map is right.
    pub true_fuel_map: Option<TrueFuelMap>,
    /// Fuel-map error in the ensemble's members (`--fuel-swap P`): each member burns each
    /// standard fuel model as a neighbour in its type with this probability
    /// (`ensemble::fuel_swap`; 0: the map's models).
    pub fuel_swap_probability: f64,
    /// With fuel swaps: each member keeps the choices it drew (`--keep-fuel-choices`) instead
    /// of learning them from the seen fronts (`mission::swe`'s latent fuel choices).
    pub fuel_choices_kept: bool,
    weather: Weather,
    table: MoistureTable,
    forecast_table: MoistureTable,
}

/// Dead-fuel moistures conditioned through the truth's weather station, as `spread` conditions
/// them ([`crate::conditioning`]): the truth burns each site class's; SWS, SWH and the carried
/// SWE the same × the moisture forecast's dead factor; the members the set of the landscape's
/// most common site class and burnable fuel model (the kernel has one set per member) × the
/// forecast's factor × what each member learned.
#[derive(Debug, Clone)]
pub struct LoopConditioning {
    /// Every site class's conditioned dead moistures, from the true moistures, over the run.
    pub moisture: std::sync::Arc<ConditionedMoisture>,
    /// How often the moistures are taken anew, min (each slot takes them at its middle).
    pub every_min: f64,
    /// The latitude the sun was computed at, degrees.
    pub latitude_deg: f64,
    /// The station's records: what a continuation conditions again from.
    pub station: StationWeather,
    /// The members' one set: this site class's and this fuel model's.
    pub members_site: u32,
    pub members_code: u16,
}

impl LoopConditioning {
    /// Condition `setup`'s true moistures through `station` up to `end_min` (after barriers
    /// and custom fuel models are set: only burnable cells are classed).
    pub fn new(
        setup: &LandscapeSetup,
        station: StationWeather,
        latitude_deg: f64,
        every_min: f64,
        end_min: f64,
    ) -> Result<Self, String> {
        let custom = setup.custom_codes();
        let burnable = |code: u16| crate::behave::fuel_models::burnable_code(code, &custom);
        // the truth's own fuel map and the members' swapped models are conditioned too
        let swapped = setup.swapped_codes();
        let other = crate::conditioning::OtherCodes {
            per_cell: setup.true_fuel_map.as_ref().map(|t| t.land.fuel_model.as_slice()),
            anywhere: &swapped,
        };
        let moisture = ConditionedMoisture::condition_with(
            &setup.land,
            other,
            &station,
            latitude_deg,
            &setup.table,
            burnable,
            end_min,
        )?;
        // (the members burn the map: its own burnable cells' most common class)
        let (members_site, _) = moisture.most_common_site_where(|i| burnable(setup.land.fuel_model[i]));
        let members_code = setup.land.most_common_code(burnable);
        Ok(Self {
            moisture: std::sync::Arc::new(moisture),
            every_min,
            latitude_deg,
            station,
            members_site,
            members_code,
        })
    }

    /// What summary.json and state.json say of it: the facts, the members' set, and the
    /// station's records (rows `[t_min, clock wall min, clock UTC offset min or null, air °C,
    /// humidity %, rain mm, cloud %, wet humidity % or null]`) that
    /// [`crate::ensemble::from_monitor`] reads back.
    pub fn to_json(&self) -> serde_json::Value {
        let c = &self.moisture;
        let site = &c.sites[self.members_site as usize];
        let st = &self.station;
        serde_json::json!({
            "conditioned": true,
            "from_min": c.start_min,
            "site_classes": c.sites.len(),
            "moisture_sets": c.sets(),
            "latitude_deg": self.latitude_deg,
            "every_min": self.every_min,
            "skipped_stick_steps": c.skipped_steps,
            "members": {
                "fuel_model": self.members_code,
                "site_class": { "elevation_m": site.elevation_m, "slope_deg": site.slope_deg, "aspect_deg": site.aspect_deg, "canopy_cover_pct": site.canopy_cover_pct },
            },
            "station": {
                "elevation_m": st.elevation_m.is_finite().then_some(st.elevation_m),
                "weather_at_step_end": st.weather_at_step_end,
                "rows": st.rows.iter().map(|r| serde_json::json!([
                    r.t_min, r.clock.wall_min, r.clock.offset_min, r.air_c, r.rh_pct, r.precip_mm, r.cloud_pct, r.wet_rh_pct,
                ])).collect::<Vec<_>>(),
            },
        })
    }
}

impl LandscapeSetup {
    pub fn new(
        land: Landscape,
        options: LandscapeOptions,
        moisture: FuelMoisture,
        moisture_log_std: f64,
        wind_m_per_s: f64,
        wind_from_deg: f64,
        reach_m_per_min: f64,
        variability: crate::field::gaussian::VaryingErrorParams,
    ) -> Self {
        Self {
            source_path: land.source.clone(),
            land,
            options,
            moisture,
            moisture_by_model: Default::default(),
            moisture_log_std,
            wind_m_per_s,
            wind_from_deg,
            reach_m_per_min,
            variability,
            moisture_forecast_factor: (1.0, 1.0),
            moisture_forecast_factor_by_model: Default::default(),
            moisture_model_correlation: None,
            wind_stream: Vec::new(),
            clock_start: None,
            wind_grids: None,
            barrier_cells: Vec::new(),
            custom_fuels: Vec::new(),
            burn_periods: None,
            ignition_ring: None,
            more_fires: Vec::new(),
            conditioning: None,
            true_moisture_by_place: PlaceMoistureParams::OFF,
            local_ros_log_std: 0.0,
            local_factor_on: LocalFactorOn::Rate,
            true_fuel_map: None,
            fuel_swap_probability: 0.0,
            fuel_choices_kept: false,
            weather: Weather::constant(wind_m_per_s, wind_from_deg),
            table: MoistureTable::uniform(moisture),
            forecast_table: MoistureTable::uniform(moisture),
        }
    }

    /// The same run with a biased moisture forecast: the true moistures × (dead, live).
    pub fn with_moisture_forecast_factor(mut self, dead: f64, live: f64) -> Self {
        self.moisture_forecast_factor = (dead, live);
        self.forecast_table = self.forecast_moisture_table();
        self
    }

    /// The same run with the moisture forecast of some fuel models off by their own (dead, live)
    /// factors (see [`LandscapeSetup::moisture_forecast_factor_by_model`]).
    pub fn with_moisture_forecast_factor_by_model(
        mut self,
        by_model: std::collections::BTreeMap<u16, (f64, f64)>,
    ) -> Self {
        self.moisture_forecast_factor_by_model = by_model;
        self.forecast_table = self.forecast_moisture_table();
        self
    }

    /// The same run with the members' moistures learned per fuel model (see
    /// [`LandscapeSetup::moisture_model_correlation`]).
    pub fn with_moisture_model_correlation(mut self, correlation: Option<f64>) -> Self {
        self.moisture_model_correlation = correlation;
        self
    }

    /// The fuel models each member has a moisture factor pair of its own for: every burnable
    /// code of the landscape (built-in or custom), ascending, where moistures are learned per
    /// fuel model and the landscape has two or more; empty otherwise (one pair for all).
    pub fn moisture_group_codes(&self) -> Vec<u16> {
        match self.moisture_model_correlation {
            None => Vec::new(),
            Some(_) => crate::ensemble::landscape_forecast::moisture_group_codes_of(&self.land, &self.custom_fuels),
        }
    }

    /// The same run with moistures per fuel model (`.fms`): the models of `by_model` take
    /// theirs, the rest `moisture`. The moisture forecast scales each model's alike.
    pub fn with_moisture_by_model(mut self, by_model: std::collections::BTreeMap<u16, FuelMoisture>) -> Self {
        self.moisture_by_model = by_model;
        self.table = MoistureTable { default: self.moisture, by_model: self.moisture_by_model.clone() };
        self.forecast_table = self.forecast_moisture_table();
        self
    }

    /// The moisture forecast of every fuel model: the true table × the forecast's factors
    /// (what SWS, SWH and the members' base take).
    pub fn forecast_moisture_table(&self) -> MoistureTable {
        use crate::ensemble::landscape_forecast::{scaled_moisture, scaled_table};
        let (d, l) = self.moisture_forecast_factor;
        let mut t = scaled_table(&self.table, d, l);
        for (&code, &(dm, lm)) in &self.moisture_forecast_factor_by_model {
            t.by_model.insert(code, scaled_moisture(&self.table.for_model(code), dm, lm));
        }
        t
    }

    /// The same run with the true wind's base from a weather stream (see
    /// [`LandscapeSetup::wind_stream`]; periods sorted by start, the first at 0). The steady
    /// wind becomes the first period's. An empty list leaves the wind steady.
    pub fn with_wind_stream(mut self, periods: Vec<(f64, f64, f64)>) -> Self {
        if let Some(&(_, speed, from)) = periods.first() {
            self.wind_m_per_s = speed;
            self.wind_from_deg = from;
        }
        self.wind_stream = periods;
        self
    }

    /// The same run with the clock time of t = 0 (see [`LandscapeSetup::clock_start`]).
    pub fn with_clock_start(mut self, clock_start: Option<String>) -> Self {
        self.clock_start = clock_start;
        self
    }

    /// The clock time `t_min` minutes after ignition, when the run has a clock.
    pub fn clock_at(&self, t_min: f64) -> Option<String> {
        crate::weather::clock::clock_after(self.clock_start.as_deref()?, t_min)
    }

    /// The same run with the true wind's base from grids where they cover the landscape (see
    /// [`LandscapeSetup::wind_grids`]).
    pub fn with_wind_grids(mut self, path: String, grids: crate::weather::gridded::GriddedWind) -> Self {
        self.wind_grids = Some((path, std::sync::Arc::new(grids)));
        self
    }

    /// The same run with barriers: `cells` of the landscape (indices, any order; those off it
    /// ignored) made non-burnable, fuel code 99, for the truth, the estimates and the members.
    pub fn with_barrier_cells(mut self, cells: impl IntoIterator<Item = usize>) -> Self {
        let n = self.land.fuel_model.len();
        let mut cells: Vec<usize> = cells.into_iter().filter(|&i| i < n).collect();
        cells.sort_unstable();
        cells.dedup();
        for &i in &cells {
            self.land.fuel_model[i] = NON_BURNABLE_BARRIER;
        }
        self.barrier_cells = cells;
        self
    }

    /// The same run with custom fuel models (see [`LandscapeSetup::custom_fuels`]).
    pub fn with_custom_fuels(mut self, models: Vec<crate::behave::fuel_models::FuelModel>) -> Self {
        self.custom_fuels = models;
        self
    }

    /// The custom fuel models' numbers.
    pub fn custom_codes(&self) -> Vec<u16> {
        self.custom_fuels.iter().map(|m| m.number).collect()
    }

    /// The models the members may burn in place of the map's (`--fuel-swap`; none without).
    pub fn swapped_codes(&self) -> Vec<u16> {
        crate::ensemble::fuel_swap::swap_targets(
            &self.land.fuel_model,
            self.fuel_swap_probability,
            &self.custom_codes(),
        )
    }

    /// The same run with burn periods (see [`LandscapeSetup::burn_periods`]; None: always).
    pub fn with_burn_periods(mut self, windows_min: Option<Vec<(f64, f64)>>) -> Self {
        self.burn_periods = windows_min.map(crate::fire::burn_periods::BurnPeriods::new);
        self
    }

    /// The same run started from a polygon in the landscape's CRS (see
    /// [`LandscapeSetup::ignition_ring`]).
    pub fn with_ignition_polygon(mut self, ring_crs: Option<Vec<Point>>) -> Self {
        let o = self.origin();
        self.ignition_ring = ring_crs.map(|r| {
            let mut r: Vec<Point> = r.iter().map(|p| pt(p.x - o.x, p.y - o.y)).collect();
            crate::geometry::make_ccw(&mut r);
            r
        });
        self
    }

    /// The same run with more fires beside the ignition polygon, in the landscape's CRS (see
    /// [`LandscapeSetup::more_fires`]).
    pub fn with_more_fires(mut self, rings_crs: Vec<Vec<Point>>) -> Self {
        let o = self.origin();
        self.more_fires = rings_crs
            .iter()
            .map(|r| {
                let mut r: Vec<Point> = r.iter().map(|p| pt(p.x - o.x, p.y - o.y)).collect();
                crate::geometry::make_ccw(&mut r);
                r
            })
            .collect();
        self
    }

    /// Whether the fire spreads at `t_min` (within a burn period, or always without them).
    pub fn burning(&self, t_min: f64) -> bool {
        self.burn_periods.as_ref().is_none_or(|b| b.burning(t_min))
    }

    /// The moisture forecast, % (see [`LandscapeSetup::moisture_forecast_factor`]).
    pub fn forecast_moisture(&self) -> FuelMoisture {
        let (d, l) = self.moisture_forecast_factor;
        crate::ensemble::landscape_forecast::scaled_moisture(&self.moisture, d, l)
    }

    /// The loop's (0, 0) in the landscape's CRS: its south-west corner.
    pub fn origin(&self) -> Point {
        pt(self.land.grid.x_min_m, self.land.grid.y_min_m)
    }

    /// Side of the square domain that holds the landscape, m.
    pub fn domain_m(&self) -> f64 {
        let g = &self.land.grid;
        (g.ncols as f64 * g.cell_m).max(g.nrows as f64 * g.cell_m)
    }

    /// The landscape's extent in the loop's frame (its edge is non-burnable).
    pub fn bounds(&self) -> Aabb {
        let g = &self.land.grid;
        Aabb::new(pt(0.0, 0.0), pt(g.ncols as f64 * g.cell_m, g.nrows as f64 * g.cell_m))
    }

    /// The weather's wind, uniform in space, as fields: steady, or the stream's periods (R: the
    /// reach, see [`LandscapeSetup::reach_m_per_min`]).
    pub fn steady_inputs(&self) -> FireInputs {
        let base = self.stream_inputs();
        match &self.wind_grids {
            None => base,
            Some((_, grids)) => {
                let origin = self.origin();
                crate::weather::gridded::GridWindField::inputs(base, grids, origin)
            }
        }
    }

    /// The stream's (or the steady) wind, before grids and variability.
    fn stream_inputs(&self) -> FireInputs {
        if self.wind_stream.is_empty() {
            return FireInputs::uniform(
                self.reach_m_per_min,
                self.wind_m_per_s,
                (self.wind_from_deg + 180.0).to_radians(),
            );
        }
        crate::field::schedule::wind_stream_inputs(self.reach_m_per_min, &self.wind_stream)
    }

    /// The true wind of run `seed` over [0, `duration_min`] (see the module docs).
    pub fn true_inputs(&self, seed: u64, duration_min: f64) -> FireInputs {
        let steady = self.steady_inputs();
        let v = &self.variability;
        if v.log_std <= 0.0 && v.dir_std_deg <= 0.0 {
            return steady;
        }
        let mut truth = crate::field::gaussian::spatially_varying_historical(
            &steady,
            seed ^ TRUE_WIND_STREAM,
            self.domain_m(),
            duration_min,
            v,
        );
        // R is only the grid's reach here: keep it
        truth.ros_m_per_min = steady.ros_m_per_min;
        truth
    }

    /// The historical (forecast) wind of scenario `h`, a biased copy of `truth` (see the module
    /// docs); `d` is the D error's parameters, drawn from `seed` over the domain and
    /// [0, `duration_min`].
    pub fn historical_inputs(
        &self,
        truth: &FireInputs,
        h: Historical,
        factor: Option<f64>,
        seed: u64,
        duration_min: f64,
        d: &crate::field::gaussian::VaryingErrorParams,
    ) -> FireInputs {
        use crate::field::gaussian::FieldSum;
        use crate::field::{Scaled, Uniform};
        use std::sync::Arc;
        match factor {
            Some(f) if h != Historical::D => FireInputs {
                ros_m_per_min: truth.ros_m_per_min.clone(),
                wind_speed_m_per_s: Arc::new(Scaled { inner: truth.wind_speed_m_per_s.clone(), factor: f }),
                wind_toward_rad: Arc::new(FieldSum {
                    inner: truth.wind_toward_rad.clone(),
                    offset: Arc::new(Uniform(((f - 1.0) * TURN_PER_FACTOR_DEG).to_radians())),
                }),
            },
            _ => {
                let mut hist =
                    crate::field::gaussian::spatially_varying_historical(truth, seed, self.domain_m(), duration_min, d);
                hist.ros_m_per_min = truth.ros_m_per_min.clone();
                hist
            }
        }
    }

    /// The same run with the true moistures off by place (see
    /// [`LandscapeSetup::true_moisture_by_place`]).
    pub fn with_true_moisture_by_place(mut self, params: PlaceMoistureParams) -> Self {
        self.true_moisture_by_place = params;
        self
    }

    /// The same run with the members' local R factors of this σ (see
    /// [`LandscapeSetup::local_ros_log_std`]).
    pub fn with_local_ros_log_std(mut self, sigma: f64) -> Self {
        self.local_ros_log_std = sigma;
        self
    }

    /// The same run with the members' local factors on `on` (see
    /// [`LandscapeSetup::local_factor_on`]).
    pub fn with_local_factor_on(mut self, on: LocalFactorOn) -> Self {
        self.local_factor_on = on;
        self
    }

    /// The same run with members that burn each standard fuel model as a neighbour with
    /// probability `p` (see [`LandscapeSetup::fuel_swap_probability`]).
    pub fn with_fuel_swap(mut self, p: f64) -> Self {
        self.fuel_swap_probability = p;
        self
    }

    /// The same run with members that keep the fuel choices they drew (see
    /// [`LandscapeSetup::fuel_choices_kept`]).
    pub fn with_fuel_choices_kept(mut self, kept: bool) -> Self {
        self.fuel_choices_kept = kept;
        self
    }

    /// The same run with the truth on its own fuel map (None: the map's); the run's barrier
    /// cells do not burn there either.
    pub fn with_true_fuel_map(mut self, map: Option<TrueFuelMap>) -> Self {
        self.true_fuel_map = map.map(|mut t| {
            for &i in &self.barrier_cells {
                if let Some(code) = t.land.fuel_model.get_mut(i) {
                    *code = NON_BURNABLE_BARRIER;
                }
            }
            t
        });
        self
    }

    /// The true moistures' factor by place of run `seed` (None where there is none).
    pub fn true_place_moisture(&self, seed: u64) -> Option<std::sync::Arc<PlaceMoisture>> {
        let p = self.true_moisture_by_place;
        (!p.is_off()).then(|| std::sync::Arc::new(PlaceMoisture::draw(&self.land.grid, self.domain_m(), seed, p)))
    }

    /// The true fire on this landscape (its wind from fields given later), its moistures × `place`
    /// (the run's [`LandscapeSetup::true_place_moisture`]), on the true fuel map where the run
    /// has one ([`LandscapeSetup::true_fuel_map`]).
    pub fn model(&self, place: Option<&std::sync::Arc<PlaceMoisture>>) -> LandscapeFire<'_> {
        let land = self.true_fuel_map.as_ref().map_or(&self.land, |t| &t.land);
        let fire = self.with_custom(LandscapeFire::new(land, &self.weather, &self.table, self.options));
        let fire = match &self.conditioning {
            None => fire,
            Some(c) => fire.with_conditioned_moisture(&c.moisture, c.every_min),
        };
        match place {
            None => fire,
            Some(p) => fire.with_place_moisture(p.clone()),
        }
    }

    /// The fire on this landscape at the moisture forecast: the estimates' model.
    pub fn forecast_model(&self) -> LandscapeFire<'_> {
        let fire = self.with_custom(LandscapeFire::new(&self.land, &self.weather, &self.forecast_table, self.options));
        match &self.conditioning {
            None => fire,
            Some(c) => fire.with_scaled_conditioned_moisture(&c.moisture, c.every_min, self.moisture_forecast_factor.0),
        }
    }

    /// The same run with its dead moistures conditioned (see [`LoopConditioning`]).
    pub fn with_conditioning(mut self, conditioning: Option<LoopConditioning>) -> Self {
        self.conditioning = conditioning;
        self
    }

    /// Where the run is conditioned: what the members' kernel needs to give every (fuel model,
    /// site class) its own conditioned moistures beside the members' set.
    pub fn site_conditioning(&self) -> Option<crate::ensemble::landscape_forecast::SiteConditioning> {
        self.conditioning.as_ref().map(|c| crate::ensemble::landscape_forecast::SiteConditioning {
            moisture: c.moisture.clone(),
            table: self.table.clone(),
            members_code: c.members_code,
            members_site: c.members_site,
            every_min: c.every_min,
        })
    }

    /// The members' base moistures where the run is conditioned: one set per slot from 0 to
    /// the end of conditioning (its start, min; the moisture forecast of the members' site class
    /// and fuel model at the slot's middle), as `LandscapeForecast::moisture_periods` takes them
    /// (the last holds on); empty when the moistures are held.
    pub fn members_moisture_periods(&self) -> Vec<(f64, Option<FuelMoisture>)> {
        self.site_conditioning().map_or(Vec::new(), |s| {
            let base = self.forecast_table.for_model(s.members_code);
            s.member_periods(&base, self.moisture_forecast_factor.0, s.moisture.end_min())
        })
    }

    /// `fire` with the run's custom fuel models (untouched without any).
    fn with_custom<'a>(&self, fire: LandscapeFire<'a>) -> LandscapeFire<'a> {
        if self.custom_fuels.is_empty() {
            fire
        } else {
            fire.with_custom_models(&self.custom_fuels)
        }
    }

    /// What a step of a front on this landscape needs (Ω the loop's).
    pub fn fronts_params(&self, rediscretise: crate::geometry::RediscretiseParams) -> FrontsParams {
        FrontsParams { rediscretise, bounds: self.bounds(), max_spacing_m: f64::INFINITY, islands: Islands::Fill }
    }

    /// The wind of `inputs` for a model.
    pub fn wind_of(&self, inputs: &FireInputs) -> FieldWind {
        FieldWind {
            speed_m_per_s: inputs.wind_speed_m_per_s.clone(),
            toward_rad: inputs.wind_toward_rad.clone(),
            origin: self.origin(),
        }
    }
}

/// A landscape model seen from the loop's frame.
struct InFrame<'m, 'a> {
    fire: &'m mut LandscapeFire<'a>,
    origin: Point,
}

impl SpreadModel for InFrame<'_, '_> {
    fn ellipse_at(&mut self, x_m: f64, y_m: f64, t_min: f64) -> GroundEllipse {
        self.fire.ellipse_at(x_m + self.origin.x, y_m + self.origin.y, t_min)
    }

    fn limit_move(&self, from: Point, to: Point) -> Point {
        let o = self.origin.coords;
        let stop = self.fire.limit_move(from + o, to + o);
        // a move that got where it was going stays exactly as asked
        if stop == to + o {
            to
        } else {
            stop - o
        }
    }
}

/// One step of Δt of a single-perimeter front on the landscape (see the module docs).
pub fn step_front(front: &mut Front, fire: &mut LandscapeFire<'_>, origin: Point, dt_s: f64, p: &FrontsParams) {
    let mut fires = LoopFires { rings: vec![std::mem::take(&mut front.ring)], t_min: front.t_min };
    step_fires(&mut fires, fire, origin, dt_s, p);
    front.ring = fires.rings.pop().unwrap_or_default();
    front.t_min = fires.t_min;
}

/// [`step_front`] for a set of separate fires: stepped together as one [`Fronts`] (fires that
/// meet merge), each keeping its largest polygon ([`kept_after_step`]).
pub fn step_fires(fires: &mut LoopFires, fire: &mut LandscapeFire<'_>, origin: Point, dt_s: f64, p: &FrontsParams) {
    let mut fronts = Fronts::from_rings(&fires.rings, fires.t_min);
    fronts.step(&mut InFrame { fire, origin }, dt_s, p);
    fires.rings = kept_after_step(&fires.rings, fronts.polygons);
    fires.t_min += dt_s / 60.0;
}

/// The loop's landscape models: the truth's, SWS's, SWH's and the carried SWE's, each with its
/// own wind.
pub struct LandModels<'a> {
    pub setup: &'a LandscapeSetup,
    pub truth: LandscapeFire<'a>,
    pub sws: LandscapeFire<'a>,
    pub swh: LandscapeFire<'a>,
    pub carried: LandscapeFire<'a>,
    pub params: FrontsParams,
}

impl<'a> LandModels<'a> {
    /// The models of run `seed` (which draws the truth's moistures by place, if any).
    pub fn new(setup: &'a LandscapeSetup, rediscretise: crate::geometry::RediscretiseParams, seed: u64) -> Self {
        Self {
            setup,
            truth: setup.model(setup.true_place_moisture(seed).as_ref()),
            sws: setup.forecast_model(),
            swh: setup.forecast_model(),
            carried: setup.forecast_model(),
            params: setup.fronts_params(rediscretise),
        }
    }

    /// Give the models their winds (once a minute: see the module docs).
    pub fn refresh(
        &mut self,
        truth: &FireInputs,
        fused: &FireInputs,
        historical: &FireInputs,
        carried: Option<&FireInputs>,
    ) {
        let s = self.setup;
        self.truth.set_field_wind(s.wind_of(truth));
        self.sws.set_field_wind(s.wind_of(fused));
        self.swh.set_field_wind(s.wind_of(historical));
        if let Some(c) = carried {
            self.carried.set_field_wind(s.wind_of(c));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::ring::regular_polygon;

    fn setup() -> LandscapeSetup {
        let m = FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 60.0, woody_pct: 90.0 };
        LandscapeSetup::new(
            Landscape::demo(),
            LandscapeOptions::default(),
            m,
            0.15,
            4.5,
            225.0,
            60.0,
            DEFAULT_VARIABILITY,
        )
    }

    fn steady() -> LandscapeSetup {
        let v = crate::field::gaussian::VaryingErrorParams { log_std: 0.0, dir_std_deg: 0.0, ..DEFAULT_VARIABILITY };
        LandscapeSetup { variability: v, ..setup() }
    }

    #[test]
    fn historical_a_b_c_scale_and_turn_the_true_wind() {
        let d = crate::scenario::Scenario::paper().historical.varying_error();
        for s in [setup(), steady()] {
            let truth = s.true_inputs(1, 120.0);
            for (h, f, turn) in [(Historical::A, 0.6, -20.0), (Historical::B, 1.05, 2.5), (Historical::C, 1.4, 20.0f64)]
            {
                let hist = s.historical_inputs(&truth, h, Some(f), 1, 120.0, &d);
                for (x, y, t) in [(100.0, 100.0, 0.0), (4000.0, 2500.0, 75.0)] {
                    let (w, tr) = (hist.sample(x, y, t), truth.sample(x, y, t));
                    assert!((w.wind_speed_m_per_s - tr.wind_speed_m_per_s * f).abs() < 1e-12, "{h:?}");
                    assert!((w.wind_toward_rad - tr.wind_toward_rad - turn.to_radians()).abs() < 1e-12, "{h:?}");
                    assert_eq!(w.ros_m_per_min, 60.0, "R stays the reach");
                }
            }
            let hd = s.historical_inputs(&truth, Historical::D, None, 1, 120.0, &d);
            let (a, b) = (hd.sample(500.0, 500.0, 0.0), hd.sample(5500.0, 5500.0, 90.0));
            assert_ne!(a.wind_speed_m_per_s, b.wind_speed_m_per_s, "D varies in space");
            assert_eq!(a.ros_m_per_min, 60.0, "R stays the reach");
        }
        // the steady truth is the weather; the default one varies about it, seed by seed
        let st = steady().true_inputs(1, 120.0).sample(3000.0, 3000.0, 50.0);
        assert_eq!((st.wind_speed_m_per_s, st.wind_toward_rad), (4.5, 225f64.to_radians() + std::f64::consts::PI));
        let (v1, v2) = (setup().true_inputs(1, 120.0), setup().true_inputs(2, 120.0));
        let (p, q) = (v1.sample(3000.0, 3000.0, 50.0), v2.sample(3000.0, 3000.0, 50.0));
        assert_ne!(p.wind_toward_rad, q.wind_toward_rad);
        assert_ne!(p.wind_toward_rad, v1.sample(3000.0, 3000.0, 95.0).wind_toward_rad, "it varies in time");
        assert_eq!(p, setup().true_inputs(1, 120.0).sample(3000.0, 3000.0, 50.0), "drawn from the seed");
    }

    #[test]
    fn a_front_steps_downwind_and_stops_at_the_edge() {
        let s = steady();
        let mut models =
            LandModels::new(&s, crate::geometry::RediscretiseParams { omega_m: 30.0, merge_fraction: 0.1 }, 1);
        let truth = s.true_inputs(1, 120.0);
        models.refresh(&truth, &truth, &truth, None);
        let (ix, iy) = crate::landscape::demo::DEMO_IGNITION_M;
        let mut f = Front::new(regular_polygon(pt(ix, iy), 20.0, 16), 0.0);
        let a0 = f.area_m2();
        let c0 = crate::geometry::centroid(&f.ring);
        for _ in 0..120 {
            step_front(&mut f, &mut models.truth, s.origin(), 5.0, &models.params);
        }
        assert!((f.t_min - 10.0).abs() < 1e-9);
        assert!(f.area_m2() > 4.0 * a0, "it grew: {} → {}", a0, f.area_m2());
        let c1 = crate::geometry::centroid(&f.ring);
        // the wind blows from the south-west: the fire's centre moves north-east
        assert!(c1.x > c0.x && c1.y > c0.y, "{c0:?} → {c1:?}");
        let b = s.bounds();
        assert!(f.ring.iter().all(|q| q.x >= b.min.x && q.y >= b.min.y && q.x <= b.max.x && q.y <= b.max.y));
    }

    #[test]
    fn the_truth_s_moistures_by_place_slow_it_where_damp_and_speed_it_where_dry() {
        let base = steady();
        assert!(base.true_place_moisture(1).is_none(), "off by default");
        let s = base.with_true_moisture_by_place(PlaceMoistureParams { log_std: 0.3, length_m: 2000.0 });
        let (mut damp, mut dry) = (0, 0);
        let mut plain = s.model(None);
        let g = s.land.grid;
        for seed in 1..=3 {
            let place = s.true_place_moisture(seed).unwrap();
            assert_eq!(s.true_place_moisture(seed), Some(place.clone()), "drawn from the seed");
            let mut varied = s.model(Some(&place));
            for index in (0..g.len()).step_by(997) {
                let (col, row) = g.col_row(index);
                let (x, y) = g.centre(col, row);
                let (a, b) = (plain.ellipse_at(x, y, 10.0).ellipse.b, varied.ellipse_at(x, y, 10.0).ellipse.b);
                if !(a > 0.0) {
                    continue; // non-burnable
                }
                let f = place.factor_at(index);
                if f > 1.05 {
                    assert!(b < a, "damper ×{f}: {b} against {a} at {index}");
                    damp += 1;
                } else if f < 0.95 {
                    assert!(b > a, "drier ×{f}: {b} against {a} at {index}");
                    dry += 1;
                }
            }
        }
        assert!(damp > 3 && dry > 3, "{damp} damp and {dry} dry cells seen");
        // the estimates' model knows nothing of it
        let o = s.origin();
        let (ix, iy) = crate::landscape::demo::DEMO_IGNITION_M;
        let head = |fire: &mut LandscapeFire<'_>| fire.ellipse_at(ix + o.x, iy + o.y, 10.0).ellipse.b;
        assert_eq!(head(&mut s.forecast_model()), head(&mut plain));
    }

    #[test]
    fn conditioned_moistures_reach_the_estimates_and_the_members_scaled_by_the_forecast() {
        let station = crate::conditioning::tests::dry_afternoon();
        let base = steady();
        assert!(base.members_moisture_periods().is_empty(), "held: no periods");
        let c = LoopConditioning::new(&base, station, 39.0, 15.0, 240.0).unwrap();
        let end = c.moisture.end_min();
        let plain = base.clone().with_conditioning(Some(c.clone()));
        let biased = base.clone().with_moisture_forecast_factor(1.3, 1.0).with_conditioning(Some(c));
        let (p, b) = (plain.members_moisture_periods(), biased.members_moisture_periods());
        assert!(end >= 240.0);
        assert_eq!(p.len(), (end / 15.0).ceil() as usize, "15-min slots through the end of conditioning, {end} min");
        assert!(p.iter().enumerate().all(|(k, s)| s.0 == 15.0 * k as f64));
        let (p0, p_late) = (p[0].1.unwrap(), p[15].1.unwrap());
        assert!(p_late.m1h_pct < 0.9 * p0.m1h_pct, "the afternoon dries the 1-h fuels: {p0:?} → {p_late:?}");
        assert_eq!((p_late.herb_pct, p_late.woody_pct), (60.0, 90.0), "live moistures as given");
        for (x, y) in p.iter().zip(&b) {
            let (x, y) = (x.1.unwrap(), y.1.unwrap());
            for (u, v) in [(x.m1h_pct, y.m1h_pct), (x.m10h_pct, y.m10h_pct), (x.m100h_pct, y.m100h_pct)] {
                assert!((v - 1.3 * u).abs() < 1e-12, "{u} × 1.3 vs {v}");
            }
        }
        // the estimates' model is the truth's at factor 1, slower at 1.3
        let (ix, iy) = crate::landscape::demo::DEMO_IGNITION_M;
        let o = base.origin();
        let (x, y) = (ix + o.x, iy + o.y);
        let head = |fire: &mut LandscapeFire<'_>| fire.ellipse_at(x, y, 200.0).ellipse.b;
        let (truth, same, wetter) =
            (head(&mut plain.model(None)), head(&mut plain.forecast_model()), head(&mut biased.forecast_model()));
        let held = head(&mut base.model(None));
        assert_eq!(truth, same);
        assert!(wetter < 0.95 * truth && truth > 1.05 * held, "held {held}, conditioned {truth}, × 1.3 {wetter}");
    }
}
