//! Error metrics between an estimated and the true perimeter (paper eqs. 7–8, Fig. 3) and the
//! scores that complement them.
//!
//! - [`eps_d`]: the paper's ε_d, midpoint-normal distances (`normal_line`), with a
//!   length-weighted variant and a count of nearest-point fallbacks.
//! - [`symmetric_mean_distance`], [`hausdorff`]: two-sided curve distances (`distance`).
//! - [`sorensen`], [`jaccard`]: overlap of the burned regions (`area`).
//! - [`score`]: all of them for one (estimate, truth) pair, indexing each ring once.
//!
//! All queries against a perimeter go through [`SegmentIndex`], an `f64` BVH over its
//! segments, so one ε_d call costs O(N log M) for N estimate and M truth vertices.

pub mod area;
pub mod distance;
pub mod normal_line;

pub use area::{area_scores, jaccard, sorensen, AreaScores};
pub use distance::{hausdorff, nearest_distance, symmetric_mean_distance};
pub use normal_line::{eps_d, eps_d_indexed, eps_d_of_fires, segment_distances, SegmentDistance};

use crate::geometry::SegmentIndex;
use crate::math::Point;

/// ε_d of one estimate against the truth at one time, plus companions.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct PerimeterError {
    /// Paper eq. (8): mean over the estimate's segments of |κ̂_i − κ_i|, m.
    pub eps_d_m: f64,
    /// The same distances weighted by segment length, m.
    pub length_weighted_m: f64,
    /// How many segments fell back to the nearest point because the normal line missed.
    pub fallbacks: usize,
    /// Number of segments N_d.
    pub segments: usize,
}

/// Every metric of one estimate against the truth at one time.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct PerimeterScores {
    /// Paper eq. (8) and its length-weighted variant.
    pub error: PerimeterError,
    /// Symmetric mean distance, m.
    pub smd_m: f64,
    /// Hausdorff distance (vertex + edge-midpoint sampled), m.
    pub hausdorff_m: f64,
    /// Sørensen and Jaccard of the burned regions.
    pub area: AreaScores,
}

/// All metrics of `estimate` against `truth`. To score several estimates against one truth,
/// index the truth once and call [`score_indexed`].
pub fn score(estimate: &[Point], truth: &[Point]) -> PerimeterScores {
    score_indexed(estimate, truth, &SegmentIndex::from_ring(truth))
}

/// [`score`] with the truth already indexed (`truth_idx` must be `SegmentIndex::from_ring(truth)`).
pub fn score_indexed(estimate: &[Point], truth: &[Point], truth_idx: &SegmentIndex) -> PerimeterScores {
    let est_idx = SegmentIndex::from_ring(estimate);
    let (smd_m, hausdorff_m) = distance::smd_and_hausdorff_indexed(estimate, &est_idx, truth, truth_idx);
    PerimeterScores {
        error: eps_d_indexed(estimate, truth_idx),
        smd_m,
        hausdorff_m,
        area: area_scores(estimate, truth),
    }
}

/// [`score_indexed`] of an estimate of several separate fires against a truth of several
/// (`truth_idx` must index every true ring, [`SegmentIndex::from_rings`]); one ring each is
/// [`score_indexed`].
pub fn score_of_fires(estimate: &[Vec<Point>], truth: &[Vec<Point>], truth_idx: &SegmentIndex) -> PerimeterScores {
    if let ([e], [t]) = (estimate, truth) {
        return score_indexed(e, t, truth_idx);
    }
    let est: Vec<&[Point]> = estimate.iter().map(Vec::as_slice).collect();
    let tru: Vec<&[Point]> = truth.iter().map(Vec::as_slice).collect();
    let est_idx = SegmentIndex::from_rings(&est);
    let (smd_m, hausdorff_m) = distance::smd_and_hausdorff_of_fires(&est, &est_idx, &tru, truth_idx);
    PerimeterScores {
        error: normal_line::eps_d_of_fires(&est, truth_idx),
        smd_m,
        hausdorff_m,
        area: area::area_scores_of_fires(&est, &tru),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    #[test]
    fn score_agrees_with_the_single_metrics() {
        let truth = regular_polygon(pt(10_000.0, 10_000.0), 500.0, 300);
        let est = regular_polygon(pt(10_050.0, 10_000.0), 450.0, 120);
        let s = score(&est, &truth);
        assert_eq!(s.error, eps_d(&est, &truth));
        assert_eq!(s.smd_m, symmetric_mean_distance(&est, &truth));
        assert_eq!(s.hausdorff_m, hausdorff(&est, &truth));
        assert_eq!(s.area.sorensen, sorensen(&est, &truth));
        assert!(s.hausdorff_m >= s.smd_m && s.smd_m > 0.0);
    }

    #[test]
    fn several_fires_are_scored_as_one_burned_region() {
        let (a, b) = (pt(0.0, 0.0), pt(3000.0, 0.0));
        let truth = vec![regular_polygon(a, 200.0, 240), regular_polygon(b, 200.0, 240)];
        let idx = SegmentIndex::from_rings(&[&truth[0], &truth[1]]);
        let same = score_of_fires(&truth, &truth, &idx);
        assert!(same.smd_m < 1e-9 && same.hausdorff_m < 1e-9 && (same.area.sorensen - 1.0).abs() < 1e-9);
        // an estimate that knows only the first fire: half the burned ground, the second fire
        // ~3 km from anything estimated
        let one = vec![truth[0].clone()];
        let s = score_of_fires(&one, &truth, &idx);
        assert!((s.area.sorensen - 2.0 / 3.0).abs() < 1e-6 && (s.area.jaccard - 0.5).abs() < 1e-6, "{s:?}");
        assert!(s.hausdorff_m > 2500.0 && s.error.eps_d_m < 1e-6, "eq. (8) looks from the estimate only");
        // one ring each is score_indexed
        let t0 = SegmentIndex::from_ring(&truth[0]);
        let shifted = vec![regular_polygon(pt(30.0, 0.0), 180.0, 100)];
        assert_eq!(score_of_fires(&shifted, &one, &t0), score_indexed(&shifted[0], &truth[0], &t0));
    }
}
