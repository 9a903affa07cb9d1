//! The structured definition every CRS input is read into and every CRS output is written
//! from: datum and ellipsoid, projection method and parameters. One model, so WKT, GeoKeys and
//! proj4 strings agree by construction.

/// The datums fire users meet, plus anything else as its ellipsoid (and Helmert shift if given).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Datum {
    Wgs84,
    /// NAD83: within about a metre of WGS84, taken as equal (as PROJ does without grids).
    Nad83,
    Nad27,
    Other {
        name: String,
        a_m: f64,
        inv_f: f64,
        towgs84: Option<Vec<f64>>,
    },
}

impl Datum {
    /// Semi-major axis, m, and inverse flattening (0 for a sphere).
    pub(crate) fn ellipsoid(&self) -> (f64, f64) {
        match self {
            Datum::Wgs84 => (6_378_137.0, 298.257223563),
            Datum::Nad83 => (6_378_137.0, 298.257222101),
            // Clarke 1866: b = 6 356 583.8 m.
            Datum::Nad27 => (6_378_206.4, 294.978_698_213_898),
            Datum::Other { a_m, inv_f, .. } => (*a_m, *inv_f),
        }
    }

    /// From a datum name as WKT writes it (OGC or ESRI), `None` when not one of ours.
    pub(crate) fn from_name(name: &str) -> Option<Datum> {
        match squash(name).trim_start_matches('d') {
            "wgs1984" | "wgs84" | "worldgeodeticsystem1984" => Some(Datum::Wgs84),
            "northamerican1983" | "northamericandatum1983" | "nad83" | "nad1983" => Some(Datum::Nad83),
            "northamerican1927" | "northamericandatum1927" | "nad27" | "nad1927" => Some(Datum::Nad27),
            _ => None,
        }
    }

    /// The geographic EPSG code of the datum, where there is one.
    pub(crate) fn geographic_epsg(&self) -> Option<u32> {
        match self {
            Datum::Wgs84 => Some(4326),
            Datum::Nad83 => Some(4269),
            Datum::Nad27 => Some(4267),
            Datum::Other { .. } => None,
        }
    }
}

/// Lower-case letters and digits only: how names are compared across WKT flavours.
pub(crate) fn squash(s: &str) -> String {
    s.chars().filter(|c| c.is_ascii_alphanumeric()).map(|c| c.to_ascii_lowercase()).collect()
}

/// Projection method and its parameters, degrees.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Method {
    LongLat,
    Albers {
        lat_1_deg: f64,
        lat_2_deg: f64,
        lat_0_deg: f64,
        lon_0_deg: f64,
    },
    TransverseMercator {
        lat_0_deg: f64,
        lon_0_deg: f64,
        k_0: f64,
    },
    /// Two standard parallels (2SP, k_0 = 1) or one with a scale (1SP: lat_1 = lat_2 = lat_0).
    LambertConformal {
        lat_1_deg: f64,
        lat_2_deg: f64,
        lat_0_deg: f64,
        lon_0_deg: f64,
        k_0: f64,
    },
    Mercator {
        lon_0_deg: f64,
        lat_ts_deg: f64,
        k_0: f64,
    },
    AzimuthalEquidistant {
        lat_0_deg: f64,
        lon_0_deg: f64,
    },
}

/// A whole CRS definition (linear unit always metre: other units are refused on input).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Def {
    pub(crate) datum: Datum,
    pub(crate) method: Method,
    pub(crate) x_0_m: f64,
    pub(crate) y_0_m: f64,
}

/// The message for a CRS in feet (or any non-metre unit).
pub(crate) fn not_metres(unit: &str) -> String {
    format!(
        "the CRS's linear unit is {unit}, not metres; firefront works in metres: reproject the data to a \
         metre-based CRS first (e.g. gdalwarp -t_srs EPSG:5070 or a UTM zone)"
    )
}

fn num(v: f64) -> String {
    // Shortest text that reads back to the same f64.
    format!("{v:?}").trim_end_matches(".0").to_string()
}

