//! The knee study: seed 000 end to end (Al Kouzbary et al. 2022, Sections 3.1–3.2;
//! seed000.eq19, seed000.eq20, seed000.table4, seed000.table5).
//!
//! Files: [`spec`] (the study file, [`load`]), [`gait`] (the `[gait]` and `[demand]` sections),
//! [`drive`] (the drive along the gait and the verdict), [`drive_report`] (its tables and plots),
//! [`pipeline`] ([`run()`], the steps), [`outcome`] (what it returns), [`report`] (tables, figures, output
//! files), [`rows`](mod@rows) (the reproduce rows), [`mjcf`] (the designed knee as a MuJoCo
//! model, its loop closed by an equality constraint), [`sto`] (the drive over the cycle as
//! OpenSim storage files).
//!
//! Data flow: study file → [`load`] → [`run()`] with the bytes of a user's gait files
//! ([`GaitBytes`]: `file`, `moment_file`, `force_file`), if the study names them (the library
//! does no I/O):
//!
//! 1. **gait target** ([`gait`]): a built-in knee curve (by default Horst et al. 2019 subject
//!    S01, one adult's knee angle and moment from OpenSim; or Schwartz 2008 free speed,
//!    children; or the CSU-HMC treadmill recording) or the user's recording through the
//!    [`crate::gait`] pipeline, and the knee moment demand over the cycle (moment per kg × body
//!    mass);
//! 2. **cycloid** ([`crate::study::cycloid`]): the disc built and validated (the default is
//!    Table 4's n, D and ε with the corrected e = 1.4 mm, ERRATA.md item 4), its efficiency and
//!    pin loads at the chain's peak torque;
//! 3. **torque chain** ([`crate::mechanism::drivetrain`]): motor → cycloid → belt → four-bar →
//!    knee bearing, with each efficiency named;
//! 4. **four-bar synthesis** ([`crate::study::fourbar::synthesize`]): PSO fit of the linkage to
//!    the knee curve (Eq 20 made well-posed, ERRATA.md item 10) with the stance torque
//!    constraint taken from the demand curve and the chain's crank torque;
//! 5. **the drive along the gait** ([`drive`]): the crank schedule by inversion
//!    ([`crate::mechanism::fourbar::schedule`]: knee(θ1(t)) = target(t), the target clipped to
//!    the linkage's swing), the motor along it with the study's catalog motor
//!    ([`crate::mechanism::drivetrain::dynamics`]: virtual-work load, inertia, friction,
//!    current, voltage, energy), the envelope (torque, current, voltage, speed against the
//!    motor's and the `[driver]`'s limits, margins per gait phase), the winding temperature over
//!    the `[drive] walk` ([`crate::actuator::thermal`]), energy per stride and per battery
//!    charge; the demand check ([`crate::mechanism::drivetrain::check`]) at the gait samples
//!    with the crank on that schedule; and the verdict ([`WalkVerdict`]): "can walk" only when
//!    every check (disc, linkage, range of motion, torque, current, voltage, speed, heat) ran
//!    and passed, else "cannot walk: …" and/or "not verified: …" naming the missing values;
//! 6. **the paper's design** (Tables 4 and 5 with the paper's chain and its own motor, the
//!    catalog's `al_kouzbary_2022_outrunner`), evaluated the same way,
//!    with what fails: the cycloid is invalid (K1, undercut), the Eq 19 stance pose is not
//!    reachable, the transmission angle falls below the limit;
//! 7. **report** ([`KneeOutcome::outputs`]): `summary.json`, `report.html`, CSV series, plots
//!    (linkage at several poses, knee torque against knee angle, demand against capability over
//!    the gait cycle, the crank schedule, operating points over the motor's torque–speed
//!    envelope, winding temperature over the walk, the disc drawing; `drive.csv`,
//!    `thermal.csv`) and CAD exports (`cycloid/disc.svg|dxf|stl`, exported
//!    only for a valid disc unless forced).

pub mod design;
pub mod drive;
pub mod drive_report;
pub mod gait;
pub mod mjcf;
pub mod outcome;
pub mod pareto;
pub mod pareto_spec;
pub mod pipeline;
pub mod report;
pub mod rows;
pub mod spec;
pub mod sto;

pub use drive::{DriveReport, NotChecked, WalkVerdict};
pub use gait::{DemandSection, GaitBytes, GaitInput, GaitSection, MomentChoice, MomentCurve};
pub use outcome::{
    BeltOption, ChainRecord, DesignCheck, GaitRecord, KneeOutcome, PaperDesign, RomPoint,
    SynthesisSummary,
};
pub use pareto::run_pareto;
pub use pareto_spec::{KneeObjective, KneeParetoSection};
pub use pipeline::run;
pub use rows::rows;
pub use spec::{
    BearingSection, BeltSection, CycloidSection, DEFAULT_STUDY, DriveSection, DriverSection,
    FourbarSection, KneeStudy, MotorSection, ReportSection, load,
};

#[cfg(test)]
mod tests;

#[cfg(test)]
mod pareto_tests;
