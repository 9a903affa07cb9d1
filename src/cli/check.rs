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
        l.require_known_fuels(&[])?;
        print!("{}", firefront::landscape::summary::summary(&l));
        return Ok(());
    }
    let text = firefront::budget::read_text_limited(&a.file, firefront::limits::MAX_SCENARIO_BYTES)?;
    if firefront::scenario::landscape::is_landscape_scenario(&text) {
        let s = firefront::scenario::landscape::LandscapeScenario::from_file(&a.file)?;
        let l = Landscape::open(&s.landscape.file)?;
        l.require_known_fuels(&s.fuel_models.iter().map(|m| m.number).collect::<Vec<_>>())?;
        for p in s.paths() {
            if !p.exists() {
                return Err(firefront::Error::Invalid {
                    path: a.file.display().to_string(),
                    problems: vec![format!("{}: no such file", p.display())],
                });
            }
        }
        println!("{}: ok (landscape scenario on {})", a.file.display(), l.source);
        return Ok(());
    }
    let s = Scenario::from_file(&a.file)?;
    // Rasters named by the file must also be readable.
    s.true_inputs(s.seed)?;
    println!("{}: ok (scenario `{}`)", a.file.display(), s.name);
    Ok(())
}
