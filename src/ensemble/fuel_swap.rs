//! Fuel-map error in a forecast ensemble: each member may burn a fuel model of the landscape as
//! one of its neighbours in the same fuel type (`forecast --landscape --fuel-swap P`).
//!
//! A fuel map is a classification, and its errors are mostly between neighbouring models of
//! one type: a GR2 that is really a GR1 or a GR3, an SH5 that is an SH4 or an SH6. Moistures
//! and the wind are perturbed continuously; the fuel model is a discrete choice, one per member
//! and fuel model: with probability P each standard burnable model of the landscape burns, in
//! that member, as the model numbered one below or one above it in its type (each of the two
//! alike; the one there is at either end). A plain forecast's member keeps its choice for the
//! run; where fronts are seen or observed ([`LatentChoices`]) the members learn them. The
//! neighbours are the standard numbering's, which orders each type by load: Anderson's grass
//! 1–3, shrub 4–7, timber 8–10 and slash 11–13, and Scott & Burgan's GR1–9, GS1–4, SH1–9, TU1–5,
//! TL1–9 and SB1–4.
//!
//! The fuel bed changes, and with it the wind adjustment factor of an open cell (the unsheltered
//! WAF of the bed's depth); a swapped cell keeps its place's moistures (the mapped model's
//! ratios and moisture group), slope and canopy (a sheltered cell's WAF, a fixed `--waf`).
//! Custom fuel models are neither swapped nor swapped to, and non-burnable cells stay so.
//!
//! Draws are keyed by (seed, member, fuel code), so a member's choice for one model does not
//! depend on which other models the landscape has, and both backends read the same table.

use crate::ensemble::kernel::land::LandscapeLayers;
use crate::ensemble::rng::{streams, CounterRng};

/// The standard fuel types as ranges of model numbers, each ordered by load.
const TYPES: [(u16, u16); 10] =
    [(1, 3), (4, 7), (8, 10), (11, 13), (101, 109), (121, 124), (141, 149), (161, 165), (181, 189), (201, 204)];

/// The models a standard burnable `code` may be swapped for (one or two; none for a code that
/// is not a standard burnable model).
pub fn neighbours(code: u16) -> Vec<u16> {
    match TYPES.iter().find(|(lo, hi)| (*lo..=*hi).contains(&code)) {
        Some(&(lo, hi)) => {
            [code.checked_sub(1).filter(|&c| c >= lo), (code < hi).then_some(code + 1)].into_iter().flatten().collect()
        }
        None => Vec::new(),
    }
}

/// The model member `member` burns where the map says `code`: `code` itself, or with
/// `probability` one of its neighbours (not one of `custom_codes`).
pub fn member_model(seed: u64, member: u64, code: u16, probability: f64, custom_codes: &[u16]) -> u16 {
    if !(probability > 0.0) {
        return code;
    }
    let options = swap_options(code, custom_codes);
    if options.is_empty() {
        return code;
    }
    let r = CounterRng::new(seed, member, streams::FUEL_SWAP);
    if r.uniform_at(2 * code as u64) >= probability {
        return code;
    }
    let pick = (r.uniform_at(2 * code as u64 + 1) * options.len() as f64) as usize;
    options[pick.min(options.len() - 1)]
}

/// The models `code` may burn as in a member: its [`neighbours`], neither it nor they one of
/// `custom_codes` (none for a custom code).
pub fn swap_options(code: u16, custom_codes: &[u16]) -> Vec<u16> {
    if custom_codes.contains(&code) {
        return Vec::new();
    }
    neighbours(code).into_iter().filter(|c| !custom_codes.contains(c)).collect()
}

