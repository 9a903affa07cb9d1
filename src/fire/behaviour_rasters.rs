//! The rasters FARSITE and FlamMap users expect beside the perimeters: rate of spread, fireline
//! intensity, flame length and crown fire activity of the fire as it crossed each cell.
//!
//! Each burned cell is evaluated at its arrival time (its fuel, terrain, canopy and the weather
//! then), in the direction the front crossed it: the normal n = ∇T/|∇T| of the arrival-time
//! field (central differences over burned neighbours; the head direction where there is none).
//! - rate of spread: the ellipse's reach along n (its support function) on the ground surface,
//!   m/min (the head rate where the head crossed, flank and back rates elsewhere);
//! - fireline intensity (Byram): heat per unit area × that rate, plus, in crown fire, the canopy
//!   fuel burned (crown fraction burned × CBD × (CH − CBH) × 18 000 kJ/kg, Scott & Reinhardt);
//! - flame length: Byram's 0.0775·I^0.46 for surface fire, Thomas's for crown fire (as FARSITE:
//!   0.2·I^(2/3) in ft and Btu/ft/s, [`thomas_flame_length_m`]), m;
//! - crown fire activity: 0 unburned, 1 surface, 2 passive, 3 active (FlamMap's codes): surface
//!   where a front crossing in that direction moves as a surface fire (the step's own test:
//!   [`crate::fire::terrain::CrownEllipse`]); where it crowns, active if the head fire is an
//!   active crown fire and the front's rate of travel there (the moving vertex's speed, as
//!   FARSITE's grid records it) reaches Scott & Reinhardt's 3 / CBD, passive otherwise
//!   (FARSITE's grid takes 2.8 / CBD for the same split).

use crate::behave::crown::{thomas_flame_length_m, FireType};
use crate::fire::arrival::ArrivalGrid;
use crate::fire::landscape_model::LandscapeFire;
use crate::math::Vector;

/// Heat content of canopy fuel, kJ/kg (Scott & Reinhardt 2001).
const CANOPY_HEAT_KJ_PER_KG: f64 = 18_000.0;

/// Per-cell fire behaviour, row 0 north; NaN (activity 0) where the fire did not reach.
#[derive(Debug, Clone, PartialEq)]
pub struct BehaviourRasters {
    pub ros_m_per_min: Vec<f32>,
    pub fireline_intensity_kw_per_m: Vec<f32>,
    pub flame_length_m: Vec<f32>,
    pub crown_fire_activity: Vec<u8>,
}

/// The unit direction the front moved through cell (col, row): along the arrival-time gradient.
fn crossing_direction(arrival: &ArrivalGrid, col: usize, row: usize) -> Option<Vector> {
    let g = &arrival.grid;
    let t = |c: i64, r: i64| -> Option<f64> {
        if c < 0 || r < 0 || c >= g.ncols as i64 || r >= g.nrows as i64 {
            return None;
        }
        let v = arrival.t_min_at(r as usize * g.ncols + c as usize);
        (!v.is_nan()).then_some(v as f64)
    };
    let (c, r) = (col as i64, row as i64);
    let here = t(c, r)?;
    let diff = |minus: Option<f64>, plus: Option<f64>| match (minus, plus) {
        (Some(a), Some(b)) => (b - a) / 2.0,
        (None, Some(b)) => b - here,
        (Some(a), None) => here - a,
        (None, None) => 0.0,
    };
    // x grows with the column, y with the row toward the north (row − 1)
    let gx = diff(t(c - 1, r), t(c + 1, r));
    let gy = diff(t(c, r + 1), t(c, r - 1));
    let n = (gx * gx + gy * gy).sqrt();
    (n > 0.0).then(|| Vector::new(gx / n, gy / n))
}

/// The rasters of a finished run (see the module docs).
pub fn behaviour_rasters(model: &mut LandscapeFire, arrival: &ArrivalGrid) -> BehaviourRasters {
    let g = arrival.grid;
    let n = g.len();
    let mut out = BehaviourRasters {
        ros_m_per_min: vec![f32::NAN; n],
        fireline_intensity_kw_per_m: vec![f32::NAN; n],
        flame_length_m: vec![f32::NAN; n],
        crown_fire_activity: vec![0; n],
    };
    // in order of arrival, so the model enters each weather period (and conditioned-moisture
    // slot) once, not once per cell whose neighbour came from another
    let mut burned: Vec<(f32, usize)> = (0..n).map(|i| (arrival.t_min_at(i), i)).filter(|(t, _)| !t.is_nan()).collect();
    burned.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    for (t, i) in burned {
        let (col, row) = g.col_row(i);
        let v = cell_values(model, i, t as f64, false, |head| crossing_direction(arrival, col, row).unwrap_or(head))
            // burned where it cannot burn (an ignition on rock): no behaviour to report
            .unwrap_or(CellValues { activity: 1, ..CellValues::NONE });
        out.ros_m_per_min[i] = v.ros_m_per_min as f32;
        out.fireline_intensity_kw_per_m[i] = v.intensity_kw_per_m as f32;
        out.flame_length_m[i] = v.flame_length_m as f32;
        out.crown_fire_activity[i] = v.activity;
    }
    out
}

