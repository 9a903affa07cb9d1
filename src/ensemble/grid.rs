//! Output grids of a forecast: accumulating, snapshot by
//! snapshot, how many members have burned each cell (→ burn probability, arrival-time
//! quantiles, and the CRPS of arrival time against the truth).
//!
//! Grids are in the domain's local metres (x east, y north from the south-west corner); a cell
//! is burned by a ring when its centre is inside the ring (even-odd rule). A member's arrival time
//! at a cell is the first snapshot time at which the cell is inside its front, so arrival times
//! have the resolution of the snapshot interval.

use crate::geometry::grid::{rasterize, GridSpec};
use crate::math::Point;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, Ordering};

/// Per-member record of which cells have burned.
#[derive(Debug, Clone)]
struct Bits(Vec<u64>);

impl Bits {
    fn new(n: usize) -> Self {
        Bits(vec![0; n.div_ceil(64)])
    }
    #[inline]
    fn test_and_set(&mut self, i: usize) -> bool {
        let (w, b) = (i / 64, 1u64 << (i % 64));
        let was = self.0[w] & b != 0;
        self.0[w] |= b;
        was
    }
}

/// Streaming accumulation of arrivals over snapshots.
#[derive(Debug)]
pub struct ArrivalAccumulator {
    pub grid: GridSpec,
    pub members: usize,
    /// Quantile levels of arrival time (e.g. 0.1, 0.5, 0.9).
    pub levels: Vec<f64>,
    seen: Vec<Bits>,
    count: Vec<AtomicU32>,
    /// Per level, the first snapshot time at which at least ⌈q·M⌉ members had burned the cell
    /// (NaN until then).
    pub quantile_min: Vec<Vec<f32>>,
    /// The truth's arrival time, min (NaN while unburned), when a truth is given.
    pub truth_arrival_min: Option<Vec<f32>>,
    /// Per cell ∫ (F(t) − H(t))² dt so far, min (F: ensemble CDF of arrival, H: truth's step).
    crps_sum: Vec<f64>,
    last_t_min: Option<f64>,
    pub snapshot_times_min: Vec<f64>,
}

impl ArrivalAccumulator {
    /// An accumulator for `members` members, with a truth to score against when `with_truth`.
    pub fn new(grid: GridSpec, members: usize, levels: &[f64], with_truth: bool) -> Self {
        let n = grid.len();
        Self {
            grid,
            members,
            levels: levels.to_vec(),
            seen: (0..members).map(|_| Bits::new(n)).collect(),
            count: (0..n).map(|_| AtomicU32::new(0)).collect(),
            quantile_min: levels.iter().map(|_| vec![f32::NAN; n]).collect(),
            truth_arrival_min: with_truth.then(|| vec![f32::NAN; n]),
            crps_sum: if with_truth { vec![0.0; n] } else { Vec::new() },
            last_t_min: None,
            snapshot_times_min: Vec::new(),
        }
    }

    /// Record the members' fronts (absolute m) and the truth's (its fires) at time `t_min`.
    pub fn add_snapshot(&mut self, t_min: f64, fronts: &[Vec<Vec<Point>>], truth: Option<&[Vec<Point>]>) {
        let g = self.grid;
        // CRPS: F and H held their previous values over [last_t, t).
        if let (Some(t_prev), Some(ta)) = (self.last_t_min, &self.truth_arrival_min) {
            let dt = t_min - t_prev;
            let m = self.members as f64;
            self.crps_sum.par_iter_mut().zip(self.count.par_iter()).zip(ta.par_iter()).with_min_len(4096).for_each(
                |((s, c), &tt)| {
                    let f = c.load(Ordering::Relaxed) as f64 / m;
                    let h = if tt.is_nan() { 0.0 } else { 1.0 };
                    *s += (f - h) * (f - h) * dt;
                },
            );
        }
        let count = &self.count;
        self.seen.par_iter_mut().zip(fronts.par_iter()).for_each(|(bits, rings)| {
            // (a member's fires, one after another: a cell counts once)
            for ring in rings {
                rasterize(ring, &g, |r, c0, c1| {
                    for c in c0..c1 {
                        let i = r * g.nx + c;
                        if !bits.test_and_set(i) {
                            count[i].fetch_add(1, Ordering::Relaxed);
                        }
                    }
                });
            }
        });
        if let (Some(ta), Some(truth)) = (self.truth_arrival_min.as_mut(), truth) {
            for ring in truth {
                rasterize(ring, &g, |r, c0, c1| {
                    for v in &mut ta[r * g.nx + c0..r * g.nx + c1] {
                        if v.is_nan() {
                            *v = t_min as f32;
                        }
                    }
                });
            }
        }
        let m = self.members;
        for (q, grid) in self.levels.iter().zip(self.quantile_min.iter_mut()) {
            let need = ((q * m as f64).ceil() as u32).max(1);
            grid.par_iter_mut().zip(count.par_iter()).with_min_len(4096).for_each(|(v, c)| {
                if v.is_nan() && c.load(Ordering::Relaxed) >= need {
                    *v = t_min as f32;
                }
            });
        }
        self.last_t_min = Some(t_min);
        self.snapshot_times_min.push(t_min);
    }

