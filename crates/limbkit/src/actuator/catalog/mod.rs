//! Motors from datasheets: the built-in catalog (`crates/limbkit/data/motors/*.toml`, embedded),
//! a user's motor file, validation, and the datasheet consistency check.
//!
//! * [`field`]: the datasheet values ([`Field`]) in SI, each [`MotorValue`] with its source.
//! * [`spec`]: [`MotorSpec`], read from TOML through [`crate::config::parse_toml`] (unknown keys
//!   rejected, errors with key and line) and validated (signs and ranges, naming the field).
//! * [`check`]: five consistency relations (`Kt = 1/Kv`, stall torque = `Kt·V/R`,
//!   `n0 = Kv·(V − I0·R)`, `τ = R_th·C`, copper loss at the continuous rating against the
//!   thermal rating) returning [`Finding`]s with the numbers, tolerance and why.
//! * [`table`]: the catalog, a motor's values and its findings as tables.
//!
//! The catalog holds four maxon motors with full datasheets (EC-4pole 30 200 W at 24 V and
//! 36 V, EC 45 flat 50 W and 70 W at 24 V), the Dephy ActPack 4.1 motor of the Open-Source Leg
//! (only Kt, resistance and current limits are printed), seed 000's outrunner (only its
//! 0.94 N·m peak torque is known) and seed 001's Table 5 motor twice: made consistent
//! (`ege_kucuk_2023`: La in mH, `Ke = Kt`) and as printed (`ege_kucuk_2023_printed`, which the
//! `Kt = 1/Kv` check flags: `Kb ≠ Km` breaks energy conservation). No equation of the papers is implemented here.

pub mod check;
pub mod error;
pub mod field;
pub mod spec;
pub mod table;

pub use check::{
    Check, Compared, Consistency, ConsistencyStatus, Finding, FindingStatus, Tolerance,
};
pub use error::MotorError;
pub use field::{Field, MotorKind, MotorValue, Source};
pub use spec::{COPPER_TEMPERATURE_COEFFICIENT, DATASHEET_AMBIENT_K, MotorSpec};
pub use table::{MotorSheet, MotorSummary, catalog_table};

/// The built-in motor files: (name, TOML text). The name is the file stem.
pub const CATALOG_FILES: [(&str, &str); 8] = [
    (
        "maxon_ec4pole30_305014",
        include_str!("../../../data/motors/maxon_ec4pole30_305014.toml"),
    ),
    (
        "maxon_ec4pole30_305013",
        include_str!("../../../data/motors/maxon_ec4pole30_305013.toml"),
    ),
    (
        "maxon_ec45flat_70w_24v",
        include_str!("../../../data/motors/maxon_ec45flat_70w_24v.toml"),
    ),
    (
        "maxon_ec45flat_50w_24v",
        include_str!("../../../data/motors/maxon_ec45flat_50w_24v.toml"),
    ),
    (
        "dephy_actpack41_direct_drive",
        include_str!("../../../data/motors/dephy_actpack41_direct_drive.toml"),
    ),
    (
        "al_kouzbary_2022_outrunner",
        include_str!("../../../data/motors/al_kouzbary_2022_outrunner.toml"),
    ),
    (
        "ege_kucuk_2023",
        include_str!("../../../data/motors/ege_kucuk_2023.toml"),
    ),
    (
        "ege_kucuk_2023_printed",
        include_str!("../../../data/motors/ege_kucuk_2023_printed.toml"),
    ),
];

/// Every built-in motor, in [`CATALOG_FILES`] order.
///
/// # Errors
/// [`MotorError::Catalog`] if a built-in file does not load (a bug, tested not to happen).
pub fn catalog() -> Result<Vec<MotorSpec>, MotorError> {
    CATALOG_FILES
        .iter()
        .map(|(name, text)| load_builtin(name, text))
        .collect()
}

/// The built-in motor called `name` (its file stem, e.g. `maxon_ec4pole30_305014`; case and
/// `-`/`_` are not significant).
///
/// # Errors
/// [`MotorError::UnknownMotor`] listing the catalog's names; [`MotorError::Catalog`] as for
/// [`catalog`].
pub fn by_name(name: &str) -> Result<MotorSpec, MotorError> {
    let key = name.trim().to_ascii_lowercase().replace('-', "_");
    match CATALOG_FILES.iter().find(|(n, _)| *n == key) {
        Some((n, text)) => load_builtin(n, text),
        None => Err(MotorError::UnknownMotor {
            name: name.to_string(),
            known: CATALOG_FILES
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        }),
    }
}

fn load_builtin(name: &str, text: &str) -> Result<MotorSpec, MotorError> {
    MotorSpec::from_toml(text, &format!("<built-in motor {name}>")).map_err(|e| {
        MotorError::Catalog {
            name: name.to_string(),
            message: e.to_string(),
        }
    })
}
