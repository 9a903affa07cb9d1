//! Georeferenced outputs as GDAL sees them: GeoTIFFs from `output::geotiff` and the forecast's
//! ESRI grids with their `.prj`, read by `gdalinfo -json` / `gdallocationinfo`. Skipped with a
//! notice when GDAL's tools are not on PATH, unless FIREFRONT_REQUIRE_GDAL=1 (CI sets it and
//! installs gdal-bin).

mod common;

use firefront::crs::Crs;
use firefront::landscape::LandscapeGrid;
use firefront::output::geotiff::geotiff_f32;
use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn gdal() -> bool {
    let found = Command::new("gdalinfo").arg("--version").output().is_ok_and(|o| o.status.success());
    let required = std::env::var("FIREFRONT_REQUIRE_GDAL").is_ok_and(|v| v == "1");
    if !found {
        assert!(!required, "FIREFRONT_REQUIRE_GDAL=1 but no gdalinfo on PATH (apt-get install gdal-bin)");
        eprintln!("notice: gdalinfo not on PATH; GDAL checks skipped (apt-get install gdal-bin)");
    }
    found
}

fn gdalinfo(path: &Path) -> Value {
    let o = Command::new("gdalinfo").arg("-json").arg(path).output().expect("gdalinfo");
    assert!(o.status.success(), "gdalinfo {}: {}", path.display(), String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("gdalinfo -json output")
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn gdal_reads_an_epsg_5070_geotiff() {
    if !gdal() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let grid = LandscapeGrid { ncols: 4, nrows: 3, x_min_m: -1_675_000.0, y_min_m: 2_215_000.0, cell_m: 30.0 };
    let v: Vec<f32> = (0..12).map(|i| if i == 5 { -9999.0 } else { i as f32 * 0.5 }).collect();
    let crs = Crs::from_epsg(5070).unwrap();
    let path = dir.path().join("a.tif");
    std::fs::write(&path, geotiff_f32(&grid, &v, -9999.0, Some(&crs))).unwrap();
    let j = gdalinfo(&path);
    assert_eq!(j["size"], serde_json::json!([4, 3]));
    let gt: Vec<f64> = j["geoTransform"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(gt, vec![-1_675_000.0, 30.0, 0.0, 2_215_090.0, 0.0, -30.0]);
    let wkt = j["coordinateSystem"]["wkt"].as_str().unwrap();
    assert!(wkt.trim_end().ends_with("ID[\"EPSG\",5070]]"), "{wkt}");
    assert_eq!(j["bands"][0]["noDataValue"].as_f64(), Some(-9999.0));
    assert_eq!(j["bands"][0]["type"], "Float32");
}

/// A user-defined ESRI WKT on WGS84 with false easting/northing 1000/500 and `params`.
fn user(projection: &str, params: &str) -> Crs {
    let w = format!(
        "PROJCS[\"Custom\",GEOGCS[\"GCS_WGS_1984\",DATUM[\"D_WGS_1984\",SPHEROID[\"WGS_1984\",6378137.0,\
         298.257223563]],PRIMEM[\"Greenwich\",0.0],UNIT[\"Degree\",0.0174532925199433]],\
         PROJECTION[\"{projection}\"],PARAMETER[\"False_Easting\",1000.0],PARAMETER[\"False_Northing\",500.0],\
         PARAMETER{params},UNIT[\"Meter\",1.0]]"
    );
    let c = Crs::from_wkt(&w).unwrap_or_else(|e| panic!("{w}: {e}"));
    assert_eq!(c.epsg(), None, "{w}");
    c
}

#[test]
fn gdal_reads_a_user_defined_geotiff_at_the_same_place() {
    if !gdal() {
        return;
    }
    // The local plane (user-defined transverse Mercator) and a LANDFIRE-style Albers .prj.
    let albers = Crs::from_wkt(
        "PROJCS[\"Albers_Custom\",GEOGCS[\"GCS_North_American_1983\",DATUM[\"D_North_American_1983\",\
         SPHEROID[\"GRS_1980\",6378137.0,298.257222101]],PRIMEM[\"Greenwich\",0.0],\
         UNIT[\"Degree\",0.0174532925199433]],PROJECTION[\"Albers\"],PARAMETER[\"False_Easting\",1000.0],\
         PARAMETER[\"False_Northing\",-500.0],PARAMETER[\"Central_Meridian\",-120.0],\
         PARAMETER[\"Standard_Parallel_1\",34.0],PARAMETER[\"Standard_Parallel_2\",40.5],\
         PARAMETER[\"Latitude_Of_Origin\",0.0],UNIT[\"Meter\",1.0]]",
    )
    .unwrap();
    assert_eq!(albers.epsg(), None);
    let cases = [
        (Crs::local_plane(35.0, 33.0).unwrap(), 0.0, 0.0),
        (Crs::local_plane(-33.9, 18.4).unwrap(), 5_000.0, -2_000.0),
        (albers, 10_000.0, 4_000_000.0),
        (user("Lambert_Conformal_Conic", "[\"Standard_Parallel_1\",33.0],PARAMETER[\"Standard_Parallel_2\",45.0],PARAMETER[\"Latitude_Of_Origin\",39.0],PARAMETER[\"Central_Meridian\",-96.0]"), 200_000.0, 100_000.0),
        (user("Lambert_Conformal_Conic", "[\"Standard_Parallel_1\",46.8],PARAMETER[\"Scale_Factor\",0.99987742],PARAMETER[\"Latitude_Of_Origin\",46.8],PARAMETER[\"Central_Meridian\",2.337229]"), 600_000.0, 2_200_000.0),
        (user("Azimuthal_Equidistant", "[\"Latitude_Of_Origin\",40.0],PARAMETER[\"Central_Meridian\",-105.0]"), -3_000.0, 7_000.0),
        (user("Mercator", "[\"Standard_Parallel_1\",20.0],PARAMETER[\"Central_Meridian\",100.0]"), 1_000_000.0, 2_000_000.0),
        (user("Transverse_Mercator", "[\"Scale_Factor\",0.9996],PARAMETER[\"Latitude_Of_Origin\",0.0],PARAMETER[\"Central_Meridian\",-117.0]"), 400_000.0, 3_700_000.0),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (k, (crs, x0, y0)) in cases.iter().enumerate() {
        let grid = LandscapeGrid { ncols: 100, nrows: 80, x_min_m: *x0, y_min_m: *y0, cell_m: 50.0 };
        let tif = dir.path().join(format!("u{k}.tif"));
        std::fs::write(&tif, geotiff_f32(&grid, &vec![1.0; grid.len()], f32::NAN, Some(crs))).unwrap();
        // The same grid as ESRI ASCII with the CRS's .prj beside it.
        let asc = dir.path().join(format!("u{k}.asc"));
        let mut text = format!(
            "ncols {}\nnrows {}\nxllcorner {}\nyllcorner {}\ncellsize {}\nNODATA_value -9999\n",
            grid.ncols, grid.nrows, grid.x_min_m, grid.y_min_m, grid.cell_m
        );
        for _ in 0..grid.nrows {
            text.push_str(&vec!["1"; grid.ncols].join(" "));
            text.push('\n');
        }
        std::fs::write(&asc, text).unwrap();
        std::fs::write(asc.with_extension("prj"), crs.to_esri_wkt()).unwrap();
        for path in [&tif, &asc] {
            same_corners(path, &grid, crs);
        }
    }
}

/// GDAL's own WGS84 corners of a raster (through PROJ) against ours (through proj4rs).
fn same_corners(path: &Path, grid: &LandscapeGrid, crs: &Crs) {
    let j = gdalinfo(path);
    assert!(j["coordinateSystem"]["wkt"].as_str().is_some_and(|w| w.starts_with("PROJCRS")), "{}: {j}", crs.name);
    let corners = &j["cornerCoordinates"];
    for (name, x, y) in [
        ("upperLeft", grid.x_min_m, grid.y_max_m()),
        ("lowerLeft", grid.x_min_m, grid.y_min_m),
        ("upperRight", grid.x_max_m(), grid.y_max_m()),
        ("lowerRight", grid.x_max_m(), grid.y_min_m),
    ] {
        let c = &corners[name];
        assert!(close(c[0].as_f64().unwrap(), x, 1e-6) && close(c[1].as_f64().unwrap(), y, 1e-6), "{name}: {c}");
        let (lon, lat) = crs.to_wgs84(x, y).unwrap();
        let o = Command::new("gdaltransform")
            .args(["-output_xy", "-t_srs", "EPSG:4326"])
            .arg(path)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .and_then(|mut ch| {
                use std::io::Write;
                // Pixel/line coordinates of the corner.
                let (px, py) = ((x - grid.x_min_m) / grid.cell_m, (grid.y_max_m() - y) / grid.cell_m);
                writeln!(ch.stdin.take().unwrap(), "{px} {py}")?;
                ch.wait_with_output()
            })
            .expect("gdaltransform");
        let t = String::from_utf8_lossy(&o.stdout);
        let g: Vec<f64> = t.split_whitespace().filter_map(|v| v.parse().ok()).collect();
        assert_eq!(g.len(), 2, "gdaltransform said {t:?}");
        // 1e-7° ≈ 1 cm: the same place.
        assert!(
            close(g[0], lon, 1e-7) && close(g[1], lat, 1e-7),
            "{} ({}): {name} GDAL {g:?}, ours ({lon}, {lat})",
            crs.name,
            path.display()
        );
    }
}

#[test]
fn forecast_grids_overlay_their_geojson_perimeters() {
    if !gdal() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fc");
    let o = out.display().to_string();
    let r = common::run(
        &["forecast", "--members", "4", "--horizon-min", "5", "--from-min", "10", "--backend", "cpu", "--out", &o],
        &[],
    );
    assert!(r.status.success(), "{}", common::text(&r));
    for g in ["burn_probability", "arrival_p10_min", "arrival_p50_min", "arrival_p90_min", "true_arrival_min"] {
        let prj = std::fs::read_to_string(out.join(format!("{g}.prj"))).unwrap_or_else(|_| panic!("no {g}.prj"));
        assert!(prj.starts_with("PROJCS[") && prj.contains("Transverse_Mercator"), "{prj}");
    }
    let asc = out.join("burn_probability.asc");
    let j = gdalinfo(&asc);
    let wkt = j["coordinateSystem"]["wkt"].as_str().expect("gdalinfo finds the .prj's CRS");
    assert!(wkt.contains("Transverse Mercator") && wkt.contains("WGS"), "{wkt}");

    // The start perimeter (burned in every member) lies where the grid says probability 1, as
    // GDAL places the grid in WGS84 through the .prj.
    let gj: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("perimeters_probability.geojson")).unwrap()).unwrap();
    let start = gj["features"].as_array().unwrap().iter().find(|f| f["properties"]["name"] == "start").unwrap();
    let ring = start["geometry"]["coordinates"][0].as_array().unwrap();
    let n = (ring.len() - 1) as f64;
    let (lon, lat) = ring[..ring.len() - 1]
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p[0].as_f64().unwrap() / n, b + p[1].as_f64().unwrap() / n));
    let v = Command::new("gdallocationinfo")
        .args(["-valonly", "-wgs84"])
        .arg(&asc)
        .args([lon.to_string(), lat.to_string()])
        .output()
        .expect("gdallocationinfo");
    let val = String::from_utf8_lossy(&v.stdout);
    assert_eq!(val.trim().parse::<f64>().ok(), Some(1.0), "probability at the start centroid ({lon}, {lat}): {val:?}");
    // And far outside every perimeter (the grid's south-west corner cell) it is 0 or NODATA.
    let corner = &j["cornerCoordinates"]["lowerLeft"];
    let (x, y) = (corner[0].as_f64().unwrap() + 1.0, corner[1].as_f64().unwrap() + 1.0);
    let crs = Crs::local_plane(35.0, 33.0).unwrap();
    let (clon, clat) = crs.to_wgs84(x, y).unwrap();
    let v = Command::new("gdallocationinfo")
        .args(["-valonly", "-wgs84"])
        .arg(&asc)
        .args([clon.to_string(), clat.to_string()])
        .output()
        .unwrap();
    let val: f64 = String::from_utf8_lossy(&v.stdout).trim().parse().unwrap();
    assert!(val == 0.0 || val == -9999.0, "corner value {val}");
}

