//! Physical quantities written with their unit, parsed once at the boundary.
//!
//! Inside limbkit every number is plain SI `f64` (m, kg, s, rad, N·m, V, A, W, J, …). People write
//! study files and command-line flags in the units of their drawings and data sheets (`"30 mm"`,
//! `"33 deg"`, `"2910 g"`, `"4000 mAh"`), so this module converts *once*, where the text enters:
//!
//! * [`parse_quantity`] reads `"<number> <unit>"` (the space is optional: `30mm` = `30 mm`) for an
//!   expected [`Dimension`] and returns the SI value. A bare number means SI.
//! * [`Quantity<D>`] is a serde-deserializable SI value of a fixed dimension for study files: it
//!   accepts a TOML number (SI) or a string with a unit.
//! * A unit of the wrong dimension (`"2 kg"` where a length is expected) is a [`UnitError`] that
//!   names the value, the dimension found and the dimension expected; the study loader adds the
//!   field name.
//!
//! Unit spellings are matched case-sensitively after removing spaces and the product signs
//! `·`, `⋅`, `*` (so `N m`, `N·m` and `Nm` are the same unit), and after turning `²` into `^2`.
//! Every spelling belongs to exactly one dimension (tested), so an error can say what a misplaced
//! unit *is*. Torque and energy share SI base units but are kept apart on purpose: a torque is
//! written `N m`, an energy `J` or `Wh`.
//!
//! No equations from the papers live here; the conversion factors are exact definitions
//! (1 in = 25.4 mm, 1 deg = π/180 rad, 1 rpm = 2π/60 rad/s, 1 Wh = 3600 J, 1 Ah = 3600 C).

use std::f64::consts::PI;
use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize, Serializer};

/// The physical dimension of a quantity, with the units limbkit accepts for it.
///
/// The SI unit of each dimension is what the library stores; [`Dimension::units`] lists the
/// accepted spellings with the factor that converts one of them to SI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Dimension {
    /// Dimensionless ratio (efficiency, fraction); `%` divides by 100. SI: 1.
    Ratio,
    /// Length. SI: m.
    Length,
    /// Plane angle. SI: rad.
    Angle,
    /// Mass. SI: kg.
    Mass,
    /// Time. SI: s.
    Time,
    /// Frequency. SI: Hz (1/s).
    Frequency,
    /// Force. SI: N.
    Force,
    /// Torque (moment). SI: N·m.
    Torque,
    /// Rotational (joint) stiffness. SI: N·m/rad.
    RotationalStiffness,
    /// Linear (spring) stiffness. SI: N/m.
    LinearStiffness,
    /// Voltage. SI: V.
    Voltage,
    /// Electric current. SI: A.
    Current,
    /// Electrical resistance. SI: Ω.
    Resistance,
    /// Inductance. SI: H.
    Inductance,
    /// Power. SI: W.
    Power,
    /// Energy. SI: J.
    Energy,
    /// Electric charge (battery capacity). SI: C (A·s).
    Charge,
    /// Angular speed. SI: rad/s.
    AngularSpeed,
    /// Angular acceleration. SI: rad/s².
    AngularAcceleration,
    /// Linear speed. SI: m/s.
    Speed,
    /// Linear acceleration. SI: m/s².
    Acceleration,
    /// Moment of inertia. SI: kg·m².
    Inertia,
    /// Motor torque constant. SI: N·m/A.
    TorqueConstant,
    /// Motor back-EMF (speed) constant. SI: V·s/rad (numerically equal to N·m/A for an ideal motor).
    BackEmfConstant,
}

const DEG: f64 = PI / 180.0;
const RPM: f64 = 2.0 * PI / 60.0;

impl Dimension {
    /// Every dimension, in a stable order (used by tests and error messages).
    pub const ALL: [Dimension; 24] = [
        Dimension::Ratio,
        Dimension::Length,
        Dimension::Angle,
        Dimension::Mass,
        Dimension::Time,
        Dimension::Frequency,
        Dimension::Force,
        Dimension::Torque,
        Dimension::RotationalStiffness,
        Dimension::LinearStiffness,
        Dimension::Voltage,
        Dimension::Current,
        Dimension::Resistance,
        Dimension::Inductance,
        Dimension::Power,
        Dimension::Energy,
        Dimension::Charge,
        Dimension::AngularSpeed,
        Dimension::AngularAcceleration,
        Dimension::Speed,
        Dimension::Acceleration,
        Dimension::Inertia,
        Dimension::TorqueConstant,
        Dimension::BackEmfConstant,
    ];

