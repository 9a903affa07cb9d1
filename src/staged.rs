//! Whole-run outputs: a run writes its files into a staging directory inside `--out` and moves
//! them into `--out` only when every file is written.
//!
//! The rule: a run that fails (an error at run time, a full disk, `ulimit -f`) leaves `--out`
//! as it found it, old files untouched and no temporary file behind; a run that succeeds
//! replaces its files in one pass of renames within one directory (no copying, nothing that can
//! run out of space). A process killed by a signal can leave its staging directory
//! (`.firefront-run-PID`), never a half-written output file.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// The staging directory of one run's outputs.
#[derive(Debug)]
pub struct Staged {
    out: PathBuf,
    stage: PathBuf,
    committed: bool,
}

impl Staged {
    /// Stage the outputs of a run into `out` (which exists and is writable).
    pub fn new(out: &Path) -> Result<Self> {
        let stage = out.join(format!(".firefront-run-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&stage);
        std::fs::create_dir(&stage).map_err(|source| Error::Write { path: stage.clone(), source })?;
        Ok(Self { out: out.to_path_buf(), stage, committed: false })
    }

    /// Where the run writes its files.
    pub fn dir(&self) -> &Path {
        &self.stage
    }

    /// Move every staged file into `out` and remove the staging directory.
    pub fn commit(mut self) -> Result<()> {
        let entries =
            std::fs::read_dir(&self.stage).map_err(|source| Error::Read { path: self.stage.clone(), source })?;
        let mut names = Vec::new();
        for e in entries {
            let e = e.map_err(|source| Error::Read { path: self.stage.clone(), source })?;
            names.push(e.file_name());
        }
        names.sort();
        for name in names {
            let to = self.out.join(&name);
            std::fs::rename(self.stage.join(&name), &to).map_err(|source| Error::Write { path: to, source })?;
        }
        self.committed = true;
        std::fs::remove_dir(&self.stage).map_err(|source| Error::Write { path: self.stage.clone(), source })
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.stage);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_or_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        std::fs::write(tmp.path().join("a.csv"), "old").unwrap();
        {
            let s = Staged::new(tmp.path()).unwrap();
            std::fs::write(s.dir().join("a.csv"), "new").unwrap();
            // dropped without commit: a failed run
        }
        assert_eq!(std::fs::read_to_string(tmp.path().join("a.csv")).unwrap(), "old");
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 1);
        let s = Staged::new(tmp.path()).unwrap();
        std::fs::write(s.dir().join("a.csv"), "new").unwrap();
        std::fs::write(s.dir().join("b.csv"), "new").unwrap();
        s.commit().unwrap();
        assert_eq!(std::fs::read_to_string(tmp.path().join("a.csv")).unwrap(), "new");
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 2);
    }
}
