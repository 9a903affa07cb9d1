//! `firefront merge`: combine the records of shards (one or several study directories) and
//! write the summaries.
//!
//! Every directory must hold the same `study.json`; together they must hold each run of the
//! study exactly once. Otherwise the merge fails (exit 2) naming the directories whose
//! configuration differs, or the missing runs (index ranges with their cell) and the duplicate
//! runs (with the files and lines they were read from). Records are collated by run index, so
//! the result does not depend on the number of shards or the order they finished in.

use crate::error::{Error, Result};
use crate::output::prepare_out_dir;
use crate::study::manifest::{Manifest, MANIFEST_FILE};
use std::path::{Path, PathBuf};

/// What a merge did.
#[derive(Debug, Clone)]
pub struct MergeOutcome {
    pub runs: usize,
    pub record_files: usize,
    pub summaries: Vec<PathBuf>,
}

/// Merge the study directories `dirs` into `out` (which may be one of them).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<MergeOutcome> {
    if dirs.is_empty() {
        return Err(Error::usage("DIR", "name at least one study directory"));
    }
    let mut seen: Vec<PathBuf> = Vec::new();
    let mut manifests = Vec::new();
    for d in dirs {
        let canon = d.canonicalize().map_err(|source| Error::Read { path: d.clone(), source })?;
        if seen.contains(&canon) {
            return Err(Error::usage("DIR", format!("{} is given twice", d.display())));
        }
        seen.push(canon);
        let m = Manifest::load(d)?.ok_or_else(|| Error::Invalid {
            path: d.join(MANIFEST_FILE).display().to_string(),
            problems: vec!["missing: not a firefront study directory".into()],
        })?;
        manifests.push(m);
    }
    let reference = &manifests[0];
    let mut problems = Vec::new();
    for (d, m) in dirs.iter().zip(&manifests).skip(1) {
        let diffs = reference.differences(m);
        if !diffs.is_empty() {
            problems.push(format!(
                "{} holds a different study than {}: {}",
                d.display(),
                dirs[0].display(),
                diffs.join("; ")
            ));
        }
    }
    if !problems.is_empty() {
        return Err(Error::Invalid { path: "merge".into(), problems });
    }
    let plan = reference
        .plan()
        .map_err(|e| Error::Invalid { path: dirs[0].join(MANIFEST_FILE).display().to_string(), problems: vec![e] })?;
    let records = crate::study::load_complete(dirs, &plan)?;
    let mut record_files = 0;
    for d in dirs {
        record_files += crate::study::records::list_files(d)?.len();
    }
    let out = prepare_out_dir(out, "--out")?;
    reference.write_or_check(&out, "--out")?;
    let summaries = crate::study::write_summaries(&out, reference, &plan, &records)?;
    Ok(MergeOutcome { runs: records.len(), record_files, summaries })
}
