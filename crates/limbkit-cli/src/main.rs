//! `limbkit`: the command-line program. Thin by design: parse arguments, read files, call the
//! library, print or write the results. All science lives in the `limbkit` library crate.
//!
//! Exit codes: 0 success, 2 bad input (usage, file, parse, unit, validation), 1 internal failure.

mod cli;
mod cmd;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // A panic is a bug in limbkit, never the user's fault: report it briefly and exit 1.
    std::panic::set_hook(Box::new(|info| {
        // `println!` panics when stdout is a closed pipe (`limbkit ... | head`): that is the
        // reader's choice, not an error.
        let msg = info.to_string();
        if msg.contains("failed printing to stdout") && msg.contains("Broken pipe") {
            std::process::exit(0);
        }
        eprintln!("limbkit: internal error (please report): {info}");
        std::process::exit(1);
    }));
    let args = cli::Cli::parse();
    match cmd::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
