//! `limbkit motor list | show NAME | check FILE.toml`: the built-in motor catalog, one motor's
//! values with their units and sources, and the consistency check of a datasheet.
//!
//! Exit codes: `check` exits 0 whenever the file is read and valid, and prints its findings,
//! failed ones included (an inconsistent datasheet is a result, not an error); it exits 2 for
//! an unreadable file, malformed TOML, an unknown key, a bad unit or a value out of range (the
//! message names the field and its line). `show` exits 2 for an unknown motor name.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use limbkit::actuator::catalog::{self, MotorSpec};

use crate::cli::common::{CliError, Format, print_table, read_input};

/// Arguments of `limbkit motor`.
#[derive(Debug, Args)]
pub(crate) struct MotorArgs {
    #[command(subcommand)]
    pub command: MotorCommand,
}

/// The `motor` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum MotorCommand {
    /// The built-in catalog: name, kind, voltage, Kt, peak and continuous torque, mass, source.
    List(FormatArg),
    /// One catalog motor: every value with its unit and source, and its consistency findings.
    Show {
        /// The motor's catalog name (as `motor list` shows it).
        name: String,
        #[command(flatten)]
        format: FormatArg,
    },
    /// Read, validate and check a motor file (TOML). Exits 0 with the findings printed, failed
    /// ones included; exits 2 only for an unreadable or invalid file.
    Check {
        /// The motor file (see crates/limbkit/data/motors/*.toml for the format).
        file: PathBuf,
        #[command(flatten)]
        format: FormatArg,
    },
}

/// The output format of a `motor` subcommand.
#[derive(Debug, Args)]
pub(crate) struct FormatArg {
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

pub(crate) fn run(args: &MotorArgs) -> Result<(), CliError> {
    match &args.command {
        MotorCommand::List(f) => {
            let motors = catalog::catalog().map_err(limbkit::Error::from)?;
            match f.format {
                Format::Json => {
                    let list: Vec<_> = motors.iter().map(MotorSpec::summary).collect();
                    print_json(&serde_json::json!({ "motors": list }))
                }
                Format::Table => {
                    print_table(&catalog::catalog_table(&motors));
                    Ok(())
                }
            }
        }
        MotorCommand::Show { name, format } => {
            let m = catalog::by_name(name).map_err(limbkit::Error::from)?;
            print_sheet(&m, format.format)
        }
        MotorCommand::Check { file, format } => {
            let bytes = read_input(file, "FILE")?;
            let text = String::from_utf8(bytes)
                .map_err(|_| CliError::Input(format!("{}: not UTF-8 text", file.display())))?;
            let m = MotorSpec::from_toml(&text, &file.display().to_string())
                .map_err(limbkit::Error::from)?;
            print_sheet(&m, format.format)
        }
    }
}

fn print_sheet(m: &MotorSpec, format: Format) -> Result<(), CliError> {
    let sheet = m.sheet();
    if format == Format::Json {
        return print_json(&sheet);
    }
    outln!("{} ({}): {}", m.name, m.id, m.kind);
    outln!("source: {}", m.source);
    print_table(&m.values_table());
    for n in &m.notes {
        outln!("note: {n}");
    }
    outln!();
    outln!("consistency: {}", sheet.consistency.headline());
    print_table(&sheet.consistency.table());
    for n in sheet.consistency.notes() {
        outln!("  {n}");
    }
    Ok(())
}

fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    let s = serde_json::to_string_pretty(value).map_err(|e| CliError::Internal(e.to_string()))?;
    outln!("{s}");
    Ok(())
}
