//! `limbkit battery`.

use limbkit::study::battery;

use crate::cli::common::{CliError, Format, StudyCommandArgs, finite, print_table, study_source};

pub(crate) fn run(args: &StudyCommandArgs) -> Result<(), CliError> {
    if args.print_default {
        out!("{}", battery::DEFAULT_STUDY);
        return Ok(());
    }
    let src = study_source(args.study.as_deref(), "battery", battery::DEFAULT_STUDY)?;
    let study = battery::load(&src)?;
    args.output.precheck()?;
    let out = battery::run(&study)?;
    finite(&out)?;
    if args.output.out.is_some() {
        args.output.write(&out.outputs(&src)?)?;
    }
    match args.output.format {
        Format::Json => args.output.print_json(&out)?,
        Format::Table => {
            outln!(
                "battery: {} Ah at {} V, {} Wh usable; gait cycle {} s, {} steps per cycle",
                out.battery.capacity_ah,
                out.battery.nominal_voltage_v,
                limbkit::report::fmt_num(out.battery.usable_energy_wh, 5),
                out.cycle_time_s,
                out.steps_per_cycle
            );
            print_table(&out.table());
        }
    }
    Ok(())
}