/// The head fire of every cell under one weather, as FlamMap's basic fire behaviour run
/// reports it: row 0 north; NaN (activity 0) where the cell cannot burn.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadFireRasters {
    /// Head rate of spread on the ground surface (along the slope), m/min.
    pub ros_m_per_min: Vec<f32>,
    /// Its horizontal projection (the map's rate), m/min.
    pub horizontal_ros_m_per_min: Vec<f32>,
    pub fireline_intensity_kw_per_m: Vec<f32>,
    pub flame_length_m: Vec<f32>,
    /// 0 non-burnable, 1 surface, 2 passive, 3 active.
    pub crown_fire_activity: Vec<u8>,
    /// Where the head goes TO, degrees clockwise from north (map direction).
    pub direction_max_spread_deg: Vec<f32>,
}

/// Every cell's head fire at `t_min` (its weather period): the values of [`behaviour_rasters`]
/// for a front crossing each cell in its direction of maximum spread, a crown fire at its
/// method's rate ([`LandscapeFire::method_ground_ellipse`]: a passive one as the method has it,
/// as FlamMap reports it, not at the full crown rate FARSITE moves its crowning vertices).
pub fn head_fire_rasters(model: &mut LandscapeFire, t_min: f64) -> HeadFireRasters {
    let n = model.land.grid.len();
    let mut out = HeadFireRasters {
        ros_m_per_min: vec![f32::NAN; n],
        horizontal_ros_m_per_min: vec![f32::NAN; n],
        fireline_intensity_kw_per_m: vec![f32::NAN; n],
        flame_length_m: vec![f32::NAN; n],
        crown_fire_activity: vec![0; n],
        direction_max_spread_deg: vec![f32::NAN; n],
    };
    for i in 0..n {
        if !model.burnable(i) {
            continue;
        }
        let Some(v) = cell_values(model, i, t_min, true, |head| head) else {
            continue;
        };
        out.ros_m_per_min[i] = v.ros_m_per_min as f32;
        out.horizontal_ros_m_per_min[i] = v.horizontal_ros_m_per_min as f32;
        out.fireline_intensity_kw_per_m[i] = v.intensity_kw_per_m as f32;
        out.flame_length_m[i] = v.flame_length_m as f32;
        out.crown_fire_activity[i] = v.activity;
        out.direction_max_spread_deg[i] = v.direction_deg as f32;
    }
    out
}

/// What a front crossing one cell in one direction does there.
#[derive(Debug, Clone, Copy)]
struct CellValues {
    ros_m_per_min: f64,
    horizontal_ros_m_per_min: f64,
    intensity_kw_per_m: f64,
    flame_length_m: f64,
    activity: u8,
    /// The crossing direction, degrees clockwise from north.
    direction_deg: f64,
}

impl CellValues {
    const NONE: CellValues = CellValues {
        ros_m_per_min: 0.0,
        horizontal_ros_m_per_min: 0.0,
        intensity_kw_per_m: 0.0,
        flame_length_m: 0.0,
        activity: 0,
        direction_deg: 0.0,
    };
}

/// Cell `i` at `t_min` crossed in the map direction `direction(head)` (a unit vector; `head` is
/// the cell's direction of maximum spread), the crown fire at the method's rate where
/// `method_rate`, else as the vertices move; None where the cell has no behaviour (it cannot
/// burn).
fn cell_values(
    model: &mut LandscapeFire,
    i: usize,
    t_min: f64,
    method_rate: bool,
    direction: impl FnOnce(Vector) -> Vector,
) -> Option<CellValues> {
    let cell = model.land.cell(i);
    let fire = model.cell_behavior(i, t_min)?;
    let ground =
        if method_rate { model.method_ground_ellipse(&fire, &cell) } else { model.ground_ellipse(&fire, &cell) };
    let b = &fire.behavior;
    let head_dir = Vector::new(ground.heading.0, ground.heading.1);
    let dir = direction(head_dir);
    let (velocity, crowned) = ground.crossing(dir);
    let horizontal = velocity.dot(&dir).max(0.0);
    let ros = horizontal * ground.plane.to_surface(dir).norm();
    let (activity, canopy_kj_per_m2) = match b.crown {
        Some(c) if crowned => {
            let load = cell.canopy_bulk_density_kg_per_m3 as f64
                * (cell.canopy_height_m as f64 - cell.canopy_base_height_m.max(0.0) as f64).max(0.0);
            // an active crown fire needs the canopy's mass flow, a spread of at least 3 / CBD
            // (Scott & Reinhardt): the front's rate of travel where it crossed (as FARSITE's
            // grid takes its vertices' rates); slower, the crowns torch
            let travel = ground.plane.to_surface(velocity).norm();
            let active = c.fire_type == FireType::Crowning && travel >= c.critical_active_ros_m_per_min;
            match c.fire_type {
                FireType::Crowning | FireType::Torching => {
                    (if active { 3u8 } else { 2u8 }, c.crown_fraction_burned * load * CANOPY_HEAT_KJ_PER_KG)
                }
                _ => (1u8, 0.0),
            }
        }
        _ => (1u8, 0.0),
    };
    let intensity = (b.surface.heat_per_unit_area_kj_per_m2 + canopy_kj_per_m2) * ros / 60.0;
    let flame = if activity >= 2 { thomas_flame_length_m(intensity) } else { 0.0775 * intensity.powf(0.46) };
    // x east, y north: clockwise from north is atan2(east, north)
    let direction_deg = dir.x.atan2(dir.y).to_degrees().rem_euclid(360.0);
    Some(CellValues {
        ros_m_per_min: ros,
        horizontal_ros_m_per_min: horizontal,
        intensity_kw_per_m: intensity,
        flame_length_m: flame,
        activity,
        direction_deg: if direction_deg >= 360.0 { 0.0 } else { direction_deg },
    })
}
