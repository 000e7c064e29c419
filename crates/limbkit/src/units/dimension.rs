//! [`Dimension`]: the physical dimensions limbkit reads, their accepted unit spellings and the
//! factors (and, for temperature, the offset) that convert each spelling to SI.

use std::f64::consts::PI;
use std::fmt;

use serde::Serialize;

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
    /// Motor speed constant `Kv` (no-load speed per volt, the reciprocal of the back-EMF
    /// constant). SI: rad/(s·V); datasheets print rpm/V (1 rpm/V = 2π/60 rad/(s·V)).
    SpeedConstant,
    /// Absolute temperature. SI: K; `°C` is converted with the offset 273.15 K (the only
    /// dimension with an offset, see [`Dimension::offset_of`]).
    Temperature,
    /// Thermal resistance (temperature difference per heat flow). SI: K/W; `°C/W` is the same
    /// factor because it measures a difference.
    ThermalResistance,
    /// Heat capacity (energy per temperature difference). SI: J/K.
    HeatCapacity,
    /// Mass per length (of a bar or a tube). SI: kg/m.
    LinearDensity,
}

const DEG: f64 = PI / 180.0;
const RPM: f64 = 2.0 * PI / 60.0;
/// 0 °C in kelvin (exact, by the definition of the Celsius scale).
pub const CELSIUS_ZERO_K: f64 = 273.15;

impl Dimension {
    /// Every dimension, in a stable order (used by tests and error messages).
    pub const ALL: [Dimension; 29] = [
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
        Dimension::SpeedConstant,
        Dimension::Temperature,
        Dimension::ThermalResistance,
        Dimension::HeatCapacity,
        Dimension::LinearDensity,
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
            Dimension::SpeedConstant => "speed constant",
            Dimension::Temperature => "temperature",
            Dimension::ThermalResistance => "thermal resistance",
            Dimension::HeatCapacity => "heat capacity",
            Dimension::LinearDensity => "mass per length",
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
            Dimension::SpeedConstant => &[
                ("rad/s/V", 1.0),
                ("(rad/s)/V", 1.0),
                ("rpm/V", RPM),
                ("krpm/V", 1e3 * RPM),
            ],
            Dimension::Temperature => &[("K", 1.0), ("°C", 1.0), ("degC", 1.0)],
            Dimension::ThermalResistance => &[("K/W", 1.0), ("°C/W", 1.0), ("degC/W", 1.0)],
            Dimension::HeatCapacity => {
                &[("J/K", 1.0), ("kJ/K", 1e3), ("J/°C", 1.0), ("J/degC", 1.0)]
            }
            Dimension::LinearDensity => {
                &[("kg/m", 1.0), ("g/m", 1e-3), ("g/mm", 1.0), ("g/cm", 0.1)]
            }
        }
    }

    /// Conversion factor of `unit` (any accepted spelling) to SI, or `None` if `unit` is not a
    /// unit of this dimension.
    pub fn factor_of(self, unit: &str) -> Option<f64> {
        self.units()
            .iter()
            .find(|(spelling, _)| same_unit(unit, spelling))
            .map(|&(_, f)| f)
    }

    /// The offset (in SI units) added after the factor when converting `unit` to SI:
    /// 273.15 K for `°C`/`degC`, 0 for every other spelling. SI = value × factor + offset.
    pub fn offset_of(self, unit: &str) -> f64 {
        let key = compact(unit);
        if self == Dimension::Temperature && (key == "°C" || key == "degC") {
            CELSIUS_ZERO_K
        } else {
            0.0
        }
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

/// Removes spaces and product signs and normalises superscripts, for comparing unit spellings.
pub(super) fn compact(unit: &str) -> String {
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

/// `unit` with its product separators (spaces, `·`, `⋅`, `*`) as single spaces, none around
/// `/` and `^`, `μ` as `µ` and `²`/`³` as `^2`/`^3`: `"N · m"` → `"N m"`.
fn separated(unit: &str) -> String {
    let mut out = String::with_capacity(unit.len());
    let mut gap = false;
    for c in unit.trim().chars() {
        if c.is_whitespace() || matches!(c, '·' | '⋅' | '*') {
            gap = true;
            continue;
        }
        if gap && !matches!(c, '/' | '^') && !out.ends_with(['/', '^']) && !out.is_empty() {
            out.push(' ');
        }
        gap = false;
        out.push(match c {
            'μ' => 'µ',
            c => c,
        });
    }
    out.replace('²', "^2").replace('³', "^3")
}

/// `true` when `unit` as typed is the spelling `spelling`: separators must stand where the
/// spelling has them (`"N m"`, `"N·m"`), or nowhere (`"Nm"`); `"m m"` is not `"mm"`.
fn same_unit(unit: &str, spelling: &str) -> bool {
    let typed = separated(unit);
    if typed.contains(' ') {
        typed == separated(spelling)
    } else {
        compact(unit) == compact(spelling)
    }
}

/// The dimension that `unit` belongs to, if any (each spelling belongs to exactly one).
pub fn dimension_of(unit: &str) -> Option<(Dimension, f64)> {
    Dimension::ALL.iter().find_map(|&d| {
        d.units()
            .iter()
            .find(|(s, _)| *s != "1" && same_unit(unit, s))
            .map(|&(_, f)| (d, f))
    })
}
