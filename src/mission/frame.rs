//! What a monitoring run shows at one time (Fig. 8 panels, replay frames).

use crate::math::Point;

/// One UAV in a snapshot.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct UavView {
    /// Position, m.
    pub x_m: f64,
    /// Position, m.
    pub y_m: f64,
    /// Altitude above ground, m.
    pub z_m: f64,
    /// Side of its square field of view (eq. 6), m.
    pub fov_side_m: f64,
    /// The path flown so far (up to this snapshot), m.
    pub track: Vec<Point>,
}

/// The state of a monitoring run at one time, for figures and the replay: the true perimeter,
/// the three estimates and the UAVs. A UAV's `track` is its ground track over the last
/// `track_tail_min`, oldest first, ending at the UAV.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Frame {
    /// Simulated time, min.
    pub t_min: f64,
    /// True perimeter.
    pub truth: Vec<Point>,
    /// The system's estimate (model on fused perimeter and fields).
    pub sws: Vec<Point>,
    /// The model on historical fields only.
    pub swh: Vec<Point>,
    /// What the UAVs alone have seen.
    pub mwu: Vec<Point>,
    /// The assimilating ensemble's P50 (empty when the run has none).
    pub swe: Vec<Point>,
    /// Its members' P10 and P90 fronts at this time (empty when the run has no ensemble, or no
    /// estimate was made at this time).
    pub swe_p10: Vec<Point>,
    pub swe_p90: Vec<Point>,
    /// SWE's calibration against the truth at this time (with the band).
    pub swe_score: Option<crate::mission::swe::SweMinute>,
    /// The UAVs at this time.
    pub uavs: Vec<UavView>,
    /// In a loop of several fires, the fires beyond the first of the truth, SWS, SWH and MWU
    /// (whose first fire is `truth`, `sws`, `swh`, `mwu`); empty for one fire.
    pub more_fires: MoreFires,
}

/// The fires beyond the first of each role in a [`Frame`] (one ring each).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MoreFires {
    pub truth: Vec<Vec<Point>>,
    pub sws: Vec<Vec<Point>>,
    pub swh: Vec<Vec<Point>>,
    pub mwu: Vec<Vec<Point>>,
}

impl MoreFires {
    /// Every ring it holds.
    pub fn rings(&self) -> impl Iterator<Item = &Vec<Point>> {
        self.truth.iter().chain(&self.sws).chain(&self.swh).chain(&self.mwu)
    }

    /// Whether there is none (a loop of one fire).
    pub fn is_empty(&self) -> bool {
        self.rings().next().is_none()
    }
}

impl Frame {
    /// Move every position it holds by `by` (the loop's frame to a landscape's CRS). The
    /// destructuring names every field, so a ring added later cannot be left behind unshifted.
    pub fn shift(&mut self, by: Point) {
        let Frame { t_min: _, truth, sws, swh, mwu, swe, swe_p10, swe_p90, swe_score: _, uavs, more_fires } = self;
        let v = by.coords;
        for r in [truth, sws, swh, mwu, swe, swe_p10, swe_p90] {
            r.iter_mut().for_each(|q| *q += v);
        }
        let MoreFires { truth, sws, swh, mwu } = more_fires;
        for r in [truth, sws, swh, mwu].into_iter().flatten() {
            r.iter_mut().for_each(|q| *q += v);
        }
        for u in uavs {
            let UavView { x_m, y_m, z_m: _, fov_side_m: _, track } = u;
            *x_m += by.x;
            *y_m += by.y;
            track.iter_mut().for_each(|q| *q += v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pt;

    #[test]
    fn a_shift_moves_every_ring_and_uav_of_the_frame() {
        let one = vec![pt(1.0, 2.0)];
        let uav = UavView { x_m: 1.0, y_m: 2.0, z_m: 50.0, fov_side_m: 40.0, track: one.clone() };
        let mut f = Frame {
            t_min: 3.0,
            truth: one.clone(),
            sws: one.clone(),
            swh: one.clone(),
            mwu: one.clone(),
            swe: one.clone(),
            swe_p10: one.clone(),
            swe_p90: one.clone(),
            swe_score: None,
            uavs: vec![uav],
            more_fires: MoreFires { truth: vec![one.clone()], ..MoreFires::default() },
        };
        f.shift(pt(500_000.0, 4_100_000.0));
        let moved = pt(500_001.0, 4_100_002.0);
        for (name, r) in [
            ("truth", &f.truth),
            ("sws", &f.sws),
            ("swh", &f.swh),
            ("mwu", &f.mwu),
            ("swe", &f.swe),
            ("swe_p10", &f.swe_p10),
            ("swe_p90", &f.swe_p90),
            ("track", &f.uavs[0].track),
            ("another true fire", &f.more_fires.truth[0]),
        ] {
            assert_eq!(r[0], moved, "{name} moved");
        }
        assert_eq!((f.uavs[0].x_m, f.uavs[0].y_m, f.uavs[0].z_m), (moved.x, moved.y, 50.0));
        assert_eq!(f.t_min, 3.0);
    }
}
