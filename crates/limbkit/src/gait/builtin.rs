//! The gait data shipped with limbkit (`data/gait/`, each folder with its PROVENANCE.md and
//! licence), compiled in so studies can use them without file I/O. These are data sets, not
//! values printed in the seed papers; no equation of the papers is implemented here.
//!
//! * [`schwartz2008`]: Schwartz, Rozumalski & Trost 2008 (J Biomech 41:1639) sagittal mean ± SD
//!   curves of 83 typically developing children at five walking speeds, 51 points (2 % steps).
//! * [`schwartz2008_free_targets`]: the free-speed knee curve as [`DesignTargets`].
//! * [`treadmill`] / [`treadmill_targets`]: CSU-HMC treadmill walking (GaitAnalysisToolKit test
//!   data, one adult, right leg, 100 Hz, 2 strides), with the knee moments per kg of the
//!   package's own processing (`leg2d.m`, Winter 2-D inverse dynamics).
//! * [`horst2019_s01`] / [`horst2019_s01_targets`]: Horst et al. 2019 subject S01 (one adult
//!   man, 68.9 kg), 18 overground trials processed with OpenSim (inverse kinematics and
//!   dynamics, `data/gait/horst2019_s01/`): right knee angle and knee moment, one right stride
//!   per trial, heel strikes from the right foot's force plate and, for the next strike off the
//!   plates, from the knee angle. The knee study's default.
//!
//! Knee moments of every data set here are net internal moments per kg of the recorded
//! subject, flexion positive: the extensor moment of loading response is negative.

use super::angles::MarkerSpec;
use super::events::HeelStrikeSpec;
use super::read::{self, NormativeTable, ReadOptions};
use super::summary::{
    AnalysisOptions, ColumnRole, ColumnSpec, DesignTargets, GaitSummary, analyze, analyze_trials,
};
use super::{Channel, GaitError, Joint, Recording, Side, Trial};

pub use super::summary::DEFAULT_CYCLE_TIME_S;

/// `data/gait/schwartz2008_normative/schwartz2008_sagittal_mean_sd.csv`.
pub const SCHWARTZ2008_CSV: &str =
    include_str!("../../../../data/gait/schwartz2008_normative/schwartz2008_sagittal_mean_sd.csv");

/// `data/gait/csu_hmc_treadmill_2d/rawdata.txt` (markers in m, force in N, 100 Hz).
pub const TREADMILL_RAW: &str =
    include_str!("../../../../data/gait/csu_hmc_treadmill_2d/rawdata.txt");

/// `data/gait/csu_hmc_treadmill_2d/refresults_leg2d_velocities_moments.csv` (from
/// `refresults.mat`; moments in N·m/kg, ankle sign turned to dorsiflexion +).
pub const TREADMILL_MOMENTS: &str = include_str!(
    "../../../../data/gait/csu_hmc_treadmill_2d/refresults_leg2d_velocities_moments.csv"
);

/// Body mass of the treadmill subject (kg), from GaitAnalysisToolKit's `test.m`.
pub const TREADMILL_BODY_MASS_KG: f64 = 67.2;

/// The Schwartz 2008 normative table (all five speed groups), named as children's data.
///
/// # Errors
/// Only if the compiled-in table were corrupt ([`GaitError::Parse`]); tested not to be.
pub fn schwartz2008() -> Result<NormativeTable, GaitError> {
    read::normative::read(
        SCHWARTZ2008_CSV.as_bytes(),
        "<built-in Schwartz 2008 normative curves of 83 typically developing children>",
        None,
    )
}

/// The Schwartz 2008 free-speed knee curve as design targets; `cycle_time_s` (default
/// [`DEFAULT_CYCLE_TIME_S`]) sets the time scale of the angular speed. The moment demand is the
/// normative walking range (the table has no moments).
///
/// # Errors
/// As [`schwartz2008`], or a non-positive cycle time.
pub fn schwartz2008_free_targets(cycle_time_s: Option<f64>) -> Result<DesignTargets, GaitError> {
    DesignTargets::from_normative(
        &schwartz2008()?,
        "Free",
        Some(cycle_time_s.unwrap_or(DEFAULT_CYCLE_TIME_S)),
    )
}

