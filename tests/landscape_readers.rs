//! Landscape readers: FARSITE `.lcp` round trips and broken files, GeoTIFF written here with the
//! `tiff` crate's encoder (multi-band and one file per layer, GeoKeys, GDAL_NODATA), a real
//! LANDFIRE clip (tests/fixtures/landfire, see its PROVENANCE.md), `firefront check` on each,
//! and the binary readers fuzzed over random bytes and mutations of valid files.

mod common;

use firefront::crs::GeoKeys;
use firefront::landscape::geotiff::{self, GeoTiffUnits, LayerPaths, SlopeUnits};
use firefront::landscape::lcp::{self, LcpHeader, HEADER_BYTES};
use firefront::landscape::{Landscape, LandscapeGrid};
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use tiff::encoder::{colortype, TiffEncoder};
use tiff::tags::{ExtraSamples, Tag};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/landfire").join(name)
}

/// A small landscape with every layer, values already on the `.lcp`'s steps.
fn small() -> Landscape {
    let grid = LandscapeGrid { ncols: 4, nrows: 3, x_min_m: 600_000.0, y_min_m: 4_500_000.0, cell_m: 30.0 };
    let mut l = Landscape::uniform(grid, 102, 15.0, 135.0);
    l.elevation_m = (0..12).map(|i| 1000.0 + 3.0 * i as f32).collect();
    l.fuel_model = vec![102, 102, 145, 165, 183, 98, 10, 1, 204, 91, 99, 122];
    l.has_canopy = true;
    l.canopy_cover_pct = (0..12).map(|i| (i * 5) as f32).collect();
    l.canopy_height_m = (0..12).map(|i| i as f32 * 1.5).collect();
    l.canopy_base_height_m = (0..12).map(|i| i as f32 * 0.2).collect();
    l.canopy_bulk_density_kg_per_m3 = (0..12).map(|i| i as f32 * 0.02).collect();
    l
}

fn close(a: &[f32], b: &[f32], tol: f32, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol || (x.is_nan() && y.is_nan()), "{what}[{i}]: {x} vs {y}");
    }
}

/// `firefront check FILE` must exit 2 naming the file, mention `what`, and write nothing.
fn check_refuses(path: &Path, what: &str) {
    let dir = path.parent().unwrap();
    let before: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.path()).collect();
    let t = Instant::now();
    let (code, out, err) = common::firefront(&["check", path.to_str().unwrap()]);
    assert!(t.elapsed() < Duration::from_secs(5), "took {:?}", t.elapsed());
    assert_eq!(code, 2, "exit for {}: {out}{err}", path.display());
    assert!(err.contains(&path.display().to_string()), "names the file: {err}");
    assert!(err.contains(what), "expected `{what}` in: {err}");
    let after: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.path()).collect();
    assert_eq!(before, after, "nothing written");
}

fn edit_header(bytes: &[u8], edit: impl Fn(&mut LcpHeader)) -> Vec<u8> {
    let mut h = LcpHeader::parse(bytes).unwrap();
    edit(&mut h);
    let mut out = h.to_bytes();
    out.extend_from_slice(&bytes[HEADER_BYTES..]);
    out
}

#[test]
fn lcp_round_trips_through_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let l = small();
    let path = dir.path().join("small.lcp");
    std::fs::write(&path, lcp::write_lcp(&l)).unwrap();
    let back = Landscape::read(&path).unwrap();
    assert_eq!(back.grid, l.grid);
    assert_eq!(back.fuel_model, l.fuel_model);
    assert!(back.has_canopy);
    close(&back.elevation_m, &l.elevation_m, 0.0, "elevation");
    close(&back.slope_pct, &l.slope_pct, 0.0, "slope");
    close(&back.aspect_deg, &l.aspect_deg, 0.0, "aspect");
    close(&back.canopy_cover_pct, &l.canopy_cover_pct, 0.0, "cover");
    close(&back.canopy_height_m, &l.canopy_height_m, 1e-5, "height");
    close(&back.canopy_base_height_m, &l.canopy_base_height_m, 1e-5, "base");
    close(&back.canopy_bulk_density_kg_per_m3, &l.canopy_bulk_density_kg_per_m3, 1e-6, "density");
    assert_eq!(back.source, path.display().to_string());
    // written again, the same bytes (apart from the description naming the source)
    let a = lcp::write_lcp(&l);
    let b = lcp::write_lcp(&Landscape { source: l.source.clone(), ..back });
    assert_eq!(a, b);
}

