//! A forecast: an ensemble of perturbed fires from one start state, turned into a burn
//! probability grid, arrival-time quantile grids, P10/P50/P90 perimeters (contours of burn
//! probability) and, where the truth is known, skill scores.
//!
//! The start state is a ring at `start_t_min`. Every member starts from it; member m draws its
//! perturbation from (seed, m). The input fields are sampled onto the kernel grid at the start
//! and re-sampled every `field_refresh_min` (a new grid is uploaded only when it changed).
//! Fronts are rasterised every `snapshot_every_min` onto the output grid (cells of
//! `grid_cell_m` over the whole domain; outputs are cropped to where anything burned).
//!
//! Pq perimeter: the contour of burn probability q, bounding the cells burned by at least a
//! fraction q of the members. P10 is the wide envelope, P90 the core.
//!
//! Assets ([`crate::ensemble::assets`]): at every snapshot, which members' fronts (and the
//! truth's) reach each asset; their first such time is the arrival time at the asset.

use crate::assimilation::memory::{ParameterMemory, Relaxation};
use crate::assimilation::observed::{
    analyse_weighted, AnalysisReport, FrontCorrection, ObserveSettings, TimedObservation,
};
use crate::ensemble::assets::{Asset, AssetResult, AssetTracker};
use crate::ensemble::engine::{Ensemble, Timings};
use crate::ensemble::fields::{resample_window, sample_grid};
use crate::ensemble::grid::{active_window, ArrivalAccumulator};
use crate::ensemble::kernel::{AdapterSummary, Backend};
use crate::ensemble::perturb::{draw_member, draw_noise, PerturbationSpec};
use crate::ensemble::skill::{brier, reliability, sorensen_of_fires, Skill};
use crate::error::Result;
use crate::field::FireInputs;
use crate::fire::simulate::step_count;
use crate::fire::StepParams;
use crate::geometry::centroid;
use crate::geometry::contour::contour_polygons;
use crate::geometry::grid::GridSpec;
use crate::geometry::Polygon;
use crate::math::Point;
use crate::mission::fires::LoopFires;
use std::time::Instant;

/// Probability levels of the perimeters and arrival quantiles.
pub const LEVELS: [f64; 3] = [0.1, 0.5, 0.9];

/// The true fire to score against: its ring at the start time and its fields.
#[derive(Debug, Clone)]
pub struct TruthSpec {
    /// The true fires at the start (one ring each; one fire but after a loop of several).
    pub rings: Vec<Vec<Point>>,
    pub inputs: FireInputs,
    /// On a landscape, the truth spreads on it (its wind from `inputs`, taken once a minute, as
    /// the monitoring loop's truth does; [`crate::mission::landscape`]).
    pub landscape: Option<std::sync::Arc<crate::mission::landscape::LandscapeSetup>>,
    /// There, the truth's moistures by place (the loop's run drew them from its seed).
    pub place_moisture: Option<std::sync::Arc<crate::fire::place_moisture::PlaceMoisture>>,
}

/// Everything a forecast needs.
#[derive(Debug, Clone)]
pub struct ForecastConfig {
    /// Start ring, absolute m.
    pub start_ring: Vec<Point>,
    /// The other fires' start rings, absolute m (empty: one fire). Every member carries every
    /// fire; a member's fires merge where they meet (with an assimilated start, beside its
    /// members' own rings).
    pub more_fires: Vec<Vec<Point>>,
    /// Start time, min since ignition.
    pub start_t_min: f64,
    pub horizon_min: f64,
    pub members: usize,
    pub seed: u64,
    pub perturb: PerturbationSpec,
    /// The forecast's (unperturbed) input fields.
    pub inputs: FireInputs,
    pub truth: Option<TruthSpec>,
    pub step: StepParams,
    /// Cell of the kernel's input grid, m.
    pub field_cell_m: f64,
    /// Re-sample the inputs this often, min (0: every step).
    pub field_refresh_min: f64,
    /// Cell of the output grids, m.
    pub grid_cell_m: f64,
    /// Rasterise fronts this often, min (the resolution of arrival times).
    pub snapshot_every_min: f64,
    /// Start from an assimilated ensemble (a monitoring run's members, each with its own ring and
    /// parameters) instead of perturbing `start_ring`: `members` and `perturb` are then unused
    /// and `inputs` must be the fields the parameters correct (the run's historical fields).
    pub assimilated: Option<crate::ensemble::from_monitor::AssimilatedStart>,
    /// How long the assimilated parameters stay true (see [`crate::assimilation::memory`]);
    /// unused without `assimilated`.
    pub memory: ParameterMemory,
    /// When the learned global wind offsets are redrawn around zero at once, and with what
    /// spread (the historical wind's turns; [`crate::assimilation::turns`]); unused without
    /// `assimilated`.
    pub turns: crate::assimilation::turns::TurnPlan,
    /// Assets (absolute m) whose arrival times to report, at the snapshots' resolution.
    pub assets: Vec<Asset>,
    /// Observed perimeters and hotspots to assimilate, sorted by time (`forecast --observe`);
    /// they need `assimilated` (learnable parameters).
    pub observations: Vec<TimedObservation>,
    pub observe: ObserveSettings,
}

