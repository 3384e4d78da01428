//! The `evasolve` command: parses the arguments, runs the command, prints the error.

use std::process::ExitCode;

use clap::Parser;

use evasolve::cli::{self, Cli};

fn main() -> ExitCode {
    evasolve::util::io::remove_temporaries_on_interrupt();
    let parsed = match Cli::try_parse() {
        Ok(parsed) => parsed,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match cli::execute(parsed) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