#[test]
fn lcp_without_crown_bands_and_with_a_prj() {
    let dir = tempfile::tempdir().unwrap();
    let mut l = small();
    l.has_canopy = false;
    let path = dir.path().join("flat.lcp");
    let bytes = lcp::write_lcp(&l);
    assert_eq!(bytes.len(), HEADER_BYTES + 12 * 5 * 2);
    std::fs::write(&path, bytes).unwrap();
    std::fs::write(dir.path().join("flat.prj"), "PROJCS[\"NAD_1983_UTM_Zone_11N\"]").unwrap();
    let back = Landscape::read(&path).unwrap();
    assert!(!back.has_canopy);
    assert!(back.canopy_height_m.iter().all(|&v| v == 0.0));
    // either the CRS module decodes the .prj, or a notice says why not
    assert!(back.crs.is_some() || back.notices.iter().any(|n| n.contains("flat.prj")), "{:?}", back.notices);
}

#[test]
fn demo_writes_as_lcp_and_checks() {
    let dir = tempfile::tempdir().unwrap();
    let demo = Landscape::demo();
    let path = dir.path().join("demo.lcp");
    std::fs::write(&path, lcp::write_lcp(&demo)).unwrap();
    let back = Landscape::read(&path).unwrap();
    assert_eq!(back.fuel_model, demo.fuel_model);
    close(&back.elevation_m, &demo.elevation_m, 0.5, "elevation");
    close(&back.slope_pct, &demo.slope_pct, 0.5, "slope");
    let (code, out, err) = common::firefront(&["check", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("200 × 200 cells of 30 m") && out.contains("NB8 98: 68"), "{out}");
    let (code, out, _) = common::firefront(&["check", "demo"]);
    assert_eq!(code, 0);
    assert!(out.contains("TU5 165") && out.contains("canopy_bulk_density_kg_per_m3"), "{out}");
}

#[test]
fn broken_lcp_files_exit_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let good = lcp::write_lcp(&small());
    let write = |name: &str, bytes: &[u8]| {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    };
    check_refuses(&write("short-header.lcp", &good[..1000]), "truncated");
    check_refuses(&write("short-cells.lcp", &good[..good.len() - 3]), "truncated");
    let no_crown = edit_header(&good, |h| h.crown_flag = lcp::FLAG_ABSENT);
    check_refuses(&write("bands.lcp", &no_crown), "wrong band count");
    let mut unknown = good.clone();
    // fuel band of cell 2 (band 3 of 8) → 57, with a theme that allows it
    let at = HEADER_BYTES + 2 * (2 * 8 + 3);
    unknown[at..at + 2].copy_from_slice(&57i16.to_le_bytes());
    let unknown = edit_header(&unknown, |h| h.themes[3].lo = 1);
    check_refuses(&write("fuel.lcp", &unknown), "unknown code(s) 57");
    let mut nodata = small();
    nodata.fuel_model = vec![0; 12];
    check_refuses(&write("nodata.lcp", &lcp::write_lcp(&nodata)), "NODATA in every cell");
    let nan = edit_header(&good, |h| h.west = f64::INFINITY);
    check_refuses(&write("georef.lcp", &nan), "georeference");
    let units = edit_header(&good, |h| h.units[1] = 5);
    check_refuses(&write("units.lcp", &units), "slope units: code 5");
}

#[test]
fn farsite_example_landscape_reads_as_farsite_wrote_it() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/farsite/flatland.lcp");
    let bytes = std::fs::read(&path).unwrap();
    let h = LcpHeader::parse(&bytes).unwrap();
    assert_eq!((h.crown_flag, h.ground_flag, h.latitude), (21, 20, 45));
    assert_eq!(h.description, "Flat land with coarse woody and duff loadings");
    assert_eq!(h.units[..8], [0, 1, 2, 0, 1, 1, 1, 1]);
    let l = Landscape::read(&path).unwrap();
    assert_eq!(l.grid, LandscapeGrid { ncols: 100, nrows: 100, x_min_m: 20_000.0, y_min_m: 20_000.0, cell_m: 30.0 });
    assert!(l.fuel_model.iter().all(|&f| f == 1));
    assert!(l.elevation_m.iter().all(|&z| z == 100.0));
    assert!(l.slope_pct.iter().all(|&s| s == 0.0));
    assert!(l.has_canopy && l.canopy_height_m.iter().all(|&v| v == 0.0));
    // its .prj is found (decoded once the CRS module lands, else named in a notice)
    assert!(l.crs.is_some() || l.notices.iter().any(|n| n.contains("flatland.prj")), "{:?}", l.notices);
    // our writer's file reads back to the same landscape
    let again = lcp::parse_lcp(&lcp::write_lcp(&l), "again").unwrap();
    assert_eq!((again.grid, &again.fuel_model, &again.elevation_m), (l.grid, &l.fuel_model, &l.elevation_m));
}