/// The assimilated parameters relax toward their prior this often, min of forecast time (the
/// relaxation is exact for any interval; this only sets how finely the members follow it).
pub const RELAX_EVERY_MIN: f64 = 5.0;

/// A contour level's polygons.
#[derive(Debug, Clone)]
pub struct LevelPolygons {
    pub level: f64,
    pub polygons: Vec<Polygon>,
}

/// What a forecast produced.
#[derive(Debug, Clone)]
pub struct ForecastResult {
    pub backend: &'static str,
    pub adapter: Option<AdapterSummary>,
    pub members: usize,
    pub steps: usize,
    pub end_t_min: f64,
    /// The output grid (whole domain) and the window (c0, c1, r0, r1) worth writing.
    pub grid: GridSpec,
    pub window: (usize, usize, usize, usize),
    /// Burn probability at the horizon, whole grid.
    pub probability: Vec<f32>,
    /// Arrival-time quantile grids (min since ignition; NaN where fewer than q·M members
    /// arrived), one per level of [`LEVELS`].
    pub arrival_quantiles: Vec<(f64, Vec<f32>)>,
    pub truth_arrival_min: Option<Vec<f32>>,
    pub contours: Vec<LevelPolygons>,
    /// The true fires at the horizon (one ring each), where the truth is known.
    pub truth_final: Option<Vec<Vec<Point>>>,
    pub skill: Option<Skill>,
    /// The skill at every whole 30 min of lead time before the horizon and at the horizon
    /// (empty without a truth).
    pub leads: Vec<LeadSkill>,
    pub timings: Timings,
    /// Rasterising and accumulating the output grids, s.
    pub accumulate_s: f64,
    /// The true fire's f64 steps, s.
    pub truth_s: f64,
    /// Wall time of the ensemble's steps and field sampling, s.
    pub ensemble_s: f64,
    pub wall_s: f64,
    pub vertex_steps: u64,
    /// Vertex count of the members at the end (min, mean, max).
    pub final_vertices: (usize, f64, usize),
    /// Per asset of the config, in its order: probability of reaching it and arrival quantiles at
    /// [`LEVELS`].
    pub assets: Vec<AssetResult>,
    /// One per observation assimilated (`observations` of the config), in time order.
    pub analyses: Vec<AnalysisReport>,
    /// Where members learn their fuel choices from the observations: whether their latent
    /// values are a loop's (its state's) rather than drawn within each choice's interval (None:
    /// they learn none).
    pub fuel_latents_carried: Option<bool>,
}

/// Lead times scored before the horizon: every whole this many minutes after the start.
pub const LEAD_EVERY_MIN: f64 = 30.0;

/// The skill of a forecast at one lead time (the scores of [`Skill`] as of then: cells burned by
/// then, arrival times censored at then).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LeadSkill {
    /// Minutes after the start.
    pub lead_min: f64,
    /// Minutes since ignition.
    pub t_min: f64,
    #[serde(flatten)]
    pub skill: Skill,
}

