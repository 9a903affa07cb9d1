//! A static bounding-volume hierarchy over the segments of a ring or polyline, in `f64`.
//!
//! The metrics ask two questions many times against one perimeter: "nearest point to p" and
//! "nearest crossing of the line through p along n". A brute-force scan is O(M) per question
//! (O(N·M) per metric call); this tree answers both in about O(log M). It is `f64` because at
//! 10–25 km from the origin an `f32` coordinate has a resolution of about 1–2 mm, so two
//! identical rings would not give exactly zero error. (parry2d, once listed as a dependency, is
//! `f32` and was never used; parry2d-f64's BVH could answer the same queries, but every metric
//! value of the paper's runs comes from this tree, tested against brute force, so it stays.)
//!
//! Build: bottom-up over runs of consecutive segments (a perimeter's neighbours in order are
//! neighbours in space), leaves of up to `LEAF_SIZE` (4) segments, O(n). Queries walk the tree
//! depth first, nearer child first, and prune every box that cannot beat the best answer so far.

use crate::geometry::Aabb;
use crate::math::{Point, Vector};

/// Segments per leaf: small enough to prune well, big enough to keep the tree shallow.
const LEAF_SIZE: usize = 4;
/// Padding of leaf boxes, m: far above the rounding of 25 km coordinates (~4e-12 m), far
/// below anything the metrics resolve.
const BOX_PAD_M: f64 = 1e-6;

#[derive(Debug, Clone, Copy)]
enum Kind {
    /// Children at these node indices.
    Inner(u32, u32),
    /// Segments `order[start..start + count]`.
    Leaf(u32, u32),
}

#[derive(Debug, Clone, Copy)]
struct Node {
    bbox: Aabb,
    kind: Kind,
}

/// The closest point of an indexed set of segments to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// Euclidean distance, m.
    pub distance_m: f64,
    /// The closest point.
    pub point: Point,
    /// Index of the segment it lies on.
    pub segment: usize,
}

/// A crossing of a query line with an indexed segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineHit {
    /// Signed parameter along the (unit) query direction: the hit is `origin + t·dir`, so
    /// |t| is the distance in metres.
    pub t_m: f64,
    /// The crossing point.
    pub point: Point,
    /// Index of the segment crossed.
    pub segment: usize,
}

/// Static BVH over segments; see the module docs.
#[derive(Debug, Clone)]
pub struct SegmentIndex {
    segs: Vec<(Point, Point)>,
    /// Length of each segment (the line query's parallel test needs it for every segment it
    /// meets, a square root each time).
    seg_len: Vec<f64>,
    nodes: Vec<Node>,
    root: u32,
}

impl SegmentIndex {
    /// Index the closing segments of a ring (vertex i to vertex i+1, last to first). A ring of
    /// one vertex is one degenerate segment; an empty ring gives an empty index.
    pub fn from_ring(ring: &[Point]) -> Self {
        Self::from_rings(&[ring])
    }

    /// Index the closing segments of several rings (a front of several fires), ring after ring.
    pub fn from_rings(rings: &[&[Point]]) -> Self {
        Self::from_segments(
            rings
                .iter()
                .flat_map(|r| {
                    let n = r.len();
                    (0..n).map(move |i| (r[i], r[(i + 1) % n]))
                })
                .collect(),
        )
    }

    /// Index an open polyline (n − 1 segments).
    pub fn from_polyline(line: &[Point]) -> Self {
        Self::from_segments(line.windows(2).map(|w| (w[0], w[1])).collect())
    }

    /// Index arbitrary segments; segments with non-finite coordinates are dropped, since no
    /// distance to them means anything (the `segment` numbers of answers count the kept ones).
    /// Any order gives correct answers; path order (as along a perimeter) gives fast ones.
    pub fn from_segments(segs: Vec<(Point, Point)>) -> Self {
        let segs: Vec<(Point, Point)> = segs
            .into_iter()
            .filter(|(a, b)| a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite())
            .collect();
        let mut nodes = Vec::with_capacity(2 * segs.len().div_ceil(LEAF_SIZE));
        let root = if segs.is_empty() { 0 } else { build(&segs, &mut nodes) };
        let seg_len = segs.iter().map(|(a, b)| (b - a).norm()).collect();
        SegmentIndex { segs, seg_len, nodes, root }
    }

