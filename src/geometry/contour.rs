//! Contours of a gridded field (marching squares): the P10/P50/P90 perimeters of a forecast are
//! the contours of burn probability at 0.1, 0.5 and 0.9.
//!
//! The region {value ≥ level} is bounded by closed rings: the grid is padded with a border
//! below every level so every contour closes. Segments are oriented with the region on their
//! left, so outer boundaries come out counter-clockwise and holes clockwise. Saddle cells are
//! resolved by the mean of their four corners. Crossing points are placed by linear
//! interpolation along cell edges; node values are at cell centres.

use crate::geometry::grid::GridSpec;
use crate::geometry::polygon::Polygon;
use crate::geometry::{contains_point, signed_area};
use crate::math::{pt, Point};
use std::collections::HashMap;

/// Contours of `values` (row-major on `g`, row 0 south) at `level`: the polygons of
/// {value ≥ level}, largest first. NaN reads as below every level.
pub fn contour_polygons(g: &GridSpec, values: &[f32], level: f64) -> Vec<Polygon> {
    let rings = contour_rings(g, values, level);
    let (mut outers, holes): (Vec<Vec<Point>>, Vec<Vec<Point>>) = rings.into_iter().partition(|r| signed_area(r) > 0.0);
    outers.sort_by(|a, b| signed_area(b).total_cmp(&signed_area(a)));
    let mut polys: Vec<Polygon> = outers.into_iter().map(|outer| Polygon { outer, holes: Vec::new() }).collect();
    for h in holes {
        // the smallest outer ring containing the hole
        let probe = h[0];
        if let Some(k) = (0..polys.len()).rev().find(|&k| contains_point(&polys[k].outer, probe)) {
            polys[k].holes.push(h);
        }
    }
    polys
}

