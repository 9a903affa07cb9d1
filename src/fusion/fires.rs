//! Perimeter fusion of several separate fires: each estimated fire takes what the FOVs show of
//! the ground near it ([`fuse_perimeter`]), and fires whose fused perimeters now share ground are
//! one fire.
//!
//! A UAV sees burned ground, not which fire it belongs to: each piece of burned ground in a FOV
//! (one per true fire in view) goes to every estimated fire it shares ground with (so ground
//! that joins two of them makes them one), else to the one nearest to it, to which it is
//! bridged as a lone piece is to a single estimate. One estimated fire is the paper's fusion
//! unchanged (every piece is its own).

use super::perimeter::{fuse_perimeter, outer_rings, Sighting};
use crate::geometry::boolean::positive_region;
use crate::geometry::{contains_point, nearest_point_on_ring, rings_touch, signed_area, Aabb};
use crate::math::Point;

/// Fuse the estimated fires `estimates` (simple CCW rings, apart from one another) with what the
/// UAVs saw. `None` when no sighting changes any of them, else the fused fires (fewer where
/// fires merged), in the order of the first estimate each holds.
pub fn fuse_fires(estimates: &[Vec<Point>], sightings: &[Sighting]) -> Option<Vec<Vec<Point>>> {
    if estimates.len() <= 1 {
        let one: &[Point] = estimates.first().map_or(&[], |r| r.as_slice());
        return fuse_perimeter(one, sightings).map(|r| vec![r]);
    }
    // which fires each seen piece goes to, found once
    let boxes: Vec<Aabb> = estimates.iter().map(|e| Aabb::around(e)).collect();
    let targets: Vec<Vec<Vec<usize>>> =
        sightings.iter().map(|s| s.burned.iter().map(|p| fires_of_piece(p, estimates, &boxes)).collect()).collect();
    let mut changed = false;
    let mut fused: Vec<Vec<Point>> = Vec::with_capacity(estimates.len());
    for (i, est) in estimates.iter().enumerate() {
        let own: Vec<Sighting> = sightings.iter().zip(&targets).map(|(s, t)| for_fire(s, t, i)).collect();
        match fuse_perimeter(est, &own) {
            Some(r) => {
                changed = true;
                fused.push(r);
            }
            None => fused.push(est.clone()),
        }
    }
    if !changed {
        return None;
    }
    Some(merge_touching(fused))
}

/// What sighting `s` shows of fire `i`: the burned pieces that go to it (`targets`, piece by
/// piece; see the module docs), with the perimeter seen and the centre burned only by those.
fn for_fire(s: &Sighting, targets: &[Vec<usize>], i: usize) -> Sighting {
    let burned: Vec<Vec<Point>> =
        s.burned.iter().zip(targets).filter(|(_, t)| t.contains(&i)).map(|(p, _)| p.clone()).collect();
    Sighting {
        fov: s.fov,
        boundary_seen: s.boundary_seen && !burned.is_empty(),
        centre_burned: s.centre_burned && burned.iter().any(|p| contains_point(p, s.fov.center)),
        burned,
    }
}

/// The estimated fires a piece of seen burned ground goes to: every fire it shares ground with
/// (burned ground that joins two estimated fires makes them one), else the first of those
/// nearest the mean of its vertices. `boxes`: the fires' bounding boxes.
fn fires_of_piece(piece: &[Point], estimates: &[Vec<Point>], boxes: &[Aabb]) -> Vec<usize> {
    if piece.is_empty() {
        return Vec::new();
    }
    let pbox = Aabb::around(piece);
    let touching: Vec<usize> =
        (0..estimates.len()).filter(|&i| boxes[i].overlaps(&pbox) && rings_touch(piece, &estimates[i])).collect();
    if !touching.is_empty() {
        return touching;
    }
    let n = piece.len() as f64;
    let c = Point::new(piece.iter().map(|p| p.x).sum::<f64>() / n, piece.iter().map(|p| p.y).sum::<f64>() / n);
    let d = |e: &Vec<Point>| nearest_point_on_ring(e, c).map_or(f64::INFINITY, |q| (q - c).norm());
    (0..estimates.len())
        .min_by(|&a, &b| d(&estimates[a]).total_cmp(&d(&estimates[b])).then(a.cmp(&b)))
        .into_iter()
        .collect()
}

