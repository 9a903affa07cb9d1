//! Perimeter fusion (paper Fig. 5): inside every FOV the estimated perimeter is replaced by the
//! measured one.
//!
//! Stated on regions (MODEL.md): fused = (estimate − ∪FOV) ∪ (truth ∩ ∪FOV), and the fused
//! perimeter is its outer ring. We build it in ONE boolean: with S the (simple, CCW) estimate,
//! S_j = S ∩ Q_j and T_j = truth ∩ Q_j (Sutherland–Hodgman clips to the squares), the ring set
//! {S, reversed S_j …, T_j …} has winding number w = [S](1 − k) + k[T] at a point inside k FOVs,
//! which is positive exactly on the fused region (also where FOVs overlap). Its positive region
//! comes from `geometry::boolean::positive_region` (i_overlay).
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

use crate::geometry::boolean::positive_region;
use crate::geometry::{contains_point, make_ccw, signed_area};
use crate::geometry::{convex_hull, Aabb};
use crate::math::Point;
use crate::uav::Fov;

/// What one UAV saw of the true fire(s) at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Sighting {
    pub fov: Fov,
    /// truth ∩ FOV, one (possibly degenerate) ring per true fire in view, in the fires' order;
    /// empty when nothing burned is in view.
    pub burned: Vec<Vec<Point>>,
    /// Does a true perimeter cross the square?
    pub boundary_seen: bool,
    /// Is the FOV centre inside the true region?
    pub centre_burned: bool,
}

impl Sighting {
    /// Sense the true ring `truth` through `fov`.
    pub fn new(truth: &[Point], fov: Fov) -> Self {
        Self::of_fires(std::slice::from_ref(&truth), fov)
    }

    /// Sense several separate true fires (outer rings) through `fov`.
    pub fn of_fires<R: AsRef<[Point]>>(fires: &[R], fov: Fov) -> Self {
        let (lo, hi) = (fov.min(), fov.max());
        let burned = if fov.is_empty() {
            Vec::new()
        } else {
            fires.iter().map(|r| Aabb::new(lo, hi).clip_ring(r.as_ref())).filter(|c| !c.is_empty()).collect()
        };
        Self {
            fov,
            boundary_seen: fires.iter().any(|r| ring_crosses_box(r.as_ref(), &fov)),
            centre_burned: fires.iter().any(|r| contains_point(r.as_ref(), fov.center)),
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
        Aabb::new(lo, hi).clip_segment(a, b).is_some()
    })
}

