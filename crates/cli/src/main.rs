//! The `datamule` command line: collects the arguments and calls [`datamule_cli::cli::run`].

use std::io::Write;
use std::process::ExitCode;

use datamule_cli::error::ClosedPipeTolerant;

fn main() -> ExitCode {
    let mut stdout = ClosedPipeTolerant::new(std::io::stdout().lock());
    let result = datamule_cli::cli::run(std::env::args_os().skip(1), &mut stdout);
    // A flush failure other than a closed pipe is reported like any other write error.
    let result = result.and_then(|()| stdout.flush().map_err(datamule_cli::cli::CliError::Stdout));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            // Standard error may be closed too; a lost message must not become a panic.
            let _ = writeln!(std::io::stderr(), "error: {}", error.message());
            ExitCode::from(error.exit_code())
        }
    }
}
