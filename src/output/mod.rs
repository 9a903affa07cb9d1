//! Output files: CSV, GeoJSON, JSON summaries, written atomically (temp file + rename), so a
//! run killed mid-write never leaves a half-written file behind.

pub mod esri;
pub mod geojson;
pub mod geotiff;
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
    write_atomic_via(path, "", |tmp| {
        let werr = |source| Error::Write { path: path.to_path_buf(), source };
        let mut f = std::fs::File::create(tmp).map_err(werr)?;
        f.write_all(bytes).map_err(werr)
    })
}

/// Create `path` atomically from a writer that needs a file name rather than bytes (the PNG
/// encoder): `fill` writes the whole file at the temporary path it is given (`.NAME.tmpPID`
/// plus `tmp_suffix`, in the same directory as `path`), which is then fsynced and renamed into
/// place. On any error the temporary file is removed and `path` is left as it was.
pub fn write_atomic_via(path: &Path, tmp_suffix: &str, fill: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}{tmp_suffix}", std::process::id()));
    let werr = |source| Error::Write { path: path.to_path_buf(), source };
    let result = fill(&tmp)
        .and_then(|()| std::fs::File::open(&tmp).and_then(|f| f.sync_all()).map_err(werr))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(werr));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Format a float for CSV/JSON output: shortest round-trip form, stable across platforms.
pub fn fmt_f64(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{v:.1}")
    } else {
        format!("{v}")
    }
}

/// A CSV text whose first column is `t_min` with a `clock` column appended: the clock time of
/// each row's `t_min` (empty where there is none, and in rows whose first field is not a
/// number).
pub fn append_clock_column(csv: &str, clock: impl Fn(f64) -> Option<String>) -> String {
    let mut out = String::with_capacity(csv.len() + csv.len() / 4);
    for (i, line) in csv.lines().enumerate() {
        out.push_str(line);
        out.push(',');
        if i == 0 {
            out.push_str("clock");
        } else if let Some(c) = line.split(',').next().and_then(|t| t.parse::<f64>().ok()).and_then(&clock) {
            out.push_str(&c);
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_clock_column_follows_each_rows_minutes() {
        let csv = "t_min,x\n0.0,1\n90,2\nnot a number,3\n";
        let out = super::append_clock_column(csv, |t| crate::weather::clock::clock_after("2026-07-14T13:00", t));
        assert_eq!(out, "t_min,x,clock\n0.0,1,2026-07-14T13:00\n90,2,2026-07-14T14:30\nnot a number,3,\n");
        // no clock: the column is there, empty
        assert_eq!(super::append_clock_column("t_min\n5\n", |_| None), "t_min,clock\n5,\n");
    }

    use super::*;

    #[test]
    fn write_atomic_replaces_the_file_and_leaves_no_temp() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.csv");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_failed_fill_removes_its_temp_and_keeps_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("b.png");
        write_atomic(&path, b"old").unwrap();
        let e = write_atomic_via(&path, ".png", |tmp| {
            assert!(tmp.to_string_lossy().ends_with(".png"), "{}", tmp.display());
            std::fs::write(tmp, b"half").unwrap();
            Err(Error::Runtime("encoder failed".into()))
        })
        .unwrap_err();
        assert!(matches!(e, Error::Runtime(_)), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
