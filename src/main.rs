//! The `mirrorscope` binary: parses the command line and reports errors once.

use std::io::Write as _;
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
    // A mistyped command line is a user error: exit 1 (clap's own exit is 2,
    // which ../shared/spec/cli.md keeps for a failed `--compare`). Help and
    // the version are printed to stdout with 0.
    let cli = match mirrorscope::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 1 } else { 0 };
            // Printing can only fail on a closed stream; the exit code still says what happened.
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match mirrorscope::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            // A stderr nobody reads loses the message, not the exit code.
            let _ = writeln!(std::io::stderr(), "mirrorscope: {e:#}");
            ExitCode::from(1)
        }
    }
}
