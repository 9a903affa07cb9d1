//! Perimeter fusion (paper Fig. 5): inside every FOV the estimated perimeter is replaced by the
//! measured one.
//!
//! Stated on regions (MODEL.md): fused = (estimate − ∪FOV) ∪ (truth ∩ ∪FOV), and the fused
//! perimeter is its outer ring. We build it in ONE boolean: with S the (simple, CCW) estimate,
//! S_j = S ∩ Q_j and T_j = truth ∩ Q_j (Sutherland–Hodgman clips to the squares), the ring set
//! {S, reversed S_j …, T_j …} has winding number w = [S](1 − k) + k[T] at a point inside k FOVs,
//! which is positive exactly on the fused region (also where FOVs overlap). Its positive region
//! comes from `geometry::clip::positive_region` (i_overlay).
//!
//! Where nothing can change the estimate is kept without any boolean: a FOV changes nothing when
//! neither perimeter crosses it and its centre is burned in both or in neither.
//!
//! Connectivity: a measured piece can lie apart from the estimate (a UAV in transit sees the true
//! fire before the simulated one; MWU starts from the small ignition ring). Burned ground is one
//! connected region that holds the ignition, so a separate piece is joined to the main region by
//! the convex hull of the piece and the main region's vertices near it (a "bridge"), then
//! re-unioned; whatever is still apart is dropped (the largest component wins). Holes are dropped
//! as everywhere in the model. If a boolean returns nothing, the estimate is kept.

use crate::geometry::clip::positive_region;
use crate::geometry::{contains_point, make_ccw, signed_area};
use crate::math::Point;
use crate::uav::{clip_ring_to_box, clip_segment_to_box, Fov};

/// What one UAV saw of the true fire at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Sighting {
    pub fov: Fov,
    /// truth ∩ FOV as a (possibly degenerate) ring; empty when nothing burned is in view.
    pub burned: Vec<Point>,
    /// Does the true perimeter cross the square?
    pub boundary_seen: bool,
    /// Is the FOV centre inside the true region?
    pub centre_burned: bool,
}

impl Sighting {
    /// Sense the true ring `truth` through `fov`.
    pub fn new(truth: &[Point], fov: Fov) -> Self {
        let (lo, hi) = (fov.min(), fov.max());
        let burned = if fov.is_empty() { Vec::new() } else { clip_ring_to_box(truth, lo, hi) };
        Self {
            fov,
            boundary_seen: ring_crosses_box(truth, &fov),
            centre_burned: contains_point(truth, fov.center),
            burned,
        }
    }
}

/// Does any edge of the ring touch the closed square?
pub fn ring_crosses_box(ring: &[Point], fov: &Fov) -> bool {
    if fov.is_empty() {
        return false;
    }
    let (lo, hi) = (fov.min(), fov.max());
    let n = ring.len();
    (0..n).any(|i| {
        let a = ring[i];
        let b = ring[(i + 1) % n];
        // cheap reject before Liang–Barsky
        if a.x.max(b.x) < lo.x || a.x.min(b.x) > hi.x || a.y.max(b.y) < lo.y || a.y.min(b.y) > hi.y {
            return false;
        }
        clip_segment_to_box(a, b, lo, hi).is_some()
    })
}

/// Andrew's monotone chain: the convex hull, CCW, no repeated vertex (collinear points dropped).
pub fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut p: Vec<Point> = points.iter().copied().filter(|q| q.x.is_finite() && q.y.is_finite()).collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: Point, a: Point, b: Point| (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    let mut h: Vec<Point> = Vec::with_capacity(2 * p.len());
    for &q in &p {
        while h.len() >= 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
            h.pop();
        }
        h.push(q);
    }
    let lower = h.len() + 1;
    for &q in p.iter().rev().skip(1) {
        while h.len() >= lower && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
            h.pop();
        }
        h.push(q);
    }
    h.pop();
    h
}

fn outer_rings(shapes: Vec<Vec<Vec<Point>>>) -> Vec<Vec<Point>> {
    shapes
        .into_iter()
        .filter_map(|mut s| {
            if s.is_empty() {
                return None;
            }
            let mut o = s.swap_remove(0);
            make_ccw(&mut o);
            (o.len() >= 3 && signed_area(&o) > 0.0).then_some(o)
        })
        .collect()
}

