//! GeoTIFF GeoKeys (GeoTIFF 1.0 / OGC 19-008): reading an EPSG code or a user-defined
//! projection into a [`Def`], and writing one back.

use super::def::{not_metres, Datum, Def, Method};
use super::GeoKeys;

// Key ids (OGC GeoTIFF standard, Annex: GeoKey list).
const GT_MODEL_TYPE: u16 = 1024;
const GT_RASTER_TYPE: u16 = 1025;
const GT_CITATION: u16 = 1026;
const GEOGRAPHIC_TYPE: u16 = 2048;
const GEOG_CITATION: u16 = 2049;
const GEOG_DATUM: u16 = 2050;
const GEOG_PRIME_MERIDIAN: u16 = 2051;
const GEOG_ANGULAR_UNITS: u16 = 2054;
const GEOG_ELLIPSOID: u16 = 2056;
const GEOG_SEMI_MAJOR: u16 = 2057;
const GEOG_SEMI_MINOR: u16 = 2058;
const GEOG_INV_FLATTENING: u16 = 2059;
const PROJECTED_CS_TYPE: u16 = 3072;
const PCS_CITATION: u16 = 3073;
const PROJECTION: u16 = 3074;
const PROJ_COORD_TRANS: u16 = 3075;
const PROJ_LINEAR_UNITS: u16 = 3076;
const PROJ_LINEAR_UNIT_SIZE: u16 = 3077;
const STD_PARALLEL_1: u16 = 3078;
const STD_PARALLEL_2: u16 = 3079;
const NAT_ORIGIN_LONG: u16 = 3080;
const NAT_ORIGIN_LAT: u16 = 3081;
const FALSE_EASTING: u16 = 3082;
const FALSE_NORTHING: u16 = 3083;
const FALSE_ORIGIN_LONG: u16 = 3084;
const FALSE_ORIGIN_LAT: u16 = 3085;
const FALSE_ORIGIN_EASTING: u16 = 3086;
const FALSE_ORIGIN_NORTHING: u16 = 3087;
const CENTER_LONG: u16 = 3088;
const CENTER_LAT: u16 = 3089;
const CENTER_EASTING: u16 = 3090;
const CENTER_NORTHING: u16 = 3091;
const SCALE_AT_NAT_ORIGIN: u16 = 3092;
const SCALE_AT_CENTER: u16 = 3093;

const USER_DEFINED: u16 = 32767;
const TAG_DOUBLES: u16 = 34736;
const TAG_ASCII: u16 = 34737;

// ProjCoordTransGeoKey codes.
const CT_TRANSVERSE_MERCATOR: u16 = 1;
const CT_MERCATOR: u16 = 7;
const CT_LCC_2SP: u16 = 8;
const CT_LCC_1SP: u16 = 9;
const CT_ALBERS: u16 = 11;
const CT_AZIMUTHAL_EQUIDISTANT: u16 = 12;

// Units.
const LINEAR_METRE: u16 = 9001;
const ANGULAR_RADIAN: u16 = 9101;
const ANGULAR_DEGREE: u16 = 9102;

/// What a GeoKey directory says, as far as the CRS goes.
pub(crate) enum Parsed {
    /// An EPSG code (projected or geographic) to look up.
    Epsg(u32),
    /// A user-defined definition, with a citation as its name.
    User(String, Def),
}

enum Value {
    Short(u16),
    Doubles(Vec<f64>),
    Ascii(String),
}

fn entries(k: &GeoKeys) -> Result<Vec<(u16, Value)>, String> {
    let d = &k.directory;
    if d.len() < 4 {
        return Err(format!("GeoKey directory has {} values, fewer than its 4-value header", d.len()));
    }
    if d[0] != 1 {
        return Err(format!("GeoKey directory version {} (expected 1)", d[0]));
    }
    let count = d[3] as usize;
    if d.len() < 4 + 4 * count {
        return Err(format!("GeoKey directory declares {count} keys but holds {}", (d.len() - 4) / 4));
    }
    let mut out = Vec::with_capacity(count);
    for e in d[4..4 + 4 * count].chunks_exact(4) {
        let (id, loc, n, off) = (e[0], e[1], e[2] as usize, e[3] as usize);
        let v = match loc {
            0 => Value::Short(e[3]),
            TAG_DOUBLES => Value::Doubles(
                k.doubles
                    .get(off..off + n)
                    .ok_or_else(|| format!("GeoKey {id} points past the end of GeoDoubleParams"))?
                    .to_vec(),
            ),
            TAG_ASCII => Value::Ascii(
                k.ascii
                    .get(off..off + n)
                    .ok_or_else(|| format!("GeoKey {id} points past the end of GeoAsciiParams"))?
                    .trim_end_matches(['|', '\0'])
                    .to_string(),
            ),
            // Values kept in the directory itself (34735) or elsewhere: not CRS keys we use.
            _ => continue,
        };
        out.push((id, v));
    }
    Ok(out)
}

