//! The `mirrorscope` binary: parses the command line and reports errors once.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // A decoder's panic on a malformed file is caught and reported as an error
    // naming the file (`io::inside_guard`); the default message would only say
    // the same thing worse, first.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !mirrorscope::io::inside_guard() {
            default_hook(info);
        }
    }));
    let cli = mirrorscope::cli::Cli::parse();
    match mirrorscope::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("mirrorscope: {e:#}");
            ExitCode::from(1)
        }
    }
}
