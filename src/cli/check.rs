use clap::Args;
use firefront::landscape::Landscape;
use firefront::scenario::Scenario;
use firefront::Result;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario file (TOML), or a landscape: FARSITE `.lcp`, GeoTIFF `.tif`/`.tiff`, a directory
    /// of LANDFIRE layer GeoTIFFs, or `demo`.
    pub file: PathBuf,
}

pub fn run(a: CheckArgs) -> Result<()> {
    if Landscape::is_landscape_path(&a.file) {
        let l = Landscape::open(&a.file.to_string_lossy())?;
        print!("{}", firefront::landscape::summary::summary(&l));
        return Ok(());
    }
    let s = Scenario::from_file(&a.file)?;
    // Rasters named by the file must also be readable.
    s.true_inputs(s.seed)?;
    println!("{}: ok (scenario `{}`)", a.file.display(), s.name);
    Ok(())
}
