//! The `firefront` command line: parse, run, and turn errors into one message and an exit code
//! (2 for usage and input errors, 1 for failures at run time).

mod cli;

use clap::Parser;

fn main() {
    let args = cli::Cli::parse();
    if let Err(e) = cli::run(args) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