#[test]
fn a_header_declaring_a_billion_cells_is_refused_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let huge = edit_header(&lcp::write_lcp(&small()), |h| {
        (h.ncols, h.nrows) = (40_000, 25_000);
        h.east = h.west + 40_000.0 * h.x_res;
        h.north = h.south + 25_000.0 * h.y_res;
    });
    let path = dir.path().join("huge.lcp");
    std::fs::write(&path, &huge).unwrap();
    let t = Instant::now();
    let e = Landscape::read(&path).unwrap_err().to_string();
    assert!(t.elapsed() < Duration::from_secs(1), "took {:?}", t.elapsed());
    assert!(e.contains("40000 × 25000 cells") && e.contains("declares"), "{e}");
    // a file whose cells are all there, but more than the memory budget allows
    let grid = LandscapeGrid { ncols: 500, nrows: 500, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
    let big = dir.path().join("big.lcp");
    std::fs::write(&big, lcp::write_lcp(&Landscape::uniform(grid, 102, 0.0, 0.0))).unwrap();
    let out = common::run(&["check", big.to_str().unwrap()], &[("FIREFRONT_MAX_MEMORY", "1M")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{}", common::text(&out));
    assert!(err.contains("big.lcp") && err.contains("memory budget"), "{err}");
    let out = common::run(&["check", big.to_str().unwrap()], &[]);
    assert_eq!(out.status.code(), Some(0), "{}", common::text(&out));
}

/// A little-endian TIFF of one IFD that declares a `width × height` int16 image with a
/// georeference, and holds no pixels.
fn tiff_header_only(width: u32, height: u32) -> Vec<u8> {
    // (tag, type, count, value): SHORT 3, LONG 4, DOUBLE 12 (value = offset of the doubles)
    let n = 11u32;
    let doubles_at = 8 + 2 + 12 * n + 4;
    let entries: [(u16, u16, u32, u32); 11] = [
        (256, 4, 1, width),
        (257, 4, 1, height),
        (258, 3, 1, 16),
        (259, 3, 1, 1),
        (262, 3, 1, 1),
        (273, 4, 1, doubles_at + 72),
        (277, 3, 1, 1),
        (278, 4, 1, height),
        (279, 4, 1, width.saturating_mul(height).saturating_mul(2)),
        (33550, 12, 3, doubles_at),
        (33922, 12, 6, doubles_at + 24),
    ];
    let mut b = Vec::new();
    b.extend_from_slice(b"II");
    b.extend_from_slice(&42u16.to_le_bytes());
    b.extend_from_slice(&8u32.to_le_bytes());
    b.extend_from_slice(&(n as u16).to_le_bytes());
    for (tag, ty, count, value) in entries {
        b.extend_from_slice(&tag.to_le_bytes());
        b.extend_from_slice(&ty.to_le_bytes());
        b.extend_from_slice(&count.to_le_bytes());
        b.extend_from_slice(&value.to_le_bytes());
    }
    b.extend_from_slice(&0u32.to_le_bytes());
    for v in [30.0f64, 30.0, 0.0, 0.0, 0.0, 0.0, 500_000.0, 4_000_000.0, 0.0] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b
}

#[test]
fn a_geotiff_declaring_a_billion_cells_is_refused_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.tif");
    std::fs::write(&path, tiff_header_only(40_000, 25_000)).unwrap();
    let t = Instant::now();
    let e = geotiff::read_geotiff(&path, &GeoTiffUnits::LANDFIRE).unwrap_err().to_string();
    assert!(t.elapsed() < Duration::from_secs(1), "took {:?}", t.elapsed());
    assert!(e.contains("40000 × 25000"), "{e}");
    check_refuses(&path, "40000 × 25000");
    // a small header-only file is refused by its size, not by the budget
    std::fs::write(&path, tiff_header_only(300, 200)).unwrap();
    let e = geotiff::read_geotiff(&path, &GeoTiffUnits::LANDFIRE).unwrap_err().to_string();
    assert!(e.contains("declared size the bytes cannot hold"), "{e}");
}

/// An 8-band int16 GeoTIFF in LANDFIRE's order and units, with GeoKeys and GDAL_NODATA.
fn multiband_tiff(l: &Landscape, nodata: i16) -> Vec<u8> {
    let g = &l.grid;
    let n = g.len();
    let q = |v: f32, k: f32| if v.is_nan() { nodata } else { (v * k).round() as i16 };
    let mut data = Vec::with_capacity(n * 8);
    for i in 0..n {
        let slope_deg = (l.slope_pct[i] / 100.0).atan().to_degrees();
        let fuel = if l.fuel_model[i] == 0 { nodata } else { l.fuel_model[i] as i16 };
        data.extend_from_slice(&[
            q(l.elevation_m[i], 1.0),
            q(slope_deg, 1.0),
            q(l.aspect_deg[i], 1.0),
            fuel,
            q(l.canopy_cover_pct[i], 1.0),
            q(l.canopy_height_m[i], 10.0),
            q(l.canopy_base_height_m[i], 10.0),
            q(l.canopy_bulk_density_kg_per_m3[i], 100.0),
        ]);
    }
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut enc = TiffEncoder::new(&mut buf).unwrap();
        let mut img = enc.new_image::<colortype::GrayI16>(g.ncols as u32, g.nrows as u32).unwrap();
        img.extra_samples(&[ExtraSamples::Unspecified; 7]).unwrap();
        georef_tags(img.encoder(), g, &nodata.to_string());
        img.write_data(&data).unwrap();
    }
    buf.into_inner()
}

