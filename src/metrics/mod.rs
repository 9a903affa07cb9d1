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
pub use normal_line::{eps_d, eps_d_indexed, segment_distances, SegmentDistance};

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
}
