//! Fuel moistures that differ by place: a smooth factor on a landscape's moistures, the same for
//! the dead and the live classes, constant in time.
//!
//! The factor at a cell is exp(σ Z − σ²/2), Z a smooth unit Gaussian field
//! ([`SmoothGaussianField`], correlation length ℓ) at the cell's centre: a mean-one log-normal
//! factor, as historical D's R and U factors are. A place that is damper than the forecast (a
//! north slope, a valley bottom, shade) is damper for every fuel class there.
//!
//! Z is quantised to steps of [`Z_STEP`] within ±[`Z_MAX`] (a zone per step): the fire model
//! builds one fuel bed per (fuel model, zone), not one per cell, and the factor a zone stands for
//! is the one at its step's middle. At σ = 0.3 two neighbouring zones differ by 3 % in moisture.
//!
//! The monitoring loop on a landscape gives its truth these moistures (`monitor --landscape
//! --true-moisture-log-std σ`): a truth whose moisture error the forecast cannot know from the
//! weather, and which the members can learn only from the fronts they see.

use crate::field::gaussian::SmoothGaussianField;
use crate::field::Field;
use crate::landscape::LandscapeGrid;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The step Z is quantised to.
pub const Z_STEP: f64 = 0.1;
/// Z is clamped to ±this (the field is Gaussian: beyond 4 lies one cell in 30 000).
pub const Z_MAX: f64 = 4.0;
/// Mixed into the run's seed for the place factor (a stream of its own: the true wind's
/// variability and historical D draw from other streams of the seed).
pub const PLACE_MOISTURE_STREAM: u64 = 0x5EA7_4015_7000_0001;

/// The parameters of the place factor.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PlaceMoistureParams {
    /// σ of ln(moisture at a place / the given moisture).
    pub log_std: f64,
    /// Correlation length of Z, m.
    pub length_m: f64,
}

impl PlaceMoistureParams {
    /// The correlation length by default (historical D's).
    pub const DEFAULT_LENGTH_M: f64 = 2000.0;

    /// No factor by place (σ 0), at the default length.
    pub const OFF: Self = Self { log_std: 0.0, length_m: Self::DEFAULT_LENGTH_M };

    /// True when the factor is 1 everywhere.
    pub fn is_off(&self) -> bool {
        !(self.log_std > 0.0)
    }
}

/// The place factor of every cell of a landscape.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceMoisture {
    pub params: PlaceMoistureParams,
    /// Per cell (the landscape's row-major order): its zone.
    zone: Vec<u8>,
    /// Per zone: the factor on the moistures.
    factor: Vec<f64>,
}

/// Number of zones: the steps of [−Z_MAX, Z_MAX].
fn zones() -> usize {
    (2.0 * Z_MAX / Z_STEP).round() as usize + 1
}

