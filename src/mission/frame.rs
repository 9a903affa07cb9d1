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
}
