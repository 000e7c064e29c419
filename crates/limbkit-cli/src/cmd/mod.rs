//! One module per subcommand; each parses nothing itself and calls the library.

mod battery;
pub(crate) mod chain;
pub(crate) mod cycloid;
pub(crate) mod fourbar;
pub(crate) mod gait;
pub(crate) mod knee;
pub(crate) mod leg;
pub(crate) mod optimize;
mod reproduce;

use crate::cli::{Cli, CliError, Command};

/// Dispatches to the subcommand.
pub(crate) fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Reproduce(a) => reproduce::run(&a, cli.quiet),
        Command::Battery(a) => battery::run(&a),
        Command::Gait(a) => gait::run(&a),
        Command::Cycloid(a) => cycloid::run(&a),
        Command::Optimize(a) => optimize::run(&a, cli.quiet),
        Command::Chain(a) => chain::run(&a),
        Command::Fourbar(a) => fourbar::run(&a, cli.quiet),
        Command::Knee(a) => knee::run(&a, cli.quiet),
        Command::Leg(a) => leg::run(&a, cli.quiet),
    }
}
