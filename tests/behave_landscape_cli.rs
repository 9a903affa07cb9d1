//! `firefront behave --landscape`: the head fire of every cell, as FlamMap's basic run — its
//! rasters on the landscape's grid with its CRS, a summary, the same bytes on a rerun, and the
//! flags that do not apply refused by name. (Values against FlamMap: tests/flammap_reference.rs.)

mod common;

use common::firefront;

const FILES: [&str; 6] = [
    "rate_of_spread_m_per_min.tif",
    "horizontal_rate_of_spread_m_per_min.tif",
    "fireline_intensity_kw_per_m.tif",
    "flame_length_m.tif",
    "direction_max_spread_deg.tif",
    "crown_fire_activity.tif",
];

#[test]
fn behave_on_a_landscape_writes_every_cell_s_head_fire() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let o = out.display().to_string();
        let args = ["behave", "--landscape", "demo", "--fuel-moisture", "6,7,8,60,90", "--wind-20ft-m-s", "6"];
        let r = firefront(&[&args[..], &["--wind-from-deg", "270", "--out", &o], extra].concat());
        (out, r)
    };
    let (out, (code, stdout, stderr)) = run("a", &[]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.starts_with("behave: ") && stdout.contains("burnable cells of 40000 on demo"), "{stdout}");
    for f in FILES.iter().chain(&["summary.json"]) {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["crs"], "EPSG:5070 (NAD83 / Conus Albers)");
    assert_eq!((s["ncols"].as_u64(), s["nrows"].as_u64()), (Some(200), Some(200)));
    let burnable = s["burnable_cells"].as_u64().unwrap();
    let c = &s["crown_fire_cells"];
    let typed: u64 = ["surface", "passive", "active"].iter().map(|k| c[k].as_u64().unwrap()).sum();
    assert_eq!(typed, burnable);
    // the demo's lake and rock do not burn; most of it does
    assert!(burnable > 30_000 && burnable < 40_000, "{burnable}");
    assert_eq!(s["crown_method"], "scott-reinhardt");
    // a GeoTIFF with GeoKeys: the TIFF magic, and the projected CRS's EPSG code among its keys
    let tif = std::fs::read(out.join(FILES[0])).unwrap();
    assert_eq!(&tif[..4], b"II*\0");
    assert!(tif.windows(2).any(|w| w == 5070u16.to_le_bytes()), "no EPSG:5070 GeoKey");
    // the same inputs: the same bytes
    let (again, (code, _, stderr)) = run("b", &[]);
    assert_eq!(code, 0, "{stderr}");
    for f in FILES {
        assert_eq!(std::fs::read(out.join(f)).unwrap(), std::fs::read(again.join(f)).unwrap(), "{f}");
    }
    // a stronger wind (given as midflame, 4 m/s over every cell): faster heads than at a midflame
    // 1 m/s everywhere it burns, most of them running east before the west wind
    let base = ["behave", "--landscape", "demo", "--fuel-moisture", "6,7,8,60,90", "--wind-from-deg", "270"];
    let slow = dir.path().join("slow");
    let fast = dir.path().join("fast");
    for (d, mid) in [(&slow, "1"), (&fast, "4")] {
        let o = d.display().to_string();
        let (code, _, e) = firefront(&[&base[..], &["--wind-midflame-m-s", mid, "--out", &o]].concat());
        assert_eq!(code, 0, "{e}");
    }
    let (r_slow, r_fast) = (read_f32(&slow.join(FILES[0])), read_f32(&fast.join(FILES[0])));
    let direction = read_f32(&fast.join(FILES[4]));
    let (mut burning, mut east) = (0, 0);
    for i in 0..r_slow.len() {
        if r_slow[i] == -9999.0 {
            assert_eq!(r_fast[i], -9999.0, "cell {i}");
            continue;
        }
        assert!(r_fast[i] > r_slow[i], "cell {i}: {} vs {}", r_fast[i], r_slow[i]);
        burning += 1;
        east += ((direction[i] - 90.0).abs() < 45.0) as usize;
    }
    // the demo's hills turn some heads up their slopes; the wind drives most
    assert!(east as f64 > 0.9 * burning as f64, "{east} of {burning} heads within 45° of east");
}

/// The single band of a float GeoTIFF, row 0 north.
fn read_f32(path: &std::path::Path) -> Vec<f32> {
    let mut d = tiff::decoder::Decoder::new(std::fs::File::open(path).unwrap()).unwrap();
    match d.read_image().unwrap() {
        tiff::decoder::DecodingResult::F32(v) => v,
        _ => panic!("{}: not float32", path.display()),
    }
}

