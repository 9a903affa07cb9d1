//! Spread parameters from front positions: the ensemble Kalman update of the parameters by the
//! members' own covariance between "my front lies further out here" and "my R is larger / my
//! wind turned / my fuels are drier" (state augmentation, as Rochoux et al. 2014 estimate
//! spread parameters from observed fronts).
//!
//! An observation is a point of the true (or observed) front and, per member, the signed offset
//! of that member's front from it along the front's normal (positive: the member burned past
//! it); the observed value is 0. The members' offsets at all the observations are appended to
//! their parameter vectors and the augmented vectors go through the serial EnSRF together, so
//! later observations see what the earlier ones corrected. Localisation: the three global
//! parameters and the `extra` globals (the landscape loop's moisture factors) are corrected by
//! every observation; the lattice nodes and the other observations' offsets by Gaspari–Cohn
//! around the observation's point.
//!
//! Used by `forecast --observe` (probes along an observed perimeter, hotspots) and by the
//! monitoring loop's ensemble (the front the UAVs see in each FOV).

use crate::assimilation::ensrf::{assimilate, gaspari_cohn, Observation};
use crate::assimilation::parameters::{MemberParameters, FIRST_NODE, LN_ROS, WIND_DIR, WIND_SPEED};
use crate::math::Point;

/// One front observation.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontObservation {
    /// Where the front was seen (absolute m): the centre of the localisation.
    pub at: Point,
    /// Each member's signed offset from it, m (finite).
    pub offsets_m: Vec<f64>,
    /// σ of the observation's error, m (> 0).
    pub error_m: f64,
    /// The localisation of each `extra` global for this observation, in their order (one past
    /// the end, and all of them where empty: 1). The loop's fuel-choice latents take the share
    /// of the look that lay on their fuel model: a model's choice is independent of another's,
    /// so the members' covariance between them is sampling noise.
    pub extra_weights: Vec<f64>,
}

