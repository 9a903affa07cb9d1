//! Solar radiation on a site, the way FARSITE gives it to its fuel sticks: the sun's position
//! from the date and the clock hour (Montenbruck & Pfleger's low-precision sun, "Astronomy on
//! the Personal Computer", 4th ed., §3.3), its altitude and a simplified azimuth at the site's
//! latitude, the clock read as local solar time (FARSITE places every landscape at longitude 0
//! on UT), then a clear-sky beam through the air mass, less the cloud and the canopy, on the
//! site's slope.

use std::f64::consts::TAU;

/// The solar constant, W/m², and the clear sky's transmittance per air mass.
const SOLAR_CONSTANT_W_M2: f64 = 1370.0;
const CLEAR_SKY_TRANSMITTANCE: f64 = 0.7;

/// The fractional part, in [0, 1).
fn frac(x: f64) -> f64 {
    let f = x - x.trunc();
    if f < 0.0 {
        f + 1.0
    } else {
        f
    }
}

/// Modified Julian date of `month`/`day` at `hour` (UT) of the year 2000 (FARSITE takes every
/// date in one year).
fn mjd_2000(month: u32, day: u32, hour: f64) -> f64 {
    let (mut y, mut m) = (2000.0f64, month as f64);
    if month <= 2 {
        y -= 1.0;
        m += 12.0;
    }
    let a = (y / 100.0).floor();
    let b = 2.0 - a + (a / 4.0).floor();
    let jd = b + (365.25 * y).floor() + (30.6001 * (m + 1.0)).floor() + day as f64 + hour / 24.0 + 1720994.5;
    jd - 2400000.5
}

/// The sun's declination (degrees) and right ascension (hours) at `mjd`.
fn sun_position(mjd: f64) -> (f64, f64) {
    let t = (mjd - 51544.5) / 36525.0;
    let m = TAU * frac(0.993133 + 99.997361 * t);
    let dl = 6893.0 * m.sin() + 72.0 * (2.0 * m).sin();
    let l = TAU * frac(0.7859453 + m / TAU + (6191.2 * t + dl) / 1296000.0);
    let (x, y, z) = (l.cos(), 0.91748 * l.sin(), 0.39778 * l.sin());
    let rho = (1.0 - z * z).sqrt();
    let dec = (360.0 / TAU) * (z / rho).atan();
    let mut ra = (48.0 / TAU) * (y / (x + rho)).atan();
    if ra < 0.0 {
        ra += 24.0;
    }
    (dec, ra)
}

/// Local mean sidereal time at longitude 0, hours.
fn sidereal_hours(mjd: f64) -> f64 {
    let mjd0 = mjd.trunc();
    let ut = 24.0 * (mjd - mjd0);
    let t0 = (mjd0 - 51544.5) / 36525.0;
    let gmst = 6.697374558 + 1.0027379093 * ut + (8640184.812866 + (0.093104 - 6.2e-6 * t0) * t0) * t0 / 3600.0;
    24.0 * frac(gmst / 24.0)
}

/// Where a site is and what shades it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunSite {
    pub latitude_deg: f64,
    pub elevation_m: f64,
    pub slope_deg: f64,
    /// The direction the slope faces, degrees clockwise from north.
    pub aspect_deg: f64,
    /// Canopy cover over the fuel, %.
    pub canopy_cover_pct: f64,
}