/// GeoKeys of EPSG:5070 as GDAL writes them: model type projected, raster type area, the code.
fn geokey_directory() -> Vec<u16> {
    vec![1, 1, 0, 3, 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, 5070]
}

fn georef_tags<W: std::io::Write + std::io::Seek, K: tiff::encoder::TiffKind>(
    e: &mut tiff::encoder::DirectoryEncoder<'_, W, K>,
    g: &LandscapeGrid,
    nodata: &str,
) {
    e.write_tag(Tag::ModelPixelScaleTag, &[g.cell_m, g.cell_m, 0.0][..]).unwrap();
    e.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, g.x_min_m, g.y_max_m(), 0.0][..]).unwrap();
    e.write_tag(Tag::GeoKeyDirectoryTag, &geokey_directory()[..]).unwrap();
    e.write_tag(Tag::GeoDoubleParamsTag, &[0.0f64][..]).unwrap();
    e.write_tag(Tag::GeoAsciiParamsTag, "NAD83 / Conus Albers|").unwrap();
    e.write_tag(Tag::GdalNodata, nodata).unwrap();
}

/// A one-band float32 GeoTIFF of `values`.
fn layer_tiff(g: &LandscapeGrid, values: &[f32], nodata: &str) -> Vec<u8> {
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut enc = TiffEncoder::new(&mut buf).unwrap();
        let mut img = enc.new_image::<colortype::Gray32Float>(g.ncols as u32, g.nrows as u32).unwrap();
        georef_tags(img.encoder(), g, nodata);
        img.write_data(values).unwrap();
    }
    buf.into_inner()
}