impl PlaceMoisture {
    /// Draw the factor of run `seed` over `grid` (Z over the square [0, `domain_m`]² from the
    /// grid's south-west corner, as the loop's frame).
    pub fn draw(grid: &LandscapeGrid, domain_m: f64, seed: u64, params: PlaceMoistureParams) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ PLACE_MOISTURE_STREAM);
        let z = SmoothGaussianField::draw(&mut rng, domain_m, params.length_m.max(1.0), None);
        let n = zones();
        let s = params.log_std;
        let factor = (0..n).map(|k| (s * (k as f64 * Z_STEP - Z_MAX) - 0.5 * s * s).exp()).collect();
        let zone = (0..grid.len())
            .map(|i| {
                let (col, row) = grid.col_row(i);
                let (x, y) = grid.centre(col, row);
                let v = z.value(x - grid.x_min_m, y - grid.y_min_m, 0.0);
                // (a NaN cannot come from the table; it would read as the middle zone)
                let k = ((v.clamp(-Z_MAX, Z_MAX) + Z_MAX) / Z_STEP).round();
                if k.is_finite() {
                    (k as usize).min(n - 1) as u8
                } else {
                    (n / 2) as u8
                }
            })
            .collect();
        Self { params, zone, factor }
    }

    /// The zone of cell `index` (the middle one, factor exp(−σ²/2), off the grid).
    pub fn zone_of(&self, index: usize) -> u8 {
        self.zone.get(index).copied().unwrap_or((zones() / 2) as u8)
    }

    /// The factor on the moistures in zone `zone`.
    pub fn factor_of_zone(&self, zone: u8) -> f64 {
        self.factor.get(zone as usize).copied().unwrap_or(1.0)
    }

    /// The factor on the moistures of cell `index`.
    pub fn factor_at(&self, index: usize) -> f64 {
        self.factor_of_zone(self.zone_of(index))
    }

    /// The smallest and largest factor of any cell.
    pub fn factor_range(&self) -> (f64, f64) {
        let (lo, hi) = self.zone.iter().fold((u8::MAX, 0u8), |(lo, hi), &z| (lo.min(z), hi.max(z)));
        if lo > hi {
            return (1.0, 1.0);
        }
        (self.factor_of_zone(lo), self.factor_of_zone(hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> LandscapeGrid {
        LandscapeGrid { ncols: 200, nrows: 200, x_min_m: 5000.0, y_min_m: -3000.0, cell_m: 30.0 }
    }

    #[test]
    fn the_factor_is_log_normal_with_mean_one_and_smooth() {
        let g = grid();
        let p = PlaceMoistureParams { log_std: 0.3, length_m: 2000.0 };
        // over many seeds: E[factor] ≈ 1 and sd(ln factor) ≈ σ at a fixed cell
        let cell = 100 * 200 + 100;
        let logs: Vec<f64> = (0..400).map(|s| PlaceMoisture::draw(&g, 6000.0, s, p).factor_at(cell).ln()).collect();
        let mean_f = logs.iter().map(|l| l.exp()).sum::<f64>() / logs.len() as f64;
        let m = logs.iter().sum::<f64>() / logs.len() as f64;
        let sd = (logs.iter().map(|l| (l - m) * (l - m)).sum::<f64>() / (logs.len() - 1) as f64).sqrt();
        assert!((mean_f - 1.0).abs() < 0.05, "E factor {mean_f}");
        assert!((sd - 0.3).abs() < 0.04, "sd ln factor {sd}");
        // neighbours agree (ℓ = 2 km, 30-m cells), cells 3 km apart do not, on most seeds
        let pm = PlaceMoisture::draw(&g, 6000.0, 7, p);
        let near = (pm.factor_at(cell).ln() - pm.factor_at(cell + 1).ln()).abs();
        assert!(near <= 0.3 * Z_STEP + 1e-12, "neighbours one zone apart at most: {near}");
        let far: usize = (0..50)
            .filter(|&s| {
                let pm = PlaceMoisture::draw(&g, 6000.0, s, p);
                pm.zone_of(20 * 200 + 20) != pm.zone_of(120 * 200 + 120)
            })
            .count();
        assert!(far > 40, "far cells differ on {far} of 50 seeds");
    }

    #[test]
    fn drawn_from_the_seed_and_off_at_zero() {
        let g = grid();
        let p = PlaceMoistureParams { log_std: 0.3, length_m: 2000.0 };
        assert_eq!(PlaceMoisture::draw(&g, 6000.0, 3, p), PlaceMoisture::draw(&g, 6000.0, 3, p));
        assert_ne!(PlaceMoisture::draw(&g, 6000.0, 3, p), PlaceMoisture::draw(&g, 6000.0, 4, p));
        let off = PlaceMoisture::draw(&g, 6000.0, 3, PlaceMoistureParams { log_std: 0.0, ..p });
        assert!(off.params.is_off() && !p.is_off());
        assert_eq!(off.factor_range(), (1.0, 1.0));
        let (lo, hi) = PlaceMoisture::draw(&g, 6000.0, 3, p).factor_range();
        assert!(lo < 0.9 && hi > 1.1 && lo > (-0.3 * Z_MAX).exp() * 0.9, "{lo}..{hi}");
        assert_eq!(PlaceMoisture::draw(&g, 6000.0, 3, p).zone_of(usize::MAX), (zones() / 2) as u8);
    }
}
