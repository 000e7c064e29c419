//! `limbkit cycloid design`: a cycloidal disc from flags and/or a study file, validated, with
//! loads, efficiency and CAD exports.

use std::path::PathBuf;

use clap::builder::TypedValueParser;
use clap::{Args, Subcommand};
use limbkit::mechanism::cycloid::Configuration;
use limbkit::study::StudySource;
use limbkit::study::api::{CycloidFlags, Naming, QuantityText};
use limbkit::study::cycloid;

use crate::cli::common::{
    CliError, Format, OutputArgs, finite, named_values, print_table, study_source,
};

/// Arguments of `limbkit cycloid`.
#[derive(Debug, Args)]
pub(crate) struct CycloidArgs {
    #[command(subcommand)]
    pub command: CycloidCommand,
}

/// The `cycloid` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum CycloidCommand {
    /// Design and validate a cycloidal disc; export drawing (SVG/PNG), DXF, STL and CSV.
    #[command(
        after_help = "Without a study file and flags the paper's Table 4 disc runs (it is invalid: K1 = 1.905, undercut). Flags override the study file's [disc] (or the built-in one).\nDefaults: thickness 6 mm, 8 output pins of the ring pin radius, no hole clearance, bore 0.3 D, output hole circle centred between bore and profile root, minimum web 2 mm, ring-fixed.\nWith --out, an invalid design is refused unless --force, which then exports it marked INVALID (and replaces a non-empty DIR).\nExample: limbkit cycloid design --lobes 12 --pin-circle-diameter 54.6mm --eccentricity 1.4mm --pin-radius 3.175mm --out disc/"
    )]
    Design(Box<DesignArgs>),
}

fn configurations() -> impl TypedValueParser<Value = Configuration> {
    named_values(Configuration::ALL.map(|c| (c.name(), c.description().to_string())))
}

/// Arguments of `limbkit cycloid design`.
#[derive(Debug, Args)]
pub(crate) struct DesignArgs {
    /// Study file (TOML). Without it, the built-in seed 000 Table 4 case.
    pub study: Option<PathBuf>,
    /// Print the built-in study file (Table 4) and exit.
    #[arg(long)]
    pub print_default: bool,
    /// Number of lobes n (the ring has n + 1 pins).
    #[arg(long, allow_hyphen_values = true)]
    pub lobes: Option<i64>,
    /// Pin-circle diameter D, e.g. 54.6mm.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub pin_circle_diameter: Option<String>,
    /// Eccentricity e, e.g. 1.4mm.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub eccentricity: Option<String>,
    /// Ring pin (roller) radius ε, e.g. 3.175mm.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub pin_radius: Option<String>,
    /// Disc thickness (default 6 mm).
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub thickness: Option<String>,
    /// Number of output pins / holes (default 8; 0 for none).
    #[arg(long, value_name = "COUNT")]
    pub output_pins: Option<u32>,
    /// Output pin radius (default: the ring pin radius).
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub output_pin_radius: Option<String>,
    /// Diametral clearance added to the output holes (default 0).
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub output_hole_clearance: Option<String>,
    /// Diameter of the output hole circle (default: centred in the web).
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub output_hole_circle_diameter: Option<String>,
    /// Centre bore diameter (default 0.3 D; 0 for none).
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub bore_diameter: Option<String>,
    /// Minimum material web (default 2 mm).
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub min_web: Option<String>,
    /// Which member is held (default ring-fixed).
    #[arg(long, value_parser = configurations())]
    pub configuration: Option<Configuration>,
    /// Output torque for pin forces and Hertz stress, e.g. "9.84 N m".
    #[arg(long, value_name = "TORQUE", allow_hyphen_values = true)]
    pub output_torque: Option<String>,
    /// Ring pin material: steel, aluminium, onyx.
    #[arg(long, value_name = "NAME")]
    pub pin_material: Option<String>,
    /// Disc material: steel, aluminium, onyx.
    #[arg(long, value_name = "NAME")]
    pub disc_material: Option<String>,
    /// Efficiency model: 0.89 / constant:0.89, basic-mesh:0.99 or pin-friction:0.05.
    #[arg(long, value_name = "MODEL")]
    pub efficiency: Option<String>,
    /// Include K profile points [phi_rad, x_mm, y_mm] in the JSON.
    #[arg(long, value_name = "K")]
    pub points: Option<usize>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The flags as the library's request (the library applies them to the study).
fn flags(args: &DesignArgs) -> CycloidFlags {
    let text = |t: &Option<String>| t.as_deref().map(QuantityText::from);
    CycloidFlags {
        lobes: args.lobes,
        pin_circle_diameter: text(&args.pin_circle_diameter),
        eccentricity: text(&args.eccentricity),
        pin_radius: text(&args.pin_radius),
        thickness: text(&args.thickness),
        output_pins: args.output_pins,
        output_pin_radius: text(&args.output_pin_radius),
        output_hole_clearance: text(&args.output_hole_clearance),
        output_hole_circle_diameter: text(&args.output_hole_circle_diameter),
        bore_diameter: text(&args.bore_diameter),
        min_web: text(&args.min_web),
        configuration: args.configuration.map(|c| c.name().to_string()),
        output_torque: text(&args.output_torque),
        pin_material: args.pin_material.clone(),
        disc_material: args.disc_material.clone(),
        efficiency: args.efficiency.clone(),
        points: args.points,
    }
}

pub(crate) fn run(args: &CycloidArgs) -> Result<(), CliError> {
    match &args.command {
        CycloidCommand::Design(a) => design(a),
    }
}

fn design(args: &DesignArgs) -> Result<(), CliError> {
    if args.print_default {
        out!("{}", cycloid::DEFAULT_STUDY);
        return Ok(());
    }
    let request = flags(args);
    let src = study_source(args.study.as_deref(), "cycloid", cycloid::DEFAULT_STUDY)?;
    let mut study = cycloid::load(&src)?;
    let said = request.apply(&mut study, Naming::Flag)?;
    args.output.precheck()?;
    let out = cycloid::run(&study)?;
    finite(&out.design_json(None))?;
    match args.output.format {
        Format::Json => args.output.print_json(&out.design_json(args.points))?,
        Format::Table => {
            let v = &out.validation;
            outln!(
                "cycloid disc n = {}, D = {} mm, e = {} mm, ε = {} mm: {}",
                out.disc.lobes,
                out.disc.pin_circle_diameter_mm,
                out.disc.eccentricity_mm,
                out.disc.pin_radius_mm,
                if v.valid { "VALID" } else { "INVALID DESIGN" }
            );
            print_table(&out.summary_table());
            if !v.findings.is_empty() {
                print_table(&out.findings_table());
            }
            if let Some(note) = &out.load_note {
                outln!("load analysis: {note}");
            }
        }
    }
    if args.output.out.is_some() {
        let report_src = if said.is_empty() {
            src.clone()
        } else {
            StudySource::new(
                src.name.clone(),
                format!(
                    "{}\n# overridden on the command line: {}\n",
                    src.text,
                    said.join(" ")
                ),
            )
        };
        let files = out.outputs(&report_src, args.output.force)?;
        args.output.write(&files)?;
    }
    Ok(())
}
