//! Assets of a forecast (towns, roads, power lines, parcels): when, and in how many members, the
//! fire reaches each.
//!
//! An asset is a set of points, polylines or polygons (outer rings) in the forecast's local
//! metres. A front (a member's ring, or the truth's) reaches it when the ring contains or touches
//! it: a point inside the ring or on its boundary; a line or polygon whose boundary touches the
//! ring's, that lies inside the ring, or (a polygon) that holds the ring. A member's arrival time
//! at an asset is the first snapshot time at which its front reaches it (so arrival times have the
//! resolution of the snapshot interval, as the arrival grids do, and an asset inside the start
//! ring has arrival = start time); a member that never reaches it has arrival +∞.
//!
//! Cost per snapshot: for each member, only assets it has not reached yet are tested; an asset
//! whose box misses the ring's box is rejected at once; boundaries are compared in chunks of
//! [`CHUNK`] consecutive segments, only where the chunks' boxes overlap; and when no boundaries
//! touch, one vertex of each side settles inside / outside. Members run in parallel (rayon),
//! each writing only its own row, so the results do not depend on the thread count.

use crate::geometry::ring::{covers_point, segments_touch};
use crate::geometry::Aabb;
use crate::math::Point;
use rayon::prelude::*;

/// Segments per chunk of a boundary.
pub const CHUNK: usize = 16;

/// The geometry of an asset, local metres.
#[derive(Debug, Clone, PartialEq)]
pub enum AssetShape {
    /// One or more points (Point, MultiPoint).
    Points(Vec<Point>),
    /// One or more polylines of at least 2 vertices (LineString, MultiLineString).
    Lines(Vec<Vec<Point>>),
    /// One or more rings of at least 3 vertices, not closed (Polygon, MultiPolygon; outer rings).
    Polygons(Vec<Vec<Point>>),
}

impl AssetShape {
    /// `point`, `line` or `polygon`.
    pub fn kind(&self) -> &'static str {
        match self {
            AssetShape::Points(_) => "point",
            AssetShape::Lines(_) => "line",
            AssetShape::Polygons(_) => "polygon",
        }
    }

    /// True when it has no point, line or polygon.
    pub fn is_empty(&self) -> bool {
        match self {
            AssetShape::Points(p) => p.is_empty(),
            AssetShape::Lines(v) | AssetShape::Polygons(v) => v.is_empty(),
        }
    }

    /// The box around every vertex.
    pub fn bbox(&self) -> Aabb {
        match self {
            AssetShape::Points(p) => Aabb::around(p),
            AssetShape::Lines(v) | AssetShape::Polygons(v) => {
                v.iter().fold(Aabb::EMPTY, |b, part| b.merge(&Aabb::around(part)))
            }
        }
    }
}

/// A named asset.
#[derive(Debug, Clone, PartialEq)]
pub struct Asset {
    pub name: String,
    pub shape: AssetShape,
}

/// What the forecast says about one asset.
#[derive(Debug, Clone, PartialEq)]
pub struct AssetResult {
    pub name: String,
    /// `point`, `line` or `polygon`.
    pub kind: &'static str,
    /// Members whose front reached the asset within the horizon.
    pub reached: usize,
    /// `reached` / members.
    pub probability: f64,
    /// Per level q: the arrival time (min since ignition) that at least ⌈q·M⌉ members had
    /// reached by, None when fewer arrived (the arrival quantile grids' convention).
    pub arrival_quantiles_min: Vec<(f64, Option<f64>)>,
    /// The truth's arrival time: None without a truth, Some(None) when the truth never reached it.
    pub true_arrival_min: Option<Option<f64>>,
}

/// A run of consecutive segments `start..end` of a boundary and their box.
#[derive(Debug, Clone)]
struct Chunk {
    bbox: Aabb,
    start: usize,
    end: usize,
}

/// Segment `i` of a boundary: closed (a ring, wrapping) or open (a polyline).
#[inline]
fn segment(v: &[Point], closed: bool, i: usize) -> (Point, Point) {
    let j = if closed && i + 1 == v.len() { 0 } else { i + 1 };
    (v[i], v[j])
}