/// Assimilate `observations` into `params` and the per-member `extra` globals (each member's
/// vector the same length; empty vectors for none). Observations whose offsets are not one
/// finite value per member are skipped. Returns how many were assimilated. The caller wraps the
/// direction offsets afterwards.
pub fn assimilate_fronts(
    params: &mut MemberParameters,
    extra: &mut [Vec<f64>],
    observations: &[FrontObservation],
    localisation_m: f64,
) -> usize {
    let n = params.members();
    let used: Vec<&FrontObservation> = observations
        .iter()
        .filter(|o| o.offsets_m.len() == n && o.offsets_m.iter().all(|v| v.is_finite()) && o.error_m > 0.0)
        .collect();
    let extras = extra.first().map_or(0, Vec::len);
    if used.is_empty() || n < 2 || (extra.len() != n && !(extra.is_empty())) || extra.iter().any(|e| e.len() != extras)
    {
        return 0;
    }
    let dims = params.states.first().map_or(0, Vec::len);
    let base = dims + extras;
    // the augmented states: parameters, the extra globals, then the offset at every observation
    let mut aug: Vec<Vec<f64>> = (0..n)
        .map(|m| {
            let mut v = params.states[m].clone();
            if let Some(e) = extra.get(m) {
                v.extend_from_slice(e);
            }
            v.extend(used.iter().map(|o| o.offsets_m[m]));
            v
        })
        .collect();
    let k = if params.local { params.layout.nodes() } else { 0 };
    for (a, o) in used.iter().enumerate() {
        let mut loc = vec![0.0; base + used.len()];
        loc[LN_ROS] = 1.0;
        loc[WIND_SPEED] = 1.0;
        loc[WIND_DIR] = 1.0;
        for node in 0..k {
            let w = gaspari_cohn((params.layout.node(node) - o.at).norm(), localisation_m);
            loc[FIRST_NODE + node] = w;
            loc[params.dir_node(node)] = w;
            if params.speed {
                loc[params.speed_node(node)] = w;
            }
        }
        for (i, l) in loc[dims..base].iter_mut().enumerate() {
            *l = o.extra_weights.get(i).copied().unwrap_or(1.0);
        }
        for (b, other) in used.iter().enumerate() {
            loc[base + b] = gaspari_cohn((other.at - o.at).norm(), localisation_m);
        }
        let predicted: Vec<f64> = aug.iter().map(|v| v[base + a]).collect();
        let obs = Observation { value: 0.0, error_var: o.error_m * o.error_m, angular: false };
        assimilate(&mut aug, &predicted, &obs, &loc);
    }
    for (m, v) in aug.into_iter().enumerate() {
        params.states[m].copy_from_slice(&v[..dims]);
        if let Some(e) = extra.get_mut(m) {
            e.copy_from_slice(&v[dims..base]);
        }
    }
    used.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assimilation::parameters::ParameterPrior;
    use crate::math::pt;

    fn global_prior() -> ParameterPrior {
        ParameterPrior {
            local_log_std: 0.0,
            local_dir_std_deg: 0.0,
            local_speed_log_std: 0.0,
            ..ParameterPrior::default()
        }
    }

    /// Members whose front at a point lies 10 min × 10 m/min × (f − 1.3) × g out of the truth's,
    /// where g is an extra global "dryness" factor: the truth has f = 1.3 and g = 1.
    fn offsets(p: &MemberParameters, extra: &[Vec<f64>]) -> Vec<f64> {
        (0..p.members()).map(|m| 100.0 * (p.states[m][LN_ROS].exp() * extra[m][0].exp() - 1.3)).collect()
    }

    #[test]
    fn fronts_teach_the_r_factor_and_an_extra_global_shares_the_correction() {
        let mut p = MemberParameters::draw(&global_prior(), 20_000.0, 3, 200);
        let mut extra: Vec<Vec<f64>> = (0..200).map(|m| vec![0.1 * ((m as f64 * 0.37).sin())]).collect();
        let spread_before = crate::assimilation::ensrf::mean_and_sd(&p.states).1[LN_ROS];
        for _ in 0..5 {
            let obs = FrontObservation {
                at: pt(5000.0, 5000.0),
                offsets_m: offsets(&p, &extra),
                error_m: 5.0,
                extra_weights: Vec::new(),
            };
            assert_eq!(assimilate_fronts(&mut p, &mut extra, &[obs], 2000.0), 1);
        }
        let prod: f64 = (0..200).map(|m| (p.states[m][LN_ROS] + extra[m][0]).exp()).sum::<f64>() / 200.0;
        assert!((prod - 1.3).abs() < 0.05, "the members' spread rate came to the truth's: {prod}");
        let spread_after = crate::assimilation::ensrf::mean_and_sd(&p.states).1[LN_ROS];
        assert!(spread_after < 0.5 * spread_before, "{spread_before} → {spread_after}");
        // the wind did not move these fronts: its offsets stay near their prior mean
        let du = p.states.iter().map(|s| s[WIND_SPEED]).sum::<f64>() / 200.0;
        assert!(du.abs() < 0.15, "{du}");
    }

    #[test]
    fn an_extra_global_weighted_zero_stays_and_one_weighted_one_learns() {
        // two extras: g as above, and a second that the offsets also depend on but that this
        // look localises away (weight 0); weight 1 on g, as an empty list gives
        let mut p = MemberParameters::draw(&global_prior(), 20_000.0, 5, 200);
        let mut extra: Vec<Vec<f64>> =
            (0..200).map(|m| vec![0.1 * (m as f64 * 0.37).sin(), 0.1 * (m as f64 * 0.71).cos()]).collect();
        let before: Vec<f64> = extra.iter().map(|e| e[1]).collect();
        let obs = FrontObservation {
            at: pt(5000.0, 5000.0),
            offsets_m: (0..200).map(|m| 100.0 * (extra[m][0] + extra[m][1] + 0.3)).collect(),
            error_m: 5.0,
            extra_weights: vec![1.0, 0.0],
        };
        let g_before = extra.iter().map(|e| e[0]).sum::<f64>() / 200.0;
        assert_eq!(assimilate_fronts(&mut p, &mut extra, &[obs], 2000.0), 1);
        let g_after = extra.iter().map(|e| e[0]).sum::<f64>() / 200.0;
        assert!(g_after < g_before - 0.05, "the weighted extra learned the members ran ahead: {g_before} → {g_after}");
        assert_eq!(extra.iter().map(|e| e[1]).collect::<Vec<_>>(), before, "weight 0: untouched");
    }

    #[test]
    fn non_finite_or_short_observations_are_skipped_and_change_nothing() {
        let mut p = MemberParameters::draw(&ParameterPrior::default(), 20_000.0, 4, 20);
        let p0 = p.clone();
        let mut nan = vec![1.0; 20];
        nan[3] = f64::NAN;
        let bad = [
            FrontObservation { at: pt(1.0, 1.0), offsets_m: nan, error_m: 5.0, extra_weights: Vec::new() },
            FrontObservation { at: pt(1.0, 1.0), offsets_m: vec![1.0; 19], error_m: 5.0, extra_weights: Vec::new() },
            FrontObservation { at: pt(1.0, 1.0), offsets_m: vec![1.0; 20], error_m: 0.0, extra_weights: Vec::new() },
        ];
        assert_eq!(assimilate_fronts(&mut p, &mut [], &bad, 2000.0), 0);
        assert_eq!(p, p0);
    }

    #[test]
    fn a_lattice_node_far_from_the_observation_is_not_touched() {
        let mut p = MemberParameters::draw(&ParameterPrior::default(), 20_000.0, 5, 64);
        let p0 = p.clone();
        let at = pt(2000.0, 2000.0);
        let offs: Vec<f64> = (0..64).map(|m| 50.0 * p.ln_ros_factor(m, at)).collect();
        assert_eq!(
            assimilate_fronts(
                &mut p,
                &mut [],
                &[FrontObservation { at, offsets_m: offs, error_m: 2.0, extra_weights: Vec::new() }],
                2000.0
            ),
            1
        );
        let far = p.layout.nodes() - 1; // the corner (20 km, 20 km), 25 km away
        let near = 2 * p.layout.nx + 2; // the node at (2 km, 2 km)
        for m in 0..64 {
            assert_eq!(p.states[m][FIRST_NODE + far], p0.states[m][FIRST_NODE + far]);
        }
        assert!((0..64).any(|m| p.states[m][FIRST_NODE + near] != p0.states[m][FIRST_NODE + near]));
    }
}