/// The treadmill recording with the package's knee, hip and ankle moments (N·m/kg) added as
/// channels `*_moment_n_m_per_kg`.
///
/// # Errors
/// Only if the compiled-in data were corrupt; tested not to be.
pub fn treadmill() -> Result<Recording, GaitError> {
    let name = "<built-in CSU-HMC treadmill data>";
    let read::Input::Recording(mut rec) = read::read(
        TREADMILL_RAW.as_bytes(),
        "rawdata.txt",
        Some(read::Format::Text),
        &ReadOptions::default(),
    )?
    else {
        return Err(corrupt(name, "treadmill data is not a time series"));
    };
    rec.source = name.to_string();
    let moments = read::text::parse_table(TREADMILL_MOMENTS.as_bytes(), name, None)?;
    for (label, col) in moments.labels.iter().zip(&moments.columns) {
        if !label.contains("moment") {
            continue;
        }
        if col.len() != rec.len() {
            return Err(corrupt(name, "moment table length differs"));
        }
        let (base, unit) = super::split_unit(label);
        rec.channels.push(Channel {
            name: base,
            label: label.clone(),
            unit,
            values: col.clone(),
        });
    }
    Ok(rec)
}

/// The error for compiled-in data that do not read as they should (a bug, tested not to happen).
fn corrupt(name: &str, reason: &str) -> GaitError {
    GaitError::Parse {
        source_name: name.to_string(),
        location: "built-in data".into(),
        reason: reason.into(),
    }
}

/// Analysis options for the treadmill data: `leg2d` markers (m), right leg, heel strikes from
/// `FP2.ForY > 20 N`, knee moments from the package, no filtering unless `lowpass_hz` is given.
pub fn treadmill_options(lowpass_hz: Option<f64>) -> AnalysisOptions {
    AnalysisOptions {
        side: Side::Right,
        markers: Some(MarkerSpec {
            unit: Some("m".into()),
            ..leg2d()
        }),
        heel_strike: Some(HeelStrikeSpec::Force {
            column: "FP2.ForY".into(),
            threshold_n: 20.0,
            above: true,
        }),
        columns: vec![ColumnSpec {
            role: ColumnRole::Moment(Joint::Knee),
            column: "knee_moment_n_m_per_kg".into(),
            unit: None,
            negate: false,
        }],
        lowpass: lowpass_hz.map(|cutoff_hz| super::filter::LowPass { cutoff_hz }),
        ..AnalysisOptions::default()
    }
}

fn leg2d() -> MarkerSpec {
    // The preset is known-good; parse it through the public syntax so it cannot drift.
    "leg2d".parse().unwrap_or(MarkerSpec {
        roles: Vec::new(),
        unit: None,
        forward: None,
        up: None,
    })
}

/// The treadmill summary (2 strides) with a 6 Hz zero-phase low-pass, the gait-lab default.
///
/// # Errors
/// Only if the compiled-in data were corrupt; tested not to be.
pub fn treadmill_summary() -> Result<GaitSummary, GaitError> {
    analyze(&treadmill()?, &treadmill_options(Some(6.0)))
}

/// Design targets from the treadmill data: knee curve and speed over 2 strides (6 Hz), cycle
/// time = mean stride, and the measured knee moment demand (N·m/kg).
///
/// # Errors
/// As [`treadmill_summary`].
pub fn treadmill_targets() -> Result<DesignTargets, GaitError> {
    Ok(treadmill_summary()?.design_targets)
}

/// Body mass of Horst et al. 2019 subject S01 (kg), from `Gait_subject_info_S01.csv`.
pub const HORST2019_S01_BODY_MASS_KG: f64 = 68.9;

/// The name of the Horst et al. 2019 S01 data in reports.
pub const HORST2019_S01_NAME: &str = "<built-in Horst et al. 2019 subject S01: one adult man, 68.9 kg, OpenSim IK + ID, 18 overground trials>";

/// One trial of `data/gait/horst2019_s01/trials/`: its name and the text of its three files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OpenSimTrialText {
    /// `S01_00NN`.
    pub name: &'static str,
    /// `S01_00NN_IK.mot`: `time`, `knee_angle_r` (deg, flexion +), 250 Hz.
    pub ik: &'static str,
    /// `S01_00NN_ID.sto`: `time`, `knee_angle_r_moment` (N·m, flexion +), the same time base.
    pub id: &'static str,
    /// `S01_00NN_Gait_forces.sto`: `time`, `ground_force_1_v_2` (N, plate 1 = the right
    /// foot's, y up), 1000 Hz, the first 0.3 s.
    pub forces: &'static str,
}

