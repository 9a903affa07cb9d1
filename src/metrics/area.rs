//! Area-overlap scores of two burned regions: Sørensen (Dice) and Jaccard indices.
//!
//! |A ∩ B| and |A ∪ B| both come from `geometry::boolean` (non-zero fill), and |A| + |B| is
//! taken as |A ∪ B| + |A ∩ B| (inclusion–exclusion), so the two scores are consistent with each
//! other and stay within [0, 1] even for rings that are not simple.

use crate::geometry::boolean::{overlay, region_area, BoolOp, Fill};
use crate::math::Point;

/// Both overlap scores and the areas they come from.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct AreaScores {
    /// 2|A∩B| / (|A| + |B|), in [0, 1].
    pub sorensen: f64,
    /// |A∩B| / |A∪B|, in [0, 1].
    pub jaccard: f64,
    /// |A∩B|, m².
    pub intersection_m2: f64,
    /// |A∪B|, m².
    pub union_m2: f64,
}

/// Sørensen and Jaccard of the regions bounded by rings `a` and `b`. Two regions of zero area
/// count as agreeing perfectly (both scores 1); rings with non-finite coordinates give NaN.
pub fn area_scores(a: &[Point], b: &[Point]) -> AreaScores {
    area_scores_of_fires(&[a], &[b])
}

/// [`area_scores`] of two burned regions of several separate fires each (outer rings).
pub fn area_scores_of_fires(a: &[&[Point]], b: &[&[Point]]) -> AreaScores {
    let finite = |rs: &[&[Point]]| rs.iter().all(|r| r.iter().all(|p| p.x.is_finite() && p.y.is_finite()));
    if !finite(a) || !finite(b) {
        return AreaScores { sorensen: f64::NAN, jaccard: f64::NAN, intersection_m2: f64::NAN, union_m2: f64::NAN };
    }
    // Fewer than 3 vertices bound no area; i_overlay is not asked about them.
    let subj: Vec<&[Point]> = a.iter().copied().filter(|r| r.len() >= 3).collect();
    let clip: Vec<&[Point]> = b.iter().copied().filter(|r| r.len() >= 3).collect();
    let inter = if subj.is_empty() || clip.is_empty() {
        0.0
    } else {
        region_area(&overlay(&subj, &clip, BoolOp::Intersection, Fill::NonZero))
    };
    let union = if subj.is_empty() && clip.is_empty() {
        0.0
    } else {
        region_area(&overlay(&subj, &clip, BoolOp::Union, Fill::NonZero))
    };
    if union <= 0.0 {
        return AreaScores { sorensen: 1.0, jaccard: 1.0, intersection_m2: 0.0, union_m2: 0.0 };
    }
    let inter = inter.clamp(0.0, union);
    AreaScores {
        sorensen: 2.0 * inter / (union + inter),
        jaccard: inter / union,
        intersection_m2: inter,
        union_m2: union,
    }
}

/// Sørensen index 2|A∩B| / (|A| + |B|) of the burned regions (see [`area_scores`]).
///
/// ```
/// use firefront::math::pt;
/// use firefront::metrics::sorensen;
/// let a = [pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)];
/// let b = [pt(1.0, 0.0), pt(3.0, 0.0), pt(3.0, 2.0), pt(1.0, 2.0)];
/// assert!((sorensen(&a, &b) - 0.5).abs() < 1e-9);
/// ```
pub fn sorensen(a: &[Point], b: &[Point]) -> f64 {
    area_scores(a, b).sorensen
}

/// Jaccard index |A∩B| / |A∪B| of the burned regions (see [`area_scores`]).
pub fn jaccard(a: &[Point], b: &[Point]) -> f64 {
    area_scores(a, b).jaccard
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    fn square(x0: f64, y0: f64, side: f64) -> Vec<Point> {
        vec![pt(x0, y0), pt(x0 + side, y0), pt(x0 + side, y0 + side), pt(x0, y0 + side)]
    }

    /// Side-2 squares overlapping in a unit square: |A∩B| = 1, |A| + |B| = 8, |A∪B| = 7.
    #[test]
    fn overlapping_squares_by_hand() {
        let s = area_scores(&square(0.0, 0.0, 2.0), &square(1.0, 1.0, 2.0));
        assert!((s.sorensen - 2.0 / 8.0).abs() < 1e-9, "{s:?}");
        assert!((s.jaccard - 1.0 / 7.0).abs() < 1e-9, "{s:?}");
        // Orientation of the rings does not matter.
        let mut cw = square(1.0, 1.0, 2.0);
        cw.reverse();
        assert!((sorensen(&square(0.0, 0.0, 2.0), &cw) - 0.25).abs() < 1e-9);
    }

    #[test]
    fn nested_disjoint_identical() {
        let big = regular_polygon(pt(0.0, 0.0), 100.0, 200);
        let small = regular_polygon(pt(0.0, 0.0), 50.0, 200);
        // Nested discs: ratio of areas r² = ¼, Sørensen = 2·¼/(1 + ¼) = 0.4, Jaccard = ¼.
        assert!((sorensen(&big, &small) - 0.4).abs() < 1e-6);
        assert!((jaccard(&big, &small) - 0.25).abs() < 1e-6);
        assert_eq!(sorensen(&square(0.0, 0.0, 1.0), &square(5.0, 5.0, 1.0)), 0.0);
        assert!((sorensen(&big, &big) - 1.0).abs() < 1e-9 && (jaccard(&big, &big) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn degenerate_inputs() {
        assert_eq!(sorensen(&[], &[]), 1.0);
        assert_eq!(sorensen(&square(0.0, 0.0, 1.0), &[]), 0.0);
        assert_eq!(jaccard(&[pt(0.0, 0.0)], &square(0.0, 0.0, 1.0)), 0.0);
        assert!(sorensen(&[pt(f64::NAN, 0.0), pt(1.0, 0.0), pt(0.0, 1.0)], &square(0.0, 0.0, 1.0)).is_nan());
    }
}
