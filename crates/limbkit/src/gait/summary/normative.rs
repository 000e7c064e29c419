//! A normative table (published mean ± SD curves over the gait cycle, no strides) as a
//! [`GaitSummary`]: the group to use and the curves in the summary's units, the knee angular
//! speed from the phase derivative over an assumed cycle time. No equation of the seed papers
//! is implemented here.

use super::targets::periodic_derivative;
use super::{ColumnRole, ColumnSpec, Curves, DesignTargets, GaitSummary, MeanCurve};
use crate::gait::error::GaitError;
use crate::gait::read::NormativeTable;
use crate::gait::recording::{Joint, Side};

/// Typical adult free-walking stride time (s) used to turn the Schwartz curves (which carry
/// no time) into angular speeds when no cycle time is given: the treadmill subject's mean
/// stride (1.195 s) rounded. Callers with their own cadence pass it instead.
pub const DEFAULT_CYCLE_TIME_S: f64 = 1.2;

impl GaitSummary {
    /// A summary of a normative table's curves of `group` (no strides: the curves are the
    /// published between-subject mean ± SD). `cycle_time_s` scales the knee angular speed
    /// (default [`DEFAULT_CYCLE_TIME_S`], stated in the warnings). Per-stride
    /// figures are `null`.
    ///
    /// # Errors
    /// [`GaitError::Option`] if the group has no knee curve.
    pub fn from_normative(
        table: &NormativeTable,
        group: &str,
        cycle_time_s: Option<f64>,
    ) -> Result<Self, GaitError> {
        let mut warnings = vec![format!(
            "normative table: curves are the published mean ± SD between subjects of group '{group}', not strides of one walker"
        )];
        let cycle = match cycle_time_s {
            Some(c) => c,
            None => {
                warnings.push(format!(
                    "no cycle time given: the knee angular speed assumes a {DEFAULT_CYCLE_TIME_S} s gait cycle (`cycle_time`)"
                ));
                DEFAULT_CYCLE_TIME_S
            }
        };
        let targets = DesignTargets::from_normative(table, group, Some(cycle))?;
        let deg = 180.0 / std::f64::consts::PI;
        let mut curves = Vec::new();
        for joint in [Joint::Knee, Joint::Hip, Joint::Ankle] {
            let Some(c) = table.curve(group, joint) else {
                continue;
            };
            let sd: Vec<Option<f64>> = match &c.sd {
                Some(v) => v.iter().map(|x| Some(x * deg)).collect(),
                None => vec![None; c.mean.len()],
            };
            curves.push(MeanCurve {
                key: joint.name().into(),
                unit: "deg",
                mean: c.mean.iter().map(|x| x * deg).collect(),
                sd,
            });
            if joint == Joint::Knee {
                let speed = periodic_derivative(&table.pct, &c.mean, cycle);
                curves.push(MeanCurve {
                    key: "knee_speed".into(),
                    unit: "deg_s",
                    mean: speed.iter().map(|x| x * deg).collect(),
                    sd: vec![None; speed.len()],
                });
            }
        }
        Ok(Self {
            source: table.source.clone(),
            trials: Vec::new(),
            side: Side::Right,
            sample_rate_hz: None,
            lowpass_hz: None,
            max_gap_s: 0.0,
            heel_strike_method: "none (normative table)".into(),
            channels: vec![("knee".into(), format!("normative curve {group}_knee"))],
            hip_reference: None,
            heel_strikes_s: Vec::new(),
            toe_offs_s: Vec::new(),
            strides: Vec::new(),
            excluded_strides: Vec::new(),
            n_strides: 0,
            knee_rom_mean_deg: None,
            knee_rom_sd_deg: None,
            peak_swing_knee_flexion_mean_deg: None,
            peak_swing_knee_flexion_sd_deg: None,
            stride_duration_mean_s: cycle,
            stride_duration_sd_s: None,
            stance_mean_pct: None,
            curves: Curves {
                pct: table.pct.clone(),
                curves,
            },
            design_targets: targets,
            warnings,
        })
    }
}

/// The group of a normative table to summarise: from the `columns` item `knee=GROUP_knee`, else the
/// only group, else `Free` (Schwartz 2008's self-selected speed).
///
/// # Errors
/// [`GaitError::Option`] if the table has several groups, none called `Free`, and none is
/// named.
pub fn normative_group(
    table: &NormativeTable,
    columns: &[ColumnSpec],
) -> Result<String, GaitError> {
    if let Some(c) = columns
        .iter()
        .find(|c| c.role == ColumnRole::Angle(Joint::Knee))
    {
        let name = c
            .column
            .trim_end_matches("_mean")
            .trim_end_matches("_mean_deg");
        let group = name
            .strip_suffix("_knee")
            .or_else(|| name.strip_suffix("_Knee"))
            .unwrap_or(if name.eq_ignore_ascii_case("knee") {
                ""
            } else {
                name
            });
        if table.curve(group, Joint::Knee).is_none() {
            return Err(GaitError::option(
                "columns",
                format!(
                    "no knee curve '{}' in {}; groups: {}",
                    c.column,
                    table.source,
                    table.groups().join(", ")
                ),
            ));
        }
        return Ok(group.to_string());
    }
    let groups = table.groups();
    if groups.len() == 1 {
        return Ok(groups[0].to_string());
    }
    if let Some(g) = groups.iter().find(|g| g.eq_ignore_ascii_case("Free")) {
        return Ok(g.to_string());
    }
    Err(GaitError::option(
        "columns",
        format!(
            "{} has groups {}; choose one with `columns` knee=GROUP_knee",
            table.source,
            groups.join(", ")
        ),
    ))
}