    /// Members that have burned each cell so far.
    pub fn counts(&self) -> Vec<u32> {
        self.count.iter().map(|c| c.load(Ordering::Relaxed)).collect()
    }

    /// Burn probability so far.
    pub fn probability(&self) -> Vec<f32> {
        let m = self.members.max(1) as f32;
        self.count.iter().map(|c| c.load(Ordering::Relaxed) as f32 / m).collect()
    }

    /// Per-cell CRPS of arrival time, min (empty without a truth).
    pub fn crps_min(&self) -> &[f64] {
        &self.crps_sum
    }
}

/// Bounding box `(c0, c1, r0, r1)` (exclusive ends) of the cells where `keep` holds, grown by
/// `margin` cells and clipped to the grid; the whole grid when no cell qualifies.
pub fn active_window(g: &GridSpec, keep: impl Fn(usize) -> bool, margin: usize) -> (usize, usize, usize, usize) {
    let (mut c0, mut c1, mut r0, mut r1) = (usize::MAX, 0, usize::MAX, 0);
    for r in 0..g.ny {
        for c in 0..g.nx {
            if keep(r * g.nx + c) {
                c0 = c0.min(c);
                c1 = c1.max(c + 1);
                r0 = r0.min(r);
                r1 = r1.max(r + 1);
            }
        }
    }
    if c0 == usize::MAX {
        return (0, g.nx, 0, g.ny);
    }
    (c0.saturating_sub(margin), (c1 + margin).min(g.nx), r0.saturating_sub(margin), (r1 + margin).min(g.ny))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    #[test]
    fn quantiles_probability_and_crps_by_hand() {
        // 4 members on a 1-cell-wide strip: member k burns cell c at snapshot k ≥ c.
        let g = GridSpec { nx: 4, ny: 1, x0_m: 0.0, y0_m: 0.0, cell_m: 1.0 };
        let mut acc = ArrivalAccumulator::new(g, 4, &[0.5], true);
        let strip = |x1: f64| vec![pt(0.0, 0.0), pt(x1, 0.0), pt(x1, 1.0), pt(0.0, 1.0)];
        for k in 0..3 {
            let t = k as f64 * 10.0;
            // member m's front reaches x = 1 + k + m (so larger m burns earlier)
            let rings: Vec<Vec<Vec<Point>>> = (0..4).map(|m| vec![strip((1 + k + m) as f64)]).collect();
            acc.add_snapshot(t, &rings, Some(&[strip(1.0 + k as f64)]));
        }
        let p = acc.probability();
        assert_eq!(p, vec![1.0, 1.0, 1.0, 0.75]);
        // cell 2: arrivals 0 (m=2,3), 10 (m=1), 20 (m=0) → median arrival 0 (2 of 4 at t=0)
        assert_eq!(acc.quantile_min[0][2], 0.0);
        assert_eq!(acc.quantile_min[0][3], 10.0); // m=3 at 0, m=2 at 10
                                                  // truth: cell c burns at 10·c (c ≤ 2), cell 3 never
        let ta = acc.truth_arrival_min.as_ref().unwrap();
        assert_eq!(ta[..3], [0.0, 10.0, 20.0]);
        assert!(ta[3].is_nan());
        // CRPS cell 1: F = 0.75 on [0,10) (m=1,2,3 burned at 0), 1 on [10,20); H = 0, then 1
        // → 0.75²·10 + 0 = 5.625
        assert!((acc.crps_min()[1] - 5.625).abs() < 1e-9, "{}", acc.crps_min()[1]);
    }

    /// A member of two fires burns the cells of both, and a cell both cover counts once.
    #[test]
    fn a_member_of_several_fires_counts_each_cell_once() {
        let g = GridSpec { nx: 4, ny: 1, x0_m: 0.0, y0_m: 0.0, cell_m: 1.0 };
        let mut acc = ArrivalAccumulator::new(g, 2, &[0.5], false);
        let cells = |x0: f64, x1: f64| vec![pt(x0, 0.0), pt(x1, 0.0), pt(x1, 1.0), pt(x0, 1.0)];
        // member 0: fires over cells 0–1 and 1–2 (overlapping at 1); member 1: cell 3
        acc.add_snapshot(0.0, &[vec![cells(0.0, 2.0), cells(1.0, 3.0)], vec![cells(3.0, 4.0)]], None);
        assert_eq!(acc.probability(), vec![0.5, 0.5, 0.5, 0.5]);
    }
}