/// Join separate components to the largest one with convex-hull bridges; returns the outer ring
/// of the result (the largest component if bridging did not connect everything).
fn connect(mut rings: Vec<Vec<Point>>) -> Option<Vec<Point>> {
    if rings.is_empty() {
        return None;
    }
    rings.sort_by(|a, b| signed_area(b).total_cmp(&signed_area(a)));
    if rings.len() == 1 {
        return rings.pop();
    }
    let main = rings[0].clone();
    let mut parts: Vec<Vec<Point>> = vec![main.clone()];
    for piece in rings.iter().skip(1) {
        if signed_area(piece) < 1.0 {
            continue; // slivers
        }
        let c = crate::geometry::centroid(piece);
        let radius = piece.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
        let dmin = main.iter().map(|p| (p - c).norm()).fold(f64::INFINITY, f64::min);
        let reach = dmin + radius.max(dmin * 0.25);
        let mut pts: Vec<Point> = main.iter().copied().filter(|p| (p - c).norm() <= reach).collect();
        pts.extend(piece.iter().copied());
        let hull = convex_hull(&pts);
        if hull.len() >= 3 {
            parts.push(hull);
        }
        parts.push(piece.clone());
    }
    let refs: Vec<&[Point]> = parts.iter().map(|r| r.as_slice()).collect();
    let mut joined = outer_rings(positive_region(&refs));
    if joined.is_empty() {
        return Some(main);
    }
    joined.sort_by(|a, b| signed_area(b).total_cmp(&signed_area(a)));
    joined.into_iter().next()
}

