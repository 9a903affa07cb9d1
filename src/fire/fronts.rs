//! Fronts that are sets of polygons with holes: several fires, fires that merge, a front that
//! pinches into pieces, unburned islands kept as holes that burn inward.
//!
//! Every ring is stepped by the same Huygens move: outer rings are counter-clockwise and holes
//! clockwise, so the burned ground is on the left of every ring and the spread-rate vector
//! (which points to the right of the chord) moves outer rings outward and holes inward, into
//! the unburned island. The new burned region is {winding of the moved rings > 0} ∪ the region
//! before the step (burned ground stays burned), through the one polygon-boolean adapter.
//!
//! When a pocket is an island ([`Islands`]): the paper keeps only the outer perimeter, so on
//! its fields every pocket enclosed by the front burns at once (`Fill`, as `spread` and
//! `monitor` have always done). On landscapes a pocket whose area is at least `min_area_m2`
//! stays a hole (`Keep`): a lake, rock or a patch of fuel the arms closed around, which then
//! burns inward at its own rates, as FARSITE's inward fires do; smaller pockets are filled (they
//! would burn out within a step).

use crate::fire::terrain::GroundEllipse;
use crate::geometry::aabb::Aabb;
use crate::geometry::boolean::{overlay, positive_region, BoolOp, Fill};
use crate::geometry::clip::is_star_ccw;
use crate::geometry::polygon::Polygon;
use crate::geometry::rediscretise::{merge_close, split_by_eq4, split_longer_than};
use crate::geometry::ring::{perimeter_length, signed_area};
use crate::geometry::RediscretiseParams;
use crate::math::{Point, Vector};

/// Where the fire spreads how fast: the ground ellipse at a point and time, and where a vertex
/// stops on its way (non-burnable ground, barriers).
pub trait SpreadModel {
    /// The ellipse of spread rates (m/min, on the ground surface) at (x, y) at `t_min`.
    fn ellipse_at(&mut self, x_m: f64, y_m: f64, t_min: f64) -> GroundEllipse;

    /// Where a vertex moving from `from` toward `to` stops (default: it gets there).
    fn limit_move(&self, _from: Point, to: Point) -> Point {
        to
    }
}

/// The paper's fields as a spread model (flat ground, no barriers).
pub struct FieldModel<'a> {
    pub inputs: &'a crate::field::FireInputs,
    pub lb_max: f64,
}

impl SpreadModel for FieldModel<'_> {
    fn ellipse_at(&mut self, x_m: f64, y_m: f64, t_min: f64) -> GroundEllipse {
        let s = self.inputs.sample(x_m, y_m, t_min);
        let e = crate::fire::EllipseParams::new(s.ros_m_per_min, s.wind_speed_m_per_s, self.lb_max);
        GroundEllipse::flat(e, s.wind_toward_rad)
    }
}

/// Which enclosed pockets stay unburned islands (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Islands {
    /// Every pocket burns at once (the paper's rule).
    Fill,
    /// Pockets of at least this area stay holes.
    Keep { min_area_m2: f64 },
}

/// Parameters of a step of [`Fronts`] (the time step is given per step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontsParams {
    pub rediscretise: RediscretiseParams,
    /// The burnable extent; its edge is non-burnable (vertices stop there).
    pub bounds: Aabb,
    /// A cap on vertex spacing beside eq. (4), m (infinite: none).
    pub max_spacing_m: f64,
    pub islands: Islands,
}

/// The burned region at a time: polygons (outer CCW, holes CW, first vertex not repeated).
#[derive(Debug, Clone, PartialEq)]
pub struct Fronts {
    pub polygons: Vec<Polygon>,
    pub t_min: f64,
}

/// Spread-rate vectors (m/min) of every vertex, ring by ring in the order of
/// [`Fronts::rings`].
pub type Rates = Vec<Vec<Vector>>;

