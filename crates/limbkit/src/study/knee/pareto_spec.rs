//! `[pareto]` of the knee study file: the objectives `limbkit knee pareto` trades against each
//! other, the NSGA-II settings, the motors offered as a design variable and the device-mass
//! model.
//!
//! ```toml
//! [pareto]
//! objectives = ["energy", "torque_utilisation"]   # 2 or 3 of: energy, torque_utilisation,
//!                                                 # tracking_error, mass
//! population = 40
//! generations = 100
//! seed = 2022
//! belt_ratios = [4, 6, 8]                          # optional
//! motors = ["maxon_ec4pole30_305014", "maxon_ec4pole30_305013"]   # optional
//! link_mass_per_length = "0.324 kg/m"
//! fixed_mass = "0 kg"
//! ```
//!
//! Device mass (`limbkit.knee.mass`): m = Σ_links L_k · λ + m_motor + m_fixed, the four bars
//! (crank r1, coupler r2, rocker r3 and ground rb, each a bar of the same section at λ =
//! `link_mass_per_length`), the catalog motor's mass and `fixed_mass` (cycloid, belt, housing,
//! bearings: the study knows no mass for them; give yours). The default λ is a 20 mm × 6 mm
//! aluminium bar (2700 kg/m³ × 1.2 cm² = 0.324 kg/m).

use serde::{Deserialize, Serialize};

use crate::error::InvalidInput;
use crate::study::error::Error;
use crate::units::{LinearDensity, Mass};

/// One objective of the knee front (all minimised).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KneeObjective {
    /// Battery energy per stride, regenerated energy returned at `[driver] regen_efficiency`
    /// (J; `limbkit.drive.energy`).
    Energy,
    /// Peak motor torque over the cycle ÷ the motor's peak torque (1).
    TorqueUtilisation,
    /// RMS over the gait samples of the range-of-motion coverage error of the crank schedule
    /// (deg): how far the knee misses the target where the linkage's swing does not reach it.
    TrackingError,
    /// Device mass (kg; `limbkit.knee.mass`, see the module doc).
    Mass,
}

impl KneeObjective {
    /// Every objective, in the order of the study file's documentation.
    pub const ALL: [KneeObjective; 4] = [
        KneeObjective::Energy,
        KneeObjective::TorqueUtilisation,
        KneeObjective::TrackingError,
        KneeObjective::Mass,
    ];

    /// The study file's name of the objective.
    pub fn key(self) -> &'static str {
        match self {
            KneeObjective::Energy => "energy",
            KneeObjective::TorqueUtilisation => "torque_utilisation",
            KneeObjective::TrackingError => "tracking_error",
            KneeObjective::Mass => "mass",
        }
    }

    /// What it is, for axes and tables.
    pub fn label(self) -> &'static str {
        match self {
            KneeObjective::Energy => "battery energy per stride",
            KneeObjective::TorqueUtilisation => "peak motor torque / peak torque",
            KneeObjective::TrackingError => "knee tracking error (RMS)",
            KneeObjective::Mass => "device mass",
        }
    }

    /// The unit its values are reported in.
    pub fn unit(self) -> &'static str {
        match self {
            KneeObjective::Energy => "J",
            KneeObjective::TorqueUtilisation => "1",
            KneeObjective::TrackingError => "deg",
            KneeObjective::Mass => "kg",
        }
    }
}

fn default_objectives() -> Vec<String> {
    vec!["energy".into(), "torque_utilisation".into()]
}
fn default_population() -> usize {
    40
}
fn default_generations() -> usize {
    100
}
fn default_seed() -> u64 {
    2022
}
fn default_link_mass() -> LinearDensity {
    LinearDensity::from_si(0.324)
}

/// `[pareto]`: see the module documentation.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct KneeParetoSection {
    /// 2 or 3 of `energy`, `torque_utilisation`, `tracking_error`, `mass` (default: energy and
    /// torque utilisation).
    #[serde(default = "default_objectives")]
    pub objectives: Vec<String>,
    /// NSGA-II population (even, ≥ 4; default 40).
    #[serde(default = "default_population")]
    pub population: usize,
    /// Generations after the initial population (default 100).
    #[serde(default = "default_generations")]
    pub generations: usize,
    /// The run's seed.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Belt ratios offered as a design variable (default: none, `[belt] ratio` and `ratios`).
    #[serde(default)]
    pub belt_ratios: Vec<f64>,
    /// Catalog motors offered as a design variable (default: none, the `[motor]` alone).
    #[serde(default)]
    pub motors: Vec<String>,
    /// Mass per length of the four bars (default 0.324 kg/m).
    #[serde(default = "default_link_mass")]
    pub link_mass_per_length: LinearDensity,
    /// Mass added to every design (default 0 kg).
    #[serde(default)]
    pub fixed_mass: Mass,
}

impl Default for KneeParetoSection {
    fn default() -> Self {
        Self {
            objectives: default_objectives(),
            population: default_population(),
            generations: default_generations(),
            seed: default_seed(),
            belt_ratios: Vec::new(),
            motors: Vec::new(),
            link_mass_per_length: default_link_mass(),
            fixed_mass: Mass::default(),
        }
    }
}

impl KneeParetoSection {
    /// The objectives, checked.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `pareto.objectives` (fewer than 2 or more than 3) or
    /// `pareto.objectives[k]` (unknown or repeated).
    pub fn objectives(&self) -> Result<Vec<KneeObjective>, Error> {
        let mut out = Vec::new();
        for (k, name) in self.objectives.iter().enumerate() {
            let field = format!("pareto.objectives[{k}]");
            let o = KneeObjective::ALL
                .into_iter()
                .find(|o| o.key() == name)
                .ok_or_else(|| {
                    InvalidInput::new(
                        &field,
                        name,
                        "one of energy, torque_utilisation, tracking_error, mass",
                    )
                })?;
            if out.contains(&o) {
                return Err(InvalidInput::new(&field, name, "is named twice").into());
            }
            out.push(o);
        }
        if !(2..=3).contains(&out.len()) {
            return Err(InvalidInput::new(
                "pareto.objectives",
                format!("{:?}", self.objectives),
                "name 2 or 3 objectives (the front's hypervolume is exact for 2 and 3)",
            )
            .into());
        }
        for (k, r) in self.belt_ratios.iter().enumerate() {
            if !(r.is_finite() && *r > 0.0 && *r <= 1e3) {
                return Err(InvalidInput::new(
                    format!("pareto.belt_ratios[{k}]"),
                    r,
                    "a belt ratio must be in (0, 1000]",
                )
                .into());
            }
        }
        let (lm, fm) = (self.link_mass_per_length.si(), self.fixed_mass.si());
        if !(lm.is_finite() && lm >= 0.0) {
            return Err(InvalidInput::new(
                "pareto.link_mass_per_length",
                lm,
                "must be finite and >= 0",
            )
            .into());
        }
        if !(fm.is_finite() && fm >= 0.0) {
            return Err(
                InvalidInput::new("pareto.fixed_mass", fm, "must be finite and >= 0").into(),
            );
        }
        Ok(out)
    }
}
