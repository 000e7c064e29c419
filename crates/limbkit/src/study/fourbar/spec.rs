//! The four-bar synthesis study file: its tables (`[target]`, `[linkage]`, `[objective]`,
//! `[bounds]`, `[constraints]`, `[pso]`), [`load`], and the checks of the bounds and optimizer
//! settings the knee study shares (`checked_optimizer`).

use serde::{Deserialize, Serialize};

use crate::config::parse_toml;
use crate::error::InvalidInput;
use crate::mechanism::fourbar::fit::{
    CrankDirection, GrashofRequirement, N_VARIABLES, Objective, VARIABLE_NAMES,
};
use crate::mechanism::fourbar::{Branch, Flexion, FourBarError, KneeLink};
use crate::optimize::Pso;
use crate::study::StudySource;
use crate::study::error::Error;
use crate::units::{Angle, Mass, Quantity, Ratio, Torque, dim};

/// The embedded default: seed 000's problem on the Schwartz 2008 free-speed knee curve.
pub const DEFAULT_STUDY: &str = include_str!("../../../studies/fourbar.toml");

/// A built-in gait target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
pub enum BuiltinTarget {
    /// Schwartz et al. 2008 normative curves, free walking speed (mean ± SD of 83 children).
    #[serde(rename = "schwartz2008-free")]
    Schwartz2008Free,
    /// The CSU-HMC treadmill recording shipped with limbkit (2 strides, measured moments).
    #[serde(rename = "treadmill")]
    Treadmill,
}

/// `[target]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// The built-in target.
    pub builtin: BuiltinTarget,
}

/// `[linkage]`: the conventions of the synthesised knee.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkageSpec {
    /// Assembly branch.
    pub branch: Branch,
    /// Link carrying the shank.
    pub knee_link: KneeLink,
    /// Absolute angle of the knee link at the straight knee.
    pub knee_zero: Angle,
    /// Flexion sense of the knee link.
    pub knee_flexion: Flexion,
    /// Crank sense over the gait cycle.
    pub crank_direction: CrankDirection,
}

/// `[objective]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectiveSpec {
    /// What to minimise.
    pub kind: Objective,
}

/// A design variable's bound: a single value (fixed) or `[lo, hi]`. Read by hand (not as an
/// untagged enum) so that a bad bound says what is accepted and why this value is not:
/// `bounds.r1: a length bound is one value (fixed) or [lo, hi]: …`.
#[derive(Debug, Clone, Copy)]
pub enum Bound<D: dim::Dim> {
    /// Fixed at this value.
    Fixed(Quantity<D>),
    /// Free in [lo, hi].
    Range([Quantity<D>; 2]),
}

impl<'de, D: dim::Dim> Deserialize<'de> for Bound<D> {
    fn deserialize<De: serde::Deserializer<'de>>(deserializer: De) -> Result<Self, De::Error> {
        use serde::de::{self, IntoDeserializer, SeqAccess, Visitor};
        struct V<D>(std::marker::PhantomData<D>);
        impl<D: dim::Dim> V<D> {
            fn one<E: de::Error>(q: Result<Quantity<D>, E>, what: &str) -> Result<Quantity<D>, E> {
                q.map_err(|e| {
                    E::custom(format!(
                        "a {} bound is one value (fixed) or [lo, hi]; {what}: {e}",
                        D::DIMENSION
                    ))
                })
            }
        }
        impl<'de, D: dim::Dim> Visitor<'de> for V<D> {
            type Value = Bound<D>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(
                    f,
                    "one {} (fixed) or [lo, hi], each a number in {} or a string with a unit ({})",
                    D::DIMENSION,
                    D::DIMENSION.si_unit(),
                    D::DIMENSION.accepted()
                )
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Self::one(Quantity::deserialize(v.into_deserializer()), "the value")
                    .map(Bound::Fixed)
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Self::one(Quantity::deserialize(v.into_deserializer()), "the value")
                    .map(Bound::Fixed)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Self::one(Quantity::deserialize(v.into_deserializer()), "the value")
                    .map(Bound::Fixed)
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Self::one(Quantity::deserialize(v.into_deserializer()), "the value")
                    .map(Bound::Fixed)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut items: Vec<Quantity<D>> = Vec::with_capacity(2);
                loop {
                    let what = if items.is_empty() { "lo" } else { "hi" };
                    match seq.next_element::<Quantity<D>>() {
                        Ok(Some(q)) if items.len() < 2 => items.push(q),
                        Ok(Some(_)) => {
                            return Err(de::Error::invalid_length(3, &self));
                        }
                        Ok(None) => break,
                        Err(e) => return Self::one(Err(e), what).map(Bound::Fixed),
                    }
                }
                let n = items.len();
                let mut it = items.into_iter();
                match (it.next(), it.next()) {
                    (Some(lo), Some(hi)) => Ok(Bound::Range([lo, hi])),
                    _ => Err(de::Error::invalid_length(n, &self)),
                }
            }
        }
        deserializer.deserialize_any(V(std::marker::PhantomData))
    }
}

