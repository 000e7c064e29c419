//! Gait recordings in, stride-normalised mean ± SD curves and design targets out
//! (seed000.fig6).
//!
//! Seed 000 fits its four-bar linkage to the knee range of motion of 50 measured strides and
//! shows them as mean ± SD of knee angle and angular speed over the gait cycle (its Figure 6,
//! `seed000.fig6`); seed 001 drives its leg model along joint trajectories over one gait cycle.
//! This module turns a designer's own gait-lab data into those targets. The entry point is
//! [`summarize`]: the bytes of a gait file and its [`GaitOptions`] in, a [`GaitSummary`] out;
//! [`summarize_files`] takes a file with its companions ([`GaitFiles`]: an OpenSim `_IK.mot`
//! with its `_ID.sto` moments on the same time base and its `_forces.sto` force plates).
//!
//! * [`read`] (the edge): delimited text, C3D, OpenSim `.mot`/`.sto` (units from OpenSim's column
//!   names) and normative tables, parsed from bytes into a [`Recording`] (named channels with
//!   their declared units) or a [`read::NormativeTable`]. No file I/O happens in this module;
//!   the caller reads the bytes.
//! * [`angles`]: sagittal segment and joint angles from marker pairs (conventions on
//!   [`angles::JointAngles`]).
//! * [`filter`]: gap filling, zero-phase Butterworth low-pass, derivatives.
//! * [`events`]: heel strikes and toe-offs from a force threshold, given times, stored events,
//!   the Zeni et al. 2008 kinematic detector, the knee angle's terminal-swing minimum, or a force
//!   plate with the strikes off the plates matched on the knee angle.
//! * [`stride`]: strides, time normalisation to 0–100 %, exclusion with reasons.
//! * [`summary`]: the pipeline on a recording ([`summary::analyze`]) or on several [`Trial`]s of
//!   one walker ([`summary::analyze_trials`]), per-stride figures, mean ± SD curves over all
//!   strides, the Figure 6 plot and [`DesignTargets`].
//! * [`builtin`]: the shipped data sets (Horst et al. 2019 subject S01: one adult's knee angle
//!   and moment over 18 strides, the knee study's default; CSU-HMC treadmill; Schwartz 2008
//!   normative curves of children).
//! * [`GaitOptions`] and [`GaitError`]: the options of a summary, and errors that name the
//!   option's field (`heel_strike`), which the CLI and the studies spell their own way.
//!
//! Units: SI inside (s, rad, rad/s, m, N, N·m/kg); outputs name their unit (`knee_rom_deg`).
//! Signs: joint angles flexion (dorsiflexion) positive, knee 0 = straight; joint moments are net
//! internal moments per kg, flexion positive (the knee's loading-response extensor moment is
//! negative), as OpenSim's generalized forces and the treadmill data's `leg2d` sign them.
//! The papers give no equations for this part; seed 000 gives only Figure 6 and the knee moment
//! range 0.3–0.7 N·m/kg of walking in its introduction
//! ([`crate::papers::al_kouzbary_2022::gait`]), used here as the fallback moment demand.

pub mod angles;
pub mod builtin;
pub mod error;
pub mod events;
pub mod filter;
pub mod options;
pub mod read;
pub mod recording;
pub mod stride;
mod summarize;
pub mod summary;

pub use error::GaitError;
pub use options::GaitOptions;
pub use recording::{
    Channel, Event, EventKind, Joint, Recording, Side, SignalKind, Trial, side_of, split_unit,
};
pub use summarize::{GaitFiles, NamedBytes, summarize, summarize_files};
pub use summary::{DesignTargets, GaitSummary, MomentDemand, PeriodicCurve};