impl Fronts {
    /// The burned region of several ignitions (rings in either orientation; overlapping ones
    /// merge).
    pub fn from_rings(rings: &[Vec<Point>], t_min: f64) -> Self {
        let oriented: Vec<Vec<Point>> = rings
            .iter()
            .filter(|r| r.len() >= 3 && signed_area(r) != 0.0)
            .map(|r| {
                let mut r = r.clone();
                crate::geometry::make_ccw(&mut r);
                r
            })
            .collect();
        let polygons = if oriented.len() == 1 {
            vec![Polygon { outer: oriented[0].clone(), holes: Vec::new() }]
        } else {
            let refs: Vec<&[Point]> = oriented.iter().map(|r| r.as_slice()).collect();
            region_to_polygons(positive_region(&refs))
        };
        Self { polygons, t_min }
    }

    /// Every ring: each polygon's outer ring, then its holes.
    pub fn rings(&self) -> impl Iterator<Item = &Vec<Point>> {
        self.polygons.iter().flat_map(|p| std::iter::once(&p.outer).chain(p.holes.iter()))
    }

    /// Total vertex count.
    pub fn vertex_count(&self) -> usize {
        self.rings().map(|r| r.len()).sum()
    }

    /// Burned area (outer rings minus holes), m².
    pub fn area_m2(&self) -> f64 {
        self.polygons.iter().map(|p| p.area_m2()).sum()
    }

    /// Length of every ring, m.
    pub fn perimeter_m(&self) -> f64 {
        self.rings().map(|r| perimeter_length(r)).sum()
    }

    /// Spread-rate vectors at every vertex, fields sampled at the vertices at `self.t_min`.
    pub fn rates(&self, model: &mut impl SpreadModel) -> Rates {
        let t = self.t_min;
        self.rings()
            .map(|ring| {
                let n = ring.len();
                (0..n)
                    .map(|i| {
                        let q = ring[i];
                        let prev = ring[(i + n - 1) % n];
                        let next = ring[(i + 1) % n];
                        model.ellipse_at(q.x, q.y, t).spread_rate(next.x - prev.x, next.y - prev.y)
                    })
                    .collect()
            })
            .collect()
    }

    /// Move every vertex by `dt_min` × its rate (stopped where the model says and at the
    /// bounds), then loop clipping, islands and rediscretisation. `t_min` advances by `dt_min`.
    pub fn advance(&mut self, rates: &Rates, dt_min: f64, model: &impl SpreadModel, p: &FrontsParams) {
        let b = p.bounds;
        let merge = p.rediscretise.merge_fraction * p.rediscretise.omega_m;
        let moved: Vec<Vec<Point>> = self
            .rings()
            .zip(rates)
            .filter_map(|(ring, v)| {
                let m: Vec<Point> = ring
                    .iter()
                    .zip(v)
                    .map(|(&q, &r)| {
                        let to = model.limit_move(q, q + r * dt_min);
                        Point::new(to.x.clamp(b.min.x, b.max.x), to.y.clamp(b.min.y, b.max.y))
                    })
                    .collect();
                // a hole whose every point the fire reaches within the step comes out turned
                // inside out (still clockwise, so still a hole): it burned out
                (signed_area(ring) > 0.0 || !turned_inside_out(ring, &m)).then(|| merge_close(&m, merge))
            })
            .collect();
        let single = self.polygons.len() == 1 && self.polygons[0].holes.is_empty();
        let polygons = if single
            && moved.len() == 1
            && is_star_ccw(&moved[0])
            && signed_area(&moved[0]) >= self.polygons[0].area_m2()
        {
            // a star-shaped ring that did not lose area is what the overlay would return
            vec![Polygon { outer: moved.into_iter().next().unwrap_or_default(), holes: Vec::new() }]
        } else {
            let subject: Vec<&[Point]> = moved.iter().filter(|r| r.len() >= 3).map(|r| r.as_slice()).collect();
            let before: Vec<&[Point]> = self.rings().map(|r| r.as_slice()).collect();
            region_to_polygons(overlay(&subject, &before, BoolOp::Union, Fill::Positive))
        };
        let mut out = Vec::with_capacity(polygons.len());
        for mut poly in polygons {
            poly.holes.retain(|h| match p.islands {
                Islands::Fill => false,
                Islands::Keep { min_area_m2 } => -signed_area(h) >= min_area_m2,
            });
            let refine = |r: &[Point]| split_longer_than(&split_by_eq4(r, p.rediscretise.omega_m), p.max_spacing_m);
            poly.outer = refine(&poly.outer);
            poly.holes = poly.holes.iter().map(|h| refine(h)).collect();
            out.push(poly);
        }
        if !out.is_empty() {
            self.polygons = out;
        }
        self.t_min += dt_min;
    }

