//! Polygon booleans through `i_overlay`, the one adapter to it: its types stay in this file.
//!
//! Loop clipping (the positive-winding region of a tangled front, its union with the previous
//! front), perimeter fusion and the area metrics (Sørensen, Jaccard) all come through here.

use crate::geometry::ring::signed_area;
use crate::math::{pt, Point};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::overlay::{FloatOverlay, OverlayOptions};

/// A region: shapes, each an outer ring followed by its holes.
pub type Region = Vec<Vec<Vec<Point>>>;

/// Which boolean of subject and clip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoolOp {
    Union,
    Intersection,
    Difference,
}

/// Which points a set of rings covers: winding number ≠ 0, or > 0 (a counter-clockwise front's
/// burned ground, without its reversed swallowtails).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fill {
    NonZero,
    Positive,
}

fn raw(rings: &[&[Point]]) -> Vec<Vec<[f64; 2]>> {
    rings.iter().map(|r| r.iter().map(|p| [p.x, p.y]).collect()).collect()
}

fn to_points(shapes: Vec<Vec<Vec<[f64; 2]>>>) -> Region {
    shapes
        .into_iter()
        .map(|s| s.into_iter().map(|c| c.into_iter().map(|p| pt(p[0], p[1])).collect()).collect())
        .collect()
}

fn fill_rule(f: Fill) -> FillRule {
    match f {
        Fill::NonZero => FillRule::NonZero,
        Fill::Positive => FillRule::Positive,
    }
}

/// `op` of subject rings and clip rings, each side filled by `fill`.
pub fn overlay(subject: &[&[Point]], clip: &[&[Point]], op: BoolOp, fill: Fill) -> Region {
    let rule = match op {
        BoolOp::Union => OverlayRule::Union,
        BoolOp::Intersection => OverlayRule::Intersect,
        BoolOp::Difference => OverlayRule::Difference,
    };
    let options = OverlayOptions::<f64>::ogc();
    let shapes = FloatOverlay::with_subj_and_clip_custom(&raw(subject), &raw(clip), options, Default::default())
        .overlay(rule, fill_rule(fill));
    to_points(shapes)
}

/// The region of positive winding number of a set of rings, as shapes (outer ring first,
/// then holes), outers counter-clockwise.
pub fn positive_region(rings: &[&[Point]]) -> Region {
    let options = OverlayOptions::<f64>::ogc();
    let shapes = FloatOverlay::with_subj_custom(&raw(rings), options, Default::default())
        .overlay(OverlayRule::Subject, FillRule::Positive);
    to_points(shapes)
}

/// Area of a region (outer areas minus holes), m².
pub fn region_area(region: &Region) -> f64 {
    region
        .iter()
        .map(|shape| {
            shape
                .iter()
                .enumerate()
                .map(|(k, c)| if k == 0 { signed_area(c).abs() } else { -signed_area(c).abs() })
                .sum::<f64>()
        })
        .sum()
}

/// Area of the intersection of two rings, m².
pub fn intersection_area(a: &[Point], b: &[Point]) -> f64 {
    region_area(&overlay(&[a], &[b], BoolOp::Intersection, Fill::NonZero))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    #[test]
    fn overlapping_squares() {
        let a = vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)];
        let b = vec![pt(1.0, 1.0), pt(3.0, 1.0), pt(3.0, 3.0), pt(1.0, 3.0)];
        assert!((intersection_area(&a, &b) - 1.0).abs() < 1e-6);
        let u = overlay(&[&a], &[&b], BoolOp::Union, Fill::NonZero);
        assert!((region_area(&u) - 7.0).abs() < 1e-6);
        let d = overlay(&[&a], &[&b], BoolOp::Difference, Fill::NonZero);
        assert!((region_area(&d) - 3.0).abs() < 1e-6);
    }
}
