//! `limbkit chain fk|jacobian|ik|dynamics|compliance|export-urdf|export-mjcf|show`.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use limbkit::chain::states::{parse_joint_values, parse_states_csv, parse_vector3};
use limbkit::chain::{Chain, ChainError, JointQuantity, JointState, ModelSource};
use limbkit::study::chain::{self as study, IkMethod, StatesOutcome, TitledTables};
use limbkit::units::Dimension;

use crate::cli::common::{CliError, Format, finite, flag_name, print_table, read_text};

/// Arguments of `limbkit chain`.
#[derive(Debug, Args)]
pub(crate) struct ChainArgs {
    #[command(subcommand)]
    pub command: ChainCommand,
}

/// The `chain` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum ChainCommand {
    /// Forward kinematics: the end frame T_end (4x4) and every link frame.
    Fk(StateArgs),
    /// Geometric Jacobian J0 (6 x n, rows vx vy vz wx wy wz, base axes) and Jp (3 x n).
    Jacobian(StateArgs),
    /// Inverse kinematics of the end-frame origin: closed form for the seed-001 prosthesis (all
    /// branches), damped least squares with joint limits otherwise.
    Ik(IkArgs),
    /// Inverse dynamics tau(q, qd, qdd) by RNEA, mass matrix M, gravity G, Coriolis C(q,qd)qd.
    Dynamics(StateArgs),
    /// Compliance Cx = Jp K^-1 Jp^T (m/N) and deflection Cx F (seed 001 Eqs 20-21).
    Compliance(ComplianceArgs),
    /// Print the model as URDF.
    ExportUrdf(ModelArgs),
    /// Print the model as MJCF for MuJoCo (frames as export-urdf, one motor actuator per joint;
    /// with --motor and --ratio: gear, armature, damping and force range from the motor).
    ExportMjcf(MjcfArgs),
    /// Print the model's joints, limits and links.
    Show(ShowArgs),
}

/// Which model, and an optional gravity override.
#[derive(Debug, Args)]
pub(crate) struct ModelArgs {
    /// A DH model file (.toml), a URDF (.urdf), or builtin:NAME (prosthesis3, puma560).
    #[arg(long, default_value_t = ModelSource::default())]
    pub model: ModelSource,
    /// Gravity gx,gy,gz in base axes (default m/s^2; overrides the model's; a URDF model
    /// otherwise gets 0,0,-9.80665).
    #[arg(long, allow_hyphen_values = true)]
    pub gravity: Option<String>,
}

/// Joint states: one from flags or many from a CSV file.
#[derive(Debug, Args)]
pub(crate) struct StateArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Joint positions q1,q2,.. (rad, or m for prismatic joints; units allowed: "10 deg").
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Joint velocities (rad/s or m/s; default 0).
    #[arg(long, allow_hyphen_values = true)]
    pub qd: Option<String>,
    /// Joint accelerations (rad/s^2 or m/s^2; default 0).
    #[arg(long, allow_hyphen_values = true)]
    pub qdd: Option<String>,
    /// CSV file of states with columns q1..qn [qd1..qdn] [qdd1..qddn] (SI), instead of --q.
    #[arg(long, conflicts_with = "q")]
    pub states: Option<PathBuf>,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Arguments of `chain ik`.
#[derive(Debug, Args)]
pub(crate) struct IkArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Target position of the end-frame origin x,y,z in base axes (m; units allowed).
    #[arg(long, allow_hyphen_values = true)]
    pub target: String,
    /// Start of the numeric solver q1,q2,.. (default: the middle of each joint range, or 0).
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Use the damped-least-squares solver even when a closed form exists.
    #[arg(long)]
    pub numeric: bool,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Arguments of `chain compliance`.
#[derive(Debug, Args)]
pub(crate) struct ComplianceArgs {
    #[command(flatten)]
    pub state: StateArgs,
    /// Joint stiffnesses k1,k2,.. (N m/rad, N/m for prismatic joints; units allowed). Seed
    /// 001 Table 4 at 60 % infill: 107875,107875,107875.
    #[arg(long)]
    pub stiffness: String,
    /// Force fx,fy,fz at the end-frame origin in base axes (N). Seed 001 Section 7:
    /// 117.68,117.68,1176.8.
    #[arg(long, allow_hyphen_values = true)]
    pub force: Option<String>,
}

