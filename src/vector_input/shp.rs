//! ESRI shapefiles (`.shp`), as FARSITE users keep ignitions and barriers: point, multipoint,
//! polyline and polygon shapes (their Z and M forms too, x and y read), decoded by the
//! `shapefile` crate. The coordinates are the file's own CRS; the `.prj` beside it is handed
//! back as text ([`VectorFeatures::crs_wkt`]) for the caller to compare with the landscape's.
//! Attributes (`.dbf`) are not read; polygon holes are dropped with a notice.
//!
//! Before the crate sees the bytes, every record is walked here: the crate sizes its vectors
//! from the counts a record declares, so a hostile count could exhaust memory or panic. A
//! record is handed on only when its counts fit inside its own length.

use super::{check_xy, Builder, VectorFeatures};
use crate::error::Result;
use shapefile::{PolygonRing, Shape};
use std::path::Path;

/// Read a `.shp` (the `.shx` is not needed; a `.prj` beside it is read when present).
pub fn read_shapefile(path: &Path) -> Result<VectorFeatures> {
    let bytes = super::read_bytes(path, crate::limits::MAX_VECTOR_BYTES, 4.0)?;
    let mut b = Builder::new();
    if let Err(m) = validate(&bytes) {
        b.problems.push(m);
        return b.finish(path);
    }
    decode(&bytes, &mut b);
    let prj = path.with_extension("prj");
    if prj.is_file() {
        b.out.crs_wkt = Some(crate::budget::read_text_limited(&prj, 1 << 20)?.trim().to_string());
    } else {
        b.out.notices.push(format!("no {} beside it: the coordinates' CRS is unknown", prj.display()));
    }
    b.finish(path)
}

fn be_i32(b: &[u8], at: usize) -> Option<i64> {
    Some(i64::from(i32::from_be_bytes(b.get(at..at + 4)?.try_into().ok()?)))
}

fn le_i32(b: &[u8], at: usize) -> Option<i64> {
    Some(i64::from(i32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?)))
}

/// Check the header and every record's declared sizes against the bytes (see the module doc).
fn validate(bytes: &[u8]) -> std::result::Result<(), String> {
    if bytes.len() < 100 || be_i32(bytes, 0) != Some(9994) {
        return Err("not an ESRI shapefile (expected file code 9994 in a 100-byte header)".into());
    }
    let declared = be_i32(bytes, 24).unwrap_or(0) * 2;
    if declared < 100 || declared as u64 > bytes.len() as u64 {
        return Err(format!("the header declares {declared} bytes, the file has {}", bytes.len()));
    }
    let end = declared as usize;
    let mut at = 100usize;
    let mut index = 0usize;
    let mut vertices: i64 = 0;
    while at < end {
        let place = format!("shape {index} (byte {at})");
        let len = be_i32(bytes, at + 4).filter(|l| *l >= 2).ok_or(format!("{place}: truncated record header"))? * 2;
        let start = at + 8;
        if start as i64 + len > end as i64 {
            return Err(format!("{place}: the record's {len} bytes run past the end of the file"));
        }
        let rec = &bytes[start..start + len as usize];
        let kind = le_i32(rec, 0).unwrap_or(-1);
        let count = |off: usize, name: &str| -> std::result::Result<i64, String> {
            le_i32(rec, off).filter(|n| *n >= 0).ok_or(format!("{place}: {name} missing or negative"))
        };
        match kind {
            0 | 1 | 11 | 21 => vertices += 1,
            3 | 5 | 13 | 15 | 23 | 25 => {
                let parts = count(36, "number of parts")?;
                let points = count(40, "number of points")?;
                if 44 + 4 * parts + 16 * points > len {
                    return Err(format!(
                        "{place}: {parts} parts and {points} points do not fit in the record's {len} bytes"
                    ));
                }
                let mut prev = 0;
                for k in 0..parts as usize {
                    let p = le_i32(rec, 44 + 4 * k).unwrap_or(-1);
                    if (k == 0 && p != 0) || p < prev || p > points {
                        return Err(format!(
                            "{place}: part {k} starts at point {p}, expected 0 and increasing up to {points}"
                        ));
                    }
                    prev = p;
                }
                vertices += points;
            }
            8 | 18 | 28 => {
                let points = count(36, "number of points")?;
                if 40 + 16 * points > len {
                    return Err(format!("{place}: {points} points do not fit in the record's {len} bytes"));
                }
                vertices += points;
            }
            31 => {
                return Err(format!(
                    "{place}: multipatch shapes are not supported (expected points, lines or polygons)"
                ))
            }
            k => return Err(format!("{place}: unknown shape type {k}")),
        }
        if vertices > crate::limits::MAX_VECTOR_VERTICES as i64 {
            return Err(format!(
                "{place}: more than {} vertices in all (the most an ignition or barrier file may hold)",
                crate::limits::MAX_VECTOR_VERTICES
            ));
        }
        at = start + len as usize;
        index += 1;
    }
    Ok(())
}

