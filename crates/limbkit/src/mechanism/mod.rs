//! Mechanisms of the knee drive (seed 000, Section 3): the cycloidal reducer, and (added by
//! their own work) the four-bar linkage and the torque chain.
//!
//! * [`cycloid`]: cycloidal disc geometry (Eqs 1–3 corrected, Table 4), validation that blocks
//!   export, pin loads, Hertz stress, efficiency models and CAD export (SVG/PNG, DXF, STL, CSV).
//! * [`drivetrain`]: the torque chain motor → reducer → belt → linkage → joint with named
//!   efficiencies, operating points, and demand against capability over a gait cycle.
//!
//! Every function takes and returns SI values (m, rad, N, N·m, Pa); the CAD writers convert to
//! millimetres at the edge, as CAD tools expect.

pub mod cycloid;
pub mod drivetrain;
