//! Observations of a fire no UAV of ours flew (`forecast --observe FILE`): observed perimeters
//! (an infrared flight's polygon at a time) and hotspot detections (a satellite product's points
//! at a time), assimilated into a forecast's ensemble through the loop's filter.
//!
//! The observation operator is the front position: at probes along the observed perimeter
//! (every `probe_spacing_m`, with the perimeter's outward normal) each member's predicted
//! observation is the signed distance d_m from the probe to its front along that normal, and the
//! observed value is 0 (the front is there). A hotspot is a probe at the detection with the
//! normal pointing away from the ensemble's mean fire centre (an active-fire pixel lies near the
//! front), with the pixel's size as its error; only hotspots beyond the members' mean front count
//! (one inside it is consistent with any front that passed it). The parameters learn from the
//! offsets through [`crate::assimilation::front_update`] (the ensemble's own covariance between
//! "spread further" and "R larger / the wind turned", localised around each probe). Then, for a perimeter, every member's front becomes the observed one
//! (the loop's perimeter fusion in the camera-accuracy limit, over the whole perimeter); a
//! hotspot moves no front (it says little about where the front is between detections).

use crate::assimilation::ensrf::wrap_angle;
use crate::assimilation::front_offsets::{offsets_at, vertex_normal, IndexedFronts};
use crate::assimilation::front_update::{assimilate_fronts, FrontObservation};
use crate::assimilation::parameters::{MemberParameters, LN_ROS, WIND_DIR};
use crate::math::{Point, Vector};

/// What was observed at one time.
#[derive(Debug, Clone, PartialEq)]
pub enum Observed {
    /// The whole perimeter (CCW, not closed, absolute m).
    Perimeter(Vec<Point>),
    /// Points known burning.
    Hotspots(Vec<Point>),
}

/// One observation: what, when, and which feature of the file it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedObservation {
    /// Min since ignition.
    pub t_min: f64,
    pub what: Observed,
    /// Index of the feature in the file (for messages).
    pub feature: usize,
}

/// Errors and spacings of the update.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ObserveSettings {
    /// σ of an observed perimeter's position, m (mapping error and the model's own error of
    /// representation; larger than an IR camera's pixel because neighbouring probes' errors are
    /// correlated).
    pub perimeter_error_m: f64,
    /// σ of a hotspot's position relative to the front, m (a VIIRS I-band pixel is 375 m).
    pub hotspot_error_m: f64,
    /// Probes along an observed perimeter, m apart.
    pub probe_spacing_m: f64,
    /// Gaspari–Cohn half-width of the localisation, m.
    pub localisation_m: f64,
}

impl Default for ObserveSettings {
    fn default() -> Self {
        Self { perimeter_error_m: 100.0, hotspot_error_m: 375.0, probe_spacing_m: 500.0, localisation_m: 2000.0 }
    }
}

/// What one analysis did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AnalysisReport {
    pub t_min: f64,
    pub feature: usize,
    pub kind: &'static str,
    /// Probes assimilated (those every member's front could be measured from).
    pub probes: usize,
    /// RMS over probes of the ensemble-mean offset before the update, m (how far the forecast's
    /// fronts were from the observation).
    pub rms_offset_before_m: f64,
    /// Ensemble-mean R multiplier (global) and wind-direction offset (global, degrees) after.
    pub mean_ros_factor: f64,
    pub mean_wind_dir_add_deg: f64,
}

/// Probes along a ring: points about `spacing_m` apart with the ring's outward normal.
fn perimeter_probes(ring: &[Point], spacing_m: f64) -> Vec<(Point, Vector)> {
    let mut out = Vec::new();
    let mut since = f64::INFINITY;
    for i in 0..ring.len() {
        if i > 0 {
            since += (ring[i] - ring[i - 1]).norm();
        }
        if since >= spacing_m {
            let n = vertex_normal(ring, i);
            if n.norm_squared() > 0.0 {
                out.push((ring[i], n));
                since = 0.0;
            }
        }
        if out.len() >= crate::limits::MAX_OBSERVATION_PROBES {
            break;
        }
    }
    out
}

