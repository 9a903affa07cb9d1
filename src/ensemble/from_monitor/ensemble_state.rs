//! The `ensemble` object of a `monitor --estimator ensemble` run's `state.json`, read back and
//! checked ([`AssimilatedStart`]): the members' rings and parameters, the prior they relax
//! toward, and the loop's shift log.

use super::{ring_of, AssimilatedStart, MAX_T_MIN};
use crate::limits::{fmt, MAX_ANGLE_DEG, MAX_LEARNED_LN_FACTOR, MAX_LEARNED_MOISTURE_MODELS, MAX_WIND_M_PER_S};
use serde_json::Value;

/// A member's `moisture_factors`: `[dead, live]` (one pair) or `[[dead, live], ...]` (one per
/// fuel model), each factor finite in (0, 100].
pub(super) fn moisture_pairs_of(v: &Value) -> Option<Vec<(f64, f64)>> {
    let pair = |p: &Value| -> Option<(f64, f64)> {
        let a = p.as_array().filter(|a| a.len() == 2)?;
        let (d, l) = (a[0].as_f64()?, a[1].as_f64()?);
        [d, l].iter().all(|v| v.is_finite() && *v > 0.0 && *v <= 100.0).then_some((d, l))
    };
    let a = v.as_array()?;
    if a.first().is_some_and(Value::is_array) {
        (a.len() <= MAX_LEARNED_MOISTURE_MODELS).then(|| a.iter().map(pair).collect::<Option<Vec<_>>>())?
    } else {
        pair(v).map(|p| vec![p])
    }
}

/// Most (mapped, burned) pairs a member's `fuel_models` may hold (one per standard model).
const MAX_FUEL_CHOICES: usize = 64;

/// A member's `fuel_models`: `[[mapped, burned], ...]`, each burned code the mapped one's
/// neighbour (`ensemble::fuel_swap::is_choice`).
fn fuel_choices_of(v: &Value) -> Option<Vec<(u16, u16)>> {
    let a = v.as_array().filter(|a| a.len() <= MAX_FUEL_CHOICES)?;
    let code = |x: &Value| x.as_u64().filter(|&c| c <= u16::MAX as u64).map(|c| c as u16);
    a.iter()
        .map(|p| {
            let p = p.as_array().filter(|p| p.len() == 2)?;
            let (from, to) = (code(&p[0])?, code(&p[1])?);
            (from != to && crate::ensemble::fuel_swap::is_choice(from, to)).then_some((from, to))
        })
        .collect()
}

/// `ensemble.fuel_choice_orders`: `[[code, [choice, ...]], ...]`, each code's choices itself
/// and its neighbours, each once (`ensemble::fuel_swap::is_choice`).
fn fuel_orders_of(v: &Value) -> Option<(Vec<u16>, Vec<Vec<u16>>)> {
    let a = v.as_array().filter(|a| !a.is_empty() && a.len() <= MAX_FUEL_CHOICES)?;
    let code = |x: &Value| x.as_u64().filter(|&c| c <= u16::MAX as u64).map(|c| c as u16);
    let mut codes = Vec::with_capacity(a.len());
    let mut orders = Vec::with_capacity(a.len());
    for item in a {
        let item = item.as_array().filter(|p| p.len() == 2)?;
        let c = code(&item[0]).filter(|c| !codes.contains(c))?;
        let order: Vec<u16> =
            item[1].as_array().filter(|o| (2..=8).contains(&o.len()))?.iter().map(code).collect::<Option<_>>()?;
        let mut sorted = order.clone();
        sorted.sort_unstable();
        sorted.dedup();
        let fits = sorted.len() == order.len()
            && order.contains(&c)
            && order.iter().all(|&o| o == c || crate::ensemble::fuel_swap::is_choice(c, o));
        if !fits {
            return None;
        }
        codes.push(c);
        orders.push(order);
    }
    Some((codes, orders))
}

