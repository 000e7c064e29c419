//! One joint of a [`LoadDisturbanceModel`] under a candidate drive (another motor, gear ratio
//! or gains than the model's own), for a design space that chooses the drive per joint.
//!
//! In the load-disturbance mode a joint's loop sees the link masses only through its load
//! `τ_j(t) = Σ_i s_i B_ji(t)` (module [`super`]), so a candidate drive needs its own RK4 map,
//! loop stability check and superposition responses ([`JointDrive`], once per joint and drive),
//! and then costs a few hundred flops per mass design ([`LoadDisturbanceModel::evaluate_joint`]),
//! the stepped engine taking over where the voltage limit is reached, exactly as
//! [`LoadDisturbanceModel::evaluate_with`] does for the model's own drives.
//!
//! **Friction.** A candidate drive may carry a Coulomb friction torque `τ_f` at the motor
//! shaft (a datasheet's no-load current times `Kt`). In this mode the loads are evaluated along
//! the desired trajectory, and so is the friction: the motor sees `τ_f sign(θ̇_d(t))` in
//! addition to `τ_j(t)/(N η)` (zero while the desired speed is zero; static friction is not
//! modelled). The term does not depend on the masses, so it joins the reference response of the
//! superposition and the model stays exact (limbkit.leg.drive_friction).

use super::{JointSuperposition, LoadDisturbanceModel, MARGIN, exact_emax};
use crate::actuator::error::{ActuatorError, param};
use crate::actuator::power::{EnergyParts, Regeneration};
use crate::actuator::sim::{
    ActuatorResult, DriveSpec, Feedforward, JointReference, Rk4Map, STABLE_RADIUS, feedforward_ld,
    loop_spectral_radius, run_joint,
};

/// One joint's figures in the certified linear regime ([`LoadDisturbanceModel::linear_joint`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct Linear {
    pub(super) energy_j: f64,
    pub(super) resistive_j: f64,
    pub(super) emf_j: f64,
    pub(super) emax: f64,
    pub(super) exact: bool,
}

/// Joint `joint` of a model under `drive`: its RK4 map, the spectral radius of its unclamped
/// loop and (stable loop, credited regeneration) its superposition responses.
#[derive(Debug, Clone, PartialEq)]
pub struct JointDrive {
    joint: usize,
    drive: DriveSpec,
    map: Rk4Map,
    rho: f64,
    /// Mass-independent feed-forward at the control instants (V).
    ff0: Vec<f64>,
    /// Coulomb friction torque at the motor (N·m).
    friction_n_m: f64,
    /// The friction as a joint-side load `τ_f N η sign(θ̇_d)` at every stage point (N·m);
    /// empty without friction.
    friction: Vec<f64>,
    sup: Option<JointSuperposition>,
}

impl JointDrive {
    /// The joint (0-based).
    pub fn joint(&self) -> usize {
        self.joint
    }

    /// The drive.
    pub fn drive(&self) -> &DriveSpec {
        &self.drive
    }

    /// Spectral radius of the unclamped discrete loop (> 1: unstable).
    pub fn spectral_radius(&self) -> f64 {
        self.rho
    }

    /// Coulomb friction torque at the motor shaft (N·m).
    pub fn friction_torque_n_m(&self) -> f64 {
        self.friction_n_m
    }

    /// `true` if the loop is stable ([`STABLE_RADIUS`]).
    pub fn stable(&self) -> bool {
        self.rho <= STABLE_RADIUS
    }
}

/// One joint's figures for one mass design ([`LoadDisturbanceModel::evaluate_joint`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointEnergy {
    /// Energy per cycle under the regeneration setting (J).
    pub energy_j: f64,
    /// Resistive part `∫ Ra i² dt` (J).
    pub resistive_j: f64,
    /// Largest tracking error (rad); the superposition bound where `tracking_exact` is false.
    pub max_tracking_error_rad: f64,
    /// `false` where `max_tracking_error_rad` is the bound below the tolerance.
    pub tracking_exact: bool,
    /// The stepped engine was used (the voltage limit was reached or the loop is unstable).
    pub stepped: bool,
    /// The run diverged or the loop is unstable.
    pub diverged: bool,
}