/// GeoKeys → an EPSG code or a user-defined definition.
pub(crate) fn read(k: &GeoKeys) -> Result<Parsed, String> {
    let e = entries(k)?;
    let short = |id: u16| {
        e.iter().find_map(|(i, v)| match v {
            Value::Short(s) if *i == id => Some(*s),
            _ => None,
        })
    };
    let ascii = |id: u16| {
        e.iter().find_map(|(i, v)| match v {
            Value::Ascii(s) if *i == id => Some(s.clone()),
            _ => None,
        })
    };
    let angular = short(GEOG_ANGULAR_UNITS).unwrap_or(ANGULAR_DEGREE);
    let to_deg = match angular {
        ANGULAR_DEGREE => 1.0,
        ANGULAR_RADIAN => 180.0 / std::f64::consts::PI,
        other => return Err(format!("GeoTIFF angular unit {other} is not supported (degrees or radians)")),
    };
    let dbl = |id: u16| {
        e.iter().find_map(|(i, v)| match v {
            Value::Doubles(d) if *i == id => d.first().copied(),
            Value::Short(s) if *i == id => Some(*s as f64),
            _ => None,
        })
    };
    let first = |ids: &[u16]| ids.iter().find_map(|&id| dbl(id));
    let model = short(GT_MODEL_TYPE);
    if let Some(u) = short(PROJ_LINEAR_UNITS) {
        let size = dbl(PROJ_LINEAR_UNIT_SIZE);
        let ok = u == LINEAR_METRE || (u == USER_DEFINED && size == Some(1.0));
        if !ok && model != Some(2) {
            let what = match u {
                9002 => "the foot".to_string(),
                9003 => "the US survey foot".to_string(),
                _ => format!("unit code {u}"),
            };
            return Err(not_metres(&what));
        }
    }
    if model == Some(3) {
        return Err("GeoTIFF is geocentric (GTModelType 3): not a map CRS".into());
    }
    if let Some(code) = short(PROJECTED_CS_TYPE).filter(|c| *c != USER_DEFINED && *c != 0) {
        return Ok(Parsed::Epsg(code as u32));
    }
    let geog = short(GEOGRAPHIC_TYPE).filter(|c| *c != USER_DEFINED && *c != 0);
    let datum = match geog {
        Some(4326) => Datum::Wgs84,
        Some(4269) => Datum::Nad83,
        Some(4267) => Datum::Nad27,
        Some(code) if model == Some(2) => return Ok(Parsed::Epsg(code as u32)),
        Some(code) => return Err(format!("GeoTIFF geographic CRS EPSG:{code} is not supported under a user-defined projection (4326, 4269, 4267 are)")),
        None => {
            if short(GEOG_PRIME_MERIDIAN).is_some_and(|p| p != 8901 && p != USER_DEFINED) {
                return Err("GeoTIFF prime meridian is not Greenwich; not supported".into());
            }
            match (short(GEOG_DATUM), short(GEOG_ELLIPSOID)) {
                (Some(6326), _) => Datum::Wgs84,
                (Some(6269), _) => Datum::Nad83,
                (Some(6267), _) => Datum::Nad27,
                (_, Some(7030)) => Datum::Other { name: "WGS_1984".into(), a_m: 6_378_137.0, inv_f: 298.257223563, towgs84: None },
                (_, Some(7019)) => Datum::Other { name: "GRS_1980".into(), a_m: 6_378_137.0, inv_f: 298.257222101, towgs84: None },
                (_, Some(7008)) => {
                    let (a_m, inv_f) = Datum::Nad27.ellipsoid();
                    Datum::Other { name: "Clarke_1866".into(), a_m, inv_f, towgs84: None }
                }
                _ => {
                    let a_m = dbl(GEOG_SEMI_MAJOR).filter(|a| *a > 1e6 && *a < 1e8);
                    let inv_f = dbl(GEOG_INV_FLATTENING).or_else(|| {
                        let (a, b) = (a_m?, dbl(GEOG_SEMI_MINOR)?);
                        Some(if a == b { 0.0 } else { a / (a - b) })
                    });
                    match (a_m, inv_f) {
                        (Some(a_m), Some(inv_f)) if inv_f == 0.0 || inv_f > 1.0 => Datum::Other {
                            name: ascii(GEOG_CITATION).unwrap_or_else(|| "User".into()),
                            a_m,
                            inv_f,
                            towgs84: None,
                        },
                        _ => return Err("GeoTIFF names no geographic CRS, datum or ellipsoid".into()),
                    }
                }
            }
        }
    };
    let name = ascii(PCS_CITATION).or_else(|| ascii(GT_CITATION)).unwrap_or_else(|| "user-defined".into());
    if model == Some(2) || (model.is_none() && short(PROJ_COORD_TRANS).is_none() && short(PROJECTION).is_none()) {
        return Ok(Parsed::User(name, Def { datum, method: Method::LongLat, x_0_m: 0.0, y_0_m: 0.0 }));
    }
    // ProjectionGeoKey may name an EPSG conversion: UTM zones 16001–16060 (N), 16101–16160 (S).
    if let Some(p) = short(PROJECTION).filter(|p| *p != USER_DEFINED) {
        let (zone, south) = match p {
            16001..=16060 => (p - 16000, false),
            16101..=16160 => (p - 16100, true),
            _ => {
                return Err(format!("GeoTIFF ProjectionGeoKey {p} is not supported (UTM 16001–16160 or user-defined)"))
            }
        };
        let method = Method::TransverseMercator { lat_0_deg: 0.0, lon_0_deg: zone as f64 * 6.0 - 183.0, k_0: 0.9996 };
        let y_0_m = if south { 10_000_000.0 } else { 0.0 };
        return Ok(Parsed::User(name, Def { datum, method, x_0_m: 500_000.0, y_0_m }));
    }
    let deg = |ids: &[u16]| first(ids).map(|v| v * to_deg);
    let lat_0 = deg(&[NAT_ORIGIN_LAT, FALSE_ORIGIN_LAT, CENTER_LAT]).unwrap_or(0.0);
    let lon_0 = deg(&[NAT_ORIGIN_LONG, FALSE_ORIGIN_LONG, CENTER_LONG]).unwrap_or(0.0);
    let k_0 = first(&[SCALE_AT_NAT_ORIGIN, SCALE_AT_CENTER]).unwrap_or(1.0);
    let lat_1 = deg(&[STD_PARALLEL_1]);
    let x_0_m = first(&[FALSE_EASTING, FALSE_ORIGIN_EASTING, CENTER_EASTING]).unwrap_or(0.0);
    let y_0_m = first(&[FALSE_NORTHING, FALSE_ORIGIN_NORTHING, CENTER_NORTHING]).unwrap_or(0.0);
    let ct = short(PROJ_COORD_TRANS).ok_or("GeoTIFF has a user-defined projection but no ProjCoordTransGeoKey")?;
    let method = match ct {
        CT_ALBERS => {
            let lat_1 = lat_1.ok_or("Albers GeoKeys lack ProjStdParallel1GeoKey")?;
            Method::Albers {
                lat_1_deg: lat_1,
                lat_2_deg: deg(&[STD_PARALLEL_2]).unwrap_or(lat_1),
                lat_0_deg: lat_0,
                lon_0_deg: lon_0,
            }
        }
        CT_TRANSVERSE_MERCATOR => Method::TransverseMercator { lat_0_deg: lat_0, lon_0_deg: lon_0, k_0 },
        CT_LCC_2SP => {
            let lat_1 = lat_1.ok_or("LCC GeoKeys lack ProjStdParallel1GeoKey")?;
            Method::LambertConformal {
                lat_1_deg: lat_1,
                lat_2_deg: deg(&[STD_PARALLEL_2]).unwrap_or(lat_1),
                lat_0_deg: lat_0,
                lon_0_deg: lon_0,
                k_0: 1.0,
            }
        }
        CT_LCC_1SP => {
            Method::LambertConformal { lat_1_deg: lat_0, lat_2_deg: lat_0, lat_0_deg: lat_0, lon_0_deg: lon_0, k_0 }
        }
        CT_MERCATOR => Method::Mercator { lon_0_deg: lon_0, lat_ts_deg: lat_1.unwrap_or(0.0), k_0 },
        CT_AZIMUTHAL_EQUIDISTANT => Method::AzimuthalEquidistant { lat_0_deg: lat_0, lon_0_deg: lon_0 },
        other => {
            return Err(format!(
                "GeoTIFF coordinate transformation {other} is not supported (1 Transverse Mercator, 7 Mercator, \
                 8/9 Lambert Conformal Conic, 11 Albers, 12 Azimuthal Equidistant)"
            ))
        }
    };
    let all = [lat_0, lon_0, k_0, x_0_m, y_0_m];
    if all.iter().any(|v| !v.is_finite()) {
        return Err("GeoTIFF projection parameters are not finite".into());
    }
    Ok(Parsed::User(name, Def { datum, method, x_0_m, y_0_m }))
}

