//! The Huygens step on a slope, as FARSITE does it (Finney 1998, RMRS-RP-4): the spread ellipse
//! lies on the slope plane, and its horizontal projection moves the vertex.
//!
//! A plane slope of angle φ rising toward the horizontal unit vector d (the upslope direction,
//! opposite the aspect) maps a horizontal displacement v onto the surface distance
//! S·v = v + (1/cos φ − 1)(d·v)·d: across the slope lengths stay, along it they grow by
//! 1/cos φ. Rates of spread from Rothermel's model are surface rates, so the ellipse E lives in
//! these surface coordinates, and the horizontal burned region after Δt is K ⊕ Δt·S⁻¹E.
//!
//! For one vertex this means: map the horizontal chord q_{i+1} − q_{i−1} by S (the surface
//! tangent), take Richards' support point of E for that tangent (eq. 3 in surface coordinates),
//! and map it back by S⁻¹ = v + (cos φ − 1)(d·v)·d. The tangent's normal on the surface is
//! S⁻¹ of the horizontal normal, so the point found is the support point of S⁻¹E in the
//! horizontal normal's direction: the projected Minkowski oracle holds step by step.
//!
//! The direction of maximum spread from Rothermel's wind–slope vectoring is a map azimuth (as
//! BehavePlus and FARSITE report it); the ellipse's axis on the surface is S of that horizontal
//! direction.

use crate::fire::ellipse::EllipseParams;
use crate::fire::richards::spread_rate_sc;
use crate::math::Vector;

/// A plane slope: upslope unit vector and cos φ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopePlane {
    /// Horizontal unit vector pointing upslope (x east, y north).
    pub upslope: Vector,
    /// cos φ, φ the slope angle; 1 on flat ground.
    pub cos_slope: f64,
}

impl SlopePlane {
    /// Flat ground.
    pub const FLAT: SlopePlane = SlopePlane { upslope: Vector::new(0.0, 1.0), cos_slope: 1.0 };

    /// The plane of a slope in percent facing `aspect_deg` (downslope, clockwise from north).
    /// Non-finite or non-positive slopes read as flat.
    pub fn new(slope_pct: f64, aspect_deg: f64) -> Self {
        if !(slope_pct > 0.0) || !slope_pct.is_finite() || !aspect_deg.is_finite() {
            return Self::FLAT;
        }
        let tan = slope_pct / 100.0;
        // upslope is the aspect + 180°; clockwise from north: (sin, cos)
        let (s, c) = (aspect_deg + 180.0).to_radians().sin_cos();
        Self { upslope: Vector::new(s, c), cos_slope: 1.0 / (1.0 + tan * tan).sqrt() }
    }

    /// True on flat ground (the projection is the identity).
    pub fn is_flat(&self) -> bool {
        self.cos_slope == 1.0
    }

    /// Horizontal displacement → surface coordinates (S·v).
    #[inline]
    pub fn to_surface(&self, v: Vector) -> Vector {
        v + (1.0 / self.cos_slope - 1.0) * self.upslope.dot(&v) * self.upslope
    }

    /// Surface coordinates → horizontal displacement (S⁻¹·v).
    #[inline]
    pub fn to_horizontal(&self, v: Vector) -> Vector {
        v + (self.cos_slope - 1.0) * self.upslope.dot(&v) * self.upslope
    }
}

/// The ellipse of one place on the ground: its surface spread rates, the map azimuth of the head
/// (as the unit vector (sin, cos) of the direction, clockwise from north), the slope plane, and
/// where the canopy can carry a crown fire, the crown fire's ellipse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundEllipse {
    pub ellipse: EllipseParams,
    /// (sin, cos) of the head's map azimuth.
    pub heading: (f64, f64),
    pub plane: SlopePlane,
    /// The crown fire a fast enough surface fire lights here (`None`: surface fire only).
    pub crown: Option<CrownEllipse>,
}

