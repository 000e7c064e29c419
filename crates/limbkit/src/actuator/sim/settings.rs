//! What a simulation is given: the drive of each joint ([`DriveSpec`]), the mode ([`Mode`]),
//! the feed-forward, the settings ([`SimSettings`], defaults the paper's: `Ts` = 1 ms, 10 RK4
//! substeps; seed001.fig6) and the time grid they make ([`Grid`]).

use serde::{Deserialize, Serialize};

use crate::actuator::error::{ActuatorError, param};
use crate::actuator::motor::{DcMotor, Gearbox};
use crate::actuator::pid::PidGains;
use crate::actuator::power::Regeneration;
use crate::chain::Chain;
use crate::trajectory::Trajectory;

/// One joint's drive: motor, gearbox and controller gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DriveSpec {
    /// The motor.
    pub motor: DcMotor,
    /// The gearbox.
    pub gearbox: Gearbox,
    /// PID gains on the joint angle.
    pub gains: PidGains,
}

impl DriveSpec {
    /// Seed 001's drive: [`DcMotor::ege_kucuk_2023`] (La = 0.121 mH), 15:1 with η = 1, default
    /// gains (seed001.table5).
    pub fn ege_kucuk_2023() -> Self {
        Self {
            motor: DcMotor::ege_kucuk_2023(),
            gearbox: Gearbox::ege_kucuk_2023(),
            gains: PidGains::ege_kucuk_2023_default(),
        }
    }

    /// Checks motor, gearbox and gains; `what` names the drive in errors (`drive[0]`).
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] naming the first bad field.
    pub fn validate(&self, what: &str) -> Result<(), ActuatorError> {
        self.motor.validate(&format!("{what}.motor"))?;
        self.gearbox.validate(what)?;
        self.gains.validate(&format!("{what}.controller"))
    }
}

/// The drives fit the chain and the trajectory: one drive and one trajectory profile per joint,
/// every drive valid (named `drive[j]`), and no rotor in the chain model (the drive model carries
/// the rotor inertia and gear ratio itself).
///
/// # Errors
/// [`ActuatorError::Parameter`] naming the first misfit.
pub(crate) fn check_drives(
    chain: &Chain,
    trajectory: &Trajectory,
    drives: &[DriveSpec],
) -> Result<(), ActuatorError> {
    let n = chain.dof();
    if drives.len() != n || trajectory.dof() != n {
        return Err(param(
            "drives",
            drives.len(),
            &format!(
                "need one drive and one trajectory profile per joint ({n}; the trajectory has {})",
                trajectory.dof()
            ),
        ));
    }
    for (j, d) in drives.iter().enumerate() {
        d.validate(&format!("drive[{j}]"))?;
    }
    if let Some(j) = chain.joints().iter().position(|j| j.rotor.is_some()) {
        return Err(param(
            &format!("chain joint[{j}].rotor"),
            "set",
            "the drive model carries the rotor inertia and gear ratio itself; remove the chain model's rotor",
        ));
    }
    Ok(())
}

/// A voltage feed-forward added to the PID output before the clamp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Feedforward {
    /// None (the paper).
    #[default]
    None,
    /// The back-EMF of the desired motion, `Kb gb θ̇_d(t_k)`.
    BackEmf,
    /// The steady-state armature voltage of the desired motion: back-EMF plus `Ra i_d`, with
    /// `i_d` the current the mode's model needs for the desired motion and load.
    Model,
}

/// Which model the motors drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Desired-trajectory joint torques as a known disturbance on independent motors (paper).
    LoadDisturbance,
    /// Motors and links integrated together.
    Coupled,
}

impl Mode {
    /// The modes' names as study files and the CLI spell them, in declaration order.
    pub const NAMES: [&'static str; 2] = ["load-disturbance", "coupled"];

    /// The mode's name (`load-disturbance`, `coupled`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Mode::LoadDisturbance => Self::NAMES[0],
            Mode::Coupled => Self::NAMES[1],
        }
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Mode {
    type Err = ActuatorError;

    /// `load-disturbance` or `coupled`, exactly as [`Mode::NAMES`] spells them.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for the field `mode`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "load-disturbance" => Ok(Mode::LoadDisturbance),
            "coupled" => Ok(Mode::Coupled),
            _ => Err(param(
                "mode",
                s,
                &format!("expected {}", Self::NAMES.join(" or ")),
            )),
        }
    }
}

/// Simulation settings (defaults: the paper's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimSettings {
    /// Controller sample time `Ts` (s); default 1 ms.
    pub sample_time_s: f64,
    /// RK4 substeps per sample (default 10).
    pub substeps: usize,
    /// Derivative filter time constant (s), `None` = unfiltered (default).
    pub derivative_filter_s: Option<f64>,
    /// Voltage feed-forward (default none).
    pub feedforward: Feedforward,
    /// Regeneration credited (default) or clipped.
    pub regeneration: Regeneration,
    /// A tracking error beyond this (rad) ends the run as diverged (default 1 rad).
    pub divergence_limit_rad: f64,
    /// A largest tracking error above this (rad) is reported as poor tracking (default 5e-3).
    pub tracking_tolerance_rad: f64,
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            sample_time_s: 1e-3,
            substeps: 10,
            derivative_filter_s: None,
            feedforward: Feedforward::None,
            regeneration: Regeneration::Credited,
            divergence_limit_rad: 1.0,
            tracking_tolerance_rad: 5e-3,
        }
    }
}