#[test]
fn multiband_geotiff_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let mut l = small();
    l.elevation_m[5] = f32::NAN;
    let path = dir.path().join("landscape.tif");
    std::fs::write(&path, multiband_tiff(&l, -9999)).unwrap();
    let back = Landscape::read(&path).unwrap();
    assert_eq!(back.grid, l.grid);
    assert_eq!(back.fuel_model, l.fuel_model);
    assert!(back.elevation_m[5].is_nan(), "GDAL_NODATA read as NODATA");
    close(&back.elevation_m, &l.elevation_m, 0.0, "elevation");
    close(&back.slope_pct, &l.slope_pct, 1.0, "slope (whole degrees)");
    close(&back.aspect_deg, &l.aspect_deg, 0.0, "aspect");
    close(&back.canopy_height_m, &l.canopy_height_m, 1e-5, "height");
    close(&back.canopy_bulk_density_kg_per_m3, &l.canopy_bulk_density_kg_per_m3, 1e-6, "density");
    // a file without GDAL_NODATA: −9999 is NODATA by LANDFIRE's convention
    let plain = dir.path().join("plain.tif");
    let g = l.grid;
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut enc = TiffEncoder::new(&mut buf).unwrap();
        let mut img = enc.new_image::<colortype::GrayI16>(g.ncols as u32, g.nrows as u32).unwrap();
        img.extra_samples(&[ExtraSamples::Unspecified; 4]).unwrap();
        img.encoder().write_tag(Tag::ModelPixelScaleTag, &[g.cell_m, g.cell_m, 0.0][..]).unwrap();
        img.encoder().write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, g.x_min_m, g.y_max_m(), 0.0][..]).unwrap();
        let mut data = vec![102i16; g.len() * 5];
        data[0] = -9999; // elevation of cell 0
        img.write_data(&data).unwrap();
    }
    std::fs::write(&plain, buf.into_inner()).unwrap();
    let five = Landscape::read(&plain).unwrap();
    assert!(five.elevation_m[0].is_nan() && five.elevation_m[1] == 102.0);
    assert!(!five.has_canopy);
    let keys = geotiff::read_geokeys(&path).unwrap().unwrap();
    assert_eq!(keys.directory, geokey_directory());
    assert_eq!(keys.ascii, "NAD83 / Conus Albers|");
    assert_eq!(geotiff::geokey_short(&keys, 3072), Some(5070));
    let (code, out, err) = common::firefront(&["check", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("4 × 3 cells of 30 m") && out.contains("SH5 145: 1"), "{out}");
}

#[test]
fn geotiff_layers_one_file_each() {
    let dir = tempfile::tempdir().unwrap();
    let l = small();
    let g = l.grid;
    let write = |name: &str, v: &[f32]| {
        let p = dir.path().join(name);
        std::fs::write(&p, layer_tiff(&g, v, "nan")).unwrap();
        p
    };
    let fuel: Vec<f32> = l.fuel_model.iter().map(|&f| f as f32).collect();
    let scaled = |v: &[f32], k: f32| v.iter().map(|x| x * k).collect::<Vec<f32>>();
    let paths = LayerPaths {
        elevation: write("elev.tif", &l.elevation_m),
        slope: Some(write("slope.tif", &l.slope_pct)),
        aspect: None,
        fuel_model: write("fuel.tif", &fuel),
        canopy_cover: Some(write("cc.tif", &l.canopy_cover_pct)),
        canopy_height: Some(write("ch.tif", &scaled(&l.canopy_height_m, 10.0))),
        canopy_base_height: Some(write("cbh.tif", &scaled(&l.canopy_base_height_m, 10.0))),
        canopy_bulk_density: Some(write("cbd.tif", &scaled(&l.canopy_bulk_density_kg_per_m3, 100.0))),
    };
    let units = GeoTiffUnits { slope: SlopeUnits::Percent, ..GeoTiffUnits::LANDFIRE };
    let back = geotiff::read_geotiff_layers(&paths, &units).unwrap();
    assert_eq!(back.fuel_model, l.fuel_model);
    close(&back.slope_pct, &l.slope_pct, 1e-4, "slope");
    close(&back.canopy_bulk_density_kg_per_m3, &l.canopy_bulk_density_kg_per_m3, 1e-6, "density");
    // no aspect layer: derived from the elevation (rising east along rows → faces west)
    assert!(back.notices.iter().any(|n| n.contains("aspect: not in the file")), "{:?}", back.notices);
    // elevation rises 0.1 m/m to the east and 0.4 m/m to the south: downslope is 14.04° west of north
    close(&back.aspect_deg, &[345.963_76; 12], 1e-3, "aspect");
    // a layer on another grid is refused, naming it
    let other = LandscapeGrid { x_min_m: g.x_min_m + 30.0, ..g };
    let off = dir.path().join("off.tif");
    std::fs::write(&off, layer_tiff(&other, &l.slope_pct, "nan")).unwrap();
    let e = geotiff::read_geotiff_layers(&LayerPaths { slope: Some(off.clone()), ..paths.clone() }, &units)
        .unwrap_err()
        .to_string();
    assert!(e.contains(&off.display().to_string()) && e.contains("not on the grid"), "{e}");
    // the directory reader finds the layers by name, and refuses two of one kind
    std::fs::remove_file(&off).unwrap();
    let by_name = Landscape::read(dir.path()).unwrap();
    assert_eq!(by_name.fuel_model, l.fuel_model);
    std::fs::copy(dir.path().join("slope.tif"), dir.path().join("dup_slope.tif")).unwrap();
    let e = Landscape::read(dir.path()).unwrap_err().to_string();
    assert!(e.contains("slope: 2 files"), "{e}");
}