/// The outer rings (CCW) of a boolean's shapes, slivers dropped.
pub(crate) fn outer_rings(shapes: Vec<Vec<Vec<Point>>>) -> Vec<Vec<Point>> {
    shapes
        .into_iter()
        .filter_map(|mut s| {
            if s.is_empty() {
                return None;
            }
            let mut o = s.swap_remove(0);
            make_ccw(&mut o);
            // numerical slivers of near-coincident edges are not burned ground
            (o.len() >= 3 && signed_area(&o) > 1e-6).then_some(o)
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
        let pieces: Vec<Vec<Point>> = sightings.iter().flat_map(|s| s.burned.iter().cloned()).collect();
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
    if let Some(local) = fuse_windowed(estimate, &relevant) {
        return Some(local);
    }
    fuse_global(estimate, &relevant)
}

/// The outer rings of the fused region of `base` (the estimate, or its part in a window): base
/// minus the FOVs (each FOV's part of base added reversed, so it cancels) plus the burned
/// ground seen in them, by the positive fill rule.
fn fused_outer_rings(base: &[Point], relevant: &[&Sighting]) -> Vec<Vec<Point>> {
    let mut rings: Vec<Vec<Point>> = Vec::with_capacity(1 + 2 * relevant.len());
    for s in relevant {
        let mut inside = s.fov.aabb().clip_ring(base);
        if !inside.is_empty() {
            inside.reverse();
            rings.push(inside);
        }
        rings.extend(s.burned.iter().cloned());
    }
    let mut refs: Vec<&[Point]> = vec![base];
    refs.extend(rings.iter().map(|r| r.as_slice()));
    outer_rings(positive_region(&refs))
}

/// The full boolean over the whole ring (the reference; used when the windowed splice cannot
/// decide).
fn fuse_global(estimate: &[Point], relevant: &[&Sighting]) -> Option<Vec<Point>> {
    let outers = fused_outer_rings(estimate, relevant);
    if outers.is_empty() {
        // everything in view is unburned and the estimate lay inside the FOVs: nothing is left
        // that we can trust more than the estimate, so keep it.
        return None;
    }
    connect(outers).map(remove_spikes).filter(|r| r.len() >= 3)
}

/// Drop vertices that carry no shape: repeats, zero-width spikes and vertices within
/// `CLEAN_TOL_M` of the line through their neighbours. i_overlay's snapping leaves such vertices
/// where the estimate and the measured perimeter (nearly) coincide inside a FOV, and without
/// this they would multiply from one fusion to the next.
pub fn remove_spikes(ring: Vec<Point>) -> Vec<Point> {
    let tol = CLEAN_TOL_M;
    let redundant = |a: Point, b: Point, c: Point| {
        let (u, w) = (b - a, c - a);
        let lw = w.norm();
        if u.norm() <= tol || (c - b).norm() <= tol {
            return true;
        }
        if lw <= tol {
            return true; // a spike out and back to (nearly) the same point
        }
        let dist = (u.x * w.y - u.y * w.x).abs() / lw;
        dist <= tol
    };
    let mut out: Vec<Point> = Vec::with_capacity(ring.len());
    for p in ring {
        out.push(p);
        while out.len() >= 3 && redundant(out[out.len() - 3], out[out.len() - 2], out[out.len() - 1]) {
            let last = out.pop().expect("len ≥ 3");
            out.pop();
            out.push(last);
        }
    }
    // the seam: vertices around the start
    loop {
        let m = out.len();
        if m < 4 {
            break;
        }
        if redundant(out[m - 2], out[m - 1], out[0]) {
            out.pop();
        } else if redundant(out[m - 1], out[0], out[1]) {
            out.remove(0);
        } else {
            break;
        }
    }
    out
}

/// Tolerance of [`remove_spikes`], m.
pub const CLEAN_TOL_M: f64 = 1e-3;

/// The same fusion computed on a window W (the FOVs' bounding box plus a margin) and spliced
/// into the untouched rest of the ring: the boolean sees only the estimate's vertices near the
/// FOVs, not the whole front. Outside W the fused region is the estimate; within the margin it is
/// still estimate ∩ W, so the fused boundary is the estimate's chains outside W joined, at the
/// points where the estimate crosses ∂W, by the interior chains of the local result.
/// Returns `None` (caller falls back to [`fuse_global`]) whenever that picture does not hold:
/// no crossing, a local component apart from ∂W (needs bridging), points that do not match, or
/// more than one resulting ring.
/// The window W of a windowed fusion: the FOVs' bounding box plus a margin.
fn fov_window(relevant: &[&Sighting]) -> (Point, Point) {
    let mut lo = Point::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for s in relevant {
        let (a, b) = (s.fov.min(), s.fov.max());
        lo = Point::new(lo.x.min(a.x), lo.y.min(a.y));
        hi = Point::new(hi.x.max(b.x), hi.y.max(b.y));
    }
    let margin = 1.0 + 1e-6 * (hi.x - lo.x).max(hi.y - lo.y);
    lo = Point::new(lo.x - margin, lo.y - margin);
    hi = Point::new(hi.x + margin, hi.y + margin);
    (lo, hi)
}

/// The estimate's chains outside W, each [exit point, outside vertices…, entry point], in ring
/// order; `None` when the picture of [`fuse_windowed`] does not hold.
fn outside_chains(estimate: &[Point], lo: Point, hi: Point) -> Option<Vec<Vec<Point>>> {
    let n = estimate.len();
    let strictly_outside = |p: &Point| p.x < lo.x || p.x > hi.x || p.y < lo.y || p.y > hi.y;
    let start = (0..n).find(|&i| strictly_outside(&estimate[i]))?;
    // Outside chains: [exit point, outside vertices…, entry point].
    let mut chains: Vec<Vec<Point>> = Vec::new();
    let mut cur: Vec<Point> = vec![estimate[start]];
    for k in 0..n {
        let a = estimate[(start + k) % n];
        let b = estimate[(start + k + 1) % n];
        match Aabb::new(lo, hi).clip_segment(a, b) {
            Some((t0, t1)) if t1 > t0 => {
                if t0 > 0.0 {
                    if cur.is_empty() {
                        return None;
                    }
                    cur.push(a + (b - a) * t0);
                    chains.push(std::mem::take(&mut cur));
                } else if !cur.is_empty() {
                    return None; // a vertex on ∂W: let the global path decide
                }
                if t1 < 1.0 {
                    cur = vec![a + (b - a) * t1];
                    if k + 1 < n {
                        cur.push(b);
                    }
                }
            }
            _ => {
                if cur.is_empty() {
                    return None;
                }
                if k + 1 < n {
                    cur.push(b);
                }
            }
        }
    }
    if chains.is_empty() {
        return None; // the estimate never enters W
    }
    // the last (open) chain runs into the first one through `start`
    if !cur.is_empty() {
        let first = chains.remove(0);
        cur.extend(first);
        chains.insert(0, cur);
    } else {
        return None;
    }
    Some(chains)
}

/// The interior chains of the local rings: maximal runs of edges that are not along ∂W;
/// `None` when a local component lies apart from ∂W.
fn interior_chains(local: &[Vec<Point>], lo: Point, hi: Point, tol: f64) -> Option<Vec<Vec<Point>>> {
    let on_edge = |p: &Point| {
        (p.x - lo.x).abs() <= tol || (p.x - hi.x).abs() <= tol || (p.y - lo.y).abs() <= tol || (p.y - hi.y).abs() <= tol
    };
    let mut inner: Vec<Vec<Point>> = Vec::new();
    for r in local {
        let m = r.len();
        let along = |i: usize| {
            let (a, b) = (r[i], r[(i + 1) % m]);
            on_edge(&a) && on_edge(&b) && on_edge(&Point::from((a.coords + b.coords) * 0.5))
        };
        let Some(s0) = (0..m).find(|&i| along(i)) else {
            return None; // a component apart from ∂W
        };
        let mut chain: Vec<Point> = Vec::new();
        for k in 1..=m {
            let i = (s0 + k) % m;
            if along(i) {
                if !chain.is_empty() {
                    inner.push(std::mem::take(&mut chain));
                }
            } else {
                if chain.is_empty() {
                    chain.push(r[i]);
                }
                chain.push(r[(i + 1) % m]);
            }
        }
        if !chain.is_empty() {
            return None;
        }
    }
    Some(inner)
}

/// Splice outside and interior chains into one ring; `None` unless every chain is used once
/// and the walk closes.
fn splice(chains: &[Vec<Point>], inner: &[Vec<Point>], tol: f64) -> Option<Vec<Point>> {
    // Splice: outside chain k ends at an entry point, which starts an interior chain, which ends at
    // the exit point that starts the next outside chain.
    let find = |p: Point, cands: &mut dyn Iterator<Item = (usize, Point)>| -> Option<usize> {
        let (i, q) = cands.min_by(|a, b| (a.1 - p).norm().total_cmp(&(b.1 - p).norm()))?;
        ((q - p).norm() <= tol.max(1e-3)).then_some(i)
    };
    let mut used_inner = vec![false; inner.len()];
    let mut used_out = vec![false; chains.len()];
    let mut ring: Vec<Point> = Vec::new();
    let mut c = 0usize;
    loop {
        if used_out[c] {
            break;
        }
        used_out[c] = true;
        let ch = &chains[c];
        ring.extend_from_slice(ch);
        let entry = *ch.last()?;
        let j = find(entry, &mut inner.iter().enumerate().filter(|(j, _)| !used_inner[*j]).map(|(j, v)| (j, v[0])))?;
        used_inner[j] = true;
        let ic = &inner[j];
        ring.extend_from_slice(&ic[1..ic.len() - 1]);
        let exit = *ic.last()?;
        c = find(exit, &mut chains.iter().enumerate().map(|(k, v)| (k, v[0])))?;
    }
    if used_out.iter().any(|u| !u) || used_inner.iter().any(|u| !u) || c != 0 {
        return None;
    }
    Some(ring)
}

fn fuse_windowed(estimate: &[Point], relevant: &[&Sighting]) -> Option<Vec<Point>> {
    let (lo, hi) = fov_window(relevant);
    let chains = outside_chains(estimate, lo, hi)?;
    // Local boolean.
    let local = fused_outer_rings(&Aabb::new(lo, hi).clip_ring(estimate), relevant);
    let tol = 1e-6 * (hi.x - lo.x).max(hi.y - lo.y) + 1e-6;
    let inner = interior_chains(&local, lo, hi, tol)?;
    let ring = splice(&chains, &inner, tol)?;
    let ring = remove_spikes(ring);
    if ring.len() < 3 || signed_area(&ring) <= 0.0 {
        return None;
    }
    Some(ring)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{area, is_simple, regular_polygon};
    use crate::math::pt;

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
    fn windowed_splice_matches_the_global_boolean() {
        // a wobbly estimate and truth; FOVs in various places along the edge
        let wobble = |r0: f64, amp: f64, k: f64, n: usize| -> Vec<Point> {
            (0..n)
                .map(|i| {
                    let a = i as f64 / n as f64 * std::f64::consts::TAU;
                    let r = r0 + amp * (k * a).sin();
                    pt(5000.0 + r * a.cos(), 5000.0 + r * a.sin())
                })
                .collect()
        };
        let est = wobble(1000.0, 80.0, 5.0, 300);
        let truth = wobble(1050.0, 120.0, 3.0, 400);
        let mut windowed = 0;
        for k in 0..24 {
            let a = k as f64 * 0.261;
            let c = pt(5000.0 + 1030.0 * a.cos(), 5000.0 + 1030.0 * a.sin());
            let fovs = [Fov::new(c, 150.0 + 20.0 * k as f64), Fov::new(pt(c.x + 100.0, c.y - 60.0), 200.0)];
            let sightings: Vec<Sighting> = fovs.iter().map(|f| Sighting::new(&truth, *f)).collect();
            let refs: Vec<&Sighting> = sightings.iter().collect();
            let global = fuse_global(&est, &refs).expect("global");
            if let Some(local) = fuse_windowed(&est, &refs) {
                windowed += 1;
                assert!(is_simple(&local), "{k}");
                let (ag, al) = (area(&global), area(&local));
                assert!((ag - al).abs() < 1e-6 * ag, "{k}: {ag} vs {al}");
                let sym = crate::geometry::boolean::intersection_area(&global, &local);
                assert!((sym - ag).abs() < 1e-6 * ag, "{k}: overlap {sym} vs {ag}");
            }
        }
        assert!(windowed >= 20, "the splice should handle the common case ({windowed}/24)");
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
