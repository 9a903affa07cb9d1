//! WKT1 (OGC and ESRI flavours, as `.prj` files hold them): a small tree parser, the reading of
//! PROJCS/GEOGCS into a [`Def`], and the ESRI writer.

use super::def::{not_metres, squash, Datum, Def, Method};

/// Refuse inputs larger than any real `.prj` (they are a few hundred bytes) before parsing.
const MAX_WKT_BYTES: usize = 64 * 1024;
/// Nesting deeper than WKT1 ever goes is refused (no unbounded recursion on hostile input).
const MAX_DEPTH: usize = 16;

#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Arg {
    Str(String),
    Num(f64),
    Word(String),
    Node(Node),
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Node {
    pub(crate) name: String,
    pub(crate) args: Vec<Arg>,
}

impl Node {
    fn child<'a>(&'a self, name: &'a str) -> Option<&'a Node> {
        self.children(name).next()
    }
    fn children<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Node> + 'a {
        self.args.iter().filter_map(move |a| match a {
            Arg::Node(n) if n.name.eq_ignore_ascii_case(name) => Some(n),
            _ => None,
        })
    }
    fn str_arg(&self, i: usize) -> Option<&str> {
        match self.args.get(i) {
            Some(Arg::Str(s)) => Some(s),
            _ => None,
        }
    }
    fn num_arg(&self, i: usize) -> Option<f64> {
        match self.args.get(i) {
            Some(Arg::Num(v)) => Some(*v),
            _ => None,
        }
    }
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn err(&self, what: &str) -> String {
        format!("bad WKT at byte {}: {what}", self.i)
    }
    fn node(&mut self, depth: usize) -> Result<Node, String> {
        if depth > MAX_DEPTH {
            return Err(self.err("nested too deep"));
        }
        self.ws();
        let start = self.i;
        while self.i < self.s.len() && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_') {
            self.i += 1;
        }
        if self.i == start {
            return Err(self.err("expected a keyword such as PROJCS or GEOGCS"));
        }
        let name = String::from_utf8_lossy(&self.s[start..self.i]).into_owned();
        self.ws();
        let close = match self.s.get(self.i) {
            Some(b'[') => b']',
            Some(b'(') => b')',
            _ => return Err(self.err(&format!("expected [ after {name}"))),
        };
        self.i += 1;
        let mut args = Vec::new();
        loop {
            self.ws();
            match self.s.get(self.i) {
                None => return Err(self.err(&format!("{name}[ is not closed"))),
                Some(&c) if c == close && args.is_empty() => {
                    self.i += 1;
                    break;
                }
                _ => {}
            }
            args.push(self.arg(depth)?);
            self.ws();
            match self.s.get(self.i) {
                Some(b',') => self.i += 1,
                Some(&c) if c == close => {
                    self.i += 1;
                    break;
                }
                _ => return Err(self.err(&format!("expected , or closing bracket in {name}"))),
            }
        }
        Ok(Node { name, args })
    }
    fn arg(&mut self, depth: usize) -> Result<Arg, String> {
        match self.s.get(self.i) {
            Some(b'"') => {
                self.i += 1;
                let mut out = Vec::new();
                loop {
                    match self.s.get(self.i) {
                        None => return Err(self.err("unterminated string")),
                        // WKT escapes a quote by doubling it.
                        Some(b'"') if self.s.get(self.i + 1) == Some(&b'"') => {
                            out.push(b'"');
                            self.i += 2;
                        }
                        Some(b'"') => {
                            self.i += 1;
                            break;
                        }
                        Some(&c) => {
                            out.push(c);
                            self.i += 1;
                        }
                    }
                }
                Ok(Arg::Str(String::from_utf8_lossy(&out).into_owned()))
            }
            Some(c) if c.is_ascii_digit() || *c == b'-' || *c == b'+' || *c == b'.' => {
                let start = self.i;
                while self.i < self.s.len() && matches!(self.s[self.i], b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E')
                {
                    self.i += 1;
                }
                let t = String::from_utf8_lossy(&self.s[start..self.i]).into_owned();
                t.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .map(Arg::Num)
                    .ok_or_else(|| self.err(&format!("bad number {t:?}")))
            }
            _ => {
                // A bare word (EAST, NORTH) or a nested node.
                let save = self.i;
                while self.i < self.s.len() && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_') {
                    self.i += 1;
                }
                let word_end = self.i;
                self.ws();
                if matches!(self.s.get(self.i), Some(b'[') | Some(b'(')) {
                    self.i = save;
                    Ok(Arg::Node(self.node(depth + 1)?))
                } else if word_end > save {
                    Ok(Arg::Word(String::from_utf8_lossy(&self.s[save..word_end]).into_owned()))
                } else {
                    Err(self.err("expected a value"))
                }
            }
        }
    }
}

