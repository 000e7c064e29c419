//! The knee drivetrain as a chain of stages: motor → reducer → belt → linkage → joint
//! (seed 000, Sections 3.1–3.2 and Eq 19; ERRATA.md, "Torque chain").
//!
//! The paper's torque chain is `τ_knee = τ_m · i_cyc · η_cyc · η_motor · i_belt · (r3/r1) ·
//! cos(θ2s − θ3s − π/2) · η_bearing` = 0.94 × 12 × 0.89 × 0.98 × 4 × 66/30 × 0.95 = 82.249 N·m
//! (9.838 N·m after the cycloid, Section 3.1's "approximately 10 N.m"; 39.354 N·m after the
//! belt, "slightly more than 39 N.m"; 82 N·m in Section 3.2 and the Conclusions). It leaves four
//! things unstated, which a [`Drivetrain`] makes explicit:
//!
//! * **The belt's efficiency.** The paper gives none; [`Stage::belt`] without an efficiency
//!   takes 1.0 (lossless) and its [`Efficiency::source`] says that it is assumed.
//! * **Where efficiencies apply.** Each efficiency multiplies torque when power flows from the
//!   motor to the joint (driving) and divides it the other way; when the joint drives the motor
//!   (back-driving, e.g. the knee absorbing energy in loading response and terminal swing) the
//!   losses help the motor: see [`PowerFlow`].
//! * **The linkage's ratio.** It depends on the pose: a [`StageRatio::PoseDependent`] stage takes
//!   its velocity ratio dθ_out/dθ_in at each evaluation (from the four-bar, by virtual work, or
//!   the paper's Eq 19 lever through [`velocity_ratio_from_lever`]). The abstract's "84 N·m" is
//!   not the body's chain: it is obtained by dropping η_motor (83.93 N·m) or by using the
//!   virtual-work ratio instead of Eq 19 (84.63 N·m) (ERRATA.md).
//! * **The signs.** See [`Drivetrain`].
//!
//! The motor is described by a torque–speed model ([`TorqueSpeed`]: the paper's constant peak
//! 0.94 N·m, or a line from stall torque to no-load speed) and an optional continuous torque
//! rating; [`Drivetrain::operating_point`] turns a joint torque demand and a motor speed into
//! the motor torque needed, the torque available and the margin, and [`check`] runs that over a
//! gait cycle (margins per gait phase, the worst point, a can-it-walk verdict and the RMS motor
//! torque against the continuous rating).
//!
//! Along a crank schedule ([`crate::mechanism::fourbar::schedule`]) the drive is followed to the
//! motor's terminals: [`dynamics`] ([`drive_cycle`]: motor speed, torque with inertia and
//! friction, current, voltage, powers and the energy balance over a stride) and [`envelope`](mod@envelope)
//! (torque, current, voltage and speed against their limits, margins per gait phase).
//!
//! Files: [`chain`] (the stages and [`Drivetrain`]), [`motor`] ([`Motor`], [`TorqueSpeed`],
//! [`Efficiency`]), [`check`] (the gait cycle), [`dynamics`], [`envelope`](mod@envelope), [`error`]. The paper's printed figures are in
//! [`crate::papers::al_kouzbary_2022::drive`].

pub mod chain;
pub mod check;
pub mod dynamics;
pub mod envelope;
pub mod error;
pub mod motor;

pub use chain::{
    Drivetrain, OperatingPoint, PowerFlow, Stage, StageKind, StageRatio, StageTorque,
    velocity_ratio_from_lever,
};
pub use check::{CycleCheck, CyclePoint, CycleSample, GaitPhase, PERRY_PHASES, Verdict};
pub use dynamics::{DriveCycle, DriveMotor, Electrical, EnergyTerms, Friction, drive_cycle};
pub use envelope::{CheckStatus, EnvelopeCheck, Limits, envelope};
pub use error::DrivetrainError;
pub use motor::{Efficiency, Motor, TorqueSpeed};
