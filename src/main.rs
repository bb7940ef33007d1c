//! The `mirrorscope` binary: parses the command line and reports errors once.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = mirrorscope::cli::Cli::parse();
    match mirrorscope::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("mirrorscope: {e:#}");
            ExitCode::from(1)
        }
    }
}
