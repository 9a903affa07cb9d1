//! `firefront merge [--out OUT] DIR...`: combine the records of study shards and write the
//! summaries (see `firefront::study::merge` and docs/study.md).

use clap::Args;
use firefront::study::merge::merge;
use firefront::{Error, Result};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Study directories holding the shards' records (one directory shared by all shards, or
    /// one per shard).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Where to write the summaries (default: DIR when there is one; required with several).
    // a path may start with `-`: `--out -x` is that directory, not an unknown flag `-x`
    #[arg(long, allow_hyphen_values = true)]
    pub out: Option<PathBuf>,
}

pub fn run(a: MergeArgs) -> Result<()> {
    let out = match (&a.out, a.dirs.as_slice()) {
        (Some(o), _) => o.clone(),
        (None, [one]) => one.clone(),
        (None, _) => return Err(Error::usage("--out", "required when merging several directories")),
    };
    let o = merge(&a.dirs, &out)?;
    let names: Vec<String> = o
        .summaries
        .iter()
        .map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default())
        .collect();
    println!(
        "merge: {} runs from {} records file(s) in {} director{}; wrote {}/{{{}}}",
        o.runs,
        o.record_files,
        a.dirs.len(),
        if a.dirs.len() == 1 { "y" } else { "ies" },
        out.display(),
        names.join(", ")
    );
    Ok(())
}
