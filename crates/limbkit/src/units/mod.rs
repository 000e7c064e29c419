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
//! (1 in = 25.4 mm, 1 deg = π/180 rad, 1 rpm = 2π/60 rad/s, 1 Wh = 3600 J, 1 Ah = 3600 C,
//! 0 °C = 273.15 K). Temperature is the one dimension with an offset; temperature *differences*
//! (thermal resistance in K/W or °C/W, heat capacity in J/K) take none.

pub mod dim;
mod dimension;
mod parse;
mod quantity;

pub use dimension::{CELSIUS_ZERO_K, Dimension, dimension_of};
pub use parse::{UnitError, parse_list, parse_quantity, to_unit};
pub use quantity::{
    Acceleration, Angle, AngularAcceleration, AngularSpeed, BackEmfConstant, Charge, Current,
    Energy, Force, Frequency, HeatCapacity, Inductance, Inertia, Length, LinearDensity,
    LinearStiffness, Mass, Power, Quantity, Ratio, Resistance, RotationalStiffness, Speed,
    SpeedConstant, Temperature, ThermalResistance, Time, Torque, TorqueConstant, Voltage,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separators_inside_a_unit_are_refused() {
        // "m m" is not "mm": a space is a product separator, allowed only where the spelling
        // has one ("N m", "N·m") or, for a compact spelling, nowhere ("Nm").
        assert!(parse_quantity("30 m m", Dimension::Length).is_err());
        assert_eq!(parse_quantity("30 mm", Dimension::Length).unwrap(), 0.03);
        assert_eq!(parse_quantity("2 N m", Dimension::Torque).unwrap(), 2.0);
        assert_eq!(parse_quantity("2 N·m", Dimension::Torque).unwrap(), 2.0);
        assert_eq!(parse_quantity("2 Nm", Dimension::Torque).unwrap(), 2.0);
        assert_eq!(
            parse_quantity("2 N  m / rad", Dimension::RotationalStiffness).unwrap(),
            2.0
        );
        assert!(parse_quantity("2 N m m", Dimension::Torque).is_err());
    }
    use serde::Deserialize;
    use std::f64::consts::PI;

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
        // 1 rpm/V = 2π/60 rad/(s·V): 465 rpm/V (maxon EC-4pole 30, 36 V) = 48.695 rad/(s·V).
        ok("465 rpm/V", SpeedConstant, 465.0 * 2.0 * PI / 60.0);
        ok("48.7 rad/s/V", SpeedConstant, 48.7);
        ok("155 °C", Temperature, 428.15);
        ok("25degC", Temperature, 298.15);
        ok("-40 °C", Temperature, 233.15);
        ok("300 K", Temperature, 300.0);
        ok("7.4 K/W", ThermalResistance, 7.4);
        ok("0.21 °C/W", ThermalResistance, 0.21);
        ok("159 J/K", HeatCapacity, 159.0);
        ok("0.5 kJ/K", HeatCapacity, 500.0);
        ok("0.3 kg/m", LinearDensity, 0.3);
        ok("300 g/m", LinearDensity, 0.3);
        ok("2 g/cm", LinearDensity, 0.2);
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
    fn temperature_offset_round_trips_and_differences_do_not_shift() {
        // 0 °C = 273.15 K by definition; a thermal resistance in °C/W is a difference, no offset.
        assert_eq!(Dimension::Temperature.offset_of("°C"), CELSIUS_ZERO_K);
        assert_eq!(Dimension::Temperature.offset_of("K"), 0.0);
        assert_eq!(Dimension::ThermalResistance.offset_of("°C/W"), 0.0);
        assert!(close(
            to_unit(428.15, Dimension::Temperature, "°C").unwrap(),
            155.0
        ));
        assert!(close(
            to_unit(428.15, Dimension::Temperature, "K").unwrap(),
            428.15
        ));
        let t = Temperature::parse("125 °C").unwrap();
        assert!(close(t.in_unit("degC").unwrap(), 125.0));
        // A temperature is not an angle: `°` alone stays an angle.
        assert!(matches!(
            parse_quantity("90 °", Dimension::Temperature),
            Err(UnitError::WrongDimension {
                found: Dimension::Angle,
                ..
            })
        ));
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
