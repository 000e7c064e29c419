//! The flags of `limbkit fourbar analyze` and `limbkit cycloid design` as typed requests, shared
//! by the CLI (clap fills them), the Python package (keyword arguments) and the server (a JSON
//! body with the same snake_case fields), so the three turn the same text into the same
//! linkage, disc and options, and refuse bad input with the same message.
//!
//! A quantity is text with its unit (`"30 mm"`, `"33 deg"`, `"9.84 N m"`) or a bare number,
//! which is SI (m, rad, N·m, ratio). [`Naming`] says how a message names a field: as the
//! request's field (`r1`) or as the CLI's flag (`--r1`). Nothing here computes mechanics; the
//! linkage and disc are checked by their own constructors.

use serde::Deserialize;

use crate::error::InvalidInput;
use crate::limits;
use crate::mechanism::cycloid::EfficiencyModel;
use crate::mechanism::cycloid::geometry::MAX_LOBES;
use crate::mechanism::fourbar::analysis::AnalysisOptions;
use crate::mechanism::fourbar::knee::KneeSweep;
use crate::mechanism::fourbar::{FourBar, KneeMap};
use crate::study::cycloid::{CycloidStudy, LoadSection, MaterialSpec};
use crate::study::error::Error;
use crate::units::{Dimension, Length, Torque, parse_list, parse_quantity};

/// How an error message names a field of a flags request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Naming {
    /// As the request's field: `pin_radius` (Python keyword, JSON field).
    Field,
    /// As the CLI's flag: `--pin-radius`.
    Flag,
}

impl Naming {
    /// `field` (snake_case) as this naming shows it.
    pub fn name(self, field: &str) -> String {
        match self {
            Naming::Field => field.to_string(),
            Naming::Flag => format!("--{}", field.replace('_', "-")),
        }
    }
}

/// A quantity as a request gives it: text with a unit, or a bare SI number.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum QuantityText {
    /// A bare number, SI.
    Number(f64),
    /// Text with its unit (`"30 mm"`).
    Text(String),
}

impl QuantityText {
    /// The SI value, checked against `dim`; a message names `field` as `naming` shows it.
    ///
    /// # Errors
    /// [`Error::Unit`] for bad text or a wrong dimension; [`Error::Invalid`] for a non-finite
    /// number.
    pub fn si(&self, field: &str, dim: Dimension, naming: Naming) -> Result<f64, Error> {
        match self {
            QuantityText::Number(x) if x.is_finite() => Ok(*x),
            QuantityText::Number(x) => Err(InvalidInput::new(
                naming.name(field),
                x,
                "give a finite number (SI) or a value with its unit",
            )
            .into()),
            QuantityText::Text(t) => parse_quantity(t, dim).map_err(|source| Error::Unit {
                field: naming.name(field),
                source,
            }),
        }
    }
}

impl From<&str> for QuantityText {
    fn from(t: &str) -> Self {
        QuantityText::Text(t.to_string())
    }
}

/// A list of quantities: comma-separated text (`"0, 30 deg, 1.2 rad"`) or a list.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum QuantityList {
    /// Comma-separated text, each item with its unit or SI.
    Text(String),
    /// One quantity per item.
    List(Vec<QuantityText>),
}

impl QuantityList {
    /// The SI values, checked against `dim`.
    ///
    /// # Errors
    /// As [`QuantityText::si`], naming `field[i]` for a list item.
    pub fn si(&self, field: &str, dim: Dimension, naming: Naming) -> Result<Vec<f64>, Error> {
        match self {
            QuantityList::Text(t) => parse_list(t, dim).map_err(|source| Error::Unit {
                field: naming.name(field),
                source,
            }),
            QuantityList::List(items) => items
                .iter()
                .enumerate()
                .map(|(i, q)| q.si(&format!("{field}[{i}]"), dim, naming))
                .collect(),
        }
    }
}