/// How [`tiff_with`] georeferences its image.
enum Georef {
    Transform([f64; 16]),
    /// Pixel scale 10 m, the tiepoint (1005, 4995) at a cell centre (PixelIsPoint).
    PointTiepoint,
}

/// A one-band int16 image of 7s georeferenced by `how`.
fn tiff_with(w: u32, h: u32, how: &Georef) -> Vec<u8> {
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut enc = TiffEncoder::new(&mut buf).unwrap();
        let mut img = enc.new_image::<colortype::GrayI16>(w, h).unwrap();
        let e = img.encoder();
        match how {
            Georef::Transform(m) => e.write_tag(Tag::ModelTransformationTag, &m[..]).unwrap(),
            Georef::PointTiepoint => {
                e.write_tag(Tag::ModelPixelScaleTag, &[10.0, 10.0, 0.0][..]).unwrap();
                e.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, 1005.0, 4995.0, 0.0][..]).unwrap();
                e.write_tag(Tag::GeoKeyDirectoryTag, &[1u16, 1, 0, 1, 1025, 0, 1, 2][..]).unwrap();
            }
        }
        img.write_data(&vec![7i16; (w * h) as usize]).unwrap();
    }
    buf.into_inner()
}

#[test]
fn geotiff_transformation_and_pixel_is_point() {
    let dir = tempfile::tempdir().unwrap();
    let elev = dir.path().join("elevation.tif");
    let fuel = dir.path().join("fuel.tif");
    // north-up ModelTransformation: x = 10 col + 1000, y = −10 row + 5000
    let m = [10.0, 0.0, 0.0, 1000.0, 0.0, -10.0, 0.0, 5000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    std::fs::write(&elev, tiff_with(3, 2, &Georef::Transform(m))).unwrap();
    std::fs::write(&fuel, tiff_with(3, 2, &Georef::Transform(m))).unwrap();
    let l = Landscape::read(dir.path()).unwrap();
    assert_eq!(l.grid, LandscapeGrid { ncols: 3, nrows: 2, x_min_m: 1000.0, y_min_m: 4980.0, cell_m: 10.0 });
    assert_eq!(l.fuel_model, vec![7; 6]);
    // rotated: refused, naming the file
    let mut r = m;
    r[1] = 0.5;
    std::fs::write(&elev, tiff_with(3, 2, &Georef::Transform(r))).unwrap();
    let e = Landscape::read(dir.path()).unwrap_err().to_string();
    assert!(e.contains("elevation.tif") && e.contains("rotated"), "{e}");
    // non-finite: refused, naming the file
    let mut nan = m;
    nan[3] = f64::NAN;
    std::fs::write(&elev, tiff_with(3, 2, &Georef::Transform(nan))).unwrap();
    check_refuses(&elev, "georeference: non-finite");
    // PixelIsPoint: the tiepoint is a cell centre, the grid starts half a cell west and north
    std::fs::write(&elev, tiff_with(3, 2, &Georef::PointTiepoint)).unwrap();
    std::fs::write(&fuel, tiff_with(3, 2, &Georef::PointTiepoint)).unwrap();
    let l = Landscape::read(dir.path()).unwrap();
    assert_eq!((l.grid.x_min_m, l.grid.y_max_m()), (1000.0, 5000.0));
}

#[test]
fn broken_geotiffs_exit_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let l = small();
    let write = |name: &str, bytes: &[u8]| {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    };
    let good = multiband_tiff(&l, -9999);
    check_refuses(&write("truncated.tif", &good[..good.len() / 2]), "");
    check_refuses(&write("junk.tif", b"not a tiff at all"), "not a TIFF file");
    check_refuses(&write("one-band.tif", &layer_tiff(&l.grid, &l.elevation_m, "nan")), "wrong band count: 1");
    let mut bad = l.clone();
    bad.fuel_model[3] = 57;
    check_refuses(&write("fuel.tif", &multiband_tiff(&bad, -9999)), "unknown code(s) 57");
    let mut empty = l.clone();
    empty.fuel_model = vec![0; 12];
    check_refuses(&write("nodata.tif", &multiband_tiff(&empty, -9999)), "NODATA in every cell");
    // no georeference at all
    let mut buf = std::io::Cursor::new(Vec::new());
    TiffEncoder::new(&mut buf).unwrap().write_image::<colortype::Gray8>(2, 2, &[1, 2, 3, 4]).unwrap();
    check_refuses(&write("plain.tif", &buf.into_inner()), "georeference: none");
}