    /// Human name of the dimension, as used in error messages ("a length").
    pub fn name(self) -> &'static str {
        match self {
            Dimension::Ratio => "dimensionless ratio",
            Dimension::Length => "length",
            Dimension::Angle => "angle",
            Dimension::Mass => "mass",
            Dimension::Time => "time",
            Dimension::Frequency => "frequency",
            Dimension::Force => "force",
            Dimension::Torque => "torque",
            Dimension::RotationalStiffness => "rotational stiffness",
            Dimension::LinearStiffness => "linear stiffness",
            Dimension::Voltage => "voltage",
            Dimension::Current => "current",
            Dimension::Resistance => "resistance",
            Dimension::Inductance => "inductance",
            Dimension::Power => "power",
            Dimension::Energy => "energy",
            Dimension::Charge => "charge",
            Dimension::AngularSpeed => "angular speed",
            Dimension::AngularAcceleration => "angular acceleration",
            Dimension::Speed => "speed",
            Dimension::Acceleration => "acceleration",
            Dimension::Inertia => "moment of inertia",
            Dimension::TorqueConstant => "torque constant",
            Dimension::BackEmfConstant => "back-EMF constant",
        }
    }

    /// The SI unit the library stores this dimension in, as written in docs and outputs.
    pub fn si_unit(self) -> &'static str {
        self.units()[0].0
    }

    /// Accepted unit spellings and the factor that converts a value in that unit to SI.
    ///
    /// The first entry is the SI unit (factor 1). Spellings are compared after removing spaces
    /// and product signs, so `"N m"` here also matches `"Nm"` and `"N·m"` in input.
    pub fn units(self) -> &'static [(&'static str, f64)] {
        match self {
            Dimension::Ratio => &[("1", 1.0), ("%", 0.01)],
            Dimension::Length => &[
                ("m", 1.0),
                ("cm", 1e-2),
                ("mm", 1e-3),
                ("um", 1e-6),
                ("µm", 1e-6),
                ("km", 1e3),
                ("in", 0.0254),
                ("ft", 0.3048),
            ],
            Dimension::Angle => &[
                ("rad", 1.0),
                ("mrad", 1e-3),
                ("deg", DEG),
                ("°", DEG),
                ("rev", 2.0 * PI),
            ],
            Dimension::Mass => &[("kg", 1.0), ("g", 1e-3), ("mg", 1e-6), ("lb", 0.453_592_37)],
            Dimension::Time => &[
                ("s", 1.0),
                ("ms", 1e-3),
                ("us", 1e-6),
                ("µs", 1e-6),
                ("min", 60.0),
                ("h", 3600.0),
            ],
            Dimension::Frequency => &[("Hz", 1.0), ("kHz", 1e3), ("1/s", 1.0)],
            Dimension::Force => &[
                ("N", 1.0),
                ("kN", 1e3),
                ("mN", 1e-3),
                ("lbf", 4.448_221_615_260_5),
            ],
            Dimension::Torque => &[
                ("N m", 1.0),
                ("mN m", 1e-3),
                ("N mm", 1e-3),
                ("kN m", 1e3),
                ("N cm", 1e-2),
            ],
            Dimension::RotationalStiffness => &[
                ("N m/rad", 1.0),
                ("N m/deg", 1.0 / DEG),
                ("kN m/rad", 1e3),
                ("N mm/rad", 1e-3),
            ],
            Dimension::LinearStiffness => {
                &[("N/m", 1.0), ("N/mm", 1e3), ("kN/m", 1e3), ("kN/mm", 1e6)]
            }
            Dimension::Voltage => &[("V", 1.0), ("mV", 1e-3), ("kV", 1e3)],
            Dimension::Current => &[("A", 1.0), ("mA", 1e-3)],
            Dimension::Resistance => &[
                ("ohm", 1.0),
                ("Ohm", 1.0),
                ("Ω", 1.0),
                ("mohm", 1e-3),
                ("mOhm", 1e-3),
                ("mΩ", 1e-3),
                ("kohm", 1e3),
                ("kOhm", 1e3),
                ("kΩ", 1e3),
            ],
            Dimension::Inductance => &[("H", 1.0), ("mH", 1e-3), ("uH", 1e-6), ("µH", 1e-6)],
            Dimension::Power => &[("W", 1.0), ("mW", 1e-3), ("kW", 1e3)],
            Dimension::Energy => &[
                ("J", 1.0),
                ("kJ", 1e3),
                ("mJ", 1e-3),
                ("Wh", 3600.0),
                ("kWh", 3.6e6),
                ("mWh", 3.6),
            ],
            Dimension::Charge => &[("C", 1.0), ("A s", 1.0), ("Ah", 3600.0), ("mAh", 3.6)],
            Dimension::AngularSpeed => &[
                ("rad/s", 1.0),
                ("deg/s", DEG),
                ("rpm", RPM),
                ("rev/s", 2.0 * PI),
                ("krpm", 1e3 * RPM),
            ],
            Dimension::AngularAcceleration => {
                &[("rad/s^2", 1.0), ("deg/s^2", DEG), ("rev/s^2", 2.0 * PI)]
            }
            Dimension::Speed => &[("m/s", 1.0), ("mm/s", 1e-3), ("km/h", 1.0 / 3.6)],
            Dimension::Acceleration => &[("m/s^2", 1.0), ("mm/s^2", 1e-3)],
            Dimension::Inertia => &[
                ("kg m^2", 1.0),
                ("g cm^2", 1e-7),
                ("kg cm^2", 1e-4),
                ("g mm^2", 1e-9),
                ("kg mm^2", 1e-6),
            ],
            Dimension::TorqueConstant => &[("N m/A", 1.0), ("mN m/A", 1e-3)],
            Dimension::BackEmfConstant => &[
                ("V s/rad", 1.0),
                ("V/(rad/s)", 1.0),
                ("V/rpm", 1.0 / RPM),
                ("mV/rpm", 1e-3 / RPM),
                ("V/krpm", 1e-3 / RPM),
            ],
        }
    }

    /// Conversion factor of `unit` (any accepted spelling) to SI, or `None` if `unit` is not a
    /// unit of this dimension.
    pub fn factor_of(self, unit: &str) -> Option<f64> {
        let key = compact(unit);
        self.units()
            .iter()
            .find(|(spelling, _)| compact(spelling) == key)
            .map(|&(_, f)| f)
    }

    /// A short list of accepted spellings, for error messages: `"m, cm, mm, in, …"`.
    pub fn accepted(self) -> String {
        self.units()
            .iter()
            .filter(|(s, _)| *s != "1")
            .map(|(s, _)| *s)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a quantity could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UnitError {
    /// Nothing was written.
    #[error("empty value where a {expected} ({accepted}) is expected", accepted = expected.accepted())]
    Empty {
        /// The dimension that was expected.
        expected: Dimension,
    },
    /// The text does not start with a number.
    #[error("'{text}' is not a number with a unit; write e.g. '{example}'")]
    Malformed {
        /// The text as written.
        text: String,
        /// An example of a well-formed value of the expected dimension.
        example: String,
    },
    /// The number is NaN or infinite.
    #[error("'{text}' is not a finite number")]
    NotFinite {
        /// The text as written.
        text: String,
    },
    /// The unit is not known to limbkit at all.
    #[error("'{text}': unknown unit '{unit}'; a {expected} is expected, in one of: {accepted}", accepted = expected.accepted())]
    UnknownUnit {
        /// The text as written.
        text: String,
        /// The unit part of it.
        unit: String,
        /// The dimension that was expected.
        expected: Dimension,
    },
    /// The unit is known but measures something else.
    #[error("'{text}' is a {found}, but a {expected} is expected ({accepted})", accepted = expected.accepted())]
    WrongDimension {
        /// The text as written.
        text: String,
        /// The dimension the unit belongs to.
        found: Dimension,
        /// The dimension that was expected.
        expected: Dimension,
    },
}

/// Removes spaces and product signs and normalises superscripts, for comparing unit spellings.
fn compact(unit: &str) -> String {
    unit.chars()
        .filter(|c| !c.is_whitespace() && !matches!(c, '·' | '⋅' | '*'))
        .map(|c| match c {
            'μ' => 'µ',
            c => c,
        })
        .collect::<String>()
        .replace('²', "^2")
        .replace('³', "^3")
}

/// The dimension that `unit` belongs to, if any (each spelling belongs to exactly one).
pub fn dimension_of(unit: &str) -> Option<(Dimension, f64)> {
    let key = compact(unit);
    Dimension::ALL.iter().find_map(|&d| {
        d.units()
            .iter()
            .find(|(s, _)| *s != "1" && compact(s) == key)
            .map(|&(_, f)| (d, f))
    })
}

/// Splits `text` into its leading decimal number and the rest (trimmed).
///
/// Accepts an optional sign, digits with an optional fraction, and an optional exponent
/// (`1e-3`, `2.5E+2`); an `e` not followed by digits is left to the unit (`3 e` is malformed later).
fn split_number(text: &str) -> Option<(f64, &str)> {
    let b = text.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let int_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - int_start;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let frac_start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        digits += i - frac_start;
    }
    if digits == 0 {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let exp_start = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j > exp_start {
            i = j;
        }
    }
    let value: f64 = text[..i].parse().ok()?;
    Some((value, text[i..].trim()))
}