/// Decode the (validated) shapes into `b`; the fire number is the shape's index.
fn decode(bytes: &[u8], b: &mut Builder) {
    let mut reader = match shapefile::ShapeReader::new(std::io::Cursor::new(bytes)) {
        Ok(r) => r,
        Err(e) => {
            b.problems.push(format!("not a readable shapefile: {e}"));
            return;
        }
    };
    let mut holes = 0usize;
    for (i, shape) in reader.iter_shapes().enumerate() {
        let place = format!("shape {i}");
        if b.full() || !b.feature(&place) {
            break;
        }
        let fire = i as u32;
        let shape = match shape {
            Ok(s) => s,
            Err(e) => {
                b.problems.push(format!("{place}: {e}"));
                break;
            }
        };
        // (x, y) of each part, and what the parts are
        let (parts, kind): (Vec<Vec<(f64, f64)>>, Kind) = match shape {
            Shape::NullShape => continue,
            Shape::Point(p) => (vec![vec![(p.x, p.y)]], Kind::Points),
            Shape::PointM(p) => (vec![vec![(p.x, p.y)]], Kind::Points),
            Shape::PointZ(p) => (vec![vec![(p.x, p.y)]], Kind::Points),
            Shape::Multipoint(m) => (m.points().iter().map(|p| vec![(p.x, p.y)]).collect(), Kind::Points),
            Shape::MultipointM(m) => (m.points().iter().map(|p| vec![(p.x, p.y)]).collect(), Kind::Points),
            Shape::MultipointZ(m) => (m.points().iter().map(|p| vec![(p.x, p.y)]).collect(), Kind::Points),
            Shape::Polyline(l) => {
                (l.parts().iter().map(|p| p.iter().map(|q| (q.x, q.y)).collect()).collect(), Kind::Lines)
            }
            Shape::PolylineM(l) => {
                (l.parts().iter().map(|p| p.iter().map(|q| (q.x, q.y)).collect()).collect(), Kind::Lines)
            }
            Shape::PolylineZ(l) => {
                (l.parts().iter().map(|p| p.iter().map(|q| (q.x, q.y)).collect()).collect(), Kind::Lines)
            }
            Shape::Polygon(g) => rings_of(g.rings(), |q| (q.x, q.y)),
            Shape::PolygonM(g) => rings_of(g.rings(), |q| (q.x, q.y)),
            Shape::PolygonZ(g) => rings_of(g.rings(), |q| (q.x, q.y)),
            Shape::Multipatch(_) => {
                b.problems.push(format!("{place}: multipatch shapes are not supported"));
                continue;
            }
        };
        let mut pts = Vec::with_capacity(parts.len());
        for (k, part) in parts.iter().enumerate() {
            let mut v = Vec::with_capacity(part.len());
            for &(x, y) in part {
                match check_xy(x, y) {
                    Ok(p) => v.push(p),
                    Err(m) => {
                        b.problems.push(format!("{place} part {k}: {m}"));
                        break;
                    }
                }
            }
            pts.push(v);
        }
        match kind {
            // each part is one point
            Kind::Points => pts.into_iter().filter_map(|v| v.first().copied()).for_each(|p| b.point(fire, p)),
            Kind::Lines => {
                for (k, v) in pts.into_iter().enumerate() {
                    b.line(fire, v, &format!("{place} part {k}"));
                }
            }
            Kind::Rings(flags) => {
                for (k, (v, outer)) in pts.into_iter().zip(flags).enumerate() {
                    if outer {
                        b.ring(fire, v, &format!("{place} ring {k}"));
                    } else {
                        holes += 1;
                    }
                }
            }
        }
    }
    if holes > 0 {
        b.out.notices.push(format!("{holes} polygon hole(s) ignored (only outer rings are read)"));
    }
}

/// What the parts of a shape are.
enum Kind {
    Points,
    Lines,
    /// Polygon rings, each flagged outer (true) or hole.
    Rings(Vec<bool>),
}

/// A polygon's rings as (x, y) lists and their outer/hole flags. ESRI's rule makes outer
/// rings clockwise and holes counter-clockwise, each hole after its outer ring; a ring the
/// crate calls a hole before any outer ring has none to be a hole of, so it is read as an
/// outer ring drawn the other way round (FARSITE's own example ignitions are drawn so).
fn rings_of<P>(rings: &[PolygonRing<P>], xy: impl Fn(&P) -> (f64, f64)) -> (Vec<Vec<(f64, f64)>>, Kind) {
    let mut parts = Vec::with_capacity(rings.len());
    let mut flags = Vec::with_capacity(rings.len());
    let mut outer_seen = false;
    for r in rings {
        let (pts, outer) = match r {
            PolygonRing::Outer(p) => (p, true),
            PolygonRing::Inner(p) => (p, !outer_seen),
        };
        outer_seen |= outer;
        parts.push(pts.iter().map(&xy).collect());
        flags.push(outer);
    }
    (parts, Kind::Rings(flags))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hostile_headers_are_refused_before_decoding() {
        assert!(validate(b"short").unwrap_err().contains("not an ESRI shapefile"));
        let mut h = vec![0u8; 100];
        h[0..4].copy_from_slice(&9994i32.to_be_bytes());
        h[24..28].copy_from_slice(&1000i32.to_be_bytes());
        assert!(validate(&h).unwrap_err().contains("declares 2000 bytes"));
        // a polyline record that claims 2^30 points
        h[24..28].copy_from_slice(&((100 + 8 + 48) / 2i32).to_be_bytes());
        let mut rec = Vec::new();
        rec.extend_from_slice(&1i32.to_be_bytes());
        rec.extend_from_slice(&(48 / 2i32).to_be_bytes());
        rec.extend_from_slice(&3i32.to_le_bytes());
        rec.extend_from_slice(&[0u8; 32]);
        rec.extend_from_slice(&1i32.to_le_bytes());
        rec.extend_from_slice(&(1i32 << 30).to_le_bytes());
        rec.extend_from_slice(&0i32.to_le_bytes());
        let mut f = h.clone();
        f.extend_from_slice(&rec);
        assert!(validate(&f).unwrap_err().contains("do not fit"), "{:?}", validate(&f));
    }
}
