//! Shards: which runs of a study one process does.
//!
//! Shard `K/N` is **0-based** (K in 0..N, as Slurm array ids usually are) and takes the runs
//! whose index `i` has `i % N == K` (round robin). Round robin, rather than contiguous blocks,
//! gives every shard the same mix of cells, so shards of one study take about the same time
//! even though runs with more UAVs cost more.
//!
//! Inside a Slurm array task, with no `--shard` flag, the shard comes from the environment:
//! `K = (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP`,
//! `N = SLURM_ARRAY_TASK_COUNT`, so `--array=1-8` and `--array=0-14:2` work as well as `0-3`.
//! Arrays with gaps (`--array=1,4,9`) cannot be mapped and are refused.

use crate::error::{Error, Result};

/// Shard `k` of `n` (0-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl Shard {
    /// The whole study in one process.
    pub const WHOLE: Shard = Shard { k: 0, n: 1 };

    /// Parse `K/N` (0-based K).
    ///
    /// ```
    /// use firefront::study::shard::Shard;
    /// assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
    /// assert!(Shard::parse("3/3").is_err());
    /// ```
    pub fn parse(s: &str) -> std::result::Result<Shard, String> {
        let (k, n) = s.split_once('/').ok_or_else(|| format!("expected K/N with 0 <= K < N, got '{s}'"))?;
        let k: usize = k.trim().parse().map_err(|_| format!("K in K/N must be a non-negative integer, got '{k}'"))?;
        let n: usize = n.trim().parse().map_err(|_| format!("N in K/N must be a positive integer, got '{n}'"))?;
        if n == 0 {
            return Err("N in K/N must be at least 1".into());
        }
        if k >= n {
            return Err(format!("K must be in 0..N (0-based), got {k}/{n}; Slurm array ids start at 0"));
        }
        Ok(Shard { k, n })
    }

    /// The shard of a Slurm array task, from the environment (`get` reads a variable), or
    /// `None` outside an array task. Returns the shard and a line saying where it came from.
    pub fn from_slurm_env(get: impl Fn(&str) -> Option<String>) -> Result<Option<(Shard, String)>> {
        let Some(id) = get("SLURM_ARRAY_TASK_ID") else { return Ok(None) };
        let num = |name: &str| -> Result<Option<i64>> {
            match get(name) {
                None => Ok(None),
                Some(v) => v.trim().parse::<i64>().map(Some).map_err(|_| {
                    Error::usage("--shard", format!("environment variable {name}={v:?} is not an integer"))
                }),
            }
        };
        let id: i64 = id.trim().parse().map_err(|_| {
            Error::usage("--shard", format!("environment variable SLURM_ARRAY_TASK_ID={id:?} is not an integer"))
        })?;
        let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let step = num("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
        let max = num("SLURM_ARRAY_TASK_MAX")?;
        let count = match (num("SLURM_ARRAY_TASK_COUNT")?, max) {
            (Some(c), _) => c,
            (None, Some(mx)) => (mx - min) / step + 1,
            (None, None) => {
                return Err(Error::usage(
                    "--shard",
                    "SLURM_ARRAY_TASK_ID is set but neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MAX is; pass --shard K/N",
                ))
            }
        };
        let offset = id - min;
        let contiguous = max.is_none_or(|mx| (mx - min) / step + 1 == count);
        if offset < 0 || offset % step != 0 || offset / step >= count || !contiguous {
            return Err(Error::usage(
                "--shard",
                format!(
                    "cannot map Slurm array task {id} (min {min}, step {step}, count {count}) to a shard; \
                     use a contiguous array such as --array=0-{} or pass --shard K/N",
                    count.max(1) - 1
                ),
            ));
        }
        let shard = Shard { k: (offset / step) as usize, n: count as usize };
        let why = format!(
            "shard {}/{} from SLURM_ARRAY_TASK_ID={id} (min {min}, step {step}, count {count})",
            shard.k, shard.n
        );
        Ok(Some((shard, why)))
    }

    /// Does this shard do run `index`?
    pub fn contains(&self, index: usize) -> bool {
        index % self.n == self.k
    }

    /// File name of this shard's records, e.g. `shard-2-of-3.jsonl`.
    pub fn records_file_name(&self) -> String {
        format!("shard-{}-of-{}.jsonl", self.k, self.n)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let m: HashMap<String, String> = pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        move |k| m.get(k).cloned()
    }

    #[test]
    fn parse_rejects_bad_shapes() {
        for bad in ["", "1", "a/2", "1/b", "0/0", "2/2", "-1/2", "1/2/3"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        assert_eq!(Shard::parse("0/1").unwrap(), Shard::WHOLE);
    }

    #[test]
    fn shards_partition_the_runs() {
        let n = 3;
        for i in 0..100 {
            assert_eq!((0..n).filter(|&k| Shard { k, n }.contains(i)).count(), 1);
        }
    }

    #[test]
    fn slurm_env_with_offset_and_step() {
        assert!(Shard::from_slurm_env(env(&[])).unwrap().is_none());
        let (s, _) = Shard::from_slurm_env(env(&[
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_MIN", "4"),
            ("SLURM_ARRAY_TASK_MAX", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]))
        .unwrap()
        .unwrap();
        assert_eq!(s, Shard { k: 1, n: 4 });
        let (s, _) = Shard::from_slurm_env(env(&[
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "6"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]))
        .unwrap()
        .unwrap();
        assert_eq!(s, Shard { k: 2, n: 4 });
    }

    #[test]
    fn slurm_env_with_gaps_is_refused() {
        let r = Shard::from_slurm_env(env(&[
            ("SLURM_ARRAY_TASK_ID", "9"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "9"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]));
        assert!(r.is_err());
        assert!(Shard::from_slurm_env(env(&[("SLURM_ARRAY_TASK_ID", "x"), ("SLURM_ARRAY_TASK_COUNT", "2")])).is_err());
    }
}
