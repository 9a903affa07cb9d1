//! How far each member's front lies from a reference ring, measured along the reference's
//! normals: the calibration scores of an ensemble of fronts against the true perimeter, and the
//! ensemble's median (P50) front at vector precision.
//!
//! At vertex i of a counter-clockwise reference ring, the outward normal is the tangent
//! (vertex i+1 − vertex i−1) turned clockwise; d_{i,m} is the signed distance along it to member
//! m's front (the nearest crossing of the normal line, either way; positive where the member's
//! front lies outside the reference, i.e. the member burned past it). Where the line misses the
//! member altogether, the nearest distance to the member's front is used, signed by whether the
//! member contains the vertex.
//!
//! Scores of the members against the truth (the reference is the true perimeter), as issue 11
//! defines them:
//! - spread = RMS over vertices of the members' standard deviation of d;
//! - skill = RMS over vertices of the ensemble-mean d (the error of the mean front);
//! - band coverage = the share of the true perimeter's length lying between the P10 and P90
//!   fronts: a vertex (weighted by half its two edges) is in the band when the fraction of
//!   members whose front lies beyond it (d > 0) is between 0.1 and 0.9;
//! - CRPS of d against 0 (the truth), per vertex E|d| − ½E|d − d'|, averaged over vertices.

use crate::geometry::{contains_point, SegmentIndex};
use crate::math::{Point, Vector};
use rayon::prelude::*;

/// The members' fronts, each indexed for the normal-line queries: one ring per member, or a
/// member's several fires' rings (one index over all their segments).
pub struct IndexedFronts<'a> {
    rings: Vec<Vec<&'a [Point]>>,
    index: Vec<SegmentIndex>,
}

impl<'a> IndexedFronts<'a> {
    /// Index every member's one ring (rayon over rings).
    pub fn new(rings: Vec<&'a [Point]>) -> Self {
        let index = rings.par_iter().map(|r| SegmentIndex::from_ring(r)).collect();
        Self { rings: rings.into_iter().map(|r| vec![r]).collect(), index }
    }

    /// Index every member's rings (each member's fires: their segments in one index).
    pub fn of_members(fronts: &'a [Vec<Vec<Point>>]) -> Self {
        let rings: Vec<Vec<&[Point]>> = fronts.iter().map(|rs| rs.iter().map(Vec::as_slice).collect()).collect();
        let index = rings.par_iter().map(|rs| SegmentIndex::from_rings(rs)).collect();
        Self { rings, index }
    }

    pub fn len(&self) -> usize {
        self.rings.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rings.is_empty()
    }
}

/// Outward unit normal of a CCW ring at vertex `i` (zero where the neighbours coincide).
pub fn vertex_normal(ring: &[Point], i: usize) -> Vector {
    let n = ring.len();
    let t = ring[(i + 1) % n] - ring[(i + n - 1) % n];
    let l = t.norm();
    if l > 0.0 && l.is_finite() {
        Vector::new(t.y, -t.x) / l
    } else {
        Vector::zeros()
    }
}

/// Length carried by each vertex of a closed ring: half of each of its two edges.
pub fn vertex_lengths(ring: &[Point]) -> Vec<f64> {
    let n = ring.len();
    (0..n).map(|i| 0.5 * ((ring[(i + 1) % n] - ring[i]).norm() + (ring[i] - ring[(i + n - 1) % n]).norm())).collect()
}

/// The signed offset at `p` along `normal`, and the segment its normal line crossed (the hint
/// for the next probe along the reference: `near`, the previous probe's).
fn signed_offset(
    p: Point,
    normal: Vector,
    rings: &[&[Point]],
    index: &SegmentIndex,
    near: Option<usize>,
) -> (f64, Option<usize>) {
    if normal.norm_squared() > 0.0 {
        if let Some(hit) = index.nearest_line_hit_near(p, normal, near) {
            return (hit.t_m, Some(hit.segment));
        }
    }
    let d = match index.nearest(p) {
        Some(near) if rings.iter().any(|r| contains_point(r, p)) => near.distance_m,
        Some(near) => -near.distance_m,
        None => f64::NAN,
    };
    (d, None)
}

/// Probes per task of [`offsets_at`]: consecutive probes along a ring cross each member's front
/// at neighbouring segments, so each starts its search where the one before it hit.
const PROBES_PER_TASK: usize = 32;

/// d_{i,m} for every vertex i of `reference` (CCW) and every member m: row i, column m.
pub fn normal_offsets(reference: &[Point], fronts: &IndexedFronts) -> Vec<Vec<f64>> {
    let probes: Vec<(Point, Vector)> =
        (0..reference.len()).map(|i| (reference[i], vertex_normal(reference, i))).collect();
    offsets_at(&probes, fronts)
}

