//! `limbkit reproduce`.

use limbkit::study::{reproduce, row};

use clap::Args;

use crate::cli::common::{Bar, CliError, Format, OutputArgs, print_table};

/// Arguments of `limbkit reproduce`.
#[derive(Debug, Args)]
pub(crate) struct ReproduceArgs {
    #[command(flatten)]
    pub output: OutputArgs,
}

pub(crate) fn run(args: &ReproduceArgs, quiet: bool) -> Result<(), CliError> {
    args.output.precheck()?;
    let rep = reproduce::run(&Bar::new(quiet))?;
    args.output.write(&rep.outputs)?;
    match args.output.format {
        Format::Json => args.output.print_json(&rep)?,
        Format::Table => {
            print_table(&rep.table());
            let n = |s| rep.rows.iter().filter(|r| r.status == s).count();
            outln!(
                "{} rows: {} match, {} differ, {} not reproducible",
                rep.rows.len(),
                n(row::Status::Match),
                n(row::Status::Differs),
                n(row::Status::NotReproducible)
            );
        }
    }
    Ok(())
}