/// Parse WKT text into its tree.
pub(crate) fn parse(text: &str) -> Result<Node, String> {
    if text.len() > MAX_WKT_BYTES {
        return Err(format!("WKT is {} bytes, more than any CRS definition ({MAX_WKT_BYTES})", text.len()));
    }
    let text = text.trim_start_matches('\u{feff}');
    let mut p = Parser { s: text.as_bytes(), i: 0 };
    let n = p.node(0)?;
    p.ws();
    if p.i != p.s.len() {
        return Err(p.err("text after the closing bracket"));
    }
    Ok(n)
}

/// A WKT1 tree → (name, definition, EPSG code named in its top-level AUTHORITY).
pub(crate) fn to_def(n: &Node) -> Result<(String, Def, Option<u32>), String> {
    let name = n.str_arg(0).unwrap_or("unnamed").to_string();
    let top = n.name.to_ascii_uppercase();
    let authority = n
        .child("AUTHORITY")
        .filter(|a| a.str_arg(0).is_some_and(|s| s.eq_ignore_ascii_case("EPSG")))
        .and_then(|a| a.str_arg(1).and_then(|c| c.trim().parse::<u32>().ok()).or(a.num_arg(1).map(|v| v as u32)));
    match top.as_str() {
        "GEOGCS" => Ok((name, Def { datum: geogcs(n)?, method: Method::LongLat, x_0_m: 0.0, y_0_m: 0.0 }, authority)),
        "PROJCS" => {
            let g = n.child("GEOGCS").ok_or("PROJCS has no GEOGCS")?;
            let datum = geogcs(g)?;
            if let Some(u) = n.child("UNIT") {
                let f = u.num_arg(1).ok_or("PROJCS UNIT has no factor")?;
                if (f - 1.0).abs() > 1e-12 {
                    return Err(not_metres(&format!("{} ({f} m)", u.str_arg(0).unwrap_or("?"))));
                }
            }
            let proj = n.child("PROJECTION").and_then(|p| p.str_arg(0)).ok_or("PROJCS has no PROJECTION")?;
            let params: Vec<(String, f64)> =
                n.children("PARAMETER").filter_map(|p| Some((squash(p.str_arg(0)?), p.num_arg(1)?))).collect();
            let p = |names: &[&str], default: f64| -> f64 {
                names.iter().find_map(|k| params.iter().find(|(n, _)| n == k).map(|(_, v)| *v)).unwrap_or(default)
            };
            let lon_0 =
                p(&["centralmeridian", "longitudeofcenter", "longitudeoforigin", "longitudeofnaturalorigin"], 0.0);
            let lat_0 = p(&["latitudeoforigin", "latitudeofcenter", "latitudeofnaturalorigin"], 0.0);
            let k_0 = p(&["scalefactor", "scalefactoratnaturalorigin"], 1.0);
            let lat_1 = p(&["standardparallel1"], lat_0);
            let method = match squash(proj).as_str() {
                "albers" | "albersconicequalarea" => Method::Albers {
                    lat_1_deg: lat_1,
                    lat_2_deg: p(&["standardparallel2"], lat_1),
                    lat_0_deg: lat_0,
                    lon_0_deg: lon_0,
                },
                "transversemercator" | "gausskruger" => {
                    Method::TransverseMercator { lat_0_deg: lat_0, lon_0_deg: lon_0, k_0 }
                }
                "lambertconformalconic" | "lambertconformalconic2sp" | "lambertconformalconic1sp" => {
                    Method::LambertConformal {
                        lat_1_deg: lat_1,
                        lat_2_deg: p(&["standardparallel2"], lat_1),
                        lat_0_deg: lat_0,
                        lon_0_deg: lon_0,
                        k_0,
                    }
                }
                "mercator" | "mercator1sp" | "mercator2sp" => {
                    Method::Mercator { lon_0_deg: lon_0, lat_ts_deg: p(&["standardparallel1"], 0.0), k_0 }
                }
                "azimuthalequidistant" => Method::AzimuthalEquidistant { lat_0_deg: lat_0, lon_0_deg: lon_0 },
                _ => {
                    return Err(format!(
                        "projection {proj:?} is not supported (supported: Albers, Transverse Mercator/UTM, \
                         Lambert Conformal Conic, Mercator, Azimuthal Equidistant; or give an EPSG code)"
                    ))
                }
            };
            let d = Def { datum, method, x_0_m: p(&["falseeasting"], 0.0), y_0_m: p(&["falsenorthing"], 0.0) };
            Ok((name, d, authority))
        }
        // A compound CRS (horizontal + vertical): the horizontal part is the map CRS.
        "COMPD_CS" => {
            let h = n
                .args
                .iter()
                .find_map(|a| match a {
                    Arg::Node(c) if c.name.eq_ignore_ascii_case("PROJCS") || c.name.eq_ignore_ascii_case("GEOGCS") => {
                        Some(c)
                    }
                    _ => None,
                })
                .ok_or("COMPD_CS has no PROJCS or GEOGCS")?;
            to_def(h)
        }
        "PROJCRS" | "GEOGCRS" | "GEODCRS" | "BOUNDCRS" | "COMPOUNDCRS" => {
            Err(format!("{top}: WKT2 is not read; give WKT1 (gdalsrsinfo -o wkt1 or -o wkt_esri) or an EPSG code"))
        }
        _ => Err(format!("WKT starts with {top:?}; expected PROJCS or GEOGCS")),
    }
}

