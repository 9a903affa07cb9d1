//! `perimeters.csv`: `t_min,role,vertex,x_m,y_m`, one row per vertex, counter-clockwise, ring
//! not closed, one ring per snapshot and role.

use crate::fire::Snapshot;

/// The CSV text of a list of snapshots.
pub fn perimeters_csv(snapshots: &[Snapshot]) -> String {
    let mut s = String::from("t_min,role,vertex,x_m,y_m\n");
    for snap in snapshots {
        for (i, p) in snap.ring.iter().enumerate() {
            s.push_str(&format!("{},{},{},{:.3},{:.3}\n", super::fmt_f64(snap.t_min), snap.role, i, p.x, p.y));
        }
    }
    s
}