/// `behave --landscape` on a LANDFIRE directory: GDAL reads each raster on the input layers' own
/// grid and CRS (the same geotransform as the fuel layer, EPSG:5070, NODATA −9999), and the
/// crown fire activity as bytes.
#[test]
fn behave_landscape_rasters_lie_on_the_input_grid() {
    if !gdal() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/flammap");
    let out = dir.path().join("b");
    let o = Command::new(env!("CARGO_BIN_EXE_firefront"))
        .args(["behave", "--landscape"])
        .arg(&input)
        .args(["--fuel-moisture", "6,8,10,75,60", "--wind-20ft-m-s", "3", "--wind-from-deg", "225", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fuel = gdalinfo(&input.join("LC22_F40_230.tif"));
    for name in ["rate_of_spread_m_per_min.tif", "flame_length_m.tif", "direction_max_spread_deg.tif"] {
        let j = gdalinfo(&out.join(name));
        assert_eq!(j["size"], fuel["size"], "{name}");
        assert_eq!(j["geoTransform"], fuel["geoTransform"], "{name}");
        let wkt = j["coordinateSystem"]["wkt"].as_str().unwrap();
        assert!(wkt.trim_end().ends_with("ID[\"EPSG\",5070]]"), "{name}: {wkt}");
        assert_eq!(j["bands"][0]["noDataValue"].as_f64(), Some(-9999.0), "{name}");
        assert_eq!(j["bands"][0]["type"], "Float32", "{name}");
    }
    let a = gdalinfo(&out.join("crown_fire_activity.tif"));
    assert_eq!(a["bands"][0]["type"], "Byte");
    assert_eq!(a["geoTransform"], fuel["geoTransform"]);
}