/// A crown fire beside the surface one, as FARSITE moves its vertices: a vertex whose surface
/// fire travels at least `initiation_ros_m_per_min` (Van Wagner's critical intensity over the
/// heat per unit area: the rate at which its fireline intensity lights the crowns) moves with the
/// crown fire's ellipse instead. The test is per vertex, in the direction it travels, so a
/// crowning head keeps surface-fire flanks and back where those are too slow to crown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrownEllipse {
    /// The crown fire's rates (same heading and plane as the surface ellipse), m/min.
    pub ellipse: EllipseParams,
    /// Surface rate of travel from which the crowns ignite, m/min on the surface.
    pub initiation_ros_m_per_min: f64,
}

impl GroundEllipse {
    /// An ellipse on flat ground heading toward `heading_rad` (clockwise from north).
    pub fn flat(ellipse: EllipseParams, heading_rad: f64) -> Self {
        Self { ellipse, heading: heading_rad.sin_cos(), plane: SlopePlane::FLAT, crown: None }
    }

    /// Horizontal spread-rate vector (m/min) of a vertex with horizontal chord (x_s, y_s): the
    /// surface ellipse's, or the crown ellipse's where the surface rate reaches its initiation.
    #[inline]
    pub fn spread_rate(&self, xs: f64, ys: f64) -> Vector {
        self.spread_rate_and_crowning(xs, ys).0
    }

    /// [`Self::spread_rate`], and whether the vertex moves as a crown fire.
    #[inline]
    pub fn spread_rate_and_crowning(&self, xs: f64, ys: f64) -> (Vector, bool) {
        let (s, c) = self.heading;
        // in surface coordinates on a slope (the identity on flat ground)
        let (chord, (s, c)) = if self.plane.is_flat() {
            (Vector::new(xs, ys), (s, c))
        } else {
            let axis = self.plane.to_surface(Vector::new(s, c));
            let n = axis.norm();
            (self.plane.to_surface(Vector::new(xs, ys)), if n > 0.0 { (axis.x / n, axis.y / n) } else { (s, c) })
        };
        let [mut x, mut y] = spread_rate_sc(chord.x, chord.y, &self.ellipse, s, c);
        let crown = self.crown.as_ref().filter(|k| x.hypot(y) >= k.initiation_ros_m_per_min);
        if let Some(k) = crown {
            [x, y] = spread_rate_sc(chord.x, chord.y, &k.ellipse, s, c);
        }
        let v = Vector::new(x, y);
        (if self.plane.is_flat() { v } else { self.plane.to_horizontal(v) }, crown.is_some())
    }

    /// The horizontal spread-rate vector (m/min) of a front whose outward normal is the horizontal
    /// unit vector `n` ([`Self::spread_rate`] of a counter-clockwise ring's vertex with that
    /// normal), and whether it moves as a crown fire there.
    pub fn crossing(&self, n: Vector) -> (Vector, bool) {
        // a CCW ring's outward normal is the chord turned clockwise: chord = n turned anticlockwise
        self.spread_rate_and_crowning(-n.y, n.x)
    }