    /// Number of indexed segments.
    pub fn len(&self) -> usize {
        self.segs.len()
    }

    /// True when no segment is indexed.
    pub fn is_empty(&self) -> bool {
        self.segs.is_empty()
    }

    /// Closest point of the segments to `p`; `None` for an empty index or a non-finite `p`.
    pub fn nearest(&self, p: Point) -> Option<Nearest> {
        if self.nodes.is_empty() || !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        let mut best_d2 = f64::INFINITY;
        let mut best: Option<(Point, usize)> = None;
        let mut stack = NodeStack::new(self.root);
        while let Some(ni) = stack.pop() {
            let node = &self.nodes[ni as usize];
            if node.bbox.dist2(p) >= best_d2 && best.is_some() {
                continue;
            }
            match node.kind {
                Kind::Leaf(start, count) => {
                    for pos in start as usize..(start + count) as usize {
                        let (a, b) = self.segs[pos];
                        let q = closest_on_segment(p, a, b);
                        let d2 = (p - q).norm_squared();
                        if d2 < best_d2 || best.is_none() {
                            best_d2 = d2;
                            best = Some((q, pos));
                        }
                    }
                }
                Kind::Inner(l, r) => {
                    let dl = self.nodes[l as usize].bbox.dist2(p);
                    let dr = self.nodes[r as usize].bbox.dist2(p);
                    // Push the farther child first so the nearer one is searched first.
                    if dl <= dr {
                        stack.push(r);
                        stack.push(l);
                    } else {
                        stack.push(l);
                        stack.push(r);
                    }
                }
            }
        }
        best.map(|(point, segment)| Nearest { distance_m: best_d2.sqrt(), point, segment })
    }

    /// True when some segment passes within `radius_m` of `p` (distance ≤ `radius_m`). The
    /// same answer as `nearest(p)`'s distance compared with the radius, but it stops at the
    /// first segment close enough and never opens a box farther away: a far point costs one
    /// box test. False for an empty index or a non-finite `p`.
    pub fn any_within(&self, p: Point, radius_m: f64) -> bool {
        if self.nodes.is_empty() || !(p.x.is_finite() && p.y.is_finite()) || !(radius_m >= 0.0) {
            return false;
        }
        let r2 = radius_m * radius_m;
        let mut stack = NodeStack::new(self.root);
        while let Some(ni) = stack.pop() {
            let node = &self.nodes[ni as usize];
            if node.bbox.dist2(p) > r2 {
                continue;
            }
            match node.kind {
                Kind::Leaf(start, count) => {
                    for pos in start as usize..(start + count) as usize {
                        let (a, b) = self.segs[pos];
                        if (p - closest_on_segment(p, a, b)).norm_squared().sqrt() <= radius_m {
                            return true;
                        }
                    }
                }
                Kind::Inner(l, r) => {
                    stack.push(l);
                    stack.push(r);
                }
            }
        }
        false
    }

    /// The crossing of the infinite line `origin + t·dir` with the segments that has the least
    /// |t| (both directions along the line). `dir` must be a unit vector for |t| to be metres.
    /// A segment lying on the line counts at its point nearest to `origin`. `None` when the
    /// line misses every segment.
    pub fn nearest_line_hit(&self, origin: Point, dir: Vector) -> Option<LineHit> {
        if !self.line_query_ok(origin, dir) {
            return None;
        }
        self.line_search(origin, dir, None)
    }