fn segment_count(v: &[Point], closed: bool) -> usize {
    if closed {
        v.len()
    } else {
        v.len().saturating_sub(1)
    }
}

fn chunks(v: &[Point], closed: bool) -> Vec<Chunk> {
    let n = segment_count(v, closed);
    (0..n)
        .step_by(CHUNK)
        .map(|start| {
            let end = (start + CHUNK).min(n);
            let mut bbox = Aabb::EMPTY;
            for i in start..end {
                let (a, b) = segment(v, closed, i);
                bbox.grow(a);
                bbox.grow(b);
            }
            Chunk { bbox, start, end }
        })
        .collect()
}

/// One polyline or ring of an asset, with its box and chunks.
#[derive(Debug, Clone)]
struct Part {
    vertices: Vec<Point>,
    closed: bool,
    bbox: Aabb,
    chunks: Vec<Chunk>,
}

/// An asset made ready for the tests.
#[derive(Debug, Clone)]
struct Prepared {
    bbox: Aabb,
    points: Vec<Point>,
    parts: Vec<Part>,
}

impl Prepared {
    fn new(shape: &AssetShape) -> Self {
        let part = |v: &Vec<Point>, closed: bool| Part {
            vertices: v.clone(),
            closed,
            bbox: Aabb::around(v),
            chunks: chunks(v, closed),
        };
        let (points, parts) = match shape {
            AssetShape::Points(p) => (p.clone(), Vec::new()),
            AssetShape::Lines(v) => (Vec::new(), v.iter().map(|l| part(l, false)).collect()),
            AssetShape::Polygons(v) => (Vec::new(), v.iter().map(|r| part(r, true)).collect()),
        };
        Prepared { bbox: shape.bbox(), points, parts }
    }
}

/// A front at one snapshot: its ring, box and (built on first need) chunks.
struct Probe<'a> {
    ring: &'a [Point],
    bbox: Aabb,
    chunks: Option<Vec<Chunk>>,
}

impl<'a> Probe<'a> {
    fn new(ring: &'a [Point]) -> Self {
        Probe { ring, bbox: Aabb::around(ring), chunks: None }
    }

    fn covers(&self, p: Point) -> bool {
        self.bbox.contains(p) && covers_point(self.ring, p)
    }

    /// True when the front reaches the asset.
    fn reaches(&mut self, a: &Prepared) -> bool {
        if self.ring.len() < 3 || !a.bbox.overlaps(&self.bbox) {
            return false;
        }
        if a.points.iter().any(|&p| self.covers(p)) {
            return true;
        }
        a.parts.iter().any(|part| self.reaches_part(part))
    }

    fn reaches_part(&mut self, part: &Part) -> bool {
        if !part.bbox.overlaps(&self.bbox) {
            return false;
        }
        let ring = self.ring;
        let ring_box = self.bbox;
        let ring_chunks = self.chunks.get_or_insert_with(|| chunks(ring, true));
        for ac in part.chunks.iter().filter(|c| c.bbox.overlaps(&ring_box)) {
            for rc in ring_chunks.iter().filter(|c| c.bbox.overlaps(&ac.bbox)) {
                for i in ac.start..ac.end {
                    let (a, b) = segment(&part.vertices, part.closed, i);
                    for j in rc.start..rc.end {
                        let (c, d) = segment(ring, true, j);
                        if segments_touch(a, b, c, d) {
                            return true;
                        }
                    }
                }
            }
        }
        // No boundaries touch: the part lies wholly inside the ring or wholly outside it, and a
        // polygon either holds the whole ring or none of it.
        part.vertices.first().is_some_and(|&p| self.covers(p))
            || (part.closed && part.bbox.contains(ring[0]) && covers_point(&part.vertices, ring[0]))
    }
}

