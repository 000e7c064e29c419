//! Steps 1–2 of the pipeline: per-sample joint angles (from markers, [`crate::gait::angles`], or
//! from angle columns) and moments per kg, gap-filled up to the longest fillable gap and, only
//! if asked, low-pass filtered ([`crate::gait::filter::LowPass`]: on marker coordinates before
//! the angles, or on angle columns; moment columns are used as given, inverse-dynamics output
//! being filtered already; a moment column in N·m is divided by the subject's mass). No
//! equation of the seed papers is implemented here.

use super::columns::auto_column;
use super::{AnalysisOptions, ColumnRole};
use crate::gait::angles::{self, HipReference, MarkerSpec, PlanarMarkers, Role};
use crate::gait::error::GaitError;
use crate::gait::filter::{self, Gap};
use crate::gait::recording::{Channel, Joint, Recording, SignalKind};
use crate::units::Dimension;

/// A moment column per kg (N·m/kg): as declared, or, for a column in N·m (an OpenSim `_ID.sto`),
/// divided by the recorded subject's body mass `subject_mass_kg` (returned with the values when
/// it was used).
///
/// # Errors
/// [`GaitError::Option`] (`subject_mass`) for a column in N·m without a subject mass;
/// [`GaitError::Unit`] for a declared unit that contradicts the file's; as [`Recording::si`].
fn moment_per_kg(
    rec: &Recording,
    ch: &Channel,
    declared: Option<&str>,
    subject_mass_kg: Option<f64>,
) -> Result<(Vec<f64>, Option<f64>), GaitError> {
    let unit = declared.or(ch.unit.as_deref());
    let Some((u, to_n_m)) = unit.and_then(|u| Dimension::Torque.factor_of(u).map(|f| (u, f)))
    else {
        return Ok((rec.si(ch, SignalKind::MomentPerMass, declared)?, None));
    };
    if let (Some(d), Some(f)) = (declared, ch.unit.as_deref()) {
        if Dimension::Torque.factor_of(f) != Some(to_n_m) {
            return Err(GaitError::Unit {
                source_name: rec.source.clone(),
                column: ch.label.clone(),
                reason: format!(
                    "the file declares the unit '{f}', but '{d}' was given in the options"
                ),
            });
        }
    }
    let Some(mass) = subject_mass_kg else {
        return Err(GaitError::option(
            "subject_mass",
            format!(
                "{}: column '{}' is a moment in {u}, not per kg; give the recorded subject's body mass to divide it by",
                rec.source, ch.label
            ),
        ));
    };
    if !ch.values.iter().any(|v| v.is_finite()) {
        return Err(GaitError::AllNaN {
            source_name: rec.source.clone(),
            column: ch.label.clone(),
        });
    }
    Ok((
        ch.values.iter().map(|v| v * to_n_m / mass).collect(),
        Some(mass),
    ))
}

/// Unfilled gaps of a signal, as time intervals, for exclusion messages.
fn gap_times(rec: &Recording, gaps: &[Gap]) -> Vec<(f64, f64)> {
    gaps.iter()
        .map(|g| {
            let a = rec.time_s[g.start];
            let b = rec.time_s[(g.start + g.len).min(rec.len()) - 1];
            (a, b)
        })
        .collect()
}

/// Per-sample joint signals of one side, after gap filling and the optional low-pass (SI:
/// rad, N·m/kg): steps 1–2 of [`super::analyze`], exposed for checks against other tools.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSeries {
    /// Time stamps (s).
    pub time_s: Vec<f64>,
    /// Hip, knee, ankle angles (rad), where available.
    pub angles: [Option<Vec<f64>>; 3],
    /// Hip, knee, ankle moments (N·m/kg), where available.
    pub moments: [Option<Vec<f64>>; 3],
    /// Where each came from.
    pub channels: Vec<(String, String)>,
    /// What the hip angle is measured against, when computed from markers.
    pub hip_reference: Option<HipReference>,
    pub(super) tracks: Option<PlanarMarkers>,
    pub(super) long_gaps: Vec<(String, Vec<(f64, f64)>)>,
    pub(super) warnings: Vec<String>,
}

/// Steps 1–2 of [`super::analyze`]: joint angles (and moments) per sample, gap-filled and, if asked,
/// low-pass filtered.
///
/// # Errors
/// As [`super::analyze`].
pub fn joint_series(rec: &Recording, opts: &AnalysisOptions) -> Result<JointSeries, GaitError> {
    let max_gap = opts.bounds.max_gap_s;
    if !(max_gap.is_finite() && max_gap >= 0.0) {
        return Err(GaitError::option(
            "max_gap",
            format!("{max_gap} s is not a duration"),
        ));
    }
    let mut s = JointSeries {
        time_s: rec.time_s.clone(),
        angles: [None, None, None],
        moments: [None, None, None],
        channels: Vec::new(),
        hip_reference: None,
        tracks: None,
        long_gaps: Vec::new(),
        warnings: Vec::new(),
    };
    let max_gap_n = (max_gap * rec.rate_hz + 1e-9).floor() as usize;
    if let Some(spec) = &opts.markers {
        s.marker_angles(rec, opts, spec, max_gap_n)?;
    }
    s.columns(rec, opts, max_gap_n)?;
    Ok(s)
}

