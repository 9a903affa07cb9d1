//! A forecast on a landscape: the ensemble's kernel in its landscape mode (Rothermel surface
//! fire per vertex from the landscape's fuels and terrain, [`crate::ensemble::kernel::land`]),
//! each member with its own fuel moistures (the base moistures times a dead and a live factor,
//! log-normal with mean 1) and its own wind speed and direction offsets (the forecast's
//! existing perturbations).
//!
//! The forecast's frame: metres east and north of the landscape's south-west corner (the
//! ensemble's domain [0, G]², G the longer side), so outputs shift by that corner to the
//! landscape's CRS. Output cells that cannot burn (their centre on a non-burnable landscape cell
//! or off the landscape) are masked: burn probability 0, no arrival time. Without crown fire
//! (the kernel models surface fire only) and with one set of moistures for every fuel model.

use crate::behave::surface::FuelMoisture;
use crate::ensemble::engine::{Ensemble, EnsembleLand};
use crate::ensemble::kernel::land::{LandscapeLayers, MemberMoisture32, NO_FUEL};
use crate::ensemble::rng::{streams, CounterRng};
use crate::fire::landscape_model::LandscapeOptions;
use crate::geometry::grid::GridSpec;
use crate::landscape::Landscape;
use crate::math::{pt, Point};

/// What a forecast on a landscape adds to a [`crate::ensemble::forecast::ForecastConfig`] (whose
/// rings, domain and wind fields are then in this forecast's frame).
#[derive(Debug, Clone)]
pub struct LandscapeForecast<'a> {
    pub land: &'a Landscape,
    pub options: LandscapeOptions,
    /// The base moistures, %.
    pub moisture: FuelMoisture,
    /// σ of ln(moisture factor) per member, for the dead and the live classes (drawn apart).
    pub moisture_log_std: f64,
}

impl LandscapeForecast<'_> {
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
        let mut r = CounterRng::new(seed, m, streams::MOISTURE);
        let (z1, z2) = (r.normal(), r.normal());
        ((s * z1 - 0.5 * s * s).exp(), (s * z2 - 0.5 * s * s).exp())
    }

    /// Every member's moistures.
    pub fn member_moistures(&self, seed: u64, members: usize) -> Vec<MemberMoisture32> {
        (0..members as u64)
            .map(|m| {
                let (d, l) = self.moisture_factors(seed, m);
                let b = &self.moisture;
                MemberMoisture32::from_pct(&FuelMoisture {
                    m1h_pct: b.m1h_pct * d,
                    m10h_pct: b.m10h_pct * d,
                    m100h_pct: b.m100h_pct * d,
                    herb_pct: b.herb_pct * l,
                    woody_pct: b.woody_pct * l,
                })
            })
            .collect()
    }

    /// Put the ensemble's kernel in landscape mode (its origin is in the forecast's frame).
    pub fn attach(&self, ens: &mut Ensemble, seed: u64) {
        let f = self.frame_origin();
        let origin_crs = pt(f.x + ens.origin.x, f.y + ens.origin.y);
        let layers = LandscapeLayers::from_landscape(self.land, origin_crs, &self.options);
        let moisture = self.member_moistures(seed, ens.members.len());
        ens.land = Some(EnsembleLand { layers, version: 1, moisture });
    }

    /// For each cell of an output grid in the forecast's frame: whether its centre can burn.
    pub fn burnable_mask(&self, grid: &GridSpec) -> Vec<bool> {
        let f = self.frame_origin();
        let layers = LandscapeLayers::from_landscape(self.land, f, &self.options);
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