/// Assimilate one observation: update `params` from the members' fronts `rings` (absolute m,
/// one per member) and return the front every member takes (a perimeter), if any.
pub fn analyse(
    params: &mut MemberParameters,
    rings: &[Vec<Point>],
    obs: &TimedObservation,
    s: &ObserveSettings,
) -> (Option<Vec<Point>>, AnalysisReport) {
    let (probes, error_m, kind) = match &obs.what {
        Observed::Perimeter(r) => (perimeter_probes(r, s.probe_spacing_m), s.perimeter_error_m, "perimeter"),
        Observed::Hotspots(pts) => {
            let c = mean_centre(rings);
            let probes = pts
                .iter()
                .filter_map(|&p| {
                    let v = p - c;
                    (v.norm() > 1e-6).then(|| (p, v / v.norm()))
                })
                .take(crate::limits::MAX_OBSERVATION_PROBES)
                .collect();
            (probes, s.hotspot_error_m, "hotspots")
        }
    };
    let fronts = IndexedFronts::new(rings.iter().map(Vec::as_slice).collect());
    let offsets = offsets_at(&probes, &fronts);
    // only probes every member's front can be measured from; a hotspot says "burning by now",
    // which any front beyond it already honours: only hotspots the mean front falls short of
    // are assimilated (an inequality, not a position)
    let n = params.members();
    let hotspots = matches!(obs.what, Observed::Hotspots(_));
    let used: Vec<usize> = (0..probes.len())
        .filter(|&j| offsets[j].iter().all(|v| v.is_finite()))
        .filter(|&j| !hotspots || offsets[j].iter().sum::<f64>() < 0.0)
        .collect();
    let before = {
        let ms: Vec<f64> = used.iter().map(|&j| offsets[j].iter().sum::<f64>() / n as f64).collect();
        (ms.iter().map(|v| v * v).sum::<f64>() / ms.len().max(1) as f64).sqrt()
    };
    let observations: Vec<FrontObservation> =
        used.iter().map(|&j| FrontObservation { at: probes[j].0, offsets_m: offsets[j].clone(), error_m }).collect();
    assimilate_fronts(params, &mut [], &observations, s.localisation_m);
    for st in params.states.iter_mut() {
        st[WIND_DIR] = wrap_angle(st[WIND_DIR]);
    }
    let mean = |d: usize| params.states.iter().map(|s| s[d]).sum::<f64>() / n.max(1) as f64;
    let report = AnalysisReport {
        t_min: obs.t_min,
        feature: obs.feature,
        kind,
        probes: used.len(),
        rms_offset_before_m: before,
        mean_ros_factor: mean(LN_ROS).exp(),
        mean_wind_dir_add_deg: mean(WIND_DIR).to_degrees(),
    };
    let front = match &obs.what {
        Observed::Perimeter(r) => Some(r.clone()),
        Observed::Hotspots(_) => None,
    };
    (front, report)
}