/// Keys for a writer: an EPSG code where there is one, else the user-defined projection.
pub(crate) fn write(name: &str, epsg: Option<u32>, def: Option<&Def>, geographic: bool) -> GeoKeys {
    let mut w = Writer::default();
    w.short(GT_MODEL_TYPE, if geographic { 2 } else { 1 });
    w.short(GT_RASTER_TYPE, 1); // PixelIsArea: the tiepoint is a cell's corner
    w.ascii(GT_CITATION, name);
    match (epsg, def) {
        (Some(code), _) if code <= u16::MAX as u32 => {
            if geographic {
                w.short(GEOGRAPHIC_TYPE, code as u16);
                w.short(GEOG_ANGULAR_UNITS, ANGULAR_DEGREE);
            } else {
                w.short(PROJECTED_CS_TYPE, code as u16);
                w.short(PROJ_LINEAR_UNITS, LINEAR_METRE);
            }
        }
        (_, Some(d)) => {
            match d.datum.geographic_epsg() {
                Some(g) => w.short(GEOGRAPHIC_TYPE, g as u16),
                None => {
                    let (a_m, inv_f) = d.datum.ellipsoid();
                    w.short(GEOGRAPHIC_TYPE, USER_DEFINED);
                    if let Datum::Other { name, .. } = &d.datum {
                        w.ascii(GEOG_CITATION, name);
                    }
                    w.short(GEOG_DATUM, USER_DEFINED);
                    w.short(GEOG_ELLIPSOID, USER_DEFINED);
                    w.double(GEOG_SEMI_MAJOR, a_m);
                    if inv_f == 0.0 {
                        w.double(GEOG_SEMI_MINOR, a_m);
                    } else {
                        w.double(GEOG_INV_FLATTENING, inv_f);
                    }
                }
            }
            w.short(GEOG_ANGULAR_UNITS, ANGULAR_DEGREE);
            if !geographic {
                w.short(PROJECTED_CS_TYPE, USER_DEFINED);
                w.ascii(PCS_CITATION, name);
                w.short(PROJECTION, USER_DEFINED);
                w.short(PROJ_LINEAR_UNITS, LINEAR_METRE);
                let (fe, fn_) = (d.x_0_m, d.y_0_m);
                match d.method {
                    Method::LongLat => {}
                    Method::Albers { lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg } => {
                        w.short(PROJ_COORD_TRANS, CT_ALBERS);
                        w.double(STD_PARALLEL_1, lat_1_deg);
                        w.double(STD_PARALLEL_2, lat_2_deg);
                        w.double(NAT_ORIGIN_LONG, lon_0_deg);
                        w.double(NAT_ORIGIN_LAT, lat_0_deg);
                        w.double(FALSE_EASTING, fe);
                        w.double(FALSE_NORTHING, fn_);
                    }
                    Method::TransverseMercator { lat_0_deg, lon_0_deg, k_0 } => {
                        w.short(PROJ_COORD_TRANS, CT_TRANSVERSE_MERCATOR);
                        w.double(NAT_ORIGIN_LONG, lon_0_deg);
                        w.double(NAT_ORIGIN_LAT, lat_0_deg);
                        w.double(FALSE_EASTING, fe);
                        w.double(FALSE_NORTHING, fn_);
                        w.double(SCALE_AT_NAT_ORIGIN, k_0);
                    }
                    Method::LambertConformal { lat_1_deg, lat_2_deg, lat_0_deg, lon_0_deg, k_0 } => {
                        if lat_1_deg == lat_2_deg && lat_1_deg == lat_0_deg {
                            w.short(PROJ_COORD_TRANS, CT_LCC_1SP);
                            w.double(NAT_ORIGIN_LONG, lon_0_deg);
                            w.double(NAT_ORIGIN_LAT, lat_0_deg);
                            w.double(FALSE_EASTING, fe);
                            w.double(FALSE_NORTHING, fn_);
                            w.double(SCALE_AT_NAT_ORIGIN, k_0);
                        } else {
                            w.short(PROJ_COORD_TRANS, CT_LCC_2SP);
                            w.double(STD_PARALLEL_1, lat_1_deg);
                            w.double(STD_PARALLEL_2, lat_2_deg);
                            w.double(FALSE_ORIGIN_LONG, lon_0_deg);
                            w.double(FALSE_ORIGIN_LAT, lat_0_deg);
                            w.double(FALSE_ORIGIN_EASTING, fe);
                            w.double(FALSE_ORIGIN_NORTHING, fn_);
                        }
                    }
                    Method::Mercator { lon_0_deg, lat_ts_deg, k_0 } => {
                        w.short(PROJ_COORD_TRANS, CT_MERCATOR);
                        if lat_ts_deg != 0.0 {
                            w.double(STD_PARALLEL_1, lat_ts_deg);
                        }
                        w.double(NAT_ORIGIN_LONG, lon_0_deg);
                        w.double(NAT_ORIGIN_LAT, 0.0);
                        w.double(FALSE_EASTING, fe);
                        w.double(FALSE_NORTHING, fn_);
                        if lat_ts_deg == 0.0 {
                            w.double(SCALE_AT_NAT_ORIGIN, k_0);
                        }
                    }
                    Method::AzimuthalEquidistant { lat_0_deg, lon_0_deg } => {
                        w.short(PROJ_COORD_TRANS, CT_AZIMUTHAL_EQUIDISTANT);
                        w.double(FALSE_EASTING, fe);
                        w.double(FALSE_NORTHING, fn_);
                        w.double(CENTER_LONG, lon_0_deg);
                        w.double(CENTER_LAT, lat_0_deg);
                    }
                }
            }
        }
        _ => {}
    }
    w.finish()
}