/// The signed offsets of every member's front from each (point, outward unit normal): row per
/// point, column per member.
pub fn offsets_at(probes: &[(Point, Vector)], fronts: &IndexedFronts) -> Vec<Vec<f64>> {
    let members = fronts.rings.len();
    probes
        .par_chunks(PROBES_PER_TASK)
        .flat_map_iter(|chunk| {
            let mut rows = vec![vec![0.0; members]; chunk.len()];
            for (m, (r, ix)) in fronts.rings.iter().zip(&fronts.index).enumerate() {
                let mut near = None;
                for (row, &(p, nrm)) in rows.iter_mut().zip(chunk) {
                    let (d, hit) = signed_offset(p, nrm, r, ix, near);
                    row[m] = d;
                    near = hit;
                }
            }
            rows
        })
        .collect()
}

/// Calibration of the members' fronts against the truth at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontCalibration {
    /// RMS over true-perimeter vertices of the members' standard deviation of d, m.
    pub spread_m: f64,
    /// RMS over vertices of the ensemble-mean d, m.
    pub skill_m: f64,
    /// Share of the true perimeter's length between the P10 and P90 fronts.
    pub band_coverage: f64,
    /// Mean over vertices of the CRPS of d against 0, m.
    pub crps_m: f64,
}

/// CRPS of the ensemble `x` (sorted in place) against the value 0.
pub fn crps_against_zero(x: &mut [f64]) -> f64 {
    let n = x.len();
    if n == 0 {
        return f64::NAN;
    }
    x.sort_by(f64::total_cmp);
    let nf = n as f64;
    let mean_abs = x.iter().map(|v| v.abs()).sum::<f64>() / nf;
    // Σ_{i<j} (x_j − x_i) over the sorted sample = Σ_i x_i (2i − n + 1)
    let pair_sum: f64 = x.iter().enumerate().map(|(i, v)| v * (2.0 * i as f64 - nf + 1.0)).sum();
    mean_abs - pair_sum / (nf * nf)
}

/// The calibration scores from the offsets of the members to the true ring (`offsets` from
/// [`normal_offsets`] with the truth as reference, `lengths` from [`vertex_lengths`]).
pub fn calibration(offsets: &[Vec<f64>], lengths: &[f64]) -> FrontCalibration {
    // each vertex's scores in parallel (the sort for its CRPS is most of the cost), summed in
    // the vertices' order as one loop would: the same bits for any thread count
    let per_vertex: Vec<Option<(f64, f64, f64, bool)>> = offsets
        .par_iter()
        .map(|row| {
            let mut d: Vec<f64> = row.iter().copied().filter(|v| v.is_finite()).collect();
            if d.len() < 2 {
                return None;
            }
            let n = d.len() as f64;
            let mean = d.iter().sum::<f64>() / n;
            let var = d.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
            let beyond = d.iter().filter(|&&v| v > 0.0).count() as f64 / n;
            Some((var, mean * mean, crps_against_zero(&mut d), (0.1..=0.9).contains(&beyond)))
        })
        .collect();
    let (mut var_sum, mut mean2_sum, mut crps_sum, mut rows) = (0.0, 0.0, 0.0, 0usize);
    let (mut in_band, mut total_len) = (0.0, 0.0);
    for (scores, &len) in per_vertex.iter().zip(lengths) {
        let Some((var, mean2, crps, banded)) = *scores else { continue };
        var_sum += var;
        mean2_sum += mean2;
        crps_sum += crps;
        rows += 1;
        total_len += len;
        if banded {
            in_band += len;
        }
    }
    if rows == 0 {
        return FrontCalibration { spread_m: f64::NAN, skill_m: f64::NAN, band_coverage: f64::NAN, crps_m: f64::NAN };
    }
    let r = rows as f64;
    FrontCalibration {
        spread_m: (var_sum / r).sqrt(),
        skill_m: (mean2_sum / r).sqrt(),
        band_coverage: if total_len > 0.0 { in_band / total_len } else { f64::NAN },
        crps_m: crps_sum / r,
    }
}

/// Each vertex of `reference` moved along its normal by `pick` of its finite offsets (sorted);
/// a vertex with none stays where it is.
fn moved_by(reference: &[Point], offsets: &[Vec<f64>], pick: impl Fn(&[f64]) -> f64 + Sync) -> Vec<Point> {
    // vertex by vertex in parallel (a sort each), collected in order
    reference
        .par_iter()
        .enumerate()
        .map(|(i, &p)| {
            let mut d: Vec<f64> = offsets[i].iter().copied().filter(|v| v.is_finite()).collect();
            if d.is_empty() {
                return p;
            }
            d.sort_by(f64::total_cmp);
            p + vertex_normal(reference, i) * pick(&d)
        })
        .collect()
}

/// Each vertex of `reference` moved along its normal by the median of its offsets: the median
/// front (P50) at the reference's vertices; the caller clips its loops.
pub fn median_front(reference: &[Point], offsets: &[Vec<f64>]) -> Vec<Point> {
    moved_by(reference, offsets, |d| {
        let k = d.len();
        if k % 2 == 1 {
            d[k / 2]
        } else {
            0.5 * (d[k / 2 - 1] + d[k / 2])
        }
    })
}

