//! Mechanisms of the knee drive (seed 000, Section 3): the cycloidal reducer, the four-bar
//! linkage that turns the belt-driven crank into knee motion, and the torque chain from the motor
//! to the knee.
//!
//! * [`cycloid`]: cycloidal disc geometry (Eqs 1–3 corrected, Table 4), validation that blocks
//!   export, pin loads, Hertz stress, efficiency models and CAD export (SVG/PNG, DXF, STL, CSV).
//! * [`fourbar`]: four-bar knee linkage: closed-form position analysis on a typed assembly
//!   branch, exact input limits, Grashof class, transmission angle, velocity and torque ratios by
//!   virtual work, drawings, and PSO synthesis against a gait target (Eqs 4–20, Table 5; ERRATA.md
//!   items 5–10).
//! * [`drivetrain`]: the torque chain motor → reducer → belt → linkage → joint with named
//!   efficiencies, operating points, and demand against capability over a gait cycle.
//!
//! Every function takes and returns SI values (m, rad, N, N·m, Pa); the CAD writers convert to
//! millimetres at the edge, as CAD tools expect.

pub mod cycloid;
pub mod drivetrain;
pub mod fourbar;