/// The oriented closed rings of the contour at `level`.
// Long by design: marching squares' case table and the linking of segments into rings belong together.
pub fn contour_rings(g: &GridSpec, values: &[f32], level: f64) -> Vec<Vec<Point>> {
    let (nx, ny) = (g.nx + 2, g.ny + 2); // padded
    let val = |i: usize, j: usize| -> f64 {
        if i == 0 || j == 0 || i > g.nx || j > g.ny {
            return f64::NEG_INFINITY;
        }
        let v = values[(j - 1) * g.nx + (i - 1)] as f64;
        if v.is_nan() {
            f64::NEG_INFINITY
        } else {
            v
        }
    };
    let node = |i: usize, j: usize| pt(g.x0_m + (i as f64 - 0.5) * g.cell_m, g.y0_m + (j as f64 - 0.5) * g.cell_m);
    // Edge keys: horizontal edge (i,j)-(i+1,j) → 2·(j·nx + i); vertical (i,j)-(i,j+1) → that + 1.
    let hkey = |i: usize, j: usize| 2 * (j * nx + i) as u64;
    let vkey = |i: usize, j: usize| 2 * (j * nx + i) as u64 + 1;
    let crossing = |(i0, j0): (usize, usize), (i1, j1): (usize, usize)| -> Point {
        let (a, b) = (val(i0, j0), val(i1, j1));
        let (pa, pb) = (node(i0, j0), node(i1, j1));
        let t = if a.is_infinite() {
            if b >= level {
                1.0
            } else {
                0.0
            }
        } else if b.is_infinite() {
            if a >= level {
                0.0
            } else {
                1.0
            }
        } else {
            ((level - a) / (b - a)).clamp(0.0, 1.0)
        };
        // a padded node is "far below": put the crossing half-way toward it, at the grid edge
        let t = if a.is_infinite() || b.is_infinite() { 0.5 } else { t };
        pt(pa.x + t * (pb.x - pa.x), pa.y + t * (pb.y - pa.y))
    };
    let mut next: HashMap<u64, (u64, Point)> = HashMap::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            // corners CCW: BL, BR, TR, TL
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let inside: [bool; 4] = std::array::from_fn(|k| val(corners[k].0, corners[k].1) >= level);
            if inside.iter().all(|&b| b) || inside.iter().all(|&b| !b) {
                continue;
            }
            // edges CCW: bottom, right, top, left (edge k joins corner k and k+1)
            let keys = [hkey(i, j), vkey(i + 1, j), hkey(i, j + 1), vkey(i, j)];
            // (edge, in→out?) for each crossing in CCW order
            let cross: Vec<(usize, bool)> =
                (0..4).filter(|&k| inside[k] != inside[(k + 1) % 4]).map(|k| (k, inside[k])).collect();
            let centre_inside = {
                let s: f64 = corners.iter().map(|&(a, b)| val(a, b).max(-1e30)).sum();
                s / 4.0 >= level
            };
            let m = cross.len();
            for (idx, &(k, out)) in cross.iter().enumerate() {
                if !out {
                    continue;
                }
                // pair this in→out crossing with the following (or preceding) out→in one
                let partner = if m == 2 || centre_inside { cross[(idx + 1) % m] } else { cross[(idx + m - 1) % m] };
                let p = crossing(corners[k], corners[(k + 1) % 4]);
                next.insert(keys[k], (keys[partner.0], p));
            }
        }
    }
    // follow the chains
    let mut rings = Vec::new();
    let mut keys: Vec<u64> = next.keys().copied().collect();
    keys.sort_unstable(); // deterministic output order
    for start in keys {
        let Some(&(mut to, p0)) = next.get(&start) else { continue };
        next.remove(&start);
        let mut ring = vec![p0];
        while to != start {
            match next.remove(&to) {
                Some((t, p)) => {
                    ring.push(p);
                    to = t;
                }
                None => break, // cannot happen on a padded grid
            }
        }
        if ring.len() >= 3 {
            rings.push(ring);
        }
    }
    rings
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::is_simple;

    fn cone(g: &GridSpec, c: Point, r: f64) -> Vec<f32> {
        let mut v = vec![0.0f32; g.len()];
        for j in 0..g.ny {
            for i in 0..g.nx {
                let p = g.centre(i, j);
                v[j * g.nx + i] = (1.0 - (p - c).norm() / r).max(0.0) as f32;
            }
        }
        v
    }

    #[test]
    fn cone_contour_is_a_circle() {
        let g = GridSpec { nx: 80, ny: 80, x0_m: 0.0, y0_m: 0.0, cell_m: 10.0 };
        let v = cone(&g, pt(400.0, 400.0), 300.0);
        let polys = contour_polygons(&g, &v, 0.5);
        assert_eq!(polys.len(), 1);
        let p = &polys[0];
        assert!(p.holes.is_empty() && is_simple(&p.outer));
        // radius 150 m: area π·150²
        let want = std::f64::consts::PI * 150.0 * 150.0;
        assert!((p.area_m2() - want).abs() / want < 0.01, "{} vs {want}", p.area_m2());
        for q in &p.outer {
            assert!(((q - pt(400.0, 400.0)).norm() - 150.0).abs() < 1.0);
        }
    }

    #[test]
    fn ring_with_a_hole_and_two_components() {
        let g = GridSpec { nx: 10, ny: 10, x0_m: 0.0, y0_m: 0.0, cell_m: 1.0 };
        let mut v = vec![0.0f32; 100];
        // a 5×5 block of ones with a zero in its middle, and a lone one elsewhere
        for j in 1..6 {
            for i in 1..6 {
                v[j * 10 + i] = 1.0;
            }
        }
        v[3 * 10 + 3] = 0.0;
        v[8 * 10 + 8] = 1.0;
        let polys = contour_polygons(&g, &v, 0.5);
        assert_eq!(polys.len(), 2);
        assert_eq!(polys[0].holes.len(), 1);
        assert!(polys[0].area_m2() > polys[1].area_m2());
        assert!(signed_area(&polys[0].holes[0]) < 0.0);
    }

    #[test]
    fn touching_the_grid_edge_still_closes() {
        let g = GridSpec { nx: 5, ny: 5, x0_m: 0.0, y0_m: 0.0, cell_m: 2.0 };
        let v = vec![1.0f32; 25];
        let polys = contour_polygons(&g, &v, 0.5);
        assert_eq!(polys.len(), 1);
        // the whole grid: nodes span 1..9, crossings half-way to the padding → [0, 10]², less the
        // four corner triangles marching squares cuts (legs 1 m: 0.5 m² each)
        assert!((polys[0].area_m2() - 98.0).abs() < 1e-9, "{}", polys[0].area_m2());
    }
}
