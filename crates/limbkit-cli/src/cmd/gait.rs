//! `limbkit gait summarize`: a gait recording in, strides, mean ± SD curves and design targets
//! out. Parse (clap into the library's option types), call [`gait::summarize`], print.

use std::path::PathBuf;
use std::str::FromStr;

use clap::{Args, Subcommand};
use limbkit::gait::angles::MarkerSpec;
use limbkit::gait::events::HeelStrikeSpec;
use limbkit::gait::filter::LowPass;
use limbkit::gait::read::Format;
use limbkit::gait::stride::{DEFAULT_POINTS, StrideBounds};
use limbkit::gait::summary::{ColumnSpec, GaitSummary};
use limbkit::gait::{self, GaitError, GaitFiles, GaitOptions, NamedBytes, Side};
use limbkit::report::fmt_num;
use limbkit::study;
use limbkit::units::{Mass, Time};

use crate::cli::common::{
    CliError, Format as OutFormat, OutputArgs, flag_name, print_table, read_input,
};

/// `limbkit gait`.
#[derive(Debug, Args)]
pub(crate) struct GaitArgs {
    #[command(subcommand)]
    pub command: GaitCommand,
}

/// The gait subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum GaitCommand {
    /// Strides, per-stride knee figures, mean ± SD curves (seed 000 Figure 6) and design targets
    /// from a gait recording (CSV/TSV/text, C3D, OpenSim .mot/.sto) or a normative table.
    #[command(after_help = SUMMARIZE_HELP)]
    Summarize(Box<SummarizeArgs>),
}

const SUMMARIZE_HELP: &str = "\
Examples:
  limbkit gait summarize data/gait/csu_hmc_treadmill_2d/rawdata.txt --markers leg2d,unit=m \\
      --heel-strike 'force:FP2.ForY>20N' --lowpass 6Hz --out treadmill/
  limbkit gait summarize data/gait/fukuchi2018_gaitkit_example/landmarks_xy_mm.csv \\
      --markers gaitkit --heel-strike kinematic --side left --format json
  limbkit gait summarize walk.mot --column knee=knee_angle_r --heel-strike times:0.54,1.61,2.68
  limbkit gait summarize data/gait/schwartz2008_normative/schwartz2008_sagittal_mean_sd.csv
  limbkit gait summarize data/gait/horst2019_s01/trials/S01_0002_IK.mot \
      --moment-file data/gait/horst2019_s01/trials/S01_0002_ID.sto --subject-mass 68.9kg \
      --force-file data/gait/horst2019_s01/trials/S01_0002_Gait_forces.sto \
      --heel-strike 'force:ground_force_1_v_2>20N+knee'

--markers SPEC: comma-separated ROLE=MARKER items (roles shoulder, hip, knee, ankle, heel, toe,
  pelvis; pelvis=A+B averages), presets leg2d ({S}SHO,{S}GTRO,{S}LEK,{S}LM,{S}HEE,{S}MT5) and
  gaitkit ({side}_hip, … , pelvis=left_hip+right_hip), unit=UNIT for coordinate columns without
  a unit suffix, forward=AXIS and up=AXIS (x, y, z, -x …; default x forward, y up for text,
  z up for C3D). {side}/{s}/{S} become right/r/R or left/l/L from --side. A marker M's columns
  are M.PosX, M_x, M.x or MX (unit suffix allowed, e.g. right_heel_x_mm).
Angles (deg out): hip flexion +, knee flexion + (0 = straight), ankle dorsiflexion +.
--heel-strike: force:COLUMN>20N (or < for a negative force; the column in --force-file if
  given), force:COLUMN>20N+knee (strikes off the plates from the knee angle, matched to a plate
  strike), times:t1,t2,..[;toe-off:t1,..], kinematic (Zeni et al. 2008, needs --markers), knee
  (the terminal-swing knee minimum), events (stored in a C3D; the default when the file has them).
--moment-file: joint moments on the gait file's time base (an OpenSim _ID.sto: moments in N m,
  flexion +, divided by --subject-mass); --force-file: force plates on their own time base.
