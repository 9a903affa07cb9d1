//! Self-intersections of a ring by a sweep over edges sorted by their lowest x.
//!
//! Each edge is tested only against active edges whose x-extent overlaps it (and, cheaply first,
//! whose y-extent overlaps), so a typical front costs O(N log N + K). Proper crossings (the two
//! edges' interiors cross at one point) are listed; any degenerate contact (a vertex on another
//! edge, collinear overlap, a repeated vertex, adjacent edges folding back) is reported as such so
//! that callers can hand the ring to the robust overlay instead.

use crate::geometry::ring::orient;
use crate::math::Point;

/// A proper crossing of edges `i < j` (edge k runs from vertex k to vertex k+1) at `at`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    pub i: usize,
    pub j: usize,
    pub at: Point,
}

/// What the sweep found.
#[derive(Debug, Clone, PartialEq)]
pub enum SelfIntersections {
    /// Only proper crossings (possibly none).
    Proper(Vec<Crossing>),
    /// Some contact that is not a proper crossing.
    Degenerate,
}

/// Find the self-intersections of a closed ring. `stop_at_first` ends the sweep early (for a
/// yes/no answer).
pub fn self_intersections(ring: &[Point], stop_at_first: bool) -> SelfIntersections {
    let n = ring.len();
    if n < 3 {
        return SelfIntersections::Degenerate;
    }
    // (xmin, xmax, ymin, ymax) per edge, computed once
    let ext: Vec<[f64; 4]> = (0..n)
        .map(|i| {
            let a = ring[i];
            let b = ring[(i + 1) % n];
            [a.x.min(b.x), a.x.max(b.x), a.y.min(b.y), a.y.max(b.y)]
        })
        .collect();
    // sort (xmin, edge) pairs: the key beside the index, not looked up through `ext` at
    // every comparison (the sort is a large part of a step's cost)
    let mut keyed: Vec<(f64, u32)> = ext.iter().zip(0..n as u32).map(|(e, i)| (e[0], i)).collect();
    keyed.sort_unstable_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
    let mut active: Vec<u32> = Vec::new();
    let mut found = Vec::new();
    for &(_, iu) in &keyed {
        let i = iu as usize;
        let e = ext[i];
        active.retain(|&j| ext[j as usize][1] >= e[0]);
        for &ju in &active {
            let j = ju as usize;
            let f = ext[j];
            if f[3] < e[2] || f[2] > e[3] {
                continue;
            }
            let (lo, hi) = if i < j { (i, j) } else { (j, i) };
            let adjacent = hi == lo + 1 || (lo == 0 && hi == n - 1);
            let (a, b) = (ring[lo], ring[(lo + 1) % n]);
            let (c, d) = (ring[hi], ring[(hi + 1) % n]);
            if adjacent {
                // shared vertex: they must not fold back onto each other
                let (shared, p, q) = if hi == lo + 1 { (b, a, d) } else { (a, b, c) };
                if orient(shared, p, q) == 0.0 && (p - shared).dot(&(q - shared)) > 0.0 {
                    return SelfIntersections::Degenerate;
                }
                if p == shared || q == shared {
                    return SelfIntersections::Degenerate;
                }
                continue;
            }
            let d1 = orient(c, d, a);
            let d2 = orient(c, d, b);
            let d3 = orient(a, b, c);
            let d4 = orient(a, b, d);
            let straddle_ab = (d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0);
            let straddle_cd = (d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0);
            if straddle_ab && straddle_cd {
                let t = d1 / (d1 - d2);
                found.push(Crossing { i: lo, j: hi, at: a + (b - a) * t });
                if stop_at_first {
                    return SelfIntersections::Proper(found);
                }
                continue;
            }
            let within = |p: Point, q: Point, r: Point| {
                r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
            };
            if (d1 == 0.0 && within(c, d, a))
                || (d2 == 0.0 && within(c, d, b))
                || (d3 == 0.0 && within(a, b, c))
                || (d4 == 0.0 && within(a, b, d))
            {
                return SelfIntersections::Degenerate;
            }
        }
        active.push(iu);
    }
    SelfIntersections::Proper(found)
}

/// Remove small loops: when every crossing (i, j) bounds its own loop (each edge in at most one
/// crossing, loops disjoint along the ring), cut each loop out at its crossing point. The loop of
/// a crossing is the shorter side of the ring between its two edges (it may wrap past vertex 0).
///
/// Why this is the positive-winding region: a closed curve that crosses itself once at X splits
/// there into two closed curves. If they turn opposite ways they lie outside each other (a
/// figure eight) and {winding > 0} is the inside of the counter-clockwise one; if they turn the
/// same way one lies inside the other (a curl: winding 2 inside it) and {winding > 0} is the
/// inside of the outer one. Either way the side with the larger signed area is the answer, so a
/// loop is cut when its signed area is below half the ring's: clockwise swallowtails at concave
/// corners, and the little counter-clockwise curls where two neighbouring vertices overtake each
/// other. Returns `None` whenever that picture does not hold (shared edges, overlapping or
/// nested loops); the caller then uses the general overlay.
pub fn cut_swallowtails(ring: &[Point], crossings: &[Crossing]) -> Option<Vec<Point>> {
    let n = ring.len();
    let total = crate::geometry::ring::signed_area(ring);
    let mut edge_used = vec![false; n];
    let mut removed = vec![false; n];
    // X goes right after vertex `after[k]` for the crossing at `at[k]`
    let mut insert_after: Vec<Option<Point>> = vec![None; n];
    for c in crossings {
        if edge_used[c.i] || edge_used[c.j] {
            return None;
        }
        edge_used[c.i] = true;
        edge_used[c.j] = true;
        // loop vertices: i+1..=j (inner) or j+1..=i+n (wrapping); the body keeps the other side
        let inner = c.j - c.i;
        let (first, len, body_end) = if inner <= n - inner { (c.i + 1, inner, c.i) } else { (c.j + 1, n - inner, c.j) };
        // twice the signed area of X followed by the loop's vertices
        let mut s = 0.0;
        let mut prev = c.at;
        for k in 0..len {
            let v = (first + k) % n;
            if removed[v] {
                return None; // loops overlap
            }
            removed[v] = true;
            let p = ring[v];
            s += (prev.x - c.at.x) * (p.y - c.at.y) - (p.x - c.at.x) * (prev.y - c.at.y);
            prev = p;
        }
        if s >= total || insert_after[body_end].is_some() {
            return None;
        }
        insert_after[body_end] = Some(c.at);
    }
    let mut out = Vec::with_capacity(n + crossings.len());
    for k in 0..n {
        if !removed[k] {
            out.push(ring[k]);
        }
        if let Some(x) = insert_after[k] {
            if removed[k] {
                return None; // a loop's body end inside another loop: nested
            }
            out.push(x);
        }
    }
    if out.len() < 3 {
        return None;
    }
    Some(out)
}