/// Arguments of `chain export-mjcf`.
#[derive(Debug, Args)]
pub(crate) struct MjcfArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Catalog motor(s) (`limbkit motor list`): one for every joint, or one per joint (repeat
    /// the flag or separate with commas). Needs --ratio.
    #[arg(long, value_delimiter = ',', requires = "ratio")]
    pub motor: Vec<String>,
    /// Gear ratio(s), motor speed / joint speed: one for every joint, or one per joint. Needs
    /// --motor.
    #[arg(
        long,
        value_delimiter = ',',
        requires = "motor",
        allow_hyphen_values = true
    )]
    pub ratio: Vec<String>,
}

/// Arguments of `chain show`.
#[derive(Debug, Args)]
pub(crate) struct ShowArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Print the model file of a built-in model (a starting point for your own) and exit.
    #[arg(long)]
    pub print_model: bool,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

impl From<ChainError> for CliError {
    fn from(e: ChainError) -> Self {
        limbkit::Error::from(e).into()
    }
}

fn input(msg: String) -> CliError {
    CliError::Input(msg)
}

fn read(path: &Path, what: &str) -> Result<String, CliError> {
    read_text(path, what)
}

fn load_model(args: &ModelArgs) -> Result<Chain, CliError> {
    let gravity = args
        .gravity
        .as_deref()
        .map(|g| parse_vector3(g, Dimension::Acceleration, &flag_name("gravity")))
        .transpose()?;
    let text = match args.model.path() {
        Some(path) => Some(read(path, "model file")?),
        None => None,
    };
    Ok(args.model.load(text.as_deref(), gravity)?)
}

fn joint_values(
    chain: &Chain,
    text: &str,
    quantity: JointQuantity,
    field: &str,
) -> Result<Vec<f64>, CliError> {
    Ok(parse_joint_values(
        chain,
        text,
        quantity,
        &flag_name(field),
    )?)
}

fn states(chain: &Chain, a: &StateArgs) -> Result<Vec<JointState>, CliError> {
    if let Some(path) = &a.states {
        let text = read(path, "states file")?;
        return Ok(parse_states_csv(
            &text,
            chain.dof(),
            &path.display().to_string(),
        )?);
    }
    let Some(q) = &a.q else {
        return Err(input(
            "give the joint positions with --q q1,q2,.. or a --states FILE.csv".into(),
        ));
    };
    let rates = |text: Option<&str>, quantity, field| match text {
        Some(t) => joint_values(chain, t, quantity, field),
        None => Ok(vec![0.0; chain.dof()]),
    };
    Ok(vec![JointState {
        q: joint_values(chain, q, JointQuantity::Position, "q")?,
        qd: rates(a.qd.as_deref(), JointQuantity::Velocity, "qd")?,
        qdd: rates(a.qdd.as_deref(), JointQuantity::Acceleration, "qdd")?,
    }])
}

/// Prints a chain outcome as one JSON document. Through `serde_json::Value`, whose objects
/// keep their keys sorted: the order the chain documents have always been printed in.
fn print_json<T: serde::Serialize>(outcome: &T) -> Result<(), CliError> {
    let doc = serde_json::to_value(outcome).map_err(|e| CliError::Internal(e.to_string()))?;
    let s = serde_json::to_string_pretty(&doc).map_err(|e| CliError::Internal(e.to_string()))?;
    outln!("{s}");
    Ok(())
}

