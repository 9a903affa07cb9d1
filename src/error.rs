//! Typed errors and how they map to exit codes.
//!
//! Exit code 2: usage and input errors the user can fix (bad flag, bad scenario file, unreadable
//! input, unwritable output directory, an input too large for the memory budget). Exit code 1:
//! failures at run time, including failing writes once a run has started (a full disk).

use std::path::PathBuf;

/// Everything that can go wrong in firefront.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario or input file has one or more problems; each line names a key and what was expected.
    #[error("{path}: {count} problem(s):\n{list}", count = problems.len(), list = problems.iter().map(|p| format!("  {p}")).collect::<Vec<_>>().join("\n"))]
    Invalid { path: String, problems: Vec<String> },
    /// A command-line value is out of range or inconsistent.
    #[error("{flag}: {message}")]
    Usage { flag: String, message: String },
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Read { path: PathBuf, source: std::io::Error },
    /// A file or directory could not be written while a run was under way (run time: exit 1;
    /// an output directory that cannot be written at all is a usage error found before).
    #[error("cannot write {path}: {source}")]
    Write { path: PathBuf, source: std::io::Error },
    /// A failure at run time (GPU lost, internal invariant broken).
    #[error("{0}")]
    Runtime(String),
}

impl Error {
    /// Process exit code: 2 for usage and input errors, 1 for run-time failures.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Runtime(_) | Error::Write { .. } => 1,
            _ => 2,
        }
    }

    /// Shorthand for a usage error on a flag.
    pub fn usage(flag: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Usage { flag: flag.into(), message: message.into() }
    }
}

/// Result alias used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
