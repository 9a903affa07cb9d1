//! Skill of a burn-probability forecast against the true fire.
//!
//! All cell scores are over the *active* cells: those that the truth or at least one member
//! burned by the horizon (the rest of the domain is a trivially correct 0 that would only
//! dilute the scores).
//! - Brier score: mean of (p − o)², o = 1 where the truth burned.
//! - Reliability table: per probability bin, the count, the mean forecast and the observed
//!   frequency (a reliable forecast has the two equal).
//! - Sørensen (Dice) index of the P50 region against the true burned region:
//!   2|A ∩ B| / (|A| + |B|), computed on polygons.
//! - CRPS of arrival time, min: per cell ∫ (F(t) − H(t − t_true))² dt over the forecast window,
//!   F the ensemble's CDF of arrival, H the truth's step (0 throughout where the truth never
//!   arrived); the mean over active cells.

use crate::geometry::boolean::{overlay, region_area, BoolOp, Fill};
use crate::geometry::signed_area;
use crate::geometry::Polygon;
use crate::math::Point;
use serde::Serialize;

/// One bin of a reliability table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReliabilityBin {
    pub p_lo: f64,
    pub p_hi: f64,
    pub cells: usize,
    pub mean_forecast: f64,
    pub observed_frequency: f64,
}

/// The skill scores of a forecast.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Skill {
    pub active_cells: usize,
    pub brier: f64,
    /// Brier score of the climatological forecast (the observed frequency everywhere), for scale.
    pub brier_reference: f64,
    pub reliability: Vec<ReliabilityBin>,
    pub sorensen_p50: f64,
    pub crps_arrival_min: f64,
    pub true_area_m2: f64,
    pub p50_area_m2: f64,
}

/// Brier score and its climatological reference over cells where `active`.
pub fn brier(prob: &[f32], observed: &[bool], active: &[bool]) -> (f64, f64, usize) {
    let (mut s, mut n, mut o) = (0.0, 0usize, 0usize);
    for i in 0..prob.len() {
        if active[i] {
            let d = prob[i] as f64 - observed[i] as u8 as f64;
            s += d * d;
            n += 1;
            o += observed[i] as usize;
        }
    }
    if n == 0 {
        return (0.0, 0.0, 0);
    }
    let f = o as f64 / n as f64;
    (s / n as f64, f * (1.0 - f), n)
}

/// Reliability table with `bins` equal bins over [0, 1] (p = 1 goes in the last bin).
pub fn reliability(prob: &[f32], observed: &[bool], active: &[bool], bins: usize) -> Vec<ReliabilityBin> {
    let mut cnt = vec![0usize; bins];
    let mut fsum = vec![0.0; bins];
    let mut osum = vec![0usize; bins];
    for i in 0..prob.len() {
        if active[i] {
            let p = prob[i] as f64;
            let b = ((p * bins as f64) as usize).min(bins - 1);
            cnt[b] += 1;
            fsum[b] += p;
            osum[b] += observed[i] as usize;
        }
    }
    (0..bins)
        .map(|b| ReliabilityBin {
            p_lo: b as f64 / bins as f64,
            p_hi: (b + 1) as f64 / bins as f64,
            cells: cnt[b],
            mean_forecast: if cnt[b] > 0 { fsum[b] / cnt[b] as f64 } else { f64::NAN },
            observed_frequency: if cnt[b] > 0 { osum[b] as f64 / cnt[b] as f64 } else { f64::NAN },
        })
        .collect()
}

/// Sørensen index of a set of polygons against a ring; also returns the two areas.
pub fn sorensen(polys: &[Polygon], truth: &[Point]) -> (f64, f64, f64) {
    sorensen_of_fires(polys, std::slice::from_ref(&truth))
}

/// [`sorensen`] against a truth of several separate fires (outer rings).
pub fn sorensen_of_fires<R: AsRef<[Point]>>(polys: &[Polygon], truth: &[R]) -> (f64, f64, f64) {
    let rings: Vec<&[Point]> = polys
        .iter()
        .flat_map(|p| std::iter::once(p.outer.as_slice()).chain(p.holes.iter().map(|h| h.as_slice())))
        .collect();
    let a: f64 = polys.iter().map(Polygon::area_m2).sum();
    let truth: Vec<&[Point]> = truth.iter().map(AsRef::as_ref).collect();
    let b = match truth.as_slice() {
        [one] => signed_area(one).abs(),
        more => more.iter().map(|r| signed_area(r).abs()).sum(),
    };
    if a + b <= 0.0 {
        return (1.0, a, b);
    }
    let inter =
        if rings.is_empty() { 0.0 } else { region_area(&overlay(&rings, &truth, BoolOp::Intersection, Fill::NonZero)) };
    (2.0 * inter / (a + b), a, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    #[test]
    fn brier_and_reliability_by_hand() {
        let p = [1.0f32, 0.5, 0.5, 0.0, 0.25];
        let o = [true, true, false, false, false];
        let act = [true, true, true, true, false];
        let (b, r, n) = brier(&p, &o, &act);
        assert_eq!(n, 4);
        assert!((b - (0.0 + 0.25 + 0.25 + 0.0) / 4.0).abs() < 1e-12);
        assert!((r - 0.25).abs() < 1e-12);
        let t = reliability(&p, &o, &act, 2);
        assert_eq!((t[0].cells, t[1].cells), (1, 3));
        assert!((t[1].observed_frequency - 2.0 / 3.0).abs() < 1e-12);
        assert!((t[1].mean_forecast - 2.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn sorensen_of_offset_squares() {
        let a = Polygon { outer: vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)], holes: vec![] };
        let b = vec![pt(1.0, 0.0), pt(3.0, 0.0), pt(3.0, 2.0), pt(1.0, 2.0)];
        let (s, aa, bb) = sorensen(std::slice::from_ref(&a), &b);
        assert!((s - 0.5).abs() < 1e-6 && aa == 4.0 && bb == 4.0, "{s}");
        assert!((sorensen(std::slice::from_ref(&a), &a.outer).0 - 1.0).abs() < 1e-9);
        assert_eq!(sorensen(&[], &b).0, 0.0);
    }
}