macro_rules! horst_trial {
    ($n:literal) => {
        OpenSimTrialText {
            name: concat!("S01_00", $n),
            ik: include_str!(concat!(
                "../../../../data/gait/horst2019_s01/trials/S01_00",
                $n,
                "_IK.mot"
            )),
            id: include_str!(concat!(
                "../../../../data/gait/horst2019_s01/trials/S01_00",
                $n,
                "_ID.sto"
            )),
            forces: include_str!(concat!(
                "../../../../data/gait/horst2019_s01/trials/S01_00",
                $n,
                "_Gait_forces.sto"
            )),
        }
    };
}

/// The 18 trials of Horst et al. 2019 subject S01 (`S01_0002` … `S01_0019`), as shipped.
pub const HORST2019_S01_TRIALS: [OpenSimTrialText; 18] = [
    horst_trial!("02"),
    horst_trial!("03"),
    horst_trial!("04"),
    horst_trial!("05"),
    horst_trial!("06"),
    horst_trial!("07"),
    horst_trial!("08"),
    horst_trial!("09"),
    horst_trial!("10"),
    horst_trial!("11"),
    horst_trial!("12"),
    horst_trial!("13"),
    horst_trial!("14"),
    horst_trial!("15"),
    horst_trial!("16"),
    horst_trial!("17"),
    horst_trial!("18"),
    horst_trial!("19"),
];

/// The Horst et al. 2019 S01 trials read: per trial the IK angles with the ID moments added
/// (the same time base, checked) and the force plate.
///
/// # Errors
/// Only if the compiled-in data were corrupt; tested not to be.
pub fn horst2019_s01() -> Result<Vec<Trial>, GaitError> {
    let opts = ReadOptions::default();
    HORST2019_S01_TRIALS
        .iter()
        .map(|t| {
            let file = |suffix: &str| format!("{}_{suffix}", t.name);
            let ik = read::mot::read(t.ik.as_bytes(), &file("IK.mot"), &opts)?;
            let id = read::mot::read(t.id.as_bytes(), &file("ID.sto"), &opts)?;
            let forces = read::mot::read(t.forces.as_bytes(), &file("Gait_forces.sto"), &opts)?;
            Ok(Trial {
                recording: ik.with_channels_of(id, "moment_file")?,
                forces: Some(forces),
            })
        })
        .collect()
}

/// Analysis options for the Horst et al. 2019 S01 trials: right leg, `knee_angle_r` and
/// `knee_angle_r_moment` ÷ 68.9 kg, heel strikes where plate 1's vertical force rises above
/// 20 N and, for the next strike off the plates, from the knee angle matched to the plate
/// strike; no filtering (OpenSim's inverse dynamics filtered at 10 Hz already).
pub fn horst2019_s01_options() -> AnalysisOptions {
    AnalysisOptions {
        side: Side::Right,
        columns: vec![
            ColumnSpec {
                role: ColumnRole::Angle(Joint::Knee),
                column: "knee_angle_r".into(),
                unit: None,
                negate: false,
            },
            ColumnSpec {
                role: ColumnRole::Moment(Joint::Knee),
                column: "knee_angle_r_moment".into(),
                unit: None,
                negate: false,
            },
        ],
        heel_strike: Some(HeelStrikeSpec::ForceKnee {
            column: "ground_force_1_v_2".into(),
            threshold_n: 20.0,
            above: true,
        }),
        subject_mass_kg: Some(HORST2019_S01_BODY_MASS_KG),
        ..AnalysisOptions::default()
    }
}

/// The Horst et al. 2019 S01 summary: the strides of all 18 trials, mean ± SD of the right knee
/// angle, angular speed and moment per kg over the gait cycle.
///
/// # Errors
/// Only if the compiled-in data were corrupt; tested not to be.
pub fn horst2019_s01_summary() -> Result<GaitSummary, GaitError> {
    analyze_trials(
        &horst2019_s01()?,
        HORST2019_S01_NAME,
        &horst2019_s01_options(),
    )
}

/// Design targets from the Horst et al. 2019 S01 data: knee curve and speed, cycle time = mean
/// stride, the measured knee moment demand (N·m/kg).
///
/// # Errors
/// As [`horst2019_s01_summary`].
pub fn horst2019_s01_targets() -> Result<DesignTargets, GaitError> {
    Ok(horst2019_s01_summary()?.design_targets)
}
