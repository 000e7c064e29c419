//! [`Quantity<D>`]: an SI value of a fixed dimension for study files, and its type aliases
//! ([`Length`], [`Torque`], …).

use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize, Serializer};

use super::dim;
use super::parse::{UnitError, parse_quantity, to_unit};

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

    /// The value in SI units (see [`super::Dimension::si_unit`]).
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
/// A motor speed constant in rad/(s·V) (`"465 rpm/V"`).
pub type SpeedConstant = Quantity<dim::SpeedConstant>;
/// An absolute temperature in K (`"155 °C"` = 428.15 K).
pub type Temperature = Quantity<dim::Temperature>;
/// A thermal resistance in K/W.
pub type ThermalResistance = Quantity<dim::ThermalResistance>;
/// A heat capacity in J/K.
pub type HeatCapacity = Quantity<dim::HeatCapacity>;
/// A mass per length in kg/m (`"0.3 kg/m"`, `"300 g/m"`).
pub type LinearDensity = Quantity<dim::LinearDensity>;