/// Parses `"<number> [unit]"` as a quantity of dimension `expected` and returns its SI value.
///
/// A bare number is taken as SI. Examples: `parse_quantity("30 mm", Dimension::Length)` = 0.03,
/// `parse_quantity("33deg", Dimension::Angle)` = 0.5760, `parse_quantity("4000 mAh",
/// Dimension::Charge)` = 14 400 C.
///
/// # Errors
/// [`UnitError`] if the text is empty, not a number, not finite, has an unknown unit, or a unit
/// of another dimension.
pub fn parse_quantity(text: &str, expected: Dimension) -> Result<f64, UnitError> {
    let trimmed = text.trim();
    if trimmed.is_empty() {
        return Err(UnitError::Empty { expected });
    }
    let lower = trimmed.to_ascii_lowercase();
    if [
        "nan",
        "inf",
        "+inf",
        "-inf",
        "infinity",
        "+infinity",
        "-infinity",
    ]
    .iter()
    .any(|w| lower.starts_with(w))
    {
        return Err(UnitError::NotFinite {
            text: trimmed.to_string(),
        });
    }
    let (value, unit) = split_number(trimmed).ok_or_else(|| UnitError::Malformed {
        text: trimmed.to_string(),
        example: example(expected),
    })?;
    if !value.is_finite() {
        return Err(UnitError::NotFinite {
            text: trimmed.to_string(),
        });
    }
    if unit.is_empty() {
        return Ok(value);
    }
    if let Some(f) = expected.factor_of(unit) {
        let si = value * f;
        if !si.is_finite() {
            return Err(UnitError::NotFinite {
                text: trimmed.to_string(),
            });
        }
        return Ok(si);
    }
    match dimension_of(unit) {
        Some((found, _)) => Err(UnitError::WrongDimension {
            text: trimmed.to_string(),
            found,
            expected,
        }),
        None => Err(UnitError::UnknownUnit {
            text: trimmed.to_string(),
            unit: unit.to_string(),
            expected,
        }),
    }
}

