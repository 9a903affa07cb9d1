//! Line-oriented text inputs (weather streams, moisture files, ignition CSVs): a capped list of
//! problems that becomes [`Error::Invalid`], CSV tables with a named header, and number tokens
//! that refuse NaN and infinities.

use crate::error::{Error, Result};
use std::path::Path;

/// What is wrong with one input file, each entry naming the line (or feature) and what was
/// expected; at most [`crate::limits::MAX_PROBLEMS_LISTED`] are kept, the rest counted.
#[derive(Debug, Default)]
pub struct Problems {
    list: Vec<String>,
    more: usize,
}

impl Problems {
    pub fn new() -> Self {
        Self::default()
    }

    /// Add one problem.
    pub fn push(&mut self, message: impl Into<String>) {
        if self.list.len() < crate::limits::MAX_PROBLEMS_LISTED {
            self.list.push(message.into());
        } else {
            self.more += 1;
        }
    }

    /// Add one problem found on line `line` (1-based).
    pub fn at(&mut self, line: usize, message: impl std::fmt::Display) {
        self.push(format!("line {line}: {message}"));
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// True once the list is full: readers stop scanning a hopeless file early.
    pub fn is_full(&self) -> bool {
        self.list.len() >= crate::limits::MAX_PROBLEMS_LISTED
    }

    /// `Ok(())` when nothing was found, else the error naming `path` and every problem.
    pub fn into_result(self, path: &Path) -> Result<()> {
        if self.list.is_empty() {
            return Ok(());
        }
        let mut problems = self.list;
        if self.more > 0 {
            problems.push(format!("… and {} more problem(s)", self.more));
        }
        Err(Error::Invalid { path: path.display().to_string(), problems })
    }
}

/// One problem as an error for `path`.
pub fn invalid(path: &Path, message: impl Into<String>) -> Error {
    Error::Invalid { path: path.display().to_string(), problems: vec![message.into()] }
}

/// A finite number, else a message saying what `name` expected.
pub fn number(token: &str, name: &str) -> std::result::Result<f64, String> {
    let t = token.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("{name}: expected a finite number, got `{t}`")),
        Err(_) => Err(format!("{name}: expected a number, got `{t}`")),
    }
}

/// A number checked against a range with [`crate::limits::in_range`].
pub fn number_in(token: &str, name: &str, lo: f64, hi: f64) -> std::result::Result<f64, String> {
    let v = number(token, name)?;
    crate::limits::in_range(v, lo, hi, false).map_err(|m| format!("{name}: {m}"))?;
    Ok(v)
}

/// The data lines of a text file: (1-based line number, trimmed text), blank lines and lines
/// starting with `#` left out.
pub fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
}

/// A CSV table: the header's column names (trimmed, lower case) and the data rows with their
/// line numbers. Quoting is not supported: fields hold numbers, times and file names.
#[derive(Debug)]
pub struct CsvTable<'a> {
    pub columns: Vec<String>,
    pub rows: Vec<(usize, Vec<&'a str>)>,
}

impl<'a> CsvTable<'a> {
    /// Split `text` into a header and rows. The header is the first data line; a first line
    /// that starts with a number is reported as a missing header. Rows with a different number
    /// of fields are problems; at most `max_rows` rows are read.
    pub fn parse(text: &'a str, max_rows: usize, problems: &mut Problems) -> Option<CsvTable<'a>> {
        let mut lines = data_lines(text);
        let Some((hline, header)) = lines.next() else {
            problems.push("empty file: expected a header line naming the columns");
            return None;
        };
        let columns: Vec<String> = header.split(',').map(|c| c.trim().to_ascii_lowercase()).collect();
        if columns.iter().any(|c| c.parse::<f64>().is_ok()) {
            problems.at(hline, format!("expected a header line naming the columns, got `{}`", clip(header)));
            return None;
        }
        let mut seen = std::collections::BTreeSet::new();
        for c in &columns {
            if c.is_empty() {
                problems.at(hline, "header: an empty column name");
            } else if !seen.insert(c.as_str()) {
                problems.at(hline, format!("header: column `{c}` appears twice"));
            }
        }
        let mut rows = Vec::new();
        for (no, line) in lines {
            if rows.len() >= max_rows {
                problems.at(no, format!("more than {max_rows} rows (the most this file may hold)"));
                break;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != columns.len() {
                problems.at(no, format!("expected {} comma-separated fields, found {}", columns.len(), fields.len()));
                if problems.is_full() {
                    break;
                }
                continue;
            }
            rows.push((no, fields));
        }
        Some(CsvTable { columns, rows })
    }

    /// Index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
}

/// The first 60 characters of `s`, for a message.
pub fn clip(s: &str) -> String {
    let mut out: String = s.chars().take(60).collect();
    if s.chars().nth(60).is_some() {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_refuse_non_finite() {
        assert_eq!(number(" 2.5 ", "x"), Ok(2.5));
        assert!(number("NaN", "x").unwrap_err().contains("finite"));
        assert!(number("inf", "x").unwrap_err().contains("finite"));
        assert!(number("abc", "x").unwrap_err().contains("expected a number"));
        assert!(number_in("120", "x", 0.0, 100.0).unwrap_err().contains("≤ 100"));
    }

    #[test]
    fn csv_header_and_rows() {
        let mut p = Problems::new();
        let t = CsvTable::parse("# comment\nA, b\n1,2\n\n3\n", 10, &mut p).unwrap();
        assert_eq!(t.columns, ["a", "b"]);
        assert_eq!(t.rows, vec![(3, vec!["1", "2"])]);
        let e = p.into_result(Path::new("f.csv")).unwrap_err().to_string();
        assert!(e.contains("f.csv") && e.contains("line 5: expected 2"), "{e}");
        let mut p = Problems::new();
        assert!(CsvTable::parse("1,2\n", 10, &mut p).is_none());
        assert!(p.into_result(Path::new("f")).unwrap_err().to_string().contains("line 1: expected a header"));
    }

    #[test]
    fn problems_are_capped() {
        let mut p = Problems::new();
        for i in 0..500 {
            p.at(i, "bad");
        }
        let Err(Error::Invalid { problems, .. }) = p.into_result(Path::new("f")) else { panic!() };
        assert_eq!(problems.len(), crate::limits::MAX_PROBLEMS_LISTED + 1);
        assert!(problems.last().unwrap().contains("400 more"));
    }
}