impl LoadDisturbanceModel {
    /// Joint figures by superposition for the extended scales `st = (1, s_1, …, s_n)` under
    /// drive `d` with responses `sp`, or `None` if the linear regime is not certified (some
    /// PID output may reach the voltage limit; module documentation). With `tracking = false`
    /// the tracking error is the bound `Σ_a |s̃_a| max_k |eᵃ_k|` while that is below the
    /// tracking tolerance and the divergence limit.
    pub(super) fn linear_joint(
        &self,
        sp: &JointSuperposition,
        d: &DriveSpec,
        st: &[f64],
        tracking: bool,
    ) -> Option<Linear> {
        let na = st.len();
        let vlim = d.motor.supply_voltage_v * (1.0 - MARGIN);
        let bound: f64 = (0..na).map(|a| st[a].abs() * sp.umax[a]).sum();
        let certified = bound <= vlim
            || (0..self.grid.steps).all(|k| {
                let u = &sp.u[k * na..(k + 1) * na];
                let mut v = 0.0;
                for a in 0..na {
                    v += st[a] * u[a];
                }
                v.abs() <= vlim
            });
        if !certified {
            return None;
        }
        let form = |g: &[f64]| {
            let mut acc = 0.0;
            for a in 0..na {
                let mut r = 0.0;
                for b in 0..na {
                    r += g[a * na + b] * st[b];
                }
                acc += st[a] * r;
            }
            acc
        };
        let h = self.grid.h();
        let ebound: f64 = (0..na).map(|a| st[a].abs() * sp.emax[a]).sum();
        let tol = self.settings.tracking_tolerance_rad;
        let (emax, exact) = if tracking || ebound > tol.min(self.settings.divergence_limit_rad) {
            (exact_emax(sp, st, self.grid.steps).min(ebound), true)
        } else {
            (ebound, false)
        };
        Some(Linear {
            energy_j: h * form(&sp.gt),
            resistive_j: h * d.motor.resistance_ohm * form(&sp.gr),
            emf_j: h * d.motor.back_emf_constant_v_s_per_rad * form(&sp.ge),
            emax,
            exact,
        })
    }

    /// Joint `j` under `drive` in place of its own, with Coulomb friction `friction_n_m` at
    /// the motor shaft (N·m, ≥ 0; module documentation).
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a joint out of range, an invalid drive or a negative
    /// or non-finite friction.
    pub fn joint_drive(
        &self,
        j: usize,
        drive: &DriveSpec,
        friction_n_m: f64,
    ) -> Result<JointDrive, ActuatorError> {
        if j >= self.n {
            return Err(param(
                "joint",
                j,
                &format!("the model has {} joints", self.n),
            ));
        }
        drive.validate(&format!("drive[{j}]"))?;
        if !(friction_n_m.is_finite() && friction_n_m >= 0.0) {
            return Err(param(
                &format!("drive[{j}].friction"),
                friction_n_m,
                "must be a finite, non-negative torque",
            ));
        }
        let n = self.n;
        let geff = drive.gearbox.ratio * drive.gearbox.efficiency;
        let friction: Vec<f64> = if friction_n_m > 0.0 {
            (0..self.grid.stage_points())
                .map(|idx| {
                    let w = self.qd_stage[idx * n + j];
                    if w == 0.0 {
                        0.0
                    } else {
                        friction_n_m * geff * w.signum()
                    }
                })
                .collect()
        } else {
            Vec::new()
        };
        let map = Rk4Map::new(drive, self.grid.h());
        let rho = loop_spectral_radius(drive, &self.settings);
        let ff0: Vec<f64> = (0..self.grid.steps)
            .map(|k| {
                feedforward_ld(
                    self.settings.feedforward,
                    drive,
                    self.qd[j][k],
                    self.qdd[j][k],
                    0.0,
                )
            })
            .collect();
        let sup = (self.settings.regeneration == Regeneration::Credited && rho <= STABLE_RADIUS)
            .then(|| self.superpose_with(j, drive, &map, &ff0, &friction))
            .flatten();
        Ok(JointDrive {
            joint: j,
            drive: *drive,
            map,
            rho,
            ff0,
            friction_n_m,
            friction,
            sup,
        })
    }

    /// Desired joint speed `θ̇_d(t_k)` and acceleration `θ̈_d(t_k)` of joint `j` at the
    /// control instants k = 0..=N (rad/s, rad/s²).
    pub fn desired_rates(&self, j: usize) -> (&[f64], &[f64]) {
        (&self.qd[j], &self.qdd[j])
    }

    /// `true` if link `i`'s inertial parameters load joint `j` anywhere along the trajectory
    /// (some `B_ji(t) ≠ 0`; in a serial chain only links `i ≥ j` do). Where `false`, joint
    /// `j`'s figures do not depend on link `i`'s mass scale, bit for bit.
    pub fn link_loads_joint(&self, i: usize, j: usize) -> bool {
        let n = self.n;
        i < n
            && j < n
            && (0..self.grid.stage_points()).any(|idx| self.basis[(idx * n + j) * n + i] != 0.0)
    }

