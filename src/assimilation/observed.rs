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
//! "spread further" and "R larger / the wind turned", localised around each probe). Then the
//! fronts ([`FrontCorrection`]):
//! - for a perimeter, every member's front becomes the observed one (the loop's perimeter fusion
//!   in the camera-accuracy limit, over the whole perimeter). Several polygons at one time (a
//!   MultiPolygon, or features with the same time) all give probes; where they overlap they are
//!   one fire, and apart each is a fire of its own: every member then carries them all (a
//!   forecast's members take several rings, [`crate::ensemble::Ensemble::set_member_fronts`]);
//! - for hotspots, a member whose front falls short of a detection grows to cover it: its ring
//!   nearest the detection is united with the convex hull of a small disc at the detection and
//!   of the front's vertices near the point of the front closest to it ([`grow_to_cover`]). "Burning by now" says
//!   nothing of the front between detections, so nothing else moves. A detection farther than
//!   [`ObserveSettings::hotspot_reach_m`] beyond a member's front (another fire, a spot, a false
//!   detection) moves no front.

use crate::assimilation::ensrf::wrap_angle;
use crate::assimilation::front_offsets::{offsets_at, vertex_normal, IndexedFronts};
use crate::assimilation::front_update::{assimilate_fronts, FrontObservation};
use crate::assimilation::parameters::{MemberParameters, LN_ROS, WIND_DIR};
use crate::math::{Point, Vector};

/// What was observed at one time.
#[derive(Debug, Clone, PartialEq)]
pub enum Observed {
    /// The whole perimeter: one polygon or several mapped at the same time (each CCW, not
    /// closed, absolute m).
    Perimeters(Vec<Vec<Point>>),
    /// Points known burning.
    Hotspots(Vec<Point>),
}

/// One observation: what, when, and which feature of the file it came from (the first, when
/// several features at one time make one observation).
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
    /// A front grows to cover a hotspot at most this far beyond it, m (three pixels).
    pub hotspot_reach_m: f64,
    /// Radius of the disc a grown front covers at a hotspot, m (the point inside with a margin,
    /// not the whole pixel).
    pub hotspot_disc_m: f64,
}

impl Default for ObserveSettings {
    fn default() -> Self {
        Self {
            perimeter_error_m: 100.0,
            hotspot_error_m: 375.0,
            probe_spacing_m: 500.0,
            localisation_m: 2000.0,
            hotspot_reach_m: 1125.0,
            hotspot_disc_m: 30.0,
        }
    }
}

impl ObserveSettings {
    /// On a landscape of `cell_m` cells: a mapped perimeter is known to about a cell (the
    /// resolution at which the landscape's model and a map of its fire can agree; an airborne
    /// IR mapper's pixels are finer), with probes 4 cells apart, so that the probes of one
    /// small fire are enough to teach the moistures and neighbouring probes' errors (correlated
    /// over a few cells) are not counted many times. The paper's fields keep the defaults
    /// (fires of kilometres, 100 m).
    pub fn on_landscape(cell_m: f64) -> Self {
        Self { perimeter_error_m: cell_m, probe_spacing_m: 4.0 * cell_m, ..Self::default() }
    }
}

/// What an analysis does to the members' fronts.
#[derive(Debug, Clone, PartialEq)]
pub enum FrontCorrection {
    /// Nothing moves.
    Keep,
    /// Every member takes this front: its fires' rings (CCW, absolute m).
    Every(Vec<Vec<Point>>),
    /// These members take these fronts (member index, its fires' CCW rings, absolute m).
    Members(Vec<(usize, Vec<Vec<Point>>)>),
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
    /// Perimeters: separate fires of the observation that the members' fronts do not follow
    /// (they taught the parameters only). 0 since the members carry every fire; kept for the
    /// readers of `forecast.json` written before.
    pub fires_not_followed: usize,
    /// Perimeters: the separate fires the observation shows (its polygons' union's pieces), each
    /// member's front after it.
    pub fires: usize,
    /// Hotspots: (member, detection) pairs where the member's front grew to cover it.
    pub fronts_grown: usize,
    /// On a landscape: the members' mean (dead, live) moisture factors after the update (the
    /// caller's, who holds them; absent elsewhere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_moisture_factors: Option<[f64; 2]>,
    /// Where moistures are learned per fuel model: each model's mean (dead, live) factors, by
    /// fuel code (`mean_moisture_factors` pools them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_moisture_factors_by_model: Option<std::collections::BTreeMap<String, [f64; 2]>>,
    /// On a landscape whose members learn their fuel choices (`--fuel-swap`): for each
    /// swappable fuel model, the share of the members that burn it as each choice after the
    /// update (by fuel code, then the burned code; the caller's, who holds them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fuel_choice_shares: Option<std::collections::BTreeMap<String, std::collections::BTreeMap<String, f64>>>,
}