impl Def {
    /// A proj4 string for proj4rs.
    pub(crate) fn to_proj4(&self) -> String {
        let mut s = match &self.method {
            Method::LongLat => "+proj=longlat".to_string(),
            Method::Albers { lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg } => format!(
                "+proj=aea +lat_1={} +lat_2={} +lat_0={} +lon_0={}",
                num(*lat_1_deg),
                num(*lat_2_deg),
                num(*lat_0_deg),
                num(*lon_0_deg)
            ),
            Method::TransverseMercator { lat_0_deg, lon_0_deg, k_0 } => {
                format!("+proj=tmerc +lat_0={} +lon_0={} +k_0={}", num(*lat_0_deg), num(*lon_0_deg), num(*k_0))
            }
            Method::LambertConformal { lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg, k_0 } => format!(
                "+proj=lcc +lat_1={} +lat_2={} +lat_0={} +lon_0={} +k_0={}",
                num(*lat_1_deg),
                num(*lat_2_deg),
                num(*lat_0_deg),
                num(*lon_0_deg),
                num(*k_0)
            ),
            Method::Mercator { lon_0_deg, lat_ts_deg, k_0 } => {
                if *lat_ts_deg != 0.0 {
                    format!("+proj=merc +lon_0={} +lat_ts={}", num(*lon_0_deg), num(*lat_ts_deg))
                } else {
                    format!("+proj=merc +lon_0={} +k_0={}", num(*lon_0_deg), num(*k_0))
                }
            }
            Method::AzimuthalEquidistant { lat_0_deg, lon_0_deg } => {
                format!("+proj=aeqd +lat_0={} +lon_0={}", num(*lat_0_deg), num(*lon_0_deg))
            }
        };
        if self.method != Method::LongLat {
            s.push_str(&format!(" +x_0={} +y_0={}", num(self.x_0_m), num(self.y_0_m)));
        }
        match &self.datum {
            Datum::Wgs84 => s.push_str(" +datum=WGS84"),
            Datum::Nad83 => s.push_str(" +datum=NAD83"),
            Datum::Nad27 => s.push_str(" +datum=NAD27"),
            Datum::Other { a_m, inv_f, towgs84, .. } => {
                if *inv_f == 0.0 {
                    s.push_str(&format!(" +a={} +b={}", num(*a_m), num(*a_m)));
                } else {
                    s.push_str(&format!(" +a={} +rf={}", num(*a_m), num(*inv_f)));
                }
                if let Some(t) = towgs84 {
                    let t: Vec<String> = t.iter().map(|v| num(*v)).collect();
                    s.push_str(&format!(" +towgs84={}", t.join(",")));
                }
            }
        }
        if self.method != Method::LongLat {
            s.push_str(" +units=m");
        }
        s.push_str(" +no_defs");
        s
    }

    /// Read a proj4 string (as the EPSG table holds them). `Ok(None)`: a valid definition whose
    /// method this model does not cover (proj4rs may still run it); `Err`: one we refuse.
    pub(crate) fn from_proj4(s: &str) -> Result<Option<Def>, String> {
        let mut kv: Vec<(&str, &str)> = Vec::new();
        for tok in s.split_whitespace() {
            let tok = tok.trim_start_matches('+');
            let (k, v) = tok.split_once('=').unwrap_or((tok, ""));
            kv.push((k, v));
        }
        let get = |k: &str| kv.iter().find(|(kk, _)| *kk == k).map(|(_, v)| *v);
        let f = |k: &str, default: f64| -> Result<f64, String> {
            match get(k) {
                None => Ok(default),
                Some(v) => v.parse::<f64>().map_err(|_| format!("bad number for +{k}: {v:?}")),
            }
        };
        if let Some(u) = get("units") {
            if u != "m" {
                return Err(not_metres(u));
            }
        }
        if let Some(t) = get("to_meter") {
            if t.parse::<f64>().ok() != Some(1.0) {
                return Err(not_metres(&format!("{t} m")));
            }
        }
        // Grid shifts (3857's @null among them), other meridians and axes: left to proj4rs alone.
        if get("pm").is_some_and(|p| p != "greenwich" && p != "0") || get("axis").is_some() || get("nadgrids").is_some()
        {
            return Ok(None);
        }
        let datum = match get("datum") {
            Some("WGS84") => Datum::Wgs84,
            Some("NAD83") => Datum::Nad83,
            Some("NAD27") => Datum::Nad27,
            Some(_) => return Ok(None),
            None => {
                let (a_m, inv_f) = match get("ellps") {
                    Some("WGS84") => (6_378_137.0, 298.257223563),
                    Some("GRS80") => (6_378_137.0, 298.257222101),
                    Some("clrk66") => Datum::Nad27.ellipsoid(),
                    Some(_) => return Ok(None),
                    None => {
                        let a = f("a", f64::NAN)?;
                        if let Some(rf) = get("rf") {
                            (a, rf.parse::<f64>().map_err(|_| format!("bad number for +rf: {rf:?}"))?)
                        } else if let Some(b) = get("b") {
                            let b: f64 = b.parse().map_err(|_| format!("bad number for +b: {b:?}"))?;
                            (a, if b == a { 0.0 } else { a / (a - b) })
                        } else {
                            return Ok(None);
                        }
                    }
                };
                let towgs84 = match get("towgs84") {
                    Some(t) => {
                        let v: Result<Vec<f64>, _> = t.split(',').map(str::parse::<f64>).collect();
                        Some(v.map_err(|_| format!("bad +towgs84: {t:?}"))?)
                    }
                    None => None,
                };
                if !(a_m > 0.0) {
                    return Ok(None);
                }
                let name = get("ellps").unwrap_or("Unknown").to_string();
                Datum::Other { name, a_m, inv_f, towgs84 }
            }
        };
        let method = match get("proj") {
            Some("longlat") | Some("latlong") => Method::LongLat,
            Some("aea") => Method::Albers {
                lat_1_deg: f("lat_1", 0.0)?,
                lat_2_deg: f("lat_2", 0.0)?,
                lat_0_deg: f("lat_0", 0.0)?,
                lon_0_deg: f("lon_0", 0.0)?,
            },
            Some("tmerc") | Some("etmerc") => Method::TransverseMercator {
                lat_0_deg: f("lat_0", 0.0)?,
                lon_0_deg: f("lon_0", 0.0)?,
                k_0: f("k_0", f("k", 1.0)?)?,
            },
            Some("utm") => {
                let zone = f("zone", f64::NAN)?;
                if !(1.0..=60.0).contains(&zone) || zone.fract() != 0.0 {
                    return Err(format!("bad UTM zone {:?}", get("zone")));
                }
                let south = get("south").is_some();
                return Ok(Some(Def {
                    datum,
                    method: Method::TransverseMercator { lat_0_deg: 0.0, lon_0_deg: zone * 6.0 - 183.0, k_0: 0.9996 },
                    x_0_m: 500_000.0,
                    y_0_m: if south { 10_000_000.0 } else { 0.0 },
                }));
            }
            Some("lcc") => {
                let lat_1_deg = f("lat_1", 0.0)?;
                Method::LambertConformal {
                    lat_1_deg,
                    lat_2_deg: f("lat_2", lat_1_deg)?,
                    lat_0_deg: f("lat_0", lat_1_deg)?,
                    lon_0_deg: f("lon_0", 0.0)?,
                    k_0: f("k_0", f("k", 1.0)?)?,
                }
            }
            Some("merc") => Method::Mercator {
                lon_0_deg: f("lon_0", 0.0)?,
                lat_ts_deg: f("lat_ts", 0.0)?,
                k_0: f("k_0", f("k", 1.0)?)?,
            },
            Some("aeqd") => Method::AzimuthalEquidistant { lat_0_deg: f("lat_0", 0.0)?, lon_0_deg: f("lon_0", 0.0)? },
            _ => return Ok(None),
        };
        Ok(Some(Def { datum, method, x_0_m: f("x_0", 0.0)?, y_0_m: f("y_0", 0.0)? }))
    }

