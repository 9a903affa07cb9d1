//! Write any landscape firefront reads (a LANDFIRE directory or GeoTIFF, an `.lcp`, `demo`) as a
//! FARSITE `.lcp` with firefront's own writer (`landscape::lcp::write_lcp`), and its CRS as an
//! ESRI `.prj` beside it, so FARSITE runs on the same landscape (docs/farsite-comparison.md).
//!
//! ```text
//! cargo run --release --example to_lcp -- LANDSCAPE OUT.lcp
//! ```

use firefront::landscape::lcp::write_lcp;
use firefront::landscape::Landscape;
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, out] = args.as_slice() else {
        eprintln!("usage: to_lcp LANDSCAPE OUT.lcp");
        std::process::exit(2);
    };
    let land = match Landscape::open(input) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let out = PathBuf::from(out);
    std::fs::write(&out, write_lcp(&land)).expect("write the .lcp");
    if let Some(crs) = &land.crs {
        std::fs::write(out.with_extension("prj"), crs.to_esri_wkt()).expect("write the .prj");
    }
    let g = land.grid;
    println!("{}: {} x {} cells of {} m from {}", out.display(), g.ncols, g.nrows, g.cell_m, land.source);
}
