//! Step 4 of the pipeline: the heel-strike method (the `heel_strike` option, else the events
//! stored in the file), the events it finds ([`crate::gait::events`]: the force column in the
//! trial's force recording if it has one, else in the recording) and the heel strikes within
//! the recording. No equation of the seed papers is implemented here.

use super::AnalysisOptions;
use crate::gait::angles::{PlanarMarkers, Role};
use crate::gait::error::GaitError;
use crate::gait::events::{self, GaitEvents, HeelStrikeSpec};
use crate::gait::recording::{Recording, SignalKind};

/// The method asked for, or the events stored in the file if it has some for the side.
///
/// # Errors
/// [`GaitError::Option`] (`heel_strike`) if no method is given and the file stores no heel
/// strikes of the side.
pub(super) fn method(rec: &Recording, opts: &AnalysisOptions) -> Result<HeelStrikeSpec, GaitError> {
    let side = opts.side;
    match &opts.heel_strike {
        Some(m) => Ok(m.clone()),
        None if !events::stored_events(&rec.events, side)
            .heel_strikes
            .is_empty() =>
        {
            Ok(HeelStrikeSpec::Stored)
        }
        None => Err(GaitError::option(
            "heel_strike",
            format!(
                "{} stores no {side} heel-strike events; choose a method: force:COLUMN>20N (with `force_file` if the force plates are in a file of their own; force:COLUMN>20N+knee for strikes off the plates), times:t1,t2,.., knee, or kinematic (with `markers`)",
                rec.source
            ),
        )),
    }
}

/// What the heel-strike detectors read from one trial.
pub(super) struct Sources<'a> {
    /// The recording the strides are cut from.
    pub rec: &'a Recording,
    /// The trial's force recording (own time base), if any.
    pub forces: Option<&'a Recording>,
    /// The marker tracks of the side (for the kinematic detector).
    pub tracks: Option<&'a PlanarMarkers>,
    /// Knee flexion per sample of `rec` (rad).
    pub knee: &'a [f64],
}

/// The force events of `column` (in the force recording if there is one, else in `rec`):
/// the time axis and events of the recording it is in.
fn force(
    src: &Sources<'_>,
    column: &str,
    threshold_n: f64,
    above: bool,
) -> Result<GaitEvents, GaitError> {
    let rec = src.forces.unwrap_or(src.rec);
    let ch = rec.require(column, "vertical force for `heel_strike`")?;
    let f = rec.si(ch, SignalKind::Force, None)?;
    Ok(events::force_events(&rec.time_s, &f, threshold_n, above))
}

/// Heel strikes and toe-offs by `method`. Assumptions taken are pushed onto `warnings`.
///
/// # Errors
/// [`GaitError::MissingColumn`] for a force column that is not there, unit errors of it;
/// [`GaitError::Option`] (`heel_strike`) for kinematic detection without heel and toe markers.
pub(super) fn detect(
    src: &Sources<'_>,
    opts: &AnalysisOptions,
    method: &HeelStrikeSpec,
    warnings: &mut Vec<String>,
) -> Result<GaitEvents, GaitError> {
    let (rec, side) = (src.rec, opts.side);
    Ok(match method {
        HeelStrikeSpec::Force {
            column,
            threshold_n,
            above,
        } => force(src, column, *threshold_n, *above)?,
        HeelStrikeSpec::ForceKnee {
            column,
            threshold_n,
            above,
        } => {
            let mut ev = force(src, column, *threshold_n, *above)?;
            let b = &opts.bounds;
            let more = events::knee_matched_strikes(
                &rec.time_s,
                src.knee,
                &ev.heel_strikes,
                b.min_duration_s,
                b.max_duration_s,
            );
            if !more.is_empty() {
                warnings.push(format!(
                    "{} heel strike(s) off the force plates taken from the knee angle, matched to a plate strike",
                    more.len()
                ));
            }
            ev.heel_strikes.extend(more);
            ev.heel_strikes.sort_by(f64::total_cmp);
            ev
        }
        HeelStrikeSpec::Knee => {
            warnings.push("heel strikes at the terminal-swing knee minimum, which comes before the foot's contact (tens of ms); a force plate places them better".into());
            events::knee_events(&rec.time_s, src.knee)
        }
        HeelStrikeSpec::Times {
            heel_strikes,
            toe_offs,
        } => GaitEvents {
            heel_strikes: heel_strikes.clone(),
            toe_offs: toe_offs.clone(),
        },
        HeelStrikeSpec::Stored => events::stored_events(&rec.events, side),
        HeelStrikeSpec::Kinematic => kinematic(rec, opts, src.tracks, warnings)?,
    })
}

/// Zeni et al. 2008 from the heel and toe tracks relative to the pelvis (the pelvis marker, else
/// the mean of both hip markers, else this side's hip marker, said in `warnings`).
fn kinematic(
    rec: &Recording,
    opts: &AnalysisOptions,
    tracks: Option<&PlanarMarkers>,
    warnings: &mut Vec<String>,
) -> Result<GaitEvents, GaitError> {
    let side = opts.side;
    let spec = opts.markers.as_ref().ok_or_else(|| {
        GaitError::option(
            "heel_strike",
            "kinematic detection needs `markers` with heel, toe and hip (or pelvis) markers",
        )
    })?;
    let m = tracks.expect("tracks exist when markers are given");
    let (heel, toe) = match (m.get(Role::Heel), m.get(Role::Toe)) {
        (Some(h), Some(t)) => (h, t),
        _ => {
            return Err(GaitError::option(
                "heel_strike",
                "kinematic detection needs heel and toe markers in `markers`",
            ));
        }
    };
    let pelvis_x: Vec<f64> = match m.get(Role::Pelvis) {
        Some(p) => p.x.clone(),
        None => {
            // Mean of both hip markers when the other side's is in the file.
            let hip = m
                .get(Role::Hip)
                .expect("joint_angles checked the hip marker");
            let other = spec
                .resolve(rec, side.other(), rec.vertical_axis)
                .ok()
                .and_then(|o| o.get(Role::Hip).cloned());
            match other {
                Some(o) => hip.x.iter().zip(&o.x).map(|(a, b)| 0.5 * (a + b)).collect(),
                None => {
                    warnings.push("kinematic events: pelvis = this side's hip marker (no pelvis or other-side hip marker)".into());
                    hip.x.clone()
                }
            }
        }
    };
    Ok(events::zeni_events(&rec.time_s, &heel.x, &toe.x, &pelvis_x))
}

/// The finite heel strikes within the recording's time span (1 ns tolerance); those outside
/// are dropped and listed in `warnings`.
pub(super) fn within_recording(
    rec: &Recording,
    heel_strikes: &[f64],
    warnings: &mut Vec<String>,
) -> Vec<f64> {
    let t_first = rec.time_s[0];
    let t_last = rec.time_s[rec.len() - 1];
    let mut hs: Vec<f64> = heel_strikes
        .iter()
        .copied()
        .filter(|t| t.is_finite())
        .collect();
    let outside: Vec<f64> = hs
        .iter()
        .copied()
        .filter(|&t| t < t_first - 1e-9 || t > t_last + 1e-9)
        .collect();
    if !outside.is_empty() {
        warnings.push(format!(
            "heel strikes outside the recording ({t_first}–{t_last} s) ignored: {outside:?}"
        ));
        hs.retain(|&t| t >= t_first - 1e-9 && t <= t_last + 1e-9);
    }
    hs
}