/// Solar radiation on `site` at `month`/`day`, clock hour `hour` (whole hours, as FARSITE reads
/// them), under `cloud_pct` of cloud, W/m² (0 with the sun down or behind the slope).
pub fn radiation_w_m2(site: &SunSite, month: u32, day: u32, hour: u32, cloud_pct: f64) -> f64 {
    let mjd = mjd_2000(month, day, hour as f64);
    let (dec, ra) = sun_position(mjd);
    let hour_angle = 15.0 * (sidereal_hours(mjd) - ra);
    let (lat, dec_r, ha_r) = (site.latitude_deg.to_radians(), dec.to_radians(), hour_angle.to_radians());
    let altitude = (lat.sin() * dec_r.sin() + lat.cos() * dec_r.cos() * ha_r.cos()).asin();
    // FARSITE's azimuth: the hour angle turned to count from north (exact at noon and in
    // symmetry about it, a simplification elsewhere)
    let mut azimuth = hour_angle - 180.0;
    if azimuth < 0.0 {
        azimuth += 360.0;
    }
    let (beta, psi) = (site.slope_deg.to_radians(), site.aspect_deg.to_radians());
    let incidence = altitude.sin() * beta.cos() + altitude.cos() * beta.sin() * (azimuth.to_radians() - psi).cos();
    if altitude <= 0.0 || incidence < 0.0 {
        return 0.0;
    }
    // The air mass, thinner with height. FARSITE's elevation term: its metres are divided by
    // 3.2808 once more than its comment says, so height matters about a third as much.
    let air_mass = (-0.0001467 * site.elevation_m / 3.2808).exp() / altitude.sin();
    SOLAR_CONSTANT_W_M2
        * CLEAR_SKY_TRANSMITTANCE.powf(air_mass)
        * (1.0 - cloud_pct / 100.0)
        * (1.0 - site.canopy_cover_pct / 100.0)
        * incidence
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(latitude_deg: f64) -> SunSite {
        SunSite { latitude_deg, elevation_m: 100.0, slope_deg: 0.0, aspect_deg: 0.0, canopy_cover_pct: 0.0 }
    }

    /// The sun's noon altitude is 90° − latitude + declination; the declination runs from about
    /// −23.4° at the December solstice to +23.4° at the June one, and is near 0 at the equinoxes.
    #[test]
    fn declination_and_noon_altitude() {
        let d = |m, day| sun_position(mjd_2000(m, day, 12.0)).0;
        assert!((d(6, 21) - 23.44).abs() < 0.1, "{}", d(6, 21));
        assert!((d(12, 21) + 23.44).abs() < 0.1, "{}", d(12, 21));
        assert!(d(3, 20).abs() < 0.5 && d(9, 22).abs() < 0.5, "{} {}", d(3, 20), d(9, 22));
        // a clear noon at 45° N on 26 April (declination 13.5°): altitude 58.5°
        let s = radiation_w_m2(&flat(45.0), 4, 26, 12, 0.0);
        let alt = (45.0f64.to_radians().sin() * 13.5f64.to_radians().sin()
            + 45.0f64.to_radians().cos() * 13.5f64.to_radians().cos())
        .asin();
        let expect = 1370.0 * 0.7f64.powf((-0.0001467 * 100.0 / 3.2808f64).exp() / alt.sin()) * alt.sin();
        assert!((s - expect).abs() < 0.02 * expect, "{s} vs {expect}");
    }

    #[test]
    fn night_clouds_canopy_and_slopes() {
        let site = flat(45.0);
        assert_eq!(radiation_w_m2(&site, 4, 26, 0, 0.0), 0.0);
        assert_eq!(radiation_w_m2(&site, 4, 26, 12, 100.0), 0.0);
        let clear = radiation_w_m2(&site, 4, 26, 12, 0.0);
        let half = radiation_w_m2(&site, 4, 26, 12, 50.0);
        assert!((half - 0.5 * clear).abs() < 1e-9);
        let shaded = radiation_w_m2(&SunSite { canopy_cover_pct: 60.0, ..site }, 4, 26, 12, 0.0);
        assert!((shaded - 0.4 * clear).abs() < 1e-9);
        let south = radiation_w_m2(&SunSite { slope_deg: 30.0, aspect_deg: 180.0, ..site }, 4, 26, 12, 0.0);
        let north = radiation_w_m2(&SunSite { slope_deg: 30.0, aspect_deg: 0.0, ..site }, 4, 26, 12, 0.0);
        assert!(south > clear && north < clear, "{south} {clear} {north}");
        // morning sun on an east slope, afternoon on a west one
        let east = SunSite { slope_deg: 30.0, aspect_deg: 90.0, ..site };
        let west = SunSite { slope_deg: 30.0, aspect_deg: 270.0, ..site };
        assert!(radiation_w_m2(&east, 4, 26, 9, 0.0) > radiation_w_m2(&west, 4, 26, 9, 0.0));
        assert!(radiation_w_m2(&east, 4, 26, 15, 0.0) < radiation_w_m2(&west, 4, 26, 15, 0.0));
    }
}
