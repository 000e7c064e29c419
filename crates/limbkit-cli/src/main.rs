//! `limbkit`: the command-line program. Thin by design: parse arguments, read files, call the
//! library, print or write the results. All science lives in the `limbkit` library crate.
//!
//! Exit codes: 0 success, 2 bad input (usage, file, parse, unit, validation), 1 internal failure.

/// `print!` on stdout that never panics: a write error (a full disk, a closed pipe) is kept by
/// `cli::common::write_stdout` and reported when the command ends.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::common::write_stdout(format_args!($($arg)*))
    };
}

/// `println!` on stdout that never panics (see `out!`).
macro_rules! outln {
    () => {
        $crate::cli::common::write_stdout(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::cli::common::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

mod cli;
mod cmd;

use std::process::ExitCode;

use clap::Parser;

use cli::Command;
use cli::common::CliError;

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
    let result = run(args);
    // A write error on stdout (a full disk) is reported; a closed pipe is the reader's choice.
    let result = result.and(cli::common::finish_stdout());
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// Dispatches to the subcommand.
fn run(cli: cli::Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Reproduce(a) => cmd::reproduce::run(&a, cli.quiet),
        Command::Battery(a) => cmd::battery::run(&a),
        Command::Gait(a) => cmd::gait::run(&a),
        Command::Cycloid(a) => cmd::cycloid::run(&a),
        Command::Optimize(a) => cmd::optimize::run(&a, cli.quiet),
        Command::Chain(a) => cmd::chain::run(&a),
        Command::Fourbar(a) => cmd::fourbar::run(&a, cli.quiet),
        Command::Knee(a) => cmd::knee::run(&a, cli.quiet),
        Command::Leg(a) => cmd::leg::run(&a, cli.quiet),
        Command::Motor(a) => cmd::motor::run(&a),
        Command::Serve(a) => cmd::serve::run(&a),
        Command::Sweep(a) => cmd::sweep::run(&a, cli.quiet),
    }
}
