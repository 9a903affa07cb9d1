//! The `firefront` command line: parse, run, and turn errors into one message and an exit code
//! (2 for usage and input errors, 1 for failures at run time).

mod cli;

use clap::Parser;

fn main() {
    // Mesa's Vulkan device-select layer probes the window systems and prints
    // "error: XDG_RUNTIME_DIR is invalid …" on machines without a session; firefront needs no
    // window system, so turn that layer off unless the user chose otherwise. Set before any
    // thread starts.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
    let args = cli::Cli::parse();
    if let Err(e) = cli::run(args) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
