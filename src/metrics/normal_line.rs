//! Paper eq. (8) and Fig. 3: the distance from each segment midpoint of an estimated
//! perimeter to the true perimeter, measured along the segment's normal line.
//!
//! For segment i of the estimate, κ̂_i is its midpoint; the line through κ̂_i perpendicular to
//! the segment is followed in BOTH directions and κ_i is its crossing with the true perimeter
//! nearest to κ̂_i; d_i = |κ̂_i − κ_i| (MODEL.md, "Error metric"). When the line misses the
//! truth altogether (possible only when κ̂_i lies outside the true region) or the segment has
//! zero length (no normal), κ_i falls back to the nearest point of the truth and the fallback is
//! counted. The same distances, against the measured perimeter, are the d^m of Algorithm 1's
//! waypoints, so they are exposed per segment by [`segment_distances`].

use super::PerimeterError;
use crate::geometry::SegmentIndex;
use crate::math::{Point, Vector};

/// The distance of one estimate segment to the truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentDistance {
    /// κ̂_i: the segment's midpoint.
    pub midpoint: Point,
    /// κ_i: the matched point of the truth (NaN when the truth is empty).
    pub matched: Point,
    /// d_i = |κ̂_i − κ_i|, m (NaN when the truth is empty).
    pub distance_m: f64,
    /// Length of the estimate segment, m.
    pub length_m: f64,
    /// True when the normal line missed (or there was no normal) and the nearest point was used.
    pub fallback: bool,
}

/// d_i for every segment of the closed ring `estimate` (segment i runs from vertex i to
/// vertex i+1, the last one back to vertex 0) against the indexed truth.
pub fn segment_distances(estimate: &[Point], truth: &SegmentIndex) -> Vec<SegmentDistance> {
    let n = estimate.len();
    (0..n).map(|i| segment_distance(estimate[i], estimate[(i + 1) % n], truth)).collect()
}

fn segment_distance(a: Point, b: Point, truth: &SegmentIndex) -> SegmentDistance {
    let midpoint = Point::from((a.coords + b.coords) * 0.5);
    let e = b - a;
    let length_m = e.norm();
    if length_m > 0.0 && length_m.is_finite() {
        let normal = Vector::new(-e.y, e.x) / length_m;
        if let Some(hit) = truth.nearest_line_hit(midpoint, normal) {
            return SegmentDistance {
                midpoint,
                matched: hit.point,
                distance_m: hit.t_m.abs(),
                length_m,
                fallback: false,
            };
        }
    }
    match truth.nearest(midpoint) {
        Some(near) => {
            SegmentDistance { midpoint, matched: near.point, distance_m: near.distance_m, length_m, fallback: true }
        }
        None => SegmentDistance {
            midpoint,
            matched: Point::new(f64::NAN, f64::NAN),
            distance_m: f64::NAN,
            length_m,
            fallback: true,
        },
    }
}

/// Paper eq. (8) between `estimate` and `truth` (closed rings; orientation does not matter).
///
/// `eps_d_m` is the plain mean of d_i over the N_d segments, as the paper has it;
/// `length_weighted_m` weights each d_i by its segment's length, which removes the bias toward
/// wherever the estimate happens to have dense vertices. An empty estimate has no segments and
/// gives zeros; an estimate against an empty truth gives NaN (there is nothing to be near).
///
/// ```
/// use firefront::geometry::regular_polygon;
/// use firefront::math::pt;
/// use firefront::metrics::eps_d;
/// let truth = regular_polygon(pt(0.0, 0.0), 100.0, 720);
/// let estimate = regular_polygon(pt(0.0, 0.0), 80.0, 360);
/// let e = eps_d(&estimate, &truth);
/// assert!((e.eps_d_m - 20.0).abs() < 0.1 && e.fallbacks == 0 && e.segments == 360);
/// ```
pub fn eps_d(estimate: &[Point], truth: &[Point]) -> PerimeterError {
    eps_d_indexed(estimate, &SegmentIndex::from_ring(truth))
}

/// [`eps_d`] against a truth indexed once and reused (e.g. for SWS, SWH and MWU at one time).
pub fn eps_d_indexed(estimate: &[Point], truth: &SegmentIndex) -> PerimeterError {
    eps_d_of_fires(std::slice::from_ref(&estimate), truth)
}