#[test]
fn landfire_clip_reads_with_sane_layers() {
    let l = Landscape::read(&fixture("")).unwrap();
    assert_eq!((l.grid.ncols, l.grid.nrows, l.grid.cell_m), (48, 48, 30.0));
    assert_eq!((l.grid.x_min_m, l.grid.y_max_m()), (1_841_325.0, 2_609_205.0));
    assert!(l.has_canopy);
    // FBFM40 codes only (Scott & Burgan 101–204, non-burnable 91–99); the clip's histogram
    let count = |f: u16| l.fuel_model.iter().filter(|&&x| x == f).count();
    assert!(l.fuel_model.iter().all(|&f| (91..=99).contains(&f) || (101..=204).contains(&f)));
    assert_eq!((count(186), count(143), count(102), count(91)), (1533, 354, 137, 66));
    // values GDAL reads at pixels (col, row) (0, 0), (47, 47), (20, 30)
    let at = |c: usize, r: usize| r * 48 + c;
    assert_eq!(l.elevation_m[at(0, 0)], 516.0);
    assert_eq!(l.elevation_m[at(47, 47)], 379.0);
    assert_eq!(l.slope_pct[at(20, 30)], 10.0, "SlpP is percent");
    assert_eq!(l.aspect_deg[at(0, 0)], 53.0);
    assert!((l.canopy_height_m[at(0, 0)] - 19.0).abs() < 1e-5);
    assert!((l.canopy_base_height_m[at(0, 0)] - 10.0).abs() < 1e-5);
    assert!((l.canopy_bulk_density_kg_per_m3[at(0, 0)] - 0.01).abs() < 1e-6);
    assert_eq!(l.canopy_cover_pct[at(0, 0)], 85.0);
    let (lo, hi, nodata) = firefront::landscape::summary::range(&l.slope_pct);
    assert!(nodata == 0 && lo >= 0.0 && hi <= 100.0, "slope {lo}..{hi}");
    let (lo, hi, _) = firefront::landscape::summary::range(&l.aspect_deg);
    assert!(lo >= 0.0 && hi < 360.0, "aspect {lo}..{hi}");
    // LANDFIRE's −1 (flat) reads as aspect 0: 86 cells of the clip
    assert!(l.aspect_deg.iter().filter(|&&a| a == 0.0).count() >= 86);
    // raw GeoKeys of EPSG:5070 (projected model)
    let keys: GeoKeys = geotiff::read_geokeys(&fixture("LC20_Elev_220.tif")).unwrap().unwrap();
    assert_eq!(geotiff::geokey_short(&keys, 1024), Some(1), "{keys:?}");
}

#[test]
fn horn_matches_gdaldem_on_the_landfire_elevation() {
    let l = Landscape::read(&fixture("")).unwrap();
    let (s, a) =
        firefront::landscape::terrain::slope_aspect_horn(&l.elevation_m, l.grid.ncols, l.grid.nrows, l.grid.cell_m);
    // gdaldem slope -p / gdaldem aspect (GDAL 3.6) at (col, row)
    for (c, r, slope, aspect) in [
        (10, 10, 29.113_047, 80.942_11),
        (30, 20, 13.869_431, 147.264_77),
        (40, 5, 20.632_364, 223.363_42),
        (20, 30, 8.975_275, 68.198_59),
    ] {
        let i = r * 48 + c;
        assert!((s[i] - slope).abs() < 1e-3, "slope at ({c}, {r}): {} vs {slope}", s[i]);
        assert!((a[i] - aspect).abs() < 1e-3, "aspect at ({c}, {r}): {} vs {aspect}", a[i]);
    }
}