    /// [`SegmentIndex::nearest_line_hit`] for a query next to an earlier one (the next probe
    /// along a ring): the segments stored within [`NEAR_WINDOW`] places of `near` (the earlier
    /// hit's `segment`; the tree stores neighbours in space next to each other) are tried
    /// first, and the tree is then searched only for a crossing nearer than theirs. The same
    /// distance as the plain query; where two crossings are exactly as near, either may be the
    /// one returned.
    pub fn nearest_line_hit_near(&self, origin: Point, dir: Vector, near: Option<usize>) -> Option<LineHit> {
        if !self.line_query_ok(origin, dir) {
            return None;
        }
        let seed = near.filter(|&k| k < self.segs.len()).and_then(|k| {
            let dir_len = dir.norm();
            let (lo, hi) = (k.saturating_sub(NEAR_WINDOW), (k + NEAR_WINDOW + 1).min(self.segs.len()));
            let mut best: Option<LineHit> = None;
            for pos in lo..hi {
                let (a, b) = self.segs[pos];
                if let Some((t, q)) = line_segment_hit_with(origin, dir, dir_len, a, b, self.seg_len[pos]) {
                    if best.as_ref().is_none_or(|h| t.abs() < h.t_m.abs()) {
                        best = Some(LineHit { t_m: t, point: q, segment: pos });
                    }
                }
            }
            best
        });
        self.line_search(origin, dir, seed)
    }

    fn line_query_ok(&self, origin: Point, dir: Vector) -> bool {
        !self.nodes.is_empty()
            && origin.x.is_finite()
            && origin.y.is_finite()
            && dir.x.is_finite()
            && dir.y.is_finite()
            && dir.norm_squared() != 0.0
    }

    /// The tree's depth-first search for the nearest crossing, from `seed` (a crossing known
    /// already: only nearer ones are searched for).
    fn line_search(&self, origin: Point, dir: Vector, seed: Option<LineHit>) -> Option<LineHit> {
        let mut best_abs = seed.as_ref().map_or(f64::INFINITY, |h| h.t_m.abs());
        let mut best: Option<LineHit> = seed;
        let mut stack = NodeStack::new((self.root, 0.0));
        // per query, not per box or segment: the inverse direction of the slab tests and the
        // direction's length
        let inv = Vector::new(1.0 / dir.x, 1.0 / dir.y);
        let dir_len = dir.norm();
        while let Some((ni, lower)) = stack.pop() {
            if lower > best_abs {
                continue;
            }
            let node = &self.nodes[ni as usize];
            match node.kind {
                Kind::Leaf(start, count) => {
                    for pos in start as usize..(start + count) as usize {
                        let (a, b) = self.segs[pos];
                        if let Some((t, q)) = line_segment_hit_with(origin, dir, dir_len, a, b, self.seg_len[pos]) {
                            if t.abs() < best_abs {
                                best_abs = t.abs();
                                best = Some(LineHit { t_m: t, point: q, segment: pos });
                            }
                        }
                    }
                }
                Kind::Inner(l, r) => {
                    let mut kids: [(u32, f64); 2] = [(l, f64::INFINITY), (r, f64::INFINITY)];
                    for kid in kids.iter_mut() {
                        let bb = &self.nodes[kid.0 as usize].bbox;
                        if let Some((t0, t1)) = bb.line_interval_inv(origin, dir, inv, -best_abs, best_abs) {
                            kid.1 = if t0 <= 0.0 && t1 >= 0.0 { 0.0 } else { t0.abs().min(t1.abs()) };
                        }
                    }
                    kids.sort_by(|x, y| y.1.total_cmp(&x.1));
                    for (k, lb) in kids {
                        if lb.is_finite() {
                            stack.push((k, lb));
                        }
                    }
                }
            }
        }
        best
    }
}

/// How many stored places either side of an earlier hit [`SegmentIndex::nearest_line_hit_near`]
/// tries before it searches the tree.
pub const NEAR_WINDOW: usize = 4;

/// The depth-first stack of a query, on the call's stack frame: a query runs thousands of
/// times per step, and a heap stack per query cost more than the search. The tree pairs nodes
/// level by level, so its depth is at most log2 of the node count (< 32 for `u32` indices) and
/// a walk holds at most depth + 1 entries; the spill vector is there only so that no bound is
/// trusted blindly.
struct NodeStack<T: Copy> {
    inline: [T; 64],
    len: usize,
    spill: Vec<T>,
}