/// Arrival times of every member (and the truth) at every asset, snapshot by snapshot.
#[derive(Debug, Clone)]
pub struct AssetTracker {
    names: Vec<(String, &'static str)>,
    prepared: Vec<Prepared>,
    members: usize,
    /// Member-major: `arrival[m · assets + a]`, the index in `times` of the snapshot at which
    /// member m first reached asset a ([`NOT_YET`] until then): 4 bytes a pair.
    arrival: Vec<u32>,
    truth: Option<Vec<u32>>,
    /// The snapshot times so far, min.
    times: Vec<f64>,
}

/// An arrival not seen yet.
const NOT_YET: u32 = u32::MAX;

/// Record snapshot `k` for every asset not reached yet that `ring` reaches now.
fn update(row: &mut [u32], ring: &[Point], prepared: &[Prepared], k: u32) {
    if row.iter().all(|&s| s != NOT_YET) {
        return;
    }
    let mut front = Probe::new(ring);
    for (slot, a) in row.iter_mut().zip(prepared) {
        if *slot == NOT_YET && front.reaches(a) {
            *slot = k;
        }
    }
}

impl AssetTracker {
    /// A tracker of `assets` over `members` members, and the truth when `with_truth`.
    pub fn new(assets: &[Asset], members: usize, with_truth: bool) -> Self {
        Self {
            names: assets.iter().map(|a| (a.name.clone(), a.shape.kind())).collect(),
            prepared: assets.iter().map(|a| Prepared::new(&a.shape)).collect(),
            members,
            arrival: vec![NOT_YET; members * assets.len()],
            truth: with_truth.then(|| vec![NOT_YET; assets.len()]),
            times: Vec::new(),
        }
    }

    /// Number of assets.
    pub fn len(&self) -> usize {
        self.prepared.len()
    }

    pub fn is_empty(&self) -> bool {
        self.prepared.is_empty()
    }

    /// Record the members' fronts (`rings[m]`, absolute m, one per member) and the truth's at
    /// snapshot time `t_min`.
    pub fn snapshot(&mut self, t_min: f64, fronts: &[Vec<Vec<Point>>], truth: Option<&[Vec<Point>]>) {
        let n = self.prepared.len();
        if n == 0 {
            return;
        }
        assert_eq!(fronts.len(), self.members, "one front (its rings) per member");
        let k = u32::try_from(self.times.len()).ok().filter(|&k| k != NOT_YET).expect("fewer than 2³² snapshots");
        self.times.push(t_min);
        let prepared = &self.prepared;
        self.arrival.par_chunks_mut(n).zip(fronts.par_iter()).for_each(|(row, rings)| {
            // (a member of several fires reaches an asset when any of them does)
            for ring in rings {
                update(row, ring, prepared, k);
            }
        });
        if let (Some(row), Some(rings)) = (self.truth.as_mut(), truth) {
            for ring in rings {
                update(row, ring, prepared, k);
            }
        }
    }

    /// The time of snapshot index `k`, None for [`NOT_YET`].
    fn time(&self, k: u32) -> Option<f64> {
        self.times.get(k as usize).copied()
    }

    /// Member `m`'s arrival time at asset `a` so far.
    pub fn arrival(&self, m: usize, a: usize) -> Option<f64> {
        self.time(self.arrival[m * self.prepared.len() + a])
    }

    /// Bytes of arrival records a tracker of `assets` over `members` members keeps.
    pub fn bytes(assets: usize, members: usize) -> f64 {
        (assets as f64) * (members as f64 + 1.0) * 4.0
    }