/// Parses a comma-separated list of quantities of one dimension (`"0.1, 0.2 rad, 5 deg"`).
///
/// # Errors
/// The first element's [`UnitError`].
pub fn parse_list(text: &str, expected: Dimension) -> Result<Vec<f64>, UnitError> {
    if text.trim().is_empty() {
        return Err(UnitError::Empty { expected });
    }
    text.split(',')
        .map(|s| parse_quantity(s, expected))
        .collect()
}

/// Converts an SI value to `unit` (an accepted spelling of `dim`), for human-facing output.
///
/// Returns `None` if `unit` is not a unit of `dim`.
pub fn to_unit(si: f64, dim: Dimension, unit: &str) -> Option<f64> {
    dim.factor_of(unit).map(|f| si / f)
}

fn example(d: Dimension) -> String {
    match d.units().iter().find(|(s, _)| *s != "1") {
        Some((s, _)) => format!("1.5 {s}"),
        None => "1.5".to_string(),
    }
}

/// Marker types naming a [`Dimension`] at the type level, for [`Quantity`].
pub mod dim {
    use super::Dimension;

    /// A type-level dimension.
    pub trait Dim {
        /// The dimension this marker stands for.
        const DIMENSION: Dimension;
    }

    macro_rules! markers {
        ($($name:ident),* $(,)?) => {$(
            #[doc = concat!("Type-level marker for [`Dimension::", stringify!($name), "`].")]
            #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Default)]
            pub struct $name;
            impl Dim for $name {
                const DIMENSION: Dimension = Dimension::$name;
            }
        )*};
    }
    markers!(
        Ratio,
        Length,
        Angle,
        Mass,
        Time,
        Frequency,
        Force,
        Torque,
        RotationalStiffness,
        LinearStiffness,
        Voltage,
        Current,
        Resistance,
        Inductance,
        Power,
        Energy,
        Charge,
        AngularSpeed,
        AngularAcceleration,
        Speed,
        Acceleration,
        Inertia,
        TorqueConstant,
        BackEmfConstant,
    );
}