/// Each vertex of `reference` moved along its normal by the `q`-quantile of its offsets (linear
/// between order statistics, as R's type 7): at q = 0.9 the front one member in ten burned past
/// (the loop's `swe_p10`, named as burn-probability contours are), at q = 0.1 the one nine in
/// ten burned past (`swe_p90`); the caller clips its loops. A vertex with no finite offset stays
/// where it is.
pub fn quantile_front(reference: &[Point], offsets: &[Vec<f64>], q: f64) -> Vec<Point> {
    moved_by(reference, offsets, |d| {
        let h = q.clamp(0.0, 1.0) * (d.len() - 1) as f64;
        let lo = h.floor() as usize;
        let hi = (lo + 1).min(d.len() - 1);
        d[lo] + (h - lo as f64) * (d[hi] - d[lo])
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    fn circles(radii: &[f64]) -> Vec<Vec<Point>> {
        radii.iter().map(|&r| regular_polygon(pt(0.0, 0.0), r, 720)).collect()
    }

    #[test]
    fn offsets_to_concentric_circles_are_the_radius_differences() {
        let truth = regular_polygon(pt(0.0, 0.0), 1000.0, 360);
        let members = circles(&[900.0, 1000.0, 1100.0, 1300.0]);
        let fronts = IndexedFronts::new(members.iter().map(|r| r.as_slice()).collect());
        let d = normal_offsets(&truth, &fronts);
        for row in &d {
            for (got, want) in row.iter().zip([-100.0, 0.0, 100.0, 300.0]) {
                assert!((got - want).abs() < 0.2, "{got} vs {want}");
            }
        }
        let c = calibration(&d, &vertex_lengths(&truth));
        // offsets −100, 0, 100, 300: mean 75, sd = sqrt(((175² + 75² + 25² + 225²)/3))
        let sd = ((175.0f64.powi(2) + 75.0f64.powi(2) + 25.0f64.powi(2) + 225.0f64.powi(2)) / 3.0).sqrt();
        assert!((c.skill_m - 75.0).abs() < 0.2 && (c.spread_m - sd).abs() < 0.2, "{c:?}");
        // half the members burned past the truth everywhere: inside the band
        assert!((c.band_coverage - 1.0).abs() < 1e-12);
        let med = median_front(&truth, &d);
        let r: f64 = med.iter().map(|p| p.coords.norm()).sum::<f64>() / med.len() as f64;
        assert!((r - 1050.0).abs() < 0.3, "P50 radius {r}");
    }

    #[test]
    fn quantile_fronts_of_concentric_members_are_their_quantile_radii() {
        let reference = regular_polygon(pt(0.0, 0.0), 1000.0, 360);
        // eleven members at 900, 920, …, 1100 m: type-7 quantiles at 0.1 and 0.9 are 920 and 1080
        let radii: Vec<f64> = (0..11).map(|k| 900.0 + 20.0 * k as f64).collect();
        let members = circles(&radii);
        let fronts = IndexedFronts::new(members.iter().map(|r| r.as_slice()).collect());
        let d = normal_offsets(&reference, &fronts);
        for (q, want) in [(0.1, 920.0), (0.9, 1080.0), (0.0, 900.0), (1.0, 1100.0), (0.25, 950.0)] {
            let ring = quantile_front(&reference, &d, q);
            for p in &ring {
                assert!((p.coords.norm() - want).abs() < 0.3, "q {q}: {} vs {want}", p.coords.norm());
            }
        }
        // no finite offset: the vertex stays
        let nan = vec![vec![f64::NAN; 11]; reference.len()];
        assert_eq!(quantile_front(&reference, &nan, 0.1), reference);
    }

    #[test]
    fn band_coverage_counts_only_the_length_in_the_band() {
        let truth = regular_polygon(pt(0.0, 0.0), 1000.0, 400);
        // every member is larger than the truth: the truth lies inside the P90 front
        let members = circles(&[1100.0, 1150.0, 1200.0, 1250.0, 1300.0]);
        let fronts = IndexedFronts::new(members.iter().map(|r| r.as_slice()).collect());
        let c = calibration(&normal_offsets(&truth, &fronts), &vertex_lengths(&truth));
        assert_eq!(c.band_coverage, 0.0);
        assert!((c.skill_m - 200.0).abs() < 0.3);
    }

    #[test]
    fn crps_of_an_ensemble() {
        // one member: |x|
        assert_eq!(crps_against_zero(&mut [3.0]), 3.0);
        // two members a, b: (|a| + |b|)/2 − |a − b|/4
        let v = crps_against_zero(&mut [2.0, -1.0]);
        assert!((v - (1.5 - 0.75)).abs() < 1e-12, "{v}");
        // brute force on a larger one
        let mut x: Vec<f64> = (0..25).map(|i| ((i * 7 % 11) as f64 - 4.0) * 1.3).collect();
        let n = x.len() as f64;
        let brute = x.iter().map(|v: &f64| v.abs()).sum::<f64>() / n
            - x.iter().flat_map(|a| x.iter().map(move |b| (a - b).abs())).sum::<f64>() / (2.0 * n * n);
        assert!((crps_against_zero(&mut x) - brute).abs() < 1e-12);
    }
}
