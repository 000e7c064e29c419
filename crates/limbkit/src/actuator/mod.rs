//! Actuators and their energy supply (seed 001, Sections 5–8).
//!
//! * [`battery`]: battery energy, runtime, gait cycles and steps per charge (seed 001 Table 7).
//!
//! The DC motor, gearbox, discrete PID and electrical power (seed 001 Eqs 25–27, Table 5) are
//! added by the leg-energy work.

pub mod battery;

pub use battery::{Battery, BatteryLife};
