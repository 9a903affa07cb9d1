//! The memory budget: anything whose size comes from input is sized and checked against it
//! before it is allocated.
//!
//! The budget is the smaller of the address space this process may still take (RLIMIT_AS, as
//! `ulimit -v` or `prlimit --as` set it, less what is mapped already) and the memory available
//! on the machine (`MemAvailable` of /proc/meminfo). `--max-memory SIZE` or the environment
//! variable `FIREFRONT_MAX_MEMORY=SIZE` (bytes, or with a suffix K, M, G, T: powers of 1024)
//! replaces it. Where neither limit can be read (not Linux), the budget is unlimited unless set.

use crate::error::{Error, Result};
use std::sync::OnceLock;

/// Environment variable that sets the budget.
pub const ENV_VAR: &str = "FIREFRONT_MAX_MEMORY";

static OVERRIDE: OnceLock<u64> = OnceLock::new();

/// Set the budget for this process (`--max-memory`); the first call wins.
pub fn set_max_memory(bytes: u64) {
    let _ = OVERRIDE.set(bytes);
}

/// Parse a size: `123`, `64K`, `512M`, `4G`, `1T` (powers of 1024; a trailing `B`/`iB` is allowed).
pub fn parse_size(s: &str) -> Option<u64> {
    let t = s.trim();
    let t = t.strip_suffix("iB").or_else(|| t.strip_suffix('B')).unwrap_or(t);
    let (num, mult) = match t.chars().last()? {
        'k' | 'K' => (&t[..t.len() - 1], 1u64 << 10),
        'm' | 'M' => (&t[..t.len() - 1], 1 << 20),
        'g' | 'G' => (&t[..t.len() - 1], 1 << 30),
        't' | 'T' => (&t[..t.len() - 1], 1 << 40),
        _ => (t, 1),
    };
    let v: f64 = num.trim().parse().ok()?;
    let bytes = v * mult as f64;
    (v.is_finite() && v > 0.0 && bytes < u64::MAX as f64).then_some(bytes as u64)
}

/// The budget in bytes and where it comes from.
pub fn budget() -> (u64, String) {
    if let Some(&b) = OVERRIDE.get() {
        return (b, "--max-memory".into());
    }
    if let Ok(v) = std::env::var(ENV_VAR) {
        if let Some(b) = parse_size(&v) {
            return (b, ENV_VAR.into());
        }
    }
    let mut best: (u64, String) = (u64::MAX, "no limit known".into());
    if let Some(limit) = address_space_limit() {
        let used = mapped_bytes().unwrap_or(0);
        let left = limit.saturating_sub(used);
        best = (
            left,
            format!("the address-space limit (RLIMIT_AS {}, {} in use)", human(limit as f64), human(used as f64)),
        );
    }
    if let Some(avail) = mem_available() {
        if avail < best.0 {
            best = (avail, "MemAvailable in /proc/meminfo".into());
        }
    }
    best
}

/// Error unless `bytes` fits the budget. `subject` names the key, flag or file whose value
/// asks for the memory; `what` says what would be allocated.
pub fn check(subject: &str, what: &str, bytes: f64) -> Result<()> {
    let (limit, source) = budget();
    if bytes.is_finite() && bytes <= limit as f64 {
        return Ok(());
    }
    Err(Error::usage(
        subject,
        format!(
            "{what} would need {}, more than the memory budget of {} ({source}); choose a smaller value, \
             or raise the budget with --max-memory or {ENV_VAR}",
            human(bytes),
            human(limit as f64)
        ),
    ))
}

/// Bytes, readable.
pub fn human(bytes: f64) -> String {
    if !bytes.is_finite() {
        return "more than can be counted".into();
    }
    const U: [&str; 6] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut v = bytes;
    let mut i = 0;
    while v >= 1024.0 && i + 1 < U.len() {
        v /= 1024.0;
        i += 1;
    }
    if i == 0 {
        format!("{v:.0} B")
    } else if v >= 1e6 {
        format!("{bytes:.3e} B")
    } else {
        format!("{v:.1} {}", U[i])
    }
}

/// The soft RLIMIT_AS from /proc/self/limits, if there is one.
fn address_space_limit() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = text.lines().find(|l| l.starts_with("Max address space"))?;
    let soft = line["Max address space".len()..].split_whitespace().next()?;
    soft.parse().ok()
}

/// VmSize of this process from /proc/self/status, bytes.
fn mapped_bytes() -> Option<u64> {
    kib_field(&std::fs::read_to_string("/proc/self/status").ok()?, "VmSize:")
}

/// MemAvailable from /proc/meminfo, bytes.
fn mem_available() -> Option<u64> {
    kib_field(&std::fs::read_to_string("/proc/meminfo").ok()?, "MemAvailable:")
}

fn kib_field(text: &str, key: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(key))?;
    let kib: u64 = line[key.len()..].split_whitespace().next()?.parse().ok()?;
    kib.checked_mul(1024)
}

/// Read a text file of at most `max_bytes` (never more: `/dev/zero` ends too).
pub fn read_text_limited(path: &std::path::Path, max_bytes: u64) -> Result<String> {
    use std::io::Read;
    let rerr = |source| Error::Read { path: path.to_path_buf(), source };
    let f = std::fs::File::open(path).map_err(rerr)?;
    let mut buf = Vec::new();
    f.take(max_bytes.saturating_add(1)).read_to_end(&mut buf).map_err(rerr)?;
    if buf.len() as u64 > max_bytes {
        return Err(Error::Invalid {
            path: path.display().to_string(),
            problems: vec![format!("larger than {} (not a file firefront reads)", human(max_bytes as f64))],
        });
    }
    String::from_utf8(buf).map_err(|e| Error::Invalid {
        path: path.display().to_string(),
        problems: vec![format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to())],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("123"), Some(123));
        assert_eq!(parse_size("4G"), Some(4 << 30));
        assert_eq!(parse_size("512MiB"), Some(512 << 20));
        assert_eq!(parse_size("1.5K"), Some(1536));
        assert_eq!(parse_size("-1"), None);
        assert_eq!(parse_size("abc"), None);
        assert_eq!(parse_size("1e300T"), None);
    }

    #[test]
    fn huge_requests_fail_with_a_message() {
        let e = check("--x", "a lattice", 1e30).unwrap_err().to_string();
        assert!(e.starts_with("--x: a lattice would need"), "{e}");
        assert!(check("--x", "a little", 1024.0).is_ok());
    }
}