impl<T: Copy> NodeStack<T> {
    fn new(first: T) -> Self {
        NodeStack { inline: [first; 64], len: 1, spill: Vec::new() }
    }

    fn push(&mut self, v: T) {
        if self.len < self.inline.len() {
            self.inline[self.len] = v;
            self.len += 1;
        } else {
            self.spill.push(v);
        }
    }

    fn pop(&mut self) -> Option<T> {
        if let Some(v) = self.spill.pop() {
            return Some(v);
        }
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        Some(self.inline[self.len])
    }
}

/// Bottom-up build over runs of consecutive segments: leaves are runs of [`LEAF_SIZE`], each
/// parent joins two neighbouring nodes. Consecutive segments of a perimeter are neighbours in
/// space, so the boxes are as tight as a sorted split's at O(n) cost and no sorting. Returns
/// the root's index (the last node).
fn build(segs: &[(Point, Point)], nodes: &mut Vec<Node>) -> u32 {
    let mut level: Vec<u32> = Vec::with_capacity(segs.len().div_ceil(LEAF_SIZE));
    for (k, chunk) in segs.chunks(LEAF_SIZE).enumerate() {
        let mut bbox = Aabb::EMPTY;
        for &(a, b) in chunk {
            bbox.grow(a);
            bbox.grow(b);
        }
        // Pad leaves by a micrometre so that rounding in the slab test cannot drop a line
        // that crosses a segment exactly at its box's edge (axis-parallel segments).
        for k in 0..2 {
            bbox.min[k] -= BOX_PAD_M;
            bbox.max[k] += BOX_PAD_M;
        }
        level.push(nodes.len() as u32);
        nodes.push(Node { bbox, kind: Kind::Leaf((k * LEAF_SIZE) as u32, chunk.len() as u32) });
    }
    while level.len() > 1 {
        let mut up = Vec::with_capacity(level.len().div_ceil(2));
        for pair in level.chunks(2) {
            if let [l, r] = *pair {
                let bbox = nodes[l as usize].bbox.merge(&nodes[r as usize].bbox);
                up.push(nodes.len() as u32);
                nodes.push(Node { bbox, kind: Kind::Inner(l, r) });
            } else {
                up.push(pair[0]);
            }
        }
        level = up;
    }
    level[0]
}

use crate::geometry::closest_on_segment;

fn cross(u: Vector, v: Vector) -> f64 {
    u.x * v.y - u.y * v.x
}

/// The brute-force reference of the tests: [`line_segment_hit_with`] computing the lengths.
#[cfg(test)]
fn line_segment_hit(o: Point, d: Vector, a: Point, b: Point) -> Option<(f64, Point)> {
    line_segment_hit_with(o, d, d.norm(), a, b, (b - a).norm())
}

