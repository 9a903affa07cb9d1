//! Per-run seeds: a pure function of the study seed and a stream number, so that any run of a
//! study can be re-run alone, on any machine, in any order.
//!
//! SplitMix64 (Steele, Lea & Flood 2014, the seeder of Java's `SplittableRandom` and of the
//! xoshiro family) is used as a mixer: `run_seed(s, k) = mix(mix(s) ^ k)`. Neighbouring stream
//! numbers give unrelated 64-bit seeds; the result does not depend on the platform.

/// One SplitMix64 step: a bijective 64-bit mixer. The one implementation is
/// [`crate::ensemble::rng::mix64`] (the ensemble's counter-based generator mixes with it too);
/// this is its name in the study's seeding.
///
/// ```
/// use firefront::study::seeds::splitmix64;
/// assert_eq!(splitmix64(0), 0xE220A8397B1DCDAF);
/// ```
#[inline]
pub fn splitmix64(x: u64) -> u64 {
    crate::ensemble::rng::mix64(x)
}

/// Seed of stream `stream` of a study seeded with `study_seed`.
pub fn run_seed(study_seed: u64, stream: u64) -> u64 {
    splitmix64(splitmix64(study_seed) ^ stream)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // First outputs of the reference SplitMix64 generator seeded with 0 (state += golden each call).
        assert_eq!(splitmix64(0), 0xE220A8397B1DCDAF);
        assert_eq!(splitmix64(0x9E37_79B9_7F4A_7C15), 0x6E789E6AA1B965F4);
    }

    #[test]
    fn streams_differ_and_are_stable() {
        let a: Vec<u64> = (0..1000).map(|k| run_seed(7, k)).collect();
        let mut b = a.clone();
        b.sort_unstable();
        b.dedup();
        assert_eq!(b.len(), a.len());
        assert_eq!(run_seed(7, 3), run_seed(7, 3));
        assert_ne!(run_seed(7, 3), run_seed(8, 3));
    }
}