/// A member's `fuel_latents`: one finite value per learned model, within the values' bound.
fn fuel_latents_of(v: &Value, models: usize) -> Option<Vec<f64>> {
    let bound = crate::ensemble::fuel_swap::LatentChoices::LIMIT;
    let a = v.as_array().filter(|a| a.len() == models)?;
    a.iter().map(|x| x.as_f64().filter(|z| z.is_finite() && z.abs() <= bound)).collect()
}

/// The optional `ensemble` key: `{lattice: {nx, ny, spacing_m, local, channels}, members:
/// [{ring, parameters}, …]}` (`channels`, 2 or 3 values per node, since the speed lattice; the
/// parameters' length must agree with it).
pub(super) fn ensemble_of(v: Option<&Value>, g: f64, problems: &mut Vec<String>) -> Option<AssimilatedStart> {
    use crate::assimilation::parameters::{LatticeLayout, MemberParameters};
    let v = v?;
    let lat = &v["lattice"];
    let dim = |k: &str| lat[k].as_u64().filter(|&n| (2..=128).contains(&n)).map(|n| n as usize);
    let (Some(nx), Some(ny), Some(spacing_m), Some(local)) =
        (dim("nx"), dim("ny"), lat["spacing_m"].as_f64(), lat["local"].as_bool())
    else {
        problems.push("ensemble.lattice: expected {nx, ny (2..=128), spacing_m, local}".into());
        return None;
    };
    let Some(items) = v["members"].as_array().filter(|a| a.len() >= 2 && a.len() <= crate::limits::MAX_MEMBERS) else {
        problems.push(format!("ensemble.members: expected an array of 2 to {} members", crate::limits::MAX_MEMBERS));
        return None;
    };
    let mut rings = Vec::with_capacity(items.len());
    let mut states = Vec::with_capacity(items.len());
    let mut moisture = Vec::new();
    let mut members_with_moisture = 0;
    let mut pairs_per_member = None;
    let mut fuel_choices: Vec<Vec<(u16, u16)>> = Vec::new();
    let orders = match v.get("fuel_choice_orders") {
        None => None,
        Some(o) => match fuel_orders_of(o) {
            Some(o) => Some(o),
            None => {
                problems.push(format!(
                    "ensemble.fuel_choice_orders: expected [[code, [choice, ...]], ...] (at most {MAX_FUEL_CHOICES}), each \
                     code's choices itself and its neighbours in its type, each once"
                ));
                return None;
            }
        },
    };
    let mut latents: Vec<Vec<f64>> = Vec::new();
    for (m, item) in items.iter().enumerate() {
        if let Some(f) = item.get("fuel_latents") {
            let models = orders.as_ref().map_or(0, |(c, _)| c.len());
            match fuel_latents_of(f, models).filter(|_| models > 0) {
                Some(z) => latents.push(z),
                None => {
                    problems.push(format!(
                        "ensemble.members[{m}].fuel_latents: expected one number within ±{:.2} per model of \
                         ensemble.fuel_choice_orders ({models})",
                        crate::ensemble::fuel_swap::LatentChoices::LIMIT
                    ));
                    return None;
                }
            }
        }
        if let Some(f) = item.get("fuel_models") {
            match fuel_choices_of(f) {
                Some(c) => fuel_choices.push(c),
                None => {
                    problems.push(format!(
                        "ensemble.members[{m}].fuel_models: expected [[mapped, burned], ...], fuel codes where the \
                         member burns a standard model as a neighbour in its type (at most {MAX_FUEL_CHOICES})"
                    ));
                    return None;
                }
            }
        }
        if let Some(f) = item.get("moisture_factors") {
            match moisture_pairs_of(f).filter(|p| pairs_per_member.is_none_or(|n| n == p.len())) {
                Some(pairs) => {
                    pairs_per_member = Some(pairs.len());
                    members_with_moisture += 1;
                    moisture.extend(pairs);
                }
                None => {
                    problems.push(format!(
                        "ensemble.members[{m}].moisture_factors: expected [dead, live], two numbers in (0, 100], or \
                         one such pair per fuel model ([[dead, live], ...], at most {MAX_LEARNED_MOISTURE_MODELS}), as many \
                         for every member"
                    ));
                    return None;
                }
            }
        }
        rings.push(ring_of(item.get("ring"), &format!("ensemble.members[{m}].ring"), g, problems)?);
        let st: Option<Vec<f64>> =
            item["parameters"].as_array().and_then(|a| a.iter().map(Value::as_f64).collect::<Option<Vec<f64>>>());
        let Some(st) = st else {
            problems.push(format!("ensemble.members[{m}].parameters: expected an array of numbers"));
            return None;
        };
        states.push(st);
    }
    let prior = prior_of(v.get("prior"), problems)?;
    let shifts = shifts_of(v.get("shifts"), problems)?;
    if !fuel_choices.is_empty() && fuel_choices.len() != items.len() {
        problems.push("ensemble.members[].fuel_models: given for some members only (all or none)".into());
        return None;
    }
    let fuel_choices = (!fuel_choices.is_empty()).then_some(fuel_choices);
    let fuel_latents = match (orders, latents.len()) {
        (_, 0) => None,
        (Some((codes, orders)), n) if n == items.len() && fuel_choices.is_some() => {
            Some(super::CarriedLatents { codes, orders, z: latents })
        }
        _ => {
            problems.push(
                "ensemble.members[].fuel_latents: given for some members only, or without ensemble.members[].fuel_models \
                 (all or none, with the choices they make)"
                    .into(),
            );
            return None;
        }
    };
    if members_with_moisture != 0 && members_with_moisture != items.len() {
        problems.push("ensemble.members[].moisture_factors: given for some members only (all or none)".into());
        return None;
    }
    let moisture_factors = (!moisture.is_empty()).then_some(moisture);
    let moisture_pairs_per_member = pairs_per_member.unwrap_or(1);
    match MemberParameters::from_parts(LatticeLayout { nx, ny, spacing_m }, local, states) {
        Some(parameters) if lat.get("channels").is_some_and(|c| c.as_u64() != Some(parameters.channels() as u64)) => {
            problems.push(format!(
                "ensemble.lattice.channels: expected {} (what the members' parameters hold)",
                parameters.channels()
            ));
            None
        }
        Some(parameters) => {
            if let Some(problem) = out_of_range_parameter(&parameters) {
                problems.push(problem);
                return None;
            }
            Some(AssimilatedStart {
                rings,
                parameters,
                prior,
                moisture_factors,
                moisture_pairs_per_member,
                fuel_choices,
                fuel_latents,
                shifts,
            })
        }
        None => {
            problems
                .push("ensemble.members[].parameters: do not fit the lattice (3 + 2·nx·ny or 3 + 3·nx·ny finite numbers each, all members alike)".into());
            None
        }
    }
}