/// The flags of `limbkit fourbar analyze`: a linkage (default seed 000's Table 5,
/// [`FourBar::al_kouzbary_2022`]) and its analysis options (default
/// [`AnalysisOptions::default`]). Every field is optional; `theta1` and `sweep` exclude each
/// other. Enumerations take the library's spellings (`branch`: `plus`|`minus`, `knee_link`:
/// `coupler`|`rocker`, `knee_flexion`: `cw`|`ccw`, see their `FromStr`).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FourbarAnalyzeFlags {
    /// Crank r1 (O–A), a length.
    pub r1: Option<QuantityText>,
    /// Coupler r2 (A–B), a length.
    pub r2: Option<QuantityText>,
    /// Rocker r3 (C–B), a length.
    pub r3: Option<QuantityText>,
    /// Ground rb (O–C; the paper's r4), a length.
    #[serde(alias = "r4")]
    pub rb: Option<QuantityText>,
    /// Ground angle θ0 (direction of C from O, CCW from +x; the paper's q0), an angle.
    #[serde(alias = "q0")]
    pub theta0: Option<QuantityText>,
    /// Assembly branch.
    pub branch: Option<String>,
    /// Link carrying the shank.
    pub knee_link: Option<String>,
    /// Absolute angle of the knee link at the straight knee, an angle.
    pub knee_zero: Option<QuantityText>,
    /// Rotation sense of the knee link in flexion.
    pub knee_flexion: Option<String>,
    /// Crank angles to tabulate.
    pub theta1: Option<QuantityList>,
    /// Tabulate this many crank angles equally spaced over (−180°, 180°].
    pub sweep: Option<usize>,
    /// Torque at the crank, for the knee torque.
    pub input_torque: Option<QuantityText>,
    /// Efficiency applied to both torque ratios (`"95%"`, `0.95`).
    pub efficiency: Option<QuantityText>,
    /// Transmission-angle limit.
    pub mu_min: Option<QuantityText>,
    /// Poses within this angle of a toggle are flagged.
    pub toggle_tolerance: Option<QuantityText>,
}

/// The library enum `T` from the text of field `field`.
fn named<T: std::str::FromStr<Err = String>>(
    field: &str,
    text: Option<&String>,
    default: T,
    naming: Naming,
) -> Result<T, Error> {
    match text {
        None => Ok(default),
        Some(t) => t
            .parse()
            .map_err(|reason: String| InvalidInput::new(naming.name(field), t, reason).into()),
    }
}

impl FourbarAnalyzeFlags {
    /// The linkage and the analysis options these flags ask for (SI inside).
    ///
    /// # Errors
    /// [`Error::Unit`]/[`Error::Invalid`] naming the field: a bad quantity, an unknown
    /// spelling; [`Error::FourBar`] (its message names the field, [`crate::mechanism::fourbar::FourBarError::field`])
    /// for a linkage its constructor refuses; `theta1` with `sweep`, `sweep` = 0 or
    /// above [`limits::MAX_SWEEP_POINTS`].
    pub fn resolve(&self, naming: Naming) -> Result<(FourBar, AnalysisOptions), Error> {
        let table5 = FourBar::al_kouzbary_2022();
        let d = AnalysisOptions::default();
        let q = |field: &str, v: &Option<QuantityText>, dim: Dimension, default: f64| {
            v.as_ref().map_or(Ok(default), |t| t.si(field, dim, naming))
        };
        let len = Dimension::Length;
        let ang = Dimension::Angle;
        let fb = FourBar::new(
            q("r1", &self.r1, len, table5.r1())?,
            q("r2", &self.r2, len, table5.r2())?,
            q("r3", &self.r3, len, table5.r3())?,
            q("rb", &self.rb, len, table5.rb())?,
            q("theta0", &self.theta0, ang, table5.theta0())?,
        )
        .map_err(Error::FourBar)?;
        let theta1 = match (&self.theta1, self.sweep) {
            (Some(_), Some(_)) => {
                return Err(InvalidInput::new(
                    naming.name("sweep"),
                    "",
                    format!("give either {} or sweep, not both", naming.name("theta1")),
                )
                .into());
            }
            (Some(list), None) => list.si("theta1", ang, naming)?,
            (None, Some(0)) => {
                return Err(InvalidInput::new(
                    naming.name("sweep"),
                    0,
                    "give at least 1 crank angle",
                )
                .into());
            }
            (None, Some(n)) => {
                limits::at_most(
                    &naming.name("sweep"),
                    n as u64,
                    limits::MAX_SWEEP_POINTS as u64,
                    "points",
                )?;
                KneeSweep::uniform_angles(n)
            }
            (None, None) => d.theta1.clone(),
        };
        let opts = AnalysisOptions {
            branch: named("branch", self.branch.as_ref(), d.branch, naming)?,
            knee: KneeMap {
                link: named("knee_link", self.knee_link.as_ref(), d.knee.link, naming)?,
                zero: q("knee_zero", &self.knee_zero, ang, d.knee.zero)?,
                flexion: named(
                    "knee_flexion",
                    self.knee_flexion.as_ref(),
                    d.knee.flexion,
                    naming,
                )?,
            },
            efficiency: q(
                "efficiency",
                &self.efficiency,
                Dimension::Ratio,
                d.efficiency,
            )?,
            mu_min: q("mu_min", &self.mu_min, ang, d.mu_min)?,
            toggle_tolerance: q(
                "toggle_tolerance",
                &self.toggle_tolerance,
                ang,
                d.toggle_tolerance,
            )?,
            input_torque: self
                .input_torque
                .as_ref()
                .map(|t| t.si("input_torque", Dimension::Torque, naming))
                .transpose()?,
            theta1,
        };
        Ok((fb, opts))
    }
}

