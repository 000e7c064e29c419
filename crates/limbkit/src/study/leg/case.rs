//! The prepared leg case ([`LegCase`], everything in SI) and a design of it ([`Design`]: two
//! infill densities and a print pattern, mapped to link masses by seed001.table3): its masses,
//! its mass scale on the chain model, the coupled mode's drives, and one simulation of it
//! ([`LegCase::simulate`], seed001.eq25 to seed001.eq27).

use serde::Serialize;

use super::simulation::{ActuatorOut, BatteryDesign, BatteryOut, DesignOut, LegSimulation};
use super::spec::{OptimizeSpec, ParetoSpec};
use crate::actuator::{
    Battery, DcMotor, DriveSpec, LoadDisturbanceModel, Mode, PidGains, SimOutcome, SimSettings,
    simulate_coupled,
};
use crate::chain::Chain;
use crate::error::InvalidInput;
use crate::materials::{InfillMassTable, StiffnessTable};
use crate::study::error::Error;
use crate::trajectory::Trajectory;

/// The two infill densities of a design, link 1 and links 2–3 (%), as written on a command
/// line: `A,B` (`60,60`; each may end in `%`, spaces around are ignored). A bare number is a
/// percentage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InfillPair(pub [f64; 2]);

impl std::str::FromStr for InfillPair {
    type Err = InvalidInput;

    /// `A,B` in %, both finite.
    ///
    /// # Errors
    /// [`InvalidInput`] for the field `infill`: not two comma-separated numbers, or one not
    /// finite.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || {
            InvalidInput::new(
                "infill",
                s,
                "expected two infill densities in %, link 1 and links 2-3, e.g. 60,60",
            )
        };
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        if parts.len() != 2 {
            return Err(bad());
        }
        let mut out = [0.0; 2];
        for (o, p) in out.iter_mut().zip(&parts) {
            *o = p
                .trim_end_matches('%')
                .trim()
                .parse::<f64>()
                .map_err(|_| bad())?;
            if !o.is_finite() {
                return Err(bad());
            }
        }
        Ok(Self(out))
    }
}

/// A design: infill of link 1 and of links 2–3 (%) and the pattern.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// `[A, B]` (%).
    pub infill_pct: [f64; 2],
    /// Pattern name.
    pub pattern: String,
}

impl Design {
    /// A short label, `60/60 % grid`.
    pub fn label(&self) -> String {
        format!(
            "{}/{} % {}",
            self.infill_pct[0], self.infill_pct[1], self.pattern
        )
    }
}

/// The prepared case: everything a simulation or optimisation needs, in SI.
#[derive(Debug, Clone)]
pub struct LegCase {
    /// The chain model (reference masses).
    pub chain: Chain,
    /// The trajectory.
    pub trajectory: Trajectory,
    /// How the trajectory was made.
    pub trajectory_label: String,
    /// The motor preset's name and any overrides.
    pub motor_label: String,
    /// Drives for the load-disturbance mode (and coupled mode when per-joint gains are given).
    pub drives: Vec<DriveSpec>,
    /// `true` when the study gives per-joint gains.
    pub per_joint_gains: bool,
    /// Coupled mode's own per-joint gains (`[[controller.coupled_joint]]`), if given.
    pub coupled_gains: Option<Vec<PidGains>>,
    /// Coupled mode's gain factor on the inertia-ratio scaling.
    pub coupled_gain_factor: f64,
    /// Simulation settings.
    pub settings: SimSettings,
    /// The default mode.
    pub mode: Mode,
    /// Link masses by infill and pattern.
    pub masses: InfillMassTable,
    /// Joint stiffness by infill.
    pub stiffness: StiffnessTable,
    /// The design of `[design]`.
    pub design: Design,
    /// The optimisation settings.
    pub optimize: OptimizeSpec,
    /// `leg pareto`'s settings (`[pareto]`, as written; checked when the front is searched).
    pub pareto: ParetoSpec,
    /// The battery.
    pub battery: Battery,
    /// The battery's one-way efficiency (1).
    pub battery_efficiency: f64,
    /// Steps per gait cycle.
    pub steps_per_cycle: f64,
    /// The motors of the drive space (`[optimize] motors`), resolved and checked, or why they
    /// cannot be (reported by [`LegCase::optimize_drive`]).
    pub drive_motors: Result<Vec<DriveMotor>, InvalidInput>,
}