--lowpass F: zero-phase 2nd-order Butterworth run forward and back, F = -3 dB of the combined
  filter (Winter's convention); no filtering without it.";

/// Arguments of `limbkit gait summarize`: the file, the options of [`GaitOptions`] (each parsed
/// by the library's `FromStr`), and the output options.
#[derive(Debug, Args)]
pub(crate) struct SummarizeArgs {
    /// The gait file.
    pub file: PathBuf,
    /// Joint moments on the gait file's time base (an OpenSim `_ID.sto`).
    #[arg(long, value_name = "FILE")]
    pub moment_file: Option<PathBuf>,
    /// Force plates of the trial, on their own time base (an OpenSim `_forces.sto`), for
    /// --heel-strike force:COLUMN>20N.
    #[arg(long, value_name = "FILE")]
    pub force_file: Option<PathBuf>,
    /// File type when the extension does not say: csv, tsv, txt, c3d, mot, normative.
    #[arg(long, value_name = "FORMAT", value_parser = option::<Format>)]
    pub input_format: Option<Format>,
    /// Name of the time column (default: time, timestamp, t; unit suffix allowed, bare = s).
    #[arg(long, value_name = "NAME")]
    pub time_column: Option<String>,
    /// A column for a joint angle or moment: `joint=NAME[:unit]`, joint = hip, knee, ankle,
    /// hip_moment, knee_moment, ankle_moment; NAME may start with '-' to negate. Repeatable.
    #[arg(long = "column", value_name = "JOINT=NAME[:UNIT]", value_parser = option::<ColumnSpec>)]
    pub columns: Vec<ColumnSpec>,
    /// Compute angles from markers (see below for SPEC).
    #[arg(long, value_name = "SPEC", value_parser = option::<MarkerSpec>)]
    pub markers: Option<MarkerSpec>,
    /// How to find heel strikes: force:COLUMN>20N | times:t1,t2,.. | kinematic | events.
    #[arg(long, value_name = "METHOD", value_parser = option::<HeelStrikeSpec>)]
    pub heel_strike: Option<HeelStrikeSpec>,
    /// The leg: right or left.
    #[arg(long, default_value_t = Side::default(), value_parser = option::<Side>)]
    pub side: Side,
    /// Zero-phase low-pass cutoff (e.g. 6Hz); none unless given.
    #[arg(long, value_name = "FREQ", value_parser = option::<LowPass>)]
    pub lowpass: Option<LowPass>,
    /// Longest gap (NaN run) filled by linear interpolation; strides touching a longer one are
    /// excluded.
    #[arg(long, value_name = "DURATION", default_value_t = default_max_gap(), value_parser = Time::parse)]
    pub max_gap: Time,
    /// Points of a normalised stride (0–100 %).
    #[arg(long, default_value_t = DEFAULT_POINTS)]
    pub points: usize,
    /// Gait-cycle duration for a normative table's angular speed (default 1.2 s).
    #[arg(long, value_name = "DURATION", value_parser = Time::parse)]
    pub cycle_time: Option<Time>,
    /// Body mass of the recorded subject: moment columns in N m are divided by it.
    #[arg(long, value_name = "MASS", value_parser = Mass::parse)]
    pub subject_mass: Option<Mass>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The library's default longest filled gap ([`StrideBounds`]).
fn default_max_gap() -> Time {
    Time::from_si(StrideBounds::default().max_gap_s)
}

impl SummarizeArgs {
    /// The library's options, as given on the command line.
    fn options(&self) -> GaitOptions {
        GaitOptions {
            input_format: self.input_format,
            time_column: self.time_column.clone(),
            columns: self.columns.clone(),
            markers: self.markers.clone(),
            heel_strike: self.heel_strike.clone(),
            side: Some(self.side),
            lowpass: self.lowpass,
            max_gap: Some(self.max_gap),
            points: Some(self.points),
            cycle_time: self.cycle_time,
            subject_mass: self.subject_mass,
        }
    }
}

pub(crate) fn run(args: &GaitArgs) -> Result<(), CliError> {
    match &args.command {
        GaitCommand::Summarize(a) => summarize(a),
    }
}

/// A gait option's field as its flag: `heel_strike` → `--heel-strike`, `columns` → `--column`
/// (the flag is given once per column).
fn flag(field: &str) -> String {
    match field {
        "columns" => "--column".into(),
        f => flag_name(f),
    }
}

/// clap's parser for a gait option: the library's `FromStr`, its message without the field
/// (clap names the flag) and with the other options it mentions spelled as flags.
fn option<T: FromStr<Err = GaitError>>(text: &str) -> Result<T, String> {
    text.parse()
        .map_err(|e: GaitError| e.spell_options(flag).reason())
}

fn summarize(a: &SummarizeArgs) -> Result<(), CliError> {
    a.output.precheck()?;
    let bytes = read_input(&a.file, "gait file")?;
    let name = a.file.display().to_string();
    let companion = |p: &Option<PathBuf>, flag: &str| {
        p.as_ref()
            .map(|p| Ok::<_, CliError>((p.display().to_string(), read_input(p, flag)?)))
            .transpose()
    };
    let moments = companion(&a.moment_file, "--moment-file")?;
    let forces = companion(&a.force_file, "--force-file")?;
    let files = GaitFiles {
        file: NamedBytes {
            name: &name,
            bytes: &bytes,
        },
        moment_file: named(&moments),
        force_file: named(&forces),
    };
    let out = gait::summarize_files(&files, &a.options())
        .map_err(|e| CliError::from(limbkit::Error::from(e.spell_options(flag))))?
        .spell_options(flag);
    a.output.write(&study::gait::outputs(&out)?)?;
    match a.output.format {
        OutFormat::Json => a.output.print_json(&out)?,
        OutFormat::Table => print_summary(&out),
    }
    Ok(())
}

/// A companion file read by [`summarize`] as the library's [`NamedBytes`].
fn named(f: &Option<(String, Vec<u8>)>) -> Option<NamedBytes<'_>> {
    f.as_ref().map(|(name, bytes)| NamedBytes {
        name: name.as_str(),
        bytes: bytes.as_slice(),
    })
}

fn print_summary(s: &GaitSummary) {
    outln!(
        "{}: {} leg, heel strikes by {}, {}",
        s.source,
        s.side,
        s.heel_strike_method,
        match s.lowpass_hz {
            Some(f) => format!("low-pass {} Hz", fmt_num(f, 4)),
            None => "no filtering".into(),
        }
    );
    if s.n_strides > 0 {
        print_table(&s.strides_table());
        outln!(
            "{} strides: knee RoM {}{} deg, peak swing flexion {}{} deg, stride {}{} s",
            s.n_strides,
            fmt_num(s.knee_rom_mean_deg.unwrap_or(f64::NAN), 4),
            s.knee_rom_sd_deg
                .map_or(String::new(), |d| format!(" ± {}", fmt_num(d, 3))),
            fmt_num(s.peak_swing_knee_flexion_mean_deg.unwrap_or(f64::NAN), 4),
            s.peak_swing_knee_flexion_sd_deg
                .map_or(String::new(), |d| format!(" ± {}", fmt_num(d, 3))),
            fmt_num(s.stride_duration_mean_s, 4),
            s.stride_duration_sd_s
                .map_or(String::new(), |d| format!(" ± {}", fmt_num(d, 3))),
        );
    }
    for e in &s.excluded_strides {
        outln!(
            "excluded stride {:.3}–{:.3} s: {}",
            e.t_start_s,
            e.t_end_s,
            e.reason
        );
    }
    let t = &s.design_targets;
    let (lo, hi) = t.knee_rom_interval_rad();
    let m = t.knee_moment_demand();
    outln!(
        "design targets: knee {}–{} deg over the mean cycle, knee moment {} N m/kg ({})",
        fmt_num(lo.to_degrees(), 4),
        fmt_num(hi.to_degrees(), 4),
        fmt_num(m.peak_n_m_per_kg, 3),
        m.source.brief()
    );
    for w in &s.warnings {
        outln!("note: {w}");
    }
}
