//! Fuel-map error in a forecast ensemble: each member may burn a fuel model of the landscape as
//! one of its neighbours in the same fuel type (`forecast --landscape --fuel-swap P`).
//!
//! A fuel map is a classification, and its errors are mostly between neighbouring models of
//! one type: a GR2 that is really a GR1 or a GR3, an SH5 that is an SH4 or an SH6. Moistures
//! and the wind are perturbed continuously; the fuel model is a discrete choice, so a member
//! keeps one choice per fuel model for the whole run: with probability P each standard
//! burnable model of the landscape burns, in that member, as the model numbered one below or
//! one above it in its type (each of the two alike; the one there is at either end). The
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
    if !(probability > 0.0) || custom_codes.contains(&code) {
        return code;
    }
    let options: Vec<u16> = neighbours(code).into_iter().filter(|c| !custom_codes.contains(c)).collect();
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
    fn missing_codes_are_the_neighbours_not_held() {
        assert_eq!(missing_codes(&[102, 145, 98], &[]), vec![101, 103, 144, 146]);
        assert_eq!(missing_codes(&[102, 103], &[101]), vec![104]);
        assert_eq!(missing_codes(&[150], &[150]), Vec::<u16>::new());
    }
}
