//! The `acutus` command: parse, run, map the result to an exit code.

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(acutus::cli::main_with_args(std::env::args_os()))
}
