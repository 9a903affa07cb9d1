//! Raster fields read from ESRI ASCII grids (`.asc`), nearest-cell lookup.
//!
//! Coordinates are the domain's local metres (x east, y north from the south-west corner).
//! Cells outside the grid or holding NODATA read as `outside_value` (0 by default: for a rate
//! of spread that means non-burnable).

use super::Field;
use crate::error::{Error, Result};
use std::path::Path;

/// A raster on a regular grid; row 0 is the northern-most row, as in the ESRI format.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    pub ncols: usize,
    pub nrows: usize,
    pub xll_m: f64,
    pub yll_m: f64,
    pub cellsize_m: f64,
    pub nodata: f64,
    /// Row-major, row 0 = north.
    pub values: Vec<f64>,
    /// Value returned outside the grid and on NODATA.
    pub outside_value: f64,
}

impl Raster {
    /// Read an ESRI ASCII grid. Every problem names the file and the header key or line. The
    /// file is read only as far as the memory budget allows (see [`crate::budget`]).
    pub fn read_esri_ascii(path: &Path) -> Result<Self> {
        let (limit, _) = crate::budget::budget();
        // the text, and the cells parsed from it (8 bytes a cell from at least 2 bytes of text)
        let max = (limit / 5).min(16 << 30);
        if let Ok(m) = std::fs::metadata(path) {
            if m.is_file() && m.len() > max {
                crate::budget::check(&path.display().to_string(), "reading this grid", m.len() as f64 * 5.0)?;
            }
        }
        let text = crate::budget::read_text_limited(path, max)?;
        Self::parse_esri_ascii(&text)
            .map_err(|msg| Error::Invalid { path: path.display().to_string(), problems: vec![msg] })
    }