/// Every model a member may burn in place of one of `codes` (a map's) at swap `probability`:
/// their [`swap_options`], sorted, none without swaps. What conditioned dead moistures must
/// hold a set of initial moistures for.
pub fn swap_targets(codes: &[u16], probability: f64, custom_codes: &[u16]) -> Vec<u16> {
    if !(probability > 0.0) {
        return Vec::new();
    }
    let mut present = vec![false; 1 << 16];
    let mut out = Vec::new();
    for &c in codes {
        if !std::mem::replace(&mut present[c as usize], true) {
            out.extend(swap_options(c, custom_codes));
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The standard deviation of a fuel choice's latent value (a standard logistic's, π/√3).
pub const LATENT_SD: f64 = std::f64::consts::PI / 1.732_050_807_568_877_2;

/// Members learn their fuel choices (`monitor --fuel-swap`, `forecast --fuel-swap --observe`):
/// each member's choice for a model is a continuous latent value z that the filter updates from
/// the seen or observed fronts with the moisture factors, and the choice is the interval z
/// falls in. z is logistic (u = 1 /
/// (1 + e^−z) uniform; both ways exact in closed form); u's unit interval is cut, in the order
/// `order` lists the code and its [`swap_options`], into one interval per model: 1 − `probability`
/// wide for the code itself, `probability` shared alike by its options. So z drawn from the
/// prior chooses as [`member_model`] draws, and an `order` from the slowest model to the
/// fastest makes the choice monotone in z: a faster truth than the members' raises every
/// member's z (an order by number, [`order_by_number`], would not be: SH5 outruns both SH4
/// and SH6). An empty `order` chooses the code itself.
pub fn choice_of_latent(code: u16, latent: f64, probability: f64, order: &[u16]) -> u16 {
    let u = 1.0 / (1.0 + (-latent).exp());
    let mut upper = 0.0;
    for &c in order {
        upper += interval_width(code, c, probability, order.len());
        if u < upper {
            return c;
        }
    }
    order.last().copied().unwrap_or(code)
}

/// The latent value of member `member`'s choice `chosen` for `code` (see
/// [`choice_of_latent`]): drawn from (seed, member, code) within the choice's interval of u,
/// away from its ends by 0.1 % of its width, so it makes that choice again.
pub fn latent_of_choice(seed: u64, member: u64, code: u16, chosen: u16, probability: f64, order: &[u16]) -> f64 {
    let (mut a, mut b) = (0.0, 1.0);
    let mut lower = 0.0;
    for &c in order {
        let w = interval_width(code, c, probability, order.len());
        if c == chosen {
            (a, b) = (lower, lower + w);
            break;
        }
        lower += w;
    }
    let v = CounterRng::new(seed, member, streams::FUEL_LATENT).uniform_at(code as u64);
    let u = (a + (b - a) * (0.001 + 0.998 * v)).clamp(1e-12, 1.0 - 1e-12);
    (u / (1.0 - u)).ln()
}

/// `code` and its `options` by number: the latent's order where nothing says which is faster.
pub fn order_by_number(code: u16, options: &[u16]) -> Vec<u16> {
    let mut order: Vec<u16> = options.iter().copied().chain([code]).collect();
    order.sort_unstable();
    order.dedup();
    order
}

/// The width of `choice`'s interval of u for `code` among `models` (the code and its options).
fn interval_width(code: u16, choice: u16, probability: f64, models: usize) -> f64 {
    let p = if probability > 0.0 { probability.min(1.0) } else { 0.0 };
    match (choice == code, models > 1) {
        (true, true) => 1.0 - p,
        (true, false) => 1.0,
        (false, _) => p / (models - 1).max(1) as f64,
    }
}

/// The members' fuel choices as latent values ([`choice_of_latent`]), which the fronts seen
/// (by a loop's UAVs) or observed (`forecast --observe`) update with the moisture factors: the
/// members whose choice runs as the truth does pull the others' values their way, and where a
/// value crosses into another interval its member burns another model. One value per member
/// and swappable fuel model of the map.
#[derive(Debug, Clone)]
pub struct LatentChoices {
    /// The map's swappable fuel codes, and each one's choices (itself and the models it may
    /// burn as) from the slowest to the fastest.
    pub codes: Vec<u16>,
    pub orders: Vec<Vec<u16>>,
    pub probability: f64,
    /// Member × code.
    pub z: Vec<Vec<f64>>,
}

impl LatentChoices {
    /// The values' bound, 3 σ (u within 0.5 % of 0 or 1), as the moisture factors'.
    pub const LIMIT: f64 = 3.0 * LATENT_SD;

    /// The latent values of the `members` members' choices in `bed_rows` (of `layers`, drawn
    /// at `probability` from `seed`), None without swaps or without a model to swap. Each
    /// code's choices are ordered by `rate` (m/min, e.g. [`reference_rate_m_per_min`]; equal
    /// rates keep the numbering's order): an order, not a prediction.
    pub fn new(
        layers: &LandscapeLayers,
        bed_rows: &[u32],
        members: usize,
        seed: u64,
        probability: f64,
        custom_codes: &[u16],
        rate: &dyn Fn(u16) -> f64,
    ) -> Option<Self> {
        if bed_rows.is_empty() || !(probability > 0.0) {
            return None;
        }
        let mut codes: Vec<u16> = Vec::new();
        for (r, &c) in layers.fuel_codes.iter().enumerate() {
            if !layers.swap_rows.contains(&(r as u32))
                && !codes.contains(&c)
                && !swap_options(c, custom_codes).is_empty()
            {
                codes.push(c);
            }
        }
        if codes.is_empty() {
            return None;
        }
        let orders: Vec<Vec<u16>> = codes
            .iter()
            .map(|&c| {
                let mut order = order_by_number(c, &swap_options(c, custom_codes));
                order.sort_by(|&a, &b| rate(a).total_cmp(&rate(b)));
                order
            })
            .collect();
        let z = choices_of(layers, bed_rows, members)
            .iter()
            .enumerate()
            .map(|(m, pairs)| {
                codes
                    .iter()
                    .zip(&orders)
                    .map(|(&c, o)| {
                        let chosen = pairs.iter().find(|(from, _)| *from == c).map_or(c, |&(_, to)| to);
                        latent_of_choice(seed, m as u64, c, chosen, probability, o)
                    })
                    .collect()
            })
            .collect();
        Some(Self { codes, orders, probability, z })
    }

    /// [`LatentChoices::new`] with each code's choices ordered by [`reference_rate_m_per_min`]
    /// at `moisture` and a 20-ft wind of `wind_20ft_m_s` (the loop's and the forecast's rule:
    /// the moisture forecast and the forecast wind at the start); `custom` models are neither
    /// swapped nor swapped to.
    #[allow(clippy::too_many_arguments)]
    pub fn ordered_by_rate(
        layers: &LandscapeLayers,
        bed_rows: &[u32],
        members: usize,
        seed: u64,
        probability: f64,
        custom: &[crate::behave::fuel_models::FuelModel],
        moisture: &crate::behave::surface::FuelMoisture,
        wind_20ft_m_s: f64,
    ) -> Option<Self> {
        let custom_codes: Vec<u16> = custom.iter().map(|m| m.number).collect();
        let rate = |code| reference_rate_m_per_min(code, moisture, wind_20ft_m_s);
        Self::new(layers, bed_rows, members, seed, probability, &custom_codes, &rate)
    }

    /// Take a loop's values and orders (`codes`' `orders`, member × code `z`, as a state carries
    /// them) in place of these, where they are of the same models with the same choices and
    /// members; returns whether they were taken (otherwise these stay).
    pub fn take_carried(&mut self, codes: &[u16], orders: &[Vec<u16>], z: &[Vec<f64>]) -> bool {
        let as_set = |o: &[u16]| {
            let mut s = o.to_vec();
            s.sort_unstable();
            s
        };
        // for each of these codes, its place in the carried ones
        let at: Option<Vec<usize>> = self
            .codes
            .iter()
            .zip(&self.orders)
            .map(|(c, o)| {
                let k = codes.iter().position(|x| x == c)?;
                (orders.get(k).map(|q| as_set(q)) == Some(as_set(o))).then_some(k)
            })
            .collect();
        let Some(at) = at.filter(|a| a.len() == codes.len()) else { return false };
        if z.len() != self.z.len() || z.iter().any(|zm| zm.len() != codes.len() || zm.iter().any(|v| !v.is_finite())) {
            return false;
        }
        self.orders = at.iter().map(|&k| orders[k].clone()).collect();
        self.z = z.iter().map(|zm| at.iter().map(|&k| zm[k]).collect()).collect();
        self.clamp();
        true
    }

    /// Each member's (mapped, burned) choices where it burns a model as another, as
    /// [`choices_of`] gives them.
    pub fn choices(&self) -> Vec<Vec<(u16, u16)>> {
        self.z
            .iter()
            .map(|zm| {
                let mut pairs: Vec<(u16, u16)> = self
                    .codes
                    .iter()
                    .zip(&self.orders)
                    .zip(zm)
                    .filter_map(|((&c, o), &z)| {
                        let b = choice_of_latent(c, z, self.probability, o);
                        (b != c).then_some((c, b))
                    })
                    .collect();
                pairs.sort_unstable();
                pairs
            })
            .collect()
    }

    /// For each code, the share of the members that burn it as each of its choices, slowest
    /// first.
    pub fn shares(&self) -> Vec<(u16, Vec<(u16, f64)>)> {
        let n = self.z.len().max(1) as f64;
        let on = |k: usize, c: u16, o: &[u16], b: u16| {
            self.z.iter().filter(|zm| choice_of_latent(c, zm[k], self.probability, o) == b).count() as f64 / n
        };
        (self.codes.iter().zip(&self.orders).enumerate())
            .map(|(k, (&c, o))| (c, o.iter().map(|&b| (b, on(k, c, o, b))).collect()))
            .collect()
    }

    /// The localisation of each code's value for a look whose probes lie on `under` (the mapped
    /// code under each): the share of them on that code. A model's choice is independent of
    /// another's in the prior, so the members' covariance between one model's value and an
    /// offset seen over another is sampling noise.
    pub fn weights(&self, under: &[u16]) -> Vec<f64> {
        let k = under.len().max(1) as f64;
        self.codes.iter().map(|c| under.iter().filter(|u| *u == c).count() as f64 / k).collect()
    }

    /// The values from an update's extra globals (each member's `extra[m][offset..]`), within
    /// [`Self::LIMIT`].
    pub fn set_from(&mut self, extra: &[Vec<f64>], offset: usize) {
        for (z, e) in self.z.iter_mut().zip(extra) {
            for (v, x) in z.iter_mut().zip(e.iter().skip(offset)) {
                *v = *x;
            }
        }
        self.clamp();
    }

    /// Every value within [`Self::LIMIT`].
    pub fn clamp(&mut self) {
        self.z.iter_mut().flatten().for_each(|v| *v = v.clamp(-Self::LIMIT, Self::LIMIT));
    }

    /// The kernel's bed rows (of `layers`, as [`bed_rows`] makes them) from the values, where
    /// they changed; returns how many (member, fuel model) choices changed.
    pub fn apply(&self, layers: &LandscapeLayers, bed_rows: &mut Vec<u32>) -> usize {
        let choices = self.choices();
        let rows = bed_rows_of_choices(layers, &choices);
        if rows.len() != bed_rows.len() || rows == *bed_rows {
            return 0;
        }
        let before = choices_of(layers, bed_rows, choices.len());
        let burned = |pairs: &[(u16, u16)], c: u16| pairs.iter().find(|p| p.0 == c).map_or(c, |p| p.1);
        let changed = (choices.iter().zip(&before))
            .map(|(now, was)| self.codes.iter().filter(|&&c| burned(now, c) != burned(was, c)).count())
            .sum();
        *bed_rows = rows;
        changed
    }
}

/// The head fire's rate of standard fuel model `code` on flat ground at `moisture`, in the open
/// at a 20-ft wind of `wind_20ft_m_s` (its unsheltered WAF), m/min; 0 for a code that is not a
/// standard burnable model, no wind for one that is not finite. What orders a model's choices.
pub fn reference_rate_m_per_min(code: u16, moisture: &crate::behave::surface::FuelMoisture, wind_20ft_m_s: f64) -> f64 {
    use crate::behave::fuel_models::{lookup, Fuel};
    use crate::behave::surface::{SiteInputs, SurfaceFuelbed, SurfaceOptions};
    let Some(Fuel::Burnable(model)) = lookup(&code.to_string()) else { return 0.0 };
    let u = if wind_20ft_m_s.is_finite() { wind_20ft_m_s.max(0.0) } else { 0.0 };
    let waf = crate::behave::waf::unsheltered(model.depth_ft.max(0.01));
    let site = SiteInputs { wind_midflame_m_per_s: u * waf, wind_from_deg: 0.0, slope_pct: 0.0, aspect_deg: 0.0 };
    SurfaceFuelbed::new(&model, moisture).spread(&site, &SurfaceOptions::default()).ros_head_m_per_min
}

/// The fuel codes the layers need beside their own so that every swap has a row: the
/// neighbours of each of their codes, less those they hold and `custom_codes`.
pub fn missing_codes(layers_codes: &[u16], custom_codes: &[u16]) -> Vec<u16> {
    let mut out: Vec<u16> = layers_codes
        .iter()
        .filter(|c| !custom_codes.contains(c))
        .flat_map(|&c| neighbours(c))
        .filter(|c| !layers_codes.contains(c) && !custom_codes.contains(c))
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// The kernel's table of bed rows: for member m and fuel-table row r, entry `m × rows + r` is
/// the row whose fuel bed the member burns in r's cells (r itself unless swapped). The layers
/// must hold a row for every neighbour ([`LandscapeLayers::with_fuel_swaps`] of
/// [`missing_codes`]); a neighbour without one is not swapped to.
pub fn bed_rows(
    layers: &LandscapeLayers,
    seed: u64,
    members: usize,
    probability: f64,
    custom_codes: &[u16],
) -> Vec<u32> {
    let codes = &layers.fuel_codes;
    let rows = codes.len();
    // each code's model row: its first (site rows and model 10's crown row come after)
    let row_of = |code: u16| codes.iter().position(|&c| c == code);
    let mut out = Vec::with_capacity(members * rows);
    for m in 0..members as u64 {
        for (r, &code) in codes.iter().enumerate() {
            // (the rows added for the neighbours hold no cells: nothing to choose there)
            if layers.swap_rows.contains(&(r as u32)) {
                out.push(r as u32);
                continue;
            }
            let chosen = member_model(seed, m, code, probability, custom_codes);
            out.push(if chosen == code { r } else { row_of(chosen).unwrap_or(r) } as u32);
        }
    }
    out
}

/// Each member's fuel choices in `bed_rows` (of `layers`, member-major): the (mapped, burned)
/// codes of every model it burns as another, in code order (empty: none). What a loop's state
/// keeps, so that a continuation burns what the members burned, whatever draws it would make.
pub fn choices_of(layers: &LandscapeLayers, bed_rows: &[u32], members: usize) -> Vec<Vec<(u16, u16)>> {
    let (codes, rows) = (&layers.fuel_codes, layers.fuel_codes.len());
    (0..members)
        .map(|m| {
            let mut pairs: Vec<(u16, u16)> = (0..rows)
                .filter(|&r| !layers.swap_rows.contains(&(r as u32)))
                .filter_map(|r| {
                    let b = *bed_rows.get(m * rows + r)? as usize;
                    let (from, to) = (codes[r], *codes.get(b)?);
                    (from != to).then_some((from, to))
                })
                .collect();
            pairs.sort_unstable();
            pairs.dedup();
            pairs
        })
        .collect()
}

/// The bed rows (as [`bed_rows`] makes them) of members whose choices are `choices` (as
/// [`choices_of`] gives them): a code not in a member's list burns as itself, one whose
/// neighbour has no row too.
pub fn bed_rows_of_choices(layers: &LandscapeLayers, choices: &[Vec<(u16, u16)>]) -> Vec<u32> {
    let codes = &layers.fuel_codes;
    let row_of = |code: u16| codes.iter().position(|&c| c == code);
    let mut out = Vec::with_capacity(choices.len() * codes.len());
    for member in choices {
        for (r, &code) in codes.iter().enumerate() {
            let burned = member
                .iter()
                .find(|(from, _)| *from == code && !layers.swap_rows.contains(&(r as u32)))
                .map(|&(_, to)| to);
            out.push(burned.and_then(row_of).unwrap_or(r) as u32);
        }
    }
    out
}

/// Whether `burned` is a choice a member may make where the map says `code`: itself or one of
/// its [`neighbours`].
pub fn is_choice(code: u16, burned: u16) -> bool {
    code == burned || neighbours(code).contains(&burned)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The models conditioning must hold sets for: every neighbour of the map's codes, none
    /// without swaps, none that is custom.
    #[test]
    fn swap_targets_are_the_neighbours_of_the_maps_codes() {
        assert_eq!(swap_targets(&[102, 102, 145, 99], 0.5, &[]), vec![101, 103, 144, 146]);
        assert_eq!(swap_targets(&[102, 145], 0.0, &[]), Vec::<u16>::new());
        assert_eq!(swap_targets(&[102, 145], 0.5, &[103]), vec![101, 144, 146]);
    }

    /// A state's values and orders are taken, realigned to these codes, only where they are of
    /// the same models, choices and members.
    #[test]
    fn carried_latents_are_taken_only_for_the_same_models_and_choices() {
        let fresh = LatentChoices {
            codes: vec![102, 145],
            orders: vec![vec![101, 102, 103], vec![144, 145, 146]],
            probability: 0.5,
            z: vec![vec![0.1, 0.2], vec![0.3, 0.4]],
        };
        let mut l = fresh.clone();
        let orders = [vec![146, 145, 144], vec![103, 102, 101]];
        assert!(l.take_carried(&[145, 102], &orders, &[vec![1.0, 2.0], vec![3.0, 99.0]]));
        assert_eq!(l.orders, vec![vec![103, 102, 101], vec![146, 145, 144]]);
        assert_eq!(l.z, vec![vec![2.0, 1.0], vec![LatentChoices::LIMIT, 3.0]], "realigned and bounded");
        let z = [vec![1.0, 2.0], vec![3.0, 4.0]];
        for (codes, orders, z) in [
            (vec![145, 101], orders.to_vec(), z.to_vec()),
            (vec![145, 102], vec![vec![146, 145], vec![103, 102, 101]], z.to_vec()),
            (vec![145, 102], orders.to_vec(), z[..1].to_vec()),
            (vec![145, 102], orders.to_vec(), vec![vec![1.0, f64::NAN], vec![3.0, 4.0]]),
            (vec![145], orders[..1].to_vec(), vec![vec![1.0], vec![3.0]]),
        ] {
            let mut l = fresh.clone();
            assert!(!l.take_carried(&codes, &orders, &z), "{codes:?} {orders:?} {z:?}");
            assert_eq!((l.orders, l.z), (fresh.orders.clone(), fresh.z.clone()));
        }
    }

    #[test]
    fn neighbours_stay_in_their_type() {
        assert_eq!(neighbours(102), vec![101, 103]);
        assert_eq!(neighbours(101), vec![102]);
        assert_eq!(neighbours(109), vec![108]);
        assert_eq!(neighbours(121), vec![122]);
        assert_eq!(neighbours(145), vec![144, 146]);
        assert_eq!(neighbours(3), vec![2]);
        assert_eq!(neighbours(4), vec![5]);
        assert_eq!(neighbours(10), vec![9]);
        assert_eq!(neighbours(11), vec![12]);
        assert_eq!(neighbours(204), vec![203]);
        for code in [0, 14, 91, 98, 99, 100, 110, 150, 205, u16::MAX] {
            assert!(neighbours(code).is_empty(), "{code}");
        }
    }

    #[test]
    fn the_share_swapped_is_the_probability_and_custom_models_stay() {
        let n = 20_000;
        let swapped = (0..n).filter(|&m| member_model(7, m, 145, 0.3, &[]) != 145).count() as f64 / n as f64;
        assert!((swapped - 0.3).abs() < 0.015, "{swapped}");
        let down = (0..n).filter(|&m| member_model(7, m, 145, 0.3, &[]) == 144).count() as f64 / n as f64;
        assert!((down - 0.15).abs() < 0.01, "{down}");
        assert!((0..1000).all(|m| member_model(7, m, 145, 0.0, &[]) == 145));
        assert!((0..1000).all(|m| member_model(7, m, 145, 1.0, &[]) != 145));
        assert!((0..1000).all(|m| member_model(7, m, 145, 1.0, &[145]) == 145));
        assert!((0..1000).all(|m| member_model(7, m, 145, 1.0, &[144]) == 146));
        assert!((0..1000).all(|m| member_model(7, m, 145, f64::NAN, &[]) == 145));
        // the same (seed, member, code) draws the same, whatever else is asked
        assert!((0..1000).all(|m| member_model(7, m, 102, 0.5, &[]) == member_model(7, m, 102, 0.5, &[145])));
    }

    #[test]
    fn a_members_choices_give_back_its_bed_rows() {
        let c = crate::ensemble::kernel::verify::random_landscape_case(81, 40, 1);
        let layers = c.layers.clone().with_fuel_swaps(&missing_codes(&c.layers.fuel_codes, &[]));
        let rows = bed_rows(&layers, 81, 40, 0.5, &[]);
        let choices = choices_of(&layers, &rows, 40);
        assert_eq!(bed_rows_of_choices(&layers, &choices), rows);
        // every choice is a neighbour, and about half the models are swapped
        let models = layers.fuel_codes[..layers.swap_rows.start as usize]
            .iter()
            .filter(|&&c| !neighbours(c).is_empty())
            .collect::<std::collections::BTreeSet<_>>()
            .len();
        let swapped: usize = choices.iter().map(Vec::len).sum();
        assert!(choices.iter().flatten().all(|&(a, b)| a != b && is_choice(a, b)));
        let share = swapped as f64 / (40 * models) as f64;
        assert!((0.35..0.65).contains(&share), "{share}");
        // the rows added for the neighbours keep their own beds
        for m in 0..40 {
            for r in layers.swap_rows.clone() {
                assert_eq!(rows[m * layers.fuel_codes.len() + r as usize], r);
            }
        }
        assert!(!is_choice(102, 104) && is_choice(102, 102) && is_choice(145, 146));
    }

    #[test]
    fn a_choices_latent_value_makes_it_again_and_the_priors_latents_choose_as_the_draws() {
        for (code, p) in [(145u16, 0.5), (101, 0.3), (109, 0.7), (102, 1.0), (5, 0.01)] {
            let by_number = order_by_number(code, &swap_options(code, &[]));
            // and an order that puts the code first (as SH5's, faster than both neighbours)
            let mut code_last: Vec<u16> = by_number.iter().copied().filter(|&c| c != code).collect();
            code_last.push(code);
            for order in [by_number, code_last] {
                let mut counts = std::collections::BTreeMap::<u16, usize>::new();
                for m in 0..4000 {
                    let chosen = member_model(3, m, code, p, &[]);
                    let z = latent_of_choice(3, m, code, chosen, p, &order);
                    assert!(z.is_finite());
                    assert_eq!(choice_of_latent(code, z, p, &order), chosen, "{code} {p} {m} {order:?}");
                    *counts.entry(chosen).or_default() += 1;
                }
                // a logistic z of the prior (u uniform) chooses in the draws' shares
                let mut from_latent = std::collections::BTreeMap::<u16, usize>::new();
                for k in 0..4000 {
                    let u = (k as f64 + 0.5) / 4000.0;
                    *from_latent.entry(choice_of_latent(code, (u / (1.0 - u)).ln(), p, &order)).or_default() += 1;
                }
                for (c, n) in &counts {
                    let expected = from_latent.get(c).copied().unwrap_or(0) as f64;
                    let tol = 4.0 * expected.sqrt().max(10.0);
                    assert!((*n as f64 - expected).abs() < tol, "{code} {p} {c}: {n} {expected}");
                }
            }
        }
        // monotone in z: low values choose the order's first model, high ones its last
        let order = [146, 144, 145];
        assert_eq!(choice_of_latent(145, -5.0, 0.5, &order), 146);
        assert_eq!(choice_of_latent(145, -0.5, 0.5, &order), 144);
        assert_eq!(choice_of_latent(145, 5.0, 0.5, &order), 145);
        assert_eq!(choice_of_latent(145, 5.0, 0.5, &order_by_number(145, &[144, 146])), 146);
        assert_eq!(choice_of_latent(145, 5.0, 0.0, &order), 145);
        assert_eq!(choice_of_latent(145, 5.0, 0.5, &[]), 145);
        assert!(swap_options(145, &[145]).is_empty() && swap_options(145, &[146]) == vec![144]);
    }

    /// The fuel choices' order is by rate, not by number: SH5 outruns both its neighbours at
    /// these moistures (SH4 18.3, SH5 41.8, SH6 12.3 m/min at a 20-ft wind of 8 m/s in the open,
    /// as `firefront behave` gives them: this crate's Rothermel, not a published table), the
    /// grasses go by load.
    #[test]
    fn the_fuel_choices_order_is_their_rates() {
        let m = crate::behave::surface::FuelMoisture {
            m1h_pct: 6.0,
            m10h_pct: 7.0,
            m100h_pct: 8.0,
            herb_pct: 60.0,
            woody_pct: 90.0,
        };
        let r = |code| reference_rate_m_per_min(code, &m, 8.0);
        assert!(r(146) < r(144) && r(144) < r(145), "{} {} {}", r(144), r(145), r(146));
        assert!(r(101) < r(102) && r(102) < r(103));
        assert!((r(145) - 41.78).abs() < 0.1, "{}", r(145));
        assert_eq!(r(98), 0.0);
        assert_eq!(r(500), 0.0);
        assert!(reference_rate_m_per_min(102, &m, f64::NAN) > 0.0, "no wind, still a rate");
    }

    /// The latent values of a draw give back its choices and bed rows; the shares are the
    /// choices'; a look's weights are its probes' share on each code.
    #[test]
    fn latent_choices_start_on_the_draws() {
        let c = crate::ensemble::kernel::verify::random_landscape_case(82, 40, 1);
        let layers = c.layers.clone().with_fuel_swaps(&missing_codes(&c.layers.fuel_codes, &[]));
        let rows = bed_rows(&layers, 82, 40, 0.5, &[]);
        let by_number = |code: u16| code as f64;
        let mut lc = LatentChoices::new(&layers, &rows, 40, 82, 0.5, &[], &by_number).unwrap();
        assert_eq!(lc.choices(), choices_of(&layers, &rows, 40));
        let mut same = rows.clone();
        assert_eq!(lc.apply(&layers, &mut same), 0);
        assert_eq!(same, rows);
        for (code, burned) in lc.shares() {
            assert!((burned.iter().map(|b| b.1).sum::<f64>() - 1.0).abs() < 1e-12, "{code}");
            assert!(burned.windows(2).all(|w| w[0].0 < w[1].0), "by number here: {burned:?}");
        }
        let first = lc.codes[0];
        let w = lc.weights(&[first, first, 0, first]);
        assert_eq!(w[0], 0.75);
        assert!(w[1..].iter().all(|&v| v == 0.0));
        // every value to the top of its range: every model burns as its fastest choice
        for z in lc.z.iter_mut().flatten() {
            *z = 100.0;
        }
        lc.clamp();
        assert!(lc.z.iter().flatten().all(|&v| v == LatentChoices::LIMIT));
        let mut top = rows.clone();
        let changed = lc.apply(&layers, &mut top);
        let top_choices = choices_of(&layers, &top, 40);
        for (k, &code) in lc.codes.iter().enumerate() {
            let fastest = *lc.orders[k].last().unwrap();
            for member in &top_choices {
                let burned = member.iter().find(|p| p.0 == code).map_or(code, |p| p.1);
                assert_eq!(burned, fastest, "{code}");
            }
        }
        // the changes counted are the (member, model) choices that were not the fastest
        let was = choices_of(&layers, &rows, 40);
        let not_fastest: usize = (lc.codes.iter().enumerate())
            .map(|(k, &code)| {
                let fastest = *lc.orders[k].last().unwrap();
                was.iter().filter(|m| m.iter().find(|p| p.0 == code).map_or(code, |p| p.1) != fastest).count()
            })
            .sum();
        assert_eq!(changed, not_fastest);
        assert!(LatentChoices::new(&layers, &rows, 40, 82, 0.0, &[], &by_number).is_none());
        assert!(LatentChoices::new(&layers, &[], 40, 82, 0.5, &[], &by_number).is_none());
    }

    #[test]
    fn missing_codes_are_the_neighbours_not_held() {
        assert_eq!(missing_codes(&[102, 145, 98], &[]), vec![101, 103, 144, 146]);
        assert_eq!(missing_codes(&[102, 103], &[101]), vec![104]);
        assert_eq!(missing_codes(&[150], &[150]), Vec::<u16>::new());
    }
}