/// Fires that share ground are one: each group of touching rings becomes the largest outer
/// ring of its union (pockets burn, as everywhere in the loop), in the order of the group's
/// first ring.
pub fn merge_touching(rings: Vec<Vec<Point>>) -> Vec<Vec<Point>> {
    let n = rings.len();
    let mut group: Vec<usize> = (0..n).collect();
    fn root(g: &mut [usize], mut i: usize) -> usize {
        while g[i] != i {
            g[i] = g[g[i]];
            i = g[i];
        }
        i
    }
    let boxes: Vec<Aabb> = rings.iter().map(|r| Aabb::around(r)).collect();
    let mut any = false;
    for i in 0..n {
        for j in i + 1..n {
            if boxes[i].overlaps(&boxes[j]) && rings_touch(&rings[i], &rings[j]) {
                let (a, b) = (root(&mut group, i), root(&mut group, j));
                if a != b {
                    group[a.max(b)] = a.min(b);
                    any = true;
                }
            }
        }
    }
    if !any {
        return rings;
    }
    let mut out = Vec::new();
    for first in 0..n {
        if root(&mut group, first) != first {
            continue;
        }
        let members: Vec<usize> = (first..n).filter(|&k| root(&mut group, k) == first).collect();
        if members.len() == 1 {
            out.push(rings[first].clone());
            continue;
        }
        let refs: Vec<&[Point]> = members.iter().map(|&k| rings[k].as_slice()).collect();
        let union = outer_rings(positive_region(&refs));
        match union.into_iter().max_by(|a, b| signed_area(a).total_cmp(&signed_area(b))) {
            Some(r) => out.push(r),
            // (an empty union keeps the rings as they were)
            None => out.extend(members.iter().map(|&k| rings[k].clone())),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{area, regular_polygon};
    use crate::math::pt;
    use crate::uav::Fov;

    #[test]
    fn one_fire_is_the_papers_fusion() {
        let est = regular_polygon(pt(0.0, 0.0), 100.0, 360);
        let truth = regular_polygon(pt(0.0, 0.0), 150.0, 360);
        let s = [Sighting::new(&truth, Fov::new(pt(125.0, 0.0), 200.0))];
        assert_eq!(fuse_fires(std::slice::from_ref(&est), &s), fuse_perimeter(&est, &s).map(|r| vec![r]));
        let far = [Sighting::new(&truth, Fov::new(pt(1000.0, 0.0), 100.0))];
        assert_eq!(fuse_fires(std::slice::from_ref(&est), &far), None);
    }

    #[test]
    fn each_fire_takes_the_ground_seen_near_it() {
        // two estimated fires 1 km apart, two true fires each larger than its estimate; one FOV on
        // each fire's east edge
        let (a, b) = (pt(0.0, 0.0), pt(1000.0, 0.0));
        let est = vec![regular_polygon(a, 100.0, 180), regular_polygon(b, 100.0, 180)];
        let truth = vec![regular_polygon(a, 150.0, 180), regular_polygon(b, 140.0, 180)];
        let s: Vec<Sighting> =
            [125.0, 1125.0].iter().map(|&x| Sighting::of_fires(&truth, Fov::new(pt(x, 0.0), 200.0))).collect();
        assert_eq!(s[0].burned.len(), 1, "one fire in view");
        let fused = fuse_fires(&est, &s).expect("changed");
        assert_eq!(fused.len(), 2, "still two fires");
        assert!(contains_point(&fused[0], pt(145.0, 0.0)) && !contains_point(&fused[0], pt(900.0, 0.0)));
        assert!(contains_point(&fused[1], pt(1135.0, 0.0)) && !contains_point(&fused[1], pt(1145.0, 0.0)));
        // each equals the one-fire fusion of that fire with its own truth
        for k in 0..2 {
            let own: Vec<Sighting> = s.iter().map(|x| Sighting::new(&truth[k], x.fov)).collect();
            let alone = fuse_perimeter(&est[k], &own).expect("changed");
            assert!((area(&fused[k]) - area(&alone)).abs() < 1e-6, "fire {k}");
        }
    }

    #[test]
    fn a_piece_between_fires_goes_to_the_nearer_and_fires_that_meet_merge() {
        let (a, b) = (pt(0.0, 0.0), pt(600.0, 0.0));
        let est = vec![regular_polygon(a, 100.0, 180), regular_polygon(b, 100.0, 180)];
        // a true spot fire at x = 180, nearer the first fire: bridged to it, not to the second
        let spot = vec![regular_polygon(pt(180.0, 0.0), 20.0, 64)];
        let s = [Sighting::of_fires(&spot, Fov::new(pt(180.0, 0.0), 100.0))];
        let fused = fuse_fires(&est, &s).expect("changed");
        assert_eq!(fused.len(), 2);
        assert!(contains_point(&fused[0], pt(185.0, 0.0)) && contains_point(&fused[0], pt(120.0, 0.0)));
        assert!((area(&fused[1]) - area(&est[1])).abs() < 1e-9, "the second fire is untouched");
        // the truth one fire spanning both: seen between them, the estimates join
        let long = vec![vec![pt(-150.0, -120.0), pt(750.0, -120.0), pt(750.0, 120.0), pt(-150.0, 120.0)]];
        let s = [Sighting::of_fires(&long, Fov::new(pt(300.0, 0.0), 500.0))];
        let fused = fuse_fires(&est, &s).expect("changed");
        assert_eq!(fused.len(), 1, "merged");
        assert!(contains_point(&fused[0], pt(300.0, 0.0)) && contains_point(&fused[0], pt(0.0, 0.0)));
        assert!(contains_point(&fused[0], pt(600.0, 0.0)));
    }

    #[test]
    fn rings_that_do_not_touch_are_kept_as_they_are() {
        let rings = vec![regular_polygon(pt(0.0, 0.0), 10.0, 16), regular_polygon(pt(100.0, 0.0), 10.0, 16)];
        assert_eq!(merge_touching(rings.clone()), rings);
        let three =
            vec![rings[0].clone(), regular_polygon(pt(200.0, 0.0), 10.0, 16), regular_polygon(pt(15.0, 0.0), 10.0, 16)];
        let m = merge_touching(three);
        assert_eq!(m.len(), 2);
        assert!(contains_point(&m[0], pt(-5.0, 0.0)) && contains_point(&m[0], pt(20.0, 0.0)));
        assert!(contains_point(&m[1], pt(200.0, 0.0)));
    }
}