/// Fuse `estimate` (simple CCW ring) with what the UAVs saw. Returns `None` when no sighting can
/// change it (keep the estimate), else the fused outer ring.
pub fn fuse_perimeter(estimate: &[Point], sightings: &[Sighting]) -> Option<Vec<Point>> {
    if estimate.len() < 3 {
        // nothing estimated yet: the union of what was seen
        let pieces: Vec<Vec<Point>> =
            sightings.iter().filter(|s| !s.burned.is_empty()).map(|s| s.burned.clone()).collect();
        if pieces.is_empty() {
            return None;
        }
        let refs: Vec<&[Point]> = pieces.iter().map(|r| r.as_slice()).collect();
        return connect(outer_rings(positive_region(&refs)));
    }
    let relevant: Vec<&Sighting> = sightings
        .iter()
        .filter(|s| {
            !s.fov.is_empty()
                && (s.boundary_seen
                    || ring_crosses_box(estimate, &s.fov)
                    || contains_point(estimate, s.fov.center) != s.centre_burned)
        })
        .collect();
    if relevant.is_empty() {
        return None;
    }
    let mut rings: Vec<Vec<Point>> = Vec::with_capacity(1 + 2 * relevant.len());
    for s in &relevant {
        let mut inside = clip_ring_to_box(estimate, s.fov.min(), s.fov.max());
        if !inside.is_empty() {
            inside.reverse();
            rings.push(inside);
        }
        if !s.burned.is_empty() {
            rings.push(s.burned.clone());
        }
    }
    let mut refs: Vec<&[Point]> = vec![estimate];
    refs.extend(rings.iter().map(|r| r.as_slice()));
    let outers = outer_rings(positive_region(&refs));
    if outers.is_empty() {
        // everything in view is unburned and the estimate lay inside the FOVs: nothing is left
        // that we can trust more than the estimate, so keep it.
        return None;
    }
    connect(outers)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{area, is_simple, regular_polygon};
    use crate::math::pt;

    #[test]
    fn hull_of_a_square_with_inner_points() {
        let pts = [pt(0.0, 0.0), pt(2.0, 0.0), pt(1.0, 1.0), pt(2.0, 2.0), pt(0.0, 2.0), pt(1.0, 0.0)];
        let h = convex_hull(&pts);
        assert_eq!(h.len(), 4);
        assert!((signed_area(&h) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn square_fov_over_a_ring_takes_the_truth_inside() {
        // estimate: circle r = 100; truth: circle r = 150 (same centre). A FOV of side 200 centred
        // on (125, 0) sees the true edge: inside the square the fused region follows the truth.
        let est = regular_polygon(pt(0.0, 0.0), 100.0, 720);
        let truth = regular_polygon(pt(0.0, 0.0), 150.0, 720);
        let fov = Fov::new(pt(125.0, 0.0), 200.0);
        let s = Sighting::new(&truth, fov);
        assert!(s.boundary_seen && s.centre_burned);
        let fused = fuse_perimeter(&est, &[s]).expect("changes");
        assert!(is_simple(&fused));
        // expected area: estimate + (truth ∩ Q − estimate ∩ Q), computed by hand-free booleans
        let q = fov.ring();
        let inter = |a: &[Point]| crate::geometry::boolean::intersection_area(a, &q);
        let expect = area(&est) - inter(&est) + inter(&truth);
        assert!((area(&fused) - expect).abs() / expect < 1e-6, "{} vs {}", area(&fused), expect);
        // the point (140, 0) is inside the truth and the FOV: now burned; (0, 120) untouched
        assert!(contains_point(&fused, pt(140.0, 0.0)));
        assert!(!contains_point(&fused, pt(0.0, 120.0)));
        // outside the FOV the estimate's vertices are kept (up to i_overlay's snapping)
        assert!(est.iter().filter(|p| p.x < 0.0).all(|p| fused.iter().any(|q| (p - q).norm() < 1e-3)));
    }

    #[test]
    fn fov_away_from_both_changes_nothing() {
        let est = regular_polygon(pt(0.0, 0.0), 100.0, 64);
        let truth = regular_polygon(pt(0.0, 0.0), 150.0, 64);
        let far = Sighting::new(&truth, Fov::new(pt(1000.0, 0.0), 100.0));
        assert_eq!(fuse_perimeter(&est, &[far]), None);
        let deep = Sighting::new(&truth, Fov::new(pt(0.0, 0.0), 50.0));
        assert_eq!(fuse_perimeter(&est, &[deep]), None);
    }

    #[test]
    fn truth_smaller_cuts_the_estimate_back() {
        let est = regular_polygon(pt(0.0, 0.0), 150.0, 360);
        let truth = regular_polygon(pt(0.0, 0.0), 100.0, 360);
        let s = Sighting::new(&truth, Fov::new(pt(125.0, 0.0), 200.0));
        let fused = fuse_perimeter(&est, &[s]).unwrap();
        assert!(!contains_point(&fused, pt(120.0, 0.0)));
        assert!(contains_point(&fused, pt(0.0, 140.0)));
    }

    #[test]
    fn a_piece_apart_is_bridged_to_the_estimate() {
        // MWU: the ignition ring, and a FOV far out that sees the true edge
        let est = regular_polygon(pt(0.0, 0.0), 50.0, 32);
        let truth = regular_polygon(pt(0.0, 0.0), 600.0, 360);
        let s = Sighting::new(&truth, Fov::new(pt(600.0, 0.0), 200.0));
        let fused = fuse_perimeter(&est, &[s]).unwrap();
        assert!(contains_point(&fused, pt(0.0, 0.0)), "still holds the ignition");
        assert!(contains_point(&fused, pt(580.0, 0.0)), "holds the seen piece");
        assert!(contains_point(&fused, pt(300.0, 0.0)), "bridged");
        assert!(!contains_point(&fused, pt(650.0, 0.0)));
    }

    #[test]
    fn overlapping_fovs_agree_with_the_region_rule() {
        let est = regular_polygon(pt(0.0, 0.0), 100.0, 360);
        let truth = regular_polygon(pt(30.0, 0.0), 140.0, 360);
        let a = Sighting::new(&truth, Fov::new(pt(120.0, 0.0), 120.0));
        let b = Sighting::new(&truth, Fov::new(pt(150.0, 30.0), 120.0));
        let fused = fuse_perimeter(&est, &[a.clone(), b.clone()]).unwrap();
        for p in [pt(160.0, 10.0), pt(165.0, 40.0), pt(130.0, -30.0)] {
            let in_fov = a.fov.contains(p) || b.fov.contains(p);
            assert!(in_fov);
            assert_eq!(contains_point(&fused, p), contains_point(&truth, p), "{p:?}");
        }
    }
}