#[test]
fn behave_landscape_flags_name_themselves() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x").display().to_string();
    let base = ["behave", "--landscape", "demo", "--fuel-moisture", "6,7,8,60,90", "--wind-20ft-m-s", "6"];
    for (extra, flag) in [
        (vec!["--fuel-model", "GR2", "--out", &out], "--fuel-model"),
        (vec!["--slope-pct", "30", "--out", &out], "--slope-pct"),
        (vec!["--canopy-cover-pct", "50", "--out", &out], "--canopy-cover-pct"),
        (vec!["--json", "--out", &out], "--json"),
        (vec![], "--out"),
        (vec!["--waf", "1.5", "--out", &out], "--waf"),
        (vec!["--fms", "/nonexistent.fms", "--out", &out], "--fms"),
    ] {
        let (code, _, e) = firefront(&[&base[..], &extra].concat());
        assert_eq!(code, 2, "{flag}: {e}");
        assert!(e.contains(flag), "{flag}: {e}");
    }
    // a point without a fuel model, and --out without --landscape
    let (code, _, e) = firefront(&["behave", "--fuel-moisture", "6,7,8,60,90", "--wind-20ft-m-s", "6"]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--fuel-model"), "{e}");
    let (code, _, e) = firefront(&[
        "behave",
        "--fuel-model",
        "GR2",
        "--fuel-moisture",
        "6,7,8,60,90",
        "--wind-20ft-m-s",
        "6",
        "--out",
        &out,
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--out") && e.contains("--landscape"), "{e}");
    // an unreadable landscape names its file
    let (code, _, e) = firefront(&[
        "behave",
        "--landscape",
        "/nonexistent.lcp",
        "--fuel-moisture",
        "6,7,8,60,90",
        "--wind-20ft-m-s",
        "6",
        "--out",
        &out,
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("/nonexistent.lcp"), "{e}");
}

/// A landscape whose rasters would not fit the memory budget is refused before any is made.
#[test]
fn behave_landscape_rasters_fit_the_memory_budget() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x").display().to_string();
    let r = common::run(
        &["behave", "--landscape", "demo", "--fuel-moisture", "6,7,8,60,90", "--wind-20ft-m-s", "6", "--out", &out],
        &[("FIREFRONT_MAX_MEMORY", "1M")],
    );
    let e = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{e}");
    assert!(e.contains("memory budget") || e.contains("FIREFRONT_MAX_MEMORY"), "{e}");
    assert!(!dir.path().join("x").join("rate_of_spread_m_per_min.tif").exists());
}

/// FlamMap's inputs file (wind, moistures, foliar moisture, crown method) gives the rasters its
/// flags give; a weather stream is refused (one wind here).
#[test]
fn a_flammap_inputs_file_runs_as_its_flags() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let input = d.join("basic.input");
    std::fs::write(
        &input,
        "FLAMMAP INPUTS FILE VERSION 1.0\nFUEL_MOISTURES_DATA: 2\n0 6 7 8 60 90\n102 5 6 7 50 80\nWIND_SPEED: 10\n\
         WIND_DIRECTION: 225\nFOLIAR_MOISTURE_CONTENT: 90\nCROWN_FIRE_METHOD: Finney\nFLAMELENGTH:\nNUMBER_PROCESSORS: 2\n",
    )
    .unwrap();
    std::fs::write(d.join("m.fms"), "0 6 7 8 60 90\n102 5 6 7 50 80\n").unwrap();
    let (a, b) = (d.join("a"), d.join("b"));
    let (code, _, stderr) = firefront(&[
        "behave",
        "--landscape",
        "demo",
        "--farsite-input",
        input.to_str().unwrap(),
        "--out",
        a.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let (code, _, stderr) = firefront(&[
        "behave",
        "--landscape",
        "demo",
        "--fms",
        d.join("m.fms").to_str().unwrap(),
        "--wind-20ft-m-s",
        "4.4704",
        "--wind-from-deg",
        "225",
        "--foliar-moisture-pct",
        "90",
        "--crown-method",
        "finney",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    for f in ["rate_of_spread_m_per_min.tif", "fireline_intensity_kw_per_m.tif", "crown_fire_activity.tif"] {
        assert!(std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(), "{f} differs");
    }
    // a flag beside the file wins, and says so
    let (code, _, stderr) = firefront(&[
        "behave",
        "--landscape",
        "demo",
        "--farsite-input",
        input.to_str().unwrap(),
        "--wind-20ft-m-s",
        "3",
        "--out",
        d.join("c").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("not taken from the file: the wind flags"), "{stderr}");
    // a stream: exit 2 naming the file
    let stream = d.join("stream.input");
    std::fs::write(&stream, "RAWS_UNITS: English\nRAWS: 1\n2020 6 1 0800 80 13 0.00 8 250 100\n").unwrap();
    let (code, _, stderr) = firefront(&[
        "behave",
        "--landscape",
        "demo",
        "--farsite-input",
        stream.to_str().unwrap(),
        "--out",
        d.join("e").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("stream.input") && stderr.contains("takes one wind"), "{stderr}");
    // without --landscape the flag is refused
    let (code, _, stderr) = firefront(&[
        "behave",
        "--fuel-model",
        "GR2",
        "--wind-20ft-m-s",
        "4",
        "--farsite-input",
        input.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--farsite-input"), "{stderr}");
}