/// Mean of the members' vertex centroids.
fn mean_centre(rings: &[Vec<Point>]) -> Point {
    let (mut x, mut y, mut n) = (0.0, 0.0, 0usize);
    for r in rings.iter().filter(|r| !r.is_empty()) {
        let c = crate::geometry::centroid(r);
        x += c.x;
        y += c.y;
        n += 1;
    }
    Point::new(x / n.max(1) as f64, y / n.max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assimilation::parameters::ParameterPrior;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    /// Members whose fire is a circle of radius 1000 m × their R factor: the fronts carry the
    /// parameter they were grown with, as a forecast's do.
    fn circles(p: &MemberParameters, c: Point) -> Vec<Vec<Point>> {
        (0..p.members()).map(|m| regular_polygon(c, 1000.0 * p.states[m][LN_ROS].exp(), 90)).collect()
    }

    fn prior_without_lattice() -> ParameterPrior {
        ParameterPrior { local_log_std: 0.0, local_dir_std_deg: 0.0, ..ParameterPrior::default() }
    }

    #[test]
    fn an_observed_perimeter_teaches_the_r_factor_and_resets_the_fronts() {
        let mut p = MemberParameters::draw(&prior_without_lattice(), 20_000.0, 4, 200);
        let c = pt(10_000.0, 10_000.0);
        let rings = circles(&p, c);
        // the true fire grew 1.4× as fast as the historical fields say
        let truth = regular_polygon(c, 1400.0, 120);
        let obs = TimedObservation { t_min: 50.0, what: Observed::Perimeter(truth.clone()), feature: 0 };
        let before = p.states.iter().map(|s| s[LN_ROS]).sum::<f64>() / 200.0;
        let (front, rep) = analyse(&mut p, &rings, &obs, &ObserveSettings::default());
        assert_eq!(front.as_deref(), Some(truth.as_slice()));
        assert!(rep.probes >= 15, "{rep:?}");
        assert!(rep.rms_offset_before_m > 300.0, "{rep:?}");
        let after = p.states.iter().map(|s| s[LN_ROS]).sum::<f64>() / 200.0;
        // (within 0.1: the offset is linear in f, not in ln f, and a linear update of ln f from a
        // convex observation overshoots a little)
        assert!(before.abs() < 0.1 && (after - 1.4f64.ln()).abs() < 0.1, "ln f: {before} → {after}");
        let sd = (p.states.iter().map(|s| (s[LN_ROS] - after).powi(2)).sum::<f64>() / 199.0).sqrt();
        assert!(sd < 0.1, "the spread shrinks: {sd}");
        // the wind is not what moved the fronts here: its offset barely moves
        assert!(rep.mean_wind_dir_add_deg.abs() < 5.0, "{rep:?}");
    }

    #[test]
    fn hotspots_beyond_the_fronts_push_r_up_and_move_no_front() {
        let mut p = MemberParameters::draw(&prior_without_lattice(), 20_000.0, 5, 200);
        let c = pt(10_000.0, 10_000.0);
        let rings = circles(&p, c);
        let hot: Vec<Point> = (0..8)
            .map(|i| (i as f64 * 0.785).sin_cos())
            .map(|(s, co)| pt(c.x + 1500.0 * co, c.y + 1500.0 * s))
            .collect();
        let obs = TimedObservation { t_min: 50.0, what: Observed::Hotspots(hot), feature: 2 };
        let before = p.states.iter().map(|s| s[LN_ROS]).sum::<f64>() / 200.0;
        let (front, rep) = analyse(&mut p, &rings, &obs, &ObserveSettings::default());
        assert!(front.is_none());
        assert_eq!(rep.probes, 8);
        let after = p.states.iter().map(|s| s[LN_ROS]).sum::<f64>() / 200.0;
        assert!(after > before + 0.2, "ln f: {before} → {after}");
    }

    #[test]
    fn hotspots_inside_the_fronts_teach_nothing() {
        let mut p = MemberParameters::draw(&prior_without_lattice(), 20_000.0, 5, 100);
        let p0 = p.clone();
        let c = pt(10_000.0, 10_000.0);
        let rings = circles(&p, c);
        let hot: Vec<Point> =
            (0..8).map(|i| (i as f64 * 0.785).sin_cos()).map(|(s, co)| pt(c.x + 300.0 * co, c.y + 300.0 * s)).collect();
        let obs = TimedObservation { t_min: 50.0, what: Observed::Hotspots(hot), feature: 0 };
        let (_, rep) = analyse(&mut p, &rings, &obs, &ObserveSettings::default());
        assert_eq!(rep.probes, 0);
        assert_eq!(p, p0);
    }

    #[test]
    fn the_same_observation_gives_the_same_update() {
        let p0 = MemberParameters::draw(&ParameterPrior::default(), 20_000.0, 6, 40);
        let c = pt(10_000.0, 10_000.0);
        let rings = circles(&p0, c);
        let obs =
            TimedObservation { t_min: 5.0, what: Observed::Perimeter(regular_polygon(c, 1200.0, 60)), feature: 0 };
        let (mut a, mut b) = (p0.clone(), p0.clone());
        analyse(&mut a, &rings, &obs, &ObserveSettings::default());
        analyse(&mut b, &rings, &obs, &ObserveSettings::default());
        assert_eq!(a, b);
        assert_ne!(a, p0);
    }
}
