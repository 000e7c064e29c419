//! Mechanisms of seed 000's knee drive (Al Kouzbary et al. 2022, Section 3): the linkage that
//! turns the belt-driven crank into knee motion, with its kinematics, torque transmission and
//! synthesis against gait data.
//!
//! * [`fourbar`]: four-bar knee linkage: closed-form position analysis on a typed assembly
//!   branch, exact input limits, Grashof class, transmission angle, velocity and torque ratios by
//!   virtual work, drawings, and PSO synthesis against a gait target (Eqs 4–20, Table 5; ERRATA.md
//!   items 5–10).

pub mod fourbar;