    /// Parameters compared with a tolerance (for recognising an EPSG definition in a WKT).
    pub(crate) fn close_to(&self, o: &Def) -> bool {
        fn v(d: &Def) -> Vec<f64> {
            let (a, rf) = d.datum.ellipsoid();
            let mut p = vec![a, rf, d.x_0_m, d.y_0_m];
            p.extend(match d.method {
                Method::LongLat => vec![],
                Method::Albers { lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg } => {
                    vec![lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg]
                }
                Method::TransverseMercator { lat_0_deg, lon_0_deg, k_0 } => vec![lat_0_deg, lon_0_deg, k_0],
                Method::LambertConformal { lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg, k_0 } => {
                    vec![lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg, k_0]
                }
                Method::Mercator { lon_0_deg, lat_ts_deg, k_0 } => vec![lon_0_deg, lat_ts_deg, k_0],
                Method::AzimuthalEquidistant { lat_0_deg, lon_0_deg } => vec![lat_0_deg, lon_0_deg],
            });
            p
        }
        // Datums compare by ellipsoid and shift to WGS84, not by name: RGF93 is GRS80 with a
        // null shift whatever a WKT calls it.
        fn shift(d: &Datum) -> Option<Vec<f64>> {
            match d {
                Datum::Wgs84 | Datum::Nad83 => Some(vec![0.0; 7]),
                Datum::Nad27 => None,
                Datum::Other { towgs84: Some(t), .. } => {
                    let mut t = t.clone();
                    t.resize(7, 0.0);
                    Some(t)
                }
                Datum::Other { towgs84: None, .. } => None,
            }
        }
        let same_datum = match (&self.datum, &o.datum) {
            (Datum::Nad27, Datum::Nad27) => true,
            (Datum::Other { towgs84: None, .. }, Datum::Other { towgs84: None, .. }) => true,
            (a, b) => shift(a).is_some() && shift(a) == shift(b),
        };
        same_datum
            && std::mem::discriminant(&self.method) == std::mem::discriminant(&o.method)
            && v(self).iter().zip(v(o)).all(|(a, b)| (a - b).abs() <= 1e-9 * a.abs().max(1.0))
    }
}