impl JointSeries {
    /// Steps 1–2 from markers: tracks gap-filled and filtered, then the joint angles.
    fn marker_angles(
        &mut self,
        rec: &Recording,
        opts: &AnalysisOptions,
        spec: &MarkerSpec,
        max_gap_n: usize,
    ) -> Result<(), GaitError> {
        let (channels_used, long_gaps, warnings) =
            (&mut self.channels, &mut self.long_gaps, &mut self.warnings);
        let mut m = spec.resolve(rec, opts.side, rec.vertical_axis)?;
        for t in m.tracks.iter_mut().flatten() {
            for v in [&mut t.x, &mut t.y] {
                let gaps = filter::fill_gaps(v, max_gap_n);
                if let Some(lp) = &opts.lowpass {
                    lp.apply(v, rec.rate_hz)?;
                }
                if !gaps.is_empty() {
                    long_gaps.push((format!("marker {}", t.marker), gap_times(rec, &gaps)));
                }
            }
        }
        let a = angles::joint_angles(&m)?;
        let names = |roles: &[Role]| {
            roles
                .iter()
                .filter_map(|r| m.get(*r).map(|t| t.marker.clone()))
                .collect::<Vec<_>>()
                .join(", ")
        };
        channels_used.push((
            "knee".into(),
            format!("markers {}", names(&[Role::Hip, Role::Knee, Role::Ankle])),
        ));
        if a.hip.is_some() {
            channels_used.push((
                "hip".into(),
                format!(
                    "markers {}",
                    names(&[Role::Shoulder, Role::Hip, Role::Knee])
                ),
            ));
            if a.hip_reference == HipReference::Vertical {
                warnings.push("no shoulder marker: \"hip\" is the thigh angle from the vertical, not a pelvis-based hip angle".into());
            }
        }
        if a.ankle.is_some() {
            channels_used.push((
                "ankle".into(),
                format!(
                    "markers {}",
                    names(&[Role::Knee, Role::Ankle, Role::Heel, Role::Toe])
                ),
            ));
        }
        self.angles = [a.hip, Some(a.knee), a.ankle];
        self.hip_reference = Some(a.hip_reference);
        self.tracks = Some(m);
        Ok(())
    }

    /// Steps 1–2 from angle and moment columns (explicit, or found by name where the markers
    /// gave no angle): converted to SI, gap-filled, angles filtered.
    fn columns(
        &mut self,
        rec: &Recording,
        opts: &AnalysisOptions,
        max_gap_n: usize,
    ) -> Result<(), GaitError> {
        let side = opts.side;
        let (channels_used, long_gaps) = (&mut self.channels, &mut self.long_gaps);
        let (angle_sig, moment_sig) = (&mut self.angles, &mut self.moments);
        for (ji, joint) in Joint::ALL.into_iter().enumerate() {
            for moment in [false, true] {
                let explicit = opts.columns.iter().find(|c| {
                    c.role
                        == if moment {
                            ColumnRole::Moment(joint)
                        } else {
                            ColumnRole::Angle(joint)
                        }
                });
                let slot = if moment {
                    &mut moment_sig[ji]
                } else {
                    &mut angle_sig[ji]
                };
                let kind = if moment {
                    SignalKind::MomentPerMass
                } else {
                    SignalKind::Angle
                };
                let (ch, unit, negate) = match explicit {
                    Some(c) => (
                        rec.require(
                            &c.column,
                            &format!(
                                "{} {}",
                                joint.name(),
                                if moment { "moment" } else { "angle" }
                            ),
                        )?,
                        c.unit.as_deref(),
                        c.negate,
                    ),
                    None if slot.is_some() => continue,
                    None => match auto_column(rec, side, joint, moment)? {
                        Some(c) => (c, None, false),
                        None => continue,
                    },
                };
                let (mut v, per_kg_of) = if moment {
                    moment_per_kg(rec, ch, unit, opts.subject_mass_kg)?
                } else {
                    (rec.si(ch, kind, unit)?, None)
                };
                if negate {
                    v.iter_mut().for_each(|x| *x = -*x);
                }
                let gaps = filter::fill_gaps(&mut v, max_gap_n);
                // Moments come from an inverse-dynamics tool that has filtered its inputs already.
                if let (Some(lp), false) = (&opts.lowpass, moment) {
                    lp.apply(&mut v, rec.rate_hz)?;
                }
                let key = if moment {
                    format!("{}_moment", joint.name())
                } else {
                    joint.name().to_string()
                };
                if !gaps.is_empty() {
                    long_gaps.push((format!("column {}", ch.label), gap_times(rec, &gaps)));
                }
                channels_used.retain(|(k, _)| *k != key);
                channels_used.push((
                    key,
                    format!(
                        "column {}{}{}",
                        if negate { "−" } else { "" },
                        ch.label,
                        per_kg_of.map_or(String::new(), |m| format!(" ÷ {m} kg"))
                    ),
                ));
                *slot = Some(v);
            }
        }
        Ok(())
    }
}
