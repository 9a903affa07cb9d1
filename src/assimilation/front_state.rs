//! The members' fronts as part of the ensemble's state: what a FOV shows of the true front
//! corrects each member's front beyond the FOV too, through the members' own covariance between
//! where their fronts lie there and where they lie at the seen point — the localised ensemble
//! update of front markers along the normals of a reference ring (in the spirit of the
//! front-marker ensemble Kalman filters of Rochoux et al. 2014–15, here with the normals of one
//! common ring as the markers).
//!
//! Why: a member's front is the record of its whole history. A member that spread 20 % too fast
//! in the first minutes, before any UAV looked, lies too far out all round the fire; the
//! parameter filter corrects its R at the first look, and the camera fusion corrects its front
//! inside the FOV, but without this update its front everywhere else keeps the lead for the rest
//! of the run (fronts only grow). The ensemble knows better: its members' offsets at the seen
//! point and 1 km away are correlated (the same R, the same wind), and the update uses that.
//! Where the ensemble's error varies in space (its local lattice fields), that correlation is
//! weaker and so is the correction: the update is as strong as the ensemble's own covariance
//! says, no stronger, and tapered with distance (Gaspari–Cohn) against sampling noise.
//!
//! How: at every vertex j of the reference ring (CCW, absolute m), d_{j,m} is member m's signed
//! offset along the normal ([`crate::assimilation::front_offsets`]); each seen front is one
//! observation (value 0: the true front is there) of the members' mean offset over its probes.
//! The vectors [d_{·,m}, seen offsets] go through the serial EnSRF together
//! ([`crate::assimilation::ensrf::assimilate`]). Each vertex of member m then moves along the
//! reference's normal at its nearest point on the reference by the change of d there
//! (interpolated along the reference's segment), and the ring's loops are clipped.

use crate::assimilation::ensrf::{assimilate, gaspari_cohn, Observation};
use crate::assimilation::front_offsets::{normal_offsets, vertex_normal, IndexedFronts};
use crate::assimilation::front_update::FrontObservation;
use crate::geometry::clip::clip_loops;
use crate::geometry::SegmentIndex;
use crate::math::{Point, Vector};
use rayon::prelude::*;

