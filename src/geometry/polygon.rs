//! A polygon with holes: the shape of a burned region that is more than one ring.

use crate::geometry::ring::signed_area;
use crate::math::Point;

/// A polygon: an outer ring (CCW) and its holes (CW).
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    pub outer: Vec<Point>,
    pub holes: Vec<Vec<Point>>,
}

impl Polygon {
    /// Area of the outer ring minus the holes, m².
    pub fn area_m2(&self) -> f64 {
        signed_area(&self.outer) + self.holes.iter().map(|h| signed_area(h)).sum::<f64>()
    }
}
