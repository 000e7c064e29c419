//! `limbkit reproduce`.

use limbkit::study::reproduce;

use crate::cli::{Bar, CliError, Format, ReproduceArgs, print_table};

pub(crate) fn run(args: &ReproduceArgs, quiet: bool) -> Result<(), CliError> {
    args.output.precheck()?;
    let rep = reproduce::run(&Bar::new(quiet))?;
    args.output.write(&rep.outputs)?;
    match args.output.format {
        Format::Json => args.output.print_json(&rep)?,
        Format::Table => {
            print_table(&rep.table());
            let n = |s| rep.rows.iter().filter(|r| r.status == s).count();
            println!(
                "{} rows: {} match, {} differ, {} not reproducible",
                rep.rows.len(),
                n(reproduce::Status::Match),
                n(reproduce::Status::Differs),
                n(reproduce::Status::NotReproducible)
            );
        }
    }
    Ok(())
}
