//! `perimeters.csv`: `t_min,role,vertex,x_m,y_m`, one row per vertex, counter-clockwise, ring
//! not closed, one ring per snapshot and role; a loop of several fires adds `fire` (which of
//! the role's fires the ring is, from 0), one ring per snapshot, role and fire.

use crate::fire::fronts::Fronts;
use crate::fire::Snapshot;

/// The CSV text of a list of snapshots.
pub fn perimeters_csv(snapshots: &[Snapshot]) -> String {
    let several = snapshots.iter().any(|s| s.fire > 0);
    let mut s = String::from(if several { "t_min,role,vertex,x_m,y_m,fire\n" } else { "t_min,role,vertex,x_m,y_m\n" });
    for snap in snapshots {
        for (i, p) in snap.ring.iter().enumerate() {
            s.push_str(&format!("{},{},{},{:.3},{:.3}", super::fmt_f64(snap.t_min), snap.role, i, p.x, p.y));
            if several {
                s.push_str(&format!(",{}", snap.fire));
            }
            s.push('\n');
        }
    }
    s
}

/// The CSV of fronts with holes (landscape runs): `t_min,clock,role,polygon,ring,vertex,x_m,y_m`,
/// ring 0 a polygon's outer ring (CCW), rings 1… its holes (CW), not closed; `clock` the clock
/// time of `t_min`, empty without one.
pub fn fronts_csv(snapshots: &[Fronts], clock: impl Fn(f64) -> Option<String>, role: &str) -> String {
    let mut s = String::from("t_min,clock,role,polygon,ring,vertex,x_m,y_m\n");
    for f in snapshots {
        let t = super::fmt_f64(f.t_min);
        let c = clock(f.t_min).unwrap_or_default();
        for (k, poly) in f.polygons.iter().enumerate() {
            for (r, ring) in std::iter::once(&poly.outer).chain(&poly.holes).enumerate() {
                for (i, p) in ring.iter().enumerate() {
                    s.push_str(&format!("{t},{c},{role},{k},{r},{i},{:.3},{:.3}\n", p.x, p.y));
                }
            }
        }
    }
    s
}