    /// Per asset: the probability of reaching it and the arrival quantiles at `levels`.
    pub fn results(&self, levels: &[f64]) -> Vec<AssetResult> {
        let m = self.members;
        (0..self.prepared.len())
            .map(|a| {
                let mut times: Vec<f64> = (0..m).filter_map(|k| self.arrival(k, a)).collect();
                times.sort_by(f64::total_cmp);
                let quantiles = levels
                    .iter()
                    .map(|&q| {
                        // as the arrival grids: the first time at least ⌈q·M⌉ (≥ 1) members arrived
                        let need = ((q * m as f64).ceil() as usize).max(1);
                        (q, times.get(need - 1).copied())
                    })
                    .collect();
                let (name, kind) = self.names[a].clone();
                AssetResult {
                    name,
                    kind,
                    reached: times.len(),
                    probability: times.len() as f64 / m.max(1) as f64,
                    arrival_quantiles_min: quantiles,
                    true_arrival_min: self.truth.as_ref().map(|t| self.time(t[a])),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    const LEVELS: [f64; 3] = [0.1, 0.5, 0.9];

    fn square(cx: f64, cy: f64, half: f64) -> Vec<Point> {
        vec![pt(cx - half, cy - half), pt(cx + half, cy - half), pt(cx + half, cy + half), pt(cx - half, cy + half)]
    }

    fn one(name: &str, shape: AssetShape) -> Vec<Asset> {
        vec![Asset { name: name.into(), shape }]
    }

    /// Whether one front reaches one asset.
    fn hit(ring: &[Point], shape: AssetShape) -> bool {
        let mut t = AssetTracker::new(&one("a", shape), 1, false);
        t.snapshot(0.0, &[vec![ring.to_vec()]], None);
        t.arrival(0, 0).is_some()
    }

    #[test]
    fn a_point_inside_the_start_ring_arrives_at_the_start() {
        let start = regular_polygon(pt(500.0, 500.0), 100.0, 40);
        let assets = [
            Asset { name: "in".into(), shape: AssetShape::Points(vec![pt(520.0, 490.0)]) },
            Asset { name: "far".into(), shape: AssetShape::Points(vec![pt(9000.0, 9000.0)]) },
        ];
        let mut t = AssetTracker::new(&assets, 4, true);
        for k in 0..5 {
            let tm = 30.0 + k as f64;
            let r = regular_polygon(pt(500.0, 500.0), 100.0 + 10.0 * k as f64, 40);
            t.snapshot(tm, &vec![vec![r.clone()]; 4], Some(std::slice::from_ref(&start)));
        }
        let r = t.results(&LEVELS);
        assert_eq!(r[0].probability, 1.0);
        assert_eq!(r[0].reached, 4);
        assert_eq!(r[0].kind, "point");
        assert_eq!(r[0].arrival_quantiles_min, vec![(0.1, Some(30.0)), (0.5, Some(30.0)), (0.9, Some(30.0))]);
        assert_eq!(r[0].true_arrival_min, Some(Some(30.0)));
        assert_eq!(r[1].name, "far");
        assert_eq!(r[1].probability, 0.0);
        assert_eq!(r[1].arrival_quantiles_min, vec![(0.1, None), (0.5, None), (0.9, None)]);
        assert_eq!(r[1].true_arrival_min, Some(None));
        // no truth: no true arrival
        assert_eq!(AssetTracker::new(&assets, 1, false).results(&LEVELS)[0].true_arrival_min, None);
    }

    #[test]
    fn k_of_m_members_at_known_times() {
        // 10 members; member m reaches the point (0, 0) at times[m] (never for m ≥ 6), and its
        // front moves away again afterwards: the first arrival is what counts.
        let times = [10.0, 10.0, 20.0, 30.0, 40.0, 50.0];
        let m = 10;
        let assets = one("town", AssetShape::Points(vec![pt(0.0, 0.0)]));
        let mut t = AssetTracker::new(&assets, m, false);
        for s in 0..=8 {
            let tm = 10.0 * s as f64;
            let rings: Vec<Vec<Vec<Point>>> = (0..m)
                .map(|k| match times.get(k) {
                    Some(&ta) if tm >= ta && tm < ta + 15.0 => vec![square(0.0, 0.0, 50.0)],
                    _ => vec![square(1000.0, 0.0, 50.0)],
                })
                .collect();
            t.snapshot(tm, &rings, None);
        }
        let r = &t.results(&LEVELS)[0];
        assert_eq!(r.reached, 6);
        assert!((r.probability - 0.6).abs() < 1e-12);
        // ⌈0.1·10⌉ = 1st arrival, ⌈0.5·10⌉ = 5th, ⌈0.9·10⌉ = 9th > 6 arrived
        assert_eq!(r.arrival_quantiles_min, vec![(0.1, Some(10.0)), (0.5, Some(40.0)), (0.9, None)]);
        for (k, &ta) in times.iter().enumerate() {
            assert_eq!(t.arrival(k, 0), Some(ta));
        }
        assert_eq!(t.arrival(7, 0), None);
    }

    #[test]
    fn a_line_crossing_the_ring_with_no_vertex_inside_is_reached() {
        let ring = square(0.0, 0.0, 10.0);
        assert!(hit(&ring, AssetShape::Lines(vec![vec![pt(-50.0, 3.0), pt(50.0, 3.0)]])));
        // touching the boundary only
        assert!(hit(&ring, AssetShape::Lines(vec![vec![pt(-50.0, 10.0), pt(50.0, 10.0)]])));
        // wholly inside, no boundary contact
        assert!(hit(&ring, AssetShape::Lines(vec![vec![pt(-1.0, 0.0), pt(1.0, 0.0)]])));
        // passing by, its box overlapping the ring's
        assert!(!hit(&ring, AssetShape::Lines(vec![vec![pt(-50.0, 0.0), pt(0.0, 50.0)]])));
        // a long road of many segments: only its last part crosses
        let mut road: Vec<Point> = (0..200).map(|i| pt(-2000.0 + 10.0 * i as f64, 11.0)).collect();
        road.push(pt(5.0, 11.0));
        road.push(pt(5.0, -20.0));
        assert!(hit(&ring, AssetShape::Lines(vec![vec![pt(500.0, 500.0), pt(600.0, 500.0)], road.clone()])));
        road.truncate(200);
        assert!(!hit(&ring, AssetShape::Lines(vec![road])));
    }

    #[test]
    fn a_polygon_holding_the_whole_ring_is_reached() {
        let ring = regular_polygon(pt(0.0, 0.0), 20.0, 60);
        assert!(hit(&ring, AssetShape::Polygons(vec![square(0.0, 0.0, 1000.0)])));
        // overlapping without a vertex of either inside the other's … a cross of two bars
        let bar = vec![pt(-30.0, -5.0), pt(30.0, -5.0), pt(30.0, 5.0), pt(-30.0, 5.0)];
        let other = vec![pt(-5.0, -30.0), pt(5.0, -30.0), pt(5.0, 30.0), pt(-5.0, 30.0)];
        assert!(hit(&bar, AssetShape::Polygons(vec![other])));
        // inside the ring
        assert!(hit(&ring, AssetShape::Polygons(vec![square(1.0, 1.0, 2.0)])));
        // apart, with one far part and one near part that misses
        assert!(!hit(&ring, AssetShape::Polygons(vec![square(500.0, 0.0, 10.0), square(0.0, 45.0, 20.0)])));
        // the ring in a concave asset's box but outside it (an L around the fire's corner)
        let l = vec![
            pt(-100.0, -100.0),
            pt(100.0, -100.0),
            pt(100.0, -80.0),
            pt(-80.0, -80.0),
            pt(-80.0, 100.0),
            pt(-100.0, 100.0),
        ];
        assert!(!hit(&ring, AssetShape::Polygons(vec![l])));
    }

    #[test]
    fn a_member_that_reached_is_not_tested_again_and_results_do_not_depend_on_threads() {
        let assets: Vec<Asset> = (0..5)
            .map(|i| Asset { name: format!("p{i}"), shape: AssetShape::Points(vec![pt(100.0 * i as f64, 0.0)]) })
            .collect();
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut t = AssetTracker::new(&assets, 7, false);
                for s in 0..10 {
                    let rings: Vec<Vec<Vec<Point>>> = (0..7)
                        .map(|m| vec![regular_polygon(pt(0.0, 0.0), 10.0 + (s * (m + 1)) as f64 * 5.0, 32)])
                        .collect();
                    t.snapshot(s as f64, &rings, None);
                }
                t.results(&LEVELS)
            })
        };
        let a = run(1);
        assert_eq!(a, run(3));
        assert_eq!(a[0].probability, 1.0);
        assert!(a[1].probability > 0.0 && a[4].probability < 1.0, "{a:?}");
    }
}