/// The flags of `limbkit cycloid design`: each overrides the study file's `[disc]` (or the
/// built-in Table 4 disc), `[load]` and `efficiency`. `points` asks for that many profile
/// points `[phi_rad, x_mm, y_mm]` in the JSON document.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycloidFlags {
    /// Number of lobes n (the ring has n + 1 pins), 2 to [`MAX_LOBES`].
    pub lobes: Option<i64>,
    /// Pin-circle diameter D, a length.
    pub pin_circle_diameter: Option<QuantityText>,
    /// Eccentricity e, a length.
    pub eccentricity: Option<QuantityText>,
    /// Ring pin (roller) radius ε, a length.
    pub pin_radius: Option<QuantityText>,
    /// Disc thickness, a length.
    pub thickness: Option<QuantityText>,
    /// Number of output pins / holes (0 for none).
    pub output_pins: Option<u32>,
    /// Output pin radius, a length.
    pub output_pin_radius: Option<QuantityText>,
    /// Diametral clearance added to the output holes, a length.
    pub output_hole_clearance: Option<QuantityText>,
    /// Diameter of the output hole circle, a length.
    pub output_hole_circle_diameter: Option<QuantityText>,
    /// Centre bore diameter, a length (0 for none).
    pub bore_diameter: Option<QuantityText>,
    /// Minimum material web, a length.
    pub min_web: Option<QuantityText>,
    /// Which member is held (`ring-fixed`, …; see [`crate::mechanism::cycloid::Configuration`]).
    pub configuration: Option<String>,
    /// Output torque for pin forces and Hertz stress.
    pub output_torque: Option<QuantityText>,
    /// Ring pin material: steel, aluminium, onyx.
    pub pin_material: Option<String>,
    /// Disc material: steel, aluminium, onyx.
    pub disc_material: Option<String>,
    /// Efficiency model: `0.89` / `constant:0.89`, `basic-mesh:0.99` or `pin-friction:0.05`.
    pub efficiency: Option<String>,
    /// Profile points in the JSON document, 3 to 1,000,000.
    pub points: Option<usize>,
}