/// Prints a per-state outcome: its JSON document, or its heading and each state's tables.
fn emit<S, E>(format: Format, outcome: &StatesOutcome<S, E>) -> Result<(), CliError>
where
    StatesOutcome<S, E>: serde::Serialize,
    S: TitledTables,
{
    finite(outcome)?;
    match format {
        Format::Json => print_json(outcome)?,
        Format::Table => {
            outln!("{}", outcome.heading());
            for state in outcome.tables() {
                if let Some(h) = state.heading {
                    outln!("{h}");
                }
                for (title, t) in state.tables {
                    outln!("{title}");
                    print_table(&t);
                }
            }
        }
    }
    Ok(())
}

pub(crate) fn run(args: &ChainArgs) -> Result<(), CliError> {
    match &args.command {
        ChainCommand::Fk(a) => {
            let chain = load_model(&a.model)?;
            let out = study::fk(&chain, &states(&chain, a)?)?;
            emit(a.format, &out)
        }
        ChainCommand::Jacobian(a) => {
            let chain = load_model(&a.model)?;
            let out = study::jacobian(&chain, &states(&chain, a)?)?;
            emit(a.format, &out)
        }
        ChainCommand::Ik(a) => ik(a),
        ChainCommand::Dynamics(a) => {
            let chain = load_model(&a.model)?;
            let out = study::dynamics(&chain, &states(&chain, a)?)?;
            emit(a.format, &out)
        }
        ChainCommand::Compliance(a) => compliance(a),
        ChainCommand::ExportUrdf(a) => {
            let chain = load_model(a)?;
            out!("{}", chain.to_urdf()?);
            Ok(())
        }
        ChainCommand::ExportMjcf(a) => export_mjcf(a),
        ChainCommand::Show(a) => show(a),
    }
}

fn export_mjcf(a: &MjcfArgs) -> Result<(), CliError> {
    let chain = load_model(&a.model)?;
    let motors = a
        .motor
        .iter()
        .map(|m| limbkit::actuator::catalog::by_name(m.trim()).map_err(limbkit::Error::from))
        .collect::<Result<Vec<_>, _>>()?;
    let ratios = a
        .ratio
        .iter()
        .map(|r| {
            r.trim().parse::<f64>().map_err(|_| {
                input(format!(
                    "{}: '{r}' is not a number (a gear ratio, e.g. 100)",
                    flag_name("ratio")
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    out!("{}", study::export_mjcf(&chain, &motors, &ratios)?);
    Ok(())
}

fn compliance(a: &ComplianceArgs) -> Result<(), CliError> {
    let chain = load_model(&a.state.model)?;
    let k = joint_values(&chain, &a.stiffness, JointQuantity::Stiffness, "stiffness")?;
    let force = a
        .force
        .as_deref()
        .map(|f| parse_vector3(f, Dimension::Force, &flag_name("force")))
        .transpose()?;
    let out = study::compliance(&chain, &states(&chain, &a.state)?, &k, force)?;
    emit(a.state.format, &out)
}

fn ik(a: &IkArgs) -> Result<(), CliError> {
    let chain = load_model(&a.model)?;
    let target = parse_vector3(&a.target, Dimension::Length, &flag_name("target"))?;
    let method = IkMethod::for_chain(&chain, a.numeric);
    // Only damped least squares starts from --q.
    let q0 = match (&a.q, method) {
        (Some(t), IkMethod::DampedLeastSquares) => {
            Some(joint_values(&chain, t, JointQuantity::Position, "q")?)
        }
        _ => None,
    };
    let out = study::ik(&chain, target, method, q0.as_deref())?;
    finite(&out)?;
    match a.format {
        Format::Json => print_json(&out),
        Format::Table => {
            outln!("{}", out.heading());
            print_table(&out.table());
            Ok(())
        }
    }
}

fn show(a: &ShowArgs) -> Result<(), CliError> {
    if a.print_model {
        let text = a.model.model.builtin_text().ok_or_else(|| {
            input("--print-model needs a built-in model (--model builtin:NAME)".into())
        })?;
        out!("{text}");
        return Ok(());
    }
    let chain = load_model(&a.model)?;
    let out = study::show(&chain);
    match a.format {
        Format::Json => print_json(&out),
        Format::Table => {
            outln!("{}", out.heading());
            print_table(&out.table());
            Ok(())
        }
    }
}