impl<D: dim::Dim + Copy> Bound<D> {
    /// The bound in SI, `(lo, hi)`; `lo = hi` for a fixed value.
    pub fn si(&self) -> (f64, f64) {
        match self {
            Bound::Fixed(v) => (v.si(), v.si()),
            Bound::Range([a, b]) => (a.si(), b.si()),
        }
    }
}

/// `[bounds]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec {
    /// Crank.
    pub r1: Bound<dim::Length>,
    /// Coupler.
    pub r2: Bound<dim::Length>,
    /// Rocker.
    pub r3: Bound<dim::Length>,
    /// Ground (alias `r4`).
    #[serde(alias = "r4")]
    pub rb: Bound<dim::Length>,
    /// Ground angle (alias `q0`).
    #[serde(alias = "q0")]
    pub theta0: Bound<dim::Angle>,
    /// Crank angle at heel strike.
    pub phase0: Bound<dim::Angle>,
}

impl BoundsSpec {
    /// The six bounds in SI (m, rad), in the order of [`VARIABLE_NAMES`].
    pub fn si(&self) -> [(f64, f64); N_VARIABLES] {
        [
            self.r1.si(),
            self.r2.si(),
            self.r3.si(),
            self.rb.si(),
            self.theta0.si(),
            self.phase0.si(),
        ]
    }
}

/// `[constraints]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    /// Transmission-angle limit.
    pub mu_min: Angle,
    /// Optional Grashof type.
    #[serde(default)]
    pub grashof: Option<GrashofRequirement>,
    /// Stance window of gait phase, [start, end).
    pub stance: [Ratio; 2],
    /// Body mass for the knee moment demand.
    pub body_mass: Mass,
    /// Torque available at the crank.
    pub crank_torque: Torque,
    /// Efficiency applied to the torque ratio.
    pub efficiency: Ratio,
}

/// `[pso]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PsoSpec {
    /// Swarm size.
    pub particles: usize,
    /// Generations after the initial swarm.
    pub generations: usize,
    /// Independent runs.
    pub repeats: usize,
    /// Master seed (each run's seed is derived from it).
    pub seed: u64,
}

/// A synthesis study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SynthesisStudy {
    /// The gait target.
    pub target: TargetSpec,
    /// Conventions of the knee.
    pub linkage: LinkageSpec,
    /// What to minimise.
    pub objective: ObjectiveSpec,
    /// Design-variable bounds.
    pub bounds: BoundsSpec,
    /// Constraints.
    pub constraints: ConstraintSpec,
    /// Optimizer settings.
    pub pso: PsoSpec,
}

/// Parses a synthesis study file.
///
/// # Errors
/// [`Error::StudyFile`] for syntax, unknown keys, missing fields and units.
pub fn load(src: &StudySource) -> Result<SynthesisStudy, Error> {
    Ok(parse_toml(&src.text, &src.name)?)
}

/// A four-bar error about a setting (`FourBarError::Setting`, e.g. from
/// [`crate::mechanism::fourbar::fit::Evaluator::new`]) as an input error naming the study-file
/// key: `keys` maps the library's field (`stance`) to the key (`constraints.stance`). Other
/// errors pass through.
pub(crate) fn at_key(e: FourBarError, keys: &[(&str, &str)]) -> Error {
    match e {
        FourBarError::Setting {
            field,
            value,
            reason,
        } => {
            let key = keys
                .iter()
                .find(|(f, _)| *f == field)
                .map_or(field, |(_, k)| k);
            InvalidInput::new(key, value, reason).into()
        }
        e => e.into(),
    }
}

/// Checks the six variable bounds (SI, in the order of [`VARIABLE_NAMES`]: lo ≤ hi, finite,
/// link lengths positive) and builds the optimizer of `pso` (Clerc–Kennedy constriction with
/// its swarm size and generations). `prefix` is the study-file path of the `bounds` and `pso`
/// tables, for the error messages (`""` or `"fourbar."`).
pub(crate) fn checked_optimizer(
    bounds: &[(f64, f64); N_VARIABLES],
    pso: &PsoSpec,
    prefix: &str,
) -> Result<Pso, Error> {
    for (k, (lo, hi)) in bounds.iter().enumerate() {
        let field = format!("{prefix}bounds.{}", VARIABLE_NAMES[k]);
        if !(lo.is_finite() && hi.is_finite()) || lo > hi {
            return Err(InvalidInput::new(field, format!("[{lo}, {hi}]"), "needs lo <= hi").into());
        }
        if k < 4 && *lo <= 0.0 {
            return Err(InvalidInput::new(
                field,
                format!("{lo} m"),
                "link lengths must be positive",
            )
            .into());
        }
    }
    crate::limits::swarm(
        &format!("{prefix}pso."),
        pso.particles,
        pso.generations,
        &format!("{prefix}pso.repeats"),
        pso.repeats,
    )?;
    Pso::clerc_kennedy()
        .to_builder()
        .particles(pso.particles)
        .generations(pso.generations)
        .build()
        .map_err(|e| InvalidInput::new(format!("{prefix}pso"), "", e.to_string()).into())
}
