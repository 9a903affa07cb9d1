use clap::Args;
use firefront::scenario::Scenario;
use firefront::{Error, Result};

#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// Built-in scenario name: `paper` (Table I of the paper) or `landscape` (a commented landscape
    /// scenario on the demo landscape).
    pub name: String,
}

pub fn run(a: ScenarioArgs) -> Result<()> {
    match a.name.as_str() {
        "paper" => {
            print!("{}", Scenario::paper().to_commented_toml());
            Ok(())
        }
        "landscape" => {
            print!("{}", firefront::scenario::landscape::EXAMPLE);
            Ok(())
        }
        other => Err(Error::usage("NAME", format!("unknown built-in scenario `{other}` (expected: paper, landscape)"))),
    }
}