/// A time that k steps of Δt put within 1e-9 min of a whole minute (240 steps of 1800/62 s:
/// 239.99999999999997 min), reported as that minute.
fn whole_minute_snapped(t_min: f64) -> f64 {
    let r = t_min.round();
    if (t_min - r).abs() < 1e-9 {
        r
    } else {
        t_min
    }
}

/// Step k (of Δt = `dt_min`) ends a whole multiple of [`LEAD_EVERY_MIN`] after the start.
fn lead_step(k: usize, dt_min: f64) -> bool {
    let whole = |j: usize| (j as f64 * dt_min / LEAD_EVERY_MIN + 1e-9).floor();
    k >= 1 && whole(k) > whole(k - 1)
}

/// What the accumulated snapshots say now: the window worth writing, the probability contours
/// and, given the truth's ring now, the skill.
struct Scored {
    window: (usize, usize, usize, usize),
    contours: Vec<LevelPolygons>,
    skill: Option<Skill>,
}

fn score_now(acc: &ArrivalAccumulator, probability: &[f32], truth_rings: Option<&[Vec<Point>]>) -> Scored {
    let grid = acc.grid;
    let observed: Vec<bool> = match &acc.truth_arrival_min {
        Some(ta) => ta.iter().map(|v| !v.is_nan()).collect(),
        None => vec![false; grid.len()],
    };
    let active: Vec<bool> = probability.iter().zip(&observed).map(|(&p, &o)| p > 0.0 || o).collect();
    let window = active_window(&grid, |i| active[i], 2);
    let (c0, c1, r0, r1) = window;
    let sub = grid.crop(c0, c1, r0, r1);
    let mut sub_p = Vec::with_capacity(sub.len());
    for r in r0..r1 {
        sub_p.extend_from_slice(&probability[r * grid.nx + c0..r * grid.nx + c1]);
    }
    // the region {p ≥ q}: a hair below q so that cells at exactly q are inside
    let contours: Vec<LevelPolygons> = LEVELS
        .iter()
        .map(|&q| LevelPolygons { level: q, polygons: contour_polygons(&sub, &sub_p, q - 1e-6) })
        .collect();
    let skill = truth_rings.map(|tr| {
        let (b, bref, n) = brier(probability, &observed, &active);
        let rel = reliability(probability, &observed, &active, 10);
        let p50 = &contours.iter().find(|c| c.level == 0.5).expect("P50 level").polygons;
        let (s, a50, at) = sorensen_of_fires(p50, tr);
        let crps = acc.crps_min();
        let crps_mean =
            if n > 0 { (0..grid.len()).filter(|&i| active[i]).map(|i| crps[i]).sum::<f64>() / n as f64 } else { 0.0 };
        Skill {
            active_cells: n,
            brier: b,
            brier_reference: bref,
            reliability: rel,
            sorensen_p50: s,
            crps_arrival_min: crps_mean,
            true_area_m2: at,
            p50_area_m2: a50,
        }
    });
    Scored { window, contours, skill }
}

/// Build the ensemble of a forecast (members drawn, fields sampled at the start time).
pub fn build_ensemble(cfg: &ForecastConfig) -> Ensemble {
    let origin = centroid(&cfg.start_ring);
    if let Some(a) = &cfg.assimilated {
        let p = &a.parameters;
        let members = (0..p.members()).map(|m| p.member32(m)).collect();
        let g = cfg.step.domain_m;
        let grid = sample_grid(&cfg.inputs, origin, g, cfg.field_cell_m, cfg.start_t_min);
        let mut ens =
            Ensemble::new(&cfg.start_ring, cfg.start_t_min, origin, members, p.lattice32(origin), grid, cfg.step);
        for (local, ring) in ens.rings.iter_mut().zip(&a.rings) {
            let mut r = ring.clone();
            crate::geometry::make_ccw(&mut r);
            *local = r.iter().map(|q| [(q.x - origin.x) as f32, (q.y - origin.y) as f32]).collect();
        }
        return ens.with_more_fires(&cfg.more_fires);
    }
    let members = (0..cfg.members as u64).map(|m| draw_member(&cfg.perturb, cfg.seed, m).to_gpu()).collect();
    let g = cfg.step.domain_m;
    let noise = draw_noise(&cfg.perturb, cfg.seed, cfg.members, -origin.x, -origin.y, g, g);
    let grid = sample_grid(&cfg.inputs, origin, g, cfg.field_cell_m, cfg.start_t_min);
    Ensemble::new(&cfg.start_ring, cfg.start_t_min, origin, members, noise, grid, cfg.step)
        .with_more_fires(&cfg.more_fires)
}