fn geogcs(g: &Node) -> Result<Datum, String> {
    if let Some(pm) = g.child("PRIMEM") {
        if pm.num_arg(1).is_some_and(|v| v != 0.0) {
            return Err(format!("prime meridian {:?} is not Greenwich; not supported", pm.str_arg(0).unwrap_or("?")));
        }
    }
    let d = g.child("DATUM").ok_or("GEOGCS has no DATUM")?;
    let dname = d.str_arg(0).unwrap_or("");
    let sph = d.child("SPHEROID").or_else(|| d.child("ELLIPSOID"));
    let towgs84: Option<Vec<f64>> = d
        .child("TOWGS84")
        .map(|t| t.args.iter().filter_map(|a| if let Arg::Num(v) = a { Some(*v) } else { None }).collect());
    if let Some(known) = Datum::from_name(dname) {
        return Ok(known);
    }
    let sph = sph.ok_or_else(|| format!("datum {dname:?} has no SPHEROID"))?;
    let a_m = sph.num_arg(1).filter(|a| *a > 1e6 && *a < 1e8).ok_or("SPHEROID has no valid semi-major axis")?;
    let inv_f = sph.num_arg(2).filter(|f| *f == 0.0 || *f > 1.0).ok_or("SPHEROID has no valid inverse flattening")?;
    Ok(Datum::Other { name: dname.to_string(), a_m, inv_f, towgs84 })
}

fn n(v: f64) -> String {
    // ESRI writes "0.0", "6378137.0": Rust's shortest round-trip form does the same.
    format!("{v:?}")
}

