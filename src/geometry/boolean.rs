//! Polygon booleans on rings (union, intersection, difference) through `i_overlay`.
//!
//! Used by perimeter fusion and by area metrics (Sørensen, Jaccard).

use crate::geometry::clip::to_points;
use crate::geometry::ring::signed_area;
use crate::math::Point;
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::overlay::{FloatOverlay, OverlayOptions};

/// A region: shapes, each an outer ring followed by its holes.
pub type Region = Vec<Vec<Vec<Point>>>;

fn raw(rings: &[&[Point]]) -> Vec<Vec<[f64; 2]>> {
    rings.iter().map(|r| r.iter().map(|p| [p.x, p.y]).collect()).collect()
}

/// Apply `rule` to subject rings and clip rings (non-zero fill).
pub fn overlay(subject: &[&[Point]], clip: &[&[Point]], rule: OverlayRule) -> Region {
    let options = OverlayOptions::<f64>::ogc();
    let shapes = FloatOverlay::with_subj_and_clip_custom(&raw(subject), &raw(clip), options, Default::default())
        .overlay(rule, FillRule::NonZero);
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
    region_area(&overlay(&[a], &[b], OverlayRule::Intersect))
}

pub use i_overlay::core::overlay_rule::OverlayRule as Rule;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    #[test]
    fn overlapping_squares() {
        let a = vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)];
        let b = vec![pt(1.0, 1.0), pt(3.0, 1.0), pt(3.0, 3.0), pt(1.0, 3.0)];
        assert!((intersection_area(&a, &b) - 1.0).abs() < 1e-6);
        let u = overlay(&[&a], &[&b], OverlayRule::Union);
        assert!((region_area(&u) - 7.0).abs() < 1e-6);
        let d = overlay(&[&a], &[&b], OverlayRule::Difference);
        assert!((region_area(&d) - 3.0).abs() < 1e-6);
    }
}
