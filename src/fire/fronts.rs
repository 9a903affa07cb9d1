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
use crate::geometry::crossings::{cut_swallowtails, self_intersections, SelfIntersections};
use crate::geometry::polygon::Polygon;
use crate::geometry::rediscretise::{merge_close, split_by_eq4, split_longer_than};
use crate::geometry::ring::{contains_point, perimeter_length, signed_area};
use crate::geometry::segment_index::SegmentIndex;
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
        self.advance_with(rates, dt_min, model, p, true);
    }

    /// [`Self::advance`], with the shortcut past the overlay on or off (tests compare both).
    fn advance_with(&mut self, rates: &Rates, dt_min: f64, model: &impl SpreadModel, p: &FrontsParams, shortcut: bool) {
        let b = p.bounds;
        let merge = p.rediscretise.merge_fraction * p.rediscretise.omega_m;
        // the moved rings of each polygon (outer first), holes that burned out left out
        let mut k = 0;
        let mut moved: Vec<Vec<Vec<Point>>> = Vec::with_capacity(self.polygons.len());
        for poly in &self.polygons {
            let mut rings = Vec::with_capacity(1 + poly.holes.len());
            for (j, ring) in std::iter::once(&poly.outer).chain(&poly.holes).enumerate() {
                let m: Vec<Point> = ring
                    .iter()
                    .zip(&rates[k])
                    .map(|(&q, &r)| {
                        let to = model.limit_move(q, q + r * dt_min);
                        Point::new(to.x.clamp(b.min.x, b.max.x), to.y.clamp(b.min.y, b.max.y))
                    })
                    .collect();
                k += 1;
                // a hole whose every point the fire reaches within the step comes out turned
                // inside out (still clockwise, so still a hole): it burned out
                if j == 0 || !turned_inside_out(ring, &m) {
                    rings.push(merge_close(&m, merge));
                }
            }
            moved.push(rings);
        }
        let mut polygons = Vec::with_capacity(self.polygons.len());
        for cluster in clusters(&moved, &self.polygons) {
            if let (true, [i]) = (shortcut, &cluster[..]) {
                let i = *i;
                if let Some(mut rings) = grown_without_overlay(&moved[i], &self.polygons[i]) {
                    let outer = rings.remove(0);
                    polygons.push(Polygon { outer, holes: rings });
                    continue;
                }
            }
            let subject: Vec<&[Point]> =
                cluster.iter().flat_map(|&i| moved[i].iter()).filter(|r| r.len() >= 3).map(|r| r.as_slice()).collect();
            let before: Vec<&[Point]> = cluster
                .iter()
                .flat_map(|&i| std::iter::once(&self.polygons[i].outer).chain(&self.polygons[i].holes))
                .map(|r| r.as_slice())
                .collect();
            polygons.extend(region_to_polygons(overlay(&subject, &before, BoolOp::Union, Fill::Positive)));
        }
        polygons.sort_by(|a, b| b.area_m2().total_cmp(&a.area_m2()));
        let mut out = Vec::with_capacity(polygons.len());
        for mut poly in polygons {
            poly.holes.retain(|h| match p.islands {
                Islands::Fill => false,
                Islands::Keep { min_area_m2 } => -signed_area(h) >= min_area_m2,
            });
            // the overlay's and the swallowtail cuts' new points can round a few 1e-7 m past a
            // bound the moved vertices were clamped to (seen at x = −1.9e-7 on a random
            // landscape): clamp them back, so every vertex stays on the landscape
            let refine = |r: &[Point]| {
                let mut r = split_longer_than(&split_by_eq4(r, p.rediscretise.omega_m), p.max_spacing_m);
                for q in &mut r {
                    *q = Point::new(q.x.clamp(b.min.x, b.max.x), q.y.clamp(b.min.y, b.max.y));
                }
                r
            };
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

/// A moved ring that needs no overlay: star-shaped, simple, or simple once its swallowtails are
/// cut, counter-clockwise, and not smaller than `min_area_m2` (`None` otherwise).
fn simple_without_overlay(ring: &[Point], min_area_m2: f64) -> Option<Vec<Point>> {
    if ring.len() < 3 {
        return None;
    }
    if is_star_ccw(ring) && signed_area(ring) >= min_area_m2 {
        return Some(ring.to_vec());
    }
    let SelfIntersections::Proper(c) = self_intersections(ring, false) else { return None };
    let candidate = if c.is_empty() { Some(ring.to_vec()) } else { cut_swallowtails(ring, &c) }?;
    (signed_area(&candidate) > 0.0 && signed_area(&candidate) >= min_area_m2).then_some(candidate)
}

/// The new rings of a polygon that need no overlay (what the overlay would return), or `None`
/// (pockets, pinches, rings that cross each other, area lost: the overlay decides).
///
/// Each ring on its own: the outer one simple and not smaller than before; each hole, turned
/// counter-clockwise (its unburned inside then has winding +1 and its overshoots are the
/// swallowtails), simple and not larger than before. Then no two rings may cross: a segment
/// crossing another ring passes within half its length of that ring at one of its ends, so
/// rings whose every vertex is farther than half their longest segment from the others do not
/// cross; and each hole lies inside the outer ring.
fn grown_without_overlay(moved: &[Vec<Point>], before: &Polygon) -> Option<Vec<Vec<Point>>> {
    if moved.len() != 1 + before.holes.len() {
        return None; // a hole burned out: the overlay tidies up
    }
    let outer = simple_without_overlay(&moved[0], signed_area(&before.outer))?;
    if moved.len() == 1 {
        return Some(vec![outer]);
    }
    let mut rings = vec![outer];
    for (h, old) in moved[1..].iter().zip(&before.holes) {
        let ccw: Vec<Point> = h.iter().rev().copied().collect();
        let mut smaller = simple_without_overlay(&ccw, 0.0)?;
        if signed_area(&smaller) > -signed_area(old) {
            return None;
        }
        smaller.reverse();
        rings.push(smaller);
    }
    let longest = |r: &[Point]| (0..r.len()).map(|i| (r[(i + 1) % r.len()] - r[i]).norm()).fold(0.0, f64::max);
    let indexes: Vec<SegmentIndex> = rings.iter().map(|r| SegmentIndex::from_ring(r)).collect();
    for (i, r) in rings.iter().enumerate() {
        let half = 0.5 * longest(r);
        for (j, index) in indexes.iter().enumerate() {
            // (a vertex against an empty index, or one that is not finite, also sends the step
            // to the overlay, as a missing nearest point did)
            let near = |q: Point| index.is_empty() || !q.x.is_finite() || !q.y.is_finite() || index.any_within(q, half);
            if i != j && r.iter().any(|&q| near(q)) {
                return None;
            }
        }
        if i > 0 && !contains_point(&rings[0], r[0]) {
            return None;
        }
    }
    Some(rings)
}

/// Groups of polygons whose moved rings' boxes (or boxes before the step) overlap: only
/// polygons of one group can merge, so each group is clipped on its own.
fn clusters(moved: &[Vec<Vec<Point>>], before: &[Polygon]) -> Vec<Vec<usize>> {
    let n = moved.len();
    let boxes: Vec<Aabb> = (0..n)
        .map(|i| {
            let mut b = Aabb::around(&before[i].outer);
            for r in &moved[i] {
                b = b.merge(&Aabb::around(r));
            }
            b
        })
        .collect();
    // union-find over overlapping boxes (few polygons: the quadratic scan is fine)
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (&boxes[i], &boxes[j]);
            if a.min.x <= b.max.x && b.min.x <= a.max.x && a.min.y <= b.max.y && b.min.y <= a.max.y {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                parent[ri] = rj;
            }
        }
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = std::collections::BTreeMap::new();
    for i in 0..n {
        let r = root(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    groups.into_values().collect()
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

    /// A burned ring of radius 400 m around an unburned disc of radius 100 m.
    fn ring_around_an_island() -> Fronts {
        let outer = regular_polygon(pt(1000.0, 1000.0), 400.0, 120);
        let mut hole = regular_polygon(pt(1000.0, 1000.0), 100.0, 60);
        hole.reverse();
        Fronts { polygons: vec![Polygon { outer, holes: vec![hole] }], t_min: 0.0 }
    }

    #[test]
    fn a_burnable_island_burns_inward() {
        // a ring burned around an unburned square: the hole shrinks at R and disappears
        let inputs = FireInputs::uniform(3.0, 0.0, 0.0);
        let mut m = FieldModel { inputs: &inputs, lb_max: 8.0 };
        let mut f = ring_around_an_island();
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
        let mut f = ring_around_an_island();
        let p = FrontsParams { islands: Islands::Fill, ..params() };
        f.step(&mut m, 60.0, &p);
        assert!(f.polygons[0].holes.is_empty());
    }

    #[test]
    fn shortcut_equals_overlay_with_holes_and_pockets() {
        // wobbly fires with islands, in a field that varies: the shortcut must give the region
        // the overlay gives
        let mut rng = crate::ensemble::rng::CounterRng::new(7, 0, 0);
        let p = FrontsParams { islands: Islands::Keep { min_area_m2: 10.0 }, ..params() };
        for k in 0..60 {
            let inputs = FireInputs::uniform(
                2.0 + 3.0 * rng.uniform(),
                4.0 * rng.uniform(),
                rng.uniform() * std::f64::consts::TAU,
            );
            let mut m = FieldModel { inputs: &inputs, lb_max: 8.0 };
            let wobble = |r0: f64, amp: f64, freq: f64, n: usize| -> Vec<Point> {
                (0..n)
                    .map(|i| {
                        let a = std::f64::consts::TAU * i as f64 / n as f64;
                        let r = r0 * (1.0 + amp * (freq * a).sin());
                        pt(1000.0 + r * a.cos(), 1000.0 + r * a.sin())
                    })
                    .collect()
            };
            let outer = wobble(400.0, 0.3 * rng.uniform(), (1 + k % 7) as f64, 90);
            let mut hole = wobble(80.0 + 60.0 * rng.uniform(), 0.2 * rng.uniform(), (1 + k % 5) as f64, 40);
            hole.reverse();
            let f0 = Fronts { polygons: vec![Polygon { outer, holes: vec![hole] }], t_min: 0.0 };
            let rates = f0.rates(&mut m);
            let dt = 1.0 + 5.0 * rng.uniform();
            let mut fast = f0.clone();
            fast.advance_with(&rates, dt, &m, &p, true);
            let mut slow = f0.clone();
            slow.advance_with(&rates, dt, &m, &p, false);
            let (a, b) = (fast.area_m2(), slow.area_m2());
            assert!((a - b).abs() <= 1e-6 * b, "case {k}: {a} vs {b}");
            assert_eq!(fast.polygons.len(), slow.polygons.len(), "case {k}");
            let holes = |f: &Fronts| f.polygons.iter().map(|p| p.holes.len()).sum::<usize>();
            assert_eq!(holes(&fast), holes(&slow), "case {k}");
        }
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