/// Update every member's front (`rings`, absolute m, CCW) from the seen fronts `seen` (one
/// observation each: the members' offsets there, value 0, error σ), localised by Gaspari–Cohn
/// of half-width `localisation_m` around each observation; no vertex moves more than
/// `max_move_m`. Rings left degenerate by the move (fewer than 3 vertices after clipping) keep
/// their old shape. Returns how many observations were assimilated.
pub fn update_fronts_along_normals(
    reference: &[Point],
    rings: &mut [Vec<Point>],
    seen: &[FrontObservation],
    localisation_m: f64,
    max_move_m: f64,
) -> usize {
    let n = rings.len();
    let j_count = reference.len();
    let used: Vec<&FrontObservation> = seen
        .iter()
        .filter(|o| o.offsets_m.len() == n && o.offsets_m.iter().all(|v| v.is_finite()) && o.error_m > 0.0)
        .collect();
    if n < 2 || j_count < 3 || used.is_empty() || !(max_move_m > 0.0) {
        return 0;
    }
    let offsets = {
        let fronts = IndexedFronts::new(rings.iter().map(Vec::as_slice).collect());
        normal_offsets(reference, &fronts)
    };
    // a reference vertex whose normal misses some member is not updated (its d is unknown)
    let valid: Vec<bool> = offsets.iter().map(|row| row.iter().all(|v| v.is_finite())).collect();
    let k_count = used.len();
    let mut states: Vec<Vec<f64>> = (0..n)
        .map(|m| {
            let mut v: Vec<f64> = (0..j_count).map(|j| if valid[j] { offsets[j][m] } else { 0.0 }).collect();
            v.extend(used.iter().map(|o| o.offsets_m[m]));
            v
        })
        .collect();
    let mut observations = 0;
    for (k, o) in used.iter().enumerate() {
        let mut loc = vec![0.0; j_count + k_count];
        for j in (0..j_count).filter(|&j| valid[j]) {
            loc[j] = gaspari_cohn((reference[j] - o.at).norm(), localisation_m);
        }
        for (kk, other) in used.iter().enumerate() {
            loc[j_count + kk] = gaspari_cohn((other.at - o.at).norm(), localisation_m);
        }
        let predicted: Vec<f64> = states.iter().map(|s| s[j_count + k]).collect();
        let obs = Observation { value: 0.0, error_var: o.error_m * o.error_m, angular: false };
        if assimilate(&mut states, &predicted, &obs, &loc).is_some() {
            observations += 1;
        }
    }
    // the change of d at each reference vertex, per member
    let delta: Vec<Vec<f64>> = (0..n)
        .map(|m| {
            (0..j_count)
                .map(|j| if valid[j] { (states[m][j] - offsets[j][m]).clamp(-max_move_m, max_move_m) } else { 0.0 })
                .collect()
        })
        .collect();
    let normals: Vec<Vector> = (0..j_count).map(|j| vertex_normal(reference, j)).collect();
    let index = SegmentIndex::from_ring(reference);
    rings.par_iter_mut().zip(&delta).for_each(|(ring, dm)| {
        if dm.iter().all(|d| *d == 0.0) {
            return;
        }
        let moved: Vec<Point> = ring
            .iter()
            .map(|&v| {
                let Some(near) = index.nearest(v) else {
                    return v;
                };
                let i = near.segment.min(j_count - 1);
                let i1 = (i + 1) % j_count;
                let len = (reference[i1] - reference[i]).norm();
                let t = if len > 0.0 { ((near.point - reference[i]).norm() / len).clamp(0.0, 1.0) } else { 0.0 };
                let d = (1.0 - t) * dm[i] + t * dm[i1];
                let nrm = normals[i] * (1.0 - t) + normals[i1] * t;
                let l = nrm.norm();
                if l > 0.0 && d.is_finite() {
                    v + nrm * (d / l)
                } else {
                    v
                }
            })
            .collect();
        if let Some(r) = clip_loops(&moved).filter(|r| r.len() >= 3) {
            *ring = r;
        }
    });
    observations
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::ring::{area, regular_polygon};
    use crate::math::pt;

    /// Circles about one centre, radius 1000 + e_m: a member's error is the same all round (as
    /// a global R error makes it). One look at the east side, where the truth is at 1000 m,
    /// moves every member's west side nearly as much as its east side (full correlation, a wide
    /// taper), and the ensemble's spread there nearly vanishes.
    #[test]
    fn a_look_on_one_side_corrects_a_shared_error_on_the_other() {
        let c = pt(0.0, 0.0);
        let errors: Vec<f64> = (0..40).map(|m| ((m * 37) % 40) as f64 * 5.0 - 100.0).collect();
        let mut rings: Vec<Vec<Point>> = errors.iter().map(|e| regular_polygon(c, 1000.0 + e, 180)).collect();
        let reference = regular_polygon(c, 1000.0, 120);
        let seen = FrontObservation {
            at: pt(1000.0, 0.0),
            offsets_m: errors.clone(),
            error_m: 2.0,
            extra_weights: Vec::new(),
        };
        let before_west: Vec<f64> =
            rings.iter().map(|r| -r.iter().map(|p| p.x).fold(f64::INFINITY, f64::min)).collect();
        let u = update_fronts_along_normals(&reference, &mut rings, std::slice::from_ref(&seen), 10_000.0, 500.0);
        assert_eq!(u, 1);
        let west: Vec<f64> = rings.iter().map(|r| -r.iter().map(|p| p.x).fold(f64::INFINITY, f64::min)).collect();
        let sd = |v: &[f64]| {
            let mu = v.iter().sum::<f64>() / v.len() as f64;
            (v.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
        };
        assert!(sd(&before_west) > 50.0, "{}", sd(&before_west));
        // the west side, 2 km from the look, is well within the taper (half-width 10 km, a weight
        // of 0.94 there): corrected but for that taper
        assert!(sd(&west) < 0.12 * sd(&before_west), "west spread {} from {}", sd(&west), sd(&before_west));
        let mean_west = west.iter().sum::<f64>() / west.len() as f64;
        assert!((mean_west - 1000.0).abs() < 15.0, "mean west radius {mean_west}");
        // rings stay simple and closed around the centre
        for r in &rings {
            assert!(r.len() >= 3 && area(r) > 0.0);
            assert!(crate::geometry::contains_point(r, c));
        }
    }

    /// Members whose errors on the two sides are unrelated: a look at the east side leaves the
    /// west side's spread as it was (no covariance, no correction), and beyond the taper nothing
    /// moves at all.
    #[test]
    fn no_covariance_or_no_reach_moves_nothing_far_away() {
        let c = pt(0.0, 0.0);
        let n = 40;
        // east radius error e_m, west error w_m, drawn independently (a fixed shuffle)
        let e: Vec<f64> = (0..n).map(|m| ((m * 37) % n) as f64 * 5.0 - 100.0).collect();
        let w: Vec<f64> = (0..n).map(|m| ((m * 13 + 7) % n) as f64 * 5.0 - 100.0).collect();
        let member = |m: usize| -> Vec<Point> {
            (0..180)
                .map(|k| {
                    let a = k as f64 / 180.0 * std::f64::consts::TAU;
                    // cos² blend: e at east (a = 0), w at west (a = π)
                    let s = (0.5 * (1.0 + a.cos())).clamp(0.0, 1.0);
                    let r = 1000.0 + s * e[m] + (1.0 - s) * w[m];
                    pt(r * a.cos(), r * a.sin())
                })
                .collect()
        };
        let reference = regular_polygon(c, 1000.0, 120);
        let seen =
            FrontObservation { at: pt(1000.0, 0.0), offsets_m: e.clone(), error_m: 2.0, extra_weights: Vec::new() };
        let mut rings: Vec<Vec<Point>> = (0..n).map(member).collect();
        update_fronts_along_normals(&reference, &mut rings, std::slice::from_ref(&seen), 3000.0, 500.0);
        let west = |rs: &[Vec<Point>]| -> Vec<f64> {
            rs.iter().map(|r| -r.iter().map(|p| p.x).fold(f64::INFINITY, f64::min)).collect()
        };
        let before = west(&(0..n).map(member).collect::<Vec<_>>());
        let after = west(&rings);
        let diff = before.iter().zip(&after).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        // sampling correlation of 40 members moves the west side a little, far less than the spread
        assert!(diff < 40.0, "west moved up to {diff} m");
        // a taper that does not reach the west side (half-width 500 m: zero beyond 1 km)
        let mut rings: Vec<Vec<Point>> = (0..n).map(member).collect();
        update_fronts_along_normals(&reference, &mut rings, &[seen], 500.0, 500.0);
        let after = west(&rings);
        for (a, b) in before.iter().zip(&after) {
            assert!((a - b).abs() < 1e-6, "{a} → {b}");
        }
    }
}
