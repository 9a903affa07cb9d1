//! Loop clipping: the outer boundary of the region a self-intersecting front encloses.
//!
//! After a Huygens step a front may cross itself: small reversed "swallowtail" loops at
//! concave corners, and large overlaps when two arms of the fire meet around a slow patch.
//! With the ring counter-clockwise, burned ground has winding number ≥ 1, swallowtails have
//! winding −1 and unburned islands 0. So the burned region is {winding > 0} (the *positive*
//! fill rule) and the new front is the outer ring of its largest component. Islands (holes)
//! are dropped, as the paper keeps only the outer perimeter.
//!
//! The boolean work is done by `i_overlay` (a sweep-line overlay in integer space, O(N log N)),
//! which is robust on collinear and overlapping segments and on vertices lying exactly on other
//! segments. A ring that is already simple is returned unchanged, which is the common case.

use crate::geometry::boolean::{overlay, positive_region, BoolOp, Fill};
use crate::geometry::crossings::{cut_swallowtails, self_intersections, SelfIntersections};
use crate::geometry::ring::{make_ccw, signed_area};
use crate::math::{pt, Point};

/// The star-shape shortcut of loop clipping: a ring whose every edge turns counter-clockwise
/// around its vertex centroid and winds around it exactly once is star-shaped about that point,
/// hence simple and counter-clockwise, so it has no loop to clip. An O(N) test that spares most
/// steps the sweep-line crossing search.
///
/// True when `ring` is strictly star-shaped about its vertex centroid with winding number 1
/// (so it is simple and counter-clockwise).
pub fn is_star_ccw(ring: &[Point]) -> bool {
    let n = ring.len();
    if n < 3 {
        return false;
    }
    let (mut cx, mut cy) = (0.0, 0.0);
    for p in ring {
        cx += p.x;
        cy += p.y;
    }
    let c = pt(cx / n as f64, cy / n as f64);
    let mut crossings = 0usize;
    for i in 0..n {
        let a = ring[i] - c;
        let b = ring[(i + 1) % n] - c;
        if a.x * b.y - a.y * b.x <= 0.0 {
            return false;
        }
        // Each edge turns CCW by less than π, so the total turn is 2π·(crossings of +x ray).
        if a.y < 0.0 && b.y >= 0.0 {
            crossings += 1;
        }
    }
    crossings == 1
}

/// Remove every self-intersection of `ring`; returns the outer ring of the largest burned
/// component, counter-clockwise, or `None` when nothing with positive area is left.
pub fn clip_loops(ring: &[Point]) -> Option<Vec<Point>> {
    if ring.len() < 3 {
        return None;
    }
    if signed_area(ring) > 0.0 {
        if let SelfIntersections::Proper(c) = self_intersections(ring, false) {
            if c.is_empty() {
                return Some(ring.to_vec());
            }
            if let Some(cut) = cut_swallowtails(ring, &c) {
                return Some(cut);
            }
        }
    }
    largest_outer(positive_region(&[ring]))
}

/// Loop clipping that also keeps burned ground burned: the outer ring of
/// {winding(ring) > 0} ∪ previous, where `previous` is the front before the step.
///
/// When a front pinches (two arms cross through a thin neck) its positive region can split
/// into pieces; keeping only the largest would drop burned area. The union with the previous
/// front reconnects the pieces (each grew out of it), so the burned area never shrinks.
/// The overlay runs only when the moved ring is not simple or lost area; otherwise the ring is
/// returned unchanged.
pub fn clip_loops_grown(ring: &[Point], previous: &[Point]) -> Option<Vec<Point>> {
    if ring.len() < 3 {
        return None;
    }
    if previous.len() < 3 {
        return clip_loops(ring);
    }
    let a_prev = signed_area(previous);
    // Fast paths: no crossing at all, or only swallowtails, which are cut at their crossing.
    if let SelfIntersections::Proper(c) = self_intersections(ring, false) {
        let candidate = if c.is_empty() { Some(ring.to_vec()) } else { cut_swallowtails(ring, &c) };
        if let Some(r) = candidate {
            if signed_area(&r) >= a_prev {
                return Some(r);
            }
        }
    }
    // General case: the positive region; one piece that did not lose area is the answer.
    let pieces = positive_region(&[ring]);
    if pieces.len() == 1 {
        if let Some(r) = largest_outer(pieces) {
            if signed_area(&r) >= a_prev {
                return Some(r);
            }
        }
    }
    largest_outer(overlay(&[ring], &[previous], BoolOp::Union, Fill::Positive))
}

