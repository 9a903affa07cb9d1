//! Output files: CSV, GeoJSON, JSON summaries, written atomically (temp file + rename), so a
//! run killed mid-write never leaves a half-written file behind.

pub mod geojson;
pub mod perimeters;
pub mod plot;
pub mod replay;

use crate::error::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Create the output directory (and parents) and check that it is writable.
/// `flag` names the command-line flag in the error message.
pub fn prepare_out_dir(dir: &Path, flag: &str) -> Result<PathBuf> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::usage(flag, format!("cannot create output directory {}: {e}", dir.display())))?;
    let probe = dir.join(".firefront-write-test");
    std::fs::write(&probe, b"")
        .map_err(|e| Error::usage(flag, format!("output directory {} is not writable: {e}", dir.display())))?;
    let _ = std::fs::remove_file(&probe);
    Ok(dir.to_path_buf())
}

/// Write `bytes` to `path` atomically: a temp file in the same directory, fsync, rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let werr = |source| Error::Write { path: path.to_path_buf(), source };
    let written = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp); // no temporary file left behind
    }
    written.map_err(werr)
}

/// Format a float for CSV/JSON output: shortest round-trip form, stable across platforms.
pub fn fmt_f64(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{v:.1}")
    } else {
        format!("{v}")
    }
}