impl CycloidFlags {
    /// Applies the flags to `study`; returns the overrides as `field value` text (for the
    /// report's study-file record), each field named as `naming` shows it.
    ///
    /// # Errors
    /// [`Error::Unit`]/[`Error::Invalid`] naming the field: lobes out of range, a bad length or
    /// torque, an unknown configuration or efficiency model, a material without a load case,
    /// `points` out of range.
    pub fn apply(&self, study: &mut CycloidStudy, naming: Naming) -> Result<Vec<String>, Error> {
        let mut said = Vec::new();
        if let Some(k) = self.points {
            if !(3..=1_000_000).contains(&k) {
                return Err(InvalidInput::new(
                    naming.name("points"),
                    k,
                    "give 3 to 1000000 profile points",
                )
                .into());
            }
        }
        let d = &mut study.disc;
        if let Some(n) = self.lobes {
            d.lobes = u32::try_from(n)
                .ok()
                .filter(|n| (2..=MAX_LOBES).contains(n))
                .ok_or_else(|| {
                    InvalidInput::new(
                        naming.name("lobes"),
                        n,
                        format!("a cycloidal disc needs 2 to {MAX_LOBES} lobes"),
                    )
                })?;
            said.push(format!("{} {n}", naming.name("lobes")));
        }
        let length = |field: &str, v: &QuantityText, said: &mut Vec<String>| {
            let l = v
                .si(field, Dimension::Length, naming)
                .map(Length::from_si)?;
            said.push(format!("{} {}", naming.name(field), shown(v)));
            Ok::<Length, Error>(l)
        };
        for (field, v, slot) in [
            (
                "pin_circle_diameter",
                &self.pin_circle_diameter,
                &mut d.pin_circle_diameter,
            ),
            ("eccentricity", &self.eccentricity, &mut d.eccentricity),
            ("pin_radius", &self.pin_radius, &mut d.pin_radius),
        ] {
            if let Some(v) = v {
                *slot = length(field, v, &mut said)?;
            }
        }
        for (field, v, slot) in [
            ("thickness", &self.thickness, &mut d.thickness),
            (
                "output_pin_radius",
                &self.output_pin_radius,
                &mut d.output_pin_radius,
            ),
            (
                "output_hole_clearance",
                &self.output_hole_clearance,
                &mut d.output_hole_clearance,
            ),
            (
                "output_hole_circle_diameter",
                &self.output_hole_circle_diameter,
                &mut d.output_hole_circle_diameter,
            ),
            ("bore_diameter", &self.bore_diameter, &mut d.bore_diameter),
            ("min_web", &self.min_web, &mut d.min_web),
        ] {
            if let Some(v) = v {
                *slot = Some(length(field, v, &mut said)?);
            }
        }
        if let Some(m) = self.output_pins {
            d.output_pins = Some(m);
            said.push(format!("{} {m}", naming.name("output_pins")));
        }
        if let Some(c) = &self.configuration {
            d.configuration = Some(c.parse().map_err(Error::Cycloid)?);
            said.push(format!("{} {c}", naming.name("configuration")));
        }
        self.apply_load(study, naming, &mut said)?;
        if let Some(e) = &self.efficiency {
            let m: EfficiencyModel = e.parse().map_err(|reason: String| {
                InvalidInput::new(naming.name("efficiency"), e, reason)
            })?;
            study.efficiency = Some(m);
            said.push(format!("{} {e}", naming.name("efficiency")));
        }
        Ok(said)
    }

    /// The load-case flags: output torque, then the materials (which need a load case).
    fn apply_load(
        &self,
        study: &mut CycloidStudy,
        naming: Naming,
        said: &mut Vec<String>,
    ) -> Result<(), Error> {
        if let Some(t) = &self.output_torque {
            let torque = Torque::from_si(t.si("output_torque", Dimension::Torque, naming)?);
            match &mut study.load {
                Some(l) => l.output_torque = torque,
                None => study.load = Some(LoadSection::with_torque(torque)),
            }
            said.push(format!("{} {}", naming.name("output_torque"), shown(t)));
        }
        for (field, v, pin) in [
            ("pin_material", &self.pin_material, true),
            ("disc_material", &self.disc_material, false),
        ] {
            if let Some(name) = v {
                let l = study.load.as_mut().ok_or_else(|| {
                    InvalidInput::new(
                        naming.name(field),
                        name,
                        format!(
                            "a material needs a load case: give {} or a [load] section",
                            naming.name("output_torque")
                        ),
                    )
                })?;
                let spec = MaterialSpec::Preset(name.clone());
                if pin {
                    l.pin_material = spec;
                } else {
                    l.disc_material = spec;
                }
                said.push(format!("{} {name}", naming.name(field)));
            }
        }
        Ok(())
    }
}

/// A quantity as the user wrote it, for the override record.
fn shown(q: &QuantityText) -> String {
    match q {
        QuantityText::Number(x) => x.to_string(),
        QuantityText::Text(t) => t.clone(),
    }
}