/// An SI value of dimension `D`, read from a study file as a number (SI) or a string with a unit.
///
/// It serializes as the bare SI number. Use [`Quantity::si`] to get the `f64` into the numeric core.
#[derive(Clone, Copy, PartialEq, PartialOrd, Default)]
pub struct Quantity<D> {
    si: f64,
    _dim: PhantomData<D>,
}

impl<D: dim::Dim> Quantity<D> {
    /// Wraps an SI value.
    pub const fn from_si(si: f64) -> Self {
        Self {
            si,
            _dim: PhantomData,
        }
    }

    /// The value in SI units (see [`Dimension::si_unit`]).
    pub const fn si(self) -> f64 {
        self.si
    }

    /// Parses `"<number> [unit]"` (see [`parse_quantity`]).
    ///
    /// # Errors
    /// [`UnitError`] as for [`parse_quantity`].
    pub fn parse(text: &str) -> Result<Self, UnitError> {
        parse_quantity(text, D::DIMENSION).map(Self::from_si)
    }

    /// The value converted to `unit`, or `None` if `unit` is not of this dimension.
    pub fn in_unit(self, unit: &str) -> Option<f64> {
        to_unit(self.si, D::DIMENSION, unit)
    }
}

impl<D: dim::Dim> fmt::Debug for Quantity<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.si, D::DIMENSION.si_unit())
    }
}

impl<D: dim::Dim> fmt::Display for Quantity<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.si, D::DIMENSION.si_unit())
    }
}

impl<D: dim::Dim> Serialize for Quantity<D> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(self.si)
    }
}

impl<'de, D: dim::Dim> Deserialize<'de> for Quantity<D> {
    fn deserialize<De: Deserializer<'de>>(deserializer: De) -> Result<Self, De::Error> {
        struct V<D>(PhantomData<D>);
        impl<D: dim::Dim> Visitor<'_> for V<D> {
            type Value = Quantity<D>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(
                    f,
                    "a {} as a number in {} or a string with a unit ({})",
                    D::DIMENSION,
                    D::DIMENSION.si_unit(),
                    D::DIMENSION.accepted()
                )
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                if v.is_finite() {
                    Ok(Quantity::from_si(v))
                } else {
                    Err(E::custom(UnitError::NotFinite {
                        text: v.to_string(),
                    }))
                }
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(Quantity::from_si(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(Quantity::from_si(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Quantity::parse(v).map_err(E::custom)
            }
        }
        deserializer.deserialize_any(V(PhantomData))
    }
}

/// A ratio (dimensionless; `"89 %"` = 0.89).
pub type Ratio = Quantity<dim::Ratio>;
/// A length in m.
pub type Length = Quantity<dim::Length>;
/// An angle in rad.
pub type Angle = Quantity<dim::Angle>;
/// A mass in kg.
pub type Mass = Quantity<dim::Mass>;
/// A time in s.
pub type Time = Quantity<dim::Time>;
/// A frequency in Hz.
pub type Frequency = Quantity<dim::Frequency>;
/// A force in N.
pub type Force = Quantity<dim::Force>;
/// A torque in N·m.
pub type Torque = Quantity<dim::Torque>;
/// A rotational stiffness in N·m/rad.
pub type RotationalStiffness = Quantity<dim::RotationalStiffness>;
/// A linear stiffness in N/m.
pub type LinearStiffness = Quantity<dim::LinearStiffness>;
/// A voltage in V.
pub type Voltage = Quantity<dim::Voltage>;
/// A current in A.
pub type Current = Quantity<dim::Current>;
/// A resistance in Ω.
pub type Resistance = Quantity<dim::Resistance>;
/// An inductance in H.
pub type Inductance = Quantity<dim::Inductance>;
/// A power in W.
pub type Power = Quantity<dim::Power>;
/// An energy in J.
pub type Energy = Quantity<dim::Energy>;
/// A charge in C (A·s).
pub type Charge = Quantity<dim::Charge>;
/// An angular speed in rad/s.
pub type AngularSpeed = Quantity<dim::AngularSpeed>;
/// An angular acceleration in rad/s².
pub type AngularAcceleration = Quantity<dim::AngularAcceleration>;
/// A speed in m/s.
pub type Speed = Quantity<dim::Speed>;
/// A linear acceleration in m/s².
pub type Acceleration = Quantity<dim::Acceleration>;
/// A moment of inertia in kg·m².
pub type Inertia = Quantity<dim::Inertia>;
/// A torque constant in N·m/A.
pub type TorqueConstant = Quantity<dim::TorqueConstant>;
/// A back-EMF constant in V·s/rad.
pub type BackEmfConstant = Quantity<dim::BackEmfConstant>;

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    fn ok(text: &str, d: Dimension, si: f64) {
        let v = parse_quantity(text, d).unwrap_or_else(|e| panic!("{text}: {e}"));
        assert!(close(v, si), "{text}: got {v}, want {si}");
    }