/// The largest outer ring of a region's shapes (by area), counter-clockwise; `None` when there is
/// none with 3 vertices.
pub fn largest_outer(shapes: Vec<Vec<Vec<Point>>>) -> Option<Vec<Point>> {
    let mut outer = shapes
        .into_iter()
        .filter_map(|mut contours| {
            if contours.is_empty() {
                return None;
            }
            let outer = contours.swap_remove(0);
            Some((signed_area(&outer).abs(), outer))
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))?
        .1;
    if outer.len() < 3 {
        return None;
    }
    make_ccw(&mut outer);
    Some(outer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::crossings::is_simple;
    use crate::geometry::ring::{area, is_ccw, regular_polygon};

    #[test]
    fn star_test_accepts_convex_and_rejects_loops() {
        assert!(is_star_ccw(&regular_polygon(pt(5.0, 5.0), 10.0, 30)));
        let mut cw = regular_polygon(pt(5.0, 5.0), 10.0, 30);
        cw.reverse();
        assert!(!is_star_ccw(&cw));
        // winding twice around the centre
        let twice: Vec<Point> = (0..40)
            .map(|i| {
                let a = std::f64::consts::TAU * 2.0 * i as f64 / 40.0;
                pt(a.cos(), a.sin())
            })
            .collect();
        assert!(!is_star_ccw(&twice));
        let bow = vec![pt(0.0, 0.0), pt(2.0, 2.0), pt(2.0, 0.0), pt(0.0, 2.0)];
        assert!(!is_star_ccw(&bow));
    }

    #[test]
    fn simple_ring_is_kept_as_is() {
        let r = regular_polygon(pt(0.0, 0.0), 10.0, 12);
        assert_eq!(clip_loops(&r).unwrap(), r);
    }

    #[test]
    fn swallowtail_is_removed() {
        // A square whose top edge carries a reversed (clockwise) little loop.
        let r = vec![
            pt(0.0, 0.0),
            pt(10.0, 0.0),
            pt(10.0, 10.0),
            pt(4.0, 10.0),
            pt(6.0, 12.0),
            pt(6.0, 10.5),
            pt(4.0, 12.0),
            pt(0.0, 10.0),
        ];
        assert!(!is_simple(&r));
        let c = clip_loops(&r).unwrap();
        assert!(is_simple(&c));
        assert!(is_ccw(&c));
        assert!(c.iter().all(|p| p.y <= 12.0));
    }

    #[test]
    fn arms_meeting_leave_one_outer_ring() {
        // A C shape whose two arms overlap: the overlap has winding 2, the enclosed patch 0.
        let r = vec![
            pt(0.0, 0.0),
            pt(10.0, 0.0),
            pt(10.0, 4.0),
            pt(3.0, 4.0),
            pt(3.0, 6.0),
            pt(12.0, 6.0),
            pt(12.0, 10.0),
            pt(0.0, 10.0),
        ];
        // make arms overlap by extending the lower arm past the upper one's start
        let mut r2 = r.clone();
        r2[2] = pt(10.0, 7.0);
        r2[3] = pt(3.0, 7.0);
        let c = clip_loops(&r2).unwrap();
        assert!(is_simple(&c));
        assert!(area(&c) >= area(&r) - 1e-6);
    }
}
