//! # limbkit
//!
//! Design, simulation and optimisation of powered prosthetic legs, after two papers:
//!
//! * Al Kouzbary et al. 2022, *Robotic Knee Prosthesis with Cycloidal Gear and Four-Bar Mechanism
//!   Optimized Using Particle Swarm Algorithm*, Actuators 11, 253 ("seed 000"): BLDC motor,
//!   cycloidal reducer, timing belt and a PSO-fitted four-bar knee.
//! * Ege & Kucuk 2023, *Energy Minimization of New Robotic-Type Above-Knee Prosthesis for Higher
//!   Battery Lifetime*, Appl. Sci. 13, 3868 ("seed 001"): a 3-axis above-knee prosthesis as a
//!   serial manipulator, DC motors under discrete PID, PSO over 3D-print infill, battery life.
//!
//! Both papers contain errors; limbkit implements the corrected physics and says where the
//! printed form differs (`ERRATA.md` items are cited in each module).
//!
//! ## Conventions
//! * **Units**: plain SI `f64` everywhere inside (m, kg, s, rad, N·m, V, A, W, J). Text with
//!   units is converted once, at the boundary, by [`units`]. Output fields name their unit
//!   (`runtime_h`, `knee_angle_deg`).
//! * **Errors**: every module returns a typed error; all convert into [`Error`], whose
//!   [`Error::is_input_error`] tells bad input (CLI exit 2) from internal failure (exit 1).
//! * **Determinism**: every stochastic routine takes a seed.
//! * **I/O**: numeric modules do no file I/O; studies build an in-memory
//!   [`report::OutputSet`] written by [`report::output::write_dir`].
//!
//! ## Modules
//! * [`units`]: quantities with units, parsed at the boundary.
//! * [`actuator`]: DC motor, gearbox, discrete PID, electrical power, closed-loop simulation,
//!   battery (seed 001 Sections 5–8).
//! * [`materials`]: 3D-print infill tables: link masses and joint stiffness (seed 001 Tables 3–4).
//! * [`gait`]: gait recordings → strides, mean ± SD curves, design targets (seed 000 Fig. 6).
//! * [`mechanism`]: the knee drive's mechanisms: the cycloidal reducer ([`mechanism::cycloid`]) and the
//!   four-bar knee linkage ([`mechanism::fourbar`]: analysis and synthesis), and the torque chain
//!   with its demand check over the gait cycle ([`mechanism::drivetrain`]).
//! * [`optimize`]: particle swarm optimisation (constraints, levels, repeats), exhaustive oracle.
//! * [`report`]: plots (SVG/PNG), tables (CSV/HTML), `report.html`, atomic output directories.
//! * [`study`]: the papers' pipelines with embedded default study files, and `reproduce`.
//! * [`progress`]: progress reporting for long work.
//! * [`chain`]: serial chains (DH/URDF): FK, Jacobian, IK, RNEA, M, C, G, compliance.
//! * [`trajectory`]: quintic, multi-segment and periodic joint trajectories, limit checks.

pub mod actuator;
pub mod chain;
pub mod config;
pub mod error;
pub mod gait;
pub mod limits;
pub mod materials;
pub mod mechanism;
pub mod optimize;
pub mod papers;
pub mod progress;
pub mod report;
pub mod study;
pub mod trajectory;
pub mod units;

pub use error::InvalidInput;
pub use study::error::{Error, Result};

/// limbkit's version, as printed in reports.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
