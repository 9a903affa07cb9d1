use clap::Args;
use firefront::scenario::Scenario;
use firefront::Result;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario file (TOML).
    pub file: PathBuf,
}

pub fn run(a: CheckArgs) -> Result<()> {
    let s = Scenario::from_file(&a.file)?;
    // Rasters named by the file must also be readable.
    s.true_inputs(s.seed)?;
    println!("{}: ok (scenario `{}`)", a.file.display(), s.name);
    Ok(())
}