    /// Parse the text of an ESRI ASCII grid. The header is checked before any cell is stored:
    /// ncols and nrows integers in [1, 10⁶] and at most 10⁹ cells within the memory budget,
    /// finite georeference and NODATA; cells are counted before they are stored, and must be
    /// finite numbers.
    // Long by design: the header keys, then the budget and the cells, each check with its own message.
    pub fn parse_esri_ascii(text: &str) -> std::result::Result<Self, String> {
        use crate::limits::{MAX_GRID_AXIS, MAX_GRID_CELLS};
        const KEYS: [&str; 8] =
            ["ncols", "nrows", "xllcorner", "yllcorner", "xllcenter", "yllcenter", "cellsize", "nodata_value"];
        let mut header = std::collections::HashMap::new();
        let mut lines = text.lines().enumerate().peekable();
        while let Some((_, line)) = lines.peek() {
            let mut it = line.split_whitespace();
            let Some(key) = it.next() else {
                lines.next();
                continue;
            };
            // a header line starts with a letter and is not a number (`inf`, `nan` are cells)
            if key.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) && key.parse::<f64>().is_err() {
                let (no, _) = lines.next().unwrap();
                let lower = key.to_ascii_lowercase();
                if !KEYS.contains(&lower.as_str()) {
                    return Err(format!(
                        "line {}: unknown header `{key}` (expected one of: {})",
                        no + 1,
                        KEYS.join(", ")
                    ));
                }
                let val = it.next().ok_or(format!("line {}: header `{key}` has no value", no + 1))?;
                let v: f64 = val
                    .parse()
                    .map_err(|_| format!("line {}: header `{key}`: expected a number, got `{val}`", no + 1))?;
                if !v.is_finite() {
                    return Err(format!("line {}: header `{key}`: must be a finite number (got {val})", no + 1));
                }
                header.insert(lower, v);
            } else {
                break;
            }
        }
        let get = |k: &str| header.get(k).copied().ok_or(format!("missing header `{k}`"));
        let ncols = get("ncols")?;
        let nrows = get("nrows")?;
        for (k, v) in [("ncols", ncols), ("nrows", nrows)] {
            if !((1.0..=MAX_GRID_AXIS).contains(&v) && v.fract() == 0.0) {
                return Err(format!(
                    "{k}: must be an integer between 1 and {MAX_GRID_AXIS} (got {})",
                    crate::limits::fmt(v)
                ));
            }
        }
        if ncols * nrows > MAX_GRID_CELLS {
            return Err(format!("ncols × nrows = {} cells, more than {MAX_GRID_CELLS:e}", ncols * nrows));
        }
        crate::budget::check("ncols × nrows", &format!("a grid of {ncols} × {nrows} cells"), ncols * nrows * 8.0)
            .map_err(|e| e.to_string())?;
        let cellsize = get("cellsize")?;
        if !(cellsize > 0.0 && cellsize <= crate::limits::MAX_DOMAIN_M) {
            return Err(format!("cellsize: must be > 0 and ≤ {} (got {cellsize})", crate::limits::MAX_DOMAIN_M));
        }
        let (xll, yll) = match (header.get("xllcorner"), header.get("yllcorner")) {
            (Some(&x), Some(&y)) => (x, y),
            _ => match (header.get("xllcenter"), header.get("yllcenter")) {
                (Some(&x), Some(&y)) => (x - 0.5 * cellsize, y - 0.5 * cellsize),
                _ => return Err("missing header `xllcorner`/`yllcorner` (or `xllcenter`/`yllcenter`)".into()),
            },
        };
        let nodata = header.get("nodata_value").copied().unwrap_or(-9999.0);
        let (ncols, nrows) = (ncols as usize, nrows as usize);
        let lines: Vec<(usize, &str)> = lines.collect();
        // count first: a header may promise more cells than the file holds
        let found: usize = lines.iter().map(|(_, l)| l.split_whitespace().count()).sum();
        if found != ncols * nrows {
            return Err(format!("expected {} cell values (ncols × nrows), found {found}", ncols * nrows));
        }
        let mut values = Vec::with_capacity(found);
        for (no, line) in lines {
            for tok in line.split_whitespace() {
                let v: f64 = tok.parse().map_err(|_| format!("line {}: expected a number, got `{tok}`", no + 1))?;
                if v.is_nan() {
                    return Err(format!("line {}: NaN is not a valid cell value (use NODATA_value)", no + 1));
                }
                if !v.is_finite() {
                    return Err(format!("line {}: `{tok}` is not a finite cell value", no + 1));
                }
                values.push(v);
            }
        }
        Ok(Self { ncols, nrows, xll_m: xll, yll_m: yll, cellsize_m: cellsize, nodata, values, outside_value: 0.0 })
    }

    /// Write as an ESRI ASCII grid.
    pub fn to_esri_ascii(&self) -> String {
        let mut s = format!(
            "ncols {}\nnrows {}\nxllcorner {}\nyllcorner {}\ncellsize {}\nNODATA_value {}\n",
            self.ncols, self.nrows, self.xll_m, self.yll_m, self.cellsize_m, self.nodata
        );
        for r in 0..self.nrows {
            let row: Vec<String> = (0..self.ncols).map(|c| format!("{}", self.values[r * self.ncols + c])).collect();
            s.push_str(&row.join(" "));
            s.push('\n');
        }
        s
    }
}

impl Field for Raster {
    fn value(&self, x_m: f64, y_m: f64, _t: f64) -> f64 {
        let c = ((x_m - self.xll_m) / self.cellsize_m).floor();
        let r_from_south = ((y_m - self.yll_m) / self.cellsize_m).floor();
        if c < 0.0 || r_from_south < 0.0 || c >= self.ncols as f64 || r_from_south >= self.nrows as f64 {
            return self.outside_value;
        }
        let row = self.nrows - 1 - r_from_south as usize;
        let v = self.values[row * self.ncols + c as usize];
        if v == self.nodata {
            self.outside_value
        } else {
            v
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_samples() {
        let t = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 10\nNODATA_value -1\n1 2\n3 -1\n";
        let r = Raster::parse_esri_ascii(t).unwrap();
        assert_eq!(r.value(5.0, 15.0, 0.0), 1.0); // north-west
        assert_eq!(r.value(15.0, 15.0, 0.0), 2.0);
        assert_eq!(r.value(5.0, 5.0, 0.0), 3.0); // south-west
        assert_eq!(r.value(15.0, 5.0, 0.0), 0.0); // nodata
        assert_eq!(r.value(25.0, 5.0, 0.0), 0.0); // outside
        let back = Raster::parse_esri_ascii(&r.to_esri_ascii()).unwrap();
        assert_eq!(back, r);
    }

    #[test]
    fn rejects_bad_grids() {
        assert!(Raster::parse_esri_ascii("ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1\n").is_err());
        assert!(Raster::parse_esri_ascii("ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 0\n1\n").is_err());
        assert!(Raster::parse_esri_ascii("ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\nabc\n").is_err());
    }
}
