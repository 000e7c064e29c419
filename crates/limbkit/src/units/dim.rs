//! Marker types naming a [`Dimension`] at the type level, for [`super::Quantity`].

use super::dimension::Dimension;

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
    SpeedConstant,
    Temperature,
    ThermalResistance,
    HeatCapacity,
    LinearDensity,
);