/// A motor of the drive space with the ratings its constraints need.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveMotor {
    /// Its name in `[optimize] motors`.
    pub name: String,
    /// Its label (preset or catalog entry, overrides).
    pub label: String,
    /// The DC-motor model (its gains are set per ratio by the drive space).
    pub motor: DcMotor,
    /// Peak torque at the shaft (N·m): the rating, else the stall torque `Kt Va / Ra`.
    pub peak_torque_n_m: f64,
    /// `true` if the peak torque is the stall torque at the bus voltage (no rating given).
    pub peak_is_stall: bool,
    /// Continuous torque rating at the shaft (N·m).
    pub continuous_torque_n_m: f64,
    /// Coulomb friction torque at the shaft, `Kt I0` from the no-load current (N·m).
    pub friction_torque_n_m: f64,
}

impl DriveMotor {
    /// Continuous current rating `τ_cont / Kt` (A).
    pub fn continuous_current_a(&self) -> f64 {
        self.continuous_torque_n_m / self.motor.torque_constant_n_m_per_a
    }
}

impl LegCase {
    /// The study's design with its infill replaced by `infill` if given (the pattern stays the
    /// study's), checked to be in the mass table.
    ///
    /// # Errors
    /// [`Error::Materials`] if the table has no such infill.
    pub fn design_with(&self, infill: Option<InfillPair>) -> Result<Design, Error> {
        let design = Design {
            infill_pct: infill.map_or(self.design.infill_pct, |i| i.0),
            pattern: self.design.pattern.clone(),
        };
        self.masses_of(&design)?;
        Ok(design)
    }

    /// Link masses `m1, m2 = m3` of a design (kg).
    ///
    /// # Errors
    /// [`Error::Materials`] if the table has no such infill or pattern.
    pub fn masses_of(&self, d: &Design) -> Result<[f64; 3], Error> {
        let a = self.masses.masses(d.infill_pct[0], &d.pattern)?;
        let b = self.masses.masses(d.infill_pct[1], &d.pattern)?;
        Ok([a.m1_kg, b.m3_kg, b.m3_kg])
    }

    /// The link mass factors relative to the chain model's masses.
    pub fn scale_of(&self, masses: &[f64; 3]) -> [f64; 3] {
        let mut s = [0.0; 3];
        for (i, si) in s.iter_mut().enumerate() {
            let m0 = self.chain.link_inertial(i).map_or(1.0, |l| l.mass);
            *si = masses[i] / m0;
        }
        s
    }

