//! Actuators and their energy supply (seed 001, Sections 5–8, Eqs 25–27, Tables 5 and 7:
//! seed001.eq25, seed001.eq26, seed001.eq27, seed001.table5, seed001.table7).
//!
//! * [`motor`]: brushed DC motor and gearbox, Table 5 presets (La read as 0.121 mH by default,
//!   the printed 0.121 H kept as `ege_kucuk_2023_printed`; ERRATA.md; seed001.table5).
//! * [`pid`]: the discrete PID position controller with voltage clamp and conditional
//!   integration (Section 6, Fig. 6; seed001.fig6).
//! * [`power`]: electrical power split `Ra i² + La i di/dt + V_e i` and energy per cycle
//!   (Eqs 25–27: seed001.eq25, seed001.eq26, seed001.eq27), regeneration credited or clipped.
//! * [`sim`]: closed-loop simulation over a gait cycle in load-disturbance mode (the paper's
//!   scheme, Figs 5–7: seed001.fig5, seed001.fig6, seed001.fig7) or coupled mode (motors and
//!   links integrated together), RK4 with substeps; the plain RNEA-calling reference.
//! * [`disturbance`]: the load-disturbance mode precomputed for design search (per-link torque
//!   split at every RK4 stage time, RK4 maps, superposition of the linear closed loop).
//! * [`battery`]: battery energy, runtime, gait cycles and steps per charge (Section 8,
//!   Table 7; seed001.sec8, seed001.table7).
//! * [`error`]: [`ActuatorError`], the layer's error, naming the field.

pub mod battery;
pub mod catalog;
pub mod disturbance;
pub mod error;
pub mod motor;
pub mod pid;
pub mod power;
pub mod sim;
pub mod thermal;

pub use battery::{Battery, BatteryLife};
pub use disturbance::drive::{JointDrive, JointEnergy};
pub use disturbance::{DesignEnergy, EvalPath, LoadDisturbanceModel};
pub use error::ActuatorError;
pub use motor::{DcMotor, Gearbox, MOTOR_PRESETS};
pub use pid::{DiscretePid, PidGains, PidStep};
pub use power::{EnergyAccumulator, EnergyParts, Regeneration};
pub use sim::{
    ActuatorResult, Divergence, DriveSpec, EnergyAudit, Feedforward, Grid, Mode, Rk4Map,
    SimOutcome, SimSettings, SimStatus, Trace, loop_spectral_radius, simulate_coupled,
    simulate_reference,
};