/// The first member's component beyond what a learned state can hold (a log factor within
/// ±[`MAX_LEARNED_LN_FACTOR`], a wind-speed offset within ±[`MAX_WIND_M_PER_S`] m/s, an angle
/// within ±[`MAX_ANGLE_DEG`]°), as a problem naming it: a member stepped with e^(10¹⁹) would
/// leave its front nowhere.
fn out_of_range_parameter(parameters: &crate::assimilation::parameters::MemberParameters) -> Option<String> {
    use crate::assimilation::parameters::ComponentKind;
    for (m, s) in parameters.states.iter().enumerate() {
        for (d, &v) in s.iter().enumerate() {
            let (most, what) = match parameters.component_kind(d) {
                ComponentKind::LnFactor => (MAX_LEARNED_LN_FACTOR, "a log factor"),
                ComponentKind::SpeedOffset => (MAX_WIND_M_PER_S, "a wind-speed offset, m/s"),
                ComponentKind::Angle => (MAX_ANGLE_DEG.to_radians(), "an angle, rad"),
            };
            if v.abs() > most {
                return Some(format!(
                    "ensemble.members[{m}].parameters[{d}]: expected {what} within ±{}, got {}",
                    fmt(most),
                    fmt(v)
                ));
            }
        }
    }
    None
}

/// Most shifts read back (a loop logs one per measurement at most; a week of three UAVs' minutes
/// is far below this).
const MAX_SHIFTS: usize = 1_000_000;