/// Run a forecast on `backend`.
pub fn run_forecast(cfg: &ForecastConfig, backend: &mut Backend) -> Result<ForecastResult> {
    run_forecast_with(cfg, backend, None)
}

/// Run a forecast on `backend`, on a landscape when `land` is given (the kernel's landscape
/// mode; `cfg`'s rings, domain and wind fields then in the landscape forecast's frame, and the
/// output cells that cannot burn masked: see [`crate::ensemble::landscape_forecast`]).
// Long by design: the forecast's loop (refresh fields, step, snapshot into the accumulators) with its timing; its parts share a dozen locals.
pub fn run_forecast_with(
    cfg: &ForecastConfig,
    backend: &mut Backend,
    land: Option<&crate::ensemble::landscape_forecast::LandscapeForecast>,
) -> Result<ForecastResult> {
    let wall = Instant::now();
    let t_fields = Instant::now();
    let mut ens = build_ensemble(cfg);
    // on a landscape with learnable members: each member's [ln dead, ln live] moisture factor
    // per moisture group, which observations correct beside the parameters
    let mut moisture_ln: Vec<Vec<f64>> = Vec::new();
    // on a landscape: each member's (dead, live) moisture factors on the base moistures in force
    // (a weather stream's period's), one pair per moisture group, member-major; kept to set the
    // moistures again when the period changes
    let mut moisture_factors: Vec<(f64, f64)> = Vec::new();
    // on a landscape with fuel swaps and observations: the members' fuel choices as latent
    // values the observations update with the moisture factors (`fuel_swap::LatentChoices`)
    let mut fuel_latent: Option<crate::ensemble::fuel_swap::LatentChoices> = None;
    let mut fuel_latents_carried = None;
    if let Some(l) = land {
        l.attach(&mut ens, cfg.seed);
        // a continuation of the loop: the fuel models its members burned, as its state says
        let kept =
            cfg.assimilated.as_ref().and_then(|a| a.fuel_choices.as_ref()).filter(|c| c.len() == ens.members.len());
        if let (Some(c), Some(el)) = (kept, ens.land.as_mut().filter(|el| !el.bed_rows.is_empty())) {
            el.bed_rows = crate::ensemble::fuel_swap::bed_rows_of_choices(&el.layers, c);
        }
        let (n, groups) = (ens.members.len(), l.moisture_groups());
        // a continuation of the loop: the moistures its members learned
        let learned =
            cfg.assimilated.as_ref().and_then(|a| a.moisture_factors.as_ref()).filter(|f| f.len() == n * groups);
        moisture_factors = match learned {
            Some(f) => f.clone(),
            None => (0..n as u64).flat_map(|m| l.member_factors(cfg.seed, m)).collect(),
        };
        if learned.is_some() {
            let now = l.moisture_at(cfg.start_t_min);
            l.set_moistures(&mut ens, &now, &now, &moisture_factors);
        }
        if cfg.assimilated.is_some() && !cfg.observations.is_empty() {
            moisture_ln = moisture_factors
                .chunks(groups)
                .map(|pairs| pairs.iter().flat_map(|&(d, lv)| [d.ln(), lv.ln()]).collect())
                .collect();
            if let Some(el) = ens.land.as_ref().filter(|_| !l.fuel_choices_kept) {
                // each model's choices ordered by rate at the moisture forecast and the
                // forecast's wind at the start
                let c = centroid(&cfg.start_ring);
                let u20 = cfg.inputs.wind_speed_m_per_s.value(c.x, c.y, cfg.start_t_min);
                let base = l.moisture_at(cfg.start_t_min).default;
                let (p, n) = (l.fuel_swap_probability, ens.members.len());
                fuel_latent = crate::ensemble::fuel_swap::LatentChoices::ordered_by_rate(
                    &el.layers,
                    &el.bed_rows,
                    n,
                    cfg.seed,
                    p,
                    &l.custom_fuels,
                    &base,
                    u20,
                );
                // a continuation of a loop that learned them: its values and orders, where they
                // are of the same models and choices
                let carried = cfg.assimilated.as_ref().and_then(|a| a.fuel_latents.as_ref());
                if let Some(fl) = fuel_latent.as_mut() {
                    fuel_latents_carried = Some(carried.is_some_and(|c| fl.take_carried(&c.codes, &c.orders, &c.z)));
                }
            }
        }
    }
    ens.timings.fields_s += t_fields.elapsed().as_secs_f64();
    let p = cfg.step;
    let dt_min = p.dt_s / 60.0;
    let steps = step_count(cfg.horizon_min, p.dt_s);
    let every = step_count(cfg.snapshot_every_min, p.dt_s).max(1);
    let refresh = step_count(cfg.field_refresh_min, p.dt_s).max(1);
    let grid = GridSpec::covering_domain(p.domain_m, cfg.grid_cell_m);
    let burnable = land.map(|l| l.burnable_mask(&grid));
    // fastest spread any member can have: max R of the grid × largest R factor × largest noise
    let largest_factor = |ens: &Ensemble| {
        let f = ens.members.iter().map(|m| m.ros_factor).fold(0.0f32, f32::max)
            * ens.noise.as_ref().map_or(1.0, |n| n.factors.iter().copied().fold(0.0f32, f32::max));
        f as f64
    };
    let mut factor = largest_factor(&ens);
    // the assimilated parameters, relaxing toward their prior as the forecast runs
    let mut learned = cfg.assimilated.as_ref().map(|a| {
        let relax = Relaxation::new(a.prior, cfg.memory, &a.parameters, cfg.seed);
        (a.parameters.clone(), relax)
    });
    let relax_every = step_count(RELAX_EVERY_MIN, p.dt_s).max(1);
    let max_ros =
        |g: &crate::ensemble::kernel::layout::FieldGrid| g.cells.iter().map(|c| c[0]).fold(0.0f32, f32::max) as f64;
    let mut reach_m_per_min = max_ros(&ens.grid) * factor;
    let mut acc = ArrivalAccumulator::new(grid, ens.members.len(), &LEVELS, cfg.truth.is_some());
    let mut assets = AssetTracker::new(&cfg.assets, ens.members.len(), cfg.truth.is_some());
    let mut truth = cfg.truth.as_ref().map(|t| (LoopFires::new(t.rings.clone(), cfg.start_t_min), &t.inputs));
    let mut truth_on_land = cfg
        .truth
        .as_ref()
        .and_then(|t| t.landscape.as_deref().map(|l| (l, t.place_moisture.as_ref())))
        .map(|(l, place)| (l.model(place), l.fronts_params(p.rediscretise), l));
    let per_min = step_count(1.0, p.dt_s).max(1);
    let (mut accumulate_s, mut truth_s, mut ensemble_s) = (0.0, 0.0, 0.0);
    let mut leads: Vec<LeadSkill> = Vec::new();
    let (mut next_obs, mut analyses) = (0usize, Vec::new());
    // the next forget time of the direction and of the speed offsets (`cfg.turns`)
    let mut next_forget = (0usize, 0usize);

    let snapshot = |ens: &Ensemble,
                    truth: &Option<(LoopFires, &FireInputs)>,
                    acc: &mut ArrivalAccumulator,
                    assets: &mut AssetTracker,
                    t: f64| {
        let rings = ens.member_rings_abs();
        let truth_rings = truth.as_ref().map(|(f, _)| f.rings.as_slice());
        acc.add_snapshot(t, &rings, truth_rings);
        assets.snapshot(t, &rings, truth_rings);
    };
    let t = Instant::now();
    snapshot(&ens, &truth, &mut acc, &mut assets, cfg.start_t_min);
    accumulate_s += t.elapsed().as_secs_f64();

    for k in 1..=steps {
        let t_step = Instant::now();
        let t_now = cfg.start_t_min + (k - 1) as f64 * dt_min;
        if let Some((params, relax)) = learned.as_mut() {
            let relax_due = k > 1 && (k - 1) % relax_every == 0;
            // a turn of the historical wind at which a learned offset is redrawn (`cfg.turns`:
            // at the start for one the loop had not re-learned; later ones with `yes`)
            let due = |times: &[f64], next: &mut usize| {
                let at = *next;
                while times.get(*next).is_some_and(|&t| t <= t_now + 0.5 * dt_min) {
                    *next += 1;
                }
                *next > at
            };
            let direction = due(&cfg.turns.direction_forget_min, &mut next_forget.0);
            let speed = due(&cfg.turns.speed_forget_min, &mut next_forget.1);
            if relax_due || direction || speed {
                let t = Instant::now();
                if relax_due {
                    relax.relax(params, relax_every as f64 * dt_min);
                }
                // around zero, with the regime error's spread the loop measured (else the prior's)
                let prior = relax.prior();
                let dir_sd = cfg.turns.direction_redraw_sd_deg.unwrap_or(prior.wind_dir_std_deg).to_radians();
                let speed_sd = cfg.turns.speed_redraw_sd_m_per_s.unwrap_or(prior.wind_speed_std_m_per_s);
                relax.forget_wind(params, direction.then_some(dir_sd), speed.then_some(speed_sd));
                ens.members = (0..params.members()).map(|m| params.member32(m)).collect();
                ens.noise = params.lattice32(ens.origin);
                factor = largest_factor(&ens);
                reach_m_per_min = max_ros(&ens.grid) * factor;
                ens.timings.fields_s += t.elapsed().as_secs_f64();
            }
        }
        // observations due by now (a file's perimeters and hotspots; they need learnable
        // parameters, which every ensemble with observations has: see the CLI)
        while let (Some(o), Some((params, _))) = (cfg.observations.get(next_obs), learned.as_mut()) {
            if o.t_min > t_now + 0.5 * dt_min {
                break;
            }
            next_obs += 1;
            let t = Instant::now();
            let fronts = ens.member_rings_abs();
            // the extra globals: the moisture factors (every probe teaches them all), then the
            // fuel choices' values (each probe its own fuel's)
            let moisture_dims = moisture_ln.first().map_or(0, Vec::len);
            let mut extra = moisture_ln.clone();
            if let Some(fl) = &fuel_latent {
                extra.iter_mut().zip(&fl.z).for_each(|(e, z)| e.extend_from_slice(z));
            }
            let code_at = |q: Point| {
                let (el, o) = (ens.land.as_ref(), ens.origin);
                el.and_then(|el| el.layers.fuel_code_at([(q.x - o.x) as f32, (q.y - o.y) as f32])).unwrap_or(0)
            };
            let weights = |q: Point| -> Vec<f64> {
                let Some(fl) = &fuel_latent else { return Vec::new() };
                std::iter::repeat_n(1.0, moisture_dims).chain(fl.weights(&[code_at(q)])).collect()
            };
            let (front, mut report) = analyse_weighted(params, &mut extra, &fronts, o, &cfg.observe, &weights);
            for (m, e) in moisture_ln.iter_mut().zip(&extra) {
                m.copy_from_slice(&e[..moisture_dims]);
            }
            if let (Some(fl), Some(el)) = (fuel_latent.as_mut(), ens.land.as_mut()) {
                fl.set_from(&extra, moisture_dims);
                fl.apply(&el.layers, &mut el.bed_rows);
                report.fuel_choice_shares = Some(
                    fl.shares()
                        .into_iter()
                        .map(|(c, b)| (c.to_string(), b.into_iter().map(|(b, s)| (b.to_string(), s)).collect()))
                        .collect(),
                );
            }
            ens.members = (0..params.members()).map(|m| params.member32(m)).collect();
            ens.noise = params.lattice32(ens.origin);
            if let (Some(l), Some(el), false) = (land, ens.land.as_mut(), moisture_ln.is_empty()) {
                // within 3 prior σ of the moisture forecast, as in the loop (the time step and
                // the kernel's reach were sized for that)
                let lim = 3.0 * l.moisture_log_std;
                moisture_ln.iter_mut().flatten().for_each(|v| *v = v.clamp(-lim, lim));
                moisture_factors =
                    moisture_ln.iter().flat_map(|f| f.chunks(2).map(|p| (p[0].exp(), p[1].exp()))).collect();
                let base = l.moisture_at(t_now).default;
                el.moisture = moisture_factors
                    .iter()
                    .map(|&(d, lv)| crate::ensemble::landscape_forecast::moisture_with_factors(&base, d, lv))
                    .collect();
                // over members and moisture groups
                let n = moisture_factors.len() as f64;
                report.mean_moisture_factors = Some([
                    moisture_factors.iter().map(|f| f.0).sum::<f64>() / n,
                    moisture_factors.iter().map(|f| f.1).sum::<f64>() / n,
                ]);
                let codes = &l.moisture_group_codes;
                if !codes.is_empty() {
                    let members = (moisture_factors.len() / codes.len()) as f64;
                    let of_model = |g: usize| moisture_factors.iter().skip(g).step_by(codes.len());
                    report.mean_moisture_factors_by_model = Some(
                        codes
                            .iter()
                            .enumerate()
                            .map(|(g, c)| {
                                let dead = of_model(g).map(|f| f.0).sum::<f64>() / members;
                                let live = of_model(g).map(|f| f.1).sum::<f64>() / members;
                                (c.to_string(), [dead, live])
                            })
                            .collect(),
                    );
                }
            }
            match front {
                FrontCorrection::Keep => {}
                FrontCorrection::Every(rings) => {
                    let all = (0..ens.members.len()).map(|m| (m, rings.clone())).collect();
                    ens.set_member_fronts(all);
                }
                FrontCorrection::Members(grown) => ens.set_member_fronts(grown),
            }
            factor = largest_factor(&ens);
            reach_m_per_min = max_ros(&ens.grid) * factor;
            analyses.push(report);
            ens.timings.fields_s += t.elapsed().as_secs_f64();
        }
        // a weather stream's new period: its moistures, and its wind sampled now
        let weather_changed = k > 1 && land.is_some_and(|l| l.weather_changes_in(t_now - dt_min, t_now));
        if let Some(l) = land.filter(|l| k > 1 && l.moisture_period(t_now) != l.moisture_period(t_now - dt_min)) {
            let t = Instant::now();
            l.set_moistures(&mut ens, &l.moisture_at(t_now - dt_min), &l.moisture_at(t_now), &moisture_factors);
            l.set_site_ratios(&mut ens, t_now);
            ens.timings.fields_s += t.elapsed().as_secs_f64();
        }
        if k > 1 && ((k - 1) % refresh == 0 || weather_changed) {
            let t = Instant::now();
            // Only the cells the fronts can reach before the next refresh: their bounding box
            // grown by twice the fastest head spread seen in the grid (with the largest member
            // factors) over the refresh interval, and at least 500 m.
            if let Some((lo, hi)) = ens.bbox_abs() {
                let margin = (2.0 * reach_m_per_min * (refresh as f64 * dt_min)).max(500.0);
                let (lo, hi) =
                    (crate::math::pt(lo.x - margin, lo.y - margin), crate::math::pt(hi.x + margin, hi.y + margin));
                if resample_window(&cfg.inputs, &mut ens.grid, lo, hi, t_now) {
                    ens.grid_changed();
                    reach_m_per_min = max_ros(&ens.grid) * factor;
                }
            }
            ens.timings.fields_s += t.elapsed().as_secs_f64();
        }
        // outside a burn period the fronts hold
        if land.is_none_or(|l| l.burning(t_now)) {
            ens.step(backend)?;
        }
        ensemble_s += t_step.elapsed().as_secs_f64();
        let t_next = cfg.start_t_min + k as f64 * dt_min;
        ens.t_min = t_next;
        if let Some((front, inputs)) = truth.as_mut() {
            let t = Instant::now();
            match truth_on_land.as_mut() {
                None => front.step_on_fields(inputs, &p),
                Some((fire, params, l)) => {
                    // the wind once a minute, at whole minutes since ignition (as in the loop)
                    let k_abs = (t_now * 60.0 / p.dt_s).round() as usize;
                    if k == 1 || k_abs.is_multiple_of(per_min) {
                        fire.set_field_wind(l.wind_of(inputs));
                    }
                    // (outside the loop's burn periods the truth holds, as the members do)
                    if l.burning(t_now) {
                        crate::mission::landscape::step_fires(front, fire, l.origin(), p.dt_s, params);
                    }
                }
            }
            front.t_min = t_next;
            truth_s += t.elapsed().as_secs_f64();
        }
        let lead_min = whole_minute_snapped(k as f64 * dt_min);
        let at_lead = k < steps && lead_step(k, dt_min);
        if k % every == 0 || k == steps || at_lead {
            let t = Instant::now();
            snapshot(&ens, &truth, &mut acc, &mut assets, t_next);
            if let (true, Some((front, _))) = (at_lead, truth.as_ref()) {
                let scored = score_now(&acc, &acc.probability(), Some(&front.rings));
                let t_min = whole_minute_snapped(t_next);
                leads.extend(scored.skill.map(|skill| LeadSkill { lead_min, t_min, skill }));
            }
            accumulate_s += t.elapsed().as_secs_f64();
        }
    }

    let t = Instant::now();
    let mut probability = acc.probability();
    if let Some(mask) = &burnable {
        // ground that cannot burn did not (a vertex may end a step inside it)
        for (i, _) in mask.iter().enumerate().filter(|(_, &b)| !b) {
            probability[i] = 0.0;
            acc.quantile_min.iter_mut().for_each(|q| q[i] = f32::NAN);
        }
    }
    let Scored { window, contours, skill } =
        score_now(&acc, &probability, truth.as_ref().map(|(f, _)| f.rings.as_slice()));
    let truth_final = truth.as_ref().map(|(f, _)| f.rings.clone());
    accumulate_s += t.elapsed().as_secs_f64();
    let mut nv: Vec<usize> = vec![0; ens.members.len()];
    for (k, r) in ens.rings.iter().enumerate() {
        nv[ens.member_of_ring(k)] += r.len();
    }
    let final_vertices = (
        nv.iter().copied().min().unwrap_or(0),
        nv.iter().sum::<usize>() as f64 / nv.len().max(1) as f64,
        nv.iter().copied().max().unwrap_or(0),
    );
    Ok(ForecastResult {
        backend: backend.name(),
        adapter: backend.adapter(),
        members: ens.members.len(),
        steps,
        end_t_min: whole_minute_snapped(cfg.start_t_min + steps as f64 * dt_min),
        grid,
        window,
        arrival_quantiles: LEVELS.iter().copied().zip(acc.quantile_min.iter().cloned()).collect(),
        truth_arrival_min: acc.truth_arrival_min.clone(),
        probability,
        contours,
        truth_final,
        leads: {
            leads.extend(skill.clone().map(|skill| LeadSkill {
                lead_min: whole_minute_snapped(steps as f64 * dt_min),
                t_min: whole_minute_snapped(cfg.start_t_min + steps as f64 * dt_min),
                skill,
            }));
            leads
        },
        skill,
        timings: ens.timings,
        accumulate_s,
        truth_s,
        ensemble_s,
        wall_s: wall.elapsed().as_secs_f64(),
        vertex_steps: ens.vertex_steps,
        final_vertices,
        assets: assets.results(&LEVELS),
        analyses,
        fuel_latents_carried,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whole minutes reached by steps that do not divide them exactly read as whole minutes;
    /// other times, and the paper's 5-s steps, are left as they are.
    #[test]
    fn step_times_at_whole_minutes_are_whole() {
        let dt_min = 1800.0 / 62.0 / 60.0;
        assert_ne!(496.0 * dt_min, 240.0, "the case this is for");
        assert_eq!(whole_minute_snapped(496.0 * dt_min), 240.0);
        assert_eq!(whole_minute_snapped(495.0 * dt_min), 495.0 * dt_min);
        for k in 0..10_000u32 {
            let t = k as f64 * (5.0 / 60.0);
            assert!(whole_minute_snapped(t) == t || (t - t.round()).abs() < 1e-9, "{k}");
        }
        assert!(whole_minute_snapped(f64::NAN).is_nan());
    }
}