    #[test]
    fn every_dimension_in_its_units() {
        // Expected SI values are the unit definitions worked by hand.
        use Dimension::*;
        ok("30 mm", Length, 0.030);
        ok("30mm", Length, 0.030);
        ok("2.5 cm", Length, 0.025);
        ok("1 in", Length, 0.0254);
        ok("0.42", Length, 0.42);
        ok("0.42 m", Length, 0.42);
        ok("33 deg", Angle, 33.0 * PI / 180.0);
        ok("0.43706rad", Angle, 0.43706);
        ok("180°", Angle, PI);
        ok("2910 g", Mass, 2.910);
        ok("2.91 kg", Mass, 2.91);
        ok("2.52 s", Time, 2.52);
        ok("1 ms", Time, 1e-3);
        ok("6Hz", Frequency, 6.0);
        ok("1176.8 N", Force, 1176.8);
        ok("0.94 N m", Torque, 0.94);
        ok("82.25 N·m", Torque, 82.25);
        ok("7.5Nm", Torque, 7.5);
        ok("7.5 N*m", Torque, 7.5);
        ok("107875 N m/rad", RotationalStiffness, 107_875.0);
        ok("107875 Nm/rad", RotationalStiffness, 107_875.0);
        ok("378 kN/m", LinearStiffness, 378_000.0);
        ok("600 N/m", LinearStiffness, 600.0);
        ok("24 V", Voltage, 24.0);
        ok("3 A", Current, 3.0);
        ok("0.346 ohm", Resistance, 0.346);
        ok("0.346 Ω", Resistance, 0.346);
        ok("0.121 H", Inductance, 0.121);
        ok("0.121 mH", Inductance, 0.121e-3);
        ok("32.07 W", Power, 32.07);
        ok("5 J", Energy, 5.0);
        ok("118.4 Wh", Energy, 118.4 * 3600.0);
        ok("4 Ah", Charge, 14_400.0);
        ok("4000 mAh", Charge, 14_400.0);
        ok("1.65 rad/s", AngularSpeed, 1.65);
        ok("90 deg/s", AngularSpeed, PI / 2.0);
        ok("60 rpm", AngularSpeed, 2.0 * PI);
        ok("9.95 rad/s^2", AngularAcceleration, 9.95);
        ok("9.80665 m/s^2", Acceleration, 9.80665);
        ok("9.80665 m/s²", Acceleration, 9.80665);
        ok("1.2 m/s", Speed, 1.2);
        ok("0.043941 kg m^2", Inertia, 0.043941);
        ok("96.6 g cm^2", Inertia, 96.6e-7);
        ok("29.3e-3 N m/A", TorqueConstant, 0.0293);
        ok("29.3 mNm/A", TorqueConstant, 0.0293);
        ok("1.18e-2 V s/rad", BackEmfConstant, 0.0118);
        ok("1.18e-2 V/(rad/s)", BackEmfConstant, 0.0118);
        // 1 V/rpm = 60/(2π) V s/rad.
        ok("1 V/rpm", BackEmfConstant, 60.0 / (2.0 * PI));
        ok("89 %", Ratio, 0.89);
        ok("0.89", Ratio, 0.89);
        ok("-0.32 rad", Angle, -0.32);
        ok("+1.5e3 mm", Length, 1.5);
    }