    /// One step of `dt_s` (rates, then [`Self::advance`]).
    pub fn step(&mut self, model: &mut impl SpreadModel, dt_s: f64, p: &FrontsParams) {
        let rates = self.rates(model);
        self.advance(&rates, dt_s / 60.0, model, p);
    }
}

/// True when most of the ring's length runs backwards after the move (edge by edge), as a
/// collapsing hole does when the step carries its vertices past each other.
fn turned_inside_out(before: &[Point], after: &[Point]) -> bool {
    let n = before.len();
    let (mut back, mut total) = (0.0, 0.0);
    for i in 0..n {
        let e0 = before[(i + 1) % n] - before[i];
        let e1 = after[(i + 1) % n] - after[i];
        let l = e0.norm();
        total += l;
        if e0.dot(&e1) < 0.0 {
            back += l;
        }
    }
    back > 0.5 * total
}

/// The largest rate magnitude, m/min (0 for no vertex).
pub fn max_rate_m_per_min(rates: &Rates) -> f64 {
    rates.iter().flatten().map(|v| v.norm()).fold(0.0, f64::max)
}

/// Overlay shapes (outer first, then holes) as polygons, outer rings CCW and holes CW, largest
/// first; degenerate rings dropped.
fn region_to_polygons(region: Vec<Vec<Vec<Point>>>) -> Vec<Polygon> {
    let mut polys: Vec<Polygon> = region
        .into_iter()
        .filter_map(|shape| {
            let mut it = shape.into_iter();
            let mut outer = it.next()?;
            if outer.len() < 3 || signed_area(&outer) == 0.0 {
                return None;
            }
            crate::geometry::make_ccw(&mut outer);
            let holes = it
                .filter(|h| h.len() >= 3 && signed_area(h) != 0.0)
                .map(|mut h| {
                    if signed_area(&h) > 0.0 {
                        h.reverse();
                    }
                    h
                })
                .collect();
            Some(Polygon { outer, holes })
        })
        .collect();
    polys.sort_by(|a, b| b.area_m2().total_cmp(&a.area_m2()));
    polys
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::FireInputs;
    use crate::geometry::crossings::is_simple;
    use crate::geometry::ring::{contains_point, regular_polygon};
    use crate::math::pt;

    fn params() -> FrontsParams {
        FrontsParams {
            rediscretise: RediscretiseParams { omega_m: 10.0, merge_fraction: 0.1 },
            bounds: Aabb::new(pt(0.0, 0.0), pt(2000.0, 2000.0)),
            max_spacing_m: f64::INFINITY,
            islands: Islands::Keep { min_area_m2: 100.0 },
        }
    }

    fn check_invariants(f: &Fronts) {
        for poly in &f.polygons {
            assert!(signed_area(&poly.outer) > 0.0);
            assert!(is_simple(&poly.outer));
            for h in &poly.holes {
                assert!(signed_area(h) < 0.0, "holes are clockwise");
                assert!(is_simple(h));
                assert!(h.iter().all(|&q| contains_point(&poly.outer, q)), "hole inside its outer ring");
            }
            for r in std::iter::once(&poly.outer).chain(&poly.holes) {
                assert!(r.iter().all(|q| q.x.is_finite() && q.y.is_finite()));
            }
        }
    }

    #[test]
    fn two_ignitions_merge_into_one_polygon() {
        let inputs = FireInputs::uniform(5.0, 0.0, 0.0);
        let mut m = FieldModel { inputs: &inputs, lb_max: 8.0 };
        let mut f = Fronts::from_rings(
            &[regular_polygon(pt(900.0, 1000.0), 5.0, 16), regular_polygon(pt(1100.0, 1000.0), 5.0, 16)],
            0.0,
        );
        assert_eq!(f.polygons.len(), 2);
        let p = params();
        let mut area = f.area_m2();
        for k in 0..30 {
            f.step(&mut m, 60.0, &p);
            check_invariants(&f);
            assert!(f.area_m2() >= area - 1e-6, "step {k}: area shrank");
            area = f.area_m2();
        }
        // 30 min at 5 m/min: radius 155 m each, centres 200 m apart → one fire
        assert_eq!(f.polygons.len(), 1);
        assert!(f.polygons[0].holes.is_empty());
    }

    #[test]
    fn separate_fires_stay_separate() {
        let inputs = FireInputs::uniform(2.0, 0.0, 0.0);
        let mut m = FieldModel { inputs: &inputs, lb_max: 8.0 };
        let mut f = Fronts::from_rings(
            &[regular_polygon(pt(500.0, 500.0), 5.0, 16), regular_polygon(pt(1500.0, 1500.0), 5.0, 16)],
            0.0,
        );
        for _ in 0..20 {
            f.step(&mut m, 60.0, &params());
        }
        check_invariants(&f);
        assert_eq!(f.polygons.len(), 2);
        let expect = 2.0 * std::f64::consts::PI * 45.0 * 45.0;
        assert!((f.area_m2() - expect).abs() / expect < 0.03, "{} vs {expect}", f.area_m2());
    }

    #[test]
    fn a_burnable_island_burns_inward() {
        // a ring burned around an unburned square: the hole shrinks at R and disappears
        let inputs = FireInputs::uniform(3.0, 0.0, 0.0);
        let mut m = FieldModel { inputs: &inputs, lb_max: 8.0 };
        let outer = regular_polygon(pt(1000.0, 1000.0), 400.0, 120);
        let mut hole = regular_polygon(pt(1000.0, 1000.0), 100.0, 60);
        hole.reverse();
        let mut f = Fronts { polygons: vec![Polygon { outer, holes: vec![hole] }], t_min: 0.0 };
        let p = params();
        f.step(&mut m, 600.0, &p); // 10 min: hole radius 100 → 70
        check_invariants(&f);
        let h = &f.polygons[0].holes;
        assert_eq!(h.len(), 1);
        let r = (-signed_area(&h[0]) / std::f64::consts::PI).sqrt();
        assert!((r - 70.0).abs() < 1.0, "hole radius {r}");
        for _ in 0..3 {
            f.step(&mut m, 600.0, &p);
        }
        assert!(f.polygons[0].holes.is_empty(), "the island burned out");
    }

    #[test]
    fn fill_rule_drops_pockets() {
        let inputs = FireInputs::uniform(3.0, 0.0, 0.0);
        let mut m = FieldModel { inputs: &inputs, lb_max: 8.0 };
        let outer = regular_polygon(pt(1000.0, 1000.0), 400.0, 120);
        let mut hole = regular_polygon(pt(1000.0, 1000.0), 100.0, 60);
        hole.reverse();
        let mut f = Fronts { polygons: vec![Polygon { outer, holes: vec![hole] }], t_min: 0.0 };
        let p = FrontsParams { islands: Islands::Fill, ..params() };
        f.step(&mut m, 60.0, &p);
        assert!(f.polygons[0].holes.is_empty());
    }

    #[test]
    fn max_spacing_caps_segments() {
        let inputs = FireInputs::uniform(10.0, 0.0, 0.0);
        let mut m = FieldModel { inputs: &inputs, lb_max: 8.0 };
        let mut f = Fronts::from_rings(&[regular_polygon(pt(1000.0, 1000.0), 5.0, 8)], 0.0);
        let p = FrontsParams {
            rediscretise: RediscretiseParams { omega_m: 200.0, merge_fraction: 0.1 },
            max_spacing_m: 15.0,
            ..params()
        };
        for _ in 0..10 {
            f.step(&mut m, 60.0, &p);
        }
        let r = &f.polygons[0].outer;
        let longest = (0..r.len()).map(|i| (r[(i + 1) % r.len()] - r[i]).norm()).fold(0.0, f64::max);
        assert!(longest <= 15.0 + 1e-9, "{longest}");
    }
}