/// Is the ring simple: no two non-adjacent edges touch, no repeated vertex, no fold-back?
/// O(N log N) for typical fronts.
pub fn is_simple(ring: &[Point]) -> bool {
    matches!(self_intersections(ring, true), SelfIntersections::Proper(c) if c.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    #[test]
    fn finds_the_crossing_of_a_bow_tie() {
        let bow = vec![pt(0.0, 0.0), pt(2.0, 2.0), pt(2.0, 0.0), pt(0.0, 2.0)];
        match self_intersections(&bow, false) {
            SelfIntersections::Proper(c) => {
                assert_eq!(c.len(), 1);
                assert_eq!((c[0].i, c[0].j), (0, 2));
                assert!((c[0].at - pt(1.0, 1.0)).norm() < 1e-12);
            }
            d => panic!("{d:?}"),
        }
    }

    #[test]
    fn vertex_on_edge_is_degenerate() {
        let touch = vec![pt(0.0, 0.0), pt(4.0, 0.0), pt(4.0, 4.0), pt(2.0, 0.0), pt(0.0, 4.0)];
        assert_eq!(self_intersections(&touch, false), SelfIntersections::Degenerate);
    }

    #[test]
    fn cuts_a_swallowtail_on_a_square() {
        // top edge from (10,10) to (0,10) carries a clockwise loop: 10,10 → 4,12 → 6,12 → 0,10
        let r = vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, 10.0), pt(4.0, 12.0), pt(6.0, 12.0), pt(0.0, 10.0)];
        let SelfIntersections::Proper(c) = self_intersections(&r, false) else { panic!() };
        assert_eq!(c.len(), 1);
        let cut = cut_swallowtails(&r, &c).expect("a clockwise loop");
        assert_eq!(cut.len(), 5);
        assert!(is_simple(&cut));
    }

    #[test]
    fn cuts_a_swallowtail_that_wraps_past_vertex_0() {
        // the same square, rotated so the loop's vertices are the last and the first
        let r = vec![pt(6.0, 12.0), pt(0.0, 10.0), pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, 10.0), pt(4.0, 12.0)];
        let SelfIntersections::Proper(c) = self_intersections(&r, false) else { panic!() };
        assert_eq!(c.len(), 1);
        let cut = cut_swallowtails(&r, &c).expect("a clockwise loop");
        assert_eq!(cut.len(), 5);
        assert!(is_simple(&cut));
        assert!((crate::geometry::ring::signed_area(&cut) - (100.0 + 25.0 / 3.0)).abs() < 1e-9);
    }

    #[test]
    fn a_counter_clockwise_loop_is_not_a_swallowtail() {
        // (The old ring here had two crossings on one edge, so the cut always declined and the
        // assertion was never reached; both cases below have exactly one crossing.)
        let area = crate::geometry::ring::signed_area;
        let one_crossing = |r: &[Point], edges: (usize, usize)| {
            let SelfIntersections::Proper(c) = self_intersections(r, false) else { panic!("degenerate: {r:?}") };
            assert_eq!(c.len(), 1, "{c:?}");
            assert_eq!((c[0].i, c[0].j), edges);
            c
        };
        // Figure eight whose small lobe is counter-clockwise (burned) and whose big lobe is
        // clockwise: the small lobe is the burned region, so it must not be cut away.
        let eight = vec![pt(0.0, 0.0), pt(0.0, 10.0), pt(6.0, 12.0), pt(4.0, 12.0), pt(10.0, 10.0), pt(10.0, 0.0)];
        let c = one_crossing(&eight, (1, 3));
        assert!(area(&eight) < 0.0);
        assert_eq!(cut_swallowtails(&eight, &c), None);
        // A counter-clockwise curl of a counter-clockwise front lies inside the body (winding 2):
        // cutting it keeps the whole body, square plus the sliver above y = 10.
        let curl = vec![
            pt(0.0, 0.0),
            pt(10.0, 0.0),
            pt(10.0, 10.0),
            pt(4.0, 10.0),
            pt(5.0, 8.0),
            pt(6.0, 11.0),
            pt(0.0, 10.0),
        ];
        let c = one_crossing(&curl, (2, 4));
        let cut = cut_swallowtails(&curl, &c).expect("a curl inside the body is cut");
        assert_eq!(cut.len(), 6);
        assert!(!cut.contains(&pt(4.0, 10.0)) && !cut.contains(&pt(5.0, 8.0)));
        assert!(is_simple(&cut));
        assert!((area(&cut) - (100.0 + 17.0 / 6.0)).abs() < 1e-9, "{}", area(&cut));
    }
}