    /// The diagonal of the mass matrix `M_jj(q̄)` of the design with link masses `masses`
    /// (kg·m²), `q̄` the middle of the trajectory's range of each joint.
    ///
    /// # Errors
    /// [`Error::Chain`] if the mass matrix cannot be evaluated.
    pub fn middle_mass_matrix(&self, masses: &[f64; 3]) -> Result<Vec<f64>, Error> {
        let scaled = self.chain.with_mass_scale(&self.scale_of(masses))?;
        let s = self.trajectory.sample(self.settings.sample_time_s * 10.0)?;
        let n = self.chain.dof();
        let mid: Vec<f64> = (0..n)
            .map(|j| {
                let (lo, hi) =
                    s.q.iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                            (a.min(q[j]), b.max(q[j]))
                        });
                0.5 * (lo + hi)
            })
            .collect();
        let m = scaled.mass_matrix(&mid)?;
        Ok((0..n).map(|j| m[(j, j)]).collect())
    }

    /// The drives of coupled mode for link masses `masses`: the study's
    /// `[[controller.coupled_joint]]` gains if given (the default study's come from
    /// `leg tune --mode coupled`), else its per-joint gains if given, else each joint's gains
    /// scaled by `coupled_gain_factor × (M_jj(q̄) + gb² Jm)/(gb² Jm)` (at least 1×).
    ///
    /// # Errors
    /// [`Error::Chain`] if the mass matrix cannot be evaluated.
    pub fn coupled_drives(&self, masses: &[f64; 3]) -> Result<Vec<DriveSpec>, Error> {
        if let Some(g) = &self.coupled_gains {
            return Ok(self
                .drives
                .iter()
                .zip(g)
                .map(|(d, g)| DriveSpec { gains: *g, ..*d })
                .collect());
        }
        if self.per_joint_gains {
            return Ok(self.drives.clone());
        }
        let m = self.middle_mass_matrix(masses)?;
        Ok(self
            .drives
            .iter()
            .enumerate()
            .map(|(j, d)| {
                let jr = d.gearbox.reflected_inertia(&d.motor);
                let r = (self.coupled_gain_factor * (m[j] + jr) / jr).max(1.0);
                DriveSpec {
                    gains: d.gains.scaled(r),
                    ..*d
                }
            })
            .collect())
    }

    /// Simulates `design` in `mode` (time series if `trace`).
    ///
    /// # Errors
    /// [`Error::Materials`] for a design not in the tables, [`Error::Actuator`] for settings
    /// that do not fit the model.
    pub fn simulate(
        &self,
        design: &Design,
        mode: Mode,
        trace: bool,
    ) -> Result<LegSimulation, Error> {
        let masses = self.masses_of(design)?;
        let scale = self.scale_of(&masses);
        let (outcome, gains) = match mode {
            Mode::LoadDisturbance => {
                let model = LoadDisturbanceModel::new(
                    &self.chain,
                    &self.trajectory,
                    &self.drives,
                    &self.settings,
                )?;
                (
                    model.simulate(&scale, trace)?,
                    self.drives.iter().map(|d| d.gains).collect(),
                )
            }
            Mode::Coupled => {
                let drives = self.coupled_drives(&masses)?;
                (
                    simulate_coupled(
                        &self.chain,
                        &self.trajectory,
                        &drives,
                        &scale,
                        &self.settings,
                        trace,
                    )?,
                    drives.iter().map(|d| d.gains).collect(),
                )
            }
        };
        Ok(self.simulation_out(design, masses, outcome, gains))
    }

    /// Battery life of a completed simulation with and without regeneration, with the
    /// battery's efficiency ([`BatteryDesign`]); `None` if it diverged.
    pub fn battery_design(&self, outcome: &SimOutcome) -> Option<BatteryDesign> {
        outcome.total_energy_j?;
        let drawn: f64 = outcome
            .actuators
            .iter()
            .map(|a| a.energy.signed_energy_j + a.energy.regenerated_j)
            .sum();
        let back: f64 = outcome
            .actuators
            .iter()
            .map(|a| a.energy.regenerated_j)
            .sum();
        let eta = self.battery_efficiency;
        let life = |e: f64| {
            (e > 0.0)
                .then(|| {
                    self.battery
                        .life(
                            e / outcome.duration_s,
                            outcome.duration_s,
                            self.steps_per_cycle,
                        )
                        .ok()
                })
                .flatten()
        };
        Some(BatteryDesign {
            efficiency: eta,
            drawn_per_cycle_j: drawn,
            regenerated_per_cycle_j: back,
            with_regeneration: life(drawn / eta - eta * back),
            without_regeneration: life(drawn / eta),
        })
    }

    /// The result of one simulation `outcome` of `design` (link masses `masses`, kg, run with
    /// `gains` per joint), with the battery life at its average power.
    pub(crate) fn simulation_out(
        &self,
        design: &Design,
        masses: [f64; 3],
        outcome: SimOutcome,
        gains: Vec<PidGains>,
    ) -> LegSimulation {
        let battery = outcome
            .total_avg_power_w
            .and_then(|p| {
                self.battery
                    .life(p, outcome.duration_s, self.steps_per_cycle)
                    .ok()
            })
            .map(|l| BatteryOut {
                hours: l.runtime_h,
                steps: l.steps,
            });
        let battery_design = self.battery_design(&outcome);
        LegSimulation {
            battery_design,
            design: DesignOut {
                infill_pct: design.infill_pct,
                masses_kg: masses,
            },
            mode: outcome.mode,
            status: outcome.status,
            actuators: outcome.actuators.iter().map(ActuatorOut::from).collect(),
            total_energy_j: outcome.total_energy_j,
            total_avg_power_w: outcome.total_avg_power_w,
            battery,
            energy_balance_closes: outcome
                .actuators
                .iter()
                .all(|a| a.audit.closes(super::simulation::BALANCE_TOLERANCE)),
            link_energy_change_j: outcome.link_energy_change_j,
            outcome,
            pattern: design.pattern.clone(),
            gains,
        }
    }
}
