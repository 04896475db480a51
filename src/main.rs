//! `tissuegrowth` command: see `cli` for the commands.
//! Exit status: 0 success, 1 a run ended with a numerical failure, 2 bad input or an
//! unusable output, 130 interrupted (SIGINT/SIGTERM) after saving the finished runs.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::try_main(cli::Cli::parse()) {
        Ok(cli::Status::Ok) => ExitCode::SUCCESS,
        Ok(cli::Status::RunFailed) => ExitCode::from(1),
        Ok(cli::Status::Interrupted) => ExitCode::from(130),
        Err(e) => {
            eprintln!("tissuegrowth: {e}");
            ExitCode::from(2)
        }
    }
}