    #[test]
    fn wrong_dimension_names_both_dimensions() {
        let e = parse_quantity("2 kg", Dimension::Length).unwrap_err();
        assert_eq!(
            e,
            UnitError::WrongDimension {
                text: "2 kg".into(),
                found: Dimension::Mass,
                expected: Dimension::Length
            }
        );
        let msg = e.to_string();
        assert!(
            msg.contains("'2 kg'") && msg.contains("mass") && msg.contains("length"),
            "{msg}"
        );
        // Torque and energy are kept apart.
        assert!(matches!(
            parse_quantity("5 J", Dimension::Torque),
            Err(UnitError::WrongDimension {
                found: Dimension::Energy,
                ..
            })
        ));
        assert!(matches!(
            parse_quantity("5 N m", Dimension::Energy),
            Err(UnitError::WrongDimension {
                found: Dimension::Torque,
                ..
            })
        ));
        assert!(matches!(
            parse_quantity("3 N/m", Dimension::RotationalStiffness),
            Err(UnitError::WrongDimension {
                found: Dimension::LinearStiffness,
                ..
            })
        ));
    }

    #[test]
    fn malformed_inputs_are_errors() {
        use Dimension::Length;
        assert!(matches!(
            parse_quantity("", Length),
            Err(UnitError::Empty { .. })
        ));
        assert!(matches!(
            parse_quantity("   ", Length),
            Err(UnitError::Empty { .. })
        ));
        assert!(matches!(
            parse_quantity("mm", Length),
            Err(UnitError::Malformed { .. })
        ));
        assert!(matches!(
            parse_quantity("abc", Length),
            Err(UnitError::Malformed { .. })
        ));
        assert!(matches!(
            parse_quantity(".", Length),
            Err(UnitError::Malformed { .. })
        ));
        assert!(matches!(
            parse_quantity("NaN mm", Length),
            Err(UnitError::NotFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("inf", Length),
            Err(UnitError::NotFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("1e999 m", Length),
            Err(UnitError::NotFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("3 furlongs", Length),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3 mm mm", Length),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("1,5 mm", Length),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3 MM", Length),
            Err(UnitError::UnknownUnit { .. })
        ));
    }

    #[test]
    fn every_spelling_belongs_to_exactly_one_dimension() {
        for d in Dimension::ALL {
            assert_eq!(d.units()[0].1, 1.0, "{d}: first unit must be SI");
            for (s, _) in d.units() {
                if *s == "1" {
                    continue;
                }
                let owners: Vec<_> = Dimension::ALL
                    .iter()
                    .filter(|o| o.factor_of(s).is_some())
                    .collect();
                assert_eq!(owners, vec![&d], "spelling {s}");
            }
        }
    }

    #[test]
    fn lists_and_round_trip_to_unit() {
        let v = parse_list("0, 0.58 rad, 90 deg", Dimension::Angle).unwrap();
        assert_eq!(v.len(), 3);
        assert!(close(v[2], PI / 2.0));
        assert!(parse_list("1, x", Dimension::Angle).is_err());
        assert!(close(to_unit(0.03, Dimension::Length, "mm").unwrap(), 30.0));
        assert!(to_unit(0.03, Dimension::Length, "kg").is_none());
    }

    #[test]
    fn quantity_deserializes_numbers_and_strings() {
        #[derive(Deserialize)]
        struct S {
            a: Length,
            b: Length,
            c: Vec<Angle>,
        }
        let s: S = toml::from_str("a = 0.5\nb = \"30 mm\"\nc = [1, \"90 deg\"]").unwrap();
        assert_eq!(s.a.si(), 0.5);
        assert!(close(s.b.si(), 0.03));
        assert!(close(s.c[1].si(), PI / 2.0));
        assert!(close(s.b.in_unit("mm").unwrap(), 30.0));
        let e = toml::from_str::<S>("a = \"2 kg\"\nb = 1\nc = []")
            .err()
            .unwrap();
        assert!(e.to_string().contains("mass"), "{e}");
    }
}