    /// Joint `j`'s rigid-body load at control instant `k` (0..=N) for mass scales `scale`
    /// (N·m): `τ_j(t_k) = Σ_i s_i B_ji(t_k)`.
    pub fn load_at_control(&self, j: usize, scale: &[f64], k: usize) -> f64 {
        self.load(j, scale, 2 * k * self.grid.substeps)
    }

    /// Joint `jd.joint()`'s energy, resistive loss and tracking error under its drive for mass
    /// scales `scale`: by superposition where the linear regime is certified, else by the
    /// stepped engine (as [`LoadDisturbanceModel::evaluate_with`] with `tracking`). An
    /// unstable loop is reported diverged (with the stepped figures of the part simulated).
    /// Allocates nothing on the superposition path.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a wrong number of scales or a negative one.
    pub fn evaluate_joint(
        &self,
        jd: &JointDrive,
        scale: &[f64],
        tracking: bool,
    ) -> Result<JointEnergy, ActuatorError> {
        self.evaluate_joint_as(jd, scale, tracking, false)
    }

    /// As [`LoadDisturbanceModel::evaluate_joint`] by the stepped engine only (a check of the
    /// superposition figures).
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a wrong number of scales or a negative one.
    pub fn evaluate_joint_stepped(
        &self,
        jd: &JointDrive,
        scale: &[f64],
    ) -> Result<JointEnergy, ActuatorError> {
        self.evaluate_joint_as(jd, scale, true, true)
    }

    /// As [`LoadDisturbanceModel::evaluate_joint`] by superposition only: `None` where the
    /// linear regime is not certified (the stepped engine would be needed) or the tracking
    /// error exceeds the divergence limit.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a wrong number of scales or a negative one.
    pub fn evaluate_joint_linear(
        &self,
        jd: &JointDrive,
        scale: &[f64],
        tracking: bool,
    ) -> Result<Option<JointEnergy>, ActuatorError> {
        self.check_scale(scale)?;
        Ok(self.linear_of(jd, scale, tracking))
    }

    fn linear_of(&self, jd: &JointDrive, scale: &[f64], tracking: bool) -> Option<JointEnergy> {
        let n = self.n;
        let mut st = [0.0; crate::chain::MAX_DOF + 1];
        st[0] = 1.0;
        st[1..=n].copy_from_slice(scale);
        let st = &st[..=n];
        jd.sup
            .as_ref()
            .and_then(|sp| self.linear_joint(sp, &jd.drive, st, tracking))
            .filter(|l| l.emax <= self.settings.divergence_limit_rad)
            .map(|l| JointEnergy {
                energy_j: l.energy_j,
                resistive_j: l.resistive_j,
                max_tracking_error_rad: l.emax,
                tracking_exact: l.exact,
                stepped: false,
                diverged: false,
            })
    }

    fn evaluate_joint_as(
        &self,
        jd: &JointDrive,
        scale: &[f64],
        tracking: bool,
        force_stepped: bool,
    ) -> Result<JointEnergy, ActuatorError> {
        self.check_scale(scale)?;
        if !force_stepped && let Some(l) = self.linear_of(jd, scale, tracking) {
            return Ok(l);
        }
        let j = jd.joint;
        let ff: Vec<f64>;
        let feedforward: &[f64] = if self.settings.feedforward == Feedforward::Model {
            let m = &jd.drive.motor;
            let geff = jd.drive.gearbox.ratio * jd.drive.gearbox.efficiency;
            ff = (0..self.grid.steps)
                .map(|k| {
                    jd.ff0[k]
                        + m.resistance_ohm * self.load_at_control(j, scale, k)
                            / (geff * m.torque_constant_n_m_per_a)
                })
                .collect();
            &ff
        } else {
            &jd.ff0
        };
        let reference = JointReference {
            theta: &self.theta[j],
            feedforward,
        };
        let run = run_joint::<false>(
            j,
            &jd.drive,
            &jd.map,
            &self.grid,
            &self.settings,
            &reference,
            |idx| {
                self.load(j, scale, idx)
                    + if jd.friction.is_empty() {
                        0.0
                    } else {
                        jd.friction[idx]
                    }
            },
            None,
        )?;
        let ActuatorResult {
            energy:
                EnergyParts {
                    energy_j,
                    resistive_j,
                    ..
                },
            max_tracking_error_rad,
            ..
        } = run.result;
        Ok(JointEnergy {
            energy_j,
            resistive_j,
            max_tracking_error_rad,
            tracking_exact: true,
            stepped: true,
            diverged: run.divergence.is_some() || !jd.stable(),
        })
    }
}