/// ESRI-flavour WKT1 of a definition, one line, as `.prj` files hold it.
pub(crate) fn esri(name: &str, d: &Def) -> String {
    let (a_m, inv_f) = d.datum.ellipsoid();
    let (gcs, dat, sph) = match &d.datum {
        Datum::Wgs84 => ("GCS_WGS_1984".into(), "D_WGS_1984".into(), "WGS_1984".into()),
        Datum::Nad83 => ("GCS_North_American_1983".into(), "D_North_American_1983".into(), "GRS_1980".into()),
        Datum::Nad27 => ("GCS_North_American_1927".into(), "D_North_American_1927".into(), "Clarke_1866".into()),
        Datum::Other { name, .. } => {
            let base = esri_name(name.trim_start_matches("D_"));
            (format!("GCS_{base}"), format!("D_{base}"), format!("{base}_Spheroid"))
        }
    };
    let geog = format!(
        "GEOGCS[\"{gcs}\",DATUM[\"{dat}\",SPHEROID[\"{sph}\",{},{}]],PRIMEM[\"Greenwich\",0.0],\
         UNIT[\"Degree\",0.0174532925199433]]",
        n(a_m),
        n(inv_f)
    );
    let (proj, params): (&str, Vec<(&str, f64)>) = match d.method {
        Method::LongLat => return geog,
        Method::Albers { lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg } => (
            "Albers",
            vec![
                ("Central_Meridian", lon_0_deg),
                ("Standard_Parallel_1", lat_1_deg),
                ("Standard_Parallel_2", lat_2_deg),
                ("Latitude_Of_Origin", lat_0_deg),
            ],
        ),
        Method::TransverseMercator { lat_0_deg, lon_0_deg, k_0 } => (
            "Transverse_Mercator",
            vec![("Central_Meridian", lon_0_deg), ("Scale_Factor", k_0), ("Latitude_Of_Origin", lat_0_deg)],
        ),
        Method::LambertConformal { lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg, k_0 } => (
            "Lambert_Conformal_Conic",
            vec![
                ("Central_Meridian", lon_0_deg),
                ("Standard_Parallel_1", lat_1_deg),
                ("Standard_Parallel_2", lat_2_deg),
                ("Scale_Factor", k_0),
                ("Latitude_Of_Origin", lat_0_deg),
            ],
        ),
        Method::Mercator { lon_0_deg, lat_ts_deg, k_0 } => {
            if lat_ts_deg != 0.0 || k_0 == 1.0 {
                ("Mercator", vec![("Central_Meridian", lon_0_deg), ("Standard_Parallel_1", lat_ts_deg)])
            } else {
                ("Mercator", vec![("Central_Meridian", lon_0_deg), ("Scale_Factor", k_0)])
            }
        }
        Method::AzimuthalEquidistant { lat_0_deg, lon_0_deg } => {
            ("Azimuthal_Equidistant", vec![("Central_Meridian", lon_0_deg), ("Latitude_Of_Origin", lat_0_deg)])
        }
    };
    let mut s = format!("PROJCS[\"{}\",{geog},PROJECTION[\"{proj}\"]", esri_name(name));
    s.push_str(&format!(",PARAMETER[\"False_Easting\",{}],PARAMETER[\"False_Northing\",{}]", n(d.x_0_m), n(d.y_0_m)));
    for (k, v) in params {
        s.push_str(&format!(",PARAMETER[\"{k}\",{}]", n(v)));
    }
    s.push_str(",UNIT[\"Meter\",1.0]]");
    s
}

/// ESRI names use underscores, no quotes or brackets.
fn esri_name(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
            out.push(c);
        } else if !out.ends_with('_') && !out.is_empty() {
            out.push('_');
        }
    }
    let out = out.trim_end_matches('_').to_string();
    if out.is_empty() {
        "Unnamed".into()
    } else {
        out
    }
}