    /// Support function of the projected surface ellipse S⁻¹E for a horizontal unit direction n:
    /// how far a point ignition's surface fire reaches in direction n per minute (the analytic
    /// oracle; a crown fire's reach is not one ellipse's).
    pub fn support_m_per_min(&self, n: Vector) -> f64 {
        // h_{S⁻¹E}(n) = h_E(S⁻¹ n) (S symmetric), in surface coordinates
        let m = self.plane.to_horizontal(n);
        let axis = self.plane.to_surface(Vector::new(self.heading.0, self.heading.1));
        let w = axis / axis.norm();
        let along = m.dot(&w);
        let across = m.x * w.y - m.y * w.x;
        let e = &self.ellipse;
        e.c * along + (e.b * e.b * along * along + e.a * e.a * across * across).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upslope_head_moves_by_cos_slope() {
        // 100 % slope facing south: upslope is north; φ = 45°
        let p = SlopePlane::new(100.0, 180.0);
        assert!((p.upslope - Vector::new(0.0, 1.0)).norm() < 1e-12);
        assert!((p.cos_slope - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        let g =
            GroundEllipse { ellipse: EllipseParams::new(10.0, 0.0, 8.0), heading: (0.0, 1.0), plane: p, crown: None };
        // north vertex of a CCW ring: chord points west
        let v = g.spread_rate(-2.0, 0.0);
        assert!((v.y - 10.0 * p.cos_slope).abs() < 1e-9 && v.x.abs() < 1e-9, "{v:?}");
        // east vertex: chord north; across the slope the rate is the surface rate
        let e = g.spread_rate(0.0, 2.0);
        assert!((e.x - 10.0).abs() < 1e-9, "{e:?}");
    }

    #[test]
    fn flat_plane_is_identity() {
        let p = SlopePlane::new(0.0, 90.0);
        assert!(p.is_flat());
        let v = Vector::new(3.0, -4.0);
        assert_eq!(p.to_surface(v), v);
        let q = SlopePlane::new(35.0, 123.0);
        assert!((q.to_horizontal(q.to_surface(v)) - v).norm() < 1e-12);
    }

    #[test]
    fn rate_is_the_support_point_of_the_projected_ellipse() {
        // for every chord direction, the rate's component along the outward normal equals the
        // projected ellipse's support function, and no other point of it reaches further
        let g = GroundEllipse {
            ellipse: EllipseParams::new(12.0, 4.0, 8.0),
            heading: 0.6f64.sin_cos(),
            plane: SlopePlane::new(60.0, 250.0),
            crown: None,
        };
        for k in 0..72 {
            let a = k as f64 * 5f64.to_radians();
            let chord = Vector::new(a.cos(), a.sin());
            let normal = Vector::new(chord.y, -chord.x); // right of the chord: outward for CCW
            let v = g.spread_rate(chord.x, chord.y);
            let h = g.support_m_per_min(normal);
            assert!((v.dot(&normal) - h).abs() < 1e-9 * h.max(1.0), "k={k}: {} vs {h}", v.dot(&normal));
        }
    }

    #[test]
    fn only_vertices_fast_enough_to_light_the_crowns_move_as_crown_fire() {
        // surface head 2 m/min, back 0.5; crowns light from 1.5 m/min of travel; crown head 20
        let surface = EllipseParams::from_head_and_lb(2.0, 1.3);
        let crown = EllipseParams::from_head_and_lb(20.0, 2.8);
        let g = GroundEllipse {
            ellipse: surface,
            heading: (0.0, 1.0), // north
            plane: SlopePlane::FLAT,
            crown: Some(CrownEllipse { ellipse: crown, initiation_ros_m_per_min: 1.5 }),
        };
        let surface_only = GroundEllipse { crown: None, ..g };
        let crown_only = GroundEllipse { ellipse: crown, crown: None, ..g };
        // head (chord west on a CCW ring: normal north), flank (normal east), back (normal south)
        let head = g.spread_rate(-1.0, 0.0);
        assert!((head - crown_only.spread_rate(-1.0, 0.0)).norm() < 1e-12 && (head.y - 20.0).abs() < 1e-9);
        let flank = g.spread_rate(0.0, 1.0);
        assert_eq!(flank, surface_only.spread_rate(0.0, 1.0));
        assert!(flank.norm() < 1.5);
        assert_eq!(g.spread_rate(1.0, 0.0), surface_only.spread_rate(1.0, 0.0));
        // the switch sits where the surface rate of travel crosses the initiation rate
        let mut switched = 0;
        for k in 0..360 {
            let a = (k as f64).to_radians();
            let (xs, ys) = (a.cos(), a.sin());
            let v = surface_only.spread_rate(xs, ys);
            let crowned = g.spread_rate(xs, ys) != v;
            assert_eq!(crowned, v.norm() >= 1.5, "k {k}");
            switched += crowned as usize;
        }
        assert!(switched > 20 && switched < 340, "{switched}");
        // the rate a front moves along its normal reports which fire moved it
        let (v, crowned) = g.crossing(Vector::new(0.0, 1.0));
        assert_eq!((v.y, crowned), (20.0, true), "{v:?}");
        let (v, crowned) = g.crossing(Vector::new(1.0, 0.0));
        assert!(!crowned && (v.x - surface_only.support_m_per_min(Vector::new(1.0, 0.0))).abs() < 1e-9);
    }
}
