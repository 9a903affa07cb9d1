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
    /// Read an ESRI ASCII grid. Every problem names the file and the header key or line.
    pub fn read_esri_ascii(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read { path: path.to_path_buf(), source })?;
        Self::parse_esri_ascii(&text)
            .map_err(|msg| Error::Invalid { path: path.display().to_string(), problems: vec![msg] })
    }

    /// Parse the text of an ESRI ASCII grid.
    pub fn parse_esri_ascii(text: &str) -> std::result::Result<Self, String> {
        let mut header = std::collections::HashMap::new();
        let mut lines = text.lines().enumerate().peekable();
        while let Some((_, line)) = lines.peek() {
            let mut it = line.split_whitespace();
            let Some(key) = it.next() else {
                lines.next();
                continue;
            };
            if key.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
                let (no, _) = lines.next().unwrap();
                let val = it.next().ok_or(format!("line {}: header `{key}` has no value", no + 1))?;
                let v: f64 = val
                    .parse()
                    .map_err(|_| format!("line {}: header `{key}`: expected a number, got `{val}`", no + 1))?;
                header.insert(key.to_ascii_lowercase(), v);
            } else {
                break;
            }
        }
        let get = |k: &str| header.get(k).copied().ok_or(format!("missing header `{k}`"));
        let ncols = get("ncols")?;
        let nrows = get("nrows")?;
        if ncols < 1.0 || nrows < 1.0 || ncols.fract() != 0.0 || nrows.fract() != 0.0 {
            return Err(format!("ncols and nrows must be positive integers (got {ncols}, {nrows})"));
        }
        let cellsize = get("cellsize")?;
        if !(cellsize > 0.0 && cellsize.is_finite()) {
            return Err(format!("cellsize: must be > 0 (got {cellsize})"));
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
        let mut values = Vec::with_capacity(ncols * nrows);
        for (no, line) in lines {
            for tok in line.split_whitespace() {
                let v: f64 = tok.parse().map_err(|_| format!("line {}: expected a number, got `{tok}`", no + 1))?;
                if v.is_nan() {
                    return Err(format!("line {}: NaN is not a valid cell value (use NODATA_value)", no + 1));
                }
                values.push(v);
            }
        }
        if values.len() != ncols * nrows {
            return Err(format!("expected {} cell values (ncols × nrows), found {}", ncols * nrows, values.len()));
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