/// Eq. (8) for an estimate of several separate fires (each a closed ring) against the indexed
/// truth (all its fires, [`SegmentIndex::from_rings`]): the mean over every segment of every
/// ring, so a fire counts by its segments as a stretch of one perimeter does. One ring is
/// [`eps_d_indexed`].
pub fn eps_d_of_fires<R: AsRef<[Point]>>(estimate: &[R], truth: &SegmentIndex) -> PerimeterError {
    let (mut sum, mut wsum, mut lsum, mut fallbacks) = (0.0, 0.0, 0.0, 0usize);
    let mut n = 0usize;
    for ring in estimate {
        let ring = ring.as_ref();
        let m = ring.len();
        for i in 0..m {
            let s = segment_distance(ring[i], ring[(i + 1) % m], truth);
            sum += s.distance_m;
            if s.length_m.is_finite() {
                wsum += s.distance_m * s.length_m;
                lsum += s.length_m;
            }
            fallbacks += s.fallback as usize;
        }
        n += m;
    }
    let eps_d_m = if n > 0 { sum / n as f64 } else { 0.0 };
    // A ring of coincident vertices has no length to weight by: the plain mean is the answer.
    let length_weighted_m = if lsum > 0.0 { wsum / lsum } else { eps_d_m };
    PerimeterError { eps_d_m, length_weighted_m, fallbacks, segments: n }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    fn square(x0: f64, y0: f64, side: f64) -> Vec<Point> {
        vec![pt(x0, y0), pt(x0 + side, y0), pt(x0 + side, y0 + side), pt(x0, y0 + side)]
    }

    /// Concentric circles r1 (estimate, n1 vertices) vs r2 (truth, n2 vertices): every normal
    /// of the estimate passes through the centre, so d_i = r2' − r1·cos(π/n1), where r2' is
    /// the truth polygon's radius along that ray, between r2·cos(π/n2) and r2. The bounds below
    /// are those sagittas, not a fudge factor.
    #[test]
    fn several_fires_count_every_segment_of_every_ring() {
        // two estimated fires 20 m inside two true ones far apart: every segment is 20 m off its
        // own fire (the other is 5 km away), whatever the ring it belongs to
        let (a, b) = (pt(0.0, 0.0), pt(5000.0, 0.0));
        let truth = [regular_polygon(a, 100.0, 720), regular_polygon(b, 300.0, 720)];
        let est = [regular_polygon(a, 80.0, 100), regular_polygon(b, 280.0, 300)];
        let idx = SegmentIndex::from_rings(&[&truth[0], &truth[1]]);
        let e = eps_d_of_fires(&est, &idx);
        assert_eq!(e.segments, 400);
        assert!((e.eps_d_m - 20.0).abs() < 0.1 && e.fallbacks == 0, "{e:?}");
        // against the first true fire only, the second estimate is ~5 km off
        let e1 = eps_d_of_fires(&est, &SegmentIndex::from_ring(&truth[0]));
        assert!(e1.eps_d_m > 3000.0);
        // one ring is eps_d_indexed, bit for bit
        let one = eps_d_of_fires(&est[..1], &idx);
        assert_eq!(one, eps_d_indexed(&est[0], &idx));
    }

    #[test]
    fn concentric_circles() {
        for &(r1, n1, r2, n2) in &[(80.0, 360, 100.0, 720), (1000.0, 97, 700.0, 1500), (500.0, 2000, 500.0, 64)] {
            let c = pt(10_000.0, 12_000.0);
            let est = regular_polygon(c, r1, n1);
            let truth = regular_polygon(c, r2, n2);
            let e = eps_d(&est, &truth);
            let m1 = r1 * (std::f64::consts::PI / n1 as f64).cos();
            let (lo2, hi2) = (r2 * (std::f64::consts::PI / n2 as f64).cos(), r2);
            // d = |ρ − m1| for some ρ in [lo2, hi2].
            let (lo, hi) = if m1 <= lo2 {
                (lo2 - m1, hi2 - m1)
            } else if m1 >= hi2 {
                (m1 - hi2, m1 - lo2)
            } else {
                (0.0, (m1 - lo2).max(hi2 - m1))
            };
            assert!(e.eps_d_m >= lo - 1e-9 && e.eps_d_m <= hi + 1e-9, "{r1}/{r2}: {} not in [{lo}, {hi}]", e.eps_d_m);
            assert_eq!(e.fallbacks, 0);
            assert_eq!(e.segments, n1);
            // Equal segments: the length weighting changes nothing.
            assert!((e.length_weighted_m - e.eps_d_m).abs() < 1e-6);
        }
    }

    #[test]
    fn identical_rings_give_zero() {
        let ring = regular_polygon(pt(12_345.6, 9_876.5), 432.1, 257);
        let e = eps_d(&ring, &ring);
        assert!(e.eps_d_m < 1e-9, "{}", e.eps_d_m);
        assert_eq!(e.fallbacks, 0);
        let sq = square(0.0, 0.0, 10.0);
        assert!(eps_d(&sq, &sq).eps_d_m < 1e-12);
    }

    /// Unit square estimate vs the truth square shifted by (0.5, 0) (worked by hand):
    /// bottom midpoint (0.5, 0): normal is vertical, crosses the truth's bottom edge at itself
    /// (the truth spans x ∈ [0.5, 1.5]), d = 0. Right midpoint (1, 0.5): horizontal normal,
    /// crossings at x = 0.5 and x = 1.5, both 0.5 away, d = 0.5. Top: d = 0 as the bottom.
    /// Left midpoint (0, 0.5): crossings at x = 0.5 and 1.5, nearest 0.5. Mean 0.25.
    #[test]
    fn shifted_square_by_hand() {
        let est = square(0.0, 0.0, 1.0);
        let truth = square(0.5, 0.0, 1.0);
        let truth_idx = SegmentIndex::from_ring(&truth);
        let d: Vec<f64> = segment_distances(&est, &truth_idx).iter().map(|s| s.distance_m).collect();
        let want = [0.0, 0.5, 0.0, 0.5];
        for (g, w) in d.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{d:?}");
        }
        let e = eps_d(&est, &truth);
        assert!((e.eps_d_m - 0.25).abs() < 1e-12 && e.fallbacks == 0);
        // Shift by (3, 0): no overlap. Bottom and top normals are vertical lines at x = 0.5,
        // which miss the truth (x ∈ [3, 4]): fallback to the nearest point (the truth's left
        // edge), 2.5 away. Right midpoint: crosses at x = 3, d = 2. Left: d = 3.
        let far = square(3.0, 0.0, 1.0);
        let e = eps_d(&est, &far);
        assert_eq!(e.fallbacks, 2);
        assert!((e.eps_d_m - (2.5 + 2.0 + 2.5 + 3.0) / 4.0).abs() < 1e-12, "{}", e.eps_d_m);
    }

    /// A small circle far from a square truth: its normals are radial lines through the
    /// circle's centre, and only those within the square's angular extent (39.8°–50.2°, seen
    /// from the centre; each line serves two opposite segments) cross it. With 64 segments
    /// (5.625° apart) 2 to 4 segments hit; the rest fall back to the nearest point.
    #[test]
    fn fallback_counts_and_nearest_point() {
        let truth = square(100.0, 100.0, 20.0);
        let est = regular_polygon(pt(0.0, 0.0), 1.0, 64);
        let e = eps_d(&est, &truth);
        assert!((60..=62).contains(&e.fallbacks), "{}", e.fallbacks);
        // Everything is about |(100, 100)| = 141.4 away, give or take the radius and the
        // square's near corner region.
        assert!(e.eps_d_m > 139.0 && e.eps_d_m < 150.0, "{}", e.eps_d_m);
    }

    #[test]
    fn length_weighting_differs_when_vertices_are_uneven() {
        // Truth: square side 10. Estimate: the same square pushed out by 1 on the right side,
        // with that side split into many segments. Plain mean is dominated by the right side.
        let truth = square(0.0, 0.0, 10.0);
        let mut est = vec![pt(0.0, 0.0), pt(11.0, 0.0)];
        for k in 1..20 {
            est.push(pt(11.0, k as f64 * 0.5));
        }
        est.extend([pt(11.0, 10.0), pt(0.0, 10.0)]);
        let e = eps_d(&est, &truth);
        assert!(e.eps_d_m > e.length_weighted_m + 0.3, "{e:?}");
    }

    #[test]
    fn degenerate_inputs_do_not_panic() {
        let sq = square(0.0, 0.0, 1.0);
        assert_eq!(eps_d(&[], &sq), PerimeterError::default());
        let e = eps_d(&sq, &[]);
        assert!(e.eps_d_m.is_nan() && e.fallbacks == 4);
        let e = eps_d(&[pt(0.5, 3.0)], &sq);
        assert!((e.eps_d_m - 2.0).abs() < 1e-12 && e.fallbacks == 1);
        let e = eps_d(&[pt(0.0, 0.0), pt(0.0, 0.0), pt(1.0, 0.0)], &sq);
        assert!(e.eps_d_m.is_finite());
        let e = eps_d(&[pt(f64::NAN, 0.0), pt(1.0, 0.0), pt(1.0, 1.0)], &sq);
        assert_eq!(e.segments, 3);
    }
}