impl SimSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a non-positive sample time, 0 or more than 1000
    /// substeps, a negative filter constant, or non-positive limits.
    pub fn validate(&self) -> Result<(), ActuatorError> {
        if !(self.sample_time_s.is_finite() && self.sample_time_s > 0.0) {
            return Err(param(
                "simulation.sample_time",
                self.sample_time_s,
                "must be a positive time",
            ));
        }
        if !(1..=1000).contains(&self.substeps) {
            return Err(param(
                "simulation.substeps",
                self.substeps,
                "must be between 1 and 1000",
            ));
        }
        if let Some(tf) = self.derivative_filter_s {
            if !(tf.is_finite() && tf > 0.0) {
                return Err(param(
                    "controller.derivative_filter",
                    tf,
                    "must be a positive time (leave it out for an unfiltered derivative)",
                ));
            }
        }
        for (f, v) in [
            ("simulation.divergence_limit", self.divergence_limit_rad),
            ("simulation.tracking_tolerance", self.tracking_tolerance_rad),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(param(f, v, "must be a positive angle"));
            }
        }
        Ok(())
    }
}

/// The time grid of a run: `N` control periods of `Ts` from `t0`, `m` substeps each, and the
/// RK4 stage points `t0 + idx·h/2`, `idx = 0..=2Nm` (even: substep ends, odd: midpoints).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    /// Start time (s).
    pub t0: f64,
    /// Sample time (s).
    pub ts: f64,
    /// Control periods.
    pub steps: usize,
    /// Substeps per period.
    pub substeps: usize,
}

impl Grid {
    /// The grid covering `trajectory`'s span with `settings`.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] unless the span is a whole number of sample times (to
    /// 1e-9 relative) and at most 10⁷ periods.
    pub fn new(trajectory: &Trajectory, settings: &SimSettings) -> Result<Self, ActuatorError> {
        settings.validate()?;
        let span = trajectory.end() - trajectory.start();
        let n = (span / settings.sample_time_s).round();
        if !(1.0..=1e7).contains(&n)
            || (n * settings.sample_time_s - span).abs() > 1e-9 * span.max(1.0)
        {
            return Err(param(
                "simulation.sample_time",
                settings.sample_time_s,
                &format!("the cycle of {span} s must be a whole number (1 to 1e7) of sample times"),
            ));
        }
        let steps = (n as u64).saturating_mul(settings.substeps as u64);
        if steps > crate::limits::MAX_SIM_STEPS {
            return Err(param(
                "simulation.sample_time",
                settings.sample_time_s,
                &format!(
                    "{span} s / sample_time × {} substeps = {} integration steps; at most {} (limits::MAX_SIM_STEPS): give a longer sample_time or fewer substeps",
                    settings.substeps,
                    crate::limits::thousands(steps),
                    crate::limits::thousands(crate::limits::MAX_SIM_STEPS)
                ),
            ));
        }
        Ok(Self {
            t0: trajectory.start(),
            ts: settings.sample_time_s,
            steps: n as usize,
            substeps: settings.substeps,
        })
    }

    /// Substep length `h = Ts/m` (s).
    pub fn h(&self) -> f64 {
        self.ts / self.substeps as f64
    }

    /// Number of stage points `2Nm + 1`.
    pub fn stage_points(&self) -> usize {
        2 * self.steps * self.substeps + 1
    }

    /// Time of stage point `idx` (s).
    #[inline]
    pub fn stage_time(&self, idx: usize) -> f64 {
        self.t0 + idx as f64 * (self.ts / (2 * self.substeps) as f64)
    }

    /// Time of control instant `k` (s), the stage point `2km`.
    #[inline]
    pub fn control_time(&self, k: usize) -> f64 {
        self.stage_time(2 * k * self.substeps)
    }

    /// Cycle duration `N Ts` (s).
    pub fn duration(&self) -> f64 {
        self.steps as f64 * self.ts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_needs_whole_periods() {
        let t = Trajectory::seed001_table2();
        let g = Grid::new(&t, &SimSettings::default()).unwrap();
        assert_eq!((g.steps, g.stage_points()), (2520, 50_401));
        assert!((g.control_time(2520) - 2.52).abs() < 1e-12);
        let s = SimSettings {
            sample_time_s: 7.7e-4,
            ..SimSettings::default()
        };
        assert!(Grid::new(&t, &s).is_err());
        let s = SimSettings {
            substeps: 0,
            ..SimSettings::default()
        };
        assert!(Grid::new(&t, &s).is_err());
    }

    #[test]
    fn mode_names_round_trip() {
        for m in [Mode::LoadDisturbance, Mode::Coupled] {
            assert_eq!(m.to_string().parse::<Mode>().unwrap(), m);
        }
        let e = "hybrid".parse::<Mode>().unwrap_err().to_string();
        assert!(
            e.contains("mode") && e.contains("load-disturbance or coupled"),
            "{e}"
        );
    }
}
