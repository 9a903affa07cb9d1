//! The ignition CSV: columns `x_m,y_m` (the landscape's projected metres) and optionally
//! `fire`, other columns ignored. The rows of one fire, in file order, are its ignition: one
//! row a point, three or more a ring in either orientation (closed or not); two rows would be
//! a line, which is refused.

use super::{check_xy, Builder, VectorFeatures};
use crate::error::Result;
use crate::text_input::{number, CsvTable};
use std::collections::BTreeMap;
use std::path::Path;

/// Read an ignition CSV.
pub fn read_ignition_csv(path: &Path) -> Result<VectorFeatures> {
    let bytes = super::read_bytes(path, crate::limits::MAX_VECTOR_BYTES, 4.0)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        crate::text_input::invalid(path, format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()))
    })?;
    parse(&text).finish(path)
}

fn parse(text: &str) -> Builder {
    let mut b = Builder::new();
    let Some(table) = CsvTable::parse(text, crate::limits::MAX_VECTOR_VERTICES, &mut b.problems) else { return b };
    let (Some(xc), Some(yc)) = (table.column("x_m"), table.column("y_m")) else {
        b.problems.at(1, format!("header: expected columns `x_m` and `y_m` (got {})", table.columns.join(",")));
        return b;
    };
    let fc = table.column("fire");
    // fire → (first line, vertices); BTreeMap keeps the fires in number order
    let mut fires: BTreeMap<u32, (Vec<usize>, Vec<crate::math::Point>)> = BTreeMap::new();
    for (line, f) in &table.rows {
        let fire = match fc.map(|c| f[c]) {
            None => 0,
            Some(t) => match t.parse::<u32>() {
                Ok(v) => v,
                Err(_) => {
                    b.problems.at(*line, format!("fire: expected a whole number in [0, {}], got `{t}`", u32::MAX));
                    continue;
                }
            },
        };
        let xy =
            number(f[xc], "x_m").and_then(|x| number(f[yc], "y_m").map(|y| (x, y))).and_then(|(x, y)| check_xy(x, y));
        match xy {
            Ok(p) => {
                let e = fires.entry(fire).or_default();
                e.0.push(*line);
                e.1.push(p);
            }
            Err(m) => b.problems.at(*line, m),
        }
        if b.problems.is_full() {
            return b;
        }
    }
    if !b.vertices(fires.values().map(|(_, v)| v.len()).sum(), "the file") {
        return b;
    }
    for (fire, (lines, pts)) in fires {
        if !b.feature(&format!("fire {fire}")) {
            break;
        }
        let place = format!("line {} (fire {fire})", lines[0]);
        match pts.len() {
            1 => b.point(fire, pts[0]),
            2 => b.problems.push(format!(
                "lines {} and {} (fire {fire}): two rows make a line, not an ignition; give one row (a point) or at \
                 least three (a ring)",
                lines[0], lines[1]
            )),
            _ => b.ring(fire, pts, &place),
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> std::result::Result<VectorFeatures, String> {
        parse(text).finish(Path::new("ign.csv")).map_err(|e| e.to_string())
    }

    #[test]
    fn points_and_rings_by_fire() {
        let v = read("fire,x_m,y_m,note\n1,10,20,a\n2,0,0,\n2,0,10,\n2,10,10,\n2,10,0,\n").unwrap();
        assert_eq!(v.points, vec![(1, crate::math::pt(10.0, 20.0))]);
        assert_eq!(v.rings.len(), 1);
        assert_eq!(v.rings[0].0, 2);
        assert!(crate::geometry::ring::is_ccw(&v.rings[0].1));
        // without a fire column every row is one fire
        let v = read("x_m,y_m\n0,0\n10,0\n10,10\n0,0\n").unwrap();
        assert_eq!(v.rings[0].1.len(), 3);
    }

    #[test]
    fn broken_files_name_the_line() {
        for (t, want) in [
            ("x_m,y_m\n0,0\n10,0\n", "lines 2 and 3 (fire 0): two rows make a line"),
            ("x,y\n0,0\n", "line 1: header: expected columns `x_m` and `y_m`"),
            ("x_m,y_m\n0,NaN\n", "line 2: y_m: expected a finite number"),
            ("x_m,y_m\n1e300,0\n", "line 2: coordinates (1e300, 0) must be finite"),
            ("fire,x_m,y_m\n-1,0,0\n", "line 2: fire: expected a whole number"),
            ("x_m,y_m\n0,0\n1,1\n2,2\n", "line 2 (fire 0): the ring has no area"),
            ("x_m,y_m\n", "no points, rings or lines"),
            ("5,5\n", "line 1: expected a header"),
        ] {
            let e = read(t).unwrap_err();
            assert!(e.starts_with("ign.csv:") && e.contains(want), "{t:?}: {e}");
        }
    }
}