#[derive(Default)]
struct Writer {
    keys: Vec<(u16, u16, u16, u16)>,
    doubles: Vec<f64>,
    ascii: String,
}

impl Writer {
    fn short(&mut self, id: u16, v: u16) {
        self.keys.push((id, 0, 1, v));
    }
    fn double(&mut self, id: u16, v: f64) {
        self.keys.push((id, TAG_DOUBLES, 1, self.doubles.len() as u16));
        self.doubles.push(v);
    }
    fn ascii(&mut self, id: u16, s: &str) {
        // '|' ends each string in GeoAsciiParams, so it cannot appear inside one.
        let s: String = s.chars().filter(|c| c.is_ascii() && *c != '|' && *c != '\0').take(200).collect();
        self.keys.push((id, TAG_ASCII, s.len() as u16 + 1, self.ascii.len() as u16));
        self.ascii.push_str(&s);
        self.ascii.push('|');
    }
    fn finish(mut self) -> GeoKeys {
        // Keys must be sorted by id.
        self.keys.sort_by_key(|k| k.0);
        let mut directory = vec![1, 1, 0, self.keys.len() as u16];
        for (id, loc, n, v) in self.keys {
            directory.extend([id, loc, n, v]);
        }
        GeoKeys { directory, doubles: self.doubles, ascii: self.ascii }
    }
}