#[test]
fn landfire_multiband_matches_the_layer_files() {
    let units = GeoTiffUnits { slope: SlopeUnits::Percent, ..GeoTiffUnits::LANDFIRE };
    let one = geotiff::read_geotiff(&fixture("LF_landscape_8band.tif"), &units).unwrap();
    let layers = Landscape::read(&fixture("")).unwrap();
    assert_eq!(one.grid, layers.grid);
    assert_eq!(one.fuel_model, layers.fuel_model);
    assert_eq!(one.elevation_m, layers.elevation_m);
    assert_eq!(one.slope_pct, layers.slope_pct);
    assert_eq!(one.canopy_bulk_density_kg_per_m3, layers.canopy_bulk_density_kg_per_m3);
    let (code, out, err) = common::firefront(&["check", fixture("").to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("48 × 48 cells of 30 m") && out.contains("TL6 186: 1533"), "{out}");
}

#[test]
fn gdal_written_lcp_of_the_landfire_clip_matches_the_geotiffs() {
    // GDAL's LCP driver wrote it from LF_landscape_8band.tif (slope percent, heights m × 10,
    // density kg/m³ × 100: codes 1, 3, 3, 3), theme summaries and a .prj beside it
    let path = fixture("LF_clip_gdal.lcp");
    let h = LcpHeader::parse(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(h.units[..8], [0, 1, 2, 0, 1, 3, 3, 3]);
    assert_eq!((h.themes[3].lo, h.themes[3].hi, h.themes[3].num), (91, 189, 16));
    let lcp = Landscape::read(&path).unwrap();
    let tifs = Landscape::read(&fixture("")).unwrap();
    assert_eq!(lcp.grid, tifs.grid);
    assert_eq!(lcp.fuel_model, tifs.fuel_model);
    assert_eq!(lcp.elevation_m, tifs.elevation_m);
    assert_eq!(lcp.slope_pct, tifs.slope_pct);
    assert_eq!(lcp.aspect_deg, tifs.aspect_deg);
    assert_eq!(lcp.canopy_cover_pct, tifs.canopy_cover_pct);
    assert_eq!(lcp.canopy_height_m, tifs.canopy_height_m);
    assert_eq!(lcp.canopy_base_height_m, tifs.canopy_base_height_m);
    assert_eq!(lcp.canopy_bulk_density_kg_per_m3, tifs.canopy_bulk_density_kg_per_m3);
    assert!(lcp.crs.is_some() || lcp.notices.iter().any(|n| n.contains("LF_clip_gdal.prj")), "{:?}", lcp.notices);
}

/// Parse must end, without a panic, well within the time bound.
fn bounded<T>(f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let r = f();
    assert!(t.elapsed() < Duration::from_secs(2), "took {:?}", t.elapsed());
    r
}

/// 64 cases a property, or `PROPTEST_CASES` (a longer run: `PROPTEST_CASES=5000 cargo test
/// --release --test landscape_readers`).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn lcp_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..9000)) {
        let _ = bounded(|| lcp::parse_lcp(&bytes, "fuzz"));
    }

    #[test]
    fn lcp_mutations(edits in proptest::collection::vec((0usize..8000, any::<u8>()), 1..16), cut in 0usize..8000) {
        let mut bytes = lcp::write_lcp(&small());
        for (at, v) in edits {
            let n = bytes.len();
            bytes[at % n] = v;
        }
        if cut % 3 == 0 {
            bytes.truncate(cut);
        }
        if let Ok(l) = bounded(|| lcp::parse_lcp(&bytes, "fuzz")) {
            prop_assert_eq!(l.fuel_model.len(), l.grid.len());
        }
    }

    #[test]
    fn geotiff_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let _ = bounded(|| geotiff::parse_geotiff(&bytes, "fuzz", &GeoTiffUnits::LANDFIRE));
    }

    #[test]
    fn geotiff_mutations(edits in proptest::collection::vec((0usize..4000, any::<u8>()), 1..12), cut in 0usize..4000) {
        let mut bytes = multiband_tiff(&small(), -9999);
        for (at, v) in edits {
            let n = bytes.len();
            bytes[at % n] = v;
        }
        if cut % 3 == 0 {
            bytes.truncate(cut);
        }
        if let Ok(l) = bounded(|| geotiff::parse_geotiff(&bytes, "fuzz", &GeoTiffUnits::LANDFIRE)) {
            prop_assert_eq!(l.elevation_m.len(), l.grid.len());
        }
    }

    #[test]
    fn landfire_tiff_mutations(edits in proptest::collection::vec((0usize..14_000, any::<u8>()), 1..12)) {
        // compressed (Deflate), pixel-interleaved: the decompressor sees the damage too
        let mut bytes = std::fs::read(fixture("LF_landscape_8band.tif")).unwrap();
        for (at, v) in edits {
            let n = bytes.len();
            bytes[at % n] = v;
        }
        if let Ok(l) = bounded(|| geotiff::parse_geotiff(&bytes, "fuzz", &GeoTiffUnits::LANDFIRE)) {
            prop_assert_eq!(l.fuel_model.len(), l.grid.len());
        }
    }
}