/// The optional `ensemble.shifts`: `[{channel: "ros"|"direction"|"speed", t_min, jump}, …]` (absent in
/// a state written before the log was kept: `Some(None)`; a bad entry: `None`, with a problem).
#[allow(clippy::option_option)]
fn shifts_of(v: Option<&Value>, problems: &mut Vec<String>) -> Option<Option<Vec<crate::assimilation::turns::Shift>>> {
    use crate::assimilation::turns::{Shift, ShiftChannel};
    let Some(v) = v.filter(|v| !v.is_null()) else { return Some(None) };
    let entry = |e: &Value| {
        let channel = e["channel"].as_str().and_then(ShiftChannel::parse)?;
        let t_min = e["t_min"].as_f64().filter(|t| t.is_finite() && (0.0..=MAX_T_MIN).contains(t))?;
        // an innovation: a wrapped angle, a wind speed, a log factor (their spread sizes a redraw)
        let most = match channel {
            ShiftChannel::Direction => 180.0,
            ShiftChannel::Speed => MAX_WIND_M_PER_S,
            ShiftChannel::Ros => MAX_LEARNED_LN_FACTOR,
        };
        let jump = e["jump"].as_f64().filter(|j| j.is_finite() && j.abs() <= most)?;
        Some(Shift { channel, t_min, jump })
    };
    let got =
        v.as_array().filter(|a| a.len() <= MAX_SHIFTS).and_then(|a| a.iter().map(entry).collect::<Option<Vec<_>>>());
    if got.is_none() {
        problems.push(format!(
            "ensemble.shifts: expected an array of at most {MAX_SHIFTS} {{\"channel\": \"ros\", \"direction\" or \"speed\", \"t_min\": a number in [0, {}], \"jump\": within ±180 (direction, °), ±100 (speed, m/s) or ±20 (ros, ln)}}",
            fmt(MAX_T_MIN)
        ));
        return None;
    }
    Some(got)
}

/// The optional `ensemble.prior` (a run before it was written: the monitor's default prior, the
/// only one it has used).
fn prior_of(v: Option<&Value>, problems: &mut Vec<String>) -> Option<crate::assimilation::parameters::ParameterPrior> {
    use crate::assimilation::parameters::ParameterPrior;
    let Some(v) = v.filter(|v| !v.is_null()) else { return Some(ParameterPrior::default()) };
    let num = |k: &str, lo: f64, hi: f64| v[k].as_f64().filter(|x| x.is_finite() && (lo..=hi).contains(x));
    let keys = [
        ("ros_log_std", 0.0, 3.0),
        ("wind_speed_std_m_per_s", 0.0, 50.0),
        ("wind_dir_std_deg", 0.0, 180.0),
        ("local_log_std", 0.0, 3.0),
        ("local_dir_std_deg", 0.0, 180.0),
        ("lattice_m", 1.0, 1e6),
        ("correlation_m", 1.0, 1e6),
    ];
    let got: Vec<Option<f64>> = keys.iter().map(|&(k, lo, hi)| num(k, lo, hi)).collect();
    if let Some(i) = got.iter().position(Option::is_none) {
        let (k, lo, hi) = keys[i];
        problems.push(format!("ensemble.prior.{k}: expected a number in [{lo}, {hi}]"));
        return None;
    }
    let g: Vec<f64> = got.into_iter().flatten().collect();
    // written since the speed lattice exists; a state before it has no speed lattice
    let local_speed_log_std = match v.get("local_speed_log_std").filter(|x| !x.is_null()) {
        None => 0.0,
        Some(x) => match x.as_f64().filter(|x| x.is_finite() && (0.0..=3.0).contains(x)) {
            Some(x) => x,
            None => {
                problems.push("ensemble.prior.local_speed_log_std: expected a number in [0, 3]".into());
                return None;
            }
        },
    };
    Some(ParameterPrior {
        local_speed_log_std,
        ros_log_std: g[0],
        wind_speed_std_m_per_s: g[1],
        wind_dir_std_deg: g[2],
        local_log_std: g[3],
        local_dir_std_deg: g[4],
        lattice_m: g[5],
        correlation_m: g[6],
    })
}