/// Crossing of the line `o + t·d` with segment [a, b]: (t, point), given `d_len` = |d| and
/// `e_len` = |b − a| (computed once per query and once per segment). The segment parameter gets
/// a tolerance of a few ulps so a line through a shared vertex is not missed by rounding.
fn line_segment_hit_with(o: Point, d: Vector, d_len: f64, a: Point, b: Point, e_len: f64) -> Option<(f64, Point)> {
    const S_TOL: f64 = 1e-12;
    let e = b - a;
    let denom = cross(d, e);
    let w = a - o;
    let scale = d_len * e_len;
    if denom.abs() <= 1e-14 * scale || scale == 0.0 {
        // Parallel (or a degenerate segment): a hit only if the segment lies on the line.
        let off = cross(d, w);
        if off.abs() > 1e-9 * d_len * (w.norm() + 1.0) {
            return None;
        }
        let dn2 = d.norm_squared();
        let ta = w.dot(&d) / dn2;
        let tb = (b - o).dot(&d) / dn2;
        let (t0, t1) = if ta <= tb { (ta, tb) } else { (tb, ta) };
        let t = if t0 <= 0.0 && t1 >= 0.0 {
            0.0
        } else if t0 > 0.0 {
            t0
        } else {
            t1
        };
        return Some((t, o + d * t));
    }
    let t = cross(w, e) / denom;
    let s = cross(w, d) / denom;
    if (-S_TOL..=1.0 + S_TOL).contains(&s) {
        Some((t, a + e * s.clamp(0.0, 1.0)))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    fn brute_nearest(p: Point, ring: &[Point]) -> f64 {
        let n = ring.len();
        (0..n).map(|i| (p - closest_on_segment(p, ring[i], ring[(i + 1) % n])).norm()).fold(f64::INFINITY, f64::min)
    }

    fn brute_line(o: Point, d: Vector, ring: &[Point]) -> Option<f64> {
        let n = ring.len();
        (0..n).filter_map(|i| line_segment_hit(o, d, ring[i], ring[(i + 1) % n]).map(|(t, _)| t.abs())).reduce(f64::min)
    }

    /// A wiggly star ring so that many boxes overlap.
    fn star(n: usize) -> Vec<Point> {
        (0..n)
            .map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = 1000.0 + 300.0 * (7.0 * a).sin() + 50.0 * (31.0 * a).cos();
                pt(10_000.0 + r * a.cos(), 10_000.0 + r * a.sin())
            })
            .collect()
    }

    #[test]
    fn nearest_matches_brute_force() {
        let ring = star(997);
        let idx = SegmentIndex::from_ring(&ring);
        for k in 0..300 {
            let a = k as f64 * 0.37;
            let r = 200.0 + (k as f64 * 13.7) % 1800.0;
            let p = pt(10_000.0 + r * a.cos(), 10_000.0 + r * a.sin());
            let got = idx.nearest(p).unwrap().distance_m;
            let want = brute_nearest(p, &ring);
            assert!((got - want).abs() < 1e-9, "k={k}: {got} vs {want}");
        }
    }

    /// `any_within` is `nearest`'s distance against the radius, on both sides of the boundary
    /// (radii just under and at the nearest distance) and for far and non-finite queries.
    #[test]
    fn any_within_agrees_with_nearest() {
        let ring = star(997);
        let idx = SegmentIndex::from_ring(&ring);
        for k in 0..300 {
            let a = k as f64 * 0.53;
            let r = (k as f64 * 11.9) % 2600.0;
            let p = pt(10_000.0 + r * a.cos(), 10_000.0 + r * a.sin());
            let d = idx.nearest(p).unwrap().distance_m;
            for radius in [0.0, 0.5 * d, d * (1.0 - 1e-9), d, d * (1.0 + 1e-9), 2.0 * d + 10.0] {
                assert_eq!(idx.any_within(p, radius), d <= radius, "k={k} radius={radius} d={d}");
            }
        }
        assert!(!idx.any_within(pt(f64::NAN, 0.0), 1e9));
        assert!(!idx.any_within(pt(10_000.0, 10_000.0), f64::NAN));
        assert!(!SegmentIndex::from_ring(&[]).any_within(pt(0.0, 0.0), 1e9));
    }

    /// The query stack spills to the heap past its inline part and still pops in order.
    #[test]
    fn node_stack_spills_and_keeps_order() {
        let mut s = NodeStack::new(0u32);
        for v in 1..200u32 {
            s.push(v);
        }
        for v in (0..200u32).rev() {
            assert_eq!(s.pop(), Some(v));
        }
        assert_eq!(s.pop(), None);
    }

    /// The query from a hint gives the plain query's crossing whatever the hint: none, the
    /// right segment, a neighbour, one far away, one past the end.
    #[test]
    fn line_hit_near_a_hint_is_the_plain_line_hit() {
        let ring = star(501);
        let idx = SegmentIndex::from_ring(&ring);
        let n = idx.segs.len();
        let mut hinted = 0;
        for k in 0..300 {
            let a = k as f64 * 0.91;
            let r = (k as f64 * 17.3) % 2500.0;
            let o = pt(10_000.0 + r * a.cos(), 10_000.0 + r * a.sin());
            let dir = Vector::new((k as f64 * 2.3).cos(), (k as f64 * 2.3).sin());
            let plain = idx.nearest_line_hit(o, dir);
            let right = plain.as_ref().map(|h| h.segment);
            for near in [None, right, right.map(|s| s + 3), right.map(|s| (s + n / 2) % n), Some(n + 7)] {
                let got = idx.nearest_line_hit_near(o, dir, near);
                assert_eq!(got.as_ref().map(|h| h.t_m), plain.as_ref().map(|h| h.t_m), "k={k} near={near:?}");
                hinted += near.is_some() as usize;
            }
        }
        assert!(hinted > 600, "{hinted}");
        assert!(idx.nearest_line_hit_near(pt(f64::NAN, 0.0), Vector::new(1.0, 0.0), Some(0)).is_none());
    }

    #[test]
    fn line_hit_matches_brute_force() {
        let ring = star(501);
        let idx = SegmentIndex::from_ring(&ring);
        for k in 0..300 {
            let a = k as f64 * 0.91;
            let r = (k as f64 * 17.3) % 2500.0;
            let o = pt(10_000.0 + r * a.cos(), 10_000.0 + r * a.sin());
            let dir = Vector::new((k as f64 * 2.3).cos(), (k as f64 * 2.3).sin());
            let got = idx.nearest_line_hit(o, dir).map(|h| h.t_m.abs());
            let want = brute_line(o, dir, &ring);
            match (got, want) {
                (Some(g), Some(w)) => assert!((g - w).abs() < 1e-9, "k={k}: {g} vs {w}"),
                (None, None) => {}
                other => panic!("k={k}: {other:?}"),
            }
        }
    }

    #[test]
    fn line_hits_both_directions_and_misses() {
        let sq = vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, 10.0), pt(0.0, 10.0)];
        let idx = SegmentIndex::from_ring(&sq);
        // From inside, 3 m from the left edge, looking right: nearest hit is behind (t = −3).
        let h = idx.nearest_line_hit(pt(3.0, 5.0), Vector::new(1.0, 0.0)).unwrap();
        assert!((h.t_m + 3.0).abs() < 1e-12 && (h.point - pt(0.0, 5.0)).norm() < 1e-12);
        // Along a line that passes above the square: a miss.
        assert!(idx.nearest_line_hit(pt(3.0, 20.0), Vector::new(1.0, 0.0)).is_none());
        // Along the line containing the bottom edge: the edge itself counts, nearest end.
        let h = idx.nearest_line_hit(pt(-4.0, 0.0), Vector::new(1.0, 0.0)).unwrap();
        assert!((h.t_m - 4.0).abs() < 1e-12);
    }

    #[test]
    fn empty_and_degenerate_inputs() {
        let idx = SegmentIndex::from_ring(&[]);
        assert!(idx.is_empty() && idx.nearest(pt(0.0, 0.0)).is_none());
        assert!(idx.nearest_line_hit(pt(0.0, 0.0), Vector::new(1.0, 0.0)).is_none());
        let one = SegmentIndex::from_ring(&[pt(3.0, 4.0)]);
        assert!((one.nearest(pt(0.0, 0.0)).unwrap().distance_m - 5.0).abs() < 1e-12);
        let ring = regular_polygon(pt(0.0, 0.0), 10.0, 16);
        let idx = SegmentIndex::from_ring(&ring);
        assert!(idx.nearest(pt(f64::NAN, 0.0)).is_none());
        assert!(idx.nearest_line_hit(pt(0.0, 0.0), Vector::new(0.0, 0.0)).is_none());
        let nan_ring = vec![pt(0.0, 0.0), pt(f64::NAN, 1.0), pt(1.0, 1.0)];
        let idx = SegmentIndex::from_ring(&nan_ring);
        assert_eq!(idx.len(), 1);
    }
}