impl AnalysisReport {
    /// What was observed, for a line of text: `perimeter`, `perimeter of 3 fires`, `hotspots`.
    pub fn what(&self) -> String {
        if self.fires > 1 {
            format!("{} of {} fires", self.kind, self.fires)
        } else {
            self.kind.to_string()
        }
    }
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

/// Assimilate one observation: update `params` and each member's `extra` globals (on a
/// landscape its ln dead and ln live moisture factors; empty for none) from the members' fronts
/// `fronts` (absolute m, CCW: each member's rings, one per fire) and return what happens to the
/// fronts.
pub fn analyse(
    params: &mut MemberParameters,
    extra: &mut [Vec<f64>],
    fronts: &[Vec<Vec<Point>>],
    obs: &TimedObservation,
    s: &ObserveSettings,
) -> (FrontCorrection, AnalysisReport) {
    analyse_weighted(params, extra, fronts, obs, s, &|_| Vec::new())
}

/// [`analyse`], each probe's localisation of the `extra` globals given by `extra_weights` of
/// its point (`FrontObservation::extra_weights`: the fuel choices' weights of the fuel under
/// it).
pub fn analyse_weighted(
    params: &mut MemberParameters,
    extra: &mut [Vec<f64>],
    fronts: &[Vec<Vec<Point>>],
    obs: &TimedObservation,
    s: &ObserveSettings,
    extra_weights: &dyn Fn(Point) -> Vec<f64>,
) -> (FrontCorrection, AnalysisReport) {
    let (probes, error_m, kind) = match &obs.what {
        Observed::Perimeters(rs) => {
            let mut probes: Vec<(Point, Vector)> =
                rs.iter().flat_map(|r| perimeter_probes(r, s.probe_spacing_m)).collect();
            probes.truncate(crate::limits::MAX_OBSERVATION_PROBES);
            (probes, s.perimeter_error_m, "perimeter")
        }
        Observed::Hotspots(pts) => {
            let c = mean_centre(fronts);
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
    let indexed = IndexedFronts::of_members(fronts);
    let offsets = offsets_at(&probes, &indexed);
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
    let observations: Vec<FrontObservation> = used
        .iter()
        .map(|&j| FrontObservation {
            at: probes[j].0,
            offsets_m: offsets[j].clone(),
            error_m,
            extra_weights: extra_weights(probes[j].0),
        })
        .collect();
    assimilate_fronts(params, extra, &observations, s.localisation_m);
    for st in params.states.iter_mut() {
        st[WIND_DIR] = wrap_angle(st[WIND_DIR]);
    }
    let mean = |d: usize| params.states.iter().map(|s| s[d]).sum::<f64>() / n.max(1) as f64;
    let mut report = AnalysisReport {
        t_min: obs.t_min,
        feature: obs.feature,
        kind,
        probes: used.len(),
        rms_offset_before_m: before,
        mean_ros_factor: mean(LN_ROS).exp(),
        mean_wind_dir_add_deg: mean(WIND_DIR).to_degrees(),
        fires_not_followed: 0,
        fires: 0,
        fronts_grown: 0,
        mean_moisture_factors: None,
        mean_moisture_factors_by_model: None,
        fuel_choice_shares: None,
    };
    let correction = match &obs.what {
        Observed::Perimeters(rs) => {
            let fires = observed_fires(rs);
            report.fires = fires.len();
            if fires.is_empty() {
                FrontCorrection::Keep
            } else {
                FrontCorrection::Every(fires)
            }
        }
        Observed::Hotspots(pts) => {
            let mut grown = Vec::new();
            for (m, rings) in fronts.iter().enumerate() {
                let mut rs = rings.clone();
                let mut changed = false;
                for &p in pts.iter().take(crate::limits::MAX_OBSERVATION_PROBES) {
                    // (the member's fire nearest the detection grows, none if it burns already)
                    if rs.iter().any(|r| crate::geometry::contains_point(r, p)) {
                        continue;
                    }
                    let nearest = (0..rs.len()).min_by(|&a, &b| {
                        let d = |k: usize| {
                            crate::geometry::nearest_point_on_ring(&rs[k], p).map_or(f64::INFINITY, |q| (q - p).norm())
                        };
                        d(a).total_cmp(&d(b))
                    });
                    if let Some(k) = nearest {
                        if let Some(g) = grow_to_cover(&rs[k], p, s.hotspot_reach_m, s.hotspot_disc_m) {
                            rs[k] = g;
                            changed = true;
                            report.fronts_grown += 1;
                        }
                    }
                }
                if changed {
                    grown.push((m, rs));
                }
            }
            if grown.is_empty() {
                FrontCorrection::Keep
            } else {
                FrontCorrection::Members(grown)
            }
        }
    };
    (correction, report)
}

/// The fires of observed polygons: their union's pieces, each its outer ring (CCW; the
/// ensemble's fronts have no holes: a pocket inside an observed fire burns, as the loop's do),
/// largest first.
fn observed_fires(rings: &[Vec<Point>]) -> Vec<Vec<Point>> {
    use crate::geometry::boolean::{overlay, BoolOp, Fill};
    let good: Vec<&[Point]> = rings.iter().filter(|r| r.len() >= 3).map(Vec::as_slice).collect();
    if good.len() == 1 {
        let mut r = good[0].to_vec();
        crate::geometry::make_ccw(&mut r);
        return vec![r];
    }
    let mut outers: Vec<Vec<Point>> = overlay(&good, &[], BoolOp::Union, Fill::NonZero)
        .into_iter()
        .filter_map(|shape| shape.into_iter().next())
        .filter(|r| r.len() >= 3)
        .map(|mut r| {
            crate::geometry::make_ccw(&mut r);
            r
        })
        .collect();
    outers.sort_by(|a, b| crate::geometry::area(b).total_cmp(&crate::geometry::area(a)));
    outers
}

/// `ring` (CCW) grown to cover `p` when `p` lies outside it and at most `reach_m` from it: the
/// union with the convex hull of a disc of `disc_m` at `p` and of the ring's vertices near the
/// ring's point closest to `p` (within half the gap, at least 2 discs and at most `reach_m`), so
/// the front bulges out to the detection without a thin spike. `None`: nothing to do (covered,
/// too far, or a degenerate ring).
pub fn grow_to_cover(ring: &[Point], p: Point, reach_m: f64, disc_m: f64) -> Option<Vec<Point>> {
    use crate::geometry::boolean::{overlay, BoolOp, Fill};
    use crate::geometry::ring::{contains_point, signed_area};
    if ring.len() < 3 || !p.x.is_finite() || !p.y.is_finite() || contains_point(ring, p) {
        return None;
    }
    // the ring's closest edge to p, and the point on it
    let n = ring.len();
    let (edge, near) = (0..n)
        .map(|i| (i, crate::geometry::closest_on_segment(p, ring[i], ring[(i + 1) % n])))
        .min_by(|a, b| (a.1 - p).norm_squared().total_cmp(&(b.1 - p).norm_squared()))?;
    let gap = (p - near).norm();
    if !(gap <= reach_m) {
        return None;
    }
    let half_width = (0.5 * gap).clamp(2.0 * disc_m, reach_m.max(2.0 * disc_m));
    let mut pts: Vec<Point> = ring.iter().copied().filter(|v| (v - near).norm() <= half_width).collect();
    // the closest edge's ends too (the ring's vertices may be sparse there)
    // and a point a disc's radius inside the front behind the closest point, so that they
    // overlap by an area, not only along an edge
    let inward = (near - p) / gap.max(1e-9);
    pts.extend([near, ring[edge], ring[(edge + 1) % n], near + inward * disc_m]);
    pts.extend(crate::geometry::regular_polygon(p, disc_m, 12));
    let hull = crate::geometry::hull::convex_hull(&pts);
    if hull.len() < 3 {
        return None;
    }
    let best = crate::geometry::clip::largest_outer(overlay(&[ring], &[&hull], BoolOp::Union, Fill::NonZero))?;
    // the union only adds ground and covers p: anything else means the overlay failed
    let grew = signed_area(&best) >= signed_area(ring) - 1e-6 * signed_area(ring).abs();
    (grew && contains_point(&best, p)).then_some(best)
}

/// Mean of the members' vertex centroids.
fn mean_centre(fronts: &[Vec<Vec<Point>>]) -> Point {
    let (mut x, mut y, mut n) = (0.0, 0.0, 0usize);
    for r in fronts.iter().flatten().filter(|r| !r.is_empty()) {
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

    /// Each member's front as one fire.
    fn one_each(rings: &[Vec<Point>]) -> Vec<Vec<Vec<Point>>> {
        rings.iter().map(|r| vec![r.clone()]).collect()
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
        let obs = TimedObservation { t_min: 50.0, what: Observed::Perimeters(vec![truth.clone()]), feature: 0 };
        let before = p.states.iter().map(|s| s[LN_ROS]).sum::<f64>() / 200.0;
        let (front, rep) = analyse(&mut p, &mut [], &one_each(&rings), &obs, &ObserveSettings::default());
        assert_eq!(front, FrontCorrection::Every(vec![truth]));
        assert_eq!(rep.fires_not_followed, 0);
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
    fn hotspots_beyond_the_fronts_push_r_up_and_grow_the_fronts_to_them() {
        let mut p = MemberParameters::draw(&prior_without_lattice(), 20_000.0, 5, 200);
        let c = pt(10_000.0, 10_000.0);
        let rings = circles(&p, c);
        let hot: Vec<Point> = (0..8)
            .map(|i| (i as f64 * 0.785).sin_cos())
            .map(|(s, co)| pt(c.x + 1500.0 * co, c.y + 1500.0 * s))
            .collect();
        let obs = TimedObservation { t_min: 50.0, what: Observed::Hotspots(hot.clone()), feature: 2 };
        let before = p.states.iter().map(|s| s[LN_ROS]).sum::<f64>() / 200.0;
        let s = ObserveSettings::default();
        let (front, rep) = analyse(&mut p, &mut [], &one_each(&rings), &obs, &s);
        assert_eq!(rep.probes, 8);
        let after = p.states.iter().map(|s| s[LN_ROS]).sum::<f64>() / 200.0;
        assert!(after > before + 0.2, "ln f: {before} → {after}");
        let FrontCorrection::Members(grown) = front else { panic!("{front:?}") };
        // every member that fell short of a detection within reach grew, and only those
        let short = |r: &[Point]| {
            hot.iter().any(|&h| {
                !crate::geometry::contains_point(r, h)
                    && crate::geometry::nearest_point_on_ring(r, h).is_some_and(|q| (q - h).norm() <= s.hotspot_reach_m)
            })
        };
        let want: Vec<usize> = (0..rings.len()).filter(|&m| short(&rings[m])).collect();
        assert!(want.len() > 100, "{} members short", want.len());
        assert_eq!(grown.iter().map(|(m, _)| *m).collect::<Vec<_>>(), want);
        assert_eq!(
            rep.fronts_grown,
            want.iter()
                .map(|&m| hot.iter().filter(|&&h| !crate::geometry::contains_point(&rings[m], h)).count())
                .sum::<usize>()
        );
        for (m, rs) in &grown {
            let r = &rs[0];
            assert!(crate::geometry::is_simple(r), "member {m}");
            assert!(crate::geometry::is_ccw(r));
            assert!(crate::geometry::area(r) > crate::geometry::area(&rings[*m]));
            for &h in &hot {
                let gap =
                    crate::geometry::nearest_point_on_ring(&rings[*m], h).map_or(f64::INFINITY, |q| (q - h).norm());
                if gap <= s.hotspot_reach_m {
                    assert!(crate::geometry::contains_point(r, h), "member {m}: {h:?} not covered");
                }
            }
            // the old front is inside the grown one: the growth only adds ground
            let old = &rings[*m];
            let inter = crate::geometry::boolean::intersection_area(old, r);
            assert!((inter - crate::geometry::area(old)).abs() < 1e-6 * crate::geometry::area(old), "member {m}");
        }
    }

    /// A detection far beyond every front (another fire, a false detection) moves no front;
    /// one just beyond a front makes a bulge, not a spike, and the rest of the front stays.
    #[test]
    fn a_far_hotspot_moves_no_front_and_a_near_one_bulges_locally() {
        let ring = regular_polygon(pt(0.0, 0.0), 1000.0, 120);
        assert_eq!(grow_to_cover(&ring, pt(4000.0, 0.0), 1125.0, 30.0), None);
        assert_eq!(grow_to_cover(&ring, pt(500.0, 0.0), 1125.0, 30.0), None, "inside");
        let g = grow_to_cover(&ring, pt(1400.0, 0.0), 1125.0, 30.0).expect("grown");
        assert!(crate::geometry::contains_point(&g, pt(1400.0, 0.0)));
        assert!(crate::geometry::is_simple(&g));
        // the bulge's base: half the gap (200 m) either side of the nearest point
        let (lo, hi) = crate::geometry::bbox(&g);
        assert!(hi.x > 1400.0 && hi.x < 1431.0, "{hi:?}");
        assert!(lo.x < -999.0 && (hi.y - 1000.0).abs() < 1.0, "{lo:?} {hi:?}");
        let added = crate::geometry::area(&g) - crate::geometry::area(&ring);
        assert!(added > 40_000.0 && added < 200_000.0, "{added} m²");
        // the far side of the front is untouched
        for v in ring.iter().filter(|v| v.x < 0.0) {
            assert!(g.iter().any(|q| (q - v).norm() < 1e-4), "{v:?} moved");
        }
    }

    proptest::proptest! {
        /// Any star-shaped front and any detection within reach outside it: the grown front is
        /// simple, counter-clockwise, covers the detection and keeps all the old ground.
        #[test]
        fn grown_fronts_are_simple_and_cover_the_detection(
            radii in proptest::collection::vec(300.0f64..1500.0, 8..60),
            angle in 0.0f64..std::f64::consts::TAU,
            gap in 1.0f64..1100.0,
        ) {
            let n = radii.len();
            let ring: Vec<Point> = radii
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let a = i as f64 * std::f64::consts::TAU / n as f64;
                    pt(r * a.cos(), r * a.sin())
                })
                .collect();
            let ray = Vector::new(angle.cos(), angle.sin());
            // the ray's exit from the star: its farthest crossing
            let far = (0..3000).map(|k| k as f64).filter(|&d| crate::geometry::contains_point(&ring, pt(ray.x * d, ray.y * d))).fold(0.0, f64::max);
            let p = pt(ray.x * (far + gap), ray.y * (far + gap));
            if let Some(g) = grow_to_cover(&ring, p, 1125.0, 30.0) {
                proptest::prop_assert!(crate::geometry::is_simple(&g));
                proptest::prop_assert!(crate::geometry::is_ccw(&g));
                proptest::prop_assert!(crate::geometry::contains_point(&g, p));
                let inter = crate::geometry::boolean::intersection_area(&ring, &g);
                proptest::prop_assert!((inter - crate::geometry::area(&ring)).abs() < 1e-6 * crate::geometry::area(&ring));
            } else {
                // only when the detection is out of reach of the front's nearest point
                let near = crate::geometry::nearest_point_on_ring(&ring, p).unwrap();
                proptest::prop_assert!((near - p).norm() > 1125.0 - 1e-6, "not grown at {}", (near - p).norm());
            }
        }
    }

    /// Several polygons at one time: where they overlap they are one fire; apart, every member
    /// takes them all, largest first. Every polygon gives probes.
    #[test]
    fn several_perimeters_at_one_time() {
        let p0 = MemberParameters::draw(&prior_without_lattice(), 20_000.0, 7, 50);
        let c = pt(10_000.0, 10_000.0);
        let rings = circles(&p0, c);
        let a = regular_polygon(c, 1200.0, 80);
        let overlapping = regular_polygon(pt(c.x + 1500.0, c.y), 600.0, 40);
        let apart = regular_polygon(pt(c.x + 4000.0, c.y), 300.0, 40);
        let s = ObserveSettings::default();
        let obs = |rs: Vec<Vec<Point>>| TimedObservation { t_min: 20.0, what: Observed::Perimeters(rs), feature: 0 };
        let mut p = p0.clone();
        let (f, rep) = analyse(&mut p, &mut [], &one_each(&rings), &obs(vec![a.clone(), overlapping.clone()]), &s);
        let FrontCorrection::Every(union) = f else { panic!() };
        let want = crate::geometry::area(&a) + crate::geometry::area(&overlapping)
            - crate::geometry::boolean::intersection_area(&a, &overlapping);
        assert_eq!((union.len(), rep.fires), (1, 1));
        assert!((crate::geometry::area(&union[0]) - want).abs() < 1e-6 * want);
        assert_eq!(rep.fires_not_followed, 0);
        let single = analyse(&mut p0.clone(), &mut [], &one_each(&rings), &obs(vec![a.clone()]), &s).1;
        assert!(rep.probes > single.probes, "{} vs {}", rep.probes, single.probes);
        let mut p = p0.clone();
        let (f, rep) = analyse(&mut p, &mut [], &one_each(&rings), &obs(vec![apart.clone(), a.clone()]), &s);
        let FrontCorrection::Every(both) = f else { panic!() };
        assert_eq!((both.len(), rep.fires, rep.fires_not_followed), (2, 2, 0));
        assert_eq!(rep.what(), "perimeter of 2 fires");
        let area = crate::geometry::area;
        assert!((area(&both[0]) - area(&a)).abs() < 1e-6 * area(&a), "the largest first");
        assert!((area(&both[1]) - area(&apart)).abs() < 1e-6 * area(&apart));
        // members of both fires measured against a perimeter of the small one: the probes see
        // the members' small fire, not the large one's far side
        let fronts: Vec<Vec<Vec<Point>>> = rings.iter().map(|r| vec![r.clone(), apart.clone()]).collect();
        let (_, rep) = analyse(&mut p0.clone(), &mut [], &fronts, &obs(vec![apart.clone()]), &s);
        assert!(rep.rms_offset_before_m < 1.0, "{}", rep.rms_offset_before_m);
        // hotspots beside each of a member's two fires grow each fire, not the other one
        let hot = vec![pt(c.x + 4000.0 + 320.0, c.y), pt(c.x - 1400.0, c.y)];
        let ho = TimedObservation { t_min: 20.0, what: Observed::Hotspots(hot.clone()), feature: 0 };
        let (f, _) = analyse(&mut p0.clone(), &mut [], &fronts, &ho, &s);
        let FrontCorrection::Members(grown) = f else { panic!("{f:?}") };
        assert!(!grown.is_empty());
        for (m, rs) in &grown {
            assert_eq!(rs.len(), 2, "member {m} keeps two fires");
            let covers = |k: usize, h: Point| crate::geometry::contains_point(&rs[k], h);
            assert!(covers(1, hot[0]) && !covers(0, hot[0]), "member {m}: the small fire grew to the first");
            if !crate::geometry::contains_point(&rings[*m], hot[1]) && covers(0, hot[1]) {
                assert!(!covers(1, hot[1]));
            }
        }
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
        let (_, rep) = analyse(&mut p, &mut [], &one_each(&rings), &obs, &ObserveSettings::default());
        assert_eq!(rep.probes, 0);
        assert_eq!(p, p0);
    }

    #[test]
    fn the_same_observation_gives_the_same_update() {
        let p0 = MemberParameters::draw(&ParameterPrior::default(), 20_000.0, 6, 40);
        let c = pt(10_000.0, 10_000.0);
        let rings = circles(&p0, c);
        let obs = TimedObservation {
            t_min: 5.0,
            what: Observed::Perimeters(vec![regular_polygon(c, 1200.0, 60)]),
            feature: 0,
        };
        let (mut a, mut b) = (p0.clone(), p0.clone());
        analyse(&mut a, &mut [], &one_each(&rings), &obs, &ObserveSettings::default());
        analyse(&mut b, &mut [], &one_each(&rings), &obs, &ObserveSettings::default());
        assert_eq!(a, b);
        assert_ne!(a, p0);
    }
}
